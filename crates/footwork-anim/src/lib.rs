//! # footwork-anim
//!
//! Full-body animation for footwork characters, data in and bytes out (no file I/O, no
//! threads, builds for `wasm32-unknown-unknown`):
//!
//! - [`skeleton`]: a raw, editable humanoid skeleton (TOML / JSON via serde) built into a flat
//!   runtime [`Skeleton`] (parents before children, ozz-animation style).
//! - [`ik`]: the analytic two-bone IK job.
//! - [`pose`]: [`pose_from_frame`], a world-space [`Pose`] from one core [`CharacterFrame`].
//! - [`pose_history`]: [`PoseHistory`], for posing a character's frames in time order (the
//!   walk-run blend filtered, the lift-off eased, the swing's and the knees' turns bounded, the
//!   pelvis raised where the core's leg shortens faster than a knee may fold, and with
//!   [`PoseHistory::on_terrain`] the feet fitted to the terrain; what the exporters use).
//! - [`record`]: a [`Recorder`] that samples a [`World`] every N steps into a [`Recording`].
//! - Exporters: [`to_bvh`], [`to_glb`], [`to_csv`] (formats in `docs/formats.md`), at the
//!   recording's rate or resampled to a frame rate, in the skeleton's rest pose or a T-pose
//!   ([`export`]); the streaming pieces ([`bvh_header`], [`bvh_motion_line`], [`write_glb`],
//!   [`TrajectoryCsv`]) for hosts that write crowds frame by frame.
//!
//! ```
//! use footwork_anim::{pose_from_frame, PoseStyle, Skeleton};
//! use footwork_core::{CharacterInit, CharacterParams, World, WorldParams};
//! let mut world = World::new(WorldParams::default()).unwrap();
//! let id = world.add_character(CharacterParams::default(), CharacterInit::default()).unwrap();
//! world.step_n(10).unwrap();
//! let frame = world.frame(id).unwrap();
//! let skeleton = Skeleton::humanoid(frame.leg_rest_length_m).unwrap();
//! let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
//! assert_eq!(pose.world.len(), skeleton.joint_count());
//! ```
//!
//! Recording and exporting:
//!
//! ```
//! use footwork_anim::{record_steps, to_bvh, to_csv, to_glb, BvhOptions, WorldGeometry};
//! use footwork_core::{CharacterInit, CharacterParams, World, WorldParams};
//! let mut world = World::new(WorldParams::default()).unwrap();
//! let id = world.add_character(CharacterParams::default(), CharacterInit::default()).unwrap();
//! let recording = record_steps(&mut world, id, 50, 5).unwrap();
//! let bvh: String = to_bvh(&recording, BvhOptions::default()).unwrap();
//! let glb: Vec<u8> = to_glb(&recording, &WorldGeometry::from_world(&world)).unwrap();
//! let csv: String = to_csv(&recording);
//! assert!(bvh.starts_with("HIERARCHY") && glb.starts_with(b"glTF") && csv.lines().count() == 12);
//! ```
//!
//! [`CharacterFrame`]: footwork_core::CharacterFrame
//! [`World`]: footwork_core::World

#![warn(missing_docs)]

mod body_mesh;
pub mod bvh;
pub mod csv;
pub mod error;
pub mod export;
mod fall_pose;
mod foot_roll;
mod gait_blend;
pub mod gltf;
mod heel_rise;
pub mod ik;
pub mod pose;
pub mod pose_history;
pub mod record;
pub mod rig;
pub mod skeleton;
mod swing_yaw;
pub mod terrain_clamp;

pub use bvh::{bvh_header, bvh_motion_line, euler_zxy_rad, to_bvh, BvhOptions, LengthUnit};
pub use csv::{to_csv, TrajectoryCsv, CSV_HEADER, CSV_LAYOUT_VERSION};
pub use error::ExportError;
pub use export::{
    check_fps, frame_count, slerp, EmitFrame, ExportRig, FrameLayout, Resampler, RestPose, Segment,
    MAX_FPS,
};
pub use gltf::{
    to_glb, to_glb_with, write_glb, GlbChannel, GlbCharacter, GlbOptions, GlbScene, PathArea,
};
pub use ik::{IkError, TwoBoneIkJob, TwoBoneIkOutput};
pub use pose::{
    pose_from_frame, pose_into, JointTransform, LegIkReport, Pose, PoseError, PoseStyle,
};
pub use pose_history::PoseHistory;
pub use record::{record_steps, PlankPose, RecordError, Recorder, Recording, WorldGeometry};
pub use skeleton::{HumanoidJoints, RawJoint, RawSkeleton, Skeleton, SkeletonError, MAX_JOINTS};
pub use terrain_clamp::keep_above_terrain;
