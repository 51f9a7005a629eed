//! One writer per sweep directory: a sweep (or `--collect`) holds `.sweep.lock`, a shard
//! `.shard-I-of-N.lock`, each holding `pid host`. Two processes that would run or rewrite the
//! same cases refuse each other (exit 2, naming the holder) instead of deleting each other's
//! work: a whole sweep conflicts with any other lock, a shard with the whole sweep, with the
//! same shard and with shards of another count. A lock whose process is gone from this host
//! is stale and taken over; one from another host (a cluster node) cannot be checked and is
//! respected, with advice on removing it. Renders of a run directory take the same kind of
//! lock (`SweepLock::take_single`).

use crate::CliError;
use regolith_io::output::rundir::{forget_unfinished, process_alive, track_unfinished};
use regolith_io::sweep::Shard;
use std::fs;
use std::path::{Path, PathBuf};

/// A held lock; dropping it removes the file.
pub struct SweepLock {
    path: PathBuf,
}

/// Who holds a lock, as its file says.
struct Holder {
    pid: u32,
    host: String,
}

impl Holder {
    fn me() -> Holder {
        Holder {
            pid: std::process::id(),
            host: host_name(),
        }
    }

    fn parse(text: &str) -> Option<Holder> {
        let mut it = text.split_whitespace();
        let pid = it.next()?.parse().ok()?;
        let host = it.next().unwrap_or("").to_string();
        Some(Holder { pid, host })
    }

    /// Whether the holder is certainly gone: a process of this host that no longer runs.
    fn gone(&self) -> bool {
        self.host == host_name() && !process_alive(self.pid)
    }
}

/// This machine's name, as a cluster's nodes tell each other apart (empty where unknown).
fn host_name() -> String {
    fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| fs::read_to_string("/etc/hostname"))
        .map(|h| h.trim().to_string())
        .unwrap_or_default()
}

fn lock_name(shard: Option<Shard>) -> String {
    match shard {
        None => ".sweep.lock".into(),
        Some(s) => format!(".shard-{}-of-{}.lock", s.index, s.count),
    }
}

/// The shard (index from 1, count) a lock file name stands for; `None` for the whole sweep.
fn parse_lock_name(name: &str) -> Option<Option<(usize, usize)>> {
    if name == ".sweep.lock" {
        return Some(None);
    }
    let (i, n) = name
        .strip_prefix(".shard-")?
        .strip_suffix(".lock")?
        .split_once("-of-")?;
    let (i, n) = (i.parse::<usize>().ok()?, n.parse::<usize>().ok()?);
    (1..=n).contains(&i).then_some(Some((i, n)))
}

/// Whether two processes, each a whole sweep (`None`) or a shard, would touch the same cases.
fn overlap(a: Option<(usize, usize)>, b: Option<(usize, usize)>) -> bool {
    match (a, b) {
        (Some((i, n)), Some((j, m))) => n != m || i == j,
        _ => true,
    }
}

/// What the refusal says the holder is doing.
const SWEEPING: &str = "is writing this sweep";

impl SweepLock {
    /// Takes the lock of `out` (which exists) for the whole sweep or for `shard`.
    pub fn take(out: &Path, shard: Option<Shard>) -> Result<SweepLock, CliError> {
        let me = shard.map(|s| (s.index, s.count));
        let lock = Self::link(out, &lock_name(shard), SWEEPING)?;
        // Then the other processes' locks that cover the same cases.
        let io =
            |e: std::io::Error| CliError::Runtime(format!("cannot read {}: {e}", out.display()));
        for e in fs::read_dir(out).map_err(io)?.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let Some(other) = parse_lock_name(&name) else {
                continue;
            };
            if e.path() == lock.path || !overlap(me, other) {
                continue;
            }
            remove_if_stale(&e.path(), SWEEPING)?;
        }
        Ok(lock)
    }

    /// The one writer's lock `name` of the directory `dir` (which exists), for commands
    /// other than sweeps (renders of a run directory); `doing` completes the refusal's
    /// "regolith process N ..." (e.g. "is rendering this run directory").
    pub fn take_single(dir: &Path, name: &str, doing: &'static str) -> Result<SweepLock, CliError> {
        Self::link(dir, name, doing)
    }

    /// Creates the lock file `name` in `out` whole, or refuses naming its live holder.
    fn link(out: &Path, name: &str, doing: &'static str) -> Result<SweepLock, CliError> {
        let path = out.join(name);
        let Holder { pid, host } = Holder::me();
        let tmp = out.join(format!("{name}.tmp-{pid}"));
        let shown = path.display().to_string();
        let io =
            |e: std::io::Error| CliError::Runtime(format!("cannot write the lock {shown}: {e}"));
        fs::write(&tmp, format!("{pid} {host}\n")).map_err(io)?;
        // A hard link is created whole or not at all, and never over an existing file.
        let linked = loop {
            match fs::hard_link(&tmp, &path) {
                Ok(()) => break Ok(()),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    if let Err(e) = remove_if_stale(&path, doing) {
                        break Err(e);
                    }
                }
                Err(e) => break Err(io(e)),
            }
        };
        let _ = fs::remove_file(&tmp);
        linked?;
        track_unfinished(&path);
        Ok(SweepLock { path })
    }
}

/// Removes the lock `path` when its holder is gone; else the refusal naming the holder.
fn remove_if_stale(path: &Path, doing: &str) -> Result<(), CliError> {
    match fs::read_to_string(path)
        .ok()
        .and_then(|t| Holder::parse(&t))
    {
        Some(h) if h.gone() => {
            let _ = fs::remove_file(path);
            Ok(())
        }
        other => Err(held(path, other, doing)),
    }
}

/// The refusal when `path` is held (by `holder`, if its file could be read).
fn held(path: &Path, holder: Option<Holder>, doing: &str) -> CliError {
    let who = match holder {
        Some(h) if h.host.is_empty() || h.host == host_name() => {
            format!("regolith process {}", h.pid)
        }
        Some(h) => format!("regolith process {} on host {}", h.pid, h.host),
        None => "another regolith process".into(),
    };
    let dir = path.parent().unwrap_or(Path::new(".")).display();
    // A sweep's directory is its --out; a render's is the run directory it was given.
    let place = if doing == SWEEPING {
        format!("--out = {dir}")
    } else {
        dir.to_string()
    };
    CliError::Input(format!(
        "{place}: {who} {doing} (lock {}); wait for it to finish, or choose another \
         --out; if that process is gone, remove the lock file",
        path.display()
    ))
}

impl Drop for SweepLock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
        forget_unfinished(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lock_names_round_trip_and_overlaps_follow_the_cases() {
        let s = Shard { index: 2, count: 4 };
        assert_eq!(lock_name(Some(s)), ".shard-2-of-4.lock");
        assert_eq!(parse_lock_name(".shard-2-of-4.lock"), Some(Some((2, 4))));
        assert_eq!(parse_lock_name(".sweep.lock"), Some(None));
        assert_eq!(parse_lock_name(".shard-0-of-4.lock"), None);
        assert_eq!(parse_lock_name("summary.csv"), None);
        assert!(overlap(None, Some((0, 2))));
        assert!(overlap(Some((1, 4)), Some((1, 4))));
        assert!(!overlap(Some((1, 4)), Some((2, 4))));
        assert!(overlap(Some((1, 4)), Some((1, 2))));
    }
}
