//! Running a sweep's variants: a pool of worker threads, each variant's run
//! recorded and summarised in `runs/<id>.json`, a failure kept as a row.

use super::*;
use std::sync::Mutex;
use trackdyn::study::kpi::KpiAccumulator;

/// What one variant's run ended in.
pub(super) struct Outcome {
    pub(super) status: String,
    pub(super) wall_s: f64,
}

/// A variant's run as [`run_variant`] leaves it.
pub(super) enum Ran {
    /// Its outcome in `runs/<id>.json` (a failure, or nothing for a run
    /// interrupted).
    Done(Outcome),
    /// Run to its end, its recording and summary written but not yet in
    /// place: [`Written::persist`] finishes it.
    Written(Written),
}

/// A run whose recording is written under its temporary name and whose
/// summary is ready, to be made durable and put in place.
pub(super) struct Written {
    recording: trackdyn::record::WrittenRecording,
    summary_path: PathBuf,
    summary: Vec<u8>,
    outcome: Outcome,
}

impl Written {
    /// The recording made durable (`fsync`) and renamed, then the summary
    /// written: a summary says `ok` only of a recording that is whole on
    /// disk (`--resume` trusts it).
    pub(super) fn persist(self) -> anyhow::Result<Outcome> {
        self.recording.persist()?;
        replace_file(&self.summary_path, &self.summary)?;
        Ok(self.outcome)
    }
}

impl Ran {
    /// The outcome, a written run persisted here.
    pub(super) fn persisted(self) -> anyhow::Result<Outcome> {
        match self {
            Ran::Done(o) => Ok(o),
            Ran::Written(w) => w.persist(),
        }
    }
}

/// Runs the variants `todo` (indices into `ids`) on `jobs` threads, each
/// run single-threaded, with a progress bar over runs, the contact tables
/// from `tables`, each run from its check's prepared model if `kept` has it.
#[allow(clippy::too_many_arguments)]
pub(super) fn run_pool(
    dir: &Path,
    ids: &[String],
    todo: &[usize],
    jobs: usize,
    stop: &Arc<AtomicBool>,
    quiet: bool,
    tables: &ContactTableCache,
    kept: &Kept,
) -> anyhow::Result<()> {
    let show = !quiet && std::io::stderr().is_terminal();
    let bar = if show {
        let bar = indicatif::ProgressBar::new(todo.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} runs, ETA {eta} {msg}",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        );
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<(usize, anyhow::Result<Outcome>)>();
    // The runs' recordings made durable and renamed, and their summaries
    // written, on a thread of their own: a worker goes on to its next run
    // instead of waiting for the disk's fsync (13-23 ms a run here).
    let (written_tx, written_rx) = mpsc::sync_channel::<(usize, Written)>(2 * jobs.max(1));
    let mut first_error: Option<anyhow::Error> = None;
    std::thread::scope(|scope| {
        let persisted = tx.clone();
        scope.spawn(move || {
            for (index, written) in written_rx {
                if persisted.send((index, written.persist())).is_err() {
                    break;
                }
            }
        });
        for _ in 0..jobs.min(todo.len()).max(1) {
            let tx = tx.clone();
            let written_tx = written_tx.clone();
            let next = &next;
            // Each run on its worker's thread alone (its recording written
            // inline, a table it computes searched there): `jobs` runs keep
            // `jobs` cores busy.
            scope.spawn(move || {
                trackdyn::parallel::with_max_threads(1, || loop {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&index) = todo.get(k) else {
                        break;
                    };
                    let id = &ids[index];
                    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        run_variant(dir, id, stop, tables, kept.take(index))
                    }))
                    .unwrap_or_else(|panic| {
                        let what = panic
                            .downcast_ref::<String>()
                            .cloned()
                            .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                            .unwrap_or_else(|| "a panic".to_owned());
                        record_failure(
                            dir,
                            id,
                            "panicked",
                            &format!("trackdyn panicked: {what}"),
                            0.0,
                        )
                        .map(Ran::Done)
                    });
                    let sent = match result {
                        Ok(Ran::Written(written)) => written_tx.send((index, written)).is_ok(),
                        Ok(Ran::Done(outcome)) => tx.send((index, Ok(outcome))).is_ok(),
                        Err(e) => tx.send((index, Err(e))).is_ok(),
                    };
                    if !sent {
                        break;
                    }
                })
            });
        }
        drop(tx);
        drop(written_tx);
        for (index, result) in rx {
            let id = &ids[index];
            match result {
                Ok(o) if o.status == "interrupted" => {}
                Ok(o) => {
                    bar.inc(1);
                    let line = format!("{id}: {} ({:.2} s)", o.status, o.wall_s);
                    if show {
                        bar.set_message(line);
                    } else if !quiet {
                        eprintln!("{line}");
                    }
                }
                Err(e) => {
                    stop.store(true, Ordering::Relaxed);
                    first_error.get_or_insert(e.context(format!("variant {id}")));
                }
            }
        }
    });
    bar.finish_and_clear();
    match first_error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The failure kinds of a run, as the table's `status` names them.
pub(super) fn failure_kind(e: &RunError) -> &'static str {
    match e {
        RunError::NonFinite { .. } => "unstable",
        RunError::ContactLost { .. } => "contact_lost",
        RunError::Penetration { .. } => "penetration",
        RunError::Contact { .. } => "contact_failed",
        RunError::Equilibrium(_) => "no_equilibrium",
        RunError::TimeStepTooLarge { .. } | RunError::TimeStepTooLargeForDamping { .. } => {
            "time_step_too_large"
        }
        RunError::Interrupted { .. } => "interrupted",
        _ => "failed",
    }
}

pub(super) fn record_failure(
    dir: &Path,
    id: &str,
    status: &str,
    error: &str,
    wall_s: f64,
) -> anyhow::Result<Outcome> {
    replace_file(
        &run_json_path(dir, id),
        &pretty(&json!({"id": id, "status": status, "error": error})),
    )?;
    Ok(Outcome {
        status: status.to_owned(),
        wall_s,
    })
}

/// Runs one variant of the sweep in `dir`: a run to its end is
/// [`Ran::Written`], its recording `runs/<id>.mcap` and its summary
/// `runs/<id>.json` (status, summary and KPIs) put in place by
/// [`Written::persist`]; a failed run is an outcome with its status written;
/// an interrupted one leaves nothing. `Err` only when the outcome cannot be
/// written. The contact tables come from `tables`; the
/// model, its equilibrium solved, from `prepared` (the variant's check) if
/// given, else it is built and prepared here.
pub(super) fn run_variant(
    dir: &Path,
    id: &str,
    stop: &AtomicBool,
    tables: &ContactTableCache,
    prepared: Option<Prepared>,
) -> anyhow::Result<Ran> {
    let scenario = dir.join("scenarios").join(format!("{id}.json"));
    let output = run_mcap_path(dir, id);
    let partial = RecordingFile::partial_path(&output);
    for stale in [&output, &partial, &run_json_path(dir, id)] {
        let _ = std::fs::remove_file(stale);
    }
    let start = Instant::now();
    let failed = |status: &str, message: String| {
        record_failure(dir, id, status, &message, start.elapsed().as_secs_f64()).map(Ran::Done)
    };
    let (loaded, mut setup, prepared) = match prepared {
        Some(p) => (p.loaded, p.setup, p.start),
        None => {
            let loaded = match trackdyn::scenario::load(&scenario) {
                Ok(l) => l,
                Err(e) => return failed("bad_scenario", e.message),
            };
            let mut setup = match trackdyn::sim::build::build_with(&loaded, tables) {
                Ok(s) => s,
                Err(e) => return failed("bad_scenario", e.message),
            };
            match simrun::prepare(&mut setup) {
                Ok(p) => (loaded, setup, p),
                Err(e) => return failed(failure_kind(&e), e.to_string()),
            }
        }
    };
    let dofs = setup.system.dof_count();
    // Written on the run's own thread: one run, one core (the same bytes
    // as `trackdyn run`'s writer thread writes).
    let builder =
        crate::cli::run::recorder_builder(&loaded, &setup, &scenario)?.writer_thread(false);
    let mut file = RecordingFile::create(&output, builder)
        .with_context(|| format!("{}: cannot create", output.display()))?;
    // The KPIs from the messages as they are written: the bytes `trackdyn
    // kpi` decodes from the file, without reading it back.
    let kpis = Arc::new(Mutex::new(KpiAccumulator::default()));
    let tap = Arc::clone(&kpis);
    file.set_tap(Box::new(move |topic, t_ns, data| {
        tap.lock()
            .expect("the tap does not panic")
            .message(topic, t_ns, data)
    }));
    let setup_time = start.elapsed().as_secs_f64();
    let run_start = Instant::now();
    let result = {
        let mut observer = RunRecorder::new(&mut file, &setup.system, &setup.recorded_sleepers)?
            .with_replay(crate::cli::run::replay_settings(&loaded, &setup))?;
        simrun::run_from(&mut setup, prepared, &mut observer, &mut |_| {}, stop)
    };
    let wall = run_start.elapsed().as_secs_f64();
    let stats = match result {
        Ok(stats) => stats,
        Err(e) => {
            let kept = file.finish_early(&e.to_string());
            if matches!(e, RunError::Interrupted { .. }) {
                // Nothing half-way: the variant stays pending.
                if let Ok((p, _)) = kept {
                    let _ = std::fs::remove_file(p);
                }
                return Ok(Ran::Done(Outcome {
                    status: "interrupted".into(),
                    wall_s: wall,
                }));
            }
            let where_ = match kept {
                Ok((p, _)) => format!("; the recording so far is in {}", p.display()),
                Err(_) => String::new(),
            };
            return failed(failure_kind(&e), format!("{e}{where_}"));
        }
    };
    let (recording, summary) = file.finish_written()?;
    let kpis = match std::mem::take(&mut *kpis.lock().expect("the tap does not panic"))
        .finish(Some(setup.system.vehicle.static_wheel_load_n()))
    {
        Ok(k) => k,
        Err(e) => {
            // The recording kept, as a run's is whatever its KPIs.
            let path = recording.persist()?;
            return Err(anyhow::Error::new(e).context(format!("{}: KPIs", path.display())));
        }
    };
    let rtf = stats.simulated_time_s / wall;
    Ok(Ran::Written(Written {
        recording,
        summary_path: run_json_path(dir, id),
        summary: pretty(&json!({
            "id": id,
            "status": "ok",
            "simulated_time_s": stats.simulated_time_s,
            "wall_time_s": wall,
            "real_time_factor": rtf,
            "setup_time_s": setup_time,
            "steps": stats.steps,
            "dofs": dofs,
            "messages": summary.message_count,
            "output": format!("{id}.mcap"),
            "kpi_names": kpis.names(),
            "kpis": kpis.to_json(),
        })),
        outcome: Outcome {
            status: "ok".into(),
            wall_s: wall + setup_time,
        },
    }))
}
