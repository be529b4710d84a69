//! Lying: the body's points that rest on the ground, how a fallen body comes to rest on the
//! surface (its pose read from its orientation), the settling onto that rest pose, and the
//! wait before getting up.

use glam::{DQuat, DVec3};

use super::get_up::{rest_key, smoothstep, Loads};
use super::LyingPose;
use crate::body::rotation_vector_from_quat;
use crate::character::controller::Transition;
use crate::character::{Character, StepContext};
use crate::terrain::VOID_HEIGHT_M;

/// The trunk's points that rest on the ground, body frame, in leg rest lengths: the pelvis
/// (the CoM), the chest, the head, the shoulders and the hip joints, where the default
/// humanoid has them (footwork-anim's `RawSkeleton::humanoid`: chest 0.27 l and head 0.55 l
/// above the pelvis, shoulders 0.43 l up and 0.18 l out, hips 0.1 l out).
pub const BODY_POINTS: [DVec3; 7] = [
    DVec3::new(0.0, 0.0, 0.0),
    DVec3::new(0.0, 0.27, 0.0),
    DVec3::new(0.0, 0.55, 0.0),
    DVec3::new(0.18, 0.43, 0.0),
    DVec3::new(-0.18, 0.43, 0.0),
    DVec3::new(0.1, 0.0, 0.0),
    DVec3::new(-0.1, 0.0, 0.0),
];

/// Each of [`BODY_POINTS`]' distance from the surface when it rests on it, in leg rest
/// lengths: the humanoid's display radii of those joints.
pub const BODY_POINT_RADII: [f64; 7] = [0.12, 0.13, 0.09, 0.045, 0.045, 0.065, 0.065];

/// How long the body takes to settle from the end of a fall into its rest pose, s.
const SETTLE_S: f64 = 0.3;

/// How long it lies still before it starts getting up, s (from coming to rest; 0.5-1.5 s
/// in people's get-ups).
const LIE_BEFORE_GETTING_UP_S: f64 = 0.8;

/// The surface under a lying place more than this far above the terrain's void, m: below
/// it there is no ground to get up on.
const GROUND_ABOVE_VOID_M: f64 = 1.0;

/// How far the body must be raised (m) so that none of its points ([`BODY_POINTS`]) is
/// nearer the surface than its radius: positive when one is; negative, the smallest margin.
pub(super) fn clearance_lift(ctx: &StepContext, com: DVec3, orientation: DQuat, l: f64) -> f64 {
    let mut lift = f64::NEG_INFINITY;
    for (p, r) in BODY_POINTS.iter().zip(BODY_POINT_RADII) {
        let w = com + orientation * (*p * l);
        lift = lift.max(r * l - (w.y - ctx.surface.height(w.x, w.z)));
    }
    lift
}

impl Character {
    /// The fall is over: the body starts settling into rest pose `pose` at the surface under
    /// its CoM, its place's `u` `forward`.
    pub(super) fn come_to_rest(&mut self, ctx: &StepContext, pose: LyingPose, forward: DVec3) {
        // A point that went into the surface in the impact's step (the ground rose under it:
        // a step's edge) is put back on it.
        let l = self.params.leg_rest_length_m;
        let lift = clearance_lift(ctx, self.state.body.pos, self.state.body.orientation, l);
        if lift > 0.0 {
            self.state.body.pos.y += lift;
        }
        let b = self.state.body;
        let at = ctx.surface.at(b.pos.x, b.pos.z);
        let f = &mut self.state.fall;
        f.place_origin_world = DVec3::new(b.pos.x, at.height_m, b.pos.z);
        f.place_forward = forward;
        f.place_normal = at.normal;
        f.no_ground = at.height_m < VOID_HEIGHT_M + GROUND_ABOVE_VOID_M;
        f.start_pos_world = b.pos;
        f.start_orientation = b.orientation;
        f.start_feet_world = self.state.feet.map(|ft| ft.pos_world);
        f.segment_duration_s = SETTLE_S;
        // Lying's phase counts from here (not the fall's, left from the step that ended it).
        f.phase = 0.0;
        self.transition(Transition::ComesToRest { pose });
    }

    /// One step of lying: settling into the rest pose, then still; after
    /// [`LIE_BEFORE_GETTING_UP_S`] it starts getting up if `get_up` is on and there is
    /// ground to get up on.
    pub(super) fn step_lying(&mut self, ctx: &StepContext, pose: LyingPose) {
        let (hw, _) = self.stance_geometry();
        let key = rest_key(pose, hw);
        let rest = self.place_key(ctx, &key, 0.0);
        let f = self.state.fall;
        let s = smoothstep(f.time_in_state_s / f.segment_duration_s);
        // From where the fall ended to the rest pose: the CoM, the feet and the turn.
        let mut placed = rest;
        placed.com = f.start_pos_world + (rest.com - f.start_pos_world) * s;
        let turn = rotation_vector_from_quat(rest.orientation * f.start_orientation.conjugate());
        placed.orientation = crate::body::quat_from_rotation_vector(turn * s) * f.start_orientation;
        for i in 0..2 {
            placed.feet[i] = f.start_feet_world[i] + (rest.feet[i] - f.start_feet_world[i]) * s;
            // Over the surface on the way (a step's edge between the two).
            let q = placed.feet[i];
            placed.feet[i].y = q.y.max(ctx.surface.height(q.x, q.z));
        }
        if s >= 1.0 {
            placed = rest;
        }
        let loads = Loads {
            hands: [false; 2],
            knees: [false; 2],
            feet: [false; 2],
        };
        self.set_down_pose(ctx, &placed, loads);
        let t = self.state.fall.time_in_state_s;
        self.state.fall.phase = (t / LIE_BEFORE_GETTING_UP_S).min(1.0);
        if t >= LIE_BEFORE_GETTING_UP_S && self.params.get_up && !self.state.fall.no_ground {
            self.start_getting_up(ctx, pose);
        }
    }
}
