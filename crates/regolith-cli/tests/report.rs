//! `regolith report` pages in a real browser: headless Chromium (Debian's `chromium`, installed
//! with apt-get when missing; `REGOLITH_CHROMIUM` names another) driven by `puppeteer-core`
//! from npm, installed once under `~/.cache/regolith/browser` (`tests/report/page.js` opens a
//! page and evaluates an expression in it). The runs are short built-ins with a few frames.

mod common;

use common::{regolith, scratch_in, stderr, stdout};
use serde_json::Value;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const PUPPETEER: &str = "puppeteer-core@26.3.0";

fn ok(cmd: &mut Command) -> std::process::Output {
    let o = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot start {cmd:?}: {e}"));
    assert!(
        o.status.success(),
        "{cmd:?} failed:\n{}{}",
        stdout(&o),
        stderr(&o)
    );
    o
}

fn works(program: &str, arg: &str) -> bool {
    Command::new(program)
        .arg(arg)
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Installs Debian `packages` when `probe --version` fails (the suite runs as root on CI).
fn apt_install(probe: &str, packages: &[&str]) {
    if works(probe, "--version") {
        return;
    }
    ok(Command::new("apt-get").arg("update").arg("-qq"));
    ok(Command::new("apt-get")
        .args(["install", "-y", "-qq", "--no-install-recommends"])
        .args(packages)
        .env("DEBIAN_FRONTEND", "noninteractive"));
}

/// The browser and the driver's folder, made ready once per test binary.
fn browser() -> &'static (PathBuf, PathBuf) {
    static READY: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    READY.get_or_init(|| {
        let chromium = match std::env::var("REGOLITH_CHROMIUM") {
            Ok(p) => PathBuf::from(p),
            Err(_) => {
                apt_install("chromium", &["chromium"]);
                PathBuf::from("chromium")
            }
        };
        let chromium = which(&chromium);
        apt_install("node", &["nodejs", "npm"]);
        let home = std::env::var("HOME").unwrap_or_else(|_| "/tmp".into());
        let dir = Path::new(&home).join(".cache/regolith/browser");
        let pkg = dir.join("node_modules/puppeteer-core/package.json");
        let want = PUPPETEER.rsplit('@').next().unwrap();
        let have = fs::read_to_string(&pkg).unwrap_or_default();
        if !have.contains(&format!("\"version\": \"{want}\"")) {
            fs::create_dir_all(&dir).unwrap();
            ok(Command::new("npm")
                .args(["install", "--no-audit", "--no-fund", "--silent", "--prefix"])
                .arg(&dir)
                .arg(PUPPETEER));
        }
        (chromium, dir)
    })
}

/// The absolute path of a program on the PATH.
fn which(p: &Path) -> PathBuf {
    if p.is_absolute() {
        return p.to_path_buf();
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .map(|d| d.join(p))
        .find(|c| c.is_file())
        .unwrap_or_else(|| panic!("{} is not on the PATH", p.display()))
}

/// Opens `page` and returns (errors, value of the async function body `expr`).
fn open(page: &Path, expr: &str) -> (Vec<String>, Value) {
    let (chromium, dir) = browser();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/report/page.js");
    let o = ok(Command::new("node")
        .arg(script)
        .arg(chromium)
        .arg(page.canonicalize().unwrap())
        .arg(expr)
        .env("NODE_PATH", dir.join("node_modules")));
    let line = stdout(&o);
    let v: Value = serde_json::from_str(line.trim())
        .unwrap_or_else(|e| panic!("page.js printed {line:?}: {e}\n{}", stderr(&o)));
    let errors = v["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_str().unwrap().to_string())
        .collect();
    (errors, v["value"].clone())
}

/// A short wheel run (settle and drive, 6 frames) that writes its page at the end.
fn wheel_run(dir: &Path) -> PathBuf {
    let run = dir.join("wheel");
    let o = regolith(
        &[
            "run",
            "wheel",
            "-q",
            "--out",
            run.to_str().unwrap(),
            "--set",
            "settle_time=0.05",
            "--set",
            "duration=0.1",
            "--set",
            "output.frames=0.03",
            "--set",
            "output.report=true",
        ],
        dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    run
}

/// The columns of a CSV file of numbers.
fn csv_columns(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols = vec![Vec::new(); names.len()];
    for l in lines {
        for (k, v) in l.split(',').enumerate() {
            cols[k].push(v.parse::<f64>().unwrap());
        }
    }
    (names, cols)
}

#[test]
fn a_run_page_holds_its_numbers_and_the_slider_moves_the_frames() {
    let dir = scratch_in("report", "run");
    let run = wheel_run(&dir);
    let page = run.join("report.html");
    assert!(page.is_file(), "output.report = true writes report.html");
    let (names, cols) = csv_columns(&run.join("timeseries.csv"));
    let (_, times) = csv_columns(&run.join("frame_times.csv"));
    let frames = times[0].len();
    assert!(frames >= 4, "{frames} frames");
    let k = frames - 2;
    let (errors, v) = open(
        &page,
        &format!(
            "const R = window.regolithReport;
             const plots = {{}};
             for (const [k, u] of Object.entries(R.plots)) plots[k] = u.data;
             const s = document.querySelector('[data-control=frame]');
             s.value = {k}; s.dispatchEvent(new Event('input'));
             const c = document.getElementById('anim-canvas');
             const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
             let painted = 0;
             for (let i = 3; i < px.length; i += 4) if (px[i] > 0) painted++;
             return {{ready: R.ready, plots, frame: R.frame, drawn: R.drawnFrame,
               time: R.frameTime, painted, label: document.querySelector('[data-frame-label]').textContent,
               summary: document.querySelectorAll('[data-table=summary] tr').length,
               problems: document.querySelectorAll('.problem').length}};"
        ),
    );
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(v["ready"], true);
    assert_eq!(v["problems"], 0, "{v}");
    assert!(v["summary"].as_u64().unwrap() > 5);
    // Every column but t is a plot of exactly the run's numbers, against t.
    for (name, col) in names.iter().zip(&cols).filter(|(n, _)| *n != "t") {
        let d = &v["plots"][name];
        assert!(d.is_array(), "no plot of {name}");
        let back = |s: usize| -> Vec<f64> {
            d[s].as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap_or(f64::NAN))
                .collect()
        };
        assert_eq!(back(0), cols[0], "t of {name}");
        let y = back(1);
        assert_eq!(y.len(), col.len());
        for (a, b) in y.iter().zip(col) {
            assert!(a == b || a.is_nan() && b.is_nan(), "{name}: {a} != {b}");
        }
    }
    // The slider shows the chosen frame: its index, its time, its pixels.
    assert_eq!(v["frame"], k as u64);
    assert_eq!(v["drawn"], k as u64);
    assert_eq!(v["time"]["t"].as_f64().unwrap(), times[1][k]);
    assert!(v["painted"].as_u64().unwrap() > 1000, "{}", v["painted"]);
    let label = v["label"].as_str().unwrap();
    assert!(
        label.starts_with(&format!("frame {} of {frames}", k + 1)),
        "{label}"
    );
    fs::remove_dir_all(&dir).ok();
}

#[test]
fn missing_and_damaged_files_are_named_on_the_page() {
    let dir = scratch_in("report", "damaged");
    let run = wheel_run(&dir);
    fs::remove_file(run.join("summary.json")).unwrap();
    fs::write(run.join("timeseries.csv"), "t,x\n0.1,2\n0.2\n").unwrap();
    let mut frames: Vec<PathBuf> = fs::read_dir(run.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "vtp"))
        .collect();
    frames.sort();
    fs::write(&frames[1], b"<VTKFile>not a frame").unwrap();
    let o = regolith(&["report", run.to_str().unwrap()], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning: report: summary.json: is missing"),
        "{err}"
    );
    assert!(
        err.contains("timeseries.csv: line 3: 1 fields, expected 2"),
        "{err}"
    );
    let (errors, v) = open(
        &run.join("report.html"),
        "return {problems: [...document.querySelectorAll('.problem')].map(e => e.textContent),
                 canvas: !!document.getElementById('anim-canvas'),
                 frames: document.querySelector('[data-control=frame]').max};",
    );
    assert!(errors.is_empty(), "{errors:?}");
    let problems: Vec<&str> = v["problems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().unwrap())
        .collect();
    let has = |s: &str| problems.iter().any(|p| p.contains(s));
    assert!(has("summary.json: is missing"), "{problems:?}");
    assert!(has("timeseries.csv: line 3"), "{problems:?}");
    let bad = format!(
        "frames/{}",
        frames[1].file_name().unwrap().to_string_lossy()
    );
    assert!(has(&bad), "{problems:?}");
    // The rest of the run is still shown: the frames that read well.
    assert_eq!(v["canvas"], true);
    assert_eq!(v["frames"], (frames.len() - 2).to_string());
    fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_sweep_page_sorts_its_cases_and_links_their_pages() {
    let dir = scratch_in("report", "sweep");
    fs::write(
        dir.join("s.toml"),
        "base = \"bed\"\n[vary]\n\"material.friction\" = [0.5, 0.2, 0.8]\n\
         [set]\nsettle_time = 0.02\n",
    )
    .unwrap();
    let out = dir.join("sw");
    let o = regolith(&["sweep", "s.toml", "--out", "sw", "-q"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = regolith(&["report", "sw"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("the sweep page"), "{}", stdout(&o));
    let (errors, v) = open(
        &out.join("report.html"),
        "const T = window.regolithReport.tables.cases;
         const th = [...document.querySelectorAll('[data-table=cases] th')];
         const k = th.findIndex(e => e.textContent === 'material.friction');
         th[k].click(); const up = T.column(k);
         th[k].click(); const down = T.column(k);
         const links = [...document.querySelectorAll('[data-table=cases] a')].map(a => a.getAttribute('href'));
         return {up, down, links, trend: window.regolithReport.plots.trend.data.length};",
    );
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(v["up"], serde_json::json!([0.2, 0.5, 0.8]));
    assert_eq!(v["down"], serde_json::json!([0.8, 0.5, 0.2]));
    let links = v["links"].as_array().unwrap();
    assert_eq!(links.len(), 3);
    for l in links {
        assert!(out.join(l.as_str().unwrap()).is_file(), "{l}");
    }
    assert_eq!(v["trend"], 2, "x and one series");
    fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_directory_of_nothing_known_is_bad_input() {
    let dir = scratch_in("report", "none");
    let o = regolith(&["report", dir.to_str().unwrap()], &dir);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("not a run, sweep, calibration or comparison directory"),
        "{err}"
    );
    assert!(!dir.join("report.html").exists());
    fs::remove_dir_all(&dir).ok();
}

#[test]
fn output_report_is_a_key_of_every_kind() {
    let dir = scratch_in("report", "key");
    // An appendage kind (its own key table) writes the page too.
    let o = regolith(
        &[
            "run",
            "projectile",
            "-q",
            "--out",
            "p",
            "--set",
            "duration=0.005",
        ]
        .into_iter()
        .chain(["--set", "output.report=true"])
        .collect::<Vec<_>>(),
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let page = fs::read_to_string(dir.join("p/report.html")).unwrap();
    assert!(page.contains("<title>regolith run: p</title>"));
    for kind in ["bed", "projectile"] {
        let o = regolith(
            &["run", kind, "--out", "x", "--set", "output.report=1"],
            &dir,
        );
        assert_eq!(o.status.code(), Some(2), "{kind}");
        let err = stderr(&o);
        assert!(err.contains("output.report"), "{kind}: {err}");
        assert_eq!(err.lines().count(), 1, "{kind}: {err}");
    }
    fs::remove_dir_all(&dir).ok();
}

fn write(dir: &Path, name: &str, text: &str) {
    let p = dir.join(name);
    fs::create_dir_all(p.parent().unwrap()).unwrap();
    fs::write(p, text).unwrap();
}

#[test]
fn calibration_and_comparison_pages_draw_their_files() {
    let dir = scratch_in("report", "cal");
    // A calibration as `regolith calibrate` leaves it (numbers chosen exact in binary).
    let cal = dir.join("cal");
    write(
        &cal,
        "history.csv",
        "generation,candidate,phase,material.friction,loss,noise,violation,loss_seed_1\n\
         0,0,screening,0.25,4,0,0,4\n0,1,screening,0.5,1,0,0,1\n1,0,cmaes,0.75,2,0,0,2\n",
    );
    write(
        &cal,
        "plan.toml",
        "[[target]]\nsummary = \"runout\"\nvalue = 3.0\n\
         [[target]]\nexperiment = \"exp\"\ncolumn = \"front\"\n",
    );
    write(&cal, "report.txt", "best loss 1\n");
    write(&cal, "best.toml", "x = 1\n");
    write(&cal, "gen-001/cases/a/scenario.toml", "x = 2\n");
    write(&cal, "gen-002/cases/b/scenario.toml", "x = 1\n");
    write(&cal, "gen-002/cases/b/summary.json", "{\"runout\": 3.5}\n");
    write(
        &cal,
        "gen-002/cases/b/timeseries.csv",
        "t,front\n0,1\n1,2\n",
    );
    write(&cal, "exp/timeseries.csv", "t,front\n0,1.5\n1,2.5\n");
    let o = regolith(&["report", "cal"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "no warnings");
    let (errors, v) = open(
        &cal.join("report.html"),
        "const P = window.regolithReport.plots;
         return {conv: P.convergence.data, profile: P['profile:material.friction'].data,
           target: P['target:0'].data, table: window.regolithReport.tables.targets.column(2),
           text: document.getElementById('main').textContent};",
    );
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(
        v["conv"],
        serde_json::json!([[1, 2, 3], [4, 1, 2], [4, 1, 1]])
    );
    assert_eq!(v["profile"][0], serde_json::json!([0.25, 0.5, 0.75]));
    assert_eq!(v["target"], serde_json::json!([[0, 1], [1.5, 2.5], [1, 2]]));
    assert_eq!(v["table"], serde_json::json!([3.5]));
    assert!(v["text"]
        .as_str()
        .unwrap()
        .contains("best case: gen-002/cases/b"));

    // A comparison: a run and an experiment aligned at their impacts (0.25 s and 0.75 s).
    write(
        &dir,
        "run/timeseries.csv",
        "t,torque\n0,1\n0.25,2\n0.5,1.5\n",
    );
    write(
        &dir,
        "exp/timeseries.csv",
        "t,torque,torque_std\n0.5,1,0.125\n0.75,1.5,0.25\n1,1.25,0.125\n",
    );
    let entry = |k: &str, name: &str, impact: f64| {
        format!(
            "{{\"{k}\": \"{name}\", \"impact_time\": {impact}, \"dir\": \"{}\"}}",
            dir.join(name).display()
        )
    };
    write(
        &dir,
        "cmp/compare.json",
        &format!(
            "{{\"cases\": [{}], \"experiments\": [{}], \"align\": \"impact\", \
             \"window\": [0, 0.25], \"metrics\": [{{\"case\": \"run\", \"experiment\": \"exp\", \
             \"quantity\": \"torque\", \"peak_ratio\": 1.25, \"rms\": 0.5}}]}}",
            entry("case", "run", 0.25),
            entry("name", "exp", 0.75)
        ),
    );
    let o = regolith(&["report", "cmp"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let (errors, v) = open(
        &dir.join("cmp/report.html"),
        "return {plot: window.regolithReport.plots['compare:torque'].data,
           ratio: window.regolithReport.tables.metrics.column(3)};",
    );
    assert!(errors.is_empty(), "{errors:?}");
    // x; DEM; experiment mean, mean + std, mean - std.
    assert_eq!(
        v["plot"],
        serde_json::json!([
            [-0.25, 0, 0.25],
            [1, 2, 1.5],
            [1, 1.5, 1.25],
            [1.125, 1.75, 1.375],
            [0.875, 1.25, 1.125]
        ])
    );
    assert_eq!(v["ratio"], serde_json::json!([1.25]));
    fs::remove_dir_all(&dir).ok();
}
