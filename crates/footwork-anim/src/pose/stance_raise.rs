//! The running stance's hip height: the pelvis raised over a compressing running stance leg.
//!
//! The core's running stance leg (its hip, at CoM height, to the contact point) compresses like
//! a spring-mass model's leg, to 0.84-0.91 of its rest length at mid stance; the skeleton's leg
//! is the core's (hip joint to sole, straight, is the rest length), so a posed hip joint at the
//! core's hip bends a flat foot's knee by 52-69 degrees there, where runners' knees bend 40-45
//! (Novacheck 1998). A runner's compression is shared: the hip joint drops less than the body's
//! CoM (the pelvis tilts and the trunk flexes over the stance leg), the ankle dorsiflexes as
//! the shank tips forward over the planted foot, and the knee takes the rest. The pose keeps
//! every stance foot on its contact and raises the pelvis by [`RUNNING_HIP_COMPRESSION_SHARE`]
//! of the core's stance leg's compression, so the posed hip joint to the contact compresses by
//! the rest: a swinging foot, which touches nothing, rises with the pelvis, so its leg keeps the
//! core's swing. Walking takes none of it (faded by the walk-run weight): a walking stance
//! leg is nearly straight in people.

use footwork_core::{CharacterFrame, FootContact};

/// The share of the core's running stance leg's compression (rest length less its hip to
/// contact distance) the pelvis is raised by: the posed hip joint to the contact then compresses
/// by 0.5 of it, to 0.92-0.95 of the rest length at the core's 0.84-0.91, which a flat foot's
/// knee takes with 35-47 degrees of bend (people's 40-45 at a run's mid stance).
pub(crate) const RUNNING_HIP_COMPRESSION_SHARE: f64 = 0.6;

/// How far the pelvis is raised over the running stance, m (0 walking, in flight and on a leg
/// at or past its rest length): [`RUNNING_HIP_COMPRESSION_SHARE`] of the most compressed stance
/// leg's compression, times `running` (the walk-run weight, 0-1); none while down (falling,
/// lying, getting up: `fall_pose.rs` poses the body on the core's).
pub(super) fn running_stance_raise_m(frame: &CharacterFrame, running: f64) -> f64 {
    if running <= 0.0 || frame.controller.state.is_down() {
        return 0.0;
    }
    let rest = frame.leg_rest_length_m;
    let compression = frame
        .feet
        .iter()
        .filter(|f| f.contact == FootContact::Stance)
        .map(|f| (rest - f.leg_length_m).max(0.0))
        .fold(0.0, f64::max);
    running * RUNNING_HIP_COMPRESSION_SHARE * compression
}
