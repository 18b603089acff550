"""Shared fixtures: the repository's folders and the `sinar` command, where it was built."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


def _cargo_target_dir() -> Path:
    """Where cargo builds this workspace: `cargo metadata`'s target directory (which follows
    CARGO_TARGET_DIR and .cargo/config), else CARGO_TARGET_DIR, else ROOT/target."""
    try:
        out = subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--no-deps"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=120,
            check=True,
        )
        return Path(json.loads(out.stdout)["target_directory"])
    except (OSError, subprocess.SubprocessError, ValueError, KeyError):
        return Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def _in_ci() -> bool:
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


@pytest.fixture(scope="session")
def sinar_cli() -> str:
    """The `sinar` command: $SINAR_BIN, else the newer of the workspace's release and debug
    builds wherever cargo builds them (README's test command builds the debug one), else one on
    PATH. Without any, the tests that compare with it are skipped, except in CI (CI=true),
    where that is a failure: they must not pass without comparing anything."""
    if os.environ.get("SINAR_BIN"):
        return os.environ["SINAR_BIN"]
    target = _cargo_target_dir()
    built = [target / kind / "sinar" for kind in ("release", "debug")]
    built = [p for p in built if p.is_file() and os.access(p, os.X_OK)]
    if built:
        return str(max(built, key=lambda p: p.stat().st_mtime))
    on_path = shutil.which("sinar")
    if on_path:
        return on_path
    message = f"the sinar command is not built in {target} (cargo build -p sinar, or set SINAR_BIN)"
    if _in_ci():
        pytest.fail(message)
    pytest.skip(message)
