//! The shipped design problems' answers (README, "Design problems"): each best layout is
//! measured again by `Simulation::run` (the per-command path, one command at a time, not the
//! design loop's column-wise or continuous cost), against closed forms where there are some,
//! and none is worse than README states.

use spheredrive::design::search::{Phase, optimize};
use spheredrive::design::{Design, Evaluation};
use spheredrive::metrics::Summary;
use spheredrive::problem::{self, Problem};
use spheredrive::report::status_text;
use spheredrive::{CommandSet, Kinematics, Model, Simulation};

mod common;

fn shipped(name: &str) -> (Problem, Design) {
    let text = std::fs::read_to_string(common::problem(name)).unwrap();
    let problem = problem::parse(&text).unwrap();
    let design = problem.design().cloned().unwrap();
    (problem, design)
}

fn best(design: &Design) -> Evaluation {
    let result = optimize(design, &|_| {}).unwrap();
    assert!(result.best.feasible(), "{:?}", result.best);
    result.best
}

fn simulated(e: &Evaluation, commands: &CommandSet, model: Model) -> Summary {
    Simulation::run(&Kinematics::new(&e.layout), commands, model).unwrap().summary
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs()
}

/// The objective as `simulate` reports it.
type Measure = fn(&Summary) -> f64;

/// Sampled headings: the problem's own commands, one at a time, give the objective and meet
/// the constraints; README's figure (4 digits) is an upper bound.
#[test]
fn the_sampled_designs_are_what_their_commands_measure() {
    // (file, README's figure, the objective as simulate reports it)
    let cases: [(&str, f64, Measure); 2] = [
        ("design-four-roller.yaml", 0.3583, |s| s.peak_slip_ratio.unwrap()),
        ("design-dribbler.yaml", 0.0142, |s| s.rms_slip_ratio.unwrap()),
    ];
    for (name, readme, objective) in cases {
        let (problem, design) = shipped(name);
        let e = best(&design);
        let s = simulated(&e, &problem.commands, problem.model);
        assert!(!s.every_heading, "{name}: sampled headings");
        assert!(
            close(objective(&s), e.objective, 1e-9),
            "{name}: simulate {} vs optimize {}",
            objective(&s),
            e.objective
        );
        assert!(e.objective <= readme + 5e-5, "{name}: {} is worse than README's {readme}", e.objective);
        let c = &design.constraints;
        if let Some(t) = c.min_transmission {
            assert!(s.min_transmission.unwrap() >= t - 1e-9, "{name}: {s:?}");
        }
        let separation = e.layout.min_separation().unwrap().to_degrees();
        assert!(c.min_separation.is_none_or(|m| separation >= m.to_degrees() - 1e-9), "{name}: {separation}°");
        assert_eq!(s.infeasible_commands, 0, "{name}");
    }
}

/// The paper holder under dry friction: over every heading its peak slip ratio is at least
/// every one of 1,440 headings solved one by one, and within 1e-4 of the largest; elevation at
/// its bound, tilt 0 (the least-squares optimum's shape, docs/models.md).
#[test]
fn the_dry_holder_is_what_a_dense_sweep_measures() {
    let (problem, design) = shipped("design-holder-dry.yaml");
    let e = best(&design);
    assert!(e.layout.rollers.iter().all(|r| r.tilt == 0.0 && (r.elevation - 20f64.to_radians()).abs() < 1e-12));
    let sweep = CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 1440);
    let s = simulated(&e, &sweep, problem.model);
    let sampled = s.peak_slip_ratio.unwrap();
    assert!(sampled <= e.objective * (1.0 + 1e-9), "a sample {sampled} above the peak {}", e.objective);
    assert!(close(sampled, e.objective, 1e-4), "sampled {sampled} vs {}", e.objective);
    assert!(e.objective <= 0.5130 + 5e-5, "{} is worse than README's 0.5130", e.objective);
}

/// The ballbot's omniwheels: K is isotropic where tan² θ = 2, θ = −54.7356°, condition 1.
#[test]
fn the_ballbot_finds_the_isotropic_zenith_angle() {
    let (problem, design) = shipped("design-ballbot.yaml");
    let e = best(&design);
    let want = -(2f64.sqrt().atan());
    for r in &e.layout.rollers {
        assert!((r.elevation - want).abs() < 1e-6, "{} vs {}", r.elevation.to_degrees(), want.to_degrees());
    }
    let s = simulated(&e, &problem.commands, problem.model);
    assert!(close(s.condition.unwrap(), 1.0, 1e-9), "{s:?}");
}

/// A polish whose runs converge is not restarted (the paper holder: every run converges), and
/// one whose runs stop at their limit is (the four-roller holder), as the status says.
#[test]
fn only_runs_that_stop_at_their_limit_are_restarted() {
    let polish = |status: &[Phase]| {
        let found = status.iter().find_map(|p| if let Phase::Polish(p) = p { Some(*p) } else { None });
        found.expect("a polish phase")
    };
    let (_, holder) = shipped("design-paper-holder.yaml");
    let status = optimize(&holder, &|_| {}).unwrap().status;
    let p = polish(&status);
    assert!(p.runs == 5 && p.converged == 5 && p.restarted == 0, "{p:?}");
    let text = status_text(&status);
    assert!(text.contains("5 runs, 5 converged") && !text.contains("restarted"), "{text}");
    let (_, four) = shipped("design-four-roller.yaml");
    let status = optimize(&four, &|_| {}).unwrap().status;
    let p = polish(&status);
    assert!(p.converged == 0 && p.restarted == 2, "{p:?}");
    let text = status_text(&status);
    assert!(text.contains("0 converged") && text.contains("the 2 that stopped lowest restarted"), "{text}");
}

/// The polish's restarts, like the rest of the search, give the same answer whatever the
/// number of threads: the four-roller holder (whose runs are restarted) on 1 and on 3.
#[test]
fn the_answer_does_not_depend_on_the_thread_count() {
    let (_, four) = shipped("design-four-roller.yaml");
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| optimize(&four, &|_| {}).unwrap())
    };
    let (one, three) = (on(1), on(3));
    assert_eq!(one.best.params, three.best.params);
    assert_eq!(one.candidates, three.candidates);
    assert_eq!((one.evaluations, &one.status, &one.history), (three.evaluations, &three.status, &three.history));
}
