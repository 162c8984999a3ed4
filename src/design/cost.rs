//! The search's cost of a parameter vector without heap allocation (docs/models.md, "Design
//! optimisation"): where the summary is taken over every heading from a linear response
//! (least squares, `headings: all`), the cost needs only the metrics over the circle, the
//! feasibility count and the geometry, not the summary's structural numbers (rank,
//! conditions, no-slip dimension), nor a [`Layout`](crate::geometry::Layout) or an
//! [`Evaluation`](super::Evaluation). Each thread keeps one K and one linear response and
//! rebuilds them in place ([`Kinematics::rebuild`], [`LinearResponse::rebuild`]), so that
//! after its first evaluation a thread allocates nothing.
//!
//! The value is the same number as [`Design::evaluate`]`(params).cost()`, bit for bit: the
//! same functions compute it, in the same order (tests/optimize.rs checks this).

use std::cell::RefCell;

use super::{Design, INFEASIBLE, Objective};
use crate::commands::CommandSet;
use crate::geometry::Roller;
use crate::metrics::continuous::over_every_heading;
use crate::metrics::infeasible_over_circle;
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
    /// building the evaluation where the summary is over every heading of a linear response
    /// (see the module docs); for other N-fold symmetric designs over 1/N of the headings
    /// (`symmetry.rs`, equal up to rounding); through [`Design::evaluate`] otherwise.
    pub fn cost(&self, params: &[f64]) -> f64 {
        self.circle_cost(params).or_else(|| self.symmetric_cost(params)).unwrap_or_else(|| self.evaluate(params).cost())
    }

    /// The cost over every heading of a linear response, or `None` where the design needs
    /// more (a robust design, a non-linear law, commands that are not a circle, the
    /// `condition` objective).
    fn circle_cost(&self, params: &[f64]) -> Option<f64> {
        let CommandSet::Motions(motions) = &self.commands else { return None };
        motions.circle()?;
        if self.robust.is_some() || self.objective == Objective::Condition {
            return None;
        }
        SCRATCH.with_borrow_mut(|s| {
            self.rollers_into(params, &mut s.rollers);
            s.kin.rebuild(self.radius, &s.rollers);
            let linear =
                self.model.slip.rebuild_linear_response(&s.kin, self.model.drive, motions.free_spin, &mut s.response);
            if !linear {
                return None;
            }
            let c = over_every_heading(&s.response, motions)?;
            let infeasible = infeasible_over_circle(&s.response, motions)?;
            let objective = self.objective.of_circle(&c)?;
            let contacts = s.kin.contacts();
            let violation = self.motion_violation(infeasible, Some(c.min_transmission))
                + self.geometric_violation(&s.rollers, |i| contacts[i].frame.normal);
            Some(if violation == 0.0 { objective } else { INFEASIBLE + violation })
        })
    }
}
