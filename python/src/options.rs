//! Keyword arguments as the command line's flags: the Python layer turns `units="mm"` into
//! `--units=mm`, and the application layer's clap structs parse them here.

use crate::{handstand_error, HandstandError};
use clap::{CommandFactory, Parser};
use handstand::gaps::DEFAULT_MAX_GAP_FRAMES;
use handstand_app::analyze::{AnalysisInputArgs, UncertaintyArgs};
use handstand_app::input::InputArgs;
use handstand_app::{Command, Silent};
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

/// Clap's message without its usage lines, its flags (`--max-gap <MAX_GAP>`) named as the
/// keyword arguments a Python caller typed (`max_gap=`).
fn clap_error(e: clap::Error) -> PyErr {
    let text = e.render().to_string();
    let text = text.strip_prefix("error: ").unwrap_or(&text);
    let end = ["\n\nUsage:", "\n\nFor more information"]
        .iter()
        .filter_map(|m| text.find(m))
        .min()
        .unwrap_or(text.len());
    HandstandError::new_err(as_keywords(text[..end].trim_end()))
}

/// `text` with each flag `--name` (and the value name after it, `<NAME>`) written as the
/// keyword `name=`.
fn as_keywords(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("--") {
        out.push_str(&rest[..at]);
        let after = &rest[at + 2..];
        let len = after
            .find(|c: char| !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'))
            .unwrap_or(after.len());
        if len == 0 {
            out.push_str("--");
            rest = after;
            continue;
        }
        out.push_str(&after[..len].replace('-', "_"));
        out.push('=');
        rest = &after[len..];
        // The value's name: ` <CUTOFF>` or `=<CUTOFF>`.
        if let Some(value) = rest.strip_prefix(' ').or(rest.strip_prefix('=')) {
            if let (true, Some(close)) = (value.starts_with('<'), value.find('>')) {
                rest = &value[close + 1..];
            }
        }
    }
    out.push_str(rest);
    out
}

/// Parses `argv` (flags only) with `T`, the CLI's messages on failure.
pub fn parse<T: Parser>(argv: &[String]) -> PyResult<T> {
    T::try_parse_from(argv).map_err(clap_error)
}

/// The commands of the `handstand` binary, parsed as it parses them.
#[derive(Parser)]
#[command(name = "handstand", no_binary_name = true)]
struct Commands {
    #[command(subcommand)]
    command: Command,
}

/// Runs a command of the `handstand` binary, `argv` its arguments (e.g.
/// `["simulate", "--subject=s.toml", "--out=o", "--quiet"]`), with the GIL released; what it
/// writes is written all or nothing, as the binary writes it, and nothing is printed.
#[pyfunction]
pub fn run_command(py: Python<'_>, argv: Vec<String>) -> PyResult<()> {
    let parsed = Commands::try_parse_from(argv).map_err(clap_error)?;
    py.allow_threads(|| parsed.command.run(&Silent))
        .map(|_| ())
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
        _ => Commands::command()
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

#[cfg(test)]
mod tests {
    use super::as_keywords;

    #[test]
    fn flags_read_as_keywords() {
        assert_eq!(
            as_keywords("invalid value '-3' for '--cutoff <CUTOFF>': give auto"),
            "invalid value '-3' for 'cutoff=': give auto"
        );
        assert_eq!(
            as_keywords(
                "the following required arguments were not provided:\n  --ghjf-share <GHJF_SHARE>"
            ),
            "the following required arguments were not provided:\n  ghjf_share="
        );
        assert_eq!(
            as_keywords("unexpected argument '--x' found; a -- b"),
            "unexpected argument 'x=' found; a -- b"
        );
    }
}
