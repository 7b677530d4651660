//! Every malformed input gets a clear message naming the file and the line, column or key,
//! and a non-zero exit; never a panic.

mod common;
use common::*;
use std::path::Path;

const HEADER: &str = "time,wrist_x,wrist_y,shoulder_x,shoulder_y,hip_x,hip_y,ankle_x,ankle_y";

/// A valid 40-frame press fragment: the body turning about the wrist.
fn rows(n: usize) -> Vec<String> {
    (0..n)
        .map(|k| {
            let t = k as f64 / 32.0;
            let th1: f64 = 1.7 - 0.4 * (1.0 - (t * 1.2).cos());
            let (th2, th3) = (th1 + 2.6 - 0.5 * t, th1 + 4.3 - 0.9 * t);
            let p1 = (0.6 * th1.cos(), 0.6 * th1.sin());
            let p2 = (p1.0 + 0.52 * th2.cos(), p1.1 + 0.52 * th2.sin());
            let p3 = (p2.0 + 0.9 * th3.cos(), p2.1 + 0.9 * th3.sin());
            format!(
                "{t},0,0,{},{},{},{},{},{}",
                p1.0, p1.1, p2.0, p2.1, p3.0, p3.1
            )
        })
        .collect()
}

fn trial_text(rows: &[String]) -> String {
    format!("{HEADER}\n{}\n", rows.join("\n"))
}

const SUBJECT: &str = "mass_kg = 65\n";

/// Runs analyze on the given trial and subject texts; returns what it printed (the error,
/// nothing on stdout), asserting failure.
fn analyze_fails(name: &str, trial: &str, subject: &str, extra: &[&str]) -> String {
    let dir = scratch(&format!("bad_{name}"));
    let (t, s) = (dir.join("trial.csv"), dir.join("subject.toml"));
    std::fs::write(&t, trial).unwrap();
    std::fs::write(&s, subject).unwrap();
    let mut args = vec![
        "analyze",
        t.to_str().unwrap(),
        "--subject",
        s.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let err = common::fails(&args);
    assert!(err.starts_with("error: "), "{name}: {err}");
    err
}

fn file_in(err: &str, file: &str) -> bool {
    err.contains(&format!("{}", Path::new(file).display()))
}

#[test]
fn empty_trial() {
    let e = analyze_fails("empty", "", SUBJECT, &[]);
    assert!(file_in(&e, "trial.csv") && e.contains("empty"), "{e}");
}

#[test]
fn missing_column() {
    let e = analyze_fails("missing_col", "time,wrist_x,wrist_y\n0,0,0\n", SUBJECT, &[]);
    assert!(
        e.contains("trial.csv:1:") && e.contains("missing column(s) shoulder_x"),
        "{e}"
    );
}

#[test]
fn duplicated_column() {
    let e = analyze_fails("dup_col", &format!("{HEADER},hip_x\n"), SUBJECT, &[]);
    assert!(
        e.contains("trial.csv:1:10: column 'hip_x'") && e.contains("more than once"),
        "{e}"
    );
}

#[test]
fn non_numeric_cell() {
    let mut r = rows(40);
    r[7] = r[7].replacen(",0,", ",zero,", 1);
    let e = analyze_fails("non_numeric", &trial_text(&r), SUBJECT, &[]);
    assert!(
        e.contains("trial.csv:9:2: column 'wrist_x': 'zero' is not a number"),
        "{e}"
    );
}

#[test]
fn long_gap() {
    let mut r = rows(40);
    for row in r.iter_mut().take(20).skip(10) {
        let mut c: Vec<&str> = row.split(',').collect();
        c[4] = "";
        *row = c.join(",");
    }
    let e = analyze_fails("long_gap", &trial_text(&r), SUBJECT, &[]);
    assert!(
        e.contains(
            "trial.csv:12:5: column 'shoulder_y': 10 missing values in a row (lines 12 to 21)"
        ),
        "{e}"
    );
}

#[test]
fn time_not_increasing() {
    let mut r = rows(40);
    r[5] = r[5].replacen(&r[5].split(',').next().unwrap().to_string(), "0.1", 1);
    let e = analyze_fails("time", &trial_text(&r), SUBJECT, &[]);
    assert!(
        e.contains("trial.csv:7:1: column 'time'") && e.contains("does not increase"),
        "{e}"
    );
}

#[test]
fn too_few_frames_for_the_filter() {
    let e = analyze_fails("few", &trial_text(&rows(6)), SUBJECT, &[]);
    assert!(
        file_in(&e, "trial.csv") && e.contains("6 frames are too few: at least 10"),
        "{e}"
    );
}

#[test]
fn zero_length_segment() {
    let mut r = rows(40);
    // Ankle onto the hip in frame 12 (line 14).
    let c: Vec<String> = r[12].split(',').map(String::from).collect();
    r[12] = format!(
        "{},{},{},{},{},{},{},{},{}",
        c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[5], c[6]
    );
    let e = analyze_fails("zero_len", &trial_text(&r), SUBJECT, &[]);
    assert!(
        e.contains("trial.csv:14:") && e.contains("legs link has zero length"),
        "{e}"
    );
}

#[test]
fn non_positive_mass() {
    let e = analyze_fails("mass", &trial_text(&rows(40)), "mass_kg = 0\n", &[]);
    assert!(
        e.contains("subject.toml: key 'mass_kg': must be a positive number"),
        "{e}"
    );
}

#[test]
fn unknown_table() {
    let e = analyze_fails(
        "table",
        &trial_text(&rows(40)),
        "mass_kg = 60\ntable = \"plagenhoef\"\n",
        &[],
    );
    assert!(
        e.contains("subject.toml: key 'table': unknown segment table 'plagenhoef'"),
        "{e}"
    );
}

#[test]
fn subject_not_toml() {
    let e = analyze_fails("not_toml", &trial_text(&rows(40)), "mass_kg = = 60\n", &[]);
    assert!(e.contains("subject.toml:1:"), "{e}");
}

#[test]
fn unknown_subject_key() {
    let e = analyze_fails(
        "unknown_key",
        &trial_text(&rows(40)),
        "mass_kg = 60\n[arms]\nlength = 0.6\n",
        &[],
    );
    assert!(e.contains("subject.toml:3:") && e.contains("length"), "{e}");
}

#[test]
fn zero_length_override() {
    let e = analyze_fails(
        "zero_override",
        &trial_text(&rows(40)),
        "mass_kg = 60\n[trunk]\nlength_m = 0\n",
        &[],
    );
    assert!(e.contains("key 'trunk.length_m'"), "{e}");
}

#[test]
fn no_movement_gives_loads_and_no_phases() {
    // A body held still is no press: its loads are the statics, and no phase is invented.
    let still: Vec<String> = (0..40)
        .map(|k| format!("{},0,0,0,0.6,0,0.1,0.8,0.1", k as f64 / 32.0))
        .collect();
    let dir = scratch("bad_still");
    let (t, s) = (dir.join("trial.csv"), dir.join("subject.toml"));
    std::fs::write(&t, trial_text(&still)).unwrap();
    std::fs::write(&s, SUBJECT).unwrap();
    let out = dir.join("out");
    let printed = common::ok(&[
        "analyze",
        common::s(&t),
        "--subject",
        common::s(&s),
        "--out",
        common::s(&out),
    ]);
    assert!(
        printed.contains("phases   IP not found   GHJF not found   FP not found"),
        "{printed}"
    );
    let summary = common::summary(&out.join("summary.json"));
    assert_eq!(summary.phases, Default::default());
    assert_eq!(summary.table1, Default::default());
    assert_eq!(summary.table2.total_time_s, None);
    for why in [
        &summary.phases_not_found.ip,
        &summary.phases_not_found.ghjf,
        &summary.phases_not_found.fp,
    ] {
        assert!(
            why.as_deref().unwrap().starts_with("no movement"),
            "{why:?}"
        );
    }
    assert!(summary
        .warnings
        .iter()
        .any(|w| w.starts_with("IP, FP, GHJF not found: no movement")));
    // The shoulder holds the trunk and legs: its torque is their moment of gravity about it.
    let (h, rows) = common::csv(&out.join("timeseries.csv"));
    let col = h.iter().position(|c| c == "T_shoulder_Nm").unwrap();
    let t0: f64 = rows[20][col].parse().unwrap();
    assert!(t0.abs() > 10.0, "{t0}");
}

#[test]
fn bad_cutoff_values() {
    let e = analyze_fails(
        "cutoff_nyquist",
        &trial_text(&rows(40)),
        SUBJECT,
        &["--cutoff", "20"],
    );
    assert!(
        e.contains("cannot filter wrist_x") && e.contains("Nyquist"),
        "{e}"
    );
    let o = handstand(&[
        "analyze", "x.csv", "-s", "s.toml", "-o", "o", "--cutoff", "fast",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("'fast' is not a cutoff"));
}

#[test]
fn missing_files() {
    let o = handstand(&[
        "analyze",
        "/nonexistent/trial.csv",
        "-s",
        "/nonexistent/s.toml",
        "-o",
        "/tmp/x",
    ]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        err.contains("/nonexistent/s.toml: cannot read the file"),
        "{err}"
    );
}

#[test]
fn fps_and_time_column_together() {
    let e = analyze_fails(
        "fps_time",
        &trial_text(&rows(40)),
        SUBJECT,
        &["--fps", "32"],
    );
    assert!(
        e.contains("has a 'time' column and a frame rate was given too: drop one (drop --fps)"),
        "{e}"
    );
}
