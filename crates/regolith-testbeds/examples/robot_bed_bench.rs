//! Steps per second of the `hexapod` on a bed against the same bed alone.
//!
//! The robot's cost over the bed is its links' lining circles in the contact search and the
//! pair kernel, the joint step (reduced coordinates, RK4) and the gait's set points; this
//! times the drive phase of a hexapod run against the same settled bed without the robot,
//! interleaved so a slow spell of a shared machine hits both alike.
//!
//! ```text
//! cargo run --release -p regolith-testbeds --example robot_bed_bench -- [LENGTH] [STEPS] [REPEATS]
//! ```
//! LENGTH is the bed's length in metres (1.8: about 10,000 grains at the built-in's depth of
//! 8 cm); threads follow `RAYON_NUM_THREADS` (all cores by default).
use regolith_engine::{World, WorldConfig};
use regolith_testbeds::phased::PhasedRun;
use regolith_testbeds::robot::build::robot_world;
use regolith_testbeds::robot::hexapod;
use regolith_testbeds::robot::run::RobotDrive;
use std::time::Instant;

fn arg<T: std::str::FromStr>(k: usize, default: T) -> T {
    std::env::args()
        .nth(k)
        .map(|s| {
            s.parse()
                .unwrap_or_else(|_| panic!("argument {k}: not a number: {s}"))
        })
        .unwrap_or(default)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let length: f64 = arg(1, 1.8);
    let steps: u64 = arg(2, 1000);
    let repeats: usize = arg(3, 5);
    let mut p = hexapod();
    p.bed.length = length;
    p.duration = 1.0 + (steps as f64 * repeats as f64) * p.integrator.dt;
    let setup = robot_world(&p).expect("the hexapod on this bed is valid");
    let grains = setup.world.grains.len();

    // The same bed, poured with the same seed, in the same walls, without the robot.
    let mut bed = World::new(WorldConfig {
        dt: setup.world.dt,
        gravity: setup.world.gravity,
        material: setup.world.material,
        integrator: setup.world.integrator.clone(),
        skin: None,
    });
    p.bed.pour(&mut bed, |r| p.grain_mass(r));
    for w in &setup.world.walls {
        bed.add_wall(w.clone());
    }
    // The world's elements are the grains and the links' lining circles.
    let circles = grains - bed.grains.len();
    let grains = bed.grains.len();

    let settle = setup.steps.0;
    let mut robot = PhasedRun::<RobotDrive>::new(setup);
    eprintln!("settling both beds ({grains} grains, {circles} link circles, {settle} steps)...");
    // The settle, and the drive's first row (which takes no step).
    robot
        .advance(settle + 1, &mut |_| {})
        .expect("the robot settles");
    bed.run(settle).expect("the bed settles");

    let rebuilds = |w: &World| w.neighbors.rebuilds;
    let (r0, b0) = (rebuilds(&robot.bed.setup.world), rebuilds(&bed));
    let (mut with_robot, mut alone) = (Vec::new(), Vec::new());
    for _ in 0..repeats {
        let t = Instant::now();
        robot.advance(steps, &mut |_| {}).expect("the robot drives");
        with_robot.push(steps as f64 / t.elapsed().as_secs_f64());
        let t = Instant::now();
        bed.run(steps).expect("the bed runs");
        alone.push(steps as f64 / t.elapsed().as_secs_f64());
    }
    let (r, b) = (median(with_robot.clone()), median(alone.clone()));
    println!("grains={grains} link_circles={circles} steps={steps} repeats={repeats}");
    println!(
        "neighbour_rebuilds: robot={} bed={} (in {} steps each)",
        rebuilds(&robot.bed.setup.world) - r0,
        rebuilds(&bed) - b0,
        steps * repeats as u64
    );
    println!("robot_steps_per_second={with_robot:?}");
    println!("bed_steps_per_second={alone:?}");
    println!(
        "median: robot={r:.1} bed={b:.1} ratio={:.3} (best ratio {:.3})",
        r / b,
        with_robot.iter().cloned().fold(0.0, f64::max) / alone.iter().cloned().fold(0.0, f64::max)
    );
}
