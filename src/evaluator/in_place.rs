//! The linear paths without heap allocation (the design loop; docs/models.md, "Design
//! optimisation"): each thread keeps one K, one linear response and one circle response and
//! rebuilds them in place ([`Kinematics::rebuild`], [`LinearResponse::rebuild`]), so that
//! after its first evaluation a thread allocates nothing. The metrics are those of
//! [`Evaluator::metrics`] on the same layout, by the same functions in the same order.

use std::cell::RefCell;

use nalgebra::Vector3;

use super::{Evaluator, Path};
use crate::geometry::{Roller, frames};
use crate::inline::INLINE_CONTACTS;
use crate::metrics::{self, Metrics};
use crate::model::{CircleResponse, DrivePolicy, Kinematics, LinearResponse, SlipLaw};

/// One thread's storage for the design loop.
struct Scratch {
    rollers: Vec<Roller>,
    /// The contact normals q̂_i, where the circle response is built without K.
    normals: Vec<Vector3<f64>>,
    kin: Kinematics,
    response: LinearResponse,
    circle: CircleResponse,
}

impl Scratch {
    /// Storage sized for [`INLINE_CONTACTS`] contacts on both paths (with and without K), so
    /// that neither allocates later, whichever the first evaluations take.
    fn new() -> Self {
        let rollers = [Roller::new(0.0, 0.0, 0.0); INLINE_CONTACTS];
        let kin = Kinematics::of_rollers(1.0, &rollers);
        let response = LinearResponse::new(&kin, DrivePolicy::Tangent, false);
        let circle = CircleResponse::new(&kin, DrivePolicy::Tangent, false);
        let normals = Vec::with_capacity(INLINE_CONTACTS);
        Scratch { rollers: Vec::with_capacity(INLINE_CONTACTS), normals, kin, response, circle }
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::new());
}

impl Evaluator<'_> {
    /// The metrics of the layout of sphere radius `radius` whose contacts `rollers` writes
    /// (into a cleared list), handed to `score` with the contacts and their unit normals, where
    /// the first path is linear ([`Path::LinearCircle`], [`Path::LinearColumns`]); `None`
    /// otherwise (and on a thread already inside this call). Under `exact` over the circle, the
    /// circle response is built without K where D is regular.
    pub fn in_place<R>(
        &self,
        radius: f64,
        rollers: impl FnOnce(&mut Vec<Roller>),
        score: impl FnOnce(&[Roller], &Metrics, &dyn Fn(usize) -> Vector3<f64>) -> R,
    ) -> Option<R> {
        let motions = self.motions()?;
        let circle = match self.paths.first()? {
            Path::LinearCircle => true,
            Path::LinearColumns => false,
            _ => return None,
        };
        SCRATCH.with(|scratch| {
            let mut s = scratch.try_borrow_mut().ok()?;
            let s = &mut *s;
            s.rollers.clear();
            rollers(&mut s.rollers);
            let (drive, free_spin) = (self.model.drive, motions.free_spin);
            let fused = drive == DrivePolicy::Exact && circle && {
                s.normals.clear();
                let frames = frames(&s.rollers).inspect(|f| s.normals.push(f.normal));
                s.circle.rebuild_exact_of_rollers(radius, &s.rollers, frames, free_spin)
            };
            if !fused {
                s.kin.rebuild(radius, &s.rollers);
            }
            let over_circle = circle.then(|| {
                if !fused {
                    s.circle.rebuild(&s.kin, drive, free_spin);
                }
                metrics::over_circle(&s.circle, motions)
            });
            let m = match over_circle.flatten() {
                Some(m) => m,
                None => {
                    if fused {
                        s.kin.rebuild(radius, &s.rollers);
                    }
                    if !self.model.slip.rebuild_linear_response(&s.kin, drive, free_spin, &mut s.response) {
                        return None;
                    }
                    Metrics::sampled(&metrics::lanes::linear_stats(&s.response, motions))
                }
            };
            let normal = |i: usize| if fused { s.normals[i] } else { s.kin.contacts()[i].frame.normal };
            Some(score(&s.rollers, &m, &normal))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::{CommandSet, Headings, MotionSpec, Motions, Spin};
    use crate::geometry::Layout;
    use crate::model::{Model, SlipModel};

    /// The in-place metrics are those of the allocating path (K, the contacts and the
    /// responses built afresh) on random three-roller layouts (holding angles 20°-60°), over the circle (with and
    /// without K: `exact` and `tangent`) and column-wise over sampled headings.
    #[test]
    fn the_in_place_metrics_are_the_allocating_ones() {
        let spec = |headings, spin| MotionSpec { speed: 1.0, spin, headings };
        let sets = [
            spec(Headings::All, Spin::Fixed(0.0)),
            spec(Headings::All, Spin::Free),
            spec(Headings::All, Spin::List(vec![-3.0, 2.0])),
            spec(Headings::Sweep { from: 0.0, to: 360.0, count: 36 }, Spin::Fixed(1.0)),
        ];
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for drive in [DrivePolicy::Exact, DrivePolicy::Tangent] {
            let model = Model { slip: SlipModel::LeastSquares, drive };
            for spec in &sets {
                let commands = CommandSet::Motions(Motions::from_spec(spec.clone()));
                let eval = Evaluator::new(model, &commands);
                for _ in 0..20 {
                    let rollers: Vec<Roller> =
                        (0..3).map(|_| Roller::new(6.3 * next(), 0.35 + 0.7 * next(), 3.1 * next() - 1.55)).collect();
                    let wanted = eval.metrics(&Kinematics::new(&Layout::new(0.1, rollers.clone()))).unwrap();
                    let got = eval.in_place(0.1, |r| r.extend_from_slice(&rollers), |_, m, _| *m);
                    // The free spin of the exact drive is chosen per command: no linear path.
                    if model.spin_per_command(spec.spin == Spin::Free) {
                        assert!(got.is_none());
                        continue;
                    }
                    let got = got.unwrap();
                    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300);
                    let (g, w) = (got.slips.iter().chain(got.slip_ratios.iter().flatten()), wanted.slips.iter());
                    let w = w.chain(wanted.slip_ratios.iter().flatten());
                    assert!(g.zip(w).all(|(a, b)| close(*a, *b)), "{drive:?} {spec:?}: {got:?} vs {wanted:?}");
                    assert_eq!(got.infeasible_commands, wanted.infeasible_commands, "{got:?} vs {wanted:?}");
                    assert_eq!(got.every_heading, wanted.every_heading);
                    let t = |m: &Metrics| m.min_transmission.unwrap_or(0.0);
                    assert!(close(t(&got), t(&wanted)), "{got:?} vs {wanted:?}");
                }
            }
        }
    }
}
