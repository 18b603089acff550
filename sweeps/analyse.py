#!/usr/bin/env python3
"""The readings study's selection rule and sensitivity table, from a sweep's results.csv.

    python3 sweeps/analyse.py OUT/<sweep>/results.csv [--levels LEVELS.csv] [--top N]

For every condition it computes, over the calibration tables (4.1, 5.1, 5.2):

- the score S: the mean over the nine cells below of |ln((our mean + 1)/(thesis mean + 1))|,
  plus 1 for each calibration claim that fails;
    Table 4.1: collisions, captures, monotonies
    Table 5.1 and 5.2: collisions, attractive contacts, monotonies
- claim 1 (Table 4.1): at least 70 % of runs end with collisions stabilised and captures
  continuing;
- claim 2 (Tables 5.1 -> 5.2): mean collisions cut at least threefold, two-sided Mann-Whitney
  p < 0.01 on collisions, and no fewer attractive contacts on average.

With --levels (a CSV of each condition's level of every factor), it also prints the main effect
of each factor level on S and on each table's ln(mean collisions + 1) and ln(mean attractive
contacts + 1): the least-squares fit of an additive model with one dummy per non-reference level
(the first level of each factor in the file's order of appearance is the reference).

The thesis's figures are read from the scripts' [reference] tables. Standard library only.
"""
import argparse
import csv
import math
import os
import statistics
import sys
import tomllib
from collections import defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = {
    "4.1": "../experiments/table-4.1.toml",
    "5.1": "../experiments/table-5.1.toml",
    "5.2": "../experiments/table-5.2.toml",
}
CELLS = {
    "4.1": ["collisions", "captures", "monotonies"],
    "5.1": ["collisions", "attractive_contacts", "monotonies"],
    "5.2": ["collisions", "attractive_contacts", "monotonies"],
}


def thesis_means():
    means = {}
    for table, path in SCRIPTS.items():
        with open(os.path.join(HERE, path), "rb") as f:
            ref = tomllib.load(f)["reference"]
        means[table] = {m: ref[m]["mean"] for m in CELLS[table]}
    return means


def mann_whitney_p(a, b):
    """Two-sided p of the Mann-Whitney U test, normal approximation with tie and continuity
    correction (the lab's exact test is used in its own reports; this is for ranking)."""
    n1, n2 = len(a), len(b)
    if n1 == 0 or n2 == 0:
        return float("nan")
    values = sorted((v, i) for i, v in enumerate(a + b))
    ranks = [0.0] * (n1 + n2)
    ties = 0.0
    i = 0
    while i < len(values):
        j = i
        while j + 1 < len(values) and values[j + 1][0] == values[i][0]:
            j += 1
        rank = (i + j) / 2 + 1
        for k in range(i, j + 1):
            ranks[values[k][1]] = rank
        t = j - i + 1
        ties += t**3 - t
        i = j + 1
    u1 = sum(ranks[:n1]) - n1 * (n1 + 1) / 2
    mu = n1 * n2 / 2
    n = n1 + n2
    var = n1 * n2 / 12 * ((n + 1) - ties / (n * (n - 1)))
    if var <= 0:
        return 1.0
    z = (abs(u1 - mu) - 0.5) / math.sqrt(var)
    return math.erfc(max(z, 0) / math.sqrt(2))


def load(results):
    """values[condition][table][metric] = list over replicates."""
    values = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    order = []
    with open(results, newline="") as f:
        for row in csv.DictReader(f):
            c = row["condition"]
            if c not in order:
                order.append(c)
            values[c][row["table"]][row["metric"]].append(float(row["value"]))
    return values, order


def evaluate(v, ref):
    cells = {}
    for table, metrics in CELLS.items():
        for m in metrics:
            xs = v[table][m]
            if not xs:
                return None
            cells[(table, m)] = abs(math.log((statistics.mean(xs) + 1) / (ref[table][m] + 1)))
    t41 = v["4.1"]
    both = [s * c for s, c in zip(t41["collisions_stabilised"], t41["captures_continued"])]
    claim1 = statistics.mean(both) >= 0.7
    c51, c52 = v["5.1"]["collisions"], v["5.2"]["collisions"]
    a51, a52 = v["5.1"]["attractive_contacts"], v["5.2"]["attractive_contacts"]
    p = mann_whitney_p(c51, c52)
    claim2 = (
        statistics.mean(c52) * 3 <= statistics.mean(c51)
        and p < 0.01
        and statistics.mean(a52) >= statistics.mean(a51)
    )
    score = statistics.mean(cells.values()) + (not claim1) + (not claim2)
    return {
        "score": score,
        "fit": statistics.mean(cells.values()),
        "claim1": claim1,
        "claim1_share": statistics.mean(both),
        "claim2": claim2,
        "cut": statistics.mean(c51) / max(statistics.mean(c52), 1e-9),
        "p": p,
        "means": {(t, m): statistics.mean(v[t][m]) for t in CELLS for m in CELLS[t]},
    }


def evaluate_all(results, ref):
    """Every condition of `results` that has all three calibration tables, in file order."""
    values, order = load(results)
    evals = {}
    for c in order:
        e = evaluate(values[c], ref)
        if e is not None:
            evals[c] = e
    return evals


def least_squares(rows, y):
    """Coefficients of y ~ X (rows of X given) by the normal equations."""
    k = len(rows[0])
    xtx = [[sum(r[i] * r[j] for r in rows) for j in range(k)] for i in range(k)]
    xty = [sum(r[i] * yy for r, yy in zip(rows, y)) for i in range(k)]
    # Gauss-Jordan with partial pivoting.
    a = [row[:] + [b] for row, b in zip(xtx, xty)]
    for col in range(k):
        piv = max(range(col, k), key=lambda r: abs(a[r][col]))
        a[col], a[piv] = a[piv], a[col]
        if abs(a[col][col]) < 1e-12:
            continue
        for r in range(k):
            if r != col:
                f = a[r][col] / a[col][col]
                a[r] = [x - f * y for x, y in zip(a[r], a[col])]
    return [a[i][k] / a[i][i] if abs(a[i][i]) > 1e-12 else 0.0 for i in range(k)]


def sensitivity(evals, levels_path):
    """The main effect of every factor level on S and on each table's log means."""
    with open(levels_path, newline="") as f:
        levels = {row["condition"]: row for row in csv.DictReader(f)}
    factors = [c for c in next(iter(levels.values())) if c != "condition"]
    ordered = {f: [] for f in factors}
    for row in levels.values():
        for f in factors:
            if row[f] not in ordered[f]:
                ordered[f].append(row[f])
    columns = [(f, lv) for f in factors for lv in ordered[f][1:]]
    names = [c for c in evals if c in levels]
    x = [[1.0] + [float(levels[c][f] == lv) for f, lv in columns] for c in names]
    responses = {"S": [evals[c]["score"] for c in names]}
    for t in CELLS:
        responses[f"ln coll {t}"] = [math.log(evals[c]["means"][(t, "collisions")] + 1) for c in names]
    for t in ["5.1", "5.2"]:
        responses[f"ln attr {t}"] = [
            math.log(evals[c]["means"][(t, "attractive_contacts")] + 1) for c in names
        ]
    responses["ln cut"] = [math.log(evals[c]["cut"]) for c in names]
    fits = {r: least_squares(x, y) for r, y in responses.items()}
    effects = [
        (f, ordered[f][0], lv, {r: fits[r][i] for r in responses})
        for i, (f, lv) in enumerate(columns, start=1)
    ]
    return len(names), list(responses), effects


def print_sensitivity(conditions, responses, effects):
    print(f"\nMain effects ({conditions} conditions): each level against its factor's first level.\n")
    print("| factor | level | " + " | ".join(responses) + " |")
    print("|---|---|" + "---:|" * len(responses))
    for f, reference, lv, fit in effects:
        cells = " | ".join(f"{fit[r]:+.2f}" for r in responses)
        print(f"| {f} | {reference} → {lv} | {cells} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--levels")
    ap.add_argument("--top", type=int, default=20)
    args = ap.parse_args()
    ref = thesis_means()
    evals = evaluate_all(args.results, ref)
    ranked = sorted(evals, key=lambda c: evals[c]["score"])
    print(f"{len(evals)} conditions with all three calibration tables.\n")
    head = ["rank", "condition", "S", "fit", "claim 1 (share)", "claim 2 (cut, p)"]
    head += [f"{t} {m.replace('attractive_contacts', 'attr')}" for t in CELLS for m in CELLS[t]]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    thesis = ["", "thesis", "", "", "", ""] + [f"{ref[t][m]:g}" for t in CELLS for m in CELLS[t]]
    print("| " + " | ".join(thesis) + " |")
    shown = ranked[: args.top]
    if "printed" in evals and "printed" not in shown:
        shown.append("printed")
    for c in shown:
        e = evals[c]
        cells = [
            str(ranked.index(c) + 1),
            c,
            f"{e['score']:.2f}",
            f"{e['fit']:.2f}",
            f"{'yes' if e['claim1'] else 'no'} ({e['claim1_share']:.0%})",
            f"{'yes' if e['claim2'] else 'no'} ({e['cut']:.1f}x, {e['p']:.3g})",
        ]
        cells += [f"{e['means'][(t, m)]:.1f}" for t in CELLS for m in CELLS[t]]
        print("| " + " | ".join(cells) + " |")
    if args.levels:
        print_sensitivity(*sensitivity(evals, args.levels))


if __name__ == "__main__":
    sys.exit(main())
