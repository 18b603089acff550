"""The type stubs (python/sinar/_sinar.pyi) against mypy: every Python example of
docs/python.md type-checks, and each call of a list of wrong ones is an error."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest

from conftest import ROOT, _in_ci

# One per line; mypy must report an error on every one of these lines.
WRONG = [
    'world.step("left")',
    "world.step(1.5)",
    'world.step(b"xx")',
    "world.step([brain, 'left'])",
    "world.step({0: 1.0})",
    'world.frame("0")',
    'sinar.World(3, seed="1")',
    'sinar.Conar("newest")',
    'sinar.Conar(seed="1")',
    "brain.step(3.0)",
    'world.render(scale="big")',
    'sinar.Command(direction_deg="x")',
    "world.iteration = 3",
]


def mypy(tmp_path, files: dict[str, str]) -> subprocess.CompletedProcess[str]:
    try:
        import mypy  # noqa: F401
    except ImportError:
        message = "mypy is not installed (scripts/python-setup.sh installs it)"
        if _in_ci():
            pytest.fail(message)
        pytest.skip(message)
    for name, text in files.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--ignore-missing-imports", "--no-error-summary",
         "--cache-dir", str(tmp_path / ".mypy_cache"), *files],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )


def docs_examples() -> list[str]:
    text = (ROOT / "docs" / "python.md").read_text(encoding="utf-8")
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def test_the_docs_examples_type_check(tmp_path):
    examples = docs_examples()
    assert len(examples) >= 5 and any("world.step([brain" in e for e in examples)
    files = {f"example_{i}.py": e for i, e in enumerate(examples)}
    result = mypy(tmp_path, files)
    assert result.returncode == 0, result.stdout + result.stderr


def test_wrong_calls_do_not_type_check(tmp_path):
    head = 'import sinar\nworld = sinar.World("simple")\nbrain = sinar.Conar()\n'
    first = head.count("\n") + 1
    result = mypy(tmp_path, {"wrong.py": head + "\n".join(WRONG) + "\n"})
    flagged = {int(m) for m in re.findall(r"^wrong\.py:(\d+): error", result.stdout, re.M)}
    missed = [call for i, call in enumerate(WRONG, start=first) if i not in flagged]
    assert not missed, f"mypy accepts {missed}:\n{result.stdout}"
