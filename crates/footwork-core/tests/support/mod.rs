//! Helpers shared by the integration tests. Each test file is its own crate and compiles
//! the whole module but calls only some of it, hence `dead_code` is allowed here.
#![allow(dead_code)]

pub mod gait_metrics;
pub mod scenes;
