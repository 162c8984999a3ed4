//! Forward kinematics of many rows of roller speeds at once (`Kinematics::forward_rows`, what
//! the Python binding's `Kinematics.forward` calls): 10⁶ rows, 3 rollers, ω and every slip,
//! output buffers allocated in each iteration as the binding allocates its arrays, and into
//! buffers reused between iterations (the binding's `out=`).
//! `python/bench/forward.py` compares the binding and a NumPy implementation with this.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use spheredrive::{Kinematics, Layout, Roller};

fn forward_rows(c: &mut Criterion) {
    let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0));
    let kin = Kinematics::new(&layout);
    let rows = 1_000_000;
    // The same speeds as python/bench/forward.py: v[k, i] = sin(k + 2i) (deterministic).
    let speeds: Vec<f64> = (0..rows).flat_map(|k| (0..3).map(move |i| ((k + 2 * i) as f64).sin())).collect();
    let mut group = c.benchmark_group("forward rows");
    group.sample_size(20);
    group.bench_function("1e6 rows x 3 rollers: omega + slips", |b| {
        b.iter(|| {
            let (mut omega, mut slips) = (vec![0.0; rows * 3], vec![0.0; rows * 9]);
            kin.forward_rows(black_box(&speeds), &mut omega, &mut slips);
            black_box((omega, slips))
        })
    });
    let (mut omega, mut slips) = (vec![0.0; rows * 3], vec![0.0; rows * 9]);
    group.bench_function("1e6 rows x 3 rollers: omega + slips into reused buffers", |b| {
        b.iter(|| kin.forward_rows(black_box(&speeds), &mut omega, &mut slips))
    });
    group.finish();
}

criterion_group!(benches, forward_rows);
criterion_main!(benches);
