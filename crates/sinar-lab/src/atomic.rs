//! Atomic output files (see the `atomic-file` crate): a killed run must never leave a
//! half-written file where a finished one is expected (`--resume` trusts what it finds).

pub use atomic_file::{AtomicFile, write_atomic};
