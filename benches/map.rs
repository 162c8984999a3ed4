//! Landscape maps and the explorer's update: a 201 × 201 map of the shipped paper holder
//! (every heading), and one explorer answer (scores, summary and the three figures as SVG,
//! serialised) for its three-roller layout.

use criterion::{Criterion, criterion_group, criterion_main};
use spheredrive::design::Design;
use spheredrive::landscape::Map;
use spheredrive::report::explore::point;

fn holder() -> Design {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/problems/design-paper-holder.yaml");
    let text = std::fs::read_to_string(path).unwrap();
    spheredrive::problem::parse(&text).unwrap().design().unwrap().clone()
}

fn benches(c: &mut Criterion) {
    let design = holder();
    let best = [20f64.to_radians(), 0.0];
    let mut group = c.benchmark_group("landscape");
    group.sample_size(20);
    group.bench_function("map 201x201 paper holder", |b| {
        b.iter(|| Map::new(&design, &best, 0, 1, 201, &|| {}).unwrap());
    });
    group.bench_function("explorer update 3 rollers", |b| {
        b.iter(|| serde_json::to_string(&point(&design, "holder", &[0.6, 0.2])).unwrap());
    });
    group.finish();
}

criterion_group!(map, benches);
criterion_main!(map);
