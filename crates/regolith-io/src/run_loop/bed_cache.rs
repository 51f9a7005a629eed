//! Settled beds shared between runs (ARCHITECTURE.md "Shared settled beds"): a bed whose
//! settled state another run can start from bit for bit ([`TestBed::settled_free_keys`])
//! stores that state under the hash of every scenario key that shapes it, and a later run
//! of the same bed starts from it instead of settling anew.
//!
//! An entry is a sealed state file (the engine's envelope with its checksum) holding the key
//! text, so that a corrupt file, a file of another format and a hash collision all read as
//! a miss. Entries are written through a temporary file of a name no other writer uses and
//! a rename: two runs that settle the same bed at once leave one whole entry.

use crate::scenario::Scenario;
use regolith_engine::state::{self, StateError, StateReader, StateWriter};
use regolith_testbeds::testbed::TestBed;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The environment variable that moves the cache: beds go to `$REGOLITH_CACHE/beds`.
pub const CACHE_ENV: &str = "REGOLITH_CACHE";

/// The folder of cached beds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BedCache {
    dir: PathBuf,
}

/// One bed's place in the cache.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    /// The entry's file.
    pub path: PathBuf,
    /// Every key that shapes the bed, one `KEY = VALUE` a line (the regolith and state
    /// format versions first).
    key: String,
}

impl BedCache {
    /// A cache in `dir` (created when the first entry is written).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        BedCache { dir: dir.into() }
    }

    /// The user's cache: `$REGOLITH_CACHE/beds`, else `$XDG_CACHE_HOME/regolith/beds`, else
    /// `~/.cache/regolith/beds`; `None` without any of these variables.
    pub fn user() -> Option<Self> {
        let var = |k: &str| {
            std::env::var_os(k)
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
        };
        let root = var(CACHE_ENV)
            .or_else(|| var("XDG_CACHE_HOME").map(|d| d.join("regolith")))
            .or_else(|| var("HOME").map(|d| d.join(".cache").join("regolith")))?;
        Some(BedCache::new(root.join("beds")))
    }

    /// The folder of entries.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The entry of `scenario`'s bed, when the run may share it: the bed offers its settled
    /// state, `output.bed_cache` is not false, the run starts from no other state and
    /// nothing watches its settle phase (frames, added observers, states at a time).
    pub fn entry(&self, scenario: &Scenario, bed: &dyn TestBed) -> Option<Entry> {
        let free = bed.settled_free_keys()?;
        let spec = &scenario.spec;
        let out = &spec.output;
        let watched = scenario.frame_every().is_some()
            || !out.observers.is_empty()
            || out
                .save_state
                .iter()
                .any(|s| !matches!(s.as_str(), "settled" | "end"));
        if out.bed_cache == Some(false) || spec.start_from.is_some() || watched {
            return None;
        }
        let key = bed_key(&scenario.to_toml(), free);
        let name = format!(
            "{}-{:016x}.bed",
            scenario.kind.name(),
            fnv1a(key.as_bytes())
        );
        Some(Entry {
            path: self.dir.join(name),
            key,
        })
    }
}

/// The key text of a resolved scenario: its versions, then every `KEY = VALUE` but the
/// `free` ones (names, or prefixes ending in `.`).
fn bed_key(resolved: &str, free: &[&str]) -> String {
    let is_free = |k: &str| {
        free.iter()
            .any(|f| k == *f || (f.ends_with('.') && k.starts_with(f)))
    };
    let mut key = format!(
        "regolith = {}\nstate_format = {}\n",
        env!("CARGO_PKG_VERSION"),
        state::FORMAT_VERSION
    );
    for (k, v) in crate::checkpoint::flat_keys(resolved) {
        if !is_free(&k) {
            key.push_str(&format!("{k} = {v}\n"));
        }
    }
    key
}

/// 64-bit FNV-1a: a stable hash (file names must not change between builds).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

impl Entry {
    /// The cached settled state: `Ok(None)` when there is none, an error naming the file
    /// when it cannot be used (corrupt, of another format or of another bed).
    pub fn load(&self) -> Result<Option<Vec<u8>>, String> {
        let bytes = match std::fs::read(&self.path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(self.unusable(&e.to_string())),
        };
        self.decode(&bytes)
            .map(Some)
            .map_err(|e| self.unusable(&e.0))
    }

    fn decode(&self, file: &[u8]) -> Result<Vec<u8>, StateError> {
        let mut r = StateReader::new(state::open(file)?);
        r.tag("settled bed")?;
        if r.str()? != self.key {
            return Err(StateError("it holds another bed".into()));
        }
        let bed = r.bytes()?.to_vec();
        r.finish()?;
        Ok(bed)
    }

    /// The warning for an entry that cannot be used, `why`.
    pub fn unusable(&self, why: &str) -> String {
        format!(
            "the cached bed {} is not usable ({why}); settling anew",
            self.path.display()
        )
    }

    /// Stores `bed_state` (the bed's settled state) as this entry.
    pub fn store(&self, bed_state: &[u8]) -> std::io::Result<()> {
        let mut w = StateWriter::new();
        w.tag("settled bed");
        w.str(&self.key);
        w.bytes(bed_state);
        let bytes = state::seal(&w.into_bytes());
        if let Some(dir) = self.path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        // A name of this process and this call alone: sweep jobs are threads of one process.
        static COUNT: AtomicU64 = AtomicU64::new(0);
        let tmp = self.path.with_extension(format!(
            "tmp-{}-{}",
            std::process::id(),
            COUNT.fetch_add(1, Ordering::Relaxed)
        ));
        let result = std::fs::write(&tmp, &bytes).and_then(|_| std::fs::rename(&tmp, &self.path));
        if result.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(dir: &Path, key: &str) -> Entry {
        Entry {
            path: dir.join("wheel-0.bed"),
            key: key.into(),
        }
    }

    fn scratch(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("regolith-bed-cache-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn an_entry_round_trips_and_refuses_another_bed_or_a_damaged_file() {
        let dir = scratch("entry");
        let e = entry(&dir, "bed.seed = 1\n");
        assert_eq!(e.load(), Ok(None));
        e.store(&[1, 2, 3]).unwrap();
        assert_eq!(e.load(), Ok(Some(vec![1, 2, 3])));
        let other = entry(&dir, "bed.seed = 2\n");
        assert!(other.load().unwrap_err().contains("another bed"));
        let mut bytes = std::fs::read(&e.path).unwrap();
        let n = bytes.len();
        bytes[n / 2] ^= 0xff;
        std::fs::write(&e.path, &bytes).unwrap();
        let msg = e.load().unwrap_err();
        assert!(
            msg.contains("not usable") && msg.contains("settling anew"),
            "{msg}"
        );
        std::fs::write(&e.path, b"junk").unwrap();
        assert!(e.load().is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_key_leaves_out_the_free_keys_only() {
        let text = "dt = 0.0001\nduration = 4.5\n[bed]\nseed = 1\n[control]\nslip = 0.2\n";
        let free = ["duration", "control."];
        let k = bed_key(text, &free);
        assert!(
            k.contains("dt = 0.0001\n") && k.contains("bed.seed = 1\n"),
            "{k}"
        );
        assert!(!k.contains("duration") && !k.contains("slip"), "{k}");
        let other = bed_key(&text.replace("slip = 0.2", "slip = 0.4"), &free);
        assert_eq!(k, other);
        let seed = bed_key(&text.replace("seed = 1", "seed = 2"), &free);
        assert_ne!(fnv1a(k.as_bytes()), fnv1a(seed.as_bytes()));
    }
}
