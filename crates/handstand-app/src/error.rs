//! The one error of the application layer, typed: what went wrong and the file, line,
//! column, key or option at fault. Each front end renders it (`Error::render`), naming the
//! options as its callers spell them: the command line's flags (`--units mm`) or the Python
//! package's keyword arguments (`units="mm"`).

use handstand::analysis::AnalysisError;
use handstand::optimal_press::OptimizeError;
use handstand_io::error::ReadOption;
use handstand_io::{Hint, InputError, Unit};
use std::fmt;
use std::path::{Path, PathBuf};

#[derive(Debug)]
pub enum Error {
    /// A trial, subject, plan or capacity file that cannot be read: the reader's error, with
    /// the option that would help (its hint).
    Input(InputError),
    /// A trial that was read but cannot be analysed; `place` is the file (line, column) or the
    /// subject file at fault, `note` what the reader should know of the numbers compared.
    Analysis {
        place: String,
        error: AnalysisError,
        note: Option<String>,
    },
    /// The optimal press cannot be found or analysed; `doing` says which.
    Optimize {
        doing: &'static str,
        error: OptimizeError,
    },
    /// A file or folder that cannot be created, read, written or moved.
    Io {
        path: PathBuf,
        action: &'static str,
        source: std::io::Error,
    },
    /// Options that are missing, out of range or do not go together.
    Usage(Usage),
    /// What a file holds that the model cannot use (a plan's posture, a video's frames, a
    /// body's proportions); `place` names the file and, where known, the key (empty where
    /// `reason` names them itself).
    Refused { place: String, reason: String },
    /// With several trials, some failed: their errors, also in their rows of `table`; the
    /// others were written.
    Batch {
        failures: Vec<Error>,
        total: usize,
        table: PathBuf,
    },
    /// With several trials and `--fail-fast`, the first that failed; `out` was left as it was.
    Stopped { error: Box<Error>, out: PathBuf },
}

/// How a caller names the options in a message: the command line's flags (`--units mm`)
/// or the Python package's keyword arguments (`units="mm"`).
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

/// A message about options, the options kept apart from the words so that each front end
/// names them its way.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Usage(Vec<Part>);

#[derive(Clone, Debug, PartialEq, Eq)]
enum Part {
    Text(String),
    Option(&'static str),
}

impl Usage {
    /// A message beginning with `text`.
    pub fn says(text: impl Into<String>) -> Self {
        Usage(vec![Part::Text(text.into())])
    }

    /// The message, then `text`.
    pub fn text(mut self, text: impl Into<String>) -> Self {
        self.0.push(Part::Text(text.into()));
        self
    }

    /// The message, then the option of the command-line flag `flag` (without dashes).
    pub fn option(mut self, flag: &'static str) -> Self {
        self.0.push(Part::Option(flag));
        self
    }

    pub fn render(&self, spelling: Spelling) -> String {
        self.0
            .iter()
            .map(|p| match p {
                Part::Text(t) => t.clone(),
                Part::Option(f) => spelling.option(f),
            })
            .collect()
    }
}

impl Error {
    /// The message, the options named as `spelling` names them.
    pub fn render(&self, spelling: Spelling) -> String {
        match self {
            Error::Input(e) => match e.hint {
                Some(h) => format!("{e} ({})", hint(h, spelling)),
                None => e.to_string(),
            },
            Error::Analysis { place, error, note } => match note {
                Some(n) => format!("{place}: {error} ({n})"),
                None => format!("{place}: {error}"),
            },
            Error::Optimize { doing, error } => format!("cannot {doing}: {error}"),
            Error::Io {
                path,
                action,
                source,
            } => format!("{}: cannot {action}: {source}", path.display()),
            Error::Usage(u) => u.render(spelling),
            Error::Refused { place, reason } if place.is_empty() => reason.clone(),
            Error::Refused { place, reason } => format!("{place}: {reason}"),
            Error::Batch {
                failures,
                total,
                table,
            } => {
                let mut lines: Vec<String> = failures.iter().map(|e| e.render(spelling)).collect();
                lines.push(batch_count(failures.len(), *total, table));
                lines.join("\n")
            }
            Error::Stopped { error, out } => format!(
                "{}\n({}: stopped at this trial; {} was left as it was)",
                error.render(spelling),
                spelling.option("fail-fast"),
                out.display()
            ),
        }
    }

    /// A file's content that the model cannot use.
    pub fn refused(place: impl fmt::Display, reason: impl fmt::Display) -> Self {
        Error::Refused {
            place: place.to_string(),
            reason: reason.to_string(),
        }
    }
}

impl fmt::Display for Error {
    /// The message as the command line says it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(Spelling::Flags))
    }
}

impl std::error::Error for Error {}

impl From<InputError> for Error {
    fn from(e: InputError) -> Self {
        Error::Input(e)
    }
}

impl From<Usage> for Error {
    fn from(u: Usage) -> Self {
        Error::Usage(u)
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

/// The last line of a batch's error: how many of its trials failed.
pub fn batch_count(failed: usize, total: usize, table: &Path) -> String {
    format!(
        "{failed} of {total} trials failed (see above, and their rows of {}); the other {} were analysed and written",
        table.display(),
        total - failed
    )
}

/// Wraps an I/O error with the path it concerns.
pub fn io_error(path: &Path, action: &'static str, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        action,
        source,
    }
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

#[cfg(test)]
mod rendering {
    use super::*;
    use handstand::analysis::AnalysisError;

    #[test]
    fn a_usage_message_names_its_options_as_the_front_end_does() {
        let u = Usage::says("give only one of ")
            .option("scale")
            .text(" and ")
            .option("calibrate-from-subject");
        assert_eq!(
            u.render(Spelling::Flags),
            "give only one of --scale and --calibrate-from-subject"
        );
        assert_eq!(
            Error::from(u).render(Spelling::Keywords),
            "give only one of scale= and calibrate_from_subject="
        );
    }

    #[test]
    fn every_kind_of_error_says_where_and_why() {
        let analysis = Error::Analysis {
            place: "s.toml".into(),
            error: AnalysisError::TimeNotIncreasing { frame: 3 },
            note: Some("the trial's lengths are the medians".into()),
        };
        assert!(
            analysis.to_string().starts_with("s.toml: ")
                && analysis
                    .to_string()
                    .ends_with(" (the trial's lengths are the medians)")
        );
        let io = io_error(
            Path::new("out/a.csv"),
            "write",
            std::io::Error::other("disk full"),
        );
        assert_eq!(io.to_string(), "out/a.csv: cannot write: disk full");
        assert_eq!(
            Error::refused("plan.toml: key 'ip'", "no balance").to_string(),
            "plan.toml: key 'ip': no balance"
        );
        assert_eq!(
            Error::refused("", "frames too short").to_string(),
            "frames too short"
        );
        let batch = Error::Batch {
            failures: vec![
                Error::refused("a.csv", "bad"),
                Error::refused("b.csv", "worse"),
            ],
            total: 5,
            table: PathBuf::from("out/trials.csv"),
        };
        assert_eq!(
            batch.to_string(),
            "a.csv: bad\nb.csv: worse\n2 of 5 trials failed (see above, and their rows of out/trials.csv); the other 3 were analysed and written"
        );
        let stopped = Error::Stopped {
            error: Box::new(Error::refused("a.csv", "bad")),
            out: PathBuf::from("out"),
        };
        assert_eq!(
            stopped.render(Spelling::Keywords),
            "a.csv: bad\n(fail_fast=: stopped at this trial; out was left as it was)"
        );
    }
}
