//! The short human-readable summary printed after an analysis.

use handstand::analysis::{Analysis, CutoffUsed};
use handstand_io::summary::{Summary, UncertaintySummary};
use std::path::Path;

pub fn print_summary(a: &Analysis, s: &Summary, out: &Path) {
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
    let peak = a.shoulder_peak();
    let (first, last) = a.movement_range();
    println!(
        "  shoulder peak {:.0} % of planche ({:.1} N m; planche {:.1} N m) at shoulder angle {:.0} deg{}",
        peak.pct_planche,
        a.frames[peak.frame].loads[1].torque_nm,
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
