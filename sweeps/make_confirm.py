#!/usr/bin/env python3
"""Writes the readings study's later stages as sweeps (docs/readings-study.md).

    python3 sweeps/make_confirm.py CONDITION...
    python3 sweeps/make_confirm.py --heldout CONDITION

The first copies the named conditions (the screen's lowest scores, from `sweeps/analyse.py`) and
the printed readings out of sweeps/readings-screen.toml into sweeps/readings-confirm.toml, a sweep
over the same calibration scripts at their own, full replicate counts (stage 2). The second writes
sweeps/readings-heldout.toml: the chosen condition and the printed readings over every script of
the thesis, calibration and held-out, at full scale (stage 3); its materialised scripts are what
`sinar reproduce --experiments` runs for the report. Standard library only.
"""
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def blocks(text):
    """The screen's condition blocks by name, each with its comment line of levels."""
    found = {}
    for block in re.split(r"\n(?=# removal=)", text)[1:]:
        name = re.search(r'^name = "([^"]+)"', block, re.M).group(1)
        found[name] = block.strip() + "\n"
    return found


CALIBRATION = ["table-4.1", "table-5.1", "table-5.2"]
EVERY_TABLE = ["ch3.7-corridor", "ch3.7-diverse"] + CALIBRATION + [
    f"table-6.{i}" for i in range(1, 8)
]


def main():
    args = sys.argv[1:]
    heldout = args[:1] == ["--heldout"]
    wanted = args[1:] if heldout else args
    if not wanted or (heldout and len(wanted) != 1):
        sys.exit("usage: make_confirm.py CONDITION... | make_confirm.py --heldout CONDITION")
    with open(os.path.join(HERE, "readings-screen.toml")) as f:
        screen = blocks(f.read())
    missing = [c for c in wanted if c not in screen]
    if missing:
        sys.exit(f"not in readings-screen.toml: {', '.join(missing)}")
    names = ["printed"] + [c for c in wanted if c != "printed"]
    stage = "heldout" if heldout else "confirm"
    if heldout:
        what = "The chosen reading set and the printed readings over every table of the thesis, full scale"
    else:
        what = "The screen's lowest scores and the printed readings at full replicate counts"
    scripts = ", ".join(f'"../experiments/{t}.toml"' for t in (EVERY_TABLE if heldout else CALIBRATION))
    with open(os.path.join(HERE, f"readings-{stage}.toml"), "w") as out:
        out.write(f"# The readings study's {stage} stage: written by sweeps/make_confirm.py (do not edit by hand).\n")
        out.write(f'name = "readings-{stage}"\n')
        out.write(f'description = "{what}: ' + ", ".join(names) + '."\n')
        out.write(f"scripts = [{scripts}]\n")
        out.write('baseline = "printed"\n')
        for name in names:
            out.write("\n" + screen[name])


if __name__ == "__main__":
    main()
