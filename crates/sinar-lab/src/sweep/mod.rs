//! Sweeps: one design of conditions (controller parameters, readings, environments) run over
//! experiment scripts and replicates, with one tidy table, a ranked report and box plots.
//!
//! A sweep file (docs/experiments.md, "Sweeps") lists conditions and factorial axes. Each
//! condition is *materialised* as concrete experiment scripts and environment files in the
//! output directory, which the ordinary runner then runs: `sinar run` on a materialised script
//! gives the same runs. Every condition keeps each script's seed, so replicate r of every
//! condition starts from the same seeds and poses (a paired design).
//!
//! Modules by job: [`design`] parses and expands the sweep file, [`materialise`] writes the
//! conditions' scripts and environments, [`run`] runs a sweep or a shard of it, [`merge`](fn@merge) joins
//! shards, [`report`] writes `results.csv` and `sweep.md` and draws the box plots
//! (`sinar_analysis::box_plot`); `error` holds their one error type.

pub mod design;
mod error;
pub mod materialise;
pub mod merge;
pub mod report;
pub mod run;

pub use design::{Condition, Settings, Sweep};
pub use error::SweepError;
pub use merge::merge;
pub use run::{Shard, SweepOptions, run_sweep};
