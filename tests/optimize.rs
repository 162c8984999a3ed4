//! The design search against independent values: the closed-form optimum of the symmetric
//! holder, an exhaustive grid, the isotropy angle of a ballbot, and the constraints.

use spheredrive::SlipModel;
use spheredrive::design::search::optimize;
use spheredrive::design::{Design, Evaluation};

mod common;
use common::{design, shipped_design as shipped};

const HEAD: &str = "sphere: {radius: 0.1}\nmodel: {slip: least-squares, drive: exact}\ncommands: {speed: 1.0, headings: {count: 180}}\n";

fn sin20() -> f64 {
    20f64.to_radians().sin()
}

/// Every constraint of the design holds for this layout (checked here, independently).
fn satisfies(e: &Evaluation, holding: (f64, f64), min_separation: f64) -> bool {
    let held = e.layout.rollers.iter().all(|r| {
        let d = r.elevation.to_degrees();
        d >= holding.0 - 1e-9 && d <= holding.1 + 1e-9
    });
    let apart = e.layout.min_separation().is_none_or(|s| s.to_degrees() >= min_separation - 1e-9);
    held && apart
}

#[test]
fn symmetric_holder_optimum_is_the_closed_form() {
    // docs/models.md, "Design optimisation": exact drive, least squares: elevation at its lower bound, tilt 0, sin 20°.
    let d = design(&format!(
        "{HEAD}design:\n  symmetric: {{count: 3, azimuth: 30, elevation: [20, 60], tilt: [-90, 90]}}\n  constraints: {{holding: [20, 60]}}\n"
    ));
    let r = optimize(&d, &|_| {}).unwrap();
    assert!(r.best.feasible());
    assert!((r.best.objective / sin20() - 1.0).abs() < 1e-3, "{} vs {}", r.best.objective, sin20());
    let (elevation, tilt) = (r.best.params[0].to_degrees(), r.best.params[1].to_degrees());
    assert!((elevation - 20.0).abs() < 0.01, "elevation {elevation}");
    // The peak is flat in the tilt near 0 (second order), so the tilt is found to a degree.
    assert!(tilt.abs() < 1.0, "tilt {tilt}");
}

#[test]
fn nine_free_angles_with_separation_reach_the_closed_form() {
    let roller = "    - {azimuth: [0, 360], elevation: [20, 60], tilt: [-90, 90]}\n";
    let d = design(&format!(
        "{HEAD}design:\n  rollers:\n{roller}{roller}{roller}  constraints: {{holding: [20, 60], min_separation: 30}}\n  solver: {{iterations: 150, population: 40, restarts: 8, seed: 1}}\n"
    ));
    let r = optimize(&d, &|_| {}).unwrap();
    assert!(r.best.feasible() && satisfies(&r.best, (20.0, 60.0), 30.0));
    assert!((r.best.objective / sin20() - 1.0).abs() < 1e-3, "{} vs {}", r.best.objective, sin20());
    for c in r.candidates.iter().filter(|c| c.feasible()) {
        assert!(satisfies(c, (20.0, 60.0), 30.0), "candidate breaks a constraint: {:?}", c.params);
    }
}

#[test]
fn two_parameters_agree_with_an_exhaustive_grid() {
    // Tangent drive, rms slip: no closed form; a 0.5° grid then a 0.01° grid around its best.
    let text = "sphere: {radius: 0.1}\ncommands: {speed: 1.0, headings: {count: 72}}\ndesign:\n  symmetric: {count: 3, azimuth: 30, elevation: [10, 60], tilt: [-60, 60]}\n  objective: rms-slip\n  solver: {iterations: 80, population: 24, restarts: 4, seed: 3}\n";
    let d = design(text);
    let r = optimize(&d, &|_| {}).unwrap();
    let score = |e: f64, t: f64| d.evaluate(&[e.to_radians(), t.to_radians()]).cost();
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 0..=100 {
        for j in 0..=240 {
            let (e, t) = (10.0 + 0.5 * i as f64, -60.0 + 0.5 * j as f64);
            let c = score(e, t);
            if c < best.0 {
                best = (c, e, t);
            }
        }
    }
    let coarse = best;
    for i in -50..=50 {
        for j in -50..=50 {
            let (e, t) =
                ((coarse.1 + 0.01 * i as f64).clamp(10.0, 60.0), (coarse.2 + 0.01 * j as f64).clamp(-60.0, 60.0));
            let c = score(e, t);
            if c < best.0 {
                best = (c, e, t);
            }
        }
    }
    assert!(
        (r.best.objective - best.0).abs() <= 1e-3 * best.0,
        "optimiser {} vs grid {} at {:?}",
        r.best.objective,
        best.0,
        best
    );
}

#[test]
fn an_impossible_problem_is_reported_infeasible() {
    // Three contacts at 50°-60° elevation cannot be 170° apart (at most 2·(90° − 50°) = 80°).
    let d = design(&format!(
        "{HEAD}design:\n  rollers:\n    - {{azimuth: [0, 360], elevation: [50, 60]}}\n    - {{azimuth: [0, 360], elevation: [50, 60]}}\n    - {{azimuth: [0, 360], elevation: [50, 60]}}\n  constraints: {{holding: [50, 60], min_separation: 170}}\n"
    ));
    let r = optimize(&d, &|_| {}).unwrap();
    assert!(!r.best.feasible() && r.best.violation > 0.0);
    assert!(r.candidates.iter().all(|c| !c.feasible()));
}

#[test]
fn ballbot_isotropy_angle_is_the_magic_angle() {
    // Omniwheels with tangential drive: G = diag(3/2 s², 3/2 s², 3 c²); K is isotropic for
    // tan² θ = 2, θ = −54.7356°.
    let text = "sphere: {radius: 0.11}\nmodel: {drive: exact}\ncommands: {speed: 0.5, spin: 1, headings: {count: 12}}\ndesign:\n  symmetric: {count: 3, elevation: [-80, -10], tilt: 90, kind: omni}\n  objective: condition\n  solver: {method: nelder-mead, restarts: 3}\n";
    let r = optimize(&design(text), &|_| {}).unwrap();
    let want = -(2f64.sqrt().atan().to_degrees());
    assert!((r.best.params[0].to_degrees() - want).abs() < 1e-3, "{} vs {want}", r.best.params[0].to_degrees());
    assert!((r.best.objective - 1.0).abs() < 1e-6);
}

#[test]
fn the_same_seed_gives_the_same_result() {
    let roller = "    - {azimuth: [0, 360], elevation: [20, 60], tilt: [-90, 90]}\n";
    let text = format!(
        "{HEAD}design:\n  rollers:\n{roller}{roller}{roller}  constraints: {{min_separation: 30}}\n  solver: {{iterations: 40, population: 16, restarts: 3, seed: 7}}\n"
    );
    let (a, b) = (optimize(&design(&text), &|_| {}).unwrap(), optimize(&design(&text), &|_| {}).unwrap());
    assert_eq!(a, b);
    let other = optimize(&design(&text.replace("seed: 7", "seed: 8")), &|_| {}).unwrap();
    assert_ne!(a.best.params, other.best.params, "the seed matters");
}

/// The symmetric holder at elevation 20° under dry friction and the `tangent` rule, tilt free in
/// `tilt`, over 12 headings (small, for a quick test).
fn dry_holder(tilt: &str, constraints: &str) -> Design {
    design(&format!(
        "sphere: {{radius: 0.1}}\nmodel: {{slip: coulomb, drive: tangent}}\ncommands: {{speed: 1.0, headings: {{count: 12}}}}\n\
         design:\n  symmetric: {{count: 3, azimuth: 30, elevation: 20, tilt: {tilt}}}\n  constraints: {{holding: [20, 60]{constraints}}}\n\
         \x20 solver: {{method: particle-swarm, iterations: 12, population: 10, restarts: 1, seed: 1}}\n"
    ))
}

/// Smallest achieved / commanded travel speed of a layout over the design's commands, from
/// a fresh simulation's per-command speeds (not from the search's summary).
fn lowest_transmission(d: &Design, e: &Evaluation) -> f64 {
    let sim = spheredrive::Simulation::run(&spheredrive::Kinematics::new(&e.layout), &d.commands, d.model).unwrap();
    (0..sim.len()).map(|k| sim.velocity(k).norm() / 1.0).fold(f64::INFINITY, f64::min)
}

#[test]
fn slip_ratio_objectives_need_half_the_commanded_speed_by_default() {
    use spheredrive::design::{DEFAULT_MIN_TRANSMISSION, DesignWarning};
    // Over tilts in [-90, -40] every layout with tilt below about -45° lags: the slip ratio is
    // lowest where the ball hardly moves (tilt near -89°, transmission < 0.01).
    let standing = dry_holder("[-90, -40]", ", min_transmission: 0");
    assert_eq!(standing.constraints.min_transmission, Some(0.0));
    let r = optimize(&standing, &|_| {}).unwrap();
    assert!(r.best.feasible());
    let t = lowest_transmission(&standing, &r.best);
    assert!(t < 0.05, "with min_transmission: 0 the optimum stands still; transmission {t}");
    let warned = standing.warnings(&r.best);
    assert!(matches!(warned[..], [DesignWarning::LowTransmission { achieved, .. }] if (achieved - t).abs() < 1e-9));
    // The same search without the setting: the default keeps the ball moving.
    let moving = dry_holder("[-90, -40]", "");
    assert_eq!(moving.constraints.min_transmission, Some(DEFAULT_MIN_TRANSMISSION));
    let m = optimize(&moving, &|_| {}).unwrap();
    assert!(m.best.feasible());
    let t = lowest_transmission(&moving, &m.best);
    assert!(t >= DEFAULT_MIN_TRANSMISSION - 1e-9, "default constraint: transmission {t}");
    assert!(m.best.objective >= r.best.objective - 1e-12, "the relaxed search cannot do worse");
    // Over the whole tilt range the default-constrained optimum travels at the commanded speed.
    let full = dry_holder("[-90, 90]", "");
    let f = optimize(&full, &|_| {}).unwrap();
    assert!(lowest_transmission(&full, &f.best) >= DEFAULT_MIN_TRANSMISSION);
}

#[test]
fn the_condition_objective_has_no_default_transmission() {
    let d = design(&format!(
        "{HEAD}design:\n  symmetric: {{count: 3, azimuth: 30, elevation: [20, 60], tilt: 0}}\n  objective: condition\n"
    ));
    assert_eq!(d.constraints.min_transmission, None);
}

#[test]
fn the_shipped_dry_holder_beats_a_grid_and_keeps_the_ball_moving() {
    let d = shipped("design-holder-dry.yaml");
    let r = optimize(&d, &|_| {}).unwrap();
    assert!(r.best.feasible());
    // Brute force: elevations 20..60 by 5°, tilts −90..90 by 1°, the same commands, model and
    // constraints (cost = objective when feasible).
    let grid = (0..=8)
        .flat_map(|i| (-90..=90).map(move |t| (20.0 + 5.0 * i as f64, t as f64)))
        .map(|(e, t)| d.evaluate(&[f64::to_radians(e), f64::to_radians(t)]).cost())
        .fold(f64::INFINITY, f64::min);
    assert!(r.best.objective <= grid + 1e-9, "search {} vs grid {grid}", r.best.objective);
    assert!(lowest_transmission(&d, &r.best) > 0.99, "the dry optimum follows the command");
    assert!((r.best.params[0].to_degrees() - 20.0).abs() < 1e-6, "holding at the lower bound");
}

/// A shipped problem file's design.
/// Under dry friction over every heading, the cost against a searcher's best
/// (`Design::cost_below`, src/design/dry.rs) is the cost itself where that is below the best,
/// and otherwise a value between the best and the cost: along random walks of the parameters
/// (a particle's moves, its memo carried along), for bests just above, just below and far
/// from the cost. On the shipped dry holder and variants: a spin list, free spin, a binding
/// transmission, the `rms-slip` objective, and three rollers without symmetry (one period =
/// the whole circle). The early stop must happen for the check to mean anything.
#[test]
fn a_dry_cost_against_a_best_is_the_cost_or_a_bound_that_reaches_the_best() {
    use rand::{Rng, SeedableRng};
    use spheredrive::design::Memo;
    let text =
        std::fs::read_to_string(format!("{}/problems/design-holder-dry.yaml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let headings = "  headings: all\n";
    let three = "design:\n  rollers:\n    - {azimuth: 30, elevation: 20, tilt: [-90, 90]}\n    - {azimuth: 150, elevation: [20, 40], tilt: [-90, 90]}\n    - {azimuth: 270, elevation: 20, tilt: [-90, 90]}\n  solver:";
    let variants = [
        text.clone(),
        text.replace(headings, "  headings: all\n  spin: [-3, 0, 3]\n"),
        text.replace(headings, "  headings: all\n  spin: free\n"),
        text.replace("holding: [20, 60]", "holding: [20, 60]\n    min_transmission: 0.999"),
        text.replace("objective: peak-slip", "objective: rms-slip"),
        format!("{}{three}{}", &text[..text.find("design:").unwrap()], &text[text.find("  solver:").unwrap() + 9..]),
    ];
    let mut rng = rand::rngs::StdRng::seed_from_u64(23);
    let (mut stopped, mut checked) = (0, 0);
    for (v, text) in variants.iter().enumerate() {
        let d = design(text);
        let bounds = d.bounds();
        for _ in 0..3 {
            let mut memo = Memo::default();
            let mut x: Vec<f64> = bounds.iter().map(|(lo, hi)| rng.random_range(*lo..=*hi)).collect();
            for step in 0..12 {
                let scale = 0.3 * 0.6f64.powi(step);
                for (p, (lo, hi)) in x.iter_mut().zip(&bounds) {
                    *p = (*p + scale * (hi - lo) * rng.random_range(-1.0..1.0)).clamp(*lo, *hi);
                }
                let cost = d.cost(&x);
                for best in [cost + 1e-9, cost - 1e-9, cost - 1e-4, cost - 0.05, cost + 0.05] {
                    let got = d.cost_below(&x, best, &mut memo.clone());
                    if got < best {
                        assert_eq!(got.to_bits(), cost.to_bits(), "variant {v} at {x:?}, best {best}: {got} vs {cost}");
                    } else {
                        assert!(got <= cost, "variant {v} at {x:?}, best {best}: bound {got} above the cost {cost}");
                        stopped += usize::from(got != cost);
                    }
                    checked += 1;
                }
                // The particle's own cost against its best: the memo moves on.
                d.cost_below(&x, f64::INFINITY, &mut memo);
            }
        }
    }
    assert!(stopped * 10 > checked, "{stopped} of {checked} costs stopped early");
}

/// The swarm with the early stop gives the swarm of the full costs, bit for bit, on the shipped
/// dry holder (a shorter run): the same best position and cost.
#[test]
fn the_dry_holders_swarm_is_the_same_with_the_early_stop() {
    use rand::SeedableRng;
    use spheredrive::design::Memo;
    use spheredrive::design::swarm::particle_swarm;
    let d = shipped("design-holder-dry.yaml");
    let bounds = d.bounds();
    let rng = || rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let full = particle_swarm(&bounds, 24, 30, rng(), |x, _, _: &mut ()| d.cost(x)).unwrap();
    let early = particle_swarm(&bounds, 24, 30, rng(), |x, best, memo: &mut Memo| d.cost_below(x, best, memo)).unwrap();
    assert_eq!(full, early);
}

/// Under dry friction over every heading the search's cost takes the peak slip and least
/// speed alone under `peak-slip` (src/design/dry.rs): on the shipped dry design problems it is
/// the full evaluation's cost to 1e-9, at random parameters inside and outside the box.
#[test]
fn the_dry_peak_cost_is_the_evaluations_cost() {
    use rand::{Rng, SeedableRng};
    let root = env!("CARGO_MANIFEST_DIR");
    let designs: Vec<(String, Design)> = std::fs::read_dir(format!("{root}/problems"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("design-"))
        .map(|e| (e.file_name().to_string_lossy().into_owned(), design(&std::fs::read_to_string(e.path()).unwrap())))
        .filter(|(_, d)| d.model.slip != SlipModel::LeastSquares)
        .collect();
    assert!(!designs.is_empty());
    let mut rng = rand::rngs::StdRng::seed_from_u64(13);
    let mut feasible = 0;
    for (name, d) in &designs {
        let bounds = d.bounds();
        for _ in 0..60 {
            let p: Vec<f64> = bounds.iter().map(|(lo, hi)| rng.random_range(lo - 0.2..=hi + 0.2)).collect();
            let (got, want) = (d.cost(&p), d.evaluate(&p).cost());
            assert!((got - want).abs() <= 1e-9 * want.abs(), "{name} at {p:?}: {got} vs {want}");
            feasible += usize::from(want < 1e6);
        }
    }
    // Feasible and infeasible points were both met.
    assert!(feasible > 0 && feasible < 60 * designs.len(), "{feasible}");
}

/// An N-fold symmetric design is scored by the search over the first 1/N of its headings
/// (src/design/symmetry.rs): the same cost as the full evaluation up to rounding, under every
/// law and drive, with spin, and with infeasible commands counted N times.
#[test]
fn a_symmetric_design_costs_the_same_over_a_fundamental_domain() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(17);
    for (model, commands, count) in [
        ("{slip: coulomb, drive: tangent}", "{speed: 1.0, headings: all}", 3),
        ("{slip: coulomb, drive: tangent}", "{speed: 0.5, headings: {from: 10, to: 370, count: 72}, spin: 3}", 4),
        ("{slip: creep, creep_speed: 0.05, drive: tangent}", "{speed: 1.0, headings: {count: 36}}", 3),
        ("{slip: least-squares, drive: exact}", "{speed: 1.0, headings: {count: 90}, spin: [-2, 2]}", 5),
        ("{slip: coulomb, drive: exact}", "{speed: 1.0, headings: {count: 12}}", 3),
    ] {
        let d = design(&format!(
            "sphere: {{radius: 0.1}}\nmodel: {model}\ncommands: {commands}\ndesign:\n  symmetric: {{count: {count}, azimuth: [0, 120], elevation: [-30, 60], tilt: [-90, 90]}}\n  constraints: {{holding: [-20, 50], min_transmission: 0.8}}\n"
        ));
        let points = if model.contains("exact") && model.contains("coulomb") { 6 } else { 30 };
        let mut feasible = 0;
        for _ in 0..points {
            let p: Vec<f64> = d.bounds().iter().map(|(lo, hi)| rng.random_range(*lo..=*hi)).collect();
            let (got, want) = (d.cost(&p), d.evaluate(&p).cost());
            assert!((got - want).abs() <= 1e-9 * want.abs(), "{model} {commands} at {p:?}: {got} vs {want}");
            feasible += usize::from(want < 1e6);
        }
        assert!(feasible > 0 && feasible < points, "{model} {commands}: {feasible} of {points} feasible");
    }
}
