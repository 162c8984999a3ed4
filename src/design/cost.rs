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

use super::{Design, Memo, Objective, penalised};
use crate::commands::CommandSet;
use crate::geometry::Roller;
use crate::metrics::continuous::over_every_heading;
use crate::metrics::infeasible_over_circle;
use crate::metrics::lanes::linear_stats;
use crate::model::{DrivePolicy, Kinematics, LinearResponse, SlipLaw};

/// One thread's storage for the design loop.
struct Scratch {
    rollers: Vec<Roller>,
    kin: Kinematics,
    response: LinearResponse,
}

impl Scratch {
    fn new() -> Self {
        let kin = Kinematics::of_rollers(1.0, &[]);
        let response = LinearResponse::new(&kin, DrivePolicy::Tangent, false);
        Scratch { rollers: Vec::new(), kin, response }
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::new());
}

impl Design {
    /// What the search minimises at `params`: [`Design::evaluate`]`(params).cost()`, without
    /// building the evaluation where the summary comes from a linear response (see the module
    /// docs); under dry friction over every heading from one continuous period (`dry.rs`);
    /// for other N-fold symmetric designs over 1/N of the headings (`symmetry.rs`, equal up
    /// to rounding); through [`Design::evaluate`] otherwise.
    pub fn cost(&self, params: &[f64]) -> f64 {
        self.cost_below(params, f64::INFINITY, &mut Memo::default())
    }

    /// The cost of `params` for a searcher whose best so far is `best`: exactly
    /// [`Design::cost`] where that is below `best`, else a value between `best` and it (under
    /// dry friction over every heading a lower bound that reaches `best`, `dry.rs`; the cost
    /// itself otherwise). `memo` is what this searcher's last cost left (`dry.rs`). One
    /// exception: the bound is that of the continuous summary, so where that would fail for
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
        if self.robust.is_some() || self.objective == Objective::Condition {
            return None;
        }
        // A thread busy with another cost (none today: nothing below runs rayon) falls back.
        SCRATCH.with(|scratch| {
            let mut s = scratch.try_borrow_mut().ok()?;
            let s = &mut *s;
            self.rollers_into(params, &mut s.rollers);
            s.kin.rebuild(self.radius, &s.rollers);
            let linear =
                self.model.slip.rebuild_linear_response(&s.kin, self.model.drive, motions.free_spin, &mut s.response);
            if !linear {
                return None;
            }
            let circle = over_every_heading(&s.response, motions).and_then(|c| {
                let infeasible = infeasible_over_circle(&s.response, motions)?;
                Some((self.objective.of_circle(&c), infeasible, Some(c.min_transmission)))
            });
            let (objective, infeasible, transmission) = circle.unwrap_or_else(|| {
                let stats = linear_stats(&s.response, motions);
                (self.objective.of_stats(&stats), stats.infeasible, stats.min_transmission())
            });
            let contacts = s.kin.contacts();
            let violation = self.motion_violation(infeasible, transmission)
                + self.geometric_violation(&s.rollers, |i| contacts[i].frame.normal);
            Some(penalised(objective?, violation))
        })
    }
}
