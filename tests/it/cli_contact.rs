//! `trackdyn contact` as a process: JSON layout (docs/recording-contract.md), CSV rows, exit
//! codes and one-line errors for bad input.

use crate::util::{assert_refused_with_one_line, command};

#[test]
fn json_and_csv_layout() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("c.json");
    let csv = dir.path().join("c.csv");
    let out = command()
        .args(["contact", "S1002", "60E1", "--inclination", "1:40"])
        .args([
            "--lateral-min-m",
            "-0.008",
            "--lateral-max-m",
            "0.008",
            "--lateral-step-m",
            "0.002",
        ])
        .arg("--json")
        .arg(&json)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("equivalent conicity"), "{stdout}");

    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 9);
    for row in rows {
        for key in [
            "lateral_displacement_m",
            "rolling_radius_difference_m",
            "roll_rad",
        ] {
            assert!(row[key].is_f64(), "{key} in {row}");
        }
        for wheel in ["left", "right"] {
            let points = row[wheel]["points"].as_array().unwrap();
            assert!(!points.is_empty());
            for p in points {
                for key in [
                    "rail_y_m",
                    "wheel_y_m",
                    "contact_angle_rad",
                    "rolling_radius_m",
                ] {
                    assert!(p[key].is_f64(), "{key} in {p}");
                }
            }
        }
    }
    // Moving 8 mm to the left puts the left wheel in flange contact.
    let last = &rows[8];
    assert!((last["lateral_displacement_m"].as_f64().unwrap() - 0.008).abs() < 1e-12);
    assert!(
        last["left"]["points"][0]["contact_angle_rad"]
            .as_f64()
            .unwrap()
            > 0.8
    );
    assert!(last["rolling_radius_difference_m"].as_f64().unwrap() > 0.015);
    let g = v["equivalent_conicity_3mm"].as_f64().unwrap();
    assert!((0.15..0.25).contains(&g), "{g}");

    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("lateral_displacement_m,roll_rad,"));
    let rows: Vec<&str> = lines.collect();
    assert!(rows.len() >= 18, "one row per displacement and point");
    assert!(rows.iter().all(|r| r.split(',').count() == 12));
}

fn fails_with_one_line(args: &[&str], expect: &str) {
    let out = command().args(args).output().unwrap();
    assert_refused_with_one_line(&out, &[expect]);
}

#[test]
fn bad_profile_file_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("worn.csv");
    std::fs::write(&bad, "y_mm,z_mm\n0,0\n1,0.1\n0.5,0.2\n2,0.3\n3,0.4\n").unwrap();
    let bad_s = bad.to_str().unwrap();
    fails_with_one_line(&["contact", "S1002", bad_s], bad_s);
    fails_with_one_line(
        &["contact", "/nonexistent/w.prw", "60E1"],
        "/nonexistent/w.prw",
    );
}

#[test]
fn bad_arguments_exit_2() {
    fails_with_one_line(
        &["contact", "S1002", "60E1", "--inclination", "1/40"],
        "--inclination",
    );
    fails_with_one_line(
        &[
            "contact",
            "S1002",
            "60E1",
            "--lateral-min-m",
            "0.01",
            "--lateral-max-m",
            "-0.01",
        ],
        "--lateral-min-m",
    );
    fails_with_one_line(
        &["contact", "S1002", "60E1", "--lateral-step-m", "0"],
        "--lateral-step-m",
    );
}
