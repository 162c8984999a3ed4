//! The layout matrix against an independent least-squares solve: faer's SVD of the stacked,
//! weighted slip equations  √c_i (r⟨η_i, ω⟩ + v_i) = 0,  √c_i r⟨e_i, ω⟩ = 0  (roller only),
//! whose minimum-norm solution is the least-squares ω (docs/models.md, "Least squares") for any N, kind and weight.

mod common;

use faer::Mat;
use proptest::prelude::*;
use spheredrive::{ContactKind, Kinematics, Layout, Roller};

fn reference_omega(layout: &Layout, v: &[f64]) -> [f64; 3] {
    let r = layout.radius;
    let mut rows: Vec<([f64; 3], f64)> = Vec::new();
    for (ro, vi) in layout.rollers.iter().zip(v) {
        let f = ro.frame();
        let w = ro.weight.sqrt();
        if ro.kind != ContactKind::Support {
            rows.push(([f.axis.x * r * w, f.axis.y * r * w, f.axis.z * r * w], -vi * w));
        }
        if ro.kind == ContactKind::Roller {
            rows.push(([f.surface.x * r * w, f.surface.y * r * w, f.surface.z * r * w], 0.0));
        }
    }
    if rows.is_empty() {
        return [0.0; 3];
    }
    let a = Mat::<f64>::from_fn(rows.len(), 3, |i, j| rows[i].0[j]);
    let b = Mat::<f64>::from_fn(rows.len(), 1, |i, _| rows[i].1);
    let x = a.thin_svd().unwrap().pseudoinverse() * b;
    [x[(0, 0)], x[(1, 0)], x[(2, 0)]]
}

fn roller() -> impl Strategy<Value = Roller> {
    common::roller(
        prop_oneof![Just(ContactKind::Roller), Just(ContactKind::Omni), Just(ContactKind::Support)],
        89.0,
        0.1..3.0,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn layout_matrix_matches_faer_least_squares(
        rollers in prop::collection::vec(roller(), 1..16),
        r in 0.02f64..0.5,
        seed in 0.0f64..100.0,
    ) {
        let layout = Layout::new(r, rollers);
        let v: Vec<f64> = (0..layout.len()).map(|i| (seed + 1.7 * i as f64).sin()).collect();
        let kin = Kinematics::new(&layout);
        // Both sides use a rank cut-off; compare only where the rank decision is clear.
        let s = kin.singular_values();
        let zero = spheredrive::linalg::rank_cutoff(layout.len(), s[0]);
        prop_assume!(s[0] == 0.0 || s.iter().all(|&x| x <= zero || x > 1e-4 * s[0]));
        let want = reference_omega(&layout, &v);
        let got = kin.omega(&v);
        let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let tol = 1e-12 * scale;
        for k in 0..3 {
            prop_assert!((got[k] - want[k]).abs() <= tol, "{:?} vs {:?} (κ {:?})", got, want, kin.stacked_condition());
        }
    }
}
