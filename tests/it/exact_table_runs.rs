//! Runs with Kalker's exact theory from the shipped table
//! (`contact.tangential_model = "exact_table"`, `docs/tangential-contact.md`).

use crate::util::{copy_with, run_quiet};

/// The coupled turnout run started in the turnout's R 760 m curve (the
/// third window of the recording digests, s = 75.704 m) finds its static
/// equilibrium with the exact table and runs. It did not (Newton stalled at
/// 7.9e5 N): the table's lookup was summed in f32, whose rounding swamped
/// the finite-difference Jacobian, and beyond the table's axis ratios the
/// forces jumped to FASTSIM's (tests of `kalker_exact_table`).
#[test]
fn coupled_turnout_in_the_curve_finds_its_equilibrium() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = copy_with(
        dir.path(),
        "paper_turnout_diverging_80kmh_coupled.json",
        |doc| {
            doc["contact"]["tangential_model"] = serde_json::json!("exact_table");
            doc["run"]["start_s_m"] = serde_json::json!(75.704);
            doc["run"]["duration_s"] = serde_json::json!(0.01);
        },
    );
    let out = dir.path().join("run.mcap");
    let o = run_quiet(&scenario, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::metadata(&out).unwrap().len() > 0);
}

/// Kalker's exact theory from the shipped table is the runs' default: a
/// scenario that names no tangential model (none of the shipped ones does)
/// runs with it, and `fastsim` is still an option a scenario can name.
#[test]
fn the_exact_table_is_the_runs_default() {
    use trackdyn::scenario::TangentialModelKind;
    for name in crate::shipped::SHIPPED_SCENARIOS {
        let doc: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(
                std::path::Path::new(crate::util::ROOT)
                    .join("scenarios")
                    .join(name),
            )
            .unwrap(),
        )
        .unwrap();
        assert!(
            doc["contact"].get("tangential_model").is_none(),
            "{name} names a model"
        );
        let loaded = crate::util::load(name);
        if let Some(contact) = loaded.scenario.contact.as_ref() {
            assert_eq!(
                contact.tangential_model,
                TangentialModelKind::ExactTable,
                "{name}"
            );
        }
    }
    let named: trackdyn::scenario::ContactSpec = serde_json::from_value(serde_json::json!({
        "wheel_profile": "S1002", "rail_profile": "60E1", "rail_inclination": "1:40",
        "gauge_m": 1.435, "friction": 0.4, "normal_model": "hertz",
        "tangential_model": "fastsim"
    }))
    .unwrap();
    assert_eq!(named.tangential_model, TangentialModelKind::Fastsim);
}

/// Issue 19: the voided crossing's run with `"tangential_model":
/// "fastsim"` finds its static equilibrium and runs. It did not (Newton
/// cycled between 10 N and 40 N residuals at `wheelset_2.z` and
/// `wheelset_4.z` for 150 iterations): the left wheels of wheelsets 2 and 4
/// have a tread point where the turnout's contact search found one or the
/// other of two twin minima of the profiles' interpolated gap 18 µm apart,
/// and the point's normal force jumped by 51 N between them
/// (`contact::along_track`'s test of twin minima). The search now finds the
/// minimum of the profiles' fitted shapes, one point continuous in the pose.
#[test]
fn voided_crossing_with_fastsim_finds_its_equilibrium() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = copy_with(
        dir.path(),
        "paper_turnout_diverging_80kmh_coupled_voided_crossing.json",
        |doc| {
            doc["contact"]["tangential_model"] = serde_json::json!("fastsim");
            doc["run"]["duration_s"] = serde_json::json!(0.005);
        },
    );
    let out = dir.path().join("run.mcap");
    let o = run_quiet(&scenario, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::metadata(&out).unwrap().len() > 0);
}

/// The right wheel's Q, step by step, of the leading wheelset between
/// `from_m` and `to_m` (its position along the route).
struct WheelQ {
    from_m: f64,
    to_m: f64,
    q_n: Vec<f64>,
}

impl trackdyn::sim::run::Observer for WheelQ {
    fn sample(&mut self, s: &trackdyn::sim::run::Sample<'_>) -> Result<(), String> {
        let sys = s.system;
        let s_w = sys.wheelset_s_m(0, s.s_m);
        if (self.from_m..self.to_m).contains(&s_w) {
            self.q_n.push(sys.wheels[0][1].vertical_force_n());
        }
        Ok(())
    }
}

/// Issue 19: where the nearly conformal S1002/60E1 tread changes lobe, the
/// wheel's force goes over from one lobe to the other without a jump. The
/// trailing turnout's leading right wheel does so at s = 113.09 m (3 m
/// behind the toe, where the inclination returns to 1:40): a second
/// minimum of the gap is born 3.5 mm from the first, both overlap, and the
/// first dies 1.7 ms later. Sampled every step (10 kHz) from 113.0 to
/// 113.2 m, the largest change of Q from one step to the next was, measured
/// on 2026-12-18: 22.1 kN on branch `voided10` (the fitted-shape search
/// with the lobes' sharing on the interpolant's gap, its seeds merging and
/// parting the old lobe's two fitted minima, its descent giving up at one:
/// Q peak 84.4 kN); 6.0 kN on main before it (the interpolant's minima; peak
/// 66.0 kN); 4.4 kN now (the new lobe's share rising over 0.3 ms; peak
/// 67.5 kN). The bound, 10 kN, lies between a lobe's share going over
/// continuously and one lost or found with its load.
#[test]
fn the_trailing_turnouts_lobe_change_has_no_force_jump() {
    let mut loaded = trackdyn::scenario::load(
        &std::path::Path::new(crate::util::ROOT)
            .join("scenarios/turnout_diverging_trailing_80kmh_coupled.json"),
    )
    .unwrap();
    let run = loaded.scenario.run.as_mut().unwrap();
    run.duration_s = trackdyn::scenario::Positive(4.075);
    run.recording_rate_hz = trackdyn::scenario::Positive(1e4);
    let mut setup = trackdyn::sim::build::build(&loaded).unwrap();
    let mut q = WheelQ {
        from_m: 113.0,
        to_m: 113.2,
        q_n: Vec::new(),
    };
    trackdyn::sim::run::run(
        &mut setup,
        &mut q,
        &mut |_| {},
        &std::sync::atomic::AtomicBool::new(false),
    )
    .unwrap();
    assert!(q.q_n.len() > 80, "{} steps in the window", q.q_n.len());
    let (jump, at) = q
        .q_n
        .windows(2)
        .enumerate()
        .map(|(k, w)| ((w[1] - w[0]).abs(), k))
        .fold((0.0, 0), |m, x| if x.0 > m.0 { x } else { m });
    let peak = q.q_n.iter().copied().fold(0.0, f64::max);
    eprintln!("largest step change {jump:.0} N at step {at}, peak {peak:.0} N");
    assert!(
        jump < 10e3,
        "Q jumped by {jump:.0} N in one step (step {at} of the window)"
    );
}
