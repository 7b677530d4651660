//! Issue 7, point 9: every file of the messy corpus `tests/data/messy/` (made by
//! `tools/make_messy_corpus.py`; its README lists each file and what issue 7 expects of it)
//! through the real `handstand` binary, asserting the clean answer or the exact error.
//! Tests are grouped by the point of issue 7 they check.
//!
//! The binary runs in the repository root with paths relative to it, so that an error quotes
//! a file as `tests/data/messy/NAME` and can be pinned whole. The clean answer is
//! `examples/subject1.csv` analysed the same way; tolerances are stated where they are used.

mod common;

use common::{csv, repo, scratch, summary, text};
use handstand_io::summary::{ByEvent, NotFound, PhaseEvent, Summary, Table2};
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

const SUBJECT1_CSV: &str = "examples/subject1.csv";
const SUBJECT1_TOML: &str = "examples/subject1.toml";

/// A corpus file's path relative to the repository root.
fn messy(name: &str) -> String {
    format!("tests/data/messy/{name}")
}

/// Runs `handstand ARGS` in the repository root.
fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_handstand"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("run handstand")
}

/// `handstand analyze TRIAL --subject SUBJECT --out OUT EXTRA...`.
fn analyze_run(out: &Path, trial: &str, subject: &str, extra: &[&str]) -> Output {
    let out = out.to_str().unwrap();
    let mut args = vec!["analyze", trial, "--subject", subject, "--out", out];
    args.extend_from_slice(extra);
    run(&args)
}

/// Analyses a trial expecting success: its summary.json and what it printed.
fn analyze(out: &Path, trial: &str, subject: &str, extra: &[&str]) -> (Summary, String) {
    let o = analyze_run(out, trial, subject, extra);
    let (stdout, stderr) = text(&o);
    assert!(
        o.status.success(),
        "analyze {trial} {extra:?} failed: {stderr}"
    );
    (summary(&out.join("summary.json")), stdout)
}

/// A corpus trial (a file, or an OpenPose folder) and the subject beside it, `NAME.toml`.
fn corpus(name: &str) -> (String, String) {
    let stem = name.strip_suffix(".csv").unwrap_or(name);
    (messy(name), messy(&format!("{stem}.toml")))
}

/// `handstand analyze` on a corpus trial with its subject.
fn analyze_messy_run(out: &Path, name: &str, extra: &[&str]) -> Output {
    let (trial, subject) = corpus(name);
    analyze_run(out, &trial, &subject, extra)
}

/// Analyses a corpus trial with its subject, expecting success: its summary.json and what it
/// printed.
fn analyze_messy(out: &Path, name: &str, extra: &[&str]) -> (Summary, String) {
    let (trial, subject) = corpus(name);
    analyze(out, &trial, &subject, extra)
}

/// A refusal: exit status 1, nothing on stdout and exactly one line `error: ...` on stderr,
/// never a panic. Returns that line without `error: `.
fn refused(o: Output) -> String {
    let (stdout, stderr) = text(&o);
    assert_eq!(o.status.code(), Some(1), "should fail: {stdout}{stderr}");
    assert_eq!(stdout, "", "a refused run prints nothing on stdout");
    assert_eq!(stderr.lines().count(), 1, "one error line: {stderr}");
    stderr
        .strip_prefix("error: ")
        .unwrap_or_else(|| panic!("not an error line: {stderr}"))
        .trim_end()
        .to_string()
}

/// examples/subject1.csv with examples/subject1.toml, analysed once: the clean answer.
fn subject1() -> &'static (Summary, PathBuf) {
    static REFERENCE: OnceLock<(Summary, PathBuf)> = OnceLock::new();
    REFERENCE.get_or_init(|| {
        let out = scratch("messy_subject1");
        let (summary, _) = analyze(&out, SUBJECT1_CSV, SUBJECT1_TOML, &[]);
        (summary, out)
    })
}

/// A phase event found at `frame`, `time_s`.
fn at(frame: usize, time_s: f64) -> Option<PhaseEvent> {
    Some(PhaseEvent { frame, time_s })
}

/// A reason an event was not found.
fn why(reason: &str) -> Option<String> {
    Some(reason.to_string())
}

/// Table 2 of a trial where an event it needs is missing.
const NO_TABLE2: Table2 = Table2 {
    pct_ghjf_to_fp: None,
    pct_ip_to_ghjf: None,
    total_time_s: None,
};

/// A numeric column of OUT/timeseries.csv, one value per frame.
fn column(out: &Path, name: &str) -> Vec<f64> {
    let (header, rows) = csv(&out.join("timeseries.csv"));
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    rows.iter()
        .map(|r| {
            r[i].parse()
                .unwrap_or_else(|e| panic!("{name} {:?}: {e}", r[i]))
        })
        .collect()
}

/// Issue 7 point 3: "kinematics and joint loads for every frame": `frames` rows, each with a
/// finite hip angle and a finite torque at every joint.
fn assert_loads_every_frame(out: &Path, frames: usize) {
    for joint in ["T_wrist_Nm", "T_shoulder_Nm", "T_hip_Nm", "hip_angle_deg"] {
        let values = column(out, joint);
        assert_eq!(values.len(), frames, "{joint}: a row per frame");
        assert!(values.iter().all(|v| v.is_finite()), "{joint}: {values:?}");
    }
}

/// Issue 7 point 2's tolerance for the clean answer: the shoulder peak within 1 % of planche
/// (percentage points of `peak_shoulder_pct_planche`), what it asks of the rounded clocks.
const PEAK_TOLERANCE_PCT: f64 = 1.0;

/// The clean answer: the shoulder peak within [`PEAK_TOLERANCE_PCT`] of the reference's and
/// each phase time within one frame (`frame_s`) of the reference's; summary.json rounds times
/// to 10 µs, hence the 1e-5 s slack.
fn assert_clean_answer(what: &str, got: &Summary, reference: &Summary, frame_s: f64) {
    assert_clean_answer_within(what, got, reference, [frame_s; 3]);
}

/// [`assert_clean_answer`] with its own tolerance for each of IP, GHJF and FP, s.
fn assert_clean_answer_within(
    what: &str,
    got: &Summary,
    reference: &Summary,
    tolerance_s: [f64; 3],
) {
    let peak = |s: &Summary| s.peak_shoulder_pct_planche;
    assert!(
        (peak(got) - peak(reference)).abs() <= PEAK_TOLERANCE_PCT,
        "{what}: shoulder peak {} % of planche, the clean answer {} %",
        peak(got),
        peak(reference)
    );
    type Event = fn(&ByEvent<Option<PhaseEvent>>) -> &Option<PhaseEvent>;
    let events: [(&str, Event); 3] = [("ip", |p| &p.ip), ("ghjf", |p| &p.ghjf), ("fp", |p| &p.fp)];
    for ((e, event), tolerance) in events.into_iter().zip(tolerance_s) {
        let t = |s: &Summary| {
            event(&s.phases)
                .as_ref()
                .unwrap_or_else(|| panic!("{what}: {e} not found: {:?}", s.phases))
                .time_s
        };
        assert!(
            (t(got) - t(reference)).abs() <= tolerance + 1e-5,
            "{what}: {e} at {} s, the clean answer at {} s",
            t(got),
            t(reference)
        );
    }
}

/// One frame of subject1's 32 frames/s clock.
const FRAME_32: f64 = 1.0 / 32.0;

// ---- Point 1: plausibility before physics ------------------------------------------------

#[test]
fn p1_millimetres_without_units_are_refused_naming_the_unit() {
    let out = scratch("messy_mm_refused");
    let e = refused(analyze_messy_run(&out, "mm.csv", &[]));
    assert_eq!(e, "tests/data/messy/mm.csv: the digitized segment lengths are not those of a human body: median arms 600 m, trunk 530 m, legs 920 m where a body has arms 0.23-0.95 m, trunk 0.2-0.82 m, legs 0.34-1.4 m; scaled by 1/1000 they would be (arms 0.600 m, trunk 0.530 m, legs 0.920 m) (give --units mm)");
}

#[test]
fn p1_centimetres_without_units_are_refused_naming_the_unit() {
    let out = scratch("messy_cm_refused");
    let e = refused(analyze_messy_run(&out, "cm.csv", &[]));
    assert_eq!(e, "tests/data/messy/cm.csv: the digitized segment lengths are not those of a human body: median arms 60 m, trunk 53 m, legs 92 m where a body has arms 0.23-0.95 m, trunk 0.2-0.82 m, legs 0.34-1.4 m; scaled by 1/100 they would be (arms 0.600 m, trunk 0.530 m, legs 0.920 m) (give --units cm)");
}

/// mm.csv and cm.csv are subject1 shifted by exact powers of ten, so with the right `--units`
/// they give subject1's answer to the rounding of summary.json (0.01 N m on the torque), at
/// the same frames.
#[test]
fn p1_the_unit_given_makes_mm_and_cm_subject1() {
    let (reference, _) = subject1();
    for unit in ["mm", "cm"] {
        let out = scratch(&format!("messy_{unit}_units"));
        let (s, _) = analyze_messy(&out, &format!("{unit}.csv"), &["--units", unit]);
        let torque = |s: &Summary| s.peak_shoulder_torque_Nm;
        assert!(
            (torque(&s) - torque(reference)).abs() <= 0.01,
            "{unit}: {} N m",
            torque(&s)
        );
        assert_eq!(s.phases, reference.phases, "{unit}");
        assert_eq!(s.segments, reference.segments, "{unit}");
    }
}

#[test]
fn p1_units_mm_or_cm_on_metre_data_is_refused_with_units_m() {
    let out = scratch("messy_units_on_metres");
    let e = refused(analyze_run(
        &out,
        SUBJECT1_CSV,
        SUBJECT1_TOML,
        &["--units", "mm"],
    ));
    assert_eq!(e, "examples/subject1.csv: the digitized segment lengths are not those of a human body: median arms 6.00e-4 m, trunk 5.30e-4 m, legs 9.20e-4 m where a body has arms 0.23-0.95 m, trunk 0.2-0.82 m, legs 0.34-1.4 m; scaled by 1000 they would be (arms 0.600 m, trunk 0.530 m, legs 0.920 m) (give --units m)");
    let e = refused(analyze_run(
        &out,
        SUBJECT1_CSV,
        SUBJECT1_TOML,
        &["--units", "cm"],
    ));
    assert_eq!(e, "examples/subject1.csv: the digitized segment lengths are not those of a human body: median arms 6.00e-3 m, trunk 5.30e-3 m, legs 9.20e-3 m where a body has arms 0.23-0.95 m, trunk 0.2-0.82 m, legs 0.34-1.4 m; scaled by 100 they would be (arms 0.600 m, trunk 0.530 m, legs 0.920 m) (give --units m)");
}

/// The trunk at 0.65 x the digitized median is a factor 1/0.65 = 1.54 off, beyond 1.5; the
/// arms (x1.35) and legs (x1.45) are within 1.5, so the trunk is the one named.
#[test]
fn p1_subject_lengths_beyond_a_factor_1_5_are_refused_naming_the_key() {
    let out = scratch("messy_lengths_off");
    let e = refused(analyze_run(
        &out,
        SUBJECT1_CSV,
        &messy("lengths_off.toml"),
        &[],
    ));
    assert_eq!(e, "tests/data/messy/lengths_off.toml: key 'trunk.length_m': the subject's trunk link is 0.345 m but the trial's is 0.530 m, 0.65 times that: a different body, or the trial's scale is wrong (the trial's lengths are the medians over the frames of examples/subject1.csv)");
}

/// 1.2 / 0.8 / 1.2 x the digitized medians: three warnings, each naming both lengths, on
/// stdout and in summary.json; the model uses the subject's lengths.
#[test]
fn p1_subject_lengths_beyond_15_percent_warn_naming_both() {
    let out = scratch("messy_lengths_warn");
    let (s, stdout) = analyze(&out, SUBJECT1_CSV, &messy("lengths_warn.toml"), &[]);
    let expected = [
        "the subject's arms.length_m is 0.720 m but the trial's arms link is 0.600 m (median over the frames), +20 %: the model uses the subject's",
        "the subject's trunk.length_m is 0.424 m but the trial's trunk link is 0.530 m (median over the frames), -20 %: the model uses the subject's",
        "the subject's legs.length_m is 1.104 m but the trial's legs link is 0.920 m (median over the frames), +20 %: the model uses the subject's",
    ];
    assert_eq!(s.warnings, expected);
    for w in expected {
        assert!(stdout.contains(&format!("  warning: {w}\n")), "{stdout}");
    }
    assert_eq!(s.segments["arms"].length_m, 0.7204);
    assert_eq!(s.segments["trunk"].length_m, 0.4243);
    assert_eq!(s.segments["legs"].length_m, 1.104);
}

/// 1.1 / 0.9 / 1.1 x the digitized medians, within 15 %: the subject's lengths are used
/// (so the file was read) and nothing is said.
#[test]
fn p1_subject_lengths_within_15_percent_do_not_warn() {
    let out = scratch("messy_lengths_within");
    let (s, stdout) = analyze(&out, SUBJECT1_CSV, &messy("lengths_within.toml"), &[]);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert!(!stdout.contains("warning"), "{stdout}");
    assert_eq!(s.segments["arms"].length_m, 0.6604);
    assert_eq!(s.segments["trunk"].length_m, 0.4773);
    assert_eq!(s.segments["legs"].length_m, 1.012);
}

#[test]
fn p1_a_cm_outside_its_link_is_refused_naming_the_key() {
    let out = scratch("messy_com_outside");
    let e = refused(analyze_run(
        &out,
        SUBJECT1_CSV,
        &messy("com_outside.toml"),
        &[],
    ));
    assert_eq!(e, "tests/data/messy/com_outside.toml: key 'legs.com_from_hip_m': 2 m lies outside the 0.92 m legs link: its CM must lie between the hip (0 m) and the ankle (0.92 m)");
}

// ---- Point 2: time you can trust ---------------------------------------------------------

/// 32 frames/s rounded to 0.01 s: the uniform clock is rebuilt (the times are subject1's
/// exactly) and said so; the clean answer.
#[test]
fn p2_a_32_fps_clock_rounded_to_10_ms_is_rebuilt() {
    let (reference, reference_out) = subject1();
    let out = scratch("messy_rounded_32");
    let (s, _) = analyze_messy(&out, "rounded_32fps_10ms.csv", &[]);
    assert_eq!(s.input_notes, ["clock: the times are a uniform 32.0000 frames/s clock rounded to 0.01 s (steps of 0.0300-0.0400 s); rebuilt as t = 0 s + frame / 32.0000 (times moved by up to 5.00 ms)"]);
    assert_eq!(s.sample_rate_hz, 32.0);
    assert_eq!(column(&out, "time_s"), column(reference_out, "time_s"));
    assert_clean_answer("rounded 32 fps", &s, reference, FRAME_32);
}

/// 240 frames/s rounded to 1 ms: the clock is rebuilt to exact_240fps.csv's (whose exact
/// times need no rebuilding) and the answer is exact_240fps's within one 240 fps frame;
/// exact_240fps, subject1 sampled more finely, is subject1's answer within one 32 fps frame.
#[test]
fn p2_a_240_fps_clock_rounded_to_1_ms_is_rebuilt() {
    let (reference, _) = subject1();
    let exact_out = scratch("messy_exact_240");
    let (exact, _) = analyze_messy(&exact_out, "exact_240fps.csv", &[]);
    assert!(exact.input_notes.is_empty(), "{:?}", exact.input_notes);
    assert_eq!(exact.frames, 1673);
    // Within two 32 fps frames: IP is where the filtered speed leaves the rest's noise, and
    // the finer sampling of the same synthetic press finds that 0.033 s earlier, just over
    // one 32 fps frame.
    assert_clean_answer("exact 240 fps", &exact, reference, 2.0 * FRAME_32);

    let out = scratch("messy_rounded_240");
    let (s, _) = analyze_messy(&out, "rounded_240fps_1ms.csv", &[]);
    assert_eq!(s.input_notes, ["clock: the times are a uniform 240.0000 frames/s clock rounded to 0.001 s (steps of 0.0040-0.0050 s); rebuilt as t = 0 s + frame / 240.0000 (times moved by up to 0.50 ms)"]);
    assert_eq!(s.sample_rate_hz, 240.0);
    assert_eq!(column(&out, "time_s"), column(&exact_out, "time_s"));
    assert_clean_answer("rounded 240 fps", &s, &exact, 1.0 / 240.0);
}

/// Steps of 25-37 ms, more than rounding explains: resampled onto a uniform clock (the output
/// steps are equal to the 1 µs of timeseries.csv), said so, and the clean answer.
#[test]
fn p2_a_really_irregular_clock_is_resampled() {
    let (reference, _) = subject1();
    let out = scratch("messy_jittered");
    let (s, _) = analyze_messy(&out, "jittered_clock.csv", &[]);
    assert_eq!(s.input_notes, ["clock: the time steps vary from 0.0250 s to 0.0369 s, more than rounding explains; the trial is resampled onto a uniform clock of as many frames (natural cubic spline) after gaps are filled"]);
    assert_eq!(s.frames, 227);
    let t = column(&out, "time_s");
    let step = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    assert!(
        t.windows(2).all(|w| (w[1] - w[0] - step).abs() < 2e-6),
        "{t:?}"
    );
    // IP is the frame after the last local minimum of the body's speed before the movement,
    // and there the speed is the noise's: 0.010-0.012 rad/s over 0.41-0.47 s in subject1,
    // where re-sampling the noise at other instants removes the dip at 0.44 s and IP moves
    // to 0.40 s. GHJF and FP, on the movement itself, stay within a frame.
    assert_clean_answer_within(
        "jittered clock",
        &s,
        reference,
        [3.0 * FRAME_32, FRAME_32, FRAME_32],
    );
}

// ---- Point 3: any motion gets its loads --------------------------------------------------

/// subject1 cut at GHJF: IP found (subject1's, with its Table 1 row), GHJF and FP not found,
/// each with its reason; Table 2 needs them all, so it is null; the shoulder peak is the
/// largest torque of subject1's first half.
#[test]
fn p3_half_a_press_gets_loads_and_ip() {
    let (reference, reference_out) = subject1();
    let out = scratch("messy_half_press");
    let (s, stdout) = analyze_messy(&out, "half_press.csv", &[]);
    assert_loads_every_frame(&out, 87);
    assert_eq!(
        s.phases,
        ByEvent {
            ip: at(15, 0.46875),
            ghjf: None,
            fp: None
        }
    );
    let fp = "the trial ends in the middle of the movement (trunk and legs at 1.03 rad/s, 66 % of their peak, at 2.688 s): no rest after it";
    let ghjf = "the smallest hip angle from 0.469 s to 2.688 s, 37° at 2.688 s, is not a turning point: the hip angle is 88° at the start of that range and 37° at its end (the trial may stop or start at the deepest pike)";
    assert_eq!(
        s.phases_not_found,
        NotFound {
            fp: why(fp),
            ghjf: why(ghjf),
            ip: None
        }
    );
    assert_eq!(
        s.warnings,
        [
            format!("FP not found: {fp}"),
            format!("GHJF not found: {ghjf}")
        ]
    );
    assert!(
        stdout.contains(&format!("  warning: FP not found: {fp}\n")),
        "{stdout}"
    );
    assert_eq!(s.table1.ip, reference.table1.ip);
    assert_eq!(s.table1.ghjf, None);
    assert_eq!(s.table1.fp, None);
    assert_eq!(s.table2, NO_TABLE2);
    assert_eq!(s.table2, NO_TABLE2);
    // subject1's torque is largest after GHJF, where the half ends: the filter's edge at
    // the cut moves the last frames, by up to 3 % of planche.
    let first_half = column(reference_out, "T_shoulder_pct_planche")[..87]
        .iter()
        .fold(f64::MIN, |a, &b| a.max(b));
    let half_peak = s.peak_shoulder_pct_planche;
    assert!(
        (half_peak - first_half).abs() < 3.0,
        "{half_peak} vs {first_half}"
    );
}

/// `--fp-time 2.7` alone is used (the frame nearest it, 86 at 2.6875 s) with IP detected;
/// Table 1's FP row is that frame's, and the total time is known while the GHJF shares are not.
#[test]
fn p3_a_partial_phase_override_is_used_with_the_rest_detected() {
    let out = scratch("messy_half_press_fp");
    let (s, _) = analyze_messy(&out, "half_press.csv", &["--fp-time", "2.7"]);
    assert_eq!(
        s.phases,
        ByEvent {
            ip: at(15, 0.46875),
            ghjf: None,
            fp: at(86, 2.6875)
        }
    );
    assert_eq!(
        s.phases_not_found,
        NotFound {
            ghjf: why("the smallest hip angle from 0.469 s to 2.688 s, 37° at 2.688 s, is not a turning point: the hip angle is 88° at the start of that range and 37° at its end (the trial may stop or start at the deepest pike)"),
            ..Default::default()
        }
    );
    let hip_at_fp = column(&out, "hip_angle_deg")[86];
    let table_hip = s.table1.fp.as_ref().unwrap().hip_angle_deg;
    assert!(
        (table_hip - hip_at_fp).abs() < 1e-3,
        "{table_hip} vs {hip_at_fp}"
    );
    assert_eq!(
        s.table2,
        Table2 {
            total_time_s: Some(2.2188),
            ..NO_TABLE2
        }
    );
}

/// subject1 from GHJF on: FP found (subject1's Table 1 row), IP not found, and GHJF not found
/// at the first frame, each with its reason.
#[test]
fn p3_the_second_half_gets_loads_and_fp() {
    let (reference, _) = subject1();
    let out = scratch("messy_second_half");
    let (s, _) = analyze_messy(&out, "second_half.csv", &[]);
    assert_loads_every_frame(&out, 138);
    assert_eq!(
        s.phases,
        ByEvent {
            ip: None,
            ghjf: None,
            fp: at(121, 6.46875)
        }
    );
    let ip = "the trial starts in the middle of the movement (trunk and legs at 0.82 rad/s, 66 % of their peak, at 2.688 s): no rest before it";
    let ghjf = "the smallest hip angle from 2.688 s to 6.469 s, 37° at 2.688 s, is not a turning point: the hip angle is 37° at the start of that range and 178° at its end (the trial may stop or start at the deepest pike)";
    assert_eq!(
        s.phases_not_found,
        NotFound {
            ip: why(ip),
            ghjf: why(ghjf),
            fp: None
        }
    );
    assert_eq!(
        s.warnings,
        [
            format!("IP not found: {ip}"),
            format!("GHJF not found: {ghjf}")
        ]
    );
    assert_eq!(s.table1.fp, reference.table1.fp);
    assert_eq!(s.table1.ip, None);
    assert_eq!(s.table1.ghjf, None);
    assert_eq!(s.table2, NO_TABLE2);
}

/// The "not a press" reason the program gives for every phase of a hold or a wobble.
fn not_a_press(s: &Summary, reason: &str) {
    assert_eq!(s.phases, ByEvent::default());
    assert_eq!(
        s.phases_not_found,
        NotFound {
            ip: why(reason),
            ghjf: why(reason),
            fp: why(reason)
        }
    );
    assert_eq!(s.warnings, [format!("IP, FP, GHJF not found: {reason}")]);
    assert_eq!(s.table1, ByEvent::default());
    assert_eq!(s.table2, NO_TABLE2);
}

/// A handstand hold is not a press, and with the hip bent 3° at most the facing is not
/// evident: taken as given with a note, not mirrored.
#[test]
fn p3_a_hold_is_not_a_press_and_its_facing_is_taken_as_given() {
    let out = scratch("messy_hold");
    let (s, _) = analyze_messy(&out, "hold.csv", &[]);
    assert_loads_every_frame(&out, 161);
    not_a_press(&s, "not a press: over the movement (0.000 s to 5.000 s) the shoulder angle changes by 2° (travelling 10°) and the hip angle by 1° (travelling 8°); a press opens one of them by at least 30°, mostly one way (a hold, a sway or a wobble?)");
    assert_eq!(s.facing, "facing not evident (the hip bends at most 3°, less than the 45° that tells flexion from extension): the data are taken as given, facing +x");
    assert!(!s.mirrored);
}

/// A wobble of the chain: loads for every frame, no phases, facing +x from the evidence. With
/// `--cutoff none` the kinematics are the generating angles: each angle minus its sinusoid is
/// a constant to 0.01° (coordinates written to 10 µm on links of 0.53 m or more move an angle
/// by about 0.002°), and that constant is the README's to its 0.1° rounding.
#[test]
fn p3_a_wobble_gets_loads_and_facing_from_the_data() {
    let out = scratch("messy_wobble");
    let (s, _) = analyze_messy(&out, "wobble.csv", &["--cutoff", "none"]);
    assert_loads_every_frame(&out, 161);
    not_a_press(&s, "not a press: over the movement (0.000 s to 5.000 s) the shoulder angle changes by 0° (travelling 200°) and the hip angle by 19° (travelling 726°); a press opens one of them by at least 30°, mostly one way (a hold, a sway or a wobble?)");
    assert_eq!(s.facing, "facing +x found from the data: the hip is bent 126° with the legs on the +x side of the trunk at 4.781 s (the hip flexes forward only)");
    assert!(!s.mirrored);
    let t = column(&out, "time_s");
    // (column, offset, amplitude in degrees, frequency in Hz, phase in rad), from the README.
    for (name, offset, amplitude, hz, phase) in [
        ("theta1_deg", 104.8, 25.0, 1.0, 0.0),
        ("theta2_deg", 360.0 - 87.1, 15.0, 1.0, 0.0),
        ("theta3_deg", 5.0, 20.0, 1.7, 0.5),
    ] {
        let rest: Vec<f64> = column(&out, name)
            .iter()
            .zip(&t)
            .map(|(a, t)| (a - amplitude * (TAU * hz * t + phase).sin()).rem_euclid(360.0))
            .collect();
        let (lo, hi) = rest
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &r| (lo.min(r), hi.max(r)));
        assert!(hi - lo < 0.01, "{name}: {lo}..{hi}");
        assert!(
            (lo - offset).abs() <= 0.05,
            "{name}: offset {lo}, README {offset}"
        );
    }
}

/// subject1 with x -> -x. `--facing auto` finds -x and mirrors: subject1's answer to the last
/// digit (mirroring is exact). `--facing -x` (with a space) is accepted and mirrors;
/// `--facing +x` takes the data as given and still gives loads for every frame.
#[test]
fn p3_mirrored_data_by_evidence_or_by_option() {
    let (reference, reference_out) = subject1();
    let subject1_series = std::fs::read(reference_out.join("timeseries.csv")).unwrap();

    let out = scratch("messy_mirrored_auto");
    let (s, _) = analyze_messy(&out, "mirrored.csv", &[]);
    assert!(s.mirrored);
    assert_eq!(s.facing, "facing -x found from the data: the hip is bent 144° with the legs on the -x side of the trunk at 2.625 s (the hip flexes forward only)");
    assert_eq!(s.warnings, ["the gymnast faces -x in the data: x was mirrored (x -> -x) and all results are in the mirrored frame"]);
    assert_eq!(
        s.peak_shoulder_pct_planche,
        reference.peak_shoulder_pct_planche
    );
    assert_eq!(
        std::fs::read(out.join("timeseries.csv")).unwrap(),
        subject1_series
    );

    let out = scratch("messy_mirrored_minus_x");
    let (s, _) = analyze_messy(&out, "mirrored.csv", &["--facing", "-x"]);
    assert!(s.mirrored);
    assert_eq!(s.facing, "facing -x, as given: x was mirrored");
    assert_eq!(
        std::fs::read(out.join("timeseries.csv")).unwrap(),
        subject1_series
    );

    let out = scratch("messy_mirrored_plus_x");
    let (s, _) = analyze_messy(&out, "mirrored.csv", &["--facing", "+x"]);
    assert!(!s.mirrored);
    assert_eq!(s.facing, "facing +x, as given");
    assert_loads_every_frame(&out, 224);
}

// ---- Point 4: keypoints keep the person --------------------------------------------------

/// How far, at worst, the OpenPose gymnast's shoulder, hip and ankle (relative to the wrist)
/// and the wrist itself (relative to its first frame) are from subject1's.
fn worst_departure_from_subject1(out: &Path) -> f64 {
    let (_, reference_out) = subject1();
    let mut worst: f64 = 0.0;
    for axis in ["x", "y"] {
        let wrist = column(out, &format!("wrist_{axis}_m"));
        let wrist1 = column(reference_out, &format!("wrist_{axis}_m"));
        worst = wrist.iter().fold(worst, |w, v| w.max((v - wrist[0]).abs()));
        for joint in ["shoulder", "hip", "ankle"] {
            let name = format!("{joint}_{axis}_m");
            let (got, want) = (column(out, &name), column(reference_out, &name));
            for k in 0..want.len() {
                worst = worst.max(((got[k] - wrist[k]) - (want[k] - wrist1[k])).abs());
            }
        }
    }
    worst
}

/// Keypoints are drawn at 320 px/m (3.1 mm a pixel): the gymnast within 1 cm of subject1 at
/// every frame; the coach stands 2.4 m away, so following him would be off by metres.
const KEYPOINT_TOLERANCE_M: f64 = 0.01;

const OPENPOSE_OPTIONS: [&str; 4] = ["--fps", "32", "--scale", "0.003125"];

/// An OpenPose analysis whose only gap is `frames` frames from `first` in every coordinate,
/// on subject1's clock, within `KEYPOINT_TOLERANCE_M` of subject1, with its answer.
fn assert_keypoints_are_subject1(
    s: &Summary,
    out: &Path,
    reference: &Summary,
    reference_out: &Path,
    frames: usize,
    first: usize,
) {
    let gaps: Vec<String> = ["wrist", "shoulder", "hip", "ankle"]
        .iter()
        .flat_map(|joint| {
            ["x", "y"].map(|axis| {
                format!("{joint}_{axis}: {frames} frame(s) from frame {first} (frame {first}) filled by interpolation")
            })
        })
        .collect();
    assert_eq!(s.filled_gaps, gaps);
    assert_eq!(column(out, "time_s"), column(reference_out, "time_s"));
    let worst = worst_departure_from_subject1(out);
    assert!(worst < KEYPOINT_TOLERANCE_M, "off subject1 by {worst} m");
    assert_clean_answer("OpenPose", s, reference, FRAME_32);
}

/// The gymnast is not detected in frames 100-102 while a coach is: a 3-frame gap, filled and
/// listed, never the coach.
#[test]
fn p4_openpose_tracking_keeps_the_gymnast_past_a_coach() {
    let (reference, reference_out) = subject1();
    let out = scratch("messy_openpose_coach");
    let (s, _) = analyze_messy(&out, "openpose_coach", &OPENPOSE_OPTIONS);
    let notes = &s.input_notes;
    for note in [
        "221 frame(s) show more than one person; followed the largest person of frame 0, then tracked by position and segment lengths",
        "the followed person is missing in 3 of 224 frames (100-102): gaps, filled up to the longest gap allowed, or refused",
        "in 3 of them (100-102) other people were detected and rejected: not where the followed person could be, not of its size, or continuing another person's track",
    ] {
        assert!(notes.iter().any(|n| n == note), "{note} not in {notes:?}");
    }
    assert_keypoints_are_subject1(&s, &out, reference, reference_out, 3, 100);
}

/// The files of frames 60 and 61 are missing: a 2-frame gap at their times, filled and
/// listed; later frames keep their times (frame 222 at 6.9375 s, as in subject1).
#[test]
fn p4_openpose_missing_files_are_gaps_not_a_shift_of_time() {
    let (reference, reference_out) = subject1();
    let out = scratch("messy_openpose_missing");
    let (s, _) = analyze_messy(&out, "openpose_missing_files", &OPENPOSE_OPTIONS);
    let notes = &s.input_notes;
    for note in [
        "OpenPose BODY_25 keypoints from 222 frame files at 32 frames/s, confidence threshold 0.3",
        "frame numbers 0 to 223 from the file names: time = (number - 0) / fps",
        "2 frame file(s) missing (frames 60-61): gaps at their times",
    ] {
        assert!(notes.iter().any(|n| n == note), "{note} not in {notes:?}");
    }
    assert_keypoints_are_subject1(&s, &out, reference, reference_out, 2, 60);
    assert_eq!(column(&out, "time_s")[222], 6.9375);
}

// ---- Point 5: one way in -----------------------------------------------------------------

const LENGTH_JUMPS: [&str; 2] = [
    "trunk length (shoulder to hip) departs from its median 0.530 m by more than 10 % in 2 frame(s), first at frame 96 (t = 3.000 s, 10.405 m): digitizing error or swapped markers?",
    "legs length (hip to ankle) departs from its median 0.920 m by more than 10 % in 2 frame(s), first at frame 96 (t = 3.000 s, 10.741 m): digitizing error or swapped markers?",
];

/// Without `--hampel` the lost decimal point (hip_y of frame 96, line 100) is kept and the
/// length checks say where.
#[test]
fn p5_a_lost_decimal_point_without_hampel_is_flagged() {
    let out = scratch("messy_lost_decimal");
    let (s, _) = analyze_messy(&out, "lost_decimal.csv", &[]);
    assert_eq!(s.warnings, LENGTH_JUMPS);
    assert!(s.filled_gaps.is_empty(), "{:?}", s.filled_gaps);
}

/// `--hampel 5,3` applies to handstand CSV: the cell is removed (named by its line), filled,
/// listed, and the answer is subject1's.
#[test]
fn p5_hampel_removes_a_lost_decimal_point_in_a_csv() {
    let (reference, _) = subject1();
    let out = scratch("messy_lost_decimal_hampel");
    let (s, _) = analyze_messy(&out, "lost_decimal.csv", &["--hampel", "5,3"]);
    let has = |list: &[String], item: &str| list.iter().any(|x| x == item);
    assert!(
        has(
            &s.filled_gaps,
            "hip_y: 1 frame(s) from frame 96 (line 100) filled by interpolation"
        ),
        "{:?}",
        s.filled_gaps
    );
    assert!(
        has(
            &s.input_notes,
            "hip_y: 3 outlier(s) removed by the Hampel filter (line 100, line 147, line 201)"
        ),
        "{:?}",
        s.input_notes
    );
    for jump in LENGTH_JUMPS {
        assert!(!has(&s.warnings, jump), "{:?}", s.warnings);
    }
    assert_clean_answer("lost decimal with --hampel", &s, reference, FRAME_32);
}

/// `--scale` and `--calibrate-from-subject` apply to handstand CSV too (issue 7 found them
/// ignored): the scale is noted and the answer is subject1's.
#[test]
fn p5_scale_and_calibration_apply_to_a_csv() {
    let (reference, _) = subject1();
    for (file, option, note) in [
        (
            "mm",
            &["--scale", "0.001"][..],
            "scale: 0.001000 m per file unit",
        ),
        (
            "cm",
            &["--calibrate-from-subject"][..],
            "scale: 0.009997 m per file unit",
        ),
    ] {
        let out = scratch(&format!("messy_{file}_scaled"));
        let (s, _) = analyze_messy(&out, &format!("{file}.csv"), option);
        assert_eq!(s.input_notes, [note], "{file}");
        assert_clean_answer(file, &s, reference, FRAME_32);
    }
}

/// Options that cannot apply to a handstand CSV are refused with the flag to drop.
#[test]
fn p5_options_that_do_not_apply_are_refused() {
    let out = scratch("messy_options");
    for (option, message) in [
        (&["--plane", "xz"][..], "examples/subject1.csv: a plane (for 3D data) does not apply to handstand CSV input (drop --plane)"),
        (&["--side", "left"], "examples/subject1.csv: a body side (its columns name the joints) does not apply to handstand CSV input (drop --side)"),
        (&["--image-size", "10x10"], "examples/subject1.csv: an image size (to undo MediaPipe's normalized coordinates) does not apply to handstand CSV input (drop --image-size)"),
        (&["--trust-invalid"], "examples/subject1.csv: using points flagged invalid (a C3D residual flag) does not apply to handstand CSV input (drop --trust-invalid)"),
        (&["--person", "1"], "examples/subject1.csv: a person to follow (for OpenPose) does not apply to handstand CSV input (drop --person)"),
        (&["--min-confidence", "0.5"], "examples/subject1.csv: a keypoint confidence does not apply to handstand CSV input (drop --min-confidence)"),
        (&["--fps", "32"], "examples/subject1.csv:4: the file has a 'time' column and a frame rate was given too: drop one (drop --fps)"),
    ] {
        let e = refused(analyze_run(&out, SUBJECT1_CSV, SUBJECT1_TOML, option));
        assert_eq!(e, message, "{option:?}");
    }
}

// ---- Point 6: one tokenizer --------------------------------------------------------------

#[test]
fn p6_an_absurd_cell_is_refused_naming_its_line_and_column() {
    let out = scratch("messy_absurd_cell");
    let e = refused(analyze_messy_run(&out, "absurd_cell.csv", &[]));
    assert_eq!(e, "tests/data/messy/absurd_cell.csv:132:4: column 'shoulder_x': shoulder_x is 1.000e300 m: beyond 1000 m, not a position (a broken value?)");
}

/// Semicolons and decimal commas: subject1's answer to the last digit, so timeseries.csv is
/// byte for byte subject1's and summary.json differs only in the input's name.
#[test]
fn p6_a_european_csv_reads_like_subject1() {
    let (reference, reference_out) = subject1();
    let out = scratch("messy_european");
    let (mut s, _) = analyze_messy(&out, "european.csv", &[]);
    assert_eq!(s.input, "tests/data/messy/european.csv");
    s.input = reference.input.clone();
    assert_eq!(&s, reference);
    assert_eq!(
        std::fs::read(out.join("timeseries.csv")).unwrap(),
        std::fs::read(reference_out.join("timeseries.csv")).unwrap()
    );
}

// ---- Point 7: plans and TOML -------------------------------------------------------------

#[test]
fn p7_a_toml_type_error_names_its_key() {
    let out = scratch("messy_mass_string");
    let e = refused(analyze_run(
        &out,
        SUBJECT1_CSV,
        &messy("mass_string.toml"),
        &[],
    ));
    assert_eq!(e, "tests/data/messy/mass_string.toml:4: key 'mass_kg': expected a number, found the string \"68\"");
}

/// `handstand simulate --plan PLAN --subject examples/subject1.toml --out OUT EXTRA...`.
fn simulate_run(out: &Path, plan: &str, extra: &[&str]) -> Output {
    let out = out.to_str().unwrap();
    let mut args = vec![
        "simulate",
        "--plan",
        plan,
        "--subject",
        SUBJECT1_TOML,
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    run(&args)
}

#[test]
fn p7_plans_are_checked_naming_the_key() {
    let out = scratch("messy_plans");
    let e = refused(simulate_run(&out, &messy("plan_hip400.toml"), &[]));
    assert_eq!(e, "tests/data/messy/plan_hip400.toml: key 'ghjf.hip_deg': 400° is outside the hip's range, 10° to 210°");
    let e = refused(simulate_run(&out, &messy("plan_ghjf_above_ip.toml"), &[]));
    assert_eq!(e, "tests/data/messy/plan_ghjf_above_ip.toml: key 'ghjf.hip_deg': 120° is not smaller than the hip angle at ip (90°): GHJF is the press's greatest hip flexion, its smallest hip angle");
}

/// `--hip-reduction -10` parses (a shallower pike, simulated into `hip_plus_10/`); one that
/// would break the plan is refused saying why.
#[test]
fn p7_a_negative_hip_reduction_parses() {
    let out = scratch("messy_hip_reduction");
    let o = simulate_run(&out, "examples/plan.toml", &["--hip-reduction", "-10"]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stderr}");
    assert!(
        stdout.contains("\n  hip +10 deg at GHJF: peak "),
        "{stdout}"
    );
    let variants = summary(&out.join("summary.json")).hip_variants.unwrap();
    assert_eq!(variants[0].reduction_deg, -10.0);
    assert_eq!(variants[0].folder, "hip_plus_10");
    assert!(out.join("hip_plus_10/summary.json").is_file());

    let e = refused(simulate_run(
        &out,
        "examples/plan.toml",
        &["--hip-reduction", "-60"],
    ));
    assert_eq!(e, "--hip-reduction -60: the hip angle at GHJF of examples/plan.toml would be invalid: 95° is not smaller than the hip angle at ip (90°): GHJF is the press's greatest hip flexion, its smallest hip angle");
}

// ---- Point 8: outputs all or nothing -----------------------------------------------------

/// Everything under a folder, by its path inside it: a file's bytes, or `None` for a folder
/// (so that an empty staging folder left behind shows too).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    let mut entries = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            let name = path.strip_prefix(dir).unwrap().to_path_buf();
            if path.is_dir() {
                entries.insert(name, None);
                todo.push(path);
            } else {
                entries.insert(name, Some(std::fs::read(&path).unwrap()));
            }
        }
    }
    entries
}

/// A failed run (mm.csv without `--units`, refused after the staging folder is made) leaves a
/// previous run's outputs and a user's file byte for byte, and nothing beside the folder; into
/// a new folder it creates nothing.
#[test]
fn p8_a_failed_run_leaves_the_output_folder_as_it_was() {
    let root = scratch("messy_failed_run");
    let out = root.join("out");
    analyze(&out, SUBJECT1_CSV, SUBJECT1_TOML, &["--sto"]);
    std::fs::write(out.join("marker.txt"), "the user's\n").unwrap();
    let before = snapshot(&root);
    assert!(
        before.contains_key(Path::new("out/angles.sto")),
        "{:?}",
        before.keys()
    );

    refused(analyze_messy_run(&out, "mm.csv", &["--sto"]));
    assert_eq!(snapshot(&root), before);

    refused(analyze_messy_run(&root.join("new"), "mm.csv", &[]));
    assert!(!root.join("new").exists());
    assert_eq!(snapshot(&root), before);
}

/// A run without `--sto` after one with it removes the stale angles.sto and loads.sto, writes
/// its own outputs and keeps a user's unrelated file.
#[test]
fn p8_a_successful_run_leaves_no_stale_outputs() {
    let out = scratch("messy_stale_outputs");
    analyze(&out, SUBJECT1_CSV, SUBJECT1_TOML, &["--sto"]);
    assert!(out.join("angles.sto").is_file() && out.join("loads.sto").is_file());
    std::fs::write(out.join("notes.txt"), "the user's\n").unwrap();

    let (s, _) = analyze_messy(&out, "european.csv", &[]);
    assert_eq!(s.input, "tests/data/messy/european.csv");
    assert!(!out.join("angles.sto").exists());
    assert!(!out.join("loads.sto").exists());
    assert!(out.join("timeseries.csv").is_file());
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "the user's\n"
    );
}
