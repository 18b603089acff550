#!/usr/bin/env python3
"""One of the thesis's proposed extensions against the default controller, side by side.

The extensions (docs/model.md section 17, docs/extensions.md) are controller parameters like any
other, so a comparison is a two-condition sweep: the bundled experiment script as it is, and the
same script with the extension switched on, on the same seeds (replicate r of both conditions
starts from the same seeds and start poses). This example writes that sweep, runs it through
``sinar.lab.sweep``, prints the medians and the paired differences, and (with ``--plot``) draws
box plots of collisions and captures and the mean learning curves of both conditions.

    .venv/bin/python python/examples/extension_vs_default.py --extension symmetric \\
        --table 5.2 --replicates 8 --scale 0.2 --plot extension.png

``--plot`` needs matplotlib (``.venv/bin/pip install matplotlib``).
"""

from __future__ import annotations

import argparse
import csv
import statistics
import tempfile
from pathlib import Path

import sinar
import sinar.lab

EXTENSIONS = {
    "symmetric": "{ extensions = { symmetric_learning = { enabled = true } } }",
    "memory": "{ extensions = { monotony_memory = { enabled = true } } }",
    "evolved": "{ extensions = { evolved_control = { enabled = true } } }",
}


def sweep_text(script: Path, extension: str) -> str:
    return "\n".join(
        [
            f'name = "{extension}-vs-default"',
            f"scripts = [{str(script)!r}]".replace("'", '"'),
            'baseline = "default"',
            "",
            "[[condition]]",
            'name = "default"',
            "",
            "[[condition]]",
            f'name = "{extension}"',
            f"controller = {EXTENSIONS[extension]}",
            "",
        ]
    )


def cumulative(run: Path, kind: str, first: int, points: list[int]) -> list[int]:
    """How many events of `kind` happened by each of `points` iterations into the phase."""
    times = []
    with open(run / "events.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["kind"] == kind and int(row["iteration"]) >= first:
                times.append(int(row["iteration"]) - first + 1)
    return [sum(t <= p for t in times) for p in points]


def curves(directory: Path, condition: str, script: str) -> dict[str, list[float]]:
    import json

    runs = sorted((directory / condition / script).glob("run-*"))
    out: dict[str, list[float]] = {}
    for kind in ("repulsive", "capture"):
        per_run = []
        for run in runs:
            phase = json.loads((run / "summary.json").read_text())["phases"][-1]
            first, last = phase["first_iteration"], phase["last_iteration"]
            points = [round(first - 1 + (last - first + 1) * i / 50) - first + 1 for i in range(51)]
            per_run.append(cumulative(run, kind, first, points))
            out["x"] = points
        out[kind] = [statistics.mean(column) for column in zip(*per_run)]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--extension", choices=sorted(EXTENSIONS), default="symmetric")
    parser.add_argument("--table", default="5.2", help="the thesis table, e.g. 5.2 or 6.2")
    parser.add_argument("--replicates", type=int, default=8)
    parser.add_argument("--scale", type=float, default=0.2)
    parser.add_argument("--out", default="out/examples")
    parser.add_argument("--plot", type=Path, help="write the picture here (needs matplotlib)")
    args = parser.parse_args()

    script = sinar.experiments_dir() / f"table-{args.table}.toml"
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{args.extension}-vs-default.toml"
        path.write_text(sweep_text(script, args.extension))
        df = sinar.lab.sweep(path, replicates=args.replicates, scale=args.scale, out=args.out,
                             pictures=False)
    directory = Path(args.out) / f"{args.extension}-vs-default"
    wide = df.pivot_table(index=["condition", "replicate"], columns="metric", values="value")
    print(f"Table {args.table}, {args.replicates} paired runs at scale {args.scale}:")
    for metric in ("collisions", "captures", "monotonies"):
        base = wide.loc["default"][metric]
        other = wide.loc[args.extension][metric]
        better = int((other < base).sum())
        worse = int((other > base).sum())
        print(
            f"  {metric:<11} median default {base.median():g}, {args.extension} {other.median():g}"
            f" (the extension lower in {better}, higher in {worse} of {len(base)} pairs)"
        )
    if args.plot:
        plot(args, wide, directory)


def plot(args, wide, directory: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    conditions = ["default", args.extension]
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    for ax, metric in zip(axes[:2], ("collisions", "captures")):
        ax.boxplot([wide.loc[c][metric] for c in conditions], tick_labels=conditions)
        ax.set_title(f"{metric} per run")
    ax = axes[2]
    for condition, colour in zip(conditions, ("#555555", "#1f77b4")):
        c = curves(directory, condition, f"table-{args.table}")
        ax.plot(c["x"], c["repulsive"], color=colour, label=f"{condition} collisions")
        ax.plot(c["x"], c["capture"], color=colour, ls="--", label=f"{condition} captures")
    ax.set_xlabel("iteration of the counted phase")
    ax.set_title("mean accumulated events")
    ax.legend(fontsize=7)
    fig.suptitle(f"Table {args.table}: {args.extension} against the default controller")
    fig.tight_layout()
    fig.savefig(args.plot, dpi=110)
    print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
