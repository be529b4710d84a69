//! Getting up: from how the body lies, a fixed sequence of stages, each a smooth move (a
//! smoothstep in time: no velocity at its ends, so the CoM's velocity is continuous from
//! stage to stage) between two key poses written in the lying place's frame; the hands,
//! knees and feet that bear weight in a stage have the same place in its two keys, so they
//! stay where they were put. At the end the body stands as a character starts (init.rs):
//! the legs at rest length over the feet, still, upright; the standing balance takes over.
//!
//! Face down: hands under the shoulders (knees drawn in), push up to the hands and knees,
//! one foot forward, stand. Face up: sit up, turn onto a knee, stand. On a side: roll onto
//! the front (moving sideways where rolled in place the trunk would meet the surface: a
//! stair's next riser), then as face down. Sitting: sit up straight, then as face up.

use glam::{DQuat, DVec3};

use super::{GetUpStage, LyingPose};
use crate::body::{quat_from_heading, quat_from_rotation_vector};
use crate::character::controller::Transition;
use crate::character::state::{
    Foot, FootContact, Gait, GaitPhase, GovernedCommand, Side, SupportBody,
};
use crate::character::{Character, StepContext};

/// A key pose in the lying place's frame, in leg rest lengths: `[u, up]` for the pelvis
/// (its height over the surface under it) and its lateral place apart, `[u, lateral]` for
/// the contact points (on the surface), lateral positive to the left; the trunk's pitch (0 upright, +90 degrees lying
/// face down with the head along `u`, -90 face up with the head away from `u`) and its
/// roll about its long axis (-90 degrees on the left side, +90 on the right), degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Key {
    pub pelvis: [f64; 2],
    /// The pelvis's sideways place, along the lying place's left, in leg lengths.
    pub pelvis_lateral: f64,
    pub pitch_deg: f64,
    pub roll_deg: f64,
    pub hands: [[f64; 2]; 2],
    pub knees: [[f64; 2]; 2],
    pub feet: [[f64; 2]; 2],
}

/// Which contacts bear weight through a stage (left, right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Loads {
    pub hands: [bool; 2],
    pub knees: [bool; 2],
    pub feet: [bool; 2],
}

/// One stage: the key it ends at, its duration, and what bears weight through it.
#[derive(Debug, Clone, Copy)]
pub(super) struct StagePlan {
    pub end: Key,
    pub duration_s: f64,
    pub loads: Loads,
}

/// Height of the pelvis over the surface lying on the ground, in leg lengths: the chest's
/// half thickness (the default humanoid's chest radius, 0.13 l), so the trunk rests on it.
pub(super) const LYING_PELVIS_HEIGHT: f64 = 0.13;

/// How much higher the pelvis lies on a side than face down, in leg lengths: the lower
/// hip joint's offset and radius (0.1 + 0.065 l, the humanoid's) over the chest's 0.13 l,
/// so the pelvis rests on the lower hip.
const SIDE_LYING_LIFT: f64 = 0.1 + 0.065 - LYING_PELVIS_HEIGHT;

/// On a side, the trunk's long axis rises from the pelvis to the head by this angle, deg:
/// the shoulders stand out further than the hips (0.18 + 0.045 l against 0.1 + 0.065 l, the
/// humanoid's), so a body lying on its side rests on the lower shoulder and the lower hip
/// both, its spine bent sideways: asin(0.06 / 0.43) for the 0.43 l from the pelvis up to
/// the shoulder, 8 degrees.
const SIDE_LYING_BEND_DEG: f64 = 8.0;

/// Rolling from a side onto the front, the body may need no more lift off the lying
/// place's plane than this, in leg lengths ([`Character::roll_shift`]): 1 mm on a 1 m leg,
/// the roundings of a roll in place on flat ground or a slope.
const ROLL_LIFT_TOLERANCE: f64 = 0.001;

/// The step of the roll's sideways move, in leg lengths (1 cm on a 1 m leg).
const ROLL_SHIFT_STEP: f64 = 0.01;

/// The largest sideways move of a roll, in leg lengths: the face-down trunk's half width
/// (0.18 + 0.045 l) past a tread's middle on the shallowest common stairs (0.25 m).
const ROLL_SHIFT_MAX: f64 = 0.35;

/// Standing up, each foot's middle and the points this many foot widths either side of it
/// are on one height ([`Character::stand_shift`]).
const STAND_FOOT_MARGIN_WIDTHS: f64 = 0.25;

/// The points of a roll at which [`Character::roll_shift`] checks the body's lift.
const ROLL_SAMPLES: u32 = 60;

/// The points of a get-up stage at which its clearance lift is checked
/// ([`Character::stage_lift_ends_m`]).
const LIFT_SAMPLES: u32 = 40;

/// The pelvis over the knees on hands and knees, in leg lengths: the thigh (0.47 l) over a
/// knee's radius (0.05 l).
const KNEELING_PELVIS_HEIGHT: f64 = 0.52;

const NONE: Loads = Loads {
    hands: [false; 2],
    knees: [false; 2],
    feet: [false; 2],
};

/// The stages a get-up from `from` visits, in order.
pub(super) fn sequence(from: LyingPose) -> &'static [GetUpStage] {
    use GetUpStage::*;
    match from {
        LyingPose::FaceDown => &[PlaceHands, PushUp, Kneel, Stand],
        LyingPose::OnSide { .. } => &[Roll, PlaceHands, PushUp, Kneel, Stand],
        LyingPose::FaceUp | LyingPose::Sitting => &[SitUp, Kneel, Stand],
    }
}

/// Whether the lying place's `u` of `pose` is the way the head points (face down, on a
/// side) rather than the way the feet point (face up, sitting).
pub(super) fn forward_is_head(pose: LyingPose) -> bool {
    matches!(pose, LyingPose::FaceDown | LyingPose::OnSide { .. })
}

/// The key pose lying as `pose`, the first of its get-up. `hw` is half the stance width in
/// leg lengths.
pub(super) fn rest_key(pose: LyingPose, hw: f64) -> Key {
    let y = LYING_PELVIS_HEIGHT;
    match pose {
        LyingPose::FaceDown | LyingPose::OnSide { .. } => Key {
            pelvis: [0.0, y],
            pelvis_lateral: 0.0,
            pitch_deg: 90.0,
            roll_deg: match pose {
                LyingPose::OnSide { side: Side::Left } => -90.0,
                LyingPose::OnSide { side: Side::Right } => 90.0,
                _ => 0.0,
            },
            hands: [[0.30, 0.25], [0.30, -0.25]],
            knees: [[-0.47, hw], [-0.47, -hw]],
            feet: [[-0.97, hw], [-0.97, -hw]],
        },
        LyingPose::FaceUp => Key {
            pelvis: [0.0, y],
            pelvis_lateral: 0.0,
            pitch_deg: -90.0,
            roll_deg: 0.0,
            hands: [[0.0, 0.25], [0.0, -0.25]],
            knees: [[0.47, hw], [0.47, -hw]],
            feet: [[0.97, hw], [0.97, -hw]],
        },
        LyingPose::Sitting => Key {
            pelvis: [0.0, y],
            pelvis_lateral: 0.0,
            pitch_deg: -20.0,
            roll_deg: 0.0,
            hands: [[-0.2, 0.22], [-0.2, -0.22]],
            knees: [[0.45, hw], [0.45, -hw]],
            feet: [[0.95, hw], [0.95, -hw]],
        },
    }
}

/// The plan of `stage` of a get-up from `from`, starting at key `start`. `hw` is half the
/// stance width and `stand` the standing CoM height over the feet, in leg lengths.
pub(super) fn stage_plan(
    from: LyingPose,
    stage: GetUpStage,
    start: Key,
    hw: f64,
    stand: f64,
) -> StagePlan {
    let face_down = forward_is_head(from);
    match stage {
        // Onto the front: the body turns about its long axis; nothing moves on the ground.
        GetUpStage::Roll => StagePlan {
            end: Key {
                roll_deg: 0.0,
                ..start
            },
            duration_s: 0.6,
            loads: NONE,
        },
        // The body still on the ground: the hands come beside the shoulders (a push-up's
        // start: the forearms near upright, the elbows up; under the shoulders the arm would
        // fold flat, its elbow low beside it), the knees in.
        GetUpStage::PlaceHands => StagePlan {
            end: Key {
                pelvis: [-0.05, LYING_PELVIS_HEIGHT],
                hands: [[0.30, 0.30], [0.30, -0.30]],
                knees: [[-0.15, hw], [-0.15, -hw]],
                feet: [[-0.61, hw], [-0.61, -hw]],
                ..start
            },
            duration_s: 0.6,
            loads: NONE,
        },
        // Hands and knees push the pelvis up over the knees, the trunk level.
        GetUpStage::PushUp => StagePlan {
            end: Key {
                pelvis: [-0.15, KNEELING_PELVIS_HEIGHT],
                pitch_deg: 80.0,
                ..start
            },
            duration_s: 0.9,
            loads: Loads {
                hands: [true; 2],
                knees: [true; 2],
                feet: [false; 2],
            },
        },
        // Face up: the trunk comes up to sitting, the hands behind, the feet drawn in.
        GetUpStage::SitUp => StagePlan {
            end: Key {
                pelvis: [0.0, LYING_PELVIS_HEIGHT],
                pelvis_lateral: start.pelvis_lateral,
                pitch_deg: -15.0,
                roll_deg: 0.0,
                hands: [[-0.2, 0.22], [-0.2, -0.22]],
                knees: [[0.3, hw], [0.3, -hw]],
                feet: [[0.55, hw], [0.55, -hw]],
            },
            duration_s: if from == LyingPose::Sitting { 0.8 } else { 1.0 },
            loads: NONE,
        },
        // From hands and knees the left foot comes forward beside the hands' line, the trunk
        // rises; the right knee and foot carry it, the hands lift.
        GetUpStage::Kneel if face_down => StagePlan {
            end: Key {
                pelvis: [-0.10, 0.55],
                pitch_deg: 55.0,
                knees: [[0.05, hw], start.knees[1]],
                feet: [[0.30, hw], start.feet[1]],
                ..start
            },
            duration_s: 0.7,
            loads: Loads {
                hands: [false; 2],
                knees: [false, true],
                feet: [false, true],
            },
        },
        // From sitting: onto the right knee beside the pelvis, the left foot planted in
        // front carries the rise, the trunk leans forward over it.
        GetUpStage::Kneel => StagePlan {
            end: Key {
                pelvis: [0.3, KNEELING_PELVIS_HEIGHT],
                pitch_deg: 20.0,
                knees: [start.knees[0], [0.3, -hw]],
                feet: [start.feet[0], [-0.16, -hw]],
                ..start
            },
            duration_s: 1.0,
            loads: Loads {
                hands: [false; 2],
                knees: [false; 2],
                feet: [true, false],
            },
        },
        // Up over the forward (left) foot, the right foot brought alongside it.
        GetUpStage::Stand => {
            let front = start.feet[0][0];
            StagePlan {
                end: Key {
                    pelvis: [front, stand],
                    pitch_deg: 0.0,
                    roll_deg: 0.0,
                    feet: [start.feet[0], [front, -hw]],
                    ..start
                },
                duration_s: 1.1,
                loads: Loads {
                    hands: [false; 2],
                    knees: [false; 2],
                    feet: [true, false],
                },
            }
        }
    }
}

/// How much of the roll's sideways move ([`Character::roll_shift`]) the trunk has at
/// progress `s` of get-up stage `stage`: moving with the roll, kept face down and rising onto
/// the hands and knees (the contacts are placed about the lying place, under where the trunk
/// lay), back over the knees as a foot comes forward, none standing up.
fn trunk_shift_share(stage: GetUpStage, s: f64) -> f64 {
    match stage {
        GetUpStage::Roll => smoothstep(s),
        GetUpStage::PlaceHands | GetUpStage::PushUp => 1.0,
        GetUpStage::Kneel => 1.0 - smoothstep(s),
        GetUpStage::SitUp | GetUpStage::Stand => 0.0,
    }
}

/// For each foot (left, right), the index of the last stage of the get-up from `from`
/// that moves it (there it goes to where it stands).
fn last_foot_moves(from: LyingPose, hw: f64, stand: f64) -> [Option<usize>; 2] {
    let mut last = [None; 2];
    let mut start = rest_key(from, hw);
    for (k, &stage) in sequence(from).iter().enumerate() {
        let end = stage_plan(from, stage, start, hw, stand).end;
        for (i, slot) in last.iter_mut().enumerate() {
            if end.feet[i] != start.feet[i] {
                *slot = Some(k);
            }
        }
        start = end;
    }
    last
}

/// 3 s^2 - 2 s^3: from 0 to 1 with no slope at either end.
pub(super) fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// `a + (b - a) s`.
fn lerp(a: f64, b: f64, s: f64) -> f64 {
    a + (b - a) * s
}

/// The key pose `s` of the way from `a` to `b` (every number in proportion).
pub(super) fn blend(a: &Key, b: &Key, s: f64) -> Key {
    let l2 = |p: [f64; 2], q: [f64; 2]| [lerp(p[0], q[0], s), lerp(p[1], q[1], s)];
    let l22 = |p: [[f64; 2]; 2], q: [[f64; 2]; 2]| [l2(p[0], q[0]), l2(p[1], q[1])];
    Key {
        pelvis: l2(a.pelvis, b.pelvis),
        pelvis_lateral: lerp(a.pelvis_lateral, b.pelvis_lateral, s),
        pitch_deg: lerp(a.pitch_deg, b.pitch_deg, s),
        roll_deg: lerp(a.roll_deg, b.roll_deg, s),
        hands: l22(a.hands, b.hands),
        knees: l22(a.knees, b.knees),
        feet: l22(a.feet, b.feet),
    }
}

/// A key pose placed in the world.
#[derive(Debug, Clone, Copy)]
pub(super) struct Placed {
    pub com: DVec3,
    pub orientation: DQuat,
    pub hands: [DVec3; 2],
    pub knees: [DVec3; 2],
    pub feet: [DVec3; 2],
}

/// The heading (rad about +Y, 0 along +Z) of the horizontal direction `u`.
pub(super) fn heading_of(u: DVec3) -> f64 {
    libm::atan2(u.x, u.z)
}

/// The trunk's orientation of pitch and roll (degrees, as in [`Key`]) facing heading
/// `heading_rad`, tilted by `tilt` (the rotation from +Y to the surface's normal) in
/// proportion to how far the trunk lies down.
pub(super) fn trunk_orientation(
    heading_rad: f64,
    pitch_deg: f64,
    roll_deg: f64,
    tilt: DVec3,
) -> DQuat {
    let pitch = pitch_deg.to_radians();
    let lying = libm::sin(pitch).abs();
    let roll = roll_deg.to_radians();
    // On a side the spine bends toward the ground at the pelvis (`SIDE_LYING_BEND_DEG`), in
    // proportion to how far the trunk is rolled: about the trunk's front, the head end up.
    let bend = -SIDE_LYING_BEND_DEG.to_radians() * libm::sin(roll) * lying;
    let body = quat_from_heading(heading_rad)
        * quat_from_rotation_vector(DVec3::X * pitch)
        * quat_from_rotation_vector(DVec3::Y * roll)
        * quat_from_rotation_vector(DVec3::Z * bend);
    quat_from_rotation_vector(tilt * lying) * body
}

/// The rotation vector from +Y to the unit normal `n`.
pub(super) fn tilt_to(n: DVec3) -> DVec3 {
    let axis = DVec3::Y.cross(n);
    let s = axis.length();
    if s < 1e-12 {
        return DVec3::ZERO;
    }
    axis * (libm::atan2(s, n.y) / s)
}

impl Character {
    /// Places key pose `key` at the lying place: contacts on the surface, the pelvis at its
    /// height over the lying place's plane under it (over the left foot, which carries the rise, in
    /// proportion `over_feet`), lifted so no body point is under the surface.
    pub(super) fn place_key(&self, ctx: &StepContext, key: &Key, over_feet: f64) -> Placed {
        self.place_key_shifted(ctx, key, over_feet, DVec3::ZERO).0
    }

    /// [`Self::place_key`] with the trunk moved sideways by `trunk_shift` (horizontal,
    /// world, m; the contacts stay on the place), and how far the body had to be lifted off
    /// the place's plane (m; at most zero when it needed none).
    pub(super) fn place_key_shifted(
        &self,
        ctx: &StepContext,
        key: &Key,
        over_feet: f64,
        trunk_shift: DVec3,
    ) -> (Placed, f64) {
        let f = &self.state.fall;
        let l = self.params.leg_rest_length_m;
        let u = f.place_forward;
        let lat = DVec3::Y.cross(u);
        let o = f.place_origin_world;
        let on_surface = |p: [f64; 2]| {
            let q = o + u * (p[0] * l) + lat * (p[1] * l);
            DVec3::new(q.x, ctx.surface.height(q.x, q.z), q.z)
        };
        let feet = key.feet.map(on_surface);
        let pelvis = o + u * (key.pelvis[0] * l) + lat * (key.pelvis_lateral * l) + trunk_shift;
        // The lying place's plane under the pelvis (the surface there, as a plane: over
        // stairs or a bridge's gaps the surface right under it would jump as it moves).
        let n = f.place_normal;
        let under = o.y - (n.x * (pelvis.x - o.x) + n.z * (pelvis.z - o.z)) / n.y.max(1e-6);
        // Over the left foot, the one that carries the rise (the other may cross a step's
        // edge on its way alongside, and the pelvis must not drop with it).
        let base = lerp(under, feet[0].y, over_feet);
        let orientation = trunk_orientation(
            heading_of(u),
            key.pitch_deg,
            key.roll_deg,
            tilt_to(f.place_normal),
        );
        // On a side the trunk rests on the lower hip and shoulder: the pelvis is higher by
        // the hip's reach, in proportion to how far the trunk is rolled (so a roll moves it
        // smoothly).
        let side_lift = SIDE_LYING_LIFT * libm::sin(key.roll_deg.to_radians()).abs();
        let mut com = DVec3::new(pelvis.x, base + (key.pelvis[1] + side_lift) * l, pelvis.z);
        let lift = super::lying::clearance_lift(ctx, com, orientation, l);
        if lift > 0.0 {
            com.y += lift;
        }
        let placed = Placed {
            com,
            orientation,
            hands: key.hands.map(on_surface),
            knees: key.knees.map(on_surface),
            feet,
        };
        (placed, lift)
    }

    /// How far sideways (along the lying place's left, m) the trunk moves as it rolls from
    /// `start` onto its front (`end`) so that no body point meets the surface on the way: the
    /// trunk, 0.45 l wide face down, does not fit on a stair's tread, and rolled where it lay
    /// a shoulder would meet the next riser and the body be lifted over it in one step. It
    /// stays moved until it has pushed up onto its hands and knees, high over the riser, and
    /// comes back over the knees as a foot comes forward ([`trunk_shift_share`]). The
    /// least move (in [`ROLL_SHIFT_STEP`] steps, at most [`ROLL_SHIFT_MAX`], the smaller in
    /// size first) for which the body needs no lift at [`ROLL_SAMPLES`] points of the roll;
    /// none where it needs none rolled in place (flat ground, a slope) or where no move
    /// does.
    fn roll_shift(&self, ctx: &StepContext, start: &Key, end: &Key) -> DVec3 {
        let l = self.params.leg_rest_length_m;
        let lat = DVec3::Y.cross(self.state.fall.place_forward);
        let needs_lift = |shift_l: f64| {
            (0..=ROLL_SAMPLES).any(|k| {
                let s = smoothstep(k as f64 / ROLL_SAMPLES as f64);
                let key = blend(start, end, s);
                let shift = lat * (shift_l * l * s);
                self.place_key_shifted(ctx, &key, 0.0, shift).1 > ROLL_LIFT_TOLERANCE * l
            })
        };
        if !needs_lift(0.0) {
            return DVec3::ZERO;
        }
        let steps = (ROLL_SHIFT_MAX / ROLL_SHIFT_STEP).round() as i32;
        for k in 1..=steps {
            for shift_l in [k as f64 * ROLL_SHIFT_STEP, -(k as f64) * ROLL_SHIFT_STEP] {
                if !needs_lift(shift_l) {
                    return lat * (shift_l * l);
                }
            }
        }
        DVec3::ZERO
    }

    /// Half the stance width and the standing CoM height over the feet, in leg lengths:
    /// as a character starts (init.rs).
    pub(super) fn stance_geometry(&self) -> (f64, f64) {
        let l = self.params.leg_rest_length_m;
        let hip = self.hip_half_width_m();
        let half = 0.5 * self.params.step_width_m.max(2.0 * hip);
        let gap = half - hip;
        (half / l, (l * l - gap * gap).max(0.0).sqrt() / l)
    }

    /// The key pose stage `index` of the get-up from `from` starts at, and the plan of it:
    /// [`stage_plan`]'s, each foot's last move ending [`FallMotion::stand_shift_world`]
    /// sideways (the feet's standing places).
    ///
    /// [`FallMotion::stand_shift_world`]: super::FallMotion::stand_shift_world
    fn stage_at(&self, from: LyingPose, index: usize) -> (Key, StagePlan) {
        let (hw, stand) = self.stance_geometry();
        let seq = sequence(from);
        let shift_l = self.stand_shift_l();
        let last_move = last_foot_moves(from, hw, stand);
        let mut start = rest_key(from, hw);
        let mut k = 0;
        loop {
            let mut plan = stage_plan(from, seq[k], start, hw, stand);
            for (i, &last) in last_move.iter().enumerate() {
                if last == Some(k) {
                    plan.end.feet[i][1] += shift_l;
                }
            }
            if seq[k] == GetUpStage::Stand {
                // The body rises over the feet where they stand.
                plan.end.pelvis_lateral += shift_l;
            }
            if k == index {
                return (start, plan);
            }
            start = plan.end;
            k += 1;
        }
    }

    /// [`FallMotion::stand_shift_world`] along the lying place's left, in leg lengths.
    ///
    /// [`FallMotion::stand_shift_world`]: super::FallMotion::stand_shift_world
    fn stand_shift_l(&self) -> f64 {
        let f = &self.state.fall;
        f.stand_shift_world.dot(DVec3::Y.cross(f.place_forward)) / self.params.leg_rest_length_m
    }

    /// How far sideways (along the lying place's left, m) the feet stand up so both are on
    /// one height: none where they are at their places about the lying place (open ground,
    /// a slope, lying across the treads); lying along a tread, the least move (in
    /// [`ROLL_SHIFT_STEP`] steps, at most [`ROLL_SHIFT_MAX`], the smaller in size first)
    /// that puts both feet, a quarter of a foot's width either side of their middles, on
    /// one tread; none where no move does.
    fn stand_shift(&self, ctx: &StepContext, from: LyingPose) -> DVec3 {
        let l = self.params.leg_rest_length_m;
        let (hw, stand) = self.stance_geometry();
        let seq = sequence(from);
        let mut end = rest_key(from, hw);
        for &stage in seq {
            end = stage_plan(from, stage, end, hw, stand).end;
        }
        let f = &self.state.fall;
        let u = f.place_forward;
        let lat = DVec3::Y.cross(u);
        let margin_m = STAND_FOOT_MARGIN_WIDTHS * self.params.foot_width_m;
        let on_one_height = |shift_l: f64| {
            let mut heights = end.feet.iter().flat_map(|foot| {
                let centre =
                    f.place_origin_world + u * (foot[0] * l) + lat * ((foot[1] + shift_l) * l);
                [-margin_m, 0.0, margin_m].map(|d| {
                    let q = centre + lat * d;
                    ctx.surface.height(q.x, q.z)
                })
            });
            let first = heights.next().unwrap_or(0.0);
            heights.all(|h| h == first)
        };
        if on_one_height(0.0) {
            return DVec3::ZERO;
        }
        let steps = (ROLL_SHIFT_MAX / ROLL_SHIFT_STEP).round() as i32;
        for k in 1..=steps {
            for shift_l in [k as f64 * ROLL_SHIFT_STEP, -(k as f64) * ROLL_SHIFT_STEP] {
                if on_one_height(shift_l) {
                    return lat * (shift_l * l);
                }
            }
        }
        DVec3::ZERO
    }

    /// The clearance lift (m, at least zero) the body needs at progress `s` of stage
    /// `index` of the get-up from `from`, placed as the stage places it.
    fn lift_needed_m(&self, ctx: &StepContext, from: LyingPose, index: usize, s: f64) -> f64 {
        let (start, plan) = self.stage_at(from, index);
        let (key, over_feet, shift) = self.stage_key_at(sequence(from)[index], &start, &plan, s);
        self.place_key_shifted(ctx, &key, over_feet, shift)
            .1
            .max(0.0)
    }

    /// The key pose at progress `s` (0-1) of `stage`, which starts from `start` and is
    /// planned as `plan`, with the share of the way over the feet it stands and its trunk's
    /// shift off the surface (m, world): what [`Self::place_key_shifted`] places.
    fn stage_key_at(
        &self,
        stage: GetUpStage,
        start: &Key,
        plan: &StagePlan,
        s: f64,
    ) -> (Key, f64, DVec3) {
        let key = blend(start, &plan.end, smoothstep(s));
        let over_feet = if stage == GetUpStage::Stand {
            smoothstep(s)
        } else {
            0.0
        };
        let shift = self.state.fall.roll_shift_world * trunk_shift_share(stage, s);
        (key, over_feet, shift)
    }

    /// The most clearance lift (m) stage `index` of the get-up from `from` needs, over
    /// [`LIFT_SAMPLES`] points of it.
    fn stage_lift_m(&self, ctx: &StepContext, from: LyingPose, index: usize) -> f64 {
        (0..=LIFT_SAMPLES)
            .map(|k| self.lift_needed_m(ctx, from, index, k as f64 / LIFT_SAMPLES as f64))
            .fold(0.0, f64::max)
    }

    /// The body's lift (m) over its placed key at the start and the end of stage `index`
    /// of the get-up from `from`; the stage moves it between them as it moves the key
    /// (smoothstep in time). Lifted point by point, the body jumped where a point passed a
    /// stair's edge (4 m/s in a frame as the hands were placed, face down with the head up
    /// a flight) and where the lift ran out as the body rose by itself (0.5 m/s): a
    /// boundary between two stages is lifted by the most either of them needs, the get-up's
    /// first by what the lying body had and its last by what the standing body needs.
    fn stage_lift_ends_m(&self, ctx: &StepContext, from: LyingPose, index: usize) -> (f64, f64) {
        let last = sequence(from).len() - 1;
        let here = self.stage_lift_m(ctx, from, index);
        let start = if index == 0 {
            self.lift_needed_m(ctx, from, 0, 0.0)
        } else {
            here.max(self.stage_lift_m(ctx, from, index - 1))
        };
        let end = if index == last {
            self.lift_needed_m(ctx, from, last, 1.0)
        } else {
            here.max(self.stage_lift_m(ctx, from, index + 1))
        };
        (start, end)
    }

    /// Starts the get-up from lying as `from` (from a side, with the roll's sideways move:
    /// [`Self::roll_shift`]).
    pub(super) fn start_getting_up(&mut self, ctx: &StepContext, from: LyingPose) {
        self.state.fall.roll_shift_world = DVec3::ZERO;
        self.state.fall.stand_shift_world = DVec3::ZERO;
        self.state.fall.stand_shift_world = self.stand_shift(ctx, from);
        if sequence(from)[0] == GetUpStage::Roll {
            let (start, plan) = self.stage_at(from, 0);
            self.state.fall.roll_shift_world = self.roll_shift(ctx, &start, &plan.end);
        }
        self.transition(Transition::GetsUp {
            from,
            stage: sequence(from)[0],
        });
    }

    /// One step of getting up, stage `stage` of the sequence from `from`.
    pub(super) fn step_getting_up(
        &mut self,
        ctx: &StepContext,
        from: LyingPose,
        stage: GetUpStage,
    ) {
        let seq = sequence(from);
        let index = seq.iter().position(|&s| s == stage).unwrap_or(0);
        let (start, plan) = self.stage_at(from, index);
        let t = self.state.fall.time_in_state_s;
        let s = (t / plan.duration_s).min(1.0);
        let (key, over_feet, shift) = self.stage_key_at(stage, &start, &plan, s);
        let (mut placed, lift) = self.place_key_shifted(ctx, &key, over_feet, shift);
        // The stage's own lift schedule in place of this point's clearance lift.
        let (lift_start, lift_end) = self.stage_lift_ends_m(ctx, from, index);
        placed.com.y += lerp(lift_start, lift_end, smoothstep(s)) - lift.max(0.0);
        self.set_down_pose(ctx, &placed, plan.loads);
        self.state.fall.phase = s;
        if s < 1.0 {
            return;
        }
        match seq.get(index + 1) {
            Some(&next) => self.transition(Transition::GetsUp { from, stage: next }),
            None => self.stand_up(ctx),
        }
    }

    /// Puts the body, the feet, the hands and the knees where `placed` has them, the body's
    /// velocities those of the move over this step.
    pub(super) fn set_down_pose(&mut self, ctx: &StepContext, placed: &Placed, loads: Loads) {
        let b = &mut self.state.body;
        b.vel = (placed.com - b.pos) / ctx.dt_s;
        let turn =
            crate::body::rotation_vector_from_quat(placed.orientation * b.orientation.conjugate());
        b.ang_vel = turn / ctx.dt_s;
        b.pos = placed.com;
        b.orientation = placed.orientation;
        let f = &mut self.state.fall;
        f.hands_world = placed.hands;
        f.knees_world = placed.knees;
        f.hands_loaded = loads.hands;
        f.knees_loaded = loads.knees;
        f.feet_loaded = loads.feet;
        for side in Side::BOTH {
            let foot = &mut self.state.feet[side.index()];
            foot.pos_world = placed.feet[side.index()];
            foot.contact = if loads.feet[side.index()] {
                FootContact::Stance
            } else {
                FootContact::Swing
            };
            foot.slipping = false;
            foot.impulse_n_s = DVec3::ZERO;
            let p = foot.pos_world;
            foot.surface_normal = ctx.surface.at(p.x, p.z).normal;
        }
        for side in Side::BOTH {
            let hip = self.hip_pos_world(side);
            let foot = &mut self.state.feet[side.index()];
            foot.leg_length_m = (hip - foot.pos_world).length();
        }
    }

    /// The get-up is over: the body stands still and upright over its feet at their rest
    /// length, as a character starts, and the walking stages' standing balance takes over
    /// (the command resumes).
    fn stand_up(&mut self, ctx: &StepContext) {
        let l = self.params.leg_rest_length_m;
        let heading = heading_of(self.state.fall.place_forward);
        let s = &mut self.state;
        s.body.vel = DVec3::ZERO;
        s.body.ang_vel = DVec3::ZERO;
        s.body.orientation = quat_from_heading(heading);
        for side in Side::BOTH {
            let old = s.feet[side.index()];
            let p = old.pos_world;
            let at = ctx.surface.at(p.x, p.z);
            let mut foot = Foot::new(DVec3::new(p.x, at.height_m, p.z), heading, l);
            foot.surface_normal = at.normal;
            foot.support = at.body;
            if let SupportBody::Plank(k) = at.body {
                if let Some(br) = ctx.surface.bridge {
                    let pb = br.planks[k].body;
                    foot.anchor_local = pb.orientation.inverse() * (foot.pos_world - pb.pos);
                }
            }
            foot.slip_distance_m = old.slip_distance_m;
            foot.swing_duration_s = self.params.swing_duration_s;
            s.feet[side.index()] = foot;
        }
        s.phase = GaitPhase::Standing;
        s.gait = Gait::Standing;
        s.heading_rad = heading;
        s.desired_velocity_mps = DVec3::ZERO;
        s.speed_error_integral_m = 0.0;
        s.speed_limit_mps = self.params.max_speed_mps;
        s.governed = GovernedCommand {
            speed_mps: 0.0,
            target_speed_mps: 0.0,
            speed_limit_mps: self.params.max_speed_mps,
            limited_by: None,
        };
        s.double_support_left_s = 0.0;
        s.push_off_left_n_s = 0.0;
        s.gyro_lag = None;
        s.shove_mps = 0.0;
        s.brace_left_s = 0.0;
        s.fall.feet_loaded = [true; 2];
        s.fall.hands_loaded = [false; 2];
        s.fall.knees_loaded = [false; 2];
        s.fall.roll_shift_world = DVec3::ZERO;
        s.fall.stand_shift_world = DVec3::ZERO;
        s.fall.phase = 0.0;
        for side in Side::BOTH {
            let hip = self.hip_pos_world(side);
            let foot = &mut self.state.feet[side.index()];
            foot.leg_length_m = (hip - foot.pos_world).length();
        }
        self.transition(Transition::StandsUp);
        self.clear_caches();
    }
}
