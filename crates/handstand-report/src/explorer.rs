//! The report's explorer: every press's film and simulation as JSON for the page's own
//! script (explorer.js, inline), which animates the stick figure and moves a cursor on that
//! press's curves. Decimated to at most `MAX_SAMPLES` samples a series at 4 significant
//! digits, so the page stays small; the figures and tables above hold the full data.

use crate::format::significant;
use crate::style::{look, Kind};
use crate::svg::Shape;
use crate::{press, StudiedPress};
use handstand::analysis::{Analysis, Frame};
use std::fmt::Write;

/// Samples a series keeps in the page at most.
pub const MAX_SAMPLES: usize = 200;
const DIGITS: usize = 4;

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

/// A quantity of a frame, as the explorer shows it.
type Quantity<'a> = dyn Fn(&Frame) -> f64 + 'a;

/// The quantities of one analysis, each a JSON array over `frames`.
fn series_json(a: &Analysis) -> String {
    let ph = press(a);
    let t0 = a.frames[ph.ip].time_s;
    let frames = sample_frames(a);
    let column = |get: &Quantity<'_>| {
        let values: Vec<String> = frames
            .iter()
            .map(|&k| significant(get(&a.frames[k]), DIGITS))
            .collect();
        format!("[{}]", values.join(","))
    };
    let rel = |f: &Frame, j: usize, y: bool| {
        let (p, w) = (f.posture.joints()[j], f.posture.wrist);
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
    let columns: [(&str, &Quantity<'_>); 13] = [
        ("t", &|f| f.time_s - t0),
        ("sx", &|f| rel(f, 1, false)),
        ("sy", &|f| rel(f, 1, true)),
        ("hx", &|f| rel(f, 2, false)),
        ("hy", &|f| rel(f, 2, true)),
        ("ax", &|f| rel(f, 3, false)),
        ("ay", &|f| rel(f, 3, true)),
        ("S", &|f| f.shoulder_angle_rad.to_degrees()),
        ("H", &|f| f.hip_angle_rad.to_degrees()),
        ("W", &|f| f.theta_rad[0].to_degrees()),
        ("T", &|f| f.shoulder_pct_planche),
        ("cmx", &|f| 100.0 * f.cm.x),
        ("cmy", &|f| 100.0 * f.cm.y),
    ];
    let body: Vec<String> = columns
        .iter()
        .map(|(name, get)| format!("\"{name}\":{}", column(get)))
        .collect();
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
                "{{\"id\":{},\"label\":{},\"synthetic\":{},\"completed\":{},\"color\":{},\"shape\":{},\"film\":{},\"simulation\":{}}}",
                json_string(&p.id),
                json_string(&p.label),
                p.synthetic,
                p.study.completed,
                json_string(l.color),
                json_string(shape(l.shape)),
                series_json(&p.study.film),
                series_json(&p.study.simulation)
            )
        })
        .collect();
    format!(
        "{{\"dash\":{{\"film\":{},\"simulation\":{}}},\"presses\":[{}]}}",
        json_string(Kind::Film.stroke().dasharray()),
        json_string(Kind::Simulation.stroke().dasharray()),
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
        "<h2 id=\"explore\">Explore each press</h2><p class=\"small\">Pick a press in each panel to put two side by side. Play or drag the slider: the stick figure (film solid, simulation dashed, wrist on the bar) moves, a cursor follows it on the curves of that press, and the readout gives the values at that moment.{synthetic}</p><noscript><p class=\"note\">The explorer needs JavaScript. Figures 2 to 8 and the tables above show the same data.</p></noscript><div class=\"explorer\" data-explorer=\"1\"></div><script type=\"application/json\" id=\"explorer-data\">{}</script><script>{SCRIPT}</script>",
        data_json(presses)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_strings_cannot_close_the_script() {
        assert_eq!(json_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
        assert_eq!(json_string("</script>"), "\"\\u003c/script>\"");
        assert_eq!(json_string("x\ny"), "\"x\\u000ay\"");
    }
}
