"""Scenario.run(): the summary, trajectory and poses, against the command's own files."""

import csv
import json
import pickle

import numpy as np
import pytest

import footwork as fw

WALL_CLOCK = ("wall_time_s", "realtime_factor")


def deterministic(summary):
    return {k: v for k, v in summary.items() if k not in WALL_CLOCK}


@pytest.fixture(scope="module")
def push_stand():
    return fw.Scenario.builtin("push_stand").run()


def test_the_summary_is_the_commands_summary_json(push_stand, tmp_path):
    out = push_stand.write(tmp_path / "out")
    written = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert out == str(tmp_path / "out")
    assert deterministic(push_stand.summary) == deterministic(written)
    # The files the summary lists are the ones written.
    for f in written["files"]:
        assert (tmp_path / "out" / f).is_file(), f


def test_the_summary_measures_the_push_recovery(push_stand):
    s = push_stand.summary
    assert s["scenario"] == "push_stand" and s["passed"] is True
    assert push_stand.passed
    assert [c["name"] for c in s["characters"]] == ["spring_damper", "impulse"]
    for c in s["characters"]:
        assert c["fell"] is False
        # One scheduled push of 400 N for 0.1 s: 40 N s forward.
        assert len(c["pushes"]) == 1
        assert c["pushes"][0]["impulse_n_s"] == pytest.approx([0.0, 0.0, 40.0])
        assert c["pushes"][0]["recovery_time_s"] is not None


def test_the_trajectory_has_every_csv_column_as_numpy_and_the_files_values(push_stand, tmp_path):
    push_stand.write(tmp_path / "out")
    with open(tmp_path / "out" / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    traj = push_stand.trajectory
    assert list(traj) == header
    for i, name in enumerate(header):
        column = traj[name]
        assert isinstance(column, np.ndarray) and column.shape == (len(body),)
        written = [r[i] for r in body]
        try:
            numbers = np.array([float(v) for v in written])
        except ValueError:
            assert column.dtype.kind == "U", name
            assert list(column) == written, name
        else:
            assert column.dtype == np.float64, name
            assert np.array_equal(column, numbers), name
    # The gait column: push_stand's characters stand throughout.
    assert header[header.index("gait") - 1] == "phase"
    assert set(traj["gait"]) == {"standing"}
    # 6 s at 100 Hz, every step recorded, plus frame 0, for each of the two characters.
    assert len(body) == 2 * 601
    assert traj["time_s"][-1] == pytest.approx(6.0)
    assert list(traj["character"][:4]) == [0.0, 1.0, 0.0, 1.0]
    # Split by character: the same rows.
    per_character = push_stand.trajectories
    assert len(per_character) == 2
    for i, t in enumerate(per_character):
        mine = traj["character"] == i
        for name in header:
            assert np.array_equal(t[name], traj[name][mine]), (i, name)


def test_poses_are_frames_by_joints_with_unit_rotations_and_feet_on_the_ground(push_stand):
    positions, rotations = push_stand.poses()
    names = push_stand.joint_names()
    frames = len(push_stand.trajectories[0]["frame"])
    assert positions.shape == (frames, len(names), 3)
    assert rotations.shape == (frames, len(names), 4)
    assert positions.dtype == rotations.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(rotations, axis=2), 1.0, atol=1e-9)
    # Standing on flat ground at frame 0: the lowest joint is within a foot's height of y = 0,
    # and the highest is about a body height up (leg 1 m + trunk).
    lowest = positions[0, :, 1].min()
    highest = positions[0, :, 1].max()
    assert 0.0 <= lowest < 0.15
    assert 1.4 < highest < 2.0
    # The second character's poses follow its own trajectory (it stands 2 m to the side).
    p1, _ = push_stand.poses(1)
    assert p1[0, :, 0].mean() == pytest.approx(-1.0, abs=0.2)
    with pytest.raises(IndexError):
        push_stand.poses(2)


def test_runs_are_deterministic_and_results_pickle(push_stand):
    again = fw.Scenario.builtin("push_stand").run()
    assert again == push_stand
    back = pickle.loads(pickle.dumps(push_stand))
    assert back == push_stand
    assert deterministic(back.summary) == deterministic(push_stand.summary)
    # An unpickled result runs the scenario again for its poses: the same bits.
    for a, b in zip(back.poses(), push_stand.poses()):
        assert np.array_equal(a, b)


def test_an_edited_scenario_runs_with_its_edit():
    heavy = fw.Scenario.builtin("stand")
    heavy.set("duration_s", 1.0)
    heavy.set("characters[0].mass_kg", 95.0)
    r = heavy.run()
    assert r.summary["sim_time_s"] == pytest.approx(1.0)
    assert len(r.trajectory["time_s"]) == 101
    assert r.scenario.get("characters[0].mass_kg") == 95.0


def test_write_refuses_a_folder_of_other_files_and_leaves_them(push_stand, tmp_path):
    mine = tmp_path / "notes"
    mine.mkdir()
    (mine / "summary.json").write_text("my own notes")
    with pytest.raises(FileExistsError):
        push_stand.write(mine)
    assert (mine / "summary.json").read_text() == "my own notes"
    assert sorted(p.name for p in mine.iterdir()) == ["summary.json"]
    # A folder of an earlier run is rewritten.
    out = tmp_path / "out"
    push_stand.write(out)
    push_stand.write(out)
    assert (out / "summary.json").is_file()


def test_the_trajectory_names_the_gait_and_the_summary_shares_it():
    walk = fw.Scenario.builtin("walk_path")
    walk.set("duration_s", 2.0)
    r = walk.run()
    gait = r.trajectory["gait"]
    assert gait.dtype.kind == "U"
    # Frame 0 is before the first step, when no command has been applied yet.
    assert gait[0] == "standing"
    assert set(gait[1:]) == {"walking"}
    share = r.summary["characters"][0]["gait_share"]
    assert share == {"standing": 0.0, "walking": 1.0, "running": 0.0}
