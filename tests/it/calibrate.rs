//! `trackdyn calibrate`: a track fitted to a receptance comes back to the
//! track that made it; what the receptance cannot see is said, not fitted.
//! And `trackdyn receptance` on the moving-mass track, beside the full one.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::util::{assert_refused_with_one_line, copy_with, trackdyn, Rng};

/// Table 1's values (Lau & Hoff 2018, Table 1), the ones the target is made
/// from and the fits must find again.
const PAD_K: f64 = 300e6;
const PAD_C: f64 = 50e3;
const BALLAST_K: f64 = 280e6;
const BALLAST_C: f64 = 120e3;
const PAD_K_PATH: &str = "track.railpad.stiffness_n_per_m";
const PAD_C_PATH: &str = "track.railpad.damping_n_s_per_m";
const BALLAST_K_PATH: &str = "track.ballast.total_stiffness_n_per_m";
const BALLAST_C_PATH: &str = "track.ballast.total_damping_n_s_per_m";

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn at(v: &Value, path: &str) -> f64 {
    path.split('.')
        .fold(v, |v, k| &v[k])
        .as_f64()
        .unwrap_or_else(|| panic!("{path}"))
}

/// The Table 1 track's own receptance, every 2 Hz from 10 to 2000 Hz, as
/// `receptance --csv` writes it.
fn table1_target(dir: &Path) -> PathBuf {
    let csv = dir.join("target.csv");
    ok(&trackdyn(&[
        "receptance",
        "scenarios/paper_straight_track.json",
        "--step-hz",
        "2",
        "--csv",
        csv.to_str().unwrap(),
    ]));
    csv
}

/// The Table 1 track with the fields scaled.
fn perturbed(dir: &Path, scale: &[(&str, f64)]) -> PathBuf {
    let scale: Vec<(String, f64)> = scale.iter().map(|(p, f)| (p.to_string(), *f)).collect();
    copy_with(dir, "paper_straight_track.json", move |doc| {
        for (path, factor) in &scale {
            let mut here = &mut *doc;
            for k in path.split('.') {
                here = &mut here[k];
            }
            *here = serde_json::json!(here.as_f64().unwrap() * factor);
        }
    })
}

fn calibrate(dir: &Path, scenario: &Path, target: &[&str], parameters: &[&str]) -> (Value, Value) {
    let out = dir.join("calibrated.json");
    let report = dir.join("report.json");
    let joined = parameters.join(",");
    let mut args = vec!["calibrate", scenario.to_str().unwrap()];
    args.extend_from_slice(target);
    args.extend_from_slice(&[
        "--parameters",
        &joined,
        "-o",
        out.to_str().unwrap(),
        "--json",
        report.to_str().unwrap(),
        "--force",
    ]);
    ok(&trackdyn(&args));
    (read_json(&out), read_json(&report))
}

fn assert_within(got: f64, want: f64, tolerance: f64, what: &str) {
    assert!(
        (got / want - 1.0).abs() < tolerance,
        "{what}: {got:e} against {want:e}"
    );
}

/// The case: railpad +30 %, ballast −25 %, brought back within 2 %
/// from the track's own receptance (magnitude and phase, both positions).
#[test]
fn perturbed_stiffnesses_come_back() {
    let dir = tempfile::tempdir().unwrap();
    let target = table1_target(dir.path());
    let scenario = perturbed(dir.path(), &[(PAD_K_PATH, 1.3), (BALLAST_K_PATH, 0.75)]);
    let (cal, report) = calibrate(
        dir.path(),
        &scenario,
        &["--target-csv", target.to_str().unwrap()],
        &[PAD_K_PATH, BALLAST_K_PATH],
    );
    assert_within(at(&cal, PAD_K_PATH), PAD_K, 0.02, "railpad");
    assert_within(at(&cal, BALLAST_K_PATH), BALLAST_K, 0.02, "ballast");
    // The untouched values stay, and the note says what was fitted to what.
    assert_eq!(at(&cal, PAD_C_PATH), PAD_C);
    let note = cal["notes"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .as_str()
        .unwrap();
    assert!(
        note.contains("trackdyn calibrate") && note.contains("target.csv"),
        "{note}"
    );
    assert!(
        note.contains("track.railpad.stiffness_n_per_m 390000000 -> 300000000"),
        "{note}"
    );
    assert!(report["rms_residual_after"].as_f64().unwrap() < 1e-6);
    assert!(report["rms_residual_before"].as_f64().unwrap() > 0.05);
    // The calibrated scenario is one `trackdyn` runs.
    ok(&trackdyn(&[
        "validate",
        dir.path().join("calibrated.json").to_str().unwrap(),
    ]));
}

/// Stiffness and damping of both layers at once, each moved.
#[test]
fn stiffness_and_damping_come_back() {
    let dir = tempfile::tempdir().unwrap();
    let target = table1_target(dir.path());
    let scenario = perturbed(
        dir.path(),
        &[
            (PAD_K_PATH, 1.3),
            (BALLAST_K_PATH, 0.75),
            (PAD_C_PATH, 1.4),
            (BALLAST_C_PATH, 0.7),
        ],
    );
    let (cal, _) = calibrate(
        dir.path(),
        &scenario,
        &["--target-csv", target.to_str().unwrap()],
        &[PAD_K_PATH, BALLAST_K_PATH, PAD_C_PATH, BALLAST_C_PATH],
    );
    for (path, want) in [
        (PAD_K_PATH, PAD_K),
        (BALLAST_K_PATH, BALLAST_K),
        (PAD_C_PATH, PAD_C),
        (BALLAST_C_PATH, BALLAST_C),
    ] {
        assert_within(at(&cal, path), want, 0.02, path);
    }
}

/// A measurement is noisy: ±10 % on every magnitude, ±0.05 rad on every
/// phase (uniform, fixed seed). The fit still lands within 2 %, and the
/// standard deviation it reports covers its error.
#[test]
fn noise_on_the_target_does_not_break_the_fit() {
    let dir = tempfile::tempdir().unwrap();
    let clean = table1_target(dir.path());
    let text = std::fs::read_to_string(&clean).unwrap();
    let mut rng = Rng(0x5eed_cafe);
    let mut uniform = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    let mut noisy = String::new();
    for (i, line) in text.lines().enumerate() {
        if i == 0 {
            noisy.push_str(line);
        } else {
            let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
            let out: Vec<String> = cells
                .iter()
                .enumerate()
                .map(|(k, v)| match k {
                    0 => format!("{v}"),
                    k if k % 2 == 1 => format!("{:e}", v * (1.0 + 0.1 * uniform())),
                    _ => format!("{}", v + 0.05 * uniform()),
                })
                .collect();
            noisy.push_str(&out.join(","));
        }
        noisy.push('\n');
    }
    let target = dir.path().join("noisy.csv");
    std::fs::write(&target, noisy).unwrap();
    let scenario = perturbed(dir.path(), &[(PAD_K_PATH, 1.3), (BALLAST_K_PATH, 0.75)]);
    let (cal, report) = calibrate(
        dir.path(),
        &scenario,
        &["--target-csv", target.to_str().unwrap()],
        &[PAD_K_PATH, BALLAST_K_PATH],
    );
    for (k, (path, want)) in [(PAD_K_PATH, PAD_K), (BALLAST_K_PATH, BALLAST_K)]
        .into_iter()
        .enumerate()
    {
        let got = at(&cal, path);
        assert_within(got, want, 0.02, path);
        let sd = report["parameters"][k]["relative_standard_deviation"]
            .as_f64()
            .unwrap();
        assert!(
            sd > 0.0 && (got / want - 1.0).abs() < 4.0 * sd,
            "{path}: {got:e}, sd {sd}"
        );
    }
}

/// The vertical receptance cannot see the lateral railpad: it is reported
/// as not fitted and kept, while the vertical pad beside it is fitted.
#[test]
fn a_parameter_the_receptance_cannot_see_is_not_fitted() {
    let dir = tempfile::tempdir().unwrap();
    let target = table1_target(dir.path());
    let lateral = "track.lateral.railpad.stiffness_n_per_m";
    let scenario = copy_with(dir.path(), "paper_straight_track.json", |doc| {
        doc["track"]["railpad"]["stiffness_n_per_m"] = serde_json::json!(PAD_K * 1.3);
        doc["track"]["lateral"] = serde_json::json!({
            "enabled": true,
            "rail_bending_stiffness_n_m2": 1.0752e6,
            "railpad": {"stiffness_n_per_m": 40e6, "damping_n_s_per_m": 50e3},
            "ballast": {"stiffness_n_per_m": 10e6, "damping_n_s_per_m": 90e3}
        });
    });
    let (cal, report) = calibrate(
        dir.path(),
        &scenario,
        &["--target-csv", target.to_str().unwrap()],
        &[PAD_K_PATH, lateral],
    );
    assert_within(at(&cal, PAD_K_PATH), PAD_K, 0.02, "railpad");
    assert_eq!(at(&cal, lateral), 40e6);
    let p = &report["parameters"][1];
    assert_eq!(p["fitted"], false);
    assert!(
        p["unidentifiable"]
            .as_str()
            .unwrap()
            .contains("does not depend on it"),
        "{p}"
    );
}

/// The paper's way (Section 3.2): resonances read from the literature.
/// From the Table 1 track's own three principal peaks above the sleeper,
/// the perturbed track comes back within 2 %.
#[test]
fn resonances_as_the_target() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("own.json");
    ok(&trackdyn(&[
        "receptance",
        "scenarios/paper_straight_track.json",
        "--json",
        json.to_str().unwrap(),
    ]));
    let own = read_json(&json);
    let peaks: Vec<f64> = own["positions"][0]["peaks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["frequency_hz"].as_f64().unwrap())
        .take(3)
        .collect();
    // Track (about 121 Hz), pad (about 494 Hz) and pinned–pinned (about 901 Hz).
    assert!(
        peaks[0] < 200.0 && peaks[1] > 400.0 && peaks[2] > 800.0,
        "{peaks:?}"
    );
    let target = dir.path().join("peaks.json");
    std::fs::write(
        &target,
        serde_json::json!({ "peaks_hz": peaks }).to_string(),
    )
    .unwrap();
    let scenario = perturbed(dir.path(), &[(PAD_K_PATH, 1.3), (BALLAST_K_PATH, 0.75)]);
    let (cal, report) = calibrate(
        dir.path(),
        &scenario,
        &["--target-peaks", target.to_str().unwrap()],
        &[PAD_K_PATH, BALLAST_K_PATH],
    );
    assert_within(at(&cal, PAD_K_PATH), PAD_K, 0.02, "railpad");
    assert_within(at(&cal, BALLAST_K_PATH), BALLAST_K, 0.02, "ballast");
    let after = report["matched_peaks_after_hz"].as_array().unwrap();
    for (a, want) in after.iter().zip(&peaks) {
        assert_within(a.as_f64().unwrap(), *want, 0.002, "peak");
    }
}

#[test]
fn bad_calibrations_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let target = table1_target(dir.path());
    let t = target.to_str().unwrap();
    let out = dir.path().join("out.json");
    let o = out.to_str().unwrap();
    let bad_csv = dir.path().join("bad.csv");
    std::fs::write(
        &bad_csv,
        "frequency_hz,above_sleeper_magnitude_m_per_n\n10,1e-9\n20,abc\n",
    )
    .unwrap();
    let existing = dir.path().join("existing.json");
    std::fs::write(&existing, "{}").unwrap();
    let s = "scenarios/paper_straight_track.json";
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec![
                "--target-csv",
                t,
                "--parameters",
                "track.railpad.stifness_n_per_m",
            ],
            vec!["--parameters", "stifness", "not a number field"],
        ),
        (
            vec![
                "--target-csv",
                t,
                "--parameters",
                "track.ballast.end_spring_inset_m=0.5:1",
            ],
            vec!["--parameters", "bounds"],
        ),
        (
            vec!["--target-csv", "no/such.csv", "--parameters", PAD_K_PATH],
            vec!["--target-csv", "no/such.csv", "cannot read"],
        ),
        (
            vec![
                "--target-csv",
                bad_csv.to_str().unwrap(),
                "--parameters",
                PAD_K_PATH,
            ],
            vec!["bad.csv", "line 3", "not a number"],
        ),
        (
            vec![
                "--target-csv",
                t,
                "--parameters",
                PAD_K_PATH,
                "--positions",
                "rail_mass",
            ],
            vec!["--positions", "rail_mass"],
        ),
        (
            vec![
                "--target-csv",
                t,
                "--parameters",
                PAD_K_PATH,
                "--weights",
                "mid_span=-1",
            ],
            vec!["--weights"],
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["calibrate", s];
        args.extend(extra);
        args.extend(["-o", o]);
        assert_refused_with_one_line(&trackdyn(&args), &want);
        assert!(!out.exists(), "{args:?} wrote its output");
    }
    let args = [
        "calibrate",
        s,
        "--target-csv",
        t,
        "--parameters",
        PAD_K_PATH,
        "-o",
        existing.to_str().unwrap(),
    ];
    assert_refused_with_one_line(&trackdyn(&args), &["existing.json"]);
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "{}");
    let args = [
        "calibrate",
        "scenarios/straight_80kmh_moving_mass.json",
        "--target-csv",
        t,
        "--parameters",
        "track.railpad.stiffness_n_per_m",
        "--sleeper",
        "3",
        "-o",
        o,
    ];
    assert_refused_with_one_line(&trackdyn(&args), &["--sleeper", "moving-mass"]);
    // A hanging sleeper's ballast has no single stiffness: a linear fit refuses it.
    let voided = copy_with(dir.path(), "paper_straight_track.json", |doc| {
        doc["track"]["sleeper_overrides"] = serde_json::json!([{"ids": [25], "void_m": 0.001}]);
    });
    let args = [
        "calibrate",
        voided.to_str().unwrap(),
        "--target-csv",
        t,
        "--parameters",
        PAD_K_PATH,
        "-o",
        o,
    ];
    assert_refused_with_one_line(&trackdyn(&args), &["void_m", "linear analysis"]);
    assert!(!out.exists());
}

/// The paper's Figure 4 test: the moving-mass unit's receptance at its
/// rail mass. With Table 1's values it shows the track resonance near the
/// full track's ("nearly the same", Section 3.2) but no pinned–pinned
/// resonance ("missing because of the absence of the beam element").
#[test]
fn moving_mass_receptance_beside_the_full_track() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("both.json");
    let svg = dir.path().join("both.svg");
    let text = ok(&trackdyn(&[
        "receptance",
        "scenarios/paper_straight_track.json",
        "scenarios/straight_80kmh_moving_mass.json",
        "--json",
        json.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]));
    assert!(text.contains("(moving-mass unit)"), "{text}");
    assert!(text.contains("rail mass"), "{text}");
    let doc = read_json(&json);
    let scenarios = doc["scenarios"].as_array().unwrap();
    assert_eq!(scenarios.len(), 2);
    assert_eq!(scenarios[1]["track_model"], "moving_mass");
    let peaks = |s: &Value, k: usize| -> Vec<f64> {
        s["positions"][k]["peaks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["frequency_hz"].as_f64().unwrap())
            .collect()
    };
    let full = peaks(&scenarios[0], 0);
    let unit = peaks(&scenarios[1], 0);
    assert_eq!(scenarios[1]["positions"][0]["name"], "rail_mass");
    assert_eq!(scenarios[1]["positions"][1]["name"], "sleeper");
    assert!(scenarios[1]["positions"][0].get("s_m").is_none());
    // The track resonances within 10 %: the unit's two-mass heave (124.5 Hz
    // by hand for Table 1) against the beam's ~121 Hz.
    assert!(
        (unit[0] / full[0] - 1.0).abs() < 0.10,
        "{unit:?} vs {full:?}"
    );
    // Pinned–pinned: sqrt(4 EI / (L J)) / 2π = 908 Hz for Table 1 (the
    // lumped beam's formula); the full track has a peak within 2 % of it,
    // the unit none within 10 %.
    let f_pp = (4.0 * 6.11e6_f64 / (0.6 * 1.25)).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        full.iter().any(|f| (f / f_pp - 1.0).abs() < 0.02),
        "{full:?}"
    );
    assert!(
        !unit.iter().any(|f| (f / f_pp - 1.0).abs() < 0.10),
        "{unit:?}"
    );
    let plot = std::fs::read_to_string(&svg).unwrap();
    for name in [
        "paper_straight_track.json: above sleeper 25",
        "straight_80kmh_moving_mass.json: rail mass",
    ] {
        assert!(plot.contains(name), "{name} not in the plot's legend");
    }
    // One CSV holds one scenario.
    let csv = dir.path().join("r.csv");
    assert_refused_with_one_line(
        &trackdyn(&[
            "receptance",
            "scenarios/paper_straight_track.json",
            "scenarios/straight_80kmh_moving_mass.json",
            "--csv",
            csv.to_str().unwrap(),
        ]),
        &["--csv", "one scenario"],
    );
    assert!(!csv.exists());
}
