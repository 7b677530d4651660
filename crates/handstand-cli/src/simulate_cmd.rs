//! `handstand simulate`: smooth presses from a plan or like a film, and deeper-pike variants.

use crate::analyze_cmd::{
    context, declares_synthetic, placed, write_outputs, write_summary, AnalysisInputArgs,
};
use crate::failure::{io_failure, Failure};
use clap::Args;
use handstand::analysis::{Analysis, FrameValue};
use handstand::study::{hip_variants, over_normalized_time, HipVariant};
use handstand::synthesis::{plan_like, simulate, PressPlan};
use handstand_io::plan_toml::{check_ghjf_hip, read_plan};
use handstand_io::subject_toml::read_subject;
use handstand_io::summary::{
    summary, HipVariantSummary, KeyPostureSummary, SimulationSummary, Summary, SummaryContext,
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
) -> Result<(), Failure> {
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
            Failure(format!(
                "--hip-reduction {d}: the hip angle at GHJF of {} would be invalid: {problem}",
                source.display()
            ))
        })?;
    }
    Ok(())
}

/// The change of the hip angle at GHJF of a variant, for people: `-10 deg` for a reduction
/// of 10 (deeper), `+10 deg` for a reduction of -10 (shallower).
fn hip_change(reduction_deg: f64) -> String {
    format!("{:+} deg", 0.0 - reduction_deg)
}

/// The summary of a simulation: the analysis summary plus the plan and the variants.
pub fn simulation_summary(
    sim: &Analysis,
    plan: &PressPlan,
    variants: &[HipVariant],
    source: &str,
) -> Summary {
    let ctx = SummaryContext {
        input: source.to_string(),
        synthetic: true,
        ..Default::default()
    };
    let mut s = summary(sim, &ctx);
    s.simulation = Some(SimulationSummary {
        ghjf_key: plan.ghjf,
        key_postures: plan
            .keys
            .iter()
            .map(|k| KeyPostureSummary {
                cm_x_m: k.cm_x_m,
                hip_deg: k.hip_rad.to_degrees(),
                shoulder_deg: k.shoulder_rad.to_degrees(),
                time_s: k.time_s,
            })
            .collect(),
        profile: format!("{:?}", plan.profile),
        sample_rate_hz: plan.sample_rate_hz,
        wrist: format!("{:?}", plan.wrist),
    });
    s.hip_variants = Some(
        variants
            .iter()
            .map(|v| HipVariantSummary {
                folder: variant_folder(v.reduction_deg),
                impulse_change_pct: v.impulse_change_pct,
                peak_change_pct_points: v.peak_change_pct_points,
                peak_shoulder_pct_planche: v.analysis.shoulder_peak().pct_planche,
                reduction_deg: v.reduction_deg,
                shoulder_impulse_Nms: v.analysis.shoulder_impulse_nms(),
            })
            .collect(),
    );
    s
}

/// `hip_minus_10` for a reduction of 10 degrees (deeper pike), `hip_plus_10` for -10.
pub fn variant_folder(reduction_deg: f64) -> String {
    let sign = if reduction_deg < 0.0 { "plus" } else { "minus" };
    format!(
        "hip_{sign}_{}",
        format!("{}", reduction_deg.abs()).replace('.', "_")
    )
}

/// Writes the simulation and its variants into `dir`.
pub fn write_simulation(
    dir: &Path,
    sim: &Analysis,
    plan: &PressPlan,
    variants: &[HipVariant],
    source: &str,
) -> Result<(), Failure> {
    write_outputs(
        dir,
        sim,
        &SummaryContext {
            input: source.into(),
            synthetic: true,
            ..Default::default()
        },
    )?;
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

/// comparison.csv: film and simulation at 101 points of normalized time, IP to FP.
pub fn comparison_csv(film: &Analysis, sim: &Analysis) -> String {
    let n = 101;
    let cols: [(&str, FrameValue); 4] = [
        ("omega2_rad_s", |f| f.omega_rad_s[1]),
        ("omega3_rad_s", |f| f.omega_rad_s[2]),
        ("shoulder_angle_deg", |f| f.shoulder_angle_rad.to_degrees()),
        ("T_shoulder_pct_planche", |f| f.shoulder_pct_planche),
    ];
    let series: Vec<(Vec<f64>, Vec<f64>)> = cols
        .iter()
        .map(|(_, g)| {
            (
                over_normalized_time(film, n, g),
                over_normalized_time(sim, n, g),
            )
        })
        .collect();
    let mut out = String::from("pct_of_press");
    for (name, _) in &cols {
        out.push_str(&format!(",film_{name},sim_{name}"));
    }
    out.push('\n');
    for i in 0..n {
        out.push_str(&format!("{}", i));
        for (f, s) in &series {
            out.push_str(&format!(",{:.6},{:.6}", f[i], s[i]));
        }
        out.push('\n');
    }
    out
}

fn write_figures(dir: &Path, figures: &[(String, String)]) -> Result<(), Failure> {
    let fig = dir.join("figures");
    std::fs::create_dir_all(&fig).map_err(|e| io_failure(&fig, "create the folder", e))?;
    for (name, svg) in figures {
        let path = fig.join(name);
        std::fs::write(&path, svg).map_err(|e| io_failure(&path, "write", e))?;
    }
    Ok(())
}

fn lengths_from_subject(
    path: &Path,
    s: &handstand::segments::Subject,
) -> Result<[f64; 3], Failure> {
    let mut out = [0.0; 3];
    for (i, key) in ["arms", "trunk", "legs"].iter().enumerate() {
        out[i] = s.overrides[i].length_m.ok_or_else(|| {
            InputError::new(
                path,
                "simulate --plan needs every link length in the subject file",
            )
            .at_key(format!("{key}.length_m"))
        })?;
    }
    Ok(out)
}

pub fn run(args: &SimulateArgs) -> Result<(), Failure> {
    let subject = read_subject(&args.subject)?;
    let mut key_names: Vec<String> = Vec::new();
    let (plan, lengths, source, film) = match (&args.plan, &args.like) {
        (Some(plan_path), _) => {
            let loaded = read_plan(plan_path)?;
            let plan = loaded.plan;
            key_names = loaded.key_names;
            let lengths = lengths_from_subject(&args.subject, &subject.subject)?;
            (plan, lengths, plan_path.clone(), None)
        }
        (None, Some(trial_path)) => {
            let loaded = crate::input::load_trial(
                trial_path,
                &args.input.formats,
                args.input.max_gap,
                &subject.subject,
            )?;
            let film = handstand::analysis::analyze(
                &loaded.trial,
                &subject.subject,
                &args.input.analysis_options(),
            )
            .map_err(|e| placed(trial_path, &loaded, &subject, e))?
            .on_apparatus(handstand_io::apparatus::of_trial(trial_path, &subject)?);
            let (plan, _) = plan_like(&film, args.sim_rate).ok_or_else(|| {
                Failure(format!(
                    "{}: --like needs a whole press: {}",
                    trial_path.display(),
                    film.phases
                        .not_found
                        .iter()
                        .map(|(event, why)| format!("{event} not found ({why})"))
                        .collect::<Vec<_>>()
                        .join("; ")
                ))
            })?;
            let lengths = film.model.links.map(|l| l.length_m);
            let ctx = context(
                trial_path,
                &loaded,
                &subject,
                declares_synthetic(trial_path),
            );
            (plan, lengths, trial_path.clone(), Some((film, ctx)))
        }
        (None, None) => return Err(Failure("give --plan or --like".into())),
    };
    // An unbalanceable posture of a plan is named by its key in the file.
    let sim_err = |e: handstand::synthesis::SynthesisError| match &e {
        handstand::synthesis::SynthesisError::Unbalanceable { key: Some(k), .. }
            if *k < key_names.len() =>
        {
            Failure(format!(
                "{}: key '{}': {e}",
                source.display(),
                key_names[*k]
            ))
        }
        _ => Failure(format!("{}: {e}", source.display())),
    };
    check_reductions(&plan, &key_names, &args.hip_reduction, &source)?;
    if !args.quiet {
        let plan_time = format!("{}: the plan's time from IP to FP,", source.display());
        let time_warning = crate::optimize_cmd::press_time_warning(plan.total_time_s(), &plan_time);
        for w in subject.warnings.iter().chain(&time_warning) {
            eprintln!("warning: {w}");
        }
    }
    let sim = simulate(&subject.subject, lengths, &plan).map_err(sim_err)?;
    let variants = hip_variants(&subject.subject, lengths, &plan, &sim, &args.hip_reduction)
        .map_err(sim_err)?;
    let label = format!("simulation of {}", source.display());
    let staged = crate::staging::stage(&args.out)?;
    let out = staged.dir();
    write_simulation(out, &sim, &plan, &variants, &label)?;
    let mut figures = Vec::new();
    if let Some((film, ctx)) = &film {
        write_outputs(&out.join("film"), film, ctx)?;
        let path = out.join("comparison.csv");
        std::fs::write(&path, comparison_csv(film, &sim))
            .map_err(|e| io_failure(&path, "write", e))?;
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
    staged.commit()?;
    if !args.quiet {
        println!("{label}  [SIMULATED press: model output, not a measurement]");
        let t = &sim.timing;
        println!("  total {:.2} s, {:.0} % IP to GHJF; peak shoulder torque {:.0} % of planche at shoulder angle {:.0} deg", t.total_time_s.unwrap_or(f64::NAN), t.pct_ip_to_ghjf.unwrap_or(f64::NAN), sim.shoulder_peak().pct_planche, sim.shoulder_peak().shoulder_angle_rad.to_degrees());
        if let Some((film, _)) = &film {
            println!(
                "  film: total {:.2} s, peak {:.0} % of planche",
                film.timing.total_time_s.unwrap_or(f64::NAN),
                film.shoulder_peak().pct_planche
            );
        }
        for v in &variants {
            println!(
                "  hip {} at GHJF: peak {:+.1} % of planche, impulse {:+.1} %",
                hip_change(v.reduction_deg),
                v.peak_change_pct_points,
                v.impulse_change_pct
            );
        }
        println!("  wrote {}", args.out.display());
    }
    Ok(())
}
