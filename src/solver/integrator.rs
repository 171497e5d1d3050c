//! Zhai's fast explicit two-step integration method (W. Zhai, Two simple
//! fast integration methods for large-scale dynamic problems in engineering,
//! Int. J. Numer. Meth. Engng 39 (1996) 4199–4214), the scheme of
//! vehicle–track codes for large track models:
//!
//! ```text
//! X(n+1) = X(n) + V(n) Δt + (½ + ψ) A(n) Δt² − ψ A(n−1) Δt²
//! V(n+1) = V(n) + (1 + φ) A(n) Δt − φ A(n−1) Δt
//! ```
//!
//! with `A(n) = M⁻¹ F(X(n), V(n))` and `ψ = φ = ½` (the first step uses
//! `ψ = φ = 0`). Each step needs one force evaluation and no solve: the mass
//! matrices of the vehicle and of both track models are diagonal. The scheme
//! is conditionally stable; [`stable_step_limit_s`] gives the bound for the
//! highest natural frequency.
//!
//! # Implicit partition
//!
//! A system may advance some of its DOFs itself, implicitly
//! ([`Dynamics::advance_implicit`]): after Zhai's formula has given every
//! other DOF its new position and velocity, the system receives the step's
//! old state, its accelerations and those new values, and overwrites its
//! implicit DOFs (the moving-mass track's units use the trapezoidal rule,
//! see [`crate::sim::moving_mass`]). The step then stays one force
//! evaluation, and its stability limit is that of the explicit DOFs alone,
//! with the implicit ones held ([`Dynamics::is_implicit`]).

/// A mechanical system `M ẍ = F(t, x, ẋ)` with diagonal `M`.
pub trait Dynamics {
    /// Why a force evaluation failed (e.g. a wheel off the rails).
    type Error;
    /// Number of DOFs.
    fn dof_count(&self) -> usize;
    /// The name of DOF `d` in messages, e.g. `wheelset_4.y` (by default
    /// its number).
    fn dof_name(&self, d: usize) -> String {
        format!("DOF {d}")
    }
    /// The diagonal of the mass matrix.
    fn mass_diagonal(&self) -> &[f64];
    /// Writes all forces at time `t_s` into `force` (overwritten). On an
    /// error `force` is still written in full (a failed contact contributes
    /// nothing), so that a solver probing trial states may go on; the error
    /// is the first failure of the evaluation.
    fn forces(
        &mut self,
        t_s: f64,
        x: &[f64],
        v: &[f64],
        force: &mut [f64],
    ) -> Result<(), Self::Error>;
    /// Whether the system advances DOF `dof` itself (none by default).
    fn is_implicit(&self, _dof: usize) -> bool {
        false
    }
    /// A motion of DOF `dof` too small to matter [m or rad]: a static solve
    /// whose remaining forces would move every DOF by less than this
    /// through its own stiffness has converged (0.1 µm or µrad by default).
    fn negligible_motion(&self, _dof: usize) -> f64 {
        1e-7
    }
    /// Whether a static solve's step limit (1 mm or mrad) holds DOF `dof`:
    /// the DOFs whose forces are stiff and one-sided (a wheelset on its
    /// contacts, the rails under it), which a longer step can lift off.
    /// Every DOF by default.
    fn step_limited(&self, _dof: usize) -> bool {
        true
    }
    /// Whether any DOF is implicit (then [`Self::advance_implicit`] is
    /// called every step).
    fn has_implicit_dofs(&self) -> bool {
        false
    }
    /// Overwrites the implicit DOFs of `step.x`, `step.v` with their values
    /// at the end of the step; the explicit ones are already there. Called
    /// right after [`Self::forces`] at the step's start.
    fn advance_implicit(&mut self, _step: ImplicitStep<'_>) {}
    /// Called by the time loop before each step with the state at `t_s`: a
    /// model whose DOFs follow the vehicle (a travelling track window) moves
    /// them here, in `x`, `v` and the previous acceleration alike. Nothing
    /// by default.
    fn reindex(&mut self, _t_s: f64, _state: &mut State) {}
}

/// The state of a run, owned by the time loop and advanced by [`Zhai::step`].
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Displacements.
    pub x: Vec<f64>,
    /// Velocities.
    pub v: Vec<f64>,
    /// Accelerations at the start of the last step, `M⁻¹ F(x, v)` there;
    /// the next step's previous acceleration.
    pub a: Vec<f64>,
    /// Steps taken (the first uses `ψ = φ = 0`, having no previous one).
    pub steps_taken: u64,
}

impl State {
    /// A state at `x`, `v` before any step.
    pub fn new(x: Vec<f64>, v: Vec<f64>) -> Self {
        let a = vec![0.0; x.len()];
        Self {
            x,
            v,
            a,
            steps_taken: 0,
        }
    }
}

/// One step as [`Dynamics::advance_implicit`] sees it.
#[derive(Debug)]
pub struct ImplicitStep<'a> {
    /// The time step [s].
    pub step_s: f64,
    /// Zhai's `φ` of this step's velocity update (0 on the first step).
    pub phi: f64,
    /// Positions at the step's start.
    pub x_old: &'a [f64],
    /// Velocities at the step's start.
    pub v_old: &'a [f64],
    /// Accelerations at the step's start, `M⁻¹ F(x_old, v_old)`.
    pub a_old: &'a [f64],
    /// Positions at the step's end: the explicit DOFs' already set.
    pub x: &'a mut [f64],
    /// Velocities at the step's end: the explicit DOFs' already set.
    pub v: &'a mut [f64],
}

/// Zhai's method: the step, the inverse masses and scratch; the state it
/// advances is the caller's ([`State`]).
#[derive(Debug, Clone)]
pub struct Zhai {
    step_s: f64,
    psi: f64,
    phi: f64,
    inverse_mass: Vec<f64>,
    force: Vec<f64>,
    /// The step's new acceleration before it goes into the state.
    acceleration: Vec<f64>,
    /// The state at the last step's start (the implicit advance's old
    /// state, [`Self::previous_state`]).
    x_old: Vec<f64>,
    v_old: Vec<f64>,
}

/// `ω Δt` at which Zhai's method with `ψ = φ = ½` becomes unstable for an
/// undamped oscillator (the spectral radius of its amplification matrix
/// exceeds 1 beyond it; see the test that finds it).
pub const ZHAI_STABILITY_OMEGA_DT: f64 = 2.0;

/// Largest stable time step for a system whose highest natural angular
/// frequency is `omega_max_rad_s`.
pub fn stable_step_limit_s(omega_max_rad_s: f64) -> f64 {
    ZHAI_STABILITY_OMEGA_DT / omega_max_rad_s
}

/// `λ Δt` at which the velocity update of Zhai's method with `φ = ½` (the
/// second-order Adams–Bashforth formula) becomes unstable for a pure decay
/// `v̇ = −λ v`: its amplification `z² − (1 − 3x/2) z − x/2 = 0`, `x = λΔt`,
/// has the root `z = −1` at `x = 1`.
pub const ZHAI_STABILITY_DECAY_DT: f64 = 1.0;

/// Largest stable time step for a DOF whose velocity decays at up to
/// `rate_1_per_s` through damping alone.
pub fn stable_damped_step_limit_s(rate_1_per_s: f64) -> f64 {
    ZHAI_STABILITY_DECAY_DT / rate_1_per_s
}

impl Zhai {
    /// An integrator with step `step_s` for a system with the given masses.
    pub fn new(step_s: f64, mass_diagonal: &[f64]) -> Self {
        let n = mass_diagonal.len();
        Self {
            step_s,
            psi: 0.5,
            phi: 0.5,
            inverse_mass: mass_diagonal.iter().map(|m| 1.0 / m).collect(),
            force: vec![0.0; n],
            acceleration: vec![0.0; n],
            x_old: Vec::new(),
            v_old: Vec::new(),
        }
    }

    /// The time step [s].
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// The positions and velocities at the last step's start (after the
    /// system's [`Dynamics::reindex`]), the state [`Self::step`] advanced
    /// from: what a sample of that instant records, without a copy. Empty
    /// before the first step.
    pub fn previous_state(&self) -> (&[f64], &[f64]) {
        (&self.x_old, &self.v_old)
    }

    /// Advances `state` from `t_s` to `t_s + Δt`; on a failed force
    /// evaluation returns its error and leaves `state` as it was.
    pub fn step<D: Dynamics>(
        &mut self,
        system: &mut D,
        t_s: f64,
        state: &mut State,
    ) -> Result<(), D::Error> {
        system.forces(t_s, &state.x, &state.v, &mut self.force)?;
        for ((a, f), im) in self
            .acceleration
            .iter_mut()
            .zip(&self.force)
            .zip(&self.inverse_mass)
        {
            *a = f * im;
        }
        let (psi, phi) = if state.steps_taken == 0 {
            (0.0, 0.0)
        } else {
            (self.psi, self.phi)
        };
        let h = self.step_s;
        let State {
            x, v, a: a_prev, ..
        } = state;
        let n = x.len();
        assert!(v.len() == n && a_prev.len() == n && self.acceleration.len() == n);
        // The new state goes into the scratch, which then becomes the
        // state: the old one stays for the implicit advance and for
        // [`Self::previous_state`], uncopied.
        self.x_old.resize(n, 0.0);
        self.v_old.resize(n, 0.0);
        zhai_update(
            Update {
                x_new: &mut self.x_old,
                v_new: &mut self.v_old,
                x,
                v,
                a: &self.acceleration,
                a_prev,
            },
            h,
            psi,
            phi,
        );
        std::mem::swap(x, &mut self.x_old);
        std::mem::swap(v, &mut self.v_old);
        std::mem::swap(&mut self.acceleration, a_prev);
        if system.has_implicit_dofs() {
            system.advance_implicit(ImplicitStep {
                step_s: h,
                phi,
                x_old: &self.x_old,
                v_old: &self.v_old,
                a_old: a_prev,
                x,
                v,
            });
        }
        state.steps_taken += 1;
        Ok(())
    }
}

/// The arrays of one [`zhai_update`]: the old state and accelerations
/// in, the new state out.
struct Update<'a> {
    x_new: &'a mut [f64],
    v_new: &'a mut [f64],
    x: &'a [f64],
    v: &'a [f64],
    a: &'a [f64],
    a_prev: &'a [f64],
}

/// Zhai's formulas (module docs) for every DOF, with AVX where the CPU has
/// it (checked at run time): the same operations in the same order for
/// each DOF either way (Rust fuses no multiply and add), so the same bits.
fn zhai_update(u: Update<'_>, h: f64, psi: f64, phi: f64) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX (checked just now).
        unsafe { zhai_update_avx(u, h, psi, phi) };
        return;
    }
    zhai_update_lanes(u, h, psi, phi);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn zhai_update_avx(u: Update<'_>, h: f64, psi: f64, phi: f64) {
    zhai_update_lanes(u, h, psi, phi);
}

/// The loop of [`zhai_update`]: its slices' lengths checked once, so that
/// it compiles to vector lanes (the arrays are distinct).
#[inline(always)]
fn zhai_update_lanes(u: Update<'_>, h: f64, psi: f64, phi: f64) {
    let h2 = h * h;
    let n = u.x_new.len();
    assert!(
        u.v_new.len() == n
            && u.x.len() == n
            && u.v.len() == n
            && u.a.len() == n
            && u.a_prev.len() == n
    );
    for i in 0..n {
        let (x, v, a, a_prev) = (u.x[i], u.v[i], u.a[i], u.a_prev[i]);
        u.x_new[i] = x + (v * h + (0.5 + psi) * a * h2 - psi * a_prev * h2);
        u.v_new[i] = v + ((1.0 + phi) * a * h - phi * a_prev * h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Oscillator {
        mass: Vec<f64>,
        k: f64,
        c: f64,
    }

    impl Dynamics for Oscillator {
        type Error = std::convert::Infallible;
        fn dof_count(&self) -> usize {
            1
        }
        fn mass_diagonal(&self) -> &[f64] {
            &self.mass
        }
        fn forces(
            &mut self,
            _t: f64,
            x: &[f64],
            v: &[f64],
            f: &mut [f64],
        ) -> Result<(), Self::Error> {
            f[0] = -self.k * x[0] - self.c * v[0];
            Ok(())
        }
    }

    fn run(h: f64, t_end: f64, c: f64) -> f64 {
        let mut sys = Oscillator {
            mass: vec![2.0],
            k: 2.0 * (2.0 * std::f64::consts::PI * 10.0f64).powi(2),
            c,
        };
        let mut z = Zhai::new(h, &sys.mass.clone());
        let mut state = State::new(vec![1e-3], vec![0.0]);
        let n = (t_end / h).round() as usize;
        for k in 0..n {
            z.step(&mut sys, k as f64 * h, &mut state).unwrap();
        }
        state.x[0]
    }

    #[test]
    fn damped_oscillator_converges_at_second_order() {
        // m ẍ + c ẋ + k x = 0, x(0) = 1 mm: x(t) = e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t) x0.
        let (m, c) = (2.0, 10.0);
        let w = 2.0 * std::f64::consts::PI * 10.0;
        let zeta = c / (2.0 * m * w);
        let wd = w * (1.0 - zeta * zeta).sqrt();
        let t = 0.37;
        let exact =
            1e-3 * (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
        let e1 = (run(1e-4, t, c) - exact).abs();
        let e2 = (run(5e-5, t, c) - exact).abs();
        assert!(e1 < 1e-3 * 1e-3, "{e1}");
        // Halving the step divides the error by about 4.
        let order = (e1 / e2).log2();
        assert!(order > 1.8 && order < 2.2, "order {order}");
    }

    #[test]
    fn stability_limit_is_omega_dt_one() {
        // Spectral radius of the amplification matrix of an undamped
        // oscillator, state (X_n, V_n, A_{n−1}), at ω Δt just below and
        // above the documented limit.
        let radius = |wh: f64| {
            let (psi, phi) = (0.5, 0.5);
            // A_n = −ω² X_n; with h = 1, ω² = wh².
            let w2 = wh * wh;
            let m = nalgebra::Matrix3::new(
                1.0 - (0.5 + psi) * w2,
                1.0,
                -psi,
                -(1.0 + phi) * w2,
                1.0,
                -phi,
                -w2,
                0.0,
                0.0,
            );
            m.complex_eigenvalues()
                .iter()
                .map(|e| e.norm())
                .fold(0.0, f64::max)
        };
        assert!(radius(0.99 * ZHAI_STABILITY_OMEGA_DT) <= 1.0 + 1e-9);
        assert!(radius(1.02 * ZHAI_STABILITY_OMEGA_DT) > 1.0 + 1e-6);
    }

    /// The implicit partition's plumbing: a slow oscillator (explicit) and
    /// a stiff one (implicit, the trapezoidal rule from the step's old
    /// state and acceleration) at ω Δt = 20 for the stiff one, ten times
    /// Zhai's limit. The stiff one keeps its amplitude (the trapezoidal rule
    /// conserves an undamped oscillator's energy), the slow one follows its
    /// exact solution.
    #[test]
    fn implicit_dofs_are_advanced_by_the_system() {
        struct Pair {
            mass: Vec<f64>,
            k: [f64; 2],
        }
        impl Dynamics for Pair {
            type Error = std::convert::Infallible;
            fn dof_count(&self) -> usize {
                2
            }
            fn mass_diagonal(&self) -> &[f64] {
                &self.mass
            }
            fn forces(
                &mut self,
                _t: f64,
                x: &[f64],
                _v: &[f64],
                f: &mut [f64],
            ) -> Result<(), Self::Error> {
                f[0] = -self.k[0] * x[0];
                f[1] = -self.k[1] * x[1];
                Ok(())
            }
            fn is_implicit(&self, dof: usize) -> bool {
                dof == 1
            }
            fn has_implicit_dofs(&self) -> bool {
                true
            }
            fn advance_implicit(&mut self, step: ImplicitStep<'_>) {
                let (h, m, k) = (step.step_s, self.mass[1], self.k[1]);
                let (x, v, a) = (step.x_old[1], step.v_old[1], step.a_old[1]);
                // m a* = −k (x + h v + h²/4 (a + a*)).
                let a_new = -k * (x + h * v + 0.25 * h * h * a) / (m + 0.25 * h * h * k);
                step.x[1] = x + h * v + 0.25 * h * h * (a + a_new);
                step.v[1] = v + 0.5 * h * (a + a_new);
            }
        }
        let h = 1e-3;
        let (w_slow, w_stiff) = (2.0 * std::f64::consts::PI, 20.0 / h);
        let mut sys = Pair {
            mass: vec![1.0, 2.0],
            k: [w_slow * w_slow, 2.0 * w_stiff * w_stiff],
        };
        let mut z = Zhai::new(h, &sys.mass.clone());
        let mut state = State::new(vec![1.0, 1.0], vec![0.0, 0.0]);
        let mut stiff_peak = 0.0f64;
        let steps = 1000;
        for n in 0..steps {
            z.step(&mut sys, n as f64 * h, &mut state).unwrap();
            stiff_peak = stiff_peak.max(state.x[1].abs());
        }
        assert!(stiff_peak <= 1.0 + 1e-9, "stiff amplitude {stiff_peak}");
        let (x, v) = (&state.x, &state.v);
        let energy = 0.5 * sys.mass[1] * v[1] * v[1] + 0.5 * sys.k[1] * x[1] * x[1];
        assert!((energy - 0.5 * sys.k[1]).abs() < 1e-9 * sys.k[1]);
        let exact = (w_slow * steps as f64 * h).cos();
        assert!((x[0] - exact).abs() < 1e-4, "{} vs {exact}", x[0]);
    }

    /// A pure decay `v̇ = −λ v` stepped by the integrator itself stays
    /// bounded just below the documented `λ Δt` and grows just above it.
    #[test]
    fn damped_stability_limit_is_lambda_dt_one() {
        struct Decay {
            mass: Vec<f64>,
            rate: f64,
        }
        impl Dynamics for Decay {
            type Error = std::convert::Infallible;
            fn dof_count(&self) -> usize {
                1
            }
            fn mass_diagonal(&self) -> &[f64] {
                &self.mass
            }
            fn forces(
                &mut self,
                _t: f64,
                _x: &[f64],
                v: &[f64],
                f: &mut [f64],
            ) -> Result<(), Self::Error> {
                f[0] = -self.mass[0] * self.rate * v[0];
                Ok(())
            }
        }
        let final_speed = |rate_dt: f64| {
            let h = 1e-3;
            let mut sys = Decay {
                mass: vec![3.0],
                rate: rate_dt / h,
            };
            let mut z = Zhai::new(h, &sys.mass.clone());
            let mut state = State::new(vec![0.0], vec![1.0]);
            for k in 0..2000 {
                z.step(&mut sys, k as f64 * h, &mut state).unwrap();
            }
            state.v[0].abs()
        };
        assert!(final_speed(0.98 * ZHAI_STABILITY_DECAY_DT) < 1.0);
        assert!(final_speed(1.02 * ZHAI_STABILITY_DECAY_DT) > 1.0);
        assert_eq!(stable_damped_step_limit_s(2000.0), 5e-4);
    }

    /// A failed force evaluation ends the step with its error and leaves
    /// the state as it was; the next step is still the first.
    #[test]
    fn a_failed_force_evaluation_leaves_the_state() {
        struct Failing;
        impl Dynamics for Failing {
            type Error = &'static str;
            fn dof_count(&self) -> usize {
                1
            }
            fn mass_diagonal(&self) -> &[f64] {
                &[1.0]
            }
            fn forces(
                &mut self,
                t: f64,
                _x: &[f64],
                _v: &[f64],
                f: &mut [f64],
            ) -> Result<(), Self::Error> {
                f[0] = 1.0;
                if t > 0.0 {
                    Err("no contact")
                } else {
                    Ok(())
                }
            }
        }
        let mut z = Zhai::new(1e-3, &[1.0]);
        let mut state = State::new(vec![0.0], vec![0.0]);
        z.step(&mut Failing, 0.0, &mut state).unwrap();
        let after_one = state.clone();
        assert_eq!((after_one.a[0], after_one.steps_taken), (1.0, 1));
        assert_eq!(z.step(&mut Failing, 1e-3, &mut state), Err("no contact"));
        assert_eq!(state, after_one);
    }
}
