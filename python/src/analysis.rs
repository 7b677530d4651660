//! `handstand.analyze` and `handstand.Analysis`: the analysis of `handstand analyze`, kept as
//! the texts of the files the CLI writes, so that its numbers are the files' to the printed
//! precision, it pickles as plain text, and `to_files` writes what the CLI would.

use crate::options::{parse, AnalyzeOptions};
use crate::subject::Subject;
use crate::trial::Trial;
use crate::{handstand_error, HandstandError};
use handstand::analysis::analyze as analyze_trial;
use handstand::uncertainty::assess;
use handstand_app::error::io_error;
use handstand_app::outputs::summary_with_bands;
use handstand_app::source::{context, placed};
use handstand_app::Error;
use handstand_io::output::{write_timeseries_with_bands, TrialRow};
use handstand_io::subject_toml::LoadedSubject;
use handstand_io::summary::Summary;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// One analysed trial: its time series (the columns of timeseries.csv), its summary (the
/// keys of summary.json) and the OpenSim files `handstand analyze --sto --trc` writes.
#[pyclass(frozen, module = "handstand", name = "Analysis")]
pub struct Analysis {
    timeseries_csv: String,
    summary_json: String,
    angles_sto: String,
    loads_sto: String,
    markers_trc: String,
}

/// A column of timeseries.csv: numbers (empty cells NaN), or text (the phase).
enum Column {
    Numbers(Vec<f64>),
    Text(Vec<String>),
}

impl Analysis {
    /// Analyses `trial` as `handstand analyze` does and renders its files.
    fn compute(
        trial: &Trial,
        subject: &LoadedSubject,
        options: &AnalyzeOptions,
    ) -> Result<Self, Error> {
        let model_options = options.input.analysis_options();
        let a = analyze_trial(&trial.loaded.trial, &subject.subject, &model_options)
            .map_err(|e| placed(&trial.source, &trial.loaded, subject, e))?;
        let bands = options.uncertainty.options().map(|u| {
            assess(
                &trial.loaded.trial,
                &subject.subject,
                &model_options,
                &a,
                &u,
            )
        });
        let ctx = context(&trial.source, &trial.loaded, subject, trial.synthetic);
        let mut timeseries = Vec::new();
        write_timeseries_with_bands(&mut timeseries, &a, bands.as_ref(), &[])
            .map_err(|e| io_error(Path::new("timeseries.csv"), "render", e))?;
        let summary = summary_json(&a, &ctx, bands.as_ref())?;
        Ok(Analysis {
            timeseries_csv: String::from_utf8_lossy(&timeseries).into_owned(),
            summary_json: summary,
            angles_sto: handstand_io::opensim::angles_sto(&a),
            loads_sto: handstand_io::opensim::loads_sto(&a),
            markers_trc: handstand_io::opensim::markers_trc(&a),
        })
    }

    fn parsed_columns(&self) -> Vec<(&str, Column)> {
        let mut lines = self.timeseries_csv.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let mut cells: Vec<Vec<&str>> = vec![Vec::new(); header.len()];
        for line in lines {
            for (c, v) in cells.iter_mut().zip(line.split(',')) {
                c.push(v);
            }
        }
        header
            .into_iter()
            .zip(cells)
            .map(|(name, cells)| {
                let numbers: Option<Vec<f64>> = cells
                    .iter()
                    .map(|v| {
                        if v.is_empty() {
                            Some(f64::NAN)
                        } else {
                            v.parse().ok()
                        }
                    })
                    .collect();
                let column = match numbers {
                    Some(n) => Column::Numbers(n),
                    None => Column::Text(cells.iter().map(|s| s.to_string()).collect()),
                };
                (name, column)
            })
            .collect()
    }
}

/// The text of summary.json. The one place the Python package builds a summary.
fn summary_json(
    a: &handstand::analysis::Analysis,
    ctx: &handstand_io::output::SummaryContext,
    bands: Option<&handstand::uncertainty::Uncertainty>,
) -> Result<String, Error> {
    let s = summary_with_bands(a, ctx, bands);
    serde_json::to_string_pretty(&s)
        .map(|t| t + "\n")
        .map_err(|e| {
            io_error(
                Path::new("summary.json"),
                "encode",
                std::io::Error::other(e),
            )
        })
}

#[pymethods]
impl Analysis {
    /// The columns of timeseries.csv as numpy arrays (numbers as printed there, 6 decimals;
    /// empty cells NaN; the phase as text), in the file's order.
    #[getter]
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let np = py.import_bound("numpy")?;
        let d = PyDict::new_bound(py);
        for (name, column) in self.parsed_columns() {
            match column {
                Column::Numbers(v) => d.set_item(name, PyArray1::from_vec_bound(py, v))?,
                Column::Text(v) => d.set_item(name, np.call_method1("array", (v, "object"))?)?,
            }
        }
        Ok(d)
    }

    /// The time series: a pandas DataFrame with the columns of timeseries.csv when pandas is
    /// installed, else `columns` (a dict of numpy arrays).
    #[getter]
    fn timeseries<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let columns = self.columns(py)?;
        match py.import_bound("pandas") {
            Ok(pd) => pd.call_method1("DataFrame", (columns,)),
            Err(_) => Ok(columns.into_any()),
        }
    }

    /// The summary: a dict with the keys of summary.json.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import_bound("json")?
            .call_method1("loads", (&self.summary_json,))
    }

    /// The text of timeseries.csv.
    #[getter]
    fn timeseries_csv(&self) -> &str {
        &self.timeseries_csv
    }

    /// The text of summary.json.
    #[getter]
    fn summary_json(&self) -> &str {
        &self.summary_json
    }

    /// Writes timeseries.csv and summary.json into `dir` (created if missing), as
    /// `handstand analyze --out dir` does; `sto` adds angles.sto and loads.sto, `trc` adds
    /// markers.trc (OpenSim). Returns the paths written.
    #[pyo3(signature = (dir, *, sto = false, trc = false))]
    fn to_files<'py>(
        &self,
        py: Python<'py>,
        dir: PathBuf,
        sto: bool,
        trc: bool,
    ) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let mut files: Vec<(&str, &str)> = vec![
            ("timeseries.csv", &self.timeseries_csv),
            ("summary.json", &self.summary_json),
        ];
        if sto {
            files.push(("angles.sto", &self.angles_sto));
            files.push(("loads.sto", &self.loads_sto));
        }
        if trc {
            files.push(("markers.trc", &self.markers_trc));
        }
        let written = py
            .allow_threads(|| write_files(&dir, &files))
            .map_err(handstand_error)?;
        let path = py.import_bound("pathlib")?.getattr("Path")?;
        written.iter().map(|p| path.call1((p,))).collect()
    }

    fn __repr__(&self) -> String {
        let s: serde_json::Value = serde_json::from_str(&self.summary_json).unwrap_or_default();
        format!("Analysis(input={}, frames={})", s["input"], s["frames"])
    }

    fn __reduce__(&self, py: Python<'_>) -> PyResult<(PyObject, PyObject)> {
        let rebuild = py
            .import_bound("handstand._handstand")?
            .getattr("_analysis_from_state")?;
        let state = (
            self.timeseries_csv.clone(),
            self.summary_json.clone(),
            self.angles_sto.clone(),
            self.loads_sto.clone(),
            self.markers_trc.clone(),
        );
        Ok((rebuild.unbind(), state.into_py(py)))
    }
}

fn write_files(dir: &Path, files: &[(&str, &str)]) -> Result<Vec<PathBuf>, Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, "create the output folder", e))?;
    files
        .iter()
        .map(|(name, text)| {
            let path = dir.join(name);
            std::fs::write(&path, text).map_err(|e| io_error(&path, "write", e))?;
            Ok(path)
        })
        .collect()
}

/// Rebuilds a pickled `Analysis` from the texts of its files.
#[pyfunction]
pub fn _analysis_from_state(
    timeseries_csv: String,
    summary_json: String,
    angles_sto: String,
    loads_sto: String,
    markers_trc: String,
) -> Analysis {
    Analysis {
        timeseries_csv,
        summary_json,
        angles_sto,
        loads_sto,
        markers_trc,
    }
}

/// Analyses a `Trial` or a trial file with `handstand analyze`'s options as flags (`argv`).
#[pyfunction]
pub fn analyze(
    py: Python<'_>,
    trial: &Bound<'_, PyAny>,
    subject: &Bound<'_, PyAny>,
    argv: Vec<String>,
) -> PyResult<Analysis> {
    let options: AnalyzeOptions = parse(&argv)?;
    crate::trial::refuse_other_variations(&options.input.formats)?;
    let subject = Subject::from_arg(subject)?;
    let read;
    let trial: &Trial = match trial.downcast::<Trial>() {
        Ok(t) => t.get(),
        Err(_) => {
            let path: PathBuf = trial.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(
                    "analyze: give a handstand.Trial or the path of a trial file",
                )
            })?;
            read = Trial::read(
                py,
                &path,
                &options.input.formats,
                options.input.max_gap,
                &subject.subject,
            )?;
            &read
        }
    };
    py.allow_threads(|| Analysis::compute(trial, &subject, &options))
        .map_err(handstand_error)
}

/// trials.csv for analysed trials: per trial its input, folder, and summary.json text or
/// error message.
#[pyfunction]
pub fn trials_table(
    rows: Vec<(String, String, Option<String>, Option<String>)>,
) -> PyResult<String> {
    let summaries = rows
        .iter()
        .map(|(input, _, summary, _)| {
            summary
                .as_deref()
                .map(serde_json::from_str::<Summary>)
                .transpose()
                .map_err(|e| HandstandError::new_err(format!("{input}: summary: {e}")))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let table: Vec<TrialRow> = rows
        .into_iter()
        .zip(&summaries)
        .map(|((trial, folder, _, error), summary)| TrialRow {
            trial,
            folder,
            outcome: summary.as_ref().ok_or_else(|| error.unwrap_or_default()),
        })
        .collect();
    Ok(handstand_io::output::trials_table(&table))
}

/// The trials that paths name, as `handstand analyze` expands them: a folder of trial files
/// (.csv, .trc, .c3d) is its files in name order, any other folder one OpenPose recording.
#[pyfunction]
pub fn expand_trials(paths: Vec<PathBuf>) -> PyResult<Vec<PathBuf>> {
    for p in &paths {
        crate::require_exists(p)?;
    }
    handstand_app::source::expand(&paths).map_err(handstand_error)
}

/// A unique folder name per trial (its file stem), as `handstand analyze` names them.
#[pyfunction]
pub fn folder_names(trials: Vec<PathBuf>) -> Vec<String> {
    handstand_app::source::folder_names(&trials)
}
