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
