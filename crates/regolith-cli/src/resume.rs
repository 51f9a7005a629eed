//! `regolith run --resume DIR`: continues a run that was killed, from the last checkpoint in
//! its temporary directory (`output.checkpoint`, ARCHITECTURE.md "State files"). Everything
//! is checked before anything changes: a missing, truncated or corrupt checkpoint, one of
//! another format version or of another scenario exits with 2 and leaves the directory as it
//! was.

use crate::CliError;
use regolith_io::checkpoint::{scenario_difference, Checkpoint, CHECKPOINT_FILE};
use regolith_io::output::rundir::process_alive;
use regolith_io::output::RunDir;
use regolith_io::scenario::Scenario;
use std::path::{Path, PathBuf};

fn input(m: impl Into<String>) -> CliError {
    CliError::Input(m.into())
}

/// The process id of a temporary run directory `.NAME.tmp-PID` of `name`.
fn tmp_pid(file_name: &str, name: &str) -> Option<u32> {
    file_name
        .strip_prefix(&format!(".{name}.tmp-"))
        .and_then(|p| p.parse().ok())
}

/// The run directory to resume and its final name: `dir` itself when it is a temporary run
/// directory with a checkpoint, otherwise the newest checkpointed temporary directory of a
/// dead process beside `dir` (the `--out` of the killed run).
fn find(dir: &Path) -> Result<(PathBuf, PathBuf), CliError> {
    let shown = dir.display();
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let Some(name) = dir.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return Err(input(format!(
            "--resume = {shown}: must end in a directory name"
        )));
    };
    if dir.join(CHECKPOINT_FILE).is_file() {
        // A temporary directory named directly: `.NAME.tmp-PID`.
        let target = name
            .strip_prefix('.')
            .and_then(|n| n.rsplit_once(".tmp-"))
            .filter(|(_, pid)| pid.parse::<u32>().is_ok())
            .map(|(n, _)| parent.join(n));
        let Some(target) = target else {
            return Err(input(format!(
                "--resume = {shown}: holds a {CHECKPOINT_FILE} but is not a run's temporary \
                 directory (.NAME.tmp-PID); give the run's --out"
            )));
        };
        let pid = tmp_pid(&name, &target.file_name().unwrap().to_string_lossy());
        if let Some(pid) = pid.filter(|&p| p != std::process::id() && process_alive(p)) {
            return Err(input(format!(
                "--resume = {shown}: its run is still going (process {pid})"
            )));
        }
        return Ok((target, dir.to_path_buf()));
    }
    let mut found: Vec<(std::time::SystemTime, PathBuf)> = Vec::new();
    for e in std::fs::read_dir(&parent).into_iter().flatten().flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = tmp_pid(&n, &name) else {
            continue;
        };
        let ckpt = e.path().join(CHECKPOINT_FILE);
        let Ok(meta) = std::fs::metadata(&ckpt) else {
            continue;
        };
        if pid != std::process::id() && process_alive(pid) {
            return Err(input(format!(
                "--resume = {shown}: its run is still going (process {pid}, {})",
                e.path().display()
            )));
        }
        found.push((meta.modified().unwrap_or(std::time::UNIX_EPOCH), e.path()));
    }
    found.sort();
    match found.pop() {
        Some((_, tmp)) => Ok((dir.to_path_buf(), tmp)),
        None => Err(input(format!(
            "--resume = {shown}: no checkpoint to resume (no unfinished run .{name}.tmp-* \
             with a {CHECKPOINT_FILE} beside it; runs write one with output.checkpoint)"
        ))),
    }
}

/// Removes what a killed process was writing in `dir` and `dir/frames` (hidden temporary
/// files `.NAME.tmp-PID`): the resumed run writes them again.
fn remove_temporaries(dir: &Path) {
    for d in [dir.to_path_buf(), dir.join("frames")] {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if n.starts_with('.') && n.contains(".tmp-") && e.path().is_file() {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// `regolith run --resume DIR`.
pub fn cmd_resume(dir: &Path, threads: Option<usize>, quiet: bool) -> Result<(), CliError> {
    let (target, tmp) = find(dir)?;
    let file = tmp.join(CHECKPOINT_FILE);
    let shown = file.display().to_string();
    let bytes = std::fs::read(&file).map_err(|e| input(format!("{shown}: cannot read it: {e}")))?;
    let c = Checkpoint::decode(&bytes).map_err(|e| input(format!("{shown}: {e}")))?;
    let toml_path = tmp.join("scenario.toml");
    let text = std::fs::read_to_string(&toml_path)
        .map_err(|e| input(format!("{}: cannot read it: {e}", toml_path.display())))?;
    if let Some(d) = scenario_difference(&c.scenario, &text) {
        return Err(input(format!(
            "{shown}: belongs to another scenario than {}: {d} (checkpoint vs scenario.toml)",
            toml_path.display()
        )));
    }
    let scenario = Scenario::from_toml(&c.scenario, &shown, &[])
        .map_err(|e| input(format!("{shown}: its scenario: {e}")))?;
    if scenario.to_toml() != c.scenario {
        return Err(input(format!(
            "{shown}: its scenario resolves differently in this version of regolith: {}",
            scenario_difference(&c.scenario, &scenario.to_toml()).unwrap_or_default()
        )));
    }
    crate::outdir::check_run_out(&target)?;
    let pool = crate::pool(threads)?;
    let n = pool.current_num_threads();
    let report = pool.install(|| {
        let mut bed = scenario
            .prepare()
            .map_err(|e| CliError::Input(e.to_string()))?;
        bed.resume(&c.bed)
            .map_err(|e| input(format!("{shown}: {e}")))?;
        regolith_io::run::check_resume(&tmp, &c.outputs).map_err(input)?;
        remove_temporaries(&tmp);
        let rd = RunDir::adopt(&target, &tmp)
            .map_err(|e| CliError::Runtime(format!("cannot take over {}: {e}", tmp.display())))?;
        crate::run::continue_run(
            &scenario,
            &c.name,
            rd,
            bed,
            n,
            quiet,
            crate::run::Start::Resume(&c.outputs),
        )
    })?;
    crate::run::report_run(&c.name, &scenario, &report, n);
    Ok(())
}
