//! The no-slip input space (docs/models.md, "No-slip space"): the roller-speed vectors v for which every
//! no-slip line l_i(v_i) = {−(v_i/r) η_i + t q̂_i} passes through one common ω.
//!
//! ω makes every driven contact slip-free iff ⟨e_i, ω⟩ = 0 for every constraint roller
//! (the lateral part, which no speed cancels) and v_i = −r⟨η_i, ω⟩ for every driven contact.
//! So the space is {−r H W α} on the driven contacts: W spans the ω orthogonal to all roller
//! e_i and H stacks the driven axes η_iᵀ. A passive support has no speed to command, so it adds
//! no dimension (its entry is 0 in every basis vector).

use nalgebra::Vector3;

use crate::geometry::{degrees_in_circle, travel_velocity};
use crate::linalg::{Svd, common_orthogonal, rank, singular_values};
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
/// the supports) each: the range of H W from its thin SVD ([`Svd`]).
pub fn no_slip_basis(kin: &Kinematics) -> Vec<Vec<f64>> {
    let n = kin.len();
    let (indices, rows, k) = driven_rows(kin);
    if k == 0 || rows.is_empty() {
        return Vec::new();
    }
    // The columns of M beyond k are zero: the first `rank` columns of U span its range.
    let svd = Svd::of_rows(&rows);
    (0..svd.rank)
        .map(|a| {
            let mut v = vec![0.0; n];
            for (j, &i) in indices.iter().enumerate() {
                v[i] = svd.u[j][a];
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

    /// The basis against faer's bidiagonal SVD of M = H W on random layouts of 2-8 contacts
    /// (some equatorial with ψ = 0, where the space is not {0}): orthonormal, and the same
    /// projector onto the range of M to 1e-12.
    #[test]
    fn the_basis_spans_the_range_of_faers_svd() {
        use faer::Mat;
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        let mut nonempty = 0;
        for case in 0..400 {
            let n = rng.random_range(2..=8);
            let flat = case % 2 == 0;
            let rollers = (0..n)
                .map(|_| {
                    let (el, tilt) =
                        if flat { (0.0, 0.0) } else { (rng.random_range(-1.0..1.0), rng.random_range(-3.0..3.0)) };
                    Roller::new(rng.random_range(0.0..6.3), el, tilt)
                })
                .collect();
            let kin = Kinematics::new(&Layout::new(0.1, rollers));
            let basis = no_slip_basis(&kin);
            let (indices, rows, k) = driven_rows(&kin);
            let mut want = vec![vec![0.0; n]; n];
            if k > 0 {
                let m = Mat::<f64>::from_fn(rows.len(), k, |j, a| rows[j][a]);
                let svd = m.thin_svd().unwrap();
                let s = svd.S().column_vector();
                for a in (0..s.nrows()).filter(|&a| s[a] > crate::linalg::rank_cutoff(rows.len(), s[0]) && s[0] > 0.0) {
                    for (p, &i) in indices.iter().enumerate() {
                        for (q, &j) in indices.iter().enumerate() {
                            want[i][j] += svd.U()[(p, a)] * svd.U()[(q, a)];
                        }
                    }
                }
            }
            assert_eq!(basis.len(), no_slip_dimension(&kin), "case {case}");
            nonempty += usize::from(!basis.is_empty());
            for (a, u) in basis.iter().enumerate() {
                for (b, w) in basis.iter().enumerate() {
                    let dot: f64 = u.iter().zip(w).map(|(x, y)| x * y).sum();
                    assert!((dot - f64::from(u8::from(a == b))).abs() < 1e-12, "case {case}: {basis:?}");
                }
            }
            for i in 0..n {
                for j in 0..n {
                    let got: f64 = basis.iter().map(|u| u[i] * u[j]).sum();
                    assert!((got - want[i][j]).abs() < 1e-12, "case {case}: {basis:?} vs {want:?}");
                }
            }
        }
        assert!(nonempty >= 150, "{nonempty}");
    }

    #[test]
    fn raised_symmetric_rollers_never_avoid_slip() {
        let layout = Layout::symmetric(0.1, 3, Roller::new(0.5, 20f64.to_radians(), 0.0));
        let kin = Kinematics::new(&layout);
        assert_eq!(no_slip_dimension(&kin), 0);
        assert!(no_slip_basis(&kin).is_empty());
    }
}
