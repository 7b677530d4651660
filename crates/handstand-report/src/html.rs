//! The study report: one self-contained HTML page (inline CSS and SVG, no scripts, nothing
//! fetched), readable offline and printable.

use crate::findings::Finding;
use crate::svg::escape;
use crate::tables::TableRow;
use crate::StudiedPress;
use std::fmt::Write;

/// What the report says about the run that produced it.
pub struct RunInfo {
    pub version: &'static str,
    pub elapsed_ms: f64,
    pub options: handstand::analysis::AnalysisOptions,
}

/// The Methods list, from the options and plans this run actually used.
fn methods(presses: &[StudiedPress], run: &RunInfo) -> String {
    use handstand::analysis::CutoffChoice;
    use handstand::profiles::Profile;
    let filter = match run.options.cutoff {
        CutoffChoice::None => "coordinates used unfiltered".to_string(),
        CutoffChoice::Hz(hz) => format!("coordinates low-passed at {hz} Hz by Winter's zero-lag second-order Butterworth"),
        CutoffChoice::Auto => "coordinates low-passed by Winter's zero-lag Butterworth at a cutoff per coordinate from residual analysis".to_string(),
    };
    let simulation = presses.first().map_or_else(String::new, |p| {
        let profile = match p.study.plan.profile {
            Profile::ConstantVelocity { edge_s } => format!("constant-velocity profile with {edge_s} s smoothstep edges"),
            Profile::MinimumJerk => "minimum-jerk profile".to_string(),
        };
        format!(
            "<li>Simulation: {profile}, {} samples/s, CM held above the wrist by the paper's Equation 2; a press that did not reach the handstand is simulated to a straight handstand, keeping its time to GHJF and giving {:.0} % of the total to the rest.</li>",
            p.study.plan.sample_rate_hz,
            100.0 * handstand::synthesis::SHARE_AFTER_GHJF_IF_INCOMPLETE
        )
    });
    let given = run.options.phases;
    let override_note =
        if given.ip_time_s.is_some() || given.ghjf_time_s.is_some() || given.fp_time_s.is_some() {
            ", except where times were given"
        } else {
            ""
        };
    format!(
        "<h2>Methods</h2><ul class=\"small\"><li>Analysis: {filter}.</li><li>Segment parameters: each subject file's table (Dempster 1955 as tabulated by Winter unless it names another), scaled to the subject; link lengths from the subject file or the median digitized distances.</li><li>Phases: IP and FP where the trunk and legs start and stop turning ({:.0} % of the peak angular speed, sustained for {} s, then back to the rest minimum); GHJF at the smallest hip angle between them{override_note}.</li>{simulation}<li>Signs: counterclockwise positive with the gymnast facing +x; the planche needs a clockwise shoulder torque, so a flexor effort is a positive percentage of the planche.</li></ul>",
        100.0 * given.threshold,
        handstand::phases::MIN_MOVING_S
    )
}

const STYLE: &str = "body{font-family:Helvetica,Arial,sans-serif;max-width:1400px;margin:1.5em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.7em;margin-bottom:.2em}h2{margin-top:1.6em;border-bottom:1px solid #ccc;padding-bottom:.2em}
.synthetic{background:#fff3cd;border:1px solid #e0b000;padding:.7em 1em;border-radius:4px;font-weight:bold}
table{border-collapse:collapse;margin:.6em 0;font-size:.92em}th,td{border:1px solid #ccc;padding:.3em .6em;text-align:right}
th{background:#f3f3f3}td.l,th.l{text-align:left}.yes{color:#087a3a;font-weight:bold}.no{color:#b00020;font-weight:bold}
figure{margin:1.2em 0}figure svg{max-width:100%;height:auto}.small{font-size:.88em;color:#555}code{background:#f4f4f4;padding:0 .2em}";

fn paper_table(
    out: &mut String,
    caption: &str,
    rows: &[TableRow],
    presses: &[StudiedPress],
    digits: usize,
) {
    let _ = write!(out, "<table><caption class=\"small\">{}</caption><tr><th class=\"l\"></th><th class=\"l\">unit</th>", escape(caption));
    for p in presses {
        let _ = write!(out, "<th>{}</th>", escape(&p.label));
    }
    out.push_str("</tr>");
    let mut group = "";
    for r in rows {
        if r.group != group && !r.group.is_empty() {
            group = &r.group;
            let _ = write!(
                out,
                "<tr><th class=\"l\" colspan=\"{}\">{}</th></tr>",
                presses.len() + 2,
                escape(group)
            );
        }
        let _ = write!(
            out,
            "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td>",
            escape(r.parameter),
            escape(r.unit)
        );
        for (((f, s), i), paper) in r.values.iter().zip(&r.intervals).zip(&r.paper) {
            let band = i.map_or(String::new(), |(lo, hi)| {
                format!(" <span class=\"small\">[{lo:.digits$}, {hi:.digits$}]</span>")
            });
            let paper = paper.map_or(String::new(), |(pf, ps)| {
                format!(" <span class=\"small\">paper {pf} ({ps})</span>")
            });
            let _ = write!(out, "<td>{f:.digits$}{band} ({s:.digits$}){paper}</td>");
        }
        out.push_str("</tr>");
    }
    out.push_str("</table>");
}

pub fn report(
    presses: &[StudiedPress],
    table1: &[TableRow],
    table2: &[TableRow],
    findings: &[Finding],
    figures: &[(String, String)],
    run: &RunInfo,
) -> String {
    let mut out = String::with_capacity(1 << 20);
    let synthetic = presses.iter().any(|p| p.synthetic);
    let _ = write!(out, "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>handstand study: press handstand biomechanics</title><style>{STYLE}</style></head><body>");
    out.push_str("<h1>Press handstand study</h1>");
    let _ = write!(out, "<p class=\"small\">handstand {} &middot; the model of Prassas (1988), <i>Biomechanical Model of the Press Handstand in Gymnastics</i>, Int. J. Sport Biomech. 4:326-341 &middot; {} press(es) &middot; computed in {:.0} ms</p>", run.version, presses.len(), run.elapsed_ms);
    if synthetic {
        let ids: Vec<&str> = presses
            .iter()
            .filter(|p| p.synthetic)
            .map(|p| p.id.as_str())
            .collect();
        let _ = write!(
            out,
            "<p class=\"synthetic\">SYNTHETIC DATA. The presses {} were generated by handstand's own model (<code>handstand make-examples</code>) after what the paper reports of its five gymnasts, with simulated digitizing noise. No public recording of a press exists: nothing here is a measurement of a real gymnast, and the agreement with the paper's findings shows what the model does, not what gymnasts do.</p>",
            escape(&ids.join(", "))
        );
    }
    let reductions: Vec<String> = presses.first().map_or_else(Vec::new, |p| {
        p.study
            .hip_variants
            .iter()
            .map(|v| format!("{}", v.reduction_deg))
            .collect()
    });
    let variants = if reductions.is_empty() {
        String::new()
    } else {
        format!(
            ", and simulated again with the hip angle at GHJF reduced by {} degrees",
            reductions.join(", ")
        )
    };
    let _ = write!(out, "<p>Each press is analysed as the paper analyses its films (filtered coordinates, Newton-Euler inverse dynamics of a three-link chain pinned at the wrist, shoulder torque as a percentage of the planche torque, the centre of mass relative to the wrist, the phases IP, GHJF and FP), then simulated as smoothly as possible through the same body configurations with the same timing, or for the built-in examples the paper's simulation timing (constant trunk and leg angular velocity within each phase, wrist angle solved to keep the CM exactly above the wrist){variants}.</p>");

    let _ = write!(out, "<h2>Findings of the paper, checked</h2><p>{}.</p><table><tr><th class=\"l\">the paper finds</th><th class=\"l\">this run</th><th>reproduced</th><th class=\"l\">where it comes from</th><th class=\"l\">reproduced when</th></tr>", escape(&crate::findings::headline(findings)));
    for f in findings {
        let (class, word) = if f.reproduced {
            ("yes", "yes")
        } else {
            ("no", "no")
        };
        let _ = write!(out, "<tr><td class=\"l\">{}</td><td class=\"l small\">{}</td><td class=\"{class}\">{word}</td><td class=\"l small\">{}</td><td class=\"l small\">{}</td></tr>", escape(f.claim), escape(&f.measured), f.origin, escape(f.tolerance));
    }
    out.push_str("</table>");

    out.push_str("<h2>Table 2. Temporal results</h2>");
    paper_table(
        &mut out,
        "Film, with the simulation in parentheses, as the paper prints them.",
        table2,
        presses,
        2,
    );
    out.push_str("<h2>Table 1. Selected parameters</h2>");
    paper_table(&mut out, "Joint angles (JA) in degrees; CM position: degrees from the right horizontal, counterclockwise (90 = above the wrist). Film (simulation).", table1, presses, 1);

    out.push_str("<h2>Figures</h2>");
    for (name, svg) in figures {
        let _ = write!(out, "<figure>{svg}<figcaption class=\"small\">File: <code>figures/{}</code></figcaption></figure>", escape(name));
    }

    out.push_str(&crate::optimal::section(presses));

    out.push_str("<h2>Each press</h2><table><tr><th class=\"l\">press</th><th>mass (kg)</th><th>planche torque (N m)</th><th>peak shoulder film (% planche)</th><th>peak simul</th><th>max |CM x| (cm)</th><th class=\"l\">files</th><th class=\"l\">warnings</th></tr>");
    for p in presses {
        let (f, s) = (&p.study.film, &p.study.simulation);
        let _ = write!(
            out,
            "<tr><td class=\"l\">{}{}</td><td>{:.1}</td><td>{:.1}</td><td>{:.0}</td><td>{:.0}</td><td>{:.1}</td><td class=\"l\"><a href=\"{id}/film/summary.json\">film</a>, <a href=\"{id}/simulation/summary.json\">simulation</a> (<code>timeseries.csv</code> beside each)</td><td class=\"l small\">{}</td></tr>",
            escape(&p.label),
            if p.synthetic && !p.label.to_ascii_lowercase().contains("synthetic") { " <b>(synthetic)</b>" } else { "" },
            f.model.total_mass_kg(),
            f.planche_torque_nm,
            f.shoulder_peak().pct_planche,
            s.shoulder_peak().pct_planche,
            100.0 * f.max_cm_horizontal_m(),
            escape(&f.warnings.join("; ")),
            id = escape(&p.id)
        );
    }
    out.push_str("</table>");

    out.push_str(&methods(presses, run));
    out.push_str("</body></html>");
    out.push('\n');
    out
}
