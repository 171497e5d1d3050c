//! The recordings' MCAP writer: chunks gathered uncompressed in memory and
//! compressed each in one zstd call when it is full.
//!
//! It writes the file the mcap crate's `Writer` writes with trackdyn's
//! settings ([`super::write_options`]: chunked, every index, statistics,
//! summary offsets, schemas and channels repeated in the summary, every
//! CRC), record for record and field for field; only the compressed bytes
//! of each chunk differ. The crate hands each record to zstd's streaming
//! compressor field by field (some seven `ZSTD_compressStream2` calls a
//! message), which copies them into its window and compresses each block
//! against a circular buffer (zstd's slower "external dictionary" search);
//! here a chunk's records are appended to one buffer and compressed from it
//! in one call at the chunk's end. As the crate does, a chunk's record is
//! begun in the file when the chunk opens (length `u64::MAX`, placeholder
//! fields) and its fields are written over once it is complete, so that a
//! killed run's file looks as it did. With compression off the two
//! writers' files are the same bytes (a test holds them so).
//!
//! The MCAP format: <https://mcap.dev/spec>.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use mcap::records::{
    op, AttachmentIndex, ChunkIndex, MessageHeader, MessageIndexEntry, Metadata, MetadataIndex,
};
use mcap::{Attachment, McapError, MAGIC};

/// What a finished file holds, from its statistics record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct WrittenStats {
    /// Messages, all channels.
    pub message_count: u64,
    /// Chunks.
    pub chunk_count: u32,
    /// Log time of the first and the last message (ns); `(0, 0)` without
    /// messages.
    pub message_start_time: u64,
    /// See `message_start_time`.
    pub message_end_time: u64,
}

struct SchemaEntry {
    name: String,
    encoding: String,
    data: Vec<u8>,
}

struct ChannelEntry {
    schema_id: u16,
    topic: String,
    message_encoding: String,
}

/// Appends MCAP's primitive types, little-endian.
trait Put {
    fn u8(&mut self, v: u8);
    fn u16(&mut self, v: u16);
    fn u32(&mut self, v: u32);
    fn u64(&mut self, v: u64);
    fn string(&mut self, s: &str);
    fn op_len(&mut self, op: u8, len: u64);
}

impl Put for Vec<u8> {
    fn u8(&mut self, v: u8) {
        self.push(v);
    }
    fn u16(&mut self, v: u16) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn string(&mut self, s: &str) {
        self.u32(len_u32(s.len()));
        self.extend_from_slice(s.as_bytes());
    }
    fn op_len(&mut self, op: u8, len: u64) {
        self.u8(op);
        self.u64(len);
    }
}

fn len_u32(n: usize) -> u32 {
    u32::try_from(n).expect("an MCAP string, map or array under 4 GiB")
}

/// Bytes of a string as MCAP stores it (length prefix and bytes).
fn string_len(s: &str) -> u64 {
    4 + s.len() as u64
}

/// A `Map<string, string>`: its byte length, then key and value of each entry.
fn put_string_map(buf: &mut Vec<u8>, map: &BTreeMap<String, String>) {
    let bytes: u64 = map.iter().map(|(k, v)| string_len(k) + string_len(v)).sum();
    buf.u32(u32::try_from(bytes).expect("an MCAP map under 4 GiB"));
    for (k, v) in map {
        buf.string(k);
        buf.string(v);
    }
}

/// A `Map<uint16, uint64>`.
fn put_int_map(buf: &mut Vec<u8>, map: &BTreeMap<u16, u64>) {
    buf.u32(len_u32(map.len() * 10));
    for (&k, &v) in map {
        buf.u16(k);
        buf.u64(v);
    }
}

/// Writes an MCAP file whose chunks are compressed (zstd) or stored, each
/// a whole at its end. Same calls as the mcap crate's `Writer`, for the
/// records trackdyn writes.
pub(crate) struct ChunkedWriter<W: Write + Seek> {
    out: Option<W>,
    /// Bytes written to `out`.
    position: u64,
    /// CRC of everything written to `out` (the data section's, until the
    /// `DataEnd` record).
    data_crc: crc32fast::Hasher,
    failed: bool,
    finished: Option<WrittenStats>,
    /// A chunk is finished before a message once its records pass this size.
    chunk_size: u64,
    zstd: Option<zstd::bulk::Compressor<'static>>,

    /// The open chunk's records, uncompressed.
    chunk: Vec<u8>,
    chunk_open: bool,
    /// Where the open chunk's record starts in the file.
    chunk_start: u64,
    chunk_bounds: Option<(u64, u64)>,
    /// The open chunk's message index, per channel id (0 unused).
    chunk_index: Vec<Vec<MessageIndexEntry>>,
    /// Scratch: a chunk's compressed records, and a record's fields.
    compressed: Vec<u8>,
    record: Vec<u8>,

    schemas: Vec<SchemaEntry>,
    channels: Vec<ChannelEntry>,
    channel_message_counts: BTreeMap<u16, u64>,
    message_bounds: Option<(u64, u64)>,
    chunk_indexes: Vec<ChunkIndex>,
    attachment_indexes: Vec<AttachmentIndex>,
    metadata_indexes: Vec<MetadataIndex>,
}

impl<W: Write + Seek> ChunkedWriter<W> {
    /// Writes the magic and the header record. `zstd_level`: `None` stores
    /// the chunks uncompressed.
    pub(crate) fn new(
        out: W,
        profile: &str,
        library: &str,
        chunk_size: u64,
        zstd_level: Option<i32>,
    ) -> Result<Self, McapError> {
        let zstd = match zstd_level {
            Some(level) => Some(zstd::bulk::Compressor::new(level)?),
            None => None,
        };
        let mut w = Self {
            out: Some(out),
            position: 0,
            data_crc: crc32fast::Hasher::new(),
            failed: false,
            finished: None,
            chunk_size,
            zstd,
            chunk: Vec::new(),
            chunk_open: false,
            chunk_start: 0,
            chunk_bounds: None,
            chunk_index: Vec::new(),
            compressed: Vec::new(),
            record: Vec::new(),
            schemas: Vec::new(),
            channels: Vec::new(),
            channel_message_counts: BTreeMap::new(),
            message_bounds: None,
            chunk_indexes: Vec::new(),
            attachment_indexes: Vec::new(),
            metadata_indexes: Vec::new(),
        };
        let mut rec = Vec::new();
        rec.extend_from_slice(MAGIC);
        rec.op_len(op::HEADER, string_len(profile) + string_len(library));
        rec.string(profile);
        rec.string(library);
        w.write_out(&rec)?;
        Ok(w)
    }

    fn check(&self) -> Result<(), McapError> {
        assert!(
            self.finished.is_none(),
            "Trying to write a record on a finished MCAP"
        );
        if self.failed {
            return Err(McapError::AttemptedWriteAfterFailure);
        }
        Ok(())
    }

    /// Writes `bytes` to the output, counted and hashed; a failure makes
    /// every later write fail.
    fn write_out(&mut self, bytes: &[u8]) -> Result<(), McapError> {
        self.write_out_as(bytes, true)
    }

    /// As [`Self::write_out`], hashed or not.
    fn write_out_as(&mut self, bytes: &[u8], hashed: bool) -> Result<(), McapError> {
        let out = self
            .out
            .as_mut()
            .expect("the output is held until into_inner");
        if let Err(e) = out.write_all(bytes) {
            self.failed = true;
            return Err(e.into());
        }
        self.position += bytes.len() as u64;
        if hashed {
            self.data_crc.update(bytes);
        }
        Ok(())
    }

    /// Moves the output to `to`.
    fn seek_out(&mut self, to: std::io::SeekFrom) -> Result<(), McapError> {
        let out = self
            .out
            .as_mut()
            .expect("the output is held until into_inner");
        if let Err(e) = out.seek(to) {
            self.failed = true;
            return Err(e.into());
        }
        Ok(())
    }

    /// Writes `self.record` to the output.
    fn write_record_out(&mut self) -> Result<(), McapError> {
        let record = std::mem::take(&mut self.record);
        let written = self.write_out(&record);
        self.record = record;
        written
    }

    /// Starts a chunk: as the mcap crate's writer, its record is begun in
    /// the file at once with the length `u64::MAX` and placeholder fields,
    /// filled in when the chunk is written, so that the file of a killed
    /// run ends in a chunk that says it was being written
    /// (`record::read` tells it from damage).
    fn open_chunk(&mut self) -> Result<(), McapError> {
        if self.chunk_open {
            return Ok(());
        }
        let compression = self.compression();
        let rec = &mut self.record;
        rec.clear();
        put_chunk_header(
            rec,
            compression,
            u64::MAX,
            0,
            0,
            u64::MAX,
            u32::MAX,
            u64::MAX,
        );
        self.chunk_start = self.position;
        let record = std::mem::take(&mut self.record);
        let written = self.write_out_as(&record, false);
        self.record = record;
        written?;
        // Out to the file now (not left in a buffer of the output until the
        // chunk's end), so that a killed run's file ends in it.
        let out = self
            .out
            .as_mut()
            .expect("the output is held until into_inner");
        if let Err(e) = out.flush() {
            self.failed = true;
            return Err(e.into());
        }
        self.chunk_open = true;
        self.chunk.clear();
        // A chunk ends past `chunk_size` by at most one message: room for
        // it, so that the buffer is not copied to grow.
        let room = usize::try_from(self.chunk_size.min(1 << 26)).unwrap_or(1 << 26);
        self.chunk.reserve(room + (64 << 10));
        Ok(())
    }

    fn compression(&self) -> &'static str {
        if self.zstd.is_some() {
            "zstd"
        } else {
            ""
        }
    }

    /// Adds a schema (id 1, 2, … in order), written into the chunk; the
    /// same content gives the same id.
    pub(crate) fn add_schema(
        &mut self,
        name: &str,
        encoding: &str,
        data: &[u8],
    ) -> Result<u16, McapError> {
        self.check()?;
        if let Some(i) = self
            .schemas
            .iter()
            .position(|s| s.name == name && s.encoding == encoding && s.data == data)
        {
            return Ok(i as u16 + 1);
        }
        let id = u16::try_from(self.schemas.len() + 1).map_err(|_| McapError::TooManySchemas)?;
        self.open_chunk()?;
        put_schema(&mut self.chunk, id, name, encoding, data);
        self.schemas.push(SchemaEntry {
            name: name.to_owned(),
            encoding: encoding.to_owned(),
            data: data.to_vec(),
        });
        Ok(id)
    }

    /// Adds a channel without metadata (id 1, 2, … in order), written into
    /// the chunk.
    pub(crate) fn add_channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        message_encoding: &str,
    ) -> Result<u16, McapError> {
        self.check()?;
        if let Some(i) = self.channels.iter().position(|c| {
            c.schema_id == schema_id && c.topic == topic && c.message_encoding == message_encoding
        }) {
            return Ok(i as u16 + 1);
        }
        if schema_id != 0 && usize::from(schema_id) > self.schemas.len() {
            return Err(McapError::UnknownSchema(topic.into(), schema_id));
        }
        let id = u16::try_from(self.channels.len() + 1).map_err(|_| McapError::TooManyChannels)?;
        self.open_chunk()?;
        put_channel(&mut self.chunk, id, schema_id, topic, message_encoding);
        self.channels.push(ChannelEntry {
            schema_id,
            topic: topic.to_owned(),
            message_encoding: message_encoding.to_owned(),
        });
        Ok(id)
    }

    /// Writes a message on an added channel.
    pub(crate) fn write_message(
        &mut self,
        header: &MessageHeader,
        data: &[u8],
    ) -> Result<(), McapError> {
        self.write_message_with(header, &mut |buf| buf.extend_from_slice(data), &mut |_| {})
    }

    /// Writes a message on an added channel, its bytes appended to the
    /// chunk by `encode`; `written` sees them.
    pub(crate) fn write_message_with(
        &mut self,
        header: &MessageHeader,
        encode: &mut dyn FnMut(&mut Vec<u8>),
        written: &mut dyn FnMut(&[u8]),
    ) -> Result<(), McapError> {
        self.check()?;
        let channel = header.channel_id;
        if channel == 0 || usize::from(channel) > self.channels.len() {
            return Err(McapError::UnknownChannel(header.sequence, channel));
        }
        let t = header.log_time;
        self.message_bounds = Some(bounds_with(self.message_bounds, t));
        *self.channel_message_counts.entry(channel).or_insert(0) += 1;
        if self.chunk_open && self.chunk.len() as u64 > self.chunk_size {
            self.finish_chunk()?;
        }
        self.open_chunk()?;
        self.chunk_bounds = Some(bounds_with(self.chunk_bounds, t));
        let index = usize::from(channel);
        if self.chunk_index.len() <= index {
            self.chunk_index.resize_with(index + 1, Vec::new);
        }
        self.chunk_index[index].push(MessageIndexEntry {
            log_time: t,
            offset: self.chunk.len() as u64,
        });
        let c = &mut self.chunk;
        let len_at = c.len() + 1;
        c.op_len(op::MESSAGE, 0);
        c.u16(channel);
        c.u32(header.sequence);
        c.u64(t);
        c.u64(header.publish_time);
        let data_at = c.len();
        encode(c);
        written(&c[data_at..]);
        let len = (2 + 4 + 8 + 8 + c.len() - data_at) as u64;
        c[len_at..len_at + 8].copy_from_slice(&len.to_le_bytes());
        Ok(())
    }

    /// Compresses and writes the open chunk, then its message indexes.
    fn finish_chunk(&mut self) -> Result<(), McapError> {
        if !self.chunk_open {
            return Ok(());
        }
        self.chunk_open = false;
        let uncompressed_size = self.chunk.len() as u64;
        let uncompressed_crc = crc32fast::hash(&self.chunk);
        let compression = self.compression();
        if let Some(z) = &mut self.zstd {
            self.compressed.clear();
            self.compressed
                .reserve(zstd::zstd_safe::compress_bound(self.chunk.len()));
            if let Err(e) = z.compress_to_buffer(&self.chunk, &mut self.compressed) {
                self.failed = true;
                return Err(e.into());
            }
        }
        let compressed_size = if self.zstd.is_some() {
            self.compressed.len()
        } else {
            self.chunk.len()
        } as u64;
        let (start, end) = self.chunk_bounds.take().unwrap_or((0, 0));
        let chunk_start_offset = self.chunk_start;
        // The records after the placeholder fields, then the fields
        // themselves; the data section's CRC is of the bytes as they end
        // up, the fields before the records.
        let rec = &mut self.record;
        rec.clear();
        let header_len = 8 + 8 + 8 + 4 + string_len(compression) + 8;
        put_chunk_header(
            rec,
            compression,
            header_len + compressed_size,
            start,
            end,
            uncompressed_size,
            uncompressed_crc,
            compressed_size,
        );
        self.data_crc.update(&self.record);
        let data = if self.zstd.is_some() {
            std::mem::take(&mut self.compressed)
        } else {
            std::mem::take(&mut self.chunk)
        };
        let written = self.write_out(&data);
        if self.zstd.is_some() {
            self.compressed = data;
        } else {
            self.chunk = data;
        }
        written?;
        let data_end = self.position;
        self.seek_out(std::io::SeekFrom::Start(chunk_start_offset))?;
        let record = std::mem::take(&mut self.record);
        let written = self.write_out_as(&record, false);
        self.record = record;
        written?;
        self.seek_out(std::io::SeekFrom::End(0))?;
        self.position = data_end;
        let chunk_length = self.position - chunk_start_offset;

        let indexes_start = self.position;
        let mut message_index_offsets = BTreeMap::new();
        let mut chunk_index = std::mem::take(&mut self.chunk_index);
        for (channel, entries) in chunk_index.iter_mut().enumerate() {
            if entries.is_empty() {
                continue;
            }
            let channel = channel as u16;
            message_index_offsets.insert(channel, self.position);
            let rec = &mut self.record;
            rec.clear();
            rec.op_len(op::MESSAGE_INDEX, 2 + 4 + 16 * entries.len() as u64);
            rec.u16(channel);
            rec.u32(len_u32(16 * entries.len()));
            for e in entries.iter() {
                rec.u64(e.log_time);
                rec.u64(e.offset);
            }
            entries.clear();
            if let Err(e) = self.write_record_out() {
                self.chunk_index = chunk_index;
                return Err(e);
            }
        }
        self.chunk_index = chunk_index;
        let message_index_length = self.position - indexes_start;
        self.chunk_indexes.push(ChunkIndex {
            message_start_time: start,
            message_end_time: end,
            chunk_start_offset,
            chunk_length,
            message_index_offsets,
            message_index_length,
            compression: compression.to_owned(),
            compressed_size,
            uncompressed_size,
        });
        self.chunk.clear();
        Ok(())
    }

    /// Writes a metadata record (after finishing the open chunk).
    pub(crate) fn write_metadata(&mut self, metadata: &Metadata) -> Result<(), McapError> {
        self.check()?;
        self.finish_chunk()?;
        let offset = self.position;
        let map: u64 = metadata
            .metadata
            .iter()
            .map(|(k, v)| string_len(k) + string_len(v))
            .sum();
        let rec = &mut self.record;
        rec.clear();
        rec.op_len(op::METADATA, string_len(&metadata.name) + 4 + map);
        rec.string(&metadata.name);
        put_string_map(rec, &metadata.metadata);
        self.write_record_out()?;
        self.metadata_indexes.push(MetadataIndex {
            offset,
            length: self.position - offset,
            name: metadata.name.clone(),
        });
        Ok(())
    }

    /// Writes an attachment record (after finishing the open chunk).
    pub(crate) fn attach(&mut self, attachment: &Attachment) -> Result<(), McapError> {
        self.check()?;
        self.finish_chunk()?;
        let offset = self.position;
        let rec = &mut self.record;
        rec.clear();
        let fields = 8 + 8 + string_len(&attachment.name) + string_len(&attachment.media_type);
        let data = &attachment.data[..];
        rec.op_len(op::ATTACHMENT, fields + 8 + data.len() as u64 + 4);
        let crc_from = rec.len();
        rec.u64(attachment.log_time);
        rec.u64(attachment.create_time);
        rec.string(&attachment.name);
        rec.string(&attachment.media_type);
        rec.u64(data.len() as u64);
        rec.extend_from_slice(data);
        let crc = crc32fast::hash(&rec[crc_from..]);
        rec.u32(crc);
        self.write_record_out()?;
        self.attachment_indexes.push(AttachmentIndex {
            offset,
            length: self.position - offset,
            log_time: attachment.log_time,
            create_time: attachment.create_time,
            data_size: data.len() as u64,
            name: attachment.name.clone(),
            media_type: attachment.media_type.clone(),
        });
        Ok(())
    }

    /// Writes the last chunk, the data end, the summary section and the
    /// footer; flushes the output. A second call returns the first's
    /// figures.
    pub(crate) fn finish(&mut self) -> Result<WrittenStats, McapError> {
        if let Some(stats) = self.finished {
            return Ok(stats);
        }
        if self.failed {
            return Err(McapError::AttemptedWriteAfterFailure);
        }
        self.finish_chunk()?;
        let (message_start_time, message_end_time) = self.message_bounds.unwrap_or((0, 0));
        let stats = WrittenStats {
            message_count: self.channel_message_counts.values().sum(),
            chunk_count: self.chunk_indexes.len() as u32,
            message_start_time,
            message_end_time,
        };
        let data_section_crc = self.data_crc.clone().finalize();
        let mut rec = Vec::new();
        rec.op_len(op::DATA_END, 4);
        rec.u32(data_section_crc);
        self.write_out(&rec)?;

        // The summary section, built whole, then written.
        let summary_start = self.position;
        let mut s = Vec::new();
        let mut offsets: Vec<(u8, u64, u64)> = Vec::new();
        let mut group = |s: &mut Vec<u8>, opcode: u8, from: usize| {
            offsets.push((opcode, summary_start + from as u64, (s.len() - from) as u64));
        };
        if !self.schemas.is_empty() {
            let from = s.len();
            for (i, schema) in self.schemas.iter().enumerate() {
                put_schema(
                    &mut s,
                    i as u16 + 1,
                    &schema.name,
                    &schema.encoding,
                    &schema.data,
                );
            }
            group(&mut s, op::SCHEMA, from);
        }
        if !self.channels.is_empty() {
            let from = s.len();
            for (i, c) in self.channels.iter().enumerate() {
                put_channel(
                    &mut s,
                    i as u16 + 1,
                    c.schema_id,
                    &c.topic,
                    &c.message_encoding,
                );
            }
            group(&mut s, op::CHANNEL, from);
        }
        {
            let from = s.len();
            let counts = &self.channel_message_counts;
            s.op_len(
                op::STATISTICS,
                8 + 2 + 4 + 4 + 4 + 4 + 8 + 8 + 4 + 10 * counts.len() as u64,
            );
            s.u64(stats.message_count);
            s.u16(self.schemas.len() as u16);
            s.u32(self.channels.len() as u32);
            s.u32(self.attachment_indexes.len() as u32);
            s.u32(self.metadata_indexes.len() as u32);
            s.u32(stats.chunk_count);
            s.u64(message_start_time);
            s.u64(message_end_time);
            put_int_map(&mut s, counts);
            group(&mut s, op::STATISTICS, from);
        }
        if !self.chunk_indexes.is_empty() {
            let from = s.len();
            for c in &self.chunk_indexes {
                s.op_len(
                    op::CHUNK_INDEX,
                    8 + 8
                        + 8
                        + 8
                        + 4
                        + 10 * c.message_index_offsets.len() as u64
                        + 8
                        + string_len(&c.compression)
                        + 8
                        + 8,
                );
                s.u64(c.message_start_time);
                s.u64(c.message_end_time);
                s.u64(c.chunk_start_offset);
                s.u64(c.chunk_length);
                put_int_map(&mut s, &c.message_index_offsets);
                s.u64(c.message_index_length);
                s.string(&c.compression);
                s.u64(c.compressed_size);
                s.u64(c.uncompressed_size);
            }
            group(&mut s, op::CHUNK_INDEX, from);
        }
        if !self.attachment_indexes.is_empty() {
            let from = s.len();
            for a in &self.attachment_indexes {
                s.op_len(
                    op::ATTACHMENT_INDEX,
                    8 * 5 + string_len(&a.name) + string_len(&a.media_type),
                );
                s.u64(a.offset);
                s.u64(a.length);
                s.u64(a.log_time);
                s.u64(a.create_time);
                s.u64(a.data_size);
                s.string(&a.name);
                s.string(&a.media_type);
            }
            group(&mut s, op::ATTACHMENT_INDEX, from);
        }
        if !self.metadata_indexes.is_empty() {
            let from = s.len();
            for m in &self.metadata_indexes {
                s.op_len(op::METADATA_INDEX, 8 + 8 + string_len(&m.name));
                s.u64(m.offset);
                s.u64(m.length);
                s.string(&m.name);
            }
            group(&mut s, op::METADATA_INDEX, from);
        }
        let summary_offset_start = summary_start + s.len() as u64;
        for (opcode, start, length) in offsets {
            s.op_len(op::SUMMARY_OFFSET, 1 + 8 + 8);
            s.u8(opcode);
            s.u64(start);
            s.u64(length);
        }
        // The statistics are always written, so the section is never empty.
        s.op_len(op::FOOTER, 8 + 8 + 4);
        s.u64(summary_start);
        s.u64(summary_offset_start);
        let summary_crc = crc32fast::hash(&s);
        s.u32(summary_crc);
        s.extend_from_slice(MAGIC);
        self.write_out(&s)?;
        let out = self
            .out
            .as_mut()
            .expect("the output is held until into_inner");
        if let Err(e) = out.flush() {
            self.failed = true;
            return Err(e.into());
        }
        self.finished = Some(stats);
        Ok(stats)
    }

    /// The output stream (finished or not: call [`Self::finish`] first).
    pub(crate) fn into_inner(mut self) -> W {
        self.out
            .take()
            .expect("the output is held until into_inner")
    }
}

impl<W: Write + Seek> Drop for ChunkedWriter<W> {
    fn drop(&mut self) {
        // As the mcap crate's writer: a writer dropped unfinished finishes
        // the file (an interrupted run leaves a valid recording).
        if self.out.is_some() && self.finished.is_none() && !self.failed {
            let _ = self.finish();
        }
    }
}

fn bounds_with(bounds: Option<(u64, u64)>, t: u64) -> (u64, u64) {
    match bounds {
        None => (t, t),
        Some((start, end)) => (start.min(t), end.max(t)),
    }
}

/// A chunk record's opcode, length and fields up to its records.
#[allow(clippy::too_many_arguments)]
fn put_chunk_header(
    buf: &mut Vec<u8>,
    compression: &str,
    record_len: u64,
    message_start_time: u64,
    message_end_time: u64,
    uncompressed_size: u64,
    uncompressed_crc: u32,
    compressed_size: u64,
) {
    buf.op_len(op::CHUNK, record_len);
    buf.u64(message_start_time);
    buf.u64(message_end_time);
    buf.u64(uncompressed_size);
    buf.u32(uncompressed_crc);
    buf.string(compression);
    buf.u64(compressed_size);
}

fn put_schema(buf: &mut Vec<u8>, id: u16, name: &str, encoding: &str, data: &[u8]) {
    buf.op_len(
        op::SCHEMA,
        2 + string_len(name) + string_len(encoding) + 4 + data.len() as u64,
    );
    buf.u16(id);
    buf.string(name);
    buf.string(encoding);
    buf.u32(len_u32(data.len()));
    buf.extend_from_slice(data);
}

fn put_channel(buf: &mut Vec<u8>, id: u16, schema_id: u16, topic: &str, encoding: &str) {
    buf.op_len(
        op::CHANNEL,
        2 + 2 + string_len(topic) + string_len(encoding) + 4,
    );
    buf.u16(id);
    buf.u16(schema_id);
    buf.string(topic);
    buf.string(encoding);
    // No channel metadata: an empty map.
    buf.u32(0);
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use super::*;
    use crate::random::SplitMix64;

    /// The calls of a recording: metadata and an attachment first, then
    /// schemas, channels and messages of random sizes on random channels
    /// (some empty, some larger than a chunk), a metadata record between
    /// them (it ends a chunk), and the run's metadata at the end.
    enum Call {
        Metadata(Metadata),
        Attach(Attachment<'static>),
        Schema(String, Vec<u8>),
        Channel(u16, String),
        Message(MessageHeader, Vec<u8>),
    }

    fn calls(seed: u64) -> Vec<Call> {
        let mut rng = SplitMix64::new(seed);
        let meta = |name: &str, n: usize| {
            Call::Metadata(Metadata {
                name: name.to_owned(),
                metadata: (0..n)
                    .map(|i| (format!("key{i}"), format!("value {}", i * 7)))
                    .collect(),
            })
        };
        let mut out = vec![
            meta("scenario", 1),
            meta("software", 3),
            meta("model", 0),
            Call::Attach(Attachment {
                log_time: 0,
                create_time: 0,
                name: "scenario.json".to_owned(),
                media_type: "application/json".to_owned(),
                data: b"{\"a\": 1}".to_vec().into(),
            }),
        ];
        for s in 0..3 {
            let data = (0..rng.below(300)).map(|_| rng.next_u64() as u8).collect();
            out.push(Call::Schema(format!("schema{s}"), data));
        }
        for c in 0..5u16 {
            out.push(Call::Channel(c % 3 + 1, format!("/topic/{c}")));
        }
        let mut sequence = [0u32; 6];
        for k in 0..400u64 {
            if k == 250 {
                out.push(meta("between", 2));
            }
            let channel = rng.below(5) as u16 + 1;
            sequence[usize::from(channel)] += 1;
            let len = match rng.below(20) {
                0 => 0,
                1 => 3000,
                _ => rng.below(200),
            };
            // Bytes that repeat a little, so that zstd finds matches.
            let data = (0..len).map(|i| (i % 17) as u8 ^ (k as u8)).collect();
            out.push(Call::Message(
                MessageHeader {
                    channel_id: channel,
                    sequence: sequence[usize::from(channel)],
                    log_time: 1_000 * k,
                    publish_time: 1_000 * k,
                },
                data,
            ));
        }
        out.push(meta("run", 2));
        out
    }

    fn with_chunked(calls: &[Call], chunk: u64, level: Option<i32>) -> Vec<u8> {
        let mut w = ChunkedWriter::new(Cursor::new(Vec::new()), "", "lib 1", chunk, level).unwrap();
        for call in calls {
            match call {
                Call::Metadata(m) => w.write_metadata(m).unwrap(),
                Call::Attach(a) => w.attach(a).unwrap(),
                Call::Schema(name, data) => {
                    w.add_schema(name, "protobuf", data).unwrap();
                }
                Call::Channel(schema, topic) => {
                    w.add_channel(*schema, topic, "protobuf").unwrap();
                }
                Call::Message(h, data) => w.write_message(h, data).unwrap(),
            }
        }
        w.finish().unwrap();
        w.into_inner().into_inner()
    }

    fn with_mcap_crate(calls: &[Call], chunk: u64, level: Option<i32>) -> Vec<u8> {
        let mut options = super::super::write_options("", "lib 1", chunk, level.unwrap_or(-1));
        if level.is_none() {
            options = options.compression(None);
        }
        let mut w = options.create(Cursor::new(Vec::new())).unwrap();
        for call in calls {
            match call {
                Call::Metadata(m) => w.write_metadata(m).unwrap(),
                Call::Attach(a) => w.attach(a).unwrap(),
                Call::Schema(name, data) => {
                    w.add_schema(name, "protobuf", data).unwrap();
                }
                Call::Channel(schema, topic) => {
                    w.add_channel(*schema, topic, "protobuf", &BTreeMap::new())
                        .unwrap();
                }
                Call::Message(h, data) => w.write_to_known_channel(h, data).unwrap(),
            }
        }
        w.finish().unwrap();
        w.into_inner().into_inner()
    }

    #[test]
    fn uncompressed_the_file_is_the_mcap_crates_byte_for_byte() {
        for (seed, chunk) in [(1, 1), (2, 700), (3, 4096), (4, 1 << 20)] {
            let calls = calls(seed);
            let ours = with_chunked(&calls, chunk, None);
            let theirs = with_mcap_crate(&calls, chunk, None);
            assert_eq!(ours.len(), theirs.len(), "chunk size {chunk}");
            assert!(ours == theirs, "chunk size {chunk}: the files differ");
        }
    }

    /// Every message as a reader sees it: topic, schema, sequence, times, bytes.
    fn messages(bytes: &[u8]) -> Vec<(String, String, u32, u64, u64, Vec<u8>)> {
        mcap::MessageStream::new(bytes)
            .unwrap()
            .map(|m| {
                let m = m.unwrap();
                let schema = m.channel.schema.as_ref().unwrap();
                (
                    m.channel.topic.clone(),
                    schema.name.clone(),
                    m.sequence,
                    m.log_time,
                    m.publish_time,
                    m.data.to_vec(),
                )
            })
            .collect()
    }

    #[test]
    fn zstd_chunks_hold_what_the_mcap_crates_hold() {
        for (seed, chunk) in [(5, 1), (6, 2000), (7, 1 << 20)] {
            let calls = calls(seed);
            let ours = with_chunked(&calls, chunk, Some(-1));
            let theirs = with_mcap_crate(&calls, chunk, Some(-1));
            let m = messages(&ours);
            assert_eq!(m.len(), 400);
            assert_eq!(m, messages(&theirs), "chunk size {chunk}");
            // The same summary, but for where the compressed chunks end.
            let ours = mcap::Summary::read(&ours).unwrap().unwrap();
            let theirs = mcap::Summary::read(&theirs).unwrap().unwrap();
            assert_eq!(ours.stats, theirs.stats);
            assert_eq!(ours.chunk_indexes.len(), theirs.chunk_indexes.len());
            for (a, b) in ours.chunk_indexes.iter().zip(&theirs.chunk_indexes) {
                assert_eq!(
                    (
                        a.message_start_time,
                        a.message_end_time,
                        a.uncompressed_size
                    ),
                    (
                        b.message_start_time,
                        b.message_end_time,
                        b.uncompressed_size
                    )
                );
                assert_eq!(a.compression, "zstd");
                assert!(a.compressed_size > 0);
            }
            assert_eq!(ours.metadata_indexes.len(), 5);
            assert_eq!(ours.attachment_indexes.len(), 1);
        }
    }

    #[test]
    fn the_same_calls_give_the_same_bytes() {
        let calls = calls(8);
        assert_eq!(
            with_chunked(&calls, 3000, Some(-1)),
            with_chunked(&calls, 3000, Some(-1))
        );
    }

    #[test]
    fn a_writer_dropped_unfinished_leaves_a_whole_file() {
        let mut out = Vec::new();
        {
            let mut w =
                ChunkedWriter::new(Cursor::new(&mut out), "", "lib", 1 << 20, Some(-1)).unwrap();
            let s = w.add_schema("s", "protobuf", b"x").unwrap();
            let c = w.add_channel(s, "/a", "protobuf").unwrap();
            let header = MessageHeader {
                channel_id: c,
                sequence: 1,
                log_time: 5,
                publish_time: 5,
            };
            w.write_message(&header, b"hello").unwrap();
        }
        let m = messages(&out);
        assert_eq!(m.len(), 1);
        assert_eq!(m[0].5, b"hello");
        let summary = mcap::Summary::read(&out).unwrap().unwrap();
        assert_eq!(summary.stats.unwrap().message_count, 1);
    }

    #[test]
    fn an_unknown_channel_is_refused() {
        let mut w = ChunkedWriter::new(Cursor::new(Vec::new()), "", "lib", 100, None).unwrap();
        let header = MessageHeader {
            channel_id: 1,
            sequence: 1,
            log_time: 0,
            publish_time: 0,
        };
        assert!(matches!(
            w.write_message(&header, b""),
            Err(McapError::UnknownChannel(1, 1))
        ));
    }
}
