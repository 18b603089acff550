"""sinar.pettingzoo: several robots in one world."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
from pettingzoo.test import parallel_api_test  # noqa: E402

import sinar  # noqa: E402
from sinar.pettingzoo import SinarParallelEnv  # noqa: E402


def test_passes_parallel_api_test():
    parallel_api_test(SinarParallelEnv(robots=3, max_steps=200), num_cycles=300)


# Two robots face to face in an empty room, 50 apart: each is in the other's sensors.
FACE_TO_FACE = """
name = "face to face"
size = [150, 100]

[[start]]
name = "west"
x = 50
y = 50
heading_deg = 0

[[start]]
name = "east"
x = 100
y = 50
heading_deg = 180
"""

# What the colour sensors read of another robot (its hue, green, over 360) and of a wall.
ROBOT_COLOUR, WALL_COLOUR = 120 / 360, 240 / 360


def _colours(observation):
    return observation[sinar.SENSORS : 2 * sinar.SENSORS]


def test_robots_share_one_world(tmp_path):
    """The agents are robots of one world: each sees the other's body, one robot's turns change
    what the other senses (while the other's own path stays the same), and every agent's pose
    comes from that one world's state."""
    room = tmp_path / "face-to-face.toml"
    room.write_text(FACE_TO_FACE)

    # At the start the east robot sees the west one ahead of it (green among the walls' blue);
    # alone at the same start pose, it sees only walls.
    together, _ = SinarParallelEnv(str(room), robots=2).reset(seed=1)
    alone, _ = SinarParallelEnv(str(room), robots=1, start_poses=["east"]).reset(seed=1)
    assert np.isclose(_colours(together["robot_1"]), ROBOT_COLOUR).any()
    assert np.isclose(_colours(together["robot_0"]), ROBOT_COLOUR).any()
    assert not np.isclose(_colours(alone["robot_0"]), ROBOT_COLOUR).any()
    assert np.isclose(_colours(alone["robot_0"]), WALL_COLOUR).any()

    def run(west_turn_deg: float, steps: int = 12):
        """The east robot goes straight; the west one turns by `west_turn_deg` a step."""
        env = SinarParallelEnv(str(room), robots=2, max_steps=100)
        env.reset(seed=1)
        east_readings, east_poses, poses = [], [], []
        for _ in range(steps):
            actions = {
                "robot_0": np.array([west_turn_deg], np.float32),
                "robot_1": np.zeros(1, np.float32),
            }
            obs, *_ = env.step(actions)
            east_readings.append(obs["robot_1"])
            world_poses = np.array(env._core.poses)
            poses.append(world_poses)
            east_poses.append(world_poses[1])
        return np.array(east_readings), np.array(east_poses), np.array(poses)

    straight, turning = run(0.0), run(15.0)
    # One world's state holds both robots' poses, and the west robot's turns moved it there.
    assert straight[2].shape == (12, 2, 3)
    assert not np.allclose(straight[2][:, 0], turning[2][:, 0])
    # The east robot's own path does not depend on the west one's action...
    np.testing.assert_array_equal(straight[1], turning[1])
    # ...but what it senses does: the west robot's body moved out of its view.
    assert not np.array_equal(straight[0], turning[0])


def test_episodes_repeat_by_seed():
    def run(seed):
        env = SinarParallelEnv(robots=4, max_steps=100)
        obs, _ = env.reset(seed=seed)
        trace = [np.stack([obs[a] for a in env.possible_agents])]
        while env.agents:
            actions = {a: np.array([5.0 * (i - 1.5)], np.float32) for i, a in enumerate(env.agents)}
            obs, rewards, term, trunc, _ = env.step(actions)
            if obs:
                trace.append(np.stack([obs[a] for a in env.possible_agents]))
        return np.array(trace)

    a, b = run(3), run(3)
    np.testing.assert_array_equal(a, b)
    assert a.shape == (101, 4, 3 * sinar.SENSORS)
    assert not np.array_equal(a, run(4)), "another seed, another episode"


def test_missing_or_bad_actions_raise():
    env = SinarParallelEnv(robots=2)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="robot_1"):
        env.step({"robot_0": np.zeros(1)})
    with pytest.raises(ValueError):
        env.step({"robot_0": np.zeros(1), "robot_1": np.array([np.nan])})
    with pytest.raises(sinar.SinarError):
        SinarParallelEnv("simple", robots=2)  # one start pose for two robots


def test_unknown_agents_are_refused():
    env = SinarParallelEnv(robots=2)
    env.reset(seed=0)
    actions = {"robot_0": np.zeros(1), "robot_1": np.zeros(1), "robot_9": np.zeros(1)}
    with pytest.raises(ValueError, match=r"no agent 'robot_9' in this episode"):
        env.step(actions)
    with pytest.raises(ValueError, match=r"robot_1's action must have shape \(1,\)"):
        env.step({"robot_0": np.zeros(1), "robot_1": np.zeros(2)})


def test_the_robot_limit_is_the_files_start_poses():
    from sinar.pettingzoo import max_robots

    assert max_robots("multi") == 4 and max_robots("corridor") == 3
    assert max_robots("multi", start_poses=["a", "b"]) == 2
    SinarParallelEnv("multi", robots=4).reset(seed=0)
    with pytest.raises(sinar.SinarError, match=r"multi.toml has 4 start poses \(.*\), one per "
                       r"robot, so an episode holds at most 4 robots, not 5"):
        SinarParallelEnv("multi", robots=5)
    with pytest.raises(sinar.SinarError, match="at most 1 robot, not 2"):
        SinarParallelEnv("simple", robots=2)


def test_render_test_passes(monkeypatch):
    from pettingzoo.test import render_test

    import sinar.pettingzoo

    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    pytest.importorskip("pygame") if not _ci() else __import__("pygame")
    render_test(lambda render_mode: sinar.pettingzoo.env(robots=3, render_mode=render_mode))


def _ci() -> bool:
    from conftest import _in_ci

    return _in_ci()


def test_supersuit_concat_vec_envs_in_process_and_in_workers():
    """SuperSuit's PettingZoo-to-SB3 route copies the env (pickles it, for the workers); with
    num_cpus=0 (in process) and 2 (worker processes) the same steps give the same arrays."""
    if _ci():
        import supersuit as ss
    else:
        ss = pytest.importorskip("supersuit")

    def run(cpus: int):
        vec = ss.pettingzoo_env_to_vec_env_v1(SinarParallelEnv("multi", robots=3, max_steps=50))
        vec = ss.concat_vec_envs_v1(vec, 2, num_cpus=cpus, base_class="gymnasium")
        obs, _ = vec.reset(seed=0)
        trace, rewards, truncations = [obs], [], []
        rng = np.random.default_rng(0)
        for _ in range(60):  # across the truncation at step 50
            obs, reward, _, truncated, _ = vec.step(rng.uniform(-15, 15, (6, 1)).astype(np.float32))
            trace.append(obs)
            rewards.append(reward)
            truncations.append(truncated)
        vec.close()
        return np.array(trace), np.array(rewards), np.array(truncations)

    local, workers = run(0), run(2)
    assert local[0].shape == (61, 6, 3 * sinar.SENSORS)
    assert local[2][49].all() and not local[2][:49].any()
    for a, b in zip(local, workers):
        np.testing.assert_array_equal(a, b)


def test_each_agents_info_holds_its_own_events_and_they_make_its_reward():
    env = SinarParallelEnv("multi", robots=4, max_steps=400)
    _, infos = env.reset(seed=5)
    assert infos == {a: {} for a in env.possible_agents}
    rng = np.random.default_rng(5)
    seen = steps = 0
    while env.agents:
        actions = {a: rng.uniform(-15, 15, 1).astype(np.float32) for a in env.agents}
        _, rewards, _, _, infos = env.step(actions)
        steps += 1
        for i, agent in enumerate(env.possible_agents):
            info = infos[agent]
            assert info["iteration"] == steps
            assert all(e["robot"] == i for e in info["events"])
            kinds = [e["kind"] for e in info["events"]]
            expected = kinds.count("capture") - kinds.count("repulsive") - kinds.count("rear")
            assert rewards[agent] == expected
            seen += len(kinds)
    assert seen > 0, "random turns for 400 steps in the multi room touch something"


def test_the_multi_robot_example_gives_conar_the_worlds_own_contact(monkeypatch):
    """python/examples/multi_robot_ppo.py drives CONAR through the PettingZoo environment: the
    frame it rebuilds from an observation and the last step's events must carry the contact
    the world's frame has, a contact behind the robot (no sensor reading) included."""
    import importlib.util
    import sys
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "python/examples/multi_robot_ppo.py"
    spec = importlib.util.spec_from_file_location("multi_robot_ppo", path)
    assert spec is not None and spec.loader is not None
    example = importlib.util.module_from_spec(spec)
    # Its dataclasses look their module up while it loads.
    monkeypatch.setitem(sys.modules, spec.name, example)
    spec.loader.exec_module(example)

    world = sinar.World(sinar.environment_path("multi"), seed=3, robots=4)
    brains = [sinar.Conar("full", seed=s) for s in world.controller_seeds]
    infos: list = [None] * 4
    contacts = behind = 0
    for t in range(20_000):
        frames = world.frames
        for i in range(4):
            observation = np.concatenate(
                [frames["distances"][i], frames["colours"][i], frames["contacts"][i]]
            ).astype(np.float32)
            real = world.frame(i).contact
            assert example.frame_of(observation, infos[i], t)["contact"] == real, (t, i)
            contacts += real is not None
            behind += real is not None and real[1] is None
        events = world.step(brains)
        infos = [{"events": [e for e in events if e["robot"] == i]} for i in range(4)]
    assert contacts > 100 and behind > 0, (contacts, behind)
