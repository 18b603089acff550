#!/usr/bin/env python3
"""The readings study's figures (docs/readings-study.md), from the screen's and the
confirmation's results.csv.

    python3 sweeps/plot_study.py --screen SCREEN/results.csv [--confirm CONFIRM/results.csv] \\
        [--out docs/readings-study]

writes screen-effects.png (the main effect of every reading on the score and on Table 5.2's
collisions and attractive contacts), screen-tables.png (every condition's Table 5.1 against
5.2 collisions, and 5.2's collisions against its attractive contacts) and, with --confirm,
confirm-box.png (each condition's runs per calibration measure, the thesis's mean as a line).
Needs matplotlib; the study's score and fits are those of sweeps/analyse.py.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import analyse  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def effects_figure(evals, levels, path):
    conditions, responses, effects = analyse.sensitivity(evals, levels)
    shown = ["S", "ln coll 5.2", "ln attr 5.2"]
    titles = {
        "S": "score S (lower is better)",
        "ln coll 5.2": "ln collisions, Table 5.2",
        "ln attr 5.2": "ln attractive contacts, Table 5.2",
    }
    labels = [f"{f}: {ref} → {lv}" for f, ref, lv, _ in effects]
    fig, axes = plt.subplots(1, len(shown), figsize=(13, 0.32 * len(effects) + 1.5), sharey=True)
    for ax, r in zip(axes, shown):
        values = [fit[r] for _, _, _, fit in effects]
        colours = ["#2a7" if (v < 0) == (r != "ln attr 5.2") else "#c44" for v in values]
        ax.barh(range(len(values)), values, color=colours)
        ax.axvline(0, color="black", linewidth=0.8)
        ax.set_title(titles[r], fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(range(len(labels)), labels, fontsize=8)
    axes[0].invert_yaxis()
    fig.suptitle(
        f"Main effect of each reading ({conditions} screen conditions, additive least-squares fit; green helps)",
        fontsize=11,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def tables_figure(evals, ref, top, path):
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5))
    for c, e in evals.items():
        m = e["means"]
        x51, x52 = m[("5.1", "collisions")], m[("5.2", "collisions")]
        attr = m[("5.2", "attractive_contacts")]
        style = dict(s=18, alpha=0.6, color="#2a7" if e["claim2"] else "#888")
        if c == "printed":
            style = dict(s=60, marker="s", color="#c44")
        elif c in top:
            style = dict(s=50, marker="D", color="#27c")
        a.scatter(x51, x52, **style)
        b.scatter(x52, attr, **style)
        if c in top or c == "printed":
            a.annotate(c, (x51, x52), fontsize=8, xytext=(3, 3), textcoords="offset points")
            b.annotate(c, (x52, attr), fontsize=8, xytext=(3, 3), textcoords="offset points")
    t51, t52 = ref["5.1"]["collisions"], ref["5.2"]["collisions"]
    for ax, point in ((a, (t51, t52)), (b, (t52, ref["5.2"]["attractive_contacts"]))):
        ax.scatter(*point, s=160, marker="*", color="black", zorder=5)
        ax.annotate("thesis", point, fontsize=9, xytext=(5, -10), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(alpha=0.3, which="both")
    lo, hi = 20, 3000
    a.plot([lo, hi], [lo, hi], color="black", linewidth=0.6, label="no cut")
    a.plot([lo, hi], [lo / 3, hi / 3], color="black", linewidth=0.6, linestyle="--", label="3× cut")
    a.legend(fontsize=8, loc="upper left")
    a.set_xlabel("Table 5.1 mean collisions (no reasoning control)")
    a.set_ylabel("Table 5.2 mean collisions (with it)")
    a.set_title("Does the reasoning control cut collisions? (green: claim 2 holds)", fontsize=10)
    b.set_xlabel("Table 5.2 mean collisions")
    b.set_ylabel("Table 5.2 mean attractive contacts")
    b.set_title("Collisions against attraction, full controller", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def confirm_figure(results, ref, path):
    values, order = analyse.load(results)
    panels = [
        ("4.1", "collisions"),
        ("4.1", "captures"),
        ("5.1", "collisions"),
        ("5.2", "collisions"),
        ("5.1", "attractive_contacts"),
        ("5.2", "attractive_contacts"),
    ]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    for ax, (table, metric) in zip(axes.flat, panels):
        data = [values[c][table][metric] for c in order]
        ax.boxplot(data, tick_labels=order, showmeans=True)
        ax.axhline(ref[table][metric], color="#c44", linestyle="--", label="thesis mean")
        ax.set_title(f"Table {table}: {metric.replace('_', ' ')}", fontsize=10)
        ax.set_yscale("symlog", linthresh=10)
        ax.set_ylim(bottom=0)
        ax.tick_params(axis="x", labelsize=8, rotation=30)
        ax.grid(axis="y", alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    fig.suptitle("Confirmation: every run of each condition (full replicate counts)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--screen", required=True)
    ap.add_argument("--confirm")
    ap.add_argument("--levels", default=os.path.join(HERE, "readings-screen-levels.csv"))
    ap.add_argument("--top", type=int, default=5)
    ap.add_argument("--out", default=os.path.join(HERE, "..", "docs", "readings-study"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    ref = analyse.thesis_means()
    evals = analyse.evaluate_all(args.screen, ref)
    top = sorted(evals, key=lambda c: evals[c]["score"])[: args.top]
    effects_figure(evals, args.levels, os.path.join(args.out, "screen-effects.png"))
    tables_figure(evals, ref, top, os.path.join(args.out, "screen-tables.png"))
    if args.confirm:
        confirm_figure(args.confirm, ref, os.path.join(args.out, "confirm-box.png"))


if __name__ == "__main__":
    main()
