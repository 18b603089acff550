#!/usr/bin/env python3
"""The calibration study of sweeps/calibration/PROTOCOL.md: Optuna's TPE over the readings and the
free values the text does not give, on rooms drawn from the text, with the calibration claims as
constraints and successive halving over rooms.

    calibrate.py prepare OUT            # draw the training rooms (once; they are committed)
    calibrate.py time OUT               # one unpruned trial of today's defaults, timed
    calibrate.py run OUT --trials N     # add trials until the study in OUT/study.db has N
    calibrate.py report OUT             # trials.csv, progress.png, importances.png, best.json
    calibrate.py heldout OUT TRIAL      # the held-out check's sweep (sweeps/calibration/heldout.toml)
    calibrate.py point OUT NAME K=V...  # one exploratory point over today's defaults (OUT/points.tsv)

Every run is a `sinar run` of a table's script moved into a training room, with the trial's
controller parameters in its `[controller]` table and the trial's robot in the room's file.
Needs optuna and matplotlib (sweeps/calibration/requirements.txt) and a release `sinar`
(`cargo build --release -p sinar`, or SINAR_BIN).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(HERE.parent))
import analyse  # noqa: E402  (sweeps/analyse.py: the study's statistics)
EXPERIMENTS = REPO / "experiments"

# The training rooms (PROTOCOL.md, "Rooms").
TRAINING_SEED = 1
ROOMS = 6
RUNGS = [2, 4, 6]  # rooms per rung
REPLICATES = 2
TABLES = {"4.1": "corridor", "5.1": "rich", "5.2": "rich"}
SAMPLER_SEED = 0
STARTUP_TRIALS = 40

THESIS = {
    "4.1": {"collisions": 72.16, "captures": 47.8, "monotonies": 5.66},
    "5.1": {"collisions": 444.9, "attractive_contacts": 317.63, "monotonies": 0.36},
    "5.2": {"collisions": 71.66, "attractive_contacts": 384.22, "monotonies": 1.28},
}


def sinar_bin() -> Path:
    if os.environ.get("SINAR_BIN"):
        return Path(os.environ["SINAR_BIN"])
    meta = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=REPO, capture_output=True, text=True, check=True,
    )
    return Path(json.loads(meta.stdout)["target_directory"]) / "release" / "sinar"


def room_path(out: Path, family: str, index: int) -> Path:
    """A training room: the files committed beside this script, drawn once by `prepare`."""
    return HERE / "rooms" / f"{family}-s{TRAINING_SEED}" / f"{family}-s{TRAINING_SEED}-{index:03}.toml"


def prepare(out: Path) -> None:
    for family in sorted(set(TABLES.values())):
        folder = HERE / "rooms" / f"{family}-s{TRAINING_SEED}"
        if folder.is_dir():
            sys.exit(f"{folder} exists: the training rooms are drawn once and kept")
        subprocess.run(
            [str(sinar_bin()), "rooms", family, "--count", str(ROOMS), "--seed",
             str(TRAINING_SEED), "-o", str(folder)],
            check=True,
        )
    for family in sorted(set(TABLES.values())):
        for k in range(ROOMS):
            if not room_path(out, family, k).is_file():
                sys.exit(f"{room_path(out, family, k)}: not drawn (the room names changed?)")


# ---- the search space (PROTOCOL.md, "The search space") ----

def suggest(trial) -> dict:
    return {
        "robot.range": trial.suggest_float("robot.range", 40.0, 100.0),
        "robot.noise_sigma": trial.suggest_categorical("robot.noise_sigma", [3.0, 6.0]),
        "target_removal": trial.suggest_categorical("target_removal", ["before_frame", "after_frame"]),
        "wiring.sensors_per_column": trial.suggest_int("wiring.sensors_per_column", 2, 7),
        "proximity.weight_init_max": trial.suggest_float("proximity.weight_init_max", 0.07, 1.0, log=True),
        "proximity.modulator": trial.suggest_categorical("proximity.modulator", ["exponential", "gaussian"]),
        "contact.learning": trial.suggest_categorical("contact.learning", ["every_iteration", "first_iteration"]),
        "actuator.learning_inputs": trial.suggest_categorical("actuator.learning_inputs", ["all", "contact_column", "innate"]),
        "attraction.beta": trial.suggest_categorical("attraction.beta", [1.01, 1.1]),
        "reasoning_control.y_a": trial.suggest_float("reasoning_control.y_a", 0.02, 0.4, log=True),
        "reasoning_control.y_b": trial.suggest_float("reasoning_control.y_b", 0.02, 0.4, log=True),
        "reasoning_control.psi_bar_fraction": trial.suggest_float("reasoning_control.psi_bar_fraction", 0.3, 0.8),
        "reasoning_control.v_bar_fraction": trial.suggest_float("reasoning_control.v_bar_fraction", 0.6, 0.98),
    }


# Today's defaults as a point of the space (the study's first trial, enqueued).
DEFAULTS = {
    "robot.range": 70.0,
    "robot.noise_sigma": 6.0,
    "target_removal": "after_frame",
    "wiring.sensors_per_column": 3,
    "proximity.weight_init_max": 0.07,
    "proximity.modulator": "exponential",
    "contact.learning": "every_iteration",
    "actuator.learning_inputs": "innate",
    "attraction.beta": 1.01,
    "reasoning_control.y_a": 0.04,
    "reasoning_control.y_b": 0.04,
    "reasoning_control.psi_bar_fraction": 0.55,
    "reasoning_control.v_bar_fraction": 0.93,
}


def toml_value(v) -> str:
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(v)


def controller_overrides(params: dict) -> dict[str, object]:
    """The trial's controller parameters by dotted path (the robot's and the world's left
    out), PI's initial weights as the range [0, max]."""
    overrides = {}
    for key, value in params.items():
        if key.startswith("robot.") or key == "target_removal":
            continue
        if key == "proximity.weight_init_max":
            key, value = "proximity.weight_init", [0.0, value]
        overrides[key] = value
    return overrides


def controller_lines(params: dict) -> list[str]:
    return [f"{key} = {toml_value(value)}" for key, value in controller_overrides(params).items()]


def room_text(out: Path, family: str, index: int, params: dict) -> str:
    """The training room with the trial's robot (its range and noise) and target removal."""
    text = room_path(out, family, index).read_text()
    has_robot = "robot" in tomllib.loads(text)
    lines, section = [], None
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("["):
            section = stripped
        if section is None and stripped.startswith("target_removal"):
            continue
        if section == "[robot]" and stripped.split("=")[0].strip() in ("range", "noise_sigma"):
            continue
        lines.append(line)
        if stripped == "[robot]":
            lines += robot_lines(params)
    if not has_robot:
        lines += ["", "[robot]", *robot_lines(params)]
    # Top-level keys come before the first table.
    first_table = next(i for i, l in enumerate(lines) if l.strip().startswith("["))
    lines.insert(first_table, f'target_removal = "{params["target_removal"]}"')
    text = "\n".join(lines) + "\n"
    parsed = tomllib.loads(text)
    assert parsed["robot"]["range"] == params["robot.range"]
    assert parsed["target_removal"] == params["target_removal"]
    return text


def robot_lines(params: dict) -> list[str]:
    return [f"range = {toml_value(params['robot.range'])}",
            f"noise_sigma = {toml_value(params['robot.noise_sigma'])}"]


def script_text(table: str, room: Path, params: dict, name: str) -> str:
    """The table's script moved into `room`, with the trial's controller parameters."""
    source = (EXPERIMENTS / f"table-{table}.toml").read_text()
    out, in_table = [], False
    for line in source.splitlines():
        stripped = line.strip()
        in_table = in_table or stripped.startswith("[")
        if stripped.startswith("name =") and not in_table:
            line = f'name = "{name}"'
        if stripped.startswith("environment ="):
            line = f"environment = {json.dumps(str(room))}"
        out.append(line)
    assert "[controller]" not in source, f"table-{table}.toml already has a [controller] table"
    first_table = next(i for i, l in enumerate(out) if l.strip().startswith("["))
    controller = ["[controller]", *controller_lines(params), ""]
    out[first_table:first_table] = controller
    text = "\n".join(out) + "\n"
    tomllib.loads(text)
    return text


@dataclass
class Job:
    table: str
    room: int
    script: Path
    out: Path


def run_job(job: Job) -> Job:
    done = job.out / job.script.stem / "summary.json"
    if not done.is_file():
        subprocess.run(
            [str(sinar_bin()), "run", str(job.script), "-o", str(job.out), "--replicates",
             str(REPLICATES), "--jobs", "1", "--no-pictures", "-q", "--resume"],
            check=True, stdout=subprocess.DEVNULL,
        )
    return job


def trial_dir(out: Path, number: int) -> Path:
    return out / "trials" / f"trial-{number:04}"


def run_rooms(out: Path, number: int, params: dict, rooms: range, workers: int) -> None:
    base = trial_dir(out, number)
    jobs = []
    for table, family in TABLES.items():
        for k in rooms:
            name = f"t{table.replace('.', '')}-room-{k}"
            room = base / "rooms" / f"{family}-{k}.toml"
            room.parent.mkdir(parents=True, exist_ok=True)
            room.write_text(room_text(out, family, k, params))
            script = base / "scripts" / f"{name}.toml"
            script.parent.mkdir(parents=True, exist_ok=True)
            script.write_text(script_text(table, room, params, name))
            jobs.append(Job(table, k, script, base / "runs"))
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        list(pool.map(run_job, jobs))


def phase_counts(out: Path, number: int, table: str, rooms: range) -> list[dict]:
    """Each finished run's counts in the table's reference phase."""
    runs = []
    for k in rooms:
        folder = trial_dir(out, number) / "runs" / f"t{table.replace('.', '')}-room-{k}"
        for summary in sorted(folder.glob("run-*/summary.json")):
            data = json.loads(summary.read_text())
            phase = data["phases"][-1]
            counts = dict(phase["total"])
            counts["good"] = phase["collisions_stabilised"] and phase["captures_continued"]
            runs.append(counts)
    return runs


def mann_whitney_p(a: list[float], b: list[float]) -> float:
    """Two-sided Mann-Whitney p by the normal approximation with tie and continuity corrections
    (sweeps/analyse.py's, the lab's `asymptotic` method); 1 when a side has no runs."""
    p = analyse.mann_whitney_p(a, b)
    return 1.0 if math.isnan(p) else min(p, 1.0)


def figures(out: Path, number: int, rooms: range) -> dict:
    """The objective, the constraints and every cell, over the runs in `rooms`."""
    runs = {t: phase_counts(out, number, t, rooms) for t in TABLES}
    mean = lambda t, m: sum(r[m] for r in runs[t]) / max(len(runs[t]), 1)
    cells = {}
    for t, metrics in THESIS.items():
        for m, thesis in metrics.items():
            cells[f"{t} {m}"] = mean(t, m)
    fit = sum(abs(math.log((cells[f"{t} {m}"] + 1) / (th + 1)))
              for t, ms in THESIS.items() for m, th in ms.items()) / 9
    share = sum(r["good"] for r in runs["4.1"]) / max(len(runs["4.1"]), 1)
    c51, c52 = mean("5.1", "collisions"), mean("5.2", "collisions")
    a51, a52 = mean("5.1", "attractive_contacts"), mean("5.2", "attractive_contacts")
    cut = c51 / c52 if c52 > 0 else float("inf")
    p = mann_whitney_p([r["collisions"] for r in runs["5.1"]], [r["collisions"] for r in runs["5.2"]])
    constraints = [0.7 - share, 3.0 - min(cut, 1e6), (a51 - a52) / (a51 + 1), p - 0.01]
    return {"fit": fit, "constraints": constraints, "cells": cells, "claim1_share": share,
            "cut": cut, "p": p, "runs": sum(len(v) for v in runs.values())}


def objective_for(out: Path, workers: int):
    import optuna

    def objective(trial):
        params = suggest(trial)
        started = time.time()
        result = None
        for rung, count in enumerate(RUNGS):
            run_rooms(out, trial.number, params, range(count), workers)
            result = figures(out, trial.number, range(count))
            trial.set_user_attr(f"rung{rung + 1}", result)
            trial.set_user_attr("constraints", result["constraints"])
            trial.set_user_attr("seconds", time.time() - started)
            if rung + 1 < len(RUNGS):
                trial.report(result["fit"], count)
                if trial.should_prune():
                    raise optuna.TrialPruned()
        return result["fit"]

    return objective


def constraints(trial):
    return trial.user_attrs.get("constraints", [1.0, 1.0, 1.0, 1.0])


def study(out: Path):
    import optuna

    sampler = optuna.samplers.TPESampler(
        multivariate=True, group=True, n_startup_trials=STARTUP_TRIALS, seed=SAMPLER_SEED,
        constraints_func=constraints,
    )
    pruner = optuna.pruners.SuccessiveHalvingPruner(min_resource=1, reduction_factor=3)
    return optuna.create_study(
        study_name="calibration", storage=f"sqlite:///{out / 'study.db'}", sampler=sampler,
        pruner=pruner, direction="minimize", load_if_exists=True,
    )


def run(out: Path, trials: int, workers: int, deadline: float | None) -> None:
    import optuna

    s = study(out)
    if not s.trials:
        s.enqueue_trial(DEFAULTS)
    # A trial left running by a sitting that was stopped is recorded as failed (its runs are
    # kept; a new trial is drawn in its place).
    for t in s.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        s._storage.set_trial_state_values(t._trial_id, optuna.trial.TrialState.FAIL)
    objective = objective_for(out, workers)
    while len(s.trials) < trials:
        if deadline is not None and time.time() > deadline:
            print("deadline reached; resume with the same command", file=sys.stderr)
            break
        s.optimize(objective, n_trials=1, catch=(subprocess.CalledProcessError,))
        t = s.trials[-1]
        print(f"trial {t.number}: {t.state.name} value={t.value} "
              f"seconds={t.user_attrs.get('seconds', 0):.0f}", file=sys.stderr, flush=True)


def time_one(out: Path, workers: int) -> None:
    started = time.time()
    run_rooms(out, 9999, DEFAULTS, range(ROOMS), workers)
    result = figures(out, 9999, range(ROOMS))
    print(json.dumps({"seconds": time.time() - started, **result}, indent=1))


def report(out: Path, dest: Path) -> None:
    import optuna
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = study(out)
    rows = []
    names = list(DEFAULTS)
    cells = [f"{t} {m}" for t, ms in THESIS.items() for m in ms]
    for t in s.trials:
        last = None
        for rung in (3, 2, 1):
            if f"rung{rung}" in t.user_attrs:
                last = (rung, t.user_attrs[f"rung{rung}"])
                break
        row = {"trial": t.number, "state": t.state.name, "rung": last[0] if last else 0,
               "fit": last[1]["fit"] if last else "", "feasible": ""}
        if last:
            row["feasible"] = all(c <= 0 for c in last[1]["constraints"])
            row["claim1_share"] = last[1]["claim1_share"]
            row["cut"] = last[1]["cut"]
            row["p"] = last[1]["p"]
            for c in cells:
                row[c] = last[1]["cells"][c]
        row["seconds"] = t.user_attrs.get("seconds", "")
        for n in names:
            row[n] = t.params.get(n, "")
        rows.append(row)
    dest.mkdir(parents=True, exist_ok=True)
    columns = ["trial", "state", "rung", "fit", "feasible", "claim1_share", "cut", "p", *cells,
               "seconds", *names]
    with open(dest / "trials.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in columns})

    fig, ax = plt.subplots(figsize=(10, 5))
    for rung, marker in ((1, "."), (2, "x"), (3, "o")):
        for feasible, colour in ((False, "#999999"), (True, "#1f4fd0")):
            pts = [(r["trial"], r["fit"]) for r in rows
                   if r["rung"] == rung and r["feasible"] == feasible]
            if pts:
                ax.scatter(*zip(*pts), s=18, marker=marker, color=colour,
                           label=f"rung {rung} ({'feasible' if feasible else 'infeasible'})")
    best, best_so_far = math.inf, []
    for r in rows:
        if r["rung"] == 3 and r["feasible"] is True and r["fit"] < best:
            best = r["fit"]
        best_so_far.append((r["trial"], best if best < math.inf else float("nan")))
    ax.plot(*zip(*best_so_far), color="#d02020", label="best feasible so far (rung 3)")
    ax.set_xlabel("trial")
    ax.set_ylabel("fit (mean |ln ratio| of the nine calibration cells)")
    ax.set_title("Calibration study: objective by trial (training rooms)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(dest / "progress.png", dpi=110)

    complete = [t for t in s.trials if t.state == optuna.trial.TrialState.COMPLETE]
    if len(complete) >= 10:
        importances = optuna.importance.get_param_importances(
            s, evaluator=optuna.importance.FanovaImportanceEvaluator(seed=0))
        fig, ax = plt.subplots(figsize=(9, 5))
        keys = list(importances)[::-1]
        ax.barh(keys, [importances[k] for k in keys], color="#1f4fd0")
        ax.set_xlabel("fANOVA importance for the fit (trials that finished rung 3)")
        ax.set_title(f"What matters ({len(complete)} complete trials)")
        fig.tight_layout()
        fig.savefig(dest / "importances.png", dpi=110)
    feasible = [r for r in rows if r["rung"] == 3 and r["feasible"] is True]
    feasible.sort(key=lambda r: r["fit"])
    with open(dest / "best.json", "w") as f:
        json.dump(feasible[:5], f, indent=1, default=str)
    print(f"{len(rows)} trials, {len(complete)} complete, {len(feasible)} feasible at rung 3")
    for r in feasible[:5]:
        print(r["trial"], round(r["fit"], 3), {n: r[n] for n in names})


def point(out: Path, name: str, settings: list[str], workers: int) -> None:
    """One point outside the study: today's defaults with KEY=VALUE changes (values as TOML),
    on all six training rooms; appended to OUT/points.tsv. Exploration, not a trial."""
    params = dict(DEFAULTS)
    for setting in settings:
        key, _, value = setting.partition("=")
        params[key] = tomllib.loads(f"v = {value}")["v"]
    number = 10000 + sum(1 for _ in (out / "trials").glob("trial-1????")) if (out / "trials").is_dir() else 10000
    run_rooms(out, number, params, range(ROOMS), workers)
    result = figures(out, number, range(ROOMS))
    line = "\t".join([name, " ".join(settings) or "-", f"{result['fit']:.3f}",
                      str(all(c <= 0 for c in result["constraints"])),
                      f"{result['claim1_share']:.2f}", f"{result['cut']:.2f}", f"{result['p']:.4f}",
                      *(f"{v:.1f}" for v in result["cells"].values())])
    with open(out / "points.tsv", "a") as f:
        f.write(line + "\n")
    print(line)


def heldout(out: Path, number: int, dest: Path) -> None:
    """The sweep of the held-out check: every script of the thesis under today's defaults and
    under trial `number`'s values (PROTOCOL.md, "Held-out check and the defaults")."""
    s = study(out)
    params = s.trials[number].params
    scripts = ", ".join(json.dumps(f"../../experiments/{p.name}")
                        for p in sorted(EXPERIMENTS.glob("*.toml"), key=experiment_order))
    controller = {}
    for key, value in controller_overrides(params).items():
        table, name = key.split(".", 1)
        controller.setdefault(table, {})[name] = value
    inline = lambda d: "{ " + ", ".join(f"{k} = {inline(v) if isinstance(v, dict) else toml_value(v)}"
                                        for k, v in d.items()) + " }"
    environment = {"target_removal": params["target_removal"],
                   "robot": {"range": params["robot.range"], "noise_sigma": params["robot.noise_sigma"]}}
    text = f"""# The calibration study's held-out check: written by sweeps/calibration/calibrate.py heldout
# (do not edit by hand). Trial {number}'s values over every script of the thesis at full scale;
# then `sinar reproduce --experiments OUT/calibration-heldout/trial-{number} --rooms 20
# --no-printed --resume` (docs/readings-study.md, section 9).
name = "calibration-heldout"
description = "The calibration study's chosen values (trial {number}), every script of the thesis."
scripts = [{scripts}]

# Today's defaults need no condition here: they are `sinar reproduce --rooms 20` itself.
[[condition]]
name = "trial-{number}"
controller = {inline(controller)}
environment = {inline(environment)}
"""
    dest.write_text(text)
    print(f"wrote {dest}")


def experiment_order(path: Path):
    name = path.stem
    return (0 if name.startswith("ch") else 1, name)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("prepare", "time", "run", "report", "heldout", "point"):
        p = sub.add_parser(name)
        p.add_argument("out", type=Path)
        if name == "point":
            p.add_argument("name")
            p.add_argument("settings", nargs="*", help="KEY=VALUE over today's defaults")
        if name == "heldout":
            p.add_argument("trial", type=int)
            p.add_argument("--dest", type=Path, default=HERE / "heldout.toml")
        if name == "run":
            p.add_argument("--trials", type=int, default=300)
            p.add_argument("--minutes", type=float, default=None,
                           help="stop starting trials after this many minutes")
        if name in ("run", "time", "point"):
            p.add_argument("--workers", type=int, default=2)
        if name == "report":
            p.add_argument("--dest", type=Path, default=HERE)
    a = parser.parse_args()
    out = a.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    if a.command == "prepare":
        prepare(out)
    elif a.command == "time":
        time_one(out, a.workers)
    elif a.command == "run":
        deadline = time.time() + a.minutes * 60 if a.minutes else None
        run(out, a.trials, a.workers, deadline)
    elif a.command == "point":
        point(out, a.name, a.settings, a.workers)
    elif a.command == "heldout":
        heldout(out, a.trial, a.dest)
    else:
        report(out, a.dest)


if __name__ == "__main__":
    main()
