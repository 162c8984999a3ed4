//! The final snap to round values and the order of the candidates (docs/models.md, "Design
//! optimisation"), against closed forms and invariants checked here.

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spheredrive::design::search::{optimize, ranked};
use spheredrive::design::snap::{SNAP_TOLERANCE, round_value, snap};
use spheredrive::design::{Design, Evaluation};

mod common;

use common::{design, shipped_design as shipped};

/// The README's first design: least peak slip ratio sin 25° at elevation 25°, tilt 0.
const MY_HOLDER: &str = "name: My three-roller holder
sphere: {radius: 0.1}
model: {drive: exact}
commands: {speed: 1.0, headings: all}
design:
  symmetric: {count: 3, azimuth: 30, elevation: [25, 60], tilt: [-45, 45]}
  constraints: {holding: [25, 60]}
  objective: peak-slip
";

#[test]
fn the_holders_snap_to_tilt_zero_and_the_closed_form() {
    // Closed form (docs/models.md): elevation at its lower bound, tilt 0, peak slip ratio sin θ2,min.
    for (d, min) in [(shipped("design-paper-holder.yaml"), 20f64), (design(MY_HOLDER), 25.0)] {
        let r = optimize(&d, &|_| {}).unwrap();
        let b = &r.best;
        assert!(b.feasible());
        assert_eq!(b.params, vec![min.to_radians(), 0.0], "elevation at the bound, tilt exactly 0");
        assert!(b.layout.rollers.iter().all(|c| c.tilt == 0.0 && c.elevation == min.to_radians()));
        assert!((b.objective - min.to_radians().sin()).abs() <= 1e-9, "{} vs sin {min}°", b.objective);
        // At tilt 0 exactly the three contacts span a plane of ω: rank 2 (at −2.2e-6°, rank 3
        // with condition 3e7).
        assert_eq!(b.summary.as_ref().unwrap().rank, 2);
    }
}

/// Points a hair away from round values, as a search ends: each candidate moved by up to
/// 1e-7 rad in every parameter, and random points of the box.
fn near_points(d: &Design, rng: &mut StdRng) -> Vec<Vec<f64>> {
    let r = optimize(d, &|_| {}).unwrap();
    let bounds = d.bounds();
    let mut out = Vec::new();
    for c in &r.candidates {
        for _ in 0..2 {
            out.push(c.params.iter().map(|x| x + rng.random_range(-1e-7..=1e-7)).collect());
        }
    }
    for _ in 0..4 {
        out.push(bounds.iter().map(|(lo, hi)| rng.random_range(*lo..=*hi)).collect());
    }
    out
}

#[test]
fn a_snap_never_costs_more_than_the_tolerance_nor_breaks_feasibility() {
    let mut rng = StdRng::seed_from_u64(3);
    for name in ["design-paper-holder.yaml", "design-dribbler.yaml", "design-four-roller.yaml", "design-ballbot.yaml"] {
        let d = shipped(name);
        let bounds = d.bounds();
        let mut moved = 0;
        for x in near_points(&d, &mut rng) {
            let e = d.reported(&x, None);
            let s = snap(&d, &e);
            let (c0, c1) = (e.cost(), s.cost());
            assert!(c1 <= c0 + SNAP_TOLERANCE * c0.abs(), "{name}: {c1} > {c0} at {x:?}");
            assert!(!e.feasible() || s.feasible(), "{name}: the snap broke feasibility at {x:?}");
            // Every parameter is its own or its round value, and the snapped cost is the
            // evaluation's of the snapped point.
            for (k, (lo, hi)) in bounds.iter().enumerate() {
                assert!(s.params[k] == e.params[k] || s.params[k] == round_value(e.params[k], *lo, *hi), "{name}");
            }
            assert_eq!(c1, d.reported(&s.params, None).cost(), "{name}");
            moved += usize::from(s.params != e.params);
        }
        assert!(moved > 0, "{name}: nothing snapped, so the check says little");
    }
}

/// The order a result promises, checked from the fields: feasible ones first by their
/// (robust) objective, then infeasible ones by violation; `best` is the first.
fn in_order(list: &[Evaluation]) -> bool {
    let key = |e: &Evaluation| {
        if e.feasible() { (0, e.robust_objective.unwrap_or(e.objective)) } else { (1, e.violation) }
    };
    list.windows(2).all(|w| {
        let (a, b) = (key(&w[0]), key(&w[1]));
        a.0 < b.0 || (a.0 == b.0 && a.1 <= b.1)
    })
}

#[test]
fn candidates_are_feasible_first_by_objective_then_by_violation() {
    for name in ["design-holder-dry.yaml", "design-holder-robust.yaml", "design-paper-holder.yaml"] {
        let d = shipped(name);
        let r = optimize(&d, &|_| {}).unwrap();
        assert!(in_order(&r.candidates), "{name}: {:?}", r.candidates.iter().map(|c| c.cost()).collect::<Vec<_>>());
        assert_eq!(&r.best, &r.candidates[0], "{name}");
    }
    // The shipped dry holder has infeasible runners-up, the slip of some below a feasible one's.
    let r = optimize(&shipped("design-holder-dry.yaml"), &|_| {}).unwrap();
    assert!(r.candidates.iter().any(|c| !c.feasible()) && r.candidates.iter().any(|c| c.feasible()));
    // Random points of a box half outside `holding`, shuffled: ranked puts them in order.
    let d = shipped("design-paper-holder.yaml");
    let mut d2 = d.clone();
    d2.constraints.holding = Some((20f64.to_radians(), 40f64.to_radians()));
    let mut rng = StdRng::seed_from_u64(5);
    let bounds = d2.bounds();
    let list: Vec<Evaluation> = (0..40)
        .map(|_| d2.evaluate(&bounds.iter().map(|(lo, hi)| rng.random_range(*lo..=*hi)).collect::<Vec<_>>()))
        .collect();
    let feasible = list.iter().filter(|e| e.feasible()).count();
    assert!(feasible > 0 && feasible < list.len());
    let out = ranked(list.clone());
    assert!(in_order(&out));
    assert_eq!(out.len(), list.len(), "random points are 0.5° apart");
}

/// An infeasible evaluation is left exactly as it is, even a hair from round values.
#[test]
fn an_infeasible_candidate_is_not_snapped() {
    // Three contacts 120° apart in azimuth are never 170° apart: every layout violates it.
    let d = design(&MY_HOLDER.replace("holding: [25, 60]", "holding: [25, 60], min_separation: 170"));
    let x = [25.00001f64.to_radians(), 1e-7f64.to_radians()];
    let e = d.reported(&x, None);
    assert!(!e.feasible(), "the point violates min_separation");
    assert_ne!(x.to_vec(), [25f64.to_radians(), 0.0], "round values differ from the point");
    let s = snap(&d, &e);
    assert_eq!(s.params, e.params);
    assert_eq!(s.objective.to_bits(), e.objective.to_bits());
}
