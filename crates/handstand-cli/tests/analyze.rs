//! `handstand analyze` on the shipped example and on broken inputs.

mod common;
use common::*;
use handstand_io::summary::Cutoff;

const REQUIRED_COLUMNS: &str = "time_s, wrist_x_m, wrist_y_m, shoulder_x_m, shoulder_y_m, hip_x_m, hip_y_m, ankle_x_m, ankle_y_m, theta1_deg, theta2_deg, theta3_deg, shoulder_angle_deg, hip_angle_deg, omega1_rad_s, omega2_rad_s, omega3_rad_s, alpha1_rad_s2, alpha2_rad_s2, alpha3_rad_s2, cm_x_m, cm_y_m, cm_angle_deg, F_wrist_x_N, F_wrist_y_N, T_wrist_Nm, F_shoulder_x_N, F_shoulder_y_N, T_shoulder_Nm, F_hip_x_N, F_hip_y_N, T_hip_Nm, T_shoulder_pct_planche, balance_theta1_deg";

#[test]
fn analyze_writes_every_promised_column_and_key() {
    let out = scratch("analyze_example");
    let stdout = analyze_example(1, &out, &[]);
    assert!(
        stdout.contains("SYNTHETIC") && stdout.contains("GHJF") && stdout.contains("% of planche"),
        "{stdout}"
    );
    let (header, rows) = csv(&out.join("timeseries.csv"));
    for c in REQUIRED_COLUMNS.split(", ") {
        assert!(header.iter().any(|h| h == c), "missing column {c}");
    }
    let input_frames = std::fs::read_to_string(example("subject1.csv"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .count()
        - 1;
    assert_eq!(rows.len(), input_frames);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    // Reading it typed checks that every key is there, with its type.
    let s = summary(&out.join("summary.json"));
    assert_eq!(s.table, "dempster");
    assert_eq!(s.cutoff_hz, Some(Cutoff::Hz(2.0)));
    assert!(s.synthetic && !s.mirrored);
    assert_eq!(s.body_mass_kg, 68.0);
    assert!((s.segments["arms"].mass_kg / s.body_mass_kg - 0.1).abs() < 1e-4);
    assert!(s.phases.ip.unwrap().frame < s.phases.ghjf.unwrap().frame);
    assert!(s.phases.ghjf.unwrap().frame < s.phases.fp.unwrap().frame);
    let ghjf = s.table1.ghjf.unwrap();
    assert!(ghjf.hip_angle_deg < s.table1.ip.unwrap().hip_angle_deg);
    // The example was built with 6 s and 37 % before GHJF: the analysis finds them to a frame
    // or two (1/32 s, 0.6 % of 6 s... the filter's smear of the onsets).
    assert!((s.table2.total_time_s.unwrap() - 6.0).abs() < 0.1);
    assert!((s.table2.pct_ip_to_ghjf.unwrap() - 37.0).abs() < 2.0);
    assert!(
        (s.table2.pct_ip_to_ghjf.unwrap() + s.table2.pct_ghjf_to_fp.unwrap() - 100.0).abs() < 0.02
    );
    // Balance in the example: CM within 5 cm of the wrist's vertical.
    assert!(s.max_cm_horizontal_m < 0.05);
    assert!(s.planche_torque_Nm < 0.0 && s.peak_shoulder_pct_planche > 0.0);
}

#[test]
fn quiet_prints_nothing() {
    let out = scratch("analyze_quiet");
    assert_eq!(analyze_example(3, &out, &["--quiet"]), "");
}

#[test]
fn cutoff_none_and_auto_are_reported() {
    let out = scratch("analyze_cutoffs");
    analyze_example(2, &out, &["-q", "--cutoff", "none"]);
    assert_eq!(summary(&out.join("summary.json")).cutoff_hz, None);
    analyze_example(2, &out, &["-q", "--cutoff", "auto"]);
    let Some(Cutoff::PerCoordinate(c)) = summary(&out.join("summary.json")).cutoff_hz else {
        panic!("no cutoff per coordinate");
    };
    assert_eq!(c.len(), 8);
    for k in ["wrist_x", "ankle_y"] {
        let hz = c[k];
        assert!(hz > 0.3 && hz < 13.0, "{k}: {hz}");
    }
}

/// Writes a trial derived from the example with `edit` applied to its data lines.
fn edited_trial(
    dir: &std::path::Path,
    edit: impl Fn(usize, &str) -> Option<String>,
) -> std::path::PathBuf {
    let text = std::fs::read_to_string(example("subject1.csv")).unwrap();
    let lines: Vec<String> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .enumerate()
        .filter_map(|(i, l)| edit(i, l))
        .collect();
    let path = dir.join("trial.csv");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    path
}

#[test]
fn mirrored_film_is_detected_and_gives_the_same_torques() {
    let dir = scratch("analyze_mirror");
    let flipped = edited_trial(&dir, |i, l| {
        if i == 0 {
            return Some(l.to_string());
        }
        let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
        Some(
            v.iter()
                .enumerate()
                .map(|(k, x)| {
                    if k % 2 == 1 {
                        format!("{}", -x)
                    } else {
                        format!("{x}")
                    }
                })
                .collect::<Vec<_>>()
                .join(","),
        )
    });
    ok(&[
        "analyze",
        s(&flipped),
        "-s",
        s(&example("subject1.toml")),
        "-o",
        s(&dir.join("m")),
        "-q",
    ]);
    analyze_example(1, &dir.join("d"), &["-q"]);
    let (m, d) = (
        summary(&dir.join("m/summary.json")),
        summary(&dir.join("d/summary.json")),
    );
    assert!(m.mirrored && !d.mirrored);
    assert_eq!(m.peak_shoulder_pct_planche, d.peak_shoulder_pct_planche);
    assert!(m.warnings.iter().any(|w| w.contains("mirrored")));
}

#[test]
fn frame_rate_and_units_options() {
    let dir = scratch("analyze_fps_units");
    // Drop the time column and give the coordinates in millimetres.
    let mm = edited_trial(&dir, |i, l| {
        let cells: Vec<&str> = l.split(',').skip(1).collect();
        Some(if i == 0 {
            cells.join(",")
        } else {
            cells
                .iter()
                .map(|c| format!("{}", c.parse::<f64>().unwrap() * 1000.0))
                .collect::<Vec<_>>()
                .join(",")
        })
    });
    ok(&[
        "analyze",
        s(&mm),
        "-s",
        s(&example("subject1.toml")),
        "-o",
        s(&dir.join("mm")),
        "-q",
        "--fps",
        "32",
        "--units",
        "mm",
    ]);
    analyze_example(1, &dir.join("m"), &["-q"]);
    let (a, b) = (
        summary(&dir.join("mm/summary.json")),
        summary(&dir.join("m/summary.json")),
    );
    assert_eq!(a.phases, b.phases);
    let (pa, pb) = (a.peak_shoulder_pct_planche, b.peak_shoulder_pct_planche);
    assert!((pa - pb).abs() < 0.05, "{pa} vs {pb}");
}

#[test]
fn short_gaps_are_filled_and_reported() {
    let dir = scratch("analyze_gaps");
    let gappy = edited_trial(&dir, |i, l| {
        let mut cells: Vec<String> = l.split(',').map(String::from).collect();
        if (40..43).contains(&i) {
            cells[3] = String::new();
        }
        if i == 60 {
            cells[5] = "NaN".into();
        }
        Some(cells.join(","))
    });
    ok(&[
        "analyze",
        s(&gappy),
        "-s",
        s(&example("subject1.toml")),
        "-o",
        s(&dir),
        "-q",
    ]);
    let got = summary(&dir.join("summary.json"));
    let gaps = got.filled_gaps;
    assert_eq!(gaps.len(), 2, "{gaps:?}");
    assert!(
        gaps[0].starts_with("shoulder_x: 3 frame(s)") && gaps[0].contains("line 41"),
        "{gaps:?}"
    );
    assert!(
        got.warnings.contains(&"2 gap(s) of missing samples, 4 frame(s) in all, were filled by interpolation (see filled_gaps, one entry per coordinate)".to_string()),
        "{:?}",
        got.warnings
    );
}

#[test]
fn frames_missing_every_coordinate_are_counted_once() {
    let dir = scratch("analyze_whole_rows");
    // Four rows keep their time and lose all eight coordinates: one gap of four frames.
    let gappy = edited_trial(&dir, |i, l| {
        if (80..84).contains(&i) {
            let time = l.split(',').next().unwrap();
            return Some(format!("{time},,,,,,,,"));
        }
        Some(l.to_string())
    });
    let out = dir.join("out");
    let stdout = ok(&[
        "analyze",
        s(&gappy),
        "-s",
        s(&example("subject1.toml")),
        "-o",
        s(&out),
    ]);
    let got = summary(&out.join("summary.json"));
    assert_eq!(got.filled_gaps.len(), 8, "{:?}", got.filled_gaps);
    assert!(
        stdout.contains("warning: 1 gap(s) of missing samples, 4 frame(s) in all"),
        "{stdout}"
    );
}

#[test]
fn swapped_markers_are_warned_about() {
    let dir = scratch("analyze_swap");
    // Swap the hip and ankle markers in one frame.
    let swapped = edited_trial(&dir, |i, l| {
        let mut c: Vec<String> = l.split(',').map(String::from).collect();
        if i == 100 {
            c.swap(5, 7);
            c.swap(6, 8);
        }
        Some(c.join(","))
    });
    let stdout = ok(&[
        "analyze",
        s(&swapped),
        "-s",
        s(&example("subject1.toml")),
        "-o",
        s(&dir),
    ]);
    assert!(stdout.contains("swapped markers"), "{stdout}");
    let w = summary(&dir.join("summary.json")).warnings.join("\n");
    // The hip-to-ankle distance is the same either way round; the trunk, shoulder to "hip",
    // jumps in frame 99 (line 101, the header being line 1).
    assert!(
        w.contains("trunk length (shoulder to hip)") && w.contains("frame 99"),
        "{w}"
    );
}
