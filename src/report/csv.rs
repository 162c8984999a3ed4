//! Per-command results as CSV: one row per (candidate, command), columns named in the
//! header (docs/problem-files.md, "Result files of `--out DIR`").

use std::fmt::Write as _;

use super::json::{CommandJson, command_json};
use crate::simulation::Simulation;

/// Per-command data of several simulations as CSV, one row per (candidate, command).
pub fn commands_csv(entries: &[(&str, &Simulation)]) -> String {
    let n = entries.first().map_or(0, |(_, s)| if s.is_empty() { 0 } else { s.roller_speeds(0).len() });
    let mut out = csv_header(n);
    for (name, sim) in entries {
        for k in 0..sim.len() {
            out.push_str(&csv_row(name, k, &command_json(sim, k, false)));
        }
    }
    out
}

/// The CSV header line for `n` contacts.
pub fn csv_header(n: usize) -> String {
    let mut out = String::from("candidate,command,heading");
    for i in 1..=n {
        write!(out, ",v{i}").unwrap();
    }
    out.push_str(",omega_x,omega_y,omega_z,velocity_x,velocity_y,speed,direction");
    for i in 1..=n {
        write!(out, ",slip{i}_x,slip{i}_y,slip{i}_z,slip_speed{i}").unwrap();
    }
    out.push('\n');
    out
}

/// One CSV line: candidate `name`, command index `k`, its JSON values.
pub fn csv_row(name: &str, k: usize, c: &CommandJson) -> String {
    let mut out = String::new();
    write!(out, "{},{k},{}", csv_field(name), opt(c.heading)).unwrap();
    c.roller_speeds.iter().for_each(|v| write!(out, ",{v}").unwrap());
    let [wx, wy, wz] = c.omega;
    let [vx, vy] = c.velocity;
    write!(out, ",{wx},{wy},{wz},{vx},{vy},{},{}", c.speed, opt(c.direction)).unwrap();
    for (s, sp) in c.slip.iter().zip(&c.slip_speed) {
        write!(out, ",{},{},{},{sp}", s[0], s[1], s[2]).unwrap();
    }
    out.push('\n');
    out
}

fn opt(x: Option<f64>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}
