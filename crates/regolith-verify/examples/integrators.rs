//! Runs the peer bed with each integrator and prints the final state (a quick cross-check).
use regolith_engine::Integrator;
use regolith_verify::bench::{bed_state, peer_bed};
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(30);
    let steps: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let dt: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1e-4);
    for name in regolith_engine::integrate::INTEGRATOR_NAMES {
        let mut w = peer_bed(n, n, Integrator::from_name(name).expect("known"));
        w.dt = dt;
        let scaled = (steps as f64 * 1e-4 / dt) as u64;
        match w.run(scaled) {
            Ok(()) => println!("{name}: {:?}", bed_state(&w)),
            Err(e) => println!("{name}: {e}"),
        }
    }
}
