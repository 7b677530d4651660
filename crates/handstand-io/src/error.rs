//! Errors that name where in which file the problem is.

use std::fmt;
use std::path::{Path, PathBuf};

/// A problem with an input file: the file, and where known the line (1-based), the column
/// (1-based, with its header name), the frame (for binary and multi-file recordings), the
/// byte offset (binary files) or the key, and what was wrong. Every reader of the crate returns this one type. Messages say
/// what is wrong in the file's terms; `hint` says what the caller could supply, so that a
/// command line can name its own option for it.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    pub file: PathBuf,
    pub line: Option<usize>,
    pub column: Option<(usize, String)>,
    pub frame: Option<usize>,
    /// The byte offset, for binary files.
    pub byte_offset: Option<usize>,
    pub key: Option<String>,
    pub message: String,
    pub hint: Option<Hint>,
}

/// What the reader would need to go on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hint {
    /// The frame rate.
    FrameRate,
    /// An option that does not apply to this input: leave it out.
    Drop(ReadOption),
    /// The coordinates' unit; `Some` when the reader can tell which unit fits.
    Units(Option<Unit>),
    /// A calibration from file units (pixels) to metres.
    Calibration,
    /// The image size, to undo normalized image coordinates.
    ImageSize,
    /// Permission to use points the file flags invalid.
    TrustInvalid,
    /// The marker name for this joint (0 wrist, 1 shoulder, 2 hip, 3 ankle).
    MarkerName(usize),
    /// A longer longest gap to fill.
    MaxGap,
}

/// The reading options, by what they are (`read::ReadOptions` has one field for each).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReadOption {
    FrameRate,
    Units,
    Side,
    Plane,
    TrustInvalid,
    MinConfidence,
    Person,
    ImageSize,
    HipCentre,
    ShoulderOffset,
    StaticTrial,
}

/// Length units of coordinates in files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    Metres,
    Centimetres,
    Millimetres,
    /// Image pixels: need a calibration.
    Pixels,
}

impl Unit {
    /// Metres per unit (None for pixels).
    pub fn metres(self) -> Option<f64> {
        match self {
            Unit::Metres => Some(1.0),
            Unit::Centimetres => Some(0.01),
            Unit::Millimetres => Some(0.001),
            Unit::Pixels => None,
        }
    }

    /// The unit whose size is `metres_per_unit`, if it is one of m, cm, mm.
    pub fn of_size(metres_per_unit: f64) -> Option<Unit> {
        [Unit::Metres, Unit::Centimetres, Unit::Millimetres]
            .into_iter()
            .find(|u| {
                u.metres()
                    .is_some_and(|m| (m / metres_per_unit - 1.0).abs() < 1e-9)
            })
    }

    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Metres => "m",
            Unit::Centimetres => "cm",
            Unit::Millimetres => "mm",
            Unit::Pixels => "px",
        }
    }
}

impl InputError {
    pub fn new(file: &Path, message: impl Into<String>) -> Self {
        InputError {
            file: file.to_path_buf(),
            line: None,
            column: None,
            frame: None,
            byte_offset: None,
            key: None,
            message: message.into(),
            hint: None,
        }
    }

    pub fn at_frame(mut self, frame: usize) -> Self {
        self.frame = Some(frame);
        self
    }

    pub fn at_byte(mut self, offset: usize) -> Self {
        self.byte_offset = Some(offset);
        self
    }

    pub fn with_hint(mut self, hint: Hint) -> Self {
        self.hint = Some(hint);
        self
    }

    pub fn at_line(mut self, line: usize) -> Self {
        self.line = Some(line);
        self
    }

    pub fn at_column(mut self, column: usize, name: &str) -> Self {
        self.column = Some((column, name.to_string()));
        self
    }

    pub fn at_key(mut self, key: impl Into<String>) -> Self {
        self.key = Some(key.into());
        self
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some((c, _)) = &self.column {
                write!(f, ":{c}")?;
            }
        }
        write!(f, ": ")?;
        if let (None, Some(frame)) = (self.line, self.frame) {
            write!(f, "frame {frame}: ")?;
        }
        if let Some(offset) = self.byte_offset {
            write!(f, "byte offset {offset}: ")?;
        }
        if let Some((_, name)) = &self.column {
            write!(f, "column '{name}': ")?;
        }
        if let Some(key) = &self.key {
            write!(f, "key '{key}': ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for InputError {}

/// Parses TOML into `T`. A complaint of the parser is an error at its line; one about a value
/// or a key also names the key's path (`mass_kg`, `ghjf.hip_deg`, `via[1].time_s`, found by
/// `serde_path_to_error` while deserializing) and says in plain words what type was
/// expected and found (serde's `invalid type: string "68", expected f64` becomes `expected a
/// number, found the string "68"`).
pub fn from_toml<T: serde::de::DeserializeOwned>(file: &Path, text: &str) -> Result<T, InputError> {
    /// Serde's name of an expected type, in the words of a TOML file.
    fn expected_in_words(expected: &str) -> String {
        match expected {
            "f32" | "f64" => "a number".into(),
            "i8" | "i16" | "i32" | "i64" | "u8" | "u16" | "u32" | "u64" | "usize" => {
                "a whole number".into()
            }
            "a boolean" | "bool" => "true or false".into(),
            "a sequence" => "an array of tables ([[...]] headers)".into(),
            "a string" => "a string (in quotes)".into(),
            e if e.starts_with("struct ") => "a table".into(),
            e => e.into(),
        }
    }
    /// Serde's description of an unexpected value (`string "68"`, `integer `3``, `map`), in
    /// the words of a TOML file; `source` is the value's text in the file.
    fn found_in_words(found: &str, source: &str) -> String {
        let quoted = |prefix: &str| {
            found
                .strip_prefix(prefix)
                .map(|v| v.trim_matches('`').to_string())
        };
        if let Some(v) = found.strip_prefix("string ") {
            format!("the string {v}")
        } else if let Some(v) = quoted("integer ").or_else(|| quoted("floating point ")) {
            format!("the number {v}")
        } else if let Some(v) = quoted("boolean ") {
            v
        } else {
            match found {
                // toml hands a date or time to serde as a map: tell it by its text.
                "map" if !source.starts_with(['{', '[']) => format!("the date or time {source}"),
                "map" => "a table".into(),
                "sequence" => "an array".into(),
                other => other.into(),
            }
        }
    }
    /// Serde's and toml's messages in plain words: `invalid type: FOUND, expected EXPECTED`,
    /// `missing field`, `unknown field`; others as they are, on one line.
    fn in_words(message: &str, source: &str) -> String {
        let names = |list: &str| list.replace(['`'], "").replace(" or ", ", ");
        if let Some((found, expected)) = message
            .strip_prefix("invalid type: ")
            .and_then(|rest| rest.rsplit_once(", expected "))
        {
            format!(
                "expected {}, found {}",
                expected_in_words(expected),
                found_in_words(found, source)
            )
        } else if message.starts_with("missing field `") {
            "is required but missing".into()
        } else if let Some((_, known)) = message
            .strip_prefix("unknown field `")
            .and_then(|rest| rest.split_once("`, expected "))
        {
            let known = known.strip_prefix("one of ").unwrap_or(known);
            format!("unknown key (the keys here are {})", names(known))
        } else if message.starts_with("unknown field `") {
            // `there are no fields`
            "unknown key (this table has no keys)".into()
        } else {
            message
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect::<Vec<_>>()
                .join(", ")
        }
    }
    serde_path_to_error::deserialize(toml::Deserializer::new(text)).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let message = inner.message();
        // A missing field is reported at the table that lacks it: name the field itself.
        let missing = message
            .strip_prefix("missing field `")
            .and_then(|m| m.strip_suffix('`'));
        let key = match (path.as_str(), missing) {
            (".", None) => None,
            (".", Some(field)) => Some(field.to_string()),
            (table, Some(field)) => Some(format!("{table}.{field}")),
            (key, None) => Some(key.to_string()),
        };
        let source = inner
            .span()
            .and_then(|span| text.get(span))
            .unwrap_or_default()
            .trim();
        let mut err = InputError::new(file, in_words(message, source));
        // A missing top-level key has no line: the whole file lacks it.
        if let Some(span) = inner.span().filter(|_| !(path == "." && missing.is_some())) {
            let line = text.as_bytes()[..span.start.min(text.len())]
                .iter()
                .filter(|&&b| b == b'\n')
                .count()
                + 1;
            err = err.at_line(line);
        }
        match key {
            Some(k) => err.at_key(k),
            None => err,
        }
    })
}
