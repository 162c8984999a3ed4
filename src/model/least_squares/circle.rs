//! What the summary over every heading needs of the linear response (docs/models.md, "Every
//! heading at once"), built straight from K's ingredients without the 3×3 slip maps S_i.
//!
//! The slip of a driven contact lies in its tangent plane, spanned by the orthonormal e_i
//! (drive) and η_i (lateral), with ω = M ω_d and v_i = h_iᵀ ω_d:
//!
//!   d_i = ⟨e_i, ω × q_i⟩ − v_i = −r⟨η_i, M ω_d⟩ − h_iᵀ ω_d,   l_i = ⟨η_i, ω × q_i⟩ = r⟨e_i, M ω_d⟩
//!
//! (q̂ × e = −η, q̂ × η = e), so ‖Π_i ζ_i‖ = ‖(d_i, l_i)‖ with the rows g_d = −r Mᵀη_i − h_i and
//! g_l = r Mᵀe_i (0 for an omniwheel): two vectors per contact instead of a 3×3 map. Under
//! `exact` with D of rank 3, M = K H = G⁺ D (I + D⁻¹E) = G⁻¹(D + E) = I exactly, so
//! g_d = r E D⁻¹ η_i (0 at weight 0) and g_l = r e_i, and nothing of K is needed; this is
//! taken where D is provably well conditioned, so that M as computed from K would be I to
//! rounding too.

use nalgebra::{Matrix3, Vector3};

use super::linear::{fold_spin, miss_of, spin_scale};
use super::{Contact, Kinematics, speed_row};
use crate::geometry::{ContactFrame, ContactKind, Roller};
use crate::linalg::well_conditioned;
use crate::model::DrivePolicy;
use crate::model::contacts::Grams;

/// The linear response of a layout restricted to the slips' rows and ω's map (see the module
/// docs); rebuilt in place without heap allocation once it has held as many contacts.
#[derive(Debug, Clone)]
pub struct CircleResponse {
    radius: f64,
    /// (g_d, g_l) of each slipping contact (not a support), P folded in: d_i = ⟨g_d, ω_d⟩,
    /// l_i = ⟨g_l, ω_d⟩.
    rows: Vec<[Vector3<f64>; 2]>,
    /// The weight c_i of each slipping contact.
    weights: Vec<f64>,
    /// h_i of each slipping contact, P folded in: v_i = ⟨h_i, ω_d⟩.
    speeds: Vec<Vector3<f64>>,
    /// M P: ω = M P ω_d.
    omega: Matrix3<f64>,
    /// P (the identity unless the spin is free).
    target: Matrix3<f64>,
    free_spin: bool,
    /// (M − I) P under `exact`.
    miss: Option<Matrix3<f64>>,
}

impl CircleResponse {
    /// The rows and M of `kin` under `drive`, with the spin chosen as
    /// [`super::LinearResponse::new`] chooses it under `free_spin`.
    pub fn new(kin: &Kinematics, drive: DrivePolicy, free_spin: bool) -> Self {
        let mut response = CircleResponse {
            radius: kin.radius(),
            rows: Vec::new(),
            weights: Vec::new(),
            speeds: Vec::new(),
            omega: Matrix3::identity(),
            target: Matrix3::identity(),
            free_spin,
            miss: None,
        };
        response.rebuild(kin, drive, free_spin);
        response
    }

    /// Makes this [`CircleResponse::new`]`(kin, drive, free_spin)` in place: by
    /// [`CircleResponse::rebuild_exact`] under `exact` where D is regular, else from K.
    pub fn rebuild(&mut self, kin: &Kinematics, drive: DrivePolicy, free_spin: bool) {
        if drive == DrivePolicy::Exact && self.rebuild_exact(kin.radius(), kin.contacts(), free_spin) {
            return;
        }
        let r = kin.radius();
        let correction = kin.correction(drive);
        // Each driven contact's speed row h once, kept in its drive slot until M is known
        // (supports have h = 0 and add nothing to M).
        self.rows.clear();
        self.weights.clear();
        self.speeds.clear();
        let mut omega = Matrix3::zeros();
        for (c, k) in kin.contacts().iter().zip(kin.columns()).filter(|(c, _)| c.is_driven()) {
            let h = speed_row(c, &correction, r);
            omega += k * h.transpose();
            self.rows.push([h, Vector3::zeros()]);
            self.weights.push(c.weight);
            self.speeds.push(h);
        }
        let mt = omega.transpose() * r;
        let driven = kin.contacts().iter().filter(|c| c.is_driven());
        for (g, c) in self.rows.iter_mut().zip(driven) {
            let lateral = if c.has_lateral() { mt * c.frame.surface } else { Vector3::zeros() };
            *g = [-(mt * c.frame.axis) - g[0], lateral];
        }
        let miss = (drive == DrivePolicy::Exact).then(|| omega - Matrix3::identity());
        self.finish(r, omega, miss, free_spin);
    }

    /// The response under `exact` of the contacts `contacts` on a sphere of radius `radius`,
    /// without K, where D is provably well conditioned ([`well_conditioned`]: M = I, see the
    /// module docs, and the speeds as computed reach ω_d to rounding); false, leaving this
    /// response undefined, otherwise (then [`CircleResponse::rebuild`] takes M = K H as
    /// computed, whose miss shows when the speeds cannot reach ω_d in floating point).
    pub fn rebuild_exact(&mut self, radius: f64, contacts: &[Contact], free_spin: bool) -> bool {
        self.rebuild_exact_of(radius, contacts.iter().map(|c| (c.kind, c.weight, c.frame)), free_spin)
    }

    /// [`CircleResponse::rebuild_exact`] of the contacts of `rollers` on a sphere of radius
    /// `radius`, whose frames are `frames` (in order: [`crate::geometry::frames`]), without
    /// building the [`Contact`]s: the same numbers.
    pub fn rebuild_exact_of_rollers(
        &mut self,
        radius: f64,
        rollers: &[Roller],
        frames: impl Iterator<Item = ContactFrame>,
        free_spin: bool,
    ) -> bool {
        self.rebuild_exact_of(radius, rollers.iter().zip(frames).map(|(r, f)| (r.kind, r.weight, f)), free_spin)
    }

    /// [`CircleResponse::rebuild_exact`] of the contacts given as (kind, weight c_i, frame), in
    /// one pass over them (D, E and, per slipping contact, η_i and g_l = r e_i) and one over the
    /// rows (see the module docs).
    #[inline(always)]
    fn rebuild_exact_of(&mut self, radius: f64, contacts: impl Iterator<Item = Part>, free_spin: bool) -> bool {
        let r = radius;
        let mut sums = Grams::default();
        self.rows.clear();
        self.weights.clear();
        self.speeds.clear();
        for (kind, weight, frame) in contacts {
            sums.add(kind, weight, &frame);
            if kind.carries_drive() {
                let lateral = if kind.carries_lateral() { frame.surface * r } else { Vector3::zeros() };
                self.rows.push([frame.axis, lateral]);
                self.weights.push(weight);
            }
        }
        let (drive_gram, lateral_gram) = sums.matrices();
        // The closed-form branch of the exact correction E D⁺ (`exact_correction` in K's module).
        let inverse = well_conditioned(&drive_gram).then(|| drive_gram.try_inverse()).flatten();
        let Some(inverse) = inverse else { return false };
        let correction = lateral_gram * inverse;
        // g_d = r C η_i (C = E D⁻¹; 0 at weight 0).
        for (g, &w) in self.rows.iter_mut().zip(&self.weights) {
            let axis = g[0];
            g[0] = if w == 0.0 { Vector3::zeros() } else { correction * axis * r };
            // h_i = −r (I + C) η_i = −r η_i − g_d.
            self.speeds.push(-axis * r - g[0]);
        }
        self.finish(r, Matrix3::identity(), Some(Matrix3::zeros()), free_spin);
        true
    }

    /// Stores M and the miss with the spin chosen under `free_spin` folded in.
    #[inline]
    fn finish(&mut self, r: f64, omega: Matrix3<f64>, miss: Option<Matrix3<f64>>, free_spin: bool) {
        self.radius = r;
        self.free_spin = free_spin;
        let weights = || self.weights.iter().copied();
        let slip_z = || {
            let sum = |j: usize| -> f64 {
                self.rows.iter().zip(weights()).map(|(g, w)| w * (g[0].z * g[0][j] + g[1].z * g[1][j])).sum()
            };
            [sum(0), sum(1), sum(2)]
        };
        (self.omega, self.target, self.miss) = fold_spin(omega, miss, free_spin, slip_z, || spin_scale(r, weights()));
        if free_spin {
            // ⟨g, P ω_d⟩ = ⟨Pᵀ g, ω_d⟩.
            let target = self.target;
            self.rows.iter_mut().flatten().for_each(|g| *g = target.transpose() * *g);
            self.speeds.iter_mut().for_each(|h| *h = target.transpose() * *h);
        }
    }

    /// Sphere radius r (m).
    #[inline]
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// (g_d, g_l) of each slipping contact: its drive and lateral slip are ⟨g_d, ω_d⟩ and
    /// ⟨g_l, ω_d⟩ (g_l = 0 for an omniwheel).
    #[inline]
    pub fn rows(&self) -> &[[Vector3<f64>; 2]] {
        &self.rows
    }

    /// h_i of each slipping contact (P folded in): its roller speed is ⟨h_i, ω_d⟩.
    #[inline]
    pub fn speed_rows(&self) -> &[Vector3<f64>] {
        &self.speeds
    }

    /// M P: ω = M P ω_d.
    #[inline]
    pub fn omega_map(&self) -> &Matrix3<f64> {
        &self.omega
    }

    /// (M − I) P under `exact`; `None` under `tangent`.
    #[inline]
    pub fn miss_map(&self) -> Option<&Matrix3<f64>> {
        self.miss.as_ref()
    }

    /// [`super::LinearResponse::miss`]: the miss ‖(M − I) P ω_d‖ when it is more than
    /// [`super::FEASIBILITY_TOL`] of ‖P ω_d‖; `None` when feasible or `tangent`.
    #[inline]
    pub fn miss(&self, omega_d: &Vector3<f64>) -> Option<Vector3<f64>> {
        let target = if self.free_spin { self.target * omega_d } else { *omega_d };
        miss_of(self.miss.as_ref()?, omega_d, &target)
    }
}

/// What the exact response reads of a contact: its kind, weight c_i and frame (η_i, e_i).
type Part = (ContactKind, f64, ContactFrame);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{ContactKind, Roller};
    use crate::model::LinearResponse;
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    /// n random contacts of every kind (weights 0 included; every axis level when `level`).
    fn random_rollers(rng: &mut StdRng, n: usize, level: bool) -> Vec<Roller> {
        (0..n)
            .map(|_| {
                let kind = [ContactKind::Roller, ContactKind::Roller, ContactKind::Omni, ContactKind::Support]
                    [rng.random_range(0..4)];
                let tilt = if level { 0.0 } else { rng.random_range(-1.2..1.2) };
                let weight = if rng.random_range(0..8) == 0 { 0.0 } else { rng.random_range(0.2..2.0) };
                Roller::new(rng.random_range(0.0..6.3), rng.random_range(-1.2..1.2), tilt)
                    .with_kind(kind)
                    .with_weight(weight)
            })
            .collect()
    }

    /// The rows give each contact's slip S_i P ω_d as e_i d_i + η_i l_i, and M P and
    /// (M − I) P are those of the linear response, on random layouts of every kind (weights 0
    /// included, D singular when every axis is level), both policies, with and without free spin.
    #[test]
    fn the_rows_are_the_linear_responses_slips() {
        let mut rng = StdRng::seed_from_u64(13);
        for case in 0..400 {
            let n = rng.random_range(1..=8);
            let level = case % 5 == 0;
            let rollers = random_rollers(&mut rng, n, level);
            let kin = Kinematics::of_rollers(0.1, &rollers);
            for drive in [DrivePolicy::Tangent, DrivePolicy::Exact] {
                // The free spin is ill-posed where no slip depends on it (Σ c_i ‖S_i z‖ ≈ 0).
                let fixed = LinearResponse::new(&kin, drive, false);
                let weighted = |m: &dyn Fn(&Matrix3<f64>) -> f64| -> f64 {
                    kin.contacts().iter().enumerate().map(|(i, c)| c.weight * m(fixed.slip_map(i))).sum()
                };
                let scale = weighted(&|s| s.norm_squared()) + 0.01 * n as f64;
                let spin_matters = weighted(&|s| (s * Vector3::z()).norm_squared()) > 1e-6 * scale;
                for free_spin in [false, true].into_iter().filter(|&f| !f || spin_matters) {
                    let linear = LinearResponse::new(&kin, drive, free_spin);
                    let circle = CircleResponse::new(&kin, drive, free_spin);
                    let label = format!("case {case}, {drive:?}, free spin {free_spin}");
                    let close = |a: &Matrix3<f64>, b: &Matrix3<f64>| (a - b).norm() <= 1e-9 * (1.0 + a.norm());
                    assert!(close(linear.omega_map(), circle.omega_map()), "{label}");
                    assert_eq!(linear.miss_map().is_some(), circle.miss_map().is_some(), "{label}");
                    if let (Some(a), Some(b)) = (linear.miss_map(), circle.miss_map()) {
                        assert!(close(a, b), "{label}");
                    }
                    assert_eq!(linear.slipping().len(), circle.rows().len(), "{label}");
                    let omega_d = Vector3::new(rng.random_range(-9.0..9.0), rng.random_range(-9.0..9.0), 2.0);
                    for (&i, [d, l]) in linear.slipping().iter().zip(circle.rows()) {
                        let f = &kin.contacts()[i].frame;
                        let want = linear.slip_map(i) * omega_d;
                        let got = f.surface * d.dot(&omega_d) + f.axis * l.dot(&omega_d);
                        let scale = 1.0 + linear.slip_map(i).norm() * omega_d.norm();
                        assert!((want - got).norm() <= 1e-9 * scale, "{label}, contact {i}: {want:?} vs {got:?}");
                    }
                }
            }
        }
    }

    /// The response from the rollers and their frames is the one from K's contacts, bit for
    /// bit, on random layouts of every kind (weights 0 included), with and without free spin;
    /// both refuse the same layouts (D singular when every axis is level).
    #[test]
    fn the_rollers_give_the_contacts_response() {
        let mut rng = StdRng::seed_from_u64(29);
        let bits = |m: &Matrix3<f64>| m.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let (mut exact, mut refused) = (0, 0);
        for case in 0..400 {
            let n = rng.random_range(1..=8);
            let level = case % 7 == 0;
            let rollers = random_rollers(&mut rng, n, level);
            let kin = Kinematics::of_rollers(0.1, &rollers);
            for free_spin in [false, true] {
                let mut from_contacts = CircleResponse::new(&kin, DrivePolicy::Tangent, false);
                let mut from_rollers = from_contacts.clone();
                let want = from_contacts.rebuild_exact(0.1, kin.contacts(), free_spin);
                let got =
                    from_rollers.rebuild_exact_of_rollers(0.1, &rollers, crate::geometry::frames(&rollers), free_spin);
                assert_eq!(want, got, "case {case}");
                if !want {
                    refused += 1;
                    continue;
                }
                exact += 1;
                assert_eq!(bits(from_contacts.omega_map()), bits(from_rollers.omega_map()), "case {case}");
                assert_eq!(bits(&from_contacts.target), bits(&from_rollers.target), "case {case}");
                let rows = |r: &CircleResponse| {
                    r.rows().iter().flatten().flat_map(|v| v.iter().map(|x| x.to_bits())).collect::<Vec<_>>()
                };
                assert_eq!(rows(&from_contacts), rows(&from_rollers), "case {case}");
            }
        }
        assert!(exact > 200 && refused > 20, "{exact} {refused}");
    }
}
