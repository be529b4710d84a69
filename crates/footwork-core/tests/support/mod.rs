//! Helpers shared by the integration tests.

pub mod gait_metrics;
