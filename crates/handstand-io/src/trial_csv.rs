//! The project's own trial format: a CSV with a header row and one row per frame.
//!
//! Columns, in any order (extra columns ignored): `time` (s, optional: else a frame rate is
//! needed) and `wrist_x, wrist_y, shoulder_x, shoulder_y, hip_x, hip_y, ankle_x, ankle_y`
//! (metres unless told otherwise). Empty cells and `NaN`/`NA` are missing samples; runs of at
//! most `max_gap` missing frames are filled by interpolation and reported, longer runs are an
//! error. Separators `,` (or `;` or tab, detected from the header); blank lines and lines
//! starting with `#` (comments) are skipped.

use crate::error::InputError;
use handstand::analysis::{Trial, COORDINATE_NAMES};
use handstand::gaps::{fill_gaps, GapError};
use handstand::posture::Posture;
use handstand::vec2::Vec2;
use std::path::Path;

/// Length unit of the coordinates in a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    Metres,
    Centimetres,
    Millimetres,
}

impl Units {
    pub fn to_metres(self) -> f64 {
        match self {
            Units::Metres => 1.0,
            Units::Centimetres => 0.01,
            Units::Millimetres => 0.001,
        }
    }
}

/// How to read a trial file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReadOptions {
    pub units: Units,
    /// Frame rate for files without a `time` column.
    pub fps: Option<f64>,
    /// Longest run of missing frames that is filled.
    pub max_gap_frames: usize,
}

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

/// A trial as read, with what was done to it on the way in.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedTrial {
    pub trial: Trial,
    /// Where each frame came from, for errors that the analysis finds later.
    pub locations: Vec<Location>,
    pub filled: Vec<FilledRun>,
    /// What the reader noticed or decided (units, plane, scale, markers used, invalid points).
    pub notes: Vec<String>,
}

fn is_missing(cell: &str) -> bool {
    cell.is_empty()
        || cell.eq_ignore_ascii_case("nan")
        || cell.eq_ignore_ascii_case("na")
        || cell.eq_ignore_ascii_case("null")
}

/// Parses a trial from the text of `file` (named in errors).
pub fn parse_trial(file: &Path, text: &str, opts: &ReadOptions) -> Result<LoadedTrial, InputError> {
    let err = |m: String| InputError::new(file, m);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let (header_line, header) = rows.next().ok_or_else(|| err("the file is empty: expected a header row naming time, wrist_x, wrist_y, shoulder_x, ...".into()))?;
    let sep = [',', ';', '\t']
        .into_iter()
        .max_by_key(|c| header.matches(*c).count())
        .unwrap_or(',');
    let names: Vec<String> = header
        .split(sep)
        .map(|h| h.trim().trim_matches('"').trim().to_ascii_lowercase())
        .collect();
    let find = |want: &str| -> Result<Option<usize>, InputError> {
        let mut hits = names.iter().enumerate().filter(|(_, n)| *n == want);
        match (hits.next(), hits.next()) {
            (Some((i, _)), None) => Ok(Some(i)),
            (Some(_), Some((j, _))) => Err(err(format!("column '{want}' appears more than once"))
                .at_line(header_line)
                .at_column(j + 1, want)),
            (None, _) => Ok(None),
        }
    };
    let time_col = find("time")?;
    let mut coord_cols = [0usize; 8];
    let mut missing = Vec::new();
    for (c, name) in COORDINATE_NAMES.iter().enumerate() {
        match find(name)? {
            Some(i) => coord_cols[c] = i,
            None => missing.push(*name),
        }
    }
    if !missing.is_empty() {
        return Err(err(format!(
            "missing column(s) {} in the header (found: {})",
            missing.join(", "),
            names.join(", ")
        ))
        .at_line(header_line));
    }
    match (time_col, opts.fps) {
        (None, None) => {
            return Err(
                err("no 'time' column: give the frame rate with --fps".into()).at_line(header_line),
            )
        }
        (Some(_), Some(_)) => {
            return Err(err(
                "the file has a 'time' column and --fps was given too: drop one".into(),
            )
            .at_line(header_line))
        }
        (None, Some(fps)) if !(fps.is_finite() && fps > 0.0) => {
            return Err(err(format!("--fps must be a positive number (got {fps})")))
        }
        _ => {}
    }

    let needed_col = coord_cols
        .iter()
        .copied()
        .chain(time_col)
        .max()
        .unwrap_or(0);
    let scale = opts.units.to_metres();
    let mut time_s = Vec::new();
    let mut coords: [Vec<f64>; 8] = Default::default();
    let mut lines = Vec::new();
    for (line, row) in rows {
        let cells: Vec<&str> = row
            .split(sep)
            .map(|c| c.trim().trim_matches('"').trim())
            .collect();
        // A short row may lack only ignored columns; a long one may carry only empty trailing
        // cells (a trailing separator): anything else means a broken row or the wrong separator.
        if cells.len() <= needed_col
            || (cells.len() > names.len() && cells[names.len()..].iter().any(|c| !c.is_empty()))
        {
            return Err(err(format!(
                "{} cells where the header has {} columns",
                cells.len(),
                names.len()
            ))
            .at_line(line));
        }
        let number = |col: usize| -> Result<f64, InputError> {
            let cell = cells[col];
            if is_missing(cell) {
                return Ok(f64::NAN);
            }
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    err(format!("'{cell}' is not a number"))
                        .at_line(line)
                        .at_column(col + 1, &names[col])
                })
        };
        let t = match time_col {
            Some(col) => {
                let t = number(col)?;
                if t.is_nan() {
                    return Err(err("time is missing".into())
                        .at_line(line)
                        .at_column(col + 1, "time"));
                }
                if let Some(&prev) = time_s.last() {
                    if t <= prev {
                        return Err(err(format!(
                            "time {t} s does not increase (previous row: {prev} s)"
                        ))
                        .at_line(line)
                        .at_column(col + 1, "time"));
                    }
                }
                t
            }
            None => time_s.len() as f64 / opts.fps.unwrap_or(1.0),
        };
        time_s.push(t);
        for c in 0..8 {
            coords[c].push(number(coord_cols[c])? * scale);
        }
        lines.push(line);
    }
    if time_s.is_empty() {
        return Err(err("no data rows after the header".into()).at_line(header_line));
    }

    let mut filled = Vec::new();
    for c in 0..8 {
        let col = coord_cols[c];
        let gaps = fill_gaps(&time_s, &mut coords[c], opts.max_gap_frames).map_err(|e| match e {
            GapError::TooLong { start, len, max } => err(format!("{len} missing values in a row (lines {} to {}); at most {max} are filled (--max-gap)", lines[start], lines[start + len - 1]))
                .at_line(lines[start])
                .at_column(col + 1, &names[col]),
            GapError::AllMissing => err("every value is missing".into()).at_column(col + 1, &names[col]),
        })?;
        filled.extend(gaps.into_iter().map(|g| FilledRun {
            coordinate: COORDINATE_NAMES[c],
            first_frame: g.start,
            frames: g.len,
            first_location: Location::Line(lines[g.start]),
        }));
    }
    let postures = (0..time_s.len())
        .map(|k| {
            let v = |j: usize| Vec2::new(coords[2 * j][k], coords[2 * j + 1][k]);
            Posture {
                wrist: v(0),
                shoulder: v(1),
                hip: v(2),
                ankle: v(3),
            }
        })
        .collect();
    Ok(LoadedTrial {
        trial: Trial { time_s, postures },
        locations: lines.into_iter().map(Location::Line).collect(),
        filled,
        notes: Vec::new(),
    })
}

/// Writes a trial in this format (metres, with a `time` column), each comment line first
/// behind `# `.
pub fn trial_to_csv(trial: &Trial, comment_lines: &[&str]) -> String {
    let mut out = String::new();
    for c in comment_lines {
        out.push_str(&format!("# {c}\n"));
    }
    out.push_str("time,wrist_x,wrist_y,shoulder_x,shoulder_y,hip_x,hip_y,ankle_x,ankle_y\n");
    for (t, p) in trial.time_s.iter().zip(&trial.postures) {
        out.push_str(&format!("{t:.5}"));
        for j in p.joints() {
            out.push_str(&format!(",{:.5},{:.5}", j.x, j.y));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const OPTS: ReadOptions = ReadOptions {
        units: Units::Metres,
        fps: None,
        max_gap_frames: 2,
    };

    fn parse(text: &str) -> Result<LoadedTrial, InputError> {
        parse_trial(Path::new("t.csv"), text, &OPTS)
    }

    const HEADER: &str =
        "ankle_x,ankle_y,hip_x,hip_y,shoulder_x,shoulder_y,wrist_x,wrist_y,time,extra";

    #[test]
    fn reads_columns_in_any_order() {
        let t = parse(&format!(
            "{HEADER}\n1,2,3,4,5,6,7,8,0.0,x\n1,2,3,4,5,6,7,8,0.1,y\n"
        ))
        .unwrap();
        assert_eq!(t.trial.postures[0].wrist, Vec2::new(7.0, 8.0));
        assert_eq!(t.trial.postures[1].ankle, Vec2::new(1.0, 2.0));
        assert_eq!(t.trial.time_s, vec![0.0, 0.1]);
        assert_eq!(t.locations, vec![Location::Line(2), Location::Line(3)]);
    }

    #[test]
    fn fills_short_gaps_and_reports_them() {
        let t = parse(&format!(
            "{HEADER}\n1,2,3,4,5,6,7,8,0.0\n,2,3,4,5,6,7,8,0.1\n3,2,3,4,5,6,7,8,0.2\n"
        ))
        .unwrap();
        assert!((t.trial.postures[1].ankle.x - 2.0).abs() < 1e-12);
        assert_eq!(
            t.filled,
            vec![FilledRun {
                coordinate: "ankle_x",
                first_frame: 1,
                frames: 1,
                first_location: Location::Line(3)
            }]
        );
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = parse(&format!(
            "{HEADER}\n1,2,3,4,5,6,7,8,0.0\n1,2,3,x4,5,6,7,8,0.1\n"
        ))
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:3:4: column 'hip_y': 'x4' is not a number"
        );
        let e = parse(&format!(
            "{HEADER}\n1,2,3,4,5,6,7,8,0.1\n1,2,3,4,5,6,7,8,0.1\n"
        ))
        .unwrap_err();
        assert_eq!((e.line, e.column.as_ref().map(|c| c.0)), (Some(3), Some(9)));
        let e = parse("time,wrist_x,wrist_y\n").unwrap_err();
        assert!(
            e.to_string().contains("missing column(s) shoulder_x"),
            "{e}"
        );
        assert!(parse("").unwrap_err().to_string().contains("empty"));
        let e = parse(
            "time,wrist_x,wrist_x,wrist_y,shoulder_x,shoulder_y,hip_x,hip_y,ankle_x,ankle_y\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("more than once"), "{e}");
    }
}
