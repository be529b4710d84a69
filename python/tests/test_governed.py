"""The command governor's limit reaches Python: asked for 2 m/s up the built-in stairs, the
climber reports "stairs" and a limit of at most one tread per swing; on the flat at 1 m/s it
reports none. World.governed(id) and the state's columns say the same."""

import pytest

import footwork as fw

# The built-in stairs' flight: from z = 2 m, five treads of 0.3 m up (scenarios/stairs.toml).
FLIGHT_START_Z_M = 2.0
TREAD_M = 0.3
TREADS_UP = 5


def com_z(w):
    return float(w.state()["com_m"][0, 2])


def test_a_fast_walk_up_stairs_reports_the_stairs_limit():
    w = fw.Scenario.builtin("stairs").world()
    w.walk((0.0, 2.0), id=0)
    for _ in range(1500):
        w.step(1)
        if com_z(w) > FLIGHT_START_Z_M + TREAD_M:
            break
    assert com_z(w) < FLIGHT_START_Z_M + TREADS_UP * TREAD_M, "on the flight"
    g = w.governed(0)
    assert g["limited_by"] == "stairs"
    # The gait cannot climb faster than one tread per swing; the governor asks for a
    # fraction of it, below 1 m/s.
    tread_per_swing_mps = TREAD_M / w.param(0, "swing_duration_s")
    assert 0.8 * tread_per_swing_mps < g["speed_limit_mps"] <= tread_per_swing_mps
    assert g["speed_limit_mps"] < 1.0
    assert g["speed_mps"] <= g["speed_limit_mps"] + 1e-9
    s = w.state()
    assert int(s["limited_by"][0]) == fw.CODES["limit"]["stairs"]
    assert float(s["speed_limit_mps"][0]) == g["speed_limit_mps"]
    assert float(s["governed_speed_mps"][0]) == g["speed_mps"]


def test_a_flat_walk_within_the_bodys_speed_reports_no_limit():
    w = fw.World()
    w.add_character()
    w.walk((0.0, 1.0))
    seen = []
    for _ in range(500):
        w.step(1)
        reason = w.governed(0)["limited_by"]
        if not seen or seen[-1] != reason:
            seen.append(reason)
    # The start rises at the bounded acceleration (or at once below the free-change speed),
    # then holds the command.
    assert seen[-1] is None, seen
    g = w.governed(0)
    assert g["speed_mps"] == pytest.approx(1.0, abs=1e-9)
    assert g["speed_limit_mps"] >= 1.0
    assert int(w.state()["limited_by"][0]) == fw.CODES["limit"]["none"] == 0


def test_an_unknown_character_is_an_index_error():
    w = fw.World()
    w.add_character()
    with pytest.raises(IndexError, match="3"):
        w.governed(3)
