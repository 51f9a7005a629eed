//! `regolith validate`: runs the analytic verification suite of regolith-verify, one case
//! group at a time, and prints its table.

use crate::progress;
use crate::CliError;
use std::time::Instant;

pub fn cmd_validate(case: Option<&str>, threads: Option<usize>) -> Result<(), CliError> {
    let names = regolith_verify::validate::case_names();
    let groups: Vec<&str> = match case {
        None => names.clone(),
        Some(c) if names.contains(&c) => vec![c],
        Some(c) => {
            return Err(CliError::Input(format!(
                "unknown validation case `{c}`; cases: {}",
                names.join(", ")
            )))
        }
    };
    let pool = crate::pool(threads)?;
    // One group at a time, with a line on stderr as each ends: the suite takes a while.
    let start = Instant::now();
    let mut checks = Vec::new();
    for (k, g) in groups.iter().enumerate() {
        let t0 = Instant::now();
        let got = pool
            .install(|| regolith_verify::validate::run(Some(g)))
            .unwrap_or_default();
        let failed = got.iter().filter(|c| !c.ok).count();
        errln!(
            "validate: [{}/{}] {g}: {} checks, {failed} failed in {} (elapsed {})",
            k + 1,
            groups.len(),
            got.len(),
            progress::clock(t0.elapsed().as_secs_f64()),
            progress::clock(start.elapsed().as_secs_f64())
        );
        checks.extend(got);
    }
    let w = checks
        .iter()
        .map(|c| c.case.len())
        .max()
        .unwrap_or(4)
        .max(4);
    outln!(
        "{:<w$}  {:>12}  {:>12}  {:>10}  {:>10}  {:<4}  note",
        "case",
        "expected",
        "measured",
        "error",
        "tolerance",
        "ok"
    );
    for c in &checks {
        outln!(
            "{:<w$}  {:>12.5e}  {:>12.5e}  {:>10.3e}  {:>10.3e}  {:<4}  {}",
            c.case,
            c.expected,
            c.measured,
            c.error,
            c.tolerance,
            if c.ok { "ok" } else { "FAIL" },
            c.note
        );
    }
    let failed = checks.iter().filter(|c| !c.ok).count();
    outln!("{} checks, {} failed", checks.len(), failed);
    if failed > 0 {
        return Err(CliError::Runtime(format!(
            "{failed} of {} validation checks failed",
            checks.len()
        )));
    }
    Ok(())
}
