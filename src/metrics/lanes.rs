//! The column-wise path of the metrics (docs/models.md, "Every heading at once"): under a
//! linear response every slip is S_i ω_d, so a batch of wanted motions is summed one contact
//! at a time over columns of (−V_y, V_x, spin), in blocks of [`LANES`] (AVX2 when the
//! processor has it, chosen at run time; the same numbers either way, since each lane sums in
//! a fixed order). Nothing is stored per command.

use nalgebra::{Matrix3, Vector3};

use super::{SlipStats, SlipSums, TravelSums};
use crate::commands::{MotionBatch, Motions};
use crate::model::LinearResponse;
use crate::model::least_squares::speed_ratio;

/// Metric sums of a linear response over wanted motions without storing anything (the
/// optimiser's path where the commands do not stand for the whole circle).
pub fn linear_stats(response: &LinearResponse, motions: &Motions) -> SlipStats {
    let batch = motions.batch();
    let r = response.radius();
    // Fold 1/r into the maps: S_i ω_d = S_i diag(1/r, 1/r, 1) (a, b, spin).
    let scale = Matrix3::from_diagonal(&Vector3::new(1.0 / r, 1.0 / r, 1.0));
    let (mut slip, mut ratio) = (SlipSums::default(), SlipSums::default());
    for &i in response.slipping() {
        let (sl, ra) = slip_sums(&(response.slip_map(i) * scale), batch);
        slip.merge(&sl);
        ratio.merge(&ra);
    }
    let travel = travel_sums(&(response.omega_map() * scale), r, batch);
    let speed_ratio = speed_ratio::of_rows(response.speed_rows(), r, motions);
    SlipStats { slip, ratio, travel, infeasible: infeasible(response, motions), fallbacks: 0, speed_ratio }
}

/// Number of wanted motions the layout cannot produce under `exact`.
pub fn infeasible(response: &LinearResponse, motions: &Motions) -> usize {
    if !response.checks_feasibility() {
        return 0;
    }
    motions.iter().filter(|m| response.miss(&m.omega(response.radius())).is_some()).count()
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

/// Lane-wise extremes: speed, transmission, heading cosine and sine.
#[derive(Clone, Copy)]
struct TravelLanes {
    speed_min: [f64; LANES],
    speed_max: [f64; LANES],
    t_min: [f64; LANES],
    t_max: [f64; LANES],
    cos_min: [f64; LANES],
    sin_max: [f64; LANES],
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
    let mut sin = [0.0; LANES];
    for l in 0..LANES {
        let c = (vx[l] * dx[l] + vy[l] * dy[l]) / speed[l];
        let s = (vx[l] * dy[l] - vy[l] * dx[l]).abs() / speed[l];
        cos[l] = if speed[l] > 0.0 { c } else { -1.0 };
        sin[l] = if speed[l] > 0.0 { s } else { 0.0 };
    }
    for l in 0..LANES {
        let moving = inv[l] > 0.0;
        let tr = speed[l] * inv[l];
        let lo = if moving { tr } else { inf };
        let hi = if moving { tr } else { ninf };
        let c_lo = if moving { cos[l] } else { inf };
        let s_hi = if moving { sin[l] } else { 0.0 };
        acc.speed_min[l] = if speed[l] < acc.speed_min[l] { speed[l] } else { acc.speed_min[l] };
        acc.speed_max[l] = if speed[l] > acc.speed_max[l] { speed[l] } else { acc.speed_max[l] };
        acc.t_min[l] = if lo < acc.t_min[l] { lo } else { acc.t_min[l] };
        acc.t_max[l] = if hi > acc.t_max[l] { hi } else { acc.t_max[l] };
        acc.cos_min[l] = if c_lo < acc.cos_min[l] { c_lo } else { acc.cos_min[l] };
        acc.sin_max[l] = if s_hi > acc.sin_max[l] { s_hi } else { acc.sin_max[l] };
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
        sin_max: [0.0; LANES],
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
        max_heading_sin: high(acc.sin_max),
    }
}
