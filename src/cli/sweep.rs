//! `trackdyn sweep` and the verbs that work on a sweep's directory:
//! `sweep-task` (one variant, what a Slurm array task runs), `sweep-collect`
//! (the results table from the runs present), `sweep-status` and
//! `sweep-report`.
//!
//! A sweep's directory DIR holds `sweep.json` (the sweep as given and its
//! expansion), `scenarios/<id>.json` (each variant resolved), `runs/<id>.mcap`
//! and `runs/<id>.json` (the run's summary, status and KPIs), the results
//! table `results.csv`, `results.parquet` and `results.jsonl`, and for Slurm `slurm/`
//! and `tables/` (the contact tables the tasks share).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Instant;

use anyhow::Context;
use serde_json::{json, Value};
use signal_hook::consts::{SIGINT, SIGTERM};
use trackdyn::record::RecordingFile;
use trackdyn::sim::contact_tables::ContactTableCache;
use trackdyn::sim::recording::RunRecorder;
use trackdyn::sim::run::{self as simrun, RunError};
use trackdyn::solver::integrator::Dynamics;
use trackdyn::study::table::{read_rows, read_summary, KpiNames, Table};
use trackdyn::study::{self, slurm, SweepSpec, Variant};
use trackdyn::InputError;

mod pool;

use pool::{run_pool, run_variant};

/// Arguments of `trackdyn sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sweep file.
    pub sweep: PathBuf,
    /// The sweep's directory.
    #[arg(short = 'o', long = "output")]
    pub dir: PathBuf,
    /// Runs at once (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Continue the sweep in DIR: run only the variants missing or failed.
    #[arg(long)]
    pub resume: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Write Slurm job scripts to DIR/slurm instead of running.
    #[arg(long)]
    pub slurm: bool,
    /// Submit the Slurm jobs with sbatch (with --slurm).
    #[arg(long, requires = "slurm")]
    pub submit: bool,
    /// Slurm partition.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// Slurm time limit per task (HH:MM:SS).
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// Slurm memory per task (e.g. 2G).
    #[arg(long, requires = "slurm")]
    pub mem: Option<String>,
    /// At most this many array tasks at once.
    #[arg(long, requires = "slurm")]
    pub max_parallel: Option<usize>,
}

/// Arguments of `trackdyn sweep-task`.
#[derive(Debug, clap::Args)]
pub struct TaskArgs {
    /// The sweep's directory.
    pub dir: PathBuf,
    /// The variant's index (0-based; `$SLURM_ARRAY_TASK_ID`).
    #[arg(long)]
    pub index: usize,
}

/// Arguments of `trackdyn sweep-collect`.
#[derive(Debug, clap::Args)]
pub struct CollectArgs {
    /// The sweep's directory.
    pub dir: PathBuf,
}

/// Arguments of `trackdyn sweep-status`.
#[derive(Debug, clap::Args)]
pub struct StatusArgs {
    /// The sweep's directory.
    pub dir: PathBuf,
    /// Print the counts as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `trackdyn sweep-report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// The sweep's directory.
    pub dir: PathBuf,
    /// Write plots of each KPI against each axis (PNG and SVG) into this folder.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// The expansion of a sweep as stored in `DIR/sweep.json`.
struct Manifest {
    columns: Vec<String>,
    /// The axes' own fields (without the `with` fields that follow them).
    axes: Vec<String>,
    variants: Vec<Variant>,
    mode: study::SweepMode,
}

fn manifest_json(
    sweep_path: &Path,
    spec: &SweepSpec,
    base: &Path,
    variants: &[Variant],
    hashes: &[String],
) -> Value {
    let list: Vec<Value> = variants
        .iter()
        .zip(hashes)
        .map(|(v, h)| {
            json!({
                "id": v.id,
                "values": v.values.iter().map(|(f, x)| json!([f, x])).collect::<Vec<_>>(),
                "scenario_fnv1a64": h,
            })
        })
        .collect();
    json!({
        "sweep_file": sweep_path.display().to_string(),
        "sweep": spec,
        "base_scenario": base.display().to_string(),
        "columns": spec.columns(),
        "variants": list,
    })
}

fn read_manifest(dir: &Path) -> anyhow::Result<Manifest> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path).map_err(|e| {
        InputError::new(format!(
            "{}: cannot read: {e} (not a sweep directory?)",
            path.display()
        ))
    })?;
    let bad = |what: &str| InputError::new(format!("{}: {what}", path.display()));
    let v: Value = serde_json::from_str(&text).map_err(|e| bad(&format!("malformed: {e}")))?;
    let columns = v["columns"]
        .as_array()
        .ok_or_else(|| bad("columns: missing"))?
        .iter()
        .filter_map(|c| c.as_str().map(str::to_owned))
        .collect();
    let axes = v["sweep"]["axes"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|x| x["field"].as_str().map(str::to_owned))
                .collect()
        })
        .unwrap_or_default();
    let mode = serde_json::from_value(v["sweep"]["mode"].clone())
        .map_err(|e| bad(&format!("sweep.mode: {e}")))?;
    let mut variants = Vec::new();
    for (k, item) in v["variants"]
        .as_array()
        .ok_or_else(|| bad("variants: missing"))?
        .iter()
        .enumerate()
    {
        let id = item["id"]
            .as_str()
            .ok_or_else(|| bad(&format!("variants[{k}].id: missing")))?;
        let values = item["values"]
            .as_array()
            .ok_or_else(|| bad(&format!("variants[{k}].values: missing")))?
            .iter()
            .filter_map(|pair| Some((pair.get(0)?.as_str()?.to_owned(), pair.get(1)?.clone())))
            .collect();
        // Ids name files: refuse anything but a plain name.
        if id.is_empty()
            || !id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(bad(&format!("variants[{k}].id = \"{id}\": not a plain name")).into());
        }
        variants.push(Variant {
            id: id.to_owned(),
            values,
        });
    }
    Ok(Manifest {
        columns,
        axes,
        variants,
        mode,
    })
}

/// Writes `bytes` to `path` through a temporary file and a rename, replacing
/// what is there: files inside a sweep's directory belong to the sweep.
fn replace_file(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let tmp = trackdyn::output::temporary_path(path);
    std::fs::write(&tmp, bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            anyhow::anyhow!("{}: cannot write: {e}", path.display())
        })
}

/// [`replace_file`] with the bytes `write` writes (buffered) instead.
fn replace_file_with(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let tmp = trackdyn::output::temporary_path(path);
    let result = (|| {
        let mut out = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        write(&mut out)?;
        out.into_inner().map_err(|e| e.into_error())?;
        // The old table removed first: renamed over, ext4 writes the new
        // one out before the rename returns (its `auto_da_alloc`), 40-140
        // ms for each of a 10,000-variant sweep's tables (strace -T); the
        // table is whole under its temporary name until the rename.
        match std::fs::remove_file(path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e.into()),
            _ => {}
        }
        std::fs::rename(&tmp, path)?;
        anyhow::Ok(())
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow::anyhow!("{}: cannot write: {e:#}", path.display())
    })
}

fn pretty(v: &Value) -> Vec<u8> {
    let mut text = serde_json::to_vec_pretty(v).expect("plain JSON");
    text.push(b'\n');
    text
}

/// The folder of a sweep's contact tables, one file per table
/// (`sim::contact_tables::store`).
const TABLES: &str = "tables";

fn run_json_path(dir: &Path, id: &str) -> PathBuf {
    dir.join("runs").join(format!("{id}.json"))
}

fn run_mcap_path(dir: &Path, id: &str) -> PathBuf {
    dir.join("runs").join(format!("{id}.mcap"))
}

/// The status in `runs/<id>.json`, `None` for a run that has not ended.
fn run_status(dir: &Path, id: &str) -> Option<String> {
    let summary = read_summary(
        &run_json_path(dir, id),
        &mut Vec::new(),
        &mut KpiNames::default(),
    )?;
    Some(summary.status)
}

pub fn run(args: Args) -> anyhow::Result<()> {
    if args.submit && find_on_path("sbatch").is_none() {
        return Err(InputError::new(format!(
            "{}: --submit: sbatch is not on PATH (write the scripts with --slurm alone and submit them where Slurm is)",
            args.sweep.display()
        ))
        .into());
    }
    if let Some(t) = &args.time {
        slurm::check_time(t).map_err(|m| InputError::new(format!("--time {m}")))?;
    }
    if args.max_parallel == Some(0) {
        return Err(InputError::new("--max-parallel = 0: must be >= 1").into());
    }
    if args.jobs == Some(0) {
        return Err(InputError::new("--jobs = 0: must be >= 1").into());
    }
    let file = args.sweep.display().to_string();
    let spec = SweepSpec::read(&args.sweep)?;
    let scenarios_dir = args.dir.join("scenarios");
    let base = study::resolve_base(&args.sweep, &spec, &scenarios_dir)?;
    let variants = spec.expand();
    // Every variant is built and checked before anything is written or run.
    let mut texts = Vec::with_capacity(variants.len());
    let mut hashes = Vec::with_capacity(variants.len());
    for v in &variants {
        let at = || format!("{file}: variant {} ({})", v.id, v.describe());
        let value = study::variant_scenario(&base.value, &spec.set, v)
            .map_err(|m| InputError::new(format!("{}: {m}", at())))?;
        let text = pretty(&value);
        let as_str = std::str::from_utf8(&text).expect("JSON is UTF-8");
        trackdyn::scenario::parse_in_folder(as_str, &scenarios_dir)
            .map_err(|m| InputError::new(format!("{}: {m}", at())))?;
        hashes.push(study::fnv1a64(&text));
        texts.push(text);
    }
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    // The checks `trackdyn run` makes before it runs (the model built, the
    // static equilibrium, the time step against the stability limits
    // there), for every variant still to run, before anything is written;
    // what `run` refuses as input is refused here, with its message.
    let to_check: Vec<usize> = (0..variants.len())
        .filter(|&k| run_status(&args.dir, &variants[k].id).is_none_or(|s| s != "ok"))
        .collect();
    // One set of contact tables for the checks and the runs: a table is
    // computed once for all the variants that share its inputs.
    let tables = ContactTableCache::default();
    let checked = Instant::now();
    let checked_cpu = cpu_time_s();
    // A local sweep's runs start from their checks' prepared models (kept
    // within a memory budget); a Slurm task builds its own.
    let kept = Kept::new(variants.len(), !args.slurm);
    if let Some((k, message)) = first_refused(
        &to_check,
        &texts,
        &variants,
        &scenarios_dir,
        jobs,
        &tables,
        &kept,
    ) {
        let v = &variants[k];
        return Err(InputError::new(format!(
            "{file}: variant {} ({}): {message}",
            v.id,
            v.describe()
        ))
        .into());
    }
    if !args.quiet {
        let computed = tables.computed();
        let reused = if args.slurm {
            String::new()
        } else {
            format!(
                "; {} of the checked models kept for their runs",
                kept.count()
            )
        };
        eprintln!(
            "{file}: {} variants built and checked (equilibrium, time step) in {:.2} s (CPU {:.2} s); {computed} distinct contact table{} computed, shared with the runs{reused}",
            to_check.len(),
            checked.elapsed().as_secs_f64(),
            cpu_time_s() - checked_cpu,
            if computed == 1 { "" } else { "s" }
        );
    }
    let manifest = manifest_json(&args.sweep, &spec, &base.path, &variants, &hashes);
    prepare_dir(&args.dir, &manifest, args.resume)?;
    for sub in ["scenarios", "runs"] {
        std::fs::create_dir_all(args.dir.join(sub))
            .with_context(|| format!("{}: cannot create", args.dir.join(sub).display()))?;
    }
    let manifest_path = args.dir.join("sweep.json");
    if !manifest_path.exists() {
        replace_file(&manifest_path, &pretty(&manifest))?;
    }
    for (v, text) in variants.iter().zip(&texts) {
        let path = scenarios_dir.join(format!("{}.json", v.id));
        if std::fs::read(&path).ok().as_deref() != Some(text.as_slice()) {
            replace_file(&path, text)?;
        }
    }
    if args.slurm {
        // The checks' contact tables, for the tasks to read instead of
        // computing each its own.
        let folder = args.dir.join(TABLES);
        tables
            .save_into(&folder)
            .with_context(|| format!("{}: cannot write the contact tables", folder.display()))?;
        return write_slurm(&args, variants.len());
    }
    let todo: Vec<usize> = variants
        .iter()
        .enumerate()
        .filter(|(_, v)| run_status(&args.dir, &v.id).is_none_or(|s| s != "ok"))
        .map(|(k, _)| k)
        .collect();
    eprintln!(
        "{file}: {} variants, {} to run on {jobs} jobs -> {}",
        variants.len(),
        todo.len(),
        args.dir.display()
    );
    let stop = Arc::new(AtomicBool::new(false));
    let which = Arc::new(AtomicUsize::new(0));
    for signal in [SIGINT, SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .context("installing the signal handlers")?;
        signal_hook::flag::register_usize(signal, Arc::clone(&which), signal as usize)
            .context("installing the signal handlers")?;
    }
    let ids: Vec<String> = variants.iter().map(|v| v.id.clone()).collect();
    let outcome = run_pool(
        &args.dir, &ids, &todo, jobs, &stop, args.quiet, &tables, &kept,
    );
    let table = collect(&args.dir)?;
    let counts = count(&table);
    if stop.load(Ordering::Relaxed) {
        let signal = which.load(Ordering::Relaxed) as i32;
        return Err(trackdyn::Interrupted {
            signal,
            message: format!(
                "{file}: interrupted by signal {signal}: {} runs done, {} failed, {} pending (the runs under way were dropped); `trackdyn sweep {file} -o {} --resume` continues",
                counts.ok,
                counts.failed,
                counts.pending,
                args.dir.display()
            ),
        }
        .into());
    }
    outcome?;
    println!(
        "{} variants: {} ok, {} failed, {} pending -> {}",
        table.rows.len(),
        counts.ok,
        counts.failed,
        counts.pending,
        args.dir.join("results.csv").display()
    );
    Ok(())
}

/// A variant's model as its check left it: built, its static equilibrium
/// solved and the time step checked (`trackdyn::sim::run::prepare`), the
/// state its run starts from. The run takes it instead of building and
/// solving the same again: the same computation on the same input, so the
/// same bits (`tests/it/studies.rs` compares the recordings with `trackdyn
/// run`'s).
pub(super) struct Prepared {
    pub(super) loaded: trackdyn::scenario::LoadedScenario,
    pub(super) setup: trackdyn::sim::build::RunSetup,
    pub(super) start: simrun::Start,
}

/// Growth of the process's resident memory over its size before the
/// checks up to which the checks keep their prepared models for the runs;
/// past it a run builds and prepares its model again (a 10,000-variant
/// sweep does not hold 10,000 models).
const KEPT_MEMORY_BYTES: u64 = 512 << 20;

/// The checks' prepared models, by variant index, for the runs to take.
pub(super) struct Kept {
    slots: Vec<std::sync::Mutex<Option<Prepared>>>,
    /// `None`: keep none.
    rss_limit_bytes: Option<u64>,
}

impl Kept {
    fn new(variants: usize, keep: bool) -> Self {
        Self {
            slots: (0..variants).map(|_| std::sync::Mutex::new(None)).collect(),
            rss_limit_bytes: keep
                .then(resident_bytes)
                .flatten()
                .map(|now| now + KEPT_MEMORY_BYTES),
        }
    }

    /// Keeps `prepared` for variant `k` if the memory budget allows.
    fn offer(&self, k: usize, prepared: Prepared) {
        let Some(limit) = self.rss_limit_bytes else {
            return;
        };
        if resident_bytes().is_some_and(|now| now < limit) {
            *self.slots[k].lock().expect("no panics holding it") = Some(prepared);
        }
    }

    /// Variant `k`'s prepared model, if kept (taken: each is run once).
    pub(super) fn take(&self, k: usize) -> Option<Prepared> {
        self.slots
            .get(k)?
            .lock()
            .expect("no panics holding it")
            .take()
    }

    fn count(&self) -> usize {
        self.slots
            .iter()
            .filter(|s| s.lock().expect("no panics holding it").is_some())
            .count()
    }
}

/// The CPU time the process has used (user and system, every thread), in
/// seconds; 0 where it cannot be read.
fn cpu_time_s() -> f64 {
    // SAFETY: getrusage writes the struct it is given and nothing else.
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        if libc::getrusage(libc::RUSAGE_SELF, &mut usage) != 0 {
            return 0.0;
        }
        usage
    };
    let s = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    s(usage.ru_utime) + s(usage.ru_stime)
}

/// The process's resident memory (Linux: `/proc/self/statm`), `None`
/// where it cannot be read.
fn resident_bytes() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    Some(pages * u64::try_from(page).ok()?)
}

/// The first variant (in the sweep's order) among `which` that `trackdyn
/// run` would refuse as bad input, and why: each built from its resolved
/// scenario text and prepared (equilibrium, time-step limits) on `jobs`
/// threads, their contact tables from `tables`, the prepared models
/// offered to `kept`. A variant after a refused one is not checked.
fn first_refused(
    which: &[usize],
    texts: &[Vec<u8>],
    variants: &[Variant],
    scenarios_dir: &Path,
    jobs: usize,
    tables: &ContactTableCache,
    kept: &Kept,
) -> Option<(usize, String)> {
    let next = AtomicUsize::new(0);
    let first_bad = AtomicUsize::new(usize::MAX);
    let refusals = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(which.len()) {
            // A table one check searches takes up to `jobs` threads (the
            // others mostly wait for it): `--jobs 1` is one thread.
            scope.spawn(|| {
                trackdyn::parallel::with_max_threads(jobs, || loop {
                    let n = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&k) = which.get(n) else { break };
                    if k > first_bad.load(Ordering::Relaxed) {
                        break;
                    }
                    let text = std::str::from_utf8(&texts[k]).expect("JSON is UTF-8");
                    let refused = (|| -> Result<(), String> {
                        let scenario = trackdyn::scenario::parse_in_folder(text, scenarios_dir)?;
                        let loaded = trackdyn::scenario::LoadedScenario {
                            path: scenarios_dir.join(format!("{}.json", variants[k].id)),
                            scenario,
                        };
                        let mut setup = trackdyn::sim::build::build_with(&loaded, tables)
                            .map_err(|e| e.message)?;
                        match simrun::prepare(&mut setup) {
                            Ok(start) => {
                                kept.offer(
                                    k,
                                    Prepared {
                                        loaded,
                                        setup,
                                        start,
                                    },
                                );
                                Ok(())
                            }
                            // What `trackdyn run` refuses as bad input (exit 2).
                            Err(
                                e @ (RunError::TimeStepTooLarge { .. }
                                | RunError::TimeStepTooLargeForDamping { .. }),
                            ) => Err(e.to_string()),
                            // What it fails as a run (exit 1: no equilibrium
                            // found, a realisation's numerics): a failed row,
                            // as the run itself will record it.
                            Err(_) => Ok(()),
                        }
                    })();
                    if let Err(message) = refused {
                        first_bad.fetch_min(k, Ordering::Relaxed);
                        refusals.lock().expect("no panics").push((k, message));
                    }
                })
            });
        }
    });
    refusals
        .into_inner()
        .expect("no panics")
        .into_iter()
        .min_by_key(|(k, _)| *k)
}

/// Refuses a directory that holds another sweep, or the same one without
/// `--resume`, or anything that is not a sweep.
fn prepare_dir(dir: &Path, manifest: &Value, resume: bool) -> anyhow::Result<()> {
    let path = dir.join("sweep.json");
    let shown = dir.display();
    if path.exists() {
        let old: Value = std::fs::read_to_string(&path)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| InputError::new(format!("{}: unreadable", path.display())))?;
        if !resume {
            return Err(InputError::new(format!(
                "{shown}: holds a sweep already ({}): give --resume to continue it, or another directory",
                path.display()
            ))
            .into());
        }
        if old["variants"] != manifest["variants"] || old["columns"] != manifest["columns"] {
            let old_list = old["variants"].as_array().cloned().unwrap_or_default();
            let new_list = manifest["variants"].as_array().cloned().unwrap_or_default();
            let first = (0..old_list.len().max(new_list.len()))
                .find(|&k| old_list.get(k) != new_list.get(k))
                .map(|k| {
                    let id = new_list
                        .get(k)
                        .or(old_list.get(k))
                        .and_then(|v| v["id"].as_str())
                        .unwrap_or("?")
                        .to_owned();
                    format!("variant {id} differs")
                })
                .unwrap_or_else(|| "its columns differ".to_owned());
            return Err(InputError::new(format!(
                "{shown}: holds another sweep ({first}): --resume continues only the same sweep"
            ))
            .into());
        }
        return Ok(());
    }
    if dir.exists() {
        let empty = std::fs::read_dir(dir)
            .map(|mut d| d.next().is_none())
            .unwrap_or(false);
        if !empty {
            return Err(InputError::new(format!(
                "{shown}: exists and is not a sweep's directory (no sweep.json): give an empty or new directory"
            ))
            .into());
        }
    }
    std::fs::create_dir_all(dir).with_context(|| format!("{shown}: cannot create"))?;
    Ok(())
}

fn find_on_path(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(program))
        .find(|p| p.is_file())
}

fn write_slurm(args: &Args, count: usize) -> anyhow::Result<()> {
    let dir = std::fs::canonicalize(&args.dir)
        .with_context(|| format!("{}: cannot resolve", args.dir.display()))?;
    let exe = std::env::current_exe()
        .and_then(std::fs::canonicalize)
        .context("finding the trackdyn binary")?;
    let options = slurm::SlurmOptions {
        partition: args.partition.clone(),
        time: args.time.clone(),
        mem: args.mem.clone(),
        max_parallel: args.max_parallel,
    };
    let slurm_dir = dir.join("slurm");
    std::fs::create_dir_all(slurm_dir.join("logs"))
        .with_context(|| format!("{}: cannot create", slurm_dir.display()))?;
    let array = slurm_dir.join("sweep.sbatch");
    let collect_job = slurm_dir.join("collect.sbatch");
    let submit = slurm_dir.join("submit.sh");
    replace_file(
        &array,
        slurm::array_script(&exe, &dir, count, &options).as_bytes(),
    )?;
    replace_file(
        &collect_job,
        slurm::collect_script(&exe, &dir, &options).as_bytes(),
    )?;
    replace_file(&submit, slurm::submit_script(&dir).as_bytes())?;
    {
        use std::os::unix::fs::PermissionsExt;
        for p in [&array, &collect_job, &submit] {
            std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o755))
                .with_context(|| format!("{}: cannot make executable", p.display()))?;
        }
    }
    if !args.submit {
        println!(
            "wrote {} ({count} array tasks) and {}; submit with {}",
            array.display(),
            collect_job.display(),
            submit.display()
        );
        return Ok(());
    }
    let sbatch = |extra: &[String], script: &Path| -> anyhow::Result<String> {
        let out = std::process::Command::new("sbatch")
            .arg("--parsable")
            .args(extra)
            .arg(script)
            .output()
            .context("running sbatch")?;
        if !out.status.success() {
            anyhow::bail!(
                "sbatch {}: {}",
                script.display(),
                String::from_utf8_lossy(&out.stderr).trim()
            );
        }
        let text = String::from_utf8_lossy(&out.stdout);
        // `--parsable` prints `jobid` or `jobid;cluster`.
        Ok(text.trim().split(';').next().unwrap_or("").to_owned())
    };
    let array_id = sbatch(&[], &array)?;
    let collect_id = sbatch(&[format!("--dependency=afterany:{array_id}")], &collect_job)?;
    replace_file(
        &slurm_dir.join("jobs.json"),
        &pretty(&json!({"array_job_id": array_id, "collect_job_id": collect_id})),
    )?;
    println!("submitted array job {array_id} ({count} tasks) and collect job {collect_id}");
    Ok(())
}

pub fn run_task(args: TaskArgs) -> anyhow::Result<()> {
    let manifest = read_manifest(&args.dir)?;
    let n = manifest.variants.len();
    let variant = manifest.variants.get(args.index).ok_or_else(|| {
        InputError::new(format!(
            "--index {}: the sweep in {} has {n} variants (0..{})",
            args.index,
            args.dir.display(),
            n.saturating_sub(1)
        ))
    })?;
    if run_status(&args.dir, &variant.id).is_some_and(|s| s == "ok") {
        println!("{}: done already", variant.id);
        return Ok(());
    }
    let stop = Arc::new(AtomicBool::new(false));
    let which = Arc::new(AtomicUsize::new(0));
    for signal in [SIGINT, SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .context("installing the signal handlers")?;
        signal_hook::flag::register_usize(signal, Arc::clone(&which), signal as usize)
            .context("installing the signal handlers")?;
    }
    // One build in this process (the sweep checked the variant before it
    // wrote it): its contact tables are shared with the other tasks
    // through the sweep's folder, read if one of them (or `trackdyn sweep
    // --slurm`) computed them, else computed and left there.
    let tables = ContactTableCache::in_folder(1, args.dir.join(TABLES));
    // One thread, as each run of a local sweep (the task asks Slurm for one
    // CPU).
    let outcome = trackdyn::parallel::with_max_threads(1, || {
        run_variant(&args.dir, &variant.id, &stop, &tables, None)
    })?
    .persisted()?;
    for note in tables.take_notes() {
        eprintln!("warning: {note}");
    }
    if outcome.status == "interrupted" {
        let signal = which.load(Ordering::Relaxed) as i32;
        return Err(trackdyn::Interrupted {
            signal,
            message: format!(
                "{}: interrupted by signal {signal}; still pending",
                variant.id
            ),
        }
        .into());
    }
    println!(
        "{}: {} ({:.2} s)",
        variant.id, outcome.status, outcome.wall_s
    );
    Ok(())
}

/// Reads the runs present and writes `results.csv`, `results.parquet` and
/// `results.jsonl` (the three at once).
fn collect(dir: &Path) -> anyhow::Result<Table> {
    let table = read_table(dir)?;
    std::thread::scope(|scope| {
        let csv = scope
            .spawn(|| replace_file_with(&dir.join("results.csv"), |out| Ok(table.write_csv(out)?)));
        let parquet = scope.spawn(|| {
            replace_file_with(&dir.join("results.parquet"), |out| {
                table
                    .write_parquet(out)
                    .context("cannot write the results table as Parquet")?;
                Ok(())
            })
        });
        let json_lines = scope.spawn(|| {
            replace_file_with(&dir.join("results.jsonl"), |out| {
                Ok(table.write_json_lines(out)?)
            })
        });
        for writer in [csv, parquet, json_lines] {
            writer.join().expect("writing a table does not panic")?;
        }
        anyhow::Ok(())
    })?;
    Ok(table)
}

/// The results table of the runs present in `dir` (their summaries read on
/// as many threads as there are cores).
fn read_table(dir: &Path) -> anyhow::Result<Table> {
    let manifest = read_manifest(dir)?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (rows, names) = read_rows(&dir.join("runs"), &manifest.variants, threads);
    Ok(Table::build(&manifest.columns, &rows, &names))
}

struct Counts {
    ok: usize,
    failed: usize,
    pending: usize,
}

fn count(table: &Table) -> Counts {
    let status = table.column("status").expect("a status column");
    let mut c = Counts {
        ok: 0,
        failed: 0,
        pending: 0,
    };
    for row in &table.rows {
        match row[status].as_str() {
            Some("ok") => c.ok += 1,
            Some("pending") => c.pending += 1,
            _ => c.failed += 1,
        }
    }
    c
}

pub fn run_collect(args: CollectArgs) -> anyhow::Result<()> {
    let table = collect(&args.dir)?;
    let c = count(&table);
    println!(
        "{} variants: {} ok, {} failed, {} pending -> {}",
        table.rows.len(),
        c.ok,
        c.failed,
        c.pending,
        args.dir.join("results.csv").display()
    );
    Ok(())
}

pub fn run_status_cmd(args: StatusArgs) -> anyhow::Result<()> {
    let table = read_table(&args.dir)?;
    let c = count(&table);
    let status = table.column("status").expect("a status column");
    let error = table.column("error").expect("an error column");
    let failed: Vec<(String, String, String)> = table
        .rows
        .iter()
        .filter(|r| !matches!(r[status].as_str(), Some("ok" | "pending")))
        .map(|r| {
            (
                study::table::cell_text(&r[0]),
                study::table::cell_text(&r[status]),
                study::table::cell_text(&r[error]),
            )
        })
        .collect();
    if args.json {
        let list: Vec<Value> = failed
            .iter()
            .map(|(id, s, e)| json!({"id": id, "status": s, "error": e}))
            .collect();
        println!(
            "{}",
            json!({"total": table.rows.len(), "done": c.ok, "failed": c.failed, "pending": c.pending, "failures": list})
        );
    } else {
        println!(
            "{}: {} variants: {} done, {} failed, {} pending",
            args.dir.display(),
            table.rows.len(),
            c.ok,
            c.failed,
            c.pending
        );
        for (id, s, e) in &failed {
            println!("  {id}: {s}: {e}");
        }
    }
    Ok(())
}

pub fn run_report(args: ReportArgs) -> anyhow::Result<()> {
    let manifest = read_manifest(&args.dir)?;
    let table = read_table(&args.dir)?;
    print!(
        "{}",
        super::sweep_report::text_table(&table, &manifest.columns)
    );
    if let Some(plot_dir) = &args.plot {
        let written = super::sweep_report::plots(&table, &manifest.axes, manifest.mode, plot_dir)?;
        eprintln!("{} plots -> {}", written, plot_dir.display());
    }
    Ok(())
}
