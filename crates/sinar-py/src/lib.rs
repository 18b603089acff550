//! The Python bindings of SINAR and CONAR (`import sinar`; docs/python.md).
//!
//! The crate's pure-Rust core steps the lab's one [`sinar_session::Session`] with commands given
//! from outside ([`given`], [`driven`]), runs reinforcement-learning episodes of it one by one
//! or many in parallel in one call ([`episode`], [`observation`]), and runs experiment scripts
//! with the lab's batch runner, whole or one replicate per task ([`lab`]). The module `python`
//! (feature `python`, built by maturin) wraps them in Python classes; without the feature the
//! core builds and tests without Python.

#![warn(missing_docs)]

pub mod driven;
pub mod episode;
pub mod given;
pub mod lab;
pub mod observation;
#[cfg(feature = "python")]
mod python;
pub mod render;
