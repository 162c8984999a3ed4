//! The search's cost of a parameter vector without heap allocation (docs/models.md, "Design
//! optimisation"): where the summary comes from a linear response (least squares; over every
//! heading under `headings: all`, else column-wise over the commands), the cost needs only
//! the slip metrics, the feasibility count, the transmission and the geometry, not the
//! summary's structural numbers (rank, conditions, no-slip dimension), nor a
//! [`Layout`](crate::geometry::Layout) or an [`Evaluation`](super::Evaluation). Each thread keeps one K and one linear response and
//! rebuilds them in place ([`Kinematics::rebuild`], [`LinearResponse::rebuild`]), so that
//! after its first evaluation a thread allocates nothing.
//!
//! The value is the same number as [`Design::evaluate`]`(params).cost()`, bit for bit: the
//! same functions compute it, in the same order (tests/optimize.rs checks this).

use std::cell::RefCell;

use nalgebra::Vector3;

use super::{Design, Memo, Objective, penalised};
use crate::commands::CommandSet;
use crate::geometry::{Roller, frames};
use crate::inline::INLINE_CONTACTS;
use crate::metrics::continuous::over_every_heading;
use crate::metrics::infeasible_over_circle;
use crate::metrics::lanes::linear_stats;
use crate::model::least_squares::speed_ratio;
use crate::model::{CircleResponse, DrivePolicy, Kinematics, LinearResponse, SlipLaw};

/// One thread's storage for the design loop.
struct Scratch {
    rollers: Vec<Roller>,
    /// The contact normals q̂_i, where the circle response is built without K.
    normals: Vec<Vector3<f64>>,
    kin: Kinematics,
    response: LinearResponse,
    circle: CircleResponse,
}

impl Scratch {
    /// Storage sized for [`INLINE_CONTACTS`] contacts on both paths (with and without K), so
    /// that neither allocates later, whichever the first evaluations take.
    fn new() -> Self {
        let rollers = [Roller::new(0.0, 0.0, 0.0); INLINE_CONTACTS];
        let kin = Kinematics::of_rollers(1.0, &rollers);
        let response = LinearResponse::new(&kin, DrivePolicy::Tangent, false);
        let circle = CircleResponse::new(&kin, DrivePolicy::Tangent, false);
        let normals = Vec::with_capacity(INLINE_CONTACTS);
        Scratch { rollers: Vec::with_capacity(INLINE_CONTACTS), normals, kin, response, circle }
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::new());
}

impl Design {
    /// What the search minimises at `params`: [`Design::evaluate`]`(params).cost()`, without
    /// building the evaluation where the summary comes from a linear response (see the module
    /// docs); under dry friction over every heading from one continuous period (`dry.rs`;
    /// under `peak-slip` its peak and least speed alone, which agree with the evaluation's to
    /// 1e-9 where the ball does not nearly stop, and give way to the full period where it does);
    /// for other N-fold symmetric designs over 1/N of the headings (`symmetry.rs`, equal up
    /// to rounding); through [`Design::evaluate`] otherwise.
    pub fn cost(&self, params: &[f64]) -> f64 {
        self.cost_below(params, f64::INFINITY, &mut Memo::default())
    }

    /// The cost of `params` for a searcher whose best so far is `best`: exactly
    /// [`Design::cost`] where that is below `best`, else a value between `best` and it (under
    /// dry friction over every heading a lower bound that reaches `best`, `dry.rs`; the cost
    /// itself otherwise). `memo` is what this searcher's last cost left (`dry.rs`). One
    /// exception: the bound is that of the continuous period, so where that would fail for
    /// this layout (a failed solve or a chattering sticking set; never met in 9,000 random
    /// layouts) and the cost would come from sampling instead, the bound may exceed it.
    pub fn cost_below(&self, params: &[f64], best: f64, memo: &mut Memo) -> f64 {
        let fast = if self.model.slip.is_linear() {
            self.linear_cost(params)
        } else {
            self.dry_cost(params, best, memo).or_else(|| self.symmetric_cost(params))
        };
        fast.unwrap_or_else(|| self.evaluate(params).cost())
    }

    /// The cost from a linear response (least squares): over every heading where the
    /// commands are a circle, else from the sampled sums ([`Summary::linear`]'s two cases), or
    /// `None` where the design needs more (a robust design, a non-linear law, the `condition`
    /// objective).
    ///
    /// [`Summary::linear`]: crate::metrics::Summary::linear
    fn linear_cost(&self, params: &[f64]) -> Option<f64> {
        let CommandSet::Motions(motions) = &self.commands else { return None };
        let needs_summary = self.objective == Objective::Condition || self.constraints.max_condition.is_some();
        if self.robust.is_some() || needs_summary || self.model.spin_per_command(motions.free_spin) {
            return None;
        }
        // A thread busy with another cost (none today: nothing below runs rayon) falls back.
        SCRATCH.with(|scratch| {
            let mut s = scratch.try_borrow_mut().ok()?;
            let s = &mut *s;
            self.rollers_into(params, &mut s.rollers);
            // Under `exact` over the circle, without K (nor the contacts) where D is regular.
            let (drive, free_spin) = (self.model.drive, motions.free_spin);
            let fused = drive == DrivePolicy::Exact && motions.circle().is_some() && {
                s.normals.clear();
                let frames = frames(&s.rollers).inspect(|f| s.normals.push(f.normal));
                s.circle.rebuild_exact_of_rollers(self.radius, &s.rollers, frames, free_spin)
            };
            if !fused {
                s.kin.rebuild(self.radius, &s.rollers);
            }
            let circle = motions.circle().and_then(|_| {
                if !fused {
                    s.circle.rebuild(&s.kin, drive, free_spin);
                }
                let c = over_every_heading(&s.circle, motions)?;
                let infeasible = infeasible_over_circle(&s.circle, motions)?;
                let ratio = speed_ratio::of_rows(s.circle.speed_rows(), self.radius, motions);
                Some((self.objective.of_circle(&c), infeasible, Some(c.min_transmission), ratio))
            });
            let (objective, infeasible, transmission, ratio) = match circle {
                Some(circle) => circle,
                None => {
                    if fused {
                        s.kin.rebuild(self.radius, &s.rollers);
                    }
                    if !self.model.slip.rebuild_linear_response(&s.kin, drive, free_spin, &mut s.response) {
                        return None;
                    }
                    let stats = linear_stats(&s.response, motions);
                    let ratio = speed_ratio::of_rows(s.response.speed_rows(), self.radius, motions);
                    (self.objective.of_stats(&stats), stats.infeasible, stats.min_transmission(), ratio)
                }
            };
            let normal = |i: usize| if fused { s.normals[i] } else { s.kin.contacts()[i].frame.normal };
            let violation =
                self.motion_violation(infeasible, transmission, ratio) + self.geometric_violation(&s.rollers, normal);
            Some(penalised(objective?, violation))
        })
    }
}
