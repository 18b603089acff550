#!/usr/bin/env python3
"""Writes sweeps/readings-screen.toml: the readings study's screening design.

Every reading of docs/model.md's study list is a factor with two or three levels, each level
argued from the text (docs/readings-study.md). The screen draws conditions uniformly at random
over the levels, with a fixed seed, so that the main effect of every reading and the larger
interactions can be estimated from one sample; the literal readings ("printed") come first.

    python3 sweeps/make_screen.py

writes sweeps/readings-screen.toml (the sweep) and sweeps/readings-screen-levels.csv (each
condition's level of every factor, for the analysis). Standard library only; the same seed
writes the same files.
"""
import csv
import os
import random

SEED = 20261219
CONDITIONS = 126  # the printed readings and 125 draws

# factor: [(level name, controller overrides, environment overrides, environment substitutions)]
FACTORS = {
    "removal": [
        ("before", {}, {}, {}),
        ("after", {}, {"target_removal": '"after_frame"'}, {}),
    ],
    "room": [
        ("diverse", {}, {}, {}),
        ("inner", {}, {}, {"diverse.toml": "../environments/diverse-inner.toml"}),
    ],
    "range": [
        ("50", {}, {}, {}),
        ("70", {}, {"robot.range": "70"}, {}),
        ("100", {}, {"robot.range": "100"}, {}),
    ],
    "noise": [
        ("3", {}, {}, {}),
        ("6", {}, {"robot.noise_sigma": "6"}, {}),
    ],
    "rr_beta": [
        ("printed", {}, {}, {}),
        ("initial1.1", {"repulsion.initial_beta": '{ kind = "value", value = 1.1 }'}, {}, {}),
        ("always1.1", {"repulsion.beta": "1.1"}, {}, {}),
    ],
    "recovery": [
        ("linear", {}, {}, {}),
        ("exponential", {"punishment.beta_recovery": '"exponential"'}, {}, {}),
    ],
    "eq14_inputs": [
        ("all", {}, {}, {}),
        ("contact_column", {"actuator.learning_inputs": '"contact_column"'}, {}, {}),
        ("innate", {"actuator.learning_inputs": '"innate"'}, {}, {}),
    ],
    "eq14_outputs": [
        ("after", {}, {}, {}),
        ("before", {"actuator.learning_outputs": '"before_learning"'}, {}, {}),
    ],
    "y_thresholds": [
        ("0.3-0.1", {}, {}, {}),
        ("0.08", {"reasoning_control.y_a": "0.08", "reasoning_control.y_b": "0.08"}, {}, {}),
        ("0.04", {"reasoning_control.y_a": "0.04", "reasoning_control.y_b": "0.04"}, {}, {}),
    ],
    "g": [
        ("7", {}, {}, {}),
        ("3", {"wiring.sensors_per_column": "3"}, {}, {}),
    ],
    "groups": [
        ("column", {}, {}, {}),
        ("neuron", {"wiring.groups": '"per_neuron"'}, {}, {}),
    ],
    "pi_init": [
        ("0-1", {}, {}, {}),
        ("0-0.07", {"proximity.weight_init": "[0, 0.07]"}, {}, {}),
    ],
    "ar_beta": [
        ("1.1", {}, {}, {}),
        ("1.01", {"attraction.beta": "1.01"}, {}, {}),
    ],
    "ci_acceptance": [
        ("before", {}, {}, {}),
        ("after", {"color.acceptance_distance": '"after_update"'}, {}, {}),
    ],
}


def nested(overrides):
    """`a.b = v` pairs as one inline TOML table."""
    tree = {}
    for path, value in overrides.items():
        node = tree
        keys = path.split(".")
        for k in keys[:-1]:
            node = node.setdefault(k, {})
        node[keys[-1]] = value

    def render(node):
        parts = []
        for k, v in node.items():
            parts.append(f"{k} = {render(v) if isinstance(v, dict) else v}")
        return "{ " + ", ".join(parts) + " }"

    return render(tree)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "readings-screen.toml"), "w") as out:
        levels = write_sweep(out)
    with open(os.path.join(here, "readings-screen-levels.csv"), "w", newline="") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["condition"] + list(FACTORS))
        for name, row in levels:
            writer.writerow([name] + row)


def write_sweep(out):
    """Writes the sweep file; returns each condition's name and level names."""

    def print_(*parts):
        print(*parts, file=out)

    rng = random.Random(SEED)
    print_('# The readings study\'s screen: written by sweeps/make_screen.py (do not edit by hand).')
    print_('name = "readings-screen"')
    print_('description = "Every reading of the study list as a factor; conditions drawn at random over the levels (seed %d)."' % SEED)
    print_('scripts = ["../experiments/table-4.1.toml", "../experiments/table-5.1.toml", "../experiments/table-5.2.toml"]')
    print_('replicates = 8')
    print_('baseline = "printed"')
    names = list(FACTORS)
    table = []
    rows = [{f: 0 for f in names}]
    while len(rows) < CONDITIONS:
        row = {f: rng.randrange(len(FACTORS[f])) for f in names}
        if row not in rows:
            rows.append(row)
    for index, row in enumerate(rows):
        controller, environment, substitutions = {}, {}, {}
        levels = []
        for f in names:
            level, c, e, s = FACTORS[f][row[f]]
            controller.update(c)
            environment.update(e)
            substitutions.update(s)
            levels.append(f"{f}={level}")
        name = "printed" if index == 0 else f"s{index:03d}"
        table.append((name, [FACTORS[f][row[f]][0] for f in names]))
        print_()
        print_("# " + " ".join(levels))
        print_("[[condition]]")
        print_(f'name = "{name}"')
        if controller:
            print_(f"controller = {nested(controller)}")
        if environment:
            print_(f"environment = {nested(environment)}")
        if substitutions:
            print_("environments = { " + ", ".join(f'"{k}" = "{v}"' for k, v in substitutions.items()) + " }")
    return table


if __name__ == "__main__":
    main()
