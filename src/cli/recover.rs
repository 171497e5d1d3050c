//! `trackdyn recover FILE [-o OUT]`: a valid recording from what a killed
//! run wrote (its hidden `.OUT.mcap.tmp-PID`) or from a recording cut short.

use std::path::{Path, PathBuf};

use trackdyn::record::recover::{recover_file, RecoverFileError};
use trackdyn::InputError;

/// Arguments of `trackdyn recover`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The unfinished or damaged recording, e.g. the `.OUT.mcap.tmp-PID` a killed run left.
    pub recording: PathBuf,
    /// The recovered recording [default: `OUT.recovered.mcap` beside the input].
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
}

/// `run.mcap.recovered.mcap` would be clumsy: the recovered name of
/// `.run.mcap.tmp-PID` and of `run.mcap` is `run.recovered.mcap`.
pub fn default_output(recording: &Path) -> PathBuf {
    let named = trackdyn::output::temporary_target(recording)
        .map_or_else(|| recording.to_path_buf(), |(target, _)| target);
    let stem = named
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "recording".to_owned());
    named.with_file_name(format!("{stem}.recovered.mcap"))
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let input = &args.recording;
    if !input.is_file() {
        let what = if input.exists() {
            "is not a file"
        } else {
            "does not exist"
        };
        return Err(InputError::new(format!("{}: {what}", input.display())).into());
    }
    let output = args.output.unwrap_or_else(|| default_output(input));
    if output == *input {
        return Err(InputError::new(format!(
            "{}: the recovered recording cannot replace its input (give -o)",
            output.display()
        ))
        .into());
    }
    super::common::check_outputs([output.as_path()])?;
    let recovery = recover_file(input, &output).map_err(|e| match e {
        RecoverFileError::Write(m) => anyhow::anyhow!("{}: {m}", output.display()),
        other => InputError::new(format!("{}: {other}", input.display())).into(),
    })?;
    let span = recovery
        .time_range_ns
        .map(|(a, b)| format!(", t = {:.6} .. {:.6} s", a as f64 * 1e-9, b as f64 * 1e-9))
        .unwrap_or_default();
    let stopped = recovery
        .damage
        .map(|d| format!("; read up to the first damaged chunk ({d})"))
        .unwrap_or_default();
    println!(
        "recovered {} messages ({} chunks{span}) of {} into {}, run.status = {}{stopped}",
        recovery.message_count,
        recovery.chunks_read,
        input.display(),
        output.display(),
        recovery.run_status,
    );
    Ok(())
}
