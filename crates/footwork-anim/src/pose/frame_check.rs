//! The frame's numbers checked before posing: every one the pose reads finite, the
//! orientation a rotation (a non-finite field is named in the error).

use footwork_core::CharacterFrame;
use glam::DQuat;

use super::PoseError;

/// The frame's orientation, normalised, or why the frame cannot be posed.
pub(super) fn check_frame(frame: &CharacterFrame) -> Result<DQuat, PoseError> {
    // One sum of every number the pose reads is finite unless one of them is not (or the sum
    // overflows): only then are they checked one by one, to name the field.
    let q = frame.orientation;
    let [f0, f1] = &frame.feet;
    let sum = frame.com_pos_world.element_sum()
        + (q.x + q.y + q.z + q.w)
        + frame.heading_rad
        + (f0.pos_world.element_sum() + f0.surface_normal.element_sum() + f0.yaw_rad)
        + (f1.pos_world.element_sum() + f1.surface_normal.element_sum() + f1.yaw_rad);
    if !sum.is_finite() {
        check_frame_fields(frame)?;
    }
    if q.length_squared() < 1.0e-12 {
        return Err(PoseError::NonFiniteFrame("orientation"));
    }
    Ok(q.normalize())
}

/// The first non-finite field of the frame, in the order [`check_frame`] reports them.
#[cold]
fn check_frame_fields(frame: &CharacterFrame) -> Result<(), PoseError> {
    let bad = PoseError::NonFiniteFrame;
    if !frame.com_pos_world.is_finite() {
        return Err(bad("com_pos_world"));
    }
    let q = frame.orientation;
    if !q.is_finite() || q.length_squared() < 1.0e-12 {
        return Err(bad("orientation"));
    }
    if !frame.heading_rad.is_finite() {
        return Err(bad("heading_rad"));
    }
    for foot in &frame.feet {
        if !foot.pos_world.is_finite() {
            return Err(bad("feet.pos_world"));
        }
        if !foot.surface_normal.is_finite() {
            return Err(bad("feet.surface_normal"));
        }
        if !foot.yaw_rad.is_finite() {
            return Err(bad("feet.yaw_rad"));
        }
    }
    Ok(())
}
