//! The surface query: the highest support under a world point (x, z), a bridge plank if one
//! covers it, else the terrain. Every stage of the step asks it where the ground is.

use glam::DVec3;

use crate::bridge::Bridge;
use crate::character::SupportBody;
use crate::terrain::Terrain;

/// A sampled surface point.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SurfacePoint {
    /// Height of the surface, world, m.
    pub height_m: f64,
    /// Upward unit normal, world.
    pub normal: DVec3,
    /// The body the surface belongs to.
    pub body: SupportBody,
}

/// The surface a step stands on: the terrain and the bridge (read-only during the
/// characters' steps), with the level-plane shortcut of a flat world.
#[derive(Clone, Copy)]
pub(crate) struct Surface<'a> {
    /// The static terrain.
    pub terrain: &'a Terrain,
    /// The bridge, if any.
    pub bridge: Option<&'a Bridge>,
    /// The height of the whole surface when it is one level plane (flat terrain and no
    /// bridge), m: then every height query is this number.
    pub level_ground_m: Option<f64>,
}

impl Surface<'_> {
    /// The highest surface under world (x, z), with its normal and body ([`surface_at`]).
    pub fn at(&self, x: f64, z: f64) -> SurfacePoint {
        surface_at(self.terrain, self.bridge, x, z)
    }

    /// The surface height (m) at world (x, z): the level plane's when the surface is one,
    /// else [`Self::at`]'s.
    #[inline]
    pub fn height(&self, x: f64, z: f64) -> f64 {
        match self.level_ground_m {
            Some(h) => h,
            None => self.at(x, z).height_m,
        }
    }
}

/// Highest surface under world (x, z): a bridge plank if one covers it, else the terrain.
pub(crate) fn surface_at(
    terrain: &Terrain,
    bridge: Option<&Bridge>,
    x: f64,
    z: f64,
) -> SurfacePoint {
    let (h, n) = terrain.sample(x, z);
    let mut best = SurfacePoint {
        height_m: h,
        normal: n,
        body: SupportBody::Ground,
    };
    if let Some(b) = bridge {
        if let Some(k) = b.plank_at(x, z) {
            let (hp, np) = b.top_surface(k, x, z);
            if hp > best.height_m {
                best = SurfacePoint {
                    height_m: hp,
                    normal: np,
                    body: SupportBody::Plank(k),
                };
            }
        }
    }
    best
}
