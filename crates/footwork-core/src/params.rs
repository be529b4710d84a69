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

/// The table of a character's scalar parameters: for each, its kind (`number` or `flag`),
/// name, default (for the default person with a 1 m leg), unit, allowed range (`from lo` is
/// `lo <= value`, `above lo` is `lo < value`; `to hi` is `value <= hi`, `to_leg k` is `value <=
/// k l` with `l` the leg rest length) and doc. It is the one
/// place a parameter is added: [`CharacterParams`], its [`Default`], its
/// [`validate`](CharacterParams::validate), its by-name [`set`](CharacterParams::set) and
/// [`get`](CharacterParams::get), the public [`CHARACTER_PARAMS`] table (the C library, the
/// Python package and the docs' parameter table read it) and the scenario schema's
/// `[[characters]]` keys (`footwork-scenes`) are all made from it.
///
/// The macro calls `$callback!` with the table; `footwork-scenes` uses it to declare its
/// schema. The order is the order of validation (the first invalid field is reported).
#[macro_export]
macro_rules! character_param_table {
    ($callback:ident) => {
        $callback! {
            number mass_kg = 70.0, "kg", above 0.0, to 1.0e4, "Body mass m (the paper's 70 kg).";
            number leg_rest_length_m = 1.0, "m", from 0.1, to 10.0, "Leg rest length l from hip to foot contact (the paper's 1 m).";
            number friction_coefficient = 0.8, "-", from 0.0, to 10.0, "Coulomb friction coefficient mu at the foot.";
            flag oriented_body = true, "bool", from 0.0, to 1.0, "The oriented (elongated rigid) body; false gives the paper's point mass.";
            number hip_half_width_m = 0.1, "m", from 0.0, to_leg 0.5, "Lateral offset of each hip from the CoM in the body frame (0 for the point mass).";
            number body_height_m = 0.8, "m", above 0.0, to 10.0, "Height of the box the body's inertia is computed from.";
            number foot_length_m = 0.2, "m", from 0.0, to_leg 1.0, "Foot support length heel to toe; the ankle moves the centre of pressure within it.";
            number foot_width_m = 0.08, "m", from 0.0, to 1.0, "Foot support width.";
            number step_width_m = 0.2, "m", from 0.0, to_leg 1.0, "Nominal lateral distance between the feet while walking.";
            number swing_duration_s = 0.45, "s", from 0.1, to 2.0, "Swing duration of one step.";
            number max_step_length_m = 1.2, "m", from 0.05, to_leg 2.0, "Largest horizontal distance of a foothold from the stance foot.";
            number swing_clearance_m = 0.08, "m", from 0.0, to 1.0, "Apex clearance of the swing foot above the terrain between footholds.";
            flag pull_bias_enabled = true, "bool", from 0.0, to 1.0, "Eq 8: add the push/pull bias to the step distance.";
            number pull_bias_gain_m = 0.4, "m", from 0.0, to 5.0, "Eq 8's scaling k_p (the paper's 0.4), m per unit of beta.";
            flag push_off_enabled = true, "bool", from 0.0, to 1.0, "Push-off along the trailing leg at touchdown replaces the collision loss (Kuo 2002).";
            number max_leg_force_body_weights = 10.0, "body weights", above 0.0, to 1.0e3, "Cap on the magnitude of any leg's force (impulse per step / (m g dt)).";
            number upright_stiffness_per_s2 = 400.0, "1/s^2", from 0.0, to 1.0e4, "Stiffness of the bounded upright (hip and ankle stand-in) torque, scaled by the inertia.";
            number upright_damping_per_s = 40.0, "1/s", from 0.0, to 1.0e3, "Damping of the upright torque, scaled by the inertia.";
            number max_upright_torque_nm = 400.0, "N m", from 0.0, to 1.0e5, "Bound on the upright torque.";
            number fall_height_fraction = 0.5, "of l", from 0.0, to 0.95, "A fall is declared when the CoM is lower than this fraction of the leg rest length above the terrain.";
            number fall_tilt_rad = 1.0, "rad", from 0.05, to 3.2, "A fall is declared when the body's up axis tilts past this angle (oriented body).";
            number max_speed_mps = 3.0, "m/s", from 0.0, to 20.0, "Fastest walking speed the planner commands.";
            number turn_rate_rps = 0.8, "rad/s", from 0.01, to 50.0, "Largest rate at which the steering heading turns.";
            number max_step_height_m = 0.2, "m", from 0.0, to_leg 0.5, "Largest height difference between the stance foot and a new foothold.";
            flag get_up = false, "bool", from 0.0, to 1.0, "After a fall and lying still for 0.8 s, the character gets up and its command resumes (off: it stays down, as a study of falls wants; hosts turn it on).";
            number step_trigger_margin_m = 0.03, "m", from -0.5, to 0.5, "Standing, a step starts when the capture point comes within this distance of the support polygon's edge (people step before the ankle is at its limit).";
        }
    };
}

/// A bound of a parameter's range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// A fixed value, in the parameter's unit.
    Fixed(f64),
    /// This many times the character's leg rest length, m.
    TimesLeg(f64),
}

impl Bound {
    /// The bound's value for a character with leg rest length `leg_m` (m).
    pub fn value(self, leg_m: f64) -> f64 {
        match self {
            Bound::Fixed(v) => v,
            Bound::TimesLeg(k) => k * leg_m,
        }
    }
}

impl std::fmt::Display for Bound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Bound::Fixed(v) => write!(f, "{v}"),
            Bound::TimesLeg(k) if *k == 1.0 => write!(f, "l"),
            Bound::TimesLeg(k) if *k == 0.5 => write!(f, "l/2"),
            Bound::TimesLeg(k) => write!(f, "{k} l"),
        }
    }
}

/// Whether a parameter is a number or a flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// A real number in its range.
    Number,
    /// A boolean, set by name as 0 (false) or 1 (true).
    Flag,
}

/// One parameter of a character: a row of [`CHARACTER_PARAMS`] or [`LEG_PARAMS`].
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    /// Its name: the field of [`CharacterParams`] and the key of a scenario's
    /// `[[characters]]` table (`leg.impulse.restitution` and the like for the leg model).
    pub name: &'static str,
    /// A number or a flag.
    pub kind: ParamKind,
    /// The default person's value (a 1 m leg; flags as 0 or 1).
    pub default: f64,
    /// Unit (`-` for a ratio, `bool` for a flag).
    pub unit: &'static str,
    /// Smallest allowed value.
    pub min: Bound,
    /// Whether the smallest value itself is excluded (`(min, max]`).
    pub min_excluded: bool,
    /// Largest allowed value.
    pub max: Bound,
    /// What it is.
    pub doc: &'static str,
    /// Reads it (a number, or 0 / 1 for a flag); `None` when it is a parameter of the other
    /// leg model.
    get: fn(&CharacterParams) -> Option<f64>,
    /// Writes it, unchecked; false when it is a parameter of the other leg model.
    put: fn(&mut CharacterParams, f64) -> bool,
}

impl ParamSpec {
    /// The core's field name in errors: `character.` and the name (`character.leg.x` for the
    /// leg model's parameters).
    pub fn error_field(&self) -> String {
        format!(
            "character.{}",
            self.name
                .replace(".impulse.", ".")
                .replace(".spring_damper.", ".")
        )
    }

    /// The allowed range as the docs write it, e.g. `(0, 10000]` or `[0, l/2]`.
    pub fn range_text(&self) -> String {
        match self.kind {
            ParamKind::Flag => "true or false".to_string(),
            ParamKind::Number => format!(
                "{}{}, {}]",
                if self.min_excluded { "(" } else { "[" },
                self.min,
                self.max
            ),
        }
    }

    /// Checks `value` for a character with leg rest length `leg_m` (m).
    pub fn check(&self, value: f64, leg_m: f64) -> Result<(), ParamError> {
        let field = self.error_field();
        match self.kind {
            ParamKind::Flag if value == 0.0 || value == 1.0 => Ok(()),
            ParamKind::Flag => Err(ParamError::new(field, value, "0 (false) or 1 (true)")),
            ParamKind::Number if self.min_excluded => {
                check_positive(&field, value, self.max.value(leg_m))
            }
            ParamKind::Number => {
                check_range(&field, value, self.min.value(leg_m), self.max.value(leg_m))
            }
        }
    }
}

/// Builds `CharacterParams`, its default and its table from [`character_param_table!`].
macro_rules! define_character_params {
    ($( $kind:ident $name:ident = $default:expr, $unit:literal, $lo_kind:ident $lo:literal, $hi_kind:ident $hi:literal, $doc:literal; )*) => {
        /// Parameters of one character. Construct with `CharacterParams::default()` (or
        /// [`CharacterParams::for_leg_length`]) and change fields, or set them by name with
        /// [`CharacterParams::set`]; then [`validate`](Self::validate) (the world does so when
        /// the character is added). Every scalar field is a row of [`CHARACTER_PARAMS`].
        #[derive(Debug, Clone, PartialEq)]
        pub struct CharacterParams {
            /// Which leg model holds the body up (its parameters are [`LEG_PARAMS`]).
            pub leg_model: LegModel,
            $(
                #[doc = concat!($doc, " Unit: ", $unit, "; default ", stringify!($default), ".")]
                pub $name: define_character_params!(@ty $kind),
            )*
        }

        impl Default for CharacterParams {
            fn default() -> Self {
                Self {
                    leg_model: LegModel::IMPULSE_DEFAULT,
                    $( $name: $default, )*
                }
            }
        }

        /// Every scalar parameter of [`CharacterParams`], in the order they are validated.
        pub const CHARACTER_PARAMS: &[ParamSpec] = &[
            $(
                ParamSpec {
                    name: stringify!($name),
                    kind: define_character_params!(@kind $kind),
                    default: define_character_params!(@get $kind $default),
                    unit: $unit,
                    min: Bound::Fixed($lo),
                    min_excluded: define_character_params!(@excluded $lo_kind),
                    max: define_character_params!(@max $hi_kind $hi),
                    doc: $doc,
                    get: |p| Some(define_character_params!(@get $kind p.$name)),
                    put: |p, v| {
                        p.$name = define_character_params!(@put $kind v);
                        true
                    },
                },
            )*
        ];
    };
    (@ty number) => { f64 };
    (@ty flag) => { bool };
    (@kind number) => { ParamKind::Number };
    (@kind flag) => { ParamKind::Flag };
    (@get number $e:expr) => { $e };
    (@get flag $e:expr) => { if $e { 1.0 } else { 0.0 } };
    (@put number $v:expr) => { $v };
    (@put flag $v:expr) => { $v != 0.0 };
    (@excluded above) => { true };
    (@excluded from) => { false };
    (@max to $v:literal) => { Bound::Fixed($v) };
    (@max to_leg $k:literal) => { Bound::TimesLeg($k) };
}

character_param_table!(define_character_params);

/// A row of [`LEG_PARAMS`]: the number `$field` of the leg model `LegModel::$model` (read as
/// `None` and refused when set on a character with the other model), in `[lo, hi]`.
macro_rules! leg_param {
    ($name:literal, $model:ident . $field:ident = $default:literal, $unit:literal, from $lo:literal, to $hi:literal, $doc:literal) => {
        ParamSpec {
            name: $name,
            kind: ParamKind::Number,
            default: $default,
            unit: $unit,
            min: Bound::Fixed($lo),
            min_excluded: false,
            max: Bound::Fixed($hi),
            doc: $doc,
            get: |p| match p.leg_model {
                LegModel::$model { $field, .. } => Some($field),
                _ => None,
            },
            put: |p, v| match &mut p.leg_model {
                LegModel::$model { $field, .. } => {
                    *$field = v;
                    true
                }
                _ => false,
            },
        }
    };
}

/// The leg model's parameters, by the scenario's names; each belongs to one of the two models
/// (reading or setting it on a character with the other model is refused).
pub const LEG_PARAMS: &[ParamSpec] = &[
    leg_param!("leg.impulse.restitution", Impulse.restitution = 0.0, "-", from 0.0, to 1.0,
        "Impulse leg: coefficient of restitution e of the leg-foot contact."),
    leg_param!("leg.impulse.knee_bias_rate_per_s", Impulse.knee_bias_rate_per_s = 5.0, "1/s", from 0.0, to 50.0,
        "Impulse leg: Eq 5's bent-knee bias rate k_b (the paper's 0.1 to 5)."),
    leg_param!("leg.spring_damper.frequency_hz", SpringDamper.frequency_hz = 3.0, "Hz", from 0.2, to 20.0,
        "Spring leg (Eq 1): natural frequency of the body on one leg."),
    leg_param!("leg.spring_damper.damping_ratio", SpringDamper.damping_ratio = 0.3, "-", from 0.0, to 5.0,
        "Spring leg: damping ratio zeta (1 = critical)."),
];

/// Every parameter of a character: [`CHARACTER_PARAMS`] then [`LEG_PARAMS`].
pub fn param_specs() -> impl Iterator<Item = &'static ParamSpec> {
    CHARACTER_PARAMS.iter().chain(LEG_PARAMS)
}

/// The docs' parameter table (Markdown) made from [`param_specs`]: key, unit, default,
/// allowed range (`l` is the leg rest length), what it is. `footwork-scenes`'s
/// `scenarios/README.md` holds it, and a test checks that it is this table.
pub fn params_markdown_table() -> String {
    let mut out = String::from(
        "| key | unit | default | allowed | what |\n| --- | --- | --- | --- | --- |\n",
    );
    for spec in param_specs() {
        let default = match spec.kind {
            ParamKind::Flag if spec.default != 0.0 => "true".to_string(),
            ParamKind::Flag => "false".to_string(),
            ParamKind::Number => format!("{}", spec.default),
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            spec.name,
            spec.unit,
            default,
            spec.range_text(),
            spec.doc
        ));
    }
    out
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

    /// Checks every field, in the order of [`CHARACTER_PARAMS`] then the leg model's; the
    /// first invalid one is returned as a [`ParamError`].
    pub fn validate(&self) -> Result<(), ParamError> {
        let leg_m = self.leg_rest_length_m;
        for spec in param_specs() {
            if let Some(value) = (spec.get)(self) {
                spec.check(value, leg_m)?;
            }
        }
        Ok(())
    }

    /// The row of [`CHARACTER_PARAMS`] or [`LEG_PARAMS`] called `name`.
    pub fn spec(name: &str) -> Option<&'static ParamSpec> {
        param_specs().find(|s| s.name == name)
    }

    /// The parameter called `name` (a flag as 0 or 1). An unknown name, or a parameter of
    /// the leg model the character does not have, is a [`ParamError`].
    pub fn get(&self, name: &str) -> Result<f64, ParamError> {
        let spec = Self::spec(name).ok_or_else(|| unknown_param(name))?;
        (spec.get)(self).ok_or_else(|| other_leg_model(spec, self))
    }

    /// Sets the parameter called `name` to `value` (a flag as 0 or 1) after checking it
    /// against its range for this character's leg (other fields are not re-checked: a new leg
    /// length may leave a length that depends on it out of range, which
    /// [`validate`](Self::validate) reports). On error nothing changes.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let spec = Self::spec(name).ok_or_else(|| unknown_param(name))?;
        spec.check(value, self.leg_rest_length_m)?;
        if (spec.put)(self, value) {
            Ok(())
        } else {
            Err(other_leg_model(spec, self))
        }
    }

    /// Sets the parameter called `name` without checking its value (the scenario loader
    /// sets every given value, then validates them together). Returns false for an unknown
    /// name or a parameter of the leg model the character does not have.
    pub fn set_unchecked(&mut self, name: &str, value: f64) -> bool {
        Self::spec(name).is_some_and(|spec| (spec.put)(self, value))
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

/// The error for a name no parameter has.
fn unknown_param(name: &str) -> ParamError {
    let names: Vec<&str> = param_specs().map(|s| s.name).collect();
    ParamError::new(
        format!("character.{name}"),
        f64::NAN,
        format!("a parameter name: {}", names.join(", ")),
    )
}

/// The error for a parameter of the leg model the character does not have.
fn other_leg_model(spec: &ParamSpec, params: &CharacterParams) -> ParamError {
    let model = match params.leg_model {
        LegModel::Impulse { .. } => "the impulse leg",
        LegModel::SpringDamper { .. } => "the spring-damper leg",
    };
    ParamError::new(
        spec.error_field(),
        f64::NAN,
        format!("a parameter of {model}, which this character has"),
    )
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
    fn the_table_has_every_numeric_field_and_reads_and_writes_it() {
        // Every number the NaN test knows is a row of the table, and set / get reach it.
        for (name, set) in numeric_fields() {
            let key = name.trim_start_matches("character.");
            let spec =
                CharacterParams::spec(key).unwrap_or_else(|| panic!("{key} not in the table"));
            let mut by_name = CharacterParams::default();
            let mut by_field = CharacterParams::default();
            let value = (spec.get)(&by_name).unwrap() * 0.9 + spec.min.value(1.0) * 0.1;
            by_name
                .set(key, value)
                .unwrap_or_else(|e| panic!("{key}: {e}"));
            set(&mut by_field, value);
            assert_eq!(by_name, by_field, "{key}");
            assert_eq!(by_name.get(key).unwrap(), value, "{key}");
            // Out of range is refused with the error validate gives, and changes nothing.
            let err = by_name.set(key, f64::NAN).unwrap_err();
            assert_eq!(err.field, name);
            assert_eq!(by_name, by_field, "{key}");
        }
        // The table's defaults are `Default`'s (the spring leg's those of its default model).
        let d = CharacterParams::default();
        let spring = CharacterParams {
            leg_model: LegModel::SPRING_DEFAULT,
            ..CharacterParams::default()
        };
        for spec in param_specs() {
            let value = (spec.get)(&d).or_else(|| (spec.get)(&spring));
            assert_eq!(value, Some(spec.default), "{}", spec.name);
        }
    }

    #[test]
    fn flags_and_leg_parameters_are_set_by_name() {
        let mut p = CharacterParams::default();
        p.set("oriented_body", 0.0).unwrap();
        assert!(!p.oriented_body);
        assert_eq!(
            p.set("oriented_body", 0.5).unwrap_err().allowed,
            "0 (false) or 1 (true)"
        );
        p.set("leg.impulse.restitution", 0.25).unwrap();
        assert_eq!(
            p.leg_model,
            LegModel::Impulse {
                restitution: 0.25,
                knee_bias_rate_per_s: 5.0
            }
        );
        // A parameter of the other leg model, or of no model, is refused and changes nothing.
        let before = p.clone();
        assert!(p.set("leg.spring_damper.frequency_hz", 2.0).is_err());
        assert!(p.get("leg.spring_damper.frequency_hz").is_err());
        assert!(p
            .set("mass_kgg", 70.0)
            .unwrap_err()
            .allowed
            .contains("mass_kg"));
        assert_eq!(p, before);
        // A range relative to the leg follows the leg.
        assert!(p.set("hip_half_width_m", 0.45).is_ok());
        p.set("leg_rest_length_m", 0.5).unwrap();
        assert_eq!(
            p.validate().unwrap_err().field,
            "character.hip_half_width_m"
        );
    }

    #[test]
    fn the_docs_table_has_a_row_per_parameter() {
        let table = params_markdown_table();
        assert_eq!(table.lines().count(), 2 + param_specs().count());
        assert!(table.contains("| `mass_kg` | kg | 70 | (0, 10000] | Body mass m"));
        assert!(table.contains("| `hip_half_width_m` | m | 0.1 | [0, l/2] |"));
        assert!(table.contains("| `oriented_body` | bool | true | true or false |"));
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
