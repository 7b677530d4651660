//! The study report: one self-contained HTML page (inline CSS, SVG, data and script;
//! nothing fetched), readable offline, printable, and readable with scripts off (only the
//! explorer needs them). Fits a phone: tables scroll in their own box, figures scale.

use crate::findings::Finding;
use crate::format::fixed;
use crate::svg::{escape, Figure, Panel};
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
        "<h2 id=\"methods\">Methods</h2><ul class=\"small\"><li>Analysis: {filter}.</li><li>Segment parameters: each subject file's table (Dempster 1955 as tabulated by Winter unless it names another), scaled to the subject; link lengths from the subject file or the median digitized distances.</li><li>Phases: IP and FP where the trunk and legs start and stop turning ({:.0} % of the peak angular speed, sustained for {} s, then back to the rest minimum); GHJF at the smallest hip angle between them{override_note}.</li>{simulation}<li>Signs: counterclockwise positive with the gymnast facing +x; the planche needs a clockwise shoulder torque, so a flexor effort is a positive percentage of the planche.</li></ul>",
        100.0 * given.threshold,
        handstand::phases::MIN_MOVING_S
    )
}

const STYLE: &str = include_str!("report.css");

/// Opens the box a wide table scrolls in, after its caption (HTML; none if empty) and a line
/// (shown on a phone only) saying that it scrolls: a table cut off at the screen's edge looks
/// complete. The caption stays outside the box, so it wraps at the screen's width.
pub(crate) fn wide_table(caption_html: &str) -> String {
    let caption = if caption_html.is_empty() {
        String::new()
    } else {
        format!("<p class=\"small table-caption\">{caption_html}</p>")
    };
    format!("{caption}<p class=\"scroll-hint\">Wide table: swipe it sideways for every column.</p><div class=\"scroll\"><table>")
}

/// What the brackets of a table's cells are, when the study computed them.
fn band_caption(rows: &[TableRow], presses: &[StudiedPress]) -> String {
    let draws = presses
        .iter()
        .find_map(|p| p.film_bands.as_ref().map(|u| u.draws));
    match draws {
        Some(draws) if rows.iter().any(|r| r.intervals.iter().any(Option::is_some)) => format!(
            " Brackets [p05, p95]: the film value's 5th and 95th percentiles over {draws} draws of digitizing noise, segment parameters and table, cutoff and segment lengths (handstand analyze --uncertainty)."
        ),
        _ => String::new(),
    }
}

fn paper_table(
    out: &mut String,
    caption: &str,
    rows: &[TableRow],
    presses: &[StudiedPress],
    digits: usize,
) {
    out.push_str(&wide_table(&escape(&format!(
        "{caption}{}",
        band_caption(rows, presses)
    ))));
    out.push_str("<tr><th class=\"l\"></th><th class=\"l\">unit</th>");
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
                format!(
                    " <span class=\"small\">[{}, {}]</span>",
                    fixed(lo, digits),
                    fixed(hi, digits)
                )
            });
            let paper = paper.map_or(String::new(), |(pf, ps)| {
                format!(" <span class=\"small\">paper {pf} ({ps})</span>")
            });
            let _ = write!(
                out,
                "<td>{}{band} ({}){paper}</td>",
                fixed(*f, digits),
                fixed(*s, digits)
            );
        }
        out.push_str("</tr>");
    }
    out.push_str("</table></div>");
}

/// The study's straight and bent arms of one body, and where their files are.
pub struct ArmsSection {
    /// Whose body and which press, for people.
    pub label: String,
    /// The output folder of the two presses (`straight/` and `bent/` inside it).
    pub folder: String,
    pub comparison: handstand::study::ArmComparison,
}

/// The section that sets the straight and bent arms of one body side by side: a table of
/// their measures, and what bending the arms saves the shoulders and costs the elbows.
fn arms_section(arms: &ArmsSection) -> String {
    use handstand::study::ArmMeasures;
    let [straight, bent] = [&arms.comparison.straight, &arms.comparison.bent].map(ArmMeasures::of);
    let mut out = String::new();
    let _ = write!(
        out,
        "<h2 id=\"bent-arms\">Straight or bent arms</h2><p>{}, simulated twice on the four-link chain (forearms, upper arms, trunk, legs; docs/VARIATIONS.md): once with the elbows straight throughout, once with them bent to {} deg at GHJF, the shoulder and hip angles at IP, GHJF and FP, the timing and the balance the same. Bending the arms changes the peak shoulder torque from {} to {} % of the planche torque and the shoulder impulse from {} to {} N m s; the elbows then hold up to {} N m ({} % of their planche-style torque), against {} N m ({} %) with the arms straight. SIMULATED presses: model output, not measurements.</p>",
        escape(&arms.label),
        fixed(bent.least_elbow_angle_rad.to_degrees(), 0),
        fixed(straight.peak_shoulder_pct_planche, 0),
        fixed(bent.peak_shoulder_pct_planche, 0),
        fixed(straight.shoulder_impulse_nms, 0),
        fixed(bent.shoulder_impulse_nms, 0),
        fixed(bent.peak_elbow_torque_nm, 0),
        fixed(bent.peak_elbow_pct_planche, 0),
        fixed(straight.peak_elbow_torque_nm, 0),
        fixed(straight.peak_elbow_pct_planche, 0),
    );
    out.push_str("<div class=\"scroll\"><table class=\"cards\"><tr><th class=\"l\">arms</th><th>least elbow angle (deg)</th><th>peak shoulder (% planche)</th><th>shoulder impulse (N m s)</th><th>peak elbow torque (N m)</th><th>peak elbow (% of its planche)</th><th>elbow impulse (N m s)</th><th class=\"l\">files</th></tr>");
    for (name, folder, m) in [("straight", "straight", straight), ("bent", "bent", bent)] {
        let _ = write!(
            out,
            "<tr><td class=\"l claim\">{name}</td><td data-label=\"least elbow angle (deg)\">{}</td><td data-label=\"peak shoulder (% planche)\">{}</td><td data-label=\"shoulder impulse (N m s)\">{}</td><td data-label=\"peak elbow torque (N m)\">{}</td><td data-label=\"peak elbow (% of its planche)\">{}</td><td data-label=\"elbow impulse (N m s)\">{}</td><td class=\"l\" data-label=\"files\"><a href=\"{f}/{folder}/summary.json\">summary</a>, <code>timeseries.csv</code> beside it</td></tr>",
            fixed(m.least_elbow_angle_rad.to_degrees(), 1),
            fixed(m.peak_shoulder_pct_planche, 1),
            fixed(m.shoulder_impulse_nms, 1),
            fixed(m.peak_elbow_torque_nm, 1),
            fixed(m.peak_elbow_pct_planche, 1),
            fixed(m.elbow_impulse_nms, 1),
            f = escape(&arms.folder),
        );
    }
    out.push_str("</table></div>");
    out
}

pub fn report(
    presses: &[StudiedPress],
    table1: &[TableRow],
    table2: &[TableRow],
    findings: &[Finding],
    figures: &[(String, Figure)],
    arms: Option<&ArmsSection>,
    run: &RunInfo,
) -> String {
    let mut out = String::with_capacity(1 << 20);
    let synthetic = presses.iter().any(|p| p.synthetic);
    let _ = write!(out, "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>handstand study: press handstand biomechanics</title><style>{STYLE}</style></head><body>");
    let _ = write!(out, "<h1>Press handstand study</h1><nav class=\"small\"><a href=\"#findings\">Findings</a> &middot; <a href=\"#tables\">Tables</a> &middot; <a href=\"#figures\">Figures</a> &middot; <a href=\"#explore\">Explore each press</a> &middot; <a href=\"#questions\">Open questions</a> &middot; {}<a href=\"#methods\">Methods</a></nav>", if arms.is_some() { "<a href=\"#bent-arms\">Bent arms</a> &middot; " } else { "" });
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

    let _ = write!(out, "<h2 id=\"findings\">Findings of the paper, checked</h2><p>{}.</p><div class=\"scroll\"><table class=\"findings cards\"><tr><th class=\"l\">the paper finds</th><th class=\"l\">this run</th><th>reproduced</th><th class=\"l\">where it comes from</th><th class=\"l\">reproduced when</th></tr>", escape(&crate::findings::headline(findings)));
    for f in findings {
        let (class, word) = (f.verdict.class(), f.verdict.word());
        let _ = write!(out, "<tr><td class=\"l claim\">{}</td><td class=\"l small\" data-label=\"this run\">{}</td><td class=\"{class}\" data-label=\"reproduced\">{word}</td><td class=\"l small\" data-label=\"where it comes from\">{}</td><td class=\"l small\" data-label=\"reproduced when\">{}</td></tr>", escape(f.claim), escape(&crate::format::without_negative_zeros(&f.measured)), f.origin, escape(f.tolerance));
    }
    out.push_str("</table></div>");

    out.push_str("<h2 id=\"tables\">Table 1. Selected parameters</h2>");
    paper_table(&mut out, "Joint angles (JA) in degrees; CM position: degrees from the right horizontal, counterclockwise (90 = above the wrist). Film (simulation).", table1, presses, 1);
    out.push_str("<h2 id=\"table2\">Table 2. Temporal results</h2>");
    paper_table(
        &mut out,
        "Film, with the simulation in parentheses, as the paper prints them.",
        table2,
        presses,
        2,
    );

    out.push_str("<h2 id=\"figures\">Figures</h2><p class=\"small\">One colour and marker per press, one line style per kind of curve, in every figure and the explorer; where a figure shows both segments, the trunk is the heavy line with filled markers and the legs the light line with open markers. A ring marks each curve's GHJF.</p>");
    out.push_str("<ul class=\"key\">");
    for item in crate::style::key(presses) {
        let _ = write!(
            out,
            "<li>{}{}</li>",
            crate::svg::legend_sample(&item),
            escape(&item.label)
        );
    }
    out.push_str("</ul>");
    for (name, figure) in figures {
        let wide = matches!(figure.panels.first(), Some(Panel::Sticks(s)) if s.wide);
        let _ = write!(
            out,
            "<figure><p class=\"fig-title\">{}</p><div class=\"panels c{}{}\">{}</div><figcaption class=\"small\">{} File: <a href=\"figures/{name}\"><code>figures/{name}</code></a></figcaption></figure>",
            escape(&figure.title),
            figure.columns.min(figure.panels.len()).max(1),
            if wide { " wide" } else { "" },
            figure
                .render_panels()
                .iter()
                .map(|svg| if wide {
                    // A sequence stays wide enough to read and scrolls in its own box.
                    format!("<div class=\"scroll\">{svg}</div>")
                } else {
                    svg.clone()
                })
                .collect::<String>(),
            escape(&figure.caption),
            name = escape(name)
        );
    }

    out.push_str(&crate::explorer::section(presses));

    out.push_str(&crate::optimal::section(presses));
    if let Some(arms) = arms {
        out.push_str(&arms_section(arms));
    }

    out.push_str("<h2>Each press</h2><div class=\"scroll\"><table class=\"cards\"><tr><th class=\"l\">press</th><th>mass (kg)</th><th>planche torque (N m)</th><th>peak shoulder film (% planche)</th><th>peak simul</th><th>max |CM x| (cm)</th><th class=\"l\">files</th><th class=\"l\">warnings</th></tr>");
    for p in presses {
        let (f, s) = (&p.study.film, &p.study.simulation);
        let _ = write!(
            out,
            "<tr><td class=\"l claim\">{}{}</td><td data-label=\"mass (kg)\">{}</td><td data-label=\"planche torque (N m)\">{}</td><td data-label=\"peak shoulder film (% planche)\">{}</td><td data-label=\"peak simul\">{}</td><td data-label=\"max |CM x| (cm)\">{}</td><td class=\"l\" data-label=\"files\"><a href=\"{id}/film/summary.json\">film</a>, <a href=\"{id}/simulation/summary.json\">simulation</a> (<code>timeseries.csv</code> beside each)</td><td class=\"l small\" data-label=\"warnings\">{}</td></tr>",
            escape(&p.label),
            if p.synthetic && !p.label.to_ascii_lowercase().contains("synthetic") { " <b>(synthetic)</b>" } else { "" },
            fixed(f.model.total_mass_kg(), 1),
            fixed(f.planche_torque_nm, 1),
            fixed(f.shoulder_peak().pct_planche, 0),
            fixed(s.shoulder_peak().pct_planche, 0),
            fixed(100.0 * f.max_cm_horizontal_m(), 1),
            escape(&f.warnings.join("; ")),
            id = escape(&p.id)
        );
    }
    out.push_str("</table></div>");

    out.push_str(&methods(presses, run));
    out.push_str("</body></html>");
    out.push('\n');
    out
}
