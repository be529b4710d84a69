"""World: live use from Python, arrays over every character, the GIL released while stepping."""

import math
import threading
import time

import numpy as np
import pytest

import footwork as fw


def grid_world(n, speed=1.0):
    """n walkers 1.5 m apart on a square grid, all walking +Z at `speed`."""
    w = fw.World()
    side = math.ceil(math.sqrt(n))
    for i in range(n):
        w.add_character(position_xz_m=(1.5 * (i % side), 1.5 * (i // side)))
    w.walk((0.0, speed))
    return w


def test_state_arrays_cover_every_character():
    w = grid_world(25)
    w.step(10)
    s = w.state()
    shapes = {
        "com_m": (25, 3),
        "velocity_mps": (25, 3),
        "orientation_wxyz": (25, 4),
        "feet_m": (25, 2, 3),
        "hips_m": (25, 2, 3),
        "contact": (25, 2),
        "leg_length_m": (25, 2),
        "phase": (25,),
        "gait": (25,),
        "fallen": (25,),
        "steps": (25,),
    }
    for k, shape in shapes.items():
        assert s[k].shape == shape, k
    assert s["contact"].dtype == np.bool_
    assert s["time_s"] == pytest.approx(0.1)
    np.testing.assert_allclose(np.linalg.norm(s["orientation_wxyz"], axis=1), 1.0, atol=1e-9)
    # Rows follow the ids: character i starts at its grid point.
    assert s["com_m"][7, 0] == pytest.approx(1.5 * (7 % 5), abs=0.05)


def test_the_gait_codes_follow_each_characters_commanded_speed():
    assert fw.GAITS == ("standing", "walking", "running")
    w = fw.World()
    for i in range(3):
        w.add_character(position_xz_m=(2.0 * i, 0.0))
    assert list(w.state()["gait"]) == [0, 0, 0]
    # 1 m/s walks; 3 m/s (the default max_speed_mps) is Froude number 0.92 on a 1 m leg: the
    # command asks for a run, and the character runs at once, its speed rising in the run.
    w.walk((0.0, 1.0), id=1)
    w.walk((0.0, 3.0), id=2)
    w.step(3)
    assert list(w.state()["gait"]) == [0, 1, 2]
    w.step(100)
    gait = w.state()["gait"]
    assert gait.dtype == np.uint8
    assert fw.CODES["gait"] == {name: code for code, name in enumerate(fw.GAITS)}
    assert [fw.GAITS[g] for g in gait] == ["standing", "walking", "running"]
    # A stand from the run slows through the walk to a stand.
    w.stand(id=2)
    seen = [2]
    for _ in range(400):
        w.step(1)
        g = int(w.state()["gait"][2])
        if g != seen[-1]:
            seen.append(g)
    assert seen == [2, 1, 0]
    assert list(w.state()["gait"]) == [0, 1, 0]


def test_walkers_walk_at_the_commanded_speed():
    w = grid_world(4, speed=1.0)
    w.step(200)
    z0 = w.state()["com_m"][:, 2].copy()
    w.step(300)
    s = w.state()
    # 3 s at a cruise speed the runner holds within 0.2 m/s of the command (walk_path's and
    # the gait tests' tolerance): 3 m +- 0.6 m each, no falls, steps taken.
    np.testing.assert_allclose(s["com_m"][:, 2] - z0, 3.0, atol=0.6)
    assert not s["fallen"].any()
    assert (s["steps"] >= 4).all()
    ev = w.events()
    touchdowns = int(ev["touchdown"].sum())
    assert touchdowns == int(s["steps"].sum())
    assert set(np.unique(ev["character"])) == {0, 1, 2, 3}
    assert ev["pos_m"].shape == (len(ev["time_s"]), 3)
    assert len(w.events()["time_s"]) == 0


def test_a_scenarios_world_ends_where_its_run_ends():
    s = fw.Scenario.builtin("push_stand")
    s.set("duration_s", 2.0)
    r = s.run()
    w = s.world()
    w.step(200)
    final = w.state()["com_m"]
    for i, c in enumerate(r.summary["characters"]):
        # The same scheduled commands and pushes, the same bits.
        assert list(final[i]) == c["final_position_m"]


def test_pushes_move_a_standing_character():
    w = fw.World()
    w.add_character()
    w.stand()
    w.step(50)
    w.push((0.0, 0.0, 300.0), 0.1)
    w.step(20)
    s = w.state()
    # 30 N s on the default 70 kg: about 0.43 m/s forward right after the push.
    assert s["velocity_mps"][0, 2] == pytest.approx(30.0 / 70.0, rel=0.35)


def test_a_knocked_down_character_lies_then_gets_up_by_default():
    # 450 N s forward (6.4 m/s on 70 kg): it falls face down, lies, gets up (a host's
    # character has get_up on) and stands; the state says which, with its detail and phase.
    w = fw.World()
    w.add_character()
    w.stand()
    w.step(100)
    w.push((0.0, 0.0, 4500.0), 0.1)
    codes = fw.CODES["state"]
    seen = []
    for _ in range(800):
        w.step(1)
        s = w.state()
        state = int(s["state"][0])
        if not seen or seen[-1][0] != state:
            seen.append((state, int(s["state_detail"][0])))
        assert 0.0 <= float(s["state_phase"][0]) <= 1.0
    states = [st for st, _ in seen]
    assert states[:4] == [codes["walking"], codes["falling"], codes["lying"], codes["getting_up"]]
    assert states[-1] == codes["walking"]
    assert (codes["falling"], fw.CODES["fall_kind"]["forward"]) in seen
    assert (codes["lying"], fw.CODES["lying_pose"]["face_down"]) in seen
    assert bool(w.state()["fallen"][0])


def test_poses_of_every_character():
    w = grid_world(3)
    w.step(30)
    pos, rot = w.poses()
    names = w.joint_names()
    parents = w.joint_parents()
    assert pos.shape == (3, len(names), 3) and rot.shape == (3, len(names), 4)
    assert parents[0] == -1 and all(p < i for i, p in enumerate(parents))
    np.testing.assert_allclose(np.linalg.norm(rot, axis=2), 1.0, atol=1e-9)
    # Each skeleton stands over its own character.
    com = w.state()["com_m"]
    np.testing.assert_allclose(pos[:, 0, [0, 2]], com[:, [0, 2]], atol=0.3)


def test_character_parameters_are_read_directly_and_errors_name_the_callers_key():
    w = fw.World()
    heavy = w.add_character(params={"mass_kg": 90.0, "friction_coefficient": 0.6})
    assert heavy == 0
    assert w.param(0, "mass_kg") == 90.0 and w.param(0, "friction_coefficient") == 0.6
    with pytest.raises(fw.ParameterError) as e:
        w.add_character(params={"mass_kg": 0.0})
    assert (e.value.field, e.value.value) == ("mass_kg", 0.0)
    assert e.value.allowed == "finite, in (0, 10000]"
    assert "`mass_kg` = 0" in str(e.value) and "<add_character>" not in str(e.value)
    with pytest.raises(fw.ParameterError) as e:
        w.add_character(params={"mass": 80.0})
    assert (e.value.field, e.value.value) == ("mass", 80.0)
    assert "mass_kg" in e.value.allowed
    # A leg model's parameter, dotted or nested as a file writes it.
    with pytest.raises(fw.ParameterError) as e:
        w.add_character(params={"leg": {"impulse": {"restitution": 1.5}}})
    assert (e.value.field, e.value.value) == ("leg.impulse.restitution", 1.5)
    assert e.value.allowed == "finite, in [0, 1]"
    assert isinstance(e.value, ValueError)
    # Not a number: a TypeError naming the parameter.
    with pytest.raises(TypeError, match="friction_coefficient"):
        w.add_character(params={"friction_coefficient": "high"})
    with pytest.raises(TypeError, match="leg_rest_length_m"):
        w.add_character(params={"leg_rest_length_m": [0.9]})
    assert w.character_count == 1


def test_the_defaults_follow_the_leg_and_a_spring_parameter_picks_the_spring_leg():
    w = fw.World()
    w.add_character(params={"leg_rest_length_m": 0.81, "leg.spring_damper.damping_ratio": 0.4})
    # The spring's 3 Hz default on a 1 m leg, scaled by 1/sqrt(0.81) as a scenario file does.
    assert w.param(0, "leg.spring_damper.frequency_hz") == pytest.approx(3.0 / 0.9, rel=1e-12)
    assert w.param(0, "leg.spring_damper.damping_ratio") == 0.4
    # The same character from a scenario file has the same parameters.
    s = fw.Scenario.from_toml(
        "schema_version = 1\nduration_s = 1.0\n[[characters]]\nleg_rest_length_m = 0.81\n"
        "leg = { spring_damper = { damping_ratio = 0.4 } }\n"
    )
    f = s.world()
    for name in ["mass_kg", "max_speed_mps", "leg.spring_damper.frequency_hz", "body_height_m"]:
        assert f.param(0, name) == w.param(0, name), name
    with pytest.raises(fw.ParameterError) as e:
        w.set_param("friction_coefficient", 12.0, id=0)
    assert (e.value.field, e.value.value) == ("friction_coefficient", 12.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_nan_and_infinite_inputs_are_value_errors_and_change_nothing(bad):
    w = grid_world(2)
    w.step(5)
    before = w.digest()
    calls = [
        lambda: w.walk((bad, 0.0)),
        lambda: w.push((0.0, 0.0, bad), 0.1),
        lambda: w.push((0.0, 0.0, 10.0), bad),
        lambda: w.pull((bad, 0.0, 0.0)),
        lambda: w.face(bad),
        lambda: w.walk_path([(0.0, 1.0), (bad, 2.0)]),
        lambda: w.add_character(position_xz_m=(bad, 0.0)),
        lambda: w.add_character(params={"mass_kg": bad}),
        lambda: fw.World(dt_s=bad),
    ]
    for call in calls:
        with pytest.raises(ValueError):
            call()
    assert w.digest() == before and w.character_count == 2


def test_bad_ids_and_out_of_range_inputs_raise_instead_of_crashing():
    w = grid_world(2)
    with pytest.raises(IndexError):
        w.stand(5)
    with pytest.raises(ValueError):
        w.walk((100.0, 0.0))
    with pytest.raises(ValueError):
        fw.World(dt_s=1.0)
    with pytest.raises(IndexError):
        fw.World().joint_names()
    with pytest.raises(OverflowError):
        w.step(-1)


def test_step_releases_the_gil():
    w = grid_world(400)
    inside = []
    window = {}

    def stepping():
        window["start"] = time.perf_counter()
        w.step(500)
        window["end"] = time.perf_counter()

    t = threading.Thread(target=stepping)
    t.start()
    while t.is_alive():
        inside.append(time.perf_counter())
    t.join()
    start, end = window["start"], window["end"]
    margin = 0.1 * (end - start)
    during = [x for x in inside if start + margin < x < end - margin]
    # Holding the GIL, step() would let this thread run no Python at all inside the window
    # (it holds it for the whole call); released, this loop runs throughout.
    assert end - start > 0.02
    assert len(during) > 100, (len(during), end - start)


def test_the_benchmarks_timed_step_steps_like_step():
    a, b = grid_world(3), grid_world(3)
    a.step(5)
    wall_ns, cpu_ns = b._step_timed(5)
    assert b.step_index == 5 and b.digest() == a.digest()
    assert wall_ns > 0 and cpu_ns >= 0


def test_live_parameters_by_name():
    w = grid_world(2)
    w.set_param("friction_coefficient", 0.5, id=1)
    assert w.param(1, "friction_coefficient") == 0.5
    assert w.param(0, "friction_coefficient") == 0.8
    before = w.param(1, "friction_coefficient")
    with pytest.raises(ValueError):
        w.set_param("friction_coefficient", -1.0, id=1)
    with pytest.raises(ValueError):
        w.set_param("friction_coefficient", math.nan)
    with pytest.raises(ValueError):
        w.set_param("no_such_parameter", 1.0)
    assert w.param(1, "friction_coefficient") == before
    with pytest.raises(IndexError):
        w.param(7, "mass_kg")


def test_a_removed_character_leaves_the_others_as_if_it_never_was():
    # Three walkers; the middle one is removed after 1 s. The other two then step to the same
    # bits as a world that only ever held them (characters do not touch each other).
    starts = [(0.0, 0.0), (1.5, 0.0), (3.0, 0.0)]
    w = fw.World()
    for p in starts:
        w.add_character(position_xz_m=p)
    w.walk((0.0, 1.2))
    w.step(100)
    w.remove_character(1)
    assert w.character_ids == [0, 2] and w.character_count == 2
    w.step(100)
    alone = fw.World()
    for p in [starts[0], starts[2]]:
        alone.add_character(position_xz_m=p)
    alone.walk((0.0, 1.2))
    alone.step(200)
    s, t = w.state(), alone.state()
    assert s["id"].tolist() == [0, 2] and t["id"].tolist() == [0, 1]
    np.testing.assert_array_equal(s["com_m"], t["com_m"])
    np.testing.assert_array_equal(s["feet_m"], t["feet_m"])
    assert w.digest() == alone.digest()
    positions, _ = w.poses()
    assert positions.shape[0] == 2
    np.testing.assert_array_equal(positions, alone.poses()[0])
    # The removed id is refused everywhere, and is not handed out again.
    for call in [
        lambda: w.stand(1),
        lambda: w.walk((0.0, 1.0), id=1),
        lambda: w.param(1, "mass_kg"),
        lambda: w.governed(1),
        lambda: w.remove_character(1),
    ]:
        with pytest.raises(IndexError, match="1"):
            call()
    with pytest.raises(IndexError, match="removed"):
        w.stand(1)
    assert w.add_character() == 3
    assert w.character_ids == [0, 2, 3]
    with pytest.raises(IndexError):
        w.remove_character(7)
    # Commands to every character reach the live ones only.
    w.stand()
    w.step(1)
    assert w.state()["id"].tolist() == [0, 2, 3]
