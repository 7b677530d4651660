//! `handstand strength` through the real binary: the verdicts on constructed capacities
//! (very strong: feasible; between the best press's demand and the film's: coordination;
//! below the best press's: strength), the utilisation columns are demand / capacity, and bad
//! capacity files name the key and leave no output.

mod common;
use common::*;
use std::path::Path;

/// examples/capacity.toml's constant capacities (shoulder flexion, extension, hip flexion,
/// extension), N m.
const EXAMPLE_NM: [f64; 4] = [182.0, 254.0, 314.0, 352.0];

fn scaled(k: f64) -> [f64; 4] {
    EXAMPLE_NM.map(|v| v * k)
}

/// The column of `name` as numbers (empty cells as NaN).
fn column(dir: &Path, name: &str) -> Vec<f64> {
    let (h, rows) = csv(&dir.join("timeseries.csv"));
    let c = h
        .iter()
        .position(|x| x == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    rows.iter()
        .map(|r| r[c].parse().unwrap_or(f64::NAN))
        .collect()
}

#[test]
fn subject5_with_the_example_capacity_is_coordination() {
    let dir = scratch("strength_example");
    let out = dir.join("out");
    let stdout = strength_example(5, &example("capacity.toml"), &out, &[]);
    assert!(stdout.contains("verdict       coordination"), "{stdout}");
    let s = strength_summary(&out.join("summary.json"));
    assert_eq!(s.verdict, "coordination");
    let (film, best) = (s.film.max_utilisation, s.optimal.check.max_utilisation);
    assert!(film > 1.0 && best < 1.0, "film {film}, best {best}");
    // The study's answer for subject 5 is this one (`handstand::study::strength_answers`).
    assert!((best - 0.5942).abs() < 5e-4, "best {best}");
    assert!((film - 1.4020).abs() < 5e-4, "film {film}");
    let t = s.film.first_failure_time_from_ip_s.unwrap();
    let a = s.film.first_failure_shoulder_angle_deg.unwrap();
    assert_eq!(s.optimal.check.first_failure_time_from_ip_s, None);
    assert!(s.optimal.converged);
    // The first failure is a frame of the film whose utilisation exceeds 1, and none before;
    // its time counts from the film's IP (0.46875 s on the file's clock), as `time_from_ip_s`
    // gives it beside the file's own `time_s`.
    let film_dir = out.join("film");
    let time = column(&film_dir, "time_from_ip_s");
    let clock = column(&film_dir, "time_s");
    assert!(time
        .iter()
        .zip(&clock)
        .all(|(t, c)| (c - t - 0.46875).abs() < 1e-6));
    let sf = column(&film_dir, "shoulder_flexion_utilisation");
    let k = time.iter().position(|&x| (x - t).abs() < 1e-6).unwrap();
    assert!((t - 1.65625).abs() < 1e-9, "{t}");
    assert!(
        sf[k] > 1.0 && sf[..k].iter().all(|&u| u <= 1.0),
        "{}",
        sf[k]
    );
    assert!((column(&film_dir, "shoulder_angle_deg")[k] - a).abs() < 1e-6);
    assert!(
        stdout.contains("exceeds capacity first at 1.66 s from IP"),
        "{stdout}"
    );
    // The best press starts at the film's IP: its two time columns are one.
    let best_dir = out.join("optimal");
    assert_eq!(
        column(&best_dir, "time_from_ip_s"),
        column(&best_dir, "time_s")
    );
    let peak_at = s.optimal.check.max_time_from_ip_s;
    assert!(peak_at > 0.0 && peak_at < s.optimal.time_s, "{peak_at}");
    // Both folders hold analyze's outputs; optimal/ also optimize's keys.
    for sub in ["film", "optimal"] {
        assert!(out.join(sub).join("timeseries.csv").is_file());
        assert!(summary(&out.join(sub).join("summary.json")).planche_torque_Nm < 0.0);
    }
    let o = summary(&out.join("optimal").join("summary.json"));
    assert_eq!(o.objective.unwrap().name, "utilisation");
    assert!(o.solver.unwrap().converged);
}

#[test]
fn utilisation_columns_are_demand_over_capacity() {
    // Constant capacities: each column is max(0, the direction's torque) / capacity, the
    // shoulder's flexion the planche's sign (T_shoulder < 0), the hip's flexion T_hip > 0.
    let dir = scratch("strength_columns");
    let nm = [150.0, 200.0, 250.0, 300.0];
    let cap = capacity_file(&dir, nm);
    let out = dir.join("out");
    strength_example(5, &cap, &out, &["--ghjf-share", "0.3", "--quiet"]);
    for sub in ["film", "optimal"] {
        let d = out.join(sub);
        let (ts, th) = (column(&d, "T_shoulder_Nm"), column(&d, "T_hip_Nm"));
        let expect = [
            (
                "shoulder_flexion_utilisation",
                ts.iter().map(|t| (-t).max(0.0) / nm[0]).collect::<Vec<_>>(),
            ),
            (
                "shoulder_extension_utilisation",
                ts.iter().map(|t| t.max(0.0) / nm[1]).collect(),
            ),
            (
                "hip_flexion_utilisation",
                th.iter().map(|t| t.max(0.0) / nm[2]).collect(),
            ),
            (
                "hip_extension_utilisation",
                th.iter().map(|t| (-t).max(0.0) / nm[3]).collect(),
            ),
        ];
        for (name, want) in expect {
            let got = column(&d, name);
            assert_eq!(got.len(), want.len());
            let worst = got
                .iter()
                .zip(&want)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            // The torques are written to 6 decimals, the utilisations too.
            assert!(worst < 1e-5, "{sub} {name}: {worst}");
            assert!(want.iter().any(|&u| u > 0.01), "{sub} {name} is all zero");
        }
    }
}

#[test]
fn verdicts_on_constructed_capacities() {
    // With constant capacities the utilisation scales as 1 / capacity: the example's film
    // peaks at ~1.40 and its best press at ~0.59 (subject5_with_the_example_capacity...).
    let dir = scratch("strength_verdicts");
    let strong = dir.join("strong");
    std::fs::create_dir_all(&strong).unwrap();
    let out = strong.join("out");
    strength_example(
        5,
        &capacity_file(&strong, scaled(10.0)),
        &out,
        &["--ghjf-share", "0.3", "--quiet"],
    );
    let s = strength_summary(&out.join("summary.json"));
    assert_eq!(s.verdict, "feasible");
    assert_eq!(s.film.first_failure_time_from_ip_s, None);
    assert_eq!(s.film.first_failure_shoulder_angle_deg, None);
    let film10 = s.film.max_utilisation;
    assert!(film10 > 0.13 && film10 < 0.15, "{film10}");

    let weak = dir.join("weak");
    std::fs::create_dir_all(&weak).unwrap();
    let out = weak.join("out");
    strength_example(5, &capacity_file(&weak, scaled(0.3)), &out, &["--quiet"]);
    let s = strength_summary(&out.join("summary.json"));
    assert_eq!(s.verdict, "strength");
    // The film's utilisation scales exactly as 1 / capacity.
    assert!((s.film.max_utilisation * 0.3 - film10 * 10.0).abs() < 1e-9 * film10);
    assert!(s.optimal.check.max_utilisation > 1.0);
    assert!(s.optimal.check.first_failure_time_from_ip_s.is_some());
}

#[test]
fn bad_capacity_files_name_the_key_and_write_nothing() {
    let dir = scratch("strength_bad");
    let out = dir.join("out");
    let cases = [
        (
            "flexion_Nm = 182",
            "flexion_Nm = -1",
            "key 'shoulder.flexion_Nm'",
        ),
        (
            "flexion_Nm = 314",
            "flexion_Nm = { isometric_Nm = 314, angle_deg = [10] }",
            "key 'hip.flexion_Nm.factor'",
        ),
        ("[hip]", "[hip]\nknee_Nm = 1", "key 'hip.knee_Nm'"),
        (
            "extension_Nm = 254",
            "extension_Nm = \"254\"",
            "expected a number (N m) or a table, found the string \"254\"",
        ),
    ];
    let good = std::fs::read_to_string(example("capacity.toml")).unwrap();
    for (from, to, want) in cases {
        assert!(good.contains(from), "{from}");
        let p = dir.join("bad.toml");
        std::fs::write(&p, good.replacen(from, to, 1)).unwrap();
        let (trial, subject) = (example("subject5.csv"), example("subject5.toml"));
        let msg = fails(&[
            "strength",
            s(&trial),
            "--subject",
            s(&subject),
            "--capacity",
            s(&p),
            "--out",
            s(&out),
        ]);
        assert!(
            msg.contains(want) && msg.contains("bad.toml"),
            "{want}: {msg}"
        );
        assert!(!out.exists());
    }
}
