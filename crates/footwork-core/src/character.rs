//! One character: its state (plain data) and its step, a sequence of named stages:
//!
//! 1. `follow_supports`: stance feet ride on the body under them (bridge planks).
//! 2. `desired_motion`: the command (velocity, path, heading) gives a velocity and heading.
//! 3. `apply_external_forces`: gravity, pushes, pulls, random pushes, the rope.
//! 4. `update_gait`: touchdown of the swing foot, push-off, lift-off, the decision to step.
//! 5. `apply_stance_controls`: the bounded ankle (centre of pressure) force and upright torque.
//! 6. `solve_legs` (rigid impulse legs, Eq 2-5) or `integrate_spring_legs` (Eq 1), with the
//!    Coulomb cone and slipping (Eq 3-4).
//! 7. `move_feet`: the swing foot's arc toward the re-planned foothold (Eq 7, Eq 8); feet in
//!    flight follow the body's rotation.
//! 8. `detect_contacts_and_falls`: lift-off, landing, falls.
//!
//! Frames: world, +Y up; the body frame has +X to the character's left, +Y up, +Z forward.

use glam::{DQuat, DVec2, DVec3};

use crate::body::{gyroscopic_accel, quat_from_heading, BodyFrame, RigidBody};
use crate::bridge::Bridge;
use crate::disturb::{DragBox, Pull, Push, RandomPushState, RandomPushes, Rope};
use crate::leg::{leg_length_rate_target, spring_damper_gains, spring_damper_leg_force};
use crate::params::{CharacterParams, LegModel};
use crate::planner::{
    pendulum_frequency, pendulum_frequency_squared, pull_bias_offset, steady_gait_offsets,
    step_offset_eq7, MIN_PENDULUM_HEIGHT_M,
};
use crate::solver::{
    coulomb_clamp, coulomb_grip, inverse_effective_mass_along, solve_two_contact_lcp, Grip,
};
use crate::support::{clamp_to_sole, SupportPolygon};
use crate::terrain::{heading_dir_xz, Terrain};

/// Left or right.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// The character's left (+X of the body frame).
    Left = 0,
    /// The character's right (-X of the body frame).
    Right = 1,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// The other side.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// +1 for left, -1 for right (sign along the body's +X).
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// Index 0 (left) or 1 (right).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What a foot is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FootContact {
    /// On a surface, carrying load through its leg.
    Stance,
    /// In the air on its way to a planned foothold (kinematic arc).
    Swing,
    /// In the air with the whole body ballistic; the foot keeps its pose in the body frame.
    Flight,
}

/// The body a foot stands on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SupportBody {
    /// The static terrain.
    Ground,
    /// Plank `i` of the bridge.
    Plank(usize),
}

/// One foot's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foot {
    /// Contact point of the foot, world frame, m.
    pub pos_world: DVec3,
    /// Stance, swing or flight.
    pub contact: FootContact,
    /// True while the stance foot slides (outside the friction cone).
    pub slipping: bool,
    /// What it stands on (meaningful in stance).
    pub support: SupportBody,
    /// Contact point in the support body's frame (stance on a plank), m.
    pub anchor_local: DVec3,
    /// Upward unit normal of the surface under the foot, world frame.
    pub surface_normal: DVec3,
    /// Heading of the foot (toe direction about +Y), rad.
    pub yaw_rad: f64,
    /// Unit toe direction in (x, z), kept with `yaw_rad` (saves the trigonometry per step).
    pub toe_dir_xz: DVec2,
    /// Hip-to-foot distance, m.
    pub leg_length_m: f64,
    /// Length the stance leg is driven toward (rest, or less to yield down a step), m.
    pub leg_target_length_m: f64,
    /// Impulse the ground delivered through this foot in the last step, N s, world.
    pub impulse_n_s: DVec3,
    /// Where the swing started, world, m.
    pub swing_start: DVec3,
    /// The planned foothold, world, m (re-planned every frame of the swing).
    pub swing_target: DVec3,
    /// Time since lift-off, s.
    pub swing_time_s: f64,
    /// Planned duration of this swing, s (shortened when the terrain holds the foothold
    /// short, so quick steps keep up with the body).
    pub swing_duration_s: f64,
    /// Highest surface between lift-off and the foothold `clearance_for_target`, m.
    pub clearance_top_m: f64,
    /// The foothold `clearance_top_m` was sampled for, world, m.
    pub clearance_for_target: DVec3,
    /// Foot position relative to its hip in the body frame, kept during flight, m.
    pub flight_offset_body: DVec3,
    /// Total distance slid while slipping, m.
    pub slip_distance_m: f64,
}

/// The fields of a stance foot the contact solver reads (a small copy instead of the
/// whole [`Foot`]).
#[derive(Clone, Copy)]
struct FootContactView {
    contact: FootContact,
    pos_world: DVec3,
    surface_normal: DVec3,
    support: SupportBody,
    leg_target_length_m: f64,
}

impl Foot {
    fn contact_view(&self) -> FootContactView {
        FootContactView {
            contact: self.contact,
            pos_world: self.pos_world,
            surface_normal: self.surface_normal,
            support: self.support,
            leg_target_length_m: self.leg_target_length_m,
        }
    }

    fn new(pos_world: DVec3, yaw_rad: f64, leg_rest_length_m: f64) -> Self {
        Self {
            pos_world,
            contact: FootContact::Stance,
            slipping: false,
            support: SupportBody::Ground,
            anchor_local: pos_world,
            surface_normal: DVec3::Y,
            yaw_rad,
            toe_dir_xz: heading_dir_xz(yaw_rad),
            leg_length_m: leg_rest_length_m,
            leg_target_length_m: leg_rest_length_m,
            impulse_n_s: DVec3::ZERO,
            swing_start: pos_world,
            swing_target: pos_world,
            swing_time_s: 0.0,
            swing_duration_s: 0.45,
            clearance_top_m: pos_world.y,
            clearance_for_target: DVec3::splat(f64::INFINITY),
            flight_offset_body: DVec3::new(0.0, -leg_rest_length_m, 0.0),
            slip_distance_m: 0.0,
        }
    }
}

/// The support phase of the gait.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GaitPhase {
    /// Both feet down, balancing in place (double support).
    Standing,
    /// One foot down, the other swinging (single support).
    Stepping {
        /// The swinging foot.
        swing: Side,
    },
    /// No foot down: ballistic.
    Flight,
}

/// What the character is asked to do.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Stand balanced; step only to recover.
    Stand,
    /// Walk at a horizontal velocity (m/s, world); heading follows it.
    Velocity {
        /// Desired horizontal velocity, m/s.
        velocity_mps: DVec3,
    },
    /// Follow waypoints (x, z used) at `speed_mps`, stop within `goal_radius_m` of the last,
    /// and stand.
    Path {
        /// Waypoints, world, m.
        waypoints: Vec<DVec3>,
        /// Cruise speed, m/s.
        speed_mps: f64,
        /// Distance to the last waypoint at which the goal counts as reached, m.
        goal_radius_m: f64,
    },
    /// Turn on the spot to `heading_rad` and stand.
    Face {
        /// Target heading, rad (0 = +Z).
        heading_rad: f64,
    },
}

/// A footstep event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootstepEvent {
    /// Simulation time of the event, s.
    pub time_s: f64,
    /// Index of the character in its world.
    pub character: usize,
    /// Which foot.
    pub foot: Side,
    /// Touchdown or lift-off.
    pub kind: FootstepKind,
    /// Foot position, world, m.
    pub pos_world: DVec3,
    /// The body under the foot.
    pub support: SupportBody,
}

/// Kinds of footstep event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FootstepKind {
    /// The foot lands and takes load.
    Touchdown,
    /// The foot leaves its support.
    LiftOff,
}

/// Initial conditions of a character.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CharacterInit {
    /// Ground point (x, z) under the CoM at start; y is found from the terrain, m.
    pub position_xz: DVec2,
    /// Initial heading, rad (0 = +Z).
    pub heading_rad: f64,
    /// Leg length at start as a fraction of rest (below 1: bent knees), in [0.6, 1].
    pub leg_length_fraction: f64,
    /// Height of the feet above the ground at start, m (above 0: thrown, in flight).
    pub drop_height_m: f64,
    /// Initial CoM velocity, world, m/s.
    pub velocity_mps: DVec3,
    /// Initial angular velocity, world, rad/s (oriented body).
    pub angular_velocity_rps: DVec3,
}

impl Default for CharacterInit {
    fn default() -> Self {
        Self {
            position_xz: DVec2::ZERO,
            heading_rad: 0.0,
            leg_length_fraction: 1.0,
            drop_height_m: 0.0,
            velocity_mps: DVec3::ZERO,
            angular_velocity_rps: DVec3::ZERO,
        }
    }
}

/// The character's state: plain data a host can read, copy, hash or roll back.
#[derive(Debug, Clone, PartialEq)]
pub struct CharacterState {
    /// The body (CoM, velocity, orientation, angular velocity).
    pub body: RigidBody,
    /// Left and right foot.
    pub feet: [Foot; 2],
    /// Support phase.
    pub phase: GaitPhase,
    /// Heading the character is steering to, rad.
    pub heading_rad: f64,
    /// Touchdowns so far.
    pub steps: u32,
    /// Times a stance foot started slipping.
    pub slips: u32,
    /// Time of the fall, s, once fallen.
    pub fall_time_s: Option<f64>,
    /// Whether the path's goal was reached.
    pub goal_reached: bool,
    /// Next waypoint index of a path command.
    pub path_index: usize,
    /// Largest leg force so far, in body weights.
    pub peak_leg_force_body_weights: f64,
    /// Low-passed sustained external force (pulls, rope) the planner compensates, N.
    pub sustained_force_n: DVec3,
    /// Total impulse delivered by pushes so far, N s.
    pub push_impulse_delivered_n_s: DVec3,
    /// Total impulse of the rope and pulls so far, N s.
    pub pull_impulse_delivered_n_s: DVec3,
    /// Desired velocity of the last step, m/s.
    pub desired_velocity_mps: DVec3,
    /// Integral of the speed error along the command, m (the planner's integral action).
    pub speed_error_integral_m: f64,
    /// Speed the terrain allows with the footholds it leaves, m/s.
    pub speed_limit_mps: f64,
}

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
    /// `cos(params.fall_tilt_rad)`, kept with the parameters.
    pub(crate) fall_tilt_cos: f64,
    /// The body's rotation and world inertia at its current orientation, refreshed at the
    /// start of each step and when the orientation is integrated (valid only inside a step).
    pub(crate) body_frame: BodyFrame,
    /// The midpoint rotation's gyroscopic term (rad/s^2, world) that the last step's
    /// integration left for the angular velocity `gyro_for_ang_vel` (rad/s, world) it ended
    /// with; used when the next step starts from that velocity (NaN: none yet).
    pub(crate) gyro_accel: DVec3,
    /// See [`Self::gyro_accel`].
    pub(crate) gyro_for_ang_vel: DVec3,
    /// The trigonometry of the last heading used (recomputed only when the heading moves).
    pub(crate) heading_memo: HeadingFrame,
    /// The last velocity command's speed and heading, worked out when the command changes.
    pub(crate) command_memo: CommandMemo,
}

/// A velocity command with its clamped velocity, speed and heading.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CommandMemo {
    /// The command as given, m/s.
    pub velocity_mps: DVec3,
    /// The speed limit it was clamped with, m/s.
    pub max_speed_mps: f64,
    /// Horizontal and clamped to the speed limit, m/s.
    pub clamped_mps: DVec3,
    /// Its length, m/s.
    pub speed_mps: f64,
    /// Its heading (rad), when it is fast enough to have one.
    pub heading_rad: Option<f64>,
}

/// The directions of one heading (rad about +Y from +Z), computed once per heading value.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HeadingFrame {
    /// The heading, rad.
    pub heading_rad: f64,
    /// Rotation about +Y by the heading.
    pub quat: DQuat,
    /// Forward direction (x, z) of the heading.
    pub dir_xz: DVec2,
    /// The heading's left (+X at heading 0), world.
    pub left: DVec3,
}

impl HeadingFrame {
    fn of(heading_rad: f64) -> Self {
        let quat = quat_from_heading(heading_rad);
        Self {
            heading_rad,
            quat,
            dir_xz: heading_dir_xz(heading_rad),
            left: quat * DVec3::X,
        }
    }
}

/// `yaw q^-1` for a rotation `yaw` about +Y alone (its x and z are zero, as
/// [`quat_from_heading`] makes them) and a unit quaternion `q`: the Hamilton product with
/// the products of those zeros left out, which are exact zeros in the full product, so the
/// result is the full product's (but for the sign of an exactly zero component).
#[inline]
fn yaw_times_inverse(yaw: DQuat, q: DQuat) -> DQuat {
    debug_assert!(yaw.x == 0.0 && yaw.z == 0.0, "not a yaw rotation: {yaw}");
    let (ty, tw) = (yaw.y, yaw.w);
    DQuat::from_xyzw(
        -(tw * q.x + ty * q.z),
        ty * q.w - tw * q.y,
        ty * q.x - tw * q.z,
        tw * q.w + ty * q.y,
    )
}

/// Read-only view of the world a character steps in.
pub(crate) struct StepContext<'a> {
    pub dt_s: f64,
    pub g: f64,
    /// `1 / g`, s^2/m.
    pub inv_g: f64,
    /// Weight of this step's load in its low-pass of time constant
    /// [`LOAD_FILTER_TIME_CONSTANT_S`]: `dt / (tau + dt)`.
    pub load_filter_alpha: f64,
    pub time_s: f64,
    /// The height of the whole surface when it is one level plane (flat terrain and no
    /// bridge), m: then every surface query of the step is this number.
    pub level_ground_m: Option<f64>,
    pub terrain: &'a Terrain,
    pub bridge: Option<&'a Bridge>,
    pub boxes: &'a [DragBox],
}

/// What a character's step hands back to the world: impulses on shared bodies and events.
/// Fixed-size so the step allocates nothing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepOutput {
    /// (plank, linear impulse N s, world point, angular impulse N m s).
    pub plank_impulses: [(usize, DVec3, DVec3, DVec3); 8],
    pub plank_impulse_count: usize,
    /// The first `event_count` are this step's events (the rest is stale).
    pub events: [FootstepEvent; 4],
    pub event_count: usize,
    /// Force of the rope on its box, N.
    pub box_force: Option<(usize, DVec3)>,
    /// The character's state left this step non-finite or absurdly fast (see
    /// [`Character::state_is_sane`]).
    pub diverged: bool,
}

impl Default for StepOutput {
    fn default() -> Self {
        let unused = FootstepEvent {
            time_s: 0.0,
            character: 0,
            foot: Side::Left,
            kind: FootstepKind::Touchdown,
            pos_world: DVec3::ZERO,
            support: SupportBody::Ground,
        };
        Self {
            plank_impulses: [(0, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO); 8],
            plank_impulse_count: 0,
            events: [unused; 4],
            event_count: 0,
            box_force: None,
            diverged: false,
        }
    }
}

impl StepOutput {
    /// Empties the output for the next step (counts only: the arrays are overwritten).
    pub fn clear(&mut self) {
        self.plank_impulse_count = 0;
        self.event_count = 0;
        self.box_force = None;
        self.diverged = false;
    }

    /// This step's footstep events.
    pub fn events(&self) -> &[FootstepEvent] {
        &self.events[..self.event_count]
    }

    /// Records a footstep event of `foot` (on `side`) at this step's time.
    fn push_footstep(&mut self, ctx: &StepContext, side: Side, kind: FootstepKind, foot: &Foot) {
        self.push_event(FootstepEvent {
            time_s: ctx.time_s,
            // The world fills in the character's index when it collects the events.
            character: 0,
            foot: side,
            kind,
            pos_world: foot.pos_world,
            support: foot.support,
        });
    }

    fn push_event(&mut self, e: FootstepEvent) {
        if self.event_count < self.events.len() {
            self.events[self.event_count] = e;
            self.event_count += 1;
        }
    }
}

/// A sampled surface point.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SurfacePoint {
    pub height_m: f64,
    pub normal: DVec3,
    pub body: SupportBody,
}

/// The surface height (m) at world (x, z) inside a step: `ctx.level_ground_m` on level
/// ground, else [`surface_at`]'s.
#[inline]
fn surface_height_in(ctx: &StepContext, x: f64, z: f64) -> f64 {
    match ctx.level_ground_m {
        Some(h) => h,
        None => surface_at(ctx.terrain, ctx.bridge, x, z).height_m,
    }
}

/// Highest surface under world (x, z): a bridge plank if one covers it, else the terrain.
pub(crate) fn surface_at(
    terrain: &Terrain,
    bridge: Option<&Bridge>,
    x: f64,
    z: f64,
) -> SurfacePoint {
    let (h, n) = terrain.sample(x, z);
    let mut best = SurfacePoint {
        height_m: h,
        normal: n,
        body: SupportBody::Ground,
    };
    if let Some(b) = bridge {
        if let Some(k) = b.plank_at(x, z) {
            let (hp, np) = b.top_surface(k, x, z);
            if hp > best.height_m {
                best = SurfacePoint {
                    height_m: hp,
                    normal: np,
                    body: SupportBody::Plank(k),
                };
            }
        }
    }
    best
}

/// The ground as a support: static.
static STATIC_SUPPORT: RigidBody = RigidBody::STATIC;

/// Local copies of the (at most two) bodies the feet stand on, with the ground static.
/// A slot holds a body once its plank is fetched (empty slots cost no copying per step).
struct Supports {
    ids: [Option<usize>; 2],
    bodies: [Option<RigidBody>; 2],
}

impl Supports {
    fn new() -> Self {
        Self {
            ids: [None; 2],
            bodies: [None, None],
        }
    }

    /// The slot of `support`, fetching the plank from the bridge on first use (as the
    /// contact solver must see it: see [`Bridge::contact_body`]).
    fn slot(&mut self, support: SupportBody, ctx: &StepContext) -> Option<usize> {
        let SupportBody::Plank(k) = support else {
            return None;
        };
        if let Some(i) = self.ids.iter().position(|id| *id == Some(k)) {
            return Some(i);
        }
        let i = self.ids.iter().position(|id| id.is_none())?;
        self.ids[i] = Some(k);
        self.bodies[i] = Some(
            ctx.bridge
                .map_or(RigidBody::STATIC, |b| b.contact_body(k, ctx.dt_s, ctx.g)),
        );
        Some(i)
    }

    /// The body in `slot`, or the static ground.
    fn body(&self, slot: Option<usize>) -> &RigidBody {
        slot.and_then(|i| self.bodies[i].as_ref())
            .unwrap_or(&STATIC_SUPPORT)
    }

    /// The body in slot `i` (a slot from [`Self::slot`]), to apply an impulse to.
    fn body_mut(&mut self, i: usize) -> &mut RigidBody {
        self.bodies[i].get_or_insert(RigidBody::STATIC)
    }
}

fn horizontal(v: DVec3) -> DVec3 {
    DVec3::new(v.x, 0.0, v.z)
}

fn xz(v: DVec3) -> DVec2 {
    DVec2::new(v.x, v.z)
}

/// The angle `a` (rad) wrapped into [-pi, pi].
fn wrap_angle(a: f64) -> f64 {
    use core::f64::consts::PI;
    if (-PI..=PI).contains(&a) {
        return a;
    }
    let two_pi = 2.0 * PI;
    let mut a = a % two_pi;
    if a > PI {
        a -= two_pi;
    } else if a < -PI {
        a += two_pi;
    }
    a
}

fn heading_of(v: DVec3) -> f64 {
    libm::atan2(v.x, v.z)
}

/// The commanded horizontal velocity of this step with its speed and direction, computed
/// once (the stages all need them; square roots are the step's slowest arithmetic).
#[derive(Clone, Copy)]
struct Desired {
    /// Velocity, m/s, world, horizontal.
    vel: DVec3,
    /// Its length, m/s.
    speed: f64,
    /// Its direction (unit), or zero when the speed is zero.
    dir: DVec3,
}

/// Leg geometry of one foot at this instant.
#[derive(Clone, Copy)]
struct LegGeometry {
    /// The hip, world, m.
    hip: DVec3,
    /// Foot to hip, world, m.
    d: DVec3,
    /// Unit leg axis `d / |d|` (foot to hip).
    n: DVec3,
    /// `|d|`, m.
    length: f64,
    /// `1 / |d|`, 1/m.
    inv_length: f64,
    /// `1 / |d|^2`, 1/m^2.
    inv_length_sq: f64,
}

/// One stance leg's constraint for the solve (see `Character::leg_constraint`).
#[derive(Clone, Copy)]
struct LegConstraint {
    geo: LegGeometry,
    /// The support body's slot (`None`: the static ground).
    slot: Option<usize>,
    /// Relative normal velocity along the leg, m/s.
    v: f64,
    /// Target normal velocity (Eq 5 bias, restitution), m/s.
    target: f64,
    /// Whether the leg is short enough to carry load.
    active: bool,
    /// Eq 2's denominator `K` of this leg alone (1/kg): the body's and its support's.
    k: f64,
    /// The body's angular velocity change per unit impulse along the leg at the hip,
    /// `I^-1 (r x n)`, rad/s per N s (world).
    body_ang_per_impulse: DVec3,
}

impl Character {
    /// Builds a character standing (or dropped) at `init` on the given world surface.
    pub(crate) fn new(
        params: CharacterParams,
        init: CharacterInit,
        terrain: &Terrain,
        bridge: Option<&Bridge>,
    ) -> Self {
        let inertia_body = if params.oriented_body {
            params.inertia_body_kgm2()
        } else {
            DVec3::ZERO
        };
        let hip_half = if params.oriented_body {
            params.hip_half_width_m
        } else {
            0.0
        };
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
            desired_velocity_mps: DVec3::ZERO,
            speed_error_integral_m: 0.0,
            speed_limit_mps: params.max_speed_mps,
        };
        for side in Side::BOTH {
            let hip = hip_world(&state.body, hip_half, side);
            state.feet[side.index()].leg_length_m =
                (hip - state.feet[side.index()].pos_world).length();
        }
        let fall_tilt_cos = libm::cos(params.fall_tilt_rad);
        Self {
            params,
            command: Command::Stand,
            state,
            pushes: Vec::new(),
            pulls: Vec::new(),
            random_pushes: None,
            rope: None,
            fall_tilt_cos,
            body_frame: BodyFrame::new(DQuat::IDENTITY, DVec3::ZERO),
            gyro_accel: DVec3::ZERO,
            gyro_for_ang_vel: DVec3::NAN,
            heading_memo: HeadingFrame::of(heading),
            command_memo: CommandMemo {
                velocity_mps: DVec3::NAN,
                max_speed_mps: f64::NAN,
                clamped_mps: DVec3::ZERO,
                speed_mps: 0.0,
                heading_rad: None,
            },
        }
    }

    /// Lateral offset of the hips from the CoM in the body frame, m.
    pub fn hip_half_width_m(&self) -> f64 {
        if self.params.oriented_body {
            self.params.hip_half_width_m
        } else {
            0.0
        }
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

    /// Whether the character has fallen.
    pub fn fallen(&self) -> bool {
        self.state.fall_time_s.is_some()
    }

    pub(crate) fn add_random_pushes(&mut self, p: RandomPushes) {
        self.random_pushes = Some(RandomPushState::new(p));
    }

    /// The per-step update. See the module docs for the stages.
    pub(crate) fn step(&mut self, ctx: &StepContext, out: &mut StepOutput) {
        out.clear();
        if self.fallen() {
            self.step_fallen(ctx);
            out.diverged = !self.state_is_sane();
            return;
        }
        // The frame the last step ended with, unless the state was changed since.
        if !self.body_frame.is_frame_of(&self.state.body) {
            self.body_frame = self.state.body.frame();
            // The gyroscopic term left by the last step is of another orientation.
            self.gyro_for_ang_vel = DVec3::NAN;
        }
        // The angular velocity the step starts from (its gyroscopic term drives the
        // rotation's midpoint below).
        let ang_vel_start = self.state.body.ang_vel;
        let mut supports = Supports::new();
        self.follow_supports(ctx, &mut supports);
        let (v_cmd, speed_cmd, heading_target) = self.desired_motion();
        let (v_cmd, heading_target) = self.limit_turn_rate(ctx, v_cmd, speed_cmd, heading_target);
        self.state.desired_velocity_mps = v_cmd.vel;
        let v_cmd = self.speed_with_integral_action(ctx, v_cmd);
        self.apply_external_forces(ctx, out);
        self.update_gait(ctx, v_cmd, heading_target, &mut supports, out);
        // The feet on the ground do not change from here to the leg solve.
        let stance = self.stance_sides();
        let ankle =
            self.apply_stance_controls(ctx, stance, v_cmd, heading_target, &mut supports, out);
        match self.params.leg_model {
            LegModel::Impulse {
                restitution,
                knee_bias_rate_per_s,
            } => {
                self.solve_legs(
                    ctx,
                    stance,
                    restitution,
                    knee_bias_rate_per_s,
                    ankle,
                    &mut supports,
                    out,
                );
                // The gyroscopic term at the step's start: the last step left it, unless
                // the state was changed since.
                let gyro = if self.gyro_for_ang_vel == ang_vel_start {
                    self.gyro_accel
                } else {
                    let l_start = self.body_frame.apply_inertia(ang_vel_start);
                    gyroscopic_accel(&self.body_frame, ang_vel_start, l_start)
                };
                let b = &mut self.state.body;
                b.pos += b.vel * ctx.dt_s;
                self.gyro_accel = b.integrate_rotation_lagged(ctx.dt_s, &mut self.body_frame, gyro);
                self.gyro_for_ang_vel = b.ang_vel;
            }
            LegModel::SpringDamper {
                frequency_hz,
                damping_ratio,
            } => {
                // The ankle's share is already in the body's velocity; the spring feet test
                // the cone with the leg force alone.
                self.integrate_spring_legs(ctx, frequency_hz, damping_ratio, &mut supports, out);
            }
        }
        self.move_feet(ctx, v_cmd);
        self.detect_contacts_and_falls(ctx, out);
        // Checked here, while the state is in cache, rather than in a second pass.
        out.diverged = !self.state_is_sane();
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

    /// Stage 1: a stance foot on a plank keeps its contact point fixed in the plank's frame.
    fn follow_supports(&mut self, ctx: &StepContext, supports: &mut Supports) {
        for f in &mut self.state.feet {
            if f.contact != FootContact::Stance {
                continue;
            }
            if let SupportBody::Plank(_) = f.support {
                let slot = supports.slot(f.support, ctx);
                let pb = supports.body(slot);
                f.pos_world = pb.pos + pb.orientation * f.anchor_local;
                f.surface_normal = pb.orientation * DVec3::Y;
            }
        }
    }

    /// Stage 2: the commanded horizontal velocity (m/s) and heading (rad).
    fn desired_motion(&mut self) -> (DVec3, f64, f64) {
        let s = &mut self.state;
        let com = horizontal(s.body.pos);
        let max_speed = self.params.max_speed_mps;
        match &self.command {
            Command::Stand => (DVec3::ZERO, 0.0, s.heading_rad),
            Command::Face { heading_rad } => (DVec3::ZERO, 0.0, *heading_rad),
            Command::Velocity { velocity_mps } => {
                // Speed and heading of a command are worked out once per command.
                let memo = &mut self.command_memo;
                if memo.velocity_mps != *velocity_mps || memo.max_speed_mps != max_speed {
                    let mut v = horizontal(*velocity_mps);
                    if v.length_squared() > max_speed * max_speed {
                        v = v.normalize() * max_speed;
                    }
                    let speed = v.length();
                    *memo = CommandMemo {
                        velocity_mps: *velocity_mps,
                        max_speed_mps: max_speed,
                        clamped_mps: v,
                        speed_mps: speed,
                        heading_rad: (speed > 0.05).then(|| heading_of(v)),
                    };
                }
                let heading = memo.heading_rad.unwrap_or(s.heading_rad);
                (memo.clamped_mps, memo.speed_mps, heading)
            }
            Command::Path {
                waypoints,
                speed_mps,
                goal_radius_m,
            } => {
                if waypoints.is_empty() || s.goal_reached {
                    return (DVec3::ZERO, 0.0, s.heading_rad);
                }
                let last = waypoints.len() - 1;
                while s.path_index < last
                    && (horizontal(waypoints[s.path_index]) - com).length_squared() < 0.5 * 0.5
                {
                    s.path_index += 1;
                }
                let to = horizontal(waypoints[s.path_index]) - com;
                let dist = to.length();
                if s.path_index == last && dist < *goal_radius_m {
                    s.goal_reached = true;
                    return (DVec3::ZERO, 0.0, s.heading_rad);
                }
                let mut speed = speed_mps.min(max_speed);
                if s.path_index == last {
                    // Slow down on the approach so the last step lands near the goal.
                    speed = speed.min(0.8 * dist);
                }
                // On the waypoint itself the direction shrinks to nothing.
                let scale = dist / dist.max(1e-9);
                (to * (speed / dist.max(1e-9)), speed * scale, heading_of(to))
            }
        }
    }

    /// Turns the steering heading toward the commanded one at most at the turn rate, and
    /// points the commanded velocity along it: a path's corner becomes an arc of steps.
    fn limit_turn_rate(
        &mut self,
        ctx: &StepContext,
        v_cmd: DVec3,
        speed: f64,
        heading_target: f64,
    ) -> (Desired, f64) {
        let current = self.state.heading_rad;
        let max_turn = self.params.turn_rate_rps * ctx.dt_s;
        let turn = wrap_angle(heading_target - current).clamp(-max_turn, max_turn);
        let heading = wrap_angle(current + turn);
        let dir = self.remember_heading(heading).dir_xz;
        if speed < 1e-9 {
            let still = Desired {
                vel: v_cmd,
                speed,
                dir: DVec3::ZERO,
            };
            return (still, heading);
        }
        // Slow down in proportion to how far the heading still has to turn.
        let left_to_turn = wrap_angle(heading_target - heading).abs();
        let speed = speed * (1.0 - left_to_turn * core::f64::consts::FRAC_1_PI).max(0.0);
        let dir = DVec3::new(dir.x, 0.0, dir.y);
        let desired = Desired {
            vel: dir * speed,
            speed,
            dir: if speed > 0.0 { dir } else { DVec3::ZERO },
        };
        (desired, heading)
    }

    /// The commanded velocity corrected by the integral of the speed error along it, so the
    /// mean speed converges to the command whatever the losses of the gait (gain 0.5 /s,
    /// correction bounded to 0.3 m/s). Reset when the command stops.
    fn speed_with_integral_action(&mut self, ctx: &StepContext, v_cmd: Desired) -> Desired {
        let gain_per_s = SPEED_INTEGRAL_GAIN_PER_S;
        const MAX_CORRECTION_MPS: f64 = 0.3;
        let s = &mut self.state;
        // On and near stairs, at most one tread per swing: the gait cannot climb faster than
        // it finds treads (a faster command made it outrun its feet and fall).
        let com = s.body.pos;
        let stairs_limit = match ctx.level_ground_m {
            Some(_) => f64::INFINITY,
            None => ctx
                .terrain
                .stairs_run_near(com.x, com.z, STAIRS_SLOW_DOWN_MARGIN_M)
                .map_or(f64::INFINITY, |run| run / self.params.swing_duration_s),
        };
        let speed = v_cmd.speed.min(s.speed_limit_mps).min(stairs_limit);
        if speed < 0.05 || s.phase == GaitPhase::Flight {
            s.speed_error_integral_m = 0.0;
            return v_cmd;
        }
        let c = v_cmd.dir;
        let error = speed - horizontal(s.body.vel).dot(c);
        let limit = MAX_CORRECTION_MPS / gain_per_s;
        s.speed_error_integral_m =
            (s.speed_error_integral_m + error * ctx.dt_s).clamp(-limit, limit);
        let corrected = (speed + gain_per_s * s.speed_error_integral_m).max(0.0);
        Desired {
            vel: c * corrected,
            speed: corrected,
            dir: if corrected > 0.0 { c } else { DVec3::ZERO },
        }
    }

    /// Stage 3: gravity and the external forces of this step, as impulses.
    fn apply_external_forces(&mut self, ctx: &StepContext, out: &mut StepOutput) {
        let (t0, t1) = (ctx.time_s, ctx.time_s + ctx.dt_s);
        let s = &mut self.state;
        let m = self.params.mass_kg;
        s.body.vel.y -= ctx.g * ctx.dt_s;
        // Pushes at a point on the body.
        for p in &self.pushes {
            let j = p.impulse_in(t0, t1);
            if j != DVec3::ZERO {
                let at = s.body.pos + s.body.orientation * p.point_body_m;
                s.body.apply_impulse_at(j, at);
                s.push_impulse_delivered_n_s += j;
            }
        }
        if let Some(rp) = &mut self.random_pushes {
            if let Some(f) = rp.force_in(t1) {
                let j = f * ctx.dt_s;
                s.body.vel += j / m;
                s.push_impulse_delivered_n_s += j;
            }
        }
        // Sustained loads: pulls and the rope.
        let mut sustained = DVec3::ZERO;
        for p in &self.pulls {
            let j = p.impulse_in(t0, t1);
            sustained += j / ctx.dt_s;
        }
        if let Some(rope) = &self.rope {
            if let Some(b) = ctx.boxes.get(rope.box_id) {
                // At the box's centre (its `pos` is the bottom centre): the rope pulls the
                // box through its centre of mass, so the sliding box takes no moment.
                let attach = b.pos + DVec3::Y * b.half_extents_m.y;
                let f = rope.force_on_character(s.body.pos, s.body.vel, attach, b.vel);
                sustained += f;
                out.box_force = Some((rope.box_id, -f));
            }
        }
        if sustained != DVec3::ZERO {
            s.body.vel += sustained * (ctx.dt_s * s.body.inv_mass);
            s.pull_impulse_delivered_n_s += sustained * ctx.dt_s;
        }
        // First-order low-pass (time constant 0.3 s) of the sustained load for Eq 8.
        s.sustained_force_n += (sustained - s.sustained_force_n) * ctx.load_filter_alpha;
    }

    /// The directions of `heading_rad`, from the memo when it holds that heading.
    fn heading_frame(&self, heading_rad: f64) -> HeadingFrame {
        if self.heading_memo.heading_rad.to_bits() == heading_rad.to_bits() {
            self.heading_memo
        } else {
            HeadingFrame::of(heading_rad)
        }
    }

    /// [`Self::heading_frame`], keeping the result in the memo.
    fn remember_heading(&mut self, heading_rad: f64) -> HeadingFrame {
        if self.heading_memo.heading_rad.to_bits() != heading_rad.to_bits() {
            self.heading_memo = HeadingFrame::of(heading_rad);
        }
        self.heading_memo
    }

    /// A hip's world position inside a step: the body's +X axis from the step's
    /// [`BodyFrame`] (valid from the start of the step on).
    fn hip(&self, side: Side) -> DVec3 {
        hip_at(
            self.state.body.pos,
            self.body_frame.rotation.x_axis,
            self.hip_half_width_m(),
            side,
        )
    }

    fn stance_sides(&self) -> ([Side; 2], usize) {
        let mut sides = [Side::Left; 2];
        let mut n = 0;
        for side in Side::BOTH {
            if self.state.feet[side.index()].contact == FootContact::Stance {
                sides[n] = side;
                n += 1;
            }
        }
        (sides, n)
    }

    /// Support polygon of the stance feet.
    fn support_polygon(&self) -> SupportPolygon {
        let (sides, n) = self.stance_sides();
        let mut feet = [(DVec2::ZERO, DVec2::Y); 2];
        for i in 0..n {
            let f = &self.state.feet[sides[i].index()];
            feet[i] = (xz(f.pos_world), f.toe_dir_xz);
        }
        SupportPolygon::from_feet(
            &feet[..n],
            self.params.foot_length_m,
            self.params.foot_width_m,
        )
    }

    /// CoM height above the mean stance foot height, m.
    fn height_above_support(&self) -> f64 {
        let (sides, n) = self.stance_sides();
        self.height_above_feet(&sides[..n])
    }

    /// [`Self::height_above_support`] over the stance feet `sides` (already found).
    #[inline(always)]
    fn height_above_feet(&self, sides: &[Side]) -> f64 {
        let n = sides.len();
        if n == 0 {
            return self.params.leg_rest_length_m;
        }
        let y = if n == 2 {
            0.5 * (self.state.feet[0].pos_world.y + self.state.feet[1].pos_world.y)
        } else {
            self.state.feet[sides[0].index()].pos_world.y
        };
        (self.state.body.pos.y - y).max(0.1)
    }

    /// Capture point by Eq 7 (s = 0): the CoM ground projection plus d along the velocity.
    fn capture_point(&self, g: f64) -> DVec3 {
        let d = step_offset_eq7(
            xz(self.state.body.vel),
            self.height_above_support(),
            g,
            1.0 / g,
        );
        horizontal(self.state.body.pos) + DVec3::new(d.x, 0.0, d.y)
    }

    /// Stage 4: touchdown, push-off, lift-off, and whether to start a step.
    fn update_gait(
        &mut self,
        ctx: &StepContext,
        v_cmd: Desired,
        heading_target: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) {
        self.state.heading_rad = heading_target;
        match self.state.phase {
            GaitPhase::Flight => {}
            GaitPhase::Stepping { swing } => {
                let f = &self.state.feet[swing.index()];
                let t_nominal = f.swing_duration_s;
                if f.swing_time_s + 1e-9 >= t_nominal {
                    // Land where planned once the leg reaches; after half a swing more, land
                    // as close as the leg reaches.
                    let late = f.swing_time_s + 1e-9 >= 1.5 * t_nominal;
                    if let Some(target) = self.reachable_foothold(ctx, swing, late) {
                        self.touch_down(ctx, swing, target, out);
                        let trailing = swing.other();
                        if self.state.feet[trailing.index()].contact == FootContact::Stance {
                            self.push_off(trailing, swing, v_cmd, supports, ctx, out);
                            if self.needs_step(ctx, v_cmd, heading_target) {
                                self.lift_off(ctx, trailing, out);
                            } else {
                                self.state.phase = GaitPhase::Standing;
                            }
                        } else {
                            self.state.phase = GaitPhase::Stepping { swing: trailing };
                        }
                    }
                }
            }
            GaitPhase::Standing => {
                if self.needs_step(ctx, v_cmd, heading_target) {
                    let side = self.choose_swing_foot(ctx, v_cmd, heading_target);
                    self.lift_off(ctx, side, out);
                }
            }
        }
    }

    /// Whether balance or the command needs a step from the current support.
    fn needs_step(&self, ctx: &StepContext, v_cmd: Desired, heading_target: f64) -> bool {
        if v_cmd.speed > 0.05 {
            return true;
        }
        let poly = self.support_polygon();
        let xi = self.capture_point(ctx.g);
        if poly.signed_distance(xz(xi)) > -self.params.step_trigger_margin_m {
            return true;
        }
        let feet_yaw = 0.5
            * (self.state.feet[0].yaw_rad
                + self.state.feet[0].yaw_rad
                + wrap_angle(self.state.feet[1].yaw_rad - self.state.feet[0].yaw_rad));
        wrap_angle(heading_target - feet_yaw).abs() > 0.2
    }

    /// From double support: the foot on the side the capture point moves to, or the one
    /// behind it, or the one on the side of the turn.
    fn choose_swing_foot(&self, ctx: &StepContext, v_cmd: Desired, heading_target: f64) -> Side {
        let left = self.heading_frame(self.state.heading_rad).left;
        let mid = 0.5 * (self.state.feet[0].pos_world + self.state.feet[1].pos_world);
        let xi = self.capture_point(ctx.g) + v_cmd.vel * 0.2;
        let lateral = (xi - horizontal(mid)).dot(left);
        let turn = wrap_angle(heading_target - self.state.feet[0].yaw_rad);
        if lateral.abs() > 0.03 {
            if lateral > 0.0 {
                Side::Left
            } else {
                Side::Right
            }
        } else if turn.abs() > 0.3 {
            if turn > 0.0 {
                // Positive heading turns toward +X (left).
                Side::Left
            } else {
                Side::Right
            }
        } else {
            // Step with the foot farther from the capture point.
            let d = |s: Side| (horizontal(self.state.feet[s.index()].pos_world) - xi).length();
            if d(Side::Left) >= d(Side::Right) {
                Side::Left
            } else {
                Side::Right
            }
        }
    }

    fn lift_off(&mut self, ctx: &StepContext, side: Side, out: &mut StepOutput) {
        let f = &mut self.state.feet[side.index()];
        f.contact = FootContact::Swing;
        f.slipping = false;
        f.swing_start = f.pos_world;
        f.swing_target = f.pos_world;
        f.swing_time_s = 0.0;
        f.swing_duration_s = self.params.swing_duration_s;
        f.clearance_for_target = DVec3::splat(f64::INFINITY);
        f.impulse_n_s = DVec3::ZERO;
        out.push_footstep(ctx, side, FootstepKind::LiftOff, f);
        self.state.phase = GaitPhase::Stepping { swing: side };
    }

    /// The swing foot's planned foothold (world, on the surface) if a leg of rest length
    /// reaches it from the hip, pulled back toward the hip if it is too far out; `None` to
    /// keep swinging (the ground is still out of reach, e.g. a step down).
    fn reachable_foothold(
        &self,
        ctx: &StepContext,
        side: Side,
        allow_clamp: bool,
    ) -> Option<DVec3> {
        let l = self.params.leg_rest_length_m;
        let hip = self.hip(side) + self.state.body.vel * ctx.dt_s;
        let mut target = self.state.feet[side.index()].swing_target;
        for _ in 0..8 {
            target.y = surface_at(ctx.terrain, ctx.bridge, target.x, target.z).height_m;
            let d = hip - target;
            let drop = d.y;
            if drop <= 0.0 || drop >= l {
                return None;
            }
            if d.length() <= l {
                return Some(target);
            }
            if !allow_clamp {
                return None;
            }
            // Too far: move the target toward the hip's ground point onto the reach circle.
            let reach = (l * l - drop * drop).sqrt();
            let dh = horizontal(target) - horizontal(hip);
            let new_h = horizontal(hip) + dh * (reach * 0.999 / dh.length().max(1e-12));
            target = DVec3::new(new_h.x, target.y, new_h.z);
        }
        None
    }

    fn touch_down(&mut self, ctx: &StepContext, side: Side, target: DVec3, out: &mut StepOutput) {
        let l = self.params.leg_rest_length_m;
        let s = surface_at(ctx.terrain, ctx.bridge, target.x, target.z);
        let yaw = self.state.heading_rad;
        let toe_dir_xz = self.heading_frame(yaw).dir_xz;
        let f = &mut self.state.feet[side.index()];
        f.pos_world = DVec3::new(target.x, s.height_m, target.z);
        f.contact = FootContact::Stance;
        f.slipping = false;
        f.support = s.body;
        f.surface_normal = s.normal;
        f.yaw_rad = yaw;
        f.toe_dir_xz = toe_dir_xz;
        f.leg_target_length_m = l;
        f.swing_time_s = 0.0;
        f.anchor_local = match (s.body, ctx.bridge) {
            (SupportBody::Plank(k), Some(b)) => {
                let pb = b.planks[k].body;
                pb.orientation.inverse() * (f.pos_world - pb.pos)
            }
            _ => f.pos_world,
        };
        self.state.steps += 1;
        out.push_footstep(ctx, side, FootstepKind::Touchdown, f);
    }

    /// Push-off along the trailing leg just before the leading leg takes the load (Kuo
    /// 2002): sized so that, after the leading leg removes the velocity along itself, the
    /// horizontal speed along the command equals the commanded speed.
    fn push_off(
        &mut self,
        trailing: Side,
        leading: Side,
        v_cmd: Desired,
        supports: &mut Supports,
        ctx: &StepContext,
        out: &mut StepOutput,
    ) {
        let speed_cmd = v_cmd.speed;
        if !self.params.push_off_enabled || speed_cmd < 0.05 {
            return;
        }
        let c = v_cmd.dir;
        let m = self.params.mass_kg;
        let lead = self.leg_geometry(leading);
        let trail = self.leg_geometry(trailing);
        // Push in the sagittal plane of the command only, so the push-off does not disturb
        // the sideways balance the foot placement keeps.
        let side_axis = DVec3::Y.cross(c).normalize_or_zero();
        let push_dir = (trail.n - side_axis * trail.n.dot(side_axis)).normalize_or_zero();
        let v = self.state.body.vel;
        // v' = P v + (u/m) P n with P the projection off the leading leg.
        let project = |w: DVec3| w - lead.n * w.dot(lead.n);
        let gain = c.dot(project(push_dir));
        // With the legs nearly together the push would be a jump, not a push-off.
        if gain <= 0.1 {
            return;
        }
        let speed_after_collision = c.dot(project(v));
        let cap = (self.params.max_leg_force_body_weights * m * ctx.g * ctx.dt_s)
            .min(0.5 * m * speed_cmd);
        // Replace the collision loss (keep the speed through the swap), plus a share of the
        // error to the command.
        let speed_before = c.dot(v);
        let speed_target = speed_before + PUSH_OFF_ERROR_SHARE * (speed_cmd - speed_before);
        let u = (m * (speed_target - speed_after_collision) / gain).clamp(0.0, cap);
        if u <= 0.0 {
            return;
        }
        let p = push_dir * u;
        let foot = self.state.feet[trailing.index()];
        // Through the CoM: the hip and ankle torques that go with a push-off keep it from
        // yawing the pelvis (the push-off is the controller's, not a leg constraint).
        self.state.body.vel += p / m;
        let slot = supports.slot(foot.support, ctx);
        if let Some(i) = slot {
            supports.body_mut(i).apply_impulse_at(-p, foot.pos_world);
            record_plank_impulse(out, supports.ids[i], -p, foot.pos_world, DVec3::ZERO);
        }
        self.note_leg_force(u, ctx);
    }

    fn note_leg_force(&mut self, impulse: f64, ctx: &StepContext) {
        // Compared as impulses; the division only for a new peak.
        let weight_impulse = self.params.mass_kg * ctx.g * ctx.dt_s;
        if impulse > self.state.peak_leg_force_body_weights * weight_impulse {
            self.state.peak_leg_force_body_weights = impulse / weight_impulse;
        }
    }

    fn leg_geometry(&self, side: Side) -> LegGeometry {
        let hip = self.hip(side);
        let d = hip - self.state.feet[side.index()].pos_world;
        let d_sq = d.length_squared();
        // The root and the reciprocal of |d|^2 at once; 1/|d| from both.
        let length = d_sq.sqrt();
        let inv_length_sq = 1.0 / d_sq;
        if length > 1e-12 {
            let inv_length = length * inv_length_sq;
            LegGeometry {
                hip,
                d,
                n: d * inv_length,
                length,
                inv_length,
                inv_length_sq,
            }
        } else {
            // A leg of no length (never in a valid state): taken as vertical, of unit scale.
            LegGeometry {
                hip,
                d: DVec3::Y,
                n: DVec3::Y,
                length,
                inv_length: 1.0,
                inv_length_sq: 1.0,
            }
        }
    }

    /// Stage 5: the ankle's horizontal force (centre of pressure inside the support) and
    /// the bounded upright torque, with their reactions on the supports. Returns the ankle
    /// impulse per stance foot for the friction test.
    fn apply_stance_controls(
        &mut self,
        ctx: &StepContext,
        (sides, n): ([Side; 2], usize),
        v_cmd: Desired,
        heading_target: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> [DVec3; 2] {
        match n {
            1 => self.stance_controls_on([sides[0]], ctx, v_cmd, heading_target, supports, out),
            2 => self.stance_controls_on(sides, ctx, v_cmd, heading_target, supports, out),
            _ => [DVec3::ZERO; 2],
        }
    }

    /// [`Self::apply_stance_controls`] on the `N` stance feet `sides` (the count a constant,
    /// so one foot's arithmetic stays in registers).
    #[inline(always)]
    fn stance_controls_on<const N: usize>(
        &mut self,
        sides: [Side; N],
        ctx: &StepContext,
        v_cmd: Desired,
        heading_target: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> [DVec3; 2] {
        let mut ankle = [DVec3::ZERO; 2];
        let n = N;
        let m = self.params.mass_kg;
        let h = self.height_above_feet(&sides);
        let omega_sq = pendulum_frequency_squared(ctx.g, h);
        let x = xz(self.state.body.pos);
        let v = xz(self.state.body.vel);
        let share = if n == 2 { 0.5 } else { 1.0 };
        // Where the legs' own force acts from: the mean contact point.
        let contact = (0..n)
            .map(|i| xz(self.state.feet[sides[i].index()].pos_world))
            .sum::<DVec2>()
            * share;
        let p_des = if n == 2 && v_cmd.speed < 0.05 {
            // Standing: capture-point feedback toward the middle of the feet.
            let omega = omega_sq.sqrt();
            let xi = x + v / omega;
            let k = 4.0;
            contact + (xi - contact) * (1.0 + k / omega)
        } else {
            // Walking: shift the centre of pressure to steer the speed toward the command.
            // Along the command only: the sideways sway of walking is left to the footholds.
            // (1/omega^2 = h/g.)
            let k_v = ANKLE_SPEED_GAIN_PER_S;
            let c = xz(v_cmd.dir);
            contact
                - c * ((xz(v_cmd.vel) - v).dot(c)
                    * (k_v * h.max(MIN_PENDULUM_HEIGHT_M) * ctx.inv_g))
        };
        // The centre of pressure stays inside the support: one sole, or the hull of both.
        let p = if n == 1 {
            let f = &self.state.feet[sides[0].index()];
            let (half_length, half_width) = (
                0.5 * self.params.foot_length_m,
                0.5 * self.params.foot_width_m,
            );
            clamp_to_sole(
                p_des,
                xz(f.pos_world),
                f.toe_dir_xz,
                half_length,
                half_width,
            )
        } else {
            self.support_polygon().clamp(p_des)
        };
        let force = (contact - p) * (m * omega_sq);
        let impulse = DVec3::new(force.x, 0.0, force.y) * ctx.dt_s;
        let dv = (contact - p) * (omega_sq * ctx.dt_s);
        self.state.body.vel += DVec3::new(dv.x, 0.0, dv.y);
        for i in 0..n {
            ankle[sides[i].index()] = impulse * share;
        }
        // Upright torque toward level with the commanded heading, bounded.
        if self.params.oriented_body {
            let b = &self.state.body;
            let target = self.heading_frame(heading_target).quat;
            // Orientation error as 2 sin(angle/2) times the axis: the rotation vector for
            // small errors, monotonic up to half a turn, and no trigonometry.
            let q_err = yaw_times_inverse(target, b.orientation);
            let q_err = if q_err.w < 0.0 { -q_err } else { q_err };
            let err = DVec3::new(q_err.x, q_err.y, q_err.z) * 2.0;
            let accel = err * self.params.upright_stiffness_per_s2
                - b.ang_vel * self.params.upright_damping_per_s;
            let max = self.params.max_upright_torque_nm;
            let frame = &self.body_frame;
            let i_max = frame.inertia_body.max_element();
            // |I a| <= I_max |a|: when that bound is under the cap the torque is not clamped,
            // and its impulse I a dt changes w by a dt exactly (I^-1 I = 1): no inertia
            // products. Otherwise the torque I a is clamped to the cap.
            let unclamped = i_max * i_max * accel.length_squared() <= max * max;
            let l = if unclamped {
                self.state.body.ang_vel += accel * ctx.dt_s;
                None
            } else {
                let mut torque = frame.apply_inertia(accel);
                let torque_sq = torque.length_squared();
                if torque_sq > max * max {
                    torque *= max / torque_sq.sqrt();
                }
                let l = torque * ctx.dt_s;
                self.state.body.apply_angular_impulse_in(l, frame);
                Some(l)
            };
            // The reaction (only a plank feels it), I a dt when it was not clamped.
            let l = || l.unwrap_or_else(|| self.body_frame.apply_inertia(accel) * ctx.dt_s);
            for side in &sides {
                let foot = self.state.feet[side.index()].contact_view();
                if let Some(k) = supports.slot(foot.support, ctx) {
                    let l = l();
                    supports.body_mut(k).apply_angular_impulse(-l / n as f64);
                    record_plank_impulse(
                        out,
                        supports.ids[k],
                        DVec3::ZERO,
                        foot.pos_world,
                        -l / n as f64,
                    );
                }
            }
        }
        // The ankle's reaction on plank supports.
        for i in 0..n {
            let foot = self.state.feet[sides[i].index()].contact_view();
            let a = ankle[sides[i].index()];
            if let Some(k) = supports.slot(foot.support, ctx) {
                supports.body_mut(k).apply_impulse_at(-a, foot.pos_world);
                record_plank_impulse(out, supports.ids[k], -a, foot.pos_world, DVec3::ZERO);
            }
        }
        ankle
    }

    /// Stage 6 (rigid legs): the leg constraints of Eq 2 with restitution and the Eq 5 bias,
    /// solved together (exact two-contact LCP), then the Coulomb cone at each foot (Eq 3-4).
    #[allow(clippy::too_many_arguments)]
    fn solve_legs(
        &mut self,
        ctx: &StepContext,
        (sides, n): ([Side; 2], usize),
        restitution: f64,
        knee_bias_rate_per_s: f64,
        ankle: [DVec3; 2],
        supports: &mut Supports,
        out: &mut StepOutput,
    ) {
        let cap = self.params.max_leg_force_body_weights * self.params.mass_kg * ctx.g * ctx.dt_s;
        if n == 1 {
            // One stance leg (most of walking), in registers rather than the pair's arrays.
            let leg =
                self.leg_constraint(ctx, sides[0], restitution, knee_bias_rate_per_s, supports);
            // Eq 2 for one leg: lambda = (target - v) / K, by the reciprocal of K, which is
            // ready before target - v.
            let inv_k = 1.0 / leg.k;
            let lambda = if leg.active {
                ((leg.target - leg.v) * inv_k).max(0.0)
            } else {
                0.0
            };
            let share = ankle[sides[0].index()];
            // Capped (a comparison: no NaN fix-up of `min` in the chain to the body).
            let lambda = if lambda < cap { lambda } else { cap };
            self.apply_leg_impulse(ctx, sides[0], &leg, lambda, share, supports, out);
            return;
        }
        if n == 0 {
            return;
        }
        let legs = [0, 1].map(|i| {
            self.leg_constraint(ctx, sides[i], restitution, knee_bias_rate_per_s, supports)
        });
        let feet = sides.map(|side| self.state.feet[side.index()].pos_world);
        // Eq 2 denominators, and the coupling of the two legs through the body (and through a
        // plank both stand on).
        let k = [
            [
                legs[0].k,
                self.leg_coupling([&legs[0], &legs[1]], [feet[0], feet[1]], supports),
            ],
            [
                self.leg_coupling([&legs[1], &legs[0]], [feet[1], feet[0]], supports),
                legs[1].k,
            ],
        ];
        let v = legs.map(|l| l.v);
        let target = legs.map(|l| l.target);
        let lambda = match (legs[0].active, legs[1].active) {
            (true, true) => solve_two_contact_lcp(k, v, target),
            (true, false) => [((target[0] - v[0]) / k[0][0]).max(0.0), 0.0],
            (false, true) => [0.0, ((target[1] - v[1]) / k[1][1]).max(0.0)],
            _ => [0.0, 0.0],
        };
        for i in 0..2 {
            let share = ankle[sides[i].index()];
            self.apply_leg_impulse(
                ctx,
                sides[i],
                &legs[i],
                lambda[i].min(cap),
                share,
                supports,
                out,
            );
        }
    }

    /// Eq 2's denominator of one leg (1/kg): the body's, plus the plank's when the foot at
    /// `foot_pos` stands on one (the static ground adds nothing); and the body's angular
    /// velocity change per unit leg impulse, `I^-1 (r x n)` (rad/s per N s, world). Both from
    /// the unnormalized leg `d`, so they do not wait on its normalization.
    #[inline(always)]
    fn leg_denominator(
        &self,
        geo: &LegGeometry,
        slot: Option<usize>,
        foot_pos: DVec3,
        supports: &Supports,
    ) -> (f64, DVec3) {
        let body = &self.state.body;
        let (mut k, body_ang_along_d) = inverse_effective_mass_along(
            body.inv_mass,
            &self.body_frame.inv_inertia_world,
            geo.hip - body.pos,
            geo.d,
            geo.inv_length_sq,
        );
        if slot.is_some() {
            let b2 = supports.body(slot);
            k += inverse_effective_mass_along(
                b2.inv_mass,
                &b2.inv_inertia_world(),
                foot_pos - b2.pos,
                geo.d,
                geo.inv_length_sq,
            )
            .0;
        }
        (k, body_ang_along_d * geo.inv_length)
    }

    /// Eq 2's coupling `K_ij` (1/kg): the normal velocity change of leg `i` per unit impulse
    /// of leg `j`, through the body, and through their plank when both stand on the same one.
    /// `legs` and `feet` are `[i, j]`.
    fn leg_coupling(
        &self,
        [li, lj]: [&LegConstraint; 2],
        [fi, fj]: [DVec3; 2],
        supports: &Supports,
    ) -> f64 {
        let body = &self.state.body;
        let (gi, gj) = (li.geo, lj.geo);
        let (r1i, r1j) = (gi.hip - body.pos, gj.hip - body.pos);
        let inv_i1 = self.body_frame.inv_inertia_world;
        let mut kij =
            gi.n.dot(gj.n * body.inv_mass + (inv_i1 * r1j.cross(gj.n)).cross(r1i));
        if li.slot.is_some() && li.slot == lj.slot {
            let b2 = supports.body(li.slot);
            let inv_i2 = b2.inv_inertia_world();
            kij += gi
                .n
                .dot(gj.n * b2.inv_mass + (inv_i2 * (fj - b2.pos).cross(gj.n)).cross(fi - b2.pos));
        }
        kij
    }

    /// One stance leg's constraint before the solve: its geometry, its support, the
    /// relative normal velocity (m/s, along the leg, positive lengthening) and the target
    /// velocity of Eq 5's bias and restitution.
    #[inline]
    fn leg_constraint(
        &self,
        ctx: &StepContext,
        side: Side,
        restitution: f64,
        knee_bias_rate_per_s: f64,
        supports: &mut Supports,
    ) -> LegConstraint {
        let l_rest = self.params.leg_rest_length_m;
        let body = &self.state.body;
        let geo = self.leg_geometry(side);
        let foot = self.state.feet[side.index()].contact_view();
        let slot = supports.slot(foot.support, ctx);
        // The ground (no slot) does not move.
        let v_support = match slot {
            Some(_) => supports.body(slot).velocity_at(foot.pos_world),
            None => DVec3::ZERO,
        };
        // Along the leg: (v . d) / |d|, which waits on the reciprocal only at the end.
        let v = (body.velocity_at(geo.hip) - v_support).dot(geo.d) * geo.inv_length;
        // Eq 5 bias toward the target length (rest, or shorter to yield down a step).
        let l_target = foot.leg_target_length_m;
        let mut t = leg_length_rate_target(l_target, geo.length, knee_bias_rate_per_s);
        // Restitution acts on impacts only (like Box2D's restitution threshold), so a
        // resting or yielding leg is not pushed back up.
        if restitution > 0.0 && v < -RESTITUTION_THRESHOLD_MPS {
            t = t.max(-restitution * v);
        }
        let (k, body_ang_per_impulse) = self.leg_denominator(&geo, slot, foot.pos_world, supports);
        LegConstraint {
            geo,
            slot,
            v,
            target: t,
            active: geo.length <= l_rest * 1.001,
            k,
            body_ang_per_impulse,
        }
    }

    /// Applies a stance leg's impulse `lam` (N s, along the leg, capped) with the ankle's
    /// share `ankle` (N s, world), clamped to the friction cone (Eq 3-4), to the body and its
    /// support; a clamped foot slides.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn apply_leg_impulse(
        &mut self,
        ctx: &StepContext,
        side: Side,
        leg: &LegConstraint,
        lam: f64,
        ankle: DVec3,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) {
        let (geo, slot) = (leg.geo, leg.slot);
        self.note_leg_force(lam, ctx);
        let foot = self.state.feet[side.index()].contact_view();
        // The whole impulse the ground must give this foot: leg plus ankle share.
        let wanted = geo.n * lam + ankle;
        let (given, grip) = coulomb_grip(
            wanted,
            foot.surface_normal,
            self.params.friction_coefficient,
        );
        let slip = grip == Grip::Slipping;
        // The ground gives the whole impulse asked of it only to a held foot; otherwise (a
        // foot that slides, or one not pressing, which takes back the ankle's share) the
        // body gets what the ground gives.
        let leg_part = if grip != Grip::Held {
            let leg_part = given - ankle;
            self.state
                .body
                .apply_impulse_at_in(leg_part, geo.hip, &self.body_frame);
            leg_part
        } else {
            // Held: the leg's part is n lambda itself, the body's response from the
            // constraint's own terms (v += n lambda / m, w += I^-1 (r x n) lambda).
            let b = &mut self.state.body;
            b.vel += geo.n * (lam * b.inv_mass);
            b.ang_vel += leg.body_ang_per_impulse * lam;
            geo.n * lam
        };
        if let Some(s) = slot {
            supports
                .body_mut(s)
                .apply_impulse_at(-leg_part, foot.pos_world);
            record_plank_impulse(out, supports.ids[s], -leg_part, foot.pos_world, DVec3::ZERO);
        }
        let f = &mut self.state.feet[side.index()];
        f.impulse_n_s = given;
        if slip && !f.slipping {
            self.state.slips += 1;
        }
        f.slipping = slip;
        if slip {
            // The foot slides in the direction the leg pushes it, at the rate that keeps
            // the leg's length rate at its target.
            let p_n = wanted.dot(foot.surface_normal);
            let p_t = wanted - foot.surface_normal * p_n;
            let s_dir = -p_t.normalize_or_zero();
            let b2 = supports.body(slot);
            let rate = (self.state.body.velocity_at(geo.hip) - b2.velocity_at(foot.pos_world))
                .dot(geo.n)
                - leg.target;
            let denom = s_dir.dot(geo.n);
            if rate < 0.0 && denom < -1e-6 {
                let sigma = (rate / denom).min(5.0);
                let delta = s_dir * (sigma * ctx.dt_s);
                let f = &mut self.state.feet[side.index()];
                f.pos_world += delta;
                f.slip_distance_m += delta.length();
            }
        }
    }

    /// Stage 6 (spring-damper legs): Eq 1 integrated with velocity Verlet over sub-steps,
    /// gravity included, the Coulomb cone at each foot.
    fn integrate_spring_legs(
        &mut self,
        ctx: &StepContext,
        frequency_hz: f64,
        damping_ratio: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) {
        const SUBSTEPS: usize = 8;
        let h = ctx.dt_s / SUBSTEPS as f64;
        let (k_s, k_d) = spring_damper_gains(self.params.mass_kg, frequency_hz, damping_ratio);
        // Gravity was applied for the whole step in stage 3; spread it over the sub-steps
        // instead so the scheme stays symplectic.
        self.state.body.vel.y += ctx.g * ctx.dt_s;
        let mut total = [DVec3::ZERO; 2];
        // Velocity Verlet (kick, drift, kick) with the half kicks between two drifts merged
        // into one: the same scheme, one force application fewer per sub-step.
        let forces = self.spring_forces(ctx, k_s, k_d, supports);
        self.kick(ctx, &forces, 0.5 * h, supports, out, &mut total);
        for i in 0..SUBSTEPS {
            let b = &mut self.state.body;
            b.pos += b.vel * h;
            b.integrate_rotation_in(h, &mut self.body_frame);
            let forces = self.spring_forces(ctx, k_s, k_d, supports);
            let kick_s = if i + 1 == SUBSTEPS { 0.5 * h } else { h };
            self.kick(ctx, &forces, kick_s, supports, out, &mut total);
        }
        for side in Side::BOTH {
            self.state.feet[side.index()].impulse_n_s = total[side.index()];
            self.note_leg_force(total[side.index()].length(), ctx);
        }
    }

    /// Eq 1 force per stance foot (N, world, along the leg, on the body), after the cone.
    fn spring_forces(
        &mut self,
        ctx: &StepContext,
        k_s: f64,
        k_d: f64,
        supports: &mut Supports,
    ) -> [(DVec3, bool); 2] {
        let mut f = [(DVec3::ZERO, false); 2];
        let cap = self.params.max_leg_force_body_weights * self.params.mass_kg * ctx.g;
        for side in Side::BOTH {
            let foot = self.state.feet[side.index()].contact_view();
            if foot.contact != FootContact::Stance {
                continue;
            }
            let g = self.leg_geometry(side);
            let slot = supports.slot(foot.support, ctx);
            let b2 = supports.body(slot);
            let v_rel =
                (self.state.body.velocity_at(g.hip) - b2.velocity_at(foot.pos_world)).dot(g.n);
            let mag = spring_damper_leg_force(g.length, foot.leg_target_length_m, v_rel, k_s, k_d)
                .min(cap);
            f[side.index()] = coulomb_clamp(
                g.n * mag,
                foot.surface_normal,
                self.params.friction_coefficient,
            );
        }
        f
    }

    #[allow(clippy::too_many_arguments)]
    fn kick(
        &mut self,
        ctx: &StepContext,
        forces: &[(DVec3, bool); 2],
        h: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
        total: &mut [DVec3; 2],
    ) {
        self.state.body.vel.y -= ctx.g * h;
        for side in Side::BOTH {
            let (force, slip) = forces[side.index()];
            if force == DVec3::ZERO {
                continue;
            }
            let hip = self.hip(side);
            let foot = self.state.feet[side.index()].contact_view();
            let j = force * h;
            self.state
                .body
                .apply_impulse_at_in(j, hip, &self.body_frame);
            total[side.index()] += j;
            if let Some(s) = supports.slot(foot.support, ctx) {
                supports.body_mut(s).apply_impulse_at(-j, foot.pos_world);
                record_plank_impulse(out, supports.ids[s], -j, foot.pos_world, DVec3::ZERO);
            }
            let f = &mut self.state.feet[side.index()];
            if slip && !f.slipping {
                self.state.slips += 1;
            }
            f.slipping = slip;
            if slip {
                // A slipping spring foot slides with the hip's tangential velocity.
                let v_hip = self.state.body.velocity_at(hip);
                let n = f.surface_normal;
                let v_t = v_hip - n * v_hip.dot(n);
                let delta = v_t * h;
                f.pos_world += delta;
                f.slip_distance_m += delta.length();
            }
        }
    }

    /// Stage 7: swing foot toward its re-planned foothold; flight feet follow the body.
    fn move_feet(&mut self, ctx: &StepContext, v_cmd: Desired) {
        // Each side as its own straight-line code (the side a constant in each).
        self.move_foot(ctx, Side::Left, v_cmd);
        self.move_foot(ctx, Side::Right, v_cmd);
    }

    /// [`Self::move_feet`] for one foot.
    #[inline(always)]
    fn move_foot(&mut self, ctx: &StepContext, side: Side, v_cmd: Desired) {
        let hip = self.hip(side);
        let leg_length_m = match self.state.feet[side.index()].contact {
            FootContact::Stance => (hip - self.state.feet[side.index()].pos_world).length(),
            FootContact::Flight => {
                let rot = self.state.body.orientation;
                let f = &mut self.state.feet[side.index()];
                f.pos_world = hip + rot * f.flight_offset_body;
                (hip - f.pos_world).length()
            }
            FootContact::Swing => {
                let plan = self.plan_foothold(ctx, side, v_cmd);
                let (target, limited) = (plan.pos_world, plan.held_short_by_terrain);
                // A foothold held short by the terrain caps the speed the gait may push
                // for, so the body does not outrun its feet (stairs).
                let stance_pos = self.state.feet[side.other().index()].pos_world;
                let quick = QUICK_STEP_FRACTION * self.params.swing_duration_s;
                self.state.speed_limit_mps = if limited {
                    ((horizontal(target) - horizontal(stance_pos)).length() / quick).max(0.2)
                } else {
                    self.params.max_speed_mps
                };
                if limited || plan.urgent {
                    let f = &mut self.state.feet[side.index()];
                    f.swing_duration_s = f.swing_duration_s.min(quick);
                }
                // Going down: the stance knee yields by the drop so the swing leg reaches.
                let stance = &mut self.state.feet[side.other().index()];
                let drop = (stance.pos_world.y - target.y).clamp(0.0, 0.4);
                stance.leg_target_length_m = self.params.leg_rest_length_m - drop;
                let clearance = self.params.swing_clearance_m;
                let f = &mut self.state.feet[side.index()];
                let duration = f.swing_duration_s;
                f.swing_target = target;
                f.swing_time_s += ctx.dt_s;
                let tau = (f.swing_time_s / duration).min(1.0);
                let s = tau * tau * (3.0 - 2.0 * tau);
                let start = f.swing_start;
                let mut p = start + (target - start) * s;
                // Lift over the highest terrain between the footholds (sampled again
                // only when the foothold has moved by more than 2 cm).
                if (target - f.clearance_for_target).length_squared() > 4e-4 {
                    let mut top = start.y.max(target.y);
                    match ctx.level_ground_m {
                        // One plane: every sample would be its height.
                        Some(h) => top = top.max(h),
                        None => {
                            for k in 1..8 {
                                let q = start + (target - start) * (k as f64 / 8.0);
                                let y = surface_at(ctx.terrain, ctx.bridge, q.x, q.z).height_m;
                                top = top.max(y);
                            }
                        }
                    }
                    f.clearance_top_m = top;
                    f.clearance_for_target = target;
                }
                let top = f.clearance_top_m.max(start.y.max(target.y));
                let base = start.y + (target.y - start.y) * s;
                p.y = base + 4.0 * tau * (1.0 - tau) * (top - base.min(top) + clearance);
                let here = surface_height_in(ctx, p.x, p.z);
                if tau < 1.0 {
                    p.y = p.y.max(here + 0.01);
                }
                // A swing foot never hangs farther than the leg reaches.
                let d = p - hip;
                let l = self.params.leg_rest_length_m;
                let d_sq = d.length_squared();
                let length = if d_sq > l * l {
                    p = hip + d * (l / d_sq.sqrt());
                    (hip - p).length()
                } else {
                    // |hip - p| is |d|: the same bits without a second square.
                    d_sq.sqrt()
                };
                f.pos_world = p;
                length
            }
        };
        self.state.feet[side.index()].leg_length_m = leg_length_m;
    }

    /// The foothold for the swing foot (Eq 7, Eq 8, speed and width offsets, clamps).
    #[inline(always)]
    fn plan_foothold(&self, ctx: &StepContext, side: Side, v_cmd: Desired) -> Foothold {
        let p = &self.params;
        let stance_side = side.other();
        let stance = &self.state.feet[stance_side.index()];
        let body = &self.state.body;
        let h = (body.pos.y - stance.pos_world.y).max(0.2);
        let omega = pendulum_frequency(ctx.g, h);
        let swing = &self.state.feet[side.index()];
        let t_rem = (swing.swing_duration_s - swing.swing_time_s).max(0.0);
        // The stance leg pushes along foot -> hip, so its pendulum is the stance hip about
        // the stance foot. Predict it at touchdown.
        // Horizontal quantities as (x, z) pairs.
        let stance_xz = xz(stance.pos_world);
        let stance_hip = self.hip(stance_side);
        let x0 = xz(stance_hip) - stance_xz;
        let v0 = xz(body.vel);
        let (e, inv_e) = crate::math::exp_pair(omega * t_rem);
        let (c, s) = (0.5 * (e + inv_e), 0.5 * (e - inv_e));
        // 1/omega = omega h / g.
        let x_td = x0 * c + v0 * (s * omega * h.max(MIN_PENDULUM_HEIGHT_M) * ctx.inv_g);
        let v_td = x0 * (omega * s) + v0 * c;
        // The swing hip at touchdown keeps its offset from the stance hip (the body is held
        // level by the upright torque).
        let swing_hip = self.hip(side);
        let hip_td = stance_xz + x_td + (xz(swing_hip) - xz(stance_hip));
        // Eq 7 with the height change s of the new foothold (one fixed-point pass).
        let guess = hip_td + step_offset_eq7(v_td, h, ctx.g, ctx.inv_g);
        let s_rise = surface_height_in(ctx, guess.x, guess.y) - stance.pos_world.y;
        // Capture point of the swing leg's pendulum (on level ground the guess already is).
        let xi = if s_rise == 0.0 {
            guess
        } else {
            hip_td + step_offset_eq7(v_td, h - s_rise, ctx.g, ctx.inv_g)
        };
        let heading = self.state.heading_rad;
        let left = xz(self.heading_frame(heading).left);
        let speed_cmd = v_cmd.speed;
        let mut target = if speed_cmd > 0.05 {
            // Walking: short of the capture point by the offsets of a steady gait, so the
            // body moves on past the foot at the commanded speed. The hips already stand
            // apart, so only the remaining width swings the body sideways.
            let fwd = xz(v_cmd.dir);
            let width = (p.step_width_m - 2.0 * self.hip_half_width_m()).max(0.0);
            let (b_f, b_l) = steady_gait_offsets(
                speed_cmd * p.swing_duration_s,
                width,
                p.swing_duration_s,
                omega,
            );
            xi - fwd * b_f + left * (side.sign() * b_l)
        } else {
            // Stopping: land on the capture point, which brings the body to rest over it.
            xi
        };
        // Eq 8: the push/pull bias.
        if p.pull_bias_enabled {
            target += xz(pull_bias_offset(
                self.state.sustained_force_n,
                p.mass_kg * ctx.g,
                p.pull_bias_gain_m,
            ));
        }
        // No crossing over: keep the swing foot on its own side of the stance foot.
        let rel = target - stance_xz;
        let lateral = rel.dot(left) * side.sign();
        let min_gap = 0.5 * p.step_width_m.min(0.2).max(p.foot_width_m + 0.02);
        if lateral < min_gap {
            target += left * (side.sign() * (min_gap - lateral));
        }
        // Urgent: the swing hip's capture point *now* (Eq 7, no prediction) is already near
        // the longest step; then the swing is shortened.
        let xi_now = xz(swing_hip) + step_offset_eq7(v0, h, ctx.g, ctx.inv_g);
        // Or, on open ground, the body moves well off the commanded velocity (a push while
        // walking). On stairs the quick steps follow from the treads instead.
        let far_m = URGENT_STEP_FRACTION * p.max_step_length_m;
        let far = (xi_now - stance_xz).length_squared() > far_m * far_m;
        let off_speed =
            (v0 - xz(v_cmd.vel)).length_squared() > URGENT_SPEED_ERROR_MPS * URGENT_SPEED_ERROR_MPS;
        // Maximum step length from the stance foot.
        let rel = target - stance_xz;
        let rel_sq = rel.length_squared();
        if rel_sq > p.max_step_length_m * p.max_step_length_m {
            target = stance_xz + rel * (p.max_step_length_m / rel_sq.sqrt());
        }
        // A foothold more than a step's height above or below the stance foot is out of
        // reach: take the farthest point toward it that is within reach.
        let max_rise = p.max_step_height_m;
        let from = stance_xz;
        // Level ground: every foothold is at its one height and none is moved to a tread
        // (what the general search below finds there, without the queries).
        if let Some(h) = ctx
            .level_ground_m
            .filter(|h| (h - stance.pos_world.y).abs() <= max_rise)
        {
            return Foothold {
                pos_world: DVec3::new(target.x, h, target.y),
                held_short_by_terrain: false,
                urgent: far || off_speed,
            };
        }
        let height_ok = |q: DVec2| {
            let (sx, sz) = ctx.terrain.snap_foothold(q.x, q.y);
            let y = surface_at(ctx.terrain, ctx.bridge, sx, sz).height_m;
            (y - stance.pos_world.y).abs() <= max_rise
        };
        let mut limited = false;
        if !height_ok(target) {
            limited = true;
            let to = target;
            target = from + (to - from) * 0.05;
            for k in (1..=16).rev() {
                let q = from + (to - from) * (k as f64 / 16.0);
                if height_ok(q) {
                    target = q;
                    break;
                }
            }
        }
        // On stairs, the middle of a tread; a foothold pulled back caps the speed too.
        let (sx, sz) = ctx.terrain.snap_foothold(target.x, target.y);
        let on_stairs = (sx, sz) != (target.x, target.y);
        let snapped = DVec2::new(sx, sz);
        if (snapped - target).dot(target - from) < -0.02 {
            limited = true;
        }
        target = snapped;
        let y = surface_at(ctx.terrain, ctx.bridge, target.x, target.y).height_m;
        Foothold {
            pos_world: DVec3::new(target.x, y, target.y),
            held_short_by_terrain: limited,
            urgent: far || (off_speed && !limited && !on_stairs),
        }
    }

    /// Stage 8: lift-off of over-extended legs, landing of feet in flight, falls.
    fn detect_contacts_and_falls(&mut self, ctx: &StepContext, out: &mut StepOutput) {
        let l = self.params.leg_rest_length_m;
        let rot = self.state.body.orientation;
        // Stance legs pulled past their length leave the ground: with the other leg still
        // carrying the body the foot starts a swing, with no leg carrying it the body flies.
        let over: [bool; 2] = Side::BOTH.map(|side| {
            let f = &self.state.feet[side.index()];
            f.contact == FootContact::Stance && f.leg_length_m > l * 1.01
        });
        for side in Side::BOTH {
            if !over[side.index()] {
                continue;
            }
            let other = self.state.feet[side.other().index()];
            let other_holds = other.contact == FootContact::Stance && !over[side.other().index()];
            if other_holds {
                self.lift_off(ctx, side, out);
                continue;
            }
            let hip = self.hip(side);
            let f = &mut self.state.feet[side.index()];
            f.contact = FootContact::Flight;
            f.slipping = false;
            let d = f.pos_world - hip;
            let d = if d.length() > l {
                d * (l / d.length())
            } else {
                d
            };
            f.flight_offset_body = rot.inverse() * d;
            out.push_footstep(ctx, side, FootstepKind::LiftOff, f);
        }
        let (_, n_stance) = self.stance_sides();
        if n_stance == 0 && self.state.phase != GaitPhase::Flight {
            // Both feet off: the whole body is ballistic; a swinging foot freezes in pose.
            for side in Side::BOTH {
                let hip = self.hip(side);
                let f = &mut self.state.feet[side.index()];
                if f.contact == FootContact::Swing {
                    f.contact = FootContact::Flight;
                    f.flight_offset_body = rot.inverse() * (f.pos_world - hip);
                }
            }
            self.state.phase = GaitPhase::Flight;
        }
        // Landing from flight.
        if self.state.phase == GaitPhase::Flight {
            let mut landed = [false; 2];
            for side in Side::BOTH {
                let f = self.state.feet[side.index()];
                if f.contact != FootContact::Flight {
                    continue;
                }
                let s = surface_at(ctx.terrain, ctx.bridge, f.pos_world.x, f.pos_world.z);
                if f.pos_world.y <= s.height_m {
                    self.touch_down(ctx, side, f.pos_world, out);
                    landed[side.index()] = true;
                }
            }
            match landed {
                [true, true] => self.state.phase = GaitPhase::Standing,
                [true, false] | [false, true] => {
                    let other = if landed[0] { Side::Right } else { Side::Left };
                    let f = &mut self.state.feet[other.index()];
                    f.contact = FootContact::Swing;
                    f.swing_start = f.pos_world;
                    f.swing_time_s = 0.5 * self.params.swing_duration_s;
                    self.state.phase = GaitPhase::Stepping { swing: other };
                }
                _ => {}
            }
        }
        // Falls: CoM too low over the surface, body tilted over, or dropping freely.
        let b = &self.state.body;
        // Height over what carries it: the stance feet, or the surface below in the air.
        let (sides, n) = self.stance_sides();
        let ground = if n > 0 {
            (0..n)
                .map(|i| self.state.feet[sides[i].index()].pos_world.y)
                .fold(f64::NEG_INFINITY, f64::max)
        } else {
            surface_at(ctx.terrain, ctx.bridge, b.pos.x, b.pos.z).height_m
        };
        let up = self.body_frame.rotation.y_axis;
        let too_low = b.pos.y - ground < self.params.fall_height_fraction * l;
        let tilted = self.params.oriented_body && up.y < self.fall_tilt_cos;
        let dropping = b.vel.y < -6.0;
        if too_low || tilted || dropping {
            self.state.fall_time_s = Some(ctx.time_s + ctx.dt_s);
        }
    }

    /// After a fall the body drops to the ground and lies still; the state stays finite.
    fn step_fallen(&mut self, ctx: &StepContext) {
        let b = &mut self.state.body;
        let ground = ctx.terrain.height(b.pos.x, b.pos.z).max(
            ctx.bridge
                .and_then(|br| {
                    br.plank_at(b.pos.x, b.pos.z)
                        .map(|k| br.top_surface(k, b.pos.x, b.pos.z).0)
                })
                .unwrap_or(f64::NEG_INFINITY),
        );
        let rest = ground + 0.15;
        if b.pos.y > rest {
            b.vel.y -= ctx.g * ctx.dt_s;
            b.vel.x *= 0.98;
            b.vel.z *= 0.98;
            b.pos += b.vel * ctx.dt_s;
            b.integrate_rotation(ctx.dt_s);
        }
        if b.pos.y <= rest {
            b.pos.y = rest;
            b.vel = DVec3::ZERO;
            b.ang_vel = DVec3::ZERO;
        }
        for f in &mut self.state.feet {
            f.slipping = false;
            if f.contact != FootContact::Stance {
                let g = ctx.terrain.height(f.pos_world.x, f.pos_world.z);
                f.pos_world.y = f.pos_world.y.max(g);
            }
        }
    }
}

/// Gain of the integral action on the speed error, 1/s.
const SPEED_INTEGRAL_GAIN_PER_S: f64 = 0.5;
/// Share of the speed error to the command that one push-off corrects (the rest is left to
/// later steps: correcting it all at once makes the gait limp, alternating long and short
/// steps).
const PUSH_OFF_ERROR_SHARE: f64 = 0.3;
/// Gain of the ankle's speed control while walking, 1/s.
const ANKLE_SPEED_GAIN_PER_S: f64 = 1.5;

/// Approach speed along the leg above which restitution applies, m/s.
const RESTITUTION_THRESHOLD_MPS: f64 = 0.2;

/// A planned foothold: where, and why it may need a quick step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Foothold {
    /// Position on the surface, world, m.
    pub pos_world: DVec3,
    /// The terrain held the foothold short of the plan (stairs, a step too high).
    pub held_short_by_terrain: bool,
    /// The capture point runs away: the foothold is near the maximum step length.
    pub urgent: bool,
}

/// A speed error (m/s) that calls for quick steps: well above the gait's own oscillation
/// (about 0.15 m/s at 1 m/s).
const URGENT_SPEED_ERROR_MPS: f64 = 0.4;

/// A foothold farther than this fraction of the maximum step length is urgent.
const URGENT_STEP_FRACTION: f64 = 0.85;

/// A swing held short by the terrain lasts this fraction of the nominal swing.
const QUICK_STEP_FRACTION: f64 = 0.6;

/// How far before a staircase (and after it) the commanded speed is held to one tread per
/// swing, m: enough for two steps to slow down from a brisk walk.
const STAIRS_SLOW_DOWN_MARGIN_M: f64 = 1.5;

/// Time constant of the low-pass of the sustained external load that feeds Eq 8, s.
pub(crate) const LOAD_FILTER_TIME_CONSTANT_S: f64 = 0.3;

fn hip_world(body: &RigidBody, hip_half_width_m: f64, side: Side) -> DVec3 {
    hip_at(body.pos, body.rotation().x_axis, hip_half_width_m, side)
}

/// A hip of a body at `com` whose +X axis (its rotation matrix's first column) is `x_axis`.
fn hip_at(com: DVec3, x_axis: DVec3, hip_half_width_m: f64, side: Side) -> DVec3 {
    com + x_axis * (side.sign() * hip_half_width_m)
}

fn record_plank_impulse(
    out: &mut StepOutput,
    id: Option<usize>,
    linear: DVec3,
    at: DVec3,
    angular: DVec3,
) {
    let Some(k) = id else { return };
    if out.plank_impulse_count < out.plank_impulses.len() {
        out.plank_impulses[out.plank_impulse_count] = (k, linear, at, angular);
        out.plank_impulse_count += 1;
    } else {
        // Merge into the last slot of the same plank (the angular part keeps the total
        // momentum; the lever arm of the linear part is approximated at its first point).
        for slot in out.plank_impulses.iter_mut().rev() {
            if slot.0 == k {
                slot.3 += (at - slot.2).cross(linear) + angular;
                slot.1 += linear;
                return;
            }
        }
    }
}
