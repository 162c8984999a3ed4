//! Layouts written for other tools: [`mjcf`], a MuJoCo model of a layout driven at one command.

pub mod mjcf;
