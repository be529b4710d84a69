//! Stage 6's bookkeeping, apart from the solve: what the rigid legs' impulses did is
//! recorded (the peak leg force, the slips counted as a foot starts slipping) and a
//! slipping foot slides by what the solve worked out for it.

use super::legs::{LegOutcome, LegSolve};
use super::state::Side;
use super::{Character, StepContext};

impl Character {
    /// Stage 6b: for rigid legs, each stance leg's outcome in the solve's order; spring-damper
    /// legs record theirs at each of stage 7's sub-steps (their feet slide while the body
    /// moves).
    #[inline]
    pub(super) fn record_leg_outcomes(&mut self, ctx: &StepContext, legs: &LegSolve) {
        let LegSolve::Impulses(outcomes) = legs else {
            return;
        };
        for o in outcomes.iter().flatten() {
            self.record_leg_outcome(ctx, o);
        }
    }

    #[inline(always)]
    fn record_leg_outcome(&mut self, ctx: &StepContext, o: &LegOutcome) {
        self.note_leg_force(o.impulse_n_s, ctx);
        self.note_slip(o.side, o.slipping);
        if let Some(delta) = o.slide_m {
            let f = &mut self.state.feet[o.side.index()];
            f.pos_world += delta;
            f.slip_distance_m += delta.length();
        }
    }

    /// Counts a slip when the foot on `side` starts slipping and keeps whether it slips.
    #[inline(always)]
    pub(super) fn note_slip(&mut self, side: Side, slipping: bool) {
        let f = &mut self.state.feet[side.index()];
        if slipping && !f.slipping {
            self.state.slips += 1;
        }
        f.slipping = slipping;
    }
}
