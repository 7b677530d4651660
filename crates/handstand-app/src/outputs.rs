//! Writing a command's outputs into its (staging) folder: an analysis's timeseries.csv and
//! summary.json, and any other file, each error naming the file.

use crate::error::{io_error, Error};
use handstand::analysis::Analysis;
use handstand::chain_analysis::ChainAnalysis;
use handstand::uncertainty::Uncertainty;
use handstand_io::chain_columns::write_chain_timeseries;
use handstand_io::columns::ExtraColumn;
use handstand_io::output::write_timeseries_with_bands;
use handstand_io::summary::{chain_summary, summary, uncertainty_summary, Summary, SummaryContext};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

fn write_file(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), Error> {
    let file = File::create(path).map_err(|e| io_error(path, "create", e))?;
    let mut w = BufWriter::with_capacity(1 << 20, file);
    write(&mut w)
        .and_then(|_| w.flush())
        .map_err(|e| io_error(path, "write", e))
}

/// Writes timeseries.csv and summary.json into `dir`.
pub fn write_outputs(dir: &Path, a: &Analysis, ctx: &SummaryContext) -> Result<Summary, Error> {
    write_outputs_with_bands(dir, a, ctx, None)
}

/// The content of summary.json: the analysis in `ctx`, with the bands of `--uncertainty`
/// where there are some.
pub fn summary_with_bands(
    a: &Analysis,
    ctx: &SummaryContext,
    bands: Option<&Uncertainty>,
) -> Summary {
    let mut s = summary(a, ctx);
    s.uncertainty = bands.map(uncertainty_summary);
    s
}

/// `write_outputs`, with the bands of `--uncertainty` where there are some.
pub fn write_outputs_with_bands(
    dir: &Path,
    a: &Analysis,
    ctx: &SummaryContext,
    bands: Option<&Uncertainty>,
) -> Result<Summary, Error> {
    write_timeseries(dir, a, bands, &[])?;
    let s = summary_with_bands(a, ctx, bands);
    write_summary(&dir.join("summary.json"), &s)?;
    Ok(s)
}

/// Writes timeseries.csv and summary.json of an analysis on a variation's chain into `dir`
/// (`handstand_io::chain_columns`, `handstand_io::summary::chain_summary`).
pub fn write_chain_outputs(
    dir: &Path,
    a: &ChainAnalysis,
    ctx: &SummaryContext,
) -> Result<Summary, Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, "create the output folder", e))?;
    write_chain_timeseries_file(dir, a)?;
    let s = chain_summary(a, ctx);
    write_summary(&dir.join("summary.json"), &s)?;
    Ok(s)
}

/// Writes the timeseries.csv of an analysis on a variation's chain into `dir`.
pub fn write_chain_timeseries_file(dir: &Path, a: &ChainAnalysis) -> Result<(), Error> {
    write_file(&dir.join("timeseries.csv"), |w| {
        write_chain_timeseries(w, a)
    })
}

/// Writes timeseries.csv into `dir` (created if missing), with the bands of
/// `--uncertainty` where there are some and the `extra` columns of the command.
pub fn write_timeseries(
    dir: &Path,
    a: &Analysis,
    bands: Option<&Uncertainty>,
    extra: &[ExtraColumn],
) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, "create the output folder", e))?;
    write_file(&dir.join("timeseries.csv"), |w| {
        write_timeseries_with_bands(w, a, bands, extra)
    })
}

/// Writes a text file.
pub fn write_text(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| io_error(path, "write", e))
}

/// Writes a summary.json (pretty, with a final newline): an analysis's `Summary`, or
/// `strength`'s `StrengthSummary`.
pub fn write_summary(path: &Path, s: &impl serde::Serialize) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(s)
        .map_err(|e| io_error(path, "encode the summary", std::io::Error::other(e)))?;
    std::fs::write(path, text + "\n").map_err(|e| io_error(path, "write", e))
}
