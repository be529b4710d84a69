//! What the pose carries from one frame of a character to the next, for hosts and exporters
//! that pose a character's frames in time order ([`PoseHistory`]):
//!
//! - **the walk-run blend**: the weight from walking to running (`gait_blend.rs`, from the
//!   CoM's Froude number) follows its per-frame value through a first-order filter with a time
//!   constant of about a stride (`RUNNING_WEIGHT_TIME_SHARE` of `sqrt(L / g)`, 0.32 s on a 1 m
//!   leg): the CoM's speed swings within every stride (and drops at each heel strike), across
//!   the blend's band near the transition, and the filtered weight does not, so the elbows and
//!   the lean change by a couple of degrees per 10 ms frame at most;
//! - **the lift-off**: the core starts a swing with the leg at its rest length, so a trailing
//!   foot whose leg reached past it (onto its ball) has its contact point moved up and in by
//!   several centimetres in the frame of lift-off. The pose keeps the foot where it was and
//!   eases that offset out over `LIFT_OFF_EASE_SHARE` of `sqrt(L / g)` (0.15 s; a cubic
//!   that starts with the posed foot at rest and ends on the core's swing with its speed), so
//!   the toe leaves the ground slowly and the leg turns without a jump; meanwhile the foot's
//!   ball and heel keep above the ground it left (the foot raised if the ease would put them
//!   below). A stance foot carries no offset: the contact is the core's, exactly;
//! - **the swing's speeds**: a swinging foot touches nothing, so its pitch turns no faster than
//!   `SWING_PITCH_RATE_SHARE` `sqrt(g / L)` rad/s and its knee straightens no faster than
//!   `SWING_KNEE_RATE_SHARE` `sqrt(g / L)` rad/s (about 430 and 450 degrees/s on a 1 m leg,
//!   1.5 times that running; the foot is drawn in toward the hip), where the core's swing
//!   turns them by more than the snap limits allow from one frame to the next (the foot's
//!   turn from heel-up to toe-up early in the swing, the running leg reaching full length just
//!   before the touchdown), but looking ahead: a foot coming down straightens its knee
//!   faster, up to `SWING_KNEE_TOUCHDOWN_RATE_SHARE` `sqrt(g / L)` rad/s (under the walk's
//!   snap limit), where at the speed it comes down it would land before the knee straightened
//!   (its height over the ground under it, the terrain's if given, at its descent speed and
//!   that speed's rate);
//!   nor does its knee bend faster than `SWING_KNEE_FOLD_RATE_SHARE`
//!   `sqrt(g / L)` rad/s (the foot pushed out from the hip, at most half way down to the ground
//!   it left; not in the frame of lift-off, where the foot stays where it was);
//!
//! - **a stance foot's toe-up**: a stance foot whose toe is up about its heel (the heel
//!   strike, or a leg that reaches the heel only with the toe raised) lowers it no faster than
//!   a swinging foot turns (`SWING_PITCH_RATE_SHARE`), the heel on the core's contact: raised
//!   further, the ankle is nearer the hip, so the leg still reaches it;
//!
//! - **a stance knee over a raised heel**: a stance foot whose heel was up last frame keeps
//!   its knee straightening no faster than a swinging one (`SWING_KNEE_RATE_SHARE`), its heel
//!   raised further about the ball for it (the core's trailing leg lengthens fastest at the
//!   end of the double support, to 1.10 of its rest length on the 1 m leg at 1.3 m/s);
//!
//! - **the knees' fold**: every knee, stance or swing, folds no faster than a swinging one
//!   (`SWING_KNEE_FOLD_RATE_SHARE`): where the core's leg shortens faster with its foot held
//!   (a stance foot on its contact; a swinging one by the ground, in the last frames before a
//!   brisk walk's touchdown and in the loading response after it, and a run's loading
//!   response), the pelvis, and the body with it, is raised until the knee keeps within the
//!   step (by at most `MAX_PELVIS_RAISE_SHARE` of the leg), unless a stance leg would then
//!   fall short of its foot, a stance foot's raised heel kept up (the raised hip straightens
//!   the leg the heel's roll follows: `pose/legs.rs`, `heels_kept_rad`); the raise undoes
//!   itself as the knee catches up with the core's leg;
//!
//! - **the running stance's raise after a fall**: over a running stance the pelvis is raised by
//!   a share of the stance leg's compression (`pose/stance_raise.rs`), by up to about 0.11 leg
//!   lengths at mid stance; a frame that is down (falling, lying, getting up) takes what is
//!   left of the last frame's, fading with a time constant of `DOWN_RAISE_FADE_SHARE`
//!   `sqrt(L / g)` (0.1 s on a 1 m leg), so a fall from a run does not drop the body in one
//!   frame;
//!
//! - **the touchdown**: a steady walking step lands as soon as its leg reaches the foothold
//!   (the core's straight-leg landing), with the core's swing foot still a couple of
//!   centimetres up, so its contact point drops to the ground in one frame and the knee
//!   would straighten by 11 degrees with it. A swinging foot ahead of its hip and within
//!   `TOUCHDOWN_EASE_HEIGHT_SHARE` of the leg above the ground (the terrain under it, if
//!   given; else the ground it left) is posed lower, at
//!   `h smoothstep(h / H)` of its height `h` (`H` that share of the leg: the same height and
//!   slope at `H`, and a third of its height at a third of `H`), so the posed foot is nearly
//!   down when the core's lands and the leg straightens over the late swing. A stance foot is
//!   posed on the core's contact, exactly.
//!
//! A frame that does not follow the last one (the first, one earlier than the last, or more
//! than [`MAX_FRAME_GAP_S`] after it, or of another leg) is posed as [`pose_into`] poses any
//! frame on its own, and starts the history again; the last frame's time posed again is posed
//! from the frame before it, as the first time.

use footwork_core::{CharacterFrame, FootContact, Terrain, GRAVITY_MPS2};
use glam::DVec3;
use std::f64::consts::PI;

use crate::gait_blend::running_weight;
use crate::pose::stance_raise::DOWN_RAISE_FADE_SHARE;
use crate::pose::{pose_with, Carried, Pose, PoseError, PoseStyle};
use crate::skeleton::Skeleton;

#[cfg(doc)]
use crate::pose::pose_into;

/// The walk-run weight's filter time constant, share of `sqrt(L / g)` (0.32 s on a 1 m leg,
/// about half a walking stride).
pub(crate) const RUNNING_WEIGHT_TIME_SHARE: f64 = 1.0;
/// The time over which the lift-off's offset eases out, share of `sqrt(L / g)` (0.15 s on a
/// 1 m leg, under half of a walking or running swing).
pub(crate) const LIFT_OFF_EASE_SHARE: f64 = 0.47;
/// The fastest a swinging foot turns (its pitch), walking, share of `sqrt(g / L)` rad/s (7.5
/// rad/s, 430 degrees/s, on a 1 m leg: 4.3 degrees per 10 ms frame; people's feet turn at up
/// to 400-600 degrees/s in the early swing).
pub(crate) const SWING_PITCH_RATE_SHARE: f64 = 2.4;
/// The fastest a running swing foot turns, times the walking one's.
pub(crate) const RUNNING_SWING_PITCH_RATE_FACTOR: f64 = 1.5;
/// The fastest a swinging knee straightens, walking, share of `sqrt(g / L)` rad/s (7.8 rad/s,
/// 450 degrees/s, on a 1 m leg; people's knees extend at 300-450 degrees/s in the terminal
/// swing of a walk).
pub(crate) const SWING_KNEE_RATE_SHARE: f64 = 2.5;
/// The fastest a swinging knee bends, walking, share of `sqrt(g / L)` rad/s (8.8 rad/s, 500
/// degrees/s, on a 1 m leg: 5 degrees per 10 ms frame; the core's swing folds the knee by
/// up to 7 in a frame early in a brisk walk's swing, people's at 300-400 degrees/s).
pub(crate) const SWING_KNEE_FOLD_RATE_SHARE: f64 = 2.8;
/// The fastest a swinging knee straightens to land on the core's leg, walking, share of
/// `sqrt(g / L)` rad/s (9.1 rad/s, 520 degrees/s, on a 1 m leg, 5.2 degrees per 10 ms frame,
/// 5.9 on a 0.8 m leg: under the walk's snap limit of 6): where the foot coming down at its
/// speed would land before the knee straightened at [`SWING_KNEE_RATE_SHARE`], it straightens
/// faster, so that it is straight by the touchdown ([`time_to_touchdown_s`]).
pub(crate) const SWING_KNEE_TOUCHDOWN_RATE_SHARE: f64 = 2.9;
/// The fastest a running swing knee straightens, times the walking one's (runners' knees
/// extend at up to 800-1000 degrees/s).
pub(crate) const RUNNING_SWING_KNEE_RATE_FACTOR: f64 = 1.5;
/// The height over which a swinging foot ahead of its hip is posed nearer the ground it left,
/// share of the leg (12 cm on a 1 m leg, above a walking swing's highest point, 8 cm: the
/// core's straight-leg landing sets the foot down from 2-3 cm; at 8% the 1.2 m leg's foot,
/// still 1 cm up, turned toe-up by 7 degrees at touchdown for the leg to reach its heel).
pub(crate) const TOUCHDOWN_EASE_HEIGHT_SHARE: f64 = 0.12;
/// The foot's offset ahead of its hip over which that lowering fades in, share of the leg (the
/// foot passes the hip near its highest point).
pub(crate) const TOUCHDOWN_EASE_AHEAD_SHARE: f64 = 0.1;
/// The fastest a swinging foot's move back along its toe before a stair's riser changes, share
/// of `sqrt(g L)` m/s (1.6 m/s, 1.6 cm per 10 ms frame, on a 1 m leg: the 13 cm of a foot
/// before a riser undone over 8 frames as the swing passes the step's edge).
pub(crate) const SWING_TOE_SHIFT_RATE_SHARE: f64 = 0.5;
/// Frames further apart than this, s, do not follow each other.
pub const MAX_FRAME_GAP_S: f64 = 0.25;

/// A lift-off being eased out: the offset from the core's contact point to the posed one,
/// `e(t)`, a cubic from `(e0, e0')` at `time_s` to `(0, 0)` at `time_s + ease` (Hermite), with
/// `e0'` the core's point's vertical velocity reversed, so the posed foot starts rising from
/// rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Lift {
    /// The first frame of the swing, s (the posed foot still where it was).
    pub time_s: f64,
    /// The offset then, m.
    pub offset_m: DVec3,
    /// The height of the contact point the foot left, world y, m.
    pub ground_y_m: f64,
    /// The offset's rate then, m/s: minus the core's point's upward velocity over the swing's
    /// first frame (known from its second frame on; zero until then), so the posed foot starts
    /// with no vertical speed and the core's forward one.
    pub rate_mps: Option<DVec3>,
}

impl Lift {
    /// The offset at `time_s`, m, for an ease of `ease_s`.
    fn offset_at(&self, time_s: f64, ease_s: f64) -> DVec3 {
        let t = ((time_s - self.time_s) / ease_s).clamp(0.0, 1.0);
        let h00 = (2.0 * t - 3.0) * t * t + 1.0;
        let h10 = ((t - 2.0) * t + 1.0) * t;
        self.offset_m * h00 + self.rate_mps.unwrap_or(DVec3::ZERO) * (h10 * ease_s)
    }
}

/// A foot as the last frame had it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FootMemory {
    in_stance: bool,
    /// The core's contact point, world, m.
    core_pos_world_m: DVec3,
    /// How fast the core's contact point came down over the frame, m/s (0 for a frame that
    /// does not follow the one before).
    core_descent_mps: f64,
    /// Where the pose put the foot's contact point: the core's plus the offset, world, m.
    posed_pos_world_m: DVec3,
    /// The lift-off being eased out.
    lift: Option<Lift>,
    /// The height of the ground the foot last stood on, world y, m.
    ground_y_m: f64,
    /// The foot's pitch as posed, rad (> 0 heel up).
    pitch_rad: f64,
    /// The knee's interior angle as posed, rad (pi straight).
    knee_interior_rad: f64,
    /// The foot's move back along its toe as posed, m.
    toe_shift_m: f64,
}

/// The last frame posed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LastFrame {
    time_s: f64,
    leg_rest_length_m: f64,
    running_weight: f64,
    /// The pelvis's raise over a running stance, m (`stance_raise.rs`).
    stance_raise_m: f64,
    feet: [FootMemory; 2],
}

/// The pose's memory of one character, for posing its frames in time order: the filtered
/// walk-run blend and the eased lift-off (see the module's description). One per character;
/// [`PoseHistory::default`] is empty, and an empty history poses a frame as [`pose_into`]
/// does.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PoseHistory {
    /// The terrain the feet are posed on, if given ([`PoseHistory::on_terrain`]).
    terrain: Option<Terrain>,
    last: Option<LastFrame>,
    /// The frame before the last, for posing the last frame's time again.
    before_last: Option<LastFrame>,
}

impl PoseHistory {
    /// An empty history.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty history that poses the feet on `terrain` (the character's world's): where the
    /// ground bends or steps under a foot, or a swinging foot lands on a slope, the feet are
    /// fitted to it (`pose/terrain_feet.rs`); on flat terrain the pose is the same as without.
    pub fn on_terrain(terrain: Terrain) -> Self {
        Self {
            terrain: Some(terrain),
            ..Self::default()
        }
    }

    /// Forgets the frames posed so far (after a teleport, a reset of the character, a seek);
    /// the terrain stays.
    pub fn clear(&mut self) {
        self.last = None;
        self.before_last = None;
    }

    /// The pose of `frame`, the next of the character's frames (see [`PoseHistory::pose_into`]).
    pub fn pose(
        &mut self,
        skeleton: &Skeleton,
        frame: &CharacterFrame,
        style: &PoseStyle,
    ) -> Result<Pose, PoseError> {
        let mut pose = Pose::default();
        self.pose_into(skeleton, frame, style, &mut pose)?;
        Ok(pose)
    }

    /// Poses `frame` into `pose` (reusing its buffers, as [`pose_into`]), carrying the walk-run
    /// blend and the lift-off over from the frames before it, and remembers it. On error the
    /// pose's joint lists are left empty and the history is cleared.
    pub fn pose_into(
        &mut self,
        skeleton: &Skeleton,
        frame: &CharacterFrame,
        style: &PoseStyle,
        pose: &mut Pose,
    ) -> Result<(), PoseError> {
        let carried = self.carried(frame);
        let result = pose_with(
            skeleton,
            frame,
            style,
            &carried,
            self.terrain.as_ref(),
            pose,
        );
        match result {
            Ok(()) => self.remember(frame, &carried, pose),
            Err(_) => self.clear(),
        }
        result
    }

    /// The frame `frame` follows: the last one posed, or for the last one's time again the
    /// one before it (a host may pose the same frame twice: it gets the same pose).
    fn follows(&self, frame: &CharacterFrame) -> Option<&LastFrame> {
        let mut last = self.last.as_ref()?;
        if frame.time_s == last.time_s {
            last = self.before_last.as_ref()?;
        }
        let dt = frame.time_s - last.time_s;
        (dt > 0.0 && dt <= MAX_FRAME_GAP_S && frame.leg_rest_length_m == last.leg_rest_length_m)
            .then_some(last)
    }

    /// What the pose of `frame` takes from the history.
    fn carried(&self, frame: &CharacterFrame) -> Carried {
        let Some(last) = self.follows(frame) else {
            return Carried::of(frame);
        };
        let dt = frame.time_s - last.time_s;
        let time_scale_s = (frame.leg_rest_length_m.max(1.0e-6) / GRAVITY_MPS2).sqrt();
        let keep = libm::exp(-dt / (RUNNING_WEIGHT_TIME_SHARE * time_scale_s));
        let own_weight = running_weight(frame);
        // (A frame that is down takes the running stance's raise the fall started with, fading.)
        let mut carried = Carried::blended(
            frame,
            own_weight + keep * (last.running_weight - own_weight),
            last.stance_raise_m * libm::exp(-dt / (DOWN_RAISE_FADE_SHARE * time_scale_s)),
        );
        let ease_s = LIFT_OFF_EASE_SHARE * time_scale_s;
        // The knee's and the foot's turn rates (rad/s) of a share of `sqrt(g / L)`, raised
        // toward the running factor with the running weight; the same for both feet.
        let knee_factor = 1.0 + carried.running_weight * (RUNNING_SWING_KNEE_RATE_FACTOR - 1.0);
        let knee_rate = |share: f64| share * knee_factor / time_scale_s;
        let pitch_rate = SWING_PITCH_RATE_SHARE
            * (1.0 + carried.running_weight * (RUNNING_SWING_PITCH_RATE_FACTOR - 1.0))
            / time_scale_s;
        // Every knee folds no faster than a swinging one: where the core's leg shortens faster
        // (the late swing and the loading response of a brisk walk), the pelvis is raised.
        let fold_step_rad = knee_rate(SWING_KNEE_FOLD_RATE_SHARE) * dt;
        carried.knee_least_interior_rad =
            [0, 1].map(|s| Some(last.feet[s].knee_interior_rad - fold_step_rad));
        for s in 0..2 {
            let foot = &frame.feet[s];
            let memory = &last.feet[s];
            if foot.contact == FootContact::Stance {
                // (A toe raised about the heel comes down as a swinging foot turns.)
                carried.stance_toe_down_most_rad[s] =
                    (memory.pitch_rad < 0.0).then_some(memory.pitch_rad + pitch_rate * dt);
                // (A knee over a raised heel straightens no faster than a swinging one: the
                // core's trailing leg lengthens fastest at the end of the double support.)
                carried.stance_knee_most_interior_rad[s] = (memory.in_stance
                    && memory.pitch_rad > 0.0)
                    .then_some(memory.knee_interior_rad + knee_rate(SWING_KNEE_RATE_SHARE) * dt);
                continue;
            }
            carried.swing_pitch_bounds_rad[s] = Some((
                memory.pitch_rad - pitch_rate * dt,
                memory.pitch_rad + pitch_rate * dt,
            ));
            // (Looking ahead: a foot coming down straightens its knee in time to land on the
            // core's leg, up to the touchdown rate.)
            let touchdown_rate = knee_rate(SWING_KNEE_TOUCHDOWN_RATE_SHARE);
            let ground_y_m = self.terrain.as_ref().map_or(memory.ground_y_m, |t| {
                t.height(foot.pos_world.x, foot.pos_world.z)
            });
            let descent_mps = core_descent_mps(last, frame, s);
            let landing_in_s = time_to_touchdown_s(
                foot.pos_world.y - ground_y_m,
                descent_mps,
                (descent_mps - memory.core_descent_mps) / dt,
            );
            let in_time_rad = (PI - touchdown_rate * landing_in_s)
                .min(memory.knee_interior_rad + touchdown_rate * dt);
            carried.swing_knee_most_interior_rad[s] = Some(
                (memory.knee_interior_rad + knee_rate(SWING_KNEE_RATE_SHARE) * dt).max(in_time_rad),
            );
            // (Not in the frame of lift-off: the foot stays where it was.)
            carried.swing_knee_least_interior_rad[s] =
                (!memory.in_stance).then_some(memory.knee_interior_rad - fold_step_rad);
            carried.swing_ground_y_m[s] = Some(memory.ground_y_m);
            let shift_step_m =
                SWING_TOE_SHIFT_RATE_SHARE * (GRAVITY_MPS2 * frame.leg_rest_length_m).sqrt() * dt;
            carried.swing_toe_shift_bounds_m[s] = Some((
                memory.toe_shift_m - shift_step_m,
                memory.toe_shift_m + shift_step_m,
            ));
            let lift = match memory.lift {
                _ if memory.in_stance => Some(Lift {
                    time_s: frame.time_s,
                    offset_m: memory.posed_pos_world_m - foot.pos_world,
                    ground_y_m: memory.posed_pos_world_m.y,
                    rate_mps: None,
                }),
                Some(lift) if lift.rate_mps.is_none() => Some(Lift {
                    rate_mps: Some(
                        DVec3::Y * ((memory.core_pos_world_m.y - foot.pos_world.y) / dt),
                    ),
                    ..lift
                }),
                lift => lift,
            };
            if let Some(lift) = lift {
                let t = frame.time_s - lift.time_s;
                if t < ease_s {
                    carried.lift[s] = Some(lift);
                    carried.foot_offset_m[s] = lift.offset_at(frame.time_s, ease_s);
                    carried.swing_floor_y_m[s] = Some(lift.ground_y_m);
                }
            }
            // (Walking only: a run's swing comes down on a bent knee at its full time; fading
            // in over a lift-off's ease, which holds the foot where it was.)
            let eased = carried.lift[s].map_or(1.0, |lift| {
                ((frame.time_s - lift.time_s) / ease_s).clamp(0.0, 1.0)
            });
            carried.foot_offset_m[s].y -=
                eased * (1.0 - carried.running_weight) * touchdown_lowering_m(frame, s, ground_y_m);
        }
        carried
    }

    /// Remembers `frame`, posed with `carried` as `pose`.
    fn remember(&mut self, frame: &CharacterFrame, carried: &Carried, pose: &Pose) {
        // (A swinging foot keeps the ground it left; a frame that does not follow the last
        // starts from its own contact.)
        let before = self.follows(frame).copied();
        let ground_y = |s: usize| match before {
            Some(last) if frame.feet[s].contact != FootContact::Stance => last.feet[s].ground_y_m,
            _ => frame.feet[s].pos_world.y,
        };
        let foot = |s: usize| FootMemory {
            ground_y_m: ground_y(s),
            pitch_rad: pose.legs[s].heel_rise_rad,
            knee_interior_rad: pose.legs[s].knee_interior_angle_rad,
            toe_shift_m: pose.legs[s].toe_shift_m,
            in_stance: frame.feet[s].contact == FootContact::Stance,
            core_pos_world_m: frame.feet[s].pos_world,
            core_descent_mps: before.map_or(0.0, |last| core_descent_mps(&last, frame, s)),
            posed_pos_world_m: frame.feet[s].pos_world + carried.foot_offset_m[s],
            lift: carried.lift[s],
        };
        if self.last.is_some_and(|last| last.time_s != frame.time_s) {
            self.before_last = self.last;
        }
        self.last = Some(LastFrame {
            time_s: frame.time_s,
            leg_rest_length_m: frame.leg_rest_length_m,
            running_weight: carried.running_weight,
            stance_raise_m: carried.stance_raise_m,
            feet: [foot(0), foot(1)],
        });
    }
}

/// How fast the core's contact point of foot `s` came down from the `last` frame to `frame`,
/// m/s (< 0 going up).
fn core_descent_mps(last: &LastFrame, frame: &CharacterFrame, s: usize) -> f64 {
    (last.feet[s].core_pos_world_m.y - frame.feet[s].pos_world.y) / (frame.time_s - last.time_s)
}

/// How much lower than the core's a swinging foot `s` of `frame` is posed, m (see the
/// module's description): nothing behind its hip, fading in over
/// [`TOUCHDOWN_EASE_AHEAD_SHARE`] of the leg ahead of it, and there `h - h smoothstep(h / H)`
/// of its height `h` above `ground_y_m` (the ground under it, or the ground it left) within
/// `H` = [`TOUCHDOWN_EASE_HEIGHT_SHARE`] of the leg.
fn touchdown_lowering_m(frame: &CharacterFrame, s: usize, ground_y_m: f64) -> f64 {
    let foot = &frame.feet[s];
    let leg_m = frame.leg_rest_length_m.max(1.0e-6);
    let (sin_yaw, cos_yaw) = libm::sincos(foot.yaw_rad);
    let ahead_m = (foot.pos_world - foot.hip_pos_world).dot(DVec3::new(sin_yaw, 0.0, cos_yaw));
    let ahead = (ahead_m / (TOUCHDOWN_EASE_AHEAD_SHARE * leg_m)).clamp(0.0, 1.0);
    let height_m = foot.pos_world.y - ground_y_m;
    let ease_m = TOUCHDOWN_EASE_HEIGHT_SHARE * leg_m;
    if !(ahead > 0.0 && height_m > 0.0 && height_m < ease_m) {
        return 0.0;
    }
    let t = height_m / ease_m;
    ahead * height_m * (1.0 - t * t * (3.0 - 2.0 * t))
}

/// When a swinging foot `height_m` above the ground under it, coming down at
/// `descent_mps` and speeding up at `descent_rate_mps2`, lands, s from now: at that
/// acceleration if it speeds up (a swing's fall does before its touchdown: at its speed alone
/// the time is overestimated), else at that speed;
/// never for a foot not coming down, now for one on or under the ground.
fn time_to_touchdown_s(height_m: f64, descent_mps: f64, descent_rate_mps2: f64) -> f64 {
    if height_m <= 0.0 {
        0.0
    } else if descent_mps <= 0.0 {
        f64::INFINITY
    } else if descent_rate_mps2 > 0.0 {
        // (The positive root of h = v t + a t^2 / 2.)
        let (v, a) = (descent_mps, descent_rate_mps2);
        2.0 * height_m / (v + (v * v + 2.0 * a * height_m).sqrt())
    } else {
        height_m / descent_mps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::pose_into;
    use footwork_core::{CharacterInit, CharacterParams, Command, World, WorldParams};

    /// The frames of a walk at `speed_mps` along +Z on a 1 m leg, every step for `steps`.
    fn walk(speed_mps: f64, steps: u64) -> Vec<CharacterFrame> {
        let mut world = World::new(WorldParams::default()).unwrap();
        let id = world
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        let velocity_mps = DVec3::new(0.0, 0.0, speed_mps);
        world
            .set_command(id, Command::Velocity { velocity_mps })
            .unwrap();
        (0..steps)
            .map(|_| {
                world.step().unwrap();
                world.frame(id).unwrap()
            })
            .collect()
    }

    /// `frames` posed in order by one history.
    fn pose_all(skeleton: &Skeleton, frames: &[CharacterFrame], style: &PoseStyle) -> Vec<Pose> {
        let mut history = PoseHistory::new();
        frames
            .iter()
            .map(|f| history.pose(skeleton, f, style).unwrap())
            .collect()
    }

    #[test]
    fn a_frame_alone_is_posed_as_pose_into_and_again_as_the_first_time() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let style = PoseStyle::default();
        let frames = walk(1.3, 300);
        let mut history = PoseHistory::new();
        let mut alone = Pose::default();
        pose_into(&skeleton, &frames[0], &style, &mut alone).unwrap();
        assert_eq!(history.pose(&skeleton, &frames[0], &style).unwrap(), alone);
        // Posing every frame twice gives the poses of posing each once.
        let mut once = PoseHistory::new();
        for f in &frames {
            let a = once.pose(&skeleton, f, &style).unwrap();
            let b = history.pose(&skeleton, f, &style).unwrap();
            assert_eq!(a, b);
            assert_eq!(history.pose(&skeleton, f, &style).unwrap(), a);
        }
        // A frame earlier than the last starts again: posed alone.
        let mut alone = Pose::default();
        pose_into(&skeleton, &frames[10], &style, &mut alone).unwrap();
        assert_eq!(history.pose(&skeleton, &frames[10], &style).unwrap(), alone);
    }

    #[test]
    fn stance_feet_stay_on_their_contacts_and_a_lift_off_eases_out_from_where_the_foot_was() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let style = PoseStyle::default();
        let frames = walk(1.3, 600);
        let poses = pose_all(&skeleton, &frames, &style);
        let ease_s = LIFT_OFF_EASE_SHARE * (1.0 / GRAVITY_MPS2).sqrt();
        let mut lifts = 0;
        for (k, (f, p)) in frames.iter().zip(&poses).enumerate().skip(1) {
            for s in 0..2 {
                let contact = p.legs[s].contact_world_m;
                if f.feet[s].contact == FootContact::Stance {
                    // Exactly the core's contact point.
                    assert_eq!(contact, f.feet[s].pos_world, "frame {k}");
                } else if frames[k - 1].feet[s].contact == FootContact::Stance {
                    // The first swing frame: the foot where the last stance frame had it,
                    // though the core's point jumped.
                    let before = frames[k - 1].feet[s].pos_world;
                    // (Within the 1 cm skate limit: the foot may be raised a few
                    // millimetres, and turned about its ball, to keep the ball above the
                    // ground it left, never lowered into it; with the push-off's
                    // plantarflexion capped, `foot_roll.rs`, the first swing frame's heel rise
                    // and that raise move it by up to 6.3 mm at the walk's first lift-off.)
                    let d = contact.distance(before);
                    assert!(d < 1.0e-2, "frame {k}: {d} m from {before:?}");
                    assert!(contact.y >= before.y - 1.0e-9, "frame {k}: {contact:?}");
                    // (The core's swing foot leaves moving with the body and rising, 1-2 cm
                    // in its first frame; a lift-off that moves it more than 1 cm exercises
                    // the ease.)
                    if f.feet[s].pos_world.distance(before) > 0.01 {
                        lifts += 1;
                    }
                    // Back on the core's swing after the ease (within 1 cm: the swing knee's
                    // fold limit may push the foot out from the hip a few millimetres; and
                    // lower, not higher, where a foot ahead of its hip is posed nearer the
                    // ground before its touchdown).
                    let after = k + (ease_s / 0.01).ceil() as usize + 1;
                    if after < frames.len() && frames[after].feet[s].contact != FootContact::Stance
                    {
                        let off =
                            poses[after].legs[s].contact_world_m - frames[after].feet[s].pos_world;
                        let side = DVec3::new(off.x, 0.0, off.z).length();
                        assert!(
                            side < 0.01 && off.y < 0.01,
                            "frame {after}: {off:?} m off the core's swing"
                        );
                    }
                }
            }
        }
        assert!(
            lifts >= 4,
            "{lifts} lift-offs with a jump of the core's point"
        );
    }

    #[test]
    fn a_knee_over_a_raised_heel_straightens_no_faster_than_a_swinging_one() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let style = PoseStyle::default();
        let dt = 0.01;
        // (The walking rate on a 1 m leg, and the rounding of the IK's reports.)
        let knee_step_rad = SWING_KNEE_RATE_SHARE * GRAVITY_MPS2.sqrt() * dt + 1.0e-9;
        for speed_mps in [1.0, 1.3, 1.6] {
            let frames = walk(speed_mps, 800);
            let poses = pose_all(&skeleton, &frames, &style);
            let (mut raised, mut near_limit) = (0, 0);
            for k in 1..frames.len() {
                // (A frame whose pelvis is raised for a knee's fold straightens the stance
                // knee with its heel kept: the root above the core's CoM.)
                if poses[k].root_translation_world_m.y > frames[k].com_pos_world.y + 1.0e-9 {
                    continue;
                }
                for s in 0..2 {
                    let (was, now) = (&poses[k - 1].legs[s], &poses[k].legs[s]);
                    let stance = |i: usize| frames[i].feet[s].contact == FootContact::Stance;
                    if stance(k) && stance(k - 1) && was.heel_rise_rad > 0.0 {
                        raised += 1;
                        let step = now.knee_interior_angle_rad - was.knee_interior_angle_rad;
                        // (Unless the heel is at its largest rise: the first steps of a start
                        // leave the foot up to 0.62 leg lengths behind the hip.)
                        if now.heel_rise_rad >= crate::foot_roll::MAX_HEEL_UP_RAD - 1.0e-9 {
                            continue;
                        }
                        assert!(
                            step <= knee_step_rad,
                            "{speed_mps} m/s, frame {k}: knee straightened {:.2} deg",
                            step.to_degrees()
                        );
                        near_limit += usize::from(step > 0.8 * knee_step_rad);
                    }
                }
            }
            // (The bound is met where it binds: the last frames of the double support.)
            assert!(
                raised >= 100,
                "{speed_mps} m/s: {raised} frames on a raised heel"
            );
            println!("{speed_mps} m/s: {near_limit} of {raised} frames near the bound");
        }
    }

    #[test]
    fn a_landing_knee_is_straight_by_its_touchdown_and_a_raised_toe_comes_down_at_the_swing_rate() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let style = PoseStyle::default();
        let dt = 0.01;
        // (The walking rate on a 1 m leg, and the rounding of the IK's reports.)
        let toe_step_rad = SWING_PITCH_RATE_SHARE * GRAVITY_MPS2.sqrt() * dt + 1.0e-9;
        for speed_mps in [1.0, 1.3, 1.6] {
            let frames = walk(speed_mps, 800);
            let poses = pose_all(&skeleton, &frames, &style);
            let mut touchdowns = 0;
            for k in 1..frames.len() {
                for s in 0..2 {
                    let (was, now) = (&poses[k - 1].legs[s], &poses[k].legs[s]);
                    let stance = |i: usize| frames[i].feet[s].contact == FootContact::Stance;
                    // The knee lands within the walk's snap limit of the stance's.
                    if stance(k) && !stance(k - 1) {
                        touchdowns += 1;
                        let turn = (now.knee_interior_angle_rad - was.knee_interior_angle_rad)
                            .abs()
                            .to_degrees();
                        assert!(turn < 6.0, "{speed_mps} m/s, frame {k}: knee {turn:.1} deg");
                    }
                    // A toe up about the heel comes down no faster than a swinging foot turns.
                    if stance(k) && was.heel_rise_rad < 0.0 {
                        let step = now.heel_rise_rad - was.heel_rise_rad;
                        assert!(step <= toe_step_rad, "{speed_mps} m/s, frame {k}: {step}");
                    }
                }
            }
            assert!(touchdowns >= 8, "{speed_mps} m/s: {touchdowns} touchdowns");
        }
    }

    #[test]
    fn a_foot_coming_down_lands_at_its_height_over_its_descent_speed() {
        assert_eq!(time_to_touchdown_s(0.02, 1.0, 0.0), 0.02);
        assert_eq!(time_to_touchdown_s(0.02, 1.0, -3.0), 0.02);
        assert_eq!(time_to_touchdown_s(0.0, 1.0, 0.0), 0.0);
        assert_eq!(time_to_touchdown_s(-0.01, -1.0, 5.0), 0.0);
        assert_eq!(time_to_touchdown_s(0.05, 0.0, 5.0), f64::INFINITY);
        assert_eq!(time_to_touchdown_s(0.05, -0.3, 5.0), f64::INFINITY);
        // From 0.105 m at 1.18 m/s speeding up at 8.3 m/s^2 (the slope's 1 m leg, 7 frames
        // before its touchdown): h = v t + a t^2 / 2.
        let t = time_to_touchdown_s(0.105, 1.18, 8.3);
        assert!((1.18 * t + 0.5 * 8.3 * t * t - 0.105).abs() < 1e-12 && (t - 0.071).abs() < 1e-3);
    }

    #[test]
    fn the_walk_run_weight_follows_the_speed_through_a_filter_of_about_a_stride() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let style = PoseStyle::default();
        let mut frame = walk(1.3, 1)[0];
        let mut history = PoseHistory::new();
        history.pose(&skeleton, &frame, &style).unwrap();
        assert_eq!(history.last.unwrap().running_weight, 0.0);
        // The speed jumps to a run's: the weight rises as 1 - exp(-t / tau).
        let tau = RUNNING_WEIGHT_TIME_SHARE * (1.0 / GRAVITY_MPS2).sqrt();
        frame.com_vel_world = DVec3::new(0.0, 0.0, 3.0);
        for k in 1..=100 {
            frame.time_s += 0.01;
            history.pose(&skeleton, &frame, &style).unwrap();
            let want = 1.0 - libm::exp(-0.01 * f64::from(k) / tau);
            let got = history.last.unwrap().running_weight;
            assert!((got - want).abs() < 1e-9, "{k}: {got} vs {want}");
        }
    }

    #[test]
    fn a_bad_frame_is_an_error_and_clears_the_history() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let style = PoseStyle::default();
        let frames = walk(1.3, 3);
        let mut history = PoseHistory::new();
        history.pose(&skeleton, &frames[0], &style).unwrap();
        let mut bad = frames[1];
        bad.com_pos_world.x = f64::NAN;
        let mut pose = Pose::default();
        assert_eq!(
            history.pose_into(&skeleton, &bad, &style, &mut pose),
            Err(PoseError::NonFiniteFrame("com_pos_world"))
        );
        assert!(pose.world.is_empty() && history.last.is_none());
    }
}
