//! Kalker's creep coefficients of the linear theory of rolling contact.
//!
//! For a Hertzian ellipse with semi-axes `a` (rolling direction) and `b`, the
//! linear theory (vanishing creepage, Kalker 1967) gives the forces on body 1
//! (the wheel) as
//!
//! ```text
//! Fx = −G c² C11 ξ
//! Fy = −G c² (C22 η + c C23 φ)
//! Mz = −G c³ (−C23 η + c C33 φ)        c = √(a b)
//! ```
//!
//! with `G` the combined shear modulus, `ξ`, `η` the longitudinal and lateral
//! creepages and `φ` the spin creepage (1/m).
//!
//! The coefficients are Kalker's Table E.3 (J.J. Kalker, *Three-dimensional
//! elastic bodies in rolling contact*, Kluwer 1990, Appendix E), as transcribed
//! in CONTACT's `src/m_hertz.f90`, subroutine `linrol` (E.A.H. Vollebregt,
//! Apache 2.0), for Poisson's ratio 0, ¼, ½ and `g = min(a/b, b/a)` from 0.1
//! to 1. They are interpolated as CONTACT does: linearly in `g` between the
//! rows, then in Poisson's ratio by the parabola through `1/C` at ν = 0, ¼, ½
//! (the Lagrange polynomial of `1/C`, not of `C`). Below `g = 0.1` Kalker's
//! asymptotic formulas for slender ellipses are used (same source). Like
//! CONTACT, the switch is not smoothed: at `g = 0.1` the asymptotes differ
//! from the table by up to 6.0 % (C23, a < b, ν = ½: 0.687 against 0.731),
//! typically 1–4 % (e.g. C11, a < b, ν = ¼: π²/(4·¾) = 3.290 against 3.31).
//!
//! `C33` is not in CONTACT's transcription. Its values here are the C33
//! columns of Kalker's Table E.3 as transcribed in a public C table exported
//! from MATLAB (`Table_Kalker.c`, "CMO exported from MATLAB", found through
//! the code search; repository not identified). That transcription's C11,
//! C22 and C23 columns agree with CONTACT's in all 171 entries, which is the
//! evidence that its C33 columns are Kalker's too; they have NOT been checked
//! against the printed Table E.3, which should be done before C33 is relied
//! on. C33 enters only the linear theory's spin moment; FASTSIM does not use
//! it. It is interpolated like the others. Below g = 0.1 no asymptote was at
//! hand: for a < b it is extrapolated as `C33 ∝ 1/g` (the table's trend,
//! g·C33 = 0.64, 0.69, 0.75 at g = 0.1, 0.2, 0.3 for ν = 0), for a > b held
//! at its g = 0.1 value (the table varies slowly there); both are
//! trackdyn's choices, not Kalker's.

use std::f64::consts::PI;

/// Kalker's coefficients of one contact ellipse and Poisson's ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepCoefficients {
    /// Longitudinal creepage coefficient `C11` \[-\].
    pub c11: f64,
    /// Lateral creepage coefficient `C22` \[-\].
    pub c22: f64,
    /// Lateral–spin coupling coefficient `C23 = −C32` \[-\].
    pub c23: f64,
    /// Spin coefficient `C33` \[-\] (see the module docs on its provenance).
    pub c33: f64,
}

/// Bad input to the creep-coefficient lookup.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KalkerError {
    /// The axis ratio is not finite or not positive.
    #[error("axis ratio a/b = {0}: must be finite and > 0")]
    InvalidRatio(f64),
    /// Poisson's ratio is outside [0, 0.5].
    #[error("Poisson's ratio = {0}: must be in [0, 0.5]")]
    InvalidPoissonRatio(f64),
}

/// Table E.3 rows: `[c11(ν=0, ¼, ½), c22(…), c23(…), c33(…)]` for
/// `g = 0.1, 0.2, …, 1.0`.
/// `TABLE_A_LT_B` has `g = a/b` (a < b), `TABLE_A_GT_B` has `g = b/a` (a > b).
/// Source: Kalker (1990) Table E.3 via CONTACT `m_hertz.f90` `linrol`, C33 see
/// module docs.
// 3.14 in the table is Kalker's C22, not an approximation of π.
#[allow(clippy::approx_constant)]
const TABLE_A_LT_B: [[[f64; 3]; 4]; 10] = [
    [
        [2.51, 3.31, 4.85],
        [2.51, 2.52, 2.53],
        [0.334, 0.473, 0.731],
        [6.42, 8.28, 11.7],
    ],
    [
        [2.59, 3.37, 4.81],
        [2.59, 2.63, 2.66],
        [0.483, 0.603, 0.809],
        [3.46, 4.27, 5.66],
    ],
    [
        [2.68, 3.44, 4.8],
        [2.68, 2.75, 2.81],
        [0.607, 0.715, 0.889],
        [2.49, 2.96, 3.72],
    ],
    [
        [2.78, 3.53, 4.82],
        [2.78, 2.88, 2.98],
        [0.72, 0.823, 0.977],
        [2.02, 2.32, 2.77],
    ],
    [
        [2.88, 3.62, 4.83],
        [2.88, 3.01, 3.14],
        [0.827, 0.929, 1.07],
        [1.74, 1.93, 2.22],
    ],
    [
        [2.98, 3.72, 4.91],
        [2.98, 3.14, 3.31],
        [0.93, 1.03, 1.18],
        [1.56, 1.68, 1.86],
    ],
    [
        [3.09, 3.81, 4.97],
        [3.09, 3.28, 3.48],
        [1.03, 1.14, 1.29],
        [1.43, 1.5, 1.6],
    ],
    [
        [3.19, 3.91, 5.05],
        [3.19, 3.41, 3.65],
        [1.13, 1.25, 1.4],
        [1.34, 1.37, 1.42],
    ],
    [
        [3.29, 4.01, 5.12],
        [3.29, 3.54, 3.82],
        [1.23, 1.36, 1.51],
        [1.27, 1.27, 1.27],
    ],
    [
        [3.4, 4.12, 5.2],
        [3.4, 3.67, 3.98],
        [1.33, 1.47, 1.63],
        [1.21, 1.19, 1.16],
    ],
];

/// See [`TABLE_A_LT_B`].
const TABLE_A_GT_B: [[[f64; 3]; 4]; 10] = [
    [
        [10.7, 11.7, 12.9],
        [10.7, 12.8, 16.0],
        [12.2, 14.6, 18.0],
        [0.795, 0.526, 0.228],
    ],
    [
        [6.96, 7.78, 8.82],
        [6.96, 8.14, 9.79],
        [5.72, 6.63, 7.89],
        [0.828, 0.601, 0.341],
    ],
    [
        [5.57, 6.34, 7.34],
        [5.57, 6.4, 7.51],
        [3.79, 4.32, 5.01],
        [0.868, 0.674, 0.446],
    ],
    [
        [4.84, 5.57, 6.57],
        [4.84, 5.48, 6.31],
        [2.88, 3.24, 3.7],
        [0.912, 0.747, 0.549],
    ],
    [
        [4.37, 5.1, 6.11],
        [4.37, 4.9, 5.56],
        [2.35, 2.62, 2.96],
        [0.958, 0.819, 0.65],
    ],
    [
        [4.06, 4.78, 5.8],
        [4.06, 4.5, 5.04],
        [2.01, 2.23, 2.5],
        [1.01, 0.892, 0.751],
    ],
    [
        [3.82, 4.54, 5.58],
        [3.82, 4.21, 4.67],
        [1.76, 1.95, 2.18],
        [1.05, 0.965, 0.852],
    ],
    [
        [3.65, 4.36, 5.42],
        [3.65, 3.99, 4.39],
        [1.58, 1.75, 1.94],
        [1.1, 1.04, 0.954],
    ],
    [
        [3.51, 4.22, 5.3],
        [3.51, 3.81, 4.16],
        [1.44, 1.59, 1.77],
        [1.16, 1.11, 1.06],
    ],
    [
        [3.4, 4.12, 5.2],
        [3.4, 3.67, 3.98],
        [1.33, 1.47, 1.63],
        [1.21, 1.19, 1.16],
    ],
];

/// Lagrange weights of `1/C` at ν = 0, ¼, ½ for Poisson's ratio `nu`.
#[inline]
fn poisson_weights(nu: f64) -> [f64; 3] {
    [
        8.0 * (nu - 0.25) * (nu - 0.5),
        -16.0 * nu * (nu - 0.5),
        8.0 * nu * (nu - 0.25),
    ]
}

/// Kalker's `C11`, `C22`, `C23` for axis ratio `a/b` (rolling over lateral)
/// and Poisson's ratio `ν ∈ [0, 0.5]`. Inlined always, so that a caller
/// compiled for AVX (the creep forces of a patch) divides the four
/// coefficients' terms four to a vector.
#[inline(always)]
pub fn creep_coefficients(
    ratio_a_over_b: f64,
    poisson_ratio: f64,
) -> Result<CreepCoefficients, KalkerError> {
    if !(ratio_a_over_b.is_finite() && ratio_a_over_b > 0.0) {
        return Err(KalkerError::InvalidRatio(ratio_a_over_b));
    }
    if !(poisson_ratio.is_finite() && (0.0..=0.5).contains(&poisson_ratio)) {
        return Err(KalkerError::InvalidPoissonRatio(poisson_ratio));
    }
    let nu = poisson_ratio;
    let (g, a_lt_b) = if ratio_a_over_b <= 1.0 {
        (ratio_a_over_b, true)
    } else {
        (1.0 / ratio_a_over_b, false)
    };
    let table = if a_lt_b {
        &BY_POISSON_A_LT_B
    } else {
        &BY_POISSON_A_GT_B
    };
    if g < 0.1 {
        let end = interpolate(table, 0, 0.0, nu);
        let c33 = if a_lt_b { end[3] * 0.1 / g } else { end[3] };
        return Ok(asymptotic(g, nu, a_lt_b, c33));
    }
    // Row i holds g = 0.1 (i + 1); interpolate linearly between rows.
    let pos = 10.0 * g - 1.0;
    // `pos ≥ 0` here (g ≥ 0.1), so truncation is `floor`: without SSE4.1
    // `floor` is a call to a software routine (20 instructions a lookup).
    let lower = (pos as usize).min(8);
    let c = interpolate(table, lower, pos - lower as f64, nu);
    Ok(CreepCoefficients {
        c11: c[0],
        c22: c[1],
        c23: c[2],
        c33: c[3],
    })
}

/// A table of [`TABLE_A_LT_B`]'s layout as `[row][ν][coefficient]`, so that
/// [`interpolate`] divides the four coefficients' terms of one ν side by
/// side (vector divisions: the sixteen divisions were most of the call's
/// time).
const fn by_poisson(table: &[[[f64; 3]; 4]; 10]) -> [[[f64; 4]; 3]; 10] {
    let mut out = [[[0.0; 4]; 3]; 10];
    let mut row = 0;
    while row < 10 {
        let mut coef = 0;
        while coef < 4 {
            let mut inu = 0;
            while inu < 3 {
                out[row][inu][coef] = table[row][coef][inu];
                inu += 1;
            }
            coef += 1;
        }
        row += 1;
    }
    out
}

const BY_POISSON_A_LT_B: [[[f64; 4]; 3]; 10] = by_poisson(&TABLE_A_LT_B);
const BY_POISSON_A_GT_B: [[[f64; 4]; 3]; 10] = by_poisson(&TABLE_A_GT_B);

/// Linear in `g` between rows `lower` and `lower + 1` (weight `t`), then the
/// parabola in `1/C` through ν = 0, ¼, ½: per coefficient `1/C` is
/// `0 + w₀/C(ν=0) + w₁/C(¼) + w₂/C(½)`, summed in that order.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn interpolate(table: &[[[f64; 4]; 3]; 10], lower: usize, t: f64, nu: f64) -> [f64; 4] {
    let w = poisson_weights(nu);
    let upper = (lower + 1).min(9);
    let mut inv = [0.0; 4];
    for (inu, wi) in w.iter().enumerate() {
        let (lo, hi) = (&table[lower][inu], &table[upper][inu]);
        for coef in 0..4 {
            inv[coef] += wi / (lo[coef] + t * (hi[coef] - lo[coef]));
        }
    }
    inv.map(|v| 1.0 / v)
}

/// Kalker's asymptotes for slender ellipses, `g → 0` (Kalker 1990 App. E, as in
/// CONTACT's `linrol`).
fn asymptotic(g: f64, nu: f64, a_lt_b: bool, c33: f64) -> CreepCoefficients {
    if a_lt_b {
        // Narrow in the rolling direction (a ≪ b).
        CreepCoefficients {
            c11: PI * PI / 4.0 / (1.0 - nu),
            c22: PI * PI / 4.0,
            c23: PI * g.sqrt() / 3.0 / (1.0 - nu) * (1.0 + nu * ((16.0 / g).ln() - 5.0)),
            c33,
        }
    } else {
        // Long in the rolling direction (a ≫ b).
        let al = (16.0 / (g * g)).ln();
        let l4 = 3.0 - 4f64.ln();
        CreepCoefficients {
            c11: 2.0 * PI / (al - 2.0 * nu) / g * (1.0 + l4 / (al - 2.0 * nu)),
            c22: 2.0 * PI / g * (1.0 + (1.0 - nu) * l4 / ((1.0 - nu) * al + 2.0 * nu))
                / ((1.0 - nu) * al + 2.0 * nu),
            c23: 2.0 * PI / 3.0 / g.powf(1.5) / ((1.0 - nu) * al - 2.0 + 4.0 * nu),
            c33,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NUS: [f64; 3] = [0.0, 0.25, 0.5];

    #[test]
    fn reproduces_table_nodes_exactly() {
        for (table, flip) in [(&TABLE_A_LT_B, false), (&TABLE_A_GT_B, true)] {
            for (row, entries) in table.iter().enumerate() {
                let g = 0.1 * (row + 1) as f64;
                let ratio = if flip { 1.0 / g } else { g };
                for (inu, nu) in NUS.iter().enumerate() {
                    let c = creep_coefficients(ratio, *nu).unwrap();
                    for (got, want) in [c.c11, c.c22, c.c23, c.c33].iter().zip(entries) {
                        assert!(
                            (got - want[inu]).abs() < 1e-12 * want[inu],
                            "g {g} flip {flip} ν {nu}: {got} vs {}",
                            want[inu]
                        );
                    }
                }
            }
        }
    }

    /// Circle, ν = ¼: Kalker Table E.3 gives C11 = 4.12, C22 = 3.67, C23 = 1.47.
    #[test]
    fn circle_quarter_poisson() {
        let c = creep_coefficients(1.0, 0.25).unwrap();
        assert!((c.c11 - 4.12).abs() < 1e-12);
        assert!((c.c22 - 3.67).abs() < 1e-12);
        assert!((c.c23 - 1.47).abs() < 1e-12);
        // C33 = 1.19 in the transcription described in the module docs.
        assert!((c.c33 - 1.19).abs() < 1e-12);
    }

    /// C33 below g = 0.1: ∝ 1/g for a < b, held for a > b, continuous at 0.1.
    #[test]
    fn c33_beyond_the_table() {
        for nu in NUS {
            let at = |r: f64| creep_coefficients(r, nu).unwrap().c33;
            assert!((at(0.05) - 2.0 * at(0.1)).abs() < 1e-12 * at(0.1));
            assert!((at(0.0999999999) - at(0.1)).abs() < 1e-6 * at(0.1));
            assert!((at(20.0) - at(10.0)).abs() < 1e-12);
        }
    }

    /// Parabola in 1/C by hand for a/b = 2 (row b/a = 0.5), ν = 0.28:
    /// 1/C11 = −0.0528/4.37 + 0.9856/5.10 + 0.0672/6.11. The values 5.2037,
    /// 4.9715, 2.6566 are those with which the blended flexibilities
    /// reproduce CONTACT's printed FLX1..3 for its FASTSIM case
    /// (fastsim.ref_out; see the fastsim tests).
    #[test]
    fn poisson_parabola_in_inverse() {
        let c = creep_coefficients(2.0, 0.28).unwrap();
        let w = poisson_weights(0.28);
        let inv = w[0] / 4.37 + w[1] / 5.10 + w[2] / 6.11;
        assert!((c.c11 - 1.0 / inv).abs() < 1e-12);
        assert!((c.c11 - 5.2037).abs() < 1e-4);
        assert!((c.c22 - 4.9715).abs() < 1e-4);
        assert!((c.c23 - 2.6566).abs() < 1e-4);
    }

    /// Between two table rows the interpolant stays between its values at the
    /// rows (monotone on each interval), for the table's ν and for steel's.
    #[test]
    fn monotone_between_nodes() {
        for nu in [0.0, 0.25, 0.28, 0.3, 0.5] {
            for flip in [false, true] {
                for row in 0..9 {
                    let g0 = 0.1 * (row + 1) as f64;
                    let at = |g: f64| {
                        let r = if flip { 1.0 / g } else { g };
                        let c = creep_coefficients(r, nu).unwrap();
                        [c.c11, c.c22, c.c23, c.c33]
                    };
                    let (lo, hi) = (at(g0), at(g0 + 0.1));
                    let mut prev = lo;
                    for k in 1..=50 {
                        let cur = at(g0 + 0.1 * k as f64 / 50.0);
                        for i in 0..4 {
                            let up = hi[i] >= lo[i];
                            let ok = if up {
                                cur[i] >= prev[i] - 1e-12
                            } else {
                                cur[i] <= prev[i] + 1e-12
                            };
                            assert!(ok, "ν {nu} flip {flip} row {row} coef {i}");
                        }
                        prev = cur;
                    }
                }
            }
        }
    }

    /// Below g = 0.1 the asymptotes take over. The jump at 0.1 is a property
    /// of the formulas (computed: at most 6.0 %, C23 for a < b, ν = ½); the
    /// test pins it so that a transcription error in either shows up.
    #[test]
    fn asymptotes_meet_table() {
        for nu in NUS {
            for flip in [false, true] {
                let r = |g: f64| if flip { 1.0 / g } else { g };
                let t = creep_coefficients(r(0.1), nu).unwrap();
                let s = creep_coefficients(r(0.0999999), nu).unwrap();
                for (x, y) in [(t.c11, s.c11), (t.c22, s.c22), (t.c23, s.c23)] {
                    assert!(
                        ((x - y) / x).abs() < 0.061,
                        "ν {nu} flip {flip}: {x} vs {y}"
                    );
                }
            }
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(creep_coefficients(0.0, 0.25).is_err());
        assert!(creep_coefficients(f64::INFINITY, 0.25).is_err());
        assert!(creep_coefficients(1.0, 0.6).is_err());
        assert!(creep_coefficients(1.0, -0.1).is_err());
        assert!(creep_coefficients(1.0, f64::NAN).is_err());
    }

    /// The interpolation as it was before the tables were laid out by
    /// Poisson's ratio (main at 3947669): one coefficient at a time.
    fn interpolate_by_coefficient(
        table: &[[[f64; 3]; 4]; 10],
        lower: usize,
        t: f64,
        nu: f64,
    ) -> [f64; 4] {
        let w = poisson_weights(nu);
        let upper = (lower + 1).min(9);
        let mut c = [0.0; 4];
        for (coef, out) in c.iter_mut().enumerate() {
            let mut inv = 0.0;
            for (inu, wi) in w.iter().enumerate() {
                let lo = table[lower][coef][inu];
                let hi = table[upper][coef][inu];
                inv += wi / (lo + t * (hi - lo));
            }
            *out = 1.0 / inv;
        }
        c
    }

    /// The interpolation on the tables laid out by Poisson's ratio gives
    /// the coefficients of the interpolation one coefficient at a time to
    /// the bit (the shipped exact table's nodes were computed with them:
    /// `kalker_exact_table`'s `shipped_nodes_are_the_solvers`).
    #[test]
    fn interpolation_by_poisson_is_by_coefficient_to_the_bit() {
        let mut state = 17u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..100_000 {
            let (lower, t) = ((next() * 10.0) as usize, next());
            let nu = [0.28, 0.0, 0.25, 0.5, next() * 0.5][(next() * 5.0) as usize];
            for (by_coefficient, by_poisson) in [
                (&TABLE_A_LT_B, &BY_POISSON_A_LT_B),
                (&TABLE_A_GT_B, &BY_POISSON_A_GT_B),
            ] {
                assert_eq!(
                    interpolate(by_poisson, lower, t, nu).map(f64::to_bits),
                    interpolate_by_coefficient(by_coefficient, lower, t, nu).map(f64::to_bits),
                    "row {lower}, t {t}, nu {nu}"
                );
            }
        }
    }
}
