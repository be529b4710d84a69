//! Building a world: loading a scenario or describing an empty one, adding characters and
//! setting their parameters.

use std::ffi::c_char;

use footwork_embed::glam::DVec2;
use footwork_embed::{
    CharacterInit, EmbedError, ParamError, Simulation, Terrain, TerrainPiece, WorldParams,
};

use crate::args::{id_of, slice_in, str_in, write_out};
use crate::handle::{with_world, Failure};
use crate::types::{dvec3, vec3};
use crate::*;

/// A whole, non-negative count given as a double (a terrain parameter).
fn whole_count(field: &str, value: f64) -> Result<u32, EmbedError> {
    if value.is_finite() && value >= 0.0 && value.fract() == 0.0 && value <= u32::MAX as f64 {
        Ok(value as u32)
    } else {
        Err(ParamError::new(field, value, "a whole number >= 0").into())
    }
}

/// The core's terrain piece for a C description (the core validates the values, a grid's
/// height count included, when the world is built).
///
/// # Safety
/// `piece.heights` is NULL or points to `piece.heights_len` values that live for the call.
unsafe fn terrain_piece(index: usize, piece: &FwTerrainPiece) -> Result<TerrainPiece, Failure> {
    let p = piece.params;
    let field = |name: &str| format!("terrain[{index}].{name}");
    Ok(match piece.kind {
        FW_TERRAIN_FLAT => TerrainPiece::Flat { height_m: p[0] },
        FW_TERRAIN_BLOCK => TerrainPiece::Block {
            min_xz: DVec2::new(p[0], p[1]),
            max_xz: DVec2::new(p[2], p[3]),
            top_m: p[4],
        },
        FW_TERRAIN_RAMP => TerrainPiece::Ramp {
            start_xz: DVec2::new(p[0], p[1]),
            heading_rad: p[2],
            angle_rad: p[3],
            up_length_m: p[4],
            top_length_m: p[5],
            down_length_m: p[6],
        },
        FW_TERRAIN_STAIRS => TerrainPiece::Stairs {
            start_xz: DVec2::new(p[0], p[1]),
            heading_rad: p[2],
            rise_m: p[3],
            run_m: p[4],
            steps_up: whole_count(&field("steps_up"), p[5])?,
            top_length_m: p[6],
            steps_down: whole_count(&field("steps_down"), p[7])?,
        },
        FW_TERRAIN_HILLS => TerrainPiece::Hills {
            amplitude_m: p[0],
            wavelength_m: p[1],
            offset_m: p[2],
        },
        FW_TERRAIN_GRID => {
            let nx = whole_count(&field("nx"), p[3])? as usize;
            let nz = whole_count(&field("nz"), p[4])? as usize;
            // SAFETY: the caller's contract on `heights`.
            let heights = unsafe { slice_in(piece.heights, piece.heights_len, &field("heights")) }?;
            TerrainPiece::Grid {
                origin_xz: DVec2::new(p[0], p[1]),
                cell_m: p[2],
                nx,
                nz,
                heights_m: heights.to_vec(),
            }
        }
        kind => {
            let allowed = "FW_TERRAIN_FLAT (0) to FW_TERRAIN_GRID (5)";
            return Err(
                EmbedError::from(ParamError::new(field("kind"), kind.into(), allowed)).into(),
            );
        }
    })
}

/// Replaces the world's content by the built-in scenario `name` ("walk_path", ...) at time
/// 0, with its timed commands. On error the world is unchanged.
///
/// # Safety
/// `world` is a live handle; `name` a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn fw_world_load_builtin(
    world: *mut FwWorld,
    name: *const c_char,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let name = str_in(name, "name")?;
            w.sim = Simulation::from_builtin(name)?;
            Ok(())
        })
    }
}

/// Replaces the world's content by the scenario in `toml_text` (the format of the
/// repository's `scenarios/`), at time 0 with its timed commands. `source_name` names it in
/// error messages (`source:line:col: ...`); NULL gives "scenario.toml". On error the world
/// is unchanged.
///
/// # Safety
/// `world` is a live handle; `toml_text` a NUL-terminated string; `source_name` NULL or one.
#[no_mangle]
pub unsafe extern "C" fn fw_world_load_toml(
    world: *mut FwWorld,
    toml_text: *const c_char,
    source_name: *const c_char,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let text = str_in(toml_text, "toml_text")?;
            let source = if source_name.is_null() {
                "scenario.toml"
            } else {
                str_in(source_name, "source_name")?
            };
            w.sim = Simulation::from_toml(text, source)?;
            Ok(())
        })
    }
}

/// Replaces the world's content by an empty world (no characters) of `desc` (NULL: the
/// defaults) on the terrain of `piece_count` pieces (0: flat ground at height 0). On error
/// the world is unchanged.
///
/// # Safety
/// `world` is a live handle; `desc` NULL or one struct; `pieces` NULL (count 0) or
/// `piece_count` structs.
#[no_mangle]
pub unsafe extern "C" fn fw_world_load_empty(
    world: *mut FwWorld,
    desc: *const FwWorldDesc,
    pieces: *const FwTerrainPiece,
    piece_count: usize,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let mut params = WorldParams::default();
            if let Some(d) = desc.as_ref() {
                params.dt_s = d.dt_s;
                params.gravity_mps2 = d.gravity_mps2;
            }
            let pieces = slice_in(pieces, piece_count, "pieces")?;
            params.terrain = Terrain {
                pieces: pieces
                    .iter()
                    .enumerate()
                    .map(|(i, p)| terrain_piece(i, p))
                    .collect::<Result<_, _>>()?,
            };
            w.sim = Simulation::new(params)?;
            Ok(())
        })
    }
}

/// Writes the defaults of a character's start (at the origin, heading +Z, straight legs, at
/// rest) to `out_init`.
///
/// # Safety
/// `out_init` is NULL or writable for one struct.
#[no_mangle]
pub unsafe extern "C" fn fw_character_init_default(out_init: *mut FwCharacterInit) -> FwStatus {
    let d = CharacterInit::default();
    let init = FwCharacterInit {
        position_x: d.position_xz.x,
        position_z: d.position_xz.y,
        heading_rad: d.heading_rad,
        leg_length_fraction: d.leg_length_fraction,
        drop_height_m: d.drop_height_m,
        velocity_mps: vec3(d.velocity_mps),
        angular_velocity_rps: vec3(d.angular_velocity_rps),
    };
    // SAFETY: the caller's contract on `out_init`.
    match unsafe { write_out(out_init, init, "out_init") } {
        Ok(()) => FwStatus::Ok,
        Err(f) => f.status,
    }
}

/// Adds a character to the world and writes its id to `out_id`. `init` (NULL: the defaults
/// of [`fw_character_init_default`]) says where and how it starts; its parameters are the
/// defaults with `param_count` of them set by name, `param_names[i]` to `param_values[i]`
/// (the scenario format's keys: "mass_kg", "leg_rest_length_m", "friction_coefficient",
/// "leg.impulse.restitution", "leg.spring_damper.frequency_hz", ...; a flag as 0 or 1). As in
/// a scenario file, the defaults follow a given leg length and a `leg.spring_damper.*` name
/// selects the spring-damper leg. An unknown name or a value out of range is
/// `FW_STATUS_INVALID_ARGUMENT` naming it, and no character is added. The character is
/// steered by the host's commands (it has no scenario commands).
///
/// # Safety
/// `world` is a live handle; `init` NULL or one struct; `param_names` and `param_values`
/// NULL (count 0) or `param_count` entries (the names NUL-terminated strings); `out_id`
/// writable.
#[no_mangle]
pub unsafe extern "C" fn fw_world_add_character(
    world: *mut FwWorld,
    init: *const FwCharacterInit,
    param_names: *const *const c_char,
    param_values: *const f64,
    param_count: usize,
    out_id: *mut u32,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            if out_id.is_null() {
                return Err(Failure::null("out_id"));
            }
            let names = slice_in(param_names, param_count, "param_names")?;
            let values = slice_in(param_values, param_count, "param_values")?;
            let mut pairs = Vec::with_capacity(param_count);
            for (i, (&name, &value)) in names.iter().zip(values).enumerate() {
                pairs.push((str_in(name, &format!("param_names[{i}]"))?, value));
            }
            let params = Simulation::character_params_from(&pairs)?;
            let init = match init.as_ref() {
                None => CharacterInit::default(),
                Some(i) => CharacterInit {
                    position_xz: DVec2::new(i.position_x, i.position_z),
                    heading_rad: i.heading_rad,
                    leg_length_fraction: i.leg_length_fraction,
                    drop_height_m: i.drop_height_m,
                    velocity_mps: dvec3(i.velocity_mps),
                    angular_velocity_rps: dvec3(i.angular_velocity_rps),
                },
            };
            if w.sim.next_character_id() >= u32::MAX as usize {
                return Err(Failure::invalid(
                    "the world has handed out the most character ids a u32 can name",
                ));
            }
            let id = w.sim.add_character(params, init)?;
            write_out(out_id, id as u32, "out_id")
        })
    }
}

/// Removes character `id` from the world: the others keep their ids and states, and step on
/// as in a world that never held it (a bridge or box keeps what it did to them). Its id is
/// not handed out again: a later call with it is `FW_STATUS_UNKNOWN_ID` ("character N was
/// removed").
///
/// # Safety
/// `world` is a live handle.
#[no_mangle]
pub unsafe extern "C" fn fw_world_remove_character(world: *mut FwWorld, id: u32) -> FwStatus {
    // SAFETY: the header's contract on `world`.
    unsafe { with_world(world, |w| Ok(w.sim.remove_character(id_of(id))?)) }
}

/// Sets one parameter of character `id` by name (the names of [`fw_world_add_character`]),
/// checked against its range and with the others; mass and body kind stay as built. On
/// error nothing changes.
///
/// # Safety
/// `world` is a live handle; `name` a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn fw_character_set_param(
    world: *mut FwWorld,
    id: u32,
    name: *const c_char,
    value: f64,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let name = str_in(name, "name")?;
            Ok(w.sim.set_param(id_of(id), name, value)?)
        })
    }
}

/// Writes one parameter of character `id`, by name, to `out_value` (a flag as 0 or 1).
///
/// # Safety
/// `world` is a live handle; `name` a NUL-terminated string; `out_value` writable.
#[no_mangle]
pub unsafe extern "C" fn fw_character_get_param(
    world: *mut FwWorld,
    id: u32,
    name: *const c_char,
    out_value: *mut f64,
) -> FwStatus {
    // SAFETY: the pointers follow the header's contract.
    unsafe {
        with_world(world, |w| {
            let name = str_in(name, "name")?;
            let value = w.sim.param(id_of(id), name)?;
            write_out(out_value, value, "out_value")
        })
    }
}
