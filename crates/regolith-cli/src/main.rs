//! The `regolith` command-line tool (README.md): the clap definitions and the dispatch; each
//! subcommand lives in its own module. The tool owns files, progress
//! and exit codes: 0 success, 2 bad input (the message names the key), 1 runtime failure.
// The flags' doc comments are clap's help text, printed as written: units in brackets
// (`[m]`) and placeholders (`<file name>`) are meant for the terminal, not links or HTML.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

#[macro_use]
mod interrupt;
mod bench;
mod calibrate;
mod compare;
mod docs;
mod experiment;
mod outdir;
mod photo_solve;
mod photoelastic;
mod progress;
mod render;
mod report;
mod resume;
mod rft;
mod run;
mod scenario;
mod state;
mod sweep;
mod validate;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// regolith: 2D Discrete Element Method simulator for robot appendages in granular media.
#[derive(Parser, Debug)]
#[command(name = "regolith", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scenario (a TOML file or a built-in name) and write its run directory.
    Run {
        /// Scenario file or built-in name (see `regolith scenario list`).
        #[arg(default_value = regolith_io::scenario::kinds::DEFAULT_BUILTIN)]
        scenario: String,
        /// Run directory (default: runs/<scenario name>). An existing one is replaced only if
        /// it is empty or a previous run directory; a file, a symbolic link or another
        /// directory is refused.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads, 1 to 1024 (default: all cores). Results are identical for any count.
        #[arg(long)]
        threads: Option<usize>,
        /// Override a scenario key, e.g. --set bed.length=0.2 (value read as TOML).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// No progress output.
        #[arg(long, short)]
        quiet: bool,
        /// Continue the killed run of this --out from its last checkpoint (output.checkpoint).
        #[arg(long, value_name = "DIR", conflicts_with_all = ["sets", "out", "scenario"])]
        resume: Option<PathBuf>,
        /// Run nothing: load and check the scenario and --out, print the resolved plan.
        #[arg(long, conflicts_with = "resume")]
        check: bool,
        /// Settle the bed anew instead of starting from the bed cache (~/.cache/regolith/beds
        /// or $REGOLITH_CACHE/beds), and store nothing there.
        #[arg(long)]
        no_bed_cache: bool,
    },
    /// Save the state of a finished run at one moment (start other runs from it).
    State {
        #[command(subcommand)]
        action: state::StateAction,
    },
    /// Run a parametric study: one case per combination of a sweep file's values.
    Sweep(sweep::SweepArgs),
    /// Fit scenario parameters to measured targets (Sobol screening, then CMA-ES).
    Calibrate(calibrate::CalibrateArgs),
    /// Search a design: an objective from summary figures under constraints (CMA-ES).
    Optimize(calibrate::CalibrateArgs),
    /// List or print the built-in scenarios.
    Scenario {
        #[command(subcommand)]
        action: scenario::ScenarioAction,
    },
    /// Time the peer benchmark bed (the LAMMPS comparison bed of bench/).
    Bench {
        /// Number of grains (a sqrt(N) x sqrt(N) hexagonal bed).
        #[arg(long, default_value_t = 10_000)]
        grains: usize,
        /// Steps to time.
        #[arg(long, default_value_t = 2000)]
        steps: u64,
        /// Worker threads, 1 to 1024 (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Integrator.
        #[arg(long, default_value = "symplectic_euler")]
        integrator: String,
        /// Print one JSON object instead of key=value lines.
        #[arg(long)]
        json: bool,
    },
    /// Run the analytic verification suite (all cases or one).
    Validate {
        /// Case group (default: all).
        case: Option<String>,
        /// Worker threads, 1 to 1024 (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Pictures and animations of a finished run: forces/, plots/, chains.csv.
    Render(render::RenderArgs),
    /// Synthetic photoelastic pictures of a run, G^2 of images, and its calibration.
    Photoelastic {
        #[command(subcommand)]
        action: Box<photoelastic::PhotoAction>,
    },
    /// Measured data: import motor logs, tracked positions and solved photoelastic forces.
    Experiment {
        #[command(subcommand)]
        action: Box<experiment::ExperimentAction>,
    },
    /// A run or sweep beside imported experiments: compare.png, compare.json, compare.csv.
    Compare(compare::CompareArgs),
    /// The browser page of a run, sweep, calibration or comparison: DIR/report.html.
    Report(report::ReportArgs),
    /// Write the generated reference pages: CLI reference, man pages, shell completions.
    Docs(docs::DocsArgs),
    /// Granular resistive force theory: predict a scenario, calibrate maps from the DEM.
    Rft {
        #[command(subcommand)]
        action: Box<rft::RftAction>,
    },
}

/// Why a command failed, which decides the exit code.
#[derive(Debug)]
pub enum CliError {
    /// Bad input (exit 2).
    Input(String),
    /// Runtime failure (exit 1).
    Runtime(String),
}

fn main() -> ExitCode {
    interrupt::install();
    std::panic::set_hook(Box::new(|info| {
        // Not errln!: a panic while reporting a panic aborts.
        let _ = writeln!(std::io::stderr(), "error: internal error: {info}");
    }));
    let cli = Cli::parse();
    let result = std::panic::catch_unwind(move || dispatch(cli));
    // A signal's cleanup may have removed files under a run: its failure is not reported.
    interrupt::wait_if_interrupted();
    match result {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(CliError::Input(m))) => {
            errln!("error: {}", m.replace('\n', "\nerror: "));
            ExitCode::from(2)
        }
        Ok(Err(CliError::Runtime(m))) => {
            errln!("error: {m}");
            ExitCode::from(1)
        }
        Err(_) => ExitCode::from(1),
    }
}

/// The worker pool of `--threads` (checked: [`outdir::MAX_THREADS`] at most; `None`: all cores).
fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, CliError> {
    outdir::check_threads(threads)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| CliError::Runtime(format!("cannot start the thread pool: {e}")))
}

fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run {
            scenario,
            out,
            threads,
            sets,
            quiet,
            resume,
            check,
            no_bed_cache,
        } => match resume {
            Some(dir) => resume::cmd_resume(&dir, threads, quiet),
            None if check => run::check(&scenario, out, threads, &sets),
            None => run::cmd_run(&scenario, out, threads, &sets, quiet, !no_bed_cache),
        },
        Command::State { action } => state::cmd_state(&action),
        Command::Sweep(args) => sweep::cmd_sweep(&args),
        Command::Calibrate(args) => {
            calibrate::cmd_calibrate(&args, regolith_io::calibrate::plan::Command::Calibrate)
        }
        Command::Optimize(args) => {
            calibrate::cmd_calibrate(&args, regolith_io::calibrate::plan::Command::Optimize)
        }
        Command::Scenario { action } => scenario::cmd_scenario(action),
        Command::Bench {
            grains,
            steps,
            threads,
            integrator,
            json,
        } => bench::cmd_bench(grains, steps, threads, &integrator, json),
        Command::Validate { case, threads } => validate::cmd_validate(case.as_deref(), threads),
        Command::Render(args) => render::cmd_render(&args),
        Command::Photoelastic { action } => photoelastic::cmd_photoelastic(&action),
        Command::Experiment { action } => experiment::cmd_experiment(&action),
        Command::Compare(args) => compare::cmd_compare(&args),
        Command::Report(args) => report::cmd_report(&args),
        Command::Docs(args) => docs::cmd_docs(&args),
        Command::Rft { action } => rft::cmd_rft(&action),
    }
}
