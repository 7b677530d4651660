//! `handstand.Subject`: a gymnast from a subject file or from keywords. Keywords are written
//! as the subject file they stand for and read by the same reader, so both are checked alike
//! and their errors name the same keys.

use crate::{require_exists, HandstandError};
use handstand_io::subject_toml::{parse_subject, LoadedSubject};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::path::{Path, PathBuf};

/// The name a subject made from keywords has in messages.
const KEYWORD_SUBJECT: &str = "handstand.Subject";

/// The name a subject given as a dict has in messages.
const DICT_SUBJECT: &str = "subject dict";

/// The links of a subject file, in the order of `lengths_m` given as a sequence.
const LINKS: [&str; 3] = ["arms", "trunk", "legs"];

/// A gymnast: body mass, the segment table to scale, and optionally measured link lengths.
#[pyclass(frozen, module = "handstand", name = "Subject")]
pub struct Subject {
    pub loaded: LoadedSubject,
    /// The subject file's text, to rebuild the subject when unpickled.
    toml: String,
}

/// A float as TOML writes it (TOML spells non-numbers `nan` and `inf`).
fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

/// A TOML basic string: JSON's escapes are TOML's.
fn toml_string(s: &str) -> String {
    serde_json::Value::String(s.to_string()).to_string()
}

/// The `(link, length)` pairs of `lengths_m`: a mapping with keys arms, trunk, legs, or a
/// sequence of the three.
fn link_lengths(lengths: &Bound<'_, PyAny>) -> PyResult<Vec<(&'static str, f64)>> {
    if let Ok(d) = lengths.downcast::<PyDict>() {
        let mut out = Vec::new();
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let link = LINKS.iter().find(|l| **l == key).ok_or_else(|| {
                HandstandError::new_err(format!(
                    "{KEYWORD_SUBJECT}: lengths_m: '{key}' is not a link: arms, trunk or legs"
                ))
            })?;
            out.push((*link, v.extract()?));
        }
        return Ok(out);
    }
    let values: Vec<f64> = lengths.extract().map_err(|_| {
        HandstandError::new_err(format!(
            "{KEYWORD_SUBJECT}: lengths_m: give a dict with keys arms, trunk, legs or three lengths in m"
        ))
    })?;
    if values.len() != 3 {
        return Err(HandstandError::new_err(format!(
            "{KEYWORD_SUBJECT}: lengths_m: give three lengths (arms, trunk, legs), not {}",
            values.len()
        )));
    }
    Ok(LINKS.into_iter().zip(values).collect())
}

/// One value of a subject dict as TOML writes it; `key` names it in the error.
fn toml_value(v: &Bound<'_, PyAny>, key: &str) -> PyResult<String> {
    // bool before int: Python's True is an int too.
    if let Ok(b) = v.downcast::<pyo3::types::PyBool>() {
        return Ok(b.is_true().to_string());
    }
    if let Ok(i) = v.extract::<i64>() {
        return Ok(i.to_string());
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml_float(f));
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(toml_string(&s));
    }
    Err(HandstandError::new_err(format!(
        "{DICT_SUBJECT}: key '{key}': give a number or a string, not {}",
        v.get_type().name()?
    )))
}

/// A dict with a subject file's keys (`{"mass_kg": 64.0, "arms": {"length_m": 0.58}}`) as
/// that file's text: the same reader then checks it, and its errors name the same keys.
fn toml_of_dict(d: &Bound<'_, PyDict>) -> PyResult<String> {
    let key_of = |k: &Bound<'_, PyAny>| -> PyResult<String> {
        k.extract().map_err(|_| {
            HandstandError::new_err(format!("{DICT_SUBJECT}: keys must be strings, not {k}"))
        })
    };
    let (mut keys, mut tables) = (String::new(), String::new());
    for (k, v) in d.iter() {
        let key = key_of(&k)?;
        if let Ok(table) = v.downcast::<PyDict>() {
            tables += &format!("[{}]\n", toml_string(&key));
            for (k, v) in table.iter() {
                let inner = key_of(&k)?;
                tables += &format!(
                    "{} = {}\n",
                    toml_string(&inner),
                    toml_value(&v, &format!("{key}.{inner}"))?
                );
            }
        } else {
            keys += &format!("{} = {}\n", toml_string(&key), toml_value(&v, &key)?);
        }
    }
    Ok(keys + &tables)
}

impl Subject {
    fn parse(file: &Path, toml: String) -> PyResult<Self> {
        let loaded = parse_subject(file, &toml)
            .map_err(|e| crate::handstand_error(handstand_app::Error::Input(e)))?;
        Ok(Subject { loaded, toml })
    }

    /// The subject an argument names: a `Subject`, a dict with a subject file's keys, or
    /// the path of a subject file.
    pub fn from_arg(obj: &Bound<'_, PyAny>) -> PyResult<LoadedSubject> {
        if let Ok(s) = obj.downcast::<Subject>() {
            return Ok(s.get().loaded.clone());
        }
        if let Ok(d) = obj.downcast::<PyDict>() {
            return Ok(Self::parse(Path::new(DICT_SUBJECT), toml_of_dict(d)?)?.loaded);
        }
        let path: PathBuf = obj.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(
                "subject: give a handstand.Subject, a dict with a subject file's keys or the path of a subject file",
            )
        })?;
        Ok(Self::read(&path)?.loaded)
    }

    fn read(path: &Path) -> PyResult<Self> {
        require_exists(path)?;
        let text = std::fs::read_to_string(path).map_err(|e| {
            HandstandError::new_err(format!("{}: cannot read the file: {e}", path.display()))
        })?;
        Self::parse(path, text)
    }
}

#[pymethods]
impl Subject {
    /// A subject from keywords: `mass_kg`, the segment `table` (dempster, de_leva_male,
    /// de_leva_female), optional measured link lengths `lengths_m` (a dict with keys arms,
    /// trunk, legs, or the three in that order) and a `name` for the summary. Checked like a
    /// subject file: errors name the key.
    #[new]
    #[pyo3(signature = (mass_kg, table = "dempster", lengths_m = None, name = None))]
    fn new(
        mass_kg: f64,
        table: &str,
        lengths_m: Option<&Bound<'_, PyAny>>,
        name: Option<&str>,
    ) -> PyResult<Self> {
        let mut toml = format!(
            "mass_kg = {}\ntable = {}\n",
            toml_float(mass_kg),
            toml_string(table)
        );
        if let Some(n) = name {
            toml += &format!("name = {}\n", toml_string(n));
        }
        for (link, length) in lengths_m.map(link_lengths).transpose()?.unwrap_or_default() {
            toml += &format!("[{link}]\nlength_m = {}\n", toml_float(length));
        }
        Self::parse(Path::new(KEYWORD_SUBJECT), toml)
    }

    /// Reads a subject file (TOML: mass_kg, table, optional [arms], [trunk], [legs]).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Self::read(&path)
    }

    /// Body mass, kg.
    #[getter]
    fn mass_kg(&self) -> f64 {
        self.loaded.subject.mass_kg
    }

    /// The subject's name, if it has one.
    #[getter]
    fn name(&self) -> Option<String> {
        self.loaded.name.clone()
    }

    /// The link lengths the subject gives, m (None: measured from the trial).
    #[getter]
    fn lengths_m<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new_bound(py);
        for (link, o) in LINKS.iter().zip(&self.loaded.subject.overrides) {
            d.set_item(link, o.length_m)?;
        }
        Ok(d)
    }

    /// The file the subject came from (`handstand.Subject` for one made from keywords).
    #[getter]
    fn file(&self) -> String {
        self.loaded.file.display().to_string()
    }

    /// The subject file's text.
    fn to_toml(&self) -> String {
        self.toml.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Subject(mass_kg={:?}, file={:?})",
            self.loaded.subject.mass_kg,
            self.file()
        )
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(PyObject, Bound<'py, PyTuple>)> {
        let rebuild = py
            .import_bound("handstand._handstand")?
            .getattr("_subject_from_toml")?;
        Ok((
            rebuild.unbind(),
            PyTuple::new_bound(py, [self.file(), self.toml.clone()]),
        ))
    }
}

/// Rebuilds a pickled `Subject` from its file name and text.
#[pyfunction]
pub fn _subject_from_toml(file: PathBuf, toml: String) -> PyResult<Subject> {
    Subject::parse(&file, toml)
}
