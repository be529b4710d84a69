//! Messages between gameplay code and the plugin: pushes and pulls in, footsteps and faults
//! out. The plugin reads and writes them in its schedule (the fixed step by default), so
//! each is handled once whatever the frame rate.

use std::fmt;

use bevy::math::Vec3;
use bevy::prelude::{Entity, Message};
use footwork_embed::{EmbedError, FootstepKind, Side, SupportBody};

use crate::GroundError;

/// Pushes a biped from the next step: `force_n` (N, world) for `duration_s` at
/// `point_body_m` (m, the body frame, from the CoM). A push footwork refuses (NaN, too long)
/// is reported as a [`BipedFault`].
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct PushBiped {
    /// The biped.
    pub entity: Entity,
    /// The force, N, world.
    pub force_n: Vec3,
    /// How long it lasts, s.
    pub duration_s: f32,
    /// Where it acts, body frame, m from the CoM.
    pub point_body_m: Vec3,
}

/// Replaces a biped's sustained pulls by one constant force from the next step (a zero force
/// removes them): a leash, a wind, a hand dragging it.
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct PullBiped {
    /// The biped.
    pub entity: Entity,
    /// The force, N, world.
    pub force_n: Vec3,
}

/// A foot landed or lifted: for sounds, decals and dust. Sent once per event, in the order
/// they happened (step by step; within a step, in the order the bipeds were added).
#[derive(Message, Debug, Clone, Copy, PartialEq)]
pub struct Footstep {
    /// The biped.
    pub entity: Entity,
    /// Which foot.
    pub foot: Side,
    /// Touchdown or lift-off.
    pub kind: FootstepKind,
    /// Where the foot is, world, m.
    pub position_m: Vec3,
    /// What it stands on (the terrain, or a bridge plank).
    pub support: SupportBody,
    /// The ground piece under the foot (its index in the list given to
    /// [`FootworkWorld::set_ground`](crate::FootworkWorld::set_ground)), `None` for the
    /// default flat ground or the void.
    pub ground_piece: Option<usize>,
    /// The plugin's step at which it happened (counted from the plugin's start).
    pub step: u64,
}

/// Something the plugin could not do for a biped: its parameters, a command, a push or its
/// rig was refused, or its stepping diverged and stopped. Nothing panics; the biped keeps
/// its last good state.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct BipedFault {
    /// The entity (it may no longer exist when the message is read).
    pub entity: Entity,
    /// What went wrong.
    pub error: FootworkError,
}

/// Everything the plugin reports as an error.
#[derive(Debug, Clone, PartialEq)]
pub enum FootworkError {
    /// footwork refused a value or stopped (parameters, commands, pushes, divergence).
    Embed(EmbedError),
    /// The ground description was refused.
    Ground(GroundError),
    /// The rig could not be bound (its bones not found, not humanoid, ...).
    Rig(String),
    /// A message named an entity that is not a biped (or whose character does not exist
    /// yet or was refused).
    NotABiped,
}

impl fmt::Display for FootworkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FootworkError::Embed(e) => write!(f, "{e}"),
            FootworkError::Ground(e) => write!(f, "{e}"),
            FootworkError::Rig(e) => write!(f, "rig: {e}"),
            FootworkError::NotABiped => write!(f, "the entity is not a biped with a character"),
        }
    }
}

impl std::error::Error for FootworkError {}

impl From<EmbedError> for FootworkError {
    fn from(e: EmbedError) -> Self {
        FootworkError::Embed(e)
    }
}

impl From<GroundError> for FootworkError {
    fn from(e: GroundError) -> Self {
        FootworkError::Ground(e)
    }
}
