//! MCAP recordings read back with the `mcap` crate and decoded against the
//! schemas stored in the file (prost-reflect), as Foxglove and Python do.

use std::collections::{BTreeMap, HashMap};
use std::io::Cursor;

use crate::sample::{self, SampleSpec, SampleWriter, TrackTopics};
use prost_reflect::{DescriptorPool, DynamicMessage};
use trackdyn::record::{McapRecorder, RecordError, RecorderBuilder, RecordingFile, GIT_COMMIT};

const SCENARIO_FILE: &str = r#"{ "name": "sample", "track": "../tracks/turnout.json" }"#;
const SCENARIO_RESOLVED: &str = r#"{"name":"sample","track":{"sleepers":200}}"#;

fn spec() -> SampleSpec {
    SampleSpec {
        sleepers: 200,
        sleeper_ids: vec![1, 57, 200],
        track: TrackTopics::Both,
        rate_hz: 1000,
        viz: true,
    }
}

fn builder() -> RecorderBuilder {
    McapRecorder::builder()
        // Small chunks so that a short recording has several.
        .chunk_size_bytes(64 * 1024)
        .scenario_json(SCENARIO_RESOLVED)
        .scenario_file("scenarios/sample.json", SCENARIO_FILE.as_bytes())
        .model([
            ("dofs_vehicle", "38"),
            ("dofs_track", "1200"),
            ("time_step_s", "0.0001"),
        ])
        .model_entry("integrator", "newmark")
        .model_entry("track_model", "discrete")
}

fn record_to_vec(spec: &SampleSpec, steps: u64) -> Vec<u8> {
    let mut rec = builder().create(Cursor::new(Vec::new())).unwrap();
    sample::record(spec, &mut rec, steps).unwrap();
    let (out, summary) = rec.finish().unwrap();
    let expected: u64 = spec
        .topics()
        .iter()
        .map(|(t, _)| spec.message_count(t, steps))
        .sum();
    assert_eq!(summary.message_count, expected);
    out.into_inner()
}

/// Everything a reader relies on, checked on the bytes of a recording of
/// `steps` steps of `spec` that was finished with `status`.
fn check_recording(bytes: &[u8], spec: &SampleSpec, steps: u64, status: &str) {
    let summary = mcap::Summary::read(bytes)
        .unwrap()
        .expect("summary section present");

    // Statistics: counts per channel equal what was written.
    let stats = summary.stats.as_ref().expect("statistics record");
    let by_topic: HashMap<&str, u16> = summary
        .channels
        .values()
        .map(|c| (c.topic.as_str(), c.id))
        .collect();
    let topics = spec.topics();
    assert_eq!(by_topic.len(), topics.len());
    for (topic, schema) in &topics {
        let id = by_topic[topic.as_str()];
        let channel = &summary.channels[&id];
        assert_eq!(channel.message_encoding, "protobuf");
        let s = channel.schema.as_ref().expect("channel has a schema");
        assert_eq!(
            (s.name.as_str(), s.encoding.as_str()),
            (*schema, "protobuf")
        );
        let want = spec.message_count(topic, steps);
        assert_eq!(
            stats.channel_message_counts.get(&id).copied().unwrap_or(0),
            want,
            "{topic}"
        );
    }
    let total: u64 = topics
        .iter()
        .map(|(t, _)| spec.message_count(t, steps))
        .sum();
    assert_eq!(stats.message_count, total);
    if steps > 0 {
        assert_eq!(stats.message_start_time, 0);
        assert_eq!(stats.message_end_time, spec.time_ns(steps - 1));
    }

    // Chunks: indexed, zstd, each with message indexes covering its messages.
    assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
    if steps > 0 {
        assert!(!summary.chunk_indexes.is_empty());
    }
    let mut indexed = 0;
    for chunk in &summary.chunk_indexes {
        assert_eq!(chunk.compression, "zstd");
        assert!(chunk.compressed_size < chunk.uncompressed_size);
        let indexes = summary.read_message_indexes(bytes, chunk).unwrap();
        indexed += indexes.values().map(Vec::len).sum::<usize>();
    }
    assert_eq!(indexed as u64, total);

    // Metadata.
    let mut meta: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for index in &summary.metadata_indexes {
        let m = mcap::read::metadata(bytes, index).unwrap();
        meta.insert(m.name, m.metadata);
    }
    let names: Vec<&str> = meta.keys().map(String::as_str).collect();
    assert_eq!(names, ["model", "run", "scenario", "software"]);
    assert_eq!(meta["scenario"]["json"], SCENARIO_RESOLVED);
    assert_eq!(meta["software"]["name"], "trackdyn");
    assert_eq!(meta["software"]["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(meta["software"]["git_commit"], GIT_COMMIT);
    assert_eq!(meta["model"]["integrator"], "newmark");
    assert_eq!(meta["model"]["dofs_track"], "1200");
    assert_eq!(meta["model"].len(), 5);
    assert_eq!(meta["run"]["status"], status);
    let end_ns = if steps > 0 {
        spec.time_ns(steps - 1)
    } else {
        0
    };
    assert_eq!(meta["run"]["end_time_ns"], end_ns.to_string());

    // The scenario file, as given, at simulated time 0.
    assert_eq!(summary.attachment_indexes.len(), 1);
    let a = mcap::read::attachment(bytes, &summary.attachment_indexes[0]).unwrap();
    assert_eq!(a.name, "scenarios/sample.json");
    assert_eq!(a.media_type, "application/json");
    assert_eq!(&a.data[..], SCENARIO_FILE.as_bytes());
    assert_eq!((a.log_time, a.create_time), (0, 0));

    // Every message, in file order, decoded with the schema stored in the file.
    let mut pools: HashMap<String, DescriptorPool> = HashMap::new();
    let mut seen: HashMap<String, u64> = HashMap::new();
    for message in mcap::MessageStream::new(bytes).unwrap() {
        let message = message.unwrap();
        let topic = message.channel.topic.clone();
        let schema = message.channel.schema.as_ref().unwrap();
        assert_eq!(message.log_time, message.publish_time, "{topic}");
        let n = seen.entry(topic.clone()).or_insert(0);
        *n += 1;
        assert_eq!(
            message.sequence as u64, *n,
            "{topic}: sequence counts from 1"
        );
        let step = if topic == "/track/layout" { 0 } else { *n - 1 };
        assert_eq!(message.log_time, spec.time_ns(step), "{topic}");

        let pool = pools.entry(schema.name.clone()).or_insert_with(|| {
            DescriptorPool::decode(&schema.data[..]).expect("stored FileDescriptorSet decodes")
        });
        let descriptor = pool
            .get_message_by_name(&schema.name)
            .expect("schema names its message");
        let decoded = DynamicMessage::decode(descriptor.clone(), &message.data[..]).unwrap();
        let expected =
            DynamicMessage::decode(descriptor, &spec.expected(&topic, step)[..]).unwrap();
        assert_eq!(decoded, expected, "{topic} step {step}");

        // The timestamp field carries the log time (foxglove.FrameTransforms
        // and SceneUpdate have it in each transform or entity).
        let stamped: Vec<DynamicMessage> = match decoded.get_field_by_name("timestamp") {
            Some(ts) => vec![ts.as_message().unwrap().clone()],
            None => decoded
                .get_field_by_name("transforms")
                .or_else(|| decoded.get_field_by_name("entities"))
                .unwrap()
                .as_list()
                .unwrap()
                .iter()
                .map(|t| {
                    let t = t.as_message().unwrap();
                    let ts = t.get_field_by_name("timestamp").unwrap();
                    ts.as_message().unwrap().clone()
                })
                .collect(),
        };
        assert!(!stamped.is_empty(), "{topic}");
        for ts in stamped {
            let seconds = ts.get_field_by_name("seconds").unwrap().as_i64().unwrap();
            let nanos = ts.get_field_by_name("nanos").unwrap().as_i32().unwrap();
            assert_eq!(
                seconds as u64 * 1_000_000_000 + nanos as u64,
                message.log_time,
                "{topic}"
            );
        }
    }
    for (topic, _) in &topics {
        assert_eq!(
            seen.get(topic).copied().unwrap_or(0),
            spec.message_count(topic, steps),
            "{topic}"
        );
    }
}

#[test]
fn recording_in_memory_reads_back_and_decodes_with_its_own_schemas() {
    let spec = spec();
    let bytes = record_to_vec(&spec, 120);
    check_recording(&bytes, &spec, 120, "complete");

    // Field names by the embedded schema, as readers see them.
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let contact = summary
        .channels
        .values()
        .find(|c| c.topic == "/contact/wheelset_1/left")
        .unwrap();
    let schema = contact.schema.as_ref().unwrap();
    let pool = DescriptorPool::decode(&schema.data[..]).unwrap();
    let point = pool.get_message_by_name("trackdyn.ContactPoint").unwrap();
    for field in [
        "rail_piece",
        "normal_force_n",
        "spin_moment_n_m",
        "spin_creepage_1_per_m",
        "ellipse_a_m",
        "ellipse_b_m",
        "max_pressure_pa",
        "penetration_m",
        "frictional_power_w",
        "wear_number_n",
        "rcf_damage_index",
    ] {
        assert!(point.get_field_by_name(field).is_some(), "{field}");
    }
}

#[test]
fn several_chunks_stay_near_the_target_size() {
    let spec = spec();
    let bytes = record_to_vec(&spec, 120);
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(summary.chunk_indexes.len() > 5);
    // A chunk closes once it passes the target, so it exceeds it by at most
    // one step's largest message (the 200-sleeper layout, ~20 kB).
    for chunk in &summary.chunk_indexes {
        assert!(
            chunk.uncompressed_size <= 64 * 1024 + 32 * 1024,
            "{chunk:?}"
        );
    }
}

#[test]
fn recording_file_appears_only_when_finished() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let spec = spec();
    let mut rec = RecordingFile::create(&path, builder()).unwrap();
    sample::record(&spec, &mut rec, 40).unwrap();
    assert!(!path.exists());
    let (written, summary) = rec.finish().unwrap();
    assert_eq!(written, path);
    assert_eq!(summary.time_range_ns, Some((0, spec.time_ns(39))));
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["run.mcap"]);
    check_recording(&std::fs::read(&path).unwrap(), &spec, 40, "complete");
}

#[test]
fn same_inputs_give_byte_identical_recordings() {
    let spec = spec();
    let a = record_to_vec(&spec, 60);
    let b = record_to_vec(&spec, 60);
    assert_eq!(a.len(), b.len());
    assert!(a == b, "recordings differ");
}

/// The writer thread makes the writer's calls in the writer's order: the
/// same bytes, finished in full or early, over many chunks and batches.
#[test]
fn the_writer_thread_writes_the_bytes_of_the_inline_writer() {
    let spec = spec();
    let threaded = |steps: u64, early: bool| {
        let mut rec = builder().create_threaded(Cursor::new(Vec::new())).unwrap();
        sample::record(&spec, &mut rec, steps).unwrap();
        let (out, _) = if early {
            rec.finish_early("interrupted").unwrap()
        } else {
            rec.finish().unwrap()
        };
        out.into_inner()
    };
    let inline = record_to_vec(&spec, 120);
    assert!(threaded(120, false) == inline, "recordings differ");
    let mut rec = builder().create(Cursor::new(Vec::new())).unwrap();
    sample::record(&spec, &mut rec, 9).unwrap();
    let early = rec.finish_early("interrupted").unwrap().0.into_inner();
    assert!(threaded(9, true) == early, "early recordings differ");
    check_recording(&early, &spec, 9, "stopped");
}

/// An output that fails after `limit` bytes, as a full disk does.
struct FailingOutput {
    inner: Cursor<Vec<u8>>,
    limit: u64,
}

impl std::io::Write for FailingOutput {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.inner.position() + buf.len() as u64 > self.limit {
            return Err(std::io::Error::other("no space left"));
        }
        self.inner.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for FailingOutput {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.inner.seek(pos)
    }
}

/// A failing output is an error from the recorder, on its thread or not,
/// never a panic or a silent success.
#[test]
fn a_failing_output_is_reported_by_the_writer_thread_too() {
    let spec = spec();
    for threaded in [false, true] {
        let output = FailingOutput {
            inner: Cursor::new(Vec::new()),
            limit: 200_000,
        };
        let mut rec = if threaded {
            builder().create_threaded(output).unwrap()
        } else {
            builder().create(output).unwrap()
        };
        let recorded = sample::record(&spec, &mut rec, 120);
        let finished = recorded.and_then(|()| rec.finish().map(|_| ()));
        let err = finished.expect_err("the output failed");
        assert!(
            matches!(err, RecordError::Mcap(_)),
            "threaded {threaded}: {err}"
        );
    }
}

#[test]
fn a_run_stopped_early_leaves_a_valid_recording() {
    let spec = spec();
    let mut rec = builder().create(Cursor::new(Vec::new())).unwrap();
    let mut writer = SampleWriter::register(spec.clone(), &mut rec).unwrap();
    for step in 0..25 {
        writer.write_step(&mut rec, step).unwrap();
    }
    let (out, _) = rec
        .finish_early("non-finite state: wheelset_2.y at t = 0.025 s")
        .unwrap();
    let bytes = out.into_inner();
    check_recording(&bytes, &spec, 25, "stopped");

    // Before the first message too.
    let rec = builder().create(Cursor::new(Vec::new())).unwrap();
    let (out, summary) = rec.finish_early("interrupted").unwrap();
    assert_eq!(summary.message_count, 0);
    let summary = mcap::Summary::read(&out.into_inner()).unwrap().unwrap();
    assert_eq!(summary.metadata_indexes.len(), 4);
}

#[test]
fn a_stopped_recording_file_is_kept_under_a_partial_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let spec = spec();
    let mut rec = RecordingFile::create(&path, builder()).unwrap();
    sample::record(&spec, &mut rec, 10).unwrap();
    let (written, _) = rec.finish_early("interrupted").unwrap();
    assert_eq!(written, dir.path().join("run.partial.mcap"));
    assert!(!path.exists());
    check_recording(&std::fs::read(&written).unwrap(), &spec, 10, "stopped");
}

#[test]
fn a_recording_file_dropped_mid_run_is_kept_as_partial() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let spec = spec();
    let result = std::panic::catch_unwind(|| {
        let mut rec = RecordingFile::create(&path, builder()).unwrap();
        sample::record(&spec, &mut rec, 7).unwrap();
        panic!("simulated failure mid-run");
    });
    assert!(result.is_err());
    assert!(!path.exists());
    let partial = dir.path().join("run.partial.mcap");
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["run.partial.mcap"]);
    check_recording(&std::fs::read(&partial).unwrap(), &spec, 7, "stopped");
}

#[test]
fn a_recorder_dropped_mid_run_still_closes_the_file() {
    // A panic unwinding through the simulation drops the recorder unfinished.
    let mut bytes = Vec::new();
    {
        let mut rec = builder().create(Cursor::new(&mut bytes)).unwrap();
        sample::record(&spec(), &mut rec, 5).unwrap();
    }
    let summary = mcap::Summary::read(&bytes).unwrap().expect("summary");
    assert_eq!(
        summary.stats.unwrap().message_count,
        5 * 15 + 5 * (2 + 3 + 4) + 1 + 5 + 1 + 1
    );
}

#[test]
fn misuse_is_reported() {
    use trackdyn::record::schemas::BodyState;
    let mut rec = builder().create(Cursor::new(Vec::new())).unwrap();
    let topic = rec.add_topic::<BodyState>("/vehicle/carbody").unwrap();
    assert!(matches!(
        rec.add_topic::<BodyState>("/vehicle/carbody"),
        Err(RecordError::DuplicateTopic { .. })
    ));
    rec.write(&topic, 2_000, &BodyState::default()).unwrap();
    rec.write(&topic, 2_000, &BodyState::default()).unwrap();
    let err = rec.write(&topic, 1_000, &BodyState::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "topic /vehicle/carbody: log time 1000 ns is before the previous message's 2000 ns"
    );
    let counts: Vec<_> = rec.message_counts().collect();
    assert_eq!(counts, [("/vehicle/carbody", 2)]);
}

/// Simulated seconds become log times rounded to the nearest nanosecond, so
/// that the k-th sample of a 1 kHz run is logged at exactly k ms (k × 1e-3 is
/// rarely exact in binary: truncating would log 152 of the first 10,000
/// samples 1 ns early), and
/// the recorder keeps those times; a negative, non-finite or out-of-range
/// time (u64 nanoseconds end after 584 years) is refused.
#[test]
fn simulated_time_is_logged_at_the_nearest_nanosecond() {
    use trackdyn::record::schemas::BodyState;
    use trackdyn::record::{sim_time_ns, timestamp};

    let mut rec = builder().create(Cursor::new(Vec::new())).unwrap();
    let carbody = rec.add_topic("/vehicle/carbody").unwrap();
    for k in 0..10_000u64 {
        let t_ns = sim_time_ns(k as f64 * 1e-3).unwrap();
        assert_eq!(t_ns, k * 1_000_000, "sample {k}");
        let msg = BodyState {
            timestamp: Some(timestamp(t_ns)),
            ..Default::default()
        };
        rec.write(&carbody, t_ns, &msg).unwrap();
    }
    for bad in [-1e-3, f64::NAN, f64::INFINITY, 1e11] {
        assert!(
            matches!(sim_time_ns(bad), Err(RecordError::BadTime { .. })),
            "{bad}"
        );
    }
    let (out, summary) = rec.finish().unwrap();
    assert_eq!(summary.message_count, 10_000);
    assert_eq!(summary.time_range_ns, Some((0, 9_999_000_000)));
    let bytes = out.into_inner();
    let times: Vec<u64> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap().log_time)
        .collect();
    assert!(times
        .iter()
        .enumerate()
        .all(|(k, &t)| t == k as u64 * 1_000_000));
}
