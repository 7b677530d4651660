//! `handstand analyze`: a digitized press in; joint torques, balance and phases out.

use crate::failure::{io_failure, Failure};
use crate::text_summary::print_summary;
use clap::{Args, ValueEnum};
use handstand::analysis::{
    analyze, Analysis, AnalysisError, AnalysisOptions, CutoffChoice, Facing,
};
use handstand::gaps::DEFAULT_MAX_GAP_FRAMES;
use handstand::phases::PhaseOptions;
use handstand_io::output::{summary, write_timeseries, SummaryContext};
use handstand_io::subject_toml::{read_subject, LoadedSubject};
use handstand_io::trial_csv::{read_trial, LoadedTrial, ReadOptions, Units};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Clone)]
pub struct AnalyzeArgs {
    /// Trial CSV: a header row, then one row per frame, with columns time (s),
    /// wrist_x, wrist_y, shoulder_x, shoulder_y, hip_x, hip_y, ankle_x, ankle_y in any order.
    pub trial: PathBuf,

    /// Subject TOML: mass_kg (required), table (dempster, de_leva_male, de_leva_female) and
    /// optional [arms], [trunk], [legs] overrides (see the README).
    #[arg(long, short)]
    pub subject: PathBuf,

    /// Output folder for timeseries.csv and summary.json (created if missing).
    #[arg(long, short)]
    pub out: PathBuf,

    #[command(flatten)]
    pub input: AnalysisInputArgs,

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

    /// Frame rate (frames/s) for trials without a time column.
    #[arg(long)]
    pub fps: Option<f64>,

    /// Unit of the coordinates in the trial.
    #[arg(long, value_enum, default_value_t = UnitArg::M)]
    pub units: UnitArg,

    /// Which way the gymnast faces: auto detects it from the trunk's rotation; data filmed
    /// facing -x is mirrored (x -> -x) and the output says so.
    #[arg(long, value_enum, default_value_t = FacingArg::Auto)]
    pub facing: FacingArg,

    /// Time (s) of the initial position IP, instead of detecting it.
    #[arg(long)]
    pub ip_time: Option<f64>,

    /// Time (s) of greatest hip joint flexion GHJF, instead of the smallest hip angle between IP and FP.
    #[arg(long)]
    pub ghjf_time: Option<f64>,

    /// Time (s) of the final position FP, instead of detecting it.
    #[arg(long)]
    pub fp_time: Option<f64>,

    /// Share of the peak trunk/leg angular speed that counts as moving, for detecting IP and FP.
    #[arg(long, default_value_t = 0.05)]
    pub phase_threshold: f64,

    /// Longest run of missing samples (frames) filled by linear interpolation; longer gaps are an error.
    #[arg(long, default_value_t = DEFAULT_MAX_GAP_FRAMES)]
    pub max_gap: usize,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum UnitArg {
    M,
    Cm,
    Mm,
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

    pub fn read_options(&self) -> ReadOptions {
        let units = match self.units {
            UnitArg::M => Units::Metres,
            UnitArg::Cm => Units::Centimetres,
            UnitArg::Mm => Units::Millimetres,
        };
        ReadOptions {
            units,
            fps: self.fps,
            max_gap_frames: self.max_gap,
        }
    }
}

/// An analysis error, placed in the trial file where it has a frame.
pub fn placed(file: &Path, loaded: &LoadedTrial, e: AnalysisError) -> Failure {
    let line = |frame: usize| loaded.lines.get(frame).copied().unwrap_or(0);
    Failure(match &e {
        AnalysisError::NotFinite { frame, .. }
        | AnalysisError::TimeNotIncreasing { frame }
        | AnalysisError::ZeroLengthLink { frame, .. } => {
            format!("{}:{}: {e}", file.display(), line(*frame))
        }
        AnalysisError::Segment(_) => format!(
            "{}: {e} (from the subject and the trial's segment lengths)",
            file.display()
        ),
        _ => format!("{}: {e}", file.display()),
    })
}

/// Summary context for a trial read from a file: its gaps, and whether it is one of the
/// project's synthetic presses.
pub fn context(
    path: &Path,
    loaded: &LoadedTrial,
    subject: &LoadedSubject,
    synthetic: bool,
) -> SummaryContext {
    let filled_gaps = loaded
        .filled
        .iter()
        .map(|g| {
            format!(
                "{}: {} frame(s) from frame {} (line {}) filled by interpolation",
                g.coordinate, g.frames, g.first_frame, g.first_line
            )
        })
        .collect::<Vec<_>>();
    let input_warnings = if filled_gaps.is_empty() {
        vec![]
    } else {
        vec![format!(
            "{} gap(s) of missing samples were filled (see filled_gaps)",
            filled_gaps.len()
        )]
    };
    SummaryContext {
        input: path.display().to_string(),
        subject_name: subject.name.clone(),
        synthetic,
        filled_gaps,
        input_warnings,
    }
}

/// Writes timeseries.csv and summary.json into `dir`.
pub fn write_outputs(
    dir: &Path,
    a: &Analysis,
    ctx: &SummaryContext,
) -> Result<serde_json::Value, Failure> {
    std::fs::create_dir_all(dir).map_err(|e| io_failure(dir, "create the output folder", e))?;
    let ts = dir.join("timeseries.csv");
    let file = File::create(&ts).map_err(|e| io_failure(&ts, "create", e))?;
    let mut w = BufWriter::with_capacity(1 << 20, file);
    write_timeseries(&mut w, a)
        .and_then(|_| w.flush())
        .map_err(|e| io_failure(&ts, "write", e))?;
    let s = summary(a, ctx);
    let sj = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&s)
        .map_err(|e| Failure(format!("{}: cannot encode the summary: {e}", sj.display())))?;
    std::fs::write(&sj, text + "\n").map_err(|e| io_failure(&sj, "write", e))?;
    Ok(s)
}

/// Whether a trial file says it is synthetic (the project's generated examples do, in a
/// leading comment).
pub fn declares_synthetic(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .map(|t| {
            t.lines()
                .take_while(|l| l.starts_with('#'))
                .any(|l| l.to_ascii_uppercase().contains("SYNTHETIC"))
        })
        .unwrap_or(false)
}

pub fn run(args: &AnalyzeArgs) -> Result<(), Failure> {
    let subject = read_subject(&args.subject)?;
    let loaded = read_trial(&args.trial, &args.input.read_options())?;
    let a = analyze(
        &loaded.trial,
        &subject.subject,
        &args.input.analysis_options(),
    )
    .map_err(|e| placed(&args.trial, &loaded, e))?;
    let ctx = context(
        &args.trial,
        &loaded,
        &subject,
        declares_synthetic(&args.trial),
    );
    let s = write_outputs(&args.out, &a, &ctx)?;
    if !args.quiet {
        print_summary(&a, &s, &args.out);
    }
    Ok(())
}
