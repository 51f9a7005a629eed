//! The energy budget closes: analytic single contacts, a settling bed, the pendulum and the
//! wheel; tracking changes no result, at 1 or 2 threads.

use regolith_engine::{
    Damping, Friction, Grain, Integrator, Linear, Material, Model, Rolling, Wall, World,
    WorldConfig,
};
use regolith_testbeds::observe::energy::EnergyObserver;
use regolith_testbeds::params::table_3_2_material;
use regolith_testbeds::pendulum::{pendulum_world, PendulumParams};
use regolith_testbeds::wheel::{WheelParams, WheelSim};

const M: f64 = 4.0e-3;
const R: f64 = 0.002;
const KN: f64 = 1.0e4;

fn frictionless(damping: Damping) -> Material {
    Material {
        pairs: None,
        model: Model::Linear(Linear {
            kn: KN,
            kt: 0.5 * KN,
            damping,
        }),
        friction: Friction {
            grain: 0.0,
            wall: 0.0,
            body: 0.0,
        },
        rolling: Rolling::NONE,
    }
}

/// A grain hitting a floor wall head-on at 0.5 m/s without gravity; returns the world after
/// it has left the wall and the observer.
fn bounce(damping: Damping, dt: f64) -> (World, EnergyObserver) {
    let mut w = World::new(WorldConfig {
        dt,
        gravity: [0.0, 0.0],
        material: frictionless(damping),
        integrator: Integrator::SymplecticEuler,
        skin: None,
    });
    w.add_grain(Grain {
        pos: [0.0, R + 1e-4],
        vel: [0.0, -0.5],
        omega: 0.0,
        radius: R,
        mass: M,
    });
    w.add_wall(Wall::new([-0.01, 0.0], [0.01, 0.0]));
    let obs = EnergyObserver::start(&mut w);
    // 0.2 ms to the wall, about 2 ms in contact.
    w.run((0.006 / dt).round() as u64).unwrap();
    assert!(
        w.grains.vy[0] > 0.0 && w.grains.y[0] > R + 1e-4,
        "left the wall"
    );
    (w, obs)
}

/// Seed Eq. 2.9-2.10: a dashpot tuned for restitution e takes (1 - e^2) of the impact energy.
#[test]
fn bounce_dissipates_one_minus_e_squared() {
    let e = 0.5;
    let (w, obs) = bounce(Damping::from_restitution(e), 1e-6);
    let ke_in = 0.5 * M * 0.25;
    let b = w.energy();
    // The restitution the engine derives the damping for (seed Eq. 2.9-2.10 as implemented).
    let expected = (1.0 - e * e) * ke_in;
    let err = (b.dissipated_damping - expected).abs() / expected;
    let c = obs.closure(&w);
    println!(
        "bounce e = {e}: dissipated {:.6e} J, (1 - e^2) KE {:.6e} J, error {err:.2e}, \
         residual {:.2e}",
        b.dissipated_damping,
        expected,
        c.relative()
    );
    assert!(b.dissipated_friction == 0.0 && b.elastic == 0.0);
    assert!(
        err < 1e-3,
        "dissipated {} vs {}",
        b.dissipated_damping,
        expected
    );
    assert!(c.relative() < 1e-4, "residual {}", c.relative());
    assert_eq!(w.energy_mismatches(), 0);
}

/// Without damping a linear contact gives back what it took: symplectic Euler's energy error
/// over a whole contact is O(dt^2), so halving dt quarters the residual.
#[test]
fn undamped_bounce_conserves_energy() {
    let ke_in = 0.5 * M * 0.25;
    let rel = |dt: f64| {
        let (w, obs) = bounce(Damping::absolute(0.0, 0.0), dt);
        let b = w.energy();
        assert_eq!(b.dissipated_damping + b.dissipated_friction, 0.0);
        obs.closure(&w).residual.abs() / ke_in
    };
    let (coarse, fine) = (rel(2e-5), rel(1e-5));
    println!("undamped bounce: |residual| / KE {coarse:.2e} at dt 2e-5, {fine:.2e} at 1e-5");
    assert!(coarse < 1e-3 && fine < coarse / 3.0, "{coarse} {fine}");
}

/// A loose square stack of grains in a box falls and settles: gravitational energy goes to
/// the dashpots and friction.
fn settling_bed() -> World {
    bed_of(12, 10)
}

/// `nx` x `ny` grains of the settling bed.
fn bed_of(nx: usize, ny: usize) -> World {
    let mut w = World::new(WorldConfig {
        dt: 1e-4,
        gravity: [0.0, -9.81],
        material: table_3_2_material(),
        integrator: Integrator::SymplecticEuler,
        skin: None,
    });
    let pitch = 2.4 * R;
    for row in 0..ny {
        for k in 0..nx {
            // A small deterministic sideways shuffle so the stack does not stay a column.
            let jiggle = 0.1 * R * (((row * 7 + k * 3) % 5) as f64 - 2.0);
            w.add_grain(Grain {
                pos: [
                    2.0 * R + k as f64 * pitch + jiggle,
                    2.0 * R + row as f64 * pitch,
                ],
                vel: [0.0; 2],
                omega: 0.0,
                radius: R * (0.9 + 0.02 * ((row + k) % 5) as f64),
                mass: M,
            });
        }
    }
    let length = 2.0 * R + nx as f64 * pitch + 2.0 * R;
    for wall in regolith_engine::walls::open_box(0.0, length, 0.0, 0.2) {
        w.add_wall(wall);
    }
    w
}

/// The residual is the integrator's error: it shrinks with dt.
#[test]
fn settling_bed_residual_shrinks_with_dt() {
    let mut last = f64::INFINITY;
    for dt in [1e-4, 5e-5, 2.5e-5] {
        let mut w = settling_bed();
        w.dt = dt;
        let obs = EnergyObserver::start(&mut w);
        w.run((0.4 / dt) as u64).unwrap();
        let rel = obs.residual(&w);
        println!("settling bed at dt {dt:.1e}: residual {rel:.2e}");
        assert!(rel < last, "{rel} after {last}");
        last = rel;
    }
}

#[test]
fn settling_bed_budget_closes() {
    let mut w = settling_bed();
    let obs = EnergyObserver::start(&mut w);
    let mut worst = 0.0f64;
    for _ in 0..40 {
        w.run(100).unwrap();
        worst = worst.max(obs.residual(&w));
    }
    let c = obs.closure(&w);
    let b = w.energy();
    println!(
        "settling bed: released {:.4e} J, damping {:.4e}, friction {:.4e}, KE {:.2e}, \
         elastic {:.2e}, residual {:.2e} (worst sample {worst:.2e})",
        -(b.gravitational - obs.start_budget().gravitational),
        b.dissipated_damping,
        b.dissipated_friction,
        b.kinetic + b.rotational,
        b.elastic,
        c.relative()
    );
    assert!(b.dissipated_friction > 0.0 && b.dissipated_damping > 0.0);
    // The spec is the budget of the settled bed; `worst` (early samples, when little energy
    // has been released yet) is printed for the record.
    assert!(c.relative() < 0.01, "{c:?} worst {worst}");
    assert_eq!(w.energy_mismatches(), 0);
}

/// Hertz-Mindlin with restitution damping and rolling resistance: the same bed with the
/// other law's terms, at 0.2 and 0.05 of the stable step.
#[test]
fn settling_bed_hertz_rolling_budget_closes() {
    let mut rels = Vec::new();
    for f in [0.2, 0.05] {
        let mut w = settling_bed();
        let mut mat = table_3_2_material();
        let law =
            regolith_engine::HertzMindlin::from_material(5e6, 0.3, Damping::from_restitution(0.5));
        mat.model = Model::HertzMindlin(law);
        mat.rolling = Rolling::with_default_stiffness(0.1, KN);
        w.material = mat;
        w.dt = f * w.stable_dt();
        let obs = EnergyObserver::start(&mut w);
        w.run((0.3 / w.dt) as u64).unwrap();
        let c = obs.closure(&w);
        let b = w.energy();
        println!(
            "hertz + rolling bed (dt {:.2e}): damping {:.4e}, friction {:.4e}, elastic {:.2e}, \
             residual {:.2e}",
            w.dt,
            b.dissipated_damping,
            b.dissipated_friction,
            b.elastic,
            c.relative()
        );
        assert_eq!(w.energy_mismatches(), 0);
        rels.push(c.relative());
    }
    assert!(rels[1] < 0.01 && rels[1] < rels[0], "{rels:?}");
}

/// Positions after a run, in id order, bit for bit.
fn state(w: &World) -> Vec<u64> {
    let g = &w.grains;
    g.index_by_id()
        .into_iter()
        .flat_map(|i| [g.x[i], g.y[i], g.vx[i], g.omega[i], g.fx[i]])
        .map(f64::to_bits)
        .collect()
}

#[test]
fn tracking_changes_nothing_at_one_or_two_threads() {
    let run = |threads: usize, track: bool| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            // Enough pairs for several chunks of the accounting pass.
            let mut w = bed_of(60, 40);
            w.track_energy(track);
            w.run(1500).unwrap();
            assert!(
                w.neighbors.pairs.i.len() > 4096,
                "{}",
                w.neighbors.pairs.i.len()
            );
            let e = w.energy();
            (
                state(&w),
                [e.dissipated_damping, e.elastic].map(f64::to_bits),
            )
        })
    };
    let (a, ea) = run(1, false);
    let (b, eb) = run(1, true);
    let (c, ec) = run(2, true);
    assert!(a == b && b == c, "tracking or threads changed the run");
    assert_eq!(eb, ec, "the budget depends on the thread count");
    assert!(f64::from_bits(ea[0]).is_nan(), "not tracked: NaN");
}

#[test]
fn pendulum_budget_closes() {
    let p = PendulumParams {
        settle_time: 0.02,
        duration: Some(0.08),
        ..PendulumParams::default()
    };
    let mut setup = pendulum_world(&p).unwrap();
    let w = &mut setup.world;
    w.run(setup.settle_steps).unwrap();
    let obs = EnergyObserver::start(w);
    w.run(setup.drive_steps).unwrap();
    let c = obs.closure(w);
    let b = w.energy();
    println!(
        "pendulum ({} grains, {} steps): drive work {:.4e} J, damping {:.4e}, friction {:.4e}, \
         stored {:.3e}, residual {:.2e}",
        w.grain_count(),
        setup.drive_steps,
        c.input,
        b.dissipated_damping,
        b.dissipated_friction,
        c.stored,
        c.relative()
    );
    assert!(c.input > 0.0 && b.work_loads == 0.0, "the bar does work");
    assert!(c.relative() < 0.01, "{c:?}");
    assert_eq!(w.energy_mismatches(), 0);
}

#[test]
fn wheel_budget_closes() {
    let mut p = WheelParams {
        settle_time: 0.1,
        duration: 0.2,
        ..WheelParams::default()
    };
    p.bed.length = 0.6;
    p.bed.depth = 0.05;
    let mut sim = WheelSim::new(p).unwrap();
    let obs = EnergyObserver::start(&mut sim.world);
    sim.settle(|_| {}).unwrap();
    let settled = obs.closure(&sim.world);
    sim.drive_steps(u64::MAX, |_| {}).unwrap();
    let c = obs.closure(&sim.world);
    let b = sim.world.energy();
    println!(
        "wheel ({} grains): settle residual {:.2e}; after drive: loads {:.4e} J, drives \
         {:.4e} J, damping {:.4e}, friction {:.4e}, stored {:.3e}, residual {:.2e}",
        sim.world.grain_count(),
        settled.relative(),
        b.work_loads,
        b.work_drives,
        b.dissipated_damping,
        b.dissipated_friction,
        c.stored,
        c.relative()
    );
    assert!(settled.relative() < 0.01, "{settled:?}");
    assert!(c.relative() < 0.01, "{c:?}");
    assert_eq!(sim.world.energy_mismatches(), 0);
}

/// Two grains that start overlapping push apart: the budget starts from their spring energy
/// (before the first step, when there are no neighbour lists yet) and ends in kinetic energy.
#[test]
fn initial_overlap_is_counted() {
    let mut w = World::new(WorldConfig {
        dt: 1e-6,
        gravity: [0.0, 0.0],
        material: frictionless(Damping::absolute(0.0, 0.0)),
        integrator: Integrator::SymplecticEuler,
        skin: None,
    });
    for x in [0.0, 2.0 * R - 1e-4] {
        w.add_grain(Grain {
            pos: [x, 0.0],
            vel: [0.0; 2],
            omega: 0.0,
            radius: R,
            mass: M,
        });
    }
    let obs = EnergyObserver::start(&mut w);
    let e0 = 0.5 * KN * 1e-8;
    assert!((obs.start_budget().elastic - e0).abs() < 1e-12 * e0);
    w.run(3000).unwrap();
    let b = w.energy();
    let rel = obs.closure(&w).residual.abs() / e0;
    println!(
        "initial overlap: KE {:.6e} J of {e0:.6e} J, residual {rel:.2e}",
        b.kinetic
    );
    assert!(b.elastic == 0.0 && rel < 1e-3, "{rel}");
}

/// A free rigid body (three circles, under gravity) dropped onto the settling bed: its
/// kinetic and potential energy belong to the system, so the budget still closes.
#[test]
fn free_body_dropped_on_a_bed_budget_closes() {
    use regolith_engine::{Body, BodyCircle};
    let mut w = settling_bed();
    let circles = [-1.5, 0.0, 1.5]
        .map(|x| BodyCircle {
            local: [x * 2.0 * R, 0.0],
            radius: 2.0 * R,
        })
        .to_vec();
    let mut body = Body::new("clump", [0.03, 0.06], 0.05, 2e-6, circles);
    body.vel = [0.1, 0.0];
    body.omega = 5.0;
    w.add_body(body);
    let obs = EnergyObserver::start(&mut w);
    w.run(4000).unwrap();
    let c = obs.closure(&w);
    let b = &w.bodies[0];
    println!(
        "free body on bed: body at y {:.4} m, released {:.4e} J, residual {:.2e}",
        b.pos[1],
        -c.stored,
        c.relative()
    );
    assert!(b.pos[1] < 0.05, "the body fell onto the bed");
    assert!(c.relative() < 0.01, "{c:?}");
    assert_eq!(w.energy_mismatches(), 0);
}

/// Per-pair materials: a bidisperse bed whose small-large contacts are stiffer and slide
/// sooner, whose walls take a restitution-derived damping (the grains keep Table 3.2's
/// absolute one), whose large-large contacts are rougher and which has rolling resistance on
/// the walls and between large grains only. The budget closes as the single
/// law's does, and the energy pass reproduces every force the kernel applied.
#[test]
fn bidisperse_bed_with_pair_materials_budget_closes() {
    use regolith_engine::contact::pairs::{GRAIN_WALL, LARGE_LARGE, SMALL_LARGE};
    use regolith_engine::contact::{LawParams, PairMaterials, SizeClasses};
    let base = table_3_2_material();
    let law = |p: LawParams| Model::from_name("linear", &p).unwrap();
    let mut pairs = PairMaterials::uniform(base.model, base.friction, base.rolling);
    pairs.laws[SMALL_LARGE as usize] = law(LawParams::default()
        .with("kn", 2e4)
        .with("kt", 1e3)
        .with("cn", 8.97)
        .with("ct", 2.01));
    pairs.friction[SMALL_LARGE as usize] = 0.3;
    pairs.laws[GRAIN_WALL as usize] = law(LawParams::default()
        .with("kn", 1e4)
        .with("kt", 500.0)
        .with("restitution", 0.3));
    pairs.friction[LARGE_LARGE as usize] = 0.9;
    // Rolling resistance on two pair types only: the energy pass reads each pair's own.
    pairs.rolling[LARGE_LARGE as usize] = Rolling::with_default_stiffness(0.1, 1e4);
    pairs.rolling[GRAIN_WALL as usize] = Rolling::with_default_stiffness(0.2, 1e4);
    pairs.sizes = SizeClasses::Midway;
    let mut w = World::new(WorldConfig {
        dt: 5e-5,
        gravity: [0.0, -9.81],
        material: Material {
            pairs: Some(pairs),
            ..base
        },
        integrator: Integrator::SymplecticEuler,
        skin: None,
    });
    let pitch = 3.0 * R;
    for row in 0..8 {
        for k in 0..10 {
            let jiggle = 0.1 * R * (((row * 7 + k * 3) % 5) as f64 - 2.0);
            let r = if (row + k) % 2 == 0 {
                0.8 * R
            } else {
                1.25 * R
            };
            w.add_grain(Grain {
                pos: [
                    2.0 * R + k as f64 * pitch + jiggle,
                    2.0 * R + row as f64 * pitch,
                ],
                vel: [0.0; 2],
                omega: 0.0,
                radius: r,
                mass: M * (r / R) * (r / R),
            });
        }
    }
    for wall in regolith_engine::walls::open_box(0.0, 4.0 * R + 10.0 * pitch, 0.0, 0.2) {
        w.add_wall(wall);
    }
    let obs = EnergyObserver::start(&mut w);
    w.run(8000).unwrap();
    let c = obs.closure(&w);
    let b = w.energy();
    println!(
        "bidisperse bed with pair materials: damping {:.4e} J, friction {:.4e} J, residual {:.2e}",
        b.dissipated_damping,
        b.dissipated_friction,
        c.relative()
    );
    let kinds = &w.neighbors.pairs.kind;
    assert!(
        kinds.contains(&SMALL_LARGE) && kinds.contains(&LARGE_LARGE),
        "both size pairs met"
    );
    assert!(b.dissipated_friction > 0.0 && b.dissipated_damping > 0.0);
    assert!(c.relative() < 0.01, "{c:?}");
    assert_eq!(w.energy_mismatches(), 0);
}
