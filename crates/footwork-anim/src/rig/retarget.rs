//! Retargeting: footwork's pose (computed on the rig's proxy skeleton, see
//! [`RigMeasure::proxy_skeleton`]) -> the rig's bones.
//!
//! Every mapped bone takes its footwork joint's world rotation carried through the bone's
//! own rest orientation: `W = R * A * C * Q`, with `Q` the bone's rest rotation in the scene,
//! `C` the scene-to-body rotation (the rig's facing), `A` the shortest turn of the bone's rest
//! direction onto footwork's (so a T-pose or A-pose arm hangs when footwork's hangs), and `R`
//! footwork's joint rotation at the frame. Bones beyond the map keep their rest rotation
//! relative to their parent. Positions come from the rest translations by forward
//! kinematics (bone lengths never change) from the hips, which are placed so that the point
//! between the rig's hip joints is where footwork's is. Then each leg is solved by two-bone
//! IK on the rig's own thigh and shin for the ankle that puts the sole (the point under the
//! ankle at the measured ankle height: the ball's, or the mesh's below it) on footwork's
//! sole point, the foot turned as footwork's.

use glam::{DQuat, DVec3};

use super::bone_map::{BoneMap, FOOTWORK_JOINTS};
use super::measure::{ji, RigMeasure};
use super::similarity::Similarity;
use super::{Rig, RigError};
use crate::ik::TwoBoneIkJob;
use crate::pose::Pose;
use crate::skeleton::Skeleton;

/// Directions shorter than this (scene units, m) are not turned onto each other.
const MIN_DIRECTION: f64 = 1.0e-9;

/// The footwork joints whose rest direction (toward the first mapped joint listed) a bone
/// is turned onto; joints not listed keep the turn of the joint named second (`None`: no
/// turn, as the hips and the head).
const AIMS: [(&str, &[&str], Option<&str>); FOOTWORK_JOINTS.len()] = [
    ("Hips", &[], None),
    ("Spine", &["Chest", "Neck", "Head"], None),
    ("Chest", &["Neck", "Head"], None),
    ("Neck", &["Head"], None),
    ("Head", &[], None),
    ("LeftUpLeg", &["LeftLeg"], None),
    ("LeftLeg", &["LeftFoot"], None),
    ("LeftFoot", &["LeftToeBase"], None),
    ("LeftToeBase", &[], Some("LeftFoot")),
    ("RightUpLeg", &["RightLeg"], None),
    ("RightLeg", &["RightFoot"], None),
    ("RightFoot", &["RightToeBase"], None),
    ("RightToeBase", &[], Some("RightFoot")),
    ("LeftShoulder", &["LeftArm"], None),
    ("LeftArm", &["LeftForeArm"], None),
    ("LeftForeArm", &["LeftHand"], None),
    ("LeftHand", &[], Some("LeftForeArm")),
    ("RightShoulder", &["RightArm"], None),
    ("RightArm", &["RightForeArm"], None),
    ("RightForeArm", &["RightHand"], None),
    ("RightHand", &[], Some("RightForeArm")),
];

/// One leg's bones and constants.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Leg {
    thigh: usize,
    shin: usize,
    foot: usize,
    toe: usize,
    /// Proxy joint of the foot (its rotation turns the sole vector).
    proxy_foot: usize,
    ankle_height_m: f64,
}

/// A rig's pose at one frame: every bone's scene transform (footwork's world axes, the
/// rig's length unit).
#[derive(Debug, Clone, PartialEq)]
pub struct RigPose {
    /// Each bone's transform, scene space.
    pub world: Vec<Similarity>,
    /// Where the soles (the point under each ankle at the measured ankle height) are, [left,
    /// right], footwork world, m.
    pub soles_world_m: [DVec3; 2],
    /// Where the balls of the feet (the toe bones) are, [left, right], footwork world, m.
    pub balls_world_m: [DVec3; 2],
    /// Distance from each leg's ankle to its IK target, m (0 unless out of reach).
    pub leg_reach_error_m: [f64; 2],
}

/// A named clip of rig poses at a fixed frame time.
#[derive(Debug, Clone, PartialEq)]
pub struct RigClip {
    /// The clip's name (the glTF animation's name).
    pub name: String,
    /// Seconds between frames.
    pub frame_time_s: f64,
    /// The poses, in time order.
    pub frames: Vec<RigPose>,
}

impl RigClip {
    /// A clip at `fps` frames per second from poses at increasing times `(time_s, pose)`:
    /// frame `k` is at `k / fps` from the first pose's time, up to the last pose's; each
    /// bone's rotation is interpolated by slerp and its translation linearly between the
    /// poses around it (the file stores the rotations and the hips' translation only, so
    /// bone lengths stay the rig's). Poses out of time order are skipped.
    pub fn resampled(name: &str, poses: &[(f64, RigPose)], fps: f64) -> RigClip {
        let mut frames = Vec::new();
        let valid = fps.is_finite() && fps > 0.0;
        if let (Some(first), Some(last), true) = (poses.first(), poses.last(), valid) {
            let span = last.0 - first.0;
            let count = crate::export::frame_count(span.max(0.0), fps) as usize;
            let mut seg = 0;
            for k in 0..count.max(1) {
                let t = first.0 + k as f64 / fps;
                while seg + 2 < poses.len() && poses[seg + 1].0 <= t {
                    seg += 1;
                }
                let (a, b) = (&poses[seg], &poses[(seg + 1).min(poses.len() - 1)]);
                let dt = b.0 - a.0;
                let w = if dt > 0.0 {
                    ((t - a.0) / dt).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                frames.push(RigPose::lerp(&a.1, &b.1, w));
            }
        }
        RigClip {
            name: name.to_string(),
            frame_time_s: if valid { 1.0 / fps } else { 0.0 },
            frames,
        }
    }
}

impl RigPose {
    /// Each bone's rotation relative to its parent bone (root bones: in the scene), as an
    /// engine holding the rig's skeleton sets them; with [`Self::hips_translation`] the
    /// whole pose.
    pub fn local_rotations(&self, rig: &Rig) -> Vec<DQuat> {
        rig.bones()
            .iter()
            .enumerate()
            .map(|(i, b)| match b.parent {
                Some(p) => {
                    (self.world[p].rotation.conjugate() * self.world[i].rotation).normalize()
                }
                None => self.world[i].rotation,
            })
            .collect()
    }

    /// The hips bone's translation relative to its parent bone (a root hips: in the scene),
    /// in the rig's units.
    pub fn hips_translation(&self, rig: &Rig, hips: usize) -> DVec3 {
        match rig.bones()[hips].parent {
            Some(p) => self.world[p].inverse().apply(self.world[hips].translation),
            None => self.world[hips].translation,
        }
    }

    /// The pose a fraction `w` of the way from `a` to `b` (rotations by slerp).
    pub fn lerp(a: &RigPose, b: &RigPose, w: f64) -> RigPose {
        let world = a
            .world
            .iter()
            .zip(&b.world)
            .map(|(x, y)| Similarity {
                translation: x.translation.lerp(y.translation, w),
                rotation: crate::export::slerp(x.rotation, y.rotation, w),
                scale: x.scale,
            })
            .collect();
        let mix = |p: [DVec3; 2], q: [DVec3; 2]| [p[0].lerp(q[0], w), p[1].lerp(q[1], w)];
        RigPose {
            world,
            soles_world_m: mix(a.soles_world_m, b.soles_world_m),
            balls_world_m: mix(a.balls_world_m, b.balls_world_m),
            leg_reach_error_m: [0, 1].map(|s| a.leg_reach_error_m[s].max(b.leg_reach_error_m[s])),
        }
    }
}

/// Poses a rig from footwork's poses on its proxy skeleton.
#[derive(Debug, Clone)]
pub struct Retargeter {
    rig: Rig,
    measure: RigMeasure,
    proxy: Skeleton,
    /// For each bone, the proxy joint that drives it.
    driver: Vec<Option<usize>>,
    /// For each driven bone, `A * C * Q`: its rest rotation in the body frame, turned onto
    /// footwork's rest direction.
    aligned_rest: Vec<DQuat>,
    hips_bone: usize,
    /// The hips bone's rest position from the hip centre, body frame, m.
    hips_from_hip_centre_m: DVec3,
    legs: [Leg; 2],
}

impl Retargeter {
    /// Prepares `rig` with its bone map: measures it and builds its proxy skeleton.
    pub fn new(rig: Rig, map: &BoneMap) -> Result<Self, RigError> {
        let measure = RigMeasure::new(&rig, map)?;
        let proxy = measure.proxy_skeleton()?;
        let rest = rig.rest_world();
        let c = measure.scene_to_body;
        let proxy_rest = proxy.rest_positions_model_m();
        let proxy_joint = |name: &str| proxy.index_of(name).unwrap_or(0);
        let bone_of = |name: &str| map.bone(name);
        // Each footwork joint's turn A.
        let mut turn = [DQuat::IDENTITY; FOOTWORK_JOINTS.len()];
        for (j, (name, aims, inherit)) in AIMS.iter().enumerate() {
            if let Some(from) = inherit {
                turn[j] = turn[ji(from)];
                continue;
            }
            let (Some(b), Some(target)) =
                (bone_of(name), aims.iter().find(|a| bone_of(a).is_some()))
            else {
                continue;
            };
            let tb = bone_of(target).unwrap_or(b);
            let d_rig = c * (rest[tb].translation - rest[b].translation);
            let d_fw = proxy_rest[proxy_joint(target)] - proxy_rest[proxy_joint(name)];
            if d_rig.length() > MIN_DIRECTION && d_fw.length() > MIN_DIRECTION {
                turn[j] = DQuat::from_rotation_arc(d_rig.normalize(), d_fw.normalize());
            }
        }
        let mut driver = vec![None; rig.bone_count()];
        let mut aligned_rest = vec![DQuat::IDENTITY; rig.bone_count()];
        for (j, fj) in FOOTWORK_JOINTS.iter().enumerate() {
            if let Some(b) = map.bone(fj.name) {
                driver[b] = Some(proxy_joint(fj.name));
                aligned_rest[b] = (turn[j] * c * rest[b].rotation).normalize();
            }
        }
        let hips_bone = bone_of("Hips").unwrap_or(0);
        let hips_from_hip_centre_m =
            c * (rest[hips_bone].translation - measure.hip_centre_scene) * measure.metres_per_unit;
        let leg = |s: usize, side: &str| Leg {
            thigh: bone_of(&format!("{side}UpLeg")).unwrap_or(0),
            shin: bone_of(&format!("{side}Leg")).unwrap_or(0),
            foot: bone_of(&format!("{side}Foot")).unwrap_or(0),
            toe: bone_of(&format!("{side}ToeBase")).unwrap_or(0),
            proxy_foot: proxy_joint(&format!("{side}Foot")),
            ankle_height_m: measure.ankle_height_m[s],
        };
        let legs = [leg(0, "Left"), leg(1, "Right")];
        Ok(Self {
            rig,
            measure,
            proxy,
            driver,
            aligned_rest,
            hips_bone,
            hips_from_hip_centre_m,
            legs,
        })
    }

    /// The rig.
    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    /// What was measured on the rig.
    pub fn measure(&self) -> &RigMeasure {
        &self.measure
    }

    /// The footwork skeleton the poses must be computed on (the rig's proportions).
    pub fn proxy_skeleton(&self) -> &Skeleton {
        &self.proxy
    }

    /// The bones the retargeting drives (the mapped ones), in order: the others keep their
    /// rest transform relative to their parent.
    pub fn driven_bones(&self) -> Vec<usize> {
        (0..self.driver.len())
            .filter(|&i| self.driver[i].is_some())
            .collect()
    }

    /// The foot (ankle) bones, [left, right].
    pub fn foot_bones(&self) -> [usize; 2] {
        [self.legs[0].foot, self.legs[1].foot]
    }

    /// The hips bone (the one whose translation moves).
    pub fn hips_bone(&self) -> usize {
        self.hips_bone
    }

    /// The rig posed as footwork's `pose` of the proxy skeleton ([`Self::proxy_skeleton`];
    /// a pose of another skeleton is a [`RigError::WrongPose`]).
    pub fn pose(&self, pose: &Pose) -> Result<RigPose, RigError> {
        let expected = self.proxy.joint_count();
        if pose.world.len() != expected {
            return Err(RigError::WrongPose {
                joints: pose.world.len(),
                expected,
            });
        }
        let unit = self.measure.metres_per_unit;
        let bones = self.rig.bones();
        let n = bones.len();
        // World rotations: driven bones from footwork, the others rigid on their parent.
        let mut rot: Vec<DQuat> = (0..n)
            .map(|i| match self.driver[i] {
                Some(j) => (pose.world[j].rotation * self.aligned_rest[i]).normalize(),
                None => DQuat::IDENTITY,
            })
            .collect();
        self.fill_undriven(&mut rot);
        let hips_proxy = self.driver[self.hips_bone].unwrap_or(0);
        let hips_world_m = pose.world[hips_proxy].translation_m
            + pose.world[hips_proxy].rotation * self.hips_from_hip_centre_m;
        let hips_scene = hips_world_m / unit;
        let mut world = self.forward(&rot, hips_scene);

        // The legs: the ankle where the sole lands on footwork's sole point.
        let mut reach = [0.0; 2];
        let mut targets = [None; 2];
        for (s, leg) in self.legs.iter().enumerate() {
            let foot_rot = pose.world[leg.proxy_foot].rotation;
            let sole_m = pose.sole_world_m(&self.proxy, s);
            let ankle_target =
                (sole_m - foot_rot * DVec3::new(0.0, -leg.ankle_height_m, 0.0)) / unit;
            let hip = world[leg.thigh].translation;
            let knee = world[leg.shin].translation;
            let ankle = world[leg.foot].translation;
            let job = TwoBoneIkJob {
                start_pos_world_m: hip,
                target_pos_world_m: ankle_target,
                pole_dir_world: knee - hip,
                upper_length_m: (knee - hip).length(),
                lower_length_m: (ankle - knee).length(),
            };
            let Ok(out) = job.run() else { continue };
            let turn_thigh = arc(knee - hip, out.mid_pos_world_m - hip);
            rot[leg.thigh] = (turn_thigh * rot[leg.thigh]).normalize();
            // The bones between thigh and shin ride on the thigh, so the shin's vector from
            // the knee is unchanged by the thigh's turn.
            let turn_shin = arc(ankle - knee, out.end_pos_world_m - out.mid_pos_world_m);
            rot[leg.shin] = (turn_shin * rot[leg.shin]).normalize();
            targets[s] = Some(ankle_target);
        }
        self.fill_undriven(&mut rot);
        world = self.forward(&rot, hips_scene);
        for (s, leg) in self.legs.iter().enumerate() {
            if let Some(t) = targets[s] {
                reach[s] = (world[leg.foot].translation - t).length() * unit;
            }
        }
        let soles_world_m = [0, 1].map(|s| {
            let leg = &self.legs[s];
            world[leg.foot].translation * unit
                + pose.world[leg.proxy_foot].rotation * DVec3::new(0.0, -leg.ankle_height_m, 0.0)
        });
        let balls_world_m = [0, 1].map(|s| world[self.legs[s].toe].translation * unit);
        Ok(RigPose {
            world,
            soles_world_m,
            balls_world_m,
            leg_reach_error_m: reach,
        })
    }

    /// Sets every undriven bone's world rotation rigid on its parent's (root bones: their
    /// rest rotation), parents first.
    fn fill_undriven(&self, rot: &mut [DQuat]) {
        for (i, b) in self.rig.bones().iter().enumerate() {
            if self.driver[i].is_none() {
                rot[i] = match b.parent {
                    Some(p) => (rot[p] * b.rest_local.rotation).normalize(),
                    None => b.rest_local.rotation,
                };
            }
        }
    }

    /// Scene transforms from world rotations, the hips at `hips_scene`.
    fn forward(&self, rot: &[DQuat], hips_scene: DVec3) -> Vec<Similarity> {
        let bones = self.rig.bones();
        let mut out: Vec<Similarity> = Vec::with_capacity(bones.len());
        for (i, b) in bones.iter().enumerate() {
            let (translation, scale) = match b.parent {
                Some(p) => (
                    out[p].apply(b.rest_local.translation),
                    out[p].scale * b.rest_local.scale,
                ),
                None => (b.rest_local.translation, b.rest_local.scale),
            };
            let translation = if i == self.hips_bone {
                hips_scene
            } else {
                translation
            };
            out.push(Similarity {
                translation,
                rotation: rot[i],
                scale,
            });
        }
        out
    }
}

/// The shortest rotation taking direction `from` to direction `to` (identity for a zero
/// vector).
fn arc(from: DVec3, to: DVec3) -> DQuat {
    if from.length() < MIN_DIRECTION || to.length() < MIN_DIRECTION {
        return DQuat::IDENTITY;
    }
    DQuat::from_rotation_arc(from.normalize(), to.normalize())
}
