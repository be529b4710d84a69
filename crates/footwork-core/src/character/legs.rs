//! Stage 6, the legs: the rigid legs' constraint impulses (Eq 2 with restitution and the
//! Eq 5 bias, one leg or the exact two-leg LCP) clamped to the Coulomb cone (Eq 3-4), or the
//! spring-damper legs' forces (Eq 1) that [`Character::integrate_body`] applies per sub-step.

use glam::DVec3;

use super::context::record_plank_impulse;
use super::controller::StanceTargets;
use super::gait::STRAIGHT_LEG_LANDING_SHARE;
use super::model::SpringLeg;
use super::running::RUNNING_LEG_FORCE_BODY_WEIGHTS;
use super::shared::{horizontal, Desired, LegGeometry, LEVEL_NORMAL_Y};
use super::state::{FootContact, Gait, Side, SupportBody};
use super::supports::Supports;
use super::{Character, StepContext, StepOutput};
use crate::leg::{leg_length_rate_target, spring_damper_gains, spring_damper_leg_force};
use crate::params::LegModel;
use crate::solver::{
    cap_leg_load, cone_share, contact_impulse, coulomb_clamp, coulomb_grip,
    impulse_velocity_change, inverse_effective_mass_along, leg_impulse_velocity_change,
    solve_leg_pair, Grip,
};

/// What [`Character::solve_legs`] leaves for [`Character::integrate_body`].
#[derive(Clone, Copy)]
// A value on the stack from the solve to the integrator, never stored: the spring variant's
// unused space costs nothing.
#[allow(clippy::large_enum_variant)]
pub(super) enum LegSolve {
    /// Rigid legs: what each stance leg's impulse does (the body's velocity change, for
    /// [`Character::apply_leg_impulses`]; its books, for
    /// [`Character::record_leg_outcomes`]), in the solve's order.
    Impulses([Option<LegOutcome>; 2]),
    /// Spring-damper legs: Eq 1's gains.
    Springs {
        /// The gains, stiffness `k_s` (N/m) and damping `k_d` (N s/m).
        gains: SpringLeg,
        /// The legs' load limit, as forces (N).
        cap: LegLoadCap,
    },
}

/// What a rigid stance leg's impulse did: the body's velocity change it asks of the
/// integrator, its load for the peak force, whether its foot slips, and what drives a
/// slipping foot's slide (the solve moves no foot and writes no velocity).
#[derive(Clone, Copy)]
pub(super) struct LegOutcome {
    /// The stance leg.
    pub side: Side,
    /// The leg's impulse along the leg, capped, N s.
    pub impulse_n_s: f64,
    /// The impulse the ground gives the foot (leg and ankle, after the cone), N s, world.
    pub given_n_s: DVec3,
    /// The body's linear velocity change, m/s, world.
    pub body_dv_mps: DVec3,
    /// The body's angular velocity change, rad/s, world.
    pub body_dw_rps: DVec3,
    /// Whether the foot is outside the friction cone this step.
    pub slipping: bool,
    /// For a slipping foot, what its slide follows (see [`Slip`]).
    pub slip: Option<Slip>,
}

/// What a slipping foot's slide follows, for either leg model (the one slip law,
/// `Character::slide_slipping_foot`): the foot slides along its surface in the direction the
/// leg pushes it, at the rate that holds the leg's length rate at `target_mps`.
#[derive(Clone, Copy)]
pub(super) struct Slip {
    /// The unit direction the foot is pushed along the surface, world.
    pub dir: DVec3,
    /// The hip, m, world.
    pub hip: DVec3,
    /// The unit leg, foot to hip, world.
    pub leg_n: DVec3,
    /// The leg's length rate the slide holds, m/s: the rate a held foot would have left
    /// it after the leg's impulse: a rigid leg's constraint target (Eq 2 with Eq 5's bias),
    /// a spring leg's rate after its sub-step's kick plus what the cone's shortfall took off
    /// it (`Character::kick_leg`).
    pub target_mps: f64,
    /// The support body's slot (`None`: the static ground).
    pub slot: Option<usize>,
}

impl Slip {
    /// The slip of a foot at whose sole the ground is asked for `wanted` (N s or N, world)
    /// against a surface of unit normal `surface_normal`.
    #[inline(always)]
    pub fn of(
        wanted: DVec3,
        surface_normal: DVec3,
        hip: DVec3,
        leg_n: DVec3,
        target_mps: f64,
        slot: Option<usize>,
    ) -> Self {
        let p_t = wanted - surface_normal * wanted.dot(surface_normal);
        Self {
            dir: -p_t.normalize_or_zero(),
            hip,
            leg_n,
            target_mps,
            slot,
        }
    }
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
    pub(super) fn apply(self, loads: [f64; 2]) -> [f64; 2] {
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
                let weight_n_s = self.model.weight_n * ctx.dt_s;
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
                let gains = match (targets.running_spring_gains, self.model.spring) {
                    (Some((k_s, k_d)), _) => SpringLeg::of(k_s, k_d, self.state.body.inv_mass),
                    (None, Some(walking)) => walking,
                    // The model of spring legs has their gains; this is its rule.
                    (None, None) => {
                        let (k_s, k_d) =
                            spring_damper_gains(self.params.mass_kg, frequency_hz, damping_ratio);
                        SpringLeg::of(k_s, k_d, self.state.body.inv_mass)
                    }
                };
                // As forces: the weight in N, the push-off's impulse spread over the step.
                let cap = self.leg_load_cap(
                    ctx,
                    stance,
                    targets,
                    v_cmd,
                    self.model.weight_n,
                    push_off_n_s / ctx.dt_s,
                );
                LegSolve::Springs { gains, cap }
            }
        }
    }

    /// The rigid legs: leg constraints of Eq 2 with restitution and the Eq 5 bias,
    /// solved together (exact two-contact LCP), then the Coulomb cone at each foot (Eq 3-4).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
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
            let outcome = self.leg_impulse(sides[0], &leg, lambda, share, supports, out);
            return [Some(outcome), None];
        }
        if n == 0 {
            return [None, None];
        }
        // Each leg as its own straight-line code (an array map is a loop the compiler keeps,
        // copying each leg's constraint through memory).
        let legs = [
            self.leg_constraint(ctx, sides[0], restitution, knee_bias_rate_per_s, supports),
            self.leg_constraint(ctx, sides[1], restitution, knee_bias_rate_per_s, supports),
        ];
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
        let first = self.leg_impulse(
            sides[0],
            &legs[0],
            lambda[0],
            ankle[sides[0].index()],
            supports,
            out,
        );
        let second = self.leg_impulse(
            sides[1],
            &legs[1],
            lambda[1],
            ankle[sides[1].index()],
            supports,
            out,
        );
        [Some(first), Some(second)]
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
    /// - with a stance foot on a plank (a moving support: the bridge's fall tests keep their
    ///   recoveries): the former landing, the shared cap below only in steady walking (the
    ///   body within the urgent speed error of the command) on a level step, each leg up to
    ///   the parameter otherwise;
    /// - for `BRACE_S` (loads.rs) after a shove (`CharacterState::brace_left_s`): each
    ///   leg up to the parameter, hard recovery steps;
    /// - off a level step away from stairs, a body faster than the command by more than the
    ///   urgent speed error (running away downhill): each leg up to the parameter, whose hard
    ///   landings brake it (near stairs the stance feet's descent brake does);
    /// - otherwise, on any static ground (level, slopes, hills), one rule whatever the
    ///   command does (starts, stops, turns, speed changes, recovery from small pushes; on
    ///   stairs with the stance feet's descent brake, `Character::stance_controls_on`): both
    ///   legs together at most
    ///   [`walking_load_body_weights`] of the commanded speed, less the push-off `push_off`
    ///   (same unit) the trailing leg delivered this step. Above it the knees yield (the legs
    ///   shorten, and Eq 5's bias straightens them again): a soft landing rather than a
    ///   one-step collision.
    #[inline(always)]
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
        // The shared cap's walking speed: up to the fastest walks of issue 24's transitions
        // the governed command's (a start's integral action winds up to 0.3 m/s over it,
        // which took a 1.8 m/s start's cap to a 2.1 m/s walk's, 3.2 body weights), faster the
        // command with its integral action (a walk handed over from a run, slower than the
        // command, needs the cap of the speed it is pushed to: with the governed speed's the
        // impulse legs' first walking steps after tests/human_gait.rs's ramp slipped).
        let governed = self.cache.timing.desired_speed_mps;
        let fastest_sq = Gait::FASTEST_WALK_FROUDE * self.model.gravity_times_leg_m2ps2;
        let speed = if governed * governed <= fastest_sq {
            governed
        } else {
            v_cmd.speed
        };
        let shared = || LegLoadCap {
            limit: cap.min(
                (walking_load_body_weights(speed * speed / self.model.gravity_times_leg_m2ps2)
                    * weight
                    - push_off)
                    .max(0.0),
            ),
            shared: true,
        };
        let on_a_plank = sides[..n]
            .iter()
            .any(|&side| self.state.feet[side.index()].support != SupportBody::Ground);
        if on_a_plank {
            // The urgent speed error (a pendulum prediction) only once the cheaper tests
            // pass.
            let steady = Gait::is_moving(v_cmd.speed)
                && sides[..n].iter().all(|&side| self.on_a_level_step(side))
                && {
                    let off = horizontal(self.state.body.vel) - v_cmd.vel;
                    let urgent = self.urgent_speed_error_now(ctx, sides[0], v_cmd);
                    off.length_squared() < urgent * urgent
                };
            return if steady { shared() } else { each_leg(cap) };
        }
        if self.state.brace_left_s > 0.0 {
            return each_leg(cap);
        }
        // Off a level step, a body running away past the command by more than the urgent
        // speed error lands hard again: the hard landings' losses brake it. (On and near
        // stairs the stance feet's descent brake does that.)
        if Gait::is_moving(v_cmd.speed)
            && body_speed_sq > v_cmd.speed * v_cmd.speed
            && !self.cache.timing.near_stairs
            && !sides[..n].iter().all(|&side| self.on_a_level_step(side))
        {
            let over = body_speed_sq.sqrt() - v_cmd.speed;
            if over > self.urgent_speed_error_now(ctx, sides[0], v_cmd) {
                return each_leg(cap);
            }
        }
        shared()
    }

    /// One stance leg's constraint before the solve: its geometry, its support, the
    /// relative normal velocity (m/s, along the leg, positive lengthening) and the target
    /// velocity of Eq 5's bias and restitution.
    #[inline(always)]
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
        // A knee yielding to a target shorter than rest (down a step) speeds its shortening
        // up by at most MAX_YIELD_ACCELERATION_MPS2 over the rate the step started with (`v`
        // already holds this step's gravity), so the leg keeps carrying most of the weight
        // while it bends instead of letting the body drop in free fall until the bias's rate
        // is reached.
        if l_target < l_rest {
            let v_start = (v + ctx.g * ctx.dt_s * geo.n.y).min(0.0);
            t = t.max(v_start - MAX_YIELD_ACCELERATION_MPS2 * ctx.dt_s);
        }
        // Restitution acts on impacts only (like Box2D's restitution threshold), so a
        // resting or yielding leg is not pushed back up.
        if restitution > 0.0 && v < -RESTITUTION_THRESHOLD_MPS {
            t = t.max(-restitution * v);
        }
        // Late in a walking single support the stance leg lengthens (its heel rises) so the
        // hip comes down no faster than it closes on the height at which the swing leg
        // lands straight.
        // A leg whose heel has risen carries up to that reach, also once the rise has ended
        // (a stop, a push, a change of speed): it comes back to its rest length at Eq 5's
        // bias rate as the body comes down, rather than leaving the body to fall.
        let mut reach = l_rest.max(l_target);
        if self.heel_may_stay_risen(side) {
            reach = self.heel_rise_reach_m();
            if let Some(rate) = self.heel_rise_rate(ctx, side, &geo, v) {
                t = t.max(rate);
            }
        }
        let (k, body_ang_per_impulse) = self.leg_denominator(&geo, slot, foot.pos_world, supports);
        LegConstraint {
            geo,
            slot,
            v,
            target: t,
            // A trailing leg in double support carries load up to its heel's rise.
            active: geo.length <= reach * 1.001,
            k,
            body_ang_per_impulse,
        }
    }

    /// Whether a walking single support's stance leg on `side`, on a step whose heel may
    /// stay risen ([`Self::heel_may_stay_risen`]), may lengthen by the heel's rise
    /// ([`Self::heel_rise_rate`]): a steady walk (`Character::walk_is_steady`: the governed
    /// speed at its target, the body near the commanded velocity, steps that land on a
    /// straight leg), the other foot in a full swing toward level ground. The Froude bound,
    /// [`HEEL_RISE_MAX_FROUDE`], is [`Self::heel_may_stay_risen`]'s, under which alone this
    /// is asked.
    #[inline(always)]
    fn heel_may_rise(&self, ctx: &StepContext, side: Side) -> bool {
        let speed = self.cache.timing.desired_speed_mps;
        let vel = horizontal(self.state.desired_velocity_mps);
        let v_cmd = Desired {
            vel,
            dir: vel.normalize_or_zero(),
            speed,
        };
        let swing = &self.state.feet[side.other().index()];
        self.walk_is_steady(ctx, v_cmd)
            && !self.swing_cut_short(side.other())
            && ctx
                .surface
                .at(swing.swing_target.x, swing.swing_target.z)
                .normal
                .y
                > LEVEL_NORMAL_Y
    }

    /// Whether a stance leg on `side` may be longer than its rest length by the heel's rise,
    /// up to [`Self::heel_rise_reach_m`], carrying load (the solve) and keeping its foot
    /// down (stage 9): a walking single support (not running, the other foot in its swing,
    /// not bracing after a shove) on a level step of the static ground, the stance leg's
    /// target its rest length, the governed speed no faster than the heel's rise allows
    /// ([`HEEL_RISE_MAX_FROUDE`]). Whether the heel rises is [`Self::heel_may_rise`]'s; once
    /// it has risen the leg keeps this reach whatever the command does (a stop, a slower
    /// speed, a small push), coming back to its rest length as the body comes down rather
    /// than lifting its foot with no other foot down. A faster walk's stance leg, whose heel
    /// does not rise, is lifted at its rest length as before: let past it, a 2 m/s walk's
    /// body vaulted to 1.03 of the leg, both feet off the ground, and sank through the next
    /// stance (tests/command_soak.rs, seed 532).
    #[inline(always)]
    pub(super) fn heel_may_stay_risen(&self, side: Side) -> bool {
        let foot = &self.state.feet[side.index()];
        self.state.feet[side.other().index()].contact == FootContact::Swing
            && !self.running()
            && self.state.brace_left_s <= 0.0
            && foot.leg_target_length_m >= self.params.leg_rest_length_m
            && self.cache.timing.desired_speed_mps * self.cache.timing.desired_speed_mps
                <= HEEL_RISE_MAX_FROUDE * self.model.gravity_times_leg_m2ps2
            && self.on_a_level_step(side)
    }

    /// The longest a walking single support's stance leg gets by its heel's rise, m:
    /// [`HEEL_RISE_MAX_SHARE`] of the rest length, at most the toe's reach.
    #[inline(always)]
    pub(super) fn heel_rise_reach_m(&self) -> f64 {
        (self.params.leg_rest_length_m * HEEL_RISE_MAX_SHARE).min(self.toe_reach_m())
    }

    /// The hip's vertical velocity the heel's rise holds the stance leg on `side` (geometry
    /// `geo`) to, and the hip's vertical velocity now (m/s, both): the hip, over the swing
    /// leg's foothold, comes down no faster than [`HEEL_RISE_BRAKE_RATE`] `sqrt(g / l)` times
    /// its height over the landing height, the height at which the swing leg of rest length
    /// reaches its foothold at the landing (the foothold's horizontal distance from the swing
    /// hip less the travel until then) less [`HEEL_RISE_LANDING_MARGIN`]. `None` where the
    /// heel may not rise ([`Self::heel_may_rise`]), the hip is below that height, or it
    /// comes down slower than that already.
    #[inline(always)]
    fn heel_rise_brake(
        &self,
        ctx: &StepContext,
        side: Side,
        geo: &LegGeometry,
    ) -> Option<(f64, f64)> {
        if geo.n.y <= 0.1 {
            return None;
        }
        let l = self.params.leg_rest_length_m;
        let swing = &self.state.feet[side.other().index()];
        let hip = self.hip(side.other());
        let landing_s = STRAIGHT_LEG_LANDING_SHARE * swing.swing_duration_s;
        let left_s = (landing_s - swing.swing_time_s).max(0.0);
        let ahead = horizontal(swing.swing_target - hip)
            - horizontal(self.state.desired_velocity_mps) * left_s;
        let reach_sq = l * l - ahead.length_squared();
        let land_y = swing.swing_target.y + reach_sq.max(0.0).sqrt() - HEEL_RISE_LANDING_MARGIN * l;
        let above_m = hip.y - land_y;
        if above_m <= 0.0 {
            return None;
        }
        let vy_min = -HEEL_RISE_BRAKE_RATE / self.model.natural_time_s * above_m;
        let vy = self.state.body.velocity_at(geo.hip).y;
        // The heel's own tests last: they sample the surface.
        (vy < vy_min && self.heel_may_rise(ctx, side)).then_some((vy_min, vy))
    }

    /// The length rate (m/s) the rigid stance leg on `side` (geometry `geo`, length rate
    /// now `v`) needs for the heel's rise ([`Self::heel_rise_brake`]), at most what takes the
    /// leg to [`Self::heel_rise_reach_m`] in a step.
    #[inline(always)]
    fn heel_rise_rate(
        &self,
        ctx: &StepContext,
        side: Side,
        geo: &LegGeometry,
        v: f64,
    ) -> Option<f64> {
        let (vy_min, vy) = self.heel_rise_brake(ctx, side, geo)?;
        let needed = v + (vy_min - vy) / geo.n.y;
        Some(needed.min((self.heel_rise_reach_m() - geo.length) / ctx.dt_s))
    }

    /// The least force (N) of the spring stance leg on `side` (geometry `geo`) under the
    /// heel's rise ([`Self::heel_rise_brake`]): what carries the weight along the leg and
    /// takes the hip's vertical velocity to the brake's over [`HEEL_RISE_SPRING_TIME_S`];
    /// zero where the heel does not rise or the leg is at [`Self::heel_rise_reach_m`].
    #[inline(always)]
    fn heel_rise_spring_force(&self, ctx: &StepContext, side: Side, geo: &LegGeometry) -> f64 {
        if !self.heel_may_stay_risen(side) || geo.length >= self.heel_rise_reach_m() {
            return 0.0;
        }
        match self.heel_rise_brake(ctx, side, geo) {
            Some((vy_min, vy)) => {
                let m = self.params.mass_kg;
                m * (ctx.g + (vy_min - vy) / HEEL_RISE_SPRING_TIME_S) / geo.n.y
            }
            None => 0.0,
        }
    }

    /// A stance leg's impulse `lam` (N s, along the leg, capped) with the ankle's share
    /// `ankle` (N s, world), clamped to the friction cone (Eq 3-4): applied to its support,
    /// and returned as the body's velocity change for the integrator (with the leg's load
    /// and, for a clamped foot, its slip, for [`Self::record_leg_outcomes`]).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn leg_impulse(
        &self,
        side: Side,
        leg: &LegConstraint,
        lam: f64,
        ankle: DVec3,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> LegOutcome {
        let (geo, slot) = (leg.geo, leg.slot);
        let body = &self.state.body;
        let foot = self.state.feet[side.index()].contact_view();
        // The whole impulse the ground must give this foot: leg plus ankle share.
        let wanted = geo.n * lam + ankle;
        // A leg that carries nothing (too long to bear load, or pulling away) loads no foot:
        // the ankle's share has no normal force to act through, so the ground gives nothing
        // (on a tilted surface the share alone pressed the foot into it and, outside the
        // cone, slid the foot as fast as the slide law allows while the body fell).
        let mu = self.params.friction_coefficient;
        let (mut given, mut grip) = if lam <= 0.0 {
            (DVec3::ZERO, Grip::Lifted)
        } else {
            coulomb_grip(wanted, foot.surface_normal, mu)
        };
        // The ankle asks of a foot no more than the cone leaves beside the leg's own impulse:
        // a lightly loaded foot (the first walking steps after a run, the body rising off it)
        // holds with less ankle force rather than sliding under its own ankle. The body then
        // gets what the ground gives, as for a slipping foot, but the foot does not slide.
        let mut ankle_cut = false;
        if grip == Grip::Slipping {
            let share = cone_share(geo.n * lam, ankle, foot.surface_normal, mu);
            if share > 0.0 {
                given = geo.n * lam + ankle * share;
                grip = Grip::Held;
                ankle_cut = true;
            }
        }
        let slip = grip == Grip::Slipping;
        // The ground gives the whole impulse asked of it only to a held foot; otherwise (a
        // foot that slides, or one not pressing, which takes back the ankle's share) the
        // body gets what the ground gives.
        let (leg_part, body_dv_mps, body_dw_rps) = if grip != Grip::Held || ankle_cut {
            // Eq 3 between the body at the hip and the support at the foot.
            let leg_part = given - ankle;
            let (dv, dw) = impulse_velocity_change(body, &self.cache.body_frame, geo.hip, leg_part);
            (leg_part, dv, dw)
        } else {
            // Held: the leg's part is n lambda itself. Eq 3 on the body in the constraint's
            // own terms (ready from the solve).
            let (dv, dw) =
                leg_impulse_velocity_change(body.inv_mass, geo.n, lam, leg.body_ang_per_impulse);
            (geo.n * lam, dv, dw)
        };
        if let Some(s) = slot {
            supports
                .body_mut(s)
                .apply_impulse_at(-leg_part, foot.pos_world);
            record_plank_impulse(out, supports.ids[s], -leg_part, foot.pos_world, DVec3::ZERO);
        }
        LegOutcome {
            side,
            impulse_n_s: lam,
            given_n_s: given,
            body_dv_mps,
            body_dw_rps,
            slipping: slip,
            slip: slip.then(|| {
                Slip::of(
                    wanted,
                    foot.surface_normal,
                    geo.hip,
                    geo.n,
                    leg.target,
                    slot,
                )
            }),
        }
    }

    /// The spring leg (Eq 1) on `side` at the body's state now, before the load cap
    /// (`None`: the foot is not in stance).
    #[inline(always)]
    pub(super) fn spring_leg(
        &self,
        ctx: &StepContext,
        side: Side,
        k_s: f64,
        k_d: f64,
        supports: &mut Supports,
    ) -> Option<SpringLegState> {
        let foot = &self.state.feet[side.index()];
        if foot.contact != FootContact::Stance {
            return None;
        }
        let geo = self.leg_geometry(side);
        let slot = supports.slot(foot.support, ctx);
        // The static ground does not move.
        let v_hip = self.state.body.velocity_at(geo.hip);
        let v_rel = match slot {
            Some(_) => (v_hip - supports.body(slot).velocity_at(foot.pos_world)).dot(geo.n),
            None => v_hip.dot(geo.n),
        };
        let target = foot.leg_target_length_m - foot.knee_yield_m;
        let mut load_n = spring_damper_leg_force(geo.length, target, v_rel, k_s, k_d)
            .max(self.heel_rise_spring_force(ctx, side, &geo));
        // A knee yielding down a step (a target shorter than rest, not yet reached) lowers
        // the body with its weight less MAX_YIELD_ACCELERATION_MPS2, as the rigid leg's
        // bias does, rather than letting it drop until the spring is compressed again.
        if foot.leg_target_length_m < self.params.leg_rest_length_m && geo.length > target {
            let share = 1.0 - MAX_YIELD_ACCELERATION_MPS2 / ctx.g;
            load_n = load_n.max(share * self.model.weight_n);
        }
        Some(SpringLegState {
            geo,
            surface_normal: foot.surface_normal,
            slot,
            v_rel,
            load_n,
        })
    }

    /// The force (N, world, along the leg, on the body) of the spring leg `leg` on `side`
    /// under the cap `cap`, its load capped to `capped` (N), after the cone, with what the
    /// cone took off it when the foot slips (its slide's input), the unit leg, its hip and
    /// its support (zero force off the ground).
    #[inline(always)]
    pub(super) fn spring_leg_force(
        &mut self,
        side: Side,
        leg: Option<SpringLegState>,
        capped: f64,
        k_s: f64,
        k_d: f64,
        cap: LegLoadCap,
    ) -> SpringForce {
        let Some(SpringLegState {
            geo: g,
            surface_normal,
            slot,
            v_rel,
            load_n,
        }) = leg
        else {
            return SpringForce::NONE;
        };
        // Under the shared walking cap the knee yields: the spring's target drops to where it
        // gives the capped load, so the compression past the cap is not stored to be returned
        // as a bounce.
        if cap.shared && capped < load_n {
            let f = &mut self.state.feet[side.index()];
            let target = g.length + (capped + k_d * v_rel) / k_s;
            // The yield is sized for the damped load of this instant; below
            // [`KNEE_YIELD_FLOOR_SHARE`] of the rest length the spring holds the body.
            let floor = KNEE_YIELD_FLOOR_SHARE * self.params.leg_rest_length_m;
            f.knee_yield_m = f
                .knee_yield_m
                .max(f.leg_target_length_m - target.max(floor));
        }
        let wanted = g.n * capped;
        let (force, slipping) =
            coulomb_clamp(wanted, surface_normal, self.params.friction_coefficient);
        SpringForce {
            force_n: force,
            shortfall_n: slipping.then(|| wanted - force),
            leg_n: g.n,
            hip: g.hip,
            slot,
        }
    }
}

/// How fast a walking stance leg lets the hip close on the height at which the swing leg
/// lands straight, in `sqrt(g / l)` (`Character::heel_rise_rate`).
const HEEL_RISE_BRAKE_RATE: f64 = 3.0;

/// The longest a walking single support's stance leg gets by its heel's rise, a share of its
/// rest length.
const HEEL_RISE_MAX_SHARE: f64 = 1.03;

/// The time over which a spring stance leg under the heel's rise takes the hip's vertical
/// velocity to the brake's, s (four of the spring legs' sub-steps of a 10 ms step).
const HEEL_RISE_SPRING_TIME_S: f64 = 0.005;

/// How far below the height at which the swing leg lands straight the heel's rise lets the
/// hip come down, a share of the leg: the hip closes on that height at a rate, and would
/// reach it only in the limit, the swing foot hovering over its foothold.
const HEEL_RISE_LANDING_MARGIN: f64 = 0.01;

/// The fastest walk, as a Froude number `v^2 / (g l)`, whose stance heel rises (1.4 m/s for
/// a 1 m leg). Up to 0.27 (1.63 m/s) the impulse legs met issue 24's crouch bounds at 1.6 m/s
/// too (0.998 of the rest length at touchdown, 0.964 at the shortest, 6.9 cm of excursion),
/// but footwork-anim's pose of that walk turned a joint 20.7 degrees in a frame and lifted
/// its toe at 1.06 m/s (`tests/gait_pose.rs`, limits 6 and 1).
const HEEL_RISE_MAX_FROUDE: f64 = 0.2;

/// A stance spring leg at a sub-step before the load cap.
#[derive(Clone, Copy)]
pub(super) struct SpringLegState {
    geo: LegGeometry,
    /// The foot's surface normal, unit, world.
    surface_normal: DVec3,
    /// The support body's slot (`None`: the static ground).
    slot: Option<usize>,
    /// The leg's length rate relative to its support, m/s.
    v_rel: f64,
    /// Eq 1's force along the leg before the cap, N.
    pub load_n: f64,
}

/// One spring leg's force at a sub-step, for the integrator's kick.
#[derive(Clone, Copy)]
pub(super) struct SpringForce {
    /// The force on the body at the hip, N, world (zero: no stance leg).
    pub force_n: DVec3,
    /// For a foot outside the friction cone, the force the cone takes off what the leg asks
    /// of the ground (asked less given, tangential), N, world: what its slide follows.
    pub shortfall_n: Option<DVec3>,
    /// The unit leg, foot to hip, world.
    pub leg_n: DVec3,
    /// The hip, m, world.
    pub hip: DVec3,
    /// The support body's slot (`None`: the static ground).
    pub slot: Option<usize>,
}

impl SpringForce {
    /// No force (a foot off the ground).
    const NONE: Self = Self {
        force_n: DVec3::ZERO,
        shortfall_n: None,
        leg_n: DVec3::Y,
        hip: DVec3::ZERO,
        slot: None,
    };
}

/// Approach speed along the leg above which restitution applies, m/s.
const RESTITUTION_THRESHOLD_MPS: f64 = 0.2;

/// How fast a stance leg yielding down a step may speed up its shortening, m/s^2: 0.3 of
/// 9.81 m/s^2 (a fixed acceleration, not a share of the world's gravity parameter, 9.8 by
/// default), so the leg still carries about 70% of the body's weight while it bends, as a
/// person's knee lowers the body onto the lower tread rather than dropping it.
const MAX_YIELD_ACCELERATION_MPS2: f64 = 0.3 * 9.81;

/// The force above which a walking rigid leg yields, in body weights (people walk at
/// 1.1-1.5): with gravity, the CoM's velocity then changes by at most 1.2 g dt in a step.
const WALKING_LEG_FORCE_BODY_WEIGHTS: f64 = 2.2;

/// The walking load cap for a command at Froude number `froude` (`v^2 / (g l)`), in body
/// weights, the larger of two rises from [`WALKING_LEG_FORCE_BODY_WEIGHTS`]: to
/// [`BRISK_WALK_LEG_FORCE_BODY_WEIGHTS`] from [`BRISK_WALK_FROUDE`] (1.6 m/s for a 1 m leg)
/// to [`FAST_WALK_FROUDE`] (1.7 m/s), and to the running cap from there to the walk-run
/// transition, which passes the first at Froude 0.34 (1.82 m/s): a brisker walk's touchdown
/// has more vertical speed to turn (v sin of half the legs' angle), and the fastest walks of
/// issue 24's transitions (1.8 m/s) keep under its 2.5 body weights with room for the ankle's
/// horizontal force, while a stiff-legged walker faster than about 1.85 m/s sinks into its
/// knees and falls under the lower cap (`tests/human_gait.rs`'s 2.0-2.15 m/s walks,
/// `tests/command_soak.rs`'s brisk walks of short legs).
fn walking_load_body_weights(froude: f64) -> f64 {
    let brisk =
        ((froude - BRISK_WALK_FROUDE) / (FAST_WALK_FROUDE - BRISK_WALK_FROUDE)).clamp(0.0, 1.0);
    let fastest = ((froude - FAST_WALK_FROUDE) / (Gait::WALK_TO_RUN_FROUDE - FAST_WALK_FROUDE))
        .clamp(0.0, 1.0);
    let brisk_cap = WALKING_LEG_FORCE_BODY_WEIGHTS
        + brisk * (BRISK_WALK_LEG_FORCE_BODY_WEIGHTS - WALKING_LEG_FORCE_BODY_WEIGHTS);
    let fastest_cap = WALKING_LEG_FORCE_BODY_WEIGHTS
        + fastest * (RUNNING_LEG_FORCE_BODY_WEIGHTS - WALKING_LEG_FORCE_BODY_WEIGHTS);
    brisk_cap.max(fastest_cap)
}

/// The shortest a spring leg's yielded target gets, a share of its rest length. The yield
/// sizes the target for the spring and damper together at the cap; once a hard compression
/// stops, the damper's share is gone and a target sized at the compression's peak left the
/// leg carrying nothing, so a walker taking balance steps on a 9.4 degree slope sank through
/// its knees (`tests/command_soak.rs`, seed 70, spring legs). Below this the spring holds.
const KNEE_YIELD_FLOOR_SHARE: f64 = 0.8;

/// The Froude number up to which the walking cap is [`WALKING_LEG_FORCE_BODY_WEIGHTS`] (from
/// 0.18 up, footwork-anim's 1 m leg walking at 1.6 m/s landed harder and turned a joint by
/// more than its 6 degrees in a frame, `tests/gait_pose.rs`).
const BRISK_WALK_FROUDE: f64 = 0.26;

/// The Froude number at which the walking cap reaches [`BRISK_WALK_LEG_FORCE_BODY_WEIGHTS`]
/// and from which it rises toward the running cap.
const FAST_WALK_FROUDE: f64 = 0.3;

/// The walking load cap of brisk walks, body weights.
const BRISK_WALK_LEG_FORCE_BODY_WEIGHTS: f64 = 2.45;
