//! Constant parameters of a character (the "model"; the state lives in [`crate::character`]).
//!
//! Every field carries its unit in its name or doc. [`CharacterParams::validate`] rejects NaN,
//! infinities and out-of-range values with a [`ParamError`] naming the field.

use crate::error::{check_positive, check_range, ParamError};

/// Gravity used by the default world, m/s^2 (the paper's value).
pub const GRAVITY_MPS2: f64 = 9.8;
/// The paper's fixed time step, s.
pub const DEFAULT_DT_S: f64 = 0.01;

/// How a stance leg holds the body up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LegModel {
    /// The paper's rigid leg held by contact impulses (Eq 2-5).
    Impulse {
        /// Coefficient of restitution e of the leg-foot contact, non-dimensional, [0, 1].
        restitution: f64,
        /// Eq 5 bent-knee bias rate k_b, 1/s: a leg shorter than rest straightens at
        /// `k_b * (l_rest - l)` m/s. The paper's "typically 0.1 to 5".
        knee_bias_rate_per_s: f64,
    },
    /// The spring-damper (SLIP) leg of Eq 1, parameterised as a frequency and damping ratio
    /// of the body mass on one leg, so that changing the mass keeps the gait.
    SpringDamper {
        /// Natural frequency of the body on one leg, Hz. k_s = m (2 pi f)^2.
        frequency_hz: f64,
        /// Damping ratio zeta, non-dimensional (1 = critical). k_d = 2 zeta m (2 pi f).
        damping_ratio: f64,
    },
}

impl LegModel {
    /// The paper's rigid impulse leg with e = 0 and a knee bias rate of 5 /s.
    pub const IMPULSE_DEFAULT: LegModel = LegModel::Impulse {
        restitution: 0.0,
        knee_bias_rate_per_s: 5.0,
    };
    /// A spring-damper leg of 3 Hz (k_s about 25 kN/m at 70 kg) and damping ratio 0.3.
    pub const SPRING_DEFAULT: LegModel = LegModel::SpringDamper {
        frequency_hz: 3.0,
        damping_ratio: 0.3,
    };

    /// This leg model (tuned for the default 1 m leg) for a leg of `leg_rest_length_m` (m) by
    /// dynamic similarity: its rates (the knee bias, the spring's frequency) scale by
    /// `1 / sqrt(l / 1 m)`, its ratios (restitution, damping ratio) stay. A leg that is not
    /// a positive finite length leaves the model as it is (validation names the leg).
    pub fn for_leg_length(self, leg_rest_length_m: f64) -> LegModel {
        let s = leg_rest_length_m / CharacterParams::DEFAULT_LEG_REST_LENGTH_M;
        if !(s.is_finite() && s > 0.0) {
            return self;
        }
        let root = s.sqrt();
        match self {
            LegModel::Impulse {
                restitution,
                knee_bias_rate_per_s,
            } => LegModel::Impulse {
                restitution,
                knee_bias_rate_per_s: knee_bias_rate_per_s / root,
            },
            LegModel::SpringDamper {
                frequency_hz,
                damping_ratio,
            } => LegModel::SpringDamper {
                frequency_hz: frequency_hz / root,
                damping_ratio,
            },
        }
    }
}

/// Parameters of one character. Construct with `CharacterParams::default()` and change fields,
/// then [`validate`](Self::validate) (the world does so when the character is added).
#[derive(Debug, Clone, PartialEq)]
pub struct CharacterParams {
    /// Body mass m, kg (paper: 70).
    pub mass_kg: f64,
    /// Leg rest length l_rest from hip to foot contact, m (paper: 1.0).
    pub leg_rest_length_m: f64,
    /// Which leg model holds the body up.
    pub leg_model: LegModel,
    /// Coulomb friction coefficient mu at the foot, non-dimensional.
    pub friction_coefficient: f64,
    /// Use the oriented (elongated rigid) body; `false` gives the paper's point mass.
    pub oriented_body: bool,
    /// Lateral offset of each hip from the CoM in the body frame, m (0 for the point mass).
    pub hip_half_width_m: f64,
    /// Height of the body the inertia is computed from (box of this height), m.
    pub body_height_m: f64,
    /// Foot support length heel to toe, m. The ankle may move the centre of pressure within it.
    pub foot_length_m: f64,
    /// Foot support width, m.
    pub foot_width_m: f64,
    /// Nominal lateral distance between the feet while walking, m.
    pub step_width_m: f64,
    /// Swing duration of one step, s.
    pub swing_duration_s: f64,
    /// Maximum horizontal distance of a foothold from the stance foot, m.
    pub max_step_length_m: f64,
    /// Largest height difference between the stance foot and a new foothold, m.
    pub max_step_height_m: f64,
    /// Apex clearance of the swing foot above the terrain between footholds, m.
    pub swing_clearance_m: f64,
    /// Eq 8: add the push/pull bias to the step distance.
    pub pull_bias_enabled: bool,
    /// Eq 8's scaling k_p (the paper's 0.4), m per unit of beta.
    pub pull_bias_gain_m: f64,
    /// Push-off along the trailing leg at touchdown replaces the collision loss (Kuo 2002).
    pub push_off_enabled: bool,
    /// Cap on the magnitude of any leg's force, in body weights (impulse per step / (m g dt)).
    pub max_leg_force_body_weights: f64,
    /// Stiffness of the bounded upright (hip/ankle stand-in) torque, 1/s^2 (scaled by inertia).
    pub upright_stiffness_per_s2: f64,
    /// Damping of the upright torque, 1/s (scaled by inertia).
    pub upright_damping_per_s: f64,
    /// Bound on the upright torque, N m.
    pub max_upright_torque_nm: f64,
    /// A fall is declared when the CoM is lower than this fraction of the leg rest length
    /// above the terrain.
    pub fall_height_fraction: f64,
    /// A fall is declared when the body's up axis tilts past this angle, rad (oriented body).
    pub fall_tilt_rad: f64,
    /// Largest rate at which the steering heading turns, rad/s.
    pub turn_rate_rps: f64,
    /// Maximum walking speed the planner will command, m/s.
    pub max_speed_mps: f64,
    /// Standing, a step starts when the capture point comes within this distance of the
    /// support polygon's edge (people step before the ankle is at its limit), m.
    pub step_trigger_margin_m: f64,
}

impl Default for CharacterParams {
    fn default() -> Self {
        Self {
            mass_kg: 70.0,
            leg_rest_length_m: Self::DEFAULT_LEG_REST_LENGTH_M,
            leg_model: LegModel::IMPULSE_DEFAULT,
            friction_coefficient: 0.8,
            oriented_body: true,
            hip_half_width_m: 0.1,
            body_height_m: 0.8,
            foot_length_m: 0.2,
            foot_width_m: 0.08,
            step_width_m: 0.2,
            swing_duration_s: 0.45,
            max_step_length_m: 0.9,
            swing_clearance_m: 0.08,
            max_step_height_m: 0.2,
            pull_bias_enabled: true,
            pull_bias_gain_m: 0.4,
            push_off_enabled: true,
            max_leg_force_body_weights: 10.0,
            upright_stiffness_per_s2: 400.0,
            upright_damping_per_s: 40.0,
            max_upright_torque_nm: 400.0,
            fall_height_fraction: 0.5,
            fall_tilt_rad: 1.0,
            max_speed_mps: 3.0,
            turn_rate_rps: 0.8,
            step_trigger_margin_m: 0.03,
        }
    }
}

impl CharacterParams {
    /// The leg rest length of [`Default`], m: the other defaults are those of a person with
    /// this leg (hip height).
    pub const DEFAULT_LEG_REST_LENGTH_M: f64 = 1.0;

    /// The defaults for a character whose leg rest length is `leg_rest_length_m` (m): the
    /// default person scaled by dynamic similarity (Alexander 1984), so that a child-sized or
    /// a tall character walks like one. With `s = l / 1 m`: lengths (hips, body, feet, step
    /// width, reach, step height, clearance, Eq 8's gain, the step trigger margin) scale by
    /// `s`; times (the swing) by `sqrt(s)`; speeds by `sqrt(s)`; rates (the spring leg's
    /// frequency, the knee bias, the upright gains, the turn rate) by `1 / sqrt(s)` and
    /// `1 / s` for the stiffness; the upright torque bound (of order `m g l`) by `s`. Mass,
    /// friction, ratios and angles do not change. `for_leg_length(1.0)` is `default()`.
    pub fn for_leg_length(leg_rest_length_m: f64) -> Self {
        let d = Self::default();
        let s = leg_rest_length_m / Self::DEFAULT_LEG_REST_LENGTH_M;
        // A leg outside the valid range is passed through for `validate` to name.
        if !(s.is_finite() && s > 0.0) {
            return Self {
                leg_rest_length_m,
                ..d
            };
        }
        let root = s.sqrt();
        let leg_model = d.leg_model.for_leg_length(leg_rest_length_m);
        Self {
            leg_rest_length_m,
            leg_model,
            hip_half_width_m: d.hip_half_width_m * s,
            body_height_m: d.body_height_m * s,
            foot_length_m: d.foot_length_m * s,
            foot_width_m: d.foot_width_m * s,
            step_width_m: d.step_width_m * s,
            swing_duration_s: d.swing_duration_s * root,
            max_step_length_m: d.max_step_length_m * s,
            max_step_height_m: d.max_step_height_m * s,
            swing_clearance_m: d.swing_clearance_m * s,
            pull_bias_gain_m: d.pull_bias_gain_m * s,
            upright_stiffness_per_s2: d.upright_stiffness_per_s2 / s,
            upright_damping_per_s: d.upright_damping_per_s / root,
            max_upright_torque_nm: d.max_upright_torque_nm * s,
            max_speed_mps: d.max_speed_mps * root,
            turn_rate_rps: d.turn_rate_rps / root,
            step_trigger_margin_m: d.step_trigger_margin_m * s,
            ..d
        }
    }

    /// Checks every field; the first invalid one is returned as a [`ParamError`].
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("character.mass_kg", self.mass_kg, 1.0e4)?;
        check_range(
            "character.leg_rest_length_m",
            self.leg_rest_length_m,
            0.1,
            10.0,
        )?;
        match self.leg_model {
            LegModel::Impulse {
                restitution,
                knee_bias_rate_per_s,
            } => {
                check_range("character.leg.restitution", restitution, 0.0, 1.0)?;
                check_range(
                    "character.leg.knee_bias_rate_per_s",
                    knee_bias_rate_per_s,
                    0.0,
                    50.0,
                )?;
            }
            LegModel::SpringDamper {
                frequency_hz,
                damping_ratio,
            } => {
                check_range("character.leg.frequency_hz", frequency_hz, 0.2, 20.0)?;
                check_range("character.leg.damping_ratio", damping_ratio, 0.0, 5.0)?;
            }
        }
        check_range(
            "character.friction_coefficient",
            self.friction_coefficient,
            0.0,
            10.0,
        )?;
        check_range(
            "character.hip_half_width_m",
            self.hip_half_width_m,
            0.0,
            0.5 * self.leg_rest_length_m,
        )?;
        // Up to the body of the longest leg's person (0.8 of a 10 m leg).
        check_positive("character.body_height_m", self.body_height_m, 10.0)?;
        check_range(
            "character.foot_length_m",
            self.foot_length_m,
            0.0,
            self.leg_rest_length_m,
        )?;
        check_range("character.foot_width_m", self.foot_width_m, 0.0, 1.0)?;
        check_range(
            "character.step_width_m",
            self.step_width_m,
            0.0,
            self.leg_rest_length_m,
        )?;
        check_range(
            "character.swing_duration_s",
            self.swing_duration_s,
            0.1,
            2.0,
        )?;
        check_range(
            "character.max_step_length_m",
            self.max_step_length_m,
            0.05,
            2.0 * self.leg_rest_length_m,
        )?;
        check_range(
            "character.swing_clearance_m",
            self.swing_clearance_m,
            0.0,
            1.0,
        )?;
        check_range(
            "character.pull_bias_gain_m",
            self.pull_bias_gain_m,
            0.0,
            5.0,
        )?;
        check_positive(
            "character.max_leg_force_body_weights",
            self.max_leg_force_body_weights,
            1.0e3,
        )?;
        check_range(
            "character.upright_stiffness_per_s2",
            self.upright_stiffness_per_s2,
            0.0,
            1.0e4,
        )?;
        check_range(
            "character.upright_damping_per_s",
            self.upright_damping_per_s,
            0.0,
            1.0e3,
        )?;
        check_range(
            "character.max_upright_torque_nm",
            self.max_upright_torque_nm,
            0.0,
            1.0e5,
        )?;
        check_range(
            "character.fall_height_fraction",
            self.fall_height_fraction,
            0.0,
            0.95,
        )?;
        check_range("character.fall_tilt_rad", self.fall_tilt_rad, 0.05, 3.2)?;
        check_range("character.max_speed_mps", self.max_speed_mps, 0.0, 20.0)?;
        check_range("character.turn_rate_rps", self.turn_rate_rps, 0.01, 50.0)?;
        check_range(
            "character.max_step_height_m",
            self.max_step_height_m,
            0.0,
            0.5 * self.leg_rest_length_m,
        )?;
        check_range(
            "character.step_trigger_margin_m",
            self.step_trigger_margin_m,
            -0.5,
            0.5,
        )?;
        Ok(())
    }

    /// Body-frame principal moments of inertia (x lateral = roll axis... see docs), kg m^2.
    ///
    /// The body is a solid box of height `body_height_m`, width 0.35 m and depth 0.2 m:
    /// `I = m/12 (a^2 + b^2)` about each principal axis. x: lateral (pitch axis), y: up (yaw),
    /// z: forward (roll axis). Pitch and roll are much larger than yaw, as for a standing person.
    pub fn inertia_body_kgm2(&self) -> glam::DVec3 {
        let (h, w, d) = (self.body_height_m, 0.35, 0.2);
        let m = self.mass_kg / 12.0;
        glam::DVec3::new(
            m * (h * h + d * d),
            m * (w * w + d * d),
            m * (h * h + w * w),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every number of the parameters, by name, with a setter: a NaN in any of them must be
    /// refused and named.
    type Setter = fn(&mut CharacterParams, f64);

    fn numeric_fields() -> Vec<(&'static str, Setter)> {
        vec![
            ("character.mass_kg", |p, v| p.mass_kg = v),
            ("character.leg_rest_length_m", |p, v| {
                p.leg_rest_length_m = v
            }),
            ("character.friction_coefficient", |p, v| {
                p.friction_coefficient = v
            }),
            ("character.hip_half_width_m", |p, v| p.hip_half_width_m = v),
            ("character.body_height_m", |p, v| p.body_height_m = v),
            ("character.foot_length_m", |p, v| p.foot_length_m = v),
            ("character.foot_width_m", |p, v| p.foot_width_m = v),
            ("character.step_width_m", |p, v| p.step_width_m = v),
            ("character.swing_duration_s", |p, v| p.swing_duration_s = v),
            ("character.max_step_length_m", |p, v| {
                p.max_step_length_m = v
            }),
            ("character.swing_clearance_m", |p, v| {
                p.swing_clearance_m = v
            }),
            ("character.max_step_height_m", |p, v| {
                p.max_step_height_m = v
            }),
            ("character.pull_bias_gain_m", |p, v| p.pull_bias_gain_m = v),
            ("character.max_leg_force_body_weights", |p, v| {
                p.max_leg_force_body_weights = v
            }),
            ("character.upright_stiffness_per_s2", |p, v| {
                p.upright_stiffness_per_s2 = v
            }),
            ("character.upright_damping_per_s", |p, v| {
                p.upright_damping_per_s = v
            }),
            ("character.max_upright_torque_nm", |p, v| {
                p.max_upright_torque_nm = v
            }),
            ("character.fall_height_fraction", |p, v| {
                p.fall_height_fraction = v
            }),
            ("character.fall_tilt_rad", |p, v| p.fall_tilt_rad = v),
            ("character.max_speed_mps", |p, v| p.max_speed_mps = v),
            ("character.turn_rate_rps", |p, v| p.turn_rate_rps = v),
            ("character.step_trigger_margin_m", |p, v| {
                p.step_trigger_margin_m = v
            }),
        ]
    }

    #[test]
    fn defaults_are_valid() {
        assert!(CharacterParams::default().validate().is_ok());
    }

    #[test]
    fn the_defaults_of_every_valid_leg_length_are_valid_and_of_one_metre_are_the_defaults() {
        assert_eq!(
            CharacterParams::for_leg_length(1.0),
            CharacterParams::default()
        );
        for leg in [0.1, 0.2, 0.35, 0.5, 0.8, 1.2, 2.0, 5.0, 10.0] {
            for model in [LegModel::IMPULSE_DEFAULT, LegModel::SPRING_DEFAULT] {
                let p = CharacterParams {
                    leg_model: model.for_leg_length(leg),
                    ..CharacterParams::for_leg_length(leg)
                };
                p.validate()
                    .unwrap_or_else(|e| panic!("{leg} m leg, {model:?}: {e}"));
            }
        }
        // Out of range, the leg itself is named (not a length derived from it).
        let err = CharacterParams::for_leg_length(0.05)
            .validate()
            .unwrap_err();
        assert_eq!(err.field, "character.leg_rest_length_m");
    }

    #[test]
    fn nan_and_infinities_in_any_number_are_refused_and_named() {
        for (name, set) in numeric_fields() {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut p = CharacterParams::default();
                set(&mut p, bad);
                let err = p.validate().expect_err(name);
                assert_eq!(err.field, name, "{bad} in {name}");
            }
        }
    }
}
