//! Metrics over a command set (docs/models.md, "Metrics"): peak, mean and RMS slip, slip
//! ratio, achieved speed and transmission, heading error, and the structural numbers of K.
//! [`SlipStats`] accumulates them command by command; `lanes` sums a linear response
//! column-wise; [`continuous`] takes them over every heading at once. Each computes the
//! statistics of responses handed to it and solves nothing: which responses a layout gives,
//! and which of these statistics a command set calls for, the evaluator decides
//! (`evaluator`, docs/models.md, "The evaluator"). [`Metrics`] is what they give,
//! [`Structure`] the numbers of K alone, and [`Summary`] both.

pub mod continuous;
pub(crate) mod lanes;

use nalgebra::{Vector2, Vector3};
use serde::Serialize;

use crate::commands::{Motions, WantedMotion};
use crate::geometry::travel_velocity;
use crate::model::least_squares::speed_ratio;
use crate::model::{self, CircleResponse, Kinematics};
use crate::noslip::no_slip_dimension;

/// Sums of slip samples ‖Π_i ζ_i‖ (or slip ratios): count, Σ s, Σ s², max s².
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SlipSums {
    /// Number of samples.
    pub samples: usize,
    /// Σ s.
    pub sum: f64,
    /// Σ s².
    pub sum_sq: f64,
    /// max s².
    pub peak_sq: f64,
}

impl SlipSums {
    /// Adds one sample given as s² and s.
    #[inline]
    pub fn add(&mut self, sq: f64, s: f64) {
        self.samples += 1;
        self.sum += s;
        self.sum_sq += sq;
        self.peak_sq = self.peak_sq.max(sq);
    }

    /// Adds another set of sums.
    pub fn merge(&mut self, other: &SlipSums) {
        self.samples += other.samples;
        self.sum += other.sum;
        self.sum_sq += other.sum_sq;
        self.peak_sq = self.peak_sq.max(other.peak_sq);
    }

    fn mean(&self) -> f64 {
        if self.samples > 0 { self.sum / self.samples as f64 } else { 0.0 }
    }

    fn rms(&self) -> f64 {
        if self.samples > 0 { (self.sum_sq / self.samples as f64).sqrt() } else { 0.0 }
    }
}

/// Extremes of achieved travel over commands, and against the wanted motion where there is one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TravelSums {
    /// Commands seen.
    pub commands: usize,
    /// Smallest and largest ‖V‖.
    pub min_speed: f64,
    pub max_speed: f64,
    /// Commands with a wanted travel speed > 0.
    pub motions: usize,
    /// Smallest and largest ‖V‖ / |V_d|.
    pub min_transmission: f64,
    pub max_transmission: f64,
    /// Smallest cos(angle between V and V_d).
    pub min_heading_cos: f64,
    /// Largest |sin(angle between V and V_d)|: the angle from it is accurate near 0, where
    /// acos of a cosine near 1 is not (see [`TravelSums::max_heading_error`]).
    pub max_heading_sin: f64,
}

impl Default for TravelSums {
    fn default() -> Self {
        let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
        TravelSums {
            commands: 0,
            min_speed: inf,
            max_speed: ninf,
            motions: 0,
            min_transmission: inf,
            max_transmission: ninf,
            min_heading_cos: inf,
            max_heading_sin: 0.0,
        }
    }
}

impl TravelSums {
    /// Adds one command's achieved V against its wanted motion (if any).
    #[inline]
    pub fn add(&mut self, velocity: Vector2<f64>, wanted: Option<&WantedMotion>) {
        let speed = velocity.norm();
        self.commands += 1;
        self.min_speed = self.min_speed.min(speed);
        self.max_speed = self.max_speed.max(speed);
        let Some(w) = wanted.filter(|w| w.speed > 0.0) else {
            return;
        };
        let t = speed / w.speed;
        self.motions += 1;
        self.min_transmission = self.min_transmission.min(t);
        self.max_transmission = self.max_transmission.max(t);
        let cos = if speed > 0.0 { velocity.dot(&w.direction) / speed } else { -1.0 };
        let sin =
            if speed > 0.0 { (velocity.x * w.direction.y - velocity.y * w.direction.x).abs() / speed } else { 0.0 };
        self.min_heading_cos = self.min_heading_cos.min(cos);
        self.max_heading_sin = self.max_heading_sin.max(sin);
    }

    /// The largest angle between V and V_d (radians): from the largest sine while every angle
    /// is below 45° (accurate to round-off near 0, where acos of a cosine near 1 loses half
    /// the digits: 1e-8 rad for an exact 0), from the smallest cosine otherwise.
    pub fn max_heading_error(&self) -> f64 {
        let cos = self.min_heading_cos.clamp(-1.0, 1.0);
        if cos > std::f64::consts::FRAC_1_SQRT_2 { self.max_heading_sin.clamp(0.0, 1.0).asin() } else { cos.acos() }
    }

    /// Adds another set of extremes.
    pub fn merge(&mut self, o: &TravelSums) {
        self.commands += o.commands;
        self.motions += o.motions;
        self.min_speed = self.min_speed.min(o.min_speed);
        self.max_speed = self.max_speed.max(o.max_speed);
        self.min_transmission = self.min_transmission.min(o.min_transmission);
        self.max_transmission = self.max_transmission.max(o.max_transmission);
        self.min_heading_cos = self.min_heading_cos.min(o.min_heading_cos);
        self.max_heading_sin = self.max_heading_sin.max(o.max_heading_sin);
    }
}

/// Everything the summary needs from the commands: slip, slip ratio and travel sums.
/// Contacts that cannot slip (supports) are not sampled.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SlipStats {
    /// ‖Π_i ζ_i‖ over (command, contact).
    pub slip: SlipSums,
    /// ‖Π_i ζ_i‖ / |V_d| over (command with travel, contact).
    pub ratio: SlipSums,
    /// Achieved travel.
    pub travel: TravelSums,
    /// Commands the layout cannot produce under `exact` drive.
    pub infeasible: usize,
    /// Forward solves answered by the law's fallback (dry friction: the cone program where
    /// the active-set answer was not certified, docs/models.md, "Coulomb").
    pub fallbacks: usize,
    /// The largest roller speed ratio max_i |v_i| / (r‖ω_d‖) over the wanted motions.
    pub speed_ratio: Option<f64>,
}

impl SlipStats {
    /// Peak, mean and RMS of ‖Π_i ζ_i‖ (m/s) over the samples.
    pub fn slips(&self) -> [f64; 3] {
        [self.slip.peak_sq.sqrt(), self.slip.mean(), self.slip.rms()]
    }

    /// Peak, mean and RMS of the slip ratio, `None` without a sample of a wanted motion.
    pub fn slip_ratios(&self) -> Option<[f64; 3]> {
        (self.ratio.samples > 0).then(|| [self.ratio.peak_sq.sqrt(), self.ratio.mean(), self.ratio.rms()])
    }

    /// The smallest achieved / commanded speed, `None` without wanted motions.
    pub fn min_transmission(&self) -> Option<f64> {
        (self.travel.motions > 0).then_some(self.travel.min_transmission)
    }

    /// Adds one command's roller speeds `speeds` (m/s) against its wanted motion (if any) on
    /// a sphere of radius `radius` to the roller speed ratio.
    pub fn add_speeds(&mut self, speeds: &[f64], wanted: Option<&WantedMotion>, radius: f64) {
        let ratio = wanted.and_then(|w| speed_ratio::of_command(speeds, &w.omega(radius), radius));
        self.speed_ratio = larger(self.speed_ratio, ratio);
    }

    /// Adds one command: its wanted motion (if any), achieved ω and the per-contact slips.
    pub fn add(
        &mut self,
        kin: &Kinematics,
        wanted: Option<&WantedMotion>,
        omega: &Vector3<f64>,
        slips: &[Vector3<f64>],
    ) {
        self.travel.add(travel_velocity(kin.radius(), omega), wanted);
        let inv = wanted.map_or(0.0, |w| w.inverse_speed());
        for (slip, c) in slips.iter().zip(kin.contacts()) {
            if c.is_driven() {
                let sq = slip.norm_squared();
                let s = sq.sqrt();
                self.slip.add(sq, s);
                if inv > 0.0 {
                    self.ratio.add(sq * inv * inv, s * inv);
                }
            }
        }
    }
}

/// Summary of one layout over one command set (JSON `summary`, docs/json.md).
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
    /// Largest roller speed over the commanded surface speed, max |v_i| / (r‖ω_d‖)
    /// (docs/models.md, "Roller speed ratio"); `null` without a commanded motion.
    pub max_roller_speed_ratio: Option<f64>,
    /// Rank of K.
    pub rank: usize,
    /// σ_max / σ_min of K over its non-zero singular values.
    pub condition: Option<f64>,
    /// σ_max / σ_min of the stacked least-squares system (docs/models.md, "Least squares");
    /// `null` when a direction of ω is undetermined.
    pub condition_stacked: Option<f64>,
    /// Dimension of the no-slip input space.
    pub no_slip_dimension: usize,
    /// Wanted motions the layout cannot produce (`exact` drive); 0 under `tangent`.
    pub infeasible_commands: usize,
    /// Forward solves whose dry-friction active-set answer failed its optimality certificate
    /// and came from the cone program instead (docs/models.md, "Coulomb"); 0 for the other laws.
    pub fallbacks: usize,
    /// True when every metric above is taken over every heading exactly (the continuous
    /// paths of the evaluator); false when over the commands as sampled. JSON `exact`.
    #[serde(rename = "exact")]
    pub every_heading: bool,
}

/// Every metric of a [`Summary`] but the structural numbers of K: the statistics of a
/// layout's responses over a command set, what a design cost needs (docs/models.md, "Metrics").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Peak, mean and RMS of ‖Π_i ζ_i‖ (m/s).
    pub slips: [f64; 3],
    /// Peak, mean and RMS of the slip ratio; `None` without a wanted motion.
    pub slip_ratios: Option<[f64; 3]>,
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
    /// Largest roller speed over the commanded surface speed ([`Summary::max_roller_speed_ratio`]).
    pub max_roller_speed_ratio: Option<f64>,
    /// Wanted motions the layout cannot produce (`exact` drive).
    pub infeasible_commands: usize,
    /// Forward solves answered by the law's fallback (dry friction: the cone program).
    pub fallbacks: usize,
    /// Taken over every heading exactly ([`Summary::every_heading`]).
    pub every_heading: bool,
    /// Under dry friction over every heading: a heading (rad) where the peak slip is taken.
    pub peak_heading: Option<f64>,
}

impl Metrics {
    /// The metrics of sampled commands: the sums closed (0 speeds where no command was seen).
    pub fn sampled(stats: &SlipStats) -> Self {
        let t = &stats.travel;
        let motion = |x: f64| (t.motions > 0).then_some(x);
        let seen = |x: f64| if t.commands > 0 { x } else { 0.0 };
        Metrics {
            slips: stats.slips(),
            slip_ratios: stats.slip_ratios(),
            min_speed: seen(t.min_speed),
            max_speed: seen(t.max_speed),
            min_transmission: stats.min_transmission(),
            max_transmission: motion(t.max_transmission),
            max_heading_error: motion(t.max_heading_error().to_degrees()),
            max_roller_speed_ratio: stats.speed_ratio,
            infeasible_commands: stats.infeasible,
            fallbacks: stats.fallbacks,
            every_heading: false,
            peak_heading: None,
        }
    }

    /// The metrics over every heading ([`continuous::ContinuousSummary`]), with the
    /// infeasible listed commands and the fallback solves counted.
    pub fn over_circle(c: &continuous::ContinuousSummary, infeasible: usize, fallbacks: usize) -> Self {
        Metrics {
            slips: [c.peak_slip, c.mean_slip, c.rms_slip],
            slip_ratios: c.slip_ratios(),
            min_speed: c.min_speed,
            max_speed: c.max_speed,
            min_transmission: Some(c.min_transmission),
            max_transmission: Some(c.max_transmission),
            max_heading_error: Some(c.max_heading_error),
            max_roller_speed_ratio: None,
            infeasible_commands: infeasible,
            fallbacks,
            every_heading: true,
            peak_heading: None,
        }
    }
}

/// The structural numbers of K (docs/models.md, "Metrics"): what a summary adds to the
/// [`Metrics`], independent of the commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Structure {
    /// Rank of K.
    pub rank: usize,
    /// σ_max / σ_min of K over its non-zero singular values.
    pub condition: Option<f64>,
    /// σ_max / σ_min of the stacked least-squares system.
    pub condition_stacked: Option<f64>,
    /// Dimension of the no-slip input space.
    pub no_slip_dimension: usize,
}

impl Structure {
    /// The structural numbers of the layout behind `kin`.
    pub fn of(kin: &Kinematics) -> Self {
        let (rank, condition) = kin.rank_and_condition();
        Structure {
            rank,
            condition,
            condition_stacked: kin.stacked_condition(),
            no_slip_dimension: no_slip_dimension(kin),
        }
    }
}

impl Summary {
    /// The summary of `metrics` with the structural numbers `structure`.
    pub fn new(metrics: &Metrics, structure: &Structure) -> Self {
        let m = metrics;
        let [peak_slip, mean_slip, rms_slip] = m.slips;
        let ratios = m.slip_ratios;
        Summary {
            peak_slip,
            mean_slip,
            rms_slip,
            peak_slip_ratio: ratios.map(|r| r[0]),
            mean_slip_ratio: ratios.map(|r| r[1]),
            rms_slip_ratio: ratios.map(|r| r[2]),
            min_speed: m.min_speed,
            max_speed: m.max_speed,
            min_transmission: m.min_transmission,
            max_transmission: m.max_transmission,
            max_heading_error: m.max_heading_error,
            max_roller_speed_ratio: m.max_roller_speed_ratio,
            rank: structure.rank,
            condition: structure.condition,
            condition_stacked: structure.condition_stacked,
            no_slip_dimension: structure.no_slip_dimension,
            infeasible_commands: m.infeasible_commands,
            fallbacks: m.fallbacks,
            every_heading: m.every_heading,
        }
    }

    /// The summary's [`Metrics`] (without the heading of the peak).
    pub fn metrics(&self) -> Metrics {
        let ratios = self.peak_slip_ratio.zip(self.mean_slip_ratio).zip(self.rms_slip_ratio);
        Metrics {
            slips: [self.peak_slip, self.mean_slip, self.rms_slip],
            slip_ratios: ratios.map(|((p, m), r)| [p, m, r]),
            min_speed: self.min_speed,
            max_speed: self.max_speed,
            min_transmission: self.min_transmission,
            max_transmission: self.max_transmission,
            max_heading_error: self.max_heading_error,
            max_roller_speed_ratio: self.max_roller_speed_ratio,
            infeasible_commands: self.infeasible_commands,
            fallbacks: self.fallbacks,
            every_heading: self.every_heading,
            peak_heading: None,
        }
    }
}

/// Under `headings: all` with one speed > 0 ([`Motions::circle`]): every slip, speed and
/// heading metric of a linear `response` over the whole circle of headings, exactly
/// ([`continuous`], docs/models.md, "Every heading at once"), with the infeasible listed
/// commands ([`infeasible_over_circle`]). `None` where the commands do not stand for the circle.
pub fn over_circle(response: &CircleResponse, motions: &Motions) -> Option<Metrics> {
    let c = continuous::over_every_heading(response, motions)?;
    let infeasible = infeasible_over_circle(response, motions)?;
    let ratio = speed_ratio::of_rows(response.speed_rows(), response.radius(), motions);
    Some(Metrics { max_roller_speed_ratio: ratio, ..Metrics::over_circle(&c, infeasible, 0) })
}

/// The larger of two optional values (either where the other is missing).
pub fn larger(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.max(b)),
        (a, b) => a.or(b),
    }
}

/// How many of the listed commands of a circle ([`Motions::circle`]) `response` cannot
/// produce: none when ‖(M − I) P‖_F ‖ω_d‖ ≤ tol · |V|/r bounds every miss, else command by
/// command (`lanes::infeasible`); 0 under `tangent`. `None` where the commands are not a circle.
pub fn infeasible_over_circle(response: &CircleResponse, motions: &Motions) -> Option<usize> {
    let (speed, spins) = motions.circle()?;
    let Some(miss) = response.miss_map() else { return Some(0) };
    let travel = speed / response.radius();
    let spin = if motions.free_spin { 0.0 } else { spins.iter().fold(0.0f64, |m, s| m.max(s.0.abs())) };
    let bound = miss.norm() * travel.hypot(spin);
    if bound <= 0.5 * model::FEASIBILITY_TOL * travel {
        return Some(0);
    }
    Some(motions.iter().filter(|m| response.miss(&m.omega(response.radius())).is_some()).count())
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
            headings.iter().zip(&values).filter(|(_, v)| (**v - target).abs() <= tol).map(|(h, _)| *h).collect()
        };
        SlipExtrema { min_slip: min, min_at: at(min), max_slip: max, max_at: at(max) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_heading_error_is_exact_near_zero_and_at_large_angles() {
        // V turned by a from the wanted heading 30°: the largest heading error is a, to round-off,
        // for a = 1e-10 rad (acos of its cosine, 1 − 5e-21, would give 0) and for a = 120°.
        for a in [1e-10, 0.3, 120f64.to_radians()] {
            let wanted = WantedMotion::new(1.0, 30.0, 0.0);
            let turned = (30f64.to_radians() + a).sin_cos();
            let mut t = TravelSums::default();
            t.add(Vector2::new(turned.1, turned.0) * 0.5, Some(&wanted));
            assert!((t.max_heading_error() - a).abs() <= 1e-15 * a.max(1.0), "{a}: {}", t.max_heading_error());
        }
    }
}
