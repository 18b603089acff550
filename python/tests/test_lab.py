"""sinar.lab.run: the same outputs as `sinar run`, locally and on Ray."""

from __future__ import annotations

import filecmp
import subprocess
from pathlib import Path

import pandas as pd
import pytest

import sinar

SCRIPT = "experiments/table-4.1.toml"
LENGTHS = dict(replicates=2, iterations=3000)


def same_tree(a: Path, b: Path) -> list[str]:
    """The files that differ or exist on one side only (empty: byte-identical trees)."""
    names_a = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    names_b = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    if names_a != names_b:
        return [str(n) for n in set(names_a) ^ set(names_b)]
    return [str(n) for n in names_a if not filecmp.cmp(a / n, b / n, shallow=False)]


@pytest.fixture(scope="module")
def local_run(tmp_path_factory, root):
    out = tmp_path_factory.mktemp("local")
    df = sinar.lab.run(root / SCRIPT, out=out, **LENGTHS)
    return df, out


def test_metrics_come_back_as_a_dataframe(local_run):
    df, out = local_run
    assert isinstance(df, pd.DataFrame)
    assert list(df["run"]) == ["run-000", "run-001"]
    assert {"experiment", "phase", "seed", "collisions", "captures"} <= set(df.columns)
    assert Path(df.attrs["directory"]) == out / "table-4.1"
    for name in ["summary.md", "summary.csv", "summary.json", "run-001/final.png"]:
        assert (out / "table-4.1" / name).is_file(), name


def test_outputs_are_byte_identical_to_sinar_run(local_run, tmp_path, root, sinar_cli):
    _, out = local_run
    cli = subprocess.run(
        [sinar_cli, "run", str(root / SCRIPT), "-o", str(tmp_path), "-q",
         "--replicates", "2", "--iterations", "3000",
         "--environments", str(root / "environments")],
        capture_output=True, text=True,
    )
    assert cli.returncode == 0, cli.stderr
    assert same_tree(out / "table-4.1", tmp_path / "table-4.1") == []


def test_bad_scripts_raise_the_cli_message(tmp_path, sinar_cli):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\nseed = 1\nreplicates = 1\n[[phase]]\nname = "p"\n'
                   'environment = "nowhere.toml"\niterations = 10\nstart_poses = ["a"]\n')
    with pytest.raises(sinar.SinarError) as err:
        sinar.lab.run(bad, out=tmp_path / "out")
    cli = subprocess.run([sinar_cli, "run", str(bad), "-o", str(tmp_path / "cli"), "-q"],
                         capture_output=True, text=True)
    assert cli.returncode != 0
    assert cli.stderr.strip() == f"error: {err.value}"
    with pytest.raises(ValueError):
        sinar.lab.run(bad, executor="slurm")


def test_ray_outputs_are_byte_identical_to_a_local_run(local_run, tmp_path, root):
    ray = pytest.importorskip("ray")
    _, local_out = local_run
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        df = sinar.lab.run(root / SCRIPT, out=tmp_path, executor="ray", **LENGTHS)
    finally:
        ray.shutdown()
    assert same_tree(local_out / "table-4.1", tmp_path / "table-4.1") == []
    pd.testing.assert_frame_equal(df, local_run[0], check_like=False)


SWEEP = "sweeps/readings-example.toml"
SWEEP_LENGTHS = dict(replicates=1, scale=0.004, pictures=False)


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory, root):
    out = tmp_path_factory.mktemp("sweep-local")
    df = sinar.lab.sweep(root / SWEEP, out=out, **SWEEP_LENGTHS)
    return df, out / "readings-example"


def test_a_sweep_returns_its_results_and_matches_sinar_sweep(local_sweep, tmp_path, root, sinar_cli):
    df, folder = local_sweep
    assert {"condition", "script", "metric", "value"} <= set(df.columns)
    assert (folder / "sweep.md").is_file()
    cli = subprocess.run(
        [sinar_cli, "sweep", str(root / SWEEP), "-o", str(tmp_path), "-q", "--replicates", "1",
         "--scale", "0.004", "--no-pictures", "--environments", str(root / "environments")],
        capture_output=True, text=True,
    )
    assert cli.returncode == 0, cli.stderr
    assert same_tree(folder, tmp_path / "readings-example") == []


def test_a_sweep_on_ray_is_byte_identical_to_a_local_one(local_sweep, tmp_path, root):
    ray = pytest.importorskip("ray")
    _, folder = local_sweep
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        sinar.lab.sweep(root / SWEEP, out=tmp_path, executor="ray", shards=3, **SWEEP_LENGTHS)
    finally:
        ray.shutdown()
    assert same_tree(folder, tmp_path / "readings-example") == []


ONE_PHASE = """
name = "one-phase"
seed = 77
replicates = 1
variant = "full"
[[phase]]
name = "train"
environment = "diverse.toml"
iterations = 4000
start_poses = ["east"]
"""


def test_a_python_loop_of_world_and_conar_is_the_lab_run(tmp_path, root):
    """World(seed, phase) and Conar(controller_seeds[0]) are replicate 0 of a one-phase script:
    the same events, in the same order, at the same places."""
    env = sinar.environment_path("diverse")
    world = sinar.World(env, seed=77, phase="train", start_poses=["east"])
    sinar.lab.run(ONE_PHASE, out=tmp_path, pictures=False, environments=root / "environments")
    brain = sinar.Conar("full", seed=world.controller_seeds[0])
    events = []
    for _ in range(4000):
        events += world.step([brain])
    lines = (tmp_path / "one-phase" / "run-000" / "events.csv").read_text().splitlines()[1:]
    logged = [line.split(",") for line in lines]
    assert len(logged) == len(events) > 0
    for row, e in zip(logged, events):
        assert (int(row[0]), int(row[1]), row[2]) == (e["iteration"], e["robot"], e["kind"])
        assert (row[3], row[4]) == (f"{e['x']:.3f}", f"{e['y']:.3f}")  # events.csv's rounding


@pytest.mark.parametrize("bad", [dict(executor="slurm"), dict(frame="arrow")])
def test_an_unknown_executor_or_frame_is_refused_before_any_run(tmp_path, root, bad):
    script = root / "experiments" / "table-4.1.toml"
    for call in (sinar.lab.run, sinar.lab.sweep):
        target = script if call is sinar.lab.run else root / "sweeps" / "readings-example.toml"
        with pytest.raises(ValueError, match="must be"):
            call(target, out=tmp_path / "out", scale=0.01, **bad)
        assert not (tmp_path / "out").exists(), "work was done before the refusal"


def _resume(executor, script, out, **lengths):
    if executor == "local":
        return sinar.lab.run(script, out=out, pictures=False, resume=True, **lengths)
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        return sinar.lab.run(script, out=out, pictures=False, resume=True, executor="ray",
                             **lengths)
    finally:
        ray.shutdown()


@pytest.mark.parametrize("executor", ["local", "ray"])
def test_resume_refuses_runs_of_another_scale_or_seed(tmp_path, root, executor):
    script = root / SCRIPT
    sinar.lab.run(script, out=tmp_path, pictures=False, replicates=2, iterations=3000, scale=0.1)
    before = sorted(p.stat().st_mtime_ns for p in (tmp_path / "table-4.1").rglob("*.csv"))
    # More replicates at the full length: the kept runs are a tenth as long.
    with pytest.raises(sinar.SinarError, match="300 in the kept run, 3000 now"):
        _resume(executor, script, tmp_path, replicates=4, iterations=3000)
    # The same script edited to another seed.
    reseeded = script.read_text().replace("seed = 41", "seed = 42")
    with pytest.raises(sinar.SinarError, match="seed: 41 in the kept run, 42 now"):
        _resume(executor, reseeded, tmp_path, replicates=2, iterations=3000, scale=0.1)
    after = sorted(p.stat().st_mtime_ns for p in (tmp_path / "table-4.1").rglob("*.csv"))
    assert before == after, "a refused resume rewrote files"
    # The same settings with more replicates: the two kept, two made.
    df = _resume(executor, script, tmp_path, replicates=3, iterations=3000, scale=0.1)
    assert list(df["run"]) == ["run-000", "run-001", "run-002"]
