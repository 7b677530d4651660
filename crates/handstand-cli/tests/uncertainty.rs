//! `analyze --uncertainty` on the example presses (issue 9, points 1-2).

mod common;
use common::*;

#[test]
fn bands_are_added_to_the_outputs_and_the_usual_columns_keep_their_order() {
    let plain = scratch("uncertainty_plain");
    analyze_example(4, &plain, &["--quiet"]);
    let banded = scratch("uncertainty_banded");
    let out = analyze_example(4, &banded, &["--uncertainty", "60", "--seed", "3"]);
    assert!(out.contains("band     peak 90 % band"), "{out}");
    assert!(out.contains("share of the peak's variance"), "{out}");
    let (h0, rows0) = csv(&plain.join("timeseries.csv"));
    let (h1, rows1) = csv(&banded.join("timeseries.csv"));
    assert_eq!(h1[..h0.len()], h0[..]);
    assert_eq!(h1.len(), h0.len() + 26);
    assert_eq!(h1[h0.len()], "cm_x_m_p05");
    assert_eq!(h1.last().unwrap(), "balance_theta1_deg_p95");
    assert_eq!(rows1[100][..h0.len()], rows0[100][..]);
    // The band holds the value at the frame where the torque is largest.
    let col = |name: &str| h1.iter().position(|h| h == name).unwrap();
    assert_eq!(summary(&plain.join("summary.json")).uncertainty, None);
    let s1 = summary(&banded.join("summary.json"));
    let u = s1.uncertainty.as_ref().unwrap();
    assert_eq!(u.draws, 60);
    assert_eq!(u.seed, 3);
    let p = &u.peak_shoulder_pct_planche;
    let (lo, hi) = (p.p05.unwrap(), p.p95.unwrap());
    assert!(lo < hi && hi - lo < 30.0, "{p:?}");
    let shares: f64 = u.sources.shares().iter().filter_map(|(_, x)| *x).sum();
    assert!((shares - 1.0).abs() < 1e-3, "{shares}");
    let hip = &u.table1.ghjf.hip_angle_deg;
    assert!(
        hip.p05.is_some() && hip.p05 <= hip.p50 && hip.p50 <= hip.p95,
        "{hip:?}"
    );
    assert!(u.table2.total_time_s.draws > 50);
    let k = (1..rows1.len())
        .max_by(|&a, &b| {
            let t = |r: usize| {
                rows1[r][col("T_shoulder_pct_planche")]
                    .parse::<f64>()
                    .unwrap()
            };
            t(a).total_cmp(&t(b))
        })
        .unwrap();
    let v = |c: &str| rows1[k][col(c)].parse::<f64>().unwrap();
    assert!(v("T_shoulder_pct_planche_p05") < v("T_shoulder_pct_planche_p95"));
}

#[test]
fn every_source_off_gives_zero_width_and_bad_values_are_refused() {
    let out = scratch("uncertainty_off");
    analyze_example(
        2,
        &out,
        &[
            "--quiet",
            "--uncertainty",
            "10",
            "--noise-mm",
            "0",
            "--segment-sd",
            "none",
            "--cutoff-sd",
            "0",
        ],
    );
    let s = summary(&out.join("summary.json"));
    let p = &s.uncertainty.as_ref().unwrap().peak_shoulder_pct_planche;
    assert_eq!(p.p05, p.p95);
    assert_eq!(p.p50, Some(s.peak_shoulder_pct_planche));
    for bad in [
        &["--uncertainty", "1"][..],
        &["--uncertainty", "10", "--segment-sd", "lots"],
        &["--seed", "4"],
    ] {
        let mut args = vec![
            "analyze".to_string(),
            s_(&example("subject2.csv")),
            "--subject".into(),
            s_(&example("subject2.toml")),
            "--out".into(),
            s_(&out),
        ];
        args.extend(bad.iter().map(|a| a.to_string()));
        let o = handstand(&args.iter().map(String::as_str).collect::<Vec<_>>());
        let (_, err) = text(&o);
        assert!(
            !o.status.success() && !err.contains("panicked"),
            "{bad:?}: {err}"
        );
    }
}

fn s_(p: &std::path::Path) -> String {
    p.display().to_string()
}

#[test]
fn the_study_shades_bands_gives_intervals_and_judges_the_hip_variants() {
    let out = scratch("uncertainty_study");
    let stdout = ok(&["study", "--out", s(&out), "--uncertainty", "40"]);
    assert!(
        stdout.contains("well within experimental error"),
        "{stdout}"
    );
    let svg = |f: &str| std::fs::read_to_string(out.join("figures").join(f)).unwrap();
    // One band per panel: three presses in Figure 6, two in Figure 7.
    assert_eq!(
        svg("fig6_shoulder_torque.svg").matches("<polygon").count(),
        3
    );
    assert_eq!(svg("fig7_hip_variants.svg").matches("<polygon").count(), 2);
    let (h, rows) = csv(&out.join("table1.csv"));
    let col = |name: &str| h.iter().position(|x| x == name).unwrap();
    for r in &rows {
        let v = |c: &str| r[col(c)].parse::<f64>().unwrap();
        assert!(v("subject1_film_p05") <= v("subject1_film_p95"), "{r:?}");
    }
    let ghjf_hip = rows
        .iter()
        .find(|r| r[0] == "At GHJF" && r[1] == "Hip JA")
        .unwrap();
    let v = |c: &str| ghjf_hip[col(c)].parse::<f64>().unwrap();
    assert!(v("subject1_film_p05") < v("subject1_film") + 5.0);
    assert!(v("subject1_film_p95") > v("subject1_film") - 5.0);
    let film = summary(&out.join("subject1/film/summary.json"));
    assert_eq!(film.uncertainty.map(|u| u.draws), Some(40));
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains("half the film's 90 % band"));

    let off = scratch("uncertainty_study_off");
    ok(&["study", "--out", s(&off), "--uncertainty", "0", "--quiet"]);
    let fig6 = std::fs::read_to_string(off.join("figures/fig6_shoulder_torque.svg")).unwrap();
    assert!(!fig6.contains("<polygon"));
    let (h, rows) = csv(&off.join("table2.csv"));
    let c = h.iter().position(|x| x == "subject2_film_p05").unwrap();
    assert!(rows.iter().all(|r| r[c].is_empty()));
}
