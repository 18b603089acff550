//! CONAR: the hierarchical neural controller of Antonelo (2006), equation by equation.
//!
//! ```text
//! distance sensors ─▶ PI (q columns × l neurons) ─┐ unit weights
//!                                                 ├─▶ AR, RR (q neurons each) ─▶ actuator (r) ─▶ Δ direction
//! colour sensors   ─▶ CI (q columns × l neurons) ─┘ learnable weights
//! contact sensors  ─▶ innate repertoire: reflexes, learning events, monotony, punishment
//!                     PI reasoning control: ϕ(n), Θ(n)
//! ```
//!
//! Three generations: [`Variant::Original`] (ch. 3), [`Variant::Punishment`] (ch. 4) and
//! [`Variant::Full`] (ch. 5). Every mechanism is also a switch in [`ConarParams`].
//!
//! ```
//! use conar::{Conar, ConarParams};
//! use sensorimotor::{Controller, SensorFrame};
//! let mut brain = Conar::new(ConarParams::full(), 42).unwrap();
//! let command = brain.step(&SensorFrame::empty(67));
//! assert_eq!(command.direction_deg, 0.0); // an untrained network goes straight
//! ```
//!
//! `docs/model.md` maps every equation to the function that implements it.

// `deny`, not `forbid`: four calls are `unsafe`, each of a function compiled for an
// instruction set extension, made after checking that the processor has it (the AVX distance
// kernel in `column_weights`, the AVX winner search in `nearest`, the actuator's AVX sums in
// `actuator`, exp and tanh for AVX2 and FMA in `elementary`); each says so where it is
// allowed. Without the extensions, portable code gives the same bits.
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod actuator;
pub mod association;
pub mod colour;
mod column_weights;
pub mod controller;
mod derived;
pub mod diagnostics;
pub mod elementary;
pub mod evolution;
pub mod innate;
pub mod introspection;
pub mod memory;
pub mod monotony;
mod nearest;
pub mod param_file;
pub mod params;
pub mod per_column;
pub mod proximity;
pub mod reasoning_control;
pub mod state;
pub mod wiring;

pub use controller::{Conar, ConarError, LearningEvent, OutputSwitches};
pub use diagnostics::Diagnostics;
pub use introspection::Introspection;
pub use param_file::ParamError;
pub use params::{Bounded, ConarParams, Readings, Variant};
pub use state::{STATE_FORMAT, STATE_VERSION, StateError};
