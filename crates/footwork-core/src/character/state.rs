//! The character's plain-data state, what a host may read, copy, hash or roll back: the
//! body, the feet, the gait phase and the counters; and the initial conditions.

use glam::{DVec2, DVec3};

use super::controller::Controller;
use super::fall::FallMotion;
use crate::body::RigidBody;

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
    /// Velocity of the foot as the swing stage last moved it, world, m/s (zero in stance):
    /// a walking swing's path is re-planned each step from the foot's position and this
    /// velocity, so a foothold that moves changes the foot's acceleration, not its position.
    pub swing_vel_mps: DVec3,
    /// Where the swing's reference arc is, world, m (the foot's own position outside a
    /// walking swing): a smoothstep from the swing's start toward the foothold, at most 6
    /// `sqrt(g l)` m/s, within the leg's reach. The gait's landing rule (stage 4) tests
    /// it against the foothold, so a step's timing does not depend on how the foot itself
    /// (`pos_world`, which the pose follows) smooths its path.
    pub swing_reference_world: DVec3,
    /// The highest surface sampled under the swing (`None`: not yet this swing). It is
    /// state, not a cache: it is sampled again only when the foothold moves by more than
    /// 2 cm, so the arc depends on where the foothold was when it was sampled.
    pub clearance: Option<SwingClearance>,
    /// Foot position relative to its hip in the body frame, kept during flight, m.
    pub flight_offset_body: DVec3,
    /// Total distance slid while slipping, m.
    pub slip_distance_m: f64,
    /// How far a spring leg's knee has yielded below its target length under the walking
    /// load cap, m (0 for rigid legs, whose yield is the leg's own length): the compression
    /// the cap does not let the spring store, straightened again at the knee's pace.
    pub knee_yield_m: f64,
}

/// The fields of a stance foot the contact solver reads (a small copy instead of the
/// whole [`Foot`]).
#[derive(Clone, Copy)]
pub(super) struct FootContactView {
    pub pos_world: DVec3,
    pub surface_normal: DVec3,
    pub support: SupportBody,
    pub leg_target_length_m: f64,
}

impl Foot {
    pub(super) fn contact_view(&self) -> FootContactView {
        FootContactView {
            pos_world: self.pos_world,
            surface_normal: self.surface_normal,
            support: self.support,
            leg_target_length_m: self.leg_target_length_m,
        }
    }

    pub(super) fn new(pos_world: DVec3, yaw_rad: f64, leg_rest_length_m: f64) -> Self {
        Self {
            pos_world,
            contact: FootContact::Stance,
            slipping: false,
            support: SupportBody::Ground,
            anchor_local: pos_world,
            surface_normal: DVec3::Y,
            yaw_rad,
            leg_length_m: leg_rest_length_m,
            leg_target_length_m: leg_rest_length_m,
            impulse_n_s: DVec3::ZERO,
            swing_start: pos_world,
            swing_target: pos_world,
            swing_time_s: 0.0,
            swing_duration_s: 0.45,
            swing_vel_mps: DVec3::ZERO,
            swing_reference_world: pos_world,
            clearance: None,
            flight_offset_body: DVec3::new(0.0, -leg_rest_length_m, 0.0),
            slip_distance_m: 0.0,
            knee_yield_m: 0.0,
        }
    }
}

/// The highest surface between a swing's start and the foothold it was sampled for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingClearance {
    /// Height of the highest surface, world, m.
    pub top_m: f64,
    /// The foothold it was sampled for, world, m.
    pub for_target_world: DVec3,
}

/// The support phase of the gait.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GaitPhase {
    /// Both feet down, balancing in place (double support).
    Standing,
    /// A step of foot `swing`: while walking it starts in double support, both feet carrying
    /// the body and `swing` (the trailing foot, still in stance) pushing off; then `swing`
    /// lifts and swings while the other foot carries the body (single support).
    Stepping {
        /// The foot that swings (or, in the double support before it lifts, pushes off).
        swing: Side,
    },
    /// No foot down: ballistic.
    Flight,
}

/// The gait a character is in: what the frame, `trajectory.csv` and the viewer call it.
/// Chosen each step from the commanded speed by [`Gait::for_speed`] (dynamic similarity:
/// the walk-run transition is at one Froude number whatever the leg).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Gait {
    /// No speed commanded: balancing in place (stepping only to recover balance).
    #[default]
    Standing,
    /// Walking: at least one foot always on the ground, double support at each step.
    Walking,
    /// Running: a flight phase with no foot on the ground at each step.
    Running,
}

impl Gait {
    /// Froude number `v^2 / (g l)` above which a walker starts to run: people change gait
    /// near 0.5 (Alexander 1989; Thorstensson & Roberthson 1987: 0.44-0.5), 2.2 m/s for a
    /// 1 m leg.
    pub const WALK_TO_RUN_FROUDE: f64 = 0.5;
    /// Froude number below which a runner walks again: a little below the walk-to-run one,
    /// so a speed near the transition does not switch gait at every step (people show the
    /// same hysteresis, a few per cent of the speed).
    pub const RUN_TO_WALK_FROUDE: f64 = 0.42;
    /// Froude number of the fastest walk the controller plans: issue 24's fastest walks
    /// (1.8 m/s for a 1 m leg, Froude 0.33, with a margin), whose landings keep within its
    /// 2.5 body weights. A run slowing to a slower walk keeps running down to it
    /// ([`Self::for_command`]); a stop command from up to it on open ground stops at once
    /// (command_governor.rs); the walking load cap is taken at the governed command's speed
    /// up to it (2.45 body weights, legs.rs). People's run-to-walk change is at Froude
    /// 0.3-0.5 (Hreljac 1993; Thorstensson & Roberthson 1987), a little below their
    /// walk-to-run one.
    pub const FASTEST_WALK_FROUDE: f64 = 0.34;
    /// Commanded speed (m/s) at or below which the character stands.
    pub const STANDING_SPEED_MPS: f64 = 0.05;

    /// Whether a commanded horizontal speed `speed_mps` (m/s) asks the character to move
    /// (above [`Self::STANDING_SPEED_MPS`]) rather than stand: the one test every stage uses.
    #[inline(always)]
    pub fn is_moving(speed_mps: f64) -> bool {
        speed_mps > Self::STANDING_SPEED_MPS
    }

    /// The gait for commanded horizontal speed `speed_mps` (m/s), leg rest length `leg_m`
    /// (m) and gravity `g` (m/s^2), coming from gait `previous`.
    pub fn for_speed(previous: Gait, speed_mps: f64, leg_m: f64, g: f64) -> Gait {
        if !Self::is_moving(speed_mps) {
            return Gait::Standing;
        }
        let froude = speed_mps * speed_mps / (g * leg_m);
        let run_above = match previous {
            Gait::Running => Self::RUN_TO_WALK_FROUDE,
            _ => Self::WALK_TO_RUN_FROUDE,
        };
        if froude > run_above {
            Gait::Running
        } else {
            Gait::Walking
        }
    }

    /// The gait for the governed speed `speed_mps` (m/s) heading to `target_mps` (m/s,
    /// `GovernedCommand::target_speed_mps`), leg rest length `leg_m` (m) and gravity `g`
    /// (m/s^2), coming from gait `previous`: the walk-run change as a person makes it. A
    /// command that asks for a run (its target above [`Self::WALK_TO_RUN_FROUDE`]) runs at
    /// once, accelerating in the run, rather than walking up to the transition's speed (the
    /// walk between Froude 0.34 and 0.5 lands at up to 3.5 body weights); a run slowing
    /// to a walk below the band keeps running down to the speed of the walk it slows to, or
    /// to [`Self::FASTEST_WALK_FROUDE`], so its first walking steps are within the
    /// walking limits. Otherwise [`Self::for_speed`] of the governed speed (a command that
    /// ramps through the band changes gait at its hysteresis, Froude 0.5 up and 0.42 down).
    pub fn for_command(
        previous: Gait,
        speed_mps: f64,
        target_mps: f64,
        leg_m: f64,
        g: f64,
    ) -> Gait {
        let gait = Self::for_speed(previous, speed_mps, leg_m, g);
        if gait != Gait::Walking {
            return gait;
        }
        let froude = |v: f64| v * v / (g * leg_m);
        let asks_for_a_run = froude(target_mps) > Self::WALK_TO_RUN_FROUDE;
        let slowing_to_a_walk = previous == Gait::Running
            && target_mps < speed_mps
            && froude(speed_mps) > Self::FASTEST_WALK_FROUDE;
        if asks_for_a_run || slowing_to_a_walk {
            Gait::Running
        } else {
            Gait::Walking
        }
    }

    /// The lower-case name used in `trajectory.csv` and the viewer: `standing`, `walking`,
    /// `running`.
    pub fn name(self) -> &'static str {
        match self {
            Gait::Standing => "standing",
            Gait::Walking => "walking",
            Gait::Running => "running",
        }
    }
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
    /// The gait (standing, walking, running), chosen each step from the commanded speed.
    pub gait: Gait,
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
    /// The velocity change the recent pushes gave the body, m/s, forgotten at
    /// `SHOVE_FORGET_MPS2` (loads.rs): above `SHOVE_MPS` it is a shove, and the legs brace.
    pub shove_mps: f64,
    /// How long the legs still brace after a shove, s: each leg may then carry up to
    /// `max_leg_force_body_weights` (a hard recovery step) instead of the soft landing's cap.
    pub brace_left_s: f64,
    /// Desired velocity of the last step, m/s.
    pub desired_velocity_mps: DVec3,
    /// Integral of the speed error along the command, m (the planner's integral action).
    pub speed_error_integral_m: f64,
    /// Speed the terrain allows with the footholds it leaves, m/s.
    pub speed_limit_mps: f64,
    /// What the command governor (`character/command_governor.rs`) made of the command this
    /// step: the speed it asked the gait for, its limit and why it is below the command.
    pub governed: GovernedCommand,
    /// Time left in the double support that starts a walking step, s (0 outside it).
    pub double_support_left_s: f64,
    /// Push-off impulse still to be delivered along the trailing leg in this double
    /// support, N s.
    pub push_off_left_n_s: f64,
    /// The gyroscopic term the last step's rotation left for the next (rigid legs, oriented
    /// body); `None` before the first step.
    pub gyro_lag: Option<GyroLag>,
    /// The gait controller's state: which stages run the gait (`character/controller.rs`).
    pub controller: Controller,
    /// The running gait's stance-flight cycle (its default while the controller walks).
    pub run: RunCycle,
    /// The fall, the lying and the get-up under way (`character/fall/`; its default
    /// before a first fall).
    pub fall: FallMotion,
}

/// What the command governor made of the command in one step: plain data a host reads to
/// show that (and why) the character goes slower than asked.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GovernedCommand {
    /// The speed the gait was asked for along the heading, m/s (before the speed's integral
    /// action): the command's, or less when limited. The next step's governed speed changes
    /// from it at most by the acceleration bounds.
    pub speed_mps: f64,
    /// The speed the governed speed is heading to, m/s: the command's, slowed for a turn
    /// still to make and capped by the limits (the governed speed reaches it at the
    /// acceleration bounds). The gait's walk-run change asks it (`Gait::for_command`).
    pub target_speed_mps: f64,
    /// The fastest speed the governor allows now, m/s: the least of the leg's top speed,
    /// the footholds' and the stairs'.
    pub speed_limit_mps: f64,
    /// Why the governed speed is below the commanded one (`None`: it is the command's).
    pub limited_by: Option<CommandLimit>,
}

/// Why the command governor asks for less speed than the command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CommandLimit {
    /// The leg's top speed, `CharacterParams::max_speed_mps`.
    LegSpeed,
    /// The footholds the terrain ahead leaves (`CharacterState::speed_limit_mps`).
    Footholds,
    /// One stair tread per swing, on and near stairs.
    Stairs,
    /// Sloped ground (a ramp, a hill) under or ahead of the body.
    Slope,
    /// The heading still has to turn toward the command (a reversal slows first).
    Turn,
    /// The speed rises toward the command at the bounded acceleration.
    Acceleration,
    /// The speed falls toward the command at the bounded deceleration.
    Deceleration,
}

impl CommandLimit {
    /// The lower-case name hosts print: `leg_speed`, `footholds`, `stairs`, `slope`, `turn`,
    /// `acceleration`, `deceleration`.
    pub fn name(self) -> &'static str {
        match self {
            CommandLimit::LegSpeed => "leg_speed",
            CommandLimit::Footholds => "footholds",
            CommandLimit::Stairs => "stairs",
            CommandLimit::Slope => "slope",
            CommandLimit::Turn => "turn",
            CommandLimit::Acceleration => "acceleration",
            CommandLimit::Deceleration => "deceleration",
        }
    }
}

/// The running gait's cycle (`character/running.rs`): which part of the stance-flight
/// cycle the character is in and the virtual spring leg its stance follows. While the
/// controller is [`Controller::Running`], the running stage functions drive the stance leg,
/// the lift-off, the flight and the touchdown instead of the walking ones.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunCycle {
    /// Time since the stance foot's touchdown, s (the stance in progress, or the last one
    /// during a flight).
    pub stance_time_s: f64,
    /// Planned contact time of the stance, s: the virtual spring's half period.
    pub contact_time_s: f64,
    /// The leg's shortening rate at touchdown, m/s (>= 0): the virtual spring compresses
    /// from it, so the landing is no one-frame collision.
    pub touchdown_rate_mps: f64,
    /// The extension half of the stance, once planned at mid-stance.
    pub extension: Option<RunExtension>,
}

/// The extension half of a running stance: from mid-stance the leg lengthens (to its rest
/// length while running), its rate ramping evenly to the lift-off rate (planned again every
/// step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunExtension {
    /// Stance time at which it started, s.
    pub start_s: f64,
    /// The length the leg extends to, m: its rest length, or less in the last stance of a
    /// run (no flight), so the swing foot reaches its foothold at the end.
    pub end_length_m: f64,
    /// Its planned duration, s (the leg reaches its rest length at stance time
    /// `start_s + duration_s`).
    pub duration_s: f64,
    /// The leg's lengthening rate at lift-off, m/s: what gives the body the vertical speed
    /// of the planned flight.
    pub lift_off_rate_mps: f64,
    /// The lengthening rate (m/s) the ramp reaches at the end of this step: the rigid leg's
    /// target.
    pub step_rate_mps: f64,
}

/// The gyroscopic term of the body's rotation at the end of a step, from the angular
/// momentum that step carried: the next step's midpoint rotation starts from it while the
/// body's angular velocity is still this one (only the step turns the body; a host that sets
/// another angular velocity makes the next step compute the term afresh). It is state, not
/// a cache: recomputed from the new angular velocity it would differ in its last bits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroLag {
    /// The angular velocity it ended with, rad/s, world.
    pub ang_vel_rps: DVec3,
    /// `-I^-1 (w x L)` at the step's final orientation and angular velocity with the step's
    /// angular momentum `L`, rad/s^2, world.
    pub accel_rps2: DVec3,
}

#[cfg(test)]
mod tests {
    use super::Gait;

    #[test]
    fn the_gait_changes_at_one_froude_number_with_hysteresis() {
        let g = 9.81;
        // A 1 m leg: Froude 0.5 is 2.215 m/s, 0.42 is 2.030 m/s.
        let walk = |v: f64, from: Gait| Gait::for_speed(from, v, 1.0, g);
        assert_eq!(walk(0.0, Gait::Walking), Gait::Standing);
        assert_eq!(walk(0.05, Gait::Running), Gait::Standing);
        assert_eq!(walk(1.3, Gait::Standing), Gait::Walking);
        assert_eq!(walk(2.1, Gait::Walking), Gait::Walking);
        assert_eq!(walk(2.25, Gait::Walking), Gait::Running);
        // Between the two thresholds a runner keeps running and a walker keeps walking.
        assert_eq!(walk(2.1, Gait::Running), Gait::Running);
        assert_eq!(walk(2.0, Gait::Running), Gait::Walking);
        // Dynamic similarity: a 0.5 m leg runs at the same Froude number, 1.57 m/s.
        let fr = |v: f64, l: f64| v * v / (g * l);
        for l in [0.5, 1.0, 1.8] {
            let v = (0.51 * g * l).sqrt();
            assert!(fr(v, l) > Gait::WALK_TO_RUN_FROUDE);
            assert_eq!(Gait::for_speed(Gait::Walking, v, l, g), Gait::Running);
            let v = (0.49 * g * l).sqrt();
            assert_eq!(Gait::for_speed(Gait::Walking, v, l, g), Gait::Walking);
        }
    }

    /// `Gait::for_command`: a run commanded runs at once whatever the governed speed; a run
    /// slowing to a walk below the band runs down to the walk's speed or Froude 0.34
    /// (1.826 m/s for a 1 m leg); a command that ramps through the band changes gait at
    /// the hysteresis of `Gait::for_speed`.
    #[test]
    fn a_run_commanded_runs_at_once_and_a_slowing_run_runs_down_to_the_walk() {
        let g = 9.81;
        let gait = |from: Gait, v: f64, target: f64| Gait::for_command(from, v, target, 1.0, g);
        // A start from standing toward 3 m/s: the governed speed's first step is 1.47 m/s.
        assert_eq!(gait(Gait::Standing, 1.47, 3.0), Gait::Running);
        assert_eq!(gait(Gait::Walking, 1.6, 2.5), Gait::Running);
        // Toward a brisk walk below Froude 0.5 it walks.
        assert_eq!(gait(Gait::Walking, 1.6, 2.15), Gait::Walking);
        assert_eq!(gait(Gait::Standing, 0.0, 3.0), Gait::Standing);
        // A run slowing to 1.5 m/s keeps running down to 1.826 m/s, then walks.
        assert_eq!(gait(Gait::Running, 2.0, 1.5), Gait::Running);
        assert_eq!(gait(Gait::Running, 1.85, 1.5), Gait::Running);
        assert_eq!(gait(Gait::Running, 1.8, 1.5), Gait::Walking);
        // A stop from a run: the same.
        assert_eq!(gait(Gait::Running, 1.9, 0.0), Gait::Running);
        assert_eq!(gait(Gait::Running, 1.8, 0.0), Gait::Walking);
        // Slowing to 1.95 m/s (Froude 0.39): it walks once the speed is down to it.
        assert_eq!(gait(Gait::Running, 1.97, 1.95), Gait::Running);
        assert_eq!(gait(Gait::Running, 1.95, 1.95), Gait::Walking);
        // A ramp down (the governed speed is the target): the hysteresis, Froude 0.42.
        assert_eq!(gait(Gait::Running, 2.05, 2.05), Gait::Running);
        assert_eq!(gait(Gait::Running, 2.02, 2.02), Gait::Walking);
        // Dynamic similarity: the same Froude numbers for a 0.5 m leg.
        for l in [0.5, 1.8] {
            let v = |froude: f64| (froude * g * l).sqrt();
            let at = |from: Gait, a: f64, b: f64| Gait::for_command(from, v(a), v(b), l, g);
            assert_eq!(at(Gait::Walking, 0.3, 0.51), Gait::Running);
            assert_eq!(at(Gait::Running, 0.35, 0.1), Gait::Running);
            assert_eq!(at(Gait::Running, 0.33, 0.1), Gait::Walking);
        }
    }
}
