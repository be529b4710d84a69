//! The components a game puts on an entity to make it a biped and command it, and the ones
//! the plugin writes back for systems to read.

use bevy::math::{Vec2, Vec3};
use bevy::prelude::{Component, Transform};
use footwork_embed::glam::{DVec2, DVec3};
use footwork_embed::{
    CharacterFrame, CharacterInit, CharacterParams, Command, Controller, FootContact, Gait,
    GaitPhase, JointTransform, DEFAULT_GOAL_RADIUS_M,
};

use crate::FootworkError;

/// Makes an entity a footwork biped: its parameters and where it starts. The character is
/// added at the next step of the plugin's schedule (or, with a [`BipedRig`](crate::BipedRig),
/// once the rig's bones are found); despawning the entity or removing this component
/// removes it. Changing `params` later replaces the character's parameters (its state
/// kept); changing `init` has no effect once it exists. A knocked-down biped gets up
/// (`params.get_up`, on by default for a game's bipeds as for every footwork host:
/// [`HOST_GET_UP`](footwork_embed::params::HOST_GET_UP)).
#[derive(Component, Debug, Clone, PartialEq)]
#[require(Transform, BipedCommand)]
pub struct Biped {
    /// The character's parameters (mass, leg, feet, gains; see footwork-core).
    pub params: CharacterParams,
    /// Where and how it starts (ground point under the CoM, heading, velocity).
    pub init: CharacterInit,
}

impl Default for Biped {
    /// The default character (1 m legs) at the origin, getting up after a fall.
    fn default() -> Self {
        Self {
            params: CharacterParams {
                get_up: footwork_embed::params::HOST_GET_UP,
                ..CharacterParams::default()
            },
            init: CharacterInit::default(),
        }
    }
}

impl Biped {
    /// A biped of leg rest length `leg_rest_length_m` (the other parameters scaled to it, as
    /// footwork's scenario files do) standing at ground point (`x`, `z`) facing `heading_rad`.
    pub fn at(position_xz_m: Vec2, heading_rad: f32, leg_rest_length_m: f32) -> Self {
        Self {
            params: CharacterParams {
                get_up: footwork_embed::params::HOST_GET_UP,
                ..CharacterParams::for_leg_length(f64::from(leg_rest_length_m))
            },
            init: CharacterInit {
                position_xz: DVec2::new(f64::from(position_xz_m.x), f64::from(position_xz_m.y)),
                heading_rad: f64::from(heading_rad),
                ..CharacterInit::default()
            },
        }
    }
}

/// What a biped is told to do. Changing it (inserting a new value) gives the character the
/// command from the next step; a command footwork refuses (a NaN velocity, an empty path)
/// is reported as a [`BipedFault`](crate::BipedFault) message and leaves the old one.
#[derive(Component, Debug, Clone, PartialEq, Default)]
pub enum BipedCommand {
    /// Stand balanced, stepping only to recover.
    #[default]
    Stand,
    /// Walk (or run, when fast) at this horizontal velocity, m/s, world (x, z).
    Walk {
        /// Velocity along world x and z, m/s.
        velocity_xz_mps: Vec2,
    },
    /// Walk through these ground points (world x, z; the height is the surface's) at
    /// `speed_mps`, and stand within [`DEFAULT_GOAL_RADIUS_M`] of the last.
    FollowPath {
        /// The waypoints, world (x, z), m.
        waypoints_xz_m: Vec<Vec2>,
        /// Speed along the path, m/s.
        speed_mps: f32,
    },
    /// Turn on the spot to this heading (0 = +Z, pi/2 = +X) and stand.
    Face {
        /// The heading, rad.
        heading_rad: f32,
    },
}

impl BipedCommand {
    /// The core's command; `surface` gives the ground height at a path's waypoints.
    pub(crate) fn to_core(&self, surface: impl Fn(f64, f64) -> f64) -> Command {
        match self {
            BipedCommand::Stand => Command::Stand,
            BipedCommand::Walk { velocity_xz_mps } => Command::Velocity {
                velocity_mps: DVec3::new(
                    f64::from(velocity_xz_mps.x),
                    0.0,
                    f64::from(velocity_xz_mps.y),
                ),
            },
            BipedCommand::FollowPath {
                waypoints_xz_m,
                speed_mps,
            } => Command::Path {
                waypoints: waypoints_xz_m
                    .iter()
                    .map(|p| {
                        let (x, z) = (f64::from(p.x), f64::from(p.y));
                        // A non-finite point is refused by the core's waypoint check.
                        let y = if x.is_finite() && z.is_finite() {
                            surface(x, z)
                        } else {
                            0.0
                        };
                        DVec3::new(x, y, z)
                    })
                    .collect(),
                speed_mps: f64::from(*speed_mps),
                goal_radius_m: DEFAULT_GOAL_RADIUS_M,
            },
            BipedCommand::Face { heading_rad } => Command::Face {
                heading_rad: f64::from(*heading_rad),
            },
        }
    }
}

/// What a biped is doing, written after every step of the plugin's schedule: the gait, the
/// support phase, whether it has fallen, and the whole frame footwork reports.
#[derive(Component, Debug, Clone, PartialEq)]
pub struct BipedState {
    /// Standing, walking or running.
    pub gait: Gait,
    /// Double support, a step of one foot, or flight.
    pub phase: GaitPhase,
    /// It has fallen at least once (the first fall's time is `frame.fall_time_s`; with
    /// `get_up` it may be up again: `controller` says where it is now).
    pub fallen: bool,
    /// The gait controller's state: walking, running, falling (its kind), lying (how) or
    /// getting up (its stage); its progress through a fall or get-up stage is
    /// `frame.controller.phase`.
    pub controller: Controller,
    /// The world stopped for good (a character's state diverged, and footwork-embed stops
    /// the whole simulation then; see the [`BipedFault`](crate::BipedFault) message sent to
    /// every biped).
    pub stopped: bool,
    /// Steps of footwork taken by this character since it was added.
    pub step_index: u64,
    /// Everything footwork reports of the character after its last step (its `time_s` is
    /// the world's clock, which started with the plugin; its `governed` says why the
    /// character goes slower than its command asks: `limited_by`, with the speed asked of
    /// the gait and the limit).
    pub frame: CharacterFrame,
}

impl BipedState {
    pub(crate) fn new(frame: CharacterFrame, step_index: u64, stopped: bool) -> Self {
        Self {
            gait: frame.gait,
            phase: frame.phase,
            fallen: frame.fall_time_s.is_some(),
            controller: frame.controller.state,
            stopped,
            step_index,
            frame,
        }
    }

    /// The CoM position, world, m.
    pub fn com_position_m(&self) -> Vec3 {
        crate::convert::vec3(self.frame.com_pos_world)
    }

    /// The CoM velocity, world, m/s.
    pub fn com_velocity_mps(&self) -> Vec3 {
        crate::convert::vec3(self.frame.com_vel_world)
    }

    /// Whether the foot (0 left, 1 right) is on the ground.
    pub fn foot_down(&self, foot: usize) -> bool {
        self.frame
            .feet
            .get(foot)
            .is_some_and(|f| f.contact == FootContact::Stance)
    }
}

/// The biped's full-body pose on footwork's humanoid skeleton (its joint names are
/// `footwork_embed::Skeleton::humanoid`'s), world space, interpolated between fixed steps
/// for this frame: what a mannequin is drawn from when the biped has no rig.
#[derive(Component, Debug, Clone, PartialEq, Default)]
pub struct BipedPose {
    /// Each joint's world transform (f64, metres).
    pub joints: Vec<JointTransform>,
    /// How far this pose is from the step before the last toward the last, in [0, 1]: the
    /// fixed clock's overstep in `FixedUpdate` (the drawing lags the simulation by up to a
    /// step, so that it never extrapolates), 1 in any other schedule.
    pub overstep_fraction: f64,
}

/// A biped whose character could not be made, or was stopped: the reason. Inserted by the
/// plugin; the entity gets no character until the [`Biped`] is changed.
#[derive(Component, Debug, Clone, PartialEq)]
pub struct BipedRejected(pub FootworkError);
