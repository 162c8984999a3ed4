//! A few headings of the circle as bounds on its metrics (the design search's early stop,
//! docs/models.md, "Design optimisation"). A certified equilibrium at a heading is the one
//! the circle's metrics take there, so the largest slip speed seen is at most the peak over
//! every heading, and the least travel speed seen at least the least speed over every heading
//! (both to the solver's noise, about 1e-12 of |V|).

use crate::commands::Motions;
use crate::model::coulomb::track::Track;
use crate::model::{DrivePolicy, Kinematics, LinearResponse};

/// What the headings probed so far show, over every spin of the circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// The largest slip speed of a driven contact seen (m/s): ≤ the peak slip.
    pub peak_slip: f64,
    /// The least travel speed seen (m/s; ∞ before the first): ≥ the least speed.
    pub min_speed: f64,
}

/// Solves `headings` (rad) in order, under dry friction with the `tangent` drive at the
/// circle's speed and each of its spins, until `enough` says the probe suffices. Only
/// certified answers count (the cone program's, near a breakpoint, are good to about 1e-8).
/// `None` where the commands are not a circle or a solve fails (the circle's metrics then
/// come from sampling, which the probe does not bound).
pub fn probe(
    kin: &Kinematics,
    motions: &Motions,
    headings: &[f64],
    mut enough: impl FnMut(&Probe) -> bool,
) -> Option<Probe> {
    let (speed, spins) = motions.circle_spins()?;
    let response = LinearResponse::new(kin, DrivePolicy::Tangent, motions.free_spin);
    let mut seen = Probe { peak_slip: 0.0, min_speed: f64::INFINITY };
    for &(spin, _) in spins {
        let spin = if motions.free_spin { 0.0 } else { spin };
        let mut track = Track::new(kin, &response, speed, spin)?;
        for &phi in headings {
            let i = track.sample(phi, None).ok()?;
            if !track.samples[i].clean {
                continue;
            }
            let n = track.contacts();
            let slips = &track.slips[i * n..(i + 1) * n];
            seen.peak_slip = track.driven.iter().fold(seen.peak_slip, |m, &j| m.max(slips[j]));
            seen.min_speed = seen.min_speed.min(track.samples[i].speed);
            if enough(&seen) {
                return Some(seen);
            }
        }
    }
    Some(seen)
}
