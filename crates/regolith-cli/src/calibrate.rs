//! `regolith calibrate` and `regolith optimize` (README.md "Calibration and design
//! optimisation"): the loop around regolith-io `calibrate`. Each generation is written as a
//! sweep file `gen-NNN/sweep.toml` and run by `regolith sweep`'s machinery (jobs, locks,
//! resume of finished cases, shards), then scored; `state.json` is saved after each
//! generation, so a killed calibration continues where it stopped with the same bits.
//! `--shard I/N` runs one slice of the current generation and stops; `--collect` scores the
//! generation the shards ran, saves the state and writes the outputs.

use crate::sweep::{self, SweepArgs};
use crate::CliError;
use clap::Args;
use regolith_io::calibrate::loss::{score, RunScore};
use regolith_io::calibrate::plan::{Command, Goal, Plan};
use regolith_io::calibrate::profile::{profiles, Profile, Verdict};
use regolith_io::calibrate::{sweep_toml, Generation, State};
use regolith_io::experiment::series::Series;
use regolith_io::output::atomic_write;
use regolith_io::scenario::Scenario;
use regolith_io::sweep::{Shard, SweepSpec};
use regolith_viz::calibrate_plot as plot;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `regolith calibrate` and `regolith optimize`.
#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// Plan file: base, seeds, [[parameter]], [[target]] or [objective], [method], [stop].
    pub file: PathBuf,
    /// Output directory (default: calibrations/<file name>); an existing one is resumed.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Runs at a time; they share the threads.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Threads of all jobs together, 1 to 1024 (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only the I-th of N slices of the current generation's runs, then stop.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Run nothing: score the generation that the shards ran, save the state, write outputs.
    #[arg(long, conflicts_with = "shard")]
    pub collect: bool,
    /// No progress output.
    #[arg(long, short)]
    pub quiet: bool,
}

fn rt(what: &str, path: &Path, e: impl std::fmt::Display) -> CliError {
    CliError::Runtime(format!("cannot {what} {}: {e}", path.display()))
}

/// The plan, its text, the base (as the generated sweep files name it) and the base's text.
struct Loaded {
    plan: Plan,
    /// The plan file's name in messages.
    origin: String,
    text: String,
    base_ref: String,
    base_text: String,
    base_origin: String,
}

/// A plan's errors, a line each, prefixed with the plan file where they name a key.
fn plan_errors(origin: &str, e: &regolith_io::scenario::ScenarioErrors) -> CliError {
    let lines: Vec<String> =
        e.0.iter()
            .map(|x| {
                if x.key.is_empty() {
                    x.to_string()
                } else {
                    format!("{origin}: {x}")
                }
            })
            .collect();
    CliError::Input(lines.join("\n"))
}

fn load(args: &CalibrateArgs, command: Command) -> Result<Loaded, CliError> {
    let origin = args.file.display().to_string();
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| CliError::Input(format!("cannot read plan file {origin}: {e}")))?;
    let dir = args
        .file
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let plan =
        Plan::from_toml(&text, &origin, dir, command).map_err(|e| plan_errors(&origin, &e))?;
    let (base_text, base_origin) = sweep::base_text(&plan.base, dir)?;
    // A file base is named by its absolute path in the generated sweep files.
    let base_ref = if regolith_io::scenario::builtin::text(&plan.base).is_some()
        && !dir.join(&plan.base).is_file()
    {
        plan.base.clone()
    } else {
        std::fs::canonicalize(dir.join(&plan.base))
            .map_err(|e| rt("resolve", &dir.join(&plan.base), e))?
            .display()
            .to_string()
    };
    let loaded = Loaded {
        plan,
        origin: origin.clone(),
        text,
        base_ref,
        base_text,
        base_origin,
    };
    // Every corner value of every parameter must make a valid scenario: a bound outside a
    // key's allowed range fails here, before any run.
    let mut figures = None;
    for u in [0.0, 1.0] {
        let values: Vec<f64> = loaded.plan.parameters.iter().map(|p| p.value(u)).collect();
        let (keys, observers) = scenario(&loaded, &values, loaded.plan.seeds[0])
            .and_then(|s| {
                let bed = s.prepare().map_err(|e| e.to_string())?;
                Ok((bed.summary_keys(), s.spec.output.observers.clone()))
            })
            .map_err(|e| CliError::Input(format!("{origin}: at the bounds: {e}")))?;
        figures.get_or_insert((keys, observers));
    }
    // Every summary figure the plan names exists, before any run.
    if let Some((keys, observers)) = figures {
        loaded
            .plan
            .check_figures(&keys, &observers)
            .map_err(|e| plan_errors(&origin, &e))?;
    }
    Ok(loaded)
}

/// The resolved scenario of a candidate on one seed.
fn scenario(l: &Loaded, values: &[f64], seed: i64) -> Result<Scenario, String> {
    let mut sets: Vec<String> = l.plan.set.iter().map(|(k, v)| format!("{k}={v}")).collect();
    for (p, &v) in l.plan.parameters.iter().zip(values) {
        sets.push(format!("{}={}", p.key, p.toml(v)));
    }
    sets.push(format!("{}={seed}", l.plan.seed_key));
    Scenario::from_toml(&l.base_text, &l.base_origin, &sets)
        .map_err(|e| e.to_string().replace('\n', "; "))
}

fn save_state(out: &Path, state: &State) -> Result<(), CliError> {
    let path = out.join("state.json");
    let text = serde_json::to_string_pretty(state).map_err(|e| rt("encode", &path, e))?;
    atomic_write(&path, text.as_bytes()).map_err(|e| rt("write", &path, e))
}

fn load_state(out: &Path, l: &Loaded) -> Result<State, CliError> {
    let path = out.join("state.json");
    if !path.is_file() {
        return Ok(State::new(&l.plan, &l.text));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| rt("read", &path, e))?;
    let state: State = serde_json::from_str(&text).map_err(|e| {
        CliError::Input(format!("{}: not a calibration state: {e}", path.display()))
    })?;
    if state.plan_text != l.text {
        return Err(CliError::Input(format!(
            "--out = {}: its calibration was made from another version of {}; give a new \
             --out (or restore the plan file)",
            out.display(),
            l.origin
        )));
    }
    state.check(&l.plan).map_err(|m| {
        CliError::Input(format!(
            "{}: not a calibration state of this plan: {m}; give a new --out",
            path.display()
        ))
    })?;
    Ok(state)
}

/// Scores of a finished generation, `[point][seed]`, read from its case directories.
fn read_scores(l: &Loaded, g: &Generation, gen_dir: &Path) -> Result<Vec<Vec<RunScore>>, CliError> {
    let sweep_file = gen_dir.join("sweep.toml");
    let text = std::fs::read_to_string(&sweep_file).map_err(|e| rt("read", &sweep_file, e))?;
    let spec = SweepSpec::from_toml(&text, &sweep_file.display().to_string())
        .map_err(|e| CliError::Runtime(e.to_string()))?;
    let cases = spec.cases().map_err(|e| CliError::Runtime(e.to_string()))?;
    let seeds = l.plan.seeds.len();
    let needs_series = matches!(&l.plan.goal, Goal::Fit(t) if t.iter().any(|t|
        matches!(t.measure, regolith_io::calibrate::plan::Measure::Series { .. })));
    let mut out = Vec::with_capacity(g.points.len());
    for p in 0..g.points.len() {
        let mut row = Vec::with_capacity(seeds);
        for s in 0..seeds {
            let case = &cases[p * seeds + s];
            let dir = gen_dir.join("cases").join(&case.name);
            let sum_path = dir.join("summary.json");
            let text = std::fs::read_to_string(&sum_path).map_err(|_| {
                CliError::Runtime(format!(
                    "generation {}: case {} is not finished; run the missing shards, or the \
                     calibration without --collect",
                    g.index + 1,
                    dir.display()
                ))
            })?;
            let summary = match serde_json::from_str(&text) {
                Ok(serde_json::Value::Object(m)) => m,
                _ => return Err(rt("parse", &sum_path, "not a JSON object")),
            };
            let series = if needs_series {
                let ts = dir.join("timeseries.csv");
                let t = std::fs::read_to_string(&ts).map_err(|e| rt("read", &ts, e))?;
                Some(Series::parse(&ts.display().to_string(), &t).map_err(CliError::Runtime)?)
            } else {
                None
            };
            let sc = score(&l.plan.goal, &summary, series.as_ref())
                .map_err(|e| CliError::Input(format!("{}: {e}", dir.display())))?;
            row.push(sc);
        }
        out.push(row);
    }
    Ok(out)
}

/// The sweep of a generation: writes its file (unchanged if present) and runs it through
/// `regolith sweep` (`collect`: only rebuilds its summary).
fn run_generation(
    l: &Loaded,
    g: &Generation,
    gen_dir: &Path,
    args: &CalibrateArgs,
) -> Result<(), CliError> {
    std::fs::create_dir_all(gen_dir).map_err(|e| rt("create", gen_dir, e))?;
    let file = gen_dir.join("sweep.toml");
    let text = sweep_toml(&l.plan, &l.base_ref, &g.points);
    if std::fs::read_to_string(&file).ok().as_deref() != Some(text.as_str()) {
        atomic_write(&file, text.as_bytes()).map_err(|e| rt("write", &file, e))?;
    }
    sweep::cmd_sweep(&SweepArgs {
        file,
        out: Some(gen_dir.to_path_buf()),
        jobs: args.jobs,
        threads: args.threads,
        shard: args.shard.clone(),
        collect: args.collect,
        list: false,
        quiet: true,
        no_bed_cache: false,
    })
}

/// Writes history.csv, best.toml, the plots and report.txt; returns the report.
fn write_outputs(l: &Loaded, state: &State, out: &Path) -> Result<String, CliError> {
    let p = out.join("history.csv");
    atomic_write(&p, state.history_csv(&l.plan).as_bytes()).map_err(|e| rt("write", &p, e))?;
    let Some(best) = state.best() else {
        return Ok("no evaluation yet".into());
    };
    let best_scn = scenario(l, &best.values, l.plan.seeds[0]).map_err(CliError::Runtime)?;
    let p = out.join("best.toml");
    atomic_write(&p, best_scn.to_toml().as_bytes()).map_err(|e| rt("write", &p, e))?;
    let axis = Axis::of(&l.plan.goal);
    let profs = profiles(&l.plan, state);
    write_plots(l, state, &axis, &profs, out)?;
    let r = report(l, state, best, &axis, &profs, out);
    let p = out.join("report.txt");
    atomic_write(&p, r.as_bytes()).map_err(|e| rt("write", &p, e))?;
    Ok(r)
}

/// What the plots and the report show of an evaluation: log10 of the loss (calibrate) or
/// the objective (optimize, NaN where infeasible).
struct Axis<'a> {
    fit: bool,
    /// The figure's name: `loss` or the objective's key.
    what: &'a str,
    /// -1 where the objective is maximised (the loss is its negative).
    sign: f64,
}

impl<'a> Axis<'a> {
    fn of(goal: &'a Goal) -> Self {
        match goal {
            Goal::Fit(_) => Axis {
                fit: true,
                what: "loss",
                sign: 1.0,
            },
            Goal::Design(o, _) => Axis {
                fit: false,
                what: o.key.as_str(),
                sign: if o.maximise { -1.0 } else { 1.0 },
            },
        }
    }

    fn shown(&self, e: &regolith_io::calibrate::Eval) -> f64 {
        match self.fit {
            true => e.loss.max(1e-300).log10(),
            false if e.violation > 0.0 => f64::NAN,
            false => self.sign * e.loss,
        }
    }

    /// A loss of a profile's envelope as shown.
    fn loss(&self, v: f64) -> f64 {
        match self.fit {
            // f64::max drops a NaN: an empty slice stays a gap.
            _ if v.is_nan() => f64::NAN,
            true => v.max(1e-300).log10(),
            false => self.sign * v,
        }
    }

    fn label(&self) -> String {
        match self.fit {
            true => "log10 loss".to_string(),
            false => self.what.replace('_', " "),
        }
    }
}

/// convergence.png (each evaluation and the best so far) and profile.png (each parameter's
/// evaluations and profile envelope).
fn write_plots(
    l: &Loaded,
    state: &State,
    axis: &Axis,
    profs: &[Profile],
    out: &Path,
) -> Result<(), CliError> {
    let values: Vec<f64> = state.history.iter().map(|e| axis.shown(e)).collect();
    let mut best_so_far = Vec::with_capacity(values.len());
    let mut b: Option<&regolith_io::calibrate::Eval> = None;
    for e in &state.history {
        if b.is_none_or(|x| regolith_io::calibrate::better(e, x).is_lt()) {
            b = Some(e);
        }
        best_so_far.push(b.map_or(f64::NAN, |x| {
            if x.violation > 0.0 {
                f64::NAN
            } else {
                axis.shown(x)
            }
        }));
    }
    let title = format!(
        "{}: {} evaluations, {} runs",
        l.plan.base,
        state.history.len(),
        state.runs
    );
    let ylabel = axis.label();
    let png = plot::convergence(&title, &ylabel, &values, &best_so_far)
        .png()
        .map_err(|e| rt("encode", &out.join("convergence.png"), e))?;
    let p = out.join("convergence.png");
    atomic_write(&p, &png).map_err(|e| rt("write", &p, e))?;
    let ok: Vec<_> = state
        .history
        .iter()
        .filter(|e| e.violation == 0.0)
        .collect();
    let panels: Vec<plot::ProfilePanel> = profs
        .iter()
        .enumerate()
        .map(|(i, pr)| {
            let verdict = match &pr.verdict {
                Verdict::Identified => "identified",
                Verdict::NotIdentifiable => "NOT identifiable",
                Verdict::Undetermined(_) => "undetermined",
            };
            plot::ProfilePanel {
                xlabel: format!("{} ({verdict})", pr.key),
                x: ok.iter().map(|e| e.values[i]).collect(),
                y: ok.iter().map(|e| axis.shown(e)).collect(),
                envelope: (
                    pr.points.iter().map(|q| q.0).collect(),
                    pr.points.iter().map(|q| axis.loss(q.1)).collect(),
                ),
            }
        })
        .collect();
    let png = plot::profiles("loss profiles", &ylabel, &panels)
        .png()
        .map_err(|e| rt("encode", &out.join("profile.png"), e))?;
    let p = out.join("profile.png");
    atomic_write(&p, &png).map_err(|e| rt("write", &p, e))
}

/// report.txt: the best evaluation, its run, the budget used, the screening and (calibrate)
/// each parameter's identifiability.
fn report(
    l: &Loaded,
    state: &State,
    best: &regolith_io::calibrate::Eval,
    axis: &Axis,
    profs: &[Profile],
    out: &Path,
) -> String {
    let (what, sign) = (axis.what, axis.sign);
    let mut r = String::new();
    let _ = writeln!(
        r,
        "best {what} {:.6e} (seed-to-seed standard error {:.2e}{}) at generation {}, candidate {}:",
        sign * best.loss,
        best.noise,
        if best.violation > 0.0 {
            format!("; INFEASIBLE, violation {:.3e}", best.violation)
        } else {
            String::new()
        },
        best.generation + 1,
        best.candidate + 1
    );
    for (p, v) in l.plan.parameters.iter().zip(&best.values) {
        let _ = writeln!(r, "  {} = {v}", p.key);
    }
    if let Some(dir) = best_case(l, best, out) {
        let _ = writeln!(r, "its run (seed {}): {}", l.plan.seeds[0], dir.display());
        if let Goal::Design(o, cons) = &l.plan.goal {
            let text = std::fs::read_to_string(dir.join("summary.json")).unwrap_or_default();
            let sum: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
            for key in std::iter::once(&o.key).chain(cons.iter().map(|c| &c.key)) {
                let _ = writeln!(
                    r,
                    "  {key} = {}",
                    sum.get(key).unwrap_or(&serde_json::Value::Null)
                );
            }
        }
    }
    let _ = writeln!(
        r,
        "evaluations {}, runs {} of the budget of {}, generations {}",
        state.history.len(),
        state.runs,
        l.plan.stop.budget,
        state.generation
    );
    if let Some(why) = &state.stopped {
        let _ = writeln!(r, "stopped: {why}");
    }
    if let Some(sens) = &state.sensitivity {
        let n = l.plan.method.screening;
        let _ = writeln!(
            r,
            "Sobol screening ({n} base samples): first-order S, total ST{}",
            if n < 16 {
                " (fewer than 16 samples: rough; such a design mainly spreads the first points)"
            } else {
                ""
            }
        );
        for (p, (s1, st)) in l.plan.parameters.iter().zip(sens) {
            let _ = writeln!(r, "  {}: S = {s1:.3}, ST = {st:.3}", p.key);
        }
    }
    if matches!(l.plan.goal, Goal::Fit(_)) {
        let _ = writeln!(
            r,
            "identifiability (profile rise against 3 x the standard error of a mean loss):"
        );
        for pr in profs {
            let v = match &pr.verdict {
                Verdict::Identified => format!(
                    "identified: the profile rises {:.3e} > 3 x {:.3e}",
                    pr.rise, pr.noise
                ),
                Verdict::NotIdentifiable => format!(
                    "NOT IDENTIFIABLE: the profile rises only {:.3e} <= 3 x {:.3e} (seed-to-seed \
                     noise); its best value is not a finding",
                    pr.rise, pr.noise
                ),
                Verdict::Undetermined(why) => format!("undetermined: {why}"),
            };
            let _ = writeln!(r, "  {}: {v}", pr.key);
        }
    }
    r
}

/// The case directory of `best` on the first seed, found by its values in its generation's
/// sweep file.
fn best_case(l: &Loaded, best: &regolith_io::calibrate::Eval, out: &Path) -> Option<PathBuf> {
    let gen_dir = out.join(format!("gen-{:03}", best.generation + 1));
    let text = std::fs::read_to_string(gen_dir.join("sweep.toml")).ok()?;
    let spec = SweepSpec::from_toml(&text, "sweep.toml").ok()?;
    let seed = l.plan.seeds[0] as f64;
    let case = spec.cases().ok()?.into_iter().find(|c| {
        let nums: Vec<f64> = c
            .values
            .iter()
            .filter_map(|(_, v)| regolith_io::sweep::value_number(v))
            .collect();
        nums.len() == best.values.len() + 1
            && nums[..best.values.len()] == best.values[..]
            && nums[best.values.len()] == seed
    })?;
    Some(gen_dir.join("cases").join(case.name))
}

/// `regolith calibrate` (`Command::Calibrate`) and `regolith optimize`.
pub fn cmd_calibrate(args: &CalibrateArgs, command: Command) -> Result<(), CliError> {
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(|e| CliError::Input(e.to_string()))?;
    if args.jobs == 0 {
        return Err(CliError::Input(
            "--jobs = 0: allowed 1 or more runs at a time".into(),
        ));
    }
    crate::outdir::check_threads(args.threads)?;
    let l = load(args, command)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .file
            .file_stem()
            .map_or("calibration".into(), |s| s.to_string_lossy().into_owned());
        Path::new("calibrations").join(stem)
    });
    crate::outdir::check_calibrate_out(&out)?;
    let mut state = load_state(&out, &l)?;
    std::fs::create_dir_all(&out).map_err(|e| rt("create", &out, e))?;
    let _lock = sweep::lock::SweepLock::take(&out, shard)?;
    let plan_copy = out.join("plan.toml");
    if shard.is_none() && std::fs::read_to_string(&plan_copy).ok().as_deref() != Some(&l.text) {
        atomic_write(&plan_copy, l.text.as_bytes()).map_err(|e| rt("write", &plan_copy, e))?;
    }
    loop {
        let g = match state.next(&l.plan) {
            Ok(g) => g,
            Err(why) => {
                if shard.is_some() {
                    outln!("nothing to run: the calibration has stopped ({why})");
                    return Ok(());
                }
                if state.stopped.is_none() {
                    state.stopped = Some(why);
                    save_state(&out, &state)?;
                }
                break;
            }
        };
        let gen_dir = out.join(format!("gen-{:03}", g.index + 1));
        if !args.quiet {
            errln!(
                "generation {} ({}): {} candidates, {} runs; {} of {} runs done",
                g.index + 1,
                g.phase.name(),
                g.units.len(),
                g.runs(&l.plan),
                state.runs,
                l.plan.stop.budget
            );
        }
        run_generation(&l, &g, &gen_dir, args)?;
        if let Some(s) = shard {
            outln!(
                "shard {s} of generation {} done; once every shard has finished: regolith {} {} \
                 --out {} --collect",
                g.index + 1,
                match command {
                    Command::Calibrate => "calibrate",
                    Command::Optimize => "optimize",
                },
                args.file.display(),
                out.display()
            );
            return Ok(());
        }
        let scores = read_scores(&l, &g, &gen_dir)?;
        state.tell(&l.plan, g, &scores);
        save_state(&out, &state)?;
        let report = write_outputs(&l, &state, &out)?;
        if !args.quiet {
            errln!("  {}", report.lines().next().unwrap_or(""));
        }
        if args.collect {
            outln!(
                "generation {} scored; state saved in {}",
                state.generation,
                out.display()
            );
            return Ok(());
        }
    }
    let report = write_outputs(&l, &state, &out)?;
    outln!("{}", report.trim_end());
    if l.plan.surrogate.is_some() {
        confirm_on_dem(&l, &state, &out, args.threads)?;
    }
    outln!("wrote {}", out.display());
    Ok(())
}

/// The second stage of a plan on the RFT surrogate (`model = "rft"`): the best candidate
/// run again with the DEM into `OUT/best_dem`, its score (and a design's objective and
/// constraint figures) beside the surrogate's, appended to `report.txt`.
fn confirm_on_dem(
    l: &Loaded,
    state: &State,
    out: &Path,
    threads: Option<usize>,
) -> Result<(), CliError> {
    let Some(best) = state.best() else {
        return Ok(());
    };
    let scn = scenario(l, &best.values, l.plan.seeds[0]).map_err(CliError::Runtime)?;
    let dir = out.join("best_dem");
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = crate::pool(Some(threads))?;
    let run = pool.install(|| crate::run::execute(&scn, "best_dem", &dir, threads, true, None))?;
    let series = if matches!(l.plan.goal, Goal::Fit(_)) {
        let ts = run.dir.join("timeseries.csv");
        let t = std::fs::read_to_string(&ts).map_err(|e| rt("read", &ts, e))?;
        Some(Series::parse(&ts.display().to_string(), &t).map_err(CliError::Runtime)?)
    } else {
        None
    };
    let dem = score(&l.plan.goal, &run.summary, series.as_ref())
        .map_err(|e| CliError::Runtime(format!("{}: {e}", run.dir.display())))?;
    let mut line = format!(
        "best candidate on the DEM ({}): loss {:.6} (RFT: {:.6}), constraint violation {:.3} \
         (RFT: {:.3})\n",
        run.dir.display(),
        dem.loss,
        best.loss,
        dem.violation,
        best.violation
    );
    line.push_str(&design_figures(l, best, out, &run.dir));
    let p = out.join("report.txt");
    let mut text = std::fs::read_to_string(&p).unwrap_or_default();
    text.push_str(&line);
    atomic_write(&p, text.as_bytes()).map_err(|e| rt("write", &p, e))?;
    outln!("{}", line.trim_end());
    Ok(())
}

/// A design's objective and constraint figures of the DEM run in `dem`, one line each, beside
/// those of the surrogate's best candidate (empty for a fit).
fn design_figures(
    l: &Loaded,
    best: &regolith_io::calibrate::Eval,
    out: &Path,
    dem: &Path,
) -> String {
    let Goal::Design(o, cons) = &l.plan.goal else {
        return String::new();
    };
    let read = |dir: &Path| -> serde_json::Value {
        let text = std::fs::read_to_string(dir.join("summary.json")).unwrap_or_default();
        serde_json::from_str(&text).unwrap_or_default()
    };
    let rft = best_case(l, best, out)
        .map(|d| read(&d))
        .unwrap_or_default();
    let on_dem = read(dem);
    let mut lines = String::new();
    for key in std::iter::once(&o.key).chain(cons.iter().map(|c| &c.key)) {
        let at = |v: &serde_json::Value| v.get(key).cloned().unwrap_or_default();
        let _ = writeln!(lines, "  {key} = {} (RFT: {})", at(&on_dem), at(&rft));
    }
    lines
}
