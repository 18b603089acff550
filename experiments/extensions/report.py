#!/usr/bin/env python3
"""The extensions against the default controller, run and reported in one command.

    python3 experiments/extensions/report.py [--sinar target/release/sinar] [--out out/extensions]

1. Runs the three sweeps of this folder (`sinar sweep ... --resume`): every table each extension
   applies to, full length, the thesis's replicate counts, paired seeds.
2. Runs the same experiments in rooms drawn from the text (`sinar reproduce --rooms N
   --controller ...`, the default controller and each extension, `--resume`).
3. Writes docs/extensions/: box plots by condition, learning curves, and results.md with every
   comparison (medians, quartiles, the two-sided Mann-Whitney U test and the paired Wilcoxon
   signed-rank test) and the mechanisms' own counts from each run's controller.json.

Needs numpy, scipy and matplotlib (experiments/extensions/requirements.txt). `--no-run` only
reports on runs already made.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent

# Each sweep's conditions, baseline first, as its file lists them.
SWEEPS = {
    "symmetric": ["default", "symmetric", "symmetric-repulsive"],
    "memory": ["default", "memory", "memory+timer"],
    "evolved": ["default", "evolved"],
}
# The tables each extension applies to (the sweeps' scripts).
TABLES = {
    "symmetric": ["4.1", "5.1", "5.2", "6.1", "6.2", "6.3", "6.4", "6.5", "6.6", "6.7"],
    "memory": ["4.1", "5.1", "5.2", "6.1", "6.2", "6.3", "6.5", "6.6", "6.7"],
    "evolved": ["5.2", "6.2", "6.3", "6.5", "6.6", "6.7"],
}
METRICS = [
    ("collisions", "collisions"),
    ("captures", "captures"),
    ("monotonies", "monotonies"),
    ("last_collision", "iterations to the last collision"),
]
COLOURS = ["#555555", "#1f77b4", "#d62728", "#2ca02c"]
CURVE_POINTS = 200


# A diagnostic sweep beside the comparisons: its runs carry the count of collisions with RR
# firing on both halves (the comparisons' runs may predate that count).
CORNERS = "symmetric-corners"
CORNER_TABLES = ["4.1", "5.2", "6.2"]


def run_sweeps(sinar: str, out: Path) -> None:
    for name in [*SWEEPS, CORNERS]:
        sweep = HERE / f"{name}.toml"
        cmd = [sinar, "sweep", str(sweep), "-o", str(out), "--resume", "-q"]
        print("+", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)


def run_rooms(sinar: str, out: Path, rooms: int, replicates: int) -> None:
    union = sorted({t for tables in TABLES.values() for t in tables}, key=table_key)
    for condition, tables in [("default", union)] + [(n, TABLES[n]) for n in SWEEPS]:
        target = out / condition
        cmd = [sinar, "reproduce", "--rooms", str(rooms), "--room-replicates", str(replicates),
               "--rooms-only", "--resume", "-q", "-o", str(target),
               "--report", str(out / f"{condition}.md"),
               "--controller", str(HERE / f"{condition}.controller.toml")]
        for t in tables:
            cmd += ["--only", f"table-{t}"]
        print("+", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)


def table_key(table: str) -> tuple[int, int]:
    major, minor = table.split(".")
    return int(major), int(minor)


def reference_phase(summary: dict) -> dict:
    """The phase a table counts: the last one (the test phase of chapter 6)."""
    return summary["phases"][-1]


def run_record(run: Path) -> dict | None:
    """One run's figures in its reference phase, and the controllers' counts."""
    summary_path = run / "summary.json"
    if not summary_path.exists():
        return None
    summary = json.loads(summary_path.read_text())
    phase = reference_phase(summary)
    first, last = phase["first_iteration"], phase["last_iteration"]
    total = phase["total"]
    collisions, captures = [], []
    with open(run / "events.csv", newline="") as f:
        for row in csv.DictReader(f):
            it = int(row["iteration"])
            if first <= it <= last:
                if row["kind"] == "repulsive":
                    collisions.append(it - first + 1)
                elif row["kind"] == "capture":
                    captures.append(it - first + 1)
    record = {
        "collisions": total["collisions"],
        "captures": total["captures"],
        "monotonies": total["monotonies"],
        "last_collision": collisions[-1] if collisions else 0,
        "length": last - first + 1,
        "collision_times": collisions,
        "capture_times": captures,
        "stabilised": bool(phase.get("collisions_stabilised")),
    }
    record.update(controller_counts(run, phase["phase"]))
    return record


def controller_counts(run: Path, phase: str) -> dict:
    """Diagnostics summed over the run's controllers at the end of `phase` (one file per robot
    when a phase has several, `controller.json` otherwise)."""
    counts: dict = defaultdict(int)
    paths = sorted(run.glob(f"controller-{phase}-*.json")) or [run / "controller.json"]
    for path in paths:
        if not path.exists():
            continue
        brain = json.loads(path.read_text())["controller"]
        d = brain["diagnostics"]
        counts["iterations"] += d["iterations"]
        counts["whole_run_monotonies"] += d["monotonies"]
        counts["repulsive_contacts"] += d["repulsive_contacts"]
        c = d.get("contacts", {})
        counts["recognised"] += c.get("repulsive_with_rr_firing", 0)
        counts["turned_away"] += c.get("repulsive_with_turn_away", 0)
        counts["recognised_without_turn"] += c.get("repulsive_recognised_without_turn", 0)
        counts["both_sides"] += c.get("repulsive_with_rr_firing_both_sides", 0)
        counts["control_runs"] += sum(d.get("control_branches", [0]))
        counts["risky_branch"] += d.get("control_branches", [0])[0]
        for key, value in (d.get("extensions") or {}).items():
            counts[key] += value
        evolved = brain.get("evolved_control")
        if evolved and evolved.get("history"):
            history = evolved["history"]
            counts["evolved_robots"] += 1
            counts["first_best"] += history[0]["best_fitness"]
            counts["last_best"] += history[-1]["best_fitness"]
            counts["first_mean"] += history[0]["mean_fitness"]
            counts["last_mean"] += history[-1]["mean_fitness"]
            genes = evolved["best"][0]["genes"]
            counts["best_theta"] += sum(g[0] for g in genes) / len(genes)
            counts["best_phi"] += sum(g[1] for g in genes) / len(genes)
    return counts


def load_sweep(out: Path, name: str, conditions=None, tables=None) -> dict:
    """condition → table → replicate → record."""
    root = out / f"extensions-{name}"
    data: dict = {}
    for condition in conditions or SWEEPS[name]:
        data[condition] = {}
        for table in tables or TABLES[name]:
            runs = {}
            for run in sorted((root / condition / f"table-{table}").glob("run-*")):
                record = run_record(run)
                if record is not None:
                    runs[int(run.name.split("-")[1])] = record
            data[condition][table] = runs
    return data


def load_rooms(out: Path) -> dict:
    """condition → table → (room, replicate) → record, for the drawn rooms."""
    data: dict = {}
    for condition in ["default", *SWEEPS]:
        data[condition] = defaultdict(dict)
        for room_dir in sorted((out / condition).glob("table-*.room-*")):
            table = room_dir.name.split(".room-")[0].removeprefix("table-")
            room = int(room_dir.name.split(".room-")[1])
            for run in sorted(room_dir.glob("run-*")):
                record = run_record(run)
                if record is not None:
                    data[condition][table][(room, int(run.name.split("-")[1]))] = record
    return data


def quartiles(values: list[float]) -> tuple[float, float, float]:
    q1, q2, q3 = np.percentile(values, [25, 50, 75])
    return float(q1), float(q2), float(q3)


def fmt(x: float) -> str:
    if x == int(x):
        return f"{int(x):,}"
    return f"{x:,.1f}"


def fmt_p(p: float | None) -> str:
    if p is None or math.isnan(p):
        return "—"
    return "<0.001" if p < 0.001 else f"{p:.3f}"


def compare(base: dict, other: dict, metric: str) -> dict:
    """Medians and both tests on the runs the two conditions share (paired by key)."""
    keys = sorted(set(base) & set(other))
    a = [base[k][metric] for k in keys]
    b = [other[k][metric] for k in keys]
    result = {"n": len(keys), "base": a, "other": b, "p_mw": None, "p_w": None}
    if len(keys) >= 2:
        if a != b and len(set(a + b)) > 1:
            result["p_mw"] = float(stats.mannwhitneyu(a, b, alternative="two-sided").pvalue)
        diffs = [y - x for x, y in zip(a, b)]
        if any(diffs):
            result["p_w"] = float(stats.wilcoxon(a, b, zero_method="wilcox").pvalue)
        else:
            result["p_w"] = 1.0
    return result


def verdict(c: dict) -> str:
    """Lower, higher or no difference at the 5% level of the paired test."""
    if c["p_w"] is None or c["p_w"] >= 0.05:
        return "="
    return "↓" if np.median(c["other"]) < np.median(c["base"]) or (
        np.median(c["other"]) == np.median(c["base"]) and np.mean(c["other"]) < np.mean(c["base"])
    ) else "↑"


def comparison_table(data: dict, conditions: list[str], tables: list[str], label) -> list[str]:
    lines = []
    for condition in conditions[1:]:
        lines += [f"#### `{condition}` against `default`", "",
                  "| table | n | " + " | ".join(
                      f"{title}: default / {condition} (p MW, p W)" for _, title in METRICS) + " |",
                  "|---|---:|" + "---|" * len(METRICS)]
        for table in tables:
            base, other = data["default"].get(table, {}), data[condition].get(table, {})
            cells = []
            n = 0
            for metric, _ in METRICS:
                c = compare(base, other, metric)
                n = c["n"]
                if not n:
                    cells.append("—")
                    continue
                _, ma, _ = quartiles(c["base"])
                _, mb, _ = quartiles(c["other"])
                cells.append(f"{fmt(ma)} / **{fmt(mb)}** {verdict(c)} ({fmt_p(c['p_mw'])}, {fmt_p(c['p_w'])})")
            lines.append(f"| {label(table)} | {n} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def tally(data: dict, conditions: list[str], tables: list[str]) -> list[str]:
    lines = ["| condition | " + " | ".join(f"{title} ↓ / = / ↑" for _, title in METRICS) + " |",
             "|---|" + "---|" * len(METRICS)]
    for condition in conditions[1:]:
        cells = []
        for metric, _ in METRICS:
            marks = [verdict(compare(data["default"].get(t, {}), data[condition].get(t, {}), metric))
                     for t in tables if data[condition].get(t)]
            cells.append(f"{marks.count('↓')} / {marks.count('=')} / {marks.count('↑')}")
        lines.append(f"| `{condition}` | " + " | ".join(cells) + " |")
    return lines + [""]


# Per sweep, the measures of its mechanism per table: (title, numerator, denominator, scale); a
# ratio of sums over the table's runs (and robots).
MECHANISM = {
    "symmetric": [
        ("collisions already turning away, %", "turned_away", "repulsive_contacts", 100),
        ("control runs in the risky branch, %", "risky_branch", "control_runs", 100),
    ],
    "memory": [
        ("monotonies per 100k iterations", "whole_run_monotonies", "iterations", 1e5),
        ("revisits per 100 looks", "memory_revisits", "memory_looks", 100),
        ("looks that stored a new pattern, %", "memory_stored", "memory_looks", 100),
    ],
    "evolved": [
        ("control runs in the risky branch, %", "risky_branch", "control_runs", 100),
        ("generations per robot", "generations", "evolved_robots", 1),
        ("best fitness, first generation, °", "first_best", "evolved_robots", 1),
        ("best fitness, last generation, °", "last_best", "evolved_robots", 1),
        ("mean fitness, first → last generation, °", ("first_mean", "last_mean"), "evolved_robots", 1),
        ("best individual's mean Θ_k, ϕ_k", ("best_theta", "best_phi"), "evolved_robots", 1),
    ],
}


def mechanism_table(name: str, data: dict, conditions: list[str], tables: list[str]) -> list[str]:
    """Each table's measures of the mechanism, per condition (whole runs, training included)."""
    measures = MECHANISM[name]
    lines = ["The mechanism, per table (ratios of sums over the table's runs, whole runs with "
             "their training phases, from each run's `controller.json`):", "",
             "| table | " + " | ".join(f"{title}: {' / '.join(conditions)}" for title, *_ in measures) + " |",
             "|---|" + "---|" * len(measures)]

    def ratio(runs, numerator, denominator, scale):
        below = sum(r.get(denominator, 0) for r in runs)
        if not below:
            return "—"
        keys = numerator if isinstance(numerator, tuple) else (numerator,)
        values = [scale * sum(r.get(k, 0) for r in runs) / below for k in keys]
        return (", " if "Θ" in numerator_title(numerator) else " → ").join(f"{v:.3g}" for v in values)

    for table in tables:
        cells = []
        for _, numerator, denominator, scale in measures:
            cells.append(" / ".join(
                ratio(list(data[c].get(table, {}).values()), numerator, denominator, scale)
                for c in conditions))
        lines.append(f"| {table} | " + " | ".join(cells) + " |")
    return lines + [""]


def numerator_title(numerator) -> str:
    """Pairs of genes are listed side by side; pairs of generations as a change."""
    return "Θ" if numerator == ("best_theta", "best_phi") else ""


def corners_section(out: Path) -> list[str]:
    data = load_sweep(out, CORNERS, ["default", "symmetric"], CORNER_TABLES)
    lines = ["## Symmetric learning: RR on both halves at a collision", "",
             f"`{CORNERS}.toml`: ten paired runs of Tables {', '.join(CORNER_TABLES)} "
             "(whole runs).", "",
             "| table | collisions (counted phase): default / symmetric | RR fired on both halves "
             "at a collision, %: default / symmetric | already turning away, %: default / symmetric |",
             "|---|---|---|---|"]
    for table in CORNER_TABLES:
        cells = []
        for key in ("collisions",):
            cells.append(" / ".join(fmt(float(np.median([r[key] for r in data[c][table].values()])))
                                    for c in ("default", "symmetric")))
        for numerator in ("both_sides", "turned_away"):
            cells.append(" / ".join(
                f"{100 * sum(r[numerator] for r in data[c][table].values()) / max(1, sum(r['repulsive_contacts'] for r in data[c][table].values())):.1f}"
                for c in ("default", "symmetric")))
        lines.append(f"| {table} | " + " | ".join(cells) + " |")
    return lines + [""]


def mechanism_counts(data: dict, conditions: list[str], tables: list[str]) -> list[str]:
    keys = [("repulsive_contacts", "repulsive contacts"),
            ("recognised", "RR firing at a contact"),
            ("recognised_without_turn", "RR firing, no turn (≤ 1°)"),
            ("both_sides", "RR firing on both halves"),
            ("turned_away", "already turning away"),
            ("symmetric_events", "mirrored events"),
            ("whole_run_monotonies", "monotonies"),
            ("monotonies_by_memory", "monotonies by the memory"),
            ("monotonies_by_timer", "monotonies by the timer"),
            ("memory_stored", "patterns stored"),
            ("memory_revisits", "revisits"),
            ("memory_recall_moved", "recalls that moved"),
            ("risky_branch", "risky branch (ψ > ψ̄) runs"),
            ("evaluations", "individuals evaluated"),
            ("generations", "generations")]
    lines = ["Sums over every run and robot of each condition (whole runs, training phases "
             "included), from each run's `controller.json`:", "",
             "| count | " + " | ".join(f"`{c}`" for c in conditions) + " |",
             "|---|" + "---:|" * len(conditions)]
    for key, title in keys:
        sums = [sum(r.get(key, 0) for t in tables for r in data[c].get(t, {}).values())
                for c in conditions]
        if any(sums):
            lines.append(f"| {title} | " + " | ".join(f"{s:,}" for s in sums) + " |")
    return lines + [""]


def box_plots(data: dict, conditions: list[str], tables: list[str], path: Path, title: str) -> None:
    fig, axes = plt.subplots(len(METRICS), len(tables), figsize=(2.1 * len(tables), 2.2 * len(METRICS)),
                             squeeze=False)
    for col, table in enumerate(tables):
        for row, (metric, label) in enumerate(METRICS):
            ax = axes[row][col]
            values = [[r[metric] for r in data[c].get(table, {}).values()] for c in conditions]
            parts = ax.boxplot(values, widths=0.6, patch_artist=True,
                               medianprops={"color": "black"}, flierprops={"markersize": 3})
            for patch, colour in zip(parts["boxes"], COLOURS):
                patch.set_facecolor(colour)
                patch.set_alpha(0.55)
            ax.set_xticks(range(1, len(conditions) + 1), [c.replace("symmetric-", "sym-") for c in conditions],
                          rotation=35, fontsize=6)
            ax.tick_params(axis="y", labelsize=6)
            if row == 0:
                ax.set_title(f"Table {table}", fontsize=8)
            if col == 0:
                ax.set_ylabel(label, fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def mean_curve(records: list[dict], key: str, length: int) -> np.ndarray:
    grid = np.linspace(0, length, CURVE_POINTS)
    curves = [np.searchsorted(np.array(r[key]), grid, side="right") for r in records]
    return grid, np.mean(curves, axis=0) if curves else np.zeros_like(grid)


def learning_curves(data: dict, conditions: list[str], tables: list[str], path: Path, title: str) -> None:
    cols = min(5, len(tables))
    rows = math.ceil(len(tables) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 2.4 * rows), squeeze=False)
    for i, table in enumerate(tables):
        ax = axes[i // cols][i % cols]
        for condition, colour in zip(conditions, COLOURS):
            records = list(data[condition].get(table, {}).values())
            if not records:
                continue
            length = records[0]["length"]
            grid, coll = mean_curve(records, "collision_times", length)
            _, capt = mean_curve(records, "capture_times", length)
            ax.plot(grid, coll, color=colour, lw=1.2, label=f"{condition} collisions")
            ax.plot(grid, capt, color=colour, lw=1.0, ls="--", label=f"{condition} captures")
        ax.set_title(f"Table {table}", fontsize=8)
        ax.tick_params(labelsize=6)
        ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _: f"{x / 1000:g}k"))
    for j in range(len(tables), rows * cols):
        axes[j // cols][j % cols].axis("off")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(conditions) * 2, fontsize=6, frameon=False)
    fig.suptitle(title + ": mean cumulative collisions (solid) and captures (dashed) in the counted phase",
                 fontsize=9)
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def rooms_section(rooms: dict, rooms_count: int, replicates: int, docs: Path) -> list[str]:
    lines = ["## Across rooms drawn from the text", "",
             f"Every table again in {rooms_count} rooms of each family (`sinar rooms`, seed 2, the "
             f"rooms of docs/reproduction.md's \"Across generated rooms\"), {replicates} runs per room, "
             "by `sinar reproduce --rooms --controller`. Runs are paired by room and replicate; "
             "the tests are over all room-runs of a table.", ""]
    for name in SWEEPS:
        conditions = ["default", name]
        subset = {c: rooms[c] for c in conditions}
        tables = [t for t in TABLES[name] if subset[name].get(t)]
        if not tables:
            continue
        lines += tally(subset, conditions, tables)
        lines += comparison_table(subset, conditions, tables, lambda t: f"{t} (rooms)")
        box_plots(subset, conditions, tables, docs / f"rooms-{name}-boxes.png",
                  f"{name} against default across drawn rooms")
        lines += [f"![{name} across rooms](extensions/rooms-{name}-boxes.png)", ""]
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sinar", default=str(REPO / "target/release/sinar"))
    parser.add_argument("--out", type=Path, default=REPO / "out/extensions")
    parser.add_argument("--rooms-out", type=Path, default=REPO / "out/extensions-rooms")
    parser.add_argument("--rooms", type=int, default=8)
    parser.add_argument("--room-replicates", type=int, default=3)
    parser.add_argument("--docs", type=Path, default=REPO / "docs/extensions")
    parser.add_argument("--no-run", action="store_true", help="report on the runs already made")
    parser.add_argument("--no-rooms", action="store_true", help="leave out the drawn rooms")
    args = parser.parse_args()
    if not args.no_run:
        run_sweeps(args.sinar, args.out)
        if not args.no_rooms:
            run_rooms(args.sinar, args.rooms_out, args.rooms, args.room_replicates)
    args.docs.mkdir(parents=True, exist_ok=True)
    lines = ["# Extensions against the default controller: every comparison", "",
             "Written by `python3 experiments/extensions/report.py`; docs/extensions.md reads it. "
             "Each cell: the median of the default controller / the extension's, ↓ or ↑ where the "
             "paired Wilcoxon signed-rank test finds a difference at the 5% level (= otherwise), "
             "then the two-sided Mann-Whitney U p and the Wilcoxon p. Counted in each table's "
             "counted phase (the test phase in chapter 6); \"iterations to the last collision\" "
             "is 0 in a run without one.", ""]
    for name, conditions in SWEEPS.items():
        data = load_sweep(args.out, name)
        tables = [t for t in TABLES[name] if data["default"].get(t)]
        lines += [f"## {name}", "", "How many tables move, by the paired test:", ""]
        lines += tally(data, conditions, tables)
        lines += comparison_table(data, conditions, tables, lambda t: t)
        lines += mechanism_table(name, data, conditions, tables)
        lines += mechanism_counts(data, conditions, tables)
        box_plots(data, conditions, tables, args.docs / f"{name}-boxes.png",
                  f"{name} against default (bundled rooms)")
        learning_curves(data, conditions, tables, args.docs / f"{name}-learning.png", name)
        lines += [f"![{name} box plots](extensions/{name}-boxes.png)", "",
                  f"![{name} learning curves](extensions/{name}-learning.png)", ""]
    if (args.out / f"extensions-{CORNERS}").exists():
        lines += corners_section(args.out)
    if not args.no_rooms:
        lines += rooms_section(load_rooms(args.rooms_out), args.rooms, args.room_replicates, args.docs)
    (args.docs.parent / "extensions-results.md").write_text("\n".join(lines))
    print(f"wrote {args.docs.parent / 'extensions-results.md'} and {args.docs}/", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
