//! The running gait (issue 15), behind [`Gait::Running`](super::state::Gait::Running): a spring-mass (SLIP) stance on one
//! leg, a ballistic flight with no foot down (`GaitPhase::Flight`, both feet swinging), and
//! the swing foot placed by Raibert's neutral point. Stage 4 (`update_gait`) hands the gait
//! to the running controller (`Character::update_running_gait`, controller.rs) while a
//! running cycle is under way (and starts one at a walking touchdown,
//! [`Character::start_running_at_touchdown`]); stage 6 reads the
//! stance leg's target from here ([`Character::running_leg_rate_target`],
//! [`Character::running_spring_gains`]); stage 8 moves the swing feet with
//! [`Character::move_running_foot`].
//!
//! The cycle: a step of Alexander's duration `T` (`planner::steady_step_duration_s`, as
//! walking's), a planned contact time `t_c` = `planned_contact_s` (people's contact time at the speed), and a flight of
//! what is left. Compression: from the touchdown's shortening rate `v_td`, the leg length
//! rate is `-v_td cos(pi t / t_c)`, so the landing is no one-frame collision and the force
//! rises over the stance. Extension, from mid-stance, planned again every step: the rate
//! ramps evenly to the rate `v_lo` at which the leg reaches its rest length giving the body,
//! at the predicted lift-off geometry, the vertical speed that lands at the next
//! touchdown's hip height after the flight (`g t_f / 2` when level; closed loop: the
//! prediction is exact at lift-off); it ends by `t_c`, so a stance that sank extends faster
//! and the higher flight restores the running height. The impulse leg follows that rate
//! exactly (Eq 2 with the rate as its target, in place of Eq 5's bias and restitution); the
//! spring-damper leg (Eq 1) compresses on a spring of one dimensionless stiffness at every
//! speed ([`RUNNING_SPRING_STIFFNESS`], as people's leg), and in the extension its target
//! length is set to give the force of the same ramp (the push-off). The last stance of a run (the gait no longer running)
//! plans no flight and ends low enough for the swing foot to reach its foothold: the walking
//! stages then land it at once.

use core::f64::consts::PI;

use glam::DVec3;

use super::controller::{GaitChange, Transition};
use super::shared::{horizontal, Desired};
use super::state::{FootContact, Gait, GaitPhase, RunCycle, RunExtension, Side};
use super::{Character, StepContext, StepOutput};

impl Character {
    /// The first running stance, from a standing (or walking) double support: a foot (the trailing one while walking) lifts, and the
    /// other starts a running stance from its leg's rate now. `false` (nothing done) in
    /// single support (the walking stages carry on to the touchdown) or with no foot down.
    pub(super) fn start_running(&mut self, ctx: &StepContext, out: &mut StepOutput) -> bool {
        let (_, n) = self.stance_sides();
        let stance = match n {
            // Single support while walking: the swing foot, already aimed at the running
            // neutral point (`move_running_foot`), lands there as soon as its leg reaches
            // it with the body coming down, as from a flight, and the run starts on it,
            // compressing from that landing; the walking stance foot lifts. (A walking
            // touchdown first lands it the walking way: `start_running_at_touchdown`.)
            1 => return self.land_walking_swing_for_running(ctx, out),
            2 => {
                let trailing = match self.state.phase {
                    GaitPhase::Stepping { swing } => swing,
                    _ => {
                        // The foot farther behind along the command lifts.
                        let dir = horizontal(self.state.desired_velocity_mps).normalize_or_zero();
                        let along = |s: Side| self.state.feet[s.index()].pos_world.dot(dir);
                        if along(Side::Left) <= along(Side::Right) {
                            Side::Left
                        } else {
                            Side::Right
                        }
                    }
                };
                self.running_lift_off(ctx, trailing, out);
                trailing.other()
            }
            _ => return false,
        };
        self.start_running_stance(stance);
        true
    }

    /// The last walking swing before a run, in single support with the gait running: its
    /// foot lands on its running foothold once the leg at rest length reaches it with the
    /// body coming down, the walking stance foot lifts, and the first running stance starts
    /// on the new foot. Returns whether it landed.
    fn land_walking_swing_for_running(&mut self, ctx: &StepContext, out: &mut StepOutput) -> bool {
        let GaitPhase::Stepping { swing } = self.state.phase else {
            return false;
        };
        let stance = swing.other();
        if self.state.feet[swing.index()].contact != FootContact::Swing
            || self.state.feet[stance.index()].contact != FootContact::Stance
            || self.state.body.vel.y >= 0.0
        {
            return false;
        }
        let l0 = self.params.leg_rest_length_m;
        let mut target = self.state.feet[swing.index()].swing_target;
        target.y = ctx.surface.at(target.x, target.z).height_m;
        let hip = self.hip(swing) + self.state.body.vel * ctx.dt_s;
        if (hip - target).length() > l0 {
            return false;
        }
        self.touch_down(ctx, swing, target, out);
        self.running_lift_off(ctx, stance, out);
        self.start_running_stance(swing);
        true
    }

    /// After the walking stages' part of stage 4: when the gait is running but no running
    /// cycle is under way yet and a walking swing foot has just landed (`steps_before`: the
    /// touchdown count at the start of the stage), the run starts on the new stance leg,
    /// compressing from its landing, and the trailing foot, if still down, lifts.
    pub(super) fn start_running_at_touchdown(
        &mut self,
        ctx: &StepContext,
        steps_before: u32,
        out: &mut StepOutput,
    ) {
        if self.gait_change() != GaitChange::IntoRun || self.state.steps == steps_before {
            return;
        }
        if let GaitPhase::Stepping { swing: trailing } = self.state.phase {
            let leading = trailing.other();
            if self.state.feet[leading.index()].contact != FootContact::Stance {
                return;
            }
            if self.state.feet[trailing.index()].contact == FootContact::Stance {
                self.running_lift_off(ctx, trailing, out);
            }
            self.start_running_stance(leading);
        }
    }

    /// Starts the running stance of the foot on `stance` (just landed, or carrying the body
    /// when the run starts): the virtual spring compresses from the leg's shortening rate
    /// now, for the contact time of the commanded speed.
    fn start_running_stance(&mut self, stance: Side) {
        let (_, contact_s) = self.running_cycle_s();
        let rate = self.leg_rate(stance);
        let cycle = RunCycle {
            stance_time_s: 0.0,
            contact_time_s: contact_s,
            touchdown_rate_mps: (-rate).max(0.0),
            extension: None,
        };
        self.transition(Transition::RunningStanceStarts { stance, cycle });
        self.state.feet[stance.index()].leg_target_length_m = self.params.leg_rest_length_m;
    }

    /// One step of a running stance on `stance`: from mid-stance the extension is planned
    /// again every step; once the leg has extended the foot lifts and the body flies. When
    /// the gait is no longer running the extension plans no flight (the body leaves the
    /// stance level, as at the end of a walking step) and, extended, the walking stages take
    /// the character over with the swing foot landing. Returns whether the running stages
    /// still run the gait.
    pub(super) fn continue_running_stance(
        &mut self,
        ctx: &StepContext,
        stance: Side,
        out: &mut StepOutput,
    ) -> bool {
        let l0 = self.params.leg_rest_length_m;
        self.state.run.stance_time_s += ctx.dt_s;
        let run = self.state.run;
        let length = self.leg_geometry(stance).length;
        let mid_stance = run.stance_time_s + ctx.dt_s >= 0.5 * run.contact_time_s;
        // A stop (no command) from a run whose body already moves at a walk: the walking
        // stages take over at once, wherever the stance is (`walking_stop_takes_over`).
        if self.walking_stop_takes_over() {
            self.hand_running_stance_to_walking(stance);
            return false;
        }
        if let Some(e) = run.extension {
            let extended = length >= e.end_length_m - LIFT_OFF_LENGTH_TOLERANCE_SHARE * l0;
            let overdue = run.stance_time_s >= MAX_STANCE_SHARE_OF_CONTACT * run.contact_time_s;
            // The walking stages take over a body that leaves the stance no faster upward
            // than a walking step starts its vault, with the swing foot's foothold in reach
            // (it lands at once); one rising fast (its extension was planned for a flight)
            // or out of reach runs one flight more.
            let vaulting = self.leaves_the_stance_at_a_vault();
            let swing = stance.other();
            if (extended || overdue)
                && self.gait_change() == GaitChange::OutOfRun
                && vaulting
                && (self.body_moves_at_a_walk()
                    || self.reachable_foothold(ctx, swing, false).is_some())
            {
                self.hand_running_stance_to_walking(stance);
                return false;
            }
            if extended || overdue {
                self.running_lift_off(ctx, stance, out);
                self.state.phase = GaitPhase::Flight;
                return true;
            }
        }
        if mid_stance {
            let start_s = run.extension.map_or(run.stance_time_s, |e| e.start_s);
            let e = self.plan_running_extension(ctx, stance, start_s);
            self.state.run.extension = Some(e);
            if let Some(gains) = self.running_spring_gains() {
                let target = self.running_spring_target_length(ctx, stance, e, gains);
                self.state.feet[stance.index()].leg_target_length_m = target;
            }
        }
        true
    }

    /// Whether the body's horizontal speed is a walk's: its Froude number at most
    /// [`Gait::FASTEST_WALK_FROUDE`]. A run slowed that far hands over at its stance's end
    /// even with the swing foot's foothold out of reach (the walking swing plans it, with the
    /// no-crossing rule and its quick step): running on, it ran at 0.4-0.6 m/s for up to 2 s
    /// with running swings and fell (seed 186 of the command soak, and 8 of seeds 0-5999).
    fn body_moves_at_a_walk(&self) -> bool {
        let v = horizontal(self.state.body.vel).length() / self.model.natural_speed_mps;
        v * v <= Gait::FASTEST_WALK_FROUDE
    }

    /// Whether the body rises no faster than a walking step starts its vault
    /// ([`MAX_HANDOVER_RISE_SHARE`]): the walking stages may take it over.
    fn leaves_the_stance_at_a_vault(&self) -> bool {
        self.state.body.vel.y <= MAX_HANDOVER_RISE_SHARE * self.model.natural_speed_mps
    }

    /// Whether a stop from a run hands over to walking now, at any point of a running stance:
    /// the label standing (no command), the body at a walk ([`Self::body_moves_at_a_walk`])
    /// and not rising fast. A person stopping from a run walks the last steps. Waiting for
    /// the extension, the stance's stopping ankle (which brings the body over a single
    /// stance foot) pulled the body sideways over the narrow running foothold for up to
    /// half a second, and the next foot landed across its line: from 2.5 m/s on a 1 m
    /// leg the feet ended crossed, 0.31 m. Not for a slowing to a walk, whose label may
    /// turn back to running within a stance (the stairs' limit ahead): there the hand-over
    /// waits for the stance's end.
    fn walking_stop_takes_over(&self) -> bool {
        self.state.gait == Gait::Standing
            && self.gait_change() == GaitChange::OutOfRun
            && self.body_moves_at_a_walk()
            && self.leaves_the_stance_at_a_vault()
    }

    /// The walking stages take over at the end of a running stance that planned no flight
    /// (the gait has stopped being running): the stance leg, extended, holds its rest
    /// length, and the swing foot's swing is over, so the walking gait lands it on its
    /// foothold (as far as the leg reaches) this step.
    fn hand_running_stance_to_walking(&mut self, stance: Side) {
        self.transition(Transition::RunHandsOverToWalking);
        self.state.feet[stance.index()].leg_target_length_m = self.params.leg_rest_length_m;
        let f = &mut self.state.feet[stance.other().index()];
        f.swing_duration_s = f.swing_time_s;
    }

    /// The extension of the stance on `stance` (begun at stance time `start_s`), planned
    /// again from the leg's length and rate now: the leg reaches its rest length with the
    /// lengthening rate that gives the body, at the predicted lift-off geometry (the hip
    /// carried on at its horizontal velocity now, at height `h_lo`), the vertical speed
    /// `g t_f / 2 + (h_td - h_lo) / t_f` that lands after the planned flight `t_f` at the
    /// next touchdown's hip height `h_td`; the rate ramps evenly to it, which sets the time
    /// left.
    fn plan_running_extension(
        &self,
        ctx: &StepContext,
        stance: Side,
        start_s: f64,
    ) -> RunExtension {
        let l0 = self.params.leg_rest_length_m;
        let (_, contact_s) = self.running_cycle_s();
        let flight_s = self.running_flight_s();
        let geo = self.leg_geometry(stance);
        let rate_now = self.leg_rate(stance);
        let v_h = horizontal(self.state.body.vel);
        let foot = horizontal(self.state.feet[stance.index()].pos_world);
        let swing_target = horizontal(self.state.feet[stance.other().index()].swing_target);
        // The length the leg extends to: its rest length, or, ending the run (no flight),
        // the length that leaves the hip low enough for the swing foot to reach its foothold
        // at the end (the walking stages land it there at once).
        let end_length = |left_s: f64| {
            if flight_s > 0.0 {
                return l0;
            }
            let hip_h = horizontal(geo.hip) + v_h * left_s;
            let reach_sq = l0 * l0 - (swing_target - hip_h).length_squared();
            let height = reach_sq.max(0.0).sqrt() - HANDOVER_REACH_MARGIN_SHARE * l0;
            let behind_sq = (hip_h - foot).length_squared();
            // Never shorter than the leg is now, never past its rest length (a leg already
            // past it ends there: `clamp` with the bounds crossed would panic).
            (behind_sq + height * height)
                .sqrt()
                .clamp(geo.length.min(l0), l0)
        };
        // The hip's height at the next touchdown: the leg at rest length reaching the swing
        // foot's foothold (as stage 8 aims it) from the hip carried on to the touchdown.
        let touchdown_height = |left_s: f64| {
            let hip_td = horizontal(geo.hip) + v_h * (left_s + flight_s);
            let ahead_sq = (swing_target - hip_td).length_squared();
            (l0 * l0 - ahead_sq).max(0.0).sqrt()
        };
        let min_rate = MIN_LIFT_OFF_RATE_SHARE * self.model.natural_speed_mps;
        // The stance ends by its planned contact time (or soon after, when it is already
        // past it): a leg still short then extends faster, and the higher flight that
        // follows brings the body back up to its running height.
        let run = &self.state.run;
        let latest_s = (run.contact_time_s - run.stance_time_s)
            .max(MIN_EXTENSION_SHARE_OF_CONTACT * run.contact_time_s);
        let mut left_s = 0.5 * contact_s;
        let mut rate = min_rate;
        let mut end_length_m = l0;
        // The lift-off geometry depends on the time left and the time left on the rate: a
        // few fixed-point passes.
        for _ in 0..3 {
            end_length_m = end_length(left_s);
            let to_extend = (end_length_m - geo.length).max(0.0);
            let hip_h = horizontal(geo.hip) + v_h * left_s - foot;
            let up = (end_length_m * end_length_m - hip_h.length_squared())
                .max(0.01 * l0 * l0)
                .sqrt();
            let n_lift = (hip_h + DVec3::Y * up).normalize();
            // The vertical speed that lands at the touchdown height after the flight
            // (level with the lift-off: g t_f / 2); none for a stance that plans no flight.
            let rise_mps = if flight_s > 0.0 {
                0.5 * ctx.g * flight_s + (touchdown_height(left_s) - up) / flight_s
            } else {
                0.0
            };
            let v_lift = v_h + DVec3::Y * rise_mps;
            rate = v_lift.dot(n_lift).max(min_rate);
            left_s = (2.0 * to_extend / (rate + rate_now.max(0.0))).clamp(ctx.dt_s, latest_s);
            // Held to the latest end: the rate that covers what is left in that time.
            rate = rate.max(2.0 * to_extend / left_s - rate_now.max(0.0));
        }
        // The rate this step ends with: an even ramp from the rate now to the lift-off rate
        // over the time left.
        let ramp = (ctx.dt_s / left_s).min(1.0);
        RunExtension {
            start_s,
            end_length_m,
            duration_s: self.state.run.stance_time_s - start_s + left_s,
            lift_off_rate_mps: rate,
            step_rate_mps: rate_now + (rate - rate_now) * ramp,
        }
    }

    /// The rigid stance leg's target length rate (m/s, positive lengthening) at the end of
    /// this step, for Eq 2: the virtual spring's compression `-v_td cos(pi t / t_c)`, then
    /// the extension's ramp, never past the toe's reach (rest length and heel rise) within
    /// the step (`length`: the leg's length now, m).
    pub(super) fn running_leg_rate_target(&self, ctx: &StepContext, length: f64) -> f64 {
        let run = &self.state.run;
        let t = run.stance_time_s + ctx.dt_s;
        let rate = match run.extension {
            None => -run.touchdown_rate_mps * libm::cos(PI * t / run.contact_time_s).max(0.0),
            Some(e) => e.step_rate_mps,
        };
        // The last step of the extension may carry the leg past its rest length, onto the
        // toe (the heel's rise), so it leaves the ground at the planned rate.
        rate.min((self.toe_reach_m() - length) / ctx.dt_s)
    }

    /// The spring-damper leg's gains in a running stance, Eq 1's `leg::spring_damper_gains`
    /// (stiffness `k_s`, N/m, and damping `k_d`, N s/m), compiled in
    /// `CharacterModel::running_spring`: the dimensionless stiffness
    /// [`RUNNING_SPRING_STIFFNESS`] at every speed, at the leg's own damping ratio (at most
    /// [`MAX_RUNNING_DAMPING_RATIO`]). `None` for rigid legs.
    pub(super) fn running_spring_gains(&self) -> Option<(f64, f64)> {
        self.model.running_spring.map(|s| (s.k_s, s.k_d))
    }

    /// The spring-damper leg's target length (m) in the extension: the length whose spring
    /// gives, over this step, the force that takes the leg's length rate from what it is now
    /// (carried on by gravity and the leg's rotation alone) to the extension's ramp rate at
    /// the end of the step, as the rigid leg's impulse does; at least the length now (a
    /// spring leg only pushes) and at most [`MAX_SPRING_TARGET_SHARE`] of the rest length
    /// (the target is the spring's rest length as the push-off sets it, not a length the leg
    /// reaches: it lifts off at its rest length).
    fn running_spring_target_length(
        &self,
        ctx: &StepContext,
        stance: Side,
        e: RunExtension,
        (k_s, k_d): (f64, f64),
    ) -> f64 {
        let l0 = self.params.leg_rest_length_m;
        let m = self.params.mass_kg;
        let geo = self.leg_geometry(stance);
        let v_hip = self.state.body.velocity_at(geo.hip);
        let rate = v_hip.dot(geo.n);
        // d/dt (v . n) with no leg force: gravity along the leg and the rotation's
        // centripetal term |v_t|^2 / l.
        let across_sq = (v_hip.length_squared() - rate * rate).max(0.0);
        let drift = (-ctx.g * geo.n.y + across_sq * geo.inv_length) * ctx.dt_s;
        let force = (m * (e.step_rate_mps - rate - drift) / ctx.dt_s).max(0.0);
        // The spring's force at mid-step, the leg having lengthened by half a step's rate.
        let target = geo.length + (force + k_d * rate) / k_s + 0.5 * rate.max(0.0) * ctx.dt_s;
        let max_target_m = MAX_SPRING_TARGET_SHARE * l0;
        target.clamp(geo.length.min(max_target_m), max_target_m)
    }

    /// One step of a running flight: the foot that has swung longer lands when its leg,
    /// at rest length, reaches its planned foothold with the body coming down (or, if it
    /// never does, when its swing is long overdue, as close as the leg reaches), and its
    /// running stance starts.
    pub(super) fn continue_running_flight(&mut self, ctx: &StepContext, out: &mut StepOutput) {
        let l0 = self.params.leg_rest_length_m;
        let next = self.next_running_touchdown();
        let f = self.state.feet[next.index()];
        let mut target = f.swing_target;
        target.y = ctx.surface.at(target.x, target.z).height_m;
        let hip = self.hip(next) + self.state.body.vel * ctx.dt_s;
        let reaches = (hip - target).length() <= l0;
        let landing = if self.state.body.vel.y < 0.0 && reaches {
            Some(target)
        } else if f.swing_time_s >= OVERDUE_SWING_SHARE * f.swing_duration_s {
            self.reachable_foothold(ctx, next, true)
        } else {
            None
        };
        if let Some(target) = landing {
            self.touch_down(ctx, next, target, out);
            self.start_running_stance(next);
        }
    }

    /// In a running flight, the foot that lands next: the one that has swung longer.
    fn next_running_touchdown(&self) -> Side {
        let [l, r] = &self.state.feet;
        if l.swing_time_s >= r.swing_time_s {
            Side::Left
        } else {
            Side::Right
        }
    }

    /// A running foot leaves the ground for its swing (the end of a stance, or the trailing
    /// foot when a run starts from double support).
    fn running_lift_off(&mut self, ctx: &StepContext, side: Side, out: &mut StepOutput) {
        let (step_s, _) = self.running_cycle_s();
        self.start_swing(ctx, side, 2.0 * step_s, out);
    }

    /// Stage 8 for a swing foot of a running cycle: its foothold is re-planned at the
    /// predicted touchdown (Raibert's neutral point: the hip's ground point there, ahead by
    /// half the expected contact time at the body's velocity, plus a gain on the velocity
    /// error to the command), and the foot arcs toward it to arrive at that time. Returns the leg's
    /// length, m.
    pub(super) fn move_running_foot(
        &mut self,
        ctx: &StepContext,
        side: Side,
        v_cmd: Desired,
    ) -> f64 {
        let l0 = self.params.leg_rest_length_m;
        let (step_s, contact_s) = self.running_cycle_s();
        let v_h = horizontal(self.state.body.vel);
        let gain_s = RAIBERT_SPEED_GAIN * self.model.natural_time_s;
        let ahead = v_h * (0.5 * self.expected_contact_s(contact_s)) + (v_h - v_cmd.vel) * gain_s;
        let ahead = ahead.clamp_length_max(RAIBERT_MAX_AHEAD_SHARE * l0);
        let to_touchdown_s = self.time_to_running_touchdown(ctx, side, ahead, step_s);
        let hip = self.hip(side);
        let aim = horizontal(hip) + v_h * to_touchdown_s + ahead;
        let target = DVec3::new(aim.x, ctx.surface.height(aim.x, aim.z), aim.z);
        let clearance = RUN_SWING_CLEARANCE_SHARE * l0;
        let f = &mut self.state.feet[side.index()];
        f.swing_target = target;
        f.swing_time_s += ctx.dt_s;
        f.swing_duration_s = f.swing_time_s + to_touchdown_s.max(ctx.dt_s);
        let tau = (f.swing_time_s / f.swing_duration_s).min(1.0);
        let s = tau * tau * (3.0 - 2.0 * tau);
        let start = f.swing_start;
        let mut p = start + (target - start) * s;
        p.y = start.y + (target.y - start.y) * s + 4.0 * tau * (1.0 - tau) * clearance;
        p.y = p.y.max(ctx.surface.height(p.x, p.z) + 0.01);
        let d = p - hip;
        if d.length_squared() > l0 * l0 {
            p = hip + d * (l0 / d.length());
        }
        f.pos_world = p;
        (hip - p).length()
    }

    /// The contact time the next running stance is expected to last, s: the one in progress
    /// as now planned, or in a flight the last one's (the neutral point is half of it at the
    /// body's speed; a stance that lasts otherwise than planned would make the neutral point
    /// of the plan speed the body up or slow it down). `planned_s`: the cycle's contact time,
    /// before any stance.
    fn expected_contact_s(&self, planned_s: f64) -> f64 {
        let run = &self.state.run;
        match (self.state.phase, run.extension) {
            _ if !self.running() => planned_s,
            (GaitPhase::Flight, _) if run.stance_time_s > 0.0 => run.stance_time_s,
            (GaitPhase::Stepping { .. }, Some(e)) => e.start_s + e.duration_s,
            (GaitPhase::Stepping { .. }, None) => run.contact_time_s,
            _ => planned_s,
        }
    }

    /// Time to the touchdown of the running swing foot on `side`, s: in a stance, what is
    /// left of it and the planned flight (the other foot's, a stance and a flight later);
    /// in a flight, when the hip falls to the height at which the leg at rest length reaches
    /// `ahead` (m, horizontal) in front of it (a stance and a flight later for the foot that
    /// lands second).
    fn time_to_running_touchdown(
        &self,
        ctx: &StepContext,
        side: Side,
        ahead: DVec3,
        step_s: f64,
    ) -> f64 {
        let flight_s = self.running_flight_s();
        let run = &self.state.run;
        let stance_left_s = match run.extension {
            Some(e) => e.start_s + e.duration_s - run.stance_time_s,
            None => run.contact_time_s - run.stance_time_s,
        }
        .max(0.0);
        // The last walking swing before a run (`land_walking_swing_for_running`) lands, as
        // from a flight, when the hip comes down to its reach.
        let running = self.running();
        let last_walking_swing =
            !running && matches!(self.state.phase, GaitPhase::Stepping { swing } if swing == side);
        match self.state.phase {
            GaitPhase::Stepping { swing } if swing == side && running => stance_left_s + flight_s,
            _ if last_walking_swing || self.state.phase == GaitPhase::Flight => {
                let l0 = self.params.leg_rest_length_m;
                let hip = self.hip(side);
                let ground = ctx.surface.height(hip.x + ahead.x, hip.z + ahead.z);
                let height_td = (l0 * l0 - ahead.length_squared()).max(0.0).sqrt();
                let vy = self.state.body.vel.y;
                let drop = hip.y - ground - height_td;
                let falling_s = (vy + (vy * vy + 2.0 * ctx.g * drop).max(0.0).sqrt()) / ctx.g;
                let first = falling_s.max(0.0);
                if last_walking_swing || side == self.next_running_touchdown() {
                    first
                } else {
                    first + step_s
                }
            }
            _ => stance_left_s + flight_s + step_s,
        }
    }

    /// The load the running stance plans for its leg now, in body weights: the virtual
    /// spring's half sine `(pi/2) (T / t_c) sin(pi t / t_c)` (`T` the step, `t_c` the
    /// planned contact, `t` the stance time), whose impulse over the contact carries the body
    /// weight over the step; zero at the landing and after the planned contact.
    pub(super) fn running_stance_load_body_weights(&self) -> f64 {
        let (step_s, _) = self.running_cycle_s();
        let run = &self.state.run;
        if run.contact_time_s <= 0.0 {
            return 0.0;
        }
        // The half sine runs over the stance as now planned: an extension cut short (the
        // gait turned to walking, the stance ends at once) ends the load with it, or the
        // ankle pushed a foot whose leg went slack.
        let contact_s = run
            .extension
            .map_or(run.contact_time_s, |e| e.start_s + e.duration_s)
            .max(run.stance_time_s.min(run.contact_time_s));
        let phase = (run.stance_time_s / contact_s).clamp(0.0, 1.0);
        0.5 * PI * (step_s / run.contact_time_s) * libm::sin(PI * phase)
    }

    /// The running cycle at the commanded speed: (step duration `T`, contact time `t_c`), s.
    /// `T` is Alexander's (`planner::steady_step_duration_s`, as walking's), `t_c` people's
    /// contact time at the speed ([`planned_contact_s`]); the flight is the rest.
    pub(super) fn running_cycle_s(&self) -> (f64, f64) {
        let t = &self.cache.timing;
        let speed_natural = t.desired_speed_mps / self.model.natural_speed_mps;
        let contact_s =
            planned_contact_s(speed_natural, self.model.natural_time_s, t.steady_step_s);
        (t.steady_step_s, contact_s)
    }

    /// The flight the running cycle plans after this stance, s: the step less the stance's
    /// expected contact time (so the cadence is the step's, whatever the stance lasts),
    /// within [`MIN_FLIGHT_SHARE_OF_STEP`, `MAX_FLIGHT_SHARE_OF_STEP`] of the step, while
    /// the gait is running; none once it is not (the last stance before walking).
    fn running_flight_s(&self) -> f64 {
        if self.gait_change() != GaitChange::OutOfRun {
            let (step_s, contact_s) = self.running_cycle_s();
            (step_s - self.expected_contact_s(contact_s)).clamp(
                MIN_FLIGHT_SHARE_OF_STEP * step_s,
                MAX_FLIGHT_SHARE_OF_STEP * step_s,
            )
        } else {
            0.0
        }
    }

    /// The stance leg's length rate on `side`, m/s (positive lengthening): the hip's velocity
    /// along the leg, the ground still.
    fn leg_rate(&self, side: Side) -> f64 {
        let geo = self.leg_geometry(side);
        self.state.body.velocity_at(geo.hip).dot(geo.n)
    }
}

/// The running stance's planned contact time, s: people's at the commanded speed,
/// [`CONTACT_TIME_AT_REFERENCE_NATURAL`] natural times `sqrt(l / g)` at
/// [`CONTACT_REFERENCE_SPEED_NATURAL`] (3 m/s for a 1 m leg), shorter in proportion to the
/// dimensionless speed `v / sqrt(g l)` to the power [`CONTACT_TIME_SPEED_EXPONENT`], and
/// within [`MIN_CONTACT_SHARE_OF_STEP`, `MAX_CONTACT_SHARE_OF_STEP`] of the step `step_s`
/// (the rest of the step is flight).
fn planned_contact_s(speed_natural: f64, natural_time_s: f64, step_s: f64) -> f64 {
    let ratio =
        speed_natural.max(SLOWEST_CONTACT_LAW_SPEED_NATURAL) / CONTACT_REFERENCE_SPEED_NATURAL;
    let contact_s = CONTACT_TIME_AT_REFERENCE_NATURAL
        * natural_time_s
        * libm::pow(ratio, -CONTACT_TIME_SPEED_EXPONENT);
    contact_s.clamp(
        MIN_CONTACT_SHARE_OF_STEP * step_s,
        MAX_CONTACT_SHARE_OF_STEP * step_s,
    )
}

/// 3 m/s for a 1 m leg, in units of `sqrt(g l)`: where [`CONTACT_TIME_AT_REFERENCE_NATURAL`]
/// is taken.
const CONTACT_REFERENCE_SPEED_NATURAL: f64 = 0.958;

/// The slowest speed the contact law is followed to, in units of `sqrt(g l)` (2.5 m/s for
/// a 1 m leg, the slowest of its data): slower runs (the run-walk transition's band, down to
/// Froude 0.42) keep its contact time, so the last stances before walking do not land
/// farther ahead (a longer contact, extrapolated, slipped the stance foot in the hand-over).
const SLOWEST_CONTACT_LAW_SPEED_NATURAL: f64 = 0.798;

/// People's contact time at 3 m/s, 0.25-0.30 s (Novacheck 1998; Dicharry 2010), for a hip
/// height of about 0.9-1.0 m: 0.27 s of a 1 m leg's natural time 0.319 s.
const CONTACT_TIME_AT_REFERENCE_NATURAL: f64 = 0.846;

/// How the contact time shortens with speed, `t_c ~ v^-0.7`: people's 0.29-0.32 s at
/// 2.5 m/s, 0.27 at 3, 0.24 at 3.5 and 0.21-0.23 s at 4 m/s (Weyand et al. 2000; Morin et al.
/// 2005; Dicharry 2010).
const CONTACT_TIME_SPEED_EXPONENT: f64 = 0.7;

/// The shortest and the longest contact planned, as shares of the step (a sprint's duty
/// factor is about 0.25; the slowest run's about 0.4).
const MIN_CONTACT_SHARE_OF_STEP: f64 = 0.5;
const MAX_CONTACT_SHARE_OF_STEP: f64 = 0.8;

/// The largest force a running rigid leg passes, in body weights (the virtual spring's peak
/// is about `pi/2 T/t_c`, 2.4 at a contact of 0.65 of the step): above it the leg yields.
pub(super) const RUNNING_LEG_FORCE_BODY_WEIGHTS: f64 = 3.5;

/// Raibert's gain on the velocity error in the foothold, in units of the leg's natural time
/// `sqrt(l/g)` (0.1 s for a 1 m leg: 10 cm farther ahead per 1 m/s too fast).
const RAIBERT_SPEED_GAIN: f64 = 0.3;

/// The farthest a running foothold lands ahead of the hip, as a share of the leg.
const RAIBERT_MAX_AHEAD_SHARE: f64 = 0.7;

/// The swing foot's apex clearance while running, as a share of the leg.
const RUN_SWING_CLEARANCE_SHARE: f64 = 0.15;

/// A running leg within this share of its rest length has extended: it lifts off.
const LIFT_OFF_LENGTH_TOLERANCE_SHARE: f64 = 1e-3;

/// A running stance lasting this many planned contact times lifts off whatever the leg.
const MAX_STANCE_SHARE_OF_CONTACT: f64 = 2.0;

/// A running swing this many times its planned duration lands as close as the leg reaches.
const OVERDUE_SWING_SHARE: f64 = 1.5;

/// The shortest flight planned, as a share of the step (a stance that lasted long flies at
/// least this much, and higher, to regain the running height).
const MIN_FLIGHT_SHARE_OF_STEP: f64 = 0.2;

/// The longest flight planned, as a share of the step (people run with at most about 40%).
const MAX_FLIGHT_SHARE_OF_STEP: f64 = 0.4;

/// The running spring's largest damping ratio: a walking leg damped more still bounces when
/// it runs.
pub(crate) const MAX_RUNNING_DAMPING_RATIO: f64 = 0.9;

/// The running spring's dimensionless stiffness `k_s l / (m g)` (Eq 1's `k_s`; 6.9 kN/m for
/// 70 kg on a 1 m leg). People keep their leg's stiffness nearly the same at every running
/// speed (Farley, Glasheen & McMahon 1993; McMahon & Cheng 1990) and shorten the contact by
/// sweeping the leg through a larger angle. With the push-off's target lengthening on top
/// the leg measures, as people's is measured (peak force over the compression), 15-22 (10-15
/// kN/m) at 2.5-4 m/s (tests/running_leg.rs), people's 7-20 kN/m. 8-14 tried: 8 compressed
/// to 0.83 with 10-12 cm of excursion at the slowest runs, 11 and above ran over 3.4 body
/// weights and a 200 steps/min cadence at the fastest.
pub(crate) const RUNNING_SPRING_STIFFNESS: f64 = 10.0;

/// The longest target of a running spring leg's push-off, as a share of its rest length.
const MAX_SPRING_TARGET_SHARE: f64 = 1.3;

/// How far below the reach of the swing foot's foothold the hip ends a run's last stance,
/// as a share of the leg.
const HANDOVER_REACH_MARGIN_SHARE: f64 = 0.01;

/// The fastest rise (share of `sqrt(g l)`) at the end of a running stance that the walking
/// stages take over from (a faster one flies first): about the rise a brisk walking step
/// starts its vault with (0.3-0.5 m/s at 2 m/s for a 1 m leg), so a spring leg's last
/// stance, which leaves rising a little, does not fly on.
const MAX_HANDOVER_RISE_SHARE: f64 = 0.25;

/// The shortest extension planned, as a share of the contact time (a stance already past
/// its contact time still extends over this much).
const MIN_EXTENSION_SHARE_OF_CONTACT: f64 = 0.25;

/// The slowest lift-off rate planned, as a share of `sqrt(g l)`.
const MIN_LIFT_OFF_RATE_SHARE: f64 = 0.1;
