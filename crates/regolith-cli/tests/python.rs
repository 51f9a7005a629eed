//! The Python package (`crates/regolith-py`): this test installs it as the README says
//! (`pip install ./crates/regolith-py`) into a virtual environment it makes once under
//! `~/.cache/regolith/pyvenv` (numpy, pytest, mypy and matplotlib from PyPI), then runs its
//! pytest suite against this build's `regolith` binary and checks the type stubs with
//! `mypy.stubtest`. `REGOLITH_PYTHON` names another Python to use.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn run(cmd: &mut Command) -> Output {
    let o = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot start {cmd:?}: {e} (python3 is needed)"));
    assert!(o.status.success(), "{cmd:?} failed:\n{}", text(&o));
    o
}

const PACKAGES: [&str; 4] = ["numpy", "pytest", "mypy", "matplotlib"];

/// A Python with the test dependencies, made once.
fn python() -> PathBuf {
    if let Ok(p) = std::env::var("REGOLITH_PYTHON") {
        return PathBuf::from(p);
    }
    let home = std::env::var("HOME").unwrap_or_else(|_| "/tmp".into());
    let venv = Path::new(&home).join(".cache/regolith/pyvenv");
    let python = venv.join("bin/python");
    let ready = |py: &Path| {
        Command::new(py)
            .args(["-c", "import numpy, pytest, mypy, matplotlib"])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if ready(&python) {
        return python;
    }
    // A half-made environment (an interrupted install) is made again from scratch.
    let _ = std::fs::remove_dir_all(&venv);
    run(Command::new("python3").arg("-m").arg("venv").arg(&venv));
    run(Command::new(&python)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
        ])
        .args(PACKAGES));
    assert!(
        ready(&python),
        "{} still lacks {PACKAGES:?}",
        python.display()
    );
    python
}

#[test]
fn the_python_package_installs_passes_its_tests_and_matches_its_stubs() {
    let py = python();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let package = root.join("crates/regolith-py");
    run(Command::new(&py)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
        ])
        .args(["--force-reinstall", "--no-deps"])
        .arg(&package));
    let tests = run(Command::new(&py)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(package.join("tests"))
        .env("REGOLITH_BIN", env!("CARGO_BIN_EXE_regolith")));
    let out = text(&tests);
    println!("{out}");
    assert!(out.contains(" passed"), "{out}");
    // Outside the source tree, so that the installed package is the one checked.
    let stubs = run(Command::new(&py)
        .args(["-m", "mypy.stubtest", "regolith"])
        .current_dir(std::env::temp_dir()));
    assert!(text(&stubs).contains("Success"), "{}", text(&stubs));
}
