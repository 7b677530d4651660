//! Video keypoints: OpenPose JSON folders (BODY_25 and COCO-18) and MediaPipe Pose
//! landmarks (CSV or JSON). Both are image coordinates: pixels with y down (MediaPipe's are
//! normalized to the image and scaled back by the image size).

use super::markers::MarkerSet;
pub use super::tracking::Person;
use super::tracking::{self, Frame, NoSuchPerson, Segments};
use crate::error::InputError;
use serde_json::Value;
use std::path::Path;

/// BODY_25 keypoint names, in OpenPose's order.
pub const BODY_25: [&str; 25] = [
    "Nose",
    "Neck",
    "RShoulder",
    "RElbow",
    "RWrist",
    "LShoulder",
    "LElbow",
    "LWrist",
    "MidHip",
    "RHip",
    "RKnee",
    "RAnkle",
    "LHip",
    "LKnee",
    "LAnkle",
    "REye",
    "LEye",
    "REar",
    "LEar",
    "LBigToe",
    "LSmallToe",
    "LHeel",
    "RBigToe",
    "RSmallToe",
    "RHeel",
];

/// COCO-18 keypoint names, in OpenPose's order.
pub const COCO_18: [&str; 18] = [
    "Nose",
    "Neck",
    "RShoulder",
    "RElbow",
    "RWrist",
    "LShoulder",
    "LElbow",
    "LWrist",
    "RHip",
    "RKnee",
    "RAnkle",
    "LHip",
    "LKnee",
    "LAnkle",
    "REye",
    "LEye",
    "REar",
    "LEar",
];

/// MediaPipe Pose's 33 landmarks, in order.
pub const MEDIAPIPE_33: [&str; 33] = [
    "nose",
    "left_eye_inner",
    "left_eye",
    "left_eye_outer",
    "right_eye_inner",
    "right_eye",
    "right_eye_outer",
    "left_ear",
    "right_ear",
    "mouth_left",
    "mouth_right",
    "left_shoulder",
    "right_shoulder",
    "left_elbow",
    "right_elbow",
    "left_wrist",
    "right_wrist",
    "left_pinky",
    "right_pinky",
    "left_index",
    "right_index",
    "left_thumb",
    "right_thumb",
    "left_hip",
    "right_hip",
    "left_knee",
    "right_knee",
    "left_ankle",
    "right_ankle",
    "left_heel",
    "right_heel",
    "left_foot_index",
    "right_foot_index",
];

/// BODY_25's wrist-shoulder, shoulder-hip and hip-ankle keypoint pairs, right then left.
const BODY_25_SEGMENTS: Segments = [(4, 2), (2, 9), (9, 11), (7, 5), (5, 12), (12, 14)];

/// COCO-18's wrist-shoulder, shoulder-hip and hip-ankle keypoint pairs, right then left.
const COCO_18_SEGMENTS: Segments = [(4, 2), (2, 8), (8, 10), (7, 5), (5, 11), (11, 13)];

/// MediaPipe's wrist-shoulder, shoulder-hip and hip-ankle landmark pairs, right then left.
const MEDIAPIPE_33_SEGMENTS: Segments =
    [(16, 12), (12, 24), (24, 28), (15, 11), (11, 23), (23, 27)];

fn json_error(file: &Path, e: serde_json::Error) -> InputError {
    InputError::new(file, format!("not valid JSON: {e}")).at_line(e.line())
}

fn no_such_person(file: &Path, e: NoSuchPerson) -> InputError {
    InputError::new(
        file,
        format!(
            "person {} was asked for, but the first frame with anyone (frame {}) lists {} person(s), numbered from 0",
            e.index, e.frame, e.people
        ),
    )
}

/// (x, y, confidence) triples of one person, as OpenPose lists them.
fn triples(v: &Value) -> Option<Vec<[f64; 3]>> {
    let a = v.as_array()?;
    if a.len() % 3 != 0 {
        return None;
    }
    a.chunks(3)
        .map(|c| Some([c[0].as_f64()?, c[1].as_f64()?, c[2].as_f64()?]))
        .collect()
}

/// An OpenPose keypoint as seen: None for `0, 0, 0` (OpenPose's "not detected") and for a
/// confidence below `min_confidence`.
fn seen(p: [f64; 3], min_confidence: f64) -> Option<[f64; 2]> {
    (p[2] >= min_confidence && p != [0.0; 3]).then_some([p[0], p[1]])
}

/// The people of one OpenPose frame file: each person's (x, y, confidence) keypoints.
pub fn parse_openpose_frame(file: &Path, text: &str) -> Result<Vec<Vec<[f64; 3]>>, InputError> {
    let err = |m: String| InputError::new(file, m);
    let v: Value = serde_json::from_str(text).map_err(|e| json_error(file, e))?;
    let people = v
        .get("people")
        .and_then(Value::as_array)
        .ok_or_else(|| err("no 'people' list: not an OpenPose keypoints file".into()))?;
    people
        .iter()
        .enumerate()
        .map(|(i, p)| {
            p.get("pose_keypoints_2d").and_then(triples).ok_or_else(|| {
                err(format!(
                    "people[{i}].pose_keypoints_2d is not a list of x, y, confidence numbers"
                ))
            })
        })
        .collect()
}

/// The frame number in an OpenPose file name: the digits just before `_keypoints`
/// (`clip_000000000012_keypoints.json` is frame 12; OpenPose names a video's frames by
/// their position in the video), else the last run of digits in the name without its
/// extension; None when the name has no digits.
pub fn frame_number(file: &Path) -> Result<Option<u64>, InputError> {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let before_keypoints = stem
        .rfind("_keypoints")
        .map(|i| &stem[..i])
        .filter(|s| s.ends_with(|c: char| c.is_ascii_digit()));
    let name = before_keypoints.unwrap_or(&stem);
    let Some(end) = name.rfind(|c: char| c.is_ascii_digit()).map(|i| i + 1) else {
        return Ok(None);
    };
    let head = name[..end].trim_end_matches(|c: char| c.is_ascii_digit());
    let digits = &name[head.len()..end];
    digits.parse().map(Some).map_err(|_| {
        InputError::new(
            file,
            format!("frame number {digits} in the name is too large"),
        )
    })
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Where the frame files lie in time.
#[derive(Clone, Debug, PartialEq)]
struct Timeline {
    /// Per file, in the order given, its frame (row) of the recording.
    rows: Vec<usize>,
    /// Frames in all, from the first file's to the last file's.
    len: usize,
    /// The frame numbers of consecutive frames differ by this (OpenPose `--frame_step`).
    step: u64,
    notes: Vec<String>,
}

/// Places OpenPose frame files in time by the frame numbers in their names (`frame_number`):
/// frame k of the recording is frame number `first + k * step`, at `k * step / fps` s, where
/// `step` is the greatest common divisor of the differences of the numbers. A number without
/// its file is a missing frame, so a lost file is a gap and never shifts later times. When no
/// name has a number the files are taken in name order. Refused: no files, a mix of names
/// with and without numbers, a number twice, and more frames missing than present (at most
/// twice as many frames as files).
fn timeline(dir: &Path, files: &[std::path::PathBuf]) -> Result<Timeline, InputError> {
    let err = |file: &Path, m: String| InputError::new(file, m);
    if files.is_empty() {
        return Err(err(
            dir,
            "no .json files: expected one OpenPose keypoints file per frame".into(),
        ));
    }
    let numbers = files
        .iter()
        .map(|f| frame_number(f))
        .collect::<Result<Vec<_>, _>>()?;
    let numbered = numbers.iter().position(Option::is_some);
    match (numbers.iter().position(Option::is_none), numbered) {
        (Some(_), None) => {
            return Ok(Timeline {
                rows: (0..files.len()).collect(),
                len: files.len(),
                step: 1,
                notes: vec!["no frame numbers in the file names: one frame per file in name order, so a missing file would go unnoticed".into()],
            })
        }
        (Some(u), Some(n)) => {
            return Err(err(
                &files[u],
                format!(
                    "no frame number in the name, while {} has one: cannot place the frames in time (keep one clip per folder, named as OpenPose names them)",
                    files[n].display()
                ),
            ))
        }
        (None, _) => {}
    }
    let mut order: Vec<(u64, usize)> = numbers
        .iter()
        .enumerate()
        .filter_map(|(i, n)| Some(((*n)?, i)))
        .collect();
    order.sort_unstable();
    if let Some(w) = order.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(err(
            &files[w[1].1],
            format!(
                "frame number {} again: {} has it too (two clips in one folder?)",
                w[0].0,
                files[w[0].1].display()
            ),
        ));
    }
    let (first, last) = (order[0].0, order[order.len() - 1].0);
    let step = order
        .windows(2)
        .map(|w| w[1].0 - w[0].0)
        .fold(0, gcd)
        .max(1);
    let len = (last - first) / step + 1;
    if len > 2 * files.len() as u64 {
        return Err(err(
            dir,
            format!(
                "the file names number frames {first} to {last} (in steps of {step}), {len} frames, but only {} files are present: more frames would be missing than present",
                files.len()
            ),
        ));
    }
    let len = len as usize;
    let mut rows = vec![0; files.len()];
    let mut present = vec![false; len];
    for &(n, i) in &order {
        rows[i] = ((n - first) / step) as usize;
        present[rows[i]] = true;
    }
    let mut note = format!(
        "frame numbers {first} to {last} from the file names: time = (number - {first}) / fps"
    );
    if step > 1 {
        note += &format!(", every {step}th frame of the video (OpenPose's frame step), so the frame rate given is the video's");
    }
    match (first, step) {
        (0, 1) => {}
        (_, 1) => note += &format!("; frame k here is number {first} + k"),
        _ => note += &format!("; frame k here is number {first} + {step} k"),
    }
    let mut notes = vec![note];
    let missing: Vec<usize> = (0..len).filter(|&k| !present[k]).collect();
    if !missing.is_empty() {
        notes.push(format!(
            "{} frame file(s) missing (frames {}): gaps at their times",
            missing.len(),
            tracking::ranges(&missing)
        ));
    }
    Ok(Timeline {
        rows,
        len,
        step,
        notes,
    })
}

/// The `.json` files of a folder, by name.
pub(crate) fn json_files(dir: &Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .is_some_and(|x| x.eq_ignore_ascii_case("json"))
        })
        .collect();
    files.sort();
    Ok(files)
}

/// Reads an OpenPose output folder: one `*.json` file per frame, placed in time at `fps` by
/// the frame number in its name (`timeline`). Keypoints `0, 0, 0` or below `min_confidence`
/// are missing. One person is followed by `tracking::track`: frames where that person is
/// not found are missing (NaN), never another person.
pub fn read_openpose_dir(
    dir: &Path,
    fps: f64,
    min_confidence: f64,
    person: Person,
) -> Result<MarkerSet, InputError> {
    let err = |file: &Path, m: String| InputError::new(file, m);
    let files = json_files(dir).map_err(|e| err(dir, format!("cannot read the folder: {e}")))?;
    let timeline = timeline(dir, &files)?;
    let mut frames: Vec<Frame> = (0..timeline.len)
        .map(|k| Frame {
            time_s: (k as u64 * timeline.step) as f64 / fps,
            people: Vec::new(),
        })
        .collect();
    let mut file_of_row: Vec<Option<&Path>> = vec![None; timeline.len];
    let mut by_time: Vec<usize> = (0..files.len()).collect();
    by_time.sort_by_key(|&i| timeline.rows[i]);
    let mut layout: Option<usize> = None;
    for i in by_time {
        let (f, row) = (&files[i], timeline.rows[i]);
        file_of_row[row] = Some(f);
        let text =
            std::fs::read_to_string(f).map_err(|e| err(f, format!("cannot read the file: {e}")))?;
        for (i, kp) in parse_openpose_frame(f, &text)?.into_iter().enumerate() {
            if kp.is_empty() {
                continue;
            }
            match layout {
                None if kp.len() == 25 || kp.len() == 18 => layout = Some(kp.len()),
                None => {
                    return Err(err(
                        f,
                        format!(
                            "people[{i}] has {} keypoints: expected 25 (BODY_25) or 18 (COCO)",
                            kp.len()
                        ),
                    ))
                }
                Some(n) if n != kp.len() => {
                    return Err(err(
                        f,
                        format!(
                            "people[{i}] has {} keypoints where earlier frames have {n}",
                            kp.len()
                        ),
                    ))
                }
                _ => {}
            }
            frames[row]
                .people
                .push(kp.iter().map(|p| seen(*p, min_confidence)).collect());
        }
    }
    let n = layout.ok_or_else(|| err(dir, "no person is detected in any frame".into()))?;
    let (layout_name, names, segments) = if n == 25 {
        ("BODY_25", &BODY_25[..], &BODY_25_SEGMENTS)
    } else {
        ("COCO-18", &COCO_18[..], &COCO_18_SEGMENTS)
    };
    let track = tracking::track(&frames, segments, person)
        .map_err(|e| no_such_person(file_of_row[e.frame].unwrap_or(dir), e))?;
    let points = (0..n)
        .map(|k| {
            frames
                .iter()
                .zip(&track.chosen)
                .map(|(f, c)| match c.and_then(|i| f.people[i][k]) {
                    Some([x, y]) => [x, y, 0.0],
                    None => [f64::NAN; 3],
                })
                .collect()
        })
        .collect();
    let mut notes = vec![format!(
        "OpenPose {layout_name} keypoints from {} frame files at {fps} frames/s, confidence threshold {min_confidence}",
        files.len()
    )];
    notes.extend(timeline.notes);
    notes.extend(track.notes(&frames));
    Ok(MarkerSet {
        time_s: frames.iter().map(|f| f.time_s).collect(),
        names: names.iter().map(|s| vec![s.to_string()]).collect(),
        points,
        three_d: false,
        metres_per_unit: None,
        y_down: true,
        notes,
        ..Default::default()
    })
}

/// A landmark's index from its MediaPipe name or number.
fn landmark_index(s: &str) -> Option<usize> {
    let s = s.trim().to_ascii_lowercase();
    s.parse::<usize>()
        .ok()
        .filter(|i| *i < 33)
        .or_else(|| MEDIAPIPE_33.iter().position(|n| *n == s))
        .or_else(|| {
            s.strip_prefix("landmark_")
                .and_then(|n| n.parse().ok())
                .filter(|i: &usize| *i < 33)
        })
}

/// A landmark (x, y normalized, visibility) in pixels, when visible and finite.
fn landmark_px(l: [f64; 3], image: (f64, f64), min_visibility: f64) -> Option<[f64; 2]> {
    (l[2] >= min_visibility && l[0].is_finite() && l[1].is_finite())
        .then_some([l[0] * image.0, l[1] * image.1])
}

/// Builds the marker set from per-frame landmark lists (x, y normalized, visibility).
fn mediapipe_set(
    time_s: Vec<f64>,
    frames: Vec<[[f64; 3]; 33]>,
    image: (f64, f64),
    min_visibility: f64,
    notes: Vec<String>,
) -> MarkerSet {
    let points = (0..33)
        .map(|k| {
            frames
                .iter()
                .map(|f| match landmark_px(f[k], image, min_visibility) {
                    Some([x, y]) => [x, y, 0.0],
                    None => [f64::NAN; 3],
                })
                .collect()
        })
        .collect();
    MarkerSet {
        time_s,
        names: MEDIAPIPE_33.iter().map(|n| vec![n.to_string()]).collect(),
        points,
        three_d: false,
        metres_per_unit: None,
        y_down: true,
        notes,
        ..Default::default()
    }
}

fn frame_time(v: &Value) -> Option<f64> {
    ["time_s", "time", "timestamp"]
        .iter()
        .find_map(|k| v.get(k).and_then(Value::as_f64))
        .or_else(|| {
            v.get("timestamp_ms")
                .and_then(Value::as_f64)
                .map(|ms| ms / 1000.0)
        })
}

/// One pose: 33 `{x, y, visibility}` objects (visibility 1 when absent). `at` names the
/// pose in messages.
fn parse_pose(lms: &[Value], at: &str) -> Result<[[f64; 3]; 33], String> {
    if lms.len() != 33 {
        return Err(format!(
            "{at}: {} landmarks, MediaPipe Pose has 33",
            lms.len()
        ));
    }
    let mut out = [[f64::NAN; 3]; 33];
    for (k, l) in lms.iter().enumerate() {
        let g = |key: &str| l.get(key).and_then(Value::as_f64);
        let number =
            |key: &str| g(key).ok_or_else(|| format!("{at} landmark {k}: no number '{key}'"));
        out[k] = [number("x")?, number("y")?, g("visibility").unwrap_or(1.0)];
    }
    Ok(out)
}

/// The poses of frame `i`'s landmark list: one pose (33 landmark objects), several (a list
/// of such lists, as MediaPipe Tasks' PoseLandmarker writes `pose_landmarks`), or none (an
/// empty list: nobody detected).
fn parse_poses(lms: &[Value], i: usize) -> Result<Vec<[[f64; 3]; 33]>, String> {
    if !lms.first().is_some_and(Value::is_array) {
        return if lms.is_empty() {
            Ok(Vec::new())
        } else {
            parse_pose(lms, &format!("frame {i}")).map(|p| vec![p])
        };
    }
    lms.iter()
        .enumerate()
        .map(|(p, pose)| {
            let at = format!("frame {i} pose {p}");
            let pose = pose
                .as_array()
                .ok_or_else(|| format!("{at}: not a list of 33 landmarks"))?;
            parse_pose(pose, &at)
        })
        .collect()
}

/// MediaPipe landmarks saved as JSON: a list of frames, each a list of 33 `{x, y, z,
/// visibility}` objects or an object holding them under `landmarks` or `pose_landmarks`
/// (with an optional `time_s`, `time`, `timestamp` or `timestamp_ms`). A frame may hold
/// several poses, a list of such lists (MediaPipe Tasks' PoseLandmarker), or none (`[]`, a
/// gap); when any frame holds several, one person is followed by `tracking::track` from
/// the largest pose of the first frame with anyone, in pixels.
pub fn parse_mediapipe_json(
    file: &Path,
    text: &str,
    fps: Option<f64>,
    image: (f64, f64),
    min_visibility: f64,
) -> Result<MarkerSet, InputError> {
    let err = |m: String| InputError::new(file, m);
    let v: Value = serde_json::from_str(text).map_err(|e| json_error(file, e))?;
    let list = v
        .as_array()
        .or_else(|| v.get("frames").and_then(Value::as_array))
        .ok_or_else(|| err("expected a list of frames (or an object with 'frames')".into()))?;
    let mut frames = Vec::with_capacity(list.len());
    for (i, f) in list.iter().enumerate() {
        let lms = f
            .as_array()
            .or_else(|| f.get("landmarks").and_then(Value::as_array))
            .or_else(|| f.get("pose_landmarks").and_then(Value::as_array));
        let lms = lms.ok_or_else(|| err(format!("frame {i}: no list of 33 landmarks")))?;
        let poses = parse_poses(lms, i).map_err(err)?;
        let time_s = match (frame_time(f), fps) {
            (Some(t), _) => t,
            (None, Some(r)) => i as f64 / r,
            (None, None) => {
                return Err(err(format!(
                    "frame {i} has no time, and no frame rate was given"
                ))
                .with_hint(crate::error::Hint::FrameRate))
            }
        };
        frames.push((time_s, poses));
    }
    let mut notes = vec![format!(
        "MediaPipe Pose landmarks, image {}x{} px, visibility threshold {min_visibility}",
        image.0, image.1
    )];
    let chosen: Vec<Option<usize>> = if frames.iter().any(|(_, p)| p.len() > 1) {
        let seen: Vec<Frame> = frames
            .iter()
            .map(|(t, poses)| Frame {
                time_s: *t,
                people: poses
                    .iter()
                    .map(|p| {
                        p.iter()
                            .map(|l| landmark_px(*l, image, min_visibility))
                            .collect()
                    })
                    .collect(),
            })
            .collect();
        let track = tracking::track(&seen, &MEDIAPIPE_33_SEGMENTS, Person::Track)
            .map_err(|e| no_such_person(file, e))?;
        notes.extend(track.notes(&seen));
        track.chosen
    } else {
        let first: Vec<Option<usize>> = frames
            .iter()
            .map(|(_, p)| (!p.is_empty()).then_some(0))
            .collect();
        let empty: Vec<usize> = (0..first.len()).filter(|&k| first[k].is_none()).collect();
        if !empty.is_empty() {
            notes.push(format!(
                "{} frame(s) hold no pose ({}): gaps",
                empty.len(),
                tracking::ranges(&empty)
            ));
        }
        first
    };
    let (time_s, poses) = frames
        .into_iter()
        .zip(chosen)
        .map(|((t, p), c)| (t, c.map_or([[f64::NAN, f64::NAN, 0.0]; 33], |i| p[i])))
        .unzip();
    Ok(mediapipe_set(time_s, poses, image, min_visibility, notes))
}

/// MediaPipe landmarks saved as CSV, wide (`<landmark>_x, <landmark>_y, [<landmark>_z,]
/// <landmark>_visibility` per landmark, by name or number) or long (`frame, landmark, x, y,
/// [z,] visibility`), with an optional `time`/`timestamp` (s) or `timestamp_ms` column. Read
/// by the crate's one CSV reader (`csv_table`).
pub fn parse_mediapipe_csv(
    file: &Path,
    text: &str,
    fps: Option<f64>,
    image: (f64, f64),
    min_visibility: f64,
) -> Result<MarkerSet, crate::error::InputError> {
    use crate::csv_table::{read_table, Row};
    use crate::error::{Hint, InputError};
    use crate::read::Location;
    let table = read_table(file, text)?;
    let err = |line: usize, m: String| InputError::new(file, m).at_line(line);
    let col = |n: &str| table.header.iter().position(|h| h.eq_ignore_ascii_case(n));
    let time_col = col("time").or(col("time_s")).or(col("timestamp"));
    let ms_col = col("timestamp_ms");
    let num = |row: &Row, c: usize| table.number(file, row, c, None);
    let time_of = |row: &Row, index: usize| -> Result<f64, InputError> {
        match (time_col, ms_col, fps) {
            (Some(c), _, _) => table.number(file, row, c, None),
            (None, Some(c), _) => table.number(file, row, c, None).map(|ms| ms / 1000.0),
            (None, None, Some(r)) => Ok(index as f64 / r),
            (None, None, None) => Err(err(
                row.line,
                "no time column, and no frame rate was given".into(),
            )
            .with_hint(Hint::FrameRate)),
        }
    };
    let mut frames: Vec<[[f64; 3]; 33]> = Vec::new();
    let mut time_s = Vec::new();
    let mut locations = Vec::new();
    if let (Some(lc), Some(xc), Some(yc)) = (col("landmark"), col("x"), col("y")) {
        // One row per landmark: the frame column tells the frames apart.
        let fc = col("frame").ok_or_else(|| {
            err(
                table.header_line,
                "a table of one landmark per row needs a 'frame' column".into(),
            )
        })?;
        let vc = col("visibility");
        let mut last_frame: Option<String> = None;
        for row in &table.rows {
            let cell = |c: usize| table.cell(row, c);
            if last_frame.as_deref() != Some(cell(fc)) {
                frames.push([[f64::NAN, f64::NAN, 0.0]; 33]);
                time_s.push(time_of(row, frames.len() - 1)?);
                locations.push(Location::Line(row.line));
                last_frame = Some(cell(fc).to_string());
            }
            let k = landmark_index(cell(lc)).ok_or_else(|| {
                err(row.line, format!("unknown landmark '{}'", cell(lc)))
                    .at_column(lc + 1, &table.header[lc])
            })?;
            let f = frames.last_mut().expect("pushed above");
            f[k] = [
                num(row, xc)?,
                num(row, yc)?,
                vc.map_or(Ok(1.0), |c| num(row, c))?,
            ];
        }
    } else {
        let mut cols: Vec<(usize, usize, usize, Option<usize>)> = Vec::new();
        for k in 0..33 {
            let find = |suffix: &str| {
                table.header.iter().position(|h| {
                    h.to_ascii_lowercase()
                        .rsplit_once('_')
                        .is_some_and(|(n, s)| s == suffix && landmark_index(n) == Some(k))
                })
            };
            if let (Some(x), Some(y)) = (find("x"), find("y")) {
                cols.push((k, x, y, find("visibility")));
            }
        }
        if cols.is_empty() {
            return Err(err(table.header_line, "no landmark columns: expected e.g. right_wrist_x, right_wrist_y, right_wrist_visibility, or a long table with frame, landmark, x, y, visibility".into()));
        }
        for row in &table.rows {
            let mut f = [[f64::NAN, f64::NAN, 0.0]; 33];
            for &(k, x, y, v) in &cols {
                f[k] = [
                    num(row, x)?,
                    num(row, y)?,
                    v.map_or(Ok(1.0), |c| num(row, c))?,
                ];
            }
            time_s.push(time_of(row, frames.len())?);
            locations.push(Location::Line(row.line));
            frames.push(f);
        }
    }
    if frames.is_empty() {
        return Err(err(table.header_line, "no data rows".into()));
    }
    let mut set = mediapipe_set(
        time_s,
        frames,
        image,
        min_visibility,
        vec![format!(
            "MediaPipe Pose landmarks (CSV), image {}x{} px, visibility threshold {min_visibility}",
            image.0, image.1
        )],
    );
    set.locations = locations;
    Ok(set)
}

/// Whether a CSV header is handstand's own keypoints table (`handstand keypoints`): landmark
/// columns in pixels, `<landmark>_x_px`.
pub fn is_pixel_keypoints_header(text_head: &str) -> bool {
    text_head
        .lines()
        .find(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .is_some_and(|h| h.to_ascii_lowercase().contains("_x_px"))
}

/// The columns `handstand keypoints` writes for each of the 33 landmarks, in order:
/// `<name>_x_px`, `<name>_y_px`, `<name>_confidence`.
pub fn pixel_keypoint_columns() -> Vec<String> {
    MEDIAPIPE_33
        .iter()
        .flat_map(|n| {
            [
                format!("{n}_x_px"),
                format!("{n}_y_px"),
                format!("{n}_confidence"),
            ]
        })
        .collect()
}

/// handstand's own keypoints table (`handstand keypoints`, docs/VIDEO.md): `frame`, `time_s`,
/// then `<landmark>_x_px`, `<landmark>_y_px`, `<landmark>_confidence` for MediaPipe's 33
/// landmarks, in pixels of the original frame (origin top left, y down); empty cells where
/// no person was found. Without a `time_s` column the rows are frames at `fps`. The side of
/// the chain is chosen from the confidences (`choose_side`) unless the reader is told one.
pub fn parse_pixel_keypoints_csv(
    file: &Path,
    text: &str,
    fps: Option<f64>,
    min_confidence: f64,
) -> Result<MarkerSet, InputError> {
    use crate::csv_table::read_table;
    use crate::error::Hint;
    use crate::read::Location;
    let table = read_table(file, text)?;
    let err = |line: usize, m: String| InputError::new(file, m).at_line(line);
    let col = |n: &str| table.header.iter().position(|h| h.eq_ignore_ascii_case(n));
    let cols: Vec<(usize, usize, usize, Option<usize>)> = MEDIAPIPE_33
        .iter()
        .enumerate()
        .filter_map(|(k, n)| {
            let (x, y) = (col(&format!("{n}_x_px"))?, col(&format!("{n}_y_px"))?);
            Some((k, x, y, col(&format!("{n}_confidence"))))
        })
        .collect();
    if cols.is_empty() {
        return Err(err(
            table.header_line,
            "no landmark columns: expected e.g. right_wrist_x_px, right_wrist_y_px, right_wrist_confidence".into(),
        ));
    }
    let time_col = col("time_s");
    let mut frames = Vec::with_capacity(table.rows.len());
    let mut time_s = Vec::with_capacity(table.rows.len());
    let mut locations = Vec::with_capacity(table.rows.len());
    for row in &table.rows {
        let num = |c: usize| table.number(file, row, c, None);
        let mut f = [[f64::NAN, f64::NAN, 0.0]; 33];
        for &(k, x, y, c) in &cols {
            let confidence = c.map_or(Ok(1.0), num)?;
            f[k] = [
                num(x)?,
                num(y)?,
                if confidence.is_nan() { 0.0 } else { confidence },
            ];
        }
        time_s.push(match (time_col, fps) {
            (Some(c), _) => num(c)?,
            (None, Some(r)) => frames.len() as f64 / r,
            (None, None) => {
                return Err(err(
                    row.line,
                    "no time_s column, and no frame rate was given".into(),
                )
                .with_hint(Hint::FrameRate))
            }
        });
        locations.push(Location::Line(row.line));
        frames.push(f);
    }
    if frames.is_empty() {
        return Err(err(table.header_line, "no data rows".into()));
    }
    let mut set = pixel_keypoints_set(
        time_s,
        frames,
        min_confidence,
        format!("handstand keypoints (CSV, pixels), confidence threshold {min_confidence}"),
    );
    set.locations = locations;
    Ok(set)
}

/// The marker set of MediaPipe landmarks in pixels, (x, y, confidence) per landmark per
/// frame (NaN where nobody was found), with the side facing the camera (`choose_side`); each
/// sample located at its frame (a table's reader puts its lines there instead).
pub fn pixel_keypoints_set(
    time_s: Vec<f64>,
    frames: Vec<[[f64; 3]; 33]>,
    min_confidence: f64,
    note: String,
) -> MarkerSet {
    let preferred_side = choose_side(&frames, min_confidence);
    let locations = (0..frames.len())
        .map(crate::read::Location::Frame)
        .collect();
    let mut set = mediapipe_set(time_s, frames, (1.0, 1.0), min_confidence, vec![note]);
    set.preferred_side = preferred_side.map(|c| (c.side, c.describe()));
    set.locations = locations;
    set
}

/// The MediaPipe indices of the chain's landmarks (wrist, shoulder, hip, ankle), right then
/// left.
const MEDIAPIPE_CHAIN: [[usize; 4]; 2] = [[16, 12, 24, 28], [15, 11, 23, 27]];

/// Two sides whose median confidences differ by at most this much are both seen: the chain
/// takes their mean (a camera not quite square to the sagittal plane sees both).
pub const BOTH_SIDES_WITHIN: f64 = 0.1;

/// The side that feeds the sagittal chain of a side view, and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideChoice {
    pub side: super::markers::Side,
    /// Median over the frames with a person of the mean confidence of the chain's four
    /// landmarks: right, left.
    pub confidence: [f64; 2],
}

impl SideChoice {
    /// The sentence the summary gives.
    pub fn describe(&self) -> String {
        use super::markers::Side;
        let [r, l] = self.confidence;
        match self.side {
            Side::Mean => format!("side: the mean of both (both seen alike: median confidence right {r:.2}, left {l:.2})"),
            Side::Right => format!("side: right, which faces the camera (median confidence right {r:.2}, left {l:.2})"),
            Side::Left => format!("side: left, which faces the camera (median confidence left {l:.2}, right {r:.2})"),
        }
    }
}

/// Which side faces the camera: per frame with a person (a chain landmark at or above
/// `min_confidence`), the mean confidence of each side's wrist, shoulder, hip and ankle; the
/// side with the higher median over the frames, or the mean of both when the medians are
/// within `BOTH_SIDES_WITHIN`. None when no frame has a person. `frames` hold (x, y,
/// confidence) per MediaPipe landmark.
pub fn choose_side(frames: &[[[f64; 3]; 33]], min_confidence: f64) -> Option<SideChoice> {
    use super::markers::Side;
    let mut per_side: [Vec<f64>; 2] = Default::default();
    for f in frames {
        let means = MEDIAPIPE_CHAIN.map(|side| side.iter().map(|&k| f[k][2]).sum::<f64>() / 4.0);
        let seen = MEDIAPIPE_CHAIN
            .iter()
            .flatten()
            .any(|&k| f[k][2] >= min_confidence && f[k][0].is_finite());
        if seen {
            for (v, m) in per_side.iter_mut().zip(means) {
                v.push(m);
            }
        }
    }
    let confidence = per_side.map(|mut v| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    });
    if confidence.iter().any(|c| c.is_nan()) {
        return None;
    }
    let [r, l] = confidence;
    let side = if (r - l).abs() <= BOTH_SIDES_WITHIN {
        Side::Mean
    } else if r > l {
        Side::Right
    } else {
        Side::Left
    };
    Some(SideChoice { side, confidence })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let d =
            std::env::temp_dir().join(format!("handstand-keypoints-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn person(x: f64, spacing: f64, n: usize) -> String {
        let kp: Vec<String> = (0..n)
            .map(|k| format!("{},{},0.9", x + k as f64, 100.0 + spacing * k as f64))
            .collect();
        format!(
            "{{\"person_id\":[-1],\"pose_keypoints_2d\":[{}]}}",
            kp.join(",")
        )
    }

    /// A keypoints.csv as `handstand keypoints` writes it: every landmark at (100 + k, 200 +
    /// 2k) px; the left chain seen at `left`, the right at `right`, other landmarks at 0.5.
    fn pixel_table(rows: &[(f64, f64, f64)]) -> String {
        let mut text = String::from("# handstand keypoints\nframe,time_s");
        for c in pixel_keypoint_columns() {
            text.push(',');
            text.push_str(&c);
        }
        for (i, &(t, left, right)) in rows.iter().enumerate() {
            text.push_str(&format!("\n{i},{t}"));
            for k in 0..33 {
                if left.is_nan() {
                    text.push_str(",,,");
                    continue;
                }
                let c = if MEDIAPIPE_CHAIN[1].contains(&k) {
                    left
                } else if MEDIAPIPE_CHAIN[0].contains(&k) {
                    right
                } else {
                    0.5
                };
                text.push_str(&format!(",{},{},{c}", 100 + k, 200 + 2 * k));
            }
        }
        text
    }

    #[test]
    fn a_videos_keypoints_are_located_at_their_frames() {
        // Errors name the frame of a video's sample (a gap too long, a broken value).
        let set = pixel_keypoints_set(
            vec![0.0, 0.05, 0.1],
            vec![[[f64::NAN, f64::NAN, 0.0]; 33]; 3],
            0.3,
            "video".into(),
        );
        use crate::read::Location::Frame;
        assert_eq!(set.locations, [Frame(0), Frame(1), Frame(2)]);
    }

    #[test]
    fn pixel_keypoints_read_in_pixels_with_the_side_facing_the_camera() {
        use super::super::markers::Side;
        let text = pixel_table(&[
            (0.0, 0.9, 0.4),
            (0.033, f64::NAN, f64::NAN),
            (0.07, 0.95, 0.45),
        ]);
        assert!(is_pixel_keypoints_header(&text));
        assert!(!is_pixel_keypoints_header(
            "time,right_wrist_x,right_wrist_y"
        ));
        let m = parse_pixel_keypoints_csv(Path::new("k.csv"), &text, None, 0.3).unwrap();
        assert_eq!(m.time_s, vec![0.0, 0.033, 0.07]);
        let wrist = MEDIAPIPE_33
            .iter()
            .position(|n| *n == "left_wrist")
            .unwrap();
        assert_eq!(m.points[wrist][2], [115.0, 230.0, 0.0]);
        assert!(m.points[wrist][1][0].is_nan(), "an empty row is no person");
        assert!(m.y_down && m.metres_per_unit.is_none());
        assert_eq!(m.locations[2], crate::read::Location::Line(5));
        let (side, why) = m.preferred_side.unwrap();
        assert_eq!(side, Side::Left);
        assert_eq!(
            why,
            "side: left, which faces the camera (median confidence left 0.95, right 0.45)"
        );
        // Below the threshold a landmark is missing.
        let m = parse_pixel_keypoints_csv(Path::new("k.csv"), &text, None, 0.92).unwrap();
        assert!(m.points[wrist][0][0].is_nan() && m.points[wrist][2][0] == 115.0);
        let e = parse_pixel_keypoints_csv(Path::new("k.csv"), "frame\n1", None, 0.3).unwrap_err();
        assert!(
            e.to_string().starts_with("k.csv:1: no landmark columns"),
            "{e}"
        );
    }

    #[test]
    fn both_sides_seen_alike_take_their_mean() {
        use super::super::markers::Side;
        let frame = |left: f64, right: f64| {
            let mut f = [[1.0, 1.0, 0.0]; 33];
            for k in MEDIAPIPE_CHAIN[1] {
                f[k][2] = left;
            }
            for k in MEDIAPIPE_CHAIN[0] {
                f[k][2] = right;
            }
            f
        };
        let c = choose_side(&[frame(0.8, 0.75), frame(0.9, 0.85)], 0.3).unwrap();
        assert_eq!(c.side, Side::Mean);
        assert_eq!(c.confidence, [0.85, 0.9]);
        let c = choose_side(&[frame(0.2, 0.9), frame(0.1, 0.0), frame(0.3, 0.95)], 0.3).unwrap();
        assert_eq!(
            (c.side, c.confidence),
            (Side::Right, [0.95, 0.3]),
            "the frame without a person does not count"
        );
        assert_eq!(choose_side(&[frame(0.1, 0.1)], 0.3), None, "nobody seen");
    }

    #[test]
    fn openpose_folder_with_two_people_is_tracked() {
        let d = scratch("op");
        for f in 0..4 {
            // A big person drifting right and a smaller one elsewhere, listed in changing order.
            let big = person(100.0 + f as f64, 10.0, 25);
            let small = person(900.0, 2.0, 25);
            let people = if f % 2 == 0 {
                format!("[{big},{small}]")
            } else {
                format!("[{small},{big}]")
            };
            std::fs::write(
                d.join(format!("clip_{f:012}_keypoints.json")),
                format!("{{\"version\":1.3,\"people\":{people}}}"),
            )
            .unwrap();
        }
        let m = read_openpose_dir(&d, 30.0, 0.3, Person::Track).unwrap();
        assert_eq!(m.names.len(), 25);
        let wrist = BODY_25.iter().position(|n| *n == "RWrist").unwrap();
        for f in 0..4 {
            assert_eq!(
                m.points[wrist][f][0],
                104.0 + f as f64,
                "frame {f} follows the tracked person"
            );
        }
        assert!(m.notes.iter().any(|n| n.contains("more than one person")));
        assert!((m.time_s[3] - 0.1).abs() < 1e-12 && m.y_down);
    }

    #[test]
    fn openpose_missing_and_low_confidence_points() {
        let d = scratch("op2");
        let mut kp: Vec<String> = (0..18).map(|k| format!("{k}.5,2,0.9")).collect();
        kp[4] = "0,0,0".into();
        kp[3] = "5,5,0.1".into();
        std::fs::write(
            d.join("a.json"),
            format!(
                "{{\"people\":[{{\"pose_keypoints_2d\":[{}]}}]}}",
                kp.join(",")
            ),
        )
        .unwrap();
        let m = read_openpose_dir(&d, 25.0, 0.3, Person::Index(0)).unwrap();
        assert!(
            m.points[4][0][0].is_nan() && m.points[3][0][0].is_nan() && m.points[2][0][0] == 2.5
        );
        std::fs::write(
            d.join("b.json"),
            "{\"people\": [ {\"pose_keypoints_2d\": [1,2]} ]}",
        )
        .unwrap();
        assert!(read_openpose_dir(&d, 25.0, 0.3, Person::Index(0))
            .unwrap_err()
            .message
            .contains("x, y, confidence"));
        std::fs::write(d.join("b.json"), "{\"people\": [").unwrap();
        assert_eq!(
            read_openpose_dir(&d, 25.0, 0.3, Person::Index(0))
                .unwrap_err()
                .line,
            Some(1)
        );
    }

    #[test]
    fn mediapipe_json_and_csv_agree() {
        let frame = |t: f64| {
            let l: Vec<String> = (0..33)
                .map(|k| {
                    format!(
                        "{{\"x\":{},\"y\":{},\"z\":0.0,\"visibility\":{}}}",
                        0.01 * k as f64,
                        0.5 + t,
                        if k == 16 { 0.2 } else { 0.99 }
                    )
                })
                .collect();
            format!(
                "{{\"timestamp_ms\":{},\"landmarks\":[{}]}}",
                t * 1000.0,
                l.join(",")
            )
        };
        let json = format!("[{},{}]", frame(0.0), frame(0.04));
        let j =
            parse_mediapipe_json(Path::new("m.json"), &json, None, (1920.0, 1080.0), 0.5).unwrap();
        assert!(j.points[16][0][0].is_nan(), "low visibility is missing");
        assert!(
            (j.points[15][1][0] - 0.15 * 1920.0).abs() < 1e-9
                && (j.points[15][1][1] - 0.54 * 1080.0).abs() < 1e-9
        );
        let mut wide = String::from("timestamp_ms");
        for n in MEDIAPIPE_33 {
            wide.push_str(&format!(",{n}_x,{n}_y,{n}_z,{n}_visibility"));
        }
        for t in [0.0, 0.04] {
            wide.push_str(&format!("\n{}", t * 1000.0));
            for k in 0..33 {
                wide.push_str(&format!(
                    ",{},{},0,{}",
                    0.01 * k as f64,
                    0.5 + t,
                    if k == 16 { 0.2 } else { 0.99 }
                ));
            }
        }
        let c =
            parse_mediapipe_csv(Path::new("m.csv"), &wide, None, (1920.0, 1080.0), 0.5).unwrap();
        assert_eq!(c.time_s, j.time_s);
        assert_eq!(c.points[15], j.points[15]);
        let mut long = String::from("frame,landmark,x,y,z,visibility");
        for (f, t) in [0.0, 0.04].iter().enumerate() {
            for k in 0..33 {
                long.push_str(&format!(
                    "\n{f},{},{},{},0,{}",
                    MEDIAPIPE_33[k],
                    0.01 * k as f64,
                    0.5 + t,
                    if k == 16 { 0.2 } else { 0.99 }
                ));
            }
        }
        let l = parse_mediapipe_csv(Path::new("l.csv"), &long, Some(25.0), (1920.0, 1080.0), 0.5)
            .unwrap();
        assert_eq!(l.points[15], j.points[15]);
        assert!(
            parse_mediapipe_csv(Path::new("x.csv"), "a,b\n1,2", Some(25.0), (1.0, 1.0), 0.5)
                .unwrap_err()
                .message
                .contains("no landmark columns")
        );
        let long_without_frames = parse_mediapipe_csv(
            Path::new("x.csv"),
            "landmark,x,y\n16,1,2",
            Some(25.0),
            (1.0, 1.0),
            0.5,
        );
        assert!(long_without_frames
            .unwrap_err()
            .message
            .contains("'frame' column"));
    }

    /// A BODY_25 person showing wrist, shoulder, hip and ankle (the left side 5 px to the
    /// right of the right), every other keypoint undetected (`0, 0, 0`).
    fn body(joints: [(f64, f64); 4]) -> String {
        let mut kp = vec![[0.0; 3]; 25];
        for (j, &(x, y)) in joints.iter().enumerate() {
            kp[[4, 2, 9, 11][j]] = [x, y, 0.9];
            kp[[7, 5, 12, 14][j]] = [x + 5.0, y, 0.9];
        }
        let kp: Vec<String> = kp.iter().flatten().map(|v| v.to_string()).collect();
        format!("{{\"pose_keypoints_2d\":[{}]}}", kp.join(","))
    }

    fn write_frame(d: &Path, name: &str, people: &[String]) {
        std::fs::write(
            d.join(name),
            format!("{{\"version\":1.3,\"people\":[{}]}}", people.join(",")),
        )
        .unwrap();
    }

    /// In handstand, wrist at (x, 800) px: arms and trunk 150 px, legs 200 px.
    fn gymnast(x: f64) -> [(f64, f64); 4] {
        [(x, 800.0), (x, 650.0), (x, 500.0), (x, 300.0)]
    }

    /// Standing beside her, larger (arms 171, trunk 170, legs 180 px) but less spread out.
    fn coach(x: f64) -> [(f64, f64); 4] {
        [(x + 20.0, 620.0), (x, 450.0), (x, 620.0), (x, 800.0)]
    }

    const RWRIST: usize = 4;

    #[test]
    fn the_coach_is_never_taken_for_the_missing_gymnast() {
        // The coach's keypoints are a median 280 px (0.62 chain lengths) from hers. After 3
        // missing frames at 30 frames/s he is out of reach (0.4 chain lengths); after 6 he
        // would be within it (0.7), but he continues his own track.
        for gap in [3, 6] {
            let d = scratch(&format!("coach{gap}"));
            let missing = 4..4 + gap;
            for f in 0..14 {
                let mut people = vec![body(coach(700.0))];
                if !missing.contains(&f) {
                    people.push(body(gymnast(500.0 + f as f64)));
                }
                write_frame(&d, &format!("clip_{f:012}_keypoints.json"), &people);
            }
            let m = read_openpose_dir(&d, 30.0, 0.3, Person::Track).unwrap();
            for (f, p) in m.points[RWRIST].iter().enumerate() {
                if missing.contains(&f) {
                    assert!(p[0].is_nan() && p[1].is_nan(), "gap {gap} frame {f}: {p:?}");
                } else {
                    assert_eq!(
                        [p[0], p[1]],
                        [500.0 + f as f64, 800.0],
                        "gap {gap} frame {f}"
                    );
                }
            }
            let notes = m.notes.join("\n");
            let last = 3 + gap;
            assert!(
                notes.contains(&format!("missing in {gap} of 14 frames (4-{last})"))
                    && notes.contains(&format!(
                        "in {gap} of them (4-{last}) other people were detected and rejected"
                    )),
                "{notes}"
            );
        }
    }

    #[test]
    fn a_fast_gymnast_is_kept() {
        // 60 px a frame at 30 frames/s: 1800 px/s, 4 chain lengths (450 px) per second (7
        // m/s for a 1.8 m chain, faster than a fall), across where a bystander stands.
        let d = scratch("fast");
        for f in 0..20 {
            let people = [body(coach(1000.0)), body(gymnast(300.0 + 60.0 * f as f64))];
            write_frame(&d, &format!("clip_{f:012}_keypoints.json"), &people);
        }
        let m = read_openpose_dir(&d, 30.0, 0.3, Person::Track).unwrap();
        for f in 0..20 {
            assert_eq!(m.points[RWRIST][f][0], 300.0 + 60.0 * f as f64, "frame {f}");
        }
        assert!(
            !m.notes.iter().any(|n| n.contains("missing")),
            "{:?}",
            m.notes
        );
    }

    #[test]
    fn person_index_chooses_in_the_first_frame_then_tracks() {
        // The coach is the more spread out here, so the largest is the coach (today's rule,
        // kept); --person 1 names the gymnast, who is then followed whatever the list order.
        let big_coach = |x: f64| [(x + 30.0, 560.0), (x, 300.0), (x, 560.0), (x, 900.0)];
        let d = scratch("index");
        for f in 0..4 {
            let (g, c) = (body(gymnast(500.0 + f as f64)), body(big_coach(900.0)));
            let people = if f % 2 == 0 { [c, g] } else { [g, c] };
            write_frame(&d, &format!("c_{f:012}_keypoints.json"), &people);
        }
        let largest = read_openpose_dir(&d, 30.0, 0.3, Person::Track).unwrap();
        assert_eq!(largest.points[RWRIST][3][0], 930.0);
        let m = read_openpose_dir(&d, 30.0, 0.3, Person::Index(1)).unwrap();
        let x: Vec<f64> = m.points[RWRIST].iter().map(|p| p[0]).collect();
        assert_eq!(x, [500.0, 501.0, 502.0, 503.0]);
        assert!(m
            .notes
            .iter()
            .any(|n| n.contains("followed person 1 of frame 0")));
        let e = read_openpose_dir(&d, 30.0, 0.3, Person::Index(2)).unwrap_err();
        assert!(e.file.ends_with("c_000000000000_keypoints.json"), "{e:?}");
        assert!(e.message.contains("person 2 was asked for") && e.message.contains("2 person(s)"));
    }

    #[test]
    fn frame_numbers_come_from_the_names() {
        let n = |s: &str| frame_number(Path::new(s)).unwrap();
        assert_eq!(n("clip_000000000012_keypoints.json"), Some(12));
        assert_eq!(n("take2_000000000012_keypoints.json"), Some(12));
        assert_eq!(n("take2_frame_keypoints.json"), Some(2));
        assert_eq!(n("frame0031.json"), Some(31));
        assert_eq!(n("élan_7_é.json"), Some(7));
        assert_eq!(n("a.json"), None);
        assert!(
            frame_number(Path::new("x_123456789012345678901_keypoints.json"))
                .unwrap_err()
                .message
                .contains("too large")
        );
    }

    #[test]
    fn missing_files_are_gaps_and_later_times_do_not_shift() {
        let d = scratch("missing");
        for f in (100..=110).filter(|f| *f != 103 && *f != 107) {
            let people = [body(gymnast(f as f64))];
            write_frame(&d, &format!("clip_{f:012}_keypoints.json"), &people);
        }
        let m = read_openpose_dir(&d, 25.0, 0.3, Person::Track).unwrap();
        assert_eq!(m.time_s.len(), 11);
        for k in 0..11 {
            assert_eq!(m.time_s[k], k as f64 / 25.0);
            let x = m.points[RWRIST][k][0];
            if k == 3 || k == 7 {
                assert!(x.is_nan(), "frame {k}");
            } else {
                assert_eq!(x, 100.0 + k as f64, "frame {k}");
            }
        }
        assert_eq!(m.time_s[10], 0.4);
        assert_eq!(
            m.notes[1],
            "frame numbers 100 to 110 from the file names: time = (number - 100) / fps; frame k here is number 100 + k"
        );
        assert!(m
            .notes
            .iter()
            .any(|n| n.contains("2 frame file(s) missing (frames 3, 7)")));
        // OpenPose --frame_step 5 names every 5th video frame.
        let d = scratch("step");
        for f in [10, 15, 20, 30] {
            write_frame(
                &d,
                &format!("v_{f:012}_keypoints.json"),
                &[body(gymnast(f as f64))],
            );
        }
        let m = read_openpose_dir(&d, 50.0, 0.3, Person::Track).unwrap();
        assert_eq!(m.time_s, [0.0, 0.1, 0.2, 0.3, 0.4]);
        assert!(m.points[RWRIST][3][0].is_nan() && m.points[RWRIST][4][0] == 30.0);
        assert!(m
            .notes
            .iter()
            .any(|n| n.contains("every 5th frame")
                && n.ends_with("; frame k here is number 10 + 5 k")));
    }

    #[test]
    fn frame_names_that_cannot_be_placed_are_refused() {
        let one = [body(gymnast(500.0))];
        let d = scratch("names");
        write_frame(&d, "a.json", &one);
        write_frame(&d, "b.json", &one);
        let m = read_openpose_dir(&d, 25.0, 0.3, Person::Track).unwrap();
        assert_eq!(m.time_s, [0.0, 0.04]);
        assert!(m.notes.iter().any(|n| n.contains("no frame numbers")));
        write_frame(&d, "clip_000000000001_keypoints.json", &one);
        let e = read_openpose_dir(&d, 25.0, 0.3, Person::Track).unwrap_err();
        assert!(e.file.ends_with("a.json"), "{e:?}");
        assert!(e
            .message
            .contains("clip_000000000001_keypoints.json has one"));
        let d = scratch("dup");
        write_frame(&d, "a_000000000001_keypoints.json", &one);
        write_frame(&d, "b_000000000001_keypoints.json", &one);
        let e = read_openpose_dir(&d, 25.0, 0.3, Person::Track).unwrap_err();
        assert!(e.file.ends_with("b_000000000001_keypoints.json"), "{e:?}");
        assert!(
            e.message.contains("frame number 1 again: ") && e.message.contains("a_000000000001")
        );
        let d = scratch("sparse");
        write_frame(&d, "c_000000000000_keypoints.json", &one);
        write_frame(&d, "c_000000000001_keypoints.json", &one);
        write_frame(&d, "c_999999999999_keypoints.json", &one);
        let e = read_openpose_dir(&d, 25.0, 0.3, Person::Track).unwrap_err();
        assert!(
            e.message.contains("1000000000000 frames, but only 3 files"),
            "{e:?}"
        );
    }

    #[test]
    fn segments_are_wrist_shoulder_hip_ankle() {
        let check = |names: &[&str], s: &Segments, right: [&str; 4], left: [&str; 4]| {
            for (side, j) in [(0, right), (3, left)] {
                for k in 0..3 {
                    assert_eq!(
                        (names[s[side + k].0], names[s[side + k].1]),
                        (j[k], j[k + 1])
                    );
                }
            }
        };
        let op = |s: &str| {
            [
                format!("{s}Wrist"),
                format!("{s}Shoulder"),
                format!("{s}Hip"),
                format!("{s}Ankle"),
            ]
        };
        let (r, l) = (op("R"), op("L"));
        let (r, l) = (
            r.each_ref().map(String::as_str),
            l.each_ref().map(String::as_str),
        );
        check(&BODY_25, &BODY_25_SEGMENTS, r, l);
        check(&COCO_18, &COCO_18_SEGMENTS, r, l);
        check(
            &MEDIAPIPE_33,
            &MEDIAPIPE_33_SEGMENTS,
            ["right_wrist", "right_shoulder", "right_hip", "right_ankle"],
            ["left_wrist", "left_shoulder", "left_hip", "left_ankle"],
        );
    }

    /// A MediaPipe pose (normalized to 1000 x 1000 px) with the four joints of `joints` on
    /// both sides and every other landmark at the wrist.
    fn mp_pose(joints: [(f64, f64); 4]) -> String {
        let mut l = vec![joints[0]; 33];
        for (j, &p) in joints.iter().enumerate() {
            l[[16, 12, 24, 28][j]] = p;
            l[[15, 11, 23, 27][j]] = p;
        }
        let l: Vec<String> = l
            .iter()
            .map(|(x, y)| {
                format!(
                    "{{\"x\":{},\"y\":{},\"z\":0,\"visibility\":0.9}}",
                    x / 1000.0,
                    y / 1000.0
                )
            })
            .collect();
        format!("[{}]", l.join(","))
    }

    #[test]
    fn mediapipe_tasks_json_with_several_poses_is_tracked() {
        let frame = |t: usize, poses: &[String]| {
            format!(
                "{{\"timestamp_ms\":{},\"pose_landmarks\":[{}]}}",
                t * 40,
                poses.join(",")
            )
        };
        let (g, c) = (
            |f: usize| mp_pose(gymnast(500.0 + f as f64)),
            mp_pose(coach(700.0)),
        );
        let json = format!(
            "[{},{},{},{},{}]",
            frame(0, &[g(0), c.clone()]),
            frame(1, &[c.clone(), g(1)]),
            frame(2, std::slice::from_ref(&c)),
            frame(3, &[]),
            frame(4, &[g(4), c.clone()]),
        );
        let m =
            parse_mediapipe_json(Path::new("t.json"), &json, None, (1000.0, 1000.0), 0.5).unwrap();
        assert_eq!(m.time_s, [0.0, 0.04, 0.08, 0.12, 0.16]);
        let x: Vec<f64> = m.points[16].iter().map(|p| p[0]).collect();
        assert_eq!([x[0], x[1], x[4]], [500.0, 501.0, 504.0]);
        assert!(x[2].is_nan() && x[3].is_nan(), "{x:?}");
        assert!(m
            .notes
            .iter()
            .any(|n| n.contains("missing in 2 of 5 frames (2-3)")));
        assert!(m.notes.iter().any(|n| n.contains("in 1 of them (2)")));
        let single = format!("[{},{}]", frame(0, &[g(0)]), frame(1, &[]));
        let m = parse_mediapipe_json(Path::new("s.json"), &single, None, (1000.0, 1000.0), 0.5)
            .unwrap();
        assert!(m.points[16][0][0] == 500.0 && m.points[16][1][0].is_nan());
        assert!(m
            .notes
            .iter()
            .any(|n| n.contains("1 frame(s) hold no pose (1)")));
        let bad = format!("[{}]", frame(0, &[g(0), "[{\"x\":1}]".into()]));
        let e = parse_mediapipe_json(Path::new("b.json"), &bad, None, (1.0, 1.0), 0.5).unwrap_err();
        assert_eq!(
            e.message,
            "frame 0 pose 1: 1 landmarks, MediaPipe Pose has 33"
        );
    }
}
