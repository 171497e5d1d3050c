//! The static equilibrium before a run where the first guess leaves
//! Newton's method crawling (docs/model.md, "The static equilibrium's
//! second starting point").

use trackdyn::scenario;
use trackdyn::sim::equilibrium::EquilibriumError;
use trackdyn::sim::{build, run};
use trackdyn::vehicle::GRAVITY_M_S2;

use crate::util::copy_with;

/// The shipped coupled turnout started at s = 56 m (wheelsets 1 and 2 at
/// 66.8 and 64.2 m, in the switch panel): the first guess puts the right
/// wheels of both 0.46 mm into their rails and leaves the left ones clear
/// of theirs, and Newton's method with its 1 mm step limit ended after 200
/// iterations 1.6e4 N from the balance (main at 8131168). From each wheel's
/// own gap it finds the equilibrium: the forces balance to the run's
/// tolerance and the wheels carry the vehicle's weight.
#[test]
fn the_turnout_run_from_56_m_finds_its_static_equilibrium() {
    let iterations = balanced_start_of_the_turnout_at(56.0);
    eprintln!("56 m: {iterations} iterations");
}

/// The shipped coupled turnout started at s = 80 m, every wheelset in the
/// diverging route's 760 m curve: the carbody sways about 4.5 cm on its
/// secondary suspension there. With the static solve's 1 mm step limit
/// over every DOF that sway took the whole step down to 2 % and the solve
/// 48 iterations (main at c0ec82c); the limit holds the wheelsets and the
/// track only (`Dynamics::step_limited`), and the solve takes 6.
#[test]
fn the_turnout_run_in_its_curve_finds_its_static_equilibrium_without_crawling() {
    let iterations = balanced_start_of_the_turnout_at(80.0);
    assert!(iterations <= 12, "{iterations} iterations");
}

/// The shipped coupled turnout started at s = 57 m: from the first guess
/// Newton crawls to its balance in 147 iterations (main at 8d9e995); the
/// seated guess, tried after 40, converges in 8 (docs/model.md, "The
/// static solve's attempts").
#[test]
fn a_crawling_first_attempt_gives_way_to_the_seated_guess() {
    let iterations = balanced_start_of_the_turnout_at(57.0);
    assert!(iterations <= 12, "{iterations} iterations");
}

/// Builds the shipped coupled turnout started at `start_s_m`, solves its
/// static equilibrium and checks it: the forces balance to the run's
/// tolerance and the wheels carry the vehicle's weight, each near its
/// static load. Returns Newton's iterations.
fn balanced_start_of_the_turnout_at(start_s_m: f64) -> usize {
    let mut setup = turnout_from(start_s_m);
    let start = run::prepare(&mut setup).unwrap();
    let sys = &setup.system;
    // The run's tolerance (`run::prepare`) is 1e-6 of the static wheel
    // load, or every remaining force moving its DOF by less than 0.1 µm
    // through the DOF's own stiffness (`equilibrium::Unknowns::negligible`),
    // which lets a few N or N m remain: 1.5 left at 56 m (whose first guess
    // starts at 7.1e5 N), 6.8 at 80 m. A thousandth of a wheel's load
    // (56 N) is far below both guesses' forces and above those.
    let wheel_load_n = sys.vehicle.static_wheel_load_n();
    assert!(
        start.equilibrium.residual < 1e-3 * wheel_load_n,
        "{} N",
        start.equilibrium.residual
    );
    // The wheels carry the weight of the vehicle of
    // scenarios/vehicles/manchester_benchmark.json (no cant in the turnout:
    // the frame's forces are horizontal).
    let weight_n = sys.vehicle.total_mass_kg() * GRAVITY_M_S2;
    let q: Vec<f64> = sys
        .wheels
        .iter()
        .flat_map(|w| w.iter().map(|f| f.vertical_force_n()))
        .collect();
    let sum: f64 = q.iter().sum();
    eprintln!("Q {q:.0?} N, sum {sum:.1} N, weight {weight_n:.1} N");
    assert!(
        (sum - weight_n).abs() < 1e-3 * weight_n,
        "{sum} vs {weight_n}"
    );
    // Every wheel in contact and near its static load: the start at 57 m,
    // which converged before the second starting point, has Q of 52 to
    // 57 kN.
    for (k, qk) in q.iter().enumerate() {
        assert!(
            (0.7 * wheel_load_n..1.3 * wheel_load_n).contains(qk),
            "wheel {k}: {qk} N of {wheel_load_n} N"
        );
    }
    start.equilibrium.iterations
}

/// The shipped coupled turnout started at s = 95.5 m, its leading wheelset
/// at 106.3 m on the crossing's wing rail where its load passes to the nose:
/// neither starting point converges (docs/model.md, "The static
/// equilibrium's second starting point": from the first guess 1.0e6 N are
/// left after 200 iterations, from the seated one 2.3e4 N). The error is the
/// closer attempt's and says where the wheelsets stand, so that a user can
/// move the start. When this start converges, this test is to become one
/// like the 56 m one above.
#[test]
fn a_start_without_static_equilibrium_reports_the_closer_attempt_and_where_the_wheelsets_stand() {
    let mut setup = turnout_from(95.5);
    let Err(run::RunError::Equilibrium(error)) = run::prepare(&mut setup) else {
        panic!("the start at 95.5 m found an equilibrium: update docs/model.md and this test");
    };
    let EquilibriumError::NoConvergence {
        residual_n,
        ref dof_name,
        ..
    } = error
    else {
        panic!("{error}");
    };
    // The seated attempt's residual, not the first guess's 1.0e6 N.
    assert!(residual_n < 1e5, "{error}");
    assert!(dof_name.starts_with("wheelset_"), "{error}");
    // The wheelsets' places: the carbody at 95.5 m and the wheelsets of
    // scenarios/vehicles/manchester_benchmark.json at ±(9.5 ± 1.28) m.
    let message = error.to_string();
    assert!(
        message.contains("with the wheelsets at s = 106.28, 103.72, 87.28, 84.72 m")
            && message.contains("run.start_s_m"),
        "{message}"
    );
}

/// The shipped coupled turnout's model, started at `start_s_m` for 0.01 s.
fn turnout_from(start_s_m: f64) -> build::RunSetup {
    let dir = tempfile::tempdir().unwrap();
    let path = copy_with(
        dir.path(),
        "paper_turnout_diverging_80kmh_coupled.json",
        |doc| {
            doc["run"]["start_s_m"] = serde_json::json!(start_s_m);
            doc["run"]["duration_s"] = serde_json::json!(0.01);
        },
    );
    let loaded = scenario::load(&path).unwrap();
    build::build(&loaded).unwrap()
}
