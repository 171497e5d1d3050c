//! The vehicle topologies (docs/vehicles.md) as a user runs them: each
//! shipped one runs, records topics for exactly its bodies, replays them and
//! gives KPIs against its own static wheel load; the quarter car's wheel load
//! carries the sleeper-passing tone; a bad vehicle file is refused in one
//! line that names the file and the field.

use std::path::{Path, PathBuf};
use std::process::Command;

use prost::Message;
use trackdyn::record::schemas::{BodyState, WheelRailContact};
use trackdyn::study::spectrum::Spectrum;

use crate::util::{assert_refused_with_one_line, copy_with, short_copy, BIN, ROOT};

/// Runs `scenario` into `dir/NAME.mcap` and returns the recording.
fn record(dir: &Path, scenario: &Path) -> Vec<u8> {
    let out = dir
        .join(scenario.file_name().unwrap())
        .with_extension("mcap");
    let o = Command::new(BIN)
        .args(["run", scenario.to_str().unwrap(), "-o"])
        .arg(&out)
        .args(["--quiet", "--force"])
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}: {}",
        scenario.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    std::fs::read(out).unwrap()
}

/// Every message of `topic`, decoded.
fn messages<M: Message + Default>(recording: &[u8], topic: &str) -> Vec<M> {
    mcap::MessageStream::new(recording)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == topic)
        .map(|m| M::decode(m.data.as_ref()).unwrap())
        .collect()
}

/// `wheelset_<i>/<side>` of every wheel of `wheelsets` wheelsets.
fn wheels(wheelsets: usize) -> Vec<String> {
    (1..=wheelsets)
        .flat_map(|i| ["left", "right"].map(|side| format!("wheelset_{i}/{side}")))
        .collect()
}

/// The topics of a recording.
fn topics(recording: &[u8]) -> std::collections::BTreeSet<String> {
    let summary = mcap::Summary::read(recording).unwrap().unwrap();
    summary.channels.values().map(|c| c.topic.clone()).collect()
}

#[test]
fn quarter_car_wheel_load_shows_the_sleeper_passing_tone_and_its_harmonic() {
    // 80 km/h over sleepers 0.6 m apart: the wheel meets the stiffer track
    // above each sleeper 80 / 3.6 / 0.6 = 37.04 Hz, a periodic excitation
    // whose harmonics are its multiples (74.07 Hz, ...). 2 s of the shipped
    // scenario, recorded at 1000 Hz: 0.5 Hz bins.
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_copy(dir.path(), "quarter_car_80kmh_coupled.json", 2.0);
    let recording = record(dir.path(), &scenario);
    let tone_hz = 80.0 / 3.6 / 0.6;
    for side in ["left", "right"] {
        let q: Vec<f64> =
            messages::<WheelRailContact>(&recording, &format!("/contact/wheelset_1/{side}"))
                .iter()
                .map(|m| m.vertical_force_n)
                .collect();
        assert_eq!(q.len(), 2001, "{side}");
        let spectrum = Spectrum::of(&q, 1000.0, 200.0);
        // Peaks that stand out of their neighbourhood by ±5 Hz, between
        // 10 Hz (above the sprung mass's 2.6 Hz bounce) and 200 Hz.
        let peaks = spectrum.peaks(10.0, 200.0, 5.0);
        let floor = spectrum.median_amplitude(10.0, 200.0);
        let near = |f: f64| {
            peaks
                .iter()
                .find(|p| (p.frequency_hz - f).abs() < 0.5)
                .unwrap_or_else(|| panic!("{side}: no peak near {f} Hz in {peaks:?}"))
        };
        let (tone, harmonic) = (near(tone_hz), near(2.0 * tone_hz));
        assert!(
            tone.amplitude > 20.0 * floor,
            "{side}: {tone:?}, floor {floor} N"
        );
        assert!(
            harmonic.amplitude > 20.0 * floor,
            "{side}: {harmonic:?}, floor {floor} N"
        );
        // On ideal rails the excitation is the sleepers alone: every peak
        // above a hundredth of the largest is a multiple of the tone (the
        // second is the largest, near the wheel's resonance on the track).
        for p in peaks
            .iter()
            .filter(|p| p.amplitude > 0.01 * peaks[0].amplitude)
        {
            let k = (p.frequency_hz / tone_hz).round();
            assert!(
                k >= 1.0 && (p.frequency_hz - k * tone_hz).abs() < 0.5,
                "{side}: a peak at {} Hz, not a multiple of {tone_hz} Hz: {peaks:?}",
                p.frequency_hz
            );
        }
    }
}

/// A two-axle vehicle for these tests (no published wagon ships): the
/// Manchester Benchmark's carbody on two of its wheelsets 9 m apart, with its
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

/// A scenario of each topology other than the two-bogie's (which every other
/// test runs), written to `dir` to run for `duration_s`, with its bodies and
/// its static wheel load by hand (g = 9.81 m/s²).
fn topology_scenarios(dir: &Path, duration_s: f64) -> Vec<(PathBuf, &'static [&'static str], f64)> {
    let wagon = dir.join("two_axle_test_vehicle.json");
    std::fs::write(&wagon, TWO_AXLE_TEST_VEHICLE).unwrap();
    let sub = dir.join("two_axle");
    std::fs::create_dir_all(&sub).unwrap();
    let two_axle = copy_with(&sub, "quarter_car_80kmh_coupled.json", |doc| {
        doc["vehicle"] = serde_json::json!(wagon);
        doc["run"]["duration_s"] = serde_json::json!(duration_s);
    });
    vec![
        // railFE's quarter car: (9250 + 1184.3) kg / 2 wheels.
        (
            short_copy(dir, "quarter_car_80kmh_coupled.json", duration_s),
            &["sprung_mass", "wheelset_1"],
            51180.24,
        ),
        // The Manchester wheelset under its share: (9307.5 + 1813) kg / 2.
        (
            short_copy(dir, "single_wheelset_80kmh_coupled.json", duration_s),
            &["frame", "wheelset_1"],
            54546.05,
        ),
        // The two-axle test vehicle: (32000 + 2 × 1813) kg / 4 wheels.
        (
            two_axle,
            &["carbody", "wheelset_1", "wheelset_2"],
            87372.765,
        ),
    ]
}

#[test]
fn each_topology_records_its_own_bodies_and_its_static_wheel_load() {
    let dir = tempfile::tempdir().unwrap();
    for (scenario, bodies, q0) in topology_scenarios(dir.path(), 0.2) {
        let name = scenario.display().to_string();
        let recording = record(scenario.parent().unwrap(), &scenario);
        let wheelsets = bodies.iter().filter(|b| b.starts_with("wheelset_")).count();
        let topics = topics(&recording);
        let vehicle_topics: Vec<&String> = topics
            .iter()
            .filter(|t| t.starts_with("/vehicle/"))
            .collect();
        let want: Vec<String> = bodies.iter().map(|b| format!("/vehicle/{b}")).collect();
        let mut want_sorted = want.clone();
        want_sorted.sort();
        assert_eq!(
            vehicle_topics,
            want_sorted.iter().collect::<Vec<_>>(),
            "{name}"
        );
        let contact_topics = topics.iter().filter(|t| t.starts_with("/contact/")).count();
        assert_eq!(contact_topics, 2 * wheelsets, "{name}");
        for b in bodies {
            let states = messages::<BodyState>(&recording, &format!("/vehicle/{b}"));
            assert_eq!(states.len(), 201, "{name} {b}");
        }
        // The run starts from the static equilibrium: the first sample's
        // wheel loads are the weight shares.
        for wheel in wheels(wheelsets) {
            let first = &messages::<WheelRailContact>(&recording, &format!("/contact/{wheel}"))[0];
            assert!(
                (first.vertical_force_n - q0).abs() < 1e-3 * q0,
                "{name} {wheel}: Q = {} N at t = 0, want {q0} N",
                first.vertical_force_n
            );
        }
    }
}

#[test]
fn each_topology_replays_its_bodies() {
    use foxglove::messages::{FrameTransforms, SceneUpdate};
    let dir = tempfile::tempdir().unwrap();
    for (scenario, bodies, _) in topology_scenarios(dir.path(), 0.1) {
        let name = scenario.display().to_string();
        let recording = record(scenario.parent().unwrap(), &scenario);
        let tf = messages::<FrameTransforms>(&recording, "/tf");
        assert_eq!(tf.len(), 101, "{name}");
        for m in &tf {
            let frames: Vec<&str> = m
                .transforms
                .iter()
                .map(|t| t.child_frame_id.as_str())
                .collect();
            assert_eq!(frames, bodies, "{name}");
        }
        let scenes = messages::<SceneUpdate>(&recording, "/scene");
        assert!(!scenes.is_empty(), "{name}");
        for scene in &scenes {
            let vehicle: Vec<&str> = scene
                .entities
                .iter()
                .filter(|e| e.id.starts_with("vehicle/"))
                .map(|e| e.frame_id.as_str())
                .collect();
            assert_eq!(vehicle, bodies, "{name}");
            for e in scene
                .entities
                .iter()
                .filter(|e| e.id.starts_with("vehicle/"))
            {
                assert!(
                    !e.cubes.is_empty() || !e.cylinders.is_empty(),
                    "{name}: {} has no shape",
                    e.id
                );
            }
        }
        // The URDF: a link per body frame besides `world`.
        let description = mcap::MessageStream::new(&recording)
            .unwrap()
            .map(|m| m.unwrap())
            .find(|m| m.channel.topic == "/robot_description")
            .expect("a robot description");
        let urdf = String::from_utf8_lossy(&description.data);
        for b in bodies {
            assert!(
                urdf.contains(&format!("<link name=\"{b}\">")),
                "{name}: {b}"
            );
        }
        assert_eq!(
            urdf.matches("<link name=").count(),
            bodies.len() + 1,
            "{name}"
        );
    }
}

#[test]
fn kpis_of_each_topology_measure_unloading_against_its_own_wheel_load() {
    // `trackdyn kpi` takes Q0 from the recorded vehicle: the wheel unloading
    // (Q0 − min Q) / Q0 it reports must use the topology's weight share.
    let dir = tempfile::tempdir().unwrap();
    for (scenario, bodies, q0) in topology_scenarios(dir.path(), 0.2) {
        let name = scenario.display().to_string();
        let recording = record(scenario.parent().unwrap(), &scenario);
        let rec_path = scenario.with_extension("mcap");
        let json = dir.path().join("kpi.json");
        let o = Command::new(BIN)
            .args(["kpi", rec_path.to_str().unwrap(), "--json"])
            .arg(&json)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let kpis: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        std::fs::remove_file(&json).unwrap();
        let wheelsets = bodies.iter().filter(|b| b.starts_with("wheelset_")).count();
        for wheel in wheels(wheelsets) {
            let min_q = messages::<WheelRailContact>(&recording, &format!("/contact/{wheel}"))
                .iter()
                .map(|m| m.vertical_force_n)
                .fold(f64::INFINITY, f64::min);
            let key = format!("{}.max_wheel_unloading", wheel.replace('/', "."));
            let got = kpis["kpis"][&key]
                .as_f64()
                .unwrap_or_else(|| panic!("{name}: {key}"));
            let want = (q0 - min_q) / q0;
            assert!(
                (got - want).abs() < 1e-6,
                "{name} {key}: {got}, want {want}"
            );
        }
    }
}

#[test]
fn a_bad_vehicle_file_is_refused_in_one_line_naming_the_file_and_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let shipped = Path::new(ROOT).join("scenarios/vehicles/railfe_quarter_car.json");
    let good: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(shipped).unwrap()).unwrap();
    type Edit = fn(&mut serde_json::Value);
    let cases: [(&str, Edit, &str); 5] = [
        (
            "missing topology",
            |v| {
                v.as_object_mut().unwrap().remove("topology");
            },
            "vehicle.topology: missing",
        ),
        (
            "unknown topology",
            |v| v["topology"] = serde_json::json!("three_bogie"),
            "vehicle.topology: unknown variant `three_bogie`",
        ),
        (
            "a field of another topology",
            |v| v["bogie"] = serde_json::json!({}),
            "unknown field `bogie`",
        ),
        (
            "a negative mass",
            |v| v["sprung_mass"]["mass_kg"] = serde_json::json!(-9250.0),
            "vehicle.sprung_mass.mass_kg = -9250: must be > 0",
        ),
        (
            "a missing section",
            |v| {
                v.as_object_mut().unwrap().remove("primary");
            },
            "missing field `primary`",
        ),
    ];
    for (what, edit, message) in cases {
        let mut vehicle = good.clone();
        edit(&mut vehicle);
        let file = dir.path().join("bad_vehicle.json");
        std::fs::write(&file, vehicle.to_string()).unwrap();
        let scenario = copy_with(dir.path(), "quarter_car_80kmh_coupled.json", |doc| {
            doc["vehicle"] = serde_json::json!(file);
        });
        for verb in ["validate", "run"] {
            let mut cmd = Command::new(BIN);
            cmd.arg(verb).arg(&scenario);
            if verb == "run" {
                cmd.arg("-o").arg(dir.path().join("never.mcap"));
            }
            let out = cmd.output().unwrap();
            let line = assert_refused_with_one_line(&out, &[message, "bad_vehicle.json"]);
            assert!(line.contains("vehicle"), "{what}: {line}");
            assert!(!dir.path().join("never.mcap").exists(), "{what}");
        }
    }
}
