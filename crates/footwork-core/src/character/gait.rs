//! Stage 4, the gait: touchdown of the swing foot, the trailing leg's push-off, lift-off,
//! and the decision to step.

use glam::DVec3;

use super::cache::{SteadyStepMemo, StepTiming};
use super::context::record_plank_impulse;
use super::shared::{horizontal, wrap_angle, xz, Desired, LEVEL_NORMAL_Y, LEVEL_STEP_HEIGHT_M};
use super::state::{FootContact, FootstepKind, Gait, GaitPhase, Side, SupportBody};
use super::supports::Supports;
use super::{Character, StepContext, StepOutput};
use crate::planner::{pendulum_frequency, steady_step_duration_s, urgent_speed_error_mps};
use crate::LegModel;

impl Character {
    /// Stage 4: touchdown, push-off, lift-off, and whether to start a step. Returns the
    /// push-off impulse the trailing leg delivered this step (N s), which the legs' load cap
    /// counts.
    pub(super) fn update_gait(
        &mut self,
        ctx: &StepContext,
        v_cmd: Desired,
        heading_target: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> f64 {
        let mut push_off_n_s = 0.0;
        self.state.heading_rad = heading_target;
        self.choose_gait(ctx);
        if self.update_running_gait(ctx, out) {
            return push_off_n_s;
        }
        let steps_before = self.state.steps;
        match self.state.phase {
            GaitPhase::Flight => {}
            GaitPhase::Stepping { swing }
                if self.state.feet[swing.index()].contact == FootContact::Stance =>
            {
                push_off_n_s =
                    self.continue_double_support(ctx, swing, v_cmd, heading_target, supports, out);
            }
            GaitPhase::Stepping { swing } => {
                let f = &self.state.feet[swing.index()];
                let t_nominal = f.swing_duration_s;
                // The swing's reference arc has come to its foothold (it moves at a bounded
                // speed: a foothold moved late in the swing takes it a few steps more).
                let foot_off_sq_m2 =
                    horizontal(f.swing_reference_world - f.swing_target).length_squared();
                let arrived = foot_off_sq_m2 <= self.max_swing_foot_move_m(ctx).powi(2);
                // A steady walking step lands on a straight leg: from
                // [`STRAIGHT_LEG_LANDING_SHARE`] of its swing on, once the foot is over its
                // foothold, as soon as the leg reaches it (its length is then the rest length).
                // At the swing's full time the body would be lower and nearer the foothold,
                // and the leg would land on a bent knee.
                let on_target = foot_off_sq_m2
                    <= STRAIGHT_LEG_LANDING_FOOT_OFF_M * STRAIGHT_LEG_LANDING_FOOT_OFF_M;
                let earliest = if on_target {
                    self.landing_share(ctx, v_cmd, swing) * t_nominal
                } else {
                    t_nominal
                };
                if f.swing_time_s + 1e-9 >= earliest {
                    // Land where planned once the leg reaches; after half a swing more, land
                    // as close as the leg reaches.
                    let late = f.swing_time_s + 1e-9 >= 1.5 * t_nominal;
                    let target = (arrived || late)
                        .then(|| self.reachable_foothold(ctx, swing, late))
                        .flatten();
                    if let Some(target) = target {
                        // A swing cut short (quick steps) is a recovery: no double support
                        // of the steady gait's timing.
                        let quick = f.swing_duration_s + 1e-9 < self.nominal_swing_s();
                        // What an early landing saved of the swing goes to the double support:
                        // the step keeps the steady gait's duration.
                        let saved_s = (t_nominal - f.swing_time_s).max(0.0);
                        self.touch_down(ctx, swing, target, out);
                        let trailing = swing.other();
                        let (_, double_support_s) = self.step_timing();
                        if self.state.feet[trailing.index()].contact == FootContact::Stance {
                            // Away from stairs, a soft landing: the push-off (none standing)
                            // at most at its peak acceleration, a larger one over a double
                            // support of as many steps as it needs, and both feet down until
                            // the leading leg carries the body. On and near stairs, the
                            // former step (see `Character::leg_load_cap`).
                            let soft = self.soft_landing();
                            let steady_s = if !quick && self.on_a_level_step(swing) {
                                double_support_s + saved_s
                            } else {
                                0.0
                            };
                            let u = self.push_off_size(trailing, swing, v_cmd, ctx);
                            let ds = if soft {
                                let per_step_n_s =
                                    MAX_PUSH_OFF_ACCELERATION_MPS2 * self.params.mass_kg * ctx.dt_s;
                                let spread_s = ctx.dt_s * (u / per_step_n_s).ceil();
                                let landing_s = if self.leg_carries(swing) {
                                    0.0
                                } else {
                                    ctx.dt_s
                                };
                                steady_s.max(spread_s).max(landing_s)
                            } else {
                                steady_s
                            };
                            if Gait::is_moving(v_cmd.speed) && ds >= ctx.dt_s {
                                // Both feet carry the body for the double support, and the
                                // trailing leg's push-off is spread over it.
                                self.state.push_off_left_n_s = u;
                                self.state.double_support_left_s = ds;
                                self.state.phase = GaitPhase::Stepping { swing: trailing };
                            } else {
                                push_off_n_s =
                                    self.push_off(trailing, swing, v_cmd, supports, ctx, out);
                                if self.needs_step(ctx, v_cmd, heading_target) {
                                    self.lift_off(ctx, trailing, out);
                                } else {
                                    self.state.phase = GaitPhase::Standing;
                                }
                            }
                        } else {
                            self.state.phase = GaitPhase::Stepping { swing: trailing };
                        }
                    }
                }
            }
            GaitPhase::Standing => {
                if self.needs_step(ctx, v_cmd, heading_target) {
                    let side = self.choose_swing_foot(ctx, v_cmd, heading_target);
                    self.lift_off(ctx, side, out);
                }
            }
        }
        self.start_running_at_touchdown(ctx, steps_before, out);
        push_off_n_s
    }

    /// One step of the double support that starts a walking step: the trailing leg delivers
    /// its share of the push-off (what is left, spread evenly over the steps left) and may
    /// extend by its heel's rise while it carries the body with the leading leg; at the end
    /// of the double support (or when the command stops) it lifts for its swing, or the
    /// character stands. Returns the push-off impulse delivered this step, N s.
    fn continue_double_support(
        &mut self,
        ctx: &StepContext,
        trailing: Side,
        v_cmd: Desired,
        heading_target: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> f64 {
        let (l, toe_reach) = (self.params.leg_rest_length_m, self.toe_reach_m());
        // The trailing leg holds the length it has reached (heel off the ground, the contact
        // at the toe): it carries load without pulling the body back.
        let f = &mut self.state.feet[trailing.index()];
        f.leg_target_length_m = f.leg_length_m.clamp(l, toe_reach);
        // Away from stairs the trailing foot lifts only once the leading leg carries the body
        // (it landed at full reach and the body has come over it), or after
        // [`MAX_LANDING_WAIT_S`].
        let leading_carries = !self.soft_landing() || self.leg_carries(trailing.other());
        let s = &mut self.state;
        let steps_left = (s.double_support_left_s / ctx.dt_s).round().max(1.0);
        let share = s.push_off_left_n_s / steps_left;
        s.push_off_left_n_s -= share;
        s.double_support_left_s -= ctx.dt_s;
        // A trailing leg at its toe's reach lifts (stage 9 would lift it a step later,
        // stretched past it).
        let on_tiptoe = s.feet[trailing.index()].leg_length_m >= toe_reach;
        let done = (s.double_support_left_s <= 1e-9 && leading_carries)
            || s.double_support_left_s <= -MAX_LANDING_WAIT_S
            || on_tiptoe;
        if share > 0.0 {
            self.push_along_trailing_leg(trailing, v_cmd, share, supports, ctx, out);
        }
        if done || !Gait::is_moving(v_cmd.speed) {
            self.state.push_off_left_n_s = 0.0;
            self.state.double_support_left_s = 0.0;
            if self.needs_step(ctx, v_cmd, heading_target) {
                self.lift_off(ctx, trailing, out);
            } else {
                self.state.phase = GaitPhase::Standing;
            }
        }
        share
    }

    /// Whether this step's push-off is spread over a double support and both feet stay
    /// down until the leading leg carries: on level ground, stairs' treads included
    /// ([`StepTiming::level_ahead`](super::cache::StepTiming)). On slopes, hills, risers and
    /// planks the legs keep their load cap (`Character::leg_load_cap`) and, on the static
    /// ground, a push-off is cut to one step's share ([`Self::push_off`]).
    #[inline(always)]
    pub(super) fn soft_landing(&self) -> bool {
        self.cache.timing.level_ahead
    }

    /// Whether this step lands on a straight leg (see [`STRAIGHT_LEG_LANDING_SHARE`]): a soft
    /// landing ([`Self::soft_landing`]), walking under a command at Froude numbers of
    /// [`STRAIGHT_LEG_LANDING_FROUDE`], not bracing after a shove, no sustained pull of more
    /// than [`STRAIGHT_LEG_LANDING_MAX_PULL`] of the weight (under a rope's pull the early
    /// landings slowed the walk below what the speed's integral action makes up).
    pub(super) fn lands_on_a_straight_leg(&self, ctx: &StepContext, v_cmd: Desired) -> bool {
        let gl = ctx.g * self.params.leg_rest_length_m;
        let froude = v_cmd.speed * v_cmd.speed / gl;
        let [froude_min, froude_max] = STRAIGHT_LEG_LANDING_FROUDE;
        let weight_n = self.params.mass_kg * ctx.g;
        let pulled =
            self.state.sustained_force_n.length() > STRAIGHT_LEG_LANDING_MAX_PULL * weight_n;
        Gait::is_moving(v_cmd.speed)
            && (froude_min..=froude_max).contains(&froude)
            && !pulled
            && self.state.brace_left_s <= 0.0
            && self.soft_landing()
    }

    /// Whether the stance leg on `side` is short enough to carry load (the leg solve's
    /// test, within [`CARRYING_LEG_LENGTH_SHARE`] of its rest length).
    fn leg_carries(&self, side: Side) -> bool {
        let l = self.params.leg_rest_length_m;
        self.leg_geometry(side).length <= CARRYING_LEG_LENGTH_SHARE * l
    }

    /// The share of the swing of the walking swing foot on `side` from which it lands once
    /// over its foothold: [`STRAIGHT_LEG_LANDING_SHARE`] for a full swing that lands on a
    /// straight leg (`lands_on_a_straight_leg`), else 1. The swing's path arrives then
    /// (stage 8).
    pub(super) fn landing_share(&self, ctx: &StepContext, v_cmd: Desired, side: Side) -> f64 {
        if !self.swing_cut_short(side) && self.lands_on_a_straight_leg(ctx, v_cmd) {
            STRAIGHT_LEG_LANDING_SHARE
        } else {
            1.0
        }
    }

    /// Whether the walk is a steady one (velocity command `v_cmd`): the governed speed at
    /// its target (within [`STEADY_COMMAND_FROUDE_SPEED`] `sqrt(g l)`: not speeding up or
    /// slowing down), the body within [`STEADY_WALK_OFF_COMMAND_FROUDE_SPEED`] `sqrt(g l)`
    /// of the commanded velocity (not set off it by a push) and its steps landing on a
    /// straight leg (`lands_on_a_straight_leg`: a soft landing, no pull).
    #[inline(always)]
    pub(super) fn walk_is_steady(&self, ctx: &StepContext, v_cmd: Desired) -> bool {
        let governed = &self.state.governed;
        let natural = self.model.natural_speed_mps;
        let off_sq = (horizontal(self.state.body.vel) - horizontal(v_cmd.vel)).length_squared();
        let off_max = STEADY_WALK_OFF_COMMAND_FROUDE_SPEED * natural;
        (governed.speed_mps - governed.target_speed_mps).abs()
            <= STEADY_COMMAND_FROUDE_SPEED * natural
            && off_sq <= off_max * off_max
            && self.lands_on_a_straight_leg(ctx, v_cmd)
    }

    /// Whether the swing of the foot on `side` was cut short of the steady gait's
    /// ([`Self::nominal_swing_s`]): a quick step.
    pub(super) fn swing_cut_short(&self, side: Side) -> bool {
        self.state.feet[side.index()].swing_duration_s + 1e-9 < self.nominal_swing_s()
    }

    /// The swing duration of a step now, s: the steady gait's (see [`Self::step_timing`]).
    pub(super) fn nominal_swing_s(&self) -> f64 {
        let (step_s, double_support_s) = self.step_timing();
        step_s - double_support_s
    }

    /// The step of a steady gait at the commanded speed: (step duration, its double support),
    /// s. Walking, the step lasts `planner::steady_step_duration_s` (Alexander's stride law
    /// by dynamic similarity); its swing is the parameter `swing_duration_s` but at most
    /// [`MAX_SWING_SHARE_OF_STEP`] of the step, and the rest of the step is double support.
    /// Standing (a step to recover balance), or where the ground over the next step is not
    /// level (stairs, slopes, the bridge: the terrain sets the pace there, with quick steps
    /// where it holds the foothold short), a swing of `swing_duration_s` and no double
    /// support.
    ///
    /// Worked out once per step, at its start ([`Self::update_step_timing`]).
    #[inline(always)]
    pub(super) fn step_timing(&self) -> (f64, f64) {
        let t = self.cache.timing;
        (t.step_s, t.double_support_s)
    }

    /// Works out this step's [`Self::step_timing`] (and the running cycle's step) from the
    /// commanded speed and the ground ahead, once per step after stage 2; Alexander's law is
    /// evaluated again only when the commanded speed changes.
    pub(super) fn update_step_timing(&mut self, ctx: &StepContext) {
        let desired = horizontal(self.state.desired_velocity_mps);
        let speed = desired.length();
        let steady_step_s = match self.cache.steady_step {
            Some(m) if m.speed_mps.to_bits() == speed.to_bits() => m.step_s,
            _ => {
                let step_s = steady_step_duration_s(speed, self.params.leg_rest_length_m, ctx.g);
                self.cache.steady_step = Some(SteadyStepMemo {
                    speed_mps: speed,
                    step_s,
                });
                step_s
            }
        };
        let swing = self.params.swing_duration_s;
        let level_ahead = self.ground_is_level_over(ctx, desired * steady_step_s);
        let (step_s, double_support_s) = if !Gait::is_moving(speed) || !level_ahead {
            (swing, 0.0)
        } else {
            let swing = swing.min(MAX_SWING_SHARE_OF_STEP * steady_step_s);
            (steady_step_s, steady_step_s - swing)
        };
        self.cache.timing = StepTiming {
            desired_speed_mps: speed,
            step_s,
            double_support_s,
            steady_step_s,
            level_ahead,
            near_stairs: ctx.surface.level_ground_m.is_none()
                && ctx
                    .surface
                    .terrain
                    .stairs_run_near(
                        self.state.body.pos.x,
                        self.state.body.pos.z,
                        STAIRS_GAIT_MARGIN_M,
                    )
                    .is_some(),
        };
    }

    /// The speed error (m/s) beyond which the body is off the command now
    /// (`planner::urgent_speed_error_mps` of the steady gait at the command, with the
    /// pendulum over the foot on `stance`).
    pub(super) fn urgent_speed_error_now(
        &self,
        ctx: &StepContext,
        stance: Side,
        v_cmd: Desired,
    ) -> f64 {
        let (step_s, double_support_s) = self.step_timing();
        let h = (self.state.body.pos.y - self.state.feet[stance.index()].pos_world.y).max(0.2);
        let omega = pendulum_frequency(ctx.g, h);
        urgent_speed_error_mps(v_cmd.speed, step_s, step_s - double_support_s, omega)
    }

    /// Whether the ground from under the CoM to `ahead` (m, world, horizontal) further on is
    /// level: the static ground, its normal within [`LEVEL_NORMAL_Y`] of vertical and its
    /// height within [`LEVEL_STEP_HEIGHT_M`] at the CoM and half and all the way there.
    fn ground_is_level_over(&self, ctx: &StepContext, ahead: DVec3) -> bool {
        if ctx.surface.level_ground_m.is_some() {
            return true;
        }
        let from = self.state.body.pos;
        let base = ctx.surface.at(from.x, from.z);
        [0.0, 0.5, 1.0].iter().all(|&k| {
            let p = from + ahead * k;
            let s = ctx.surface.at(p.x, p.z);
            s.body == SupportBody::Ground
                && s.normal.y > LEVEL_NORMAL_Y
                && (s.height_m - base.height_m).abs() <= LEVEL_STEP_HEIGHT_M
        })
    }

    /// Whether balance or the command needs a step from the current support.
    pub(super) fn needs_step(
        &self,
        ctx: &StepContext,
        v_cmd: Desired,
        heading_target: f64,
    ) -> bool {
        if Gait::is_moving(v_cmd.speed) {
            return true;
        }
        let poly = self.support_polygon();
        let xi = self.capture_point(ctx.g);
        if poly.signed_distance(xz(xi)) > -self.params.step_trigger_margin_m {
            return true;
        }
        let feet_yaw = 0.5
            * (self.state.feet[0].yaw_rad
                + self.state.feet[0].yaw_rad
                + wrap_angle(self.state.feet[1].yaw_rad - self.state.feet[0].yaw_rad));
        wrap_angle(heading_target - feet_yaw).abs() > TURN_IN_PLACE_RAD
    }

    /// From double support: the foot on the side the capture point moves to, or the one
    /// behind it, or the one on the side of the turn.
    pub(super) fn choose_swing_foot(
        &self,
        ctx: &StepContext,
        v_cmd: Desired,
        heading_target: f64,
    ) -> Side {
        let left = self.heading_frame_field(self.state.heading_rad, |h| h.left);
        let mid = 0.5 * (self.state.feet[0].pos_world + self.state.feet[1].pos_world);
        let xi = self.capture_point(ctx.g) + v_cmd.vel * SWING_FOOT_LOOKAHEAD_S;
        let lateral = (xi - horizontal(mid)).dot(left);
        let turn = wrap_angle(heading_target - self.state.feet[0].yaw_rad);
        // A foot that carries most of the body stays down while the capture point is inside
        // the stance (short of that foot along the line between the feet): lifted, the body
        // falls toward it and the foot lands farther out (on a hillside the feet spread step
        // by step until the body fell). The other foot steps first, under the body.
        let unloaded = |side: Side| {
            let loaded = self.share_along_feet(side, horizontal(self.state.body.pos))
                > MAX_LIFTED_LOAD_SHARE
                && self.share_along_feet(side, xi) < 1.0;
            if loaded {
                side.other()
            } else {
                side
            }
        };
        if lateral.abs() > SIDEWAYS_STEP_M {
            unloaded(if lateral > 0.0 {
                Side::Left
            } else {
                Side::Right
            })
        } else if turn.abs() > TURN_STEP_RAD {
            // Positive heading turns toward +X (left).
            unloaded(if turn > 0.0 { Side::Left } else { Side::Right })
        } else {
            // Step with the foot farther from the capture point.
            let d = |s: Side| (horizontal(self.state.feet[s.index()].pos_world) - xi).length();
            if d(Side::Left) >= d(Side::Right) {
                Side::Left
            } else {
                Side::Right
            }
        }
    }

    /// Where the ground point `p` (world, horizontal) lies along the line between the feet,
    /// from the other foot (0) to the foot on `side` (1). Of the CoM, the share of the body's
    /// weight that foot carries in a double support, as a point mass's static load splits
    /// between two supports.
    fn share_along_feet(&self, side: Side, p: DVec3) -> f64 {
        let this = horizontal(self.state.feet[side.index()].pos_world);
        let other = horizontal(self.state.feet[side.other().index()].pos_world);
        let across = this - other;
        let len_sq = across.length_squared();
        if len_sq < 1e-12 {
            return 0.5;
        }
        (p - other).dot(across) / len_sq
    }

    /// The foot on `side` lifts for a walking step's swing (of the steady gait's duration).
    pub(super) fn lift_off(&mut self, ctx: &StepContext, side: Side, out: &mut StepOutput) {
        let nominal = self.nominal_swing_s();
        self.start_swing(ctx, side, nominal, out);
        self.state.phase = GaitPhase::Stepping { swing: side };
    }

    /// The foot on `side` leaves its support for a swing planned to last `duration_s` (s),
    /// from where it stands, with the lift-off event.
    pub(super) fn start_swing(
        &mut self,
        ctx: &StepContext,
        side: Side,
        duration_s: f64,
        out: &mut StepOutput,
    ) {
        let f = &mut self.state.feet[side.index()];
        f.contact = FootContact::Swing;
        f.slipping = false;
        f.swing_start = f.pos_world;
        f.swing_target = f.pos_world;
        f.swing_time_s = 0.0;
        f.swing_duration_s = duration_s;
        f.clearance = None;
        f.impulse_n_s = DVec3::ZERO;
        out.push_footstep(ctx, side, FootstepKind::LiftOff, f);
    }

    /// The swing foot's planned foothold (world, on the surface) if a leg of rest length
    /// reaches it from the hip, pulled back toward the hip if it is too far out; `None` to
    /// keep swinging (the ground is still out of reach, e.g. a step down).
    pub(super) fn reachable_foothold(
        &self,
        ctx: &StepContext,
        side: Side,
        allow_clamp: bool,
    ) -> Option<DVec3> {
        let l = self.params.leg_rest_length_m;
        let hip = self.hip(side) + self.state.body.vel * ctx.dt_s;
        let mut target = self.state.feet[side.index()].swing_target;
        for _ in 0..8 {
            target.y = ctx.surface.at(target.x, target.z).height_m;
            let d = hip - target;
            let drop = d.y;
            if drop <= 0.0 || drop >= l {
                return None;
            }
            if d.length() <= l {
                return Some(target);
            }
            if !allow_clamp {
                return None;
            }
            // Too far: move the target toward the hip's ground point onto the reach circle.
            let reach = (l * l - drop * drop).sqrt();
            let dh = horizontal(target) - horizontal(hip);
            let new_h = horizontal(hip) + dh * (reach * 0.999 / dh.length().max(1e-12));
            target = DVec3::new(new_h.x, target.y, new_h.z);
        }
        None
    }

    pub(super) fn touch_down(
        &mut self,
        ctx: &StepContext,
        side: Side,
        target: DVec3,
        out: &mut StepOutput,
    ) {
        let l = self.params.leg_rest_length_m;
        let s = ctx.surface.at(target.x, target.z);
        let yaw = self.state.heading_rad;
        let toe_dir_xz = self.heading_frame_field(yaw, |h| h.dir_xz);
        let f = &mut self.state.feet[side.index()];
        f.pos_world = DVec3::new(target.x, s.height_m, target.z);
        f.contact = FootContact::Stance;
        f.slipping = false;
        f.support = s.body;
        f.surface_normal = s.normal;
        f.yaw_rad = yaw;
        f.leg_target_length_m = l;
        f.knee_yield_m = 0.0;
        f.swing_time_s = 0.0;
        f.anchor_local = match (s.body, ctx.surface.bridge) {
            (SupportBody::Plank(k), Some(b)) => {
                let pb = b.planks[k].body;
                pb.orientation.inverse() * (f.pos_world - pb.pos)
            }
            _ => f.pos_world,
        };
        self.cache.toe[side.index()] = (yaw, toe_dir_xz);
        self.state.steps += 1;
        out.push_footstep(ctx, side, FootstepKind::Touchdown, f);
    }

    /// Push-off along the trailing leg just before the leading leg takes the load (Kuo
    /// 2002): sized by [`Self::push_off_size`] and delivered at once; where the step is not
    /// level (both feet on the static ground), at most what
    /// [`MAX_PUSH_OFF_ACCELERATION_MPS2`] gives in one step. Returns it, N s.
    pub(super) fn push_off(
        &mut self,
        trailing: Side,
        leading: Side,
        v_cmd: Desired,
        supports: &mut Supports,
        ctx: &StepContext,
        out: &mut StepOutput,
    ) -> f64 {
        let u = self.push_off_size(trailing, leading, v_cmd, ctx);
        // A step up or down a slope, a hill or a riser has no double support to spread the
        // push-off over (the terrain sets the pace there): what one step may give, the rest
        // dropped. With a foot on a plank, the whole push-off (the bridge's sideways
        // recoveries need it).
        let feet = [trailing, leading];
        let on_ground = feet
            .iter()
            .all(|&side| self.state.feet[side.index()].support == SupportBody::Ground);
        let sloping = on_ground && !feet.iter().all(|&side| self.on_a_level_step(side));
        let u = if sloping {
            u.min(MAX_PUSH_OFF_ACCELERATION_MPS2 * self.params.mass_kg * ctx.dt_s)
        } else {
            u
        };
        if u > 0.0 {
            self.push_along_trailing_leg(trailing, v_cmd, u, supports, ctx, out);
        }
        u
    }

    /// The trailing leg's push-off direction (unit, world): the leg (foot to hip) in the
    /// sagittal plane of the command only, so the push-off does not disturb the sideways
    /// balance the foot placement keeps.
    fn push_off_direction(&self, trailing: Side, v_cmd: Desired) -> DVec3 {
        let trail = self.leg_geometry(trailing);
        let side_axis = DVec3::Y.cross(v_cmd.dir).normalize_or_zero();
        (trail.n - side_axis * trail.n.dot(side_axis)).normalize_or_zero()
    }

    /// The push-off impulse (N s) along the trailing leg at the leading leg's touchdown:
    /// sized so that, after the leading leg removes the velocity along itself, the horizontal
    /// speed along the command is the speed before it plus a share of the error to the
    /// command. Zero with no command or with the legs nearly together.
    fn push_off_size(
        &self,
        trailing: Side,
        leading: Side,
        v_cmd: Desired,
        ctx: &StepContext,
    ) -> f64 {
        let speed_cmd = v_cmd.speed;
        if !self.params.push_off_enabled || !Gait::is_moving(speed_cmd) {
            return 0.0;
        }
        let c = v_cmd.dir;
        let m = self.params.mass_kg;
        let lead = self.leg_geometry(leading);
        let push_dir = self.push_off_direction(trailing, v_cmd);
        let v = self.state.body.vel;
        // v' = P v + (u/m) P n with P the projection off the leading leg.
        let project = |w: DVec3| w - lead.n * w.dot(lead.n);
        let gain = c.dot(project(push_dir));
        // With the legs nearly together the push would be a jump, not a push-off.
        if gain <= 0.1 {
            return 0.0;
        }
        let speed_after_collision = c.dot(project(v));
        let cap = (self.params.max_leg_force_body_weights * m * ctx.g * ctx.dt_s)
            .min(0.5 * m * speed_cmd);
        // Replace the collision loss (keep the speed through the swap), plus a share of the
        // error to the command.
        let speed_before = c.dot(v);
        // In a steady walk on level steps the speed at touchdown is off the command by the
        // gait's own swing within the step and by what the capture point's foothold already
        // takes out: the spring legs, whose collision is spread over the double support,
        // overshot with both corrections and limped (steps of 0.78 and 0.39 m at Froude
        // 0.10). There they take only a small share; the rigid legs' steps are equal with
        // the full one.
        let level = self.on_a_level_step(trailing) && self.on_a_level_step(leading);
        let spring = matches!(self.params.leg_model, LegModel::SpringDamper { .. });
        let share = if spring && level && self.walk_is_steady(ctx, v_cmd) {
            STEADY_PUSH_OFF_ERROR_SHARE
        } else {
            PUSH_OFF_ERROR_SHARE
        };
        let speed_target = speed_before + share * (speed_cmd - speed_before);
        (m * (speed_target - speed_after_collision) / gain).clamp(0.0, cap)
    }

    /// Applies a push-off impulse `u` (N s) along the trailing leg, through the CoM (the hip
    /// and ankle torques that go with a push-off keep it from yawing the pelvis: it is the
    /// controller's, not a leg constraint), with its reaction on a plank under the foot.
    fn push_along_trailing_leg(
        &mut self,
        trailing: Side,
        v_cmd: Desired,
        u: f64,
        supports: &mut Supports,
        ctx: &StepContext,
        out: &mut StepOutput,
    ) {
        let p = self.push_off_direction(trailing, v_cmd) * u;
        let foot = self.state.feet[trailing.index()];
        self.apply_control_velocity_change(p / self.params.mass_kg);
        let slot = supports.slot(foot.support, ctx);
        if let Some(i) = slot {
            supports.body_mut(i).apply_impulse_at(-p, foot.pos_world);
            record_plank_impulse(out, supports.ids[i], -p, foot.pos_world, DVec3::ZERO);
        }
        self.note_leg_force(u, ctx);
    }
}

/// The longest swing as a share of a walking step, the rest of the step being double support
/// (people: about 0.8 at a brisk walk, less when slower).
const MAX_SWING_SHARE_OF_STEP: f64 = 0.8;

/// How near its target the governed speed is, in `sqrt(g l)`, for a walk to be steady
/// ([`Character::walk_is_steady`]): a walk speeding up or slowing down is not.
const STEADY_COMMAND_FROUDE_SPEED: f64 = 0.01;

/// How far off the commanded velocity the body may be, in `sqrt(g l)`, for a walk to be
/// steady ([`Character::walk_is_steady`]): 0.63 m/s for a 1 m leg, four times the steady
/// gait's own swing of the speed at 1 m/s; a body a push has set off its command is not.
const STEADY_WALK_OFF_COMMAND_FROUDE_SPEED: f64 = 0.2;

/// Share of the speed error to the command that one push-off of the spring legs corrects in
/// a steady walk on level steps ([`Character::walk_is_steady`]), where the foothold corrects
/// it too. Measured at Froude 0.10 (the 1 m leg at 1.0 m/s, steps onto the left / right
/// foot): [`PUSH_OFF_ERROR_SHARE`] limped 0.776 / 0.392 m, 0.2 0.665 / 0.500 m, 0.1 0.596 /
/// 0.570 m; with none (and with 0.05) the spring legs passed a walking limit on the stairs,
/// the 10 degree slope or under hard pushes (`tests/transitions.rs`, `tests/swing_path.rs`,
/// `tests/human_gait.rs`). The rigid legs keep [`PUSH_OFF_ERROR_SHARE`]: their steps are
/// equal with it (0.583 / 0.583 m), and with 0.1 footwork-anim's pose of their walks left
/// its thigh-extension band (`tests/gait_pose.rs`, the 1 m leg at 1.3 m/s: 7.7 degrees).
const STEADY_PUSH_OFF_ERROR_SHARE: f64 = 0.1;

/// Share of the speed error to the command that one push-off corrects (the rest is left to
/// later steps: correcting it all at once makes the gait limp, alternating long and short
/// steps).
const PUSH_OFF_ERROR_SHARE: f64 = 0.3;

/// The push-off's largest acceleration of the CoM, m/s^2 (0.2 m/s in a 10 ms frame, the
/// largest velocity change per frame a walk may show): on level ground away from stairs a
/// push-off that would give more in one step is spread over a double support of as many
/// steps as it needs, whatever started the step (a start, a speed change, a turn, a quick
/// step); on slopes and hills, where the step has no double support, it is cut to this.
const MAX_PUSH_OFF_ACCELERATION_MPS2: f64 = 20.0;

/// The share of a steady walking swing from which the foot lands as soon as its leg reaches
/// the foothold (the step lands on a straight leg); the time saved goes to the double support,
/// so the step keeps the steady gait's duration.
pub(super) const STRAIGHT_LEG_LANDING_SHARE: f64 = 0.9;

/// The share of such a swing its foothold is planned for (`planner::plan_foothold`'s swing
/// time): between the earliest landing and the swing's full time, where the steps land.
/// Planned for the full time the footholds were long for the early landings, and the gait
/// limped (steps alternating 0.61 and 0.49 m at 1 m/s).
pub(super) const STRAIGHT_LEG_PLANNED_SHARE: f64 = 0.95;

/// How far from its foothold a swing foot may be and still land early on a straight leg, m.
const STRAIGHT_LEG_LANDING_FOOT_OFF_M: f64 = 0.03;

/// The walks, as Froude numbers `v^2 / (g l)`, whose steps land on a straight leg: from
/// 0.7 m/s for a 1 m leg (slower, the steps are short and landed early, the slowest walks
/// of tests/human_gait.rs took steps shorter than people's) to 1.85 m/s (above it the walking
/// load cap rises toward the running one, and a swing of full time keeps the brisk walk
/// from flights).
const STRAIGHT_LEG_LANDING_FROUDE: [f64; 2] = [0.05, 0.35];

/// The sustained pull, in body weights, above which steps keep the swing's full time.
const STRAIGHT_LEG_LANDING_MAX_PULL: f64 = 0.05;

/// Standing, the feet's mean yaw off the heading by more than this (rad) asks for a step
/// (turning in place).
const TURN_IN_PLACE_RAD: f64 = 0.2;

/// Choosing the swing foot from double support: the capture point is looked at this far
/// ahead along the command, s.
const SWING_FOOT_LOOKAHEAD_S: f64 = 0.2;

/// Choosing the swing foot: a capture point this far (m) to one side of the feet's middle
/// steps with the foot on that side.
const SIDEWAYS_STEP_M: f64 = 0.03;

/// Choosing the swing foot: a turn larger than this (rad) steps with the foot on its side.
const TURN_STEP_RAD: f64 = 0.3;

/// Choosing the swing foot: the foot on the side of the capture point or of the turn steps
/// unless it carries more than this share of the body's weight (the CoM's place between the
/// feet, `Character::share_along_feet`) with the capture point still inside the stance; then
/// the other foot steps first. A person steps with the unloaded foot; half the weight and a
/// little (a stance's sway) still steps on the chosen side.
const MAX_LIFTED_LOAD_SHARE: f64 = 0.55;

/// The longest a double support waits past its planned end for the leading leg to carry
/// the body, s.
const MAX_LANDING_WAIT_S: f64 = 0.1;

/// A stance leg carries load up to this share of its rest length (the leg solve's
/// `LegConstraint::active`).
const CARRYING_LEG_LENGTH_SHARE: f64 = 1.001;

/// How far before a staircase's first tread and after its last the gait keeps its former
/// step (hard landings, the push-off at once), m: twice the command's slow-down margin, so a
/// walker coming at the stairs faster than their pace has slowed to it under that step.
const STAIRS_GAIT_MARGIN_M: f64 = 2.0 * super::command::STAIRS_SLOW_DOWN_MARGIN_M;
