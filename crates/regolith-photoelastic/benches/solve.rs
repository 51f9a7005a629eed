//! Benchmark of the force solver (`cargo bench -p regolith-photoelastic --bench solve`): PEGS's
//! real test image (29 disks of 51.5 and 73.5 px radius, centres from its centres file),
//! contacts found and every disk solved, at 1 and 2 threads interleaved (`REPEATS` rounds,
//! default 3); prints the time per disk (mean and median of the disks' own fit times) and the
//! whole image's time, each round and the best. No criterion: one image is one sample, and the
//! figure wanted is the time of that job.

use regolith_photoelastic::centres::read_centres;
use regolith_photoelastic::images::{fringe_plane, read_image};
use regolith_photoelastic::network::{find_contacts, solve_network, SolveOptions};
use std::path::Path;
use std::time::Instant;

fn main() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let pic = read_image(&data.join("Step09-0001.jpg")).expect("test image");
    let centres = read_centres(&data.join("step09_centres.txt")).expect("centres");
    let plane = fringe_plane(&pic, "auto").expect("green channel");
    let (w, h) = (pic.width as usize, pic.height as usize);
    // PEGS's fringe value; the scale assumes the small disks are 12.7 mm across (only the
    // fringe orders, not the time, depend on it much).
    let opts = SolveOptions {
        fsigma: 140.0,
        px_per_m: 51.5 / 0.00635,
        supersample: 2,
        contact_gap: 0.15 * 60.0,
        contact_g2: 0.05,
        wall_g2: 1.0,
        body: None,
    };
    // Interleaved repeats (1, 2, 1, 2, ... threads): a shared machine's noise shows as their
    // spread; the best of each is the figure least disturbed by other jobs.
    let repeats: usize = std::env::var("REPEATS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let mut best: [Option<(f64, f64, f64)>; 2] = [None, None];
    for round in 0..repeats {
        for (slot, threads) in [1, 2].into_iter().enumerate() {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("thread pool");
            let start = Instant::now();
            let net = pool.install(|| {
                let candidates = find_contacts(&centres, &plane, w, h, &opts);
                solve_network(&centres, &candidates, &plane, w, h, &opts)
            });
            let whole = start.elapsed().as_secs_f64();
            let mut per: Vec<f64> = net.disks.iter().map(|d| d.seconds).collect();
            per.sort_by(|a, b| a.total_cmp(b));
            let mean = per.iter().sum::<f64>() / per.len() as f64;
            let median = per[per.len() / 2];
            println!(
                "round {round}, {threads} thread(s): {} disks, whole image {:.2} s ({:.0} ms per \
                 disk wall-clock), fit per disk mean {:.0} ms, median {:.0} ms, max {:.0} ms",
                per.len(),
                whole,
                1e3 * whole / per.len() as f64,
                1e3 * mean,
                1e3 * median,
                1e3 * per[per.len() - 1]
            );
            let b = best[slot].get_or_insert((whole, mean, median));
            *b = (b.0.min(whole), b.1.min(mean), b.2.min(median));
        }
    }
    for (slot, threads) in [1, 2].into_iter().enumerate() {
        if let Some((whole, mean, median)) = best[slot] {
            println!(
                "best of {repeats}, {threads} thread(s): whole image {whole:.2} s, fit per disk \
                 mean {:.0} ms, median {:.0} ms",
                1e3 * mean,
                1e3 * median
            );
        }
    }
}
