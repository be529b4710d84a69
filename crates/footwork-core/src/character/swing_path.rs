//! The swing foot's path: a cubic Hermite segment from where the foot is, at the velocity it
//! moves, to where and how it should arrive, re-planned every step. A goal that moves changes
//! the foot's acceleration, never its position or velocity.

use std::ops::{Add, Mul, Sub};

/// A position and a velocity on one segment end (m, m/s; `f64` for the height, `DVec3` for
/// the horizontal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct PathPoint<T> {
    /// Position, m.
    pub pos: T,
    /// Velocity, m/s.
    pub vel: T,
}

/// What a segment needs of its values: a vector space over `f64` with a length.
pub(super) trait PathValue:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self>
{
    /// The length, in the value's unit.
    fn magnitude(self) -> f64;
}

impl PathValue for f64 {
    fn magnitude(self) -> f64 {
        self.abs()
    }
}

impl PathValue for glam::DVec3 {
    fn magnitude(self) -> f64 {
        self.length()
    }
}

/// The point `t_s` (s, `0 <= t_s <= duration_s`) along the cubic Hermite segment that leaves
/// `from` and arrives at `to` after `duration_s` (s, positive).
pub(super) fn hermite_at<T: PathValue>(
    from: PathPoint<T>,
    to: PathPoint<T>,
    duration_s: f64,
    t_s: f64,
) -> PathPoint<T> {
    let s = t_s / duration_s;
    let s2 = s * s;
    let s3 = s2 * s;
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = 3.0 * s2 - 2.0 * s3;
    let h11 = s3 - s2;
    let pos =
        from.pos * h00 + from.vel * (h10 * duration_s) + to.pos * h01 + to.vel * (h11 * duration_s);
    let dh00 = 6.0 * (s2 - s);
    let dh10 = 3.0 * s2 - 4.0 * s + 1.0;
    let dh11 = 3.0 * s2 - 2.0 * s;
    let vel = (from.pos - to.pos) * (dh00 / duration_s) + from.vel * dh10 + to.vel * dh11;
    PathPoint { pos, vel }
}

/// The largest acceleration on the segment from `from` to `to` over `duration_s` (s), m/s^2:
/// a cubic's acceleration is linear in time, so its largest is at one of the ends.
pub(super) fn hermite_peak_acceleration<T: PathValue>(
    from: PathPoint<T>,
    to: PathPoint<T>,
    duration_s: f64,
) -> f64 {
    let inv_t = 1.0 / duration_s;
    let gap = (to.pos - from.pos) * (6.0 * inv_t * inv_t);
    let at_start = gap - (from.vel * 4.0 + to.vel * 2.0) * inv_t;
    let at_end = (from.vel * 2.0 + to.vel * 4.0) * inv_t - gap;
    at_start.magnitude().max(at_end.magnitude())
}

/// The time (s) the segment from `from` to `to` takes: `wanted_s`, or longer, by steps of
/// [`DURATION_GROWTH`] up to `longest_s`, until its peak acceleration is within
/// `max_acceleration_mps2`; never under `shortest_s` (one step: a segment ends at its goal).
pub(super) fn segment_duration_s<T: PathValue>(
    from: PathPoint<T>,
    to: PathPoint<T>,
    wanted_s: f64,
    shortest_s: f64,
    longest_s: f64,
    max_acceleration_mps2: f64,
) -> f64 {
    let mut duration_s = wanted_s.max(shortest_s);
    while duration_s < longest_s
        && hermite_peak_acceleration(from, to, duration_s) > max_acceleration_mps2
    {
        duration_s = (duration_s * DURATION_GROWTH).min(longest_s);
    }
    duration_s
}

/// The factor a segment's time grows by while its acceleration is over the limit (10%: the
/// acceleration falls by about a fifth at each, so a few steps settle it).
const DURATION_GROWTH: f64 = 1.1;

#[cfg(test)]
mod tests {
    use super::*;

    fn at(pos: f64, vel: f64) -> PathPoint<f64> {
        PathPoint { pos, vel }
    }

    #[test]
    fn a_segment_leaves_and_arrives_as_asked() {
        let (from, to) = (at(0.2, -1.0), at(1.0, 0.5));
        let start = hermite_at(from, to, 0.4, 0.0);
        let end = hermite_at(from, to, 0.4, 0.4);
        assert!((start.pos - 0.2).abs() < 1e-12 && (start.vel + 1.0).abs() < 1e-12);
        assert!((end.pos - 1.0).abs() < 1e-12 && (end.vel - 0.5).abs() < 1e-12);
    }

    #[test]
    fn re_planned_from_its_own_point_a_segment_is_the_same_curve() {
        // A goal that does not move: re-planning each step from the point reached follows
        // the one cubic (the foot's path does not depend on the step).
        let (from, to) = (at(0.0, 0.0), at(0.8, 0.0));
        let mut p = from;
        for k in 0..40 {
            let left_s = 0.4 - 0.01 * k as f64;
            p = hermite_at(p, to, left_s, 0.01);
            let once = hermite_at(from, to, 0.4, 0.01 * (k + 1) as f64);
            assert!((p.pos - once.pos).abs() < 1e-9 && (p.vel - once.vel).abs() < 1e-9);
        }
    }

    #[test]
    fn rest_to_rest_peaks_at_six_times_the_gap_over_the_time_squared() {
        // x = d (3 s^2 - 2 s^3): x'' = 6 d / T^2 at the ends, x' = 1.5 d / T at the middle.
        let (from, to) = (at(0.0, 0.0), at(0.8, 0.0));
        let a = hermite_peak_acceleration(from, to, 0.4);
        assert!((a - 6.0 * 0.8 / 0.16).abs() < 1e-9);
        let mid = hermite_at(from, to, 0.4, 0.2);
        assert!((mid.vel - 1.5 * 0.8 / 0.4).abs() < 1e-12);
    }

    #[test]
    fn a_goal_too_near_in_time_takes_longer_within_the_limits() {
        let (from, to) = (at(0.0, 0.0), at(0.3, 0.0));
        let t = segment_duration_s(from, to, 0.05, 0.01, 1.0, 100.0);
        assert!(hermite_peak_acceleration(from, to, t) <= 100.0);
        assert!(t >= (6.0 * 0.3 / 100.0f64).sqrt() && t < 1.1 * (6.0 * 0.3 / 100.0f64).sqrt());
        assert_eq!(segment_duration_s(from, to, 0.05, 0.01, 0.1, 100.0), 0.1);
        assert_eq!(segment_duration_s(from, to, 0.5, 0.01, 1.0, 100.0), 0.5);
    }
}
