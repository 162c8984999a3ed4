//! The paper's own closed form (eqs. 8-15, appendix B), written out independently with
//! plain arrays, against the layout-matrix solution ω = K v on random three-roller layouts.
//!
//! The appendix has sign typos: eq. (B.2) writes L(0,±1,0) = A2 − A8 + A10 and
//! L(0,0,±1) = A3 − A9 + A10; the correct forms are A2 ± A8 + A10 and A3 ± A9 + A10, as
//! eq. (15) defines A8 and A9. Eq. (11) writes A8 where completing the square (B.5-B.6)
//! gives B8: y0 = (B5 C9 − 2 C3 B8) / (4 B2 C3). Eqs. (10) and (12) are correct.

use proptest::prelude::*;
use spheredrive::{Kinematics, Layout, Roller};

type V3 = [f64; 3];

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Eqs. (5)-(7): contact point q (|q| = r) and roller axis η.
fn contact(r: f64, t1: f64, t2: f64, psi: f64) -> (V3, V3) {
    let q = [r * t2.cos() * t1.cos(), r * t2.cos() * t1.sin(), r * t2.sin()];
    let x = [-t1.sin(), t1.cos(), 0.0];
    let y = [-t2.sin() * t1.cos(), -t2.sin() * t1.sin(), t2.cos()];
    let eta = [0, 1, 2].map(|k| x[k] * psi.cos() + y[k] * psi.sin());
    (q, eta)
}

/// Eq. (8): d_i = ‖(−v_i/r) η_i + (⟨q_i, Q⟩/r²) q_i − Q‖, and eq. (9): L = Σ d_i².
fn big_l(r: f64, contacts: &[(V3, V3)], v: &[f64], p: V3) -> f64 {
    contacts
        .iter()
        .zip(v)
        .map(|((q, eta), vi)| {
            let t = dot(*q, p) / (r * r);
            let h = [0, 1, 2].map(|k| -vi / r * eta[k] + t * q[k] - p[k]);
            dot(h, h)
        })
        .sum()
}

/// Eqs. (10)-(15): the minimiser (x0, y0, z0) of L by completing the square.
fn paper_omega(r: f64, contacts: &[(V3, V3)], v: &[f64]) -> V3 {
    let l = |x: f64, y: f64, z: f64| big_l(r, contacts, v, [x, y, z]);
    let a10 = l(0., 0., 0.);
    let a1 = 0.5 * (l(-1., 0., 0.) + l(1., 0., 0.) - 2. * a10);
    let a2 = 0.5 * (l(0., -1., 0.) + l(0., 1., 0.) - 2. * a10);
    let a3 = 0.5 * (l(0., 0., -1.) + l(0., 0., 1.) - 2. * a10);
    let a7 = 0.5 * (l(1., 0., 0.) - l(-1., 0., 0.));
    let a8 = 0.5 * (l(0., 1., 0.) - l(0., -1., 0.));
    let a9 = 0.5 * (l(0., 0., 1.) - l(0., 0., -1.));
    let a4 = 0.25 * (l(1., 1., 0.) - l(1., -1., 0.) - l(-1., 1., 0.) + l(-1., -1., 0.));
    let a5 = 0.25 * (l(0., 1., 1.) - l(0., 1., -1.) - l(0., -1., 1.) + l(0., -1., -1.));
    let a6 = 0.25 * (l(1., 0., 1.) - l(-1., 0., 1.) - l(1., 0., -1.) + l(-1., 0., -1.));
    let b2 = a2 - a4 * a4 / (4. * a1);
    let b3 = a3 - a6 * a6 / (4. * a1);
    let b5 = a5 - a4 * a6 / (2. * a1);
    let b8 = a8 - a4 * a7 / (2. * a1);
    let b9 = a9 - a6 * a7 / (2. * a1);
    let c3 = b3 - b5 * b5 / (4. * b2);
    let c9 = b9 - b5 * b8 / (2. * b2);
    let z0 = -c9 / (2. * c3);
    let y0 = (b5 * c9 - 2. * c3 * b8) / (4. * b2 * c3);
    let x0 = (-a4 * b5 * c9 + 2. * a4 * b8 * c3 + 2. * a6 * b2 * c9 - 4. * a7 * b2 * c3) / (8. * a1 * b2 * c3);
    [x0, y0, z0]
}

fn angle() -> impl Strategy<Value = f64> {
    -180.0f64..180.0
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]
    #[test]
    fn closed_form_agrees_with_the_layout_matrix(
        angles in prop::array::uniform3((angle(), -80.0f64..80.0, angle())),
        v in prop::array::uniform3(-2.0f64..2.0),
        r in 0.02f64..0.5,
    ) {
        let rollers: Vec<Roller> = angles.iter()
            .map(|(a, e, t)| Roller::new(a.to_radians(), e.to_radians(), t.to_radians()))
            .collect();
        let layout = Layout::new(r, rollers.clone());
        let kin = Kinematics::new(&layout);
        // Skip near-degenerate layouts, where completing the square divides by ~0.
        let s = kin.singular_values();
        prop_assume!(kin.undetermined_directions().is_empty() && s[2] > 1e-3 * s[0]);
        let contacts: Vec<_> = angles.iter()
            .map(|(a, e, t)| contact(r, a.to_radians(), e.to_radians(), t.to_radians()))
            .collect();
        let want = paper_omega(r, &contacts, &v);
        let got = kin.omega(&v);
        let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for k in 0..3 {
            prop_assert!((got[k] - want[k]).abs() <= 1e-9 * scale, "{:?} vs {:?}", got, want);
        }
    }
}
