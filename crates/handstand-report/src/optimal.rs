//! The paper's open questions (its Discussion), answered in the report: the press of least
//! effort against the film and the paper-style simulation, and what more hip flexibility
//! would buy.

use crate::figures::torque_series;
use crate::format::{fixed, signed};
use crate::style::{look, Kind};
use crate::svg::{escape, Figure, LinePanel, Marker, Panel, Series};
use crate::{press, StudiedPress};
use handstand::analysis::Analysis;
use handstand::study::{OptimalAnswers, FLEXIBILITY_LIMITS_DEG};
use std::fmt::Write;

fn answered(presses: &[StudiedPress]) -> Vec<(&StudiedPress, &OptimalAnswers)> {
    presses
        .iter()
        .filter_map(|p| p.optimal.as_ref().ok().map(|o| (p, o)))
        .collect()
}

/// The two figures of the section, as (file name, SVG); none when no press has answers.
pub fn figures(presses: &[StudiedPress]) -> Vec<(String, Figure)> {
    let done = answered(presses);
    if done.is_empty() {
        return Vec::new();
    }
    let panels: Vec<Panel> = done
        .iter()
        .map(|(p, o)| {
            let l = look(presses, p);
            let g = &p.study.film.frames[press(&p.study.film).ghjf];
            Panel::Lines(LinePanel {
                title: p.label.clone(),
                x_label: "shoulder joint angle (deg)".into(),
                y_label: "shoulder torque (% of planche)".into(),
                x_range: Some((0.0, 200.0)),
                series: vec![
                    torque_series("film", &p.study.film, l, Kind::Film),
                    torque_series("simul", &p.study.simulation, l, Kind::Simulation),
                    torque_series("optimal", &o.optimal, l, Kind::Optimal),
                ],
                reference_y: vec![0.0],
                markers_x: vec![(g.shoulder_angle_rad.to_degrees(), "GHJF (film)".into())],
                ..Default::default()
            })
        })
        .collect();
    let torque_fig = Figure::new(
        "fig9",
        "Figure 9. The press of least effort",
        "Shoulder torque of the film (solid), of the paper-style simulation (simul, dashed) and of the effort-optimal press (optimal, dash-dot: from the film's IP to the handstand in the film's time, no deeper pike than the film's, GHJF when the optimization chooses, the CM held above the wrist). Model output for SYNTHETIC presses, not measurements.",
        panels,
        3,
    );
    let sweep = Panel::Lines(LinePanel {
        title: "least peak shoulder torque of any press".into(),
        x_label: "hip flexibility limit H_min (deg)".into(),
        y_label: "peak shoulder torque (% of planche)".into(),
        series: done
            .iter()
            .map(|(p, o)| {
                let l = look(presses, p);
                Series::new(
                    p.label.clone(),
                    o.flexibility
                        .iter()
                        .map(|f| (f.hip_min_deg, f.peak_pct_planche))
                        .collect(),
                    l.color,
                    Kind::Optimal.stroke(),
                )
                .with_marker(Marker::filled(l.shape))
            })
            .collect(),
        ..Default::default()
    });
    let sweep_fig = Figure::new(
        "fig10",
        "Figure 10. What more hip flexibility buys",
        "The smallest peak |shoulder torque| any press needs (the press that minimizes its peak; dash-dot, one colour and marker per press) from the film's IP to the handstand in the film's time when the hip may flex down to H_min (a smaller H_min: a more flexible gymnast), the GHJF share kept at the effort optimum's. Model output.",
        vec![sweep],
        1,
    );
    let mut out = vec![
        ("fig9_optimal_press.svg".into(), torque_fig),
        ("fig10_flexibility.svg".into(), sweep_fig),
    ];
    let utilisation: Vec<Panel> = presses
        .iter()
        .filter_map(|p| match &p.strength {
            Some(Ok(s)) => Some((p, s)),
            _ => None,
        })
        .map(|(p, s)| {
            let l = look(presses, p);
            let largest = |a: &Analysis, kind: Kind, label: &str| {
                let u = handstand::strength::utilisation_series(a, &s.capacities);
                let pr = press(a);
                let t0 = a.frames[pr.ip].time_s;
                Series::new(
                    label,
                    (pr.ip..=pr.fp)
                        .map(|k| {
                            (
                                a.frames[k].time_s - t0,
                                u[k].iter().copied().fold(0.0, f64::max),
                            )
                        })
                        .collect(),
                    l.color,
                    kind.stroke(),
                )
                .with_marker(Marker::filled(l.shape))
                .with_ghjf(pr.ghjf - pr.ip)
            };
            Panel::Lines(LinePanel {
                title: p.label.clone(),
                x_label: "time from IP (s)".into(),
                y_label: "largest utilisation (demand / capacity)".into(),
                series: vec![
                    largest(&p.study.film, Kind::Film, "film"),
                    largest(&s.best, Kind::Optimal, "best press"),
                ],
                reference_y: vec![1.0],
                ..Default::default()
            })
        })
        .collect();
    if !utilisation.is_empty() {
        out.push((
            "fig11_utilisation.svg".into(),
            Figure::new(
                "fig11",
                "Figure 11. Strength or coordination?",
                "The largest of the shoulder and hip joints' demand / capacity (flexion and extension, the example capacities of examples/capacity.toml, an estimate) for the press that did not complete and for the press from its IP to the handstand in its time that keeps that largest value smallest. Above 1: beyond capacity. Model output.",
                utilisation,
                2,
            ),
        ));
    }
    out
}

/// Percentage change of the optimal peak per 10° of extra flexion, over the sweep.
fn per_ten_degrees(o: &OptimalAnswers) -> Option<f64> {
    let (first, last) = (o.flexibility.first()?, o.flexibility.last()?);
    let span = last.hip_min_deg - first.hip_min_deg;
    (span > 0.0).then(|| 10.0 * (last.peak_pct_planche - first.peak_pct_planche) / span)
}

/// The section's HTML: the comparison table, the flexibility table, and the presses whose
/// questions could not be answered, with why.
pub fn section(presses: &[StudiedPress]) -> String {
    let mut out = String::from("<h2 id=\"questions\">The paper's open questions</h2><p>Prassas asks which coordination of shoulder and hip needs the least shoulder effort, and whether a hip flexion larger than the 5-10&deg; he simulated would reduce the shoulder torque substantially. Each press is optimized: the path of shoulder and hip angles from the film's IP to the handstand in the film's time that needs the least effort J = &int;(T<sub>wrist</sub>&sup2; + T<sub>shoulder</sub>&sup2; + T<sub>hip</sub>&sup2;)/T<sub>planche</sub>&sup2; dt, with the CM held above the wrist, the shoulders never going back, the pike closing then opening, and no deeper pike than the film's (<code>handstand optimize</code>). Model output, not measurements.</p>");
    let done = answered(presses);
    if !done.is_empty() {
        out.push_str(&crate::html::wide_table(""));
        out.push_str("<tr><th class=\"l\">press</th><th>peak film (% planche)</th><th>peak simul</th><th>peak optimal</th><th>impulse film (N m s)</th><th>impulse simul</th><th>impulse optimal</th><th>GHJF share film (%)</th><th>simul</th><th>optimal</th><th>effort J optimal (s)</th></tr>");
        for (p, o) in &done {
            let share = |a: &Analysis| a.timing.pct_ip_to_ghjf.unwrap_or(f64::NAN);
            let _ = write!(
                out,
                "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(&p.label),
                fixed(p.study.film.shoulder_peak().pct_planche, 0),
                fixed(p.study.simulation.shoulder_peak().pct_planche, 0),
                fixed(o.optimal.shoulder_peak().pct_planche, 0),
                fixed(p.study.film.shoulder_impulse_nms(), 0),
                fixed(p.study.simulation.shoulder_impulse_nms(), 0),
                fixed(o.optimal.shoulder_impulse_nms(), 0),
                fixed(share(&p.study.film), 0),
                fixed(share(&p.study.simulation), 0),
                fixed(100.0 * o.ghjf_share, 0),
                fixed(o.effort, 3)
            );
        }
        out.push_str("</table></div>");
        out.push_str(&crate::html::wide_table("The least peak |shoulder torque| (% of planche) any press needs within the hip flexibility limit H_min (the press that minimizes its peak), and its change per 10&deg; of extra flexion (a negative change: extra flexion lowers the peak)."));
        out.push_str("<tr><th class=\"l\">press</th>");
        for h in FLEXIBILITY_LIMITS_DEG {
            let _ = write!(out, "<th>H_min {h:.0}&deg;</th>");
        }
        out.push_str("<th>per 10&deg; more flexion</th></tr>");
        for (p, o) in &done {
            let _ = write!(out, "<tr><td class=\"l\">{}</td>", escape(&p.label));
            for h in FLEXIBILITY_LIMITS_DEG {
                match o.flexibility.iter().find(|f| f.hip_min_deg == h) {
                    Some(f) => {
                        let mark = if f.converged { "" } else { "*" };
                        let _ = write!(out, "<td>{}{mark}</td>", fixed(f.peak_pct_planche, 1));
                    }
                    None => out.push_str("<td>-</td>"),
                }
            }
            // Extra flexion lowers H_min: the change per 10 degrees lower.
            let _ = write!(
                out,
                "<td>{}</td></tr>",
                per_ten_degrees(o).map_or("-".into(), |d| signed(-d, 1))
            );
        }
        out.push_str("</table></div>");
        let stopped: Vec<String> = done
            .iter()
            .flat_map(|(p, o)| {
                o.flexibility.iter().filter(|f| !f.converged).map(|f| {
                    format!(
                        "{} at {:.0}&deg; (KKT residual {:.1e})",
                        escape(&p.label),
                        f.hip_min_deg,
                        f.kkt_residual
                    )
                })
            })
            .collect();
        if !stopped.is_empty() {
            let _ = write!(
                out,
                "<p>* The solve stopped at its iteration limit before meeting its convergence test ({}): its press meets every constraint, so the value is an upper bound of the least peak.</p>",
                stopped.join("; ")
            );
        }
    }
    for p in presses {
        match &p.strength {
            Some(Ok(s)) => {
                let _ = write!(
                    out,
                    "<p>{}: did the press fail for lack of strength or of coordination? Against the example capacities (<code>examples/capacity.toml</code>, an estimate), the film needs up to {:.2} times its capacity (most in {}; first beyond capacity at {:.2} s from IP, shoulder angle {:.0}&deg;); the best press from its IP to the handstand in its time needs {:.2}. Verdict: <b>{}</b>. With every capacity scaled by a factor between {:.2} and {:.2}, the verdict is <i>coordination</i>; below, <i>strength</i>; above, <i>feasible</i>.</p>",
                    escape(&p.label),
                    s.film.max_utilisation,
                    s.film.max_direction.name().replace('_', " "),
                    s.film.first_failure.map_or(f64::NAN, |k| p.study.film.frames[k].time_s - p.study.film.frames[press(&p.study.film).ip].time_s),
                    s.film.first_failure.map_or(f64::NAN, |k| p.study.film.frames[k].shoulder_angle_rad.to_degrees()),
                    s.best_check.max_utilisation,
                    s.verdict.name(),
                    s.coordination_scales.0,
                    s.coordination_scales.1
                );
            }
            Some(Err(e)) => {
                let _ = write!(
                    out,
                    "<p class=\"small\">{}: strength not assessed ({}).</p>",
                    escape(&p.label),
                    escape(&e.to_string())
                );
            }
            None => {}
        }
    }
    for p in presses {
        if let Err(e) = &p.optimal {
            let _ = write!(
                out,
                "<p class=\"small\">{}: no optimal press ({}).</p>",
                escape(&p.label),
                escape(&e.to_string())
            );
        }
    }
    out
}
