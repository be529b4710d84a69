//! Static terrain: a height function y = h(x, z) built from pieces (flat ground, blocks,
//! ramps, stairs, hills, a sampled height grid). The height is the maximum over the pieces.
//!
//! Everything is in the world frame, +Y up, metres. Transcendentals go through `libm` so the
//! terrain is bit-identical on every platform.

use glam::{DVec2, DVec3};

use crate::error::{check_positive, check_range, ParamError};

/// One piece of terrain. Directions are headings in radians about +Y, 0 = +Z (forward),
/// pi/2 = +X.
#[derive(Debug, Clone, PartialEq)]
pub enum TerrainPiece {
    /// An infinite horizontal plane at `height_m`.
    Flat {
        /// Height of the plane, m.
        height_m: f64,
    },
    /// An axis-aligned box region of horizontal top at `top_m` (platforms, kerbs).
    Block {
        /// Minimum corner (x, z), m.
        min_xz: DVec2,
        /// Maximum corner (x, z), m.
        max_xz: DVec2,
        /// Height of the top face, m.
        top_m: f64,
    },
    /// A ramp that rises at `angle_rad` for `up_length_m` (horizontal), stays level for
    /// `top_length_m`, then descends at the same angle for `down_length_m`. Infinite sideways.
    Ramp {
        /// Foot of the rising slope (x, z), m.
        start_xz: DVec2,
        /// Heading of the uphill direction, rad.
        heading_rad: f64,
        /// Slope angle, rad.
        angle_rad: f64,
        /// Horizontal length of the rising part, m.
        up_length_m: f64,
        /// Horizontal length of the plateau, m.
        top_length_m: f64,
        /// Horizontal length of the descending part, m.
        down_length_m: f64,
    },
    /// A staircase: `steps_up` steps of `rise_m` x `run_m`, a landing of `top_length_m`, then
    /// `steps_down` steps down. Infinite sideways.
    Stairs {
        /// Where the first riser stands (x, z), m.
        start_xz: DVec2,
        /// Heading of the climbing direction, rad.
        heading_rad: f64,
        /// Height of one step, m.
        rise_m: f64,
        /// Depth of one tread, m.
        run_m: f64,
        /// Number of steps going up.
        steps_up: u32,
        /// Length of the landing at the top, m.
        top_length_m: f64,
        /// Number of steps going down after the landing.
        steps_down: u32,
    },
    /// Smooth hills: `amplitude_m * sin(2 pi x / wavelength) * sin(2 pi z / wavelength)`
    /// (the paper's "varying height terrain", Figure 4), plus `offset_m`.
    Hills {
        /// Peak height of the hills, m.
        amplitude_m: f64,
        /// Wavelength of the undulation, m.
        wavelength_m: f64,
        /// Constant added to the hills, m.
        offset_m: f64,
    },
    /// A height grid sampled every `cell_m` from `origin_xz`, `nx` by `nz` samples in row-major
    /// order (x fastest), bilinearly interpolated; outside the grid it does not contribute.
    Grid {
        /// World (x, z) of sample (0, 0), m.
        origin_xz: DVec2,
        /// Sample spacing, m.
        cell_m: f64,
        /// Samples along x.
        nx: usize,
        /// Samples along z.
        nz: usize,
        /// Heights, m, `heights[iz * nx + ix]`.
        heights_m: Vec<f64>,
    },
}

/// The terrain: maximum of its pieces; with no piece it is the plane y = 0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Terrain {
    /// The pieces. Empty means flat ground at y = 0.
    pub pieces: Vec<TerrainPiece>,
}

/// Unit vector of a heading about +Y: 0 -> +Z, pi/2 -> +X, in the (x, z) plane.
pub fn heading_dir_xz(heading_rad: f64) -> DVec2 {
    DVec2::new(libm::sin(heading_rad), libm::cos(heading_rad))
}

/// A staircase's flight as seen from one point, along its climbing direction (m).
struct StairFlight {
    /// Climbing direction (x, z), unit.
    dir: DVec2,
    /// The point's distance along `dir` from the first riser.
    along_m: f64,
    /// Depth of one tread.
    run_m: f64,
    /// Where the way up ends (the landing starts).
    up_len_m: f64,
    /// Where the way down starts (the landing ends).
    down_start_m: f64,
    /// Where the last tread ends.
    down_end_m: f64,
    /// Height of one step.
    rise_m: f64,
}

impl TerrainPiece {
    /// The flight of a `Stairs` piece seen from `p` (x, z); `None` for other pieces.
    fn stair_flight(&self, p: DVec2) -> Option<StairFlight> {
        let TerrainPiece::Stairs {
            start_xz,
            heading_rad,
            rise_m,
            run_m,
            steps_up,
            top_length_m,
            steps_down,
            ..
        } = self
        else {
            return None;
        };
        let dir = heading_dir_xz(*heading_rad);
        let up_len_m = *steps_up as f64 * run_m;
        let down_start_m = up_len_m + top_length_m;
        Some(StairFlight {
            dir,
            along_m: (p - *start_xz).dot(dir),
            run_m: *run_m,
            up_len_m,
            down_start_m,
            down_end_m: down_start_m + *steps_down as f64 * run_m,
            rise_m: *rise_m,
        })
    }

    /// Height and upward unit normal of this piece at (x, z), or `None` where it is absent.
    fn sample(&self, p: DVec2) -> Option<(f64, DVec3)> {
        match self {
            TerrainPiece::Flat { height_m } => Some((*height_m, DVec3::Y)),
            TerrainPiece::Block {
                min_xz,
                max_xz,
                top_m,
            } => (p.x >= min_xz.x && p.x <= max_xz.x && p.y >= min_xz.y && p.y <= max_xz.y)
                .then_some((*top_m, DVec3::Y)),
            TerrainPiece::Ramp {
                start_xz,
                heading_rad,
                angle_rad,
                up_length_m,
                top_length_m,
                down_length_m,
            } => {
                let dir = heading_dir_xz(*heading_rad);
                let s = (p - *start_xz).dot(dir);
                let slope = libm::tan(*angle_rad);
                let top = slope * up_length_m;
                let (h, ds) = if s < 0.0 {
                    return None;
                } else if s < *up_length_m {
                    (slope * s, slope)
                } else if s < up_length_m + top_length_m {
                    (top, 0.0)
                } else if s < up_length_m + top_length_m + down_length_m {
                    (top - slope * (s - up_length_m - top_length_m), -slope)
                } else {
                    return None;
                };
                // Normal of y = h(s): (-dh/ds along dir, 1) normalised.
                let n = DVec3::new(-ds * dir.x, 1.0, -ds * dir.y).normalize();
                Some((h, n))
            }
            TerrainPiece::Stairs {
                start_xz,
                heading_rad,
                rise_m,
                run_m,
                steps_up,
                top_length_m,
                steps_down,
            } => {
                let s = (p - *start_xz).dot(heading_dir_xz(*heading_rad));
                if s < 0.0 {
                    return None;
                }
                let up_len = *steps_up as f64 * run_m;
                let top_h = *steps_up as f64 * rise_m;
                let h = if s < up_len {
                    (libm::floor(s / run_m) + 1.0) * rise_m
                } else if s < up_len + top_length_m {
                    top_h
                } else {
                    let k = libm::floor((s - up_len - top_length_m) / run_m);
                    if k >= *steps_down as f64 {
                        return None;
                    }
                    top_h - (k + 1.0) * rise_m
                };
                Some((h, DVec3::Y))
            }
            TerrainPiece::Hills {
                amplitude_m,
                wavelength_m,
                offset_m,
            } => {
                let k = 2.0 * core::f64::consts::PI / wavelength_m;
                let (sx, cx) = (libm::sin(k * p.x), libm::cos(k * p.x));
                let (sz, cz) = (libm::sin(k * p.y), libm::cos(k * p.y));
                let h = offset_m + amplitude_m * sx * sz;
                let dhdx = amplitude_m * k * cx * sz;
                let dhdz = amplitude_m * k * sx * cz;
                Some((h, DVec3::new(-dhdx, 1.0, -dhdz).normalize()))
            }
            TerrainPiece::Grid {
                origin_xz,
                cell_m,
                nx,
                nz,
                heights_m,
            } => {
                let g = (p - *origin_xz) / *cell_m;
                if g.x < 0.0 || g.y < 0.0 || g.x > (*nx - 1) as f64 || g.y > (*nz - 1) as f64 {
                    return None;
                }
                let ix = (libm::floor(g.x) as usize).min(nx - 2);
                let iz = (libm::floor(g.y) as usize).min(nz - 2);
                let (fx, fz) = (g.x - ix as f64, g.y - iz as f64);
                let at = |i: usize, j: usize| heights_m[j * nx + i];
                let (h00, h10, h01, h11) = (
                    at(ix, iz),
                    at(ix + 1, iz),
                    at(ix, iz + 1),
                    at(ix + 1, iz + 1),
                );
                let h = h00 * (1.0 - fx) * (1.0 - fz)
                    + h10 * fx * (1.0 - fz)
                    + h01 * (1.0 - fx) * fz
                    + h11 * fx * fz;
                let dhdx = ((h10 - h00) * (1.0 - fz) + (h11 - h01) * fz) / cell_m;
                let dhdz = ((h01 - h00) * (1.0 - fx) + (h11 - h10) * fx) / cell_m;
                Some((h, DVec3::new(-dhdx, 1.0, -dhdz).normalize()))
            }
        }
    }

    /// Checks the piece's numbers; `index` names it in the error.
    pub fn validate(&self, index: usize) -> Result<(), ParamError> {
        let f = |name: &str| format!("world.terrain[{index}].{name}");
        let big = 1.0e5;
        match self {
            TerrainPiece::Flat { height_m } => check_range(&f("height_m"), *height_m, -big, big),
            TerrainPiece::Block {
                min_xz,
                max_xz,
                top_m,
            } => {
                check_range(&f("min_x"), min_xz.x, -big, max_xz.x)?;
                check_range(&f("min_z"), min_xz.y, -big, max_xz.y)?;
                check_range(&f("max_x"), max_xz.x, min_xz.x, big)?;
                check_range(&f("max_z"), max_xz.y, min_xz.y, big)?;
                check_range(&f("top_m"), *top_m, -big, big)
            }
            TerrainPiece::Ramp {
                start_xz,
                heading_rad,
                angle_rad,
                up_length_m,
                top_length_m,
                down_length_m,
            } => {
                check_range(&f("start_x"), start_xz.x, -big, big)?;
                check_range(&f("start_z"), start_xz.y, -big, big)?;
                check_range(&f("heading_rad"), *heading_rad, -10.0, 10.0)?;
                check_range(&f("angle_rad"), *angle_rad, 0.0, 1.2)?;
                check_range(&f("up_length_m"), *up_length_m, 0.0, big)?;
                check_range(&f("top_length_m"), *top_length_m, 0.0, big)?;
                check_range(&f("down_length_m"), *down_length_m, 0.0, big)
            }
            TerrainPiece::Stairs {
                start_xz,
                heading_rad,
                rise_m,
                run_m,
                steps_up,
                top_length_m,
                steps_down,
            } => {
                check_range(&f("start_x"), start_xz.x, -big, big)?;
                check_range(&f("start_z"), start_xz.y, -big, big)?;
                check_range(&f("heading_rad"), *heading_rad, -10.0, 10.0)?;
                check_range(&f("rise_m"), *rise_m, 0.0, 1.0)?;
                check_positive(&f("run_m"), *run_m, 10.0)?;
                check_range(&f("steps_up"), *steps_up as f64, 0.0, 1000.0)?;
                check_range(&f("top_length_m"), *top_length_m, 0.0, big)?;
                check_range(&f("steps_down"), *steps_down as f64, 0.0, 1000.0)
            }
            TerrainPiece::Hills {
                amplitude_m,
                wavelength_m,
                offset_m,
            } => {
                check_range(&f("amplitude_m"), *amplitude_m, 0.0, 10.0)?;
                check_positive(&f("wavelength_m"), *wavelength_m, big)?;
                check_range(&f("offset_m"), *offset_m, -big, big)
            }
            TerrainPiece::Grid {
                origin_xz,
                cell_m,
                nx,
                nz,
                heights_m,
            } => {
                check_range(&f("origin_x"), origin_xz.x, -big, big)?;
                check_range(&f("origin_z"), origin_xz.y, -big, big)?;
                check_positive(&f("cell_m"), *cell_m, big)?;
                check_range(&f("nx"), *nx as f64, 2.0, 1.0e6)?;
                check_range(&f("nz"), *nz as f64, 2.0, 1.0e6)?;
                if heights_m.len() != nx * nz {
                    return Err(ParamError::new(
                        f("heights_m.len"),
                        heights_m.len() as f64,
                        format!("exactly nx * nz = {}", nx * nz),
                    ));
                }
                for (i, h) in heights_m.iter().enumerate() {
                    check_range(&f(&format!("heights_m[{i}]")), *h, -big, big)?;
                }
                Ok(())
            }
        }
    }
}

/// The height of the terrain's bottomless void, where no piece covers a point, m.
pub const VOID_HEIGHT_M: f64 = -1.0e3;

impl Terrain {
    /// Flat ground at y = 0.
    pub fn flat() -> Self {
        Self {
            pieces: vec![TerrainPiece::Flat { height_m: 0.0 }],
        }
    }

    /// Height (m) and upward unit normal of the terrain at world (x, z).
    /// Where no piece covers the point the terrain is a bottomless void at -1e3 m.
    #[inline]
    pub fn sample(&self, x: f64, z: f64) -> (f64, DVec3) {
        // Flat ground answers without looking at the point (inlined at the call sites).
        match self.pieces.as_slice() {
            [] => (0.0, DVec3::Y),
            [TerrainPiece::Flat { height_m }] => (*height_m, DVec3::Y),
            _ => self.sample_pieces(x, z),
        }
    }

    /// [`Self::sample`] over every piece: the highest present at (x, z).
    fn sample_pieces(&self, x: f64, z: f64) -> (f64, DVec3) {
        let p = DVec2::new(x, z);
        let mut best = (VOID_HEIGHT_M, DVec3::Y);
        for piece in &self.pieces {
            if let Some((h, n)) = piece.sample(p) {
                if h > best.0 {
                    best = (h, n);
                }
            }
        }
        best
    }

    /// The height (m) when the terrain is one flat plane everywhere (no pieces, or a single
    /// `Flat` piece), so callers can skip sampling it.
    #[inline]
    pub fn flat_height(&self) -> Option<f64> {
        match self.pieces.as_slice() {
            [] => Some(0.0),
            [TerrainPiece::Flat { height_m }] => Some(*height_m),
            _ => None,
        }
    }

    /// Height of the terrain at world (x, z), m.
    pub fn height(&self, x: f64, z: f64) -> f64 {
        self.sample(x, z).0
    }

    /// Moves a foothold at world (x, z) onto the middle of a stair tread when it falls on a
    /// staircase, so the whole sole rests on one tread (the rest of the terrain is left as
    /// it is). Returns the adjusted (x, z).
    #[inline]
    pub fn snap_foothold(&self, x: f64, z: f64) -> (f64, f64) {
        if self.flat_height().is_some() {
            return (x, z);
        }
        self.snap_foothold_to_stairs(x, z)
    }

    /// The tread depth (m) of the shallowest staircase whose flight, extended by `margin_m`
    /// before its first and after its last tread along its climbing direction, contains world
    /// (x, z); `None` away from every staircase (and at once on flat ground).
    #[inline]
    pub fn stairs_run_near(&self, x: f64, z: f64, margin_m: f64) -> Option<f64> {
        self.stairs_near(x, z, margin_m).map(|(run_m, _)| run_m)
    }

    /// [`Self::stairs_run_near`] with that staircase's climbing direction (x, z), unit.
    #[inline]
    pub fn stairs_near(&self, x: f64, z: f64, margin_m: f64) -> Option<(f64, DVec2)> {
        if self.flat_height().is_some() {
            return None;
        }
        let p = DVec2::new(x, z);
        let mut shallowest: Option<(f64, DVec2)> = None;
        for flight in self.pieces.iter().filter_map(|piece| piece.stair_flight(p)) {
            if flight.along_m >= -margin_m
                && flight.along_m <= flight.down_end_m + margin_m
                && shallowest.is_none_or(|(r, _)| flight.run_m < r)
            {
                shallowest = Some((flight.run_m, flight.dir));
            }
        }
        shallowest
    }

    /// The highest step (m) of the staircases whose flight, extended by `margin_m` as in
    /// [`Self::stairs_run_near`], contains world (x, z); `None` away from every staircase.
    pub fn stairs_rise_near(&self, x: f64, z: f64, margin_m: f64) -> Option<f64> {
        if self.flat_height().is_some() {
            return None;
        }
        let p = DVec2::new(x, z);
        self.pieces
            .iter()
            .filter_map(|piece| piece.stair_flight(p))
            .filter(|f| f.along_m >= -margin_m && f.along_m <= f.down_end_m + margin_m)
            .map(|f| f.rise_m)
            .reduce(f64::max)
    }

    /// [`Self::snap_foothold`] over every piece.
    fn snap_foothold_to_stairs(&self, x: f64, z: f64) -> (f64, f64) {
        let p = DVec2::new(x, z);
        for f in self.pieces.iter().filter_map(|piece| piece.stair_flight(p)) {
            let s = f.along_m;
            let tread_start = if s >= 0.0 && s < f.up_len_m {
                Some(0.0)
            } else if s >= f.down_start_m && s < f.down_end_m {
                Some(f.down_start_m)
            } else {
                None
            };
            if let Some(origin) = tread_start {
                let k = libm::floor((s - origin) / f.run_m);
                let centre = origin + (k + 0.5) * f.run_m;
                let q = p + f.dir * (centre - s);
                return (q.x, q.y);
            }
        }
        (x, z)
    }

    /// Checks every piece.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.pieces
            .iter()
            .enumerate()
            .try_for_each(|(i, p)| p.validate(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Five steps of 0.15 x 0.3 m up from z = `start_z`, a 1 m landing, five steps down.
    fn five_steps_up_and_down(start_z: f64) -> Terrain {
        Terrain {
            pieces: vec![
                TerrainPiece::Flat { height_m: 0.0 },
                TerrainPiece::Stairs {
                    start_xz: DVec2::new(0.0, start_z),
                    heading_rad: 0.0,
                    rise_m: 0.15,
                    run_m: 0.3,
                    steps_up: 5,
                    top_length_m: 1.0,
                    steps_down: 5,
                },
            ],
        }
    }

    #[test]
    fn stairs_are_found_near_their_flight_and_not_elsewhere() {
        let t = five_steps_up_and_down(2.0);
        // The flight spans z = 2 .. 6 (5 + 5 treads of 0.3 m and a 1 m landing).
        for (z, want) in [
            (0.4, None),
            (0.6, Some(0.3)),
            (3.0, Some(0.3)),
            (7.4, Some(0.3)),
            (7.6, None),
        ] {
            assert_eq!(t.stairs_run_near(5.0, z, 1.5), want, "z = {z}");
        }
        let flat = Terrain::default();
        assert_eq!(flat.stairs_run_near(0.0, 3.0, 1.5), None);
    }

    #[test]
    fn stairs_rise_one_step_per_run_and_come_down() {
        let t = five_steps_up_and_down(1.0);
        assert_eq!(t.height(0.0, 0.5), 0.0);
        assert!((t.height(0.0, 1.1) - 0.15).abs() < 1e-12);
        assert!((t.height(0.0, 2.45) - 0.75).abs() < 1e-12);
        assert!((t.height(0.0, 3.0) - 0.75).abs() < 1e-12);
        assert!((t.height(0.0, 3.55) - 0.60).abs() < 1e-12);
        assert_eq!(t.height(0.0, 5.0), 0.0);
    }

    #[test]
    fn ramp_normal_tilts_against_the_climb() {
        let angle = 10f64.to_radians();
        let t = Terrain {
            pieces: vec![TerrainPiece::Ramp {
                start_xz: DVec2::ZERO,
                heading_rad: 0.0,
                angle_rad: angle,
                up_length_m: 5.0,
                top_length_m: 1.0,
                down_length_m: 5.0,
            }],
        };
        let (h, n) = t.sample(0.0, 2.0);
        assert!((h - 2.0 * angle.tan()).abs() < 1e-12);
        assert!((n.y - angle.cos()).abs() < 1e-12);
        assert!(n.z < 0.0);
    }

    #[test]
    fn grid_interpolates_bilinearly() {
        let t = Terrain {
            pieces: vec![TerrainPiece::Grid {
                origin_xz: DVec2::ZERO,
                cell_m: 1.0,
                nx: 2,
                nz: 2,
                heights_m: vec![0.0, 1.0, 1.0, 2.0],
            }],
        };
        assert!((t.height(0.5, 0.5) - 1.0).abs() < 1e-12);
        assert!(t.validate().is_ok());
    }
}
