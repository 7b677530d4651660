//! A lab's 3D files as they come: a shipped press dressed in the markers of a marker set
//! (skin markers around the joints, a pelvis with no marker at the hip), read back through the
//! real binary. The joint centres the readers estimate must give the press the CSV gives.

mod common;
#[path = "../../../tests/support/shared_data.rs"]
mod shared_data;
use common::*;
use handstand_io::summary::Summary;
use std::path::{Path, PathBuf};

type P3 = [f64; 3];
/// A marker's name and the role of `Dressed` it is placed at.
type Named = (&'static str, fn(&Dressed) -> P3);

fn add(a: P3, b: P3) -> P3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: P3, k: f64) -> P3 {
    a.map(|v| v * k)
}

fn unit(a: P3) -> P3 {
    scale(a, 1.0 / (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt())
}

/// Pelvis width and depth of the constructed body, m, and the distance between the acromion
/// markers.
const PELVIS_WIDTH_M: f64 = 0.24;
const PELVIS_DEPTH_M: f64 = 0.16;
const ACROMION_DISTANCE_M: f64 = 0.36;
/// The lateral position of the right side's joints, m (z right, out of the sagittal plane).
const RIGHT_SIDE_Z_M: f64 = 0.0865;

/// A lab's axes: x forward, y lateral (left), z up, as Vicon writes. A sagittal point (x, y)
/// of the model at lateral offset `right_m` (to the right).
fn lab(x: f64, y: f64, right_m: f64) -> P3 {
    [x, -right_m, y]
}

/// The markers of one frame of the press as the sets place them, by role, for the right
/// side (and the left where a set needs both): the truth is the press's joint centres.
struct Dressed {
    wrist_a: P3,
    wrist_b: P3,
    right_acromion: P3,
    left_acromion: P3,
    right_asis: P3,
    left_asis: P3,
    right_psis: P3,
    left_psis: P3,
    lateral_malleolus: P3,
    medial_malleolus: P3,
    hip_centre: P3,
}

/// Dresses one frame: the pelvis built so that Harrington et al. (2007) put the right hip
/// centre on the press's hip; the acromion markers above the shoulder centre along the trunk
/// by Rab et al.'s 0.17 x their distance; wrist and ankle markers either side of the joint.
fn dress(j: &[(f64, f64); 4]) -> Dressed {
    let [w, s, h, a] = j.map(|(x, y)| [x, y]);
    let up_2d = {
        let d = [s[0] - h[0], s[1] - h[1]];
        let n = d[0].hypot(d[1]);
        [d[0] / n, d[1] / n]
    };
    // Pelvis axes in the lab: superior along the trunk, anterior perpendicular in the plane,
    // right out of it (the lab's -y).
    let superior = lab(up_2d[0], up_2d[1], 0.0);
    let anterior = lab(up_2d[1], -up_2d[0], 0.0);
    let right = [0.0, -1.0, 0.0];
    let (pw_mm, pd_mm) = (PELVIS_WIDTH_M * 1000.0, PELVIS_DEPTH_M * 1000.0);
    let local = [
        (-0.24 * pd_mm - 9.9) / 1000.0,
        (-0.30 * pw_mm - 10.9) / 1000.0,
        (0.33 * pw_mm + 7.3) / 1000.0,
    ];
    let hip_centre = lab(h[0], h[1], RIGHT_SIDE_Z_M);
    let origin = add(
        hip_centre,
        scale(
            add(
                scale(anterior, local[0]),
                add(scale(superior, local[1]), scale(right, local[2])),
            ),
            -1.0,
        ),
    );
    let at = |fwd: f64, side: f64| add(origin, add(scale(anterior, fwd), scale(right, side)));
    let offset = 0.17 * ACROMION_DISTANCE_M;
    let shoulder_up = unit(add(
        lab(s[0], s[1], RIGHT_SIDE_Z_M),
        scale(hip_centre, -1.0),
    ));
    let acromion = |side: f64| {
        add(
            lab(s[0], s[1], side * ACROMION_DISTANCE_M / 2.0),
            scale(shoulder_up, offset),
        )
    };
    Dressed {
        wrist_a: lab(w[0], w[1], RIGHT_SIDE_Z_M + 0.025),
        wrist_b: lab(w[0], w[1], RIGHT_SIDE_Z_M - 0.025),
        right_acromion: acromion(1.0),
        left_acromion: acromion(-1.0),
        right_asis: at(0.0, PELVIS_WIDTH_M / 2.0),
        left_asis: at(0.0, -PELVIS_WIDTH_M / 2.0),
        right_psis: at(-PELVIS_DEPTH_M, 0.045),
        left_psis: at(-PELVIS_DEPTH_M, -0.045),
        lateral_malleolus: lab(a[0], a[1], RIGHT_SIDE_Z_M + 0.035),
        medial_malleolus: lab(a[0], a[1], RIGHT_SIDE_Z_M - 0.035),
        hip_centre,
    }
}

/// Writes a 3D TRC in millimetres with the named markers, each from a role of `Dressed`.
fn write_trc(path: &Path, markers: &[Named]) {
    let (t, p) = press();
    let mut text = format!("PathFileType\t4\t(X/Y/Z)\tlab.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n32\t32\t{n}\t{m}\tmm\t32\t1\t{n}\nFrame#\tTime\t", n = t.len(), m = markers.len());
    for (name, _) in markers {
        text.push_str(&format!("{name}\t\t\t"));
    }
    text.push_str("\n\t");
    for k in 1..=markers.len() {
        text.push_str(&format!("\tX{k}\tY{k}\tZ{k}"));
    }
    text.push_str("\n\n");
    for (k, (tk, j)) in t.iter().zip(&p).enumerate() {
        let d = dress(j);
        text.push_str(&format!("{}\t{tk}", k + 1));
        for (_, role) in markers {
            for v in role(&d) {
                text.push_str(&format!("\t{:.4}", v * 1000.0));
            }
        }
        text.push('\n');
    }
    std::fs::write(path, text).unwrap();
}

fn analyse(file: &Path, name: &str, extra: &[&str]) -> Summary {
    let out = scratch(name);
    let subject = example("subject2.toml");
    let mut args = vec![
        "analyze",
        s(file),
        "--subject",
        s(&subject),
        "--out",
        s(&out),
        "-q",
    ];
    args.extend_from_slice(extra);
    ok(&args);
    summary(&out.join("summary.json"))
}

/// The press from its CSV, which the dressed files must give again.
fn reference() -> Summary {
    static REFERENCE: std::sync::OnceLock<Summary> = std::sync::OnceLock::new();
    REFERENCE
        .get_or_init(|| analyse(&example("subject2.csv"), "sets_reference", &[]))
        .clone()
}

/// Phases to a frame and the peak torque within `pct` % of planche of the CSV's.
fn agrees(got: &Summary, pct: f64) {
    let want = reference();
    assert_eq!(got.phases, want.phases);
    let (a, b) = (
        got.peak_shoulder_pct_planche,
        want.peak_shoulder_pct_planche,
    );
    assert!((a - b).abs() <= pct, "peak {a} vs {b}");
}

fn note<'a>(s: &'a Summary, starts: &str) -> &'a str {
    s.input_notes
        .iter()
        .find(|n| n.starts_with(starts))
        .unwrap_or_else(|| panic!("no note '{starts}...' in {:?}", s.input_notes))
}

const PLUG_IN_GAIT: &[Named] = &[
    ("Matt:C7", |d| add(d.left_acromion, [0.0, -0.18, 0.02])),
    ("Matt:CLAV", |d| add(d.left_acromion, [0.05, -0.18, 0.0])),
    ("Matt:RSHO", |d| d.right_acromion),
    ("Matt:LSHO", |d| d.left_acromion),
    ("Matt:RWRA", |d| d.wrist_a),
    ("Matt:RWRB", |d| d.wrist_b),
    ("Matt:RASI", |d| d.right_asis),
    ("Matt:LASI", |d| d.left_asis),
    ("Matt:RPSI", |d| d.right_psis),
    ("Matt:LPSI", |d| d.left_psis),
    ("Matt:RANK", |d| d.lateral_malleolus),
];

#[test]
fn plug_in_gait_with_a_subject_prefix_gives_the_press() {
    let dir = scratch("sets_pig");
    let f = dir.join("pig.trc");
    write_trc(&f, PLUG_IN_GAIT);
    let got = analyse(&f, "sets_pig_out", &[]);
    // Wrist, hip and ankle are exact; the shoulder centre is lowered towards the hip centre,
    // which lies 86.5 mm to the side, where the acromion was raised along the trunk: about
    // 1 mm apart in the plane (measured: 55.89 against 55.83 % of planche).
    agrees(&got, 0.2);
    assert!(note(&got, "marker set: ").starts_with("marker set: Plug-in Gait full body (Vicon"));
    let markers = note(&got, "markers: ");
    for part in [
        "wrist = midpoint of Matt:RWRA and Matt:RWRB",
        "shoulder = Matt:RSHO, 61 mm below it along the trunk: 0.17 x the distance between the acromion markers (Rab, Petuskey and Bagley 2002)",
        "hip = Harrington et al. 2007 regression from Matt:RASI, Matt:LASI, Matt:RPSI, Matt:LPSI",
        "ankle = Matt:RANK",
    ] {
        assert!(markers.contains(part), "{part}: {markers}");
    }
    assert!(
        got.input_notes
            .iter()
            .any(|n| n
                .starts_with("ankle: the malleolus marker Matt:RANK taken as the joint centre")),
        "{:?}",
        got.input_notes
    );
}

#[test]
fn davis_on_request_and_a_given_shoulder_offset() {
    let dir = scratch("sets_davis");
    let f = dir.join("pig.trc");
    write_trc(&f, PLUG_IN_GAIT);
    let got = analyse(
        &f,
        "sets_davis_out",
        &["--hip-centre", "davis", "--shoulder-offset", "61.2"],
    );
    let markers = note(&got, "markers: ");
    assert!(
        markers.contains("hip = Davis et al. 1991 regression from Matt:RASI")
            && markers.contains("leg length")
            && markers.contains(
                "shoulder = Matt:RSHO, 61 mm below it along the trunk (the given shoulder offset)"
            ),
        "{markers}"
    );
    // Davis places this pelvis's hip centre elsewhere than Harrington, by centimetres: the
    // press changes, but stays a press.
    let want = reference();
    assert!(got.phases.ip.is_some() && got.phases.ghjf.is_some() && got.phases.fp.is_some());
    assert!(
        (got.peak_shoulder_pct_planche - want.peak_shoulder_pct_planche).abs() < 3.0,
        "{} vs {}",
        got.peak_shoulder_pct_planche,
        want.peak_shoulder_pct_planche
    );
    // Neither option applies to a 2D file.
    let t = fails(&[
        "analyze",
        s(&example("subject2.csv")),
        "--subject",
        s(&example("subject2.toml")),
        "--out",
        s(&dir.join("csv_out")),
        "--hip-centre",
        "davis",
    ]);
    assert!(
        t.contains("a hip-centre regression (for 3D pelvis markers) does not apply to")
            && t.contains("drop --hip-centre"),
        "{t}"
    );
}

#[test]
fn opencap_study_markers_and_their_own_hip_centre() {
    let dir = scratch("sets_opencap");
    let with_hjc = dir.join("opencap.trc");
    let markers: &[Named] = &[
        ("r_shoulder_study", |d| d.right_acromion),
        ("L_shoulder_study", |d| d.left_acromion),
        ("r_lwrist_study", |d| d.wrist_a),
        ("r_mwrist_study", |d| d.wrist_b),
        ("r.ASIS_study", |d| d.right_asis),
        ("L.ASIS_study", |d| d.left_asis),
        ("r.PSIS_study", |d| d.right_psis),
        ("L.PSIS_study", |d| d.left_psis),
        ("RHJC_study", |d| d.hip_centre),
        ("r_ankle_study", |d| d.lateral_malleolus),
        ("r_mankle_study", |d| d.medial_malleolus),
    ];
    write_trc(&with_hjc, markers);
    let got = analyse(&with_hjc, "sets_opencap_out", &[]);
    agrees(&got, 0.2);
    let m = note(&got, "markers: ").to_string();
    assert!(
        m.contains("hip = RHJC_study")
            && m.contains("ankle = midpoint of r_ankle_study and r_mankle_study"),
        "{m}"
    );
    // Without the software's own centre the regression puts the hip where it was (the
    // pelvis was built by it): the hip coordinates agree within 10 mm in every frame.
    let without = dir.join("no_hjc.trc");
    let no_hjc: Vec<Named> = markers
        .iter()
        .filter(|(n, _)| *n != "RHJC_study")
        .copied()
        .collect();
    write_trc(&without, &no_hjc);
    let regressed = analyse(&without, "sets_opencap_regressed", &["--cutoff", "none"]);
    analyse(&with_hjc, "sets_opencap_direct", &["--cutoff", "none"]);
    assert!(
        note(&regressed, "markers: ")
            .contains("hip = Harrington et al. 2007 regression from r.ASIS_study"),
        "{:?}",
        regressed.input_notes
    );
    let hips = |name: &str| -> Vec<(f64, f64)> {
        let (h, rows) = csv(&PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(name)
            .join("timeseries.csv"));
        let (x, y) = (
            h.iter().position(|c| c == "hip_x_m").unwrap(),
            h.iter().position(|c| c == "hip_y_m").unwrap(),
        );
        rows.iter()
            .map(|r| (r[x].parse().unwrap(), r[y].parse().unwrap()))
            .collect()
    };
    let worst = hips("sets_opencap_regressed")
        .iter()
        .zip(hips("sets_opencap_direct"))
        .map(|(a, b)| (a.0 - b.0).hypot(a.1 - b.1))
        .fold(0.0, f64::max);
    assert!(worst < 0.010, "{worst} m");
}

#[test]
fn qualisys_styloids_and_malleoli_give_the_press() {
    let dir = scratch("sets_qualisys");
    let f = dir.join("q.trc");
    write_trc(
        &f,
        &[
            ("RSAE", |d| d.right_acromion),
            ("LSAE", |d| d.left_acromion),
            ("RRSP", |d| d.wrist_a),
            ("RUSP", |d| d.wrist_b),
            ("RIAS", |d| d.right_asis),
            ("LIAS", |d| d.left_asis),
            ("RIPS", |d| d.right_psis),
            ("LIPS", |d| d.left_psis),
            ("RFAL", |d| d.lateral_malleolus),
            ("RTAM", |d| d.medial_malleolus),
        ],
    );
    let got = analyse(&f, "sets_qualisys_out", &[]);
    agrees(&got, 0.2);
    assert!(note(&got, "marker set: ").starts_with("marker set: Qualisys sports"));
}

#[test]
fn a_lower_body_set_is_refused_naming_what_it_lacks() {
    let dir = scratch("sets_lower");
    let f = dir.join("gait.trc");
    write_trc(
        &f,
        &[
            ("RASI", |d| d.right_asis),
            ("LASI", |d| d.left_asis),
            ("SACR", |d| scale(add(d.right_psis, d.left_psis), 0.5)),
            ("RANK", |d| d.lateral_malleolus),
            ("RKNE", |d| d.lateral_malleolus),
        ],
    );
    let t = fails(&[
        "analyze",
        s(&f),
        "--subject",
        s(&example("subject2.toml")),
        "--out",
        s(&dir.join("out")),
    ]);
    assert!(
        t.contains("gait.trc: no marker matches the right wrist, right shoulder in the Helen Hayes / Davis lower body markers")
            && t.contains("(markers: RASI, LASI, SACR, RANK, RKNE)")
            && t.contains("give --markers wrist=NAME"),
        "{t}"
    );
    assert!(!dir.join("out").exists());
}

#[test]
fn the_c3d_org_basketball_player_is_found_by_his_german_descriptions() {
    let Some(file) = shared_data::shared_data("c3d/sample_16/basketball.c3d") else {
        return;
    };
    let dir = scratch("sets_basketball");
    let subject = dir.join("player.toml");
    std::fs::write(&subject, "mass_kg = 80\n").unwrap();
    let out = dir.join("out");
    ok(&[
        "analyze",
        s(&file),
        "--subject",
        s(&subject),
        "--out",
        s(&out),
        "--trust-invalid",
        "--units",
        "m",
        "-q",
    ]);
    let got = summary(&out.join("summary.json"));
    assert!(note(&got, "marker set: ").starts_with("marker set: SIMI (German descriptions)"));
    let m = note(&got, "markers: ");
    for joint in ["re. Handgel", "re. Schulter", "re. H", "re. OSG"] {
        assert!(m.contains(joint), "{joint}: {m}");
    }
}

#[test]
fn a_static_trial_gives_the_offsets_a_hidden_marker_would() {
    let dir = scratch("sets_static");
    let static_trial = dir.join("static.trc");
    write_trc(&static_trial, PLUG_IN_GAIT);
    // The press lost its left acromion marker: Rab's offset cannot be measured in it.
    let press = dir.join("press.trc");
    let without_left_shoulder: Vec<Named> = PLUG_IN_GAIT
        .iter()
        .filter(|(n, _)| *n != "Matt:LSHO")
        .copied()
        .collect();
    write_trc(&press, &without_left_shoulder);
    let alone = analyse(&press, "sets_static_alone", &[]);
    assert!(
        alone
            .input_notes
            .iter()
            .any(|n| n
                .starts_with("shoulder: the acromion marker Matt:RSHO taken as the joint centre")),
        "{:?}",
        alone.input_notes
    );
    let helped = analyse(
        &press,
        "sets_static_helped",
        &["--static", s(&static_trial)],
    );
    agrees(&helped, 0.2);
    assert!(note(&helped, "markers: ").contains(
        "shoulder = Matt:RSHO, 61 mm below it along the trunk (the static trial's shoulder offset, Rab et al. 2002)"
    ));
    assert!(
        helped.input_notes.iter().any(|n| n
            == "static trial: acromion markers Matt:RSHO and Matt:LSHO 360 mm apart, shoulder offset 61 mm (Rab et al. 2002)"),
        "{:?}",
        helped.input_notes
    );
    // The bare acromion reads the arms longer and the trunk shorter: measured 61.69 against
    // the CSV's 55.83 % of planche.
    let want = reference().peak_shoulder_pct_planche;
    assert!(
        (alone.peak_shoulder_pct_planche - want).abs() > 3.0,
        "{}",
        alone.peak_shoulder_pct_planche
    );
    // A static trial that measures nothing, or of another kind, is refused.
    let t = fails(&[
        "analyze",
        s(&press),
        "--subject",
        s(&example("subject2.toml")),
        "--out",
        s(&dir.join("x")),
        "--static",
        s(&example("subject2.csv")),
    ]);
    assert!(
        t.contains("subject2.csv: a static trial is a 3D marker file (TRC or C3D), not handstand CSV input"),
        "{t}"
    );
}
