//! The search (DESIGN §5): argmin's particle swarm over the parameter box, polished by
//! Nelder-Mead runs from the swarm's best and from seeded random starts, in parallel (rayon).
//! Every random choice comes from the seed, and results are gathered in a fixed order, so the
//! same design and seed give the same answer.

use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;

use super::{Design, Evaluation, Method};

/// How many distinct candidates a result keeps.
pub const CANDIDATES: usize = 5;

/// The result of a design search.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignResult {
    /// The best design found (feasible if any was).
    pub best: Evaluation,
    /// The best few distinct designs, best first.
    pub candidates: Vec<Evaluation>,
    /// Objective evaluations made.
    pub evaluations: usize,
    /// What the solvers reported.
    pub status: String,
}

/// The objective as argmin sees it, counting evaluations and reporting progress.
struct Cost<'a> {
    design: &'a Design,
    evaluations: &'a AtomicUsize,
    progress: &'a (dyn Fn(usize) + Sync),
}

impl CostFunction for Cost<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, params: &Vec<f64>) -> Result<f64, Error> {
        let n = self.evaluations.fetch_add(1, Ordering::Relaxed) + 1;
        if n.is_multiple_of(256) {
            (self.progress)(n);
        }
        Ok(self.design.evaluate(params).cost())
    }
}

/// Runs the design's search; `progress` is called now and then with the evaluation count.
pub fn optimize(design: &Design, progress: &(dyn Fn(usize) + Sync)) -> DesignResult {
    let evaluations = AtomicUsize::new(0);
    let cost = || Cost { design, evaluations: &evaluations, progress };
    let bounds = design.bounds();
    let s = design.solver;
    let mut rng = StdRng::seed_from_u64(s.seed);
    let mut starts: Vec<Vec<f64>> = Vec::new();
    let mut status = Vec::new();
    if bounds.is_empty() {
        let best = design.evaluate(&[]);
        return DesignResult {
            candidates: vec![best.clone()],
            best,
            evaluations: 1,
            status: "no free parameter".into(),
        };
    }
    match s.method {
        Method::ParticleSwarm => {
            let (lo, hi): (Vec<f64>, Vec<f64>) = bounds.iter().copied().unzip();
            let swarm =
                ParticleSwarm::new((lo, hi), s.population.max(2)).with_rng_generator(StdRng::seed_from_u64(s.seed));
            match Executor::new(cost(), swarm).configure(|st| st.max_iters(s.iterations)).run() {
                Ok(res) => {
                    if let Some(best) = &res.state().best_individual {
                        starts.push(best.position.clone());
                    }
                    status.push(format!("particle swarm: {}", res.state().get_termination_status()));
                }
                Err(e) => status.push(format!("particle swarm failed: {e}")),
            }
        }
        Method::NelderMead => starts.push(bounds.iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect()),
    }
    starts.extend((0..s.restarts).map(|_| bounds.iter().map(|(lo, hi)| rng.random_range(*lo..=*hi)).collect()));
    let runs: Vec<(Vec<f64>, String)> =
        starts.par_iter().map(|x0| nelder_mead(cost(), x0, &bounds, s.iterations)).collect();
    let converged = runs.iter().filter(|(_, st)| st.contains("converged")).count();
    status.push(format!("nelder-mead: {} runs, {converged} converged", runs.len()));
    let mut found: Vec<Evaluation> = runs.iter().map(|(x, _)| design.evaluate(x)).collect();
    found.extend(starts.iter().map(|x| design.evaluate(x)));
    let candidates = distinct_best(found);
    DesignResult {
        best: candidates[0].clone(),
        candidates,
        evaluations: evaluations.load(Ordering::Relaxed),
        status: status.join("; "),
    }
}

/// One Nelder-Mead run from `x0` with a simplex of 10 % of each range.
fn nelder_mead(cost: Cost, x0: &[f64], bounds: &[(f64, f64)], iterations: u64) -> (Vec<f64>, String) {
    let mut simplex = vec![x0.to_vec()];
    for (k, (lo, hi)) in bounds.iter().enumerate() {
        let mut x = x0.to_vec();
        let step = 0.1 * (hi - lo);
        x[k] = if x[k] + step <= *hi { x[k] + step } else { x[k] - step };
        simplex.push(x);
    }
    let solver = match NelderMead::new(simplex).with_sd_tolerance(1e-13) {
        Ok(solver) => solver,
        Err(e) => return (x0.to_vec(), format!("not started: {e}")),
    };
    match Executor::new(cost, solver).configure(|st| st.max_iters(iterations.max(50) * 4)).run() {
        Ok(res) => {
            let best = res.state().get_best_param().cloned().unwrap_or_else(|| x0.to_vec());
            let reason = res.state().get_termination_status().to_string();
            let converged = if reason.contains("olerance") { "converged" } else { "stopped" };
            (best, format!("{converged} ({reason})"))
        }
        Err(e) => (x0.to_vec(), format!("failed: {e}")),
    }
}

/// Sorted by cost (then parameters, for a fixed order), without near-duplicates.
fn distinct_best(mut found: Vec<Evaluation>) -> Vec<Evaluation> {
    found.sort_by(|a, b| {
        a.cost().total_cmp(&b.cost()).then_with(|| a.params.partial_cmp(&b.params).unwrap_or(std::cmp::Ordering::Equal))
    });
    let mut out: Vec<Evaluation> = Vec::new();
    for e in found {
        let near = |o: &Evaluation| o.params.iter().zip(&e.params).all(|(a, b)| (a - b).abs() < 1e-4);
        if !out.iter().any(near) {
            out.push(e);
        }
        if out.len() == CANDIDATES {
            break;
        }
    }
    out
}
