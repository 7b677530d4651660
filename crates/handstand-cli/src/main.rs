//! `handstand`: the command-line shell over the handstand libraries.

mod analyze_cmd;
mod example_presses;
mod make_examples_cmd;
mod failure;
mod text_summary;

use clap::{Parser, Subcommand};
use failure::Failure;
use std::process::ExitCode;

/// Biomechanics of the press handstand (Prassas 1988): joint torques, balance and timing of a
/// digitized or simulated press, from a three-link model pinned at the wrist.
#[derive(Parser)]
#[command(name = "handstand", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Analyse a digitized press: joint forces and torques, balance, phases.
    Analyze(analyze_cmd::AnalyzeArgs),
    /// Regenerate the SYNTHETIC example presses in examples/ (made by the model, not measured).
    MakeExamples(make_examples_cmd::MakeExamplesArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: Result<(), Failure> = match cli.command {
        Command::Analyze(args) => analyze_cmd::run(&args),
        Command::MakeExamples(args) => make_examples_cmd::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {f}");
            ExitCode::from(1)
        }
    }
}
