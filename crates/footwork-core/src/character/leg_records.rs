//! Stage 6's bookkeeping, apart from the solve: what the rigid legs' impulses did is
//! recorded (the impulse each foot took, zero for the others, the peak leg force, the slips counted as a foot
//! starts slipping), and the one slip law of both leg models: a slipping foot slides by what
//! the solve (rigid legs) or the sub-step's kick (spring legs) worked out for it.

use glam::DVec3;

use super::legs::{LegOutcome, LegSolve, Slip};
use super::state::Side;
use super::supports::Supports;
use super::{Character, StepContext};

impl Character {
    /// Stage 7a's books, after the rigid legs' impulses are in the velocity: each stance
    /// leg's outcome in the solve's order. Spring-damper legs record theirs at each of stage
    /// 7's sub-steps (their feet slide while the body moves).
    #[inline]
    pub(super) fn record_leg_outcomes(
        &mut self,
        ctx: &StepContext,
        legs: &LegSolve,
        supports: &Supports,
    ) {
        let LegSolve::Impulses(outcomes) = legs else {
            return;
        };
        // A foot the ground gave nothing this step (in the air, or lifted off since the
        // last) reads zero, not the last stance's impulse.
        for f in &mut self.state.feet {
            f.impulse_n_s = DVec3::ZERO;
        }
        let [first, second] = outcomes;
        if let Some(o) = first {
            self.record_leg_outcome(ctx, o, supports);
        }
        if let Some(o) = second {
            self.record_leg_outcome(ctx, o, supports);
        }
    }

    #[inline(always)]
    fn record_leg_outcome(&mut self, ctx: &StepContext, o: &LegOutcome, supports: &Supports) {
        self.state.feet[o.side.index()].impulse_n_s = o.given_n_s;
        self.note_leg_force(o.impulse_n_s, ctx);
        self.note_slip(o.side, o.slipping);
        if let Some(slip) = &o.slip {
            self.slide_slipping_foot(o.side, slip, ctx.dt_s, supports);
        }
    }

    /// The one slip law, for either leg model: a stance foot on `side` outside the Coulomb
    /// cone (Eq 3-4 of docs/model.md: the ground gives the tangential part clamped to
    /// `|F_t| = mu F_n`, friction opposing the slide) slides along its surface in the
    /// direction the leg pushes it (`slip.dir`, against the friction the ground gives), at
    /// the speed `v_s` (m/s) that holds the leg's length rate at `slip.target_mps` (m/s)
    /// given the body's velocity now (after the leg's impulse or the sub-step's kick):
    /// `(v_hip - v_support) . n - v_s (dir . n) = target`, at most [`MAX_SLIDE_MPS`], for
    /// `dt_s` seconds (a step, or a spring leg's sub-step). A leg that is not shortening
    /// faster than its target, or a push across the leg, slides nothing.
    #[inline(always)]
    pub(super) fn slide_slipping_foot(
        &mut self,
        side: Side,
        slip: &Slip,
        dt_s: f64,
        supports: &Supports,
    ) {
        let f = &mut self.state.feet[side.index()];
        let v_support = supports.body(slip.slot).velocity_at(f.pos_world);
        let rate =
            (self.state.body.velocity_at(slip.hip) - v_support).dot(slip.leg_n) - slip.target_mps;
        let along_leg = slip.dir.dot(slip.leg_n);
        if rate < 0.0 && along_leg < -MIN_SLIDE_ALONG_LEG {
            let delta = slip.dir * ((rate / along_leg).min(MAX_SLIDE_MPS) * dt_s);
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

/// The fastest a slipping foot slides, m/s.
const MAX_SLIDE_MPS: f64 = 5.0;

/// The least component of the slide's direction along the leg (against it) for which a
/// slide changes the leg's length: a push across the leg slides nothing.
const MIN_SLIDE_ALONG_LEG: f64 = 1e-6;
