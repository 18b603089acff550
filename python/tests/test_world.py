"""sinar.World, sinar.Conar, sinar.Command and sinar.Frame."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import sinar

SIMPLE = sinar.environment_path("simple")


def drive(world: sinar.World, commands, steps: int):
    trace = []
    for _ in range(steps):
        world.step(commands)
        f = world.frames
        trace.append((f["distances"].copy(), f["colours"].copy(), f["pose"].copy()))
    return trace


def test_frames_are_arrays_of_every_robot():
    world = sinar.World(sinar.environment_path("multi"), seed=3, robots=3)
    f = world.frames
    assert f["distances"].shape == (3, sinar.SENSORS)
    assert f["colours"].shape == (3, sinar.SENSORS)
    assert f["contacts"].shape == (3, sinar.SENSORS) and f["contacts"].dtype == np.int8
    assert f["pose"].shape == (3, 3)
    assert f["iteration"] == 0
    assert ((f["distances"] >= 0) & (f["distances"] <= 1)).all()
    assert world.sensor_angles_deg[0] == pytest.approx(-90.0)
    assert len(world.controller_seeds) == 3


def test_the_same_seed_gives_the_same_arrays_and_another_seed_others():
    a = drive(sinar.World(SIMPLE, seed=5), [3.0], 50)
    b = drive(sinar.World(SIMPLE, seed=5), [3.0], 50)
    c = drive(sinar.World(SIMPLE, seed=6), [3.0], 50)
    for x, y in zip(a, b):
        for u, v in zip(x, y):
            np.testing.assert_array_equal(u, v)
    assert any(not np.array_equal(x[0], y[0]) for x, y in zip(a, c)), "noise follows the seed"


def test_reset_replays_the_run():
    world = sinar.World(SIMPLE, seed=2)
    first = drive(world, [(5.0, 0.0)], 30)
    world.reset()
    assert world.iteration == 0
    again = drive(world, [(5.0, 0.0)], 30)
    np.testing.assert_array_equal(first[-1][0], again[-1][0])


def test_driving_straight_hits_the_wall_and_reports_it():
    world = sinar.World(SIMPLE, seed=1)
    events = []
    for _ in range(300):
        events += world.step([sinar.Command()])
    kinds = {e["kind"] for e in events}
    assert kinds & {"repulsive", "rear"}, events[:3]
    assert set(events[0]) == {"iteration", "robot", "kind", "x", "y"}
    assert world.events == [e for e in events if e["iteration"] == world.iteration]


def test_bad_commands_raise_and_leave_the_world_unchanged():
    world = sinar.World(SIMPLE, seed=1)
    world.step([2.0])
    before = world.frames
    for bad in ([float("nan")], [(1.0, float("inf"))], [1.0, 2.0], [], ["left"], 3.0):
        with pytest.raises(ValueError):
            world.step(bad)
    after = world.frames
    assert after["iteration"] == before["iteration"] == 1
    np.testing.assert_array_equal(after["distances"], before["distances"])
    np.testing.assert_array_equal(after["pose"], before["pose"])


def test_a_bad_command_beside_a_conar_teaches_it_nothing():
    world = sinar.World(sinar.environment_path("multi"), seed=1, robots=2)
    brain = sinar.Conar(seed=4)
    with pytest.raises(ValueError):
        world.step([brain, float("nan")])
    assert brain.steps == 0 and world.iteration == 0


def test_bad_environment_files_name_file_line_and_field_as_the_cli_does(tmp_path, sinar_cli):
    bad = tmp_path / "room.toml"
    bad.write_text('name = "room"\nsize = [60, 40]\n[[start]]\nname = "a"\nx = 500\ny = 20\n')
    with pytest.raises(sinar.SinarError) as err:
        sinar.World(str(bad))
    message = str(err.value)
    assert f"{bad}:" in message and "start" in message
    cli = subprocess.run([sinar_cli, "validate", str(bad)], capture_output=True, text=True)
    assert cli.returncode != 0
    assert cli.stderr.strip() == f"error: {message}"


def test_a_missing_file_and_toml_text():
    with pytest.raises(sinar.SinarError, match="no/such.toml"):
        sinar.World("no/such.toml")
    world = sinar.World('size = [60, 40]\n[[start]]\nname = "c"\nx = 30\ny = 20\n')
    assert world.size == (60.0, 40.0)
    with pytest.raises(sinar.SinarError, match=r"<string>:1:\d+: field `size`"):
        sinar.World("size = [60, -4]\n")


def test_render_is_an_rgb_array():
    world = sinar.World(SIMPLE)
    image = world.render(scale=2.0)
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert image.shape[:2] == (2 * (100 + 10), 2 * (150 + 10))
    assert (image == 255).all(axis=2).any() and not (image == 255).all()
    with pytest.raises(ValueError):
        world.render(scale=0.0)


def test_conar_and_a_python_controller_drive_robots_of_one_world():
    world = sinar.World(sinar.environment_path("multi"), seed=7, robots=2)
    brain = sinar.Conar("full", seed=world.controller_seeds[0])
    for _ in range(200):
        frame = world.frame(1)
        turn = 10.0 if frame.distances[sinar.SENSORS // 2] < 0.3 else 0.0
        world.step([brain, turn])
    assert brain.steps == 200
    assert world.iteration == 200


def test_conar_in_the_world_is_conar_stepped_by_hand():
    world_a = sinar.World(SIMPLE, seed=3)
    world_b = sinar.World(SIMPLE, seed=3)
    inside, outside = sinar.Conar(seed=9), sinar.Conar(seed=9)
    for _ in range(500):
        world_a.step([inside])
        world_b.step([outside.step(world_b.frame(0))])
    np.testing.assert_array_equal(world_a.frames["pose"], world_b.frames["pose"])
    assert inside.to_json() == outside.to_json()


def test_conar_steps_dict_frames_and_refuses_bad_ones():
    brain = sinar.Conar("punishment", seed=1)
    frame = {"distances": [1.0] * 67, "colours": [0.0] * 67, "contact": None}
    command = brain.step(frame)
    assert isinstance(command, sinar.Command) and command.direction_deg == 0.0
    bad = {"distances": [1.0] * 67, "colours": [2.0] * 67}
    with pytest.raises(ValueError, match=r"colours\[0\] = 2"):
        brain.step(bad)
    with pytest.raises(ValueError):
        brain.step({"distances": [1.0] * 10, "colours": [0.0] * 10})
    assert brain.steps == 1
    frame = sinar.Frame([0.5] * 67, [0.2] * 67, contact=("repulsive", 33))
    assert frame.contact == ("repulsive", 33) and frame.contacts[33] == -1
    brain.step(frame)


def test_save_and_load_go_on_as_the_saved_controller(tmp_path):
    world = sinar.World(SIMPLE, seed=1)
    brain = sinar.Conar(seed=2)
    for _ in range(300):
        world.step([brain])
    path = tmp_path / "state.json"
    brain.save(path)
    twin = sinar.Conar.load(path)
    assert twin.steps == 300
    frame = world.frame(0)
    assert brain.step(frame) == twin.step(frame)
    assert sinar.Conar.from_json(brain.to_json()).to_json() == brain.to_json()
    assert brain.introspect()["steps"] == 301
    with pytest.raises(sinar.SinarError, match="nothing.json"):
        sinar.Conar.load(tmp_path / "nothing.json")


def test_params_override_the_variant_and_bad_ones_name_the_field(tmp_path):
    brain = sinar.Conar("full", params={"actuator": {"max_turn_deg": 10.0}})
    assert brain.params["actuator"]["max_turn_deg"] == 10.0
    with pytest.raises(ValueError, match="actuator"):
        sinar.Conar(params={"actuator": {"no_such_field": 1}})
    with pytest.raises(ValueError, match="unknown variant"):
        sinar.Conar("newest")
    file = tmp_path / "p.toml"
    file.write_text('variant = "original"\n[actuator]\nmax_turn_deg = 12.0\n')
    assert sinar.Conar(params=file).params["variant"] == "original"
    file.write_text("variant = 3\n")
    with pytest.raises(sinar.SinarError, match=r"p.toml:1"):
        sinar.Conar(params=file)


@pytest.mark.parametrize(
    "params, message",
    [
        (
            {"actuator": {"learning_rate": -1.0}},
            r"^params: actuator.learning_rate = -1 lies outside \[0, 1\] \(learning rates",
        ),
        ({"punishment": {"learning_rate": 1.5}}, r"^params: punishment.learning_rate = 1.5 lies"),
        ({"actuator": {"max_turn_deg": -5}}, r"^params: actuator.max_turn_deg = -5 is a turn"),
        ({"reflex": {"random_extra_max_deg": -1.0}}, r"^params: reflex.random_extra_max_deg = -1"),
        ({"actuator": {"max_turn_deg": float("nan")}}, r"^params: actuator.max_turn_deg must be a fin"),
        ({"actuator": {"slope": float("inf")}}, r"^params: actuator.slope must be a finite number"),
        ({"actuator": {"max_turn_deg": None}}, r"^params: actuator.max_turn_deg: expected a number"),
        ({"actuator": {"max_turn_deg": "x"}}, r"^params: actuator.max_turn_deg: expected float"),
        ({"actuator": {"no_such": 1}}, r"^params: actuator.no_such: unknown parameter"),
        ({"monotony": {"lambda_bounds": [1.0, float("nan")]}}, r"^params: monotony.lambda_bounds must"),
    ],
)
def test_bad_parameters_are_refused_by_their_path(params, message):
    with pytest.raises(ValueError, match=message) as refused:
        sinar.Conar("full", params=params)
    assert ":0:0" not in str(refused.value)


def test_lambda_may_start_below_its_bounds_as_experiments_set_it():
    low = sinar.Conar("full", params={"monotony": {"lambda_initial": 1.0}})
    assert low.params["monotony"]["lambda_initial"] == 1.0
