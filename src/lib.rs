//! spheredrive: friction rollers driving a sphere — forward kinematics with slip,
//! slip-aware drive, and arrangement design (see `DESIGN.md`).
//!
//! Data flows one way: [`problem`] (text → validated problem) → [`geometry`] (layout,
//! contact frames) → [`kinematics`] (layout matrix K, ω = K v, slip) → [`drive`] (command
//! sets, drive policies) → [`simulation`] and [`metrics`] → [`report`] (JSON, CSV, text).
//! The library never prints, reads files or looks at a terminal.

pub mod contact;
pub mod drive;
pub mod geometry;
pub mod kinematics;
pub mod metrics;
pub mod noslip;
pub mod paper;
pub mod problem;
pub mod report;
pub mod simulation;

pub use contact::{ContactKind, SlipModel};
pub use drive::{CommandSet, DrivePolicy, WantedMotion};
pub use geometry::{ContactFrame, Layout, Roller};
pub use kinematics::Kinematics;
pub use problem::{Problem, ProblemError};
pub use simulation::Simulation;
