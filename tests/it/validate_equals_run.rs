//! `trackdyn validate` accepts exactly what `trackdyn run` accepts and
//! refuses exactly what it refuses, with the same message: both commands as
//! processes on every shipped scenario and on a set of mutations of them
//! (fields out of range, settings that contradict each other, time steps
//! beyond the stability limits, runs that leave the track).

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::{json, Value};

use crate::shipped;
use crate::util::trackdyn;

/// `scenarios/NAME` as JSON, its file references made absolute so that a
/// copy can live in a temporary folder.
fn shipped(name: &str) -> Value {
    let path = shipped::shipped_scenarios()
        .into_iter()
        .find(|p| p.ends_with(name))
        .unwrap();
    let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let folder = path.parent().unwrap();
    for field in ["vehicle", "turnout", "track"] {
        if let Some(Value::String(file)) = doc.get(field) {
            doc[field] = json!(folder.join(file));
        }
    }
    doc
}

/// Runs `validate` and `run` on `doc` written to `dir/name`; returns the
/// exit code both gave, or fails naming the difference.
fn judged_alike(dir: &Path, name: &str, doc: &Value) -> i32 {
    let scenario = dir.join(name);
    std::fs::write(&scenario, serde_json::to_string_pretty(doc).unwrap()).unwrap();
    let s = scenario.to_str().unwrap();
    let validate = trackdyn(&["validate", s]);
    let out: PathBuf = dir.join(format!("{name}.mcap"));
    let run = trackdyn(&["run", s, "-o", out.to_str().unwrap(), "--quiet"]);
    let text = |o: &Output| String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(
        validate.status.code(),
        run.status.code(),
        "{name}: validate says {:?}, run says {:?}",
        text(&validate),
        text(&run)
    );
    if run.status.success() {
        assert!(out.exists(), "{name}: run wrote no recording");
    } else {
        assert_eq!(text(&validate), text(&run), "{name}: the messages differ");
        assert!(!out.exists(), "{name}: a refused run left a recording");
    }
    run.status.code().unwrap()
}

/// A run of `doc` cut to `duration_s`, so that an accepted one is quick.
fn short(mut doc: Value, duration_s: f64) -> Value {
    doc["run"]["duration_s"] = json!(duration_s);
    doc
}

#[test]
fn validate_and_run_agree_on_the_shipped_scenarios_and_their_mutations() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut cases: Vec<(String, Value, i32)> = Vec::new();
    let with_run: Vec<&str> = shipped::SHIPPED_SCENARIOS
        .iter()
        .copied()
        .filter(|n| shipped(n).get("run").is_some())
        .collect();
    assert!(with_run.len() >= 5, "{with_run:?}");
    for name in &with_run {
        let doc = shipped(name);
        let stem = name.trim_end_matches(".json");
        // The shipped run itself, shortened to a few steps: accepted.
        cases.push((format!("{stem}.short"), short(doc.clone(), 0.002), 0));
        // Half the step is always stable: accepted (not repeated for the
        // turnout, whose set-up is the costly one).
        if !name.contains("turnout") {
            let mut half = short(doc.clone(), 0.002);
            let dt = doc["run"]["time_step_s"].as_f64().unwrap();
            half["run"]["time_step_s"] = json!(dt / 2.0);
            cases.push((format!("{stem}.half_step"), half, 0));
        }
        // Beyond the explicit units' stability limit (the case is
        // the straight coupled scenario at 5e-4 s): refused.
        let mut big = doc.clone();
        big["run"]["time_step_s"] = json!(5e-3);
        big["run"]["recording_rate_hz"] = json!(200.0);
        cases.push((format!("{stem}.step_5e-3"), big, 2));
        // Past the end of the track: refused.
        let mut long = doc.clone();
        long["run"]["duration_s"] = json!(100.0);
        cases.push((format!("{stem}.too_long"), long, 2));
        // Before the start of the track: refused. −1 m puts every vehicle's
        // wheels off the track; 0.5 m does so only for vehicles with
        // wheelsets behind the carbody, not for the quarter car.
        let mut early = doc.clone();
        early["run"]["start_s_m"] = json!(-1.0);
        cases.push((format!("{stem}.too_early"), early, 2));
        // A recording rate that does not divide the step: refused.
        let mut rate = doc.clone();
        rate["run"]["recording_rate_hz"] = json!(7.0);
        cases.push((format!("{stem}.rate"), rate, 2));
        // Both speeds: refused.
        let mut both = doc.clone();
        both["run"]["speed_m_s"] = json!(10.0);
        cases.push((format!("{stem}.two_speeds"), both, 2));
        // Every field of `run` removed, zeroed, negated, made a string.
        for (field, value) in doc["run"].as_object().unwrap() {
            let mut removed = short(doc.clone(), 0.002);
            removed["run"].as_object_mut().unwrap().remove(field);
            let expect = if field == "duration_s" {
                2
            } else {
                -1 // required or defaulted: the two must merely agree
            };
            cases.push((format!("{stem}.remove_{field}"), removed, expect));
            if value.is_number() {
                for (what, v) in [
                    ("zero", json!(0.0)),
                    ("negative", json!(-1.0)),
                    ("string", json!("1")),
                ] {
                    let mut m = doc.clone();
                    m["run"][field] = v;
                    cases.push((format!("{stem}.{field}_{what}"), m, 2));
                }
            }
        }
        // Contradictions across sections.
        let mut integrator = short(doc.clone(), 0.002);
        integrator["run"]["integrator"] = json!("implicit_moving_mass");
        let expect = if name.contains("moving_mass") && !name.contains("turnout") {
            0
        } else {
            2
        };
        cases.push((format!("{stem}.implicit"), integrator, expect));
        let mut friction = doc.clone();
        friction["contact"]["friction"] = json!(-0.3);
        cases.push((format!("{stem}.friction"), friction, 2));
    }
    // The receptance scenario has no `run`: `run` refuses it and so does
    // `validate` when given a `run` it cannot satisfy.
    let mut no_vehicle = shipped("paper_straight_track.json");
    no_vehicle["run"] = shipped("straight_80kmh_coupled.json")["run"].clone();
    cases.push((
        "paper_straight_track.run_without_vehicle".into(),
        no_vehicle,
        2,
    ));

    assert!(cases.len() > 80, "{} cases", cases.len());
    let (mut accepted, mut refused) = (0, 0);
    for (name, doc, expect) in &cases {
        let code = judged_alike(d, &format!("{name}.json"), doc);
        if *expect >= 0 {
            assert_eq!(code, *expect, "{name}");
        }
        if code == 0 {
            accepted += 1;
        } else {
            refused += 1;
        }
    }
    assert!(
        accepted >= 8 && refused >= 60,
        "{accepted} accepted, {refused} refused"
    );
}

#[test]
fn validate_names_what_run_needs_on_a_scenario_without_run() {
    let path = shipped::shipped_scenarios()
        .into_iter()
        .find(|p| p.ends_with("paper_straight_track.json"))
        .unwrap();
    let s = path.to_str().unwrap();
    let validate = trackdyn(&["validate", s]);
    assert!(validate.status.success());
    let text = String::from_utf8_lossy(&validate.stdout);
    assert!(
        text.contains("no `run` section") && text.contains("`trackdyn run` needs one"),
        "{text}"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.mcap");
    let run = trackdyn(&["run", s, "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("run: required by `trackdyn run`"));
}
