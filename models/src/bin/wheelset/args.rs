//! The command line, by clap.

use std::path::PathBuf;

use clap::Parser;

/// The Tu (2020) wheelset and the bogie, derived by `kane::model!` at compile time:
/// the generated equations (86)-(92), the errata with their effect on the critical
/// speed, the critical speeds and stability windows by both routes (certified over
/// the speed range), the bogie's mode at onset, the section 5 claims on Figures 5-7,
/// the wagon's windows and the bicycle's weave and capsize speeds; the figures as CSV
/// and SVG.
#[derive(Parser, Debug)]
#[command(name = "wheelset", version)]
pub struct Args {
    /// Print the results as JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Folder for the figures (CSV and SVG) [default: docs/figures]; with a sweep, the
    /// sweep's CSV is written there too.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Points per figure curve.
    #[arg(long, value_name = "N", default_value_t = 200,
          value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub points: u32,
    /// Compute no figures (and so check no section 5 claims).
    #[arg(long)]
    pub no_figures: bool,
    /// Leave out the nonlinear hunting analysis (continuation of the hunting orbits
    /// and the stepwise simulation, about 40 s in release).
    #[arg(long)]
    pub skip_nonlinear: bool,
    /// One wheelset sweep (critical speed against a parameter, every model) as CSV.
    #[arg(long, value_name = "NAME=LO:HI[:N]", conflicts_with = "bogie_sweep")]
    pub sweep: Option<String>,
    /// One bogie sweep as CSV.
    #[arg(long, value_name = "NAME=LO:HI[:N]")]
    pub bogie_sweep: Option<String>,
}
