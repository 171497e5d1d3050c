use super::*;
use crate::track::discrete::SpringDamper;
use crate::track::lateral::LateralSupport;
use crate::track::support::SleeperSupport;

const PAD_Y_N_PER_M: f64 = 30e6;
const BALLAST_Y_N_PER_M: f64 = 20e6;

/// The paper's track of 20 sleepers, laterally flexible, with a 1 mm
/// void under sleeper 10 (index 9).
fn voided_track() -> DiscreteTrackModel {
    let text = include_str!("../../../scenarios/paper_straight_track.json");
    let mut sc = crate::scenario::parse(text).unwrap();
    let t = sc.track.discrete_mut().unwrap();
    t.sleeper_count = crate::scenario::CountAtLeast(20);
    let mut changes = vec![SleeperSupport::NOMINAL; 20];
    changes[9].void_m = 1e-3;
    let vertical = DiscreteTrack::from_scenario(t)
        .unwrap()
        .with_support(changes, None);
    let sd = |k, c| SpringDamper {
        stiffness_n_per_m: k,
        damping_n_s_per_m: c,
    };
    let lateral = vec![
        LateralSupport {
            railpad: [sd(PAD_Y_N_PER_M, 5e4); 2],
            ballast: sd(BALLAST_Y_N_PER_M, 6e4),
        };
        20
    ];
    let lat = LateralTrack::new(
        vertical.supports(),
        lateral,
        vec![[1e6, 1e6]; 19],
        crate::track::lateral::RailRollSection::SIXTY_E1,
    )
    .unwrap();
    DiscreteTrackModel::new(vertical, Some(lat))
}

/// The lateral force on sleeper `i`'s `y` DOF with only that sleeper
/// moved: down by `sag_m`, sideways by `y_m`, at rest; gravity left out.
fn lateral_force_on_sleeper(
    model: &mut DiscreteTrackModel,
    i: usize,
    sag_m: f64,
    y_m: f64,
) -> (f64, f64) {
    let n = model.dof_count();
    let (mut x, v, mut f) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    x[model.track.sleeper_z(i)] = -sag_m;
    let y = model.lateral_offset() + model.lateral.as_ref().unwrap().sleeper_y(i);
    x[y] = y_m;
    model.forces(&x, &v, &[], &mut f);
    (f[y], model.lateral_ballast_force_n(i, &x, &v))
}

#[test]
fn a_hanging_sleeper_has_no_lateral_ballast_resistance_and_a_touching_one_has() {
    let mut model = voided_track();
    let y_m = 1e-3;
    // Only the two railpads resist: the rails are at rest.
    let pads = -2.0 * PAD_Y_N_PER_M * y_m;
    // Hanging (0.5 mm of its 1 mm gap closed): the ballast gives nothing
    // laterally, exactly; the sleeper is held by its railpads alone.
    let (on_dof, ballast) = lateral_force_on_sleeper(&mut model, 9, 0.5e-3, y_m);
    assert_eq!(ballast, 0.0);
    assert!(
        (on_dof - pads).abs() < 1e-6 * pads.abs(),
        "{on_dof} against {pads}"
    );
    // Touching, 1 mm into the ballast beyond the gap: its vertical
    // spring force (some 100 kN) exceeds its load at rest, so the
    // lateral ballast is the bonded one.
    let (on_dof, ballast) = lateral_force_on_sleeper(&mut model, 9, 2e-3, y_m);
    assert_eq!(ballast, -BALLAST_Y_N_PER_M * y_m);
    let both = pads - BALLAST_Y_N_PER_M * y_m;
    assert!(
        (on_dof - both).abs() < 1e-6 * both.abs(),
        "{on_dof} against {both}"
    );
    // Just touching: a small share, growing continuously from 0 with the
    // vertical contact force.
    let (_, barely) = lateral_force_on_sleeper(&mut model, 9, 1e-3 + 1e-9, y_m);
    let (_, more) = lateral_force_on_sleeper(&mut model, 9, 1e-3 + 2e-9, y_m);
    assert!(
        barely < 0.0 && barely > -1e-3 * BALLAST_Y_N_PER_M * y_m,
        "{barely}"
    );
    assert!(
        (more / barely - 2.0).abs() < 1e-6,
        "{more} against {barely}"
    );
    // A bonded sleeper keeps the linear lateral ballast, lifted or not.
    let (_, bonded) = lateral_force_on_sleeper(&mut model, 4, -0.5e-3, y_m);
    assert_eq!(bonded, -BALLAST_Y_N_PER_M * y_m);
}

#[test]
fn the_static_solve_sees_the_voided_sleepers_lateral_dof_as_nonlinear() {
    let model = voided_track();
    let y = model.lateral_offset() + model.lateral.as_ref().unwrap().sleeper_y(9);
    assert!(model.nonlinear_dofs(&[]).contains(&y));
    // And the constant stiffness has only the railpads there.
    let diagonal = model.linear_stiffness().unwrap().diagonal();
    assert!((diagonal[y] - 2.0 * PAD_Y_N_PER_M).abs() < 1e-6 * PAD_Y_N_PER_M);
}

/// The restoring force sleeper by sleeper ([`CellPair`], the step's) is
/// the row-by-row product's bit for bit, on a track whose sleepers differ
/// in pattern (the voided sleeper's lateral ballast is outside the
/// matrices), with displacements and velocities of both signs and zeros.
#[test]
fn the_restoring_force_by_sleepers_is_the_row_products_bit_for_bit() {
    let mut model = voided_track();
    assert!(model.restoring_cells.is_some(), "the track's layout fits");
    let n = model.dof_count();
    let mut random = crate::random::SplitMix64::new(0x2545_f491_4f6c_dd1d);
    let mut rnd = || random.next_f64() - 0.5;
    for trial in 0..20 {
        let mut x: Vec<f64> = (0..n).map(|_| 1e-3 * rnd()).collect();
        let v: Vec<f64> = (0..n).map(|_| 0.1 * rnd()).collect();
        x[trial] = 0.0;
        x[n - 1 - trial] = -0.0;
        let (mut rows, mut cells) = (vec![0.0; n], vec![f64::NAN; n]);
        model.restoring_force_by_rows(&x, &v, &mut rows);
        model.restoring_force(&x, &v, &mut cells);
        let bits = |q: &[f64]| q.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&cells), bits(&rows), "trial {trial}");
    }
}
