//! The errors of the pose pipeline.

use std::fmt;

/// What went wrong, with the context to find it.
#[derive(Debug, Clone, PartialEq)]
pub enum PoseError {
    /// A network failed to load or to run.
    Model {
        network: &'static str,
        message: String,
    },
    /// The image's buffer does not match its stated size.
    BadImage {
        width: usize,
        height: usize,
        bytes: usize,
    },
    /// A tensor buffer of the wrong length.
    BadTensor { expected: usize, got: usize },
}

impl fmt::Display for PoseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PoseError::Model { network, message } => {
                write!(f, "pose network {network}: {message}")
            }
            PoseError::BadImage {
                width,
                height,
                bytes,
            } => write!(
                f,
                "image of {width}x{height} pixels needs {} bytes of RGB, got {bytes}",
                width * height * 3
            ),
            PoseError::BadTensor { expected, got } => {
                write!(f, "tensor buffer of {got} values, expected {expected}")
            }
        }
    }
}

impl std::error::Error for PoseError {}
