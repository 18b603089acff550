//! The lab: everything around SINAR/CONAR runs. The batch runner ([`runner`]) runs the
//! replicates of experiment scripts (`sinar_script`) through sessions (`sinar_session`); around
//! it are event logs and the thesis's metrics ([`metrics`]), run diagnostics ([`probe`]),
//! statistics ([`stats`]), summaries ([`summary`]), sweeps of conditions ([`sweep`]), the
//! reproduction report ([`reproduce`]), atomic output files and the learning evolution graphic
//! ([`learning_plot`]).
//!
//! Everything here reads the `sinar_session::RunEvent`s a session reported: plain data.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod across_rooms;
pub mod atomic;
pub mod chart;
pub mod error_text;
pub mod learning_plot;
pub mod metrics;
pub mod probe;
pub mod progress;
pub mod reproduce;
pub mod runner;
pub mod settings;
pub mod stats;
pub mod summary;
pub mod sweep;
pub mod verdicts;
