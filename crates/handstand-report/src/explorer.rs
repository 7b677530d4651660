//! The report's explorer: every press's film and simulation as JSON for the page's own
//! script (explorer.js, inline), which animates the stick figure and moves a cursor on that
//! press's curves. Decimated to at most `MAX_SAMPLES` samples a series at 4 significant
//! digits, so the page stays small; the figures and tables above hold the full data.

use crate::format::significant;
use crate::style::{look, Kind};
use crate::svg::Shape;
use crate::{press, StudiedPress};
use handstand::analysis::Analysis;
use handstand_io::columns::{column, Cell};
use std::fmt::Write;

/// Samples a series keeps in the page at most.
pub const MAX_SAMPLES: usize = 200;
const DIGITS: usize = 4;
/// Values smaller than this are round-off of an exact zero (in m, degrees, % or cm).
const ROUND_OFF: f64 = 1e-9;

const SCRIPT: &str = include_str!("explorer.js");

/// Frame indices from IP to FP: all of them when few, else `MAX_SAMPLES` spread evenly
/// with GHJF among them (so the cursor can stop exactly there).
pub fn sample_frames(a: &Analysis) -> Vec<usize> {
    let ph = press(a);
    let n = ph.fp - ph.ip + 1;
    if n <= MAX_SAMPLES {
        return (ph.ip..=ph.fp).collect();
    }
    let mut k: Vec<usize> = (0..MAX_SAMPLES - 1)
        .map(|i| ph.ip + (i * (n - 1)).div_ceil(MAX_SAMPLES - 2))
        .chain([ph.ghjf])
        .collect();
    k.sort_unstable();
    k.dedup();
    k
}

/// A JSON string literal; `<` escaped so that no text can close the script element.
fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '<' => out.push_str("\\u003c"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A quantity at a frame index, as the explorer shows it.
type Quantity<'a> = dyn Fn(usize) -> f64 + 'a;

/// One row of the readout (and one curve's data): a `timeseries.csv` column, whose name,
/// meaning and unit label it, shown under a short key and scaled to the unit shown.
struct Readout {
    key: &'static str,
    column: &'static str,
    scale: f64,
    /// The unit shown when it is not the column's own (the CM in cm, not m).
    unit: Option<&'static str>,
    decimals: usize,
}

const READOUT: [Readout; 6] = [
    Readout {
        key: "S",
        column: "shoulder_angle_deg",
        scale: 1.0,
        unit: None,
        decimals: 1,
    },
    Readout {
        key: "H",
        column: "hip_angle_deg",
        scale: 1.0,
        unit: None,
        decimals: 1,
    },
    Readout {
        key: "W",
        column: "theta1_deg",
        scale: 1.0,
        unit: None,
        decimals: 1,
    },
    Readout {
        key: "T",
        column: "T_shoulder_pct_planche",
        scale: 1.0,
        unit: None,
        decimals: 0,
    },
    Readout {
        key: "cmx",
        column: "cm_x_m",
        scale: 100.0,
        unit: Some("cm"),
        decimals: 1,
    },
    Readout {
        key: "cmy",
        column: "cm_y_m",
        scale: 100.0,
        unit: Some("cm"),
        decimals: 1,
    },
];

fn readout_column(r: &Readout) -> &'static handstand_io::columns::Column {
    column(r.column).expect("the readout names columns of timeseries.csv")
}

/// The readout's rows for the script: key, label (the column's meaning up to its
/// parenthesis), the full meaning, unit and decimals.
fn readout_json() -> String {
    let rows: Vec<String> = READOUT
        .iter()
        .map(|r| {
            let c = readout_column(r);
            let label = c.meaning.split(" (").next().unwrap_or(c.meaning);
            format!(
                "{{\"key\":{},\"label\":{},\"meaning\":{},\"unit\":{},\"decimals\":{}}}",
                json_string(r.key),
                json_string(label),
                json_string(c.meaning),
                json_string(r.unit.unwrap_or(c.unit)),
                r.decimals
            )
        })
        .collect();
    format!("[{}]", rows.join(","))
}

/// The quantities of one analysis, each a JSON array over `frames`.
fn series_json(a: &Analysis) -> String {
    let ph = press(a);
    let t0 = a.frames[ph.ip].time_s;
    let frames = sample_frames(a);
    let series = |get: &Quantity<'_>| {
        let values: Vec<String> = frames
            .iter()
            .map(|&k| {
                // A simulation balances its CM exactly: its round-off residue (1e-15) is 0.
                let v = get(k);
                significant(if v.abs() < ROUND_OFF { 0.0 } else { v }, DIGITS)
            })
            .collect();
        format!("[{}]", values.join(","))
    };
    let rel = |k: usize, j: usize, y: bool| {
        let posture = &a.frames[k].posture;
        let (p, w) = (posture.joints()[j], posture.wrist);
        if y {
            p.y - w.y
        } else {
            p.x - w.x
        }
    };
    let mut out = String::from("{");
    let _ = write!(
        out,
        "\"ghjf\":{},\"fp\":{},",
        significant(a.frames[ph.ghjf].time_s - t0, DIGITS),
        significant(a.frames[ph.fp].time_s - t0, DIGITS)
    );
    let geometry: [(&str, &Quantity<'_>); 7] = [
        ("t", &|k| a.frames[k].time_s - t0),
        ("sx", &|k| rel(k, 1, false)),
        ("sy", &|k| rel(k, 1, true)),
        ("hx", &|k| rel(k, 2, false)),
        ("hy", &|k| rel(k, 2, true)),
        ("ax", &|k| rel(k, 3, false)),
        ("ay", &|k| rel(k, 3, true)),
    ];
    let mut body: Vec<String> = geometry
        .iter()
        .map(|(name, get)| format!("\"{name}\":{}", series(get)))
        .collect();
    for r in &READOUT {
        let value = readout_column(r).value;
        let get = |k: usize| match value(a, k) {
            Cell::Number(v) => r.scale * v,
            Cell::Text(_) => f64::NAN,
        };
        body.push(format!("\"{}\":{}", r.key, series(&get)));
    }
    out.push_str(&body.join(","));
    out.push('}');
    out
}

/// The explorer's data: every press with its look, film and simulation.
pub fn data_json(presses: &[StudiedPress]) -> String {
    let shape = |s: Shape| match s {
        Shape::Circle => "circle",
        Shape::Square => "square",
        Shape::Triangle => "triangle",
        Shape::Diamond => "diamond",
        Shape::TriangleDown => "triangle-down",
    };
    let items: Vec<String> = presses
        .iter()
        .map(|p| {
            let l = look(presses, p);
            format!(
                "{{\"id\":{},\"label\":{},\"synthetic\":{},\"completed\":{},\"apparatus\":{},\"color\":{},\"shape\":{},\"film\":{},\"simulation\":{}}}",
                json_string(&p.id),
                json_string(&p.label),
                p.synthetic,
                p.study.completed,
                json_string(p.study.film.apparatus.name()),
                json_string(l.color),
                json_string(shape(l.shape)),
                series_json(&p.study.film),
                series_json(&p.study.simulation)
            )
        })
        .collect();
    format!(
        "{{\"dash\":{{\"film\":{},\"simulation\":{}}},\"readout\":{},\"presses\":[{}]}}",
        json_string(Kind::Film.stroke().dasharray()),
        json_string(Kind::Simulation.stroke().dasharray()),
        readout_json(),
        items.join(",")
    )
}

/// The explorer section: two panels the script fills, its data and the script; with
/// scripts off, a note says where the same data is.
pub fn section(presses: &[StudiedPress]) -> String {
    if presses.is_empty() {
        return String::new();
    }
    let synthetic = if presses.iter().any(|p| p.synthetic) {
        " SYNTHETIC presses: model output, not measurements."
    } else {
        ""
    };
    format!(
        "<h2 id=\"explore\">Explore each press</h2><p class=\"small\">Pick a press in each panel to put two side by side. Play or drag the slider: the stick figure (film solid, simulation dashed, the hands on a parallel bar's rail or on the floor, as the press declares) moves, a cursor follows it on the curves of that press, and the readout gives the values at that moment.{synthetic}</p><noscript><p class=\"note\">The explorer needs JavaScript. Figures 2 to 8 and the tables above show the same data.</p></noscript><div class=\"explorer\" data-explorer=\"1\"></div><script type=\"application/json\" id=\"explorer-data\">{}</script><script>{SCRIPT}</script>",
        data_json(presses)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readout_is_named_and_united_by_the_timeseries_columns() {
        let rows = readout_json();
        assert!(rows.starts_with("[{\"key\":\"S\",\"label\":\"Shoulder joint angle S\",\"meaning\":\"Shoulder joint angle S (0 arms along the trunk, 180 overhead)\",\"unit\":\"deg\",\"decimals\":1}"), "{rows}");
        assert!(rows.contains("{\"key\":\"cmx\",\"label\":\"Whole-body CM x\",\"meaning\":\"Whole-body CM x (0: above the wrist)\",\"unit\":\"cm\",\"decimals\":1}"), "{rows}");
        assert!(
            rows.contains(
                "\"key\":\"T\",\"label\":\"Shoulder torque as a share of the planche's\""
            ),
            "{rows}"
        );
        assert_eq!(rows.matches("\"key\"").count(), READOUT.len());
    }

    #[test]
    fn json_strings_cannot_close_the_script() {
        assert_eq!(json_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
        assert_eq!(json_string("</script>"), "\"\\u003c/script>\"");
        assert_eq!(json_string("x\ny"), "\"x\\u000ay\"");
    }
}
