//! The fall: when recovery fails the body topples about the feet still on the ground, the
//! way the push and its momentum take it. The direction is that of the capture point
//! (the CoM plus its velocity over the pendulum's natural frequency) from the support, so
//! a push's momentum and the lean both count. Forward and to the sides the body rotates as
//! a rigid body about the support, an inverted pendulum (`lean'' = g r sin(lean) / (r^2 +
//! k^2)`, r the support-to-CoM distance, k the body's radius of gyration), until a body
//! point reaches the surface. Backward the knees buckle: the pelvis drops to the ground
//! behind the feet into a sit, and with momentum left (faster than `SIT_ROLL_SPEED_MPS`)
//! the trunk rolls back onto the ground as a pendulum about the pelvis. With no foot down
//! the body is ballistic until a foot or a body point reaches the surface.

use glam::DVec3;

use super::get_up::{blend, rest_key, smoothstep, LYING_PELVIS_HEIGHT};
use super::lying::clearance_lift;
use super::{FallKind, FallSegment, LyingPose};
use crate::body::quat_from_rotation_vector;
use crate::character::controller::Transition;
use crate::character::state::{FootContact, Side};
use crate::character::{Character, StepContext};

/// `cos(45 degrees)`: a fall within 45 degrees of the way the character faced is forward
/// (or backward); beyond, to a side.
const FORWARD_SECTOR_COS: f64 = core::f64::consts::FRAC_1_SQRT_2;

/// The horizontal speed (m/s) above which a backward fall rolls onto the back after the sit;
/// below it the character stays sitting (a slow sit-down carries too little momentum).
const SIT_ROLL_SPEED_MPS: f64 = 0.4;

/// Smallest lean rate a topple starts with, rad/s: a body that failed its recovery at rest
/// on the edge of its support still goes over.
const MIN_TOPPLE_RATE_RPS: f64 = 0.3;

/// How far behind the feet the pelvis lands in a backward fall, in leg rest lengths (the
/// thigh's length: the knees fold over the feet).
const SIT_BEHIND_FEET: f64 = 0.45;

/// The share of gravity the pelvis drops with while the knees buckle (the legs brake the
/// sit).
const BUCKLE_GRAVITY_FRACTION: f64 = 0.6;

/// The trunk's lean when the pelvis reaches the ground in a backward fall, degrees back
/// from the vertical (the sitting rest pose's).
const SIT_LEAN_DEG: f64 = 20.0;

/// Distance from the pelvis to the trunk's centre of mass rolling back, in leg lengths.
const TRUNK_RADIUS: f64 = 0.3;

/// How far ahead of the shoulders, along the fall, the hands reach for the ground, in leg
/// rest lengths.
const HAND_REACH_AHEAD: f64 = 0.3;

/// A topple leaning past this (rad, about 110 degrees) with no body point on the surface
/// has nothing under it: it goes on ballistic.
const TOPPLE_LIMIT_RAD: f64 = 1.9;

/// Below this, the pelvis over the ground is low enough that a push while getting up
/// lays the body straight down (kneeling, on hands and knees), in leg rest lengths;
/// above it the body topples about its feet.
const KNOCKED_TOPPLE_HEIGHT: f64 = 0.6;

impl Character {
    /// The fall test fired (or a push knocked the character down while it stood up): the
    /// fall begins, about the feet on the ground or, with none, ballistic.
    pub(in crate::character) fn begin_fall(&mut self, ctx: &StepContext) {
        self.state.fall.falls += 1;
        self.start_fall_motion(ctx);
    }

    /// Chooses the fall's kind and starts its first motion (the fall counter untouched).
    fn start_fall_motion(&mut self, ctx: &StepContext) {
        let l = self.params.leg_rest_length_m;
        let b = self.state.body;
        let (sides, n) = self.stance_sides();
        let facing = {
            let z = b.orientation * DVec3::Z;
            let h = DVec3::new(z.x, 0.0, z.z);
            if h.length_squared() > 1e-12 {
                h.normalize()
            } else {
                DVec3::new(
                    libm::sin(self.state.heading_rad),
                    0.0,
                    libm::cos(self.state.heading_rad),
                )
            }
        };
        let f = &mut self.state.fall;
        f.start_pos_world = b.pos;
        f.start_orientation = b.orientation;
        f.start_feet_world = self.state.feet.map(|ft| ft.pos_world);
        f.time_in_state_s = 0.0;
        if n == 0 {
            for side in Side::BOTH {
                let hip = self.hip_pos_world(side);
                let ft = &mut self.state.feet[side.index()];
                ft.contact = FootContact::Flight;
                ft.flight_offset_body = b.orientation.inverse() * (ft.pos_world - hip);
            }
            let d = DVec3::new(b.vel.x, 0.0, b.vel.z).normalize_or(facing);
            self.state.fall.segment = FallSegment::Airborne;
            self.state.fall.direction = d;
            let kind = self.backward_kind(self.fall_kind_of(facing, d), b.vel);
            self.transition(Transition::Falls { kind });
            return;
        }
        let mut pivot = DVec3::ZERO;
        for &side in &sides[..n] {
            pivot += self.state.feet[side.index()].pos_world;
        }
        pivot /= n as f64;
        let omega = libm::sqrt(ctx.g / l);
        let capture = b.pos + b.vel / omega - pivot;
        let d = DVec3::new(capture.x, 0.0, capture.z).normalize_or(facing);
        // The capture point's way from the support; backward, the speed picks a roll.
        let kind = self.backward_kind(self.fall_kind_of(facing, d), b.vel);
        let fm = &mut self.state.fall;
        fm.pivot_world = pivot;
        fm.direction = d;
        match kind {
            FallKind::Backward | FallKind::Sit => {
                let sit = pivot - facing * (SIT_BEHIND_FEET * l);
                let at = ctx.surface.at(sit.x, sit.z);
                fm.place_origin_world = DVec3::new(sit.x, at.height_m, sit.z);
                fm.place_forward = facing;
                fm.place_normal = at.normal;
                let drop = (b.pos.y - at.height_m - LYING_PELVIS_HEIGHT * l).max(0.05 * l);
                fm.segment_duration_s = libm::sqrt(2.0 * drop / (ctx.g * BUCKLE_GRAVITY_FRACTION));
                fm.segment = FallSegment::Buckle;
            }
            _ => {
                let r = b.pos - pivot;
                let lean = libm::atan2(r.dot(d), r.y);
                let tangent = d * libm::cos(lean) - DVec3::Y * libm::sin(lean);
                fm.start_lean_rad = lean;
                fm.lean_rad = lean;
                fm.lean_rate_rps =
                    (b.vel.dot(tangent) / r.length().max(0.3 * l)).max(MIN_TOPPLE_RATE_RPS);
                fm.segment = FallSegment::Topple;
            }
        }
        self.transition(Transition::Falls { kind });
    }

    /// The kind of a fall along horizontal direction `d` for a character facing `facing`
    /// (backward falls as [`FallKind::Sit`]; the caller picks a roll by speed).
    fn fall_kind_of(&self, facing: DVec3, d: DVec3) -> FallKind {
        let d = DVec3::new(d.x, 0.0, d.z).normalize_or(facing);
        let c = d.dot(facing);
        if c >= FORWARD_SECTOR_COS {
            FallKind::Forward
        } else if c <= -FORWARD_SECTOR_COS {
            FallKind::Sit
        } else if d.dot(DVec3::Y.cross(facing)) > 0.0 {
            FallKind::Sideways { side: Side::Left }
        } else {
            FallKind::Sideways { side: Side::Right }
        }
    }

    /// A backward fall ([`FallKind::Sit`] of [`Self::fall_kind_of`]) at CoM velocity `vel`
    /// rolls onto the back when faster than [`SIT_ROLL_SPEED_MPS`]; other kinds as they are.
    fn backward_kind(&self, kind: FallKind, vel: DVec3) -> FallKind {
        match kind {
            FallKind::Sit if DVec3::new(vel.x, 0.0, vel.z).length() > SIT_ROLL_SPEED_MPS => {
                FallKind::Backward
            }
            other => other,
        }
    }

    /// A push of velocity change `pushed` (m/s) while getting up: high on the feet the body
    /// topples about them; low (kneeling, on hands and knees, sitting) it is laid down the
    /// way the push goes. Either way the get-up starts over once it lies still.
    pub(super) fn knock_down(&mut self, ctx: &StepContext, pushed: DVec3) {
        let l = self.params.leg_rest_length_m;
        self.state.body.vel += pushed;
        let b = self.state.body;
        let height = b.pos.y - ctx.surface.height(b.pos.x, b.pos.z);
        if height > KNOCKED_TOPPLE_HEIGHT * l {
            let loaded = self.state.fall.feet_loaded;
            for side in Side::BOTH {
                self.state.feet[side.index()].contact = if loaded[side.index()] {
                    FootContact::Stance
                } else {
                    FootContact::Swing
                };
            }
            self.begin_fall(ctx);
            return;
        }
        self.state.fall.falls += 1;
        let facing = self.state.fall.place_forward;
        let d = DVec3::new(pushed.x, 0.0, pushed.z).normalize_or(facing);
        let kind = self.fall_kind_of(facing, d);
        self.transition(Transition::Falls { kind });
        let (pose, forward) = rest_of(kind, d);
        self.come_to_rest(ctx, pose, forward);
    }

    /// One step of a fall of kind `kind`.
    pub(super) fn step_falling(&mut self, ctx: &StepContext, kind: FallKind) {
        match self.state.fall.segment {
            FallSegment::Topple => self.step_topple(ctx, kind),
            FallSegment::Airborne => self.step_airborne(ctx, kind),
            FallSegment::Buckle => self.step_buckle(ctx, kind),
            FallSegment::RollBack => self.step_roll_back(ctx),
        }
    }

    /// The rigid body's rotation about the support, one step.
    fn step_topple(&mut self, ctx: &StepContext, kind: FallKind) {
        let l = self.params.leg_rest_length_m;
        let f = self.state.fall;
        let r = (f.start_pos_world - f.pivot_world).length().max(0.3 * l);
        let k2 = self.params.inertia_body_kgm2().x / self.params.mass_kg;
        let accel = ctx.g * r * libm::sin(f.lean_rad) / (r * r + k2);
        let rate = f.lean_rate_rps + accel * ctx.dt_s;
        let lean = f.lean_rad + rate * ctx.dt_s;
        let axis = DVec3::Y.cross(f.direction).normalize_or(DVec3::X);
        let turn = quat_from_rotation_vector(axis * (lean - f.start_lean_rad));
        let com = f.pivot_world + turn * (f.start_pos_world - f.pivot_world);
        let orientation = turn * f.start_orientation;
        let b = &mut self.state.body;
        b.vel = (com - b.pos) / ctx.dt_s;
        b.ang_vel = axis * rate;
        b.pos = com;
        b.orientation = orientation;
        // The feet on the ground stay; the others turn with the body.
        for side in Side::BOTH {
            let ft = &mut self.state.feet[side.index()];
            if ft.contact != FootContact::Stance {
                let p = f.pivot_world + turn * (f.start_feet_world[side.index()] - f.pivot_world);
                ft.pos_world = DVec3::new(p.x, p.y.max(ctx.surface.height(p.x, p.z)), p.z);
            }
        }
        self.update_leg_lengths();
        self.reach_hands(ctx);
        let fm = &mut self.state.fall;
        fm.lean_rad = lean;
        fm.lean_rate_rps = rate;
        fm.phase = (lean / core::f64::consts::FRAC_PI_2).clamp(0.0, 1.0);
        if clearance_lift(ctx, com, orientation, l) >= 0.0 {
            let (pose, forward) = rest_of(kind, self.state.fall.direction);
            self.come_to_rest(ctx, pose, forward);
        } else if lean > TOPPLE_LIMIT_RAD {
            for side in Side::BOTH {
                let hip = self.hip_pos_world(side);
                let ft = &mut self.state.feet[side.index()];
                ft.contact = FootContact::Flight;
                ft.flight_offset_body = orientation.inverse() * (ft.pos_world - hip);
            }
            self.state.fall.segment = FallSegment::Airborne;
        }
    }

    /// Ballistic flight until a body point rests on the surface (then it lies) or a foot
    /// reaches it (then it topples about that foot).
    fn step_airborne(&mut self, ctx: &StepContext, kind: FallKind) {
        let l = self.params.leg_rest_length_m;
        let b = &mut self.state.body;
        b.vel.y -= ctx.g * ctx.dt_s;
        b.pos += b.vel * ctx.dt_s;
        b.integrate_rotation(ctx.dt_s);
        let (pos, orientation) = (b.pos, b.orientation);
        let mut landed = false;
        for side in Side::BOTH {
            let hip = self.hip_pos_world(side);
            let ft = &mut self.state.feet[side.index()];
            let p = hip + orientation * ft.flight_offset_body;
            let ground = ctx.surface.height(p.x, p.z);
            ft.pos_world = DVec3::new(p.x, p.y.max(ground), p.z);
            if p.y <= ground {
                ft.contact = FootContact::Stance;
                landed = true;
            }
        }
        self.update_leg_lengths();
        self.reach_hands(ctx);
        let v = self.state.body.vel.y;
        self.state.fall.phase = 0.0;
        if clearance_lift(ctx, pos, orientation, l) >= 0.0 {
            let (pose, forward) = rest_of(kind, self.state.fall.direction);
            self.come_to_rest(ctx, pose, forward);
        } else if landed {
            // The fall goes on about the foot that landed; the drop's speed is spent.
            self.state.body.vel.y = v.max(0.0);
            self.start_fall_motion(ctx);
        }
    }

    /// The knees buckle: the pelvis drops to the ground behind the feet into a sit.
    fn step_buckle(&mut self, ctx: &StepContext, kind: FallKind) {
        let (hw, _) = self.stance_geometry();
        let f = self.state.fall;
        let s = (f.time_in_state_s / f.segment_duration_s).min(1.0);
        let sit = self.place_key(ctx, &rest_key(LyingPose::Sitting, hw), 0.0);
        let drop = s * s;
        let mut placed = sit;
        placed.com = f.start_pos_world + (sit.com - f.start_pos_world) * drop;
        let turn = crate::body::rotation_vector_from_quat(
            sit.orientation * f.start_orientation.conjugate(),
        );
        placed.orientation = quat_from_rotation_vector(turn * smoothstep(s)) * f.start_orientation;
        for i in 0..2 {
            placed.feet[i] = f.start_feet_world[i] + (sit.feet[i] - f.start_feet_world[i]) * drop;
            // Over the surface on the way (a step's edge between the two).
            let q = placed.feet[i];
            placed.feet[i].y = q.y.max(ctx.surface.height(q.x, q.z));
        }
        // The feet slide out in front as the pelvis drops: they bear no weight.
        let loads = super::get_up::Loads {
            hands: [false; 2],
            knees: [false; 2],
            feet: [false; 2],
        };
        self.set_down_pose(ctx, &placed, loads);
        self.state.fall.phase = s;
        if s < 1.0 {
            return;
        }
        if kind == FallKind::Backward {
            let fm = &mut self.state.fall;
            fm.segment = FallSegment::RollBack;
            fm.lean_rad = SIT_LEAN_DEG.to_radians();
            fm.lean_rate_rps = 1.0;
        } else {
            let forward = self.state.fall.place_forward;
            self.come_to_rest(ctx, LyingPose::Sitting, forward);
        }
    }

    /// Sitting, the trunk rolls back onto the ground (a pendulum about the pelvis).
    fn step_roll_back(&mut self, ctx: &StepContext) {
        let l = self.params.leg_rest_length_m;
        let (hw, _) = self.stance_geometry();
        let f = self.state.fall;
        let rate = f.lean_rate_rps + ctx.g * libm::sin(f.lean_rad) / (TRUNK_RADIUS * l) * ctx.dt_s;
        let lean = (f.lean_rad + rate * ctx.dt_s).min(core::f64::consts::FRAC_PI_2);
        let sit = SIT_LEAN_DEG.to_radians();
        let s = ((lean - sit) / (core::f64::consts::FRAC_PI_2 - sit)).clamp(0.0, 1.0);
        let mut key = blend(
            &rest_key(LyingPose::Sitting, hw),
            &rest_key(LyingPose::FaceUp, hw),
            s,
        );
        key.pitch_deg = -lean.to_degrees();
        let placed = self.place_key(ctx, &key, 0.0);
        let loads = super::get_up::Loads {
            hands: [false; 2],
            knees: [false; 2],
            feet: [false; 2],
        };
        self.set_down_pose(ctx, &placed, loads);
        let fm = &mut self.state.fall;
        fm.lean_rad = lean;
        fm.lean_rate_rps = rate;
        fm.phase = s;
        if lean >= core::f64::consts::FRAC_PI_2 {
            let forward = self.state.fall.place_forward;
            self.come_to_rest(ctx, LyingPose::FaceUp, forward);
        }
    }

    /// Where the hands reach while the body topples or flies: the surface under each
    /// shoulder, [`HAND_REACH_AHEAD`] further along the fall (the pose's arms reach for it).
    fn reach_hands(&mut self, ctx: &StepContext) {
        let l = self.params.leg_rest_length_m;
        let b = self.state.body;
        let d = self.state.fall.direction;
        for (i, side) in [1.0, -1.0].into_iter().enumerate() {
            let shoulder = b.pos + b.orientation * (DVec3::new(0.18 * side, 0.43, 0.0) * l);
            let p = shoulder + d * (HAND_REACH_AHEAD * l);
            self.state.fall.hands_world[i] = DVec3::new(p.x, ctx.surface.height(p.x, p.z), p.z);
        }
        self.state.fall.hands_loaded = [false; 2];
        self.state.fall.knees_loaded = [false; 2];
    }

    /// Each foot's leg length (hip to foot), after the body or the feet moved.
    fn update_leg_lengths(&mut self) {
        for side in Side::BOTH {
            let hip = self.hip_pos_world(side);
            let ft = &mut self.state.feet[side.index()];
            ft.leg_length_m = (hip - ft.pos_world).length();
        }
    }
}

/// How a fall of kind `kind` along horizontal direction `d` comes to rest, and its lying
/// place's `u`: forward face down and sideways on that side with the head the way it fell;
/// backward face up (sitting, for a sit) with the feet the other way.
fn rest_of(kind: FallKind, d: DVec3) -> (LyingPose, DVec3) {
    match kind {
        FallKind::Forward => (LyingPose::FaceDown, d),
        FallKind::Sideways { side } => (LyingPose::OnSide { side }, d),
        FallKind::Backward => (LyingPose::FaceUp, -d),
        FallKind::Sit => (LyingPose::Sitting, -d),
    }
}
