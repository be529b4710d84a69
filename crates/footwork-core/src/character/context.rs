//! What a step reads (the world's read-only view) and what it hands back (impulses on shared
//! bodies, footstep events), and the reaction impulses recorded for the bridge.

use glam::DVec3;

use super::state::{Foot, FootstepEvent, FootstepKind, Side, SupportBody};
use crate::disturb::DragBox;
use crate::surface::Surface;

/// Read-only view of the world a character steps in.
pub(crate) struct StepContext<'a> {
    /// The time step, s.
    pub dt_s: f64,
    /// Gravity magnitude, m/s^2 (acts along -Y).
    pub g: f64,
    /// `1 / g`, s^2/m.
    pub inv_g: f64,
    /// Weight of this step's load in its low-pass of time constant
    /// [`LOAD_FILTER_TIME_CONSTANT_S`]: `dt / (tau + dt)`.
    pub load_filter_alpha: f64,
    /// Simulation time at the start of the step, s.
    pub time_s: f64,
    /// The terrain and bridge under the feet.
    pub surface: Surface<'a>,
    /// The boxes a rope may pull.
    pub boxes: &'a [DragBox],
}

/// What a character's step hands back to the world: impulses on shared bodies and events.
/// Fixed-size so the step allocates nothing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepOutput {
    /// (plank, linear impulse N s, world point, angular impulse N m s).
    pub plank_impulses: [(usize, DVec3, DVec3, DVec3); 8],
    pub plank_impulse_count: usize,
    /// The first `event_count` are this step's events (the rest is stale).
    pub events: [FootstepEvent; 4],
    pub event_count: usize,
    /// Force of the rope on its box, N.
    pub box_force: Option<(usize, DVec3)>,
    /// The character's state left this step non-finite or absurdly fast (see
    /// [`Character::state_is_sane`]).
    pub diverged: bool,
}

impl Default for StepOutput {
    fn default() -> Self {
        let unused = FootstepEvent {
            time_s: 0.0,
            character: 0,
            foot: Side::Left,
            kind: FootstepKind::Touchdown,
            pos_world: DVec3::ZERO,
            support: SupportBody::Ground,
        };
        Self {
            plank_impulses: [(0, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO); 8],
            plank_impulse_count: 0,
            events: [unused; 4],
            event_count: 0,
            box_force: None,
            diverged: false,
        }
    }
}

impl StepOutput {
    /// Empties the output for the next step (counts only: the arrays are overwritten).
    pub fn clear(&mut self) {
        self.plank_impulse_count = 0;
        self.event_count = 0;
        self.box_force = None;
        self.diverged = false;
    }

    /// This step's footstep events.
    pub fn events(&self) -> &[FootstepEvent] {
        &self.events[..self.event_count]
    }

    /// Records a footstep event of `foot` (on `side`) at this step's time.
    pub(super) fn push_footstep(
        &mut self,
        ctx: &StepContext,
        side: Side,
        kind: FootstepKind,
        foot: &Foot,
    ) {
        self.push_event(FootstepEvent {
            time_s: ctx.time_s,
            // The world fills in the character's index when it collects the events.
            character: 0,
            foot: side,
            kind,
            pos_world: foot.pos_world,
            support: foot.support,
        });
    }

    fn push_event(&mut self, e: FootstepEvent) {
        if self.event_count < self.events.len() {
            self.events[self.event_count] = e;
            self.event_count += 1;
        }
    }
}

/// Time constant of the low-pass of the sustained external load that feeds Eq 8, s.
pub(crate) const LOAD_FILTER_TIME_CONSTANT_S: f64 = 0.3;

/// Records an impulse on plank `id` (nothing for the ground, `None`), merging into the
/// plank's last slot once the output is full.
pub(super) fn record_plank_impulse(
    out: &mut StepOutput,
    id: Option<usize>,
    linear: DVec3,
    at: DVec3,
    angular: DVec3,
) {
    let Some(k) = id else { return };
    if out.plank_impulse_count < out.plank_impulses.len() {
        out.plank_impulses[out.plank_impulse_count] = (k, linear, at, angular);
        out.plank_impulse_count += 1;
    } else {
        // Merge into the last slot of the same plank (the angular part keeps the total
        // momentum; the lever arm of the linear part is approximated at its first point).
        for slot in out.plank_impulses.iter_mut().rev() {
            if slot.0 == k {
                slot.3 += (at - slot.2).cross(linear) + angular;
                slot.1 += linear;
                return;
            }
        }
    }
}
