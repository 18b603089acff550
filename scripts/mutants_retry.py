#!/usr/bin/env python3
"""Re-try the mutants a cargo-mutants run missed, with the tests as they are now.

A cargo-mutants run writes each mutant's change as a diff beside its outcome
(`mutants.out/diff/`). This applies the diff of every missed mutant to the working tree,
runs the crate's tests in stages (the next stage only when every test of the one before
passed), takes the change back, and records what happened:

    python3 scripts/mutants_retry.py -p conar --out retried.json \
        --stage="--lib --test behaviour --test magnitudes --test extensions" \
        --stage="--test state --test no_alloc" \
        mutants.out [more mutants.out folders ...]

Each mutant gets one of: "caught: <failing tests>", "missed" (every stage passed),
"timeout" (a stage ran over --timeout seconds), "unviable" (the tests did not build) or
"patch failed" (the code moved under the diff). The JSON is written after every mutant, and
mutants already in it are skipped, so a killed run goes on where it stopped; delete an entry
to re-try it (also while the script runs: it reads the file before each mutant). Nothing else may build in the working tree meanwhile, and the tree must be
clean where the mutants are (the change is taken back with `patch -R`, and with
`git checkout` if that fails).
"""

import argparse
import json
import os
import shlex
import signal
import subprocess
import sys


def missed_mutants(folder):
    """(name, file, diff text) of each mutant the run in `folder` missed."""
    outcomes = json.load(open(os.path.join(folder, "outcomes.json")))
    for outcome in outcomes["outcomes"]:
        if outcome["summary"] != "MissedMutant":
            continue
        mutant = outcome["scenario"]["Mutant"]
        diff = open(os.path.join(folder, outcome["diff_path"])).read()
        yield mutant["name"], mutant["file"], diff


def as_patch(file, diff):
    """cargo-mutants' diff names the mutation where a patch names the file: rename both."""
    body = diff.split("\n", 2)[2]
    return f"--- a/{file}\n+++ b/{file}\n{body}"


def run_stage(package, stage, config, timeout):
    """None when every test passed, else what happened."""
    command = ["cargo", "test", "-p", package, *config, *shlex.split(stage)]
    # A session of its own, so that a hung test binary goes with cargo on a timeout.
    with subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          start_new_session=True) as run:
        try:
            stdout, stderr = run.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(run.pid, signal.SIGKILL)
            run.communicate()
            return "timeout"
    if run.returncode == 0:
        return None
    lines = (stdout + stderr).splitlines()
    failed = [l.split()[1] for l in lines if l.startswith("test ") and l.endswith("FAILED")]
    if not failed and "error[" in stderr:
        return "unviable"
    return "caught: " + " ".join(failed)


def load(path):
    return json.load(open(path)) if os.path.exists(path) else {}


def save(name, result, path):
    """Adds one result to the file as it is now (an entry deleted meanwhile stays deleted)."""
    results = load(path)
    results[name] = result
    with open(path + ".tmp", "w") as out:
        json.dump(results, out, indent=1, sort_keys=True)
    os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-p", "--package", required=True)
    parser.add_argument("--out", required=True, help="the JSON of results, read and extended")
    parser.add_argument("--stage", action="append", required=True,
                        help="cargo test arguments of one stage, as --stage=\"--lib ...\" "
                             "(repeatable, run in order)")
    parser.add_argument("--timeout", type=float, default=400)
    parser.add_argument("--optimised", action="store_true",
                        help="build the crate as the test profile says (default: unoptimised)")
    parser.add_argument("folders", nargs="+", help="mutants.out folders")
    args = parser.parse_args()
    config = [] if args.optimised else [
        f"--config=profile.test.package.{args.package}.opt-level=0"]
    for folder in args.folders:
        for name, file, diff in missed_mutants(folder):
            if name in load(args.out):
                continue
            patch = as_patch(file, diff)
            applied = subprocess.run(["patch", "-p1", "-s", "--no-backup-if-mismatch"],
                                     input=patch, text=True, capture_output=True)
            if applied.returncode != 0:
                subprocess.run(["git", "checkout", "-q", "--", file])
                result = "patch failed"
            else:
                try:
                    result = None
                    for stage in args.stage:
                        result = run_stage(args.package, stage, config, args.timeout)
                        if result is not None:
                            break
                    result = result or "missed"
                finally:
                    undone = subprocess.run(["patch", "-R", "-p1", "-s", "--no-backup-if-mismatch"],
                                            input=patch, text=True, capture_output=True)
                    if undone.returncode != 0:
                        subprocess.run(["git", "checkout", "-q", "--", file])
            print(f"{result[:90]} | {name}", flush=True)
            save(name, result, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
