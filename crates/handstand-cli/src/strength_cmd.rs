//! `handstand strength`: can this gymnast do it? The film's utilisation (demand / capacity,
//! `handstand::strength`) against that of the press from the same start that keeps the
//! largest utilisation smallest (`optimal_press` with `Objective::Utilisation`), and the
//! verdict: feasible, coordination or strength.

use crate::analyze_cmd::{
    context, declares_synthetic, placed, write_outputs, write_summary, AnalysisInputArgs,
};
use crate::failure::Failure;
use crate::optimize_cmd::{parse_share, write_press};
use clap::Args;
use handstand::analysis::Analysis;
use handstand::optimal_press::GhjfShare;
use handstand::strength::{utilisation_series, Capacities, Direction, StrengthCheck};
use handstand::study::{strength_answers, StrengthAnswers, StrengthLimits};
use handstand_io::capacity_toml::read_capacities;
use handstand_io::columns::{utilisation_column, TIME_FROM_IP_COLUMN};
use handstand_io::subject_toml::read_subject;
use handstand_io::summary::{
    CapacitySummary, MotionCheck, OptimalCheck, StrengthSummary, SummaryContext,
};
use std::path::{Path, PathBuf};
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
    #[arg(long, value_parser = parse_share, default_value = "free")]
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

/// Appends to a timeseries.csv the time from the film's start (`t0_s` on `a`'s clock) and a
/// `<direction>_utilisation` column per joint and direction.
fn with_utilisation(dir: &Path, a: &Analysis, caps: &Capacities, t0_s: f64) -> Result<(), Failure> {
    let path = dir.join("timeseries.csv");
    let text =
        std::fs::read_to_string(&path).map_err(|e| crate::failure::io_failure(&path, "read", e))?;
    let u = utilisation_series(a, caps);
    let mut out = String::with_capacity(text.len() + 50 * u.len());
    for (k, line) in text.lines().enumerate() {
        out.push_str(line);
        if k == 0 {
            out.push(',');
            out.push_str(TIME_FROM_IP_COLUMN);
            for d in Direction::ALL {
                out.push(',');
                out.push_str(&utilisation_column(d));
            }
        } else {
            out.push_str(&format!(",{:.6}", a.frames[k - 1].time_s - t0_s));
            for v in u[k - 1] {
                out.push_str(&format!(",{v:.6}"));
            }
        }
        out.push('\n');
    }
    std::fs::write(&path, out).map_err(|e| crate::failure::io_failure(&path, "write", e))
}

/// A motion's check as summary.json states it, its times from `t0_s` (the film's start on
/// the film's clock; 0 for the best press, which starts there).
fn motion_check(a: &Analysis, c: &StrengthCheck, t0_s: f64) -> MotionCheck {
    let f = |k: usize| &a.frames[k];
    MotionCheck {
        first_failure_shoulder_angle_deg: c
            .first_failure
            .map(|k| f(k).shoulder_angle_rad.to_degrees()),
        first_failure_time_from_ip_s: c.first_failure.map(|k| f(k).time_s - t0_s),
        max_direction: c.max_direction.name().to_string(),
        max_shoulder_angle_deg: f(c.max_frame).shoulder_angle_rad.to_degrees(),
        max_time_from_ip_s: f(c.max_frame).time_s - t0_s,
        max_utilisation: c.max_utilisation,
    }
}

pub fn run(args: &StrengthArgs) -> Result<(), Failure> {
    let subject = read_subject(&args.subject)?;
    let caps = read_capacities(&args.capacity)?;
    let loaded = crate::input::load_trial(
        &args.trial,
        &args.input.formats,
        args.input.max_gap,
        &subject.subject,
    )?;
    let film = handstand::analysis::analyze(
        &loaded.trial,
        &subject.subject,
        &args.input.analysis_options(),
    )
    .map_err(|e| placed(&args.trial, &loaded, &subject, e))?
    .on_apparatus(handstand_io::apparatus::of_trial(&args.trial, &subject)?);
    let film_ctx = context(
        &args.trial,
        &loaded,
        &subject,
        declares_synthetic(&args.trial),
    );
    let limits = StrengthLimits {
        time_s: args.time,
        hip_min_rad: args.hip_min.map(f64::to_radians),
        ghjf_share: args.ghjf_share,
    };
    let started = Instant::now();
    let answers = strength_answers(
        &film,
        &subject.subject,
        &caps.capacities,
        &limits,
        args.rate,
    )
    .map_err(|e| Failure(format!("cannot find the best press: {e}")))?;
    let solve_s = started.elapsed().as_secs_f64();

    let staged = crate::staging::stage(&args.out)?;
    let dir = staged.dir();
    write_outputs(&dir.join("film"), &film, &film_ctx)?;
    with_utilisation(
        &dir.join("film"),
        &film,
        &caps.capacities,
        answers.film_start_s,
    )?;
    let optimal_ctx = SummaryContext {
        input: format!("best press like {}", film_ctx.input),
        subject_name: subject.name.clone(),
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
    )?;
    with_utilisation(&dir.join("optimal"), &answers.best, &caps.capacities, 0.0)?;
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
    staged.commit()?;
    if !args.quiet {
        print_report(args, &film, &answers);
    }
    Ok(())
}

fn print_report(args: &StrengthArgs, film: &Analysis, answers: &StrengthAnswers) {
    println!(
        "{}  strength check  [model output, not a measurement]",
        args.trial.display()
    );
    let (fc, oc) = (&answers.film, &answers.best_check);
    let failure = match fc.first_failure {
        Some(k) => format!(
            "; exceeds capacity first at {:.2} s from IP, shoulder angle {:.0} deg",
            answers.film_time_s(film, k),
            film.frames[k].shoulder_angle_rad.to_degrees()
        ),
        None => String::new(),
    };
    println!(
        "  film          largest utilisation {:.2} ({}){failure}",
        fc.max_utilisation,
        fc.max_direction.name()
    );
    println!(
        "  best press    largest utilisation {:.2} ({})",
        oc.max_utilisation,
        oc.max_direction.name()
    );
    println!("  verdict       {}", answers.verdict.name());
    for n in &answers.notes {
        println!("  note: {n}");
    }
    println!(
        "  wrote {}/summary.json, {}/film/ and {}/optimal/",
        args.out.display(),
        args.out.display(),
        args.out.display()
    );
}
