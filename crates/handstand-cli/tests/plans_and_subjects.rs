//! Subject and plan files that would give confident wrong numbers are refused, by the real
//! binary, with the key at fault; `--hip-reduction` takes negative values (a shallower pike)
//! and refuses reductions that leave no valid hip angle at GHJF.

mod common;
use common::*;
use std::path::{Path, PathBuf};

/// Writes `text` as `name` in `dir`.
fn file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `handstand analyze examples/subject1.csv` with the subject `text`; the one error line.
fn analyze_with_subject(test: &str, text: &str) -> (PathBuf, String) {
    let dir = scratch(test);
    let subject = file(&dir, "subject.toml", text);
    let trial = example("subject1.csv");
    let err = fails(&[
        "analyze",
        s(&trial),
        "--subject",
        s(&subject),
        "--out",
        s(&dir.join("out")),
    ]);
    (subject, err.trim_end().to_string())
}

/// `handstand simulate --plan PLAN --subject examples/subject1.toml --out DIR/out EXTRA...`.
fn simulate(dir: &Path, plan: &Path, extra: &[&str]) -> Vec<String> {
    let subject = example("subject1.toml");
    let mut args: Vec<String> = [
        "simulate",
        "--plan",
        s(plan),
        "--subject",
        s(&subject),
        "--out",
        s(&dir.join("out")),
    ]
    .map(String::from)
    .to_vec();
    args.extend(extra.iter().map(|a| a.to_string()));
    args
}

/// Runs `simulate` on the example plan with `from` replaced by `to`, expecting failure; the
/// plan file and the one error line. Nothing is written.
fn plan_fails(test: &str, from: &str, to: &str) -> (PathBuf, String) {
    let dir = scratch(test);
    let base = std::fs::read_to_string(example("plan.toml")).unwrap();
    assert!(base.contains(from), "{from}");
    let plan = file(&dir, "plan.toml", &base.replacen(from, to, 1));
    let args = simulate(&dir, &plan, &[]);
    let err = fails(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(!dir.join("out").exists(), "{test}: wrote output");
    (plan, err.trim_end().to_string())
}

#[test]
fn a_subject_value_of_the_wrong_type_names_its_key_line_and_types() {
    let (p, err) = analyze_with_subject("subject_type", "name = \"x\"\nmass_kg = \"68\"\n");
    assert_eq!(
        err,
        format!(
            "error: {}:2: key 'mass_kg': expected a number, found the string \"68\"",
            p.display()
        )
    );
    let (p, err) =
        analyze_with_subject("subject_unknown", "mass_kg = 68\n[legs]\nlenght_m = 0.9\n");
    assert_eq!(
        err,
        format!(
            "error: {}:3: key 'legs.lenght_m': unknown key (the keys here are length_m, mass_kg, inertia_kgm2, com_from_hip_m)",
            p.display()
        )
    );
}

#[test]
fn a_cm_outside_the_link_given_in_the_subject_is_refused_at_once() {
    let (p, err) = analyze_with_subject(
        "subject_com",
        "mass_kg = 68\n[legs]\nlength_m = 0.92\ncom_from_hip_m = 2.0\n",
    );
    assert_eq!(
        err,
        format!(
            "error: {}: key 'legs.com_from_hip_m': 2 m lies outside the 0.92 m legs link: its CM must lie between the hip (0 m) and the ankle (0.92 m)",
            p.display()
        )
    );
}

#[test]
fn a_cm_outside_the_link_measured_in_the_trial_is_refused_with_its_key() {
    let (subject, err) = analyze_with_subject(
        "subject_com_trial",
        "mass_kg = 68\n[legs]\ncom_from_hip_m = 2.0\n",
    );
    let trial = example("subject1.csv");
    // The key is the subject file's; the length it is checked against is the trial's.
    let head = format!(
        "error: {}: key 'legs.com_from_hip_m': 2 m lies outside the ",
        subject.display()
    );
    let tail = format!(
        " (the trial's lengths are the medians over the frames of {})",
        trial.display()
    );
    assert!(err.starts_with(&head) && err.ends_with(&tail), "{err}");
    // The length named is the trial's: the example legs are 0.92 m long.
    let length: f64 = err[head.len()..]
        .split(" m legs link")
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((length - 0.92).abs() < 0.005, "{err}");
}

#[test]
fn impossible_inertias_and_masses_are_refused() {
    let (p, err) = analyze_with_subject(
        "subject_inertia",
        "mass_kg = 68\n[trunk]\ninertia_kgm2 = -1.4\n",
    );
    assert_eq!(
        err,
        format!(
            "error: {}: key 'trunk.inertia_kgm2': must be a positive number (got -1.4)",
            p.display()
        )
    );
    let (p, err) = analyze_with_subject(
        "subject_masses",
        "mass_kg = 60\n[arms]\nmass_kg = 10\n[legs]\nmass_kg = 55\n",
    );
    assert_eq!(
        err,
        format!(
            "error: {}: key 'legs.mass_kg': the link masses given add up to 65 kg, more than the body mass (mass_kg = 60 kg)",
            p.display()
        )
    );
}

#[test]
fn a_plan_with_a_ghjf_hip_of_400_degrees_is_an_error() {
    let (p, err) = plan_fails("plan_hip_400", "hip_deg = 35", "hip_deg = 400");
    assert_eq!(
        err,
        format!(
            "error: {}: key 'ghjf.hip_deg': 400° is outside the hip's range, 10° to 210°",
            p.display()
        )
    );
}

#[test]
fn plan_angles_and_offsets_outside_their_ranges_name_the_key() {
    for (test, from, to, expected) in [
        (
            "plan_shoulder",
            "shoulder_deg = 180",
            "shoulder_deg = 250",
            "key 'fp.shoulder_deg': 250° is outside the shoulder's range, -60° to 200°",
        ),
        (
            "plan_ghjf_not_smallest",
            "hip_deg = 35",
            "hip_deg = 70",
            "key 'ghjf.hip_deg': 70° is not smaller than the hip angle at via[0] (62°): GHJF is the press's greatest hip flexion, its smallest hip angle",
        ),
        (
            "plan_cm_x",
            "cm_x_m = 0.015",
            "cm_x_m = 3.0",
            "key 'via[1].cm_x_m': must be an offset of less than 0.5 m from the wrist (got 3 m)",
        ),
        (
            "plan_via_time_type",
            "time_s = 4.2",
            "time_s = \"4.2\"",
            "key 'via[1].time_s': expected a number, found the string \"4.2\"",
        ),
    ] {
        let (p, err) = plan_fails(test, from, to);
        let line = if test == "plan_via_time_type" { ":38" } else { "" };
        assert_eq!(err, format!("error: {}{line}: {expected}", p.display()), "{test}");
    }
}

#[test]
fn a_negative_hip_reduction_is_a_shallower_pike() {
    let dir = scratch("hip_reduction_negative");
    let plan = example("plan.toml");
    let args = simulate(&dir, &plan, &["--hip-reduction", "-10,5"]);
    let stdout = ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(stdout.contains("  hip +10 deg at GHJF: peak "), "{stdout}");
    assert!(stdout.contains("  hip -5 deg at GHJF: peak "), "{stdout}");
    let v = summary(&dir.join("out/summary.json")).hip_variants.unwrap();
    assert_eq!(v[0].reduction_deg, -10.0);
    assert_eq!(v[0].folder, "hip_plus_10");
    assert_eq!(v[1].folder, "hip_minus_5");
    // The shallower variant's greatest hip flexion is 10 degrees more than the plan's 35.
    let variant = summary(&dir.join("out/hip_plus_10/summary.json"));
    let hip = variant.table1.ghjf.unwrap().hip_angle_deg;
    assert!((hip - 45.0).abs() < 0.01, "{hip}");
}

#[test]
fn hip_reductions_that_leave_no_valid_ghjf_are_refused() {
    let dir = scratch("hip_reduction_bad");
    let plan = example("plan.toml");
    for (value, problem) in [
        (
            "-30",
            "65° is not smaller than the hip angle at via[0] (62°): GHJF is the press's greatest hip flexion, its smallest hip angle",
        ),
        ("40", "-5° is outside the hip's range, 10° to 210°"),
    ] {
        let args = simulate(&dir, &plan, &["--hip-reduction", value]);
        let err = fails(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(
            err.trim_end(),
            format!(
                "error: --hip-reduction {value}: the hip angle at GHJF of {} would be invalid: {problem}",
                plan.display()
            )
        );
        assert!(!dir.join("out").exists(), "{value}: wrote output");
    }
    // Not a number: a usage error of clap (exit status 2) naming the option.
    for value in ["ten", "nan"] {
        let args = simulate(&dir, &plan, &["--hip-reduction", value]);
        let o = handstand(&args.iter().map(String::as_str).collect::<Vec<_>>());
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.starts_with(&format!(
                "error: invalid value '{value}' for '--hip-reduction <HIP_REDUCTION>': '{value}' is not a number of degrees"
            )),
            "{err}"
        );
    }
    let help = ok(&["simulate", "--help"]);
    assert!(
        help.contains("A negative reduction, e.g. -10, is a shallower pike"),
        "{help}"
    );
}

/// `handstand analyze examples/subject1.csv --subject SUBJECT --out DIR/out`, which must
/// succeed: what it prints, and its summary.json.
fn analyze_subject1(dir: &Path, subject: &Path) -> (String, handstand_io::summary::Summary) {
    let out = dir.join("out");
    let stdout = ok(&[
        "analyze",
        s(&example("subject1.csv")),
        "--subject",
        s(subject),
        "--out",
        s(&out),
    ]);
    (stdout, summary(&out.join("summary.json")))
}

#[test]
fn a_body_mass_in_pounds_is_a_warning_naming_the_key() {
    let dir = scratch("subject_pounds");
    let subject = file(
        &dir,
        "subject.toml",
        "name = \"Subject 1\"\nmass_kg = 158\n",
    );
    let (stdout, got) = analyze_subject1(&dir, &subject);
    let want = format!(
        "{}: key 'mass_kg': 158 kg is outside 20-150 kg, the body masses of people who press to a handstand; the torques scale with it. If it is in pounds, give mass_kg = 71.7.",
        subject.display()
    );
    assert!(stdout.contains(&format!("warning: {want}")), "{stdout}");
    assert!(got.warnings.contains(&want));
    // A plausible mass says nothing of the kind.
    let (quiet, _) = analyze_subject1(&dir, &example("subject1.toml"));
    assert!(!quiet.contains("mass_kg"), "{quiet}");
}

#[test]
fn link_lengths_that_are_not_the_statures_are_a_warning_naming_the_key() {
    let dir = scratch("subject_stature");
    let analyse = |stature: &str| {
        let subject = file(
            &dir,
            "subject.toml",
            &format!("mass_kg = 68\nstature_m = {stature}\n"),
        );
        let (_, got) = analyze_subject1(&dir, &subject);
        (subject, got.warnings)
    };
    // Subject 1's links (0.60, 0.53, 0.92 m) are those of a gymnast of about 1.8 m.
    let (_, fits) = analyse("1.78");
    assert!(!fits.iter().any(|w| w.contains("stature_m")), "{fits:?}");
    let (subject, child) = analyse("1.20");
    let stature: Vec<&String> = child.iter().filter(|w| w.contains("stature_m")).collect();
    assert_eq!(stature.len(), 3, "{child:?}");
    assert!(
        stature[1].starts_with(&format!(
            "{}: key 'stature_m': 1.2 m gives trunk of about 0.35 m (Winter's proportions), the trial's median is 0.5",
            subject.display()
        )),
        "{}",
        stature[1]
    );
}
