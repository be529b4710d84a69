"""A user's character on a World: bound from a file's path or bytes, posed in its own bones as
numpy arrays, the soles on the simulated contacts; bad files, maps and types raise errors that
name what is wrong."""

import numpy as np
import pytest

import footwork as fw

# The 1 cm: a sole's distance from its simulated contact, m.
FOOT_TOLERANCE_M = 0.01

# A stance of at least this many 10 ms frames is a step's (not the start's shuffle).
STANCE_MIN_FRAMES = 10


def sized_world(glb, bone_map=None):
    """A world with one character of the rig's size, walking +Z, the rig bound to it."""
    probe = fw.World()
    probe.add_character()
    info = probe.bind_rig(glb, bone_map=bone_map)
    w = fw.World()
    w.add_character(params=info["params"])
    w.bind_rig(glb, bone_map=bone_map)
    w.walk((0.0, 1.2))
    return w, info


def test_a_mixamo_character_from_bytes_walks_with_its_soles_on_the_contacts():
    glb = fw.sample_rig("mixamo", "glb")
    w, info = sized_world(glb)
    assert "mixamorig:Hips" in info["bone_names"]
    assert info["bone_parents"][0] == -1
    bones = len(info["bone_names"])
    assert 0.9 < info["params"]["leg_rest_length_m"] < 1.1  # the sample's leg: 1 m
    # Per stance (consecutive frames with the foot in contact), the sole's closest approach
    # to its contact: a stance rolls heel -> flat -> ball, and while flat the sole is on the
    # contact (the per-frame flat-foot check is crates/footwork-embed/tests/rig.rs).
    stances = [[], []]
    current = [None, None]
    for _ in range(400):
        w.step(1)
        p = w.rig_pose()
        assert p["local_rotations"].shape == (bones, 4)
        assert p["positions"].shape == (bones, 3)
        assert np.allclose(np.linalg.norm(p["local_rotations"], axis=1), 1.0, atol=1e-9)
        s = w.state()
        for side in range(2):
            if s["contact"][0, side]:
                e = float(np.linalg.norm(p["soles_m"][side] - s["feet_m"][0, side]))
                if current[side] is None:
                    current[side] = []
                current[side].append(e)
            elif current[side] is not None:
                stances[side].append(current[side])
                current[side] = None
    closest = [min(st) for side in stances for st in side if len(st) >= STANCE_MIN_FRAMES]
    assert len(closest) >= 4, stances
    print("closest approach per stance, m:", [round(c, 5) for c in closest])
    assert max(closest) < FOOT_TOLERANCE_M, closest


def test_footworks_own_skeleton_as_a_rig_moves_as_footworks_pose(tmp_path):
    path = tmp_path / "footwork.bvh"
    path.write_bytes(fw.sample_rig("footwork", "bvh"))
    w, info = sized_world(str(path))
    assert info["bone_names"][: 2] == ["Hips", "Spine"]
    w.step(150)
    p = w.rig_pose()
    positions, _ = w.poses()
    names = w.joint_names()
    # The same joints in the same order; the rig's joint origins are footwork's (a BVH in
    # metres in footwork's axes), within rounding of the rig's own proportions (1 mm).
    assert info["bone_names"][: len(names)] == names
    unit = info["metres_per_unit"]
    err = np.abs(p["positions"][: len(names)] * unit - positions[0]).max()
    assert err < 1e-3, err


def test_bad_characters_and_types_raise_errors_naming_them(tmp_path):
    w = fw.World()
    w.add_character()
    with pytest.raises(RuntimeError, match="no rig"):
        w.rig_pose()
    with pytest.raises(TypeError, match="character"):
        w.bind_rig(42)
    with pytest.raises(ValueError, match="LeftFoot"):
        w.bind_rig(fw.sample_rig(without_left_foot=True))
    glb = fw.sample_rig()
    with pytest.raises(ValueError, match="malformed"):
        w.bind_rig(glb[: len(glb) // 2])
    with pytest.raises(ValueError, match="allowed a .glb"):
        (tmp_path / "hero.fbx").write_bytes(b"x")
        w.bind_rig(tmp_path / "hero.fbx")
    with pytest.raises(OSError, match="missing.glb"):
        w.bind_rig(tmp_path / "missing.glb")
    with pytest.raises(ValueError, match="nope"):
        w.bind_rig(glb, bone_map={"Hips": "nope"})
    with pytest.raises(TypeError, match="bone_map"):
        w.bind_rig(glb, bone_map=3.5)
    with pytest.raises(IndexError):
        w.bind_rig(glb, id=4)
    with pytest.raises(ValueError, match="naming"):
        fw.sample_rig("maya")
    with pytest.raises(ValueError, match="leg_length_m"):
        fw.sample_rig(leg_length_m=float("nan"))
    # Nothing was bound by the failures; a good rig binds and poses.
    with pytest.raises(RuntimeError, match="no rig"):
        w.rig_pose()
    w.bind_rig(glb, bone_map={})
    assert w.rig_pose()["hips_bone"] == 0


def test_a_run_on_a_character_writes_the_rig_outputs(tmp_path):
    glb = fw.sample_rig("mixamo", "glb", leg_length_m=0.8)
    # walk_path without its leg length, so the rig sizes it (a scenario's own size wins).
    text = fw.Scenario.builtin("walk_path").to_toml()
    scenario = fw.Scenario.from_toml(text.replace("leg_rest_length_m = 1.0\n", ""))
    assert "leg_rest_length_m" not in scenario.to_toml()
    plain = scenario.run()
    result = scenario.run(character=glb)
    # Sized from the rig: the CoM stands as high as a 0.8 m leg holds it, not a 1 m one.
    top = result.summary["characters"][0]["com_height_range_m"][1]
    plain_top = plain.summary["characters"][0]["com_height_range_m"][1]
    assert abs(top / plain_top - 0.8) < 0.05, (top, plain_top)
    out = result.write(tmp_path / "out")
    files = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert "character.glb" in files, files
    assert any(f.startswith("character-") and f.endswith(".bvh") for f in files), files
    written = (tmp_path / "out" / "character.glb").read_bytes()
    assert written[:4] == b"glTF" and len(written) > len(glb)
    assert out.endswith("out")
    # The same run from the rig's path.
    path = tmp_path / "hero.glb"
    path.write_bytes(glb)
    assert scenario.run(character=path) == result


def test_a_run_on_a_bad_character_raises_before_running(tmp_path):
    scenario = fw.Scenario.builtin("walk_path")
    with pytest.raises(ValueError, match="allowed a .glb, .gltf"):
        scenario.run(character=b"junk")
    with pytest.raises(ValueError, match="LeftFoot"):
        scenario.run(character=fw.sample_rig(without_left_foot=True))
    with pytest.raises(OSError, match="bone map"):
        scenario.run(character=fw.sample_rig(), bone_map=tmp_path / "missing.toml")
    with pytest.raises(TypeError, match="character"):
        scenario.run(character=1.5)



def test_a_run_on_a_character_pickles_and_a_gltf_is_taken_as_bytes_or_path(tmp_path):
    import pickle

    # walk_path without its leg length, so the 0.8 m rig sizes it.
    text = fw.Scenario.builtin("walk_path").to_toml()
    scenario = fw.Scenario.from_toml(text.replace("leg_rest_length_m = 1.0\n", ""))
    gltf = fw.sample_rig("rigify", "gltf", leg_length_m=0.8)
    assert gltf.lstrip()[:1] == b"{"
    result = scenario.run(character=gltf)
    path = tmp_path / "hero.gltf"
    path.write_bytes(gltf)
    assert scenario.run(character=path) == result
    again = pickle.loads(pickle.dumps(result))
    assert again == result
    # The unpickled result is still on the rig: its poses run again, its files include it.
    positions, _ = again.poses()
    assert positions.shape == result.poses()[0].shape
    again.write(tmp_path / "out")
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert "character.gltf" in names, names
    # With a bone map, which pickles too.
    mixamo = fw.sample_rig("mixamo", "glb")
    bone_map = tmp_path / "map.toml"
    bone_map.write_text('[bones]\nHips = "mixamorig:Hips"\n')
    mapped = scenario.run(character=mixamo, bone_map=bone_map)
    assert pickle.loads(pickle.dumps(mapped)) == mapped
