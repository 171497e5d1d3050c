//! The vehicle of each topology: its bodies, DOFs and masses, its static
//! equilibrium on rigid rails, and its suspension forces against hand values.

use super::*;
use crate::track::alignment::Segment;

fn shipped(text: &str) -> Vehicle {
    let p: VehicleParams = serde_json::from_str(text).unwrap();
    Vehicle::new(&p)
}

fn benchmark() -> Vehicle {
    shipped(include_str!(
        "../../scenarios/vehicles/manchester_benchmark.json"
    ))
}

fn quarter_car() -> Vehicle {
    shipped(include_str!(
        "../../scenarios/vehicles/railfe_quarter_car.json"
    ))
}

fn single_wheelset() -> Vehicle {
    shipped(include_str!(
        "../../scenarios/vehicles/manchester_single_wheelset.json"
    ))
}

/// A two-axle vehicle for the tests (no published wagon): the Manchester
/// Benchmark's carbody on two of its wheelsets 9 m apart, with its
/// primary suspension at the axle boxes.
const TWO_AXLE_TEST_VEHICLE: &str = r#"{
    "topology": "two_axle",
    "name": "test two-axle vehicle",
    "reference": "Manchester Benchmark bodies and primary suspension (Iwnicki 1998)",
    "carbody": {"mass_kg": 32000.0, "roll_inertia_kg_m2": 56800.0,
        "pitch_inertia_kg_m2": 1.97e6, "yaw_inertia_kg_m2": 1.97e6, "cg_height_m": 1.8},
    "wheelset": {"mass_kg": 1813.0, "roll_inertia_kg_m2": 1120.0,
        "spin_inertia_kg_m2": 112.0, "yaw_inertia_kg_m2": 1120.0, "wheel_radius_m": 0.46},
    "geometry": {"semi_wheelbase_m": 4.5, "primary_lateral_semi_spacing_m": 1.0,
        "primary_height_m": 0.46},
    "primary": {"stiffness_x_n_per_m": 31391e3, "stiffness_y_n_per_m": 3884e3,
        "stiffness_z_n_per_m": 1220e3, "damping_x_n_s_per_m": 0.0,
        "damping_y_n_s_per_m": 0.0, "damping_z_n_s_per_m": 4e3}
}"#;

fn two_axle() -> Vehicle {
    shipped(TWO_AXLE_TEST_VEHICLE)
}

fn every_topology() -> Vec<Vehicle> {
    vec![benchmark(), two_axle(), quarter_car(), single_wheelset()]
}

#[test]
fn dof_count_and_masses() {
    let v = benchmark();
    assert_eq!(v.topology(), "two_bogie");
    assert_eq!(v.dof_count(), 38);
    assert_eq!(v.mass_diagonal().len(), 38);
    // docs/model.md: 32000 + 2 × 2615 + 4 × 1813 kg.
    assert!((v.total_mass_kg() - 44482.0).abs() < 1e-9);
    assert_eq!(v.dof(v.wheelsets()[0], slot::X), None);
    assert_eq!(v.elements().len(), 12);
    let names: Vec<&str> = v.bodies().iter().map(|b| b.name).collect();
    assert_eq!(
        names,
        [
            "carbody",
            "bogie_1",
            "bogie_2",
            "wheelset_1",
            "wheelset_2",
            "wheelset_3",
            "wheelset_4"
        ]
    );
}

#[test]
fn the_other_topologies_have_their_bodies_and_dofs() {
    // docs/vehicles.md: the quarter car moves its two masses vertically
    // only; the single wheelset has the wheelset's five DOFs and the
    // frame's vertical one.
    let q = quarter_car();
    assert_eq!(q.topology(), "quarter_car");
    assert_eq!(q.dof_count(), 2);
    assert_eq!(q.wheelsets(), &[1]);
    assert!(q.spin_dofs().is_empty());
    let names: Vec<&str> = q.bodies().iter().map(|b| b.name).collect();
    assert_eq!(names, ["sprung_mass", "wheelset_1"]);
    for b in 0..2 {
        for s in 0..6 {
            assert_eq!(q.dof(b, s).is_some(), s == slot::Z, "body {b} slot {s}");
        }
    }
    let t = two_axle();
    assert_eq!(t.topology(), "two_axle");
    assert_eq!(t.dof_count(), 16);
    let names: Vec<&str> = t.bodies().iter().map(|b| b.name).collect();
    assert_eq!(names, ["carbody", "wheelset_1", "wheelset_2"]);
    assert_eq!(t.bodies()[1].x_offset_m, 4.5);
    assert_eq!(t.bodies()[2].x_offset_m, -4.5);
    assert_eq!(t.elements().len(), 4);
    let w = single_wheelset();
    assert_eq!(w.topology(), "single_wheelset");
    assert_eq!(w.dof_count(), 6);
    assert_eq!(w.spin_dofs().len(), 1);
    assert_eq!(w.dof(0, slot::Y), None);
    assert_eq!(w.dof(0, slot::YAW), None);
    assert!(w.dof(1, slot::Y).is_some() && w.dof(1, slot::YAW).is_some());
}

#[test]
fn nominal_position_is_in_equilibrium_on_rigid_rails() {
    // At rest in the nominal position on level straight track, the
    // preloaded suspensions balance gravity on every body above the
    // wheelsets; each wheelset needs from the rails its share of the
    // vehicle's weight, twice the static wheel load.
    let a = Alignment::new(vec![Segment::straight(200.0)], 1.5);
    for v in every_topology() {
        let q = vec![0.0; v.dof_count()];
        let mut f = vec![0.0; v.dof_count()];
        v.add_suspension_forces(&q, &q, &mut f);
        v.add_frame_forces(&a, 100.0, 22.0, &mut f);
        for b in 0..v.bodies().len() {
            for s in 0..6 {
                let Some(d) = v.dof(b, s) else { continue };
                let want = if v.is_wheelset(b) && s == slot::Z {
                    -2.0 * v.static_wheel_load_n()
                } else {
                    0.0
                };
                assert!(
                    (f[d] - want).abs() < 1e-6,
                    "{} body {b} slot {s}: {} vs {want}",
                    v.topology(),
                    f[d]
                );
            }
        }
    }
    // By hand, from the vehicle files' masses:
    // the Manchester Benchmark: 44482 kg × 9.81 / 8 = 54546.05 N per wheel;
    assert!((benchmark().static_wheel_load_n() - 54546.05).abs() < 0.01);
    // railFE's quarter car, per wheel: (37000/8 + 1184.3/2) kg × 9.81
    // = 5217.15 kg × 9.81 = 51180.24 N;
    assert!((quarter_car().static_wheel_load_n() - 51180.24).abs() < 0.01);
    // the two-axle test vehicle: (32000 + 2 × 1813) kg × 9.81 / 4 = 87372.765 N;
    assert!((two_axle().static_wheel_load_n() - 87372.765).abs() < 0.01);
    // the single wheelset carries the Manchester Benchmark's share,
    // (32000/4 + 2615/2 + 1813) kg × 9.81 / 2 = 54546.05 N.
    assert!((single_wheelset().static_wheel_load_n() - 54546.05).abs() < 0.01);
}

#[test]
fn suspension_forces_are_conservative_and_balanced() {
    // A rigid translation of the whole vehicle strains nothing; the
    // stiffness seen by a single displaced body is symmetric.
    for v in every_topology() {
        let n = v.dof_count();
        let bodies = 0..v.bodies().len();
        // Translated along every axis all bodies are free along (the
        // single wheelset's frame is held laterally).
        let mut q = vec![0.0; n];
        for s in [slot::Y, slot::Z] {
            if bodies.clone().all(|b| v.dof(b, s).is_some()) {
                for b in bodies.clone() {
                    q[v.dof(b, s).unwrap()] = 0.01;
                }
            }
        }
        assert!(q.iter().any(|&x| x != 0.0), "{}", v.topology());
        let zero = vec![0.0; n];
        let (mut f0, mut f1) = (vec![0.0; n], vec![0.0; n]);
        v.add_suspension_forces(&zero, &zero, &mut f0);
        v.add_suspension_forces(&q, &zero, &mut f1);
        for d in 0..n {
            assert!((f1[d] - f0[d]).abs() < 1e-6, "{} dof {d}", v.topology());
        }
        // Symmetric stiffness: K_ij = K_ji by finite differences.
        let h = 1e-6;
        let column = |j: usize| {
            let mut qj = vec![0.0; n];
            qj[j] = h;
            let mut f = vec![0.0; n];
            v.add_suspension_forces(&qj, &zero, &mut f);
            f.iter()
                .zip(&f0)
                .map(|(a, b)| -(a - b) / h)
                .collect::<Vec<_>>()
        };
        let cols: Vec<Vec<f64>> = (0..n).map(column).collect();
        for i in 0..n {
            for j in 0..n {
                let scale = cols[i][i].abs().max(cols[j][j].abs()).max(1.0);
                assert!(
                    (cols[j][i] - cols[i][j]).abs() < 1e-6 * scale,
                    "{} K[{i},{j}]",
                    v.topology()
                );
            }
        }
    }
}

#[test]
fn quarter_car_stiffness_is_two_primary_springs() {
    // The quarter car's 2 × 2 stiffness between sprung mass (DOF 0) and
    // wheelset (DOF 1) is that of its two axle-box springs in parallel,
    // [[2k, −2k], [−2k, 2k]] with k = 1.2 MN/m (railFE's primary spring).
    let v = quarter_car();
    let zero = [0.0; 2];
    let mut f0 = [0.0; 2];
    v.add_suspension_forces(&zero, &zero, &mut f0);
    let k = 2.0 * 1.2e6;
    for (j, want) in [[k, -k], [-k, k]].iter().enumerate() {
        let mut q = [0.0; 2];
        q[j] = 1e-3;
        let mut f = [0.0; 2];
        v.add_suspension_forces(&q, &zero, &mut f);
        for i in 0..2 {
            let kij = -(f[i] - f0[i]) / 1e-3;
            assert!((kij - want[i]).abs() < 1e-6 * k, "K[{i},{j}] = {kij}");
        }
    }
}

#[test]
fn curve_needs_centripetal_force() {
    // In a steady curve without cant each body needs m v² / R towards
    // the centre from its suspension or the rails.
    let v = benchmark();
    let r = 760.0;
    let a = Alignment::new(
        vec![Segment {
            length_m: 500.0,
            curvature_start_1_per_m: 1.0 / r,
            curvature_end_1_per_m: 1.0 / r,
            cant_start_m: 0.0,
            cant_end_m: 0.0,
        }],
        1.5,
    );
    let speed = 80.0 / 3.6;
    let mut f = vec![0.0; v.dof_count()];
    v.add_frame_forces(&a, 250.0, speed, &mut f);
    let total_y: f64 = (0..v.bodies().len())
        .map(|b| f[v.dof(b, slot::Y).unwrap()])
        .sum();
    let want = -v.total_mass_kg() * speed * speed / r;
    assert!(
        (total_y - want).abs() < 1e-6 * want.abs(),
        "{total_y} vs {want}"
    );
}

/// The gathered suspension forces (each body read and written once) are
/// the slot-by-slot ones bit for bit, on every topology, at random states
/// (bump stops engaged or not) added to forces already in `out`.
#[test]
fn gathered_suspension_forces_equal_the_slot_by_slot_ones() {
    let mut rng = crate::random::SplitMix64::new(5);
    for v in every_topology() {
        for _ in 0..50 {
            let n = v.dof_count();
            let mut random = |scale: f64| -> Vec<f64> {
                (0..n).map(|_| scale * (rng.next_f64() - 0.5)).collect()
            };
            let (q, qd, start) = (random(0.05), random(2.0), random(1e4));
            let (mut gathered, mut by_slots) = (start.clone(), start);
            v.add_suspension_forces(&q, &qd, &mut gathered);
            v.add_suspension_forces_by_slots(&q, &qd, &mut by_slots);
            let bits = |f: &[f64]| f.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&gathered), bits(&by_slots), "{}", v.topology());
        }
    }
}
