"""SINAR and CONAR from Python.

* :class:`World`: a SINAR world whose robots you drive, one command per robot per step;
  frames as numpy arrays, events, ``render()`` to an RGB array.
* :class:`Conar`: the neural controller; ``step(frame) -> Command``, ``introspect()``,
  ``save``/``load``. Pass one to ``World.step`` and it answers its robot's frame.
* :mod:`sinar.lab`: experiment scripts run as ``sinar run`` runs them, locally or on Ray,
  with the runs' metrics as a DataFrame.
* :mod:`sinar.gym` and :mod:`sinar.pettingzoo`: Gymnasium and PettingZoo environments.

Errors from files, scripts and runs raise :class:`SinarError` with the ``sinar`` command's
message (file, line and field for a bad file); bad arguments raise ``ValueError``.
"""

from __future__ import annotations

import os
from pathlib import Path

from sinar._sinar import CHANNELS, SENSORS, Command, Conar, Frame, SinarError, World

__all__ = [
    "CHANNELS",
    "SENSORS",
    "Command",
    "Conar",
    "Frame",
    "SinarError",
    "World",
    "bundled_environments",
    "bundled_experiments",
    "environment_path",
    "environments_dir",
    "experiment_path",
    "experiments_dir",
]


#: The package's data: the bundled environments and experiment scripts (links to the source
#: tree's ``environments/`` and ``experiments/`` files, copied into the wheel).
DATA = Path(__file__).resolve().parent / "data"


def _toml_folder(path: Path, what: str, origin: str) -> Path:
    """``path`` if it is a folder holding ``.toml`` files, else a SinarError naming it."""
    if not path.is_dir():
        raise SinarError(f"{origin} {path} is not a folder (it should hold the {what} files)")
    if not any(path.glob("*.toml")):
        raise SinarError(f"{origin} {path} holds no .toml files (it should hold the {what} files)")
    return path


def environments_dir() -> Path:
    """The folder of the bundled environments: ``$SINAR_ENVIRONMENTS`` when set (it must be a
    folder of ``.toml`` files), otherwise the package's own copy (``sinar/data/environments``,
    part of the wheel)."""
    override = os.environ.get("SINAR_ENVIRONMENTS")
    if override:
        return _toml_folder(Path(override), "environment", "SINAR_ENVIRONMENTS=")
    return _toml_folder(DATA / "environments", "environment", "the package's folder")


def experiments_dir() -> Path:
    """The folder of the bundled experiment scripts (``table-4.1.toml``, ...), part of the
    package (``sinar/data/experiments``)."""
    return _toml_folder(DATA / "experiments", "experiment script", "the package's folder")


def bundled_environments() -> list[str]:
    """The names of the bundled environments (``simple``, ``corridor``, ...)."""
    return sorted(p.stem for p in environments_dir().glob("*.toml"))


def bundled_experiments() -> list[str]:
    """The names of the bundled experiment scripts (``table-4.1``, ``table-6.1``, ...)."""
    return sorted(p.stem for p in experiments_dir().glob("*.toml"))


def _is_name(text: str) -> bool:
    return "\n" not in text and "=" not in text and "/" not in text and not text.endswith(".toml")


def environment_path(name_or_path: str | os.PathLike[str]) -> str:
    """A bundled environment's file by name (``"simple"``), or the path or TOML text given. An
    unknown name raises SinarError listing the bundled ones."""
    text = os.fspath(name_or_path)
    if _is_name(text) and not Path(text).is_file():
        folder = environments_dir()
        candidate = folder / f"{text}.toml"
        if not candidate.is_file():
            names = ", ".join(sorted(p.stem for p in folder.glob("*.toml")))
            raise SinarError(f"no environment {text!r} in {folder} (there are: {names})")
        return str(candidate)
    return text


def experiment_path(name_or_path: str | os.PathLike[str]) -> str:
    """A bundled experiment script's file by name (``"table-4.1"``), or the path or TOML text
    given. An unknown name raises SinarError listing the bundled ones."""
    text = os.fspath(name_or_path)
    if _is_name(text) and not Path(text).is_file():
        candidate = experiments_dir() / f"{text}.toml"
        if not candidate.is_file():
            names = ", ".join(bundled_experiments())
            raise SinarError(f"no experiment script {text!r} in {experiments_dir()} (there are: {names})")
        return str(candidate)
    return text


from sinar import lab  # noqa: E402  (lab imports the names above)
