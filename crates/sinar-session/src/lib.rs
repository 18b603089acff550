//! One world and the controllers of its robots, stepped in lockstep (appendix B, fig. B.1): the
//! [`Session`] every front end drives (the batch runner, the desktop app, `sinar serve`, the
//! benchmarks, the Python bindings), the [`RunEvent`]s it reports, and the derivation of every
//! random stream's seed ([`seeds`]).
//!
//! It depends on the world and the controller interface only, so that anything that steps a
//! world (a page in the browser included) does so without the lab's files, statistics and plots.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod events;
pub mod seeds;
pub mod session;

pub use events::{EventKind, RunEvent};
pub use session::{ControllersEndedRun, EnvironmentRun, Seeds, Session, SessionError};
