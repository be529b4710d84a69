//! The C library's codes are footwork-embed's (`footwork_embed::codes`, the one definition
//! the browser build, the Python package and the viewer use too): every value of every
//! table is in the committed header `include/footwork.h` with its code, and the library's
//! conversions give the code the table lists for every value of the core's enumerations.

use footwork::{FwContact, FwEventKind, FwGait, FwLimit, FwPhase, FW_FOOT_LEFT, FW_FOOT_RIGHT};
use footwork_embed::{codes, CommandLimit, FootContact, FootstepKind, Gait, GaitPhase, Side};

/// The header's value of the C name `name`: an enumerator (`NAME = 2,`) or a `#define`.
fn header_value(header: &str, name: &str) -> Option<i32> {
    header.lines().find_map(|line| {
        let line = line.trim().trim_end_matches(',');
        let rest = line
            .strip_prefix("#define ")
            .and_then(|l| l.strip_prefix(name))
            .map(str::trim)
            .or_else(|| {
                line.strip_prefix(name)
                    .and_then(|l| l.trim().strip_prefix('='))
                    .map(str::trim)
            })?;
        rest.trim_start_matches('(')
            .trim_end_matches(')')
            .parse()
            .ok()
    })
}

#[test]
fn every_code_of_every_table_is_in_the_header_with_its_value() {
    let header = include_str!("../include/footwork.h");
    for table in codes::TABLES {
        for (name, code) in table.values {
            let c_name = format!("FW_{}_{}", table.name, name).to_uppercase();
            assert_eq!(
                header_value(header, &c_name),
                Some(*code),
                "{c_name} in include/footwork.h is not footwork_embed::codes::{}'s {name} = {code}",
                table.name.to_uppercase()
            );
        }
    }
}

#[test]
fn the_library_converts_each_value_to_the_code_of_the_embed_table() {
    for p in [
        GaitPhase::Standing,
        GaitPhase::Stepping { swing: Side::Left },
        GaitPhase::Stepping { swing: Side::Right },
        GaitPhase::Flight,
    ] {
        assert_eq!(FwPhase::from(p) as i32, codes::phase(p), "{p:?}");
    }
    for g in [Gait::Standing, Gait::Walking, Gait::Running] {
        assert_eq!(FwGait::from(g) as i32, codes::gait(g), "{g:?}");
    }
    for c in [FootContact::Stance, FootContact::Swing, FootContact::Flight] {
        assert_eq!(FwContact::from(c) as i32, codes::contact(c), "{c:?}");
    }
    for k in [FootstepKind::Touchdown, FootstepKind::LiftOff] {
        assert_eq!(FwEventKind::from(k) as i32, codes::event_kind(k), "{k:?}");
    }
    use CommandLimit::*;
    let limits = [
        None,
        Some(LegSpeed),
        Some(Footholds),
        Some(Stairs),
        Some(Slope),
        Some(Turn),
        Some(Acceleration),
        Some(Deceleration),
    ];
    for l in limits {
        assert_eq!(FwLimit::from(l) as i32, codes::limit(l), "{l:?}");
    }
    assert_eq!(FW_FOOT_LEFT as i32, codes::foot(Side::Left));
    assert_eq!(FW_FOOT_RIGHT as i32, codes::foot(Side::Right));
}
