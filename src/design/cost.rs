//! The search's cost of a parameter vector (docs/models.md, "Design optimisation"): the
//! metrics of its layout from the search's evaluator ([`Evaluator::symmetric`]: one period
//! or 1/N of the headings of an N-fold symmetric design), and only what the cost needs of
//! them: the objective, the feasibility count, the transmission and the geometry. K's
//! structural numbers are taken only under the `condition` objective (its rank and condition),
//! and no [`Evaluation`](super::Evaluation) is built. Where the evaluator's first path is
//! linear, the layout is scored in place without heap allocation ([`Evaluator::in_place`]).

use nalgebra::Vector3;

use super::dry::DryFailure;
use super::{Design, Memo, Objective, Template, penalised};
use crate::evaluator::Evaluator;
use crate::geometry::Roller;
use crate::metrics::Metrics;
use crate::model::Kinematics;

impl Design {
    /// What the search minimises at `params`: [`Design::evaluate`]`(params).cost()` where the
    /// search's evaluator takes the paths of the evaluation's (least squares, and every law
    /// on a layout without symmetry), bit for bit; under dry friction over every heading from
    /// one continuous period (`dry.rs`; under `peak-slip` its peak and least speed alone, which
    /// agree with the evaluation's to 1e-9 where the ball does not nearly stop, and give way to
    /// the full period where it does); for other N-fold symmetric designs over 1/N of the
    /// headings ([`Evaluator::symmetric`], equal up to rounding).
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
        if self.robust.is_some() {
            return self.evaluate(params).cost();
        }
        let eval = Evaluator::symmetric(self.model, &self.commands, self.fold());
        let needs_structure = self.objective == Objective::Condition || self.constraints.max_condition.is_some();
        if !needs_structure {
            let rollers = |r: &mut Vec<Roller>| self.rollers_into(params, r);
            let score = |r: &[Roller], m: &Metrics, normal: &dyn Fn(usize) -> Vector3<f64>| {
                let violation =
                    self.motion_violation(m.infeasible_commands, m.min_transmission, m.max_roller_speed_ratio);
                let objective = self.objective.of_metrics(m).unwrap_or(f64::INFINITY);
                penalised(objective, violation + self.geometric_violation(r, normal))
            };
            if let Some(cost) = eval.in_place(self.radius, rollers, score) {
                return cost;
            }
        }
        let layout = self.layout(params);
        let kin = Kinematics::new(&layout);
        let metrics = match eval.dry_fold() {
            // Where the period fails, the next paths; where the peak alone fails on a layout
            // without symmetry, the evaluation's paths (the full turn first).
            Some(fold) => match self.dry_cost(&layout, &kin, &eval, best, memo) {
                Ok(cost) => return cost,
                Err(DryFailure::Peak) if fold == 1 => eval.metrics(&kin).ok(),
                Err(_) => eval.rest().metrics(&kin).ok(),
            },
            None => eval.metrics(&kin).ok(),
        };
        let (objective, violation) = self.rate(metrics.as_ref(), || kin.rank_and_condition());
        penalised(objective, violation + self.layout_violation(&layout))
    }

    /// N for a template that a turn by 2π/N about z maps onto itself (`design.symmetric`),
    /// else 1.
    fn fold(&self) -> usize {
        match &self.template {
            Template::Symmetric { count, .. } => *count,
            Template::Rollers(_) => 1,
        }
    }
}
