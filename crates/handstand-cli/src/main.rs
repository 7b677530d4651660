//! `handstand`: the command-line shell over the handstand libraries. Parsing is the
//! application layer's options (clap), the work its `run`; here are only the progress bars,
//! what each command prints, and the exit code.

mod bar;
mod print;

use clap::Parser;
use handstand_app::analyze::AnalyzeOutput;
use handstand_app::error::batch_count;
use handstand_app::{Command, Error, Outcome};
use std::process::ExitCode;

/// Biomechanics of the press handstand (Prassas 1988): joint torques, balance and timing of a
/// digitized or simulated press, from a three-link model pinned at the wrist.
#[derive(Parser)]
#[command(name = "handstand", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Whether the command was asked to print nothing on success.
fn quiet(command: &Command) -> bool {
    match command {
        Command::Study(a) => a.quiet,
        Command::Analyze(a) => a.quiet,
        Command::Simulate(a) => a.quiet,
        Command::Optimize(a) => a.quiet,
        Command::Strength(a) => a.quiet,
        Command::Keypoints(a) => a.quiet,
        Command::MakeExamples(_) => false,
    }
}

/// Prints what the command made (warnings even when quiet: a press that may not be the
/// optimum, or a plan no press follows, is not a silent matter).
fn show(command: &Command, outcome: &Outcome) {
    let quiet = quiet(command);
    match (command, outcome) {
        (Command::Simulate(_), Outcome::Simulate(out)) if !quiet => {
            for w in &out.warnings {
                eprintln!("warning: {w}");
            }
        }
        (Command::Optimize(_), Outcome::Optimize(out)) if quiet => {
            for w in &out.summary.warnings {
                eprintln!("warning: {w}");
            }
        }
        _ => {}
    }
    if quiet {
        return;
    }
    match (command, outcome) {
        (Command::Study(args), Outcome::Study(out)) => print::study(args, out),
        (
            Command::Analyze(args),
            Outcome::Analyze(AnalyzeOutput::One {
                analysis, summary, ..
            }),
        ) => print::analysis(analysis, summary, &args.out),
        (Command::Analyze(_), Outcome::Analyze(AnalyzeOutput::Batch { trials, table, .. })) => {
            println!(
                "analysed {trials} trials; wrote {} and one folder per trial",
                table.display()
            )
        }
        (Command::Simulate(args), Outcome::Simulate(out)) => print::simulation(args, out),
        (Command::Optimize(args), Outcome::Optimize(out)) => print::optimize(args, out),
        (Command::Strength(args), Outcome::Strength(out)) => print::strength(args, out),
        (Command::Keypoints(args), Outcome::Keypoints(out)) => print::keypoints(args, out),
        (Command::MakeExamples(args), Outcome::MakeExamples(out)) => println!(
            "wrote {} SYNTHETIC presses to {}",
            out.presses,
            args.out.display()
        ),
        _ => {}
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let progress = bar::Bar::new(quiet(&cli.command));
    match cli.command.run(&progress) {
        Ok(outcome) => {
            show(&cli.command, &outcome);
            ExitCode::SUCCESS
        }
        Err(Error::Batch {
            failures,
            total,
            table,
        }) => {
            // Each trial's error on its own line, then the count.
            for f in &failures {
                eprintln!("error: {f}");
            }
            eprintln!("error: {}", batch_count(failures.len(), total, &table));
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
