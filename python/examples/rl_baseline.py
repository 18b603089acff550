#!/usr/bin/env python3
"""An RL baseline beside CONAR: PPO (Stable-Baselines3) and the full CONAR controller in the
same rooms, counted on the thesis's measures.

For each room (Sinar/Simple-v0, Sinar/Corridor-v0) and each seed it runs

* CONAR, the full controller of ch. 5, with the experiment scripts beside this file
  (``rl_baseline/conar-simple.toml``, ``rl_baseline/conar-corridor.toml``) through
  ``sinar.lab.run``: one run of 150,000 iterations per seed, learning as it goes, as in the
  thesis;
* PPO with Stable-Baselines3's default hyperparameters, learning online for the same 150,000
  iterations in the gym environment of the same room, from the same start pose;

and counts both with the lab's definitions (docs/experiments.md, "How metrics are counted"): a
collision is an iteration with a repulsive or rear contact, a capture is a target removed. It
prints the table (mean ± sd [min, max] over seeds), writes ``results.csv`` and the per-iteration
curves, and draws the accumulated collisions and captures against the iteration in one picture.
The protocol is in docs/python.md, "An RL baseline beside CONAR".

Install (torch and Stable-Baselines3 are large and stay out of the tests), after
scripts/python-setup.sh:

    .venv/bin/pip install stable-baselines3 matplotlib   # pulls torch; a CPU-only one is enough

Run (about 10 minutes per PPO run on one core of a busy machine; a CONAR run takes a second):

    .venv/bin/python python/examples/rl_baseline.py --jobs 2 --plot docs/python/rl-baseline.png
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import statistics
import sys
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SCRIPTS = HERE / "rl_baseline"

# The thesis's run length: every measure is counted over 150,000 iterations.
ITERATIONS = 150_000
# "Collisions stabilised" looks at the last 20% of a run (docs/experiments.md).
TAIL_FRACTION = 0.2
# CONAR's largest turn in one iteration: the actuator's learned 15° plus a reflex's random extra
# of up to 50° (ch. 4.5); PPO gets the same motor range.
CONAR_LARGEST_TURN_DEG = 65.0


@dataclass(frozen=True)
class Room:
    """A room as the gym registers it and as CONAR's experiment script runs it."""

    name: str
    env_id: str
    script: Path
    phase: str
    start_poses: tuple[str, ...]


ROOMS = {
    "simple": Room("simple", "Sinar/Simple-v0", SCRIPTS / "conar-simple.toml", "simple", ("centre",)),
    "corridor": Room(
        "corridor",
        "Sinar/Corridor-v0",
        SCRIPTS / "conar-corridor.toml",
        "corridor",
        ("left", "centre", "right"),
    ),
}


# ---------------------------------------------------------------------------------------------
# Counting, one definition for both agents.


@dataclass
class Counts:
    """Per-iteration collisions (0 or 1) and captures of one run, iterations 1..n."""

    collisions: np.ndarray
    captures: np.ndarray

    def totals(self) -> dict[str, int]:
        n = len(self.collisions)
        tail = round(TAIL_FRACTION * n)
        return {
            "collisions": int(self.collisions.sum()),
            "captures": int(self.captures.sum()),
            "tail_collisions": int(self.collisions[n - tail :].sum()),
            "tail_captures": int(self.captures[n - tail :].sum()),
        }


def counts_from_events_csv(path: Path, iterations: int) -> Counts:
    """The lab's counts from a run's events.csv: an iteration with a repulsive or rear row is one
    collision, each capture row one capture (robot 0; the runs here have one robot)."""
    collisions = np.zeros(iterations, dtype=np.int64)
    captures = np.zeros(iterations, dtype=np.int64)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            i = int(row["iteration"]) - 1
            if not 0 <= i < iterations:
                continue
            if row["kind"] in ("repulsive", "rear"):
                collisions[i] = 1
            elif row["kind"] == "capture":
                captures[i] += 1
    return Counts(collisions, captures)


# ---------------------------------------------------------------------------------------------
# CONAR through the lab.


def run_conar(room: Room, seeds: int, iterations: int, out: Path) -> list[tuple[Counts, float]]:
    import sinar

    script = room.script
    started = time.perf_counter()
    sinar.lab.run(
        str(script),
        replicates=seeds,
        iterations=iterations,
        out=str(out / "conar"),
        pictures=False,
    )
    wall = (time.perf_counter() - started) / seeds
    name = _script_name(script)
    results = []
    for r in range(seeds):
        run_dir = out / "conar" / name / f"run-{r:03d}"
        counts = counts_from_events_csv(run_dir / "events.csv", iterations)
        _check_against_summary(counts, run_dir / "summary.json", room.phase)
        results.append((counts, wall))
    return results


def _script_name(script: Path) -> str:
    import tomllib

    with open(script, "rb") as f:
        return tomllib.load(f)["name"]


def _check_against_summary(counts: Counts, summary: Path, phase: str) -> None:
    """Our reading of events.csv must give the lab's own totals."""
    data = json.loads(summary.read_text())
    total = next(p for p in data["phases"] if p["phase"] == phase)["total"]
    mine = counts.totals()
    for key in ("collisions", "captures", "tail_collisions", "tail_captures"):
        if total[key] != mine[key]:
            raise RuntimeError(f"{summary}: {key} is {total[key]}, events.csv gives {mine[key]}")


# ---------------------------------------------------------------------------------------------
# PPO in the gym environment.


def make_env(room: Room, seed_index: int, iterations: int):
    """The room's gym environment from the run's start pose, as one life: the episode is cut
    only after PPO's last rollout, so the robot is never put back at its start within the
    counted iterations. The turn may reach CONAR's largest (its learned 15° plus a reflex's
    random 50°), rescaled to [-1, 1] as Stable-Baselines3 expects of a Box."""
    import gymnasium as gym
    import sinar.gym  # noqa: F401  (registers the Sinar/* environments)

    # The spaces' bounds are exact float32 values; gymnasium warns about the cast all the same.
    warnings.filterwarnings("ignore", message=".*precision lowered by casting to float32.*")
    env = gym.make(
        room.env_id,
        max_episode_steps=2 * iterations,
        max_turn_deg=CONAR_LARGEST_TURN_DEG,
        start_poses=[room.start_poses[seed_index % len(room.start_poses)]],
    )
    return gym.wrappers.RescaleAction(env, -1.0, 1.0)


def step_events(info: dict) -> tuple[int, int]:
    """(collided, captures) of one step from its events, counted as the lab counts them: an
    iteration with a repulsive or rear contact is one collision, however many contacts."""
    kinds = [event["kind"] for event in info["events"]]
    collided = any(kind in ("repulsive", "rear") for kind in kinds)
    return int(collided), kinds.count("capture")


def run_ppo(room: Room, seed_index: int, iterations: int) -> tuple[Counts, float]:
    import gymnasium as gym
    import torch
    from stable_baselines3 import PPO

    # One thread: the run is reproducible and leaves the other core to the next run.
    torch.set_num_threads(1)

    collisions: list[int] = []
    captures: list[int] = []

    class Recorder(gym.Wrapper):
        def step(self, action):
            obs, reward, terminated, truncated, info = self.env.step(action)
            if len(collisions) < iterations:
                hit, caught = step_events(info)
                collisions.append(hit)
                captures.append(caught)
            return obs, reward, terminated, truncated, info

    env = Recorder(make_env(room, seed_index, iterations))
    # PPO seeds its networks, its sampling and the environment's first reset with the seed.
    model = PPO("MlpPolicy", env, seed=seed_index, device="cpu", verbose=0)
    started = time.perf_counter()

    reported = [0]

    def progress(_locals, _globals) -> bool:
        steps = len(collisions)
        if steps % 30_000 == 0 and steps > reported[0]:
            reported[0] = steps
            print(
                f"  ppo {room.name} seed {seed_index}: {steps} steps, {sum(collisions)} collisions,"
                f" {sum(captures)} captures, {time.perf_counter() - started:.0f} s",
                file=sys.stderr,
                flush=True,
            )
        return True

    # PPO collects whole rollouts of 2048 steps, so it may step a little past `iterations`;
    # the Recorder keeps the first `iterations`.
    model.learn(total_timesteps=iterations, callback=progress)
    wall = time.perf_counter() - started
    if len(collisions) < iterations:
        raise RuntimeError(f"PPO stepped {len(collisions)} of {iterations} iterations")
    return Counts(np.array(collisions), np.array(captures)), wall


def _ppo_job(args: tuple[str, int, int, Path]) -> tuple[str, int, Counts, float]:
    """One PPO run, kept in OUT/ppo/ as soon as it ends, so that a rerun skips it."""
    room_name, seed_index, iterations, out = args
    kept = out / "ppo" / f"{room_name}-seed{seed_index}-{iterations}.npz"
    if kept.is_file():
        with np.load(kept) as data:
            counts = Counts(data["collisions"], data["captures"])
            wall = float(data["wall_seconds"])
    else:
        counts, wall = run_ppo(ROOMS[room_name], seed_index, iterations)
        kept.parent.mkdir(parents=True, exist_ok=True)
        partial = kept.with_suffix(".tmp.npz")
        np.savez_compressed(
            partial, collisions=counts.collisions, captures=counts.captures, wall_seconds=wall
        )
        partial.replace(kept)
    print(
        f"  ppo {room_name} seed {seed_index}: {counts.totals()} in {wall:.0f} s",
        file=sys.stderr,
        flush=True,
    )
    return room_name, seed_index, counts, wall


# ---------------------------------------------------------------------------------------------
# Reports.


def describe(values: list[int]) -> str:
    mean = statistics.fmean(values)
    sd = statistics.stdev(values) if len(values) > 1 else math.nan
    sd_text = "—" if math.isnan(sd) else f"{sd:.1f}"
    return f"{mean:.1f} ± {sd_text} [{min(values)}, {max(values)}]"


def table(results: dict[tuple[str, str], list[Counts]]) -> str:
    lines = [
        "| room | agent | runs | collisions | captures | collisions, last 20% | captures, last 20% |",
        "|---|---|---|---|---|---|---|",
    ]
    for (room, agent), runs in results.items():
        totals = [c.totals() for c in runs]
        cells = [
            describe([t[key] for t in totals])
            for key in ("collisions", "captures", "tail_collisions", "tail_captures")
        ]
        lines.append(f"| {room} | {agent} | {len(runs)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_results(results, walls, out: Path) -> None:
    with open(out / "results.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["room", "agent", "seed", "metric", "value"])
        for (room, agent), runs in results.items():
            for seed, counts in enumerate(runs):
                for metric, value in counts.totals().items():
                    writer.writerow([room, agent, seed, metric, value])
                writer.writerow([room, agent, seed, "wall_seconds", f"{walls[room, agent][seed]:.1f}"])
    curves = {}
    for (room, agent), runs in results.items():
        curves[f"{room}/{agent}/collisions"] = np.stack([c.collisions for c in runs])
        curves[f"{room}/{agent}/captures"] = np.stack([c.captures for c in runs])
    np.savez_compressed(out / "curves.npz", **curves)


def plot(results, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rooms = list(dict.fromkeys(room for room, _ in results))
    fig, axes = plt.subplots(1, len(rooms), figsize=(6.4 * len(rooms), 4.6), squeeze=False)
    # The learning graphic's colours (blue collisions, darkened yellow captures); agents by line.
    colour = {"collisions": "#1f4fd1", "captures": "#b08900"}
    style = {"CONAR (full)": "-", "PPO": "--"}
    for ax, room in zip(axes[0], rooms):
        for (r, agent), runs in results.items():
            if r != room:
                continue
            for measure in ("collisions", "captures"):
                accumulated = np.stack([np.cumsum(getattr(c, measure)) for c in runs])
                x = np.arange(1, accumulated.shape[1] + 1)
                mean = accumulated.mean(axis=0)
                ax.plot(x, mean, style[agent], color=colour[measure], lw=1.6,
                        label=f"{agent}: {measure} (mean {mean[-1]:.0f})")
                ax.fill_between(x, accumulated.min(axis=0), accumulated.max(axis=0),
                                color=colour[measure], alpha=0.12, lw=0)
        ax.set_yscale("symlog", linthresh=10)
        ax.set_ylim(bottom=0)
        ax.set_xlim(0, max(len(c.collisions) for runs in results.values() for c in runs))
        ax.set_title(f"{room}: accumulated collisions and captures")
        ax.set_xlabel("iteration")
        ax.set_ylabel("accumulated count (mean over seeds; band: min to max)")
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rooms", nargs="+", choices=sorted(ROOMS), default=["simple", "corridor"])
    parser.add_argument("--seeds", type=int, default=3, help="runs per room and agent")
    parser.add_argument("--iterations", type=int, default=ITERATIONS)
    parser.add_argument("--jobs", type=int, default=1, help="PPO runs at once (one core each)")
    parser.add_argument(
        "--out", type=Path, default=Path("out/rl-baseline"), help="a rerun keeps its PPO runs"
    )
    parser.add_argument("--plot", type=Path, default=None, help="default: OUT/rl-baseline.png")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    results: dict[tuple[str, str], list[Counts]] = {}
    walls: dict[tuple[str, str], list[float]] = {}
    for name in args.rooms:
        room = ROOMS[name]
        conar = run_conar(room, args.seeds, args.iterations, args.out)
        results[name, "CONAR (full)"] = [c for c, _ in conar]
        walls[name, "CONAR (full)"] = [w for _, w in conar]
        print(f"  conar {name}: {[c.totals() for c, _ in conar]}", file=sys.stderr, flush=True)

    # Seed by seed, rooms alternating: the first runs to finish cover every room.
    jobs = [(name, s, args.iterations, args.out) for s in range(args.seeds) for name in args.rooms]
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        done = list(pool.map(_ppo_job, jobs))
    for name in args.rooms:
        mine = sorted((s, c, w) for n, s, c, w in done if n == name)
        results[name, "PPO"] = [c for _, c, _ in mine]
        walls[name, "PPO"] = [w for _, _, w in mine]

    # Rooms together, CONAR above PPO.
    results = dict(sorted(results.items(), key=lambda kv: args.rooms.index(kv[0][0])))
    write_results(results, walls, args.out)
    report = table(results)
    (args.out / "table.md").write_text(report)
    plot(results, args.plot or args.out / "rl-baseline.png")
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
