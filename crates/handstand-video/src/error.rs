//! What went wrong with a video, and where: the file, and the frame and its time when one is
//! to blame.

use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq)]
pub struct VideoError {
    pub file: PathBuf,
    /// The frame (from 0) and its time, s.
    pub frame: Option<(usize, f64)>,
    pub message: String,
}

impl VideoError {
    pub fn new(file: &Path, message: impl Into<String>) -> Self {
        VideoError {
            file: file.to_path_buf(),
            frame: None,
            message: message.into(),
        }
    }

    pub fn at_frame(mut self, frame: usize, time_s: f64) -> Self {
        self.frame = Some((frame, time_s));
        self
    }
}

impl std::fmt::Display for VideoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((k, t)) = self.frame {
            write!(f, ": frame {k} ({t:.3} s)")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for VideoError {}
