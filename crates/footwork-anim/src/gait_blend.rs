//! How far the gait is from walking to running, for the parts of the pose that differ
//! between them (the arms' elbows, the trunk's lean, the foot's roll): a weight from the
//! CoM's speed as a Froude number, so it blends over the walk-run transition without a jump
//! and scales with the leg (the core switches at Froude 0.5 speeding up and 0.42 slowing
//! down, `Gait::WALK_TO_RUN_FROUDE`).

use footwork_core::{CharacterFrame, GRAVITY_MPS2};

/// At or below this Froude number (horizontal CoM speed squared over g and the leg) the
/// pose walks (weight 0): a walk at 1.6 m/s on a 0.8 m leg peaks near 0.38.
pub(crate) const WALKING_FROUDE: f64 = 0.40;
/// At or above this Froude number the pose runs (weight 1): a run at 2.5 m/s on a 1.2 m leg
/// dips to about 0.46 within its stride.
pub(crate) const RUNNING_FROUDE: f64 = 0.46;

/// The trunk's forward lean while walking, rad (2 degrees; people 0-5).
pub(crate) const WALKING_LEAN_RAD: f64 = 0.035;
/// The trunk's forward lean while running, rad (9 degrees; runners 5-15).
pub(crate) const RUNNING_LEAN_RAD: f64 = 0.16;

/// At or below this speed over `sqrt(g L)` (0.16 m/s on a 1 m leg) the character stands
/// for the pose: the feet stay flat (a crouch keeps its heels down).
pub(crate) const STANDING_SPEED_SHARE: f64 = 0.05;
/// At or above this speed over `sqrt(g L)` (0.47 m/s on a 1 m leg) the feet roll fully.
pub(crate) const MOVING_SPEED_SHARE: f64 = 0.15;

/// The smoothstep of `x` from `lo` to `hi` (0 below, 1 above); 0 for a non-finite `x`.
fn smoothstep(x: f64, lo: f64, hi: f64) -> f64 {
    if !x.is_finite() {
        return 0.0;
    }
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The horizontal CoM speed's square over `g L` (the Froude number).
fn froude(frame: &CharacterFrame) -> f64 {
    let v = frame.com_vel_world;
    (v.x * v.x + v.z * v.z) / (GRAVITY_MPS2 * frame.leg_rest_length_m.max(1.0e-6))
}

/// The share of the way from standing (0) to moving (1): a smoothstep of the CoM's
/// horizontal speed over `sqrt(g L)` between [`STANDING_SPEED_SHARE`] and
/// [`MOVING_SPEED_SHARE`]. The foot's roll takes it.
pub(crate) fn moving_weight(frame: &CharacterFrame) -> f64 {
    smoothstep(
        froude(frame),
        STANDING_SPEED_SHARE * STANDING_SPEED_SHARE,
        MOVING_SPEED_SHARE * MOVING_SPEED_SHARE,
    )
}

/// The share of the way from walking (0) to running (1), a smoothstep of the Froude number
/// of the CoM's horizontal speed between [`WALKING_FROUDE`] and [`RUNNING_FROUDE`].
pub(crate) fn running_weight(frame: &CharacterFrame) -> f64 {
    smoothstep(froude(frame), WALKING_FROUDE, RUNNING_FROUDE)
}
