//! The linear response of a layout to a wanted motion (DESIGN §5): under least squares and
//! a linear drive policy v = H ω_d, everything is linear in ω_d:
//!
//! - roller speeds v_i = h_iᵀ ω_d,
//! - sphere rotation ω = M ω_d with M = K H (3×3),
//! - slip Π_i ζ_i = S_i ω_d with S_i = Π_i (−r [q̂_i]× M − e_i h_iᵀ) (3×3),
//!
//! so a whole command set costs a few 3×3 products per command.

use nalgebra::{Matrix3, Vector3};

use crate::contact::ContactKind;
use crate::drive::{DrivePolicy, MotionBatch, Motions};
use crate::kinematics::Kinematics;
use crate::metrics::{SlipStats, SlipSums, Summary, TravelSums};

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
        let speeds = drive.speed_rows(kin);
        let omega = kin.columns().iter().zip(&speeds).fold(Matrix3::zeros(), |m, (k, h)| m + k * h.transpose());
        let r = kin.radius();
        let slips: Vec<Matrix3<f64>> = kin
            .contacts()
            .iter()
            .zip(&speeds)
            .map(|(c, h)| {
                let q = c.frame.normal;
                let e = c.frame.surface;
                let full = -q.cross_matrix() * omega * r - e * h.transpose();
                match c.kind {
                    ContactKind::Roller => full,
                    ContactKind::Omni => e * (e.transpose() * full),
                    ContactKind::Support => Matrix3::zeros(),
                }
            })
            .collect();
        let slipping = kin.contacts().iter().enumerate().filter(|(_, c)| c.kind != ContactKind::Support);
        let slipping = slipping.map(|(i, _)| i).collect();
        let miss = (drive == DrivePolicy::Exact).then(|| omega - Matrix3::identity());
        let target = if free_spin { spin_choice(kin, &slips, miss.as_ref()) } else { Matrix3::identity() };
        LinearResponse {
            radius: r,
            speeds: speeds.iter().map(|h| target.transpose() * h).collect(),
            omega: omega * target,
            slips: slips.iter().map(|s| s * target).collect(),
            slipping,
            target,
            free_spin,
            miss: miss.map(|m| m * target),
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
        let miss = self.miss.as_ref()? * omega_d;
        let scale = self.target(omega_d).norm();
        (miss.norm() > FEASIBILITY_TOL * scale.max(f64::MIN_POSITIVE)).then_some(miss)
    }

    /// Number of wanted motions the layout cannot produce under `exact`.
    pub fn infeasible(&self, motions: &Motions) -> usize {
        if self.miss.is_none() {
            return 0;
        }
        motions.iter().filter(|m| self.miss(&m.omega(self.radius)).is_some()).count()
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

    /// Metric sums over wanted motions without storing anything (the optimiser's path).
    /// Works column-wise on the batch, one contact at a time, in lanes of [`LANES`].
    pub fn stats(&self, motions: &Motions) -> SlipStats {
        let batch = motions.batch();
        let (mut slip, mut ratio) = (SlipSums::default(), SlipSums::default());
        for &i in &self.slipping {
            // Fold 1/r into S_i: S_i ω_d = S_i diag(1/r, 1/r, 1) (a, b, spin).
            let s = self.slips[i] * Matrix3::from_diagonal(&Vector3::new(1.0 / self.radius, 1.0 / self.radius, 1.0));
            let (sl, ra) = slip_sums(&s, batch);
            slip.merge(&sl);
            ratio.merge(&ra);
        }
        if let Some((peak_sq, ratio_peak_sq)) = self.exact_peak(motions) {
            slip.peak_sq = peak_sq;
            ratio.peak_sq = ratio_peak_sq;
        }
        let infeasible = self.infeasible(motions);
        SlipStats { slip, ratio, travel: self.travel_sums(motions), infeasible }
    }

    fn travel_sums(&self, motions: &Motions) -> TravelSums {
        let m = self.omega * Matrix3::from_diagonal(&Vector3::new(1.0 / self.radius, 1.0 / self.radius, 1.0));
        travel_sums(&m, self.radius, motions.batch())
    }

    /// Under `headings: all` at one speed and no spin (or free spin): the exact peak of
    /// ‖Π_i ζ_i‖² and of the squared slip ratio over every heading (DESIGN §5). With
    /// ω_d = (|V|/r) R u, u = (cos φ, sin φ), R u = (−u_y, u_x, 0):
    /// max_φ ‖S_i ω_d‖² = (|V|/r)² λ_max(Rᵀ S_iᵀ S_i R), a 2×2 eigenvalue per contact.
    pub fn exact_peak(&self, motions: &Motions) -> Option<(f64, f64)> {
        let first = motions.first()?;
        let same_speed = motions.iter().all(|m| m.speed == first.speed);
        let spinless = motions.free_spin || motions.iter().all(|m| m.spin == 0.0);
        if !(motions.all_headings && same_speed && spinless && first.speed > 0.0) {
            return None;
        }
        let rot = nalgebra::Matrix3x2::new(0.0, -1.0, 1.0, 0.0, 0.0, 0.0);
        let largest = self
            .slipping
            .iter()
            .map(|&i| {
                let m = self.slips[i] * rot;
                (m.transpose() * m).symmetric_eigenvalues().max()
            })
            .fold(0.0f64, f64::max);
        let ratio_sq = largest / (self.radius * self.radius);
        Some((ratio_sq * first.speed * first.speed, ratio_sq))
    }

    /// The summary of a layout over wanted motions.
    pub fn summary(&self, kin: &Kinematics, motions: &Motions) -> Summary {
        Summary::new(kin, &self.stats(motions))
    }
}

/// P for `spin: free`: ω_z = γ · (ω_x, ω_y) from the travel part of ω_d. Under `exact` with
/// spin it cannot choose (the miss depends on ω_z), γ makes the miss least; otherwise γ
/// minimises Σ c_i ‖S_i ω_d‖² over ω_z.
fn spin_choice(kin: &Kinematics, slips: &[Matrix3<f64>], miss: Option<&Matrix3<f64>>) -> Matrix3<f64> {
    let z = Vector3::z();
    let gamma = |num: &dyn Fn(usize) -> f64, den: f64| -> [f64; 2] {
        if den > 0.0 { [-num(0) / den, -num(1) / den] } else { [0.0, 0.0] }
    };
    let g = match miss.filter(|f| (*f * z).norm() > FEASIBILITY_TOL) {
        Some(f) => {
            let fz = f * z;
            gamma(&|j| fz.dot(&(f * Vector3::ith(j, 1.0))), fz.norm_squared())
        }
        None => {
            let weighted = |j: usize| -> f64 {
                let col = |s: &Matrix3<f64>, k: usize| s * Vector3::ith(k, 1.0);
                slips.iter().zip(kin.contacts()).map(|(s, c)| c.weight * col(s, 2).dot(&col(s, j))).sum()
            };
            let den: f64 = slips.iter().zip(kin.contacts()).map(|(s, c)| c.weight * (s * z).norm_squared()).sum();
            gamma(&weighted, den)
        }
    };
    Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, g[0], g[1], 0.0)
}

/// Independent accumulators per lane, so that the reductions vectorise. Each lane sums
/// its own samples in order, so the result does not depend on the instruction set used.
pub const LANES: usize = 4;

/// Columns of a batch cut into blocks of [`LANES`] and a remainder (shorter than a block).
type Cut<'a> = (&'a [[f64; LANES]], &'a [f64]);

fn cut(v: &[f64]) -> Cut<'_> {
    v.as_chunks::<LANES>()
}

/// A remainder padded to a full block with `fill`.
fn padded(rest: &[f64], fill: f64) -> [f64; LANES] {
    std::array::from_fn(|l| rest.get(l).copied().unwrap_or(fill))
}

/// Picks the widest vector unit the processor has at run time (same results on every path).
macro_rules! dispatch {
    ($generic:ident, $avx2:ident, $($arg:expr),*) => {{
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor supports AVX2, checked just above.
                return unsafe { $avx2($($arg),*) };
            }
        }
        $generic($($arg),*)
    }};
}

/// Slip and slip-ratio sums of one contact with (1/r-scaled) slip map `s` over a batch.
fn slip_sums(s: &Matrix3<f64>, batch: &MotionBatch) -> (SlipSums, SlipSums) {
    dispatch!(slip_sums_generic, slip_sums_avx2, s, batch)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn slip_sums_avx2(s: &Matrix3<f64>, batch: &MotionBatch) -> (SlipSums, SlipSums) {
    slip_sums_generic(s, batch)
}

/// Lane-wise running sums of one contact's slip and slip ratio: Σ s, Σ s², max s², and
/// the same for s / |V_d|.
#[derive(Clone, Copy, Default)]
struct SlipLanes {
    sum: [f64; LANES],
    sum_sq: [f64; LANES],
    peak: [f64; LANES],
    ratio_sum: [f64; LANES],
    ratio_sum_sq: [f64; LANES],
    ratio_peak: [f64; LANES],
}

/// One block of samples: q = ‖S (a, b, c)‖² per lane, then the sums. Straight-line lane
/// loops, which the compiler turns into vector instructions.
#[inline(always)]
fn slip_block(
    acc: &mut SlipLanes,
    m: &[f64; 9],
    a: &[f64; LANES],
    b: &[f64; LANES],
    c: &[f64; LANES],
    inv: &[f64; LANES],
) {
    let mut q = [0.0; LANES];
    for l in 0..LANES {
        let x = m[0] * a[l] + m[3] * b[l] + m[6] * c[l];
        let y = m[1] * a[l] + m[4] * b[l] + m[7] * c[l];
        let z = m[2] * a[l] + m[5] * b[l] + m[8] * c[l];
        q[l] = x * x + y * y + z * z;
    }
    let mut root = [0.0; LANES];
    for l in 0..LANES {
        root[l] = q[l].sqrt();
    }
    for l in 0..LANES {
        let rq = q[l] * inv[l] * inv[l];
        acc.sum[l] += root[l];
        acc.sum_sq[l] += q[l];
        acc.peak[l] = if q[l] > acc.peak[l] { q[l] } else { acc.peak[l] };
        acc.ratio_sum[l] += root[l] * inv[l];
        acc.ratio_sum_sq[l] += rq;
        acc.ratio_peak[l] = if rq > acc.ratio_peak[l] { rq } else { acc.ratio_peak[l] };
    }
}

#[inline(always)]
fn slip_sums_generic(s: &Matrix3<f64>, batch: &MotionBatch) -> (SlipSums, SlipSums) {
    let m: [f64; 9] = std::array::from_fn(|k| s[k]);
    let mut acc = SlipLanes::default();
    let (a, b, c, inv) = (cut(&batch.a), cut(&batch.b), cut(&batch.spin), cut(&batch.inverse_speed));
    for (((a, b), c), inv) in a.0.iter().zip(b.0).zip(c.0).zip(inv.0) {
        slip_block(&mut acc, &m, a, b, c, inv);
    }
    // Zeros add nothing to the sums or the peaks.
    let pad = |rest| padded(rest, 0.0);
    slip_block(&mut acc, &m, &pad(a.1), &pad(b.1), &pad(c.1), &pad(inv.1));
    let moving = batch.inverse_speed.iter().filter(|&&x| x > 0.0).count();
    let total = |x: [f64; LANES]| x.iter().sum::<f64>();
    let top = |x: [f64; LANES]| x.iter().copied().fold(0.0, f64::max);
    let slip =
        SlipSums { samples: batch.a.len(), sum: total(acc.sum), sum_sq: total(acc.sum_sq), peak_sq: top(acc.peak) };
    let ratio = SlipSums {
        samples: moving,
        sum: total(acc.ratio_sum),
        sum_sq: total(acc.ratio_sum_sq),
        peak_sq: top(acc.ratio_peak),
    };
    (slip, ratio)
}

/// Travel extremes with (1/r-scaled) rotation map `m` over a batch, V = r (ω_y, −ω_x).
fn travel_sums(m: &Matrix3<f64>, r: f64, batch: &MotionBatch) -> TravelSums {
    dispatch!(travel_sums_generic, travel_sums_avx2, m, r, batch)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn travel_sums_avx2(m: &Matrix3<f64>, r: f64, batch: &MotionBatch) -> TravelSums {
    travel_sums_generic(m, r, batch)
}

/// Lane-wise extremes: speed, transmission, heading cosine.
#[derive(Clone, Copy)]
struct TravelLanes {
    speed_min: [f64; LANES],
    speed_max: [f64; LANES],
    t_min: [f64; LANES],
    t_max: [f64; LANES],
    cos_min: [f64; LANES],
}

/// One block of commands: V = r (ω_y, −ω_x) with ω = M (a, b, c), then the extremes.
#[inline(always)]
fn travel_block(acc: &mut TravelLanes, m: &[f64; 6], r: f64, cols: [&[f64; LANES]; 6]) {
    let [a, b, c, inv, dx, dy] = cols;
    let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut vx = [0.0; LANES];
    let mut vy = [0.0; LANES];
    for l in 0..LANES {
        vx[l] = r * (m[3] * a[l] + m[4] * b[l] + m[5] * c[l]);
        vy[l] = -r * (m[0] * a[l] + m[1] * b[l] + m[2] * c[l]);
    }
    let mut speed = [0.0; LANES];
    for l in 0..LANES {
        speed[l] = (vx[l] * vx[l] + vy[l] * vy[l]).sqrt();
    }
    let mut cos = [0.0; LANES];
    for l in 0..LANES {
        let c = (vx[l] * dx[l] + vy[l] * dy[l]) / speed[l];
        cos[l] = if speed[l] > 0.0 { c } else { -1.0 };
    }
    for l in 0..LANES {
        let moving = inv[l] > 0.0;
        let tr = speed[l] * inv[l];
        let lo = if moving { tr } else { inf };
        let hi = if moving { tr } else { ninf };
        let c_lo = if moving { cos[l] } else { inf };
        acc.speed_min[l] = if speed[l] < acc.speed_min[l] { speed[l] } else { acc.speed_min[l] };
        acc.speed_max[l] = if speed[l] > acc.speed_max[l] { speed[l] } else { acc.speed_max[l] };
        acc.t_min[l] = if lo < acc.t_min[l] { lo } else { acc.t_min[l] };
        acc.t_max[l] = if hi > acc.t_max[l] { hi } else { acc.t_max[l] };
        acc.cos_min[l] = if c_lo < acc.cos_min[l] { c_lo } else { acc.cos_min[l] };
    }
}

#[inline(always)]
fn travel_sums_generic(m: &Matrix3<f64>, r: f64, batch: &MotionBatch) -> TravelSums {
    let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut acc = TravelLanes {
        speed_min: [inf; LANES],
        speed_max: [ninf; LANES],
        t_min: [inf; LANES],
        t_max: [ninf; LANES],
        cos_min: [inf; LANES],
    };
    let mm = [m[(0, 0)], m[(0, 1)], m[(0, 2)], m[(1, 0)], m[(1, 1)], m[(1, 2)]];
    let columns = [&batch.a, &batch.b, &batch.spin, &batch.inverse_speed, &batch.dir_x, &batch.dir_y];
    let cuts = columns.map(|v| cut(v));
    let [a, b, c, inv, dx, dy] = cuts;
    for (((((a, b), c), inv), dx), dy) in a.0.iter().zip(b.0).zip(c.0).zip(inv.0).zip(dx.0).zip(dy.0) {
        travel_block(&mut acc, &mm, r, [a, b, c, inv, dx, dy]);
    }
    if let Some(last) = cuts[0].1.len().checked_sub(1) {
        // Repeats of the last command change no minimum or maximum.
        let tail = cuts.map(|c| padded(c.1, c.1[last]));
        travel_block(&mut acc, &mm, r, [&tail[0], &tail[1], &tail[2], &tail[3], &tail[4], &tail[5]]);
    }
    let low = |x: [f64; LANES]| x.iter().copied().fold(inf, f64::min);
    let high = |x: [f64; LANES]| x.iter().copied().fold(ninf, f64::max);
    TravelSums {
        commands: batch.a.len(),
        min_speed: low(acc.speed_min),
        max_speed: high(acc.speed_max),
        motions: batch.inverse_speed.iter().filter(|&&x| x > 0.0).count(),
        min_transmission: low(acc.t_min),
        max_transmission: high(acc.t_max),
        min_heading_cos: low(acc.cos_min),
    }
}
