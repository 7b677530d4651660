//! `handstand study`: the paper's whole study (analysis, smooth simulation, deeper pikes,
//! Tables 1 and 2, Figures 2-8, findings) on the shipped presses or on your own.

use crate::analyze_cmd::{
    context, placed, write_outputs, write_outputs_with_bands, AnalysisInputArgs,
};
use crate::embedded::PRESSES;
use crate::failure::{io_failure, Failure};
use crate::simulate_cmd::write_simulation;
use clap::Args;
use handstand::paper::{PaperTable2, TABLE2};
use handstand::study::study_press;
use handstand::uncertainty::{assess, UncertaintyOptions};
use handstand_io::read::{preprocess, Format, LoadedTrial, ReadOptions};
use handstand_io::subject_toml::{parse_subject, read_subject};
use handstand_io::trial_csv::parse_trial_csv;
use handstand_report::html::RunInfo;
use handstand_report::StudiedPress;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args, Debug)]
pub struct StudyArgs {
    /// Output folder for report.html, table1.csv, table2.csv, figures/ and one folder per press.
    #[arg(long, short, default_value = "handstand-study")]
    pub out: PathBuf,

    /// A press of your own as TRIAL,SUBJECT.toml, the trial in any format analyze reads
    /// (repeat for several); its simulation takes the film's timing. Without any, the
    /// five SYNTHETIC example presses built into the program are studied, each simulated in
    /// the paper's own simulation time (Table 2's parenthesized values).
    #[arg(long, value_name = "TRIAL.csv,SUBJECT.toml")]
    pub press: Vec<String>,

    /// Reductions (degrees) of the hip angle at GHJF for the deeper-pike simulations; a
    /// negative one, e.g. -5, is a shallower pike.
    #[arg(long, value_delimiter = ',', default_value = "5,10", allow_hyphen_values = true, value_parser = crate::simulate_cmd::parse_reduction)]
    pub hip_reduction: Vec<f64>,

    /// Samples per second of the simulations.
    #[arg(long, default_value_t = 100.0)]
    pub sim_rate: f64,

    /// Draws of each film's uncertainty bands (digitizing noise, segment parameters and table,
    /// cutoff, segment lengths at their defaults, as `analyze --uncertainty`): shaded on
    /// Figures 6 and 7, as intervals in Tables 1 and 2, and against the hip variants in the
    /// findings; 0 switches them off.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub uncertainty: usize,

    /// Seed of the draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,

    #[command(flatten)]
    pub input: AnalysisInputArgs,

    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A press to study, read and named.
struct Source {
    id: String,
    label: String,
    file: PathBuf,
    synthetic: bool,
    /// The paper's Table 2 column of the gymnast a built-in example is modeled on.
    paper: Option<PaperTable2>,
    loaded: LoadedTrial,
    subject: handstand_io::subject_toml::LoadedSubject,
}

fn sources(args: &StudyArgs) -> Result<Vec<Source>, Failure> {
    if args.press.is_empty() {
        return PRESSES
            .iter()
            .zip(TABLE2)
            .map(|(p, paper)| {
                let file = PathBuf::from(format!("examples/{}.csv (built in)", p.id));
                let opts = ReadOptions {
                    max_gap_frames: args.input.max_gap,
                    ..Default::default()
                };
                let set = parse_trial_csv(&file, p.trial_csv, Some(1.0), None)?;
                let loaded = preprocess(&file, Format::Csv, set, &opts)?;
                let subject = parse_subject(
                    Path::new(&format!("examples/{}.toml (built in)", p.id)),
                    p.subject_toml,
                )?;
                let n = p.id.trim_start_matches("subject");
                Ok(Source {
                    id: p.id.into(),
                    label: format!("Subject {n} (synthetic)"),
                    file,
                    synthetic: true,
                    paper: Some(paper),
                    loaded,
                    subject,
                })
            })
            .collect();
    }
    let mut specs = Vec::new();
    for spec in &args.press {
        let (trial, subject) = spec
            .split_once(',')
            .ok_or_else(|| Failure(format!("--press '{spec}': give TRIAL,SUBJECT.toml")))?;
        specs.push((PathBuf::from(trial), PathBuf::from(subject)));
    }
    let ids =
        crate::analyze_cmd::folder_names(&specs.iter().map(|s| s.0.clone()).collect::<Vec<_>>());
    let mut out = Vec::new();
    for ((file, subject_path), id) in specs.into_iter().zip(ids) {
        let subject = read_subject(&subject_path)?;
        let loaded = crate::input::load_trial(
            &file,
            &args.input.formats,
            args.input.max_gap,
            &subject.subject,
        )?;
        let synthetic = crate::analyze_cmd::declares_synthetic(&file);
        let label = subject.name.clone().unwrap_or_else(|| id.clone());
        out.push(Source {
            id,
            label,
            file,
            synthetic,
            paper: None,
            loaded,
            subject,
        });
    }
    Ok(out)
}

fn write(path: &Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| io_failure(path, "write", e))
}

pub fn run(args: &StudyArgs) -> Result<(), Failure> {
    let started = Instant::now();
    let sources = sources(args)?;
    let opts = args.input.analysis_options();
    // The example capacities (examples/capacity.toml, an estimate stated in the file) for the
    // strength-or-coordination question of presses that did not complete.
    let capacities = handstand_io::capacity_toml::parse_capacities(
        Path::new("examples/capacity.toml (built in)"),
        include_str!("../../../examples/capacity.toml"),
    )?;
    let studied: Vec<StudiedPress> = sources
        .par_iter()
        .map(|s| {
            let study = study_press(
                &s.loaded.trial,
                &s.subject.subject,
                &opts,
                args.sim_rate,
                &args.hip_reduction,
                s.paper.map(|t| t.simulation),
            )
            .map_err(|e| match e {
                handstand::study::StudyError::Film(e) => placed(&s.file, &s.loaded, &s.subject, e),
                other => Failure(format!("{}: {other}", s.file.display())),
            })?;
            let optimal = handstand::study::optimal_answers(&study.film, &s.subject.subject);
            let strength = (!study.completed).then(|| {
                handstand::study::strength_answers(
                    &study.film,
                    &s.subject.subject,
                    &capacities.capacities,
                )
            });
            let film_bands = (args.uncertainty >= 2).then(|| {
                let u = UncertaintyOptions {
                    draws: args.uncertainty,
                    seed: args.seed,
                    shares: false,
                    ..Default::default()
                };
                assess(&s.loaded.trial, &s.subject.subject, &opts, &study.film, &u)
            });
            Ok(StudiedPress {
                id: s.id.clone(),
                label: s.label.clone(),
                synthetic: s.synthetic,
                paper: s.paper,
                study,
                optimal,
                strength,
                film_bands,
            })
        })
        .collect::<Result<_, Failure>>()?;

    let staged = crate::staging::stage(&args.out)?;
    let out = staged.dir();
    std::fs::create_dir_all(out.join("figures"))
        .map_err(|e| io_failure(out, "create the output folder", e))?;
    for (s, p) in sources.iter().zip(&studied) {
        let dir = out.join(&p.id);
        write_outputs_with_bands(
            &dir.join("film"),
            &p.study.film,
            &context(&s.file, &s.loaded, &s.subject, s.synthetic),
            p.film_bands.as_ref(),
        )?;
        if let Ok(o) = &p.optimal {
            write_outputs(
                &dir.join("optimal"),
                &o.optimal,
                &handstand_io::output::SummaryContext {
                    input: format!("effort-optimal press like {}", s.file.display()),
                    subject_name: s.subject.name.clone(),
                    // Model output, never a measurement.
                    synthetic: true,
                    ..Default::default()
                },
            )?;
        }
        write_simulation(
            &dir.join("simulation"),
            &p.study.simulation,
            &p.study.plan,
            &p.study.hip_variants,
            &format!("simulation like {}", s.file.display()),
        )?;
    }
    let table1 = handstand_report::tables::table1(&studied);
    let table2 = handstand_report::tables::table2(&studied);
    write(
        &out.join("table1.csv"),
        &handstand_report::tables::to_csv(&table1, &studied),
    )?;
    write(
        &out.join("table2.csv"),
        &handstand_report::tables::to_csv(&table2, &studied),
    )?;
    let figures = handstand_report::figures::figures(&studied);
    for (name, figure) in &figures {
        write(&out.join("figures").join(name), &figure.render())?;
    }
    let findings = handstand_report::findings::findings(&studied);
    let run = RunInfo {
        version: env!("CARGO_PKG_VERSION"),
        elapsed_ms: started.elapsed().as_secs_f64() * 1000.0,
        options: opts,
    };
    write(
        &out.join("report.html"),
        &handstand_report::html::report(&studied, &table1, &table2, &findings, &figures, &run),
    )?;
    staged.commit()?;

    if !args.quiet {
        let synthetic = studied.iter().any(|p| p.synthetic);
        println!(
            "handstand study: {} presses{}",
            studied.len(),
            if synthetic {
                " (SYNTHETIC examples generated by the model, not measurements)"
            } else {
                ""
            }
        );
        println!(
            "  {:<26}{:>10}{:>10}{:>12}{:>12}",
            "press", "time (s)", "% to GHJF", "peak % pl.", "simul peak"
        );
        for p in &studied {
            let (f, s) = (&p.study.film, &p.study.simulation);
            println!(
                "  {:<26}{:>10.2}{:>10.0}{:>12.0}{:>12.0}",
                p.label,
                f.timing.total_time_s.unwrap_or(f64::NAN),
                f.timing.pct_ip_to_ghjf.unwrap_or(f64::NAN),
                f.shoulder_peak().pct_planche,
                s.shoulder_peak().pct_planche
            );
        }
        println!(
            "  findings of the paper: {}",
            handstand_report::findings::headline(&findings)
        );
        for f in &findings {
            println!(
                "    [{}] {} ({})",
                if f.reproduced { "yes" } else { "no " },
                f.claim,
                f.origin
            );
        }
        println!("  wrote {} (report.html, table1.csv, table2.csv, figures/, one folder per press) in {:.0} ms", args.out.display(), started.elapsed().as_secs_f64() * 1000.0);
    }
    Ok(())
}
