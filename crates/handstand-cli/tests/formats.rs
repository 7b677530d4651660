//! `handstand analyze` on the files people have: C3D (a real giant swing), TRC (OpenSim and
//! Sports2D), OpenPose, MediaPipe and Kinovea. The non-C3D files are written here from a
//! shipped example press following each format's documentation, so every reader must give
//! the same analysis as the CSV.

mod common;
#[path = "../../../tests/support/shared_data.rs"]
mod shared_data;
use common::*;
use handstand_io::summary::Summary;
use std::path::{Path, PathBuf};

/// The c3d.org giant swing, None (said on the terminal) without shared/ beside the clone.
fn giant() -> Option<PathBuf> {
    shared_data::shared_data("c3d/sample_16/giant.c3d")
}

fn summary_of(args: &[&str], name: &str) -> Summary {
    let out = scratch(name);
    let subject = example("subject2.toml");
    let mut a = vec!["analyze"];
    a.extend_from_slice(args);
    a.extend(["--subject", s(&subject), "--out", s(&out), "-q"]);
    ok(&a);
    summary(&out.join("summary.json"))
}

/// subject2 analysed from its CSV, once for all the tests here (which run in parallel and
/// would otherwise replace one another's reference folder while reading it).
fn reference() -> Summary {
    static REFERENCE: std::sync::OnceLock<Summary> = std::sync::OnceLock::new();
    REFERENCE
        .get_or_init(|| summary_of(&[s(&example("subject2.csv"))], "formats_reference"))
        .clone()
}

/// The same press from another reader agrees with the CSV: phases to a frame, peak torque
/// and table values to the precision the format carries.
fn agrees(got: &Summary, tolerance_pct: f64) {
    let want = reference();
    assert_eq!(got.phases, want.phases, "phases");
    let (a, b) = (
        got.peak_shoulder_pct_planche,
        want.peak_shoulder_pct_planche,
    );
    assert!((a - b).abs() <= tolerance_pct, "peak {a} vs {b}");
    let (g, w) = (&got.table1, &want.table1);
    for (e, a, b) in [
        ("ip", &g.ip, &w.ip),
        ("ghjf", &g.ghjf, &w.ghjf),
        ("fp", &g.fp, &w.fp),
    ] {
        let (a, b) = (
            a.as_ref().unwrap().hip_angle_deg,
            b.as_ref().unwrap().hip_angle_deg,
        );
        assert!((a - b).abs() < 0.1, "{e} hip {a} vs {b}");
    }
}

const NAMES: [&str; 4] = ["RWrist", "RShoulder", "RHip", "RAnkle"];

#[test]
fn opensim_trc_in_millimetres_in_3d() {
    let (t, p) = press();
    let dir = scratch("fmt_trc");
    // OpenSim convention: X forward, Y up, Z lateral; millimetres; a lateral offset in Z.
    let mut text = format!("PathFileType\t4\t(X/Y/Z)\tpress.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n32\t32\t{n}\t4\tmm\t32\t1\t{n}\nFrame#\tTime\t", n = t.len());
    text.push_str(&NAMES.iter().map(|n| format!("{n}\t\t")).collect::<String>());
    text.push_str("\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\tX4\tY4\tZ4\n\n");
    for (k, (tk, j)) in t.iter().zip(&p).enumerate() {
        text.push_str(&format!("{}\t{tk}", k + 1));
        for (x, y) in j {
            text.push_str(&format!(
                "\t{}\t{}\t{}",
                x * 1000.0,
                y * 1000.0,
                150.0 + 0.5 * (k % 3) as f64
            ));
        }
        text.push('\n');
    }
    let f = dir.join("press.trc");
    std::fs::write(&f, text).unwrap();
    let got = summary_of(&[s(&f)], "fmt_trc_out");
    agrees(&got, 0.01);
    assert!(
        got.input_notes
            .iter()
            .any(|n| n.contains("plane chosen automatically: x-y")),
        "{:?}",
        got.input_notes
    );
}

/// Pixel coordinates: 500 px per metre, origin at (900, 1000) px, y down.
fn to_px((x, y): (f64, f64)) -> (f64, f64) {
    (900.0 + 500.0 * x, 1000.0 - 500.0 * y)
}

#[test]
fn sports2d_pixel_trc() {
    let (t, p) = press();
    let dir = scratch("fmt_sports2d");
    // Sports2D: Units=m in a pixel file, OrigDataStartFrame=0, no blank line, trailing tabs.
    let mut text = format!("PathFileType\t4\t(X/Y/Z)\tclip_px.trc\t\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\t\n32\t32\t{n}\t4\tm\t32\t0\t{n}\t\nFrame#\tTime\t", n = t.len());
    text.push_str(
        &NAMES
            .iter()
            .map(|n| format!("{n}\t\t\t"))
            .collect::<String>(),
    );
    text.push_str("\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\tX4\tY4\tZ4\t\n");
    for (k, (tk, j)) in t.iter().zip(&p).enumerate() {
        text.push_str(&format!("{k}\t{tk}"));
        for q in j {
            let (x, y) = to_px(*q);
            text.push_str(&format!("\t{x}\t{y}\t0"));
        }
        text.push_str("\t\n");
    }
    let f = dir.join("clip_px.trc");
    std::fs::write(&f, &text).unwrap();
    agrees(
        &summary_of(&[s(&f), "--scale", "0.002"], "fmt_sports2d_out"),
        0.01,
    );
    // Without a calibration, pixels are refused, not misread as metres.
    let t = fails(&[
        "analyze",
        s(&f),
        "-s",
        s(&example("subject2.toml")),
        "-o",
        s(&dir.join("x")),
    ]);
    assert!(t.contains("calibration"), "{t}");
    // The same file under another name says Units=m but spans hundreds of "metres".
    let g = dir.join("clip.trc");
    std::fs::write(&g, &text).unwrap();
    let t = fails(&[
        "analyze",
        s(&g),
        "-s",
        s(&example("subject2.toml")),
        "-o",
        s(&dir.join("y")),
    ]);
    assert!(t.contains("looks like a pixel file"), "{t}");
}

#[test]
fn openpose_folder() {
    let (_, p) = press();
    let dir = scratch("fmt_openpose");
    let idx = [4, 2, 9, 11]; // BODY_25: RWrist, RShoulder, RHip, RAnkle
    for (k, j) in p.iter().enumerate() {
        let mut kp = vec![0.0; 75];
        for (q, &i) in j.iter().zip(&idx) {
            let (x, y) = to_px(*q);
            kp[3 * i] = x;
            kp[3 * i + 1] = y;
            kp[3 * i + 2] = 0.9;
        }
        let body: Vec<String> = kp.iter().map(|v| v.to_string()).collect();
        std::fs::write(dir.join(format!("press_{k:012}_keypoints.json")), format!("{{\"version\":1.3,\"people\":[{{\"person_id\":[-1],\"pose_keypoints_2d\":[{}]}}]}}", body.join(","))).unwrap();
    }
    agrees(
        &summary_of(
            &[s(&dir), "--fps", "32", "--scale", "0.002"],
            "fmt_openpose_out",
        ),
        0.01,
    );
}

/// subject2's press as an OpenPose folder with both sides, the left 30 px behind and 6 px
/// above the right; in `swapped` frames the tool exchanged left and right.
fn openpose_both_sides(name: &str, swapped: std::ops::Range<usize>) -> PathBuf {
    let (_, p) = press();
    let dir = scratch(name);
    let right = [4, 2, 9, 11]; // BODY_25: RWrist, RShoulder, RHip, RAnkle
    let left = [7, 5, 12, 14]; // LWrist, LShoulder, LHip, LAnkle
    for (k, j) in p.iter().enumerate() {
        let mut kp = vec![0.0; 75];
        let (r, l) = if swapped.contains(&k) {
            (left, right)
        } else {
            (right, left)
        };
        for (q, (&ri, &li)) in j.iter().zip(r.iter().zip(&l)) {
            let (x, y) = to_px(*q);
            for (i, dx, dy) in [(ri, 0.0, 0.0), (li, -30.0, -6.0)] {
                kp[3 * i] = x + dx;
                kp[3 * i + 1] = y + dy;
                kp[3 * i + 2] = 0.9;
            }
        }
        let body: Vec<String> = kp.iter().map(|v| v.to_string()).collect();
        std::fs::write(dir.join(format!("press_{k:012}_keypoints.json")), format!("{{\"version\":1.3,\"people\":[{{\"person_id\":[-1],\"pose_keypoints_2d\":[{}]}}]}}", body.join(","))).unwrap();
    }
    dir
}

#[test]
fn left_and_right_swapped_by_the_pose_tool_are_swapped_back() {
    let clean = openpose_both_sides("fmt_openpose_clean", 0..0);
    let swapped = openpose_both_sides("fmt_openpose_swapped", 60..65);
    let args = ["--fps", "32", "--scale", "0.002"];
    let want = summary_of(&[&[s(&clean)][..], &args].concat(), "fmt_swap_clean_out");
    let got = summary_of(&[&[s(&swapped)][..], &args].concat(), "fmt_swap_out");
    assert_eq!(got.phases, want.phases);
    assert_eq!(
        got.peak_shoulder_pct_planche,
        want.peak_shoulder_pct_planche
    );
    for pair in [
        "RWrist / LWrist",
        "RShoulder / LShoulder",
        "RHip / LHip",
        "RAnkle / LAnkle",
    ] {
        let note =
            format!("{pair}: left and right swapped back in 5 frame(s) (frame 60 to frame 64)");
        assert!(
            got.input_notes.iter().any(|n| n.starts_with(&note)),
            "{note}: {:?}",
            got.input_notes
        );
    }
    assert!(!want.input_notes.iter().any(|n| n.contains("swapped back")));
}

#[test]
fn mediapipe_csv_normalized() {
    let (t, p) = press();
    let dir = scratch("fmt_mediapipe");
    let (w, h) = (1920.0, 1080.0);
    let idx = [16, 12, 24, 28]; // right wrist, shoulder, hip, ankle
    let mut text = String::from("timestamp_ms");
    for k in idx {
        let n = ["right_wrist", "right_shoulder", "right_hip", "right_ankle"]
            [idx.iter().position(|&i| i == k).unwrap()];
        text.push_str(&format!(",{n}_x,{n}_y,{n}_z,{n}_visibility"));
    }
    for (tk, j) in t.iter().zip(&p) {
        text.push_str(&format!("\n{}", tk * 1000.0));
        for q in j {
            let (x, y) = to_px(*q);
            text.push_str(&format!(",{},{},0,0.98", x / w, y / h));
        }
    }
    let f = dir.join("landmarks.csv");
    std::fs::write(&f, text).unwrap();
    agrees(
        &summary_of(
            &[s(&f), "--image-size", "1920x1080", "--scale", "0.002"],
            "fmt_mediapipe_out",
        ),
        0.01,
    );
    let t = fails(&[
        "analyze",
        s(&f),
        "-s",
        s(&example("subject2.toml")),
        "-o",
        s(&dir.join("x")),
    ]);
    assert!(t.contains("--image-size"), "{t}");
}

#[test]
fn kinovea_export_with_decimal_commas() {
    let got = kinovea_summary(NAMES, "fmt_kinovea");
    agrees(&got, 0.01);
}

#[test]
fn kinovea_export_with_unsided_names_is_the_one_side_there_is() {
    let got = kinovea_summary(["Wrist", "Shoulder", "Hip", "Ankle"], "fmt_kinovea_unsided");
    agrees(&got, 0.01);
    assert!(
        got.input_notes.contains(
            &"shoulder: marker 'Shoulder' names no side; taken as the one side there is"
                .to_string()
        ),
        "{:?}",
        got.input_notes
    );
}

/// subject2's press written as Kinovea writes it (centimetres, milliseconds, decimal commas,
/// `;`), its markers named `names`, and analysed.
fn kinovea_summary(names: [&str; 4], name: &str) -> Summary {
    let (t, p) = press();
    let dir = scratch(name);
    let mut text = String::from("\"Time (ms)\"");
    for n in names {
        text.push_str(&format!(";\"{n}/0/X\";\"{n}/0/Y\""));
    }
    for (tk, j) in t.iter().zip(&p) {
        text.push_str(&format!(
            "\n\"{}\"",
            (tk * 1000.0).to_string().replace('.', ",")
        ));
        for (x, y) in j {
            text.push_str(&format!(
                ";\"{}\";\"{}\"",
                (x * 100.0).to_string().replace('.', ","),
                (y * 100.0).to_string().replace('.', ",")
            ));
        }
    }
    let f = dir.join("kinovea.csv");
    std::fs::write(&f, text).unwrap();
    summary_of(&[s(&f), "--units", "cm"], &format!("{name}_out"))
}

#[test]
fn unknown_marker_names_and_broken_files() {
    let dir = scratch("fmt_broken");
    let subject = example("subject2.toml");
    let fails_on = |file: &Path, extra: &[&str]| {
        let mut args = vec!["analyze", s(file), "-s", s(&subject), "-o", s(&dir)];
        args.extend_from_slice(extra);
        fails(&args)
    };
    // The real file's faults need shared/; the written ones below run everywhere.
    if let Some(giant) = giant() {
        let t = fails_on(
            &giant,
            &["--trust-invalid", "--units", "m", "--markers", "wrist=Nope"],
        );
        assert!(
            t.contains("no marker matches 'Nope' for the wrist") && t.contains("Schulter li"),
            "{t}"
        );
        let bytes = std::fs::read(&giant).unwrap();
        let cut = dir.join("cut.c3d");
        std::fs::write(&cut, &bytes[..bytes.len() / 3]).unwrap();
        let t = fails_on(&cut, &[]);
        assert!(
            t.contains("cut.c3d: byte offset") && t.contains("truncated"),
            "{t}"
        );
    }
    let bad = dir.join("bad.trc");
    std::fs::write(&bad, "PathFileType\t4\nDataRate\tUnits\n30\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\tx\n").unwrap();
    let t = fails_on(&bad, &[]);
    assert!(
        t.contains("bad.trc:6: value 5 ('x') is not a number"),
        "{t}"
    );
    let k = dir.join("k.csv");
    std::fs::write(&k, "\"Time\";\"A/0/X\";\"A/0/Y\"\n0;1;2;3;4\n").unwrap();
    let t = fails_on(&k, &["--format", "kinovea"]);
    assert!(
        t.contains("k.csv:2:") && t.contains("wrong separator"),
        "{t}"
    );
    let j = dir.join("m.json");
    std::fs::write(&j, "[{\"landmarks\": [1, 2]}]").unwrap();
    let t = fails_on(&j, &["--image-size", "640x480"]);
    assert!(
        t.contains("m.json: frame 0: 2 landmarks, MediaPipe Pose has 33"),
        "{t}"
    );
}

/// Body weights of the bar force at each frame, and the CM height.
fn bar_force(out: &Path) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (h, rows) = csv(&out.join("timeseries.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let (t, fx, fy, y) = (
        col("time_s"),
        col("F_wrist_x_N"),
        col("F_wrist_y_N"),
        col("cm_y_m"),
    );
    let weight = 70.0 * 9.81;
    let v = |r: &Vec<String>, c: usize| r[c].parse::<f64>().unwrap();
    (
        rows.iter().map(|r| v(r, t)).collect(),
        rows.iter()
            .map(|r| v(r, fx).hypot(v(r, fy)) / weight)
            .collect(),
        rows.iter().map(|r| v(r, y)).collect(),
    )
}

#[test]
fn real_giant_swing_end_to_end() {
    let Some(giant) = giant() else {
        return;
    };
    let out = scratch("giant_swing");
    let subj = out.join("gymnast.toml");
    std::fs::write(
        &subj,
        "name = \"giant swing gymnast (70 kg assumed)\"\nmass_kg = 70\n",
    )
    .unwrap();
    // Without --trust-invalid the SIMI file has no valid point; without --units no unit.
    let t = fails(&[
        "analyze",
        s(&giant),
        "-s",
        s(&subj),
        "-o",
        s(&out),
        "--units",
        "m",
    ]);
    assert!(t.contains("--trust-invalid"), "{t}");
    ok(&[
        "analyze",
        s(&giant),
        "-s",
        s(&subj),
        "-o",
        s(&out),
        "--trust-invalid",
        "--side",
        "left",
        "--units",
        "m",
        "--cutoff",
        "6",
        "-q",
    ]);
    let sm = summary(&out.join("summary.json"));
    assert!(
        sm.input_notes.iter().any(|n| n.contains("x-z")),
        "the swing is in the x-z plane"
    );
    let (t, f, y) = bar_force(&out);
    // Bottoms of the swing: lowest CM, below the bar, one per revolution.
    let bottoms: Vec<usize> = (1..y.len() - 1)
        .filter(|&k| y[k] < y[k - 1] && y[k] <= y[k + 1] && y[k] < -0.6)
        .collect();
    assert_eq!(bottoms.len(), 3, "three revolutions: {bottoms:?}");
    for &b in &bottoms {
        let window: Vec<usize> = (0..t.len())
            .filter(|&k| (t[k] - t[b]).abs() <= 0.5)
            .collect();
        let peak = *window
            .iter()
            .max_by(|&&a, &&c| f[a].total_cmp(&f[c]))
            .unwrap();
        // A rigid body swinging down from a handstand reaches 5 body weights at the bottom;
        // a real giant swing somewhat less. The peak comes at or just after the bottom.
        assert!(
            f[peak] > 3.0 && f[peak] < 5.0,
            "bottom at {} s: peak {} BW",
            t[b],
            f[peak]
        );
        assert!(
            (t[peak] - t[b]).abs() <= 0.3,
            "peak at {} s, bottom at {} s",
            t[peak],
            t[b]
        );
    }
    let max = f.iter().cloned().fold(0.0, f64::max);
    assert!(
        bottoms.iter().any(|&b| (f[b] - max).abs() < 1.0),
        "the largest force is near a bottom"
    );
}

#[test]
fn many_trials_at_once_with_a_table() {
    let out = scratch("batch");
    ok(&[
        "analyze",
        s(&repo().join("examples")),
        "--out",
        s(&out),
        "-q",
    ]);
    let (h, rows) = csv(&out.join("trials.csv"));
    assert_eq!(rows.len(), 5);
    assert!(
        h.contains(&"peak_shoulder_pct_planche".to_string())
            && h.contains(&"ghjf_hip_angle_deg".to_string())
    );
    for (n, r) in rows.iter().enumerate() {
        assert_eq!(r[1], format!("subject{}", n + 1));
        let s = summary(&out.join(&r[1]).join("summary.json"));
        let c = h.iter().position(|x| x == "total_time_s").unwrap();
        assert_eq!(r[c].parse::<f64>().ok(), s.table2.total_time_s);
        assert_eq!(
            s.subject.unwrap(),
            format!("subject{} (synthetic)", n + 1),
            "each trial's own subject file"
        );
    }
}

#[test]
fn opensim_outputs_are_written() {
    let out = scratch("opensim_files");
    analyze_example(1, &out, &["--sto", "--trc", "-q"]);
    let angles = std::fs::read_to_string(out.join("angles.sto")).unwrap();
    assert!(
        angles.contains("inDegrees=yes")
            && angles.contains("endheader\ntime\twrist_angle\tshoulder_angle")
    );
    let loads = std::fs::read_to_string(out.join("loads.sto")).unwrap();
    assert!(loads.contains("shoulder_flexion_moment") && loads.contains("hip_ty_force"));
    let trc = std::fs::read_to_string(out.join("markers.trc")).unwrap();
    assert!(trc.starts_with("PathFileType\t4\t(X/Y/Z)"));
    // The TRC reads back through our own reader to the filtered coordinates.
    let back = handstand_io::formats::trc::parse(&out.join("markers.trc"), &trc, None).unwrap();
    let (_, rows) = csv(&out.join("timeseries.csv"));
    // timeseries.csv carries 6 decimals (1 µm), the TRC full precision.
    let x: f64 = rows[10][3].parse().unwrap();
    assert!((back.points[1][10][0] - x).abs() <= 0.5e-6 + 1e-12);
    // And `analyze` takes it back without --markers: its unsided names are the one side.
    let again = scratch("opensim_files_again");
    let (trc_file, subject) = (out.join("markers.trc"), example("subject1.toml"));
    let args = [
        "analyze",
        s(&trc_file),
        "--subject",
        s(&subject),
        "--cutoff",
        "none",
        "--out",
        s(&again),
        "-q",
    ];
    ok(&args);
    let (first, second) = (
        summary(&out.join("summary.json")),
        summary(&again.join("summary.json")),
    );
    assert_eq!(first.phases, second.phases);
    assert!(
        (first.peak_shoulder_pct_planche - second.peak_shoulder_pct_planche).abs() < 0.01,
        "{} vs {}",
        first.peak_shoulder_pct_planche,
        second.peak_shoulder_pct_planche
    );
}

#[test]
fn a_folder_of_mediapipe_json_files_is_a_folder_of_trials() {
    // MediaPipe JSON holds a whole trial per file; OpenPose JSON one frame per file. A folder
    // of the first is a batch, each file its own trial (and its own subject file beside it).
    let (t, p) = press();
    let dir = scratch("fmt_mediapipe_json_folder");
    let (w, h) = (1920.0, 1080.0);
    let frames: Vec<String> = t
        .iter()
        .zip(&p)
        .map(|(tk, j)| {
            // 33 landmarks, unseen but for the right wrist, shoulder, hip and ankle.
            let mut lms = vec![String::from("{\"x\":0,\"y\":0,\"visibility\":0}"); 33];
            for (q, k) in j.iter().zip([16, 12, 24, 28]) {
                let (x, y) = to_px(*q);
                lms[k] = format!("{{\"x\":{},\"y\":{},\"visibility\":0.98}}", x / w, y / h);
            }
            format!(
                "{{\"timestamp_ms\":{},\"landmarks\":[{}]}}",
                tk * 1000.0,
                lms.join(",")
            )
        })
        .collect();
    for name in ["take1", "take2"] {
        std::fs::write(
            dir.join(format!("{name}.json")),
            format!("[{}]", frames.join(",")),
        )
        .unwrap();
        std::fs::copy(example("subject2.toml"), dir.join(format!("{name}.toml"))).unwrap();
    }
    let out = scratch("fmt_mediapipe_json_folder_out");
    ok(&[
        "analyze",
        s(&dir),
        "--image-size",
        "1920x1080",
        "--scale",
        "0.002",
        "--out",
        s(&out),
        "-q",
    ]);
    let (_, rows) = csv(&out.join("trials.csv"));
    assert_eq!(
        rows.iter().map(|r| r[1].as_str()).collect::<Vec<_>>(),
        ["take1", "take2"]
    );
    for name in ["take1", "take2"] {
        agrees(&summary(&out.join(name).join("summary.json")), 0.01);
    }
}
