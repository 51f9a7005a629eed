//! `regolith bench`: times the peer benchmark bed (regolith-verify builds it).

use crate::progress;
use crate::CliError;
use std::time::Instant;

pub fn cmd_bench(
    grains: usize,
    steps: u64,
    threads: Option<usize>,
    integrator: &str,
    json: bool,
) -> Result<(), CliError> {
    if grains == 0 || grains > 100_000_000 {
        return Err(CliError::Input(format!(
            "--grains = {grains}: allowed range [1, 1e8]"
        )));
    }
    if steps == 0 {
        return Err(CliError::Input(
            "--steps = 0: allowed range [1, 2^64) (a rate needs at least one step)".into(),
        ));
    }
    let Some(integ) = regolith_engine::Integrator::from_name(integrator) else {
        return Err(CliError::Input(format!(
            "--integrator = \"{integrator}\" is not known; valid: {}",
            regolith_engine::integrate::INTEGRATOR_NAMES.join(", ")
        )));
    };
    let side = ((grains as f64).sqrt().round() as usize).max(1);
    check_memory(side * side, available_memory())?;
    let pool = crate::pool(threads)?;
    let n_threads = pool.current_num_threads();
    let (state, seconds) = pool.install(|| -> Result<_, CliError> {
        let mut world = regolith_verify::bench::peer_bed(side, side, integ);
        // Like LAMMPS's loop time, the time leaves out the setup (the first list build).
        world
            .build_neighbors()
            .map_err(|e| CliError::Runtime(e.to_string()))?;
        let mut progress = progress::Progress::new(steps, false);
        let t0 = Instant::now();
        // In chunks, for the progress line; the same steps as one run(steps).
        let chunk = 100;
        let mut done = 0;
        while done < steps {
            let n = chunk.min(steps - done);
            world.run(n).map_err(|e| CliError::Runtime(e.to_string()))?;
            done += n;
            progress.update_now(done, world.time);
        }
        let seconds = t0.elapsed().as_secs_f64();
        progress.finish();
        Ok((regolith_verify::bench::bed_state(&world), seconds))
    })?;
    let n = side * side;
    let rate = n as f64 * steps as f64 / seconds.max(1e-12);
    if json {
        let v = serde_json::json!({
            "grains": n,
            "steps": steps,
            "threads": n_threads,
            "integrator": integrator,
            "seconds": seconds,
            "kinetic_energy": state.kinetic_energy,
            "ymax": state.ymax,
            "ymean": state.ymean,
            "grain_steps_per_second": rate,
        });
        outln!("{v}");
    } else {
        outln!("grains={n} ({side} x {side})");
        outln!("steps={steps}");
        outln!("threads={n_threads}");
        outln!("integrator={integrator}");
        outln!("seconds={seconds:.6}");
        outln!("kinetic_energy={:e}", state.kinetic_energy);
        outln!("ymax={:e}", state.ymax);
        outln!("ymean={:e}", state.ymean);
        outln!("grain_steps_per_second={rate:.6e}");
    }
    Ok(())
}

/// Refuses a benchmark bed of `grains` whose estimated memory
/// ([`regolith_verify::bench::BYTES_PER_GRAIN`]) exceeds `available` [bytes] (unknown: accepted).
fn check_memory(grains: usize, available: Option<u64>) -> Result<(), CliError> {
    let need = grains as f64 * regolith_verify::bench::BYTES_PER_GRAIN;
    let Some(have) = available else {
        return Ok(());
    };
    if need > have as f64 {
        let gib = |b: f64| b / (1u64 << 30) as f64;
        let most = (have as f64 / regolith_verify::bench::BYTES_PER_GRAIN) as u64;
        return Err(CliError::Input(format!(
            "--grains = {grains}: needs about {:.1} GiB of memory, and this machine has {:.1} GiB \
             available; allowed here: at most about {most} grains",
            gib(need),
            gib(have as f64)
        )));
    }
    Ok(())
}

/// Memory available for a new process [bytes] (`MemAvailable` of /proc/meminfo; `None` where
/// there is no such file).
fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_memory_check_refuses_what_does_not_fit() {
        let gib = 1u64 << 30;
        // 1e8 grains need about 42 GiB: refused with 24 GiB, accepted with 64 GiB.
        let e = check_memory(100_000_000, Some(24 * gib)).unwrap_err();
        let CliError::Input(m) = e else {
            panic!("not an input error")
        };
        assert!(
            m.contains("--grains = 100000000") && m.contains("GiB"),
            "{m}"
        );
        assert!(check_memory(100_000_000, Some(64 * gib)).is_ok());
        assert!(check_memory(10_000, Some(gib)).is_ok());
        assert!(check_memory(100_000_000, None).is_ok());
        assert!(available_memory().is_some_and(|b| b > 0) || !cfg!(target_os = "linux"));
    }
}
