//! The time-step loop: static equilibrium, then fixed steps of Zhai's
//! method, samples handed to an observer at the recording rate.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::solver::integrator::{Dynamics, State, Zhai};

use super::build::RunSetup;
use super::equilibrium::{self, EquilibriumError};
use super::vehicle_on_track::VehicleOnTrack;

/// A sample of the running simulation, handed to an [`Observer`].
pub struct Sample<'a> {
    /// Simulated time [s].
    pub t_s: f64,
    /// Carbody position along the route [m].
    pub s_m: f64,
    /// The system, with the wheel and track forces of this instant.
    pub system: &'a VehicleOnTrack,
    /// Displacements.
    pub x: &'a [f64],
    /// Velocities.
    pub v: &'a [f64],
    /// Accelerations.
    pub a: &'a [f64],
}

/// Receives the samples of a run (the recorder, summaries, tests).
pub trait Observer {
    /// Called at t = 0 and then at the recording rate.
    fn sample(&mut self, sample: &Sample<'_>) -> Result<(), String>;
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStats {
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached [s].
    pub simulated_time_s: f64,
    /// Samples handed to the observer.
    pub samples: u64,
    /// Newton iterations of the static solve.
    pub equilibrium_iterations: usize,
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The static equilibrium was not found.
    #[error(transparent)]
    Equilibrium(#[from] EquilibriumError),
    /// A state became NaN or infinite.
    #[error("the state became non-finite: {dof} at t = {t_s:.6} s, s = {s_m:.3} m")]
    NonFinite {
        /// The DOF (body and coordinate).
        dof: String,
        /// Simulated time.
        t_s: f64,
        /// Carbody position.
        s_m: f64,
    },
    /// A contact could not be evaluated.
    #[error("wheel–rail contact failed at t = {t_s:.6} s, s = {s_m:.3} m: {message}")]
    Contact {
        /// The reason.
        message: String,
        /// Simulated time.
        t_s: f64,
        /// Carbody position.
        s_m: f64,
    },
    /// The observer failed (e.g. the recording could not be written).
    #[error("{0}")]
    Observer(String),
    /// The time step exceeds the explicit scheme's stability limit.
    #[error("run.time_step_s = {time_step_s}: too large for stability: {dof} vibrates at up to {omega_rad_s:.0} rad/s, so the step must be below {limit_s:.3e} s")]
    TimeStepTooLarge {
        /// The step given.
        time_step_s: f64,
        /// The stiffest DOF.
        dof: String,
        /// Its frequency bound.
        omega_rad_s: f64,
        /// The largest stable step.
        limit_s: f64,
    },
    /// The time step exceeds the explicit velocity update's limit for a
    /// strongly damped rate unknown.
    #[error("run.time_step_s = {time_step_s}: too large for stability: {dof} decays at up to {rate_1_per_s:.0} 1/s (its creep damping), so the step must be below {limit_s:.3e} s")]
    TimeStepTooLargeForDamping {
        /// The step given.
        time_step_s: f64,
        /// The most strongly damped DOF.
        dof: String,
        /// Its decay-rate bound [1/s].
        rate_1_per_s: f64,
        /// The largest stable step.
        limit_s: f64,
    },
    /// A wheel stayed without contact longer than the scenario allows.
    #[error("{wheel} lost contact with the rail for more than run.limits.max_contact_loss_s = {limit_s} s, from t = {since_s:.6} s to t = {t_s:.6} s, s = {s_m:.3} m")]
    ContactLost {
        /// The wheel, e.g. `wheelset_1.left`.
        wheel: String,
        /// When its contact was lost.
        since_s: f64,
        /// Simulated time.
        t_s: f64,
        /// Carbody position.
        s_m: f64,
        /// The limit.
        limit_s: f64,
    },
    /// A contact point penetrated deeper than physically possible.
    #[error("{wheel} penetrates the rail by {penetration_m:.3e} m at t = {t_s:.6} s, s = {s_m:.3} m, beyond run.limits.max_penetration_m = {limit_m} m")]
    Penetration {
        /// The wheel, e.g. `wheelset_1.left`.
        wheel: String,
        /// The penetration.
        penetration_m: f64,
        /// Simulated time.
        t_s: f64,
        /// Carbody position.
        s_m: f64,
        /// The limit.
        limit_m: f64,
    },
    /// Stopped from outside (a signal).
    #[error("interrupted at t = {t_s:.6} s")]
    Interrupted {
        /// Simulated time.
        t_s: f64,
    },
}

/// The starting state of a run: the static equilibrium, with the time step
/// checked against the stability limit there.
#[derive(Debug, Clone)]
pub struct Start {
    /// The equilibrium.
    pub equilibrium: equilibrium::Equilibrium,
}

/// Solves the static equilibrium and checks the time step, before anything
/// is written.
pub fn prepare(setup: &mut RunSetup) -> Result<Start, RunError> {
    let system = &mut setup.system;
    let dt = setup.run.time_step_s.get();
    let scale = system.vehicle.static_wheel_load_n();
    let mut eq = system.equilibrium(1e-6 * scale)?;
    // On irregular rails the wheelsets start following them.
    system.follow_irregular_rails(&mut eq.v);
    let (omega, stiffest) = eq.omega_max_bound_rad_s;
    let (mut omega, mut dof) = (omega, system.dof_name(stiffest));
    // A track whose DOFs change on the way (the travelling window) bounds
    // every stretch the run will reach, not only the first.
    let (from_m, to_m) = (
        system.position_s_m(0.0),
        system.position_s_m(setup.run.duration_s.get()),
    );
    let offset = system.track_offset();
    let track_rows = &eq.omega_squared_row_sums[offset..offset + system.track.dof_count()];
    if let Some((later, later_dof)) = system.track.omega_bound_over_run(from_m, to_m, track_rows) {
        if later > omega {
            (omega, dof) = (later, later_dof);
        }
    }
    let limit = crate::solver::integrator::stable_step_limit_s(omega);
    if dt >= limit {
        return Err(RunError::TimeStepTooLarge {
            time_step_s: dt,
            dof,
            omega_rad_s: omega,
            limit_s: limit,
        });
    }
    let (rate, damped) = eq.rate_decay_bound_1_per_s;
    let limit = crate::solver::integrator::stable_damped_step_limit_s(rate);
    if dt >= limit {
        return Err(RunError::TimeStepTooLargeForDamping {
            time_step_s: dt,
            dof: system.dof_name(damped),
            rate_1_per_s: rate,
            limit_s: limit,
        });
    }
    Ok(Start { equilibrium: eq })
}

/// Runs the simulation from `start` (see [`prepare`]), sampling every
/// `1 / recording_rate` s. `progress` receives the fraction done; `stop`
/// ends the run early with [`RunError::Interrupted`].
pub fn run_from(
    setup: &mut RunSetup,
    start: Start,
    observer: &mut dyn Observer,
    progress: &mut dyn FnMut(f64),
    stop: &AtomicBool,
) -> Result<RunStats, RunError> {
    let system = &mut setup.system;
    let dt = setup.run.time_step_s.get();
    let duration = setup.run.duration_s.get();
    let steps = (duration / dt).round() as u64;
    let stride = (1.0 / (dt * setup.run.recording_rate_hz.get()))
        .round()
        .max(1.0) as u64;
    let eq = start.equilibrium;
    let iterations = eq.iterations;
    let mut state = State::new(eq.x, eq.v);
    let n = system.dof_count();
    let mut integrator = Zhai::new(dt, system.mass_diagonal());
    let mut samples = 0;
    let limits = setup.run.limits.clone();
    // Since when each wheel has had no contact, `[wheelset][left, right]`.
    let mut lost_since: Vec<[Option<f64>; 2]> = vec![[None; 2]; system.vehicle.wheelsets().len()];
    for k in 0..=steps {
        let t = k as f64 * dt;
        if stop.load(Ordering::Relaxed) {
            return Err(RunError::Interrupted { t_s: t });
        }
        system.reindex(t, &mut state);
        let sampling = k % stride == 0;
        let s_m = system.position_s_m(t);
        if k < steps || sampling {
            // The step evaluates the forces and accelerations at t.
            integrator
                .step(system, t, &mut state)
                .map_err(|e| RunError::Contact {
                    message: e.to_string(),
                    t_s: t,
                    s_m,
                })?;
        }
        check_limits(system, &limits, &mut lost_since, t, s_m)?;
        if sampling {
            // The state at t, which the step (always taken at a sample)
            // advanced from.
            let (x_sample, v_sample) = integrator.previous_state();
            if let Some(d) = first_non_finite([x_sample, v_sample, &state.a]) {
                return Err(RunError::NonFinite {
                    dof: system.dof_name(d % n),
                    t_s: t,
                    s_m,
                });
            }
            observer
                .sample(&Sample {
                    t_s: t,
                    s_m,
                    system,
                    x: x_sample,
                    v: v_sample,
                    a: &state.a,
                })
                .map_err(RunError::Observer)?;
            samples += 1;
            progress(k as f64 / steps.max(1) as f64);
        }
    }
    Ok(RunStats {
        steps,
        simulated_time_s: steps as f64 * dt,
        samples,
        equilibrium_iterations: iterations,
    })
}

/// The place of the first value of `parts`, one after the other, that is
/// NaN or infinite. Each part is first checked whole in one pass that
/// vectorizes (a sample's three state vectors are all finite but at the
/// end of a failed run).
fn first_non_finite(parts: [&[f64]; 3]) -> Option<usize> {
    let all_finite = |p: &[f64]| p.iter().fold(true, |ok, q| ok & q.is_finite());
    if parts.iter().all(|p| all_finite(p)) {
        return None;
    }
    parts
        .iter()
        .flat_map(|p| p.iter())
        .position(|q| !q.is_finite())
}

/// Stops the run when a wheel has been without contact too long or a contact
/// penetrates beyond physical bounds (`run.limits`).
fn check_limits(
    system: &VehicleOnTrack,
    limits: &crate::scenario::RunLimits,
    lost_since: &mut [[Option<f64>; 2]],
    t_s: f64,
    s_m: f64,
) -> Result<(), RunError> {
    const SIDES: [&str; 2] = ["left", "right"];
    for (i, pair) in system.wheels.iter().enumerate() {
        for (k, w) in pair.iter().enumerate() {
            let wheel = || format!("wheelset_{}.{}", i + 1, SIDES[k]);
            if w.count == 0 {
                let since = *lost_since[i][k].get_or_insert(t_s);
                if t_s - since > limits.max_contact_loss_s.get() {
                    return Err(RunError::ContactLost {
                        wheel: wheel(),
                        since_s: since,
                        t_s,
                        s_m,
                        limit_s: limits.max_contact_loss_s.get(),
                    });
                }
            } else {
                lost_since[i][k] = None;
            }
            let deepest = w.points[..w.count]
                .iter()
                .map(|p| p.penetration_m)
                .fold(0.0, f64::max);
            if deepest > limits.max_penetration_m.get() {
                return Err(RunError::Penetration {
                    wheel: wheel(),
                    penetration_m: deepest,
                    t_s,
                    s_m,
                    limit_m: limits.max_penetration_m.get(),
                });
            }
        }
    }
    Ok(())
}

/// [`prepare`] then [`run_from`].
pub fn run(
    setup: &mut RunSetup,
    observer: &mut dyn Observer,
    progress: &mut dyn FnMut(f64),
    stop: &AtomicBool,
) -> Result<RunStats, RunError> {
    let start = prepare(setup)?;
    run_from(setup, start, observer, progress, stop)
}
