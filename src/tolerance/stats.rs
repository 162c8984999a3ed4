//! Statistics over samples (docs/models.md, "Tolerances and robust design"): the spread of
//! a quantity (mean, percentiles, extremes) and the statistics a robust design minimises.

use serde::Serialize;

use crate::metrics::Summary;
use crate::names::keywords;

/// The p-quantile of sorted values by the nearest rank: the value at rank ⌈p n⌉ (1-based),
/// so p95 of 100 values is the 95th smallest. `None` for no values.
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let rank = (p * n as f64).ceil().clamp(1.0, n as f64) as usize;
    Some(sorted[rank - 1])
}

/// The spread of one quantity over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Arithmetic mean, taken as min + Σ(x − min)/n (exact when every value is the same).
    pub mean: f64,
    /// Median (nearest rank).
    pub p50: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// 99th percentile (nearest rank).
    pub p99: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Spread {
    /// The spread of the finite values, `None` when there is none.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Spread> {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let q = |p| quantile(&v, p);
        let min = *v.first()?;
        Some(Spread {
            mean: min + v.iter().map(|x| x - min).sum::<f64>() / v.len() as f64,
            p50: q(0.5)?,
            p95: q(0.95)?,
            p99: q(0.99)?,
            min,
            max: *v.last()?,
        })
    }
}

/// The metrics of one sample that its spread is taken over (NaN where a summary has none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics([f64; 7]);

impl From<&Summary> for Metrics {
    fn from(s: &Summary) -> Self {
        let nan = |x: Option<f64>| x.unwrap_or(f64::NAN);
        Metrics([
            s.peak_slip,
            s.mean_slip,
            s.rms_slip,
            nan(s.peak_slip_ratio),
            nan(s.mean_slip_ratio),
            nan(s.rms_slip_ratio),
            s.min_speed,
        ])
    }
}

impl Metrics {
    /// The peak slip (m/s).
    pub fn peak_slip(&self) -> f64 {
        self.0[0]
    }
}

/// The spread of the summary metrics over the samples (JSON `distribution`); a metric that no
/// sample has (the ratios, for explicit roller speeds) is `None`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummarySpread {
    /// `peak_slip` (m/s).
    pub peak_slip: Option<Spread>,
    /// `mean_slip` (m/s).
    pub mean_slip: Option<Spread>,
    /// `rms_slip` (m/s).
    pub rms_slip: Option<Spread>,
    /// `peak_slip_ratio`.
    pub peak_slip_ratio: Option<Spread>,
    /// `mean_slip_ratio`.
    pub mean_slip_ratio: Option<Spread>,
    /// `rms_slip_ratio`.
    pub rms_slip_ratio: Option<Spread>,
    /// `min_speed` (m/s).
    pub min_speed: Option<Spread>,
}

impl SummarySpread {
    /// The spread of each metric over the samples.
    pub fn of(samples: &[Metrics]) -> Self {
        let of = |k: usize| Spread::of(samples.iter().map(|m| m.0[k]));
        SummarySpread {
            peak_slip: of(0),
            mean_slip: of(1),
            rms_slip: of(2),
            peak_slip_ratio: of(3),
            mean_slip_ratio: of(4),
            rms_slip_ratio: of(5),
            min_speed: of(6),
        }
    }
}

keywords! {
    /// What a robust design minimises over the deviation samples (`design.robust.statistic`).
    pub enum Statistic {
        /// The largest per-sample objective (samples, the nominal layout, and the box's
        /// vertices when there are at most 64).
        WorstCase => "worst-case",
        /// The 95th percentile (nearest rank) of the per-sample objectives.
        P95 => "p95",
        /// The mean of the per-sample objectives.
        Mean => "mean",
    }
}

impl Statistic {
    /// The statistic of the values (+∞ when a value is not a number, or there is none); the
    /// mean is taken as min + Σ(x − min)/n, exact when every value is the same.
    pub fn of(self, values: &[f64]) -> f64 {
        if values.is_empty() || values.iter().any(|v| v.is_nan()) {
            return f64::INFINITY;
        }
        match self {
            Statistic::WorstCase => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Statistic::Mean => {
                let min = values.iter().copied().fold(f64::INFINITY, f64::min);
                min + values.iter().map(|x| x - min).sum::<f64>() / values.len() as f64
            }
            Statistic::P95 => {
                let mut v = values.to_vec();
                v.sort_by(f64::total_cmp);
                quantile(&v, 0.95).unwrap_or(f64::INFINITY)
            }
        }
    }
}
