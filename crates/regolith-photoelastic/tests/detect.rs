//! Disk detection by the circular Hough transform: a synthetic picture of two size classes
//! (centres and radii within 1 px, none missed, none spurious) and PEGS's real test image (all
//! 29 disks, in their two size classes).

use regolith_photoelastic::centres::read_centres;
use regolith_photoelastic::detect::detect_disks;
use regolith_photoelastic::images::{channel, read_image};
use regolith_photoelastic::render::{render, Camera, Colour, Disk, Optics, Scene, View};
use regolith_photoelastic::stress::{Field, RimContact};
use std::path::Path;

#[test]
fn synthetic_disks_of_two_sizes_are_found_within_a_pixel() {
    // Touching disks of 40 and 60 px on a 20 px/mm scale, loaded so that fringes show; one
    // cut by the border.
    let ppm = 20_000.0;
    let (small, large) = (0.002, 0.003);
    let spots: [([f64; 2], f64); 6] = [
        ([0.003, 0.003], large),
        ([0.008, 0.003], small),
        ([0.0125, 0.0035], large),
        ([0.0035, 0.008], small),
        ([0.0085, 0.0085], large),
        ([0.0148, 0.0085], small),
    ];
    let disks: Vec<Disk> = spots
        .iter()
        .map(|&(c, r)| Disk {
            centre: c,
            radius: r,
            loads: [0.3, 0.3 + std::f64::consts::PI]
                .iter()
                .map(|&beta| {
                    RimContact {
                        beta,
                        force: 0.5,
                        alpha: 0.0,
                    }
                    .load(c, r)
                })
                .collect(),
        })
        .collect();
    let view = View {
        top_left: [0.0, 0.0115],
        px_per_m: ppm,
        width: 300,
        height: 230,
    };
    let pic = render(
        &Scene {
            disks,
            ..Scene::default()
        },
        &view,
        &Optics {
            fsigma: [140.0; 3],
            field: Field::Dark,
            colour: Colour::RedGreen,
        },
        &Camera {
            background: 0.25,
            ..Camera::default()
        },
    );
    let red = channel(&pic, 0);
    let found = detect_disks(&red, 300, 230, &[(30.0, 50.0), (50.0, 70.0)]);
    assert_eq!(found.len(), spots.len(), "{found:?}");
    for &(c, r) in &spots {
        let p = view.to_px(c);
        let f = found
            .iter()
            .min_by(|a, b| {
                (a.x - p[0])
                    .hypot(a.y - p[1])
                    .total_cmp(&(b.x - p[0]).hypot(b.y - p[1]))
            })
            .unwrap();
        let (dc, dr) = ((f.x - p[0]).hypot(f.y - p[1]), (f.r - r * ppm).abs());
        assert!(dc <= 1.0 && dr <= 1.0, "{p:?} r {}: found {f:?}", r * ppm);
        let cut = p[0] + r * ppm > 300.0;
        assert_eq!(f.edge, cut, "{f:?}");
    }
}

#[test]
fn all_29_disks_of_the_real_image_are_found_in_their_two_size_classes() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let pic = read_image(&data.join("Step09-0001.jpg")).unwrap();
    let red = channel(&pic, 0);
    let (w, h) = (pic.width as usize, pic.height as usize);
    let found = detect_disks(&red, w, h, &[(45.0, 58.0), (65.0, 80.0)]);
    assert_eq!(found.len(), 29);
    let small = found.iter().filter(|c| c.r < 60.0).count();
    assert_eq!(small, 15, "{found:?}");
    // One to one with the centres file (its centres come from a threshold and erosion, good
    // to a few pixels).
    let listed = read_centres(&data.join("step09_centres.txt")).unwrap();
    for c in &listed {
        let near = found
            .iter()
            .filter(|f| (f.x - c.x).hypot(f.y - c.y) < 5.0 && (f.r - c.r).abs() < 3.0)
            .count();
        assert_eq!(near, 1, "{c:?}");
    }
}

/// A user's first guess of the two size classes, wider than the disks: the same 29 disks, and
/// none in the dark frame of the cell corner (a circle of votes there has no transmitted-light
/// edge on its rim: it is no brighter inside than outside).
#[test]
fn loose_size_classes_find_the_same_29_disks_and_none_in_the_dark_corner() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let pic = read_image(&data.join("Step09-0001.jpg")).unwrap();
    let red = channel(&pic, 0);
    let (w, h) = (pic.width as usize, pic.height as usize);
    let found = detect_disks(&red, w, h, &[(40.0, 60.0), (62.0, 85.0)]);
    assert!(
        !found.iter().any(|f| (f.x - 83.0).hypot(f.y - 69.0) < 20.0),
        "a false disk in the corner: {found:?}"
    );
    assert_eq!(found.len(), 29, "{found:?}");
    let listed = read_centres(&data.join("step09_centres.txt")).unwrap();
    for c in &listed {
        let near = found
            .iter()
            .filter(|f| (f.x - c.x).hypot(f.y - c.y) < 5.0 && (f.r - c.r).abs() < 3.0)
            .count();
        assert_eq!(near, 1, "{c:?}");
    }
}
