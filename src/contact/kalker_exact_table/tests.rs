use super::*;
use crate::contact::fastsim::{fastsim, FastsimGrid, FastsimInput, Flexibilities, TractionBound};

/// A deterministic sequence in [0, 1) (a 64-bit LCG, Knuth's MMIX
/// constants): reproducible samples.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The target for the shipped table's force error against exact
/// theory over the sample below, as a fraction of μN: the largest error
/// stays below 2 % (measured 1.33 %; nodes on 9 × 18 / 18 × 36 strips,
/// 22 magnitudes, the lookup interpolating `F/(μN tanh M)` along the
/// magnitude). The rms is bounded with a margin over its measured
/// 0.49 % so that a regression shows. The table of nodes on 7 × 14 /
/// 14 × 28 strips, 15 magnitudes, erred by 2.08 % / 0.70 % against the
/// earlier reference (below), that on 5 × 10 / 10 × 20 by 10.3 % / 2.45 %
/// (`docs/tangential-contact.md`, "Where the error lives").
const MAX_ERROR: f64 = 0.02;
const RMS_ERROR: f64 = 0.006;

/// Scale of the reference's grids: exact theory extrapolated (as the nodes
/// are) from `reference_solvers(r, REFERENCE_SCALE)`, strips in proportion
/// to `√(b/a)` and elements per strip to `1/√(b/a)`, 1800 elements on the
/// fine grid at any b/a (as the earlier reference, 15 × 30 / 30 × 60).
/// That earlier reference's elements were `2 b/a` times wider than long,
/// eight at b/a = 4, and across a wide patch at strong spin its value
/// moved by ±1.5 % of μN from one strip count to the next; these are
/// twice as wide as long at every b/a. Converged enough: on the 24
/// samples it differs from the same layout on grids 4/3 finer (scale 20,
/// 3200 elements) by at most 0.44 % of μN (at b/a 1.16; 0.06 % at the
/// table's worst sample), the earlier reference by up to 0.58 % (test
/// `the_reference_is_converged`, ignored: 11 minutes); so the table's
/// 1.33 % is below 2 % with the reference's own error added.
const REFERENCE_SCALE: usize = 15;

/// The coarse and fine solvers of the reference at scale `n` for axis
/// ratio `r` = b/a: strips `round(n √r)` by `2 round(n/√r)` elements, and
/// twice as many of each on the fine grid (so the extrapolation
/// `2 F(fine) − F(coarse)` removes the first-order error in both
/// directions).
fn reference_solvers(r: f64, n: usize) -> (ExactSolver, ExactSolver) {
    let strips = ((n as f64 * r.sqrt()).round() as usize).max(2);
    let elements = 2 * ((n as f64 / r.sqrt()).round() as usize).max(1);
    let grid = |k: usize| ExactGrid::Strips {
        strips: k * strips,
        elements_per_strip: k * elements,
    };
    (
        ExactSolver::new(r, POISSON, grid(1)).unwrap(),
        ExactSolver::new(r, POISSON, grid(2)).unwrap(),
    )
}

/// The samples of `the_table_against_exact_theory`: `count` axis ratios
/// b/a from 1/4 to 4 and normalised creepages of magnitude 1 % to 20 times
/// saturation in all directions, from a deterministic sequence.
fn samples(count: usize) -> Vec<(f64, SaturationCreepages)> {
    let mut rng = Lcg(19);
    (0..count)
        .map(|_| {
            let r = (0.25f64.ln() + rng.next() * 16f64.ln()).exp();
            let m = (0.01f64.ln() + rng.next() * 2000f64.ln()).exp();
            let z = 2.0 * rng.next() - 1.0;
            let lon = 2.0 * PI * rng.next();
            let h = (1.0 - z * z).sqrt();
            let c = SaturationCreepages {
                x: m * h * lon.cos(),
                y: m * h * lon.sin(),
                spin: m * z,
            };
            (r, c)
        })
        .collect()
}

/// The reference of the samples (`Fx/(μN)`, `Fy/(μN)`) at scale `n`, on two
/// threads.
fn reference_forces(samples: &[(f64, SaturationCreepages)], n: usize) -> Vec<[f64; 2]> {
    let solve = |&(r, c): &(f64, SaturationCreepages)| {
        let coefficients = creep_coefficients(1.0 / r, POISSON).unwrap();
        let (coarse, fine) = reference_solvers(r, n);
        let v = extrapolated_solution(&coarse, &fine, &coefficients, r, c);
        [v[0], v[1]]
    };
    let half = samples.len() / 2;
    std::thread::scope(|s| {
        let second = s.spawn(|| samples[half..].iter().map(solve).collect::<Vec<_>>());
        let mut out: Vec<_> = samples[..half].iter().map(solve).collect();
        out.extend(second.join().unwrap());
        out
    })
}

#[test]
fn the_shipped_table_is_this_builds() {
    assert!(
        ExactTable::shipped().is_some(),
        "regenerate: trackdyn exact-table --out src/contact/kalker_exact_table.bin"
    );
}

/// The shipped nodes are what the solver computes now (to the bit): the
/// file is not stale. Three direction chains at three axis ratios.
#[test]
fn shipped_nodes_are_the_solvers() {
    let table = ExactTable::shipped().unwrap();
    for (it, ip, ir) in [(0, 0, 0), (9, 3, 2), (16, 12, 4)] {
        let (solvers, coefficients) = ratio_node_setup(ir).unwrap();
        let chain = chain_values(it, ip, ir, &solvers, &coefficients);
        for (im, v) in chain.iter().enumerate() {
            let flat = im * STRIDES[0] + it * STRIDES[1] + ip * STRIDES[2] + ir;
            assert_eq!(
                &table.node(flat)[..LANES],
                &v[..],
                "node {im} {it} {ip} {ir}"
            );
        }
    }
}

/// The table against Kalker's exact theory over the normalised creepage
/// space: axis ratios b/a from 1/4 to 4, creepage magnitudes from 1 % to
/// 20 times saturation, all directions, a deterministic sample. The
/// reference is the solver extrapolated from finer grids
/// ([`REFERENCE_SCALE`]) than the nodes': it measures the table's
/// interpolation and the nodes' own discretisation together. The force's
/// largest error is below the 2 % of μN ([`MAX_ERROR`]), its rms
/// below [`RMS_ERROR`] and less than half that of FASTSIM with Kalker's
/// flexibilities (the former default), which is shown beside it
/// (`-- --nocapture`).
#[test]
fn the_table_against_exact_theory() {
    let table = ExactTable::shipped().unwrap();
    let (mut max_t, mut rms_t, mut max_f, mut rms_f) = (0.0f64, 0.0, 0.0f64, 0.0);
    let mut worst = (0.0, 0.0, 0.0, 0.0, 0.0);
    let count = 24;
    let samples = samples(count);
    let reference = reference_forces(&samples, REFERENCE_SCALE);
    for (&(r, c), want) in samples.iter().zip(&reference) {
        let coefficients = creep_coefficients(1.0 / r, POISSON).unwrap();
        let got = table.normalised(c, r).unwrap();
        let e = (got[0] - want[0]).hypot(got[1] - want[1]);
        // FASTSIM, Kalker's flexibilities, parabolic bound, 16 × 16
        // strips, on the same problem (a = 1 m, μN = 1 N, G c² = 1).
        let (a, b) = (1.0, r);
        let creep = Creepages {
            longitudinal: c.x / (a * b * coefficients.c11),
            lateral: c.y / (a * b * coefficients.c22),
            spin_1_per_m: c.spin / ((a * b).powf(1.5) * coefficients.c23),
        };
        let f = fastsim(
            &FastsimInput {
                semi_axis_a_m: a,
                semi_axis_b_m: b,
                normal_force_n: 1.0,
                friction: 1.0,
                creepages: creep,
                flexibilities: Flexibilities::kalker(a, b, 1.0, &coefficients),
                bound: TractionBound::Parabolic,
            },
            &FastsimGrid::default(),
        );
        let ef = (f.longitudinal_force_n - want[0]).hypot(f.lateral_force_n - want[1]);
        max_t = max_t.max(e);
        rms_t += e * e;
        max_f = max_f.max(ef);
        rms_f += ef * ef;
        if e > worst.0 {
            worst = (e, r, c.x, c.y, c.spin);
        }
    }
    eprintln!(
        "force error over muN against exact theory, {count} samples: table max {:.2} % rms {:.2} %; FASTSIM (Kalker flexibilities, 16x16) max {:.2} % rms {:.2} %",
        100.0 * max_t,
        100.0 * (rms_t / count as f64).sqrt(),
        100.0 * max_f,
        100.0 * (rms_f / count as f64).sqrt()
    );
    let (rms_t, rms_f) = ((rms_t / count as f64).sqrt(), (rms_f / count as f64).sqrt());
    eprintln!("worst: {worst:?}");
    assert!(
        max_t < MAX_ERROR && rms_t < RMS_ERROR && rms_t < 0.5 * rms_f && max_t < max_f,
        "table: max {max_t:.4}, rms {rms_t:.4} of muN (FASTSIM rms {rms_f:.4}); worst (error, b/a, X, Y, S) {worst:?}"
    );
}

/// FASTSIM with Kalker's flexibilities on its default strips, on the
/// wheel: the run's fallback beyond the table's axis ratios.
fn fastsim_kalker(
    n: f64,
    mu: f64,
    g: f64,
) -> impl Fn(f64, f64, &CreepCoefficients, &Creepages) -> CreepForces {
    move |a, b, k, c| {
        fastsim(
            &FastsimInput {
                semi_axis_a_m: a,
                semi_axis_b_m: b,
                normal_force_n: n,
                friction: mu,
                creepages: *c,
                flexibilities: Flexibilities::kalker(a, b, g, k),
                bound: TractionBound::Parabolic,
            },
            &FastsimGrid::default(),
        )
    }
}

/// The creep forces of a run with the exact table are continuous in the
/// axis ratio across the table's edges b/a = 1/4 and 4. A plain switch
/// to FASTSIM there jumped by FASTSIM's error (shown to exceed 1 % of μN
/// below), and a flange contact whose ellipse crossed b/a = 1/4 while
/// Newton searched the coupled turnout run's static equilibrium in the
/// R 760 m curve was one of the two reasons it was not found.
#[test]
fn forces_are_continuous_across_the_tables_axis_ratio_edges() {
    let material = CombinedMaterial::steel();
    let (n, mu, g) = (5e4, 0.4, material.shear_modulus_pa);
    let c2: f64 = 4e-5; // m², a 6 mm × 7 mm patch's
    let mut largest_switch_jump = 0.0f64;
    for edge in [1.0 / RATIO_MAX, RATIO_MAX] {
        // Normalised creepages (X, Y, S) around saturation, in all
        // directions.
        for (x, y, spin) in [
            (0.3, -0.4, 0.2),
            (-1.2, 0.5, 0.8),
            (0.0, 2.0, -1.5),
            (0.7, 0.1, 0.0),
        ] {
            let at = |ratio: f64| {
                let (a, b) = ((c2 / ratio).sqrt(), (c2 * ratio).sqrt());
                let k = creep_coefficients(a / b, POISSON).unwrap();
                let scale = g * c2 / (mu * n);
                let creepages = Creepages {
                    longitudinal: x / (scale * k.c11),
                    lateral: y / (scale * k.c22),
                    spin_1_per_m: spin / (scale * c2.sqrt() * k.c23),
                };
                let f = creep_forces_of_steel(
                    a,
                    b,
                    n,
                    mu,
                    &material,
                    &k,
                    &creepages,
                    fastsim_kalker(n, mu, g),
                )
                .unwrap();
                let plain = fastsim_kalker(n, mu, g)(a, b, &k, &creepages);
                (f, plain)
            };
            let (inside, plain) = at(edge * (1.0 + 1e-9 * (1.0 / edge - 1.0).signum()));
            let (outside, _) = at(edge * (1.0 - 1e-9 * (1.0 / edge - 1.0).signum()));
            let jump = (inside.longitudinal_force_n - outside.longitudinal_force_n)
                .hypot(inside.lateral_force_n - outside.lateral_force_n);
            assert!(
                jump < 1e-5 * mu * n,
                "b/a = {edge}, (X, Y, S) = ({x}, {y}, {spin}): jump {jump} N"
            );
            let moment_jump = (inside.spin_moment_nm - outside.spin_moment_nm).abs();
            assert!(moment_jump < 1e-5 * mu * n * 1e-2, "{moment_jump} N m");
            largest_switch_jump = largest_switch_jump.max(
                (inside.longitudinal_force_n - plain.longitudinal_force_n)
                    .hypot(inside.lateral_force_n - plain.lateral_force_n),
            );
        }
    }
    // What the plain switch to FASTSIM jumped by.
    assert!(
        largest_switch_jump > 0.01 * mu * n,
        "{largest_switch_jump} N"
    );
}

/// The static equilibrium differentiates the forces by finite
/// differences of 1e-8 m: the lookup's derivative at a step of 1e-9 of
/// the creepage magnitude is that at 1e-7 (the cell's slope). Summed in
/// f32 the lookup carried rounding of 1e-7 of the force, which at such
/// steps swamped the slope and sent Newton's steps astray (the coupled
/// turnout run's equilibrium in the R 760 m curve was not found).
#[test]
fn lookup_is_smooth_at_finite_difference_steps() {
    let table = ExactTable::shipped().unwrap();
    let mut rng = Lcg(7);
    for _ in 0..40 {
        let r = (0.25f64.ln() + rng.next() * 16f64.ln()).exp();
        let m = (0.05f64.ln() + rng.next() * 400f64.ln()).exp();
        let c = SaturationCreepages {
            x: m * (2.0 * rng.next() - 1.0),
            y: m * (2.0 * rng.next() - 1.0),
            spin: m * (2.0 * rng.next() - 1.0),
        };
        let f0 = table.normalised(c, r).unwrap();
        for (lane, &f0_lane) in f0.iter().enumerate().take(3) {
            for axis in 0..3 {
                let slope = |h: f64| {
                    let mut d = c;
                    match axis {
                        0 => d.x += h,
                        1 => d.y += h,
                        _ => d.spin += h,
                    }
                    (table.normalised(d, r).unwrap()[lane] - f0_lane) / h
                };
                let (fine, coarse) = (slope(1e-9 * m), slope(1e-7 * m));
                assert!(
                    (fine - coarse).abs() < 1e-3 * (coarse.abs() + 1e-2),
                    "b/a {r}, {c:?}, lane {lane}, axis {axis}: slope {fine} at 1e-9, {coarse} at 1e-7"
                );
            }
        }
    }
}

/// Linear theory at small creepage, full slip far beyond, and the
/// table's reach: zero creepage gives zero force, an axis ratio beyond
/// the table gives `None` (the caller's FASTSIM answers).
#[test]
fn limits_and_reach() {
    let table = ExactTable::shipped().unwrap();
    let small = SaturationCreepages {
        x: 1e-4,
        y: -2e-4,
        spin: 1e-4,
    };
    let v = table.normalised(small, 1.0).unwrap();
    // Linear theory: Fx = −X, Fy = −(Y + S), to the nodes' linear
    // coefficients (1.5 % of Kalker's with the node grids, see
    // `kalker_exact`'s tests for 1 % with finer ones).
    assert!((v[0] + 1e-4).abs() < 0.015 * 1e-4, "{v:?}");
    assert!((v[1] - 1e-4).abs() < 0.015 * 3e-4, "{v:?}");
    let big = SaturationCreepages {
        x: 300.0,
        y: 400.0,
        spin: 0.0,
    };
    // Full slip opposes the slip (ξ, η) ∝ (X/C11, Y/C22).
    let v = table.normalised(big, 1.0).unwrap();
    let k = creep_coefficients(1.0, POISSON).unwrap();
    assert!((v[0].hypot(v[1]) - 1.0).abs() < 0.015, "{v:?}");
    let slip_ratio = (300.0 / k.c11) / (400.0 / k.c22);
    assert!(
        (v[0] / v[1] - slip_ratio).abs() < 0.01,
        "{v:?} {slip_ratio}"
    );
    assert_eq!(
        table.normalised(
            SaturationCreepages {
                x: 0.0,
                y: 0.0,
                spin: 0.0
            },
            1.0
        ),
        Some([0.0; LANES])
    );
    assert!(table.normalised(small, 4.5).is_none());
    assert!(table.normalised(small, f64::NAN).is_none());
}

/// The lookup's derivative is continuous across the nodes of both
/// directions, at moderate creepage (M 0.25 … 2.5,
/// where the static equilibrium of a coupled run searches): the one-sided
/// slopes on either side of a node agree within 0.1 %. Interpolated
/// multilinearly, the slope jumped at each node by the difference of the
/// neighbouring cells' slopes (several per cent to tens of per cent), and
/// the finite-difference Newton of the static equilibrium chattered at
/// 1–3 N on three starts of the coupled runs.
#[test]
fn lookup_slope_is_continuous_across_nodes() {
    type Along<'a> = Box<dyn Fn(f64) -> [f64; LANES] + 'a>;
    let table = ExactTable::shipped().unwrap();
    let q = q_max();
    let node_m =
        |im: usize| MAGNITUDE_KNEE * (q * im as f64 / (MAGNITUDE_NODES - 1) as f64).exp_m1();
    let at = |m: f64, theta: f64, psi: f64, r: f64| {
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let c = SaturationCreepages {
            x: m * cp * ct,
            y: m * cp * st,
            spin: m * sp,
        };
        table.normalised(c, r).unwrap()
    };
    let mut rng = Lcg(11);
    let mut worst: f64 = 0.0;
    for _ in 0..30 {
        let r = (0.3f64.ln() + rng.next() * 10f64.ln()).exp();
        // A node of each axis, the other coordinates random inside.
        let it = 1 + (rng.next() * 15.0) as usize;
        let ip = 1 + (rng.next() * 11.0) as usize;
        let m_any = node_m(2) + rng.next() * (node_m(7) - node_m(2));
        let theta_any = -1.4 + 2.8 * rng.next();
        let psi_any = 0.1 + 1.3 * rng.next();
        let cases: [(usize, f64, Along); 2] = [
            (1, node_theta(it), Box::new(|v| at(m_any, v, psi_any, r))),
            (2, node_psi(ip), Box::new(|v| at(m_any, theta_any, v, r))),
        ];
        for (axis, node, f) in &cases {
            let h = 1e-6 * node.abs().max(1.0);
            let (below, mid, above) = (f(node - h), f(*node), f(node + h));
            for lane in 0..2 {
                let left = (mid[lane] - below[lane]) / h;
                let right = (above[lane] - mid[lane]) / h;
                // Slopes in μN per unit of M or per radian; forces are O(1) μN.
                let jump = (left - right).abs() / (left.abs() + right.abs() + 1e-2);
                worst = worst.max(jump);
                assert!(
                    jump < 1e-3,
                    "b/a {r}, axis {axis} node {node}, lane {lane}: slope {left} below, {right} above"
                );
            }
        }
    }
    println!(
        "largest slope jump across a node: {:.2e} of the slope",
        worst
    );
}

/// The reference of `the_table_against_exact_theory` is converged: on its
/// 24 samples, the reference's layout at scale [`REFERENCE_SCALE`] (1800
/// elements on the fine grid) and at scale 20 (3200 elements) differ by
/// under 0.5 % of μN (measured 0.443 %, at b/a 1.155), so the test's
/// figures are the table's error to that (`-- --ignored --nocapture`; 11
/// minutes on two shared cores). Shown
/// beside it: the earlier reference, strips 15 × 30 / 30 × 60 whatever the
/// axis ratio, against the finer proportional one.
#[test]
#[ignore]
fn the_reference_is_converged() {
    let samples = samples(24);
    let reference = reference_forces(&samples, REFERENCE_SCALE);
    let finer = reference_forces(&samples, 20);
    let earlier: Vec<[f64; 2]> = samples
        .iter()
        .map(|&(r, c)| {
            let coefficients = creep_coefficients(1.0 / r, POISSON).unwrap();
            let grid = |n: usize| ExactGrid::Strips {
                strips: n,
                elements_per_strip: 2 * n,
            };
            let coarse = ExactSolver::new(r, POISSON, grid(15)).unwrap();
            let fine = ExactSolver::new(r, POISSON, grid(30)).unwrap();
            let v = extrapolated_solution(&coarse, &fine, &coefficients, r, c);
            [v[0], v[1]]
        })
        .collect();
    let d = |p: &[f64; 2], q: &[f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
    let (mut spread, mut earlier_off) = (0.0f64, 0.0f64);
    println!("b/a |F| scale15-vs-20% earlier-vs-20%");
    for (((&(r, _), a), b), e) in samples.iter().zip(&reference).zip(&finer).zip(&earlier) {
        println!(
            "{r:.3} {:.4} {:.3} {:.3}",
            b[0].hypot(b[1]),
            100.0 * d(a, b),
            100.0 * d(e, b)
        );
        spread = spread.max(d(a, b));
        earlier_off = earlier_off.max(d(e, b));
    }
    println!(
        "largest difference from scale 20: this reference {:.3} % of muN, the earlier {:.3} %",
        100.0 * spread,
        100.0 * earlier_off
    );
    assert!(spread < 0.005, "{spread}");
}

/// Where the table's error lives (`-- --ignored --nocapture`; minutes):
/// over a larger sample of the space of `the_table_against_exact_theory`,
/// each sample's total error split into the nodes' model error (the node
/// grids' extrapolation at the sample against the finer reference) and the
/// interpolation error (the table against the node grids at the sample).
#[test]
#[ignore]
fn where_the_error_lives() {
    let table = ExactTable::shipped().unwrap();
    let count: usize = std::env::var("SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(96);
    println!("b/a M psi_deg theta_deg total% model% interp%");
    for (r, c) in samples(count) {
        let coefficients = creep_coefficients(1.0 / r, POISSON).unwrap();
        let m = c.x.hypot(c.y).hypot(c.spin);
        let reference = reference_solvers(r, REFERENCE_SCALE);
        let want = extrapolated_solution(&reference.0, &reference.1, &coefficients, r, c);
        let nodes = node_solvers(r).unwrap();
        let model = extrapolated_solution(&nodes.0, &nodes.1, &coefficients, r, c);
        let got = table.normalised(c, r).unwrap();
        let e = |p: [f64; LANES], q: [f64; LANES]| 100.0 * (p[0] - q[0]).hypot(p[1] - q[1]);
        let (sx, sy, ss) = if c.spin < 0.0 {
            (-c.x, -c.y, -c.spin)
        } else {
            (c.x, c.y, c.spin)
        };
        println!(
            "{r:.3} {m:.3} {:.1} {:.1} {:.2} {:.2} {:.2}",
            ss.atan2(sx.hypot(sy)).to_degrees(),
            sy.atan2(sx.abs()).to_degrees(),
            e(got, want),
            e(model, want),
            e(got, model)
        );
    }
}

/// The lookup equals [`reference_normalised`], the lookup before it was
/// made faster, to the bit, over [`lookup_cases`].
#[test]
fn the_lookup_is_the_reference_lookup_to_the_bit() {
    let table = ExactTable::shipped().unwrap();
    let bits = |v: Option<[f64; LANES]>| v.map(|v| v.map(f64::to_bits));
    for (r, c) in lookup_cases() {
        assert_eq!(
            bits(table.normalised(c, r)),
            bits(reference_normalised(table, c, r, false)),
            "b/a {r}, {c:?}"
        );
    }
}

/// The lookup with its own magnitudes and angles differs from the one with
/// libm's `hypot` and `atan2` by rounding only: over the cases of
/// `the_lookup_is_the_reference_lookup_to_the_bit`, by at most 1e-12 of
/// the normalised values (which are of order 1; the coordinates differ by
/// a few units in the last place, and the interpolation's slope in them is
/// of order 1 a node). A wrong angle (a coefficient, a branch, a
/// quadrant) or magnitude moves them by a node's worth, 1e-3 and more.
/// Pure spin aside (`X = Y = 0`): there libm's `atan2(−0, −0) = −π` put a
/// negative spin's `θ` at the axis's end, while the rotation back took
/// `θ = 0` (`pure_spin_is_odd_in_the_spin`).
#[test]
fn the_lookup_is_the_libm_lookup_to_rounding() {
    let table = ExactTable::shipped().unwrap();
    let mut worst = 0.0f64;
    for (r, c) in lookup_cases()
        .into_iter()
        .filter(|(_, c)| c.x != 0.0 || c.y != 0.0)
    {
        let (ours, libm) = (
            table.normalised(c, r),
            reference_normalised(table, c, r, true),
        );
        assert_eq!(ours.is_some(), libm.is_some(), "b/a {r}, {c:?}");
        if let (Some(ours), Some(libm)) = (ours, libm) {
            for (a, b) in ours.iter().zip(&libm) {
                let scale = b.abs().max(1.0);
                worst = worst.max((a - b).abs() / scale);
            }
        }
    }
    assert!(worst < 1e-12, "worst {worst:e}");
}

/// Spin alone gives forces odd in the spin, to the bit: the patch and the
/// table are symmetric. With libm's `atan2`, a negative spin's reduced
/// creepages `(−0, −0)` gave `θ = −π` (clamped to the axis's end, `−π/2`)
/// where a positive spin's gave 0, and the longitudinal force of pure
/// spin at b/a = 0.25 was 1e-3 of μN where the positive spin's is 3e-7.
#[test]
fn pure_spin_is_odd_in_the_spin() {
    let table = ExactTable::shipped().unwrap();
    for r in [0.25, 0.5, 1.0, 2.0, 4.0] {
        for spin in [1e-4, 0.022, 0.7, 3.0, 40.0] {
            let at = |spin: f64| {
                let c = SaturationCreepages {
                    x: 0.0,
                    y: 0.0,
                    spin,
                };
                table.normalised(c, r).unwrap()
            };
            let (positive, negative) = (at(spin), at(-spin));
            for lane in 0..3 {
                assert_eq!(
                    negative[lane].to_bits(),
                    (-positive[lane]).to_bits(),
                    "b/a {r}, spin {spin}, lane {lane}: {positive:?} {negative:?}"
                );
            }
            assert_eq!(negative[3..], positive[3..]);
        }
    }
}

/// Creepages in all directions from 1e-7 to 100 times saturation and axis
/// ratios beyond both ends, and the special places of the axes (creepage on
/// a node, at the θ axis's mirror `X = 0`, no spin, spin alone, the ratio's
/// ends and nodes, past the largest magnitude).
fn lookup_cases() -> Vec<(f64, SaturationCreepages)> {
    let mut rng = Lcg(23);
    let mut cases = Vec::new();
    for _ in 0..200_000 {
        let r = (0.2f64.ln() + rng.next() * 25f64.ln()).exp();
        let m = (1e-7f64.ln() + rng.next() * 1e9f64.ln()).exp();
        let (z, lon) = (2.0 * rng.next() - 1.0, 2.0 * PI * rng.next());
        let h = (1.0 - z * z).sqrt();
        cases.push((
            r,
            SaturationCreepages {
                x: m * h * lon.cos(),
                y: m * h * lon.sin(),
                spin: m * z,
            },
        ));
    }
    let q = q_max();
    for im in 0..MAGNITUDE_NODES {
        for it in 0..THETA_NODES {
            for ip in 0..PSI_NODES {
                for ir in 0..RATIO_NODES {
                    let (c, _) = node_creepages(im, it, ip);
                    let m_between = MAGNITUDE_KNEE
                        * (q * (im as f64 + 0.37) / (MAGNITUDE_NODES - 1) as f64).exp_m1();
                    let r = node_ratio(ir);
                    cases.push((r, c));
                    cases.push((r * 1.13, SaturationCreepages { x: -c.x, ..c }));
                    cases.push((r, SaturationCreepages { x: 0.0, ..c }));
                    cases.push((r, SaturationCreepages { spin: 0.0, ..c }));
                    cases.push((
                        r,
                        SaturationCreepages {
                            x: 0.0,
                            y: 0.0,
                            spin: -m_between,
                        },
                    ));
                    cases.push((
                        r,
                        SaturationCreepages {
                            x: m_between,
                            y: 0.0,
                            spin: 0.0,
                        },
                    ));
                    cases.push((
                        r,
                        SaturationCreepages {
                            x: 0.0,
                            y: -m_between,
                            spin: 0.0,
                        },
                    ));
                }
            }
        }
    }
    for &r in &[0.25, 4.0, 1.0, 0.249_999, 4.000_01] {
        for &m in &[0.0, 1e-300, 29.999, 30.0, 30.001, 1e6] {
            cases.push((
                r,
                SaturationCreepages {
                    x: 0.6 * m,
                    y: -0.48 * m,
                    spin: 0.64 * m,
                },
            ));
        }
    }
    cases
}

/// The lookup's two kernels, with AVX and one lane at a time, give the same
/// sums to the bit, at random coordinates and at the axes' ends (on a CPU
/// without AVX the lookup takes the scalar one, which must then give what
/// the reference gives).
#[test]
fn the_lookups_kernels_agree_to_the_bit() {
    let table = ExactTable::shipped().unwrap();
    let mut rng = Lcg(29);
    let edges = |count: usize, u: f64| match (u * 8.0) as usize {
        0 => 0.0,
        1 => (count - 1) as f64,
        2 => 1.0,
        3 => (count - 2) as f64 + 0.5,
        _ => u * (count - 1) as f64,
    };
    for _ in 0..20_000 {
        let c0 = edges(MAGNITUDE_NODES, rng.next());
        let a0 = AxisWeights::linear(c0, MAGNITUDE_NODES);
        let a1 = AxisWeights::catmull_rom(edges(THETA_NODES, rng.next()), THETA_NODES, true);
        let a2 = AxisWeights::catmull_rom(edges(PSI_NODES, rng.next()), PSI_NODES, false);
        let a3 = AxisWeights::linear(edges(RATIO_NODES, rng.next()), RATIO_NODES);
        let i0 = a0.nodes[0];
        let nodes = &table.nodes[i0 * STRIDES[0]..(i0 + 2) * STRIDES[0]];
        let scalar = corner_sums_scalar(nodes, &a1, &a2, &a3);
        let chosen = corner_sums(nodes, &a1, &a2, &a3);
        let bits = |s: CornerSums| {
            (
                s.part.map(f64::to_bits),
                s.part_next.map(f64::to_bits),
                s.power_parts.map(f64::to_bits),
            )
        };
        assert_eq!(bits(scalar), bits(chosen), "{a1:?} {a2:?} {a3:?}");
    }
}

/// The lookup as it was before its weights were hoisted and both magnitude
/// nodes summed in one pass (main at 3947669, comments left out): each axis
/// its own `len` terms, `w1 w2 w3` per node, one magnitude node at a time.
/// [`ExactTable::normalised`] must equal it to the bit with the lookup's
/// magnitudes and angles (`the_lookup_is_the_reference_lookup_to_the_bit`);
/// `libm` takes them from libm's `hypot` and `atan2` instead, as the lookup
/// did until main at 75674d3 (`the_lookup_is_the_libm_lookup_to_rounding`).
#[allow(clippy::needless_range_loop)]
fn reference_normalised(
    table: &ExactTable,
    c: SaturationCreepages,
    ratio_b_over_a: f64,
    libm: bool,
) -> Option<[f64; LANES]> {
    let (mut x, mut y, mut spin) = (c.x, c.y, c.spin);
    let mut all = 1.0;
    if spin < 0.0 {
        (x, y, spin) = (-x, -y, -spin);
        all = -1.0;
    }
    let mut fx_sign = 1.0;
    if x < 0.0 {
        x = -x;
        fx_sign = -1.0;
    }
    let (planar, m) = if libm {
        let planar = x.hypot(y);
        (planar, planar.hypot(spin))
    } else {
        let p = Polar::of(x, y, spin);
        (p.planar, p.magnitude)
    };
    let ln_r = ratio_b_over_a.ln();
    if !(m.is_finite() && ln_r.abs() <= RATIO_MAX.ln()) {
        return None;
    }
    if m == 0.0 {
        return Some([0.0; LANES]);
    }
    let m_node = m.min(MAGNITUDE_MAX);
    let coords = [
        (1.0 + m_node / MAGNITUDE_KNEE).ln() * table.magnitude_coordinate,
        if libm {
            (y.atan2(x) + FRAC_PI_2) / PI * (THETA_NODES - 1) as f64
        } else {
            theta_coordinate(y, x)
        },
        if libm {
            spin.atan2(planar) / FRAC_PI_2 * (PSI_NODES - 1) as f64
        } else {
            psi_coordinate(spin, planar)
        },
        (ln_r / RATIO_MAX.ln() + 1.0) * 0.5 * (RATIO_NODES - 1) as f64,
    ];
    let mut axes = [ReferenceAxis::default(); 4];
    for d in 0..4 {
        let c = coords[d].clamp(0.0, (COUNTS[d] - 1) as f64);
        axes[d] = if d == 0 || d == 3 {
            ReferenceAxis::linear(c, COUNTS[d])
        } else {
            ReferenceAxis::catmull_rom(c, COUNTS[d], d == 1)
        };
    }
    let tanh_over_m = m_node.tanh() / m_node;
    let mut acc = [0.0f64; LANES];
    let mut scaled_sum = 0.0;
    let [a0, a1, a2, a3] = &axes;
    for &(i0, w0) in &a0.terms[..a0.len] {
        let ws = w0 * table.magnitude_scale[i0] * tanh_over_m;
        scaled_sum += ws;
        let mut part = [0.0f64; LANES];
        for (&(i1, w1), &w1_odd) in a1.terms[..a1.len].iter().zip(&a1.odd) {
            let base01 = i0 * STRIDES[0] + i1 * STRIDES[1];
            for &(i2, w2) in &a2.terms[..a2.len] {
                let base = base01 + i2 * STRIDES[2];
                for &(i3, w3) in &a3.terms[..a3.len] {
                    let w = w1 * w2 * w3;
                    let w_odd = w1_odd * w2 * w3;
                    let node = &table.nodes[base + i3].0;
                    part[0] += w * f64::from(node[0]);
                    part[1] += w_odd * f64::from(node[1]);
                    part[2] += w * f64::from(node[2]);
                    part[3] += w * f64::from(node[3]);
                    part[4] += w * f64::from(node[4]);
                }
            }
        }
        acc[0] += ws * part[0];
        acc[1] += ws * part[1];
        acc[2] += ws * part[2];
        acc[3] += w0 * part[3];
        acc[4] += ws * part[4];
    }
    let (ct, st) = if planar > 0.0 {
        (x / planar, y / planar)
    } else {
        (1.0, 0.0)
    };
    let (cp, sp) = (planar / m, spin / m);
    let mix = |pairs: &[(f64, f64)], axis: &ReferenceAxis| {
        (0..axis.len).fold((0.0, 0.0), |(s, c), k| {
            let i = axis.terms[k].0;
            (
                s + axis.terms[k].1 * pairs[i].0,
                c + axis.odd[k] * pairs[i].1,
            )
        })
    };
    let (st_nodes, ct_nodes) = mix(&table.theta_sin_cos, &axes[1]);
    let (sp_nodes, cp_nodes) = mix(&table.psi_sin_cos, &axes[2]);
    let linear = 1.0 / (1.0 + (m / MAGNITUDE_KNEE).powi(2));
    let along = acc[0] + linear * (scaled_sum * (cp_nodes + sp_nodes * st_nodes) - (cp + sp * st));
    let across = acc[1] + linear * (scaled_sum * sp_nodes * ct_nodes - sp * ct);
    let fx = along * ct - across * st;
    let fy = along * st + across * ct;
    let power = m_node * m * acc[4];
    Some([
        all * fx_sign * m_node * fx,
        all * m_node * fy,
        all * m_node * acc[2],
        acc[3].clamp(0.0, 1.0),
        power.max(0.0),
    ])
}

/// The axis weights as the lookup built them before (main at 3947669,
/// comments left out): `len` terms of `(node, weight)`, the reference's.
#[derive(Debug, Clone, Copy, Default)]
struct ReferenceAxis {
    terms: [(usize, f64); 4],
    odd: [f64; 4],
    len: usize,
}

impl ReferenceAxis {
    fn linear(c: f64, count: usize) -> Self {
        let i = (c as usize).min(count - 2);
        let f = c - i as f64;
        let mut terms = [(0, 0.0); 4];
        terms[0] = (i, 1.0 - f);
        terms[1] = (i + 1, f);
        Self {
            terms,
            odd: [1.0 - f, f, 0.0, 0.0],
            len: 2,
        }
    }

    fn catmull_rom(c: f64, count: usize, mirror: bool) -> Self {
        let i = (c as usize).min(count - 2);
        let t = c - i as f64;
        let (t2, t3) = (t * t, t * t * t);
        let w = [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ];
        let mut on = w;
        let mut odd = w;
        let first = if i == 0 {
            if mirror {
                on[2] += on[0];
                odd[2] -= odd[0];
            } else {
                on[1] += 2.0 * on[0];
                on[2] -= on[0];
                odd[1] += 2.0 * odd[0];
                odd[2] -= odd[0];
            }
            1
        } else {
            0
        };
        let last = if i + 2 > count - 1 {
            if mirror {
                on[1] += on[3];
                odd[1] -= odd[3];
            } else {
                on[2] += 2.0 * on[3];
                on[1] -= on[3];
                odd[2] += 2.0 * odd[3];
                odd[1] -= odd[3];
            }
            3
        } else {
            4
        };
        let mut out = Self::default();
        for k in first..last {
            out.terms[out.len] = (i + k - 1, on[k]);
            out.odd[out.len] = odd[k];
            out.len += 1;
        }
        out
    }
}

/// The five inputs' check is `is_finite() && > 0` of each, for every kind
/// of value (zeros of both signs, subnormals, the largest, infinities, NaN)
/// in every place.
#[test]
fn the_inputs_check_is_positive_and_finite_of_each() {
    let values = [
        0.0,
        -0.0,
        f64::MIN_POSITIVE / 4.0,
        -f64::MIN_POSITIVE,
        1.0,
        -2.5,
        f64::MAX,
        f64::MIN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let plain = |v: f64| v.is_finite() && v > 0.0;
    for place in 0..5 {
        for &bad in &values {
            for &rest in &[1.0, f64::MAX, f64::MIN_POSITIVE / 4.0] {
                let mut v = [rest; 5];
                v[place] = bad;
                assert_eq!(
                    all_positive_and_finite(v),
                    v.iter().all(|&x| plain(x)),
                    "{v:?}"
                );
            }
        }
    }
}
