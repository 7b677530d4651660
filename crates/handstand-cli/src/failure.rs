//! The one error type of the command line: a message that already says which file, line,
//! column or key is at fault.

use std::fmt;

#[derive(Debug)]
pub struct Failure(pub String);

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<handstand_io::InputError> for Failure {
    fn from(e: handstand_io::InputError) -> Self {
        Failure(e.to_string())
    }
}

/// Wraps an I/O error with the path it concerns.
pub fn io_failure(path: &std::path::Path, what: &str, e: std::io::Error) -> Failure {
    Failure(format!("{}: cannot {what}: {e}", path.display()))
}
