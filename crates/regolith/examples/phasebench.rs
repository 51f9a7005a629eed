//! Times the peer bed step by step and splits the time into steps with and without a
//! neighbour rebuild: `phasebench GRAINS_PER_SIDE STEPS THREADS`. The min and median of the
//! plain steps are steadier than a total on a shared machine.
use regolith::bench::peer_bed;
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
        w.step().unwrap();
        let (mut t_plain, mut n_plain, mut t_reb, mut n_reb) = (0.0, 0, 0.0, 0);
        let mut plain = Vec::new();
        for _ in 0..steps {
            let r0 = w.neighbors.rebuilds;
            let t = std::time::Instant::now();
            w.step().unwrap();
            let s = t.elapsed().as_secs_f64();
            if w.neighbors.rebuilds != r0 { t_reb += s; n_reb += 1; } else { t_plain += s; n_plain += 1; plain.push(s); }
        }
        plain.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let med = plain[plain.len() / 2];
        let tot = t_plain + t_reb;
        println!("thr={threads} total={:.3}s plain_mean={:.1}us plain_med={:.1}us plain_min={:.1}us rebuild_mean={:.1}us n_reb={} rebuild_share={:.1}%",
            tot, 1e6 * t_plain / n_plain as f64, 1e6 * med, 1e6 * plain[0], 1e6 * t_reb / n_reb as f64, n_reb, 100.0 * t_reb / tot);
    });
}
