use regolith::bench::{bed_state, peer_bed};
fn main() {
    let a: Vec<usize> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (n, steps, threads) = (a[0], a[1] as u64, a[2]);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut w = peer_bed(n, n, regolith::Integrator::SymplecticEuler);
        let t = std::time::Instant::now();
        w.run(steps).unwrap();
        let s = t.elapsed().as_secs_f64();
        let st = bed_state(&w);
        println!(
            "{:?} rebuilds={} pairs={} gs/s={:.3e}",
            st,
            w.neighbors.rebuilds,
            w.neighbors.pairs.i.len(),
            (n * n) as f64 * steps as f64 / s
        );
    });
}
