//! Collecting frames from a running [`World`]: a [`Recorder`] samples one character (and the
//! bridge's planks) every `stride` steps into a plain-data [`Recording`], which the exporters
//! turn into bytes. [`WorldGeometry`] holds the static scene (terrain, plank size).

use std::fmt;

use footwork_core::{CharacterFrame, SimError, Terrain, World};
use glam::{DQuat, DVec3};

#[cfg(doc)]
use crate::pose::pose_from_frame;
use crate::pose::{Pose, PoseError, PoseStyle};
use crate::pose_history::PoseHistory;
use crate::skeleton::{Skeleton, SkeletonError};

/// A plank's pose at one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlankPose {
    /// Plank centre of mass, world space, m.
    pub pos_world_m: DVec3,
    /// Plank orientation, plank-local (x across, y up, z along the crossing) to world.
    pub orientation: DQuat,
}

/// Frames of one character, sampled every `stride` steps, with the planks at the same times.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The skeleton the exporters pose.
    pub skeleton: Skeleton,
    /// Id of the recorded character in its world.
    pub character_id: usize,
    /// The world's fixed step, s.
    pub dt_s: f64,
    /// Steps between two recorded frames (>= 1).
    pub stride: u32,
    /// World step index of the first frame.
    pub first_step: u64,
    /// The character's frames, in time order.
    pub frames: Vec<CharacterFrame>,
    /// The planks' poses at each frame (`planks[frame][plank]`; empty rows without a bridge).
    pub planks: Vec<Vec<PlankPose>>,
    /// The recorded world's terrain: the poses fit the feet to it ([`PoseHistory::on_terrain`]).
    pub terrain: Terrain,
}

impl Recording {
    /// Time between two frames, s: `dt_s * stride`.
    pub fn frame_time_s(&self) -> f64 {
        self.dt_s * f64::from(self.stride)
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// The pose of every frame, in order, through one [`PoseHistory`] (the walk-run blend and
    /// the lift-offs carried from frame to frame; a frame alone is posed as by
    /// [`pose_from_frame`]), the feet on the recording's terrain.
    pub fn poses(&self, style: &PoseStyle) -> Result<Vec<Pose>, PoseError> {
        let mut history = PoseHistory::on_terrain(self.terrain.clone());
        self.frames
            .iter()
            .map(|f| history.pose(&self.skeleton, f, style))
            .collect()
    }
}

/// Why recording failed.
#[derive(Debug, Clone, PartialEq)]
pub enum RecordError {
    /// No character with this id in the world.
    UnknownCharacter(usize),
    /// The stride must be at least 1.
    ZeroStride,
    /// The skeleton could not be built.
    Skeleton(SkeletonError),
    /// [`Recorder::observe`] was not called at a step it had to sample.
    MissedFrame {
        /// The step that should have been sampled.
        expected_step: u64,
        /// The world's step when it was called.
        world_step: u64,
    },
    /// The simulation failed while [`record_steps`] stepped it.
    Sim(SimError),
}

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RecordError::UnknownCharacter(id) => write!(f, "no character with id {id}"),
            RecordError::ZeroStride => write!(f, "recording stride must be at least 1 step"),
            RecordError::Skeleton(e) => write!(f, "{e}"),
            RecordError::MissedFrame {
                expected_step,
                world_step,
            } => write!(
                f,
                "recorder missed step {expected_step} (called at step {world_step}): call \
                 observe after every step"
            ),
            RecordError::Sim(e) => write!(f, "simulation failed: {e}"),
        }
    }
}

impl std::error::Error for RecordError {}

impl From<SimError> for RecordError {
    fn from(e: SimError) -> Self {
        RecordError::Sim(e)
    }
}

/// Samples a world every `stride` steps. Create it before stepping (it records the current
/// state as frame 0), then call [`Recorder::observe`] after every step.
#[derive(Debug, Clone)]
pub struct Recorder {
    recording: Recording,
    last_step: u64,
}

fn plank_poses(world: &World) -> Vec<PlankPose> {
    world
        .planks()
        .iter()
        .map(|p| PlankPose {
            pos_world_m: p.body.pos,
            orientation: p.body.orientation,
        })
        .collect()
}

impl Recorder {
    /// Starts recording character `character_id` of `world` every `stride` steps with the
    /// default humanoid sized from the character's leg rest length.
    pub fn new(world: &World, character_id: usize, stride: u32) -> Result<Self, RecordError> {
        let frame = world
            .frame(character_id)
            .ok_or(RecordError::UnknownCharacter(character_id))?;
        let skeleton =
            Skeleton::humanoid(frame.leg_rest_length_m).map_err(RecordError::Skeleton)?;
        Self::with_skeleton(world, character_id, stride, skeleton)
    }

    /// Starts recording with a given skeleton.
    pub fn with_skeleton(
        world: &World,
        character_id: usize,
        stride: u32,
        skeleton: Skeleton,
    ) -> Result<Self, RecordError> {
        if stride == 0 {
            return Err(RecordError::ZeroStride);
        }
        let frame = world
            .frame(character_id)
            .ok_or(RecordError::UnknownCharacter(character_id))?;
        Ok(Self {
            recording: Recording {
                skeleton,
                character_id,
                dt_s: world.dt_s(),
                stride,
                first_step: world.step_index(),
                frames: vec![frame],
                planks: vec![plank_poses(world)],
                terrain: world.terrain().clone(),
            },
            last_step: world.step_index(),
        })
    }

    /// Call after each world step: records a frame when `stride` steps have passed since the
    /// last one and returns whether it did. Calling twice at the same step is harmless;
    /// skipping a step that had to be sampled is a [`RecordError::MissedFrame`].
    pub fn observe(&mut self, world: &World) -> Result<bool, RecordError> {
        let step = world.step_index();
        let next = self.last_step + u64::from(self.recording.stride);
        if step < next {
            return Ok(false);
        }
        if step > next {
            return Err(RecordError::MissedFrame {
                expected_step: next,
                world_step: step,
            });
        }
        let id = self.recording.character_id;
        let frame = world.frame(id).ok_or(RecordError::UnknownCharacter(id))?;
        self.recording.frames.push(frame);
        self.recording.planks.push(plank_poses(world));
        self.last_step = step;
        Ok(true)
    }

    /// The frames so far.
    pub fn recording(&self) -> &Recording {
        &self.recording
    }

    /// Ends recording.
    pub fn finish(self) -> Recording {
        self.recording
    }
}

/// Steps `world` `steps` times, recording character `character_id` every `stride` steps
/// (frame 0 is the state before the first step). A fall is recorded like any other motion;
/// a diverged simulation is a [`RecordError::Sim`].
pub fn record_steps(
    world: &mut World,
    character_id: usize,
    steps: u64,
    stride: u32,
) -> Result<Recording, RecordError> {
    let mut recorder = Recorder::new(world, character_id, stride)?;
    for _ in 0..steps {
        world.step()?;
        recorder.observe(world)?;
    }
    Ok(recorder.finish())
}

/// The static scene the glTF export draws: the terrain and the planks' size.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldGeometry {
    /// The terrain (height function and pieces).
    pub terrain: Terrain,
    /// Half extents of a bridge plank in its own frame (x across, y up, z along), m;
    /// `None` without a bridge.
    pub plank_half_extents_m: Option<DVec3>,
}

impl WorldGeometry {
    /// Copies the static scene out of a world.
    pub fn from_world(world: &World) -> Self {
        Self {
            terrain: world.terrain().clone(),
            plank_half_extents_m: world.bridge().map(|b| b.half_extents_m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use footwork_core::{CharacterInit, CharacterParams, WorldParams};

    fn world() -> World {
        let mut w = World::new(WorldParams::default()).unwrap();
        w.add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        w
    }

    #[test]
    fn recorder_samples_every_stride_steps_from_frame_zero() {
        let mut w = world();
        let rec = record_steps(&mut w, 0, 10, 3).unwrap();
        // Steps 0, 3, 6, 9.
        assert_eq!(rec.frame_count(), 4);
        assert!((rec.frames[3].time_s - 0.09).abs() < 1e-12);
        assert!((rec.frame_time_s() - 0.03).abs() < 1e-15);
        assert_eq!(rec.planks.len(), 4);
    }

    #[test]
    fn recorder_rejects_bad_ids_strides_and_missed_frames() {
        let mut w = world();
        assert_eq!(
            Recorder::new(&w, 7, 1).unwrap_err(),
            RecordError::UnknownCharacter(7)
        );
        assert_eq!(
            Recorder::new(&w, 0, 0).unwrap_err(),
            RecordError::ZeroStride
        );
        let mut r = Recorder::new(&w, 0, 2).unwrap();
        w.step_n(3).unwrap();
        assert_eq!(
            r.observe(&w),
            Err(RecordError::MissedFrame {
                expected_step: 2,
                world_step: 3
            })
        );
    }
}
