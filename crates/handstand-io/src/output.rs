//! Writing an analysis: `timeseries.csv` (one row per frame, the columns of
//! `columns::COLUMNS`) and `trials.csv` (one row per trial, from each one's `Summary`).

use crate::columns::{band_columns, Cell, ExtraColumn, COLUMNS};
pub use crate::summary::{summary, Summary, SummaryContext};
use handstand::analysis::Analysis;
use handstand::uncertainty::{Uncertainty, SERIES};
use std::io::{self, Write};

/// Decimal places of `timeseries.csv`: 1 µm, 1 µrad, 1 mN, 1e-6 degree, far below any
/// measurement's resolution.
pub const DECIMALS: u32 = 6;

/// Appends `v` with `DECIMALS` decimal places, trailing zeros dropped (`0.5`, `-12`,
/// `3.141593`). Fixed-point formatting is several times faster than shortest round-trip
/// formatting, which matters for trials of millions of frames; magnitudes of 1e12 and more
/// (never physical here) fall back to the shortest round-trip form.
pub fn push_fixed(out: &mut Vec<u8>, v: f64, fallback: &mut ryu::Buffer) {
    const SCALE: u64 = 10u64.pow(DECIMALS);
    if !(v.abs() < 1e12) {
        out.extend_from_slice(fallback.format_finite(v).as_bytes());
        return;
    }
    // Rounded half up on the magnitude; |v| SCALE < 1e18 fits a u64.
    let scaled = (v.abs() * SCALE as f64 + 0.5) as u64;
    if scaled == 0 {
        out.push(b'0');
        return;
    }
    // Built right to left: fraction without trailing zeros, point, integer part, sign.
    let mut buf = [0u8; 32];
    let mut pos = buf.len();
    let (mut int, mut frac) = (scaled / SCALE, scaled % SCALE);
    if frac != 0 {
        let mut places = DECIMALS;
        while frac % 10 == 0 {
            frac /= 10;
            places -= 1;
        }
        for _ in 0..places {
            pos -= 1;
            buf[pos] = b'0' + (frac % 10) as u8;
            frac /= 10;
        }
        pos -= 1;
        buf[pos] = b'.';
    }
    loop {
        pos -= 1;
        buf[pos] = b'0' + (int % 10) as u8;
        int /= 10;
        if int == 0 {
            break;
        }
    }
    if v < 0.0 {
        pos -= 1;
        buf[pos] = b'-';
    }
    out.extend_from_slice(&buf[pos..]);
}

/// Writes `timeseries.csv` to `w`: the columns of `columns::COLUMNS`, numbers by
/// `push_fixed`, an empty cell for a value that is not finite (a frame with no balance
/// angle).
pub fn write_timeseries<W: Write>(w: &mut W, a: &Analysis) -> io::Result<()> {
    write_timeseries_with_bands(w, a, None, &[])
}

/// `write_timeseries`, and with `bands` the two columns of `columns::band_columns` for each
/// of the quantities `handstand::uncertainty::SERIES` names, after the usual columns (which
/// keep their order); then the `extra` columns a command adds (`columns::utilisation_columns`).
pub fn write_timeseries_with_bands<W: Write>(
    w: &mut W,
    a: &Analysis,
    bands: Option<&Uncertainty>,
    extra: &[ExtraColumn],
) -> io::Result<()> {
    let mut header: Vec<String> = COLUMNS.iter().map(|c| c.name.to_string()).collect();
    if bands.is_some() {
        header.extend(SERIES.iter().flat_map(|(name, _)| band_columns(name)));
    }
    header.extend(extra.iter().map(|c| c.name.clone()));
    w.write_all(header.join(",").as_bytes())?;
    w.write_all(b"\n")?;
    let mut buf = ryu::Buffer::new();
    let mut line = Vec::with_capacity(512);
    for k in 0..a.frames.len() {
        line.clear();
        let mut put = |line: &mut Vec<u8>, cell: Cell| {
            if !line.is_empty() {
                line.push(b',');
            }
            match cell {
                Cell::Number(v) if v.is_finite() => push_fixed(line, v, &mut buf),
                Cell::Number(_) => {}
                Cell::Text(t) => line.extend_from_slice(t.as_bytes()),
            }
        };
        for c in &COLUMNS {
            put(&mut line, (c.value)(a, k));
        }
        for b in bands.iter().flat_map(|u| &u.series) {
            put(&mut line, Cell::Number(b.p05[k]));
            put(&mut line, Cell::Number(b.p95[k]));
        }
        for c in extra {
            put(&mut line, Cell::Number(c.values[k]));
        }
        line.push(b'\n');
        w.write_all(&line)?;
    }
    Ok(())
}

/// Which phase frame `k` belongs to: `rest_before`, `ip_to_ghjf`, `ghjf_to_fp`,
/// `rest_after`; `movement` between IP and FP when GHJF was not found; empty when the
/// trial holds no press (no events).
pub fn phase_name(a: &Analysis, k: usize) -> &'static str {
    let p = &a.phases;
    if p.ip.is_some_and(|ip| k < ip) {
        "rest_before"
    } else if p.fp.is_some_and(|fp| k > fp) {
        "rest_after"
    } else if let Some(g) = p.ghjf {
        if k < g {
            "ip_to_ghjf"
        } else {
            "ghjf_to_fp"
        }
    } else if p.ip.is_some() || p.fp.is_some() {
        "movement"
    } else {
        ""
    }
}

/// A number of a `trials.csv` cell as summary.json writes it (shortest round trip, `68.0`);
/// empty when null or not finite.
fn number(v: Option<f64>) -> String {
    v.filter(|v| v.is_finite()).map_or(String::new(), |v| {
        ryu::Buffer::new().format_finite(v).to_string()
    })
}

/// The Table 1 value `row` of the posture at an event, if the event was found.
fn posture(
    e: &Option<crate::summary::Table1Row>,
    row: fn(&crate::summary::Table1Row) -> f64,
) -> Option<f64> {
    e.as_ref().map(row)
}

type TrialColumn = (&'static str, fn(&Summary) -> String);

/// Columns of `trials.csv` taken from each trial's summary.json: (header, value).
const TRIAL_COLUMNS: [TrialColumn; 24] = [
    ("frames", |s| s.frames.to_string()),
    ("sample_rate_hz", |s| number(Some(s.sample_rate_hz))),
    ("body_mass_kg", |s| number(Some(s.body_mass_kg))),
    ("total_time_s", |s| number(s.table2.total_time_s)),
    ("pct_ip_to_ghjf", |s| number(s.table2.pct_ip_to_ghjf)),
    ("pct_ghjf_to_fp", |s| number(s.table2.pct_ghjf_to_fp)),
    ("ip_wrist_angle_deg", |s| {
        number(posture(&s.table1.ip, |r| r.wrist_angle_deg))
    }),
    ("ip_shoulder_angle_deg", |s| {
        number(posture(&s.table1.ip, |r| r.shoulder_angle_deg))
    }),
    ("ip_hip_angle_deg", |s| {
        number(posture(&s.table1.ip, |r| r.hip_angle_deg))
    }),
    ("ip_cm_angle_deg", |s| {
        number(posture(&s.table1.ip, |r| r.cm_angle_deg))
    }),
    ("ghjf_wrist_angle_deg", |s| {
        number(posture(&s.table1.ghjf, |r| r.wrist_angle_deg))
    }),
    ("ghjf_shoulder_angle_deg", |s| {
        number(posture(&s.table1.ghjf, |r| r.shoulder_angle_deg))
    }),
    ("ghjf_hip_angle_deg", |s| {
        number(posture(&s.table1.ghjf, |r| r.hip_angle_deg))
    }),
    ("ghjf_cm_angle_deg", |s| {
        number(posture(&s.table1.ghjf, |r| r.cm_angle_deg))
    }),
    ("fp_wrist_angle_deg", |s| {
        number(posture(&s.table1.fp, |r| r.wrist_angle_deg))
    }),
    ("fp_shoulder_angle_deg", |s| {
        number(posture(&s.table1.fp, |r| r.shoulder_angle_deg))
    }),
    ("fp_hip_angle_deg", |s| {
        number(posture(&s.table1.fp, |r| r.hip_angle_deg))
    }),
    ("fp_cm_angle_deg", |s| {
        number(posture(&s.table1.fp, |r| r.cm_angle_deg))
    }),
    ("planche_torque_Nm", |s| number(Some(s.planche_torque_Nm))),
    ("peak_shoulder_pct_planche", |s| {
        number(Some(s.peak_shoulder_pct_planche))
    }),
    ("peak_shoulder_torque_Nm", |s| {
        number(Some(s.peak_shoulder_torque_Nm))
    }),
    ("peak_shoulder_at_shoulder_angle_deg", |s| {
        number(Some(s.peak_shoulder_at_shoulder_angle_deg))
    }),
    ("shoulder_impulse_Nms", |s| {
        number(Some(s.shoulder_impulse_Nms))
    }),
    ("max_cm_horizontal_m", |s| {
        number(Some(s.max_cm_horizontal_m))
    }),
];

fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One trial of `trials.csv`: the input, its folder, and its summary or its error.
pub struct TrialRow<'a> {
    pub trial: String,
    pub folder: String,
    pub outcome: Result<&'a Summary, String>,
}

/// `trials.csv`: one row per trial (input, folder, summary or error), the Table 1 and 2
/// values and the peaks of each.
pub fn trials_table(rows: &[TrialRow]) -> String {
    let mut out = String::from("trial,folder,synthetic,mirrored");
    for (h, _) in TRIAL_COLUMNS {
        out.push(',');
        out.push_str(h);
    }
    out.push_str(",warnings,error\n");
    for r in rows {
        out.push_str(&format!("{},{}", csv_cell(&r.trial), csv_cell(&r.folder)));
        match &r.outcome {
            Ok(s) => {
                out.push_str(&format!(",{},{}", s.synthetic, s.mirrored));
                for (_, value) in TRIAL_COLUMNS {
                    out.push(',');
                    out.push_str(&value(s));
                }
                out.push_str(&format!(",{},\n", s.warnings.len()));
            }
            Err(e) => {
                out.push_str(&",".repeat(2 + TRIAL_COLUMNS.len()));
                out.push_str(&format!(",,{}\n", csv_cell(e)));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use handstand::inverse_dynamics::SHOULDER;

    /// A simulated press of a 68 kg subject (Dempster's table), 6 s from IP to FP.
    fn press() -> Analysis {
        use handstand::segments::{dempster, Subject};
        use handstand::synthesis::{simulate, PressPlan};
        use std::f64::consts::PI;
        let plan = PressPlan::three_postures((0.2, 1.55), (2.4, 0.66), (PI, PI), 6.0, 0.37);
        simulate(&Subject::new(68.0, dempster()), [0.6, 0.53, 0.92], &plan).unwrap()
    }

    #[test]
    fn trials_table_has_one_row_per_trial() {
        let a = press();
        let mut s = summary(&a, &SummaryContext::default());
        s.warnings = vec!["a".into(), "b".into()];
        let t = trials_table(&[
            TrialRow {
                trial: "a.csv".into(),
                folder: "a".into(),
                outcome: Ok(&s),
            },
            TrialRow {
                trial: "b, c.csv".into(),
                folder: "b".into(),
                outcome: Err("bad".into()),
            },
        ]);
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 3);
        let header: Vec<&str> = lines[0].split(',').collect();
        let row: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(header.len(), row.len());
        let cell = |h: &str| row[header.iter().position(|x| *x == h).unwrap()];
        assert_eq!(&row[..4], ["a.csv", "a", "false", "false"]);
        assert_eq!(cell("frames"), a.frames.len().to_string());
        assert_eq!(cell("body_mass_kg"), "68.0");
        assert_eq!(cell("total_time_s"), "6.0");
        let ghjf_hip: f64 = cell("ghjf_hip_angle_deg").parse().unwrap();
        assert!((ghjf_hip - 0.66f64.to_degrees()).abs() < 0.01, "{ghjf_hip}");
        assert_eq!(cell("warnings"), "2");
        assert_eq!(cell("error"), "");
        assert!(lines[2].starts_with("\"b, c.csv\",b,,,") && lines[2].ends_with(",,bad"));
        assert_eq!(lines[2].split(',').count(), header.len() + 1);
    }

    #[test]
    fn timeseries_has_the_columns_of_the_table_and_their_values() {
        let a = press();
        let mut out = Vec::new();
        write_timeseries(&mut out, &a).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header, COLUMNS.map(|c| c.name));
        assert_eq!(lines.clone().count(), a.frames.len());
        let k = a.phases.ghjf.unwrap();
        let row: Vec<&str> = lines.nth(k).unwrap().split(',').collect();
        let at = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
        let hip: f64 = at("hip_angle_deg").parse().unwrap();
        assert!((hip - a.frames[k].hip_angle_rad.to_degrees()).abs() < 1e-6);
        assert_eq!(at("phase"), "ghjf_to_fp");
        let t: f64 = at("T_shoulder_Nm").parse().unwrap();
        assert!((t - a.frames[k].loads[SHOULDER].torque_nm).abs() < 1e-6);
    }

    #[test]
    fn fixed_point_numbers_read_back_to_a_millionth() {
        let mut buf = ryu::Buffer::new();
        for (v, s) in [
            (0.5, "0.5"),
            (-12.0, "-12"),
            (std::f64::consts::PI, "3.141593"),
            (-0.0000004, "0"),
            (-0.0000006, "-0.000001"),
            (1e13, "10000000000000.0"),
            (123456.0000005, "123456.000001"),
        ] {
            let mut out = Vec::new();
            push_fixed(&mut out, v, &mut buf);
            assert_eq!(String::from_utf8(out).unwrap(), s);
        }
        let mut seed = 7u64;
        for _ in 0..10_000 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            let v =
                ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi((seed % 9) as i32);
            let mut out = Vec::new();
            push_fixed(&mut out, v, &mut buf);
            let back: f64 = std::str::from_utf8(&out).unwrap().parse().unwrap();
            assert!(
                (back - v).abs() <= 0.5e-6 * (1.0 + 1e-9 * v.abs().max(1.0)),
                "{v} -> {back}"
            );
        }
    }
}
