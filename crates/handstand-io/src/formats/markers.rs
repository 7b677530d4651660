//! Named markers over time, as every reader delivers them, and the way from them to a
//! `Trial`: which markers are the wrist, shoulder, hip and ankle, which side, which plane of
//! a 3D recording, and how pixels become metres.

use crate::error::Hint;
use crate::read::Location;
use handstand::analysis::Trial;
use handstand::posture::Posture;
use handstand::vec2::Vec2;

/// Named points over time from any reader. Coordinates are in the file's units; missing
/// samples are NaN.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MarkerSet {
    pub time_s: Vec<f64>,
    /// Each marker's names: its label first, then any description.
    pub names: Vec<Vec<String>>,
    /// Per marker, per frame: x, y, z (z = 0 for 2D data).
    pub points: Vec<Vec<[f64; 3]>>,
    /// Whether the data have a third axis.
    pub three_d: bool,
    /// Metres per file unit, when the file says (None: pixels or unknown).
    pub metres_per_unit: Option<f64>,
    /// Image coordinates: y points down.
    pub y_down: bool,
    /// What was odd about the file, for the summary.
    pub notes: Vec<String>,
    /// Where each frame came from (empty: frames numbered from 0).
    pub locations: Vec<Location>,
    /// Per marker, where the file has columns for it: (1-based column, header) of x and y.
    pub columns: Vec<Option<[(usize, String); 2]>>,
}

/// Why the markers cannot make a trial, and what would help.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkerError {
    pub message: String,
    pub hint: Option<Hint>,
}

impl From<String> for MarkerError {
    fn from(message: String) -> Self {
        MarkerError {
            message,
            hint: None,
        }
    }
}

impl From<&str> for MarkerError {
    fn from(message: &str) -> Self {
        message.to_string().into()
    }
}

/// The joints of the model, in chain order.
pub const JOINTS: [&str; 4] = ["wrist", "shoulder", "hip", "ankle"];

/// Which body side to follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Right,
    Left,
    /// The midpoint of the left and right markers.
    Mean,
}

/// The sagittal plane of a 3D recording: the two axes kept, horizontal then vertical.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plane {
    Xy,
    Xz,
    Yz,
    /// The plane that holds the motion: the two axes with the largest spread of the joints.
    Auto,
}

/// How to turn file units (pixels) into metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Calibration {
    /// Use the file's units (an error for pixels).
    FileUnits,
    /// Metres per file unit.
    Scale(f64),
    /// Two points (file units, after projection to the plane) a known distance apart, m.
    TwoPoints {
        a: (f64, f64),
        b: (f64, f64),
        distance_m: f64,
    },
    /// Scale so that the median arm + trunk + legs lengths equal this total, m (the
    /// subject's segment lengths).
    TotalLength(f64),
}

/// Everything that chooses the trial in a marker set.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkerOptions {
    /// Explicit names per joint (wrist, shoulder, hip, ankle); None: the format's defaults.
    pub names: [Option<String>; 4],
    pub side: Side,
    pub plane: Plane,
    pub calibration: Calibration,
}

impl Default for MarkerOptions {
    fn default() -> Self {
        MarkerOptions {
            names: [None, None, None, None],
            side: Side::Right,
            plane: Plane::Auto,
            calibration: Calibration::FileUnits,
        }
    }
}

/// Lowercase letters and digits only: `R_Wrist`, `RWrist` and `right wrist` compare alike.
pub fn normalize(name: &str) -> String {
    name.chars()
        .filter(|c| c.is_alphanumeric())
        .flat_map(char::to_lowercase)
        .collect()
}

/// Words for each joint across the common layouts (OpenPose, MediaPipe, Vicon Plug-in Gait,
/// SIMI's German descriptions).
fn joint_words(joint: usize) -> &'static [&'static str] {
    match joint {
        0 => &["wrist", "wri", "wra", "wrs", "handgelenk"],
        1 => &["shoulder", "sho", "shoulderjoint", "schulter", "acromion"],
        2 => &["hip", "hipjoint", "gtr", "trochanter", "hüfte", "huefte"],
        _ => &["ankle", "ank", "malleolus", "knöchel", "knoechel"],
    }
}

fn side_words(left: bool) -> &'static [&'static str] {
    if left {
        &["l", "left", "li", "links"]
    } else {
        &["r", "right", "re", "rechts"]
    }
}

/// The default names for a joint on one side: side word before or after the joint word.
fn default_names(joint: usize, left: bool) -> Vec<String> {
    let mut out = Vec::new();
    for j in joint_words(joint) {
        for s in side_words(left) {
            out.push(format!("{s}{j}"));
            out.push(format!("{j}{s}"));
        }
    }
    out
}

/// Markers whose names (normalized) equal one of `wanted` (normalized).
fn matching(set: &MarkerSet, wanted: &[String]) -> Vec<usize> {
    let wanted: Vec<String> = wanted.iter().map(|w| normalize(w)).collect();
    (0..set.names.len())
        .filter(|&m| set.names[m].iter().any(|n| wanted.contains(&normalize(n))))
        .collect()
}

/// The one marker named by the joint's word alone (`Wrist`, `shoulder`: a Kinovea export, or
/// handstand's own markers.trc), when the set has no marker of that joint with a side: then
/// it is the one side there is, whichever side was asked for.
fn unsided(set: &MarkerSet, joint: usize) -> Option<usize> {
    let sided = [true, false]
        .iter()
        .any(|&left| !matching(set, &default_names(joint, left)).is_empty());
    let words: Vec<String> = joint_words(joint).iter().map(|w| w.to_string()).collect();
    match (sided, matching(set, &words).as_slice()) {
        (false, [m]) => Some(*m),
        _ => None,
    }
}

/// Which marker(s) stand for each joint: one index, or two to average.
pub fn resolve(set: &MarkerSet, opts: &MarkerOptions) -> Result<[Vec<usize>; 4], MarkerError> {
    let pick = |joint: usize, left: bool| -> Result<usize, MarkerError> {
        let (wanted, what) = match &opts.names[joint] {
            Some(n) => (vec![n.clone()], format!("'{n}'")),
            None => (
                default_names(joint, left),
                format!(
                    "a {} {} marker (e.g. {}{})",
                    if left { "left" } else { "right" },
                    JOINTS[joint],
                    if left { "L" } else { "R" },
                    capitalize(JOINTS[joint])
                ),
            ),
        };
        let hits = matching(set, &wanted);
        match hits.as_slice() {
            [m] => Ok(*m),
            [] => Err(MarkerError {
                message: format!(
                    "no marker matches {what} for the {} (markers: {})",
                    JOINTS[joint],
                    marker_list(set)
                ),
                hint: Some(Hint::MarkerName(joint)),
            }),
            many => Err(MarkerError {
                message: format!(
                    "{what} matches {} markers ({}): the {} marker must be named exactly",
                    many.len(),
                    many.iter()
                        .map(|&m| set.names[m].join(" / "))
                        .collect::<Vec<_>>()
                        .join(", "),
                    JOINTS[joint]
                ),
                hint: Some(Hint::MarkerName(joint)),
            }),
        }
    };
    let mut out: [Vec<usize>; 4] = Default::default();
    for (j, slot) in out.iter_mut().enumerate() {
        *slot = match (opts.side, &opts.names[j]) {
            (_, Some(_)) => vec![pick(j, false)?],
            (_, None) if unsided(set, j).is_some() => unsided(set, j).into_iter().collect(),
            (Side::Right, None) => vec![pick(j, false)?],
            (Side::Left, None) => vec![pick(j, true)?],
            (Side::Mean, None) => vec![pick(j, true)?, pick(j, false)?],
        };
    }
    Ok(out)
}

fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

fn marker_list(set: &MarkerSet) -> String {
    let names: Vec<String> = set.names.iter().take(40).map(|n| n.join(" / ")).collect();
    let more = if set.names.len() > 40 {
        format!(", and {} more", set.names.len() - 40)
    } else {
        String::new()
    };
    format!("{}{more}", names.join(", "))
}

/// What `to_trial` decided, for the summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Conversion {
    pub markers: [String; 4],
    /// The markers (indices into the set) of each joint.
    pub indices: [Vec<usize>; 4],
    pub plane: Option<&'static str>,
    pub metres_per_unit: f64,
    pub notes: Vec<String>,
}

fn plane_axes(p: Plane) -> (usize, usize, &'static str) {
    match p {
        Plane::Xy | Plane::Auto => (0, 1, "x-y"),
        Plane::Xz => (0, 2, "x-z"),
        Plane::Yz => (1, 2, "y-z"),
    }
}

fn spread(v: impl Iterator<Item = f64>) -> f64 {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if hi >= lo {
        hi - lo
    } else {
        0.0
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

/// Builds the trial: the chosen markers (averaged for `Side::Mean`), projected on the plane,
/// y flipped for image coordinates, scaled to metres. Missing samples stay NaN, for the gap
/// filler.
pub fn to_trial(set: &MarkerSet, opts: &MarkerOptions) -> Result<(Trial, Conversion), MarkerError> {
    let chosen = resolve(set, opts)?;
    let frames = set.time_s.len();
    let joint_xyz: Vec<Vec<[f64; 3]>> = chosen
        .iter()
        .map(|ms| {
            (0..frames)
                .map(|f| {
                    let mut acc = [0.0; 3];
                    for &m in ms {
                        for (a, v) in acc.iter_mut().zip(set.points[m][f]) {
                            *a += v / ms.len() as f64;
                        }
                    }
                    acc
                })
                .collect()
        })
        .collect();
    let mut notes: Vec<String> = (0..4)
        .filter(|&j| opts.names[j].is_none() && unsided(set, j).is_some())
        .map(|j| {
            format!(
                "{}: marker '{}' names no side; taken as the one side there is",
                JOINTS[j], set.names[chosen[j][0]][0]
            )
        })
        .collect();
    let (h, v, plane_name) = if set.three_d {
        let plane = match opts.plane {
            Plane::Auto => {
                let s: Vec<f64> = (0..3)
                    .map(|axis| {
                        spread(
                            joint_xyz
                                .iter()
                                .flat_map(|j| j.iter().map(move |p| p[axis])),
                        )
                    })
                    .collect();
                let narrow = (0..3).min_by(|&a, &b| s[a].total_cmp(&s[b])).unwrap_or(2);
                let p = [Plane::Yz, Plane::Xz, Plane::Xy][narrow];
                notes.push(format!("plane chosen automatically: {} (the joints spread {:.3}, {:.3}, {:.3} along x, y, z)", plane_axes(p).2, s[0], s[1], s[2]));
                p
            }
            p => p,
        };
        let (h, v, name) = plane_axes(plane);
        (h, v, Some(name))
    } else {
        (0, 1, None)
    };
    let flip = if set.y_down { -1.0 } else { 1.0 };
    let planar: Vec<Vec<Vec2>> = joint_xyz
        .iter()
        .map(|j| j.iter().map(|p| Vec2::new(p[h], flip * p[v])).collect())
        .collect();
    let metres_per_unit = match opts.calibration {
        Calibration::Scale(s) => s,
        Calibration::TwoPoints { a, b, distance_m } => {
            let d = ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
            if !(d > 0.0) {
                return Err("the two calibration points coincide".into());
            }
            distance_m / d
        }
        Calibration::TotalLength(total_m) => {
            let lengths: f64 = (0..3).map(|i| median((0..frames).map(|f| (planar[i + 1][f] - planar[i][f]).norm()).collect())).sum();
            if !(lengths > 0.0) {
                return Err("cannot calibrate from segment lengths: the markers give no lengths".into());
            }
            total_m / lengths
        }
        Calibration::FileUnits => set.metres_per_unit.ok_or(MarkerError {
            message: "the coordinates are in pixels or unknown units: a calibration to metres, or the unit, is needed".into(),
            hint: Some(Hint::Calibration),
        })?,
    };
    if !(metres_per_unit.is_finite() && metres_per_unit > 0.0) {
        return Err(
            format!("the scale {metres_per_unit} m per unit is not a positive number").into(),
        );
    }
    if set.metres_per_unit.is_none() || !matches!(opts.calibration, Calibration::FileUnits) {
        notes.push(format!("scale: {metres_per_unit:.6} m per file unit"));
    }
    let postures = (0..frames)
        .map(|f| Posture::from_joints([0, 1, 2, 3].map(|j| planar[j][f] * metres_per_unit)))
        .collect();
    let markers = chosen.clone().map(|ms| {
        ms.iter()
            .map(|&m| set.names[m].join(" / "))
            .collect::<Vec<_>>()
            .join(" + ")
    });
    Ok((
        Trial {
            time_s: set.time_s.clone(),
            postures,
        },
        Conversion {
            markers,
            indices: chosen,
            plane: plane_name,
            metres_per_unit,
            notes,
        },
    ))
}

/// A Hampel filter on one coordinate: a sample further than `n_sigmas` robust standard
/// deviations (1.4826 x the median absolute deviation) from the median of the `half_window`
/// samples either side is an outlier and becomes missing (NaN), for the gap filler to
/// replace. The robust standard deviation is at least `floor`: where a coordinate barely
/// moves (a wrist on the bar jitters by a fraction of a millimetre) the median absolute
/// deviation is near zero, and without a floor every sample of ordinary noise would be an
/// "outlier". Returns the frames it removed.
pub fn hampel(x: &mut [f64], half_window: usize, n_sigmas: f64, floor: f64) -> Vec<usize> {
    let original = x.to_vec();
    let mut removed = Vec::new();
    for k in 0..x.len() {
        if !original[k].is_finite() {
            continue;
        }
        let lo = k.saturating_sub(half_window);
        let hi = (k + half_window + 1).min(x.len());
        let window: Vec<f64> = original[lo..hi].to_vec();
        let med = median(window.clone());
        let mad = median(window.iter().map(|v| (v - med).abs()).collect());
        if (original[k] - med).abs() > n_sigmas * (1.4826 * mad).max(floor) {
            x[k] = f64::NAN;
            removed.push(k);
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(names: &[&str]) -> MarkerSet {
        let frames = 3;
        MarkerSet {
            time_s: (0..frames).map(|k| k as f64).collect(),
            names: names.iter().map(|n| vec![n.to_string()]).collect(),
            points: names
                .iter()
                .enumerate()
                .map(|(i, _)| {
                    (0..frames)
                        .map(|f| [i as f64, f as f64, 0.5 * i as f64])
                        .collect()
                })
                .collect(),
            three_d: true,
            metres_per_unit: Some(0.001),
            ..Default::default()
        }
    }

    #[test]
    fn default_names_across_layouts() {
        for names in [
            ["RWrist", "RShoulder", "RHip", "RAnkle"],
            ["right_wrist", "right_shoulder", "right_hip", "right_ankle"],
            ["Handgelenk re", "Schulter re", "Hüfte re", "Knöchel re"],
            ["RWRA", "RSHO", "RGTR", "RANK"],
        ] {
            let mut all = names.to_vec();
            all.extend(["LWrist", "Nose"]);
            let r = resolve(&set(&all), &MarkerOptions::default()).unwrap();
            assert_eq!(r, [vec![0], vec![1], vec![2], vec![3]], "{names:?}");
        }
    }

    #[test]
    fn mean_side_and_explicit_names() {
        let s = set(&[
            "LWrist",
            "RWrist",
            "LShoulder",
            "RShoulder",
            "LHip",
            "RHip",
            "LAnkle",
            "RAnkle",
        ]);
        let r = resolve(
            &s,
            &MarkerOptions {
                side: Side::Mean,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(r[0], vec![0, 1]);
        let (t, c) = to_trial(
            &s,
            &MarkerOptions {
                side: Side::Mean,
                plane: Plane::Xy,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(
            (t.postures[0].wrist.x - 0.0005).abs() < 1e-12,
            "mean of x = 0 and 1 mm"
        );
        assert_eq!(c.markers[0], "LWrist + RWrist");
        let mut o = MarkerOptions::default();
        o.names[3] = Some("lankle".into());
        assert_eq!(resolve(&s, &o).unwrap()[3], vec![6]);
        o.names[3] = Some("toe".into());
        assert!(resolve(&s, &o)
            .unwrap_err()
            .message
            .contains("no marker matches 'toe' for the ankle"));
    }

    #[test]
    fn unsided_names_are_the_one_side_there_is() {
        // A Kinovea export, handstand's own markers.trc: one marker per joint, no side.
        let s = set(&["Wrist", "shoulder", "Hip", "ANKLE", "Nose"]);
        for side in [Side::Right, Side::Left, Side::Mean] {
            let o = MarkerOptions {
                side,
                plane: Plane::Xy,
                ..Default::default()
            };
            assert_eq!(
                resolve(&s, &o).unwrap(),
                [vec![0], vec![1], vec![2], vec![3]],
                "{side:?}"
            );
            let (_, c) = to_trial(&s, &o).unwrap();
            assert!(
                c.notes.contains(
                    &"wrist: marker 'Wrist' names no side; taken as the one side there is"
                        .to_string()
                ),
                "{:?}",
                c.notes
            );
        }
        // With a sided marker of the joint present, the bare name is not a side.
        let s = set(&["Wrist", "LWrist", "RShoulder", "RHip", "RAnkle"]);
        assert_eq!(
            resolve(&s, &MarkerOptions::default()).unwrap_err().hint,
            Some(Hint::MarkerName(0))
        );
        // Two bare markers of one joint are no single side either.
        let s = set(&["Wrist", "wrist", "RShoulder", "RHip", "RAnkle"]);
        assert!(resolve(&s, &MarkerOptions::default()).is_err());
    }

    #[test]
    fn duplicate_names_are_ambiguous() {
        let s = set(&["RWrist", "RWrist", "RShoulder", "RHip", "RAnkle"]);
        assert!(resolve(&s, &MarkerOptions::default())
            .unwrap_err()
            .message
            .contains("matches 2 markers"));
    }

    #[test]
    fn automatic_plane_drops_the_narrow_axis() {
        let mut s = set(&["RWrist", "RShoulder", "RHip", "RAnkle"]);
        // Spread along x and z, nothing along y.
        for (i, m) in s.points.iter_mut().enumerate() {
            for (f, p) in m.iter_mut().enumerate() {
                *p = [i as f64 + f as f64, 0.3, 2.0 * i as f64];
            }
        }
        let (t, c) = to_trial(&s, &MarkerOptions::default()).unwrap();
        assert_eq!(c.plane, Some("x-z"));
        assert!((t.postures[1].ankle.y - 0.006).abs() < 1e-12);
    }

    #[test]
    fn pixels_need_a_calibration() {
        let mut s = set(&["RWrist", "RShoulder", "RHip", "RAnkle"]);
        s.metres_per_unit = None;
        s.y_down = true;
        s.three_d = false;
        assert!(to_trial(&s, &MarkerOptions::default())
            .unwrap_err()
            .message
            .contains("calibration"));
        let o = MarkerOptions {
            calibration: Calibration::TwoPoints {
                a: (0.0, 0.0),
                b: (300.0, 400.0),
                distance_m: 1.0,
            },
            ..Default::default()
        };
        let (t, c) = to_trial(&s, &o).unwrap();
        assert!((c.metres_per_unit - 0.002).abs() < 1e-15);
        assert!(
            (t.postures[2].wrist.y + 0.004).abs() < 1e-12,
            "image y is flipped: frame 2, y = 2 px down"
        );
    }

    #[test]
    fn hampel_keeps_noise_below_the_floor() {
        // A coordinate that barely moves: 0.3 mm of jitter, and one 5 mm step of noise.
        let mut x: Vec<f64> = (0..40).map(|k| 0.0003 * ((k * 7) % 3) as f64).collect();
        x[20] = 0.005;
        assert_eq!(hampel(&mut x.clone(), 5, 3.0, 0.002), Vec::<usize>::new());
        assert_eq!(hampel(&mut x, 5, 3.0, 0.0), vec![20]);
        assert!(x[20].is_nan());
    }

    #[test]
    fn hampel_removes_a_spike() {
        let mut x: Vec<f64> = (0..30).map(|k| (k as f64 * 0.2).sin()).collect();
        x[12] += 5.0;
        assert_eq!(hampel(&mut x, 3, 3.0, 0.0), vec![12]);
        assert!(x[12].is_nan());
    }
}
