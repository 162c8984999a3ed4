//! The design search's particle swarm (docs/models.md, "Design optimisation"): standard PSO
//! 2011 (Zambrano-Bigiarini et al., CEC 2013, §II.A) exactly as argmin 0.11's
//! `ParticleSwarm` runs it, with one change: each particle's new position is scored against
//! its own best so far, so that a cost that cannot beat it may stop early
//! ([`Design::cost_below`](super::Design::cost_below)).
//!
//! A particle at x with velocity v, best position p and the swarm's best g moves to
//!
//!   v ← w v + c₁ r₁ ⊙ (p − x) + c₂ r₂ ⊙ (g − x),   x ← clamp(x + v, lo, hi),
//!
//! w = 1/(2 ln 2), c₁ = c₂ = ½ + ln 2, r₁, r₂ uniform in [0, 1) per component (drawn as
//! uniform between 0 and the difference). A particle's best changes only where its new cost
//! is below its best (strictly), and the swarm's best only with a particle's best, so a
//! cost known only to be at least the particle's best moves every particle the same way as
//! the exact cost: the same draws in the same order from the seeded generator, the same
//! particles, the same answer. tests/swarm.rs checks this against argmin's swarm.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Inertia weight w = 1/(2 ln 2), computed as argmin computes it.
fn inertia() -> f64 {
    1.0 / (2.0 * 2f64.ln())
}

/// Cognitive and social weights c₁ = c₂ = ½ + ln 2.
fn pull() -> f64 {
    0.5 + 2f64.ln()
}

/// One particle: where it is, how it moves, the best it has seen, and what its cost
/// remembers between its positions.
struct Particle<M> {
    position: Vec<f64>,
    velocity: Vec<f64>,
    best_position: Vec<f64>,
    best_cost: f64,
    memo: M,
}

/// The swarm's best position and its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct SwarmBest {
    /// The position (the parameters).
    pub position: Vec<f64>,
    /// Its cost.
    pub cost: f64,
}

/// A uniform draw in the range, taken in either order (a point of a degenerate one), as
/// argmin draws positions, velocities and the pulls (between 0 and a difference).
fn within(rng: &mut ChaCha8Rng, (lo, hi): (f64, f64)) -> f64 {
    if lo == hi {
        lo
    } else if lo < hi {
        rng.random_range(lo..hi)
    } else {
        rng.random_range(hi..lo)
    }
}

/// The swarm of `population` particles over the box `bounds`, run for `iterations`
/// generations from `rng`. `cost(x, best, memo)` scores x for a particle whose best so far is
/// `best` (∞ for the first generation) and whose own memo (from `M::default()`, kept from
/// its last cost) is `memo`: it must return the exact cost where that is below `best`, and
/// may return any value between `best` and the exact cost otherwise. The particles of a
/// generation are scored in parallel; the order of the results is fixed. `None` without
/// particles or parameters, or where the best cost is not a number (every cost NaN; argmin's
/// executor then records no best either).
pub fn particle_swarm<M: Default + Send>(
    bounds: &[(f64, f64)],
    population: usize,
    iterations: u64,
    mut rng: ChaCha8Rng,
    cost: impl Fn(&[f64], f64, &mut M) -> f64 + Sync,
) -> Option<SwarmBest> {
    if population == 0 || bounds.is_empty() {
        return None;
    }
    let mut particles = start(bounds, population, &mut rng, &cost);
    let mut best = SwarmBest { position: particles[0].position.clone(), cost: particles[0].best_cost };
    for _ in 0..iterations {
        for p in particles.iter_mut() {
            step(p, &best.position, bounds, &mut rng);
        }
        let costs: Vec<f64> = particles.par_iter_mut().map(|p| cost(&p.position, p.best_cost, &mut p.memo)).collect();
        for (p, c) in particles.iter_mut().zip(costs) {
            if c < p.best_cost {
                p.best_position.clone_from(&p.position);
                p.best_cost = c;
                if c < best.cost {
                    best = SwarmBest { position: p.position.clone(), cost: c };
                }
            }
        }
    }
    (!best.cost.is_nan()).then_some(best)
}

/// The first generation: positions uniform in the box, then velocities uniform in
/// ±(hi − lo), scored, best first (a stable sort, as argmin sorts them).
fn start<M: Default + Send>(
    bounds: &[(f64, f64)],
    population: usize,
    rng: &mut ChaCha8Rng,
    cost: &(impl Fn(&[f64], f64, &mut M) -> f64 + Sync),
) -> Vec<Particle<M>> {
    let positions: Vec<Vec<f64>> = (0..population).map(|_| bounds.iter().map(|&b| within(rng, b)).collect()).collect();
    let velocities: Vec<Vec<f64>> = (0..population)
        .map(|_| bounds.iter().map(|(lo, hi)| hi - lo).map(|d| within(rng, (-d, d))).collect())
        .collect();
    let scored: Vec<(f64, M)> = positions
        .par_iter()
        .map(|x| {
            let mut memo = M::default();
            (cost(x, f64::INFINITY, &mut memo), memo)
        })
        .collect();
    let mut particles: Vec<Particle<M>> = positions
        .into_iter()
        .zip(velocities)
        .zip(scored)
        .map(|((x, v), (c, memo))| Particle { best_position: x.clone(), position: x, velocity: v, best_cost: c, memo })
        .collect();
    particles.sort_by(|a, b| a.best_cost.partial_cmp(&b.best_cost).unwrap_or(std::cmp::Ordering::Equal));
    particles
}

/// One particle's move towards its own best and the swarm's best `global` (module docs).
fn step<M>(p: &mut Particle<M>, global: &[f64], bounds: &[(f64, f64)], rng: &mut ChaCha8Rng) {
    let (w, c) = (inertia(), pull());
    let own: Vec<f64> = p.best_position.iter().zip(&p.position).map(|(b, x)| within(rng, (0.0, b - x)) * c).collect();
    let social: Vec<f64> = global.iter().zip(&p.position).map(|(g, x)| within(rng, (0.0, g - x)) * c).collect();
    for (k, x) in p.position.iter_mut().enumerate() {
        let v = p.velocity[k] * w + own[k] + social[k];
        p.velocity[k] = v;
        let (lo, hi) = bounds[k];
        let moved = *x + v;
        let above = if moved > lo { moved } else { lo };
        *x = if above < hi { above } else { hi };
    }
}
