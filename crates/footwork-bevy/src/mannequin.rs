//! (Feature `render`.) Bipeds without a rig drawn as footwork's mannequin: a gizmo line from
//! each joint of footwork's skeleton to its parent, at the interpolated pose the plugin
//! writes ([`BipedPose`]), after it is written.

use bevy::app::{App, Plugin, PostUpdate};
use bevy::color::palettes::css;
use bevy::color::Color;
use bevy::math::Vec3;
use bevy::prelude::{Component, Entity, Gizmos, IntoScheduleConfigs, Query, Res, Without};

use crate::{BipedPose, BipedRig, BipedState, FootworkSystems, FootworkWorld};

/// Draws every biped that has no [`BipedRig`] as footwork's mannequin with gizmos (needs
/// Bevy's gizmo renderer, as `DefaultPlugins` with the `render` feature has).
pub struct MannequinPlugin;

impl Plugin for MannequinPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(PostUpdate, draw_mannequins.after(FootworkSystems::Draw));
    }
}

/// The colour of a biped's mannequin while it is up (one that is down is drawn in
/// [`FALLEN_COLOR`]); without it, [`STANDING_COLOR`].
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct MannequinColor(pub Color);

/// A mannequin's colour without [`MannequinColor`].
pub const STANDING_COLOR: Color = Color::Srgba(css::LIGHT_STEEL_BLUE);
/// The mannequin colour of a biped that is down (falling, lying or getting up).
pub const FALLEN_COLOR: Color = Color::Srgba(css::CRIMSON);

/// footwork's f64 vector as Bevy's.
fn vec3(v: footwork_embed::glam::DVec3) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

fn draw_mannequins(
    mut gizmos: Gizmos,
    world: Res<FootworkWorld>,
    bipeds: Query<(Entity, &BipedPose, &BipedState, Option<&MannequinColor>), Without<BipedRig>>,
) {
    for (entity, pose, state, color) in &bipeds {
        let Some(skeleton) = world
            .character_id(entity)
            .and_then(|id| world.simulation().skeleton(id).ok())
        else {
            continue;
        };
        let color = match (state.controller.is_down(), color) {
            (true, _) => FALLEN_COLOR,
            (false, Some(c)) => c.0,
            (false, None) => STANDING_COLOR,
        };
        for (j, joint) in pose.joints.iter().enumerate() {
            let parent = skeleton.parents().get(j).copied().flatten();
            if let Some(p) = parent.and_then(|p| pose.joints.get(p)) {
                gizmos.line(vec3(p.translation_m), vec3(joint.translation_m), color);
            }
        }
    }
}
