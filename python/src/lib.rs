//! # snell-python
//!
//! The native module `snell._native` of the `snell` Python package: the optics of `snell-optics` over
//! flat, contiguous numpy arrays (the Python side broadcasts, picks the dtype and reshapes), and the
//! renderer of `snell-render` returning numpy arrays and exactly mergeable partial films as bytes.
//!
//! Every function releases the GIL while it computes; large arrays are split across rayon's threads.
//! Each element is computed by the same generic `snell-optics` function as in Rust, so the results are
//! the Rust crate's, bit for bit, at the same precision. This crate owns the binding and nothing else:
//! no math of its own, no file formats.

#![warn(missing_docs)]

mod accel;
mod errors;
mod explain;
mod optics;
mod render;

use pyo3::prelude::*;

/// The `snell._native` module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    optics::register(m)?;
    render::register(m)?;
    accel::register(m)?;
    explain::register(m)?;
    Ok(())
}
