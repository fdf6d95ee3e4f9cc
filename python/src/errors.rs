//! The Python exceptions of the module, and the mapping of Rust errors onto them.

use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use snell_render::RenderError;

create_exception!(
    _native,
    SnellError,
    PyValueError,
    "An error reported by snell's Rust core (invalid parameter, unreadable file, bad scene); the message is the Rust one."
);
create_exception!(
    _native,
    SceneError,
    SnellError,
    "A scene that could not be loaded; the message starts with file:line:column where known."
);

/// A renderer error as a Python exception: I/O errors as `OSError`, everything else as `SnellError`.
pub fn render_error(e: RenderError) -> PyErr {
    match e {
        RenderError::Io { .. } => PyOSError::new_err(e.to_string()),
        other => SnellError::new_err(other.to_string()),
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SnellError", py.get_type::<SnellError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    Ok(())
}
