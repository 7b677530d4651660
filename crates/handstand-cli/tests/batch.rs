//! `handstand analyze` of several trials keeps going past a bad one: every good trial is
//! analysed and written, each bad one is a row of trials.csv with its error, and the exit code
//! says that something failed; `--fail-fast` stops at the first and writes nothing.

mod common;
use common::*;
use std::path::{Path, PathBuf};

/// A folder of three trials, each with its subject beside it: two shipped examples and, in
/// the middle of the name order, one whose third data row has a broken cell.
fn folder_with_a_bad_trial(name: &str) -> PathBuf {
    let dir = scratch(name).join("trials");
    std::fs::create_dir_all(&dir).unwrap();
    for (from, to) in [("subject1", "a_press"), ("subject2", "c_press")] {
        for ext in ["csv", "toml"] {
            std::fs::copy(
                example(&format!("{from}.{ext}")),
                dir.join(format!("{to}.{ext}")),
            )
            .unwrap();
        }
    }
    let good = std::fs::read_to_string(example("subject3.csv")).unwrap();
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let third_data_row = lines.iter().position(|l| !l.starts_with('#')).unwrap() + 3;
    lines[third_data_row] = lines[third_data_row].replacen(',', ",x", 2);
    std::fs::write(dir.join("b_broken.csv"), lines.join("\n")).unwrap();
    std::fs::copy(example("subject3.toml"), dir.join("b_broken.toml")).unwrap();
    dir
}

fn run(args: &[&str]) -> (bool, String) {
    let o = handstand(args);
    (o.status.success(), text(&o).1)
}

#[test]
fn a_bad_trial_is_a_row_of_trials_csv_and_the_good_ones_are_written() {
    let trials = folder_with_a_bad_trial("batch_keep_going");
    let out = trials.parent().unwrap().join("out");
    let (success, stderr) = run(&["analyze", s(&trials), "--out", s(&out), "-q"]);
    assert!(!success, "a failed trial makes the exit code non-zero");
    assert!(
        stderr.contains("b_broken.csv:")
            && stderr.contains("1 of 3 trials failed")
            && stderr.contains("the other 2 were analysed and written"),
        "{stderr}"
    );
    let table = std::fs::read_to_string(out.join("trials.csv")).unwrap();
    let rows: Vec<&str> = table.lines().skip(1).collect();
    assert_eq!(rows.len(), 3, "{table}");
    for (row, (folder, fails)) in
        rows.iter()
            .zip([("a_press", false), ("b_broken", true), ("c_press", false)])
    {
        assert!(row.contains(&format!(",{folder},")), "{row}");
        // A good row ends in its warning count and an empty error; a bad one in its error.
        assert_eq!(!row.ends_with(','), fails, "{row}");
        assert_eq!(row.contains("b_broken.csv:"), fails, "{row}");
        assert_eq!(
            out.join(folder).join("summary.json").is_file(),
            !fails,
            "{folder}"
        );
    }
    assert!(
        !out.join("b_broken").exists(),
        "no folder for a failed trial"
    );
}

#[test]
fn fail_fast_stops_and_leaves_the_output_folder_as_it_was() {
    let trials = folder_with_a_bad_trial("batch_fail_fast");
    let out = trials.parent().unwrap().join("out");
    std::fs::create_dir_all(&out).unwrap();
    let mine = out.join("notes.txt");
    std::fs::write(&mine, "mine").unwrap();
    let (success, stderr) = run(&["analyze", s(&trials), "--out", s(&out), "--fail-fast", "-q"]);
    assert!(!success);
    assert!(
        stderr.contains("b_broken.csv:") && stderr.contains("--fail-fast"),
        "{stderr}"
    );
    let left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["notes.txt"]);
    assert_eq!(std::fs::read_to_string(Path::new(&mine)).unwrap(), "mine");
}
