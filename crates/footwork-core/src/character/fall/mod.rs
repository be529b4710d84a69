//! Falling, lying and getting up: the gait controller's states once recovery has failed
//! ([`Controller::Falling`], [`Controller::Lying`], [`Controller::GettingUp`]), and the
//! step that runs while the character is in one of them instead of the gait stages.
//!
//! - `topple.rs`: the fall. The body rotates as a rigid body about the feet still on the
//!   ground, the way the push and its momentum take it (an inverted pendulum about the
//!   support, forward, backward or to a side); falling back it buckles at the knees into a
//!   sit and, with momentum left, rolls onto its back; with no foot down it is ballistic.
//! - `lying.rs`: the body's contact points (pelvis, chest, head; hands, knees, feet), how
//!   a body comes to rest on the surface (face down, face up, on a side, sitting) and the
//!   settling onto that rest pose.
//! - `get_up.rs`: the get-up, a deterministic sequence of stages chosen by how the body
//!   lies, each a smooth move between two key poses with the weight-bearing hands, knees
//!   and feet planted; at its end the standing balance takes over.
//!
//! Frames: the get-up's key poses are written in the lying place's frame: origin on the
//! surface under the pelvis, `u` the horizontal direction the character will face when it
//! stands, lateral offsets positive to its left; lengths in leg rest lengths.

mod get_up;
mod lying;
mod topple;

use glam::{DQuat, DVec3};

use super::controller::Controller;
use super::state::Side;
use super::{Character, StepContext, StepOutput};

pub use lying::{BODY_POINTS, BODY_POINT_RADII};

/// Which way a fall goes, relative to the way the character faced when it began.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FallKind {
    /// Toppling forward about the feet, onto the hands and the chest.
    Forward,
    /// Falling back: sitting down at the knees, then rolling onto the back.
    Backward,
    /// Toppling over to the character's `side`.
    Sideways {
        /// The side it falls to.
        side: Side,
    },
    /// Falling back too slowly to roll: the knees buckle into a sit, and it stays sitting.
    Sit,
}

/// How a body lies once a fall is over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LyingPose {
    /// On the chest and the thighs.
    FaceDown,
    /// On the back.
    FaceUp,
    /// On a side.
    OnSide {
        /// The side that lies on the ground.
        side: Side,
    },
    /// Sitting on the ground, the legs out in front, the hands behind.
    Sitting,
}

/// The stages of getting up; which of them a get-up visits, in which order, is chosen by
/// the [`LyingPose`] it starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GetUpStage {
    /// From a side onto the front.
    Roll,
    /// Face down: the hands under the shoulders, the knees drawn in.
    PlaceHands,
    /// Face down: the push up onto the hands and knees.
    PushUp,
    /// Face up or sitting: sitting up, the hands behind, the feet drawn in.
    SitUp,
    /// Onto one knee with the other foot forward.
    Kneel,
    /// Rising over the forward foot to standing, the other foot brought alongside.
    Stand,
}

/// The part of a fall under way ([`Controller::Falling`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum FallSegment {
    /// Rotating as a rigid body about the support (`FallMotion::pivot_world`).
    #[default]
    Topple,
    /// No support under it: ballistic until a body point reaches the surface.
    Airborne,
    /// Falling back: the knees buckle and the pelvis drops to the ground behind the feet.
    Buckle,
    /// Sitting, the trunk rolls back onto the ground.
    RollBack,
}

/// The state of a fall, of lying and of getting up: plain data (part of
/// [`super::CharacterState`]); its meaning depends on the controller's state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FallMotion {
    /// Time since the controller's state (or the get-up's stage) began, s.
    pub time_in_state_s: f64,
    /// Progress through the state or stage, 0 to 1 (a topple: its lean from the start to
    /// 90 degrees; lying: towards the earliest get-up; a get-up stage: its time).
    pub phase: f64,
    /// The fall's part under way.
    pub segment: FallSegment,
    /// The point the body topples about (the mean of the feet on the ground), world, m.
    pub pivot_world: DVec3,
    /// Horizontal unit direction the fall goes, world.
    pub direction: DVec3,
    /// Lean of the pivot-to-CoM line from the vertical towards `direction`, rad (a
    /// topple), or of the trunk back from the vertical (a roll back), rad.
    pub lean_rad: f64,
    /// Rate of `lean_rad`, rad/s.
    pub lean_rate_rps: f64,
    /// The body's CoM and orientation when the current motion began (a topple's start,
    /// a buckle's start, a settle's start), world.
    pub start_pos_world: DVec3,
    /// See `start_pos_world`.
    pub start_orientation: DQuat,
    /// The feet when the current motion began, world, m (a settle moves them to the rest
    /// pose).
    pub start_feet_world: [DVec3; 2],
    /// The lean the current topple started from, rad.
    pub start_lean_rad: f64,
    /// Duration of the current buckle or settle, s.
    pub segment_duration_s: f64,
    /// Origin of the lying place's frame: the surface under the pelvis, world, m.
    pub place_origin_world: DVec3,
    /// The lying place's `u`: the horizontal unit direction the character faces when it
    /// stands up, world.
    pub place_forward: DVec3,
    /// Upward unit normal of the surface at the lying place.
    pub place_normal: DVec3,
    /// The hands' ground contact points, world, m (left, right).
    pub hands_world: [DVec3; 2],
    /// The knees' ground contact points, world, m (left, right).
    pub knees_world: [DVec3; 2],
    /// Whether each hand bears weight (then it stays where it was put).
    pub hands_loaded: [bool; 2],
    /// Whether each knee bears weight (then it stays where it was put).
    pub knees_loaded: [bool; 2],
    /// Whether each foot bears weight (then it stays where it was put).
    pub feet_loaded: [bool; 2],
    /// Getting up from a side, how far the trunk moves sideways with the roll onto the
    /// front (zero on open ground; on a stair's tread, away from the next riser), world, m.
    pub roll_shift_world: DVec3,
    /// Getting up, how far sideways of the lying place (along its left, world, m) the feet
    /// stand and the body rises over them: zero where the feet fit side by side where it
    /// lay; lying along a stair's tread, onto the one tread (standing up across its edge,
    /// one foot a rise lower than the other, it slid down the flight as it turned).
    pub stand_shift_world: DVec3,
    /// No ground to get up on at the lying place (the terrain's void): it stays down.
    pub no_ground: bool,
    /// Falls so far (the first, and each knock-down while getting up).
    pub falls: u32,
}

impl Controller {
    /// Whether the character is down: falling, lying or getting up (the gait stages do not
    /// run).
    #[inline(always)]
    pub fn is_down(self) -> bool {
        matches!(
            self,
            Controller::Falling { .. } | Controller::Lying { .. } | Controller::GettingUp { .. }
        )
    }
}

/// The velocity change of one step's pushes (m/s) that knocks a character down while it
/// gets up: 0.35 m/s, the shove at which the standing legs brace (25 N s on 70 kg; loads.rs).
const KNOCK_DOWN_MPS: f64 = 0.35;

impl Character {
    /// The step of a character that is down, in place of the gait stages: the external
    /// loads (pushes knock a getting-up character down again; with `get_up` off none are
    /// applied, as a fallen body's step always was), then the fall, the lying or the
    /// get-up.
    pub(super) fn step_down(&mut self, ctx: &StepContext, out: &mut StepOutput) {
        if self.params.get_up {
            let pushed = self
                .external_loads(ctx, out)
                .velocity_change_without_gravity_mps(self.state.body.inv_mass, ctx.g, ctx.dt_s);
            if matches!(self.state.controller, Controller::GettingUp { .. })
                && pushed.length() > KNOCK_DOWN_MPS
            {
                self.knock_down(ctx, pushed);
            }
        }
        self.state.fall.time_in_state_s += ctx.dt_s;
        match self.state.controller {
            Controller::Falling { kind } => self.step_falling(ctx, kind),
            Controller::Lying { pose } => self.step_lying(ctx, pose),
            Controller::GettingUp { from, stage } => self.step_getting_up(ctx, from, stage),
            Controller::Walking | Controller::Running => {}
        }
    }
}
