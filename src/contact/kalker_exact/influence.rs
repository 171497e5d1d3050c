//! The elastic half-space of the exact theory: the tangential influence
//! coefficients of uniform traction on a rectangle (Boussinesq–Cerruti,
//! integrated in closed form) and the discrete Hertz pressure of a grid.

use std::f64::consts::PI;

use crate::contact::hertz::elliptic_k_and_k_minus_e;

/// Antiderivatives over a rectangle: `[∫∫1/R, ∫∫X²/R³, ∫∫Y²/R³, ∫∫XY/R³]`
/// at the corner `(x, y)`.
pub(super) fn corner_terms(x: f64, y: f64) -> [f64; 4] {
    // ln(t + R) without cancellation for t < 0: t + R = s²/(R − t).
    let ln_plus = |t: f64, r: f64, s: f64| {
        if t >= 0.0 {
            (t + r).ln()
        } else {
            (s * s / (r - t)).ln()
        }
    };
    let r = x.hypot(y);
    let tx = if x == 0.0 { 0.0 } else { x * ln_plus(y, r, x) };
    let ty = if y == 0.0 { 0.0 } else { y * ln_plus(x, r, y) };
    [tx + ty, ty, tx, -r]
}

/// The rectangle `[−hx, hx] × [−hy, hy]` integrals of [`corner_terms`] seen
/// from `(x, y)`.
pub(super) fn rectangle_integrals(x: f64, y: f64, hx: f64, hy: f64) -> [f64; 4] {
    let mut s = [0.0; 4];
    for (sx, cx) in [(1.0, x + hx), (-1.0, x - hx)] {
        for (sy, cy) in [(1.0, y + hy), (-1.0, y - hy)] {
            let t = corner_terms(cx, cy);
            for k in 0..4 {
                s[k] += sx * sy * t[k];
            }
        }
    }
    s
}

/// Relative tangential displacement at `(x, y)` from unit uniform traction on
/// the rectangle of half-widths `(hx, hy)` at the origin, per unit `1/G`:
/// `[A_xx, A_yy, A_xy]` (Cerruti, two equal half-spaces).
pub fn tangential_influence(x: f64, y: f64, hx: f64, hy: f64, poisson: f64) -> [f64; 3] {
    let s = rectangle_integrals(x, y, hx, hy);
    [
        ((1.0 - poisson) * s[0] + poisson * s[1]) / PI,
        ((1.0 - poisson) * s[0] + poisson * s[2]) / PI,
        poisson * s[3] / PI,
    ]
}

/// Hertz's gap `A x² + B y²` and approach `δ` of the normalised problem
/// (`a = 1`, `b = r`, `p0 = 1`, `G = 1`): `(A, B, δ)` (Johnson, *Contact
/// Mechanics*, §3.5, with `E* = G/(1 − ν)` for equal materials).
pub(super) fn hertz_gap(r: f64, poisson: f64) -> (f64, f64, f64) {
    let e_star = 1.0 / (1.0 - poisson);
    let (major, minor) = if r <= 1.0 { (1.0, r) } else { (r, 1.0) };
    let k = minor / major;
    let e2 = 1.0 - k * k;
    let (kk, k_minus_e) = elliptic_k_and_k_minus_e(k);
    let c = minor / (e_star * major * major);
    let (along_major, along_minor) = if e2 < 1e-12 {
        (c * PI / 4.0, c * PI / 4.0)
    } else {
        (
            c * k_minus_e / e2,
            c * ((kk - k_minus_e) / (k * k) - kk) / e2,
        )
    };
    let delta = minor * kk / e_star;
    if r <= 1.0 {
        (along_major, along_minor, delta)
    } else {
        (along_minor, along_major, delta)
    }
}

/// CONTACT's discrete normal problem on the `mx × my` grid: the pressure
/// (over `p0`) at every cell, row-major in `x` then `y`.
pub(super) fn discrete_pressure(
    mx: usize,
    my: usize,
    dx: f64,
    dy: f64,
    centre: impl Fn(usize, usize) -> (f64, f64),
    r: f64,
    poisson: f64,
) -> Vec<f64> {
    let (ca, cb, mut delta) = hertz_gap(r, poisson);
    let n = mx * my;
    let nyo = 2 * my - 1;
    let mut bz = vec![0.0; (2 * mx - 1) * nyo];
    for di in 0..(2 * mx - 1) {
        for dj in 0..nyo {
            let x = (di as f64 - (mx as f64 - 1.0)) * dx;
            let y = (dj as f64 - (my as f64 - 1.0)) * dy;
            bz[di * nyo + dj] =
                (1.0 - poisson) / PI * rectangle_integrals(x, y, 0.5 * dx, 0.5 * dy)[0];
        }
    }
    let coef = |i: usize, j: usize| {
        let (ix, iy, jx, jy) = (i / my, i % my, j / my, j % my);
        bz[(ix + mx - 1 - jx) * nyo + (iy + my - 1 - jy)]
    };
    let pos: Vec<(f64, f64)> = (0..n).map(|i| centre(i / my, i % my)).collect();
    let gap: Vec<f64> = pos.iter().map(|&(x, y)| ca * x * x + cb * y * y).collect();
    let target = 2.0 * PI * r / 3.0;
    let mut p: Vec<f64> = pos
        .iter()
        .map(|&(x, y)| (1.0 - x * x - y * y / (r * r)).max(0.0).sqrt())
        .collect();
    let mut u = vec![0.0; n];
    for (j, &pj) in p.iter().enumerate() {
        if pj != 0.0 {
            for (i, ui) in u.iter_mut().enumerate() {
                *ui += coef(i, j) * pj;
            }
        }
    }
    let diag = bz[(mx - 1) * nyo + my - 1];
    // Projected Gauss–Seidel at fixed approach, then the approach scaled by
    // Hertz's N ∝ δ^1.5 until the total force is Hertz's.
    for _ in 0..40 {
        for _ in 0..20_000 {
            let mut change: f64 = 0.0;
            for i in 0..n {
                let q = (p[i] + (delta - gap[i] - u[i]) / diag).max(0.0);
                let d = q - p[i];
                if d != 0.0 {
                    p[i] = q;
                    change = change.max(d.abs());
                    for (k, uk) in u.iter_mut().enumerate() {
                        *uk += coef(k, i) * d;
                    }
                }
            }
            if change < 1e-13 {
                break;
            }
        }
        let total: f64 = p.iter().sum::<f64>() * dx * dy;
        let f = target / total;
        if (f - 1.0).abs() < 1e-12 {
            break;
        }
        delta *= f.powf(2.0 / 3.0);
    }
    p
}
