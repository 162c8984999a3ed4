//! Trade-off sweeps (`optimize --sweep`, `spheredrive::usecase::sweep`): a point whose
//! constraint is looser than its neighbour's never scores worse, because each point is also
//! started from its neighbours' optima.

use spheredrive::Design;
use spheredrive::design::Sweepable;
use spheredrive::usecase::{self, Sweep, Swept};

mod common;
use common::{design, shipped_design as shipped};

/// The case of the issue: four rollers in front of a passive support at (0°, −20°), radius
/// 0.11 m, 2 m/s under least squares with the exact drive, azimuths, elevations and tilts free
/// around the runner-up it reported ((125.4, 29.1, 19.7), (156.9, 34.6, 2.8), (194.4, 30.2,
/// −17.9), (220, 20, −28.9)), the separation swept.
const FOUR_AND_A_SUPPORT: &str = "
name: Four rollers and a support
sphere: {radius: 0.11}
model: {slip: least-squares, drive: exact}
commands: {speed: 2.0, headings: {from: 0, to: 360, count: 36}}
design:
  rollers:
    - {azimuth: [100, 150], elevation: [20, 40], tilt: [-40, 40]}
    - {azimuth: [140, 180], elevation: [20, 40], tilt: [-40, 40]}
    - {azimuth: [180, 220], elevation: [20, 40], tilt: [-40, 40]}
    - {azimuth: [210, 260], elevation: [20, 40], tilt: [-40, 40]}
    - {azimuth: 0, elevation: -20, kind: support}
  objective: peak-slip
  solver: {method: particle-swarm, iterations: 30, population: 16, restarts: 2, seed: 1}
";

/// The swept points' best costs, in sweep order.
fn costs(swept: &Swept) -> Vec<f64> {
    swept.results.iter().map(|r| r.best.cost()).collect()
}

/// Along a sweep that tightens the constraint (`tighter`) or loosens it, every point scores at
/// most what each tighter point does, and at most what its own search alone found.
fn check_monotone(design: &Design, spec: &str, tighter: bool) {
    let sweep = Sweep::parse(spec).unwrap();
    let swept = usecase::sweep(design, &sweep, None, &|_| {}).unwrap();
    let cost = costs(&swept);
    for (k, pair) in cost.windows(2).enumerate() {
        let (loose, tight) = if tighter { (pair[0], pair[1]) } else { (pair[1], pair[0]) };
        assert!(loose <= tight + 1e-12 * tight.abs(), "{spec}: points {k}, {}: {cost:?}", k + 1);
    }
    for ((v, d), r) in sweep.values.iter().zip(&swept.designs).zip(&swept.results) {
        let alone = usecase::optimize(d, None, &|_| {}).unwrap().result.best.cost();
        assert!(r.best.cost() <= alone + 1e-12 * alone.abs(), "{spec} at {v}: {} > {alone}", r.best.cost());
        assert!(r.evaluations > 0);
    }
}

#[test]
fn a_looser_separation_never_scores_worse_on_the_four_roller_case() {
    check_monotone(&design(FOUR_AND_A_SUPPORT), "min_separation=15:35:5", true);
}

#[test]
fn a_higher_holding_max_never_scores_worse_on_a_shipped_design() {
    check_monotone(&shipped("design-paper-holder.yaml"), "holding.max=40:60:10", false);
    check_monotone(&shipped("design-paper-holder.yaml"), "holding.min=20:40:10", true);
}

#[test]
fn sweep_specifications_are_parsed_and_checked() {
    let sweep = Sweep::parse("holding.min=25:50:5").unwrap();
    assert_eq!(sweep.parameter, Sweepable::HoldingMin);
    assert_eq!(sweep.values, [25.0, 30.0, 35.0, 40.0, 45.0, 50.0]);
    // The last value lands on TO within rounding of the steps: 0.1 × 3 is 0.30000000000000004.
    assert_eq!(Sweep::parse("min_transmission=0:0.3:0.1").unwrap().values.len(), 4);
    let error = |spec: &str| Sweep::parse(spec).unwrap_err().to_string();
    assert!(error("holding.min").contains("expected NAME=FROM:TO:STEP"));
    assert!(error("tilt=1:2:1").contains("`tilt` cannot be swept; allowed: holding.min, holding.max"));
    assert!(error("holding.min=1:2").contains("three finite numbers"));
    assert!(error("holding.min=1:2:0").contains("STEP must be > 0"));
    assert!(error("holding.min=3:2:1").contains("FROM > TO"));
    assert!(error("holding.min=0:90:0.001").contains("90001 points, at most 10001"));
    assert!(error("min_separation=-5:10:5").contains("within [0, 180]"));
    assert_eq!(Sweepable::MinTransmission.range(), (0.0, 10.0));
}

/// The convergence history ends at the last evaluation counted, its best never rising; a
/// sweep's refined points too.
#[test]
fn the_convergence_history_covers_every_evaluation() {
    let d = shipped("design-paper-holder.yaml");
    let r = spheredrive::optimize(&d, &|_| {}).unwrap();
    let swept = usecase::sweep(&d, &Sweep::parse("holding.min=20:30:10").unwrap(), None, &|_| {}).unwrap();
    for r in std::iter::once(&r).chain(&swept.results) {
        assert_eq!(r.history.last().unwrap().0, r.evaluations);
        assert!(r.history.windows(2).all(|w| w[0].0 < w[1].0 && w[1].1 <= w[0].1), "{:?}", r.history);
    }
}

/// "Distinct" candidates: each differs from every one before it by more than 0.5° in some
/// parameter, so the runner-up is not the best again (the dribbler's were 0.04° apart in tilt,
/// 0.014216 against 0.014217).
#[test]
fn distinct_candidates_never_repeat_the_best() {
    let d = shipped("design-dribbler.yaml");
    let r = spheredrive::optimize(&d, &|_| {}).unwrap();
    assert!(r.candidates.len() >= 2);
    for (k, c) in r.candidates.iter().enumerate() {
        for before in &r.candidates[..k] {
            let apart = c.params.iter().zip(&before.params).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(apart.to_degrees() > 0.5, "candidate {k} within {}° of an earlier one", apart.to_degrees());
        }
    }
    let (best, next) = (r.candidates[0].objective, r.candidates[1].objective);
    assert!(next > best * (1.0 + 1e-4), "{best} then {next}");
}
