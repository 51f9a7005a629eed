//! End-to-end test of the `contacts` frame format: a short bed run writes
//! `frames/NNNNNN_contacts.csv` beside the grain frames, and a typo lists it among the formats.

mod common;
use common::*;

use std::fs;

#[test]
fn bed_run_writes_contact_frames_beside_the_grain_frames() {
    let d = scratch_in("contacts", "bed");
    let o = regolith(
        &[
            "run",
            "bed",
            "-q",
            "--set",
            "settle_time=0.05",
            "--set",
            "output.frames=0.025",
            "--set",
            r#"output.frame_formats=["csv", "contacts"]"#,
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let frames = d.join("runs/bed/frames");
    let mut names: Vec<String> = fs::read_dir(&frames)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(
        names.len() >= 4 && names.len().is_multiple_of(2),
        "{names:?}"
    );
    for pair in names.chunks(2) {
        let stem = pair[0].trim_end_matches(".csv");
        assert_eq!(pair[1], format!("{stem}_contacts.csv"), "{names:?}");
    }
    assert!(!names.iter().any(|n| n.ends_with(".vtp")), "{names:?}");

    let last = fs::read_to_string(frames.join(names.last().unwrap())).unwrap();
    let mut lines = last.lines();
    assert_eq!(lines.next(), Some("kind,i,j,x,y,nx,ny,fn,ft,fx,fy,overlap"));
    let grains = fs::read_to_string(frames.join(&names[names.len() - 2])).unwrap();
    let n_grains = grains.lines().count() - 1;
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // A settled bed: about two contacts per grain, the floor and side walls among them.
    assert!(
        rows.len() > n_grains,
        "{} contacts, {n_grains} grains",
        rows.len()
    );
    let mut kinds = std::collections::BTreeSet::new();
    for r in &rows {
        assert_eq!(r.len(), 12, "{r:?}");
        kinds.insert(r[0]);
        let i: usize = r[1].parse().expect("i is a grain id");
        assert!(i < n_grains);
        match r[0] {
            "grain_grain" => assert!(r[2].parse::<usize>().unwrap() > i),
            "grain_wall" => assert!(r[2].starts_with("wall:"), "{r:?}"),
            k => panic!("a bed has no {k} contacts"),
        }
        let fn_: f64 = r[7].parse().unwrap();
        assert!(fn_ > 0.0 && fn_.is_finite(), "{r:?}");
    }
    assert_eq!(
        kinds.into_iter().collect::<Vec<_>>(),
        ["grain_grain", "grain_wall"]
    );
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_unknown_frame_format_names_contacts_among_the_allowed() {
    let d = scratch_in("contacts", "typo");
    let o = regolith(
        &["run", "bed", "--set", r#"output.frame_formats=["contact"]"#],
        &d,
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("output.frame_formats[0]"), "{e}");
    assert!(e.contains("csv, vtp, contacts"), "{e}");
    fs::remove_dir_all(&d).unwrap();
}
