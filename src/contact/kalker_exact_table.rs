//! Kalker's exact theory tabulated once (as Kalker's USETAB is), shipped
//! with trackdyn and interpolated at run time at the cost of a FASTSIM
//! table lookup.
//!
//! # What the nodes hold
//!
//! For steel (Poisson's ratio [`POISSON`]) the steady-rolling problem of a
//! Hertzian patch has four inputs: the creepages as fractions of the
//! saturation creepages of the linear theory, `X = G c² C11 ξ/(μN)`,
//! `Y = G c² C22 η/(μN)`, `S = G c³ C23 φ/(μN)` (`c² = ab`, Kalker's
//! coefficients of [`super::kalker`]), and the axis ratio `b/a`. Linear
//! theory is `Fx/(μN) = −X`, `Fy/(μN) = −(Y + S)`. The table is laid out as
//! the FASTSIM table ([`super::fastsim_table`]): magnitude `M = |(X, Y, S)|`
//! on `q = ln(1 + M/M₀)`, directions `θ = atan2(Y, X)` and
//! `ψ = atan2(S, √(X² + Y²))`, `ln(b/a)`, with the same two symmetries
//! (`X ≥ 0`, `S ≥ 0` stored), and it holds `F/(μN M)` (in the frame of the
//! planar creepage's direction), `Mz/(μN a M)`, the slip area fraction and
//! the frictional power over `M²`.
//!
//! Each node is [`super::kalker_exact`] on Kalker's strips, extrapolated to
//! the continuum: the solver converges to first order in the element length
//! along the rolling direction, so the node is `2 F(18 × 36) − F(9 × 18)`
//! (strips × elements per strip; Richardson). The solver's own sequence of
//! finer grids approaches FY/(μFN) = −0.626 on CONTACT's FASTSIM case (see
//! `docs/tangential-contact.md`).
//!
//! Past the largest magnitude the forces are those of the last node (the
//! patch all but slips), inside the axis-ratio range only; outside it, or for
//! another Poisson's ratio, the caller falls back to FASTSIM.
//!
//! **Accuracy.** Against exact theory (the solver on finer grids) the
//! table's force errs by 0.49 % of μN rms and up to 1.33 %, FASTSIM's by
//! 7.2 % and 17.9 % on the same sample (test
//! `the_table_against_exact_theory`, which asserts the 2 % target). The
//! table before, nodes on 7 × 14 / 14 × 28 strips and 15 magnitudes, erred
//! by up to 2.08 %; the one before that, nodes on 5 × 10 /
//! 10 × 20 strips, 15 magnitudes and 5 axis ratios, by up to 10 %:
//! its nodes' own error where the spin is strong across a wide patch, not
//! its interpolation (`docs/tangential-contact.md`, "Where the error
//! lives").
//!
//! The file is made by `trackdyn exact-table --out
//! src/contact/kalker_exact_table.bin` (21 min of CPU; 44 min on two
//! shared cores); a test
//! recomputes sample nodes and compares.

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::OnceLock;

use super::fastsim::{CreepForces, Creepages};
use super::hertz::CombinedMaterial;
use super::kalker::{creep_coefficients, CreepCoefficients};
use super::kalker_exact::{ExactError, ExactGrid, ExactSolver, ExactState, ExactSums};

/// Poisson's ratio the table is for (steel, trackdyn's material).
pub const POISSON: f64 = 0.28;
/// Magnitude nodes, uniform in `q = ln(1 + M/M₀)` (0.23 apart; with 15,
/// 0.34 apart, the interpolation of `F/(μN M)` linear in `q` erred by up
/// to about 4 % of μN near saturation; the lookup now interpolates
/// `F/(μN tanh M)`, `docs/tangential-contact.md`).
const MAGNITUDE_NODES: usize = 22;
/// `M₀` \[-\].
const MAGNITUDE_KNEE: f64 = 0.25;
/// Largest tabulated magnitude (30 times the saturation creepage).
pub const MAGNITUDE_MAX: f64 = 30.0;
/// `θ` nodes over `[−π/2, π/2]` (π/16 apart).
const THETA_NODES: usize = 17;
/// `ψ` nodes over `[0, π/2]` (π/24 apart: at saturation a little spin
/// turns the force quickly).
const PSI_NODES: usize = 13;
/// `ln(b/a)` nodes over `[−ln 4, ln 4]` (a factor 2 apart; linear in
/// `ln(b/a)` between them the interpolation errs by up to about 3 % of μN).
const RATIO_NODES: usize = 5;
/// Largest tabulated axis ratio and its inverse.
pub const RATIO_MAX: f64 = 4.0;
/// The magnitude at which the first node (linear theory) is evaluated.
const LINEAR_PROBE: f64 = 1e-6;
/// Strips of the coarse grid; the fine grid has twice as many, and each
/// grid twice as many elements per strip as strips. With 5 (5 × 10 and
/// 10 × 20) the nodes erred by up to 11 % of μN where the spin is strong
/// (the grid across a wide patch too coarse), with 7 by 2 %, with 9 by
/// 0.8 % (24 samples; `docs/tangential-contact.md`, "Where the error
/// lives"). The shipped table has 9: its file takes about a quarter of an
/// hour of CPU (7's took two minutes, with 15 magnitude nodes).
const COARSE_STRIPS: usize = 9;
/// Gauss–Seidel tolerance on the traction, in units of `μ p0`.
const TOLERANCE: f64 = 1e-7;
/// Values per node: `Fx`, `Fy` over `μN M`, `Mz` over `μN a M`, slip area
/// fraction, power over `M²` (units of `(μ p0)² a²/G`).
const LANES: usize = 5;
/// File header.
const MAGIC: &[u8; 8] = b"TDKXTAB1";

const COUNTS: [usize; 4] = [MAGNITUDE_NODES, THETA_NODES, PSI_NODES, RATIO_NODES];
const STRIDES: [usize; 4] = [
    THETA_NODES * PSI_NODES * RATIO_NODES,
    PSI_NODES * RATIO_NODES,
    RATIO_NODES,
    1,
];
const NODE_COUNT: usize = MAGNITUDE_NODES * THETA_NODES * PSI_NODES * RATIO_NODES;

/// One node's lanes (three of eight unused), on 32 bytes: the two ratio
/// nodes a lookup reads at one `(M, θ, ψ)` share a cache line or two.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(32))]
struct Node([f32; 8]);

/// The shipped table's bytes.
static SHIPPED_BYTES: &[u8] = include_bytes!("kalker_exact_table.bin");

/// The tabulated exact theory.
#[derive(Debug, Clone)]
pub struct ExactTable {
    nodes: Vec<Node>,
    /// `(sin θ, cos θ)` and `(sin ψ, cos ψ)` of the direction nodes, for the
    /// linear theory the lookup interpolates around (see
    /// [`ExactTable::normalised`]).
    theta_sin_cos: [(f64, f64); THETA_NODES],
    psi_sin_cos: [(f64, f64); PSI_NODES],
    /// `M/tanh M` of the magnitude nodes (1 at the first, linear theory's):
    /// the lookup interpolates `F/(μN tanh M)` along the magnitude (see
    /// [`ExactTable::normalised`]).
    magnitude_scale: [f64; MAGNITUDE_NODES],
    /// Magnitude nodes per unit of `q`, `(MAGNITUDE_NODES − 1)/q_max`.
    magnitude_coordinate: f64,
}

/// The normalised creepages of a problem (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaturationCreepages {
    /// `X = G c² C11 ξ/(μN)`.
    pub x: f64,
    /// `Y = G c² C22 η/(μN)`.
    pub y: f64,
    /// `S = G c³ C23 φ/(μN)`.
    pub spin: f64,
}

impl SaturationCreepages {
    /// The normalised creepages of a patch.
    pub fn of(
        semi_axis_a_m: f64,
        semi_axis_b_m: f64,
        normal_force_n: f64,
        friction: f64,
        shear_modulus_pa: f64,
        coefficients: &CreepCoefficients,
        creepages: &Creepages,
    ) -> Self {
        let c2 = semi_axis_a_m * semi_axis_b_m;
        let k = shear_modulus_pa * c2 / (friction * normal_force_n);
        Self {
            x: k * coefficients.c11 * creepages.longitudinal,
            y: k * coefficients.c22 * creepages.lateral,
            spin: k * c2.sqrt() * coefficients.c23 * creepages.spin_1_per_m,
        }
    }
}

/// The exact solution for normalised creepages and axis ratio `b/a` on the
/// table's grids, extrapolated (module docs): `[Fx/(μN), Fy/(μN),
/// Mz/(μN a), slip area fraction, power / ((μ p0)² a²/G)]`.
pub fn extrapolated_solution(
    coarse: &ExactSolver,
    fine: &ExactSolver,
    coefficients: &CreepCoefficients,
    ratio_b_over_a: f64,
    c: SaturationCreepages,
) -> [f64; LANES] {
    let mut states = (coarse.rest(), fine.rest());
    extrapolated_from(coarse, fine, &mut states, coefficients, ratio_b_over_a, c)
}

/// [`extrapolated_solution`] started from `states` (and leaving the
/// solutions there).
fn extrapolated_from(
    coarse: &ExactSolver,
    fine: &ExactSolver,
    states: &mut (ExactState, ExactState),
    coefficients: &CreepCoefficients,
    ratio_b_over_a: f64,
    c: SaturationCreepages,
) -> [f64; LANES] {
    // X = (3/(2π)) C11 ξ̃ and so on (module docs of kalker_exact).
    let k = 2.0 * PI / 3.0;
    let xi = c.x * k / coefficients.c11;
    let eta = c.y * k / coefficients.c22;
    let phi = c.spin * k / (coefficients.c23 * ratio_b_over_a.sqrt());
    let mu_n = k * ratio_b_over_a;
    let value = |s: ExactSums| {
        [
            s.fx / mu_n,
            s.fy / mu_n,
            s.mz / mu_n,
            s.slip_area_fraction,
            s.power,
        ]
    };
    let c0 = value(coarse.solve_from(xi, eta, phi, TOLERANCE, &mut states.0));
    let c1 = value(fine.solve_from(xi, eta, phi, TOLERANCE, &mut states.1));
    let mut out = [0.0; LANES];
    for l in 0..LANES {
        out[l] = 2.0 * c1[l] - c0[l];
    }
    out[3] = out[3].clamp(0.0, 1.0);
    out
}

/// The two grids of the nodes for axis ratio `b/a`.
pub fn node_solvers(ratio_b_over_a: f64) -> Result<(ExactSolver, ExactSolver), ExactError> {
    let grid = |n: usize| ExactGrid::Strips {
        strips: n,
        elements_per_strip: 2 * n,
    };
    Ok((
        ExactSolver::new(ratio_b_over_a, POISSON, grid(COARSE_STRIPS))?,
        ExactSolver::new(ratio_b_over_a, POISSON, grid(2 * COARSE_STRIPS))?,
    ))
}

fn q_max() -> f64 {
    (MAGNITUDE_MAX / MAGNITUDE_KNEE).ln_1p()
}

/// The axis ratio of ratio node `i`.
fn node_ratio(i: usize) -> f64 {
    (RATIO_MAX.ln() * (2.0 * i as f64 / (RATIO_NODES - 1) as f64 - 1.0)).exp()
}

/// The planar creepage's direction `θ` of direction node `it`.
fn node_theta(it: usize) -> f64 {
    -FRAC_PI_2 + PI * it as f64 / (THETA_NODES - 1) as f64
}

/// The spin angle `ψ` of direction node `ip`.
fn node_psi(ip: usize) -> f64 {
    FRAC_PI_2 * ip as f64 / (PSI_NODES - 1) as f64
}

/// The normalised creepages of node `(magnitude, θ, ψ)`, and its magnitude.
fn node_creepages(im: usize, it: usize, ip: usize) -> (SaturationCreepages, f64) {
    let m = if im == 0 {
        LINEAR_PROBE
    } else {
        MAGNITUDE_KNEE * (q_max() * im as f64 / (MAGNITUDE_NODES - 1) as f64).exp_m1()
    };
    let (st, ct) = node_theta(it).sin_cos();
    let (sp, cp) = node_psi(ip).sin_cos();
    (
        SaturationCreepages {
            x: m * cp * ct,
            y: m * cp * st,
            spin: m * sp,
        },
        m,
    )
}

/// The stored lanes of the magnitude nodes of direction `(θ, ψ)` node
/// `(it, ip)` at ratio node `ir`, solved in order of magnitude, each from the
/// previous solution scaled (a node's value is its chain's, so it depends on
/// its indices only).
fn chain_values(
    it: usize,
    ip: usize,
    ir: usize,
    solvers: &(ExactSolver, ExactSolver),
    coefficients: &CreepCoefficients,
) -> [[f32; LANES]; MAGNITUDE_NODES] {
    let mut out = [[0.0f32; LANES]; MAGNITUDE_NODES];
    let mut states = (solvers.0.rest(), solvers.1.rest());
    let mut previous = 0.0;
    for (im, lanes) in out.iter_mut().enumerate() {
        let (c, m) = node_creepages(im, it, ip);
        if previous > 0.0 {
            states.0.scale(&solvers.0, m / previous);
            states.1.scale(&solvers.1, m / previous);
        }
        previous = m;
        let v = extrapolated_from(
            &solvers.0,
            &solvers.1,
            &mut states,
            coefficients,
            node_ratio(ir),
            c,
        );
        let slip_and_power = if im == 0 {
            // No element slips at the probe: the limits are zero.
            [0.0, 0.0]
        } else {
            [v[3], v[4] / (m * m)]
        };
        // The force in the frame of the planar creepage's direction θ: near
        // saturation it is nearly along −θ whatever θ, so that interpolation
        // in θ sees smooth components, not cos θ and sin θ.
        let (st, ct) = node_theta(it).sin_cos();
        *lanes = [
            ((v[0] * ct + v[1] * st) / m) as f32,
            ((v[1] * ct - v[0] * st) / m) as f32,
            (v[2] / m) as f32,
            slip_and_power[0] as f32,
            slip_and_power[1] as f32,
        ];
    }
    out
}

/// The solvers and coefficients of ratio node `ir`.
fn ratio_node_setup(
    ir: usize,
) -> Result<((ExactSolver, ExactSolver), CreepCoefficients), ExactError> {
    let r = node_ratio(ir);
    let solvers = node_solvers(r)?;
    let coefficients = creep_coefficients(1.0 / r, POISSON).map_err(|_| ExactError::Input {
        what: "b/a",
        value: r,
        allowed: "must be finite and > 0",
    })?;
    Ok((solvers, coefficients))
}

/// Nodes computed by one thread: flat index and lanes.
type NodeValues = Vec<(usize, [f32; LANES])>;

/// Computes every node (on `threads` threads) and returns the table file's
/// bytes. Deterministic: each node depends on its indices only. The threads
/// share the direction chains of every axis ratio round-robin (by ratio
/// alone, five ratios kept one of two threads idle for a third of the time).
pub fn build_table_file(threads: usize) -> Result<Vec<u8>, ExactError> {
    let mut values = vec![[0.0f32; LANES]; NODE_COUNT];
    let threads = threads.max(1);
    let setups = (0..RATIO_NODES)
        .map(ratio_node_setup)
        .collect::<Result<Vec<_>, _>>()?;
    let chains: Vec<(usize, usize, usize)> = (0..RATIO_NODES)
        .flat_map(|ir| {
            (0..THETA_NODES).flat_map(move |it| (0..PSI_NODES).map(move |ip| (it, ip, ir)))
        })
        .collect();
    let results: Vec<NodeValues> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let (chains, setups) = (&chains, &setups);
                s.spawn(move || {
                    let mut out = Vec::new();
                    for &(it, ip, ir) in chains.iter().skip(t).step_by(threads) {
                        let (solvers, coefficients) = &setups[ir];
                        let chain = chain_values(it, ip, ir, solvers, coefficients);
                        for (im, v) in chain.into_iter().enumerate() {
                            let flat = im * STRIDES[0] + it * STRIDES[1] + ip * STRIDES[2] + ir;
                            out.push((flat, v));
                        }
                    }
                    out
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    for r in results {
        for (flat, v) in r {
            values[flat] = v;
        }
    }
    let mut bytes = Vec::with_capacity(64 + NODE_COUNT * LANES * 4);
    bytes.extend_from_slice(MAGIC);
    for c in COUNTS {
        bytes.extend_from_slice(&(c as u32).to_le_bytes());
    }
    bytes.extend_from_slice(&(LANES as u32).to_le_bytes());
    for v in [POISSON, MAGNITUDE_KNEE, MAGNITUDE_MAX, RATIO_MAX] {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    for node in &values {
        for v in node {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    Ok(bytes)
}

/// The planar and total magnitudes of reduced creepages (`X ≥ 0`, `S ≥ 0`).
#[derive(Clone, Copy, Debug)]
struct Polar {
    /// `√(X² + Y²)`.
    planar: f64,
    /// `√(X² + Y² + S²)`.
    magnitude: f64,
}

impl Polar {
    /// Square roots of sums of squares, not libm's `hypot` (two calls in a
    /// chain, 14 % of the lookup's time in `perf record` of the bench): the
    /// two roots run side by side. `hypot` only where a square overflows
    /// (creepages beyond 1e150 saturation creepages, a patch with next to
    /// no load), so that such a patch still saturates rather than leaves
    /// the table; non-finite input stays non-finite.
    #[inline(always)]
    fn of(x: f64, y: f64, spin: f64) -> Self {
        let planar_squared = x * x + y * y;
        let squared = planar_squared + spin * spin;
        if squared.is_finite() {
            Self {
                planar: planar_squared.sqrt(),
                magnitude: squared.sqrt(),
            }
        } else {
            let planar = x.hypot(y);
            Self {
                planar,
                magnitude: planar.hypot(spin),
            }
        }
    }
}

/// The `θ` axis's coordinate (node units) of reduced creepages `X ≥ 0`.
#[inline(always)]
fn theta_coordinate(y: f64, x: f64) -> f64 {
    (angle::atan2_right_half(y, x) + FRAC_PI_2) / PI * (THETA_NODES - 1) as f64
}

/// The `ψ` axis's coordinate (node units) of reduced creepages `S ≥ 0`.
#[inline(always)]
fn psi_coordinate(spin: f64, planar: f64) -> f64 {
    angle::atan2_nonnegative(spin, planar) / FRAC_PI_2 * (PSI_NODES - 1) as f64
}

impl ExactTable {
    /// The table in `bytes` (a file of [`build_table_file`]); `None` when
    /// its header is not this build's layout.
    pub fn parse(bytes: &[u8]) -> Option<Self> {
        let header = 8 + 5 * 4 + 4 * 8;
        if bytes.len() != header + NODE_COUNT * LANES * 4 || &bytes[..8] != MAGIC {
            return None;
        }
        let u32_at =
            |o: usize| u32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
        let f64_at = |o: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[o..o + 8]);
            f64::from_le_bytes(b)
        };
        for (d, &c) in COUNTS.iter().enumerate() {
            if u32_at(8 + 4 * d) as usize != c {
                return None;
            }
        }
        if u32_at(24) as usize != LANES {
            return None;
        }
        let floats = [POISSON, MAGNITUDE_KNEE, MAGNITUDE_MAX, RATIO_MAX];
        for (k, &v) in floats.iter().enumerate() {
            if f64_at(28 + 8 * k) != v {
                return None;
            }
        }
        let data = &bytes[header..];
        let nodes = (0..NODE_COUNT)
            .map(|i| {
                let mut node = [0.0f32; 8];
                for (l, v) in node.iter_mut().take(LANES).enumerate() {
                    let o = (i * LANES + l) * 4;
                    *v = f32::from_le_bytes([data[o], data[o + 1], data[o + 2], data[o + 3]]);
                }
                Node(node)
            })
            .collect();
        Some(Self {
            nodes,
            theta_sin_cos: std::array::from_fn(|i| node_theta(i).sin_cos()),
            psi_sin_cos: std::array::from_fn(|i| node_psi(i).sin_cos()),
            magnitude_scale: std::array::from_fn(|im| {
                if im == 0 {
                    1.0
                } else {
                    let m = node_creepages(im, 0, 0).1;
                    m / m.tanh()
                }
            }),
            magnitude_coordinate: (MAGNITUDE_NODES - 1) as f64 / q_max(),
        })
    }

    /// The table shipped with trackdyn (parsed once); `None` if the shipped
    /// file does not match this build (a test guards against it).
    pub fn shipped() -> Option<&'static Self> {
        static TABLE: OnceLock<Option<ExactTable>> = OnceLock::new();
        TABLE.get_or_init(|| Self::parse(SHIPPED_BYTES)).as_ref()
    }

    /// The stored values of node `flat`.
    #[cfg(test)]
    fn node(&self, flat: usize) -> [f32; 8] {
        self.nodes[flat].0
    }

    /// `[Fx/(μN), Fy/(μN), Mz/(μN a), slip area fraction, power/((μp0)²a²/G)]`
    /// by interpolation; `None` outside the axis-ratio range (non-finite
    /// input included).
    #[inline(always)]
    pub fn normalised(&self, c: SaturationCreepages, ratio_b_over_a: f64) -> Option<[f64; LANES]> {
        // Reduced to X ≥ 0, S ≥ 0, as the table holds them.
        let super::fastsim::SymmetryReduced {
            x,
            y,
            spin,
            all,
            fx_sign,
        } = super::fastsim::reduced_by_symmetry(c.x, c.y, c.spin);
        let Polar {
            planar,
            magnitude: m,
        } = Polar::of(x, y, spin);
        let ln_r = ratio_b_over_a.ln();
        if !(m.is_finite() && ln_r.abs() <= RATIO_MAX.ln()) {
            return None;
        }
        if m == 0.0 {
            return Some([0.0; LANES]);
        }
        let m_node = m.min(MAGNITUDE_MAX);
        let coords = [
            // q = ln(1 + M/M₀) by `ln`, not libm's `log1p` (5–8 % of the
            // lookup's time in profiles of the bench): `1 + M/M₀` rounds by
            // 1e-16, 1e-16 of a magnitude cell.
            (1.0 + m_node / MAGNITUDE_KNEE).ln() * self.magnitude_coordinate,
            theta_coordinate(y, x),
            psi_coordinate(spin, planar),
            (ln_r / RATIO_MAX.ln() + 1.0) * 0.5 * (RATIO_NODES - 1) as f64,
        ];
        // Cubic (Catmull–Rom) along the two directions, linear along the
        // magnitude and the axis ratio: the lookup's derivative is then
        // continuous across the nodes of θ and ψ, where the creepage's
        // direction turns quickly while the static equilibrium's
        // finite-difference Newton searches. Multilinear, the slope jumped
        // at every node by the difference of the neighbouring cells' slopes,
        // and Newton chattered at 1–3 N on three starts of the coupled runs
        // (docs, "The exact table in runs"). Cubic along M too, the curve's
        // start (flange patches near saturation, where the magnitude cells
        // are wide) stalled instead; b/a hardly changes while Newton
        // searches.
        let at = |d: usize| coords[d].clamp(0.0, (COUNTS[d] - 1) as f64);
        let (a0, a1, a2, a3) = (
            AxisWeights::linear(at(0), MAGNITUDE_NODES),
            AxisWeights::catmull_rom(at(1), THETA_NODES, true),
            AxisWeights::catmull_rom(at(2), PSI_NODES, false),
            AxisWeights::linear(at(3), RATIO_NODES),
        );
        // Along the magnitude the lookup interpolates `F/(μN tanh M)`, not
        // the stored `F/(μN M)`: each magnitude node's weight is scaled by
        // its `M/tanh M` over the query's. Where the patch slips, `F/(μN M)`
        // goes as `1/M ∝ e^{−q}`, whose linear interpolation in `q` erred
        // by `h²/8` of itself (1.4 % of μN mid-cell at 0.34 apart), while
        // `F/(μN tanh M)` tends to a constant there and to linear theory at
        // small M. The moment and the power (over `M²`, which goes as `1/M`
        // at full slip too) are scaled alike; the slip area fraction, which
        // tends to 1, is not.
        let tanh_over_m = m_node.tanh() / m_node;
        // Each magnitude node's interpolation over the other axes, both
        // magnitude nodes in one pass (`STRIDES[0]` apart).
        let (i0, i0_next) = (a0.nodes[0], a0.nodes[1]);
        let (w0, w0_next) = (a0.weights[0], a0.weights[1]);
        let nodes = &self.nodes[i0 * STRIDES[0]..(i0 + 2) * STRIDES[0]];
        let CornerSums {
            part,
            part_next,
            power_parts,
        } = corner_sums(nodes, &a1, &a2, &a3);
        let ws = w0 * self.magnitude_scale[i0] * tanh_over_m;
        let ws_next = w0_next * self.magnitude_scale[i0_next] * tanh_over_m;
        // The sum of the scaled magnitude weights: what linear theory,
        // held by every magnitude node alike, is multiplied by. Each sum
        // here starts at +0 (`0.0 +`), as the lookup's sums did before
        // (a −0 term then gives +0): the same results to the bit.
        let scaled_sum = 0.0 + ws + ws_next;
        let acc = [
            0.0 + ws * part[0] + ws_next * part_next[0],
            0.0 + ws * part[1] + ws_next * part_next[1],
            0.0 + ws * part[2] + ws_next * part_next[2],
            0.0 + w0 * part[3] + w0_next * part_next[3],
            0.0 + ws * power_parts[0] + ws_next * power_parts[1],
        ];
        // At small creepage the nodes hold linear theory, −(X, Y + S)/M (to
        // the node grids' error). Linear
        // theory in the creepage's frame, −(cos ψ + sin ψ sin θ) along and
        // −sin ψ cos θ across, is interpolated as the nodes are and replaced
        // by its value at the query: so the lookup interpolates the nodes'
        // departure from linear theory only, and is as smooth as linear
        // theory where the creepage is small and its direction turns quickly
        // (at a static equilibrium), not piecewise linear in the direction.
        let (ct, st) = if planar > 0.0 {
            (x / planar, y / planar)
        } else {
            (1.0, 0.0)
        };
        let (cp, sp) = (planar / m, spin / m);
        // sin θ is even in the θ axis's mirror, cos θ odd (ψ has none).
        let (st_nodes, ct_nodes) = a1.mix(&self.theta_sin_cos);
        let (sp_nodes, cp_nodes) = a2.mix(&self.psi_sin_cos);
        // Only where linear theory holds: saturating, the nodes depart from
        // it by about itself, and its interpolation error (0.5 % of it, the
        // θ spacing) would come back times M. The weight keeps that error
        // below 0.1 % of μN at any M.
        let linear = 1.0 / (1.0 + (m / MAGNITUDE_KNEE).powi(2));
        let along =
            acc[0] + linear * (scaled_sum * (cp_nodes + sp_nodes * st_nodes) - (cp + sp * st));
        let across = acc[1] + linear * (scaled_sum * sp_nodes * ct_nodes - sp * ct);
        // Back from the creepage's frame (see `chain_values`).
        let fx = along * ct - across * st;
        let fy = along * st + across * ct;
        // Past the last node the forces stay, the power grows with M.
        let power = m_node * m * acc[4];
        Some([
            all * fx_sign * m_node * fx,
            all * m_node * fy,
            all * m_node * acc[2],
            // The cubic may overshoot a node by a little.
            acc[3].clamp(0.0, 1.0),
            power.max(0.0),
        ])
    }

    /// Creep forces on the wheel of a Hertzian patch of steel; `None` outside
    /// the table (axis ratio beyond [`RATIO_MAX`], non-finite input).
    #[allow(clippy::too_many_arguments)]
    pub fn creep_forces(
        &self,
        semi_axis_a_m: f64,
        semi_axis_b_m: f64,
        normal_force_n: f64,
        friction: f64,
        shear_modulus_pa: f64,
        coefficients: &CreepCoefficients,
        creepages: &Creepages,
    ) -> Option<CreepForces> {
        let (a, b, n, mu, g) = (
            semi_axis_a_m,
            semi_axis_b_m,
            normal_force_n,
            friction,
            shear_modulus_pa,
        );
        if !all_positive_and_finite([a, b, n, mu, g]) {
            return Some(CreepForces::default());
        }
        self.creep_forces_of_valid(a, b, b / a, n, mu, g, coefficients, creepages)
    }

    /// [`ExactTable::creep_forces`] of inputs already checked positive and
    /// finite, `ratio_b_over_a` being `b / a`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn creep_forces_of_valid(
        &self,
        a: f64,
        b: f64,
        ratio_b_over_a: f64,
        n: f64,
        mu: f64,
        g: f64,
        coefficients: &CreepCoefficients,
        creepages: &Creepages,
    ) -> Option<CreepForces> {
        let c = SaturationCreepages::of(a, b, n, mu, g, coefficients, creepages);
        // The power's scale before the lookup, so that its divisions run
        // while the lookup does (the same operations as after it).
        let traction = mu * 3.0 * n / (2.0 * PI * a * b);
        let power_scale = traction * traction * a * a / g;
        let v = self.normalised(c, ratio_b_over_a)?;
        let mu_n = mu * n;
        Some(CreepForces {
            longitudinal_force_n: mu_n * v[0],
            lateral_force_n: mu_n * v[1],
            spin_moment_nm: mu_n * a * v[2],
            slip_area_fraction: v[3],
            frictional_power_per_speed_n: power_scale * v[4],
        })
    }
}

/// Lanes 0–3 of the two magnitude nodes' interpolations over `θ`, `ψ` and
/// `b/a` (`part`, `part_next`) and lane 4 of both (`power_parts`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct CornerSums {
    part: [f64; 4],
    part_next: [f64; 4],
    power_parts: [f64; 2],
}

/// The interpolation over `θ` (`a1`), `ψ` (`a2`) and `b/a` (`a3`) of the
/// magnitude node at the start of `nodes` and of the next (`STRIDES[0]`
/// further; `nodes` holds both). Every lane of both sums its 32 nodes in
/// one order, θ's terms outermost, then ψ's, then b/a's, each node weighted
/// by `(w1 w2) w3` (lane 1, the force across the creepage's direction, odd
/// in the θ axis's mirror, by `(w1_odd w2) w3`), from +0: the arithmetic
/// of the lookup before (one magnitude node at a time, `w1 w2 w3` per
/// node), so its results to the bit. The axes' ends are padded with terms
/// of zero weight, each adding ±0 to a lane's sum, which is never −0 (it
/// starts at +0) and so does not change. With AVX the four lanes 0–3 of a
/// node take one vector of each operation (the same roundings, lane by
/// lane: no fused multiply–add); without, [`corner_sums_scalar`].
#[inline(always)]
fn corner_sums(nodes: &[Node], a1: &AxisWeights, a2: &AxisWeights, a3: &AxisWeights) -> CornerSums {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX (checked just above).
        return unsafe { corner_sums_avx(nodes, a1, a2, a3) };
    }
    corner_sums_scalar(nodes, a1, a2, a3)
}

/// [`corner_sums`] one lane at a time.
#[allow(clippy::needless_range_loop)]
fn corner_sums_scalar(
    nodes: &[Node],
    a1: &AxisWeights,
    a2: &AxisWeights,
    a3: &AxisWeights,
) -> CornerSums {
    let mut parts = [[0.0f64; 4]; 2];
    let mut power_parts = [0.0f64; 2];
    for j1 in 0..4 {
        for j2 in 0..4 {
            let w12 = a1.weights[j1] * a2.weights[j2];
            let w12_odd = a1.odd[j1] * a2.weights[j2];
            for j3 in 0..2 {
                let o = a1.nodes[j1] * STRIDES[1] + a2.nodes[j2] * STRIDES[2] + a3.nodes[j3];
                let w3 = a3.weights[j3];
                let w = [w12 * w3, w12_odd * w3, w12 * w3, w12 * w3];
                for (m, part) in parts.iter_mut().enumerate() {
                    let n = &nodes[o + m * STRIDES[0]].0;
                    for l in 0..4 {
                        part[l] += w[l] * f64::from(n[l]);
                    }
                    power_parts[m] += w[0] * f64::from(n[4]);
                }
            }
        }
    }
    CornerSums {
        part: parts[0],
        part_next: parts[1],
        power_parts,
    }
}

/// [`corner_sums`] with AVX: a node's lanes 0–3 widened to `f64` in one
/// vector, each lane's product and sum rounded as the scalar one's.
///
/// # Safety
///
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[allow(clippy::needless_range_loop)]
#[inline]
unsafe fn corner_sums_avx(
    nodes: &[Node],
    a1: &AxisWeights,
    a2: &AxisWeights,
    a3: &AxisWeights,
) -> CornerSums {
    use std::arch::x86_64::*;
    // Every node read is inside `nodes`: the offsets below are at most
    // (THETA_NODES − 1) STRIDES[1] + (PSI_NODES − 1) STRIDES[2]
    // + RATIO_NODES − 1 + STRIDES[0] = 2 STRIDES[0] − 1.
    assert!(
        nodes.len() == 2 * STRIDES[0]
            && a1.nodes.iter().all(|&i| i < THETA_NODES)
            && a2.nodes.iter().all(|&i| i < PSI_NODES)
            && a3.nodes[0] + 1 < RATIO_NODES
            && a3.nodes[1] == a3.nodes[0] + 1,
        "lookup indices out of the table"
    );
    let base = nodes.as_ptr();
    let w3 = [_mm256_set1_pd(a3.weights[0]), _mm256_set1_pd(a3.weights[1])];
    let (mut part, mut part_next) = (_mm256_setzero_pd(), _mm256_setzero_pd());
    let mut power_parts = _mm_setzero_pd();
    for j1 in 0..4 {
        for j2 in 0..4 {
            let w12 = a1.weights[j1] * a2.weights[j2];
            let w12_odd = a1.odd[j1] * a2.weights[j2];
            // Lanes 0–3 (`_mm256_set_pd` takes them highest first).
            let w12 = _mm256_set_pd(w12, w12, w12_odd, w12);
            let o = a1.nodes[j1] * STRIDES[1] + a2.nodes[j2] * STRIDES[2] + a3.nodes[0];
            for k in 0..2 {
                let w = _mm256_mul_pd(w12, w3[k]);
                // SAFETY: `o + k` and `o + k + STRIDES[0]` are nodes of
                // `nodes` (asserted above), each eight `f32`, 32-byte
                // aligned (`Node`).
                let (lanes, lanes_next, power, power_next) = unsafe {
                    let n = base.add(o + k).cast::<f32>();
                    let n_next = base.add(o + k + STRIDES[0]).cast::<f32>();
                    (
                        _mm_load_ps(n),
                        _mm_load_ps(n_next),
                        _mm_load_ss(n.add(4)),
                        _mm_load_ss(n_next.add(4)),
                    )
                };
                part = _mm256_add_pd(part, _mm256_mul_pd(w, _mm256_cvtps_pd(lanes)));
                part_next = _mm256_add_pd(part_next, _mm256_mul_pd(w, _mm256_cvtps_pd(lanes_next)));
                // Lane 4 of both, weighted as lane 0.
                let w_power = _mm_movedup_pd(_mm256_castpd256_pd128(w));
                let powers = _mm_cvtps_pd(_mm_unpacklo_ps(power, power_next));
                power_parts = _mm_add_pd(power_parts, _mm_mul_pd(w_power, powers));
            }
        }
    }
    let mut out = CornerSums {
        part: [0.0; 4],
        part_next: [0.0; 4],
        power_parts: [0.0; 2],
    };
    // SAFETY: each store writes one array of its vector's size.
    unsafe {
        _mm256_storeu_pd(out.part.as_mut_ptr(), part);
        _mm256_storeu_pd(out.part_next.as_mut_ptr(), part_next);
        _mm_storeu_pd(out.power_parts.as_mut_ptr(), power_parts);
    }
    out
}

/// The node at or below coordinate `c` (in `[0, count − 1]`, as the lookup
/// clamps it), `c as usize`: through `i32`, whose conversion takes ten
/// instructions where `usize`'s takes eighteen (it handles values beyond
/// `i64`'s range); the same index for every `c` in the axis's range (and 0
/// for NaN, as `as usize` gives).
#[inline(always)]
fn node_below(c: f64) -> usize {
    c as i32 as usize
}

/// The nodes and weights of one axis of the lookup at coordinate `c`
/// (in node units, within `[0, count − 1]`): four terms (two along a linear
/// axis), in the order of their nodes; where a cubic axis's end leaves
/// three, the fourth is the third's node with zero weight.
#[derive(Debug, Clone, Copy)]
struct AxisWeights {
    nodes: [usize; 4],
    weights: [f64; 4],
    /// The weights for the lanes odd in the axis's mirror (the force
    /// across the creepage's direction at the `θ` axis's ends): equal to
    /// `weights` but where a mirrored ghost node is folded in.
    odd: [f64; 4],
}

impl AxisWeights {
    /// The interpolation over this axis of `(sin, cos)` pairs held at its
    /// nodes, the sines by the weights, the cosines by the odd weights: all
    /// four terms, the padding's zero weights adding ±0 (see
    /// [`corner_sums`]), each sum from +0 in the terms' order.
    #[inline(always)]
    fn mix<const N: usize>(&self, pairs: &[(f64, f64); N]) -> (f64, f64) {
        let (mut s, mut c) = (0.0, 0.0);
        for k in 0..4 {
            let (sin, cos) = pairs[self.nodes[k]];
            s += self.weights[k] * sin;
            c += self.odd[k] * cos;
        }
        (s, c)
    }

    /// Linear between the two nodes about `c` (terms 2 and 3 unused).
    #[inline(always)]
    fn linear(c: f64, count: usize) -> Self {
        let i = node_below(c).min(count - 2);
        let f = c - i as f64;
        let weights = [1.0 - f, f, 0.0, 0.0];
        Self {
            nodes: [i, i + 1, i + 1, i + 1],
            weights,
            odd: weights,
        }
    }

    /// Catmull–Rom: C¹ across the nodes, exact for quadratics. Beyond the
    /// axis's ends the missing neighbour is, with `mirror`, the axis's
    /// mirror image of the node next to the end (the `θ` axis ends where
    /// `X` changes sign, and the lookup folds `X < 0` onto `X > 0`: so the
    /// lookup stays C¹ where the longitudinal creepage crosses zero, the
    /// lanes odd in that mirror taking the ghost's weight negated); else the
    /// linear extrapolation of the last two nodes (`2 p₀ − p₁`).
    #[inline(always)]
    fn catmull_rom(c: f64, count: usize, mirror: bool) -> Self {
        let i = node_below(c).min(count - 2);
        let t = c - i as f64;
        let (t2, t3) = (t * t, t * t * t);
        let w = [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ];
        // Weights on nodes i − 1 … i + 2, folded onto the axis at its ends.
        let (mut on, mut odd) = (w, w);
        if i == 0 {
            if mirror {
                // Node −1 is node 1 mirrored.
                on[2] += on[0];
                odd[2] -= odd[0];
            } else {
                on[1] += 2.0 * on[0];
                on[2] -= on[0];
                odd[1] += 2.0 * odd[0];
                odd[2] -= odd[0];
            }
            Self {
                nodes: [0, 1, 2, 2],
                weights: [on[1], on[2], on[3], 0.0],
                odd: [odd[1], odd[2], odd[3], 0.0],
            }
        } else if i + 2 > count - 1 {
            if mirror {
                // Node `count` is node `count − 2` mirrored.
                on[1] += on[3];
                odd[1] -= odd[3];
            } else {
                on[2] += 2.0 * on[3];
                on[1] -= on[3];
                odd[2] += 2.0 * odd[3];
                odd[1] -= odd[3];
            }
            Self {
                nodes: [i - 1, i, i + 1, i + 1],
                weights: [on[0], on[1], on[2], 0.0],
                odd: [odd[0], odd[1], odd[2], 0.0],
            }
        } else {
            Self {
                nodes: [i - 1, i, i + 1, i + 2],
                weights: w,
                odd: w,
            }
        }
    }
}

/// Whether every one of `values` is finite and > 0 (`v.is_finite() && v >
/// 0.0` of each): `v − v` is 0 for a finite `v` and NaN for an infinite or
/// NaN one, so the sum of the five is 0 only when all are finite. Written so
/// because the compiler turns `is_finite() && > 0` into about eighteen
/// integer instructions a value (90 for the five, checked twice a lookup);
/// this is 33.
#[inline(always)]
// `v − v` on purpose (above): 0 or NaN, never folded away for floats.
#[allow(clippy::eq_op)]
fn all_positive_and_finite(values: [f64; 5]) -> bool {
    let finite = values.iter().fold(0.0, |s, v| s + (v - v)) == 0.0;
    values.iter().fold(finite, |all, &v| all & (v > 0.0))
}

/// Creep forces on the wheel of a Hertzian patch of steel by exact theory:
/// from the shipped table inside its axis ratios, and beyond them the table
/// at the nearest tabulated ratio carried on by FASTSIM's change from that
/// ratio (`fastsim(a, b, coefficients, creepages)`, the caller's FASTSIM);
/// `None` when `material` is not of the table's Poisson's ratio or the
/// table does not parse (the caller's FASTSIM answers).
///
/// Beyond the table the normalised creepages `(X, Y, S)` are kept and the
/// ellipse changed to the edge ratio `r_e` at the same `c² = ab`:
/// `F = T(r_e) + FASTSIM(r) − FASTSIM(r_e)`, the moment and the power scaled
/// from `a_e` to `a` as the table normalises them, the planar force held
/// within `μN`. So the forces are continuous in `b/a` at the table's edge
/// (a plain switch to FASTSIM there jumped by FASTSIM's error, several per
/// cent of μN, which stalled the static equilibrium of a flange contact
/// whose ellipse crosses `b/a = 1/4`), and follow FASTSIM's trend further
/// out; at small creepage both FASTSIM terms are linear theory, so the
/// result is linear theory at any ratio.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn creep_forces_of_steel(
    semi_axis_a_m: f64,
    semi_axis_b_m: f64,
    normal_force_n: f64,
    friction: f64,
    material: &CombinedMaterial,
    coefficients: &CreepCoefficients,
    creepages: &Creepages,
    mut fastsim: impl FnMut(f64, f64, &CreepCoefficients, &Creepages) -> CreepForces,
) -> Option<CreepForces> {
    if (material.poisson_ratio - POISSON).abs() > 1e-9 {
        return None;
    }
    let table = ExactTable::shipped()?;
    let (a, b, n, mu, g) = (
        semi_axis_a_m,
        semi_axis_b_m,
        normal_force_n,
        friction,
        material.shear_modulus_pa,
    );
    if !all_positive_and_finite([a, b, n, mu, g]) {
        return Some(CreepForces::default());
    }
    let ratio = b / a;
    let edge = ratio.clamp(1.0 / RATIO_MAX, RATIO_MAX);
    if edge == ratio {
        return table.creep_forces_of_valid(a, b, ratio, n, mu, g, coefficients, creepages);
    }
    // The ellipse of the edge ratio with the same c² (so the same p0).
    let c2 = a * b;
    let (a_e, b_e) = ((c2 / edge).sqrt(), (c2 * edge).sqrt());
    let coefficients_e = creep_coefficients(a_e / b_e, POISSON).ok()?;
    let c = SaturationCreepages::of(a, b, n, mu, g, coefficients, creepages);
    let k = g * c2 / (mu * n);
    let creepages_e = Creepages {
        longitudinal: c.x / (k * coefficients_e.c11),
        lateral: c.y / (k * coefficients_e.c22),
        spin_1_per_m: c.spin / (k * c2.sqrt() * coefficients_e.c23),
    };
    let t = table.creep_forces(a_e, b_e, n, mu, g, &coefficients_e, &creepages_e)?;
    let f = fastsim(a, b, coefficients, creepages);
    let f_e = fastsim(a_e, b_e, &coefficients_e, &creepages_e);
    let s = a / a_e;
    let mut fx = t.longitudinal_force_n + f.longitudinal_force_n - f_e.longitudinal_force_n;
    let mut fy = t.lateral_force_n + f.lateral_force_n - f_e.lateral_force_n;
    let planar = fx.hypot(fy);
    if planar > mu * n {
        fx *= mu * n / planar;
        fy *= mu * n / planar;
    }
    Some(CreepForces {
        longitudinal_force_n: fx,
        lateral_force_n: fy,
        spin_moment_nm: s * t.spin_moment_nm + f.spin_moment_nm - s * f_e.spin_moment_nm,
        slip_area_fraction: (t.slip_area_fraction + f.slip_area_fraction - f_e.slip_area_fraction)
            .clamp(0.0, 1.0),
        frictional_power_per_speed_n: (s * s * t.frictional_power_per_speed_n
            + f.frictional_power_per_speed_n
            - s * s * f_e.frictional_power_per_speed_n)
            .max(0.0),
    })
}

mod angle;
#[cfg(test)]
mod tests;
