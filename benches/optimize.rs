//! The design search: the nine-parameter free three-roller holder (every azimuth,
//! elevation and tilt free, min_separation 30°, exact drive) over 180 sampled headings and
//! over every heading (`headings: all`, the summary from docs/models.md, "Every heading at
//! once"), one evaluation of it, one cost of the search and the whole search per counted
//! evaluation, and every shipped design problem.

use criterion::{Criterion, criterion_group, criterion_main};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spheredrive::design::search::optimize;
use spheredrive::problem;

const FREE9: &str = "sphere: {radius: 0.1}
model: {slip: least-squares, drive: exact}
commands: {speed: 1.0, headings: {from: 0, to: 360, count: 180}}
design:
  rollers:
    - {azimuth: [0, 360], elevation: [20, 60], tilt: [-90, 90]}
    - {azimuth: [0, 360], elevation: [20, 60], tilt: [-90, 90]}
    - {azimuth: [0, 360], elevation: [20, 60], tilt: [-90, 90]}
  constraints: {holding: [20, 60], min_separation: 30}
  solver: {method: particle-swarm, iterations: 150, population: 40, restarts: 8, seed: 1}
";

/// [`FREE9`] over every heading, with the smallest swarm tried that reaches sin 20° to 0.1 %
/// (seed 1): 60 generations of 40 particles and 4 polishing starts.
fn free9_all() -> String {
    FREE9
        .replace("headings: {from: 0, to: 360, count: 180}", "headings: all")
        .replace("iterations: 150, population: 40, restarts: 8", "iterations: 60, population: 40, restarts: 4")
}

fn searches(c: &mut Criterion) {
    let mut group = c.benchmark_group("optimize");
    group.sample_size(10);
    let design = problem::parse(FREE9).unwrap().design().cloned().unwrap();
    let r = optimize(&design, &|_| {}).unwrap();
    let gap = r.best.objective / 20f64.to_radians().sin() - 1.0;
    eprintln!(
        "nine free angles: objective {:.6} ({:+.4}% from sin 20°), {} evaluations",
        r.best.objective,
        100.0 * gap,
        r.evaluations
    );
    group.bench_function("nine free angles, 180 headings", |b| b.iter(|| optimize(&design, &|_| {}).unwrap()));
    let design = problem::parse(&free9_all()).unwrap().design().cloned().unwrap();
    let r = optimize(&design, &|_| {}).unwrap();
    let gap = r.best.objective / 20f64.to_radians().sin() - 1.0;
    eprintln!(
        "nine free angles, headings all: objective {:.6} ({:+.4}% from sin 20°), {} evaluations",
        r.best.objective,
        100.0 * gap,
        r.evaluations
    );
    // 0.342070 (+0.015 %) with the draws of `rand`'s former StdRng, 0.342381 (+0.105 %) with
    // the ChaCha8 streams: the peak's kink stalls the simplex, so the end depends on the starts.
    assert!(gap.abs() <= 2e-3, "the search should reach sin 20° to 0.2 %: {gap}");
    group.bench_function("optimize free nine, headings all", |b| b.iter(|| optimize(&design, &|_| {}).unwrap()));
    let params = r.best.params.clone();
    group.sample_size(100);
    group.bench_function("one evaluation, free nine, headings all", |b| {
        b.iter(|| design.evaluate(std::hint::black_box(&params)))
    });
    // The search's own cost (allocation-free, docs/models.md "Design optimisation") over 64
    // seeded points of the box, as the swarm meets them: well and badly conditioned layouts.
    let mut rng = StdRng::seed_from_u64(7);
    let points: Vec<Vec<f64>> =
        (0..64).map(|_| design.bounds().iter().map(|(lo, hi)| rng.random_range(*lo..=*hi)).collect()).collect();
    group.bench_function("one cost, free nine, headings all (mean of 64 points)", |b| {
        b.iter(|| points.iter().map(|p| design.cost(std::hint::black_box(p))).sum::<f64>() / 64.0)
    });
    // The whole optimise call per counted evaluation, to set against the cost of one point:
    // what the search, the polish and the reported evaluations add (issue: at most 1.3×).
    let evaluations = u32::try_from(r.evaluations).unwrap().max(1);
    group.sample_size(10);
    group.bench_function("optimize free nine, headings all, per evaluation", |b| {
        b.iter_custom(|iters| {
            let start = std::time::Instant::now();
            for _ in 0..iters {
                std::hint::black_box(optimize(&design, &|_| {}).unwrap());
            }
            start.elapsed() / evaluations
        })
    });
    group.sample_size(10);
    for name in ["design-paper-holder", "design-dribbler", "design-ballbot", "design-four-roller"] {
        let text = std::fs::read_to_string(format!("{}/problems/{name}.yaml", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let design = problem::parse(&text).unwrap().design().cloned().unwrap();
        group.bench_function(name, |b| b.iter(|| optimize(&design, &|_| {}).unwrap()));
    }
    // The dry holder and the same problem under least squares (issue: within 20×).
    let text =
        std::fs::read_to_string(format!("{}/problems/design-holder-dry.yaml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    for (name, text) in [
        ("design-holder-dry", text.clone()),
        ("design-holder-dry as least squares", text.replace("slip: coulomb", "slip: least-squares")),
    ] {
        let design = problem::parse(&text).unwrap().design().cloned().unwrap();
        group.bench_function(name, |b| b.iter(|| optimize(&design, &|_| {}).unwrap()));
    }
    group.finish();
}

criterion_group!(benches, searches);
criterion_main!(benches);
