//! The support region: the convex hull of the stance feet's soles (each a rectangle of the
//! foot's length and width about its contact point), in the horizontal (x, z) plane.
//! Fixed-size, allocation-free: at most two feet of four corners.

use glam::DVec2;

/// A convex polygon of at most 8 vertices, counter-clockwise, in (x, z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportPolygon {
    points: [DVec2; 8],
    len: usize,
    /// For a single sole: its centre, toe direction and half extents, for the fast paths.
    rectangle: Option<(DVec2, DVec2, f64, f64)>,
}

/// The point of one sole nearest to `p` (itself when inside): the sole is the rectangle of
/// centre `centre`, unit toe direction `toe_dir` and half length / half width `half_length_m`,
/// `half_width_m` (m), all in (x, z). What [`SupportPolygon::clamp`] does for a single foot,
/// without building the polygon.
#[inline]
pub fn clamp_to_sole(
    p: DVec2,
    centre: DVec2,
    toe_dir: DVec2,
    half_length_m: f64,
    half_width_m: f64,
) -> DVec2 {
    let side = DVec2::new(toe_dir.y, -toe_dir.x);
    let d = p - centre;
    let (along, across) = (d.dot(toe_dir), d.dot(side));
    // Inside (the usual case): `p` itself, which does not wait on the projections.
    if along.abs() <= half_length_m && across.abs() <= half_width_m {
        return p;
    }
    centre
        + toe_dir * along.clamp(-half_length_m, half_length_m)
        + side * across.clamp(-half_width_m, half_width_m)
}

fn cross(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

impl SupportPolygon {
    /// The hull of the soles of the given feet: centre (x, z), heading direction (unit, x z),
    /// length and width in m.
    pub fn from_feet(feet: &[(DVec2, DVec2)], length_m: f64, width_m: f64) -> Self {
        if let [(c, fwd)] = feet {
            // One sole is its own hull: its corners, counter-clockwise.
            let side = DVec2::new(fwd.y, -fwd.x);
            let (hl, hw) = (0.5 * length_m, 0.5 * width_m);
            let mut points = [DVec2::ZERO; 8];
            points[0] = *c - *fwd * hl - side * hw;
            points[1] = *c - *fwd * hl + side * hw;
            points[2] = *c + *fwd * hl + side * hw;
            points[3] = *c + *fwd * hl - side * hw;
            let rectangle = Some((*c, *fwd, hl, hw));
            let poly = Self {
                points,
                len: 4,
                rectangle,
            };
            if poly.is_counter_clockwise() {
                return poly;
            }
            points.swap(1, 3);
            return Self {
                points,
                len: 4,
                rectangle,
            };
        }
        let mut corners = [DVec2::ZERO; 8];
        let mut n = 0;
        for &(c, fwd) in feet.iter().take(2) {
            let side = DVec2::new(fwd.y, -fwd.x);
            for (a, b) in [(1.0, 1.0), (1.0, -1.0), (-1.0, -1.0), (-1.0, 1.0)] {
                corners[n] = c + fwd * (a * 0.5 * length_m) + side * (b * 0.5 * width_m);
                n += 1;
            }
        }
        Self::hull(&mut corners[..n])
    }

    /// Andrew's monotone chain on a small fixed set of points.
    fn hull(pts: &mut [DVec2]) -> Self {
        pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        let mut out = [DVec2::ZERO; 8];
        let mut k = 0usize;
        let mut buf = [DVec2::ZERO; 17];
        for &p in pts.iter() {
            while k >= 2 && cross(buf[k - 2], buf[k - 1], p) <= 0.0 {
                k -= 1;
            }
            buf[k] = p;
            k += 1;
        }
        let lower = k + 1;
        for &p in pts.iter().rev().skip(1) {
            while k >= lower && cross(buf[k - 2], buf[k - 1], p) <= 0.0 {
                k -= 1;
            }
            buf[k] = p;
            k += 1;
        }
        let len = k.saturating_sub(1).clamp(0, 8);
        out[..len].copy_from_slice(&buf[..len]);
        Self {
            points: out,
            len,
            rectangle: None,
        }
    }

    fn is_counter_clockwise(&self) -> bool {
        let p = self.points();
        p.len() < 3 || cross(p[0], p[1], p[2]) > 0.0
    }

    /// The polygon's vertices, counter-clockwise.
    pub fn points(&self) -> &[DVec2] {
        &self.points[..self.len]
    }

    /// Signed distance from `p` to the boundary: negative inside, positive outside, m.
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        if let Some((c, fwd, hl, hw)) = self.rectangle {
            // In the sole's own frame: a box distance.
            let d = p - c;
            let local = DVec2::new(d.dot(fwd).abs() - hl, d.perp_dot(fwd).abs() - hw);
            let outside = local.max(DVec2::ZERO).length();
            return outside + local.x.max(local.y).min(0.0);
        }
        let pts = self.points();
        if pts.len() < 3 {
            return pts.first().map_or(f64::INFINITY, |q| (p - *q).length());
        }
        let mut inside = true;
        let mut best = f64::INFINITY;
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            if cross(a, b, p) < 0.0 {
                inside = false;
            }
            best = best.min(distance_to_segment(p, a, b));
        }
        if inside {
            -best
        } else {
            best
        }
    }

    /// The point of the polygon closest to `p` (`p` itself when inside).
    pub fn clamp(&self, p: DVec2) -> DVec2 {
        if let Some((c, fwd, hl, hw)) = self.rectangle {
            return clamp_to_sole(p, c, fwd, hl, hw);
        }
        let pts = self.points();
        if pts.len() < 3 {
            if pts.is_empty() || self.signed_distance(p) <= 0.0 {
                return p;
            }
        } else if !(0..pts.len()).any(|i| {
            let next = if i + 1 == pts.len() { 0 } else { i + 1 };
            cross(pts[i], pts[next], p) < 0.0
        }) {
            // Inside, as `signed_distance` finds it (no edge has `p` on its outer side),
            // without the distances to the edges.
            return p;
        }
        let mut best = pts[0];
        let mut best_d = f64::INFINITY;
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            let q = closest_on_segment(p, a, b);
            let d = (q - p).length_squared();
            // On an edge: `signed_distance` is 0 there (its distance is the root of this
            // `d`), and the point is its own clamp.
            if d == 0.0 {
                return p;
            }
            if d < best_d {
                best_d = d;
                best = q;
            }
        }
        best
    }

    /// Centroid of the vertices.
    pub fn center(&self) -> DVec2 {
        let pts = self.points();
        pts.iter().copied().sum::<DVec2>() / pts.len().max(1) as f64
    }
}

fn closest_on_segment(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
    a + ab * t
}

fn distance_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    (p - closest_on_segment(p, a, b)).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clamp as `signed_distance` defines inside: `p` itself where the signed distance
    /// is not positive, else the nearest point of the edges.
    fn clamp_by_signed_distance(poly: &SupportPolygon, p: DVec2) -> DVec2 {
        let pts = poly.points();
        if pts.is_empty() || poly.signed_distance(p) <= 0.0 {
            return p;
        }
        let mut best = pts[0];
        let mut best_d = f64::INFINITY;
        for i in 0..pts.len() {
            let q = closest_on_segment(p, pts[i], pts[(i + 1) % pts.len()]);
            let d = (q - p).length_squared();
            if d < best_d {
                best_d = d;
                best = q;
            }
        }
        best
    }

    #[test]
    fn the_hulls_clamp_is_the_signed_distances_bit_for_bit() {
        // Two soles, side by side and one ahead and turned, and points over and around them:
        // a grid, the vertices, points along the edges and just off them.
        let (fwd, turned) = (DVec2::new(0.0, 1.0), DVec2::new(0.3, 0.9).normalize());
        let polys = [
            SupportPolygon::from_feet(
                &[(DVec2::new(0.1, 0.0), fwd), (DVec2::new(-0.1, 0.0), fwd)],
                0.26,
                0.1,
            ),
            SupportPolygon::from_feet(
                &[
                    (DVec2::new(0.12, 0.31), turned),
                    (DVec2::new(-0.07, -0.2), fwd),
                ],
                0.26,
                0.1,
            ),
        ];
        for poly in &polys {
            let pts = poly.points();
            let mut queries: Vec<DVec2> = pts.to_vec();
            for i in 0..pts.len() {
                let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
                for k in 0..=16 {
                    let on = a + (b - a) * (k as f64 / 16.0);
                    let out = DVec2::new(b.y - a.y, a.x - b.x) * 1e-9;
                    queries.extend([on, on + out, on - out]);
                }
            }
            for i in -40..=40 {
                for j in -40..=40 {
                    queries.push(DVec2::new(i as f64 * 0.0123, j as f64 * 0.0171));
                }
            }
            for q in queries {
                let (got, want) = (poly.clamp(q), clamp_by_signed_distance(poly, q));
                assert_eq!(
                    (got.x.to_bits(), got.y.to_bits()),
                    (want.x.to_bits(), want.y.to_bits()),
                    "{q}"
                );
            }
        }
    }

    #[test]
    fn two_feet_make_a_hull_containing_the_midpoint() {
        let fwd = DVec2::new(0.0, 1.0);
        let poly = SupportPolygon::from_feet(
            &[(DVec2::new(0.1, 0.0), fwd), (DVec2::new(-0.1, 0.0), fwd)],
            0.2,
            0.08,
        );
        assert_eq!(poly.points().len(), 4);
        let one = SupportPolygon::from_feet(&[(DVec2::new(0.1, 0.0), fwd)], 0.2, 0.08);
        assert!(one.signed_distance(DVec2::new(0.1, 0.05)) < 0.0);
        assert!((one.signed_distance(DVec2::new(0.1, 0.2)) - 0.1).abs() < 1e-12);
        assert!(one.is_counter_clockwise());
        // The fast paths agree with the general polygon code.
        let general = SupportPolygon {
            rectangle: None,
            ..one
        };
        for q in [
            DVec2::new(0.1, 0.05),
            DVec2::new(0.3, 0.3),
            DVec2::new(-0.2, 0.0),
            DVec2::new(0.12, -0.11),
        ] {
            assert!((one.signed_distance(q) - general.signed_distance(q)).abs() < 1e-12);
            assert!((one.clamp(q) - general.clamp(q)).length() < 1e-12);
        }
        assert!((poly.signed_distance(DVec2::ZERO) + 0.1).abs() < 1e-12);
        assert!((poly.signed_distance(DVec2::new(0.0, 0.3)) - 0.2).abs() < 1e-12);
        let c = poly.clamp(DVec2::new(0.0, 0.3));
        assert!((c - DVec2::new(0.0, 0.1)).length() < 1e-12);
    }
}
