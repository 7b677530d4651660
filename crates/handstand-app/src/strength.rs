//! `handstand strength`: can this gymnast do it? The film's utilisation (demand / capacity,
//! `handstand::strength`) against that of the press from the same start that keeps the
//! largest utilisation smallest (`optimal_press` with `Objective::Utilisation`), and the
//! verdict: feasible, coordination or strength.

use crate::analyze::AnalysisInputArgs;
use crate::error::Error;
use crate::optimize::write_press;
use crate::outputs::{write_summary, write_timeseries};
use crate::progress::Silent;
use crate::source::Source;
use crate::staging::stage;
use clap::Args;
use handstand::analysis::Analysis;
use handstand::optimal_press::GhjfShare;
use handstand::study::{strength_answers, StrengthAnswers, StrengthLimits};
use handstand_io::capacity_toml::read_capacities;
use handstand_io::columns::utilisation_columns;
use handstand_io::subject_toml::read_subject;
use handstand_io::summary::{
    motion_check, summary, CapacitySummary, OptimalCheck, StrengthSummary, SummaryContext,
};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
#[command(after_help = "Example:
  handstand strength examples/subject5.csv --subject examples/subject5.toml \\
      --capacity examples/capacity.toml --out strength5

feasible: the film stays within capacity; coordination: the film exceeds it, the best press
from the same start does not; strength: both exceed it. Model output, not a measurement.")]
pub struct StrengthArgs {
    /// The digitized press (any format `analyze` reads).
    pub trial: PathBuf,

    /// Subject TOML (mass_kg, table, overrides; see the README).
    #[arg(long, short)]
    pub subject: PathBuf,

    /// Capacity TOML: [shoulder] and [hip] flexion_Nm and extension_Nm, each a number or a
    /// table with an angle curve and a velocity law (see the README).
    #[arg(long)]
    pub capacity: PathBuf,

    /// Time of the best press from the film's IP to the handstand, s (default: the film's, IP
    /// to FP or to its end). Every time this command writes counts from the film's IP
    /// (`time_from_ip_s`); the film's own `time_s` column keeps the file's clock.
    #[arg(long)]
    pub time: Option<f64>,

    /// Smallest hip angle the best press may reach, degrees (default: the film's smallest,
    /// no deeper pike than the gymnast showed).
    #[arg(long)]
    pub hip_min: Option<f64>,

    /// GHJF of the best press as a share of its time, or "free" (default).
    #[arg(long, value_parser = crate::optimize::parse_share, default_value = "free")]
    pub ghjf_share: GhjfShare,

    /// Samples per second of the written best press.
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,

    /// Output folder: summary.json, film/ and optimal/.
    #[arg(long, short)]
    pub out: PathBuf,

    #[command(flatten)]
    pub input: AnalysisInputArgs,

    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// What `strength` made.
pub struct StrengthOutput {
    /// The files written, relative to the output folder (`staging::Staged::commit`).
    pub files: Vec<String>,
    pub film: Analysis,
    pub answers: StrengthAnswers,
    pub summary: StrengthSummary,
}

pub fn run(args: &StrengthArgs) -> Result<StrengthOutput, Error> {
    args.input.formats.pike_only("strength")?;
    let subject = read_subject(&args.subject)?;
    let caps = read_capacities(&args.capacity)?;
    let source = Source::read(&args.trial, &args.input, subject, None, &Silent)?;
    let film = source.analyze(&args.input.analysis_options())?;
    let film_ctx = source.context();
    let limits = StrengthLimits {
        time_s: args.time,
        hip_min_rad: args.hip_min.map(f64::to_radians),
        ghjf_share: args.ghjf_share,
    };
    let started = Instant::now();
    let answers = strength_answers(
        &film,
        &source.subject.subject,
        &caps.capacities,
        &limits,
        args.rate,
    )
    .map_err(|error| Error::Optimize {
        doing: "find the best press",
        error,
    })?;
    let solve_s = started.elapsed().as_secs_f64();

    let staged = stage(&args.out)?;
    let dir = staged.dir();
    let film_dir = dir.join("film");
    write_timeseries(
        &film_dir,
        &film,
        None,
        &utilisation_columns(&film, &caps.capacities, answers.film_start_s),
    )?;
    write_summary(&film_dir.join("summary.json"), &summary(&film, &film_ctx))?;
    let optimal_ctx = SummaryContext {
        input: format!("best press like {}", film_ctx.input),
        subject_name: source.subject.name.clone(),
        synthetic: true,
        ..Default::default()
    };
    write_press(
        &dir.join("optimal"),
        &answers.problem,
        &answers.press,
        &answers.best,
        &optimal_ctx,
        solve_s,
        Some(&args.trial),
        &utilisation_columns(&answers.best, &caps.capacities, 0.0),
    )?;
    let summary = StrengthSummary {
        capacity: CapacitySummary {
            file: args.capacity.display().to_string(),
            source: caps.source.clone(),
        },
        film: motion_check(&film, &answers.film, answers.film_start_s),
        notes: answers.notes.clone(),
        optimal: OptimalCheck {
            converged: answers.press.solver.converged,
            check: motion_check(&answers.best, &answers.best_check, 0.0),
            ghjf_share: answers.press.ghjf_share,
            hip_min_deg: answers.problem.hip_min_rad.to_degrees(),
            time_s: answers.problem.time_s,
        },
        synthetic: film_ctx.synthetic,
        trial: args.trial.display().to_string(),
        verdict: answers.verdict.name().to_string(),
    };
    write_summary(&dir.join("summary.json"), &summary)?;
    let files = staged.commit()?;
    Ok(StrengthOutput {
        files,
        film,
        answers,
        summary,
    })
}
