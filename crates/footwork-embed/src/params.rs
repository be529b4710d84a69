//! Character parameters by name, the one path every host takes from the names a user writes
//! (the scenario format's keys, the core's parameter table `footwork_core::params::
//! CHARACTER_PARAMS` and `LEG_PARAMS`) to a [`CharacterParams`]: the defaults scaled to the
//! leg given, the leg model chosen by the names or asked for by kind, each value checked
//! against its range. The C library, the browser build and the Python package call these
//! functions; none picks defaults or a leg model itself.

pub use footwork_core::params::{param_specs, ParamSpec};
use footwork_core::{CharacterParams, LegModel, ParamError};

/// Which of the two leg models: the paper's rigid impulse leg or the spring-damper leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegKind {
    /// `LegModel::Impulse`.
    Impulse,
    /// `LegModel::SpringDamper`.
    SpringDamper,
}

impl LegKind {
    /// The kind of a leg model.
    pub fn of(model: &LegModel) -> Self {
        match model {
            LegModel::Impulse { .. } => LegKind::Impulse,
            LegModel::SpringDamper { .. } => LegKind::SpringDamper,
        }
    }

    /// The prefix of this model's parameter names (`leg.impulse.`, `leg.spring_damper.`).
    pub fn param_prefix(self) -> &'static str {
        match self {
            LegKind::Impulse => "leg.impulse.",
            LegKind::SpringDamper => "leg.spring_damper.",
        }
    }

    /// This model at its defaults for a leg of `leg_rest_length_m` (the 1 m defaults scaled
    /// by `LegModel::for_leg_length`, as a scenario file's are).
    pub fn defaults_for_leg(self, leg_rest_length_m: f64) -> LegModel {
        let model = match self {
            LegKind::Impulse => LegModel::IMPULSE_DEFAULT,
            LegKind::SpringDamper => LegModel::SPRING_DEFAULT,
        };
        model.for_leg_length(leg_rest_length_m)
    }
}

/// Character parameters from `(name, value)` pairs, named as in the scenario format and the
/// core's parameter table (`mass_kg`, `friction_coefficient`, `leg.impulse.restitution`, ...;
/// a flag as 0 or 1). As a scenario file does: the defaults not given follow the leg length
/// if one is given (`CharacterParams::for_leg_length`), and a `leg.spring_damper.*` name
/// selects the spring-damper leg (at its defaults for that leg). Each value is checked against
/// its range, in order; the first bad one is the error ([`param_key`] gives the name it was
/// given by). `Simulation::add_character` checks them together.
///
/// One default differs from a scenario file's: `get_up` is on ([`HOST_GET_UP`]), so that a
/// host's knocked-down character gets back into play; `("get_up", 0.0)` turns it off.
pub fn character_params_from(pairs: &[(&str, f64)]) -> Result<CharacterParams, ParamError> {
    let leg_m = pairs
        .iter()
        .rev()
        .find(|(name, _)| *name == "leg_rest_length_m")
        .map_or(CharacterParams::DEFAULT_LEG_REST_LENGTH_M, |(_, v)| *v);
    let mut params = CharacterParams::for_leg_length(leg_m);
    params.get_up = HOST_GET_UP;
    let spring = LegKind::SpringDamper.param_prefix();
    if pairs.iter().any(|(name, _)| name.starts_with(spring)) {
        params.leg_model = LegKind::SpringDamper.defaults_for_leg(leg_m);
    }
    for (name, value) in pairs {
        set_named(&mut params, name, *value)?;
    }
    Ok(params)
}

/// The `get_up` default of a host's characters ([`character_params_from`]): on. A scenario
/// file's characters keep the core's default (off, so that a study of falls counts them
/// down) unless the file sets it.
pub const HOST_GET_UP: bool = true;

/// `params.set(name, value)`, its error naming the parameter as the caller did: the name
/// and value it was given when the table has no such name (the core's error carries no
/// value then), else [`named_as_written`].
pub fn set_named(params: &mut CharacterParams, name: &str, value: f64) -> Result<(), ParamError> {
    params.set(name, value).map_err(|e| {
        if CharacterParams::spec(name).is_none() {
            ParamError::new(name, value, e.allowed)
        } else {
            named_as_written(e)
        }
    })
}

/// `params` with the leg model `kind`: unchanged if it already has that kind (its tuned
/// values kept), else that model at its defaults for the character's leg.
pub fn with_leg_kind(params: CharacterParams, kind: LegKind) -> CharacterParams {
    if LegKind::of(&params.leg_model) == kind {
        return params;
    }
    let leg_model = kind.defaults_for_leg(params.leg_rest_length_m);
    CharacterParams {
        leg_model,
        ..params
    }
}

/// The parameter name (a row of the core's table, as the user writes it) that a
/// [`ParamError`] of the parameters is about, if it is about one (its `field` the core's
/// dotted `character.…` path, or the name itself).
pub fn param_key(e: &ParamError) -> Option<&'static str> {
    param_specs()
        .find(|s| s.error_field() == e.field || s.name == e.field)
        .map(|s| s.name)
}

/// `e` with its field named as the user writes the parameter (`mass_kg`,
/// `leg.impulse.restitution`: [`param_key`]) when it is about a character parameter;
/// other errors (a world's, an initial state's) as they are. Every error of the embedding
/// API reads this way, so that each host names the key its caller wrote.
pub fn named_as_written(mut e: ParamError) -> ParamError {
    if let Some(key) = param_key(&e) {
        e.field = key.to_string();
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_follow_the_leg_and_a_spring_name_picks_the_spring_leg_scaled() {
        let leg_m = 0.81;
        let p = character_params_from(&[("leg_rest_length_m", leg_m)]).unwrap();
        assert_eq!(
            p,
            CharacterParams {
                get_up: true,
                ..CharacterParams::for_leg_length(leg_m)
            }
        );
        // A host turns the get-up off by name.
        let p = character_params_from(&[("get_up", 0.0)]).unwrap();
        assert!(!p.get_up);
        let e = character_params_from(&[("get_up", 0.5)]).unwrap_err();
        assert_eq!(param_key(&e), Some("get_up"), "{e}");
        let p = character_params_from(&[
            ("leg.spring_damper.damping_ratio", 0.4),
            ("leg_rest_length_m", leg_m),
        ])
        .unwrap();
        // The frequency the host did not give is the 3 Hz default scaled by 1/sqrt(0.81).
        let LegModel::SpringDamper {
            frequency_hz,
            damping_ratio,
        } = p.leg_model
        else {
            panic!("a spring name selects the spring leg: {:?}", p.leg_model)
        };
        assert!((frequency_hz - 3.0 / 0.9).abs() < 1e-12, "{frequency_hz}");
        assert_eq!(damping_ratio, 0.4);
    }

    #[test]
    fn switching_the_leg_kind_keeps_a_tuned_model_and_scales_a_new_one() {
        let leg_m = 1.21;
        let tuned = character_params_from(&[
            ("leg_rest_length_m", leg_m),
            ("leg.impulse.restitution", 0.2),
        ])
        .unwrap();
        assert_eq!(with_leg_kind(tuned.clone(), LegKind::Impulse), tuned);
        let spring = with_leg_kind(tuned.clone(), LegKind::SpringDamper);
        assert_eq!(
            spring.leg_model,
            LegModel::SPRING_DEFAULT.for_leg_length(leg_m)
        );
        // 3 Hz / sqrt(1.21) = 2.727 Hz: not the unscaled default.
        assert_ne!(spring.leg_model, LegModel::SPRING_DEFAULT);
        let back = with_leg_kind(spring, LegKind::Impulse);
        assert_eq!(
            back.leg_model,
            LegModel::IMPULSE_DEFAULT.for_leg_length(leg_m)
        );
        assert_eq!(back.mass_kg, tuned.mass_kg);
    }

    #[test]
    fn an_error_names_the_key_the_host_gave() {
        for (name, bad) in [
            ("mass_kg", 0.0),
            ("friction_coefficient", -1.0),
            ("leg.impulse.restitution", 2.0),
            ("leg.spring_damper.frequency_hz", f64::NAN),
        ] {
            let e = character_params_from(&[(name, bad)]).unwrap_err();
            assert_eq!(param_key(&e), Some(name), "{e}");
            assert!(e.value.is_nan() == bad.is_nan() && (bad.is_nan() || e.value == bad));
        }
        let e = named_as_written(
            character_params_from(&[("leg.impulse.restitution", 2.0)]).unwrap_err(),
        );
        assert_eq!(
            e.to_string(),
            "invalid `leg.impulse.restitution` = 2: allowed finite, in [0, 1]"
        );
        let e = character_params_from(&[("mass", 80.0)]).unwrap_err();
        assert_eq!(param_key(&e), None);
        assert_eq!((e.field.as_str(), e.value), ("mass", 80.0));
        assert!(e.allowed.contains("mass_kg"), "{}", e.allowed);
    }
}
