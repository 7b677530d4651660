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
use handstand::optimal_press::{optimize, GhjfShare, Objective, PressProblem};
use handstand::strength::{
    check, utilisation_series, Capacities, Direction, StrengthCheck, Verdict,
};
use handstand_io::capacity_toml::read_capacities;
use handstand_io::columns::utilisation_column;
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
    /// to FP or to its end).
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

/// Appends a `<direction>_utilisation` column per joint and direction to a timeseries.csv.
fn with_utilisation(dir: &Path, a: &Analysis, caps: &Capacities) -> Result<(), Failure> {
    let path = dir.join("timeseries.csv");
    let text =
        std::fs::read_to_string(&path).map_err(|e| crate::failure::io_failure(&path, "read", e))?;
    let u = utilisation_series(a, caps);
    let mut out = String::with_capacity(text.len() + 40 * u.len());
    for (k, line) in text.lines().enumerate() {
        out.push_str(line);
        if k == 0 {
            for d in Direction::ALL {
                out.push(',');
                out.push_str(&utilisation_column(d));
            }
        } else {
            for v in u[k - 1] {
                out.push_str(&format!(",{v:.6}"));
            }
        }
        out.push('\n');
    }
    std::fs::write(&path, out).map_err(|e| crate::failure::io_failure(&path, "write", e))
}

/// A motion's check as summary.json states it.
fn motion_check(a: &Analysis, c: &StrengthCheck) -> MotionCheck {
    let f = |k: usize| &a.frames[k];
    MotionCheck {
        first_failure_shoulder_angle_deg: c
            .first_failure
            .map(|k| f(k).shoulder_angle_rad.to_degrees()),
        first_failure_time_s: c.first_failure.map(|k| f(k).time_s),
        max_direction: c.max_direction.name().to_string(),
        max_shoulder_angle_deg: f(c.max_frame).shoulder_angle_rad.to_degrees(),
        max_time_s: f(c.max_frame).time_s,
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
    .map_err(|e| placed(&args.trial, &loaded, &subject, e))?;
    let film_ctx = context(
        &args.trial,
        &loaded,
        &subject,
        declares_synthetic(&args.trial),
    );
    let film_check = check(&film, &caps.capacities);

    // The best press starts where the film's movement does (IP, or its first frame when IP
    // was not found) and lasts as long (to FP, or to its end), with no deeper pike.
    let (first, last) = film.movement_range();
    let mut notes: Vec<String> = Vec::new();
    if film.phases.ip.is_none() {
        notes.push(
            "IP not found: the film is checked, and the best press starts, from its first frame"
                .into(),
        );
    }
    if film.phases.fp.is_none() {
        notes.push(
            "FP not found: the film is checked to its end, and the best press lasts as long".into(),
        );
    }
    let f0 = &film.frames[first];
    let film_hip_min = film.frames[first..=last]
        .iter()
        .map(|f| f.hip_angle_rad)
        .fold(f64::INFINITY, f64::min);
    let mut pb = PressProblem::new(
        film.model,
        args.time.unwrap_or(film.frames[last].time_s - f0.time_s),
        (f0.shoulder_angle_rad, f0.hip_angle_rad),
        args.hip_min.map_or(film_hip_min, f64::to_radians),
        args.ghjf_share,
    );
    pb.objective = Objective::Utilisation(Box::new(caps.capacities.clone()));
    let started = Instant::now();
    let press = optimize(&pb).map_err(|e| Failure(format!("cannot optimize the press: {e}")))?;
    let solve_s = started.elapsed().as_secs_f64();
    let optimal = press
        .analyze(&subject.subject, args.rate)
        .map_err(|e| Failure(format!("cannot analyse the best press: {e}")))?;
    let optimal_check = check(&optimal, &caps.capacities);
    let verdict = Verdict::of(film_check.max_utilisation, optimal_check.max_utilisation);

    let staged = crate::staging::stage(&args.out)?;
    let dir = staged.dir();
    write_outputs(&dir.join("film"), &film, &film_ctx)?;
    with_utilisation(&dir.join("film"), &film, &caps.capacities)?;
    let optimal_ctx = SummaryContext {
        input: format!("best press like {}", film_ctx.input),
        subject_name: subject.name.clone(),
        synthetic: true,
        ..Default::default()
    };
    write_press(
        &dir.join("optimal"),
        &pb,
        &press,
        &optimal,
        &optimal_ctx,
        solve_s,
        Some(&args.trial),
    )?;
    with_utilisation(&dir.join("optimal"), &optimal, &caps.capacities)?;
    let summary = StrengthSummary {
        capacity: CapacitySummary {
            file: args.capacity.display().to_string(),
            source: caps.source.clone(),
        },
        film: motion_check(&film, &film_check),
        notes: notes.clone(),
        optimal: OptimalCheck {
            converged: press.solver.converged,
            check: motion_check(&optimal, &optimal_check),
            ghjf_share: press.ghjf_share,
            hip_min_deg: pb.hip_min_rad.to_degrees(),
            time_s: pb.time_s,
        },
        synthetic: film_ctx.synthetic,
        trial: args.trial.display().to_string(),
        verdict: verdict.name().to_string(),
    };
    write_summary(&dir.join("summary.json"), &summary)?;
    staged.commit()?;
    if !args.quiet {
        print_report(args, &film, &film_check, &optimal_check, verdict, &notes);
    }
    Ok(())
}

fn print_report(
    args: &StrengthArgs,
    film: &Analysis,
    fc: &StrengthCheck,
    oc: &StrengthCheck,
    verdict: Verdict,
    notes: &[String],
) {
    println!(
        "{}  strength check  [model output, not a measurement]",
        args.trial.display()
    );
    let failure = match fc.first_failure {
        Some(k) => format!(
            "; exceeds capacity first at {:.2} s, shoulder angle {:.0} deg",
            film.frames[k].time_s,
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
    println!("  verdict       {}", verdict.name());
    for n in notes {
        println!("  note: {n}");
    }
    println!(
        "  wrote {}/summary.json, {}/film/ and {}/optimal/",
        args.out.display(),
        args.out.display(),
        args.out.display()
    );
}
