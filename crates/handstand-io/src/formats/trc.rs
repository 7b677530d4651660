//! OpenSim TRC marker files, including the variants Sports2D and Pose2Sim write.
//!
//! ```text
//! PathFileType  4  (X/Y/Z)  name.trc
//! DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//! 100       100         500        4           mm     100           1                   500
//! Frame#  Time  RWrist        RShoulder ...
//!               X1  Y1  Z1    X2  Y2  Z2 ...
//! (blank line)
//! 1       0.00  ...
//! ```
//!
//! Tolerated, as real files have them: `OrigDataStartFrame=0`, no blank line before the data,
//! trailing tabs, blank or NaN cells (missing), a header whose NumFrames or NumMarkers
//! disagree with the data (reported). Sports2D writes `Units=m` in its pixel files
//! (`*_px.trc`): such files are read as pixels with the image's y axis down, and a file that
//! says metres but spans hundreds of them is refused rather than misread.

use super::markers::MarkerSet;
use crate::error::{Hint, InputError, Unit};
use crate::read::Location;
use std::path::Path;

fn error(file: &Path, line: usize, message: impl Into<String>) -> InputError {
    InputError::new(file, message).at_line(line)
}

fn cells(line: &str) -> Vec<&str> {
    let line = line.trim_end_matches(['\r', '\n']);
    if line.contains('\t') {
        line.split('\t').map(str::trim).collect()
    } else {
        line.split_whitespace().collect()
    }
}

/// What the header says about the units: metres per unit, or None for pixels.
fn units_scale(units: &str) -> Result<Option<f64>, String> {
    match units.trim().to_ascii_lowercase().as_str() {
        "m" => Ok(Some(1.0)),
        "cm" => Ok(Some(0.01)),
        "mm" => Ok(Some(0.001)),
        "px" | "pixel" | "pixels" => Ok(None),
        other => Err(format!("Units '{other}' is not m, cm, mm or px")),
    }
}

/// Parses the text of a TRC file. `file` (for the Sports2D pixel convention) and
/// `units_override` (metres per unit, or `Some(None)` for pixels) come from the caller.
pub fn parse(
    file: &Path,
    text: &str,
    units_override: Option<Option<f64>>,
) -> Result<MarkerSet, InputError> {
    let fail = |line: usize, message: &str| Err(error(file, line, message));
    let lines: Vec<&str> = text.lines().collect();
    let mut notes = Vec::new();
    if !lines.first().is_some_and(|l| l.starts_with("PathFileType")) {
        return fail(
            1,
            "not a TRC file: the first line should start with PathFileType",
        );
    }
    let keys = lines.get(1).map(|l| cells(l)).unwrap_or_default();
    let values = lines.get(2).map(|l| cells(l)).unwrap_or_default();
    let get = |k: &str| {
        keys.iter()
            .position(|c| c.eq_ignore_ascii_case(k))
            .and_then(|i| values.get(i))
            .copied()
    };
    let rate: Option<f64> = get("DataRate")
        .and_then(|v| v.parse().ok())
        .filter(|r: &f64| *r > 0.0);
    let header_units = get("Units").unwrap_or("");
    let frame_line = lines
        .iter()
        .position(|l| l.trim_start().to_ascii_lowercase().starts_with("frame#"))
        .ok_or_else(|| error(file, 4, "no 'Frame#' line naming the markers"))?;
    let names: Vec<String> = cells(lines[frame_line])
        .iter()
        .skip(2)
        .filter(|c| !c.is_empty())
        .map(|c| c.to_string())
        .collect();
    if names.is_empty() {
        return fail(frame_line + 1, "the Frame# line names no markers");
    }
    if let Some(n) = get("NumMarkers")
        .and_then(|v| v.parse::<usize>().ok())
        .filter(|n| *n != names.len())
    {
        notes.push(format!(
            "the header says NumMarkers {n} but the Frame# line names {}",
            names.len()
        ));
    }
    if get("OrigDataStartFrame") == Some("0") {
        notes.push(
            "OrigDataStartFrame is 0 (Sports2D/Pose2Sim); frames are numbered from the data".into(),
        );
    }
    let pixel_file = file
        .file_stem()
        .map(|s| s.to_string_lossy().to_ascii_lowercase().ends_with("_px"))
        .unwrap_or(false);
    let (metres_per_unit, y_down) = match units_override {
        Some(u) => (u, u.is_none()),
        None if pixel_file => {
            notes.push(format!("{} is a Sports2D pixel file: Units={header_units} ignored, coordinates read as pixels with y down", file.display()));
            (None, true)
        }
        None if header_units.is_empty() => {
            return Err(error(file, 3, "the header gives no Units").with_hint(Hint::Units(None)))
        }
        None => (
            units_scale(header_units)
                .map_err(|m| error(file, 3, m).with_hint(Hint::Units(None)))?,
            false,
        ),
    };
    let mut time_s = Vec::new();
    let mut locations = Vec::new();
    let mut points: Vec<Vec<[f64; 3]>> = vec![Vec::new(); names.len()];
    // The X1 Y1 Z1 line follows the names; data follow, with or without a blank line.
    for (i, raw) in lines.iter().enumerate().skip(frame_line + 2) {
        if raw.trim().is_empty() {
            continue;
        }
        let lineno = i + 1;
        let mut c = cells(raw);
        while c.last().is_some_and(|x| x.is_empty()) && c.len() > 2 + 3 * names.len() {
            c.pop();
        }
        if c.len() > 2 + 3 * names.len() {
            return fail(lineno, &format!("{} values where the header names {} markers (frame, time and 3 per marker = {})", c.len(), names.len(), 2 + 3 * names.len()));
        }
        let num = |k: usize| -> Result<f64, InputError> {
            match c.get(k).copied().unwrap_or("") {
                "" => Ok(f64::NAN),
                v if v.eq_ignore_ascii_case("nan") => Ok(f64::NAN),
                v => v
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        error(
                            file,
                            lineno,
                            format!("value {} ('{v}') is not a number", k + 1),
                        )
                    }),
            }
        };
        let t = match num(1)? {
            t if t.is_finite() => t,
            _ => match rate {
                Some(r) => time_s.len() as f64 / r,
                None => return fail(lineno, "no time in this row and no DataRate in the header"),
            },
        };
        if let Some(&prev) = time_s.last() {
            if t <= prev {
                return fail(
                    lineno,
                    &format!("time {t} s does not increase (previous row: {prev} s)"),
                );
            }
        }
        time_s.push(t);
        locations.push(Location::Line(lineno));
        for (m, p) in points.iter_mut().enumerate() {
            p.push([num(2 + 3 * m)?, num(3 + 3 * m)?, num(4 + 3 * m)?]);
        }
    }
    if time_s.is_empty() {
        return fail(lines.len(), "no data rows");
    }
    if let Some(n) = get("NumFrames")
        .and_then(|v| v.parse::<usize>().ok())
        .filter(|n| *n != time_s.len())
    {
        notes.push(format!(
            "the header says NumFrames {n} but the file has {} rows",
            time_s.len()
        ));
    }
    if metres_per_unit == Some(1.0) {
        let span = points
            .iter()
            .flatten()
            .flatten()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        if span.1 - span.0 > 50.0 {
            return Err(error(file, 3, format!("the file says Units=m but its coordinates span {:.0} m: it looks like a pixel file (Sports2D writes Units=m there)", span.1 - span.0)).with_hint(Hint::Units(Some(Unit::Pixels))));
        }
    }
    let three_d = points
        .iter()
        .flatten()
        .any(|p| p[2].is_finite() && p[2] != 0.0);
    Ok(MarkerSet {
        time_s,
        names: names.into_iter().map(|n| vec![n]).collect(),
        points,
        three_d,
        metres_per_unit,
        y_down,
        notes,
        locations,
        columns: Vec::new(),

        preferred_side: None,
    })
}

/// Writes a TRC file of named planar points (Z = 0), in metres.
pub fn write(name: &str, time_s: &[f64], markers: &[(&str, Vec<(f64, f64)>)]) -> String {
    let rate = if time_s.len() > 1 {
        (time_s.len() - 1) as f64 / (time_s[time_s.len() - 1] - time_s[0])
    } else {
        1.0
    };
    let mut out = format!("PathFileType\t4\t(X/Y/Z)\t{name}\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n");
    out.push_str(&format!(
        "{rate}\t{rate}\t{n}\t{m}\tm\t{rate}\t1\t{n}\n",
        n = time_s.len(),
        m = markers.len()
    ));
    out.push_str("Frame#\tTime");
    for (n, _) in markers {
        out.push_str(&format!("\t{n}\t\t"));
    }
    out.push_str("\n\t");
    for k in 1..=markers.len() {
        out.push_str(&format!("\tX{k}\tY{k}\tZ{k}"));
    }
    out.push_str("\n\n");
    for (f, t) in time_s.iter().enumerate() {
        out.push_str(&format!("{}\t{t}", f + 1));
        for (_, pts) in markers {
            out.push_str(&format!("\t{}\t{}\t0", pts[f].0, pts[f].1));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const PATH: &str = "t.trc";

    fn sample(units: &str, blank: bool, trailing: &str) -> String {
        let mut s = format!("PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n30\t30\t3\t2\t{units}\t30\t0\t3\nFrame#\tTime\tRWrist\t\t\tRShoulder\t\t{trailing}\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2{trailing}\n");
        if blank {
            s.push('\n');
        }
        s.push_str(&format!("1\t0.0\t1\t2\t3\t4\t5\t6{trailing}\n2\t0.0333\t1.1\t\t3\t4\tNaN\t6{trailing}\n3\t0.0667\t1.2\t2.2\t3.2\t4.2\t5.2\t6.2{trailing}\n"));
        s
    }

    #[test]
    fn reads_opensim_and_sports2d_variants() {
        for (blank, trailing) in [(true, ""), (false, "\t\t"), (false, "")] {
            let m = parse(Path::new(PATH), &sample("mm", blank, trailing), None).unwrap();
            assert_eq!(
                m.names,
                vec![vec!["RWrist".to_string()], vec!["RShoulder".to_string()]]
            );
            assert_eq!(m.time_s.len(), 3);
            assert_eq!(m.points[1][0], [4.0, 5.0, 6.0]);
            assert!(m.points[0][1][1].is_nan() && m.points[1][1][1].is_nan());
            assert_eq!(m.metres_per_unit, Some(0.001));
            assert!(m.three_d);
        }
        let px = parse(Path::new("clip_px.trc"), &sample("m", true, ""), None).unwrap();
        assert_eq!((px.metres_per_unit, px.y_down), (None, true));
    }

    #[test]
    fn broken_files_name_the_line() {
        assert_eq!(
            parse(Path::new(PATH), "hello", None).unwrap_err().line,
            Some(1)
        );
        let bad = sample("mm", true, "").replace("1.2\t2.2", "1.2\tx");
        let e = parse(Path::new(PATH), &bad, None).unwrap_err();
        assert_eq!(e.line, Some(9));
        let extra = sample("mm", true, "").replace("5.2\t6.2", "5.2\t6.2\t7\t8");
        assert!(parse(Path::new(PATH), &extra, None)
            .unwrap_err()
            .message
            .contains("header names 2 markers"));
        assert!(parse(Path::new(PATH), &sample("", true, ""), None)
            .unwrap_err()
            .message
            .contains("no Units"));
        let wrong = sample("furlongs", true, "");
        assert_eq!(
            parse(Path::new(PATH), &wrong, None).unwrap_err().line,
            Some(3)
        );
        let big = sample("m", true, "").replace("1\t2\t3\t4", "900\t2\t3\t4");
        assert!(parse(Path::new(PATH), &big, None)
            .unwrap_err()
            .message
            .contains("looks like a pixel file"));
    }

    #[test]
    fn written_files_read_back() {
        let t = [0.0, 0.01, 0.02];
        let text = write(
            "out.trc",
            &t,
            &[
                ("wrist", vec![(0.0, 0.0); 3]),
                ("shoulder", vec![(0.1, 0.6), (0.11, 0.6), (0.12, 0.59)]),
            ],
        );
        let m = parse(Path::new("out.trc"), &text, None).unwrap();
        assert_eq!(m.points[1][2], [0.12, 0.59, 0.0]);
        assert!(!m.three_d);
        assert_eq!(m.time_s, t.to_vec());
    }
}
