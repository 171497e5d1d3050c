//! The Foxglove layout shipped for the paper's turnout scenario
//! (`examples/foxglove/paper_turnout_layout.json`): only panel types that
//! Foxglove Studio 1.48 (and Lichtblick) has, plotted paths that name topics
//! and fields the scenario's recording has, in the Plot panel's syntax for
//! each mode (time mode: a scalar field; index mode: an array field with the
//! `[:]` slice that makes the panel plot its elements), and the quantities of
//! the paper's Figures 6, 7 and 9–12.

use std::path::Path;

use prost_reflect::{DescriptorPool, MessageDescriptor};
use trackdyn::record::schemas::{BodyState, SleeperArray, SleeperState, WheelRailContact};
use trackdyn::record::RecordedMessage;

const LAYOUT: &str = include_str!("../../examples/foxglove/paper_turnout_layout.json");
const SCENARIO: &str = "scenarios/paper_turnout_diverging_80kmh_coupled.json";

/// Panel types of Foxglove Studio 1.48's panel list that the layout uses
/// (the Log panel's type is `RosOut`; a layout naming `Log` shows "Unknown
/// panel type").
const PANEL_TYPES: [&str; 3] = ["3D", "Plot", "RosOut"];

fn descriptor<M: RecordedMessage>() -> MessageDescriptor {
    let pool = DescriptorPool::decode(M::FILE_DESCRIPTOR_SET).unwrap();
    pool.get_message_by_name(&M::full_name()).unwrap()
}

/// The topics with a schema of ours that the scenario's recording has
/// (DESIGN §5): contact and body topics, the sleeper arrays and the topics of
/// the sleepers the scenario lists.
fn schema_of(topic: &str, recorded_sleeper_topics: &[String]) -> MessageDescriptor {
    if topic.starts_with("/contact/wheelset_") {
        descriptor::<WheelRailContact>()
    } else if topic.starts_with("/vehicle/") {
        descriptor::<BodyState>()
    } else if topic == "/track/sleepers" {
        descriptor::<SleeperArray>()
    } else if recorded_sleeper_topics.iter().any(|t| t == topic) {
        descriptor::<SleeperState>()
    } else {
        panic!("the layout plots {topic}, which the recording of {SCENARIO} does not have")
    }
}

fn panels(node: &serde_json::Value, out: &mut Vec<String>) {
    match node {
        serde_json::Value::String(id) => out.push(id.clone()),
        serde_json::Value::Object(split) => {
            panels(&split["first"], out);
            panels(&split["second"], out);
        }
        other => panic!("layout node {other}"),
    }
}

#[test]
fn every_panel_is_a_studio_panel_and_every_plotted_path_exists() {
    let loaded =
        trackdyn::scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENARIO)).unwrap();
    let setup = trackdyn::sim::build::build(&loaded).unwrap();
    // The recorder names a listed sleeper's topic by its 1-based number.
    let recorded: Vec<String> = setup
        .recorded_sleepers
        .iter()
        .map(|i| format!("/track/sleeper/{:03}", i + 1))
        .collect();
    assert_eq!(recorded.len(), 3);

    let layout: serde_json::Value = serde_json::from_str(LAYOUT).unwrap();
    let configs = layout["configById"].as_object().unwrap();
    let mut placed = Vec::new();
    panels(&layout["layout"], &mut placed);
    placed.sort();
    let mut configured: Vec<String> = configs.keys().cloned().collect();
    configured.sort();
    assert_eq!(placed, configured);

    let mut plotted = Vec::new();
    for (id, config) in configs {
        // A panel's id is its type, `!`, and a name.
        let (kind, _) = id.split_once('!').unwrap();
        assert!(
            PANEL_TYPES.contains(&kind),
            "panel {id}: no such panel type"
        );
        match kind {
            "Plot" => {
                let index_mode = config["xAxisVal"] == "index";
                assert!(index_mode || config["xAxisVal"] == "timestamp", "{id}");
                for path in config["paths"].as_array().unwrap() {
                    let value = path["value"].as_str().unwrap();
                    let (topic, field) = value.split_once('.').unwrap();
                    let (field, sliced) = match field.strip_suffix("[:]") {
                        Some(f) => (f, true),
                        None => (field, false),
                    };
                    let descriptor = schema_of(topic, &recorded)
                        .get_field_by_name(field)
                        .unwrap_or_else(|| panic!("{value}: no such field"));
                    assert_eq!(descriptor.kind(), prost_reflect::Kind::Double, "{value}");
                    // Index mode plots an array's elements, selected with
                    // `[:]` (without it the panel stays empty); time mode a
                    // scalar field.
                    assert_eq!(descriptor.is_list(), index_mode, "{value} in {id}");
                    assert_eq!(sliced, index_mode, "{value} in {id}");
                    let label = path["label"].as_str().unwrap();
                    assert!(label.ends_with("[N]"), "{id}: label {label} has no unit");
                    plotted.push(value.to_owned());
                }
                let title = config["title"].as_str().unwrap();
                assert!(title.ends_with("[N]"), "{id}: title {title} has no unit");
            }
            "3D" => {
                // The frame followed is one of the scenario's vehicle's bodies.
                let loaded =
                    trackdyn::scenario::load(&Path::new(crate::util::ROOT).join(SCENARIO)).unwrap();
                let vehicle =
                    trackdyn::vehicle::Vehicle::new(loaded.scenario.vehicle.as_ref().unwrap());
                let followed = config["followTf"].as_str().unwrap();
                assert!(
                    vehicle.bodies().iter().any(|b| b.name == followed),
                    "{followed}"
                );
                assert_eq!(config["topics"]["/tf"]["visible"], true);
                assert_eq!(config["topics"]["/scene"]["visible"], true);
                // The URDF holds the same vehicle as /scene: shown, it
                // would be drawn twice.
                assert_eq!(config["topics"]["/robot_description"]["visible"], false);
            }
            "RosOut" => assert_eq!(config["topicToRender"], "/events"),
            _ => unreachable!(),
        }
    }
    // The paper's quantities: Q and Y of the leading wheelset (Figures 6–8),
    // the railpad and ballast forces of the turnout's sleepers 2, 40 and 80
    // (Figures 9 and 11) and along the turnout (Figures 10 and 12).
    for side in ["left", "right"] {
        for field in ["vertical_force_n", "lateral_force_n"] {
            assert!(plotted.contains(&format!("/contact/wheelset_1/{side}.{field}")));
        }
        assert!(plotted.contains(&format!("/track/sleepers.railpad_{side}_n[:]")));
        for topic in &recorded {
            assert!(plotted.contains(&format!("{topic}.railpad_{side}_n")));
        }
    }
    for position in ["left", "middle", "right"] {
        assert!(plotted.contains(&format!("/track/sleepers.ballast_{position}_n[:]")));
        for topic in &recorded {
            assert!(plotted.contains(&format!("{topic}.ballast_{position}_n")));
        }
    }
}
