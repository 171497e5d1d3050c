//! The vehicle: its bodies, DOFs and suspensions, by the topology its file
//! chooses (docs/vehicles.md): `two_bogie` (carbody, two bogie frames, four
//! wheelsets; docs/model.md), `two_axle` (carbody on two wheelsets),
//! `single_wheelset` (a wheelset under a frame that runs along the track)
//! and `quarter_car` (a sprung mass on a wheelset, vertical motion only).
//!
//! Bodies move in a reference frame that follows the track centreline at the
//! running speed `v`. Each body's coordinates are relative to its nominal
//! place in that frame at its own position `s` along the track:
//! `[x, y, z, roll, pitch, yaw]` for carbody and bogies; wheelsets have no
//! `x` and their pitch slot holds the spin perturbation `β` (the rotation
//! about the axle beyond the nominal rolling `v t / r0`). A topology may hold
//! slots of a body (no DOF: the body keeps its nominal place there, and the
//! forces on it there are taken by the guidance). Rotations are small
//! (linear kinematics of the attachment points). The equations of motion of
//! each body in the track frame, with curvature `κ` and cant roll `φt` at the
//! body's `s`, are
//!
//! ```text
//! m ÿ = F_y − m v² κ cos φt − m g sin φt
//! m z̈ = F_z − m g cos φt + m v² κ sin φt
//! I_z ψ̈ = M_z − I_z v² dκ/ds          (the frame's yaw acceleration)
//! ```
//!
//! Suspension elements join attachment points of two bodies with springs
//! and dampers along x, y, z. The vertical springs carry a preload so that
//! the nominal position is in equilibrium under gravity on rigid rails; the
//! static solve of a run then finds only the track's and the contacts'
//! deflection. Lateral bump stops act between each bogie and the carbody
//! beyond a gap.

pub use crate::scenario::vehicle::VehicleParams;

use crate::scenario::vehicle as params;
use nalgebra::Vector3;

use crate::contact::wheel_rail::WheelsetMotion;
use crate::track::alignment::Alignment;

/// Standard gravity [m/s²].
pub const GRAVITY_M_S2: f64 = 9.81;

/// Names of the wheelsets as used in recordings (`/vehicle/<name>`), front first.
const WHEELSET_NAMES: [&str; 4] = ["wheelset_1", "wheelset_2", "wheelset_3", "wheelset_4"];

/// Coordinate slots of a body.
pub mod slot {
    /// Longitudinal displacement.
    pub const X: usize = 0;
    /// Lateral displacement.
    pub const Y: usize = 1;
    /// Vertical displacement.
    pub const Z: usize = 2;
    /// Roll.
    pub const ROLL: usize = 3;
    /// Pitch (for a wheelset: the spin perturbation).
    pub const PITCH: usize = 4;
    /// Yaw.
    pub const YAW: usize = 5;
}

/// What a body is: it decides how the replay draws it and how its pitch
/// slot is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyKind {
    /// A carbody (two-bogie and two-axle vehicles).
    Carbody,
    /// A bogie frame.
    Bogie,
    /// A wheelset: its pitch slot is the spin perturbation.
    Wheelset,
    /// A mass that moves only vertically: the quarter car's sprung mass, the
    /// single wheelset's frame.
    SprungMass,
}

/// A body's place and inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Its name in recordings (`/vehicle/<name>`) and replay frames.
    pub name: &'static str,
    /// What it is.
    pub kind: BodyKind,
    /// Longitudinal position of the centre of gravity ahead of the vehicle's
    /// reference point (the carbody's centre) [m].
    pub x_offset_m: f64,
    /// Height of the centre of gravity above the rail top [m].
    pub cg_height_m: f64,
    /// Mass [kg].
    pub mass_kg: f64,
    /// Inertias about x, y, z [kg m²] (zero where the rotation is held).
    pub inertia_kg_m2: [f64; 3],
}

/// A linear spring–damper between two attachment points, with a preload.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Element {
    /// Lower (or first) body.
    pub body_a: usize,
    /// Attachment on body a, relative to its centre of gravity [m].
    pub point_a_m: [f64; 3],
    /// Upper (or second) body.
    pub body_b: usize,
    /// Attachment on body b, relative to its centre of gravity [m].
    pub point_b_m: [f64; 3],
    /// Stiffness along x, y, z [N/m].
    pub stiffness_n_per_m: [f64; 3],
    /// Damping along x, y, z [N s/m].
    pub damping_n_s_per_m: [f64; 3],
    /// Static force pushing b away from a along x, y, z [N] (compression
    /// preload of a vertical spring is positive z).
    pub preload_n: [f64; 3],
}

/// A lateral bump stop between two bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralBumpStop {
    /// The bogie.
    pub body_a: usize,
    /// Point on the bogie [m].
    pub point_a_m: [f64; 3],
    /// The carbody.
    pub body_b: usize,
    /// Point on the carbody [m].
    pub point_b_m: [f64; 3],
    /// Free travel either way [m].
    pub gap_m: f64,
    /// Stiffness beyond the gap [N/m].
    pub stiffness_n_per_m: f64,
}

/// The vehicle of a vehicle file.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    topology: &'static str,
    bodies: Vec<Body>,
    elements: Vec<Element>,
    bump_stops: Vec<LateralBumpStop>,
    /// DOF index of each body's slot, `None` where constrained.
    dof: Vec<[Option<usize>; 6]>,
    dof_count: usize,
    mass_diagonal: Vec<f64>,
    wheel_radius_m: f64,
    /// The wheelsets' bodies, front first.
    wheelsets: Vec<usize>,
}

/// Small-angle displacement of a body-fixed point `r` from the body's
/// translation `u` and rotation `θ`: `u + θ × r`.
fn point_motion(u: [f64; 3], theta: [f64; 3], r: [f64; 3]) -> [f64; 3] {
    [
        u[0] + theta[1] * r[2] - theta[2] * r[1],
        u[1] + theta[2] * r[0] - theta[0] * r[2],
        u[2] + theta[0] * r[1] - theta[1] * r[0],
    ]
}

/// The most bodies whose states and forces
/// [`Vehicle::add_suspension_forces`] gathers on the stack.
const MAX_GATHERED_BODIES: usize = 16;

/// Every slot free.
const ALL_FREE: [bool; 6] = [true; 6];
/// A wheelset's slots: all but the longitudinal translation.
const WHEELSET_FREE: [bool; 6] = [false, true, true, true, true, true];
/// Only the vertical translation.
const VERTICAL_ONLY: [bool; 6] = [false, false, true, false, false, false];

fn rigid(name: &'static str, kind: BodyKind, b: &params::RigidBody, x: f64) -> Body {
    Body {
        name,
        kind,
        x_offset_m: x,
        cg_height_m: b.cg_height_m.get(),
        mass_kg: b.mass_kg.get(),
        inertia_kg_m2: [
            b.roll_inertia_kg_m2.get(),
            b.pitch_inertia_kg_m2.get(),
            b.yaw_inertia_kg_m2.get(),
        ],
    }
}

fn wheelset(name: &'static str, w: &params::Wheelset, x: f64) -> Body {
    Body {
        name,
        kind: BodyKind::Wheelset,
        x_offset_m: x,
        cg_height_m: w.wheel_radius_m.get(),
        mass_kg: w.mass_kg.get(),
        inertia_kg_m2: [
            w.roll_inertia_kg_m2.get(),
            w.spin_inertia_kg_m2.get(),
            w.yaw_inertia_kg_m2.get(),
        ],
    }
}

fn sprung(name: &'static str, m: &params::SprungMass) -> Body {
    Body {
        name,
        kind: BodyKind::SprungMass,
        x_offset_m: 0.0,
        cg_height_m: m.cg_height_m.get(),
        mass_kg: m.mass_kg.get(),
        inertia_kg_m2: [0.0; 3],
    }
}

fn spring(s: &params::Suspension) -> ([f64; 3], [f64; 3]) {
    (
        [
            s.stiffness_x_n_per_m.get(),
            s.stiffness_y_n_per_m.get(),
            s.stiffness_z_n_per_m.get(),
        ],
        [
            s.damping_x_n_s_per_m.get(),
            s.damping_y_n_s_per_m.get(),
            s.damping_z_n_s_per_m.get(),
        ],
    )
}

/// The two axle boxes of wheelset `ws` on body `upper`: springs `k`, dampers
/// `c` at `±y` from the centreline and height `h` above the rail top, each
/// preloaded by `preload_n`.
#[allow(clippy::too_many_arguments)]
fn axle_boxes(
    elements: &mut Vec<Element>,
    bodies: &[Body],
    ws: usize,
    upper: usize,
    y: f64,
    h: f64,
    (k, c): ([f64; 3], [f64; 3]),
    preload_n: f64,
) {
    let (w, u) = (&bodies[ws], &bodies[upper]);
    for side in [1.0, -1.0] {
        elements.push(Element {
            body_a: ws,
            point_a_m: [0.0, side * y, h - w.cg_height_m],
            body_b: upper,
            point_b_m: [w.x_offset_m - u.x_offset_m, side * y, h - u.cg_height_m],
            stiffness_n_per_m: k,
            damping_n_s_per_m: c,
            preload_n: [0.0, 0.0, preload_n],
        });
    }
}

impl Vehicle {
    /// The vehicle of a vehicle file.
    pub fn new(p: &VehicleParams) -> Self {
        match p {
            VehicleParams::TwoBogie(p) => Self::two_bogie(p),
            VehicleParams::TwoAxle(p) => Self::two_axle(p),
            VehicleParams::SingleWheelset(p) => Self::single_wheelset(p),
            VehicleParams::QuarterCar(p) => Self::quarter_car(p),
        }
    }

    fn two_bogie(p: &params::TwoBogieParams) -> Self {
        let g = &p.geometry;
        let pivot = g.bogie_pivot_semi_distance_m.get();
        let a = g.semi_wheelbase_m.get();
        let w = &p.wheelset;
        let bodies = vec![
            rigid("carbody", BodyKind::Carbody, &p.carbody, 0.0),
            rigid("bogie_1", BodyKind::Bogie, &p.bogie, pivot),
            rigid("bogie_2", BodyKind::Bogie, &p.bogie, -pivot),
            wheelset(WHEELSET_NAMES[0], w, pivot + a),
            wheelset(WHEELSET_NAMES[1], w, pivot - a),
            wheelset(WHEELSET_NAMES[2], w, -pivot + a),
            wheelset(WHEELSET_NAMES[3], w, -pivot - a),
        ];
        let (carbody, bogies, wheelsets) = (0, [1, 2], [3, 4, 5, 6]);
        let m_c = bodies[carbody].mass_kg;
        let m_b = bodies[bogies[0]].mass_kg;
        let primary = spring(&p.primary);
        let (k2, c2) = spring(&p.secondary);
        let y1 = g.primary_lateral_semi_spacing_m.get();
        let y2 = g.secondary_lateral_semi_spacing_m.get();
        let h1 = g.primary_height_m.get();
        let h2 = g.secondary_height_m.get();
        // Static loads: each secondary spring carries a quarter of the
        // carbody, each axle box a quarter of a bogie's share.
        let secondary_preload = m_c * GRAVITY_M_S2 / 4.0;
        let primary_preload = (m_c / 2.0 + m_b) * GRAVITY_M_S2 / 4.0;
        let mut elements = Vec::new();
        for (k, &bogie) in bogies.iter().enumerate() {
            let xb = bodies[bogie].x_offset_m;
            let hb = bodies[bogie].cg_height_m;
            for side in [1.0, -1.0] {
                elements.push(Element {
                    body_a: bogie,
                    point_a_m: [0.0, side * y2, h2 - hb],
                    body_b: carbody,
                    point_b_m: [xb, side * y2, h2 - bodies[carbody].cg_height_m],
                    stiffness_n_per_m: k2,
                    damping_n_s_per_m: c2,
                    preload_n: [0.0, 0.0, secondary_preload],
                });
            }
            for &ws in &wheelsets[2 * k..2 * k + 2] {
                axle_boxes(
                    &mut elements,
                    &bodies,
                    ws,
                    bogie,
                    y1,
                    h1,
                    primary,
                    primary_preload,
                );
            }
        }
        let bump_stops = bogies
            .iter()
            .map(|&bogie| LateralBumpStop {
                body_a: bogie,
                point_a_m: [0.0, 0.0, h2 - bodies[bogie].cg_height_m],
                body_b: carbody,
                point_b_m: [
                    bodies[bogie].x_offset_m,
                    0.0,
                    h2 - bodies[carbody].cg_height_m,
                ],
                gap_m: p.lateral_bump_stop.gap_m.get(),
                stiffness_n_per_m: p.lateral_bump_stop.stiffness_n_per_m.get(),
            })
            .collect();
        let free = [ALL_FREE, ALL_FREE, ALL_FREE]
            .into_iter()
            .chain([WHEELSET_FREE; 4]);
        Self::assemble(
            "two_bogie",
            bodies,
            &free.collect::<Vec<_>>(),
            elements,
            bump_stops,
        )
    }

    fn two_axle(p: &params::TwoAxleParams) -> Self {
        let g = &p.geometry;
        let a = g.semi_wheelbase_m.get();
        let bodies = vec![
            rigid("carbody", BodyKind::Carbody, &p.carbody, 0.0),
            wheelset(WHEELSET_NAMES[0], &p.wheelset, a),
            wheelset(WHEELSET_NAMES[1], &p.wheelset, -a),
        ];
        // Each of the four axle boxes carries a quarter of the carbody.
        let preload = bodies[0].mass_kg * GRAVITY_M_S2 / 4.0;
        let mut elements = Vec::new();
        for ws in [1, 2] {
            axle_boxes(
                &mut elements,
                &bodies,
                ws,
                0,
                g.primary_lateral_semi_spacing_m.get(),
                g.primary_height_m.get(),
                spring(&p.primary),
                preload,
            );
        }
        let free = [ALL_FREE, WHEELSET_FREE, WHEELSET_FREE];
        Self::assemble("two_axle", bodies, &free, elements, Vec::new())
    }

    fn single_wheelset(p: &params::SingleWheelsetParams) -> Self {
        let g = &p.geometry;
        let bodies = vec![
            sprung("frame", &p.frame),
            wheelset(WHEELSET_NAMES[0], &p.wheelset, 0.0),
        ];
        // Each axle box carries half the frame.
        let preload = bodies[0].mass_kg * GRAVITY_M_S2 / 2.0;
        let mut elements = Vec::new();
        axle_boxes(
            &mut elements,
            &bodies,
            1,
            0,
            g.primary_lateral_semi_spacing_m.get(),
            g.primary_height_m.get(),
            spring(&p.primary),
            preload,
        );
        let free = [VERTICAL_ONLY, WHEELSET_FREE];
        Self::assemble("single_wheelset", bodies, &free, elements, Vec::new())
    }

    fn quarter_car(p: &params::QuarterCarParams) -> Self {
        let w = &p.wheelset;
        let bodies = vec![
            sprung("sprung_mass", &p.sprung_mass),
            Body {
                name: WHEELSET_NAMES[0],
                kind: BodyKind::Wheelset,
                x_offset_m: 0.0,
                cg_height_m: w.wheel_radius_m.get(),
                mass_kg: w.mass_kg.get(),
                inertia_kg_m2: [0.0; 3],
            },
        ];
        let k = p.primary.stiffness_z_n_per_m.get();
        let c = p.primary.damping_z_n_s_per_m.get();
        // One spring–damper over each wheel's running circle, each carrying
        // half the sprung mass; with every rotation held, where they act
        // across the track does not matter.
        let preload = bodies[0].mass_kg * GRAVITY_M_S2 / 2.0;
        let mut elements = Vec::new();
        axle_boxes(
            &mut elements,
            &bodies,
            1,
            0,
            0.5 * crate::track::alignment::CANT_BASE_M,
            w.wheel_radius_m.get(),
            ([0.0, 0.0, k], [0.0, 0.0, c]),
            preload,
        );
        let free = [VERTICAL_ONLY, VERTICAL_ONLY];
        Self::assemble("quarter_car", bodies, &free, elements, Vec::new())
    }

    /// Numbers the free slots body by body and gathers their masses.
    fn assemble(
        topology: &'static str,
        bodies: Vec<Body>,
        free: &[[bool; 6]],
        elements: Vec<Element>,
        bump_stops: Vec<LateralBumpStop>,
    ) -> Self {
        let mut dof = vec![[None; 6]; bodies.len()];
        let mut n = 0;
        let mut mass_diagonal = Vec::new();
        for ((body, slots), free) in bodies.iter().zip(dof.iter_mut()).zip(free) {
            for (s, d) in slots.iter_mut().enumerate() {
                if !free[s] {
                    continue;
                }
                *d = Some(n);
                n += 1;
                mass_diagonal.push(if s < 3 {
                    body.mass_kg
                } else {
                    body.inertia_kg_m2[s - 3]
                });
            }
        }
        let wheelsets: Vec<usize> = (0..bodies.len())
            .filter(|&b| bodies[b].kind == BodyKind::Wheelset)
            .collect();
        let wheel_radius_m = bodies[wheelsets[0]].cg_height_m;
        Self {
            topology,
            bodies,
            elements,
            bump_stops,
            dof,
            dof_count: n,
            mass_diagonal,
            wheel_radius_m,
            wheelsets,
        }
    }

    /// The topology, as the vehicle file spells it (`two_bogie`, ...).
    pub fn topology(&self) -> &'static str {
        self.topology
    }

    /// Number of DOFs (two-bogie: 38 = 6 + 2 × 6 + 4 × 5).
    pub fn dof_count(&self) -> usize {
        self.dof_count
    }

    /// The bodies: the upper bodies first, then the wheelsets front to back.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Whether body `b` is a wheelset.
    pub fn is_wheelset(&self, b: usize) -> bool {
        self.bodies[b].kind == BodyKind::Wheelset
    }

    /// The suspension elements.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// The wheelsets' bodies, front to back.
    pub fn wheelsets(&self) -> &[usize] {
        &self.wheelsets
    }

    /// The wheelsets' spin-perturbation DOFs, on whose angle no force
    /// depends (the static solve finds their steady rate instead).
    pub fn spin_dofs(&self) -> Vec<usize> {
        self.wheelsets
            .iter()
            .filter_map(|&w| self.dof(w, slot::PITCH))
            .collect()
    }

    /// Adds a load on `body`, `[Fx, Fy, Fz, Mx, My, Mz]` in the track frame,
    /// to the generalized forces of its free DOFs.
    pub fn add_body_load(&self, body: usize, load: &[f64; 6], force: &mut [f64]) {
        const SLOTS: [usize; 6] = [
            slot::X,
            slot::Y,
            slot::Z,
            slot::ROLL,
            slot::PITCH,
            slot::YAW,
        ];
        for (c, &sl) in SLOTS.iter().enumerate() {
            if let Some(d) = self.dof(body, sl) {
                force[d] += load[c];
            }
        }
    }

    /// DOF of a body's slot, `None` where constrained.
    pub fn dof(&self, body: usize, s: usize) -> Option<usize> {
        self.dof[body][s]
    }

    /// The motion of wheelset body `w` in the state `x`, `v`, as the contact
    /// takes it.
    pub fn wheelset_motion(&self, w: usize, x: &[f64], v: &[f64]) -> WheelsetMotion {
        // A slot the vehicle's topology holds stays at its nominal value.
        let at = |q: &[f64], s: usize| self.dof(w, s).map_or(0.0, |d| q[d]);
        WheelsetMotion {
            y_m: at(x, slot::Y),
            z_m: at(x, slot::Z),
            roll_rad: at(x, slot::ROLL),
            yaw_rad: at(x, slot::YAW),
            vy_m_s: at(v, slot::Y),
            vz_m_s: at(v, slot::Z),
            roll_rate_rad_s: at(v, slot::ROLL),
            yaw_rate_rad_s: at(v, slot::YAW),
            spin_rate_rad_s: at(v, slot::PITCH),
        }
    }

    /// Mass or inertia of each DOF.
    pub fn mass_diagonal(&self) -> &[f64] {
        &self.mass_diagonal
    }

    /// Nominal wheel rolling radius [m].
    pub fn wheel_radius_m(&self) -> f64 {
        self.wheel_radius_m
    }

    /// Total mass [kg].
    pub fn total_mass_kg(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass_kg).sum()
    }

    /// Static vertical load of one wheel on level straight track [N]: every
    /// topology is symmetric, so each wheel carries an equal share.
    pub fn static_wheel_load_n(&self) -> f64 {
        self.total_mass_kg() * GRAVITY_M_S2 / (2 * self.wheelsets.len()) as f64
    }

    fn get(&self, q: &[f64], body: usize) -> ([f64; 3], [f64; 3]) {
        let v = |s: usize| self.dof[body][s].map_or(0.0, |d| q[d]);
        let u = [v(0), v(1), v(2)];
        // A wheelset's pitch slot is its spin: the axle boxes do not turn with it.
        let pitch = if self.is_wheelset(body) { 0.0 } else { v(4) };
        (u, [v(3), pitch, v(5)])
    }

    fn add_force(&self, out: &mut [f64], body: usize, r: [f64; 3], f: [f64; 3]) {
        self.for_each_generalized(body, r, f, |s, value| {
            if let Some(d) = self.dof[body][s] {
                out[d] += value;
            }
        });
    }

    /// The generalized force of force `f` at point `r` of body `body`,
    /// slot by slot, to `add(slot, value)`: a wheelset's pitch gets none.
    fn for_each_generalized(
        &self,
        body: usize,
        r: [f64; 3],
        f: [f64; 3],
        mut add: impl FnMut(usize, f64),
    ) {
        let m: [f64; 3] = Vector3::from(r).cross(&Vector3::from(f)).into();
        let gen = [f[0], f[1], f[2], m[0], m[1], m[2]];
        let wheelset = self.is_wheelset(body);
        for (s, &value) in gen.iter().enumerate() {
            if wheelset && s == slot::PITCH {
                continue;
            }
            add(s, value);
        }
    }

    /// Adds the generalized forces of the suspensions and bump stops at
    /// displacements `q` and velocities `qd` to `out`.
    pub fn add_suspension_forces(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        if self.bodies.len() > MAX_GATHERED_BODIES {
            return self.add_suspension_forces_by_slots(q, qd, out);
        }
        // Each body's pose and velocity read once, and its six generalized
        // forces summed in place and written back once, instead of each
        // element reading its two bodies' slots through `Option`s four
        // times and adding its forces through them twice. Every DOF
        // receives the same additions in the same order, starting from its
        // value in `out`: the same bits.
        let n = self.bodies.len();
        let mut pose = [([0.0; 3], [0.0; 3]); MAX_GATHERED_BODIES];
        let mut rate = [([0.0; 3], [0.0; 3]); MAX_GATHERED_BODIES];
        let mut force = [[0.0; 6]; MAX_GATHERED_BODIES];
        for b in 0..n {
            pose[b] = self.get(q, b);
            rate[b] = self.get(qd, b);
            for (s, f) in force[b].iter_mut().enumerate() {
                if let Some(d) = self.dof[b][s] {
                    *f = out[d];
                }
            }
        }
        self.for_each_suspension_force(
            |b| (pose[b], rate[b]),
            |body, r, f| self.add_gathered_force(&mut force, body, r, f),
        );
        for (forces, dofs) in force.iter().zip(&self.dof) {
            for (&f, &d) in forces.iter().zip(dofs) {
                if let Some(d) = d {
                    out[d] = f;
                }
            }
        }
    }

    /// [`Self::add_force`] into the gathered forces of
    /// [`Self::add_suspension_forces`] (body `body`'s six slots; a slot the
    /// body does not hold, and a wheelset's pitch, get nothing, as there).
    fn add_gathered_force(
        &self,
        force: &mut [[f64; 6]; MAX_GATHERED_BODIES],
        body: usize,
        r: [f64; 3],
        f: [f64; 3],
    ) {
        self.for_each_generalized(body, r, f, |s, value| {
            if self.dof[body][s].is_some() {
                force[body][s] += value;
            }
        });
    }

    /// [`Self::add_suspension_forces`] slot by slot through `Option`s, for
    /// a vehicle of more than [`MAX_GATHERED_BODIES`] bodies (no shipped
    /// topology has more than seven) and as the reference of its test.
    fn add_suspension_forces_by_slots(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        self.for_each_suspension_force(
            |b| (self.get(q, b), self.get(qd, b)),
            |body, r, f| self.add_force(out, body, r, f),
        );
    }

    /// Each suspension element's and bump stop's force on its two bodies,
    /// in turn, handed to `add(body, point, force)`; `motion(body)` gives a
    /// body's (pose, velocity), each as (translation, rotation).
    #[allow(clippy::type_complexity)]
    fn for_each_suspension_force(
        &self,
        motion: impl Fn(usize) -> (([f64; 3], [f64; 3]), ([f64; 3], [f64; 3])),
        mut add: impl FnMut(usize, [f64; 3], [f64; 3]),
    ) {
        for e in &self.elements {
            let ((ua, ta), (va, wa)) = motion(e.body_a);
            let ((ub, tb), (vb, wb)) = motion(e.body_b);
            let da = point_motion(ua, ta, e.point_a_m);
            let db = point_motion(ub, tb, e.point_b_m);
            let ra = point_motion(va, wa, e.point_a_m);
            let rb = point_motion(vb, wb, e.point_b_m);
            let mut f_on_a = [0.0; 3];
            for i in 0..3 {
                f_on_a[i] = e.stiffness_n_per_m[i] * (db[i] - da[i])
                    + e.damping_n_s_per_m[i] * (rb[i] - ra[i])
                    - e.preload_n[i];
            }
            add(e.body_a, e.point_a_m, f_on_a);
            add(e.body_b, e.point_b_m, f_on_a.map(|f| -f));
        }
        for b in &self.bump_stops {
            let ((ua, ta), _) = motion(b.body_a);
            let ((ub, tb), _) = motion(b.body_b);
            let rel = point_motion(ub, tb, b.point_b_m)[1] - point_motion(ua, ta, b.point_a_m)[1];
            let over = rel.abs() - b.gap_m;
            if over > 0.0 {
                let f = b.stiffness_n_per_m * over * rel.signum();
                add(b.body_a, b.point_a_m, [0.0, f, 0.0]);
                add(b.body_b, b.point_b_m, [0.0, -f, 0.0]);
            }
        }
    }

    /// Adds gravity and the inertial terms of the track-following frame at
    /// the vehicle position `s_m` (the carbody's) and speed `speed_m_s`.
    pub fn add_frame_forces(
        &self,
        alignment: &Alignment,
        s_m: f64,
        speed_m_s: f64,
        out: &mut [f64],
    ) {
        let v2 = speed_m_s * speed_m_s;
        for (b, body) in self.bodies.iter().enumerate() {
            let p = alignment.at(s_m + body.x_offset_m);
            let (sin, cos) = p.cant_roll_rad.sin_cos();
            let m = body.mass_kg;
            if let Some(d) = self.dof[b][slot::Y] {
                out[d] += -m * v2 * p.curvature_1_per_m * cos - m * GRAVITY_M_S2 * sin;
            }
            if let Some(d) = self.dof[b][slot::Z] {
                out[d] += -m * GRAVITY_M_S2 * cos + m * v2 * p.curvature_1_per_m * sin;
            }
            if let Some(d) = self.dof[b][slot::YAW] {
                out[d] += -body.inertia_kg_m2[2] * v2 * p.curvature_rate_1_per_m2;
            }
        }
    }
}

#[cfg(test)]
mod tests;
