//! Following the dry-friction equilibrium along the headings: the tangent roller speeds
//! v(φ) = cos φ · p + sin φ · q + w, one warm-started certified solve per heading, and the
//! samples they give: what the metrics over every heading under dry friction follow
//! (`evaluator::dry_circle`, docs/models.md, "Every heading under dry friction").

use nalgebra::Vector3;
use smallvec::SmallVec;

use crate::geometry::travel_velocity;
use crate::model::{Equilibrium, Kinematics, LinearResponse, SolveFailure, WarmStart, coulomb};

/// Why the metrics over a heading interval were not found (the summary then samples).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DryCircleFailure {
    /// A speed ≤ 0, an empty or non-finite interval, or one longer than a turn.
    #[error("no heading interval: speed {speed} m/s, span {span} rad")]
    NoInterval {
        /// |V| (m/s).
        speed: f64,
        /// The interval's length (rad).
        span: f64,
    },
    /// More than 64 contacts (the sticking set is a bit mask).
    #[error("{0} contacts: the continuous dry summary takes at most 64")]
    TooManyContacts(usize),
    /// The forward solve failed at a heading.
    #[error("heading {heading} rad: {failure}")]
    Solve {
        /// φ (rad).
        heading: f64,
        /// What the solver said.
        failure: SolveFailure,
    },
    /// The sticking set kept changing near a heading (more changes than the method follows).
    #[error("the sticking set keeps changing near heading {heading} rad")]
    Chattering {
        /// φ (rad).
        heading: f64,
    },
}

/// One solved heading: φ (rad), the sticking set as a bit mask, whether the answer is clean
/// (certified by the active-set solver, not the cone program's, whose sets follow the looser
/// STICK_TOL rule), the travel speed ‖V‖, the heading error ∠(V, u) (rad, π where V = 0) and
/// Σ_j s_j, Σ_j s_j² over the driven contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sample {
    pub phi: f64,
    pub set: u64,
    pub clean: bool,
    pub speed: f64,
    pub heading: f64,
    pub sum: f64,
    pub sum_sq: f64,
}

/// The equilibrium along the headings of one speed and spin, and every heading solved so far.
pub(crate) struct Track<'a> {
    kin: &'a Kinematics,
    /// v(φ) = cos φ · p + sin φ · q + w (m/s, one per contact).
    p: Vec<f64>,
    q: Vec<f64>,
    w: Vec<f64>,
    v: Vec<f64>,
    warm: WarmStart,
    /// The commanded speed |V| (m/s), the unit of the sign functions.
    unit: f64,
    /// The contacts whose slip the metrics count (not supports).
    pub driven: Vec<usize>,
    pub samples: Vec<Sample>,
    /// (φ, ω) of the last two certified solves, newest first.
    recent: [Option<(f64, Vector3<f64>)>; 2],
    /// The slip speed s_c of every contact, one per contact and sample.
    pub slips: Vec<f64>,
    /// s_c / |V| (the slip in units of the commanded speed), the same way.
    pub(crate) states: Vec<f64>,
    /// |F_c| / c_c (0 without friction), the same way.
    pub(crate) forces: Vec<f64>,
    pub solves: usize,
}

impl<'a> Track<'a> {
    /// The tangent speeds of `response` (with its spin choice under `spin: free`) for
    /// ω_d(φ) = (|V|/r)(−sin φ, cos φ, 0) + Ω z: p = (|V|/r) H P e_y, q = −(|V|/r) H P e_x,
    /// w = Ω H P e_z. `None` beyond 64 contacts (the sticking set is a bit mask).
    pub fn new(kin: &'a Kinematics, response: &LinearResponse, speed: f64, spin: f64) -> Option<Self> {
        let n = kin.len();
        if n > 64 {
            return None;
        }
        let column = |d: Vector3<f64>| {
            let (mut v, mut slips) = (vec![0.0; n], vec![Vector3::zeros(); n]);
            response.apply(&d, &mut v, &mut slips);
            v
        };
        let k = speed / kin.radius();
        let p = column(Vector3::y() * k);
        let q = column(Vector3::x() * -k);
        let w = column(Vector3::z() * spin);
        let driven = kin.contacts().iter().enumerate().filter(|(_, c)| c.is_driven()).map(|(i, _)| i).collect();
        Some(Track {
            kin,
            p,
            q,
            w,
            v: vec![0.0; n],
            warm: WarmStart::default(),
            unit: speed,
            driven,
            samples: Vec::new(),
            recent: [None; 2],
            slips: Vec::new(),
            states: Vec::new(),
            forces: Vec::new(),
            solves: 0,
        })
    }

    /// Solves made by the cone program because the active-set answer was not certified.
    pub fn fallbacks(&self) -> usize {
        self.warm.fallbacks
    }

    /// The equilibrium at heading φ by the certified active-set solver, warm-started from
    /// `set` (else from the last solve's), then cold where the warm start is not certified,
    /// and only then the cone program (counted): `coulomb::solve_warm` with a cold retry.
    pub fn solve(&mut self, phi: f64, set: Option<u64>) -> Result<Equilibrium, DryCircleFailure> {
        let (s, c) = phi.sin_cos();
        for (((v, p), q), w) in self.v.iter_mut().zip(&self.p).zip(&self.q).zip(&self.w) {
            *v = c * p + s * q + w;
        }
        if let Some(set) = set {
            self.warm.active.clear();
            self.warm.active.extend((0..self.v.len()).map(|i| set >> i & 1 == 1));
        }
        self.solves += 1;
        let guesses = self.guesses(phi);
        if let Ok(e) = coulomb::active_set::solve_from(self.kin, &self.v, &mut self.warm.active, &guesses) {
            self.recent = [Some((phi, e.omega)), self.recent[0]];
            return Ok(e);
        }
        self.warm.active.clear();
        self.warm.omega = self.recent[0].map(|(_, w)| w);
        let e = coulomb::solve_warm(self.kin, &self.v, &mut self.warm)
            .map_err(|failure| DryCircleFailure::Solve { heading: phi, failure })?;
        self.recent = [Some((phi, e.omega)), self.recent[0]];
        Ok(e)
    }

    /// Starting points for the solve at φ from the last two answers: the last ω and the line
    /// through both at φ (the solver starts from the one that dissipates least).
    fn guesses(&self, phi: f64) -> SmallVec<[Vector3<f64>; 2]> {
        let mut out = SmallVec::new();
        if let Some((p1, w1)) = self.recent[0] {
            out.push(w1);
            if let Some((p0, w0)) = self.recent[1]
                && p1 != p0
            {
                out.push(w1 + (w1 - w0) * ((phi - p1) / (p1 - p0)));
            }
        }
        out
    }

    /// True when contact k exerts friction (it can stick).
    pub fn frictional(&self, k: usize) -> bool {
        self.kin.contacts()[k].is_frictional()
    }

    /// The number of contacts.
    pub fn contacts(&self) -> usize {
        self.v.len()
    }

    /// The sticking set of the last solve.
    pub fn set(&self) -> u64 {
        self.warm.active.iter().enumerate().fold(0, |m, (i, &b)| m | u64::from(b) << i)
    }

    /// The slip speed of driven contact `i` (layout index) at the last solve's speeds.
    pub fn slip(&self, e: &Equilibrium, i: usize) -> f64 {
        self.kin.contacts()[i].slip(&e.omega, self.v[i]).norm()
    }

    /// Travel speed ‖V‖ and heading error ∠(V, u) of ω at heading φ (V = r (ω_y, −ω_x)).
    pub fn travel(&self, phi: f64, omega: &Vector3<f64>) -> (f64, f64) {
        let v = travel_velocity(self.kin.radius(), omega);
        let (vx, vy) = (v.x, v.y);
        let (s, c) = phi.sin_cos();
        let speed = vx.hypot(vy);
        let heading = if speed > 0.0 { (vx * s - vy * c).abs().atan2(vx * c + vy * s) } else { std::f64::consts::PI };
        (speed, heading)
    }

    /// Solves heading φ and keeps it as a sample; returns its index.
    pub fn sample(&mut self, phi: f64, set: Option<u64>) -> Result<usize, DryCircleFailure> {
        let fallbacks = self.fallbacks();
        let e = self.solve(phi, set)?;
        let i = self.keep(phi, &e);
        self.samples[i].clean = self.fallbacks() == fallbacks;
        Ok(i)
    }

    /// A clean sample as near φ as it comes: φ itself, else moved by `step`, 4 `step`, 16
    /// `step` (towards the interior), keeping the last if none is clean.
    pub fn clean_sample(&mut self, phi: f64, step: f64) -> Result<usize, DryCircleFailure> {
        let mut i = self.sample(phi, None)?;
        let mut offset = step;
        for _ in 0..3 {
            if self.samples[i].clean {
                break;
            }
            i = self.sample(phi + offset, None)?;
            offset *= 4.0;
        }
        Ok(i)
    }

    /// Keeps the last solve (at φ, with equilibrium `e`) as a sample; returns its index.
    pub(crate) fn keep(&mut self, phi: f64, e: &Equilibrium) -> usize {
        let scale = self.unit;
        for (i, c) in self.kin.contacts().iter().enumerate() {
            let s = self.slip(e, i);
            self.slips.push(s);
            self.states.push(s / scale);
            self.forces.push(if c.is_frictional() { e.forces[i].norm() / c.weight } else { 0.0 });
        }
        let n = self.v.len();
        let slips = &self.slips[self.slips.len() - n..];
        let (sum, sum_sq) = self.driven.iter().fold((0.0, 0.0), |(s, q), &i| (s + slips[i], q + slips[i] * slips[i]));
        let (speed, heading) = self.travel(phi, &e.omega);
        self.samples.push(Sample { phi, set: self.set(), clean: true, speed, heading, sum, sum_sq });
        self.samples.len() - 1
    }
}
