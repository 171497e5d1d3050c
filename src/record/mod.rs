//! MCAP recordings of a simulation (docs/recording-contract.md).
//!
//! Messages are protobuf; their schemas are the `.proto` files in `schemas/`,
//! compiled at build time by protox and prost-build into the types of
//! [`schemas`]. Each schema is stored in the file as a FileDescriptorSet (the
//! message's file and its imports), so Foxglove, Rerun and Python's
//! `mcap-protobuf-support` decode a recording with nothing else.
//!
//! [`McapRecorder`] streams messages into chunked, zstd-compressed MCAP with
//! message indexes, chunk indexes, statistics and a summary. Times are
//! simulated times: `log_time` = `publish_time` = the simulated time in
//! nanoseconds, and nothing in the file depends on the wall clock, so the same
//! inputs give the same bytes.
//!
//! ```no_run
//! use std::io::Cursor;
//! use trackdyn::record::{schemas::BodyState, sim_time_ns, timestamp, McapRecorder};
//!
//! # fn main() -> Result<(), trackdyn::record::RecordError> {
//! let mut rec = McapRecorder::builder()
//!     .scenario_json(r#"{"name":"demo"}"#)
//!     .model_entry("dofs", "56")
//!     .create(Cursor::new(Vec::new()))?;
//! let carbody = rec.add_topic::<BodyState>("/vehicle/carbody")?;
//! for step in 0..10 {
//!     let t_ns = sim_time_ns(step as f64 * 1e-3)?;
//!     let msg = BodyState { timestamp: Some(timestamp(t_ns)), s_m: 0.1 * step as f64, ..Default::default() };
//!     rec.write(&carbody, t_ns, &msg)?;
//! }
//! let (_bytes, summary) = rec.finish()?;
//! # let _ = summary;
//! # Ok(())
//! # }
//! ```

pub mod compare;
mod file;
pub mod read;
mod recorder;
pub mod recover;

pub use file::{RecordingFile, WrittenRecording};
pub use recorder::{
    write_options, McapRecorder, RecordError, RecorderBuilder, RecordingSummary, Ros2StringTopic,
    Topic, DEFAULT_CHUNK_SIZE_BYTES, DEFAULT_ZSTD_LEVEL, ROS2_STRING_SCHEMA,
    ROS2_STRING_SCHEMA_NAME,
};

/// The recording's message types, generated from `schemas/*.proto`
/// (package `trackdyn`). Field names carry their units (docs/model.md, frames).
#[allow(missing_docs)]
#[allow(clippy::all, clippy::pedantic)]
pub mod schemas {
    include!(concat!(env!("OUT_DIR"), "/trackdyn.rs"));
    include!(concat!(env!("OUT_DIR"), "/trackdyn_descriptors.rs"));

    /// Foxglove's well-known types (`/tf`, `/scene`, `/events`), from
    /// `schemas/foxglove/*.proto`: the names, field numbers and types of
    /// Foxglove's published schemas, so that its panels and Rerun recognise them.
    #[allow(missing_docs)]
    pub mod foxglove {
        include!(concat!(env!("OUT_DIR"), "/foxglove.rs"));
        include!(concat!(env!("OUT_DIR"), "/foxglove_descriptors.rs"));
    }
}

/// The commit trackdyn was built from (`git rev-parse HEAD` at build time),
/// `"unknown"` outside a git checkout.
pub const GIT_COMMIT: &str = env!("TRACKDYN_GIT_COMMIT");

/// A protobuf message that can be recorded: its full name (`trackdyn.BodyState`)
/// is the MCAP schema name, and [`Self::FILE_DESCRIPTOR_SET`] the schema data.
pub trait RecordedMessage: prost::Message + prost::Name {
    /// Serialized `google.protobuf.FileDescriptorSet` holding the message's
    /// `.proto` file and all the files it imports, dependencies first.
    const FILE_DESCRIPTOR_SET: &'static [u8];
}

/// Simulated time `t_s` (s) as MCAP nanoseconds, rounded to the nearest ns.
///
/// Fails for a negative or non-finite time, or one past the u64 range (584 years).
pub fn sim_time_ns(t_s: f64) -> Result<u64, RecordError> {
    let ns = (t_s * 1e9).round();
    if !(ns >= 0.0 && ns < u64::MAX as f64) {
        return Err(RecordError::BadTime { t_s });
    }
    Ok(ns as u64)
}

/// The `timestamp` field of a message logged at `t_ns` (ns).
pub fn timestamp(t_ns: u64) -> prost_types::Timestamp {
    prost_types::Timestamp {
        seconds: (t_ns / 1_000_000_000) as i64,
        nanos: (t_ns % 1_000_000_000) as i32,
    }
}

#[cfg(test)]
mod tests {
    use super::schemas::*;
    use super::*;

    #[test]
    fn sim_time_rounds_to_nearest_ns() {
        assert_eq!(sim_time_ns(0.0).unwrap(), 0);
        // 0.001 * 1e9 is 999999.9999999999 in binary floating point.
        assert_eq!(sim_time_ns(0.001).unwrap(), 1_000_000);
        assert_eq!(sim_time_ns(54_000.0 * 1e-4).unwrap(), 5_400_000_000);
        assert!(sim_time_ns(-1e-3).is_err());
        assert!(sim_time_ns(f64::NAN).is_err());
        assert!(sim_time_ns(f64::INFINITY).is_err());
    }

    #[test]
    fn timestamp_splits_seconds_and_nanos() {
        let ts = timestamp(5_400_000_123);
        assert_eq!((ts.seconds, ts.nanos), (5, 400_000_123));
    }

    #[test]
    fn every_topic_schema_is_named_and_embedded() {
        fn check<M: RecordedMessage>(name: &str) {
            assert_eq!(M::full_name(), name);
            let set =
                <prost_types::FileDescriptorSet as prost::Message>::decode(M::FILE_DESCRIPTOR_SET)
                    .unwrap();
            let files: Vec<&str> = set.file.iter().map(|f| f.name()).collect();
            assert_eq!(files[0], "google/protobuf/timestamp.proto", "{files:?}");
            let own = set.file.last().unwrap();
            assert_eq!(own.package(), "trackdyn");
            assert!(own
                .message_type
                .iter()
                .any(|m| format!("trackdyn.{}", m.name()) == name));
        }
        check::<BodyState>("trackdyn.BodyState");
        check::<WheelRailContact>("trackdyn.WheelRailContact");
        check::<MovingMassTrack>("trackdyn.MovingMassTrack");
        check::<SleeperArray>("trackdyn.SleeperArray");
        check::<SleeperState>("trackdyn.SleeperState");
        check::<RailArray>("trackdyn.RailArray");
        check::<TrackLayout>("trackdyn.TrackLayout");
    }

    #[test]
    fn foxglove_schemas_carry_their_imports() {
        use super::schemas::foxglove::{FrameTransforms, Log};
        use prost::Name;
        let set = <prost_types::FileDescriptorSet as prost::Message>::decode(
            FrameTransforms::FILE_DESCRIPTOR_SET,
        )
        .unwrap();
        let files: Vec<&str> = set.file.iter().map(|f| f.name()).collect();
        assert_eq!(
            files,
            [
                "foxglove/Quaternion.proto",
                "foxglove/Vector3.proto",
                "google/protobuf/timestamp.proto",
                "foxglove/FrameTransform.proto",
                "foxglove/FrameTransforms.proto",
            ]
        );
        assert_eq!(FrameTransforms::full_name(), "foxglove.FrameTransforms");
        assert_eq!(Log::full_name(), "foxglove.Log");
    }

    #[test]
    fn git_commit_is_a_hash_or_unknown() {
        assert!(
            GIT_COMMIT == "unknown"
                || (GIT_COMMIT.len() >= 7 && GIT_COMMIT.chars().all(|c| c.is_ascii_hexdigit())),
            "{GIT_COMMIT}"
        );
    }
}
