//! A scenario's warnings (an RK4 step too coarse for accuracy, `[sim] accuracy`) as Python
//! `UserWarning`s: the CLI prints the same messages on stderr and runs write them into `/log`.

use std::ffi::CString;

use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use susp_core::scenario::Scenario;

/// Issues `warnings.warn(message, UserWarning)` for each of the scenario's warnings, prefixed
/// with its file when it has one. A warnings filter set to "error" turns one into an exception,
/// which is returned.
pub(crate) fn scenario(py: Python<'_>, scn: &Scenario) -> PyResult<()> {
    let category = py.get_type::<PyUserWarning>();
    for w in scn.config.warnings() {
        let text = match &scn.file {
            Some(f) => format!("{f}: {w}"),
            None => w.clone(),
        };
        // A message never holds NUL (it is built from numbers and key names); replace to be sure.
        let c = CString::new(text.replace('\0', " ")).unwrap_or_default();
        PyErr::warn(py, &category, &c, 1)?;
    }
    Ok(())
}
