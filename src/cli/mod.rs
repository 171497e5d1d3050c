//! Command-line types (clap derive) and dispatch; one file per verb.

pub mod calibrate;
mod common;
pub mod compare;
pub mod contact;
pub mod contact_case;
pub mod creep;
pub mod exact_table;
pub mod inspect;
pub mod irregularities;
pub mod kpi;
pub mod modes;
pub mod receptance;
pub mod recover;
pub mod run;
pub mod schema;
pub mod sweep;
mod sweep_report;
pub mod validate;

use clap::{Parser, Subcommand};

/// trackdyn: train–track coupled dynamics.
#[derive(Debug, Parser)]
#[command(name = "trackdyn", version, about, long_about = None)]
pub struct Cli {
    /// Replace output files that exist already (never done otherwise).
    #[arg(long, global = true)]
    pub force: bool,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Time simulation of the scenario's vehicle on its track, recorded to MCAP.
    Run(run::Args),
    /// Frequency response of a track above a sleeper and at mid-span, or of a moving-mass unit; several scenarios on one plot.
    Receptance(receptance::Args),
    /// Fit track parameters (scenario fields) to a target receptance or its resonances.
    Calibrate(calibrate::Args),
    /// Natural frequencies and mode shapes of the undamped track.
    Modes(modes::Args),
    /// Contact geometry table of a wheel and rail profile pair over lateral displacement.
    #[command(after_help = contact::COLUMNS)]
    Contact(contact::Args),
    /// Creep forces of one contact patch: Kalker's exact theory (tabulated or solved) or FASTSIM.
    Creep(creep::Args),
    /// Recompute the shipped table of Kalker's exact theory of steady rolling.
    ExactTable(exact_table::Args),
    /// Solve every case of a CONTACT wheel–rail input file (.inp) with trackdyn's contact models.
    ContactCase(contact_case::Args),
    /// Check a scenario and print the model it would build.
    Validate(validate::Args),
    /// Print the scenario (or, with --turnout, the turnout file) JSON Schema.
    Schema(schema::Args),
    /// What a recording holds: topics, schemas, message counts, time span, metadata, attachments.
    Inspect(inspect::Args),
    /// The rails' irregularities of a scenario as CSV, and their PSD against the target spectrum.
    Irregularities(irregularities::Args),
    /// A valid recording (summary, indexes, run.status = killed) from what a killed run wrote, up to its first damaged chunk.
    Recover(recover::Args),
    /// Compare two recordings field by field, aligned by the vehicle's position.
    Compare(compare::Args),
    /// The quantities a passage is judged by (Y/Q, ΔQ/Q0, track shift force, Tγ, RCF, track maxima), from a recording.
    Kpi(kpi::Args),
    /// Run a parameter sweep or Monte Carlo study (locally, or as Slurm job arrays with --slurm).
    Sweep(sweep::Args),
    /// Run one variant of a sweep (what a Slurm array task runs).
    SweepTask(sweep::TaskArgs),
    /// (Re)write a sweep's results table from the runs present.
    SweepCollect(sweep::CollectArgs),
    /// Count a sweep's done, failed and pending runs from its files.
    SweepStatus(sweep::StatusArgs),
    /// A sweep's results table, and plots of each KPI against each axis.
    SweepReport(sweep::ReportArgs),
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    trackdyn::output::allow_overwrite(cli.force);
    match cli.command {
        Command::Run(a) => run::run(a),
        Command::Receptance(a) => receptance::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Contact(a) => contact::run(a),
        Command::Creep(a) => creep::run(a),
        Command::ExactTable(a) => exact_table::run(a),
        Command::ContactCase(a) => contact_case::run(a),
        Command::Validate(a) => validate::run(a),
        Command::Schema(a) => schema::run(a),
        Command::Inspect(a) => inspect::run(a),
        Command::Recover(a) => recover::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Irregularities(a) => irregularities::run(a),
        Command::Kpi(a) => kpi::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::SweepTask(a) => sweep::run_task(a),
        Command::SweepCollect(a) => sweep::run_collect(a),
        Command::SweepStatus(a) => sweep::run_status_cmd(a),
        Command::SweepReport(a) => sweep::run_report(a),
    }
}
