//! Between Bevy's math (glam 0.32, f32) and footwork's (glam 0.33, f64): the two crates'
//! types are distinct, so values cross as arrays. f32 to f64 is exact; f64 to f32 rounds
//! to nearest, as `as` does.

use bevy::math::{Quat, Vec3};
use footwork_embed::glam::{DQuat, DVec3};

/// footwork's vector as Bevy's.
pub(crate) fn vec3(v: DVec3) -> Vec3 {
    Vec3::from_array(v.to_array().map(|x| x as f32))
}

/// Bevy's vector as footwork's (exact).
pub(crate) fn dvec3(v: Vec3) -> DVec3 {
    DVec3::from_array(v.to_array().map(f64::from))
}

/// footwork's rotation as Bevy's.
pub(crate) fn quat(q: DQuat) -> Quat {
    Quat::from_array(q.to_array().map(|x| x as f32))
}
