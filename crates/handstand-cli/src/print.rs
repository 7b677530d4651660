//! What each command prints on success: a short summary for people (the files hold the rest).

use handstand::analysis::{Analysis, CutoffUsed};
use handstand::inverse_dynamics::SHOULDER;
use handstand::optimal_press::GhjfShare;
use handstand_app::optimize::{OptimizeArgs, OptimizeOutput};
use handstand_app::simulate::{hip_change, SimulateArgs, SimulateOutput};
use handstand_app::strength::{StrengthArgs, StrengthOutput};
use handstand_app::study::{StudyArgs, StudyOutput};
use handstand_app::video::{
    KeypointsArgs, KeypointsOutput, KEYPOINTS_CSV, KEYPOINTS_JSON, OVERLAY_DIR,
};
use handstand_io::summary::{Summary, UncertaintySummary};
use std::path::Path;

/// What `analyze` says of one trial: frames, phases, timing, angles, the peak, balance.
pub fn analysis(a: &Analysis, s: &Summary, out: &Path) {
    let input = &s.input;
    let tag = if s.synthetic {
        "  [SYNTHETIC press, not a measurement]"
    } else {
        ""
    };
    println!("{input}{tag}");
    let cutoff = match a.cutoff {
        CutoffUsed::None => "no filtering".to_string(),
        CutoffUsed::Hz(hz) => format!("{hz} Hz low-pass"),
        CutoffUsed::PerCoordinate(c) => format!(
            "residual-analysis cutoffs {:.1}-{:.1} Hz",
            c.iter().cloned().fold(f64::MAX, f64::min),
            c.iter().cloned().fold(0.0, f64::max)
        ),
    };
    println!(
        "  {} frames at {:.1} Hz, {cutoff}; body mass {:.1} kg, {} table{}",
        a.frames.len(),
        a.sample_rate_hz,
        a.model.total_mass_kg(),
        a.table_name,
        if a.mirrored {
            "; mirrored (gymnast faced -x)"
        } else {
            ""
        }
    );
    let event = |k: Option<usize>| {
        k.map_or("not found".into(), |k| {
            format!("{:.3} s", a.frames[k].time_s)
        })
    };
    println!(
        "  phases   IP {}   GHJF {}   FP {}",
        event(a.phases.ip),
        event(a.phases.ghjf),
        event(a.phases.fp)
    );
    let pct = |p: Option<f64>| p.map_or("-".into(), |p| format!("{p:.0} %"));
    println!(
        "  timing   total {}: {} IP to GHJF, {} GHJF to FP",
        a.timing
            .total_time_s
            .map_or("-".into(), |t| format!("{t:.2} s")),
        pct(a.timing.pct_ip_to_ghjf),
        pct(a.timing.pct_ghjf_to_fp)
    );
    println!(
        "  {:<22}{:>8}{:>8}{:>8}",
        "angles (deg)", "IP", "GHJF", "FP"
    );
    let events = a
        .phase_frames()
        .map(|(_, k)| k.map(|k| a.phase_posture(k).rows()));
    let cell = |e: &Option<[(&str, f64); 4]>, r: usize| {
        e.map_or("-".into(), |rows| format!("{:.1}", rows[r].1.to_degrees()))
    };
    for (r, name) in ["Wrist JA", "Shoulder JA", "Hip JA", "CM position"]
        .iter()
        .enumerate()
    {
        println!(
            "    {:<20}{:>8}{:>8}{:>8}",
            name,
            cell(&events[0], r),
            cell(&events[1], r),
            cell(&events[2], r)
        );
    }
    if let Some(elbow) = &s.elbow {
        let t1 = &s.table1;
        let e = |row: &Option<handstand_io::summary::Table1Row>| {
            row.and_then(|r| r.elbow_angle_deg)
                .map_or("-".into(), |d| format!("{d:.1}"))
        };
        println!(
            "    {:<20}{:>8}{:>8}{:>8}",
            "Elbow JA",
            e(&t1.ip),
            e(&t1.ghjf),
            e(&t1.fp)
        );
        if let Some(g) = &elbow.greatest_flexion {
            println!(
                "  elbow    most bent {:.1} deg at {:.3} s; torque peak {:.1} N m = {:.0} % of its planche ({:.1} N m) at {:.2} s",
                g.elbow_angle_deg,
                g.time_s,
                elbow.peak_torque_Nm,
                elbow.peak_pct_planche,
                elbow.planche_torque_Nm,
                elbow.peak_time_s
            );
        }
    }
    let peak = a.shoulder_peak();
    let (first, last) = a.movement_range();
    println!(
        "  shoulder peak {:.0} % of planche ({:.1} N m; planche {:.1} N m) at shoulder angle {:.0} deg{}",
        peak.pct_planche,
        a.frames[peak.frame].loads[SHOULDER].torque_nm,
        a.planche_torque_nm,
        peak.shoulder_angle_rad.to_degrees(),
        if a.phases.ip.is_some() && a.phases.fp.is_some() {
            String::new()
        } else {
            format!(
                " (over {:.3}-{:.3} s: IP or FP not found)",
                a.frames[first].time_s, a.frames[last].time_s
            )
        }
    );
    if let Some(u) = &s.uncertainty {
        print_band(u);
    }
    println!(
        "  bar force peak {:.0} N = {:.2} body weights at {:.2} s",
        s.peak_bar_force_N, s.peak_bar_force_body_weights, s.peak_bar_force_time_s
    );
    let b = &s.balance;
    let cm = |v: Option<f64>| v.map_or("-".into(), |x| format!("{:+.1} cm", 100.0 * x));
    println!(
        "  balance  CM within {:.1} cm of the vertical through the wrist; mean CM x {} before GHJF, {} after",
        100.0 * a.max_cm_horizontal_m(),
        cm(b.mean_cm_x_ip_to_ghjf_m),
        cm(b.mean_cm_x_ghjf_to_fp_m)
    );
    for w in &s.warnings {
        println!("  warning: {w}");
    }
    println!(
        "  wrote {} and {}",
        out.join("timeseries.csv").display(),
        out.join("summary.json").display()
    );
}

/// The peak's band from `--uncertainty`, the sources by their share of its variance, and
/// the notes (sources off, phases missing in some draws).
fn print_band(u: &UncertaintySummary) {
    let (p, nm) = (&u.peak_shoulder_pct_planche, &u.peak_shoulder_torque_Nm);
    let f = |v: Option<f64>| v.map_or("-".into(), |x| format!("{x:.1}"));
    println!(
        "  band     peak 90 % band {} to {} % of planche (median {} %; {} to {} N m); {} draws, seed {}",
        f(p.p05),
        f(p.p95),
        f(p.p50),
        f(nm.p05),
        f(nm.p95),
        u.draws,
        u.seed
    );
    let mut shares: Vec<(&str, f64)> = u
        .sources
        .shares()
        .into_iter()
        .filter_map(|(k, x)| x.map(|x| (k, x)))
        .collect();
    shares.sort_by(|a, b| b.1.total_cmp(&a.1));
    if !shares.is_empty() {
        let list: Vec<String> = shares
            .iter()
            .map(|(k, x)| format!("{} {:.0} %", k.replace('_', " "), 100.0 * x))
            .collect();
        println!(
            "  sources  share of the peak's variance: {}",
            list.join(", ")
        );
    }
    for n in &u.notes {
        println!("  note: {n}");
    }
}

/// What `optimize` says: the problem, the press's effort and peak, the solver, the warnings.
pub fn optimize(args: &OptimizeArgs, out: &OptimizeOutput) {
    let OptimizeOutput {
        problem: pb,
        press,
        analysis: a,
        summary,
        solve_s,
        ..
    } = out;
    let l = pb.model.links.map(|l| l.length_m);
    let peak = a.shoulder_peak();
    println!(
        "optimal press, objective {}  [model output, not a measurement]",
        press.objective.name()
    );
    println!(
        "  body {:.1} kg, links {:.3}/{:.3}/{:.3} m; T {:.2} s from IP (shoulder {:.1}, hip {:.1} deg) to the handstand, hip >= {:.1} deg",
        pb.model.total_mass_kg(), l[0], l[1], l[2], pb.time_s, pb.ip_shoulder_rad.to_degrees(), pb.ip_hip_rad.to_degrees(), pb.hip_min_rad.to_degrees()
    );
    println!(
        "  GHJF at {:.1} % of T ({:.3} s){}",
        100.0 * press.ghjf_share,
        press.ghjf_time_s,
        if matches!(pb.ghjf_share, GhjfShare::Free) {
            ", chosen by the optimization"
        } else {
            ""
        }
    );
    println!(
        "  effort J {:.4} s; peak shoulder torque {:.0} % of planche ({:.1} N m; planche {:.1} N m) at shoulder angle {:.0} deg; impulse {:.1} N m s",
        press.effort, peak.pct_planche, a.frames[peak.frame].loads[SHOULDER].torque_nm, a.planche_torque_nm, peak.shoulder_angle_rad.to_degrees(), a.shoulder_impulse_nms()
    );
    let r = &press.solver;
    println!(
        "  solver {} after {} iterations; {}/{} starts converged, spread {:.2e}; {:.3} s",
        if r.converged {
            "converged"
        } else {
            "did NOT converge"
        },
        r.iterations,
        r.converged_starts,
        r.starts,
        r.spread,
        solve_s
    );
    if let Some(f) = r.refinement {
        println!(
            "  transcription: {} spans, {} {:.5}; on {} spans {:.5} ({:.2} % apart)",
            pb.transcription.spans,
            press.objective.name(),
            press.objective_value,
            f.spans,
            f.value,
            100.0 * f.relative_change(press.objective_value)
        );
    }
    for w in &summary.warnings {
        println!("  warning: {w}");
    }
    println!(
        "  wrote {}/timeseries.csv and {}/summary.json",
        args.out.display(),
        args.out.display()
    );
}

/// What `strength` says: each motion's largest utilisation, the verdict, the notes.
pub fn strength(args: &StrengthArgs, out: &StrengthOutput) {
    let (film, answers) = (&out.film, &out.answers);
    println!(
        "{}  strength check  [model output, not a measurement]",
        args.trial.display()
    );
    let (fc, oc) = (&answers.film, &answers.best_check);
    let failure = match fc.first_failure {
        Some(k) => format!(
            "; exceeds capacity first at {:.2} s from IP, shoulder angle {:.0} deg",
            answers.film_time_s(film, k),
            film.frames[k].shoulder_angle_rad.to_degrees()
        ),
        None => String::new(),
    };
    println!(
        "  film          largest utilisation {:.2} ({}){failure}",
        fc.max_utilisation,
        fc.max_direction.name()
    );
    println!(
        "  best press    largest utilisation {:.2} ({})",
        oc.max_utilisation,
        oc.max_direction.name()
    );
    println!("  verdict       {}", answers.verdict.name());
    for n in &answers.notes {
        println!("  note: {n}");
    }
    println!(
        "  wrote {}/summary.json, {}/film/ and {}/optimal/",
        args.out.display(),
        args.out.display(),
        args.out.display()
    );
}

/// What `simulate` says: the simulation's timing and peak, the film's, each variant's change.
pub fn simulation(args: &SimulateArgs, out: &SimulateOutput) {
    let (label, sim) = (&out.label, &out.simulation);
    println!("{label}  [SIMULATED press: model output, not a measurement]");
    let t = &sim.timing;
    println!("  total {:.2} s, {:.0} % IP to GHJF; peak shoulder torque {:.0} % of planche at shoulder angle {:.0} deg", t.total_time_s.unwrap_or(f64::NAN), t.pct_ip_to_ghjf.unwrap_or(f64::NAN), sim.shoulder_peak().pct_planche, sim.shoulder_peak().shoulder_angle_rad.to_degrees());
    if let Some(film) = &out.film {
        println!(
            "  film: total {:.2} s, peak {:.0} % of planche",
            film.timing.total_time_s.unwrap_or(f64::NAN),
            film.shoulder_peak().pct_planche
        );
    }
    for v in &out.variants {
        println!(
            "  hip {} at GHJF: peak {:+.1} % of planche, impulse {:+.1} %",
            hip_change(v.reduction_deg),
            v.peak_change_pct_points,
            v.impulse_change_pct
        );
    }
    println!("  wrote {}", args.out.display());
}

/// What `study` says: each press's timing and peaks, the paper's findings, where it wrote.
pub fn study(args: &StudyArgs, out: &StudyOutput) {
    let studied = &out.studied;
    let synthetic = studied.iter().any(|p| p.synthetic);
    println!(
        "handstand study: {} presses{}",
        studied.len(),
        if synthetic {
            " (SYNTHETIC examples generated by the model, not measurements)"
        } else {
            ""
        }
    );
    println!(
        "  {:<26}{:>10}{:>10}{:>12}{:>12}",
        "press", "time (s)", "% to GHJF", "peak % pl.", "simul peak"
    );
    for p in studied {
        let (f, s) = (&p.study.film, &p.study.simulation);
        println!(
            "  {:<26}{:>10.2}{:>10.0}{:>12.0}{:>12.0}",
            p.label,
            f.timing.total_time_s.unwrap_or(f64::NAN),
            f.timing.pct_ip_to_ghjf.unwrap_or(f64::NAN),
            f.shoulder_peak().pct_planche,
            s.shoulder_peak().pct_planche
        );
    }
    println!(
        "  findings of the paper: {}",
        handstand_report::findings::headline(&out.findings)
    );
    for f in &out.findings {
        println!("    [{}] {} ({})", f.verdict.mark(), f.claim, f.origin);
    }
    println!("  wrote {} (report.html, table1.csv, table2.csv, figures/, one folder per press) in {:.0} ms", args.out.display(), out.elapsed_ms);
}

/// What `keypoints` says: the recording, the person, the times, where it wrote.
pub fn keypoints(args: &KeypointsArgs, out: &KeypointsOutput) {
    for line in out.keypoints.describe() {
        println!("{line}");
    }
    println!(
        "wrote {}, {} and {}/",
        args.out.join(KEYPOINTS_CSV).display(),
        args.out.join(KEYPOINTS_JSON).display(),
        args.out.join(OVERLAY_DIR).display()
    );
}
