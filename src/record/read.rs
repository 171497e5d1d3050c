//! Reading recordings back, for `trackdyn inspect` and `trackdyn compare`:
//! robust against truncated and corrupt files.
//!
//! [`inspect`] reads only the footer and the summary section (statistics,
//! schemas, channels, chunk, metadata and attachment indexes) and the few
//! metadata records, so it takes the same time on a 10 GB file as on a 10 kB
//! one; the summary's CRC is checked. A file without a usable summary (a
//! truncated file, a corrupt summary) is scanned from the start instead, a
//! chunk at a time, up to the first damaged chunk: what lies before it is
//! reported, with a [`Damage`] saying where reading stopped and why.
//!
//! [`scan`] streams every message of a file the same way, for readers that
//! need the data (compare). Nothing here panics on bad input: every length
//! and offset read from the file is checked before it is used.

use std::collections::{BTreeMap, HashMap};
use std::io::{self, Read, Seek, SeekFrom};

use mcap::records::Record;
use mcap::MAGIC;

/// Why a file could not be read at all.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be read (missing, no permission, ...).
    #[error("{0}")]
    Io(#[from] io::Error),
    /// The file is not an MCAP file.
    #[error("not an MCAP file: {0}")]
    NotMcap(String),
    /// The file is damaged before anything usable.
    #[error("damaged MCAP file, nothing readable: {0}")]
    Unreadable(String),
}

/// Where reading a damaged file stopped.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Damage {
    /// What is wrong.
    pub reason: String,
    /// Messages read before the damage.
    pub messages_read: u64,
    /// Log time of the last message read before the damage [ns].
    pub read_until_ns: Option<u64>,
    /// Size of the file [bytes].
    pub file_size_bytes: u64,
}

impl std::fmt::Display for Damage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "damaged ({}); read {} messages before the damage",
            self.reason, self.messages_read
        )?;
        if let Some(t) = self.read_until_ns {
            write!(f, ", up to t = {:.6} s", t as f64 * 1e-9)?;
        }
        Ok(())
    }
}

/// A topic of a recording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    /// Channel id.
    pub channel_id: u16,
    /// Topic name.
    pub topic: String,
    /// Schema name (`trackdyn.BodyState`), empty without schema.
    pub schema_name: String,
    /// Schema encoding (`protobuf`).
    pub schema_encoding: String,
    /// Message encoding (`protobuf`).
    pub message_encoding: String,
    /// Messages on the topic.
    pub message_count: u64,
}

/// An attachment of a recording (its data is not read).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AttachmentInfo {
    /// File name.
    pub name: String,
    /// Media type.
    pub media_type: String,
    /// Size of its data [bytes].
    pub size_bytes: u64,
    /// Log time [ns].
    pub log_time_ns: u64,
}

/// What a recording holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordingInfo {
    /// Size of the file [bytes].
    pub file_size_bytes: u64,
    /// The `library` field of the header.
    pub library: String,
    /// Topics, by channel id.
    pub topics: Vec<TopicInfo>,
    /// Messages, all topics.
    pub message_count: u64,
    /// Log times of the first and last message [ns].
    pub time_range_ns: Option<(u64, u64)>,
    /// Chunks: from the summary, or those a scan read whole.
    pub chunk_count: u64,
    /// Metadata records, in file order: name and entries.
    pub metadata: Vec<(String, BTreeMap<String, String>)>,
    pub attachments: Vec<AttachmentInfo>,
    /// Read from the summary section (true) or by scanning the data.
    pub from_summary: bool,
    /// Why the summary was not used, when it was present but unusable.
    pub summary_problem: Option<String>,
    /// Where a scan stopped on damage.
    pub damage: Option<Damage>,
}

/// Footer record: opcode, length (20) and its body; then the end magic.
const FOOTER_RECORD_LEN: u64 = 1 + 8 + 20;

fn read_at<R: Read + Seek>(r: &mut R, offset: u64, len: u64) -> io::Result<Vec<u8>> {
    r.seek(SeekFrom::Start(offset))?;
    let mut buf = Vec::new();
    r.take(len).read_to_end(&mut buf)?;
    if buf.len() as u64 != len {
        return Err(io::Error::new(
            io::ErrorKind::UnexpectedEof,
            "file shorter than its index says",
        ));
    }
    Ok(buf)
}

fn le_u64(b: &[u8]) -> u64 {
    u64::from_le_bytes(b[..8].try_into().expect("8 bytes"))
}

/// What a recording holds, from its summary where it is usable, else by a
/// scan up to the first damage (see the module's documentation).
pub fn inspect<R: Read + Seek>(mut r: R) -> Result<RecordingInfo, ReadError> {
    let size = r.seek(SeekFrom::End(0))?;
    let head = read_at(&mut r, 0, size.min(MAGIC.len() as u64))?;
    if head != MAGIC {
        return Err(ReadError::NotMcap(if size < MAGIC.len() as u64 {
            format!("{size} bytes, shorter than the MCAP magic")
        } else {
            "does not start with the MCAP magic bytes".to_owned()
        }));
    }
    let problem = match from_summary(&mut r, size) {
        Ok(info) => return Ok(info),
        Err(problem) => problem,
    };
    r.seek(SeekFrom::Start(0))?;
    let mut info = scan_info(io::BufReader::with_capacity(1 << 20, r), size)?;
    info.summary_problem = Some(problem);
    Ok(info)
}

/// The summary path of [`inspect`]; `Err` says why the summary is unusable.
fn from_summary<R: Read + Seek>(r: &mut R, size: u64) -> Result<RecordingInfo, String> {
    let min = 2 * MAGIC.len() as u64 + FOOTER_RECORD_LEN;
    if size < min {
        return Err(format!("{size} bytes: too short for a footer"));
    }
    let io = |e: io::Error| e.to_string();
    let tail = read_at(
        r,
        size - MAGIC.len() as u64 - FOOTER_RECORD_LEN,
        FOOTER_RECORD_LEN + 8,
    )
    .map_err(io)?;
    if &tail[FOOTER_RECORD_LEN as usize..] != MAGIC {
        return Err("no MCAP magic at the end (truncated?)".to_owned());
    }
    if tail[0] != mcap::records::op::FOOTER || le_u64(&tail[1..9]) != 20 {
        return Err("no footer record before the end magic".to_owned());
    }
    let summary_start = le_u64(&tail[9..17]);
    let summary_crc = u32::from_le_bytes(tail[25..29].try_into().expect("4 bytes"));
    let footer_start = size - MAGIC.len() as u64 - FOOTER_RECORD_LEN;
    if summary_start == 0 {
        return Err("the file has no summary section".to_owned());
    }
    if summary_start < MAGIC.len() as u64 || summary_start > footer_start {
        return Err(format!(
            "summary start {summary_start} lies outside the file"
        ));
    }
    let summary = read_at(r, summary_start, footer_start - summary_start).map_err(io)?;
    if summary_crc != 0 {
        // The CRC covers the summary section and the footer up to the CRC.
        let mut hasher = crc32fast::Hasher::new();
        hasher.update(&summary);
        hasher.update(&tail[..FOOTER_RECORD_LEN as usize - 4]);
        let crc = hasher.finalize();
        if crc != summary_crc {
            return Err(format!(
                "summary CRC mismatch (stored {summary_crc:#010x}, computed {crc:#010x})"
            ));
        }
    }
    let mut schemas: HashMap<u16, (String, String)> = HashMap::new();
    let mut channels: BTreeMap<u16, (u16, String, String)> = BTreeMap::new();
    let mut stats = None;
    let mut metadata_indexes = Vec::new();
    let mut attachments = Vec::new();
    let mut chunk_indexes = 0u64;
    for record in mcap::read::LinearReader::sans_magic(&summary) {
        match record.map_err(|e| format!("summary section: {e}"))? {
            Record::Schema { header, .. } => {
                schemas.insert(header.id, (header.name, header.encoding));
            }
            Record::Channel(c) => {
                channels.insert(c.id, (c.schema_id, c.topic, c.message_encoding));
            }
            Record::Statistics(s) => stats = Some(s),
            Record::MetadataIndex(m) => metadata_indexes.push(m),
            Record::AttachmentIndex(a) => attachments.push(AttachmentInfo {
                name: a.name,
                media_type: a.media_type,
                size_bytes: a.data_size,
                log_time_ns: a.log_time,
            }),
            Record::ChunkIndex(_) => chunk_indexes += 1,
            _ => {}
        }
    }
    let stats = stats.ok_or("the summary has no statistics")?;
    let mut metadata = Vec::new();
    for index in metadata_indexes {
        let end = index
            .offset
            .checked_add(index.length)
            .filter(|&end| index.offset >= MAGIC.len() as u64 && end <= summary_start)
            .ok_or_else(|| format!("metadata index of {} points outside the data", index.name))?;
        let bytes = read_at(r, index.offset, end - index.offset).map_err(io)?;
        match mcap::read::LinearReader::sans_magic(&bytes).next() {
            Some(Ok(Record::Metadata(m))) => metadata.push((m.name, m.metadata)),
            _ => return Err(format!("metadata record {} unreadable", index.name)),
        }
    }
    // The header's library field: the header record follows the magic.
    let library = read_at(r, MAGIC.len() as u64, (summary_start - 8).min(64 * 1024))
        .ok()
        .and_then(|b| match mcap::read::LinearReader::sans_magic(&b).next() {
            Some(Ok(Record::Header(h))) => Some(h.library),
            _ => None,
        })
        .unwrap_or_default();
    let topics = channels
        .into_iter()
        .map(|(id, (schema_id, topic, message_encoding))| {
            let (schema_name, schema_encoding) =
                schemas.get(&schema_id).cloned().unwrap_or_default();
            TopicInfo {
                channel_id: id,
                topic,
                schema_name,
                schema_encoding,
                message_encoding,
                message_count: stats.channel_message_counts.get(&id).copied().unwrap_or(0),
            }
        })
        .collect();
    Ok(RecordingInfo {
        file_size_bytes: size,
        library,
        topics,
        message_count: stats.message_count,
        time_range_ns: (stats.message_count > 0)
            .then_some((stats.message_start_time, stats.message_end_time)),
        chunk_count: u64::from(stats.chunk_count).max(chunk_indexes),
        metadata,
        attachments,
        from_summary: true,
        summary_problem: None,
        damage: None,
    })
}

/// A channel met while scanning, with its schema.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScannedChannel {
    /// Channel id.
    pub id: u16,
    /// Topic name.
    pub topic: String,
    /// Message encoding.
    pub message_encoding: String,
    /// Schema name, empty without.
    pub schema_name: String,
    /// Schema encoding.
    pub schema_encoding: String,
    /// Schema data (a FileDescriptorSet for protobuf).
    pub schema_data: Vec<u8>,
}

/// What a scan met besides messages.
#[derive(Debug, Clone, Default)]
pub struct ScanReport {
    /// The header's library field.
    pub library: String,
    /// Channels by id.
    pub channels: BTreeMap<u16, ScannedChannel>,
    /// Metadata records in file order.
    pub metadata: Vec<(String, BTreeMap<String, String>)>,
    pub attachments: Vec<AttachmentInfo>,
    /// Messages.
    pub message_count: u64,
    /// Chunks read whole.
    pub chunk_count: u64,
    /// Where the scan stopped on damage.
    pub damage: Option<Damage>,
}

/// Streams every message of the file in `bytes` to `on_message(channel,
/// log_time_ns, data)`, from the start up to the data end record or the
/// first damage. A chunk counts whole or not at all (see [`walk`]). Fails
/// when the file is not MCAP at all or is damaged before its first channel
/// or metadata record.
pub fn scan(
    bytes: &[u8],
    on_message: impl FnMut(&ScannedChannel, u64, &[u8]),
) -> Result<ScanReport, ReadError> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err(ReadError::NotMcap(
            "does not start with the MCAP magic bytes".to_owned(),
        ));
    }
    scan_from(bytes, bytes.len() as u64, on_message)
}

/// [`scan`] of a stream that starts with the MCAP magic.
fn scan_from(
    input: impl Read,
    file_size_bytes: u64,
    mut on_message: impl FnMut(&ScannedChannel, u64, &[u8]),
) -> Result<ScanReport, ReadError> {
    let mut report = ScanReport::default();
    let mut last_ns = None;
    let end = walk(input, file_size_bytes, |defined, record| match record {
        Record::Header(h) => report.library = h.library,
        Record::Message { header, data } => {
            // `walk` hands on no message whose channel is undefined.
            if let Some(channel) = defined.channels.get(&header.channel_id) {
                on_message(channel, header.log_time, &data);
            }
            report.message_count += 1;
            last_ns = Some(header.log_time);
        }
        Record::Metadata(m) => report.metadata.push((m.name, m.metadata)),
        Record::Attachment { header, data, .. } => report.attachments.push(AttachmentInfo {
            name: header.name,
            media_type: header.media_type,
            size_bytes: data.len() as u64,
            log_time_ns: header.log_time,
        }),
        _ => {}
    })?;
    report.channels = end.defined.channels;
    report.chunk_count = end.chunks;
    report.damage = end.damage.map(|reason| Damage {
        reason,
        messages_read: report.message_count,
        read_until_ns: last_ns,
        file_size_bytes,
    });
    if let Some(d) = &report.damage {
        if report.channels.is_empty() && report.metadata.is_empty() {
            return Err(ReadError::Unreadable(d.reason.clone()));
        }
    }
    Ok(report)
}

/// The schemas and channels a [`walk`] has met so far.
#[derive(Debug, Default)]
pub(crate) struct Defined {
    /// Schema id → name, encoding, data.
    schemas: HashMap<u16, (String, String, Vec<u8>)>,
    /// The channel records as read, to compare a repetition with.
    records: HashMap<u16, mcap::records::Channel>,
    /// Channels by id, with their schemas.
    pub(crate) channels: BTreeMap<u16, ScannedChannel>,
}

impl Defined {
    /// Takes in the schemas and channels among `records`, in order, and
    /// checks that each message's channel and each channel's schema is
    /// defined before it and that a definition repeated is the same.
    fn admit(&mut self, records: &[Record<'_>]) -> Result<(), String> {
        for record in records {
            match record {
                Record::Schema { header, data } => {
                    let schema = (header.name.clone(), header.encoding.clone(), data.to_vec());
                    match self.schemas.get(&header.id) {
                        Some(known) if *known != schema => {
                            return Err(format!("schema {} defined twice, differently", header.id))
                        }
                        Some(_) => {}
                        None => {
                            self.schemas.insert(header.id, schema);
                        }
                    }
                }
                Record::Channel(c) => {
                    if let Some(known) = self.records.get(&c.id) {
                        if known != c {
                            return Err(format!("channel {} defined twice, differently", c.id));
                        }
                        continue;
                    }
                    let (schema_name, schema_encoding, schema_data) = match c.schema_id {
                        0 => Default::default(),
                        id => self.schemas.get(&id).cloned().ok_or_else(|| {
                            format!(
                                "channel {} ({}) has schema {id}, never defined",
                                c.id, c.topic
                            )
                        })?,
                    };
                    self.records.insert(c.id, c.clone());
                    self.channels.insert(
                        c.id,
                        ScannedChannel {
                            id: c.id,
                            topic: c.topic.clone(),
                            message_encoding: c.message_encoding.clone(),
                            schema_name,
                            schema_encoding,
                            schema_data,
                        },
                    );
                }
                Record::Message { header, .. }
                    if !self.channels.contains_key(&header.channel_id) =>
                {
                    return Err(format!(
                        "a message on channel {} that was never defined",
                        header.channel_id
                    ));
                }
                // Indexes follow their chunk, whose channels are defined by
                // then: one of another channel is damage (a chunk whose
                // opcode was flipped to the message index's, say, would
                // otherwise be skipped unnoticed with its messages).
                Record::MessageIndex(index) if !self.channels.contains_key(&index.channel_id) => {
                    return Err(format!(
                        "a message index of channel {} that was never defined",
                        index.channel_id
                    ));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Schema `id`: name, encoding and data.
    pub(crate) fn schema(&self, id: u16) -> Option<&(String, String, Vec<u8>)> {
        self.schemas.get(&id)
    }
}

/// How a [`walk`] through a file's data section ended.
#[derive(Debug)]
pub(crate) struct WalkEnd {
    /// The schemas and channels met.
    pub(crate) defined: Defined,
    /// Chunks read whole.
    pub(crate) chunks: u64,
    /// Why the walk stopped before the data end record, if it did.
    pub(crate) damage: Option<String>,
}

/// Walks the data section of the MCAP file `input` (`file_size_bytes`
/// long, from its magic) up to the data end record or the first damage,
/// handing each record to `on_record` with what is defined so far. A chunk
/// is read whole before any of its records is handed on, one by one: it
/// decompresses, its CRC holds, every record in it parses and passes
/// [`Defined::admit`]; a chunk that fails ends the walk with nothing of it
/// handed on. Lengths read from the file are bounded by
/// [`record_length_limit`]. Fails only on an I/O error of `input`.
pub(crate) fn walk(
    mut input: impl Read,
    file_size_bytes: u64,
    mut on_record: impl FnMut(&Defined, Record<'_>),
) -> io::Result<WalkEnd> {
    use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
    let limit = record_length_limit(usize::try_from(file_size_bytes).unwrap_or(usize::MAX));
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_skip_end_magic(true)
            .with_emit_chunks(true)
            .with_record_length_limit(limit),
    );
    let mut end = WalkEnd {
        defined: Defined::default(),
        chunks: 0,
        damage: None,
    };
    let mut ended = false;
    // The opcode of the previous record: a message index follows its chunk
    // or another index (a chunk whose opcode was damaged into an unknown
    // one would otherwise be skipped with its messages, unnoticed).
    let mut previous_opcode = 0u8;
    while let Some(event) = reader.next_event() {
        let (opcode, data) = match event {
            Ok(LinearReadEvent::ReadRequest(need)) => {
                let read = read_some(&mut input, reader.insert(need))?;
                reader.notify_read(read);
                continue;
            }
            Ok(LinearReadEvent::Record { opcode, data }) => (opcode, data),
            // The mcap writer fills in a chunk's length once the chunk is
            // complete: a file that ends in a chunk being written.
            Err(mcap::McapError::RecordTooLarge {
                opcode: mcap::records::op::CHUNK,
                len: u64::MAX,
            }) => {
                end.damage = Some(format!(
                    "chunk {} was still being written when the file ended",
                    end.chunks + 1
                ));
                break;
            }
            // A chunk complete and the file ending in its message indexes:
            // the writer's other state while a run goes on (below).
            Err(mcap::McapError::UnexpectedEof) if after_chunk(previous_opcode) => {
                end.damage = Some(between_chunks(end.chunks));
                break;
            }
            Err(e) => {
                end.damage = Some(e.to_string());
                break;
            }
        };
        let follows = std::mem::replace(&mut previous_opcode, opcode);
        if opcode == mcap::records::op::MESSAGE_INDEX
            && follows != mcap::records::op::CHUNK
            && follows != mcap::records::op::MESSAGE_INDEX
        {
            end.damage = Some(format!(
                "a message index after chunk {} that follows no chunk",
                end.chunks
            ));
            break;
        }
        if opcode == mcap::records::op::CHUNK {
            let records = match chunk_records(data, limit) {
                Ok(records) => records,
                Err(e) => {
                    end.damage = Some(format!("chunk {}: {e}", end.chunks + 1));
                    break;
                }
            };
            if let Err(e) = end.defined.admit(&records) {
                end.damage = Some(format!("chunk {}: {e}", end.chunks + 1));
                break;
            }
            end.chunks += 1;
            for record in records {
                on_record(&end.defined, record);
            }
            continue;
        }
        let record = match mcap::read::parse_record(opcode, data) {
            Ok(record) => record,
            Err(e) => {
                end.damage = Some(e.to_string());
                break;
            }
        };
        if matches!(record, Record::DataEnd(_)) {
            ended = true;
            break;
        }
        if let Err(e) = end.defined.admit(std::slice::from_ref(&record)) {
            end.damage = Some(e);
            break;
        }
        on_record(&end.defined, record);
    }
    if !ended && end.damage.is_none() {
        end.damage = Some(if after_chunk(previous_opcode) {
            between_chunks(end.chunks)
        } else {
            "the file ends before its data end record (truncated)".to_owned()
        });
    }
    Ok(end)
}

/// Whether a record of `opcode` is a chunk or one of the message indexes
/// that follow it.
fn after_chunk(opcode: u8) -> bool {
    opcode == mcap::records::op::CHUNK || opcode == mcap::records::op::MESSAGE_INDEX
}

/// The damage of a file that ends after its chunk `chunks` is complete, in
/// or after that chunk's message indexes. A running writer is in one of two
/// states: a chunk begun (its length `u64::MAX`, "still being written"), or
/// between one chunk's completed record and the next one's start, writing
/// the message indexes; a run killed in the second (more likely on a busy
/// machine, where the writer waits for the processor there) leaves this.
fn between_chunks(chunks: u64) -> String {
    format!(
        "chunk {chunks} was complete; its message indexes or chunk {} were still being written when the file ended",
        chunks + 1
    )
}

/// The records of the chunk whose record body is `body`: decompressed, its
/// CRC checked before any record is parsed, every length bounded by `limit`.
fn chunk_records(body: &[u8], limit: usize) -> mcap::McapResult<Vec<Record<'static>>> {
    use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_skip_start_magic(true)
            .with_skip_end_magic(true)
            .with_prevalidate_chunk_crcs(true)
            .with_record_length_limit(limit),
    );
    let length = (body.len() as u64).to_le_bytes();
    let mut input = [mcap::records::op::CHUNK]
        .as_slice()
        .chain(length.as_slice())
        .chain(body);
    let mut records = Vec::new();
    while let Some(event) = reader.next_event() {
        match event? {
            LinearReadEvent::ReadRequest(need) => {
                let read = read_some(&mut input, reader.insert(need))?;
                reader.notify_read(read);
            }
            LinearReadEvent::Record { opcode, data } => {
                records.push(mcap::read::parse_record(opcode, data)?.into_owned());
            }
        }
    }
    Ok(records)
}

/// One `read` into `buf`, retried when interrupted; 0 at the end.
fn read_some(input: &mut impl Read, buf: &mut [u8]) -> io::Result<usize> {
    loop {
        match input.read(buf) {
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            other => return other,
        }
    }
}

/// The largest record (or uncompressed chunk) a scan accepts in a file of
/// `file_len` bytes: 100 times the file (zstd rarely compresses simulation
/// output more than tenfold), at least 64 MiB, at most 4 GiB.
pub fn record_length_limit(file_len: usize) -> usize {
    file_len.saturating_mul(100).clamp(64 << 20, 4 << 30)
}

/// [`inspect`]'s fallback: a scan counting messages per channel.
fn scan_info(input: impl Read, file_size_bytes: u64) -> Result<RecordingInfo, ReadError> {
    let mut counts: BTreeMap<u16, u64> = BTreeMap::new();
    let mut range: Option<(u64, u64)> = None;
    let report = scan_from(input, file_size_bytes, |c, t, _| {
        *counts.entry(c.id).or_default() += 1;
        range = Some(range.map_or((t, t), |(a, b)| (a.min(t), b.max(t))));
    })?;
    Ok(RecordingInfo {
        file_size_bytes,
        library: report.library,
        topics: report
            .channels
            .values()
            .map(|c| TopicInfo {
                channel_id: c.id,
                topic: c.topic.clone(),
                schema_name: c.schema_name.clone(),
                schema_encoding: c.schema_encoding.clone(),
                message_encoding: c.message_encoding.clone(),
                message_count: counts.get(&c.id).copied().unwrap_or(0),
            })
            .collect(),
        message_count: report.message_count,
        time_range_ns: range,
        chunk_count: report.chunk_count,
        metadata: report.metadata,
        attachments: report.attachments,
        from_summary: false,
        summary_problem: None,
        damage: report.damage,
    })
}
