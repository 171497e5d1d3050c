//! Kalker's exact theory of steady rolling for a Hertzian patch: the
//! half-space solution that CONTACT computes (J.J. Kalker, *Three-dimensional
//! elastic bodies in rolling contact*, Kluwer 1990, ch. 5; E.A.H. Vollebregt,
//! *User guide for CONTACT*, the `SteadyGS` solver).
//!
//! # The problem (normalised)
//!
//! Lengths are in units of `a` (the patch spans `x² + y²/r² ≤ 1`, `r = b/a`),
//! tractions in units of `μ p0` (`p0 = 3N/(2πab)`, the Hertz peak) and the
//! combined shear modulus is 1. The creepages become `ξ̃ = ξ G/(μ p0)`,
//! `η̃ = η G/(μ p0)`, `φ̃ = φ a G/(μ p0)`; with Poisson's ratio `ν` and `r`
//! they are all the problem has. The conventions are FASTSIM's
//! ([`super::fastsim`]): the material enters at the leading edge `x = +1`,
//! the tractions are those on the wheel.
//!
//! The surfaces are two quasi-identical elastic half-spaces: the relative
//! tangential displacement is `u = A p` with the Boussinesq–Cerruti
//! influence of uniform traction on rectangles, `u_x = (1/πG) ∫∫ [(1 − ν)/R +
//! ν X²/R³] p_x + (ν XY/R³) p_y` (Johnson, *Contact Mechanics*, eq. 3.86; no
//! normal–tangential coupling between equal materials). In steady rolling the
//! slip of the wheel over the rail per unit rolling distance is
//! `s = w − ∂u/∂x` with the rigid slip `w = (ξ − φ y, η + φ x)`; each element
//! either adheres (`s = 0`, `|p| ≤ μ p_n`) or slips (`|p| = μ p_n`,
//! `p = −μ p_n s/|s|`).
//!
//! # Discretisation
//!
//! Elements are rectangles with uniform traction, collocated at their
//! centres, arranged in strips along the rolling direction. The derivative
//! is the upwind difference `(u(x + δx) − u(x))/δx` (CONTACT's steady state
//! with `DQ = DX`), and, as CONTACT does, the spin term of the rigid slip is
//! taken at `x + δx/6` (CONTACT's `facphi`, `m_sdis.f90`). Two grids
//! ([`ExactGrid`]):
//! - [`ExactGrid::Strips`]: equal strips across `y`, each divided into equal
//!   elements between its own leading and trailing edge (Kalker's FASTSIM
//!   strips, here with the full half-space): the edges of the patch are on
//!   element boundaries, and the forces converge smoothly with the grid.
//! - [`ExactGrid::ContactRectangle`]: CONTACT's uniform grid over
//!   `[−s, s] × [−s r, s r]`, elements in contact where the Hertz pressure
//!   is positive at their centre, or where CONTACT's own discrete normal
//!   problem puts pressure ([`NormalPressure::Discrete`]). With CONTACT's
//!   inputs this reproduces CONTACT's results (see the tests).
//!
//! # Solver
//!
//! A nonlinear block Gauss–Seidel in the manner of CONTACT's `SteadyGS`: the
//! elements of a strip are visited from the trailing to the leading edge; an
//! element's traction change is carried by the adhering elements downstream
//! of it up to the next slipping one (the traction differences along the
//! strip are what adhesion fixes locally), and the element's 2 × 2 problem
//! (adhesion, or slip on the Coulomb bound by a scalar Newton iteration) is
//! solved exactly. Sweeps repeat until no traction changes by more than the
//! tolerance.

mod influence;

use influence::discrete_pressure;
pub use influence::tangential_influence;

/// CONTACT's offset of the spin term in the rigid slip, in units of the
/// element length (`facphi = 1/6`).
const SPIN_OFFSET: f64 = 1.0 / 6.0;

/// Element layout of the exact solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExactGrid {
    /// `strips` equal strips across `y`, each with `elements_per_strip`
    /// equal elements between its edges.
    Strips {
        /// Strips across the rolling direction.
        strips: usize,
        /// Elements per strip.
        elements_per_strip: usize,
    },
    /// CONTACT's uniform `mx × my` grid over `[−s, s] × [−s r, s r]`
    /// (CONTACT's `MX`, `MY`, `SCALE`).
    ContactRectangle {
        /// Elements along `x`.
        mx: usize,
        /// Elements along `y`.
        my: usize,
        /// Half-width of the grid over the semi-axis.
        scale: f64,
        /// Normal pressure.
        pressure: NormalPressure,
    },
}

/// The normal pressure of the rectangle grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalPressure {
    /// Hertz's `p0 √(1 − x² − y²/r²)` at the element centres.
    Hertz,
    /// The discrete normal problem on the grid (Boussinesq influence,
    /// pressure ≥ 0, gap ≥ 0, Hertz's total force), as CONTACT solves it.
    Discrete,
}

/// Normalised results (see the module docs for the units).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExactSums {
    /// `∫∫ p_x dA` \[μ p0 a²\].
    pub fx: f64,
    /// `∫∫ p_y dA` \[μ p0 a²\].
    pub fy: f64,
    /// `∫∫ (x p_y − y p_x) dA` \[μ p0 a³\].
    pub mz: f64,
    /// Slipping elements' area over the contact area \[-\].
    pub slip_area_fraction: f64,
    /// `−∫∫ p · s dA` \[(μ p0)² a² / G\], positive when dissipating.
    pub power: f64,
    /// Gauss–Seidel sweeps used.
    pub sweeps: usize,
}

/// A solution's tractions and slip flags, kept to start the next solve.
#[derive(Debug, Clone, Default)]
pub struct ExactState {
    traction: Vec<[f64; 2]>,
    slip: Vec<bool>,
}

impl ExactState {
    /// Scales the tractions by `factor`, each clipped to its element's bound
    /// (the start for a creepage `factor` times this one's).
    pub fn scale(&mut self, solver: &ExactSolver, factor: f64) {
        for (t, e) in self.traction.iter_mut().zip(&solver.elements) {
            let (x, y) = (t[0] * factor, t[1] * factor);
            let norm = x.hypot(y);
            let s = if norm > e.bound { e.bound / norm } else { 1.0 };
            *t = [x * s, y * s];
        }
    }
}

/// One element.
#[derive(Debug, Clone, Copy)]
struct Element {
    x: f64,
    y: f64,
    /// `μ p_n / (μ p0)` at the centre.
    bound: f64,
}

/// One strip: its elements run from `first` (leading) to `first + count − 1`
/// (trailing), all of length `dx`; its upstream point (where `u` is needed
/// for the leading element's difference) is field point `upstream`.
#[derive(Debug, Clone, Copy)]
struct Strip {
    first: usize,
    count: usize,
    dx: f64,
    upstream: usize,
}

/// Bad input to the exact solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExactError {
    /// An input is out of range.
    #[error("exact rolling contact: {what} = {value}: {allowed}")]
    Input {
        /// The input.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

/// The exact solver for one axis ratio, Poisson's ratio and grid: the
/// influence coefficients are computed once and serve every creepage.
#[derive(Debug, Clone)]
pub struct ExactSolver {
    elements: Vec<Element>,
    strips: Vec<Strip>,
    /// Field points: the elements (same index) then the strips' upstream
    /// points; `(x, y)`.
    field_count: usize,
    /// `prefix[(prefix_start[j] + k) · field_count + f] = Σ_{i<k} A(f, i)`
    /// over the elements `i` of strip `j`, as `[xx, yy, xy]`: the influence
    /// of a block of a strip's elements is two lookups, and the field points
    /// of one block are contiguous.
    prefix: Vec<[f64; 3]>,
    prefix_start: Vec<usize>,
    area: f64,
    element_areas: Vec<f64>,
}

impl ExactSolver {
    /// The solver for axis ratio `r = b/a`, Poisson's ratio and grid.
    pub fn new(ratio_b_over_a: f64, poisson: f64, grid: ExactGrid) -> Result<Self, ExactError> {
        let r = ratio_b_over_a;
        if !(r.is_finite() && r > 0.0) {
            return Err(ExactError::Input {
                what: "b/a",
                value: r,
                allowed: "must be finite and > 0",
            });
        }
        if !(poisson.is_finite() && (0.0..=0.5).contains(&poisson)) {
            return Err(ExactError::Input {
                what: "Poisson's ratio",
                value: poisson,
                allowed: "must be in [0, 0.5]",
            });
        }
        let mut elements = Vec::new();
        let mut strips = Vec::new();
        let mut element_areas = Vec::new();
        // (x, y, hx, hy) of each element, and the upstream points.
        let mut rects = Vec::new();
        let mut upstream_points = Vec::new();
        match grid {
            ExactGrid::Strips {
                strips: ny,
                elements_per_strip: nx,
            } => {
                if ny == 0 || nx == 0 {
                    return Err(ExactError::Input {
                        what: "strips or elements per strip",
                        value: 0.0,
                        allowed: "must be ≥ 1",
                    });
                }
                let dy = 2.0 * r / ny as f64;
                for j in 0..ny {
                    let y = -r + (j as f64 + 0.5) * dy;
                    let half = (1.0 - y * y / (r * r)).sqrt();
                    let dx = 2.0 * half / nx as f64;
                    let first = elements.len();
                    for i in 0..nx {
                        let x = half - (i as f64 + 0.5) * dx;
                        let bound = (1.0 - x * x - y * y / (r * r)).max(0.0).sqrt();
                        elements.push(Element { x, y, bound });
                        rects.push((x, y, 0.5 * dx, 0.5 * dy));
                        element_areas.push(dx * dy);
                    }
                    upstream_points.push((half + 0.5 * dx, y));
                    strips.push(Strip {
                        first,
                        count: nx,
                        dx,
                        upstream: 0,
                    });
                }
            }
            ExactGrid::ContactRectangle {
                mx,
                my,
                scale,
                pressure,
            } => {
                if mx == 0 || my == 0 || !(scale.is_finite() && scale >= 1.0) {
                    return Err(ExactError::Input {
                        what: "rectangle grid scale",
                        value: scale,
                        allowed: "mx, my ≥ 1 and scale ≥ 1",
                    });
                }
                let dx = 2.0 * scale / mx as f64;
                let dy = 2.0 * scale * r / my as f64;
                let centre = |ix: usize, iy: usize| {
                    (
                        -scale + (ix as f64 + 0.5) * dx,
                        -scale * r + (iy as f64 + 0.5) * dy,
                    )
                };
                let p = match pressure {
                    NormalPressure::Hertz => (0..mx * my)
                        .map(|i| {
                            let (x, y) = centre(i / my, i % my);
                            (1.0 - x * x - y * y / (r * r)).max(0.0).sqrt()
                        })
                        .collect(),
                    NormalPressure::Discrete => {
                        discrete_pressure(mx, my, dx, dy, centre, r, poisson)
                    }
                };
                for iy in 0..my {
                    // A row's contact is one run of cells (convex patch).
                    let cells: Vec<usize> =
                        (0..mx).rev().filter(|&ix| p[ix * my + iy] > 0.0).collect();
                    if cells.is_empty() {
                        continue;
                    }
                    let first = elements.len();
                    for &ix in &cells {
                        let (x, y) = centre(ix, iy);
                        elements.push(Element {
                            x,
                            y,
                            bound: p[ix * my + iy],
                        });
                        rects.push((x, y, 0.5 * dx, 0.5 * dy));
                        element_areas.push(dx * dy);
                    }
                    let (x_lead, y) = centre(cells[0], iy);
                    upstream_points.push((x_lead + dx, y));
                    strips.push(Strip {
                        first,
                        count: cells.len(),
                        dx,
                        upstream: 0,
                    });
                }
            }
        }
        let n = elements.len();
        for (j, s) in strips.iter_mut().enumerate() {
            s.upstream = n + j;
        }
        let field_count = n + strips.len();
        let field = |f: usize| {
            if f < n {
                (elements[f].x, elements[f].y)
            } else {
                upstream_points[f - n]
            }
        };
        let mut prefix_start = Vec::with_capacity(strips.len());
        let mut stride = 0;
        for s in &strips {
            prefix_start.push(stride);
            stride += s.count + 1;
        }
        let mut prefix = vec![[0.0; 3]; field_count * stride];
        for (s, &start) in strips.iter().zip(&prefix_start) {
            for k in 0..s.count {
                let (xe, ye, hx, hy) = rects[s.first + k];
                let (done, next) = prefix.split_at_mut((start + k + 1) * field_count);
                let prev = &done[(start + k) * field_count..];
                for (f, out) in next[..field_count].iter_mut().enumerate() {
                    let (xf, yf) = field(f);
                    let a = tangential_influence(xf - xe, yf - ye, hx, hy, poisson);
                    *out = [prev[f][0] + a[0], prev[f][1] + a[1], prev[f][2] + a[2]];
                }
            }
        }
        let area = element_areas.iter().sum();
        Ok(Self {
            elements,
            strips,
            field_count,
            prefix,
            prefix_start,
            area,
            element_areas,
        })
    }

    /// Elements in contact.
    pub fn elements(&self) -> usize {
        self.elements.len()
    }

    /// `Σ A(f, k)` over elements `lo..hi` (strip order) of strip `j`.
    #[inline]
    fn block(&self, f: usize, j: usize, lo: usize, hi: usize) -> [f64; 3] {
        let start = self.prefix_start[j];
        let h = self.prefix[(start + hi) * self.field_count + f];
        let l = self.prefix[(start + lo) * self.field_count + f];
        [h[0] - l[0], h[1] - l[1], h[2] - l[2]]
    }

    /// Adds traction `d` on elements `lo..hi` of strip `j` to the
    /// displacements `u` of every field point.
    fn spread(&self, u: &mut [[f64; 2]], j: usize, lo: usize, hi: usize, d: [f64; 2]) {
        let start = self.prefix_start[j];
        let nf = self.field_count;
        let high = &self.prefix[(start + hi) * nf..(start + hi + 1) * nf];
        let low = &self.prefix[(start + lo) * nf..(start + lo + 1) * nf];
        for ((uf, h), l) in u.iter_mut().zip(high).zip(low) {
            let a = [h[0] - l[0], h[1] - l[1], h[2] - l[2]];
            uf[0] += a[0] * d[0] + a[2] * d[1];
            uf[1] += a[2] * d[0] + a[1] * d[1];
        }
    }

    /// Solves the normalised problem (module docs) for the creepages
    /// `(ξ̃, η̃, φ̃)`, to `tolerance` in the traction (units of `μ p0`).
    pub fn solve(&self, xi: f64, eta: f64, phi: f64, tolerance: f64) -> ExactSums {
        let mut state = self.rest();
        self.solve_from(xi, eta, phi, tolerance, &mut state)
    }

    /// The state of zero traction, to start [`Self::solve_from`] with.
    pub fn rest(&self) -> ExactState {
        ExactState {
            traction: vec![[0.0; 2]; self.elements.len()],
            slip: vec![false; self.elements.len()],
        }
    }

    /// As [`Self::solve`], starting from `state` (a solution of nearby
    /// creepages saves sweeps) and leaving the solution in it.
    pub fn solve_from(
        &self,
        xi: f64,
        eta: f64,
        phi: f64,
        tolerance: f64,
        state: &mut ExactState,
    ) -> ExactSums {
        let n = self.elements.len();
        let ExactState { traction: p, slip } = state;
        if p.len() != n || slip.len() != n {
            *p = vec![[0.0; 2]; n];
            *slip = vec![false; n];
        }
        let mut u = vec![[0.0f64; 2]; self.field_count];
        for (j, s) in self.strips.iter().enumerate() {
            for k in 0..s.count {
                let t = p[s.first + k];
                if t != [0.0, 0.0] {
                    self.spread(&mut u, j, k, k + 1, t);
                }
            }
        }
        let max_sweeps = 10_000;
        let mut sweeps = 0;
        // The element's own influence and its influence on its upstream
        // point do not depend on the creepages.
        loop {
            sweeps += 1;
            let mut change: f64 = 0.0;
            for (j, s) in self.strips.iter().enumerate() {
                // Trailing (k = count − 1) to leading (k = 0).
                for k in (0..s.count).rev() {
                    let e = s.first + k;
                    let up = if k == 0 { s.upstream } else { e - 1 };
                    // The adhering run downstream of e that moves with it.
                    let mut hi = k + 1;
                    while hi < s.count && !slip[s.first + hi] {
                        hi += 1;
                    }
                    let own = self.block(e, j, k, hi);
                    let ups = self.block(up, j, k, hi);
                    let kx = (own[0] - ups[0]) / s.dx;
                    let ky = (own[1] - ups[1]) / s.dx;
                    let el = self.elements[e];
                    let sx = xi - phi * el.y + (u[e][0] - u[up][0]) / s.dx;
                    let sy = eta + phi * (el.x + SPIN_OFFSET * s.dx) + (u[e][1] - u[up][1]) / s.dx;
                    let s0 = [sx - kx * p[e][0], sy - ky * p[e][1]];
                    let g = el.bound;
                    let (q, slips) = local_solution(s0, kx, ky, g);
                    slip[e] = slips;
                    let d = [q[0] - p[e][0], q[1] - p[e][1]];
                    change = change.max(d[0].abs().max(d[1].abs()));
                    if d == [0.0, 0.0] {
                        continue;
                    }
                    for t in &mut p[e..s.first + hi] {
                        t[0] += d[0];
                        t[1] += d[1];
                    }
                    self.spread(&mut u, j, k, hi, d);
                    // Adhering elements carried over their bound are clipped.
                    for m in k + 1..hi {
                        let i = s.first + m;
                        let b = self.elements[i].bound;
                        let norm = p[i][0].hypot(p[i][1]);
                        if norm > b {
                            let f = b / norm - 1.0;
                            let dd = [p[i][0] * f, p[i][1] * f];
                            p[i][0] += dd[0];
                            p[i][1] += dd[1];
                            self.spread(&mut u, j, m, m + 1, dd);
                        }
                    }
                }
            }
            if change <= tolerance || sweeps >= max_sweeps {
                break;
            }
        }
        let mut out = ExactSums {
            sweeps,
            ..Default::default()
        };
        let mut slip_area = 0.0;
        for s in &self.strips {
            for k in 0..s.count {
                let e = s.first + k;
                let up = if k == 0 { s.upstream } else { e - 1 };
                let el = self.elements[e];
                let da = self.element_areas[e];
                let sx = xi - phi * el.y + (u[e][0] - u[up][0]) / s.dx;
                let sy = eta + phi * (el.x + SPIN_OFFSET * s.dx) + (u[e][1] - u[up][1]) / s.dx;
                out.fx += p[e][0] * da;
                out.fy += p[e][1] * da;
                out.mz += (el.x * p[e][1] - el.y * p[e][0]) * da;
                out.power -= (p[e][0] * sx + p[e][1] * sy) * da;
                if slip[e] {
                    slip_area += da;
                }
            }
        }
        out.slip_area_fraction = if self.area > 0.0 {
            slip_area / self.area
        } else {
            0.0
        };
        out
    }
}

/// The element's traction for `s = s0 + K p` (`K = diag(kx, ky)`, positive)
/// under the bound `g`: adhesion `p = −K⁻¹ s0` if it is within the bound,
/// else slip `p = −g e` with `s = λ e`, `s0 = (λ + g K) e`, `|e| = 1`, whose
/// `λ > 0` is the one root of `Σ s0ᵢ²/(λ + g kᵢ)² = 1` (Newton from above).
fn local_solution(s0: [f64; 2], kx: f64, ky: f64, g: f64) -> ([f64; 2], bool) {
    let trial = [-s0[0] / kx, -s0[1] / ky];
    if trial[0] * trial[0] + trial[1] * trial[1] <= g * g {
        return (trial, false);
    }
    // The function is convex and decreasing, and at this start not below 1
    // (every λ + g kᵢ ≤ |s0|): Newton's iterates rise monotonically to the
    // root.
    let mut lam = (s0[0].hypot(s0[1]) - g * kx.max(ky)).max(0.0);
    for _ in 0..100 {
        let (ax, ay) = (lam + g * kx, lam + g * ky);
        let (fx, fy) = (s0[0] / ax, s0[1] / ay);
        let f = fx * fx + fy * fy - 1.0;
        let df = -2.0 * (fx * fx / ax + fy * fy / ay);
        let step = f / df;
        lam -= step;
        if step.abs() <= 1e-15 * (lam + g * kx.min(ky)) {
            break;
        }
    }
    let e = [s0[0] / (lam + g * kx), s0[1] / (lam + g * ky)];
    let norm = e[0].hypot(e[1]);
    ([-g * e[0] / norm, -g * e[1] / norm], true)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::contact::kalker::creep_coefficients;

    fn strips(n: usize) -> ExactGrid {
        ExactGrid::Strips {
            strips: n,
            elements_per_strip: 2 * n,
        }
    }

    /// CONTACT's FASTSIM case (`examples/fastsim.inp`, first case: exact
    /// theory, steady rolling): a = 8 mm, b = 4 mm, FN = 82 kN, G = 82 GPa,
    /// ν = 0.28, μ = 0.3, η = −6.25e-4, φ = 6.25e-4 1/mm, on CONTACT's grid
    /// (MX = MY = 44, SCALE = 1.1, DQ = DX) with its discrete normal problem.
    /// `fastsim.ref_out`, case 1: FY/(μFN) = −0.6074, MZ = −4.821e4 N mm,
    /// 1276 elements in contact of which 920 slip. The tolerances are half a
    /// unit of the printed last digit (2 units of the slip count, as an
    /// element at the slip boundary may flip within the tolerance).
    #[test]
    fn contact_exact_case_on_contacts_grid() {
        let (a, n, g, mu) = (8e-3, 82e3, 82e9, 0.3);
        let r = 0.5;
        let p0 = 3.0 * n / (2.0 * PI * a * (r * a));
        let scale = g / (mu * p0);
        let solver = ExactSolver::new(
            r,
            0.28,
            ExactGrid::ContactRectangle {
                mx: 44,
                my: 44,
                scale: 1.1,
                pressure: NormalPressure::Discrete,
            },
        )
        .unwrap();
        assert_eq!(solver.elements(), 1276);
        let s = solver.solve(0.0, -6.25e-4 * scale, 0.625 * a * scale, 1e-9);
        let mu_n = 2.0 * PI / 3.0 * r;
        let fy = s.fy / mu_n;
        assert!((fy - (-0.6074)).abs() < 5e-5, "FY/(μN) = {fy}");
        let mz_n_mm = s.mz * mu * p0 * a * a * a * 1e3;
        assert!((mz_n_mm - (-4.821e4)).abs() < 5.0, "MZ = {mz_n_mm} N mm");
        let slipping = s.slip_area_fraction * 1276.0;
        assert!((slipping - 920.0).abs() <= 2.0, "{slipping} slip");
        assert!(s.fx.abs() < 1e-9);
    }

    /// At vanishing creepage the solution is Kalker's linear theory. Each
    /// grid errs to first order in the element length; extrapolated from the
    /// strips 6 × 12 and 12 × 24 it meets Kalker's C11, C22, C23 (Kalker 1990
    /// Table E.3, [`creep_coefficients`]) within 1 %, about the accuracy of
    /// the table's own three digits and of its interpolation in ν.
    #[test]
    fn small_creepage_meets_kalkers_coefficients() {
        let e = 1e-6;
        for r in [0.2f64, 0.5, 1.0, 2.0, 5.0] {
            let coarse = ExactSolver::new(r, 0.28, strips(6)).unwrap();
            let fine = ExactSolver::new(r, 0.28, strips(12)).unwrap();
            let both = |xi: f64, eta: f64, phi: f64| {
                let (c, f) = (
                    coarse.solve(xi, eta, phi, 1e-15),
                    fine.solve(xi, eta, phi, 1e-15),
                );
                assert_eq!(f.slip_area_fraction, 0.0);
                (2.0 * f.fx - c.fx, 2.0 * f.fy - c.fy)
            };
            // Normalised: Fx = −r C11 ξ̃, Fy = −r (C22 η̃ + √r C23 φ̃).
            let c11 = -both(e, 0.0, 0.0).0 / (r * e);
            let c22 = -both(0.0, e, 0.0).1 / (r * e);
            let c23 = -both(0.0, 0.0, e).1 / (r.powf(1.5) * e);
            let k = creep_coefficients(1.0 / r, 0.28).unwrap();
            for (name, got, want) in [
                ("C11", c11, k.c11),
                ("C22", c22, k.c22),
                ("C23", c23, k.c23),
            ] {
                assert!(
                    ((got - want) / want).abs() < 0.01,
                    "b/a {r}: {name} {got:.4} against Kalker's {want:.4}"
                );
            }
        }
    }

    /// Far beyond saturation every element slips against the rigid slip:
    /// the force is the bound's integral over the elements, opposite to the
    /// creepage, and the power is that force times the creepage.
    #[test]
    fn large_creepage_slides() {
        let solver = ExactSolver::new(0.7, 0.28, strips(8)).unwrap();
        let bound_integral: f64 = solver
            .elements
            .iter()
            .zip(&solver.element_areas)
            .map(|(e, da)| e.bound * da)
            .sum();
        let (xi, eta) = (300.0, -400.0);
        let s = solver.solve(xi, eta, 0.0, 1e-12);
        assert_eq!(s.slip_area_fraction, 1.0);
        let f = s.fx.hypot(s.fy);
        assert!(
            ((f - bound_integral) / bound_integral).abs() < 1e-3,
            "{f} {bound_integral}"
        );
        let cos = -(s.fx * xi + s.fy * eta) / (f * xi.hypot(eta));
        assert!(cos > 0.9999, "{cos}");
        // The elastic part of the slip is small against the rigid slip.
        let rigid_power = f * xi.hypot(eta);
        assert!(((s.power - rigid_power) / rigid_power).abs() < 0.01);
    }

    /// Reversing the creepages reverses the tractions; mirroring `y`
    /// (`η, φ → −η, −φ`) mirrors them: the symmetries the table relies on.
    #[test]
    fn reversed_and_mirrored_creepages() {
        let solver = ExactSolver::new(1.6, 0.28, strips(6)).unwrap();
        let (xi, eta, phi) = (0.3, -0.2, 0.5);
        let f = solver.solve(xi, eta, phi, 1e-12);
        let rev = solver.solve(-xi, -eta, -phi, 1e-12);
        let mir = solver.solve(xi, -eta, -phi, 1e-12);
        let close = |p: f64, q: f64| (p - q).abs() < 1e-9;
        assert!(close(rev.fx, -f.fx) && close(rev.fy, -f.fy) && close(rev.mz, -f.mz));
        assert!(close(mir.fx, f.fx) && close(mir.fy, -f.fy) && close(mir.mz, -f.mz));
        assert!(close(rev.slip_area_fraction, f.slip_area_fraction));
        assert!(close(mir.slip_area_fraction, f.slip_area_fraction));
    }

    /// The strips converge to first order in the element length on CONTACT's
    /// case: each halving of the elements halves the change (ratio 0.5 ±
    /// 0.15), which is what the table's Richardson extrapolation assumes.
    #[test]
    fn strips_converge_to_first_order() {
        let (a, n, g, mu) = (8e-3, 82e3, 82e9, 0.3);
        let r = 0.5;
        let p0 = 3.0 * n / (2.0 * PI * a * (r * a));
        let scale = g / (mu * p0);
        let fy: Vec<f64> = [6, 12, 24]
            .iter()
            .map(|&m| {
                ExactSolver::new(r, 0.28, strips(m))
                    .unwrap()
                    .solve(0.0, -6.25e-4 * scale, 0.625 * a * scale, 1e-8)
                    .fy
            })
            .collect();
        let ratio = (fy[2] - fy[1]) / (fy[1] - fy[0]);
        assert!((ratio - 0.5).abs() < 0.15, "{fy:?}: ratio {ratio}");
    }

    #[test]
    fn bad_input_is_refused() {
        assert!(ExactSolver::new(0.0, 0.28, strips(4)).is_err());
        assert!(ExactSolver::new(1.0, 0.6, strips(4)).is_err());
        assert!(ExactSolver::new(1.0, 0.28, strips(0)).is_err());
    }
}
