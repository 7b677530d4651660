//! One way in: every format goes through the same loading and preprocessing, in one order
//! (docs/INPUT.md):
//!
//! 1. **read** the format into named markers in file units (`formats::*`, `trial_csv`);
//! 2. **clock**: a uniform clock seen through rounding is rebuilt, frames missing from it
//!    become missing samples (`handstand::clock::regularize`);
//! 3. **markers, plane, image axes, units and calibration**: the joints' markers chosen, 3D
//!    projected on the sagittal plane, image y flipped up, file units scaled to metres
//!    (`formats::markers::to_trial`);
//! 4. **plausibility**: the median segment lengths (robust to a few broken values) must be a
//!    human body's (`handstand::plausibility`), else an error that names the unit that would
//!    fit; then every value must lie within `LARGEST_COORDINATE_M` (else a broken cell, named
//!    by its line and column);
//! 5. **outliers**: the Hampel filter, if asked for, makes outliers missing;
//! 6. **gaps**: runs of missing samples up to the limit filled by interpolation, longer
//!    ones refused;
//! 7. **irregular clocks** resampled onto a uniform one (natural cubic spline).
//!
//! Every option means the same for every format, and an option that cannot apply to the
//! chosen input is an error (`ReadOptions` keeps "not given" apart from every value).

use crate::error::{Hint, InputError, ReadOption, Unit};
use crate::formats::keypoints::{
    is_pixel_keypoints_header, parse_mediapipe_csv, parse_mediapipe_json,
    parse_pixel_keypoints_csv, read_openpose_dir, Person,
};
use crate::formats::markers::{
    hampel, measure_static, repair_side_swaps, to_trial, Calibration, HipMethod, MarkerOptions,
    MarkerSet, Plane, Side, StaticMeasures, ELBOW, JOINTS,
};
use crate::formats::{c3d, kinovea, trc};
use crate::trial_csv::{parse_trial_csv, JOINT_COLUMNS};
use handstand::analysis::{Trial, COORDINATE_NAMES};
use handstand::clock::{regularize, resample_uniform, Clock};
use handstand::gaps::{fill_gaps, GapError, DEFAULT_MAX_GAP_FRAMES};
use handstand::plausibility::check_link_lengths;
use handstand::statistics::{median, upper_median};
use handstand::vec2::Vec2;
use std::path::Path;

/// Where a frame came from in its file: a text line, or a frame of a binary or multi-file
/// recording (numbered from 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    Line(usize),
    Frame(usize),
}

impl Location {
    /// `file:12` for a line, `file: frame 12` for a frame, to start an error message.
    pub fn in_file(&self, file: &Path) -> String {
        match self {
            Location::Line(l) => format!("{}:{l}", file.display()),
            Location::Frame(f) => format!("{}: frame {f}", file.display()),
        }
    }

    fn place(&self, e: InputError) -> InputError {
        match *self {
            Location::Line(l) => e.at_line(l),
            Location::Frame(f) => e.at_frame(f),
        }
    }
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Location::Line(l) => write!(f, "line {l}"),
            Location::Frame(k) => write!(f, "frame {k}"),
        }
    }
}

/// A run of missing (or outlying) samples in one coordinate that was filled.
#[derive(Clone, Debug, PartialEq)]
pub struct FilledRun {
    pub coordinate: &'static str,
    /// Frames (0-based) and where the first came from.
    pub first_frame: usize,
    pub frames: usize,
    pub first_location: Location,
}

/// The filled runs of a trial counted as a person counts them: by frames, whatever number of
/// coordinates each frame was missing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FilledGaps {
    /// Runs of consecutive frames in which at least one coordinate was filled.
    pub gaps: usize,
    /// Frames in which at least one coordinate was filled.
    pub frames: usize,
}

/// `filled` counted by frames: a frame missing all eight coordinates is one missing frame,
/// not eight, and neighbouring frames are one gap.
pub fn count_filled_gaps(filled: &[FilledRun]) -> FilledGaps {
    let mut frames: Vec<usize> = filled
        .iter()
        .flat_map(|r| r.first_frame..r.first_frame + r.frames)
        .collect();
    frames.sort_unstable();
    frames.dedup();
    FilledGaps {
        gaps: frames
            .iter()
            .enumerate()
            .filter(|&(i, &f)| i == 0 || frames[i - 1] + 1 != f)
            .count(),
        frames: frames.len(),
    }
}

/// A trial as read, with what was done to it on the way in.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedTrial {
    pub trial: Trial,
    /// The elbow of every frame, m, when `ReadOptions::elbow` asked for it.
    pub elbow: Option<Vec<Vec2>>,
    /// Where each frame came from, for errors that the analysis finds later.
    pub locations: Vec<Location>,
    pub filled: Vec<FilledRun>,
    /// What the reader noticed or decided (format, clock, units, plane, scale, markers).
    pub notes: Vec<String>,
    /// Metres per file unit the coordinates were scaled by (per pixel for a video's
    /// keypoints: x = s u, y = -s v for the pixel (u, v), origin top left, y down).
    pub metres_per_unit: f64,
}

/// The input formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// handstand's own CSV (time, wrist_x, wrist_y, ...).
    Csv,
    /// OpenSim TRC, as OpenSim, Sports2D and Pose2Sim write it.
    Trc,
    /// C3D motion capture.
    C3d,
    /// A folder of OpenPose JSON files, one per frame.
    Openpose,
    /// MediaPipe Pose landmarks, CSV or JSON.
    Mediapipe,
    /// Kinovea trajectory export (CSV).
    Kinovea,
}

impl Format {
    /// Every format, in the order options list them.
    pub const ALL: [Format; 6] = [
        Format::Csv,
        Format::Trc,
        Format::C3d,
        Format::Openpose,
        Format::Mediapipe,
        Format::Kinovea,
    ];

    /// The format's name as an option gives it (`--format trc`, `format="trc"`).
    pub fn key(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Trc => "trc",
            Format::C3d => "c3d",
            Format::Openpose => "openpose",
            Format::Mediapipe => "mediapipe",
            Format::Kinovea => "kinovea",
        }
    }

    /// What the format is, for an option's help.
    pub fn describe(self) -> &'static str {
        match self {
            Format::Csv => "handstand's own CSV (time, wrist_x, wrist_y, ...).",
            Format::Trc => "OpenSim TRC, as OpenSim, Sports2D and Pose2Sim write it.",
            Format::C3d => "C3D motion capture.",
            Format::Openpose => "A folder of OpenPose JSON files, one per frame.",
            Format::Mediapipe => "MediaPipe Pose landmarks, CSV or JSON.",
            Format::Kinovea => "Kinovea trajectory export (CSV).",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Format::Csv => "handstand CSV",
            Format::Trc => "TRC",
            Format::C3d => "C3D",
            Format::Openpose => "OpenPose",
            Format::Mediapipe => "MediaPipe",
            Format::Kinovea => "Kinovea",
        }
    }
}

/// How to read a trial. `None` means "not given": the format's default applies, and an
/// option given for a format it does not apply to is an error.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadOptions {
    /// None: decide from the extension and the content.
    pub format: Option<Format>,
    pub units: Option<Unit>,
    /// Frame rate, frames/s, for inputs without times.
    pub fps: Option<f64>,
    /// Marker names per joint (wrist, shoulder, hip, ankle, elbow).
    pub markers: [Option<String>; 5],
    /// Read the elbow too (the bent-arm variation's chain has it): `LoadedTrial::elbow`.
    pub elbow: bool,
    pub side: Option<Side>,
    pub plane: Option<Plane>,
    pub calibration: Calibration,
    pub trust_invalid: bool,
    pub min_confidence: Option<f64>,
    pub person: Option<Person>,
    pub image_size: Option<(f64, f64)>,
    /// Hampel filter (half window in frames, threshold in robust standard deviations).
    pub hampel: Option<(usize, f64)>,
    pub max_gap_frames: usize,
    /// How the hip centre is estimated from 3D pelvis markers (None: Harrington et al. 2007).
    pub hip_centre: Option<HipMethod>,
    /// The glenohumeral centre this far below the acromion marker, m (3D marker sets).
    pub shoulder_offset_m: Option<f64>,
    /// A static trial of the same 3D marker set, whose shoulder offset and leg lengths are
    /// used for every frame (`markers::measure_static`).
    pub static_trial: Option<std::path::PathBuf>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            format: None,
            units: None,
            fps: None,
            markers: Default::default(),
            elbow: false,
            side: None,
            plane: None,
            calibration: Calibration::FileUnits,
            trust_invalid: false,
            min_confidence: None,
            person: None,
            image_size: None,
            hampel: None,
            max_gap_frames: DEFAULT_MAX_GAP_FRAMES,
            hip_centre: None,
            shoulder_offset_m: None,
            static_trial: None,
        }
    }
}

/// Largest |coordinate|, m: no position in a recording of one gymnast is a kilometre from
/// the origin; such a value is a broken cell (a lost exponent, a sentinel).
pub const LARGEST_COORDINATE_M: f64 = 1000.0;

/// Longest median time step accepted, s: 5 frames/s. Video runs at 24 frames/s or more;
/// a slower clock is a unit error (milliseconds read as seconds).
pub const SLOWEST_STEP_S: f64 = 0.2;

/// Smallest robust standard deviation the Hampel filter uses, m: digitizing noise is a few
/// millimetres (the example presses carry 3 mm), so a departure within a few times 2 mm is
/// noise, not an outlier.
pub const HAMPEL_FLOOR_M: f64 = 0.002;

/// Lowest OpenPose confidence or MediaPipe visibility that counts as seen, by default.
pub const DEFAULT_MIN_CONFIDENCE: f64 = 0.3;

/// Extensions of the files a folder of trials holds (video aside): each is one trial.
pub const TRIAL_FILE_EXTENSIONS: [&str; 4] = ["csv", "trc", "c3d", "json"];

/// Whether `dir` is one OpenPose trial, a folder of per-frame JSON files, rather than a folder
/// of trials: a JSON file is named as OpenPose names its frames (`..._keypoints.json`), or
/// the first (by name) is an object with a `people` list, as every OpenPose frame is. A
/// MediaPipe JSON file (a list of frames, or an object with `frames`) is a whole trial, and a
/// folder of those is a folder of trials.
pub fn is_openpose_folder(dir: &Path) -> bool {
    let Ok(json) = crate::formats::keypoints::json_files(dir) else {
        return false;
    };
    let named_as_frames = json.iter().any(|p| {
        p.file_name().is_some_and(|n| {
            n.to_string_lossy()
                .to_ascii_lowercase()
                .ends_with("_keypoints.json")
        })
    });
    named_as_frames
        || json
            .first()
            .and_then(|first| std::fs::read_to_string(first).ok())
            .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
            .is_some_and(|v| v.get("people").is_some_and(serde_json::Value::is_array))
}

/// The format of `path`: folders are OpenPose; otherwise by extension, and for CSV by its
/// header.
pub fn detect_format(path: &Path, text_head: &str) -> Format {
    if path.is_dir() {
        return Format::Openpose;
    }
    match path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .as_deref()
    {
        Some("c3d") => Format::C3d,
        Some("trc") => Format::Trc,
        Some("json") => Format::Mediapipe,
        _ => {
            let header = text_head
                .lines()
                .find(|l| !l.trim().is_empty() && !l.starts_with('#'))
                .unwrap_or("")
                .to_ascii_lowercase();
            if header.contains("/0/x") || header.contains("/0/y") {
                Format::Kinovea
            } else if header.contains("landmark")
                || header.contains("right_wrist_x")
                || header.contains("left_wrist_x")
                || header.contains("_visibility")
            {
                Format::Mediapipe
            } else {
                Format::Csv
            }
        }
    }
}

fn read_text(path: &Path) -> Result<String, InputError> {
    let bytes = std::fs::read(path)
        .map_err(|e| InputError::new(path, format!("cannot read the file: {e}")))?;
    String::from_utf8(bytes).map_err(|e| {
        InputError::new(
            path,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Refuses options that cannot apply to `format`, naming them by what they are (the caller
/// knows its own names for them).
fn check_applicable(path: &Path, format: Format, o: &ReadOptions) -> Result<(), InputError> {
    let refuse = |what: &str, option| {
        Err(InputError::new(
            path,
            format!("{what} does not apply to {} input", format.name()),
        )
        .with_hint(Hint::Drop(option)))
    };
    let three_d = matches!(format, Format::Trc | Format::C3d);
    let keypoints = matches!(format, Format::Openpose | Format::Mediapipe);
    let has_times = matches!(format, Format::Trc | Format::C3d | Format::Kinovea);
    if o.plane.is_some() && !three_d {
        return refuse("a plane (for 3D data)", ReadOption::Plane);
    }
    if o.hip_centre.is_some() && !three_d {
        return refuse(
            "a hip-centre regression (for 3D pelvis markers)",
            ReadOption::HipCentre,
        );
    }
    if o.shoulder_offset_m.is_some() && !three_d {
        return refuse(
            "a shoulder offset (for 3D acromion markers)",
            ReadOption::ShoulderOffset,
        );
    }
    if o.static_trial.is_some() && !three_d {
        return refuse(
            "a static trial (of a 3D marker set)",
            ReadOption::StaticTrial,
        );
    }
    if o.side.is_some() && format == Format::Csv {
        return refuse(
            "a body side (its columns name the joints)",
            ReadOption::Side,
        );
    }
    if o.trust_invalid && format != Format::C3d {
        return refuse(
            "using points flagged invalid (a C3D residual flag)",
            ReadOption::TrustInvalid,
        );
    }
    if o.min_confidence.is_some() && !keypoints {
        return refuse("a keypoint confidence", ReadOption::MinConfidence);
    }
    if o.person.is_some() && format != Format::Openpose {
        return refuse("a person to follow (for OpenPose)", ReadOption::Person);
    }
    if o.image_size.is_some() && format != Format::Mediapipe {
        return refuse(
            "an image size (to undo MediaPipe's normalized coordinates)",
            ReadOption::ImageSize,
        );
    }
    if o.fps.is_some() && has_times {
        return refuse(
            "a frame rate (the file has its own times)",
            ReadOption::FrameRate,
        );
    }
    if keypoints && o.units.is_some_and(|u| u != Unit::Pixels) {
        return Err(InputError::new(
            path,
            format!(
                "{} keypoints are image coordinates (pixels), not {}",
                format.name(),
                o.units.map_or("", |u| u.symbol())
            ),
        )
        .with_hint(Hint::Drop(ReadOption::Units)));
    }
    if o.units.is_some_and(|u| u != Unit::Pixels)
        && !matches!(o.calibration, Calibration::FileUnits)
    {
        return Err(InputError::new(
            path,
            "both a unit and a calibration were given: a calibration sets the metres per file unit itself",
        )
        .with_hint(Hint::Drop(ReadOption::Units)));
    }
    Ok(())
}

/// Reads the named markers of any format, in file units.
fn read_markers(
    path: &Path,
    format: Format,
    o: &ReadOptions,
    text: &str,
) -> Result<MarkerSet, InputError> {
    let min_conf = o.min_confidence.unwrap_or(DEFAULT_MIN_CONFIDENCE);
    let unit_metres = o.units.and_then(Unit::metres);
    match format {
        Format::Csv => {
            let mpu = match o.units {
                Some(Unit::Pixels) => None,
                Some(u) => u.metres(),
                None => Some(1.0),
            };
            parse_trial_csv(path, text, mpu, o.fps)
        }
        Format::Trc => trc::parse(path, text, o.units.map(Unit::metres)),
        Format::C3d => {
            let bytes = std::fs::read(path)
                .map_err(|e| InputError::new(path, format!("cannot read the file: {e}")))?;
            let file = c3d::parse(path, &bytes)?;
            if o.units == Some(Unit::Pixels) {
                return Err(InputError::new(path, "C3D coordinates are never pixels")
                    .with_hint(Hint::Units(None)));
            }
            c3d::to_markers(path, &file, o.trust_invalid, unit_metres)
        }
        Format::Openpose => {
            let fps = o.fps.ok_or_else(|| {
                InputError::new(
                    path,
                    "OpenPose files have no times: the frame rate is needed",
                )
                .with_hint(Hint::FrameRate)
            })?;
            read_openpose_dir(path, fps, min_conf, o.person.unwrap_or(Person::Track))
        }
        Format::Mediapipe if is_pixel_keypoints_header(text) => {
            if o.image_size.is_some() {
                return Err(InputError::new(
                    path,
                    "the keypoints are in pixels (columns NAME_x_px): an image size does not apply",
                )
                .with_hint(Hint::Drop(ReadOption::ImageSize)));
            }
            parse_pixel_keypoints_csv(path, text, o.fps, min_conf)
        }
        Format::Mediapipe => {
            let image = o.image_size.ok_or_else(|| {
                InputError::new(
                    path,
                    "MediaPipe coordinates are normalized to the image: its size is needed",
                )
                .with_hint(Hint::ImageSize)
            })?;
            if path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json"))
            {
                parse_mediapipe_json(path, text, o.fps, image, min_conf)
            } else {
                parse_mediapipe_csv(path, text, o.fps, image, min_conf)
            }
        }
        Format::Kinovea => kinovea::parse(path, text, unit_metres),
    }
}

/// The text of a text file; empty for a folder (OpenPose) or a C3D, which are read as such.
fn text_of(path: &Path) -> Result<String, InputError> {
    let binary = path.is_dir()
        || path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("c3d"));
    if binary {
        Ok(String::new())
    } else {
        read_text(path)
    }
}

/// Reads a static trial of a 3D marker set (TRC or C3D, the trial's own reading options) and
/// measures it. A static trial that measures nothing is an error: it was given for a reason.
fn read_static(path: &Path, o: &ReadOptions) -> Result<StaticMeasures, InputError> {
    let text = text_of(path)?;
    let format = detect_format(path, &text);
    if !matches!(format, Format::Trc | Format::C3d) {
        return Err(InputError::new(
            path,
            format!(
                "a static trial is a 3D marker file (TRC or C3D), not {} input",
                format.name()
            ),
        ));
    }
    let measures = measure_static(&read_markers(path, format, o, &text)?);
    if measures.shoulder_offset_m.is_none() && measures.leg_length_m.iter().all(Option::is_none) {
        return Err(InputError::new(
            path,
            "the static trial has neither both acromion markers nor an ASIS and an ankle marker of one side of a known marker set: it measures nothing",
        ));
    }
    Ok(measures)
}

/// Reads a trial in any supported format through the whole preprocessing (module docs).
pub fn read_trial(path: &Path, o: &ReadOptions) -> Result<LoadedTrial, InputError> {
    let text = text_of(path)?;
    let format = o.format.unwrap_or_else(|| detect_format(path, &text));
    if let Some(fps) = o.fps.filter(|f| !(f.is_finite() && *f > 0.0)) {
        return Err(InputError::new(
            path,
            format!("the frame rate must be a positive number (got {fps})"),
        ));
    }
    check_applicable(path, format, o)?;
    let mut set = read_markers(path, format, o, &text)?;
    if set.locations.len() != set.time_s.len() {
        set.locations = (0..set.time_s.len()).map(Location::Frame).collect();
    }
    preprocess(path, format, set, o)
}

/// Reads keypoints found in the frames of a video (or a folder of images) at `path`, in
/// pixels: MediaPipe's landmarks, through the whole preprocessing as a MediaPipe file is.
pub fn read_video_keypoints(
    path: &Path,
    set: MarkerSet,
    o: &ReadOptions,
) -> Result<LoadedTrial, InputError> {
    check_applicable(path, Format::Mediapipe, o)?;
    if o.image_size.is_some() {
        return Err(InputError::new(
            path,
            "the keypoints of a video are in pixels: an image size does not apply",
        )
        .with_hint(Hint::Drop(ReadOption::ImageSize)));
    }
    preprocess(path, Format::Mediapipe, set, o)
}

/// Steps 2-7 of the module docs, on markers read from `path`.
pub fn preprocess(
    path: &Path,
    format: Format,
    mut set: MarkerSet,
    o: &ReadOptions,
) -> Result<LoadedTrial, InputError> {
    let mut notes = std::mem::take(&mut set.notes);
    if set.time_s.len() < 2 {
        return Err(InputError::new(
            path,
            format!("{} frame(s): a trial needs many more", set.time_s.len()),
        ));
    }
    // 2. The clock: times that go back (a reader that does not check), then a rate no camera
    // has (times in the wrong unit).
    if let Some(k) = set
        .time_s
        .windows(2)
        .position(|w| !(w[1] > w[0]) || !w[1].is_finite())
    {
        return Err(set.locations[k + 1].place(InputError::new(
            path,
            format!(
                "time {} s does not increase (previous frame: {} s)",
                set.time_s[k + 1],
                set.time_s[k]
            ),
        )));
    }
    let steps: Vec<f64> = set.time_s.windows(2).map(|w| w[1] - w[0]).collect();
    let median_step = upper_median(steps).unwrap_or(f64::NAN);
    if median_step > SLOWEST_STEP_S {
        return Err(InputError::new(
            path,
            format!(
                "the time steps are {median_step} s ({:.3} frames/s), too slow to record a movement; if the times are milliseconds, that is {:.1} frames/s (a handstand CSV takes them in a column named time_ms)",
                1.0 / median_step,
                1000.0 / median_step
            ),
        ));
    }
    let irregular = match regularize(&set.time_s) {
        clock @ Clock::Uniform { .. } => {
            note_clock(&clock, &set, &mut notes);
            insert_dropped_frames(&mut set, &clock);
            false
        }
        Clock::Irregular {
            smallest_step_s,
            largest_step_s,
        } => {
            notes.push(format!("clock: the time steps vary from {smallest_step_s:.4} s to {largest_step_s:.4} s, more than rounding explains; the trial is resampled onto a uniform clock of as many frames (natural cubic spline) after gaps are filled"));
            true
        }
    };
    // 3. Left and right swapped by a pose tool; markers, plane, image axes, units and
    // calibration.
    if matches!(format, Format::Openpose | Format::Mediapipe) {
        notes.extend(repair_side_swaps(&mut set));
    }
    let mut marker_opts = MarkerOptions {
        names: o.markers.clone(),
        elbow: o.elbow,
        side: match (o.side, set.preferred_side.take()) {
            (Some(side), _) => side,
            (None, Some((side, why))) => {
                notes.push(why);
                side
            }
            (None, None) => Side::Right,
        },
        plane: o.plane.unwrap_or(Plane::Auto),
        calibration: o.calibration,
        hip_method: o.hip_centre.unwrap_or_default(),
        shoulder_offset_m: o.shoulder_offset_m,
        static_trial: match &o.static_trial {
            Some(file) => Some(read_static(file, o)?),
            None => None,
        },
    };
    if let Some(s) = &marker_opts.static_trial {
        notes.extend(s.notes.iter().cloned());
    }
    if format == Format::Csv {
        for (slot, joint) in marker_opts.names.iter_mut().zip(JOINT_COLUMNS) {
            slot.get_or_insert_with(|| joint.to_string());
        }
        if o.elbow {
            marker_opts.names[ELBOW].get_or_insert_with(|| JOINTS[ELBOW].to_string());
        }
    }
    let (mut trial, conversion) = to_trial(&set, &marker_opts).map_err(|e| {
        let err = InputError::new(path, e.message);
        match e.hint {
            Some(h) => err.with_hint(h),
            None => err,
        }
    })?;
    if format != Format::Csv || o.markers.iter().any(Option::is_some) {
        notes.push(format!(
            "markers: wrist = {}, shoulder = {}, hip = {}, ankle = {}",
            conversion.markers[0],
            conversion.markers[1],
            conversion.markers[2],
            conversion.markers[3]
        ));
    }
    if let Some(elbow) = conversion
        .elbow_marker
        .as_ref()
        .filter(|_| format != Format::Csv || o.markers[ELBOW].is_some())
    {
        notes.push(format!("markers: elbow = {elbow}"));
    }
    notes.extend(conversion.notes);
    // 4. Plausibility.
    check_link_lengths(median_link_lengths(&trial)).map_err(|e| {
        let hint = match (set.metres_per_unit, &o.calibration) {
            (Some(mpu), Calibration::FileUnits) => {
                Hint::Units(e.plausible_factor.and_then(|f| Unit::of_size(mpu * f)))
            }
            _ => Hint::Calibration,
        };
        InputError::new(path, e.to_string()).with_hint(hint)
    })?;
    // The coordinates, each with its marker and its column in the file: the joints'
    // (`COORDINATE_NAMES`), then the elbow's where it is read.
    let column = |indices: &[usize], axis: usize| {
        indices
            .first()
            .and_then(|&m| set.columns.get(m).cloned().flatten())
            .map(|cols| cols[axis].clone())
    };
    let mut elbow = conversion.elbow.clone();
    let mut series: Vec<Coordinate> = COORDINATE_NAMES
        .iter()
        .enumerate()
        .map(|(c, &name)| Coordinate {
            name,
            values: trial.coordinate(c),
            marker: &conversion.markers[c / 2],
            column: column(&conversion.indices[c / 2], c % 2),
        })
        .collect();
    if let (Some(e), Some(marker)) = (&elbow, &conversion.elbow_marker) {
        for (axis, name) in ["elbow_x", "elbow_y"].into_iter().enumerate() {
            series.push(Coordinate {
                name,
                values: e.iter().map(|p| p.coordinate(axis)).collect(),
                marker,
                column: column(&conversion.elbow_indices, axis),
            });
        }
    }
    for Coordinate {
        name,
        values: x,
        column,
        ..
    } in &series
    {
        if let Some(k) = x.iter().position(|v| v.abs() > LARGEST_COORDINATE_M) {
            let err = set.locations[k].place(InputError::new(
                path,
                format!(
                    "{name} is {:.3e} m: beyond {LARGEST_COORDINATE_M} m, not a position (a broken value?)",
                    x[k]
                ),
            ));
            return Err(match (column, set.locations[k]) {
                (Some((col, header)), Location::Line(_)) => err.at_column(*col, header),
                _ => err,
            });
        }
    }
    // 5-6. Outliers and gaps.
    let mut filled = Vec::new();
    for Coordinate {
        name,
        values: x,
        marker,
        column,
    } in &mut series
    {
        if let Some((half, sigmas)) = o.hampel {
            let removed = hampel(x, half, sigmas, HAMPEL_FLOOR_M);
            if !removed.is_empty() {
                notes.push(format!(
                    "{name}: {} outlier(s) removed by the Hampel filter ({})",
                    removed.len(),
                    removed
                        .iter()
                        .map(|&k| set.locations[k].to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
        }
        let gaps = fill_gaps(&trial.time_s, x, o.max_gap_frames)
            .map_err(|e| gap_error(path, name, marker, column.as_ref(), &set.locations, e))?;
        filled.extend(gaps.into_iter().map(|g| FilledRun {
            coordinate: name,
            first_frame: g.start,
            frames: g.len,
            first_location: set.locations[g.start],
        }));
    }
    for (c, coordinate) in series.iter().take(COORDINATE_NAMES.len()).enumerate() {
        trial.set_coordinate(c, &coordinate.values);
    }
    if let Some(e) = &mut elbow {
        let (x, y) = (
            &series[COORDINATE_NAMES.len()],
            &series[COORDINATE_NAMES.len() + 1],
        );
        for (k, p) in e.iter_mut().enumerate() {
            *p = Vec2::new(x.values[k], y.values[k]);
        }
    }
    // 7. Irregular clocks.
    if irregular {
        let times = trial.time_s.clone();
        trial = trial.resampled_uniformly();
        if let Some(e) = &mut elbow {
            let xy: Vec<Vec<f64>> = (0..2)
                .map(|axis| e.iter().map(|p| p.coordinate(axis)).collect())
                .collect();
            let (_, resampled) = resample_uniform(&times, &xy);
            *e = (0..e.len())
                .map(|k| Vec2::new(resampled[0][k], resampled[1][k]))
                .collect();
        }
    }
    Ok(LoadedTrial {
        trial,
        elbow,
        locations: set.locations,
        filled,
        notes,
        metres_per_unit: conversion.metres_per_unit,
    })
}

/// One coordinate of the trial on its way through outliers and gaps.
struct Coordinate<'a> {
    name: &'static str,
    values: Vec<f64>,
    marker: &'a str,
    column: Option<(usize, String)>,
}

/// The median over the frames of each link's digitized length (`statistics::median`, as
/// the analysis takes it): arms, trunk, legs.
pub fn median_link_lengths(trial: &Trial) -> [f64; 3] {
    [0, 1, 2].map(|i| {
        median(
            trial
                .postures
                .iter()
                .map(|p| p.link_lengths()[i])
                .filter(|l| l.is_finite())
                .collect(),
        )
    })
}

fn note_clock(clock: &Clock, set: &MarkerSet, notes: &mut Vec<String>) {
    let Clock::Uniform {
        rate_hz,
        quantum_s,
        largest_change_s,
        start_s,
        ..
    } = clock
    else {
        return;
    };
    let dropped = clock.dropped_frames();
    let step = 1.0 / rate_hz;
    if *largest_change_s > 1e-9 * step.max(1.0) {
        notes.push(format!(
            "clock: the times are a uniform {rate_hz:.4} frames/s clock{}; rebuilt as t = {start_s} s + frame / {rate_hz:.4} (times moved by up to {:.2} ms)",
            quantum_s.map_or(String::new(), |q| format!(" rounded to {q} s (steps of {:.4}-{:.4} s)", min_step(&set.time_s), max_step(&set.time_s))),
            1e3 * largest_change_s
        ));
    }
    if !dropped.is_empty() {
        notes.push(format!(
            "clock: {} frame(s) missing from the {rate_hz:.4} frames/s clock (frames {}) are missing samples",
            dropped.len(),
            dropped.iter().map(|j| j.to_string()).collect::<Vec<_>>().join(", ")
        ));
    }
}

fn min_step(t: &[f64]) -> f64 {
    t.windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
}

fn max_step(t: &[f64]) -> f64 {
    t.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max)
}

/// Puts the samples on the rebuilt clock, with missing samples for its dropped frames.
fn insert_dropped_frames(set: &mut MarkerSet, clock: &Clock) {
    let (
        Some(times),
        Clock::Uniform {
            frame_of_sample, ..
        },
    ) = (clock.times(), clock)
    else {
        return;
    };
    if times.len() == set.time_s.len() {
        // Nothing dropped: the samples keep their places, on the rebuilt times.
        set.time_s = times;
        return;
    }
    let mut points = vec![vec![[f64::NAN; 3]; times.len()]; set.points.len()];
    let mut locations: Vec<Location> = (0..times.len()).map(Location::Frame).collect();
    for (k, &j) in frame_of_sample.iter().enumerate() {
        for (m, p) in points.iter_mut().enumerate() {
            p[j] = set.points[m][k];
        }
        locations[j] = set.locations[k];
    }
    set.time_s = times;
    set.points = points;
    set.locations = locations;
}

fn gap_error(
    path: &Path,
    name: &str,
    marker: &str,
    column: Option<&(usize, String)>,
    locations: &[Location],
    e: GapError,
) -> InputError {
    match e {
        GapError::TooLong { start, len, max } => {
            let (a, b) = (locations[start], locations[start + len - 1]);
            let span = match (a, b) {
                (Location::Line(a), Location::Line(b)) => format!("lines {a} to {b}"),
                _ => format!("frames {start} to {}", start + len - 1),
            };
            let what = match column {
                Some(_) => format!("{len} missing values in a row ({span}); at most {max} are filled"),
                None => format!("{name} (marker {marker}): {len} missing or invalid samples in a row ({span}); at most {max} are filled"),
            };
            let err = a.place(InputError::new(path, what)).with_hint(Hint::MaxGap);
            match (column, a) {
                (Some((c, n)), Location::Line(_)) => err.at_column(*c, n),
                _ => err,
            }
        }
        GapError::AllMissing => {
            let err = InputError::new(
                path,
                format!("{name} (marker {marker}): every sample is missing or invalid"),
            );
            match column {
                Some((c, n)) => err.at_column(*c, n),
                None => err,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filled_runs_are_counted_as_gaps_of_frames() {
        let run = |coordinate, first_frame, frames| FilledRun {
            coordinate,
            first_frame,
            frames,
            first_location: Location::Frame(first_frame),
        };
        // Frames 3-4 missing in every coordinate, frame 5 in one, frame 9 in two: frames 3-5
        // are one gap, frame 9 another.
        let mut filled: Vec<FilledRun> = COORDINATE_NAMES.iter().map(|c| run(c, 3, 2)).collect();
        filled.push(run("hip_x", 5, 1));
        filled.push(run("ankle_x", 9, 1));
        filled.push(run("ankle_y", 9, 1));
        assert_eq!(
            count_filled_gaps(&filled),
            FilledGaps { gaps: 2, frames: 4 }
        );
        assert_eq!(count_filled_gaps(&[]), FilledGaps { gaps: 0, frames: 0 });
    }

    /// A still body of plausible size, one marker per joint, at `time_s`.
    fn still(time_s: Vec<f64>) -> MarkerSet {
        let n = time_s.len();
        let joint = |x: f64, y: f64| vec![[x, y, 0.0]; n];
        MarkerSet {
            time_s,
            names: JOINT_COLUMNS.iter().map(|j| vec![j.to_string()]).collect(),
            points: vec![
                joint(0.0, 0.0),
                joint(0.0, 0.6),
                joint(-0.1, 1.1),
                joint(-1.0, 1.2),
            ],
            metres_per_unit: Some(1.0),
            locations: (0..n).map(|k| Location::Line(k + 2)).collect(),
            ..Default::default()
        }
    }

    fn run(set: MarkerSet) -> Result<LoadedTrial, InputError> {
        preprocess(
            Path::new("t.csv"),
            Format::Csv,
            set,
            &ReadOptions::default(),
        )
    }

    #[test]
    fn times_must_increase_and_be_a_camera_s() {
        let e = run(still(vec![0.0, 0.1, 0.05, 0.2])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:4: time 0.05 s does not increase (previous frame: 0.1 s)"
        );
        let e = run(still((0..10).map(|k| k as f64 * 40.0).collect())).unwrap_err();
        assert!(
            e.message
                .starts_with("the time steps are 40 s (0.025 frames/s)"),
            "{e}"
        );
        // 5 frames/s is the slowest clock accepted.
        assert!(run(still((0..10).map(|k| k as f64 * SLOWEST_STEP_S).collect())).is_ok());
    }

    #[test]
    fn a_still_body_reads_with_its_lengths_and_a_uniform_clock() {
        let t = run(still((0..20).map(|k| k as f64 / 25.0).collect())).unwrap();
        assert_eq!(t.trial.postures.len(), 20);
        assert!((t.trial.postures[3].link_lengths()[0] - 0.6).abs() < 1e-12);
        assert!(t.notes.is_empty(), "{:?}", t.notes);
        assert_eq!(t.locations[3], Location::Line(5));
    }

    #[test]
    fn options_that_do_not_apply_are_refused_with_what_to_drop() {
        let path = Path::new("t.csv");
        let with = |o: ReadOptions| check_applicable(path, Format::Csv, &o).unwrap_err();
        let e = with(ReadOptions {
            plane: Some(Plane::Xz),
            ..Default::default()
        });
        assert_eq!(
            e.to_string(),
            "t.csv: a plane (for 3D data) does not apply to handstand CSV input"
        );
        assert_eq!(e.hint, Some(Hint::Drop(ReadOption::Plane)));
        let e = with(ReadOptions {
            units: Some(Unit::Millimetres),
            calibration: Calibration::Scale(0.001),
            ..Default::default()
        });
        assert_eq!(e.hint, Some(Hint::Drop(ReadOption::Units)));
        assert!(check_applicable(
            path,
            Format::Trc,
            &ReadOptions {
                plane: Some(Plane::Xz),
                ..Default::default()
            }
        )
        .is_ok());
        let e = check_applicable(
            path,
            Format::Trc,
            &ReadOptions {
                fps: Some(30.0),
                ..Default::default()
            },
        )
        .unwrap_err();
        assert_eq!(e.hint, Some(Hint::Drop(ReadOption::FrameRate)));
    }
}
