//! Helpers for running the real `handstand` binary on real files.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn example(name: &str) -> PathBuf {
    repo().join("examples").join(name)
}

/// A fresh, empty folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn handstand(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_handstand"))
        .args(args)
        .output()
        .expect("run handstand")
}

pub fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Runs and expects success; returns stdout.
pub fn ok(args: &[&str]) -> String {
    let o = handstand(args);
    let (out, err) = text(&o);
    assert!(o.status.success(), "handstand {args:?} failed: {err}");
    out
}

pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(
        &std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    )
    .unwrap()
}

/// A summary.json of analyze, simulate or optimize, typed: reading it checks every key and
/// its type.
pub fn summary(path: &Path) -> handstand_io::summary::Summary {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The summary.json of `strength`, typed.
pub fn strength_summary(path: &Path) -> handstand_io::summary::StrengthSummary {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Reads a CSV into a header and rows of strings.
pub fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (
        header,
        lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect(),
    )
}

/// `handstand analyze examples/subjectN.csv --subject examples/subjectN.toml --out OUT EXTRA...`,
/// expecting success; returns stdout.
pub fn analyze_example(n: usize, out: &Path, extra: &[&str]) -> String {
    let (trial, subject) = (
        example(&format!("subject{n}.csv")),
        example(&format!("subject{n}.toml")),
    );
    let mut args = vec![
        "analyze",
        s(&trial),
        "--subject",
        s(&subject),
        "--out",
        s(out),
    ];
    args.extend_from_slice(extra);
    ok(&args)
}

/// Runs and expects exit status 1 (a clear error, not a panic); returns stdout and stderr.
pub fn fails(args: &[&str]) -> String {
    let o = handstand(args);
    let (out, err) = text(&o);
    assert_eq!(
        o.status.code(),
        Some(1),
        "handstand {args:?} should fail: {out}{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    out + &err
}

/// A capacity file with constant capacities (shoulder flexion, extension, hip flexion,
/// extension, N m) in `dir`.
pub fn capacity_file(dir: &Path, nm: [f64; 4]) -> PathBuf {
    let p = dir.join("capacity.toml");
    std::fs::write(
        &p,
        format!(
            "[shoulder]\nflexion_Nm = {}\nextension_Nm = {}\n[hip]\nflexion_Nm = {}\nextension_Nm = {}\n",
            nm[0], nm[1], nm[2], nm[3]
        ),
    )
    .unwrap();
    p
}

/// `handstand strength examples/subjectN.csv --subject ... --capacity CAP --out OUT EXTRA...`,
/// expecting success; returns stdout.
pub fn strength_example(n: usize, capacity: &Path, out: &Path, extra: &[&str]) -> String {
    let (trial, subject) = (
        example(&format!("subject{n}.csv")),
        example(&format!("subject{n}.toml")),
    );
    let mut args = vec![
        "strength",
        s(&trial),
        "--subject",
        s(&subject),
        "--capacity",
        s(capacity),
        "--out",
        s(out),
    ];
    args.extend_from_slice(extra);
    ok(&args)
}

/// subject2's press, the example the readers' tests write in other formats: time and the
/// four joints (wrist, shoulder, hip, ankle), metres, in the sagittal plane.
pub fn press() -> (Vec<f64>, Vec<[(f64, f64); 4]>) {
    let (_, rows) = csv(&example("subject2.csv"));
    let v: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| r.iter().map(|c| c.parse().unwrap()).collect())
        .collect();
    (
        v.iter().map(|r| r[0]).collect(),
        v.iter()
            .map(|r| [(r[1], r[2]), (r[3], r[4]), (r[5], r[6]), (r[7], r[8])])
            .collect(),
    )
}
