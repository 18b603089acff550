//! The exceptions the module raises.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

// Module `sinar`, where the package re-exports it: a SinarError pickles (and so crosses to and
// from Ray's workers and SuperSuit's) as `sinar.SinarError`.
create_exception!(
    sinar,
    SinarError,
    PyException,
    "A file, script or run that SINAR cannot use; the message is the `sinar` command's."
);

/// An error of a file, a script or a run.
pub(crate) fn sinar_error(message: impl Into<String>) -> PyErr {
    SinarError::new_err(message.into())
}

/// Bad arguments: wrong shapes, numbers that are not finite, unknown names.
pub(crate) fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
