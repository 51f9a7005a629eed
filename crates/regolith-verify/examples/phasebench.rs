//! Times the peer bed step by step and splits the time into steps with and without a
//! neighbour rebuild: `phasebench GRAINS_PER_SIDE STEPS THREADS`. The min and median of the
//! plain steps are steadier than a total on a shared machine. The first step (it builds the
//! lists) is not timed. The second line is the state after STEPS + 1 steps, to check that a
//! change kept the bits.
use regolith_verify::bench::{bed_state, peer_bed};
use std::io::Write;

fn main() {
    let a: Vec<usize> = std::env::args()
        .skip(1)
        .map(|s| {
            s.parse()
                .expect("usage: phasebench GRAINS_PER_SIDE STEPS THREADS")
        })
        .collect();
    let (n, steps, threads) = (a[0], a[1] as u64, a[2]);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    pool.install(|| {
        let mut w = peer_bed(n, n, regolith_engine::Integrator::SymplecticEuler);
        w.step().expect("a stable bed");
        let (mut plain, mut rebuild) = (Vec::new(), Vec::new());
        for _ in 0..steps {
            let before = w.neighbors.rebuilds;
            let t = std::time::Instant::now();
            w.step().expect("a stable bed");
            let s = t.elapsed().as_secs_f64();
            if w.neighbors.rebuilds == before {
                plain.push(s);
            } else {
                rebuild.push(s);
            }
        }
        plain.sort_by(f64::total_cmp);
        let sum = |v: &[f64]| v.iter().sum::<f64>();
        let mean_us = |v: &[f64]| 1e6 * sum(v) / v.len().max(1) as f64;
        let total = sum(&plain) + sum(&rebuild);
        // Written, not printed: a closed pipe (`| head`) ends the program quietly.
        let mut out = std::io::stdout().lock();
        let _ = writeln!(
            out,
            "thr={threads} total={total:.3}s plain_mean={:.1}us plain_med={:.1}us \
             plain_min={:.1}us rebuild_mean={:.1}us n_reb={} rebuild_share={:.1}%",
            mean_us(&plain),
            1e6 * plain.get(plain.len() / 2).unwrap_or(&0.0),
            1e6 * plain.first().unwrap_or(&0.0),
            mean_us(&rebuild),
            rebuild.len(),
            100.0 * sum(&rebuild) / total,
        );
        let _ = writeln!(
            out,
            "{:?} rebuilds={} pairs={}",
            bed_state(&w),
            w.neighbors.rebuilds,
            w.neighbors.pairs.i.len()
        );
    });
}
