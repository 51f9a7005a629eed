//! The layers of regolith-io (lib.rs) depend one way only: scenario <- run_loop <- studies,
//! and experiment analysis uses only the scenario layer. Read from the sources: a path
//! `crate::<module>` into a layer a file may not use fails, naming the file and line. Test
//! code (from a file's `#[cfg(test)]` on, and the `tests.rs` modules) may use any layer.

use std::path::{Path, PathBuf};

/// The layer of a top-level module or of one of its old paths (lib.rs re-exports).
fn layer_of(module: &str) -> Option<&'static str> {
    Some(match module {
        "scenario" => "scenario",
        "run_loop" | "run" | "output" | "checkpoint" | "session" | "bed_cache" => "run_loop",
        "studies" | "sweep" | "calibrate" => "studies",
        "experiment" => "experiment",
        _ => return None,
    })
}

/// The layers a file of `layer` may use.
fn allowed(layer: &str) -> &'static [&'static str] {
    match layer {
        "scenario" => &["scenario"],
        "experiment" => &["experiment", "scenario"],
        "run_loop" => &["run_loop", "scenario"],
        "studies" => &["studies", "run_loop", "scenario", "experiment"],
        other => panic!("no layer {other}"),
    }
}

/// Every reference of `text` (a file of `layer`) into a layer it may not use, as
/// `line N: crate::module`. Comments and test code are left out.
fn violations(layer: &str, text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.trim_start();
        if code.starts_with("#[cfg(test)]") {
            break;
        }
        if code.starts_with("//") {
            continue;
        }
        for (at, _) in code.match_indices("crate::") {
            let rest = &code[at + "crate::".len()..];
            let module: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            // `regolith_io::crate::` does not exist; `some_crate::x` is not ours.
            let before = code[..at].chars().last();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            match layer_of(&module) {
                Some(l) if !allowed(layer).contains(&l) => {
                    out.push(format!("line {}: crate::{module}", n + 1))
                }
                _ => {}
            }
        }
    }
    out
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn the_checker_finds_a_reference_upwards_and_ignores_comments_and_tests() {
    assert_eq!(
        violations("scenario", "use crate::run::FrameSpec;\n"),
        ["line 1: crate::run"]
    );
    assert_eq!(
        violations("experiment", "let x = crate::sweep::Case::new();"),
        ["line 1: crate::sweep"]
    );
    assert_eq!(
        violations("run_loop", "use crate::studies::calibrate;"),
        ["line 1: crate::studies"]
    );
    assert!(violations(
        "studies",
        "use crate::run::execute;\nuse crate::experiment::x;"
    )
    .is_empty());
    assert!(violations(
        "scenario",
        "/// see [`crate::run`]\nuse crate::scenario::Kind;"
    )
    .is_empty());
    assert!(violations("scenario", "#[cfg(test)]\nmod tests { use crate::run::x; }").is_empty());
}

#[test]
fn every_layer_uses_only_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut bad = Vec::new();
    let mut checked = 0;
    for layer in ["scenario", "run_loop", "studies", "experiment"] {
        let mut files = Vec::new();
        rust_files(&src.join(layer), &mut files);
        assert!(!files.is_empty(), "no sources under src/{layer}");
        for f in files {
            // Test modules of their own file.
            if f.file_name()
                .is_some_and(|n| n == "tests.rs" || n == "key_tests.rs")
            {
                continue;
            }
            let text = std::fs::read_to_string(&f).unwrap();
            checked += 1;
            for v in violations(layer, &text) {
                bad.push(format!("{} {v}", f.strip_prefix(&src).unwrap().display()));
            }
        }
    }
    assert!(checked > 40, "only {checked} files read");
    assert!(
        bad.is_empty(),
        "references against the layers (lib.rs):\n{}",
        bad.join("\n")
    );
}
