"""Type stubs of the extension module sinar._sinar (Rust, crates/sinar-py)."""

from __future__ import annotations

import os
from typing import Any, Literal, Sequence, TypedDict, overload

import numpy as np
import numpy.typing as npt

SENSORS: int
CHANNELS: int

class SinarError(Exception):
    """A file, script or run that SINAR cannot use; the message is the `sinar` command's."""

class Event(TypedDict):
    iteration: int
    robot: int
    kind: Literal["repulsive", "rear", "attractive", "capture", "monotony"]
    x: float
    y: float

class Frames(TypedDict):
    distances: npt.NDArray[np.float64]
    colours: npt.NDArray[np.float64]
    contacts: npt.NDArray[np.int8]
    pose: npt.NDArray[np.float64]
    iteration: int

class Command:
    """A direction adjustment in degrees (positive turns left), a velocity adjustment, and
    whether the controller detected a monotony."""

    def __init__(
        self, direction_deg: float = 0.0, velocity_delta: float = 0.0, monotony: bool = False
    ) -> None: ...
    @property
    def direction_deg(self) -> float: ...
    @property
    def velocity_delta(self) -> float: ...
    @property
    def monotony(self) -> bool: ...

class Frame:
    """One robot's readings at the end of an iteration."""

    def __init__(
        self,
        distances: Sequence[float],
        colours: Sequence[float],
        contact: tuple[Literal["attractive", "repulsive"], int | None] | None = None,
        iteration: int = 0,
    ) -> None: ...
    @property
    def iteration(self) -> int: ...
    @property
    def distances(self) -> npt.NDArray[np.float64]: ...
    @property
    def colours(self) -> npt.NDArray[np.float64]: ...
    @property
    def contact(self) -> tuple[str, int | None] | None: ...
    @property
    def contacts(self) -> npt.NDArray[np.int8]: ...

FrameLike = Frame | dict[str, Any]
#: One robot's command in World.step: a Command, a Conar (which answers its robot's frame), a
#: direction in degrees, or a (direction, velocity) pair.
CommandLike = Command | Conar | float | tuple[float, float]
#: World.step's commands, one per robot: a list or tuple (of one kind, or mixed), or a float
#: array of directions (robots) or of (direction, velocity) rows (robots x 2). Lists are
#: invariant, so World.step has an overload for a list variable of each kind.
Commands = list[CommandLike] | tuple[CommandLike, ...] | npt.NDArray[np.floating[Any]]

class World:
    """A SINAR world whose robots you drive, one command (or a Conar) per robot per step."""

    def __init__(
        self,
        env: str | os.PathLike[str],
        seed: int = 1,
        robots: int = 1,
        start_poses: list[str] | None = None,
        phase: str | None = None,
    ) -> None: ...
    def reset(self, seed: int | None = None) -> None: ...
    @overload
    def step(self, commands: list[CommandLike]) -> list[Event]: ...
    @overload
    def step(self, commands: tuple[CommandLike, ...]) -> list[Event]: ...
    @overload
    def step(self, commands: list[float]) -> list[Event]: ...
    @overload
    def step(self, commands: list[int]) -> list[Event]: ...
    @overload
    def step(self, commands: list[Command]) -> list[Event]: ...
    @overload
    def step(self, commands: list[Conar]) -> list[Event]: ...
    @overload
    def step(self, commands: list[tuple[float, float]]) -> list[Event]: ...
    @overload
    def step(self, commands: npt.NDArray[np.floating[Any]]) -> list[Event]: ...
    @property
    def frames(self) -> Frames: ...
    def frame(self, robot: int) -> Frame: ...
    @property
    def events(self) -> list[Event]: ...
    def render(self, scale: float = 3.0) -> npt.NDArray[np.uint8]: ...
    @property
    def iteration(self) -> int: ...
    @property
    def robots(self) -> int: ...
    @property
    def sensor_angles_deg(self) -> npt.NDArray[np.float64]: ...
    @property
    def size(self) -> tuple[float, float]: ...
    @property
    def controller_seeds(self) -> list[int]: ...
    @property
    def name(self) -> str: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...
    @staticmethod
    def _from_state(state: str) -> World: ...

class Conar:
    """CONAR, the neural controller: original (ch. 3), punishment (ch. 4) or full (ch. 5)."""

    def __init__(
        self,
        variant: Literal["original", "punishment", "full"] = "full",
        params: dict[str, Any] | str | os.PathLike[str] | None = None,
        seed: int = 0,
    ) -> None: ...
    def step(self, frame: FrameLike) -> Command: ...
    def introspect(self) -> dict[str, Any]: ...
    @property
    def params(self) -> dict[str, Any]: ...
    @property
    def steps(self) -> int: ...
    def save(self, path: str | os.PathLike[str]) -> None: ...
    @staticmethod
    def load(path: str | os.PathLike[str]) -> Conar: ...
    def to_json(self) -> str: ...
    @staticmethod
    def from_json(text: str) -> Conar: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...

class Episode:
    """The Rust side of sinar.gym.SinarEnv and sinar.pettingzoo.SinarParallelEnv."""

    def __init__(
        self,
        env: str | os.PathLike[str],
        seed: int = 0,
        robots: int = 1,
        max_steps: int = 1000,
        rewards: dict[str, float] | None = None,
        start_poses: list[str] | None = None,
        max_turn_deg: float = 15.0,
        max_velocity_delta: float = 0.0,
    ) -> None: ...
    @property
    def observation_len(self) -> int: ...
    @property
    def robots(self) -> int: ...
    @property
    def steps(self) -> int: ...
    def reset(self, seed: int | None = None) -> npt.NDArray[np.float32]: ...
    def observe(self) -> npt.NDArray[np.float32]: ...
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float64], bool]: ...
    @property
    def events(self) -> list[Event]: ...
    @property
    def poses(self) -> npt.NDArray[np.float64]: ...
    def render(self, scale: float = 3.0) -> npt.NDArray[np.uint8]: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...
    @staticmethod
    def _from_state(state: str) -> Episode: ...

class VecEpisodes:
    """The Rust side of sinar.gym.SinarVectorEnv."""

    def __init__(
        self,
        env: str | os.PathLike[str],
        count: int,
        seed: int = 0,
        max_steps: int = 1000,
        rewards: dict[str, float] | None = None,
        start_poses: list[str] | None = None,
        max_turn_deg: float = 15.0,
        max_velocity_delta: float = 0.0,
    ) -> None: ...
    @property
    def count(self) -> int: ...
    @property
    def observation_len(self) -> int: ...
    def reset(self, seeds: list[int | None] | None = None) -> npt.NDArray[np.float32]: ...
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> tuple[
        npt.NDArray[np.float32], npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.bool_]
    ]: ...
    def infos(
        self,
    ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.object_], npt.NDArray[np.bool_]]: ...
    def render(self, index: int = 0, scale: float = 3.0) -> npt.NDArray[np.uint8]: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...
    @staticmethod
    def _from_state(state: str) -> VecEpisodes: ...

def start_pose_names(env: str | os.PathLike[str]) -> list[str]: ...

def script_info(
    script: str,
    replicates: int | None = None,
    iterations: int | None = None,
    scale: float | None = None,
) -> tuple[str, int]: ...
def run(
    script: str,
    out: str | os.PathLike[str],
    environments: str | os.PathLike[str],
    replicates: int | None = None,
    iterations: int | None = None,
    scale: float | None = None,
    jobs: int = 0,
    resume: bool = False,
    pictures: bool = True,
) -> tuple[list[dict[str, Any]], str]: ...
def run_one(
    script: str,
    out: str | os.PathLike[str],
    environments: str | os.PathLike[str],
    replicate: int,
    replicates: int | None = None,
    iterations: int | None = None,
    scale: float | None = None,
    pictures: bool = True,
) -> str: ...
def kept_run(
    script: str,
    out: str | os.PathLike[str],
    environments: str | os.PathLike[str],
    replicate: int,
    replicates: int | None = None,
    iterations: int | None = None,
    scale: float | None = None,
) -> str | None: ...
def write_summaries(
    script: str,
    out: str | os.PathLike[str],
    summaries: list[str],
    replicates: int | None = None,
    iterations: int | None = None,
    scale: float | None = None,
) -> tuple[list[dict[str, Any]], str]: ...
def sweep_shard(
    sweep: str | os.PathLike[str],
    out: str | os.PathLike[str],
    environments: str | os.PathLike[str],
    index: int = 0,
    count: int = 1,
    jobs: int = 0,
    resume: bool = False,
    pictures: bool = True,
    replicates: int | None = None,
    scale: float | None = None,
) -> str: ...
def merge_shards(out: str | os.PathLike[str], sources: list[str | os.PathLike[str]]) -> list[str]: ...
