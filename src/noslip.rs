//! The no-slip input space (docs/models.md, "No-slip space"): the roller-speed vectors v for which every
//! no-slip line l_i(v_i) = {−(v_i/r) η_i + t q̂_i} passes through one common ω.
//!
//! ω makes every driven contact slip-free iff ⟨e_i, ω⟩ = 0 for every constraint roller
//! (the lateral part, which no speed cancels) and v_i = −r⟨η_i, ω⟩ for every driven contact.
//! So the space is {−r H W α} on the driven contacts: W spans the ω orthogonal to all roller
//! e_i and H stacks the driven axes η_iᵀ. A passive support has no speed to command, so it adds
//! no dimension (its entry is 0 in every basis vector).

use faer::Mat;
use nalgebra::Vector3;

use crate::geometry::{degrees_in_circle, travel_velocity};
use crate::linalg::{Svd, common_orthogonal, rank, rank_cutoff, singular_values};
use crate::model::Kinematics;

/// M = H W as rows m_j = (⟨η_j, w_a⟩)_a over the driven contacts j, and the driven indices.
fn driven_rows(kin: &Kinematics) -> (Vec<usize>, Vec<Vector3<f64>>, usize) {
    let contacts = kin.contacts();
    let w = common_orthogonal(contacts.iter().filter_map(|c| c.lateral_direction()));
    let mut indices = Vec::new();
    let mut rows = Vec::new();
    for (i, c) in contacts.iter().enumerate().filter(|(_, c)| c.is_driven()) {
        let mut m = Vector3::zeros();
        for (a, wa) in w.iter().enumerate() {
            m[a] = c.frame.axis.dot(wa);
        }
        indices.push(i);
        rows.push(m);
    }
    (indices, rows, w.len())
}

/// Dimension of the no-slip input space: rank(H W) (the library's rank rule), over the
/// driven contacts only.
pub fn no_slip_dimension(kin: &Kinematics) -> usize {
    let (_, rows, k) = driven_rows(kin);
    if k == 0 { 0 } else { rank(&singular_values(&rows), rows.len()) }
}

/// An orthonormal basis of the no-slip input space, one roller-speed vector (length N, 0 at
/// the supports) each: the range of H W from a thin SVD (faer; should faer not converge, the
/// library's one-sided Jacobi SVD, which always does).
pub fn no_slip_basis(kin: &Kinematics) -> Vec<Vec<f64>> {
    let n = kin.len();
    let (indices, rows, k) = driven_rows(kin);
    if k == 0 || rows.is_empty() {
        return Vec::new();
    }
    let m = Mat::<f64>::from_fn(rows.len(), k, |j, a| rows[j][a]);
    // Column a of U over the driven rows, for the singular values above the rank cut-off.
    let columns: Vec<Vec<f64>> = match m.thin_svd() {
        Ok(svd) => {
            let s = svd.S().column_vector();
            let cut = rank_cutoff(rows.len(), s[0]);
            (0..s.nrows())
                .filter(|&a| s[0] > 0.0 && s[a] > cut)
                .map(|a| (0..rows.len()).map(|j| svd.U()[(j, a)]).collect())
                .collect()
        }
        Err(_) => {
            let svd = Svd::of_rows(&rows);
            (0..svd.rank).map(|a| svd.u.iter().map(|u| u[a]).collect()).collect()
        }
    };
    columns
        .into_iter()
        .map(|column| {
            let mut v = vec![0.0; n];
            for (&i, x) in indices.iter().zip(column) {
                v[i] = x;
            }
            v
        })
        .collect()
}

/// The motions that slip nowhere: rotations ω ⊥ every roller's e_i (with v_i = −r⟨η_i, ω⟩),
/// and the travel directions φ of V = r (ω_y, −ω_x) they give.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SlipFree {
    /// Orthonormal basis of the slip-free rotations (rad/s directions).
    pub rotations: Vec<[f64; 3]>,
    /// True when every travel direction can be slip-free.
    pub all_headings: bool,
    /// Otherwise the slip-free headings in degrees (a pair φ, φ + 180°, or none).
    pub headings: Vec<f64>,
}

/// The slip-free rotations and travel directions of a layout.
pub fn slip_free(kin: &Kinematics) -> SlipFree {
    let w = common_orthogonal(kin.contacts().iter().filter_map(|c| c.lateral_direction()));
    // Travel directions V / r = (ω_y, −ω_x) of the basis; their span decides the headings.
    let gram = w.iter().map(|w| travel_velocity(1.0, w)).fold(nalgebra::Matrix2::zeros(), |m, v| m + v * v.transpose());
    let eig = gram.symmetric_eigen();
    let (hi, lo) = (eig.eigenvalues.max(), eig.eigenvalues.min());
    let all_headings = hi > 1e-12 && lo > 1e-12 * hi.max(1.0);
    let headings = if !all_headings && hi > 1e-12 {
        let k = eig.eigenvalues.imax();
        let d = eig.eigenvectors.column(k);
        let phi = degrees_in_circle(d[1].atan2(d[0]).to_degrees());
        let mut pair = vec![phi, degrees_in_circle(phi + 180.0)];
        pair.sort_by(f64::total_cmp);
        pair
    } else {
        Vec::new()
    };
    SlipFree { rotations: w.iter().map(|v| [v.x, v.y, v.z]).collect(), all_headings, headings }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Layout, Roller};

    #[test]
    fn paper_pattern_one_is_slip_free_in_two_directions() {
        // Equatorial rollers with ψ = 0: e_i = z for all, so W = the xy plane, rank 2.
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 0.0, 0.0));
        let kin = Kinematics::new(&layout);
        assert_eq!(no_slip_dimension(&kin), 2);
        let basis = no_slip_basis(&kin);
        assert_eq!(basis.len(), 2);
        // The paper's inputs (sin(φ+240°), sin(φ+120°), sin φ) lie in the span.
        let phi = 0.7f64;
        let v = [(phi + 240f64.to_radians()).sin(), (phi + 120f64.to_radians()).sin(), phi.sin()];
        let proj: f64 = basis.iter().map(|b| b.iter().zip(&v).map(|(x, y)| x * y).sum::<f64>().powi(2)).sum();
        let norm2: f64 = v.iter().map(|x| x * x).sum();
        assert!((proj - norm2).abs() < 1e-12);
    }

    #[test]
    fn slip_free_headings() {
        // Equatorial ψ = 0 rollers: every horizontal ω is slip-free, so every heading.
        let flat = Layout::symmetric(0.1, 3, Roller::new(0.5, 0.0, 0.0));
        let f = slip_free(&Kinematics::new(&flat));
        assert!(f.all_headings && f.rotations.len() == 2);
        // Two equatorial ψ = 0 rollers have e_i = z; a third at azimuth 0 with ψ = 90° has
        // η = z and e = x̂ × ẑ = −ŷ. Only ω ∥ x is slip-free: V ∥ y, headings 90° and 270°.
        let three = Layout::new(
            0.1,
            vec![
                Roller::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
                Roller::new(1.0, 0.0, 0.0),
                Roller::new(2.5, 0.0, 0.0),
            ],
        );
        let f = slip_free(&Kinematics::new(&three));
        assert!(!f.all_headings);
        assert_eq!(f.headings.len(), 2);
        assert!((f.headings[0] - 90.0).abs() < 1e-9 && (f.headings[1] - 270.0).abs() < 1e-9, "{:?}", f.headings);
        let raised = Layout::symmetric(0.1, 3, Roller::new(0.5, 0.4, 0.0));
        assert_eq!(
            slip_free(&Kinematics::new(&raised)),
            SlipFree { rotations: vec![], all_headings: false, headings: vec![] }
        );
    }

    /// Two equatorial ψ = 0 rollers and a support: the rollers' no-slip space is the plane
    /// (v_1, v_2) (every horizontal ω is slip-free, and the two η are independent), and the
    /// support, whose speed commands nothing, adds no dimension and is 0 in every vector.
    #[test]
    fn a_support_adds_no_dimension() {
        let support = Roller::new(0.0, -0.4, 0.0).with_kind(crate::geometry::ContactKind::Support);
        let layout = Layout::new(0.1, vec![Roller::new(2.0, 0.0, 0.0), Roller::new(4.0, 0.0, 0.0), support]);
        let kin = Kinematics::new(&layout);
        assert_eq!(no_slip_dimension(&kin), 2);
        let basis = no_slip_basis(&kin);
        assert_eq!(basis.len(), 2);
        for b in &basis {
            assert_eq!(b[2], 0.0);
            assert!((b[0] * b[0] + b[1] * b[1] - 1.0).abs() < 1e-12);
        }
        assert!((basis[0][0] * basis[1][0] + basis[0][1] * basis[1][1]).abs() < 1e-12);
    }

    #[test]
    fn raised_symmetric_rollers_never_avoid_slip() {
        let layout = Layout::symmetric(0.1, 3, Roller::new(0.5, 20f64.to_radians(), 0.0));
        let kin = Kinematics::new(&layout);
        assert_eq!(no_slip_dimension(&kin), 0);
        assert!(no_slip_basis(&kin).is_empty());
    }
}
