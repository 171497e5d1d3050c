//! The MCAP writer: a consuming builder, typed topics, streamed messages.

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::marker::PhantomData;

use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, Compression, McapError, WriteOptions};

use super::{RecordedMessage, GIT_COMMIT};

mod chunked;
mod sink;

use chunked::ChunkedWriter;

use sink::{Sink, WriterThread};

/// Target uncompressed size of one chunk. Foxglove and the Python reader
/// decompress a chunk at a time; a few MB keeps seeking cheap while zstd still
/// finds the repetition between consecutive samples.
pub const DEFAULT_CHUNK_SIZE_BYTES: u64 = 4 * 1024 * 1024;

/// zstd level −1 (`zstd --fast=1`), the first of zstd's fast levels. Level
/// 1 spent about 40 % fewer instructions than level 3 (zstd's default) for a
/// file 8 % larger (callgrind, 0.3 s of `straight_80kmh_coupled.json`);
/// level −1 takes another 30–37 % off the writer's CPU time on the paper
/// turnout's recording for a file 3.1 % larger, and 8–13 % on a
/// moving-mass run's for one 0.7 % smaller (`examples/recording_compression.rs`,
/// docs/studies.md#the-recordings-writer-zstd-level-and-chunk-size).
pub const DEFAULT_ZSTD_LEVEL: i32 = -1;

/// What can go wrong while recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The MCAP writer or the output stream failed.
    #[error("MCAP write failed: {0}")]
    Mcap(#[from] McapError),
    /// A topic was registered twice.
    #[error("topic {topic} is already registered")]
    DuplicateTopic {
        /// The topic name.
        topic: String,
    },
    /// A message was logged before the previous one of its topic.
    #[error("topic {topic}: log time {log_time_ns} ns is before the previous message's {previous_ns} ns")]
    TimeWentBackwards {
        /// The topic name.
        topic: String,
        /// Log time of the previous message on the topic.
        previous_ns: u64,
        /// The rejected log time.
        log_time_ns: u64,
    },
    /// A simulated time that has no nanosecond log time.
    #[error("simulated time {t_s} s is not a valid log time (must be finite and >= 0)")]
    BadTime {
        /// The time in seconds.
        t_s: f64,
    },
    /// A metadata value could not be serialized.
    #[error("metadata {name}: {source}")]
    Json {
        /// The metadata record's name.
        name: String,
        /// What serde_json said.
        source: serde_json::Error,
    },
    /// Creating, writing or renaming the output file failed.
    #[error("{path}: {source}")]
    File {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// A registered topic whose messages are of type `M`. Handed out by
/// [`McapRecorder::add_topic`]; copy it freely.
#[derive(Debug)]
pub struct Topic<M> {
    index: usize,
    _message: PhantomData<fn(&M)>,
}

impl<M> Clone for Topic<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Topic<M> {}

/// A registered topic of ROS 2 `std_msgs/msg/String` messages. Handed out
/// by [`McapRecorder::add_ros2_string_topic`].
#[derive(Debug, Clone, Copy)]
pub struct Ros2StringTopic {
    index: usize,
}

/// Schema name of ROS 2's string message.
pub const ROS2_STRING_SCHEMA_NAME: &str = "std_msgs/msg/String";
/// Its `ros2msg` definition.
pub const ROS2_STRING_SCHEMA: &str = "string data";

/// `text` as the CDR of a `std_msgs/msg/String`: the 4-byte encapsulation
/// header (CDR, little endian), then the string's length including its
/// terminating NUL as a u32, the bytes, and the NUL (OMG CDR, as ROS 2's
/// rmw serializes it).
fn cdr_string(text: &str, out: &mut Vec<u8>) {
    out.extend_from_slice(&[0x00, 0x01, 0x00, 0x00]);
    let len = u32::try_from(text.len() + 1).expect("a recorded string under 4 GiB");
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(text.as_bytes());
    out.push(0);
}

struct ChannelState {
    id: u16,
    topic: String,
    sequence: u32,
    last_log_time_ns: Option<u64>,
    messages: u64,
}

impl ChannelState {
    /// The header of the channel's next message at `log_time_ns`, both its
    /// log and publish time. Sequence numbers count from 1: MCAP reserves
    /// 0 for "not assigned".
    fn next_header(&mut self, log_time_ns: u64) -> MessageHeader {
        self.sequence = self.sequence.wrapping_add(1);
        MessageHeader {
            channel_id: self.id,
            sequence: self.sequence,
            log_time: log_time_ns,
            publish_time: log_time_ns,
        }
    }

    /// Counts a message written at `log_time_ns`.
    fn written(&mut self, log_time_ns: u64) {
        self.last_log_time_ns = Some(log_time_ns);
        self.messages += 1;
    }
}

/// Counts of what a finished recording holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordingSummary {
    /// Messages written, all topics.
    pub message_count: u64,
    /// Messages written per topic, in registration order.
    pub messages_per_topic: Vec<(String, u64)>,
    /// Chunks written.
    pub chunk_count: u32,
    /// Log time of the first and the last message (ns), `None` without messages.
    pub time_range_ns: Option<(u64, u64)>,
}

/// Configures and creates an [`McapRecorder`]. Every setting has a default;
/// [`Self::create`] writes the header, the metadata and the attachment.
#[derive(Debug, Clone)]
pub struct RecorderBuilder {
    chunk_size_bytes: u64,
    zstd_level: i32,
    scenario_json: String,
    scenario_file: Option<(String, Vec<u8>)>,
    model: BTreeMap<String, String>,
    software_name: String,
    writer_thread: bool,
}

impl Default for RecorderBuilder {
    fn default() -> Self {
        Self {
            chunk_size_bytes: DEFAULT_CHUNK_SIZE_BYTES,
            zstd_level: DEFAULT_ZSTD_LEVEL,
            scenario_json: "{}".to_owned(),
            scenario_file: None,
            model: BTreeMap::new(),
            software_name: env!("CARGO_PKG_NAME").to_owned(),
            writer_thread: true,
        }
    }
}

impl RecorderBuilder {
    /// A builder with the default settings (same as [`McapRecorder::builder`]).
    pub fn new() -> Self {
        Self::default()
    }

    /// Target uncompressed chunk size in bytes (default [`DEFAULT_CHUNK_SIZE_BYTES`]).
    pub fn chunk_size_bytes(mut self, bytes: u64) -> Self {
        self.chunk_size_bytes = bytes.max(1);
        self
    }

    /// zstd compression level (default [`DEFAULT_ZSTD_LEVEL`]): 1 to 22,
    /// or negative for zstd's fast levels (`zstd --fast=N` is level −N).
    pub fn zstd_level(mut self, level: i32) -> Self {
        self.zstd_level = level;
        self
    }

    /// Whether a [`super::RecordingFile`] compresses and writes on a writer
    /// thread of its own ([`Self::create_threaded`], the default) or on the
    /// caller's thread ([`Self::create`]): a sweep's runs, one per core,
    /// write inline. The file is the same bytes either way.
    pub fn writer_thread(mut self, on: bool) -> Self {
        self.writer_thread = on;
        self
    }

    /// [`Self::writer_thread`]'s setting.
    pub fn uses_writer_thread(&self) -> bool {
        self.writer_thread
    }

    /// The scenario as run, fully resolved, as JSON text: stored as metadata
    /// `scenario` under the key `json`.
    pub fn scenario_json(mut self, json: impl Into<String>) -> Self {
        self.scenario_json = json.into();
        self
    }

    /// The scenario file as given (its name and bytes): attached with media
    /// type `application/json`.
    pub fn scenario_file(mut self, name: impl Into<String>, bytes: impl Into<Vec<u8>>) -> Self {
        self.scenario_file = Some((name.into(), bytes.into()));
        self
    }

    /// One entry of the `model` metadata (DOF counts, time step, integrator,
    /// track model, ...). Keys are sorted in the file.
    pub fn model_entry(mut self, key: impl Into<String>, value: impl ToString) -> Self {
        self.model.insert(key.into(), value.to_string());
        self
    }

    /// Several `model` entries at once.
    pub fn model<K: Into<String>, V: ToString>(
        mut self,
        entries: impl IntoIterator<Item = (K, V)>,
    ) -> Self {
        for (k, v) in entries {
            self.model.insert(k.into(), v.to_string());
        }
        self
    }

    /// Creates the recorder on `out` and writes the header, the `scenario`,
    /// `software` and `model` metadata and the scenario attachment, so that
    /// even a recording finished before its first message says what it is.
    pub fn create<W: Write + Seek>(self, out: W) -> Result<McapRecorder<W>, RecordError> {
        let library = format!("{} {}", self.software_name, env!("CARGO_PKG_VERSION"));
        // The file `write_options` describes, each chunk compressed in one
        // call (`chunked`).
        let mut writer = ChunkedWriter::new(
            out,
            "",
            &library,
            self.chunk_size_bytes,
            Some(self.zstd_level),
        )?;

        let meta = |name: &str, entries: &[(&str, &str)]| Metadata {
            name: name.to_owned(),
            metadata: entries
                .iter()
                .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
                .collect(),
        };
        writer.write_metadata(&meta("scenario", &[("json", &self.scenario_json)]))?;
        writer.write_metadata(&meta(
            "software",
            &[
                ("name", &self.software_name),
                ("version", env!("CARGO_PKG_VERSION")),
                ("git_commit", GIT_COMMIT),
            ],
        ))?;
        writer.write_metadata(&Metadata {
            name: "model".to_owned(),
            metadata: self.model,
        })?;
        if let Some((name, data)) = self.scenario_file {
            // Times are simulated times; the file was "created" at t = 0.
            writer.attach(&Attachment {
                log_time: 0,
                create_time: 0,
                name,
                media_type: "application/json".to_owned(),
                data: data.into(),
            })?;
        }
        Ok(McapRecorder {
            writer: Sink::Inline(Box::new(writer)),
            channels: Vec::new(),
            schema_ids: BTreeMap::new(),
            buffer: Vec::with_capacity(64 * 1024),
            tap: None,
        })
    }
}

impl RecorderBuilder {
    /// As [`Self::create`], but the MCAP framing, checksums, zstd and the
    /// writes to `out` happen on a writer thread of their own: the caller
    /// encodes each message and hands it over in batches. The file is the
    /// one [`Self::create`] writes, byte for byte (the thread makes the same
    /// calls in the same order). Where a second core is free, the recording
    /// then costs the simulation little more than the encoding.
    pub fn create_threaded<W: Write + Seek + Send + 'static>(
        self,
        out: W,
    ) -> Result<McapRecorder<W>, RecordError> {
        let mut recorder = self.create(out)?;
        let Sink::Inline(writer) = std::mem::replace(&mut recorder.writer, Sink::Finished) else {
            unreachable!("a new recorder writes inline");
        };
        recorder.writer = Sink::Thread(WriterThread::spawn(*writer));
        Ok(recorder)
    }
}

/// Streams typed protobuf messages into an MCAP file.
///
/// Register each topic once with [`Self::add_topic`], then [`Self::write`]
/// its messages. Memory stays bounded by one chunk whatever the run's length.
/// [`Self::finish`] writes the summary; a recorder dropped without it is
/// finished on drop (errors ignored), so an interrupted run still leaves a
/// valid file.
pub struct McapRecorder<W: Write + Seek> {
    writer: Sink<W>,
    channels: Vec<ChannelState>,
    schema_ids: BTreeMap<String, u16>,
    buffer: Vec<u8>,
    tap: Option<MessageTap>,
}

/// Sees every message as it is written: its topic, log time [ns] and
/// encoded bytes, as a reader of the file would ([`Self::set_tap`]).
pub type MessageTap = Box<dyn FnMut(&str, u64, &[u8]) + Send>;

// `builder()` lives on one concrete instantiation so that
// `McapRecorder::builder()` needs no type annotation; the builder itself
// creates a recorder on any `Write + Seek` output.
impl McapRecorder<std::io::Cursor<Vec<u8>>> {
    /// A builder with the default settings, for any output type.
    pub fn builder() -> RecorderBuilder {
        RecorderBuilder::default()
    }
}

impl<W: Write + Seek> McapRecorder<W> {
    /// Hands every message written from now on to `tap` as well: a sweep
    /// computes a run's KPIs from its messages as they are written, from the
    /// very bytes a reader of the file decodes, without reading the file
    /// back.
    pub fn set_tap(&mut self, tap: MessageTap) {
        self.tap = Some(tap);
    }

    /// Registers `topic` for messages of type `M`, writing `M`'s schema the
    /// first time it is used.
    pub fn add_topic<M: RecordedMessage>(&mut self, topic: &str) -> Result<Topic<M>, RecordError> {
        let index = self.register(
            topic,
            &M::full_name(),
            "protobuf",
            M::FILE_DESCRIPTOR_SET,
            "protobuf",
        )?;
        Ok(Topic {
            index,
            _message: PhantomData,
        })
    }

    /// Registers `topic` for ROS 2 `std_msgs/msg/String` messages (schema
    /// encoding `ros2msg`, message encoding `cdr`): the type on which ROS
    /// tools, Foxglove and Rerun's MCAP loader look for a robot description.
    pub fn add_ros2_string_topic(&mut self, topic: &str) -> Result<Ros2StringTopic, RecordError> {
        let index = self.register(
            topic,
            ROS2_STRING_SCHEMA_NAME,
            "ros2msg",
            ROS2_STRING_SCHEMA.as_bytes(),
            "cdr",
        )?;
        Ok(Ros2StringTopic { index })
    }

    fn register(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema_encoding: &str,
        schema_data: &[u8],
        message_encoding: &str,
    ) -> Result<usize, RecordError> {
        if self.channels.iter().any(|c| c.topic == topic) {
            return Err(RecordError::DuplicateTopic {
                topic: topic.to_owned(),
            });
        }
        let schema_id = match self.schema_ids.get(schema_name) {
            Some(&id) => id,
            None => {
                let id = self
                    .writer
                    .add_schema(schema_name, schema_encoding, schema_data)?;
                self.schema_ids.insert(schema_name.to_owned(), id);
                id
            }
        };
        let id = self
            .writer
            .add_channel(schema_id, topic, message_encoding)?;
        self.channels.push(ChannelState {
            id,
            topic: topic.to_owned(),
            sequence: 0,
            last_log_time_ns: None,
            messages: 0,
        });
        Ok(self.channels.len() - 1)
    }

    /// Writes one message on `topic` at simulated time `log_time_ns` (ns),
    /// which is both its log and its publish time. Messages of one topic must
    /// not go back in time. The message's `timestamp` field is the caller's
    /// to set to the same time (see [`super::timestamp`]).
    pub fn write<M: RecordedMessage>(
        &mut self,
        topic: &Topic<M>,
        log_time_ns: u64,
        message: &M,
    ) -> Result<(), RecordError> {
        self.check_time(topic.index, log_time_ns)?;
        // Encoded straight into the chunk (or the writer thread's batch):
        // no copy of the message on the way.
        let channel = &mut self.channels[topic.index];
        let header = channel.next_header(log_time_ns);
        let tap = &mut self.tap;
        let topic_name = &channel.topic;
        self.writer.message_with(
            &header,
            // `encode_raw`: `encode` would first add up the message's
            // length (`encoded_len`, a walk of every field) only to check
            // that a `Vec` has room, which it always has; the same bytes.
            &mut |buf| message.encode_raw(buf),
            &mut |data| {
                if let Some(tap) = tap {
                    tap(topic_name, log_time_ns, data);
                }
            },
        )?;
        channel.written(log_time_ns);
        Ok(())
    }

    /// Writes one `std_msgs/msg/String` holding `text` on `topic` at
    /// simulated time `log_time_ns` (ns), CDR-encoded (little endian).
    pub fn write_ros2_string(
        &mut self,
        topic: &Ros2StringTopic,
        log_time_ns: u64,
        text: &str,
    ) -> Result<(), RecordError> {
        self.check_time(topic.index, log_time_ns)?;
        self.buffer.clear();
        cdr_string(text, &mut self.buffer);
        self.write_buffer(topic.index, log_time_ns)
    }

    fn check_time(&self, index: usize, log_time_ns: u64) -> Result<(), RecordError> {
        let channel = &self.channels[index];
        match channel.last_log_time_ns {
            Some(previous_ns) if log_time_ns < previous_ns => Err(RecordError::TimeWentBackwards {
                topic: channel.topic.clone(),
                previous_ns,
                log_time_ns,
            }),
            _ => Ok(()),
        }
    }

    /// Writes the message in `self.buffer` on channel `index`.
    fn write_buffer(&mut self, index: usize, log_time_ns: u64) -> Result<(), RecordError> {
        let channel = &mut self.channels[index];
        let header = channel.next_header(log_time_ns);
        self.writer.message(&header, &self.buffer)?;
        if let Some(tap) = &mut self.tap {
            tap(&channel.topic, log_time_ns, &self.buffer);
        }
        channel.written(log_time_ns);
        Ok(())
    }

    /// Writes a further metadata record, e.g. a run's outcome.
    pub fn write_metadata(
        &mut self,
        name: &str,
        entries: BTreeMap<String, String>,
    ) -> Result<(), RecordError> {
        self.writer.metadata(Metadata {
            name: name.to_owned(),
            metadata: entries,
        })
    }

    /// Messages written so far on each topic, in registration order.
    pub fn message_counts(&self) -> impl Iterator<Item = (&str, u64)> {
        self.channels.iter().map(|c| (c.topic.as_str(), c.messages))
    }

    /// Writes the `run` metadata (`status` = `complete`), the last chunk and
    /// the summary section; returns the output stream and what was written.
    pub fn finish(self) -> Result<(W, RecordingSummary), RecordError> {
        self.finish_with_status("complete", "")
    }

    /// Finishes a run that stopped before its end (interrupted, or failed
    /// with `reason`): the `run` metadata says `status` = `stopped` and why,
    /// and the file is a complete, valid MCAP of what was recorded so far.
    pub fn finish_early(self, reason: &str) -> Result<(W, RecordingSummary), RecordError> {
        self.finish_with_status("stopped", reason)
    }

    fn finish_with_status(
        mut self,
        status: &str,
        reason: &str,
    ) -> Result<(W, RecordingSummary), RecordError> {
        let end_ns = self
            .channels
            .iter()
            .filter_map(|c| c.last_log_time_ns)
            .max()
            .unwrap_or(0);
        let mut run = BTreeMap::new();
        run.insert("status".to_owned(), status.to_owned());
        run.insert("end_time_ns".to_owned(), end_ns.to_string());
        if !reason.is_empty() {
            run.insert("reason".to_owned(), reason.to_owned());
        }
        self.write_metadata("run", run)?;
        let mut writer = std::mem::replace(&mut self.writer, Sink::Finished).into_writer()?;
        let stats = writer.finish()?;
        let result = RecordingSummary {
            message_count: stats.message_count,
            messages_per_topic: self
                .channels
                .iter()
                .map(|c| (c.topic.clone(), c.messages))
                .collect(),
            chunk_count: stats.chunk_count,
            time_range_ns: (stats.message_count > 0)
                .then_some((stats.message_start_time, stats.message_end_time)),
        };
        Ok((writer.into_inner(), result))
    }
}

/// The MCAP writer's settings of every recording trackdyn writes (a run's,
/// a recovered one's): chunked, zstd at `zstd_level` (negative: zstd's fast
/// levels), every index, statistics and CRC.
pub fn write_options(
    profile: &str,
    library: &str,
    chunk_size_bytes: u64,
    zstd_level: i32,
) -> WriteOptions {
    WriteOptions::new()
        .profile(profile)
        .library(library)
        .use_chunks(true)
        .chunk_size(Some(chunk_size_bytes))
        .compression(Some(Compression::Zstd))
        // The mcap crate takes the level as a u32 and hands it to zstd as
        // `level as i32`: the cast round-trips a negative level.
        .compression_level(zstd_level as u32)
        // One thread: the simulation owns the cores, and single-threaded
        // zstd output does not depend on the machine's core count.
        .compression_threads(0)
        .emit_message_indexes(true)
        .emit_chunk_indexes(true)
        .emit_statistics(true)
        .emit_summary_offsets(true)
        .emit_metadata_indexes(true)
        .emit_attachment_indexes(true)
        .repeat_schemas(true)
        .repeat_channels(true)
        .calculate_chunk_crcs(true)
        .calculate_data_section_crc(true)
        .calculate_summary_section_crc(true)
        .calculate_attachment_crcs(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ros2_string_is_cdr_with_header_length_and_nul() {
        let mut out = Vec::new();
        cdr_string("ab", &mut out);
        // Encapsulation CDR_LE, length 3 (two bytes and the NUL), "ab\0".
        assert_eq!(out, [0, 1, 0, 0, 3, 0, 0, 0, b'a', b'b', 0]);
    }

    #[test]
    fn a_ros2_string_topic_is_registered_as_ros2msg_and_cdr() {
        let mut rec = McapRecorder::builder()
            .create(std::io::Cursor::new(Vec::new()))
            .unwrap();
        let topic = rec.add_ros2_string_topic("/robot_description").unwrap();
        rec.write_ros2_string(&topic, 0, "<robot/>").unwrap();
        assert!(matches!(
            rec.add_ros2_string_topic("/robot_description"),
            Err(RecordError::DuplicateTopic { .. })
        ));
        let bytes = rec.finish().unwrap().0.into_inner();
        let messages: Vec<_> = mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(Result::unwrap)
            .collect();
        assert_eq!(messages.len(), 1);
        let m = &messages[0];
        assert_eq!(m.channel.message_encoding, "cdr");
        let schema = m.channel.schema.as_ref().unwrap();
        assert_eq!(
            (schema.name.as_str(), schema.encoding.as_str()),
            ("std_msgs/msg/String", "ros2msg")
        );
        assert_eq!(&schema.data[..], b"string data");
        assert_eq!(&m.data[8..m.data.len() - 1], b"<robot/>");
    }
}
