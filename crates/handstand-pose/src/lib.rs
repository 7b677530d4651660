//! MediaPipe's BlazePose pipeline, run by the project with tract: one person followed
//! through the frames of a video, upside down included.
//!
//! (The skeleton of the public API: the pipeline is being filled in on branch `pose-model`.)

mod error;
mod names;
mod roi;

pub use error::PoseError;
pub use names::LANDMARK_NAMES;

/// Which landmark network runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LandmarkModel {
    /// `pose_landmark_full`: MediaPipe's model complexity 1.
    Full,
    /// `pose_landmark_lite`: MediaPipe's model complexity 0, about three times faster.
    Lite,
}

/// An RGB8 image, row-major, 3 bytes a pixel, no padding.
#[derive(Debug, Clone, Copy)]
pub struct Image<'a> {
    pub width: usize,
    pub height: usize,
    /// `width * height * 3` bytes: R, G, B of the top-left pixel first.
    pub rgb: &'a [u8],
}

/// The loaded networks (the committed ONNX files, built once into tract plans), shared by
/// threads: `Send + Sync`.
pub struct PoseModels {
    landmarks: LandmarkModel,
}

impl PoseModels {
    /// Builds the detector and the chosen landmark network.
    pub fn load(landmarks: LandmarkModel) -> Result<Self, PoseError> {
        PoseModels::load_with_threads(landmarks, 1)
    }

    /// As [`PoseModels::load`], with each network's matrix products split across `threads`
    /// threads (a pool of tract's own; 0 and 1 both mean the calling thread).
    pub fn load_with_threads(landmarks: LandmarkModel, threads: usize) -> Result<Self, PoseError> {
        let _ = (PoseModels { landmarks }, threads);
        Err(PoseError::Model {
            network: "pose_detection",
            message: "the converted networks are not committed yet".to_string(),
        })
    }

    /// Which landmark network was loaded.
    pub fn landmark_model(&self) -> LandmarkModel {
        self.landmarks
    }
}

/// Thresholds of the tracker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerOptions {
    /// A detection scoring below this is no person (MediaPipe's `min_detection_confidence`).
    pub min_detection_score: f32,
    /// A landmark pass whose pose-presence score is below this loses the track
    /// (MediaPipe's `min_tracking_confidence`).
    pub min_presence: f32,
}

impl Default for TrackerOptions {
    /// MediaPipe's defaults: 0.5 and 0.5.
    fn default() -> Self {
        TrackerOptions {
            min_detection_score: 0.5,
            min_presence: 0.5,
        }
    }
}

/// Follows ONE person through consecutive frames (MediaPipe's pipeline).
pub struct Tracker<'m> {
    models: &'m PoseModels,
    options: TrackerOptions,
    previous_roi: Option<Roi>,
}

impl<'m> Tracker<'m> {
    /// A tracker with no track yet: the first frame runs the detector.
    pub fn new(models: &'m PoseModels, options: TrackerOptions) -> Self {
        Tracker {
            models,
            options,
            previous_roi: None,
        }
    }

    /// The pose in this frame, None when no person is found (the track is then lost: the
    /// detector runs on the next frame).
    pub fn track(&mut self, image: Image<'_>) -> Result<Option<Pose>, PoseError> {
        let _ = (self.models, self.options, self.previous_roi, image);
        Err(PoseError::Model {
            network: "pose_landmark",
            message: "the tracker is not filled in yet".to_string(),
        })
    }
}

/// One person's pose in one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// In the order of [`LANDMARK_NAMES`].
    pub landmarks: [Landmark; 33],
    /// The landmark network's pose-presence score, 0 to 1.
    pub presence: f32,
    /// True when the detector (not the previous frame) gave the crop.
    pub detected: bool,
    /// The crop the landmark network saw.
    pub roi: Roi,
}

/// One landmark, in pixels of the original image, origin top left, y down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landmark {
    pub x_px: f32,
    pub y_px: f32,
    /// Depth relative to the hips, in pixels of the image's x axis (smaller is nearer the camera).
    pub z: f32,
    /// Probability that the landmark is visible (not occluded), 0 to 1.
    pub visibility: f32,
    /// Probability that the landmark is inside the image, 0 to 1.
    pub presence: f32,
}

/// A rotated rectangle of the original image, in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roi {
    pub center_x_px: f32,
    pub center_y_px: f32,
    pub width_px: f32,
    pub height_px: f32,
    /// The angle from the image's up direction to the crop's up direction, clockwise on the
    /// screen (y down) positive, in (-π, π] (MediaPipe's `NormalizedRect.rotation`): 0 for an
    /// upright body, π/2 for a body lying with its head to the right, π upside down.
    pub rotation_rad: f32,
}
