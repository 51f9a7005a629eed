//! Steps per second of the `hexapod` on a bed against the same bed alone.
//!
//! The robot's cost over the bed is its links' lining circles in the contact search and the
//! pair kernel, the joint step (reduced coordinates, RK4) and the gait's set points; this
//! times the drive phase of a hexapod run against the same settled bed without the robot,
//! interleaved so a slow spell of a shared machine hits both alike.
//!
//! ```text
//! cargo run --release -p regolith-testbeds --example robot_bed_bench -- [LENGTH] [STEPS] [REPEATS] [ONLY]
//! ```
//! LENGTH is the bed's length in metres (1.8: about 10,000 grains at the built-in's depth of
//! 8 cm); threads follow `RAYON_NUM_THREADS` (all cores by default). ONLY (`robot` or `bed`)
//! drives one of the two worlds and leaves the other idle, so that a profiler
//! (`perf record -g`) sees the drive of that world alone.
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

/// CPU time of every thread of this process so far [s] (Linux `schedstat`; `None`
/// elsewhere). On a shared machine it leaves out the time other processes held the cores;
/// with more than one thread it counts the team's waits (spinning) as well.
fn cpu_seconds() -> Option<f64> {
    let mut ns = 0u64;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        ns += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

/// Runs `f` and returns steps per second of wall time and of CPU time (NaN if unknown).
fn timed(steps: u64, f: impl FnOnce()) -> (f64, f64) {
    let (t, cpu) = (Instant::now(), cpu_seconds());
    f();
    let wall = t.elapsed().as_secs_f64();
    let cpu = match (cpu, cpu_seconds()) {
        (Some(a), Some(b)) => b - a,
        _ => f64::NAN,
    };
    (steps as f64 / wall, steps as f64 / cpu)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let length: f64 = arg(1, 1.8);
    let steps: u64 = arg(2, 1000);
    let repeats: usize = arg(3, 5);
    let only = std::env::args().nth(4).unwrap_or_default();
    let (drive_robot, drive_bed) = match only.as_str() {
        "" => (true, true),
        "robot" => (true, false),
        "bed" => (false, true),
        other => {
            eprintln!("argument 4 (ONLY): `{other}` is not `robot` or `bed`");
            std::process::exit(2);
        }
    };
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
    if drive_robot {
        robot
            .advance(settle + 1, &mut |_| {})
            .expect("the robot settles");
    }
    if drive_bed {
        bed.run(settle).expect("the bed settles");
    }

    let rebuilds = |w: &World| w.neighbors.rebuilds;
    let scans = |w: &World| w.neighbors.candidate_builds;
    let (r0, b0) = (rebuilds(&robot.bed.setup.world), rebuilds(&bed));
    let (s0, t0) = (scans(&robot.bed.setup.world), scans(&bed));
    let (mut with_robot, mut alone) = (Vec::new(), Vec::new());
    let (mut robot_cpu, mut bed_cpu) = (Vec::new(), Vec::new());
    for _ in 0..repeats {
        if drive_robot {
            let (wall, cpu) = timed(steps, || {
                robot.advance(steps, &mut |_| {}).expect("the robot drives");
            });
            with_robot.push(wall);
            robot_cpu.push(cpu);
        }
        if drive_bed {
            let (wall, cpu) = timed(steps, || bed.run(steps).expect("the bed runs"));
            alone.push(wall);
            bed_cpu.push(cpu);
        }
    }
    if !(drive_robot && drive_bed) {
        let (name, rates) = if drive_robot {
            ("robot", with_robot)
        } else {
            ("bed", alone)
        };
        println!(
            "{name}_steps_per_second={rates:?} median={:.1}",
            median(rates.clone())
        );
        let (w, r0, s0) = if drive_robot {
            (&robot.bed.setup.world, r0, s0)
        } else {
            (&bed, b0, t0)
        };
        println!(
            "neighbour_rebuilds={} candidate_scans={} (in {} steps)",
            rebuilds(w) - r0,
            scans(w) - s0,
            steps * repeats as u64
        );
        return;
    }
    let (r, b) = (median(with_robot.clone()), median(alone.clone()));
    println!("grains={grains} link_circles={circles} steps={steps} repeats={repeats}");
    println!(
        "neighbour_rebuilds: robot={} bed={} (in {} steps each); candidate_scans: robot={} bed={}",
        rebuilds(&robot.bed.setup.world) - r0,
        rebuilds(&bed) - b0,
        steps * repeats as u64,
        scans(&robot.bed.setup.world) - s0,
        scans(&bed) - t0
    );
    println!("robot_steps_per_second={with_robot:?}");
    println!("bed_steps_per_second={alone:?}");
    println!(
        "median: robot={r:.1} bed={b:.1} ratio={:.3} (best ratio {:.3})",
        r / b,
        with_robot.iter().cloned().fold(0.0, f64::max) / alone.iter().cloned().fold(0.0, f64::max)
    );
    let (rc, bc) = (median(robot_cpu), median(bed_cpu));
    println!(
        "cpu time median: robot={rc:.1} bed={bc:.1} steps per cpu second, ratio={:.3}",
        rc / bc
    );
}
