"""Pickling and copying: every object of the package (World, Conar, the Gymnasium environments,
single and vector, and the PettingZoo one) round-trips through pickle and deepcopy, and the copy
goes on bit for bit as the original does, given the same actions."""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest

import sinar
import sinar.gym

COPIES = {
    "pickle": lambda obj: pickle.loads(pickle.dumps(obj)),
    "pickle-0": lambda obj: pickle.loads(pickle.dumps(obj, protocol=0)),
    "deepcopy": copy.deepcopy,
}


def same(a, b) -> None:
    """Equal to the bit: arrays by dtype, shape and content; dicts, lists and tuples by item."""
    if isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape
        assert np.array_equal(a, b), (a, b)
    elif isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), (a, b)
        for k in a:
            same(a[k], b[k])
    elif isinstance(a, (list, tuple)):
        assert type(a) is type(b) and len(a) == len(b), (a, b)
        for x, y in zip(a, b):
            same(x, y)
    else:
        assert a == b and type(a) is type(b), (a, b)


def turns(rng: np.random.Generator, shape) -> np.ndarray:
    return rng.uniform(-15, 15, size=shape).astype(np.float32)


@pytest.mark.parametrize("how", COPIES)
def test_world_and_conar_go_on_as_the_originals(how):
    world = sinar.World(sinar.environment_path("multi"), seed=4, robots=2)
    brain = sinar.Conar("full", seed=world.controller_seeds[0])
    rng = np.random.default_rng(0)
    for _ in range(150):
        world.step([brain, float(rng.uniform(-10, 10))])
    world.reset(seed=9)  # the copy must know the reset's seed too
    for _ in range(150):
        world.step([brain, float(rng.uniform(-10, 10))])
    world2, brain2 = COPIES[how]((world, brain))
    assert world2 is not world and brain2 is not brain
    assert (world2.iteration, brain2.steps) == (world.iteration, brain.steps) == (150, 300)
    same(world2.frames, world.frames)
    for _ in range(200):
        turn = float(rng.uniform(-10, 10))
        same(world2.step([brain2, turn]), world.step([brain, turn]))
        same(world2.frames, world.frames)
    same(brain2.introspect(), brain.introspect())
    assert brain2.to_json() == brain.to_json()


def step_all(env, actions):
    """Every step's outputs, with the events and iteration of the info (a vector env's too)."""
    out = []
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs, reward, terminated, truncated, info))
    return out


@pytest.mark.parametrize("how", COPIES)
def test_the_gym_env_goes_on_as_the_original(how):
    env = gym.make("Sinar/Corridor-v0", max_episode_steps=120)
    env.reset(seed=3)
    rng = np.random.default_rng(1)
    for _ in range(100):
        env.step(turns(rng, (1,)))
    twin = COPIES[how](env)
    actions = [turns(rng, (1,)) for _ in range(50)]
    same(step_all(twin, actions[:20]), step_all(env, actions[:20]))
    # Truncated at 120: the next episodes, reset without a seed, draw from the env's own
    # generators, which the copy carries.
    same(twin.reset(), env.reset())
    same(step_all(twin, actions[20:]), step_all(env, actions[20:]))


@pytest.mark.parametrize("how", COPIES)
@pytest.mark.parametrize("make", ["class", "make_vec"])
def test_the_vector_env_goes_on_as_the_original(how, make):
    if make == "class":
        env = sinar.gym.SinarVectorEnv(5, "maze", max_steps=30)
    else:
        env = gym.make_vec(
            "Sinar/Maze-v0", num_envs=5, vectorization_mode="vector_entry_point", max_episode_steps=30
        )
    env.reset(seed=11)
    rng = np.random.default_rng(2)
    for _ in range(45):  # across the autoreset at step 30
        env.step(turns(rng, (5, 1)))
    twin = COPIES[how](env)
    actions = [turns(rng, (5, 1)) for _ in range(70)]
    same(step_all(twin, actions), step_all(env, actions))


@pytest.mark.parametrize("how", COPIES)
def test_the_pettingzoo_env_goes_on_as_the_original(how):
    from sinar.pettingzoo import SinarParallelEnv

    env = SinarParallelEnv("multi", robots=3, max_steps=40)
    env.reset(seed=5)
    rng = np.random.default_rng(3)

    def actions():
        return {a: turns(rng, (1,)) for a in ("robot_0", "robot_1", "robot_2")}

    for _ in range(35):
        env.step(actions())
    twin = COPIES[how](env)
    assert twin.agents == env.agents
    batch = [actions() for _ in range(60)]
    for i, a in enumerate(batch):
        if not env.agents:
            same(twin.reset(), env.reset())  # the copy's own generator draws the same episode
        same(twin.step(a), env.step(a))
        assert twin.agents == env.agents, i


def test_a_bad_state_is_refused_by_name():
    with pytest.raises(ValueError, match="not a sinar.World's state"):
        sinar.World._from_state("{}")


def test_errors_pickle_as_sinar_errors():
    with pytest.raises(sinar.SinarError) as raised:
        sinar.World("size = [1, -1]\n")
    assert type(raised.value).__module__ == "sinar"
    again = pickle.loads(pickle.dumps(raised.value))
    assert type(again) is sinar.SinarError and str(again) == str(raised.value)
