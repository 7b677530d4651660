//! Named markers over time, as every reader delivers them, and the way from them to a
//! `Trial`: which markers are the wrist, shoulder, hip and ankle, which side, which plane of
//! a 3D recording, and how pixels become metres.

use super::joint_centres::{self as jc, Pelvis, P3, RAB_SHOULDER_SHARE};
use super::marker_sets::{is_sided, recognise, Landmark, MarkerSetDef, MARKER_SETS};
use crate::error::Hint;
use crate::read::Location;
use handstand::analysis::Trial;
use handstand::posture::Posture;
use handstand::statistics::upper_median;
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
    /// The side the file's own confidences choose (handstand keypoints), with the reason;
    /// used when the reader is not told a side.
    pub preferred_side: Option<(Side, String)>,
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

/// The joints of the three-link model, in chain order, then the elbow, which the bent-arm
/// variation reads too (`MarkerOptions::elbow`).
pub const JOINTS: [&str; 5] = ["wrist", "shoulder", "hip", "ankle", "elbow"];

/// The index of the elbow in [`JOINTS`].
pub const ELBOW: usize = 4;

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
    /// Explicit names per joint (wrist, shoulder, hip, ankle, elbow); None: the format's
    /// defaults.
    pub names: [Option<String>; 5],
    /// Whether the elbow is read too (a variation whose chain has it).
    pub elbow: bool,
    pub side: Side,
    pub plane: Plane,
    pub calibration: Calibration,
    /// How the hip centre is estimated from pelvis markers.
    pub hip_method: HipMethod,
    /// The subject's shoulder offset, m: the glenohumeral centre this far below the acromion
    /// marker (None: Rab et al. 2002 from the two acromion markers).
    pub shoulder_offset_m: Option<f64>,
    /// What a static trial of the same marker set measured, used before this trial's own.
    pub static_trial: Option<StaticMeasures>,
}

/// What a static trial (the subject standing still, every marker seen) measures for the
/// joint centres, per side (right, left).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StaticMeasures {
    /// Rab et al.'s shoulder offset, 0.17 x the distance between the acromion markers, m.
    pub shoulder_offset_m: Option<f64>,
    /// Davis's leg length, ASIS to the ankle marker, m.
    pub leg_length_m: [Option<f64>; 2],
    /// What was measured, for the summary.
    pub notes: Vec<String>,
}

/// Measures a static trial of a 3D marker set: the medians over its frames of the distance
/// between the acromion markers and of each side's ASIS-to-ankle distance.
pub fn measure_static(set: &MarkerSet) -> StaticMeasures {
    use Landmark::*;
    let mut m = StaticMeasures::default();
    let (Some(mpu), true) = (set.metres_per_unit, set.three_d) else {
        return m;
    };
    let normalized: Vec<String> = set.names.iter().flatten().map(|n| normalize(n)).collect();
    let Some(def) = recognise(&normalized) else {
        return m;
    };
    let single = |l: Landmark, left: bool| match sided_hits(set, def, l, left).as_slice() {
        [k] => Some(*k),
        _ => None,
    };
    if let (Some(r), Some(l)) = (single(Acromion, false), single(Acromion, true)) {
        let d = median_distance(set, r, l, mpu);
        if d.is_finite() {
            m.shoulder_offset_m = Some(RAB_SHOULDER_SHARE * d);
            m.notes.push(format!(
                "static trial: acromion markers {} and {} {:.0} mm apart, shoulder offset {:.0} mm (Rab et al. 2002)",
                label(set, r),
                label(set, l),
                d * 1000.0,
                RAB_SHOULDER_SHARE * d * 1000.0
            ));
        }
    }
    for (i, left) in [false, true].into_iter().enumerate() {
        let ankle = single(LateralMalleolus, left).or(single(MedialMalleolus, left));
        if let (Some(a), Some(k)) = (single(Asis, left), ankle) {
            let d = median_distance(set, a, k, mpu);
            if d.is_finite() {
                m.leg_length_m[i] = Some(d);
                m.notes.push(format!(
                    "static trial: leg length {:.0} mm ({} to {})",
                    d * 1000.0,
                    label(set, a),
                    label(set, k)
                ));
            }
        }
    }
    m
}

impl Default for MarkerOptions {
    fn default() -> Self {
        MarkerOptions {
            names: Default::default(),
            elbow: false,
            side: Side::Right,
            plane: Plane::Auto,
            calibration: Calibration::FileUnits,
            hip_method: HipMethod::default(),
            shoulder_offset_m: None,
            static_trial: None,
        }
    }
}

/// The name as marker sets compare it: a subject prefix (`Matt:RASI`, `IS070607:LASI`, as
/// Vicon Nexus writes) dropped, then lowercase letters and digits only: `R_Wrist`, `RWrist`,
/// `right wrist` and `Matt:rwrist` compare alike.
pub fn normalize(name: &str) -> String {
    let bare = name.rsplit_once(':').map_or(name, |(_, n)| n);
    bare.chars()
        .filter(|c| c.is_alphanumeric())
        .flat_map(char::to_lowercase)
        .collect()
}

/// Words for each joint alone, for a marker that names no side (a Kinovea export,
/// handstand's own markers.trc).
fn joint_words(joint: usize) -> &'static [&'static str] {
    match joint {
        0 => &["wrist", "handgelenk"],
        1 => &["shoulder", "schulter"],
        2 => &["hip", "hüfte", "huefte"],
        3 => &["ankle", "knöchel", "knoechel"],
        _ => &["elbow", "ellenbogen"],
    }
}

/// Markers whose names (normalized) equal one of `wanted` (normalized).
fn matching(set: &MarkerSet, wanted: &[String]) -> Vec<usize> {
    let wanted: Vec<String> = wanted.iter().map(|w| normalize(w)).collect();
    (0..set.names.len())
        .filter(|&m| set.names[m].iter().any(|n| wanted.contains(&normalize(n))))
        .collect()
}

/// The one marker named by the joint's word alone (`Wrist`, `shoulder`), when the set has no
/// sided marker of that joint's landmarks in any marker set: it is the one side there is,
/// whichever side was asked for.
fn unsided(set: &MarkerSet, joint: usize) -> Option<usize> {
    let sided = MARKER_SETS.iter().any(|def| {
        landmarks_of(joint).iter().any(|&l| {
            [true, false]
                .iter()
                .any(|&left| !sided_hits(set, def, l, left).is_empty())
        })
    });
    let words: Vec<String> = joint_words(joint).iter().map(|w| w.to_string()).collect();
    match (sided, matching(set, &words).as_slice()) {
        (false, [m]) => Some(*m),
        _ => None,
    }
}

/// The landmarks a joint can be found from.
fn landmarks_of(joint: usize) -> &'static [Landmark] {
    use Landmark::*;
    match joint {
        0 => &[WristJoint, WristA, WristB, WristMarker],
        1 => &[ShoulderJoint, Acromion],
        2 => &[HipJoint, Asis, Psis, Trochanter],
        3 => &[AnkleJoint, LateralMalleolus, MedialMalleolus],
        _ => &[ElbowJoint, LateralEpicondyle, MedialEpicondyle],
    }
}

/// The markers that are `landmark` of `def` on one side.
fn sided_hits(set: &MarkerSet, def: &MarkerSetDef, landmark: Landmark, left: bool) -> Vec<usize> {
    let words: Vec<&str> = def.words(landmark).collect();
    (0..set.names.len())
        .filter(|&m| {
            set.names[m].iter().any(|n| {
                let n = normalize(n);
                words.iter().any(|w| is_sided(&n, w, left))
            })
        })
        .collect()
}

/// The markers that are the unsided `landmark` of `def`.
fn unsided_hits(set: &MarkerSet, def: &MarkerSetDef, landmark: Landmark) -> Vec<usize> {
    let words: Vec<&str> = def.unsided_names(landmark).collect();
    (0..set.names.len())
        .filter(|&m| {
            set.names[m]
                .iter()
                .any(|n| words.contains(&normalize(n).as_str()))
        })
        .collect()
}

/// How the hip joint centre is estimated from the pelvis markers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum HipMethod {
    /// Harrington et al. (2007): the default (`joint_centres::harrington_hip`).
    #[default]
    Harrington,
    /// Davis et al. (1991), as Plug-in Gait (`joint_centres::davis_hip`).
    Davis,
}

/// Plug-in Gait's default marker diameter is 14 mm; Davis's regression needs the radius.
pub const DEFAULT_MARKER_RADIUS_M: f64 = 0.007;

/// How one joint of one side is found in the markers.
#[derive(Clone, Debug, PartialEq)]
pub enum JointSource {
    /// One marker (a keypoint or a joint-centre marker, or the best landmark there is).
    Marker(usize),
    /// Halfway between two markers (the wrist bar, the two malleoli).
    Midpoint(usize, usize),
    /// A regression from the pelvis: both ASIS and the posterior markers (averaged).
    Hip {
        method: HipMethod,
        right: bool,
        right_asis: usize,
        left_asis: usize,
        posterior: Vec<usize>,
        /// Davis's leg length, m (ASIS to the ankle marker, median over the frames).
        leg_length_m: f64,
    },
    /// The acromion marker lowered along the trunk (towards the hip centres) by `offset_m`.
    BelowAcromion { acromion: usize, offset_m: f64 },
}

impl JointSource {
    /// The markers it reads, the first being the one a problem is reported at.
    pub fn markers(&self) -> Vec<usize> {
        match self {
            JointSource::Marker(m) => vec![*m],
            JointSource::Midpoint(a, b) => vec![*a, *b],
            JointSource::Hip {
                right,
                right_asis,
                left_asis,
                posterior,
                ..
            } => {
                let (near, far) = if *right {
                    (*right_asis, *left_asis)
                } else {
                    (*left_asis, *right_asis)
                };
                [vec![near, far], posterior.clone()].concat()
            }
            JointSource::BelowAcromion { acromion, .. } => vec![*acromion],
        }
    }

    /// Its position in frame `f`, file units; `hip` is the hip centre of that frame (for
    /// `BelowAcromion`, which lowers the acromion towards it). NaN where a marker it needs is
    /// missing.
    fn point(&self, set: &MarkerSet, f: usize, metres_per_unit: f64, hip: P3) -> P3 {
        let p = |m: usize| set.points[m][f];
        let in_m = |m: usize| p(m).map(|v| v * metres_per_unit);
        let to_units = |q: P3| q.map(|v| v / metres_per_unit);
        match self {
            JointSource::Marker(m) => p(*m),
            JointSource::Midpoint(a, b) => jc::midpoint(p(*a), p(*b)),
            JointSource::Hip {
                method,
                right,
                right_asis,
                left_asis,
                posterior,
                leg_length_m,
            } => {
                let back = posterior
                    .iter()
                    .map(|&m| in_m(m))
                    .reduce(jc::midpoint)
                    .unwrap_or([f64::NAN; 3]);
                let pelvis = Pelvis::from_markers(in_m(*right_asis), in_m(*left_asis), back);
                to_units(match method {
                    HipMethod::Harrington => jc::harrington_hip(&pelvis, *right),
                    HipMethod::Davis => {
                        jc::davis_hip(&pelvis, *leg_length_m, DEFAULT_MARKER_RADIUS_M, *right)
                    }
                })
            }
            JointSource::BelowAcromion { acromion, offset_m } => {
                let down = [0, 1, 2].map(|k| hip[k] - p(*acromion)[k]);
                to_units(jc::shoulder_below_acromion(
                    in_m(*acromion),
                    down,
                    *offset_m,
                ))
            }
        }
    }
}

/// One joint of one side as found: where from, and what to tell the user.
#[derive(Clone, Debug, PartialEq)]
pub struct FoundJoint {
    pub source: JointSource,
    /// How, for the summary: `midpoint of RWRA and RWRB`.
    pub how: String,
    /// What the user should know about its accuracy, if anything.
    pub note: Option<String>,
}

fn label(set: &MarkerSet, m: usize) -> String {
    set.names[m].join(" / ")
}

/// `what` names several markers where a joint needs one.
fn ambiguous(set: &MarkerSet, what: &str, many: &[usize], joint: usize) -> MarkerError {
    MarkerError {
        message: format!(
            "{what} matches {} markers ({}): the {} marker must be named exactly",
            many.len(),
            many.iter()
                .map(|&m| label(set, m))
                .collect::<Vec<_>>()
                .join(", "),
            JOINTS[joint]
        ),
        hint: Some(Hint::MarkerName(joint)),
    }
}

/// The median over the frames of a distance between two markers, metres (NaN frames skipped).
fn median_distance(set: &MarkerSet, a: usize, b: usize, metres_per_unit: f64) -> f64 {
    let d: Vec<f64> = (0..set.time_s.len())
        .map(|f| jc::distance(set.points[a][f], set.points[b][f]) * metres_per_unit)
        .filter(|d| d.is_finite())
        .collect();
    if d.is_empty() {
        f64::NAN
    } else {
        median(d)
    }
}

/// Finds joint `joint` of one side with the landmarks of `def`, by the first method that
/// has its markers (docs/INPUT.md lists the order). Err: a landmark name matches several
/// markers.
fn find_in(
    set: &MarkerSet,
    def: &MarkerSetDef,
    joint: usize,
    left: bool,
    opts: &MarkerOptions,
) -> Result<Option<FoundJoint>, MarkerError> {
    use Landmark::*;
    let one = |l: Landmark, left: bool| -> Result<Option<usize>, MarkerError> {
        match sided_hits(set, def, l, left).as_slice() {
            [] => Ok(None),
            [m] => Ok(Some(*m)),
            many => Err(ambiguous(
                set,
                &format!(
                    "the {} {} of the {} markers",
                    if left { "left" } else { "right" },
                    JOINTS[joint],
                    def.name
                ),
                many,
                joint,
            )),
        }
    };
    let found = |source: JointSource, how: String, note: Option<String>| {
        Ok(Some(FoundJoint { source, how, note }))
    };
    // The midpoint of two markers across a joint, or the one there is, with `alone`'s note.
    let across = |a: Option<usize>,
                  b: Option<usize>,
                  alone: &dyn Fn(&str) -> String|
     -> Result<Option<FoundJoint>, MarkerError> {
        match (a, b) {
            (Some(a), Some(b)) => found(
                JointSource::Midpoint(a, b),
                format!("midpoint of {} and {}", label(set, a), label(set, b)),
                None,
            ),
            (Some(m), None) | (None, Some(m)) => found(
                JointSource::Marker(m),
                label(set, m),
                Some(alone(&label(set, m))),
            ),
            (None, None) => Ok(None),
        }
    };
    let mpu = set.metres_per_unit.filter(|_| set.three_d);
    match joint {
        0 => {
            if let Some(m) = one(WristJoint, left)? {
                return found(JointSource::Marker(m), label(set, m), None);
            }
            let bar = across(one(WristA, left)?, one(WristB, left)?, &|m| {
                format!("wrist: one wrist marker ({m}) taken as the joint centre; with a second one across the wrist their midpoint would be used")
            })?;
            if bar.is_some() {
                return Ok(bar);
            }
            match one(WristMarker, left)? {
                Some(m) => found(JointSource::Marker(m), label(set, m), Some(format!("wrist: the wrist marker {} taken as the joint centre (a skin marker, about half the wrist's thickness from it)", label(set, m)))),
                None => Ok(None),
            }
        }
        1 => {
            if let Some(m) = one(ShoulderJoint, left)? {
                return found(JointSource::Marker(m), label(set, m), None);
            }
            let Some(a) = one(Acromion, left)? else {
                return Ok(None);
            };
            let other = one(Acromion, !left)?;
            let given = opts
                .shoulder_offset_m
                .map(|o| (o, "the given shoulder offset"))
                .or_else(|| {
                    let measured = opts.static_trial.as_ref()?.shoulder_offset_m?;
                    Some((
                        measured,
                        "the static trial's shoulder offset, Rab et al. 2002",
                    ))
                });
            match (given, mpu, other) {
                (Some((offset_m, whose)), Some(_), _) => found(
                    JointSource::BelowAcromion { acromion: a, offset_m },
                    format!("{}, {:.0} mm below it along the trunk ({whose})", label(set, a), offset_m * 1000.0),
                    None,
                ),
                (None, Some(mpu), Some(b)) => {
                    let offset_m = RAB_SHOULDER_SHARE * median_distance(set, a, b, mpu);
                    found(
                        JointSource::BelowAcromion { acromion: a, offset_m },
                        format!("{}, {:.0} mm below it along the trunk: 0.17 x the distance between the acromion markers (Rab, Petuskey and Bagley 2002)", label(set, a), offset_m * 1000.0),
                        None,
                    )
                }
                _ => found(
                    JointSource::Marker(a),
                    label(set, a),
                    Some(format!("shoulder: the acromion marker {} taken as the joint centre; it sits above the glenohumeral centre by about 17 % of the shoulder width (Rab et al. 2002), so the arms read longer and the trunk shorter by that much (a 3D file with both acromion markers, or --shoulder-offset, corrects it)", label(set, a))),
                ),
            }
        }
        2 => {
            if let Some(m) = one(HipJoint, left)? {
                return found(JointSource::Marker(m), label(set, m), None);
            }
            let asis = (one(Asis, false)?, one(Asis, true)?);
            let psis = (one(Psis, false)?, one(Psis, true)?);
            let sacrum = match unsided_hits(set, def, Sacrum).as_slice() {
                [m] => Some(*m),
                _ => None,
            };
            let posterior = match (psis, sacrum) {
                ((Some(r), Some(l)), _) => Some(vec![r, l]),
                (_, Some(s)) => Some(vec![s]),
                _ => None,
            };
            if let (Some(mpu), (Some(ra), Some(la)), Some(posterior)) = (mpu, asis, posterior) {
                let near = if left { la } else { ra };
                let ankle = sided_hits(set, def, LateralMalleolus, left)
                    .first()
                    .or(sided_hits(set, def, MedialMalleolus, left).first())
                    .copied();
                let side = usize::from(left);
                let leg_length_m = match opts
                    .static_trial
                    .as_ref()
                    .and_then(|s| s.leg_length_m[side])
                {
                    Some(measured) => measured,
                    None => ankle.map_or(f64::NAN, |k| median_distance(set, near, k, mpu)),
                };
                let method = match (opts.hip_method, leg_length_m.is_finite()) {
                    (HipMethod::Davis, true) => HipMethod::Davis,
                    _ => HipMethod::Harrington,
                };
                let names = [vec![ra, la], posterior.clone()]
                    .concat()
                    .iter()
                    .map(|&m| label(set, m))
                    .collect::<Vec<_>>()
                    .join(", ");
                let how = match method {
                    HipMethod::Harrington => {
                        format!("Harrington et al. 2007 regression from {names}")
                    }
                    HipMethod::Davis => format!(
                        "Davis et al. 1991 regression from {names}, leg length {:.0} mm",
                        leg_length_m * 1000.0
                    ),
                };
                let note = (opts.hip_method == HipMethod::Davis && method == HipMethod::Harrington)
                    .then(|| "hip: Davis et al. 1991 needs the leg length (an ankle marker on that side); Harrington et al. 2007 used instead".to_string());
                return found(
                    JointSource::Hip {
                        method,
                        right: !left,
                        right_asis: ra,
                        left_asis: la,
                        posterior,
                        leg_length_m,
                    },
                    how,
                    note,
                );
            }
            match one(Trochanter, left)? {
                Some(m) => found(JointSource::Marker(m), label(set, m), Some(format!("hip: the trochanter marker {} taken as the joint centre (no pelvis markers for a regression; the greater trochanter lies a few cm from the centre)", label(set, m)))),
                None => Ok(None),
            }
        }
        ELBOW => {
            if let Some(m) = one(ElbowJoint, left)? {
                return found(JointSource::Marker(m), label(set, m), None);
            }
            across(
                one(LateralEpicondyle, left)?,
                one(MedialEpicondyle, left)?,
                &|m| {
                    format!("elbow: the epicondyle marker {m} taken as the joint centre (the centre lies medial of the lateral epicondyle, across the sagittal plane, which the projection drops)")
                },
            )
        }
        _ => {
            if let Some(m) = one(AnkleJoint, left)? {
                return found(JointSource::Marker(m), label(set, m), None);
            }
            across(
                one(LateralMalleolus, left)?,
                one(MedialMalleolus, left)?,
                &|m| {
                    format!("ankle: the malleolus marker {m} taken as the joint centre (Plug-in Gait puts the centre medial of it by half the ankle width, an offset across the sagittal plane that the projection drops)")
                },
            )
        }
    }
}

/// Finds joint `joint` of one side: in the recognised set first, then in the others.
fn find(
    set: &MarkerSet,
    recognised: Option<&'static MarkerSetDef>,
    joint: usize,
    left: bool,
    opts: &MarkerOptions,
) -> Result<Option<FoundJoint>, MarkerError> {
    let others = MARKER_SETS
        .iter()
        .filter(|d| !recognised.is_some_and(|r| std::ptr::eq(r, *d)));
    for def in recognised.into_iter().chain(others) {
        if let Some(j) = find_in(set, def, joint, left, opts)? {
            return Ok(Some(j));
        }
    }
    Ok(None)
}

/// What `resolve` found: per joint, one source per side used (two for `Side::Mean`), the
/// recognised marker set, and what the user should know.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    pub joints: [Vec<FoundJoint>; 4],
    /// The elbow's sources, when `MarkerOptions::elbow` asks for it (empty otherwise).
    pub elbow: Vec<FoundJoint>,
    /// The name of the recognised marker set.
    pub marker_set: Option<&'static str>,
    pub notes: Vec<String>,
}

/// Which markers stand for each joint, and how each joint centre is found from them.
pub fn resolve(set: &MarkerSet, opts: &MarkerOptions) -> Result<Resolved, MarkerError> {
    let normalized: Vec<String> = set.names.iter().flatten().map(|n| normalize(n)).collect();
    let recognised = recognise(&normalized);
    let explicit = |joint: usize, n: &str| -> Result<FoundJoint, MarkerError> {
        match matching(set, &[n.to_string()]).as_slice() {
            [m] => Ok(FoundJoint {
                source: JointSource::Marker(*m),
                how: label(set, *m),
                note: None,
            }),
            [] => Err(MarkerError {
                message: format!(
                    "no marker matches '{n}' for the {} (markers: {})",
                    JOINTS[joint],
                    marker_list(set)
                ),
                hint: Some(Hint::MarkerName(joint)),
            }),
            many => Err(ambiguous(set, &format!("'{n}'"), many, joint)),
        }
    };
    let sides: &[bool] = match opts.side {
        Side::Right => &[false],
        Side::Left => &[true],
        Side::Mean => &[true, false],
    };
    let wanted = if opts.elbow { JOINTS.len() } else { 4 };
    let mut joints: Vec<Vec<FoundJoint>> = vec![Vec::new(); wanted];
    let mut notes = Vec::new();
    let mut missing: Vec<String> = Vec::new();
    for (j, slot) in joints.iter_mut().enumerate() {
        if let Some(n) = &opts.names[j] {
            *slot = vec![explicit(j, n)?];
            continue;
        }
        if let Some(m) = unsided(set, j) {
            notes.push(format!(
                "{}: marker '{}' names no side; taken as the one side there is",
                JOINTS[j], set.names[m][0]
            ));
            *slot = vec![FoundJoint {
                source: JointSource::Marker(m),
                how: label(set, m),
                note: None,
            }];
            continue;
        }
        for &left in sides {
            match find(set, recognised, j, left, opts)? {
                Some(found) => slot.push(found),
                None => missing.push(format!(
                    "{} {}",
                    if left { "left" } else { "right" },
                    JOINTS[j]
                )),
            }
        }
    }
    if let Some(first) = (0..wanted).find(|&j| {
        joints[j].len() < sides.len() && opts.names[j].is_none() && unsided(set, j).is_none()
    }) {
        let e_g = |left: bool| -> String {
            let s = if left { "L" } else { "R" };
            match first {
                ELBOW => format!("{s}Elbow, or a marker set's {s}ELB (lateral epicondyle)"),
                _ => format!("{s}Wrist, {s}Shoulder, {s}Hip, {s}Ankle, or a marker set's {s}WRA + {s}WRB, {s}SHO, RASI + LASI + SACR, {s}ANK"),
            }
        };
        return Err(MarkerError {
            message: format!(
                "no marker matches the {}{} (e.g. {}; docs/INPUT.md lists the marker sets) (markers: {})",
                missing.join(", "),
                recognised.map_or(String::new(), |d| format!(" in the {} markers", d.name)),
                e_g(sides[0]),
                marker_list(set)
            ),
            hint: Some(Hint::MarkerName(first)),
        });
    }
    if let Some(def) = recognised {
        notes.insert(0, format!("marker set: {} ({})", def.name, def.source));
    }
    notes.extend(joints.iter().flatten().filter_map(|f| f.note.clone()));
    let elbow = if opts.elbow {
        joints.pop().expect("the elbow was wanted")
    } else {
        Vec::new()
    };
    Ok(Resolved {
        joints: joints.try_into().expect("four joints"),
        elbow,
        marker_set: recognised.map(|d| d.name),
        notes,
    })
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
    /// The elbow of every frame, m, as the joints are (when `MarkerOptions::elbow` asked),
    /// with its markers as `markers` names them and their indices.
    pub elbow: Option<Vec<Vec2>>,
    pub elbow_marker: Option<String>,
    pub elbow_indices: Vec<usize>,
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

/// The upper median of the finite values; NaN when there are none.
fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    upper_median(v).unwrap_or(f64::NAN)
}

/// Builds the trial: the chosen markers (averaged for `Side::Mean`), projected on the plane,
/// y flipped for image coordinates, scaled to metres. Missing samples stay NaN, for the gap
/// filler.
pub fn to_trial(set: &MarkerSet, opts: &MarkerOptions) -> Result<(Trial, Conversion), MarkerError> {
    let resolved = resolve(set, opts)?;
    let frames = set.time_s.len();
    // The regressions work in metres; a file without a unit has no 3D regression sources.
    let mpu = set.metres_per_unit.unwrap_or(1.0);
    // The mean over the sides used (one, or two for `Side::Mean`), without allocating: a
    // file may have hundreds of thousands of frames.
    let at_sources = |sources: &[FoundJoint], f: usize, hip: P3| -> P3 {
        let n = sources.len() as f64;
        sources.iter().fold([0.0; 3], |acc, found| {
            let p = found.source.point(set, f, mpu, hip);
            [0, 1, 2].map(|k| acc[k] + p[k] / n)
        })
    };
    let at = |j: usize, f: usize, hip: P3| at_sources(&resolved.joints[j], f, hip);
    // The hips first: the shoulder centre is found towards them.
    let hips: Vec<P3> = (0..frames).map(|f| at(2, f, [f64::NAN; 3])).collect();
    let joint_xyz: Vec<Vec<P3>> = (0..4)
        .map(|j| match j {
            2 => hips.clone(),
            _ => (0..frames).map(|f| at(j, f, hips[f])).collect(),
        })
        .collect();
    let mut notes = resolved.notes.clone();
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
    let elbow = (!resolved.elbow.is_empty()).then(|| {
        (0..frames)
            .map(|f| {
                let p = at_sources(&resolved.elbow, f, hips[f]);
                Vec2::new(p[h], flip * p[v]) * metres_per_unit
            })
            .collect()
    });
    let how = |found: &[FoundJoint]| {
        found
            .iter()
            .map(|f| f.how.clone())
            .collect::<Vec<_>>()
            .join(" + ")
    };
    let markers = resolved.joints.clone().map(|found| how(&found));
    let indices = resolved
        .joints
        .clone()
        .map(|found| found.iter().flat_map(|f| f.source.markers()).collect());
    Ok((
        Trial {
            time_s: set.time_s.clone(),
            postures,
        },
        Conversion {
            markers,
            indices,
            plane: plane_name,
            metres_per_unit,
            notes,
            elbow_marker: elbow.as_ref().map(|_| how(&resolved.elbow)),
            elbow_indices: resolved
                .elbow
                .iter()
                .flat_map(|f| f.source.markers())
                .collect(),
            elbow,
        },
    ))
}

/// Pairs of markers that are one landmark on the two sides (`RWrist`/`LWrist`,
/// `right_knee`/`left_knee`): (right, left).
fn side_pairs(set: &MarkerSet) -> Vec<(usize, usize)> {
    let names: Vec<String> = set.names.iter().map(|n| normalize(&n[0])).collect();
    let mut pairs = Vec::new();
    for (r, n) in names.iter().enumerate() {
        for (right, left) in [("r", "l"), ("right", "left")] {
            let partner = n
                .strip_prefix(right)
                .map(|w| format!("{left}{w}"))
                .or_else(|| n.strip_suffix(right).map(|w| format!("{w}{left}")));
            if let Some(l) = partner.and_then(|p| names.iter().position(|m| *m == p)) {
                if !pairs.iter().any(|&(a, _)| a == r) {
                    pairs.push((r, l));
                }
            }
        }
    }
    pairs
}

fn finite(p: P3) -> bool {
    p.iter().all(|v| v.is_finite())
}

/// Pose tools swap a person's left and right limbs for a few frames, most often when the body
/// is side-on or upside down (a known OpenPose and AlphaPose failure). For each left/right
/// pair, every frame either keeps the tool's labels or exchanges them, and the labelling
/// chosen is the one whose motion is smoothest over the whole trial (a Viterbi search):
/// the cost of a labelling is the sum, over frames and over the two markers, of the distance
/// from where the marker is to where its previous two positions predict it (constant
/// velocity, scaled by the time steps), plus a penalty of 3 times the typical such distance
/// (the median, as labelled) for every change between keeping and exchanging.
///
/// A prediction rather than the previous position, because limbs really do cross (the
/// ankles in every stride seen from the side): a crossing continues the motion, a swap
/// jumps. The whole path rather than frame by frame, because a swap missed at one end of a
/// run would otherwise be carried into every frame after it. Exchanging every frame costs the
/// same as exchanging none, so of the two the labelling that keeps the tool's labels in most
/// frames is taken. Returns a note per repaired pair, naming its frames.
pub fn repair_side_swaps(set: &mut MarkerSet) -> Vec<String> {
    let frames = set.time_s.len();
    let mut notes = Vec::new();
    for (r, l) in side_pairs(set) {
        let seen: Vec<usize> = (0..frames)
            .filter(|&f| finite(set.points[r][f]) && finite(set.points[l][f]))
            .collect();
        let exchanged = smoothest_labelling(set, r, l, &seen);
        let repaired: Vec<usize> = seen
            .iter()
            .zip(&exchanged)
            .filter(|&(_, &x)| x)
            .map(|(&f, _)| f)
            .collect();
        for &f in &repaired {
            let (a, b) = (set.points[r][f], set.points[l][f]);
            set.points[r][f] = b;
            set.points[l][f] = a;
        }
        if !repaired.is_empty() {
            let at = |f: usize| {
                set.locations
                    .get(f)
                    .map_or_else(|| format!("frame {f}"), |l| l.to_string())
            };
            let mut runs: Vec<String> = Vec::new();
            let mut start = 0;
            for k in 1..=repaired.len() {
                if k == repaired.len() || repaired[k] != repaired[k - 1] + 1 {
                    runs.push(match k - start {
                        1 => at(repaired[start]),
                        _ => format!("{} to {}", at(repaired[start]), at(repaired[k - 1])),
                    });
                    start = k;
                }
            }
            notes.push(format!(
                "{} / {}: left and right swapped back in {} frame(s) ({}), where the pose tool had exchanged them",
                set.names[r][0],
                set.names[l][0],
                repaired.len(),
                runs.join(", ")
            ));
        }
    }
    notes
}

/// For the frames `seen` (both markers of the pair present), whether each is to be
/// exchanged: the labelling of least cost described at [`repair_side_swaps`]. The search's
/// state is the labelling of the last two frames, since the prediction uses both.
fn smoothest_labelling(set: &MarkerSet, r: usize, l: usize, seen: &[usize]) -> Vec<bool> {
    let m = seen.len();
    if m < 3 {
        return vec![false; m];
    }
    let time = |f: usize| set.time_s.get(f).copied().unwrap_or(f as f64);
    let at = |k: usize, exchanged: bool| {
        let (a, b) = (set.points[r][seen[k]], set.points[l][seen[k]]);
        if exchanged {
            (b, a)
        } else {
            (a, b)
        }
    };
    // Distance of frame k's two markers from where frames k-2 and k-1 predict them.
    let miss = |k: usize, x0: bool, x1: bool, x2: bool| {
        let (t0, t1, t2) = (time(seen[k - 2]), time(seen[k - 1]), time(seen[k]));
        let ratio = if t1 > t0 && t2 > t1 {
            (t2 - t1) / (t1 - t0)
        } else {
            1.0
        };
        let ((r0, l0), (r1, l1), (r2, l2)) = (at(k - 2, x0), at(k - 1, x1), at(k, x2));
        let predicted =
            |p0: P3, p1: P3| -> P3 { std::array::from_fn(|i| p1[i] + (p1[i] - p0[i]) * ratio) };
        jc::distance(r2, predicted(r0, r1)) + jc::distance(l2, predicted(l0, l1))
    };
    let typical = median((2..m).map(|k| miss(k, false, false, false)).collect());
    let width = median(
        (0..m)
            .map(|k| jc::distance(at(k, false).0, at(k, false).1))
            .collect(),
    );
    // Positive, so that where the two markers coincide nothing is exchanged for nothing.
    let change = (3.0 * typical).max(1e-9 * width).max(f64::MIN_POSITIVE);
    let state = |x1: bool, x2: bool| usize::from(x1) * 2 + usize::from(x2);
    // cost[state(x_{k-1}, x_k)], and for each frame the best x_{k-2} before each state.
    let mut cost: [f64; 4] =
        std::array::from_fn(|s| if (s >> 1) != (s & 1) { change } else { 0.0 });
    let mut came_from: Vec<[bool; 4]> = vec![[false; 4]; m];
    for k in 2..m {
        let mut next = [f64::INFINITY; 4];
        for s in 0..4 {
            let (x1, x2) = (s >> 1 == 1, s & 1 == 1);
            let step = if x1 != x2 { change } else { 0.0 };
            for x0 in [false, true] {
                let c = cost[state(x0, x1)] + miss(k, x0, x1, x2) + step;
                if c < next[s] {
                    next[s] = c;
                    came_from[k][s] = x0;
                }
            }
        }
        cost = next;
    }
    let mut best = 0;
    for s in 1..4 {
        if cost[s] < cost[best] {
            best = s;
        }
    }
    let mut exchanged = vec![false; m];
    let (mut x1, mut x2) = (best >> 1 == 1, best & 1 == 1);
    exchanged[m - 1] = x2;
    exchanged[m - 2] = x1;
    for k in (2..m).rev() {
        let x0 = came_from[k][state(x1, x2)];
        exchanged[k - 2] = x0;
        (x1, x2) = (x0, x1);
    }
    if 2 * exchanged.iter().filter(|&&x| x).count() > m {
        exchanged.iter_mut().for_each(|x| *x = !*x);
    }
    exchanged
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

    /// The markers each joint was found from.
    fn markers_of(r: Resolved) -> [Vec<usize>; 4] {
        r.joints
            .map(|found| found.iter().flat_map(|f| f.source.markers()).collect())
    }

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
    fn the_elbow_of_every_marker_set() {
        let elbow = MarkerOptions {
            elbow: true,
            ..Default::default()
        };
        // (names, the elbow's markers, a note on its accuracy expected)
        for (names, want, noted) in [
            (
                vec!["RWrist", "RElbow", "RShoulder", "RHip", "RAnkle"],
                vec![1],
                false,
            ),
            (
                vec![
                    "right_wrist",
                    "right_shoulder",
                    "right_elbow",
                    "right_hip",
                    "right_ankle",
                ],
                vec![2],
                false,
            ),
            (
                vec!["RWRA", "RWRB", "RELB", "RSHO", "RGTR", "RANK"],
                vec![2],
                true,
            ),
            (
                vec!["RWrist", "RShoulder", "RHip", "RAnkle", "RHME", "RHLE"],
                vec![5, 4],
                false,
            ),
            (
                vec!["RWrist", "RShoulder", "RHip", "RAnkle", "r_lelbow_study"],
                vec![4],
                true,
            ),
        ] {
            let mut all = names.clone();
            all.extend(["LElbow", "LWrist"]);
            let r = resolve(&set(&all), &elbow).unwrap_or_else(|e| panic!("{names:?}: {e:?}"));
            let got: Vec<usize> = r.elbow.iter().flat_map(|f| f.source.markers()).collect();
            assert_eq!(got, want, "{names:?}");
            assert_eq!(
                r.notes
                    .iter()
                    .any(|n| n.starts_with("elbow: the epicondyle marker")),
                noted,
                "{names:?}: {:?}",
                r.notes
            );
        }
        // A Kinovea export names no side: the one elbow there is.
        let unsided = set(&["Wrist", "Shoulder", "Hip", "Ankle", "Elbow"]);
        let r = resolve(&unsided, &elbow).unwrap();
        assert_eq!(r.elbow[0].source.markers(), vec![4]);
        // Not asked for, the elbow is not looked for; asked for and absent, it is an error
        // that names the markers there are and the option that would help.
        let s = set(&["RWrist", "RShoulder", "RHip", "RAnkle"]);
        assert!(resolve(&s, &MarkerOptions::default())
            .unwrap()
            .elbow
            .is_empty());
        let e = resolve(&s, &elbow).unwrap_err();
        assert!(e.message.starts_with("no marker matches the right elbow in the OpenPose BODY_25 / COCO / HALPE_26 keypoints markers (e.g. RElbow, or a marker set's RELB (lateral epicondyle);"), "{}", e.message);
        assert_eq!(e.hint, Some(Hint::MarkerName(ELBOW)));
        // Both sides: the midpoint of the two elbows.
        let both = set(&[
            "RWrist",
            "LWrist",
            "RShoulder",
            "LShoulder",
            "RHip",
            "LHip",
            "RAnkle",
            "LAnkle",
            "RElbow",
            "LElbow",
        ]);
        let r = resolve(
            &both,
            &MarkerOptions {
                side: Side::Mean,
                ..elbow.clone()
            },
        )
        .unwrap();
        assert_eq!(r.elbow.len(), 2);
        let (t, c) = to_trial(
            &both,
            &MarkerOptions {
                side: Side::Mean,
                plane: Plane::Xy,
                ..elbow
            },
        )
        .unwrap();
        let e = c.elbow.unwrap();
        assert_eq!(e.len(), t.time_s.len());
        // Markers 8 and 9 are at x = 8 and 9 mm (`set`): their mean, in metres.
        assert!(
            (e[1].x - 0.0085).abs() < 1e-12 && (e[1].y - 0.001).abs() < 1e-12,
            "{:?}",
            e[1]
        );
        assert_eq!(c.elbow_marker.as_deref(), Some("LElbow + RElbow"));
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
            let r = markers_of(resolve(&set(&all), &MarkerOptions::default()).unwrap());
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
        let r = markers_of(
            resolve(
                &s,
                &MarkerOptions {
                    side: Side::Mean,
                    ..Default::default()
                },
            )
            .unwrap(),
        );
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
        assert_eq!(markers_of(resolve(&s, &o).unwrap())[3], vec![6]);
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
                markers_of(resolve(&s, &o).unwrap()),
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
    fn limbs_swapped_by_the_pose_tool_are_swapped_back() {
        // Right and left wrists 40 units apart, moving 1 unit a frame; frames 5-7 swapped.
        let mut s = set(&["RWrist", "LWrist", "Nose"]);
        let frames = 12;
        s.time_s = (0..frames).map(|k| k as f64).collect();
        s.points = vec![
            (0..frames).map(|f| [f as f64, 0.0, 0.0]).collect(),
            (0..frames).map(|f| [f as f64, 40.0, 0.0]).collect(),
            (0..frames).map(|_| [0.0, 100.0, 0.0]).collect(),
        ];
        let truth = s.points.clone();
        for f in 5..8 {
            let (a, b) = (s.points[0][f], s.points[1][f]);
            s.points[0][f] = b;
            s.points[1][f] = a;
        }
        s.points[0][10] = [f64::NAN; 3];
        let mut expected = truth.clone();
        expected[0][10] = [f64::NAN; 3];
        let notes = repair_side_swaps(&mut s);
        // Debug text, since NaN is not equal to itself.
        assert_eq!(format!("{:?}", s.points), format!("{expected:?}"));
        assert_eq!(
            notes,
            ["RWrist / LWrist: left and right swapped back in 3 frame(s) (frame 5 to frame 7), where the pose tool had exchanged them"]
        );
        // One marker's outlier is not a swap.
        let mut o = s.clone();
        o.points[0][3] = [3.0, 35.0, 0.0];
        assert!(repair_side_swaps(&mut o).is_empty());
    }

    fn exchange(s: &mut MarkerSet, f: usize) {
        let (a, b) = (s.points[0][f], s.points[1][f]);
        s.points[0][f] = b;
        s.points[1][f] = a;
    }

    /// A pair of markers `apart` units apart moving along x at `speed` units a frame with a
    /// sinusoidal sway, a deterministic jitter of `noise` units, and the frames `swapped`
    /// exchanged; returns the set and the truth.
    fn swinging_pair(
        frames: usize,
        speed: f64,
        apart: f64,
        noise: f64,
        swapped: std::ops::Range<usize>,
    ) -> (MarkerSet, Vec<Vec<P3>>) {
        let mut s = set(&["RHip", "LHip"]);
        s.time_s = (0..frames).map(|k| k as f64 / 30.0).collect();
        let jitter = |f: usize, i: usize| noise * ((f * 7 + i * 13) % 11) as f64 / 5.0 - noise;
        let path = |f: usize, dy: f64, i: usize| {
            let x = speed * f as f64 + 20.0 * (f as f64 / 9.0).sin();
            [x + jitter(f, i), dy + jitter(f, i + 1), 0.0]
        };
        s.points = vec![
            (0..frames).map(|f| path(f, 0.0, 0)).collect(),
            (0..frames).map(|f| path(f, apart, 2)).collect(),
        ];
        let truth = s.points.clone();
        for f in swapped {
            exchange(&mut s, f);
        }
        (s, truth)
    }

    #[test]
    fn a_swap_is_found_when_the_body_moves_half_the_pair_apart_a_frame() {
        // Hips 30 units apart, moving 15 a frame with noise of 1.5: comparing each frame
        // with the one before misses the swap's end, then swaps the rest of the trial.
        let (mut s, truth) = swinging_pair(200, 15.0, 30.0, 1.5, 60..65);
        let notes = repair_side_swaps(&mut s);
        assert_eq!(s.points, truth);
        assert_eq!(
            notes,
            ["RHip / LHip: left and right swapped back in 5 frame(s) (frame 60 to frame 64), where the pose tool had exchanged them"]
        );
        // Two runs, one of a single frame, and one at the very start.
        let (mut s, truth) = swinging_pair(120, 4.0, 25.0, 1.0, 0..3);
        for f in [50, 80, 81] {
            exchange(&mut s, f);
        }
        assert_eq!(
            repair_side_swaps(&mut s),
            ["RHip / LHip: left and right swapped back in 6 frame(s) (frame 0 to frame 2, frame 50, frame 80 to frame 81), where the pose tool had exchanged them"]
        );
        assert_eq!(s.points, truth);
    }

    #[test]
    fn limbs_that_cross_are_not_a_swap() {
        // Ankles seen from the side pass each other every stride, 12 units a frame near
        // the crossing, 5 units of separation at most: nothing is exchanged.
        let mut s = set(&["RAnkle", "LAnkle"]);
        let frames = 90;
        s.time_s = (0..frames).map(|k| k as f64 / 30.0).collect();
        let ankle = |f: usize, phase: f64| {
            let t = f as f64 / 30.0;
            [
                5.0 * 30.0 * t + 60.0 * (std::f64::consts::TAU * t + phase).sin(),
                5.0,
                0.0,
            ]
        };
        s.points = vec![
            (0..frames).map(|f| ankle(f, 0.0)).collect(),
            (0..frames)
                .map(|f| ankle(f, std::f64::consts::PI))
                .collect(),
        ];
        let original = s.points.clone();
        assert!(repair_side_swaps(&mut s).is_empty());
        assert_eq!(s.points, original);
        // Noise alone on two nearly coincident markers is no swap either.
        let (mut s, truth) = swinging_pair(100, 3.0, 0.5, 1.0, 0..0);
        assert!(repair_side_swaps(&mut s).is_empty());
        assert_eq!(s.points, truth);
    }

    #[test]
    fn a_sacral_marker_stands_for_both_psis() {
        let s = set(&[
            "RWRA", "RWRB", "RSHO", "LSHO", "RASI", "LASI", "SACR", "RANK",
        ]);
        let r = resolve(&s, &MarkerOptions::default()).unwrap();
        assert_eq!(r.marker_set, Some("Plug-in Gait full body"));
        match &r.joints[2][0].source {
            JointSource::Hip {
                method,
                right,
                right_asis,
                left_asis,
                posterior,
                ..
            } => assert_eq!(
                (*method, *right, *right_asis, *left_asis, posterior.clone()),
                (HipMethod::Harrington, true, 4, 5, vec![6])
            ),
            other => panic!("{other:?}"),
        }
        assert_eq!(
            r.joints[2][0].how,
            "Harrington et al. 2007 regression from RASI, LASI, SACR"
        );
        // Without a posterior marker there is no pelvis frame, and no hip.
        let s = set(&["RWRA", "RWRB", "RSHO", "LSHO", "RASI", "LASI", "RANK"]);
        assert_eq!(
            resolve(&s, &MarkerOptions::default()).unwrap_err().hint,
            Some(Hint::MarkerName(2))
        );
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
