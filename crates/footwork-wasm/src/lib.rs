//! # footwork-wasm
//!
//! The footwork core behind a plain C ABI, for the WebAssembly viewer (`viewer/`). The host
//! (JavaScript) creates a simulation from a built-in scenario name or TOML text, steps it at
//! the scenario's fixed `dt`, steers and pushes its characters, and reads its state from
//! `f64` buffers owned by this module (a `Float64Array` over the wasm memory). No
//! wasm-bindgen: the exported functions are in [`ffi`], the safe logic is [`Sim`].
//!
//! The buffer layouts are the constants below; `viewer/src/sim.ts` mirrors them and checks
//! [`LAYOUT_VERSION`] at load time.
//!
//! The simulation is `footwork_embed::Simulation`, the embedding API the C library and the
//! Python package wrap too (one command schedule, one goal radius, one pose path: the scenes
//! runner's), with one thing added: the viewer's default of the `get_up` parameter
//! ([`viewer_defaults`], on, as for every host; a scenario that sets it keeps its value).
//! Otherwise the trajectory digest ([`footwork_core::world_digest`]) after N steps is the
//! same here, in the browser, and in the native scenes runner given the same defaults
//! (tested by `scripts/test-viewer.sh`).

pub mod ffi;

use footwork_core::glam::{DVec2, DVec3};
use footwork_core::{TerrainPiece, World};
use footwork_embed::{codes, LegKind, Simulation};
use footwork_scenes::{Scenario, Scene};

/// Version of the buffer layouts below; bump on any change.
pub const LAYOUT_VERSION: u32 = 8;

/// Length of the state header: time, step index, counts, dt.
pub const STATE_HEADER: usize = 8;
/// f64 values per character in the state buffer: CoM (3), velocity (3), orientation (x, y,
/// z, w), angular velocity (3), two feet, phase (`footwork_embed::codes::PHASE`), heading,
/// leg rest length, steps, slips, fall time (-1: upright), planned foothold (3) and its
/// validity, desired velocity (3), goal reached, the rope ([`ROPE_OFFSET`]), the gait
/// ([`GAIT_OFFSET`]), the swing foot ([`SWING_FOOT_OFFSET`]), the controller's state
/// ([`CONTROLLER_OFFSET`]), the command governor's result ([`GOVERNED_OFFSET`]); zero-padded.
/// Every code is
/// `footwork_embed::codes`' (the tables `ff_codes` writes and `viewer/src/codes.ts` holds).
pub const CHAR_STRIDE: usize = 87;
/// Offset of the left foot inside a character record (the right one follows at +FOOT_STRIDE).
pub const FOOT_OFFSET: usize = 13;
/// f64 values per foot inside a character record: contact point (3), hip (3), contact code
/// (`codes::CONTACT`), slipping, support (`codes::support`: -1 ground, k plank k), yaw, leg length,
/// surface normal (3), magnitude of the last step's impulse through the foot.
pub const FOOT_STRIDE: usize = 15;
/// Offset of the rope inside a character record ([`ROPE_LEN`] values): the box index (-1: no
/// rope; the other values are then 0), the rest length (m), the tension at the current state
/// (N; 0 while slack: `Rope::force_on_character` of the CoM and the box end with their
/// velocities), and the box end (3, world). The rope runs from the character's CoM (the
/// record's first 3 values) to the box end, which is where the core attaches it:
/// `box.pos + Y * half_extents.y` (the box's bottom centre raised by its half height).
pub const ROPE_OFFSET: usize = FOOT_OFFSET + 2 * FOOT_STRIDE + 14;
/// f64 values of the rope inside a character record.
pub const ROPE_LEN: usize = 6;
/// Offset of the gait inside a character record (`codes::GAIT`: chosen from the commanded
/// speed).
pub const GAIT_OFFSET: usize = ROPE_OFFSET + ROPE_LEN;
/// Offset of the swing foot inside a character record: the foot that steps while the phase
/// is stepping (`codes::FOOT`), else `codes::NO_FOOT`.
pub const SWING_FOOT_OFFSET: usize = GAIT_OFFSET + 1;
/// Offset of the gait controller's state inside a character record ([`CONTROLLER_LEN`]
/// values, `footwork_core::ControllerFrame`): the state (`codes::STATE`: walking, running,
/// falling, lying, getting up), its detail (`codes::state_detail`: the fall's kind, the lying
/// pose or the get-up's stage; `codes::NO_DETAIL` walking or running), its phase (progress
/// through the fall, the lying or the stage, 0 to 1; 0 walking or running), then while down
/// the hands' and the knees' ground contacts ([`CONTACTS_OFFSET`]).
pub const CONTROLLER_OFFSET: usize = SWING_FOOT_OFFSET + 1;
/// Offset of the hands' and knees' ground contacts inside a character record (meaningful
/// while the controller's state is falling, lying or getting up; zeros otherwise): the left
/// hand's point (3, world), the right hand's (3), the left knee's (3), the right knee's (3),
/// then whether each bears weight (1, else 0): left hand, right hand, left knee, right knee.
/// A foot bears weight while down when its contact code is stance.
pub const CONTACTS_OFFSET: usize = CONTROLLER_OFFSET + 3;
/// f64 values of the controller's state inside a character record, contacts included.
pub const CONTROLLER_LEN: usize = 3 + 16;
/// Offset of the command governor's result inside a character record ([`GOVERNED_LEN`]
/// values, `footwork_core::GovernedCommand`): the speed asked of the gait (m/s), the fastest
/// the governor allows now (m/s), and why the speed is below the command (`codes::LIMIT`:
/// `codes::LIMIT_NONE` when it is the command's).
pub const GOVERNED_OFFSET: usize = CONTROLLER_OFFSET + CONTROLLER_LEN;
/// f64 values of the governor's result inside a character record.
pub const GOVERNED_LEN: usize = 3;
const _: () = assert!(GOVERNED_OFFSET + GOVERNED_LEN <= CHAR_STRIDE);
/// f64 values per plank in the state buffer: position (3), orientation quaternion (x, y, z, w).
pub const PLANK_STRIDE: usize = 7;
/// f64 values per box in the state buffer: bottom-centre position (3), half extents (3).
pub const BOX_STRIDE: usize = 6;
/// f64 values per joint in the skeleton buffer: parent (-1: root), display radius, end site
/// valid, end site offset (3).
pub const JOINT_INFO_STRIDE: usize = 6;
/// f64 values per joint in the pose buffer (after the root's world translation, 3 values):
/// world position (3), world rotation (x, y, z, w), rotation in the parent's frame (x, y,
/// z, w; the root's in the world), as in `footwork_anim::Pose`.
pub const JOINT_POSE_STRIDE: usize = 11;
/// f64 values per footstep event: time, character, foot (`codes::FOOT`), kind
/// (`codes::EVENT_KIND`), position (3), support (`codes::support`).
pub const EVENT_STRIDE: usize = 8;
/// Keep at most this many undrained events (the oldest are dropped).
pub use footwork_embed::MAX_PENDING_EVENTS;

/// One simulation: a [`Simulation`] of the embedding API (the world, its scenario's command
/// schedule, footstep events, skeletons and poses: the same type the C library and the
/// Python package wrap) plus the buffers the host reads.
#[derive(Debug, Clone)]
pub struct Sim {
    sim: Simulation,
    state_buf: Vec<f64>,
    info_buf: Vec<f64>,
    event_buf: Vec<f64>,
}

/// Fields of a joint's line in [`Sim::bind_rig_parts`]: name, parent, translation (3),
/// rotation (4), scale.
pub const RIG_JOINT_FIELDS: usize = 10;

/// f64 values at the start of the rig node buffer ([`Sim::rig_nodes`]): metres per rig
/// unit, bone count, the hips bone, the soles (left, right: 3 each, world m), the balls of
/// the feet (left, right: 3 each, world m), the ankle bones' world positions (left, right:
/// 3 each, world m) and their indices (left, right; -1: not mapped).
pub const RIG_NODES_HEADER: usize = 23;
/// f64 values per bone in the rig node buffer: the glTF node (-1: none), its rotation (x, y,
/// z, w) and translation (3, the rig's unit) relative to the node's parent in the file.
pub const RIG_NODE_STRIDE: usize = 8;

/// A rig bound by [`Sim::builtin_with_rig`]: what the host needs to show and draw it.
#[derive(Debug, Clone, PartialEq)]
pub struct RigSummary {
    /// The naming convention its bones were found by (`None`: a bone map gave them all).
    pub convention: Option<String>,
    /// Its bones.
    pub bone_count: usize,
    /// The leg rest length measured on it, m.
    pub leg_rest_length_m: f64,
    /// Its standing height (the head joint above the soles), m.
    pub head_height_m: f64,
}

/// A code of `footwork_embed::codes` as the buffers hold it.
fn code(c: i32) -> f64 {
    f64::from(c)
}

/// Every table of `footwork_embed::codes` as JSON, `{"phase": {"standing": 0, ...}, ...}`:
/// what `ff_codes` gives the host and `viewer/src/codes.ts` must match.
pub fn codes_json() -> String {
    let tables: Vec<String> = codes::TABLES
        .iter()
        .map(|t| {
            let values: Vec<String> = t
                .values
                .iter()
                .map(|(name, c)| format!("\"{name}\": {c}"))
                .collect();
            format!("\"{}\": {{{}}}", t.name, values.join(", "))
        })
        .collect();
    format!("{{{}}}", tables.join(", "))
}

/// The viewer's defaults on a scenario before it is built: every character the scenario
/// does not set `get_up` for gets up after a fall (`footwork_embed::params::HOST_GET_UP`, the
/// default of every host), so that a character the user pushes over gets back into play. A
/// scenario file's own default stays off, so that a study of falls counts them down; a file
/// that sets `get_up` keeps its value here too. Every scenario the viewer builds passes here
/// ([`Sim::builtin`], [`Sim::from_toml`], [`Sim::builtin_with_rig`]).
pub fn viewer_defaults(scenario: &mut Scenario) {
    for c in scenario.file.characters.get_mut().iter_mut() {
        if c.get_up.is_none() {
            c.get_up = Some(toml::Spanned::new(
                0..0,
                footwork_embed::params::HOST_GET_UP,
            ));
        }
    }
}

fn push3(buf: &mut Vec<f64>, v: DVec3) {
    buf.extend_from_slice(&[v.x, v.y, v.z]);
}

impl Sim {
    /// Wraps a simulation of the embedding API.
    pub fn new(sim: Simulation) -> Self {
        let mut sim = Self {
            sim,
            state_buf: Vec::new(),
            info_buf: Vec::new(),
            event_buf: Vec::new(),
        };
        sim.write_info();
        sim.write_state();
        sim
    }

    /// A built scene of a scenario: its world, stepped with its timed commands
    /// applied as `footwork_scenes::run_scene` applies them (no [`viewer_defaults`]).
    pub fn from_scene(scene: Scene) -> Self {
        Self::new(Simulation::from_scene(scene))
    }

    /// A parsed scenario with the [`viewer_defaults`], built at time 0.
    pub fn from_scenario(mut scenario: Scenario) -> Result<Self, String> {
        viewer_defaults(&mut scenario);
        let sim = Simulation::from_scenario(&scenario).map_err(|e| e.to_string())?;
        Ok(Self::new(sim))
    }

    /// The built-in scenario `name` as the viewer runs it ([`viewer_defaults`]).
    pub fn builtin(name: &str) -> Result<Self, String> {
        Self::from_scenario(footwork_scenes::builtin(name).map_err(|e| e.to_string())?)
    }

    /// A scenario from its TOML text as the viewer runs it ([`viewer_defaults`]);
    /// `source_name` names it in errors.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, String> {
        Self::from_scenario(footwork_scenes::parse(text, source_name).map_err(|e| e.to_string())?)
    }

    /// The world (read-only).
    pub fn world(&self) -> &World {
        self.sim.world()
    }

    /// The message of the error that stopped the simulation (divergence), if any.
    pub fn error(&self) -> Option<String> {
        self.sim.error().map(ToString::to_string)
    }

    /// The scenario's length in steps (0 for a plain world).
    pub fn step_count(&self) -> u64 {
        self.sim.scenario_step_count()
    }

    /// Steps up to `n` times; returns the number of steps taken. After an error the
    /// simulation stays stopped (the error is kept in [`Sim::error`]).
    pub fn step(&mut self, n: u32) -> u32 {
        let before = self.sim.world().step_index();
        // A divergence stops the simulation, which keeps the error (`Sim::error`) and takes
        // no step after it: the host reads it there, not from this count.
        let _ = self.sim.step(u64::from(n));
        (self.sim.world().step_index() - before) as u32
    }

    /// The trajectory digest of the current state ([`footwork_core::world_digest`]).
    pub fn digest(&self) -> u64 {
        self.sim.digest()
    }

    /// Fills and returns the state buffer: header, characters, planks, boxes.
    pub fn write_state(&mut self) -> &[f64] {
        let w = self.sim.world();
        let b = &mut self.state_buf;
        b.clear();
        b.extend_from_slice(&[
            w.time_s(),
            w.step_index() as f64,
            w.character_count() as f64,
            w.planks().len() as f64,
            w.boxes().len() as f64,
            w.dt_s(),
            if self.sim.error().is_some() { 1.0 } else { 0.0 },
            LAYOUT_VERSION as f64,
        ]);
        for id in 0..w.character_count() {
            let start = b.len();
            let (Some(f), Some(c), Ok(foothold), Ok(desired), Ok(goal)) = (
                w.frame(id),
                w.character(id),
                self.sim.planned_foothold(id),
                self.sim.desired_velocity(id),
                self.sim.goal_reached(id),
            ) else {
                continue;
            };
            push3(b, f.com_pos_world);
            push3(b, f.com_vel_world);
            b.extend_from_slice(&f.orientation.to_array());
            push3(b, f.ang_vel_world);
            for foot in &f.feet {
                push3(b, foot.pos_world);
                push3(b, foot.hip_pos_world);
                b.push(code(codes::contact(foot.contact)));
                b.push(if foot.slipping { 1.0 } else { 0.0 });
                b.push(code(codes::support(foot.support)));
                b.push(foot.yaw_rad);
                b.push(foot.leg_length_m);
                push3(b, foot.surface_normal);
                b.push(foot.impulse_n_s.length());
            }
            b.push(code(codes::phase(f.phase)));
            b.push(f.heading_rad);
            b.push(f.leg_rest_length_m);
            b.push(f.steps as f64);
            b.push(f.slips as f64);
            b.push(f.fall_time_s.unwrap_or(-1.0));
            match foothold {
                Some(p) => {
                    push3(b, p);
                    b.push(1.0);
                }
                None => b.extend_from_slice(&[0.0, 0.0, 0.0, 0.0]),
            }
            push3(b, desired);
            b.push(if goal { 1.0 } else { 0.0 });
            debug_assert_eq!(b.len(), start + ROPE_OFFSET);
            // The rope as the core's `apply_external_forces` sees it: CoM to box end.
            match c.rope().and_then(|r| Some((r, w.boxes().get(r.box_id)?))) {
                Some((rope, x)) => {
                    let end = x.pos + DVec3::Y * x.half_extents_m.y;
                    let tension = rope
                        .force_on_character(f.com_pos_world, f.com_vel_world, end, x.vel)
                        .length();
                    b.extend_from_slice(&[rope.box_id as f64, rope.length_m, tension]);
                    push3(b, end);
                }
                None => {
                    b.push(-1.0);
                    b.extend_from_slice(&[0.0; ROPE_LEN - 1]);
                }
            }
            debug_assert_eq!(b.len(), start + GAIT_OFFSET);
            b.push(code(codes::gait(f.gait)));
            debug_assert_eq!(b.len(), start + SWING_FOOT_OFFSET);
            b.push(code(codes::swing_foot(f.phase)));
            debug_assert_eq!(b.len(), start + CONTROLLER_OFFSET);
            b.push(code(codes::state(f.controller.state)));
            b.push(code(codes::state_detail(f.controller.state)));
            b.push(f.controller.phase);
            debug_assert_eq!(b.len(), start + CONTACTS_OFFSET);
            let c = &f.controller;
            if c.state.is_down() {
                for p in c.hands_world.iter().chain(&c.knees_world) {
                    push3(b, *p);
                }
                for loaded in c.hands_loaded.iter().chain(&c.knees_loaded) {
                    b.push(if *loaded { 1.0 } else { 0.0 });
                }
            } else {
                b.extend_from_slice(&[0.0; 16]);
            }
            debug_assert_eq!(b.len(), start + GOVERNED_OFFSET);
            b.push(f.governed.speed_mps);
            b.push(f.governed.speed_limit_mps);
            b.push(code(codes::limit(f.governed.limited_by)));
            debug_assert!(b.len() <= start + CHAR_STRIDE);
            b.resize(start + CHAR_STRIDE, 0.0);
        }
        for p in w.planks() {
            push3(b, p.body.pos);
            b.extend_from_slice(&p.body.orientation.to_array());
        }
        for x in w.boxes() {
            push3(b, x.pos);
            push3(b, x.half_extents_m);
        }
        &self.state_buf
    }

    /// The state buffer as last written.
    pub fn state_buf(&self) -> &[f64] {
        &self.state_buf
    }

    /// Moves the footstep events since the last call into the event buffer and returns it
    /// ([`EVENT_STRIDE`] values each).
    pub fn take_events(&mut self) -> &[f64] {
        self.event_buf.clear();
        for e in self.sim.drain_events(usize::MAX) {
            self.event_buf.extend_from_slice(&[
                e.time_s,
                e.character as f64,
                code(codes::foot(e.foot)),
                code(codes::event_kind(e.kind)),
                e.pos_world.x,
                e.pos_world.y,
                e.pos_world.z,
                code(codes::support(e.support)),
            ]);
        }
        &self.event_buf
    }

    /// The event buffer as last written.
    pub fn event_buf(&self) -> &[f64] {
        &self.event_buf
    }

    /// The static description of the world (written once at construction): header
    /// `[version, dt, gravity, piece count, plank count, box count, plank half extents (3),
    /// character count]`, then per character `[mass, leg rest length, hip half width,
    /// body height, foot length, foot width, oriented body, max speed]`, then the terrain
    /// pieces, each `[kind, parameter count, parameters...]`: kind 0 flat `[height]`, 1 block
    /// `[min x, min z, max x, max z, top]`, 2 ramp `[start x, start z, heading, angle, up, top,
    /// down]`, 3 stairs `[start x, start z, heading, rise, run, steps up, top, steps down]`,
    /// 4 hills `[amplitude, wavelength, offset]`, 5 grid `[origin x, origin z, cell, nx, nz,
    /// heights...]`, -1 a piece this build does not describe (draw it from
    /// [`Sim::sample_heights`]).
    pub fn info_buf(&self) -> &[f64] {
        &self.info_buf
    }

    fn write_info(&mut self) {
        let w = self.sim.world();
        let b = &mut self.info_buf;
        b.clear();
        let half = w.bridge().map_or(DVec3::ZERO, |br| br.half_extents_m);
        b.extend_from_slice(&[
            LAYOUT_VERSION as f64,
            w.dt_s(),
            w.gravity_mps2(),
            w.terrain().pieces.len() as f64,
            w.planks().len() as f64,
            w.boxes().len() as f64,
        ]);
        push3(b, half);
        b.push(w.character_count() as f64);
        for c in w.characters() {
            let p = &c.params;
            b.extend_from_slice(&[
                p.mass_kg,
                p.leg_rest_length_m,
                c.hip_half_width_m(),
                p.body_height_m,
                p.foot_length_m,
                p.foot_width_m,
                if p.oriented_body { 1.0 } else { 0.0 },
                p.max_speed_mps,
            ]);
        }
        for piece in &w.terrain().pieces {
            let (kind, params): (f64, Vec<f64>) = match piece {
                TerrainPiece::Flat { height_m } => (0.0, vec![*height_m]),
                TerrainPiece::Block {
                    min_xz,
                    max_xz,
                    top_m,
                } => (1.0, vec![min_xz.x, min_xz.y, max_xz.x, max_xz.y, *top_m]),
                TerrainPiece::Ramp {
                    start_xz,
                    heading_rad,
                    angle_rad,
                    up_length_m,
                    top_length_m,
                    down_length_m,
                } => (
                    2.0,
                    vec![
                        start_xz.x,
                        start_xz.y,
                        *heading_rad,
                        *angle_rad,
                        *up_length_m,
                        *top_length_m,
                        *down_length_m,
                    ],
                ),
                TerrainPiece::Stairs {
                    start_xz,
                    heading_rad,
                    rise_m,
                    run_m,
                    steps_up,
                    top_length_m,
                    steps_down,
                } => (
                    3.0,
                    vec![
                        start_xz.x,
                        start_xz.y,
                        *heading_rad,
                        *rise_m,
                        *run_m,
                        *steps_up as f64,
                        *top_length_m,
                        *steps_down as f64,
                    ],
                ),
                TerrainPiece::Hills {
                    amplitude_m,
                    wavelength_m,
                    offset_m,
                } => (4.0, vec![*amplitude_m, *wavelength_m, *offset_m]),
                TerrainPiece::Grid {
                    origin_xz,
                    cell_m,
                    nx,
                    nz,
                    heights_m,
                } => {
                    let mut v = vec![origin_xz.x, origin_xz.y, *cell_m, *nx as f64, *nz as f64];
                    v.extend_from_slice(heights_m);
                    (5.0, v)
                }
                #[allow(unreachable_patterns)]
                _ => (-1.0, Vec::new()),
            };
            b.push(kind);
            b.push(params.len() as f64);
            b.extend_from_slice(&params);
        }
    }

    /// Terrain heights (no bridge) on an `nx` x `nz` grid from (`x0`, `z0`) every `cell_m`,
    /// x fastest, into the event buffer (reused as scratch), which it returns.
    pub fn sample_heights(&mut self, x0: f64, z0: f64, cell_m: f64, nx: u32, nz: u32) -> &[f64] {
        let t = self.sim.world().terrain();
        self.event_buf.clear();
        for j in 0..nz {
            for i in 0..nx {
                self.event_buf
                    .push(t.height(x0 + i as f64 * cell_m, z0 + j as f64 * cell_m));
            }
        }
        &self.event_buf
    }

    /// The skeleton of character `id` (`footwork_anim::Skeleton::humanoid` for its leg
    /// length) into the event buffer (reused as scratch): [`JOINT_INFO_STRIDE`] values per
    /// joint; empty if it has none. Joint names: [`Sim::joint_names`].
    pub fn skeleton_info(&mut self, id: usize) -> &[f64] {
        self.event_buf.clear();
        if let Ok(sk) = self.sim.skeleton(id) {
            for j in 0..sk.joint_count() {
                let end = sk.end_sites_m()[j];
                self.event_buf.extend_from_slice(&[
                    sk.parents()[j].map_or(-1.0, |p| p as f64),
                    sk.display_radii_m()[j],
                    if end.is_some() { 1.0 } else { 0.0 },
                ]);
                push3(&mut self.event_buf, end.unwrap_or(DVec3::ZERO));
            }
        }
        &self.event_buf
    }

    /// The joint names of character `id`'s skeleton, one a line.
    pub fn joint_names(&self, id: usize) -> String {
        match self.sim.skeleton(id) {
            Ok(sk) => sk.names().join("\n"),
            Err(_) => String::new(),
        }
    }

    /// The current pose of character `id` ([`Simulation::pose`], default style)
    /// into the event buffer (reused as scratch): the root's world translation, then
    /// [`JOINT_POSE_STRIDE`] values per joint; empty if it has no skeleton or the frame cannot
    /// be posed.
    pub fn pose(&mut self, id: usize) -> &[f64] {
        self.event_buf.clear();
        if let Ok(pose) = self.sim.pose(id) {
            push3(&mut self.event_buf, pose.root_translation_world_m);
            for (t, q) in pose.world.iter().zip(&pose.local_rotations) {
                push3(&mut self.event_buf, t.translation_m);
                self.event_buf.extend_from_slice(&t.rotation.to_array());
                self.event_buf.extend_from_slice(&q.to_array());
            }
        }
        &self.event_buf
    }

    /// Binds a user's rig to character `id` from a file's bytes (a `.glb`, a `.gltf` with
    /// its buffers embedded, or a `.bvh`, told apart by their content), its humanoid bones
    /// found by name; the message names what is wrong otherwise (nothing is bound).
    pub fn bind_rig_file(&mut self, id: usize, bytes: &[u8]) -> Result<(), String> {
        self.sim.rig(id).map_err(|e| e.to_string())?;
        let target = footwork_embed::retargeter_from_bytes(bytes, None, None)
            .map_err(|e| format!("character file: {e}"))?;
        self.sim.bind_rig(id, target).map_err(|e| e.to_string())
    }

    /// Binds an engine's own skeleton to character `id` as a rig: `text` one joint a line,
    /// parents first, [`RIG_JOINT_FIELDS`] tab-separated fields: name, parent index (-1 for a
    /// root), rest translation x y z, rest rotation x y z w, scale (relative to the parent,
    /// the engine's unit). Lines after a line `[bones]` are a bone map (TOML) instead of
    /// detection by name.
    pub fn bind_rig_parts(&mut self, id: usize, text: &str) -> Result<(), String> {
        self.sim.rig(id).map_err(|e| e.to_string())?;
        let (joints_text, bone_map) = match text.find("[bones]") {
            Some(at) => (&text[..at], Some(&text[at..])),
            None => (text, None),
        };
        let mut joints = Vec::new();
        for (n, line) in joints_text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split('\t').collect();
            if fields.len() != RIG_JOINT_FIELDS {
                return Err(format!(
                    "rig line {}: {} fields, allowed {RIG_JOINT_FIELDS} (name, parent, tx, ty, tz, qx, qy, qz, qw, scale; tab-separated)",
                    n + 1,
                    fields.len()
                ));
            }
            let mut v = [0.0; RIG_JOINT_FIELDS - 1];
            for (k, f) in fields[1..].iter().enumerate() {
                v[k] = f.trim().parse::<f64>().map_err(|_| {
                    format!(
                        "rig line {}: field {} = {f:?}: allowed a number",
                        n + 1,
                        k + 2
                    )
                })?;
            }
            let parent = match v[0] {
                -1.0 => None,
                p if p >= 0.0
                    && p.fract() == 0.0
                    && p < footwork_anim::rig::MAX_RIG_BONES as f64 =>
                {
                    Some(p as usize)
                }
                p => {
                    return Err(format!(
                    "rig line {}: parent = {p}: allowed -1 (a root) or an earlier joint's index",
                    n + 1
                ))
                }
            };
            joints.push(footwork_embed::RigJoint {
                name: fields[0].to_string(),
                parent,
                translation: DVec3::new(v[1], v[2], v[3]),
                rotation: footwork_core::glam::DQuat::from_xyzw(v[4], v[5], v[6], v[7]),
                scale: v[8],
            });
        }
        let target = footwork_embed::retargeter_from_parts(&joints, bone_map)
            .map_err(|e| format!("rig: {e}"))?;
        self.sim.bind_rig(id, target).map_err(|e| e.to_string())
    }

    /// The built-in scenario `name` with a user's rig (a file's bytes: `.glb`, `.gltf` with
    /// its buffers embedded, or `.bvh`; bones found by name, or by `bone_map` TOML) on every
    /// character, each sized from the rig (leg rest length, hip half width, foot length:
    /// the viewer shows the user's character in the scene, so these replace the scenario's,
    /// where `footwork run --character` keeps those a scenario sets). The message names what
    /// is wrong with the file otherwise.
    pub fn builtin_with_rig(
        name: &str,
        rig_bytes: &[u8],
        bone_map: Option<&str>,
    ) -> Result<(Self, RigSummary), String> {
        let target = footwork_embed::retargeter_from_bytes(rig_bytes, None, bone_map)
            .map_err(|e| e.to_string())?;
        let convention = match bone_map {
            Some(_) => None,
            None => footwork_anim::rig::BoneMap::detect(target.rig())
                .ok()
                .and_then(|m| m.convention),
        };
        let mut scenario = footwork_scenes::builtin(name).map_err(|e| e.to_string())?;
        let m = target.measure();
        // The dropped character replaces the scenario's mannequin, whose size the built-ins
        // write out (1 m legs): every character takes the rig's.
        for c in scenario.file.characters.get_mut().iter_mut() {
            let size = |value: f64| Some(toml::Spanned::new(0..0, value));
            c.leg_rest_length_m = size(m.leg_rest_length_m());
            c.hip_half_width_m = size(m.hip_half_width_m());
            c.foot_length_m = size(m.foot_length_m());
        }
        viewer_defaults(&mut scenario);
        let mut sim = Simulation::from_scenario(&scenario).map_err(|e| e.to_string())?;
        for id in 0..sim.world().character_count() {
            sim.bind_rig(id, target.clone())
                .map_err(|e| e.to_string())?;
        }
        let summary = RigSummary {
            convention: convention.map(|c| c.name().to_string()),
            bone_count: target.rig().bone_count(),
            leg_rest_length_m: m.leg_rest_length_m(),
            head_height_m: m.head_height_m(),
        };
        Ok((Self::new(sim), summary))
    }

    /// Character `id`'s rig pose now as the file's nodes take it, into the event buffer
    /// (reused as scratch): [`RIG_NODES_HEADER`] values, then [`RIG_NODE_STRIDE`] per bone
    /// in the rig's order. A host that loaded the rig's glTF sets each node's rotation (and
    /// the hips node's translation) and scales the file's scene by the metres per unit to
    /// draw it in footwork's world. The bone names go to `names`, one a line.
    pub fn rig_nodes(&mut self, id: usize, names: &mut String) -> Result<&[f64], String> {
        let pose = self.sim.rig_pose(id).map_err(|e| e.to_string())?;
        let Some(target) = self.sim.rig(id).map_err(|e| e.to_string())? else {
            return Err(format!("character {id} has no rig"));
        };
        let rig = target.rig();
        let unit = target.measure().metres_per_unit;
        let b = &mut self.event_buf;
        b.clear();
        b.extend_from_slice(&[unit, rig.bone_count() as f64, target.hips_bone() as f64]);
        for p in pose.soles_world_m.iter().chain(&pose.balls_world_m) {
            push3(b, *p);
        }
        let feet = target.foot_bones();
        for k in feet {
            push3(b, pose.world[k].translation * unit);
        }
        b.extend(feet.map(|k| k as f64));
        debug_assert_eq!(b.len(), RIG_NODES_HEADER);
        names.clear();
        for (i, bone) in rig.bones().iter().enumerate() {
            // The frame the node is animated in: its parent bone's pose, then the file's
            // nodes between them (a root bone: the scene transform of its node's parent).
            let frame = match bone.parent {
                Some(p) => pose.world[p].then(&bone.node_parent),
                None => bone.node_parent,
            };
            let local = frame.inverse().then(&pose.world[i]);
            b.push(bone.node.map_or(-1.0, |n| n as f64));
            b.extend_from_slice(&local.rotation.normalize().to_array());
            push3(b, local.translation);
            if i > 0 {
                names.push('\n');
            }
            names.push_str(&bone.name);
        }
        Ok(&self.event_buf)
    }

    /// Removes character `id`'s rig.
    pub fn unbind_rig(&mut self, id: usize) -> Result<(), String> {
        self.sim
            .unbind_rig(id)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    /// Character `id`'s rig pose now into the event buffer (reused as scratch): the hips
    /// bone's index, its translation relative to its parent (x, y, z, the rig's unit), then
    /// each bone's rotation relative to its parent (x, y, z, w) in the rig's bone order.
    pub fn rig_pose(&mut self, id: usize) -> Result<&[f64], String> {
        let pose = self.sim.rig_local_pose(id).map_err(|e| e.to_string())?;
        self.event_buf.clear();
        self.event_buf.push(pose.hips_bone as f64);
        push3(&mut self.event_buf, pose.hips_translation);
        for q in &pose.local_rotations {
            self.event_buf.extend_from_slice(&q.to_array());
        }
        Ok(&self.event_buf)
    }

    /// Character `id`'s skinned body as a GLB: footwork's default character
    /// (`footwork_anim::rig::sample::default_character_glb`, a skinned human mesh made from
    /// the skeleton of its leg length, its joints named and at rest as that skeleton's), for
    /// the host to pose with [`Sim::pose`]'s local rotations and root translation.
    pub fn body_glb(&self, id: usize) -> Result<Vec<u8>, String> {
        let leg = self
            .sim
            .character_params(id)
            .map_err(|e| e.to_string())?
            .leg_rest_length_m;
        Ok(footwork_anim::rig::sample::default_character_glb(leg))
    }

    /// Walk at a horizontal velocity (m/s); zero means stand.
    pub fn set_velocity(&mut self, id: usize, vx: f64, vz: f64) -> Result<(), String> {
        if vx == 0.0 && vz == 0.0 {
            self.sim.stand(id)
        } else {
            self.sim.walk_velocity(id, DVec2::new(vx, vz))
        }
        .map_err(|e| e.to_string())
    }

    /// Walk to the ground point (x, z) at `speed_mps` and stand there.
    pub fn set_path(&mut self, id: usize, x: f64, z: f64, speed_mps: f64) -> Result<(), String> {
        self.sim
            .walk_path(id, &[DVec2::new(x, z)], speed_mps)
            .map_err(|e| e.to_string())
    }

    /// Stand where it is.
    pub fn stand(&mut self, id: usize) -> Result<(), String> {
        self.sim.stand(id).map_err(|e| e.to_string())
    }

    /// A push starting now: `force_n` (world) for `duration_s` at `point_body_m` (body frame,
    /// from the CoM).
    pub fn push(
        &mut self,
        id: usize,
        force_n: DVec3,
        duration_s: f64,
        point_body_m: DVec3,
    ) -> Result<(), String> {
        self.sim
            .push(id, force_n, duration_s, point_body_m)
            .map_err(|e| e.to_string())
    }

    /// Replaces the character's sustained pulls by one of `force_n` from now on (zero: none).
    pub fn set_pull(&mut self, id: usize, force_n: DVec3) -> Result<(), String> {
        self.sim.set_pull(id, force_n).map_err(|e| e.to_string())
    }

    /// Sets the interactive parameters of a character: the leg model (`spring` false: the
    /// impulse leg with `restitution` and `knee_bias_rate_per_s`; true: the spring-damper leg,
    /// keeping its frequency and damping if it already had one, else its defaults for the
    /// character's leg: `footwork_embed::with_leg_kind`), the friction coefficient and Eq 8's
    /// pull bias, each by its table name. Validated by the core; on error nothing changes.
    pub fn set_params(
        &mut self,
        id: usize,
        spring: bool,
        restitution: f64,
        knee_bias_rate_per_s: f64,
        friction: f64,
        pull_bias: bool,
    ) -> Result<(), String> {
        let current = self
            .sim
            .character_params(id)
            .map_err(|e| e.to_string())?
            .clone();
        let kind = if spring {
            LegKind::SpringDamper
        } else {
            LegKind::Impulse
        };
        let mut p = footwork_embed::with_leg_kind(current, kind);
        let mut values = vec![
            ("friction_coefficient", friction),
            ("pull_bias_enabled", if pull_bias { 1.0 } else { 0.0 }),
        ];
        if !spring {
            values.push(("leg.impulse.restitution", restitution));
            values.push(("leg.impulse.knee_bias_rate_per_s", knee_bias_rate_per_s));
        }
        for (name, value) in values {
            p.set(name, value).map_err(|e| e.to_string())?;
        }
        self.sim
            .set_character_params(id, p)
            .map_err(|e| e.to_string())
    }

    /// Sets one parameter of a character by its name in the core's parameter table
    /// (`footwork_core::params::CHARACTER_PARAMS` and `LEG_PARAMS`: the scenario's key, e.g.
    /// `friction_coefficient` or `leg.impulse.restitution`; a flag as 0 or 1). Checked against
    /// its range and then with every other parameter; on error nothing changes.
    pub fn set_param(&mut self, id: usize, name: &str, value: f64) -> Result<(), String> {
        self.sim
            .set_param(id, name, value)
            .map_err(|e| e.to_string())
    }

    /// The character's interactive parameters: `[spring (0/1), restitution, knee bias rate,
    /// friction, pull bias (0/1)]`; for a spring leg, restitution and knee bias are the impulse
    /// leg's defaults for its leg (what switching back would give).
    pub fn params(&self, id: usize) -> Option<[f64; 5]> {
        let p = self.sim.character_params(id).ok()?;
        let spring = LegKind::of(&p.leg_model) == LegKind::SpringDamper;
        let impulse = footwork_embed::with_leg_kind(p.clone(), LegKind::Impulse);
        let restitution = impulse.get("leg.impulse.restitution").ok()?;
        let knee_bias_rate_per_s = impulse.get("leg.impulse.knee_bias_rate_per_s").ok()?;
        Some([
            if spring { 1.0 } else { 0.0 },
            restitution,
            knee_bias_rate_per_s,
            p.friction_coefficient,
            if p.pull_bias_enabled { 1.0 } else { 0.0 },
        ])
    }
}
