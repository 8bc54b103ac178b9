//! The exceptions the engine's errors become.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    _airtens,
    FrozenError,
    PyRuntimeError,
    "A structure's state went non-finite (or was given a non-finite state): \
     the engine held it still where it last was finite. The message names \
     the structure, the particle and the time."
);

/// A `ValueError` carrying the engine's message.
pub fn value_error(message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}
