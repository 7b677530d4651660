//! From a marker set to a trial ready for analysis: markers chosen, projected and scaled
//! (`markers::to_trial`), outliers optionally removed, gaps filled, everything reported.

use super::markers::{to_trial, MarkerOptions, MarkerSet};
use crate::error::InputError;
use crate::trial_csv::{FilledRun, LoadedTrial, Location};
use handstand::analysis::COORDINATE_NAMES;
use handstand::gaps::{fill_gaps, GapError};
use std::path::Path;

/// How to read the chosen markers.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkerReadOptions {
    pub markers: MarkerOptions,
    pub max_gap_frames: usize,
    /// Hampel filter (half window in frames, threshold in robust standard deviations).
    pub hampel: Option<(usize, f64)>,
}

pub fn marker_trial(
    file: &Path,
    set: &MarkerSet,
    opts: &MarkerReadOptions,
) -> Result<LoadedTrial, InputError> {
    let (mut trial, conversion) =
        to_trial(set, &opts.markers).map_err(|m| InputError::new(file, m))?;
    let mut notes = set.notes.clone();
    notes.push(format!(
        "markers: wrist = {}, shoulder = {}, hip = {}, ankle = {}",
        conversion.markers[0], conversion.markers[1], conversion.markers[2], conversion.markers[3]
    ));
    notes.extend(conversion.notes);
    let mut filled = Vec::new();
    for (c, name) in COORDINATE_NAMES.iter().enumerate() {
        let mut x = trial.coordinate(c);
        if let Some((half, sigmas)) = opts.hampel {
            let removed = super::markers::hampel(&mut x, half, sigmas);
            if !removed.is_empty() {
                notes.push(format!(
                    "{name}: {} outlier(s) removed by the Hampel filter (frames {})",
                    removed.len(),
                    removed
                        .iter()
                        .map(|k| k.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
        }
        let marker = &conversion.markers[c / 2];
        let gaps = fill_gaps(&trial.time_s, &mut x, opts.max_gap_frames).map_err(|e| match e {
            GapError::TooLong { start, len, max } => InputError::new(
                file,
                format!("{name} (marker {marker}): {len} missing or invalid samples in a row from frame {start} to {}; at most {max} are filled (--max-gap)", start + len - 1),
            ),
            GapError::AllMissing => InputError::new(file, format!("{name} (marker {marker}): every sample is missing or invalid")),
        })?;
        filled.extend(gaps.into_iter().map(|g| FilledRun {
            coordinate: COORDINATE_NAMES[c],
            first_frame: g.start,
            frames: g.len,
            first_location: Location::Frame(g.start),
        }));
        trial.set_coordinate(c, &x);
    }
    let locations = (0..trial.time_s.len()).map(Location::Frame).collect();
    Ok(LoadedTrial {
        trial,
        locations,
        filled,
        notes,
    })
}
