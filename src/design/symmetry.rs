//! N-fold symmetric designs scored over a fundamental domain of headings (docs/models.md,
//! "Design optimisation"): turning a `design.symmetric` layout of N contacts by 360°/N about
//! z maps it onto itself, and every slip law is invariant under that turn, so the command at
//! heading φ + 360°/N gives the same slips, speeds and heading error as the command at φ, the
//! contacts renumbered. Over headings spaced evenly over the whole circle with a count N
//! divides, the first 1/N of them therefore give the same peak, mean and RMS (each orbit
//! counts equally), the same speed extrema and heading error, and 1/N of the infeasible
//! commands: the search's cost at 1/N of the solves, equal to the full evaluation's up to
//! the solvers' tolerance (a command at a threshold, a contact that sticks or a command that
//! is feasible only just, may count N times or not at all). What is reported is evaluated
//! over every command. Linear laws are left to `cost.rs`, which is exact over the circle, and
//! dry friction over every heading to `dry.rs`, which takes one continuous period.

use super::{Design, Template};
use crate::commands::{CommandSet, Motions};
use crate::metrics::Summary;
use crate::model::{Kinematics, SlipLaw};
use crate::simulation::summarize;

impl Design {
    /// The search's cost of an N-fold symmetric design over the first 1/N of its headings
    /// (see the module docs); `None` where that does not apply (another template, a robust
    /// design, commands that are not evenly spaced over the circle).
    pub(super) fn symmetric_cost(&self, params: &[f64]) -> Option<f64> {
        let Template::Symmetric { count, .. } = &self.template else { return None };
        // Linear laws are scored over every heading exactly (`cost.rs`), as they are reported.
        if self.model.slip.is_linear() {
            return None;
        }
        let CommandSet::Motions(motions) = &self.commands else { return None };
        if self.robust.is_some() {
            return None;
        }
        let layout = self.layout(params);
        let kin = Kinematics::new(&layout);
        let mut spec = motions.spec()?;
        spec.headings = spec.headings.fundamental(*count)?;
        let reduced = CommandSet::Motions(Motions::from_spec(spec));
        let summary = summarize(&kin, &reduced, self.model).ok();
        let summary = summary.map(|s| Summary { infeasible_commands: s.infeasible_commands * count, ..s });
        Some(self.score(layout, summary).cost())
    }
}
