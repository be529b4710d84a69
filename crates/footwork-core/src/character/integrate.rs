//! Stage 7, body integration: the body's position and orientation over the step. Rigid legs
//! have already changed the velocities by impulses; spring-damper legs are integrated with
//! the body (velocity Verlet over sub-steps), their forces evaluated at each sub-step.

use glam::DVec3;

use super::legs::{LegLoadCap, LegSolve};
use super::state::{GyroLag, Side};
use super::supports::Supports;
use super::{Character, StepContext, StepOutput};
use crate::body::gyroscopic_accel;
use crate::leg::leg_length_rate_target;

impl Character {
    /// Stage 7: moves the body over the step. Rigid legs (`legs` from
    /// [`Self::solve_legs`]): the position drifts with the velocity the impulses left, the
    /// orientation turns by the midpoint rule with the gyroscopic term lagged from the step's
    /// start. Spring-damper legs: velocity Verlet over sub-steps with Eq 1's forces.
    #[inline]
    pub(super) fn integrate_body(
        &mut self,
        ctx: &StepContext,
        legs: LegSolve,
        ang_vel_start: DVec3,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) {
        match legs {
            LegSolve::Impulses(_) => {
                // The gyroscopic term at the step's start: the last step left it, unless
                // the angular velocity was changed since.
                let b = &mut self.state.body;
                let gyro = match self.state.gyro_lag {
                    Some(lag) if lag.ang_vel_rps == ang_vel_start => lag.accel_rps2,
                    _ => {
                        let l_start = self.cache.body_frame.apply_inertia(ang_vel_start);
                        gyroscopic_accel(&self.cache.body_frame, ang_vel_start, l_start)
                    }
                };
                b.pos += b.vel * ctx.dt_s;
                let accel_rps2 =
                    b.integrate_rotation_lagged(ctx.dt_s, &mut self.cache.body_frame, gyro);
                self.state.gyro_lag = Some(GyroLag {
                    ang_vel_rps: b.ang_vel,
                    accel_rps2,
                });
            }
            LegSolve::Springs { k_s, k_d, cap } => {
                self.integrate_with_spring_legs(ctx, k_s, k_d, cap, supports, out)
            }
        }
    }

    /// Eq 1's legs (stiffness `k_s` N/m, damping `k_d` N s/m) integrated with the body by
    /// velocity Verlet over sub-steps, gravity included, the Coulomb cone at each foot.
    fn integrate_with_spring_legs(
        &mut self,
        ctx: &StepContext,
        k_s: f64,
        k_d: f64,
        cap: LegLoadCap,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) {
        const SUBSTEPS: usize = 8;
        let h = ctx.dt_s / SUBSTEPS as f64;
        // Gravity was applied for the whole step in stage 3; spread it over the sub-steps
        // instead so the scheme stays symplectic.
        self.state.body.vel.y += ctx.g * ctx.dt_s;
        let mut total = [DVec3::ZERO; 2];
        // Velocity Verlet (kick, drift, kick) with the half kicks between two drifts merged
        // into one: the same scheme, one force application fewer per sub-step.
        let forces = self.spring_forces(ctx, k_s, k_d, cap, supports);
        self.kick(ctx, &forces, 0.5 * h, supports, out, &mut total);
        for i in 0..SUBSTEPS {
            let b = &mut self.state.body;
            b.pos += b.vel * h;
            b.integrate_rotation_in(h, &mut self.cache.body_frame);
            let forces = self.spring_forces(ctx, k_s, k_d, cap, supports);
            let kick_s = if i + 1 == SUBSTEPS { 0.5 * h } else { h };
            self.kick(ctx, &forces, kick_s, supports, out, &mut total);
        }
        // The knee straightens at a quarter of the spring's natural rate sqrt(k_s / m)
        // (4.7/s for the default 3 Hz leg, near the rigid leg's default Eq 5 rate of 5/s).
        let knee_rate_per_s = (k_s * self.state.body.inv_mass).sqrt() * SPRING_KNEE_RATE_SHARE;
        for side in Side::BOTH {
            self.state.feet[side.index()].impulse_n_s = total[side.index()];
            self.note_leg_force(total[side.index()].length(), ctx);
            // A yielded knee straightens at Eq 5's pace, at the spring's own rate.
            let f = &mut self.state.feet[side.index()];
            if f.knee_yield_m > 0.0 {
                let rate = leg_length_rate_target(f.knee_yield_m, 0.0, knee_rate_per_s);
                f.knee_yield_m = (f.knee_yield_m - rate * ctx.dt_s).max(0.0);
            }
        }
    }
}

/// The rate a spring leg's yielded knee straightens at, as a share of the spring's natural
/// rate `sqrt(k_s / m)`.
const SPRING_KNEE_RATE_SHARE: f64 = 0.25;
