//! Leg laws: the spring-damper leg (Eq 1) and the bent-knee bias of the rigid leg (Eq 5),
//! each in the form the step calls (the paper's one-sided Eq 5 is the tests' oracle).

/// Spring constant k_s (N/m) and damping k_d (N s/m) of a leg of natural frequency
/// `frequency_hz` and damping ratio `damping_ratio` carrying `mass_kg`:
/// `k_s = m w^2`, `k_d = 2 zeta m w`, `w = 2 pi f`. (After Box2D's `b2MakeSoft`: frequency and
/// damping ratio keep the gait when the mass changes.)
pub fn spring_damper_gains(mass_kg: f64, frequency_hz: f64, damping_ratio: f64) -> (f64, f64) {
    let omega = 2.0 * core::f64::consts::PI * frequency_hz;
    (
        mass_kg * omega * omega,
        2.0 * damping_ratio * mass_kg * omega,
    )
}

/// Eq 1, the spring-damper leg: magnitude (N) of the force on the body along `n` (unit, from
/// the foot contact to the hip), `F = max(0, k_s (l - x) - k_d (v_rel . n))`.
///
/// `x`: current hip-to-foot length, m; `l`: rest length, m; `v_rel_along_leg`: relative
/// velocity of the hip with respect to the ground point under the foot, projected on `n`, m/s;
/// `k_s` N/m, `k_d` N s/m. The paper prints `(x - l) k_s - (v . n) k_d`, the magnitude along
/// `-n`; the `max(0, .)` makes the leg push only (it never pulls the body down).
pub fn spring_damper_leg_force(x: f64, l: f64, v_rel_along_leg: f64, k_s: f64, k_d: f64) -> f64 {
    (k_s * (l - x) - k_d * v_rel_along_leg).max(0.0)
}

/// Eq 5, the bent-knee bias, in the velocity form and in both directions: the leg's length
/// rate (m/s, positive lengthening) the impulse aims for, `k_b (l_target - l_actual)` with
/// `k_b` in 1/s. Multiplied by the constraint's effective mass it is the paper's extra
/// impulse `(l_rest - l_actual) k_p` (there with `k_p` read as a rate, "typically 0.1 to
/// 5"). Lengthening is capped at [`MAX_KNEE_EXTENSION_SPEED_MPS`] so a deeply bent leg (a
/// high stair) straightens at a human pace instead of launching the body; a leg longer than
/// its target `l_target` (rest, or less to yield down a step) shortens at the same rate,
/// uncapped. One product
/// and one `min` (the same bits as the two cases taken apart), so the leg solve does not wait
/// on a clamp and a selection.
pub fn leg_length_rate_target(l_target: f64, l_actual: f64, knee_bias_rate_per_s: f64) -> f64 {
    let rate = knee_bias_rate_per_s * (l_target - l_actual);
    if rate < MAX_KNEE_EXTENSION_SPEED_MPS {
        rate
    } else {
        MAX_KNEE_EXTENSION_SPEED_MPS
    }
}

/// Cap on the knee-straightening speed of Eq 5's bias, m/s.
pub const MAX_KNEE_EXTENSION_SPEED_MPS: f64 = 0.6;

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq 5 as the paper writes it, toward rest and lengthening only, `k_b (l_rest -
    /// l_actual)` clamped to [0, MAX_KNEE_EXTENSION_SPEED_MPS] (m/s): the oracle of the
    /// two-sided form the step calls.
    fn knee_bias_velocity(l_rest: f64, l_actual: f64, knee_bias_rate_per_s: f64) -> f64 {
        (knee_bias_rate_per_s * (l_rest - l_actual)).clamp(0.0, MAX_KNEE_EXTENSION_SPEED_MPS)
    }

    #[test]
    fn gains_scale_with_mass() {
        let (k, c) = spring_damper_gains(70.0, 3.0, 0.3);
        assert!((k - 70.0 * (6.0 * core::f64::consts::PI).powi(2)).abs() < 1e-9);
        assert!((c - 2.0 * 0.3 * 70.0 * 6.0 * core::f64::consts::PI).abs() < 1e-9);
    }

    #[test]
    fn leg_pushes_never_pulls() {
        assert_eq!(spring_damper_leg_force(1.1, 1.0, 0.0, 1e4, 10.0), 0.0);
        assert!((spring_damper_leg_force(0.9, 1.0, 0.0, 1e4, 10.0) - 1000.0).abs() < 1e-9);
        assert_eq!(spring_damper_leg_force(0.99, 1.0, 5.0, 1e4, 100.0), 0.0);
    }

    #[test]
    fn length_rate_target_is_the_bias_or_the_yield() {
        // The two cases as the leg solve took them apart, bit for bit.
        for k_b in [0.0, 0.5, 5.0, 20.0] {
            for i in 0..=400 {
                let l_actual = 0.6 + i as f64 * 0.001;
                let l_target = 0.8;
                let apart = if l_actual > l_target {
                    -k_b * (l_actual - l_target)
                } else {
                    knee_bias_velocity(l_target, l_actual, k_b)
                };
                let together = leg_length_rate_target(l_target, l_actual, k_b);
                assert_eq!(together.to_bits(), apart.to_bits(), "{k_b} {l_actual}");
            }
        }
    }

    #[test]
    fn knee_bias_straightens_a_bent_leg_only() {
        assert!((knee_bias_velocity(1.0, 0.9, 5.0) - 0.5).abs() < 1e-12);
        assert_eq!(knee_bias_velocity(1.0, 1.01, 5.0), 0.0);
    }
}
