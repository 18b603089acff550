"""Gymnasium environments of the bundled rooms (``import sinar.gym`` registers them).

``gymnasium.make("Sinar/Simple-v0")`` and likewise ``Corridor``, ``Diverse``, ``Maze``,
``Dynamic``, ``Multi`` and ``DiverseInner``: one robot, the observation its 67 distance,
67 colour and 67 contact readings (a Box of 201 float32: distances and colours in [0, 1],
contacts +1 for a target's touch, −1 for a collision, 0 none), the action its direction
adjustment in degrees (and, with ``speed=True``, its velocity adjustment), the reward +1 per
capture and −1 per collision unless ``rewards`` says otherwise. Episodes are truncated by
Gymnasium's ``TimeLimit`` after ``max_episode_steps`` (1000 unless ``gymnasium.make`` is given
another; the thesis's runs never end, so they are never terminated).

``gymnasium.make_vec("Sinar/Simple-v0", num_envs=64, vectorization_mode="vector_entry_point")``
(or :class:`SinarVectorEnv` directly) steps all the worlds inside Rust in one call, in
parallel.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.error import ClosedEnvironmentError, ResetNeeded
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from sinar import SENSORS, _sinar, environment_path
from sinar._window import Window, check_render_mode

__all__ = ["SinarEnv", "SinarVectorEnv", "ENVIRONMENT_IDS", "observation_space", "action_space"]

#: Steps after which ``gymnasium.make``'s ``TimeLimit`` truncates an episode, unless it is given
#: ``max_episode_steps``.
MAX_EPISODE_STEPS = 1000

#: An episode limit no episode reaches: the environment's own when ``max_steps`` is None.
_NO_LIMIT = 2**64 - 1

#: Gymnasium id -> bundled environment.
ENVIRONMENT_IDS = {
    "Sinar/Simple-v0": "simple",
    "Sinar/Corridor-v0": "corridor",
    "Sinar/Diverse-v0": "diverse",
    "Sinar/DiverseInner-v0": "diverse-inner",
    "Sinar/Maze-v0": "maze",
    "Sinar/Dynamic-v0": "dynamic",
    "Sinar/Multi-v0": "multi",
}


def observation_space(sensors: int = SENSORS) -> spaces.Box:
    """Distances and colours in [0, 1], then contacts in [−1, 1], one of each per ray."""
    low = np.concatenate([np.zeros(2 * sensors), -np.ones(sensors)]).astype(np.float32)
    return spaces.Box(low=low, high=np.ones(3 * sensors, dtype=np.float32), dtype=np.float32)


def action_space(max_turn_deg: float, speed: bool, max_velocity_delta: float) -> spaces.Box:
    """The direction adjustment in degrees, and the velocity adjustment with ``speed``."""
    if speed:
        high = np.array([max_turn_deg, max_velocity_delta], dtype=np.float32)
    else:
        high = np.array([max_turn_deg], dtype=np.float32)
    return spaces.Box(low=-high, high=high, dtype=np.float32)


def _as_actions(actions: Any, shape: tuple[int, ...], what: str) -> np.ndarray:
    """``actions`` as float64 numbers of exactly ``shape`` (a ValueError naming ``what`` and
    both shapes otherwise), as rows of (direction, velocity) or direction alone."""
    try:
        a = np.asarray(actions, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{what} must be numbers of shape {shape}, not {actions!r}") from e
    if a.shape != shape:
        raise ValueError(f"{what} must have shape {shape}, not {a.shape}")
    return np.ascontiguousarray(a.reshape(-1, shape[-1]))


@dataclass(frozen=True, kw_only=True)
class _EpisodeOptions:
    """The keyword arguments :class:`SinarEnv`, :class:`SinarVectorEnv` and
    :class:`sinar.pettingzoo.SinarParallelEnv` share, with their defaults (each environment's
    ``max_steps`` is its own: the three limits mean different things)."""

    render_mode: str | None = None
    rewards: dict[str, float] | None = None
    speed: bool = False
    max_turn_deg: float = 15.0
    max_velocity_delta: float = 0.1
    start_poses: list[str] | None = None
    render_scale: float = 3.0

    @classmethod
    def of(cls, owner: type, options: dict[str, Any]) -> _EpisodeOptions:
        """The options given to ``owner``'s constructor; an unknown keyword raises the
        TypeError the constructor itself would, and so does a render mode other than
        ``"human"`` and ``"rgb_array"``."""
        known = {f.name for f in fields(cls)}
        for name in options:
            if name not in known:
                raise TypeError(
                    f"{owner.__name__}.__init__() got an unexpected keyword argument {name!r}"
                )
        made = cls(**options)
        check_render_mode(made.render_mode)
        return made

    def core(self, max_steps: int | None) -> dict[str, Any]:
        """The keyword arguments of the Rust episodes (one world, a vector of worlds, or
        several robots in one); ``max_steps=None``: no limit of their own."""
        if max_steps is not None and (
            isinstance(max_steps, bool) or not isinstance(max_steps, int)
        ):
            raise ValueError(f"max_steps must be a whole number or None, not {max_steps!r}")
        if max_steps is not None and max_steps < 1:
            raise ValueError(f"max_steps must be at least 1, not {max_steps}")
        return {
            "seed": 0,
            "max_steps": _NO_LIMIT if max_steps is None else max_steps,
            "rewards": self.rewards,
            "start_poses": self.start_poses,
            "max_turn_deg": self.max_turn_deg,
            "max_velocity_delta": self.max_velocity_delta if self.speed else 0.0,
        }

    def action_space(self) -> spaces.Box:
        """One robot's action space under these options."""
        return action_space(self.max_turn_deg, self.speed, self.max_velocity_delta)


class _Lifecycle:
    """``step`` before ``reset`` raises ResetNeeded, anything after ``close`` raises
    ClosedEnvironmentError (``close`` itself may be called again)."""

    _closed = False
    _reset_done = False

    def _check(self, call: str, needs_reset: bool = False) -> None:
        if self._closed:
            raise ClosedEnvironmentError(f"{call}() on a closed {type(self).__name__}")
        if needs_reset and not self._reset_done:
            raise ResetNeeded(f"{call}() before reset(): call reset() first")


class _OneWorld(_Lifecycle):
    """The drawing of an environment of one world (one robot's or several robots'):
    ``render`` and the ``human`` window draw the episode's ``_core`` at ``render_scale``."""

    _core: Any
    _window: Window | None
    render_mode: str | None
    render_scale: float

    def render(self):
        self._check("render")
        if self.render_mode == "rgb_array":
            return self._core.render(self.render_scale)
        return None

    def _show(self) -> None:
        if self._window is not None:
            self._window.show(self._core.render(self.render_scale))

    def close(self):
        if self._window is not None:
            self._window.close()
        self._closed = True


class SinarEnv(_OneWorld, gym.Env):
    """One robot in a SINAR world, driven by an agent.

    ``environment`` is a bundled environment's name, a file or TOML text; ``rewards`` a dict
    over ``capture`` (default 1), ``collision`` (default −1), ``attractive`` (a target's touch,
    default 0) and ``step`` (every step, default 0); ``start_poses`` names the poses an episode
    may start from (default: all of the file's, one drawn per episode); actions are clipped to
    ±``max_turn_deg`` (and ±``max_velocity_delta``). ``max_steps`` truncates episodes by the
    environment itself (default None: never; ``gymnasium.make`` truncates them with its
    ``TimeLimit`` after ``max_episode_steps`` instead). ``render_mode="human"`` shows every
    step in a window (pygame).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 30}

    def __init__(
        self, environment: str = "simple", *, max_steps: int | None = None, **options: Any
    ):
        o = _EpisodeOptions.of(type(self), options)
        self.render_mode = o.render_mode
        self.render_scale = o.render_scale
        self._core = _sinar.Episode(environment_path(environment), robots=1, **o.core(max_steps))
        self.observation_space = observation_space(self._core.observation_len // 3)
        self.action_space = o.action_space()
        self._seeded = False
        self._window = Window(self.metadata["render_fps"]) if o.render_mode == "human" else None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        self._check("reset")
        super().reset(seed=seed)
        if seed is None and not self._seeded:
            seed = int(self.np_random.integers(2**63))
        self._seeded = True
        obs = self._core.reset(seed)
        self._reset_done = True
        self._show()
        return obs[0], {"iteration": 0}

    def step(self, action):
        self._check("step", needs_reset=True)
        rows = _as_actions(action, self.action_space.shape, "the action")
        obs, rewards, truncated = self._core.step(rows)
        info = {"iteration": self._core.steps, "events": self._core.events}
        self._show()
        return obs[0], float(rewards[0]), False, bool(truncated), info



class SinarVectorEnv(_Lifecycle, VectorEnv):
    """``num_envs`` one-robot worlds stepped in parallel inside Rust in one call (no Python
    loop per world). Sub-environment i of ``reset(seed=s)`` is seeded with ``s + i``. Episodes
    are truncated after ``max_episode_steps`` (``max_steps`` is the same limit under its older
    name); one that ends is reset on the next call to ``step`` (Gymnasium's "next step"
    autoreset), which returns its first observation with reward 0. ``info`` holds what the
    sync and async vector environments give: ``iteration`` (every sub-environment's step
    count) and ``events`` (the step's events, where a sub-environment stepped rather than
    reset), each with its ``_iteration`` / ``_events`` mask."""

    metadata = {
        "render_modes": ["rgb_array"],
        "render_fps": 30,
        "autoreset_mode": AutoresetMode.NEXT_STEP,
    }

    def __init__(
        self,
        num_envs: int = 64,
        environment: str = "simple",
        *,
        max_episode_steps: int | None = None,
        max_steps: int | None = None,
        **options: Any,
    ):
        if options.get("render_mode") == "human":
            raise ValueError(
                "render_mode='human' is for one environment; a vector environment renders "
                "'rgb_array' (one picture per sub-environment)"
            )
        if max_steps is not None and max_episode_steps is not None and max_steps != max_episode_steps:
            raise ValueError(
                f"max_steps={max_steps} disagrees with max_episode_steps={max_episode_steps} "
                "(gymnasium.make_vec passes the registered one): give "
                f"max_episode_steps={max_steps} instead"
            )
        limit = max_episode_steps if max_episode_steps is not None else max_steps
        o = _EpisodeOptions.of(type(self), options)
        self.num_envs = num_envs
        self.render_mode = o.render_mode
        self.render_scale = o.render_scale
        self._core = _sinar.VecEpisodes(
            environment_path(environment),
            num_envs,
            **o.core(MAX_EPISODE_STEPS if limit is None else limit),
        )
        self.single_observation_space = observation_space(self._core.observation_len // 3)
        self.single_action_space = o.action_space()
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._seeded = False

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        self._check("reset")
        super().reset(seed=seed if isinstance(seed, int) else None)
        if isinstance(seed, int):
            seeds = [seed + i for i in range(self.num_envs)]
        elif seed is None:
            if self._seeded:
                seeds = None
            else:
                base = int(self.np_random.integers(2**62))
                seeds = [base + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
        self._seeded = True
        obs = self._core.reset(seeds)
        self._reset_done = True
        return obs, self._infos()

    def step(self, actions):
        self._check("step", needs_reset=True)
        rows = _as_actions(actions, self.action_space.shape, "the actions")
        obs, rewards, terminated, truncated = self._core.step(rows)
        return obs, rewards, terminated, truncated, self._infos()

    def _infos(self) -> dict[str, np.ndarray]:
        """The info of the sync and async vector environments: every sub-environment's
        ``iteration``, and the ``events`` of those that stepped (not those reset), masked."""
        iterations, events, stepped = self._core.infos()
        info = {"iteration": iterations, "_iteration": np.ones(self.num_envs, dtype=bool)}
        if stepped.any():
            info["events"] = events
            info["_events"] = stepped
        return info

    def close_extras(self, **kwargs: Any) -> None:
        self._closed = True

    def render(self):
        self._check("render")
        if self.render_mode == "rgb_array":
            return tuple(self._core.render(i, self.render_scale) for i in range(self.num_envs))
        return None


def _register() -> None:
    for env_id, name in ENVIRONMENT_IDS.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point="sinar.gym:_make",
            vector_entry_point="sinar.gym:SinarVectorEnv",
            max_episode_steps=MAX_EPISODE_STEPS,
            kwargs={"environment": name},
        )


def _make(**kwargs: Any) -> SinarEnv:
    """``gymnasium.make``'s entry point: a :class:`SinarEnv`, whose episodes the ``TimeLimit``
    of ``max_episode_steps`` truncates. A ``max_steps`` of its own would cut them sooner than
    ``max_episode_steps`` says, so it is refused here."""
    if "max_steps" in kwargs:
        raise ValueError(
            f"gymnasium.make: give max_episode_steps={kwargs['max_steps']} (Gymnasium's "
            "TimeLimit truncates the episodes) instead of max_steps"
        )
    return SinarEnv(**kwargs)


_register()
