//! Criterion benchmark of the step loop on the peer bed (100 x 100 grains).
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use regolith_engine::Integrator;
use regolith_verify::bench::peer_bed;

fn step_loop(c: &mut Criterion) {
    let mut group = c.benchmark_group("peer_bed_100x100");
    group.throughput(Throughput::Elements(10_000 * 100));
    group.sample_size(10);
    let mut w = peer_bed(100, 100, Integrator::SymplecticEuler);
    w.run(200).expect("warm-up");
    group.bench_function("100 steps", |b| b.iter(|| w.run(100).expect("stable")));
    group.finish();
}

criterion_group!(benches, step_loop);
criterion_main!(benches);
