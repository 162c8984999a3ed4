//! Tolerance analysis and robust design: one evaluation (the summary of one deviated
//! layout), the analysis of a three-roller holder with 1000 samples under least squares over
//! every heading, the same under Coulomb with 100 samples × 72 headings, and the robust
//! design of problems/design-holder-robust.yaml.

use criterion::{Criterion, criterion_group, criterion_main};
use spheredrive::design::search::optimize;
use spheredrive::problem::{self, Problem};
use spheredrive::tolerance::{Settings, analyze, evaluate};

const HOLDER: &str = "sphere: {radius: 0.1}
model: {slip: least-squares, drive: exact}
commands: {speed: 1.0, headings: all}
layout:
  symmetric: {count: 3, azimuth: 30, elevation: 21, tilt: 14}
tolerances: {azimuth: 1, elevation: 1, tilt: 2, weight: 0.2}
";

fn analysis(c: &mut Criterion, group: &str, p: &Problem, samples: usize) {
    let named = p.layouts().unwrap().first().clone();
    let t = named.tolerances.clone().unwrap();
    let settings = Settings::new(samples, 1, p.model).unwrap();
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    g.bench_function("one evaluation", |b| b.iter(|| evaluate(&named.layout, &p.commands, p.model).unwrap()));
    let mut samples_only = settings;
    samples_only.vertex_limit = 0;
    samples_only.refinement.evaluations = 0;
    samples_only.refinement.starts = 0;
    g.bench_function(format!("{samples} samples, no vertex, no local search"), |b| {
        b.iter(|| analyze(&named.layout, &t, &p.commands, p.model, samples_only, &|_| {}).unwrap())
    });
    g.bench_function(format!("tolerance, {samples} samples"), |b| {
        b.iter(|| analyze(&named.layout, &t, &p.commands, p.model, settings, &|_| {}).unwrap())
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    let lsq = problem::parse(HOLDER).unwrap();
    analysis(c, "tolerance least squares, every heading", &lsq, 1000);
    let dry = HOLDER
        .replace("least-squares, drive: exact", "coulomb, drive: tangent")
        .replace("headings: all", "headings: {count: 72}");
    analysis(c, "tolerance coulomb, 72 headings", &problem::parse(&dry).unwrap(), 100);
    let text =
        std::fs::read_to_string(format!("{}/problems/design-holder-robust.yaml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let design = problem::parse(&text).unwrap().design().cloned().unwrap();
    let r = optimize(&design, &|_| {}).unwrap();
    eprintln!(
        "robust holder: robust objective {:?}, nominal {:.6}, {} evaluations",
        r.best.robust_objective, r.best.objective, r.evaluations
    );
    let mut g = c.benchmark_group("robust design");
    g.sample_size(10);
    g.bench_function("design-holder-robust", |b| b.iter(|| optimize(&design, &|_| {}).unwrap()));
    g.finish();
}

criterion_group!(group, benches);
criterion_main!(group);
