//! Test-only helpers shared by the anim crate's integration tests.

// Each test crate that includes this module uses a part of the reader.
#[allow(dead_code)]
pub mod bvh_reader;
