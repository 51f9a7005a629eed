//! The output that "Run the default wheel" in docs/src/getting-started.md shows is what the
//! command prints (docs/src/contributing-docs.md states the rule): the page's
//! ```` ```text output ```` block after the `regolith run` example, against a real run of it.
//!
//! Every line shown must be a line of the run's standard output, in the same order (lines the
//! page leaves out may come between); numbers may differ only on the lines that measure the
//! run itself: what follows `simulated in` on its first line (wall-clock time, speed and
//! threads, which depend on the machine).

mod common;
use common::{regolith, scratch_in, stderr, stdout};
use std::fs;
use std::path::Path;

/// The words after which the first line of a run's output measures the run itself (`... 5.4851 s
/// simulated in 51.2s (1.147e7 grain-steps/s on 2 threads)`): wall time, speed and threads.
const RUN_TIME: &str = " simulated in ";

/// The first shell block of `md` followed by a ```` ```text output ```` block: the command
/// (its one line) and the lines shown, with the page line where the output starts.
fn shown_output(md: &str) -> Option<(String, Vec<String>, usize)> {
    let lines: Vec<&str> = md.lines().collect();
    let mut command = None;
    let mut k = 0;
    while k < lines.len() {
        let t = lines[k].trim();
        if t.starts_with("```sh") && k + 1 < lines.len() {
            command = Some(lines[k + 1].trim().to_string());
        } else if t == "```text output" {
            let body: Vec<String> = lines[k + 1..]
                .iter()
                .take_while(|l| l.trim() != "```")
                .map(|l| l.to_string())
                .collect();
            return command.map(|c| (c, body, k + 2));
        }
        k += 1;
    }
    None
}

/// A line as compared: what follows `RUN_TIME` is left out.
fn comparable(line: &str) -> String {
    match line.find(RUN_TIME) {
        Some(at) => format!("{}{RUN_TIME}...", &line[..at]),
        None => line.trim_end().to_string(),
    }
}

/// The shown lines missing from `printed`, in order: (page line, shown text).
fn missing(shown: &[String], printed: &str, first_line: usize) -> Vec<(usize, String)> {
    let printed: Vec<String> = printed.lines().map(comparable).collect();
    let mut at = 0;
    let mut out = Vec::new();
    for (k, line) in shown.iter().enumerate() {
        let want = comparable(line);
        match printed[at..].iter().position(|p| *p == want) {
            Some(p) => at += p + 1,
            None => out.push((first_line + k, line.clone())),
        }
    }
    out
}

#[test]
fn the_quick_start_output_is_what_the_run_prints() {
    let page = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/src/getting-started.md");
    let md = fs::read_to_string(&page).unwrap();
    let (command, shown, first) = shown_output(&md).expect("a ```text output block");
    assert_eq!(command, "regolith run", "the quick start's command");
    assert!(shown.len() >= 5, "only {} lines shown", shown.len());
    let dir = scratch_in("quickstart", "run");
    let o = regolith(&["run"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let gone = missing(&shown, &stdout(&o), first);
    assert!(
        gone.is_empty(),
        "docs/src/getting-started.md shows lines `regolith run` does not print \
         (run it and copy its output):\n{}\n--- the run printed:\n{}",
        gone.iter()
            .map(|(l, s)| format!("line {l}: {s}"))
            .collect::<Vec<_>>()
            .join("\n"),
        stdout(&o)
    );
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn a_changed_figure_or_line_is_named_and_run_time_figures_are_not() {
    let printed =
        "wheel: 10707 grains, 5 steps, 0.5 s simulated in 51.2s (1e7 grain-steps/s on 2 threads)\n\
                   mean_slip  0.4070\nwrote runs/wheel\n";
    let shown = |s: &str| s.lines().map(String::from).collect::<Vec<_>>();
    let other_machine =
        "wheel: 10707 grains, 5 steps, 0.5 s simulated in 9.0s (6e7 grain-steps/s on 8 threads)";
    assert!(missing(
        &shown(&format!("{other_machine}\nwrote runs/wheel")),
        printed,
        1
    )
    .is_empty());
    let e = missing(&shown("wheel: 10707 grains, 6 steps, 0.5 s simulated in 51.2s (1e7 grain-steps/s on 2 threads)\nmean_slip  0.4071\nwrote runs/wheel"), printed, 7);
    assert_eq!(e.len(), 2, "{e:?}");
    assert_eq!(e[1], (8, "mean_slip  0.4071".to_string()));
    // Order counts: a line shown before one it follows in the output is missing.
    let e = missing(&shown("wrote runs/wheel\nmean_slip  0.4070"), printed, 1);
    assert_eq!(e.len(), 1);
    let md = "```sh check\nregolith run\n```\n\ntext\n\n```text output\na\nb\n```\n";
    let (c, s, l) = shown_output(md).unwrap();
    assert_eq!((c.as_str(), s.len(), l), ("regolith run", 2, 8));
}
