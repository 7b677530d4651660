//! `handstand.Trial`: the joint coordinates of a press, read from a file by the CLI's reader
//! or given as numpy arrays. Arrays go through the reader's own preprocessing (clock, link
//! plausibility, outliers, gaps), so a trial is checked the same whichever way it came in.

use crate::options::{parse, ReadArgs};
use crate::subject::Subject;
use crate::{handstand_error, require_exists, HandstandError};
use clap::ValueEnum;
use handstand::analysis::{Trial as ModelTrial, COORDINATE_NAMES};
use handstand::gaps::DEFAULT_MAX_GAP_FRAMES;
use handstand::segments::{table_by_name, Subject as ModelSubject};
use handstand_app::input::{load_trial, InputArgs, UnitArg};
use handstand_app::source::declares_synthetic;
use handstand_app::Error;
use handstand_io::formats::markers::MarkerSet;
use handstand_io::read::{preprocess, FilledRun, Format, LoadedTrial, Location, ReadOptions};
use handstand_io::trial_csv::JOINT_COLUMNS;
use handstand_io::Unit;
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

/// The name a trial made from arrays has in messages (its frames are numbered from 0).
const ARRAY_TRIAL: &str = "handstand.Trial";

/// A press: times and the planar coordinates of wrist, shoulder, hip and ankle, in metres,
/// after the reader's preprocessing; with what the reader noticed.
#[pyclass(frozen, module = "handstand", name = "Trial")]
pub struct Trial {
    pub loaded: LoadedTrial,
    /// The file it was read from, or `handstand.Trial` for arrays.
    pub source: PathBuf,
    /// Whether the file declares itself synthetic (the project's example presses do).
    pub synthetic: bool,
}

/// `array` as a contiguous float64 numpy array of `ndim` dimensions.
fn float_array<'py>(
    array: &Bound<'py, PyAny>,
    what: &str,
    ndim: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let np = array.py().import_bound("numpy")?;
    let a = np
        .call_method1("ascontiguousarray", (array, "float64"))
        .map_err(|e| HandstandError::new_err(format!("{ARRAY_TRIAL}: {what}: not numbers: {e}")))?;
    let shape: Vec<usize> = a.getattr("shape")?.extract()?;
    if shape.len() != ndim || (ndim == 2 && shape[1] != 8) {
        let want = if ndim == 1 { "(n,)" } else { "(n, 8)" };
        return Err(HandstandError::new_err(format!(
            "{ARRAY_TRIAL}: {what} has shape ({}); give shape {want}",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(a)
}

/// The marker set that arrays stand for: one 2D marker per joint, named as handstand CSV
/// names its columns, so that `preprocess` treats it as a handstand CSV in `unit`.
fn marker_set(time_s: Vec<f64>, coordinates: &[f64], unit: Unit) -> MarkerSet {
    let n = time_s.len();
    MarkerSet {
        names: JOINT_COLUMNS.iter().map(|j| vec![j.to_string()]).collect(),
        points: (0..4)
            .map(|j| {
                (0..n)
                    .map(|k| {
                        [
                            coordinates[8 * k + 2 * j],
                            coordinates[8 * k + 2 * j + 1],
                            0.0,
                        ]
                    })
                    .collect()
            })
            .collect(),
        three_d: false,
        metres_per_unit: unit.metres(),
        y_down: false,
        notes: vec![],
        locations: (0..n).map(Location::Frame).collect(),
        columns: vec![None; 4],
        time_s,
        preferred_side: None,
    }
}

/// A pickled frame location: a line as itself (lines count from 1), frame `f` as `-(f + 1)`.
fn encode_location(l: &Location) -> i64 {
    match *l {
        Location::Line(l) => l as i64,
        Location::Frame(f) => -(f as i64) - 1,
    }
}

fn decode_location(v: i64) -> Location {
    if v > 0 {
        Location::Line(v as usize)
    } else {
        Location::Frame((-v - 1) as usize)
    }
}

impl Trial {
    /// Rows of 8 coordinates, frame after frame.
    fn flat_coordinates(trial: &ModelTrial) -> Vec<f64> {
        trial
            .postures
            .iter()
            .flat_map(|p| p.joints().into_iter().flat_map(|j| [j.x, j.y]))
            .collect()
    }

    fn from_arrays(
        time_s: Vec<f64>,
        coordinates: &[f64],
        unit: Unit,
        options: &ReadOptions,
    ) -> Result<LoadedTrial, Error> {
        let set = marker_set(time_s, coordinates, unit);
        Ok(preprocess(
            Path::new(ARRAY_TRIAL),
            Format::Csv,
            set,
            options,
        )?)
    }

    /// Reads `path` with the CLI's reader options; `subject` only matters for
    /// `--calibrate-from-subject`.
    pub fn read(
        py: Python<'_>,
        path: &Path,
        formats: &InputArgs,
        max_gap: usize,
        subject: &ModelSubject,
    ) -> PyResult<Self> {
        require_exists(path)?;
        let loaded = py
            .allow_threads(|| load_trial(path, formats, max_gap, subject))
            .map_err(handstand_error)?;
        Ok(Trial {
            loaded,
            source: path.to_path_buf(),
            synthetic: declares_synthetic(path),
        })
    }
}

#[pymethods]
impl Trial {
    /// A trial from numpy arrays: `time_s` of shape (n,), `coordinates` of shape (n, 8) in
    /// the order wrist_x, wrist_y, shoulder_x, shoulder_y, hip_x, hip_y, ankle_x, ankle_y, in
    /// `units` (m, cm or mm). NaN marks a missing sample: runs of up to `max_gap` frames are
    /// filled by linear interpolation; `hampel=(half_window, n_sigmas)` removes outliers
    /// first. Checked as a file would be: times increasing, a human body's link lengths.
    #[new]
    #[pyo3(signature = (time_s, coordinates, *, units = "m", hampel = None, max_gap = DEFAULT_MAX_GAP_FRAMES))]
    fn new(
        py: Python<'_>,
        time_s: &Bound<'_, PyAny>,
        coordinates: &Bound<'_, PyAny>,
        units: &str,
        hampel: Option<(usize, f64)>,
        max_gap: usize,
    ) -> PyResult<Self> {
        let unit = match UnitArg::from_str(units, true) {
            Ok(UnitArg::M) => Unit::Metres,
            Ok(UnitArg::Cm) => Unit::Centimetres,
            Ok(UnitArg::Mm) => Unit::Millimetres,
            _ => {
                return Err(HandstandError::new_err(format!(
                    "{ARRAY_TRIAL}: units '{units}': give m, cm or mm (pixels need a calibration: read the file with read_trial(path, units=\"px\", scale=...))"
                )))
            }
        };
        let t = float_array(time_s, "time_s", 1)?;
        let c = float_array(coordinates, "coordinates", 2)?;
        let t: PyReadonlyArray1<f64> = t.extract()?;
        let c: PyReadonlyArray2<f64> = c.extract()?;
        if t.len() != c.shape()[0] {
            return Err(HandstandError::new_err(format!(
                "{ARRAY_TRIAL}: {} times but {} rows of coordinates",
                t.len(),
                c.shape()[0]
            )));
        }
        let time_s = t.as_slice()?.to_vec();
        let coordinates = c.as_slice()?;
        let options = ReadOptions {
            hampel,
            max_gap_frames: max_gap,
            ..ReadOptions::default()
        };
        let loaded = py
            .allow_threads(|| Self::from_arrays(time_s, coordinates, unit, &options))
            .map_err(handstand_error)?;
        Ok(Trial {
            loaded,
            source: PathBuf::from(ARRAY_TRIAL),
            synthetic: false,
        })
    }

    /// Times of the frames, s, shape (n,).
    #[getter]
    fn time_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice_bound(py, &self.loaded.trial.time_s)
    }

    /// Coordinates, m, shape (n, 8): wrist_x, wrist_y, shoulder_x, shoulder_y, hip_x, hip_y,
    /// ankle_x, ankle_y.
    #[getter]
    fn coordinates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.loaded.trial.time_s.len();
        PyArray1::from_vec_bound(py, Self::flat_coordinates(&self.loaded.trial)).reshape([n, 8])
    }

    /// The names of the eight columns of `coordinates`.
    #[classattr]
    fn coordinate_names() -> Vec<&'static str> {
        COORDINATE_NAMES.to_vec()
    }

    /// What the reader noticed or decided (format, clock, units, plane, scale, markers).
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.loaded.notes.clone()
    }

    /// The file the trial was read from (`handstand.Trial` for arrays).
    #[getter]
    fn source(&self) -> String {
        self.source.display().to_string()
    }

    /// Whether the file declares the trial SYNTHETIC (made by a model, not measured).
    #[getter]
    fn synthetic(&self) -> bool {
        self.synthetic
    }

    fn __len__(&self) -> usize {
        self.loaded.trial.time_s.len()
    }

    fn __repr__(&self) -> String {
        let t = &self.loaded.trial.time_s;
        format!(
            "Trial(source={:?}, frames={}, time_s={}..{})",
            self.source(),
            t.len(),
            t.first().unwrap_or(&f64::NAN),
            t.last().unwrap_or(&f64::NAN)
        )
    }

    fn __reduce__(&self, py: Python<'_>) -> PyResult<(PyObject, PyObject)> {
        let rebuild = py
            .import_bound("handstand._handstand")?
            .getattr("_trial_from_state")?;
        let l = &self.loaded;
        let filled: Vec<(usize, usize, usize)> = l
            .filled
            .iter()
            .map(|f| {
                let c = COORDINATE_NAMES
                    .iter()
                    .position(|n| *n == f.coordinate)
                    .unwrap_or(0);
                (c, f.first_frame, f.frames)
            })
            .collect();
        let state = (
            self.time_s(py),
            self.coordinates(py)?,
            self.source(),
            self.synthetic,
            l.notes.clone(),
            l.locations.iter().map(encode_location).collect::<Vec<_>>(),
            filled,
            l.metres_per_unit,
        );
        Ok((rebuild.unbind(), state.into_py(py)))
    }
}

/// Rebuilds a pickled `Trial` (the state `Trial.__reduce__` gives).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn _trial_from_state(
    time_s: PyReadonlyArray1<'_, f64>,
    coordinates: PyReadonlyArray2<'_, f64>,
    source: PathBuf,
    synthetic: bool,
    notes: Vec<String>,
    locations: Vec<i64>,
    filled: Vec<(usize, usize, usize)>,
    metres_per_unit: f64,
) -> PyResult<Trial> {
    let time_s = time_s.as_slice()?.to_vec();
    let mut trial = ModelTrial {
        postures: vec![Default::default(); time_s.len()],
        time_s,
    };
    let flat = coordinates.as_slice()?;
    for c in 0..8 {
        let x: Vec<f64> = flat.iter().skip(c).step_by(8).copied().collect();
        trial.set_coordinate(c, &x);
    }
    let locations: Vec<Location> = locations.into_iter().map(decode_location).collect();
    let filled = filled
        .into_iter()
        .map(|(c, first_frame, frames)| FilledRun {
            coordinate: COORDINATE_NAMES[c],
            first_frame,
            frames,
            first_location: locations[first_frame],
        })
        .collect();
    Ok(Trial {
        loaded: LoadedTrial {
            trial,
            // `read_trial` reads the pike press only, which has no elbow.
            elbow: None,
            locations,
            filled,
            notes,
            metres_per_unit,
        },
        source,
        synthetic,
    })
}

/// The `Trial` and `Analysis` of the Python package are the pike press's (three links): a
/// `variation=` other than it is refused, naming the command that analyses it.
pub fn refuse_other_variations(formats: &handstand_app::input::InputArgs) -> PyResult<()> {
    let v = formats.variation.0;
    if v == handstand::variation::Variation::Pike {
        return Ok(());
    }
    Err(HandstandError::new_err(format!(
        "variation=\"{v}\": handstand.Trial and handstand.Analysis hold the pike press's three links; the {v} press is analysed by the command line, `handstand analyze TRIAL --variation {v}` (docs/VARIATIONS.md)"
    )))
}

/// Reads a trial file in any format `handstand analyze` reads, with its reader options as
/// command-line flags (`argv`); `subject` for `--calibrate-from-subject`.
#[pyfunction]
#[pyo3(signature = (path, argv, subject = None))]
pub fn read_trial(
    py: Python<'_>,
    path: PathBuf,
    argv: Vec<String>,
    subject: Option<&Bound<'_, PyAny>>,
) -> PyResult<Trial> {
    let args: ReadArgs = parse(&argv)?;
    refuse_other_variations(&args.formats)?;
    let subject = match subject {
        Some(s) => Subject::from_arg(s)?.subject,
        None if args.formats.calibrate_from_subject => {
            return Err(HandstandError::new_err(format!(
                "{}: calibrate_from_subject needs subject=",
                path.display()
            )))
        }
        // Without a subject only the calibration from a subject needs one, refused above.
        None => ModelSubject::new(1.0, table_by_name("dempster").expect("a known table")),
    };
    Trial::read(py, &path, &args.formats, args.max_gap, &subject)
}
