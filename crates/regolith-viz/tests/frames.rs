//! Frames written by the engine read back by the viz reader, chain detection on a frame, and
//! the pictures' colours and sizes.

use regolith_engine::{Body, BodyCircle, Grain, Integrator, Wall, World, WorldConfig};
use regolith_io::output::vtp::{frame_vtp, frame_vtp_at};
use regolith_testbeds::params::table_3_2_material;
use regolith_viz::canvas::Rgb;
use regolith_viz::frame::{parse_frame, Frame};
use regolith_viz::pictures::{Maxima, Norm, Scale};
use regolith_viz::{colormap::colormap, frame_chains, pictures, render_run, RenderOptions};

const R: f64 = 0.002;
const KN: f64 = 1e4;

/// A column of `n` grains standing on a floor, each overlapping the next by `overlap`, and a
/// fixed body of one circle pressing on its top.
fn column(n: usize, overlap: f64) -> World {
    columns(&[(0.01, n, overlap)])
}

/// Columns (x, grains, overlap) as [`column`] on one floor, each with its press.
fn columns(cols: &[(f64, usize, f64)]) -> World {
    let mut w = World::new(WorldConfig {
        dt: 1e-4,
        gravity: [0.0, -9.81],
        material: table_3_2_material(),
        integrator: Integrator::SymplecticEuler,
        skin: Some(0.001),
    });
    let height = |n: usize, overlap: f64| R - overlap + n as f64 * (2.0 * R - overlap);
    for &(x, n, overlap) in cols {
        for k in 0..n {
            w.add_grain(Grain {
                pos: [x, height(k, overlap)],
                vel: [0.0; 2],
                omega: 0.0,
                radius: R,
                mass: 4.02e-3,
            });
        }
    }
    w.add_wall(Wall::new([-0.05, 0.0], [0.05, 0.0]));
    for &(x, n, overlap) in cols {
        let circle = vec![BodyCircle {
            local: [0.0, 0.0],
            radius: R,
        }];
        w.add_body(Body::new("press", [x, height(n, overlap)], 1.0, 1.0, circle).fixed());
    }
    w.compute_forces();
    w
}

#[test]
fn vtp_frame_round_trips_with_contact_network_and_stress() {
    let overlap = 1e-5;
    let w = column(4, overlap);
    let bytes = frame_vtp(&w);
    let f = parse_frame(&bytes).expect("the reader reads what the writer wrote");
    assert_eq!(f.len(), 5, "4 grains and 1 body circle");
    assert_eq!(f.grain_count(), 4);
    assert_eq!(f.class[4], 2);
    assert_eq!(f.body, vec![-1, -1, -1, -1, 0]);
    assert_eq!(f.bodies.len(), 1);
    assert_eq!(f.walls.len(), 1);
    for k in 0..4 {
        assert_eq!(f.x[k], w.grains.x[k]);
        assert_eq!(f.y[k], w.grains.y[k]);
        assert!((f.radius[k] - R).abs() < 1e-9);
    }
    // Three grain-grain contacts and one grain-body contact, each K_n * overlap (at rest, no
    // damping force) in compression; the floor contact is analytic (no line).
    assert_eq!(f.lines.len(), 4, "{:?}", f.lines);
    for (k, &fnorm) in f.normal_force.iter().enumerate() {
        assert!(
            (fnorm - KN * overlap).abs() < 1e-4 * KN * overlap,
            "contact {k}: {fnorm}"
        );
        assert!(f.tangential_force[k].abs() < 1e-9);
    }
    // A middle grain is squeezed from above and below: total force = contact - weight, and
    // the stress is uniaxial along y: yy = 2 r F / (pi r^2).
    let weight = 4.02e-3 * 9.81;
    assert!((f.total_force[1][1] - (f.contact_force[1][1] - weight)).abs() < 1e-6);
    let s = f.stress[1];
    let want = 2.0 * R * KN * overlap / (std::f64::consts::PI * R * R);
    assert!((s[1] - want).abs() < 1e-3 * want, "{s:?} vs {want}");
    assert!(
        s[0].abs() < 1e-6 * want && s[2].abs() < 1e-6 * want,
        "{s:?}"
    );
    // A truncated frame is refused, not read as garbage.
    let cut = &bytes[..bytes.len() - 200];
    let e = parse_frame(cut).unwrap_err();
    assert!(e.contains("truncated") || e.contains("past the end"), "{e}");
    assert!(parse_frame(b"<VTKFile type=\"UnstructuredGrid\">").is_err());
}

#[test]
fn loaded_column_in_a_frame_is_one_chain() {
    // The column pressed from the top carries K_n * overlap through every contact; other
    // grains resting loose beside it carry nothing, so the column is above the mean stress.
    let mut w = World::new(WorldConfig {
        dt: 1e-4,
        gravity: [0.0, 0.0],
        material: table_3_2_material(),
        integrator: Integrator::SymplecticEuler,
        skin: Some(0.001),
    });
    let overlap = 2e-5;
    let n = 6;
    for k in 0..n {
        w.add_grain(Grain {
            pos: [0.0, R - overlap + k as f64 * (2.0 * R - overlap)],
            vel: [0.0; 2],
            omega: 0.0,
            radius: R,
            mass: 4.02e-3,
        });
    }
    for k in 0..8 {
        w.add_grain(Grain {
            pos: [0.03 + k as f64 * 3.0 * R, 0.01],
            vel: [0.0; 2],
            omega: 0.0,
            radius: R,
            mass: 4.02e-3,
        });
    }
    w.add_wall(Wall::new([-0.05, 0.0], [0.1, 0.0]));
    let top = R - overlap + n as f64 * (2.0 * R - overlap);
    w.add_body(
        Body::new(
            "press",
            [0.0, top],
            1.0,
            1.0,
            vec![BodyCircle {
                local: [0.0, 0.0],
                radius: R,
            }],
        )
        .fixed(),
    );
    w.compute_forces();
    let f = parse_frame(&frame_vtp(&w)).unwrap();
    let c = frame_chains(&f);
    assert_eq!(c.count(), 1, "{:?}", c.chains);
    assert_eq!(c.max_length(), n);
    let mut members = c.chains[0].clone();
    members.sort();
    assert_eq!(members, (0..n as u32).collect::<Vec<_>>());
}

/// The colour at the centre of grain `k` of `f` in picture `c` drawn with `view`.
fn colour_at(
    c: &regolith_viz::canvas::Canvas,
    view: &pictures::View,
    f: &Frame,
    k: usize,
) -> (u8, u8, u8) {
    let p = view.px(f.x[k], f.y[k]);
    let px = c
        .pixmap
        .pixel(p[0].round() as u32, p[1].round() as u32)
        .expect("inside the canvas");
    (px.red(), px.green(), px.blue())
}

fn close(got: (u8, u8, u8), want: Rgb) -> bool {
    let d = |a: u8, b: u8| (a as i32 - b as i32).abs() <= 2;
    d(got.0, want.0) && d(got.1, want.1) && d(got.2, want.2)
}

#[test]
fn force_picture_colours_grains_by_their_contact_force_sum_and_is_wide() {
    let w = column(4, 1e-5);
    let f = parse_frame(&frame_vtp(&w)).unwrap();
    let bounds = [-0.02, 0.04, -0.002, 0.03];
    let norm = Norm::of(Scale::Frame, &f, Maxima::default());
    let c = pictures::force_distribution(&f, bounds, 1200, "Test", &norm);
    assert!(c.width() >= 1200);
    let (_, view) = pictures::layout(bounds, 1200);
    let max = (0..4).map(|k| f.contact_sum[k]).fold(0.0, f64::max);
    assert_eq!(norm.max.sum, max);
    for k in 0..4 {
        let want = colormap(f.contact_sum[k] / max);
        let got = colour_at(&c, &view, &f, k);
        assert!(close(got, want), "grain {k}: {got:?} vs {want:?}");
    }
    let png = c.png().unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn frames_carry_the_contact_force_sum_and_the_drive_time() {
    // Every grain of the pressed column has two contacts of K_n * overlap (the bottom one's
    // lower contact is the analytic floor), so it carries 2 K_n overlap while its resultant
    // is about zero: the resultant would colour a loaded column like a loose grain.
    let overlap = 1e-5;
    let w = column(4, overlap);
    let f = parse_frame(&frame_vtp(&w)).unwrap();
    for k in 0..4 {
        let want = 2.0 * KN * overlap;
        assert!(
            (f.contact_sum[k] - want).abs() < 1e-4 * want,
            "grain {k}: {}",
            f.contact_sum[k]
        );
        assert!(f.contact_magnitude(k) < 0.1 * want, "grain {k}");
    }
    // Without a drive phase the drive time is the simulated time; NaN before a drive starts.
    assert_eq!(f.drive_time, Some(f.time));
    let g = parse_frame(&frame_vtp_at(&w, f64::NAN)).unwrap();
    assert!(g.drive_time.is_some_and(f64::is_nan));
    let h = parse_frame(&frame_vtp_at(&w, 0.25)).unwrap();
    assert_eq!(h.drive_time, Some(0.25));
    assert!(pictures::time_text(&h).contains("t_drive = 0.2500 s"));
    assert!(!pictures::time_text(&g).contains("drive"));
}

/// Grains of radius `r` in a row on the floor and a ball of radius `ball` (one body circle)
/// resting `gap` above them: the projectile at its impact.
fn ball_on_grains(r: f64, ball: f64, gap: f64) -> World {
    let mut w = World::new(WorldConfig {
        dt: 1e-6,
        gravity: [0.0, -9.81],
        material: table_3_2_material(),
        integrator: Integrator::SymplecticEuler,
        skin: Some(0.1 * r),
    });
    for k in 0..12 {
        w.add_grain(Grain {
            pos: [(2 * k + 1) as f64 * r, r - 1e-6],
            vel: [0.0; 2],
            omega: 0.0,
            radius: r,
            mass: 1e-4,
        });
    }
    w.add_wall(Wall::new([0.0, 0.0], [24.0 * r, 0.0]));
    let body = Body::new(
        "ball",
        [12.0 * r, 2.0 * r + gap + ball],
        1.0,
        1.0,
        vec![BodyCircle {
            local: [0.0, 0.0],
            radius: ball,
        }],
    )
    .fixed();
    w.add_body(body);
    w.compute_forces();
    w
}

#[test]
fn zoom_on_a_small_ball_shows_the_grains_under_it() {
    // The projectile's ball (5 mm) above grains of 3 mm: the zoom reaches the grains, and a
    // grain whose centre lies outside the window is drawn where its disk enters it.
    let w = ball_on_grains(0.003, 0.005, 0.0005);
    let f = parse_frame(&frame_vtp(&w)).unwrap();
    let zoom = pictures::zoom_bounds(&f).expect("a body to zoom on");
    let norm = Norm::of(Scale::Fixed(0.01), &f, Maxima::default());
    let c = pictures::force_distribution(&f, zoom, 1200, "Appendage", &norm);
    let (_, view) = pictures::layout(zoom, 1200);
    let mid = 5; // grain left of the ball's centre, in the window
    assert!(zoom[2] < f.y[mid] && f.y[mid] < zoom[3], "{zoom:?}");
    let want = colormap(f.contact_sum[mid] / 0.01);
    let got = colour_at(&c, &view, &f, mid);
    assert!(close(got, want), "{got:?} vs {want:?}");
    // A window whose bottom edge cuts the grains' tops, their centres well below it.
    let r = 0.003;
    let cut = [0.0, 24.0 * r, 1.7 * r, 6.0 * r];
    let c = pictures::force_distribution(&f, cut, 1200, "Cut", &norm);
    let (_, view) = pictures::layout(cut, 1200);
    let p = view.px(f.x[mid], 1.85 * r);
    let px = c.pixmap.pixel(p[0] as u32, p[1] as u32).unwrap();
    let got = (px.red(), px.green(), px.blue());
    assert!(
        close(got, want),
        "grain top in the window: {got:?} vs {want:?}"
    );
}

#[test]
fn the_run_scale_gives_the_same_force_the_same_colour_in_every_frame() {
    // Frame 0: one pressed column; frame 1: the same column and a second one pressed twice as
    // hard. Rendered with the run scale, the first column looks the same in both frames; with
    // the frame scale, it does not (frame 1's maximum is twice frame 0's).
    let d = std::env::temp_dir().join(format!("regolith-viz-scale-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("frames")).unwrap();
    std::fs::write(d.join("scenario.toml"), "scenario = \"custom\"\n").unwrap();
    let a = column(4, 1e-5);
    let b = columns(&[(0.01, 4, 1e-5), (0.03, 4, 2e-5)]);
    std::fs::write(d.join("frames/000000.vtp"), frame_vtp(&a)).unwrap();
    std::fs::write(d.join("frames/000001.vtp"), frame_vtp(&b)).unwrap();
    let f0 = parse_frame(&frame_vtp(&a)).unwrap();
    let f1 = parse_frame(&frame_vtp(&b)).unwrap();
    let (p, q) = (pictures::bed_bounds(&f0), pictures::bed_bounds(&f1));
    let bed = [
        p[0].min(q[0]),
        p[1].max(q[1]),
        p[2].min(q[2]),
        p[3].max(q[3]),
    ];
    let opts = RenderOptions::default();
    let (_, view) = pictures::layout(bed, opts.bed_width);
    let colours = |scale: Scale| {
        let o = RenderOptions {
            scale,
            ..opts.clone()
        };
        render_run(&d, &o).unwrap();
        let pic = |k: usize| {
            let bytes = std::fs::read(d.join(format!("forces/bed_{k:06}.png"))).unwrap();
            tiny_skia::Pixmap::decode_png(&bytes).unwrap()
        };
        let (c0, c1) = (pic(0), pic(1));
        (0..4)
            .map(|k| {
                let p = view.px(f0.x[k], f0.y[k]);
                let (x, y) = (p[0].round() as u32, p[1].round() as u32);
                let a = c0.pixel(x, y).unwrap();
                let b = c1.pixel(x, y).unwrap();
                (
                    (a.red(), a.green(), a.blue()),
                    (b.red(), b.green(), b.blue()),
                )
            })
            .collect::<Vec<_>>()
    };
    for (k, (c0, c1)) in colours(Scale::Run).into_iter().enumerate() {
        assert_eq!(c0, c1, "grain {k}: the same force, another colour");
    }
    let frame = colours(Scale::Frame);
    assert!(frame.iter().any(|(c0, c1)| c0 != c1), "{frame:?}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn scale_option_values() {
    assert_eq!(Scale::parse("run"), Ok(Scale::Run));
    assert_eq!(Scale::parse("frame"), Ok(Scale::Frame));
    assert_eq!(Scale::parse("0.5"), Ok(Scale::Fixed(0.5)));
    for bad in ["0", "-1", "inf", "NaN", "runs", ""] {
        let e = Scale::parse(bad).unwrap_err();
        assert_eq!(
            e,
            format!("--scale = {bad}: expected run, frame or a finite force > 0 [N]")
        );
    }
    let mut v = vec![3.0f32, 1.0, 2.0, 100.0];
    assert_eq!(pictures::quantile(&mut v, 1.0), 100.0);
    assert_eq!(pictures::quantile(&mut v, 0.5), 3.0);
    assert_eq!(pictures::quantile(&mut [], 0.999), 0.0);
}

#[test]
fn drive_times_fill_the_settle_frames_from_the_drive_start() {
    use regolith_viz::drive_times;
    // Frames at t = 0.5, 1.0 (settle, NaN), 1.5 and 2.0 of a drive that started at t = 1.2.
    let frames = [
        (0.5, Some(f64::NAN)),
        (1.0, Some(f64::NAN)),
        (1.5, Some(1.5 - 1.2)),
        (2.0, Some(2.0 - 1.2)),
    ];
    let d = drive_times(&frames);
    for (k, &(t, _)) in frames.iter().enumerate() {
        assert!((d[k] - (t - 1.2)).abs() < 1e-12, "frame {k}: {}", d[k]);
    }
    assert_eq!(
        d[2],
        frames[2].1.unwrap(),
        "a frame's own drive time is kept"
    );
    // Frames without DRIVE_TIME (written before it existed), or a drive never reached: NaN.
    assert!(drive_times(&[(0.5, None), (1.0, Some(f64::NAN))])
        .iter()
        .all(|v| v.is_nan()));
}

#[test]
fn plots_name_their_time_base() {
    use regolith_io::scenario::Kind;
    use regolith_viz::{chain_time, plot::Table, series_time_label};
    let kind = |n: &str| Kind::from_name(n).unwrap().spec().time;
    for k in ["wheel", "pendulum", "projectile", "column"].map(kind) {
        assert!(
            series_time_label(Some(k)).starts_with("t since drive start"),
            "{k:?}"
        );
    }
    for k in [Some(kind("bed")), Some(kind("custom")), None] {
        assert_eq!(series_time_label(k), "simulated time [s]");
    }
    let ch = Table {
        columns: vec!["t".into(), "t_drive".into()],
        rows: vec![vec![0.5, -0.7], vec![1.5, 0.3]],
    };
    assert_eq!(
        chain_time(&ch, Some(kind("wheel"))),
        (vec![-0.7, 0.3], "t since drive start [s]")
    );
    assert_eq!(
        chain_time(&ch, Some(kind("bed"))),
        (vec![0.5, 1.5], "simulated time [s]")
    );
    let old = Table {
        columns: vec!["t".into()],
        rows: vec![vec![0.5]],
    };
    assert_eq!(
        chain_time(&old, Some(kind("wheel"))),
        (vec![0.5], "simulated time [s]")
    );
}

#[test]
fn a_long_title_shrinks_to_fit_the_picture() {
    let w = column(4, 1e-5);
    let f = parse_frame(&frame_vtp_at(&w, 0.25)).unwrap();
    let norm = Norm::of(Scale::Frame, &f, Maxima::default());
    let what = "A rather long name of what this picture shows, long enough to run off";
    let c = pictures::force_distribution(&f, [-0.02, 0.04, -0.002, 0.03], 600, what, &norm);
    // The title band's right end stays white.
    let x = c.width() - 4;
    for y in 10..60 {
        let p = c.pixmap.pixel(x, y).unwrap();
        assert_eq!((p.red(), p.green(), p.blue()), (255, 255, 255), "y = {y}");
    }
}

#[test]
fn frames_written_before_the_new_arrays_still_render() {
    // An older frame has neither contact_force_sum nor DRIVE_TIME (renamed here, same
    // length, so the offsets hold): the sums come from the contact lines, which leave out
    // the analytic floor, and the drive time is unknown.
    let overlap = 1e-5;
    let w = column(4, overlap);
    let text = String::from_utf8_lossy(&frame_vtp(&w)).into_owned();
    assert!(text.contains("\"contact_force_sum\"") && text.contains("\"DRIVE_TIME\""));
    let bytes = frame_vtp(&w);
    let cut = bytes
        .windows(b"<AppendedData".len())
        .position(|x| x == b"<AppendedData")
        .unwrap();
    let head = String::from_utf8(bytes[..cut].to_vec())
        .unwrap()
        .replace("\"contact_force_sum\"", "\"contact_force_old\"")
        .replace("\"DRIVE_TIME\"", "\"DRIVE_TIMX\"");
    let mut old = head.into_bytes();
    old.extend_from_slice(&bytes[cut..]);
    let f = parse_frame(&old).unwrap();
    assert_eq!(f.drive_time, None);
    let want = KN * overlap;
    assert!(
        (f.contact_sum[0] - want).abs() < 1e-4 * want,
        "{:?}",
        f.contact_sum
    );
    for k in 1..4 {
        assert!((f.contact_sum[k] - 2.0 * want).abs() < 2e-4 * want, "{k}");
    }
}

#[test]
fn a_run_without_vtp_frames_counts_its_grain_frames_not_its_contact_tables() {
    let d = std::env::temp_dir().join(format!("regolith-viz-csvonly-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("frames")).unwrap();
    std::fs::write(d.join("timeseries.csv"), "t\n").unwrap();
    for f in [
        "000000.csv",
        "000000_contacts.csv",
        "000001.csv",
        "000001_contacts.csv",
    ] {
        std::fs::write(d.join("frames").join(f), "id\n").unwrap();
    }
    let e = render_run(&d, &RenderOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("it has 2 csv frames"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}
