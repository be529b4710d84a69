//! `FootworkPlugin`: its settings, its system sets, and the systems in their order.
//!
//! In the plugin's schedule (the fixed step by default), in [`FootworkSystems`] order:
//! 1. `BindRigs`: rigs under new bipeds are found by bone name;
//! 2. `Sync`: new bipeds get a character, removed ones lose it, changed parameters and
//!    commands are handed over, pushes and pulls are applied;
//! 3. `Step`: every character steps once; footsteps and faults are sent;
//! 4. `Writeback`: each biped's [`BipedState`] is written.
//!
//! In `PostUpdate`, before transform propagation, `Draw` writes each biped's `Transform`,
//! its [`BipedPose`] and its rig's bone `Transform`s, interpolated between the last two
//! steps by the fixed clock's overstep.

use bevy::app::{App, FixedUpdate, Plugin, PostUpdate};
use bevy::ecs::schedule::{InternedScheduleLabel, ScheduleLabel};
use bevy::prelude::{
    Children, Commands, DetectChanges, Entity, Fixed, IntoScheduleConfigs, MessageReader,
    MessageWriter, Name, Query, Ref, RemovedComponents, Res, ResMut, Resource, SystemSet, Time,
    Transform, With, Without,
};
use bevy::transform::TransformSystems;
use footwork_anim::rig::RigPose;
use footwork_embed::glam::DQuat;
use footwork_embed::{JointTransform, WorldParams};

use crate::convert;
use crate::ground::{Ground, GroundError};
use crate::rig::{self, BipedRig, RigBound};
use crate::world::FootworkWorld;
use crate::{
    Biped, BipedCommand, BipedFault, BipedPose, BipedRejected, BipedState, Footstep, FootworkError,
    PullBiped, PushBiped,
};

/// The plugin's system sets, in the order they run.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FootworkSystems {
    /// Find the bones of new bipeds' rigs.
    BindRigs,
    /// Hand new bipeds, removals, parameters, commands, pushes and pulls to footwork.
    Sync,
    /// Step every character once; send footsteps and faults.
    Step,
    /// Write each biped's [`BipedState`].
    Writeback,
    /// (`PostUpdate`, before transform propagation) Write the bipeds' and their bones'
    /// transforms, interpolated between the last two steps.
    Draw,
}

/// Whether the plugin steps in the fixed-timestep schedule (and so draws between its last
/// two steps by the fixed clock's overstep), or elsewhere (and draws the last step).
#[derive(Resource, Debug, Clone, Copy)]
struct DrawBetweenFixedSteps(bool);

/// Steps footwork bipeds in a Bevy app. See the [crate] documentation.
pub struct FootworkPlugin {
    schedule: InternedScheduleLabel,
    world: FootworkWorld,
}

impl Default for FootworkPlugin {
    fn default() -> Self {
        Self::new(FixedUpdate)
    }
}

impl FootworkPlugin {
    /// The plugin stepping in `schedule` (`FixedUpdate` for the fixed-timestep loop, whose
    /// time step it sets to the world's; any other schedule steps once per run), on flat
    /// ground with footwork's default time step and gravity.
    pub fn new(schedule: impl ScheduleLabel) -> Self {
        Self {
            schedule: schedule.intern(),
            world: FootworkWorld::new(WorldParams::default())
                .unwrap_or_else(|_| unreachable!("footwork's default world is valid")),
        }
    }

    /// With these world parameters (time step, gravity; the terrain through
    /// [`FootworkPlugin::with_ground`]); a bad value is an error here, not at run time.
    pub fn with_world_params(mut self, params: WorldParams) -> Result<Self, FootworkError> {
        let ground = self.world.ground().to_vec();
        self.world = FootworkWorld::new(params)?;
        if !ground.is_empty() {
            self.world.set_ground(&ground)?;
        }
        Ok(self)
    }

    /// On this ground (checked here: what footwork's terrain cannot hold is an error).
    pub fn with_ground(mut self, pieces: &[Ground]) -> Result<Self, GroundError> {
        self.world.set_ground(pieces)?;
        Ok(self)
    }
}

impl Plugin for FootworkPlugin {
    fn build(&self, app: &mut App) {
        let fixed = self.schedule == FixedUpdate.intern();
        if fixed {
            app.insert_resource(Time::<Fixed>::from_seconds(self.world.dt_s()));
        }
        app.insert_resource(DrawBetweenFixedSteps(fixed));
        app.insert_resource(self.world.clone())
            .add_message::<PushBiped>()
            .add_message::<PullBiped>()
            .add_message::<Footstep>()
            .add_message::<BipedFault>()
            .configure_sets(
                self.schedule,
                (
                    FootworkSystems::BindRigs,
                    FootworkSystems::Sync,
                    FootworkSystems::Step,
                    FootworkSystems::Writeback,
                )
                    .chain(),
            )
            .configure_sets(
                PostUpdate,
                FootworkSystems::Draw.before(TransformSystems::Propagate),
            )
            .add_systems(
                self.schedule,
                (
                    bind_rigs.in_set(FootworkSystems::BindRigs),
                    (sync_bipeds, apply_commands, apply_forces)
                        .chain()
                        .in_set(FootworkSystems::Sync),
                    step.in_set(FootworkSystems::Step),
                    write_states.in_set(FootworkSystems::Writeback),
                ),
            )
            .add_systems(PostUpdate, draw.in_set(FootworkSystems::Draw));
    }
}

/// Bipeds with a rig not yet bound (nor refused).
type UnboundRigs = (Without<RigBound>, Without<BipedRejected>);

/// Binds the rigs of bipeds whose scene has spawned.
fn bind_rigs(
    mut commands: Commands,
    rigs: Query<(Entity, &BipedRig), UnboundRigs>,
    children: Query<&Children>,
    nodes: Query<(&Name, &Transform)>,
    mut faults: MessageWriter<BipedFault>,
) {
    for (entity, biped_rig) in &rigs {
        let children_of = |e: Entity| rig::children_list(children.get(e).ok());
        let node_of = |e: Entity| nodes.get(e).ok().map(|(n, t)| rig::node_entry(n, t));
        match rig::bind(entity, biped_rig, &children_of, &node_of) {
            Ok(None) => {}
            Ok(Some(bound)) => {
                commands.entity(entity).insert(bound);
            }
            Err(why) => {
                let error = FootworkError::Rig(why);
                faults.write(BipedFault {
                    entity,
                    error: error.clone(),
                });
                commands.entity(entity).insert(BipedRejected(error));
            }
        }
    }
}

/// Adds the characters of new (or changed) bipeds and removes those of removed ones.
#[allow(clippy::type_complexity)]
fn sync_bipeds(
    mut commands: Commands,
    mut world: ResMut<FootworkWorld>,
    mut bipeds: Query<(
        Entity,
        Ref<Biped>,
        &BipedCommand,
        Option<&BipedRig>,
        Option<&mut RigBound>,
        Option<&BipedRejected>,
    )>,
    mut removed: RemovedComponents<Biped>,
    mut faults: MessageWriter<BipedFault>,
) {
    for entity in removed.read() {
        // A despawned entity, or one whose `Biped` was removed (and not re-inserted): what
        // the plugin put on a surviving one goes too (a new `Biped` binds its rig afresh).
        if bipeds.get(entity).is_err() && world.remove(entity) {
            if let Ok(mut e) = commands.get_entity(entity) {
                e.remove::<(BipedState, BipedPose, RigBound)>();
            }
        }
    }
    for (entity, biped, command, biped_rig, bound, rejected) in &mut bipeds {
        let exists = world.slot(entity).is_some();
        let fault = |error: FootworkError, faults: &mut MessageWriter<BipedFault>| {
            faults.write(BipedFault {
                entity,
                error: error.clone(),
            });
            error
        };
        if exists {
            // A rig-sized character keeps the rig's parameters.
            let sized_by_rig = biped_rig.is_some_and(|r| r.size_from_rig);
            if biped.is_changed() && !sized_by_rig {
                if let Err(e) = world.set_params(entity, biped.params.clone()) {
                    fault(e, &mut faults);
                }
            }
            continue;
        }
        // A refused biped waits for its `Biped` to change; a rigged one for its bones.
        if rejected.is_some() && !biped.is_changed() {
            continue;
        }
        let (params, retargeter) = match (biped_rig, bound) {
            (Some(_), None) => continue,
            (Some(r), Some(mut b)) => {
                let Some(t) = b.retargeter.take() else {
                    continue;
                };
                let params = if r.size_from_rig {
                    t.measure().character_params()
                } else {
                    biped.params.clone()
                };
                (params, Some(t))
            }
            (None, _) => (biped.params.clone(), None),
        };
        let added = world
            .add(entity, params, biped.init, retargeter)
            .and_then(|()| world.command(entity, command));
        match added {
            Ok(()) => {
                let stopped = world.stopped();
                let mut e = commands.entity(entity);
                e.remove::<BipedRejected>();
                if let Some(frame) = world.frame(entity) {
                    e.insert((BipedState::new(frame, 0, stopped), BipedPose::default()));
                }
            }
            Err(error) => {
                world.remove(entity);
                let error = fault(error, &mut faults);
                commands.entity(entity).insert(BipedRejected(error));
            }
        }
    }
}

/// Hands changed commands to footwork (a new biped's was given when it was added).
fn apply_commands(
    mut world: ResMut<FootworkWorld>,
    commanded: Query<(Entity, Ref<BipedCommand>), With<Biped>>,
    mut faults: MessageWriter<BipedFault>,
) {
    for (entity, command) in &commanded {
        if !command.is_changed() || command.is_added() || world.slot(entity).is_none() {
            continue;
        }
        if let Err(error) = world.command(entity, &command) {
            faults.write(BipedFault { entity, error });
        }
    }
}

/// Applies the pushes and pulls sent since the last step.
fn apply_forces(
    mut world: ResMut<FootworkWorld>,
    mut pushes: MessageReader<PushBiped>,
    mut pulls: MessageReader<PullBiped>,
    mut faults: MessageWriter<BipedFault>,
) {
    for p in pushes.read() {
        let result = world.push(
            p.entity,
            convert::dvec3(p.force_n),
            f64::from(p.duration_s),
            convert::dvec3(p.point_body_m),
        );
        if let Err(error) = result {
            faults.write(BipedFault {
                entity: p.entity,
                error,
            });
        }
    }
    for p in pulls.read() {
        if let Err(error) = world.pull(p.entity, convert::dvec3(p.force_n)) {
            faults.write(BipedFault {
                entity: p.entity,
                error,
            });
        }
    }
}

/// Steps the world once.
fn step(
    mut world: ResMut<FootworkWorld>,
    mut footsteps: MessageWriter<Footstep>,
    mut faults: MessageWriter<BipedFault>,
) {
    let step = world.step_index() + 1;
    world.step(
        |entity, e, ground_piece| {
            footsteps.write(Footstep {
                entity,
                foot: e.foot,
                kind: e.kind,
                position_m: convert::vec3(e.pos_world),
                support: e.support,
                ground_piece,
                step,
            });
        },
        |entity, error| {
            faults.write(BipedFault { entity, error });
        },
    );
}

/// Writes each biped's state.
fn write_states(world: Res<FootworkWorld>, mut states: Query<(Entity, &mut BipedState)>) {
    let stopped = world.stopped();
    let now = world.step_index();
    for (entity, mut state) in &mut states {
        if let Some(slot) = world.slot(entity) {
            *state = BipedState::new(slot.frames[1], now - slot.added_at_step, stopped);
        }
    }
}

/// Writes each biped's transform, pose and bones, interpolated between its last two steps.
fn draw(
    world: Res<FootworkWorld>,
    between: Res<DrawBetweenFixedSteps>,
    fixed: Option<Res<Time<Fixed>>>,
    mut bipeds: Query<(Entity, &mut BipedPose, Option<&RigBound>), With<Biped>>,
    mut transforms: Query<&mut Transform>,
) {
    let alpha = match (between.0, fixed) {
        (true, Some(f)) => f.overstep_fraction_f64().clamp(0.0, 1.0),
        _ => 1.0,
    };
    for (entity, mut pose, bound) in &mut bipeds {
        let Some(slot) = world.slot(entity) else {
            continue;
        };
        let [a, b] = &slot.frames;
        let com = a.com_pos_world.lerp(b.com_pos_world, alpha);
        let heading = slerp(
            rig::heading_rotation(a.heading_rad),
            rig::heading_rotation(b.heading_rad),
            alpha,
        );
        let root = rig::root_similarity(com, heading);
        if let Ok(mut t) = transforms.get_mut(entity) {
            *t = rig::to_transform(&root);
        }
        lerp_joints(
            &slot.poses[0].world,
            &slot.poses[1].world,
            alpha,
            &mut pose.joints,
        );
        pose.overstep_fraction = alpha;
        let (Some(bound), Some([ra, rb]), Some(r)) = (bound, &slot.rig_poses, &slot.retargeter)
        else {
            continue;
        };
        let rig_pose = RigPose::lerp(ra, rb, alpha);
        let unit = r.measure().metres_per_unit;
        for (bone, local) in rig::written_locals(bound, &rig_pose.world, unit, &root) {
            if let Ok(mut t) = transforms.get_mut(bone) {
                *t = local;
            }
        }
    }
}

/// `out` = the joints a fraction `w` of the way from `a` to `b` (rotations by slerp).
fn lerp_joints(a: &[JointTransform], b: &[JointTransform], w: f64, out: &mut Vec<JointTransform>) {
    out.clear();
    out.extend(a.iter().zip(b).map(|(x, y)| JointTransform {
        translation_m: x.translation_m.lerp(y.translation_m, w),
        rotation: slerp(x.rotation, y.rotation, w),
    }));
}

/// Spherical interpolation the short way round.
fn slerp(a: DQuat, b: DQuat, w: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    a.slerp(b, w).normalize()
}
