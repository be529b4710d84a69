//! The step's caches: a workspace of values derived from the state that the step keeps
//! between steps to save arithmetic. Each entry carries what it was derived from and is
//! recomputed when that changed, so [`StepCache::of`] may rebuild the whole workspace at
//! any step without changing a bit of any result (tests/caches.rs holds the step to that).

use glam::DVec2;

use super::command::CommandMemo;
use super::shared::HeadingFrame;
use super::state::{CharacterState, Side};
use crate::body::BodyFrame;
use crate::support::SupportPolygon;
use crate::terrain::heading_dir_xz;

/// The caches of one character.
#[derive(Debug, Clone)]
pub(crate) struct StepCache {
    /// The body's rotation and world inertia at the orientation it was built for (checked
    /// against the body at the start of each step, and refreshed in place when the
    /// orientation is integrated).
    pub body_frame: BodyFrame,
    /// The directions of the last heading used (recomputed when the heading moves).
    pub heading: HeadingFrame,
    /// The last velocity command's clamped velocity, speed and heading (recomputed when the
    /// command or the speed limit changes; `None`: none yet).
    pub command: Option<CommandMemo>,
    /// Each foot's unit toe direction (x, z) with the yaw (rad) it is the direction of.
    pub toe: [(f64, DVec2); 2],
    /// Alexander's step duration for the last commanded speed (recomputed when the speed
    /// changes; `None`: none yet).
    pub steady_step: Option<SteadyStepMemo>,
    /// The gait's timing of this step, worked out from the state at its start (stage 2).
    pub timing: StepTiming,
    /// The support polygon of the last two stance feet it was built for (the soles' centres
    /// and toe directions, (x, z)): a double support keeps its feet for many steps.
    pub double_support_polygon: Option<([(DVec2, DVec2); 2], SupportPolygon)>,
}

/// `planner::steady_step_duration_s` of one commanded speed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SteadyStepMemo {
    /// The commanded speed, m/s (the leg and gravity are the character's and the world's,
    /// fixed).
    pub speed_mps: f64,
    /// Its step duration, s.
    pub step_s: f64,
}

/// The gait's timing of one step, from the commanded speed and the ground ahead.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct StepTiming {
    /// The commanded horizontal speed the timing is for, m/s (the gait label's too).
    pub desired_speed_mps: f64,
    /// The walking step: its duration (swing and double support), s.
    pub step_s: f64,
    /// Its double support, s (0: none, a swing of `swing_duration_s`).
    pub double_support_s: f64,
    /// Alexander's step duration at the commanded speed, s (the running cycle's step).
    pub steady_step_s: f64,
    /// Whether the CoM is on a staircase or within the gait's margin of one (`gait.rs`):
    /// there the step keeps its hard landings.
    pub near_stairs: bool,
    /// Whether the static ground is level from under the CoM to a steady step ahead
    /// (`Character::ground_is_level_over`).
    pub level_ahead: bool,
}

impl StepCache {
    /// The caches rebuilt from the state alone.
    pub fn of(state: &CharacterState) -> Self {
        Self {
            body_frame: state.body.frame(),
            heading: HeadingFrame::of(state.heading_rad),
            command: None,
            toe: Side::BOTH.map(|side| {
                let yaw = state.feet[side.index()].yaw_rad;
                (yaw, heading_dir_xz(yaw))
            }),
            steady_step: None,
            timing: StepTiming::default(),
            double_support_polygon: None,
        }
    }

    /// The toe direction (x, z) of a foot of yaw `yaw_rad` on `side`, from the cache when it
    /// holds that yaw.
    #[inline(always)]
    pub fn toe_dir_xz(&self, side: Side, yaw_rad: f64) -> DVec2 {
        let (yaw, dir) = self.toe[side.index()];
        if yaw.to_bits() == yaw_rad.to_bits() {
            dir
        } else {
            heading_dir_xz(yaw_rad)
        }
    }
}
