//! The lab: SINAR/CONAR runs and everything around them: the [`session::Session`] every front
//! end steps its worlds through, experiment scripts resolved into sessions ([`plan`]), the batch
//! runner, event logs and the thesis's metrics, run diagnostics ([`probe`]), statistics,
//! summaries, sweeps of conditions ([`sweep`]), the reproduction report ([`reproduce`]), atomic
//! output files and the learning evolution graphic.
//!
//! A session turns what the world and the controllers report into [`metrics::RunEvent`]s;
//! everything downstream of them is plain data.

#![forbid(unsafe_code)]

pub mod across_rooms;
pub mod atomic;
pub mod chart;
pub mod error_text;
pub mod metrics;
pub mod plan;
pub mod plot;
pub mod probe;
pub mod reproduce;
pub mod runner;
pub mod script;
pub mod session;
pub mod settings;
pub mod stats;
pub mod summary;
pub mod sweep;

pub use session::Session;
