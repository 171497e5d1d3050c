//! The `trackdyn` command line. `main` is the one place that turns an outcome
//! into an exit code: 0 success, 1 runtime failure, 2 bad usage or bad input.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // A reader that closes the pipe early (`trackdyn inspect REC | head`)
    // ends the command quietly, as it ends other Unix tools; Rust's default
    // (SIGPIPE ignored) would make the next `println!` panic instead.
    #[cfg(unix)]
    // SAFETY: at the start of main, before any other thread exists, setting
    // a signal's disposition to its default races with nothing.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // One thread: runs are deterministic and benchmarks measure one core.
    faer::set_global_parallelism(faer::Par::Seq);
    let args = match cli::Cli::try_parse() {
        Ok(args) => args,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(input) = e.downcast_ref::<trackdyn::InputError>() {
                eprintln!("error: {input}");
                ExitCode::from(2)
            } else if let Some(stop) = e.downcast_ref::<trackdyn::Interrupted>() {
                eprintln!("stopped: {stop}");
                ExitCode::from((128 + stop.signal).clamp(0, 255) as u8)
            } else {
                eprintln!("error: {e:#}");
                ExitCode::from(1)
            }
        }
    }
}
