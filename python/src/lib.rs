//! `handstand._handstand`: the native half of the Python package, over the application layer
//! (`handstand_app`): every option is parsed by its clap structs, so Python gets the same
//! validation as the command line, and its errors name keyword arguments (`units="mm"`), not
//! flags; the computation runs with the GIL released.

mod analysis;
mod options;
mod subject;
mod trial;

use handstand_app::{Error, Spelling};
use pyo3::create_exception;
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;
use std::path::Path;

create_exception!(
    _handstand,
    HandstandError,
    PyValueError,
    "A trial, subject or option that handstand cannot use; the message names the file, line \
     and column or key at fault, and the keyword argument that would help."
);

/// The application layer's error as a Python exception, options named as keyword arguments.
pub(crate) fn handstand_error(e: Error) -> PyErr {
    HandstandError::new_err(e.render(Spelling::Keywords))
}

/// FileNotFoundError for a path that is not there, before any reader sees it: Python code
/// catches that one exception for every missing file.
pub(crate) fn require_exists(path: &Path) -> PyResult<()> {
    if path.exists() {
        Ok(())
    } else {
        Err(PyFileNotFoundError::new_err((
            2,
            "No such file or directory",
            path.display().to_string(),
        )))
    }
}

#[pymodule]
fn _handstand(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("HandstandError", m.py().get_type_bound::<HandstandError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<trial::Trial>()?;
    m.add_class::<subject::Subject>()?;
    m.add_class::<analysis::Analysis>()?;
    m.add_function(wrap_pyfunction!(trial::read_trial, m)?)?;
    m.add_function(wrap_pyfunction!(trial::_trial_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(subject::_subject_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::_analysis_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::trials_table, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::expand_trials, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::folder_names, m)?)?;
    m.add_function(wrap_pyfunction!(options::run_command, m)?)?;
    m.add_function(wrap_pyfunction!(options::option_names, m)?)?;
    Ok(())
}
