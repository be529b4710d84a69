//! The step planner's equations: Eq 7 (step distance from energy, with terrain height change)
//! and Eq 8 (push/pull bias), and the capture-point offsets that steer the speed.

use glam::{DVec2, DVec3};

/// Eq 7: horizontal distance d (m) from the CoM's ground projection, along the velocity, at
/// which to place the foot so the pendulum vaults to rest over it (v' = 0):
/// `d = v / (2 g) * sqrt(v^2 + 4 g (h - s))`.
///
/// `v`: horizontal CoM speed, m/s; `h_minus_s`: CoM height above the current support minus
/// the height change s of the new foothold (stairs up: s > 0), m; `g`: gravity, m/s^2.
/// Derived from Eq 6 with `h' = sqrt((h - s)^2 + d^2)`. A non-positive `h_minus_s` (foothold
/// above the CoM) gives 0.
pub fn step_distance_eq7(v: f64, h_minus_s: f64, g: f64) -> f64 {
    let inner = v * v + 4.0 * g * h_minus_s.max(0.0);
    v.abs() / (2.0 * g) * inner.sqrt()
}

/// Eq 7 as a horizontal vector: the step `d` (m) along the horizontal velocity `v` (m/s,
/// world (x, z)), i.e. `v / |v| * step_distance_eq7(|v|, h_minus_s, g)`, computed as
/// `v / (2 g) * sqrt(|v|^2 + 4 g (h - s))` without normalizing `v` (zero for `v = 0`).
/// `inv_g` is `1 / g` (s^2/m).
pub fn step_offset_eq7(v: DVec2, h_minus_s: f64, g: f64, inv_g: f64) -> DVec2 {
    let inner = v.length_squared() + 4.0 * g * h_minus_s.max(0.0);
    v * (0.5 * inv_g * inner.sqrt())
}

/// Eq 8: the bias beta (non-dimensional) that a sustained external force needs,
/// `beta = (b . F_p) / ((u . a) |F_g|)`.
///
/// `force_along_walk_n`: `b . F_p`, the external force (N) along the walking direction b;
/// `leg_alignment`: `u . a`, the cosine between the leg axis and gravity (1 for a vertical
/// leg); `weight_n`: `|F_g| = m g`, N. For a horizontal force this is `tan(theta)` of the lean.
pub fn pull_bias_beta(force_along_walk_n: f64, leg_alignment: f64, weight_n: f64) -> f64 {
    force_along_walk_n / (leg_alignment.max(0.1) * weight_n)
}

/// Eq 8, applied to the foothold: `d' = d + beta k_p` as a horizontal offset vector (m).
/// The force is taken in 3D, so a sideways pull shifts the foothold sideways as well;
/// `sustained_force_n` is the horizontal external force, N; `gain_m` the paper's k_p (0.4).
pub fn pull_bias_offset(sustained_force_n: DVec3, weight_n: f64, gain_m: f64) -> DVec3 {
    let horizontal = DVec3::new(sustained_force_n.x, 0.0, sustained_force_n.z);
    // No force (the usual case): no square root.
    let magnitude_sq = horizontal.length_squared();
    if magnitude_sq < 1e-18 {
        return DVec3::ZERO;
    }
    let magnitude = magnitude_sq.sqrt();
    let beta = pull_bias_beta(magnitude, 1.0, weight_n);
    horizontal / magnitude * (beta * gain_m)
}

/// The lowest CoM height above the support the pendulum is taken at, m: a collapsing body
/// does not give an infinite frequency.
pub const MIN_PENDULUM_HEIGHT_M: f64 = 0.05;

/// Linear inverted pendulum frequency `w = sqrt(g / h)`, 1/s, for CoM height `h_m` above the
/// support and gravity `g`.
pub fn pendulum_frequency(g: f64, h_m: f64) -> f64 {
    // sqrt(g h) / h: the root and the reciprocal at once rather than a division and then a
    // root (the planner's touchdown prediction waits on it).
    let h = h_m.max(MIN_PENDULUM_HEIGHT_M);
    (g * h).sqrt() * (1.0 / h)
}

/// The square of [`pendulum_frequency`], `g / h` (1/s^2), without the square root.
pub fn pendulum_frequency_squared(g: f64, h_m: f64) -> f64 {
    g / h_m.max(MIN_PENDULUM_HEIGHT_M)
}

/// Capture-point offsets for steady walking (after Englsberger et al. 2015): placing the foot
/// `b` short of the capture point lets the body move past it so the next step starts with the
/// same state. Returns (forward offset, lateral offset) in m for a step of `step_length_m`,
/// lateral spacing `step_width_m` and duration `step_time_s` at pendulum frequency `omega`.
pub fn steady_gait_offsets(
    step_length_m: f64,
    step_width_m: f64,
    step_time_s: f64,
    omega: f64,
) -> (f64, f64) {
    let e = crate::math::exp(omega * step_time_s);
    // One division for both: 1/(e - 1) = (e + 1)/(e^2 - 1) and 1/(e + 1) = (e - 1)/(e^2 - 1).
    let inv = 1.0 / (e * e - 1.0);
    (
        step_length_m * ((e + 1.0) * inv),
        step_width_m * ((e - 1.0) * inv),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq7_matches_model_notes_values() {
        assert!((step_distance_eq7(0.5, 1.0, 9.8) - 0.16).abs() < 5e-3);
        assert!((step_distance_eq7(1.0, 1.0, 9.8) - 0.3235).abs() < 1e-4);
        assert!((step_distance_eq7(2.0, 1.0, 9.8) - 0.67).abs() < 5e-3);
    }

    #[test]
    fn eq7_tends_to_the_capture_point_for_small_speed() {
        let v = 1e-3;
        let cp = v * (1.0f64 / 9.8).sqrt();
        assert!((step_distance_eq7(v, 1.0, 9.8) - cp).abs() / cp < 1e-6);
    }

    #[test]
    fn eq7_solves_the_energy_balance_of_eq6() {
        // 1/2 v^2 + g (h - s) = g sqrt((h - s)^2 + d^2)
        for (v, hs) in [(0.7, 1.0), (1.3, 0.85), (2.5, 1.15)] {
            let d = step_distance_eq7(v, hs, 9.8);
            let lhs = 0.5 * v * v + 9.8 * hs;
            let rhs = 9.8 * (hs * hs + d * d).sqrt();
            assert!((lhs - rhs).abs() < 1e-9, "{lhs} vs {rhs}");
        }
    }

    #[test]
    fn eq7_vector_form_is_the_distance_along_the_velocity() {
        for (v, hs) in [
            (DVec2::new(0.3, 1.1), 0.95),
            (DVec2::new(-2.0, 0.4), 1.2),
            (DVec2::ZERO, 1.0),
        ] {
            let d = step_distance_eq7(v.length(), hs, 9.8);
            let want = v.normalize_or_zero() * d;
            let got = step_offset_eq7(v, hs, 9.8, 1.0 / 9.8);
            assert!((got - want).length() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn steady_gait_offsets_are_length_over_e_minus_1_and_width_over_e_plus_1() {
        for (omega, t) in [(3.13, 0.4), (2.6, 0.25), (4.0, 0.6)] {
            let e = libm::exp(omega * t);
            let (f, l) = steady_gait_offsets(0.52, 0.16, t, omega);
            assert!((f - 0.52 / (e - 1.0)).abs() < 1e-14, "{f}");
            assert!((l - 0.16 / (e + 1.0)).abs() < 1e-14, "{l}");
        }
    }

    #[test]
    fn eq8_is_the_lean_angle_for_a_horizontal_force() {
        let beta = pull_bias_beta(50.0, 1.0, 70.0 * 9.8);
        assert!((beta - 50.0 / 686.0).abs() < 1e-12);
        let off = pull_bias_offset(DVec3::new(0.0, 0.0, 50.0), 686.0, 0.4);
        assert!((off.z - 0.4 * 50.0 / 686.0).abs() < 1e-12 && off.x == 0.0);
    }
}
