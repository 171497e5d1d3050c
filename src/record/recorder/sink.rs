//! Where the recorder's records go: the MCAP writer inline, or a writer
//! thread fed with batches of encoded messages.

use std::io::{Seek, Write};

use mcap::records::{MessageHeader, Metadata};
use mcap::McapError;

use super::{ChunkedWriter as Writer, RecordError};

/// Bytes of encoded messages gathered before they go to the writer thread:
/// a few hand-overs per coupled-run sample (some 150 kB), a few hundred a
/// second, and little memory in flight (peak memory is a target of its own).
const BATCH_BYTES: usize = 64 * 1024;

/// Batches in flight between the simulation and the writer thread; the
/// simulation waits when the writer falls this far behind. The writer
/// compresses a whole chunk (4 MB) in one call, some 8–10 ms on a 2-core
/// AMD EPYC, while a coupled turnout run makes 0.5 MB of messages: 24
/// batches (1.5 MB, at most 3 MB of buffers) keep the simulation from
/// waiting at each chunk's end.
const BATCHES_IN_FLIGHT: usize = 24;

/// What the writer thread is asked to do, in order.
enum Command {
    /// Messages, each `channel id (u16), sequence (u32), log time (u64),
    /// length (u32)` little-endian and then its bytes.
    Messages(Vec<u8>),
    Metadata(Metadata),
    Schema {
        name: String,
        encoding: String,
        data: Vec<u8>,
        reply: std::sync::mpsc::Sender<Result<u16, McapError>>,
    },
    Channel {
        schema_id: u16,
        topic: String,
        encoding: String,
        reply: std::sync::mpsc::Sender<Result<u16, McapError>>,
    },
}

/// What the writer thread hands back: the writer and its first error.
type WriterOutcome<W> = (Writer<W>, Result<(), McapError>);

/// The MCAP writer on a thread of its own (see [`RecorderBuilder::create_threaded`]).
pub(super) struct WriterThread<W: Write + Seek> {
    commands: Option<std::sync::mpsc::SyncSender<Command>>,
    thread: Option<std::thread::JoinHandle<WriterOutcome<W>>>,
    batch: Vec<u8>,
    /// Batches emptied by the thread, to be filled again.
    spare: std::sync::mpsc::Receiver<Vec<u8>>,
}

const MESSAGE_HEADER_BYTES: usize = 2 + 4 + 8 + 4;

impl<W: Write + Seek + Send + 'static> WriterThread<W> {
    pub(super) fn spawn(mut writer: Writer<W>) -> Self {
        let (commands, inbox) = std::sync::mpsc::sync_channel::<Command>(BATCHES_IN_FLIGHT);
        let (give_back, spare) = std::sync::mpsc::channel::<Vec<u8>>();
        let thread = std::thread::spawn(move || {
            // The first error ends the thread: the caller's next hand-over
            // fails, and it takes the error from the thread's result, so that
            // a run stops at a failed write as it does writing inline.
            let mut outcome = Ok(());
            for command in inbox {
                match command {
                    Command::Messages(batch) => {
                        outcome = write_batch(&mut writer, &batch);
                        let _ = give_back.send(batch);
                    }
                    Command::Metadata(m) => outcome = writer.write_metadata(&m),
                    Command::Schema {
                        name,
                        encoding,
                        data,
                        reply,
                    } => {
                        let _ = reply.send(writer.add_schema(&name, &encoding, &data));
                    }
                    Command::Channel {
                        schema_id,
                        topic,
                        encoding,
                        reply,
                    } => {
                        let id = writer.add_channel(schema_id, &topic, &encoding);
                        let _ = reply.send(id);
                    }
                }
                if outcome.is_err() {
                    break;
                }
            }
            (writer, outcome)
        });
        Self {
            commands: Some(commands),
            thread: Some(thread),
            batch: Vec::with_capacity(BATCH_BYTES + 64 * 1024),
            spare,
        }
    }
}

impl<W: Write + Seek> WriterThread<W> {
    /// Sends `command`; `false` if the thread has stopped (it returns its
    /// error at [`Self::join`]).
    fn send(&mut self, command: Command) -> bool {
        self.commands
            .as_ref()
            .is_some_and(|c| c.send(command).is_ok())
    }

    fn flush_batch(&mut self) -> bool {
        if self.batch.is_empty() {
            return true;
        }
        let next = self
            .spare
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(BATCH_BYTES + 64 * 1024));
        let full = std::mem::replace(&mut self.batch, next);
        self.batch.clear();
        self.send(Command::Messages(full))
    }

    fn message(&mut self, header: &MessageHeader, data: &[u8]) -> Result<(), RecordError> {
        let len = u32::try_from(data.len()).expect("a message under 4 GiB");
        self.batch
            .extend_from_slice(&header.channel_id.to_le_bytes());
        self.batch.extend_from_slice(&header.sequence.to_le_bytes());
        self.batch.extend_from_slice(&header.log_time.to_le_bytes());
        self.batch.extend_from_slice(&len.to_le_bytes());
        self.batch.extend_from_slice(data);
        if self.batch.len() >= BATCH_BYTES && !self.flush_batch() {
            return Err(self.stopped());
        }
        Ok(())
    }

    /// As [`Self::message`], the message encoded by `encode` straight
    /// into the batch; `written` sees its bytes.
    fn message_with(
        &mut self,
        header: &MessageHeader,
        encode: &mut dyn FnMut(&mut Vec<u8>),
        written: &mut dyn FnMut(&[u8]),
    ) -> Result<(), RecordError> {
        self.batch
            .extend_from_slice(&header.channel_id.to_le_bytes());
        self.batch.extend_from_slice(&header.sequence.to_le_bytes());
        self.batch.extend_from_slice(&header.log_time.to_le_bytes());
        let len_at = self.batch.len();
        self.batch.extend_from_slice(&[0; 4]);
        encode(&mut self.batch);
        let data = &self.batch[len_at + 4..];
        let len = u32::try_from(data.len()).expect("a message under 4 GiB");
        written(data);
        self.batch[len_at..len_at + 4].copy_from_slice(&len.to_le_bytes());
        if self.batch.len() >= BATCH_BYTES && !self.flush_batch() {
            return Err(self.stopped());
        }
        Ok(())
    }

    fn register(
        &mut self,
        command: impl FnOnce(std::sync::mpsc::Sender<Result<u16, McapError>>) -> Command,
    ) -> Result<u16, RecordError> {
        let (reply, answer) = std::sync::mpsc::channel();
        if !self.flush_batch() || !self.send(command(reply)) {
            return Err(self.stopped());
        }
        match answer.recv() {
            Ok(id) => Ok(id?),
            Err(_) => Err(self.stopped()),
        }
    }

    /// The thread's own error once it has stopped.
    fn stopped(&mut self) -> RecordError {
        match self.join() {
            Ok(_) => RecordError::Mcap(McapError::Io(std::io::Error::other(
                "the recording's writer thread stopped",
            ))),
            Err(e) => e,
        }
    }

    /// Sends what is left, stops the thread and takes the writer back.
    fn join(&mut self) -> Result<Writer<W>, RecordError> {
        self.flush_batch();
        self.commands = None;
        let thread = self.thread.take().ok_or_else(|| {
            RecordError::Mcap(McapError::Io(std::io::Error::other(
                "the recording's writer thread is gone",
            )))
        })?;
        match thread.join() {
            Ok((writer, Ok(()))) => Ok(writer),
            Ok((_, Err(e))) => Err(e.into()),
            Err(_) => Err(RecordError::Mcap(McapError::Io(std::io::Error::other(
                "the recording's writer thread panicked",
            )))),
        }
    }
}

fn write_batch<W: Write + Seek>(writer: &mut Writer<W>, batch: &[u8]) -> Result<(), McapError> {
    let mut rest = batch;
    while !rest.is_empty() {
        let (head, tail) = rest.split_at(MESSAGE_HEADER_BYTES);
        let log_time = u64::from_le_bytes(head[6..14].try_into().expect("8 bytes"));
        let header = MessageHeader {
            channel_id: u16::from_le_bytes(head[0..2].try_into().expect("2 bytes")),
            sequence: u32::from_le_bytes(head[2..6].try_into().expect("4 bytes")),
            log_time,
            // The recorder logs each message at its publish time.
            publish_time: log_time,
        };
        let len = u32::from_le_bytes(head[14..18].try_into().expect("4 bytes")) as usize;
        let (data, tail) = tail.split_at(len);
        writer.write_message(&header, data)?;
        rest = tail;
    }
    Ok(())
}

/// Where the recorder's records go: the MCAP writer itself, or its thread.
pub(super) enum Sink<W: Write + Seek> {
    Inline(Box<Writer<W>>),
    Thread(WriterThread<W>),
    /// Only while switching, and after [`McapRecorder::finish`].
    Finished,
}

impl<W: Write + Seek> Sink<W> {
    pub(super) fn add_schema(
        &mut self,
        name: &str,
        encoding: &str,
        data: &[u8],
    ) -> Result<u16, RecordError> {
        match self {
            Sink::Inline(w) => Ok(w.add_schema(name, encoding, data)?),
            Sink::Thread(t) => t.register(|reply| Command::Schema {
                name: name.to_owned(),
                encoding: encoding.to_owned(),
                data: data.to_vec(),
                reply,
            }),
            Sink::Finished => unreachable!("the recorder is finished"),
        }
    }

    pub(super) fn add_channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        encoding: &str,
    ) -> Result<u16, RecordError> {
        match self {
            Sink::Inline(w) => Ok(w.add_channel(schema_id, topic, encoding)?),
            Sink::Thread(t) => t.register(|reply| Command::Channel {
                schema_id,
                topic: topic.to_owned(),
                encoding: encoding.to_owned(),
                reply,
            }),
            Sink::Finished => unreachable!("the recorder is finished"),
        }
    }

    pub(super) fn message(
        &mut self,
        header: &MessageHeader,
        data: &[u8],
    ) -> Result<(), RecordError> {
        match self {
            Sink::Inline(w) => Ok(w.write_message(header, data)?),
            Sink::Thread(t) => t.message(header, data),
            Sink::Finished => unreachable!("the recorder is finished"),
        }
    }

    /// Writes a message whose bytes `encode` appends to the buffer it is
    /// given; `written` sees them.
    pub(super) fn message_with(
        &mut self,
        header: &MessageHeader,
        encode: &mut dyn FnMut(&mut Vec<u8>),
        written: &mut dyn FnMut(&[u8]),
    ) -> Result<(), RecordError> {
        match self {
            Sink::Inline(w) => Ok(w.write_message_with(header, encode, written)?),
            Sink::Thread(t) => t.message_with(header, encode, written),
            Sink::Finished => unreachable!("the recorder is finished"),
        }
    }

    pub(super) fn metadata(&mut self, m: Metadata) -> Result<(), RecordError> {
        match self {
            Sink::Inline(w) => Ok(w.write_metadata(&m)?),
            Sink::Thread(t) => {
                if t.flush_batch() && t.send(Command::Metadata(m)) {
                    Ok(())
                } else {
                    Err(t.stopped())
                }
            }
            Sink::Finished => unreachable!("the recorder is finished"),
        }
    }

    /// The writer back on this thread, everything sent written.
    pub(super) fn into_writer(self) -> Result<Writer<W>, RecordError> {
        match self {
            Sink::Inline(w) => Ok(*w),
            Sink::Thread(mut t) => t.join(),
            Sink::Finished => unreachable!("the recorder is finished"),
        }
    }
}

impl<W: Write + Seek> Drop for WriterThread<W> {
    fn drop(&mut self) {
        // Let the thread write what it has and end; its writer, dropped
        // there, finishes the file as the MCAP writer does on drop.
        let _ = self.join();
    }
}
