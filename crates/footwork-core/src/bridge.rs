//! The bridge: a row of rigid planks, each held near its rest pose by linear and angular
//! spring-dampers. Planks are the "body 2" of Eq 2: they take the opposite of every leg
//! impulse and carry the feet that stand on them.

use glam::{DQuat, DVec2, DVec3};

use crate::body::{quat_from_heading, rotation_vector_from_quat, RigidBody};
use crate::error::{check_positive, check_range, ParamError};
use crate::terrain::{heading_dir_xz, Terrain, TerrainPiece};

/// Below this speed (m/s, and rad/s for rotation) a plank may sleep.
const SLEEP_SPEED_MPS: f64 = 1e-5;
/// A plank sleeps only within this distance of its equilibrium, m.
const SLEEP_DISTANCE_M: f64 = 1e-6;

/// Parameters of a bridge of planks laid along `heading_rad` from `start_xz`.
#[derive(Debug, Clone, PartialEq)]
pub struct BridgeParams {
    /// (x, z) of the near edge of the first plank, m.
    pub start_xz: DVec2,
    /// Heading of the crossing direction, rad (0 = +Z).
    pub heading_rad: f64,
    /// Height of the plank tops at rest, m.
    pub deck_height_m: f64,
    /// Number of planks.
    pub plank_count: usize,
    /// Plank size along the crossing, m.
    pub plank_depth_m: f64,
    /// Gap between planks, m.
    pub gap_m: f64,
    /// Plank size across the crossing (the bridge's width), m.
    pub width_m: f64,
    /// Plank thickness, m.
    pub thickness_m: f64,
    /// Mass of one plank, kg.
    pub plank_mass_kg: f64,
    /// Natural frequency of a plank's linear spring with `design_load_kg` standing on it, Hz.
    pub linear_frequency_hz: f64,
    /// Damping ratio of the linear spring, non-dimensional.
    pub linear_damping_ratio: f64,
    /// Natural frequency of a plank's angular spring with `design_load_kg` at its edge, Hz.
    pub angular_frequency_hz: f64,
    /// Damping ratio of the angular spring, non-dimensional.
    pub angular_damping_ratio: f64,
    /// Load the linear spring is tuned for (a character standing on one plank), kg.
    pub design_load_kg: f64,
}

impl Default for BridgeParams {
    fn default() -> Self {
        Self {
            start_xz: DVec2::new(0.0, 2.0),
            heading_rad: 0.0,
            deck_height_m: 0.0,
            plank_count: 14,
            plank_depth_m: 0.25,
            gap_m: 0.03,
            width_m: 1.2,
            thickness_m: 0.05,
            plank_mass_kg: 6.0,
            linear_frequency_hz: 3.0,
            linear_damping_ratio: 0.5,
            angular_frequency_hz: 3.0,
            angular_damping_ratio: 0.7,
            design_load_kg: 70.0,
        }
    }
}

impl BridgeParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("world.bridge.start_x", self.start_xz.x, -1e5, 1e5)?;
        check_range("world.bridge.start_z", self.start_xz.y, -1e5, 1e5)?;
        check_range("world.bridge.heading_rad", self.heading_rad, -10.0, 10.0)?;
        check_range("world.bridge.deck_height_m", self.deck_height_m, -1e4, 1e4)?;
        check_range(
            "world.bridge.plank_count",
            self.plank_count as f64,
            1.0,
            1.0e6,
        )?;
        check_positive("world.bridge.plank_depth_m", self.plank_depth_m, 10.0)?;
        check_range("world.bridge.gap_m", self.gap_m, 0.0, 1.0)?;
        check_positive("world.bridge.width_m", self.width_m, 100.0)?;
        check_positive("world.bridge.thickness_m", self.thickness_m, 1.0)?;
        check_positive("world.bridge.plank_mass_kg", self.plank_mass_kg, 1.0e4)?;
        check_range(
            "world.bridge.linear_frequency_hz",
            self.linear_frequency_hz,
            0.1,
            50.0,
        )?;
        check_range(
            "world.bridge.linear_damping_ratio",
            self.linear_damping_ratio,
            0.0,
            10.0,
        )?;
        check_range(
            "world.bridge.angular_frequency_hz",
            self.angular_frequency_hz,
            0.1,
            50.0,
        )?;
        check_range(
            "world.bridge.angular_damping_ratio",
            self.angular_damping_ratio,
            0.0,
            10.0,
        )?;
        check_range(
            "world.bridge.design_load_kg",
            self.design_load_kg,
            0.0,
            1.0e4,
        )?;
        Ok(())
    }

    /// The terrain a bridge spans: platforms at deck height for `platform_length_m` before
    /// and after the deck, `width_m` wide, and a floor `depth_m` below the deck elsewhere.
    /// The platforms are axis-aligned boxes around the bridge's ends (exact for bridges
    /// along an axis).
    pub fn ravine_terrain(&self, depth_m: f64, platform_length_m: f64, width_m: f64) -> Terrain {
        let dir = heading_dir_xz(self.heading_rad);
        let side = DVec2::new(dir.y, -dir.x) * (0.5 * width_m);
        let near = self.start_xz;
        let far = self.start_xz + dir * self.length_m();
        let block = |a: DVec2, b: DVec2| {
            let corners = [a + side, a - side, b + side, b - side];
            let min = corners
                .iter()
                .copied()
                .fold(DVec2::splat(f64::INFINITY), DVec2::min);
            let max = corners
                .iter()
                .copied()
                .fold(DVec2::splat(f64::NEG_INFINITY), DVec2::max);
            TerrainPiece::Block {
                min_xz: min,
                max_xz: max,
                top_m: self.deck_height_m,
            }
        };
        Terrain {
            pieces: vec![
                TerrainPiece::Flat {
                    height_m: self.deck_height_m - depth_m,
                },
                block(near - dir * platform_length_m, near),
                block(far, far + dir * platform_length_m),
            ],
        }
    }

    /// Distance from one plank's near edge to the next's, m.
    pub fn pitch_m(&self) -> f64 {
        self.plank_depth_m + self.gap_m
    }

    /// Length of the whole deck, m.
    pub fn length_m(&self) -> f64 {
        self.plank_count as f64 * self.pitch_m() - self.gap_m
    }
}

/// One plank: its rigid body and its rest pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plank {
    /// The plank's rigid body (world frame).
    pub body: RigidBody,
    /// Rest position of the plank's CoM, m.
    pub rest_pos: DVec3,
    /// Rest orientation.
    pub rest_orientation: DQuat,
    /// Whether the plank moves. A plank at rest under gravity sleeps (it is not integrated)
    /// until an impulse wakes it, so an idle bridge costs nothing per step. Kept by the
    /// bridge with its list of awake planks: wake a plank through [`Bridge::apply_impulse`].
    pub awake: bool,
}

/// The bridge at run time.
#[derive(Debug, Clone, PartialEq)]
pub struct Bridge {
    /// Its parameters (the springs and the crossing direction are derived from them when
    /// the bridge is built).
    pub params: BridgeParams,
    /// The planks, in crossing order.
    pub planks: Vec<Plank>,
    /// Half extents of a plank in its own frame (x across, y up, z along), m.
    pub half_extents_m: DVec3,
    linear_stiffness: f64,
    linear_damping: f64,
    angular_stiffness: DVec3,
    angular_damping: DVec3,
    /// The crossing direction, unit (x, z): `heading_dir_xz(params.heading_rad)`, which every
    /// plank and foothold query reads (worked out once rather than a sine and a cosine per
    /// query).
    deck_dir_xz: DVec2,
    /// Indices of the awake planks, ascending (capacity for all planks, so waking one never
    /// allocates): a step costs per awake plank, not per plank of the bridge.
    awake_planks: Vec<usize>,
}

impl Bridge {
    /// Builds the planks at rest under gravity `gravity_mps2` (m/s^2).
    pub fn new(params: BridgeParams, gravity_mps2: f64) -> Result<Self, ParamError> {
        params.validate()?;
        let half = DVec3::new(
            0.5 * params.width_m,
            0.5 * params.thickness_m,
            0.5 * params.plank_depth_m,
        );
        let m = params.plank_mass_kg;
        let inertia = DVec3::new(
            m / 3.0 * (half.y * half.y + half.z * half.z),
            m / 3.0 * (half.x * half.x + half.z * half.z),
            m / 3.0 * (half.x * half.x + half.y * half.y),
        );
        let dir = heading_dir_xz(params.heading_rad);
        let rot = quat_from_heading(params.heading_rad);
        let planks = (0..params.plank_count)
            .map(|i| {
                let s = i as f64 * params.pitch_m() + half.z;
                let xz = params.start_xz + dir * s;
                let pos = DVec3::new(xz.x, params.deck_height_m - half.y, xz.y);
                let mut body = RigidBody::new(m, inertia, pos);
                body.orientation = rot;
                Plank {
                    body,
                    rest_pos: pos,
                    rest_orientation: rot,
                    awake: false,
                }
            })
            .collect();
        let loaded = m + params.design_load_kg;
        let w = 2.0 * core::f64::consts::PI * params.linear_frequency_hz;
        let wa = 2.0 * core::f64::consts::PI * params.angular_frequency_hz;
        // The angular springs carry the design load standing at the plank's edge: its
        // moment of inertia about each axis adds to the plank's.
        let load = params.design_load_kg;
        let loaded_inertia = inertia
            + DVec3::new(
                load * (half.y * half.y + half.z * half.z),
                load * (half.x * half.x + half.z * half.z),
                load * (half.x * half.x + half.y * half.y),
            );
        // Each plank starts asleep where its own weight holds it against its spring.
        let sag = DVec3::Y * (m * gravity_mps2 / (loaded * w * w));
        let mut planks: Vec<Plank> = planks;
        for p in &mut planks {
            p.body.pos = p.rest_pos - sag;
        }
        Ok(Self {
            linear_stiffness: loaded * w * w,
            linear_damping: 2.0 * params.linear_damping_ratio * loaded * w,
            angular_stiffness: loaded_inertia * (wa * wa),
            angular_damping: loaded_inertia * (2.0 * params.angular_damping_ratio * wa),
            awake_planks: Vec::with_capacity(params.plank_count),
            deck_dir_xz: dir,
            params,
            planks,
            half_extents_m: half,
        })
    }

    /// The plank whose top face contains world (x, z), if any: found by index from the
    /// distance along the bridge, so a query costs O(1) whatever the number of planks.
    pub fn plank_at(&self, x: f64, z: f64) -> Option<usize> {
        let dir = self.deck_dir_xz;
        let rel = DVec2::new(x, z) - self.params.start_xz;
        let s = rel.dot(dir);
        if s < 0.0 {
            return None;
        }
        let i = libm::floor(s / self.params.pitch_m()) as usize;
        let lo = i.saturating_sub(1);
        let hi = (i + 1).min(self.planks.len().checked_sub(1)?);
        (lo..=hi).find(|&k| self.contains(k, x, z))
    }

    /// Where world (x, z) lies across the deck: its signed distance from the deck's middle
    /// line (m, positive to the right of the crossing direction) and the unit (x, z) toward
    /// that side, for a point over the bridge's span (between the near edge of the first
    /// plank and the far edge of the last); `None` off the span.
    pub fn across_deck(&self, x: f64, z: f64) -> Option<(f64, DVec2)> {
        let dir = self.deck_dir_xz;
        let side = DVec2::new(dir.y, -dir.x);
        let rel = DVec2::new(x, z) - self.params.start_xz;
        (0.0..=self.params.length_m())
            .contains(&rel.dot(dir))
            .then(|| (rel.dot(side), side))
    }

    /// A foothold at world (x, z) kept on the deck: a point over the bridge's span (between
    /// the near edge of the first plank and the far edge of the last) is moved, in the planks'
    /// rest layout, at least `margin_m` inside the deck's side edges and, if it falls in a gap
    /// or within `margin_m` of one, onto the nearer plank by `margin_m`. A point off the span
    /// is returned as it is. m, world.
    pub fn keep_on_deck(&self, x: f64, z: f64, margin_m: f64) -> (f64, f64) {
        let p = &self.params;
        let dir = self.deck_dir_xz;
        let side = DVec2::new(dir.y, -dir.x);
        let rel = DVec2::new(x, z) - p.start_xz;
        let along = rel.dot(dir);
        if !(0.0..=self.params.length_m()).contains(&along) {
            return (x, z);
        }
        // Across: inside the side edges by the margin (the middle for a deck narrower).
        let half_width = (0.5 * p.width_m - margin_m).max(0.0);
        let across = rel.dot(side).clamp(-half_width, half_width);
        // Along: onto the plank under the point, or the nearer one when over a gap.
        let pitch = p.pitch_m();
        let k = libm::floor(along / pitch).min(p.plank_count as f64 - 1.0);
        let (lo, hi) = (k * pitch, k * pitch + p.plank_depth_m);
        let inset = margin_m.min(0.5 * p.plank_depth_m);
        let along = if along > hi - inset {
            // In the gap after plank k (or near its far edge): the nearer of k and k + 1.
            let next_lo = hi + p.gap_m;
            let is_last = k + 1.0 >= p.plank_count as f64;
            if is_last || along - hi < next_lo - along {
                hi - inset
            } else {
                (next_lo + inset).max(along)
            }
        } else {
            along.max(lo + inset)
        };
        let q = p.start_xz + dir * along + side * across;
        (q.x, q.y)
    }

    /// Whether world (x, z) lies over plank `k`'s top face in its current pose.
    fn contains(&self, k: usize, x: f64, z: f64) -> bool {
        let body = &self.planks[k].body;
        let local = body.orientation.inverse() * (DVec3::new(x, body.pos.y, z) - body.pos);
        local.x.abs() <= self.half_extents_m.x && local.z.abs() <= self.half_extents_m.z
    }

    /// Height (m) and unit normal of plank `k`'s top face above world (x, z).
    pub fn top_surface(&self, k: usize, x: f64, z: f64) -> (f64, DVec3) {
        let body = &self.planks[k].body;
        let n = body.orientation * DVec3::Y;
        let top_center = body.pos + n * self.half_extents_m.y;
        // Plane n . (p - c) = 0 solved for y.
        let y = top_center.y - (n.x * (x - top_center.x) + n.z * (z - top_center.z)) / n.y;
        (y, n)
    }

    /// Advances the planks by `dt_s` under gravity `g` and their springs, with implicit
    /// (backward Euler) spring-dampers so that stiff springs stay stable at any step.
    pub fn integrate(&mut self, dt_s: f64, g: f64) {
        let m = self.params.plank_mass_kg;
        let (k, c) = (self.linear_stiffness, self.linear_damping);
        let sag = DVec3::Y * (m * g / k);
        // The awake planks in index order; those that fall asleep leave the list.
        let mut awake = core::mem::take(&mut self.awake_planks);
        awake.retain(|&index| {
            let plank = &mut self.planks[index];
            let b = &mut plank.body;
            // Linear: m dv = dt (-k (x + dt v') - c v' - m g); solved for v'.
            let x = b.pos - plank.rest_pos;
            let f_explicit = -k * x - DVec3::Y * (m * g);
            b.vel = (b.vel * m + dt_s * f_explicit) / (m + dt_s * c + dt_s * dt_s * k);
            b.pos += b.vel * dt_s;
            // Angular: the same per body axis, on the rotation vector from the rest pose.
            let err_world =
                rotation_vector_from_quat(b.orientation * plank.rest_orientation.inverse());
            let r = b.rotation();
            let err = r.transpose() * err_world;
            let w = r.transpose() * b.ang_vel;
            let inertia = DVec3::new(
                1.0 / b.inv_inertia_body.x,
                1.0 / b.inv_inertia_body.y,
                1.0 / b.inv_inertia_body.z,
            );
            let (ka, ca) = (self.angular_stiffness, self.angular_damping);
            let w_new = (w * inertia - dt_s * ka * err) / (inertia + dt_s * ca + dt_s * dt_s * ka);
            b.ang_vel = r * w_new;
            b.orientation = (crate::body::quat_from_rotation_vector(b.ang_vel * dt_s)
                * b.orientation)
                .normalize();
            // Back at rest under its weight: sleep, exactly at the equilibrium.
            let still = b.vel.length_squared() < SLEEP_SPEED_MPS * SLEEP_SPEED_MPS
                && b.ang_vel.length_squared() < SLEEP_SPEED_MPS * SLEEP_SPEED_MPS;
            let home = plank.rest_pos - sag;
            if still && (b.pos - home).length_squared() < SLEEP_DISTANCE_M * SLEEP_DISTANCE_M {
                b.pos = home;
                b.orientation = plank.rest_orientation;
                b.vel = DVec3::ZERO;
                b.ang_vel = DVec3::ZERO;
                plank.awake = false;
            }
            plank.awake
        });
        self.awake_planks = awake;
    }

    /// Indices of the planks that are awake (moving), ascending.
    pub fn awake_planks(&self) -> &[usize] {
        &self.awake_planks
    }

    /// Applies an impulse (N s) at a world point and an angular impulse (N m s) to plank
    /// `k`, waking it.
    pub fn apply_impulse(&mut self, k: usize, linear: DVec3, at: DVec3, angular: DVec3) {
        if !self.planks[k].awake {
            self.planks[k].awake = true;
            if let Err(slot) = self.awake_planks.binary_search(&k) {
                self.awake_planks.insert(slot, k);
            }
        }
        let plank = &mut self.planks[k];
        plank.body.apply_impulse_at(linear, at);
        plank.body.apply_angular_impulse(angular);
    }

    /// Plank `k` as the character's contact solver must see it during a step of `dt_s`:
    /// the springs are integrated implicitly, so an impulse P applied now changes the
    /// plank's end-of-step velocity by `P / (m + dt c + dt^2 k)` (and likewise about each
    /// axis). The returned body carries those implicit masses and the velocity the plank
    /// will have at the end of the step without any contact, so that the leg impulse holds
    /// the body against the spring, not against the plank's bare mass.
    pub fn contact_body(&self, k: usize, dt_s: f64, g: f64) -> RigidBody {
        let plank = &self.planks[k];
        let mut b = plank.body;
        let m = self.params.plank_mass_kg;
        let (ks, cs) = (self.linear_stiffness, self.linear_damping);
        let denom = m + dt_s * cs + dt_s * dt_s * ks;
        let x = b.pos - plank.rest_pos;
        let f_explicit = -ks * x - DVec3::Y * (m * g);
        b.vel = (b.vel * m + dt_s * f_explicit) / denom;
        b.inv_mass = 1.0 / denom;
        let r = b.rotation();
        let inertia = DVec3::new(
            1.0 / plank.body.inv_inertia_body.x,
            1.0 / plank.body.inv_inertia_body.y,
            1.0 / plank.body.inv_inertia_body.z,
        );
        let (ka, ca) = (self.angular_stiffness, self.angular_damping);
        let err = r.transpose()
            * rotation_vector_from_quat(b.orientation * plank.rest_orientation.inverse());
        let w = r.transpose() * b.ang_vel;
        let denom_a = inertia + dt_s * ca + dt_s * dt_s * ka;
        b.ang_vel = r * ((w * inertia - dt_s * ka * err) / denom_a);
        b.inv_inertia_body = DVec3::ONE / denom_a;
        b
    }

    /// Largest displacement of any plank from its rest position, m.
    pub fn max_displacement_m(&self) -> f64 {
        self.planks
            .iter()
            .map(|p| (p.body.pos - p.rest_pos).length())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ravine_has_platforms_at_both_ends_and_a_drop_between() {
        let b = BridgeParams::default();
        let t = b.ravine_terrain(2.0, 3.0, 10.0);
        let mid = b.start_xz.y + 0.5 * b.length_m();
        assert_eq!(t.height(0.0, b.start_xz.y - 1.0), 0.0);
        assert_eq!(t.height(0.0, mid), -2.0);
        assert_eq!(t.height(0.0, b.start_xz.y + b.length_m() + 1.0), 0.0);
        assert_eq!(t.height(0.0, b.start_xz.y + b.length_m() + 4.0), -2.0);
    }

    #[test]
    fn planks_sleep_at_their_weight_equilibrium_and_an_impulse_wakes_one() {
        let mut b = Bridge::new(BridgeParams::default(), 9.8).unwrap();
        assert!(b.planks.iter().all(|p| !p.awake));
        let before = b.planks[3].body;
        b.integrate(0.01, 9.8);
        assert_eq!(b.planks[3].body, before, "a sleeping plank does not move");
        b.apply_impulse(3, DVec3::new(0.0, -5.0, 0.0), before.pos, DVec3::ZERO);
        assert!(b.planks[3].awake && !b.planks[2].awake);
        b.apply_impulse(
            1,
            DVec3::new(0.0, -1.0, 0.0),
            b.planks[1].body.pos,
            DVec3::ZERO,
        );
        b.apply_impulse(3, DVec3::new(0.0, -1.0, 0.0), before.pos, DVec3::ZERO);
        assert_eq!(
            b.awake_planks(),
            &[1, 3],
            "listed once each, in index order"
        );
        for _ in 0..2000 {
            b.integrate(0.01, 9.8);
        }
        // It oscillates, settles and falls asleep again exactly at home.
        assert!(!b.planks[3].awake);
        assert!(b.awake_planks().is_empty());
        assert_eq!(b.planks[3].body.pos, before.pos);
    }
}
