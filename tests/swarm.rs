//! The design search's particle swarm (src/design/swarm.rs) against argmin's, which it
//! follows step for step, and its early stop: a cost that is only a lower bound where it
//! cannot beat the particle's best moves the swarm as the exact cost does.

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::particleswarm::ParticleSwarm;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use spheredrive::design::swarm::particle_swarm;

/// Rastrigin's function: many local minima, so that any difference in a step shows.
fn rastrigin(x: &[f64]) -> f64 {
    x.iter().map(|&v| v * v - 10.0 * (std::f64::consts::TAU * v).cos() + 10.0).sum()
}

struct Rastrigin;

impl CostFunction for Rastrigin {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        Ok(rastrigin(x))
    }
}

/// Boxes of 1-4 parameters of different widths, one range degenerate (lo = hi).
fn boxes() -> Vec<Vec<(f64, f64)>> {
    vec![
        vec![(-5.12, 5.12)],
        vec![(-5.12, 5.12), (-1.0, 3.0)],
        vec![(-5.12, 5.12), (0.5, 0.5), (-2.0, 7.0)],
        vec![(-1.0, 1.0), (-5.12, 5.12), (-3.0, 0.0), (0.0, 10.0)],
    ]
}

#[test]
fn the_swarm_is_argmins_swarm_step_for_step() {
    for bounds in boxes() {
        for (seed, population, iterations) in [(1, 24, 60), (7, 5, 30), (42, 40, 15)] {
            let (lo, hi): (Vec<f64>, Vec<f64>) = bounds.iter().copied().unzip();
            let swarm = ParticleSwarm::new((lo, hi), population).with_rng_generator(ChaCha8Rng::seed_from_u64(seed));
            let res = Executor::new(Rastrigin, swarm).configure(|s| s.max_iters(iterations)).run().unwrap();
            let theirs = res.state().best_individual.clone().unwrap();
            let ours =
                particle_swarm(&bounds, population, iterations, ChaCha8Rng::seed_from_u64(seed), |x, _, _: &mut ()| {
                    rastrigin(x)
                })
                .unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&ours.position), bits(&theirs.position), "{bounds:?}, seed {seed}");
            assert_eq!(ours.cost.to_bits(), theirs.cost.to_bits(), "{bounds:?}, seed {seed}");
        }
    }
}

#[test]
fn a_cost_that_stops_at_the_particles_best_changes_nothing() {
    for bounds in boxes() {
        let exact =
            particle_swarm(&bounds, 20, 40, ChaCha8Rng::seed_from_u64(3), |x, _, _: &mut ()| rastrigin(x)).unwrap();
        // Where the cost reaches the particle's best, anything between the best and the cost.
        let lazy = particle_swarm(&bounds, 20, 40, ChaCha8Rng::seed_from_u64(3), |x, best, calls: &mut u32| {
            *calls += 1;
            let f = rastrigin(x);
            if f >= best { best + (f - best) * f64::from(*calls % 3) / 2.0 } else { f }
        })
        .unwrap();
        assert_eq!(exact, lazy, "{bounds:?}");
        // The early stop is what the check would catch: a cost below the best breaks it.
        let wrong = particle_swarm(&bounds, 20, 40, ChaCha8Rng::seed_from_u64(3), |x, best, _: &mut ()| {
            let f = rastrigin(x);
            if f >= best && best.is_finite() { best - 1e-3 } else { f }
        })
        .unwrap();
        assert_ne!(exact, wrong, "{bounds:?}");
    }
}
