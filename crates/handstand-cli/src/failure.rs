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

/// How a caller names the reader's options in a hint: the command line's flags
/// (`--units mm`) or the Python package's keyword arguments (`units="mm"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spelling {
    Flags,
    Keywords,
}

impl Spelling {
    /// How the caller names the option of the command-line flag `flag` (e.g. `max-gap`):
    /// `--max-gap`, or `max_gap=`.
    pub fn option(self, flag: &str) -> String {
        match self {
            Spelling::Flags => format!("--{flag}"),
            Spelling::Keywords => format!("{}=", flag.replace('-', "_")),
        }
    }
}

impl Failure {
    /// The reader's message, with the option that would help named as `spelling` names it.
    pub fn from_input(e: handstand_io::InputError, spelling: Spelling) -> Self {
        match e.hint {
            Some(h) => Failure(format!("{e} ({})", hint(h, spelling))),
            None => Failure(e.to_string()),
        }
    }
}

impl From<handstand_io::InputError> for Failure {
    /// The reader's message, with the command-line option that would help named.
    fn from(e: handstand_io::InputError) -> Self {
        Failure::from_input(e, Spelling::Flags)
    }
}

/// The option for what a reader would need.
fn hint(h: Hint, spelling: Spelling) -> String {
    let option = |o: ReadOption| match o {
        ReadOption::FrameRate => "fps",
        ReadOption::Units => "units",
        ReadOption::Side => "side",
        ReadOption::Plane => "plane",
        ReadOption::TrustInvalid => "trust-invalid",
        ReadOption::MinConfidence => "min-confidence",
        ReadOption::Person => "person",
        ReadOption::ImageSize => "image-size",
        ReadOption::HipCentre => "hip-centre",
        ReadOption::ShoulderOffset => "shoulder-offset",
        ReadOption::StaticTrial => "static-trial",
    };
    let joint = |j: usize| handstand_io::formats::markers::JOINTS[j];
    match spelling {
        Spelling::Flags => match h {
            Hint::FrameRate => "give the frame rate with --fps".into(),
            Hint::Drop(o) => format!("drop {}", spelling.option(option(o))),
            Hint::Units(Some(Unit::Pixels)) => "give --units px with a calibration: --scale, --calibrate or --calibrate-from-subject".into(),
            Hint::Units(Some(u)) => format!("give --units {}", u.symbol()),
            Hint::Units(None) => "give --units m, cm, mm or px".into(),
            Hint::Calibration => "give --scale, --calibrate or --calibrate-from-subject, or --units if the file is in m, cm or mm".into(),
            Hint::ImageSize => "give --image-size WIDTHxHEIGHT".into(),
            Hint::TrustInvalid => "give --trust-invalid to use the coordinates anyway".into(),
            Hint::MarkerName(j) => format!("give --markers {}=NAME", joint(j)),
            Hint::MaxGap => "a larger --max-gap fills longer gaps".into(),
        },
        Spelling::Keywords => match h {
            Hint::FrameRate => "give the frame rate with fps=".into(),
            Hint::Drop(o) => format!("drop {}", spelling.option(option(o))),
            Hint::Units(Some(Unit::Pixels)) => "give units=\"px\" with a calibration: scale=, calibrate= or calibrate_from_subject=True".into(),
            Hint::Units(Some(u)) => format!("give units=\"{}\"", u.symbol()),
            Hint::Units(None) => "give units=\"m\", \"cm\", \"mm\" or \"px\"".into(),
            Hint::Calibration => "give scale=, calibrate= or calibrate_from_subject=True, or units= if the file is in m, cm or mm".into(),
            Hint::ImageSize => "give image_size=(WIDTH, HEIGHT)".into(),
            Hint::TrustInvalid => "give trust_invalid=True to use the coordinates anyway".into(),
            Hint::MarkerName(j) => format!("give markers={{\"{}\": NAME}}", joint(j)),
            Hint::MaxGap => "a larger max_gap= fills longer gaps".into(),
        },
    }
}

/// Wraps an I/O error with the path it concerns.
pub fn io_failure(path: &std::path::Path, what: &str, e: std::io::Error) -> Failure {
    Failure(format!("{}: cannot {what}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hint_names_the_option_as_the_caller_spells_it() {
        let cases = [
            (
                Hint::Units(Some(Unit::Millimetres)),
                "give --units mm",
                "give units=\"mm\"",
            ),
            (
                Hint::Drop(ReadOption::TrustInvalid),
                "drop --trust-invalid",
                "drop trust_invalid=",
            ),
            (
                Hint::MarkerName(0),
                "give --markers wrist=NAME",
                "give markers={\"wrist\": NAME}",
            ),
            (
                Hint::ImageSize,
                "give --image-size WIDTHxHEIGHT",
                "give image_size=(WIDTH, HEIGHT)",
            ),
            (
                Hint::MaxGap,
                "a larger --max-gap fills longer gaps",
                "a larger max_gap= fills longer gaps",
            ),
        ];
        for (h, flags, keywords) in cases {
            assert_eq!(hint(h, Spelling::Flags), flags);
            assert_eq!(hint(h, Spelling::Keywords), keywords);
        }
    }
}
