//! `regolith run --check`: the checks of a run and its printed plan, nothing simulated.

use crate::CliError;
use regolith_io::scenario::Scenario;
use regolith_testbeds::testbed::TestBed;
use std::path::{Path, PathBuf};

/// `regolith run --check`: everything a run does before its first step (the scenario loaded
/// and checked, its test bed built, `--out` and `--threads` checked), then the plan printed;
/// nothing is simulated or written.
pub fn check(
    arg: &str,
    out: Option<PathBuf>,
    threads: Option<usize>,
    sets: &[String],
) -> Result<(), CliError> {
    let (scenario, name) = super::load(arg, sets)?;
    let out = out.unwrap_or_else(|| Path::new("runs").join(&name));
    crate::outdir::check_run_out(&out)?;
    crate::outdir::check_threads(threads)?;
    let mut bed = scenario
        .prepare()
        .map_err(|e| CliError::Input(e.to_string()))?;
    for w in bed.warnings() {
        errln!("warning: {w}");
    }
    print_plan(&scenario, &name, &out, bed.as_mut());
    Ok(())
}

/// The plan of a checked run: what it would build, how long, and what it would write.
fn print_plan(scenario: &Scenario, name: &str, out: &Path, bed: &mut dyn TestBed) {
    let spec = &scenario.spec;
    outln!(
        "{name}: {} scenario, checked; nothing was run",
        spec.scenario
    );
    // Some kinds build their world, and so know their size, only when the run starts.
    if let Some(grains) = bed.world_mut().map(|w| w.grain_count()) {
        outln!("  grains          {grains}");
    }
    outln!("  dt              {} s", spec.dt);
    if let Some(steps) = bed.total_steps() {
        outln!("  steps           {steps}");
    }
    outln!("  run directory   {}", out.display());
    outln!("  timeseries.csv  {}", bed.columns().join(","));
    let observers: Vec<&str> = scenario.observers().iter().map(|(n, _)| *n).collect();
    if !observers.is_empty() {
        outln!(
            "  observers       {} (their columns follow)",
            observers.join(", ")
        );
    }
    if let Some(every) = scenario.frame_every() {
        outln!(
            "  frames          every {} steps ({} s) as {}",
            every,
            spec.output.frames,
            spec.output.frame_formats.join(", ")
        );
    }
    let mut extras = Vec::new();
    if spec.output.render {
        extras.push("pictures (output.render)");
    }
    if spec.output.photoelastic {
        extras.push("photoelastic pictures (output.photoelastic)");
    }
    if !extras.is_empty() {
        outln!("  at the end      {}", extras.join(", "));
    }
    outln!("resolved scenario (the run's scenario.toml):");
    out!("{}", scenario.to_toml());
}
