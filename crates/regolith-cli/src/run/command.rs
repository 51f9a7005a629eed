//! `regolith run SCENARIO`: loads the scenario, checks `--out`, runs it on the worker pool
//! and prints what the run reports.

use crate::CliError;
use regolith_io::bed_cache::BedCache;
use regolith_io::scenario::{builtin, Scenario};
use std::path::{Path, PathBuf};

/// Loads a scenario file or built-in; returns it with its name.
pub fn load(arg: &str, sets: &[String]) -> Result<(Scenario, String), CliError> {
    let path = Path::new(arg);
    let looks_like_file = path.exists() || arg.ends_with(".toml") || arg.contains('/');
    if looks_like_file {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Input(format!("cannot read scenario file {arg}: {e}")))?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into());
        let s =
            Scenario::from_toml(&text, arg, sets).map_err(|e| CliError::Input(e.to_string()))?;
        Ok((s, name))
    } else if builtin::text(arg).is_some() {
        let s = Scenario::builtin(arg, sets).map_err(|e| CliError::Input(e.to_string()))?;
        Ok((s, arg.to_string()))
    } else {
        Err(CliError::Input(format!(
            "`{arg}` is neither a scenario file nor a built-in scenario (built-ins: {})",
            builtin::names().join(", ")
        )))
    }
}

pub fn cmd_run(
    arg: &str,
    out: Option<PathBuf>,
    threads: Option<usize>,
    sets: &[String],
    quiet: bool,
    bed_cache: bool,
) -> Result<(), CliError> {
    let (scenario, name) = load(arg, sets)?;
    let cache = bed_cache.then(BedCache::user).flatten();
    let out = out.unwrap_or_else(|| Path::new("runs").join(&name));
    // Before the run: a bad --out fails now, not after minutes of simulation.
    crate::outdir::check_run_out(&out)?;
    let pool = crate::pool(threads)?;
    let n = pool.current_num_threads();
    let report =
        pool.install(|| super::execute(&scenario, &name, &out, n, quiet, cache.as_ref()))?;
    report_run(&name, &scenario, &report, n);
    Ok(())
}

/// The lines `regolith run` prints about a finished run of `n` threads.
pub fn report_run(name: &str, scenario: &Scenario, report: &super::RunReport, n: usize) {
    let get = |k: &str| {
        report
            .summary
            .get(k)
            .and_then(|v| v.as_f64())
            .unwrap_or(0.0)
    };
    // Only the scenarios whose summary has it report the final kinetic energy.
    let energy = match report
        .summary
        .get("kinetic_energy")
        .and_then(|v| v.as_f64())
    {
        Some(e) => format!("; final kinetic energy {e:.4e} J"),
        None => String::new(),
    };
    outln!(
        "{name}: {} grains, {} steps, {} s simulated in {} ({:.3e} grain-steps/s on {n} \
         thread{}){energy}",
        get("grains"),
        get("steps"),
        // Rounded: a sum of steps prints as 0.060000000000000005 otherwise.
        (get("sim_time") * 1e9).round() / 1e9,
        crate::progress::clock(get("wall_seconds")),
        get("grain_steps_per_second"),
        if n == 1 { "" } else { "s" },
    );
    if scenario.kind.spec().own_summary {
        print_summary_table(&report.summary);
    }
    outln!("wrote {}", report.dir.display());
}

/// The kind's own figures of `summary.json` as a two-column table (bookkeeping keys left out).
fn print_summary_table(summary: &serde_json::Map<String, serde_json::Value>) {
    const BOOKKEEPING: [&str; 12] = [
        "scenario",
        "name",
        "grains",
        "steps",
        "sim_time",
        "wall_seconds",
        "threads",
        "dt",
        "critical_dt",
        "grain_steps_per_second",
        "filter_window",
        "filter_order",
    ];
    outln!("{:<28} {:>14}", "metric", "value");
    for (k, v) in summary {
        if BOOKKEEPING.contains(&k.as_str()) {
            continue;
        }
        if let Some(x) = v.as_f64() {
            outln!("{k:<28} {x:>14.6}");
        } else if let Some(b) = v.as_bool() {
            outln!("{k:<28} {b:>14}");
        }
    }
}
