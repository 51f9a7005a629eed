//! A run directory written under a temporary sibling name and renamed into place at the end:
//! a failed or interrupted run leaves no result files under the final name.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Paths this process is writing and has not yet moved into place (run directories, a sweep's
/// lock): what [`discard_unfinished`] removes when the process is interrupted.
static UNFINISHED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn unfinished() -> MutexGuard<'static, Vec<PathBuf>> {
    UNFINISHED.lock().unwrap_or_else(|e| e.into_inner())
}

/// Remembers `path` as unfinished until [`forget_unfinished`]: an interrupt removes it.
pub fn track_unfinished(path: &Path) {
    unfinished().push(path.to_path_buf());
}

/// `path` is finished (committed) or already removed.
pub fn forget_unfinished(path: &Path) {
    unfinished().retain(|p| p != path);
}

/// Removes every unfinished path of this process, for a process about to exit on a signal
/// or a closed pipe, but keeps run directories that hold a checkpoint (`checkpoint.state`,
/// `regolith run --resume` continues them): it gives their final names. It keeps the registry
/// locked for good, so that a commit in progress completes first and none starts afterwards:
/// call it only right before exiting.
pub fn discard_unfinished() -> Vec<PathBuf> {
    let mut list = unfinished();
    let mut kept = Vec::new();
    for p in list.drain(..) {
        if p.join(crate::layout::CHECKPOINT_FILE).is_file() {
            kept.push(final_name(&p));
        } else {
            remove_path(&p);
        }
    }
    std::mem::forget(list);
    kept
}

/// The final name of the temporary path `.NAME.tmp-PID`.
fn final_name(tmp: &Path) -> PathBuf {
    let n = tmp
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = n
        .strip_prefix('.')
        .and_then(|n| n.rsplit_once(".tmp-"))
        .map_or(n.clone(), |(n, _)| n.to_string());
    tmp.with_file_name(name)
}

/// Removes a file or a directory tree; retried for a moment, because another thread of the
/// dying process may still be adding a frame to the directory.
fn remove_path(p: &Path) {
    for _ in 0..50 {
        let r = match fs::symlink_metadata(p) {
            Err(_) => return,
            Ok(m) if m.is_dir() => fs::remove_dir_all(p),
            Ok(_) => fs::remove_file(p),
        };
        if r.is_ok() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// Whether process `pid` is alive on this machine. Where that cannot be told (not Linux), it
/// is taken as alive, so nothing of a running process is ever removed.
pub fn process_alive(pid: u32) -> bool {
    if !cfg!(target_os = "linux") {
        return true;
    }
    pid == std::process::id() || Path::new("/proc").join(pid.to_string()).exists()
}

/// Removes what dead processes left of `name` in `parent`: hidden temporary directories or
/// files `.NAME.tmp-PID` whose process is gone, and the old copy a commit keeps for a moment
/// (`.NAME.old`, only when no live process has a temporary `NAME`). Other names, and the work
/// in progress of live processes, are left alone.
pub fn remove_stale(parent: &Path, name: &str) {
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    let tmp = format!(".{name}.tmp-");
    let old = format!(".{name}.old");
    let mut live_writer = false;
    let mut old_path = None;
    for e in entries.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        if n == old {
            old_path = Some(e.path());
            continue;
        }
        let Some(pid) = n.strip_prefix(&tmp).and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if pid == std::process::id() || !process_alive(pid) {
            remove_path(&e.path());
        } else {
            live_writer = true;
        }
    }
    if let (Some(p), false) = (old_path, live_writer) {
        remove_path(&p);
    }
}

/// Writes `bytes` to `path` through a temporary sibling file and a rename.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Writes `bytes` to `path` through a temporary sibling and a rename, without waiting for the
/// disk (frames: an interrupted run leaves no truncated file, and frequent frames stay cheap).
pub fn replace_file(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let result = fs::write(&tmp, bytes).and_then(|_| fs::rename(&tmp, path));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// A directory `regolith run` wrote: `scenario.toml` and a `summary.json` object with the
/// `scenario` key (a run writes both; a user's folder rarely has that JSON).
pub fn is_run_dir(dir: &Path) -> bool {
    dir.join("scenario.toml").is_file()
        && std::fs::read_to_string(dir.join("summary.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .is_some_and(|v| v.get("scenario").is_some_and(|s| s.is_string()))
}

/// Checks an output directory before anything is written: it may be missing, empty, or one
/// that `ours` recognises (a run directory, a sweep); a file, a symbolic link, a foreign
/// directory or a non-directory above it is refused. `Err` is why, for the caller to prefix
/// with the flag or argument it came from.
pub fn check_target(
    out: &Path,
    ours: fn(&Path) -> bool,
    kind: &str,
    verb: &str,
) -> Result<(), String> {
    if out.file_name().is_none() {
        return Err("must end in a directory name (not `.`, `..` or `/`)".into());
    }
    // The nearest existing folder above `out` must be a directory (links to one are fine).
    for above in out.ancestors().skip(1) {
        if above.as_os_str().is_empty() {
            break;
        }
        match fs::metadata(above) {
            Ok(m) if m.is_dir() => break,
            Ok(_) => {
                return Err(format!(
                    "`{}` exists and is not a directory",
                    above.display()
                ))
            }
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::NotFound | io::ErrorKind::NotADirectory
                ) => {}
            Err(e) => return Err(format!("cannot inspect `{}`: {e}", above.display())),
        }
    }
    let meta = match fs::symlink_metadata(out) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(format!("cannot inspect it: {e}")),
    };
    if meta.file_type().is_symlink() {
        return Err(
            "is a symbolic link; links are not followed or replaced (give its target or \
                    another path)"
                .into(),
        );
    }
    if !meta.is_dir() {
        return Err(
            "exists and is not a directory; it is left as it is (choose another --out)".into(),
        );
    }
    let empty = fs::read_dir(out)
        .map_err(|e| format!("cannot read it: {e}"))?
        .next()
        .is_none();
    if empty || ours(out) {
        return Ok(());
    }
    Err(format!(
        "exists and is not {kind}, so it is not {verb} (choose another --out or remove it)"
    ))
}

/// [`check_target`] for a run directory (replaced at the end of the run).
pub fn check_run_target(out: &Path) -> Result<(), String> {
    check_target(
        out,
        is_run_dir,
        "a regolith run directory (no scenario.toml and summary.json)",
        "replaced",
    )
}

/// A run directory being written. Files go to [`RunDir::path`] (a hidden sibling of the
/// target); [`RunDir::commit`] renames it to the target, replacing an older run there. Dropped
/// without a commit, it removes the temporary directory.
pub struct RunDir {
    target: PathBuf,
    tmp: PathBuf,
    committed: bool,
}

/// The last component of `target` and the folder it is in (`.` for a bare name).
fn name_and_parent(target: &Path) -> io::Result<(String, PathBuf)> {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{} is not a directory name", target.display()),
            )
        })?;
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((name, parent))
}

impl RunDir {
    /// Creates the temporary directory beside `target` (and `target`'s parents), after
    /// removing what dead processes left there ([`remove_stale`]).
    pub fn create(target: &Path) -> io::Result<RunDir> {
        let (name, parent) = name_and_parent(target)?;
        fs::create_dir_all(&parent)?;
        remove_stale(&parent, &name);
        let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        if tmp.exists() {
            fs::remove_dir_all(&tmp)?;
        }
        let mut list = unfinished();
        fs::create_dir(&tmp)?;
        list.push(tmp.clone());
        drop(list);
        Ok(RunDir {
            target: target.to_path_buf(),
            tmp,
            committed: false,
        })
    }

    /// Takes over `dir`, the temporary directory of a run of `target` that a dead process
    /// left (`regolith run --resume`): it is renamed to this process's temporary name and
    /// continues as if this process had created it.
    pub fn adopt(target: &Path, dir: &Path) -> io::Result<RunDir> {
        let (name, parent) = name_and_parent(target)?;
        let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        let mut list = unfinished();
        if tmp != dir {
            fs::rename(dir, &tmp)?;
        }
        list.push(tmp.clone());
        drop(list);
        Ok(RunDir {
            target: target.to_path_buf(),
            tmp,
            committed: false,
        })
    }

    /// Where files are written now.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// The final directory.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Moves the finished run into place. An existing directory there is replaced only once
    /// the new one is complete.
    pub fn commit(mut self) -> io::Result<PathBuf> {
        // Held through the renames: an interrupt waits for them instead of racing them.
        let mut list = unfinished();
        if self.target.exists() {
            let old = self.tmp.with_extension("old");
            if old.exists() {
                fs::remove_dir_all(&old)?;
            }
            fs::rename(&self.target, &old)?;
            fs::rename(&self.tmp, &self.target)?;
            let _ = fs::remove_dir_all(&old);
        } else {
            fs::rename(&self.tmp, &self.target)?;
        }
        list.retain(|p| p != &self.tmp);
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for RunDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.tmp);
            forget_unfinished(&self.tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncommitted_run_leaves_nothing_and_commit_replaces() {
        let base = std::env::temp_dir().join(format!("regolith-rundir-{}", std::process::id()));
        let target = base.join("run");
        {
            let d = RunDir::create(&target).unwrap();
            fs::write(d.path().join("a.csv"), "x").unwrap();
        }
        assert!(!target.exists());
        assert_eq!(fs::read_dir(&base).unwrap().count(), 0);
        for text in ["one", "two"] {
            let d = RunDir::create(&target).unwrap();
            atomic_write(&d.path().join("a.csv"), text.as_bytes()).unwrap();
            d.commit().unwrap();
        }
        assert_eq!(fs::read_to_string(target.join("a.csv")).unwrap(), "two");
        assert_eq!(fs::read_dir(&base).unwrap().count(), 1);
        fs::remove_dir_all(&base).unwrap();
    }
}
