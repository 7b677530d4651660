//! `handstand analyze`: a digitized press in; joint torques, balance and phases out.

use crate::error::{io_error, Error, Usage};
use crate::input::InputArgs;
use crate::outputs::{write_chain_outputs, write_outputs_with_bands, write_text};
use crate::progress::{Progress, Silent, Steps};
use crate::source::{expand, folder_names, Source};
use crate::staging::stage;
use clap::{Args, ValueEnum};
use handstand::analysis::{Analysis, AnalysisOptions, CutoffChoice, Facing};
use handstand::gaps::DEFAULT_MAX_GAP_FRAMES;
use handstand::phases::PhaseOptions;
use handstand::uncertainty::{assess, NoiseModel, UncertaintyOptions, DEFAULT_CUTOFF_SD_HZ};
use handstand::variation::Variation;
use handstand_io::output::TrialRow;
use handstand_io::subject_toml::{read_subject, LoadedSubject};
use handstand_io::summary::Summary;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

#[derive(Args, Debug, Clone)]
#[command(after_help = "Examples:
  handstand analyze examples/subject1.csv --subject examples/subject1.toml --out out
  handstand analyze press_mm.csv --units mm --subject me.toml --out out --hampel 5,3
  handstand analyze openpose_folder --fps 30 --scale 0.0031 --subject me.toml --out out
  handstand analyze half_press.csv --subject me.toml --out out --fp-time 2.7
  handstand analyze press.mp4 --subject me.toml --out out

Before any physics the trial is checked: segment lengths that are no human body's stop the run
and name the unit that would fit; rounded clocks are rebuilt; any motion gets its loads, and
phases that are not found are null with the reason (docs/INPUT.md, docs/PHASES.md).")]
pub struct AnalyzeArgs {
    /// Trials: handstand CSV (time, wrist_x, wrist_y, shoulder_x, ... in any order), OpenSim
    /// TRC, C3D, a folder of OpenPose JSON files, MediaPipe CSV/JSON, a Kinovea export, a
    /// video (keypoints found by BlazePose, written to keypoints.csv and overlay/ in the
    /// output folder; docs/VIDEO.md) or a folder of numbered PNG/JPEG frames (with --fps).
    /// Several files, or a folder of them, are analysed in parallel.
    #[arg(required = true)]
    pub trials: Vec<PathBuf>,

    /// Subject TOML: mass_kg (required), table (dempster, de_leva_male, de_leva_female) and
    /// optional [arms], [trunk], [legs] overrides (see the README). With several trials, a
    /// TOML file beside a trial with the same name (press.csv, press.toml) takes precedence.
    #[arg(long, short)]
    pub subject: Option<PathBuf>,

    /// Output folder for timeseries.csv and summary.json (created if missing); with several
    /// trials, one folder per trial inside it and trials.csv, a table of all of them.
    #[arg(long, short)]
    pub out: PathBuf,

    /// Also write OpenSim storage files: angles.sto (joint angles, inDegrees=yes) and
    /// loads.sto (joint forces and moments with OpenSim's inverse-dynamics names).
    #[arg(long)]
    pub sto: bool,

    /// Also write markers.trc: the filtered planar joint coordinates, for OpenSim.
    #[arg(long)]
    pub trc: bool,

    #[command(flatten)]
    pub input: AnalysisInputArgs,

    #[command(flatten)]
    pub uncertainty: UncertaintyArgs,

    /// With several trials, stop at the first that fails and write nothing (by default every
    /// good trial is analysed and written, each bad one is a row of trials.csv with its error,
    /// and the exit code is 1 if any failed).
    #[arg(long)]
    pub fail_fast: bool,

    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// How to read a trial and analyse it: shared by analyze, simulate --like and study.
#[derive(Args, Debug, Clone)]
pub struct AnalysisInputArgs {
    /// Low-pass cutoff in Hz for Winter's zero-lag Butterworth, "auto" for a cutoff per
    /// coordinate by Winter's residual analysis, or "none" to use the coordinates as they are.
    #[arg(long, default_value = "2", value_parser = parse_cutoff)]
    pub cutoff: CutoffChoice,

    /// Which way the gymnast faces: auto decides from the data (the hip flexes forward only:
    /// the side of the legs in the most flexed frame, if the hip bends 45° or more; else the
    /// data are taken as given, facing +x, with a note); data facing -x are mirrored (x -> -x)
    /// and the output says so. E.g. --facing -x.
    #[arg(long, value_enum, default_value_t = FacingArg::Auto, allow_hyphen_values = true)]
    pub facing: FacingArg,

    /// Time (s) of the initial position IP, instead of detecting it; the other events are still
    /// detected.
    #[arg(long)]
    pub ip_time: Option<f64>,

    /// Time (s) of greatest hip joint flexion GHJF, instead of the smallest hip angle between IP and FP.
    #[arg(long)]
    pub ghjf_time: Option<f64>,

    /// Time (s) of the final position FP, instead of detecting it (e.g. --fp-time 6.5 for a
    /// press that ends without coming to rest); the other events are still detected.
    #[arg(long)]
    pub fp_time: Option<f64>,

    /// Share of the peak trunk/leg angular speed that counts as moving, for detecting IP and FP.
    #[arg(long, default_value_t = 0.05)]
    pub phase_threshold: f64,

    /// Longest run of missing samples (frames) filled by linear interpolation; longer gaps are an error.
    #[arg(long, default_value_t = DEFAULT_MAX_GAP_FRAMES)]
    pub max_gap: usize,

    #[command(flatten)]
    pub formats: InputArgs,
}

/// How sure the numbers are (issue 9; README "How sure are the numbers").
#[derive(Args, Debug, Clone)]
pub struct UncertaintyArgs {
    /// Repeat the analysis N times (N >= 2), each draw perturbed by digitizing noise, segment
    /// parameters and table, cutoff and segment lengths, and give 5-95 % bands: _p05/_p95
    /// columns in timeseries.csv, "uncertainty" in summary.json (with each source's share of
    /// the variance of the peak, from one-source-at-a-time runs). Off by default.
    #[arg(long, value_name = "N", value_parser = parse_draws)]
    pub uncertainty: Option<usize>,

    /// Seed of the draws: the same seed gives the same bands.
    #[arg(long, value_name = "K", default_value_t = 1, requires = "uncertainty")]
    pub seed: u64,

    /// Digitizing noise sigma, mm, for every coordinate (0 switches the noise off); by
    /// default estimated per coordinate from the residual between the raw and the filtered
    /// coordinates, corrected for the share of white noise the filter passes.
    #[arg(long, value_name = "SIGMA", value_parser = parse_noise_mm, requires = "uncertainty")]
    pub noise_mm: Option<f64>,

    /// Segment parameters: "published" draws each link's mass fraction, CM location and
    /// radius of gyration from published between-subject spreads (masses renormalized to the
    /// body mass), the table (Dempster or de Leva, even odds) and the link lengths (the spread
    /// of the digitized distances); a number scales those spreads (2 = twice); "none"
    /// switches all of these off.
    #[arg(long, value_name = "none|published|SCALE", default_value = "published", value_parser = parse_segment_sd, requires = "uncertainty")]
    pub segment_sd: f64,

    /// SD of the cutoff, Hz, drawn around the one chosen (a normal truncated to 0.25 x the
    /// cutoff ... 0.9 x Nyquist); 0 switches it off. Applies to a cutoff given in Hz.
    #[arg(long, value_name = "HZ", default_value_t = DEFAULT_CUTOFF_SD_HZ, value_parser = parse_cutoff_sd, requires = "uncertainty")]
    pub cutoff_sd: f64,
}

fn parse_draws(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if n >= 2 => Ok(n),
        _ => Err(format!(
            "'{s}' is not a number of draws: give a whole number, at least 2"
        )),
    }
}

fn parse_nonnegative(s: &str, what: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not {what}: give a number, 0 or more")),
    }
}

fn parse_noise_mm(s: &str) -> Result<f64, String> {
    parse_nonnegative(s, "a noise sigma in mm")
}

fn parse_cutoff_sd(s: &str) -> Result<f64, String> {
    parse_nonnegative(s, "a cutoff SD in Hz")
}

fn parse_segment_sd(s: &str) -> Result<f64, String> {
    match s.to_ascii_lowercase().as_str() {
        "none" => Ok(0.0),
        "published" => Ok(1.0),
        v => parse_nonnegative(v, "a segment spread: give none, published or a scale of it"),
    }
}

impl UncertaintyArgs {
    /// The options of `handstand::uncertainty::assess`, None without --uncertainty.
    pub fn options(&self) -> Option<UncertaintyOptions> {
        Some(UncertaintyOptions {
            draws: self.uncertainty?,
            seed: self.seed,
            noise: match self.noise_mm {
                None => NoiseModel::Estimated,
                Some(mm) if mm > 0.0 => NoiseModel::Given(mm / 1000.0),
                Some(_) => NoiseModel::Off,
            },
            segment_scale: self.segment_sd,
            cutoff_sd_hz: self.cutoff_sd,
            shares: true,
        })
    }
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum FacingArg {
    Auto,
    #[value(name = "+x")]
    PlusX,
    #[value(name = "-x")]
    MinusX,
}

fn parse_cutoff(s: &str) -> Result<CutoffChoice, String> {
    match s.to_ascii_lowercase().as_str() {
        "none" => Ok(CutoffChoice::None),
        "auto" => Ok(CutoffChoice::Auto),
        v => match v.parse::<f64>() {
            Ok(hz) if hz.is_finite() && hz > 0.0 => Ok(CutoffChoice::Hz(hz)),
            _ => Err(format!(
                "'{s}' is not a cutoff: give a positive number of Hz, auto or none"
            )),
        },
    }
}

impl AnalysisInputArgs {
    pub fn analysis_options(&self) -> AnalysisOptions {
        AnalysisOptions {
            cutoff: self.cutoff,
            facing: match self.facing {
                FacingArg::Auto => Facing::Auto,
                FacingArg::PlusX => Facing::PositiveX,
                FacingArg::MinusX => Facing::NegativeX,
            },
            phases: PhaseOptions {
                threshold: self.phase_threshold,
                ip_time_s: self.ip_time,
                ghjf_time_s: self.ghjf_time,
                fp_time_s: self.fp_time,
            },
        }
    }
}

/// Writes the OpenSim files that were asked for.
fn write_opensim(dir: &Path, a: &Analysis, sto: bool, trc: bool) -> Result<(), Error> {
    if sto {
        write_text(
            &dir.join("angles.sto"),
            &handstand_io::opensim::angles_sto(a),
        )?;
        write_text(&dir.join("loads.sto"), &handstand_io::opensim::loads_sto(a))?;
    }
    if trc {
        write_text(
            &dir.join("markers.trc"),
            &handstand_io::opensim::markers_trc(a),
        )?;
    }
    Ok(())
}

/// The subject of a trial: a same-named TOML beside it when analysing several, else --subject.
fn subject_for(trial: &Path, args: &AnalyzeArgs, batch: bool) -> Result<LoadedSubject, Error> {
    let beside = trial.with_extension("toml");
    match (&args.subject, batch && beside.is_file()) {
        (_, true) => Ok(read_subject(&beside)?),
        (Some(s), false) => Ok(read_subject(s)?),
        (None, false) => Err(Usage::says(format!("{}: give ", trial.display()))
            .option("subject")
            .text(format!(
                " (or, with several trials, a {} beside it)",
                beside.display()
            ))
            .into()),
    }
}

/// Reads and analyses one trial and writes its outputs into `dir`.
fn analyze_one(
    trial: &Path,
    args: &AnalyzeArgs,
    dir: &Path,
    batch: bool,
    progress: &dyn Progress,
) -> Result<(Analysis, Summary), Error> {
    let variation = args.input.formats.variation.0;
    if variation != Variation::Pike
        && (args.uncertainty.uncertainty.is_some() || args.sto || args.trc)
    {
        return Err(Usage::says("")
            .option("uncertainty")
            .text(", ")
            .option("sto")
            .text(" and ")
            .option("trc")
            .text(format!(
                " are for the pike press: they state the three-link model, which the {variation} press is not"
            ))
            .into());
    }
    let subject = subject_for(trial, args, batch)?;
    let source = Source::read(trial, &args.input, subject, Some(dir), progress)?;
    let opts = args.input.analysis_options();
    if variation != Variation::Pike {
        let chain = source.analyze_chain(variation, &opts)?;
        let s = write_chain_outputs(dir, &chain, &source.context())?;
        return Ok((chain.three_link_view(), s));
    }
    let a = source.analyze(&opts)?;
    let bands = args
        .uncertainty
        .options()
        .map(|u| assess(&source.loaded.trial, &source.subject.subject, &opts, &a, &u));
    let s = write_outputs_with_bands(dir, &a, &source.context(), bands.as_ref())?;
    write_opensim(dir, &a, args.sto, args.trc)?;
    Ok((a, s))
}

/// What `analyze` made.
// One per run, moved once: its size costs nothing.
#[allow(clippy::large_enum_variant)]
pub enum AnalyzeOutput {
    /// One trial: its analysis and summary.json.
    One {
        analysis: Analysis,
        summary: Summary,
        /// The files written, relative to the output folder (`staging::Staged::commit`).
        files: Vec<String>,
    },
    /// Several, each in its folder, listed in trials.csv (`table`, in the output folder).
    Batch {
        trials: usize,
        table: PathBuf,
        files: Vec<String>,
    },
}

pub fn run(args: &AnalyzeArgs, progress: &dyn Progress) -> Result<AnalyzeOutput, Error> {
    let trials = expand(&args.trials)?;
    let staged = stage(&args.out)?;
    if trials.len() == 1 {
        let (analysis, summary) = analyze_one(&trials[0], args, staged.dir(), false, progress)?;
        let files = staged.commit()?;
        return Ok(AnalyzeOutput::One {
            analysis,
            summary,
            files,
        });
    }
    let names = folder_names(&trials);
    progress.begin(Steps::Trials, trials.len() as u64);
    let done = AtomicU64::new(0);
    let analyse = |(t, n): (&PathBuf, &String)| {
        let r = analyze_one(t, args, &staged.dir().join(n), true, &Silent).map(|(_, s)| s);
        progress.reached(done.fetch_add(1, Ordering::Relaxed) + 1);
        r
    };
    let jobs = trials.par_iter().zip(names.par_iter());
    let results: Vec<Result<Summary, Error>> = if args.fail_fast {
        // Rayon stops handing out trials at the first error; the staging folder is dropped.
        let all = jobs.map(analyse).collect::<Result<Vec<Summary>, Error>>();
        progress.end();
        all.map_err(|e| Error::Stopped {
            error: Box::new(e),
            out: args.out.clone(),
        })?
        .into_iter()
        .map(Ok)
        .collect()
    } else {
        let all = jobs.map(analyse).collect();
        progress.end();
        all
    };
    for (name, r) in names.iter().zip(&results) {
        if r.is_err() {
            // What a failed trial wrote before it failed is not an output.
            let dir = staged.dir().join(name);
            if dir.exists() {
                std::fs::remove_dir_all(&dir).map_err(|e| io_error(&dir, "remove", e))?;
            }
        }
    }
    let table = handstand_io::output::trials_table(
        &trials
            .iter()
            .zip(&names)
            .zip(&results)
            .map(|((t, n), r)| TrialRow {
                trial: t.display().to_string(),
                folder: n.clone(),
                outcome: r.as_ref().map_err(|e| e.to_string()),
            })
            .collect::<Vec<_>>(),
    );
    write_text(&staged.dir().join(TRIALS_TABLE), &table)?;
    let files = staged.commit()?;
    let total = trials.len();
    let failures: Vec<Error> = results.into_iter().filter_map(Result::err).collect();
    if !failures.is_empty() {
        return Err(Error::Batch {
            failures,
            total,
            table: args.out.join(TRIALS_TABLE),
        });
    }
    Ok(AnalyzeOutput::Batch {
        trials: total,
        table: args.out.join(TRIALS_TABLE),
        files,
    })
}

/// The table of a batch's trials, in its output folder.
pub const TRIALS_TABLE: &str = "trials.csv";
