//! The summary over every heading under dry friction (`metrics::dry_circle`, docs/models.md,
//! "Every heading under dry friction") against dense sampled sweeps computed independently:
//! the tangent speeds v_i = −r⟨η_i, ω_d(φ)⟩ of each heading, solved cold by the per-command
//! path (`coulomb::solve_warm` from an empty warm start, which is `coulomb::solve` with its
//! fallbacks counted).
//!
//! - Peak slip, largest and least travel speed and the largest heading error: the continuous
//!   value is at least every sample (least speed: at most) to the solver's noise, 1e-12 of the
//!   speed for certified samples and 1e-7 for the few within about 1e-6 rad of a breakpoint
//!   that the cone program answers (it is accurate to about 1e-8 there); and within 1e-7 of
//!   the best sample refined by zooming in on it (a maximum at a kink, which is where the
//!   peak often sits, lies up to slope · h/2 above the best sample; refined, up to
//!   slope · h/10⁶).
//! - Mean and RMS: the sampled means are the trapezoidal rule on a periodic, piecewise smooth
//!   function, spectrally accurate on the smooth parts, and at a kink with slope jump Δf′
//!   in error by at most h² |Δf′| / 8 (the rule's error on |x − x0| placed anywhere in a cell).
//!   The test takes Δf′ at each breakpoint the method reports from the samples two cells out
//!   on either side, or, where more, from the second differences of the samples that stand out
//!   (100 times their median: kinks of a contact that sticks for less than a spacing), and
//!   asserts agreement to twice the sum of these bounds plus 1e-11.
//! - Breakpoints: every change of the sampled sticking set lies within one spacing (plus the
//!   band where the sampled flags, slip below 1e-6 of the speeds, call a contact sticking
//!   early) of a reported breakpoint or kink, and every reported breakpoint within one spacing
//!   of a sampled change (or of another breakpoint, where two changes share a cell).

use std::f64::consts::{PI, TAU};

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spheredrive::commands::{Headings, MotionSpec, Motions, Spin, WantedMotion};
use spheredrive::evaluator::dry_circle::{self, DryArc};
use spheredrive::model::{WarmStart, coulomb};
use spheredrive::simulation::{Simulation, summarize};
use spheredrive::{CommandSet, ContactKind, DrivePolicy, Kinematics, Layout, Model, Roller, SlipModel};

/// Headings of the sampled sweeps, and random layouts, release and debug (CI runs debug).
#[cfg(not(debug_assertions))]
const SAMPLES: usize = 100_000;
#[cfg(debug_assertions)]
const SAMPLES: usize = 20_000;
#[cfg(not(debug_assertions))]
const LAYOUTS: u64 = 10;
#[cfg(debug_assertions)]
const LAYOUTS: u64 = 4;

const DRY: Model = Model { slip: SlipModel::Coulomb, drive: DrivePolicy::Tangent };

/// A random layout of 1-8 contacts of every kind (at least one driven), weights 0.3-2.
fn random_layout(rng: &mut StdRng) -> Layout {
    let n = rng.random_range(1..=8);
    let kinds = [ContactKind::Roller, ContactKind::Omni, ContactKind::Support];
    let rollers = (0..n)
        .map(|k| {
            let kind = if k == 0 { ContactKind::Roller } else { kinds[rng.random_range(0..3)] };
            let (a, e, t) = (rng.random_range(-PI..PI), rng.random_range(-1.0..1.0), rng.random_range(-PI..PI));
            Roller::new(a, e, t).with_kind(kind).with_weight(rng.random_range(0.3..2.0))
        })
        .collect();
    Layout::new(0.1, rollers)
}

/// One sampled heading: every driven contact's slip speed, ‖V‖, the heading error (rad), the
/// sticking flags, and whether the cone program answered.
struct Sample {
    slips: Vec<f64>,
    speed: f64,
    heading: f64,
    sticking: Vec<bool>,
    /// The slip speed of every contact (0 for supports), by layout index.
    each: Vec<f64>,
    fallback: bool,
}

fn sample(kin: &Kinematics, rows: &[nalgebra::Vector3<f64>], phi: f64, spin: f64) -> Sample {
    let wanted = WantedMotion::new(1.0, phi.to_degrees(), spin);
    let omega_d = wanted.omega(kin.radius());
    let v: Vec<f64> = rows.iter().map(|h| h.dot(&omega_d)).collect();
    let mut warm = WarmStart::default();
    let e = coulomb::solve_warm(kin, &v, &mut warm).expect("the per-command solve answers");
    let each: Vec<f64> = kin.contacts().iter().zip(&v).map(|(c, &vi)| c.slip(&e.omega, vi).norm()).collect();
    let slips = kin.contacts().iter().zip(&each).filter(|(c, _)| c.is_driven()).map(|(_, &s)| s);
    let vel = nalgebra::Vector2::new(e.omega.y, -e.omega.x) * kin.radius();
    let d = wanted.direction;
    let heading = if vel.norm() > 0.0 { (vel.x * d.y - vel.y * d.x).abs().atan2(vel.dot(&d)) } else { PI };
    let slips = slips.collect();
    Sample { slips, speed: vel.norm(), heading, sticking: e.sticking, each, fallback: warm.fallbacks > 0 }
}

fn sweep(kin: &Kinematics, spin: f64, n: usize) -> Vec<Sample> {
    let rows = kin.speed_rows(DrivePolicy::Tangent);
    (0..n).map(|k| sample(kin, &rows, TAU * k as f64 / n as f64, spin)).collect()
}

/// The largest f over the samples, refined by zooming in three times on the best with 200
/// samples across the two cells (then sub-cells) about it: to within h/10⁶ of a maximum at a
/// kink, where the samples alone can miss it by slope · h/2.
fn refined_max(kin: &Kinematics, spin: f64, samples: &[Sample], f: impl Fn(&Sample) -> f64) -> f64 {
    let n = samples.len();
    let (k, mut best) =
        samples.iter().map(&f).enumerate().fold((0, f64::NEG_INFINITY), |m, (k, x)| if x > m.1 { (k, x) } else { m });
    let rows = kin.speed_rows(DrivePolicy::Tangent);
    let (mut phi, mut h) = (TAU * k as f64 / n as f64, TAU / n as f64);
    for _ in 0..3 {
        let mut at = phi;
        for j in 0..=200 {
            let x = phi - h + h * j as f64 / 100.0;
            let v = f(&sample(kin, &rows, x, spin));
            if v > best {
                (best, at) = (v, x);
            }
        }
        (phi, h) = (at, h / 100.0);
    }
    best
}

/// The samples' slack for "at least every sample": solver noise, larger where the cone program answered.
fn slack(s: &Sample) -> f64 {
    if s.fallback { 1e-7 } else { 1e-12 }
}

fn check_extrema(kin: &Kinematics, spin: f64, arc: &DryArc, samples: &[Sample], label: &str) -> f64 {
    let c = &arc.summary;
    type Metric = (&'static str, f64, fn(&Sample) -> f64);
    let metrics: [Metric; 4] = [
        ("peak slip", c.peak_slip, |s| s.slips.iter().copied().fold(0.0, f64::max)),
        ("max speed", c.max_speed, |s| s.speed),
        ("min speed", -c.min_speed, |s| -s.speed),
        ("heading error", c.max_heading_error.to_radians(), |s| s.heading),
    ];
    let mut worst = 0.0f64;
    for (name, exact, f) in metrics {
        for s in samples {
            assert!(exact >= f(s) - slack(s), "{label}: {name} {exact} below a sample {}", f(s));
        }
        let refined = refined_max(kin, spin, samples, f);
        let gap = exact - refined;
        assert!(gap.abs() <= 1e-7, "{label}: {name} {exact} vs refined samples {refined} ({gap:e})");
        worst = worst.max(gap.abs());
    }
    worst
}

/// |exact − sampled| of the mean and of the mean square, each against its bound.
fn check_means(arc: &DryArc, samples: &[Sample], label: &str) -> (f64, f64) {
    let n = samples.len();
    let m = samples[0].slips.len().max(1) as f64;
    let sum = |s: &Sample| s.slips.iter().sum::<f64>();
    let sum_sq = |s: &Sample| s.slips.iter().map(|x| x * x).sum::<f64>();
    let mean: f64 = samples.iter().map(sum).sum::<f64>() / (n as f64 * m);
    let mean_sq: f64 = samples.iter().map(sum_sq).sum::<f64>() / (n as f64 * m);
    // The trapezoidal rule's error at each reported kink: h² |Δf′| / 8, over 2π m.
    let h = TAU / n as f64;
    let jump = |f: &dyn Fn(&Sample) -> f64, phi: f64| {
        let k = (phi / h).floor() as isize;
        let at = |j: isize| f(&samples[(k + j).rem_euclid(n as isize) as usize]);
        ((at(3) - at(2)) - (at(-1) - at(-2))).abs() / h
    };
    // Kinks the samples show themselves (a contact that sticks for less than a spacing, whose
    // sets no sample sees): second differences far above the median, |Δf′| ≈ |Δ²f| / h.
    let shown = |f: &dyn Fn(&Sample) -> f64| {
        let d2: Vec<f64> = (0..n)
            .map(|k| (f(&samples[(k + 1) % n]) - 2.0 * f(&samples[k]) + f(&samples[(k + n - 1) % n])).abs())
            .collect();
        let mut sorted = d2.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[n / 2];
        d2.iter().filter(|&&x| x > 100.0 * median).sum::<f64>() / h
    };
    let bound = |f: &dyn Fn(&Sample) -> f64| {
        let reported = arc.breakpoints.iter().map(|b| jump(f, b.heading)).sum::<f64>();
        reported.max(shown(f)) * h * h / 8.0 / (TAU * m)
    };
    let c = &arc.summary;
    let (e1, e2) = ((c.mean_slip - mean).abs(), (c.rms_slip * c.rms_slip - mean_sq).abs());
    let (b1, b2) = (2.0 * bound(&sum) + 1e-11, 2.0 * bound(&sum_sq) + 1e-11);
    assert!(e1 <= b1, "{label}: mean {} vs sampled {mean}: {e1:e} > {b1:e}", c.mean_slip);
    assert!(e2 <= b2, "{label}: mean square {} vs sampled {mean_sq}: {e2:e} > {b2:e}", c.rms_slip.powi(2));
    (e1, e2)
}

/// Sampled sticking-set changes and reported breakpoints (or kinks, where a slip passes zero)
/// match: within one spacing, plus, for a sampled change, the width of the band where the
/// sampled flags call a contact sticking early (its slip below 1e-6 of the speed scale, up to
/// 1e-6 / |s′| rad from where it vanishes, s′ from the samples).
fn check_breakpoints(arc: &DryArc, samples: &[Sample], label: &str) {
    let n = samples.len();
    let h = TAU / n as f64;
    let near = |a: f64, b: f64, tol: f64| {
        let d = (a - b).rem_euclid(TAU);
        d.min(TAU - d) <= tol
    };
    let cuts: Vec<f64> = arc.breakpoints.iter().map(|b| b.heading).chain(arc.kinks.iter().copied()).collect();
    let mut changes = Vec::new();
    for k in 0..n {
        let (before, after) = (&samples[(k + n - 1) % n], &samples[k]);
        if before.sticking == after.sticking {
            continue;
        }
        // The least slope of the slips of the contacts whose flags change, two cells out.
        let slope = |j: usize| {
            let at = |i: isize| samples[(k as isize + i).rem_euclid(n as isize) as usize].each[j];
            ((at(3) - at(2)).abs()).max((at(-3) - at(-2)).abs()) / h
        };
        let flips = (0..before.sticking.len()).filter(|&i| before.sticking[i] != after.sticking[i]);
        let least = flips.map(slope).fold(f64::INFINITY, f64::min);
        let band = if least.is_finite() && least > 0.0 { 2e-6 / least } else { 0.0 };
        let c = h * (k as f64 - 0.5);
        changes.push(c);
        assert!(
            cuts.iter().any(|&b| near(b, c, h + band)),
            "{label}: sampled change at {c} rad has no breakpoint within {:e}",
            h + band
        );
    }
    for b in &arc.breakpoints {
        let paired = changes.iter().any(|&c| near(b.heading, c, h));
        let twin = arc.breakpoints.iter().any(|o| o != b && near(o.heading, b.heading, h));
        assert!(paired || twin, "{label}: breakpoint at {} rad without a sampled change", b.heading);
        assert!(b.spread <= 1e-9, "{label}: breakpoint at {} rad known to {:e} only", b.heading, b.spread);
    }
}

#[test]
fn random_layouts_match_dense_sampled_sweeps() {
    let mut rng = StdRng::seed_from_u64(16);
    let (mut peak_gap, mut mean_gap, mut sq_gap, mut breakpoints) = (0.0f64, 0.0f64, 0.0f64, 0);
    for case in 0..LAYOUTS {
        let layout = random_layout(&mut rng);
        let kin = Kinematics::new(&layout);
        let spin = if case % 2 == 0 { 0.0 } else { rng.random_range(-6.0..6.0) };
        let label = format!("layout {case} ({} contacts, spin {spin:.3})", layout.len());
        let t = std::time::Instant::now();
        let arc = dry_circle::over_arc(&kin, false, 1.0, spin, 0.0, TAU).unwrap_or_else(|e| panic!("{label}: {e}"));
        let dt = t.elapsed();
        let samples = sweep(&kin, spin, SAMPLES);
        let fallbacks = samples.iter().filter(|s| s.fallback).count();
        eprintln!(
            "{label}: {} solves in {dt:?}, {} breakpoints, {fallbacks} sampled fallbacks",
            arc.solves,
            arc.breakpoints.len()
        );
        peak_gap = peak_gap.max(check_extrema(&kin, spin, &arc, &samples, &label));
        let (e1, e2) = check_means(&arc, &samples, &label);
        (mean_gap, sq_gap) = (mean_gap.max(e1), sq_gap.max(e2));
        check_breakpoints(&arc, &samples, &label);
        breakpoints += arc.breakpoints.len();
    }
    eprintln!(
        "{LAYOUTS} layouts, {SAMPLES} samples: worst extremum gap {peak_gap:e}, mean {mean_gap:e}, mean square {sq_gap:e}, {breakpoints} breakpoints"
    );
}

/// Below this fraction of |V| the least speed of [`dry_circle::peak`] may miss a dip between
/// its samples (its documented limit: a ball that nearly stops; the design search then takes
/// the full period), by at most [`STOPPED_MISS`] |V| (the worst of a one-off run on 400
/// random layouts: 0.008, all below 0.11 |V|).
const NEARLY_STOPPED: f64 = 0.2;
const STOPPED_MISS: f64 = 0.01;

/// The peak slip and the least speed alone (`dry_circle::peak`, the design search's cost
/// under `peak-slip`, without the quadrature's samples) against dense sampled sweeps on
/// random layouts of 1-8 contacts: the peak at least every sample and within 1e-7 of the
/// refined best sample, like the full summary's; the least speed at most every sample and
/// within 1e-7 of the refined least one, except where that is below [`NEARLY_STOPPED`] |V|,
/// where it may lie up to [`STOPPED_MISS`] |V| above it (never below it).
#[test]
fn the_peak_alone_matches_dense_sampled_sweeps() {
    let mut rng = StdRng::seed_from_u64(61);
    let (mut nearly_stopped, mut missed, mut solves) = (0, 0, (0, 0));
    for case in 0..3 * LAYOUTS {
        let layout = random_layout(&mut rng);
        let kin = Kinematics::new(&layout);
        let spin = if case % 2 == 0 { 0.0 } else { rng.random_range(-6.0..6.0) };
        let label = format!("layout {case} ({} contacts, spin {spin:.3})", layout.len());
        let peak =
            dry_circle::peak::over_arc(&kin, false, 1.0, spin, 0.0, TAU).unwrap_or_else(|e| panic!("{label}: {e}"));
        let full = dry_circle::over_arc(&kin, false, 1.0, spin, 0.0, TAU).unwrap_or_else(|e| panic!("{label}: {e}"));
        solves = (solves.0 + peak.solves, solves.1 + full.solves);
        let samples = sweep(&kin, spin, SAMPLES / 10);
        let slips = |s: &Sample| s.slips.iter().copied().fold(0.0, f64::max);
        for s in &samples {
            assert!(
                peak.peak_slip >= slips(s) - slack(s),
                "{label}: peak {} below a sample {}",
                peak.peak_slip,
                slips(s)
            );
        }
        let refined = refined_max(&kin, spin, &samples, slips);
        assert!(
            (peak.peak_slip - refined).abs() <= 1e-7,
            "{label}: peak {} vs refined samples {refined}",
            peak.peak_slip
        );
        let least = -refined_max(&kin, spin, &samples, |s| -s.speed);
        let stopped = least < NEARLY_STOPPED;
        nearly_stopped += usize::from(stopped);
        let above = peak.min_speed - least;
        if stopped && above > 1e-7 {
            assert!(above <= STOPPED_MISS, "{label}: least speed {} vs refined samples {least}", peak.min_speed);
            missed += 1;
            continue;
        }
        for s in &samples {
            assert!(
                peak.min_speed <= s.speed + slack(s),
                "{label}: least speed {} above a sample {}",
                peak.min_speed,
                s.speed
            );
        }
        assert!(above.abs() <= 1e-7, "{label}: least speed {} vs refined samples {least}", peak.min_speed);
    }
    eprintln!(
        "{} layouts, {nearly_stopped} nearly stopped, {missed} of them missed a dip; solves: peak alone {}, full summary {}",
        3 * LAYOUTS,
        solves.0,
        solves.1
    );
}

/// Pattern IV tilted 10° (azimuths 30/150/270, elevation 30).
fn tilted_pattern_iv() -> Layout {
    Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 10f64.to_radians()))
}

#[test]
fn a_third_of_the_circle_gives_the_whole_of_a_three_fold_layout() {
    let kin = Kinematics::new(&tilted_pattern_iv());
    let whole = dry_circle::over_arc(&kin, false, 1.0, 0.0, 0.0, TAU).unwrap();
    let third = dry_circle::over_arc(&kin, false, 1.0, 0.0, 0.3, TAU / 3.0).unwrap();
    let (w, t) = (&whole.summary, &third.summary);
    for (name, a, b) in [
        ("peak", w.peak_slip, t.peak_slip),
        ("mean", w.mean_slip, t.mean_slip),
        ("rms", w.rms_slip, t.rms_slip),
        ("min speed", w.min_speed, t.min_speed),
        ("max speed", w.max_speed, t.max_speed),
        ("heading", w.max_heading_error, t.max_heading_error),
    ] {
        assert!((a - b).abs() <= 1e-10 * a.abs().max(1.0), "{name}: whole {a} vs a third {b}");
    }
    assert_eq!(whole.breakpoints.len(), 6);
    assert_eq!(third.breakpoints.len(), 2);
    assert!(whole.solves < 400 && whole.fallbacks == 0, "{} solves, {} fallbacks", whole.solves, whole.fallbacks);
}

/// The holder at elevation 20° tilted 1e-7 rad, turned so that a breakpoint lies 3e-7 rad
/// after the heading where a period first starts (0.382 of a grid cell), inside the solver's
/// band there. An interval that starts there cannot see it (its end sample moves past it and
/// the peak is extrapolated from beyond it, 1e-7 too high: the design search found this as a
/// false spike next to the dry holder's optimum); a period (`over_period`) moves its start on
/// and gives the metrics of an interval that starts away from every breakpoint.
#[test]
fn a_breakpoint_at_the_start_of_a_period_is_stepped_around() {
    let start = 0.382 * TAU / dry_circle::CELLS_PER_TURN as f64;
    let turned = 30f64.to_radians() + start;
    let layout = Layout::symmetric(0.1, 3, Roller::new(turned, 20f64.to_radians(), 1e-7));
    let kin = Kinematics::new(&layout);
    let there = dry_circle::over_arc(&kin, false, 1.0, 0.0, start, TAU).unwrap();
    assert!(!there.ends_clean, "the breakpoint at the start is seen as one");
    let away = dry_circle::over_arc(&kin, false, 1.0, 0.0, start + 0.3, TAU).unwrap();
    assert!(away.ends_clean);
    assert!(there.summary.peak_slip > away.summary.peak_slip + 5e-8, "the start's extrapolation is off");
    let CommandSet::Motions(motions) = all_headings(Spin::Fixed(0.0)) else { unreachable!() };
    for fold in [1, 3] {
        let period = dry_circle::over_period(&kin, &motions, fold).unwrap().unwrap();
        assert!(period.arcs.iter().all(|(_, a)| a.ends_clean));
        let (p, a) = (&period.summary, &away.summary);
        for (name, x, y) in [
            ("peak", p.peak_slip, a.peak_slip),
            ("mean", p.mean_slip, a.mean_slip),
            ("rms", p.rms_slip, a.rms_slip),
            ("min speed", p.min_speed, a.min_speed),
        ] {
            assert!((x - y).abs() <= 1e-10, "fold {fold}, {name}: period {x} vs from {start} + 0.3 rad {y}");
        }
    }
}

/// The design search scores an N-fold symmetric layout over one period of 360°/N
/// (`over_period`): on random symmetric layouts of 3-5 rollers or omniwheels, at spin 0, a
/// spin and free spin, its metrics are those of the whole circle from another start, to
/// 1e-9 (the heading error to 1e-7: where it reaches 180° it is a cusp, which Brent's method
/// locates to 1e-9 rad, and the angle there is off by as much). (Before the extrema took clean samples only, a cone-program answer at a breakpoint
/// set the peak of 5 rollers at spin 1.5 to 4e-8 differently from different starts.)
#[test]
fn one_period_of_a_symmetric_layout_gives_the_whole_circle() {
    let mut rng = StdRng::seed_from_u64(5);
    for k in 0..LAYOUTS {
        let n = 3 + (k % 3) as usize;
        let kind = if k % 4 == 3 { ContactKind::Omni } else { ContactKind::Roller };
        let roller = Roller::new(rng.random_range(-PI..PI), rng.random_range(0.1..1.2), rng.random_range(-1.5..1.5))
            .with_kind(kind);
        let kin = Kinematics::new(&Layout::symmetric(0.1, n, roller));
        for spin in [Spin::Fixed(0.0), Spin::Fixed(1.5), Spin::Free] {
            let free = spin == Spin::Free;
            let w = if let Spin::Fixed(w) = spin { w } else { 0.0 };
            let CommandSet::Motions(motions) = all_headings(spin.clone()) else { unreachable!() };
            let period = dry_circle::over_period(&kin, &motions, n).unwrap().unwrap().summary;
            let whole = dry_circle::over_arc(&kin, free, 1.0, w, 0.3, TAU).unwrap().summary;
            for (name, x, y, tol) in [
                ("peak", period.peak_slip, whole.peak_slip, 1e-9),
                ("mean", period.mean_slip, whole.mean_slip, 1e-9),
                ("rms", period.rms_slip, whole.rms_slip, 1e-9),
                ("min speed", period.min_speed, whole.min_speed, 1e-9),
                ("max speed", period.max_speed, whole.max_speed, 1e-9),
                ("heading", period.max_heading_error, whole.max_heading_error, 1e-7),
            ] {
                assert!((x - y).abs() <= tol * y.abs().max(1.0), "layout {k} ({n}, {spin:?}), {name}: {x} vs {y}");
            }
        }
    }
}

fn all_headings(spin: Spin) -> CommandSet {
    CommandSet::Motions(Motions::from_spec(MotionSpec { speed: 1.0, spin, headings: Headings::All }))
}

#[test]
fn paper_patterns_keep_full_speed_at_every_heading_with_one_roller_sticking() {
    for elevation in [10.0f64, 20.0, 30.0] {
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), elevation.to_radians(), 0.0));
        let kin = Kinematics::new(&layout);
        let s = summarize(&kin, &all_headings(Spin::Fixed(0.0)), DRY).unwrap();
        assert!(s.every_heading, "elevation {elevation}: the summary is over every heading");
        assert!((s.min_speed - 1.0).abs() < 1e-9 && (s.max_speed - 1.0).abs() < 1e-9, "{elevation}: {s:?}");
        let arc = dry_circle::over_arc(&kin, false, 1.0, 0.0, 0.0, TAU).unwrap();
        assert!(!arc.breakpoints.is_empty());
        for b in &arc.breakpoints {
            assert_eq!(b.after.iter().filter(|&&x| x).count(), 1, "{elevation}: one roller sticks, {b:?}");
        }
    }
}

#[test]
fn the_summaries_use_the_continuous_path_only_where_it_applies() {
    let kin = Kinematics::new(&tilted_pattern_iv());
    let all = all_headings(Spin::Fixed(0.0));
    let dry = summarize(&kin, &all, DRY).unwrap();
    assert!(dry.every_heading && dry.fallbacks == 0);
    // Another start of the circle gives the same metrics, to the quadrature's tolerance.
    let arc = dry_circle::over_arc(&kin, false, 1.0, 0.0, 0.0, TAU).unwrap();
    assert!((dry.peak_slip - arc.summary.peak_slip).abs() <= 1e-10, "{} vs {}", dry.peak_slip, arc.summary.peak_slip);
    // `simulate` reports the same summary and keeps its 360 samples.
    let sim = Simulation::run(&kin, &all, DRY).unwrap();
    assert_eq!(sim.summary, dry);
    assert_eq!(sim.len(), 360);
    // The continuous peak is above the 360 samples' (the peak sits at a kink).
    let sampled = summarize(&kin, &CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360), DRY).unwrap();
    assert!(!sampled.every_heading && sampled.peak_slip <= dry.peak_slip);
    // Exact drive and creep stay sampled.
    for model in [
        Model { slip: SlipModel::Coulomb, drive: DrivePolicy::Exact },
        Model { slip: SlipModel::Creep(spheredrive::model::Creep::new(0.05).unwrap()), drive: DrivePolicy::Tangent },
    ] {
        let layout = Kinematics::new(&Layout::symmetric(0.1, 3, Roller::new(0.5, 0.5, 0.0)));
        let few = CommandSet::Motions(Motions::from_spec(MotionSpec {
            speed: 1.0,
            spin: Spin::Fixed(0.0),
            headings: Headings::All,
        }));
        assert!(!summarize(&layout, &few, model).unwrap().every_heading, "{model:?}");
    }
}

#[test]
fn spin_lists_and_free_spin_combine_like_the_sampled_summary() {
    let kin = Kinematics::new(&tilted_pattern_iv());
    let spins = [-2.0, 0.0, 3.0];
    let list = all_headings(Spin::List(spins.to_vec()));
    let listed = summarize(&kin, &list, DRY).unwrap();
    // Each spin over the whole circle from heading 0, combined as the sampled summary combines
    // commands. The summary's period starts elsewhere: equal to the method's accuracy (a peak
    // at a breakpoint is extrapolated from samples beside it, here to about 2e-10).
    let arcs: Vec<DryArc> =
        spins.iter().map(|&w| dry_circle::over_arc(&kin, false, 1.0, w, 0.0, TAU).unwrap()).collect();
    let peak = arcs.iter().map(|a| a.summary.peak_slip).fold(0.0, f64::max);
    let mean = arcs.iter().map(|a| a.summary.mean_slip).sum::<f64>() / 3.0;
    let rms = (arcs.iter().map(|a| a.summary.rms_slip.powi(2)).sum::<f64>() / 3.0).sqrt();
    let min_speed = arcs.iter().map(|a| a.summary.min_speed).fold(f64::INFINITY, f64::min);
    assert!(listed.every_heading);
    for (name, x, y) in [
        ("peak", listed.peak_slip, peak),
        ("min speed", listed.min_speed, min_speed),
        ("mean", listed.mean_slip, mean),
        ("rms", listed.rms_slip, rms),
    ] {
        assert!((x - y).abs() <= 1e-9, "{name}: {x} vs {y}");
    }
    // Free spin: one circle whatever spin is asked for, against its sampled sweep.
    let free = summarize(&kin, &all_headings(Spin::Free), DRY).unwrap();
    assert!(free.every_heading);
    let sampled = summarize(
        &kin,
        &CommandSet::Motions(Motions::from_spec(MotionSpec {
            speed: 1.0,
            spin: Spin::Free,
            headings: Headings::Sweep { from: 0.0, to: 360.0, count: 3600 },
        })),
        DRY,
    )
    .unwrap();
    assert!(free.peak_slip >= sampled.peak_slip - 1e-12 && free.peak_slip - sampled.peak_slip < 1e-3);
    assert!((free.mean_slip - sampled.mean_slip).abs() < 1e-6, "{} vs {}", free.mean_slip, sampled.mean_slip);
}
