//! The lab: everything around a SINAR/CONAR run that needs neither the simulator nor the
//! controller: experiment scripts, event logs and the thesis's metrics, statistics, summaries,
//! atomic output files and the learning evolution graphic.
//!
//! The runner (in the `sinar` binary, once world and controller exist) converts world events to
//! [`metrics::RunEvent`]s and hands them here; everything downstream is plain data.

#![forbid(unsafe_code)]

pub mod atomic;
pub mod chart;
pub mod font;
pub mod metrics;
pub mod plot;
pub mod reproduce;
pub mod runner;
pub mod script;
pub mod stats;
pub mod summary;
pub mod sweep;
