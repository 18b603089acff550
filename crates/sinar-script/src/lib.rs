//! Experiment scripts: what a run does, phase by phase (environments, iterations, start poses,
//! controller parameters, seeds, replicates), read from TOML with every error located in the
//! file ([`script`]), and resolved into the sessions of one replicate ([`plan`]).
//!
//! The batch runner, the desktop app and the Python bindings all read scripts here, so a script
//! means the same run wherever it is run.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod metric;
pub mod plan;
pub mod script;
pub mod span;

pub use metric::Metric;
pub use plan::ScriptPlan;
pub use script::{Script, ScriptError};
pub use span::{MetricConfig, PhaseSpan};
