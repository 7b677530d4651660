//! `handstand simulate`: smooth presses from a plan or like a film, and deeper-pike variants.

use crate::analyze::AnalysisInputArgs;
use crate::error::{io_error, Error, Usage};
use crate::optimize::press_time_warning;
use crate::outputs::{
    write_chain_outputs, write_chain_timeseries_file, write_outputs, write_summary, write_text,
    write_timeseries,
};
use crate::progress::Silent;
use crate::source::Source;
use crate::staging::stage;
use clap::Args;
use handstand::analysis::Analysis;
use handstand::study::{hip_variants, HipVariant};
use handstand::synthesis::{
    plan_like, simulate, simulate_chain, split_arms, PressPlan, SynthesisError,
};
use handstand::variation::Variation;
use handstand_io::columns::comparison_csv;
use handstand_io::plan_toml::{check_ghjf_hip, read_plan};
use handstand_io::subject_toml::read_subject;
use handstand_io::summary::{
    chain_simulation_summary, simulation_summary, variant_folder, SummaryContext,
};
use handstand_io::InputError;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("source").required(true).args(["plan", "like"])))]
pub struct SimulateArgs {
    /// Subject TOML. With --plan it must give every link length (length_m in [arms],
    /// [trunk] and [legs]); with --like the lengths come from the trial.
    #[arg(long, short)]
    pub subject: PathBuf,

    /// Plan TOML: postures at IP, GHJF, FP (and optional [[via]] postures), timing and
    /// velocity profile. See examples/plan.toml.
    #[arg(long)]
    pub plan: Option<PathBuf>,

    /// A digitized trial to simulate like the paper: its postures at IP, GHJF and FP and its
    /// timing, done smoothly. Writes the film's analysis to DIR/film and a comparison.
    #[arg(long)]
    pub like: Option<PathBuf>,

    /// Output folder: timeseries.csv and summary.json of the simulation, plus variants,
    /// comparison and figures.
    #[arg(long, short)]
    pub out: PathBuf,

    /// Reductions (degrees) of the hip angle at GHJF to simulate too, e.g. 5,10: a deeper
    /// pike. A negative reduction, e.g. -10, is a shallower pike. Each must leave the hip
    /// angle at GHJF within 10-210 degrees and smaller than at every other posture (GHJF is
    /// the greatest hip flexion), or nothing is simulated.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = parse_reduction)]
    pub hip_reduction: Vec<f64>,

    /// Samples per second of the simulation with --like (a plan sets its own).
    #[arg(long, default_value_t = 100.0)]
    pub sim_rate: f64,

    #[command(flatten)]
    pub input: AnalysisInputArgs,

    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A `--hip-reduction` value: a finite number of degrees.
pub fn parse_reduction(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(d) if d.is_finite() => Ok(d),
        _ => Err(format!("'{s}' is not a number of degrees")),
    }
}

/// Checks that every reduction leaves a valid hip angle at GHJF (`check_ghjf_hip`), before
/// anything is simulated. `key_names` name the plan's postures where it came from a file.
fn check_reductions(
    plan: &PressPlan,
    key_names: &[String],
    reductions_deg: &[f64],
    source: &Path,
) -> Result<(), Error> {
    let n = plan.keys.len();
    let names: Vec<String> = (0..n)
        .map(|i| match key_names.get(i) {
            Some(name) => name.clone(),
            None if i == 0 => "IP".into(),
            None if i == plan.ghjf => "GHJF".into(),
            None if i == n - 1 => "FP".into(),
            None => format!("key posture {i}"),
        })
        .collect();
    for &d in reductions_deg {
        check_ghjf_hip(&plan.with_ghjf_hip_reduced(d.to_radians()), &names).map_err(|problem| {
            Usage::says("").option("hip-reduction").text(format!(
                " {d}: the hip angle at GHJF of {} would be invalid: {problem}",
                source.display()
            ))
        })?;
    }
    Ok(())
}

/// The change of the hip angle at GHJF of a variant, for people: `-10 deg` for a reduction
/// of 10 (deeper), `+10 deg` for a reduction of -10 (shallower).
pub fn hip_change(reduction_deg: f64) -> String {
    format!("{:+} deg", 0.0 - reduction_deg)
}

/// Writes the simulation and its variants into `dir`.
pub fn write_simulation(
    dir: &Path,
    sim: &Analysis,
    plan: &PressPlan,
    variants: &[HipVariant],
    source: &str,
) -> Result<(), Error> {
    write_timeseries(dir, sim, None, &[])?;
    write_summary(
        &dir.join("summary.json"),
        &simulation_summary(sim, plan, variants, source),
    )?;
    for v in variants {
        let ctx = SummaryContext {
            input: format!(
                "{source}, hip angle at GHJF {}",
                hip_change(v.reduction_deg)
            ),
            synthetic: true,
            ..Default::default()
        };
        write_outputs(
            &dir.join(variant_folder(v.reduction_deg)),
            &v.analysis,
            &ctx,
        )?;
    }
    Ok(())
}

fn write_figures(dir: &Path, figures: &[(String, String)]) -> Result<(), Error> {
    let fig = dir.join("figures");
    std::fs::create_dir_all(&fig).map_err(|e| io_error(&fig, "create the folder", e))?;
    for (name, svg) in figures {
        write_text(&fig.join(name), svg)?;
    }
    Ok(())
}

/// Every link length of a subject file, which a plan needs (`command` says which needs
/// them, e.g. "simulate --plan").
pub fn lengths_from_subject(
    path: &Path,
    s: &handstand::segments::Subject,
    command: &str,
) -> Result<[f64; 3], Error> {
    let mut out = [0.0; 3];
    for (i, key) in ["arms", "trunk", "legs"].iter().enumerate() {
        out[i] = s.overrides[i].length_m.ok_or_else(|| {
            InputError::new(
                path,
                format!("{command} needs every link length in the subject file"),
            )
            .at_key(format!("{key}.length_m"))
        })?;
    }
    Ok(out)
}

/// `--like` of a trial without a whole press, naming the events not found and why.
fn needs_a_whole_press(trial: &Path, phases: &handstand::phases::PhaseEvents) -> Usage {
    Usage::says(format!("{}: ", trial.display()))
        .option("like")
        .text(format!(
            " needs a whole press: {}",
            phases
                .not_found
                .iter()
                .map(|(event, why)| format!("{event} not found ({why})"))
                .collect::<Vec<_>>()
                .join("; ")
        ))
}

fn give_plan_or_like() -> Error {
    Usage::says("give ")
        .option("plan")
        .text(" or ")
        .option("like")
        .into()
}

/// A simulation's error placed in its source: an unbalanceable posture of a plan is named
/// by its key in the file.
fn simulation_error(source: &Path, key_names: &[String], e: SynthesisError) -> Error {
    match &e {
        SynthesisError::Unbalanceable { key: Some(k), .. } if *k < key_names.len() => {
            Error::refused(format!("{}: key '{}'", source.display(), key_names[*k]), e)
        }
        _ => Error::refused(source.display(), e),
    }
}

/// What `simulate` made.
pub struct SimulateOutput {
    /// The files written, relative to the output folder (`staging::Staged::commit`).
    pub files: Vec<String>,
    /// "simulation of <plan or trial>".
    pub label: String,
    pub simulation: Analysis,
    /// With `--like`: the film's analysis.
    pub film: Option<Analysis>,
    pub variants: Vec<HipVariant>,
    /// The subject's warnings, and the plan's time where it is no press's.
    pub warnings: Vec<String>,
}

pub fn run(args: &SimulateArgs) -> Result<SimulateOutput, Error> {
    let variation = args.input.formats.variation.0;
    if variation != Variation::Pike {
        return run_chain(args, variation);
    }
    let subject = read_subject(&args.subject)?;
    let mut key_names: Vec<String> = Vec::new();
    let warnings = subject.warnings.clone();
    let (plan, lengths, source, film) = match (&args.plan, &args.like) {
        (Some(plan_path), _) => {
            let loaded = read_plan(plan_path)?;
            let plan = loaded.plan;
            key_names = loaded.key_names;
            if let Some(k) = plan.keys.iter().position(|k| k.elbow_rad.is_some()) {
                return Err(Usage::says(format!(
                    "{}: key '{}.elbow_deg' plans a bent arm: give ",
                    plan_path.display(),
                    key_names[k]
                ))
                .option("variation")
                .text(" bent-arm (the pike press's arms are straight)")
                .into());
            }
            let lengths = lengths_from_subject(&args.subject, &subject.subject, "simulate --plan")?;
            (plan, lengths, plan_path.clone(), None)
        }
        (None, Some(trial_path)) => {
            let film = Source::read(trial_path, &args.input, subject.clone(), None, &Silent)?;
            let analysis = film.analyze(&args.input.analysis_options())?;
            let (plan, _) = plan_like(&analysis, args.sim_rate)
                .ok_or_else(|| needs_a_whole_press(trial_path, &analysis.phases))?;
            let lengths = analysis.model.links.map(|l| l.length_m);
            (plan, lengths, trial_path.clone(), Some((analysis, film)))
        }
        (None, None) => return Err(give_plan_or_like()),
    };
    let sim_err = |e| simulation_error(&source, &key_names, e);
    check_reductions(&plan, &key_names, &args.hip_reduction, &source)?;
    let plan_time = format!("{}: the plan's time from IP to FP,", source.display());
    let warnings: Vec<String> = warnings
        .into_iter()
        .chain(press_time_warning(plan.total_time_s(), &plan_time))
        .collect();
    let sim = simulate(&subject.subject, lengths, &plan).map_err(sim_err)?;
    let variants = hip_variants(&subject.subject, lengths, &plan, &sim, &args.hip_reduction)
        .map_err(sim_err)?;
    let label = format!("simulation of {}", source.display());
    let staged = stage(&args.out)?;
    let out = staged.dir();
    write_simulation(out, &sim, &plan, &variants, &label)?;
    let mut figures = Vec::new();
    if let Some((film, from)) = &film {
        write_outputs(&out.join("film"), film, &from.context())?;
        write_text(&out.join("comparison.csv"), &comparison_csv(film, &sim))?;
        figures.extend(handstand_report::figures::comparison_figures(
            &source.display().to_string(),
            film,
            &sim,
        ));
    }
    if !variants.is_empty() {
        figures.push((
            "hip_variants.svg".into(),
            handstand_report::figures::variant_figure(&label, &sim, &variants),
        ));
    }
    if !figures.is_empty() {
        write_figures(out, &figures)?;
    }
    let files = staged.commit()?;
    Ok(SimulateOutput {
        files,
        label,
        simulation: sim,
        film: film.map(|(a, _)| a),
        variants,
        warnings,
    })
}

/// `simulate --variation V` for a variation other than the pike press: the press of the plan
/// (its `elbow_deg`s) or like the film (its elbow angles at IP, GHJF and FP too), on the
/// variation's chain (`synthesis::simulate_chain`).
fn run_chain(args: &SimulateArgs, variation: Variation) -> Result<SimulateOutput, Error> {
    if !args.hip_reduction.is_empty() {
        return Err(Usage::says("")
            .option("hip-reduction")
            .text(format!(
                " is for the pike press: the {variation} press's deeper-pike variants are not offered"
            ))
            .into());
    }
    let subject = read_subject(&args.subject)?;
    let mut key_names: Vec<String> = Vec::new();
    let (plan, lengths, source, film) = match (&args.plan, &args.like) {
        (Some(plan_path), _) => {
            let loaded = read_plan(plan_path)?;
            key_names = loaded.key_names;
            let lengths = lengths_from_subject(&args.subject, &subject.subject, "simulate --plan")?;
            (
                loaded.plan,
                split_arms(variation, lengths),
                plan_path.clone(),
                None,
            )
        }
        (None, Some(trial_path)) => {
            let film = Source::read(trial_path, &args.input, subject.clone(), None, &Silent)?;
            let analysis = film.analyze_chain(variation, &args.input.analysis_options())?;
            let view = analysis.three_link_view();
            let (mut plan, completed) = plan_like(&view, args.sim_rate)
                .ok_or_else(|| needs_a_whole_press(trial_path, &analysis.phases))?;
            if let (Some(q), Some(p)) = (analysis.inner_index("elbow"), analysis.phases.complete())
            {
                let elbow = |k: usize| Some(analysis.frames[k].joint_angles_rad[q]);
                plan.keys[0].elbow_rad = elbow(p.ip);
                plan.keys[plan.ghjf].elbow_rad = elbow(p.ghjf);
                // A press that did not finish is simulated to a straight handstand.
                let last = plan.keys.len() - 1;
                plan.keys[last].elbow_rad = if completed { elbow(p.fp) } else { None };
            }
            let lengths = analysis.chain.links().iter().map(|l| l.length_m).collect();
            (plan, lengths, trial_path.clone(), Some((analysis, film)))
        }
        (None, None) => return Err(give_plan_or_like()),
    };
    let sim_err = |e| simulation_error(&source, &key_names, e);
    let plan_time = format!("{}: the plan's time from IP to FP,", source.display());
    let warnings: Vec<String> = subject
        .warnings
        .iter()
        .cloned()
        .chain(press_time_warning(plan.total_time_s(), &plan_time))
        .collect();
    let sim = simulate_chain(&subject.subject, variation, &lengths, &plan).map_err(sim_err)?;
    let label = format!("simulation of {}", source.display());
    let staged = stage(&args.out)?;
    let out = staged.dir();
    std::fs::create_dir_all(out).map_err(|e| io_error(out, "create the output folder", e))?;
    write_chain_timeseries_file(out, &sim)?;
    write_summary(
        &out.join("summary.json"),
        &chain_simulation_summary(&sim, &plan, &label),
    )?;
    let sim_view = sim.three_link_view();
    let film = match film {
        Some((film, from)) => {
            write_chain_outputs(&out.join("film"), &film, &from.context())?;
            let film_view = film.three_link_view();
            write_text(
                &out.join("comparison.csv"),
                &comparison_csv(&film_view, &sim_view),
            )?;
            write_figures(
                out,
                &handstand_report::figures::comparison_figures(
                    &source.display().to_string(),
                    &film_view,
                    &sim_view,
                ),
            )?;
            Some(film_view)
        }
        None => None,
    };
    let files = staged.commit()?;
    Ok(SimulateOutput {
        files,
        label,
        simulation: sim_view,
        film,
        variants: Vec::new(),
        warnings,
    })
}
