//! Snapshots of the README's first command, `handstand analyze examples/subject1.csv
//! --subject examples/subject1.toml --out out`: what it prints and the summary.json it
//! writes, byte for byte (docs/OUTPUTS.md). The example presses are synthetic; when they are
//! regenerated, or a key or a line changes on purpose, accept the new snapshots with
//! `INSTA_UPDATE=always cargo test -p handstand-cli --test snapshots` and review the diff of
//! `tests/snapshots/*.snap`.

mod common;

use common::{repo, scratch, text};
use std::process::Command;

#[test]
fn the_readme_analysis_prints_and_writes_what_the_snapshots_hold() {
    let out = scratch("snapshot_subject1");
    // Run from the repository root so that the input is named as the README names it; the
    // output folder is a scratch one, named `out` in the snapshot as in the README.
    let o = Command::new(env!("CARGO_BIN_EXE_handstand"))
        .args([
            "analyze",
            "examples/subject1.csv",
            "--subject",
            "examples/subject1.toml",
            "--out",
            out.to_str().unwrap(),
        ])
        .current_dir(repo())
        .output()
        .expect("run handstand");
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stderr}");
    insta::assert_snapshot!(
        "analyze_subject1_stdout",
        stdout.replace(out.to_str().unwrap(), "out")
    );
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    insta::assert_snapshot!("analyze_subject1_summary_json", summary);
}
