//! Keyword arguments as the command line's flags: the Python layer turns `units="mm"` into
//! `--units=mm`, and the CLI's own clap structs parse them here.

use crate::{handstand_error, HandstandError};
use clap::{CommandFactory, Parser};
use handstand::gaps::DEFAULT_MAX_GAP_FRAMES;
use handstand_cli::analyze_cmd::{AnalysisInputArgs, UncertaintyArgs};
use handstand_cli::input::InputArgs;
use handstand_cli::Cli;
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;

/// `handstand.read_trial`'s options: the reader's flags of every command.
#[derive(Parser, Debug)]
#[command(name = "handstand.read_trial", no_binary_name = true)]
pub struct ReadArgs {
    #[command(flatten)]
    pub formats: InputArgs,

    /// Longest run of missing samples (frames) filled by linear interpolation, as
    /// `handstand analyze --max-gap`; longer gaps are an error.
    #[arg(long, default_value_t = DEFAULT_MAX_GAP_FRAMES)]
    pub max_gap: usize,
}

/// `handstand.analyze`'s options: those of `handstand analyze` that shape the numbers (where
/// the files go is `Analysis.to_files`).
#[derive(Parser, Debug)]
#[command(name = "handstand.analyze", no_binary_name = true)]
pub struct AnalyzeOptions {
    #[command(flatten)]
    pub input: AnalysisInputArgs,

    #[command(flatten)]
    pub uncertainty: UncertaintyArgs,
}

/// Clap's message without its usage lines, which name flags a Python caller never typed.
fn clap_error(e: clap::Error) -> PyErr {
    let text = e.render().to_string();
    let text = text.strip_prefix("error: ").unwrap_or(&text);
    let end = ["\n\nUsage:", "\n\nFor more information"]
        .iter()
        .filter_map(|m| text.find(m))
        .min()
        .unwrap_or(text.len());
    HandstandError::new_err(text[..end].trim_end().to_string())
}

/// Parses `argv` (flags only) with `T`, the CLI's messages on failure.
pub fn parse<T: Parser>(argv: &[String]) -> PyResult<T> {
    T::try_parse_from(argv).map_err(clap_error)
}

/// Runs a command of the `handstand` binary, `argv` after the program name (e.g.
/// `["simulate", "--subject=s.toml", "--out=o", "--quiet"]`), with the GIL released.
#[pyfunction]
pub fn run_command(py: Python<'_>, argv: Vec<String>) -> PyResult<()> {
    let cli = Cli::try_parse_from(std::iter::once("handstand".to_string()).chain(argv))
        .map_err(clap_error)?;
    py.allow_threads(|| cli.command.run())
        .map_err(handstand_error)
}

/// The keyword arguments (flag names with `_` for `-`) that `command` takes: `read_trial`,
/// `analyze` or a command of the binary (`simulate`, `optimize`, `strength`, `study`);
/// positional arguments are not among them.
#[pyfunction]
pub fn option_names(command: &str) -> PyResult<Vec<String>> {
    let cmd = match command {
        "read_trial" => ReadArgs::command(),
        "analyze" => AnalyzeOptions::command(),
        _ => Cli::command()
            .find_subcommand(command)
            .cloned()
            .ok_or_else(|| PyKeyError::new_err(format!("no command '{command}'")))?,
    };
    Ok(cmd
        .get_arguments()
        .filter_map(|a| a.get_long())
        .filter(|l| !["help", "version"].contains(l))
        .map(|l| l.replace('-', "_"))
        .collect())
}
