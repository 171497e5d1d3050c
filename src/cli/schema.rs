//! `trackdyn schema [--turnout]`: the scenario (or turnout file) JSON Schema,
//! as the code accepts it.

/// Arguments of `trackdyn schema`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The schema of turnout files (`schemas/turnout.schema.json`) instead.
    #[arg(long)]
    pub turnout: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    if args.turnout {
        print!("{}", trackdyn::scenario::turnout::json_schema_text());
    } else {
        print!("{}", trackdyn::scenario::json_schema_text());
    }
    Ok(())
}
