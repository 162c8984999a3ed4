//! The paper's least-squares (viscous) slip law (docs/models.md, "Least squares"; paper
//! eqs. 8-15), and the prepared layout every law works on.
//!
//! ω = argmin Σ c_i ‖Π_i ζ_i‖² has the closed form ω = K v with the 3×N layout matrix
//! K = −r G⁺ [c_1 η_1 … c_N η_N], G = Σ c_i r² (η_i η_iᵀ + e_i e_iᵀ) (omni: η_i η_iᵀ only).
//! K depends on the layout alone, so it is built once and every command is a product.
//! The exact inverse is v_i = −r⟨η_i, (I + D⁺E) ω_d⟩ (docs/models.md, "Drive policies"), and
//! under either drive policy every speed, ω and slip is linear in ω_d ([`LinearResponse`]).

mod circle;
mod linear;
pub mod speed_ratio;
pub mod spin;

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

pub use circle::CircleResponse;
pub use linear::{FEASIBILITY_TOL, LinearResponse};

use super::contacts::{contacts_of, grams};
use super::{Contact, DrivePolicy, Forward, Hold, Infeasibility, SlipLaw, SolveFailure};
use crate::geometry::{Layout, Roller};
use crate::inline::{Directions, PerContact, Rows};
use crate::linalg::{self, Svd, gram_pseudo_inverse_of, well_conditioned};

/// A layout prepared for the slip laws: its contacts, the layout matrix K and what the
/// stacked least-squares system says about the layout (rank, undetermined directions).
#[derive(Debug, Clone)]
pub struct Kinematics {
    radius: f64,
    contacts: Vec<Contact>,
    /// Column i of K: the ω produced by unit speed of roller i.
    columns: Vec<Vector3<f64>>,
    /// Directions of ω on which no contact exerts friction torque (null space of A).
    undetermined: Directions,
    /// G / r² = AᵀA of the stacked system, D + E.
    gram: Matrix3<f64>,
    /// D = Σ c_i η_i η_iᵀ over the driven contacts.
    drive_gram: Matrix3<f64>,
    /// E = Σ c_i e_i e_iᵀ over the constraint rollers.
    lateral_gram: Matrix3<f64>,
    /// The singular values of A (/ r) and its row count, where the SVD was taken.
    stacked: Option<([f64; 3], usize)>,
}

impl Kinematics {
    /// Builds K from the weighted, projected stacked system (docs/models.md, "Least
    /// squares"): per contact the rows √c_i Π_i of ζ_i in ω, −√c_i η_iᵀ (drive, driven
    /// contacts) and √c_i e_iᵀ (lateral, rollers), all / r; the right-hand side of the drive
    /// row is √c_i v_i / r. Then ω = A⁺ b, K_i = (√c_i / r) A⁺ e_(drive row of i), by a thin
    /// SVD with the library's rank rule. Where G = AᵀA is provably well conditioned the
    /// closed form K = −r G⁻¹ [c_i η_i] is as accurate and is taken instead.
    pub fn new(layout: &Layout) -> Self {
        Kinematics::of_rollers(layout.radius, &layout.rollers)
    }

    /// [`Kinematics::new`] of the rollers of a layout on a sphere of radius `radius`.
    pub fn of_rollers(radius: f64, rollers: &[Roller]) -> Self {
        let mut kin = Kinematics {
            radius,
            contacts: Vec::new(),
            columns: Vec::new(),
            undetermined: Directions::new(),
            gram: Matrix3::zeros(),
            drive_gram: Matrix3::zeros(),
            lateral_gram: Matrix3::zeros(),
            stacked: None,
        };
        kin.rebuild(radius, rollers);
        kin
    }

    /// Makes this [`Kinematics::of_rollers`]`(radius, rollers)` in place, reusing its storage
    /// (the design loop keeps one per thread): no heap allocation once it has held as many
    /// contacts, for up to `INLINE_CONTACTS` (8) contacts (beyond, the SVD's
    /// stack of rows goes to the heap).
    pub fn rebuild(&mut self, radius: f64, rollers: &[Roller]) {
        let r = radius;
        let Kinematics { contacts, columns, undetermined, gram, drive_gram, lateral_gram, stacked, .. } = self;
        self.radius = r;
        contacts.clear();
        contacts.extend(contacts_of(r, rollers));
        (*drive_gram, *lateral_gram) = grams(contacts);
        *gram = *drive_gram + *lateral_gram;
        columns.clear();
        undetermined.clear();
        *stacked = None;
        if well_conditioned(gram)
            && let Some(inv) = gram.try_inverse()
        {
            let column =
                |c: &Contact| if c.is_driven() { inv * c.frame.axis * (-c.weight / r) } else { Vector3::zeros() };
            columns.extend(contacts.iter().map(column));
            return;
        }
        let (rows, drive_rows) = stacked_rows(contacts);
        let svd = Svd::of_rows(&rows);
        let column = |(c, row): (&Contact, &Option<usize>)| match row {
            Some(k) => svd.pseudo_inverse_column(*k) * (c.weight.sqrt() / r),
            None => Vector3::zeros(),
        };
        columns.extend(contacts.iter().zip(&drive_rows).map(column));
        *stacked = Some((svd.sigma, rows.len()));
        undetermined.extend(svd.null_space());
    }

    /// Sphere radius r.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The prepared contacts, in layout order.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The contacts that carry friction (not supports, weight > 0), with their indices.
    pub fn frictional(&self) -> impl Iterator<Item = (usize, &Contact)> {
        self.contacts.iter().enumerate().filter(|(_, c)| c.is_frictional())
    }

    /// Number of contacts N.
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// True for a layout without contacts.
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }

    /// The columns of K (3×N).
    pub fn columns(&self) -> &[Vector3<f64>] {
        &self.columns
    }

    /// ω = K v, the least-squares (minimum-norm if G is singular) angular velocity.
    #[inline]
    pub fn omega(&self, speeds: &[f64]) -> Vector3<f64> {
        debug_assert_eq!(speeds.len(), self.columns.len());
        self.columns.iter().zip(speeds).fold(Vector3::zeros(), |acc, (k, v)| acc + k * *v)
    }

    /// ω = K v and the slips Π_i ζ_i, ζ_i = ω × q_i − v_i e_i, of many rows of roller speeds
    /// at once, in flat row-major buffers: `speeds` holds rows of N speeds, `omega` receives
    /// 3 numbers per row and `slips` 3N (contact by contact). Blocks of rows run in parallel
    /// (rayon); each row's numbers do not depend on the others or on the thread. Panics when
    /// the lengths disagree.
    pub fn forward_rows(&self, speeds: &[f64], omega: &mut [f64], slips: &mut [f64]) {
        const BLOCK: usize = 4096;
        let n = self.contacts.len();
        let rows = omega.len() / 3;
        assert!(
            speeds.len() == rows * n && omega.len() == rows * 3 && slips.len() == rows * n * 3,
            "forward_rows: {} speeds, {} omega and {} slip numbers for {n} contacts",
            speeds.len(),
            omega.len(),
            slips.len()
        );
        if n == 0 {
            omega.fill(0.0);
            return;
        }
        omega
            .par_chunks_mut(3 * BLOCK)
            .zip(slips.par_chunks_mut(3 * n * BLOCK))
            .zip(speeds.par_chunks(n * BLOCK))
            .for_each(|((w, s), v)| self.forward_block(v, w, s));
    }

    fn forward_block(&self, speeds: &[f64], omega: &mut [f64], slips: &mut [f64]) {
        let n = self.contacts.len();
        for ((v, w_out), s_out) in
            speeds.chunks_exact(n).zip(omega.chunks_exact_mut(3)).zip(slips.chunks_exact_mut(3 * n))
        {
            let w = self.omega(v);
            w_out.copy_from_slice(w.as_slice());
            for ((c, &vi), s) in self.contacts.iter().zip(v).zip(s_out.chunks_exact_mut(3)) {
                s.copy_from_slice(c.slip(&w, vi).as_slice());
            }
        }
    }

    /// Unit directions along which ω is not fixed by the contacts (empty when G is regular).
    pub fn undetermined_directions(&self) -> &[Vector3<f64>] {
        &self.undetermined
    }

    /// True when ω_d has a part along a direction no contact's friction acts on.
    pub fn out_of_range(&self, omega_d: &Vector3<f64>) -> bool {
        let outside: f64 = self.undetermined.iter().map(|u| u.dot(omega_d).abs()).sum();
        outside > 1e-9 * omega_d.norm().max(f64::MIN_POSITIVE)
    }

    /// Singular values of K, largest first ([`linalg::singular_values`] of its columns).
    pub fn singular_values(&self) -> [f64; 3] {
        linalg::singular_values(&self.columns)
    }

    /// Rank of K (how many independent ω directions the roller speeds produce, by the
    /// library's rank rule, [`linalg::rank_cutoff`]) and σ_max / σ_min over its non-zero
    /// singular values (1 = isotropic; `None` if K = 0).
    pub fn rank_and_condition(&self) -> (usize, Option<f64>) {
        let s = self.singular_values();
        let rank = linalg::rank(&s, self.columns.len());
        (rank, (rank > 0).then(|| s[0] / s[rank - 1]))
    }

    /// σ_max / σ_min of the stacked least-squares system A (`None` when A has rank < 3 or no
    /// rows): how close the layout is to leaving a direction of ω undetermined.
    pub fn stacked_condition(&self) -> Option<f64> {
        let sigma = match self.stacked {
            Some((sigma, rows)) => (linalg::rank(&sigma, rows) == 3).then_some(sigma)?,
            None => {
                let l = self.gram.symmetric_eigenvalues();
                [l.max().max(0.0).sqrt(), 0.0, l.min().max(0.0).sqrt()]
            }
        };
        (sigma[2] > 0.0).then(|| sigma[0] / sigma[2])
    }

    /// Rank of K.
    pub fn rank(&self) -> usize {
        self.rank_and_condition().0
    }

    /// Condition number of K over its non-zero singular values.
    pub fn condition(&self) -> Option<f64> {
        self.rank_and_condition().1
    }

    /// The rows h_i of the linear policy v = H ω_d: `tangent` has h_i = −r η_i, `exact`
    /// h_i = −r (I + E D⁺) η_i (the least-squares inverse); 0 for supports, which have no drive.
    pub fn speed_rows(&self, drive: DrivePolicy) -> Vec<Vector3<f64>> {
        let mut rows = Vec::with_capacity(self.contacts.len());
        self.speed_rows_into(drive, &mut rows);
        rows
    }

    /// [`Kinematics::speed_rows`] written into `rows` (cleared first).
    pub fn speed_rows_into(&self, drive: DrivePolicy, rows: &mut Vec<Vector3<f64>>) {
        let correction = self.correction(drive);
        rows.clear();
        rows.extend(self.contacts.iter().map(|c| speed_row(c, &correction, self.radius)));
    }

    /// The policy's correction of the tangent speeds: E D⁺ under `exact`, 0 under `tangent`.
    fn correction(&self, drive: DrivePolicy) -> Matrix3<f64> {
        match drive {
            DrivePolicy::Tangent => Matrix3::zeros(),
            DrivePolicy::Exact => exact_correction(&self.contacts, &self.drive_gram, &self.lateral_gram).0,
        }
    }

    /// The `tangent` speeds v_i = −r⟨η_i, ω_d⟩ for one rotation (0 for supports).
    pub fn tangent_speeds(&self, omega_d: &Vector3<f64>) -> Vec<f64> {
        self.speed_rows(DrivePolicy::Tangent).iter().map(|h| h.dot(omega_d)).collect()
    }
}

/// E D⁺ (symmetric factors, so (D⁺E)ᵀ) with D = Σ c_i η_i η_iᵀ (driven contacts) and
/// E = Σ c_i e_i e_iᵀ (rollers) ([`grams`] of `contacts`): the change of the tangent speeds
/// that makes the drive torques balance the lateral friction of the rollers at ω = ω_d. D⁺
/// is the closed-form inverse where D is well conditioned, else it comes from the stack of
/// rows √c_i η_iᵀ under the library's rank rule. Also says whether D⁺ = D⁻¹ (no null space).
fn exact_correction(
    contacts: &[Contact],
    drive_gram: &Matrix3<f64>,
    lateral_gram: &Matrix3<f64>,
) -> (Matrix3<f64>, bool) {
    let svd = || {
        let drive = contacts.iter().filter(|c| c.is_driven()).map(|c| c.frame.axis * c.weight.sqrt());
        Svd::of_rows(&drive.collect::<Rows>())
    };
    let (inverse, null) = gram_pseudo_inverse_of(drive_gram, svd);
    (lateral_gram * inverse, null.is_empty())
}

/// Row h_i of the linear policy v = H ω_d with the policy's correction C (0 for `tangent`,
/// E D⁺ for `exact`): −r (I + C) η_i, −r η_i for a contact of weight 0, 0 for a support.
#[inline]
fn speed_row(c: &Contact, correction: &Matrix3<f64>, r: f64) -> Vector3<f64> {
    match () {
        _ if !c.is_driven() => Vector3::zeros(),
        _ if c.weight == 0.0 => -c.frame.axis * r,
        _ => -(c.frame.axis + correction * c.frame.axis) * r,
    }
}

/// The rows of the stacked system A / r (docs/models.md, "Least squares"), and for each contact
/// the index of its drive row (`None` for supports).
fn stacked_rows(contacts: &[Contact]) -> (Rows, PerContact<Option<usize>>) {
    let mut rows = Rows::new();
    let mut drive = PerContact::new();
    for c in contacts {
        let w = c.weight.sqrt();
        drive.push(c.is_driven().then(|| {
            rows.push(-c.frame.axis * w);
            rows.len() - 1
        }));
        if let Some(e) = c.lateral_direction() {
            rows.push(e * w);
        }
    }
    (rows, drive)
}

/// The paper's viscous law: ω = argmin Σ c_i ‖Π_i ζ_i‖², solved by ω = K v.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LeastSquares;

impl SlipLaw for LeastSquares {
    fn forward(&self, kin: &Kinematics, v: &[f64]) -> Result<Forward, SolveFailure> {
        Ok(Forward::Rotation(kin.omega(v)))
    }

    /// v_i = −r⟨η_i, (I + D⁺E) ω_d⟩: K v = ω_d with the least Σ c_i ‖Π_i ζ_i‖².
    fn hold(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<Hold, Infeasibility> {
        let speeds: Vec<f64> = kin.speed_rows(DrivePolicy::Exact).iter().map(|h| h.dot(omega_d)).collect();
        held(kin, omega_d, speeds)
    }

    /// The spin of least peak slip max_i ‖Π_i ζ_i‖ among the producible ones, per command
    /// ([`spin::free_spin`]).
    fn hold_free_spin(&self, kin: &Kinematics, omega_d: &Vector3<f64>) -> Option<Result<(f64, Hold), Infeasibility>> {
        let response = LinearResponse::new(kin, DrivePolicy::Exact, false);
        let travel = Vector3::new(omega_d.x, omega_d.y, 0.0);
        let spin = spin::free_spin(&response, &travel);
        let target = travel + Vector3::z() * spin;
        let speeds: Vec<f64> = kin.speed_rows(DrivePolicy::Exact).iter().map(|h| h.dot(&target)).collect();
        Some(held(kin, &target, speeds).map(|h| (spin, h)))
    }

    /// `None` under `exact` with the spin free: the spin of least peak slip is chosen per
    /// command, not linearly ([`crate::model::Model::spin_per_command`]).
    fn linear_response(&self, kin: &Kinematics, drive: DrivePolicy, free_spin: bool) -> Option<LinearResponse> {
        let per_command = drive == DrivePolicy::Exact && free_spin;
        (!per_command).then(|| LinearResponse::new(kin, drive, free_spin))
    }

    fn rebuild_linear_response(
        &self,
        kin: &Kinematics,
        drive: DrivePolicy,
        free_spin: bool,
        response: &mut LinearResponse,
    ) -> bool {
        if drive == DrivePolicy::Exact && free_spin {
            return false;
        }
        response.rebuild(kin, drive, free_spin);
        true
    }

    fn is_linear(&self) -> bool {
        true
    }
}

/// The speeds if K v reaches ω_d (to [`FEASIBILITY_TOL`]), with their dissipation.
fn held(kin: &Kinematics, omega_d: &Vector3<f64>, speeds: Vec<f64>) -> Result<Hold, Infeasibility> {
    let omega = kin.omega(&speeds);
    if (omega - omega_d).norm() > FEASIBILITY_TOL * omega_d.norm().max(f64::MIN_POSITIVE) {
        return Err(Infeasibility::OutOfRange);
    }
    let power = kin.contacts().iter().zip(&speeds).map(|(c, &v)| c.weight * c.slip(&omega, v).norm_squared()).sum();
    Ok(Hold { speeds, power, least_power: true })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::WantedMotion;
    use crate::geometry::{ContactKind, Roller};

    #[test]
    fn single_roller_leaves_spin_about_its_normal_undetermined() {
        let layout = Layout::new(0.1, vec![Roller::new(0.3, 0.2, 0.4)]);
        let kin = Kinematics::new(&layout);
        let dirs = kin.undetermined_directions();
        assert_eq!(dirs.len(), 1);
        let q = layout.rollers[0].frame().normal;
        assert!((dirs[0].dot(&q).abs() - 1.0).abs() < 1e-12);
        let w = kin.omega(&[0.5]);
        assert!(w.iter().all(|x| x.is_finite()));
        // Minimum norm: nothing along the undetermined direction.
        assert!(w.dot(&q).abs() < 1e-12);
    }

    #[test]
    fn supports_only_give_zero_and_everything_undetermined() {
        let layout = Layout::new(0.1, vec![Roller::new(0.0, 0.0, 0.0).with_kind(ContactKind::Support)]);
        let kin = Kinematics::new(&layout);
        assert_eq!(kin.undetermined_directions().len(), 3);
        assert_eq!(kin.omega(&[1.0]), Vector3::zeros());
        assert_eq!(kin.rank(), 0);
        assert_eq!(kin.condition(), None);
    }

    #[test]
    fn tangent_policy_gives_the_papers_inputs() {
        // Paper §3: v1 = sin(φ+240°), v2 = sin(φ+120°), v3 = sin φ for ‖V‖ = 1 m/s, ψ = 0.
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 0.3, 0.0));
        let kin = Kinematics::new(&layout);
        for phi in [0.0, 17.0, 123.0, 300.0] {
            let m = WantedMotion::new(1.0, phi, 0.0);
            let rows = kin.speed_rows(DrivePolicy::Tangent);
            let v: Vec<f64> = rows.iter().map(|h| h.dot(&m.omega(0.1))).collect();
            assert_eq!(v, kin.tangent_speeds(&m.omega(0.1)));
            let p = f64::to_radians(phi);
            let want = [(p + 240f64.to_radians()).sin(), (p + 120f64.to_radians()).sin(), p.sin()];
            for (a, b) in v.iter().zip(want) {
                assert!((a - b).abs() < 1e-12, "{phi}: {v:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn forward_rows_is_omega_and_slip_row_by_row() {
        let layout = Layout::new(
            0.1,
            vec![
                Roller::new(0.1, 0.4, 0.2),
                Roller::new(2.0, 0.3, -0.1).with_kind(ContactKind::Omni),
                Roller::new(4.0, 0.5, 0.0).with_kind(ContactKind::Support),
            ],
        );
        let kin = Kinematics::new(&layout);
        // More rows than a parallel block, and a last block that is not full.
        let rows = 2 * 4096 + 3;
        let speeds: Vec<f64> = (0..3 * rows).map(|k| (k as f64 * 0.7).sin()).collect();
        let (mut omega, mut slips) = (vec![0.0; 3 * rows], vec![0.0; 9 * rows]);
        kin.forward_rows(&speeds, &mut omega, &mut slips);
        for k in 0..rows {
            let v = &speeds[3 * k..3 * k + 3];
            let w = kin.omega(v);
            assert_eq!(&omega[3 * k..3 * k + 3], w.as_slice());
            for (i, c) in kin.contacts().iter().enumerate() {
                assert_eq!(&slips[9 * k + 3 * i..9 * k + 3 * i + 3], c.slip(&w, v[i]).as_slice());
            }
        }
    }
}
