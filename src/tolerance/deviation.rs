//! Points of the tolerance box and the layouts they give (docs/models.md, "Tolerances and
//! robust design"). A point x has one value per free axis, x_k ∈ [−b_k, b_k]. Applied to a
//! layout: θ1 + δ1, θ2 + δ2, ψ + δψ, c_i (1 + δc) per contact, r (1 + δr) for the sphere.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::bounds::{Axis, Distribution, Quantity};
use crate::geometry::Layout;

/// The deviation of one contact: angles in radians, the weight relative.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RollerDeviation {
    /// δθ1 (radians).
    pub azimuth: f64,
    /// δθ2 (radians).
    pub elevation: f64,
    /// δψ (radians).
    pub tilt: f64,
    /// δc: the weight becomes c (1 + δc).
    pub weight: f64,
}

impl RollerDeviation {
    fn add(&mut self, quantity: Quantity, value: f64) {
        match quantity {
            Quantity::Azimuth => self.azimuth += value,
            Quantity::Elevation => self.elevation += value,
            Quantity::Tilt => self.tilt += value,
            Quantity::Weight => self.weight += value,
            Quantity::Radius => {}
        }
    }
}

/// The per-contact deviations of `count` contacts and the relative radius deviation at point
/// `x` along `axes` (an axis of every contact at once adds to each).
pub fn deviations(axes: &[Axis], x: &[f64], count: usize) -> (Vec<RollerDeviation>, f64) {
    let mut rollers = vec![RollerDeviation::default(); count];
    let mut radius = 0.0;
    for (axis, &v) in axes.iter().zip(x) {
        match (axis.quantity, axis.roller) {
            (Quantity::Radius, _) => radius += v,
            (q, Some(i)) => {
                if let Some(d) = rollers.get_mut(i) {
                    d.add(q, v);
                }
            }
            (q, None) => rollers.iter_mut().for_each(|d| d.add(q, v)),
        }
    }
    (rollers, radius)
}

/// The layout at point `x` of the box spanned by `axes`: θ + δ for the angles, c (1 + δc)
/// for the weights, r (1 + δr) for the radius. The zero point gives `layout` exactly.
pub fn deviate(layout: &Layout, axes: &[Axis], x: &[f64]) -> Layout {
    let (rollers, radius) = deviations(axes, x, layout.len());
    let mut out = layout.clone();
    for (r, d) in out.rollers.iter_mut().zip(&rollers) {
        r.azimuth += d.azimuth;
        r.elevation += d.elevation;
        r.tilt += d.tilt;
        r.weight *= 1.0 + d.weight;
    }
    out.radius *= 1.0 + radius;
    out
}

/// One deviation within ±b: uniform, or normal with σ = b/3 redrawn until within ±b.
fn draw(rng: &mut ChaCha8Rng, bound: f64, distribution: Distribution) -> f64 {
    match distribution {
        Distribution::Uniform => bound * (2.0 * rng.random::<f64>() - 1.0),
        Distribution::Normal => loop {
            // Box-Muller: z = √(−2 ln u1) cos(2π u2), u1 ∈ (0, 1].
            let u1 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random();
            let z = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            if z.abs() <= 3.0 {
                break bound * z / 3.0;
            }
        },
    }
}

/// `n` points of the box drawn from `seed`, sample by sample and axis by axis in order, so
/// that the same seed gives the same points whatever evaluates them afterwards.
pub fn samples(axes: &[Axis], distribution: Distribution, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| axes.iter().map(|a| draw(&mut rng, a.bound, distribution)).collect()).collect()
}

/// Every vertex of the box (each x_k = ±b_k), 2^d of them for d axes, or `None` when there
/// are more than `limit`. Vertex j takes −b_k where bit k of j is 0.
pub fn vertices(axes: &[Axis], limit: usize) -> Option<Vec<Vec<f64>>> {
    let d = axes.len();
    if d >= usize::BITS as usize - 1 || (1usize << d) > limit {
        return None;
    }
    let vertex =
        |j: usize| axes.iter().enumerate().map(|(k, a)| if j >> k & 1 == 1 { a.bound } else { -a.bound }).collect();
    Some((0..1usize << d).map(vertex).collect())
}

/// A point moved into the box: x_k clamped to [−b_k, b_k].
pub fn clamp(axes: &[Axis], x: &[f64]) -> Vec<f64> {
    axes.iter().zip(x).map(|(a, v)| v.clamp(-a.bound, a.bound)).collect()
}
