//! The footwork side of the plugin: one `footwork_embed::Simulation` per biped, all on the
//! same ground and time step, stepped together.
//!
//! Why one simulation per biped rather than one world: footwork's characters do not touch
//! each other (they share only the terrain, which is static, and a bridge or boxes, which the
//! plugin does not offer), so a character's steps are the same bits whichever world it is in
//! (`tests/plugin.rs` checks this against one footwork-embed world holding them all), and a
//! simulation per biped lets a despawned entity's character be dropped, which footwork-embed
//! has no call for, and keeps one character's divergence from stopping the others.

use std::collections::HashMap;

use bevy::prelude::{Entity, Resource};
use bevy::tasks::{ComputeTaskPool, ParallelSliceMut};
use footwork_anim::rig::{Retargeter, RigPose};
use footwork_embed::glam::DVec3;
use footwork_embed::{
    CharacterFrame, CharacterInit, CharacterParams, EmbedError, FootstepEvent, Pose, Pull,
    Simulation, Skeleton, Terrain, WorldParams,
};

use crate::ground::{piece_under, terrain_of, Ground, GroundError};
use crate::{BipedCommand, FootworkError};

/// One biped's character and what is kept for drawing it between steps.
#[derive(Debug, Clone)]
pub(crate) struct Slot {
    pub(crate) entity: Entity,
    pub(crate) sim: Simulation,
    /// The skeleton poses are computed on (the rig's proxy, or footwork's humanoid).
    pub(crate) skeleton: Skeleton,
    pub(crate) retargeter: Option<Retargeter>,
    /// The frames after the step before the last and after the last (equal until it steps).
    pub(crate) frames: [CharacterFrame; 2],
    /// The poses of `frames`.
    pub(crate) poses: [Pose; 2],
    /// The rig's poses of `frames`, with a rig.
    pub(crate) rig_poses: Option<[RigPose; 2]>,
}

/// The bipeds' simulations, their ground and time step: a resource the plugin inserts. Read
/// it for a biped's footwork-embed [`Simulation`] (its digest, frame, skeleton and pose).
#[derive(Resource, Debug, Clone)]
pub struct FootworkWorld {
    params: WorldParams,
    ground: Vec<Ground>,
    /// Each ground piece alone, to say which one a foot is on.
    singles: Vec<Terrain>,
    slots: Vec<Slot>,
    index: HashMap<Entity, usize>,
    step_index: u64,
}

impl FootworkWorld {
    /// A world of these parameters (time step, gravity, terrain); the bridge and boxes are
    /// refused (the plugin steps each biped on its own, see the module's documentation).
    pub fn new(params: WorldParams) -> Result<Self, FootworkError> {
        if params.bridge.is_some() || !params.boxes.is_empty() {
            return Err(FootworkError::Ground(GroundError::Unsupported {
                index: 0,
                why: "a bridge or drag boxes: the plugin's ground is static (flat, heightfield, \
                      boxes, ramps, stairs)"
                    .to_string(),
            }));
        }
        params
            .validate()
            .map_err(|e| FootworkError::Embed(EmbedError::Param(e)))?;
        Ok(Self {
            params,
            ground: Vec::new(),
            singles: Vec::new(),
            slots: Vec::new(),
            index: HashMap::new(),
            step_index: 0,
        })
    }

    /// The fixed time step, s.
    pub fn dt_s(&self) -> f64 {
        self.params.dt_s
    }

    /// The world parameters every biped's simulation is built with.
    pub fn params(&self) -> &WorldParams {
        &self.params
    }

    /// Steps taken by the plugin since it started.
    pub fn step_index(&self) -> u64 {
        self.step_index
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
        self.singles = terrain
            .pieces
            .iter()
            .map(|p| Terrain {
                pieces: vec![p.clone()],
            })
            .collect();
        self.params.terrain = terrain;
        self.ground = pieces.to_vec();
        Ok(())
    }

    /// The ground pieces last set.
    pub fn ground(&self) -> &[Ground] {
        &self.ground
    }

    /// The surface height at world (x, z), m.
    pub fn surface_height_m(&self, x: f64, z: f64) -> f64 {
        self.params.terrain.height(x, z)
    }

    /// Number of bipeds with a character.
    pub fn biped_count(&self) -> usize {
        self.slots.len()
    }

    /// The bipeds with a character, in the order they were added.
    pub fn bipeds(&self) -> impl Iterator<Item = Entity> + '_ {
        self.slots.iter().map(|s| s.entity)
    }

    /// The footwork-embed simulation of `entity`'s character (one character, id 0).
    pub fn simulation(&self, entity: Entity) -> Option<&Simulation> {
        self.slot(entity).map(|s| &s.sim)
    }

    /// The state digest of `entity`'s character (`Simulation::digest`).
    pub fn digest(&self, entity: Entity) -> Option<u64> {
        self.simulation(entity).map(Simulation::digest)
    }

    pub(crate) fn slot(&self, entity: Entity) -> Option<&Slot> {
        self.index.get(&entity).map(|&i| &self.slots[i])
    }

    pub(crate) fn slot_mut(&mut self, entity: Entity) -> Option<&mut Slot> {
        self.index.get(&entity).map(|&i| &mut self.slots[i])
    }

    /// Adds `entity`'s character; on error nothing changes.
    pub(crate) fn add(
        &mut self,
        entity: Entity,
        params: CharacterParams,
        init: CharacterInit,
        retargeter: Option<Retargeter>,
    ) -> Result<(), FootworkError> {
        let mut sim = Simulation::new(self.params.clone())?;
        sim.add_character(params, init)?;
        let skeleton = match &retargeter {
            Some(r) => r.proxy_skeleton().clone(),
            None => sim.skeleton(0)?.clone(),
        };
        let frame = sim.frame(0)?;
        let pose = footwork_anim::pose_from_frame(&skeleton, &frame, sim.pose_style())
            .map_err(|error| EmbedError::Pose { id: 0, error })?;
        let rig_poses = match &retargeter {
            Some(r) => {
                let p = r
                    .pose(&pose)
                    .map_err(|e| FootworkError::Rig(e.to_string()))?;
                Some([p.clone(), p])
            }
            None => None,
        };
        self.remove(entity);
        self.index.insert(entity, self.slots.len());
        self.slots.push(Slot {
            entity,
            sim,
            skeleton,
            retargeter,
            frames: [frame, frame],
            poses: [pose.clone(), pose],
            rig_poses,
        });
        Ok(())
    }

    /// Drops `entity`'s character, if it has one.
    pub(crate) fn remove(&mut self, entity: Entity) -> bool {
        let Some(i) = self.index.remove(&entity) else {
            return false;
        };
        self.slots.remove(i);
        for (k, s) in self.slots.iter().enumerate().skip(i) {
            self.index.insert(s.entity, k);
        }
        true
    }

    fn sim_mut(&mut self, entity: Entity) -> Result<&mut Simulation, FootworkError> {
        self.slot_mut(entity)
            .map(|s| &mut s.sim)
            .ok_or(FootworkError::NotABiped)
    }

    /// Gives `entity`'s character `command` (as footwork-embed's `set_command`).
    pub(crate) fn command(
        &mut self,
        entity: Entity,
        command: &BipedCommand,
    ) -> Result<(), FootworkError> {
        let terrain = self.params.terrain.clone();
        let core = command.to_core(|x, z| terrain.height(x, z));
        Ok(self.sim_mut(entity)?.set_command(0, core)?)
    }

    /// Replaces `entity`'s character's parameters.
    pub(crate) fn set_params(
        &mut self,
        entity: Entity,
        params: CharacterParams,
    ) -> Result<(), FootworkError> {
        Ok(self.sim_mut(entity)?.set_character_params(0, params)?)
    }

    /// Pushes `entity`'s character from now.
    pub(crate) fn push(
        &mut self,
        entity: Entity,
        force_n: DVec3,
        duration_s: f64,
        point_body_m: DVec3,
    ) -> Result<(), FootworkError> {
        Ok(self
            .sim_mut(entity)?
            .push(0, force_n, duration_s, point_body_m)?)
    }

    /// Replaces `entity`'s character's pulls by one constant force.
    pub(crate) fn pull(&mut self, entity: Entity, force_n: DVec3) -> Result<(), FootworkError> {
        // The force is checked before the simulation is looked up, as footwork-embed does.
        Pull {
            force_n,
            start_s: 0.0,
            end_s: f64::INFINITY,
        }
        .validate()
        .map_err(|e| FootworkError::Embed(EmbedError::Param(e)))?;
        Ok(self.sim_mut(entity)?.set_pull(0, force_n)?)
    }

    /// Steps every character once; `footstep` gets each footstep event (with the ground
    /// piece under it) and `fault` each character that stopped at this step, in the order
    /// the characters were added. Poses of the new frames are computed for drawing. With
    /// [`PARALLEL_MIN_BIPEDS`] or more, the characters step on Bevy's compute task pool:
    /// they are independent, so the bits and the order of what is reported are the same.
    pub(crate) fn step(
        &mut self,
        mut footstep: impl FnMut(Entity, FootstepEvent, Option<usize>),
        mut fault: impl FnMut(Entity, FootworkError),
    ) {
        self.step_index += 1;
        let singles = &self.singles;
        let outcomes: Vec<Outcome> = match ComputeTaskPool::try_get() {
            Some(pool) if self.slots.len() >= PARALLEL_MIN_BIPEDS => self
                .slots
                .par_splat_map_mut(pool, None, |_, chunk| {
                    chunk
                        .iter_mut()
                        .map(|s| s.step(singles))
                        .collect::<Vec<_>>()
                })
                .into_iter()
                .flatten()
                .collect(),
            _ => self.slots.iter_mut().map(|s| s.step(singles)).collect(),
        };
        for (slot, outcome) in self.slots.iter().zip(outcomes) {
            for (event, piece) in outcome.footsteps {
                footstep(slot.entity, event, piece);
            }
            if let Some(e) = outcome.fault {
                fault(slot.entity, e);
            }
        }
    }
}

/// Bipeds from which a step is shared out over Bevy's compute task pool (below, the
/// hand-over costs more than it saves).
pub const PARALLEL_MIN_BIPEDS: usize = 16;

/// What one character's step reports.
struct Outcome {
    footsteps: Vec<(FootstepEvent, Option<usize>)>,
    fault: Option<FootworkError>,
}

impl Slot {
    /// One step of this character; `singles` are the ground pieces one by one.
    fn step(&mut self, singles: &[Terrain]) -> Outcome {
        let mut out = Outcome {
            footsteps: Vec::new(),
            fault: None,
        };
        if self.sim.error().is_some() {
            return out;
        }
        if let Err(e) = self.sim.step(1) {
            out.fault = Some(e.into());
            return out;
        }
        out.footsteps = self
            .sim
            .drain_events(usize::MAX)
            .into_iter()
            .map(|event| {
                let piece = (!singles.is_empty())
                    .then(|| piece_under(singles, event.pos_world.x, event.pos_world.z))
                    .flatten();
                (event, piece)
            })
            .collect();
        let Ok(frame) = self.sim.frame(0) else {
            return out;
        };
        self.frames = [self.frames[1], frame];
        let [old, new] = &mut self.poses;
        std::mem::swap(old, new);
        if let Err(error) =
            footwork_anim::pose_into(&self.skeleton, &frame, self.sim.pose_style(), new)
        {
            out.fault = Some(FootworkError::Embed(EmbedError::Pose { id: 0, error }));
            *new = old.clone();
            return out;
        }
        if let (Some(r), Some([old_rig, new_rig])) = (&self.retargeter, &mut self.rig_poses) {
            std::mem::swap(old_rig, new_rig);
            match r.pose(new) {
                Ok(p) => *new_rig = p,
                Err(e) => {
                    out.fault = Some(FootworkError::Rig(e.to_string()));
                    *new_rig = old_rig.clone();
                }
            }
        }
        out
    }
}
