//! Layouts written for other tools: [`mjcf`], a MuJoCo model of a layout driven at one command;
//! [`problem`], that model for a problem file's layout at one of its commands.

pub mod mjcf;
pub mod problem;
