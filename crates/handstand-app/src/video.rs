//! Video in (docs/VIDEO.md): a video file or a folder of numbered images becomes keypoints
//! (BlazePose, `handstand-video`), which the one way in reads as a MediaPipe trial in
//! pixels. `handstand keypoints` stops at the keypoints.

use crate::error::{io_error, Error};
use crate::outputs::write_summary;
use crate::progress::{Progress, Steps};
use crate::staging::stage;
use clap::{Args, ValueEnum};
use handstand_io::formats::keypoints::{choose_side, pixel_keypoints_set, SideChoice};
use handstand_io::formats::markers::MarkerSet;
use handstand_io::read::DEFAULT_MIN_CONFIDENCE;
use handstand_pose::{LandmarkModel, PoseModels, Tracker, TrackerOptions};
use handstand_video::extract::{extract, Extraction, OverlayFrames, OverlayOptions, StageTimes};
use handstand_video::frames::Frames;
use handstand_video::keypoints::keypoints_csv;
use handstand_video::stills::{every_kth, stills, MAX_STILLS};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use handstand_video::frames::is_video_input;

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelArg {
    /// BlazePose's full landmark model (MediaPipe's model complexity 1).
    Full,
    /// The lite landmark model: faster, less precise.
    Lite,
}

/// Options for video and image-frame input.
#[derive(Args, Debug, Clone)]
pub struct VideoArgs {
    /// Video or image frames: the landmark model [default: full].
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,

    /// Video or image frames: an overlay picture every N-th frame (1: every frame) [default:
    /// one each 0.1 s].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub overlay_every: Option<u64>,
}

/// The outputs of a video's keypoints: the table, its summary and the overlay pictures.
pub const KEYPOINTS_CSV: &str = "keypoints.csv";
pub const KEYPOINTS_JSON: &str = "keypoints.json";
pub const OVERLAY_DIR: &str = "overlay";

/// What the keypoints of a video are, for the summary (keypoints.json).
#[derive(serde::Serialize)]
pub struct KeypointsSummary {
    pub input: String,
    pub model: &'static str,
    pub width_px: usize,
    pub height_px: usize,
    pub frames: usize,
    pub first_time_s: f64,
    pub last_time_s: f64,
    pub frames_with_person: usize,
    /// Frames where the detector ran and found the person (the first, and after each loss).
    pub frames_detected: usize,
    /// The side that feeds the sagittal chain: right, left or mean.
    pub side: Option<&'static str>,
    pub side_reason: Option<String>,
    pub overlay_pictures: usize,
    /// Seconds per stage; `load_s` builds the networks.
    pub load_s: f64,
    pub stages: StageTimes,
    pub total_s: f64,
}

/// A video's keypoints with what the summary says of them.
pub struct VideoKeypoints {
    pub extraction: Extraction,
    pub summary: KeypointsSummary,
    pub side: Option<SideChoice>,
    /// The visibility at which a landmark counts as seen.
    pub min_confidence: f64,
}

impl VideoKeypoints {
    /// The marker set the one way in reads: the landmarks in pixels, at the frames' times.
    pub fn marker_set(&self) -> MarkerSet {
        let x = &self.extraction;
        let mut set = pixel_keypoints_set(
            x.frames.iter().map(|f| f.time_s).collect(),
            x.landmark_frames(),
            self.min_confidence,
            format!(
                "video: {} frames of {}x{} px, BlazePose ({} landmark model); a person in {} frames",
                x.frames.len(),
                x.width,
                x.height,
                self.summary.model,
                self.summary.frames_with_person
            ),
        );
        set.preferred_side = self.side.map(|c| (c.side, c.describe()));
        set
    }

    /// Writes keypoints.csv and keypoints.json into `dir` (the overlay is already there).
    pub fn write(&self, dir: &Path) -> Result<(), Error> {
        let csv = dir.join(KEYPOINTS_CSV);
        let header = [
            format!(
                "handstand keypoints of {}: BlazePose {} landmark model, {}x{} px frames",
                self.summary.input, self.summary.model, self.summary.width_px, self.summary.height_px
            ),
            "pixels of the frame (origin top left, y down); confidence = the landmark's visibility; empty cells: no person".to_string(),
            "read back with: handstand analyze keypoints.csv --subject S.toml --out DIR --calibrate-from-subject (or --scale M_PER_PX)".to_string(),
        ];
        std::fs::write(&csv, keypoints_csv(&self.extraction.frames, &header))
            .map_err(|e| io_error(&csv, "write", e))?;
        write_summary(&dir.join(KEYPOINTS_JSON), &self.summary)
    }

    /// The summary's lines for a person.
    pub fn describe(&self) -> Vec<String> {
        let s = &self.summary;
        vec![
            format!(
                "{}: {} frames ({:.3} s to {:.3} s), {}x{} px, BlazePose {} landmark model",
                s.input, s.frames, s.first_time_s, s.last_time_s, s.width_px, s.height_px, s.model
            ),
            format!(
                "a person in {} of {} frames; the detector found them in {} frame(s) (the first and after each loss)",
                s.frames_with_person, s.frames, s.frames_detected
            ),
            s.side_reason.clone().unwrap_or_else(|| "side: none (no person)".into()),
            format!(
                "time: load {:.2} s, decode {:.2} s, pose {:.2} s ({:.1} frames/s), overlay {:.2} s ({} pictures), total {:.2} s",
                s.load_s,
                s.stages.decode_s,
                s.stages.pose_s,
                s.frames as f64 / s.stages.pose_s.max(1e-9),
                s.stages.overlay_s,
                s.overlay_pictures,
                s.total_s
            ),
        ]
    }
}

/// Where a trial read from video came from: enough to decode its frames again for pictures.
#[derive(Clone, Debug, PartialEq)]
pub struct VideoSource {
    pub path: PathBuf,
    /// The frame rate given for a folder of images.
    pub fps: Option<f64>,
    /// Every frame's time, s, and the frame size, px.
    pub times_s: Vec<f64>,
    pub width_px: usize,
    pub height_px: usize,
}

impl VideoKeypoints {
    /// Where these keypoints came from (`fps`: the folder's frame rate, if given).
    pub fn source(&self, fps: Option<f64>) -> VideoSource {
        let x = &self.extraction;
        VideoSource {
            path: x.file.clone(),
            fps,
            times_s: x.frames.iter().map(|f| f.time_s).collect(),
            width_px: x.width,
            height_px: x.height,
        }
    }
}

/// "1st", "2nd", "3rd", "4th", ..., "11th", ..., "21st".
fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// Pictures of a film's frames from IP to FP for the study report's explorer: every k-th
/// frame, k the smallest that keeps at most `MAX_STILLS`, each shrunk to at most
/// `STILL_MAX_SIDE_PX` a side as JPEG; `metres_per_px` is the reader's scale.
pub fn film_pictures(
    source: &VideoSource,
    film: &handstand::analysis::Analysis,
    metres_per_px: f64,
) -> Result<handstand_report::FilmPictures, Error> {
    let phases = film.press_phases().ok_or_else(|| {
        Error::refused(
            source.path.display(),
            "the film has no whole press to picture",
        )
    })?;
    let (from_s, to_s) = (film.frames[phases.ip].time_s, film.frames[phases.fp].time_s);
    let (k, wanted) = every_kth(&source.times_s, from_s, to_s, MAX_STILLS);
    let pictures = stills(&source.path, source.fps, &wanted)
        .map_err(video_error)?
        .into_iter()
        .map(|s| handstand_report::FilmPicture {
            time_s: s.time_s,
            jpeg: s.jpeg,
        })
        .collect();
    Ok(handstand_report::FilmPictures {
        width_px: source.width_px,
        height_px: source.height_px,
        metres_per_px,
        rule: if k == 1 {
            "every frame from IP to FP".into()
        } else {
            format!("every {} frame from IP to FP", ordinal(k))
        },
        pictures,
    })
}

/// A video's error: its message names the file.
fn video_error(e: handstand_video::VideoError) -> Error {
    Error::Refused {
        place: String::new(),
        reason: e.to_string(),
    }
}

/// Finds the keypoints of the video or image folder `path` (`fps` for a folder), with
/// overlay pictures in `overlay_dir` if given, its frames reported to `progress`; refuses a
/// recording that is too short, has nobody, or a person too small (`Extraction::check`).
/// Landmarks count as seen from `min_confidence` (visibility).
pub fn video_keypoints(
    path: &Path,
    fps: Option<f64>,
    video: &VideoArgs,
    min_confidence: f64,
    overlay_dir: Option<&Path>,
    progress: &dyn Progress,
) -> Result<VideoKeypoints, Error> {
    let started = Instant::now();
    let fail = video_error;
    let mut frames = Frames::open(path, fps).map_err(fail)?;
    frames.prime().map_err(fail)?;
    let (model, name) = match video.model.unwrap_or(ModelArg::Full) {
        ModelArg::Full => (LandmarkModel::Full, "full"),
        ModelArg::Lite => (LandmarkModel::Lite, "lite"),
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let models = PoseModels::load_with_threads(model, threads)
        .map_err(|e| Error::refused(path.display(), e))?;
    let load_s = started.elapsed().as_secs_f64();
    let mut tracker = Tracker::new(&models, TrackerOptions::default());
    let overlay = overlay_dir.map(|dir| OverlayOptions {
        dir: dir.to_path_buf(),
        frames: video
            .overlay_every
            .map_or(OverlayFrames::Spaced, |n| OverlayFrames::Every(n as usize)),
        min_confidence,
    });
    progress.begin(Steps::Frames, frames.len_hint().unwrap_or(0) as u64);
    let extraction = extract(
        path,
        &mut frames,
        &mut tracker,
        overlay.as_ref(),
        &mut |done| progress.reached(done as u64),
    );
    progress.end();
    let extraction = extraction.map_err(fail)?;
    extraction.check(min_confidence).map_err(fail)?;
    let side = choose_side(&extraction.landmark_frames(), min_confidence);
    let summary = KeypointsSummary {
        input: path.display().to_string(),
        model: name,
        width_px: extraction.width,
        height_px: extraction.height,
        frames: extraction.frames.len(),
        first_time_s: extraction.frames.first().map_or(0.0, |f| f.time_s),
        last_time_s: extraction.frames.last().map_or(0.0, |f| f.time_s),
        frames_with_person: extraction.frames_with_person(),
        frames_detected: extraction.detections(),
        side: side.map(|c| match c.side {
            handstand_io::formats::markers::Side::Right => "right",
            handstand_io::formats::markers::Side::Left => "left",
            handstand_io::formats::markers::Side::Mean => "mean",
        }),
        side_reason: side.map(|c| c.describe()),
        overlay_pictures: extraction.overlay_pictures,
        load_s,
        stages: extraction.times,
        total_s: started.elapsed().as_secs_f64(),
    };
    Ok(VideoKeypoints {
        extraction,
        summary,
        side,
        min_confidence,
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn ordinals_read_as_english() {
        let words: Vec<String> = [1, 2, 3, 4, 11, 12, 13, 21, 22, 102, 111]
            .map(super::ordinal)
            .to_vec();
        assert_eq!(
            words,
            [
                "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "102nd",
                "111th"
            ]
        );
    }
}

#[derive(Args, Debug, Clone)]
#[command(after_help = "Examples:
  handstand keypoints press.mp4 --out kp
  handstand keypoints frames/ --fps 120 --out kp --model lite
  handstand analyze kp/keypoints.csv --subject me.toml --out out --calibrate-from-subject

Writes DIR/keypoints.csv (frame, time_s, then NAME_x_px, NAME_y_px, NAME_confidence for
each of BlazePose's 33 landmarks), DIR/keypoints.json (the summary) and DIR/overlay/ (frames
with the skeleton and the chain drawn). See docs/VIDEO.md.")]
pub struct KeypointsArgs {
    /// A video file (MP4, MOV, WebM, AVI, MKV, ...) or a folder of numbered PNG/JPEG frames.
    pub input: PathBuf,

    /// Output folder (created if missing).
    #[arg(long, short)]
    pub out: PathBuf,

    /// Frame rate (frames/s) of a folder of image frames; a video has its own times.
    #[arg(long)]
    pub fps: Option<f64>,

    #[command(flatten)]
    pub video: VideoArgs,

    /// Print nothing on success (and no progress bar).
    #[arg(long, short)]
    pub quiet: bool,
}

/// What `keypoints` made: the keypoints, written to the output folder.
pub struct KeypointsOutput {
    /// The files written, relative to the output folder (`staging::Staged::commit`).
    pub files: Vec<String>,
    pub keypoints: VideoKeypoints,
}

/// `handstand keypoints`: only the keypoints, all or nothing.
pub fn run_keypoints(
    args: &KeypointsArgs,
    progress: &dyn Progress,
) -> Result<KeypointsOutput, Error> {
    if !is_video_input(&args.input) {
        return Err(Error::refused(
            args.input.display(),
            "not a video file or a folder of PNG/JPEG frames",
        ));
    }
    let staged = stage(&args.out)?;
    let keypoints = video_keypoints(
        &args.input,
        args.fps,
        &args.video,
        DEFAULT_MIN_CONFIDENCE,
        Some(&staged.dir().join(OVERLAY_DIR)),
        progress,
    )?;
    keypoints.write(staged.dir())?;
    let files = staged.commit()?;
    Ok(KeypointsOutput { files, keypoints })
}
