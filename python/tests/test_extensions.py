"""The thesis's proposed extensions (docs/model.md section 17) as parameters like any other."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import sinar

ROOT = Path(__file__).resolve().parents[2]
ON = {
    "extensions": {
        "symmetric_learning": {"enabled": True},
        "monotony_memory": {"enabled": True},
        "evolved_control": {"enabled": True},
    }
}


def test_the_switches_are_off_by_default_and_on_when_asked():
    plain = sinar.Conar("full", seed=3)
    assert plain.params["extensions"]["symmetric_learning"]["enabled"] is False
    assert "evolved_control" not in plain.introspect()
    brain = sinar.Conar("full", seed=3, params=ON)
    world = sinar.World(sinar.environment_path("simple"), seed=1)
    for _ in range(600):
        world.step([brain])
    seen = brain.introspect()
    assert len(seen["evolved_control"]["population"]) == 20
    assert len(seen["evolved_control"]["acceptance"]) == 22
    assert seen["memory"]["patterns"], "the memory has stored what it saw"
    assert set(seen["memory"]["patterns"][0]["units"]) <= {"+", "-"}
    counts = seen["diagnostics"]["extensions"]
    assert counts["memory_looks"] == 600 // 25


def test_a_bad_extension_parameter_names_its_field():
    with pytest.raises(ValueError, match="extensions.monotony_memory.match_overlap"):
        sinar.Conar(params={"extensions": {"monotony_memory": {"enabled": True, "match_overlap": 2.0}}})
    with pytest.raises(ValueError, match="needs reasoning_control.enabled"):
        sinar.Conar("punishment", params={"extensions": {"evolved_control": {"enabled": True}}})


def test_the_example_runs_an_extension_against_the_default(tmp_path):
    example = ROOT / "python/examples/extension_vs_default.py"
    result = subprocess.run(
        [sys.executable, str(example), "--extension", "memory", "--table", "5.2",
         "--replicates", "2", "--scale", "0.01", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=600,
    )
    assert result.returncode == 0, result.stderr
    assert "Table 5.2, 2 paired runs at scale 0.01:" in result.stdout
    assert "collisions  median default" in result.stdout
    runs = sorted((tmp_path / "memory-vs-default" / "memory" / "table-5.2").glob("run-*"))
    assert len(runs) == 2
