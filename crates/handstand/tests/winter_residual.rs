//! Winter's residual analysis on Winter's own raw walking data (shared/data/winter, read in
//! place, never copied): real digitizing noise, for which Winter (2009) filtered at about 6 Hz.

#[path = "../../../tests/support/shared_data.rs"]
mod shared_data;

use handstand::filter::residual_analysis;

/// Named columns of coordinates.
type Columns = Vec<(String, Vec<f64>)>;

/// The sampling rate and the named columns of Winter's Table A.1; None (said on the
/// terminal) without shared/ beside the clone.
fn winter_table() -> Option<(f64, Columns)> {
    let path = shared_data::shared_data("winter/WinterTableA1.txt")?;
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .unwrap()
        .split('\'')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect();
    lines.next();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    let duration = rows[rows.len() - 1][1] - rows[0][1];
    let fs = (rows.len() - 1) as f64 / duration;
    let mut columns = Vec::new();
    for (m, name) in names[2..].iter().enumerate() {
        for (axis, off) in [("x", 0), ("y", 1)] {
            columns.push((
                format!("{name} {axis}"),
                rows.iter().map(|r| r[2 + 2 * m + off] / 100.0).collect(),
            ));
        }
    }
    Some((fs, columns))
}

#[test]
fn residual_analysis_chooses_winters_cutoff_for_his_gait_data() {
    let Some((fs, columns)) = winter_table() else {
        return;
    };
    assert!((fs - 69.95).abs() < 0.05, "{fs}");
    let mut chosen: Vec<f64> = columns
        .iter()
        .map(|(name, x)| {
            let r = residual_analysis(x, fs).unwrap();
            // Every marker's cutoff lies in the range of human movement (2-12 Hz), never at the
            // ends of the search (0.7 and 28 Hz).
            assert!(
                r.cutoff_hz > 2.0 && r.cutoff_hz < 12.0,
                "{name}: {} Hz",
                r.cutoff_hz
            );
            // Digitizing noise of a few millimetres, as Winter reports for his film data.
            assert!(
                r.noise_rms > 0.0005 && r.noise_rms < 0.01,
                "{name}: noise {} m",
                r.noise_rms
            );
            r.cutoff_hz
        })
        .collect();
    chosen.sort_by(f64::total_cmp);
    let median = 0.5 * (chosen[7] + chosen[8]);
    assert!(
        (4.0..8.0).contains(&median),
        "median cutoff {median} Hz; Winter used about 6 Hz"
    );
}
