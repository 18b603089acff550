"""sinar.gym: the registered environments, the checker, the vector environment."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sinar
import sinar.gym


@pytest.mark.parametrize(
    "env_id", ["Sinar/Simple-v0", "Sinar/Corridor-v0", "Sinar/Diverse-v0", "Sinar/Maze-v0"]
)
def test_registered_environments_pass_check_env(env_id):
    env = gym.make(env_id, render_mode="rgb_array", max_episode_steps=200)
    with warnings.catch_warnings():
        # Degrees, not [-1, 1]: the checker only recommends normalised actions.
        warnings.filterwarnings("ignore", message=".*symmetric and normalized space.*")
        check_env(env.unwrapped, skip_render_check=False)
    obs, _ = env.reset(seed=1)
    assert obs.shape == (3 * sinar.SENSORS,) and obs.dtype == np.float32
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape[2] == 3


def test_speed_adds_an_action_and_every_bundled_room_is_registered():
    env = sinar.gym.SinarEnv("corridor", speed=True)
    assert env.action_space.shape == (2,)

    def straight(speed_up: float) -> np.ndarray:
        obs, _ = env.reset(seed=0)
        trace = [obs]
        for _ in range(30):
            obs, *_ = env.step(np.array([0.0, speed_up], dtype=np.float32))
            trace.append(obs)
        return np.array(trace)

    # The second action changes the speed: the same start and turns, other readings.
    np.testing.assert_array_equal(straight(0.0), straight(0.0))
    assert not np.array_equal(straight(0.0), straight(env.action_space.high[1]))
    for name in sinar.bundled_environments():
        assert name in sinar.gym.ENVIRONMENT_IDS.values(), name


def rollout(env, seed: int, steps: int):
    obs, _ = env.reset(seed=seed)
    trace = [obs]
    rewards = []
    rng = np.random.default_rng(0)
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform(-15, 15, size=(1,)))
        trace.append(obs)
        rewards.append(reward)
        if truncated:
            obs, _ = env.reset()
    return np.array(trace), np.array(rewards)


def test_same_seed_same_arrays():
    a = rollout(sinar.gym.SinarEnv("diverse", max_steps=150), 11, 400)
    b = rollout(sinar.gym.SinarEnv("diverse", max_steps=150), 11, 400)
    c = rollout(sinar.gym.SinarEnv("diverse", max_steps=150), 12, 400)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    assert not np.array_equal(a[0], c[0])


def test_default_rewards_punish_collisions_and_are_configurable():
    env = sinar.gym.SinarEnv("simple", max_steps=400)
    env.reset(seed=0)
    total = sum(env.step(np.zeros(1))[1] for _ in range(400))
    assert total <= -1, "straight ahead from the centre meets the wall"
    env = sinar.gym.SinarEnv("simple", max_steps=400, rewards={"collision": 0.0, "step": 0.5})
    env.reset(seed=0)
    total = sum(env.step(np.zeros(1))[1] for _ in range(400))
    assert total == pytest.approx(200.0)
    with pytest.raises(ValueError, match="unknown reward"):
        sinar.gym.SinarEnv("simple", rewards={"bonus": 1.0})


def test_bad_actions_raise_and_leave_the_world_unchanged():
    env = sinar.gym.SinarEnv("simple")
    env.reset(seed=3)
    env.step(np.array([4.0]))
    reference = sinar.gym.SinarEnv("simple")
    reference.reset(seed=3)
    reference.step(np.array([4.0]))
    for bad in (np.array([np.nan]), np.array([np.inf]), np.zeros(2), np.zeros((3, 1)), "x"):
        with pytest.raises(ValueError):
            env.step(bad)
    a = env.step(np.array([-2.0]))
    b = reference.step(np.array([-2.0]))
    np.testing.assert_array_equal(a[0], b[0])
    assert a[4]["iteration"] == b[4]["iteration"] == 2


def test_bad_environment_is_a_sinar_error():
    with pytest.raises(sinar.SinarError, match=r"<string>:1:\d+: field `size`"):
        sinar.gym.SinarEnv("size = [1, -1]\n")


def test_vector_env_is_the_single_envs_stepped_together():
    n, steps = 8, 300
    vec = sinar.gym.SinarVectorEnv(n, "maze", max_steps=120)
    assert isinstance(vec, gym.vector.VectorEnv)
    singles = [sinar.gym.SinarEnv("maze", max_steps=120) for _ in range(n)]
    obs, _ = vec.reset(seed=40)
    assert obs.shape == (n, 3 * sinar.SENSORS) and obs.dtype == np.float32
    assert vec.observation_space.contains(obs)
    single_obs = np.stack([e.reset(seed=40 + i)[0] for i, e in enumerate(singles)])
    np.testing.assert_array_equal(obs, single_obs)
    rng = np.random.default_rng(1)
    pending = [False] * n
    for _ in range(steps):
        actions = rng.uniform(-15, 15, size=(n, 1)).astype(np.float32)
        obs, rewards, terminated, truncated, _ = vec.step(actions)
        for i, env in enumerate(singles):
            if pending[i]:
                o, r, tr = env.reset()[0], 0.0, False
            else:
                o, r, _, tr, _ = env.step(actions[i])
            pending[i] = tr
            np.testing.assert_array_equal(obs[i], o)
            assert rewards[i] == r and truncated[i] == tr
        assert not terminated.any()


def test_vector_env_refuses_bad_actions_whole():
    vec = sinar.gym.SinarVectorEnv(4, "simple")
    vec.reset(seed=0)
    first, *_ = vec.step(np.zeros((4, 1)))
    twin = sinar.gym.SinarVectorEnv(4, "simple")
    twin.reset(seed=0)
    twin.step(np.zeros((4, 1)))
    actions = np.zeros((4, 1))
    actions[2] = np.nan
    with pytest.raises(ValueError, match="action 2"):
        vec.step(actions)
    with pytest.raises(ValueError):
        vec.step(np.zeros((3, 1)))
    np.testing.assert_array_equal(vec.step(np.ones((4, 1)))[0], twin.step(np.ones((4, 1)))[0])


def test_make_vec_uses_the_rust_vector_env():
    vec = gym.make_vec("Sinar/Corridor-v0", num_envs=3, vectorization_mode="vector_entry_point")
    assert isinstance(vec.unwrapped, sinar.gym.SinarVectorEnv)
    obs, _ = vec.reset(seed=5)
    assert obs.shape == (3, 3 * sinar.SENSORS)
