//! The summary over every heading under dry friction (`metrics::dry_circle`), against the
//! warm-started 360-heading sweep it replaces under `headings: all`, and the peak and least
//! speed alone (`dry_circle::peak`, the design search's cost under `peak-slip`): Pattern IV tilted 10°
//! (azimuths 30°, 150°, 270°, elevation 30°), `tangent` drive, 1 m/s, no spin.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use spheredrive::commands::{CommandSet, Headings, MotionSpec, Motions, Spin};
use spheredrive::evaluator::dry_circle;
use spheredrive::model::coulomb::{self, inverse};
use spheredrive::simulation::summarize;
use spheredrive::{DrivePolicy, Kinematics, Layout, Model, Roller, SlipModel, WantedMotion};

fn tilted_pattern_iv() -> Layout {
    Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 10f64.to_radians()))
}

fn coulomb_circle(c: &mut Criterion) {
    let kin = Kinematics::new(&tilted_pattern_iv());
    let model = Model { slip: SlipModel::Coulomb, drive: DrivePolicy::Tangent };
    let all = CommandSet::Motions(Motions::from_spec(MotionSpec {
        speed: 1.0,
        spin: Spin::Fixed(0.0),
        headings: Headings::All,
    }));
    let sampled = CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360);
    c.bench_function("coulomb continuous summary, 3 rollers", |b| {
        b.iter(|| summarize(black_box(&kin), &all, model).unwrap())
    });
    c.bench_function("coulomb continuous summary, 3 rollers, over a third of the circle", |b| {
        b.iter(|| dry_circle::over_arc(black_box(&kin), false, 1.0, 0.0, 0.0, std::f64::consts::TAU / 3.0).unwrap())
    });
    c.bench_function("coulomb peak and least speed alone, 3 rollers, over a third of the circle", |b| {
        b.iter(|| {
            dry_circle::peak::over_arc(black_box(&kin), false, 1.0, 0.0, 0.0, std::f64::consts::TAU / 3.0).unwrap()
        })
    });
    c.bench_function("coulomb continuous: 360 sampled headings, 3 rollers (warm-started sweep)", |b| {
        b.iter(|| summarize(black_box(&kin), &sampled, model).unwrap())
    });
}

/// The dry inverse (`exact` under coulomb, model/coulomb/inverse): one heading at a fixed
/// spin and with the spin free, and a 360-heading sweep, on the tilted Pattern IV at 1 m/s
/// with 2 rad/s of spin (where speeds exist at every heading).
fn coulomb_exact(c: &mut Criterion) {
    let kin = Kinematics::new(&tilted_pattern_iv());
    let omega_d = WantedMotion::new(1.0, 40.0, 2.0).omega(0.1);
    c.bench_function("coulomb exact, one heading, 3 rollers, fixed spin", |b| {
        b.iter(|| inverse::hold(black_box(&kin), black_box(&omega_d)).unwrap())
    });
    c.bench_function("coulomb exact, one heading, 3 rollers, cone program (old)", |b| {
        b.iter(|| coulomb::hold::hold(black_box(&kin), black_box(&omega_d)).unwrap())
    });
    c.bench_function("coulomb exact, one heading, 3 rollers, free spin", |b| {
        b.iter(|| inverse::hold_free_spin(black_box(&kin), black_box(&omega_d)).unwrap())
    });
    let model = Model { slip: SlipModel::Coulomb, drive: DrivePolicy::Exact };
    let sampled = CommandSet::sweep(1.0, 2.0, 0.0, 360.0, 360);
    c.bench_function("coulomb exact: 360 sampled headings, 3 rollers", |b| {
        b.iter(|| summarize(black_box(&kin), &sampled, model).unwrap())
    });
}

criterion_group!(benches, coulomb_circle, coulomb_exact);
criterion_main!(benches);
