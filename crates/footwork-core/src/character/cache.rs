//! The step's caches: a workspace of values derived from the state that the step keeps
//! between steps to save arithmetic. Each entry carries what it was derived from and is
//! recomputed when that changed, so [`StepCache::of`] may rebuild the whole workspace at
//! any step without changing a bit of any result (tests/caches.rs holds the step to that).

use glam::DVec2;

use super::command::CommandMemo;
use super::shared::HeadingFrame;
use super::state::{CharacterState, Side};
use crate::body::BodyFrame;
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
