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
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::snap::snap;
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
    /// What the solvers reported, phase by phase (rendered to words by `report`).
    pub status: Vec<Phase>,
    /// Convergence: (evaluations so far, best cost so far) at each improvement and at the last
    /// evaluation counted (so that it covers every evaluation of [`DesignResult::evaluations`]
    /// made by the swarm and the polish), with the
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

/// One phase of a search, as its status reports it.
#[derive(Debug, Clone, PartialEq)]
pub enum Phase {
    /// The design has no free parameter: its one layout was evaluated.
    NoFreeParameter,
    /// The particle swarm ran all its generations.
    Swarm,
    /// The Nelder-Mead polish (`polish`).
    Polish(PolishStatus),
    /// [`snap`]: `moved` of `of` candidates moved to round values.
    Snap { moved: usize, of: usize },
}

/// How the Nelder-Mead runs of a search ended, each counted by its last run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PolishStatus {
    /// Runs made.
    pub runs: usize,
    /// Runs whose simplex's costs spread less than 1e-13.
    pub converged: usize,
    /// Runs stopped at the iteration limit.
    pub stopped: usize,
    /// Runs that did not start or failed.
    pub failed: usize,
    /// The iteration limit of one run.
    pub iterations: u64,
    /// Runs restarted with a fresh simplex ([`RESTARTED_RUNS`]).
    pub restarted: usize,
    /// Fresh simplices in all.
    pub fresh: usize,
}

/// How one Nelder-Mead run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RunEnd {
    /// The spread of the simplex's costs fell below 1e-13.
    Converged,
    /// At its iteration limit.
    Stopped,
    /// Not started (argmin refused the simplex) or failed.
    Failed,
}

impl DesignResult {
    /// Takes `e` as the best when it costs less than the best ([`Evaluation::cost`]), the
    /// candidates ranked anew ([`ranked`]); true if it did.
    pub fn offer(&mut self, e: Evaluation) -> bool {
        if e.cost() >= self.best.cost() {
            return false;
        }
        let mut all = vec![e];
        all.append(&mut self.candidates);
        self.candidates = ranked(all);
        self.candidates.truncate(CANDIDATES);
        self.best = self.candidates[0].clone();
        true
    }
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

/// Closes a history at `count` evaluations: its last best, carried to the last evaluation.
fn close(history: &mut Vec<(usize, f64)>, count: usize) {
    if let Some(&(n, best)) = history.last()
        && n < count
    {
        history.push((count, best));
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
    // Two streams of the one seed: the random starts' ([`STARTS_STREAM`]) and the swarm's
    // ([`SWARM_STREAM`]), so that the starts do not repeat the swarm's first particles.
    let mut rng = seeded(s.seed, STARTS_STREAM);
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
            status: vec![Phase::NoFreeParameter],
        });
    }
    match s.method {
        Method::ParticleSwarm => {
            let log = Mutex::new(Vec::new());
            let cost = Cost { design, evaluations: &evaluations, progress, log: &log };
            let rng = seeded(s.seed, SWARM_STREAM);
            let best =
                particle_swarm(&bounds, s.population, s.iterations, rng, |x, best, memo| cost.below(x, best, memo));
            record(&mut history, &mut count, &log.into_inner().unwrap_or_default(), s.population);
            starts.extend(best.map(|b| b.position));
            // The swarm runs all its generations.
            status.push(Phase::Swarm);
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
    close(&mut history, count);
    status.push(Phase::Polish(polish_status(&runs, s.polish_iterations())));
    let (snapped, moved) = found(design, &runs, &starts);
    status.push(Phase::Snap { moved, of: snapped.len() });
    let candidates = ranked(snapped);
    let best = candidates.first().cloned().unwrap_or_else(|| design.evaluate(&centre(&bounds)));
    Ok(DesignResult {
        probe: probe_of(design, &best),
        best,
        candidates,
        evaluations: evaluations.load(Ordering::Relaxed),
        status,
        history,
    })
}

/// The runs' ends and their starts ranked by the search's cost; the distinct best are
/// evaluated over every command (under dry friction a whole circle) and snapped: in parallel,
/// gathered in order. With how many snapping moved.
fn found(design: &Design, runs: &[Run], starts: &[Vec<f64>]) -> (Vec<Evaluation>, usize) {
    let ends = runs.iter().map(|run| run.end.as_slice()).chain(starts.iter().map(Vec::as_slice)).collect::<Vec<_>>();
    let best = distinct_best(design, &ends);
    let reported: Vec<Evaluation> = best.par_iter().map(|(x, cost)| design.reported(x, Some(*cost))).collect();
    let snapped: Vec<Evaluation> = reported.par_iter().map(|e| snap(design, e)).collect();
    let moved = reported.iter().zip(&snapped).filter(|(a, b)| a.params != b.params).count();
    (snapped, moved)
}

/// `result` of a search of `design` also polished from `starts` (one Nelder-Mead run each,
/// restarted as in [`optimize`]): the candidates of both ranked together ([`ranked`]), the
/// evaluations counted on and the history extended; `progress` as in [`optimize`]. A trade-off
/// sweep starts each point from its neighbours' optima this way.
pub fn refine(
    design: &Design,
    result: &DesignResult,
    starts: &[Vec<f64>],
    progress: &(dyn Fn(usize) + Sync),
) -> DesignResult {
    let bounds = design.bounds();
    if bounds.is_empty() || starts.is_empty() {
        return result.clone();
    }
    let evaluations = AtomicUsize::new(result.evaluations);
    let logs: Vec<Mutex<Vec<f64>>> = starts.iter().map(|_| Mutex::new(Vec::new())).collect();
    let counted = |log| Cost { design, evaluations: &evaluations, progress, log };
    let runs = polish(starts, &logs, &bounds, design.solver.polish_iterations(), counted);
    let (mut history, mut count) = (result.history.clone(), result.evaluations);
    // The closing point of the earlier history, if any, moves to this one's end.
    if history.len() > 1 && history[history.len() - 2].1 == history[history.len() - 1].1 {
        history.pop();
    }
    for log in logs {
        record(&mut history, &mut count, &log.into_inner().unwrap_or_default(), 1);
    }
    close(&mut history, count);
    let mut all = result.candidates.clone();
    all.extend(found(design, &runs, starts).0);
    let mut candidates = ranked(all);
    candidates.truncate(CANDIDATES);
    let best = candidates.first().cloned().unwrap_or_else(|| result.best.clone());
    DesignResult {
        probe: probe_of(design, &best),
        best,
        candidates,
        evaluations: evaluations.load(Ordering::Relaxed),
        status: result.status.clone(),
        history,
    }
}

/// The ChaCha8 stream of the random starts (a fixed generator: the same seed gives the same
/// draws whatever the `rand` release).
const STARTS_STREAM: u64 = 0;
/// The ChaCha8 stream of the particle swarm.
const SWARM_STREAM: u64 = 1;

/// ChaCha8 seeded from `seed`, on `stream`.
fn seeded(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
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

/// One Nelder-Mead polish: where it ended, at what cost, how its last run ended and how
/// often it was restarted.
#[derive(Clone)]
struct Run {
    end: Vec<f64>,
    cost: f64,
    status: RunEnd,
    restarts: usize,
}

impl Run {
    fn stopped(&self) -> bool {
        self.status == RunEnd::Stopped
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
fn polish_status(runs: &[Run], iterations: u64) -> PolishStatus {
    let converged = runs.iter().filter(|r| r.status == RunEnd::Converged).count();
    let stopped = runs.iter().filter(|r| r.stopped()).count();
    let restarted: Vec<usize> = runs.iter().map(|r| r.restarts).filter(|&k| k > 0).collect();
    PolishStatus {
        runs: runs.len(),
        converged,
        stopped,
        failed: runs.len() - converged - stopped,
        iterations,
        restarted: restarted.len(),
        fresh: restarted.iter().sum(),
    }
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
    let not_run = Run { end: x0.to_vec(), cost: f64::INFINITY, status: RunEnd::Failed, restarts: 0 };
    let solver = match NelderMead::new(simplex).with_sd_tolerance(1e-13) {
        Ok(solver) => solver,
        Err(_) => return not_run,
    };
    match Executor::new(cost, solver).configure(|st| st.max_iters(iterations)).run() {
        Ok(res) => {
            let state = res.state();
            let end = state.get_best_param().cloned().unwrap_or_else(|| x0.to_vec());
            // Nelder-Mead converges where the spread of the simplex's costs is below tolerance.
            let converged = state.get_termination_reason() == Some(&TerminationReason::SolverConverged);
            let status = if converged { RunEnd::Converged } else { RunEnd::Stopped };
            Run { end, cost: state.get_best_cost(), status, restarts: 0 }
        }
        Err(_) => not_run,
    }
}

/// How far apart (radians, in some parameter) two candidates must be to count as distinct:
/// 0.5°. Two ends of one optimum's flat valley lie closer (the dribbler's best and its
/// runner-up were 0.04° apart in tilt, 0.014216 against 0.014217).
pub const DISTINCT: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// Two parameter vectors are near duplicates: every parameter within [`DISTINCT`] of the
/// other's.
fn near(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < DISTINCT)
}

/// The evaluations in the order a result reports them (docs/models.md, "Design
/// optimisation"): by [`Evaluation::cost`], so the feasible ones first by their (robust)
/// objective and then the infeasible ones by their violation, ties by objective and then by
/// parameters; without near-duplicates (every parameter within [`DISTINCT`] of one before it, as in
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
/// [`DISTINCT`] of a kept one), each with its cost. The costs are taken in parallel.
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
