//! Per-command results as CSV: one row per (candidate, command), columns named in the
//! header (docs/problem-files.md, "Result files of `--out DIR`").

use std::fmt::Write as _;

use super::json::{CommandJson, command_json};
use crate::simulation::Simulation;

/// Per-command data of several simulations as CSV, one row per (candidate, command); the
/// columns are those of the candidate with the most contacts.
pub fn commands_csv(entries: &[(&str, &Simulation)]) -> String {
    let n = entries.iter().map(|(_, s)| if s.is_empty() { 0 } else { s.roller_speeds(0).len() }).max().unwrap_or(0);
    let mut out = csv_header(n);
    for (name, sim) in entries {
        for k in 0..sim.len() {
            out.push_str(&csv_row(name, k, &command_json(sim, k, false), n));
        }
    }
    out
}

/// The CSV header line for `n` contacts (the most any candidate has).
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

/// One CSV line: candidate `name`, command index `k`, its JSON values, padded with empty
/// cells to the `n` contacts of the header (for candidates with fewer contacts).
pub fn csv_row(name: &str, k: usize, c: &CommandJson, n: usize) -> String {
    let mut out = String::new();
    write!(out, "{},{k},{}", csv_field(name), opt(c.heading)).unwrap();
    let cells = |xs: &[f64]| xs.iter().map(|x| format!(",{}", number(*x))).collect::<String>();
    out.push_str(&cells(&c.roller_speeds));
    out.push_str(&",".repeat(n.saturating_sub(c.roller_speeds.len())));
    let [wx, wy, wz] = c.omega;
    let [vx, vy] = c.velocity;
    out.push_str(&cells(&[wx, wy, wz, vx, vy, c.speed]));
    write!(out, ",{}", opt(c.direction)).unwrap();
    for (s, sp) in c.slip.iter().zip(&c.slip_speed) {
        out.push_str(&cells(&[s[0], s[1], s[2], *sp]));
    }
    out.push_str(&",,,,".repeat(n.saturating_sub(c.slip.len())));
    out.push('\n');
    out
}

fn opt(x: Option<f64>) -> String {
    x.map(number).unwrap_or_default()
}

/// A number as CSV and problem files write it: Rust's shortest form that reads back to the
/// same double, in e-notation below 1e-5 and from 1e16 on (`1.8369701987210297e-16`, not
/// `0.00000000000000018369701987210297`); −0 is written `0`.
pub fn number(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a.is_finite() && !(1e-5..1e16).contains(&a) { format!("{x:e}") } else { format!("{}", x + 0.0) }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}
