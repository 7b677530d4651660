//! The command line's options for reading trials, mapped onto `handstand_io::read_trial`
//! (which does all the reading and preprocessing, the same for every format).

use crate::error::{Error, Usage};
use crate::progress::{Progress, Silent};
use crate::video::{is_video_input, video_keypoints, VideoArgs, VideoSource, OVERLAY_DIR};
use clap::builder::PossibleValue;
use clap::{Args, ValueEnum};
use handstand::segments::Subject;
use handstand::variation::Variation;
use handstand_io::formats::keypoints::Person;
use handstand_io::formats::markers::{Calibration, HipMethod, Plane, Side, ELBOW, JOINTS};
use handstand_io::read::{read_trial, Format as FileFormat, LoadedTrial, ReadOptions};
use handstand_io::read::{read_video_keypoints, DEFAULT_MIN_CONFIDENCE};
use handstand_io::Unit;
use std::path::Path;
use std::sync::LazyLock;

/// `--format`: decided from the extension and the content (`auto`), or one of the reader's
/// formats, whose names and descriptions are the reader's own (`handstand_io::read::Format`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FormatArg(pub Option<FileFormat>);

/// `auto`, then every format the reader knows.
static FORMAT_ARGS: LazyLock<Vec<FormatArg>> = LazyLock::new(|| {
    std::iter::once(None)
        .chain(FileFormat::ALL.map(Some))
        .map(FormatArg)
        .collect()
});

impl ValueEnum for FormatArg {
    fn value_variants<'a>() -> &'a [Self] {
        &FORMAT_ARGS
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(match self.0 {
            None => PossibleValue::new("auto").help("Decide from the extension and the content."),
            Some(f) => PossibleValue::new(f.key()).help(f.describe()),
        })
    }
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitArg {
    M,
    Cm,
    Mm,
    /// Pixels (needs a calibration).
    Px,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum SideArg {
    Right,
    Left,
    Mean,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum PlaneArg {
    Auto,
    Xy,
    Xz,
    Yz,
}

/// `--variation`: the press variations of `handstand::variation`, by their own names and
/// descriptions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct VariationArg(pub Variation);

impl ValueEnum for VariationArg {
    fn value_variants<'a>() -> &'a [Self] {
        const ALL: [VariationArg; 2] = [
            VariationArg(Variation::Pike),
            VariationArg(Variation::BentArm),
        ];
        &ALL
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(PossibleValue::new(self.0.key()).help(self.0.describe()))
    }
}

/// Options for reading trials in the formats people have.
#[derive(Args, Debug, Clone)]
pub struct InputArgs {
    /// The press variation, and so the chain the trial is analysed on (docs/VARIATIONS.md).
    /// bent-arm reads the elbow too: handstand CSV columns elbow_x and elbow_y, the elbow
    /// keypoints of OpenPose, MediaPipe and video, an elbow marker (ELB, lateral epicondyle)
    /// in TRC, C3D and Kinovea, or --markers elbow=NAME; e.g. --variation bent-arm.
    #[arg(long, value_enum, default_value_t = VariationArg(Variation::Pike))]
    pub variation: VariationArg,

    /// Input format.
    #[arg(long, value_enum, default_value_t = FormatArg(None))]
    pub format: FormatArg,

    /// Unit of the coordinates: handstand CSV defaults to m; for TRC and C3D it overrides the
    /// file's; px declares pixels, which need --scale, --calibrate or --calibrate-from-subject.
    /// Coordinates whose segment lengths are not a human body's are refused, naming the unit
    /// that would fit.
    #[arg(long, value_enum)]
    pub units: Option<UnitArg>,

    /// Frame rate (frames/s) for trials without times (handstand CSV without a time column,
    /// OpenPose folders, MediaPipe files without timestamps). Refused for files with times.
    #[arg(long)]
    pub fps: Option<f64>,

    /// Marker names for the joints, e.g. wrist=LWrist,shoulder=LShoulder,hip=LHip,ankle=LAnkle
    /// (markers, keypoints, trajectories), and elbow=NAME for --variation bent-arm; unnamed
    /// joints use the format's usual names.
    #[arg(long, value_parser = parse_markers)]
    pub markers: Option<MarkerNames>,

    /// Body side whose markers to use, or the mean of both [default: right]. Not for
    /// handstand CSV, whose columns name the joints.
    #[arg(long, value_enum)]
    pub side: Option<SideArg>,

    /// Sagittal plane of 3D data (TRC, C3D): two axes, horizontal then vertical; auto picks the
    /// plane that holds the motion and says which [default: auto].
    #[arg(long, value_enum)]
    pub plane: Option<PlaneArg>,

    /// Metres per file unit (e.g. per pixel).
    #[arg(long)]
    pub scale: Option<f64>,

    /// Two points a known distance apart, in file units after projection: X1,Y1,X2,Y2,METRES.
    #[arg(long, value_parser = parse_calibration, allow_hyphen_values = true)]
    pub calibrate: Option<[f64; 5]>,

    /// Scale so that the median arm + trunk + leg lengths equal the subject file's lengths.
    #[arg(long)]
    pub calibrate_from_subject: bool,

    /// C3D: use points flagged invalid (negative residual) instead of treating them as
    /// missing. SIMI files flag every point so.
    #[arg(long)]
    pub trust_invalid: bool,

    /// Keypoints: lowest OpenPose confidence or MediaPipe visibility that counts as seen
    /// [default: 0.3].
    #[arg(long)]
    pub min_confidence: Option<f64>,

    /// OpenPose: the person to follow: auto (the largest person in the first frame with
    /// anyone) or an index (0, 1, ...) into that frame's people list; then tracked by position
    /// and segment lengths. Frames where no detected person matches are gaps, never another
    /// person [default: auto].
    #[arg(long, value_parser = parse_person)]
    pub person: Option<Person>,

    /// MediaPipe: the image size WIDTHxHEIGHT in pixels, to undo the normalization.
    #[arg(long, value_parser = parse_image_size)]
    pub image_size: Option<(f64, f64)>,

    /// Remove outliers before filling gaps (any format): a Hampel filter with HALF_WINDOW
    /// frames either side and N_SIGMAS robust standard deviations, e.g. 5,3.
    #[arg(long, value_parser = parse_hampel)]
    pub hampel: Option<(usize, f64)>,

    /// 3D marker sets (TRC, C3D) with pelvis markers: the hip joint centre regression,
    /// harrington (Harrington et al. 2007, from pelvis width and depth) or davis (Davis et al.
    /// 1991, Plug-in Gait's, from the leg length ASIS to ankle) [default: harrington].
    #[arg(long, value_enum)]
    pub hip_centre: Option<HipCentreArg>,

    /// 3D marker sets with acromion markers: the subject's shoulder offset in mm, the
    /// glenohumeral centre that far below the acromion marker along the trunk [default: 0.17 x
    /// the distance between the two acromion markers, Rab et al. 2002], e.g. --shoulder-offset 45.
    #[arg(long, value_name = "MM", value_parser = parse_shoulder_offset)]
    pub shoulder_offset: Option<f64>,

    /// 3D marker sets: a static trial of the same subject and markers (standing, every marker
    /// seen), TRC or C3D, read with the same options. Its shoulder offset (Rab et al. 2002)
    /// and leg lengths serve every frame of the trial, so an acromion marker hidden during the
    /// press no longer matters, e.g. --static static.c3d (in Python static_trial=).
    #[arg(long = "static-trial", visible_alias = "static", value_name = "FILE")]
    pub static_trial: Option<std::path::PathBuf>,

    #[command(flatten)]
    pub video: VideoArgs,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum HipCentreArg {
    Harrington,
    Davis,
}

fn parse_shoulder_offset(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(mm) if mm.is_finite() && (0.0..=200.0).contains(&mm) => Ok(mm),
        _ => Err(format!(
            "'{s}' is not a shoulder offset: give millimetres from 0 to 200, e.g. 45"
        )),
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct MarkerNames(pub [Option<String>; 5]);

fn parse_markers(s: &str) -> Result<MarkerNames, String> {
    let mut names: [Option<String>; 5] = Default::default();
    for part in s.split(',') {
        let (k, v) = part
            .split_once('=')
            .ok_or(format!("'{part}': give JOINT=NAME"))?;
        let j = JOINTS
            .iter()
            .position(|j| j.eq_ignore_ascii_case(k.trim()))
            .ok_or(format!(
                "'{k}' is not a joint: wrist, shoulder, hip, ankle or elbow"
            ))?;
        names[j] = Some(v.trim().to_string());
    }
    Ok(MarkerNames(names))
}

fn numbers(s: &str, n: usize, what: &str) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("'{x}' is not a number"))
        })
        .collect::<Result<_, _>>()?;
    if v.len() != n || v.iter().any(|x| !x.is_finite()) {
        return Err(format!("give {what}"));
    }
    Ok(v)
}

fn parse_calibration(s: &str) -> Result<[f64; 5], String> {
    let v = numbers(s, 5, "X1,Y1,X2,Y2,METRES")?;
    Ok([v[0], v[1], v[2], v[3], v[4]])
}

fn parse_hampel(s: &str) -> Result<(usize, f64), String> {
    let v = numbers(s, 2, "HALF_WINDOW,N_SIGMAS, e.g. 5,3")?;
    if v[0] < 1.0 || v[0].fract() != 0.0 || v[1] <= 0.0 {
        return Err(
            "the half window must be a whole number of frames >= 1 and the threshold positive"
                .into(),
        );
    }
    Ok((v[0] as usize, v[1]))
}

fn parse_person(s: &str) -> Result<Person, String> {
    if s.eq_ignore_ascii_case("auto") {
        return Ok(Person::Track);
    }
    s.parse()
        .map(Person::Index)
        .map_err(|_| format!("'{s}': give auto or a person index (0, 1, ...)"))
}

fn parse_image_size(s: &str) -> Result<(f64, f64), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or("give WIDTHxHEIGHT, e.g. 1920x1080")?;
    match (w.trim().parse::<f64>(), h.trim().parse::<f64>()) {
        (Ok(w), Ok(h)) if w > 0.0 && h > 0.0 => Ok((w, h)),
        _ => Err("give WIDTHxHEIGHT with positive numbers, e.g. 1920x1080".into()),
    }
}

impl InputArgs {
    fn calibration(&self, file: &Path, subject: &Subject) -> Result<Calibration, Error> {
        let chosen = [
            self.scale.is_some(),
            self.calibrate.is_some(),
            self.calibrate_from_subject,
        ]
        .iter()
        .filter(|b| **b)
        .count();
        if chosen > 1 {
            return Err(Usage::says("give only one of ")
                .option("scale")
                .text(", ")
                .option("calibrate")
                .text(" and ")
                .option("calibrate-from-subject")
                .into());
        }
        Ok(if let Some(s) = self.scale {
            Calibration::Scale(s)
        } else if let Some(c) = self.calibrate {
            Calibration::TwoPoints {
                a: (c[0], c[1]),
                b: (c[2], c[3]),
                distance_m: c[4],
            }
        } else if self.calibrate_from_subject {
            let mut total = 0.0;
            for (o, key) in subject.overrides.iter().zip(["arms", "trunk", "legs"]) {
                total += o.length_m.ok_or_else(|| {
                    Usage::says(format!("{}: ", file.display()))
                        .option("calibrate-from-subject")
                        .text(format!(" needs the subject's {key}.length_m"))
                })?;
            }
            Calibration::TotalLength(total)
        } else {
            Calibration::FileUnits
        })
    }

    /// Refuses a variation other than the pike press for `command`, which states the
    /// three-link model (docs/VARIATIONS.md says what is offered for which).
    pub fn pike_only(&self, command: &str) -> Result<(), Error> {
        match self.variation.0 {
            Variation::Pike => Ok(()),
            v => Err(
                Usage::says(format!("{command} is offered for the pike press only: "))
                    .option("variation")
                    .text(format!(
                        " {v} is not (docs/VARIATIONS.md says what is offered for it)"
                    ))
                    .into(),
            ),
        }
    }

    /// The reader's options for `file`.
    fn read_options(
        &self,
        file: &Path,
        subject: &Subject,
        max_gap: usize,
    ) -> Result<ReadOptions, Error> {
        if self.markers.as_ref().is_some_and(|m| m.0[ELBOW].is_some())
            && self.variation.0.joint_index("elbow").is_none()
        {
            return Err(Usage::says(format!(
                "{}: an elbow marker is read for a chain with an elbow: give ",
                file.display()
            ))
            .option("variation")
            .text(" bent-arm, or drop elbow= from ")
            .option("markers")
            .into());
        }
        Ok(ReadOptions {
            format: self.format.0,
            units: self.units.map(|u| match u {
                UnitArg::M => Unit::Metres,
                UnitArg::Cm => Unit::Centimetres,
                UnitArg::Mm => Unit::Millimetres,
                UnitArg::Px => Unit::Pixels,
            }),
            fps: self.fps,
            markers: self.markers.clone().map(|m| m.0).unwrap_or_default(),
            elbow: self.variation.0.joint_index("elbow").is_some(),
            side: self.side.map(|s| match s {
                SideArg::Right => Side::Right,
                SideArg::Left => Side::Left,
                SideArg::Mean => Side::Mean,
            }),
            plane: self.plane.map(|p| match p {
                PlaneArg::Auto => Plane::Auto,
                PlaneArg::Xy => Plane::Xy,
                PlaneArg::Xz => Plane::Xz,
                PlaneArg::Yz => Plane::Yz,
            }),
            calibration: self.calibration(file, subject)?,
            trust_invalid: self.trust_invalid,
            min_confidence: self.min_confidence,
            person: self.person,
            image_size: self.image_size,
            hampel: self.hampel,
            max_gap_frames: max_gap,
            hip_centre: self.hip_centre.map(|h| match h {
                HipCentreArg::Harrington => HipMethod::Harrington,
                HipCentreArg::Davis => HipMethod::Davis,
            }),
            shoulder_offset_m: self.shoulder_offset.map(|mm| mm / 1000.0),
            static_trial: self.static_trial.clone(),
        })
    }
}

/// Reads a trial in any supported format, a video or image frames too (their keypoints
/// and overlay pictures kept nowhere: `load_trial_and_video` writes them).
pub fn load_trial(
    path: &Path,
    args: &InputArgs,
    max_gap: usize,
    subject: &Subject,
) -> Result<LoadedTrial, Error> {
    load_trial_and_video(path, args, max_gap, subject, None, &Silent).map(|(l, _)| l)
}

/// `load_trial`; a video or a folder of image frames becomes keypoints first
/// (docs/VIDEO.md), written with the overlay pictures into `keypoints_dir` if given, its
/// frames reported to `progress`. A video without a calibration is calibrated from the
/// subject's link lengths. Returns with the trial where it came from when it was a video or
/// image frames (to picture its frames later).
pub fn load_trial_and_video(
    path: &Path,
    args: &InputArgs,
    max_gap: usize,
    subject: &Subject,
    keypoints_dir: Option<&Path>,
    progress: &dyn Progress,
) -> Result<(LoadedTrial, Option<VideoSource>), Error> {
    let video = args.format.0.is_none() && is_video_input(path);
    if !video {
        if args.video.model.is_some() || args.video.overlay_every.is_some() {
            return Err(Usage::says(format!(
                "{}: a landmark model and overlay pictures are for video input (drop ",
                path.display()
            ))
            .option("model")
            .text(" and ")
            .option("overlay-every")
            .text(")")
            .into());
        }
        return Ok((
            read_trial(path, &args.read_options(path, subject, max_gap)?)?,
            None,
        ));
    }
    let mut options = args.read_options(path, subject, max_gap)?;
    if matches!(options.calibration, Calibration::FileUnits) && args.units.is_none() {
        let lengths: Option<Vec<f64>> = subject.overrides.iter().map(|o| o.length_m).collect();
        options.calibration = Calibration::TotalLength(lengths.map(|l| l.iter().sum()).ok_or_else(|| {
            Usage::says(format!("{}: the keypoints of a video are in pixels: give ", path.display()))
                .option("scale")
                .text(" (metres per pixel), ")
                .option("calibrate")
                .text(" X1,Y1,X2,Y2,METRES, or the subject's arms, trunk and legs length_m (a video is then calibrated from the subject)")
        })?);
    }
    let kp = video_keypoints(
        path,
        args.fps,
        &args.video,
        args.min_confidence.unwrap_or(DEFAULT_MIN_CONFIDENCE),
        keypoints_dir.map(|d| d.join(OVERLAY_DIR)).as_deref(),
        progress,
    )?;
    if let Some(dir) = keypoints_dir {
        kp.write(dir)?;
    }
    // The frame rate was the folder's; the keypoints carry their times.
    options.fps = None;
    let times: Vec<f64> = kp.extraction.frames.iter().map(|f| f.time_s).collect();
    let mut loaded = read_video_keypoints(path, kp.marker_set(), &options).map_err(|mut e| {
        if let Some(t) = e.frame.and_then(|k| times.get(k)) {
            e.message = format!(
                "{} (frame {} is at {t:.3} s)",
                e.message,
                e.frame.unwrap_or(0)
            );
        }
        Error::Input(e)
    })?;
    loaded.notes.splice(0..0, kp.describe());
    Ok((loaded, Some(kp.source(args.fps))))
}
