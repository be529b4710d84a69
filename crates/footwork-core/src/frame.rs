//! What a host reads of a character each step: plain data, copied out of the state.

use glam::{DQuat, DVec3};

use crate::character::{
    Character, Controller, FootContact, Gait, GaitPhase, GovernedCommand, Side, SupportBody,
};

/// One foot as a host sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootFrame {
    /// Contact point, world, m.
    pub pos_world: DVec3,
    /// Hip (leg attachment) position, world, m.
    pub hip_pos_world: DVec3,
    /// Stance, swing or flight.
    pub contact: FootContact,
    /// Sliding in stance.
    pub slipping: bool,
    /// The body it stands on.
    pub support: SupportBody,
    /// Upward unit normal of the surface under the foot, world.
    pub surface_normal: DVec3,
    /// Toe heading, rad.
    pub yaw_rad: f64,
    /// Hip-to-foot distance, m.
    pub leg_length_m: f64,
    /// Impulse through the foot in the last step, N s, world.
    pub impulse_n_s: DVec3,
}

/// The gait controller's state as a host sees it: which state (walking, running, falling
/// with its kind, lying with its pose, getting up with its stage), its progress, and the
/// hands' and knees' contacts while down.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerFrame {
    /// The state.
    pub state: Controller,
    /// Progress through a fall's, lying's or get-up stage's state, 0 to 1
    /// (`FallMotion::phase`; 0 while walking or running).
    pub phase: f64,
    /// The hands' ground contact points while down, world, m (left, right); meaningful
    /// while `state.is_down()`.
    pub hands_world: [DVec3; 2],
    /// The knees' ground contact points while down, world, m (left, right).
    pub knees_world: [DVec3; 2],
    /// Whether each hand bears weight (then it stays where it was put).
    pub hands_loaded: [bool; 2],
    /// Whether each knee bears weight.
    pub knees_loaded: [bool; 2],
}

/// A character as a host sees it after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CharacterFrame {
    /// Simulation time, s.
    pub time_s: f64,
    /// CoM position, world, m.
    pub com_pos_world: DVec3,
    /// CoM velocity, world, m/s.
    pub com_vel_world: DVec3,
    /// Body orientation, body to world.
    pub orientation: DQuat,
    /// Angular velocity, world, rad/s.
    pub ang_vel_world: DVec3,
    /// Left, right.
    pub feet: [FootFrame; 2],
    /// Support phase.
    pub phase: GaitPhase,
    /// The gait: standing, walking or running.
    pub gait: Gait,
    /// Steering heading, rad.
    pub heading_rad: f64,
    /// Leg rest length, m.
    pub leg_rest_length_m: f64,
    /// Touchdowns so far.
    pub steps: u32,
    /// Slips so far.
    pub slips: u32,
    /// Fall time, s, once fallen (the first fall's, after a get-up too).
    pub fall_time_s: Option<f64>,
    /// The gait controller's state and, while down, its progress and the hands and knees.
    pub controller: ControllerFrame,
    /// What the command governor made of the command this step: the speed the gait was
    /// asked for, the fastest it allows now and, when that is below the command, why
    /// (`CommandLimit::name()`: `leg_speed`, `footholds`, `stairs`, `slope`, `turn`,
    /// `acceleration`, `deceleration`). How a host tells its player why the character goes
    /// slower than asked.
    pub governed: GovernedCommand,
}

impl CharacterFrame {
    pub(crate) fn of(c: &Character, time_s: f64) -> Self {
        let s = &c.state;
        let foot = |side: Side| {
            let f = &s.feet[side.index()];
            FootFrame {
                pos_world: f.pos_world,
                hip_pos_world: c.hip_pos_world(side),
                contact: f.contact,
                slipping: f.slipping,
                support: f.support,
                surface_normal: f.surface_normal,
                yaw_rad: f.yaw_rad,
                leg_length_m: f.leg_length_m,
                impulse_n_s: f.impulse_n_s,
            }
        };
        Self {
            time_s,
            com_pos_world: s.body.pos,
            com_vel_world: s.body.vel,
            orientation: s.body.orientation,
            ang_vel_world: s.body.ang_vel,
            feet: [foot(Side::Left), foot(Side::Right)],
            phase: s.phase,
            gait: s.gait,
            heading_rad: s.heading_rad,
            leg_rest_length_m: c.params.leg_rest_length_m,
            steps: s.steps,
            slips: s.slips,
            fall_time_s: s.fall_time_s,
            controller: ControllerFrame {
                state: s.controller,
                phase: if s.controller.is_down() {
                    s.fall.phase
                } else {
                    0.0
                },
                hands_world: s.fall.hands_world,
                knees_world: s.fall.knees_world,
                hands_loaded: s.fall.hands_loaded,
                knees_loaded: s.fall.knees_loaded,
            },
            governed: s.governed,
        }
    }
}
