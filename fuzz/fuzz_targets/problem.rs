//! Fuzz target: any bytes as a problem file. Parsing must give a problem or a located error;
//! a problem must evaluate to finite numbers under its own model (or a solver failure), a
//! tolerance analysis must run, and a design must score without panicking. Sizes are capped
//! so that one input stays fast.
#![no_main]

use libfuzzer_sys::fuzz_target;
use spheredrive::simulation::summarize;
use spheredrive::tolerance::{Settings, analyze};
use spheredrive::{CommandSet, Kinematics, problem};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // The same bytes as an optimisation result: a problem or a located error, never a panic.
    if let Err(e) = problem::parse_result(text) {
        assert!(e.line >= 1 && e.column >= 1 && !e.message.is_empty());
    }
    let p = match problem::parse(text) {
        Ok(p) => p,
        Err(e) => {
            assert!(e.line >= 1 && e.column >= 1 && !e.message.is_empty());
            return;
        }
    };
    let small = |n: usize| n <= 64;
    if !small(p.commands.len()) {
        return;
    }
    let layouts = p.layouts().into_iter().flat_map(|l| l.iter());
    for named in layouts.filter(|l| small(l.layout.len())) {
        let kin = Kinematics::new(&named.layout);
        if let Ok(s) = summarize(&kin, &p.commands, p.model) {
            for x in [s.peak_slip, s.mean_slip, s.rms_slip, s.min_speed, s.max_speed] {
                assert!(x.is_finite(), "non-finite summary {s:?}");
            }
        }
    }
    let layouts = p.layouts().into_iter().flat_map(|l| l.iter());
    for named in layouts.filter(|l| small(l.layout.len())) {
        let (Some(t), Ok(mut settings)) = (&named.tolerances, Settings::new(4, 1, p.model)) else { continue };
        settings.vertex_limit = 16;
        settings.refinement.evaluations = 20;
        if let Ok(a) = analyze(&named.layout, t, &p.commands, p.model, settings, &|_| {}) {
            assert!(!a.worst.summary.peak_slip.is_nan(), "NaN worst case");
        }
    }
    if let Some(d) = p.design() {
        let cheap = d.robust.as_ref().is_none_or(|r| r.samples() <= 16);
        if matches!(d.commands, CommandSet::Motions(_)) && small(d.bounds().len()) && cheap {
            let mid: Vec<f64> = d.bounds().iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect();
            let e = d.evaluate(&mid);
            assert!(!e.cost().is_nan());
        }
    }
});
