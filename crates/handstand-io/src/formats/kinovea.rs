//! Kinovea trajectory exports (CSV): every cell quoted, `;` or `,` separators, decimal
//! commas, headers `"Name/0/X"`, `"Name/0/Y"`, time in seconds, milliseconds or as a
//! timecode. Kinovea's calibrated coordinates have y up; the export does not name their
//! unit, so the caller gives it (`--units`) or a calibration.

use super::markers::MarkerSet;
use crate::csv_table::{parse_cell, read_table, Cell};
use crate::error::InputError;
use crate::read::Location;
use std::path::Path;

/// Seconds from `h:mm:ss.fff` or `mm:ss.fff` (decimal point or comma).
fn timecode(s: &str) -> Option<f64> {
    let parts: Vec<&str> = s.trim().split(':').collect();
    if parts.len() < 2 {
        return None;
    }
    parts.iter().try_fold(0.0, |acc, p| match parse_cell(p) {
        Cell::Number(v) if v.is_finite() => Some(acc * 60.0 + v),
        _ => None,
    })
}

/// Parses a Kinovea export. `metres_per_unit` is the unit of its coordinates, if known.
pub fn parse(
    file: &Path,
    text: &str,
    metres_per_unit: Option<f64>,
) -> Result<MarkerSet, InputError> {
    let table = read_table(file, text)?;
    let hl = table.header_line;
    let fail = |line: usize, message: String| InputError::new(file, message).at_line(line);
    let names = &table.header;
    let time_name = names
        .first()
        .cloned()
        .unwrap_or_default()
        .to_ascii_lowercase();
    if !time_name.starts_with("time") && time_name != "t" {
        return Err(fail(
            hl,
            format!(
                "the first column is '{}': expected the time column of a Kinovea export",
                names.first().cloned().unwrap_or_default()
            ),
        ));
    }
    let mut markers: Vec<(String, Option<usize>, Option<usize>)> = Vec::new();
    for (c, h) in names.iter().enumerate().skip(1) {
        let parts: Vec<&str> = h.split('/').collect();
        let (name, axis) = match parts.as_slice() {
            [name, .., axis] if parts.len() >= 2 => {
                (name.trim().to_string(), axis.trim().to_ascii_uppercase())
            }
            _ => {
                return Err(fail(
                    hl,
                    format!(
                        "column {} '{h}': expected a header like \"Name/0/X\"",
                        c + 1
                    ),
                ))
            }
        };
        let slot = match markers.iter().position(|m| m.0 == name) {
            Some(i) => i,
            None => {
                markers.push((name, None, None));
                markers.len() - 1
            }
        };
        match axis.chars().next() {
            Some('X') => markers[slot].1 = Some(c),
            Some('Y') => markers[slot].2 = Some(c),
            _ => {
                return Err(fail(
                    hl,
                    format!("column {} '{h}': the last part should be X or Y", c + 1),
                ))
            }
        }
    }
    let mut columns = Vec::new();
    for m in &markers {
        match (m.1, m.2) {
            (Some(x), Some(y)) => columns.push((x, y)),
            _ => {
                return Err(fail(
                    hl,
                    format!("trajectory '{}' lacks its X or Y column", m.0),
                ))
            }
        }
    }
    let ms_header = time_name.contains("ms");
    let mut raw_time = Vec::new();
    let mut locations = Vec::new();
    let mut points: Vec<Vec<[f64; 3]>> = vec![Vec::new(); markers.len()];
    for row in &table.rows {
        if row.len > names.len() {
            return Err(fail(
                row.line,
                format!(
                    "{} cells where the header has {} columns (wrong separator?)",
                    row.len,
                    names.len()
                ),
            ));
        }
        let cell = table.cell(row, 0);
        let t = timecode(cell)
            .or(match parse_cell(cell) {
                Cell::Number(v) if v.is_finite() => Some(v),
                _ => None,
            })
            .ok_or_else(|| {
                fail(
                    row.line,
                    format!("time '{cell}' is not a number or a timecode"),
                )
                .at_column(1, &names[0])
            })?;
        raw_time.push(t);
        locations.push(Location::Line(row.line));
        for (p, &(xc, yc)) in points.iter_mut().zip(&columns) {
            p.push([
                table.number(file, row, xc, None)?,
                table.number(file, row, yc, None)?,
                0.0,
            ]);
        }
    }
    if raw_time.is_empty() {
        return Err(fail(hl, "no data rows".into()));
    }
    let mut notes = vec![format!(
        "Kinovea export, separator '{}', {} trajectories",
        table.separator,
        markers.len()
    )];
    let steps: Vec<f64> = raw_time.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = steps.clone();
    sorted.sort_by(f64::total_cmp);
    let median_step = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
    let ms = ms_header || median_step >= 5.0;
    if ms && !ms_header {
        notes.push(format!("time steps of {median_step} read as milliseconds"));
    }
    let time_s: Vec<f64> = raw_time
        .iter()
        .map(|t| if ms { t / 1000.0 } else { *t })
        .collect();
    if let Some(k) = time_s.windows(2).position(|w| w[1] <= w[0]) {
        return Err(fail(
            table.rows[k + 1].line,
            format!(
                "time {} s does not increase (previous row: {} s)",
                time_s[k + 1],
                time_s[k]
            ),
        )
        .at_column(1, &names[0]));
    }
    if metres_per_unit.is_none() {
        notes.push("Kinovea does not name its unit".into());
    }
    Ok(MarkerSet {
        time_s,
        names: markers.iter().map(|m| vec![m.0.clone()]).collect(),
        points,
        three_d: false,
        metres_per_unit,
        y_down: false,
        notes,
        locations,
        columns: columns
            .iter()
            .map(|&(x, y)| Some([(x + 1, names[x].clone()), (y + 1, names[y].clone())]))
            .collect(),

        preferred_side: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn semicolons_decimal_commas_and_milliseconds() {
        let text = "\"Time (ms)\";\"RWrist/0/X\";\"RWrist/0/Y\";\"RHip/0/X\";\"RHip/0/Y\"\n\"0\";\"1,5\";\"2,25\";\"3\";\"4\"\n\"40\";\"1,6\";\"\";\"3\";\"4\"\n";
        let m = parse(Path::new("k.csv"), text, Some(0.01)).unwrap();
        assert_eq!(
            m.names,
            vec![vec!["RWrist".to_string()], vec!["RHip".to_string()]]
        );
        assert_eq!(m.time_s, vec![0.0, 0.04]);
        assert_eq!(m.points[0][0], [1.5, 2.25, 0.0]);
        assert!(m.points[0][1][1].is_nan());
    }

    #[test]
    fn commas_with_quoted_decimal_commas_and_timecodes() {
        let text = "\"Time\",\"A/0/X\",\"A/0/Y\"\n\"0:00:00,000\",\"1,5\",\"2\"\n\"0:00:00,040\",\"1,75\",\"2\"\n";
        let m = parse(Path::new("k.csv"), text, None).unwrap();
        assert_eq!(m.points[0][1][0], 1.75);
        assert!((m.time_s[1] - 0.04).abs() < 1e-12);
    }

    #[test]
    fn broken_exports() {
        assert_eq!(parse(Path::new("k.csv"), "", None).unwrap_err().line, None);
        assert!(parse(Path::new("k.csv"), "\"Frame\";\"A/0/X\"\n", None)
            .unwrap_err()
            .message
            .contains("time column"));
        assert!(parse(
            Path::new("k.csv"),
            "\"Time\";\"A/0/X\"\n\"0\";\"1\"\n",
            None
        )
        .unwrap_err()
        .message
        .contains("lacks its X or Y"));
        let e = parse(
            Path::new("k.csv"),
            "\"Time\";\"A/0/X\";\"A/0/Y\"\n\"0\";\"x\";\"1\"\n",
            None,
        )
        .unwrap_err();
        assert_eq!(e.line, Some(2));
        assert!(parse(
            Path::new("k.csv"),
            "\"Time\";\"A/0/X\";\"A/0/Y\"\n0;1;2;3;4\n",
            None
        )
        .unwrap_err()
        .message
        .contains("wrong separator"));
    }
}
