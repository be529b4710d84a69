//! The exported C ABI. Every function takes plain numbers and returns numbers or pointers
//! into buffers this module owns, so the host needs no glue code: it reads a returned
//! pointer with a `Float64Array` (or `Uint8Array` for text) over the exported memory, valid
//! until its next call into the module.
//!
//! Handles are small integers (1-based indices into a registry; 0 means failure). Text goes
//! in through [`ff_input`] (the host writes UTF-8 bytes at the pointer it returns) and out
//! through [`ff_text_ptr`] / [`ff_text_len`]. Setters return 0 on success and -1 on error,
//! with the message in the text buffer.
//!
//! The only `unsafe` here is the `#[no_mangle]` attribute, which the `unsafe_code` lint
//! flags because exported symbol names could clash at link time; the names all start with
//! `ff_` and this crate is linked alone into the .wasm. No raw pointer is ever dereferenced:
//! the host writes into and reads from buffers that are ordinary Rust `Vec`s.
#![allow(unsafe_code)]

use std::cell::RefCell;

use footwork_core::glam::DVec3;

use crate::{Sim, LAYOUT_VERSION};

thread_local! {
    static SIMS: RefCell<Vec<Option<Sim>>> = const { RefCell::new(Vec::new()) };
    static INPUT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
    static TEXT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
    static BYTES: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
}

fn set_text(s: &str) -> u32 {
    TEXT.with_borrow_mut(|t| {
        t.clear();
        t.extend_from_slice(s.as_bytes());
        t.len() as u32
    })
}

fn input_string(len: u32) -> Option<String> {
    INPUT.with_borrow(|b| {
        let bytes = b.get(..len as usize)?;
        String::from_utf8(bytes.to_vec()).ok()
    })
}

fn with_sim<R>(h: u32, f: impl FnOnce(&mut Sim) -> R) -> Option<R> {
    SIMS.with_borrow_mut(|sims| {
        let i = (h as usize).checked_sub(1)?;
        sims.get_mut(i)?.as_mut().map(f)
    })
}

fn register(sim: Sim) -> u32 {
    SIMS.with_borrow_mut(|sims| {
        if let Some(i) = sims.iter().position(Option::is_none) {
            sims[i] = Some(sim);
            i as u32 + 1
        } else {
            sims.push(Some(sim));
            sims.len() as u32
        }
    })
}

fn status(r: Option<Result<(), String>>) -> i32 {
    match r {
        Some(Ok(())) => 0,
        Some(Err(e)) => {
            set_text(&e);
            -1
        }
        None => {
            set_text("unknown simulation handle");
            -1
        }
    }
}

/// Registers a simulation built from the input text by `make`; 0 with the message in the
/// text buffer when the text is not UTF-8 or the scenario does not build.
fn build(len: u32, what: &str, make: impl FnOnce(&str) -> Result<Sim, String>) -> u32 {
    let Some(text) = input_string(len) else {
        set_text(&format!("{what} is not UTF-8"));
        return 0;
    };
    match make(&text) {
        Ok(sim) => register(sim),
        Err(e) => {
            set_text(&e);
            0
        }
    }
}

/// The buffer layout version ([`LAYOUT_VERSION`]).
#[no_mangle]
pub extern "C" fn ff_layout_version() -> u32 {
    LAYOUT_VERSION
}

/// Writes the code tables of `footwork_embed::codes` (phase, foot, gait, contact, support,
/// event kind) as JSON to the text buffer; returns its length. The buffers hold these codes.
#[no_mangle]
pub extern "C" fn ff_codes() -> u32 {
    set_text(&crate::codes_json())
}

/// Makes the input buffer `len` bytes long and returns where the host writes them.
#[no_mangle]
pub extern "C" fn ff_input(len: u32) -> *mut u8 {
    INPUT.with_borrow_mut(|b| {
        b.resize(len as usize, 0);
        b.as_mut_ptr()
    })
}

/// Start of the text buffer (UTF-8).
#[no_mangle]
pub extern "C" fn ff_text_ptr() -> *const u8 {
    TEXT.with_borrow(|t| t.as_ptr())
}

/// Length of the text buffer, bytes.
#[no_mangle]
pub extern "C" fn ff_text_len() -> u32 {
    TEXT.with_borrow(|t| t.len() as u32)
}

/// Writes the built-in scenario names, one a line, to the text buffer; returns its length.
#[no_mangle]
pub extern "C" fn ff_builtin_names() -> u32 {
    set_text(&footwork_embed::builtin_names().join("\n"))
}

/// Builds the built-in scenario named by the first `len` input bytes with the viewer's
/// defaults (`crate::viewer_defaults`); 0 on error.
#[no_mangle]
pub extern "C" fn ff_new_builtin(len: u32) -> u32 {
    build(len, "scenario name", Sim::builtin)
}

/// Builds a scenario from the TOML text in the first `len` input bytes with the viewer's
/// defaults (`crate::viewer_defaults`); 0 on error.
#[no_mangle]
pub extern "C" fn ff_new_toml(len: u32) -> u32 {
    build(len, "scenario text", |text| {
        Sim::from_toml(text, "viewer.toml")
    })
}

/// Frees a simulation (its handle may be reused).
#[no_mangle]
pub extern "C" fn ff_free(h: u32) {
    SIMS.with_borrow_mut(|sims| {
        if let Some(slot) = (h as usize).checked_sub(1).and_then(|i| sims.get_mut(i)) {
            *slot = None;
        }
    });
}

/// Steps up to `n` times; returns the steps taken (fewer after a divergence, see
/// [`ff_error`]).
#[no_mangle]
pub extern "C" fn ff_step(h: u32, n: u32) -> u32 {
    with_sim(h, |s| s.step(n)).unwrap_or(0)
}

/// The scenario's length in steps (its `duration_s / dt_s`).
#[no_mangle]
pub extern "C" fn ff_step_count(h: u32) -> f64 {
    with_sim(h, |s| s.step_count() as f64).unwrap_or(0.0)
}

/// Writes the error that stopped the simulation to the text buffer; returns its length
/// (0: none).
#[no_mangle]
pub extern "C" fn ff_error(h: u32) -> u32 {
    let e = with_sim(h, |s| s.error()).flatten();
    set_text(e.as_deref().unwrap_or(""))
}

/// The trajectory digest (`footwork_core::world_digest`) of the current state.
#[no_mangle]
pub extern "C" fn ff_digest(h: u32) -> u64 {
    with_sim(h, |s| s.digest()).unwrap_or(0)
}

/// Writes the state buffer and returns its start (length: [`ff_state_len`]).
#[no_mangle]
pub extern "C" fn ff_state(h: u32) -> *const f64 {
    with_sim(h, |s| s.write_state().as_ptr()).unwrap_or(std::ptr::null())
}

/// Length of the state buffer, f64 values.
#[no_mangle]
pub extern "C" fn ff_state_len(h: u32) -> u32 {
    with_sim(h, |s| s.state_buf().len() as u32).unwrap_or(0)
}

/// Start of the static world description (length: [`ff_info_len`]).
#[no_mangle]
pub extern "C" fn ff_info(h: u32) -> *const f64 {
    with_sim(h, |s| s.info_buf().as_ptr()).unwrap_or(std::ptr::null())
}

/// Length of the world description, f64 values.
#[no_mangle]
pub extern "C" fn ff_info_len(h: u32) -> u32 {
    with_sim(h, |s| s.info_buf().len() as u32).unwrap_or(0)
}

/// Drains the footstep events since the last call into the event buffer; returns its start
/// (length: [`ff_events_len`]).
#[no_mangle]
pub extern "C" fn ff_events(h: u32) -> *const f64 {
    with_sim(h, |s| s.take_events().as_ptr()).unwrap_or(std::ptr::null())
}

/// Length of the event buffer, f64 values.
#[no_mangle]
pub extern "C" fn ff_events_len(h: u32) -> u32 {
    with_sim(h, |s| s.event_buf().len() as u32).unwrap_or(0)
}

/// Length of the scratch buffer that [`ff_events`], [`ff_heights`], [`ff_skeleton`] and
/// [`ff_pose`] write, f64 values.
#[no_mangle]
pub extern "C" fn ff_scratch_len(h: u32) -> u32 {
    with_sim(h, |s| s.event_buf().len() as u32).unwrap_or(0)
}

/// Character `id`'s skeleton (see `Sim::skeleton_info`) into the scratch buffer; returns its
/// start (length: [`ff_scratch_len`]). The joint names go to the text buffer, one a line.
#[no_mangle]
pub extern "C" fn ff_skeleton(h: u32, id: u32) -> *const f64 {
    with_sim(h, |s| {
        set_text(&s.joint_names(id as usize));
        s.skeleton_info(id as usize).as_ptr()
    })
    .unwrap_or(std::ptr::null())
}

/// Character `id`'s current pose (see `Sim::pose`) into the scratch buffer; returns its start
/// (length: [`ff_scratch_len`]).
#[no_mangle]
pub extern "C" fn ff_pose(h: u32, id: u32) -> *const f64 {
    with_sim(h, |s| s.pose(id as usize).as_ptr()).unwrap_or(std::ptr::null())
}

/// Character `id`'s skinned body as a GLB (see `Sim::body_glb`) into the byte buffer;
/// returns its start (length: [`ff_bytes_len`]), or null with the error in the text buffer.
#[no_mangle]
pub extern "C" fn ff_body_glb(h: u32, id: u32) -> *const u8 {
    match with_sim(h, |s| s.body_glb(id as usize)) {
        Some(Ok(glb)) => BYTES.with_borrow_mut(|b| {
            *b = glb;
            b.as_ptr()
        }),
        Some(Err(e)) => {
            set_text(&e);
            std::ptr::null()
        }
        None => {
            set_text("unknown simulation handle");
            std::ptr::null()
        }
    }
}

/// Length of the byte buffer, bytes.
#[no_mangle]
pub extern "C" fn ff_bytes_len() -> u32 {
    BYTES.with_borrow(|b| b.len() as u32)
}

/// Samples terrain heights on a grid (see `Sim::sample_heights`); returns the start of
/// `nx * nz` values in the event buffer (this discards undrained event output, not events).
#[no_mangle]
pub extern "C" fn ff_heights(
    h: u32,
    x0: f64,
    z0: f64,
    cell_m: f64,
    nx: u32,
    nz: u32,
) -> *const f64 {
    let (nx, nz) = (nx.min(4096), nz.min(4096));
    with_sim(h, |s| s.sample_heights(x0, z0, cell_m, nx, nz).as_ptr()).unwrap_or(std::ptr::null())
}

/// Commands character `id` to walk at (vx, vz) m/s (both zero: stand).
#[no_mangle]
pub extern "C" fn ff_set_velocity(h: u32, id: u32, vx: f64, vz: f64) -> i32 {
    status(with_sim(h, |s| s.set_velocity(id as usize, vx, vz)))
}

/// Commands character `id` to walk to ground point (x, z) at `speed` m/s.
#[no_mangle]
pub extern "C" fn ff_set_path(h: u32, id: u32, x: f64, z: f64, speed: f64) -> i32 {
    status(with_sim(h, |s| s.set_path(id as usize, x, z, speed)))
}

/// Commands character `id` to stand.
#[no_mangle]
pub extern "C" fn ff_stand(h: u32, id: u32) -> i32 {
    status(with_sim(h, |s| s.stand(id as usize)))
}

/// Pushes character `id` from now: force (N, world) for `duration` s at a body-frame point.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub extern "C" fn ff_push(
    h: u32,
    id: u32,
    fx: f64,
    fy: f64,
    fz: f64,
    duration: f64,
    px: f64,
    py: f64,
    pz: f64,
) -> i32 {
    status(with_sim(h, |s| {
        s.push(
            id as usize,
            DVec3::new(fx, fy, fz),
            duration,
            DVec3::new(px, py, pz),
        )
    }))
}

/// Replaces character `id`'s pulls by a constant force (N, world) from now (zero: none).
#[no_mangle]
pub extern "C" fn ff_set_pull(h: u32, id: u32, fx: f64, fy: f64, fz: f64) -> i32 {
    status(with_sim(h, |s| {
        s.set_pull(id as usize, DVec3::new(fx, fy, fz))
    }))
}

/// Sets character `id`'s leg model (`spring` nonzero: spring-damper), restitution, knee
/// bias rate (1/s), friction coefficient and Eq 8 pull bias (`pull_bias` nonzero: on).
#[no_mangle]
pub extern "C" fn ff_set_params(
    h: u32,
    id: u32,
    spring: u32,
    restitution: f64,
    knee_bias_rate_per_s: f64,
    friction: f64,
    pull_bias: u32,
) -> i32 {
    status(with_sim(h, |s| {
        s.set_params(
            id as usize,
            spring != 0,
            restitution,
            knee_bias_rate_per_s,
            friction,
            pull_bias != 0,
        )
    }))
}

/// Sets one parameter of character `id` by the name in the first `len` input bytes (see
/// `Sim::set_param`); 0 on success, else nonzero with the message in the text buffer.
#[no_mangle]
pub extern "C" fn ff_set_param(h: u32, id: u32, len: u32, value: f64) -> i32 {
    let name = input_string(len).ok_or_else(|| "parameter name is not UTF-8".to_string());
    status(with_sim(h, |s| {
        name.and_then(|n| s.set_param(id as usize, &n, value))
    }))
}

/// Character `id`'s interactive parameters (5 values, see `Sim::params`), or null.
#[no_mangle]
pub extern "C" fn ff_params(h: u32, id: u32) -> *const f64 {
    match with_sim(h, |s| s.params(id as usize)).flatten() {
        Some(p) => SCRATCH.with_borrow_mut(|b| {
            b.clear();
            b.extend_from_slice(&p);
            b.as_ptr()
        }),
        None => std::ptr::null(),
    }
}

/// The first `len` input bytes, borrowed.
fn input_bytes<R>(len: u32, f: impl FnOnce(Option<&[u8]>) -> R) -> R {
    INPUT.with_borrow(|b| f(b.get(..len as usize)))
}

/// Binds a user's rig to character `id` from the file's bytes in the first `len` input
/// bytes (a `.glb`, a `.gltf` with embedded buffers or a `.bvh`; see `Sim::bind_rig_file`);
/// 0 on success, else -1 with the message in the text buffer.
#[no_mangle]
pub extern "C" fn ff_bind_rig_file(h: u32, id: u32, len: u32) -> i32 {
    let bytes = input_bytes(len, |b| b.map(<[u8]>::to_vec));
    status(with_sim(h, |s| match bytes {
        Some(b) => s.bind_rig_file(id as usize, &b),
        None => Err(format!("{len} input bytes asked for, fewer written")),
    }))
}

/// Binds an engine's skeleton to character `id` from the joints' lines in the first `len`
/// input bytes (see `Sim::bind_rig_parts`); 0 on success, else -1 with the message in the
/// text buffer.
#[no_mangle]
pub extern "C" fn ff_bind_rig_parts(h: u32, id: u32, len: u32) -> i32 {
    let text = input_string(len).ok_or_else(|| "rig text is not UTF-8".to_string());
    status(with_sim(h, |s| {
        text.and_then(|t| s.bind_rig_parts(id as usize, &t))
    }))
}

/// Removes character `id`'s rig; 0 on success, else -1 with the message in the text buffer.
#[no_mangle]
pub extern "C" fn ff_unbind_rig(h: u32, id: u32) -> i32 {
    status(with_sim(h, |s| s.unbind_rig(id as usize)))
}

/// Character `id`'s rig pose now (see `Sim::rig_pose`) into the scratch buffer; returns its
/// start (length: [`ff_scratch_len`]), or null with the error in the text buffer.
#[no_mangle]
pub extern "C" fn ff_rig_pose(h: u32, id: u32) -> *const f64 {
    match with_sim(h, |s| s.rig_pose(id as usize).map(<[f64]>::as_ptr)) {
        Some(Ok(p)) => p,
        Some(Err(e)) => {
            set_text(&e);
            std::ptr::null()
        }
        None => {
            set_text("unknown simulation handle");
            std::ptr::null()
        }
    }
}

/// Builds the built-in scenario named by the first `name_len` input bytes with the user's
/// rig of the next `rig_len` bytes (a `.glb`, a `.gltf` with embedded buffers or a `.bvh`)
/// on every character, sized from it, and the bone map (TOML) of the `map_len` bytes after
/// them (0: bones found by name); see `Sim::builtin_with_rig`. Returns the handle and
/// writes a summary to the text buffer (`convention`, `bones`, `leg_m`, `height_m` lines of
/// `key\tvalue`), or 0 with the message in the text buffer.
#[no_mangle]
pub extern "C" fn ff_new_builtin_rig(name_len: u32, rig_len: u32, map_len: u32) -> u32 {
    let parts = INPUT.with_borrow(|b| {
        let (n, r, m) = (name_len as usize, rig_len as usize, map_len as usize);
        let name = b.get(..n)?.to_vec();
        let rig = b.get(n..n.checked_add(r)?)?.to_vec();
        let map = b.get(n + r..(n + r).checked_add(m)?)?.to_vec();
        Some((name, rig, map))
    });
    let Some((name, rig, map)) = parts else {
        set_text(&format!(
            "{name_len} + {rig_len} + {map_len} input bytes asked for, fewer written"
        ));
        return 0;
    };
    let (Ok(name), Ok(map)) = (String::from_utf8(name), String::from_utf8(map)) else {
        set_text("the scenario name and the bone map must be UTF-8");
        return 0;
    };
    let map = (!map.is_empty()).then_some(map.as_str());
    match Sim::builtin_with_rig(&name, &rig, map) {
        Ok((sim, summary)) => {
            set_text(&format!(
                "convention\t{}\nbones\t{}\nleg_m\t{}\nheight_m\t{}",
                summary.convention.as_deref().unwrap_or("bone map"),
                summary.bone_count,
                summary.leg_rest_length_m,
                summary.head_height_m
            ));
            register(sim)
        }
        Err(e) => {
            set_text(&e);
            0
        }
    }
}

/// Character `id`'s rig pose as the file's nodes take it (see `Sim::rig_nodes`) into the
/// scratch buffer; returns its start (length: [`ff_scratch_len`]) with the bone names in the
/// text buffer, one a line, or null with the error in the text buffer.
#[no_mangle]
pub extern "C" fn ff_rig_nodes(h: u32, id: u32) -> *const f64 {
    let mut names = String::new();
    match with_sim(h, |s| {
        s.rig_nodes(id as usize, &mut names).map(<[f64]>::as_ptr)
    }) {
        Some(Ok(p)) => {
            set_text(&names);
            p
        }
        Some(Err(e)) => {
            set_text(&e);
            std::ptr::null()
        }
        None => {
            set_text("unknown simulation handle");
            std::ptr::null()
        }
    }
}
