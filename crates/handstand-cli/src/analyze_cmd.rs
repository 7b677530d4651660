//! `handstand analyze`: a digitized press in; joint torques, balance and phases out.

use crate::failure::Spelling;
use crate::failure::{io_failure, Failure};
use crate::input::{load_trial_and_video, InputArgs};
use crate::staging::stage;
use crate::text_summary::print_summary;
use clap::{Args, ValueEnum};
use handstand::analysis::{
    analyze, Analysis, AnalysisError, AnalysisOptions, CutoffChoice, Facing,
};
use handstand::gaps::DEFAULT_MAX_GAP_FRAMES;
use handstand::phases::PhaseOptions;
use handstand::plausibility::stature_disagreements;
use handstand::uncertainty::{
    assess, NoiseModel, Uncertainty, UncertaintyOptions, DEFAULT_CUTOFF_SD_HZ,
};
use handstand_io::output::{write_timeseries_with_bands, TrialRow};
use handstand_io::read::{count_filled_gaps, median_link_lengths, LoadedTrial};
use handstand_io::subject_toml::{read_subject, LoadedSubject};
use handstand_io::summary::{summary, uncertainty_summary, Summary, SummaryContext};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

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

/// An analysis error, placed in the trial file where it has a frame, or in the subject file
/// when a subject's key contradicts the trial.
pub fn placed(
    file: &Path,
    loaded: &LoadedTrial,
    subject: &LoadedSubject,
    e: AnalysisError,
) -> Failure {
    let at = |frame: usize| {
        loaded
            .locations
            .get(frame)
            .map_or_else(|| file.display().to_string(), |l| l.in_file(file))
    };
    Failure(match &e {
        AnalysisError::NotFinite { frame, .. }
        | AnalysisError::TimeNotIncreasing { frame }
        | AnalysisError::ZeroLengthLink { frame, .. } => {
            format!("{}: {e}", at(*frame))
        }
        AnalysisError::Segment(_) | AnalysisError::SubjectLength { .. } => format!(
            "{}: {e} (the trial's lengths are the medians over the frames of {})",
            subject.file.display(),
            file.display()
        ),
        _ => format!("{}: {e}", file.display()),
    })
}

/// Summary context for a trial read from a file: its gaps, what the reader noticed, and
/// whether it is one of the project's synthetic presses.
pub fn context(
    path: &Path,
    loaded: &LoadedTrial,
    subject: &LoadedSubject,
    synthetic: bool,
) -> SummaryContext {
    let filled_gaps: Vec<String> = loaded
        .filled
        .iter()
        .map(|g| {
            format!(
                "{}: {} frame(s) from frame {} ({}) filled by interpolation",
                g.coordinate, g.frames, g.first_frame, g.first_location
            )
        })
        .collect();
    let gaps = count_filled_gaps(&loaded.filled);
    let mut input_warnings = subject.warnings.clone();
    if let Some(h) = subject.stature_m {
        let digitized = median_link_lengths(&loaded.trial);
        for (i, expected) in stature_disagreements(h, digitized) {
            input_warnings.push(format!(
                "{}: key 'stature_m': {h} m gives {} of about {expected:.2} m (Winter's proportions), the trial's median is {:.2} m: the stature, the trial's scale or its markers are off",
                subject.file.display(),
                ["arms", "trunk", "legs"][i],
                digitized[i]
            ));
        }
    }
    if gaps.gaps > 0 {
        input_warnings.push(format!(
            "{} gap(s) of missing samples, {} frame(s) in all, were filled by interpolation (see filled_gaps, one entry per coordinate)",
            gaps.gaps, gaps.frames
        ));
    }
    SummaryContext {
        input: path.display().to_string(),
        subject_name: subject.name.clone(),
        synthetic,
        filled_gaps,
        input_warnings,
        input_notes: loaded.notes.clone(),
    }
}

fn write_file(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), Failure> {
    let file = File::create(path).map_err(|e| io_failure(path, "create", e))?;
    let mut w = BufWriter::with_capacity(1 << 20, file);
    write(&mut w)
        .and_then(|_| w.flush())
        .map_err(|e| io_failure(path, "write", e))
}

/// Writes timeseries.csv and summary.json into `dir`.
pub fn write_outputs(dir: &Path, a: &Analysis, ctx: &SummaryContext) -> Result<Summary, Failure> {
    write_outputs_with_bands(dir, a, ctx, None)
}

/// The content of summary.json: the analysis in `ctx`, with the bands of `--uncertainty`
/// where there are some.
pub fn summary_with_bands(
    a: &Analysis,
    ctx: &SummaryContext,
    bands: Option<&Uncertainty>,
) -> Summary {
    let mut s = summary(a, ctx);
    s.uncertainty = bands.map(uncertainty_summary);
    s
}

/// `write_outputs`, with the bands of `--uncertainty` where there are some.
pub fn write_outputs_with_bands(
    dir: &Path,
    a: &Analysis,
    ctx: &SummaryContext,
    bands: Option<&Uncertainty>,
) -> Result<Summary, Failure> {
    std::fs::create_dir_all(dir).map_err(|e| io_failure(dir, "create the output folder", e))?;
    write_file(&dir.join("timeseries.csv"), |w| {
        write_timeseries_with_bands(w, a, bands)
    })?;
    let s = summary_with_bands(a, ctx, bands);
    write_summary(&dir.join("summary.json"), &s)?;
    Ok(s)
}

/// Writes a summary.json (pretty, with a final newline): an analysis's `Summary`, or
/// `strength`'s `StrengthSummary`.
pub fn write_summary(path: &Path, s: &impl serde::Serialize) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(s).map_err(|e| {
        Failure(format!(
            "{}: cannot encode the summary: {e}",
            path.display()
        ))
    })?;
    std::fs::write(path, text + "\n").map_err(|e| io_failure(path, "write", e))
}

/// Writes the OpenSim files that were asked for.
fn write_opensim(dir: &Path, a: &Analysis, sto: bool, trc: bool) -> Result<(), Failure> {
    if sto {
        write_file(&dir.join("angles.sto"), |w| {
            w.write_all(handstand_io::opensim::angles_sto(a).as_bytes())
        })?;
        write_file(&dir.join("loads.sto"), |w| {
            w.write_all(handstand_io::opensim::loads_sto(a).as_bytes())
        })?;
    }
    if trc {
        write_file(&dir.join("markers.trc"), |w| {
            w.write_all(handstand_io::opensim::markers_trc(a).as_bytes())
        })?;
    }
    Ok(())
}

/// Whether a trial file says it is synthetic (the project's generated examples do, in a
/// leading comment).
pub fn declares_synthetic(path: &Path) -> bool {
    // Only the leading comment lines matter: read the first 4 KiB, not a whole trial.
    use std::io::Read;
    let mut head = Vec::with_capacity(4096);
    let read = File::open(path).and_then(|f| f.take(4096).read_to_end(&mut head));
    read.is_ok()
        && String::from_utf8_lossy(&head)
            .lines()
            .take_while(|l| l.starts_with('#'))
            .any(|l| l.to_ascii_uppercase().contains("SYNTHETIC"))
}

/// The trials named on the command line: files as given; an OpenPose folder (per-frame JSON
/// files, `handstand_io::read::is_openpose_folder`) is one recording; any other folder of
/// trial files (.csv, .trc, .c3d, MediaPipe .json) or videos (.mp4, .mov, ...) expands to
/// them, in name order; a folder of neither is one recording (numbered image frames).
pub fn expand(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Failure> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() && !handstand_io::read::is_openpose_folder(p) {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| io_failure(p, "read the folder", e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    f.extension().is_some_and(|x| {
                        handstand_io::read::TRIAL_FILE_EXTENSIONS
                            .iter()
                            .chain(&handstand_video::frames::VIDEO_EXTENSIONS)
                            .any(|k| x.eq_ignore_ascii_case(k))
                    })
                })
                .collect();
            files.sort();
            if files.is_empty() {
                out.push(p.clone());
            } else {
                out.extend(files);
            }
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// The subject of a trial: a same-named TOML beside it when analysing several, else --subject.
fn subject_for(trial: &Path, args: &AnalyzeArgs, batch: bool) -> Result<LoadedSubject, Failure> {
    let beside = trial.with_extension("toml");
    match (&args.subject, batch && beside.is_file()) {
        (_, true) => Ok(read_subject(&beside)?),
        (Some(s), false) => Ok(read_subject(s)?),
        (None, false) => Err(Failure(format!(
            "{}: give --subject (or, with several trials, a {} beside it)",
            trial.display(),
            beside.display()
        ))),
    }
}

/// Reads and analyses one trial and writes its outputs into `dir`.
fn analyze_one(
    trial: &Path,
    args: &AnalyzeArgs,
    dir: &Path,
    batch: bool,
) -> Result<(Analysis, Summary), Failure> {
    let subject = subject_for(trial, args, batch)?;
    let (loaded, _) = load_trial_and_video(
        trial,
        &args.input.formats,
        args.input.max_gap,
        &subject.subject,
        Spelling::Flags,
        Some(dir),
        args.quiet || batch,
    )?;
    let a = analyze(
        &loaded.trial,
        &subject.subject,
        &args.input.analysis_options(),
    )
    .map_err(|e| placed(trial, &loaded, &subject, e))?
    .on_apparatus(handstand_io::apparatus::of_trial(trial, &subject)?);
    let bands = args.uncertainty.options().map(|u| {
        assess(
            &loaded.trial,
            &subject.subject,
            &args.input.analysis_options(),
            &a,
            &u,
        )
    });
    let s = write_outputs_with_bands(
        dir,
        &a,
        &context(trial, &loaded, &subject, declares_synthetic(trial)),
        bands.as_ref(),
    )?;
    write_opensim(dir, &a, args.sto, args.trc)?;
    Ok((a, s))
}

/// A folder name for each trial: its file stem, made unique.
pub fn folder_names(trials: &[PathBuf]) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for t in trials {
        let stem: String = t
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "trial".into())
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let mut name = stem.clone();
        let mut k = 2;
        while names.contains(&name) {
            name = format!("{stem}_{k}");
            k += 1;
        }
        names.push(name);
    }
    names
}

pub fn run(args: &AnalyzeArgs) -> Result<(), Failure> {
    let trials = expand(&args.trials)?;
    let staged = stage(&args.out)?;
    if trials.len() == 1 {
        let (a, s) = analyze_one(&trials[0], args, staged.dir(), false)?;
        staged.commit()?;
        if !args.quiet {
            print_summary(&a, &s, &args.out);
        }
        return Ok(());
    }
    use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
    use rayon::prelude::*;
    let names = folder_names(&trials);
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(trials.len() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} trials {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let analyse = |(t, n): (&PathBuf, &String)| {
        analyze_one(t, args, &staged.dir().join(n), true).map(|(_, s)| s)
    };
    let jobs = trials.par_iter().zip(names.par_iter());
    let results: Vec<Result<Summary, Failure>> = if args.fail_fast {
        // Rayon stops handing out trials at the first error; the staging folder is dropped.
        let all = jobs
            .progress_with(bar.clone())
            .map(analyse)
            .collect::<Result<Vec<Summary>, Failure>>();
        bar.finish_and_clear();
        all.map_err(|f| {
            Failure(format!(
                "{f}\n(--fail-fast: stopped at this trial; {} was left as it was)",
                args.out.display()
            ))
        })?
        .into_iter()
        .map(Ok)
        .collect()
    } else {
        let all = jobs.progress_with(bar.clone()).map(analyse).collect();
        bar.finish_and_clear();
        all
    };
    for (name, r) in names.iter().zip(&results) {
        if r.is_err() {
            // What a failed trial wrote before it failed is not an output.
            let dir = staged.dir().join(name);
            if dir.exists() {
                std::fs::remove_dir_all(&dir).map_err(|e| io_failure(&dir, "remove", e))?;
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
    let staged_table = staged.dir().join("trials.csv");
    std::fs::write(&staged_table, table).map_err(|e| io_failure(&staged_table, "write", e))?;
    staged.commit()?;
    let failed: Vec<&Failure> = results.iter().filter_map(|r| r.as_ref().err()).collect();
    for f in &failed {
        eprintln!("error: {f}");
    }
    if !failed.is_empty() {
        return Err(Failure(format!(
            "{} of {} trials failed (see above, and their rows of {}); the other {} were analysed and written",
            failed.len(),
            trials.len(),
            args.out.join("trials.csv").display(),
            trials.len() - failed.len(),
        )));
    }
    if !args.quiet {
        println!(
            "analysed {} trials; wrote {} and one folder per trial",
            trials.len(),
            args.out.join("trials.csv").display()
        );
    }
    Ok(())
}
