//! Metrics over a command set (DESIGN §4): peak, mean and RMS slip, slip ratio, achieved
//! speed and transmission, heading error, and the structural numbers of K.

use nalgebra::Vector3;
use serde::Serialize;

use crate::contact::ContactKind;
use crate::drive::WantedMotion;
use crate::kinematics::Kinematics;
use crate::noslip::no_slip_dimension;

/// Running sums over (command, contact) pairs; contacts that cannot slip (supports) are skipped.
#[derive(Debug, Clone, Default)]
pub struct SlipStats {
    samples: usize,
    sum: f64,
    sum_sq: f64,
    peak_sq: f64,
    ratio_samples: usize,
    ratio_sum: f64,
    ratio_sum_sq: f64,
    ratio_peak_sq: f64,
    commands: usize,
    min_speed: f64,
    max_speed: f64,
    motions: usize,
    min_transmission: f64,
    max_transmission: f64,
    /// Smallest cos(angle between achieved and wanted V) over moving commands.
    min_heading_cos: f64,
}

impl SlipStats {
    /// Adds one command: its wanted motion (if any), achieved ω and the per-contact slips.
    #[inline]
    pub fn add(
        &mut self,
        kin: &Kinematics,
        wanted: Option<&WantedMotion>,
        omega: &Vector3<f64>,
        slips: &[Vector3<f64>],
    ) {
        let r = kin.radius();
        let velocity = nalgebra::Vector2::new(omega.y, -omega.x) * r;
        let speed = velocity.norm();
        if self.commands == 0 {
            self.min_speed = speed;
            self.max_speed = speed;
        }
        self.commands += 1;
        self.min_speed = self.min_speed.min(speed);
        self.max_speed = self.max_speed.max(speed);
        let wanted_speed = wanted.map_or(0.0, |w| w.speed());
        let inv = if wanted_speed > 0.0 {
            1.0 / wanted_speed
        } else {
            0.0
        };
        for (slip, c) in slips.iter().zip(kin.contacts()) {
            if c.kind == ContactKind::Support {
                continue;
            }
            let sq = slip.norm_squared();
            let s = sq.sqrt();
            self.samples += 1;
            self.sum += s;
            self.sum_sq += sq;
            self.peak_sq = self.peak_sq.max(sq);
            if inv > 0.0 {
                self.ratio_samples += 1;
                self.ratio_sum += s * inv;
                self.ratio_sum_sq += sq * inv * inv;
                self.ratio_peak_sq = self.ratio_peak_sq.max(sq * inv * inv);
            }
        }
        if let Some(w) = wanted.filter(|_| inv > 0.0) {
            let t = speed * inv;
            if self.motions == 0 {
                (
                    self.min_transmission,
                    self.max_transmission,
                    self.min_heading_cos,
                ) = (t, t, 1.0);
            }
            self.motions += 1;
            self.min_transmission = self.min_transmission.min(t);
            self.max_transmission = self.max_transmission.max(t);
            let cos = if speed > 0.0 {
                velocity.dot(&w.velocity) / (speed * wanted_speed)
            } else {
                -1.0
            };
            self.min_heading_cos = self.min_heading_cos.min(cos);
        }
    }
}

/// Summary of one layout over one command set (JSON `summary`, DESIGN §6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// max over commands and contacts of ‖Π_i ζ_i‖ (m/s).
    pub peak_slip: f64,
    /// Mean of ‖Π_i ζ_i‖ over commands and slipping-capable contacts (m/s).
    pub mean_slip: f64,
    /// RMS of ‖Π_i ζ_i‖ (m/s).
    pub rms_slip: f64,
    /// Peak of slip / commanded speed; absent for explicit roller speeds.
    pub peak_slip_ratio: Option<f64>,
    /// Mean slip ratio.
    pub mean_slip_ratio: Option<f64>,
    /// RMS slip ratio.
    pub rms_slip_ratio: Option<f64>,
    /// Smallest achieved travel speed ‖V‖ (m/s).
    pub min_speed: f64,
    /// Largest achieved travel speed ‖V‖ (m/s).
    pub max_speed: f64,
    /// Smallest achieved / commanded speed.
    pub min_transmission: Option<f64>,
    /// Largest achieved / commanded speed.
    pub max_transmission: Option<f64>,
    /// Largest angle between achieved and wanted travel direction (degrees).
    pub max_heading_error: Option<f64>,
    /// Rank of K.
    pub rank: usize,
    /// σ_max / σ_min of K over its non-zero singular values.
    pub condition: Option<f64>,
    /// Dimension of the no-slip input space.
    pub no_slip_dimension: usize,
}

impl Summary {
    /// Closes the running sums and adds the structural numbers of K.
    pub fn new(kin: &Kinematics, stats: &SlipStats) -> Self {
        let mean = |sum: f64, n: usize| if n > 0 { sum / n as f64 } else { 0.0 };
        let ratio = |x: f64| (stats.ratio_samples > 0).then_some(x);
        let motion = |x: f64| (stats.motions > 0).then_some(x);
        Summary {
            peak_slip: stats.peak_sq.sqrt(),
            mean_slip: mean(stats.sum, stats.samples),
            rms_slip: mean(stats.sum_sq, stats.samples).sqrt(),
            peak_slip_ratio: ratio(stats.ratio_peak_sq.sqrt()),
            mean_slip_ratio: ratio(mean(stats.ratio_sum, stats.ratio_samples)),
            rms_slip_ratio: ratio(mean(stats.ratio_sum_sq, stats.ratio_samples).sqrt()),
            min_speed: stats.min_speed,
            max_speed: stats.max_speed,
            min_transmission: motion(stats.min_transmission),
            max_transmission: motion(stats.max_transmission),
            max_heading_error: motion(stats.min_heading_cos.clamp(-1.0, 1.0).acos().to_degrees()),
            rank: kin.rank(),
            condition: kin.condition(),
            no_slip_dimension: no_slip_dimension(kin),
        }
    }
}

/// Where one contact's slip speed is smallest and largest over a heading sweep (paper §3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SlipExtrema {
    /// Smallest ‖ζ_i‖ (m/s).
    pub min_slip: f64,
    /// Every wanted heading (degrees) where it is reached.
    pub min_at: Vec<f64>,
    /// Largest ‖ζ_i‖ (m/s).
    pub max_slip: f64,
    /// Every wanted heading (degrees) where it is reached.
    pub max_at: Vec<f64>,
}

impl SlipExtrema {
    /// Extrema of `slip(k)` over samples k with headings `headings[k]`. Samples within
    /// `tol` of an extremum count as reaching it (symmetric layouts reach it several times).
    pub fn find(headings: &[f64], slip: impl Fn(usize) -> f64, tol: f64) -> Self {
        let values: Vec<f64> = (0..headings.len()).map(slip).collect();
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let at = |target: f64| -> Vec<f64> {
            headings
                .iter()
                .zip(&values)
                .filter(|(_, v)| (**v - target).abs() <= tol)
                .map(|(h, _)| *h)
                .collect()
        };
        SlipExtrema {
            min_slip: min,
            min_at: at(min),
            max_slip: max,
            max_at: at(max),
        }
    }
}
