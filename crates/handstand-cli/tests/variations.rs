//! `--variation bent-arm` (docs/VARIATIONS.md) on the real binary: the SYNTHETIC bent-arm
//! example analysed on four links, the elbow read from every format that has it, and what is
//! refused.

mod common;
use common::*;
use std::path::{Path, PathBuf};

const BENT: &str = "bent-arm/press.csv";
const BENT_SUBJECT: &str = "bent-arm/press.toml";

/// Analyses `trial` (with `extra` options) into `out`; the summary and the timeseries.
fn analyze(
    trial: &Path,
    extra: &[&str],
    out: &Path,
) -> (serde_json::Value, Vec<String>, Vec<Vec<String>>) {
    let subject = example(BENT_SUBJECT);
    let mut args = vec![
        "analyze",
        s(trial),
        "--subject",
        s(&subject),
        "--out",
        s(out),
        "-q",
    ];
    args.extend_from_slice(extra);
    ok(&args);
    let (header, rows) = csv(&out.join("timeseries.csv"));
    (json(&out.join("summary.json")), header, rows)
}

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let c = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter()
        .map(|r| r[c].parse().unwrap_or(f64::NAN))
        .collect()
}

/// The bent-arm example's joints as read from its CSV: times and, per frame, the wrist,
/// elbow, shoulder, hip and ankle, m.
fn bent_press() -> (Vec<f64>, Vec<[(f64, f64); 5]>) {
    let (header, rows) = csv(&example(BENT));
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    let joints = ["wrist", "elbow", "shoulder", "hip", "ankle"];
    let t = rows
        .iter()
        .map(|r| r[at("time")].parse().unwrap())
        .collect();
    let p = rows
        .iter()
        .map(|r| {
            joints.map(|j| {
                (
                    r[at(&format!("{j}_x"))].parse().unwrap(),
                    r[at(&format!("{j}_y"))].parse().unwrap(),
                )
            })
        })
        .collect();
    (t, p)
}

fn reference() -> serde_json::Value {
    static REFERENCE: std::sync::OnceLock<serde_json::Value> = std::sync::OnceLock::new();
    REFERENCE
        .get_or_init(|| {
            let out = scratch("var_reference");
            analyze(&example(BENT), &["--variation", "bent-arm"], &out).0
        })
        .clone()
}

#[test]
fn the_bent_arm_example_is_analysed_on_four_links() {
    let out = scratch("var_bent");
    let (sum, header, rows) = analyze(&example(BENT), &["--variation", "bent-arm"], &out);
    assert_eq!(sum["variation"], "bent-arm");
    assert_eq!(sum["synthetic"], true);
    let segments: Vec<&String> = sum["segments"].as_object().unwrap().keys().collect();
    assert_eq!(segments, ["forearms", "legs", "trunk", "upper_arms"]);
    for link in ["forearms", "upper_arms", "trunk", "legs"] {
        for key in [
            "com_m",
            "inertia_kgm2",
            "length_m",
            "mass_kg",
            "measured_length_m",
        ] {
            assert!(
                sum["segments"][link][key].as_f64().unwrap() > 0.0,
                "{link}.{key}"
            );
        }
    }
    // The forearms and upper arms weigh what Dempster's arms do (0.05 of 68 kg, both arms).
    let arms = sum["segments"]["forearms"]["mass_kg"].as_f64().unwrap()
        + sum["segments"]["upper_arms"]["mass_kg"].as_f64().unwrap();
    assert!((arms - 0.1 * 68.0).abs() < 0.01, "{arms}");
    // The example bends the elbows to 110 deg at GHJF and is straight at IP and FP.
    let t1 = &sum["table1"];
    let elbow = |e: &str| t1[e]["elbow_angle_deg"].as_f64().unwrap();
    assert!((elbow("ghjf") - 110.0).abs() < 2.0, "{}", elbow("ghjf"));
    assert!((elbow("ip") - 180.0).abs() < 2.0 && (elbow("fp") - 180.0).abs() < 2.0);
    let e = &sum["elbow"];
    let most = e["greatest_flexion"]["elbow_angle_deg"].as_f64().unwrap();
    assert!((105.0..112.0).contains(&most), "{most}");
    // Bent behind the arm's line, the elbow holds the body in front of it: extensor torque.
    assert!(e["peak_torque_Nm"].as_f64().unwrap() > 50.0, "{e}");
    assert!(e["planche_torque_Nm"].as_f64().unwrap() < -300.0, "{e}");
    assert!(sum["phases"]["ghjf"].is_object() && sum["phases"]["fp"].is_object());
    // The columns of docs/VARIATIONS.md, beside the others.
    for name in [
        "elbow_x_m",
        "theta4_deg",
        "elbow_angle_deg",
        "omega4_rad_s",
        "alpha4_rad_s2",
        "F_elbow_x_N",
        "F_elbow_y_N",
        "T_elbow_Nm",
        "T_elbow_pct_planche",
        "T_shoulder_Nm",
        "shoulder_angle_deg",
        "hip_angle_deg",
        "cm_x_m",
        "phase",
    ] {
        assert!(header.iter().any(|h| h == name), "{name} in {header:?}");
    }
    let q = column(&header, &rows, "elbow_angle_deg");
    assert!((q[0] - 180.0).abs() < 3.0, "{}", q[0]);
    let least = q.iter().copied().fold(f64::INFINITY, f64::min);
    assert!((least - most).abs() < 1e-3, "{least} {most}");
    // The elbow's torque over its planche torque, as the column says.
    let (t, pct) = (
        column(&header, &rows, "T_elbow_Nm"),
        column(&header, &rows, "T_elbow_pct_planche"),
    );
    let planche = e["planche_torque_Nm"].as_f64().unwrap();
    for k in (0..t.len()).step_by(17) {
        assert!((pct[k] - 100.0 * t[k] / planche).abs() < 1e-3 * (1.0 + pct[k].abs()));
    }
}

#[test]
fn the_shoulder_and_hip_loads_do_not_depend_on_how_the_arms_are_split() {
    // The pike press reads the same file's wrist, shoulder, hip and ankle: its arms are the
    // wrist-shoulder chord (it warns that they stretch), but the shoulder and the hip hold
    // the same trunk and legs in the same motion.
    let bent = scratch("var_split_bent");
    let pike = scratch("var_split_pike");
    let (_, hb, rb) = analyze(&example(BENT), &["--variation", "bent-arm"], &bent);
    let (sp, hp, rp) = analyze(&example(BENT), &[], &pike);
    assert!(sp["variation"].is_null());
    assert!(
        sp["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("arms length")),
        "{}",
        sp["warnings"]
    );
    for name in ["T_shoulder_Nm", "F_shoulder_x_N", "T_hip_Nm", "F_hip_y_N"] {
        let (b, p) = (column(&hb, &rb, name), column(&hp, &rp, name));
        for (x, y) in b.iter().zip(&p) {
            assert!(
                (x - y).abs() <= 2e-6 * (1.0 + y.abs()),
                "{name}: {x} vs {y}"
            );
        }
    }
    let (b, p) = (
        column(&hb, &rb, "T_wrist_Nm"),
        column(&hp, &rp, "T_wrist_Nm"),
    );
    assert!(
        b.iter().zip(&p).any(|(x, y)| (x - y).abs() > 1.0),
        "the wrist feels the bend"
    );
}

/// Pixel coordinates: 500 px per metre, origin at (900, 1000) px, y down.
fn to_px((x, y): (f64, f64)) -> (f64, f64) {
    (900.0 + 500.0 * x, 1000.0 - 500.0 * y)
}

/// The elbow found in another format agrees with the CSV's: phases to a frame, the elbow
/// angles of Table 1 and the elbow's peak torque to what the format's precision allows.
fn agrees(got: &serde_json::Value, degrees: f64, torque_pct: f64) {
    let want = reference();
    assert_eq!(got["phases"], want["phases"], "phases");
    for e in ["ip", "ghjf", "fp"] {
        let (a, b) = (
            got["table1"][e]["elbow_angle_deg"].as_f64().unwrap(),
            want["table1"][e]["elbow_angle_deg"].as_f64().unwrap(),
        );
        assert!((a - b).abs() < degrees, "{e}: {a} vs {b}");
    }
    let (a, b) = (
        got["elbow"]["peak_torque_Nm"].as_f64().unwrap(),
        want["elbow"]["peak_torque_Nm"].as_f64().unwrap(),
    );
    assert!((a - b).abs() <= torque_pct / 100.0 * b.abs(), "{a} vs {b}");
}

#[test]
fn a_trc_elbow_marker_in_millimetres_in_3d() {
    let (t, p) = bent_press();
    let dir = scratch("var_trc");
    let names = ["RWrist", "RElbow", "RShoulder", "RHip", "RAnkle"];
    let mut text = format!("PathFileType\t4\t(X/Y/Z)\tpress.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n32\t32\t{n}\t5\tmm\t32\t1\t{n}\nFrame#\tTime\t", n = t.len());
    text.push_str(&names.iter().map(|n| format!("{n}\t\t")).collect::<String>());
    text.push_str("\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\tX4\tY4\tZ4\tX5\tY5\tZ5\n\n");
    for (k, (tk, j)) in t.iter().zip(&p).enumerate() {
        text.push_str(&format!("{}\t{tk}", k + 1));
        for (x, y) in j {
            text.push_str(&format!("\t{}\t{}\t{}", x * 1000.0, y * 1000.0, 150.0));
        }
        text.push('\n');
    }
    let f = dir.join("press.trc");
    std::fs::write(&f, text).unwrap();
    let (got, _, _) = analyze(&f, &["--variation", "bent-arm"], &dir.join("out"));
    agrees(&got, 0.01, 0.01);
    let notes = got["input_notes"].to_string();
    assert!(notes.contains("markers: elbow = RElbow"), "{notes}");
}

#[test]
fn openpose_elbows_and_a_named_elbow_column() {
    let (t, p) = bent_press();
    // OpenPose BODY_25: RWrist 4, RElbow 3, RShoulder 2, RHip 9, RAnkle 11.
    let dir = scratch("var_openpose");
    let idx = [4, 3, 2, 9, 11];
    for (k, j) in p.iter().enumerate() {
        let mut kp = vec![0.0; 75];
        for (q, &i) in j.iter().zip(&idx) {
            let (x, y) = to_px(*q);
            kp[3 * i] = x;
            kp[3 * i + 1] = y;
            kp[3 * i + 2] = 0.9;
        }
        let body: Vec<String> = kp.iter().map(|v| v.to_string()).collect();
        std::fs::write(
            dir.join(format!("press_{k:012}_keypoints.json")),
            format!("{{\"version\":1.3,\"people\":[{{\"person_id\":[-1],\"pose_keypoints_2d\":[{}]}}]}}", body.join(",")),
        )
        .unwrap();
    }
    let out = scratch("var_openpose_out");
    let (got, _, _) = analyze(
        &dir,
        &["--variation", "bent-arm", "--fps", "32", "--scale", "0.002"],
        &out,
    );
    agrees(&got, 0.05, 0.5);
    // A handstand CSV whose elbow column has another name: --markers elbow=NAME.
    let (header, rows) = csv(&example(BENT));
    let renamed = scratch("var_renamed").join("press.csv");
    let mut text = header
        .join(",")
        .replace("elbow_x,elbow_y", "olecranon_x,olecranon_y")
        + "\n";
    for (r, _) in rows.iter().zip(&t) {
        text.push_str(&(r.join(",") + "\n"));
    }
    std::fs::write(&renamed, text).unwrap();
    let (got, _, _) = analyze(
        &renamed,
        &["--variation", "bent-arm", "--markers", "elbow=olecranon"],
        &scratch("var_renamed_out"),
    );
    agrees(&got, 1e-9, 1e-9);
}

#[test]
fn what_the_bent_arm_press_cannot_do_is_refused() {
    let dir = scratch("var_refused");
    let out = |n: &str| dir.join(n);
    // A trial without an elbow: the reader names what it has.
    let e = fails(&[
        "analyze",
        s(&example("subject1.csv")),
        "--subject",
        s(&example("subject1.toml")),
        "--variation",
        "bent-arm",
        "--out",
        s(&out("a")),
    ]);
    assert!(e.contains("subject1.csv") && e.contains("elbow"), "{e}");
    assert!(!out("a").exists());
    // An elbow marker for a chain without one.
    let e = fails(&[
        "analyze",
        s(&example(BENT)),
        "--subject",
        s(&example(BENT_SUBJECT)),
        "--markers",
        "elbow=elbow",
        "--out",
        s(&out("b")),
    ]);
    assert!(e.contains("--variation bent-arm"), "{e}");
    // The three-link model's commands and files.
    let (trial, subject) = (example(BENT), example(BENT_SUBJECT));
    for extra in [["--uncertainty", "20"], ["--sto", "--quiet"]] {
        let mut args = vec![
            "analyze",
            s(&trial),
            "--subject",
            s(&subject),
            "--variation",
            "bent-arm",
            "--out",
        ];
        let o = out("c");
        args.push(s(&o));
        args.extend(extra);
        let e = fails(&args);
        assert!(e.contains("are for the pike press"), "{e}");
    }
    let e = fails(&[
        "optimize",
        "--subject",
        s(&example("subject1.toml")),
        "--ghjf-share",
        "0.35",
        "--variation",
        "bent-arm",
        "--out",
        s(&out("d")),
    ]);
    assert!(
        e.contains("optimize is offered for the pike press only"),
        "{e}"
    );
}

#[test]
fn a_plan_bends_the_elbows_of_a_bent_arm_simulation_only() {
    let dir = scratch("var_plan");
    let plan = std::fs::read_to_string(example("plan.toml"))
        .unwrap()
        .replace("[ghjf]                      # greatest hip joint flexion: hips above the shoulders, deep pike\n", "[ghjf]\nelbow_deg = 120\n");
    assert!(plan.contains("elbow_deg = 120"));
    let file: PathBuf = dir.join("plan.toml");
    std::fs::write(&file, plan).unwrap();
    let e = fails(&[
        "simulate",
        "--plan",
        s(&file),
        "--subject",
        s(&example("subject1.toml")),
        "--out",
        s(&dir.join("pike")),
    ]);
    assert!(
        e.contains("key 'ghjf.elbow_deg'") && e.contains("--variation bent-arm"),
        "{e}"
    );
    let out = dir.join("bent");
    ok(&[
        "simulate",
        "--plan",
        s(&file),
        "--subject",
        s(&example("subject1.toml")),
        "--variation",
        "bent-arm",
        "--out",
        s(&out),
        "-q",
    ]);
    let sum = json(&out.join("summary.json"));
    assert_eq!(sum["variation"], "bent-arm");
    assert_eq!(sum["synthetic"], true);
    let keys = sum["simulation"]["key_postures"].as_array().unwrap();
    assert_eq!(
        keys[sum["simulation"]["ghjf_key"].as_u64().unwrap() as usize]["elbow_deg"],
        120.0
    );
    assert!(keys[0].get("elbow_deg").is_none());
    // The CM stays above the wrist with the arms bent, as the plan says (its via postures
    // move it by up to 2 cm).
    assert!(
        sum["max_cm_horizontal_m"].as_f64().unwrap() < 0.021,
        "{}",
        sum["max_cm_horizontal_m"]
    );
    let bad = std::fs::read_to_string(&file)
        .unwrap()
        .replace("elbow_deg = 120", "elbow_deg = 20");
    std::fs::write(&file, bad).unwrap();
    let e = fails(&[
        "simulate",
        "--plan",
        s(&file),
        "--subject",
        s(&example("subject1.toml")),
        "--variation",
        "bent-arm",
        "--out",
        s(&dir.join("bad")),
    ]);
    assert!(
        e.contains("ghjf.elbow_deg") && e.contains("30° to 190°"),
        "{e}"
    );
}

#[test]
fn a_messy_bent_arm_file_gives_the_clean_files_answers() {
    // Millimetres, a clock rounded to 0.01 s, three frames without the elbow.
    let (header, rows) = csv(&example(BENT));
    let elbow = [
        header.iter().position(|h| h == "elbow_x").unwrap(),
        header.iter().position(|h| h == "elbow_y").unwrap(),
    ];
    let mut text = header.join(",") + "\n";
    for (k, r) in rows.iter().enumerate() {
        let cells: Vec<String> = r
            .iter()
            .enumerate()
            .map(|(c, v)| {
                let v: f64 = v.parse().unwrap();
                match c {
                    0 => format!("{v:.2}"),
                    _ if (60..=62).contains(&k) && elbow.contains(&c) => String::new(),
                    _ => format!("{:.2}", v * 1000.0),
                }
            })
            .collect();
        text.push_str(&(cells.join(",") + "\n"));
    }
    let file = scratch("var_messy").join("press.csv");
    std::fs::write(&file, text).unwrap();
    let out = scratch("var_messy_out");
    let (got, _, _) = analyze(&file, &["--variation", "bent-arm", "--units", "mm"], &out);
    agrees(&got, 0.5, 0.5);
    let gaps = got["filled_gaps"].to_string();
    assert!(
        gaps.contains("elbow_x: 3 frame(s) from frame 60 (line 62)"),
        "{gaps}"
    );
    assert!(got["input_notes"].to_string().contains("rounded to 0.01 s"));
}
