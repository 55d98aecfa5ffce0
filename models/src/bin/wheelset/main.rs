//! The main job: the Tu (2020) wheelset and the bogie, derived by `kane::model!` at
//! compile time. Prints the generated equations (86)-(92), the erratum table with each
//! erratum's effect on the critical speed, the critical-speed table by both routes
//! (eigenvalues and Routh-Hurwitz, certified over the speed range) with every
//! stability window, the bogie's critical speed and mode at onset, the wagon's
//! windows, the bicycle's weave and capsize speeds, the paper's section 5 claims
//! checked on Figures 5-7, and the nonlinear hunting of the wheelset and the bogie
//! (Hopf type, folds, nonlinear critical speed by continuation and by simulation, the
//! orbit at 1.1 times the linear critical speed); writes the figures (CSV and SVG),
//! the root loci, the bicycle's eigenvalues and the bifurcation diagrams to the
//! output folder.
//!
//! ```text
//! wheelset [--json] [--out DIR] [--points N] [--no-figures] [--skip-nonlinear]
//! wheelset --sweep NAME=LO:HI[:N] [--json] [--out DIR]        one wheelset sweep
//! wheelset --bogie-sweep NAME=LO:HI[:N] [--json] [--out DIR]  one bogie sweep
//! wheelset model NAME ARGS..   kane::cli on a shipped model (wheelset, bogie, wagon,
//!                              vehicle, bicycle), e.g. `model bogie bifurcation ..`
//! ```
//!
//! Exit codes: 0 done; 2 arguments refused (nothing computed or written); 1 a file
//! could not be written (the results are printed all the same, and no file is left
//! truncated: each is written to a temporary name and renamed into place).

mod args;
mod compute;
mod files;
mod json;
mod nonlinear;
mod text;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;
use kane::LinearModel;
use models::figures::{
    self, Figure, WheelsetModel, eigenvalue_panel, root_locus, root_locus_panels,
};
use models::plot::svg;
use models::sweep::{self, Curve, Range};
use models::{Bicycle, Bogie, Wheelset};

use args::Args;
use compute::{BICYCLE, HI, LO, Results};
use files::Written;

/// A custom sweep: the range and one curve per model, or the refusal.
fn custom_sweep(text: &str, bogie: bool) -> Result<(Range, Vec<Curve>), sweep::SweepError> {
    if bogie {
        let params = figures::bogie_params();
        let (param, range) = sweep::parse(&params, text)?;
        let c = sweep::sweep(&Bogie::paper(), param, &range, "bogie", |b| {
            b.critical_speed(figures::SPEED_LO, figures::SPEED_HI)
        });
        Ok((range, vec![c]))
    } else {
        let params = figures::wheelset_params();
        let (param, range) = sweep::parse(&params, text)?;
        let curves = WheelsetModel::ALL
            .iter()
            .map(|&m| {
                sweep::sweep(&Wheelset::paper(), param, &range, m.key(), |w| {
                    m.critical(w)
                })
            })
            .collect();
        Ok((range, curves))
    }
}

/// Writes one figure's CSV and SVG.
fn write_figure(dir: &Path, f: &Figure, labels: &[&str], w: &mut Written) {
    w.record(files::write(
        &dir.join(format!("{}.csv", f.spec.id)),
        &f.csv(),
    ));
    match svg(&[f.panel(labels)], 1, 1, (720, 480)) {
        Ok(image) => w.record(files::write(
            &dir.join(format!("{}.svg", f.spec.id)),
            &image,
        )),
        Err(e) => w.errors.push(format!("{}: {e}", f.spec.id)),
    }
}

/// Writes the figures, the root loci and the bicycle's eigenvalues.
fn write_all(dir: &Path, r: &Results, points: usize) -> Written {
    let mut w = Written::default();
    let labels: Vec<&str> = WheelsetModel::ALL.iter().map(|m| m.label()).collect();
    for f in &r.figures {
        write_figure(dir, f, &labels, &mut w);
    }
    for f in &r.bogie_figures {
        write_figure(dir, f, &["bogie"], &mut w);
    }
    let mut panels = Vec::new();
    for (name, locus, crossing) in [
        (
            "wheelset",
            root_locus(&Wheelset::paper(), LO, HI, points),
            r.rows[0].eig(),
        ),
        (
            "bogie",
            root_locus(&Bogie::paper(), LO, HI, points),
            r.bogie.eig(),
        ),
    ] {
        match locus {
            Ok(l) => panels.extend(root_locus_panels(name, &l, crossing.as_ref().ok())),
            Err(e) => w.errors.push(format!("root locus of the {name}: {e}")),
        }
    }
    if panels.len() == 4 {
        match svg(&panels, 2, 2, (1200, 800)) {
            Ok(image) => w.record(files::write(&dir.join("root_locus.svg"), &image)),
            Err(e) => w.errors.push(format!("root_locus.svg: {e}")),
        }
    }
    match root_locus(&Bicycle::benchmark(), 0.0, BICYCLE.1, points) {
        Ok(locus) => {
            let marks: Vec<(String, f64)> = r
                .bicycle
                .as_ref()
                .map(|s| {
                    s.changes
                        .iter()
                        .map(|c| (format!("{:.3} m/s", c.crossing.speed), c.crossing.speed))
                        .collect()
                })
                .unwrap_or_default();
            let panel =
                eigenvalue_panel("Whipple bicycle benchmark", &locus, &marks, (-10.0, 10.0));
            match svg(&[panel], 1, 1, (720, 480)) {
                Ok(image) => w.record(files::write(&dir.join("bicycle_eigenvalues.svg"), &image)),
                Err(e) => w.errors.push(format!("bicycle_eigenvalues.svg: {e}")),
            }
        }
        Err(e) => w.errors.push(format!("bicycle eigenvalues: {e}")),
    }
    w
}

/// Reports file errors (after the results) and picks the exit code.
fn finish(written: &Written) -> ExitCode {
    for e in &written.errors {
        eprintln!("wheelset: {e}");
    }
    if written.errors.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn refuse(e: impl std::fmt::Display) -> ExitCode {
    eprintln!("wheelset: {e}");
    ExitCode::from(2)
}

/// `wheelset model NAME ARGS..`: the generic command line of `kane::cli` on one of the
/// shipped models (with `simulate` and `bifurcation` for those that emit `jacobian`).
fn shipped_model(name: &str, rest: Vec<std::ffi::OsString>) -> ExitCode {
    let mut args = vec![std::ffi::OsString::from(format!("wheelset model {name}"))];
    args.extend(rest);
    let (mut out, mut err) = (std::io::stdout(), std::io::stderr());
    let code = match name {
        "wheelset" => kane::cli::run_nonlinear_with(Wheelset::paper(), args, &mut out, &mut err),
        "bogie" => kane::cli::run_nonlinear_with(Bogie::paper(), args, &mut out, &mut err),
        "wagon" => kane::cli::run_with(models::Wagon::freight(), args, &mut out, &mut err),
        "vehicle" => kane::cli::run_with(models::Vehicle::paper(), args, &mut out, &mut err),
        "bicycle" => kane::cli::run_with(Bicycle::benchmark(), args, &mut out, &mut err),
        other => {
            eprintln!(
                "unknown model `{other}`: the shipped models are wheelset, bogie, wagon, \
                 vehicle and bicycle"
            );
            2
        }
    };
    ExitCode::from(code)
}

fn main() -> ExitCode {
    let mut raw: Vec<std::ffi::OsString> = std::env::args_os().collect();
    if raw.get(1).is_some_and(|a| a == "model") {
        let Some(name) = raw.get(2).map(|n| n.to_string_lossy().into_owned()) else {
            eprintln!("`model` needs a model: wheelset, bogie, wagon, vehicle or bicycle");
            return ExitCode::from(2);
        };
        return shipped_model(&name, raw.split_off(3));
    }
    let args = match Args::try_parse() {
        Ok(a) => a,
        Err(e) => {
            // Help and version print to stdout and succeed; usage errors exit 2.
            let code = if e.use_stderr() { 2 } else { 0 };
            e.print().ok();
            return ExitCode::from(code);
        }
    };
    let out: Option<PathBuf> = args.out.clone();
    if let Some(dir) = &out
        && let Err(e) = files::prepare(dir)
    {
        return refuse(e);
    }
    if let Some((spec, bogie)) = args
        .sweep
        .as_deref()
        .map(|s| (s, false))
        .or(args.bogie_sweep.as_deref().map(|s| (s, true)))
    {
        let (range, curves) = match custom_sweep(spec, bogie) {
            Ok(x) => x,
            Err(e) => return refuse(e),
        };
        let csv = sweep::csv(&range, &curves);
        let mut written = Written::default();
        if let Some(dir) = &out {
            let prefix = if bogie { "bogie_sweep" } else { "sweep" };
            written.record(files::write(
                &dir.join(format!("{prefix}_{}.csv", range.parameter)),
                &csv,
            ));
        }
        if args.json {
            println!("{}", json::sweep(&range, &curves));
        } else {
            print!("{csv}");
        }
        return finish(&written);
    }
    let points = args.points as usize;
    let dir = out.unwrap_or_else(|| PathBuf::from("docs/figures"));
    if !args.no_figures
        && let Err(e) = files::prepare(&dir)
    {
        return refuse(e);
    }
    let results = match compute::compute((!args.no_figures).then_some(points)) {
        Ok(r) => r,
        Err(e) => return refuse(e),
    };
    let hunting = if args.skip_nonlinear {
        Vec::new()
    } else {
        nonlinear::compute()
    };
    let mut written = if args.no_figures {
        Written::default()
    } else {
        write_all(&dir, &results, points)
    };
    if !args.no_figures {
        nonlinear::write(&dir, &hunting, &mut written);
    }
    if args.json {
        println!(
            "{}",
            json::render(&results, &written, &nonlinear::json(&hunting))
        );
    } else {
        if let Err(e) = text::print(&results, &written) {
            eprintln!("wheelset: {e}");
            return ExitCode::FAILURE;
        }
        nonlinear::print(&hunting);
    }
    finish(&written)
}
