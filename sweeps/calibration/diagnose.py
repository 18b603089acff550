#!/usr/bin/env python3
"""The mechanism behind each table's collisions, in the bundled room and across drawn rooms.

    diagnose.py OUT [--tables 4.1 5.1 ...]

OUT is a `sinar reproduce --rooms` output folder. For each experiment with a thesis table it
reads the bundled room's `summary.json` and each drawn room's (`<experiment>.room-KK`), and
prints, per experiment, the median over rooms of each room's mean collisions and of the run
diagnostics that explain them (docs/experiments.md, "Run diagnostics"): whether the contact's
RR neuron was firing (recognised), whether the learned turn already pointed away, how many RR
columns fire at once and how far what they see is, the actuator's mean weight, and the
reasoning control's ψ. Standard library only.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

DIAGNOSTICS = [
    ("repulsive_recognised_share", "recognised"),
    ("repulsive_turning_away_share", "turning away"),
    ("rr_firings_per_iteration", "RR firing columns"),
    ("rr_firing_within_10_share", "RR sees within 10"),
    ("actuator_mean_weight", "actuator weight"),
    ("psi_above_bar_share", "ψ > ψ̄"),
]


def phase_of(summary: dict) -> dict:
    phases = summary["phases"]
    return next((p for p in phases if p.get("is_reference_phase")), phases[-1])


def mean_of(phase: dict, name: str, key: str = "metrics"):
    for m in phase.get(key, []):
        if m["metric"] == name and m["values"]:
            return sum(m["values"]) / len(m["values"])
    return None


def describe(values: list[float]) -> str:
    values = [v for v in values if v is not None]
    if not values:
        return "—"
    if len(values) == 1:
        return f"{values[0]:.3g}"
    q = statistics.quantiles(values, n=4, method="inclusive")
    return f"{statistics.median(values):.3g} [{q[0]:.3g}, {q[2]:.3g}]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", type=Path)
    a = parser.parse_args()
    experiments = sorted(p.parent.name for p in a.out.glob("*/summary.json") if ".room-" not in p.parent.name)
    header = ["experiment", "where", "collisions", *[label for _, label in DIAGNOSTICS]]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for name in experiments:
        bundled = json.loads((a.out / name / "summary.json").read_text())
        if not bundled.get("reference"):
            continue
        rooms = sorted(a.out.glob(f"{name}.room-*/summary.json"))
        for where, files in (("bundled room", [a.out / name / "summary.json"]), (f"{len(rooms)} drawn rooms", rooms)):
            if not files:
                continue
            phases = [phase_of(json.loads(f.read_text())) for f in files]
            cells = [describe([mean_of(p, "collisions") for p in phases])]
            for key, _ in DIAGNOSTICS:
                cells.append(describe([mean_of(p, key, "diagnostics") for p in phases]))
            print(f"| {name} | {where} | " + " | ".join(cells) + " |")
    correlations(a.out)


def ranks(values: list[float]) -> list[float]:
    order = sorted(range(len(values)), key=lambda i: values[i])
    out = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            out[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return out


def spearman(a: list[float], b: list[float]) -> float | None:
    pairs = [(x, y) for x, y in zip(a, b) if x is not None and y is not None]
    if len(pairs) < 3:
        return None
    ra, rb = ranks([p[0] for p in pairs]), ranks([p[1] for p in pairs])
    ma, mb = statistics.mean(ra), statistics.mean(rb)
    num = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    den = (sum((x - ma) ** 2 for x in ra) * sum((y - mb) ** 2 for y in rb)) ** 0.5
    return num / den if den else None


def correlations(out: Path) -> None:
    """Across the drawn rooms of each experiment: Spearman's ρ between a room's mean collisions
    and its mean of each diagnostic."""
    experiments = sorted(p.parent.name for p in out.glob("*/summary.json") if ".room-" not in p.parent.name)
    header = ["experiment", "rooms", *[label for _, label in DIAGNOSTICS]]
    print("\nSpearman's ρ across drawn rooms between mean collisions and each diagnostic:\n")
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for name in experiments:
        files = sorted(out.glob(f"{name}.room-*/summary.json"))
        if len(files) < 3:
            continue
        phases = [phase_of(json.loads(f.read_text())) for f in files]
        collisions = [mean_of(p, "collisions") for p in phases]
        cells = []
        for key, _ in DIAGNOSTICS:
            rho = spearman(collisions, [mean_of(p, key, "diagnostics") for p in phases])
            cells.append("—" if rho is None else f"{rho:+.2f}")
        print(f"| {name} | {len(files)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
