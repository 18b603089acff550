"""A PettingZoo ``ParallelEnv``: several robots in one SINAR world, each an agent.

Every agent observes its robot's 67 distance, colour and contact readings and acts with a
direction adjustment (and a velocity adjustment with ``speed=True``), as in :mod:`sinar.gym`;
a robot's reward counts its own captures and collisions (robots colliding with each other
both pay), and its step's ``info`` holds the step's ``iteration`` and its own ``events`` (as
:mod:`sinar.gym`'s; the reset's infos are empty, so SuperSuit's merge of the reset's info
into the last step's keeps them). All agents are truncated together after ``max_steps``. Each robot stands at its own
start pose of the file (or of ``start_poses``), so there are at most as many robots as poses
(:func:`max_robots`; the bundled ``multi`` room has four).
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from sinar import _sinar, environment_path
from sinar._window import Window
from sinar.gym import _as_actions, _EpisodeOptions, _OneWorld, observation_space

__all__ = ["SinarParallelEnv", "env", "max_robots", "parallel_env"]


def max_robots(environment: str = "multi", start_poses: list[str] | None = None) -> int:
    """How many robots an episode of ``environment`` holds: one per start pose (of the file,
    or of ``start_poses``)."""
    if start_poses is not None:
        return len(start_poses)
    return len(_sinar.start_pose_names(environment_path(environment)))


class SinarParallelEnv(_OneWorld, ParallelEnv):
    """``robots`` robots in ``environment`` (default the bundled ``multi`` room, whose four start
    poses hold up to four robots; :func:`max_robots` tells for any file); see
    :class:`sinar.gym.SinarEnv` for the other arguments. ``render_mode="human"`` shows every
    step in a window (pygame)."""

    metadata = {
        "render_modes": ["human", "rgb_array"],
        "render_fps": 30,
        "name": "sinar_v0",
        "is_parallelizable": True,
    }

    def __init__(
        self,
        environment: str = "multi",
        robots: int = 2,
        *,
        max_steps: int | None = 1000,
        **options: Any,
    ):
        o = _EpisodeOptions.of(type(self), options)
        self.render_mode = o.render_mode
        self.render_scale = o.render_scale
        self._core = _sinar.Episode(
            environment_path(environment), robots=robots, **o.core(max_steps)
        )
        self.possible_agents = [f"robot_{i}" for i in range(robots)]
        self.agents: list[str] = []
        self._observation_space = observation_space(self._core.observation_len // 3)
        self._action_space = o.action_space()
        self._rng = np.random.default_rng()
        self._window = Window(self.metadata["render_fps"]) if o.render_mode == "human" else None

    @functools.lru_cache(maxsize=None)  # noqa: B019  (one space per agent, for ever)
    def observation_space(self, agent: str):
        return self._observation_space

    @functools.lru_cache(maxsize=None)  # noqa: B019
    def action_space(self, agent: str):
        return self._action_space

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None):
        self._check("reset")
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        obs = self._core.reset(int(self._rng.integers(2**63)))
        self.agents = list(self.possible_agents)
        self._show()
        return (
            {a: obs[i] for i, a in enumerate(self.agents)},
            {a: {} for a in self.agents},
        )

    def step(self, actions: dict[str, Any]):
        self._check("step")
        if not self.agents:
            raise ValueError("the episode is over (or not begun); call reset()")
        unknown = [a for a in actions if a not in self.agents]
        if unknown:
            raise ValueError(
                f"no agent {', '.join(map(repr, unknown))} in this episode "
                f"(its agents: {', '.join(self.agents)})"
            )
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for {', '.join(missing)}")
        rows = np.concatenate(
            [
                _as_actions(actions[a], self._action_space.shape, f"{a}'s action")
                for a in self.possible_agents
            ]
        )
        obs, rewards, truncated = self._core.step(rows)
        agents = self.agents
        observations = {a: obs[i] for i, a in enumerate(agents)}
        rewards_by = {a: float(rewards[i]) for i, a in enumerate(agents)}
        terminations = {a: False for a in agents}
        truncations = {a: bool(truncated) for a in agents}
        # Each agent's own events, as sinar.gym's info gives its one robot's: what a learner's
        # callback (through SuperSuit too) counts captures and collisions from.
        events: list[list[Any]] = [[] for _ in agents]
        for event in self._core.events:
            events[event["robot"]].append(event)
        infos = {
            a: {"iteration": self._core.steps, "events": events[i]} for i, a in enumerate(agents)
        }
        if truncated:
            self.agents = []
        self._show()
        return observations, rewards_by, terminations, truncations, infos


def parallel_env(**kwargs: Any) -> SinarParallelEnv:
    """PettingZoo's conventional constructor name."""
    return SinarParallelEnv(**kwargs)


def env(**kwargs: Any):
    """The same environment under PettingZoo's AEC API (``parallel_to_aec``), which
    ``pettingzoo.test.api_test`` and ``render_test`` take."""
    return parallel_to_aec(SinarParallelEnv(**kwargs))
