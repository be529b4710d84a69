//! Errors of the exporters.

use std::fmt;

use crate::pose::PoseError;

/// Why an export failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExportError {
    /// The recording has no frame.
    EmptyRecording,
    /// A frame could not be posed (non-finite data).
    Pose {
        /// Index of the frame in the recording.
        frame: usize,
        /// What was wrong with it.
        error: PoseError,
    },
    /// The recording's frame time (`dt_s * stride`) is not a positive finite number.
    InvalidFrameTime,
    /// The export frame rate is not a finite number in (0, 1000] frames per second.
    InvalidFrameRate(f64),
    /// The GLB would be larger than the 4 GiB a GLB's 32-bit lengths can describe.
    GlbTooLarge,
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::EmptyRecording => write!(f, "the recording has no frame to export"),
            ExportError::Pose { frame, error } => write!(f, "frame {frame}: {error}"),
            ExportError::InvalidFrameTime => {
                write!(f, "frame time dt_s * stride must be positive and finite")
            }
            ExportError::InvalidFrameRate(fps) => {
                write!(f, "frame rate {fps} fps: allowed a number in (0, 1000]")
            }
            ExportError::GlbTooLarge => write!(
                f,
                "the GLB would exceed 4 GiB: export fewer frames (a lower fps or a shorter recording)"
            ),
        }
    }
}

impl std::error::Error for ExportError {}

/// Poses every frame of a recording, naming the first bad frame.
pub(crate) fn poses_of(
    recording: &crate::record::Recording,
    style: &crate::pose::PoseStyle,
) -> Result<Vec<crate::pose::Pose>, ExportError> {
    if recording.frames.is_empty() {
        return Err(ExportError::EmptyRecording);
    }
    let t = recording.frame_time_s();
    if !(t.is_finite() && t > 0.0) {
        return Err(ExportError::InvalidFrameTime);
    }
    let mut history = crate::PoseHistory::on_terrain(recording.terrain.clone());
    recording
        .frames
        .iter()
        .enumerate()
        .map(|(i, f)| {
            history
                .pose(&recording.skeleton, f, style)
                .map_err(|error| ExportError::Pose { frame: i, error })
        })
        .collect()
}
