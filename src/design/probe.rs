//! The robustness probe of a search's best layout (docs/models.md, "Robustness probe"): the
//! best layout is evaluated again with every mounting angle (azimuth, elevation and tilt of
//! every contact) moved by ±[`PROBE_DEVIATION_DEG`], at [`PROBE_EVALUATIONS`] vertices of that
//! box drawn from the solver's seed, and the worst peak slip is reported. An optimum whose
//! peak slip grows past [`FRAGILE_FACTOR`] times the nominal under so small an error is
//! fragile: a built machine will not see the nominal number, and `spheredrive tolerance` or
//! `design.robust` should be used.

use serde::Serialize;

use super::Design;
use crate::geometry::Layout;
use crate::tolerance::{self, Bounds, Distribution, Tolerances};

/// The mounting error of the probe on every angle (degrees).
pub const PROBE_DEVIATION_DEG: f64 = 0.5;

/// How many deviated layouts the probe evaluates.
pub const PROBE_EVALUATIONS: usize = 256;

/// A worst peak slip above this many times the nominal one makes the optimum fragile.
pub const FRAGILE_FACTOR: f64 = 2.0;

/// What the probe found (JSON `best.probe`, docs/json.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Probe {
    /// The deviation of every angle (degrees), ±.
    pub deviation_deg: f64,
    /// The largest peak slip (m/s) over the deviated layouts and the nominal one.
    pub worst_peak_slip: f64,
    /// Deviated layouts evaluated.
    pub evaluations: usize,
    /// The nominal layout's peak slip (m/s).
    #[serde(skip)]
    pub nominal_peak_slip: f64,
}

impl Probe {
    /// True when the worst peak slip exceeds [`FRAGILE_FACTOR`] times the nominal one.
    pub fn is_fragile(&self) -> bool {
        self.worst_peak_slip > FRAGILE_FACTOR * self.nominal_peak_slip
    }

    /// The warning of a fragile optimum, `None` otherwise.
    pub fn warning(&self) -> Option<String> {
        self.is_fragile().then(|| {
            format!(
                "the best layout is fragile: ±{}° of mounting error on every angle raises its peak slip from {:.4e} \
                 to {:.4e} m/s ({} layouts probed); check it with `spheredrive tolerance` or search with \
                 `design.robust`",
                self.deviation_deg, self.nominal_peak_slip, self.worst_peak_slip, self.evaluations
            )
        })
    }
}

impl Design {
    /// Probes `layout`, whose nominal peak slip is `nominal_peak_slip` (m/s), under this
    /// design's commands and model (see the module docs). A deviated layout whose evaluation
    /// fails counts as an infinite peak slip. `None` for a layout without contacts.
    pub fn probe(&self, layout: &Layout, nominal_peak_slip: f64) -> Option<Probe> {
        let b = PROBE_DEVIATION_DEG.to_radians();
        let bounds = Bounds::new(b, b, b, 0.0).ok()?;
        let box_ = Tolerances::new(vec![bounds; layout.len()], 0.0, Distribution::Uniform, false).ok()?;
        let axes = box_.free_axes();
        if axes.is_empty() {
            return None;
        }
        let draws = tolerance::samples(&axes, Distribution::Uniform, PROBE_EVALUATIONS, self.solver.seed);
        let worst = draws
            .iter()
            .map(|x| {
                let vertex: Vec<f64> = x.iter().zip(&axes).map(|(v, a)| a.bound.copysign(*v)).collect();
                let deviated = tolerance::deviate(layout, &axes, &vertex);
                tolerance::evaluate(&deviated, &self.commands, self.model).map_or(f64::INFINITY, |s| s.peak_slip)
            })
            .fold(nominal_peak_slip, f64::max);
        Some(Probe {
            deviation_deg: PROBE_DEVIATION_DEG,
            worst_peak_slip: worst,
            evaluations: draws.len(),
            nominal_peak_slip,
        })
    }
}
