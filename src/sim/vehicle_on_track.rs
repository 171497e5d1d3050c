//! The vehicle on a track model: the one system the time loop, the static
//! solve and the recorder see, whatever the track ([`TrackModel`]).
//!
//! State: the vehicle's DOFs, then the track's. Each wheel's contact is
//! evaluated against the rail's motion under it as the track reports it;
//! the force on the wheel enters the vehicle, the force on the rail goes
//! back to the track as a [`RailLoad`].

use std::sync::Arc;

use crate::contact::geometry::Side;
use crate::solver::integrator::{Dynamics, ImplicitStep, State};
use crate::sparse::TripletBuilder;
use crate::track::alignment::Alignment;
use crate::track::irregularity::RailIrregularity;
use crate::vehicle::{slot, Vehicle};

use super::equilibrium::{self, Equilibrium, EquilibriumError, JacobianPattern};
use super::track_model::{ImplicitContext, RailLoad, TrackModel};
use crate::contact::wheel_rail::{ContactError, ContactMemory, WheelForces, WheelRailModel};

/// How far [`VehicleOnTrack::initial_guess`] puts the wheels into the
/// nominal gap, and [`VehicleOnTrack::seated_guess`] each wheel into its
/// own rail's gap [m].
const SEATED_APPROACH_M: f64 = 1e-4;
/// Newton iterations of the seating of one wheelset (the gaps are near
/// linear in its height and roll: two or three suffice).
const SEATING_ITERATIONS: usize = 8;
/// Finite-difference probe of the seating's Jacobian [m or rad].
const SEATING_PROBE: f64 = 1e-6;
/// Newton iterations the static solve allows from one starting point.
const MAX_ITERATIONS: usize = 200;
/// Iterations allowed from the first guess before the seated one is tried.
/// Of the shipped coupled turnout's starts every 0.5 m from 15 to 105 m,
/// the first guess converges from all but six in at most 30 iterations,
/// from 57.0 m in 147 and from 75.0 m in 63 (the seated guess there in 8
/// and 34; docs/model.md, "The static solve's attempts"): a first attempt
/// still short of its balance after 40 is crawling or lost, and the seated
/// one is tried before the first goes on.
const FIRST_ATTEMPT_ITERATIONS: usize = 40;

/// Why a force evaluation failed: the first wheel that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WheelError {
    /// A wheel beyond the ends of the track model.
    #[error("wheelset_{} at s = {s_m:.3} m is off the track model", wheelset + 1)]
    OffTrack {
        /// The wheelset (0-based).
        wheelset: usize,
        /// Its position along the track [m].
        s_m: f64,
    },
    /// The contact could not be evaluated.
    #[error(transparent)]
    Contact(#[from] ContactError),
}

/// The vehicle running on a track model.
#[derive(Debug, Clone)]
pub struct VehicleOnTrack {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The track's alignment.
    pub alignment: Alignment,
    /// Wheel–rail contact.
    pub contact: WheelRailModel,
    /// Running speed [m/s].
    pub speed_m_s: f64,
    /// Position of the carbody centre at t = 0 [m].
    pub start_s_m: f64,
    /// The rails' geometry irregularities (none: ideal rails): the rail
    /// heads the wheels meet are shifted by them, the track's DOFs stay.
    pub irregularity: Option<Arc<RailIrregularity>>,
    /// The track.
    pub track: Box<dyn TrackModel>,
    /// Wheel forces of the last evaluation, `[wheelset][left, right]`.
    pub wheels: Vec<[WheelForces; 2]>,
    contact_memory: ContactMemory,
    /// Vehicle then track masses.
    mass: Vec<f64>,
    /// Each wheelset's spin DOF.
    spin_dofs: Vec<Option<usize>>,
    /// The loads of the wheels on the rails, scratch of [`Dynamics::forces`].
    loads: Vec<RailLoad>,
}

impl VehicleOnTrack {
    /// The vehicle on `track`.
    pub fn new(
        vehicle: Vehicle,
        alignment: Alignment,
        track: Box<dyn TrackModel>,
        contact: WheelRailModel,
        speed_m_s: f64,
        start_s_m: f64,
    ) -> Self {
        let wheelsets = vehicle.wheelsets().len();
        let mut mass = vehicle.mass_diagonal().to_vec();
        mass.extend_from_slice(track.mass_diagonal());
        let spin_dofs = vehicle
            .wheelsets()
            .iter()
            .map(|&w| vehicle.dof(w, slot::PITCH))
            .collect();
        Self {
            contact_memory: ContactMemory::new(&contact, wheelsets),
            vehicle,
            alignment,
            contact,
            speed_m_s,
            start_s_m,
            irregularity: None,
            track,
            wheels: vec![[WheelForces::default(); 2]; wheelsets],
            mass,
            spin_dofs,
            loads: Vec::with_capacity(2 * wheelsets),
        }
    }

    /// The track as the model it is, when it is a `T`.
    pub fn track_as<T: 'static>(&self) -> Option<&T> {
        self.track.as_any().downcast_ref()
    }

    /// The same, mutable.
    pub fn track_as_mut<T: 'static>(&mut self) -> Option<&mut T> {
        self.track.as_any_mut().downcast_mut()
    }

    /// The track's first DOF in the system's numbering.
    pub fn track_offset(&self) -> usize {
        self.vehicle.dof_count()
    }

    /// Carbody position along the track at time `t_s` [m].
    pub fn position_s_m(&self, t_s: f64) -> f64 {
        self.start_s_m + self.speed_m_s * t_s
    }

    /// Position of wheelset `i` (0-based) along the track with the carbody at `s_m`.
    pub fn wheelset_s_m(&self, i: usize, s_m: f64) -> f64 {
        s_m + self.vehicle.bodies()[self.vehicle.wheelsets()[i]].x_offset_m
    }

    fn wheelset_positions_m(&self, s_m: f64) -> Vec<f64> {
        (0..self.vehicle.wheelsets().len())
            .map(|i| self.wheelset_s_m(i, s_m))
            .collect()
    }

    /// The wheelsets' spin DOFs, whose steady rate the static solve finds.
    pub fn rate_unknowns(&self) -> Vec<usize> {
        self.vehicle.spin_dofs()
    }

    /// The name of DOF `d`, e.g. `wheelset_2.y` or `sleeper_57.rail_left_z`.
    pub fn dof_name(&self, d: usize) -> String {
        let nv = self.vehicle.dof_count();
        if d < nv {
            vehicle_dof_name(&self.vehicle, d)
        } else {
            self.track.dof_name(d - nv)
        }
    }

    /// A starting point for the static solve: the track's own guess under
    /// the static wheel loads, each wheelset lowered onto the lower of its
    /// rails by the profiles' nominal gap plus a small approach (so that
    /// every contact starts closed), and onto irregular rails.
    pub fn initial_guess(&self) -> Vec<f64> {
        let nv = self.vehicle.dof_count();
        let s0 = self.position_s_m(0.0);
        let at = self.wheelset_positions_m(s0);
        let track_x = self
            .track
            .initial_guess(&at, self.vehicle.static_wheel_load_n());
        let at_rest = vec![0.0; track_x.len()];
        let mut x = vec![0.0; nv];
        x.extend_from_slice(&track_x);
        let gap = self.contact.nominal_gap_m();
        for (i, &w) in self.vehicle.wheelsets().iter().enumerate() {
            let rail_z = [Side::Left, Side::Right]
                .into_iter()
                .filter_map(|side| self.track.rail_motion(i, side, at[i], &track_x, &at_rest))
                .map(|r| r.z_m)
                .fold(0.0, f64::min);
            if let Some(d) = self.vehicle.dof(w, slot::Z) {
                x[d] = rail_z - gap - SEATED_APPROACH_M;
            }
        }
        onto_irregular_rails(&self.vehicle, self.irregularity.as_deref(), s0, &mut x);
        x
    }

    /// A second starting point for the static solve, where
    /// [`Self::initial_guess`]'s fails: each wheelset lowered and rolled so
    /// that both its wheels start [`SEATED_APPROACH_M`] into their own rails'
    /// gaps at their stations ([`WheelRailModel::vertical_gap_estimate_m`]).
    /// The first guess lowers every wheelset by the nominal gap of the
    /// track's first cross section (inclined rails on the shipped turnout's
    /// approach); through a turnout the heads at a wheel's station (upright
    /// rails, a stock and a switch rail) leave gaps up to 0.5 mm off it,
    /// left and right apart, so that one wheel of a wheelset can start
    /// clear of its rail and the other 0.46 mm into it (docs/model.md,
    /// "The static equilibrium's second starting point").
    pub fn seated_guess(&self) -> Vec<f64> {
        let mut x = self.initial_guess();
        let nv = self.vehicle.dof_count();
        let s0 = self.position_s_m(0.0);
        let v = vec![0.0; x.len()];
        for (i, &w) in self.vehicle.wheelsets().iter().enumerate() {
            let (Some(dz), Some(droll)) = (
                self.vehicle.dof(w, slot::Z),
                self.vehicle.dof(w, slot::ROLL),
            ) else {
                continue;
            };
            let s_w = self.wheelset_s_m(i, s0);
            // Each wheel's gap at the wheelset's (z, roll).
            let gaps = |x: &[f64]| -> Option<[f64; 2]> {
                let motion = self.vehicle.wheelset_motion(w, x, &v);
                let mut out = [0.0; 2];
                for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
                    let mut rail = self.track.rail_motion(i, side, s_w, &x[nv..], &v[nv..])?;
                    if let Some(irr) = self.irregularity.as_ref() {
                        rail.shift_by(&irr.at(s_w), k, self.speed_m_s);
                    }
                    out[k] = self
                        .contact
                        .vertical_gap_estimate_m(side, s_w, &motion, &rail)?;
                }
                Some(out)
            };
            // Newton on (z, roll) for both gaps at −SEATED_APPROACH_M, with a
            // finite-difference Jacobian: the gaps are near linear in both.
            let mut seated = x.clone();
            for _ in 0..SEATING_ITERATIONS {
                let Some(g) = gaps(&seated) else { break };
                let r = g.map(|gk| gk + SEATED_APPROACH_M);
                if r.iter().all(|rk| rk.abs() < 1e-7) {
                    break;
                }
                let mut jac = [[0.0; 2]; 2];
                let mut ok = true;
                for (c, d) in [dz, droll].into_iter().enumerate() {
                    seated[d] += SEATING_PROBE;
                    match gaps(&seated) {
                        Some(gp) => (0..2).for_each(|k| jac[k][c] = (gp[k] - g[k]) / SEATING_PROBE),
                        None => ok = false,
                    }
                    seated[d] -= SEATING_PROBE;
                }
                let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
                if !ok || det.abs() < 1e-6 {
                    break;
                }
                seated[dz] -= (jac[1][1] * r[0] - jac[0][1] * r[1]) / det;
                seated[droll] -= (jac[0][0] * r[1] - jac[1][0] * r[0]) / det;
            }
            x[dz] = seated[dz];
            x[droll] = seated[droll];
        }
        x
    }

    /// The static equilibrium at t = 0, forces converged to `tolerance` [N].
    /// Solved from [`Self::initial_guess`]; where Newton's method has not
    /// converged from there within [`FIRST_ATTEMPT_ITERATIONS`], from
    /// [`Self::seated_guess`], and where that fails too, from the first
    /// guess once more with every iteration allowed. If all fail, the error
    /// is the attempt that came closer (the smaller residual), with where
    /// the wheelsets stand.
    pub fn equilibrium(&mut self, tolerance: f64) -> Result<Equilibrium, EquilibriumError> {
        let guess = self.initial_guess();
        match self.equilibrium_from(&guess, tolerance, FIRST_ATTEMPT_ITERATIONS) {
            Err(EquilibriumError::NoConvergence { .. }) => {}
            found => return found,
        }
        let seated = self.seated_guess();
        let second = match self.equilibrium_from(&seated, tolerance, MAX_ITERATIONS) {
            Err(e @ EquilibriumError::NoConvergence { .. }) => Some(e),
            Err(_) => None,
            found => return found,
        };
        let mut closer = match self.equilibrium_from(&guess, tolerance, MAX_ITERATIONS) {
            Err(first @ EquilibriumError::NoConvergence { residual_n, .. }) => match second {
                Some(second @ EquilibriumError::NoConvergence { residual_n: r, .. })
                    if r < residual_n =>
                {
                    second
                }
                _ => first,
            },
            found => return found,
        };
        if let EquilibriumError::NoConvergence { context, .. } = &mut closer {
            let at: Vec<String> = self
                .wheelset_positions_m(self.position_s_m(0.0))
                .iter()
                .map(|s| format!("{s:.2}"))
                .collect();
            *context = format!(
                ", from either starting point, with the wheelsets at s = {} m; a start with \
                 a wheelset where a crossing's wing rail hands its load to the nose may have \
                 none (docs/model.md, \"The static equilibrium's second starting point\"): \
                 move run.start_s_m",
                at.join(", ")
            );
        }
        Err(closer)
    }

    /// The static equilibrium at t = 0 solved from `guess`.
    fn equilibrium_from(
        &mut self,
        guess: &[f64],
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<Equilibrium, EquilibriumError> {
        let rates = self.rate_unknowns();
        let nv = self.vehicle.dof_count();
        let linear = self.track.linear_stiffness().map(|k| {
            // The track's stiffness in the system's numbering (zero over
            // the vehicle).
            let mut b = TripletBuilder::new(self.mass.len());
            for (row, col, value) in k.entries() {
                b.add(nv + row, nv + col, value);
            }
            b.build()
        });
        match linear {
            None => equilibrium::solve(
                self,
                0.0,
                guess,
                &rates,
                JacobianPattern::Full,
                tolerance,
                max_iterations,
            ),
            Some(linear) => {
                let at = self.wheelset_positions_m(self.position_s_m(0.0));
                let mut fd_columns: Vec<usize> = (0..nv).collect();
                fd_columns.extend(self.track.nonlinear_dofs(&at).iter().map(|d| nv + d));
                fd_columns.sort_unstable();
                fd_columns.dedup();
                let pattern = JacobianPattern::Sparse {
                    linear: &linear,
                    fd_columns: &fd_columns,
                };
                equilibrium::solve(self, 0.0, guess, &rates, pattern, tolerance, max_iterations)
            }
        }
    }

    /// Gives each wheelset of a run's starting velocities `v` the rate at
    /// which its irregular rails move under it (see [`follow_irregular_rails`]).
    pub fn follow_irregular_rails(&self, v: &mut [f64]) {
        follow_irregular_rails(
            &self.vehicle,
            self.irregularity.as_deref(),
            self.position_s_m(0.0),
            self.speed_m_s,
            v,
        );
    }

    /// The trapezoidal step of wheelset `i`'s spin perturbation: its
    /// velocity decays through the longitudinal creep forces at
    /// `λ = Σ c₁₁ r² / I` (Kalker's linear slope, an upper bound), up to
    /// 2000 1/s, which would hold Zhai's explicit velocity update to steps
    /// below `1 / λ` (see [`super::moving_mass`]).
    fn advance_spin(&self, i: usize, step: &mut ImplicitStep<'_>) {
        let h = step.step_s;
        let Some(d) = self.spin_dofs[i] else {
            return;
        };
        let damping: f64 = self.wheels[i]
            .iter()
            .flat_map(|w| w.points[..w.count].iter())
            .map(|p| p.longitudinal_creep_damping_n_s_per_m * p.rolling_radius_m.powi(2))
            .sum();
        let rate = damping / self.mass[d];
        // v' = v + h/2 (a + a*), a* = a − λ (v' − v).
        let dv = h * step.a_old[d] / (1.0 + 0.5 * h * rate);
        step.v[d] = step.v_old[d] + dv;
        step.x[d] = step.x_old[d] + h * step.v_old[d] + 0.5 * h * dv;
    }
}

impl Dynamics for VehicleOnTrack {
    fn dof_name(&self, d: usize) -> String {
        VehicleOnTrack::dof_name(self, d)
    }
    type Error = WheelError;

    fn dof_count(&self) -> usize {
        self.mass.len()
    }

    fn mass_diagonal(&self) -> &[f64] {
        &self.mass
    }

    fn forces(
        &mut self,
        t_s: f64,
        x: &[f64],
        v: &[f64],
        force: &mut [f64],
    ) -> Result<(), WheelError> {
        let nv = self.vehicle.dof_count();
        let s = self.position_s_m(t_s);
        let (x_track, v_track) = (&x[nv..], &v[nv..]);
        {
            let fv = &mut force[..nv];
            fv.iter_mut().for_each(|f| *f = 0.0);
            self.vehicle.add_suspension_forces(&x[..nv], &v[..nv], fv);
            self.vehicle
                .add_frame_forces(&self.alignment, s, self.speed_m_s, fv);
        }
        self.loads.clear();
        let mut first_error = None;
        for (i, &w) in self.vehicle.wheelsets().iter().enumerate() {
            let motion = self.vehicle.wheelset_motion(w, x, v);
            let s_w = self.wheelset_s_m(i, s);
            let curvature = self.alignment.at(s_w).curvature_1_per_m;
            for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
                let Some(mut rail) = self.track.rail_motion(i, side, s_w, x_track, v_track) else {
                    self.wheels[i][k] = WheelForces::default();
                    first_error.get_or_insert(WheelError::OffTrack {
                        wheelset: i,
                        s_m: s_w,
                    });
                    continue;
                };
                let shift = self
                    .irregularity
                    .as_ref()
                    .map(|irr| rail.shift_by(&irr.at(s_w), k, self.speed_m_s));
                // Written in place: the record is some 2 kB.
                let wf = &mut self.wheels[i][k];
                match self.contact.wheel_forces_in_run_into(
                    &mut self.contact_memory,
                    i,
                    side,
                    s_w,
                    &motion,
                    &rail,
                    self.speed_m_s,
                    curvature,
                    wf,
                ) {
                    Ok(()) => {
                        wf.rail_irregularity_m = shift.unwrap_or_default();
                        self.vehicle.add_body_load(w, &wf.on_wheelset, force);
                        self.loads.push(RailLoad {
                            wheelset: i,
                            side,
                            s_m: s_w,
                            on_rail_n: wf.on_rail_n,
                            moment_about_head_n_m: wf.on_rail_moment_n_m,
                        });
                    }
                    Err(e) => {
                        *wf = WheelForces::default();
                        first_error.get_or_insert(WheelError::Contact(e));
                    }
                }
            }
        }
        self.track
            .forces(x_track, v_track, &self.loads, &mut force[nv..]);
        first_error.map_or(Ok(()), Err)
    }

    fn negligible_motion(&self, dof: usize) -> f64 {
        let nv = self.vehicle.dof_count();
        if dof < nv {
            1e-7
        } else {
            self.track.negligible_motion(dof - nv)
        }
    }

    fn is_implicit(&self, dof: usize) -> bool {
        let nv = self.vehicle.dof_count();
        if dof < nv {
            self.track.implicit_spins() && self.spin_dofs.contains(&Some(dof))
        } else {
            self.track.is_implicit(dof - nv)
        }
    }

    /// The wheelsets and the track: the bodies on the suspension (carbody,
    /// bogies) only meet springs and dampers, whose forces change smoothly
    /// with their centimetres of sway in a curve. Held to 1 mm with the
    /// rest, that sway took the whole step down to 2 % and the static solve
    /// dozens of iterations more in the turnout's curve.
    fn step_limited(&self, dof: usize) -> bool {
        let nv = self.vehicle.dof_count();
        dof >= nv
            || self
                .vehicle
                .wheelsets()
                .iter()
                .any(|&w| (0..6).any(|s| self.vehicle.dof(w, s) == Some(dof)))
    }

    fn has_implicit_dofs(&self) -> bool {
        self.track.has_implicit_dofs()
    }

    fn advance_implicit(&mut self, mut step: ImplicitStep<'_>) {
        if !self.track.has_implicit_dofs() {
            return;
        }
        let context = ImplicitContext {
            vehicle: &self.vehicle,
            wheels: &self.wheels,
            normal: self.contact.normal,
            speed_m_s: self.speed_m_s,
            track_offset: self.vehicle.dof_count(),
        };
        self.track.advance_implicit(&context, &mut step);
        if self.track.implicit_spins() {
            for i in 0..self.vehicle.wheelsets().len() {
                self.advance_spin(i, &mut step);
            }
        }
    }

    fn reindex(&mut self, t_s: f64, state: &mut State) {
        let (s, offset) = (self.position_s_m(t_s), self.track_offset());
        self.track.reindex(s, offset, state);
    }
}

/// The name of vehicle DOF `d`, e.g. `wheelset_2.y` (`wheelset_i.spin` for
/// the spin perturbation).
pub fn vehicle_dof_name(vehicle: &Vehicle, d: usize) -> String {
    const SLOTS: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
    for (b, body) in vehicle.bodies().iter().enumerate() {
        let name = body.name;
        for (s, slot_name) in SLOTS.iter().enumerate() {
            if vehicle.dof(b, s) == Some(d) {
                let slot_name = if vehicle.is_wheelset(b) && s == slot::PITCH {
                    "spin"
                } else {
                    slot_name
                };
                return format!("{name}.{slot_name}");
            }
        }
    }
    format!("dof_{d}")
}

/// Moves each wheelset of a static solve's starting point `x` (carbody at
/// `s_m`) by the mean of its two rails' irregularities, vertically and
/// laterally, and rolls it by their cross level, so that its contacts start
/// closed on irregular rails too.
pub fn onto_irregular_rails(
    vehicle: &Vehicle,
    irregularity: Option<&RailIrregularity>,
    s_m: f64,
    x: &mut [f64],
) {
    let Some(irr) = irregularity else {
        return;
    };
    for &w in vehicle.wheelsets() {
        let o = irr.at(s_m + vehicle.bodies()[w].x_offset_m);
        let mean = |p: [f64; 2]| 0.5 * (p[0] + p[1]);
        if let Some(d) = vehicle.dof(w, slot::Z) {
            x[d] += mean(o.vertical_m);
        }
        if let Some(d) = vehicle.dof(w, slot::Y) {
            x[d] += mean(o.lateral_m);
        }
        // Rolled by the cross level over the running circles' distance
        // (positive roll lifts the left wheel, at +y).
        if let Some(d) = vehicle.dof(w, slot::ROLL) {
            x[d] += (o.vertical_m[0] - o.vertical_m[1]) / crate::track::alignment::CANT_BASE_M;
        }
    }
}

/// Gives each wheelset of a run's starting velocities `v` (carbody at
/// `s_m`, running at `speed_m_s`) the rate at which its rails' mean
/// vertical irregularity and cross level move under it, so that a run on
/// irregular rails starts without the impact of a wheel at rest on a rail
/// head that rises under it (at 80 km/h a slope of 1e-3 is 22 mm/s).
/// Laterally the wheelsets start at rest: the static solve has balanced the
/// creep force of the rails' lateral motion under them, and a lateral start
/// velocity would undo that balance (measured: an 8 kN lateral kick).
pub fn follow_irregular_rails(
    vehicle: &Vehicle,
    irregularity: Option<&RailIrregularity>,
    s_m: f64,
    speed_m_s: f64,
    v: &mut [f64],
) {
    let Some(irr) = irregularity else {
        return;
    };
    for &w in vehicle.wheelsets() {
        let o = irr.at(s_m + vehicle.bodies()[w].x_offset_m);
        let mean = |p: [f64; 2]| 0.5 * speed_m_s * (p[0] + p[1]);
        if let Some(d) = vehicle.dof(w, slot::Z) {
            v[d] = mean(o.vertical_slope);
        }
        if let Some(d) = vehicle.dof(w, slot::ROLL) {
            v[d] = speed_m_s * (o.vertical_slope[0] - o.vertical_slope[1])
                / crate::track::alignment::CANT_BASE_M;
        }
    }
}

#[cfg(test)]
mod tests;
