//! A recording written to a file under a temporary name (docs/errors.md): the
//! requested name appears only once the recording is complete; a run that
//! stops early keeps its valid partial recording under a name that says so.

use std::fs::{self, File};
use std::io::BufWriter;
use std::ops::{Deref, DerefMut};
use std::path::{Path, PathBuf};

use super::{McapRecorder, RecordError, RecorderBuilder, RecordingSummary};
use crate::output::temporary_path;

/// An [`McapRecorder`] on a file written as `.NAME.tmp-PID` beside the target.
/// It dereferences to the recorder for registering topics and writing.
///
/// Dropped without [`Self::finish`] (an early `?` return, a panic), it
/// finishes the recording as stopped early and keeps it as
/// [`Self::partial_path`], errors ignored.
pub struct RecordingFile {
    // `None` only once finished.
    recorder: Option<McapRecorder<BufWriter<File>>>,
    temporary: PathBuf,
    path: PathBuf,
}

fn file_error(path: &Path, source: std::io::Error) -> RecordError {
    RecordError::File {
        path: path.display().to_string(),
        source,
    }
}

impl RecordingFile {
    /// Starts a recording that will be named `path` once finished, written
    /// on a thread of its own unless `builder` says otherwise
    /// ([`RecorderBuilder::writer_thread`]).
    pub fn create(path: impl AsRef<Path>, builder: RecorderBuilder) -> Result<Self, RecordError> {
        let path = path.as_ref().to_path_buf();
        crate::output::check_target(&path).map_err(|e| file_error(&path, e))?;
        let temporary = temporary_path(&path);
        // Never truncated: a file under this name is a killed run's
        // leftover whose process id this one reuses, for `trackdyn recover`.
        let file = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)
            .map_err(|e| file_error(&temporary, e))?;
        let out = BufWriter::with_capacity(1 << 20, file);
        let recorder = if builder.uses_writer_thread() {
            builder.create_threaded(out)?
        } else {
            builder.create(out)?
        };
        Ok(Self {
            recorder: Some(recorder),
            temporary,
            path,
        })
    }

    /// The name a partial recording of `path` is kept under:
    /// `run.mcap` → `run.partial.mcap`.
    pub fn partial_path(path: &Path) -> PathBuf {
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "recording".to_owned());
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_else(|| "mcap".to_owned());
        path.with_file_name(format!("{stem}.partial.{ext}"))
    }

    /// Finishes the recording and renames it to the requested name.
    pub fn finish(mut self) -> Result<(PathBuf, RecordingSummary), RecordError> {
        let recorder = self.recorder.take().expect("not yet finished");
        let (out, summary) = recorder.finish().inspect_err(|_| {
            let _ = fs::remove_file(&self.temporary);
        })?;
        close_and_rename(out, &self.temporary, &self.path)?;
        Ok((self.path.clone(), summary))
    }

    /// Finishes the recording, every byte of it written to the temporary
    /// file, without making it durable and renaming it:
    /// [`WrittenRecording::persist`] does those (on another thread, if the
    /// caller has work to do meanwhile: the `fsync` waits for the disk,
    /// 13-23 ms a recording on the 2-core machine's virtual disk).
    pub fn finish_written(mut self) -> Result<(WrittenRecording, RecordingSummary), RecordError> {
        let recorder = self.recorder.take().expect("not yet finished");
        let written = recorder.finish().and_then(|(out, summary)| {
            let file = out
                .into_inner()
                .map_err(|e| file_error(&self.path, e.into_error()))?;
            Ok((file, summary))
        });
        let (file, summary) = written.inspect_err(|_| {
            let _ = fs::remove_file(&self.temporary);
        })?;
        Ok((
            WrittenRecording {
                file,
                temporary: self.temporary.clone(),
                path: self.path.clone(),
            },
            summary,
        ))
    }

    /// Finishes a run that stopped early (see [`McapRecorder::finish_early`])
    /// and keeps it as [`Self::partial_path`]; the requested name is not created.
    pub fn finish_early(
        mut self,
        reason: &str,
    ) -> Result<(PathBuf, RecordingSummary), RecordError> {
        let recorder = self.recorder.take().expect("not yet finished");
        let (out, summary) = recorder.finish_early(reason).inspect_err(|_| {
            let _ = fs::remove_file(&self.temporary);
        })?;
        let target = Self::partial_path(&self.path);
        close_and_rename(out, &self.temporary, &target)?;
        Ok((target, summary))
    }
}

impl Drop for RecordingFile {
    fn drop(&mut self) {
        if let Some(recorder) = self.recorder.take() {
            let reason = if std::thread::panicking() {
                "the program panicked before the run ended"
            } else {
                "the recording was dropped before the run ended"
            };
            match recorder.finish_early(reason) {
                Ok((out, _)) => {
                    let _ = close_and_rename(out, &self.temporary, &Self::partial_path(&self.path));
                }
                Err(_) => {
                    let _ = fs::remove_file(&self.temporary);
                }
            }
        }
    }
}

/// A finished recording whole under its temporary name
/// ([`RecordingFile::finish_written`]); dropped without
/// [`Self::persist`], it stays there (`trackdyn recover` names it).
pub struct WrittenRecording {
    file: File,
    temporary: PathBuf,
    path: PathBuf,
}

impl WrittenRecording {
    /// Makes the recording durable (`fsync`) and gives it its name, as
    /// [`RecordingFile::finish`] does.
    pub fn persist(self) -> Result<PathBuf, RecordError> {
        let result = self
            .file
            .sync_all()
            .and_then(|()| crate::output::persist(&self.temporary, &self.path));
        if let Err(e) = result {
            let _ = fs::remove_file(&self.temporary);
            return Err(file_error(&self.path, e));
        }
        Ok(self.path)
    }
}

fn close_and_rename(
    out: BufWriter<File>,
    temporary: &Path,
    target: &Path,
) -> Result<(), RecordError> {
    let result = (|| {
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        crate::output::persist(temporary, target)
    })();
    if let Err(e) = result {
        let _ = fs::remove_file(temporary);
        return Err(file_error(target, e));
    }
    Ok(())
}

impl Deref for RecordingFile {
    type Target = McapRecorder<BufWriter<File>>;
    fn deref(&self) -> &Self::Target {
        self.recorder.as_ref().expect("not yet finished")
    }
}

impl DerefMut for RecordingFile {
    fn deref_mut(&mut self) -> &mut Self::Target {
        self.recorder.as_mut().expect("not yet finished")
    }
}
