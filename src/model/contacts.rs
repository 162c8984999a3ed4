//! The prepared contacts, and the one place that knows what each contact kind transmits
//! (docs/models.md, "Contact kinds"): Π_i keeps the frictional part of a tangent slip,
//! all of it for a roller, the drive part along e_i for an omniwheel, nothing for a support.
//! Every model asks these methods instead of matching on the kind.

use nalgebra::{Matrix3, Vector3};

use crate::geometry::{ContactFrame, ContactKind, Roller, frames};

impl ContactKind {
    /// True when friction acts along the roller's surface direction e_i, so that a roller
    /// speed acts on the sphere: rollers and omniwheels.
    pub fn carries_drive(self) -> bool {
        self != ContactKind::Support
    }

    /// True when friction also acts along the axis η_i (sideways): constraint rollers only.
    pub fn carries_lateral(self) -> bool {
        self == ContactKind::Roller
    }
}

/// One contact prepared for fast evaluation: its frame, kind, weight and point q = r q̂.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    /// Contact frame (q̂, X, Y, η, e).
    pub frame: ContactFrame,
    /// Which directions carry friction.
    pub kind: ContactKind,
    /// c_i = μ_i N_i.
    pub weight: f64,
    /// q_i = r q̂_i.
    pub point: Vector3<f64>,
}

impl Contact {
    /// The contact of `roller`, whose frame is `frame` ([`Roller::frame`] or
    /// [`crate::geometry::frames`]), on a sphere of radius `radius`.
    #[inline]
    pub fn new(roller: &Roller, frame: ContactFrame, radius: f64) -> Self {
        Contact { frame, kind: roller.kind, weight: roller.weight, point: frame.normal * radius }
    }

    /// True when a roller speed acts on the sphere through this contact (not a support).
    /// Such a contact can slip, and its slip is counted in the metrics.
    #[inline]
    pub fn is_driven(&self) -> bool {
        self.kind.carries_drive()
    }

    /// True when the contact has sideways (lateral) friction: a constraint roller.
    #[inline]
    pub fn has_lateral(&self) -> bool {
        self.kind.carries_lateral()
    }

    /// True when the contact exerts friction on the sphere: driven and of weight > 0.
    #[inline]
    pub fn is_frictional(&self) -> bool {
        self.is_driven() && self.weight > 0.0
    }

    /// Π_i ζ_i with ζ_i = ω × q_i − v_i e_i (docs/conventions.md): the frictional part of the
    /// slip. An omniwheel keeps the drive part ⟨ω × q, e⟩ − v = −r⟨η, ω⟩ − v along e.
    #[inline]
    pub fn slip(&self, omega: &Vector3<f64>, speed: f64) -> Vector3<f64> {
        let e = &self.frame.surface;
        match self.kind {
            ContactKind::Roller => omega.cross(&self.point) - e * speed,
            ContactKind::Omni => e * (omega.cross(&self.point).dot(e) - speed),
            ContactKind::Support => Vector3::zeros(),
        }
    }

    /// Π_i applied to a linear map into the tangent plane (columns are slips).
    pub fn frictional_map(&self, full: &Matrix3<f64>) -> Matrix3<f64> {
        let e = &self.frame.surface;
        match self.kind {
            ContactKind::Roller => *full,
            ContactKind::Omni => e * (e.transpose() * full),
            ContactKind::Support => Matrix3::zeros(),
        }
    }

    /// The direction e_i of the lateral slip row r⟨e_i, ω⟩, for a constraint roller.
    #[inline]
    pub fn lateral_direction(&self) -> Option<Vector3<f64>> {
        self.has_lateral().then_some(self.frame.surface)
    }
}

/// The contacts of `rollers` on a sphere of radius `radius`, in order, with the frames of
/// [`frames`].
pub fn contacts_of(radius: f64, rollers: &[Roller]) -> impl Iterator<Item = Contact> + '_ {
    rollers.iter().zip(frames(rollers)).map(move |(roller, f)| Contact::new(roller, f, radius))
}

/// D = Σ c_i η_i η_iᵀ over the driven contacts and E = Σ c_i e_i e_iᵀ over the constraint
/// rollers (G / r² = D + E, docs/models.md, "Least squares"), summed in layout order.
/// Each is symmetric: only its six entries are summed, each term (v_j v_k) c_i.
pub fn grams(contacts: &[Contact]) -> (Matrix3<f64>, Matrix3<f64>) {
    let mut sums = Grams::default();
    for c in contacts {
        sums.add(c.kind, c.weight, &c.frame);
    }
    sums.matrices()
}

/// The running sums of [`grams`], contact by contact.
#[derive(Debug, Clone, Copy, Default)]
pub struct Grams {
    drive: [f64; 6],
    lateral: [f64; 6],
}

impl Grams {
    /// Adds a contact of kind `kind`, weight c_i and frame `frame` (η_i, e_i): c_i η_i η_iᵀ to D
    /// if it is driven, c_i e_i e_iᵀ to E if it is a constraint roller.
    #[inline]
    pub fn add(&mut self, kind: ContactKind, weight: f64, frame: &ContactFrame) {
        let add = |acc: &mut [f64; 6], v: &Vector3<f64>| {
            let terms = [v.x * v.x, v.x * v.y, v.x * v.z, v.y * v.y, v.y * v.z, v.z * v.z];
            acc.iter_mut().zip(terms).for_each(|(a, t)| *a += t * weight);
        };
        if kind.carries_drive() {
            add(&mut self.drive, &frame.axis);
        }
        if kind.carries_lateral() {
            add(&mut self.lateral, &frame.surface);
        }
    }

    /// (D, E) as full matrices.
    #[inline]
    pub fn matrices(&self) -> (Matrix3<f64>, Matrix3<f64>) {
        let full = |g: [f64; 6]| Matrix3::new(g[0], g[1], g[2], g[1], g[3], g[4], g[2], g[4], g[5]);
        (full(self.drive), full(self.lateral))
    }
}
