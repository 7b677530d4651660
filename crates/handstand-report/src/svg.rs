//! A small SVG plotting kit: line panels with "nice" axes and legends, stick-figure panels,
//! arranged in a grid. Consistent styling for every figure of a report. Every id a figure
//! defines starts with the figure's own id, so figures inlined in one page never share one.

use crate::format::fixed;
use handstand::apparatus::Apparatus;
use std::fmt::Write;

/// Okabe-Ito colours: distinguishable with the common colour-vision deficiencies.
pub const PALETTE: [&str; 7] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
];

const PANEL_W: f64 = 440.0;
/// A line panel's height without its legend: title and label row, a plot of `PLOT_H`, ticks
/// and axis label. Every plot of a figure has the same height, so shared scales line up.
const PANEL_H: f64 = MARGIN_T + PLOT_H + MARGIN_B;
const PLOT_H: f64 = 250.0;
/// A stick-figure sequence spans the width of three panels.
const WIDE_W: f64 = 3.0 * PANEL_W;
const WIDE_H: f64 = 320.0;
const MARGIN_L: f64 = 72.0;
const MARGIN_R: f64 = 16.0;
/// Room above the plot for the title and, below it, the labels of vertical markers (GHJF):
/// they sit above the frame, where no data is.
const MARGIN_T: f64 = 58.0;
/// Room below the plot for the tick labels and the axis label, before the legend.
const MARGIN_B: f64 = 48.0;
const FONT: &str = "font-family=\"Helvetica, Arial, sans-serif\"";
/// Text size (px) of a line panel's ticks, labels and legend. A panel is drawn 440 px wide
/// and shown down to about 380 px on a 400 px phone and 400 px in three columns at 1280 px:
/// 15 px stays at least 12 px on the page.
const TEXT_PX: f64 = 15.0;
const TITLE_PX: f64 = 16.0;
/// A stick-figure sequence (1330 px wide) is shown down to 1000 px (a phone scrolls it): its
/// text is larger to stay at least 12 px there.
const WIDE_TEXT_PX: f64 = 17.0;
/// Legend rows' spacing, per px of text.
const ROW_PER_PX: f64 = 1.35;
/// Share of the data's span left free above and below it: no peak touches the frame. (Along
/// x the curves run from IP to FP, edge to edge.)
const HEADROOM: f64 = 0.06;
/// Fewest ticks an axis shows.
const MIN_TICKS: usize = 4;
/// GHJF rings closer than this (px) would overlap: the first curve's (the film's) is drawn,
/// not a stack of them.
const RING_MERGE_PX: f64 = 2.0 * RING_R;
/// Radius (px) of the ring around a curve's GHJF.
const RING_R: f64 = 6.5;
/// Points of a drawn line closer than this (px, in x and in y) to the one before are left
/// out.
const MIN_STEP_PX: f64 = 0.8;
/// Markers along a curve (besides its GHJF ring).
const MARKERS_PER_CURVE: usize = 6;

/// How a line is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    Solid,
    Dashed,
    Dotted,
    SparseDotted,
    DashDot,
    DashDotDot,
}

impl Stroke {
    /// The SVG `stroke-dasharray` of the style ("" for solid).
    pub fn dasharray(self) -> &'static str {
        match self {
            Stroke::Solid => "",
            Stroke::Dashed => "7 4",
            Stroke::Dotted => "2 3",
            Stroke::SparseDotted => "2 7",
            Stroke::DashDot => "10 3 2 3",
            Stroke::DashDotDot => "10 3 2 3 2 3",
        }
    }
}

/// A marker's outline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Circle,
    Square,
    Triangle,
    Diamond,
    TriangleDown,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Marker {
    pub shape: Shape,
    pub filled: bool,
}

impl Marker {
    pub fn filled(shape: Shape) -> Self {
        Marker {
            shape,
            filled: true,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: &'static str,
    pub stroke: Stroke,
    pub width: f64,
    /// Drawn at a few places along the curve, so curves differ without colour.
    pub marker: Option<Marker>,
    /// Index into `points` of the curve's GHJF, ringed.
    pub ghjf: Option<usize>,
}

impl Series {
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: &'static str,
        stroke: Stroke,
    ) -> Self {
        Series {
            label: label.into(),
            points,
            color,
            stroke,
            width: 1.8,
            marker: None,
            ghjf: None,
        }
    }

    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }

    pub fn with_width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }

    pub fn with_ghjf(mut self, index: usize) -> Self {
        self.ghjf = Some(index);
        self
    }

    fn legend_item(&self) -> LegendItem {
        LegendItem {
            label: self.label.clone(),
            color: self.color,
            stroke: Some(self.stroke),
            width: self.width,
            marker: self.marker,
        }
    }
}

/// One legend entry: a line sample (with the curve's marker), or with no stroke the GHJF
/// ring.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendItem {
    pub label: String,
    pub color: &'static str,
    pub stroke: Option<Stroke>,
    pub width: f64,
    pub marker: Option<Marker>,
}

impl LegendItem {
    pub fn line(label: impl Into<String>, color: &'static str, stroke: Stroke, width: f64) -> Self {
        LegendItem {
            label: label.into(),
            color,
            stroke: Some(stroke),
            width,
            marker: None,
        }
    }

    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }

    /// The ring that marks each curve's GHJF.
    pub fn ghjf() -> Self {
        LegendItem {
            label: "GHJF of the curve".into(),
            color: "#000000",
            stroke: None,
            width: 1.5,
            marker: None,
        }
    }
}

/// One x-y plot.
#[derive(Clone, Debug, Default)]
pub struct LinePanel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    pub series: Vec<Series>,
    /// Horizontal reference lines (e.g. y = 0).
    pub reference_y: Vec<f64>,
    /// Vertical markers with a short label (e.g. GHJF).
    pub markers_x: Vec<(f64, String)>,
    /// Shaded bands under the series (e.g. the 5-95 % band of `--uncertainty`).
    pub bands: Vec<BandArea>,
}

impl LinePanel {
    fn legend_items(&self) -> Vec<LegendItem> {
        let mut items: Vec<LegendItem> = self.series.iter().map(Series::legend_item).collect();
        if self.series.iter().any(|s| s.ghjf.is_some()) {
            items.push(LegendItem::ghjf());
        }
        items
    }
}

/// A shaded band: (x, lower y, upper y) points, drawn as a translucent area.
#[derive(Clone, Debug)]
pub struct BandArea {
    pub points: Vec<(f64, f64, f64)>,
    pub color: &'static str,
}

/// A stick figure: joint positions (x, y) in metres, drawn as connected segments, wrist
/// first.
#[derive(Clone, Debug)]
pub struct Stick {
    pub joints: Vec<(f64, f64)>,
    pub color: &'static str,
    pub stroke: Stroke,
    pub width: f64,
    /// A head drawn beyond the shoulder, in line with the trunk (joints 1 and 2).
    pub head: bool,
    /// A label above the figures, over this one (IP, GHJF, FP).
    pub label: Option<String>,
}

/// Radius of the drawn head and its centre's distance beyond the shoulder (m): a schematic
/// head, no marker measured it.
const HEAD_R_M: f64 = 0.10;
const HEAD_OFFSET_M: f64 = 0.13;

#[derive(Clone, Debug, Default)]
pub struct StickPanel {
    pub title: String,
    pub sticks: Vec<Stick>,
    pub legend: Vec<LegendItem>,
    /// Spans three panels (a sequence spread left to right).
    pub wide: bool,
    /// What the hands are on: a bar's cross-section under each wrist, or the floor's line.
    pub apparatus: Apparatus,
}

impl StickPanel {
    /// (width, height) in px before the legend.
    fn size(&self) -> (f64, f64) {
        if self.wide {
            (WIDE_W, WIDE_H)
        } else {
            (PANEL_W, PANEL_H)
        }
    }

    fn text_px(&self) -> f64 {
        if self.wide {
            WIDE_TEXT_PX
        } else {
            TEXT_PX
        }
    }
}

#[derive(Clone, Debug)]
pub enum Panel {
    Lines(LinePanel),
    Sticks(StickPanel),
}

impl Panel {
    fn width(&self) -> f64 {
        match self {
            Panel::Sticks(s) => s.size().0,
            Panel::Lines(_) => PANEL_W,
        }
    }

    fn height(&self) -> f64 {
        match self {
            Panel::Sticks(s) => s.size().1,
            Panel::Lines(_) => PANEL_H,
        }
    }

    fn legend_items(&self) -> Vec<LegendItem> {
        match self {
            Panel::Lines(l) => l.legend_items(),
            Panel::Sticks(s) => s.legend.clone(),
        }
    }

    fn text_px(&self) -> f64 {
        match self {
            Panel::Lines(_) => TEXT_PX,
            Panel::Sticks(s) => s.text_px(),
        }
    }

    /// Height (px) of the panel's legend rows, below the panel.
    fn legend_space(&self) -> f64 {
        let px = self.text_px();
        legend_rows(&self.legend_items(), legend_width(self.width()), px) as f64 * ROW_PER_PX * px
    }
}

/// Escapes text for SVG and HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The tick step of an axis over `lo..hi`: the largest of 1, 2, 2.5 or 5 times a power of
/// ten that puts at least `MIN_TICKS` ticks on it (so at most about ten).
fn tick_step(lo: f64, hi: f64) -> f64 {
    let mag = 10f64.powf((hi - lo).log10().floor());
    let count = |step: f64| tick_indices(lo, hi, step).count();
    [1.0, 0.5, 0.25, 0.2, 0.1, 0.05, 0.025, 0.02, 0.01]
        .map(|m| m * mag)
        .into_iter()
        .find(|&step| count(step) >= MIN_TICKS)
        .unwrap_or(0.01 * mag)
}

/// Tick positions for an axis: steps of 1, 2, 2.5 or 5 times a power of ten, at least
/// `MIN_TICKS`.
pub fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(hi > lo) || !lo.is_finite() || !hi.is_finite() {
        return vec![lo];
    }
    let step = tick_step(lo, hi);
    tick_indices(lo, hi, step)
        .map(|k| k as f64 * step)
        .collect()
}

/// The multiples k of `step` with k step in `lo..=hi`, ends included despite round-off
/// (-0.3 / 0.1 is -2.9999999999999996).
fn tick_indices(lo: f64, hi: f64, step: f64) -> std::ops::RangeInclusive<i64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    first..=last
}

/// A tick's label, with as many decimals as its step has (0.25: two).
fn fmt_tick(v: f64, step: f64) -> String {
    let decimals = (0..6)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(6);
    fixed(v, decimals)
}

/// Smallest and largest finite value, if any.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |e, v| match e {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// An axis range for data spanning `extent`, `headroom` of the span left free on each side.
fn axis_range(extent: Option<(f64, f64)>, headroom: f64) -> (f64, f64) {
    let Some((lo, hi)) = extent else {
        return (0.0, 1.0);
    };
    if hi - lo < 1e-12 {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = headroom * (hi - lo);
    (lo - pad, hi + pad)
}

/// Width (px) of `text` at `px`: Helvetica's characters average about 0.55 em; a little
/// more, so that boxes placed apart by it stay apart.
fn text_width(text: &str, px: f64) -> f64 {
    0.58 * px * text.chars().count() as f64
}

fn dash(stroke: Stroke) -> String {
    match stroke.dasharray() {
        "" => String::new(),
        d => format!(" stroke-dasharray=\"{d}\""),
    }
}

/// Writes a marker of half-size `r` centred at (x, y).
fn marker(out: &mut String, x: f64, y: f64, m: Marker, color: &str, r: f64) {
    let fill = if m.filled { color } else { "white" };
    let paint = format!("fill=\"{fill}\" stroke=\"{color}\" stroke-width=\"1.3\"");
    let _ = match m.shape {
        Shape::Circle => write!(
            out,
            "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{r:.1}\" {paint}/>"
        ),
        Shape::Square => write!(
            out,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" {paint}/>",
            x - 0.9 * r,
            y - 0.9 * r,
            1.8 * r,
            1.8 * r
        ),
        Shape::Triangle | Shape::TriangleDown | Shape::Diamond => {
            let pts: Vec<(f64, f64)> = match m.shape {
                Shape::Triangle => vec![(0.0, -1.2), (1.1, 0.8), (-1.1, 0.8)],
                Shape::TriangleDown => vec![(0.0, 1.2), (1.1, -0.8), (-1.1, -0.8)],
                _ => vec![(0.0, -1.25), (1.0, 0.0), (0.0, 1.25), (-1.0, 0.0)],
            };
            // A path, not a polygon: polygons are the figures' shaded bands.
            let pts: Vec<String> = pts
                .iter()
                .map(|(dx, dy)| format!("{:.1},{:.1}", x + r * dx, y + r * dy))
                .collect();
            write!(out, "<path d=\"M{}Z\" {paint}/>", pts.join(" L"))
        }
    };
}

/// The ring around a curve's GHJF point.
fn ghjf_ring(out: &mut String, x: f64, y: f64) {
    let _ = write!(out, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{RING_R}\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.5\"/>");
}

/// Room for one legend entry: the line sample, a gap, the label at `px`, and spacing.
fn legend_item_width(label: &str, px: f64) -> f64 {
    44.0 + text_width(label, px)
}

/// Where each legend entry goes: (x offset from the legend's left edge, row), wrapping rows
/// at `width`.
fn legend_layout(items: &[LegendItem], width: f64, px: f64) -> Vec<(f64, usize)> {
    let (mut x, mut row) = (0.0, 0);
    items
        .iter()
        .map(|item| {
            let w = legend_item_width(&item.label, px);
            if x > 0.0 && x + w > width {
                x = 0.0;
                row += 1;
            }
            let at = (x, row);
            x += w;
            at
        })
        .collect()
}

/// Writes the legend with its first row's baseline at (x0, y0), rows wrapping at `width`,
/// its text at `px`.
fn legend(out: &mut String, x0: f64, y0: f64, width: f64, px: f64, items: &[LegendItem]) {
    for (item, (dx, row)) in items.iter().zip(legend_layout(items, width, px)) {
        let (x, y) = (x0 + dx, y0 + ROW_PER_PX * px * row as f64);
        match item.stroke {
            Some(stroke) => {
                let _ = write!(
                    out,
                    "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{}\" stroke-width=\"{}\"{}/>",
                    x, y - 4.0, x + 26.0, y - 4.0, item.color, item.width, dash(stroke)
                );
                if let Some(m) = item.marker {
                    marker(out, x + 13.0, y - 4.0, m, item.color, 3.6);
                }
            }
            None => ghjf_ring(out, x + 13.0, y - 4.0),
        }
        if item.label.is_empty() {
            continue;
        }
        let _ = write!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"{px}\" {FONT}>{}</text>",
            x + 31.0,
            y,
            escape(&item.label)
        );
    }
}

fn legend_rows(items: &[LegendItem], width: f64, px: f64) -> usize {
    legend_layout(items, width, px)
        .last()
        .map_or(0, |(_, row)| row + 1)
}

/// Width a panel's legend rows may take from the plot's left edge.
fn legend_width(panel_w: f64) -> f64 {
    panel_w - MARGIN_L - 8.0
}

fn panel_title(out: &mut String, ox: f64, oy: f64, px: f64, title: &str) {
    let _ = write!(
        out,
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"{px}\" font-weight=\"bold\" {FONT}>{}</text>",
        ox + 8.0,
        oy + 22.0,
        escape(title)
    );
}

/// Indices of `n` points at which to draw a curve's markers, spread evenly and shifted by
/// the curve's place so that markers of overlapping curves do not sit on each other.
fn marker_indices(len: usize, place: usize) -> Vec<usize> {
    if len == 0 {
        return Vec::new();
    }
    let shift = 0.5 + 0.17 * (place % 5) as f64;
    (0..MARKERS_PER_CURVE)
        .map(|j| {
            let f = (j as f64 + shift) / MARKERS_PER_CURVE as f64;
            ((f * len as f64) as usize).min(len - 1)
        })
        .collect()
}

/// A line's points (px) without those within `MIN_STEP_PX` of the point kept before them
/// in both directions: they change nothing a reader sees, and a simulation sampled at 100 Hz
/// would otherwise put several points on every pixel. The first and last points stay.
fn visible_points(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut kept: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for (i, &(x, y)) in points.iter().enumerate() {
        let last = i + 1 == points.len();
        match kept.last() {
            Some(&(kx, ky))
                if !last && (x - kx).abs() < MIN_STEP_PX && (y - ky).abs() < MIN_STEP_PX => {}
            _ => kept.push((x, y)),
        }
    }
    kept
}

impl LinePanel {
    /// The extent of what the panel draws along y: its curves, bands and reference lines.
    fn y_extent(&self) -> Option<(f64, f64)> {
        extent(
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|q| q.1))
                .chain(self.reference_y.iter().copied())
                .chain(
                    self.bands
                        .iter()
                        .flat_map(|b| b.points.iter().flat_map(|q| [q.1, q.2])),
                ),
        )
    }
}

/// The y range of each panel of a figure: its own where given, else one range shared by every
/// line panel with the same y label, so that panels of one quantity compare at a glance.
fn shared_y_ranges(panels: &[Panel]) -> Vec<Option<(f64, f64)>> {
    let shared_extent = |label: &str| {
        panels
            .iter()
            .filter_map(|p| match p {
                Panel::Lines(l) if l.y_range.is_none() && l.y_label == label => l.y_extent(),
                _ => None,
            })
            .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
    };
    panels
        .iter()
        .map(|p| match p {
            Panel::Lines(l) => Some(
                l.y_range
                    .unwrap_or_else(|| axis_range(shared_extent(&l.y_label), HEADROOM)),
            ),
            Panel::Sticks(_) => None,
        })
        .collect()
}

/// Where a vertical marker's label goes: centred above the frame on the marker's x, moved in
/// so that it stays over the plot (and the right margin). Returns the text's centre x.
fn marker_label_x(x: f64, label: &str, plot_left: f64, plot_right: f64) -> f64 {
    let half = text_width(label, TEXT_PX) / 2.0;
    x.max(plot_left + half).min(plot_right + MARGIN_R - half)
}

/// Draws a line panel over y range `(y0, y1)`; `clip` is the id of its clip path, unique in
/// the page.
fn line_panel(out: &mut String, ox: f64, oy: f64, p: &LinePanel, (y0, y1): (f64, f64), clip: &str) {
    let plot_w = PANEL_W - MARGIN_L - MARGIN_R;
    let plot_h = PLOT_H;
    let (x0, x1) = p.x_range.unwrap_or_else(|| {
        axis_range(
            extent(p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0))),
            0.0,
        )
    });
    let sx = |x: f64| ox + MARGIN_L + (x - x0) / (x1 - x0) * plot_w;
    let sy = |y: f64| oy + MARGIN_T + (1.0 - (y - y0) / (y1 - y0)) * plot_h;
    let inside = |x: f64, y: f64| x >= x0 && x <= x1 && y >= y0 && y <= y1;
    panel_title(out, ox, oy, TITLE_PX, &p.title);
    let _ = write!(out, "<clipPath id=\"{clip}\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{plot_w:.1}\" height=\"{plot_h:.1}\"/></clipPath>", sx(x0), sy(y1));
    let xt = nice_ticks(x0, x1);
    let yt = nice_ticks(y0, y1);
    let xstep = if xt.len() > 1 { xt[1] - xt[0] } else { 1.0 };
    let ystep = if yt.len() > 1 { yt[1] - yt[0] } else { 1.0 };
    for &t in &xt {
        let _ = write!(out, "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{2:.1}\" stroke=\"#e3e3e3\"/><text x=\"{0:.1}\" y=\"{3:.1}\" font-size=\"{TEXT_PX}\" text-anchor=\"middle\" {FONT}>{4}</text>", sx(t), sy(y0), sy(y1), sy(y0) + 20.0, fmt_tick(t, xstep));
    }
    for &t in &yt {
        let _ = write!(out, "<line x1=\"{1:.1}\" y1=\"{0:.1}\" x2=\"{2:.1}\" y2=\"{0:.1}\" stroke=\"#e3e3e3\"/><text x=\"{3:.1}\" y=\"{4:.1}\" font-size=\"{TEXT_PX}\" text-anchor=\"end\" {FONT}>{5}</text>", sy(t), sx(x0), sx(x1), sx(x0) - 6.0, sy(t) + 5.0, fmt_tick(t, ystep));
    }
    for &r in &p.reference_y {
        if r > y0 && r < y1 {
            let _ = write!(out, "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{2:.1}\" y2=\"{1:.1}\" stroke=\"#888\" stroke-width=\"1\"/>", sx(x0), sy(r), sx(x1));
        }
    }
    for (x, label) in &p.markers_x {
        if *x > x0 && *x < x1 {
            let _ = write!(out, "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{2:.1}\" stroke=\"#777\" stroke-dasharray=\"3 3\"/><text x=\"{3:.1}\" y=\"{4:.1}\" font-size=\"{TEXT_PX}\" text-anchor=\"middle\" fill=\"#444\" {FONT}>{5}</text>", sx(*x), sy(y0), sy(y1), marker_label_x(sx(*x), label, sx(x0), sx(x1)), sy(y1) - 7.0, escape(label));
        }
    }
    for b in &p.bands {
        let pts: Vec<&(f64, f64, f64)> = b
            .points
            .iter()
            .filter(|q| q.0.is_finite() && q.1.is_finite() && q.2.is_finite())
            .collect();
        // Along the upper edge and back along the lower one.
        let ring: Vec<String> = pts
            .iter()
            .map(|q| format!("{:.1},{:.1}", sx(q.0), sy(q.2)))
            .chain(
                pts.iter()
                    .rev()
                    .map(|q| format!("{:.1},{:.1}", sx(q.0), sy(q.1))),
            )
            .collect();
        if !ring.is_empty() {
            let _ = write!(out, "<polygon points=\"{}\" fill=\"{}\" fill-opacity=\"0.22\" stroke=\"none\" clip-path=\"url(#{clip})\"/>", ring.join(" "), b.color);
        }
    }
    let mut rings: Vec<(f64, f64)> = Vec::new();
    for (place, s) in p.series.iter().enumerate() {
        let finite: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|q| q.0.is_finite() && q.1.is_finite())
            .collect();
        let pixels: Vec<(f64, f64)> = finite.iter().map(|&(x, y)| (sx(x), sy(y))).collect();
        let mut d = String::with_capacity(pixels.len() * 14);
        for (i, (x, y)) in visible_points(&pixels).into_iter().enumerate() {
            let _ = write!(d, "{}{x:.1},{y:.1}", if i == 0 { "M" } else { " L" });
        }
        let _ = write!(out, "<path d=\"{d}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{} clip-path=\"url(#{clip})\"/>", s.color, s.width, dash(s.stroke));
        if let Some(m) = s.marker {
            for k in marker_indices(finite.len(), place) {
                let (x, y) = finite[k];
                if inside(x, y) {
                    marker(out, sx(x), sy(y), m, s.color, 3.4);
                }
            }
        }
        if let Some((x, y)) = s.ghjf.and_then(|k| s.points.get(k).copied()) {
            if x.is_finite() && y.is_finite() && inside(x, y) {
                push_ring(&mut rings, (sx(x), sy(y)));
            }
        }
    }
    for (x, y) in rings {
        ghjf_ring(out, x, y);
    }
    let _ = write!(out, "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{plot_w:.1}\" height=\"{plot_h:.1}\" fill=\"none\" stroke=\"#333\"/>", sx(x0), sy(y1));
    let _ = write!(
        out,
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"{TEXT_PX}\" text-anchor=\"middle\" {FONT}>{}</text>",
        sx(x0) + plot_w / 2.0,
        sy(y0) + 41.0,
        escape(&p.x_label)
    );
    let (lx, ly) = (ox + 18.0, sy(y1) + plot_h / 2.0);
    let _ = write!(out, "<text x=\"{lx:.1}\" y=\"{ly:.1}\" font-size=\"{TEXT_PX}\" text-anchor=\"middle\" transform=\"rotate(-90 {lx:.1} {ly:.1})\" {FONT}>{}</text>", escape(&p.y_label));
    legend(
        out,
        ox + MARGIN_L,
        oy + PANEL_H + TEXT_PX,
        legend_width(PANEL_W),
        TEXT_PX,
        &p.legend_items(),
    );
}

/// Adds a GHJF ring at `at` unless one is already drawn there: curves that share their GHJF
/// (a simulation and its hip variants) get one ring, not a stack of them.
fn push_ring(rings: &mut Vec<(f64, f64)>, at: (f64, f64)) {
    if !rings
        .iter()
        .any(|r| (r.0 - at.0).hypot(r.1 - at.1) < RING_MERGE_PX)
    {
        rings.push(at);
    }
}

/// A stick panel's title row and, below it, the row of the key frames' labels (IP, GHJF,
/// FP): above every figure, so that no label sits on a head or a limb.
const STICK_TITLE_Y: f64 = 24.0;
const STICK_LABELS_Y: f64 = 52.0;
const STICK_TOP: f64 = 62.0;
/// Room below the figures for the scale bar.
const STICK_BOTTOM: f64 = 30.0;
/// A parallel bar's cross-section (m): a rail about 5 cm across, its top under the wrist.
const BAR_R_M: f64 = 0.025;
const WRIST_ABOVE_BAR_M: f64 = 0.035;

fn stick_panel(out: &mut String, ox: f64, oy: f64, p: &StickPanel) {
    let (panel_w, panel_h) = p.size();
    let px = p.text_px();
    let plot_w = panel_w - MARGIN_L - MARGIN_R;
    let plot_h = panel_h - STICK_TOP - STICK_BOTTOM;
    let heads = p.sticks.iter().filter(|s| s.head).flat_map(|s| {
        head_centre(&s.joints)
            .map(|(x, y)| [(x - HEAD_R_M, y - HEAD_R_M), (x + HEAD_R_M, y + HEAD_R_M)])
            .into_iter()
            .flatten()
    });
    let below_wrist_m = match p.apparatus {
        Apparatus::ParallelBars => WRIST_ABOVE_BAR_M + 2.0 * BAR_R_M,
        Apparatus::Floor => 0.0,
    };
    let supports = p
        .sticks
        .iter()
        .filter_map(|s| s.joints.first())
        .map(|w| (w.0, w.1 - below_wrist_m));
    let all = p
        .sticks
        .iter()
        .flat_map(|s| s.joints.iter().copied())
        .chain(heads)
        .chain(supports);
    let (xl, xh) = extent(all.clone().map(|q| q.0)).unwrap_or((-1.0, 1.0));
    let (yl, yh) = extent(all.map(|q| q.1)).unwrap_or((-1.0, 1.0));
    // Equal scales on both axes: a metre is a metre.
    let scale = (plot_w / (xh - xl + 0.2)).min(plot_h / (yh - yl + 0.1));
    let cx = ox + MARGIN_L + plot_w / 2.0 - scale * (xl + xh) / 2.0;
    let cy = oy + STICK_TOP + plot_h / 2.0 + scale * (yl + yh) / 2.0;
    let px_at = |(x, y): (f64, f64)| (cx + scale * x, cy - scale * y);
    let _ = write!(
        out,
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"{}\" font-weight=\"bold\" {FONT}>{}</text>",
        ox + 8.0,
        oy + STICK_TITLE_Y,
        px + 1.0,
        escape(&p.title)
    );
    match p.apparatus {
        Apparatus::Floor => {
            let _ = write!(
                out,
                "<line x1=\"{:.1}\" y1=\"{cy:.1}\" x2=\"{:.1}\" y2=\"{cy:.1}\" stroke=\"#333\" stroke-width=\"3\"/>",
                cx + scale * (xl - 0.1),
                cx + scale * (xh + 0.1)
            );
        }
        Apparatus::ParallelBars => {
            for w in p.sticks.iter().filter_map(|s| s.joints.first()) {
                let (x, y) = px_at((w.0, w.1 - WRIST_ABOVE_BAR_M - BAR_R_M));
                let _ = write!(out, "<ellipse cx=\"{x:.1}\" cy=\"{y:.1}\" rx=\"{:.1}\" ry=\"{:.1}\" fill=\"#666\"/>", scale * BAR_R_M, scale * BAR_R_M);
            }
        }
    }
    for s in &p.sticks {
        let pts: Vec<String> = s
            .joints
            .iter()
            .map(|&j| {
                let (x, y) = px_at(j);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = write!(out, "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\" stroke-linecap=\"round\"{}/>", pts.join(" "), s.color, s.width, dash(s.stroke));
        if let Some(c) = s.head.then(|| head_centre(&s.joints)).flatten() {
            let (x, y) = px_at(c);
            let _ = write!(out, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{:.1}\" fill=\"white\" stroke=\"{}\" stroke-width=\"{}\"{}/>", scale * HEAD_R_M, s.color, s.width.min(2.0), dash(s.stroke));
        }
    }
    for s in &p.sticks {
        if let Some(label) = &s.label {
            let (l, r) = extent(s.joints.iter().map(|j| j.0)).unwrap_or((0.0, 0.0));
            let half = text_width(label, px) / 2.0;
            let x = (cx + scale * (l + r) / 2.0)
                .max(ox + MARGIN_L + half)
                .min(ox + panel_w - half);
            let _ = write!(out, "<text x=\"{x:.1}\" y=\"{:.1}\" font-size=\"{px}\" font-weight=\"bold\" text-anchor=\"middle\" {FONT}>{}</text>", oy + STICK_LABELS_Y, escape(label));
        }
    }
    // Scale bar of 0.5 m.
    let (bx, by) = (ox + MARGIN_L, oy + panel_h - STICK_BOTTOM + 14.0);
    let _ = write!(out, "<line x1=\"{bx:.1}\" y1=\"{by:.1}\" x2=\"{:.1}\" y2=\"{by:.1}\" stroke=\"#333\" stroke-width=\"2\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"{px}\" {FONT}>0.5 m</text>", bx + 0.5 * scale, bx + 0.5 * scale + 6.0, by + 5.0);
    legend(
        out,
        ox + MARGIN_L,
        oy + panel_h + px,
        legend_width(panel_w),
        px,
        &p.legend,
    );
}

/// Centre of the schematic head: beyond the shoulder (joint 1), on the line from the hip
/// (joint 2) through it.
fn head_centre(joints: &[(f64, f64)]) -> Option<(f64, f64)> {
    let (s, h) = (joints.get(1)?, joints.get(2)?);
    let (dx, dy) = (s.0 - h.0, s.1 - h.1);
    let n = dx.hypot(dy);
    (n > 1e-9).then(|| (s.0 + HEAD_OFFSET_M * dx / n, s.1 + HEAD_OFFSET_M * dy / n))
}

/// A figure: titled panels in a grid of `columns`, with a caption below. `id` (letters,
/// digits and '-') starts every id its SVG defines.
#[derive(Clone, Debug)]
pub struct Figure {
    pub id: String,
    pub title: String,
    pub caption: String,
    pub panels: Vec<Panel>,
    pub columns: usize,
}

impl Figure {
    pub fn new(
        id: impl Into<String>,
        title: impl Into<String>,
        caption: impl Into<String>,
        panels: Vec<Panel>,
        columns: usize,
    ) -> Self {
        Figure {
            id: id.into(),
            title: title.into(),
            caption: caption.into(),
            panels,
            columns,
        }
    }

    /// The whole figure as one SVG (title, panels, caption), for its file.
    pub fn render(&self) -> String {
        render_figure(
            &self.id,
            &self.title,
            &self.caption,
            &self.panels,
            self.columns,
        )
    }

    /// Each panel as an SVG of its own (ids `{id}-p{i}...`), for a page that lays the
    /// panels out itself and prints title and caption as text.
    pub fn render_panels(&self) -> Vec<String> {
        let y_ranges = shared_y_ranges(&self.panels);
        self.panels
            .iter()
            .zip(y_ranges)
            .enumerate()
            .map(|(i, (p, y_range))| {
                let id = format!("{}-p{i}", escape(&self.id));
                let (w, h) = (p.width() + 10.0, p.height() + p.legend_space() + 6.0);
                let mut out = String::new();
                let _ = write!(out, "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{id}\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\"><rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
                draw_panel(&mut out, 5.0, 0.0, p, y_range, &format!("{id}-clip"));
                out.push_str("</svg>");
                out
            })
            .collect()
    }
}

/// Draws a panel; a line panel over `y_range` (from `shared_y_ranges`).
fn draw_panel(
    out: &mut String,
    ox: f64,
    oy: f64,
    p: &Panel,
    y_range: Option<(f64, f64)>,
    clip: &str,
) {
    match p {
        Panel::Lines(l) => line_panel(
            out,
            ox,
            oy,
            l,
            y_range.unwrap_or_else(|| axis_range(l.y_extent(), HEADROOM)),
            clip,
        ),
        Panel::Sticks(s) => stick_panel(out, ox, oy, s),
    }
}

/// Renders panels in a grid of `columns`, with a figure title and a caption below. `id`
/// (letters, digits and '-') starts every id the figure defines.
pub fn render_figure(
    id: &str,
    title: &str,
    caption: &str,
    panels: &[Panel],
    columns: usize,
) -> String {
    let columns = columns.max(1).min(panels.len().max(1));
    let rows = panels.len().div_ceil(columns);
    let cell_w = panels.iter().map(Panel::width).fold(PANEL_W, f64::max);
    let cell_h = panels.iter().map(Panel::height).fold(0.0, f64::max);
    let legend_space = panels.iter().map(Panel::legend_space).fold(0.0, f64::max) + 6.0;
    let y_ranges = shared_y_ranges(panels);
    let caption_lines = wrap(caption, (columns as f64 * cell_w / 6.4) as usize);
    let width = columns as f64 * cell_w + 20.0;
    let height =
        40.0 + rows as f64 * (cell_h + legend_space) + 18.0 * caption_lines.len() as f64 + 16.0;
    let mut out = String::new();
    let _ = write!(out, "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{}\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\">", escape(id));
    let _ = write!(out, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = write!(
        out,
        "<text x=\"12\" y=\"26\" font-size=\"17\" font-weight=\"bold\" {FONT}>{}</text>",
        escape(title)
    );
    for (i, (p, y_range)) in panels.iter().zip(y_ranges).enumerate() {
        let (ox, oy) = (
            10.0 + (i % columns) as f64 * cell_w,
            36.0 + (i / columns) as f64 * (cell_h + legend_space),
        );
        draw_panel(
            &mut out,
            ox,
            oy,
            p,
            y_range,
            &format!("{}-clip{i}", escape(id)),
        );
    }
    let y = 40.0 + rows as f64 * (cell_h + legend_space);
    for (k, line) in caption_lines.iter().enumerate() {
        let _ = write!(
            out,
            "<text x=\"12\" y=\"{:.1}\" font-size=\"12\" fill=\"#333\" {FONT}>{}</text>",
            y + 18.0 * k as f64,
            escape(line)
        );
    }
    out.push_str("</svg>\n");
    out
}

/// One legend entry's sample (line, marker or ring) as a small SVG, for a key printed as
/// text beside it.
pub fn legend_sample(item: &LegendItem) -> String {
    let mut out = String::from("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"30\" height=\"16\" viewBox=\"0 0 30 16\" aria-hidden=\"true\">");
    legend(
        &mut out,
        2.0,
        12.0,
        30.0,
        TEXT_PX,
        &[LegendItem {
            label: String::new(),
            ..item.clone()
        }],
    );
    out.push_str("</svg>");
    out
}

/// Greedy word wrap at `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.len() + 1 + word.len() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers_inside_the_range() {
        assert_eq!(nice_ticks(0.0, 200.0), vec![0.0, 50.0, 100.0, 150.0, 200.0]);
        let t = nice_ticks(-0.043, 0.051);
        assert!(t.iter().all(|v| (-0.043..=0.051).contains(v)) && t.len() >= 4);
        assert_eq!(nice_ticks(1.0, 1.0), vec![1.0]);
    }

    #[test]
    fn figures_are_well_formed_and_escaped() {
        let p = LinePanel {
            title: "T < 0 & more".into(),
            series: vec![Series::new(
                "a",
                vec![(0.0, 1.0), (1.0, 2.0)],
                PALETTE[0],
                Stroke::Dashed,
            )],
            ..Default::default()
        };
        let svg = render_figure("f1", "Fig", "caption", &[Panel::Lines(p)], 2);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("T &lt; 0 &amp; more") && !svg.contains("T < 0"));
        assert!(svg.contains("stroke-dasharray"));
        assert!(!svg.contains("<polygon"));
        let banded = LinePanel {
            bands: vec![BandArea {
                points: vec![(0.0, 0.5, 1.5), (1.0, 1.5, 2.5)],
                color: PALETTE[0],
            }],
            ..p_clone()
        };
        let svg = render_figure("f1", "Fig", "caption", &[Panel::Lines(banded)], 2);
        assert_eq!(svg.matches("<polygon").count(), 1);
        assert!(svg.contains("fill-opacity"));
    }

    fn p_clone() -> LinePanel {
        LinePanel {
            series: vec![Series::new(
                "a",
                vec![(0.0, 1.0), (1.0, 2.0)],
                PALETTE[0],
                Stroke::Solid,
            )],
            ..Default::default()
        }
    }

    #[test]
    fn ids_start_with_the_figure_id_and_ghjf_is_ringed() {
        let panel = |ghjf| {
            Panel::Lines(LinePanel {
                series: vec![Series::new(
                    "a",
                    vec![(0.0, 1.0), (1.0, 2.0), (2.0, 1.5)],
                    PALETTE[0],
                    Stroke::Solid,
                )
                .with_marker(Marker::filled(Shape::Square))
                .with_ghjf(ghjf)],
                ..Default::default()
            })
        };
        let svg = render_figure("fig3", "Fig", "", &[panel(1), panel(2)], 2);
        assert!(svg.contains("<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"fig3\""));
        assert!(svg.contains("id=\"fig3-clip0\"") && svg.contains("id=\"fig3-clip1\""));
        assert!(svg.contains("url(#fig3-clip1)"));
        assert_eq!(svg.matches(" id=").count(), 3);
        // One ring per curve and one in each legend.
        assert_eq!(svg.matches("r=\"6.5\"").count(), 4);
        assert!(svg.contains("GHJF of the curve"));
        // Markers (squares) along each curve and in each legend.
        assert!(svg.matches("<rect x=").count() >= 2 * 3 + 2);
    }

    #[test]
    fn lines_keep_only_points_a_reader_can_see() {
        // Quarter-pixel steps: every fourth point is the first at least 0.8 px on.
        let dense: Vec<(f64, f64)> = (0..=40).map(|i| (0.25 * i as f64, 5.0)).collect();
        let kept: Vec<f64> = visible_points(&dense).iter().map(|p| p.0).collect();
        assert_eq!(kept, (0..=10).map(f64::from).collect::<Vec<_>>());
        let jump = [(0.0, 0.0), (0.1, 3.0), (0.2, 3.1)];
        assert_eq!(visible_points(&jump), jump.to_vec());
    }

    #[test]
    fn ticks_never_print_negative_zero() {
        assert_eq!(fmt_tick(-0.0, 1.0), "0");
        assert_eq!(fmt_tick(-1e-17, 0.1), "0.0");
        assert_eq!(fmt_tick(-0.2, 0.1), "-0.2");
        assert_eq!(fmt_tick(150.0, 50.0), "150");
    }

    #[test]
    fn stick_sequences_draw_heads_labels_and_the_bar() {
        let stick = |dx: f64, label: Option<&str>| Stick {
            joints: vec![(dx, 0.0), (dx, 0.6), (dx, 1.1), (dx + 0.9, 1.1)],
            color: PALETTE[1],
            stroke: Stroke::Solid,
            width: 1.4,
            head: true,
            label: label.map(str::to_string),
        };
        let p = StickPanel {
            title: "s".into(),
            sticks: vec![stick(0.0, Some("IP")), stick(1.0, None)],
            wide: true,
            ..Default::default()
        };
        let svg = render_figure("fig2", "F", "", &[Panel::Sticks(p.clone())], 1);
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert_eq!(svg.matches("<circle").count(), 2, "one head each");
        // The label in the row above every figure, not on a head.
        assert!(svg.contains(&format!("y=\"{:.1}\" font-size=\"{WIDE_TEXT_PX}\" font-weight=\"bold\" text-anchor=\"middle\" {FONT}>IP</text>", 36.0 + STICK_LABELS_Y)), "{svg}");
        // The paper's bars: a rail under each wrist, no floor.
        assert_eq!(svg.matches("<ellipse").count(), 2);
        assert!(!svg.contains("stroke-width=\"3\"/>"));
        let floor = StickPanel {
            apparatus: Apparatus::Floor,
            ..p
        };
        let svg = render_figure("fig2", "F", "", &[Panel::Sticks(floor)], 1);
        assert_eq!(svg.matches("<ellipse").count(), 0);
        assert_eq!(
            svg.matches("stroke-width=\"3\"/>").count(),
            1,
            "one floor line"
        );
        assert!(
            svg.contains("width=\"1340\""),
            "a sequence spans three panels"
        );
        // The head lies beyond the shoulder, away from the hip.
        assert_eq!(
            head_centre(&[(0.0, 0.0), (0.0, 0.6), (0.0, 1.1)]),
            Some((0.0, 0.6 - HEAD_OFFSET_M))
        );
    }

    #[test]
    fn every_axis_has_at_least_four_round_ticks() {
        // 12..190 has three ticks at steps of 50 and nine at 20: 25 gives seven.
        assert_eq!(
            nice_ticks(12.0, 190.0),
            vec![25.0, 50.0, 75.0, 100.0, 125.0, 150.0, 175.0]
        );
        let shown: Vec<String> = nice_ticks(-0.3, 0.05)
            .iter()
            .map(|&v| fmt_tick(v, 0.1))
            .collect();
        assert_eq!(
            shown,
            ["-0.3", "-0.2", "-0.1", "0.0"],
            "ends kept despite round-off"
        );
        for (lo, hi) in [
            (0.0, 1.0),
            (-97.0, 3.0),
            (0.2, 0.9),
            (-63.0, -2.0),
            (1.0, 1990.0),
        ] {
            let t = nice_ticks(lo, hi);
            assert!((4..=10).contains(&t.len()), "{lo}..{hi}: {t:?}");
            assert!(t.iter().all(|v| (lo..=hi).contains(v)), "{lo}..{hi}: {t:?}");
        }
        assert_eq!(fmt_tick(2.5, 2.5), "2.5");
        assert_eq!(fmt_tick(0.75, 0.25), "0.75");
        assert_eq!(fmt_tick(75.0, 25.0), "75");
    }

    fn lines(label: &str, ys: &[f64]) -> Panel {
        Panel::Lines(LinePanel {
            y_label: label.into(),
            series: vec![Series::new(
                "a",
                ys.iter().enumerate().map(|(i, &y)| (i as f64, y)).collect(),
                PALETTE[0],
                Stroke::Solid,
            )
            .with_ghjf(1)],
            ..Default::default()
        })
    }

    #[test]
    fn panels_of_one_quantity_share_their_scale_with_headroom() {
        let panels = [
            lines("torque", &[-100.0, 0.0]),
            lines("torque", &[-60.0, -10.0]),
            lines("angle", &[0.0, 50.0]),
        ];
        let r = shared_y_ranges(&panels);
        assert_eq!(r[0], r[1], "one quantity, one scale");
        let (lo, hi) = r[0].unwrap();
        assert!(
            (lo + 106.0).abs() < 1e-9 && (hi - 6.0).abs() < 1e-9,
            "{lo}..{hi}"
        );
        assert_eq!(r[2], Some((-3.0, 53.0)));
        // Drawn: the peak sits HEADROOM of the span below the frame's top.
        let svg = render_figure("f", "F", "", &panels[2..], 1);
        let frame_top = MARGIN_T + 36.0;
        let peak = frame_top + PLOT_H * 3.0 / 56.0;
        assert!(
            svg.contains(&format!(
                " L{:.1},{peak:.1}",
                10.0 + MARGIN_L + PANEL_W - MARGIN_L - MARGIN_R
            )),
            "{svg}"
        );
    }

    #[test]
    fn marker_labels_sit_above_the_frame_inside_the_panel() {
        let p = LinePanel {
            markers_x: vec![(0.98, "GHJF (film)".into())],
            ..match lines("y", &[0.0, 1.0]) {
                Panel::Lines(l) => l,
                Panel::Sticks(_) => unreachable!(),
            }
        };
        let svg = render_figure("f", "F", "", &[Panel::Lines(p)], 1);
        // Centred on its line unless that would run past the right margin.
        let right = 10.0 + PANEL_W - text_width("GHJF (film)", TEXT_PX) / 2.0;
        let y = 36.0 + MARGIN_T - 7.0;
        assert!(
            svg.contains(&format!("<text x=\"{right:.1}\" y=\"{y:.1}\"")),
            "{svg}"
        );
        assert_eq!(marker_label_x(200.0, "GHJF", 100.0, 400.0), 200.0);
        assert_eq!(
            marker_label_x(101.0, "GHJF", 100.0, 400.0),
            100.0 + text_width("GHJF", TEXT_PX) / 2.0
        );
    }

    #[test]
    fn overlapping_ghjf_rings_are_drawn_once() {
        let mut rings = Vec::new();
        for at in [(10.0, 10.0), (10.0, 14.0), (10.0, 30.0), (21.0, 10.0)] {
            push_ring(&mut rings, at);
        }
        assert_eq!(rings, vec![(10.0, 10.0), (10.0, 30.0)]);
    }

    #[test]
    fn long_captions_wrap() {
        let w = wrap("one two three four five six", 9);
        assert!(w.iter().all(|l| l.len() <= 9) && w.join(" ") == "one two three four five six");
    }
}
