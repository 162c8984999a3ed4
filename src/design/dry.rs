//! The search's cost under dry friction over every heading (`coulomb`, `tangent`,
//! `headings: all`; docs/models.md, "Design optimisation"): one continuous period of the
//! circle, with an early stop. Under `peak-slip` the period gives the peak slip and least
//! speed alone ([`peak::over_period`], about 32 certified solves on the shipped dry holder),
//! under the other objectives every metric ([`Evaluator::dry_period`], about 82).
//!
//! A particle of the swarm keeps a new position only if its cost beats the particle's best
//! ([`super::swarm`]), so a cost that provably cannot need not be finished. A few headings
//! first give a lower bound ([`Evaluator::dry_probe`]):
//!
//!   cost ≥ INFEASIBLE + v_geo + 100 · max(0, t_min − t_seen)   where that violation is > 0,
//!   cost ≥ min(peak_seen / |V|, INFEASIBLE)                    otherwise (`peak-slip`),
//!
//! with peak_seen the largest slip speed and t_seen the least transmission at the headings
//! probed, each moved by [`NOISE`] · |V| to the safe side. The other slip objectives (mean,
//! RMS) are bounded below by 0 only. Where the bound reaches the particle's best it is the
//! cost returned; else the period is taken in full. The bound holds for the period's
//! metrics; a layout whose period fails (a solve or a chattering sticking set) is scored by
//! sampling, which the probe does not bound (none of 9,000 random layouts of a review did;
//! after a particle's period fails, its next cost is taken in full).
//!
//! The peak alone takes fewer samples than the full period, and where the ball nearly stops
//! it can miss a narrow dip of the travel speed (`evaluator::dry_circle::peak`'s docs). Where its least
//! transmission is below [`NEARLY_STOPPED`] the full period decides the cost; elsewhere the
//! two agree to 1e-9 (tests/optimize.rs).
//!
//! The headings probed are where the particle's last full periods took their peak ([`Memo`]):
//! a particle moves by less and less, and its peak with it. On the shipped dry holder this
//! stops 278 of the swarm's 1,440 costs after one or two solves; most of the others are
//! within 1e-4 of the particle's best, where the peak (at a kink, where one roller takes
//! over sticking from another) has moved by more than one probe can follow.

use smallvec::SmallVec;

use super::{Design, INFEASIBLE, Objective, penalised};
use crate::commands::CommandSet;
use crate::evaluator::Evaluator;
use crate::evaluator::dry_circle::Probe;
use crate::evaluator::dry_circle::peak::DryPeak;
use crate::geometry::Layout;
use crate::model::Kinematics;

/// The solver's noise in the probe's values, in units of |V|: the bound is moved by this
/// much to its safe side (the certificate holds slips to about 1e-12 of |V|).
pub const NOISE: f64 = 1e-9;

/// Below this least transmission (‖V‖ / |V|) the peak alone's least speed is not trusted and
/// the full period is taken instead (on 400 random layouts the peak alone missed dips only
/// below 0.11).
pub const NEARLY_STOPPED: f64 = 0.2;

/// Peak headings this far apart (rad, along the period) are different maxima, both worth
/// probing.
const APART: f64 = 0.1;

/// What a searcher's costs remember from one position to the next: the headings (rad) where
/// its last full periods under dry friction took their peak slip, the last one and the last
/// one before it at least 0.1 rad from it along the period (a layout near a symmetric one
/// has two maxima of nearly equal height, and its peak moves between them); and whether its
/// last period failed (the cost then came from sampling, which the probe does not bound, so
/// the next cost is taken in full).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Memo {
    peaks: [Option<f64>; 2],
    failed: bool,
}

impl Memo {
    /// Remembers the peak heading of a full period of length `period` (rad).
    fn keep(&mut self, heading: f64, period: f64) {
        let apart = |h: f64| {
            let d = (h - heading).rem_euclid(period);
            d.min(period - d) > APART
        };
        if self.peaks[0].is_some_and(apart) {
            self.peaks[1] = self.peaks[0];
        }
        self.peaks[0] = Some(heading);
    }
}

/// Which part of the dry cost failed (a solve, or a sticking set that keeps changing).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum DryFailure {
    /// The peak slip and least speed alone (`peak-slip`).
    Peak,
    /// The full period.
    Period,
}

impl Design {
    /// The cost of the layout behind `kin` under dry friction over every heading (`eval`'s
    /// first path is one period, [`Evaluator::dry_fold`]) for a searcher whose best so far is
    /// `best` (∞: the cost itself): exactly [`Design::cost`] where that is below `best`, else a
    /// value between `best` and it (module docs); where the peak alone or the period fails,
    /// which of them did (the evaluator's other paths then score the layout).
    pub(super) fn dry_cost(
        &self,
        layout: &Layout,
        kin: &Kinematics,
        eval: &Evaluator,
        best: f64,
        memo: &mut Memo,
    ) -> Result<f64, DryFailure> {
        let CommandSet::Motions(motions) = &self.commands else { return Err(DryFailure::Period) };
        let (Some((speed, _)), Some(fold)) = (motions.circle_spins(), eval.dry_fold()) else {
            return Err(DryFailure::Period);
        };
        if best.is_finite()
            && !memo.failed
            && let Some(bound) = self.probed_bound(layout, kin, eval, speed, memo, best)
            && bound >= best
        {
            return Ok(bound);
        }
        let period = std::f64::consts::TAU / fold.max(1) as f64;
        if self.objective == Objective::PeakSlip {
            let peak = eval.dry_peak(kin);
            memo.failed = peak.is_none();
            let peak = peak.ok_or(DryFailure::Peak)?;
            if peak.min_transmission() >= NEARLY_STOPPED {
                memo.keep(peak.peak_heading, period);
                let ratio = crate::evaluator::tangent_speed_ratio(kin, motions);
                return Ok(self.cost_of_peak(layout, &peak, ratio));
            }
        }
        let metrics = eval.dry_period(kin);
        memo.failed = metrics.is_none();
        let metrics = metrics.ok_or(DryFailure::Period)?;
        memo.keep(metrics.peak_heading.unwrap_or(0.0), period);
        let (objective, violation) = self.rate(Some(&metrics), || kin.rank_and_condition());
        Ok(penalised(objective, violation + self.layout_violation(layout)))
    }

    /// The `peak-slip` cost from the peak slip and least speed alone: what [`Design::score`]
    /// makes of a summary with these metrics (objective peak / |V|, the transmission
    /// constraint on the least speed, the geometric constraints), bit for bit.
    /// `ratio` is the layout's roller speed ratio.
    fn cost_of_peak(&self, layout: &Layout, peak: &DryPeak, ratio: Option<f64>) -> f64 {
        let violation = self.motion_violation(0, Some(peak.min_transmission()), ratio) + self.layout_violation(layout);
        penalised(peak.peak_slip_ratio().unwrap_or(peak.peak_slip), violation)
    }

    /// The lower bound of the module docs from the remembered peak headings, stopping at the
    /// first that reaches `best`; `None` before the first full period or where a solve fails.
    fn probed_bound(
        &self,
        layout: &Layout,
        kin: &Kinematics,
        eval: &Evaluator,
        speed: f64,
        memo: &Memo,
        best: f64,
    ) -> Option<f64> {
        let headings: SmallVec<[f64; 2]> = memo.peaks.iter().flatten().copied().collect();
        if headings.is_empty() {
            return None;
        }
        let contacts = kin.contacts();
        let geometric = self.geometric_violation(&layout.rollers, |i| contacts[i].frame.normal);
        let bound = |p: &Probe| self.bound_of_probe(p, geometric, speed);
        let seen = eval.dry_probe(kin, &headings, |p| bound(p) >= best)?;
        Some(bound(&seen))
    }

    /// The lower bound of the cost from what a probe saw (module docs), with the geometric
    /// violation `geometric` and the commanded speed |V| = `speed`.
    fn bound_of_probe(&self, seen: &Probe, geometric: f64, speed: f64) -> f64 {
        let transmission = (seen.min_speed + NOISE * speed) / speed;
        let violation = self.motion_violation(0, Some(transmission), None) + geometric;
        if violation > 0.0 {
            return INFEASIBLE + violation;
        }
        let objective = match self.objective {
            Objective::PeakSlip => (seen.peak_slip - NOISE * speed).max(0.0) / speed,
            Objective::MeanSlip | Objective::RmsSlip | Objective::Condition => 0.0,
        };
        objective.min(INFEASIBLE)
    }
}
