//! The per-disk solver against forces it did not see: disks rendered from random contact
//! forces in equilibrium, solved back.

use regolith_photoelastic::images::channel;
use regolith_photoelastic::render::{render, Camera, Colour, Disk, Optics, Scene, View};
use regolith_photoelastic::solve::{solve_disk_auto, DiskProblem};
use regolith_photoelastic::stress::{Field, RimContact};
use regolith_testbeds::shapes::SplitMix;
use std::f64::consts::PI;

/// Random contacts of a disk in equilibrium (normal forces > 0.15 of the mean, tangential
/// within a friction cone of 0.5), as forward.rs builds them.
fn random_disk(rng: &mut SplitMix, z: usize) -> Option<Vec<RimContact>> {
    // Spread the contacts: at least 40 degrees apart.
    let mut betas: Vec<f64> = Vec::new();
    while betas.len() < z {
        let b = 2.0 * PI * rng.uniform();
        if betas
            .iter()
            .all(|&c| regolith_photoelastic::network::angle_gap(b, c) > 0.7)
        {
            betas.push(b);
        }
    }
    let basis = regolith_photoelastic::solve::balance_null_space(&betas);
    let coeffs: Vec<f64> = basis.iter().map(|_| rng.uniform() - 0.5).collect();
    let mut x = vec![0.0; 2 * z];
    for (v, c) in basis.iter().zip(&coeffs) {
        for (xi, vi) in x.iter_mut().zip(v) {
            *xi += c * vi;
        }
    }
    if x.chunks(2).any(|p| p[0] <= 0.0) {
        // Flip to compression if all are tension, else give up.
        if x.chunks(2).all(|p| p[0] < 0.0) {
            x.iter_mut().for_each(|v| *v = -*v);
        } else {
            return None;
        }
    }
    let mean = x.chunks(2).map(|p| p[0]).sum::<f64>() / z as f64;
    if x.chunks(2)
        .any(|p| p[0] < 0.3 * mean || p[1].abs() > 0.5 * p[0])
    {
        return None;
    }
    Some(
        betas
            .iter()
            .enumerate()
            .map(|(k, &beta)| {
                let (n, t) = (x[2 * k], x[2 * k + 1]);
                // t turns the disk counter-clockwise: the inward normal turned clockwise.
                RimContact {
                    beta,
                    force: n.hypot(t),
                    alpha: (-t).atan2(n),
                }
            })
            .collect(),
    )
}

#[test]
fn noise_free_disks_are_solved_to_within_a_percent() {
    let (r, fs, radius_px) = (0.007, 140.0, 50.0);
    let ppm = radius_px / r;
    let optics = Optics {
        fsigma: [fs; 3],
        field: Field::Dark,
        colour: Colour::Mono,
    };
    let camera = Camera {
        supersample: 2,
        ..Camera::default()
    };
    let mut rng = SplitMix::new(5);
    let mut errors = Vec::new();
    let mut tries = 0;
    let mut disks = 0;
    let mut failed = 0;
    while disks < 30 && tries < 10_000 {
        tries += 1;
        let z = 2 + (rng.next_u64() % 4) as usize;
        let Some(mut contacts) = random_disk(&mut rng, z) else {
            continue;
        };
        // Scale to fringe orders up to about 3 at the centre.
        let target = 0.5 + 2.5 * rng.uniform();
        let mean: f64 = contacts.iter().map(|c| c.force).sum::<f64>() / z as f64;
        let one = PI * r * fs / 4.0;
        contacts
            .iter_mut()
            .for_each(|c| c.force *= target * one / mean);
        let disk = Disk {
            centre: [0.0, 0.0],
            radius: r,
            loads: contacts.iter().map(|c| c.load([0.0, 0.0], r)).collect(),
        };
        let half = 56.0 / ppm;
        let view = View {
            top_left: [-half, half],
            px_per_m: ppm,
            width: 112,
            height: 112,
        };
        let scene = Scene {
            disks: vec![disk],
            ..Scene::default()
        };
        let pic = render(&scene, &view, &optics, &camera);
        let plane = channel(&pic, 0);
        let problem = DiskProblem {
            centre: [56.0, 56.0],
            radius: radius_px,
            betas: contacts.iter().map(|c| -c.beta).collect(),
            fsigma: fs,
            px_per_m: ppm,
            supersample: 2,
            free: Vec::new(),
            shape: Vec::new(),
            body: None,
            noise: 0.0,
        };
        let sol = solve_disk_auto(&problem, &plane, 112, 112).expect("solved");
        let mean_force = contacts.iter().map(|c| c.force).sum::<f64>() / z as f64;
        disks += 1;
        let mut worst: f64 = 0.0;
        for (k, c) in contacts.iter().enumerate() {
            // Pixel frame: the tangential part changes sign.
            let (n, t) = (sol.normal[k], -sol.tangential[k]);
            let df = (n - c.normal()).hypot(t - c.tangential());
            errors.push(df / mean_force);
            worst = worst.max(df / mean_force);
        }
        if worst > 0.25 {
            failed += 1;
        }
    }
    errors.sort_by(|a, b| a.total_cmp(b));
    let median = errors[errors.len() / 2];
    let p90 = errors[errors.len() * 9 / 10];
    eprintln!(
        "{disks} disks, {} contacts: median {median:.4}, P90 {p90:.4}, {failed} disks failed",
        errors.len()
    );
    assert!(
        failed as f64 <= 0.05 * disks as f64,
        "{failed} of {disks} disks failed"
    );
    assert!(median <= 0.01, "median {median}");
    assert!(p90 <= 0.05, "P90 {p90}");
}
