//! spheredrive: friction rollers driving a sphere — forward kinematics with slip, slip-aware
//! drive, and arrangement design (docs/models.md).
//!
//! The crate's map, from the ground floor up. A module imports only from the ones listed
//! before it, never from one after it, and no two modules import each other:
//!
//! 1. [`names`], `inline`: choice names; the inline capacity of per-contact lists (crate
//!    internal).
//! 2. [`geometry`], [`linalg`]: the layout (contacts, their frames and kinds, angle helpers)
//!    and the rank rule.
//! 3. [`commands`]: what the machine must do (wanted motions or roller speeds).
//! 4. [`model`]: the slip laws, one file each (forward and inverse), behind one trait; the
//!    layout matrix K and the linear fast path of least squares.
//! 5. [`noslip`]: the no-slip input space of a layout.
//! 6. [`metrics`]: statistics of responses handed to it (sums, the column-wise lanes,
//!    metrics over every heading at once) and the summary they make; it solves nothing.
//! 7. [`evaluator`]: how a layout is scored under a command set, chosen once from the slip
//!    law, the drive, the commands and the symmetry: the path (linear over every heading or
//!    column-wise, dry friction followed around the circle, command by command), the one
//!    construction of the summary, and the in-place variant of the design loop.
//! 8. [`simulation`]: a command set run on a layout under a model, stored, with its summary.
//! 9. [`tolerance`]: mounting tolerances and friction spread: the tolerance box, seeded
//!    deviation samples, statistics, the worst case and the sensitivities of a layout.
//! 10. [`design`]: parameter space, constraints, objective and the argmin search; robust
//!     design over a tolerance box.
//! 11. [`landscape`]: a design's objective and feasibility over a grid of two free
//!     parameters, or along one.
//! 12. [`problem`]: YAML text (a problem file, or an optimisation result in JSON) → a
//!     validated problem (layouts or a design), located errors and warnings.
//! 13. [`compare`], [`paper`]: candidate rankings and the paper's simulation.
//! 14. [`report`]: JSON, CSV, text, report pages, SVG figures, layouts written back as problem
//!     files.
//! 15. [`export`]: MuJoCo MJCF (its XML escaping is the report's SVG one).
//! 16. [`usecase`]: what a command does, from a validated problem to its result and document
//!     (optimize and its sweep), the same for the command line and the Python package.
//!
//! docs/architecture.md describes each floor: what it owns, what it may import, which
//! invariants hold there.
//!
//! Data flows the other way: a problem file becomes layouts and commands, the evaluator has
//! the model solve each command (or follow it over every heading), the metrics sum the
//! outcomes, and the reports write them. The library never prints, reads files or looks at a
//! terminal; the command line (`src/main.rs`, `src/cli/`) does that on top.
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

pub(crate) mod inline;
pub mod names;

pub mod geometry;
pub mod linalg;

pub mod commands;

pub mod model;

pub mod noslip;

pub mod metrics;

pub mod evaluator;

pub mod simulation;

pub mod tolerance;

pub mod design;

pub mod landscape;

pub mod problem;

pub mod compare;
pub mod paper;

pub mod report;

pub mod export;

pub mod usecase;

pub use commands::{CommandSet, WantedMotion};
pub use design::Design;
pub use design::search::{DesignResult, optimize};
pub use geometry::{ContactFrame, ContactKind, Layout, Roller};
pub use metrics::Summary;
pub use model::{DrivePolicy, Kinematics, Model, SlipLaw, SlipModel};
pub use names::Keyword;
pub use problem::{Problem, ProblemError};
pub use simulation::Simulation;
