//! Reading a trial in any supported format, chosen by extension, content or `--format`.

use crate::failure::Failure;
use clap::{Args, ValueEnum};
use handstand::segments::Subject;
use handstand_io::formats::keypoints::{
    parse_mediapipe_csv, parse_mediapipe_json, read_openpose_dir, KeypointError, Person,
};
use handstand_io::formats::load::{marker_trial, MarkerReadOptions};
use handstand_io::formats::markers::{Calibration, MarkerOptions, MarkerSet, Plane, Side};
use handstand_io::formats::{c3d, kinovea, trc};
use handstand_io::trial_csv::{parse_trial, LoadedTrial, ReadOptions, Units};
use handstand_io::InputError;
use std::path::Path;

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Decide from the extension and the content.
    Auto,
    /// handstand's own CSV (time, wrist_x, wrist_y, ...).
    Csv,
    /// OpenSim TRC, as OpenSim, Sports2D and Pose2Sim write it.
    Trc,
    /// C3D motion capture.
    C3d,
    /// A folder of OpenPose JSON files, one per frame.
    Openpose,
    /// MediaPipe Pose landmarks, CSV or JSON.
    Mediapipe,
    /// Kinovea trajectory export (CSV).
    Kinovea,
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

/// Options for reading trials in the formats people have.
#[derive(Args, Debug, Clone)]
pub struct InputArgs {
    /// Input format.
    #[arg(long, value_enum, default_value_t = Format::Auto)]
    pub format: Format,

    /// Unit of the coordinates: handstand CSV defaults to m; for TRC and C3D it overrides the
    /// file's; px declares pixels, which need --scale, --calibrate or --calibrate-from-subject.
    #[arg(long, value_enum)]
    pub units: Option<UnitArg>,

    /// Frame rate (frames/s) for trials without times (handstand CSV without a time column,
    /// OpenPose folders, MediaPipe files without timestamps).
    #[arg(long)]
    pub fps: Option<f64>,

    /// Marker names for the joints, e.g. wrist=LWrist,shoulder=LShoulder,hip=LHip,ankle=LAnkle
    /// (markers, keypoints, trajectories); unnamed joints use the format's usual names.
    #[arg(long, value_parser = parse_markers)]
    pub markers: Option<MarkerNames>,

    /// Body side whose markers to use, or the mean of both.
    #[arg(long, value_enum, default_value_t = SideArg::Right)]
    pub side: SideArg,

    /// Sagittal plane of 3D data (TRC, C3D): two axes, horizontal then vertical; auto picks the
    /// plane that holds the motion and says which.
    #[arg(long, value_enum, default_value_t = PlaneArg::Auto)]
    pub plane: PlaneArg,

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

    /// Keypoints: lowest OpenPose confidence or MediaPipe visibility that counts as seen.
    #[arg(long, default_value_t = 0.3)]
    pub min_confidence: f64,

    /// OpenPose: the person to follow, by index in each frame, or auto (the largest person,
    /// tracked by position).
    #[arg(long, default_value = "auto", value_parser = parse_person)]
    pub person: Person,

    /// MediaPipe: the image size WIDTHxHEIGHT in pixels, to undo the normalization.
    #[arg(long, value_parser = parse_image_size)]
    pub image_size: Option<(f64, f64)>,

    /// Remove outliers before filling gaps: a Hampel filter with HALF_WINDOW frames either
    /// side and N_SIGMAS robust standard deviations, e.g. 5,3.
    #[arg(long, value_parser = parse_hampel)]
    pub hampel: Option<(usize, f64)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct MarkerNames(pub [Option<String>; 4]);

fn parse_markers(s: &str) -> Result<MarkerNames, String> {
    let mut names: [Option<String>; 4] = Default::default();
    for part in s.split(',') {
        let (k, v) = part
            .split_once('=')
            .ok_or(format!("'{part}': give JOINT=NAME"))?;
        let j = ["wrist", "shoulder", "hip", "ankle"]
            .iter()
            .position(|j| j.eq_ignore_ascii_case(k.trim()))
            .ok_or(format!(
                "'{k}' is not a joint: wrist, shoulder, hip or ankle"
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
    fn metres_per_unit(&self) -> Option<Option<f64>> {
        self.units.map(|u| match u {
            UnitArg::M => Some(1.0),
            UnitArg::Cm => Some(0.01),
            UnitArg::Mm => Some(0.001),
            UnitArg::Px => None,
        })
    }

    fn calibration(&self, file: &Path, subject: &Subject) -> Result<Calibration, Failure> {
        let chosen = [
            self.scale.is_some(),
            self.calibrate.is_some(),
            self.calibrate_from_subject,
        ]
        .iter()
        .filter(|b| **b)
        .count();
        if chosen > 1 {
            return Err(Failure(
                "give only one of --scale, --calibrate and --calibrate-from-subject".into(),
            ));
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
                    Failure(format!(
                        "{}: --calibrate-from-subject needs the subject's {key}.length_m",
                        file.display()
                    ))
                })?;
            }
            Calibration::TotalLength(total)
        } else {
            Calibration::FileUnits
        })
    }

    fn marker_options(
        &self,
        file: &Path,
        subject: &Subject,
        max_gap: usize,
    ) -> Result<MarkerReadOptions, Failure> {
        Ok(MarkerReadOptions {
            markers: MarkerOptions {
                names: self.markers.clone().map(|m| m.0).unwrap_or_default(),
                side: match self.side {
                    SideArg::Right => Side::Right,
                    SideArg::Left => Side::Left,
                    SideArg::Mean => Side::Mean,
                },
                plane: match self.plane {
                    PlaneArg::Auto => Plane::Auto,
                    PlaneArg::Xy => Plane::Xy,
                    PlaneArg::Xz => Plane::Xz,
                    PlaneArg::Yz => Plane::Yz,
                },
                calibration: self.calibration(file, subject)?,
            },
            max_gap_frames: max_gap,
            hampel: self.hampel,
        })
    }
}

/// The format of `path`: folders are OpenPose; otherwise by extension, and for CSV by its
/// header.
pub fn detect(path: &Path, text_head: &str) -> Format {
    if path.is_dir() {
        return Format::Openpose;
    }
    match path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .as_deref()
    {
        Some("c3d") => Format::C3d,
        Some("trc") => Format::Trc,
        Some("json") => Format::Mediapipe,
        _ => {
            let header = text_head
                .lines()
                .find(|l| !l.trim().is_empty() && !l.starts_with('#'))
                .unwrap_or("")
                .to_ascii_lowercase();
            if header.contains("/0/x") || header.contains("/0/y") {
                Format::Kinovea
            } else if header.contains("landmark")
                || header.contains("right_wrist_x")
                || header.contains("left_wrist_x")
                || header.contains("_visibility")
            {
                Format::Mediapipe
            } else {
                Format::Csv
            }
        }
    }
}

fn keypoint_error(e: KeypointError) -> Failure {
    let mut err = InputError::new(&e.file, e.message);
    if let Some(l) = e.line {
        err = err.at_line(l);
    }
    err.into()
}

fn read_text(path: &Path) -> Result<String, Failure> {
    let bytes = std::fs::read(path)
        .map_err(|e| Failure(format!("{}: cannot read the file: {e}", path.display())))?;
    String::from_utf8(bytes).map_err(|e| {
        Failure(format!(
            "{}: not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Reads a trial in any supported format.
pub fn load_trial(
    path: &Path,
    args: &InputArgs,
    max_gap: usize,
    subject: &Subject,
) -> Result<LoadedTrial, Failure> {
    let text = if path.is_dir()
        || path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("c3d"))
    {
        String::new()
    } else {
        read_text(path)?
    };
    let format = if args.format == Format::Auto {
        detect(path, &text)
    } else {
        args.format
    };
    let need_fps = || {
        args.fps.ok_or_else(|| {
            Failure(format!(
                "{}: this format has no times: give --fps",
                path.display()
            ))
        })
    };
    let set: MarkerSet = match format {
        Format::Auto | Format::Csv => {
            let units = match args.units {
                None | Some(UnitArg::M) => Units::Metres,
                Some(UnitArg::Cm) => Units::Centimetres,
                Some(UnitArg::Mm) => Units::Millimetres,
                Some(UnitArg::Px) => return Err(Failure(format!("{}: handstand CSV is in m, cm or mm; pixel data come as TRC, OpenPose, MediaPipe or Kinovea files", path.display()))),
            };
            return Ok(parse_trial(
                path,
                &text,
                &ReadOptions {
                    units,
                    fps: args.fps,
                    max_gap_frames: max_gap,
                },
            )?);
        }
        Format::Trc => trc::parse(path, &text, args.metres_per_unit())
            .map_err(|e| InputError::new(path, e.message).at_line(e.line))?,
        Format::C3d => {
            let bytes = std::fs::read(path)
                .map_err(|e| Failure(format!("{}: cannot read the file: {e}", path.display())))?;
            let file =
                c3d::parse(&bytes).map_err(|e| Failure(format!("{}: {e}", path.display())))?;
            let units = match args.metres_per_unit() {
                Some(None) => {
                    return Err(Failure(format!(
                        "{}: C3D coordinates are never pixels: give --units m, cm or mm",
                        path.display()
                    )))
                }
                Some(Some(u)) => Some(u),
                None => None,
            };
            c3d::to_markers(&file, args.trust_invalid, units)
                .map_err(|m| Failure(format!("{}: {m}", path.display())))?
        }
        Format::Openpose => read_openpose_dir(path, need_fps()?, args.min_confidence, args.person)
            .map_err(keypoint_error)?,
        Format::Mediapipe => {
            let image = args.image_size.ok_or_else(|| Failure(format!("{}: MediaPipe coordinates are normalized to the image: give --image-size WIDTHxHEIGHT", path.display())))?;
            if path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json"))
            {
                parse_mediapipe_json(path, &text, args.fps, image, args.min_confidence)
                    .map_err(keypoint_error)?
            } else {
                parse_mediapipe_csv(path, &text, args.fps, image, args.min_confidence)
                    .map_err(keypoint_error)?
            }
        }
        Format::Kinovea => kinovea::parse(&text, args.metres_per_unit().flatten())
            .map_err(|e| InputError::new(path, e.message).at_line(e.line))?,
    };
    Ok(marker_trial(
        path,
        &set,
        &args.marker_options(path, subject, max_gap)?,
    )?)
}
