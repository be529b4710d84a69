"""Scenarios: loading, editing by field path, validation errors with their location."""

import math
import pickle

import numpy as np
import pytest

import footwork as fw


def test_builtins_are_the_scenes_crates_and_each_loads_under_its_name():
    names = fw.builtins()
    assert "stand" in names and "walk_path" in names and len(names) == len(set(names))
    for name in names:
        s = fw.Scenario.builtin(name)
        assert s.name == name
        assert s.source == f"builtin:{name}"
        assert s.description


def test_unknown_builtin_names_the_built_ins():
    with pytest.raises(fw.ScenarioError) as e:
        fw.Scenario.builtin("nope")
    assert e.value.kind == "unknown_scenario"
    assert "stand" in str(e.value)


def test_from_toml_and_from_file_read_the_same_scenario(tmp_path):
    text = fw.Scenario.builtin("stand").to_toml()
    path = tmp_path / "mine.toml"
    path.write_text(text)
    a = fw.Scenario.from_toml(text)
    b = fw.Scenario.from_file(path)
    assert a.to_toml() == b.to_toml() == text
    assert b.source == str(path)


def test_a_missing_file_is_an_oserror(tmp_path):
    with pytest.raises(OSError, match="cannot read scenario file"):
        fw.Scenario.from_file(tmp_path / "absent.toml")


def test_set_changes_the_value_the_loader_sees_and_keeps_the_rest_of_the_text():
    s = fw.Scenario.builtin("stand")
    before = s.to_toml()
    s.set("characters[0].mass_kg", 80.0)
    assert s.get("characters[0].mass_kg") == 80.0
    # One line changed; comments and layout stay.
    changed = [(a, b) for a, b in zip(before.splitlines(), s.to_toml().splitlines()) if a != b]
    assert changed == [("mass_kg = 70.0", "mass_kg = 80.0")]
    # The world built from it has the new mass.
    world = s.world()
    assert world.character_count == 1


def test_set_reaches_nested_tables_arrays_and_creates_missing_tables():
    s = fw.Scenario.builtin("stairs")
    s.set("world.terrain[1].stairs.rise_m", 0.12)
    assert s.get("world.terrain[1].stairs.rise_m") == 0.12
    s = fw.Scenario.builtin("stand")
    s.set("characters[0].leg.impulse.restitution", 0.1)
    assert s.get("characters[0].leg.impulse.restitution") == 0.1
    # `start` is not written in stand.toml: it is created.
    assert s.get("characters[0].start") is None
    s.set("characters[0].start.position_xz_m", [2.0, -1.0])
    assert s.get("characters[0].start.position_xz_m") == [2.0, -1.0]
    w = s.world()
    com = w.state()["com_m"][0]
    assert com[0] == pytest.approx(2.0) and com[2] == pytest.approx(-1.0)
    # A table only implied by `[[world.terrain]]` headers gets the key under a `[world]` header.
    s = fw.Scenario.builtin("stairs")
    s.set("world.gravity_mps2", 9.0)
    assert "[world]\ngravity_mps2 = 9.0\n" in s.to_toml()
    assert s.world().state()["com_m"].shape == (1, 3)


def test_set_accepts_numpy_values():
    s = fw.Scenario.builtin("stand")
    s.set("characters[0].mass_kg", np.float64(75.5))
    assert s.get("characters[0].mass_kg") == 75.5
    s.set("output_stride", np.int64(2))
    assert s.get("output_stride") == 2
    s.set("characters[0].start.position_xz_m", np.array([1.0, 2.0]))
    assert s.get("characters[0].start.position_xz_m") == [1.0, 2.0]


def test_an_out_of_range_value_is_the_loaders_error_at_its_line_and_leaves_the_scenario():
    s = fw.Scenario.builtin("stand")
    before = s.to_toml()
    with pytest.raises(fw.ScenarioError) as e:
        s.set("characters[0].mass_kg", -1.0)
    err = e.value
    assert isinstance(err, ValueError)
    assert err.kind == "invalid"
    assert err.field == "characters[0].mass_kg"
    assert err.value == "-1"
    assert err.allowed == "finite, in (0, 10000]"
    line = before.splitlines().index("mass_kg = 70.0") + 1
    assert (err.line, err.column) == (line, 11)
    assert str(err).startswith(f"builtin:stand:{line}:11: field `characters[0].mass_kg`")
    assert s.to_toml() == before


def test_the_same_error_as_the_file_gives():
    # The text a file would hold with the bad value, loaded directly: the same error.
    text = fw.Scenario.builtin("stand").to_toml().replace("mass_kg = 70.0", "mass_kg = -1.0")
    with pytest.raises(fw.ScenarioError) as from_file:
        fw.Scenario.from_toml(text, "builtin:stand")
    s = fw.Scenario.builtin("stand")
    with pytest.raises(fw.ScenarioError) as from_set:
        s.set("characters[0].mass_kg", -1.0)
    for attr in ("line", "column", "field", "value", "allowed", "kind"):
        assert getattr(from_set.value, attr) == getattr(from_file.value, attr), attr


def test_unknown_field_and_wrong_type_are_schema_errors():
    s = fw.Scenario.builtin("stand")
    with pytest.raises(fw.ScenarioError) as e:
        s.set("characters[0].mass_kilograms", 80.0)
    assert e.value.kind == "schema"
    assert e.value.line is not None
    with pytest.raises(fw.ScenarioError) as e:
        s.set("characters[0].mass_kg", "heavy")
    assert e.value.kind == "schema"
    assert e.value.field is not None and "mass_kg" in e.value.field


def test_an_index_past_the_end_names_the_allowed_indices():
    s = fw.Scenario.builtin("push_stand")
    with pytest.raises(fw.ScenarioError) as e:
        s.set("characters[5].mass_kg", 80.0)
    assert e.value.field == "characters[5]"
    assert e.value.allowed == "an index in [0, 1] (`characters` has 2)"
    with pytest.raises(fw.ScenarioError):
        s.set("characters[0]mass_kg", 1.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, np.float64("nan")])
def test_nan_and_infinity_are_value_errors(bad):
    s = fw.Scenario.builtin("stand")
    with pytest.raises(ValueError, match="finite"):
        s.set("characters[0].mass_kg", bad)
    with pytest.raises(ValueError, match="finite"):
        s.set("characters[0].start.position_xz_m", [0.0, bad])


def test_syntax_errors_carry_line_and_column():
    with pytest.raises(fw.ScenarioError) as e:
        fw.Scenario.from_toml("schema_version = 1\nduration_s = \n", "x.toml")
    assert e.value.kind == "syntax"
    assert e.value.line == 2
    assert e.value.source == "x.toml"


def test_with_values_returns_a_validated_copy():
    s = fw.Scenario.builtin("stand")
    t = s.with_values({"characters[0].mass_kg": 90.0, "duration_s": 2.0})
    assert t.get("characters[0].mass_kg") == 90.0 and t.duration_s == 2.0
    assert s.get("characters[0].mass_kg") == 70.0


def test_scenarios_pickle_with_their_edits():
    s = fw.Scenario.builtin("stand")
    s.set("characters[0].mass_kg", 81.0)
    t = pickle.loads(pickle.dumps(s))
    assert t == s
    assert t.get("characters[0].mass_kg") == 81.0
    assert t.source == "builtin:stand"


def test_an_error_names_the_key_the_text_wrote_slope_not_ramp():
    text = (
        "schema_version = 1\nduration_s = 1.0\n[[world.terrain]]\n"
        "slope = { start_xz_m = [0.0, 2.0], angle_rad = 2.0, up_length_m = 5.0 }\n[[characters]]\n"
    )
    with pytest.raises(fw.ScenarioError) as e:
        fw.Scenario.from_toml(text).world()
    assert e.value.field == "world.terrain[0].slope.angle_rad"
    assert (e.value.line, e.value.column) == (4, 48)
    assert e.value.value == "2" and e.value.allowed == "finite, in [0, 1.2]"
