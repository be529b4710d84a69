//! A character's first state: standing on the surface at its initial position, or dropped.

use glam::DVec3;

use super::cache::StepCache;
use super::command::Command;
use super::controller::Controller;
use super::fall::FallMotion;
use super::model::CharacterModel;
use super::shared::hip_world;
use super::state::{
    CharacterInit, CharacterState, Foot, FootContact, Gait, GaitPhase, GovernedCommand, RunCycle,
    Side, SupportBody,
};
use super::Character;
use crate::body::{quat_from_heading, RigidBody};
use crate::bridge::Bridge;
use crate::params::CharacterParams;
use crate::surface::surface_at;
use crate::terrain::Terrain;

impl Character {
    /// Builds a character standing (or dropped) at `init` on the given world surface.
    pub(crate) fn new(
        params: CharacterParams,
        init: CharacterInit,
        terrain: &Terrain,
        bridge: Option<&Bridge>,
        g: f64,
    ) -> Self {
        let inertia_body = if params.oriented_body {
            params.inertia_body_kgm2()
        } else {
            DVec3::ZERO
        };
        let model = CharacterModel::compile(&params, g);
        let hip_half = model.hip_half_width_m;
        let heading = init.heading_rad;
        let rot = quat_from_heading(heading);
        let leg = params.leg_rest_length_m * init.leg_length_fraction;
        let lateral = rot * DVec3::X;
        let mut feet = [Foot::new(DVec3::ZERO, heading, params.leg_rest_length_m); 2];
        let mut ground_top = f64::NEG_INFINITY;
        for side in Side::BOTH {
            let off = lateral * (side.sign() * 0.5 * params.step_width_m.max(2.0 * hip_half));
            let p = DVec3::new(init.position_xz.x, 0.0, init.position_xz.y) + off;
            let s = surface_at(terrain, bridge, p.x, p.z);
            ground_top = ground_top.max(s.height_m);
            let f = &mut feet[side.index()];
            f.pos_world = DVec3::new(p.x, s.height_m, p.z);
            f.surface_normal = s.normal;
            f.support = s.body;
        }
        // Hips sit level at `leg` above the higher foot.
        let half_width = 0.5 * params.step_width_m.max(2.0 * hip_half);
        let gap = half_width - hip_half;
        let vertical = (leg * leg - gap * gap).max(0.0).sqrt();
        let com = DVec3::new(
            init.position_xz.x,
            ground_top + vertical + init.drop_height_m,
            init.position_xz.y,
        );
        let mut body = RigidBody::new(params.mass_kg, inertia_body, com);
        body.orientation = rot;
        body.vel = init.velocity_mps;
        if params.oriented_body {
            body.ang_vel = init.angular_velocity_rps;
        }
        let airborne = init.drop_height_m > 1e-6;
        for side in Side::BOTH {
            let f = &mut feet[side.index()];
            f.pos_world.y = ground_top.min(f.pos_world.y.max(ground_top));
            if airborne {
                f.pos_world.y += init.drop_height_m;
                f.contact = FootContact::Flight;
                let hip = com + rot * DVec3::new(side.sign() * hip_half, 0.0, 0.0);
                f.flight_offset_body = rot.inverse() * (f.pos_world - hip);
            } else if let SupportBody::Plank(k) = f.support {
                let pb = bridge.expect("plank support implies a bridge").planks[k].body;
                f.anchor_local = pb.orientation.inverse() * (f.pos_world - pb.pos);
            } else {
                f.anchor_local = f.pos_world;
            }
            f.swing_start = f.pos_world;
            f.swing_target = f.pos_world;
        }
        let mut state = CharacterState {
            body,
            feet,
            phase: if airborne {
                GaitPhase::Flight
            } else {
                GaitPhase::Standing
            },
            gait: Gait::Standing,
            heading_rad: heading,
            steps: 0,
            slips: 0,
            fall_time_s: None,
            goal_reached: false,
            path_index: 0,
            peak_leg_force_body_weights: 0.0,
            sustained_force_n: DVec3::ZERO,
            push_impulse_delivered_n_s: DVec3::ZERO,
            pull_impulse_delivered_n_s: DVec3::ZERO,
            shove_mps: 0.0,
            brace_left_s: 0.0,
            desired_velocity_mps: DVec3::ZERO,
            speed_error_integral_m: 0.0,
            speed_limit_mps: params.max_speed_mps,
            governed: GovernedCommand {
                speed_mps: 0.0,
                target_speed_mps: 0.0,
                speed_limit_mps: params.max_speed_mps,
                limited_by: None,
            },
            gyro_lag: None,
            double_support_left_s: 0.0,
            push_off_left_n_s: 0.0,
            controller: Controller::Walking,
            run: RunCycle::default(),
            fall: FallMotion::default(),
        };
        for side in Side::BOTH {
            let hip = hip_world(&state.body, hip_half, side);
            state.feet[side.index()].leg_length_m =
                (hip - state.feet[side.index()].pos_world).length();
        }
        let cache = StepCache::of(&state);
        Self {
            params,
            command: Command::Stand,
            state,
            pushes: Vec::new(),
            pulls: Vec::new(),
            random_pushes: None,
            rope: None,
            model,
            cache,
        }
    }
}
