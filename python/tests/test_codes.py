"""footwork.CODES is the one table of the state's codes (footwork_embed::codes): the C
library's header has the same names and values, and the state and events use them."""

import re
from pathlib import Path

import footwork as fw

HEADER = Path(__file__).resolve().parents[2] / "crates/footwork-capi/include/footwork.h"


def test_every_code_is_the_c_librarys():
    header = HEADER.read_text()
    assert set(fw.CODES) == {
        "phase",
        "foot",
        "gait",
        "contact",
        "support",
        "event_kind",
        "state",
        "fall_kind",
        "lying_pose",
        "get_up_stage",
        "limit",
    }
    for table, values in fw.CODES.items():
        for name, code in values.items():
            c = f"FW_{table}_{name}".upper()
            m = re.search(rf"^\s*(?:#define\s+)?{c}\s*=?\s*(-?\d+)", header, re.M)
            assert m, f"{c} missing from footwork.h"
            assert int(m.group(1)) == code, c


def test_the_state_and_events_hold_these_codes():
    w = fw.World()
    w.add_character()
    w.walk((0.0, 1.0))
    phases, feet = set(), set()
    for _ in range(200):
        w.step(1)
        s = w.state()
        phases.add(int(s["phase"][0]))
        feet.add((int(s["phase"][0]), int(s["swing_foot"][0])))
    stepping = fw.CODES["phase"]["stepping"]
    assert phases <= set(fw.CODES["phase"].values())
    assert (stepping, fw.CODES["foot"]["left"]) in feet
    assert (stepping, fw.CODES["foot"]["right"]) in feet
    # Not stepping, no foot steps.
    assert all(f == -1 for p, f in feet if p != stepping)
    e = w.events()
    kinds = fw.CODES["event_kind"]
    assert set(e["kind"]) == {kinds["touchdown"], kinds["lift_off"]}
    assert list(e["touchdown"]) == [k == kinds["touchdown"] for k in e["kind"]]
    assert set(e["support"]) == {fw.CODES["support"]["ground"]}
