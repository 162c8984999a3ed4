//! spheredrive: friction rollers driving a sphere — forward kinematics with slip,
//! slip-aware drive, and arrangement design (see `DESIGN.md`).
//!
//! Data flows one way: [`problem`] (text → validated problem) → [`geometry`] (layout,
//! contact frames) → [`kinematics`] (layout matrix K, ω = K v, slip) → [`drive`] (command
//! sets, drive policies) → [`simulation`] and [`metrics`] → [`report`] (JSON, CSV, text).
//! The library never prints, reads files or looks at a terminal.
//!
//! ```
//! use spheredrive::{CommandSet, Kinematics, Layout, Model, Roller, Simulation};
//!
//! // The paper's Pattern IV: three rollers at azimuths 30°, 150°, 270°, holding angle 30°.
//! let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0));
//! let kin = Kinematics::new(&layout);
//! let commands = CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360); // 1 m/s, every degree
//! let sim = Simulation::run(&kin, &commands, Model::default()).unwrap();
//! // Closed form: peak slip s/(1+s²) = 0.4 m/s and speed 1/(1+s²) = 0.8 m/s, s = sin 30°.
//! assert!((sim.summary.peak_slip - 0.4).abs() < 1e-12);
//! assert!((sim.summary.min_speed - 0.8).abs() < 1e-12);
//! ```

pub mod compare;
pub mod contact;
pub mod creep;
pub mod creep_drive;
pub mod design;
pub mod drive;
pub mod dry_drive;
pub mod figures;
pub mod friction;
pub mod geometry;
pub mod kinematics;
pub mod metrics;
pub mod mjcf;
pub mod noslip;
pub mod paper;
pub mod plot;
pub mod problem;
pub mod report;
pub mod response;
pub mod simulation;

pub use contact::{ContactKind, SlipModel};
pub use drive::{CommandSet, DrivePolicy, WantedMotion};
pub use geometry::{ContactFrame, Layout, Roller};
pub use kinematics::Kinematics;
pub use problem::{Problem, ProblemError};
pub use simulation::{Model, Simulation};
