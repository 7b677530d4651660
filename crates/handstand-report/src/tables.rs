//! The paper's Tables 1 and 2, film and simulation side by side, and beside them the
//! numbers the paper prints (`handstand::paper`) where it prints any.

use crate::StudiedPress;
use handstand::analysis::Analysis;
use handstand::paper::PaperTiming;
use handstand_io::summary::{
    summary, uncertainty_summary, BandSummary, ByEvent, Summary, SummaryContext, Table1Bands,
    Table1Row, Table2, Table2Bands,
};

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

/// The tables read each press as its `summary.json` reads, so that they equal the
/// summaries the study writes beside them: the film's (with its bands) and the simulation's.
struct Summaries {
    film: Summary,
    simulation: Summary,
}

fn summaries(presses: &[StudiedPress]) -> Vec<Summaries> {
    let of = |a: &Analysis| summary(a, &SummaryContext::default());
    presses
        .iter()
        .map(|p| {
            let mut film = of(&p.study.film);
            film.uncertainty = p.film_bands.as_ref().map(uncertainty_summary);
            Summaries {
                film,
                simulation: of(&p.study.simulation),
            }
        })
        .collect()
}

fn interval(b: &BandSummary) -> Option<(f64, f64)> {
    Some((b.p05?, b.p95?))
}

/// Table 1's rows: the paper's parameter names, with what each reads of a summary's
/// posture and of its bands.
type Table1Parameter = (
    &'static str,
    fn(&Table1Row) -> f64,
    fn(&Table1Bands) -> &BandSummary,
);
const TABLE1_PARAMETERS: [Table1Parameter; 4] = [
    ("Wrist JA", |r| r.wrist_angle_deg, |b| &b.wrist_angle_deg),
    (
        "Shoulder JA",
        |r| r.shoulder_angle_deg,
        |b| &b.shoulder_angle_deg,
    ),
    ("Hip JA", |r| r.hip_angle_deg, |b| &b.hip_angle_deg),
    ("CM position", |r| r.cm_angle_deg, |b| &b.cm_angle_deg),
];

/// The paper's events, with what each reads of a summary's table and bands.
type Event<T> = (&'static str, fn(&ByEvent<T>) -> &T);
const EVENTS_ROWS: [Event<Option<Table1Row>>; 3] =
    [("IP", |e| &e.ip), ("GHJF", |e| &e.ghjf), ("FP", |e| &e.fp)];
const EVENTS_BANDS: [Event<Table1Bands>; 3] =
    [("IP", |e| &e.ip), ("GHJF", |e| &e.ghjf), ("FP", |e| &e.fp)];

/// Table 1: wrist, shoulder and hip joint angles and CM position at IP, GHJF and FP.
pub fn table1(presses: &[StudiedPress]) -> Vec<TableRow> {
    let all = summaries(presses);
    let mut rows = Vec::new();
    for ((event, row_at), (_, bands_at)) in EVENTS_ROWS.iter().zip(EVENTS_BANDS) {
        for (parameter, value, band) in TABLE1_PARAMETERS {
            // Studied presses have all three phases (`crate::press`), so every row is there.
            let v = |s: &Summary| row_at(&s.table1).as_ref().map_or(f64::NAN, value);
            rows.push(TableRow {
                group: format!("At {event}"),
                parameter,
                unit: "deg",
                values: all.iter().map(|s| (v(&s.film), v(&s.simulation))).collect(),
                intervals: all
                    .iter()
                    .map(|s| {
                        let u = s.film.uncertainty.as_ref()?;
                        interval(band(bands_at(&u.table1)))
                    })
                    .collect(),
                paper: vec![None; presses.len()],
            });
        }
    }
    rows
}

/// Table 2: total time and the shares before and after GHJF.
pub fn table2(presses: &[StudiedPress]) -> Vec<TableRow> {
    let all = summaries(presses);
    let row = |parameter,
               unit,
               get: fn(&Table2) -> Option<f64>,
               band: fn(&Table2Bands) -> &BandSummary,
               printed: fn(&PaperTiming) -> f64| TableRow {
        paper: presses
            .iter()
            .map(|p| p.paper.map(|t| (printed(&t.film), printed(&t.simulation))))
            .collect(),
        intervals: all
            .iter()
            .map(|s| interval(band(&s.film.uncertainty.as_ref()?.table2)))
            .collect(),
        group: String::new(),
        parameter,
        unit,
        values: all
            .iter()
            .map(|s| {
                let v = |s: &Summary| get(&s.table2).unwrap_or(f64::NAN);
                (v(&s.film), v(&s.simulation))
            })
            .collect(),
    };
    vec![
        row(
            "Tot. time (TT)",
            "s",
            |t| t.total_time_s,
            |b| &b.total_time_s,
            |t| t.total_time_s,
        ),
        row(
            "% of TT from IP to GHJF",
            "%",
            |t| t.pct_ip_to_ghjf,
            |b| &b.pct_ip_to_ghjf,
            |t| t.pct_ip_to_ghjf,
        ),
        row(
            "% of TT from GHJF to FP",
            "%",
            |t| t.pct_ghjf_to_fp,
            |b| &b.pct_ghjf_to_fp,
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
