//! Measures a wheel run: `cargo run --release --example wheel_run -- [key=value]...`
//! (keys: duration, settle_time, threads, lug_length, lug_width, lugs, traction_load, mode,
//! slip, omega, gain, length, depth). Prints the settle report, the omega band in steady
//! travel, the summary and the timing.
use regolith_testbeds::control::ControlMode;
use regolith_testbeds::params::Keyword;
use regolith_testbeds::wheel::{run_wheel, WheelParams};

fn main() {
    let mut p = WheelParams::default();
    let mut threads = 2usize;
    for a in std::env::args().skip(1) {
        let (k, v) = a.split_once('=').expect("key=value");
        let f = || v.parse::<f64>().expect("number");
        match k {
            "duration" => p.duration = f(),
            "settle_time" => p.settle_time = f(),
            "threads" => threads = f() as usize,
            "lug_length" => p.wheel.lug_length = f(),
            "lug_width" => p.wheel.lug_width = f(),
            "lugs" => p.wheel.lugs = f() as i64,
            "traction_load" => p.control.traction_load = f(),
            "mode" => p.control.mode = ControlMode::from_name(v).expect("a control mode"),
            "slip" => p.control.slip = f(),
            "omega" => p.control.omega = f(),
            "gain" => p.control.gain = f(),
            "length" => p.bed.length = f(),
            "depth" => p.bed.depth = f(),
            _ => panic!("unknown key {k}"),
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut rebuilds = 0usize;
    let run = pool
        .install(|| run_wheel(&p, |_, w| rebuilds = w.neighbors.rebuilds))
        .unwrap_or_else(|e| panic!("{e}"));
    let s = &run.summary;
    println!("settle: {:?}", run.settle);
    let steady: Vec<f64> = run
        .rows
        .iter()
        .filter(|r| r.t > 0.5)
        .map(|r| r.omega)
        .collect();
    if !steady.is_empty() {
        let lo = steady.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = steady.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        println!("omega (t > 0.5 s): min {lo:.4} max {hi:.4}");
    }
    let mean_slip_late: f64 = run
        .rows
        .iter()
        .filter(|r| r.t > 0.5)
        .map(|r| r.slip)
        .sum::<f64>()
        / steady.len().max(1) as f64;
    println!("mean slip (t > 0.5 s): {mean_slip_late:.4}");
    for (k, v) in s.pairs() {
        println!("{k} = {v:.6}");
    }
    let steps = s.steps as f64;
    println!("neighbour rebuilds = {rebuilds}");
    println!(
        "grain_steps_per_second = {:.3e}",
        s.grains as f64 * steps / s.wall_seconds
    );
}
