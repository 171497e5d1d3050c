//! The discrete flexible track as a [`TrackModel`]: the paper's coupled
//! model's track (its Section 3.1 and Figure 3), with the lateral track
//! flexibility the paper's full-track model lacks.
//!
//! DOFs: the vertical track (`[w_L, θ_L, w_R, θ_R, z, φ]` per sleeper, see
//! [`crate::track::discrete`]), then, when enabled, the lateral track
//! (`[v_L, ψ_L, v_R, ψ_R, y, φ_L, φ_R]` per sleeper, the rails' roll
//! included, see [`crate::track::lateral`]). The railpads' roll springs act
//! between each rail's roll and its sleeper's, the one coupling of the
//! lateral and the vertical track in the matrices.
//! The track is linear with constant sparse matrices; the wheel–rail
//! contacts are its only nonlinear coupling. Each wheel's contact force
//! enters the rail beam at the wheel's position through the Hermite shape
//! functions, and the rail displacement and velocity under the wheel are
//! read back with the same functions (paper eq. 2, 7–9): the wheel sees the
//! rail stiffer above a sleeper than between two, so sleeper passing appears
//! by itself.
//!
//! The rail's motion under a wheel, lateral and vertical, enters the contact
//! geometry and the creepages: the creepages are those of the wheel relative
//! to the moving rail. Through the lateral creepage the creep force is a
//! damper of some 3e5 N s/m per patch on a rail point of about 40 kg (a
//! decay rate of up to 8000 1/s), too stiff for Zhai's explicit step at
//! 1e-4 s (its velocity update needs `λ Δt < 1`; with it explicit, both rails
//! settled into a spurious limit cycle of ±1e-3 lateral creepage that pulled
//! them 10 kN inwards). So that damping is integrated implicitly (see
//! [Implicit creep damping](#implicit-creep-damping)).
//!
//! # Implicit creep damping
//!
//! An implicit–explicit split of the forces, not of the DOFs. Zhai's step
//! advances every DOF with every force; then, on the lateral rail DOFs `I`
//! of the elements under the wheels in contact (the Hermite DOFs `v, ψ` of
//! the element's two nodes and their rolls `φ`, which move the head by
//! `−h_t φ`), the part of the creep forces that the rail's
//! own lateral velocity makes, `f = −C v_I` with
//! `C = Σ c cos²δ w wᵀ` (each contact point's Kalker linear lateral creep
//! coefficient `c`, an upper bound of FASTSIM's slope, its contact angle
//! `δ` and the Hermite weights `w`), is taken out of Zhai's velocity update
//! (`h [(1 + φ) f_n − φ f_n−1] / m`, Adams–Bashforth) and put back by the
//! trapezoidal rule (`h (f_n + f_n+1) / 2m`, `f_n+1 = −C v_n+1`):
//!
//! ```text
//! (M + h/2 C) v_n+1 = M v_Zhai − h (1 + φ) f_n + h φ f_n−1 + h/2 f_n
//! ```
//!
//! one small symmetric positive definite solve a step (6 DOFs per wheel, at
//! most 48). For the damping alone this is the trapezoidal rule,
//! unconditionally stable; everything else (normal forces, the rest of the
//! creep forces, the track) stays explicit, so the contact geometry's
//! change along the track within a step (a crossing, irregular rails) is
//! Zhai's as before, second order. Positions keep Zhai's update. A DOF that
//! has left `I` gets back the `φ f_n−1` share its last update took. The
//! vertical rail stays wholly explicit (its creep damping enters through
//! the contact angle's sine only, a few per cent on the tread). The
//! explicit stability limit is still checked with every track DOF explicit
//! (the conservative bound).

use std::any::Any;
use std::cell::RefCell;

use crate::contact::geometry::Side;
use crate::sparse::{CellLayout, CellPair, Csc, SymmetricPair, TripletBuilder};
use crate::track::discrete::{DiscreteTrack, SpringDamper, DOFS_PER_SLEEPER, LEFT, RIGHT};
use crate::track::lateral::{LateralTrack, LATERAL_DOFS_PER_SLEEPER};
use crate::vehicle::GRAVITY_M_S2;

use super::track_model::{
    BeamSectionInfo, ImplicitContext, RailLoad, SleeperInfo, SleeperLayout, SleeperSample,
    TrackModel, TrackParts,
};
use crate::contact::wheel_rail::RailMotion;
use crate::solver::integrator::ImplicitStep;

/// The rail DOF weights under one wheel: vertical, then lateral and roll
/// (zero weights when the track has no lateral flexibility).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RailWeights {
    /// Vertical DOFs (track numbering) and their Hermite weights.
    pub vertical: [(usize, f64); 4],
    /// Lateral DOFs (track numbering) and their Hermite weights: the rail's
    /// centroid.
    pub lateral: [(usize, f64); 4],
    /// Roll DOFs (track numbering) and their linear weights.
    pub roll: [(usize, f64); 2],
    /// Height of the head's top above the rail's centroid [m] (0 without
    /// lateral flexibility): the head's top moves laterally by
    /// `v − head_m φ`.
    pub head_m: f64,
}

impl RailWeights {
    /// The DOFs and weights that give the lateral displacement of the top
    /// of the head: the centroid's less `head_m` times the roll.
    pub fn head_lateral(&self) -> [(usize, f64); 6] {
        let (l, r) = (&self.lateral, &self.roll);
        [
            l[0],
            l[1],
            l[2],
            l[3],
            (r[0].0, -self.head_m * r[0].1),
            (r[1].0, -self.head_m * r[1].1),
        ]
    }
}

/// What the recording's `/track/layout` says of a sleeper beyond its
/// mechanical properties.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SleeperLabel {
    /// Turnout sleeper number (1 at the switch toe), 0 outside a turnout.
    pub turnout_number: u32,
    /// Turnout panel (`approach`, `switch`, `closure`, `crossing`, `exit`),
    /// empty on plain track.
    pub panel: String,
}

/// The discrete flexible track: vertical, and lateral when switched on.
#[derive(Debug, Clone)]
pub struct DiscreteTrackModel {
    /// The vertical track.
    pub track: DiscreteTrack,
    /// The lateral track, when its flexibility is switched on.
    pub lateral: Option<LateralTrack>,
    mass: Vec<f64>,
    /// Track stiffness (vertical, lateral).
    stiffness: Csc,
    /// The same with the damping, for the step's restoring force.
    restoring: SymmetricPair,
    /// `restoring` sleeper by sleeper ([`CellPair`]: the same sums, eight
    /// sleepers at a time), when its pattern is the same at every sleeper.
    restoring_cells: Option<CellPair>,
    /// Gravity on the track masses [N].
    track_gravity_n: Vec<f64>,
    /// Labels of the sleepers, by sleeper (empty on plain track).
    pub layout: Vec<SleeperLabel>,
    /// The sleepers on a void, when the track is flexible laterally: their
    /// lateral ballast is left out of the constant matrices.
    voided_lateral: Vec<usize>,
    /// The loads of the last force evaluation (the step's start), whose
    /// wheels' rails the implicit advance takes.
    loads: Vec<RailLoad>,
    /// Scratch of the implicit rails.
    rails: ImplicitRails,
    /// Whether the rails under the wheels are implicit (module docs); off,
    /// Zhai's explicit step advances every DOF.
    implicit_rails: bool,
    /// The rail weights last looked up for each wheel, by `2 × wheelset +
    /// rail`: the position's bits and the weights there. A step looks each
    /// wheel's up three times at one position (its rail's motion, its load,
    /// the implicit rails); the weights are a function of the rail and the
    /// position on the model's fixed sleepers, so a repeat is the lookup's
    /// own result.
    weights_memo: RefCell<Vec<Option<(u64, RailWeights)>>>,
}

impl DiscreteTrackModel {
    /// The track of `track` and, when flexible laterally, `lateral`.
    pub fn new(track: DiscreteTrack, lateral: Option<LateralTrack>) -> Self {
        let vertical = track.assemble();
        let nt_v = track.dof_count();
        // A voided sleeper's lateral ballast follows its vertical contact
        // (see `lateral_ballast_force_n`), outside the constant matrices.
        let voided: Vec<usize> = if lateral.is_some() {
            track.voided_sleepers().collect()
        } else {
            Vec::new()
        };
        let lateral_mats = lateral
            .as_ref()
            .map(|l| l.assemble_without_ballast_of(&voided));
        let nt = nt_v + lateral.as_ref().map_or(0, |l| l.dof_count());
        // `pad` picks the railpads' roll stiffness or damping: they act
        // between the rail's roll (the lateral track holds its side) and the
        // sleeper's (a vertical DOF).
        let combine = |pick: &dyn Fn(&crate::track::discrete::TrackMatrices) -> &Csc,
                       pad: &dyn Fn(&SpringDamper) -> f64| {
            let mut b = TripletBuilder::new(nt);
            let mut add = |a: &Csc, offset: usize| {
                for (row, col, value) in a.entries() {
                    b.add(offset + row, offset + col, value);
                }
            };
            add(pick(&vertical), 0);
            if let Some(l) = &lateral_mats {
                add(pick(l), nt_v);
            }
            if let Some(l) = &lateral {
                for i in 0..l.sleeper_count() {
                    let sleeper = track.sleeper_roll(i);
                    for (rail, p) in l.pad_roll(i).iter().enumerate() {
                        let k = pad(p);
                        let roll = nt_v + l.rail_roll(rail, i);
                        b.add(sleeper, sleeper, k);
                        b.add(sleeper, roll, -k);
                        b.add(roll, sleeper, -k);
                    }
                }
            }
            b.build()
        };
        let stiffness = combine(&|m| &m.stiffness, &|p| p.stiffness_n_per_m);
        let damping = combine(&|m| &m.damping, &|p| p.damping_n_s_per_m);
        let mass = combine(&|m| &m.mass, &|_| 0.0).diagonal();
        // Gravity acts on the vertical translations only (rail masses and
        // sleepers); the ballast therefore carries the track's own weight.
        let mut track_gravity_n = vec![0.0; nt];
        for i in 0..track.sleeper_count() {
            for d in [
                track.rail_w(LEFT, i),
                track.rail_w(RIGHT, i),
                track.sleeper_z(i),
            ] {
                track_gravity_n[d] = -mass[d] * GRAVITY_M_S2;
            }
        }
        let restoring = SymmetricPair::new(&stiffness, &damping);
        Self {
            // Before `track` and `lateral` move into the struct.
            restoring_cells: CellPair::new(&restoring, &cell_layout(&track, lateral.as_ref())),
            track,
            lateral,
            mass,
            restoring,
            rails: ImplicitRails::new(nt),
            stiffness,
            track_gravity_n,
            layout: Vec::new(),
            voided_lateral: voided,
            loads: Vec::new(),
            implicit_rails: true,
            weights_memo: RefCell::new(Vec::new()),
        }
    }

    /// The lateral force of the ballast on sleeper `i` (towards +y) at `x`,
    /// `v` (track numbering), 0 without lateral flexibility. Bonded ballast
    /// is the paper's linear spring–damper. Under a void the sleeper rests
    /// on the ballast only through its vertical contact: its lateral
    /// resistance is the bonded one times the vertical ballast spring force
    /// over the sleeper's load at rest on bonded ballast (its own weight and
    /// the rail's over it), at most 1 (base friction, proportional to the
    /// normal force up to the bonded value). So a hanging sleeper has none,
    /// and the resistance comes back continuously as the gap closes (the
    /// vertical law's spring part is continuous; its damping is left out of
    /// the share so that the share does not jump as the gap closes).
    pub fn lateral_ballast_force_n(&self, i: usize, x: &[f64], v: &[f64]) -> f64 {
        let Some(l) = &self.lateral else {
            return 0.0;
        };
        let (ntv, ol) = (self.track.dof_count(), self.lateral_offset());
        let y = ol + l.sleeper_y(i);
        let ballast = &l.supports()[i].ballast;
        let bonded = -(ballast.stiffness_n_per_m * x[y] + ballast.damping_n_s_per_m * v[y]);
        if self.track.ballast_law(i).void_m == 0.0 {
            return bonded;
        }
        let sup = &self.track.supports()[i];
        let rest_load_n =
            (sup.sleeper_mass_kg + sup.rail_mass_kg[LEFT] + sup.rail_mass_kg[RIGHT]) * GRAVITY_M_S2;
        let share = (self.track.ballast_spring_force_n(i, &x[..ntv]) / rest_load_n).clamp(0.0, 1.0);
        share * bonded
    }

    /// The linear track's restoring force `K u + C u̇` at `x`, `v` (track
    /// numbering) into `out`: one pass over both matrices, the floor of a
    /// time step's cost (`cargo bench --bench step`).
    pub fn restoring_force(&mut self, x: &[f64], v: &[f64], out: &mut [f64]) {
        match &mut self.restoring_cells {
            Some(cells) => cells.mul_add(x, v, out),
            None => self.restoring.mul_add(x, v, out),
        }
    }

    /// [`Self::restoring_force`] row by row over the sparse matrices (the
    /// same bits; the fallback of a track whose sleepers differ in pattern).
    pub fn restoring_force_by_rows(&self, x: &[f64], v: &[f64], out: &mut [f64]) {
        self.restoring.mul_add(x, v, out);
    }

    /// Switches the implicit rails (module docs) on or off. Off, Zhai's
    /// explicit step advances every DOF and the rails' creep damping is
    /// integrated explicitly: that is how the spurious lateral cycle is
    /// shown (`tests/it/rail_velocity.rs`).
    pub fn set_implicit_rails(&mut self, on: bool) {
        self.implicit_rails = on;
    }

    /// First DOF of the lateral track (meaningful when it exists).
    pub fn lateral_offset(&self) -> usize {
        self.track.dof_count()
    }

    /// Rail DOF weights of `rail` at `s_m`; `None` off the track model.
    pub fn weights(&self, rail: usize, s_m: f64) -> Option<RailWeights> {
        weights_of(&self.track, self.lateral.as_ref(), rail, s_m)
    }

    /// [`Self::weights`] of the wheel of wheelset `wheelset` on `rail` at
    /// `s_m`, from the memo when that wheel's last lookup was at `s_m`.
    fn wheel_weights(&self, wheelset: usize, rail: usize, s_m: f64) -> Option<RailWeights> {
        memo_weights(
            &self.weights_memo,
            &self.track,
            self.lateral.as_ref(),
            wheelset,
            rail,
            s_m,
        )
    }
}

/// The track's DOFs sleeper by sleeper: the vertical track's six a sleeper,
/// then the lateral track's seven.
fn cell_layout(track: &DiscreteTrack, lateral: Option<&LateralTrack>) -> CellLayout {
    let nt_v = track.dof_count();
    let mut groups = vec![(0, DOFS_PER_SLEEPER)];
    if lateral.is_some() {
        groups.push((nt_v, LATERAL_DOFS_PER_SLEEPER));
    }
    CellLayout {
        cells: track.sleeper_count(),
        groups,
    }
}

/// `f = g − f` for every entry, with AVX where the CPU has it (checked at
/// run time; the same subtraction of each entry either way).
fn subtract_from(g: &[f64], f: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX (checked just now).
        unsafe { subtract_from_avx(g, f) };
        return;
    }
    subtract_from_lanes(g, f);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn subtract_from_avx(g: &[f64], f: &mut [f64]) {
    subtract_from_lanes(g, f);
}

/// The loop of [`subtract_from`], its lengths checked once so that it
/// compiles to vector lanes.
#[inline(always)]
fn subtract_from_lanes(g: &[f64], f: &mut [f64]) {
    let n = f.len();
    let g = &g[..n];
    for i in 0..n {
        f[i] = g[i] - f[i];
    }
}

/// [`weights_of`] through `memo` (the field `weights_memo` of
/// [`DiscreteTrackModel`], of `track` and `lateral`), for the wheel of
/// wheelset `wheelset` on `rail` at `s_m`.
fn memo_weights(
    memo: &RefCell<Vec<Option<(u64, RailWeights)>>>,
    track: &DiscreteTrack,
    lateral: Option<&LateralTrack>,
    wheelset: usize,
    rail: usize,
    s_m: f64,
) -> Option<RailWeights> {
    let slot = 2 * wheelset + rail;
    let bits = s_m.to_bits();
    let mut memo = memo.borrow_mut();
    if let Some(&Some((b, w))) = memo.get(slot) {
        if b == bits {
            return Some(w);
        }
    }
    let w = weights_of(track, lateral, rail, s_m)?;
    if memo.len() <= slot {
        memo.resize(slot + 1, None);
    }
    memo[slot] = Some((bits, w));
    Some(w)
}

/// Rail DOF weights of `rail` at `s_m` on `track` with `lateral`; `None`
/// off the track model.
fn weights_of(
    track: &DiscreteTrack,
    lateral: Option<&LateralTrack>,
    rail: usize,
    s_m: f64,
) -> Option<RailWeights> {
    let vertical = track.rail_point_weights(rail, s_m)?;
    Some(match lateral {
        Some(l) => {
            let ol = track.dof_count();
            let (lateral, roll) = l.rail_point_and_roll_weights(rail, s_m)?;
            RailWeights {
                vertical,
                lateral: lateral.map(|(d, w)| (ol + d, w)),
                roll: roll.map(|(d, w)| (ol + d, w)),
                head_m: l.section().head_top_above_centroid_m,
            }
        }
        None => RailWeights {
            vertical,
            ..RailWeights::default()
        },
    })
}

/// What the recorder describes once of the sleepers of `track` labelled by
/// `labels` (by sleeper; empty on plain track), with lateral motion or not.
pub fn sleeper_layout(
    track: &DiscreteTrack,
    labels: &[SleeperLabel],
    lateral: bool,
) -> SleeperLayout {
    let sleepers = track
        .supports()
        .iter()
        .enumerate()
        .map(|(i, sup)| {
            let info = labels.get(i);
            SleeperInfo {
                s_m: sup.s_m,
                turnout_number: info.map_or(0, |l| l.turnout_number),
                panel: info.map_or(String::new(), |l| l.panel.clone()),
                mass_kg: sup.sleeper_mass_kg,
                length_m: sup.sleeper_length_m,
                rail_seat_y_m: sup.rail_seat_y_m,
                support: track.support_changes()[i],
                ballast_bilinear: track.ballast_law(i).bilinear,
            }
        })
        .collect();
    // Runs of elements of equal vertical bending stiffness.
    let ei = track.element_bending_stiffness_n_m2();
    let mut sections: Vec<BeamSectionInfo> = Vec::new();
    for (e, pair) in ei.iter().enumerate() {
        let (s0, s1) = (track.supports()[e].s_m, track.supports()[e + 1].s_m);
        match sections.last_mut() {
            Some(last) if last.bending_stiffness_n_m2 == *pair => {
                last.last_element = e as u32 + 1;
                last.s_end_m = s1;
            }
            _ => sections.push(BeamSectionInfo {
                first_element: e as u32 + 1,
                last_element: e as u32 + 1,
                s_start_m: s0,
                s_end_m: s1,
                bending_stiffness_n_m2: *pair,
            }),
        }
    }
    SleeperLayout {
        sleepers,
        sections,
        lateral,
    }
}

fn rail_of(side: Side) -> usize {
    match side {
        Side::Left => LEFT,
        Side::Right => RIGHT,
    }
}

fn weighted(w: &[(usize, f64)], q: &[f64]) -> f64 {
    w.iter().map(|&(d, wt)| q[d] * wt).sum()
}

impl TrackModel for DiscreteTrackModel {
    fn dof_count(&self) -> usize {
        self.mass.len()
    }

    fn mass_diagonal(&self) -> &[f64] {
        &self.mass
    }

    fn rail_motion(
        &self,
        wheelset: usize,
        side: Side,
        s_m: f64,
        x: &[f64],
        v: &[f64],
    ) -> Option<RailMotion> {
        let weights = self.wheel_weights(wheelset, rail_of(side), s_m)?;
        let head = weights.head_lateral();
        Some(RailMotion {
            y_m: weighted(&head, x),
            z_m: weighted(&weights.vertical, x),
            vy_m_s: weighted(&head, v),
            vz_m_s: weighted(&weights.vertical, v),
            roll_rad: weighted(&weights.roll, x),
            roll_rate_rad_s: weighted(&weights.roll, v),
        })
    }

    fn forces(&mut self, x: &[f64], v: &[f64], loads: &[RailLoad], force: &mut [f64]) {
        // The linear track: F = g − K u − C u̇.
        self.restoring_force(x, v, force);
        subtract_from(&self.track_gravity_n, force);
        // Voided or bilinear ballast, outside the constant matrices.
        let ntv = self.track.dof_count();
        self.track
            .add_nonlinear_ballast_forces(&x[..ntv], &v[..ntv], &mut force[..ntv]);
        if let Some(l) = &self.lateral {
            let ol = self.lateral_offset();
            for &i in &self.voided_lateral {
                force[ol + l.sleeper_y(i)] += self.lateral_ballast_force_n(i, x, v);
            }
        }
        self.loads.clear();
        self.loads.extend_from_slice(loads);
        for load in loads {
            let Some(weights) = self.wheel_weights(load.wheelset, rail_of(load.side), load.s_m)
            else {
                continue;
            };
            for &(d, wt) in &weights.vertical {
                force[d] += wt * load.on_rail_n[2];
            }
            if self.lateral.is_some() {
                for &(d, wt) in &weights.lateral {
                    force[d] += wt * load.on_rail_n[1];
                }
                // The moment about the centroid's axis, `h_t` below the
                // head's top.
                let moment = load.moment_about_head_n_m - weights.head_m * load.on_rail_n[1];
                for &(d, wt) in &weights.roll {
                    force[d] += wt * moment;
                }
            }
        }
    }

    /// The name of track DOF `d`, e.g. `sleeper_57.rail_left_z`.
    fn dof_name(&self, k: usize) -> String {
        if k < self.track.dof_count() {
            const NAMES: [&str; DOFS_PER_SLEEPER] = [
                "rail_left_z",
                "rail_left_pitch",
                "rail_right_z",
                "rail_right_pitch",
                "z",
                "roll",
            ];
            return format!(
                "sleeper_{}.{}",
                k / DOFS_PER_SLEEPER + 1,
                NAMES[k % DOFS_PER_SLEEPER]
            );
        }
        const LATERAL: [&str; LATERAL_DOFS_PER_SLEEPER] = [
            "rail_left_y",
            "rail_left_yaw",
            "rail_right_y",
            "rail_right_yaw",
            "y",
            "rail_left_roll",
            "rail_right_roll",
        ];
        let k = k - self.track.dof_count();
        format!(
            "sleeper_{}.{}",
            k / LATERAL_DOFS_PER_SLEEPER + 1,
            LATERAL[k % LATERAL_DOFS_PER_SLEEPER]
        )
    }

    /// The track deflected by its own weight and the static wheel loads:
    /// one sparse solve of the linear track (at rest if it fails).
    fn initial_guess(&self, wheelset_s_m: &[f64], wheel_load_n: f64) -> Vec<f64> {
        let mut load = self.track_gravity_n.clone();
        for &s_w in wheelset_s_m {
            for rail in [LEFT, RIGHT] {
                if let Some(w) = self.track.rail_point_weights(rail, s_w) {
                    for (d, wt) in w {
                        load[d] -= wt * wheel_load_n;
                    }
                }
            }
        }
        if self.stiffness.solve(&mut load).is_some() {
            load
        } else {
            vec![0.0; self.mass.len()]
        }
    }

    fn linear_stiffness(&self) -> Option<&Csc> {
        Some(&self.stiffness)
    }

    /// 0.1 µm, and for a rail's roll the roll that moves its head's top by
    /// 0.1 µm (1.1 µrad on 60E1): the contact tables' linear interpolation
    /// can stall Newton at a few N m of moment on the rail, which its soft
    /// roll turns into some 1e-7 rad.
    fn negligible_motion(&self, d: usize) -> f64 {
        const MOTION_M: f64 = 1e-7;
        match &self.lateral {
            Some(l) if d >= self.lateral_offset() => {
                let k = (d - self.lateral_offset()) % LATERAL_DOFS_PER_SLEEPER;
                if k >= 5 {
                    MOTION_M / l.section().head_top_above_centroid_m
                } else {
                    MOTION_M
                }
            }
            _ => MOTION_M,
        }
    }

    /// The rails' lateral DOFs under the wheels, when the track is flexible
    /// laterally (module docs); they move with the wheels, so
    /// [`TrackModel::is_implicit`] keeps its default (every DOF counted in
    /// the explicit stability limit).
    fn has_implicit_dofs(&self) -> bool {
        self.implicit_rails && self.lateral.is_some()
    }

    fn implicit_spins(&self) -> bool {
        false
    }

    fn advance_implicit(&mut self, context: &ImplicitContext<'_>, step: &mut ImplicitStep<'_>) {
        self.advance_rails(context, step);
    }

    /// The rail DOFs under the wheels and the sleepers on voided or
    /// bilinear ballast.
    fn nonlinear_dofs(&self, wheelset_s_m: &[f64]) -> Vec<usize> {
        let mut dofs: Vec<usize> = self.track.nonlinear_ballast_dofs().collect();
        if let Some(l) = &self.lateral {
            let ol = self.lateral_offset();
            dofs.extend(self.voided_lateral.iter().map(|&i| ol + l.sleeper_y(i)));
        }
        for &s_w in wheelset_s_m {
            for rail in [LEFT, RIGHT] {
                if let Some(w) = self.weights(rail, s_w) {
                    dofs.extend(
                        w.vertical
                            .iter()
                            .chain(&w.lateral)
                            .chain(&w.roll)
                            .map(|p| p.0),
                    );
                }
            }
        }
        dofs
    }

    fn parts(&self) -> TrackParts {
        TrackParts {
            travelling_units: false,
            sleepers: Some(sleeper_layout(
                &self.track,
                &self.layout,
                self.lateral.is_some(),
            )),
        }
    }

    fn sleeper_samples(&self, x: &[f64], v: &[f64], a: &[f64], out: &mut Vec<SleeperSample>) {
        let track = &self.track;
        let nt = track.dof_count();
        let lateral = self.lateral.as_ref().map(|l| {
            let ol = self.lateral_offset();
            let n = l.dof_count();
            (l, &x[ol..ol + n], &v[ol..ol + n])
        });
        let (u, v, a) = (&x[..nt], &v[..nt], &a[..nt]);
        out.clear();
        out.extend((0..track.sleeper_count()).map(|i| {
            let (y, railpad_lateral_n, rail_y_m, rail_roll_rad) = match &lateral {
                Some((l, lu, lv)) => (
                    lu[l.sleeper_y(i)],
                    l.railpad_forces_n(i, lu, lv),
                    [lu[l.rail_v(LEFT, i)], lu[l.rail_v(RIGHT, i)]],
                    [lu[l.rail_roll(LEFT, i)], lu[l.rail_roll(RIGHT, i)]],
                ),
                None => (0.0, [0.0; 2], [0.0; 2], [0.0; 2]),
            };
            SleeperSample {
                railpad_n: track.railpad_forces_n(i, u, v),
                ballast_n: track.ballast_forces_n(i, u, v),
                z_m: u[track.sleeper_z(i)],
                vz_m_s: v[track.sleeper_z(i)],
                az_m_s2: a[track.sleeper_z(i)],
                roll_rad: u[track.sleeper_roll(i)],
                y_m: y,
                railpad_lateral_n,
                rail_z_m: [u[track.rail_w(LEFT, i)], u[track.rail_w(RIGHT, i)]],
                rail_pitch_rad: [u[track.rail_slope(LEFT, i)], u[track.rail_slope(RIGHT, i)]],
                rail_y_m,
                rail_roll_rad,
            }
        }));
    }

    fn clone_box(&self) -> Box<dyn TrackModel> {
        Box::new(self.clone())
    }

    fn as_any(&self) -> &dyn Any {
        self
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

mod implicit_rails;

use implicit_rails::ImplicitRails;

#[cfg(test)]
mod tests;
