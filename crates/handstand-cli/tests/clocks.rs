//! Clocks beyond the messy corpus's: coarse rounding, times in milliseconds, dropped rows.
//! Each variant is made here from a SYNTHETIC example press and must give that press's
//! answer (issue 7, point 2), or a clear error.

mod common;

use common::{example, fails, ok, repo, s, scratch, summary};
use handstand_io::summary::Summary;
use std::path::{Path, PathBuf};

/// The data rows of a handstand CSV (comments dropped), split into cells.
fn rows(path: &Path) -> (String, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().to_string();
    (
        header,
        lines
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect(),
    )
}

fn write(dir: &Path, header: &str, rows: &[Vec<String>]) -> PathBuf {
    let path = dir.join("trial.csv");
    let mut text = format!("# SYNTHETIC: made by crates/handstand-cli/tests/clocks.rs\n{header}\n");
    for r in rows {
        text.push_str(&r.join(","));
        text.push('\n');
    }
    std::fs::write(&path, text).unwrap();
    path
}

fn analyze(trial: &Path, out: &Path) -> Summary {
    ok(&[
        "analyze",
        s(trial),
        "--subject",
        s(&example("subject1.toml")),
        "--out",
        s(out),
        "--quiet",
    ]);
    summary(&out.join("summary.json"))
}

fn peak(summary: &Summary) -> f64 {
    summary.peak_shoulder_pct_planche
}

fn notes(summary: &Summary) -> Vec<String> {
    summary.input_notes.clone()
}

#[test]
fn sixty_frames_per_second_written_to_a_hundredth_is_rebuilt() {
    // The corpus's 240 frames/s press, every 4th frame: 60 frames/s. Written to 0.01 s its
    // steps are 10 and 20 ms, a quantum of 0.6 steps.
    let dir = scratch("clock_60_rounded");
    let (header, all) = rows(&repo().join("tests/data/messy/exact_240fps.csv"));
    let sixty: Vec<Vec<String>> = all.iter().step_by(4).cloned().collect();
    let exact = analyze(&write(&dir, &header, &sixty), &dir.join("exact"));
    let rounded: Vec<Vec<String>> = sixty
        .iter()
        .map(|r| {
            let mut r = r.clone();
            r[0] = format!("{:.2}", r[0].parse::<f64>().unwrap());
            r
        })
        .collect();
    let dir2 = scratch("clock_60_rounded_2");
    let got = analyze(&write(&dir2, &header, &rounded), &dir2.join("out"));
    assert!(
        notes(&got).iter().any(|n| n.starts_with(
            "clock: the times are a uniform 60.0000 frames/s clock rounded to 0.01 s"
        )),
        "{:?}",
        notes(&got)
    );
    // The tolerance: the clean answer within 1 % of planche.
    assert!(
        (peak(&got) - peak(&exact)).abs() < 1.0,
        "{} vs {}",
        peak(&got),
        peak(&exact)
    );
}

#[test]
fn times_in_milliseconds_are_refused_or_read_from_a_time_ms_column() {
    let (header, all) = rows(&example("subject1.csv"));
    let in_ms: Vec<Vec<String>> = all
        .iter()
        .map(|r| {
            let mut r = r.clone();
            r[0] = format!("{:.3}", 1000.0 * r[0].parse::<f64>().unwrap());
            r
        })
        .collect();
    let dir = scratch("clock_ms");
    let trial = write(&dir, &header, &in_ms);
    let err = fails(&[
        "analyze",
        s(&trial),
        "--subject",
        s(&example("subject1.toml")),
        "--out",
        s(&dir.join("out")),
    ]);
    assert_eq!(
        err.trim_end(),
        format!(
            "error: {}: the time steps are 31.25 s (0.032 frames/s), too slow to record a movement; if the times are milliseconds, that is 32.0 frames/s (a handstand CSV takes them in a column named time_ms)",
            trial.display()
        )
    );
    let reference = analyze(&example("subject1.csv"), &scratch("clock_ms_ref"));
    let renamed = write(&dir, &header.replacen("time", "time_ms", 1), &in_ms);
    let got = analyze(&renamed, &dir.join("out"));
    assert_eq!(peak(&got), peak(&reference));
    assert_eq!(got.phases, reference.phases);
}

#[test]
fn dropped_rows_become_gaps_at_their_times() {
    // Rows of frames 100 and 101 deleted: the clock shows two missing frames, filled as a
    // gap; the later times keep their places.
    let (header, mut all) = rows(&example("subject1.csv"));
    let recorded_frames = all.len();
    all.drain(100..102);
    let dir = scratch("clock_dropped");
    let got = analyze(&write(&dir, &header, &all), &dir.join("out"));
    assert!(
        notes(&got).contains(
            &"clock: 2 frame(s) missing from the 32.0000 frames/s clock (frames 100, 101) are missing samples"
                .to_string()
        ),
        "{:?}",
        notes(&got)
    );
    // Every frame of the recording is back, and the press ends where the whole file's does.
    let reference = analyze(&example("subject1.csv"), &scratch("clock_dropped_ref"));
    assert_eq!(got.frames, recorded_frames);
    assert_eq!(
        got.phases.fp.unwrap().time_s,
        reference.phases.fp.unwrap().time_s
    );
    let gaps = &got.filled_gaps;
    assert_eq!(gaps.len(), 8, "{gaps:?}");
    assert_eq!(
        gaps[0],
        "wrist_x: 2 frame(s) from frame 100 (frame 100) filled by interpolation"
    );
}
