//! Invariants of the least-squares model on random layouts (proptest): each compares the
//! solution with an independent geometric fact, not with an earlier output.

mod common;

use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use spheredrive::commands::CommandSet;
use spheredrive::{ContactKind, Kinematics, Layout, Model, Roller, Simulation};

fn kind() -> impl Strategy<Value = ContactKind> {
    prop_oneof![4 => Just(ContactKind::Roller), 2 => Just(ContactKind::Omni), 1 => Just(ContactKind::Support)]
}

fn roller() -> impl Strategy<Value = Roller> {
    common::roller(kind(), 89.0, 0.0..3.0)
}

fn layout(max: usize) -> impl Strategy<Value = Layout> {
    (0.01f64..1.0, prop::collection::vec(roller(), 1..max)).prop_map(|(r, rollers)| Layout::new(r, rollers))
}

fn speeds(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-3.0f64..3.0, n)
}

fn layout_and_speeds() -> impl Strategy<Value = (Layout, Vec<f64>)> {
    layout(9).prop_flat_map(|l| {
        let n = l.len();
        (Just(l), speeds(n))
    })
}

/// Distance from ω to the no-slip line l_i(v_i) = {−(v_i/r) η_i + t q̂_i} (paper eq. 4).
fn line_distance(r: f64, roller: &Roller, v: f64, omega: &Vector3<f64>) -> f64 {
    let f = roller.frame();
    let d = omega + f.axis * (v / r);
    (d - f.normal * f.normal.dot(&d)).norm()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn slip_speed_is_r_times_distance_to_the_no_slip_line((layout, v) in layout_and_speeds()) {
        let kin = Kinematics::new(&layout);
        let omega = kin.omega(&v);
        prop_assert!(omega.iter().all(|x| x.is_finite()));
        for ((c, roller), vi) in kin.contacts().iter().zip(&layout.rollers).zip(&v) {
            let slip = c.slip(&omega, *vi).norm();
            match roller.kind {
                ContactKind::Roller => {
                    let want = layout.radius * line_distance(layout.radius, roller, *vi, &omega);
                    prop_assert!((slip - want).abs() < 1e-9 * (1.0 + want), "{} vs {}", slip, want);
                }
                // Omni: only the drive part −r⟨η, ω⟩ − v counts.
                ContactKind::Omni => {
                    let want = (-layout.radius * roller.frame().axis.dot(&omega) - vi).abs();
                    prop_assert!((slip - want).abs() < 1e-9 * (1.0 + want));
                }
                ContactKind::Support => prop_assert_eq!(slip, 0.0),
            }
        }
    }

    #[test]
    fn rotating_the_layout_about_z_rotates_omega_and_v((layout, v) in layout_and_speeds(), angle in -3.2f64..3.2) {
        let kin = Kinematics::new(&layout);
        let turned = Kinematics::new(&layout.rotated_about_z(angle));
        let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), angle);
        let (w, w2) = (kin.omega(&v), turned.omega(&v));
        prop_assert!((rot * w - w2).norm() < 1e-9 * (1.0 + w.norm()), "{:?} vs {:?}", rot * w, w2);
        let commands = CommandSet::RollerSpeeds { rollers: v.len(), speeds: v.clone() };
        let a = Simulation::run(&kin, &commands, Model::default()).unwrap();
        let b = Simulation::run(&turned, &commands, Model::default()).unwrap();
        let (va, vb) = (a.velocity(0), b.velocity(0));
        let (s, c) = angle.sin_cos();
        let rotated = nalgebra::Vector2::new(c * va.x - s * va.y, s * va.x + c * va.y);
        prop_assert!((rotated - vb).norm() < 1e-9 * (1.0 + va.norm()));
        // Slip speeds are invariant under the rotation.
        for (za, zb) in a.slips(0).iter().zip(b.slips(0)) {
            prop_assert!((za.norm() - zb.norm()).abs() < 1e-9 * (1.0 + za.norm()));
        }
    }

    #[test]
    fn omega_is_linear_in_the_roller_speeds(
        (layout, v1) in layout_and_speeds(), a in -2.0f64..2.0, b in -2.0f64..2.0, seed in 0u64..1000,
    ) {
        let kin = Kinematics::new(&layout);
        let v2: Vec<f64> = (0..v1.len()).map(|i| ((seed as f64 + 1.0) * (i as f64 + 0.5)).sin()).collect();
        let mix: Vec<f64> = v1.iter().zip(&v2).map(|(x, y)| a * x + b * y).collect();
        let want = kin.omega(&v1) * a + kin.omega(&v2) * b;
        let got = kin.omega(&mix);
        prop_assert!((got - want).norm() < 1e-9 * (1.0 + want.norm()));
    }

    #[test]
    fn scaling_the_radius_leaves_v_and_slip_unchanged((layout, v) in layout_and_speeds(), factor in 0.1f64..10.0) {
        let scaled = Layout::new(layout.radius * factor, layout.rollers.clone());
        let commands = CommandSet::RollerSpeeds { rollers: v.len(), speeds: v.clone() };
        let a = Simulation::run(&Kinematics::new(&layout), &commands, Model::default()).unwrap();
        let b = Simulation::run(&Kinematics::new(&scaled), &commands, Model::default()).unwrap();
        let scale = 1.0 + a.velocity(0).norm();
        prop_assert!((a.velocity(0) - b.velocity(0)).norm() < 1e-9 * scale);
        prop_assert!((a.omega(0) - b.omega(0) * factor).norm() < 1e-9 * (1.0 + a.omega(0).norm()));
        for (za, zb) in a.slips(0).iter().zip(b.slips(0)) {
            prop_assert!((za - zb).norm() < 1e-9 * (1.0 + za.norm()));
        }
    }

    /// Rollers whose axes lie along the tangential part of one ω0 all have ω0 on their
    /// no-slip line for v_i = −r⟨η_i, ω0⟩: the lines meet, so nothing slips and ω = ω0.
    #[test]
    fn no_slip_when_all_lines_meet(
        omega0 in prop::array::uniform3(-5.0f64..5.0),
        points in prop::collection::vec((-180.0f64..180.0, -85.0f64..85.0, 0.2f64..2.0), 3..8),
        r in 0.02f64..0.5,
    ) {
        let w0 = Vector3::from(omega0);
        let rollers: Vec<Roller> = points.iter().map(|(a, e, weight)| {
            let f = Roller::new(a.to_radians(), e.to_radians(), 0.0).frame();
            let tilt = w0.dot(&f.north).atan2(w0.dot(&f.east));
            Roller::new(a.to_radians(), e.to_radians(), tilt).with_weight(*weight)
        }).collect();
        let layout = Layout::new(r, rollers);
        let kin = Kinematics::new(&layout);
        let v: Vec<f64> = layout.rollers.iter().map(|ro| -r * ro.frame().axis.dot(&w0)).collect();
        let omega = kin.omega(&v);
        for (c, vi) in kin.contacts().iter().zip(&v) {
            prop_assert!(c.slip(&omega, *vi).norm() < 1e-9 * (1.0 + r * w0.norm()));
        }
        if kin.undetermined_directions().is_empty() {
            prop_assert!((omega - w0).norm() < 1e-8 * (1.0 + w0.norm()), "{:?} vs {:?}", omega, w0);
        }
    }

    #[test]
    fn summaries_are_finite_for_any_layout((layout, v) in layout_and_speeds(), speed in 0.0f64..3.0, spin in -2.0f64..2.0) {
        let kin = Kinematics::new(&layout);
        let sweep = CommandSet::sweep(speed, spin, 0.0, 360.0, 24);
        let explicit = CommandSet::RollerSpeeds { rollers: v.len(), speeds: v };
        for commands in [sweep, explicit] {
            let s = Simulation::run(&kin, &commands, Model::default()).unwrap().summary;
            let values = [s.peak_slip, s.mean_slip, s.rms_slip, s.min_speed, s.max_speed];
            let options = [s.peak_slip_ratio, s.mean_slip_ratio, s.rms_slip_ratio, s.min_transmission, s.max_transmission, s.max_heading_error, s.condition];
            prop_assert!(values.iter().chain(options.iter().flatten()).all(|x| x.is_finite()), "{:?}", s);
            prop_assert!(s.peak_slip.is_finite() && s.mean_slip <= s.peak_slip + 1e-12 && s.rms_slip <= s.peak_slip + 1e-12);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The column-wise fast path (linear maps S_i, M, lane sums) against the per-command
    /// path (ω = K v, ζ_i = ω × q_i − v_i e_i, one command at a time).
    #[test]
    fn fast_summary_equals_per_command_summary(
        layout in layout(8),
        motions in prop::collection::vec((0.0f64..3.0, 0.0f64..360.0, -2.0f64..2.0), 1..23),
    ) {
        use spheredrive::commands::WantedMotion;
        use spheredrive::simulation::summarize;
        let list: Vec<WantedMotion> = motions.iter().map(|&(s, h, w)| WantedMotion::new(if s < 0.3 { 0.0 } else { s }, h, w)).collect();
        let commands = CommandSet::motions(list);
        let kin = Kinematics::new(&layout);
        let fast = summarize(&kin, &commands, Model::default()).unwrap();
        let slow = Simulation::run(&kin, &commands, Model::default()).unwrap().summary;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()));
        let both = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(x), Some(y)) => close(x, y),
            (None, None) => true,
            _ => false,
        };
        prop_assert!(close(fast.peak_slip, slow.peak_slip) && close(fast.mean_slip, slow.mean_slip) && close(fast.rms_slip, slow.rms_slip), "{:?}\n{:?}", fast, slow);
        prop_assert!(both(fast.peak_slip_ratio, slow.peak_slip_ratio) && both(fast.mean_slip_ratio, slow.mean_slip_ratio) && both(fast.rms_slip_ratio, slow.rms_slip_ratio), "{:?}\n{:?}", fast, slow);
        prop_assert!(close(fast.min_speed, slow.min_speed) && close(fast.max_speed, slow.max_speed));
        prop_assert!(both(fast.min_transmission, slow.min_transmission) && both(fast.max_transmission, slow.max_transmission));
        // acos is ill-conditioned near 0°: compare the heading error through its cosine.
        let cos = |x: Option<f64>| x.map(|d| d.to_radians().cos());
        prop_assert!(both(cos(fast.max_heading_error), cos(slow.max_heading_error)), "{:?} vs {:?}", fast.max_heading_error, slow.max_heading_error);
        // The same commands as explicit roller speeds, written here from the tangent rule
        // v_i = −r⟨η_i, ω_d⟩ (supports: 0), run through ω = K v and ζ_i = ω × q_i − v_i e_i
        // one command at a time: no linear map of the fast paths is involved.
        let r = layout.radius;
        let mut speeds = Vec::new();
        for m in &list_of(&commands) {
            let omega_d = m.omega(r);
            for roller in &layout.rollers {
                let driven = roller.kind != ContactKind::Support;
                speeds.push(if driven { -r * roller.frame().axis.dot(&omega_d) } else { 0.0 });
            }
        }
        let explicit = CommandSet::RollerSpeeds { rollers: layout.len(), speeds };
        let by_speeds = Simulation::run(&kin, &explicit, Model::default()).unwrap().summary;
        prop_assert!(close(fast.peak_slip, by_speeds.peak_slip) && close(fast.mean_slip, by_speeds.mean_slip) && close(fast.rms_slip, by_speeds.rms_slip), "{:?}\n{:?}", fast, by_speeds);
        prop_assert!(close(fast.min_speed, by_speeds.min_speed) && close(fast.max_speed, by_speeds.max_speed), "{:?}\n{:?}", fast, by_speeds);
    }
}

/// The wanted motions of a command set (empty for explicit roller speeds).
fn list_of(commands: &CommandSet) -> Vec<spheredrive::commands::WantedMotion> {
    match commands {
        CommandSet::Motions(m) => m.to_vec(),
        CommandSet::RollerSpeeds { .. } => Vec::new(),
    }
}
