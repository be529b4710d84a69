//! The footwork side of the plugin: one `footwork_embed::Simulation` holding every biped's
//! character, on the plugin's ground (and its bridge and boxes, which the characters share),
//! stepped once per tick; and what each biped keeps for drawing between steps.
//!
//! A despawned biped's character is removed from the world
//! (`Simulation::remove_character`): the others keep their ids and step on as in a world that
//! never held it.

use std::collections::HashMap;

use bevy::prelude::{Entity, Resource};
use bevy::tasks::{ComputeTaskPool, ParallelSliceMut};
use footwork_anim::rig::{Retargeter, RigPose};
use footwork_embed::glam::DVec3;
use footwork_embed::{
    CharacterFrame, CharacterInit, CharacterParams, EmbedError, FootstepEvent, Pose, PoseHistory,
    PoseStyle, Pull, Simulation, Skeleton, Terrain, WorldParams,
};

use crate::ground::{piece_under, terrain_of, Ground, GroundError};
use crate::{BipedCommand, FootworkError};

/// One biped's character and what is kept for drawing it between steps.
#[derive(Debug, Clone)]
pub(crate) struct Slot {
    pub(crate) entity: Entity,
    /// Its character's id in the simulation.
    pub(crate) id: usize,
    /// The world's step index when the character was added.
    pub(crate) added_at_step: u64,
    /// The skeleton poses are computed on (the rig's proxy, or footwork's humanoid).
    pub(crate) skeleton: Skeleton,
    pub(crate) retargeter: Option<Retargeter>,
    /// The frames after the step before the last and after the last (equal until it steps).
    pub(crate) frames: [CharacterFrame; 2],
    /// The poses of `frames`.
    pub(crate) poses: [Pose; 2],
    /// The rig's poses of `frames`, with a rig.
    pub(crate) rig_poses: Option<[RigPose; 2]>,
    /// What the pose carries from the frames posed since the character was added (the
    /// walk-run blend, the eased lift-off): the exports' pose of the same run.
    pub(crate) history: PoseHistory,
}

/// The bipeds' world: one footwork-embed [`Simulation`] holding every biped's character, its
/// ground and time step; a resource the plugin inserts. Read it for the simulation (its
/// digest, a character's frame, skeleton and pose by [`FootworkWorld::character_id`]).
#[derive(Resource, Debug, Clone)]
pub struct FootworkWorld {
    params: WorldParams,
    ground: Vec<Ground>,
    /// Each ground piece alone, to say which one a foot is on.
    singles: Vec<Terrain>,
    sim: Simulation,
    /// The bipeds with a character, in the order their characters were added (the
    /// simulation's id order).
    slots: Vec<Slot>,
    index: HashMap<Entity, usize>,
    /// The biped of each character id.
    by_id: HashMap<usize, Entity>,
}

impl FootworkWorld {
    /// A world of these parameters (time step, gravity, terrain, bridge, boxes): every biped's
    /// character is added to it, so that they share the bridge and the boxes.
    pub fn new(params: WorldParams) -> Result<Self, FootworkError> {
        let sim = Simulation::new(params.clone())?;
        Ok(Self {
            params,
            ground: Vec::new(),
            singles: Vec::new(),
            sim,
            slots: Vec::new(),
            index: HashMap::new(),
            by_id: HashMap::new(),
        })
    }

    /// The fixed time step, s.
    pub fn dt_s(&self) -> f64 {
        self.params.dt_s
    }

    /// The world parameters the simulation was built with.
    pub fn params(&self) -> &WorldParams {
        &self.params
    }

    /// Steps the world has taken since the plugin started (with or without bipeds).
    pub fn step_index(&self) -> u64 {
        self.sim.world().step_index()
    }

    /// Sets the ground to `pieces` (checked; on error nothing changes). Only while no biped
    /// exists: each character's state is built on the ground it started on.
    pub fn set_ground(&mut self, pieces: &[Ground]) -> Result<(), GroundError> {
        if !self.slots.is_empty() {
            return Err(GroundError::BipedsExist {
                count: self.slots.len(),
            });
        }
        let terrain = terrain_of(pieces)?;
        let params = WorldParams {
            terrain: terrain.clone(),
            ..self.params.clone()
        };
        let mut sim = Simulation::new(params.clone()).map_err(|e| GroundError::Unsupported {
            index: 0,
            why: e.to_string(),
        })?;
        // The new world goes on from the old one's clock (steps without bipeds).
        let steps = self.sim.world().step_index();
        sim.step(steps).map_err(|e| GroundError::Unsupported {
            index: 0,
            why: e.to_string(),
        })?;
        self.singles = terrain
            .pieces
            .iter()
            .map(|p| Terrain {
                pieces: vec![p.clone()],
            })
            .collect();
        self.params = params;
        self.sim = sim;
        self.ground = pieces.to_vec();
        Ok(())
    }

    /// The ground pieces last set.
    pub fn ground(&self) -> &[Ground] {
        &self.ground
    }

    /// The surface height at world (x, z), m (terrain and bridge).
    pub fn surface_height_m(&self, x: f64, z: f64) -> f64 {
        self.sim.world().surface(x, z).0
    }

    /// Number of bipeds with a character.
    pub fn biped_count(&self) -> usize {
        self.slots.len()
    }

    /// The bipeds with a character, in the order they were added.
    pub fn bipeds(&self) -> impl Iterator<Item = Entity> + '_ {
        self.slots.iter().map(|s| s.entity)
    }

    /// The footwork-embed simulation holding every biped's character.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The id of `entity`'s character in [`FootworkWorld::simulation`].
    pub fn character_id(&self, entity: Entity) -> Option<usize> {
        self.slot(entity).map(|s| s.id)
    }

    /// The biped whose character has this id.
    pub fn biped_of(&self, id: usize) -> Option<Entity> {
        self.by_id.get(&id).copied()
    }

    /// The world's step index when `entity`'s character was added (its first step is the
    /// next one).
    pub fn added_at_step(&self, entity: Entity) -> Option<u64> {
        self.slot(entity).map(|s| s.added_at_step)
    }

    /// `entity`'s character after the last step.
    pub fn frame(&self, entity: Entity) -> Option<CharacterFrame> {
        self.slot(entity).map(|s| s.frames[1])
    }

    /// The state digest of the whole world (`Simulation::digest`: every character, plank and
    /// box), equal to footwork-embed's for the same characters and commands.
    pub fn digest(&self) -> u64 {
        self.sim.digest()
    }

    pub(crate) fn slot(&self, entity: Entity) -> Option<&Slot> {
        self.index.get(&entity).map(|&i| &self.slots[i])
    }

    /// Adds `entity`'s character (replacing one it had); on error nothing changes.
    pub(crate) fn add(
        &mut self,
        entity: Entity,
        params: CharacterParams,
        init: CharacterInit,
        retargeter: Option<Retargeter>,
    ) -> Result<(), FootworkError> {
        self.remove(entity);
        let id = self.sim.add_character(params, init)?;
        match self.drawing_state(entity, id, retargeter) {
            Ok(slot) => {
                self.index.insert(entity, self.slots.len());
                self.by_id.insert(id, entity);
                self.slots.push(slot);
                Ok(())
            }
            Err(e) => {
                // (The character was just added: it can be removed.)
                let _ = self.sim.remove_character(id);
                Err(e)
            }
        }
    }

    /// A new character's drawing state: its frame, pose and rig pose now.
    fn drawing_state(
        &self,
        entity: Entity,
        id: usize,
        retargeter: Option<Retargeter>,
    ) -> Result<Slot, FootworkError> {
        let skeleton = match &retargeter {
            Some(r) => r.proxy_skeleton().clone(),
            None => self.sim.skeleton(id)?.clone(),
        };
        let frame = self.sim.frame(id)?;
        let mut history = PoseHistory::on_terrain(self.sim.world().terrain().clone());
        let mut pose = history
            .pose(&skeleton, &frame, self.sim.pose_style())
            .map_err(|error| EmbedError::Pose { id, error })?;
        footwork_anim::keep_above_terrain(&skeleton, self.sim.world().terrain(), &mut pose);
        let rig_poses = match &retargeter {
            Some(r) => {
                let p = r
                    .pose(&pose)
                    .map_err(|e| FootworkError::Rig(e.to_string()))?;
                Some([p.clone(), p])
            }
            None => None,
        };
        Ok(Slot {
            entity,
            id,
            added_at_step: self.sim.world().step_index(),
            skeleton,
            retargeter,
            frames: [frame, frame],
            poses: [pose.clone(), pose],
            rig_poses,
            history,
        })
    }

    /// Removes `entity`'s character from the world, if it has one.
    pub(crate) fn remove(&mut self, entity: Entity) -> bool {
        let Some(i) = self.index.remove(&entity) else {
            return false;
        };
        let slot = self.slots.remove(i);
        self.by_id.remove(&slot.id);
        // (The id is the slot's own: the simulation knows it.)
        let _ = self.sim.remove_character(slot.id);
        for (k, s) in self.slots.iter().enumerate().skip(i) {
            self.index.insert(s.entity, k);
        }
        true
    }

    fn id_of(&self, entity: Entity) -> Result<usize, FootworkError> {
        self.character_id(entity).ok_or(FootworkError::NotABiped)
    }

    /// Gives `entity`'s character `command` (as footwork-embed's `set_command`).
    pub(crate) fn command(
        &mut self,
        entity: Entity,
        command: &BipedCommand,
    ) -> Result<(), FootworkError> {
        let id = self.id_of(entity)?;
        let world = self.sim.world();
        let core = command.to_core(|x, z| world.surface(x, z).0);
        Ok(self.sim.set_command(id, core)?)
    }

    /// Replaces `entity`'s character's parameters.
    pub(crate) fn set_params(
        &mut self,
        entity: Entity,
        params: CharacterParams,
    ) -> Result<(), FootworkError> {
        let id = self.id_of(entity)?;
        Ok(self.sim.set_character_params(id, params)?)
    }

    /// Pushes `entity`'s character from now.
    pub(crate) fn push(
        &mut self,
        entity: Entity,
        force_n: DVec3,
        duration_s: f64,
        point_body_m: DVec3,
    ) -> Result<(), FootworkError> {
        let id = self.id_of(entity)?;
        Ok(self.sim.push(id, force_n, duration_s, point_body_m)?)
    }

    /// Replaces `entity`'s character's pulls by one constant force.
    pub(crate) fn pull(&mut self, entity: Entity, force_n: DVec3) -> Result<(), FootworkError> {
        // The force is checked before the character is looked up, as footwork-embed does.
        Pull {
            force_n,
            start_s: 0.0,
            end_s: f64::INFINITY,
        }
        .validate()
        .map_err(|e| FootworkError::Embed(EmbedError::Param(e)))?;
        let id = self.id_of(entity)?;
        Ok(self.sim.set_pull(id, force_n)?)
    }

    /// Whether the world has stopped (a character's state diverged: footwork-embed stops the
    /// whole simulation then).
    pub(crate) fn stopped(&self) -> bool {
        self.sim.error().is_some()
    }

    /// Steps the world once; `footstep` gets each footstep event (with the ground piece under
    /// it) in the simulation's order (step, then character), and `fault` each biped when the
    /// world stops at this step. Poses of the new frames are computed for drawing; with
    /// [`PARALLEL_MIN_BIPEDS`] or more bipeds, on Bevy's compute task pool (each biped's pose
    /// depends on its frame alone, so the results are the same).
    pub(crate) fn step(
        &mut self,
        mut footstep: impl FnMut(Entity, FootstepEvent, Option<usize>),
        mut fault: impl FnMut(Entity, FootworkError),
    ) {
        if self.stopped() {
            return;
        }
        if let Err(e) = self.sim.step(1) {
            let error = FootworkError::from(e);
            for s in &self.slots {
                fault(s.entity, error.clone());
            }
            return;
        }
        for event in self.sim.drain_events(usize::MAX) {
            let Some(&entity) = self.by_id.get(&event.character) else {
                continue;
            };
            let piece = (!self.singles.is_empty())
                .then(|| piece_under(&self.singles, event.pos_world.x, event.pos_world.z))
                .flatten();
            footstep(entity, event, piece);
        }
        let sim = &self.sim;
        let style = sim.pose_style();
        let faults: Vec<Option<FootworkError>> = match ComputeTaskPool::try_get() {
            Some(pool) if self.slots.len() >= PARALLEL_MIN_BIPEDS => self
                .slots
                .par_splat_map_mut(pool, None, |_, chunk| {
                    chunk
                        .iter_mut()
                        .map(|s| s.advance(sim, style))
                        .collect::<Vec<_>>()
                })
                .into_iter()
                .flatten()
                .collect(),
            _ => self
                .slots
                .iter_mut()
                .map(|s| s.advance(sim, style))
                .collect(),
        };
        for (slot, f) in self.slots.iter().zip(faults) {
            if let Some(e) = f {
                fault(slot.entity, e);
            }
        }
    }
}

/// Bipeds from which their poses after a step are computed on Bevy's compute task pool
/// (below, the hand-over costs more than it saves). footwork's own step runs its characters
/// on all cores from 64 of them (footwork-core's `parallel` feature).
pub const PARALLEL_MIN_BIPEDS: usize = 16;

impl Slot {
    /// Takes the character's frame after a step and poses it (and its rig); a fault if it
    /// cannot be posed (the last pose is kept).
    fn advance(&mut self, sim: &Simulation, style: &PoseStyle) -> Option<FootworkError> {
        let frame = sim.frame(self.id).ok()?;
        self.frames = [self.frames[1], frame];
        let [old, new] = &mut self.poses;
        std::mem::swap(old, new);
        if let Err(error) = self.history.pose_into(&self.skeleton, &frame, style, new) {
            *new = old.clone();
            return Some(FootworkError::Embed(EmbedError::Pose {
                id: self.id,
                error,
            }));
        }
        // Nothing under the terrain, as footwork-embed's pose and the exports.
        footwork_anim::keep_above_terrain(&self.skeleton, sim.world().terrain(), new);
        if let (Some(r), Some([old_rig, new_rig])) = (&self.retargeter, &mut self.rig_poses) {
            std::mem::swap(old_rig, new_rig);
            match r.pose(new) {
                Ok(p) => *new_rig = p,
                Err(e) => {
                    *new_rig = old_rig.clone();
                    return Some(FootworkError::Rig(e.to_string()));
                }
            }
        }
        None
    }
}
