//! The summary over the whole circle of headings (`metrics::continuous`, and the `summary` of
//! `headings: all` built from it) against dense heading sweeps evaluated command by command
//! (`CommandEvaluator::motion`), on random layouts of every contact kind, both drive policies,
//! no spin, spin and free spin; against closed forms; and where it does not apply.

use std::f64::consts::PI;

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spheredrive::commands::{Headings, MotionSpec, Motions, Spin};
use spheredrive::metrics::Summary;
use spheredrive::metrics::continuous::{ContinuousSummary, mean_with_bound, response_summary, slip_maps};
use spheredrive::model::{CircleResponse, Creep};
use spheredrive::simulation::{CommandEvaluator, summarize};
use spheredrive::{CommandSet, ContactKind, DrivePolicy, Kinematics, Layout, Model, Roller, SlipModel, WantedMotion};

/// Neumaier's compensated sum, so that 10⁶ samples add up to rounding.
#[derive(Default)]
struct Sum {
    sum: f64,
    carry: f64,
}

impl Sum {
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.carry += if self.sum.abs() >= x.abs() { (self.sum - t) + x } else { (x - t) + self.sum };
        self.sum = t;
    }

    fn total(&self) -> f64 {
        self.sum + self.carry
    }
}

/// One configuration: the wanted speed and spin, the policy and `spin: free`.
#[derive(Debug, Clone, Copy)]
struct Config {
    drive: DrivePolicy,
    speed: f64,
    spin: f64,
    free_spin: bool,
}

/// What one heading does, on the per-command path.
struct Sample {
    /// The largest slip speed over the slipping contacts (0 without any).
    peak: f64,
    speed: f64,
    /// Angle between achieved and wanted travel (radians); π where the sphere does not travel.
    heading_error: f64,
}

struct Sweep<'a> {
    kin: &'a Kinematics,
    eval: CommandEvaluator<'a>,
    config: Config,
}

impl<'a> Sweep<'a> {
    fn new(kin: &'a Kinematics, config: Config) -> Self {
        let model = Model { slip: SlipModel::LeastSquares, drive: config.drive };
        Sweep { kin, eval: CommandEvaluator::new(kin, model, config.free_spin), config }
    }

    /// Slip speeds of the slipping contacts (into `slips`) and the travel at `heading` degrees.
    fn at(&mut self, heading: f64, slips: &mut Vec<f64>) -> Sample {
        let wanted = WantedMotion::new(self.config.speed, heading, self.config.spin);
        let o = self.eval.motion(&wanted).unwrap();
        slips.clear();
        for (s, c) in o.slips.iter().zip(self.kin.contacts()) {
            if c.kind != ContactKind::Support {
                slips.push(s.norm());
            }
        }
        let v = o.velocity(self.kin.radius());
        let speed = v.norm();
        let d = wanted.direction;
        let heading_error = if speed > 0.0 { (d.x * v.y - d.y * v.x).abs().atan2(d.dot(&v)) } else { PI };
        Sample { peak: slips.iter().copied().fold(0.0, f64::max), speed, heading_error }
    }

    /// The largest `value` found by golden sections within one sample step of `around`
    /// (degrees), at least its value there.
    fn refine(&mut self, around: f64, step: f64, value: impl Fn(&Sample) -> f64) -> f64 {
        let mut slips = Vec::new();
        let r = 0.5 * (5f64.sqrt() - 1.0);
        let (mut lo, mut hi) = (around - step, around + step);
        let mut best = value(&self.at(around, &mut slips));
        for _ in 0..60 {
            let (x1, x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
            let (g1, g2) = (value(&self.at(x1, &mut slips)), value(&self.at(x2, &mut slips)));
            best = best.max(g1).max(g2);
            if g1 > g2 { hi = x2 } else { lo = x1 }
        }
        best
    }
}

/// Worst errors seen, per metric: relative for slips, relative to the largest speed for the
/// speeds, relative (absolute below 1 rad) for the heading error.
#[derive(Debug, Default)]
struct Worst {
    cases: usize,
    peak: f64,
    mean: f64,
    rms: f64,
    min_speed: f64,
    max_speed: f64,
    heading: f64,
    /// Cases where the sphere nearly stops at some heading (heading error not compared tightly).
    stopping: usize,
    /// Cases whose slips are at rounding level (peak below 1e3 times the floor): their slip
    /// errors are compared to the floor and left out of the relative errors above.
    not_slipping: usize,
}

/// Tolerances: extrema against the refined best sample, RMS and mean against the sample means.
const EXTREMA: f64 = 1e-9;
const RMS: f64 = 1e-12;

/// Slips at rounding level: below this fraction of the slip scale |V| + r|Ω| a slip is
/// rounding noise, so slips compare to it absolutely. A layout that can follow every heading
/// without slip has slips up to 2.4e-14 of the scale on the per-command path (seed 14: the
/// exact drive at spin 2.2 rad/s, 1.8e-13 m/s against a sampled 1.2e-13), so this keeps a
/// margin of 4; it is looser than [`RMS`]'s relative allowance only where the RMS is below
/// 0.1 of the scale, and the worst errors printed leave such layouts out.
const SLIP_FLOOR: f64 = 1e-13;

/// Relative rounding of the per-command speeds that the exact extrema may cross.
const SAMPLE_NOISE: f64 = 1e-12;

/// |a − b| ≤ tol |b| + floor.
fn near(a: f64, b: f64, tol: f64, floor: f64) -> bool {
    (a - b).abs() <= tol * b.abs() + floor
}

/// Sweeps `headings` headings and checks every metric of the continuous summary against them:
/// extrema at least (at most) every sample and within [`EXTREMA`] of the best one refined on
/// the per-command path (at 10⁶ headings the peak and the maximum speed also of the best
/// sample itself; the minimum speed has a kink where the sphere stops, so only the refined
/// one), the RMS to [`RMS`] (the samples of a trigonometric polynomial of degree 2 average it
/// exactly), the mean to `mean_tol`.
fn check(kin: &Kinematics, config: Config, headings: usize, mean_tol: f64, worst: &mut Worst, label: &str) {
    let response = CircleResponse::new(kin, config.drive, config.free_spin);
    let exact: ContinuousSummary =
        response_summary(&response, config.speed, config.spin).expect("the speed is positive");
    same_as_the_summary(kin, config, &exact, label);
    let mut sweep = Sweep::new(kin, config);
    let mut slips = Vec::new();
    let (mut sum, mut sum_sq, mut samples) = (Sum::default(), Sum::default(), 0usize);
    let mut best = [(f64::NEG_INFINITY, 0.0); 4]; // peak, max speed, −min speed, heading error
    let step = 360.0 / headings as f64;
    for k in 0..headings {
        let deg = step * k as f64;
        let s = sweep.at(deg, &mut slips);
        for &x in &slips {
            sum.add(x);
            sum_sq.add(x * x);
        }
        samples += slips.len();
        for (b, v) in best.iter_mut().zip([s.peak, s.speed, -s.speed, s.heading_error]) {
            if v > b.0 {
                *b = (v, deg);
            }
        }
    }
    assert_eq!(exact.contacts * headings, samples, "{label}");
    let [(peak, at_peak), (max_speed, at_max), (neg_min, at_min), (heading, at_heading)] = best;
    let min_speed = -neg_min;
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);

    let slip_scale = exact.peak_slip.max(1e-300);
    let floor = SLIP_FLOOR * (config.speed + kin.radius() * config.spin.abs());
    let refined = sweep.refine(at_peak, step, |s| s.peak).max(peak);
    assert!(exact.peak_slip >= peak * (1.0 - 1e-14) - floor, "{label}: peak {} < sample {peak}", exact.peak_slip);
    assert!(near(exact.peak_slip, refined, EXTREMA, floor), "{label}: peak {} vs {refined}", exact.peak_slip);
    if headings >= 1_000_000 {
        let bound = peak + EXTREMA * slip_scale + floor;
        assert!(exact.peak_slip <= bound, "{label}: peak {} vs sample {peak}", exact.peak_slip);
    }
    let slipping = exact.peak_slip > 1e3 * floor;
    if slipping {
        worst.peak = worst.peak.max((exact.peak_slip - refined).abs() / slip_scale);
    } else {
        worst.not_slipping += 1;
    }

    let speed_scale = exact.max_speed.max(1e-300);
    let refined = sweep.refine(at_max, step, |s| s.speed).max(max_speed);
    // The per-command samples carry the rounding of K, H and D⁺ (up to 1e-13 relative on
    // these random layouts); under the exact drive with D regular ‖V‖ = |V| exactly.
    let noise = SAMPLE_NOISE;
    assert!(exact.max_speed >= max_speed * (1.0 - noise), "{label}: max speed {} < {max_speed}", exact.max_speed);
    assert!(rel(exact.max_speed, refined) <= EXTREMA, "{label}: max speed {} vs {refined}", exact.max_speed);
    if headings >= 1_000_000 {
        assert!(exact.max_speed <= max_speed + EXTREMA * speed_scale, "{label}: max speed {}", exact.max_speed);
    }
    worst.max_speed = worst.max_speed.max(rel(exact.max_speed, refined));
    // ‖V‖ has a kink where the sphere stops: compare on the scale of the speeds.
    let refined = (-sweep.refine(at_min, step, |s| -s.speed)).min(min_speed);
    assert!(exact.min_speed <= min_speed + noise * speed_scale, "{label}: min speed {} > {min_speed}", exact.min_speed);
    let err = (exact.min_speed - refined).abs() / speed_scale;
    assert!(err <= EXTREMA, "{label}: min speed {} vs refined {refined} (sampled {min_speed})", exact.min_speed);
    worst.min_speed = worst.min_speed.max(err);

    // Where the sphere (nearly) stops, V turns through up to 180° within a rounding-sized
    // interval of headings and its direction there is rounding noise: the heading error is
    // ill-conditioned, and only checked against the samples from above.
    let exact_heading = exact.max_heading_error.to_radians();
    assert!(exact_heading >= heading - 1e-12, "{label}: heading {exact_heading} < sample {heading}");
    if exact.min_speed <= 1e-6 * speed_scale {
        worst.stopping += 1;
    } else {
        let refined = sweep.refine(at_heading, step, |s| s.heading_error).max(heading);
        let err = (exact_heading - refined).abs() / refined.max(1.0);
        assert!(err <= EXTREMA, "{label}: heading {exact_heading} vs refined {refined} (sampled {heading})");
        worst.heading = worst.heading.max(err);
    }

    if samples > 0 {
        let n = samples as f64;
        let (mean, rms) = (sum.total() / n, (sum_sq.total() / n).sqrt());
        assert!(near(exact.rms_slip, rms, RMS, floor), "{label}: rms {} vs {rms}", exact.rms_slip);
        assert!(near(exact.mean_slip, mean, mean_tol, floor), "{label}: mean {} vs {mean}", exact.mean_slip);
        if slipping {
            worst.rms = worst.rms.max(rel(exact.rms_slip, rms));
            worst.mean = worst.mean.max(rel(exact.mean_slip, mean));
        }
    } else {
        assert_eq!((exact.peak_slip, exact.mean_slip, exact.rms_slip), (0.0, 0.0, 0.0));
    }
    // Ratios and transmissions are the same numbers over the commanded speed.
    let v = config.speed;
    for (ratio, value) in [
        (exact.peak_slip_ratio, exact.peak_slip),
        (exact.mean_slip_ratio, exact.mean_slip),
        (exact.rms_slip_ratio, exact.rms_slip),
        (exact.min_transmission, exact.min_speed),
        (exact.max_transmission, exact.max_speed),
    ] {
        assert!((ratio - value / v).abs() <= 4e-16 * ratio.abs(), "{label}: {ratio} vs {value} / {v}");
    }
    for (a, b) in slip_maps(&response, config.speed, config.spin) {
        assert!(mean_with_bound(&a, &b).1 <= 1e-13, "{label}");
    }
    worst.cases += 1;
}

/// `headings: all` at the configuration's speed and spin (or `free`).
fn every_heading(config: Config) -> CommandSet {
    let spin = if config.free_spin { Spin::Free } else { Spin::Fixed(config.spin) };
    CommandSet::Motions(Motions::from_spec(MotionSpec { speed: config.speed, spin, headings: Headings::All }))
}

/// The optimiser's `summarize` and `Simulation::run` under `headings: all` report exactly these
/// numbers, with `exact: true`; the simulation keeps its 360 per-command samples.
fn same_as_the_summary(kin: &Kinematics, config: Config, exact: &ContinuousSummary, label: &str) {
    let model = Model { slip: SlipModel::LeastSquares, drive: config.drive };
    let commands = every_heading(config);
    let summary = summarize(kin, &commands, model).unwrap();
    let slipping = exact.contacts > 0;
    let want = [
        (summary.peak_slip, exact.peak_slip),
        (summary.mean_slip, exact.mean_slip),
        (summary.rms_slip, exact.rms_slip),
        (summary.min_speed, exact.min_speed),
        (summary.max_speed, exact.max_speed),
        (summary.min_transmission.unwrap(), exact.min_transmission),
        (summary.max_transmission.unwrap(), exact.max_transmission),
        (summary.max_heading_error.unwrap(), exact.max_heading_error),
    ];
    assert!(summary.every_heading, "{label}: {summary:?}");
    for (got, wanted) in want {
        assert_eq!(got, wanted, "{label}: {summary:?} vs {exact:?}");
    }
    let ratios = [summary.peak_slip_ratio, summary.mean_slip_ratio, summary.rms_slip_ratio];
    let expected = [exact.peak_slip_ratio, exact.mean_slip_ratio, exact.rms_slip_ratio];
    for (got, wanted) in ratios.into_iter().zip(expected) {
        assert_eq!(got, slipping.then_some(wanted), "{label}: {summary:?}");
    }
    let sim = spheredrive::Simulation::run(kin, &commands, model).unwrap();
    assert_eq!(sim.len(), 360, "{label}");
    assert_eq!(sim.summary, summary, "{label}");
}

fn kind(rng: &mut StdRng) -> ContactKind {
    match rng.random_range(0..7) {
        0..4 => ContactKind::Roller,
        4..6 => ContactKind::Omni,
        _ => ContactKind::Support,
    }
}

/// `n` contacts of every kind with random angles and weights.
fn random_layout(rng: &mut StdRng, n: usize) -> Layout {
    let rollers = (0..n)
        .map(|_| {
            let (a, e, t) = (
                rng.random_range(-180.0..180.0f64),
                rng.random_range(-80.0..80.0f64),
                rng.random_range(-180.0..180.0f64),
            );
            let weight = if rng.random_range(0..10) == 0 { 0.0 } else { rng.random_range(0.2..3.0) };
            Roller::new(a.to_radians(), e.to_radians(), t.to_radians()).with_kind(kind(rng)).with_weight(weight)
        })
        .collect();
    Layout::new(rng.random_range(0.03..0.5), rollers)
}

fn configs(rng: &mut StdRng) -> Vec<Config> {
    let mut out = Vec::new();
    for drive in [DrivePolicy::Tangent, DrivePolicy::Exact] {
        for (spin, free_spin) in
            [(0.0, false), (rng.random_range(0.5..6.0) * [-1.0, 1.0][rng.random_range(0..2)], false), (0.0, true)]
        {
            let speed = rng.random_range(0.2..2.0);
            // Free spin under `exact` is chosen per command (least peak slip, tests/free_spin.rs),
            // so its summary is over the listed commands, not over every heading.
            if !(drive == DrivePolicy::Exact && free_spin) {
                out.push(Config { drive, speed, spin, free_spin });
            }
        }
    }
    out
}

fn run(seed: u64, layouts_per_config: usize, headings: usize, mean_tol: f64) -> Worst {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut worst = Worst::default();
    for k in 0..layouts_per_config {
        for (j, config) in configs(&mut rng).into_iter().enumerate() {
            // 1 + (k + j) mod 8 contacts: the first three layouts per configuration run every
            // count from 1 to 8, and eight or more run every count in every configuration.
            let layout = random_layout(&mut rng, 1 + (k + j) % 8);
            let kin = Kinematics::new(&layout);
            let label = format!("{config:?} layout {k}: {layout:?}");
            check(&kin, config, headings, mean_tol, &mut worst, &label);
        }
    }
    worst
}

/// Three random layouts for each of the six configurations, 10⁶ headings each; the mean to 1e-9.
#[test]
fn every_metric_matches_a_million_headings() {
    let worst = run(13, 3, 1_000_000, 1e-9);
    println!("worst errors over 10⁶ headings: {worst:?}");
}

/// Many more layouts at 4096 headings: the extrema and the RMS as tightly, the mean only to
/// 1e-5 (the sampled mean errs by O(h²) where a slip or the speed has a kink).
#[test]
fn every_metric_matches_sweeps_on_many_layouts() {
    let worst = run(14, 50, 4096, 1e-5);
    println!("worst errors over 4096 headings: {worst:?}");
}

#[test]
fn symmetric_layouts_match_their_closed_forms() {
    for theta2 in [10.0f64, 30.0, 45.0, 60.0] {
        let s = theta2.to_radians().sin();
        for n in [3, 4, 5, 8] {
            for azimuth in [0.0f64, 17.0, 30.0] {
                let layout = Layout::symmetric(0.1, n, Roller::new(azimuth.to_radians(), theta2.to_radians(), 0.0));
                let kin = Kinematics::new(&layout);
                let tangent =
                    response_summary(&CircleResponse::new(&kin, DrivePolicy::Tangent, false), 1.0, 0.0).unwrap();
                let d = 1.0 + s * s;
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
                assert!(close(tangent.peak_slip, s / d), "θ2 {theta2} N {n}: {tangent:?}");
                assert!(close(tangent.min_speed, 1.0 / d) && close(tangent.max_speed, 1.0 / d), "{tangent:?}");
                assert!(tangent.max_heading_error < 1e-9, "{tangent:?}");
                // Slip speeds lie in [s²/(1+s²), s/(1+s²)], so do their mean and RMS.
                for x in [tangent.mean_slip, tangent.rms_slip] {
                    assert!(x >= s * s / d - 1e-12 && x <= s / d + 1e-12, "{tangent:?}");
                }
                let exact = response_summary(&CircleResponse::new(&kin, DrivePolicy::Exact, false), 1.0, 0.0).unwrap();
                assert!(close(exact.peak_slip, s), "θ2 {theta2} N {n}: {exact:?}");
                assert!(close(exact.min_speed, 1.0) && close(exact.max_speed, 1.0), "{exact:?}");
            }
        }
    }
}

/// The summary stays over the samples (`exact: false`) where the circle does not apply: under
/// `coulomb` with the `exact` drive and `creep`, for a sweep or a list of headings, and for
/// explicit roller speeds; the same sweep of 360 headings that `all` runs then gives a peak at
/// most the exact one. (`coulomb` with the `tangent` drive is over every heading:
/// tests/coulomb_circle.rs.)
#[test]
fn the_summary_says_when_it_is_sampled() {
    let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 10f64.to_radians()));
    let kin = Kinematics::new(&layout);
    let all = every_heading(Config { drive: DrivePolicy::Exact, speed: 1.0, spin: 0.5, free_spin: false });
    for slip in [SlipModel::Coulomb, SlipModel::Creep(Creep::new(0.05).unwrap())] {
        for drive in [DrivePolicy::Tangent, DrivePolicy::Exact] {
            let model = Model { slip, drive };
            let continuous = slip == SlipModel::Coulomb && drive == DrivePolicy::Tangent;
            let summary = summarize(&kin, &all, model).unwrap();
            assert_eq!(summary.every_heading, continuous, "{model:?}: {summary:?}");
            assert_eq!(
                spheredrive::Simulation::run(&kin, &all, model).unwrap().summary.every_heading,
                continuous,
                "{model:?}"
            );
        }
    }
    let lsq = Model { slip: SlipModel::LeastSquares, drive: DrivePolicy::Exact };
    let exact = summarize(&kin, &all, lsq).unwrap();
    let sweep = CommandSet::sweep(1.0, 0.5, 0.0, 360.0, 360);
    let sampled: Summary = summarize(&kin, &sweep, lsq).unwrap();
    assert!(exact.every_heading && !sampled.every_heading);
    assert!(sampled.peak_slip <= exact.peak_slip * (1.0 + 1e-14), "{sampled:?} vs {exact:?}");
    assert!(sampled.min_speed >= exact.min_speed * (1.0 - 1e-14), "{sampled:?} vs {exact:?}");
    let listed = CommandSet::motions((0..360).map(|h| WantedMotion::new(1.0, h as f64, 0.5)).collect());
    assert!(!summarize(&kin, &listed, lsq).unwrap().every_heading);
    let speeds = CommandSet::RollerSpeeds { rollers: 3, speeds: vec![0.1, 0.2, -0.3] };
    assert!(!summarize(&kin, &speeds, lsq).unwrap().every_heading);
}

/// `commands.spin: [−4, 0, 4]` with `headings: all`: each spin over every heading. Against 10⁶
/// headings per spin on the per-command path: the peak and the largest speed at least every
/// sample and within 1e-9 of the best, the smallest speed and the heading error bounding the
/// samples, the RMS to 1e-12 and the mean to 1e-9 (each spin has as many commands).
#[test]
fn a_list_of_spins_is_each_spin_over_every_heading() {
    let mut rng = StdRng::seed_from_u64(16);
    let spins = [-4.0, 0.0, 4.0];
    for (k, drive) in
        [DrivePolicy::Tangent, DrivePolicy::Exact, DrivePolicy::Tangent, DrivePolicy::Exact].into_iter().enumerate()
    {
        let n = rng.random_range(1..=8);
        let layout = random_layout(&mut rng, n);
        let kin = Kinematics::new(&layout);
        let label = format!("{drive:?} layout {k}: {layout:?}");
        let speed = rng.random_range(0.2..2.0);
        let spec = MotionSpec { speed, spin: Spin::List(spins.to_vec()), headings: Headings::All };
        let commands = CommandSet::Motions(Motions::from_spec(spec));
        let model = Model { slip: SlipModel::LeastSquares, drive };
        let summary = summarize(&kin, &commands, model).unwrap();
        assert!(summary.every_heading, "{label}");
        let (mut sum, mut sum_sq, mut samples) = (Sum::default(), Sum::default(), 0usize);
        let (mut peak, mut max_speed, mut min_speed, mut heading) = (0.0f64, 0.0f64, f64::INFINITY, 0.0f64);
        let headings = 1_000_000;
        let mut slips = Vec::new();
        for spin in spins {
            let mut sweep = Sweep::new(&kin, Config { drive, speed, spin, free_spin: false });
            for j in 0..headings {
                let s = sweep.at(360.0 * j as f64 / headings as f64, &mut slips);
                slips.iter().for_each(|&x| {
                    sum.add(x);
                    sum_sq.add(x * x);
                });
                samples += slips.len();
                (peak, max_speed, min_speed) = (peak.max(s.peak), max_speed.max(s.speed), min_speed.min(s.speed));
                heading = heading.max(s.heading_error);
            }
        }
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
        let floor = SLIP_FLOOR * (speed + kin.radius() * 4.0);
        assert!(
            summary.peak_slip >= peak * (1.0 - 1e-14) - floor && near(summary.peak_slip, peak, 1e-9, floor),
            "{label}: {summary:?} vs {peak}"
        );
        let (hi, lo) = (max_speed * (1.0 - SAMPLE_NOISE), min_speed + SAMPLE_NOISE * max_speed);
        assert!(summary.max_speed >= hi && rel(summary.max_speed, max_speed) <= 1e-9, "{label}");
        assert!(summary.min_speed <= lo, "{label}: {summary:?} vs {min_speed}");
        assert!(
            summary.max_heading_error.unwrap().to_radians() >= heading - 1e-12,
            "{label}: {summary:?} vs {heading}"
        );
        if samples > 0 {
            let n = samples as f64;
            assert!(near(summary.rms_slip, (sum_sq.total() / n).sqrt(), RMS, floor), "{label}: {summary:?}");
            let mean = sum.total() / n;
            assert!(near(summary.mean_slip, mean, 1e-9, floor), "{label}: {summary:?} vs {mean}");
        }
    }
}

/// Eight more layouts per configuration at 10⁶ headings:
/// `cargo test --release --test continuous -- --ignored --nocapture`.
#[test]
#[ignore]
fn every_metric_matches_a_million_headings_on_more_layouts() {
    let worst = run(15, 8, 1_000_000, 1e-9);
    println!("worst errors over 10⁶ headings: {worst:?}");
}
