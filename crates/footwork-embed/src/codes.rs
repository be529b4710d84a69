//! The numbers every host writes for the state's enumerations: a character's phase and gait,
//! a foot's contact, support and side, a footstep event's kind, the command governor's limit. They are defined here once;
//! the C library's `FwPhase`, `FwGait`, `FwContact`, `FwEventKind` and `FW_FOOT_*` /
//! `FW_SUPPORT_GROUND` (tested against [`TABLES`] in `footwork-capi/tests/codes.rs`), the
//! browser build's buffers and `viewer/src/codes.ts` (generated from [`TABLES`] and checked to
//! be current by `footwork-wasm/tests/codes_ts.rs`) and the Python package's `footwork.CODES`
//! (this table itself) all use them.
//!
//! A phase is only the phase: the foot that swings while stepping is a separate
//! [`swing_foot`] code (a [`FOOT`] code, or [`NO_FOOT`]).

use footwork_core::{
    CommandLimit, Controller, FallKind, FootContact, FootstepKind, Gait, GaitPhase, GetUpStage,
    LyingPose, Side, SupportBody,
};

/// One enumeration's codes: its name (`phase`, `gait`, ...) and each value's name and code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CodeTable {
    /// The enumeration's name, lower-case snake case.
    pub name: &'static str,
    /// Each value's lower-case snake-case name and its code, codes ascending.
    pub values: &'static [(&'static str, i32)],
}

impl CodeTable {
    /// The code of the value called `name`, if this table has one.
    pub fn code(&self, name: &str) -> Option<i32> {
        self.values.iter().find(|(n, _)| *n == name).map(|v| v.1)
    }

    /// The name of the value whose code is `code`, if any.
    pub fn name_of(&self, code: i32) -> Option<&'static str> {
        self.values.iter().find(|(_, c)| *c == code).map(|v| v.0)
    }
}

/// Phase: both feet down, no step under way.
pub const PHASE_STANDING: i32 = 0;
/// Phase: a step under way (its foot: [`swing_foot`]); while that foot is still in stance
/// the step is in its double support, the foot pushing off before it lifts.
pub const PHASE_STEPPING: i32 = 1;
/// Phase: no foot on the ground (a running stride's flight, a fall, a drop).
pub const PHASE_FLIGHT: i32 = 2;
/// The phase codes ([`phase`]).
pub const PHASE: CodeTable = CodeTable {
    name: "phase",
    values: &[
        ("standing", PHASE_STANDING),
        ("stepping", PHASE_STEPPING),
        ("flight", PHASE_FLIGHT),
    ],
};

/// Foot: the left one (the first of a frame's two feet).
pub const FOOT_LEFT: i32 = 0;
/// Foot: the right one.
pub const FOOT_RIGHT: i32 = 1;
/// The swing foot's code when no step is under way.
pub const NO_FOOT: i32 = -1;
/// The foot codes ([`foot`]); also the index of the foot in a frame.
pub const FOOT: CodeTable = CodeTable {
    name: "foot",
    values: &[("left", FOOT_LEFT), ("right", FOOT_RIGHT)],
};

/// Gait: no speed commanded, balancing in place.
pub const GAIT_STANDING: i32 = 0;
/// Gait: walking, a foot always down.
pub const GAIT_WALKING: i32 = 1;
/// Gait: running, commanded faster than the walk-run transition.
pub const GAIT_RUNNING: i32 = 2;
/// The gait codes ([`gait`]); the names are `Gait::name`'s, as `trajectory.csv` writes them.
pub const GAIT: CodeTable = CodeTable {
    name: "gait",
    values: &[
        ("standing", GAIT_STANDING),
        ("walking", GAIT_WALKING),
        ("running", GAIT_RUNNING),
    ],
};

/// Contact: on a surface, bearing weight.
pub const CONTACT_STANCE: i32 = 0;
/// Contact: swinging to a new foothold.
pub const CONTACT_SWING: i32 = 1;
/// Contact: in the air with the whole body (flight).
pub const CONTACT_FLIGHT: i32 = 2;
/// The foot contact codes ([`contact`]).
pub const CONTACT: CodeTable = CodeTable {
    name: "contact",
    values: &[
        ("stance", CONTACT_STANCE),
        ("swing", CONTACT_SWING),
        ("flight", CONTACT_FLIGHT),
    ],
};

/// Support: the static terrain. Any other support is a bridge plank, coded by its index
/// (0, 1, ...).
pub const SUPPORT_GROUND: i32 = -1;
/// The support codes ([`support`]) that are not a plank's index.
pub const SUPPORT: CodeTable = CodeTable {
    name: "support",
    values: &[("ground", SUPPORT_GROUND)],
};

/// Event kind: a foot touched down.
pub const EVENT_KIND_TOUCHDOWN: i32 = 0;
/// Event kind: a foot lifted off.
pub const EVENT_KIND_LIFT_OFF: i32 = 1;
/// The footstep event kind codes ([`event_kind`]).
pub const EVENT_KIND: CodeTable = CodeTable {
    name: "event_kind",
    values: &[
        ("touchdown", EVENT_KIND_TOUCHDOWN),
        ("lift_off", EVENT_KIND_LIFT_OFF),
    ],
};

/// State: the walking stages (standing, walking).
pub const STATE_WALKING: i32 = 0;
/// State: a running cycle.
pub const STATE_RUNNING: i32 = 1;
/// State: falling (its kind: [`fall_kind`]).
pub const STATE_FALLING: i32 = 2;
/// State: lying on the ground (its pose: [`lying_pose`]).
pub const STATE_LYING: i32 = 3;
/// State: getting up (its stage: [`get_up_stage`]).
pub const STATE_GETTING_UP: i32 = 4;
/// The gait controller's state codes ([`state`]).
pub const STATE: CodeTable = CodeTable {
    name: "state",
    values: &[
        ("walking", STATE_WALKING),
        ("running", STATE_RUNNING),
        ("falling", STATE_FALLING),
        ("lying", STATE_LYING),
        ("getting_up", STATE_GETTING_UP),
    ],
};

/// The code of a state's detail when it has none (walking, running).
pub const NO_DETAIL: i32 = -1;

/// The fall kind codes ([`fall_kind`]).
pub const FALL_KIND: CodeTable = CodeTable {
    name: "fall_kind",
    values: &[
        ("forward", 0),
        ("backward", 1),
        ("left", 2),
        ("right", 3),
        ("sit", 4),
    ],
};

/// The lying pose codes ([`lying_pose`]).
pub const LYING_POSE: CodeTable = CodeTable {
    name: "lying_pose",
    values: &[
        ("face_down", 0),
        ("face_up", 1),
        ("on_left_side", 2),
        ("on_right_side", 3),
        ("sitting", 4),
    ],
};

/// The get-up stage codes ([`get_up_stage`]).
pub const GET_UP_STAGE: CodeTable = CodeTable {
    name: "get_up_stage",
    values: &[
        ("roll", 0),
        ("place_hands", 1),
        ("push_up", 2),
        ("sit_up", 3),
        ("kneel", 4),
        ("stand", 5),
    ],
};

/// Limit: the governed speed is the command's (no limit holds it back).
pub const LIMIT_NONE: i32 = 0;
/// Why the command governor asks for less speed than the command
/// (`GovernedCommand::limited_by`, [`limit`]); the names are `CommandLimit::name`'s, and 0
/// is none:
/// - `leg_speed`: the leg's top speed (`CharacterParams::max_speed_mps`);
/// - `footholds`: the footholds the terrain ahead leaves;
/// - `stairs`: one stair tread per swing, on and near stairs;
/// - `slope`: sloped ground under or ahead of the body;
/// - `turn`: the heading still has to turn toward the command (a reversal slows first);
/// - `acceleration`: the speed rises toward the command at the bounded acceleration;
/// - `deceleration`: the speed falls toward the command at the bounded deceleration.
pub const LIMIT: CodeTable = CodeTable {
    name: "limit",
    values: &[
        ("none", LIMIT_NONE),
        ("leg_speed", 1),
        ("footholds", 2),
        ("stairs", 3),
        ("slope", 4),
        ("turn", 5),
        ("acceleration", 6),
        ("deceleration", 7),
    ],
};

// A plank's support code is its index and a foot's its index, so the ground's and "no foot"
// are negative.
const _: () = assert!(SUPPORT_GROUND < 0 && NO_FOOT < 0);

// No limit is code 0, as the C API's `FW_LIMIT_NONE` and every host's zeroed record.
const _: () = assert!(LIMIT_NONE == 0);

/// Every table, in the order the hosts list them.
pub const TABLES: [CodeTable; 11] = [
    PHASE,
    FOOT,
    GAIT,
    CONTACT,
    SUPPORT,
    EVENT_KIND,
    STATE,
    FALL_KIND,
    LYING_POSE,
    GET_UP_STAGE,
    LIMIT,
];

/// The code of the gait controller's state ([`STATE`]).
pub fn state(c: Controller) -> i32 {
    match c {
        Controller::Walking => STATE_WALKING,
        Controller::Running => STATE_RUNNING,
        Controller::Falling { .. } => STATE_FALLING,
        Controller::Lying { .. } => STATE_LYING,
        Controller::GettingUp { .. } => STATE_GETTING_UP,
    }
}

/// The code of the state's detail: the fall's kind ([`FALL_KIND`]), the lying pose
/// ([`LYING_POSE`]) or the get-up's stage ([`GET_UP_STAGE`]); [`NO_DETAIL`] walking or
/// running.
pub fn state_detail(c: Controller) -> i32 {
    match c {
        Controller::Walking | Controller::Running => NO_DETAIL,
        Controller::Falling { kind } => fall_kind(kind),
        Controller::Lying { pose } => lying_pose(pose),
        Controller::GettingUp { stage, .. } => get_up_stage(stage),
    }
}

/// The code of a fall's kind ([`FALL_KIND`]).
pub fn fall_kind(k: FallKind) -> i32 {
    let name = match k {
        FallKind::Forward => "forward",
        FallKind::Backward => "backward",
        FallKind::Sideways { side: Side::Left } => "left",
        FallKind::Sideways { side: Side::Right } => "right",
        FallKind::Sit => "sit",
    };
    FALL_KIND.code(name).unwrap_or(NO_DETAIL)
}

/// The code of a lying pose ([`LYING_POSE`]).
pub fn lying_pose(p: LyingPose) -> i32 {
    let name = match p {
        LyingPose::FaceDown => "face_down",
        LyingPose::FaceUp => "face_up",
        LyingPose::OnSide { side: Side::Left } => "on_left_side",
        LyingPose::OnSide { side: Side::Right } => "on_right_side",
        LyingPose::Sitting => "sitting",
    };
    LYING_POSE.code(name).unwrap_or(NO_DETAIL)
}

/// The code of a get-up stage ([`GET_UP_STAGE`]).
pub fn get_up_stage(s: GetUpStage) -> i32 {
    let name = match s {
        GetUpStage::Roll => "roll",
        GetUpStage::PlaceHands => "place_hands",
        GetUpStage::PushUp => "push_up",
        GetUpStage::SitUp => "sit_up",
        GetUpStage::Kneel => "kneel",
        GetUpStage::Stand => "stand",
    };
    GET_UP_STAGE.code(name).unwrap_or(NO_DETAIL)
}

/// The code of the command governor's limit ([`LIMIT`]): [`LIMIT_NONE`] when the governed
/// speed is the command's.
pub fn limit(l: Option<CommandLimit>) -> i32 {
    l.and_then(|l| LIMIT.code(l.name())).unwrap_or(LIMIT_NONE)
}

/// The code of a phase ([`PHASE`]).
pub fn phase(p: GaitPhase) -> i32 {
    match p {
        GaitPhase::Standing => PHASE_STANDING,
        GaitPhase::Stepping { .. } => PHASE_STEPPING,
        GaitPhase::Flight => PHASE_FLIGHT,
    }
}

/// The code of the foot that steps in this phase ([`FOOT`]), or [`NO_FOOT`].
pub fn swing_foot(p: GaitPhase) -> i32 {
    match p {
        GaitPhase::Stepping { swing } => foot(swing),
        GaitPhase::Standing | GaitPhase::Flight => NO_FOOT,
    }
}

/// The code of a foot ([`FOOT`]).
pub fn foot(side: Side) -> i32 {
    match side {
        Side::Left => FOOT_LEFT,
        Side::Right => FOOT_RIGHT,
    }
}

/// The code of a gait ([`GAIT`]).
pub fn gait(g: Gait) -> i32 {
    match g {
        Gait::Standing => GAIT_STANDING,
        Gait::Walking => GAIT_WALKING,
        Gait::Running => GAIT_RUNNING,
    }
}

/// The code of a foot contact ([`CONTACT`]).
pub fn contact(c: FootContact) -> i32 {
    match c {
        FootContact::Stance => CONTACT_STANCE,
        FootContact::Swing => CONTACT_SWING,
        FootContact::Flight => CONTACT_FLIGHT,
    }
}

/// The code of a support: [`SUPPORT_GROUND`] or the plank's index (`i32::MAX` for an index
/// beyond it, which no bridge has).
pub fn support(s: SupportBody) -> i32 {
    match s {
        SupportBody::Ground => SUPPORT_GROUND,
        SupportBody::Plank(k) => i32::try_from(k).unwrap_or(i32::MAX),
    }
}

/// The code of a footstep event's kind ([`EVENT_KIND`]).
pub fn event_kind(k: FootstepKind) -> i32 {
    match k {
        FootstepKind::Touchdown => EVENT_KIND_TOUCHDOWN,
        FootstepKind::LiftOff => EVENT_KIND_LIFT_OFF,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each table's code of `name`, failing the test when it has none.
    fn code(table: &CodeTable, name: &str) -> i32 {
        table
            .code(name)
            .unwrap_or_else(|| panic!("{} has no {name}", table.name))
    }

    #[test]
    fn every_value_of_every_enumeration_has_the_code_its_table_lists() {
        let phases = [
            (GaitPhase::Standing, "standing"),
            (GaitPhase::Stepping { swing: Side::Left }, "stepping"),
            (GaitPhase::Stepping { swing: Side::Right }, "stepping"),
            (GaitPhase::Flight, "flight"),
        ];
        for (p, name) in phases {
            assert_eq!(phase(p), code(&PHASE, name));
        }
        for side in Side::BOTH {
            assert_eq!(
                foot(side),
                side.index() as i32,
                "a foot's code is its index"
            );
            assert_eq!(swing_foot(GaitPhase::Stepping { swing: side }), foot(side));
        }
        assert_eq!(swing_foot(GaitPhase::Standing), NO_FOOT);
        assert_eq!(swing_foot(GaitPhase::Flight), NO_FOOT);
        assert_eq!(code(&FOOT, "left"), foot(Side::Left));
        assert_eq!(code(&FOOT, "right"), foot(Side::Right));
        for g in [Gait::Standing, Gait::Walking, Gait::Running] {
            // The names are the ones trajectory.csv writes.
            assert_eq!(gait(g), code(&GAIT, g.name()));
        }
        for (c, name) in [
            (FootContact::Stance, "stance"),
            (FootContact::Swing, "swing"),
            (FootContact::Flight, "flight"),
        ] {
            assert_eq!(contact(c), code(&CONTACT, name));
        }
        assert_eq!(support(SupportBody::Ground), code(&SUPPORT, "ground"));
        assert_eq!(support(SupportBody::Plank(3)), 3);
        assert_eq!(support(SupportBody::Plank(usize::MAX)), i32::MAX);
        assert_eq!(
            event_kind(FootstepKind::Touchdown),
            code(&EVENT_KIND, "touchdown")
        );
        assert_eq!(
            event_kind(FootstepKind::LiftOff),
            code(&EVENT_KIND, "lift_off")
        );
        // Every state and detail has a code of its own.
        assert_eq!(state(Controller::Walking), code(&STATE, "walking"));
        assert_eq!(state(Controller::Running), code(&STATE, "running"));
        let down = [
            Controller::Falling {
                kind: FallKind::Sit,
            },
            Controller::Lying {
                pose: LyingPose::FaceUp,
            },
            Controller::GettingUp {
                from: LyingPose::FaceUp,
                stage: GetUpStage::Stand,
            },
        ];
        for (c, name) in down.into_iter().zip(["falling", "lying", "getting_up"]) {
            assert_eq!(state(c), code(&STATE, name));
            assert_ne!(state_detail(c), NO_DETAIL);
        }
        assert_eq!(state_detail(Controller::Walking), NO_DETAIL);
        let kinds = [
            FallKind::Forward,
            FallKind::Backward,
            FallKind::Sideways { side: Side::Left },
            FallKind::Sideways { side: Side::Right },
            FallKind::Sit,
        ];
        let codes: Vec<i32> = kinds.map(fall_kind).to_vec();
        assert_eq!(codes, vec![0, 1, 2, 3, 4]);
        let poses = [
            LyingPose::FaceDown,
            LyingPose::FaceUp,
            LyingPose::OnSide { side: Side::Left },
            LyingPose::OnSide { side: Side::Right },
            LyingPose::Sitting,
        ];
        assert_eq!(poses.map(lying_pose).to_vec(), vec![0, 1, 2, 3, 4]);
        use GetUpStage::*;
        let stages = [Roll, PlaceHands, PushUp, SitUp, Kneel, Stand];
        assert_eq!(stages.map(get_up_stage).to_vec(), vec![0, 1, 2, 3, 4, 5]);
        // Every limit has a code of its own (none is 0), in `CommandLimit`'s order.
        use CommandLimit::*;
        let limits = [
            LegSpeed,
            Footholds,
            Stairs,
            Slope,
            Turn,
            Acceleration,
            Deceleration,
        ];
        assert_eq!(limit(None), LIMIT_NONE);
        for (k, l) in limits.into_iter().enumerate() {
            assert_eq!(limit(Some(l)), k as i32 + 1, "{}", l.name());
            assert_eq!(LIMIT.name_of(limit(Some(l))), Some(l.name()));
        }
        assert_eq!(LIMIT.values.len(), limits.len() + 1);
    }

    #[test]
    fn tables_have_distinct_names_and_ascending_distinct_codes() {
        for (i, t) in TABLES.iter().enumerate() {
            assert!(TABLES[..i].iter().all(|u| u.name != t.name), "{}", t.name);
            assert!(
                t.values.windows(2).all(|w| w[0].1 < w[1].1),
                "{}: codes ascending",
                t.name
            );
            for (k, (name, c)) in t.values.iter().enumerate() {
                assert!(t.values[..k].iter().all(|v| v.0 != *name), "{name}");
                assert_eq!(t.name_of(*c), Some(*name));
            }
        }
    }
}
