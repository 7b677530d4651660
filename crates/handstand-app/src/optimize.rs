//! `handstand optimize`: the optimal press from an initial position to the handstand
//! (`handstand::optimal_press`), analysed and written as `analyze` writes a film.

use crate::analyze::AnalysisInputArgs;
use crate::error::{Error, Usage};
use crate::outputs::{write_summary, write_timeseries};
use crate::progress::Silent;
use crate::simulate::lengths_from_subject;
use crate::source::Source;
use crate::staging::stage;
use clap::{Args, ValueEnum};
use handstand::analysis::Analysis;
use handstand::optimal_press::{
    optimize, GhjfShare, Objective, OptimalPress, PressProblem, SolverOptions, Transcription,
};
use handstand::plausibility::{press_time_plausible, PLAUSIBLE_PRESS_TIME_S};
use handstand_io::columns::ExtraColumn;
use handstand_io::subject_toml::{read_subject, LoadedSubject};
use handstand_io::summary::{summary, with_optimal_sections, Summary, SummaryContext};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args, Debug)]
#[command(
    after_help = "Example (the baseline's case, examples/subject1.toml giving the lengths):
  handstand optimize --subject body.toml --time 5.5 --ip-shoulder 10 --ip-hip 90 \\
      --hip-min 35 --ghjf-share 0.35 --out optimal
  handstand optimize --like examples/subject1.csv --subject examples/subject1.toml \\
      --ghjf-share free --out optimal1

The optimal press is model output, not a measurement."
)]
pub struct OptimizeArgs {
    /// Subject TOML (mass_kg, table, overrides; see the README). Without --like it must give
    /// every link length: length_m in [arms], [trunk] and [legs].
    #[arg(long, short)]
    pub subject: PathBuf,

    /// A digitized press (any format `analyze` reads) to take the press like it from, as
    /// `strength` and `study` do: the link lengths, the posture at IP, the time from IP to FP
    /// and the film's deepest pike between them (its first or last frame where IP or FP was not
    /// found, with a warning). Analysed as `analyze` does (its options below); --time,
    /// --ip-shoulder, --ip-hip and --hip-min override.
    #[arg(long)]
    pub like: Option<PathBuf>,

    /// Time T of the press from IP to the handstand, s (required without --like).
    #[arg(long)]
    pub time: Option<f64>,

    /// Shoulder angle at IP, degrees (0 arms along the trunk, 180 overhead); the press starts
    /// at rest there. Required without --like.
    #[arg(long, allow_hyphen_values = true)]
    pub ip_shoulder: Option<f64>,

    /// Hip angle at IP, degrees (180 straight, 90 an L-support). Required without --like.
    #[arg(long)]
    pub ip_hip: Option<f64>,

    /// Smallest hip angle allowed (the flexibility limit), degrees; at most the IP hip angle.
    /// Required without --like (with it: the film's smallest hip angle from IP to FP, its
    /// angle at GHJF).
    #[arg(long)]
    pub hip_min: Option<f64>,

    /// When the pike stops closing and starts opening (GHJF), as a share of T strictly
    /// between 0 and 1, e.g. 0.35; or "free" to let the optimization choose it.
    #[arg(long, value_parser = parse_share)]
    pub ghjf_share: GhjfShare,

    /// What to minimize: effort, J = integral of (T_wrist² + T_shoulder² + T_hip²) /
    /// T_planche² dt; peak, the largest |T_shoulder|; peak-flexion, the largest shoulder
    /// torque in the planche's direction (both plus 0.001 J to pick one of the minimax paths).
    #[arg(long, value_enum, default_value_t = ObjectiveArg::Effort)]
    pub objective: ObjectiveArg,

    /// Samples per second of the written motion (adjusted so that they divide T evenly).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,

    /// Knot spans of the splines of S and H (the transcription's size; more is finer). The
    /// press is also solved on twice the spans: summary.json `solver.refinement` gives that
    /// optimum and `solver.converged_to` how far apart the two are (a warning beyond 0.5 %).
    #[arg(long, default_value_t = Transcription::default().spans)]
    pub spans: usize,

    /// Starting guesses solved (on a coarser transcription first); the best is kept, the
    /// spread of the converged reported, and the starts that reached another optimum named
    /// (summary.json `solver.differing_starts`, with a warning, even with --quiet).
    #[arg(long, default_value_t = SolverOptions::default().starts)]
    pub starts: usize,

    /// Output folder: timeseries.csv and summary.json, as `analyze` writes them.
    #[arg(long, short)]
    pub out: PathBuf,

    #[command(flatten)]
    pub input: AnalysisInputArgs,

    /// Print nothing on success but warnings (on stderr).
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum ObjectiveArg {
    Effort,
    Peak,
    PeakFlexion,
}

impl ObjectiveArg {
    fn objective(self) -> Objective {
        match self {
            ObjectiveArg::Effort => Objective::Effort,
            ObjectiveArg::Peak => Objective::PeakShoulder,
            ObjectiveArg::PeakFlexion => Objective::PeakShoulderFlexion,
        }
    }
}

/// A `--ghjf-share` value: a number (checked by the solver) or `free`.
pub fn parse_share(s: &str) -> Result<GhjfShare, String> {
    if s.trim().eq_ignore_ascii_case("free") {
        return Ok(GhjfShare::Free);
    }
    s.trim().parse::<f64>().map(GhjfShare::Fixed).map_err(|_| {
        format!("'{s}' is not a share: give a fraction of the time such as 0.35, or free")
    })
}

/// The problem from the options (and the film), each option overriding the film; with the
/// film's context and what was assumed of a film without IP or FP.
fn problem(
    args: &OptimizeArgs,
    subject: &LoadedSubject,
) -> Result<(PressProblem, Option<SummaryContext>, Vec<String>), Error> {
    let (film, ctx) = match &args.like {
        Some(path) => {
            let source = Source::read(path, &args.input, subject.clone(), None, &Silent)?;
            let analysis = source.analyze(&args.input.analysis_options())?;
            (
                Some(PressProblem::like_film(&analysis)),
                Some(source.context()),
            )
        }
        None => (None, None),
    };
    let like = film.as_ref().map(|f| &f.problem);
    let model = match like {
        Some(f) => f.model,
        None => {
            let lengths =
                lengths_from_subject(&args.subject, &subject.subject, "optimize without --like")?;
            subject
                .subject
                .body_model(lengths)
                .map_err(|e| Error::refused(args.subject.display(), e))?
        }
    };
    let need = |given: Option<f64>, from: Option<f64>, option: &'static str| {
        given.or(from).ok_or_else(|| {
            Usage::says("give ")
                .option(option)
                .text(" (or ")
                .option("like")
                .text(" a film to take it from)")
        })
    };
    let rad = |v: Option<f64>| v.map(f64::to_radians);
    let time_s = need(args.time, like.map(|f| f.time_s), "time")?;
    let ip_shoulder = need(
        rad(args.ip_shoulder),
        like.map(|f| f.ip_shoulder_rad),
        "ip-shoulder",
    )?;
    let ip_hip = need(rad(args.ip_hip), like.map(|f| f.ip_hip_rad), "ip-hip")?;
    let hip_min = need(rad(args.hip_min), like.map(|f| f.hip_min_rad), "hip-min")?;
    let mut pb = PressProblem::new(
        model,
        time_s,
        (ip_shoulder, ip_hip),
        hip_min,
        args.ghjf_share,
    );
    pb.objective = args.objective.objective();
    pb.transcription.spans = args.spans;
    pb.solver.starts = args.starts;
    pb.solver.refine = true;
    Ok((pb, ctx, film.map(|f| f.notes).unwrap_or_default()))
}

/// What `optimize` made.
pub struct OptimizeOutput {
    /// The files written, relative to the output folder (`staging::Staged::commit`).
    pub files: Vec<String>,
    pub problem: PressProblem,
    pub press: OptimalPress,
    /// The optimal motion, analysed as a film.
    pub analysis: Analysis,
    pub summary: Summary,
    /// Seconds the solver took.
    pub solve_s: f64,
}

pub fn run(args: &OptimizeArgs) -> Result<OptimizeOutput, Error> {
    args.input.formats.pike_only("optimize")?;
    let subject = read_subject(&args.subject)?;
    let (pb, film_ctx, film_notes) = problem(args, &subject)?;
    let started = Instant::now();
    let press: OptimalPress = optimize(&pb).map_err(|error| Error::Optimize {
        doing: "optimize the press",
        error,
    })?;
    let solve_s = started.elapsed().as_secs_f64();
    let analysis = press
        .analyze(&subject.subject, args.rate)
        .map_err(|error| Error::Optimize {
            doing: "analyse the optimal press",
            error,
        })?;
    let input = match &film_ctx {
        Some(c) => format!("optimal press like {}", c.input),
        None => "optimal press".to_string(),
    };
    let mut input_warnings = subject.warnings.clone();
    input_warnings.extend(film_notes);
    let time_source = if args.time.is_some() {
        "--time"
    } else {
        "the film's time from IP to FP,"
    };
    input_warnings.extend(press_time_warning(pb.time_s, time_source));
    let ctx = SummaryContext {
        input,
        subject_name: subject.name.clone(),
        synthetic: true,
        input_warnings,
        ..Default::default()
    };
    let staged = stage(&args.out)?;
    let summary = write_press(
        staged.dir(),
        &pb,
        &press,
        &analysis,
        &ctx,
        solve_s,
        args.like.as_deref(),
        &[],
    )?;
    let files = staged.commit()?;
    Ok(OptimizeOutput {
        files,
        problem: pb,
        press,
        analysis,
        summary,
        solve_s,
    })
}

/// The warning for a press time outside `PLAUSIBLE_PRESS_TIME_S`, `source` saying where the
/// time came from (`--time`, a plan, a film).
pub fn press_time_warning(time_s: f64, source: &str) -> Option<String> {
    let (lo, hi) = PLAUSIBLE_PRESS_TIME_S;
    (!press_time_plausible(time_s)).then(|| {
        format!(
            "{source} {time_s} s is outside the {lo}-{hi} s a press takes (the paper's films: 3.7-6.0 s); the torques are those of a movement no gymnast makes as a press"
        )
    })
}

/// Writes what `optimize` writes for a press into `dir`: `analyze`'s timeseries.csv (with
/// the `extra` columns) and its summary.json with the `objective`, `solver` and
/// `optimization` sections; returns the summary.
#[allow(clippy::too_many_arguments)]
pub fn write_press(
    dir: &Path,
    pb: &PressProblem,
    press: &OptimalPress,
    analysis: &Analysis,
    ctx: &SummaryContext,
    solve_s: f64,
    like: Option<&Path>,
    extra: &[ExtraColumn],
) -> Result<Summary, Error> {
    write_timeseries(dir, analysis, None, extra)?;
    let like = like.map(|p| p.display().to_string());
    let s = with_optimal_sections(summary(analysis, ctx), pb, press, solve_s, like.as_deref());
    write_summary(&dir.join("summary.json"), &s)?;
    Ok(s)
}
