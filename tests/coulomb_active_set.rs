//! The active-set dry-friction solver (`coulomb::active_set`) against the cone program
//! (`coulomb::cone`, clarabel) on random and degenerate layouts: same dissipation, same ω where the minimiser is unique,
//! every answer certified, fallbacks rare; and the paper's patterns at every heading.
//! `SEED=… CASES=…` run other or longer random samples (default: seed 16, 10⁴ cases).

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spheredrive::commands::{CommandSet, WantedMotion};
use spheredrive::model::coulomb::certificate::certify;
use spheredrive::model::coulomb::{self, active_set, cone};
use spheredrive::model::{Contact, Equilibrium, WarmStart};
use spheredrive::simulation::summarize;
use spheredrive::{ContactKind, Kinematics, Layout, Model, Roller, Simulation, SlipModel};

/// The active-set solve from a cold start (no sticking set) or from `warm`.
fn solve(kin: &Kinematics, v: &[f64], warm: Option<&[bool]>) -> Result<Equilibrium, active_set::Uncertified> {
    let mut active = warm.map_or_else(Vec::new, <[bool]>::to_vec);
    active_set::solve(kin, v, &mut active)
}

/// The certified solve (the active set, else the cone program) and whether it fell back.
fn coulomb_certified(kin: &Kinematics, v: &[f64], warm: Option<&[bool]>) -> (Equilibrium, bool) {
    let mut start = WarmStart { active: warm.map_or_else(Vec::new, <[bool]>::to_vec), ..WarmStart::default() };
    let e = coulomb::solve_warm(kin, v, &mut start).unwrap();
    (e, start.fallbacks > 0)
}

fn coulomb(kin: &Kinematics, v: &[f64]) -> Result<Equilibrium, spheredrive::model::SolveFailure> {
    cone::solve(kin, v)
}

/// Φ(ω) = Σ c_i ‖Π_i ζ_i(ω)‖, the dissipated power.
fn dissipation(kin: &Kinematics, v: &[f64], omega: &Vector3<f64>) -> f64 {
    kin.contacts().iter().zip(v).map(|(c, vi)| c.weight * c.slip(omega, *vi).norm()).sum()
}

fn kind(rng: &mut StdRng) -> ContactKind {
    match rng.random_range(0..20) {
        0..10 => ContactKind::Roller,
        10..17 => ContactKind::Omni,
        _ => ContactKind::Support,
    }
}

fn weight(rng: &mut StdRng) -> f64 {
    if rng.random_bool(0.12) { 0.0 } else { rng.random_range(0.2..3.0) }
}

fn random_contact(rng: &mut StdRng, azimuth: f64, elevation: f64, tilt: f64) -> Roller {
    Roller::new(azimuth, elevation, tilt).with_kind(kind(rng)).with_weight(weight(rng))
}

/// A contact of a recorded case (angles in radians).
fn contact(azimuth: f64, elevation: f64, tilt: f64, kind: ContactKind, weight: f64) -> Roller {
    Roller::new(azimuth, elevation, tilt).with_kind(kind).with_weight(weight)
}

fn angle(rng: &mut StdRng, half: f64) -> f64 {
    rng.random_range(-half..half).to_radians()
}

/// A point of the sphere given as a unit vector, as (azimuth, elevation).
fn angles_of(p: &Vector3<f64>) -> (f64, f64) {
    (p.y.atan2(p.x), p.z.clamp(-1.0, 1.0).asin())
}

/// Which family a random case belongs to (for the report).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Family {
    General,
    Coincident,
    GreatCircle,
    PatternIv,
}

fn random_layout(rng: &mut StdRng, family: Family) -> Layout {
    let r = rng.random_range(0.03..0.3);
    let n = rng.random_range(1..=8);
    let rollers = match family {
        Family::General => (0..n)
            .map(|_| {
                let (a, e, t) = (angle(rng, 180.0), angle(rng, 85.0), angle(rng, 180.0));
                random_contact(rng, a, e, t)
            })
            .collect(),
        Family::Coincident => {
            // One to three distinct points, every contact at one of them.
            let points: Vec<(f64, f64)> =
                (0..rng.random_range(1..=3)).map(|_| (angle(rng, 180.0), angle(rng, 85.0))).collect();
            (0..n)
                .map(|_| {
                    let (a, e) = points[rng.random_range(0..points.len())];
                    let tilt = if rng.random_bool(0.3) { 0.0 } else { angle(rng, 180.0) };
                    random_contact(rng, a, e, tilt)
                })
                .collect()
        }
        Family::GreatCircle => {
            // The equator (with tilt 0 or 90° for every contact half of the time) or a tilted circle.
            let equator = rng.random_bool(0.5);
            let axis = if equator {
                Vector3::z()
            } else {
                Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                    .normalize()
            };
            let base = axis.cross(&Vector3::new(0.3, -0.7, 0.2)).normalize();
            let other = axis.cross(&base);
            let shared = match rng.random_range(0..3) {
                0 => Some(0.0),
                1 => Some(90f64.to_radians()),
                _ => None,
            };
            (0..n)
                .map(|_| {
                    let t = angle(rng, 180.0);
                    let p = base * t.cos() + other * t.sin();
                    let (a, e) = angles_of(&p);
                    let tilt = shared.filter(|_| equator).unwrap_or_else(|| angle(rng, 180.0));
                    random_contact(rng, a, e, tilt)
                })
                .collect()
        }
        Family::PatternIv => {
            return Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0));
        }
    };
    Layout::new(r, rollers)
}

fn random_speeds(rng: &mut StdRng, layout: &Layout, family: Family) -> Vec<f64> {
    let n = layout.len();
    if family == Family::PatternIv {
        let p: f64 = rng.random_range(0.0..360.0f64).to_radians();
        return vec![(p + 240f64.to_radians()).sin(), (p + 120f64.to_radians()).sin(), p.sin()];
    }
    let mut v: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
    match rng.random_range(0..20) {
        0 => v.iter_mut().for_each(|x| *x = 0.0),
        1..4 => v.iter_mut().for_each(|x| {
            if rng.random_bool(0.4) {
                *x = 0.0
            }
        }),
        4..7 => {
            // Speeds the sphere can follow without slip, for all or for some contacts.
            let w0 = Vector3::new(
                rng.random_range(-10.0..10.0),
                rng.random_range(-10.0..10.0),
                rng.random_range(-10.0..10.0),
            );
            let all = rng.random_bool(0.5);
            for (x, ro) in v.iter_mut().zip(&layout.rollers) {
                if all || rng.random_bool(0.5) {
                    *x = -layout.radius * ro.frame().axis.dot(&w0);
                }
            }
        }
        _ => {}
    }
    v
}

/// Rows of Π_i ζ_i as functions of u = r ω (drive −η, lateral e for rollers).
fn rows(c: &Contact) -> Vec<Vector3<f64>> {
    match c.kind {
        ContactKind::Roller => vec![-c.frame.axis, c.frame.surface],
        ContactKind::Omni => vec![-c.frame.axis],
        ContactKind::Support => vec![],
    }
}

/// How fast the dissipation grows away from a certainly unique minimiser, in u = r ω / V:
/// `kappa`, a lower bound of its first-order growth off the free directions (the smallest
/// margin c_i − ‖F_i‖ of a sticking force times the smallest singular value of the sticking
/// rows), and `lambda`, the smallest eigenvalue of the sliding Hessian on the free directions
/// (those the sticking rows and the undetermined directions leave). `None` unless every
/// sticking force is strictly inside its disc and `lambda` is positive with margin.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Growth {
    kappa: f64,
    lambda: f64,
}

fn growth(kin: &Kinematics, v: &[f64], s: &Equilibrium) -> Option<Growth> {
    let csum: f64 = kin.frictional().map(|(_, c)| c.weight).sum();
    let vmax = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if csum == 0.0 || vmax == 0.0 {
        return None;
    }
    let mut rows_s = Matrix3::zeros();
    let mut margin = f64::INFINITY;
    let mut hess = Matrix3::zeros();
    for (i, c) in kin.frictional() {
        let slip = c.slip(&s.omega, v[i]);
        if s.sticking[i] {
            let m = c.weight - s.forces[i].norm();
            if m <= 1e-6 * c.weight {
                return None;
            }
            margin = margin.min(m);
            for row in rows(c) {
                rows_s += row * row.transpose();
            }
        } else if c.kind == ContactKind::Roller {
            // Hessian of c ‖ζ‖ in u: c/‖ζ̄‖ Jᵀ (I − ẑẑᵀ) J with ζ̄ = ζ / V, J = [−η; e] and
            // ẑ = (⟨ζ̂, e⟩, ⟨ζ̂, η⟩): Jᵀ (−ẑ_l, ẑ_d) = ẑ_d e + ẑ_l η.
            let zbar = slip / vmax;
            let zh = zbar / zbar.norm();
            let p = c.frame.surface * zh.dot(&c.frame.surface) + c.frame.axis * zh.dot(&c.frame.axis);
            hess += p * p.transpose() * (c.weight / zbar.norm());
        }
    }
    let fixed = kin.undetermined_directions().iter().fold(rows_s, |m, u| m + u * u.transpose());
    let eig = SymmetricEigen::new(fixed);
    let top = eig.eigenvalues.max().max(1.0);
    let free: Vec<Vector3<f64>> = (0..3)
        .filter(|&k| eig.eigenvalues[k] <= 1e-9 * top)
        .map(|k| Vector3::from(eig.eigenvectors.column(k)))
        .collect();
    let rows_eig = rows_s.symmetric_eigenvalues();
    let rows_top = rows_eig.max();
    let smallest_row = rows_eig.iter().filter(|&&x| x > 1e-9 * rows_top.max(1.0)).fold(f64::INFINITY, |m, &x| m.min(x));
    let kappa = if smallest_row.is_finite() { margin * smallest_row.sqrt() } else { f64::INFINITY };
    let k = free.len();
    let lambda = if k == 0 {
        f64::INFINITY
    } else {
        let hf = nalgebra::DMatrix::from_fn(k, k, |a, b| free[a].dot(&(hess * free[b])));
        hf.symmetric_eigenvalues().min()
    };
    (lambda >= 1e-4 * csum).then_some(Growth { kappa, lambda })
}

#[derive(Debug, Default)]
struct Stats {
    cases: usize,
    /// Unique minimisers where clarabel's dissipation excess bounds its ω error below 1e-9.
    tight: usize,
    max_omega_tight: f64,
    /// The other unique minimisers: ω error against the bound from clarabel's excess.
    loose: usize,
    max_omega_loose: f64,
    max_omega_over_bound: f64,
    fallbacks: usize,
    fallbacks_by_family: [usize; 4],
    max_rel_higher: f64,
    max_rel_lower: f64,
    worst_omega_case: Option<(Layout, Vec<f64>)>,
    worst_lower_case: Option<(Layout, Vec<f64>, f64, f64)>,
}

/// Checks one fast answer against clarabel's.
fn compare(kin: &Kinematics, v: &[f64], fast: &Equilibrium, clar: &Equilibrium, layout: &Layout, st: &mut Stats) {
    assert_eq!(certify(kin, v, fast), Ok(()), "returned but not certified: {layout:?} {v:?}");
    let csum: f64 = kin.frictional().map(|(_, c)| c.weight).sum();
    let vmax = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (ff, fc) = (dissipation(kin, v, &fast.omega), dissipation(kin, v, &clar.omega));
    // Relative to Φ, or where Φ is near zero (everything sticks) to 1e-3 Σ c_i V with the
    // speed scale V = max(|v_i|, r ‖ω‖) (the round-off of the slips is ~1e-16 V).
    let speed = vmax.max(kin.radius() * clar.omega.norm());
    let denom = fc.max(1e-3 * csum * speed).max(f64::MIN_POSITIVE);
    let rel = (ff - fc) / denom;
    assert!(rel <= 1e-10, "fast dissipation {ff} above clarabel's {fc} (rel {rel:e}): {layout:?} {v:?}");
    st.max_rel_higher = st.max_rel_higher.max(rel);
    if -rel > st.max_rel_lower {
        st.max_rel_lower = -rel;
        st.worst_lower_case = Some((layout.clone(), v.to_vec(), ff, fc));
    }
    // ω in units of V / r (u = r ω / V). Where the minimiser is unique, an answer δ above the
    // minimum in dissipation lies at most ≈ δ/κ + √(2δ/λ) from it: a 1e-12 dissipation gap
    // leaves ω open by ~1e-6 along free (smoothly curved) directions, by ~1e-12/κ at a vertex.
    // Where that bound is below 1e-9, ω must agree to 1e-8; elsewhere within 10× the bound.
    let d = (fast.omega - clar.omega).norm() * kin.radius() / vmax.max(f64::MIN_POSITIVE);
    if let Some(g) = growth(kin, v, fast) {
        // Clarabel's excess over the minimum: over the fast answer, plus what the certificate
        // leaves open about the fast answer (its 1e-12 Σ c V gap).
        let excess = ((fc - ff).max(0.0) + 1e-12 * csum * speed) / vmax;
        let bound = excess / g.kappa + (2.0 * excess / g.lambda).sqrt();
        if bound <= 1e-9 {
            st.tight += 1;
            if d > st.max_omega_tight {
                st.max_omega_tight = d;
                st.worst_omega_case = Some((layout.clone(), v.to_vec()));
            }
            assert!(
                d <= 1e-8,
                "ω differs by {d:e} at a well-conditioned unique minimiser: {layout:?} {v:?}\n{fast:?}\n{clar:?}"
            );
        } else {
            st.loose += 1;
            st.max_omega_loose = st.max_omega_loose.max(d);
            st.max_omega_over_bound = st.max_omega_over_bound.max(d / bound);
            assert!(
                d <= 10.0 * bound + 1e-8,
                "ω differs by {d:e} at a unique minimiser (bound {bound:e}, {g:?}, excess {excess:e}, ff {ff:e} fc {fc:e}): {layout:?} {v:?}\n{fast:?}\n{clar:?}"
            );
        }
    }
}

#[test]
fn fast_solver_matches_clarabel_on_random_and_degenerate_layouts() {
    let mut rng = StdRng::seed_from_u64(std::env::var("SEED").map_or(16, |s| s.parse().unwrap()));
    let mut st = Stats::default();
    let families = [Family::General, Family::Coincident, Family::GreatCircle, Family::PatternIv];
    let cases = std::env::var("CASES").map_or(10_000, |s| s.parse().unwrap());
    let mut solves = 0;
    for k in 0..cases {
        let fi = match k % 10 {
            0..6 => 0,
            6 | 7 => 1,
            8 => 2,
            _ => 3,
        };
        let family = families[fi];
        let layout = random_layout(&mut rng, family);
        let v = random_speeds(&mut rng, &layout, family);
        let kin = Kinematics::new(&layout);
        let clar = coulomb(&kin, &v).unwrap();
        st.cases += 1;
        // Cold, warm from clarabel's sticking set, warm from a random set.
        let random_warm: Vec<bool> = (0..layout.len()).map(|_| rng.random_bool(0.3)).collect();
        for warm in [None, Some(clar.sticking.as_slice()), Some(random_warm.as_slice())] {
            solves += 1;
            let (fast, fell_back) = coulomb_certified(&kin, &v, warm);
            if fell_back {
                st.fallbacks += 1;
                st.fallbacks_by_family[fi] += 1;
                if st.fallbacks <= 5 {
                    eprintln!(
                        "fallback ({family:?}, warm {warm:?}): {:?}\n  {layout:?}\n  {v:?}",
                        solve(&kin, &v, warm).err()
                    );
                }
                continue;
            }
            compare(&kin, &v, &fast, &clar, &layout, &mut st);
        }
    }
    eprintln!(
        "{} cases, {solves} fast solves: fallbacks {} {:?}; dissipation fast − clarabel: at most {:.2e} higher, \
         at most {:.2e} lower (relative); ω difference (units V/r): at most {:.2e} over {} unique minimisers \
         where clarabel is accurate to 1e-9, at most {:.2e} over {} others (at most {:.3} of the bound)",
        st.cases,
        st.fallbacks,
        st.fallbacks_by_family,
        st.max_rel_higher,
        st.max_rel_lower,
        st.max_omega_tight,
        st.tight,
        st.max_omega_loose,
        st.loose,
        st.max_omega_over_bound
    );
    if let Some((l, v, ff, fc)) = &st.worst_lower_case {
        eprintln!("largest clarabel excess: fast {ff} vs clarabel {fc}: {l:?} {v:?}");
    }
    if let Some((l, v)) = &st.worst_omega_case {
        eprintln!("largest ω difference: {l:?} {v:?}");
    }
    assert!((st.fallbacks as f64) < 0.01 * solves as f64, "{} fallbacks in {solves} solves", st.fallbacks);
}

#[test]
fn paper_patterns_keep_full_speed_with_one_roller_sticking_between_multiples_of_60_degrees() {
    for elevation in [10.0f64, 20.0, 30.0] {
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), elevation.to_radians(), 0.0));
        let kin = Kinematics::new(&layout);
        let mut warm: Option<Vec<bool>> = None;
        for phi in 0..360 {
            let p = (phi as f64).to_radians();
            let v = [(p + 240f64.to_radians()).sin(), (p + 120f64.to_radians()).sin(), p.sin()];
            for start in [None, warm.as_deref()] {
                let sol = solve(&kin, &v, start).unwrap_or_else(|e| panic!("θ2 {elevation}, φ {phi}: {e}"));
                let speed = 0.1 * sol.omega.xy().norm();
                assert!((speed - 1.0).abs() < 1e-9, "θ2 {elevation}, φ {phi}: speed {speed}");
                // One roller sticks; at multiples of 60° (one speed zero, the others opposite)
                // two do, as under clarabel.
                let stuck = sol.sticking.iter().filter(|&&s| s).count();
                let expected = if phi % 60 == 0 { 2 } else { 1 };
                assert_eq!(stuck, expected, "θ2 {elevation}, φ {phi}: {:?}", sol.sticking);
                assert_eq!(coulomb(&kin, &v).unwrap().sticking, sol.sticking, "θ2 {elevation}, φ {phi}");
            }
            warm = Some(solve(&kin, &v, warm.as_deref()).unwrap().sticking);
        }
    }
}

#[test]
fn larger_layouts_match_clarabel() {
    // Beyond the inline capacity (8 contacts) the solver keeps its terms on the heap.
    let mut rng = StdRng::seed_from_u64(17);
    let mut fallbacks = 0;
    for _ in 0..300 {
        let n = rng.random_range(9..=24);
        let rollers = (0..n)
            .map(|_| {
                let (a, e, t) = (angle(&mut rng, 180.0), angle(&mut rng, 85.0), angle(&mut rng, 180.0));
                random_contact(&mut rng, a, e, t)
            })
            .collect();
        let layout = Layout::new(rng.random_range(0.03..0.3), rollers);
        let v = random_speeds(&mut rng, &layout, Family::General);
        let kin = Kinematics::new(&layout);
        let clar = coulomb(&kin, &v).unwrap();
        for warm in [None, Some(clar.sticking.as_slice())] {
            let Ok(fast) = solve(&kin, &v, warm) else {
                fallbacks += 1;
                continue;
            };
            assert_eq!(certify(&kin, &v, &fast), Ok(()));
            let (ff, fc) = (dissipation(&kin, &v, &fast.omega), dissipation(&kin, &v, &clar.omega));
            let csum: f64 = layout.rollers.iter().map(|r| r.weight).sum();
            assert!(ff - fc <= 1e-10 * fc.max(1e-3 * csum), "{ff} vs {fc}: {layout:?} {v:?}");
        }
    }
    eprintln!("9-24 contacts: {fallbacks} fallbacks in 600 solves");
    assert!(fallbacks <= 6, "{fallbacks} fallbacks in 600 solves");
}

/// Starting points (`active_set::solve_from`: the previous answer of a sweep, an extrapolated
/// one) change where the iteration starts, not what it returns: against the cold solve on
/// random layouts of every family, with a guess near the answer, one far from it, one that is
/// not finite and a wrong sticking set, the answer is certified and dissipates as little to
/// 1e-12 of the dissipation's scale.
#[test]
fn starting_points_do_not_change_the_answer() {
    let mut rng = StdRng::seed_from_u64(23);
    let families = [Family::General, Family::Coincident, Family::GreatCircle, Family::PatternIv];
    let (mut checked, mut uncertified) = (0, 0);
    for k in 0..2000 {
        let family = families[k % 4];
        let layout = random_layout(&mut rng, family);
        let v = random_speeds(&mut rng, &layout, family);
        let kin = Kinematics::new(&layout);
        let Ok(cold) = solve(&kin, &v, None) else {
            uncertified += 1;
            continue;
        };
        let scale: f64 = kin.contacts().iter().zip(&v).map(|(c, x)| c.weight * x.abs()).sum::<f64>().max(1e-300);
        let near = cold.omega + Vector3::new(1e-3, -2e-3, 5e-4) * (1.0 + cold.omega.norm());
        let far = Vector3::new(-3.0, 7.0, 11.0) * (10.0 * (1.0 + cold.omega.norm()));
        let wrong: Vec<bool> = (0..layout.len()).map(|_| rng.random_bool(0.5)).collect();
        for (guesses, set) in [
            (vec![near], None),
            (vec![far, near], None),
            (vec![Vector3::new(f64::NAN, 0.0, 1.0)], None),
            (vec![cold.omega], Some(&wrong)),
        ] {
            let mut active = set.cloned().unwrap_or_default();
            let Ok(e) = active_set::solve_from(&kin, &v, &mut active, &guesses) else {
                uncertified += 1;
                continue;
            };
            checked += 1;
            assert_eq!(certify(&kin, &v, &e), Ok(()), "case {k}: {layout:?} {v:?}");
            let (d, d0) = (dissipation(&kin, &v, &e.omega), dissipation(&kin, &v, &cold.omega));
            assert!((d - d0).abs() <= 1e-12 * scale, "case {k}: dissipation {d} vs cold {d0}, {layout:?} {v:?}");
        }
    }
    // Uncertified solves fall back to the cone program in use; they must stay rare here.
    assert!(checked >= 7800 && uncertified <= 50, "{checked} checked, {uncertified} uncertified");
}

#[test]
fn degenerate_inputs_get_certified_answers() {
    let r = |a: f64, e: f64, t: f64| Roller::new(a.to_radians(), e.to_radians(), t.to_radians());
    let cases: Vec<(Layout, Vec<f64>)> = vec![
        // Supports only, zero weights only: no friction, the sphere rests.
        (Layout::new(0.1, vec![r(0.0, 0.0, 0.0).with_kind(ContactKind::Support)]), vec![1.0]),
        (
            Layout::new(0.1, vec![r(0.0, 0.0, 0.0).with_weight(0.0), r(120.0, 0.0, 0.0).with_weight(0.0)]),
            vec![1.0, -1.0],
        ),
        // All speeds zero.
        (Layout::symmetric(0.1, 3, r(30.0, 30.0, 0.0)), vec![0.0; 3]),
        // One roller (spin about its normal free), one omniwheel.
        (Layout::new(0.1, vec![r(10.0, 20.0, 30.0)]), vec![0.7]),
        (Layout::new(0.1, vec![r(10.0, 20.0, 30.0).with_kind(ContactKind::Omni)]), vec![0.7]),
        // Every contact at one point.
        (Layout::new(0.1, vec![r(0.0, 10.0, 0.0), r(0.0, 10.0, 0.0), r(0.0, 10.0, 30.0)]), vec![1.0, -0.5, 0.2]),
        // Omniwheels whose axes do not span (no torque about z).
        (
            Layout::new(0.1, (0..3).map(|k| r(90.0 * k as f64, 0.0, 0.0).with_kind(ContactKind::Omni)).collect()),
            vec![0.3, -0.2, 0.5],
        ),
    ];
    for (layout, v) in cases {
        let kin = Kinematics::new(&layout);
        let fast = solve(&kin, &v, None).unwrap_or_else(|e| panic!("{e}: {layout:?} {v:?}"));
        assert_eq!(certify(&kin, &v, &fast), Ok(()));
        let clar = coulomb(&kin, &v).unwrap();
        assert!(dissipation(&kin, &v, &fast.omega) <= dissipation(&kin, &v, &clar.omega) + 1e-10);
        assert_eq!(fast.sticking, clar.sticking, "{layout:?} {v:?}");
        // Minimum norm: nothing along the undetermined directions.
        for u in kin.undetermined_directions() {
            assert!(fast.omega.dot(u).abs() <= 1e-12 * (1.0 + fast.omega.norm()), "{layout:?}");
        }
    }
    let kin = Kinematics::new(&Layout::symmetric(0.1, 3, r(30.0, 30.0, 0.0)));
    assert!(solve(&kin, &[f64::NAN, 0.0, 1.0], None).is_err());
}

/// Two solves that stalled beside a contact whose slip was at round-off (4e-14 of the speeds:
/// above the zero-slip level, so the contact slid with an undefined direction), uncertified
/// before the stall rule made such a contact stick: the design holder at tilt −58.39° warm
/// from a sweep's guess (60 iterations without converging), and a seven-contact random case
/// (the fallback test's earlier case). Both are now certified, with clarabel's dissipation.
#[test]
fn a_stall_beside_a_round_off_slip_is_certified() {
    let deg = f64::to_radians;
    let holder = Layout::symmetric(0.1, 3, Roller::new(deg(30.0), deg(37.118991261), deg(-58.394510965)));
    let (r, o, s) = (ContactKind::Roller, ContactKind::Omni, ContactKind::Support);
    let random = Layout::new(
        0.14851651717912395,
        vec![
            contact(1.0432408732228466, 1.2511878794140803, 0.6692868202837815, r, 2.143706264508312),
            contact(-1.2331405869041516, -0.3286309158178452, 0.8686882125307853, r, 1.2527847518639519),
            contact(-0.02720970378151709, -0.850862623624009, 2.3882604234181417, s, 1.9550817554330107),
            contact(-1.7128164049853003, 0.5608530282805162, -0.510329933749839, o, 2.5847821493420398),
            contact(-2.0962058150571563, 1.3232158923351534, -1.8174396283273788, r, 1.4762319993211388),
            contact(-0.4946856427202663, -1.1682925140421705, 0.751598324674947, s, 1.5400597099098279),
            contact(-1.8099388066510742, 1.4377734481615299, 1.0076451766151888, o, 1.0741275274440356),
        ],
    );
    let cases = [
        (
            holder,
            vec![0.5653528658485071, -0.6881217357254887, 0.12276886987698149],
            vec![Vector3::new(-1.5068580836742553, -3.090646492669889, 2.709595521397397)],
        ),
        (random, vec![0.0, 0.0, 0.0, -1.3151748975620858, 1.4081692489769235, 0.0, 1.9070372291283704], vec![]),
    ];
    for (layout, v, guesses) in cases {
        let kin = Kinematics::new(&layout);
        let clar = coulomb(&kin, &v).unwrap();
        let least = dissipation(&kin, &v, &clar.omega);
        let mut active = Vec::new();
        let fast =
            active_set::solve_from(&kin, &v, &mut active, &guesses).unwrap_or_else(|e| panic!("{e}: {layout:?}"));
        assert_eq!(certify(&kin, &v, &fast), Ok(()));
        assert!(dissipation(&kin, &v, &fast.omega) <= least * (1.0 + 1e-10), "{layout:?}");
    }
}

#[test]
fn the_certificate_rejects_answers_that_are_not_optimal() {
    let kin = Kinematics::new(&Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0)));
    let v = [-0.5, -0.5, 1.0];
    let good = solve(&kin, &v, None).unwrap();
    assert_eq!(certify(&kin, &v, &good), Ok(()));
    // ω moved off the optimum (the sticking flags follow it): the force law or balance fails.
    let mut moved = good.clone();
    moved.omega += Vector3::new(1e-4, -2e-4, 3e-4);
    let scale = v.iter().fold(0.1 * moved.omega.norm(), |m: f64, x| m.max(x.abs()));
    moved.sticking =
        kin.contacts().iter().zip(&v).map(|(c, vi)| c.slip(&moved.omega, *vi).norm() <= 1e-6 * scale).collect();
    assert!(certify(&kin, &v, &moved).is_err());
    // A force beyond its disc, a force off its plane, a wrong sticking flag.
    let mut strong = good.clone();
    strong.forces[1] *= 1.01;
    assert!(certify(&kin, &v, &strong).is_err());
    let mut lifted = good.clone();
    lifted.forces[0] += kin.contacts()[0].frame.normal * 1e-6;
    assert!(certify(&kin, &v, &lifted).is_err());
    let mut flagged = good.clone();
    flagged.sticking[0] = !flagged.sticking[0];
    assert!(certify(&kin, &v, &flagged).is_err());
}

/// A layout whose active-set answer from a cold start is not certified (found by the random
/// test above, seed 7, 2·10⁵ cases; all seven contacts on the equator): the simulation's
/// answer is the cone program's, and `summary.fallbacks` counts it. The next command starts
/// from the cone program's sticking set and is certified.
#[test]
fn an_uncertified_answer_falls_back_to_the_cone_program_and_is_counted() {
    let (r, o, s) = (ContactKind::Roller, ContactKind::Omni, ContactKind::Support);
    let layout = Layout::new(
        0.20432998144912604,
        vec![
            contact(-0.6354496264915231, -0.0, 0.0, o, 2.227952999027828),
            contact(0.39909832941018597, -0.0, 0.0, r, 1.5360081430163204),
            contact(-2.8145316301077568, 0.0, 0.0, s, 1.8176345838588894),
            contact(-0.10575940728469711, -0.0, 0.0, r, 1.7696326730859673),
            contact(-1.894965074251482, 0.0, 0.0, o, 1.233687530608985),
            contact(-3.0609772525962176, 0.0, 0.0, o, 1.5827072985381998),
            contact(2.565607747012999, 0.0, 0.0, s, 0.34512290697319514),
        ],
    );
    let v = [
        -0.7821540228952055,
        -1.369221360823375,
        1.3725860147748137,
        -1.2448771518591113,
        -1.932792496892283,
        -1.5710060048164367,
        0.8478043113428226,
    ];
    let kin = Kinematics::new(&layout);
    assert!(solve(&kin, &v, None).is_err(), "the active set certifies this case now: pick another");
    let clar = coulomb(&kin, &v).unwrap();
    let model = Model { slip: SlipModel::Coulomb, ..Model::default() };
    let once = CommandSet::RollerSpeeds { rollers: v.len(), speeds: v.to_vec() };
    let sim = Simulation::run(&kin, &once, model).unwrap();
    assert_eq!(sim.summary.fallbacks, 1);
    assert_eq!(sim.omega(0), clar.omega);
    assert_eq!(sim.sticking(0), Some(&clar.sticking[..]));
    assert_eq!(summarize(&kin, &once, model).unwrap().fallbacks, 1);
    // Then a command whose solve from the fallback's sticking set and ω is certified (the
    // first omniwheel 10 % faster; for `v` itself that warm start is not certified either).
    let mut next = v;
    next[0] *= 1.1;
    let twice = CommandSet::RollerSpeeds { rollers: v.len(), speeds: v.iter().chain(&next).copied().collect() };
    let sim = Simulation::run(&kin, &twice, model).unwrap();
    assert_eq!(sim.summary.fallbacks, 1);
    // The second command starts from the first's answer: its sticking set and its ω.
    let mut warm = clar.sticking.clone();
    let second = active_set::solve_from(&kin, &next, &mut warm, &[clar.omega]).unwrap();
    assert_eq!(certify(&kin, &next, &second), Ok(()));
    assert_eq!(sim.omega(1), second.omega);
    let clar_next = coulomb(&kin, &next).unwrap();
    assert!(
        (dissipation(&kin, &next, &second.omega) - dissipation(&kin, &next, &clar_next.omega)).abs()
            <= 1e-10 * dissipation(&kin, &next, &clar_next.omega)
    );
    // Under least squares nothing falls back.
    assert_eq!(summarize(&kin, &twice, Model::default()).unwrap().fallbacks, 0);
}

/// The two-support dribbler's rollers (mirror images in the x-z plane) at heading 0: the
/// least dissipation is reached along a segment on which the two rollers trade slip (the
/// active set alone stops at its end, one roller sticking). The answer is the segment's point
/// of least Σ c ‖ζ‖²: by the mirror symmetry, equal slips and ω_x = ω_z = 0, with clarabel's
/// dissipation (and, there, clarabel's ω: an interior-point method ends inside the segment).
#[test]
fn a_flat_minimum_spreads_the_slip_over_the_rollers_that_share_it() {
    let deg = f64::to_radians;
    let layout = Layout::new(
        0.1105,
        vec![
            Roller::new(deg(150.0), deg(40.0), deg(20.0)),
            Roller::new(deg(210.0), deg(40.0), deg(-20.0)),
            Roller::new(0.0, deg(-25.0), 0.0).with_kind(ContactKind::Support),
        ],
    );
    let kin = Kinematics::new(&layout);
    let v = kin.tangent_speeds(&WantedMotion::new(1.0, 0.0, 0.0).omega(0.1105));
    let fast = coulomb::solve(&kin, &v).unwrap();
    assert_eq!(certify(&kin, &v, &fast), Ok(()));
    let slip = |i: usize| kin.contacts()[i].slip(&fast.omega, v[i]).norm();
    assert!(slip(0) > 1e-3 && (slip(0) - slip(1)).abs() <= 1e-12, "{} {}", slip(0), slip(1));
    assert_eq!(fast.sticking, vec![false; 3]);
    assert!(fast.omega.x.abs() <= 1e-12 * fast.omega.norm() && fast.omega.z.abs() <= 1e-12 * fast.omega.norm());
    let clar = coulomb(&kin, &v).unwrap();
    let (ff, fc) = (dissipation(&kin, &v, &fast.omega), dissipation(&kin, &v, &clar.omega));
    assert!(ff <= fc * (1.0 + 1e-12), "{ff} vs {fc}");
    assert!((fast.omega - clar.omega).norm() <= 1e-6 * clar.omega.norm(), "{:?} vs {:?}", fast.omega, clar.omega);
    // The end of the segment dissipates as little: ω + δ + α q_0 with δ = −q_0 × ζ_0 / ‖q_0‖²
    // stops roller 0 (δ × q_0 = −ζ_0), and α keeps roller 1's slip along its direction.
    let (q0, q1) = (kin.contacts()[0].point, kin.contacts()[1].point);
    let z0 = kin.contacts()[0].slip(&fast.omega, v[0]);
    let z1 = kin.contacts()[1].slip(&fast.omega, v[1]);
    let delta = -q0.cross(&z0) / q0.norm_squared();
    let across = q1.normalize().cross(&z1.normalize());
    let alpha = -across.dot(&(z1 + delta.cross(&q1))) / across.dot(&q0.cross(&q1));
    let end = fast.omega + delta + q0 * alpha;
    assert!(kin.contacts()[0].slip(&end, v[0]).norm() <= 1e-12);
    assert!((kin.contacts()[1].slip(&end, v[1]).norm() - 2.0 * slip(1)).abs() <= 1e-9 * slip(1));
    assert!((dissipation(&kin, &v, &end) - ff).abs() <= 1e-12 * ff, "{} vs {ff}", dissipation(&kin, &v, &end));
}
