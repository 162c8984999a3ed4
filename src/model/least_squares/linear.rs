//! The linear response of a layout to a wanted motion (docs/models.md, "Every heading at
//! once"): under least squares and a linear drive policy v = H ω_d, everything is linear in ω_d:
//!
//! - roller speeds v_i = h_iᵀ ω_d,
//! - sphere rotation ω = M ω_d with M = K H (3×3),
//! - slip Π_i ζ_i = S_i ω_d with S_i = Π_i (−r [q̂_i]× M − e_i h_iᵀ) (3×3),
//!
//! so a whole command set costs a few 3×3 products per command.

use nalgebra::{Matrix3, Vector3};

use super::{Contact, Kinematics};
use crate::model::DrivePolicy;

/// The 3×3 maps from ω_d to roller speeds, ω and slips of one layout under one policy.
#[derive(Debug, Clone)]
pub struct LinearResponse {
    radius: f64,
    /// h_i: v_i = h_iᵀ ω_d.
    speeds: Vec<Vector3<f64>>,
    /// M: ω = M ω_d.
    omega: Matrix3<f64>,
    /// S_i for every contact (zero for supports).
    slips: Vec<Matrix3<f64>>,
    /// Indices of the contacts that can slip (not supports), for the metrics.
    slipping: Vec<usize>,
    /// P: the wanted rotation actually aimed at, P ω_d (the identity unless the spin is free).
    target: Matrix3<f64>,
    free_spin: bool,
    /// (M − I) P for the `exact` policy: a non-zero product means ω_d cannot be produced.
    miss: Option<Matrix3<f64>>,
}

/// A command whose miss ‖(M − I) P ω_d‖ exceeds this fraction of ‖P ω_d‖ is infeasible.
pub const FEASIBILITY_TOL: f64 = 1e-9;

impl LinearResponse {
    /// Builds h_i, M and S_i from the layout matrix and the drive policy; with `free_spin`,
    /// the spin of every command becomes the one that minimises Σ c_i ‖S_i ω_d‖² (among the
    /// feasible ones under `exact`), a linear function of the travel velocity.
    pub fn new(kin: &Kinematics, drive: DrivePolicy, free_spin: bool) -> Self {
        let mut response = LinearResponse {
            radius: kin.radius(),
            speeds: Vec::new(),
            omega: Matrix3::zeros(),
            slips: Vec::new(),
            slipping: Vec::new(),
            target: Matrix3::identity(),
            free_spin,
            miss: None,
        };
        response.rebuild(kin, drive, free_spin);
        response
    }

    /// Makes this [`LinearResponse::new`]`(kin, drive, free_spin)` in place, reusing its
    /// storage: no heap allocation once it has held as many contacts.
    pub fn rebuild(&mut self, kin: &Kinematics, drive: DrivePolicy, free_spin: bool) {
        let r = kin.radius();
        kin.speed_rows_into(drive, &mut self.speeds);
        let omega = kin.columns().iter().zip(&self.speeds).fold(Matrix3::zeros(), |m, (k, h)| m + k * h.transpose());
        let slip = |(c, h): (&Contact, &Vector3<f64>)| {
            let (q, e) = (c.frame.normal, c.frame.surface);
            c.frictional_map(&(-q.cross_matrix() * omega * r - e * h.transpose()))
        };
        self.slips.clear();
        self.slips.extend(kin.contacts().iter().zip(&self.speeds).map(slip));
        self.slipping.clear();
        self.slipping.extend(kin.contacts().iter().enumerate().filter(|(_, c)| c.is_driven()).map(|(i, _)| i));
        let miss = (drive == DrivePolicy::Exact).then(|| omega - Matrix3::identity());
        self.radius = r;
        self.free_spin = free_spin;
        let slip_z = || {
            let col = |s: &Matrix3<f64>, k: usize| s * Vector3::ith(k, 1.0);
            let sum = |j: usize| -> f64 {
                self.slips.iter().zip(kin.contacts()).map(|(s, c)| c.weight * col(s, 2).dot(&col(s, j))).sum()
            };
            [sum(0), sum(1), sum(2)]
        };
        let folded = fold_spin(omega, miss, free_spin, slip_z, || {
            spin_scale(r, kin.contacts().iter().filter(|c| c.is_driven()).map(|c| c.weight))
        });
        (self.omega, self.target, self.miss) = folded;
        if free_spin {
            let target = self.target;
            self.speeds.iter_mut().for_each(|h| *h = target.transpose() * *h);
            self.slips.iter_mut().for_each(|s| *s *= target);
        }
    }

    /// The rotation aimed at for a wanted ω_d: ω_d itself, or with the chosen spin.
    #[inline]
    pub fn target(&self, omega_d: &Vector3<f64>) -> Vector3<f64> {
        if self.free_spin { self.target * omega_d } else { *omega_d }
    }

    /// For `exact`: how far the produced ω misses the target, ‖(M − I) P ω_d‖ (rad/s),
    /// when that is more than [`FEASIBILITY_TOL`] of it; `None` when feasible or `tangent`.
    #[inline]
    pub fn miss(&self, omega_d: &Vector3<f64>) -> Option<Vector3<f64>> {
        miss_of(self.miss.as_ref()?, omega_d, &self.target(omega_d))
    }

    /// Writes v = H ω_d into `speeds` and Π_i ζ_i = S_i ω_d into `slips`; returns ω = M ω_d.
    #[inline]
    pub fn apply(&self, omega_d: &Vector3<f64>, speeds: &mut [f64], slips: &mut [Vector3<f64>]) -> Vector3<f64> {
        for (v, h) in speeds.iter_mut().zip(&self.speeds) {
            *v = h.dot(omega_d);
        }
        for (z, s) in slips.iter_mut().zip(&self.slips) {
            *z = s * omega_d;
        }
        self.omega * omega_d
    }

    /// The rows h_i of v = H ω_d (P folded in under `spin: free`), one per contact.
    #[inline]
    pub fn speed_rows(&self) -> &[Vector3<f64>] {
        &self.speeds
    }

    /// Sphere radius r (m).
    #[inline]
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// M P: ω = M P ω_d.
    #[inline]
    pub fn omega_map(&self) -> &Matrix3<f64> {
        &self.omega
    }

    /// S_i P of contact i: Π_i ζ_i = S_i P ω_d (zero for supports).
    #[inline]
    pub fn slip_map(&self, i: usize) -> &Matrix3<f64> {
        &self.slips[i]
    }

    /// Indices of the contacts that can slip (not supports), whose slips the metrics count.
    #[inline]
    pub fn slipping(&self) -> &[usize] {
        &self.slipping
    }

    /// (M − I) P under `exact` (the miss of ω_d is (M − I) P ω_d); `None` under `tangent`.
    pub fn miss_map(&self) -> Option<&Matrix3<f64>> {
        self.miss.as_ref()
    }

    /// True under `exact`, where a wanted motion may be infeasible ([`LinearResponse::miss`]).
    pub fn checks_feasibility(&self) -> bool {
        self.miss.is_some()
    }
}

/// P for `spin: free`: ω_z = γ · (ω_x, ω_y) from the travel part of ω_d. Under `exact` with
/// spin it cannot choose (the miss depends on ω_z), γ makes the miss least; otherwise γ
/// minimises Σ c_i ‖S_i ω_d‖² over ω_z, from `slip_z` = (Σ c_i ⟨S_i z, S_i x⟩,
/// Σ c_i ⟨S_i z, S_i y⟩, Σ c_i ‖S_i z‖²). Where the slips do not depend on the spin beyond
/// rounding, Σ c_i ‖S_i z‖² ≤ [`SPIN_NOISE`] · `scale` (`scale` = Σ c_i r² over the driven
/// contacts: ‖S_i z‖ ~ r), γ = 0: any spin slips alike, and a ratio of rounding errors
/// would pick one at random.
pub(super) fn spin_choice(miss: Option<&Matrix3<f64>>, slip_z: impl FnOnce() -> [f64; 3], scale: f64) -> Matrix3<f64> {
    let z = Vector3::z();
    let gamma = |num: [f64; 2], den: f64| -> [f64; 2] {
        if den > SPIN_NOISE * scale { [-num[0] / den, -num[1] / den] } else { [0.0, 0.0] }
    };
    let g = match miss.filter(|f| (*f * z).norm() > FEASIBILITY_TOL) {
        Some(f) => {
            let fz = f * z;
            gamma([0, 1].map(|j| fz.dot(&(f * Vector3::ith(j, 1.0)))), fz.norm_squared())
        }
        None => {
            let [x, y, zz] = slip_z();
            gamma([x, y], zz)
        }
    };
    Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, g[0], g[1], 0.0)
}

/// (M P, P, (M − I) P): M and the miss `miss` with the spin choice P of [`spin_choice`]
/// folded in under `free_spin` (`slip_z` and `scale` as there, each evaluated only then),
/// P = I otherwise.
#[inline]
pub(super) fn fold_spin(
    omega: Matrix3<f64>,
    miss: Option<Matrix3<f64>>,
    free_spin: bool,
    slip_z: impl FnOnce() -> [f64; 3],
    scale: impl FnOnce() -> f64,
) -> (Matrix3<f64>, Matrix3<f64>, Option<Matrix3<f64>>) {
    if !free_spin {
        return (omega, Matrix3::identity(), miss);
    }
    let target = spin_choice(miss.as_ref(), slip_z, scale());
    (omega * target, target, miss.map(|m| m * target))
}

/// Σ c_i ‖S_i z‖² below this fraction of Σ c_i r² is rounding (‖S_i z‖ ≤ 1e-10 r).
pub(super) const SPIN_NOISE: f64 = 1e-20;

/// Σ c_i r² over the `weights` c_i of the driven contacts on a sphere of radius `r`: the scale
/// of Σ c_i ‖S_i z‖².
pub(super) fn spin_scale(r: f64, weights: impl Iterator<Item = f64>) -> f64 {
    weights.map(|w| w * r * r).sum()
}

/// (M − I) P ω_d when its norm is more than [`FEASIBILITY_TOL`] of ‖P ω_d‖ = ‖`target`‖.
#[inline]
pub(super) fn miss_of(miss: &Matrix3<f64>, omega_d: &Vector3<f64>, target: &Vector3<f64>) -> Option<Vector3<f64>> {
    let miss = miss * omega_d;
    (miss.norm() > FEASIBILITY_TOL * target.norm().max(f64::MIN_POSITIVE)).then_some(miss)
}
