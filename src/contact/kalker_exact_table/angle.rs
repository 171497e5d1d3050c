//! The lookup's two direction angles without libm's `atan2`.
//!
//! libm's `atan2` handles every sign, infinity and NaN and was about a
//! tenth of the lookup's time (`perf record` on the bench,
//! `docs/tangential-contact.md`, "Speed of the lookup"). The lookup only
//! needs angles of non-negative, finite pairs (after its symmetry
//! reduction), to far less than a node spacing: here one division, one
//! branch and a polynomial, within a few units in the last place of
//! libm's result (test `angles_agree_with_libm`).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// `tan(π/8)`: above it the ratio is reduced by `atan v = π/4 +
/// atan((v − 1)/(v + 1))`, which leaves `|t| ≤ tan(π/8)` for the series.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// `(atan √z/√z − 1)/z` on `z ∈ [0, tan²(π/8)]`, highest power first:
/// Chebyshev approximation of degree 10 (mpmath's `chebyfit` at 50 digits,
/// 11 terms), whose error there, 5e-18 of `atan t` times `t²`, is far
/// below the rounding of the sum.
const SERIES: [f64; 11] = [
    -0.019_176_887_119_062_26,
    0.039_231_658_295_587_19,
    -0.050_854_497_379_402_6,
    0.058_581_489_128_022_1,
    -0.066_645_114_473_819_48,
    0.076_921_831_908_260_87,
    -0.090_909_045_781_239_03,
    0.111_111_110_152_563_61,
    -0.142_857_142_846_665_42,
    0.199_999_999_999_955_2,
    -0.333_333_333_333_333_3,
];

/// `atan t` for `|t| ≤ tan(π/8)`.
#[inline(always)]
fn atan_small(t: f64) -> f64 {
    let z = t * t;
    // Estrin's scheme: the powers of z side by side, so that the sum's
    // latency is a few multiplications, not eleven in a chain.
    let z2 = z * z;
    let z4 = z2 * z2;
    let z8 = z4 * z4;
    let c = &SERIES;
    let p01 = c[10] + c[9] * z;
    let p23 = c[8] + c[7] * z;
    let p45 = c[6] + c[5] * z;
    let p67 = c[4] + c[3] * z;
    let p89 = c[2] + c[1] * z;
    let p03 = p01 + p23 * z2;
    let p47 = p45 + p67 * z2;
    let p8a = p89 + c[0] * z2;
    let p07 = p03 + p47 * z4;
    let p = p07 + p8a * z8;
    t + t * z * p
}

/// `atan2(num, den)` for `num ≥ 0`, `den ≥ 0`, finite: in `[0, π/2]`, and
/// `0` when both are zero of either sign (libm's `atan2` gives `π` for
/// `(+0, −0)`: the symmetry reduction leaves `X = −0` for a negative pure
/// spin, whose direction must be a positive one's).
#[inline(always)]
pub(super) fn atan2_nonnegative(num: f64, den: f64) -> f64 {
    let steep = num > den;
    let (lo, hi) = if steep { (den, num) } else { (num, den) };
    if hi == 0.0 {
        return 0.0;
    }
    // atan(lo/hi) ∈ [0, π/4] by one division either way.
    let (a, base) = if lo > TAN_PI_8 * hi {
        (atan_small((lo - hi) / (lo + hi)), FRAC_PI_4)
    } else {
        (atan_small(lo / hi), 0.0)
    };
    let angle = base + a;
    if steep {
        FRAC_PI_2 - angle
    } else {
        angle
    }
}

/// `atan2(y, x)` for `x ≥ 0`, finite: in `[−π/2, π/2]`.
#[inline(always)]
pub(super) fn atan2_right_half(y: f64, x: f64) -> f64 {
    atan2_nonnegative(y.abs(), x).copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    /// Within 4 units in the last place of libm's `atan2` (itself within
    /// one of the true angle) over pairs spanning twenty decades, both
    /// orders and the branch points at `tan(π/8)` and 1; a wrong series
    /// coefficient or reduction errs by far more.
    #[test]
    fn angles_agree_with_libm() {
        let mut rng = SplitMix64::new(7);
        let mut worst_ulps = 0.0f64;
        let mut check = |num: f64, den: f64| {
            let (ours, libm) = (atan2_nonnegative(num, den), num.atan2(den));
            let ulp = f64::EPSILON * libm.abs().max(f64::MIN_POSITIVE);
            worst_ulps = worst_ulps.max((ours - libm).abs() / ulp);
        };
        for _ in 0..200_000 {
            let num = 10f64.powf(20.0 * rng.next_f64() - 10.0);
            let den = 10f64.powf(20.0 * rng.next_f64() - 10.0);
            check(num, den);
            check(den, num);
            // Near the reduction's switch and the diagonal.
            let near = 1.0 + 1e-6 * (rng.next_f64() - 0.5);
            check(TAN_PI_8 * near * den, den);
            check(near * den, den);
        }
        assert!(worst_ulps <= 4.0, "worst {worst_ulps} ulp");
        assert_eq!(atan2_nonnegative(0.0, 0.0), 0.0);
        assert_eq!(atan2_nonnegative(0.0, 3.0), 0.0);
        assert_eq!(atan2_nonnegative(3.0, 0.0), FRAC_PI_2);
        assert_eq!(atan2_nonnegative(2.0, 2.0), FRAC_PI_4);
    }

    /// The right half plane's angle is odd in `y`, as libm's.
    #[test]
    fn the_right_half_is_odd_in_y() {
        for (y, x) in [(0.3, 1.0), (5.0, 0.2), (1e-12, 1.0), (2.0, 0.0)] {
            assert_eq!(atan2_right_half(-y, x), -atan2_right_half(y, x));
            let libm = (-y).atan2(x);
            assert!((atan2_right_half(-y, x) - libm).abs() <= 4.0 * f64::EPSILON * libm.abs());
        }
        assert_eq!(atan2_right_half(0.0, 1.0), 0.0);
    }
}
