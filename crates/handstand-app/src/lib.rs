//! # handstand-app
//!
//! The application layer of handstand: one module per command, each with its typed options
//! (clap `Args`, so that the command line and the Python package parse the same options) and
//! its `run`, which reads the inputs, computes, writes the outputs all or nothing and returns
//! what it made for a front end to show. Errors are typed ([`Error`]) and rendered by each
//! front end in its own words ([`Spelling`]); progress goes to a [`Progress`] the front end
//! gives. The command line (`handstand-cli`) keeps only parsing, printing and progress bars.

pub mod analyze;
pub mod embedded;
pub mod error;
pub mod example_presses;
pub mod input;
pub mod make_examples;
pub mod optimize;
pub mod outputs;
pub mod progress;
pub mod simulate;
pub mod source;
pub mod staging;
pub mod strength;
pub mod study;
pub mod video;

pub use error::{Error, Spelling, Usage};
pub use progress::{Progress, Silent};

use clap::Subcommand;

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run the paper's whole study (the main job): analysis, smooth simulation and deeper-pike
    /// variants of every press; Tables 1 and 2, Figures 2-8, the findings, an HTML report.
    Study(study::StudyArgs),
    /// Analyse a digitized press: joint forces and torques, balance, phases.
    Analyze(analyze::AnalyzeArgs),
    /// Simulate a smooth press from a plan, or like a digitized press, and deeper-pike variants.
    Simulate(simulate::SimulateArgs),
    /// The optimal press from an initial position to the handstand: least effort or smallest
    /// peak shoulder torque, balance exact (model output, not a measurement).
    Optimize(optimize::OptimizeArgs),
    /// Can this gymnast do it? A film's joint torques against the gymnast's capacities, and
    /// those of the best press from the same start: feasible, coordination or strength.
    Strength(strength::StrengthArgs),
    /// Only the keypoints of a video or a folder of image frames (BlazePose): keypoints.csv,
    /// which analyze reads back, and overlay pictures to check them.
    Keypoints(video::KeypointsArgs),
    /// Regenerate the SYNTHETIC example presses in examples/ (made by the model, not measured).
    MakeExamples(make_examples::MakeExamplesArgs),
}

/// What a command made, for its front end to show.
// One per run, moved once: its size costs nothing.
#[allow(clippy::large_enum_variant)]
pub enum Outcome {
    Study(study::StudyOutput),
    Analyze(analyze::AnalyzeOutput),
    Simulate(simulate::SimulateOutput),
    Optimize(optimize::OptimizeOutput),
    Strength(strength::StrengthOutput),
    Keypoints(video::KeypointsOutput),
    MakeExamples(make_examples::MakeExamplesOutput),
}

impl Command {
    /// Runs the command: reads its inputs, writes its outputs (all or nothing), reports
    /// progress to `progress`.
    pub fn run(&self, progress: &dyn Progress) -> Result<Outcome, Error> {
        Ok(match self {
            Command::Study(args) => Outcome::Study(study::run(args, progress)?),
            Command::Analyze(args) => Outcome::Analyze(analyze::run(args, progress)?),
            Command::Simulate(args) => Outcome::Simulate(simulate::run(args)?),
            Command::Optimize(args) => Outcome::Optimize(optimize::run(args)?),
            Command::Strength(args) => Outcome::Strength(strength::run(args)?),
            Command::Keypoints(args) => Outcome::Keypoints(video::run_keypoints(args, progress)?),
            Command::MakeExamples(args) => Outcome::MakeExamples(make_examples::run(args)?),
        })
    }
}
