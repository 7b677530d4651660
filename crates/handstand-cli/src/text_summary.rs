//! The short human-readable summary printed after an analysis.

use handstand::analysis::{Analysis, CutoffUsed};
use serde_json::Value;
use std::path::Path;

pub fn print_summary(a: &Analysis, s: &Value, out: &Path) {
    let input = s["input"].as_str().unwrap_or("");
    let tag = if s["synthetic"].as_bool() == Some(true) {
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
    let t = |k: usize| a.frames[k].time_s;
    println!(
        "  phases   IP {:.3} s   GHJF {:.3} s   FP {:.3} s",
        t(a.phases.ip),
        t(a.phases.ghjf),
        t(a.phases.fp)
    );
    println!(
        "  timing   total {:.2} s: {:.0} % IP to GHJF, {:.0} % GHJF to FP",
        a.timing.total_time_s, a.timing.pct_ip_to_ghjf, a.timing.pct_ghjf_to_fp
    );
    println!(
        "  {:<22}{:>8}{:>8}{:>8}",
        "angles (deg)", "IP", "GHJF", "FP"
    );
    let events = a.phase_frames().map(|(_, k)| a.phase_posture(k).rows());
    for r in 0..4 {
        let name = events[0][r].0;
        println!(
            "    {:<20}{:>8.1}{:>8.1}{:>8.1}",
            name,
            events[0][r].1.to_degrees(),
            events[1][r].1.to_degrees(),
            events[2][r].1.to_degrees()
        );
    }
    let peak = a.shoulder_peak();
    println!(
        "  shoulder peak {:.0} % of planche ({:.1} N m; planche {:.1} N m) at shoulder angle {:.0} deg",
        peak.pct_planche,
        a.frames[peak.frame].loads[1].torque_nm,
        a.planche_torque_nm,
        peak.shoulder_angle_rad.to_degrees()
    );
    println!(
        "  bar force peak {:.0} N = {:.2} body weights at {:.2} s",
        s["peak_bar_force_N"].as_f64().unwrap_or(f64::NAN),
        s["peak_bar_force_body_weights"]
            .as_f64()
            .unwrap_or(f64::NAN),
        s["peak_bar_force_time_s"].as_f64().unwrap_or(f64::NAN)
    );
    let b = &s["balance"];
    println!(
        "  balance  CM within {:.1} cm of the vertical through the wrist; mean CM x {:+.1} cm before GHJF, {:+.1} cm after",
        100.0 * a.max_cm_horizontal_m(),
        100.0 * b["mean_cm_x_ip_to_ghjf_m"].as_f64().unwrap_or(f64::NAN),
        100.0 * b["mean_cm_x_ghjf_to_fp_m"].as_f64().unwrap_or(f64::NAN)
    );
    if let Some(w) = s["warnings"].as_array() {
        for w in w {
            println!("  warning: {}", w.as_str().unwrap_or(""));
        }
    }
    println!(
        "  wrote {} and {}",
        out.join("timeseries.csv").display(),
        out.join("summary.json").display()
    );
}
