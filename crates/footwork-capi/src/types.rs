//! The C data types of the header (codes, vectors, frames, events, poses) and their
//! conversions from and to the embedding API's types.

use std::ffi::{c_char, CStr};

use footwork_embed::glam::{DQuat, DVec3};
use footwork_embed::{
    codes, CharacterFrame, CommandLimit, FootContact, FootFrame, FootstepEvent, FootstepKind, Gait,
    GaitPhase, GovernedCommand,
};

// The documentation's links.
#[cfg(doc)]
use crate::{
    fw_character_governed, fw_character_init_default, fw_character_pose, fw_world_add_character,
    fw_world_drain_events, fw_world_frames, fw_world_load_empty,
};

/// A foot's contact (`FwFootFrame::contact`); the codes are `footwork_embed::codes::CONTACT`'s.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FwContact {
    /// On the ground, bearing weight.
    #[default]
    Stance = 0,
    /// Swinging to a new foothold.
    Swing = 1,
    /// Both feet off the ground (flight).
    Flight = 2,
}

impl From<FootContact> for FwContact {
    fn from(c: FootContact) -> Self {
        match c {
            FootContact::Stance => FwContact::Stance,
            FootContact::Swing => FwContact::Swing,
            FootContact::Flight => FwContact::Flight,
        }
    }
}

/// A character's phase (`FwCharacterFrame::phase`); the codes are
/// `footwork_embed::codes::PHASE`'s.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FwPhase {
    /// Standing (both feet down, no step under way).
    #[default]
    Standing = 0,
    /// Stepping (one foot swings, see `swing_foot`; while that foot is still in stance the
    /// step is in its double support, the foot pushing off before it lifts).
    Stepping = 1,
    /// Flight (no foot on the ground).
    Flight = 2,
}

impl From<GaitPhase> for FwPhase {
    fn from(p: GaitPhase) -> Self {
        match p {
            GaitPhase::Standing => FwPhase::Standing,
            GaitPhase::Stepping { .. } => FwPhase::Stepping,
            GaitPhase::Flight => FwPhase::Flight,
        }
    }
}

/// A footstep event's kind (`FwFootstepEvent::kind`); the codes are
/// `footwork_embed::codes::EVENT_KIND`'s.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FwEventKind {
    /// A foot touched down.
    #[default]
    Touchdown = 0,
    /// A foot lifted off.
    LiftOff = 1,
}

impl From<FootstepKind> for FwEventKind {
    fn from(k: FootstepKind) -> Self {
        match k {
            FootstepKind::Touchdown => FwEventKind::Touchdown,
            FootstepKind::LiftOff => FwEventKind::LiftOff,
        }
    }
}

/// The gait a character is in (`FwCharacterFrame::gait`; the codes are
/// `footwork_embed::codes::GAIT`'s): chosen each step from the
/// commanded horizontal speed's Froude number `v^2 / (g l)` (running above 0.5, 2.21 m/s for
/// a 1 m leg; walking again below 0.42). [`fw_gait_name`] gives its name.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FwGait {
    /// No speed commanded: balancing in place.
    #[default]
    Standing = 0,
    /// Walking: a foot always on the ground.
    Walking = 1,
    /// Running: commanded faster than the walk-run transition.
    Running = 2,
}

impl From<Gait> for FwGait {
    fn from(g: Gait) -> Self {
        match g {
            Gait::Standing => FwGait::Standing,
            Gait::Walking => FwGait::Walking,
            Gait::Running => FwGait::Running,
        }
    }
}

/// The static lower-case name of a gait, as `trajectory.csv` and the viewer write it:
/// "standing", "walking" or "running"; "unknown gait" for a value that is none of them.
/// Takes an `int` so that any value a caller holds is safe to pass.
#[no_mangle]
pub extern "C" fn fw_gait_name(gait: i32) -> *const c_char {
    const NAMES: [(FwGait, &CStr); 3] = [
        (FwGait::Standing, c"standing"),
        (FwGait::Walking, c"walking"),
        (FwGait::Running, c"running"),
    ];
    NAMES
        .iter()
        .find(|(g, _)| *g as i32 == gait)
        .map_or(c"unknown gait", |(_, name)| name)
        .as_ptr()
}

/// Why the command governor asks for less speed than the command (`FwGoverned::limited_by`;
/// the codes are `footwork_embed::codes::LIMIT`'s, 0 is none). [`fw_limit_name`] gives its
/// name.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FwLimit {
    /// The governed speed is the command's.
    #[default]
    None = 0,
    /// The leg's top speed (parameter `character.max_speed_mps`).
    LegSpeed = 1,
    /// The footholds the terrain ahead leaves.
    Footholds = 2,
    /// One stair tread per swing, on and near stairs.
    Stairs = 3,
    /// Sloped ground (a ramp, a hill) under or ahead of the body.
    Slope = 4,
    /// The heading still has to turn toward the command (a reversal slows first).
    Turn = 5,
    /// The speed rises toward the command at the bounded acceleration.
    Acceleration = 6,
    /// The speed falls toward the command at the bounded deceleration.
    Deceleration = 7,
}

impl From<Option<CommandLimit>> for FwLimit {
    fn from(l: Option<CommandLimit>) -> Self {
        match l {
            None => FwLimit::None,
            Some(CommandLimit::LegSpeed) => FwLimit::LegSpeed,
            Some(CommandLimit::Footholds) => FwLimit::Footholds,
            Some(CommandLimit::Stairs) => FwLimit::Stairs,
            Some(CommandLimit::Slope) => FwLimit::Slope,
            Some(CommandLimit::Turn) => FwLimit::Turn,
            Some(CommandLimit::Acceleration) => FwLimit::Acceleration,
            Some(CommandLimit::Deceleration) => FwLimit::Deceleration,
        }
    }
}

/// The static lower-case name of a limit: "none", "leg_speed", "footholds", "stairs",
/// "slope", "turn", "acceleration" or "deceleration" (`footwork_embed::codes::LIMIT`'s);
/// "unknown limit" for a value that is none of them. Takes an `int` so that any value a
/// caller holds is safe to pass.
#[no_mangle]
pub extern "C" fn fw_limit_name(limit: i32) -> *const c_char {
    const NAMES: [(FwLimit, &CStr); 8] = [
        (FwLimit::None, c"none"),
        (FwLimit::LegSpeed, c"leg_speed"),
        (FwLimit::Footholds, c"footholds"),
        (FwLimit::Stairs, c"stairs"),
        (FwLimit::Slope, c"slope"),
        (FwLimit::Turn, c"turn"),
        (FwLimit::Acceleration, c"acceleration"),
        (FwLimit::Deceleration, c"deceleration"),
    ];
    NAMES
        .iter()
        .find(|(l, _)| *l as i32 == limit)
        .map_or(c"unknown limit", |(_, name)| name)
        .as_ptr()
}

/// What the command governor made of a character's command in the last step
/// ([`fw_character_governed`]): how a game tells its player why the character goes slower
/// than asked (2 m/s asked up the built-in stairs: `FW_LIMIT_STAIRS`, a limit of 0.61 m/s,
/// as `tests/c/governed.c` prints).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwGoverned {
    /// The speed the gait was asked for along the heading, m/s: the command's, or less
    /// when limited.
    pub speed_mps: f64,
    /// The fastest speed the governor allows now, m/s: the least of the leg's top speed and
    /// the footholds', the stairs' and the slope's limits.
    pub speed_limit_mps: f64,
    /// Why `speed_mps` is below the command; `FW_LIMIT_NONE` when it is the command's.
    pub limited_by: FwLimit,
}

impl From<GovernedCommand> for FwGoverned {
    fn from(g: GovernedCommand) -> Self {
        FwGoverned {
            speed_mps: g.speed_mps,
            speed_limit_mps: g.speed_limit_mps,
            limited_by: g.limited_by.into(),
        }
    }
}

/// State (`footwork_embed::codes::STATE`): the walking stages (standing, walking).
pub const FW_STATE_WALKING: i32 = 0;
/// State: a running cycle.
pub const FW_STATE_RUNNING: i32 = 1;
/// State: falling (`state_detail` an `FW_FALL_KIND_*`).
pub const FW_STATE_FALLING: i32 = 2;
/// State: lying on the ground (`state_detail` an `FW_LYING_POSE_*`).
pub const FW_STATE_LYING: i32 = 3;
/// State: getting up (`state_detail` an `FW_GET_UP_STAGE_*`).
pub const FW_STATE_GETTING_UP: i32 = 4;
/// Fall kind: forward onto the hands and chest.
pub const FW_FALL_KIND_FORWARD: i32 = 0;
/// Fall kind: back, sitting down then rolling onto the back.
pub const FW_FALL_KIND_BACKWARD: i32 = 1;
/// Fall kind: to the character's left.
pub const FW_FALL_KIND_LEFT: i32 = 2;
/// Fall kind: to the character's right.
pub const FW_FALL_KIND_RIGHT: i32 = 3;
/// Fall kind: the knees buckle into a sit.
pub const FW_FALL_KIND_SIT: i32 = 4;
/// Lying pose: face down.
pub const FW_LYING_POSE_FACE_DOWN: i32 = 0;
/// Lying pose: face up.
pub const FW_LYING_POSE_FACE_UP: i32 = 1;
/// Lying pose: on the left side.
pub const FW_LYING_POSE_ON_LEFT_SIDE: i32 = 2;
/// Lying pose: on the right side.
pub const FW_LYING_POSE_ON_RIGHT_SIDE: i32 = 3;
/// Lying pose: sitting.
pub const FW_LYING_POSE_SITTING: i32 = 4;
/// Get-up stage: rolling from a side onto the front.
pub const FW_GET_UP_STAGE_ROLL: i32 = 0;
/// Get-up stage: hands under the shoulders, knees drawn in.
pub const FW_GET_UP_STAGE_PLACE_HANDS: i32 = 1;
/// Get-up stage: pushing up onto the hands and knees.
pub const FW_GET_UP_STAGE_PUSH_UP: i32 = 2;
/// Get-up stage: sitting up.
pub const FW_GET_UP_STAGE_SIT_UP: i32 = 3;
/// Get-up stage: onto a knee, the other foot forward.
pub const FW_GET_UP_STAGE_KNEEL: i32 = 4;
/// Get-up stage: rising to standing.
pub const FW_GET_UP_STAGE_STAND: i32 = 5;

/// Foot index of the left foot (`feet[0]`; `footwork_embed::codes::FOOT`).
pub const FW_FOOT_LEFT: u32 = 0;
/// Foot index of the right foot (`feet[1]`).
pub const FW_FOOT_RIGHT: u32 = 1;

/// Support body code of a foot on the static terrain (otherwise the plank's index, >= 0;
/// `footwork_embed::codes::SUPPORT`).
pub const FW_SUPPORT_GROUND: i32 = -1;

/// Terrain piece: an infinite plane; `params = {height}`.
pub const FW_TERRAIN_FLAT: u32 = 0;
/// Terrain piece: an axis-aligned block; `params = {min x, min z, max x, max z, top}`.
pub const FW_TERRAIN_BLOCK: u32 = 1;
/// Terrain piece: a ramp; `params = {start x, start z, heading, angle, up length, top
/// length, down length}` (m, rad).
pub const FW_TERRAIN_RAMP: u32 = 2;
/// Terrain piece: stairs; `params = {start x, start z, heading, rise, run, steps up, top
/// length, steps down}` (m, rad; the step counts whole numbers).
pub const FW_TERRAIN_STAIRS: u32 = 3;
/// Terrain piece: smooth hills; `params = {amplitude, wavelength, offset}` (m).
pub const FW_TERRAIN_HILLS: u32 = 4;
/// Terrain piece: a height grid; `params = {origin x, origin z, cell, nx, nz}` and
/// `heights` of `nx * nz` values, x fastest (m).
pub const FW_TERRAIN_GRID: u32 = 5;

/// A 3-vector, world frame unless said otherwise (+Y up).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwVec3 {
    /// x.
    pub x: f64,
    /// y (up).
    pub y: f64,
    /// z.
    pub z: f64,
}

/// A unit quaternion (x, y, z, w).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwQuat {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w (the scalar part).
    pub w: f64,
}

/// The fixed parameters of an empty world ([`fw_world_load_empty`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FwWorldDesc {
    /// Fixed time step, s, in [1/1000, 1/30] (the default is 0.01).
    pub dt_s: f64,
    /// Gravity magnitude, m/s^2, acting along -Y (the default is 9.8).
    pub gravity_mps2: f64,
}

/// One terrain piece ([`fw_world_load_empty`]); the terrain's height is the maximum over
/// its pieces.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FwTerrainPiece {
    /// One of the `FW_TERRAIN_*` kinds.
    pub kind: u32,
    /// The kind's parameters in the order its `FW_TERRAIN_*` constant lists (unused ones 0).
    pub params: [f64; 8],
    /// `FW_TERRAIN_GRID` only: the heights (borrowed for the call), else NULL.
    pub heights: *const f64,
    /// Number of values at `heights`.
    pub heights_len: usize,
}

/// How a character starts ([`fw_world_add_character`]; [`fw_character_init_default`] fills
/// in the defaults).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FwCharacterInit {
    /// Ground point x under the CoM, m.
    pub position_x: f64,
    /// Ground point z under the CoM, m.
    pub position_z: f64,
    /// Heading, rad (0 = +Z, pi/2 = +X).
    pub heading_rad: f64,
    /// Leg length as a fraction of rest, in [0.6, 1] (below 1: bent knees).
    pub leg_length_fraction: f64,
    /// Height of the feet above the ground, m (above 0: dropped, in flight).
    pub drop_height_m: f64,
    /// CoM velocity, m/s.
    pub velocity_mps: FwVec3,
    /// Angular velocity, rad/s.
    pub angular_velocity_rps: FwVec3,
}

/// One foot of a [`FwCharacterFrame`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwFootFrame {
    /// Contact point, m.
    pub pos_m: FwVec3,
    /// Hip (leg attachment), m.
    pub hip_m: FwVec3,
    /// Upward unit normal of the surface under the foot.
    pub surface_normal: FwVec3,
    /// Impulse through the foot in the last step, N s.
    pub impulse_n_s: FwVec3,
    /// Toe heading, rad.
    pub yaw_rad: f64,
    /// Hip-to-foot distance, m.
    pub leg_length_m: f64,
    /// Stance, swing or flight.
    pub contact: FwContact,
    /// 1 while a stance foot slides, else 0.
    pub slipping: u32,
    /// `FW_SUPPORT_GROUND`, or the index of the plank it stands on.
    pub support: i32,
}

/// A character as a host sees it after a step ([`fw_world_frames`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwCharacterFrame {
    /// Simulation time, s.
    pub time_s: f64,
    /// Centre of mass, m.
    pub com_m: FwVec3,
    /// CoM velocity, m/s.
    pub com_velocity_mps: FwVec3,
    /// Body orientation, body to world.
    pub orientation: FwQuat,
    /// Angular velocity, rad/s.
    pub angular_velocity_rps: FwVec3,
    /// `feet[FW_FOOT_LEFT]`, `feet[FW_FOOT_RIGHT]`.
    pub feet: [FwFootFrame; 2],
    /// Steering heading, rad.
    pub heading_rad: f64,
    /// Leg rest length, m.
    pub leg_rest_length_m: f64,
    /// Fall time, s, when `fallen` is 1 (else 0).
    pub fall_time_s: f64,
    /// Standing, stepping or flight.
    pub phase: FwPhase,
    /// The swinging foot while stepping (`FW_FOOT_LEFT` / `FW_FOOT_RIGHT`), else -1. In a
    /// walking step's double support this foot is still in stance (its `contact`), pushing
    /// off before it swings.
    pub swing_foot: i32,
    /// `FW_GAIT_STANDING`, `FW_GAIT_WALKING` or `FW_GAIT_RUNNING`.
    pub gait: FwGait,
    /// Touchdowns so far.
    pub steps: u32,
    /// Slips so far.
    pub slips: u32,
    /// 1 once the character has fallen, else 0.
    pub fallen: u32,
    /// 1 once a path command's goal is reached, else 0.
    pub goal_reached: u32,
    /// The gait controller's state: `FW_STATE_WALKING`, `FW_STATE_RUNNING`,
    /// `FW_STATE_FALLING`, `FW_STATE_LYING` or `FW_STATE_GETTING_UP`.
    pub state: i32,
    /// The state's detail: falling, its `FW_FALL_KIND_*`; lying, its `FW_LYING_POSE_*`;
    /// getting up, its `FW_GET_UP_STAGE_*`; -1 walking or running.
    pub state_detail: i32,
    /// Progress through the fall, the lying or the get-up stage, 0 to 1 (0 walking or
    /// running).
    pub state_phase: f64,
}

/// A footstep event ([`fw_world_drain_events`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwFootstepEvent {
    /// Time, s.
    pub time_s: f64,
    /// Foot position, m.
    pub pos_m: FwVec3,
    /// Character id.
    pub character: u32,
    /// `FW_FOOT_LEFT` or `FW_FOOT_RIGHT`.
    pub foot: u32,
    /// Touchdown or lift-off.
    pub kind: FwEventKind,
    /// `FW_SUPPORT_GROUND` or a plank index.
    pub support: i32,
}

/// One joint of a full-body pose ([`fw_character_pose`]): `world = parent_world * local`,
/// a point p maps to `rotation * p + translation`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FwJointPose {
    /// Joint origin in the world, m.
    pub world_translation_m: FwVec3,
    /// Joint to world rotation.
    pub world_rotation: FwQuat,
    /// Translation in the parent joint's frame, m (the root's: in the world).
    pub local_translation_m: FwVec3,
    /// Rotation in the parent joint's frame (the root's: in the world).
    pub local_rotation: FwQuat,
}

pub(crate) fn vec3(v: DVec3) -> FwVec3 {
    FwVec3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

pub(crate) fn dvec3(v: FwVec3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

pub(crate) fn quat(q: DQuat) -> FwQuat {
    FwQuat {
        x: q.x,
        y: q.y,
        z: q.z,
        w: q.w,
    }
}

pub(crate) fn foot_frame(f: &FootFrame) -> FwFootFrame {
    FwFootFrame {
        pos_m: vec3(f.pos_world),
        hip_m: vec3(f.hip_pos_world),
        surface_normal: vec3(f.surface_normal),
        impulse_n_s: vec3(f.impulse_n_s),
        yaw_rad: f.yaw_rad,
        leg_length_m: f.leg_length_m,
        contact: f.contact.into(),
        slipping: u32::from(f.slipping),
        support: codes::support(f.support),
    }
}

pub(crate) fn character_frame(f: &CharacterFrame, goal_reached: bool) -> FwCharacterFrame {
    FwCharacterFrame {
        time_s: f.time_s,
        com_m: vec3(f.com_pos_world),
        com_velocity_mps: vec3(f.com_vel_world),
        orientation: quat(f.orientation),
        angular_velocity_rps: vec3(f.ang_vel_world),
        feet: [foot_frame(&f.feet[0]), foot_frame(&f.feet[1])],
        heading_rad: f.heading_rad,
        leg_rest_length_m: f.leg_rest_length_m,
        fall_time_s: f.fall_time_s.unwrap_or(0.0),
        phase: f.phase.into(),
        swing_foot: codes::swing_foot(f.phase),
        gait: f.gait.into(),
        steps: f.steps,
        slips: f.slips,
        fallen: u32::from(f.fall_time_s.is_some()),
        goal_reached: u32::from(goal_reached),
        state: codes::state(f.controller.state),
        state_detail: codes::state_detail(f.controller.state),
        state_phase: f.controller.phase,
    }
}

pub(crate) fn footstep_event(e: &FootstepEvent) -> FwFootstepEvent {
    FwFootstepEvent {
        time_s: e.time_s,
        pos_m: vec3(e.pos_world),
        character: u32::try_from(e.character).unwrap_or(u32::MAX),
        foot: codes::foot(e.foot) as u32,
        kind: e.kind.into(),
        support: codes::support(e.support),
    }
}
