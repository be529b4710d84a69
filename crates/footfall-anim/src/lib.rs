//! # footfall-anim
//!
//! Full-body animation for footfall characters, data in and bytes out (no file I/O, no
//! threads, builds for `wasm32-unknown-unknown`):
//!
//! - [`skeleton`]: a raw, editable humanoid skeleton (TOML / JSON via serde) built into a flat
//!   runtime [`Skeleton`] (parents before children, ozz-animation style).
//! - [`ik`]: the analytic two-bone IK job.
//! - [`pose`]: [`pose_from_frame`], a world-space [`Pose`] from one core [`CharacterFrame`].
//!
//! ```
//! use footfall_anim::{pose_from_frame, PoseStyle, Skeleton};
//! use footfall_core::{CharacterInit, CharacterParams, World, WorldParams};
//! let mut world = World::new(WorldParams::default()).unwrap();
//! let id = world.add_character(CharacterParams::default(), CharacterInit::default()).unwrap();
//! world.step_n(10).unwrap();
//! let frame = world.frame(id).unwrap();
//! let skeleton = Skeleton::humanoid(frame.leg_rest_length_m).unwrap();
//! let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
//! assert_eq!(pose.world.len(), skeleton.joint_count());
//! ```
//!
//! [`CharacterFrame`]: footfall_core::CharacterFrame

#![warn(missing_docs)]

pub mod ik;
pub mod pose;
pub mod skeleton;

pub use ik::{IkError, TwoBoneIkJob, TwoBoneIkOutput};
pub use pose::{pose_from_frame, JointTransform, LegIkReport, Pose, PoseError, PoseStyle};
pub use skeleton::{HumanoidJoints, RawJoint, RawSkeleton, Skeleton, SkeletonError, MAX_JOINTS};
