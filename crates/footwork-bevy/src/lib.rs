//! # footwork-bevy
//!
//! footwork's bipeds in a Bevy app. [`FootworkPlugin`] holds one footwork-embed
//! `Simulation` ([`FootworkWorld`]) with a character per [`Biped`] entity, on one ground
//! (and bridge and boxes, which they share), and steps it in the fixed-timestep schedule (or
//! the schedule it is given) at the world's time step, in the [`FootworkSystems`] sets:
//!
//! - in: [`Biped`] (parameters, start), [`BipedCommand`] (stand, walk at a velocity, follow
//!   a path, face a heading), [`PushBiped`] and [`PullBiped`] messages, the ground
//!   ([`Ground`], through [`FootworkPlugin::with_ground`] or [`FootworkWorld::set_ground`]),
//!   and [`BipedRig`] for a glTF character spawned under the biped;
//! - out: [`BipedState`] (gait, phase, fallen, the whole frame), [`BipedPose`] (footwork's
//!   skeleton, interpolated), the entity's `Transform` and its rig's bone `Transform`s
//!   (interpolated, written before transform propagation), [`Footstep`] and [`BipedFault`]
//!   messages.
//!
//! With the `render` feature, `MannequinPlugin` draws the bipeds that have no rig as
//! footwork's mannequin with gizmos.
//!
//! Nothing panics on bad input: a value footwork refuses is a [`BipedFault`] naming the
//! field, the value and the allowed range, and changes nothing.
//!
//! ```
//! use bevy::prelude::*;
//! use footwork_bevy::prelude::*;
//!
//! let mut app = App::new();
//! app.add_plugins((MinimalPlugins, FootworkPlugin::new(FixedUpdate)));
//! app.insert_resource(bevy::time::TimeUpdateStrategy::ManualDuration(
//!     std::time::Duration::from_millis(10),
//! ));
//! let id = app.world_mut().spawn(Biped::default()).id();
//! for _ in 0..50 {
//!     app.update();
//! }
//! assert!(!app.world().get::<BipedState>(id).unwrap().fallen);
//! ```

#![warn(missing_docs)]

mod components;
mod convert;
mod ground;
#[cfg(feature = "render")]
mod mannequin;
mod messages;
mod plugin;
mod rig;
mod world;

pub use components::{Biped, BipedCommand, BipedPose, BipedRejected, BipedState};
pub use footwork_embed;
pub use footwork_embed::{
    BridgeParams, CharacterFrame, CharacterInit, CharacterParams, CommandLimit, FootstepKind, Gait,
    GaitPhase, GovernedCommand, Side, SupportBody, WorldParams,
};
pub use ground::{
    terrain_of, Ground, GroundError, AXIS_ALIGNED_TOLERANCE_RAD, RESTING_TOLERANCE_M,
};
#[cfg(feature = "render")]
pub use mannequin::{MannequinColor, MannequinPlugin, FALLEN_COLOR, STANDING_COLOR};
pub use messages::{BipedFault, Footstep, FootworkError, PullBiped, PushBiped};
pub use plugin::{FootworkPlugin, FootworkSystems};
pub use rig::BipedRig;
pub use world::{FootworkWorld, PARALLEL_MIN_BIPEDS};

/// The plugin, its components and messages.
pub mod prelude {
    pub use crate::{
        Biped, BipedCommand, BipedFault, BipedPose, BipedRejected, BipedRig, BipedState,
        CommandLimit, Footstep, FootstepKind, FootworkError, FootworkPlugin, FootworkSystems,
        FootworkWorld, Gait, GaitPhase, GovernedCommand, Ground, GroundError, PullBiped, PushBiped,
        Side, SupportBody,
    };
}

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
