//! Measures the issue-4 scenarios in release: wall time and the expected behaviour (pendulum
//! torque peak at impact and decay, high-force grains, means against speed; column runout
//! against aspect ratio; projectile penetration).
//!
//! `cargo run --release -p regolith --example appendages -- [pendulum|projectile|column|all]
//! [--omega W ...] [--aspect A ...] [--width L0]`

use regolith_testbeds::column::{column_world, run_column, ColumnParams};
use regolith_testbeds::pendulum::{pendulum_world, run_pendulum, PendulumParams};
use regolith_testbeds::projectile::{projectile_world, run_projectile, ProjectileParams};

fn list(args: &[String], flag: &str) -> Vec<f64> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < args.len() {
        if args[k] == flag {
            k += 1;
            while k < args.len() && !args[k].starts_with("--") {
                out.push(args[k].parse().expect("number"));
                k += 1;
            }
        } else {
            k += 1;
        }
    }
    out
}

fn pendulum(omegas: &[f64], experiment: bool) {
    for &w in omegas {
        let mut p = if experiment {
            PendulumParams::experiment()
        } else {
            PendulumParams::default()
        };
        p.omega = w;
        let setup = pendulum_world(&p).expect("valid");
        let (grains, circles) = (
            setup.world.grain_count(),
            setup.world.bodies[0].circles.len(),
        );
        let run = run_pendulum(setup, |_| {}).expect("run");
        let s = run.summary;
        println!(
            "pendulum omega={w} grains={grains} bar_circles={circles} wall={:.2}s steps={} \
             impact_time={:.4} peak_torque={:.4e} at {:.4} mean_torque={:.4e} \
             mean_reaction_force={:.4e} mean_power={:.4e} last_contact={:.4} \
             peak_high_force={} at {:.4}",
            s.wall_seconds,
            s.steps,
            s.impact_time,
            s.peak_torque,
            s.peak_torque_time,
            s.mean_torque,
            s.mean_reaction_force,
            s.mean_power,
            s.last_contact_time,
            s.peak_high_force_grains,
            s.peak_high_force_time
        );
        // Torque and high-force grains over thirds of the contact window.
        let (t0, t1) = (s.impact_time, s.last_contact_time);
        let third = (t1 - t0) / 3.0;
        for k in 0..3 {
            let (a, b) = (t0 + k as f64 * third, t0 + (k + 1) as f64 * third);
            let rows: Vec<_> = run.rows.iter().filter(|r| r.t >= a && r.t < b).collect();
            let n = rows.len().max(1) as f64;
            let mt = rows.iter().map(|r| r.torque).sum::<f64>() / n;
            let mx = rows
                .iter()
                .map(|r| r.torque)
                .fold(f64::NEG_INFINITY, f64::max);
            let hf = rows.iter().map(|r| r.high_force_grains).sum::<f64>() / n;
            println!(
                "  window third {k}: t {a:.4}-{b:.4}: mean torque {mt:.4e} max {mx:.4e} \
                 mean high-force grains {hf:.1}"
            );
        }
    }
}

fn column(aspects: &[f64], width: f64) {
    for &a in aspects {
        let p = ColumnParams {
            aspect: a,
            width,
            ..Default::default()
        };
        let setup = column_world(&p).expect("valid");
        let generated = setup.world.grain_count();
        let run = run_column(setup, |_| {}).expect("run");
        let s = run.summary;
        println!(
            "column a={a} L0={width} generated={generated} grains={} wall={:.2}s steps={} \
             initial_height/L0={:.3} runout_normalized={:.3} final_height_normalized={:.3} \
             stop_time={:.3} at_rest={}",
            s.grains,
            s.wall_seconds,
            s.steps,
            s.initial_height / width,
            s.runout_normalized,
            s.final_height_normalized,
            s.stop_time,
            s.at_rest
        );
    }
}

fn projectile(args: &[String]) {
    let mut p = if args.iter().any(|a| a == "--hex") {
        ProjectileParams::hexagonal()
    } else {
        ProjectileParams::default()
    };
    if let Some(&x) = list(args, "--play").first() {
        p.play = x;
    }
    if let Some(&x) = list(args, "--x").first() {
        p.x = Some(x);
    }
    if let Some(&x) = list(args, "--speed").first() {
        p.speed = x;
    }
    if let Some(&x) = list(args, "--rmin").first() {
        p.radius_min = Some(x);
    }
    if let Some(&x) = list(args, "--settle").first() {
        p.settle_time = x;
    }
    if let Some(&x) = list(args, "--kn").first() {
        p.material.law.set("kn", x).set("kt", 0.75 * x);
        p.integrator.dt = 0.15 * (p.grain_mass() / x).sqrt();
    }
    let setup = projectile_world(&p).expect("valid");
    let grains = setup.world.grain_count();
    let run = run_projectile(setup, |_| {}).expect("run");
    let s = run.summary;
    println!(
        "projectile grains={grains} wall={:.2}s steps={} impact_speed={:.3} final_speed={:.3} \
         penetration={:.4} max_penetration={:.4} impact_time={:.5}",
        s.wall_seconds,
        s.steps,
        s.impact_speed,
        s.final_speed,
        s.penetration,
        s.max_penetration,
        s.impact_time
    );
    for r in run.rows.iter().step_by(25) {
        println!(
            "  t={:.4} y={:.4} speed={:.3} penetration={:.4}",
            r.t, r.y, r.speed, r.penetration
        );
    }
}

fn probe() {
    use regolith_engine::{Body, BodyCircle, Grain, World, WorldConfig};
    let p = ProjectileParams::default();
    let setup = projectile_world(&p).expect("valid");
    let mut w = World::new(WorldConfig {
        dt: p.integrator.dt,
        gravity: [0.0, 0.0],
        material: setup.world.material,
        integrator: regolith_engine::Integrator::SymplecticEuler,
        skin: None,
    });
    w.add_grain(Grain {
        pos: [0.0, 0.0],
        vel: [0.0; 2],
        omega: 0.0,
        radius: 0.003,
        mass: p.grain_mass(),
    });
    let mp = p.projectile_mass();
    let mut b = Body::new(
        "ball",
        [0.0, 0.0081],
        mp,
        0.4 * mp * 25e-6,
        vec![BodyCircle {
            local: [0.0, 0.0],
            radius: 0.005,
        }],
    );
    b.vel = [0.0, -10.0];
    w.add_body(b);
    w.run(20000).unwrap();
    println!(
        "probe: ball vy={:.4} grain vy={:.4} expected ball {:.4} grain {:.4}",
        w.bodies[0].vel[1],
        w.grains.vy[0],
        -10.0 * (mp - 0.8 * p.grain_mass()) / (mp + p.grain_mass()),
        -10.0 * 1.8 * mp / (mp + p.grain_mass())
    );
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("probe") {
        probe();
        return;
    }
    let args: Vec<String> = std::env::args().skip(1).collect();
    let what = args.first().map(String::as_str).unwrap_or("all");
    let mut omegas = list(&args, "--omega");
    if omegas.is_empty() {
        omegas = vec![10.0];
    }
    let mut aspects = list(&args, "--aspect");
    if aspects.is_empty() {
        aspects = vec![2.0];
    }
    let width = list(&args, "--width").first().copied().unwrap_or(0.15);
    let experiment = args.iter().any(|a| a == "--experiment");
    if what == "pendulum" || what == "all" {
        pendulum(&omegas, experiment);
    }
    if what == "projectile" || what == "all" {
        projectile(&args);
    }
    if what == "column" || what == "all" {
        column(&aspects, width);
    }
}
