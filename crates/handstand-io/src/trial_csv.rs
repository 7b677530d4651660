//! The project's own trial format: a CSV with a header row and one row per frame.
//!
//! Columns, in any order (extra columns ignored): `time` or `time_s` (s), or `time_ms` (ms)
//! (optional: else a frame rate is needed) and `wrist_x, wrist_y, shoulder_x, shoulder_y, hip_x, hip_y, ankle_x, ankle_y`
//! (metres unless told otherwise). Any other pair of columns `NAME_x, NAME_y` is a marker
//! too, which the caller may choose for a joint. Cells are read by the crate's one CSV
//! reader (`csv_table`: `,`, `;` or tab, `#` comments, decimal commas, missing-value words).
//! Gaps are filled, like every format's, by `read::read_trial`.

use crate::csv_table::read_table;
use crate::error::{Hint, InputError, ReadOption};
use crate::formats::markers::MarkerSet;
use crate::read::Location;
use handstand::analysis::Trial;
use handstand::chain_analysis::ChainTrial;
use handstand::variation::Variation;
use std::path::Path;

/// The joint names whose `_x` and `_y` columns a handstand CSV must have.
pub const JOINT_COLUMNS: [&str; 4] = ["wrist", "shoulder", "hip", "ankle"];

/// Reads a handstand CSV into named markers (2D, y up), in file units. `metres_per_unit` is
/// the unit of its coordinates (None: pixels, for a calibration); `fps` is needed when the file has no `time` column, and
/// refused when it has one.
pub fn parse_trial_csv(
    file: &Path,
    text: &str,
    metres_per_unit: Option<f64>,
    fps: Option<f64>,
) -> Result<MarkerSet, InputError> {
    let err = |m: String| InputError::new(file, m);
    let table = read_table(file, text)?;
    let hl = table.header_line;
    // The time column and its unit: `time` and `time_s` in seconds, `time_ms` in milliseconds.
    let mut time_col = None;
    for (name, seconds) in [("time", 1.0), ("time_s", 1.0), ("time_ms", 1e-3)] {
        if let Some(c) = table.column(file, name)? {
            time_col.get_or_insert((c, seconds));
        }
    }
    let time_scale = time_col.map_or(1.0, |t| t.1);
    let time_col = time_col.map(|t| t.0);
    // Markers: every NAME_x with a NAME_y, in header order.
    let mut markers: Vec<(String, usize, usize)> = Vec::new();
    for (i, h) in table.header.iter().enumerate() {
        let lower = h.to_ascii_lowercase();
        let Some(name) = lower.strip_suffix("_x") else {
            continue;
        };
        if let Some(j) = table.column(file, &format!("{name}_y"))? {
            table.column(file, h)?;
            markers.push((name.to_string(), i, j));
        }
    }
    let missing: Vec<String> = JOINT_COLUMNS
        .iter()
        .flat_map(|j| [format!("{j}_x"), format!("{j}_y")])
        .filter(|c| !table.header.iter().any(|h| h.eq_ignore_ascii_case(c)))
        .collect();
    if !missing.is_empty() && markers.len() < 4 {
        return Err(err(format!(
            "missing column(s) {} in the header (found: {})",
            missing.join(", "),
            table.header.join(", ")
        ))
        .at_line(hl));
    }
    match (time_col, fps) {
        (None, None) => {
            return Err(err("no 'time' column, and no frame rate was given".into())
                .at_line(hl)
                .with_hint(Hint::FrameRate))
        }
        (Some(_), Some(_)) => {
            return Err(err(
                "the file has a 'time' column and a frame rate was given too: drop one".into(),
            )
            .at_line(hl)
            .with_hint(Hint::Drop(ReadOption::FrameRate)))
        }
        _ => {}
    }
    let mut set = MarkerSet {
        names: markers.iter().map(|m| vec![m.0.clone()]).collect(),
        points: vec![Vec::with_capacity(table.rows.len()); markers.len()],
        three_d: false,
        metres_per_unit,
        y_down: false,
        columns: markers
            .iter()
            .map(|&(_, x, y)| {
                Some([
                    (x + 1, table.header[x].clone()),
                    (y + 1, table.header[y].clone()),
                ])
            })
            .collect(),
        ..Default::default()
    };
    let widest = markers
        .iter()
        .flat_map(|m| [m.1, m.2])
        .chain(time_col)
        .max()
        .unwrap_or(0);
    for row in &table.rows {
        // A short row may lack only ignored columns; a long one may carry only empty
        // trailing cells: anything else is a broken row or the wrong separator.
        let n = row.len;
        if n <= widest
            || (n > table.header.len()
                && (table.header.len()..n).any(|i| !table.cell(row, i).is_empty()))
        {
            return Err(err(format!(
                "{n} cells where the header has {} columns",
                table.header.len()
            ))
            .at_line(row.line));
        }
        let t = match time_col {
            Some(col) => {
                let t = table.number(file, row, col, None)? * time_scale;
                let at = |m: String| {
                    err(m)
                        .at_line(row.line)
                        .at_column(col + 1, &table.header[col])
                };
                if t.is_nan() {
                    return Err(at("time is missing".into()));
                }
                if let Some(&prev) = set.time_s.last() {
                    if t <= prev {
                        return Err(at(format!(
                            "time {t} s does not increase (previous row: {prev} s)"
                        )));
                    }
                }
                t
            }
            None => set.time_s.len() as f64 / fps.unwrap_or(1.0),
        };
        set.time_s.push(t);
        set.locations.push(Location::Line(row.line));
        for (p, (_, x, y)) in set.points.iter_mut().zip(&markers) {
            p.push([
                table.number(file, row, *x, None)?,
                table.number(file, row, *y, None)?,
                0.0,
            ]);
        }
    }
    if set.time_s.is_empty() {
        return Err(err("no data rows after the header".into()).at_line(hl));
    }
    Ok(set)
}

/// Writes a trial in this format (metres, with a `time` column), each comment line first
/// behind `# `.
pub fn trial_to_csv(trial: &Trial, comment_lines: &[&str]) -> String {
    chain_trial_to_csv(
        &ChainTrial::from_trial(trial),
        Variation::Pike,
        comment_lines,
    )
}

/// [`trial_to_csv`] for a press on a variation's chain: the columns `<joint>_x`, `<joint>_y`
/// of each of its joints (`elbow_x`, `elbow_y` of a bent-arm press too), pin first.
pub fn chain_trial_to_csv(
    trial: &ChainTrial,
    variation: Variation,
    comment_lines: &[&str],
) -> String {
    let mut out = String::new();
    for c in comment_lines {
        out.push_str(&format!("# {c}\n"));
    }
    out.push_str("time");
    for j in variation.joints() {
        out.push_str(&format!(",{j}_x,{j}_y"));
    }
    out.push('\n');
    for (t, p) in trial.time_s.iter().zip(&trial.postures) {
        out.push_str(&format!("{t:.5}"));
        for j in &p.joints {
            out.push_str(&format!(",{:.5},{:.5}", j.x, j.y));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<MarkerSet, InputError> {
        parse_trial_csv(Path::new("t.csv"), text, Some(1.0), None)
    }

    const HEADER: &str =
        "ankle_x,ankle_y,hip_x,hip_y,shoulder_x,shoulder_y,wrist_x,wrist_y,time,extra";

    #[test]
    fn reads_columns_in_any_order() {
        let t = parse(&format!(
            "{HEADER}\n1,2,3,4,5,6,7,8,0.0,x\n1,2,3,4,5,6,7,,0.1,y\n"
        ))
        .unwrap();
        assert_eq!(t.names, [["ankle"], ["hip"], ["shoulder"], ["wrist"]]);
        assert_eq!(t.points[3][0], [7.0, 8.0, 0.0]);
        assert_eq!(t.points[0][1], [1.0, 2.0, 0.0]);
        assert!(t.points[3][1][1].is_nan(), "an empty cell is missing");
        assert_eq!(t.time_s, vec![0.0, 0.1]);
        assert_eq!(t.locations, vec![Location::Line(2), Location::Line(3)]);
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
        let e = parse(&format!("{HEADER}\n1,2,3,4,5,6,7,1e400,0.0\n")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:2:8: column 'wrist_y': '1e400' is not a finite number"
        );
        let e = parse_trial_csv(
            Path::new("t.csv"),
            &format!("{HEADER}\n1,2,3,4,5,6,7,8,0.0\n"),
            Some(1.0),
            Some(30.0),
        )
        .unwrap_err();
        assert!(e.message.contains("drop one"), "{e}");
        let e = parse(
            "wrist_x,wrist_y,shoulder_x,shoulder_y,hip_x,hip_y,ankle_x,ankle_y\n1,2,3,4,5,6,7,8\n",
        )
        .unwrap_err();
        assert_eq!(e.hint, Some(Hint::FrameRate));
    }

    #[test]
    fn european_spreadsheets_are_read() {
        let t = parse("time;wrist_x;wrist_y;shoulder_x;shoulder_y;hip_x;hip_y;ankle_x;ankle_y\n0,000;0,1;0,2;0,3;0,4;0,5;0,6;0,7;0,8\n0,031;0,1;0,2;0,3;0,4;0,5;0,6;0,7;0,8\n").unwrap();
        assert_eq!(t.time_s, vec![0.0, 0.031]);
        assert_eq!(t.points[0][1], [0.1, 0.2, 0.0]);
        assert_eq!(t.points[3][0], [0.7, 0.8, 0.0]);
    }
}
