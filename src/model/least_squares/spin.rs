//! The free spin of least peak slip under least squares with the `exact` drive
//! (docs/models.md, "`spin: free`").
//!
//! With the exact drive, every contact's slip is affine in the spin s of the aimed rotation
//! ω = (ω_x, ω_y, s): Π_i ζ_i(s) = a_i + s b_i, with a_i = S_i (ω_x, ω_y, 0) and b_i = S_i z.
//! The peak F(s) = max_i ‖a_i + s b_i‖ is a maximum of convex functions, so it is convex, and
//! its minimum is where one of them is least while it is the largest, or where two of them
//! cross with slopes of opposite signs. [`least_peak_spin`] tries every such point (a few
//! dozen for N ≤ 8), then refines the best one by golden-section search between its
//! neighbouring candidates (a bracket of the minimum), so that a narrow dip (a nearly singular
//! layout) is found as surely as a wide one.

use nalgebra::Vector3;

use super::linear::{FEASIBILITY_TOL, LinearResponse};

/// The free spin (rad/s) for the travel part `travel` = (ω_x, ω_y, 0) of a wanted rotation
/// under `response`, the exact drive's linear response at fixed spin: the spin of least peak
/// slip ([`least_peak_spin`]; 0 where no slip depends on the spin beyond rounding, every
/// ‖S_i z‖ ≤ 1e-10 r) where the layout produces the rotation with it (its miss within
/// [`FEASIBILITY_TOL`] of ‖ω‖, as every command is judged); else, where the spin decides
/// whether the rotation can be produced ((M − I) z ≠ 0), the spin of least miss.
pub fn free_spin(response: &LinearResponse, travel: &Vector3<f64>) -> f64 {
    let z = Vector3::z();
    let slips: Vec<(Vector3<f64>, Vector3<f64>)> =
        response.slipping().iter().map(|&i| (response.slip_map(i) * travel, response.slip_map(i) * z)).collect();
    let peak =
        if slips.iter().all(|(_, b)| b.norm() <= 1e-10 * response.radius()) { 0.0 } else { least_peak_spin(&slips).0 };
    let Some(f) = response.miss_map() else { return peak };
    let (fz, target) = (f * z, travel + z * peak);
    let produced = (f * target).norm() <= FEASIBILITY_TOL * target.norm().max(f64::MIN_POSITIVE);
    if produced || fz.norm() <= FEASIBILITY_TOL { peak } else { -fz.dot(&(f * travel)) / fz.norm_squared() }
}

/// The spin s (rad/s) that minimises F(s) = max_i ‖a_i + s b_i‖ over the given `(a_i, b_i)`
/// pairs, and F there (see the module docs). Where no slip depends on the spin (every b_i
/// at rounding level), s = 0.
pub fn least_peak_spin(slips: &[(Vector3<f64>, Vector3<f64>)]) -> (f64, f64) {
    let peak = |s: f64| slips.iter().fold(0.0f64, |m, (a, b)| m.max((a + b * s).norm()));
    let mut candidates = candidates(slips);
    candidates.push(0.0);
    candidates.retain(|s| s.is_finite());
    candidates.sort_by(f64::total_cmp);
    candidates.dedup();
    let values: Vec<f64> = candidates.iter().map(|&s| peak(s)).collect();
    // The best candidate, the one nearest 0 among equal peaks (a spin-independent peak).
    let best = (0..candidates.len())
        .min_by(|&i, &j| values[i].total_cmp(&values[j]).then(candidates[i].abs().total_cmp(&candidates[j].abs())))
        .expect("0 is a candidate");
    let lo = candidates[best.saturating_sub(1)];
    let hi = candidates[(best + 1).min(candidates.len() - 1)];
    let refined = golden_section(&peak, lo, hi);
    let f = peak(refined);
    if f < values[best] { (refined, f) } else { (candidates[best], values[best]) }
}

/// The points where F can be least: each ‖a_i + s b_i‖'s own minimum s = −⟨a_i, b_i⟩/‖b_i‖²,
/// and each pair's crossings ‖a_i + s b_i‖² = ‖a_j + s b_j‖², roots of a quadratic in s.
fn candidates(slips: &[(Vector3<f64>, Vector3<f64>)]) -> Vec<f64> {
    // ‖a + s b‖² = p s² + 2 q s + c.
    let quad: Vec<[f64; 3]> = slips.iter().map(|(a, b)| [b.norm_squared(), a.dot(b), a.norm_squared()]).collect();
    let mut out: Vec<f64> = quad.iter().filter(|[p, ..]| *p > 0.0).map(|[p, q, _]| -q / p).collect();
    for (i, u) in quad.iter().enumerate() {
        for v in &quad[i + 1..] {
            roots(u[0] - v[0], 2.0 * (u[1] - v[1]), u[2] - v[2], &mut out);
        }
    }
    out
}

/// The real roots of A s² + B s + C = 0 (the stable form; one root where A = 0), appended.
fn roots(a: f64, b: f64, c: f64, out: &mut Vec<f64>) {
    if a == 0.0 {
        if b != 0.0 {
            out.push(-c / b);
        }
        return;
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    out.push(q / a);
    if q != 0.0 {
        out.push(c / q);
    }
}

/// The minimum of a convex `f` on [lo, hi] by golden-section search, to the spacing of the
/// floating-point numbers there.
fn golden_section(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let mut x1 = hi - INV_PHI * (hi - lo);
    let mut x2 = lo + INV_PHI * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..200 {
        if !(x1 > lo && x2 < hi && x1 < x2) {
            break;
        }
        if f1 <= f2 {
            (hi, x2, f2) = (x2, x1, f1);
            x1 = hi - INV_PHI * (hi - lo);
            f1 = f(x1);
        } else {
            (lo, x1, f1) = (x1, x2, f2);
            x2 = lo + INV_PHI * (hi - lo);
            f2 = f(x2);
        }
    }
    if f1 <= f2 { x1 } else { x2 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The least of F over a fine scan of `steps` spins in [lo, hi].
    fn scan(slips: &[(Vector3<f64>, Vector3<f64>)], lo: f64, hi: f64, steps: usize) -> f64 {
        let peak = |s: f64| slips.iter().fold(0.0f64, |m, (a, b)| m.max((a + b * s).norm()));
        (0..=steps).map(|k| peak(lo + (hi - lo) * k as f64 / steps as f64)).fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn two_crossing_slips_meet_at_their_closed_form_spin() {
        // ‖(1 − s, 0, 0)‖ and ‖(0, 1 + s, 0)‖ cross where |1 − s| = |1 + s|: s = 0, F = 1; with
        // the second one steeper, ‖(0, 1 + 3s, 0)‖: 1 − s = 1 + 3s at s = 0 too, and
        // 1 − s = −(1 + 3s) at s = −1 (F = 2, not least).
        let slips = [(Vector3::x(), -Vector3::x()), (Vector3::y(), Vector3::y() * 3.0)];
        let (s, f) = least_peak_spin(&slips);
        assert!(s.abs() < 1e-15 && (f - 1.0).abs() < 1e-15, "{s} {f}");
        // Offsets: ‖(2 − s, 0, 0)‖, ‖(0, s, 0)‖: cross at s = 1, F = 1.
        let slips = [(Vector3::x() * 2.0, -Vector3::x()), (Vector3::zeros(), Vector3::y())];
        let (s, f) = least_peak_spin(&slips);
        assert!((s - 1.0).abs() < 1e-15 && (f - 1.0).abs() < 1e-15, "{s} {f}");
    }

    #[test]
    fn a_narrow_dip_is_found_as_a_fine_scan_finds_it() {
        // Slopes of 1e6 around a dip at s = 3.9289: a guess 0.01 away misses it by 1e4.
        let s0 = 3.9289;
        let slips = [
            (Vector3::new(-1e6 * s0, 1e-4, 0.0), Vector3::new(1e6, 0.0, 0.0)),
            (Vector3::new(0.0, 1e6 * s0, 2e-4), Vector3::new(0.0, -1e6, 0.0)),
            (Vector3::new(3e-4, 0.0, 0.0), Vector3::zeros()),
        ];
        let (s, f) = least_peak_spin(&slips);
        let fine = scan(&slips, s0 - 1e-9, s0 + 1e-9, 20_000);
        // F is 3e-4 where both steep slips are below it: |s − s0| ≤ 2.2e-10.
        assert!((s - s0).abs() < 2.3e-10, "{s}");
        assert!(f <= fine * (1.0 + 1e-12) && (f - 3e-4).abs() < 1e-12, "{f} vs scan {fine}");
    }

    #[test]
    fn spin_independent_slips_keep_spin_zero() {
        let slips = [(Vector3::new(0.3, 0.1, 0.0), Vector3::zeros())];
        assert_eq!(least_peak_spin(&slips), (0.0, Vector3::new(0.3, 0.1, 0.0).norm()));
    }
}
