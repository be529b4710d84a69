//! A full-body pose from one [`CharacterFrame`] of the core: stateless, so a viewer can pose
//! any frame in any order. (A character's frames in time order can be posed through a
//! [`crate::PoseHistory`], which carries the walk-run blend and the lift-off's ease from one
//! to the next; the exporters do.)
//!
//! - Pelvis (`Hips`): at the CoM, rotated by the body orientation leaned forward about its
//!   side axis (2 degrees walking, 9 running; the core's hips sit at CoM height, offset
//!   sideways, on that axis).
//! - Legs: analytic two-bone IK ([`TwoBoneIkJob`](crate::TwoBoneIkJob)) from each hip joint
//!   to an ankle target above the core's foot contact point, straightening softly over the
//!   last 0.2% of the reach; the knee bends toward the foot's forward, so a leg shorter than
//!   rest shows as a bent knee. Unreachable targets are clamped and reported.
//! - Feet: sole aligned to the surface normal, toe along the foot's yaw (a swinging foot's
//!   turned toward the heading over the swing, `swing_yaw.rs`), rolled by where the
//!   foot is (`foot_roll.rs`: toe up on the heel ahead of the hip, flat, heel up on the ball
//!   behind it, in stance and swing alike).
//! - Torso: `Spine` and `Chest` follow the pelvis.
//! - Arms: each upper arm pitches against the opposite leg; the elbows bend a little walking
//!   and to about 90 degrees running (blended by the speed, `gait_blend.rs`).
//! - Head: kept level (body yaw only), the neck halfway between chest and head.
//!
//! Every output transform is world space (the model space of the character is the world).
//!
//! Cost: what depends only on the skeleton (joint roles, rest offsets, bone lengths, the
//! legs' rest rotations and IK constants) is a table (`PosePlan`) built once with the skeleton.
//! Per frame the rotations are built algebraically (quaternions from orthonormal axes, half
//! angles from sines and cosines, single-axis products) and every joint is placed in one
//! pass in joint order, unrolled for the default humanoid's layout; the trigonometric calls
//! left are for angles the frame or style gives as angles (the feet's yaws, the legs'
//! pitches that swing the arms, the style's angles blended by the gait, the lean), the
//! foot's roll (the flat ankle's dorsiflexion, one more IK solve per leg, and its pitch),
//! the soft IK's exponential near full reach, the IK reports' knee angles, and (posed
//! through a history) the bound on a swinging knee's straightening. The
//! result is the same as the straightforward construction (matrices, slerps, axis-angle
//! rotations) up to rounding: `tests/pose_reference.rs` keeps that construction and checks
//! every joint against it to 1e-9.

use std::f64::consts::PI;
use std::fmt;

use footwork_core::CharacterFrame;
use glam::{DMat3, DQuat, DVec3};

use crate::foot_roll::{foot_roll, rolled_ankle, swing_fold, RollLeg};
use crate::gait_blend::{moving_weight, running_weight, RUNNING_LEAN_RAD, WALKING_LEAN_RAD};
use crate::ik::{
    perpendicular_toward, perpendicular_toward_unit, soften_reach, solve_two_bone, IkError,
    TwoBoneLengths, TwoBoneSolution,
};
use crate::skeleton::{heel_from_ball, HumanoidJoints, Skeleton};
use crate::swing_yaw::foot_yaw_rad;
use footwork_core::FootContact;

/// Style of the parts of the pose the simulation does not determine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseStyle {
    /// Upper-arm pitch per radian of the opposite leg's pitch (foot ahead of the hip),
    /// non-dimensional; 0 keeps the arms still.
    pub arm_swing_gain: f64,
    /// Elbow bend with the arm hanging while walking, rad.
    pub elbow_bend_rad: f64,
    /// Elbow bend with the arm hanging while running, rad (blended with the walking bend
    /// over the walk-run transition).
    pub running_elbow_bend_rad: f64,
    /// Scale of the trunk's forward lean (2 degrees walking, 9 running, blended over the
    /// walk-run transition), non-dimensional; 0 keeps the trunk as the core's body.
    pub trunk_lean_scale: f64,
    /// Arms held out from the sides, rad.
    pub arm_abduction_rad: f64,
    /// 1 keeps the head level (body yaw only), 0 lets it follow the chest; in [0, 1].
    pub head_level_weight: f64,
}

impl Default for PoseStyle {
    fn default() -> Self {
        Self {
            arm_swing_gain: 0.8,
            elbow_bend_rad: 0.3,
            running_elbow_bend_rad: 1.45,
            trunk_lean_scale: 1.0,
            arm_abduction_rad: 0.08,
            head_level_weight: 1.0,
        }
    }
}

/// A joint's transform: rotation then translation (a point p maps to `rotation * p +
/// translation_m`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTransform {
    /// Joint origin, world space, m.
    pub translation_m: DVec3,
    /// Joint orientation, joint-local to world (unit quaternion).
    pub rotation: DQuat,
}

/// What the leg IK of one side did this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegIkReport {
    /// Where the ankle was asked to go (above the core's foot contact point), world, m.
    pub ankle_target_world_m: DVec3,
    /// Distance between the ankle reached and its target, m (0 unless clamped).
    pub reach_error_m: f64,
    /// Interior knee angle, rad: pi for a straight leg.
    pub knee_interior_angle_rad: f64,
    /// The target was out of reach and was clamped.
    pub clamped: bool,
    /// Where the pose puts the foot's contact point, world, m: the core's, but in the first
    /// moments of a swing posed by a [`crate::PoseHistory`], which eases out the core's jump
    /// at lift-off.
    pub contact_world_m: DVec3,
    /// The foot's roll, rad: > 0 the heel raised about the ball (late stance, early swing,
    /// and whenever the leg cannot reach the foot flat), < 0 the toe raised about the heel
    /// (terminal swing, heel strike); 0 for a flat foot.
    pub heel_rise_rad: f64,
}

/// A pose of every joint of a [`Skeleton`] (arrays indexed by joint).
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// Each joint's rotation in its parent's local space (the root's: in world space).
    pub local_rotations: Vec<DQuat>,
    /// The root joint's position, world space, m.
    pub root_translation_world_m: DVec3,
    /// Each joint's transform in world space.
    pub world: Vec<JointTransform>,
    /// Leg IK reports, [left, right].
    pub legs: [LegIkReport; 2],
    /// Number of legs (0, 1 or 2) whose IK target was out of reach this frame.
    pub ik_clamped_count: u32,
}

impl Default for Pose {
    /// An empty pose (no joints), to be filled by [`pose_into`].
    fn default() -> Self {
        Self {
            local_rotations: Vec::new(),
            root_translation_world_m: DVec3::ZERO,
            world: Vec::new(),
            legs: [LegIkReport {
                ankle_target_world_m: DVec3::ZERO,
                reach_error_m: 0.0,
                heel_rise_rad: 0.0,
                knee_interior_angle_rad: core::f64::consts::PI,
                clamped: false,
                contact_world_m: DVec3::ZERO,
            }; 2],
            ik_clamped_count: 0,
        }
    }
}

/// Why a frame could not be posed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseError {
    /// A field of the frame is NaN or infinite, or the orientation is a zero quaternion.
    NonFiniteFrame(&'static str),
    /// The leg IK rejected its inputs (only possible for non-finite data).
    Ik(IkError),
}

impl fmt::Display for PoseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PoseError::NonFiniteFrame(field) => write!(f, "frame field {field} is not finite"),
            PoseError::Ik(e) => write!(f, "leg IK: {e}"),
        }
    }
}

impl std::error::Error for PoseError {}

impl From<IkError> for PoseError {
    fn from(e: IkError) -> Self {
        PoseError::Ik(e)
    }
}

/// Orthonormal, right-handed frame with `aim` as the first axis and `pole` (made
/// perpendicular) as the second.
fn aim_frame(aim: DVec3, pole: DVec3) -> DMat3 {
    let a = aim.normalize_or(DVec3::NEG_Y);
    let p = perpendicular_toward(a, pole);
    DMat3::from_cols(a, p, a.cross(p))
}

/// Rotation taking a bone from its rest direction `rest_aim` (rest pole: forward, +Z) to
/// `aim` with its pole toward `pole`. The general form, for the rare legs the plane form of
/// [`leg_rotations`] does not cover.
fn bone_rotation(rest_aim: DVec3, aim: DVec3, pole: DVec3) -> DQuat {
    let rest = aim_frame(rest_aim, DVec3::Z);
    let target = aim_frame(aim, pole);
    DQuat::from_mat3(&(target * rest.transpose())).normalize()
}

/// Unit quaternion of the rotation whose matrix has the orthonormal columns `x`, `y`, `z`.
#[inline]
fn quat_from_axes(x: DVec3, y: DVec3, z: DVec3) -> DQuat {
    DQuat::from_mat3(&DMat3::from_cols(x, y, z))
}

/// `v` rotated by the unit quaternion `q`, as `v + w t + q x t` with `t = 2 q x v` (fewer
/// operations than glam's `q * v`; equal to it up to rounding).
#[inline(always)]
fn rotate(q: DQuat, v: DVec3) -> DVec3 {
    let b = DVec3::new(q.x, q.y, q.z);
    let t = b.cross(v) * 2.0;
    v + t * q.w + b.cross(t)
}

/// `q * (0, 0, s, c)`: `q` times a rotation about z with half-angle sine `s`, cosine `c`
/// (the quaternion product with the zero terms left out).
#[inline]
fn mul_z(q: DQuat, s: f64, c: f64) -> DQuat {
    DQuat::from_xyzw(
        q.x * c + q.y * s,
        q.y * c - q.x * s,
        q.w * s + q.z * c,
        q.w * c - q.z * s,
    )
}

/// `q * (0, s, 0, c)`: `q` times a rotation about y (see [`mul_z`]).
#[inline]
fn mul_y(q: DQuat, s: f64, c: f64) -> DQuat {
    DQuat::from_xyzw(
        q.x * c - q.z * s,
        q.w * s + q.y * c,
        q.x * s + q.z * c,
        q.w * c - q.y * s,
    )
}

/// `q * (s, 0, 0, c)`: `q` times a rotation about x (see [`mul_z`]).
#[inline]
fn mul_x(q: DQuat, s: f64, c: f64) -> DQuat {
    DQuat::from_xyzw(
        q.w * s + q.x * c,
        q.y * c + q.z * s,
        q.z * c - q.y * s,
        q.w * c - q.x * s,
    )
}

/// The joint a skeleton's joint is for the pose, and so how its rotation is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    /// The pelvis (`Hips`): at the CoM, with the body orientation.
    Root,
    /// Identity local rotation under a joint that turns exactly with the body (the spine,
    /// chest, clavicles, and any extra joint hung on them).
    BodyRigid,
    /// Identity local rotation under any other joint (hands, extra joints).
    Follow,
    /// Halfway between chest and head.
    Neck,
    /// Level head.
    Head,
    /// Thigh (hip joint) of a side: leg IK.
    Thigh(usize),
    /// Shin (knee joint) of a side: leg IK.
    Shin(usize),
    /// Foot (ankle joint) of a side: on the surface normal and the foot's yaw.
    Foot(usize),
    /// Identity local rotation under the foot of a side (the toes): placed by the foot's
    /// axes, which the foot's rotation is built from.
    FootChild(usize),
    /// Upper arm of a side: swings against the opposite leg.
    Arm(usize),
    /// Forearm of a side: elbow bend.
    ForeArm(usize),
}

/// One joint of the pose plan.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PlanJoint {
    /// Parent joint index (0 for the root, unused).
    parent: usize,
    /// Rest translation in the parent's local space, m.
    offset_m: DVec3,
    /// What the pose does with it.
    role: Role,
}

/// The constants of one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LegPlan {
    /// Hip joint in the pelvis frame (the thigh joint's rest offset), m.
    hip_offset_m: DVec3,
    /// Rest offsets of the knee (thigh bone) and ankle (shin bone), m.
    thigh_rest_m: DVec3,
    shin_rest_m: DVec3,
    /// Thigh and shin lengths, m, and the IK's constants from them.
    thigh_m: f64,
    shin_m: f64,
    limb: TwoBoneLengths,
    /// Height of the sole point below the ankle along the foot's up axis, m (`y` of
    /// [`Skeleton::sole_offset_foot_local_m`], <= 0).
    sole_y_m: f64,
    /// The foot roll's constants (the ball and heel, the pivots of the roll).
    roll: RollLeg,
    /// Inverse of the rest frame of the thigh and of the shin (aim along the bone, pole
    /// toward +Z; see [`bone_rotation`]).
    thigh_rest_inv: DQuat,
    shin_rest_inv: DQuat,
    /// The thigh and the shin have the same rest frame (they point the same way at rest, as
    /// in the default humanoid): the knee's local rotation is then a turn about `knee_axis`.
    same_rest: bool,
    /// The rest frame's third axis (the bend plane's normal at rest), unit.
    knee_axis: DVec3,
    /// `Some(+-1)` when `knee_axis` is `+-X` up to rounding (legs resting in the sagittal
    /// plane, as in the default humanoid): the knee's local rotation is then about x only.
    knee_axis_x: Option<f64>,
}

/// The pose's per-skeleton tables, built once with the [`Skeleton`]: each joint's role,
/// parent and rest offset in joint order, and the legs' lengths and rest rotations.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PosePlan {
    joints: Vec<PlanJoint>,
    legs: [LegPlan; 2],
    /// Side whose hip joint comes first in joint order (whose IK error is reported first).
    first_leg: usize,
    /// The joints are laid out as in the default humanoid ([`STANDARD_LAYOUT`]).
    standard: bool,
}

impl PosePlan {
    /// Tables for a skeleton whose humanoid joints `h` have been checked (joints in
    /// depth-first order, every humanoid joint under the parent the pose expects, non-zero
    /// leg bones).
    pub(crate) fn new(parents: &[Option<usize>], offsets: &[DVec3], h: &HumanoidJoints) -> Self {
        // Roles of the driven joints; every other joint keeps its rest (identity) rotation.
        let mut roles = vec![Role::Follow; parents.len()];
        roles[h.hips] = Role::Root;
        roles[h.neck] = Role::Neck;
        roles[h.head] = Role::Head;
        for s in 0..2 {
            roles[h.up_leg[s]] = Role::Thigh(s);
            roles[h.leg[s]] = Role::Shin(s);
            roles[h.foot[s]] = Role::Foot(s);
            roles[h.arm[s]] = Role::Arm(s);
            roles[h.fore_arm[s]] = Role::ForeArm(s);
        }
        // Undriven joints whose parent turns with the body turn with it too (parents come
        // first, so one pass settles every chain); those under a foot take its axes.
        for j in 0..parents.len() {
            if let (Role::Follow, Some(p)) = (roles[j], parents[j]) {
                match roles[p] {
                    Role::Root | Role::BodyRigid => roles[j] = Role::BodyRigid,
                    Role::Foot(s) => roles[j] = Role::FootChild(s),
                    _ => {}
                }
            }
        }
        let joints: Vec<PlanJoint> = (0..parents.len())
            .map(|j| PlanJoint {
                parent: parents[j].unwrap_or(0),
                offset_m: offsets[j],
                role: roles[j],
            })
            .collect();
        let rest_frame = |rest_aim: DVec3| aim_frame(rest_aim, DVec3::Z);
        let rest_inv = |r: &DMat3| DQuat::from_mat3(r).normalize().conjugate();
        let legs = [0, 1].map(|s| {
            let (thigh, shin) = (offsets[h.leg[s]], offsets[h.foot[s]]);
            let (thigh_frame, shin_frame) = (rest_frame(thigh), rest_frame(shin));
            LegPlan {
                hip_offset_m: offsets[h.up_leg[s]],
                thigh_rest_m: thigh,
                shin_rest_m: shin,
                thigh_m: thigh.length(),
                shin_m: shin.length(),
                limb: TwoBoneLengths::new(thigh.length(), shin.length()),
                sole_y_m: offsets[h.toe_base[s]].y.min(0.0),
                roll: RollLeg {
                    leg_m: thigh.length() + shin.length(),
                    hip_to_sole_m: thigh.length() + shin.length()
                        - offsets[h.toe_base[s]].y.min(0.0),
                    limb: TwoBoneLengths::new(thigh.length(), shin.length()),
                    ball_foot_local_m: offsets[h.toe_base[s]],
                    heel_foot_local_m: heel_from_ball(offsets[h.toe_base[s]]),
                },
                thigh_rest_inv: rest_inv(&thigh_frame),
                shin_rest_inv: rest_inv(&shin_frame),
                // Equal up to the rounding of normalising the two offsets.
                same_rest: thigh_frame.abs_diff_eq(shin_frame, 1.0e-14),
                knee_axis: shin_frame.z_axis,
                knee_axis_x: [1.0, -1.0]
                    .into_iter()
                    .find(|&sign| shin_frame.z_axis.abs_diff_eq(DVec3::X * sign, 1.0e-14)),
            }
        });
        let standard = joints.len() == STANDARD_JOINTS
            && joints
                .iter()
                .zip(STANDARD_LAYOUT)
                .all(|(j, (role, parent))| j.role == role && j.parent == parent);
        Self {
            joints,
            legs,
            first_leg: usize::from(h.up_leg[1] < h.up_leg[0]),
            standard,
        }
    }
}

/// Rotations of a solved leg: [thigh world, shin world, shin local]. In the plane of the
/// hip-to-ankle `axis` and the bend direction the thigh is turned by `alpha` from the axis
/// toward the bend and the shin by `-beta`, with `cos alpha = a / u` and `cos beta = (d - a)
/// / l`: each bone's world rotation is the plane's frame, a turn about the plane normal by
/// that angle (its half angle from the sine and cosine by `tan(x / 2) = sin x / (1 + cos x)`,
/// no trigonometric call), and the bone's inverse rest frame. With equal rest frames the
/// knee's local rotation is a turn by `-(alpha + beta)` about the rest plane normal (half
/// angles added by the angle-sum formulas). This equals [`bone_rotation`] whenever the knee
/// lies ahead of the hip and the ankle ahead of the knee along the axis (checked, with a
/// margin); other legs (folded almost flat) take [`bone_rotation`].
fn leg_rotations(leg: &LegPlan, ik: &TwoBoneSolution, hip: DVec3, knee: DVec3) -> [DQuat; 3] {
    let (u, l) = (leg.thigh_m, leg.shin_m);
    let (a, h) = (ik.along_m, ik.off_axis_m);
    let b = ik.reach_m - a;
    if a > 1.0e-4 * u && b > 1.0e-4 * l {
        // The plane's frame: axis, bend direction, and their normal.
        let (axis, bend) = (ik.axis_world, ik.bend_dir_world);
        let plane = quat_from_axes(axis, bend, axis.cross(bend));
        // Half angles of alpha and beta: (sin, cos) proportional to (h, u + a), (h, l + b).
        let ka = 1.0 / (h * h + (u + a) * (u + a)).sqrt();
        let (sa, ca) = (h * ka, (u + a) * ka);
        let kb = 1.0 / (h * h + (l + b) * (l + b)).sqrt();
        let (sb, cb) = (h * kb, (l + b) * kb);
        let thigh = mul_z(plane, sa, ca) * leg.thigh_rest_inv;
        if leg.same_rest {
            // sin and cos of (alpha + beta) / 2.
            let (sg, cg) = (sa * cb + ca * sb, ca * cb - sa * sb);
            let k = leg.knee_axis * -sg;
            let knee_local = DQuat::from_xyzw(k.x, k.y, k.z, cg);
            let shin = match leg.knee_axis_x {
                // The product with a rotation about x only.
                Some(sign) => mul_x(thigh, -sg * sign, cg),
                None => thigh * knee_local,
            };
            [thigh, shin, knee_local]
        } else {
            let shin = mul_z(plane, -sb, cb) * leg.shin_rest_inv;
            [thigh, shin, thigh.conjugate() * shin]
        }
    } else {
        let ankle = ik.end_pos_world_m(hip);
        let thigh = bone_rotation(leg.thigh_rest_m, knee - hip, ik.bend_dir_world);
        let shin = bone_rotation(leg.shin_rest_m, ankle - knee, ik.bend_dir_world);
        [thigh, shin, thigh.conjugate() * shin]
    }
}

/// Foot orientation: sole normal `up`, toe toward heading (`sin_yaw`, `cos_yaw`) (0 = +Z)
/// made tangent. Returns the rotation and its axes as a matrix (side, unit normal, unit
/// toe).
#[inline(always)]
fn foot_frame(up: DVec3, sin_yaw: f64, cos_yaw: f64) -> (DQuat, DMat3) {
    let n = up.normalize_or(DVec3::Y);
    // (The heading direction is a unit vector.)
    let toe = perpendicular_toward_unit(n, DVec3::new(sin_yaw, 0.0, cos_yaw));
    let axes = DMat3::from_cols(n.cross(toe), n, toe);
    (DQuat::from_mat3(&axes), axes)
}

/// The level head's rotation: the body's heading about +Y, from its forward axis `fwd`
/// (world) without a trigonometric call: with `c + i s` the unit heading, the half-angle
/// rotation is proportional to `(s, 1 + c)`, or for headings beyond +-90 degrees, where
/// `1 + c` loses precision, to `(sign(s) (1 - c), |s|)`. `fallback_rad` when the body
/// points straight up or down.
fn level_rotation(fwd: DVec3, fallback_rad: f64) -> DQuat {
    let r2 = fwd.x * fwd.x + fwd.z * fwd.z;
    if r2 > 1.0e-12 {
        let r = r2.sqrt();
        let (s, w) = if fwd.z >= 0.0 {
            (fwd.x, r + fwd.z)
        } else {
            ((r - fwd.z).copysign(fwd.x), fwd.x.abs())
        };
        let k = 1.0 / (s * s + w * w).sqrt();
        DQuat::from_xyzw(0.0, s * k, 0.0, w * k)
    } else {
        DQuat::from_rotation_y(fallback_rad)
    }
}

/// `libm::sincos` of a half angle of the style, with that of the default style's arm
/// abduction ([`PoseStyle::default`]: arms held out 0.08 rad) precomputed: the style comes
/// with every call, and this is the only trigonometric call of the pose that depends on
/// nothing of the frame (the elbows' bend blends with the gait). The constant is libm's own
/// result, bit for bit (checked by a test).
#[inline]
fn style_sincos(half_angle_rad: f64) -> (f64, f64) {
    if half_angle_rad == DEFAULT_HALF_ABDUCTION.0 {
        (DEFAULT_HALF_ABDUCTION.1, DEFAULT_HALF_ABDUCTION.2)
    } else {
        libm::sincos(half_angle_rad)
    }
}

/// Half the default arm abduction (0.08 / 2 rad), and its `libm::sincos`.
const DEFAULT_HALF_ABDUCTION: (f64, f64, f64) = (0.04, 0.03998933418663416, 0.9992001066609779);

/// The frame's orientation, normalised, or why the frame cannot be posed.
fn check_frame(frame: &CharacterFrame) -> Result<DQuat, PoseError> {
    // One sum of every number the pose reads is finite unless one of them is not (or the sum
    // overflows): only then are they checked one by one, to name the field.
    let q = frame.orientation;
    let [f0, f1] = &frame.feet;
    let sum = frame.com_pos_world.element_sum()
        + (q.x + q.y + q.z + q.w)
        + frame.heading_rad
        + (f0.pos_world.element_sum() + f0.surface_normal.element_sum() + f0.yaw_rad)
        + (f1.pos_world.element_sum() + f1.surface_normal.element_sum() + f1.yaw_rad);
    if !sum.is_finite() {
        check_frame_fields(frame)?;
    }
    if q.length_squared() < 1.0e-12 {
        return Err(PoseError::NonFiniteFrame("orientation"));
    }
    Ok(q.normalize())
}

/// The first non-finite field of the frame, in the order [`check_frame`] reports them.
#[cold]
fn check_frame_fields(frame: &CharacterFrame) -> Result<(), PoseError> {
    let bad = PoseError::NonFiniteFrame;
    if !frame.com_pos_world.is_finite() {
        return Err(bad("com_pos_world"));
    }
    let q = frame.orientation;
    if !q.is_finite() || q.length_squared() < 1.0e-12 {
        return Err(bad("orientation"));
    }
    if !frame.heading_rad.is_finite() {
        return Err(bad("heading_rad"));
    }
    for foot in &frame.feet {
        if !foot.pos_world.is_finite() {
            return Err(bad("feet.pos_world"));
        }
        if !foot.surface_normal.is_finite() {
            return Err(bad("feet.surface_normal"));
        }
        if !foot.yaw_rad.is_finite() {
            return Err(bad("feet.yaw_rad"));
        }
    }
    Ok(())
}

/// Poses `skeleton` for one frame of the core. Stateless and deterministic: the same frame
/// gives bit-identical poses. Non-finite frames are a [`PoseError`]; IK never yields NaN.
pub fn pose_from_frame(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
) -> Result<Pose, PoseError> {
    let mut pose = Pose::default();
    pose_into(skeleton, frame, style, &mut pose)?;
    Ok(pose)
}

/// [`pose_from_frame`] into an existing pose, reusing its buffers: no allocation once the
/// pose has held this skeleton (for hosts that pose every frame). On error the pose's joint
/// lists are left empty.
pub fn pose_into(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
    pose: &mut Pose,
) -> Result<(), PoseError> {
    pose_with(skeleton, frame, style, &Carried::of(frame), pose)
}

/// What a pose takes from the frames before its own ([`crate::PoseHistory`]); for a frame
/// posed on its own, [`Carried::of`] it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Carried {
    /// The share of the way from walking to running (`gait_blend.rs`), 0-1.
    pub running_weight: f64,
    /// Added to each foot's contact point (a swing foot's lift-off being eased out), world,
    /// m.
    pub foot_offset_m: [DVec3; 2],
    /// Each foot's lift-off being eased out.
    pub lift: [Option<crate::pose_history::Lift>; 2],
    /// The height of the ground a foot being eased out left, world y, m: its ball and heel
    /// keep above it.
    pub swing_floor_y_m: [Option<f64>; 2],
    /// The pitch a swinging foot may take this frame, rad (lowest, highest): within a step of
    /// the last frame's.
    pub swing_pitch_bounds_rad: [Option<(f64, f64)>; 2],
    /// The largest interior knee angle a swinging leg may take this frame, rad (within a step
    /// of the last frame's).
    pub swing_knee_most_interior_rad: [Option<f64>; 2],
    /// The smallest interior knee angle a swinging leg may take this frame, rad (within a
    /// step of the last frame's).
    pub swing_knee_least_interior_rad: [Option<f64>; 2],
    /// The height of the ground a swinging foot left, world y, m: the knee's fold limit keeps
    /// at least half the core's foot's height above it.
    pub swing_ground_y_m: [Option<f64>; 2],
}

impl Carried {
    /// A frame on its own: its own walk-run weight, no offsets.
    pub(crate) fn of(frame: &CharacterFrame) -> Self {
        Self {
            running_weight: running_weight(frame),
            foot_offset_m: [DVec3::ZERO; 2],
            lift: [None; 2],
            swing_floor_y_m: [None; 2],
            swing_pitch_bounds_rad: [None; 2],
            swing_knee_most_interior_rad: [None; 2],
            swing_knee_least_interior_rad: [None; 2],
            swing_ground_y_m: [None; 2],
        }
    }
}

/// [`pose_into`] with what `carried` brings from the frames before.
pub(crate) fn pose_with(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
    carried: &Carried,
    pose: &mut Pose,
) -> Result<(), PoseError> {
    let result = pose_into_buffers(skeleton, frame, style, carried, pose);
    if result.is_err() {
        pose.local_rotations.clear();
        pose.world.clear();
    }
    result
}

/// What the joint pass needs, computed before it: the body, the head and neck, the legs'
/// positions and rotations, the arms' local rotations.
/// (By reference where the values already sit in arrays, so that building it copies little.)
struct Drivers<'a> {
    com: DVec3,
    body: DQuat,
    body_m: &'a DMat3,
    neck_q: DQuat,
    neck_local: DQuat,
    head_q: DQuat,
    hip: &'a [DVec3; 2],
    knee: &'a [DVec3; 2],
    ankle: &'a [DVec3; 2],
    /// Per side: [thigh world, shin world, shin local].
    bones: &'a [[DQuat; 3]; 2],
    foot: &'a [DQuat; 2],
    /// The feet's rotations as matrices (their axes).
    foot_m: &'a [DMat3; 2],
    /// The toes' world rotations (the foot's before a heel rise: the toes stay on the ground)
    /// and their local rotations under the foot (the heel rise undone).
    toe: &'a [DQuat; 2],
    toe_local: &'a [DQuat; 2],
    arm_local: &'a [DQuat; 2],
    /// The upper arms' world rotations (their parents turn with the body).
    arm_world: &'a [DQuat; 2],
    fore_local: &'a [DQuat; 2],
}

/// Joint count of the default humanoid ([`crate::RawSkeleton::humanoid`]).
const STANDARD_JOINTS: usize = 21;

/// The default humanoid's joints in order: role and parent index.
const STANDARD_LAYOUT: [(Role, usize); STANDARD_JOINTS] = [
    (Role::Root, 0),
    (Role::BodyRigid, 0),
    (Role::BodyRigid, 1),
    (Role::Neck, 2),
    (Role::Head, 3),
    (Role::BodyRigid, 2),
    (Role::Arm(0), 5),
    (Role::ForeArm(0), 6),
    (Role::Follow, 7),
    (Role::BodyRigid, 2),
    (Role::Arm(1), 9),
    (Role::ForeArm(1), 10),
    (Role::Follow, 11),
    (Role::Thigh(0), 0),
    (Role::Shin(0), 13),
    (Role::Foot(0), 14),
    (Role::FootChild(0), 15),
    (Role::Thigh(1), 0),
    (Role::Shin(1), 17),
    (Role::Foot(1), 18),
    (Role::FootChild(1), 19),
];

impl Drivers<'_> {
    /// World transform and local rotation of a joint of `role` under `parent` (already
    /// placed) at rest offset `offset`. A joint whose world rotation is prescribed gets
    /// local = parent^-1 * world, one whose local rotation is prescribed gets world =
    /// parent * local.
    #[inline(always)]
    fn place(&self, role: Role, parent: &JointTransform, offset: DVec3) -> (JointTransform, DQuat) {
        let at = |pos: DVec3, rot: DQuat| JointTransform {
            translation_m: pos,
            rotation: rot,
        };
        match role {
            Role::Root => (at(self.com, self.body), self.body),
            Role::BodyRigid => (
                at(parent.translation_m + *self.body_m * offset, self.body),
                DQuat::IDENTITY,
            ),
            Role::Follow => (
                at(
                    parent.translation_m + rotate(parent.rotation, offset),
                    parent.rotation,
                ),
                DQuat::IDENTITY,
            ),
            Role::Neck => (
                at(parent.translation_m + *self.body_m * offset, self.neck_q),
                self.neck_local,
            ),
            Role::Head => (
                at(
                    parent.translation_m + rotate(parent.rotation, offset),
                    self.head_q,
                ),
                self.neck_local,
            ),
            Role::Thigh(s) => (
                at(self.hip[s], self.bones[s][0]),
                self.body.conjugate() * self.bones[s][0],
            ),
            Role::Shin(s) => (at(self.knee[s], self.bones[s][1]), self.bones[s][2]),
            Role::Foot(s) => (
                at(self.ankle[s], self.foot[s]),
                self.bones[s][1].conjugate() * self.foot[s],
            ),
            Role::FootChild(s) => (
                at(self.ankle[s] + self.foot_m[s] * offset, self.toe[s]),
                self.toe_local[s],
            ),
            Role::Arm(s) => (
                at(
                    parent.translation_m + *self.body_m * offset,
                    self.arm_world[s],
                ),
                self.arm_local[s],
            ),
            Role::ForeArm(s) => {
                let f = self.fore_local[s];
                (
                    at(
                        parent.translation_m + rotate(parent.rotation, offset),
                        mul_x(parent.rotation, f.x, f.w),
                    ),
                    f,
                )
            }
        }
    }

    /// [`Self::place`] for every joint of the default humanoid's layout
    /// ([`STANDARD_LAYOUT`]), unrolled: roles and parents are constants.
    #[inline(always)]
    fn place_standard(
        &self,
        joints: &[PlanJoint; STANDARD_JOINTS],
        world: &mut [JointTransform; STANDARD_JOINTS],
        local: &mut [DQuat; STANDARD_JOINTS],
    ) {
        macro_rules! place {
            ($($j:literal)*) => {$(
                let (role, parent) = STANDARD_LAYOUT[$j];
                let (t, q) = self.place(role, &world[parent], joints[$j].offset_m);
                world[$j] = t;
                local[$j] = q;
            )*};
        }
        place!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20);
    }
}

/// The body of [`pose_into`]. Everything that does not depend on the joint order is
/// computed first (feet, legs, head, arms), then one pass over the joints in their
/// (parents-first) order places each joint from its parent. The rotations are built
/// algebraically (frames from orthonormal axes, half angles from sines and cosines); the
/// trigonometric calls left are listed in the module's description.
fn pose_into_buffers(
    skeleton: &Skeleton,
    frame: &CharacterFrame,
    style: &PoseStyle,
    carried: &Carried,
    pose: &mut Pose,
) -> Result<(), PoseError> {
    let core_body = check_frame(frame)?;
    let plan = skeleton.pose_plan();
    let com = frame.com_pos_world;
    // Walking or running, blended by the speed: the elbows, the lean and the foot's roll.
    let (running, moving) = (carried.running_weight, moving_weight(frame));
    // The feet's contact points, with the offsets carried (none in stance).
    let mut foot_pos = [
        frame.feet[0].pos_world + carried.foot_offset_m[0],
        frame.feet[1].pos_world + carried.foot_offset_m[1],
    ];
    // The pelvis and trunk lean forward about the body's side axis (the hip joints lie on
    // it, so the legs' attachments stay where the core has them).
    let lean = style.trunk_lean_scale
        * (WALKING_LEAN_RAD + running * (RUNNING_LEAN_RAD - WALKING_LEAN_RAD));
    let (sin_lean, cos_lean) = libm::sincos(0.5 * lean);
    let body = mul_x(core_body, sin_lean, cos_lean).normalize();
    // The body rotation as a matrix: most joints and every body-frame vector use it (the
    // core's own for the heading and the legs' pitches, which the lean leaves as they are).
    let body_m = DMat3::from_quat(body);
    let core_body_m = DMat3::from_quat(core_body);

    // Foot orientations (two feet with the same yaw share its sine and cosine) and ankle
    // targets: the sole point under the ankle sits on the core's contact point.
    // (A swinging foot turns toward the heading over the swing, `swing_yaw.rs`.)
    let yaw = [foot_yaw_rad(frame, 0), foot_yaw_rad(frame, 1)];
    let sc0 = libm::sincos(yaw[0]);
    let sc1 = if yaw[1] == yaw[0] {
        sc0
    } else {
        libm::sincos(yaw[1])
    };
    let mut foot = [DQuat::IDENTITY; 2];
    let mut foot_m = [DMat3::IDENTITY; 2];
    (foot[0], foot_m[0]) = foot_frame(frame.feet[0].surface_normal, sc0.0, sc0.1);
    (foot[1], foot_m[1]) = foot_frame(frame.feet[1].surface_normal, sc1.0, sc1.1);
    let mut ankle_target = [
        foot_pos[0] - foot_m[0].y_axis * plan.legs[0].sole_y_m,
        foot_pos[1] - foot_m[1].y_axis * plan.legs[1].sole_y_m,
    ];

    // Hip joints (children of the pelvis); their IK inputs must be finite (they are unless
    // the coordinates overflow), checked in joint order like the job's validation.
    let hip = [
        com + body_m * plan.legs[0].hip_offset_m,
        com + body_m * plan.legs[1].hip_offset_m,
    ];
    // (One sum is checked first: finite unless one of them is not, or the sum overflows.)
    let sum = hip[0] + hip[1] + ankle_target[0] + ankle_target[1];
    if !sum.is_finite() {
        for s in [plan.first_leg, 1 - plan.first_leg] {
            if !hip[s].is_finite() {
                return Err(IkError::NonFinite("start_pos_world_m").into());
            }
            if !ankle_target[s].is_finite() {
                return Err(IkError::NonFinite("target_pos_world_m").into());
            }
        }
    }

    // The foot's roll: toe up on the heel well ahead of the hip, flat, heel up on the ball
    // behind it (the toes stay level under a raised heel, turn with a raised toe).
    let mut toe = foot;
    let mut toe_local = [DQuat::IDENTITY; 2];
    let mut heel_rise = [0.0; 2];
    for s in 0..2 {
        let fold = swing_fold(
            frame.feet[s].contact == FootContact::Stance,
            // (The leg to the offset foot: at lift-off the stance leg's length.)
            if carried.foot_offset_m[s] == DVec3::ZERO {
                frame.feet[s].leg_length_m
            } else {
                (foot_pos[s] - frame.feet[s].hip_pos_world).length()
            },
            frame.leg_rest_length_m,
        );
        let leg = &plan.legs[s].roll;
        let mut roll = foot_roll(
            leg,
            hip[s],
            ankle_target[s],
            &foot_m[s],
            running,
            moving,
            fold,
        );
        // A swinging foot turns no faster than the history allows (it touches nothing).
        if let Some((lo, hi)) = carried.swing_pitch_bounds_rad[s] {
            let pitch = roll.pitch_rad.clamp(lo, hi);
            if pitch != roll.pitch_rad {
                roll.pitch_rad = pitch;
                roll.ankle_world_m =
                    rolled_ankle(leg, ankle_target[s], &foot_m[s], pitch, running, fold);
            }
        }
        if roll.pitch_rad != 0.0 {
            let (sin, cos) = libm::sincos(0.5 * roll.pitch_rad);
            let pitch = DQuat::from_xyzw(sin, 0.0, 0.0, cos);
            foot[s] = (foot[s] * pitch).normalize();
            foot_m[s] = DMat3::from_quat(foot[s]);
            if roll.pitch_rad > 0.0 {
                toe_local[s] = pitch.conjugate();
            } else {
                toe[s] = foot[s];
            }
            ankle_target[s] = roll.ankle_world_m;
            heel_rise[s] = roll.pitch_rad;
        }
        // A foot whose lift-off is being eased out keeps its ball and heel above the ground
        // it left (the ease holds the foot down while the core's swing rises).
        if let Some(floor_y) = carried.swing_floor_y_m[s] {
            let roll = &plan.legs[s].roll;
            let lowest = (foot_m[s] * roll.ball_foot_local_m)
                .y
                .min((foot_m[s] * roll.heel_foot_local_m).y)
                + ankle_target[s].y;
            if lowest < floor_y {
                ankle_target[s].y += floor_y - lowest;
                foot_pos[s].y += floor_y - lowest;
            }
        }
    }

    // Leg IK from each hip joint to its ankle target, knee toward the toes; the knee and
    // ankle positions and the thigh and shin rotations follow from the solution.
    let mut knee = [DVec3::ZERO; 2];
    let mut ankle = [DVec3::ZERO; 2];
    let mut bones = [[DQuat::IDENTITY; 3]; 2];
    for s in 0..2 {
        let leg = &plan.legs[s];
        let toe = foot_m[s].z_axis;
        // The target drawn in softly near the full reach; the toe direction (the pole) is a
        // unit vector.
        let (mut target, clamped) = soften_reach(hip[s], ankle_target[s], &leg.limb);
        // A swinging leg straightens no faster than the history allows: the foot is drawn in
        // toward the hip, and its contact point with it (it touches nothing).
        if let Some(most) = carried.swing_knee_most_interior_rad[s] {
            let (u, l) = (leg.thigh_m, leg.shin_m);
            let reach = (u * u + l * l - 2.0 * u * l * libm::cos(most.min(PI))).sqrt();
            let to_target = target - hip[s];
            let d = to_target.length();
            if d > reach {
                target = hip[s] + to_target * (reach / d);
                foot_pos[s] += target - ankle_target[s];
                ankle_target[s] = target;
            }
        }
        // and folds no faster: the foot is pushed out from the hip.
        if let Some(least) = carried.swing_knee_least_interior_rad[s] {
            let (u, l) = (leg.thigh_m, leg.shin_m);
            let reach = (u * u + l * l - 2.0 * u * l * libm::cos(least.max(0.0))).sqrt();
            let to_target = target - hip[s];
            let d = to_target.length();
            if d < reach && d > 1.0e-9 {
                let mut pushed = hip[s] + to_target * (reach / d);
                if let Some(ground_y) = carried.swing_ground_y_m[s] {
                    // (At most half the way down to the ground the foot left.)
                    let lowest = target.y - 0.5 * (foot_pos[s].y - ground_y).max(0.0);
                    if pushed.y < lowest && target.y > pushed.y {
                        pushed = target
                            + (pushed - target) * ((target.y - lowest) / (target.y - pushed.y));
                    }
                }
                target = pushed;
                foot_pos[s] += target - ankle_target[s];
                ankle_target[s] = target;
            }
        }
        let ik = solve_two_bone(hip[s], target, toe, true, &leg.limb);
        knee[s] = ik.mid_pos_world_m(hip[s]);
        ankle[s] = ik.end_pos_world_m(hip[s]);
        pose.legs[s] = LegIkReport {
            ankle_target_world_m: ankle_target[s],
            reach_error_m: (ankle[s] - ankle_target[s]).length(),
            knee_interior_angle_rad: libm::acos(ik.cos_mid),
            clamped,
            heel_rise_rad: heel_rise[s],
            contact_world_m: foot_pos[s],
        };
        bones[s] = leg_rotations(leg, &ik, hip[s], knee[s]);
    }
    pose.ik_clamped_count = u32::from(pose.legs[0].clamped) + u32::from(pose.legs[1].clamped);

    // The level head: body yaw only, blended toward the chest by the style weight (fully
    // level by default: no slerp). The neck is halfway between the chest (the body) and the
    // head: the normalised sum of the two on the same hemisphere is their slerp at 1/2.
    let level = level_rotation(core_body_m.z_axis, frame.heading_rad);
    let weight = style.head_level_weight.clamp(0.0, 1.0);
    let (head_q, mut chest_to_head) = if weight == 1.0 {
        // The head is the level rotation (y only); on the body's hemisphere, as slerp has it.
        let head = if body.dot(level) < 0.0 { -level } else { level };
        (head, mul_y(body.conjugate(), head.y, head.w))
    } else {
        let head = body.slerp(level, weight);
        (head, body.conjugate() * head)
    };
    // The neck's local rotation is the half of the chest-to-head rotation m (normalise 1 + m
    // with m on the identity's hemisphere), and so is the head's local rotation.
    if chest_to_head.w < 0.0 {
        chest_to_head = -chest_to_head;
    }
    let neck_local = DQuat::from_xyzw(
        chest_to_head.x,
        chest_to_head.y,
        chest_to_head.z,
        1.0 + chest_to_head.w,
    )
    .normalize();
    let neck_q = if body.dot(head_q) < 0.0 {
        (body - head_q).normalize()
    } else {
        (body + head_q).normalize()
    };

    // Arms: each upper arm pitches against the opposite leg (foot ahead of the hip in the
    // body frame > 0), held slightly out; the elbow bends more as the arm swings forward.
    // Local rotations Rz(out) Rx(-pitch) and Rx(-(elbow + pitch / 2)) from the half angles'
    // sines and cosines (the forearm's by the half-angle and angle-sum formulas).
    let (sin_out, cos_out) = style_sincos(style.arm_abduction_rad * 0.5);
    let elbow_bend =
        style.elbow_bend_rad + running * (style.running_elbow_bend_rad - style.elbow_bend_rad);
    let mut arm_local = [DQuat::IDENTITY; 2];
    let mut arm_world = [DQuat::IDENTITY; 2];
    let mut fore_local = [DQuat::IDENTITY; 2];
    for s in 0..2 {
        let o = 1 - s;
        // (The leg's pitch in the core's body frame: the lean does not swing the arms.)
        let rel = core_body_m.transpose() * (foot_pos[o] - com) - plan.legs[o].hip_offset_m;
        // atan2(z, x) with x > 0 is atan(z / x) (libm's atan2 computes just that).
        let pitch = style.arm_swing_gain * libm::atan(rel.z / (-rel.y).max(1.0e-6));
        // sin and cos of -pitch / 2.
        let (sp, cp) = libm::sincos(-pitch * 0.5);
        let sz = if s == 0 { sin_out } else { -sin_out };
        arm_local[s] = DQuat::from_xyzw(cos_out * sp, sz * sp, sz * cp, cos_out * cp);
        // body * Rz(out) * Rx(-pitch), as two single-axis products.
        arm_world[s] = mul_x(mul_z(body, sz, cos_out), sp, cp);
        let (sf, cf) = libm::sincos(-(elbow_bend + 0.5 * pitch.max(0.0)) * 0.5);
        fore_local[s] = DQuat::from_xyzw(sf, 0.0, 0.0, cf);
    }

    // The joint lists, resized only when the skeleton changed.
    let n = plan.joints.len();
    if pose.world.len() != n {
        let rest = JointTransform {
            translation_m: com,
            rotation: body,
        };
        pose.world.resize(n, rest);
    }
    if pose.local_rotations.len() != n {
        pose.local_rotations.resize(n, DQuat::IDENTITY);
    }
    let world = &mut pose.world[..n];
    let local = &mut pose.local_rotations[..n];

    // Forward kinematics in joint order: each joint's parent is already placed. The default
    // humanoid's layout is placed by straight-line code (joint indices known), any other
    // skeleton by the loop over its table.
    let drivers = Drivers {
        com,
        body,
        body_m: &body_m,
        neck_q,
        neck_local,
        head_q,
        hip: &hip,
        knee: &knee,
        ankle: &ankle,
        bones: &bones,
        foot: &foot,
        foot_m: &foot_m,
        toe: &toe,
        toe_local: &toe_local,
        arm_local: &arm_local,
        arm_world: &arm_world,
        fore_local: &fore_local,
    };
    let placed = plan.standard
        && match (
            <&mut [JointTransform; STANDARD_JOINTS]>::try_from(&mut *world),
            <&mut [DQuat; STANDARD_JOINTS]>::try_from(&mut *local),
            <&[PlanJoint; STANDARD_JOINTS]>::try_from(&plan.joints[..]),
        ) {
            (Ok(w), Ok(l), Ok(pj)) => {
                drivers.place_standard(pj, w, l);
                true
            }
            // Unreachable: a standard plan has the standard joint count.
            _ => false,
        };
    if !placed {
        for (j, pj) in plan.joints.iter().enumerate() {
            let (t, q) = drivers.place(pj.role, &world[pj.parent], pj.offset_m);
            world[j] = t;
            local[j] = q;
        }
    }
    // Down (falling, lying, getting up): the limbs and head of `fall_pose.rs`.
    if frame.controller.state.is_down() {
        crate::fall_pose::pose_down(skeleton, frame, pose);
    }
    pose.root_translation_world_m = com;
    Ok(())
}

impl Pose {
    /// World-space 4x4 matrix of each joint, column-major f32 (three.js `Matrix4.fromArray`,
    /// WebGL uniforms).
    pub fn world_matrices_f32(&self) -> Vec<[f32; 16]> {
        self.world
            .iter()
            .map(|t| {
                glam::DMat4::from_rotation_translation(t.rotation, t.translation_m)
                    .as_mat4()
                    .to_cols_array()
            })
            .collect()
    }

    /// World position of the sole point under the ankle of side 0 = left, 1 = right, m:
    /// where the pose puts the core's foot contact point.
    pub fn sole_world_m(&self, skeleton: &Skeleton, side: usize) -> DVec3 {
        let foot = &self.world[skeleton.humanoid_joints().foot[side & 1]];
        foot.translation_m + foot.rotation * skeleton.sole_offset_foot_local_m(side)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use footwork_core::{FootContact, FootFrame, GaitPhase, SupportBody};

    #[test]
    fn pose_into_matches_pose_from_frame_and_reuses_its_buffers() {
        let (skeleton, frame) = (Skeleton::humanoid(1.0).unwrap(), standing_frame(0.95));
        let style = PoseStyle::default();
        let fresh = pose_from_frame(&skeleton, &frame, &style).unwrap();
        let mut reused = pose_from_frame(&skeleton, &frame, &style).unwrap();
        let (a, b) = (reused.local_rotations.as_ptr(), reused.world.as_ptr());
        pose_into(&skeleton, &frame, &style, &mut reused).unwrap();
        assert_eq!(reused.local_rotations, fresh.local_rotations);
        assert_eq!(reused.world, fresh.world);
        assert_eq!(reused.local_rotations.as_ptr(), a, "no new allocation");
        assert_eq!(reused.world.as_ptr(), b, "no new allocation");
    }

    fn foot(pos: DVec3) -> FootFrame {
        FootFrame {
            pos_world: pos,
            hip_pos_world: DVec3::ZERO,
            contact: FootContact::Stance,
            slipping: false,
            support: SupportBody::Ground,
            surface_normal: DVec3::Y,
            yaw_rad: 0.0,
            leg_length_m: 1.0,
            impulse_n_s: DVec3::ZERO,
        }
    }

    pub(crate) fn standing_frame(com_y: f64) -> CharacterFrame {
        CharacterFrame {
            time_s: 0.0,
            com_pos_world: DVec3::new(0.0, com_y, 0.0),
            com_vel_world: DVec3::ZERO,
            orientation: DQuat::IDENTITY,
            ang_vel_world: DVec3::ZERO,
            feet: [
                foot(DVec3::new(0.1, 0.0, 0.0)),
                foot(DVec3::new(-0.1, 0.0, 0.0)),
            ],
            phase: GaitPhase::Standing,
            gait: footwork_core::Gait::Standing,
            heading_rad: 0.0,
            leg_rest_length_m: 1.0,
            steps: 0,
            slips: 0,
            fall_time_s: None,
            controller: Default::default(),
        }
    }

    #[test]
    fn a_trailing_foot_beyond_the_legs_reach_rises_on_its_ball_with_the_toes_down() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let h = *skeleton.humanoid_joints();
        let style = PoseStyle::default();
        let flat = pose_from_frame(&skeleton, &standing_frame(0.95), &style).unwrap();
        assert_eq!(flat.legs.map(|l| l.heel_rise_rad), [0.0, 0.0]);
        // The left foot 0.45 m behind a CoM at 0.95 m: the hip (0.85 m up) is 0.96 m from
        // the flat ankle, past the skeleton's leg.
        let mut frame = standing_frame(0.95);
        frame.feet[0].pos_world = DVec3::new(0.1, 0.0, -0.45);
        let pose = pose_from_frame(&skeleton, &frame, &style).unwrap();
        let leg = pose.legs[0];
        assert!(leg.heel_rise_rad > 0.05 && !leg.clamped, "{leg:?}");
        assert_eq!(pose.legs[1].heel_rise_rad, 0.0);
        // The ball stays where the flat foot has it, the toes flat on the ground.
        let toe = pose.world[h.toe_base[0]];
        let flat_ball =
            frame.feet[0].pos_world + DVec3::Z * skeleton.rest_offsets_m()[h.toe_base[0]].z;
        assert!(
            toe.translation_m.distance(flat_ball) < 1e-9,
            "{}",
            toe.translation_m
        );
        assert!(toe.rotation.angle_between(DQuat::IDENTITY) < 1e-9);
        // The ankle is the leg's reach (less the margin) from the hip: the smallest rise.
        let hip = pose.world[h.up_leg[0]].translation_m;
        let ankle = pose.world[h.foot[0]].translation_m;
        let offsets = skeleton.rest_offsets_m();
        let reach = offsets[h.leg[0]].length() + offsets[h.foot[0]].length();
        let d = hip.distance(ankle);
        assert!(
            (d - reach * (1.0 - crate::heel_rise::HEEL_RISE_REACH_MARGIN)).abs() < 1e-9,
            "{d} vs {reach}"
        );
        // A swinging foot rolls by the same rule (so the pose is continuous at lift-off): it
        // rises the same way, whatever the contact says.
        frame.feet[0].contact = FootContact::Swing;
        let swing = pose_from_frame(&skeleton, &frame, &style).unwrap();
        assert_eq!(swing.legs[0], leg);
    }

    #[test]
    fn a_flat_foot_under_the_hip_beyond_the_legs_reach_stands_on_its_ball() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let h = *skeleton.humanoid_joints();
        let style = PoseStyle::default();
        // The CoM 1.5 cm higher than the straight leg reaches (the hips 0.1 m below it): the
        // flat feet right under the hips are out of reach.
        let reach = skeleton.thigh_length_m(0) + skeleton.shin_length_m(0);
        let ankle_h = -skeleton.sole_offset_foot_local_m(0).y;
        let hip_y = skeleton.rest_offsets_m()[h.up_leg[0]].y;
        let mut frame = standing_frame(reach + ankle_h - hip_y + 0.015);
        for (s, x) in [(0, 0.1), (1, -0.1)] {
            frame.feet[s].pos_world = DVec3::new(x, 0.0, 0.0);
        }
        for forward_m in [0.0, 0.03, -0.2] {
            for foot in &mut frame.feet {
                foot.pos_world.z = forward_m;
            }
            let pose = pose_from_frame(&skeleton, &frame, &style).unwrap();
            for s in 0..2 {
                let leg = pose.legs[s];
                assert!(
                    leg.heel_rise_rad > 0.05 && !leg.clamped,
                    "{forward_m}: {leg:?}"
                );
                // The ball within the soft straightening's last 0.07% of the reach of where the
                // flat foot has it (0.1% allowed).
                let flat_ball =
                    frame.feet[s].pos_world + DVec3::Z * skeleton.rest_offsets_m()[h.toe_base[s]].z;
                let ball = pose.world[h.toe_base[s]].translation_m;
                assert!(
                    ball.distance(flat_ball) < 0.001 * reach,
                    "{forward_m}: {ball}"
                );
            }
        }
    }

    fn knee_angle(skeleton: &Skeleton, pose: &Pose, s: usize) -> f64 {
        let h = skeleton.humanoid_joints();
        let hip = pose.world[h.up_leg[s]].translation_m;
        let knee = pose.world[h.leg[s]].translation_m;
        let ankle = pose.world[h.foot[s]].translation_m;
        let (a, b) = (hip - knee, ankle - knee);
        libm::acos((a.dot(b) / (a.length() * b.length())).clamp(-1.0, 1.0))
    }

    #[test]
    fn foot_at_nine_tenths_of_the_leg_bends_the_knee_by_the_law_of_cosines() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let (u, l) = (skeleton.thigh_length_m(0), skeleton.shin_length_m(0));
        let ankle_h = -skeleton.sole_offset_foot_local_m(0).y;
        // Hip-to-ankle distance 0.9 (u + l), straight below the hip.
        let d = 0.9 * (u + l);
        let frame = standing_frame(d + ankle_h);
        let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
        let expected = libm::acos((u * u + l * l - d * d) / (2.0 * u * l));
        for s in 0..2 {
            assert!(
                (knee_angle(&skeleton, &pose, s) - expected)
                    .abs()
                    .to_degrees()
                    < 0.1
            );
            assert!(
                pose.sole_world_m(&skeleton, s)
                    .distance(frame.feet[s].pos_world)
                    < 1e-9
            );
            // The knee bends forward (+Z, the character faces +Z).
            assert!(
                pose.world[skeleton.humanoid_joints().leg[s]]
                    .translation_m
                    .z
                    > 0.05
            );
        }
        assert_eq!(pose.ik_clamped_count, 0);
    }

    #[test]
    fn a_shorter_leg_shows_as_a_more_bent_knee() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let tall = pose_from_frame(&skeleton, &standing_frame(1.0), &PoseStyle::default()).unwrap();
        let low = pose_from_frame(&skeleton, &standing_frame(0.8), &PoseStyle::default()).unwrap();
        assert!(knee_angle(&skeleton, &low, 0) < knee_angle(&skeleton, &tall, 0) - 0.3);
    }

    #[test]
    fn out_of_reach_feet_are_clamped_and_counted_without_nan() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let mut frame = standing_frame(3.0);
        // Right ankle target on the right hip joint: zero distance.
        let ankle_h = -skeleton.sole_offset_foot_local_m(1).y;
        frame.feet[1].pos_world = DVec3::new(-0.1, 3.0 - ankle_h, 0.0);
        let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
        assert_eq!(pose.ik_clamped_count, 2);
        assert!(pose.legs[0].clamped && pose.legs[0].reach_error_m > 1.0);
        assert!(pose
            .world
            .iter()
            .all(|t| t.translation_m.is_finite() && t.rotation.is_finite()));
    }

    #[test]
    fn feet_follow_the_surface_normal_and_yaw_and_the_head_stays_level() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let h = *skeleton.humanoid_joints();
        let mut frame = standing_frame(0.97);
        let normal = DVec3::new(0.0, 1.0, -0.2).normalize();
        frame.feet[0].surface_normal = normal;
        frame.feet[0].yaw_rad = 0.3;
        frame.orientation = DQuat::from_rotation_y(0.3) * DQuat::from_rotation_x(0.2);
        let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
        let foot = pose.world[h.foot[0]].rotation;
        assert!((foot * DVec3::Y).distance(normal) < 1e-9);
        let toe = foot * DVec3::Z;
        assert!(toe.dot(normal).abs() < 1e-9);
        assert!((libm::atan2(toe.x, toe.z) - 0.3).abs() < 0.05);
        let head = pose.world[h.head].rotation;
        assert!((head * DVec3::Y).distance(DVec3::Y) < 1e-9);
        // The pelvis is the body leaned forward about its side axis by the walking lean.
        let lean = crate::gait_blend::WALKING_LEAN_RAD;
        let leaned = frame.orientation * DQuat::from_rotation_x(lean);
        assert!((pose.world[h.hips].rotation * DVec3::Y).distance(leaned * DVec3::Y) < 1e-9);
        let style = PoseStyle {
            trunk_lean_scale: 0.0,
            ..PoseStyle::default()
        };
        let upright = pose_from_frame(&skeleton, &frame, &style).unwrap();
        assert!(
            (upright.world[h.hips].rotation * DVec3::Y).distance(frame.orientation * DVec3::Y)
                < 1e-9
        );
    }

    #[test]
    fn arms_swing_against_the_legs() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let h = *skeleton.humanoid_joints();
        let mut frame = standing_frame(0.95);
        frame.feet[0].pos_world.z = 0.3; // left foot ahead
        frame.feet[1].pos_world.z = -0.3; // right foot behind
        let pose = pose_from_frame(&skeleton, &frame, &PoseStyle::default()).unwrap();
        let hand_z = |s: usize| pose.world[h.hand[s]].translation_m.z;
        assert!(
            hand_z(1) > 0.05 && hand_z(0) < -0.05,
            "{} {}",
            hand_z(0),
            hand_z(1)
        );
    }

    #[test]
    fn the_default_humanoid_takes_the_unrolled_joint_pass() {
        for leg in [1.0, 0.5, 1.7, 0.83] {
            let plan = Skeleton::humanoid(leg).unwrap().pose_plan().clone();
            assert!(plan.standard);
            // Straight thigh and shin at rest: the knee turns about the rest plane normal, -x.
            assert!(plan
                .legs
                .iter()
                .all(|l| l.same_rest && l.knee_axis_x == Some(-1.0)));
        }
        // Another joint order is posed by the table loop.
        let mut raw = crate::RawSkeleton::humanoid(1.0);
        raw.root.children.reverse();
        assert!(!Skeleton::build(&raw).unwrap().pose_plan().standard);
    }

    #[test]
    fn the_default_style_trigonometry_is_libms_bit_for_bit() {
        let d = PoseStyle::default();
        assert_eq!(DEFAULT_HALF_ABDUCTION.0, d.arm_abduction_rad * 0.5);
        let (x, s, c) = DEFAULT_HALF_ABDUCTION;
        let (ls, lc) = libm::sincos(x);
        assert_eq!((s.to_bits(), c.to_bits()), (ls.to_bits(), lc.to_bits()));
        assert_eq!(style_sincos(x), (ls, lc));
        assert_eq!(style_sincos(0.3), libm::sincos(0.3));
    }

    #[test]
    fn each_non_finite_field_is_named_and_huge_finite_frames_are_no_error() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let style = PoseStyle::default();
        type Spoil = fn(&mut CharacterFrame);
        let cases: [(&str, Spoil); 7] = [
            ("com_pos_world", |f| f.com_pos_world.y = f64::INFINITY),
            ("orientation", |f| f.orientation.w = f64::NAN),
            ("orientation", |f| {
                f.orientation = DQuat::from_xyzw(0.0, 0.0, 0.0, 1e-7)
            }),
            ("heading_rad", |f| f.heading_rad = f64::NEG_INFINITY),
            ("feet.pos_world", |f| f.feet[1].pos_world.z = f64::NAN),
            ("feet.surface_normal", |f| {
                f.feet[0].surface_normal.x = f64::INFINITY
            }),
            ("feet.yaw_rad", |f| f.feet[1].yaw_rad = f64::NAN),
        ];
        for (field, spoil) in cases {
            let mut frame = standing_frame(0.95);
            spoil(&mut frame);
            let mut pose = pose_from_frame(&skeleton, &standing_frame(0.9), &style).unwrap();
            assert_eq!(
                pose_into(&skeleton, &frame, &style, &mut pose),
                Err(PoseError::NonFiniteFrame(field))
            );
            assert!(pose.world.is_empty() && pose.local_rotations.is_empty());
        }
        // A zero orientation is reported before a later non-finite field.
        let mut frame = standing_frame(0.95);
        frame.orientation = DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0);
        frame.heading_rad = f64::NAN;
        assert_eq!(
            pose_from_frame(&skeleton, &frame, &style),
            Err(PoseError::NonFiniteFrame("orientation"))
        );
        // Finite numbers whose sum overflows are no error.
        let mut frame = standing_frame(0.95);
        frame.heading_rad = f64::MAX;
        frame.feet[0].yaw_rad = f64::MAX;
        assert!(pose_from_frame(&skeleton, &frame, &style).is_ok());
    }

    #[test]
    fn non_finite_frames_are_errors() {
        let skeleton = Skeleton::humanoid(1.0).unwrap();
        let mut frame = standing_frame(1.0);
        frame.feet[1].pos_world.x = f64::NAN;
        assert_eq!(
            pose_from_frame(&skeleton, &frame, &PoseStyle::default()),
            Err(PoseError::NonFiniteFrame("feet.pos_world"))
        );
    }
}
