//! Contact kinds and slip models (DESIGN §2): which tangent directions carry friction,
//! and which law turns the friction at every contact into the sphere's steady rotation.

use nalgebra::Vector3;

use crate::geometry::ContactFrame;

/// Which tangent directions of a contact carry friction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ContactKind {
    /// Constraint roller (the paper's): friction along e_i (drive) and along η_i (lateral).
    Roller,
    /// Omniwheel: friction along e_i only; its passive rollers take up the lateral part.
    Omni,
    /// Passive support (ball transfer unit): carries load, no friction, never slips.
    Support,
}

impl ContactKind {
    /// The name used in problem files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            ContactKind::Roller => "roller",
            ContactKind::Omni => "omni",
            ContactKind::Support => "support",
        }
    }

    /// Parses a problem-file name.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "roller" => Some(ContactKind::Roller),
            "omni" => Some(ContactKind::Omni),
            "support" => Some(ContactKind::Support),
            _ => None,
        }
    }

    /// True when a roller speed acts on the sphere through this contact.
    pub fn is_driven(self) -> bool {
        self != ContactKind::Support
    }

    /// Π_i ζ: the frictional part of a tangent slip vector at this contact.
    /// Roller keeps all of it, omni keeps the part along e_i, support none.
    pub fn frictional(self, frame: &ContactFrame, slip: Vector3<f64>) -> Vector3<f64> {
        match self {
            ContactKind::Roller => slip,
            ContactKind::Omni => frame.surface * frame.surface.dot(&slip),
            ContactKind::Support => Vector3::zeros(),
        }
    }
}

/// The friction law that fixes ω from the roller speeds (DESIGN §2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlipModel {
    /// Viscous friction, the paper's model: ω = argmin Σ c_i ‖Π_i ζ_i‖² (eqs. 8-15).
    LeastSquares,
    /// Dry friction: ω = argmin Σ c_i ‖Π_i ζ_i‖, a second-order cone program.
    Coulomb,
    /// Creep (regularised Coulomb) with creep speed s in m/s:
    /// ω = argmin Σ c_i (√(‖Π_i ζ_i‖² + s²) − s).
    Creep {
        /// Creep speed s (m/s, > 0).
        speed: f64,
    },
}

impl SlipModel {
    /// The name used in problem files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            SlipModel::LeastSquares => "least-squares",
            SlipModel::Coulomb => "coulomb",
            SlipModel::Creep { .. } => "creep",
        }
    }
}
