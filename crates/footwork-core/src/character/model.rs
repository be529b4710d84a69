//! The compiled model of a character: values derived from its parameters (and the world's
//! gravity) once, when the character is built and when its parameters are replaced, as the
//! world's step constants are derived from the world's parameters.

use super::running::{MAX_RUNNING_DAMPING_RATIO, RUNNING_SPRING_STIFFNESS};
use crate::leg::spring_damper_gains;
use crate::params::{CharacterParams, LegModel};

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
    /// `g l`, m^2/s^2: a speed `v` is at Froude number `v^2 / (g l)`.
    pub gravity_times_leg_m2ps2: f64,
    /// The body's weight `m g`, N.
    pub weight_n: f64,
    /// Spring-damper legs: Eq 1's gains of the walking leg (`leg::spring_damper_gains`),
    /// and the rate its yielded knee straightens at (see [`SPRING_KNEE_RATE_SHARE`]);
    /// `None` for rigid legs.
    pub spring: Option<SpringLeg>,
    /// Spring-damper legs: the constants of the running stance's spring
    /// (`Character::running_spring_gains`); `None` for rigid legs.
    pub running_spring: Option<RunningSpring>,
}

/// The compiled gains of a spring-damper leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SpringLeg {
    /// Stiffness `k_s`, N/m.
    pub k_s: f64,
    /// Damping `k_d`, N s/m.
    pub k_d: f64,
    /// The rate a yielded knee straightens at, 1/s: [`SPRING_KNEE_RATE_SHARE`] of the
    /// spring's natural rate `sqrt(k_s / m)`.
    pub knee_rate_per_s: f64,
}

impl SpringLeg {
    /// The gains of a leg of `k_s` (N/m) and `k_d` (N s/m) on a body of inverse mass
    /// `inv_mass` (1/kg).
    pub fn of(k_s: f64, k_d: f64, inv_mass: f64) -> Self {
        Self {
            k_s,
            k_d,
            knee_rate_per_s: (k_s * inv_mass).sqrt() * SPRING_KNEE_RATE_SHARE,
        }
    }
}

/// The compiled running spring of a spring-damper leg: Eq 1's gains in a running stance,
/// `leg::spring_damper_gains` at the leg's own damping ratio (at most
/// `MAX_RUNNING_DAMPING_RATIO`, running.rs) and the frequency `w = sqrt(K g / l)` of the
/// dimensionless stiffness `K = k_s l / (m g)` of `RUNNING_SPRING_STIFFNESS` (running.rs): a
/// stiffness that, as people's leg stiffness, stays the same at every running speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RunningSpring {
    /// Stiffness `k_s`, N/m.
    pub k_s: f64,
    /// Damping `k_d`, N s/m.
    pub k_d: f64,
}

impl RunningSpring {
    /// The running spring of a leg of damping ratio `damping_ratio` and rest length
    /// `leg_m` (m) carrying `mass_kg` (kg) under gravity `g` (m/s^2).
    pub fn of(damping_ratio: f64, leg_m: f64, mass_kg: f64, g: f64) -> Self {
        let zeta = damping_ratio.min(MAX_RUNNING_DAMPING_RATIO);
        let omega = (RUNNING_SPRING_STIFFNESS * g / leg_m).sqrt();
        let (k_s, k_d) = spring_damper_gains(mass_kg, omega / (2.0 * core::f64::consts::PI), zeta);
        Self { k_s, k_d }
    }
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
            gravity_times_leg_m2ps2: g * l,
            weight_n: params.mass_kg * g,
            spring: match params.leg_model {
                LegModel::SpringDamper {
                    frequency_hz,
                    damping_ratio,
                } => {
                    let (k_s, k_d) =
                        spring_damper_gains(params.mass_kg, frequency_hz, damping_ratio);
                    Some(SpringLeg::of(k_s, k_d, 1.0 / params.mass_kg))
                }
                LegModel::Impulse { .. } => None,
            },
            running_spring: match params.leg_model {
                LegModel::SpringDamper { damping_ratio, .. } => {
                    Some(RunningSpring::of(damping_ratio, l, params.mass_kg, g))
                }
                LegModel::Impulse { .. } => None,
            },
        }
    }
}

/// How far the heel rises when a leg pushes off on its toe, as a share of the foot's length:
/// the leg's contact moves to the toe and the leg reaches that much farther.
pub(crate) const HEEL_RISE_SHARE_OF_FOOT: f64 = 0.5;

/// The rate a spring leg's yielded knee straightens at, as a share of the spring's natural
/// rate `sqrt(k_s / m)`: a quarter, 4.7/s for the default 3 Hz leg, near the rigid leg's
/// default Eq 5 rate of 5/s.
pub(crate) const SPRING_KNEE_RATE_SHARE: f64 = 0.25;
