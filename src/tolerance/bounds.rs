//! The tolerance box (docs/models.md, "Tolerances and robust design"): ± bounds on each
//! contact's azimuth, elevation and tilt (radians) and on its friction weight (relative), a
//! ± bound on the sphere radius (relative), and how deviations are distributed within them.
//! A [`Tolerances`] value is only made validated.

use crate::names::{Keyword, keywords};

keywords! {
    /// How deviations are drawn within their bounds.
    pub enum Distribution {
        /// Uniform within ±b.
        Uniform => "uniform",
        /// Normal with σ = b/3, truncated at ±b (redrawn outside).
        Normal => "normal",
    }
}

keywords! {
    /// A quantity that deviates.
    pub enum Quantity {
        /// θ1 of a contact (radians).
        Azimuth => "azimuth",
        /// θ2 of a contact (radians).
        Elevation => "elevation",
        /// ψ of a contact (radians).
        Tilt => "tilt",
        /// c_i = μ_i N_i of a contact, relative: c_i (1 + δ).
        Weight => "weight",
        /// The sphere radius, relative: r (1 + δ).
        Radius => "radius",
    }
}

impl Quantity {
    /// True for the angles (radians inside, degrees in files and JSON).
    pub fn is_angle(self) -> bool {
        matches!(self, Quantity::Azimuth | Quantity::Elevation | Quantity::Tilt)
    }

    /// The quantities of one contact, in the order of [`Bounds`].
    pub const CONTACT: [Quantity; 4] = [Quantity::Azimuth, Quantity::Elevation, Quantity::Tilt, Quantity::Weight];
}

/// Largest angular tolerance (radians): ±90°.
pub const MAX_ANGLE: f64 = std::f64::consts::FRAC_PI_2;
/// Largest weight tolerance: ±100 % (a weight may drop to 0, never below).
pub const MAX_WEIGHT: f64 = 1.0;
/// Radius tolerances are below ±100 % (the sphere keeps a positive radius).
pub const MAX_RADIUS: f64 = 1.0;

/// A tolerance that cannot be.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ToleranceError {
    /// Negative or not a number.
    #[error("the {quantity} tolerance must be a finite number >= 0, found {value}")]
    Invalid {
        /// Which quantity.
        quantity: &'static str,
        /// The value found.
        value: f64,
    },
    /// Beyond what the quantity allows ([`MAX_ANGLE`], [`MAX_WEIGHT`], [`MAX_RADIUS`]).
    #[error("the {quantity} tolerance must be at most {max}, found {value}")]
    TooLarge {
        /// Which quantity.
        quantity: &'static str,
        /// The largest allowed (radians for angles).
        max: f64,
        /// The value found.
        value: f64,
    },
    /// Common mode with contacts of different bounds.
    #[error("common-mode tolerances share one deviation, so every contact needs the same bounds (contact {0} differs)")]
    CommonDiffers(usize),
}

/// ± bounds of one contact: angles in radians, the weight relative.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Bounds {
    values: [f64; 4],
}

fn check(quantity: Quantity, value: f64) -> Result<f64, ToleranceError> {
    let name = quantity.name();
    if !(value.is_finite() && value >= 0.0) {
        return Err(ToleranceError::Invalid { quantity: name, value });
    }
    let max = match quantity {
        q if q.is_angle() => MAX_ANGLE,
        Quantity::Weight => MAX_WEIGHT,
        _ => MAX_RADIUS,
    };
    let too_large = if quantity == Quantity::Radius { value >= max } else { value > max };
    if too_large {
        return Err(ToleranceError::TooLarge { quantity: name, max, value });
    }
    Ok(value)
}

impl Bounds {
    /// Bounds ±azimuth, ±elevation, ±tilt (radians, each ≤ [`MAX_ANGLE`]) and ±weight
    /// (relative, ≤ [`MAX_WEIGHT`]); every one finite and ≥ 0.
    pub fn new(azimuth: f64, elevation: f64, tilt: f64, weight: f64) -> Result<Self, ToleranceError> {
        let mut values = [azimuth, elevation, tilt, weight];
        for (v, q) in values.iter_mut().zip(Quantity::CONTACT) {
            *v = check(q, *v)?;
        }
        Ok(Bounds { values })
    }

    /// The bound of one contact quantity (0 for [`Quantity::Radius`], which is not per contact).
    pub fn get(&self, quantity: Quantity) -> f64 {
        Quantity::CONTACT.iter().position(|q| *q == quantity).map_or(0.0, |k| self.values[k])
    }
}

/// One direction of the box: a quantity of one contact, of every contact at once (common
/// mode), or the sphere radius; with its bound b (the box is [−b, b] along it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// The contact (0-based); `None` for every contact at once (common mode) or the radius.
    pub roller: Option<usize>,
    /// What deviates.
    pub quantity: Quantity,
    /// The bound b ≥ 0 (radians or relative).
    pub bound: f64,
}

/// The tolerance box of a layout: per-contact [`Bounds`], a radius bound, the distribution,
/// and whether one deviation is shared by every contact (common mode).
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances {
    rollers: Vec<Bounds>,
    radius: f64,
    distribution: Distribution,
    common: bool,
}

impl Tolerances {
    /// The box of a layout with `rollers.len()` contacts; `radius` relative (< [`MAX_RADIUS`]).
    /// Common mode needs the same bounds on every contact.
    pub fn new(
        rollers: Vec<Bounds>,
        radius: f64,
        distribution: Distribution,
        common: bool,
    ) -> Result<Self, ToleranceError> {
        let radius = check(Quantity::Radius, radius)?;
        if common && let Some(i) = rollers.iter().position(|b| *b != rollers[0]) {
            return Err(ToleranceError::CommonDiffers(i));
        }
        Ok(Tolerances { rollers, radius, distribution, common })
    }

    /// No tolerance at all on `count` contacts: every deviation is 0.
    pub fn zero(count: usize) -> Self {
        Tolerances {
            rollers: vec![Bounds::default(); count],
            radius: 0.0,
            distribution: Distribution::Uniform,
            common: false,
        }
    }

    /// Number of contacts.
    pub fn len(&self) -> usize {
        self.rollers.len()
    }

    /// True for a box of no contact.
    pub fn is_empty(&self) -> bool {
        self.rollers.is_empty()
    }

    /// The bounds of contact i.
    pub fn roller(&self, i: usize) -> Bounds {
        self.rollers.get(i).copied().unwrap_or_default()
    }

    /// The relative radius bound.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// How deviations are drawn.
    pub fn distribution(&self) -> Distribution {
        self.distribution
    }

    /// True when one deviation is shared by every contact.
    pub fn common(&self) -> bool {
        self.common
    }

    /// Every direction of the box, bound 0 included (the sensitivities): in common mode
    /// azimuth, elevation, tilt, weight of every contact at once; otherwise those four of
    /// each contact in turn; then the radius.
    pub fn axes(&self) -> Vec<Axis> {
        let mut out = Vec::new();
        if self.common {
            let b = self.roller(0);
            out.extend(Quantity::CONTACT.map(|q| Axis { roller: None, quantity: q, bound: b.get(q) }));
        } else {
            for (i, b) in self.rollers.iter().enumerate() {
                out.extend(Quantity::CONTACT.map(|q| Axis { roller: Some(i), quantity: q, bound: b.get(q) }));
            }
        }
        out.push(Axis { roller: None, quantity: Quantity::Radius, bound: self.radius });
        out
    }

    /// The directions that deviate (bound > 0): the dimensions of the box.
    pub fn free_axes(&self) -> Vec<Axis> {
        self.axes().into_iter().filter(|a| a.bound > 0.0).collect()
    }

    /// The largest elevation bound of contact i (the holding margin it needs).
    pub fn elevation(&self, i: usize) -> f64 {
        self.roller(i).get(Quantity::Elevation)
    }
}
