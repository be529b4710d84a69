//! The running stance's hip height: the pelvis raised over a compressing running stance leg.
//!
//! The core's running stance leg (its hip, at CoM height, to the contact point) compresses like
//! a spring-mass model's leg, to 0.84-0.90 of its rest length at mid stance; the skeleton's leg
//! is the core's (hip joint to sole, straight, is the rest length), so a posed hip joint at the
//! core's hip bends a flat foot's knee by 52-69 degrees there, where runners' knees bend 40-45
//! (Novacheck 1998). A runner's compression is shared: the hip joint drops less than the body's
//! CoM (the pelvis tilts and the trunk flexes over the stance leg), the ankle dorsiflexes as
//! the shank tips forward over the planted foot, and the knee takes the rest. The pose keeps
//! every stance foot on its contact and raises the pelvis by [`RUNNING_HIP_COMPRESSION_SHARE`]
//! of the core's stance leg's compression (eased in from none), so the posed hip joint to the
//! contact compresses by the rest: a swinging foot, which touches nothing, rises with the
//! pelvis, so its leg keeps the core's swing. Walking takes none of it (faded by the walk-run
//! weight): a walking stance leg is nearly straight in people.

use footwork_core::{CharacterFrame, FootContact};

/// The share of the core's running stance leg's eased compression ([`eased_compression`]) the
/// pelvis is raised by: the posed hip joint to the contact then compresses by the rest, to
/// 0.94-0.96 of the rest length at the core's 0.83-0.90, where the runs' stance knee peaks at
/// 35-47 degrees (people's 40-45 at a run's mid stance; `tests/gait_pose.rs`).
pub(crate) const RUNNING_HIP_COMPRESSION_SHARE: f64 = 0.75;
/// The compression, share of the rest length, over which the raise eases in: `c^2 / (c + this)`
/// of the compression `c`, so a stance leg landing short of its rest length (the core's running
/// touchdowns are at 0.98-1.00) raises the pelvis by at most two fifths of what the full share
/// would (0.006 of a leg), and the pelvis starts up from flight with little more than the leg's
/// own jump.
pub(crate) const RUNNING_RAISE_EASE_SHARE: f64 = 0.03;
/// While down (falling, lying, getting up) the raise a fall started with fades out with this
/// time constant, share of `sqrt(L / g)` (0.1 s on a 1 m leg), posed through a history: a run's
/// mid stance raises the pelvis by up to about 0.11 leg lengths (0.75 c^2 / (c + 0.03) at the
/// core's shortest running leg, c = 0.17), which would drop in one frame.
pub(crate) const DOWN_RAISE_FADE_SHARE: f64 = 0.3;

/// The compression `c` (share of the rest length) eased in:
/// `c^2 / (c + RUNNING_RAISE_EASE_SHARE)`.
fn eased_compression(c: f64) -> f64 {
    c * c / (c + RUNNING_RAISE_EASE_SHARE)
}

/// How far the pelvis is raised over the running stance, m (0 walking, in flight and on a leg
/// at or past its rest length): [`RUNNING_HIP_COMPRESSION_SHARE`] of the most compressed stance
/// leg's eased compression, times the rest length and `running` (the walk-run weight, 0-1).
/// While down (falling, lying, getting up: `fall_pose.rs` poses the body on the core's),
/// `down_raise_m`: what is left of the raise the fall started with (none posed on its own).
pub(crate) fn running_stance_raise_m(
    frame: &CharacterFrame,
    running: f64,
    down_raise_m: f64,
) -> f64 {
    if frame.controller.state.is_down() {
        return down_raise_m;
    }
    if running <= 0.0 {
        return 0.0;
    }
    let rest = frame.leg_rest_length_m;
    let compression = frame
        .feet
        .iter()
        .filter(|f| f.contact == FootContact::Stance)
        .map(|f| ((rest - f.leg_length_m) / rest).max(0.0))
        .fold(0.0, f64::max);
    if !compression.is_finite() {
        return 0.0;
    }
    running * RUNNING_HIP_COMPRESSION_SHARE * eased_compression(compression) * rest
}
