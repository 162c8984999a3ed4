//! The roller speed ratio (docs/models.md, "Roller speed ratio"): the largest roller surface
//! speed |v_i| over the commanded surface speed of the sphere r‖ω_d‖, a warning sign of a
//! layout that needs absurd motor speeds for a modest motion (a nearly singular K).

use nalgebra::Vector3;

use crate::commands::Motions;

/// max_i |v_i| / (r‖ω_d‖) of one command with roller speeds `speeds` (m/s) and wanted
/// rotation `omega_d` on a sphere of radius `radius`; `None` where ω_d = 0.
pub fn of_command(speeds: &[f64], omega_d: &Vector3<f64>, radius: f64) -> Option<f64> {
    let commanded = radius * omega_d.norm();
    (commanded > 0.0).then(|| speeds.iter().fold(0.0f64, |m, v| m.max(v.abs())) / commanded)
}

/// The largest ratio over `motions` under a linear policy v_i = ⟨h_i, ω_d⟩ with rows `rows`
/// (the spin choice folded in under `spin: free`, whose commanded ω_d is the travel alone).
/// Over every heading of a circle ([`Motions::circle_spins`]) in closed form: at spin Ω and
/// speed |V|, ω_d(φ) = (|V|/r)(−sin φ, cos φ, 0) + Ω z, so max_φ |v_i| = (|V|/r)‖(h_x, h_y)‖ +
/// |h_z Ω| over r‖ω_d‖ = r √((|V|/r)² + Ω²); else over the listed motions. `None` where no
/// command asks for a motion.
pub fn of_rows(rows: &[Vector3<f64>], radius: f64, motions: &Motions) -> Option<f64> {
    let largest = |x: f64, y: f64| x.max(y);
    if let Some((speed, spins)) = motions.circle_spins() {
        let travel = speed / radius;
        let at_spin = |spin: f64| {
            let commanded = radius * travel.hypot(spin);
            let top = rows.iter().map(|h| travel * h.x.hypot(h.y) + (h.z * spin).abs()).fold(0.0, largest);
            (commanded > 0.0).then(|| top / commanded)
        };
        return spins.iter().filter_map(|&(spin, _)| at_spin(spin)).reduce(largest);
    }
    let of_motion = |omega_d: Vector3<f64>| {
        let commanded = radius * omega_d.norm();
        (commanded > 0.0).then(|| rows.iter().map(|h| h.dot(&omega_d).abs()).fold(0.0, largest) / commanded)
    };
    motions.iter().filter_map(|m| of_motion(m.omega(radius))).reduce(largest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::{CommandSet, WantedMotion};

    #[test]
    fn the_circle_closed_form_is_the_largest_of_dense_headings() {
        let rows = [Vector3::new(0.3, -0.2, 0.05), Vector3::new(-0.1, 0.4, -0.2)];
        let r = 0.1;
        let dense: Vec<WantedMotion> = (0..36_000).map(|k| WantedMotion::new(2.0, k as f64 / 100.0, 3.0)).collect();
        let sampled = of_rows(&rows, r, &Motions::new(dense)).unwrap();
        let CommandSet::Motions(mut all) = CommandSet::sweep(2.0, 3.0, 0.0, 360.0, 8) else { unreachable!() };
        all.all_headings = true;
        let closed = of_rows(&rows, r, &all).unwrap();
        assert!(closed >= sampled && closed - sampled < 1e-7 * closed, "{closed} {sampled}");
    }
}
