//! `spin: free` by the fast inverse (docs/models.md, "`spin: free`"): the spin and speeds of
//! least dry power for the travel part of ω_d. As in the cone-program version
//! ([`crate::model::coulomb::hold::hold_free_spin`]), the least power over the spins lies
//! where some roller's lateral slip vanishes, so those spins are the candidates; at each the
//! fast inverse answers with that roller sticking (its force anywhere in its disc), and just
//! either side of it with every roller sliding.

use nalgebra::Vector3;

/// Relative offset of the spins tried either side of a roller's sticking spin.
const SIDE: f64 = 1e-7;

use super::{HoldWarm, hold_warm};
use crate::model::{Hold, Infeasibility, Kinematics};

/// The spin (rad/s) and least-power speeds for the travel part of ω_d, over the spins where
/// a roller's lateral slip vanishes (the wanted spin when none depends on it).
pub fn hold_free_spin(kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<(f64, Hold), Infeasibility> {
    let mut spins: Vec<f64> = kin
        .frictional()
        .map(|(_, c)| c)
        .filter(|c| c.has_lateral() && c.frame.surface.z.abs() > 1e-12)
        .map(|c| -(c.frame.surface.x * omega_d.x + c.frame.surface.y * omega_d.y) / c.frame.surface.z)
        .collect();
    if spins.is_empty() {
        spins.push(omega_d.z);
    }
    // And just either side: the least power along a sticking roller's balances may sit where
    // its force reaches the rim, a limit the all-sliding scan either side finds exactly.
    let sides: Vec<f64> = spins.iter().flat_map(|s| [s - SIDE * (1.0 + s.abs()), s + SIDE * (1.0 + s.abs())]).collect();
    spins.extend(sides);
    let mut best: Result<(f64, Hold), Infeasibility> = Err(Infeasibility::Unbalanced);
    for spin in spins {
        match hold_warm(kin, &Vector3::new(omega_d.x, omega_d.y, spin), &mut HoldWarm::default()) {
            Ok(d) if best.as_ref().is_ok_and(|(_, b)| b.power <= d.power) => {}
            Ok(d) => best = Ok((spin, d)),
            Err(e) if best.is_err() && e != Infeasibility::Unbalanced => best = Err(e),
            Err(_) => {}
        }
    }
    best
}
