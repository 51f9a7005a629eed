//! Contact parameters per material pair act on their own pairs only: a grain-wall restitution
//! sets the rebound from a wall while grain-grain collisions keep theirs, a size-class
//! friction sets the Coulomb limit of its pairs, and a table that repeats the single law
//! changes no bit.

use regolith_engine::contact::pairs::{GRAIN_WALL, LARGE_LARGE, SMALL_LARGE};
use regolith_engine::contact::{LawParams, PairMaterials, SizeClasses};
use regolith_engine::{
    Friction, Grain, Integrator, Material, Model, Rolling, Wall, World, WorldConfig,
};

const R: f64 = 0.002;
const M: f64 = 4.0e-3;

fn linear(kn: f64, restitution: Option<f64>) -> Model {
    let mut p = LawParams::default().with("kn", kn).with("kt", 0.5 * kn);
    if let Some(e) = restitution {
        p.set("restitution", e);
    }
    Model::from_name("linear", &p).expect("linear is registered")
}

const FRICTIONLESS: Friction = Friction {
    grain: 0.0,
    wall: 0.0,
    body: 0.0,
};

fn world(material: Material, dt: f64) -> World {
    World::new(WorldConfig {
        dt,
        gravity: [0.0, 0.0],
        material,
        integrator: Integrator::SymplecticEuler,
        skin: None,
    })
}

fn grain(pos: [f64; 2], vel: [f64; 2], radius: f64) -> Grain {
    Grain {
        pos,
        vel,
        omega: 0.0,
        radius,
        mass: M,
    }
}

/// Grain-grain restitution 0.8, grain-wall 0.3 (a per-pair table).
fn two_restitutions() -> Material {
    let mut pairs = PairMaterials::uniform(linear(1e4, Some(0.8)), FRICTIONLESS, Rolling::NONE);
    pairs.laws[GRAIN_WALL as usize] = linear(1e4, Some(0.3));
    Material {
        pairs: Some(pairs),
        ..Material::single(linear(1e4, Some(0.8)), FRICTIONLESS, Rolling::NONE)
    }
}

/// Rebound speed over impact speed of a grain hitting a floor wall head-on at 0.5 m/s.
fn wall_rebound(material: Material) -> f64 {
    let mut w = world(material, 1e-6);
    w.add_grain(grain([0.0, R + 1e-4], [0.0, -0.5], R));
    w.add_wall(Wall::new([-0.01, 0.0], [0.01, 0.0]));
    w.run(6000).unwrap();
    assert!(w.grains.y[0] > R, "left the wall");
    w.grains.vy[0] / 0.5
}

/// Separation speed over approach speed of two equal grains colliding head-on at 0.5 m/s
/// each.
fn pair_rebound(material: Material) -> f64 {
    let mut w = world(material, 1e-6);
    w.add_grain(grain([-R - 5e-5, 0.0], [0.5, 0.0], R));
    w.add_grain(grain([R + 5e-5, 0.0], [-0.5, 0.0], R));
    w.run(6000).unwrap();
    let (a, b) = if w.grains.x[0] < w.grains.x[1] {
        (0, 1)
    } else {
        (1, 0)
    };
    (w.grains.vx[b] - w.grains.vx[a]) / 1.0
}

#[test]
fn grain_wall_restitution_sets_the_wall_rebound_only() {
    let (wall, pair) = (
        wall_rebound(two_restitutions()),
        pair_rebound(two_restitutions()),
    );
    println!("rebound: from the wall {wall:.4} (asked 0.3), grain on grain {pair:.4} (asked 0.8)");
    assert!((wall - 0.3).abs() < 0.005, "wall rebound {wall}");
    assert!((pair - 0.8).abs() < 0.005, "grain rebound {pair}");
    // Without the table the wall takes the grains' restitution.
    let single = Material::single(linear(1e4, Some(0.8)), FRICTIONLESS, Rolling::NONE);
    let plain = wall_rebound(single);
    assert!(
        (plain - 0.8).abs() < 0.005,
        "single-law wall rebound {plain}"
    );
}

/// Two pushed pairs, small-large and large-large, each pressed together at a fixed overlap and
/// sheared at a fixed tangential speed: the spring force grows by K_t v dt per evaluation until
/// it reaches mu F_n (F_n = K_n d), the Coulomb limit of its own pair type, and stays there.
#[test]
fn size_class_friction_sets_each_pairs_coulomb_limit() {
    let (kn, d, v, dt) = (1e4, 1e-5, 0.01, 1e-5);
    let law = Model::from_name(
        "linear",
        &LawParams::default().with("kn", kn).with("kt", 0.5 * kn),
    )
    .unwrap();
    let friction = Friction {
        grain: 0.5,
        wall: 0.5,
        body: 0.5,
    };
    let mut pairs = PairMaterials::uniform(law, friction, Rolling::NONE);
    pairs.friction[SMALL_LARGE as usize] = 0.2;
    pairs.friction[LARGE_LARGE as usize] = 0.7;
    pairs.sizes = SizeClasses::Midway;
    let material = Material {
        pairs: Some(pairs),
        ..Material::single(law, friction, Rolling::NONE)
    };
    let mut w = world(material, dt);
    let (small, large) = (R, 2.0 * R);
    // Pair A: small at left, large at right (x axis); pair B: two large, far away.
    w.add_grain(grain([0.0, 0.0], [0.0, v], small));
    w.add_grain(grain([small + large - d, 0.0], [0.0, 0.0], large));
    w.add_grain(grain([1.0, 0.0], [0.0, v], large));
    w.add_grain(grain([1.0 + 2.0 * large - d, 0.0], [0.0, 0.0], large));
    // Tangential over normal force on the left grain of the pair starting at `left_x` (the
    // pair lies along x: F_n is F_x, F_t is F_y).
    let ratio = |w: &World, left_x: f64| -> f64 {
        let k = (0..w.grains.len())
            .find(|&k| (w.grains.x[k] - left_x).abs() < 1e-9)
            .expect("the left grain of the pair");
        (w.grains.fy[k] / w.grains.fx[k]).abs()
    };
    let (mut first_a, mut first_b) = (None, None);
    for step in 1..=200usize {
        w.compute_forces();
        let (ra, rb) = (ratio(&w, 0.0), ratio(&w, 1.0));
        assert!(ra <= 0.2 * (1.0 + 1e-9), "small-large above its cap: {ra}");
        assert!(rb <= 0.7 * (1.0 + 1e-9), "large-large above its cap: {rb}");
        if first_a.is_none() && ra >= 0.2 * (1.0 - 1e-9) {
            first_a = Some(step);
        }
        if first_b.is_none() && rb >= 0.7 * (1.0 - 1e-9) {
            first_b = Some(step);
        }
    }
    // Sticking ends when K_t v dt n >= mu K_n d: n = mu K_n d / (K_t v dt) (+1 for the
    // build's own evaluation at dt = 0, which does not advance the spring).
    let steps = |mu: f64| (mu * kn * d / (0.5 * kn * v * dt)).ceil() as usize;
    println!(
        "sliding from evaluation {first_a:?} (small-large, expected {}), {first_b:?} \
         (large-large, expected {})",
        steps(0.2),
        steps(0.7)
    );
    let (a, b) = (
        first_a.expect("small-large slides"),
        first_b.expect("large-large slides"),
    );
    assert!(a.abs_diff(steps(0.2)) <= 1, "small-large: {a}");
    assert!(b.abs_diff(steps(0.7)) <= 1, "large-large: {b}");
}

/// A bed of grains colliding with each other and the walls, stepped with the single law and
/// with a per-pair table that repeats it: every position and velocity is bit-identical.
#[test]
fn a_table_that_repeats_the_single_law_changes_no_bit() {
    let law = linear(1e4, Some(0.5));
    let friction = Friction {
        grain: 0.6,
        wall: 0.4,
        body: 0.3,
    };
    let run = |pairs: Option<PairMaterials>| -> Vec<u64> {
        let material = Material {
            pairs,
            ..Material::single(law, friction, Rolling::NONE)
        };
        let mut w = World::new(WorldConfig {
            dt: 1e-5,
            gravity: [0.0, -9.81],
            material,
            integrator: Integrator::SymplecticEuler,
            skin: None,
        });
        for k in 0..40 {
            let (col, row) = ((k % 8) as f64, (k / 8) as f64);
            let r = if k % 3 == 0 { 1.5 * R } else { R };
            w.add_grain(grain(
                [0.006 + col * 0.0065, 0.004 + row * 0.0065],
                [0.1 * (col - 3.5), 0.0],
                r,
            ));
        }
        for wall in regolith_engine::walls::open_box(0.0, 0.06, 0.0, 0.2) {
            w.add_wall(wall);
        }
        w.run(3000).unwrap();
        let g = &w.grains;
        [&g.x, &g.y, &g.vx, &g.vy, &g.omega]
            .iter()
            .flat_map(|v| v.iter().map(|x| x.to_bits()))
            .collect()
    };
    let single = run(None);
    assert_eq!(
        single,
        run(Some(PairMaterials::uniform(law, friction, Rolling::NONE)))
    );
    // And the check can tell: another wall friction changes the bits.
    let mut other = PairMaterials::uniform(law, friction, Rolling::NONE);
    other.friction[GRAIN_WALL as usize] = 0.1;
    assert_ne!(single, run(Some(other)));
}

/// Rolling moment on each grain of a spinning grain pressed into a floor wall and of a
/// spinning grain pressed against another, both at overlap `d` with no friction: spun fast
/// enough, each moment is at its cap mu_r R_eff F_n (seed Eq. 2.13), F_n = K_n d, with R_eff = r
/// against the wall and r/2 between equal grains, and mu_r of its own pair type.
fn rolling_moments(material: Material) -> (f64, f64) {
    let (d, spin) = (1e-5, 1e5);
    let mut w = world(material, 1e-5);
    w.add_grain(Grain {
        omega: spin,
        ..grain([0.0, R - d], [0.0; 2], R)
    });
    w.add_wall(Wall::new([-0.01, 0.0], [0.01, 0.0]));
    let x = 0.05;
    w.add_grain(Grain {
        omega: spin,
        ..grain([x, 0.5], [0.0; 2], R)
    });
    w.add_grain(grain([x + 2.0 * R - d, 0.5], [0.0; 2], R));
    w.compute_forces();
    (w.grains.torque[0].abs(), w.grains.torque[1].abs())
}

#[test]
fn grain_wall_rolling_friction_caps_the_wall_moment_only() {
    let (kn, d) = (1e4, 1e-5);
    let law = linear(kn, None);
    let rolling = |mu_r: f64| Rolling::with_default_stiffness(mu_r, kn);
    let mut pairs = PairMaterials::uniform(law, FRICTIONLESS, rolling(0.05));
    pairs.rolling[GRAIN_WALL as usize] = rolling(0.3);
    let per_pair = Material {
        pairs: Some(pairs),
        ..Material::single(law, FRICTIONLESS, rolling(0.05))
    };
    let (wall, grain) = rolling_moments(per_pair);
    let cap = |mu_r: f64, reff: f64| mu_r * reff * kn * d;
    println!(
        "rolling moment: wall {wall:.4e} (cap {:.4e}), grain {grain:.4e} (cap {:.4e})",
        cap(0.3, R),
        cap(0.05, 0.5 * R)
    );
    assert!(
        (wall - cap(0.3, R)).abs() < 1e-9 * cap(0.3, R),
        "wall {wall}"
    );
    assert!(
        (grain - cap(0.05, 0.5 * R)).abs() < 1e-9 * cap(0.05, 0.5 * R),
        "grain {grain}"
    );
    // Without the table the wall takes the grains' mu_r.
    let (plain, _) = rolling_moments(Material::single(law, FRICTIONLESS, rolling(0.05)));
    assert!(
        (plain - cap(0.05, R)).abs() < 1e-9 * cap(0.05, R),
        "single {plain}"
    );
    // Rolling only on the walls also turns the kernel's rolling term on.
    let mut walls_only = PairMaterials::uniform(law, FRICTIONLESS, Rolling::NONE);
    walls_only.rolling[GRAIN_WALL as usize] = rolling(0.3);
    let m = Material {
        pairs: Some(walls_only),
        ..Material::single(law, FRICTIONLESS, Rolling::NONE)
    };
    let (wall, grain) = rolling_moments(m);
    assert!(
        (wall - cap(0.3, R)).abs() < 1e-9 * cap(0.3, R),
        "walls only {wall}"
    );
    assert_eq!(grain, 0.0);
}
