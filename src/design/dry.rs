//! The search's cost under dry friction over every heading (`coulomb`, `tangent`,
//! `headings: all`; docs/models.md, "Design optimisation"): one continuous period of the
//! circle, with an early stop. Under `peak-slip` the period gives the peak slip and least
//! speed alone ([`peak::over_period`], about 32 certified solves on the shipped dry holder),
//! under the other objectives every metric ([`dry_circle::over_period`], about 82).
//!
//! A particle of the swarm keeps a new position only if its cost beats the particle's best
//! ([`super::swarm`]), so a cost that provably cannot need not be finished. A few headings
//! first give a lower bound ([`dry_circle::probe`]):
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
//! it can miss a narrow dip of the travel speed ([`peak`]'s docs). Where its least
//! transmission is below [`NEARLY_STOPPED`] the full period decides the cost; elsewhere the
//! two agree to 1e-9 (tests/optimize.rs).
//!
//! The headings probed are where the particle's last full periods took their peak ([`Memo`]):
//! a particle moves by less and less, and its peak with it. On the shipped dry holder this
//! stops 278 of the swarm's 1,440 costs after one or two solves; most of the others are
//! within 1e-4 of the particle's best, where the peak (at a kink, where one roller takes
//! over sticking from another) has moved by more than one probe can follow.
//!
//! [`dry_circle::over_period`]: crate::metrics::dry_circle::over_period
//! [`peak::over_period`]: crate::metrics::dry_circle::peak::over_period
//! [`dry_circle::probe`]: crate::metrics::dry_circle::probe

use smallvec::SmallVec;

use super::{Design, INFEASIBLE, Objective, Template, penalised};
use crate::commands::{CommandSet, Motions};
use crate::geometry::Layout;
use crate::metrics::Summary;
use crate::metrics::dry_circle::peak::{self, DryPeak};
use crate::metrics::dry_circle::{Probe, over_period, probe};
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

impl Design {
    /// The cost of `params` under dry friction over every heading for a searcher whose best
    /// so far is `best` (∞: the cost itself): exactly [`Design::cost`] where that is below
    /// `best`, else a value between `best` and it (module docs). `None` where the cost is not
    /// dry friction over every heading, or the continuous summary fails.
    pub(super) fn dry_cost(&self, params: &[f64], best: f64, memo: &mut Memo) -> Option<f64> {
        let CommandSet::Motions(motions) = &self.commands else { return None };
        if !self.model.is_dry_tangent() || self.robust.is_some() {
            return None;
        }
        let (speed, _) = motions.circle_spins()?;
        let fold = match &self.template {
            Template::Symmetric { count, .. } => *count,
            Template::Rollers(_) => 1,
        };
        let layout = self.layout(params);
        let kin = Kinematics::new(&layout);
        if best.is_finite()
            && !memo.failed
            && let Some(bound) = self.probed_bound(&layout, &kin, motions, speed, memo, best)
            && bound >= best
        {
            return Some(bound);
        }
        let period = std::f64::consts::TAU / fold.max(1) as f64;
        if self.objective == Objective::PeakSlip {
            let peak = peak::over_period(&kin, motions, fold).and_then(Result::ok);
            memo.failed = peak.is_none();
            let peak = peak?;
            if peak.min_transmission() >= NEARLY_STOPPED {
                memo.keep(peak.peak_heading, period);
                let ratio = crate::metrics::tangent_speed_ratio(&kin, motions);
                return Some(self.cost_of_peak(&layout, &peak, ratio));
            }
        }
        let circle = over_period(&kin, motions, fold).and_then(Result::ok);
        memo.failed = circle.is_none();
        let circle = circle?;
        memo.keep(circle.peak_heading, period);
        let summary = Summary::of_dry_circle(&kin, &circle, motions);
        Some(self.score(layout, Some(summary)).cost())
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
        motions: &Motions,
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
        let seen = probe(kin, motions, &headings, |p| bound(p) >= best)?;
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
