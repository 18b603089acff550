#!/usr/bin/env python3
"""Four robots in one room: PPO trained through SuperSuit and Stable-Baselines3, beside CONAR.

The PettingZoo environment of the bundled ``multi`` room (ch. 6.6: four robots, seven targets;
:mod:`sinar.pettingzoo`) goes through SuperSuit's route to Stable-Baselines3:
``pettingzoo_env_to_vec_env_v1`` makes each robot one entry of a vector environment, and
``concat_vec_envs_v1`` puts ``--copies`` copies of the room side by side, so one PPO policy
drives every robot of every copy (parameter sharing) and learns from all of them. For each seed
of ``--seeds``:

1. PPO learns for ``--steps`` steps, counted over robots (Stable-Baselines3's ``total_timesteps``);
2. CONAR's robots, one full controller (ch. 5) per robot, live through the same training
   episodes in the same vector environment (the same copies reset from the same seeds), learning
   as they go, for the same number of steps;
3. both then run ``--eval-episodes`` rounds of evaluation episodes, again the same episodes for
   both: PPO's policy frozen and deterministic, CONAR's controllers going on learning, as they
   always do.

Everything is counted from the environment's own ``info``: each robot's events of the step
(``info["events"]``). A capture is a target removed; a collision is an iteration in which the
robot had a repulsive or rear contact (one per iteration however many contacts: the lab's
definition, docs/experiments.md, "How metrics are counted"); the return is the environment's
reward summed over an episode (+1 per capture, −1 per collision event). To show how an agent
moves, the evaluation also keeps the mean size of the turns it commanded. Writes into ``--out``
``results.json`` (the protocol, the versions, every seed's evaluation summary), ``episodes.csv``
(one row per evaluation episode and robot), ``curves.csv`` (captures and collisions per robot
and 1,000 steps during training), ``ppo-seedN.zip`` (the trained policy,
``stable_baselines3.PPO.load``) and ``multi-robot-ppo.png`` (or ``--plot``). The measured runs
are in docs/python.md, "Several robots: SuperSuit and Stable-Baselines3".

Install (torch is large, so this stays out of the package's dependencies and of the tests),
after scripts/python-setup.sh:

    .venv/bin/pip install stable-baselines3 matplotlib   # pulls torch; a CPU-only one is enough

(SuperSuit comes with the script's default extras.)

Run (a few minutes per seed on one core):

    .venv/bin/python python/examples/multi_robot_ppo.py --steps 200000 --seeds 0 1 2
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
import platform
import statistics
import sys
import time
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any, Callable

import numpy as np

from sinar import SENSORS

ROOM = "multi"
# Every start pose of the room holds a robot.
ROBOTS = 4
# CONAR's largest turn in one iteration: its learned 15° plus a reflex's random extra of up to
# 50° (ch. 4.5). Both agents get this motor range, so CONAR's commands are never clipped.
LARGEST_TURN_DEG = 65.0
# Stable-Baselines3's default rollout is 2,048 steps of one environment; with many entries per
# vector step, n_steps is cut so that a rollout keeps that many samples.
ROLLOUT_SAMPLES = 2048
# Evaluation episodes are drawn from seeds no training copy uses.
EVAL_SEED_OFFSET = 1_000_000
# The learning curves count per robot and per this many of its steps...
CURVE_UNIT = 1000
# ... over bins of this many training steps (all robots together).
CURVE_BIN = 8192

MISSING = """this example needs Stable-Baselines3 (with torch), SuperSuit and matplotlib, which
the sinar package does not install:

    pip install stable-baselines3 supersuit matplotlib

(torch comes with Stable-Baselines3; a CPU-only torch is enough:
 pip install torch --index-url https://download.pytorch.org/whl/cpu first, where reachable)"""


# ---------------------------------------------------------------------------------------------
# The environment: SuperSuit's route, one entry per robot per copy.


def make_vec(copies: int, episode_steps: int, seed: int):
    """The room as a Stable-Baselines3 vector environment of ``copies × ROBOTS`` entries, its
    copies reset from ``seed``, ``seed + 1``, ... (SuperSuit's ``concat_vec_envs_v1`` seeds copy
    i with ``seed + i``); later episodes follow from each copy's own stream."""
    import supersuit as ss

    from sinar.pettingzoo import SinarParallelEnv

    env = SinarParallelEnv(
        ROOM, robots=ROBOTS, max_steps=episode_steps, max_turn_deg=LARGEST_TURN_DEG
    )
    vec = ss.pettingzoo_env_to_vec_env_v1(env)
    # In process: the world steps in microseconds, so worker processes would cost more than
    # they save, and the machine's other core is left to others.
    vec = ss.concat_vec_envs_v1(vec, copies, num_cpus=0, base_class="stable_baselines3")
    # SuperSuit's wrapper resets without a seed (and Stable-Baselines3's seed() does not reach
    # the copies), so the copies are seeded here, through the gymnasium vector inside it.
    vec.venv.reset(seed=seed)
    return vec


def unit_actions(vec):
    """``vec`` with actions in [−1, 1] (Stable-Baselines3's Gaussian policy starts near 0 with
    unit spread, so a range of ±65 would start it nearly straight) and its truncations marked as
    such, so that PPO bootstraps the value there: the room's episodes are only ever cut.
    SuperSuit's wrapper sets neither."""
    import warnings

    from gymnasium import spaces
    from stable_baselines3.common.vec_env import VecEnvWrapper

    # SuperSuit's vector answers render_mode itself; Stable-Baselines3 asks the layer below.
    warnings.filterwarnings("ignore", message="The `render_mode` attribute is not defined")

    class UnitTurns(VecEnvWrapper):
        def __init__(self, venv):
            super().__init__(venv, action_space=spaces.Box(-1.0, 1.0, (1,), np.float32))

        def reset(self):
            return self.venv.reset()

        def seed(self, seed: int | None = None) -> list[int | None]:
            # PPO(seed=...) calls this; SuperSuit's vector has no seed() to pass it to, and
            # make_vec has seeded the copies already.
            return [None] * self.num_envs

        def step_async(self, actions: np.ndarray) -> None:
            self.venv.step_async(np.clip(actions, -1.0, 1.0) * LARGEST_TURN_DEG)

        def step_wait(self):
            obs, rewards, dones, infos = self.venv.step_wait()
            for done, info in zip(dones, infos):
                if done:
                    info["TimeLimit.truncated"] = True
            return obs, rewards, dones, infos

    return UnitTurns(vec)


def step_counts(info: dict[str, Any]) -> tuple[int, int, int]:
    """(captures, collided, collision events) of one robot's step, from its events: an
    iteration with a repulsive or rear contact is one collision, however many contacts."""
    kinds = [event["kind"] for event in info.get("events", ())]
    hits = kinds.count("repulsive") + kinds.count("rear")
    return kinds.count("capture"), int(hits > 0), hits


# ---------------------------------------------------------------------------------------------
# Counting, one tally for both agents.


@dataclass
class Tally:
    """Captures and collisions per step of training (binned), and per evaluation episode."""

    entries: int
    bin_steps: int
    steps: int = 0
    curve: list[tuple[int, int, int]] = field(default_factory=list)
    episodes: list[dict[str, Any]] = field(default_factory=list)
    _bin: list[int] = field(default_factory=lambda: [0, 0, 0])
    _open: np.ndarray | None = None
    _length: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self._length = np.zeros(self.entries, dtype=np.int64)

    def add(self, rewards: np.ndarray, dones: np.ndarray, infos: list[dict[str, Any]],
            turns: np.ndarray | None = None) -> None:
        """One vector step; ``turns``, the commanded turns in degrees, describe how the agent
        moves (evaluation only)."""
        if self._open is None:
            # captures, collisions, attractive contacts, return, sum of |turn|
            self._open = np.zeros((self.entries, 5))
        for j, info in enumerate(infos):
            captures, collided, _ = step_counts(info)
            kinds = [event["kind"] for event in info.get("events", ())]
            turn = 0.0 if turns is None else abs(float(turns[j]))
            self._open[j] += (captures, collided, kinds.count("attractive"), rewards[j], turn)
            self._length[j] += 1
            self._bin[1] += captures
            self._bin[2] += collided
            if dones[j]:
                captures_, collisions_, attractive_, ret, turn_sum = self._open[j]
                self.episodes.append(
                    {
                        "entry": j,
                        "copy": j // ROBOTS,
                        "robot": j % ROBOTS,
                        "captures": int(captures_),
                        "collisions": int(collisions_),
                        "attractive": int(attractive_),
                        "return": float(ret),
                        "mean_turn_deg": round(turn_sum / self._length[j], 3),
                    }
                )
                self._open[j] = 0
                self._length[j] = 0
        self.steps += self.entries
        self._bin[0] += self.entries
        if self._bin[0] >= self.bin_steps:
            self.close()

    def close(self) -> None:
        """Ends the curve's open bin (the last one may be shorter)."""
        if self._bin[0]:
            self.curve.append((self.steps, self._bin[1], self._bin[2]))
            self._bin = [0, 0, 0]


# ---------------------------------------------------------------------------------------------
# CONAR: one controller per robot, answering the frame the observation and the events give.


def frame_of(observation: np.ndarray, info: dict[str, Any] | None, iteration: int) -> dict:
    """The frame a robot's controller answers, from its observation and its last step's
    events. The observation's contact row names the touched sensor; a contact behind the robot
    reaches no sensor (ch. 3.2), so it is read from the events (a ``rear`` event, or a touch of
    a target with no sensor reading)."""
    # Lists: the controller reads plain floats faster than a numpy array's items.
    distances = observation[:SENSORS].astype(np.float64).tolist()
    colours = observation[SENSORS : 2 * SENSORS].astype(np.float64).tolist()
    contacts = observation[2 * SENSORS :]
    contact: tuple[str, int | None] | None = None
    touched = np.flatnonzero(contacts)
    if touched.size:
        s = int(touched[0])
        contact = ("attractive" if contacts[s] > 0 else "repulsive", s)
    elif info is not None:
        kinds = [event["kind"] for event in info.get("events", ())]
        if "rear" in kinds:
            contact = ("repulsive", None)
        elif "attractive" in kinds:
            contact = ("attractive", None)
    return {"distances": distances, "colours": colours, "contact": contact, "iteration": iteration}


class ConarRobots:
    """One full CONAR controller per entry of the vector environment, kept from training into
    evaluation (a robot's controller always learns)."""

    def __init__(self, entries: int, seed: int):
        import sinar

        # Seeds of their own, different for every robot and run.
        self.brains = [sinar.Conar("full", seed=seed * 1000 + j) for j in range(entries)]
        self._infos: list[dict[str, Any] | None] = [None] * entries
        self._iterations = np.zeros(entries, dtype=np.int64)

    def begin(self) -> None:
        """A fresh episode everywhere: no contact carried from before."""
        self._infos = [None] * len(self.brains)
        self._iterations[:] = 0

    def act(self, observations: np.ndarray) -> np.ndarray:
        directions = [
            brain.step(frame_of(obs, info, int(it))).direction_deg
            for brain, obs, info, it in zip(
                self.brains, observations, self._infos, self._iterations
            )
        ]
        return np.array(directions, dtype=np.float64).reshape(-1, 1)

    def saw(self, dones: np.ndarray, infos: list[dict[str, Any]]) -> None:
        for j, (done, info) in enumerate(zip(dones, infos)):
            # A done entry's observation is already the next episode's first.
            self._infos[j] = None if done else info
            self._iterations[j] = 0 if done else info["iteration"]


def run_conar(robots: ConarRobots, vec, steps: int, tally: Tally) -> None:
    obs = vec.reset()
    robots.begin()
    while tally.steps < steps:
        obs, rewards, dones, infos = vec.step(robots.act(obs))
        robots.saw(dones, infos)
        tally.add(rewards, dones, infos)
    tally.close()


# ---------------------------------------------------------------------------------------------
# PPO: one policy for every robot.


def train_ppo(vec, steps: int, seed: int, tally: Tally):
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback

    # One thread: the run is reproducible and leaves the other core to the machine.
    torch.set_num_threads(1)

    class Count(BaseCallback):
        def _on_step(self) -> bool:
            tally.add(self.locals["rewards"], self.locals["dones"], self.locals["infos"])
            return True

    env = unit_actions(vec)
    model = PPO(
        "MlpPolicy",
        env,
        n_steps=max(1, ROLLOUT_SAMPLES // env.num_envs),
        seed=seed,
        device="cpu",
        verbose=0,
    )
    # PPO collects whole rollouts, so it may step past `steps`; the tally counts them all.
    model.learn(total_timesteps=steps, callback=Count())
    tally.close()
    return model


def evaluate(act: Callable[[np.ndarray], np.ndarray], vec, rounds: int, episode_steps: int,
             tally: Tally, degrees: Callable[[np.ndarray], np.ndarray],
             after: Callable[[np.ndarray, list], None] | None = None) -> None:
    """``rounds`` episodes of every entry (the copies end their episodes together);
    ``degrees`` turns an action into the turn the robot is given."""
    obs = vec.reset()
    for _ in range(rounds * episode_steps):
        actions = act(obs)
        obs, rewards, dones, infos = vec.step(actions)
        if after is not None:
            after(dones, infos)
        tally.add(rewards, dones, infos, degrees(actions).ravel())


# ---------------------------------------------------------------------------------------------
# One seed, both agents.


def run_seed(seed: int, args: argparse.Namespace) -> dict[str, Any]:
    entries = args.copies * ROBOTS
    bin_steps = CURVE_BIN
    result: dict[str, Any] = {"seed": seed, "agents": {}}

    started = time.perf_counter()
    ppo_train = Tally(entries, bin_steps)
    model = train_ppo(make_vec(args.copies, args.episode_steps, seed), args.steps, seed, ppo_train)
    ppo_seconds = time.perf_counter() - started
    eval_env = unit_actions(make_vec(args.copies, args.episode_steps, EVAL_SEED_OFFSET + seed))
    ppo_eval = Tally(entries, bin_steps)
    evaluate(
        lambda obs: model.predict(obs, deterministic=True)[0],
        eval_env,
        args.eval_episodes,
        args.episode_steps,
        ppo_eval,
        degrees=lambda a: np.clip(a, -1.0, 1.0) * LARGEST_TURN_DEG,
    )
    model.save(args.out / f"ppo-seed{seed}.zip")
    log(f"seed {seed}: PPO trained {ppo_train.steps} steps in {ppo_seconds:.0f} s; "
        f"evaluation {summary(ppo_eval.episodes)}")

    started = time.perf_counter()
    conar = ConarRobots(entries, seed)
    conar_train = Tally(entries, bin_steps)
    # As many steps as PPO took, rollouts' overshoot included.
    run_conar(conar, make_vec(args.copies, args.episode_steps, seed), ppo_train.steps, conar_train)
    conar_seconds = time.perf_counter() - started
    conar_eval = Tally(entries, bin_steps)
    conar.begin()
    evaluate(
        conar.act,
        make_vec(args.copies, args.episode_steps, EVAL_SEED_OFFSET + seed),
        args.eval_episodes,
        args.episode_steps,
        conar_eval,
        degrees=lambda a: np.clip(a, -LARGEST_TURN_DEG, LARGEST_TURN_DEG),
        after=conar.saw,
    )
    log(f"seed {seed}: CONAR lived {conar_train.steps} steps in {conar_seconds:.0f} s; "
        f"evaluation {summary(conar_eval.episodes)}")

    for name, train, ev, seconds in (
        ("PPO", ppo_train, ppo_eval, ppo_seconds),
        ("CONAR (full)", conar_train, conar_eval, conar_seconds),
    ):
        result["agents"][name] = {
            "training_steps": train.steps,
            "training_seconds": round(seconds, 1),
            "training_totals": {
                "captures": sum(c for _, c, _ in train.curve),
                "collisions": sum(c for _, _, c in train.curve),
            },
            "curve": train.curve,
            "evaluation": summary(ev.episodes),
            "episodes": ev.episodes,
        }
    return result


def summary(episodes: list[dict[str, Any]]) -> dict[str, Any]:
    """Mean, sd, min and max per robot-episode of each measure."""
    out: dict[str, Any] = {"robot_episodes": len(episodes)}
    for key in ("captures", "collisions", "attractive", "return", "mean_turn_deg"):
        values = [e[key] for e in episodes if key in e]
        if not values:
            continue
        out[key] = {
            "mean": round(statistics.fmean(values), 3),
            "sd": round(statistics.stdev(values), 3) if len(values) > 1 else None,
            "min": min(values),
            "max": max(values),
            "total": sum(values),
        }
    return out


# ---------------------------------------------------------------------------------------------
# Outputs.


def versions() -> dict[str, str]:
    found = {"python": platform.python_version()}
    for name in ("sinar", "torch", "stable-baselines3", "supersuit", "pettingzoo", "gymnasium",
                 "numpy"):
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = "not installed"
    return found


def write_atomic(path: Path, text: str) -> None:
    """Written beside, then renamed: an interrupted run leaves the previous file whole."""
    partial = path.with_name(path.name + ".tmp")
    partial.write_text(text)
    os.replace(partial, path)


def write_outputs(results: list[dict[str, Any]], protocol: dict[str, Any], out: Path) -> None:
    rows = io.StringIO()
    writer = csv.writer(rows)
    writer.writerow(["seed", "agent", "entry", "copy", "robot", "captures", "collisions",
                     "attractive", "return", "mean_turn_deg"])
    curves = io.StringIO()
    curve_writer = csv.writer(curves)
    curve_writer.writerow(["seed", "agent", "training_steps", "captures_per_robot_1000",
                           "collisions_per_robot_1000"])
    entries = protocol["copies"] * ROBOTS
    for result in results:
        for agent, data in result["agents"].items():
            for e in data["episodes"]:
                writer.writerow([result["seed"], agent, e["entry"], e["copy"], e["robot"],
                                 e["captures"], e["collisions"], e["attractive"], e["return"],
                                 e["mean_turn_deg"]])
            previous = 0
            for steps, captures, collisions in data["curve"]:
                per = CURVE_UNIT / ((steps - previous) / entries)
                curve_writer.writerow([result["seed"], agent, steps,
                                       f"{captures / entries * per:.4f}",
                                       f"{collisions / entries * per:.4f}"])
                previous = steps
    write_atomic(out / "episodes.csv", rows.getvalue())
    write_atomic(out / "curves.csv", curves.getvalue())
    slim = [
        {
            "seed": r["seed"],
            "agents": {
                a: {k: v for k, v in d.items() if k not in ("episodes", "curve")}
                for a, d in r["agents"].items()
            },
        }
        for r in results
    ]
    pooled = {
        agent: summary([e for r in results for e in r["agents"][agent]["episodes"]])
        for agent in results[0]["agents"]
    }
    document = {"protocol": protocol, "versions": versions(), "pooled_evaluation": pooled,
                "seeds": slim}
    write_atomic(out / "results.json", json.dumps(document, indent=2) + "\n")


def plot(out: Path, path: Path) -> None:
    """The picture, from the files in ``out`` alone (so ``--plot-only`` redraws it)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    protocol = json.loads((out / "results.json").read_text())["protocol"]
    with open(out / "curves.csv", newline="") as f:
        curves = list(csv.DictReader(f))
    with open(out / "episodes.csv", newline="") as f:
        episodes = list(csv.DictReader(f))
    seeds = sorted({int(row["seed"]) for row in curves})
    colour = {"PPO": "#c0392b", "CONAR (full)": "#1f4fd1"}
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    for ax, measure in ((axes[0], "captures"), (axes[1], "collisions")):
        for agent in colour:
            for k, seed in enumerate(seeds):
                rows = [r for r in curves if r["agent"] == agent and int(r["seed"]) == seed]
                ends = np.array([0] + [int(r["training_steps"]) for r in rows])
                rate = [float(r[f"{measure}_per_robot_1000"]) for r in rows]
                ax.plot((ends[1:] + ends[:-1]) / 2, rate, color=colour[agent], lw=1.3,
                        alpha=0.8, marker=".", ms=3, label=agent if k == 0 else None)
        ax.xaxis.set_major_formatter(lambda v, _: f"{v / 1000:g}k")
        ax.set_xlabel(f"training steps (all robots; bins of {CURVE_BIN:,})")
        ax.set_ylabel(f"{measure} per robot per {CURVE_UNIT:,} steps")
        ax.set_title(f"training: {measure} (one line per seed)")
        if measure == "collisions":
            # PPO's first collisions outnumber CONAR's many times over.
            ax.set_yscale("symlog", linthresh=1)
        ax.set_ylim(bottom=0)
        ax.set_xlim(left=0)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=8)
    ax = axes[2]
    measures = ("captures", "collisions", "return")
    for a, agent in enumerate(colour):
        mine = [e for e in episodes if e["agent"] == agent]
        for m, measure in enumerate(measures):
            x = m * 3 + a
            values = [float(e[measure]) for e in mine]
            ax.bar(x, statistics.fmean(values), width=0.8, color=colour[agent], alpha=0.55,
                   label=agent if m == 0 else None)
            ax.errorbar(x, statistics.fmean(values), yerr=statistics.pstdev(values),
                        color="black", capsize=3, lw=1)
            per_seed = [statistics.fmean(float(e[measure]) for e in mine
                                         if int(e["seed"]) == seed) for seed in seeds]
            ax.plot([x] * len(per_seed), per_seed, "o", color="black", ms=3)
    ax.set_xticks([m * 3 + 0.5 for m in range(len(measures))], measures)
    ax.axhline(0, color="grey", lw=0.6)
    ax.set_title(f"evaluation: mean per robot-episode of {protocol['episode_steps']:,} steps")
    ax.grid(True, axis="y", alpha=0.25)
    ax.legend(fontsize=8, title="bar: mean, line: sd, dots: seeds", title_fontsize=7)
    fig.suptitle(f"{protocol['robots']} robots in the {protocol['room']} room: PPO (one shared "
                 f"policy) and CONAR, {protocol['steps']:,} training steps, seeds "
                 f"{', '.join(map(str, seeds))}", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.stem + ".tmp.png")
    fig.savefig(partial, dpi=80)
    plt.close(fig)
    os.replace(partial, path)


def log(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=200_000,
                        help="training steps, counted over robots (PPO's total_timesteps)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--copies", type=int, default=4, help="copies of the room side by side")
    parser.add_argument("--episode-steps", type=int, default=1000)
    parser.add_argument("--eval-episodes", type=int, default=5,
                        help="evaluation episodes per robot and copy")
    parser.add_argument("--out", type=Path, default=Path("out/multi-robot-ppo"))
    parser.add_argument("--plot", type=Path, default=None,
                        help="default: OUT/multi-robot-ppo.png")
    parser.add_argument("--plot-only", action="store_true",
                        help="redraw the picture from OUT's files, without running anything")
    args = parser.parse_args(argv)
    picture = args.plot or args.out / "multi-robot-ppo.png"
    if args.plot_only:
        plot(args.out, picture)
        return 0

    try:
        import matplotlib  # noqa: F401
        import stable_baselines3  # noqa: F401
        import supersuit  # noqa: F401
        import torch  # noqa: F401
    except ImportError as e:
        print(f"{parser.prog}: {e}\n\n{MISSING}", file=sys.stderr)
        return 2

    args.out.mkdir(parents=True, exist_ok=True)
    protocol = {
        "room": ROOM,
        "robots": ROBOTS,
        "copies": args.copies,
        "episode_steps": args.episode_steps,
        "steps": args.steps,
        "seeds": args.seeds,
        "eval_episodes_per_robot": args.eval_episodes,
        "eval_seed_offset": EVAL_SEED_OFFSET,
        "largest_turn_deg": LARGEST_TURN_DEG,
        "ppo": {"n_steps": max(1, ROLLOUT_SAMPLES // (args.copies * ROBOTS)),
                "other": "Stable-Baselines3 defaults", "torch_threads": 1},
        "conar": {"variant": "full", "seed": "seed * 1000 + entry"},
        "command": " ".join([Path(sys.argv[0]).name, *(argv if argv is not None else sys.argv[1:])]),
    }
    results = []
    for seed in args.seeds:
        results.append(run_seed(seed, args))
        # Every seed's numbers are kept as soon as it ends.
        write_outputs(results, protocol, args.out)
    plot(args.out, picture)
    pooled = json.loads((args.out / "results.json").read_text())["pooled_evaluation"]
    for agent, s in pooled.items():
        print(f"{agent:>13}: " + ", ".join(
            f"{k} {s[k]['mean']:.2f} ± {s[k]['sd']:.2f} [{s[k]['min']}, {s[k]['max']}]"
            for k in ("captures", "collisions", "return")
        ) + f", |turn| {s['mean_turn_deg']['mean']:.1f}°"
          f" per robot-episode ({s['robot_episodes']} robot-episodes)")
    log(f"wrote {args.out}/results.json, episodes.csv, curves.csv and {picture}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
