//! Fuzzing every reader with proptest: arbitrary bytes and text, and real or well-formed
//! files with random bytes overwritten, cut or inserted. A reader may refuse its input, but it
//! must never panic, hang or return non-finite numbers as data.
//!
//! CI runs 256 cases per reader; a long run: `HANDSTAND_FUZZ_CASES=100000 cargo test --release
//! -p handstand-io --test fuzz` (see docs/FUZZING.md for what such runs found).

use handstand_io::formats::keypoints::{
    parse_mediapipe_csv, parse_mediapipe_json, parse_openpose_frame,
};
use handstand_io::formats::{c3d, kinovea, trc};
use handstand_io::plan_toml::parse_plan;
use handstand_io::read::{preprocess, Format, ReadOptions};
use handstand_io::subject_toml::parse_subject;
use handstand_io::trial_csv::parse_trial_csv;
use proptest::prelude::*;
use shared_data::shared_data;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

#[path = "../../../tests/support/shared_data.rs"]
mod shared_data;

/// Read once, not once per case (and the skip said once).
static REAL_C3D_SEEDS: OnceLock<Vec<Vec<u8>>> = OnceLock::new();

fn cases() -> u32 {
    std::env::var("HANDSTAND_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

/// The real C3D files that seed the mutations: all four, or none without shared/.
fn real_c3d_seeds() -> Vec<Vec<u8>> {
    [
        "c3d/sample_01/Eb015vr.c3d",
        "c3d/sample_02/sgi_int.c3d",
        "c3d/sample_16/giant.c3d",
        "c3d/sample_16/golf.c3d",
    ]
    .iter()
    .map_while(|rel| shared_data(rel))
    .map(|p| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
    .collect()
}

fn example(name: &str) -> String {
    std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name),
    )
    .unwrap()
}

/// Overwrites, cuts or inserts bytes of `seed`.
fn mutate(seed: &[u8], edits: &[(usize, u8, u8)]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for &(at, value, kind) in edits {
        if b.is_empty() {
            break;
        }
        let i = at % b.len();
        match kind % 4 {
            0 | 1 => b[i] = value,
            2 => b.truncate(i),
            _ => b.insert(i, value),
        }
    }
    b
}

fn edits() -> impl Strategy<Value = Vec<(usize, u8, u8)>> {
    prop::collection::vec((any::<usize>(), any::<u8>(), any::<u8>()), 1..12)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn c3d_checked(bytes: &[u8]) {
    if let Ok(c) = c3d::parse(std::path::Path::new("t.c3d"), bytes) {
        assert!(c.rate_hz.is_finite() && c.rate_hz > 0.0);
        assert_eq!(c.coords.len(), c.valid.len());
        let _ = c3d::to_markers(std::path::Path::new("t.c3d"), &c, true, Some(1.0));
        let _ = c3d::to_markers(std::path::Path::new("t.c3d"), &c, false, None);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn c3d_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..3000)) {
        c3d_checked(&bytes);
    }

    #[test]
    fn c3d_mutated_real_files(which in 0usize..4, e in edits()) {
        let seeds = REAL_C3D_SEEDS.get_or_init(real_c3d_seeds);
        if seeds.len() < 4 {
            return Ok(());
        }
        let seed = &seeds[which];
        // Mutations concentrate on the header and parameter section, where structure lives.
        let e: Vec<_> = e.into_iter().map(|(at, v, k)| (at % 4096.min(seed.len()), v, k)).collect();
        c3d_checked(&mutate(seed, &e));
    }

    #[test]
    fn trc_text(s in ".{0,400}", e in edits()) {
        let seed = "PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n30\t30\t2\t1\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n1\t0\t1\t2\t3\n2\t0.03\t1\t2\t3\n";
        let _ = trc::parse(Path::new("f.trc"), &s, None);
        if let Ok(m) = trc::parse(Path::new("f.trc"), &text(&mutate(seed.as_bytes(), &e)), None) {
            prop_assert!(m.time_s.iter().all(|t| t.is_finite()));
        }
    }

    #[test]
    fn handstand_csv(s in ".{0,300}", e in edits()) {
        let path = Path::new("t.csv");
        let _ = parse_trial_csv(path, &s, Some(1.0), Some(30.0));
        let seed = example("subject3.csv");
        let seed = &seed[..seed.len().min(3000)];
        if let Ok(set) = parse_trial_csv(path, &text(&mutate(seed.as_bytes(), &e)), Some(1.0), None) {
            prop_assert!(set.time_s.iter().all(|t| t.is_finite()));
            if let Ok(t) = preprocess(path, Format::Csv, set, &ReadOptions::default()) {
                prop_assert!(t.trial.postures.iter().all(|p| p.joints().iter().all(|j| j.is_finite())));
            }
        }
    }

    #[test]
    fn kinovea_text(s in ".{0,300}", e in edits()) {
        let _ = kinovea::parse(Path::new("k.csv"), &s, Some(0.01));
        let seed = "\"Time (ms)\";\"A/0/X\";\"A/0/Y\"\n\"0\";\"1,5\";\"2\"\n\"40\";\"1,6\";\"2,1\"\n";
        let _ = kinovea::parse(Path::new("k.csv"), &text(&mutate(seed.as_bytes(), &e)), None);
    }

    #[test]
    fn keypoint_json_and_csv(s in ".{0,300}", e in edits()) {
        let _ = parse_openpose_frame(Path::new("k.json"), &s);
        let _ = parse_mediapipe_json(Path::new("m.json"), &s, Some(30.0), (640.0, 480.0), 0.5);
        let _ = parse_mediapipe_csv(Path::new("m.csv"), &s, Some(30.0), (640.0, 480.0), 0.5);
        let seed = "{\"people\":[{\"pose_keypoints_2d\":[1,2,0.9,3,4,0.8]}]}";
        let _ = parse_openpose_frame(Path::new("k.json"), &text(&mutate(seed.as_bytes(), &e)));
        let lm: Vec<String> = (0..33).map(|k| format!("{{\"x\":0.{k},\"y\":0.5,\"visibility\":0.9}}")).collect();
        let seed = format!("[[{}]]", lm.join(","));
        let _ = parse_mediapipe_json(Path::new("m.json"), &text(&mutate(seed.as_bytes(), &e)), Some(30.0), (640.0, 480.0), 0.5);
        let seed = "frame,landmark,x,y,visibility\n0,right_wrist,0.5,0.5,0.9\n1,16,0.5,0.6,0.9\n";
        let _ = parse_mediapipe_csv(Path::new("m.csv"), &text(&mutate(seed.as_bytes(), &e)), Some(30.0), (640.0, 480.0), 0.5);
    }

    #[test]
    fn subject_and_plan_toml(s in ".{0,300}", e in edits()) {
        let _ = parse_subject(Path::new("s.toml"), &s);
        let _ = parse_plan(Path::new("p.toml"), &s);
        let _ = parse_subject(Path::new("s.toml"), &text(&mutate(example("subject1.toml").as_bytes(), &e)));
        let _ = parse_plan(Path::new("p.toml"), &text(&mutate(example("plan.toml").as_bytes(), &e)));
    }
}
