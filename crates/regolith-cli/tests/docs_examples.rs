//! Every shell example of README.md and the guide (`docs/src/`) runs, and every relative link
//! and image path of them resolves (docs/src/contributing-docs.md says the conventions).
//!
//! A fenced block whose info string starts with `sh` or `bash` is a shell example. Its other
//! words choose how it runs:
//! - nothing: in full, with the tests' `regolith` first on the PATH;
//! - `check`: `regolith run` as `regolith run --check`, `regolith sweep` as `--list`,
//!   `regolith scenario` in full, and any other regolith command only parsed (`regolith docs
//!   --parse`): for runs too long for a test;
//! - `norun`: not at all (installing, the test suite itself, cluster jobs).
//!
//! The blocks of one page run in order in one scratch directory that holds links to the
//! repository's `studies/`, `bench/`, `crates/` and `docs/`, so a page may use what its earlier
//! blocks wrote.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository's root (two levels above this crate).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// README.md, ARCHITECTURE.md and every Markdown page under docs/src, sorted.
fn pages() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "md") {
                out.push(p);
            }
        }
    }
    let mut v = vec![root().join("README.md"), root().join("ARCHITECTURE.md")];
    walk(&root().join("docs/src"), &mut v);
    v.sort();
    v
}

/// How a shell example runs.
#[derive(Debug, PartialEq, Clone, Copy)]
enum Mode {
    Full,
    Check,
    NoRun,
}

/// One fenced shell block: its first line number (1-based), mode and text.
#[derive(Debug)]
struct Example {
    line: usize,
    mode: Mode,
    text: String,
}

/// The shell blocks of `md`; other fenced blocks are skipped.
fn examples(md: &str) -> Vec<Example> {
    let mut out = Vec::new();
    let mut open: Option<(usize, Option<Mode>, String)> = None;
    for (k, line) in md.lines().enumerate() {
        let t = line.trim_start();
        if let Some(info) = t.strip_prefix("```") {
            match open.take() {
                None => {
                    let mut words = info.split_whitespace();
                    let shell = matches!(words.next(), Some("sh" | "bash"));
                    let rest: Vec<&str> = words.collect();
                    let mode = shell.then(|| {
                        if rest.contains(&"norun") {
                            Mode::NoRun
                        } else if rest.contains(&"check") {
                            Mode::Check
                        } else {
                            Mode::Full
                        }
                    });
                    open = Some((k + 1, mode, String::new()));
                }
                Some((line, Some(mode), text)) => out.push(Example { line, mode, text }),
                Some((_, None, _)) => {}
            }
        } else if let Some((_, _, text)) = open.as_mut() {
            text.push_str(line);
            text.push('\n');
        }
    }
    out
}

/// The shell functions of `check` mode (see the module's comment).
const CHECK_PRELUDE: &str = r#"
regolith() {
  case "$1" in
    run)
      case " $* " in
        *" --check "*) command regolith "$@" > /dev/null ;;
        *) command regolith run --check "${@:2}" > /dev/null ;;
      esac ;;
    scenario) command regolith "$@" ;;
    sweep)
      case " $* " in
        *" --collect "*) command regolith docs --parse "$@" ;;
        *) command regolith sweep "${@:2}" --list > /dev/null ;;
      esac ;;
    *) command regolith docs --parse "$@" ;;
  esac
}
"#;

/// A page's scratch directory with the repository's folders linked in.
fn scratch(page: &Path) -> PathBuf {
    let name = page.file_stem().unwrap().to_string_lossy().into_owned();
    let d = std::env::temp_dir().join(format!("regolith-docs-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    for sub in ["studies", "bench", "crates", "docs"] {
        std::os::unix::fs::symlink(root().join(sub), d.join(sub)).unwrap();
    }
    d
}

/// Runs one example in `dir`; the error names the page and line.
fn run(page: &Path, ex: &Example, dir: &Path) -> Result<(), String> {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_regolith"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let prelude = if ex.mode == Mode::Check {
        CHECK_PRELUDE
    } else {
        ""
    };
    let script = format!("set -euo pipefail\n{prelude}\n{}", ex.text);
    let o = Command::new("bash")
        .args(["-c", &script])
        .current_dir(dir)
        .env("PATH", path)
        .env(
            "REGOLITH_CACHE",
            std::env::temp_dir().join(format!("regolith-test-cache-{}", std::process::id())),
        )
        .output()
        .expect("bash runs");
    if o.status.success() {
        return Ok(());
    }
    let tail = |b: &[u8]| {
        let s = String::from_utf8_lossy(b).into_owned();
        let lines: Vec<&str> = s.lines().collect();
        lines[lines.len().saturating_sub(15)..].join("\n")
    };
    Err(format!(
        "{}:{} ({:?}) failed with {}:\n{}\n--- stdout:\n{}\n--- stderr:\n{}",
        page.display(),
        ex.line,
        ex.mode,
        o.status,
        ex.text,
        tail(&o.stdout),
        tail(&o.stderr)
    ))
}

#[test]
fn every_shell_example_runs() {
    let mut failures = Vec::new();
    let mut ran = 0;
    for page in pages() {
        let md = fs::read_to_string(&page).unwrap();
        let todo: Vec<Example> = examples(&md)
            .into_iter()
            .filter(|e| e.mode != Mode::NoRun)
            .collect();
        if todo.is_empty() || page.ends_with("ARCHITECTURE.md") {
            continue;
        }
        let dir = scratch(&page);
        for ex in &todo {
            ran += 1;
            if let Err(e) = run(&page, ex, &dir) {
                failures.push(e);
                break; // later blocks of the page may need what this one makes
            }
        }
        let _ = fs::remove_dir_all(&dir);
    }
    assert!(ran >= 10, "only {ran} shell examples found");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The README keeps the test command in a shell block (CI and newcomers copy it from there).
#[test]
fn readme_names_the_test_command() {
    let md = fs::read_to_string(root().join("README.md")).unwrap();
    assert!(examples(&md).iter().any(|e| e
        .text
        .lines()
        .any(|l| l.trim().starts_with("cargo test --profile ci --workspace"))));
}

/// The relative targets of Markdown links and images (`[t](path)`, `![a](path)`,
/// `<img src="path">`) outside code, without their `#anchor`.
fn links(md: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut fenced = false;
    for (k, line) in md.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // Inline code may show link syntax as text.
        let text: String = line
            .split('`')
            .enumerate()
            .filter(|(i, _)| i % 2 == 0)
            .map(|(_, s)| s)
            .collect();
        let mut targets: Vec<&str> = text.split("](").skip(1).collect();
        targets.extend(text.split("src=\"").skip(1));
        for t in targets {
            let end = t.find([')', '"', ' ']).unwrap_or(t.len());
            let target = &t[..end];
            let target = target.split('#').next().unwrap_or("");
            if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            out.push((k + 1, target.to_string()));
        }
    }
    out
}

#[test]
fn every_relative_link_resolves() {
    let mut broken = Vec::new();
    let mut seen = 0;
    for page in pages() {
        let md = fs::read_to_string(&page).unwrap();
        for (line, target) in links(&md) {
            seen += 1;
            if !page.parent().unwrap().join(&target).exists() {
                broken.push(format!("{}:{line}: {target}", page.display()));
            }
        }
    }
    assert!(seen >= 20, "only {seen} links found");
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn the_parsers_find_what_they_should() {
    let md = "text [a](x.md#h) `[b](no.md)` ![p](img/p.png)\n```sh check\nregolith run\n```\n\
              ```toml\nk = 1\n```\n```sh norun\ncargo test\n```\n<img src=\"h.png\" alt=\"\">\n";
    let ex = examples(md);
    assert_eq!(ex.len(), 2);
    assert_eq!((ex[0].line, ex[0].mode), (2, Mode::Check));
    assert_eq!(ex[0].text, "regolith run\n");
    assert_eq!(ex[1].mode, Mode::NoRun);
    let l: Vec<String> = links(md).into_iter().map(|(_, t)| t).collect();
    assert_eq!(l, ["x.md", "img/p.png", "h.png"]);
}
