//! One character: its plain-data state and its step. The step is the list of stages below,
//! in this order, each a function in a file of its own; a stage hands what it produces to
//! the later ones as a value (or through the step output to the world), and the state holds
//! only what the next step starts from.
//!
//! 1. `follow_supports` (supports.rs): stance feet ride on the body under them (planks).
//! 2. `command` (command.rs): the command (velocity, path, heading) becomes this step's
//!    desired velocity and heading, turn-rate limited, with the speed's integral action;
//!    `update_step_timing` (gait.rs) then works out the step timing it asks for (Alexander's
//!    step, its double support on level ground).
//! 3. `external_loads` (loads.rs): gravity, pushes, pulls, random pushes, the rope, gathered
//!    into one accumulator with gravity in it once; `apply_external_loads` (integrate.rs,
//!    the integrator's velocity half) applies the pushes and, for rigid legs, the step's
//!    forces before the leg solve.
//! 4. `update_gait` (gait.rs): the gait label, touchdown of the swing foot, the double
//!    support and its push-off, lift-off, the decision to step. It asks the gait controller
//!    (controller.rs) first: the gait label's rule (`choose_gait`), then
//!    `update_running_gait`, which, while the controller is [`Controller::Running`] (or
//!    starting a run), hands the step to the stance-flight cycle of running.rs instead: the
//!    running stance, lift-off into flight, touchdown. The controller changes only by the
//!    named rules of `Character::transition`; the later stages ask it ([`GaitState`]).
//!    The controller then hands stages 5 and 6 this step's `StanceTargets` (the ankle's
//!    load, the running spring's rate target or gains), which they apply.
//! 5. `apply_stance_controls` (stance.rs): the bounded ankle (centre of pressure) force, its
//!    heel-to-toe roll while walking, and the upright torque.
//! 6. `solve_legs` (legs.rs): rigid impulse legs (Eq 2-5) solved together, with the Coulomb
//!    cone and slipping (Eq 3-4), the walking load cap shared by the pair (the knees yield
//!    above it); spring-damper legs (Eq 1) are forces of the body's state,
//!    applied by the next stage at each sub-step. A running stance leg follows the virtual
//!    spring of running.rs (its rate as Eq 2's target, or its spring's gains). The solve
//!    returns the body's velocity change; it writes no velocity and moves no foot.
//! 7. `apply_leg_impulses` (integrate.rs): the rigid legs' impulses into the velocity;
//!    `record_leg_outcomes` (leg_records.rs) keeps their books apart from the solve (each
//!    foot's impulse, the peak leg force, the slips counted) and slides a slipping foot by
//!    the one slip law of both leg models (`slide_slipping_foot`); `integrate_body`
//!    (integrate.rs): the body's position and orientation over the step (sub-stepped with the
//!    step's forces and the spring legs' for spring-damper legs, whose slipping feet slide by
//!    the same law at each sub-step).
//! 8. `move_foot` (swing.rs), left then right: the swing foot's path toward the foothold
//!    that `planner::plan_foothold` re-plans every step (Eq 7, Eq 8), a cubic Hermite segment
//!    from the foot's position and velocity (swing_path.rs), beside the reference arc the
//!    gait's landing rule reads; feet in flight follow the body. It returns what the plan asks of the next step (the stance knee's yield, the
//!    speed the footholds allow), which the step writes into the state. A running swing
//!    foot is planned and moved by `move_running_foot` (running.rs, Raibert's neutral point).
//! 9. `detect_contacts_and_falls` (falls.rs): lift-off, landing, falls.
//!
//! A character that has fallen (the controller [`Controller::Falling`], then
//! [`Controller::Lying`] and, with `get_up` on, [`Controller::GettingUp`]) runs none of
//! these: its step is `step_down` (fall/: the topple, the rest on the ground, the get-up),
//! until the get-up hands it back to the walking stages standing.
//!
//! The other files: `controller.rs` (the gait controller's state, [`Controller`], the
//! [`GaitState`] the stages ask, and its transitions), `state.rs` (the public plain data), `context.rs` (what a step
//! reads and hands back), `shared.rs` (hips, leg geometry, support polygon, capture point:
//! what several stages read), `init.rs` (a character's first state).
//!
//! Frames: world, +Y up; the body frame has +X to the character's left, +Y up, +Z forward.

mod cache;
mod command;
mod command_governor;
mod context;
mod controller;
mod fall;
mod falls;
mod gait;
mod init;
mod integrate;
mod leg_records;
mod legs;
mod loads;
mod model;
mod running;
mod shared;
mod stance;
mod state;
mod supports;
mod swing;
mod swing_path;

use glam::DVec3;

use crate::disturb::{Pull, Push, RandomPushState, RandomPushes, Rope};
use crate::params::CharacterParams;

pub use command::Command;
pub use command_governor::{
    FREE_CHANGE_FROUDE, MAX_DECELERATION_G, MAX_RUNNING_ACCELERATION_G, MAX_WALKING_ACCELERATION_G,
};
pub(crate) use context::{StepContext, StepOutput, LOAD_FILTER_TIME_CONSTANT_S};
pub use controller::{Controller, GaitState, RunPhase, WalkSupport};
pub use fall::{
    FallKind, FallMotion, FallSegment, GetUpStage, LyingPose, BODY_POINTS, BODY_POINT_RADII,
};
pub use state::{
    CharacterInit, CharacterState, CommandLimit, Foot, FootContact, FootstepEvent, FootstepKind,
    Gait, GaitPhase, GovernedCommand, GyroLag, RunCycle, RunExtension, Side, SupportBody,
    SwingClearance,
};

use cache::StepCache;
use model::CharacterModel;
use shared::hip_world;
use supports::Supports;

/// A character: constant parameters, its command and disturbances, and its state.
#[derive(Debug, Clone)]
pub struct Character {
    /// Constant parameters.
    pub params: CharacterParams,
    /// Current command.
    pub command: Command,
    /// State.
    pub state: CharacterState,
    pub(crate) pushes: Vec<Push>,
    pub(crate) pulls: Vec<Pull>,
    pub(crate) random_pushes: Option<RandomPushState>,
    pub(crate) rope: Option<Rope>,
    /// What the step derives from the parameters, compiled with them.
    model: CharacterModel,
    /// The step's workspace, derived from the state (rebuilt by `clear_caches` at no cost
    /// to the results).
    cache: StepCache,
}

impl Character {
    /// Lateral offset of the hips from the CoM in the body frame, m.
    #[inline]
    pub fn hip_half_width_m(&self) -> f64 {
        self.model.hip_half_width_m
    }

    /// Replaces the parameters and recompiles the model derived from them under gravity `g`
    /// (m/s^2; the state is kept; the world validates the parameters first).
    pub(crate) fn set_params(&mut self, params: CharacterParams, g: f64) {
        self.model = CharacterModel::compile(&params, g);
        self.params = params;
    }

    /// Rebuilds the step's caches from the state. The results of every later step are the
    /// same, bit for bit, as without the call.
    pub(crate) fn clear_caches(&mut self) {
        self.cache = StepCache::of(&self.state);
    }

    /// World position of a hip, m.
    pub fn hip_pos_world(&self, side: Side) -> DVec3 {
        hip_world(&self.state.body, self.hip_half_width_m(), side)
    }

    /// The rope tying the character to a box, if any (hosts draw it from the CoM to the
    /// box's centre, `pos + Y * half_extents_m.y`, where the rope acts).
    pub fn rope(&self) -> Option<&Rope> {
        self.rope.as_ref()
    }

    /// Whether the character has fallen in this run (it may have got up since: see
    /// [`Controller::is_down`] of `state.controller`).
    pub fn fallen(&self) -> bool {
        self.state.fall_time_s.is_some()
    }

    pub(crate) fn add_random_pushes(&mut self, p: RandomPushes) {
        self.random_pushes = Some(RandomPushState::new(p));
    }

    /// The per-step update: the stages of the module docs, in order.
    pub(crate) fn step(&mut self, ctx: &StepContext, out: &mut StepOutput) {
        out.clear();
        if self.state.controller.is_down() {
            self.step_down(ctx, out);
            out.diverged = !self.state_is_sane();
            return;
        }
        // The frame the last step ended with, unless the state was changed since.
        if !self.cache.body_frame.is_frame_of(&self.state.body) {
            self.cache.body_frame = self.state.body.frame();
        }
        // The angular velocity the step starts from (its gyroscopic term drives the
        // rotation's midpoint in `integrate_body`).
        let ang_vel_start = self.state.body.ang_vel;
        let mut supports = Supports::new();
        self.follow_supports(ctx, &mut supports);
        let (v_cmd, heading_target) = self.command(ctx);
        self.update_step_timing(ctx);
        let external = self.external_loads(ctx, out);
        self.apply_external_loads(ctx, &external);
        let push_off_n_s = self.update_gait(ctx, v_cmd, heading_target, &mut supports, out);
        // The feet on the ground do not change from here to the leg solve.
        let stance = self.stance_sides();
        // What the controller asks of the stance legs this step (stages 5 and 6 apply it).
        let targets = self.stance_targets();
        let ankle = self.apply_stance_controls(
            ctx,
            stance,
            targets,
            v_cmd,
            heading_target,
            &mut supports,
            out,
        );
        let loads = legs::FootLoads {
            ankle_n_s: ankle,
            push_off_n_s,
        };
        let legs = self.solve_legs(ctx, stance, loads, targets, v_cmd, &mut supports, out);
        self.apply_leg_impulses(&legs);
        self.record_leg_outcomes(ctx, &legs, &supports);
        self.integrate_body(ctx, &legs, &external, ang_vel_start, &mut supports, out);
        // The feet, each side as its own straight-line code. What a swing's plan asks of the
        // next step is written here: the stance knee yields so the swing leg reaches a lower
        // foothold (read by the legs), and the footholds cap the speed the gait may push for
        // (read by the command).
        // The hips where the body now is, worked out once for both feet (they move no body).
        let hips = [self.hip(Side::Left), self.hip(Side::Right)];
        let left = self.move_foot(ctx, Side::Left, v_cmd, hips);
        self.carry_to_next_step(left);
        let right = self.move_foot(ctx, Side::Right, v_cmd, hips);
        self.carry_to_next_step(right);
        self.detect_contacts_and_falls(ctx, out);
        // Checked here, while the state is in cache, rather than in a second pass.
        out.diverged = !self.state_is_sane();
    }

    /// Writes what a swing's plan asks of the next step into the state.
    #[inline(always)]
    fn carry_to_next_step(&mut self, demand: Option<swing::SwingDemand>) {
        if let Some(d) = demand {
            self.state.feet[d.stance.index()].leg_target_length_m = d.stance_leg_target_length_m;
            self.state.speed_limit_mps = d.speed_limit_mps;
        }
    }

    /// Whether every number of the body and the feet positions is finite and the body moves
    /// slower than 200 m/s. A sum of finite numbers of a simulation's size is finite and a
    /// NaN or an infinity makes the sum non-finite, so one sum replaces a test per number.
    pub(crate) fn state_is_sane(&self) -> bool {
        let b = &self.state.body;
        let [l, r] = &self.state.feet;
        let q = b.orientation;
        let sum = (b.pos + b.vel + b.ang_vel + l.pos_world + r.pos_world).element_sum()
            + (q.x + q.y + q.z + q.w);
        sum.is_finite() && b.vel.length_squared() <= 200.0 * 200.0
    }
}
