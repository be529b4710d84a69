//! What the pose carries from one frame of a character to the next, for hosts and exporters
//! that pose a character's frames in time order ([`PoseHistory`]):
//!
//! - **the walk-run blend**: the weight from walking to running (`gait_blend.rs`, from the
//!   CoM's Froude number) follows its per-frame value through a first-order filter with a time
//!   constant of about a stride ([`RUNNING_WEIGHT_TIME_SHARE`] of `sqrt(L / g)`): the CoM's
//!   speed swings within every stride (and drops at each heel strike), across the blend's band
//!   near the transition, and the filtered weight does not, so the elbows and the lean change
//!   by a couple of degrees per 10 ms frame at most;
//! - **the lift-off**: the core starts a swing with the leg at its rest length, so a trailing
//!   foot whose leg reached past it (onto its ball) has its contact point moved up and in by
//!   several centimetres in the frame of lift-off. The pose keeps the foot where it was and
//!   eases that offset out over [`LIFT_OFF_EASE_SHARE`] of `sqrt(L / g)` ([`Lift`]: a cubic
//!   that starts with the posed foot at rest and ends on the core's swing with its speed), so
//!   the toe leaves the ground slowly and the leg turns without a jump. A stance foot carries
//!   no offset: the contact is the core's, exactly.
//!
//! A frame that does not follow the last one (the first, one earlier than the last, or more
//! than [`MAX_FRAME_GAP_S`] after it, or of another leg) is posed as [`pose_into`] poses any
//! frame on its own, and starts the history again.

use footwork_core::{CharacterFrame, FootContact, GRAVITY_MPS2};
use glam::DVec3;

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
/// The fastest a running swing knee straightens, times the walking one's (runners' knees
/// extend at up to 800-1000 degrees/s).
pub(crate) const RUNNING_SWING_KNEE_RATE_FACTOR: f64 = 1.5;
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
    /// Where the pose put the foot's contact point: the core's plus the offset, world, m.
    posed_pos_world_m: DVec3,
    /// The lift-off being eased out.
    lift: Option<Lift>,
    /// The foot's pitch as posed, rad (> 0 heel up).
    pitch_rad: f64,
    /// The knee's interior angle as posed, rad (pi straight).
    knee_interior_rad: f64,
}

/// The last frame posed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LastFrame {
    time_s: f64,
    leg_rest_length_m: f64,
    running_weight: f64,
    feet: [FootMemory; 2],
}

/// The pose's memory of one character, for posing its frames in time order: the filtered
/// walk-run blend and the eased lift-off (see the module's description). One per character;
/// [`PoseHistory::default`] is empty, and an empty history poses a frame as [`pose_into`]
/// does.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PoseHistory {
    last: Option<LastFrame>,
}

impl PoseHistory {
    /// An empty history.
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets the frames posed so far (after a teleport, a reset of the character, a seek).
    pub fn clear(&mut self) {
        self.last = None;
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
        let result = pose_with(skeleton, frame, style, &carried, pose);
        match result {
            Ok(()) => self.remember(frame, &carried, pose),
            Err(_) => self.last = None,
        }
        result
    }

    /// The last frame, if `frame` follows it.
    fn follows(&self, frame: &CharacterFrame) -> Option<&LastFrame> {
        let last = self.last.as_ref()?;
        let dt = frame.time_s - last.time_s;
        (dt > 0.0 && dt <= MAX_FRAME_GAP_S && frame.leg_rest_length_m == last.leg_rest_length_m)
            .then_some(last)
    }

    /// What the pose of `frame` takes from the history.
    fn carried(&self, frame: &CharacterFrame) -> Carried {
        let mut carried = Carried::of(frame);
        let Some(last) = self.follows(frame) else {
            return carried;
        };
        let dt = frame.time_s - last.time_s;
        let time_scale_s = (frame.leg_rest_length_m.max(1.0e-6) / GRAVITY_MPS2).sqrt();
        let keep = libm::exp(-dt / (RUNNING_WEIGHT_TIME_SHARE * time_scale_s));
        carried.running_weight =
            carried.running_weight + keep * (last.running_weight - carried.running_weight);
        let ease_s = LIFT_OFF_EASE_SHARE * time_scale_s;
        for s in 0..2 {
            let foot = &frame.feet[s];
            let memory = &last.feet[s];
            if foot.contact == FootContact::Stance {
                continue;
            }
            let rate = SWING_PITCH_RATE_SHARE
                * (1.0 + carried.running_weight * (RUNNING_SWING_PITCH_RATE_FACTOR - 1.0))
                / time_scale_s;
            carried.swing_pitch_bounds_rad[s] =
                Some((memory.pitch_rad - rate * dt, memory.pitch_rad + rate * dt));
            let knee_rate = SWING_KNEE_RATE_SHARE
                * (1.0 + carried.running_weight * (RUNNING_SWING_KNEE_RATE_FACTOR - 1.0))
                / time_scale_s;
            carried.swing_knee_most_interior_rad[s] =
                Some(memory.knee_interior_rad + knee_rate * dt);
            let lift = match memory.lift {
                _ if memory.in_stance => Some(Lift {
                    time_s: frame.time_s,
                    offset_m: memory.posed_pos_world_m - foot.pos_world,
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
                }
            }
        }
        carried
    }

    /// Remembers `frame`, posed with `carried` as `pose`.
    fn remember(&mut self, frame: &CharacterFrame, carried: &Carried, pose: &Pose) {
        let foot = |s: usize| FootMemory {
            pitch_rad: pose.legs[s].heel_rise_rad,
            knee_interior_rad: pose.legs[s].knee_interior_angle_rad,
            in_stance: frame.feet[s].contact == FootContact::Stance,
            core_pos_world_m: frame.feet[s].pos_world,
            posed_pos_world_m: frame.feet[s].pos_world + carried.foot_offset_m[s],
            lift: carried.lift[s],
        };
        self.last = Some(LastFrame {
            time_s: frame.time_s,
            leg_rest_length_m: frame.leg_rest_length_m,
            running_weight: carried.running_weight,
            feet: [foot(0), foot(1)],
        });
    }
}
