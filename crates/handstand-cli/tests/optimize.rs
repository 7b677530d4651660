//! `handstand optimize` through the real binary: the written motion obeys every constraint,
//! J is the integral it claims, the torques are Newton-Euler on the motion written, the
//! outputs are analyze's, and impossible cases say why.

mod common;
use common::*;
use handstand::inverse_dynamics::inverse_dynamics;
use handstand::inverse_dynamics::WRIST;
use handstand::kinematics::chain_motion;
use handstand::segments::{dempster, Subject};
use handstand::vec2::Vec2;
use std::path::{Path, PathBuf};

/// The baseline's body (bench/ocp/optimal_press.py): 65 kg, links 0.60/0.55/0.90 m.
fn body(dir: &Path) -> PathBuf {
    let p = dir.join("body.toml");
    std::fs::write(
        &p,
        "mass_kg = 65.0\n[arms]\nlength_m = 0.60\n[trunk]\nlength_m = 0.55\n[legs]\nlength_m = 0.90\n",
    )
    .unwrap();
    p
}

/// The docstring case of the baseline, with extra options.
fn docstring_case(name: &str, extra: &[&str]) -> (PathBuf, String) {
    case_in_time(name, "5.5", extra)
}

/// The docstring case in another time from IP to FP, s.
fn case_in_time(name: &str, time_s: &str, extra: &[&str]) -> (PathBuf, String) {
    let dir = scratch(name);
    let b = body(&dir);
    let out = dir.join("out");
    let mut args = vec![
        "optimize",
        "--subject",
        s(&b),
        "--time",
        time_s,
        "--ip-shoulder",
        "10",
        "--ip-hip",
        "90",
        "--hip-min",
        "35",
        "--ghjf-share",
        "0.35",
        "--out",
        s(&out),
    ];
    args.extend_from_slice(extra);
    let stdout = ok(&args);
    (out, stdout)
}

/// The columns of timeseries.csv by name, as numbers.
fn columns(path: &Path) -> impl Fn(&str) -> Vec<f64> {
    let (header, rows) = csv(path);
    move |name: &str| {
        let c = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        rows.iter().map(|r| r[c].parse().unwrap()).collect()
    }
}

#[test]
fn the_motion_written_obeys_every_constraint() {
    let (out, stdout) = docstring_case("optimize_constraints", &[]);
    assert!(
        stdout.contains("[model output, not a measurement]"),
        "{stdout}"
    );
    let col = columns(&out.join("timeseries.csv"));
    let (t, sh, hip) = (
        col("time_s"),
        col("shoulder_angle_deg"),
        col("hip_angle_deg"),
    );
    let (w1, w2, w3) = (
        col("omega1_rad_s"),
        col("omega2_rad_s"),
        col("omega3_rad_s"),
    );
    let n = t.len();
    assert_eq!(n, 551, "5.5 s at 100 Hz");
    // The CSV writes angles to 1e-6 deg and rates to 1e-6 rad/s: the constraints hold on
    // every sample to that, and between samples S and H move the right way.
    let tol_deg = 2e-6;
    let tol_rate = 2e-6;
    let t_g = 0.35 * 5.5;
    for k in 0..n {
        assert!(
            hip[k] >= 35.0 - tol_deg && hip[k] <= 180.0 + tol_deg,
            "t {}: H {}",
            t[k],
            hip[k]
        );
        assert!(sh[k] <= 180.0 + tol_deg, "t {}: S {}", t[k], sh[k]);
        // S' = omega1 - omega2, H' = omega2 - omega3.
        let (sd, hd) = (w1[k] - w2[k], w2[k] - w3[k]);
        assert!(sd >= -tol_rate, "t {}: S' {sd}", t[k]);
        if t[k] < t_g - 1e-9 {
            assert!(hd <= tol_rate, "t {}: H' {hd} before GHJF", t[k]);
        } else if t[k] > t_g + 1e-9 {
            assert!(hd >= -tol_rate, "t {}: H' {hd} after GHJF", t[k]);
        }
        if k > 0 {
            assert!(sh[k] >= sh[k - 1] - tol_deg, "t {}", t[k]);
            let closing = t[k] <= t_g;
            assert!(
                if closing {
                    hip[k] <= hip[k - 1] + tol_deg
                } else {
                    hip[k] >= hip[k - 1] - tol_deg
                },
                "t {}",
                t[k]
            );
        }
    }
    // From rest at IP to rest in the handstand, balanced throughout.
    assert_eq!((sh[0], hip[0]), (10.0, 90.0));
    assert_eq!((sh[n - 1], hip[n - 1]), (180.0, 180.0));
    for k in [0, n - 1] {
        assert_eq!([w1[k], w2[k], w3[k]], [0.0; 3]);
    }
    assert!(col("cm_x_m").iter().all(|x| x.abs() <= 1e-6));
    // The pike reaches the limit.
    assert!(hip.iter().copied().fold(f64::INFINITY, f64::min) < 35.0 + 1e-3);
}

/// The trapezoid rule over the written samples of (T_w² + T_s² + T_h²) / T_planche².
fn effort_of(out: &Path) -> f64 {
    let col = columns(&out.join("timeseries.csv"));
    let (t, tw, ts, th) = (
        col("time_s"),
        col("T_wrist_Nm"),
        col("T_shoulder_Nm"),
        col("T_hip_Nm"),
    );
    let planche = summary(&out.join("summary.json")).planche_torque_Nm;
    let f: Vec<f64> = (0..t.len())
        .map(|k| (tw[k].powi(2) + ts[k].powi(2) + th[k].powi(2)) / planche.powi(2))
        .collect();
    (1..t.len())
        .map(|k| 0.5 * (f[k] + f[k - 1]) * (t[k] - t[k - 1]))
        .sum()
}

#[test]
fn j_recomputed_from_the_output_is_the_objective() {
    let (out, _) = docstring_case("optimize_effort", &["--rate", "1000"]);
    let s = summary(&out.join("summary.json"));
    let objective = s.objective.unwrap();
    assert_eq!(objective.name, "effort");
    let reported = objective.value;
    let j = effort_of(&out);
    // The trapezoid at 1 kHz against the solver's Gauss rule: both approximate the same
    // integral to about 1e-5 of it.
    assert!((j - reported).abs() <= 5e-5 * reported, "{j} vs {reported}");
    // Within 0.5 % of the baseline's 0.37145 at 48 spans (the fixture test in crates/handstand
    // checks more cases), and of this transcription on twice the spans, which the summary
    // reports; every start reached it.
    assert!(
        reported > 0.37145 && reported < 0.37145 * 1.005,
        "{reported}"
    );
    let solver = s.solver.unwrap();
    assert!(solver.converged);
    assert_eq!((solver.starts, solver.converged_starts), (4, 4));
    assert!(solver.differing_starts.is_empty() && solver.spread < 1e-4 * reported);
    assert_eq!((solver.spans, solver.value), (56, reported));
    assert_eq!(solver.refinement.len(), 1);
    let refined = &solver.refinement[0];
    assert_eq!(refined.spans, 112);
    assert!(refined.value < reported);
    let change = solver.converged_to.unwrap();
    assert!(
        (change - (reported - refined.value) / refined.value).abs() < 1e-12 && change < 5e-3,
        "{change}"
    );
    assert_eq!(solver.kkt_residual, None);
    assert!(solver.iterations > 0 && solver.solve_s >= 0.0);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn the_torques_written_are_newton_euler_on_the_motion_written() {
    let (out, _) = docstring_case("optimize_newton_euler", &["--rate", "1000"]);
    let col = columns(&out.join("timeseries.csv"));
    let t = col("time_s");
    let theta: Vec<Vec<f64>> = ["theta1_deg", "theta2_deg", "theta3_deg"]
        .iter()
        .map(|c| col(c).iter().map(|d| d.to_radians()).collect())
        .collect();
    let model = Subject::new(65.0, dempster())
        .body_model([0.60, 0.55, 0.90])
        .unwrap();
    let torque_cols = [col("T_wrist_Nm"), col("T_shoulder_Nm"), col("T_hip_Nm")];
    let force_y = col("F_wrist_y_N");
    // Central differences over 3 samples (3 ms): their truncation, h² / 12 times the fourth
    // derivative, stays near 1e-3 rad/s² where the press starts fastest, and the angles'
    // rounding to 1e-6 deg adds at most 4 x 1.7e-8 rad / h² = 8e-3 rad/s² (1 ms would make
    // that 9 times larger).
    // At GHJF the splines are C² (a triple knot): the jerk jumps, and differences across it
    // are only O(h) accurate, so the samples within h of it are left out.
    let s = 3;
    let h = t[s] - t[0];
    let t_g = summary(&out.join("summary.json"))
        .optimization
        .unwrap()
        .ghjf_time_s;
    let (mut worst, mut worst_force): (f64, f64) = (0.0, 0.0);
    for k in (s..t.len() - s).filter(|&k| (t[k] - t_g).abs() > h + 1e-9) {
        let d1 = |i: usize| (theta[i][k + s] - theta[i][k - s]) / (2.0 * h);
        let d2 = |i: usize| (theta[i][k + s] - 2.0 * theta[i][k] + theta[i][k - s]) / (h * h);
        let (posture, motion) = chain_motion(
            &model,
            Vec2::ZERO,
            [0, 1, 2].map(|i| theta[i][k]),
            [0, 1, 2].map(d1),
            [0, 1, 2].map(d2),
        );
        let loads = inverse_dynamics(&model, &posture, &motion);
        for j in 0..3 {
            worst = worst.max((loads[j].torque_nm - torque_cols[j][k]).abs());
        }
        worst_force = worst_force.max((loads[WRIST].force_n.y - force_y[k]).abs());
    }
    // 0.5 N m is 0.2 % of the planche torque (264 N m), 0.5 N of the body's 640 N weight:
    // the rounding above times the body's inertia about the wrist (about 60 kg m²) at most;
    // a torque from anything but these accelerations (a constant, a filtered or lagged
    // motion) is off by newton metres.
    assert!(worst < 0.5, "largest difference {worst} N m");
    assert!(worst_force < 0.5, "largest difference {worst_force} N");
}

#[test]
fn the_outputs_are_analyzes_plus_objective_and_solver() {
    let dir = scratch("optimize_like");
    let film = example("subject1.csv");
    let subject = example("subject1.toml");
    let out = dir.join("opt");
    let stdout = ok(&[
        "optimize",
        "--like",
        s(&film),
        "--subject",
        s(&subject),
        "--ghjf-share",
        "0.37",
        "--out",
        s(&out),
    ]);
    assert!(
        stdout.contains("optimal press, objective effort"),
        "{stdout}"
    );
    let analyzed = dir.join("film");
    analyze_example(1, &analyzed, &["--quiet"]);
    // The keys as written, not as typed: optimize's file holds every key of analyze's.
    let (a, o) = (
        json(&analyzed.join("summary.json")),
        json(&out.join("summary.json")),
    );
    for key in a.as_object().unwrap().keys() {
        assert!(
            o.get(key).is_some(),
            "summary.json lacks analyze's key {key}"
        );
    }
    let (a, o) = (
        summary(&analyzed.join("summary.json")),
        summary(&out.join("summary.json")),
    );
    assert!(a.objective.is_none() && a.solver.is_none() && a.optimization.is_none());
    assert_eq!(o.objective.unwrap().name, "effort");
    let solver = o.solver.unwrap();
    assert!(solver.converged && solver.iterations > 0 && solver.starts >= 1);
    assert_eq!(
        csv(&analyzed.join("timeseries.csv")).0,
        csv(&out.join("timeseries.csv")).0
    );
    // The film's posture at IP, its time and its hip angle at GHJF (the film's Table 1 and 2,
    // rounded there to 1e-3).
    let opt = o.optimization.unwrap();
    let (ip, ghjf) = (a.table1.ip.unwrap(), a.table1.ghjf.unwrap());
    let close = |x: f64, y: f64| (x - y).abs() < 1e-3;
    assert!(
        close(opt.time_s, a.table2.total_time_s.unwrap()),
        "{opt:?} {:?}",
        a.table2
    );
    assert!(close(opt.ip_hip_deg, ip.hip_angle_deg), "{opt:?} {ip:?}");
    assert!(close(opt.ip_shoulder_deg, ip.shoulder_angle_deg));
    assert!(close(opt.hip_min_deg, ghjf.hip_angle_deg));
    assert_eq!(opt.like.as_deref(), Some(s(&film)));
    // An option given overrides the film.
    ok(&[
        "optimize",
        "--like",
        s(&film),
        "--subject",
        s(&subject),
        "--ghjf-share",
        "0.37",
        "--time",
        "4",
        "--out",
        s(&out),
        "--quiet",
    ]);
    assert_eq!(
        summary(&out.join("summary.json"))
            .optimization
            .map(|o| o.time_s),
        Some(4.0)
    );
}

#[test]
fn a_free_share_is_no_worse_than_a_given_one() {
    let (fixed, _) = docstring_case("optimize_fixed_share", &["--quiet"]);
    let (free, _) = {
        let dir = scratch("optimize_free_share");
        let b = body(&dir);
        let out = dir.join("out");
        ok(&[
            "optimize",
            "--subject",
            s(&b),
            "--time",
            "5.5",
            "--ip-shoulder",
            "10",
            "--ip-hip",
            "90",
            "--hip-min",
            "35",
            "--ghjf-share",
            "free",
            "--starts",
            "2",
            "--out",
            s(&out),
            "--quiet",
        ]);
        (out, ())
    };
    let value = |d: &Path| summary(&d.join("summary.json")).objective.unwrap().value;
    let share = summary(&free.join("summary.json"))
        .optimization
        .unwrap()
        .ghjf_share;
    assert!(share > 0.05 && share < 0.95, "{share}");
    assert!(
        value(&free) <= value(&fixed) * 1.001,
        "{} vs {}",
        value(&free),
        value(&fixed)
    );
}

#[test]
fn the_peak_objective_lowers_the_peak() {
    let (effort, _) = docstring_case("optimize_peak_effort", &["--quiet"]);
    let (peak, _) = docstring_case("optimize_peak", &["--objective", "peak", "--quiet"]);
    let p = |d: &Path| {
        summary(&d.join("summary.json"))
            .peak_shoulder_pct_planche
            .abs()
    };
    let s = summary(&peak.join("summary.json"));
    let objective = s.objective.unwrap();
    assert_eq!(objective.name, "peak");
    // The epigraph SQP's first-order optimality (about 2e-6 here).
    let kkt = s.solver.unwrap().kkt_residual.unwrap();
    assert!(kkt < 1e-4, "{kkt}");
    // The reported peak (largest over the check instants) is the largest over the samples
    // to the resolution of the check instants (8 per span).
    let value = objective.value - 1e-3 * objective.effort_J_s;
    assert!(
        (100.0 * value - p(&peak)).abs() < 0.5,
        "{value} vs {}",
        p(&peak)
    );
    assert!(
        p(&peak) < p(&effort) - 1.0,
        "{} vs {}",
        p(&peak),
        p(&effort)
    );
}

#[test]
fn impossible_cases_say_why_and_exit_1() {
    let dir = scratch("optimize_errors");
    let b = body(&dir);
    let out = dir.join("out");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "optimize",
            "--subject",
            s(&b),
            "--ip-shoulder",
            "10",
            "--ghjf-share",
            "0.35",
            "--out",
            s(&out),
        ];
        args.extend_from_slice(extra);
        let o = handstand(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        text(&o).1
    };
    assert_eq!(
        run(&["--time", "5.5", "--ip-hip", "90", "--hip-min", "100"]),
        "error: cannot optimize the press: no press is possible: the smallest hip angle allowed (100.0°) is above the hip angle at IP (90.0°), but the hip may only close until GHJF\n"
    );
    assert!(
        run(&["--time", "5.5", "--ip-hip", "190", "--hip-min", "35"])
            .contains("beyond straight (180°)")
    );
    assert!(run(&["--ip-hip", "90", "--hip-min", "35", "--time", "0"])
        .contains("the press time must be a positive number (got 0)"));
    assert!(run(&["--time", "5.5", "--ip-hip", "90"]).contains("give --hip-min"));
    assert!(!out.exists(), "a failed run writes nothing");
    // Without --like the subject must give the lengths.
    let partial = dir.join("partial.toml");
    std::fs::write(&partial, "mass_kg = 65.0\n[arms]\nlength_m = 0.6\n").unwrap();
    let o = handstand(&[
        "optimize",
        "--subject",
        s(&partial),
        "--time",
        "5.5",
        "--ip-shoulder",
        "10",
        "--ip-hip",
        "90",
        "--hip-min",
        "35",
        "--ghjf-share",
        "0.35",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o).1;
    assert!(
        err.contains("partial.toml") && err.contains("trunk.length_m"),
        "{err}"
    );
    let o = handstand(&[
        "optimize",
        "--subject",
        s(&b),
        "--time",
        "5.5",
        "--ip-shoulder",
        "10",
        "--ip-hip",
        "90",
        "--hip-min",
        "35",
        "--ghjf-share",
        "1.2",
        "--out",
        s(&out),
    ]);
    assert!(text(&o).1.contains("strictly between 0 and 1 (got 1.2)"));
}

#[test]
fn a_press_in_half_a_second_is_solved_and_warned_about() {
    let (out, stdout) = case_in_time("optimize_half_second", "0.5", &[]);
    let want = "--time 0.5 s is outside the 2-12 s a press takes (the paper's films: 3.7-6.0 s); the torques are those of a movement no gymnast makes as a press";
    assert!(stdout.contains(&format!("warning: {want}")), "{stdout}");
    let got = summary(&out.join("summary.json"));
    assert!(got.warnings.iter().any(|w| w == want), "{:?}", got.warnings);
    // The movement is what was asked: far beyond a planche's effort.
    assert!(
        got.peak_shoulder_pct_planche.abs() > 150.0,
        "{}",
        got.peak_shoulder_pct_planche
    );
}

#[test]
fn a_film_cut_before_fp_gives_the_press_to_its_end_and_says_so() {
    // subject1 cut at GHJF (tests/data/messy/half_press.csv): the press like it starts at its
    // IP and lasts to its last frame, pikes no deeper than it, and the note says what was
    // assumed, on stderr even with --quiet and in summary.json.
    let messy = repo().join("tests/data/messy");
    let out = scratch("optimize_like_half_press");
    let o = handstand(&[
        "optimize",
        "--like",
        s(&messy.join("half_press.csv")),
        "--subject",
        s(&messy.join("half_press.toml")),
        "--ghjf-share",
        "free",
        "--out",
        s(&out),
        "-q",
    ]);
    let (_, stderr) = text(&o);
    assert!(o.status.success(), "{stderr}");
    let note = "FP not found: the press lasts as long as the film from its start to its end";
    assert!(stderr.contains(&format!("warning: {note}")), "{stderr}");
    let got = summary(&out.join("summary.json"));
    assert!(got.warnings.iter().any(|w| w == note), "{:?}", got.warnings);
    let film = summary(&{
        let dir = scratch("optimize_like_half_press_film");
        ok(&[
            "analyze",
            s(&messy.join("half_press.csv")),
            "--subject",
            s(&messy.join("half_press.toml")),
            "--out",
            s(&dir),
            "-q",
        ]);
        dir.join("summary.json")
    });
    // IP at 0.5 s, the film's last frame at 2.6875 s.
    let ip_s = film.phases.ip.map(|p| p.time_s).unwrap();
    assert!(film.phases.fp.is_none());
    let total = got.table2.total_time_s.unwrap();
    assert!(
        (total - (2.6875 - ip_s)).abs() < 0.02,
        "{total} vs {}",
        2.6875 - ip_s
    );
}
