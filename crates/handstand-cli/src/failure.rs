//! The one error type of the command line: a message that already says which file, line,
//! column or key is at fault.

use handstand_io::error::ReadOption;
use handstand_io::{Hint, Unit};
use std::fmt;

#[derive(Debug)]
pub struct Failure(pub String);

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<handstand_io::InputError> for Failure {
    /// The reader's message, with the option that would help named.
    fn from(e: handstand_io::InputError) -> Self {
        match e.hint {
            Some(h) => Failure(format!("{e} ({})", hint(h))),
            None => Failure(e.to_string()),
        }
    }
}

/// The command-line option for what a reader would need.
fn hint(h: Hint) -> String {
    match h {
        Hint::FrameRate => "give the frame rate with --fps".into(),
        Hint::Drop(option) => format!(
            "drop {}",
            match option {
                ReadOption::FrameRate => "--fps",
                ReadOption::Units => "--units",
                ReadOption::Side => "--side",
                ReadOption::Plane => "--plane",
                ReadOption::TrustInvalid => "--trust-invalid",
                ReadOption::MinConfidence => "--min-confidence",
                ReadOption::Person => "--person",
                ReadOption::ImageSize => "--image-size",
                ReadOption::HipCentre => "--hip-centre",
                ReadOption::ShoulderOffset => "--shoulder-offset",
                ReadOption::StaticTrial => "--static",
            }
        ),
        Hint::Units(Some(Unit::Pixels)) => "give --units px with a calibration: --scale, --calibrate or --calibrate-from-subject".into(),
        Hint::Units(Some(u)) => format!("give --units {}", u.symbol()),
        Hint::Units(None) => "give --units m, cm, mm or px".into(),
        Hint::Calibration => "give --scale, --calibrate or --calibrate-from-subject, or --units if the file is in m, cm or mm".into(),
        Hint::ImageSize => "give --image-size WIDTHxHEIGHT".into(),
        Hint::TrustInvalid => "give --trust-invalid to use the coordinates anyway".into(),
        Hint::MarkerName(j) => format!("give --markers {}=NAME", handstand_io::formats::markers::JOINTS[j]),
        Hint::MaxGap => "a larger --max-gap fills longer gaps".into(),
    }
}

/// Wraps an I/O error with the path it concerns.
pub fn io_failure(path: &std::path::Path, what: &str, e: std::io::Error) -> Failure {
    Failure(format!("{}: cannot {what}: {e}", path.display()))
}
