//! Progress of a run on stderr: a bar with rate and ETA on a terminal, a plain line every few
//! seconds otherwise (logs, CI), nothing with `--quiet`.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Progress reporter of one run.
pub struct Progress {
    enabled: bool,
    tty: bool,
    total: u64,
    start: Instant,
    last: Instant,
    drawn: bool,
}

impl Progress {
    /// A reporter for `total` steps.
    pub fn new(total: u64, quiet: bool) -> Self {
        let now = Instant::now();
        Progress {
            enabled: !quiet,
            tty: std::io::stderr().is_terminal(),
            total,
            start: now,
            last: now,
            drawn: false,
        }
    }

    /// Reports that `step` steps are done at simulated time `t` [s].
    pub fn update(&mut self, step: u64, t: f64) {
        if !step.is_multiple_of(16) && step != self.total {
            return;
        }
        self.update_now(step, t);
    }

    /// As [`Progress::update`], for callers that report every few hundred steps anyway.
    pub fn update_now(&mut self, step: u64, t: f64) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        let every = if self.tty {
            Duration::from_millis(100)
        } else {
            Duration::from_secs(5)
        };
        if now - self.last < every {
            return;
        }
        self.last = now;
        let elapsed = (now - self.start).as_secs_f64();
        let frac = if self.total > 0 {
            step as f64 / self.total as f64
        } else {
            1.0
        };
        let rate = step as f64 / elapsed.max(1e-9);
        let eta = (self.total - step.min(self.total)) as f64 / rate.max(1e-9);
        if self.tty {
            let width = 30;
            let filled = ((frac * width as f64) as usize).min(width);
            errpart!(
                "\r\x1b[2K[{}{}] {:5.1}%  t = {:.3} s  {:.3e} steps/s  ETA {}",
                "#".repeat(filled),
                "-".repeat(width - filled),
                100.0 * frac,
                t,
                rate,
                clock(eta)
            );
            self.drawn = true;
        } else {
            errln!(
                "progress: {:5.1}% (step {step} of {}, t = {t:.3} s), {:.3e} steps/s, ETA {}",
                100.0 * frac,
                self.total,
                rate,
                clock(eta)
            );
        }
    }

    /// Clears the bar.
    pub fn finish(&mut self) {
        if self.drawn {
            errpart!("\r\x1b[2K");
            self.drawn = false;
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}

/// Seconds as `1h02m03s`, `2m03s` or `3.0s`.
pub fn clock(s: f64) -> String {
    if !s.is_finite() {
        return "?".into();
    }
    let t = s.round() as u64;
    if t >= 3600 {
        format!("{}h{:02}m{:02}s", t / 3600, t / 60 % 60, t % 60)
    } else if t >= 60 {
        format!("{}m{:02}s", t / 60, t % 60)
    } else {
        format!("{s:.1}s")
    }
}
