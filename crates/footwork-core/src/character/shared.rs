//! What several stages of the step read: the heading's directions, the commanded motion,
//! the hips, the legs' geometry, the support polygon and the capture point.

use glam::{DQuat, DVec2, DVec3};

use super::state::{FootContact, Side, SupportBody};
use super::{Character, StepContext};
use crate::body::{quat_from_heading, RigidBody};
use crate::planner::step_offset_eq7;
use crate::support::SupportPolygon;
use crate::terrain::heading_dir_xz;

/// The directions of one heading (rad about +Y from +Z), computed once per heading value.
#[derive(Debug, Clone, Copy)]
pub(super) struct HeadingFrame {
    /// The heading, rad.
    pub heading_rad: f64,
    /// Rotation about +Y by the heading.
    pub quat: DQuat,
    /// Forward direction (x, z) of the heading.
    pub dir_xz: DVec2,
    /// The heading's left (+X at heading 0), world.
    pub left: DVec3,
}

impl HeadingFrame {
    pub(super) fn of(heading_rad: f64) -> Self {
        let quat = quat_from_heading(heading_rad);
        Self {
            heading_rad,
            quat,
            dir_xz: heading_dir_xz(heading_rad),
            left: quat * DVec3::X,
        }
    }
}

pub(super) fn horizontal(v: DVec3) -> DVec3 {
    DVec3::new(v.x, 0.0, v.z)
}

pub(super) fn xz(v: DVec3) -> DVec2 {
    DVec2::new(v.x, v.z)
}

/// The angle `a` (rad) wrapped into [-pi, pi].
pub(super) fn wrap_angle(a: f64) -> f64 {
    use core::f64::consts::PI;
    if (-PI..=PI).contains(&a) {
        return a;
    }
    let two_pi = 2.0 * PI;
    let mut a = a % two_pi;
    if a > PI {
        a -= two_pi;
    } else if a < -PI {
        a += two_pi;
    }
    a
}

pub(super) fn heading_of(v: DVec3) -> f64 {
    libm::atan2(v.x, v.z)
}

/// The commanded horizontal velocity of this step with its speed and direction, computed
/// once (the stages all need them; square roots are the step's slowest arithmetic).
#[derive(Clone, Copy)]
pub(super) struct Desired {
    /// Velocity, m/s, world, horizontal.
    pub(super) vel: DVec3,
    /// Its length, m/s.
    pub(super) speed: f64,
    /// Its direction (unit), or zero when the speed is zero.
    pub(super) dir: DVec3,
}

/// Leg geometry of one foot at this instant.
#[derive(Clone, Copy)]
pub(super) struct LegGeometry {
    /// The hip, world, m.
    pub(super) hip: DVec3,
    /// Foot to hip, world, m.
    pub(super) d: DVec3,
    /// Unit leg axis `d / |d|` (foot to hip).
    pub(super) n: DVec3,
    /// `|d|`, m.
    pub(super) length: f64,
    /// `1 / |d|`, 1/m.
    pub(super) inv_length: f64,
    /// `1 / |d|^2`, 1/m^2.
    pub(super) inv_length_sq: f64,
}

impl Character {
    /// `field` of the directions of `heading_rad`, from the memo when it holds that heading
    /// (the memo's own field, rather than a copy of the whole frame).
    #[inline(always)]
    pub(super) fn heading_frame_field<T>(
        &self,
        heading_rad: f64,
        field: impl Fn(&HeadingFrame) -> T,
    ) -> T {
        if self.cache.heading.heading_rad.to_bits() == heading_rad.to_bits() {
            field(&self.cache.heading)
        } else {
            field(&HeadingFrame::of(heading_rad))
        }
    }

    /// The directions of `heading_rad`, keeping them in the memo.
    pub(super) fn remember_heading(&mut self, heading_rad: f64) -> HeadingFrame {
        if self.cache.heading.heading_rad.to_bits() != heading_rad.to_bits() {
            self.cache.heading = HeadingFrame::of(heading_rad);
        }
        self.cache.heading
    }

    /// A hip's world position inside a step: the body's +X axis from the step's
    /// [`BodyFrame`] (valid from the start of the step on).
    pub(super) fn hip(&self, side: Side) -> DVec3 {
        hip_at(
            self.state.body.pos,
            self.cache.body_frame.rotation.x_axis,
            self.hip_half_width_m(),
            side,
        )
    }

    /// The stance feet, left first, and how many there are (the unused entries are left).
    #[inline(always)]
    pub(super) fn stance_sides(&self) -> ([Side; 2], usize) {
        let [l, r] = &self.state.feet;
        match (
            l.contact == FootContact::Stance,
            r.contact == FootContact::Stance,
        ) {
            (true, true) => ([Side::Left, Side::Right], 2),
            (true, false) => ([Side::Left, Side::Left], 1),
            (false, true) => ([Side::Right, Side::Left], 1),
            (false, false) => ([Side::Left, Side::Left], 0),
        }
    }

    /// Support polygon of the stance feet.
    pub(super) fn support_polygon(&self) -> SupportPolygon {
        let (sides, n) = self.stance_sides();
        let mut feet = [(DVec2::ZERO, DVec2::Y); 2];
        for i in 0..n {
            let f = &self.state.feet[sides[i].index()];
            feet[i] = (xz(f.pos_world), self.cache.toe_dir_xz(sides[i], f.yaw_rad));
        }
        SupportPolygon::from_feet(
            &feet[..n],
            self.params.foot_length_m,
            self.params.foot_width_m,
        )
    }

    /// [`Self::support_polygon`] of two stance feet, from the cache when they are where it
    /// was built for (the same bits: it is a function of the feet alone).
    pub(super) fn double_support_polygon(&mut self, sides: [Side; 2]) -> SupportPolygon {
        let feet = sides.map(|side| {
            let f = &self.state.feet[side.index()];
            (xz(f.pos_world), self.cache.toe_dir_xz(side, f.yaw_rad))
        });
        if let Some((key, poly)) = &self.cache.double_support_polygon {
            let same = |a: DVec2, b: DVec2| {
                a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits()
            };
            if key
                .iter()
                .zip(&feet)
                .all(|(k, f)| same(k.0, f.0) && same(k.1, f.1))
            {
                return *poly;
            }
        }
        let poly =
            SupportPolygon::from_feet(&feet, self.params.foot_length_m, self.params.foot_width_m);
        self.cache.double_support_polygon = Some((feet, poly));
        poly
    }

    /// CoM height above the mean stance foot height, m.
    pub(super) fn height_above_support(&self) -> f64 {
        let (sides, n) = self.stance_sides();
        self.height_above_feet(&sides[..n])
    }

    /// [`Self::height_above_support`] over the stance feet `sides` (already found).
    #[inline(always)]
    pub(super) fn height_above_feet(&self, sides: &[Side]) -> f64 {
        let n = sides.len();
        if n == 0 {
            return self.params.leg_rest_length_m;
        }
        let y = if n == 2 {
            0.5 * (self.state.feet[0].pos_world.y + self.state.feet[1].pos_world.y)
        } else {
            self.state.feet[sides[0].index()].pos_world.y
        };
        (self.state.body.pos.y - y).max(0.1)
    }

    /// Capture point by Eq 7 (s = 0): the CoM ground projection plus d along the velocity.
    pub(super) fn capture_point(&self, g: f64) -> DVec3 {
        let d = step_offset_eq7(
            xz(self.state.body.vel),
            self.height_above_support(),
            g,
            1.0 / g,
        );
        horizontal(self.state.body.pos) + DVec3::new(d.x, 0.0, d.y)
    }

    pub(super) fn note_leg_force(&mut self, impulse: f64, ctx: &StepContext) {
        // Compared as impulses; the division only for a new peak.
        let weight_impulse = self.model.weight_n * ctx.dt_s;
        if impulse > self.state.peak_leg_force_body_weights * weight_impulse {
            self.state.peak_leg_force_body_weights = impulse / weight_impulse;
        }
    }

    pub(super) fn leg_geometry(&self, side: Side) -> LegGeometry {
        let hip = self.hip(side);
        let d = hip - self.state.feet[side.index()].pos_world;
        let d_sq = d.length_squared();
        // The root and the reciprocal of |d|^2 at once; 1/|d| from both.
        let length = d_sq.sqrt();
        let inv_length_sq = 1.0 / d_sq;
        if length > 1e-12 {
            let inv_length = length * inv_length_sq;
            LegGeometry {
                hip,
                d,
                n: d * inv_length,
                length,
                inv_length,
                inv_length_sq,
            }
        } else {
            // A leg of no length (never in a valid state): taken as vertical, of unit scale.
            LegGeometry {
                hip,
                d: DVec3::Y,
                n: DVec3::Y,
                length,
                inv_length: 1.0,
                inv_length_sq: 1.0,
            }
        }
    }
}

pub(super) fn hip_world(body: &RigidBody, hip_half_width_m: f64, side: Side) -> DVec3 {
    hip_at(body.pos, body.rotation().x_axis, hip_half_width_m, side)
}

/// A hip of a body at `com` whose +X axis (its rotation matrix's first column) is `x_axis`.
pub(super) fn hip_at(com: DVec3, x_axis: DVec3, hip_half_width_m: f64, side: Side) -> DVec3 {
    com + x_axis * (side.sign() * hip_half_width_m)
}

impl Character {
    /// Whether the stance foot on `side` stands on a level step: on the static ground, on a
    /// level surface, with the other foot (its planned foothold while it swings, or where it
    /// stands) at its height within 2 cm. There the gait takes its double support, the soft
    /// landing and the heel-to-toe roll; on stairs, slopes and planks it steps as the terrain
    /// allows.
    pub(super) fn on_a_level_step(&self, side: Side) -> bool {
        let stance = &self.state.feet[side.index()];
        stance.contact == FootContact::Stance
            && stance.support == SupportBody::Ground
            && stance.surface_normal.y > LEVEL_NORMAL_Y
            && self.step_height_change_m(side).abs() <= LEVEL_STEP_HEIGHT_M
    }

    /// The height change of the step the stance foot on `side` is part of, m: the other
    /// foot's height (where it stands, or the foothold its swing is headed for) less this
    /// one's (what [`Self::on_a_level_step`] tests against [`LEVEL_STEP_HEIGHT_M`]).
    #[inline(always)]
    pub(super) fn step_height_change_m(&self, side: Side) -> f64 {
        let stance = &self.state.feet[side.index()];
        let other = &self.state.feet[side.other().index()];
        let other_y = match other.contact {
            FootContact::Swing => other.swing_target.y,
            _ => other.pos_world.y,
        };
        other_y - stance.pos_world.y
    }

    /// The reach of a leg on its toe, m: the rest length and the heel's rise
    /// (`model::HEEL_RISE_SHARE_OF_FOOT` of the foot's length), compiled into the model. A walking double support's trailing
    /// leg and a running stance leg push off this far.
    #[inline(always)]
    pub(super) fn toe_reach_m(&self) -> f64 {
        self.model.toe_reach_m
    }
}

/// The smallest vertical component of a level surface's normal (within about 2.6 degrees).
pub(super) const LEVEL_NORMAL_Y: f64 = 0.999;

/// The largest height between the footholds of a level step, m.
pub(super) const LEVEL_STEP_HEIGHT_M: f64 = 0.02;
