//! The generated reference pages committed under docs/ (CLI reference, man pages, completions)
//! are what `regolith docs` makes from the code; a stale page fails with the command that
//! writes them again.

mod common;
use common::{regolith, scratch_in, stderr, stdout};
use std::fs;
use std::path::{Path, PathBuf};

fn docs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs")
}

#[test]
fn committed_pages_are_up_to_date() {
    let d = docs();
    let o = regolith(&["docs", "--check", "--out", d.to_str().unwrap()], &d);
    assert!(
        o.status.success(),
        "{}\nregenerate with: cargo run -p regolith-cli -- docs",
        stderr(&o)
    );
}

#[test]
fn a_changed_or_stale_page_is_named() {
    let dir = scratch_in("docs", "stale");
    let o = regolith(&["docs", "--out", "."], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("wrote "), "{}", stdout(&o));
    for page in [
        "src/cli.md",
        "man/regolith-run.1",
        "completions/regolith.bash",
    ] {
        let text = fs::read_to_string(dir.join(page)).unwrap();
        assert!(text.contains("threads"), "{page} lacks --threads");
    }
    let cli = fs::read_to_string(dir.join("src/cli.md")).unwrap();
    assert!(cli.contains("## <a id=\"regolith-photoelastic-render\"></a>"));
    assert!(regolith(&["docs", "--check", "--out", "."], &dir)
        .status
        .success());

    // One flag's help text changed by hand, and a man page of a command that does not exist.
    fs::write(
        dir.join("src/cli.md"),
        cli.replacen("Worker threads", "Threads", 1),
    )
    .unwrap();
    fs::write(dir.join("man/regolith-fly.1"), "").unwrap();
    let o = regolith(&["docs", "--check", "--out", "."], &dir);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("cli.md") && e.contains("regolith-fly.1"), "{e}");
    assert!(e.contains("regolith docs"), "{e}");

    // Writing again mends both.
    assert!(regolith(&["docs", "--out", "."], &dir).status.success());
    assert!(!dir.join("man/regolith-fly.1").exists());
    assert!(regolith(&["docs", "--check", "--out", "."], &dir)
        .status
        .success());
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn parse_only_accepts_good_and_refuses_bad_command_lines() {
    let dir = scratch_in("docs", "parse");
    let ok = regolith(
        &[
            "docs",
            "--parse",
            "run",
            "wheel",
            "--set",
            "duration=1",
            "-q",
        ],
        &dir,
    );
    assert!(ok.status.success(), "{}", stderr(&ok));
    let bad = regolith(&["docs", "--parse", "run", "--fly"], &dir);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("--fly"), "{}", stderr(&bad));
    let _ = fs::remove_dir_all(&dir);
}
