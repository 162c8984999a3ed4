//! Using spheredrive as a library: build a layout in code, compare holding angles.
//!
//! Run with `cargo run --release --example custom_layout`.

use spheredrive::simulation::summarize;
use spheredrive::{CommandSet, Kinematics, Layout, Model, Roller};

fn main() {
    // A 1 m/s heading sweep, evaluated on symmetric three-roller holders at several
    // holding angles: the paper's trade-off between holding and slip (paper §3).
    let commands = CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360);
    println!("elevation  peak slip  mean slip  min speed  rank");
    for elevation in [0.0f64, 10.0, 20.0, 30.0, 40.0] {
        let first = Roller::new(30f64.to_radians(), elevation.to_radians(), 0.0);
        let layout = Layout::symmetric(0.1, 3, first);
        let s = summarize(&Kinematics::new(&layout), &commands, Model::default()).unwrap();
        println!("{elevation:8.1}°  {:9.4}  {:9.4}  {:9.4}  {:4}", s.peak_slip, s.mean_slip, s.min_speed, s.rank);
    }
}
