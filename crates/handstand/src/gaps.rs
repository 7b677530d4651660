//! Filling short gaps (missing samples) in a digitized coordinate.

use std::fmt;

/// The default longest gap filled, in frames.
pub const DEFAULT_MAX_GAP_FRAMES: usize = 5;

/// A run of missing samples that was filled: frames `start..start + len`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FilledGap {
    pub start: usize,
    pub len: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GapError {
    /// A run of `len` missing samples from frame `start`, longer than the limit.
    TooLong {
        start: usize,
        len: usize,
        max: usize,
    },
    /// Every sample is missing.
    AllMissing,
}

impl fmt::Display for GapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GapError::TooLong { start, len, max } => write!(
                f,
                "{len} missing samples in a row from frame {start} (at most {max} are filled)"
            ),
            GapError::AllMissing => write!(f, "every sample is missing"),
        }
    }
}

impl std::error::Error for GapError {}

/// Replaces runs of non-finite samples of at most `max_gap` frames: interior runs by linear
/// interpolation in time between their neighbours, runs at either end by the nearest valid
/// value. Returns the runs it filled.
pub fn fill_gaps(
    time_s: &[f64],
    x: &mut [f64],
    max_gap: usize,
) -> Result<Vec<FilledGap>, GapError> {
    let n = x.len();
    let mut filled = Vec::new();
    let mut k = 0;
    while k < n {
        if x[k].is_finite() {
            k += 1;
            continue;
        }
        let start = k;
        while k < n && !x[k].is_finite() {
            k += 1;
        }
        let len = k - start;
        if len == n {
            return Err(GapError::AllMissing);
        }
        if len > max_gap {
            return Err(GapError::TooLong {
                start,
                len,
                max: max_gap,
            });
        }
        for j in start..k {
            x[j] = match (start.checked_sub(1), (k < n).then_some(k)) {
                (Some(a), Some(b)) => {
                    x[a] + (x[b] - x[a]) * (time_s[j] - time_s[a]) / (time_s[b] - time_s[a])
                }
                (Some(a), None) => x[a],
                (None, Some(b)) => x[b],
                (None, None) => unreachable!("len == n handled above"),
            };
        }
        filled.push(FilledGap { start, len });
    }
    Ok(filled)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_inside_and_holds_at_the_ends() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let mut x = [f64::NAN, 1.0, f64::NAN, f64::NAN, 4.0, f64::NAN];
        let f = fill_gaps(&t, &mut x, 2).unwrap();
        assert_eq!(x, [1.0, 1.0, 2.0, 3.0, 4.0, 4.0]);
        assert_eq!(
            f,
            vec![
                FilledGap { start: 0, len: 1 },
                FilledGap { start: 2, len: 2 },
                FilledGap { start: 5, len: 1 }
            ]
        );
        let mut y = [1.0, f64::NAN, f64::NAN, f64::NAN, 2.0];
        assert_eq!(
            fill_gaps(&t[..5], &mut y, 2),
            Err(GapError::TooLong {
                start: 1,
                len: 3,
                max: 2
            })
        );
        assert_eq!(
            fill_gaps(&t[..2], &mut [f64::NAN; 2], 5),
            Err(GapError::AllMissing)
        );
    }
}
