//! Kinematics benchmarks: one 3-roller layout over 360 headings (build K, every command,
//! every slip, the summary), one command on a prepared layout, and the Coulomb solves.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use spheredrive::model::creep;

use spheredrive::commands::{CommandSet, Headings, MotionSpec, Motions, Spin, WantedMotion};
use spheredrive::model::DrivePolicy;
use spheredrive::model::coulomb;
use spheredrive::model::coulomb::hold::{hold as dry_exact, hold_free_spin as dry_free_spin};
use spheredrive::simulation::{CommandEvaluator, summarize};
use spheredrive::{Kinematics, Layout, Model, Roller, Simulation, SlipModel};

fn pattern_iv() -> Layout {
    Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0))
}

fn layout_over_headings(c: &mut Criterion) {
    let layout = pattern_iv();
    let commands = CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360);
    let model = Model::default();
    c.bench_function("layout 3 rollers x 360 headings: K + commands + slips + summary", |b| {
        b.iter(|| summarize(&Kinematics::new(black_box(&layout)), &commands, model).unwrap())
    });
    c.bench_function("layout 3 rollers x 360 headings, every result stored (simulate)", |b| {
        b.iter(|| Simulation::run(&Kinematics::new(black_box(&layout)), &commands, model).unwrap())
    });
    c.bench_function("layout matrix K of 3 rollers", |b| b.iter(|| Kinematics::new(black_box(&layout))));
}

fn single_command(c: &mut Criterion) {
    let layout = pattern_iv();
    let kin = Kinematics::new(&layout);
    let mut eval = CommandEvaluator::new(&kin, Model::default(), false);
    let wanted = WantedMotion::new(1.0, 37.0, 0.0);
    c.bench_function("one command, 3 rollers: speeds + omega + slips", |b| {
        b.iter(|| {
            let o = eval.motion(black_box(&wanted)).unwrap();
            black_box((o.omega, o.slips[2]))
        })
    });
}

/// An irregular 8-roller layout (azimuths 45° apart, elevations 20°/40°, tilts 0-105°).
fn eight_rollers() -> Layout {
    let rollers = (0..8)
        .map(|i| {
            let i = f64::from(i);
            let elevation = if i % 2.0 == 0.0 { 20f64 } else { 40.0 };
            Roller::new((45.0 * i).to_radians(), elevation.to_radians(), (15.0 * i).to_radians())
        })
        .collect();
    Layout::new(0.1, rollers)
}

fn dry_friction(c: &mut Criterion) {
    let layout = pattern_iv();
    let kin = Kinematics::new(&layout);
    let v = [-0.5, -0.5, 1.0];
    c.bench_function("coulomb: one solve, 3 rollers (active set, certified)", |b| {
        b.iter(|| coulomb::solve(&kin, black_box(&v)).unwrap())
    });
    c.bench_function("coulomb: one solve, 3 rollers (clarabel)", |b| {
        b.iter(|| coulomb::cone::solve(&kin, black_box(&v)).unwrap())
    });
    let kin8 = Kinematics::new(&eight_rollers());
    let v8: Vec<f64> = (0..8).map(|i| (0.7 * i as f64 + 0.3).sin()).collect();
    c.bench_function("coulomb: one solve, 8 rollers (active set, certified)", |b| {
        b.iter(|| coulomb::solve(&kin8, black_box(&v8)).unwrap())
    });
    c.bench_function("coulomb: one solve, 8 rollers (clarabel)", |b| {
        b.iter(|| coulomb::cone::solve(&kin8, black_box(&v8)).unwrap())
    });
    c.bench_function("creep: one solve, 3 rollers, s = 0.05 m/s (Newton)", |b| {
        b.iter(|| creep::solve(&kin, black_box(&v), 0.05).unwrap())
    });
    c.bench_function("creep: one solve, 3 rollers, s = 1e-6 m/s (Newton)", |b| {
        b.iter(|| creep::solve(&kin, black_box(&v), 1e-6).unwrap())
    });
    let commands = CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360);
    let model = Model { slip: SlipModel::Coulomb, ..Model::default() };
    let mut group = c.benchmark_group("coulomb sweep");
    group.bench_function("360 headings, 3 rollers (tangent speeds, warm-started solves, summary)", |b| {
        b.iter(|| summarize(&kin, black_box(&commands), model).unwrap())
    });
    group.finish();
}

fn dry_inverse(c: &mut Criterion) {
    let kin = Kinematics::new(&pattern_iv());
    let tilted = Kinematics::new(&Layout::symmetric(
        0.1,
        3,
        Roller::new(30f64.to_radians(), 30f64.to_radians(), 20f64.to_radians()),
    ));
    let held = WantedMotion::new(1.0, 30.0, 0.0).omega(0.1);
    let projected = WantedMotion::new(1.0, 37.0, 0.0).omega(0.1);
    let free = WantedMotion::new(1.0, 37.0, 0.0).omega(0.1);
    c.bench_function("dry exact: one heading, tight relaxation (Pattern IV, 30°)", |b| {
        b.iter(|| dry_exact(&kin, black_box(&held)).unwrap())
    });
    c.bench_function("dry exact: one heading, Newton projection (tilt 20°, 37°)", |b| {
        b.iter(|| dry_exact(&tilted, black_box(&projected)).unwrap())
    });
    c.bench_function("dry exact: one heading, free spin (Pattern IV, 37°)", |b| {
        b.iter(|| dry_free_spin(&kin, black_box(&free)).unwrap())
    });
    // A sweep under `exact`: per heading the inverse, then the forward solve of its speeds.
    let dry_exact_model = Model { slip: SlipModel::Coulomb, drive: DrivePolicy::Exact };
    let fixed = CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 72);
    let free_spin = CommandSet::Motions(Motions::from_spec(MotionSpec {
        speed: 1.0,
        spin: Spin::Free,
        headings: Headings::Sweep { from: 0.0, to: 360.0, count: 72 },
    }));
    let mut group = c.benchmark_group("dry exact sweep");
    group.sample_size(20);
    group.bench_function("72 headings, tilt 20°, spin 0 (inverse + forward check)", |b| {
        b.iter(|| summarize(&tilted, black_box(&fixed), dry_exact_model).unwrap())
    });
    group.bench_function("72 headings, Pattern IV, spin free (search + forward check)", |b| {
        b.iter(|| summarize(&kin, black_box(&free_spin), dry_exact_model).unwrap())
    });
    group.finish();
    c.bench_function("creep exact: one heading, s = 0.05 m/s (tilt 20°, 37°)", |b| {
        b.iter(|| creep::hold(&tilted, black_box(&projected), 0.05).unwrap())
    });
}

criterion_group!(benches, layout_over_headings, single_command, dry_friction, dry_inverse);
criterion_main!(benches);
