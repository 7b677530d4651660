//! The command line of handstand as a library: each command's options (clap `Args`) and its
//! `run`, so that the `handstand` binary and the Python package parse the same flags, give
//! the same messages and compute the same numbers.

pub mod analyze_cmd;
pub mod embedded;
pub mod example_presses;
pub mod failure;
pub mod input;
pub mod make_examples_cmd;
pub mod optimize_cmd;
pub mod simulate_cmd;
pub mod staging;
pub mod strength_cmd;
pub mod study_cmd;
pub mod text_summary;
pub mod video;

use clap::{Parser, Subcommand};
pub use failure::Failure;

/// Biomechanics of the press handstand (Prassas 1988): joint torques, balance and timing of a
/// digitized or simulated press, from a three-link model pinned at the wrist.
#[derive(Parser)]
#[command(name = "handstand", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Run the paper's whole study (the main job): analysis, smooth simulation and deeper-pike
    /// variants of every press; Tables 1 and 2, Figures 2-8, the findings, an HTML report.
    Study(study_cmd::StudyArgs),
    /// Analyse a digitized press: joint forces and torques, balance, phases.
    Analyze(analyze_cmd::AnalyzeArgs),
    /// Simulate a smooth press from a plan, or like a digitized press, and deeper-pike variants.
    Simulate(simulate_cmd::SimulateArgs),
    /// The optimal press from an initial position to the handstand: least effort or smallest
    /// peak shoulder torque, balance exact (model output, not a measurement).
    Optimize(optimize_cmd::OptimizeArgs),
    /// Can this gymnast do it? A film's joint torques against the gymnast's capacities, and
    /// those of the best press from the same start: feasible, coordination or strength.
    Strength(strength_cmd::StrengthArgs),
    /// Only the keypoints of a video or a folder of image frames (BlazePose): keypoints.csv,
    /// which analyze reads back, and overlay pictures to check them.
    Keypoints(video::KeypointsArgs),
    /// Regenerate the SYNTHETIC example presses in examples/ (made by the model, not measured).
    MakeExamples(make_examples_cmd::MakeExamplesArgs),
}

impl Command {
    /// Runs the command: reads its inputs, writes its outputs, prints unless `--quiet`.
    pub fn run(&self) -> Result<(), Failure> {
        match self {
            Command::Study(args) => study_cmd::run(args),
            Command::Analyze(args) => analyze_cmd::run(args),
            Command::Simulate(args) => simulate_cmd::run(args),
            Command::Optimize(args) => optimize_cmd::run(args),
            Command::Strength(args) => strength_cmd::run(args),
            Command::Keypoints(args) => video::run_keypoints(args),
            Command::MakeExamples(args) => make_examples_cmd::run(args),
        }
    }
}
