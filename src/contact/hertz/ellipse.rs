//! The contact ellipse's shape: the complete elliptic integrals, the axis
//! ratio that a curvature ratio asks for (a Newton solve), and a table of
//! both over the ratios wheel and rail meet, for the time step's hot path.

use std::f64::consts::PI;

/// Complete elliptic integrals `K(m)` and `K(m) − E(m)` of parameter
/// `m = 1 − k²`, given the complementary modulus `k ∈ (0, 1]`.
///
/// The AGM converges quadratically: once `c_n < 1e-9 a_n` the next `c` is
/// below 1e-18 and `a_n` has converged to the last bit, so the loop stops
/// there (5–7 steps for `k ≥ 1e-4`).
pub fn elliptic_k_and_k_minus_e(k: f64) -> (f64, f64) {
    let mut a = 1.0;
    let mut b = k;
    // sum_{n≥0} 2^(n−1) c_n², c_0² = m.
    let mut sum = 0.5 * (1.0 - k) * (1.0 + k);
    let mut weight = 0.5;
    for _ in 0..40 {
        let c = 0.5 * (a - b);
        weight *= 2.0;
        sum += weight * c * c;
        let a_next = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = a_next;
        if c.abs() <= 1e-9 * a {
            // One more step's c² (≤ 1e-36 a²) would not change the sums.
            let c_last = 0.5 * (a - b);
            sum += 2.0 * weight * c_last * c_last;
            let a_last = 0.5 * (a + b);
            a = a_last;
            break;
        }
    }
    let big_k = PI / (2.0 * a);
    (big_k, big_k * sum)
}

/// `ln((E/k² − K) / (K − E))`, the log of the curvature ratio
/// `A_minor / A_major` that an ellipse of axis ratio `k` belongs to, and `K`,
/// `(K − E)/m` for the semi-axis formula.
pub(super) fn ratio_terms(k: f64) -> (f64, f64, f64) {
    let (big_k, k_minus_e) = elliptic_k_and_k_minus_e(k);
    let m = (1.0 - k) * (1.0 + k);
    // E/k² − K = K (m − S) / k², with S = (K − E)/K; m − S has no cancellation.
    let s = k_minus_e / big_k;
    let ratio = (m - s) / (k * k * s);
    // (K − E)/m → π/4 at the circle; its limit is used when m is tiny (0/0).
    // m = (1 − k)(1 + k) throughout: 1 − k² would lose digits near the circle.
    let k_minus_e_over_m = if m > 1e-12 { k_minus_e / m } else { PI / 4.0 };
    (ratio.ln(), big_k, k_minus_e_over_m)
}

/// Axis ratio `k = β/α ≤ 1` of the Hertz ellipse whose curvature ratio is
/// `r = A_minor / A_major ≥ 1`.
///
/// Newton's method on `t = ln k` for `F(t) = ln N − ln D − ln r`, with
/// `N = E/k² − K = K (m − S)/k²`, `D = K − E = K S`, `S = (K − E)/K`, and
/// the exact derivatives `dK/dm = (E − k²K)/(2 m k²) = K (m − S)/(2 m k²)`,
/// `dE/dm = (E − K)/(2m) = −K S/(2m)` (A&S 17.3.10–11), all free of
/// cancellation. Started from Hamrock & Brewe's `α/β ≈ r^(2/π)` (J. Lubr.
/// Technol. 105, 1983; within 4 % for r ≤ 1e4), it converges quadratically:
/// three or four steps to 1e-15.
///
/// `start_k`, when given (the previous step's ellipse), replaces the
/// Hamrock–Brewe start: a nearby start saves one or two Newton steps.
pub(super) fn axis_ratio_for_curvature_ratio(r: f64, start_k: Option<f64>) -> f64 {
    if r <= 1.0 + 1e-12 {
        return 1.0;
    }
    let target = r.ln();
    let mut t = match start_k {
        Some(k) if k > 0.0 && k < 1.0 => k.ln(),
        _ => -(2.0 / PI) * target,
    };
    for _ in 0..30 {
        let k = t.exp();
        let k2 = k * k;
        let m = (1.0 - k) * (1.0 + k);
        let (big_k, k_minus_e) = elliptic_k_and_k_minus_e(k);
        let s = k_minus_e / big_k;
        let n = big_k * (m - s) / k2;
        let d = k_minus_e;
        let f = (n / d).ln() - target;
        let dk_dm = big_k * (m - s) / (2.0 * m * k2);
        let de_dm = -big_k * s / (2.0 * m);
        let dn_dm = de_dm / k2 + (big_k - k_minus_e) / (k2 * k2) - dk_dm;
        let dd_dm = dk_dm - de_dm;
        // dm/dt = −2k².
        let slope = (dn_dm / n - dd_dm / d) * (-2.0 * k2);
        let step = (f / slope).clamp(-1.0, 1.0);
        t -= step;
        if t >= 0.0 {
            // The circle is only reached for r = 1; stay inside.
            t = -1e-12;
        }
        // Quadratic convergence: after a step below 1e-9 the error is ~1e-18.
        if step.abs() < 1e-9 {
            break;
        }
    }
    t.exp()
}

/// The ellipse of curvature ratio `r`: its axis ratio `k`, `K(k)` and
/// `(K − E)/m`, by Newton's method ([`axis_ratio_for_curvature_ratio`]).
pub(super) fn ellipse_terms(r: f64, start_k: Option<f64>) -> (f64, f64, f64) {
    let k = axis_ratio_for_curvature_ratio(r, start_k);
    if k >= 1.0 {
        return (1.0, PI / 2.0, PI / 4.0);
    }
    let (_, big_k, k_minus_e_over_m) = ratio_terms(k.min(1.0 - 1e-15));
    (k, big_k, k_minus_e_over_m)
}

/// Node spacing of [`EllipseTable`] in `ln r`.
pub(super) const ELLIPSE_TABLE_STEP: f64 = 1.0 / 256.0;

/// Nodes of [`EllipseTable`]: `ln r` from 0 to 12 (r to 1.6e5, beyond any
/// wheel–rail contact; larger ratios are solved directly).
pub(super) const ELLIPSE_TABLE_NODES: usize = 12 * 256 + 1;

/// [`ellipse_terms`] at `ln r = i / 256`, interpolated by cubics through
/// four nodes: the terms are smooth in `ln r`, and the interpolation's
/// error (h⁴ ≈ 2e-10 times their fourth derivative) is far below a
/// contact's other errors (a test bounds it by 1e-9). A time step's Hertz
/// update is then a lookup in place of Newton's method on elliptic
/// integrals.
pub(super) struct EllipseTable {
    /// `(ln k, K, (K − E)/m)` per node.
    pub(super) nodes: Vec<[f64; 3]>,
}

pub(super) fn ellipse_table() -> &'static EllipseTable {
    static TABLE: std::sync::OnceLock<EllipseTable> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut start = None;
        let nodes = (0..ELLIPSE_TABLE_NODES)
            .map(|i| {
                let (k, big_k, k_minus_e_over_m) =
                    ellipse_terms((i as f64 * ELLIPSE_TABLE_STEP).exp(), start);
                start = Some(k);
                [k.ln(), big_k, k_minus_e_over_m]
            })
            .collect();
        EllipseTable { nodes }
    })
}

impl EllipseTable {
    /// The terms at curvature ratio `r`; `None` outside the cubics' range
    /// (the first interval, next to the circle, included).
    pub(super) fn terms(&self, r: f64) -> Option<(f64, f64, f64)> {
        let x = r.ln() / ELLIPSE_TABLE_STEP;
        if !(x >= 1.0 && x < (ELLIPSE_TABLE_NODES - 2) as f64) {
            return None;
        }
        let i = x as usize;
        let u = x - i as f64;
        // Lagrange weights of the nodes i − 1 .. i + 2 at i + u.
        let w = [
            -u * (u - 1.0) * (u - 2.0) / 6.0,
            (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0,
            -(u + 1.0) * u * (u - 2.0) / 2.0,
            (u + 1.0) * u * (u - 1.0) / 6.0,
        ];
        let mut t = [0.0; 3];
        for (node, wj) in self.nodes[i - 1..i + 3].iter().zip(w) {
            for (tj, v) in t.iter_mut().zip(node) {
                *tj += wj * v;
            }
        }
        Some((t[0].exp(), t[1], t[2]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::hertz::HertzGeometry;

    /// Abramowitz & Stegun, Table 17.1 (m = 0.5, k = 1/√2):
    /// K = 1.854074677301372, E = 1.350643881047675.
    #[test]
    fn elliptic_integrals_match_abramowitz_stegun() {
        let (k, k_minus_e) = elliptic_k_and_k_minus_e(0.5f64.sqrt());
        assert!((k - 1.854_074_677_301_372).abs() < 1e-14);
        assert!((k - k_minus_e - 1.350_643_881_047_675).abs() < 1e-14);
    }

    /// The Newton solve for the axis ratio converges over the whole range of
    /// curvature ratios met on wheel and rail (nearly circular to 1e4).
    #[test]
    fn axis_ratio_solve_converges_everywhere() {
        for i in 0..=210 {
            let r = 1.0 + 10f64.powf(-9.0 + i as f64 * 0.1);
            let k = axis_ratio_for_curvature_ratio(r, None);
            assert!(k > 0.0 && k <= 1.0);
            let (ln_r, _, _) = ratio_terms(k);
            // Near the circle ln r itself is tiny: compare absolutely there.
            assert!(
                (ln_r - r.ln()).abs() < 1e-12 * r.ln().max(1e-3),
                "r {r}: k {k}"
            );
        }
    }

    /// The interpolated ellipse terms are Newton's to 1e-9 over the table
    /// (at nodes, midway and at quarter points), and the table hands the
    /// ratios outside it to Newton.
    #[test]
    fn ellipse_table_matches_newton() {
        let table = ellipse_table();
        let mut worst = 0.0f64;
        for j in 5..4 * (ELLIPSE_TABLE_NODES - 3) {
            let r = (j as f64 * 0.25 * ELLIPSE_TABLE_STEP).exp();
            let (k, big_k, q) = table.terms(r).expect("inside the table");
            let (k0, big_k0, q0) = ellipse_terms(r, None);
            for (x, y) in [(k, k0), (big_k, big_k0), (q, q0)] {
                worst = worst.max(((x - y) / y).abs());
            }
        }
        eprintln!("ellipse table: largest relative error {worst:.2e}");
        assert!(worst < 1e-9, "largest relative error {worst:.2e}");
        for r in [1.0, 1.001, 2e5, 1e9] {
            assert!(table.terms(r).is_none(), "{r}");
        }
        // Beyond the table the solve is Newton's.
        let far = HertzGeometry::new(1.0, 1e7, 1.15e11).unwrap();
        let (k0, _, _) = ellipse_terms(1e7, None);
        assert!((far.ratio_a_over_b() - 1.0 / k0).abs() < 1e-12 / k0);
    }
}
