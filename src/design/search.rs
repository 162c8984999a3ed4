//! The search (docs/models.md, "Design optimisation"): a particle swarm over the parameter box
//! ([`super::swarm`]), polished by argmin's Nelder-Mead from the swarm's best and from seeded
//! random starts, in parallel (rayon), the two lowest runs that stop at their iteration limit
//! restarted with a fresh simplex ([`RESTARTED_RUNS`], [`POLISH_RESTARTS`]).
//! Every random choice comes from the seed, and results are gathered in a fixed order, so the
//! same design and seed give the same answer.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{CostFunction, Error, Executor, State, TerminationReason};
use argmin::solver::neldermead::NelderMead;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;

use super::snap::{SNAP_STEP_DEGREES, snap};
use super::swarm::particle_swarm;
use super::{Design, Evaluation, Memo, Method, SettingsError};

/// How many distinct candidates a result keeps.
pub const CANDIDATES: usize = 5;

/// The result of a design search.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignResult {
    /// The best design found (feasible if any was).
    pub best: Evaluation,
    /// The best few distinct designs, best first ([`ranked`]): the feasible ones by their
    /// (robust) objective, then the infeasible ones by their violation.
    pub candidates: Vec<Evaluation>,
    /// Objective evaluations made.
    pub evaluations: usize,
    /// What the solvers reported.
    pub status: String,
    /// Convergence: (evaluations so far, best cost so far) at each improvement, with the
    /// swarm's parallel evaluations counted per generation and the Nelder-Mead runs one after
    /// another in start order (a restarted run's restarts right after it, in its start's
    /// place), so that it does not depend on thread timing.
    pub history: Vec<(usize, f64)>,
    /// The best layout under small mounting errors ([`Design::probe`]); `None` where it has
    /// no summary.
    pub probe: Option<super::probe::Probe>,
}

/// The probe of a search's best layout ([`Design::probe`]).
fn probe_of(design: &Design, best: &Evaluation) -> Option<super::probe::Probe> {
    design.probe(&best.layout, best.summary.as_ref()?.peak_slip)
}

/// The objective as the searches see it, counting evaluations and reporting progress.
#[derive(Clone, Copy)]
struct Cost<'a> {
    design: &'a Design,
    evaluations: &'a AtomicUsize,
    progress: &'a (dyn Fn(usize) + Sync),
    /// Every cost in call order (one phase or run).
    log: &'a Mutex<Vec<f64>>,
}

impl Cost<'_> {
    /// The cost of `params` for a searcher whose best so far is `best`
    /// ([`Design::cost_below`]), counted and logged.
    fn below(&self, params: &[f64], best: f64, memo: &mut Memo) -> f64 {
        let n = self.evaluations.fetch_add(1, Ordering::Relaxed) + 1;
        if n.is_multiple_of(256) {
            (self.progress)(n);
        }
        let c = self.design.cost_below(params, best, memo);
        if let Ok(mut log) = self.log.lock() {
            log.push(c);
        }
        c
    }
}

impl CostFunction for Cost<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, params: &Vec<f64>) -> Result<f64, Error> {
        Ok(self.below(params, f64::INFINITY, &mut Memo::default()))
    }
}

/// Appends a phase's costs to the history: the running best, taken every `chunk` costs (a
/// swarm generation, whose order within is thread timing) or every cost (`chunk` = 1).
fn record(history: &mut Vec<(usize, f64)>, count: &mut usize, costs: &[f64], chunk: usize) {
    for block in costs.chunks(chunk.max(1)) {
        *count += block.len();
        let best = block.iter().copied().fold(f64::INFINITY, f64::min);
        if history.last().is_none_or(|&(_, b)| best < b) {
            history.push((*count, best));
        }
    }
}

/// Runs the design's search; `progress` is called now and then with the evaluation count.
/// Fails only when the solver settings are outside their ranges ([`super::SolverSettings::validate`]).
pub fn optimize(design: &Design, progress: &(dyn Fn(usize) + Sync)) -> Result<DesignResult, SettingsError> {
    design.solver.validate()?;
    // Robust designs score over deviations drawn from the solver's seed: draw them once here
    // when the seed changed since the design was made (`optimize --seed`).
    let seed = design.solver.seed;
    let reseeded = design
        .robust
        .as_ref()
        .filter(|r| r.seed() != seed)
        .map(|r| Design { robust: Some(r.reseeded(seed)), ..design.clone() });
    let design = reseeded.as_ref().unwrap_or(design);
    let evaluations = AtomicUsize::new(0);
    let (mut history, mut count) = (Vec::new(), 0);
    let bounds = design.bounds();
    let s = design.solver;
    let mut rng = StdRng::seed_from_u64(s.seed);
    let mut starts: Vec<Vec<f64>> = Vec::new();
    let mut status = Vec::new();
    if bounds.is_empty() {
        let best = design.reported(&[], None);
        return Ok(DesignResult {
            probe: probe_of(design, &best),
            history: vec![(1, best.cost())],
            candidates: vec![best.clone()],
            best,
            evaluations: 1,
            status: "no free parameter".into(),
        });
    }
    match s.method {
        Method::ParticleSwarm => {
            let log = Mutex::new(Vec::new());
            let cost = Cost { design, evaluations: &evaluations, progress, log: &log };
            let rng = StdRng::seed_from_u64(s.seed);
            let best =
                particle_swarm(&bounds, s.population, s.iterations, rng, |x, best, memo| cost.below(x, best, memo));
            record(&mut history, &mut count, &log.into_inner().unwrap_or_default(), s.population);
            starts.extend(best.map(|b| b.position));
            // The swarm runs all its generations; the words are argmin's (`MaxItersReached`).
            status.push("particle swarm: Maximum number of iterations reached".to_string());
        }
        Method::NelderMead => starts.push(centre(&bounds)),
    }
    starts.extend((0..s.restarts).map(|_| bounds.iter().map(|(lo, hi)| rng.random_range(*lo..=*hi)).collect()));
    if starts.is_empty() {
        // The swarm found no cost that is a number and no restarts were asked for: polish
        // from the box's centre.
        starts.push(centre(&bounds));
    }
    let logs: Vec<Mutex<Vec<f64>>> = starts.iter().map(|_| Mutex::new(Vec::new())).collect();
    let counted = |log| Cost { design, evaluations: &evaluations, progress, log };
    let runs = polish(&starts, &logs, &bounds, s.polish_iterations(), counted);
    for log in logs {
        record(&mut history, &mut count, &log.into_inner().unwrap_or_default(), 1);
    }
    let polish = polish_status(&runs, s.polish_iterations());
    status.push(polish);
    // The runs' ends and their starts ranked by the search's cost; the distinct best are
    // evaluated over every command (under dry friction a whole circle): in parallel, gathered
    // in order.
    let ends = runs.iter().map(|run| run.end.as_slice()).chain(starts.iter().map(Vec::as_slice)).collect::<Vec<_>>();
    let best = distinct_best(design, &ends);
    let reported: Vec<Evaluation> = best.par_iter().map(|(x, cost)| design.reported(x, Some(*cost))).collect();
    let snapped: Vec<Evaluation> = reported.par_iter().map(|e| snap(design, e)).collect();
    let moved = reported.iter().zip(&snapped).filter(|(a, b)| a.params != b.params).count();
    status.push(format!(
        "snap: {moved} of {} candidates moved to round values (multiples of {SNAP_STEP_DEGREES}° or a bound)",
        snapped.len()
    ));
    let candidates = ranked(snapped);
    let best = candidates.first().cloned().unwrap_or_else(|| design.evaluate(&centre(&bounds)));
    Ok(DesignResult {
        probe: probe_of(design, &best),
        best,
        candidates,
        evaluations: evaluations.load(Ordering::Relaxed),
        status: status.join("; "),
        history,
    })
}

/// The centre of the parameter box.
fn centre(bounds: &[(f64, f64)]) -> Vec<f64> {
    bounds.iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect()
}

/// How many of the polish's runs that stop at their iteration limit are restarted with a
/// fresh simplex: the two that stopped at the lowest costs (a small fixed number, so that the
/// answer does not depend on the thread count).
pub const RESTARTED_RUNS: usize = 2;

/// Fresh simplices for each restarted run at most: a restart stops earlier where it converges
/// or lowers the run's cost by no more than 1e-12 of it.
pub const POLISH_RESTARTS: usize = 2;

/// One Nelder-Mead polish: where it ended, at what cost, what its last run reported
/// ("converged …", "stopped …", or why it did not run) and how often it was restarted.
#[derive(Clone)]
struct Run {
    end: Vec<f64>,
    cost: f64,
    status: String,
    restarts: usize,
}

impl Run {
    fn stopped(&self) -> bool {
        self.status.starts_with("stopped")
    }
}

/// The Nelder-Mead polish from every start, in parallel, each logging into its own log (see
/// [`one_run`]). At a kink of a minimax objective (the `peak-slip` of several contacts and
/// commands at once) the simplex shrinks onto a ridge and crawls, and a run stops at its
/// iteration limit still descending: the [`RESTARTED_RUNS`] that stopped at the lowest costs
/// are then restarted from where they ended with a fresh simplex, up to [`POLISH_RESTARTS`]
/// times each, while each restart lowers the run's cost by more than 1e-12 of it.
fn polish<'a>(
    starts: &[Vec<f64>],
    logs: &'a [Mutex<Vec<f64>>],
    bounds: &[(f64, f64)],
    iterations: u64,
    counted: impl Fn(&'a Mutex<Vec<f64>>) -> Cost<'a> + Sync,
) -> Vec<Run> {
    let mut runs: Vec<Run> =
        starts.par_iter().zip(logs).map(|(x0, log)| one_run(counted(log), x0, bounds, iterations)).collect();
    let mut stopped: Vec<usize> = (0..runs.len()).filter(|&i| runs[i].stopped()).collect();
    stopped.sort_by(|&a, &b| runs[a].cost.total_cmp(&runs[b].cost).then(a.cmp(&b)));
    stopped.truncate(RESTARTED_RUNS);
    let restarted: Vec<(usize, Run)> =
        stopped.par_iter().map(|&i| (i, restart(counted(&logs[i]), &runs[i], bounds, iterations))).collect();
    for (i, run) in restarted {
        runs[i] = run;
    }
    runs
}

/// `run` restarted from its end with a fresh simplex until it converges, stops improving (by
/// more than 1e-12 of its cost) or has been restarted [`POLISH_RESTARTS`] times.
fn restart(cost: Cost, run: &Run, bounds: &[(f64, f64)], iterations: u64) -> Run {
    let mut best = run.clone();
    while best.restarts < POLISH_RESTARTS && best.stopped() {
        let next = one_run(cost, &best.end, bounds, iterations);
        let progress =
            next.cost < best.cost && (!best.cost.is_finite() || best.cost - next.cost > 1e-12 * best.cost.abs());
        let better = next.cost <= best.cost && next.cost.is_finite();
        best = Run { restarts: best.restarts + 1, ..if better { next } else { best } };
        if !progress {
            break;
        }
    }
    best
}

/// What the polish reports: how many runs converged or stopped at the limit (by their last
/// run) or failed, and how many were restarted how often.
fn polish_status(runs: &[Run], iterations: u64) -> String {
    let converged = runs.iter().filter(|r| r.status.starts_with("converged")).count();
    let stopped = runs.iter().filter(|r| r.stopped()).count();
    let mut polish =
        format!("nelder-mead: {} runs, {converged} converged (spread of the simplex's costs below 1e-13)", runs.len());
    if stopped > 0 {
        polish.push_str(&format!(", {stopped} stopped at the limit of {iterations} iterations"));
    }
    let restarted: Vec<usize> = runs.iter().map(|r| r.restarts).filter(|&k| k > 0).collect();
    if !restarted.is_empty() {
        polish.push_str(&format!(
            ", counted after the restarts (the {} that stopped lowest restarted from their ends with a fresh \
             simplex, {} fresh simplices in all, at most {POLISH_RESTARTS} a run)",
            restarted.len(),
            restarted.iter().sum::<usize>()
        ));
    }
    let other = runs.len() - converged - stopped;
    if other > 0 {
        polish.push_str(&format!(", {other} failed"));
    }
    polish
}

/// One Nelder-Mead run from `x0` with a simplex of 10 % of each range, at most `iterations`:
/// where it ended (its best point, `x0` if it did not run) and what it reported.
fn one_run(cost: Cost, x0: &[f64], bounds: &[(f64, f64)], iterations: u64) -> Run {
    let mut simplex = vec![x0.to_vec()];
    for (k, (lo, hi)) in bounds.iter().enumerate() {
        let mut x = x0.to_vec();
        let step = 0.1 * (hi - lo);
        x[k] = if x[k] + step <= *hi { x[k] + step } else { x[k] - step };
        simplex.push(x);
    }
    let not_run = |status: String| Run { end: x0.to_vec(), cost: f64::INFINITY, status, restarts: 0 };
    let solver = match NelderMead::new(simplex).with_sd_tolerance(1e-13) {
        Ok(solver) => solver,
        Err(e) => return not_run(format!("not started: {e}")),
    };
    match Executor::new(cost, solver).configure(|st| st.max_iters(iterations)).run() {
        Ok(res) => {
            let state = res.state();
            let end = state.get_best_param().cloned().unwrap_or_else(|| x0.to_vec());
            let reason = state.get_termination_status().to_string();
            // Nelder-Mead converges where the spread of the simplex's costs is below tolerance.
            let converged = state.get_termination_reason() == Some(&TerminationReason::SolverConverged);
            let status = format!("{} ({reason})", if converged { "converged" } else { "stopped" });
            Run { end, cost: state.get_best_cost(), status, restarts: 0 }
        }
        Err(e) => not_run(format!("failed: {e}")),
    }
}

/// Two parameter vectors are near duplicates: every parameter within 1e-4 (radians) of the
/// other's.
fn near(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-4)
}

/// The evaluations in the order a result reports them (docs/models.md, "Design
/// optimisation"): by [`Evaluation::cost`], so the feasible ones first by their (robust)
/// objective and then the infeasible ones by their violation, ties by objective and then by
/// parameters; without near-duplicates (every parameter within 1e-4 of one before it, as in
/// `distinct_best`: snapping can bring two together).
pub fn ranked(mut list: Vec<Evaluation>) -> Vec<Evaluation> {
    list.sort_by(|a, b| {
        a.cost()
            .total_cmp(&b.cost())
            .then_with(|| a.objective.total_cmp(&b.objective))
            .then_with(|| a.params.partial_cmp(&b.params).unwrap_or(std::cmp::Ordering::Equal))
    });
    let mut out: Vec<Evaluation> = Vec::new();
    for e in list {
        if !out.iter().any(|o| near(&o.params, &e.params)) {
            out.push(e);
        }
    }
    out
}

/// The first [`CANDIDATES`] of `ends` sorted by the search's cost ([`Design::cost`], the full
/// evaluation's up to the solvers' tolerance: docs/models.md), then by their parameters
/// clamped into the box (for a fixed order), without near-duplicates (every parameter within
/// 1e-4 of a kept one), each with its cost. The costs are taken in parallel.
fn distinct_best<'a>(design: &Design, ends: &[&'a [f64]]) -> Vec<(&'a [f64], f64)> {
    let mut ranked: Vec<(f64, Vec<f64>, &[f64])> =
        ends.par_iter().map(|x| (design.cost(x), design.clamped(x), *x)).collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal)));
    let mut out: Vec<(Vec<f64>, &[f64], f64)> = Vec::new();
    for (cost, clamped, x) in ranked {
        if !out.iter().any(|o| near(&o.0, &clamped)) {
            out.push((clamped, x, cost));
        }
        if out.len() == CANDIDATES {
            break;
        }
    }
    out.into_iter().map(|(_, x, cost)| (x, cost)).collect()
}
