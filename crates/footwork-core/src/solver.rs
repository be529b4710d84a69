//! The two-body impulse solver, each equation in the form the step calls: Eq 2's denominator
//! ([`inverse_effective_mass_along`]) and impulse ([`contact_impulse`], and for two legs
//! [`solve_leg_pair`] with the exact LCP [`solve_two_contact_lcp`]), the leg's force cap
//! ([`cap_leg_load`]), Eq 3 ([`apply_pair_impulse`] at a point, [`apply_leg_impulse_to_body`]
//! along a held leg), and Eq 3-4's Coulomb cone at the foot
//! ([`coulomb_grip`], whose clamp acts along Eq 4's tangent). The paper's own forms of Eq 2
//! and Eq 4 are the oracles of the unit tests.
//!
//! Symbols (everything in the world frame): body 1 is the character's body, body 2 what the
//! foot stands on; `r1` from body 1's CoM to the leg attachment (hip), `r2` from body 2's CoM
//! to the foot contact, `n` the unit constraint normal (foot -> hip for a leg), `v_r` the
//! relative normal velocity `(v1(hip) - v2(foot)) . n` in m/s, impulses in N s.

use glam::{DMat3, DVec3};

use crate::body::{BodyFrame, RigidBody};

/// Eq 2's denominator, one body's share (1/kg): the inverse effective mass of a contact
/// along the unit normal `n = d / |d|`, `1/m + n . ((I^-1 (r x n)) x r)`, computed from an
/// unnormalized direction `d` (m) and `inv_d_sq = 1 / |d|^2` (1/m^2) as
/// `1/m + ((r x d) . I^-1 (r x d)) / |d|^2` (the same scalar triple product, one cross
/// product fewer, without waiting on `d`'s normalization). `r` from the body's CoM to the
/// contact point (m, world), `inv_inertia` the world-frame inverse inertia tensor
/// (1/(kg m^2)); a contact between two bodies sums the two shares. A static body gives 0. Also returns `I^-1 (r x d)` (1/(kg m), world): times `1/|d|` it is the
/// body's angular velocity change per unit impulse along `n`. A static body gives `(0, 0)`.
#[inline]
pub fn inverse_effective_mass_along(
    inv_mass: f64,
    inv_inertia: &DMat3,
    r: DVec3,
    d: DVec3,
    inv_d_sq: f64,
) -> (f64, DVec3) {
    let arm = r.cross(d);
    let ang = *inv_inertia * arm;
    (inv_mass + arm.dot(ang) * inv_d_sq, ang)
}

/// Eq 2 in its target-velocity form, the impulse (N s, along the leg) of one contact:
/// `lambda = max(0, (v_target - v_r) / K)`, given `inv_k = 1 / K` (kg). `v_r`: the relative
/// normal velocity (m/s); `v_target`: the velocity the impulse leaves (m/s): `-e v_r` for a
/// collision of restitution `e` (the paper's `j = -(1 + e) v_r / K`), or the Eq 5 bias.
/// A contact only pushes, so the impulse is never negative.
#[inline(always)]
pub fn contact_impulse(v_r: f64, v_target: f64, inv_k: f64) -> f64 {
    ((v_target - v_r) * inv_k).max(0.0)
}

/// The two-leg solve of Eq 2 (double support): both legs active, the exact LCP
/// ([`solve_two_contact_lcp`]); one active, the one-leg impulse [`contact_impulse`] (the
/// same function, so bit for bit what a single stance leg gets) with the other at zero;
/// none, zero. `k`, `v`, `target` as in [`solve_two_contact_lcp`];
/// `active`: whether each leg is short enough to carry load.
#[inline]
pub fn solve_leg_pair(
    k: [[f64; 2]; 2],
    v: [f64; 2],
    target: [f64; 2],
    active: [bool; 2],
) -> [f64; 2] {
    match active {
        [true, true] => solve_two_contact_lcp(k, v, target),
        [true, false] => [contact_impulse(v[0], target[0], 1.0 / k[0][0]), 0.0],
        [false, true] => [0.0, contact_impulse(v[1], target[1], 1.0 / k[1][1])],
        [false, false] => [0.0, 0.0],
    }
}

/// The leg's force cap: `load` (an impulse, N s, or a force, N) held to at most `cap` (same
/// unit, positive and finite); a NaN load gives `cap`. A comparison, so the chain to the
/// body waits on no NaN fix-up; bit for bit `load.min(cap)` for such a cap.
#[inline(always)]
pub fn cap_leg_load(load: f64, cap: f64) -> f64 {
    if load < cap {
        load
    } else {
        cap
    }
}

/// Eq 3: applies impulse `p` (N s, world) to body 1 at its world point `at_1` (with
/// `frame_1`, body 1's frame at its current orientation) and the opposite impulse to body
/// 2 at `at_2`, so momentum is conserved; `None` for body 2 is the static ground.
#[inline]
pub fn apply_pair_impulse(
    body_1: &mut RigidBody,
    frame_1: &BodyFrame,
    at_1: DVec3,
    body_2: Option<&mut RigidBody>,
    at_2: DVec3,
    p: DVec3,
) {
    body_1.apply_impulse_at_in(p, at_1, frame_1);
    if let Some(b2) = body_2 {
        b2.apply_impulse_at(-p, at_2);
    }
}

/// Eq 3 on the body for an impulse `lambda` (N s) along the unit leg `n` (world) at the
/// hip, in the constraint's own terms: `v += n lambda / m` and `w += I^-1 (r x n) lambda`,
/// with `ang_per_impulse = I^-1 (r x n)` (rad/s per N s, world; `r` the hip from the CoM)
/// already computed for Eq 2's denominator. The same change as [`apply_pair_impulse`] with
/// `p = n lambda` on the body alone (to rounding, tested), without recomputing `r x n`.
#[inline(always)]
pub fn apply_leg_impulse_to_body(
    body: &mut RigidBody,
    n: DVec3,
    lambda: f64,
    ang_per_impulse: DVec3,
) {
    let (dv, dw) = leg_impulse_velocity_change(body.inv_mass, n, lambda, ang_per_impulse);
    body.vel += dv;
    body.ang_vel += dw;
}

/// The body's velocity change (linear m/s, angular rad/s, world) that
/// [`apply_leg_impulse_to_body`] applies, for a body of inverse mass `inv_mass` (1/kg): for
/// a step that gathers its impulses and lets the integrator apply them.
#[inline(always)]
pub fn leg_impulse_velocity_change(
    inv_mass: f64,
    n: DVec3,
    lambda: f64,
    ang_per_impulse: DVec3,
) -> (DVec3, DVec3) {
    (n * (lambda * inv_mass), ang_per_impulse * lambda)
}

/// The velocity change (linear m/s, angular rad/s, world) of Eq 3's impulse `p` (N s,
/// world) at the world point `at` on `body` (with `frame`, its frame at its current
/// orientation): what [`RigidBody::apply_impulse_at_in`] applies (nothing for a static body).
#[inline(always)]
pub fn impulse_velocity_change(
    body: &RigidBody,
    frame: &BodyFrame,
    at: DVec3,
    p: DVec3,
) -> (DVec3, DVec3) {
    if body.inv_mass == 0.0 {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    (
        p * body.inv_mass,
        frame.inv_inertia_world * (at - body.pos).cross(p),
    )
}

/// The Coulomb cone at the foot. `p` is the impulse the ground would have to deliver to the
/// leg (N s, world), `ground_normal` the unit surface normal, `mu` the friction coefficient.
/// Returns the impulse actually transmitted and whether the foot slips: inside the cone
/// (`|p_t| <= mu p_n`) it is `p` unchanged; outside, the tangential part is clamped to the
/// cone edge, `mu p_n` along `p_t`; with `p_n <= 0` nothing is transmitted.
pub fn coulomb_clamp(p: DVec3, ground_normal: DVec3, mu: f64) -> (DVec3, bool) {
    let (given, grip) = coulomb_grip(p, ground_normal, mu);
    (given, grip == Grip::Slipping)
}

/// Which of [`coulomb_clamp`]'s three cases a foot's impulse falls in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grip {
    /// Inside the cone: the ground gives the whole impulse.
    Held,
    /// Outside the cone: the tangential part clamped to its edge, the foot slides.
    Slipping,
    /// Not pressing on the ground (`p_n <= 0`): it gives nothing.
    Lifted,
}

/// [`coulomb_clamp`] with its case named ([`Grip`]), for callers that treat a held foot
/// differently from one the ground gives less than was asked.
pub fn coulomb_grip(p: DVec3, ground_normal: DVec3, mu: f64) -> (DVec3, Grip) {
    let p_n = p.dot(ground_normal);
    if p_n <= 0.0 {
        return (DVec3::ZERO, Grip::Lifted);
    }
    let p_t = p - p_n * ground_normal;
    let t_sq = p_t.length_squared();
    let limit = mu * p_n;
    if t_sq <= limit * limit {
        (p, Grip::Held)
    } else {
        (
            p_n * ground_normal + p_t * (limit / t_sq.sqrt()),
            Grip::Slipping,
        )
    }
}

/// The largest share `s` in [0, 1] of an extra impulse `extra` (N s, world) that keeps
/// `base + s extra` inside the Coulomb cone of normal `ground_normal` (unit) and friction
/// coefficient `mu` (Eq 4's cone), given `base` inside it: 1 when the whole of `extra` fits,
/// 0 when `base` itself is outside. By bisection (the cone's boundary is a quadratic in `s`;
/// [`CONE_SHARE_ITERATIONS`] halvings leave the share inside the cone, within 2^-16 of it).
pub fn cone_share(base: DVec3, extra: DVec3, ground_normal: DVec3, mu: f64) -> f64 {
    let inside = |p: DVec3| {
        let p_n = p.dot(ground_normal);
        let p_t = p - p_n * ground_normal;
        p_n > 0.0 && p_t.length_squared() <= (mu * p_n) * (mu * p_n)
    };
    if inside(base + extra) {
        return 1.0;
    }
    if !inside(base) {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..CONE_SHARE_ITERATIONS {
        let mid = 0.5 * (lo + hi);
        if inside(base + extra * mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Halvings of [`cone_share`]'s bisection.
pub const CONE_SHARE_ITERATIONS: u32 = 16;

/// Solves the unilateral two-constraint LCP exactly: find `lambda >= 0` with
/// `w = v + K lambda >= target` and `lambda_i (w_i - target_i) = 0`, by enumerating the four
/// active sets. `k` is the symmetric 2x2 matrix of Eq 2 denominators and couplings (1/kg),
/// `v` the relative normal velocities (m/s), `target` the desired ones (m/s). The arithmetic
/// is symmetric in the two rows, so the leg order does not change the result.
pub fn solve_two_contact_lcp(k: [[f64; 2]; 2], v: [f64; 2], target: [f64; 2]) -> [f64; 2] {
    let b = [target[0] - v[0], target[1] - v[1]];
    // Both constraints active: K lambda = b (Cramer's rule).
    let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
    if det.abs() > 1e-12 * (k[0][0] * k[1][1]).abs().max(1e-300) {
        let l0 = (b[0] * k[1][1] - k[0][1] * b[1]) / det;
        let l1 = (b[1] * k[0][0] - k[1][0] * b[0]) / det;
        if l0 >= 0.0 && l1 >= 0.0 {
            return [l0, l1];
        }
    }
    // Only one active: the other must then be satisfied on its own.
    let single = |i: usize| -> Option<[f64; 2]> {
        let j = 1 - i;
        if k[i][i] <= 0.0 {
            return None;
        }
        let li = b[i] / k[i][i];
        if li < 0.0 {
            return None;
        }
        let wj = v[j] + k[j][i] * li;
        (wj >= target[j] - 1e-12).then(|| {
            let mut out = [0.0; 2];
            out[i] = li;
            out
        })
    };
    let s0 = single(0);
    let s1 = single(1);
    match (s0, s1) {
        (Some(a), Some(c)) => {
            // Both single-contact solutions are admissible only in degenerate cases; take the
            // one with the smaller total impulse, breaking ties symmetrically.
            if a[0] + a[1] <= c[0] + c[1] {
                a
            } else {
                c
            }
        }
        (Some(a), None) => a,
        (None, Some(c)) => c,
        (None, None) => [0.0, 0.0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A base on the cone's axis with a sideways extra: the share that puts the sum on the
    /// cone's boundary is mu n / |t| (1 N s normal, mu 0.5, 2 N s sideways: 0.25), and the
    /// share's sum is inside the cone; a fitting extra is taken whole, a base outside not at all.
    #[test]
    fn cone_share_stops_at_the_cone_boundary() {
        let n = DVec3::Y;
        let base = DVec3::new(0.0, 1.0, 0.0);
        let extra = DVec3::new(2.0, 0.0, 0.0);
        let s = cone_share(base, extra, n, 0.5);
        assert!((s - 0.25).abs() < 1e-4 && s <= 0.25, "{s}");
        assert_eq!(cone_share(base, extra * 0.1, n, 0.5), 1.0);
        assert_eq!(cone_share(DVec3::new(1.0, 1.0, 0.0), extra, n, 0.5), 0.0);
    }

    // Reference forms of the equations, as the paper writes them: the oracles the step's
    // forms are checked against.

    /// Eq 2's denominator K (1/kg) of a contact between two bodies, as the paper writes
    /// it: `1/m1 + 1/m2 + n . ((I1^-1 (r1 x n)) x r1) + n . ((I2^-1 (r2 x n)) x r2)`.
    fn inverse_effective_mass(
        inv_mass_1: f64,
        inv_inertia_1: &DMat3,
        r1: DVec3,
        inv_mass_2: f64,
        inv_inertia_2: &DMat3,
        r2: DVec3,
        n: DVec3,
    ) -> f64 {
        inverse_effective_mass_of_body(inv_mass_1, inv_inertia_1, r1, n)
            + inverse_effective_mass_of_body(inv_mass_2, inv_inertia_2, r2, n)
    }

    /// One body's share of Eq 2's denominator as the paper writes it, `1/m + n . ((I^-1 (r x
    /// n)) x r)`.
    fn inverse_effective_mass_of_body(
        inv_mass: f64,
        inv_inertia: &DMat3,
        r: DVec3,
        n: DVec3,
    ) -> f64 {
        inv_mass + n.dot((*inv_inertia * r.cross(n)).cross(r))
    }

    /// Eq 2 as the paper writes it: `j = -(1 + e) v_r / K` (N s).
    fn collision_impulse(v_r: f64, restitution: f64, k: f64) -> f64 {
        -(1.0 + restitution) * v_r / k
    }

    /// Eq 4 as the paper writes it: the unit tangent `((n x v_r) x n) / |...|`, or `None`
    /// without tangential motion.
    fn friction_tangent(n: DVec3, v_r: DVec3) -> Option<DVec3> {
        let t = n.cross(v_r).cross(n);
        let len = t.length();
        (len > 1e-12).then(|| t / len)
    }

    #[test]
    fn contact_impulse_with_the_collision_target_is_eq_2() {
        for (v_r, e, k) in [(-1.3, 0.0, 0.02), (-0.4, 0.5, 0.035), (-2.0, 1.0, 0.1)] {
            let j = contact_impulse(v_r, -e * v_r, 1.0 / k);
            let want = collision_impulse(v_r, e, k);
            assert!((j - want).abs() <= 1e-12 * want.abs(), "{j} vs {want}");
        }
        // Separating contacts get no impulse (a leg only pushes).
        assert_eq!(contact_impulse(0.5, 0.0, 50.0), 0.0);
    }

    #[test]
    fn one_active_leg_of_a_pair_gets_the_one_leg_impulse() {
        let k = [[0.03, 0.012], [0.012, 0.025]];
        let (v, target) = ([-0.5, -0.2], [0.1, 0.05]);
        // Bit for bit: the pair's one-active case is the one-leg solve.
        let one = contact_impulse(v[0], target[0], 1.0 / k[0][0]);
        assert_eq!(solve_leg_pair(k, v, target, [true, false]), [one, 0.0]);
        let one = contact_impulse(v[1], target[1], 1.0 / k[1][1]);
        assert_eq!(solve_leg_pair(k, v, target, [false, true]), [0.0, one]);
        assert_eq!(solve_leg_pair(k, v, target, [false, false]), [0.0, 0.0]);
        assert_eq!(
            solve_leg_pair(k, v, target, [true, true]),
            solve_two_contact_lcp(k, v, target)
        );
    }

    #[test]
    fn the_force_cap_is_min_bit_for_bit() {
        let loads = [
            0.0,
            -0.0,
            1e-310,
            0.3,
            0.99,
            1.0,
            1.0000000000000002,
            7.5,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -2.0,
        ];
        for cap in [1e-300, 0.5, 1.0, 3.7, 1e300] {
            for load in loads {
                assert_eq!(
                    cap_leg_load(load, cap).to_bits(),
                    load.min(cap).to_bits(),
                    "load {load} cap {cap}"
                );
            }
        }
    }

    #[test]
    fn coulomb_grip_slides_along_eq_4s_tangent() {
        // The tangential part the cone clamps is along Eq 4's tangent of the impulse.
        let n = DVec3::new(0.1, 0.98, -0.05).normalize();
        let p = DVec3::new(0.9, 1.0, 0.4);
        let (given, grip) = coulomb_grip(p, n, 0.6);
        assert_eq!(grip, Grip::Slipping);
        let tangential = given - n * given.dot(n);
        let t = friction_tangent(n, p).unwrap();
        assert!((tangential.normalize() - t).length() < 1e-12);
    }

    #[test]
    fn effective_mass_along_an_unnormalized_leg_is_the_unit_ones() {
        let inv_i = DMat3::from_cols(
            DVec3::new(0.25, 0.01, -0.02),
            DVec3::new(0.01, 1.05, 0.03),
            DVec3::new(-0.02, 0.03, 0.22),
        );
        let r = DVec3::new(0.1, -0.05, 0.02);
        for d in [
            DVec3::new(0.1, 0.95, 0.2),
            DVec3::new(-0.3, 0.7, 0.01),
            DVec3::Y * 1e-3,
        ] {
            let n = d.normalize();
            let unit = inverse_effective_mass_of_body(1.0 / 70.0, &inv_i, r, n);
            let (along, ang) =
                inverse_effective_mass_along(1.0 / 70.0, &inv_i, r, d, 1.0 / d.length_squared());
            assert!((along - unit).abs() <= 1e-14 * unit, "{along} vs {unit}");
            let ang_unit = inv_i * r.cross(n);
            assert!(
                (ang / d.length() - ang_unit).length() <= 1e-14 * ang_unit.length().max(1e-300)
            );
        }
    }

    fn pair() -> (RigidBody, RigidBody) {
        let mut a = RigidBody::new(70.0, DVec3::new(4.0, 1.0, 4.5), DVec3::new(0.0, 1.0, 0.0));
        a.vel = DVec3::new(0.3, -1.0, 0.2);
        a.ang_vel = DVec3::new(0.1, 0.2, -0.3);
        let mut b = RigidBody::new(5.0, DVec3::new(0.2, 0.4, 0.3), DVec3::new(0.1, 0.0, 0.05));
        b.vel = DVec3::new(-0.1, 0.2, 0.0);
        (a, b)
    }

    fn impulse_between(a: &RigidBody, b: &RigidBody, e: f64) -> (DVec3, DVec3, DVec3) {
        let hip = a.pos + DVec3::new(0.1, -0.05, 0.02);
        let foot = b.pos + DVec3::new(0.02, 0.05, 0.0);
        let n = (hip - foot).normalize();
        let (r1, r2) = (hip - a.pos, foot - b.pos);
        let k = inverse_effective_mass(
            a.inv_mass,
            &a.inv_inertia_world(),
            r1,
            b.inv_mass,
            &b.inv_inertia_world(),
            r2,
            n,
        );
        let v_r = (a.velocity_at(hip) - b.velocity_at(foot)).dot(n);
        let j = collision_impulse(v_r, e, k);
        (j * n, hip, foot)
    }

    #[test]
    fn impulse_conserves_linear_and_angular_momentum() {
        let (mut a, mut b) = pair();
        let p0 = a.linear_momentum() + b.linear_momentum();
        let l0 = a.angular_momentum_about_origin() + b.angular_momentum_about_origin();
        let (p, hip, foot) = impulse_between(&a, &b, 0.0);
        let frame_a = a.frame();
        apply_pair_impulse(&mut a, &frame_a, hip, Some(&mut b), foot, p);
        let p1 = a.linear_momentum() + b.linear_momentum();
        let l1 = a.angular_momentum_about_origin() + b.angular_momentum_about_origin();
        assert!((p1 - p0).length() / p0.length() <= 1e-9, "{p0} {p1}");
        assert!((l1 - l0).length() / l0.length() <= 1e-9, "{l0} {l1}");
    }

    #[test]
    fn the_along_leg_form_of_eq3_is_the_point_form_on_the_body() {
        let (a, _) = pair();
        let hip = a.pos + DVec3::new(0.1, -0.5, 0.02);
        let n = DVec3::new(0.2, 1.0, -0.1).normalize();
        let frame = a.frame();
        let ang_per_impulse = frame.inv_inertia_world * (hip - a.pos).cross(n);
        for lambda in [0.0, 0.7, 12.5] {
            let (mut point, mut along) = (a, a);
            apply_pair_impulse(&mut point, &frame, hip, None, DVec3::ZERO, n * lambda);
            apply_leg_impulse_to_body(&mut along, n, lambda, ang_per_impulse);
            // Two orders of the same products: equal to rounding.
            assert!((point.vel - along.vel).length() <= 1e-14 * (1.0 + lambda));
            assert!((point.ang_vel - along.ang_vel).length() <= 1e-13 * (1.0 + lambda));
        }
    }

    #[test]
    fn restitution_zero_stops_and_one_reverses_normal_velocity() {
        for e in [0.0, 1.0] {
            let (mut a, mut b) = pair();
            let hip = a.pos + DVec3::new(0.1, -0.05, 0.02);
            let foot = b.pos + DVec3::new(0.02, 0.05, 0.0);
            let n = (hip - foot).normalize();
            let before = (a.velocity_at(hip) - b.velocity_at(foot)).dot(n);
            assert!(before < 0.0);
            let (p, hip, foot) = impulse_between(&a, &b, e);
            let frame_a = a.frame();
            apply_pair_impulse(&mut a, &frame_a, hip, Some(&mut b), foot, p);
            let after = (a.velocity_at(hip) - b.velocity_at(foot)).dot(n);
            assert!(
                (after + e * before).abs() < 1e-12,
                "e={e}: {before} -> {after}"
            );
        }
    }

    #[test]
    fn friction_tangent_opposes_nothing_without_slip() {
        assert!(friction_tangent(DVec3::Y, DVec3::new(0.0, -2.0, 0.0)).is_none());
        let t = friction_tangent(DVec3::Y, DVec3::new(3.0, -2.0, 0.0)).unwrap();
        assert!((t - DVec3::X).length() < 1e-12);
    }

    #[test]
    fn coulomb_clamp_keeps_inside_and_clamps_outside() {
        let n = DVec3::Y;
        let (p, slip) = coulomb_clamp(DVec3::new(0.5, 1.0, 0.0), n, 0.6);
        assert!(!slip && (p - DVec3::new(0.5, 1.0, 0.0)).length() < 1e-15);
        let (p, slip) = coulomb_clamp(DVec3::new(0.9, 1.0, 0.0), n, 0.6);
        assert!(slip && (p.x - 0.6).abs() < 1e-12 && (p.y - 1.0).abs() < 1e-12);
    }

    #[test]
    fn coulomb_grip_names_the_three_cases() {
        let n = DVec3::Y;
        assert_eq!(
            coulomb_grip(DVec3::new(0.5, 1.0, 0.0), n, 0.6).1,
            Grip::Held
        );
        assert_eq!(
            coulomb_grip(DVec3::new(0.9, 1.0, 0.0), n, 0.6).1,
            Grip::Slipping
        );
        // An ankle's horizontal push through an unloaded leg: nothing from the ground.
        let (given, grip) = coulomb_grip(DVec3::new(0.3, 0.0, 0.1), n, 0.6);
        assert_eq!((given, grip), (DVec3::ZERO, Grip::Lifted));
    }

    #[test]
    fn two_contact_lcp_is_symmetric_in_leg_order() {
        let k = [[0.03, 0.012], [0.012, 0.025]];
        let l = solve_two_contact_lcp(k, [-0.5, -0.2], [0.0, 0.05]);
        let swapped =
            solve_two_contact_lcp([[0.025, 0.012], [0.012, 0.03]], [-0.2, -0.5], [0.05, 0.0]);
        assert!((l[0] - swapped[1]).abs() < 1e-12 && (l[1] - swapped[0]).abs() < 1e-12);
        // Complementarity holds.
        let w0 = -0.5 + k[0][0] * l[0] + k[0][1] * l[1];
        let w1 = -0.2 + k[1][0] * l[0] + k[1][1] * l[1];
        assert!(w0 >= -1e-12 && w1 >= 0.05 - 1e-12);
        assert!(l[0] * w0.abs() < 1e-12 || l[0] == 0.0 || w0.abs() < 1e-12);
    }
}
