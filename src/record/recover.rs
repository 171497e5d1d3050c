//! Recovering the recording of a run that ended without closing it — killed
//! by SIGKILL or the out-of-memory killer, or cut by a power loss — as
//! `mcap recover` does: the whole chunks up to the first damaged one are
//! written again, with the summary, indexes and statistics the file lacks,
//! and a `run` record saying `status` = `killed` (docs/errors.md).

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::{self, BufWriter, Read, Seek, Write};
use std::path::Path;

use mcap::records::{Metadata, Record};
use mcap::{Attachment, McapError, WriteOptions, Writer, MAGIC};

use super::read::{walk, Defined, ReadError};
use super::{DEFAULT_CHUNK_SIZE_BYTES, DEFAULT_ZSTD_LEVEL};

/// What [`recover`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Recovery {
    /// Messages written (all those of the chunks read whole).
    pub message_count: u64,
    /// Chunks of the damaged file read whole.
    pub chunks_read: u64,
    /// Log times of the first and last message [ns].
    pub time_range_ns: Option<(u64, u64)>,
    /// `run.status` in the recovered file: `killed`, unless the file had a
    /// `run` record already (a finished recording whose summary was lost),
    /// which is kept.
    pub run_status: String,
    /// Why reading stopped before the data end record (for a killed run:
    /// the chunk it was writing, cut short).
    pub damage: Option<String>,
}

/// Why a recording could not be recovered.
#[derive(Debug, thiserror::Error)]
pub enum RecoverError {
    /// The input is not an MCAP file, holds nothing readable, or could not
    /// be read.
    #[error(transparent)]
    Input(#[from] ReadError),
    /// Writing the recovered recording failed.
    #[error("writing the recovered recording: {0}")]
    Output(#[from] McapError),
}

/// The writer's settings of a recording (those of
/// [`super::McapRecorder`]), with the damaged file's header fields.
fn write_options(profile: &str, library: &str) -> WriteOptions {
    super::recorder::write_options(
        profile,
        library,
        DEFAULT_CHUNK_SIZE_BYTES,
        DEFAULT_ZSTD_LEVEL,
    )
}

/// The writer, created on the first record (the header, in a sound file).
struct Output<W: Write + Seek> {
    out: Option<W>,
    writer: Option<Writer<W>>,
}

impl<W: Write + Seek> Output<W> {
    fn writer(&mut self, profile: &str, library: &str) -> Result<&mut Writer<W>, McapError> {
        if self.writer.is_none() {
            let out = self.out.take().expect("the output is taken once");
            self.writer = Some(write_options(profile, library).create(out)?);
        }
        Ok(self.writer.as_mut().expect("just created"))
    }
}

/// Writes to `out` a valid recording of what `input` (a recording of
/// `file_size_bytes` bytes, named `source` in the `run` record) holds up to
/// its first damaged chunk: schemas, channels (their ids kept), messages
/// (sequence numbers and times kept), metadata and attachments in file
/// order, then a `run` record with `status` = `killed`, `end_time_ns` (the
/// last message's log time) and the `reason`, unless the file had its own.
/// The same input gives the same bytes.
pub fn recover<R: Read, W: Write + Seek>(
    mut input: R,
    file_size_bytes: u64,
    source: &str,
    out: W,
) -> Result<(W, Recovery), RecoverError> {
    let mut magic = [0u8; MAGIC.len()];
    let mut have = 0;
    while have < magic.len() {
        match input.read(&mut magic[have..]) {
            Ok(0) => break,
            Ok(n) => have += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(ReadError::Io(e).into()),
        }
    }
    if magic != MAGIC {
        return Err(
            ReadError::NotMcap("does not start with the MCAP magic bytes".to_owned()).into(),
        );
    }
    let mut output = Output {
        out: Some(out),
        writer: None,
    };
    let mut failure: Option<McapError> = None;
    let mut library = String::new();
    let mut profile = String::new();
    let mut metadata_count = 0usize;
    let mut run_status = None;
    let mut messages = 0u64;
    let mut range: Option<(u64, u64)> = None;
    let end = walk(
        MAGIC.chain(input),
        file_size_bytes,
        |defined: &Defined, record: Record<'_>| {
            if failure.is_some() {
                return;
            }
            if let Record::Header(h) = &record {
                profile.clone_from(&h.profile);
                library.clone_from(&h.library);
            }
            let result = output.writer(&profile, &library).and_then(|w| {
                match record {
                    Record::Schema { header, data } => {
                        w.add_schema_with_id(header.id, &header.name, &header.encoding, &data)?;
                    }
                    Record::Channel(c) => {
                        // `walk` admits a channel only after its schema.
                        if c.schema_id != 0 {
                            if let Some((name, encoding, data)) = defined.schema(c.schema_id) {
                                w.add_schema_with_id(c.schema_id, name, encoding, data)?;
                            }
                        }
                        w.add_channel_with_id(
                            c.id,
                            c.schema_id,
                            &c.topic,
                            &c.message_encoding,
                            &c.metadata,
                        )?;
                    }
                    Record::Message { header, data } => {
                        w.write_to_known_channel(&header, &data)?;
                        messages += 1;
                        let t = header.log_time;
                        range = Some(range.map_or((t, t), |(a, b)| (a.min(t), b.max(t))));
                    }
                    Record::Metadata(m) => {
                        metadata_count += 1;
                        if m.name == "run" {
                            run_status =
                                Some(m.metadata.get("status").cloned().unwrap_or_default());
                        }
                        w.write_metadata(&m)?;
                    }
                    Record::Attachment { header, data, .. } => {
                        w.attach(&Attachment {
                            log_time: header.log_time,
                            create_time: header.create_time,
                            name: header.name,
                            media_type: header.media_type,
                            data,
                        })?;
                    }
                    // The indexes are written anew; the header is the writer's.
                    _ => {}
                }
                Ok(())
            });
            if let Err(e) = result {
                failure = Some(e);
            }
        },
    )
    .map_err(ReadError::Io)?;
    if let Some(e) = failure {
        return Err(e.into());
    }
    if end.defined.channels.is_empty() && metadata_count == 0 {
        let reason = end
            .damage
            .unwrap_or_else(|| "no channel and no metadata".to_owned());
        return Err(ReadError::Unreadable(reason).into());
    }
    let mut writer = output
        .writer
        .take()
        .expect("a channel or metadata record was written");
    let run_status = match run_status {
        Some(status) => status,
        None => {
            let mut run = BTreeMap::new();
            run.insert("status".to_owned(), "killed".to_owned());
            run.insert(
                "end_time_ns".to_owned(),
                range.map_or(0, |(_, b)| b).to_string(),
            );
            run.insert(
                "reason".to_owned(),
                format!(
                    "the run ended without closing its recording (killed, out of memory or power \
                     loss); trackdyn recover read {} whole chunks of {source}{}",
                    end.chunks,
                    end.damage
                        .as_deref()
                        .map(|d| format!(", up to the first damaged one ({d})"))
                        .unwrap_or_default()
                ),
            );
            run.insert("recovered_from".to_owned(), source.to_owned());
            writer.write_metadata(&Metadata {
                name: "run".to_owned(),
                metadata: run,
            })?;
            "killed".to_owned()
        }
    };
    writer.finish()?;
    Ok((
        writer.into_inner(),
        Recovery {
            message_count: messages,
            chunks_read: end.chunks,
            time_range_ns: range,
            run_status,
            damage: end.damage,
        },
    ))
}

/// [`recover`] from the file `input` into the file `output`, written under a
/// temporary name and given its name only once complete (refused if the
/// name exists unless overwriting is allowed, see [`crate::output`]). On an
/// error nothing is left under either name.
pub fn recover_file(input: &Path, output: &Path) -> Result<Recovery, RecoverFileError> {
    let source = File::open(input).map_err(|e| RecoverFileError::Open(e.to_string()))?;
    let size = source
        .metadata()
        .map_err(|e| RecoverFileError::Open(e.to_string()))?
        .len();
    let name = input
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = crate::output::temporary_path(output);
    let target = File::create(&temporary).map_err(|e| RecoverFileError::Write(e.to_string()))?;
    let result = recover(
        io::BufReader::with_capacity(1 << 20, source),
        size,
        &name,
        BufWriter::with_capacity(1 << 20, target),
    )
    .map_err(|e| match e {
        RecoverError::Input(e) => RecoverFileError::Input(e),
        RecoverError::Output(e) => RecoverFileError::Write(e.to_string()),
    })
    .and_then(|(out, recovery)| {
        let file = out
            .into_inner()
            .map_err(|e| RecoverFileError::Write(e.into_error().to_string()))?;
        file.sync_all()
            .and_then(|()| crate::output::persist(&temporary, output))
            .map_err(|e| RecoverFileError::Write(e.to_string()))?;
        Ok(recovery)
    });
    if result.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    result
}

/// Why [`recover_file`] failed.
#[derive(Debug, thiserror::Error)]
pub enum RecoverFileError {
    /// The input file could not be opened.
    #[error("cannot open: {0}")]
    Open(String),
    /// The input is not a recording, or nothing of it is readable.
    #[error(transparent)]
    Input(ReadError),
    /// The output could not be written.
    #[error("{0}")]
    Write(String),
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use super::*;
    use crate::record::read;
    use crate::record::schemas::BodyState;
    use crate::record::{sim_time_ns, timestamp, McapRecorder};

    /// A recording of 2000 samples on two topics in small chunks, and the
    /// bytes a killed run would have left of it: everything before the
    /// summary (the recorder's finish writes the last chunk, the `run`
    /// record and the summary).
    fn recording() -> Vec<u8> {
        let mut rec = McapRecorder::builder()
            .chunk_size_bytes(16 * 1024)
            .scenario_json(r#"{"name":"demo"}"#)
            .scenario_file("demo.json", b"{}".to_vec())
            .model_entry("dofs", "56")
            .create(Cursor::new(Vec::new()))
            .unwrap();
        let a = rec.add_topic::<BodyState>("/vehicle/carbody").unwrap();
        let b = rec.add_topic::<BodyState>("/vehicle/bogie_1").unwrap();
        for step in 0..2000u32 {
            let t_ns = sim_time_ns(f64::from(step) * 1e-3).unwrap();
            for (topic, s_m) in [(&a, 0.1), (&b, 0.2)] {
                let msg = BodyState {
                    timestamp: Some(timestamp(t_ns)),
                    s_m: s_m * f64::from(step),
                    z_m: (f64::from(step) * 0.37).sin(),
                    ..Default::default()
                };
                rec.write(topic, t_ns, &msg).unwrap();
            }
        }
        rec.finish().unwrap().0.into_inner()
    }

    fn messages(bytes: &[u8]) -> Vec<(u16, u32, u64, Vec<u8>)> {
        mcap::MessageStream::new(bytes)
            .unwrap()
            .map(|m| {
                let m = m.unwrap();
                (m.channel.id, m.sequence, m.log_time, m.data.into_owned())
            })
            .collect()
    }

    fn run_record(info: &read::RecordingInfo) -> BTreeMap<String, String> {
        info.metadata
            .iter()
            .find(|(name, _)| name == "run")
            .map(|(_, entries)| entries.clone())
            .unwrap_or_default()
    }

    /// Cut anywhere after the first chunk, the file recovers into a valid
    /// recording of the whole chunks before the cut: the same messages as
    /// the original's first ones, summary, statistics and `run` = killed.
    #[test]
    fn a_cut_recording_recovers_its_whole_chunks() {
        let full = recording();
        let original = messages(&full);
        let summary_start =
            usize::try_from(mcap::read::footer(&full).unwrap().summary_start).unwrap();
        let mut previous = 0;
        for cut in (2_000..summary_start).step_by(summary_start / 97) {
            let part = &full[..cut];
            let scanned = read::inspect(Cursor::new(part)).unwrap();
            let (bytes, recovery) =
                recover(part, cut as u64, "cut.mcap", Cursor::new(Vec::new())).unwrap();
            let bytes = bytes.into_inner();
            let info = read::inspect(Cursor::new(&bytes)).unwrap();
            assert!(info.from_summary && info.damage.is_none(), "cut at {cut}");
            assert_eq!(
                recovery.message_count, scanned.message_count,
                "cut at {cut}"
            );
            assert_eq!(recovery.chunks_read, scanned.chunk_count, "cut at {cut}");
            assert_eq!(info.message_count, recovery.message_count);
            assert_eq!(recovery.run_status, "killed");
            let run = run_record(&info);
            assert_eq!(run["status"], "killed");
            assert_eq!(
                run["end_time_ns"],
                recovery.time_range_ns.map_or(0, |r| r.1).to_string()
            );
            assert!(run["reason"].contains("cut.mcap"), "{:?}", run["reason"]);
            // The metadata and attachment written before the first message
            // come along.
            let names: Vec<_> = info.metadata.iter().map(|(n, _)| n.as_str()).collect();
            assert_eq!(names, ["scenario", "software", "model", "run"]);
            assert_eq!(info.attachments.len(), 1);
            let got = messages(&bytes);
            assert_eq!(got[..], original[..got.len()], "cut at {cut}");
            assert!(got.len() >= previous);
            previous = got.len();
        }
        // The last cut lies in the final chunk, so some messages are lost.
        assert!(previous > 0 && previous < original.len(), "{previous}");
    }

    /// A finished recording keeps its own `run` record and every message.
    #[test]
    fn a_finished_recording_recovers_whole() {
        let full = recording();
        let (bytes, recovery) = recover(
            full.as_slice(),
            full.len() as u64,
            "x.mcap",
            Cursor::new(Vec::new()),
        )
        .unwrap();
        assert_eq!(recovery.run_status, "complete");
        assert!(recovery.damage.is_none());
        assert_eq!(messages(&bytes.into_inner()), messages(&full));
    }

    #[test]
    fn what_is_not_a_recording_is_refused() {
        let out = || Cursor::new(Vec::new());
        assert!(matches!(
            recover(&b"{\"json\": 1}"[..], 11, "x", out()),
            Err(RecoverError::Input(ReadError::NotMcap(_)))
        ));
        let full = recording();
        assert!(matches!(
            recover(&full[..20], 20, "x", out()),
            Err(RecoverError::Input(ReadError::Unreadable(_)))
        ));
    }
}
