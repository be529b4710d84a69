//! Elementary functions the per-step hot path needs faster than `libm` gives them, built from
//! IEEE-754 additions and multiplications only (no fused multiply-add, no platform library),
//! so every platform computes the same bits.
//!
//! `libm::exp` is correct to within an ulp, but it is a call (the caller spills its live
//! floats) with about 34 ns of dependent latency on the development machine, and the step
//! planner's foothold prediction (cosh and sinh of `omega t`) and the steady-gait offsets each
//! wait for one. [`exp`] reduces the argument by a 32-entry table of `2^(j/32)` instead of a
//! rational approximation, which keeps the dependency chain short (about 20 ns in the same
//! chain; criterion group `exp/*` of footwork-bench) at nearly the same accuracy (the tests
//! bound it at 1.5 ulp from `libm`; `cargo test -p footwork-core --lib math -- --nocapture`
//! prints the worst case, 1 ulp).

/// `2^(j/32)` for `j = 0..32`, each the nearest double (from 60-digit decimal arithmetic).
const EXP2_J_OVER_32: [f64; 32] = [
    f64::from_bits(0x3ff0000000000000),
    f64::from_bits(0x3ff059b0d3158574),
    f64::from_bits(0x3ff0b5586cf9890f),
    f64::from_bits(0x3ff11301d0125b51),
    f64::from_bits(0x3ff172b83c7d517b),
    f64::from_bits(0x3ff1d4873168b9aa),
    f64::from_bits(0x3ff2387a6e756238),
    f64::from_bits(0x3ff29e9df51fdee1),
    f64::from_bits(0x3ff306fe0a31b715),
    f64::from_bits(0x3ff371a7373aa9cb),
    f64::from_bits(0x3ff3dea64c123422),
    f64::from_bits(0x3ff44e086061892d),
    f64::from_bits(0x3ff4bfdad5362a27),
    f64::from_bits(0x3ff5342b569d4f82),
    f64::from_bits(0x3ff5ab07dd485429),
    f64::from_bits(0x3ff6247eb03a5585),
    f64::from_bits(0x3ff6a09e667f3bcd),
    f64::from_bits(0x3ff71f75e8ec5f74),
    f64::from_bits(0x3ff7a11473eb0187),
    f64::from_bits(0x3ff82589994cce13),
    f64::from_bits(0x3ff8ace5422aa0db),
    f64::from_bits(0x3ff93737b0cdc5e5),
    f64::from_bits(0x3ff9c49182a3f090),
    f64::from_bits(0x3ffa5503b23e255d),
    f64::from_bits(0x3ffae89f995ad3ad),
    f64::from_bits(0x3ffb7f76f2fb5e47),
    f64::from_bits(0x3ffc199bdd85529c),
    f64::from_bits(0x3ffcb720dcef9069),
    f64::from_bits(0x3ffd5818dcfba487),
    f64::from_bits(0x3ffdfc97337b9b5f),
    f64::from_bits(0x3ffea4afa2a490da),
    f64::from_bits(0x3fff50765b6e4540),
];

/// `32 / ln 2`, the table steps per unit of the argument.
const STEPS_PER_UNIT: f64 = f64::from_bits(0x40471547652b82fe);
/// `ln 2 / 32` split so that `k * LN2_OVER_32_HI` is exact for `|k| < 2^22`: its leading
/// 31 bits ...
const LN2_OVER_32_HI: f64 = f64::from_bits(0x3f962e42fee00000);
/// ... and the rest, `ln 2 / 32 - LN2_OVER_32_HI`.
const LN2_OVER_32_LO: f64 = 5.963_171_653_970_586_6e-12;
/// Adding and subtracting `1.5 * 2^52` rounds a double of magnitude below `2^51` to the
/// nearest integer (ties to even), the integer then sitting in the low bits.
const ROUND_SHIFT: f64 = 6_755_399_441_055_744.0;
/// Arguments at or beyond this magnitude go to `libm::exp` (overflow, underflow, subnormals,
/// NaN); below it the scale `2^m` is a normal double.
const FAST_RANGE: f64 = 700.0;

/// `e^x`, within about 1 ulp of the exact value for `|x| < 700` and equal to `libm::exp`
/// outside that range (infinities, NaN, results near the ends of the double range).
///
/// `x = (32 m + j) ln2/32 + r` with `|r| <= ln2/64`, then
/// `e^x = 2^m 2^(j/32) (1 + r + r^2/2 + ... + r^6/6!)`, the series' first omitted term below
/// `2e-18` relative.
#[inline]
pub fn exp(x: f64) -> f64 {
    if x.is_nan() || x.abs() >= FAST_RANGE {
        return libm::exp(x);
    }
    let (k, r) = reduce(x);
    scale_by_table(k, expm1_series(r))
}

/// `(e^x, e^-x)` for the price of about one: `-x` reduces to `-k` and `-r` exactly (the
/// rounding to the nearest step is symmetric), so the second value shares the reduction and
/// the series' products, and is bit for bit [`exp`]`(-x)` (tested). The planner's `cosh` and
/// `sinh` need both and would otherwise wait on a division `1 / e^x`.
#[inline]
pub fn exp_pair(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= FAST_RANGE {
        return (libm::exp(x), libm::exp(-x));
    }
    let (k, r) = reduce(x);
    (
        scale_by_table(k, expm1_series(r)),
        scale_by_table(-k, expm1_series(-r)),
    )
}

/// `x = k ln2/32 + r`: the nearest table step `k` and the remainder `r` (`|r| <= ln2/64`),
/// exact to the last bits of the split `ln 2 / 32`.
#[inline(always)]
fn reduce(x: f64) -> (i32, f64) {
    // Nearest table step k, as a double and as an integer (from the shifted double's bits).
    let shifted = x * STEPS_PER_UNIT + ROUND_SHIFT;
    let k_int = shifted.to_bits() as i64 as i32;
    let k = shifted - ROUND_SHIFT;
    (k_int, (x - k * LN2_OVER_32_HI) - k * LN2_OVER_32_LO)
}

/// `e^r - 1` by its Taylor series to `r^6`, evaluated in parallel pairs (Estrin).
#[inline(always)]
fn expm1_series(r: f64) -> f64 {
    let r2 = r * r;
    let r4 = r2 * r2;
    let low = r + r2 * (0.5 + r * (1.0 / 6.0));
    let high = (1.0 / 24.0 + r * (1.0 / 120.0)) + r2 * (1.0 / 720.0);
    low + r4 * high
}

/// `2^(k/32) (1 + e_r_minus_1)`: `k = 32 m + j`, the table's `2^(j/32)` scaled by `2^m`
/// through the exponent bits.
#[inline(always)]
fn scale_by_table(k: i32, e_r_minus_1: f64) -> f64 {
    let t = EXP2_J_OVER_32[(k & 31) as usize];
    let scale = f64::from_bits((((k >> 5) + 1023) as u64) << 52);
    (t + t * e_r_minus_1) * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance between two doubles in units in the last place of the reference.
    fn ulps(got: f64, want: f64) -> f64 {
        let ulp = f64::from_bits(want.to_bits() + 1) - want;
        (got - want).abs() / ulp
    }

    #[test]
    fn exp_is_exact_at_zero_and_within_an_ulp_at_multiples_of_ln2() {
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(-0.0), 1.0);
        for m in -10..=10 {
            // ln 2 * m is inexact; e^(that) is within an ulp of 2^m.
            let x = core::f64::consts::LN_2 * m as f64;
            assert!(ulps(exp(x), libm::exp(x)) <= 1.0, "m {m}");
        }
    }

    #[test]
    fn exp_agrees_with_libm_within_one_and_a_half_ulps_over_its_fast_range() {
        // A dense sweep of the arguments the planner sees (0 to 5) and a sparse one of the
        // whole fast range. The bound: 0.5 ulp for the table entry, 0.5 for libm's own error,
        // and the few roundings of the sum.
        let mut worst: f64 = 0.0;
        let mut x = -5.0;
        while x < 5.0 {
            worst = worst.max(ulps(exp(x), libm::exp(x)));
            x += 1.0 / 4099.0;
        }
        let mut x = -699.9;
        while x < 699.9 {
            worst = worst.max(ulps(exp(x), libm::exp(x)));
            x += 0.917;
        }
        println!("math::exp against libm::exp: worst {worst} ulp");
        assert!(worst <= 1.5, "worst {worst} ulp");
    }

    #[test]
    fn exp_pair_is_exp_of_x_and_of_minus_x_bit_for_bit() {
        let mut x = -8.0;
        while x < 8.0 {
            let (a, b) = exp_pair(x);
            assert_eq!(a.to_bits(), exp(x).to_bits(), "{x}");
            assert_eq!(b.to_bits(), exp(-x).to_bits(), "{x}");
            x += 1.0 / 1021.0;
        }
        for x in [0.0, -0.0, 699.0, -699.0, 700.0, -745.0, 1e-300, -1e-300] {
            let (a, b) = exp_pair(x);
            assert_eq!(a.to_bits(), exp(x).to_bits(), "{x}");
            assert_eq!(b.to_bits(), exp(-x).to_bits(), "{x}");
        }
    }

    #[test]
    fn exp_outside_the_fast_range_is_libm() {
        for x in [
            700.0,
            709.7,
            710.0,
            -700.0,
            -745.0,
            -800.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(exp(x).to_bits(), libm::exp(x).to_bits(), "{x}");
        }
        assert!(exp(f64::NAN).is_nan());
    }
}
