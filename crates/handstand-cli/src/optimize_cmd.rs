//! `handstand optimize`: the optimal press from an initial position to the handstand
//! (`handstand::optimal_press`), analysed and written as `analyze` writes a film.

use crate::analyze_cmd::{
    context, declares_synthetic, placed, write_outputs, write_summary, AnalysisInputArgs,
};
use crate::failure::Failure;
use clap::{Args, ValueEnum};
use handstand::analysis::Analysis;
use handstand::optimal_press::{
    optimize, FilmPress, GhjfShare, Objective, OptimalPress, PressProblem, SolverOptions,
    Transcription, REFINEMENT_TOLERANCE, STARTS_AGREE,
};
use handstand::plausibility::{press_time_plausible, PLAUSIBLE_PRESS_TIME_S};
use handstand_io::subject_toml::read_subject;
use handstand_io::summary::{
    ObjectiveSummary, OptimizationSummary, RefinementSummary, SolverSummary, Summary,
    SummaryContext,
};
use handstand_io::InputError;
use std::path::PathBuf;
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

/// The press like the film, for `--like` (`PressProblem::like_film`), and the film's context.
fn from_film(
    args: &OptimizeArgs,
    path: &std::path::Path,
    subject: &handstand_io::subject_toml::LoadedSubject,
) -> Result<(FilmPress, SummaryContext), Failure> {
    let loaded = crate::input::load_trial(
        path,
        &args.input.formats,
        args.input.max_gap,
        &subject.subject,
    )?;
    let film: Analysis = handstand::analysis::analyze(
        &loaded.trial,
        &subject.subject,
        &args.input.analysis_options(),
    )
    .map_err(|e| placed(path, &loaded, subject, e))?;
    let ctx = context(path, &loaded, subject, declares_synthetic(path));
    Ok((PressProblem::like_film(&film), ctx))
}

fn lengths_from_subject(
    path: &std::path::Path,
    s: &handstand::segments::Subject,
) -> Result<[f64; 3], Failure> {
    let mut out = [0.0; 3];
    for (i, key) in ["arms", "trunk", "legs"].iter().enumerate() {
        out[i] = s.overrides[i].length_m.ok_or_else(|| {
            InputError::new(
                path,
                "optimize without --like needs every link length in the subject file",
            )
            .at_key(format!("{key}.length_m"))
        })?;
    }
    Ok(out)
}

/// The problem from the options (and the film), each option overriding the film; with what
/// was assumed of a film without IP or FP.
fn problem(
    args: &OptimizeArgs,
) -> Result<(PressProblem, Option<SummaryContext>, Vec<String>), Failure> {
    let subject = read_subject(&args.subject)?;
    let (film, ctx) = match &args.like {
        Some(path) => {
            let (f, c) = from_film(args, path, &subject)?;
            (Some(f), Some(c))
        }
        None => (None, None),
    };
    let like = film.as_ref().map(|f| &f.problem);
    let model = match like {
        Some(f) => f.model,
        None => {
            let lengths = lengths_from_subject(&args.subject, &subject.subject)?;
            subject
                .subject
                .body_model(lengths)
                .map_err(|e| Failure(format!("{}: {e}", args.subject.display())))?
        }
    };
    let need = |given: Option<f64>, from: Option<f64>, option: &str| {
        given
            .or(from)
            .ok_or_else(|| Failure(format!("give {option} (or --like a film to take it from)")))
    };
    let rad = |v: Option<f64>| v.map(f64::to_radians);
    let time_s = need(args.time, like.map(|f| f.time_s), "--time")?;
    let ip_shoulder = need(
        rad(args.ip_shoulder),
        like.map(|f| f.ip_shoulder_rad),
        "--ip-shoulder",
    )?;
    let ip_hip = need(rad(args.ip_hip), like.map(|f| f.ip_hip_rad), "--ip-hip")?;
    let hip_min = need(rad(args.hip_min), like.map(|f| f.hip_min_rad), "--hip-min")?;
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

pub fn run(args: &OptimizeArgs) -> Result<(), Failure> {
    let (pb, film_ctx, film_notes) = problem(args)?;
    let subject = read_subject(&args.subject)?;
    let started = Instant::now();
    let press: OptimalPress =
        optimize(&pb).map_err(|e| Failure(format!("cannot optimize the press: {e}")))?;
    let solve_s = started.elapsed().as_secs_f64();
    let analysis = press
        .analyze(&subject.subject, args.rate)
        .map_err(|e| Failure(format!("cannot analyse the optimal press: {e}")))?;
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
    let staged = crate::staging::stage(&args.out)?;
    let dir = staged.dir();
    let summary = write_press(
        dir,
        &pb,
        &press,
        &analysis,
        &ctx,
        solve_s,
        args.like.as_deref(),
    )?;
    staged.commit()?;
    if !args.quiet {
        print_report(args, &pb, &press, &analysis, &summary, solve_s);
    } else {
        // Quiet still warns: a press that may not be the optimum is not a silent matter.
        for w in &summary.warnings {
            eprintln!("warning: {w}");
        }
    }
    Ok(())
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

/// Writes what `optimize` writes for a press into `dir`: `analyze`'s outputs plus the
/// `objective`, `solver` and `optimization` keys in summary.json; returns the summary.
pub fn write_press(
    dir: &std::path::Path,
    pb: &PressProblem,
    press: &OptimalPress,
    analysis: &Analysis,
    ctx: &SummaryContext,
    solve_s: f64,
    like: Option<&std::path::Path>,
) -> Result<Summary, Failure> {
    let mut s = write_outputs(dir, analysis, ctx)?;
    s.objective = Some(ObjectiveSummary {
        effort_J_s: press.effort,
        name: press.objective.name().to_string(),
        value: press.objective_value,
    });
    let r = &press.solver;
    s.solver = Some(SolverSummary {
        converged: r.converged,
        converged_starts: r.converged_starts,
        converged_to: r
            .refinement
            .map(|f| f.relative_change(press.objective_value)),
        differing_starts: r.differing_starts.clone(),
        iterations: r.iterations,
        kkt_residual: r.kkt_residual,
        refinement: r
            .refinement
            .iter()
            .map(|f| RefinementSummary {
                spans: f.spans,
                value: f.value,
            })
            .collect(),
        solve_s,
        spans: pb.transcription.spans,
        spread: r.spread,
        starts: r.starts,
        value: press.objective_value,
    });
    if !r.differing_starts.is_empty() {
        s.warnings.push(format!(
            "starts {:?} of {} reached other local optima (objective more than {} relative above the best's): the press written is the best found, not proven the global optimum",
            r.differing_starts, r.starts, STARTS_AGREE
        ));
    }
    if let Some(f) = r.refinement {
        if f.relative_change(press.objective_value) > REFINEMENT_TOLERANCE {
            s.warnings.push(format!(
                "the objective on {} spans ({:.5}) differs by {:.2} % from that on {} ({:.5}): the transcription is coarse for this press, try a larger --spans",
                pb.transcription.spans, press.objective_value, 100.0 * f.relative_change(press.objective_value), f.spans, f.value
            ));
        }
    }
    s.optimization = Some(OptimizationSummary {
        ghjf_share: press.ghjf_share,
        ghjf_share_free: matches!(pb.ghjf_share, GhjfShare::Free),
        ghjf_time_s: press.ghjf_time_s,
        hip_min_deg: pb.hip_min_rad.to_degrees(),
        ip_hip_deg: pb.ip_hip_rad.to_degrees(),
        ip_shoulder_deg: pb.ip_shoulder_rad.to_degrees(),
        like: like.map(|p| p.display().to_string()),
        spans: pb.transcription.spans,
        time_s: pb.time_s,
    });
    write_summary(&dir.join("summary.json"), &s)?;
    Ok(s)
}

fn print_report(
    args: &OptimizeArgs,
    pb: &PressProblem,
    press: &OptimalPress,
    a: &Analysis,
    summary: &Summary,
    solve_s: f64,
) {
    let l = pb.model.links.map(|l| l.length_m);
    let peak = a.shoulder_peak();
    println!(
        "optimal press, objective {}  [model output, not a measurement]",
        press.objective.name()
    );
    println!(
        "  body {:.1} kg, links {:.3}/{:.3}/{:.3} m; T {:.2} s from IP (shoulder {:.1}, hip {:.1} deg) to the handstand, hip >= {:.1} deg",
        pb.model.total_mass_kg(), l[0], l[1], l[2], pb.time_s, pb.ip_shoulder_rad.to_degrees(), pb.ip_hip_rad.to_degrees(), pb.hip_min_rad.to_degrees()
    );
    println!(
        "  GHJF at {:.1} % of T ({:.3} s){}",
        100.0 * press.ghjf_share,
        press.ghjf_time_s,
        if matches!(pb.ghjf_share, GhjfShare::Free) {
            ", chosen by the optimization"
        } else {
            ""
        }
    );
    println!(
        "  effort J {:.4} s; peak shoulder torque {:.0} % of planche ({:.1} N m; planche {:.1} N m) at shoulder angle {:.0} deg; impulse {:.1} N m s",
        press.effort, peak.pct_planche, a.frames[peak.frame].loads[1].torque_nm, a.planche_torque_nm, peak.shoulder_angle_rad.to_degrees(), a.shoulder_impulse_nms()
    );
    let r = &press.solver;
    println!(
        "  solver {} after {} iterations; {}/{} starts converged, spread {:.2e}; {:.3} s",
        if r.converged {
            "converged"
        } else {
            "did NOT converge"
        },
        r.iterations,
        r.converged_starts,
        r.starts,
        r.spread,
        solve_s
    );
    if let Some(f) = r.refinement {
        println!(
            "  transcription: {} spans, {} {:.5}; on {} spans {:.5} ({:.2} % apart)",
            pb.transcription.spans,
            press.objective.name(),
            press.objective_value,
            f.spans,
            f.value,
            100.0 * f.relative_change(press.objective_value)
        );
    }
    for w in &summary.warnings {
        println!("  warning: {w}");
    }
    println!(
        "  wrote {}/timeseries.csv and {}/summary.json",
        args.out.display(),
        args.out.display()
    );
}
