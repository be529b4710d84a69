//! # footwork-core
//!
//! Real-time, physics-based stepping for biped characters after Kenwright, "Controlled 3D
//! Biped Stepping Animations using the Inverted Pendulum and Impulse Constraints". A
//! character is an inverted pendulum whose legs are kept rigid by contact impulses (or held
//! by spring-dampers); a step planner decides where and when each foot lands.
//!
//! The core does no I/O, rendering or argument parsing and is deterministic: the same inputs
//! give bit-identical states on every platform and thread count (see `docs/model.md`).
//!
//! ```
//! use footwork_core::{World, WorldParams, CharacterParams, CharacterInit, Command};
//! use glam::DVec3;
//! let mut world = World::new(WorldParams::default()).unwrap();
//! let id = world.add_character(CharacterParams::default(), CharacterInit::default()).unwrap();
//! world.set_command(id, Command::Velocity { velocity_mps: DVec3::new(0.0, 0.0, 1.0) }).unwrap();
//! world.step_n(300).unwrap();
//! assert!(world.frame(id).unwrap().com_pos_world.z > 1.5);
//! ```
//!
//! Equations of the paper and the functions of the step that implement them (the paper's
//! own forms, where the step's differ, are the oracles of the unit tests):
//! Eq 1 [`leg::spring_damper_leg_force`]; Eq 2 [`solver::inverse_effective_mass_along`] (the
//! denominator K), [`solver::contact_impulse`] (one leg) and [`solver::solve_leg_pair`] with
//! [`solver::solve_two_contact_lcp`] (two legs), capped by [`solver::cap_leg_load`]; Eq 3
//! [`solver::apply_pair_impulse`] (at a point) and [`solver::apply_leg_impulse_to_body`] (along a
//! held leg); Eq 3-4 [`solver::coulomb_grip`] (the Coulomb cone, along
//! Eq 4's tangent); Eq 5 [`leg::leg_length_rate_target`]; Eq 7 [`planner::step_offset_eq7`];
//! Eq 8 [`planner::pull_bias_offset`] with [`planner::pull_bias_beta`]. The step's stages are
//! listed in [`character`].

#![warn(missing_docs)]

pub mod body;
pub mod bridge;
pub mod character;
pub mod digest;
pub mod disturb;
pub mod error;
pub mod frame;
pub mod leg;
pub mod math;
pub mod params;
pub mod planner;
pub mod rng;
pub mod solver;
pub mod support;
mod surface;
pub mod terrain;
pub mod world;

pub use body::RigidBody;
pub use bridge::{Bridge, BridgeParams, Plank};
pub use character::{
    Character, CharacterInit, CharacterState, Command, CommandLimit, Controller, FallKind,
    FallMotion, Foot, FootContact, FootstepEvent, FootstepKind, Gait, GaitPhase, GaitState,
    GetUpStage, GovernedCommand, GyroLag, LyingPose, RunCycle, RunExtension, RunPhase, Side,
    SupportBody, SwingClearance, WalkSupport, FREE_CHANGE_FROUDE, MAX_DECELERATION_G,
    MAX_RUNNING_ACCELERATION_G, MAX_WALKING_ACCELERATION_G,
};
pub use digest::world_digest;
pub use disturb::{DragBox, Pull, Push, RandomPushes, Rope};
pub use error::{ParamError, SimError};
pub use frame::{CharacterFrame, ControllerFrame, FootFrame};
pub use params::{CharacterParams, LegModel, DEFAULT_DT_S, GRAVITY_MPS2};
pub use terrain::{Terrain, TerrainPiece};
pub use world::{World, WorldParams, MAX_DT_S, MIN_DT_S};

pub use glam;
