//! The compiled model of a character: values derived from its parameters (and the world's
//! gravity) once, when the character is built and when its parameters are replaced, as the
//! world's step constants are derived from the world's parameters.

use crate::params::CharacterParams;

/// What the step reads of the parameters in derived form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CharacterModel {
    /// `cos(fall_tilt_rad)`: the body's up axis below this height (of a unit axis) is a fall.
    pub fall_tilt_cos: f64,
    /// Lateral offset of the hips from the CoM in the body frame, m (0 for a point-mass
    /// body, whose legs meet at the CoM).
    pub hip_half_width_m: f64,
    /// The reach of a leg on its toe, m: the rest length and the heel's rise
    /// ([`HEEL_RISE_SHARE_OF_FOOT`] of the foot's length).
    pub toe_reach_m: f64,
    /// The leg's natural speed `sqrt(g l)`, m/s (the scale of dynamic similarity).
    pub natural_speed_mps: f64,
    /// The leg's natural time `sqrt(l / g)`, s.
    pub natural_time_s: f64,
}

impl CharacterModel {
    /// The model of `params` under gravity `g` (m/s^2).
    pub fn compile(params: &CharacterParams, g: f64) -> Self {
        let l = params.leg_rest_length_m;
        Self {
            fall_tilt_cos: libm::cos(params.fall_tilt_rad),
            hip_half_width_m: if params.oriented_body {
                params.hip_half_width_m
            } else {
                0.0
            },
            toe_reach_m: l + HEEL_RISE_SHARE_OF_FOOT * params.foot_length_m,
            natural_speed_mps: (g * l).sqrt(),
            natural_time_s: (l / g).sqrt(),
        }
    }
}

/// How far the heel rises when a leg pushes off on its toe, as a share of the foot's length:
/// the leg's contact moves to the toe and the leg reaches that much farther.
pub(crate) const HEEL_RISE_SHARE_OF_FOOT: f64 = 0.5;
