//! The paper's Tables 1 and 2, film and simulation side by side, and beside them the
//! numbers the paper prints (`handstand::paper`) where it prints any.

use crate::StudiedPress;
use handstand::analysis::Analysis;
use handstand::paper::PaperTiming;
use handstand::uncertainty::{Counted, Uncertainty};

/// One row: a label, its unit, and per press the (film, simulation) values.
#[derive(Clone, Debug, PartialEq)]
pub struct TableRow {
    pub group: String,
    pub parameter: &'static str,
    pub unit: &'static str,
    pub values: Vec<(f64, f64)>,
    /// Per press, the film value's 5-95 % band, where the study computed bands.
    pub intervals: Vec<Option<(f64, f64)>>,
    /// Per press, the paper's (film, simulation) value for the gymnast it is modeled on:
    /// Table 2's for the built-in examples, None for a press of one's own and for every
    /// Table 1 row (its values were lost from the paper's text, see `handstand::paper`).
    pub paper: Vec<Option<(f64, f64)>>,
}

/// The rounded (p05, p95) of a band read off a press's bands.
fn interval(
    p: &StudiedPress,
    get: impl Fn(&Uncertainty) -> &Counted,
    convert: fn(f64) -> f64,
    digits: i32,
) -> Option<(f64, f64)> {
    let b = get(p.film_bands.as_ref()?).band?;
    Some((round(convert(b.p05), digits), round(convert(b.p95), digits)))
}

/// Rounds as `summary.json` does, so the tables equal the summaries they come from.
pub fn round(v: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (v * s).round() / s
}

/// Table 1: wrist, shoulder and hip joint angles and CM position at IP, GHJF and FP.
pub fn table1(presses: &[StudiedPress]) -> Vec<TableRow> {
    let mut rows = Vec::new();
    let Some(first) = presses.first() else {
        return rows;
    };
    for (e, (event, _)) in first.study.film.phase_frames().into_iter().enumerate() {
        for (r, (parameter, _)) in first
            .study
            .film
            .phase_posture(0)
            .rows()
            .into_iter()
            .enumerate()
        {
            let v = |a: &Analysis| {
                round(
                    a.phase_posture({
                        let p = crate::press(a);
                        [p.ip, p.ghjf, p.fp][e]
                    })
                    .rows()[r]
                        .1
                        .to_degrees(),
                    3,
                )
            };
            rows.push(TableRow {
                group: format!("At {event}"),
                parameter,
                unit: "deg",
                values: presses
                    .iter()
                    .map(|p| (v(&p.study.film), v(&p.study.simulation)))
                    .collect(),
                intervals: presses
                    .iter()
                    .map(|p| interval(p, |u| &u.table1[e][r], f64::to_degrees, 3))
                    .collect(),
                paper: vec![None; presses.len()],
            });
        }
    }
    rows
}

/// Table 2: total time and the shares before and after GHJF.
pub fn table2(presses: &[StudiedPress]) -> Vec<TableRow> {
    let row = |parameter,
               unit,
               digits,
               get: fn(&Analysis) -> f64,
               r: usize,
               printed: fn(&PaperTiming) -> f64| TableRow {
        paper: presses
            .iter()
            .map(|p| p.paper.map(|t| (printed(&t.film), printed(&t.simulation))))
            .collect(),
        intervals: presses
            .iter()
            .map(|p| interval(p, |u| &u.table2[r], |x| x, digits))
            .collect(),
        group: String::new(),
        parameter,
        unit,
        values: presses
            .iter()
            .map(|p| {
                (
                    round(get(&p.study.film), digits),
                    round(get(&p.study.simulation), digits),
                )
            })
            .collect(),
    };
    vec![
        row(
            "Tot. time (TT)",
            "s",
            4,
            |a| a.timing.total_time_s.unwrap_or(f64::NAN),
            0,
            |t| t.total_time_s,
        ),
        row(
            "% of TT from IP to GHJF",
            "%",
            2,
            |a| a.timing.pct_ip_to_ghjf.unwrap_or(f64::NAN),
            1,
            |t| t.pct_ip_to_ghjf,
        ),
        row(
            "% of TT from GHJF to FP",
            "%",
            2,
            |a| a.timing.pct_ghjf_to_fp.unwrap_or(f64::NAN),
            2,
            |t| t.pct_ghjf_to_fp,
        ),
    ]
}

/// CSV text: `group,parameter,unit,<id>_film,<id>_sim,<id>_film_p05,<id>_film_p95,...`
/// (the band cells empty where the study computed no bands), and after each press's band
/// `<id>_paper_film,<id>_paper_sim` when some row has a paper value (Table 2 of a study
/// with built-in examples; empty cells for a press the paper has no column for).
pub fn to_csv(rows: &[TableRow], presses: &[StudiedPress]) -> String {
    let with_paper = rows.iter().any(|r| r.paper.iter().any(Option::is_some));
    let mut out = String::from("group,parameter,unit");
    for p in presses {
        out.push_str(&format!(
            ",{0}_film,{0}_sim,{0}_film_p05,{0}_film_p95",
            p.id
        ));
        if with_paper {
            out.push_str(&format!(",{0}_paper_film,{0}_paper_sim", p.id));
        }
    }
    out.push('\n');
    let pair = |v: &Option<(f64, f64)>| v.map_or(",,".to_string(), |(a, b)| format!(",{a},{b}"));
    for r in rows {
        out.push_str(&format!("{},{},{}", r.group, r.parameter, r.unit));
        for (((f, s), i), paper) in r.values.iter().zip(&r.intervals).zip(&r.paper) {
            out.push_str(&format!(",{f},{s}"));
            out.push_str(&pair(i));
            if with_paper {
                out.push_str(&pair(paper));
            }
        }
        out.push('\n');
    }
    out
}
