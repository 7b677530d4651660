//! `handstand study`, `simulate` and `make-examples` end to end.

mod common;
use common::*;

#[test]
fn study_writes_every_file_it_promises() {
    let out = scratch("study_smoke");
    let stdout = ok(&["study", "--out", s(&out)]);
    assert!(
        stdout.contains("SYNTHETIC") && stdout.contains("findings reproduced; of them"),
        "{stdout}"
    );
    for f in ["report.html", "table1.csv", "table2.csv"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    for fig in [
        "fig2_stick_figures",
        "fig3_angular_velocity",
        "fig4_center_of_mass",
        "fig5_balance_wrist_angle",
        "fig6_shoulder_torque",
        "fig6b_joint_torques",
        "fig7_hip_variants",
        "fig8_failed_press",
        "fig9_optimal_press",
        "fig10_flexibility",
        "fig11_utilisation",
        "fig12_bent_arms",
    ] {
        let svg = std::fs::read_to_string(out.join("figures").join(format!("{fig}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{fig}"
        );
        assert!(
            svg.contains("(deg") || svg.contains("0.5 m") || svg.contains("time from IP (s)"),
            "{fig}: axes carry units"
        );
    }
    for n in 1..=5 {
        for sub in [
            "film",
            "simulation",
            "simulation/hip_minus_5",
            "simulation/hip_minus_10",
            "optimal",
        ] {
            let d = out.join(format!("subject{n}")).join(sub);
            assert!(
                d.join("timeseries.csv").is_file() && d.join("summary.json").is_file(),
                "{}",
                d.display()
            );
        }
    }
    for arms in ["straight", "bent"] {
        let d = out.join("bent-arms").join(arms);
        let s = summary(&d.join("summary.json"));
        assert_eq!(s.variation.as_deref(), Some("bent-arm"));
        assert!(s.synthetic && d.join("timeseries.csv").is_file());
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("SYNTHETIC DATA") && html.matches("<figure>").count() == 12);
    assert!(html.contains("<h2 id=\"bent-arms\">Straight or bent arms</h2>"));
    assert!(html.contains("href=\"bent-arms/bent/summary.json\""));
    assert!(
        html.contains("The paper's open questions") && html.contains("per 10&deg; more flexion")
    );
    // A least-peak solve that stopped at its iteration limit is marked, and the note names it
    // with its KKT residual.
    let marked = html.matches("*</td>").count();
    let note = html
        .split("<p>* The solve stopped at its iteration limit")
        .nth(1);
    assert_eq!(marked > 0, note.is_some(), "{marked} marks");
    if let Some(note) = note {
        let named = note
            .split("</p>")
            .next()
            .unwrap()
            .matches("KKT residual")
            .count();
        assert_eq!(named, marked, "{note}");
    }
    // Subject 5, the press that did not complete: the best press from its IP stays within
    // the example capacities where the film does not.
    assert!(
        html.contains("Subject 5 (synthetic): did the press fail")
            && html.contains("Verdict: <b>coordination</b>"),
        "subject 5's verdict"
    );
    // The same question `handstand strength` asks (strength.rs pins its 0.59 and 1.40), its
    // times from IP.
    assert!(
        html.contains("the film needs up to 1.40 times its capacity")
            && html.contains("first beyond capacity at 1.66 s from IP")
            && html.contains("in its time needs 0.59"),
        "subject 5's strength answer"
    );
    // Every finding applies (one press failed, the others completed): none is n/a, all are
    // reproduced (issue 21), and each press is named in the findings as in the tables.
    assert!(
        stdout.contains("10 of 10 findings reproduced; of them 5 emerge from the model")
            && !stdout.contains("[n/a]")
            && !stdout.contains("[no ]"),
        "{stdout}"
    );
    assert!(
        html.contains("Subject 2 (synthetic) 33.")
            && html.contains("Subject 5 (synthetic) largest torque after GHJF")
            && !html.contains("subject5 largest"),
        "findings name the presses as the tables do"
    );
    assert_eq!(
        html.matches("http://").count(),
        html.matches("http://www.w3.org/2000/svg").count(),
        "self-contained: no URL but the SVG namespace (of the figures and the explorer's script)"
    );
    for claim in [
        "parabolic",
        "5 or 10 degrees",
        "within about 5 cm",
        "backward",
    ] {
        assert!(html.contains(claim), "report states the finding '{claim}'");
    }
}

/// Finds the row of a table CSV.
fn row<'a>(rows: &'a [Vec<String>], group: &str, parameter: &str) -> &'a [String] {
    rows.iter()
        .find(|r| r[0] == group && r[1] == parameter)
        .unwrap_or_else(|| panic!("{group} {parameter}"))
}

#[test]
fn study_tables_match_the_summaries_they_come_from() {
    let out = scratch("study_tables");
    ok(&["study", "--out", s(&out), "--quiet"]);
    let (h1, t1) = csv(&out.join("table1.csv"));
    let (h2, t2) = csv(&out.join("table2.csv"));
    for n in 1..=5 {
        for (kind, col) in [("film", "film"), ("simulation", "sim")] {
            let sm = summary(&out.join(format!("subject{n}/{kind}/summary.json")));
            let c1 = h1
                .iter()
                .position(|h| *h == format!("subject{n}_{col}"))
                .unwrap();
            let t = &sm.table1;
            for (event, at) in [("At IP", &t.ip), ("At GHJF", &t.ghjf), ("At FP", &t.fp)] {
                let at = at.as_ref().unwrap();
                for (param, k) in [
                    ("Wrist JA", at.wrist_angle_deg),
                    ("Shoulder JA", at.shoulder_angle_deg),
                    ("Hip JA", at.hip_angle_deg),
                    ("CM position", at.cm_angle_deg),
                ] {
                    let v: f64 = row(&t1, event, param)[c1].parse().unwrap();
                    assert_eq!(v, k, "subject{n} {kind} {event} {param}");
                }
            }
            let c2 = h2
                .iter()
                .position(|h| *h == format!("subject{n}_{col}"))
                .unwrap();
            for (param, k) in [
                ("Tot. time (TT)", sm.table2.total_time_s),
                ("% of TT from IP to GHJF", sm.table2.pct_ip_to_ghjf),
                ("% of TT from GHJF to FP", sm.table2.pct_ghjf_to_fp),
            ] {
                let v: f64 = row(&t2, "", param)[c2].parse().unwrap();
                assert_eq!(Some(v), k, "subject{n} {kind} {param}");
            }
        }
        // The film's 5-95 % band, as its summary.json gives it (the study's default draws).
        let film = summary(&out.join(format!("subject{n}/film/summary.json")));
        let bands = film.uncertainty.expect("the study draws bands by default");
        let band_columns = |header: &[String]| {
            let at = |suffix: &str| {
                header
                    .iter()
                    .position(|h| *h == format!("subject{n}_film_{suffix}"))
                    .unwrap()
            };
            (at("p05"), at("p95"))
        };
        let (lo1, hi1) = band_columns(&h1);
        let shoulder = &bands.table1.ghjf.shoulder_angle_deg;
        let cells = row(&t1, "At GHJF", "Shoulder JA");
        assert_eq!(cells[lo1].parse::<f64>().ok(), shoulder.p05);
        assert_eq!(cells[hi1].parse::<f64>().ok(), shoulder.p95);
        let (lo2, hi2) = band_columns(&h2);
        let total = &bands.table2.total_time_s;
        let cells = row(&t2, "", "Tot. time (TT)");
        assert_eq!(cells[lo2].parse::<f64>().ok(), total.p05);
        assert_eq!(cells[hi2].parse::<f64>().ok(), total.p95);
        assert!(total.p05 < total.p95, "subject{n}: {total:?}");
    }
}

/// examples/subject1.csv with its coordinates in centimetres, its comments kept.
fn subject1_in_cm(dir: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(example("subject1.csv")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with('#') || line.starts_with("time") {
            out.push_str(line);
        } else {
            let cells: Vec<String> = line
                .split(',')
                .enumerate()
                .map(|(i, c)| match i {
                    0 => c.to_string(),
                    _ => format!("{:.3}", 100.0 * c.parse::<f64>().unwrap()),
                })
                .collect();
            out.push_str(&cells.join(","));
        }
        out.push('\n');
    }
    let path = dir.join("press_cm.csv");
    std::fs::write(&path, out).unwrap();
    path
}

#[test]
fn a_study_of_ones_own_press_takes_its_reader_options() {
    // A press in centimetres among a command given --units mm: the press's units=cm wins,
    // and the film is the one analyze finds in metres.
    let dir = scratch("study_own_press");
    let (cm, subject) = (subject1_in_cm(&dir), example("subject1.toml"));
    let out = dir.join("out");
    let press = format!("{},{},units=cm", s(&cm), s(&subject));
    let stdout = ok(&[
        "study",
        "--press",
        &press,
        "--units",
        "mm",
        "--uncertainty",
        "0",
        "--hip-reduction",
        "5",
        "--out",
        s(&out),
    ]);
    let film = summary(&out.join("press_cm/film/summary.json"));
    let metres = dir.join("metres");
    ok(&[
        "analyze",
        s(&example("subject1.csv")),
        "--subject",
        s(&subject),
        "--out",
        s(&metres),
        "--quiet",
    ]);
    let analyzed = summary(&metres.join("summary.json"));
    assert!(
        (film.peak_shoulder_torque_Nm - analyzed.peak_shoulder_torque_Nm).abs() < 0.01,
        "{} vs {}",
        film.peak_shoulder_torque_Nm,
        analyzed.peak_shoulder_torque_Nm
    );
    // Named by its subject (the file says it is synthetic) in the text table and findings.
    assert!(stdout.contains("\n  subject1 (synthetic)  "), "{stdout}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("subject1 (synthetic) 37.0 %"),
        "findings name the press"
    );
    // No press failed and no bands were drawn: those two findings are n/a, not "no", and
    // the headline counts the eight others.
    assert!(
        stdout.contains("of 8 applicable findings reproduced; of them")
            && stdout.contains("; 2 n/a\n"),
        "{stdout}"
    );
    assert!(
        stdout.contains("    [n/a] In the failed press")
            && stdout.contains("    [n/a] The effect of a 5 or 10 degree"),
        "{stdout}"
    );
    assert_eq!(stdout.matches("[n/a]").count(), 2, "{stdout}");
    assert!(
        html.contains("<td class=\"na\" data-label=\"reproduced\">n/a</td>")
            && html.contains("no press in this study failed to reach the handstand"),
        "the report's n/a"
    );
}

#[test]
fn bad_press_options_name_the_argument_and_the_key() {
    let dir = scratch("study_bad_press");
    let out = dir.join("out");
    let (trial, subject) = (example("subject1.csv"), example("subject1.toml"));
    for (options, want) in [
        ("unit=cm", "unknown key 'unit'"),
        ("units=inch", "key 'units': invalid value 'inch'"),
        ("fps=32", "--fps"),
    ] {
        let press = format!("{},{},{options}", s(&trial), s(&subject));
        let msg = fails(&["study", "--press", &press, "--out", s(&out)]);
        assert!(msg.contains(want), "{options}: {msg}");
        if !options.starts_with("fps") {
            assert!(msg.contains(&format!("--press '{press}'")), "{msg}");
        }
        assert!(!out.exists());
    }
}

#[test]
fn the_examples_are_what_make_examples_writes() {
    let out = scratch("make_examples");
    ok(&["make-examples", "--out", s(&out)]);
    for n in 1..=5 {
        for ext in ["csv", "toml"] {
            let name = format!("subject{n}.{ext}");
            assert_eq!(
                std::fs::read_to_string(out.join(&name)).unwrap(),
                std::fs::read_to_string(example(&name)).unwrap(),
                "examples/{name} is stale: run `handstand make-examples`"
            );
        }
        let csv = std::fs::read_to_string(example(&format!("subject{n}.csv"))).unwrap();
        assert!(
            csv.starts_with("# SYNTHETIC"),
            "subject{n}.csv says it is synthetic"
        );
    }
}

#[test]
fn simulate_a_plan_with_hip_variants() {
    let out = scratch("simulate_plan");
    let stdout = ok(&[
        "simulate",
        "--plan",
        s(&example("plan.toml")),
        "--subject",
        s(&example("subject1.toml")),
        "--out",
        s(&out),
        "--hip-reduction",
        "5,10",
    ]);
    assert!(stdout.contains("SIMULATED"));
    let sm = summary(&out.join("summary.json"));
    assert!(sm.synthetic);
    assert!((sm.table2.total_time_s.unwrap() - 6.0).abs() < 1e-9);
    assert!((sm.table2.pct_ip_to_ghjf.unwrap() - 37.0).abs() < 0.01);
    assert!((sm.table1.ghjf.as_ref().unwrap().hip_angle_deg - 35.0).abs() < 1e-3);
    let v = sm.hip_variants.as_ref().unwrap();
    assert_eq!(v.len(), 2);
    for (variant, d) in v.iter().zip([5.0, 10.0]) {
        assert_eq!(variant.reduction_deg, d);
        let vs = summary(&out.join(&variant.folder).join("summary.json"));
        assert!((vs.table1.ghjf.unwrap().hip_angle_deg - (35.0 - d)).abs() < 1e-3);
        // Change in peak as the summary states it: variant peak minus base peak.
        let change = vs.peak_shoulder_pct_planche - sm.peak_shoulder_pct_planche;
        assert!((change - variant.peak_change_pct_points).abs() < 0.01);
    }
    assert!(out.join("figures/hip_variants.svg").is_file());
    // Same columns as analyze.
    let (h, _) = csv(&out.join("timeseries.csv"));
    let a = scratch("simulate_plan_analyze");
    analyze_example(1, &a, &["-q"]);
    assert_eq!(h, csv(&a.join("timeseries.csv")).0);
}

#[test]
fn simulate_like_a_film_writes_both_and_a_comparison() {
    let out = scratch("simulate_like");
    ok(&[
        "simulate",
        "--like",
        s(&example("subject3.csv")),
        "--subject",
        s(&example("subject3.toml")),
        "--out",
        s(&out),
        // At the film's 32 frames/s the simulation's frames fall on the film's phase times,
        // so their postures there are the film's exactly (at 100/s they fall up to 5 ms off,
        // a tenth of a degree where the shoulder turns fast at GHJF).
        "--sim-rate",
        "32",
        "-q",
    ]);
    let (film, sim) = (
        summary(&out.join("film/summary.json")),
        summary(&out.join("summary.json")),
    );
    assert!(film.synthetic, "the example film is synthetic too");
    let (f, m) = (&film.table1, &sim.table1);
    for (e, a, b) in [
        ("ip", &f.ip, &m.ip),
        ("ghjf", &f.ghjf, &m.ghjf),
        ("fp", &f.fp, &m.fp),
    ] {
        let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
        for (k, a, b) in [
            ("shoulder", a.shoulder_angle_deg, b.shoulder_angle_deg),
            ("hip", a.hip_angle_deg, b.hip_angle_deg),
        ] {
            assert!((a - b).abs() < 1e-3, "{e} {k}: {a} vs {b}");
        }
    }
    let (h, rows) = csv(&out.join("comparison.csv"));
    assert_eq!(h[0], "pct_of_press");
    assert_eq!(rows.len(), 101);
    assert!(
        out.join("figures/angular_velocity.svg").is_file()
            && out.join("figures/shoulder_torque.svg").is_file()
    );
}

#[test]
fn bad_plans_name_the_key() {
    let dir = scratch("simulate_bad");
    let base = std::fs::read_to_string(example("plan.toml")).unwrap();
    let cases = [
        (
            base.replace("pct_ip_to_ghjf = 37", "pct_ip_to_ghjf = 0"),
            "key 'pct_ip_to_ghjf'",
        ),
        (
            base.replace("time_s = 4.2", "time_s = 9"),
            "key 'via[1].time_s'",
        ),
        (
            base.replace("sample_rate_hz = 100", "sample_rate_hz = 100\nspeed = 2"),
            "speed",
        ),
        (
            base.replace(
                "shoulder_deg = 10\nhip_deg = 90",
                "shoulder_deg = 10\nhip_deg = 90\ncm_x_m = 0.3",
            ),
            "cannot be balanced",
        ),
    ];
    for (i, (plan_text, expected)) in cases.iter().enumerate() {
        let p = dir.join(format!("plan{i}.toml"));
        std::fs::write(&p, plan_text).unwrap();
        let o = handstand(&[
            "simulate",
            "--plan",
            s(&p),
            "--subject",
            s(&example("subject1.toml")),
            "--out",
            s(&dir.join("o")),
        ]);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(1), "{expected}: {err}");
        assert!(
            err.contains(&format!("plan{i}.toml")) && err.contains(expected),
            "{expected}: {err}"
        );
    }
    // A subject without link lengths cannot be simulated from a plan.
    let subj = dir.join("s.toml");
    std::fs::write(&subj, "mass_kg = 60\n").unwrap();
    let t = fails(&[
        "simulate",
        "--plan",
        s(&example("plan.toml")),
        "--subject",
        s(&subj),
        "--out",
        s(&dir.join("o")),
    ]);
    assert!(t.contains("key 'arms.length_m'"), "{t}");
}
