"""The package on its own: its data (the bundled environments and experiment scripts), the
environment variable that overrides them, and the built wheel installed outside the repository."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import textwrap
import venv
import zipfile
from pathlib import Path

import gymnasium
import numpy
import pytest

import sinar
import sinar.gym
from conftest import ROOT, _in_ci

DATA = ROOT / "python" / "sinar" / "data"


@pytest.mark.parametrize("kind", ["environments", "experiments"])
def test_every_bundled_file_is_package_data(kind):
    """Each environments/*.toml and experiments/*.toml is in sinar/data (a link to it, which
    maturin copies into the wheel), and nothing else is."""
    sources = sorted(p.name for p in (ROOT / kind).glob("*.toml"))
    packaged = sorted(p.name for p in (DATA / kind).glob("*.toml"))
    missing = sorted(set(sources) - set(packaged))
    assert not missing, (
        f"{kind}/{', '.join(missing)} not in the package: in python/sinar/data/{kind}/, "
        + "; ".join(f"ln -s ../../../../{kind}/{m} {m}" for m in missing)
    )
    assert packaged == sources, f"python/sinar/data/{kind}/ holds files {kind}/ does not"
    for name in sources:
        assert (DATA / kind / name).read_bytes() == (ROOT / kind / name).read_bytes(), name


def test_the_bundled_files_are_found_without_any_variable(monkeypatch):
    monkeypatch.delenv("SINAR_ENVIRONMENTS", raising=False)
    package = Path(sinar.__file__).resolve().parent
    assert sinar.environments_dir() == package / "data" / "environments"
    assert sinar.experiments_dir() == package / "data" / "experiments"
    assert set(sinar.gym.ENVIRONMENT_IDS.values()) <= set(sinar.bundled_environments())
    assert "table-4.1" in sinar.bundled_experiments()
    assert Path(sinar.experiment_path("table-4.1")).is_file()


def test_the_variable_overrides_and_a_wrong_one_is_named(monkeypatch, tmp_path):
    (tmp_path / "simple.toml").write_text(
        (ROOT / "environments" / "simple.toml").read_text(), encoding="utf-8"
    )
    monkeypatch.setenv("SINAR_ENVIRONMENTS", str(tmp_path))
    assert sinar.environment_path("simple") == str(tmp_path / "simple.toml")

    wrong = tmp_path / "no-such-folder"
    monkeypatch.setenv("SINAR_ENVIRONMENTS", str(wrong))
    with pytest.raises(sinar.SinarError, match=f"SINAR_ENVIRONMENTS= {wrong} is not a folder"):
        gymnasium.make("Sinar/Simple-v0")
    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.setenv("SINAR_ENVIRONMENTS", str(empty))
    with pytest.raises(sinar.SinarError, match=f"{empty} holds no .toml files"):
        sinar.environment_path("simple")


def test_an_unknown_name_lists_the_bundled_ones(monkeypatch):
    monkeypatch.delenv("SINAR_ENVIRONMENTS", raising=False)
    with pytest.raises(sinar.SinarError, match=r"no environment 'simpel' in .*corridor, "):
        sinar.environment_path("simpel")
    with pytest.raises(sinar.SinarError, match=r"no experiment script 'table-9' in .*table-4.1"):
        sinar.experiment_path("table-9")


# The wheel, built once per session (maturin build --release --strip), installed in a fresh venv
# outside the repository. Its dependencies (numpy, gymnasium, ...) come from this interpreter's
# site-packages through a .pth file, so the test needs no package index; `sinar` itself can only
# come from the wheel (a .pth line adds no .pth files of its own, so the editable install of the
# repository's package stays invisible), and the script checks where it was imported from.
SMOKE = textwrap.dedent(
    """
    import os, sys
    from pathlib import Path
    import gymnasium as gym
    import sinar, sinar.gym
    assert "SINAR_ENVIRONMENTS" not in os.environ
    where = Path(sinar.__file__).resolve()
    assert where.is_relative_to(Path(sys.prefix).resolve()), where
    for env_id in sinar.gym.ENVIRONMENT_IDS:
        env = gym.make(env_id)
        obs, _ = env.reset(seed=0)
        obs, *_ = env.step(env.action_space.sample())
        assert obs.shape == (201,), (env_id, obs.shape)
        env.close()
    vec = gym.make_vec("Sinar/Maze-v0", num_envs=3, vectorization_mode="vector_entry_point")
    vec.reset(seed=1)
    assert sinar.World(sinar.environment_path("multi"), robots=2).robots == 2
    assert Path(sinar.experiment_path("table-4.1")).is_file()
    print("made", len(sinar.gym.ENVIRONMENT_IDS), "environments from", where.parent)
    """
)


@pytest.fixture(scope="session")
def wheel(tmp_path_factory) -> Path:
    maturin = shutil.which("maturin", path=str(Path(sys.executable).parent)) or shutil.which(
        "maturin"
    )
    if maturin is None:
        message = "maturin is not installed (scripts/python-setup.sh installs it)"
        if _in_ci():
            pytest.fail(message)
        pytest.skip(message)
    out = tmp_path_factory.mktemp("wheel")
    build = subprocess.run(
        [maturin, "build", "--release", "--strip", "--quiet", "-o", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=1800,
    )
    assert build.returncode == 0, build.stderr[-4000:]
    (whl,) = out.glob("sinar-*.whl")
    return whl


@pytest.mark.slow
def test_the_wheel_is_abi3_stripped_and_carries_its_data(wheel):
    assert "-cp310-abi3-" in wheel.name, wheel.name
    size = wheel.stat().st_size
    assert size < 10_000_000, f"the wheel is {size / 1e6:.1f} MB"
    names = zipfile.ZipFile(wheel).namelist()
    for kind in ("environments", "experiments"):
        for p in (ROOT / kind).glob("*.toml"):
            assert f"sinar/data/{kind}/{p.name}" in names, (kind, p.name)


@pytest.mark.slow
def test_the_installed_wheel_makes_every_environment_on_its_own(wheel, tmp_path):
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True).create(env_dir)
    python = env_dir / "bin" / "python"
    install = subprocess.run(
        [python, "-m", "pip", "install", "-q", "--no-deps", "--no-index", str(wheel)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert install.returncode == 0, install.stderr
    purelib = subprocess.run(
        [python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    dependencies = {str(Path(m.__file__).resolve().parents[1]) for m in (numpy, gymnasium)}
    dependencies.add(sysconfig.get_paths()["purelib"])
    Path(purelib, "dependencies.pth").write_text("\n".join(sorted(dependencies)) + "\n")
    environment = {
        k: v
        for k, v in os.environ.items()
        if k not in ("SINAR_ENVIRONMENTS", "PYTHONPATH", "VIRTUAL_ENV")
    }
    work = tmp_path / "elsewhere"
    work.mkdir()
    smoke = subprocess.run(
        [python, "-c", SMOKE],
        cwd=work,
        env=environment,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert smoke.returncode == 0, smoke.stdout + smoke.stderr
    assert "made 7 environments from" in smoke.stdout
    assert str(ROOT) not in smoke.stdout
