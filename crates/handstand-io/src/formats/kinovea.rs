//! Kinovea trajectory exports (CSV): every cell quoted, `;` or `,` separators, decimal
//! commas, headers `"Name/0/X"`, `"Name/0/Y"`, time in seconds, milliseconds or as a
//! timecode. Kinovea's calibrated coordinates have y up; the export does not name their
//! unit, so the caller gives it (`--units`) or a calibration.

use super::markers::MarkerSet;

#[derive(Clone, Debug, PartialEq)]
pub struct KinoveaError {
    pub line: usize,
    pub message: String,
}

/// Splits one CSV line, honouring double quotes (which may hold the separator).
fn split(line: &str, sep: char) -> Vec<String> {
    let mut out = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            c if c == sep && !quoted => out.push(std::mem::take(&mut cell).trim().to_string()),
            c => cell.push(c),
        }
    }
    out.push(cell.trim().to_string());
    out
}

/// A number with either decimal mark.
fn number(s: &str) -> Option<f64> {
    let s = s.trim();
    if s.is_empty() || s.eq_ignore_ascii_case("nan") {
        return Some(f64::NAN);
    }
    s.parse()
        .ok()
        .or_else(|| s.replace(',', ".").parse().ok())
        .filter(|v: &f64| v.is_finite())
}

/// Seconds from `h:mm:ss.fff` or `mm:ss.fff`.
fn timecode(s: &str) -> Option<f64> {
    let parts: Vec<&str> = s.trim().split(':').collect();
    if parts.len() < 2 {
        return None;
    }
    parts.iter().try_fold(0.0, |acc, p| {
        number(p).filter(|v| v.is_finite()).map(|v| acc * 60.0 + v)
    })
}

/// Parses a Kinovea export. `metres_per_unit` is the unit of its coordinates, if known.
pub fn parse(text: &str, metres_per_unit: Option<f64>) -> Result<MarkerSet, KinoveaError> {
    let fail = |line: usize, message: String| KinoveaError { line, message };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty());
    let (hl, header) = lines
        .next()
        .ok_or_else(|| fail(1, "the file is empty".into()))?;
    let unquoted: String = {
        let mut q = false;
        header
            .chars()
            .filter(|c| {
                if *c == '"' {
                    q = !q;
                }
                !q
            })
            .collect()
    };
    let sep = if unquoted.matches(';').count() >= unquoted.matches(',').count()
        && unquoted.contains(';')
    {
        ';'
    } else {
        ','
    };
    let names = split(header, sep);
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
    if let Some(m) = markers.iter().find(|m| m.1.is_none() || m.2.is_none()) {
        return Err(fail(
            hl,
            format!("trajectory '{}' lacks its X or Y column", m.0),
        ));
    }
    let ms_header = time_name.contains("ms");
    let mut raw_time = Vec::new();
    let mut points: Vec<Vec<[f64; 3]>> = vec![Vec::new(); markers.len()];
    for (line, row) in lines {
        let cells = split(row, sep);
        if cells.len() > names.len() {
            return Err(fail(
                line,
                format!(
                    "{} cells where the header has {} columns (wrong separator?)",
                    cells.len(),
                    names.len()
                ),
            ));
        }
        let t = timecode(&cells[0])
            .or_else(|| number(&cells[0]))
            .filter(|t| t.is_finite())
            .ok_or_else(|| {
                fail(
                    line,
                    format!("time '{}' is not a number or a timecode", cells[0]),
                )
            })?;
        raw_time.push(t);
        for (p, (_, xc, yc)) in points.iter_mut().zip(&markers) {
            let get = |c: Option<usize>| -> Result<f64, KinoveaError> {
                let c = c.expect("checked above");
                let s = cells.get(c).map(String::as_str).unwrap_or("");
                number(s).ok_or_else(|| {
                    fail(
                        line,
                        format!("column {} ('{}'): '{s}' is not a number", c + 1, names[c]),
                    )
                })
            };
            p.push([get(*xc)?, get(*yc)?, 0.0]);
        }
    }
    if raw_time.is_empty() {
        return Err(fail(hl, "no data rows".into()));
    }
    let mut notes = vec![format!(
        "Kinovea export, separator '{sep}', {} trajectories",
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
    Ok(MarkerSet {
        time_s,
        names: markers.into_iter().map(|m| vec![m.0]).collect(),
        points,
        three_d: false,
        metres_per_unit,
        y_down: false,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn semicolons_decimal_commas_and_milliseconds() {
        let text = "\"Time (ms)\";\"RWrist/0/X\";\"RWrist/0/Y\";\"RHip/0/X\";\"RHip/0/Y\"\n\"0\";\"1,5\";\"2,25\";\"3\";\"4\"\n\"40\";\"1,6\";\"\";\"3\";\"4\"\n";
        let m = parse(text, Some(0.01)).unwrap();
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
        let m = parse(text, None).unwrap();
        assert_eq!(m.points[0][1][0], 1.75);
        assert!((m.time_s[1] - 0.04).abs() < 1e-12);
    }

    #[test]
    fn broken_exports() {
        assert_eq!(parse("", None).unwrap_err().line, 1);
        assert!(parse("\"Frame\";\"A/0/X\"\n", None)
            .unwrap_err()
            .message
            .contains("time column"));
        assert!(parse("\"Time\";\"A/0/X\"\n\"0\";\"1\"\n", None)
            .unwrap_err()
            .message
            .contains("lacks its X or Y"));
        let e = parse("\"Time\";\"A/0/X\";\"A/0/Y\"\n\"0\";\"x\";\"1\"\n", None).unwrap_err();
        assert_eq!(e.line, 2);
        assert!(parse("\"Time\";\"A/0/X\";\"A/0/Y\"\n0;1;2;3;4\n", None)
            .unwrap_err()
            .message
            .contains("wrong separator"));
    }
}
