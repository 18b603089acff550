//! The lab runs experiments: the batch runner ([`runner`]) runs the replicates of experiment
//! scripts (`sinar_script`) through sessions (`sinar_session`), with run diagnostics
//! ([`probe`]) and the settings each run records ([`settings`]); sweeps of conditions
//! ([`sweep`]); the reproduction report across rooms ([`reproduce`], [`across_rooms`],
//! [`verdicts`]). What the runs' events come to (metrics, statistics, summaries, plots) is
//! `sinar_analysis`, re-exported here under its own module names.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub use sinar_analysis::{box_plot, chart, learning_plot, metrics, stats, summary};

pub mod across_rooms;
pub mod atomic;
pub mod error_text;
pub mod probe;
pub mod progress;
pub mod reproduce;
pub mod runner;
pub mod settings;
pub mod sweep;
pub mod verdicts;
