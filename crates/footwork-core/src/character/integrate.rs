//! Stage 7, the integrator: the one writer of the body's velocity, from the step's loads,
//! legs and the controller's impulses (the ankle, the upright torque, the push-off, applied
//! where stages 4 and 5 decide them), and of its position and orientation. Its velocity half runs before the legs are
//! solved (stage 3b: the pushes, and for rigid legs the step's forces, gravity among them,
//! so the leg solve sees the velocity they leave, as a semi-implicit Euler step's constraint
//! solve does); after the solve, rigid legs' impulses are added and the position drifts with
//! the velocity; spring-damper legs are integrated with the body (velocity Verlet over
//! sub-steps), the step's forces and Eq 1's evaluated at each sub-step.

use glam::DVec3;

use super::context::record_plank_impulse;
use super::legs::{LegLoadCap, LegSolve, Slip, SpringForce};
use super::loads::ExternalLoads;
use super::model::SpringLeg;
use super::state::{GyroLag, Side};
use super::supports::Supports;
use super::{Character, StepContext, StepOutput};
use crate::body::gyroscopic_accel;
use crate::leg::leg_length_rate_target;
use crate::params::LegModel;

/// What every kick of a step's spring legs applies: Eq 1's gains, stiffness `k_s` (N/m) and
/// damping `k_d` (N s/m), the legs' load cap (N) and the step's forces per unit mass
/// (gravity and the sustained loads, m/s^2, world).
#[derive(Clone, Copy)]
struct SpringKick {
    k_s: f64,
    k_d: f64,
    cap: LegLoadCap,
    accel_mps2: DVec3,
}

/// A slipping spring foot's kick, for [`Character::slide_spring_foot`].
#[derive(Clone, Copy)]
struct SpringSlip {
    /// What the cone took off the leg's force, N, world.
    shortfall_n: DVec3,
    /// The unit leg, foot to hip, world.
    leg_n: DVec3,
    /// The hip, m, world.
    hip: DVec3,
    /// The foot, m, world.
    foot_pos: DVec3,
    /// The support body's slot (`None`: the static ground).
    slot: Option<usize>,
}

/// How the upright torque changes the body's angular velocity (see
/// [`Character::apply_control_rotation`]).
#[derive(Clone, Copy, Debug)]
pub(super) enum ControlRotation {
    /// The angular velocity change itself, rad/s, world (an unclamped torque `I a`: its
    /// impulse changes `w` by `a dt` exactly).
    Rate {
        /// rad/s, world.
        dw_rps: DVec3,
    },
    /// A clamped torque's angular impulse, N m s, world.
    Impulse {
        /// N m s, world.
        l_n_m_s: DVec3,
    },
}

impl Character {
    /// Stage 3b: the velocity half of the step's external loads. The pushes' impulses now;
    /// for rigid legs the step's forces (gravity, pulls, the rope) too, before the leg
    /// solve; spring-damper legs take the forces at each of [`Self::integrate_body`]'s
    /// sub-steps instead.
    #[inline(always)]
    pub(super) fn apply_external_loads(&mut self, ctx: &StepContext, loads: &ExternalLoads) {
        let b = &mut self.state.body;
        if loads.push_n_s != DVec3::ZERO {
            b.vel += loads.push_n_s * b.inv_mass;
            b.ang_vel += self.cache.body_frame.inv_inertia_world * loads.push_moment_n_m_s;
        }
        if let LegModel::Impulse { .. } = self.params.leg_model {
            b.vel += loads.accel_mps2 * ctx.dt_s;
        }
    }

    /// The controller's impulse on the body's CoM this step (the ankle's centre of pressure
    /// force, stage 5; the trailing leg's push-off, stage 4), as the velocity change
    /// `dv_mps` (m/s, world) it gives: applied at once, so the stages after it (the leg
    /// solve) see it, as they see the pushes of stage 3b.
    #[inline(always)]
    pub(super) fn apply_control_velocity_change(&mut self, dv_mps: DVec3) {
        self.state.body.vel += dv_mps;
    }

    /// The upright torque's change of the body's angular velocity this step (stage 5):
    /// `dw_rps` (rad/s, world) exactly when the torque was not clamped, or the angular
    /// impulse `l_n_m_s` (N m s, world) of the clamped torque through the body's inverse
    /// inertia.
    #[inline(always)]
    pub(super) fn apply_control_rotation(&mut self, change: ControlRotation) {
        match change {
            ControlRotation::Rate { dw_rps } => self.state.body.ang_vel += dw_rps,
            ControlRotation::Impulse { l_n_m_s } => self
                .state
                .body
                .apply_angular_impulse_in(l_n_m_s, &self.cache.body_frame),
        }
    }

    /// Stage 7a: the rigid legs' impulses (`legs` from [`Self::solve_legs`]) into the
    /// body's velocity, in the solve's order.
    #[inline(always)]
    pub(super) fn apply_leg_impulses(&mut self, legs: &LegSolve) {
        let LegSolve::Impulses(outcomes) = legs else {
            return;
        };
        let b = &mut self.state.body;
        // Each outcome as its own straight-line code (a loop over the pair keeps it in
        // memory).
        let [first, second] = outcomes;
        if let Some(o) = first {
            b.vel += o.body_dv_mps;
            b.ang_vel += o.body_dw_rps;
        }
        if let Some(o) = second {
            b.vel += o.body_dv_mps;
            b.ang_vel += o.body_dw_rps;
        }
    }

    /// Stage 7b: moves the body over the step. Rigid legs: the position drifts with the
    /// velocity the impulses left, the orientation turns by the midpoint rule with the
    /// gyroscopic term lagged from the step's start. Spring-damper legs: velocity Verlet over
    /// sub-steps with the step's forces `loads` and Eq 1's.
    #[inline]
    pub(super) fn integrate_body(
        &mut self,
        ctx: &StepContext,
        legs: &LegSolve,
        loads: &ExternalLoads,
        ang_vel_start: DVec3,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) {
        match legs {
            LegSolve::Impulses(_) => {
                let b = &mut self.state.body;
                b.pos += b.vel * ctx.dt_s;
                self.rotate_over_step(ctx, ang_vel_start);
            }
            &LegSolve::Springs { gains, cap } => {
                self.integrate_with_spring_legs(ctx, gains, cap, loads.accel_mps2, supports, out)
            }
        }
    }

    /// The orientation over the step by the midpoint rule, with the angular velocity the
    /// step's impulses left and the gyroscopic term lagged from
    /// the step's start (`ang_vel_start`): the last step left it, unless the angular velocity
    /// was changed since. The world angular momentum is kept exactly.
    #[inline(always)]
    fn rotate_over_step(&mut self, ctx: &StepContext, ang_vel_start: DVec3) {
        let b = &mut self.state.body;
        let gyro = match self.state.gyro_lag {
            Some(lag) if lag.ang_vel_rps == ang_vel_start => lag.accel_rps2,
            _ => {
                let l_start = self.cache.body_frame.apply_inertia(ang_vel_start);
                gyroscopic_accel(&self.cache.body_frame, ang_vel_start, l_start)
            }
        };
        let accel_rps2 = b.integrate_rotation_lagged(ctx.dt_s, &mut self.cache.body_frame, gyro);
        self.state.gyro_lag = Some(GyroLag {
            ang_vel_rps: b.ang_vel,
            accel_rps2,
        });
    }

    /// Eq 1's legs of `gains` integrated with the body by velocity Verlet over sub-steps,
    /// with the step's forces per unit mass `accel_mps2` (gravity and the sustained loads),
    /// the Coulomb cone at each foot.
    fn integrate_with_spring_legs(
        &mut self,
        ctx: &StepContext,
        gains: SpringLeg,
        cap: LegLoadCap,
        accel_mps2: DVec3,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) {
        const SUBSTEPS: usize = 8;
        let SpringLeg { k_s, k_d, .. } = gains;
        let h = ctx.dt_s / SUBSTEPS as f64;
        let mut total = [DVec3::ZERO; 2];
        // Velocity Verlet (kick, drift, kick) with the half kicks between two drifts merged
        // into one: the same scheme, one force application fewer per sub-step.
        let kick = SpringKick {
            k_s,
            k_d,
            cap,
            accel_mps2,
        };
        // The body's world angular momentum over the sub-steps: the rotation steps keep it
        // and the kicks add their impulses' moments to it, so it is carried from one
        // sub-step to the next rather than worked out from the angular velocity at each.
        let mut l_world = self.cache.body_frame.apply_inertia(self.state.body.ang_vel);
        self.kick(ctx, kick, 0.5 * h, supports, out, &mut total, &mut l_world);
        // The rotation's gyroscopic term at the first drift, lagged over the step's
        // sub-steps (their kicks change `w` by a step's leg impulses, as the rigid legs'
        // lagged term sees them): one evaluation per step rather than one per sub-step.
        // (A body without inertia does not rotate: the term is then unused.)
        let gyro = gyroscopic_accel(&self.cache.body_frame, self.state.body.ang_vel, l_world);
        for i in 0..SUBSTEPS {
            let b = &mut self.state.body;
            b.pos += b.vel * h;
            b.integrate_rotation_with_momentum(h, &mut self.cache.body_frame, l_world, gyro);
            let kick_s = if i + 1 == SUBSTEPS { 0.5 * h } else { h };
            self.kick(ctx, kick, kick_s, supports, out, &mut total, &mut l_world);
        }
        let knee_rate_per_s = gains.knee_rate_per_s;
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

    /// One velocity-Verlet kick of `h` seconds: the stance feet's Eq 1 forces at the body's
    /// state now (legs.rs: gains and load cap of `kick`, after the cone; with whether the
    /// foot slips) and the step's forces per unit mass `kick.accel_mps2`, on the body and
    /// supports, the impulses added to `total` and their moments about the CoM to the
    /// body's angular momentum `l_world`; a slipping foot slides by the one slip law
    /// (`Character::slide_slipping_foot`).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn kick(
        &mut self,
        ctx: &StepContext,
        kick: SpringKick,
        h: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
        total: &mut [DVec3; 2],
        l_world: &mut DVec3,
    ) {
        let SpringKick {
            k_s,
            k_d,
            cap,
            accel_mps2,
        } = kick;
        let left = self.spring_leg(ctx, Side::Left, k_s, k_d, supports);
        let right = self.spring_leg(ctx, Side::Right, k_s, k_d, supports);
        let load = [
            left.map_or(0.0, |l| l.load_n),
            right.map_or(0.0, |l| l.load_n),
        ];
        let capped = cap.apply(load);
        self.state.body.vel += accel_mps2 * h;
        // Each foot as its own straight-line code, its force and then its impulse (a loop
        // over the pair keeps the forces in memory; a foot's force reads nothing the other
        // foot's impulse changes).
        // A foot off the ground has no force and no impulse (most sub-steps of a walk have
        // one).
        if left.is_some() {
            let force = self.spring_leg_force(Side::Left, left, capped[0], k_s, k_d, cap);
            self.kick_leg(Side::Left, force, h, supports, out, total, l_world);
        }
        if right.is_some() {
            let force = self.spring_leg_force(Side::Right, right, capped[1], k_s, k_d, cap);
            self.kick_leg(Side::Right, force, h, supports, out, total, l_world);
        }
    }

    /// [`Self::kick`]'s impulse of the foot on `side`, its force `force` (nothing for a foot
    /// off the ground), its moment added to the body's angular momentum `l_world`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn kick_leg(
        &mut self,
        side: Side,
        force: SpringForce,
        h: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
        total: &mut [DVec3; 2],
        l_world: &mut DVec3,
    ) {
        let SpringForce {
            force_n,
            shortfall_n,
            leg_n,
            hip,
            slot,
        } = force;
        if force_n == DVec3::ZERO {
            return;
        }
        let foot_pos = self.state.feet[side.index()].pos_world;
        let j = force_n * h;
        // Eq 3 between the body at the hip and the support at the foot; the impulse's moment
        // about the CoM is the change of the body's angular momentum.
        let body = &mut self.state.body;
        let moment = (hip - body.pos).cross(j);
        body.vel += j * body.inv_mass;
        body.ang_vel += self.cache.body_frame.inv_inertia_world * moment;
        *l_world += moment;
        if let Some(s) = slot {
            supports.body_mut(s).apply_impulse_at(-j, foot_pos);
        }
        total[side.index()] += j;
        if let Some(s) = slot {
            record_plank_impulse(out, supports.ids[s], -j, foot_pos, DVec3::ZERO);
        }
        self.note_slip(side, shortfall_n.is_some());
        if let Some(shortfall_n) = shortfall_n {
            let spring_slip = SpringSlip {
                shortfall_n,
                leg_n,
                hip,
                foot_pos,
                slot,
            };
            self.slide_spring_foot(side, spring_slip, h, supports);
        }
    }

    /// The one slip law of both leg models (`Character::slide_slipping_foot`) for a spring
    /// foot on `side` over a sub-step of `h` seconds, after its kick: the slide holds the
    /// leg's length rate where a held foot would have left it, the body's velocity at the hip
    /// along the leg now plus what the cone's shortfall impulse would have added to it (Eq 3
    /// at the hip), as a rigid leg's slide holds its constraint's target. Out of line: most
    /// kicks have no slipping foot, and the kick stays small.
    #[inline(never)]
    fn slide_spring_foot(&mut self, side: Side, slip: SpringSlip, h: f64, supports: &Supports) {
        let body = &self.state.body;
        let r = slip.hip - body.pos;
        let dp = slip.shortfall_n * h;
        let dv_hip =
            dp * body.inv_mass + (self.cache.body_frame.inv_inertia_world * r.cross(dp)).cross(r);
        let v_support = supports.body(slip.slot).velocity_at(slip.foot_pos);
        let held_rate = (body.velocity_at(slip.hip) - v_support + dv_hip).dot(slip.leg_n);
        let surface_normal = self.state.feet[side.index()].surface_normal;
        let slide = Slip::of(
            slip.shortfall_n,
            surface_normal,
            slip.hip,
            slip.leg_n,
            held_rate,
            slip.slot,
        );
        self.slide_slipping_foot(side, &slide, h, supports);
    }
}
