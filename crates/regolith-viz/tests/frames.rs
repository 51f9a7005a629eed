//! Frames written by the engine read back by the viz reader, chain detection on a frame, and
//! the pictures' colours and sizes.

use regolith::bench::table_3_2_material;
use regolith::output::vtp::frame_vtp;
use regolith::{Body, BodyCircle, Grain, Integrator, Wall, World, WorldConfig};
use regolith_viz::frame::parse_frame;
use regolith_viz::{colormap::colormap, frame_chains, pictures};

const R: f64 = 0.002;
const KN: f64 = 1e4;

/// A column of `n` grains standing on a floor, each overlapping the next by `overlap`, and a
/// fixed body of one circle pressing on its top.
fn column(n: usize, overlap: f64) -> World {
    let mut w = World::new(WorldConfig {
        dt: 1e-4,
        gravity: [0.0, -9.81],
        material: table_3_2_material(),
        integrator: Integrator::SymplecticEuler,
        skin: Some(0.001),
    });
    for k in 0..n {
        w.add_grain(Grain {
            pos: [0.01, R - overlap + k as f64 * (2.0 * R - overlap)],
            vel: [0.0; 2],
            omega: 0.0,
            radius: R,
            mass: 4.02e-3,
        });
    }
    w.add_wall(Wall::new([-0.05, 0.0], [0.05, 0.0]));
    let top = R - overlap + n as f64 * (2.0 * R - overlap);
    let body = Body::new(
        "press",
        [0.01, top],
        1.0,
        1.0,
        vec![BodyCircle {
            local: [0.0, 0.0],
            radius: R,
        }],
    )
    .fixed();
    w.add_body(body);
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

#[test]
fn force_picture_colours_grains_by_normalised_force_and_is_wide() {
    let w = column(4, 1e-5);
    let f = parse_frame(&frame_vtp(&w)).unwrap();
    let bounds = [-0.02, 0.04, -0.002, 0.03];
    let c = pictures::force_distribution(&f, bounds, 1200, "Test");
    assert!(c.width() >= 1200);
    let (_, view) = pictures::layout(bounds, 1200);
    let mags: Vec<f64> = (0..4).map(|k| f.contact_magnitude(k)).collect();
    let max = mags.iter().cloned().fold(0.0, f64::max);
    for (k, m) in mags.iter().enumerate() {
        let p = view.px(f.x[k], f.y[k]);
        let px = c
            .pixmap
            .pixel(p[0].round() as u32, p[1].round() as u32)
            .unwrap();
        let want = colormap(m / max);
        let got = (px.red(), px.green(), px.blue());
        let close = |a: u8, b: u8| (a as i32 - b as i32).abs() <= 2;
        assert!(
            close(got.0, want.0) && close(got.1, want.1) && close(got.2, want.2),
            "grain {k}: {got:?} vs {want:?}"
        );
    }
    let png = c.png().unwrap();
    assert_eq!(&png[1..4], b"PNG");
}
