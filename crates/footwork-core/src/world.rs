//! The world: terrain, an optional bridge, boxes, and any number of characters sharing them.
//!
//! `World::step` runs each character's step against a read-only view of the shared bodies
//! (in parallel with the `parallel` feature), then applies the impulses they produced to the
//! planks and boxes in character order, then integrates the planks and boxes. The result does
//! not depend on the number of threads.

use glam::DVec3;

use crate::bridge::{Bridge, BridgeParams, Plank};
use crate::character::{
    Character, CharacterInit, CharacterState, Command, FootstepEvent, StepContext, StepOutput,
    LOAD_FILTER_TIME_CONSTANT_S,
};
use crate::disturb::{DragBox, Pull, Push, RandomPushes, Rope};
use crate::error::{check_range, ParamError, SimError};
use crate::frame::CharacterFrame;
use crate::params::{CharacterParams, DEFAULT_DT_S, GRAVITY_MPS2};
use crate::surface::{surface_at, Surface};
use crate::terrain::Terrain;

/// Parameters of a world.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldParams {
    /// Fixed time step, s, accepted in [1/1000, 1/30] (the range `docs/reliability.md` shows
    /// stable; outside it the world is refused with a `ParamError`).
    pub dt_s: f64,
    /// Gravity magnitude, m/s^2 (acts along -Y).
    pub gravity_mps2: f64,
    /// The static terrain.
    pub terrain: Terrain,
    /// An optional bridge of sprung planks.
    pub bridge: Option<BridgeParams>,
    /// Boxes that can be dragged on a rope.
    pub boxes: Vec<DragBox>,
}

impl Default for WorldParams {
    fn default() -> Self {
        Self {
            dt_s: DEFAULT_DT_S,
            gravity_mps2: GRAVITY_MPS2,
            terrain: Terrain::flat(),
            bridge: None,
            boxes: Vec::new(),
        }
    }
}

/// Smallest accepted time step, s.
pub const MIN_DT_S: f64 = 1.0 / 1000.0;
/// Largest accepted time step, s.
pub const MAX_DT_S: f64 = 1.0 / 30.0;

impl WorldParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("world.dt_s", self.dt_s, MIN_DT_S, MAX_DT_S)?;
        check_range("world.gravity_mps2", self.gravity_mps2, 0.0, 100.0)?;
        self.terrain.validate()?;
        if let Some(b) = &self.bridge {
            b.validate()?;
        }
        self.boxes
            .iter()
            .enumerate()
            .try_for_each(|(i, b)| b.validate(i))
    }
}

/// A world of characters.
#[derive(Debug, Clone)]
pub struct World {
    dt_s: f64,
    gravity_mps2: f64,
    terrain: Terrain,
    bridge: Option<Bridge>,
    boxes: Vec<DragBox>,
    characters: Vec<Character>,
    outputs: Vec<StepOutput>,
    box_forces: Vec<DVec3>,
    events: Vec<FootstepEvent>,
    time_s: f64,
    step_index: u64,
    /// What every step derives from the constant parameters, worked out once.
    constants: StepConstants,
}

/// The per-step constants of a world (its time step, gravity, terrain and bridge never
/// change after construction).
#[derive(Debug, Clone, Copy)]
struct StepConstants {
    /// `1 / g`, s^2/m.
    inv_g: f64,
    /// `dt / (tau + dt)` of the sustained-load low-pass.
    load_filter_alpha: f64,
    /// The surface height when it is one level plane (flat terrain, no bridge), m.
    level_ground_m: Option<f64>,
}

impl World {
    /// Builds a world; invalid parameters are rejected with a [`ParamError`].
    pub fn new(params: WorldParams) -> Result<Self, ParamError> {
        params.validate()?;
        let bridge = params
            .bridge
            .map(|b| Bridge::new(b, params.gravity_mps2))
            .transpose()?;
        let constants = StepConstants {
            inv_g: 1.0 / params.gravity_mps2,
            load_filter_alpha: params.dt_s / (LOAD_FILTER_TIME_CONSTANT_S + params.dt_s),
            level_ground_m: params.terrain.flat_height().filter(|_| bridge.is_none()),
        };
        Ok(Self {
            constants,
            dt_s: params.dt_s,
            gravity_mps2: params.gravity_mps2,
            terrain: params.terrain,
            bridge,
            box_forces: vec![DVec3::ZERO; params.boxes.len()],
            boxes: params.boxes,
            characters: Vec::new(),
            outputs: Vec::new(),
            events: Vec::with_capacity(16),
            time_s: 0.0,
            step_index: 0,
        })
    }

    /// Adds a character; returns its id. Parameters are validated first.
    pub fn add_character(
        &mut self,
        params: CharacterParams,
        init: CharacterInit,
    ) -> Result<usize, ParamError> {
        params.validate()?;
        check_range("init.position_x", init.position_xz.x, -1e5, 1e5)?;
        check_range("init.position_z", init.position_xz.y, -1e5, 1e5)?;
        check_range("init.heading_rad", init.heading_rad, -10.0, 10.0)?;
        check_range(
            "init.leg_length_fraction",
            init.leg_length_fraction,
            0.6,
            1.0,
        )?;
        check_range("init.drop_height_m", init.drop_height_m, 0.0, 100.0)?;
        crate::error::check_vec("init.velocity_mps", init.velocity_mps, 50.0)?;
        crate::error::check_vec("init.angular_velocity_rps", init.angular_velocity_rps, 50.0)?;
        let c = Character::new(
            params,
            init,
            &self.terrain,
            self.bridge.as_ref(),
            self.gravity_mps2,
        );
        self.characters.push(c);
        self.outputs.push(StepOutput::default());
        self.events.reserve(4);
        Ok(self.characters.len() - 1)
    }

    /// Removes character `id` and returns it; the characters after it move down one id
    /// (ids are positions in [`World::characters`]). The last step's events follow: the
    /// removed character's are dropped and the others renumbered. The shared bodies keep what
    /// it did to them.
    pub fn remove_character(&mut self, id: usize) -> Result<Character, SimError> {
        if id >= self.characters.len() {
            return Err(SimError::UnknownId {
                kind: "character",
                id,
            });
        }
        self.outputs.remove(id);
        self.events.retain(|e| e.character != id);
        for e in &mut self.events {
            if e.character > id {
                e.character -= 1;
            }
        }
        Ok(self.characters.remove(id))
    }

    fn character_mut(&mut self, id: usize) -> Result<&mut Character, SimError> {
        self.characters.get_mut(id).ok_or(SimError::UnknownId {
            kind: "character",
            id,
        })
    }

    /// Sets a character's command. Waypoints and speeds are validated.
    pub fn set_command(&mut self, id: usize, command: Command) -> Result<(), SimError> {
        match &command {
            Command::Stand => {}
            Command::Velocity { velocity_mps } => {
                crate::error::check_vec("command.velocity_mps", *velocity_mps, 20.0)?
            }
            Command::Face { heading_rad } => {
                check_range("command.heading_rad", *heading_rad, -10.0, 10.0)?
            }
            Command::Path {
                waypoints,
                speed_mps,
                goal_radius_m,
            } => {
                if waypoints.is_empty() {
                    return Err(ParamError::new(
                        "command.waypoints.len",
                        0.0,
                        "at least 1 waypoint",
                    )
                    .into());
                }
                for (i, w) in waypoints.iter().enumerate() {
                    crate::error::check_vec(&format!("command.waypoints[{i}]"), *w, 1e5)?;
                }
                check_range("command.speed_mps", *speed_mps, 0.0, 20.0)?;
                check_range("command.goal_radius_m", *goal_radius_m, 0.01, 100.0)?;
            }
        }
        let c = self.character_mut(id)?;
        c.command = command;
        c.state.goal_reached = false;
        c.state.path_index = 0;
        Ok(())
    }

    /// Schedules a push on a character.
    pub fn add_push(&mut self, id: usize, push: Push) -> Result<(), SimError> {
        push.validate()?;
        self.character_mut(id)?.pushes.push(push);
        Ok(())
    }

    /// Applies a sustained pull to a character.
    pub fn add_pull(&mut self, id: usize, pull: Pull) -> Result<(), SimError> {
        pull.validate()?;
        self.character_mut(id)?.pulls.push(pull);
        Ok(())
    }

    /// Removes every pull of a character (for interactive hosts).
    pub fn clear_pulls(&mut self, id: usize) -> Result<(), SimError> {
        self.character_mut(id)?.pulls.clear();
        Ok(())
    }

    /// Gives a character seeded random single-frame pushes.
    pub fn set_random_pushes(&mut self, id: usize, p: RandomPushes) -> Result<(), SimError> {
        p.validate()?;
        self.character_mut(id)?.add_random_pushes(p);
        Ok(())
    }

    /// Ties a character to a box with a rope.
    pub fn attach_rope(&mut self, id: usize, rope: Rope) -> Result<(), SimError> {
        rope.validate()?;
        if rope.box_id >= self.boxes.len() {
            return Err(SimError::UnknownId {
                kind: "box",
                id: rope.box_id,
            });
        }
        self.character_mut(id)?.rope = Some(rope);
        Ok(())
    }

    /// Replaces a character's parameters (validated; the state is kept). On error nothing
    /// changes.
    pub fn set_character_params(
        &mut self,
        id: usize,
        params: CharacterParams,
    ) -> Result<(), SimError> {
        params.validate()?;
        let g = self.gravity_mps2;
        let c = self.character_mut(id)?;
        if params.oriented_body != c.params.oriented_body || params.mass_kg != c.params.mass_kg {
            return Err(ParamError::new(
                "character.mass_kg / oriented_body",
                params.mass_kg,
                "unchanged after construction (build a new character instead)",
            )
            .into());
        }
        c.set_params(params, g);
        Ok(())
    }

    /// Advances the world by one fixed step.
    pub fn step(&mut self) -> Result<(), SimError> {
        // What every character's step sees.
        let shared = StepContext {
            dt_s: self.dt_s,
            g: self.gravity_mps2,
            inv_g: self.constants.inv_g,
            load_filter_alpha: self.constants.load_filter_alpha,
            time_s: self.time_s,
            surface: Surface {
                terrain: &self.terrain,
                bridge: self.bridge.as_ref(),
                level_ground_m: self.constants.level_ground_m,
            },
            boxes: &self.boxes[..],
        };
        let run = |(c, out): (&mut Character, &mut StepOutput)| c.step(&shared, out);
        // WebAssembly has no threads here: step in order there.
        #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
        {
            use rayon::prelude::*;
            if self.characters.len() >= 64 {
                self.characters
                    .par_iter_mut()
                    .zip(self.outputs.par_iter_mut())
                    .with_min_len(32)
                    .for_each(run);
            } else {
                self.characters
                    .iter_mut()
                    .zip(self.outputs.iter_mut())
                    .for_each(run);
            }
        }
        #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
        self.characters
            .iter_mut()
            .zip(self.outputs.iter_mut())
            .for_each(run);

        // Shared bodies take the characters' impulses, in character order.
        self.events.clear();
        self.box_forces.iter_mut().for_each(|f| *f = DVec3::ZERO);
        let mut diverged = None;
        for (i, out) in self.outputs.iter().enumerate() {
            if let Some(b) = self.bridge.as_mut() {
                for &(k, p, at, l) in &out.plank_impulses[..out.plank_impulse_count] {
                    b.apply_impulse(k, p, at, l);
                }
            }
            if let Some((k, f)) = out.box_force {
                self.box_forces[k] += f;
            }
            self.events.extend(
                out.events()
                    .iter()
                    .map(|e| FootstepEvent { character: i, ..*e }),
            );
            if out.diverged && diverged.is_none() {
                diverged = Some(i);
            }
        }
        if let Some(b) = self.bridge.as_mut() {
            b.integrate(self.dt_s, self.gravity_mps2);
        }
        for (b, f) in self.boxes.iter_mut().zip(&self.box_forces) {
            let ground = self.terrain.height(b.pos.x, b.pos.z);
            b.integrate(*f, ground, self.gravity_mps2, self.dt_s);
        }
        self.time_s = (self.step_index + 1) as f64 * self.dt_s;
        self.step_index += 1;
        self.check_finite(diverged)
    }

    /// Steps `n` times, stopping at the first error.
    pub fn step_n(&mut self, n: u64) -> Result<(), SimError> {
        (0..n).try_for_each(|_| self.step())
    }

    /// The error for the first character whose step diverged (`diverged`, from the step
    /// outputs), else for the first plank that did.
    fn check_finite(&self, diverged: Option<usize>) -> Result<(), SimError> {
        if let Some(i) = diverged {
            let b = &self.characters[i].state.body;
            return Err(SimError::Diverged {
                step: self.step_index - 1,
                what: format!("character {i}: CoM {} velocity {}", b.pos, b.vel),
            });
        }
        if let Some(b) = &self.bridge {
            let mut awake = b.awake_planks().iter();
            if let Some(&k) = awake.find(|&&k| !b.planks[k].body.is_finite()) {
                return Err(SimError::Diverged {
                    step: self.step_index - 1,
                    what: format!("plank {k}"),
                });
            }
        }
        Ok(())
    }

    /// Simulation time, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Number of steps taken.
    pub fn step_index(&self) -> u64 {
        self.step_index
    }

    /// The fixed time step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Gravity magnitude, m/s^2.
    pub fn gravity_mps2(&self) -> f64 {
        self.gravity_mps2
    }

    /// The terrain.
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// The bridge, if any.
    pub fn bridge(&self) -> Option<&Bridge> {
        self.bridge.as_ref()
    }

    /// The bridge's planks (empty without a bridge).
    pub fn planks(&self) -> &[Plank] {
        self.bridge.as_ref().map_or(&[], |b| &b.planks)
    }

    /// The boxes.
    pub fn boxes(&self) -> &[DragBox] {
        &self.boxes
    }

    /// Number of characters.
    pub fn character_count(&self) -> usize {
        self.characters.len()
    }

    /// A character (parameters, command, state).
    pub fn character(&self, id: usize) -> Option<&Character> {
        self.characters.get(id)
    }

    /// All characters.
    pub fn characters(&self) -> &[Character] {
        &self.characters
    }

    /// A character's state.
    pub fn state(&self, id: usize) -> Option<&CharacterState> {
        self.characters.get(id).map(|c| &c.state)
    }

    /// What a host reads of a character this step.
    pub fn frame(&self, id: usize) -> Option<CharacterFrame> {
        self.characters
            .get(id)
            .map(|c| CharacterFrame::of(c, self.time_s))
    }

    /// Footstep events of the last step, in character order.
    pub fn events(&self) -> &[FootstepEvent] {
        &self.events
    }

    /// Height (m) and unit normal of the highest surface (terrain or plank) at (x, z).
    pub fn surface(&self, x: f64, z: f64) -> (f64, DVec3) {
        let s = surface_at(&self.terrain, self.bridge.as_ref(), x, z);
        (s.height_m, s.normal)
    }

    /// The planned foothold of a character's swing foot, if it is swinging.
    pub fn planned_foothold(&self, id: usize) -> Option<DVec3> {
        let c = self.characters.get(id)?;
        match c.state.phase {
            // (In the double support before it lifts, the foot has no foothold yet.)
            crate::character::GaitPhase::Stepping { swing }
                if c.state.feet[swing.index()].contact == crate::character::FootContact::Swing =>
            {
                Some(c.state.feet[swing.index()].swing_target)
            }
            _ => None,
        }
    }

    /// Rebuilds every character's caches (the step's workspace of values derived from the
    /// state) from the state. Changes no result: the steps after it give the same bits as
    /// without it.
    pub fn clear_caches(&mut self) {
        self.characters.iter_mut().for_each(Character::clear_caches);
    }

    /// Mutable access to a character's body (for hosts that teleport or throw it).
    /// Velocities and positions are validated: on error nothing changes.
    pub fn set_body_velocity(
        &mut self,
        id: usize,
        vel: DVec3,
        ang_vel: DVec3,
    ) -> Result<(), SimError> {
        crate::error::check_vec("body.vel", vel, 50.0)?;
        crate::error::check_vec("body.ang_vel", ang_vel, 50.0)?;
        let c = self.character_mut(id)?;
        c.state.body.vel = vel;
        if c.params.oriented_body {
            c.state.body.ang_vel = ang_vel;
        }
        Ok(())
    }
}
