//! # footwork-embed
//!
//! The embedding API of footwork: one safe Rust type, [`Simulation`], that a host steps and
//! reads. It is the layer under every binding: the C library (`footwork-capi`, whose
//! `extern "C"` functions are thin wrappers over these methods), the browser build
//! (`footwork-wasm`) and the Python package. A [`Simulation`] is:
//!
//! - a core [`World`] (terrain, bridge, boxes, characters),
//! - the command schedule of the scenario it was built from (the timed commands of each
//!   character, applied at the start of the step they fall in, exactly as the scenes runner
//!   and so the `footwork` command apply them), which a host command replaces for that
//!   character,
//! - the footstep events since the host last drained them,
//! - a humanoid [`Skeleton`] per character and its full-body [`Pose`] on demand, posed
//!   through a [`PoseHistory`] per character (and one per bound rig), as the exports pose a
//!   recording: a host that asks for the pose after every step gets the exports' pose of the
//!   same run, frame for frame (the walk-run blend filtered over a stride, the lift-off eased
//!   out, the swing's speeds capped).
//!
//! It holds no global or thread-local state: different simulations may be stepped on
//! different threads at once, and the same scenario gives the same bits wherever it runs
//! (the digest of [`Simulation::digest`] equals the scenes runner's at every step).
//!
//! ```
//! use footwork_embed::Simulation;
//! let mut sim = Simulation::from_builtin("walk_path").unwrap();
//! sim.step(100).unwrap();
//! let frame = sim.frame(0).unwrap();
//! assert!(frame.com_pos_world.y > 0.5);
//! let pose = sim.pose(0).unwrap();
//! assert_eq!(pose.world.len(), sim.skeleton(0).unwrap().joint_count());
//! println!("digest {:016x}", sim.digest());
//! ```
//!
//! An empty world with characters added by the host:
//!
//! ```
//! use footwork_embed::{CharacterInit, CharacterParams, Simulation, WorldParams};
//! use footwork_embed::glam::DVec2;
//! let mut sim = Simulation::new(WorldParams::default()).unwrap();
//! let id = sim
//!     .add_character(CharacterParams::default(), CharacterInit::default())
//!     .unwrap();
//! sim.walk_path(id, &[DVec2::new(0.0, 3.0)], 1.0).unwrap();
//! sim.step(200).unwrap();
//! assert!(sim.frame(id).unwrap().com_pos_world.z > 1.0);
//! ```

#![warn(missing_docs)]

pub mod codes;
pub mod params;
pub mod rig;

use std::fmt;

pub use footwork_anim::{
    JointTransform, Pose, PoseError, PoseHistory, PoseStyle, Skeleton, SkeletonError,
};
pub use footwork_core::glam;
pub use footwork_core::{
    BridgeParams, CharacterFrame, CharacterInit, CharacterParams, Command, CommandLimit,
    Controller, ControllerFrame, FootContact, FootFrame, FootstepEvent, FootstepKind, Gait,
    GaitPhase, GovernedCommand, LegModel, ParamError, Pull, Push, Side, SimError, SupportBody,
    Terrain, TerrainPiece, World, WorldParams,
};
pub use footwork_scenes::{
    builtin_names, builtin_text, CommandSchedule, Scenario, ScenarioError, Scene, TimedCommand,
    DEFAULT_GOAL_RADIUS_M,
};

pub use footwork_anim::rig::{Retargeter, RigError, RigPose};

pub use crate::rig::{
    retargeter_from_bytes, retargeter_from_parts, retargeter_of, RigFormat, RigJoint, RigLocalPose,
};

pub use crate::params::{
    character_params_from, named_as_written, param_key, set_named, with_leg_kind, LegKind,
};

use footwork_core::glam::{DVec2, DVec3};

/// Keep at most this many undrained footstep events (the oldest are dropped first).
pub const MAX_PENDING_EVENTS: usize = 4096;

/// Why a call into a [`Simulation`] failed. Nothing changed when a call returns one, except
/// [`EmbedError::Diverged`], which stops the simulation for good.
#[derive(Debug, Clone, PartialEq)]
pub enum EmbedError {
    /// A scenario could not be parsed, validated or built; its `Display` reads
    /// `source:line:col: field `x` = value: allowed range`.
    Scenario(ScenarioError),
    /// A parameter or input value was NaN, infinite or out of its range.
    Param(ParamError),
    /// No character (or box) with this id.
    UnknownId {
        /// What was looked up: `character` or `box`.
        kind: &'static str,
        /// The id asked for.
        id: usize,
        /// How many ids of that kind were handed out: the ids are `0..count` (for characters,
        /// less those removed, which are [`EmbedError::Removed`]).
        count: usize,
    },
    /// The simulation diverged (a state became non-finite or exploded) and is stopped.
    Diverged {
        /// Index of the step at which it was detected.
        step: u64,
        /// Which body and what was seen.
        what: String,
    },
    /// The character's humanoid skeleton could not be built from its leg length.
    Skeleton {
        /// The character.
        id: usize,
        /// Why.
        error: SkeletonError,
    },
    /// The character's current frame could not be posed.
    Pose {
        /// The character.
        id: usize,
        /// Why.
        error: PoseError,
    },
    /// A rig could not be read, mapped or posed.
    Rig {
        /// The character it is bound to (`None`: while reading it).
        id: Option<usize>,
        /// Why.
        error: RigError,
    },
    /// A rig pose was asked of a character that has no rig bound
    /// ([`Simulation::bind_rig`]).
    NoRig {
        /// The character.
        id: usize,
    },
    /// The character was removed ([`Simulation::remove_character`]); its id is not reused.
    Removed {
        /// The character's id.
        id: usize,
    },
}

impl fmt::Display for EmbedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EmbedError::Scenario(e) => write!(f, "{e}"),
            EmbedError::Param(e) => write!(f, "{e}"),
            EmbedError::UnknownId { kind, id, count } => {
                write!(f, "no {kind} with id {id} (ids are 0..{count})")
            }
            EmbedError::Diverged { step, what } => {
                write!(f, "simulation diverged at step {step}: {what}")
            }
            EmbedError::Skeleton { id, error } => {
                write!(f, "character {id} has no skeleton: {error}")
            }
            EmbedError::Pose { id, error } => write!(f, "character {id} cannot be posed: {error}"),
            EmbedError::Rig { id: None, error } => write!(f, "rig: {error}"),
            EmbedError::Rig {
                id: Some(id),
                error,
            } => write!(f, "character {id}'s rig: {error}"),
            EmbedError::NoRig { id } => write!(
                f,
                "character {id} has no rig: bind one first (Simulation::bind_rig)"
            ),
            EmbedError::Removed { id } => {
                write!(f, "character {id} was removed (ids are not reused)")
            }
        }
    }
}

impl std::error::Error for EmbedError {}

impl From<ScenarioError> for EmbedError {
    fn from(e: ScenarioError) -> Self {
        EmbedError::Scenario(e)
    }
}

impl From<RigError> for EmbedError {
    fn from(error: RigError) -> Self {
        EmbedError::Rig { id: None, error }
    }
}

impl From<ParamError> for EmbedError {
    /// A character parameter's error names it as the user writes it
    /// ([`params::named_as_written`]).
    fn from(e: ParamError) -> Self {
        EmbedError::Param(params::named_as_written(e))
    }
}

impl EmbedError {
    /// The core's error in this crate's terms; `count` is the number of objects of the kind
    /// an unknown id was looked up in.
    fn from_sim(e: SimError, count: usize) -> Self {
        match e {
            SimError::Diverged { step, what } => EmbedError::Diverged { step, what },
            SimError::UnknownId { kind, id } => EmbedError::UnknownId { kind, id, count },
            SimError::Param(p) => p.into(),
        }
    }
}

/// A world, its scenario's command schedule, the footstep events since the host last drained
/// them, and a skeleton per character. See the [crate] documentation.
#[derive(Debug, Clone)]
pub struct Simulation {
    world: World,
    /// The scenario's timed commands (`footwork_scenes::CommandSchedule`, the runner's own).
    schedule: CommandSchedule,
    /// The scenario's length in steps (0 for a world the host built).
    scenario_steps: u64,
    skeletons: Vec<Result<Skeleton, SkeletonError>>,
    events: Vec<FootstepEvent>,
    stopped: Option<EmbedError>,
    pose_style: PoseStyle,
    /// The rig bound to each character, if any (in world order, as `skeletons`).
    rigs: Vec<Option<Retargeter>>,
    /// What each character's pose carries from the frames posed before (in world order):
    /// for its skeleton, and for its bound rig's proxy skeleton (emptied when a rig is bound
    /// or unbound). A character added starts with empty ones; a removed one's go with it.
    pose_histories: Vec<[PoseHistory; 2]>,
    /// The id of each character of the world, in world order: increasing, as characters are
    /// added at the end and removing one keeps the others' order. Ids are handed out once,
    /// so a removed character's id is never another's.
    ids: Vec<usize>,
    /// The id the next character added gets.
    next_id: usize,
}

impl Simulation {
    /// An empty world (no characters) of these parameters: terrain, time step, gravity,
    /// bridge, boxes. Invalid parameters are a [`EmbedError::Param`].
    pub fn new(params: WorldParams) -> Result<Self, EmbedError> {
        Ok(Self::from_world(
            World::new(params)?,
            CommandSchedule::default(),
            0,
        ))
    }

    /// The built-in scenario `name` (see [`builtin_names`]).
    pub fn from_builtin(name: &str) -> Result<Self, EmbedError> {
        Self::from_scenario(&footwork_scenes::builtin(name)?)
    }

    /// A scenario from its TOML text; `source_name` (a path, say) names it in errors.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, EmbedError> {
        Self::from_scenario(&footwork_scenes::parse(text, source_name)?)
    }

    /// A parsed scenario, built at time 0.
    pub fn from_scenario(scenario: &Scenario) -> Result<Self, EmbedError> {
        Ok(Self::from_scene(scenario.build()?))
    }

    /// A built scene: its world and its characters' timed commands.
    pub fn from_scene(scene: Scene) -> Self {
        let schedule = CommandSchedule::from_scene(&scene);
        let steps = scene.step_count();
        Self::from_world(scene.world, schedule, steps)
    }

    fn from_world(world: World, schedule: CommandSchedule, scenario_steps: u64) -> Self {
        let count = world.character_count();
        let skeletons = world
            .characters()
            .iter()
            .map(|c| Skeleton::humanoid(c.params.leg_rest_length_m))
            .collect();
        // (Each character's pose, and its bound rig's, on the world's terrain.)
        let histories = [0, 1].map(|_| PoseHistory::on_terrain(world.terrain().clone()));
        Self {
            world,
            schedule,
            scenario_steps,
            skeletons,
            events: Vec::new(),
            stopped: None,
            pose_style: PoseStyle::default(),
            rigs: Vec::new(),
            pose_histories: vec![histories; count],
            ids: (0..count).collect(),
            next_id: count,
        }
    }

    /// The world, read-only (terrain, planks, boxes, character states).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The scenario's length in steps (`duration_s / dt_s`; 0 for a world the host built).
    pub fn scenario_step_count(&self) -> u64 {
        self.scenario_steps
    }

    /// Number of characters. Their ids are `0..character_count()` until one is removed
    /// ([`Simulation::character_ids`]).
    pub fn character_count(&self) -> usize {
        self.world.character_count()
    }

    /// The characters' ids, in increasing order (the world's order of its characters).
    pub fn character_ids(&self) -> &[usize] {
        &self.ids
    }

    /// The id the next character added will get (ids are handed out once, in order).
    pub fn next_character_id(&self) -> usize {
        self.next_id
    }

    /// The divergence that stopped the simulation, if it did.
    pub fn error(&self) -> Option<&EmbedError> {
        self.stopped.as_ref()
    }

    fn unknown_character(&self, id: usize) -> EmbedError {
        if id < self.next_id {
            EmbedError::Removed { id }
        } else {
            EmbedError::UnknownId {
                kind: "character",
                id,
                count: self.next_id,
            }
        }
    }

    /// The world's index of character `id`.
    fn index(&self, id: usize) -> Result<usize, EmbedError> {
        self.ids
            .binary_search(&id)
            .map_err(|_| self.unknown_character(id))
    }

    /// The world's index of character `id`, or one past the last for an unknown id: for the
    /// calls whose input the core checks before it looks the character up, so that a bad
    /// value is reported first whatever the id (the core's unknown index becomes
    /// [`Simulation::unknown_character`] of `id` in [`Simulation::sim_error`]).
    fn index_for_core(&self, id: usize) -> usize {
        self.index(id).unwrap_or(self.world.character_count())
    }

    /// A divergence as the host names it: the core's message names the character by its index
    /// in the world (`character 3: ...`), the host knows it by id.
    fn diverged_by_id(&self, e: EmbedError) -> EmbedError {
        let EmbedError::Diverged { step, what } = e else {
            return e;
        };
        let renamed = what.strip_prefix("character ").and_then(|rest| {
            let (index, tail) = rest.split_once(':')?;
            let id = self.ids.get(index.parse::<usize>().ok()?)?;
            Some(format!("character {id}:{tail}"))
        });
        EmbedError::Diverged {
            step,
            what: renamed.unwrap_or(what),
        }
    }

    /// The core's error in this crate's terms, for a call about character `id`: the core
    /// names characters by their index in the world, the host by id.
    fn sim_error(&self, e: SimError, id: usize) -> EmbedError {
        match e {
            SimError::UnknownId {
                kind: "character", ..
            } => self.unknown_character(id),
            SimError::UnknownId { kind, id } => EmbedError::UnknownId {
                kind,
                id,
                count: self.world.boxes().len(),
            },
            other => EmbedError::from_sim(other, self.world.character_count()),
        }
    }

    /// Adds a character (parameters and initial state validated by the core); returns its id.
    /// Its skeleton is checked first, so a character that is added can be posed.
    pub fn add_character(
        &mut self,
        params: CharacterParams,
        init: CharacterInit,
    ) -> Result<usize, EmbedError> {
        params.validate()?;
        let id = self.next_id;
        let skeleton = Skeleton::humanoid(params.leg_rest_length_m)
            .map_err(|error| EmbedError::Skeleton { id, error })?;
        // The schedule has no commands for a character the host adds.
        self.world.add_character(params, init)?;
        self.skeletons.push(Ok(skeleton));
        let terrain = self.world.terrain();
        self.pose_histories
            .push([0, 1].map(|_| PoseHistory::on_terrain(terrain.clone())));
        self.ids.push(id);
        self.next_id += 1;
        Ok(id)
    }

    /// Removes character `id` from the world: its state, commands, pushes, pulls, rig and
    /// skeleton. The other characters keep their ids and states, and their later steps are
    /// the bits they would have been in a world that never held it (characters do not touch
    /// each other); a bridge or a box keeps what it did to them. Its pending events stay in
    /// [`Simulation::events`]. The id is not handed out again: a later call with it is
    /// [`EmbedError::Removed`].
    pub fn remove_character(&mut self, id: usize) -> Result<(), EmbedError> {
        let index = self.index(id)?;
        self.world
            .remove_character(index)
            .map_err(|e| self.sim_error(e, id))?;
        self.schedule.remove_character(index);
        let _skeleton = self.skeletons.remove(index);
        self.pose_histories.remove(index);
        if index < self.rigs.len() {
            self.rigs.remove(index);
        }
        self.ids.remove(index);
        Ok(())
    }

    /// Character parameters from `(name, value)` pairs: [`params::character_params_from`],
    /// the one path from names to parameters (the defaults scaled to a given leg, a
    /// `leg.spring_damper.*` name selecting the spring-damper leg).
    pub fn character_params_from(pairs: &[(&str, f64)]) -> Result<CharacterParams, EmbedError> {
        Ok(params::character_params_from(pairs)?)
    }

    /// Sets one parameter of character `id` by name (see
    /// [`Simulation::character_params_from`]); validated with the others by the world, and
    /// mass and body kind stay as built. On error nothing changes.
    pub fn set_param(&mut self, id: usize, name: &str, value: f64) -> Result<(), EmbedError> {
        let mut params = self.character_params(id)?.clone();
        params::set_named(&mut params, name, value)?;
        self.set_character_params(id, params)
    }

    /// One parameter of character `id` by name (a flag as 0 or 1).
    pub fn param(&self, id: usize, name: &str) -> Result<f64, EmbedError> {
        Ok(self.character_params(id)?.get(name)?)
    }

    /// Character `id`'s parameters.
    pub fn character_params(&self, id: usize) -> Result<&CharacterParams, EmbedError> {
        Ok(&self.world.characters()[self.index(id)?].params)
    }

    /// Replaces character `id`'s parameters (validated; mass and body kind stay as built).
    /// On error nothing changes.
    pub fn set_character_params(
        &mut self,
        id: usize,
        params: CharacterParams,
    ) -> Result<(), EmbedError> {
        let index = self.index_for_core(id);
        self.world
            .set_character_params(index, params)
            .map_err(|e| self.sim_error(e, id))
    }

    /// Gives character `id` the leg model `kind`: kept as it is if it has that kind already,
    /// else that model at its defaults for the character's leg ([`params::with_leg_kind`]).
    /// On error nothing changes.
    pub fn set_leg_kind(&mut self, id: usize, kind: LegKind) -> Result<(), EmbedError> {
        let params = with_leg_kind(self.character_params(id)?.clone(), kind);
        self.set_character_params(id, params)
    }

    /// Gives character `id` a command from now on; the scenario's later timed commands for
    /// it are dropped (the host has taken over). Validated by the core.
    pub fn set_command(&mut self, id: usize, command: Command) -> Result<(), EmbedError> {
        let index = self.index_for_core(id);
        self.world
            .set_command(index, command)
            .map_err(|e| self.sim_error(e, id))?;
        self.schedule.hand_to_host(index);
        Ok(())
    }

    /// Stand balanced, stepping only to recover.
    pub fn stand(&mut self, id: usize) -> Result<(), EmbedError> {
        self.set_command(id, Command::Stand)
    }

    /// Walk at the horizontal velocity (`x`, `z`), m/s (world); heading follows it.
    pub fn walk_velocity(&mut self, id: usize, velocity_xz_mps: DVec2) -> Result<(), EmbedError> {
        let velocity_mps = DVec3::new(velocity_xz_mps.x, 0.0, velocity_xz_mps.y);
        self.set_command(id, Command::Velocity { velocity_mps })
    }

    /// Walk through the ground points `waypoints_xz_m` (world x, z; the height comes from the
    /// surface there) at `speed_mps` and stand within [`DEFAULT_GOAL_RADIUS_M`] of the last.
    pub fn walk_path(
        &mut self,
        id: usize,
        waypoints_xz_m: &[DVec2],
        speed_mps: f64,
    ) -> Result<(), EmbedError> {
        let waypoints = waypoints_xz_m
            .iter()
            .map(|p| {
                // A non-finite x or z is reported by the core's waypoint check; the surface is
                // only asked at finite points.
                let y = if p.is_finite() {
                    self.world.surface(p.x, p.y).0
                } else {
                    0.0
                };
                DVec3::new(p.x, y, p.y)
            })
            .collect();
        self.set_command(
            id,
            Command::Path {
                waypoints,
                speed_mps,
                goal_radius_m: DEFAULT_GOAL_RADIUS_M,
            },
        )
    }

    /// Turn on the spot to `heading_rad` (0 = +Z, pi/2 = +X) and stand.
    pub fn face(&mut self, id: usize, heading_rad: f64) -> Result<(), EmbedError> {
        self.set_command(id, Command::Face { heading_rad })
    }

    /// Pushes character `id` from now: `force_n` (N, world) for `duration_s` at
    /// `point_body_m` (m, body frame, from the CoM).
    pub fn push(
        &mut self,
        id: usize,
        force_n: DVec3,
        duration_s: f64,
        point_body_m: DVec3,
    ) -> Result<(), EmbedError> {
        let push = Push {
            force_n,
            start_s: self.world.time_s(),
            duration_s,
            point_body_m,
        };
        let index = self.index_for_core(id);
        self.world
            .add_push(index, push)
            .map_err(|e| self.sim_error(e, id))
    }

    /// Replaces character `id`'s sustained pulls by one constant `force_n` (N, world) from
    /// now on; a zero force removes them. On error nothing changes.
    pub fn set_pull(&mut self, id: usize, force_n: DVec3) -> Result<(), EmbedError> {
        let pull = Pull {
            force_n,
            start_s: self.world.time_s(),
            end_s: f64::INFINITY,
        };
        // Validate before clearing, so that a bad force leaves the old pulls in place.
        pull.validate()?;
        let index = self.index(id)?;
        self.world
            .clear_pulls(index)
            .map_err(|e| self.sim_error(e, id))?;
        if force_n == DVec3::ZERO {
            return Ok(());
        }
        self.world
            .add_pull(index, pull)
            .map_err(|e| self.sim_error(e, id))
    }

    /// Steps `n` times (the scenario's commands applied as they fall due). A divergence stops
    /// the simulation at the step it happened: the error is returned, kept in
    /// [`Simulation::error`], and returned again by every later call.
    /// [`World::step_index`] tells how far it got.
    pub fn step(&mut self, n: u64) -> Result<(), EmbedError> {
        for _ in 0..n {
            if let Some(e) = &self.stopped {
                return Err(e.clone());
            }
            // The scenario's commands due now, then the step, as the scenes runner does.
            let count = self.world.character_count();
            let result = self
                .schedule
                .apply_due(&mut self.world)
                .and_then(|()| self.world.step())
                .map_err(|e| EmbedError::from_sim(e, count));
            if let Err(e) = result {
                let e = self.diverged_by_id(e);
                self.stopped = Some(e.clone());
                return Err(e);
            }
            // The core numbers the events' characters by index, the host by id.
            let ids = &self.ids;
            self.events
                .extend(self.world.events().iter().map(|e| FootstepEvent {
                    character: ids[e.character],
                    ..*e
                }));
            if self.events.len() > MAX_PENDING_EVENTS {
                let excess = self.events.len() - MAX_PENDING_EVENTS;
                self.events.drain(..excess);
            }
        }
        match &self.stopped {
            Some(e) => Err(e.clone()),
            None => Ok(()),
        }
    }

    /// Character `id` as a host sees it now: CoM, velocity, orientation, feet, contacts,
    /// phase, gait (standing, walking or running), counts.
    pub fn frame(&self, id: usize) -> Result<CharacterFrame, EmbedError> {
        let index = self.index(id)?;
        self.world
            .frame(index)
            .ok_or_else(|| self.unknown_character(id))
    }

    /// What the command governor made of character `id`'s command in the last step: the
    /// speed the gait was asked for (m/s), the fastest the governor allows now (m/s) and,
    /// when the speed is below the command, why ([`CommandLimit`]; `None`: the command's
    /// own speed). The same as `frame(id)?.governed`.
    pub fn governed(&self, id: usize) -> Result<GovernedCommand, EmbedError> {
        Ok(self.world.characters()[self.index(id)?].state.governed)
    }

    /// Where character `id`'s swinging foot is planned to land (world, m), while a foot
    /// swings; `None` otherwise (standing, flight, and a step's double support before the
    /// foot lifts).
    pub fn planned_foothold(&self, id: usize) -> Result<Option<DVec3>, EmbedError> {
        Ok(self.world.planned_foothold(self.index(id)?))
    }

    /// The velocity character `id`'s controller steered to in the last step (world, m/s;
    /// zero while standing): the one the planner placed the feet for.
    pub fn desired_velocity(&self, id: usize) -> Result<DVec3, EmbedError> {
        Ok(self.world.characters()[self.index(id)?]
            .state
            .desired_velocity_mps)
    }

    /// Whether character `id`'s path command has reached its goal (false under any other
    /// command).
    pub fn goal_reached(&self, id: usize) -> Result<bool, EmbedError> {
        Ok(self.world.characters()[self.index(id)?].state.goal_reached)
    }

    /// Every character's frame, in id order ([`Simulation::character_ids`]).
    pub fn frames(&self) -> impl Iterator<Item = CharacterFrame> + '_ {
        (0..self.world.character_count()).filter_map(|index| self.world.frame(index))
    }

    /// The footstep events (touchdowns and lift-offs, every character) since the last
    /// [`Simulation::drain_events`], oldest first; at most [`MAX_PENDING_EVENTS`].
    pub fn events(&self) -> &[FootstepEvent] {
        &self.events
    }

    /// Removes and returns the first `max` pending events (all of them if fewer).
    pub fn drain_events(&mut self, max: usize) -> Vec<FootstepEvent> {
        let n = max.min(self.events.len());
        self.events.drain(..n).collect()
    }

    /// Character `id`'s humanoid skeleton (`Skeleton::humanoid` of its leg rest length).
    pub fn skeleton(&self, id: usize) -> Result<&Skeleton, EmbedError> {
        self.skeletons[self.index(id)?]
            .as_ref()
            .map_err(|error| EmbedError::Skeleton {
                id,
                error: error.clone(),
            })
    }

    /// The style of the pose's parts the simulation does not determine (arm swing, head).
    pub fn pose_style(&self) -> &PoseStyle {
        &self.pose_style
    }

    /// Sets the pose style used by [`Simulation::pose`] and [`Simulation::pose_into`].
    pub fn set_pose_style(&mut self, style: PoseStyle) {
        self.pose_style = style;
    }

    /// Character `id`'s full-body pose now, posed through its [`PoseHistory`]: what the pose
    /// carries from the frames before (the walk-run blend, the eased lift-off, the swing's
    /// capped speeds) comes from the frames posed since the character was added, so a host
    /// that poses it after every step gets the pose the BVH and glTF exports give the same
    /// run. Posing the same step again gives the same pose; a frame more than
    /// [`footwork_anim::pose_history::MAX_FRAME_GAP_S`] after the last one posed (a host that
    /// poses rarely) is posed on its own, as `footwork_anim::pose_from_frame` poses it, and
    /// starts the history again. Then, as the exports, whatever of the pose is under the
    /// terrain is lifted onto it (`footwork_anim::keep_above_terrain`).
    pub fn pose(&mut self, id: usize) -> Result<Pose, EmbedError> {
        let mut pose = Pose::default();
        self.pose_into(id, &mut pose)?;
        Ok(pose)
    }

    /// [`Simulation::pose`] into an existing pose, reusing its buffers (no allocation once it
    /// has held this skeleton).
    pub fn pose_into(&mut self, id: usize, pose: &mut Pose) -> Result<(), EmbedError> {
        let frame = self.frame(id)?;
        let index = self.index(id)?;
        let skeleton = self.skeletons[index]
            .as_ref()
            .map_err(|error| EmbedError::Skeleton {
                id,
                error: error.clone(),
            })?;
        self.pose_histories[index][SKELETON_HISTORY]
            .pose_into(skeleton, &frame, &self.pose_style, pose)
            .map_err(|error| EmbedError::Pose { id, error })?;
        // Nothing under the terrain, as the exports (the pose knows the ground only at the
        // contacts).
        footwork_anim::keep_above_terrain(skeleton, self.world.terrain(), pose);
        Ok(())
    }

    /// Binds `rig` to character `id` (replacing any rig bound before): from now on
    /// [`Simulation::rig_pose`] and [`Simulation::rig_local_pose`] pose it. The character
    /// keeps its parameters: for the rig's soles to land on the contacts, give the character
    /// the rig's size (`rig.measure().character_params()` for a new one, or its leg rest
    /// length, hip half width and foot length through [`Simulation::set_param`]).
    pub fn bind_rig(&mut self, id: usize, rig: Retargeter) -> Result<(), EmbedError> {
        let index = self.index(id)?;
        if self.rigs.len() <= index {
            self.rigs.resize(index + 1, None);
        }
        self.rigs[index] = Some(rig);
        self.pose_histories[index][RIG_HISTORY].clear();
        Ok(())
    }

    /// Removes character `id`'s rig, returning it (`None` if it had none).
    pub fn unbind_rig(&mut self, id: usize) -> Result<Option<Retargeter>, EmbedError> {
        let index = self.index(id)?;
        self.pose_histories[index][RIG_HISTORY].clear();
        Ok(self.rigs.get_mut(index).and_then(Option::take))
    }

    /// The rig bound to character `id`, if any.
    pub fn rig(&self, id: usize) -> Result<Option<&Retargeter>, EmbedError> {
        let index = self.index(id)?;
        Ok(self.rigs.get(index).and_then(Option::as_ref))
    }

    fn bound_rig(&self, id: usize) -> Result<&Retargeter, EmbedError> {
        self.rig(id)?.ok_or(EmbedError::NoRig { id })
    }

    /// Character `id`'s rig posed now: footwork's pose computed on the rig's proxy skeleton
    /// (its proportions) through the rig's own [`PoseHistory`] and kept above the terrain (as
    /// [`Simulation::pose`]), then every bone's scene transform, the soles on footwork's ([`Retargeter::pose`]).
    pub fn rig_pose(&mut self, id: usize) -> Result<RigPose, EmbedError> {
        let frame = self.frame(id)?;
        let index = self.index(id)?;
        let target = self
            .rigs
            .get(index)
            .and_then(Option::as_ref)
            .ok_or(EmbedError::NoRig { id })?;
        let mut pose = self.pose_histories[index][RIG_HISTORY]
            .pose(target.proxy_skeleton(), &frame, &self.pose_style)
            .map_err(|error| EmbedError::Pose { id, error })?;
        footwork_anim::keep_above_terrain(target.proxy_skeleton(), self.world.terrain(), &mut pose);
        target.pose(&pose).map_err(|error| EmbedError::Rig {
            id: Some(id),
            error,
        })
    }

    /// Character `id`'s rig posed now as an engine sets its skeleton: each bone's rotation
    /// relative to its parent and the hips' translation ([`Simulation::rig_pose`] in local
    /// terms).
    pub fn rig_local_pose(&mut self, id: usize) -> Result<RigLocalPose, EmbedError> {
        let pose = self.rig_pose(id)?;
        let target = self.bound_rig(id)?;
        let hips_bone = target.hips_bone();
        Ok(RigLocalPose {
            local_rotations: pose.local_rotations(target.rig()),
            hips_bone,
            hips_translation: pose.hips_translation(target.rig(), hips_bone),
        })
    }

    /// The state digest of the world now (`footwork_core::world_digest`): equal across
    /// machines, thread counts and targets for the same scenario and step.
    pub fn digest(&self) -> u64 {
        footwork_core::world_digest(&self.world)
    }
}

/// The index in a character's pose histories of its skeleton's.
const SKELETON_HISTORY: usize = 0;
/// The index in a character's pose histories of its bound rig's.
const RIG_HISTORY: usize = 1;

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
