"""Gymnasium's conventions: max_episode_steps governs truncation, the fast vector env's info is
the sync one's, close() and step-before-reset raise, shapes are checked exactly, and
render_mode="human" shows a window."""

from __future__ import annotations

import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.error import ClosedEnvironmentError, DependencyNotInstalled, ResetNeeded

import sinar.gym
from conftest import _in_ci


def steps_to_truncation(env, limit: int) -> int:
    env.reset(seed=0)
    for step in range(1, limit + 1):
        *_, truncated, _ = env.step(np.zeros(env.action_space.shape, np.float32))
        if np.any(truncated):
            return step
    return -1


def test_max_episode_steps_governs_truncation():
    assert steps_to_truncation(gym.make("Sinar/Simple-v0", max_episode_steps=1500), 2000) == 1500
    assert steps_to_truncation(gym.make("Sinar/Simple-v0", max_episode_steps=7), 2000) == 7
    env = gym.make("Sinar/Simple-v0")
    assert env.spec.max_episode_steps == 1000
    assert steps_to_truncation(env, 2000) == 1000
    with pytest.raises(ValueError, match="give max_episode_steps=50"):
        gym.make("Sinar/Simple-v0", max_steps=50)
    vec = gym.make_vec(
        "Sinar/Maze-v0", num_envs=3, vectorization_mode="vector_entry_point", max_episode_steps=9
    )
    assert steps_to_truncation(vec, 100) == 9
    assert steps_to_truncation(gym.make_vec("Sinar/Maze-v0", num_envs=2), 2000) == 1000
    with pytest.raises(ValueError, match="give max_episode_steps=30 instead"):
        gym.make_vec("Sinar/Maze-v0", num_envs=2, max_steps=30)


def same_info(a: dict, b: dict) -> None:
    assert list(a) == list(b), (list(a), list(b))
    for key in a:
        assert a[key].dtype == b[key].dtype and a[key].shape == b[key].shape, key
        assert all(x == y for x, y in zip(a[key], b[key])), (key, a[key], b[key])


# A small room whose walls are 18 steps ahead of its start poses.
ROOM = """size = [60, 40]
[[start]]
name = "west"
x = 8
y = 20
heading_deg = 180
[[start]]
name = "east"
x = 50
y = 20
heading_deg = 0
"""


def test_the_fast_vector_env_gives_the_sync_info():
    make = dict(num_envs=4, max_episode_steps=25, environment=ROOM)
    sync = gym.make_vec("Sinar/Corridor-v0", vectorization_mode="sync", **make)
    fast = gym.make_vec("Sinar/Corridor-v0", vectorization_mode="vector_entry_point", **make)
    obs_s, info_s = sync.reset(seed=2)
    obs_f, info_f = fast.reset(seed=2)
    np.testing.assert_array_equal(obs_s, obs_f)
    same_info(info_s, info_f)
    rng = np.random.default_rng(0)
    seen_events = False
    for step in range(80):
        actions = rng.uniform(-2, 2, size=(4, 1)).astype(np.float32)
        if step == 2:  # a reset in mid-episode, with a list of seeds
            sync.reset(seed=[7, None, None, None])
            fast.reset(seed=[7, None, None, None])
        *outs_s, info_s = sync.step(actions)
        *outs_f, info_f = fast.step(actions)
        for x, y in zip(outs_s, outs_f):
            np.testing.assert_array_equal(x, y)
        same_info(info_s, info_f)
        seen_events |= any(bool(e) for e in info_f.get("events", []) if e is not None)
    assert seen_events, "the walls give events within 80 steps"


def closed_envs():
    from sinar.pettingzoo import SinarParallelEnv

    yield sinar.gym.SinarEnv("simple"), lambda e: e.step(np.zeros(1, np.float32))
    yield gym.make("Sinar/Simple-v0"), lambda e: e.step(np.zeros(1, np.float32))
    yield sinar.gym.SinarVectorEnv(3, "simple"), lambda e: e.step(np.zeros((3, 1), np.float32))
    yield SinarParallelEnv(), lambda e: e.step({a: np.zeros(1) for a in e.possible_agents})


@pytest.mark.parametrize("index", range(4))
def test_close_makes_later_calls_raise(index):
    env, step = list(closed_envs())[index]
    env.reset(seed=0)
    step(env)
    env.close()
    env.close()  # twice is fine
    for call in (lambda: step(env), lambda: env.reset(seed=0), env.render):
        with pytest.raises(ClosedEnvironmentError, match="closed"):
            call()


def test_step_before_reset_raises():
    with pytest.raises(ResetNeeded, match="reset"):
        sinar.gym.SinarEnv("simple").step(np.zeros(1, np.float32))
    with pytest.raises(ResetNeeded, match="reset"):
        sinar.gym.SinarVectorEnv(2, "simple").step(np.zeros((2, 1), np.float32))


def test_shapes_are_checked_exactly():
    env = sinar.gym.SinarEnv("simple")
    env.reset(seed=0)
    for bad in (np.zeros(()), np.zeros((1, 1)), np.zeros(2)):
        with pytest.raises(ValueError, match=r"must have shape \(1,\), not"):
            env.step(bad)
    vec = sinar.gym.SinarVectorEnv(4, "simple")
    vec.reset(seed=0)
    for bad in (np.zeros((1, 4)), np.zeros(4), np.zeros((4, 2)), np.zeros((2, 2))):
        with pytest.raises(ValueError, match=r"must have shape \(4, 1\), not"):
            vec.step(bad)
    fast = sinar.gym.SinarEnv("simple", speed=True)
    fast.reset(seed=0)
    fast.step(np.array([1.0, 0.01]))
    with pytest.raises(ValueError, match=r"\(2,\), not \(1,\)"):
        fast.step(np.array([1.0]))


def test_human_without_pygame_names_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "pygame", None)  # import pygame raises ImportError
    env = sinar.gym.SinarEnv("simple", render_mode="human")
    with pytest.raises(DependencyNotInstalled, match="pip install pygame"):
        env.reset(seed=0)
    with pytest.raises(ValueError, match="'human' or 'rgb_array', not 'ansi'"):
        sinar.gym.SinarEnv("simple", render_mode="ansi")


@pytest.fixture
def pygame_window(monkeypatch):
    """pygame with SDL's dummy video driver: a window that no screen shows."""
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    try:
        import pygame
    except ImportError:
        message = "pygame is not installed (scripts/python-setup.sh installs it)"
        if _in_ci():
            pytest.fail(message)
        pytest.skip(message)
    yield pygame
    pygame.display.quit()


def test_human_render_mode_shows_a_window(pygame_window):
    env = sinar.gym.SinarEnv("simple", render_mode="human")
    env.reset(seed=0)
    assert pygame_window.display.get_surface().get_size() == env.unwrapped._core.render(3.0).shape[
        1::-1
    ]
    assert env.step(np.zeros(1, np.float32))[0].shape == (201,)
    assert env.render() is None
    env.close()
    made = gym.make("Sinar/Corridor-v0", render_mode="human")
    assert made.render_mode == "human"
    made.reset(seed=0)
    made.close()
