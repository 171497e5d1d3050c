//! Static (steady-state) equilibrium before a run: Newton's method on the
//! force balance with a finite-difference Jacobian.
//!
//! Unknowns are the positions of all DOFs, except for the DOFs listed as
//! rate unknowns (the wheelsets' spin perturbation, on whose angle no force
//! depends): for those the steady rate is solved instead. Velocities are
//! otherwise zero, so the run starts without a settling transient.

use crate::sparse::{Csc, LuSolver, TripletBuilder};

use crate::solver::integrator::Dynamics;

/// Largest change of a position unknown in one Newton step [m or rad].
const MAX_STEP: f64 = 1e-3;

/// Why the equilibrium was not found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// Newton's method did not converge.
    #[error("static equilibrium not found after {iterations} iterations (largest residual force {residual_n:.3e} N at {dof_name}){context}")]
    NoConvergence {
        /// Iterations made.
        iterations: usize,
        /// Largest remaining force.
        residual_n: f64,
        /// The DOF of the largest remaining force.
        dof: usize,
        /// Its name, e.g. `wheelset_4.y`.
        dof_name: String,
        /// What the system adds to the message (where its bodies stand),
        /// empty or starting with a separator.
        context: String,
    },
    /// The Jacobian was singular.
    #[error("static equilibrium: the stiffness is singular")]
    Singular,
}

/// Result of the static solve.
#[derive(Debug, Clone)]
pub struct Equilibrium {
    /// Positions.
    pub x: Vec<f64>,
    /// Velocities (zero except the rate unknowns).
    pub v: Vec<f64>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Largest remaining force [N or N m].
    pub residual: f64,
    /// Gershgorin bound on the highest natural angular frequency at the
    /// equilibrium, `max_i sqrt(Σ_j |K_ij| / sqrt(m_i m_j))` from the last
    /// Jacobian [rad/s], and the DOF that attains it, over the DOFs the
    /// explicit scheme advances (those a system integrates implicitly held).
    pub omega_max_bound_rad_s: (f64, usize),
    /// The same bound's row sums per DOF, `Σ_j |K_ij| / sqrt(m_i m_j)`
    /// [rad²/s²] (0 for the rate unknowns and the DOFs held): a bound of
    /// `ω²` row by row, from which a track model whose stiffness changes
    /// during the run bounds what is still to come
    /// ([`super::track_model::TrackModel::omega_bound_over_run`]).
    pub omega_squared_row_sums: Vec<f64>,
    /// Gershgorin bound on the largest decay rate `λ = c / m` among the
    /// rate unknowns (the spins, damped by the longitudinal creep forces),
    /// `max_i Σ_j |C_ij| / sqrt(m_i m_j)` over them [1/s], and the DOF that
    /// attains it: the explicit scheme's velocity update needs `λ Δt < 1`.
    pub rate_decay_bound_1_per_s: (f64, usize),
}

/// How the Jacobian of the static solve is formed.
#[derive(Debug, Clone, Copy)]
pub enum JacobianPattern<'a> {
    /// Every column by finite differences (small systems).
    Full,
    /// The columns in `fd_columns` (the nonlinear DOFs: the vehicle and the
    /// track DOFs under the wheels) by finite differences, every other column
    /// from `linear`, the exact stiffness `−∂F/∂x` of the linear DOFs (the
    /// track), in the system's DOF numbering.
    Sparse {
        /// Stiffness of the linear part, order `dof_count`.
        linear: &'a Csc,
        /// Columns whose forces are nonlinear.
        fd_columns: &'a [usize],
    },
}

/// Solves `F(t, x, v) = 0` from the guess `x0`, `v = 0`, treating the DOFs in
/// `rate_unknowns` by their rate. Converged when the largest force is below
/// `tolerance`. Each Newton step is one sparse LU solve, so large systems
/// (the vehicle on a discrete track of thousands of DOFs) solve in
/// milliseconds when `pattern` tells which columns need finite differences.
pub fn solve<D: Dynamics>(
    system: &mut D,
    t_s: f64,
    x0: &[f64],
    rate_unknowns: &[usize],
    pattern: JacobianPattern<'_>,
    tolerance: f64,
    max_iterations: usize,
) -> Result<Equilibrium, EquilibriumError> {
    let unknowns = Unknowns::new(system, rate_unknowns, pattern);
    let n = unknowns.n;
    let mut x = x0.to_vec();
    let mut v = vec![0.0; n];
    let mut f = vec![0.0; n];
    let mut fp = vec![0.0; n];
    probe(system, t_s, &x, &v, &mut f);
    // The Jacobians of the iterations share their pattern as long as the
    // same contacts are closed: its LU analysis is kept.
    let mut lu = LuSolver::default();
    for iteration in 0..=max_iterations {
        let jac = unknowns.jacobian(system, t_s, &mut x, &mut v, &f, &mut fp);
        let (res, dof) = largest_force(&f);
        if res < tolerance || unknowns.negligible(&f, &jac) {
            // Leave the system's recorded forces at the solution.
            probe(system, t_s, &x, &v, &mut fp);
            let row_sums = unknowns.row_sums(&jac);
            return Ok(Equilibrium {
                x,
                v,
                iterations: iteration,
                residual: res,
                omega_max_bound_rad_s: largest_root(&row_sums),
                omega_squared_row_sums: row_sums,
                rate_decay_bound_1_per_s: unknowns.decay_bound(&jac),
            });
        }
        if iteration == max_iterations {
            return Err(EquilibriumError::NoConvergence {
                iterations: max_iterations,
                residual_n: res,
                dof,
                dof_name: system.dof_name(dof),
                context: String::new(),
            });
        }
        let step = newton_step(&mut lu, &jac, &f)?;
        unknowns.line_search(system, t_s, &step, res, &mut x, &mut v, &mut fp);
        std::mem::swap(&mut f, &mut fp);
    }
    unreachable!("the loop returns at its last iteration")
}

/// What the solve knows of each DOF: its mass, whether it is solved by its
/// rate, whether its Jacobian column is formed by finite differences, and
/// whether the system integrates it implicitly.
struct Unknowns<'a> {
    n: usize,
    mass: Vec<f64>,
    is_rate: Vec<bool>,
    is_fd: Vec<bool>,
    implicit: Vec<bool>,
    /// The system's `negligible_motion` of each DOF [m or rad].
    motion_limit: Vec<f64>,
    /// Whether the step limit holds the DOF (`Dynamics::step_limited`).
    limited: Vec<bool>,
    pattern: JacobianPattern<'a>,
}

impl<'a> Unknowns<'a> {
    fn new<D: Dynamics>(system: &D, rate_unknowns: &[usize], pattern: JacobianPattern<'a>) -> Self {
        let n = system.dof_count();
        let mut is_fd = vec![false; n];
        match pattern {
            JacobianPattern::Full => is_fd.iter_mut().for_each(|f| *f = true),
            JacobianPattern::Sparse { fd_columns, .. } => {
                for &j in fd_columns.iter().chain(rate_unknowns) {
                    is_fd[j] = true;
                }
            }
        }
        Self {
            n,
            mass: system.mass_diagonal().to_vec(),
            is_rate: (0..n).map(|i| rate_unknowns.contains(&i)).collect(),
            is_fd,
            implicit: (0..n).map(|i| system.is_implicit(i)).collect(),
            motion_limit: (0..n).map(|i| system.negligible_motion(i)).collect(),
            limited: (0..n).map(|i| system.step_limited(i)).collect(),
            pattern,
        }
    }

    /// The stiffness `−∂F/∂x` (and `−∂F/∂v` in the rate columns) at `x, v`
    /// where the forces are `f`: finite-difference columns probed one by
    /// one (`x` and `v` are restored), the others from the linear part.
    fn jacobian<D: Dynamics>(
        &self,
        system: &mut D,
        t_s: f64,
        x: &mut [f64],
        v: &mut [f64],
        f: &[f64],
        fp: &mut [f64],
    ) -> Csc {
        let n = self.n;
        let mut b = TripletBuilder::new(n);
        for j in 0..n {
            if self.is_fd[j] {
                let h = if self.is_rate[j] { 1e-4 } else { 1e-8 };
                let target = if self.is_rate[j] { &mut *v } else { &mut *x };
                target[j] += h;
                probe(system, t_s, x, v, fp);
                let target = if self.is_rate[j] { &mut *v } else { &mut *x };
                target[j] -= h;
                for i in 0..n {
                    let d = fp[i] - f[i];
                    if d != 0.0 {
                        b.add(i, j, -d / h);
                    }
                }
            } else if let JacobianPattern::Sparse { linear, .. } = self.pattern {
                for (row, value) in linear.column(j) {
                    b.add(row, j, value);
                }
            }
        }
        b.build()
    }

    /// Gershgorin's row sums `Σ_j |K_ij| / sqrt(m_i m_j)` on
    /// `M^-½ K M^-½`, which is similar to `M⁻¹ K` and so has the same
    /// eigenvalues ω², over the position columns. Much tighter than the
    /// discs of `M⁻¹ K` itself where light DOFs (a rail mass's pitch) couple
    /// to heavy ones. DOFs the system integrates implicitly are held: the
    /// explicit scheme's limit is that of the others alone.
    fn row_sums(&self, jac: &Csc) -> Vec<f64> {
        let mut row_sum = vec![0.0f64; self.n];
        for col in (0..self.n).filter(|&j| !self.is_rate[j] && !self.implicit[j]) {
            for (row, value) in jac.column(col) {
                if self.implicit[row] {
                    continue;
                }
                row_sum[row] += value.abs() / (self.mass[row] * self.mass[col]).sqrt();
            }
        }
        row_sum
    }

    /// The largest decay rate's bound among the rate unknowns and its DOF:
    /// the rate columns of the Jacobian hold their damping `−∂F/∂v`.
    fn decay_bound(&self, jac: &Csc) -> (f64, usize) {
        let mut best = (0.0f64, 0usize);
        for col in (0..self.n).filter(|&j| self.is_rate[j] && !self.implicit[j]) {
            let mut sum = 0.0;
            for (row, value) in jac.column(col) {
                if self.is_rate[row] && !self.implicit[row] {
                    sum += value.abs() / (self.mass[row] * self.mass[col]).sqrt();
                }
            }
            if sum > best.0 {
                best = (sum, col);
            }
        }
        best
    }

    /// Converged also when every remaining force would move its own DOF by
    /// less than this through the DOF's own stiffness: the contact tables
    /// interpolate linearly between grid nodes, so near a node Newton can
    /// stall at a few N m of roll or yaw moment, 1e-8 rad of wheelset yaw.
    /// 0.1 µm (µrad; the system's `negligible_motion`) is four orders below
    /// the static deflections (~1 mm) and below the roughness of a new rail.
    fn negligible(&self, f: &[f64], jac: &Csc) -> bool {
        const NEGLIGIBLE_RATE: f64 = 1e-5; // rad/s, of spin rates near 50 rad/s
        let diagonal = jac.diagonal();
        f.iter().zip(&diagonal).enumerate().all(|(i, (fi, k))| {
            let limit = if self.is_rate[i] {
                NEGLIGIBLE_RATE
            } else {
                self.motion_limit[i]
            };
            *k > 0.0 && fi.abs() / k < limit
        })
    }

    /// Moves `x, v` along `step` and leaves the forces there in `fp`.
    /// Backtracking on the largest residual keeps Newton inside the region
    /// where the contacts stay closed. Steps are also limited to 1 mm (or
    /// mrad) over the DOFs the system names (`Dynamics::step_limited`): the
    /// contact forces are stiff and one-sided, and a longer step can lift a
    /// wheel off.
    #[allow(clippy::too_many_arguments)]
    fn line_search<D: Dynamics>(
        &self,
        system: &mut D,
        t_s: f64,
        step: &[f64],
        residual: f64,
        x: &mut [f64],
        v: &mut [f64],
        fp: &mut [f64],
    ) {
        let largest = (0..self.n)
            .filter(|&j| !self.is_rate[j] && self.limited[j])
            .map(|j| step[j].abs())
            .fold(0.0, f64::max);
        let mut lambda = if largest > MAX_STEP {
            MAX_STEP / largest
        } else {
            1.0
        };
        let (x_old, v_old) = (x.to_vec(), v.to_vec());
        loop {
            for j in 0..self.n {
                if self.is_rate[j] {
                    v[j] = v_old[j] + lambda * step[j];
                } else {
                    x[j] = x_old[j] + lambda * step[j];
                }
            }
            probe(system, t_s, x, v, fp);
            if largest_force(fp).0 < residual || lambda < 1e-4 {
                break;
            }
            lambda *= 0.5;
        }
    }
}

/// The largest force's magnitude and its DOF.
fn largest_force(f: &[f64]) -> (f64, usize) {
    f.iter()
        .enumerate()
        .fold((0.0f64, 0usize), |(m, k), (i, &x)| {
            if x.abs() > m {
                (x.abs(), i)
            } else {
                (m, k)
            }
        })
}

/// The largest `sqrt` of the row sums and its row: Gershgorin's bound on
/// the highest natural angular frequency.
fn largest_root(row_sum: &[f64]) -> (f64, usize) {
    row_sum
        .iter()
        .enumerate()
        .fold((0.0f64, 0usize), |(best, at), (i, r)| {
            let w = r.sqrt();
            if w > best {
                (w, i)
            } else {
                (best, at)
            }
        })
}

/// Newton's step: `K Δ = F`. A DOF can lose its stiffness at an iterate (a
/// wheel lifted off): then a small Levenberg–Marquardt shift keeps the step
/// defined.
fn newton_step(lu: &mut LuSolver, jac: &Csc, f: &[f64]) -> Result<Vec<f64>, EquilibriumError> {
    let mut step = f.to_vec();
    if lu.solve(jac, &mut step).is_none() {
        let n = f.len();
        let scale = jac.diagonal().iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let mut shifted = TripletBuilder::new(n);
        for col in 0..n {
            for (row, value) in jac.column(col) {
                shifted.add(row, col, value);
            }
            shifted.add(col, col, 1e-6 * scale.max(1.0));
        }
        step.copy_from_slice(f);
        shifted
            .build()
            .solve(&mut step)
            .ok_or(EquilibriumError::Singular)?;
    }
    Ok(step)
}

/// The forces at a trial state. A trial state may lift a wheel off or move
/// it past what its contact can evaluate: that contact then contributes no
/// force, and Newton's step and its line search go on from the forces all
/// the same (as they do through a wheel lifted off). The state a run starts
/// from is evaluated again by its first step, which stops the run on a
/// failure.
fn probe<D: Dynamics>(system: &mut D, t_s: f64, x: &[f64], v: &[f64], force: &mut [f64]) {
    // The forces are written in full even when the evaluation fails.
    let _ = system.forces(t_s, x, v, force);
}
