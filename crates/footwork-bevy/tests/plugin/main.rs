//! The plugin, headless (`MinimalPlugins`, one footwork step per update): the same digests as
//! footwork-embed, footsteps once each in order, despawning, fallen characters, bad input,
//! the ground, and a rig's bones.

mod common;
mod faults;
// Needs Bevy's glTF loader: `scripts/test-bevy.sh` runs it (feature `gltf-scene-test`).
#[cfg(feature = "gltf-scene-test")]
mod gltf_scene;
mod ground;
mod rig;
mod stepping;
