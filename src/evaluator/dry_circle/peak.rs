//! The peak slip and the least travel speed alone over every heading under dry friction: what
//! the design search's cost needs under the `peak-slip` objective (the transmission
//! constraint takes the least speed; docs/models.md, "Design optimisation"). The same pieces
//! and the same extrema as [`super::over_arc`], without the quadrature of the mean and RMS
//! (step 3 of the module docs, about 60 % of the solves of a period of the shipped dry
//! holder) and without the largest speed and heading error.
//!
//! What the quadrature's absence changes: its nodes also check every piece's sticking set
//! ([`super`], "What is guaranteed"). Without them, a contact that sticks for less than a
//! grid cell, inside one cell, is found only where its slip dips towards zero between the
//! samples (the search for hidden pieces and kinks, which runs here as there), and the
//! extrema are taken from fewer samples per piece (the grid's and the breakpoints').
//!
//! Measured against 10⁴ headings solved one by one on 400 random layouts of 1-8 contacts
//! (every kind, with and without spin): the peak was never below a sample; the least speed
//! was above the samples' least on 4 layouts, all where the ball nearly stops (least speeds
//! below 0.11 |V|, missed by at most 0.008 |V|: a dip narrower than a grid cell), where
//! [`super::over_arc`]'s was on none. It took 66,978 solves against 475,885.
//! tests/coulomb_circle.rs checks the peak and the least speed against dense sweeps.

use super::{DryCircleFailure, Followed, Quadrature, follow, least_speed, peak_slip, periods};
use crate::commands::Motions;
use crate::model::Kinematics;

/// The peak slip and the least travel speed over a heading interval (at one spin, or
/// combined over the spins of a circle: peak = max_k peak_k, least speed = min_k of theirs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DryPeak {
    /// The driven contacts, whose slips count (0: no slip ratio).
    pub contacts: usize,
    /// The commanded speed |V| (m/s).
    pub speed: f64,
    /// max over the headings and driven contacts of the slip speed s_j(φ) (m/s).
    pub peak_slip: f64,
    /// A heading (rad) where the peak is taken (at the first spin that takes it).
    pub peak_heading: f64,
    /// The least travel speed ‖V‖ (m/s).
    pub min_speed: f64,
    /// Forward solves made.
    pub solves: usize,
    /// Solves answered by the cone program (the active-set answer was not certified).
    pub fallbacks: usize,
    /// Both ends of every interval were solved cleanly ([`super::DryArc::ends_clean`]).
    pub ends_clean: bool,
}

impl DryPeak {
    /// The peak slip ratio peak / |V|, as the continuous summary forms it; `None` without
    /// driven contacts.
    pub fn peak_slip_ratio(&self) -> Option<f64> {
        (self.contacts > 0).then(|| self.peak_slip * (1.0 / self.speed))
    }

    /// The least transmission ‖V‖ / |V|, as the continuous summary forms it.
    pub fn min_transmission(&self) -> f64 {
        self.min_speed * (1.0 / self.speed)
    }
}

/// [`DryPeak`] over [from, from + span) at one speed and spin: [`super::over_arc`]'s
/// arguments and method, without the integrals.
pub fn over_arc(
    kin: &Kinematics,
    free_spin: bool,
    speed: f64,
    spin: f64,
    from: f64,
    span: f64,
) -> Result<DryPeak, DryCircleFailure> {
    let Followed { mut track, pieces, order, ends_clean, .. } =
        follow(kin, free_spin, speed, spin, from, span, Quadrature::SamplesOnly)?;
    let contacts = track.driven.len();
    let (peak_slip, peak_heading) = peak_slip(&mut track, &pieces, &order, speed, from)?;
    let min_speed = least_speed(&mut track, &pieces, &order, speed)?;
    let (solves, fallbacks) = (track.solves, track.fallbacks());
    Ok(DryPeak { contacts, speed, peak_slip, peak_heading, min_speed, solves, fallbacks, ends_clean })
}

/// [`DryPeak`] of the commands `motions` over [from, from + span), spin by spin (as
/// [`super::over_motions_arc`]); `None` where they do not stand for the circle.
pub fn over_motions_arc(
    kin: &Kinematics,
    motions: &Motions,
    from: f64,
    span: f64,
) -> Option<Result<DryPeak, DryCircleFailure>> {
    let (speed, spins) = motions.circle_spins()?;
    let mut total: Option<DryPeak> = None;
    for &(spin, _) in spins {
        let arc = match over_arc(kin, motions.free_spin, speed, spin, from, span) {
            Ok(arc) => arc,
            Err(e) => return Some(Err(e)),
        };
        total = Some(match total {
            None => arc,
            Some(t) => DryPeak {
                peak_slip: t.peak_slip.max(arc.peak_slip),
                peak_heading: if arc.peak_slip > t.peak_slip { arc.peak_heading } else { t.peak_heading },
                min_speed: t.min_speed.min(arc.min_speed),
                solves: t.solves + arc.solves,
                fallbacks: t.fallbacks + arc.fallbacks,
                ends_clean: t.ends_clean && arc.ends_clean,
                ..t
            },
        });
    }
    total.map(Ok)
}

/// [`DryPeak`] over one period of a layout with `fold`-fold symmetry about z, from the same
/// starts as [`super::over_period`].
pub fn over_period(kin: &Kinematics, motions: &Motions, fold: usize) -> Option<Result<DryPeak, DryCircleFailure>> {
    periods(fold, |from, span| over_motions_arc(kin, motions, from, span), |p| p.ends_clean)
}
