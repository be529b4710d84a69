//! Stage 6, the legs: the rigid legs' constraint impulses (Eq 2 with restitution and the
//! Eq 5 bias, one leg or the exact two-leg LCP) clamped to the Coulomb cone (Eq 3-4), or the
//! spring-damper legs' forces (Eq 1) that [`Character::integrate_body`] applies per sub-step.

use glam::DVec3;

use super::context::record_plank_impulse;
use super::controller::StanceTargets;
use super::running::RUNNING_LEG_FORCE_BODY_WEIGHTS;
use super::shared::{horizontal, Desired, LegGeometry};
use super::state::{FootContact, Gait, Side};
use super::supports::Supports;
use super::{Character, StepContext, StepOutput};
use crate::leg::{leg_length_rate_target, spring_damper_gains, spring_damper_leg_force};
use crate::params::LegModel;
use crate::solver::{
    apply_leg_impulse_to_body, apply_pair_impulse, cap_leg_load, contact_impulse, coulomb_clamp,
    coulomb_grip, inverse_effective_mass_along, solve_leg_pair, Grip,
};

/// What [`Character::solve_legs`] leaves for [`Character::integrate_body`].
#[derive(Clone, Copy)]
pub(super) enum LegSolve {
    /// Rigid legs: their impulses are applied; what each stance leg's impulse did, for
    /// [`Character::record_leg_outcomes`], in the solve's order.
    Impulses([Option<LegOutcome>; 2]),
    /// Spring-damper legs: Eq 1's gains, stiffness `k_s` (N/m) and damping `k_d` (N s/m).
    Springs {
        /// Stiffness, N/m.
        k_s: f64,
        /// Damping, N s/m.
        k_d: f64,
        /// The legs' load limit, as forces (N).
        cap: LegLoadCap,
    },
}

/// What a rigid stance leg's impulse did: its load for the peak force, whether its foot
/// slips, and the slide the solve worked out for it (applied after the solve, so the solve
/// moves no foot).
#[derive(Clone, Copy)]
pub(super) struct LegOutcome {
    /// The stance leg.
    pub side: Side,
    /// The leg's impulse along the leg, capped, N s.
    pub impulse_n_s: f64,
    /// Whether the foot is outside the friction cone this step.
    pub slipping: bool,
    /// How far the slipping foot slides this step, m (world); `None` when it does not move.
    pub slide_m: Option<DVec3>,
}

/// What the stages before the legs put on the stance feet this step.
#[derive(Clone, Copy)]
pub(super) struct FootLoads {
    /// The ankle's impulse per stance foot (stage 5), N s, world.
    pub ankle_n_s: [DVec3; 2],
    /// The push-off impulse the trailing leg delivered (stage 4), N s.
    pub push_off_n_s: f64,
}

/// The legs' load limit of one step (see `Character::leg_load_cap`): an impulse per step
/// (N s) for rigid legs, a force (N) for spring legs.
#[derive(Clone, Copy)]
pub(super) struct LegLoadCap {
    /// The largest load.
    pub limit: f64,
    /// Whether the limit bounds the two legs' sum (steady walking: the body's whole support
    /// yields above it) rather than each leg alone.
    pub shared: bool,
}

impl LegLoadCap {
    /// The two legs' loads under the cap: each at most the limit, and when it is shared,
    /// both scaled down together until their sum is at most the limit.
    #[inline(always)]
    fn apply(self, loads: [f64; 2]) -> [f64; 2] {
        let [a, b] = loads.map(|x| cap_leg_load(x, self.limit));
        let sum = a + b;
        if self.shared && sum > self.limit {
            let scale = self.limit / sum;
            [a * scale, b * scale]
        } else {
            [a, b]
        }
    }
}

/// One stance leg's constraint for the solve (see `Character::leg_constraint`).
#[derive(Clone, Copy)]
struct LegConstraint {
    geo: LegGeometry,
    /// The support body's slot (`None`: the static ground).
    slot: Option<usize>,
    /// Relative normal velocity along the leg, m/s.
    v: f64,
    /// Target normal velocity (Eq 5 bias, restitution), m/s.
    target: f64,
    /// Whether the leg is short enough to carry load.
    active: bool,
    /// Eq 2's denominator `K` of this leg alone (1/kg): the body's and its support's.
    k: f64,
    /// The body's angular velocity change per unit impulse along the leg at the hip,
    /// `I^-1 (r x n)`, rad/s per N s (world).
    body_ang_per_impulse: DVec3,
}

impl Character {
    /// Stage 6: the legs. Rigid legs: the impulses of [`Self::solve_impulse_legs`] are
    /// applied to the body and its supports now. Spring-damper legs: their gains, for
    /// [`Self::integrate_body`] to apply Eq 1's forces at each sub-step.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(super) fn solve_legs(
        &mut self,
        ctx: &StepContext,
        stance: ([Side; 2], usize),
        loads: FootLoads,
        targets: StanceTargets,
        v_cmd: Desired,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> LegSolve {
        let FootLoads {
            ankle_n_s: ankle,
            push_off_n_s,
        } = loads;
        match self.params.leg_model {
            LegModel::Impulse {
                restitution,
                knee_bias_rate_per_s,
            } => {
                let weight_n_s = self.params.mass_kg * ctx.g * ctx.dt_s;
                let cap = self.leg_load_cap(ctx, stance, targets, v_cmd, weight_n_s, push_off_n_s);
                let outcomes = self.solve_impulse_legs(
                    ctx,
                    stance,
                    targets.running_stance,
                    restitution,
                    knee_bias_rate_per_s,
                    ankle,
                    cap,
                    supports,
                    out,
                );
                LegSolve::Impulses(outcomes)
            }
            LegModel::SpringDamper {
                frequency_hz,
                damping_ratio,
            } => {
                // The ankle's share is already in the body's velocity; the spring feet test
                // the cone with the leg force alone.
                // A running stance: the spring of the planned contact time.
                let (k_s, k_d) = targets.running_spring_gains.unwrap_or_else(|| {
                    spring_damper_gains(self.params.mass_kg, frequency_hz, damping_ratio)
                });
                // As forces: the weight in N, the push-off's impulse spread over the step.
                let weight_n = self.params.mass_kg * ctx.g;
                let cap = self.leg_load_cap(
                    ctx,
                    stance,
                    targets,
                    v_cmd,
                    weight_n,
                    push_off_n_s / ctx.dt_s,
                );
                LegSolve::Springs { k_s, k_d, cap }
            }
        }
    }

    /// The rigid legs: leg constraints of Eq 2 with restitution and the Eq 5 bias,
    /// solved together (exact two-contact LCP), then the Coulomb cone at each foot (Eq 3-4).
    #[allow(clippy::too_many_arguments)]
    fn solve_impulse_legs(
        &mut self,
        ctx: &StepContext,
        (sides, n): ([Side; 2], usize),
        running_stance: bool,
        restitution: f64,
        knee_bias_rate_per_s: f64,
        ankle: [DVec3; 2],
        cap: LegLoadCap,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> [Option<LegOutcome>; 2] {
        if n == 1 {
            // One stance leg (most of walking), in registers rather than the pair's arrays.
            let mut leg =
                self.leg_constraint(ctx, sides[0], restitution, knee_bias_rate_per_s, supports);
            if running_stance {
                // A running stance: the virtual spring's rate in place of Eq 5 and restitution.
                leg.target = self.running_leg_rate_target(ctx, leg.geo.length);
            }
            // Eq 2 for one leg: lambda = (target - v) / K, by the reciprocal of K, which is
            // ready before target - v.
            let inv_k = 1.0 / leg.k;
            let lambda = if leg.active {
                contact_impulse(leg.v, leg.target, inv_k)
            } else {
                0.0
            };
            let share = ankle[sides[0].index()];
            let lambda = cap_leg_load(lambda, cap.limit);
            let outcome = self.apply_leg_impulse(ctx, sides[0], &leg, lambda, share, supports, out);
            return [Some(outcome), None];
        }
        if n == 0 {
            return [None, None];
        }
        let legs = [0, 1].map(|i| {
            self.leg_constraint(ctx, sides[i], restitution, knee_bias_rate_per_s, supports)
        });
        let feet = sides.map(|side| self.state.feet[side.index()].pos_world);
        // Eq 2 denominators, and the coupling of the two legs through the body (and through a
        // plank both stand on).
        let k = [
            [
                legs[0].k,
                self.leg_coupling([&legs[0], &legs[1]], [feet[0], feet[1]], supports),
            ],
            [
                self.leg_coupling([&legs[1], &legs[0]], [feet[1], feet[0]], supports),
                legs[1].k,
            ],
        ];
        let v = legs.map(|l| l.v);
        let target = legs.map(|l| l.target);
        let lambda = cap.apply(solve_leg_pair(
            k,
            v,
            target,
            [legs[0].active, legs[1].active],
        ));
        [0, 1].map(|i| {
            let share = ankle[sides[i].index()];
            Some(self.apply_leg_impulse(ctx, sides[i], &legs[i], lambda[i], share, supports, out))
        })
    }

    /// Eq 2's denominator of one leg (1/kg): the body's, plus the plank's when the foot at
    /// `foot_pos` stands on one (the static ground adds nothing); and the body's angular
    /// velocity change per unit leg impulse, `I^-1 (r x n)` (rad/s per N s, world). Both from
    /// the unnormalized leg `d`, so they do not wait on its normalization.
    #[inline(always)]
    fn leg_denominator(
        &self,
        geo: &LegGeometry,
        slot: Option<usize>,
        foot_pos: DVec3,
        supports: &Supports,
    ) -> (f64, DVec3) {
        let body = &self.state.body;
        let (mut k, body_ang_along_d) = inverse_effective_mass_along(
            body.inv_mass,
            &self.cache.body_frame.inv_inertia_world,
            geo.hip - body.pos,
            geo.d,
            geo.inv_length_sq,
        );
        if slot.is_some() {
            let b2 = supports.body(slot);
            k += inverse_effective_mass_along(
                b2.inv_mass,
                &b2.inv_inertia_world(),
                foot_pos - b2.pos,
                geo.d,
                geo.inv_length_sq,
            )
            .0;
        }
        (k, body_ang_along_d * geo.inv_length)
    }

    /// Eq 2's coupling `K_ij` (1/kg): the normal velocity change of leg `i` per unit impulse
    /// of leg `j`, through the body, and through their plank when both stand on the same one.
    /// `legs` and `feet` are `[i, j]`.
    fn leg_coupling(
        &self,
        [li, lj]: [&LegConstraint; 2],
        [fi, fj]: [DVec3; 2],
        supports: &Supports,
    ) -> f64 {
        let body = &self.state.body;
        let (gi, gj) = (li.geo, lj.geo);
        let (r1i, r1j) = (gi.hip - body.pos, gj.hip - body.pos);
        let inv_i1 = self.cache.body_frame.inv_inertia_world;
        let mut kij =
            gi.n.dot(gj.n * body.inv_mass + (inv_i1 * r1j.cross(gj.n)).cross(r1i));
        if li.slot.is_some() && li.slot == lj.slot {
            let b2 = supports.body(li.slot);
            let inv_i2 = b2.inv_inertia_world();
            kij += gi
                .n
                .dot(gj.n * b2.inv_mass + (inv_i2 * (fj - b2.pos).cross(gj.n)).cross(fi - b2.pos));
        }
        kij
    }

    /// The legs' load limit this step, in the unit of `weight` (the body's weight as an
    /// impulse per step, N s, for rigid legs; as a force, N, for spring legs), never above
    /// `max_leg_force_body_weights` per leg:
    /// - running: each leg at most [`RUNNING_LEG_FORCE_BODY_WEIGHTS`];
    /// - standing quietly (no command, both feet down, the body slower than
    ///   [`Gait::STANDING_SPEED_MPS`]): each leg alone up to the parameter, the paper's legs;
    /// - where the step does not land softly ([`Self::soft_landing`]: on and near stairs,
    ///   whose pace of one tread per swing the hard landings' losses hold; on slopes, hills
    ///   and planks, where the soft landing fell more often under random commands): the
    ///   former landing, the shared cap below only in steady walking (the body within the
    ///   urgent speed error of the command) on a level step, each leg up to the parameter
    ///   otherwise;
    /// - for `BRACE_S` (loads.rs) after a shove (`CharacterState::brace_left_s`): each
    ///   leg up to the parameter, hard recovery steps;
    /// - otherwise, one rule whatever the command does (starts, stops, turns, speed changes,
    ///   recovery from small pushes): both legs together at most
    ///   [`walking_load_body_weights`] of the commanded speed, less the push-off `push_off`
    ///   (same unit) the trailing leg delivered this step. Above it the knees yield (the legs
    ///   shorten, and Eq 5's bias straightens them again): a soft landing rather than a
    ///   one-step collision.
    fn leg_load_cap(
        &self,
        ctx: &StepContext,
        (sides, n): ([Side; 2], usize),
        targets: StanceTargets,
        v_cmd: Desired,
        weight: f64,
        push_off: f64,
    ) -> LegLoadCap {
        let cap = self.params.max_leg_force_body_weights * weight;
        let each_leg = |limit: f64| LegLoadCap {
            limit,
            shared: false,
        };
        if targets.running_stance {
            return each_leg(cap.min(RUNNING_LEG_FORCE_BODY_WEIGHTS * weight));
        }
        let body_speed_sq = horizontal(self.state.body.vel).length_squared();
        let quiet = !Gait::is_moving(v_cmd.speed)
            && n == 2
            && body_speed_sq <= Gait::STANDING_SPEED_MPS * Gait::STANDING_SPEED_MPS;
        if quiet {
            return each_leg(cap);
        }
        let l = self.params.leg_rest_length_m;
        let froude = v_cmd.speed * v_cmd.speed / (ctx.g * l);
        let shared = |body_weights: f64| LegLoadCap {
            limit: cap.min((body_weights * weight - push_off).max(0.0)),
            shared: true,
        };
        if !self.soft_landing() {
            let off = horizontal(self.state.body.vel) - v_cmd.vel;
            let urgent = self.urgent_speed_error_now(ctx, sides[0], v_cmd);
            let steady = Gait::is_moving(v_cmd.speed)
                && off.length_squared() < urgent * urgent
                && sides[..n].iter().all(|&side| self.on_a_level_step(side));
            return if steady {
                shared(walking_load_body_weights(froude))
            } else {
                each_leg(cap)
            };
        }
        if self.state.brace_left_s > 0.0 {
            return each_leg(cap);
        }
        shared(walking_load_body_weights(froude))
    }

    /// One stance leg's constraint before the solve: its geometry, its support, the
    /// relative normal velocity (m/s, along the leg, positive lengthening) and the target
    /// velocity of Eq 5's bias and restitution.
    #[inline]
    fn leg_constraint(
        &self,
        ctx: &StepContext,
        side: Side,
        restitution: f64,
        knee_bias_rate_per_s: f64,
        supports: &mut Supports,
    ) -> LegConstraint {
        let l_rest = self.params.leg_rest_length_m;
        let body = &self.state.body;
        let geo = self.leg_geometry(side);
        let foot = self.state.feet[side.index()].contact_view();
        let slot = supports.slot(foot.support, ctx);
        // The ground (no slot) does not move.
        let v_support = match slot {
            Some(_) => supports.body(slot).velocity_at(foot.pos_world),
            None => DVec3::ZERO,
        };
        // Along the leg: (v . d) / |d|, which waits on the reciprocal only at the end.
        let v = (body.velocity_at(geo.hip) - v_support).dot(geo.d) * geo.inv_length;
        // Eq 5 bias toward the target length (rest, or shorter to yield down a step).
        let l_target = foot.leg_target_length_m;
        let mut t = leg_length_rate_target(l_target, geo.length, knee_bias_rate_per_s);
        // Restitution acts on impacts only (like Box2D's restitution threshold), so a
        // resting or yielding leg is not pushed back up.
        if restitution > 0.0 && v < -RESTITUTION_THRESHOLD_MPS {
            t = t.max(-restitution * v);
        }
        let (k, body_ang_per_impulse) = self.leg_denominator(&geo, slot, foot.pos_world, supports);
        LegConstraint {
            geo,
            slot,
            v,
            target: t,
            // A trailing leg in double support carries load up to its heel's rise.
            active: geo.length <= l_rest.max(l_target) * 1.001,
            k,
            body_ang_per_impulse,
        }
    }

    /// Applies a stance leg's impulse `lam` (N s, along the leg, capped) with the ankle's
    /// share `ankle` (N s, world), clamped to the friction cone (Eq 3-4), to the body and its
    /// support; for a clamped foot, the slide that keeps the leg's length rate at its target
    /// (returned with the leg's load, not applied: [`Self::record_leg_outcomes`]).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn apply_leg_impulse(
        &mut self,
        ctx: &StepContext,
        side: Side,
        leg: &LegConstraint,
        lam: f64,
        ankle: DVec3,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> LegOutcome {
        let (geo, slot) = (leg.geo, leg.slot);
        let foot = self.state.feet[side.index()].contact_view();
        // The whole impulse the ground must give this foot: leg plus ankle share.
        let wanted = geo.n * lam + ankle;
        // A leg that carries nothing (too long to bear load, or pulling away) loads no foot:
        // the ankle's share has no normal force to act through, so the ground gives nothing
        // (on a tilted surface the share alone pressed the foot into it and, outside the
        // cone, slid the foot as fast as the slide law allows while the body fell).
        let (given, grip) = if lam <= 0.0 {
            (DVec3::ZERO, Grip::Lifted)
        } else {
            coulomb_grip(
                wanted,
                foot.surface_normal,
                self.params.friction_coefficient,
            )
        };
        let slip = grip == Grip::Slipping;
        // The ground gives the whole impulse asked of it only to a held foot; otherwise (a
        // foot that slides, or one not pressing, which takes back the ankle's share) the
        // body gets what the ground gives.
        let leg_part = if grip != Grip::Held {
            // Eq 3 between the body at the hip and the support at the foot.
            let leg_part = given - ankle;
            apply_pair_impulse(
                &mut self.state.body,
                &self.cache.body_frame,
                geo.hip,
                slot.map(|s| supports.body_mut(s)),
                foot.pos_world,
                leg_part,
            );
            leg_part
        } else {
            // Held: the leg's part is n lambda itself. Eq 3 on the body in the constraint's
            // own terms (ready from the solve), on the support as it is.
            apply_leg_impulse_to_body(&mut self.state.body, geo.n, lam, leg.body_ang_per_impulse);
            let leg_part = geo.n * lam;
            if let Some(s) = slot {
                supports
                    .body_mut(s)
                    .apply_impulse_at(-leg_part, foot.pos_world);
            }
            leg_part
        };
        if let Some(s) = slot {
            record_plank_impulse(out, supports.ids[s], -leg_part, foot.pos_world, DVec3::ZERO);
        }
        self.state.feet[side.index()].impulse_n_s = given;
        let mut slide_m = None;
        if slip {
            // The foot slides in the direction the leg pushes it, at the rate that keeps
            // the leg's length rate at its target.
            let p_n = wanted.dot(foot.surface_normal);
            let p_t = wanted - foot.surface_normal * p_n;
            let s_dir = -p_t.normalize_or_zero();
            let b2 = supports.body(slot);
            let rate = (self.state.body.velocity_at(geo.hip) - b2.velocity_at(foot.pos_world))
                .dot(geo.n)
                - leg.target;
            let denom = s_dir.dot(geo.n);
            if rate < 0.0 && denom < -1e-6 {
                let sigma = (rate / denom).min(5.0);
                slide_m = Some(s_dir * (sigma * ctx.dt_s));
            }
        }
        LegOutcome {
            side,
            impulse_n_s: lam,
            slipping: slip,
            slide_m,
        }
    }

    /// Eq 1 force per stance foot (N, world, along the leg, on the body), after the cone.
    pub(super) fn spring_forces(
        &mut self,
        ctx: &StepContext,
        k_s: f64,
        k_d: f64,
        cap: LegLoadCap,
        supports: &mut Supports,
    ) -> [(DVec3, bool); 2] {
        let mut f = [(DVec3::ZERO, false); 2];
        let mut legs = [None; 2];
        let mut load = [0.0; 2];
        for side in Side::BOTH {
            let foot = self.state.feet[side.index()].contact_view();
            if foot.contact != FootContact::Stance {
                continue;
            }
            let g = self.leg_geometry(side);
            let slot = supports.slot(foot.support, ctx);
            let b2 = supports.body(slot);
            let v_rel =
                (self.state.body.velocity_at(g.hip) - b2.velocity_at(foot.pos_world)).dot(g.n);
            let yield_m = self.state.feet[side.index()].knee_yield_m;
            let target = foot.leg_target_length_m - yield_m;
            load[side.index()] = spring_damper_leg_force(g.length, target, v_rel, k_s, k_d);
            legs[side.index()] = Some((g.n, foot.surface_normal, g.length, v_rel));
        }
        let capped = cap.apply(load);
        for side in Side::BOTH {
            if let Some((n, surface_normal, length, v_rel)) = legs[side.index()] {
                // Under the shared walking cap the knee yields: the spring's target drops
                // to where it gives the capped load, so the compression past the cap is not
                // stored to be returned as a bounce.
                if cap.shared && capped[side.index()] < load[side.index()] {
                    let f = &mut self.state.feet[side.index()];
                    let target = length + (capped[side.index()] + k_d * v_rel) / k_s;
                    f.knee_yield_m = f.knee_yield_m.max(f.leg_target_length_m - target);
                }
                f[side.index()] = coulomb_clamp(
                    n * capped[side.index()],
                    surface_normal,
                    self.params.friction_coefficient,
                );
            }
        }
        f
    }

    /// One velocity-Verlet kick of `h` seconds: gravity and the stance feet's Eq 1 forces
    /// `forces` (N, after the cone; with whether the foot slips) on the body and supports,
    /// the impulses added to `total`; a slipping foot slides with the hip.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn kick(
        &mut self,
        ctx: &StepContext,
        forces: &[(DVec3, bool); 2],
        h: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
        total: &mut [DVec3; 2],
    ) {
        self.state.body.vel.y -= ctx.g * h;
        for side in Side::BOTH {
            let (force, slip) = forces[side.index()];
            if force == DVec3::ZERO {
                continue;
            }
            let hip = self.hip(side);
            let foot = self.state.feet[side.index()].contact_view();
            let j = force * h;
            // Eq 3 between the body at the hip and the support at the foot.
            let slot = supports.slot(foot.support, ctx);
            apply_pair_impulse(
                &mut self.state.body,
                &self.cache.body_frame,
                hip,
                slot.map(|s| supports.body_mut(s)),
                foot.pos_world,
                j,
            );
            total[side.index()] += j;
            if let Some(s) = slot {
                record_plank_impulse(out, supports.ids[s], -j, foot.pos_world, DVec3::ZERO);
            }
            self.note_slip(side, slip);
            let f = &mut self.state.feet[side.index()];
            if slip {
                // A slipping spring foot slides with the hip's tangential velocity.
                let v_hip = self.state.body.velocity_at(hip);
                let n = f.surface_normal;
                let v_t = v_hip - n * v_hip.dot(n);
                let delta = v_t * h;
                f.pos_world += delta;
                f.slip_distance_m += delta.length();
            }
        }
    }
}

/// Approach speed along the leg above which restitution applies, m/s.
const RESTITUTION_THRESHOLD_MPS: f64 = 0.2;

/// The force above which a walking rigid leg yields, in body weights (people walk at
/// 1.1-1.5): with gravity, the CoM's velocity then changes by at most 1.2 g dt in a step.
const WALKING_LEG_FORCE_BODY_WEIGHTS: f64 = 2.2;

/// The walking load cap for a command at Froude number `froude` (`v^2 / (g l)`), in body
/// weights: [`WALKING_LEG_FORCE_BODY_WEIGHTS`] up to Froude 0.3 (1.7 m/s for a 1 m leg, past the
/// fastest walk of the human-gait table), rising linearly to the running cap at the walk-run
/// transition (a brisker walk's touchdown has more vertical speed to turn, v sin of half the
/// legs' angle, and a stiff-legged walker sinks into its knees under the lower cap).
fn walking_load_body_weights(froude: f64) -> f64 {
    let brisk = ((froude - BRISK_WALK_FROUDE) / (Gait::WALK_TO_RUN_FROUDE - BRISK_WALK_FROUDE))
        .clamp(0.0, 1.0);
    WALKING_LEG_FORCE_BODY_WEIGHTS
        + brisk * (RUNNING_LEG_FORCE_BODY_WEIGHTS - WALKING_LEG_FORCE_BODY_WEIGHTS)
}

/// The Froude number up to which the walking cap is [`WALKING_LEG_FORCE_BODY_WEIGHTS`].
const BRISK_WALK_FROUDE: f64 = 0.3;
