"""Experiment scripts run as ``sinar run`` runs them: the same runner, the same output files.

``sweep(file, ...)`` runs a sweep as ``sinar sweep`` does (with ``executor="ray"``, one Ray
task per shard, joined as ``sinar merge`` joins them) and returns its ``results.csv``.

``run(script, ...)`` runs every replicate (locally, or each one a Ray task with
``executor="ray"``), writes ``out/<experiment>/`` exactly as ``sinar run`` would, and returns
the runs' metrics, one row per run and phase, as a pandas DataFrame (or a polars one with
``frame="polars"``, where polars is installed).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any, Literal

from sinar import _sinar, environments_dir, experiment_path

__all__ = ["run", "sweep"]


def _script_arg(script: str | os.PathLike[str]) -> str:
    text = experiment_path(script)
    if "\n" in text or "=" in text:
        return text
    return str(Path(text).resolve())


def _check_choices(executor: str, frame: str) -> None:
    """Refuses an unknown executor or frame library before any work is done."""
    if executor not in ("local", "ray"):
        raise ValueError(f"executor must be 'local' or 'ray', not {executor!r}")
    if frame not in ("pandas", "polars"):
        raise ValueError(f"frame must be 'pandas' or 'polars', not {frame!r}")


def _environments_arg(environments: str | os.PathLike[str] | None) -> str:
    return os.fspath(environments) if environments is not None else str(environments_dir())


def _frame(frame: str, directory: str, *, rows: list[dict[str, Any]] | None = None, csv=None):
    """The table as `frame` asks (pandas, with the output folder in ``attrs["directory"]``, or
    polars), from `rows` or from the CSV file `csv`."""
    if frame == "pandas":
        import pandas as pd

        df = pd.DataFrame(rows) if csv is None else pd.read_csv(csv)
        df.attrs["directory"] = directory
        return df
    import polars as pl

    return pl.DataFrame(rows) if csv is None else pl.read_csv(csv)


def run(
    script: str | os.PathLike[str],
    *,
    replicates: int | None = None,
    iterations: int | None = None,
    scale: float | None = None,
    jobs: int = 0,
    out: str | os.PathLike[str] = "out",
    environments: str | os.PathLike[str] | None = None,
    pictures: bool = True,
    resume: bool = False,
    executor: Literal["local", "ray"] = "local",
    frame: Literal["pandas", "polars"] = "pandas",
):
    """Runs an experiment script (a file, its TOML text, or a bundled script's name such as
    ``"table-4.1"``) and returns its metrics.

    The arguments are ``sinar run``'s: ``replicates``, ``iterations`` (every phase) and
    ``scale`` (every phase's iterations times it) override the script; ``jobs`` replicates run
    at once (0: one per core); outputs go to ``out/<experiment>/``; environment files are looked
    for next to the script, then in ``environments`` (default: the bundled ones);
    ``pictures=False`` skips the PNGs; ``resume`` keeps the runs an interrupted invocation
    finished, and raises ``SinarError`` if one was made with other settings (docs/experiments.md,
    "Resuming"). With ``executor="ray"`` each replicate is a Ray task (``ray.init()`` is called
    if Ray is not running yet); the files are the same bytes as a local run's.

    The DataFrame has one row per run and phase: ``experiment``, ``run``, ``replicate``,
    ``seed``, ``phase`` and every figure of ``sinar sweep``'s ``results.csv`` (collisions,
    captures, ...); ``df.attrs["directory"]`` is the experiment's output folder.
    """
    _check_choices(executor, frame)
    spec = dict(replicates=replicates, iterations=iterations, scale=scale)
    script = _script_arg(script)
    env_dir = _environments_arg(environments)
    out = os.fspath(out)
    if executor == "local":
        rows, directory = _sinar.run(
            script, out, env_dir, jobs=jobs, resume=resume, pictures=pictures, **spec
        )
    else:
        rows, directory = _run_on_ray(script, spec, out, env_dir, pictures, resume)
    return _frame(frame, directory, rows=rows)


def _replicate_files(
    script: str, spec: dict[str, Any], env_dir: str, replicate: int, pictures: bool
) -> tuple[str, dict[str, bytes]]:
    """One replicate in a scratch folder: its summary.json text and every file it wrote,
    by path relative to the experiment's folder (so a task on another node returns them)."""
    with tempfile.TemporaryDirectory(prefix="sinar-task-") as tmp:
        summary = _sinar.run_one(script, tmp, env_dir, replicate, pictures=pictures, **spec)
        (experiment,) = [p for p in Path(tmp).iterdir() if p.is_dir()]
        return summary, _tree(experiment)


def _write_atomic(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _run_on_ray(
    script: str, spec: dict[str, Any], out: str, env_dir: str, pictures: bool, resume: bool
):
    import ray

    name, replicates = _sinar.script_info(script, **spec)
    experiment_dir = Path(out) / name
    if not ray.is_initialized():
        ray.init()
    task = ray.remote(num_cpus=1)(_replicate_files)
    summaries: dict[int, str] = {}
    pending = {}
    # A kept run must have been made with these settings (the same check as `sinar run
    # --resume`), and every one is checked before any task starts.
    kept = {}
    if resume:
        kept = {r: _sinar.kept_run(script, out, env_dir, r, **spec) for r in range(replicates)}
    for r in range(replicates):
        if kept.get(r) is not None:
            summaries[r] = kept[r]
        else:
            pending[r] = task.remote(script, spec, env_dir, r, pictures)
    for r, ref in pending.items():
        summary, files = ray.get(ref)
        # summary.json last: a run folder without it is unfinished (as `sinar run` leaves it).
        for rel, data in sorted(files.items(), key=lambda kv: kv[0].endswith("summary.json")):
            _write_atomic(experiment_dir / rel, data)
        summaries[r] = summary
    ordered = [summaries[r] for r in range(replicates)]
    return _sinar.write_summaries(script, out, ordered, **spec)


def _tree(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def _sweep_shard_files(sweep: str, env_dir: str, index: int, count: int, options: dict):
    """One shard of a sweep in a scratch folder: every file it wrote, by path relative to it."""
    with tempfile.TemporaryDirectory(prefix="sinar-shard-") as tmp:
        _sinar.sweep_shard(sweep, tmp, env_dir, index=index, count=count, jobs=1, **options)
        return _tree(Path(tmp))


def sweep(
    sweep: str | os.PathLike[str],
    *,
    replicates: int | None = None,
    scale: float | None = None,
    jobs: int = 0,
    out: str | os.PathLike[str] = "out",
    environments: str | os.PathLike[str] | None = None,
    pictures: bool = True,
    resume: bool = False,
    executor: Literal["local", "ray"] = "local",
    shards: int | None = None,
    frame: Literal["pandas", "polars"] = "pandas",
):
    """Runs a sweep file as ``sinar sweep`` does, writing ``out/<sweep>/``, and returns its
    ``results.csv`` (one row per run and metric) as a DataFrame.

    With ``executor="ray"`` the sweep is cut into ``shards`` (default: the cluster's CPUs)
    shards, each a Ray task run as ``sinar sweep --shard I/N``, and the shards are joined as
    ``sinar merge`` joins them: the result is byte-identical to a local run. ``resume`` applies
    to local runs.
    """
    _check_choices(executor, frame)
    path = str(Path(os.fspath(sweep)).resolve())
    env_dir = _environments_arg(environments)
    out = os.fspath(out)
    options = dict(pictures=pictures, replicates=replicates, scale=scale)
    if executor == "local":
        directory = _sinar.sweep_shard(path, out, env_dir, jobs=jobs, resume=resume, **options)
    else:
        import ray

        if not ray.is_initialized():
            ray.init()
        count = shards or max(1, int(ray.cluster_resources().get("CPU", 1)))
        task = ray.remote(num_cpus=1)(_sweep_shard_files)
        refs = [task.remote(path, env_dir, i, count, options) for i in range(count)]
        with tempfile.TemporaryDirectory(prefix="sinar-shards-", dir=out if os.path.isdir(out) else None) as tmp:
            sources = []
            for i, ref in enumerate(refs):
                shard_dir = Path(tmp) / f"shard-{i}"
                for rel, data in ray.get(ref).items():
                    _write_atomic(shard_dir / rel, data)
                sources.append(str(shard_dir))
            (directory,) = _sinar.merge_shards(out, sources)
    return _frame(frame, directory, csv=Path(directory) / "results.csv")
