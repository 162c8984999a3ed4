//! Contact geometry, the ground floor: where each contact touches the sphere, how its axis
//! lies, what kind it is, and the angle helpers (docs/conventions.md).

use nalgebra::{Vector2, Vector3};

use crate::names::keywords;

keywords! {
    /// Which tangent directions of a contact carry friction (docs/models.md, "Contact kinds";
    /// what each kind transmits is written once, in `model::contacts`).
    pub enum ContactKind {
        /// Constraint roller (the paper's): friction along e_i (drive) and along η_i (lateral).
        Roller => "roller",
        /// Omniwheel: friction along e_i only; its passive rollers take up the lateral part.
        Omni => "omni",
        /// Passive support (ball transfer unit): carries load, no friction, never slips.
        Support => "support",
    }
}

/// One contact of the layout, angles in radians (files and CLI use degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roller {
    /// θ1: angle of the contact point around z, from +x, counter-clockwise.
    pub azimuth: f64,
    /// θ2: the holding angle above the equator (positive = upper hemisphere).
    pub elevation: f64,
    /// ψ: rotation of the roller axis in the tangent plane, from X_i towards Y_i.
    pub tilt: f64,
    /// Which tangent directions carry friction.
    pub kind: ContactKind,
    /// c_i = μ_i N_i, the friction weight of the contact (≥ 0).
    pub weight: f64,
}

impl Roller {
    /// A constraint roller of weight 1 at the given angles (radians).
    pub fn new(azimuth: f64, elevation: f64, tilt: f64) -> Self {
        Roller { azimuth, elevation, tilt, kind: ContactKind::Roller, weight: 1.0 }
    }

    /// The same contact with another kind.
    pub fn with_kind(self, kind: ContactKind) -> Self {
        Roller { kind, ..self }
    }

    /// The same contact with another weight c_i.
    pub fn with_weight(self, weight: f64) -> Self {
        Roller { weight, ..self }
    }

    /// The contact's orthonormal frame {q̂, X, Y} and its axis η and surface direction e.
    pub fn frame(&self) -> ContactFrame {
        ContactFrame::new(self.azimuth, self.elevation, self.tilt)
    }
}

/// The local frame of one contact (paper eqs. 5-7), all unit vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactFrame {
    /// q̂ = [cos θ2 cos θ1, cos θ2 sin θ1, sin θ2] (eq. 5); the contact point is q = r q̂.
    pub normal: Vector3<f64>,
    /// X = [−sin θ1, cos θ1, 0], tangent "east" (eq. 6).
    pub east: Vector3<f64>,
    /// Y = [−sin θ2 cos θ1, −sin θ2 sin θ1, cos θ2], tangent "north" (eq. 6).
    pub north: Vector3<f64>,
    /// η = X cos ψ + Y sin ψ, the roller axis (eq. 7).
    pub axis: Vector3<f64>,
    /// e = q̂ × η, the direction the roller surface moves at q for positive speed.
    pub surface: Vector3<f64>,
}

impl ContactFrame {
    /// Builds the frame from θ1, θ2, ψ in radians (eqs. 5-7). Sines and cosines come from
    /// `libm::sincos` (FreeBSD msun, < 1 ulp), faster here than the system's `sin_cos`.
    pub fn new(azimuth: f64, elevation: f64, tilt: f64) -> Self {
        ContactFrame::of_sines(libm::sincos(azimuth), libm::sincos(elevation), libm::sincos(tilt))
    }

    /// The frame from (sin, cos) of θ1, θ2 and ψ (eqs. 5-7).
    #[inline]
    pub fn of_sines((s1, c1): (f64, f64), (s2, c2): (f64, f64), (sp, cp): (f64, f64)) -> Self {
        let normal = Vector3::new(c2 * c1, c2 * s1, s2);
        let east = Vector3::new(-s1, c1, 0.0);
        let north = Vector3::new(-s2 * c1, -s2 * s1, c2);
        let axis = east * cp + north * sp;
        let surface = normal.cross(&axis);
        ContactFrame { normal, east, north, axis, surface }
    }
}

/// The frames of `rollers`, in order, each [`Roller::frame`] bit for bit; the sine and cosine
/// of an elevation θ2 or tilt ψ equal to the previous contact's are reused (symmetric layouts
/// share both), so N contacts of one ring cost N + 2 `sin_cos` instead of 3N.
pub fn frames(rollers: &[Roller]) -> impl Iterator<Item = ContactFrame> + '_ {
    let mut elevation = SharedSinCos::default();
    let mut tilt = SharedSinCos::default();
    rollers.iter().map(
        #[inline(always)]
        move |r| ContactFrame::of_sines(libm::sincos(r.azimuth), elevation.of(r.elevation), tilt.of(r.tilt)),
    )
}

/// The last angle whose sine and cosine were taken, and those.
#[derive(Default)]
struct SharedSinCos {
    last: Option<(u64, (f64, f64))>,
}

impl SharedSinCos {
    /// (sin x, cos x), taken again only when x differs (bitwise) from the last angle.
    #[inline]
    fn of(&mut self, x: f64) -> (f64, f64) {
        match self.last {
            Some((bits, sc)) if bits == x.to_bits() => sc,
            _ => self.last.insert((x.to_bits(), libm::sincos(x))).1,
        }
    }
}

/// Radians to degrees as reported in files and JSON, rounded to 1e-9° so that the angles
/// a user wrote come back as written (10, not 10.000000000000002).
pub fn reported_degrees(radians: f64) -> f64 {
    let d = (radians.to_degrees() * 1e9).round() / 1e9;
    d + 0.0
}

/// The travel velocity V = r (ω_y, −ω_x) of a sphere of radius r turning at ω (paper eq. 16):
/// the velocity of its centre rolling on the floor, in the floor's x–y plane (m/s).
pub fn travel_velocity(radius: f64, omega: &Vector3<f64>) -> Vector2<f64> {
    Vector2::new(omega.y, -omega.x) * radius
}

/// An angle in degrees brought into [0, 360) (−0 and 360 − ε round to 0).
pub fn degrees_in_circle(deg: f64) -> f64 {
    let d = deg.rem_euclid(360.0);
    if d >= 360.0 - 1e-9 { 0.0 } else { d + 0.0 }
}

/// The great-circle angle (radians, in [0, π]) between two unit vectors, accurate for small
/// and for nearly opposite angles (atan2 of sine and cosine).
pub fn great_circle_angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// A sphere of radius r and the contacts that hold and drive it.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Sphere radius r in metres (> 0).
    pub radius: f64,
    /// The contacts, in the order their roller speeds are given.
    pub rollers: Vec<Roller>,
}

impl Layout {
    /// A layout from a radius and its contacts.
    pub fn new(radius: f64, rollers: Vec<Roller>) -> Self {
        Layout { radius, rollers }
    }

    /// N-fold rotational symmetry: azimuths θ1 + 2πj/N, j = 0..N, every other angle shared.
    pub fn symmetric(radius: f64, count: usize, first: Roller) -> Self {
        Layout { radius, rollers: symmetric_rollers(count, first).collect() }
    }

    /// Number of contacts N.
    pub fn len(&self) -> usize {
        self.rollers.len()
    }

    /// True when the layout has no contact.
    pub fn is_empty(&self) -> bool {
        self.rollers.is_empty()
    }

    /// The same layout turned by `angle` (radians) about z: every azimuth shifted.
    pub fn rotated_about_z(&self, angle: f64) -> Self {
        let rollers = self.rollers.iter().map(|r| Roller { azimuth: r.azimuth + angle, ..*r }).collect();
        Layout { radius: self.radius, rollers }
    }

    /// The same layout with every angle as files and JSON report it ([`reported_degrees`],
    /// 1e-9°): a layout written out and read back is this one, bit for bit.
    pub fn as_reported(&self) -> Self {
        let round = |x: f64| reported_degrees(x).to_radians();
        let rollers = self
            .rollers
            .iter()
            .map(|r| Roller { azimuth: round(r.azimuth), elevation: round(r.elevation), tilt: round(r.tilt), ..*r })
            .collect();
        Layout { radius: self.radius, rollers }
    }

    /// Smallest great-circle angle (radians) between two contact points, `None` for N < 2.
    pub fn min_separation(&self) -> Option<f64> {
        self.separations().reduce(f64::min)
    }

    /// The great-circle angle (radians) of every pair of contact points, i < j.
    pub fn separations(&self) -> impl Iterator<Item = f64> + '_ {
        let normals: Vec<_> = self.rollers.iter().map(|r| r.frame().normal).collect();
        let n = normals.len();
        (0..n)
            .flat_map(move |i| (i + 1..n).map(move |j| (i, j)))
            .map(move |(i, j)| great_circle_angle(&normals[i], &normals[j]))
    }
}

/// The contacts of N-fold rotational symmetry: azimuths θ1 + 2πj/N, j = 0..N, every other
/// angle shared with `first`.
pub fn symmetric_rollers(count: usize, first: Roller) -> impl Iterator<Item = Roller> {
    let step = std::f64::consts::TAU / count as f64;
    (0..count).map(move |j| Roller { azimuth: first.azimuth + step * j as f64, ..first })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_right_handed() {
        let f = ContactFrame::new(0.7, -0.3, 1.1);
        for v in [f.normal, f.east, f.north, f.axis, f.surface] {
            assert!((v.norm() - 1.0).abs() < 1e-15);
        }
        assert!(f.normal.dot(&f.axis).abs() < 1e-15);
        assert!(f.surface.dot(&f.axis).abs() < 1e-15);
        // X × Y = q̂: the tangent basis is right-handed about the outward normal.
        assert!((f.east.cross(&f.north) - f.normal).norm() < 1e-15);
    }

    #[test]
    fn zero_tilt_moves_the_surface_north() {
        // ψ = 0 ⇒ η = X and e = q̂ × X = Y.
        let f = ContactFrame::new(0.4, 0.5, 0.0);
        assert!((f.surface - f.north).norm() < 1e-15);
    }

    #[test]
    fn shared_frames_are_the_frames() {
        let mut rollers: Vec<Roller> = symmetric_rollers(5, Roller::new(0.3, 0.5, -0.2)).collect();
        rollers.push(Roller::new(1.0, -0.0, 0.0));
        rollers.push(Roller::new(1.0, 0.0, -0.0));
        rollers.push(Roller::new(2.0, 0.5, 0.1));
        let shared: Vec<ContactFrame> = frames(&rollers).collect();
        let one: Vec<ContactFrame> = rollers.iter().map(Roller::frame).collect();
        for (a, b) in shared.iter().zip(&one) {
            for (x, y) in [(a.normal, b.normal), (a.east, b.east), (a.north, b.north), (a.axis, b.axis)] {
                assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()), "{a:?} vs {b:?}");
            }
        }
    }

    #[test]
    fn separation_of_opposite_contacts_is_pi() {
        let l = Layout::symmetric(0.1, 2, Roller::new(0.0, 0.0, 0.0));
        assert!((l.min_separation().unwrap() - std::f64::consts::PI).abs() < 1e-12);
    }
}
