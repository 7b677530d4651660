//! The whole analysis of one press: coordinates in; filtered kinematics, joint loads,
//! balance, normalization and phases out. The same path serves digitized and simulated
//! presses.

use crate::balance::{balance_wrist_angle_for_posture, percent_of_planche, planche_torque_nm};
use crate::center_of_mass::{center_of_mass, center_of_mass_angle};
use crate::clock::{regularize, resample_uniform, Clock};
use crate::differentiation::abs_integral;
use crate::filter::{residual_analysis, zero_lag_low_pass, FilterError};
use crate::inverse_dynamics::{inverse_dynamics, JointLoads};
use crate::inverse_dynamics::{SHOULDER, WRIST};
use crate::kinematics::{kinematics, Kinematics};
use crate::phases::{detect_phases, timing, PhaseError, PhaseEvents, PhaseOptions, Phases, Timing};
use crate::plausibility::{
    check_link_lengths, compare_lengths, ImplausibleLengths, LengthAgreement,
};
use crate::posture::{hip_angle, shift_into, shoulder_angle, Posture, JOINT_NAMES};
use crate::segments::{BodyModel, LinkId, SegmentError, Subject};
use crate::statistics::median;
use crate::vec2::Vec2;
use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;

/// A digitized (or simulated) press: one posture per frame, in metres, times in seconds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trial {
    pub time_s: Vec<f64>,
    pub postures: Vec<Posture>,
}

/// The eight coordinate names, in the order `Trial::coordinate` numbers them.
pub const COORDINATE_NAMES: [&str; 8] = [
    "wrist_x",
    "wrist_y",
    "shoulder_x",
    "shoulder_y",
    "hip_x",
    "hip_y",
    "ankle_x",
    "ankle_y",
];

impl Trial {
    /// Coordinate `c` (0..8, see `COORDINATE_NAMES`) of every frame.
    pub fn coordinate(&self, c: usize) -> Vec<f64> {
        self.postures
            .iter()
            .map(|p| {
                let j = p.joints()[c / 2];
                if c.is_multiple_of(2) {
                    j.x
                } else {
                    j.y
                }
            })
            .collect()
    }

    /// Replaces coordinate `c` of every frame.
    pub fn set_coordinate(&mut self, c: usize, values: &[f64]) {
        for (p, &v) in self.postures.iter_mut().zip(values) {
            let mut j = p.joints();
            if c.is_multiple_of(2) {
                j[c / 2].x = v
            } else {
                j[c / 2].y = v
            }
            *p = Posture::from_joints(j);
        }
    }

    /// The trial resampled onto a uniform clock of as many frames, from its first time to
    /// its last, every coordinate by a natural cubic spline (`clock::resample_uniform`): the
    /// one treatment of an irregular clock, by the readers and by `analyze` alike.
    pub fn resampled_uniformly(&self) -> Trial {
        let series: Vec<Vec<f64>> = (0..8).map(|c| self.coordinate(c)).collect();
        let (time_s, resampled) = resample_uniform(&self.time_s, &series);
        let mut out = Trial {
            time_s,
            postures: self.postures.clone(),
        };
        for (c, x) in resampled.iter().enumerate() {
            out.set_coordinate(c, x);
        }
        out
    }
}

/// How to low-pass the coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CutoffChoice {
    /// No filtering: derivatives straight from the input.
    None,
    /// Winter's zero-lag Butterworth at this cutoff, Hz, for every coordinate.
    Hz(f64),
    /// A cutoff per coordinate by Winter's residual analysis.
    Auto,
}

/// The cutoffs actually applied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CutoffUsed {
    None,
    Hz(f64),
    /// One per coordinate, in `COORDINATE_NAMES` order.
    PerCoordinate([f64; 8]),
}

/// Which way the gymnast faces in the data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Facing {
    /// Decide from the data: the hip flexes forward only, so the side of the legs in the
    /// most flexed frame tells the facing, when the hip is flexed enough (`FACING_EVIDENCE_DEG`);
    /// with less evidence the data are taken as given.
    Auto,
    PositiveX,
    NegativeX,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalysisOptions {
    pub cutoff: CutoffChoice,
    pub facing: Facing,
    pub phases: PhaseOptions,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        AnalysisOptions {
            cutoff: CutoffChoice::Hz(2.0),
            facing: Facing::Auto,
            phases: PhaseOptions::default(),
        }
    }
}

/// Fewest frames an analysis accepts: enough for a second difference without filtering,
/// and for the filter's reflection padding to be meaningful with it.
pub const MIN_FRAMES: usize = 3;
pub const MIN_FRAMES_FILTERED: usize = 10;

/// Why a trial cannot be analysed. Frames are numbered from 0.
#[derive(Clone, Debug, PartialEq)]
pub enum AnalysisError {
    /// A trial built by hand with a different number of times and postures.
    LengthMismatch {
        times: usize,
        postures: usize,
    },
    TooFewFrames {
        frames: usize,
        needed: usize,
    },
    TimeNotIncreasing {
        frame: usize,
    },
    NotFinite {
        frame: usize,
        coordinate: &'static str,
    },
    ZeroLengthLink {
        link: LinkId,
        frame: usize,
    },
    /// A link of a variation's chain (`variation::Variation::link_names`) of zero length.
    ZeroChainLink {
        link: &'static str,
        frame: usize,
    },
    /// The digitized lengths are not a human body's (a wrong unit or scale).
    Implausible(ImplausibleLengths),
    /// A subject's given link length contradicts the digitized one (beyond the ratio
    /// `plausibility::SUBJECT_LENGTH_ERROR_RATIO`).
    SubjectLength {
        link: LinkId,
        given_m: f64,
        digitized_m: f64,
    },
    Segment(SegmentError),
    /// The subject's table has no rows for the variation's chain.
    Partition(crate::segments::PartitionError),
    Chain(crate::chain::ChainError),
    Filter {
        coordinate: &'static str,
        error: FilterError,
    },
    Phase(PhaseError),
}

impl fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnalysisError::LengthMismatch { times, postures } => {
                write!(f, "the trial has {times} times but {postures} postures")
            }
            AnalysisError::TooFewFrames { frames, needed } => write!(
                f,
                "{frames} frames are too few: at least {needed} are needed"
            ),
            AnalysisError::TimeNotIncreasing { frame } => {
                write!(f, "time does not increase strictly at frame {frame}")
            }
            AnalysisError::NotFinite { frame, coordinate } => {
                write!(f, "{coordinate} is not a finite number at frame {frame}")
            }
            AnalysisError::ZeroLengthLink { link, frame } => {
                let ends = match link {
                    LinkId::Arms => "wrist and shoulder",
                    LinkId::Trunk => "shoulder and hip",
                    LinkId::Legs => "hip and ankle",
                };
                write!(
                    f,
                    "the {} link has zero length at frame {frame}: {ends} coincide",
                    link.key()
                )
            }
            AnalysisError::Implausible(e) => write!(f, "{e}"),
            AnalysisError::SubjectLength {
                link,
                given_m,
                digitized_m,
            } => write!(
                f,
                "key '{}.length_m': the subject's {} link is {given_m:.3} m but the trial's is {digitized_m:.3} m, {:.2} times that: a different body, or the trial's scale is wrong",
                link.key(),
                link.key(),
                given_m / digitized_m
            ),
            AnalysisError::ZeroChainLink { link, frame } => {
                write!(f, "the {link} link has zero length at frame {frame}")
            }
            AnalysisError::Segment(e) => write!(f, "{e}"),
            AnalysisError::Partition(e) => write!(f, "{e}"),
            AnalysisError::Chain(e) => write!(f, "{e}"),
            AnalysisError::Filter { coordinate, error } => {
                write!(f, "cannot filter {coordinate}: {error}")
            }
            AnalysisError::Phase(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for AnalysisError {}

/// Everything computed for one frame. Angles in radians, continuous through the trial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub time_s: f64,
    /// Filtered joint centres (mirrored if the trial was).
    pub posture: Posture,
    pub theta_rad: [f64; 3],
    pub omega_rad_s: [f64; 3],
    pub alpha_rad_s2: [f64; 3],
    pub shoulder_angle_rad: f64,
    pub hip_angle_rad: f64,
    /// Whole-body CM relative to the wrist, m.
    pub cm: Vec2,
    pub cm_angle_rad: f64,
    /// At wrist, shoulder, hip.
    pub loads: JointLoads,
    pub shoulder_pct_planche: f64,
    /// The wrist angle that would put the CM above the wrist (`None` if the CM is on it).
    pub balance_theta1_rad: Option<f64>,
}

/// The result of `analyze`.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    pub frames: Vec<Frame>,
    pub model: BodyModel,
    pub table_name: String,
    pub sample_rate_hz: f64,
    pub cutoff: CutoffUsed,
    pub mirrored: bool,
    /// How the facing was decided, and on what evidence.
    pub facing_note: String,
    pub planche_torque_nm: f64,
    /// The phase events found; any may be missing (see `PhaseEvents::not_found`).
    pub phases: PhaseEvents,
    /// Table 2; entries that need a missing event are `None`.
    pub timing: Timing,
    /// Median digitized link lengths, m (what the model uses unless the subject overrides).
    pub measured_lengths_m: [f64; 3],
    pub warnings: Vec<String>,
    /// What the hands were on (the paper's parallel bars unless `on_apparatus` says else).
    pub apparatus: crate::apparatus::Apparatus,
}

/// Joint angles and CM position at one phase event (a column of the paper's Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhasePosture {
    pub wrist_angle_rad: f64,
    pub shoulder_angle_rad: f64,
    pub hip_angle_rad: f64,
    pub cm_angle_rad: f64,
}

impl PhasePosture {
    /// Table 1's rows for this event: (the paper's name, value in rad).
    pub fn rows(&self) -> [(&'static str, f64); 4] {
        [
            ("Wrist JA", self.wrist_angle_rad),
            ("Shoulder JA", self.shoulder_angle_rad),
            ("Hip JA", self.hip_angle_rad),
            ("CM position", self.cm_angle_rad),
        ]
    }
}

/// A quantity read off one frame, for building series and tables.
pub type FrameValue = fn(&Frame) -> f64;

/// The largest normalized shoulder torque between IP and FP.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShoulderPeak {
    pub frame: usize,
    pub pct_planche: f64,
    pub shoulder_angle_rad: f64,
}

impl Analysis {
    pub fn phase_posture(&self, frame: usize) -> PhasePosture {
        let f = &self.frames[frame];
        PhasePosture {
            wrist_angle_rad: f.theta_rad[0],
            shoulder_angle_rad: f.shoulder_angle_rad,
            hip_angle_rad: f.hip_angle_rad,
            cm_angle_rad: f.cm_angle_rad,
        }
    }

    /// The phase events with their names: IP, GHJF, FP (None where not found).
    pub fn phase_frames(&self) -> [(&'static str, Option<usize>); 3] {
        self.phases.named()
    }

    /// All three phase events, when the trial holds a whole press.
    pub fn press_phases(&self) -> Option<Phases> {
        self.phases.complete()
    }

    /// The frames the press measures are taken over: IP to FP, or from the first frame where
    /// IP was not found and to the last where FP was not.
    pub fn movement_range(&self) -> (usize, usize) {
        self.phases.movement_range(self.frames.len())
    }

    fn movement(&self) -> &[Frame] {
        let (a, b) = self.movement_range();
        &self.frames[a..=b]
    }

    /// The frame of largest |normalized shoulder torque| from IP to FP (see
    /// `movement_range`), with its signed value.
    pub fn shoulder_peak(&self) -> ShoulderPeak {
        let start = self.movement_range().0;
        let (k, f) =
            self.movement()
                .iter()
                .enumerate()
                .fold((0, &self.frames[start]), |best, (k, f)| {
                    if f.shoulder_pct_planche.abs() > best.1.shoulder_pct_planche.abs() {
                        (k, f)
                    } else {
                        best
                    }
                });
        ShoulderPeak {
            frame: start + k,
            pct_planche: f.shoulder_pct_planche,
            shoulder_angle_rad: f.shoulder_angle_rad,
        }
    }

    /// The frame of the largest bar (wrist) force magnitude over the whole trial, and that
    /// magnitude in N.
    pub fn peak_bar_force(&self) -> (usize, f64) {
        self.frames
            .iter()
            .enumerate()
            .map(|(k, f)| (k, f.loads[WRIST].force_n.norm()))
            .fold((0, 0.0), |best, x| if x.1 > best.1 { x } else { best })
    }

    /// Largest |horizontal CM offset from the wrist| from IP to FP (see `movement_range`), m.
    pub fn max_cm_horizontal_m(&self) -> f64 {
        self.movement()
            .iter()
            .map(|f| f.cm.x.abs())
            .fold(0.0, f64::max)
    }

    /// Shoulder torque impulse from IP to FP (see `movement_range`), the integral of
    /// |T_shoulder| dt (trapezoids), N m s.
    pub fn shoulder_impulse_nms(&self) -> f64 {
        abs_integral(
            self.movement()
                .iter()
                .map(|f| (f.time_s, f.loads[SHOULDER].torque_nm)),
        )
    }
}

fn validate(trial: &Trial, needed: usize) -> Result<(), AnalysisError> {
    if trial.time_s.len() != trial.postures.len() {
        return Err(AnalysisError::LengthMismatch {
            times: trial.time_s.len(),
            postures: trial.postures.len(),
        });
    }
    validate_points(&trial.time_s, needed, &COORDINATE_NAMES, |frame, c| {
        let j = trial.postures[frame].joints()[c / 2];
        if c.is_multiple_of(2) {
            j.x
        } else {
            j.y
        }
    })
}

/// Enough frames, every coordinate (`names[c]`, the value `coordinate(frame, c)`) finite,
/// and the clock strictly increasing: one check for a chain of any number of links.
pub(crate) fn validate_points(
    time_s: &[f64],
    needed: usize,
    names: &[&'static str],
    coordinate: impl Fn(usize, usize) -> f64,
) -> Result<(), AnalysisError> {
    let n = time_s.len();
    if n < needed {
        return Err(AnalysisError::TooFewFrames { frames: n, needed });
    }
    for frame in 0..n {
        for (c, &name) in names.iter().enumerate() {
            if !coordinate(frame, c).is_finite() {
                return Err(AnalysisError::NotFinite {
                    frame,
                    coordinate: name,
                });
            }
        }
    }
    for (k, w) in time_s.windows(2).enumerate() {
        if !(w[1] > w[0]) || !w[1].is_finite() {
            return Err(AnalysisError::TimeNotIncreasing { frame: k + 1 });
        }
    }
    Ok(())
}

/// Frames whose link length departs from the median by more than this fraction, or jumps by
/// more than it from one frame to the next, are reported: rigid links do not stretch.
pub const LENGTH_TOLERANCE: f64 = 0.10;

fn length_warnings(link_lengths: &[Vec<f64>], medians: &[f64], time_s: &[f64]) -> Vec<String> {
    let names: Vec<(&str, &str, &str)> = LinkId::ALL
        .iter()
        .map(|id| {
            (
                id.key(),
                JOINT_NAMES[id.index()],
                JOINT_NAMES[id.index() + 1],
            )
        })
        .collect();
    named_length_warnings(&names, link_lengths, medians, time_s)
}

/// The length warnings of links named `(link, proximal joint, distal joint)`, with one
/// series of lengths per link.
pub(crate) fn named_length_warnings(
    names: &[(&str, &str, &str)],
    link_lengths: &[Vec<f64>],
    medians: &[f64],
    time_s: &[f64],
) -> Vec<String> {
    let mut out = Vec::new();
    for (i, &(link, a, b)) in names.iter().enumerate() {
        let lengths = &link_lengths[i];
        let bad: Vec<usize> = (0..lengths.len())
            .filter(|&k| {
                let off = (lengths[k] - medians[i]).abs() > LENGTH_TOLERANCE * medians[i];
                let jump =
                    k > 0 && (lengths[k] - lengths[k - 1]).abs() > LENGTH_TOLERANCE * medians[i];
                off || jump
            })
            .collect();
        if let Some(&k) = bad.first() {
            out.push(format!(
                "{link} length ({a} to {b}) departs from its median {:.3} m by more than {:.0} % in {} frame(s), first at frame {k} (t = {:.3} s, {:.3} m): digitizing error or swapped markers?",
                medians[i], 100.0 * LENGTH_TOLERANCE, bad.len(), time_s[k], lengths[k]
            ));
        }
    }
    out
}

/// A change of the whole body's projected size by more than this fraction is reported: the
/// three links growing or shrinking together is the gymnast moving toward or away from the
/// camera (or a zoom), which one pixel-to-metre scale cannot follow.
pub const SCALE_CHANGE_TOLERANCE: f64 = 0.15;

/// Length, s, of the windows whose medians take the digitizing noise and single frames out
/// of the body's size before its extremes are compared.
const SCALE_WINDOW_S: f64 = 0.5;

/// The body's projected size in each frame is the median of its three links' ratios to
/// their medians (one mistaken joint stretches one link, not the body). The trial (on its
/// uniform clock) is cut into consecutive windows of about [`SCALE_WINDOW_S`]; the largest
/// of their medians over the smallest beyond 1 + [`SCALE_CHANGE_TOLERANCE`] is a warning
/// naming both windows. Windows rather than a moving median: linear in the frames, for long
/// trials at high rates and the uncertainty's many analyses.
pub(crate) fn scale_warning(
    link_lengths: &[Vec<f64>],
    medians: &[f64],
    time_s: &[f64],
) -> Option<String> {
    let n = time_s.len();
    let size: Vec<f64> = (0..n)
        .map(|k| {
            median(
                link_lengths
                    .iter()
                    .zip(medians)
                    .map(|(l, m)| l[k] / m)
                    .collect(),
            )
        })
        .collect();
    let links = match link_lengths.len() {
        3 => "three".to_string(),
        4 => "four".to_string(),
        5 => "five".to_string(),
        n => n.to_string(),
    };
    let duration_s = time_s[n - 1] - time_s[0];
    let count = ((duration_s / SCALE_WINDOW_S).round() as usize).clamp(1, n);
    let windows: Vec<(f64, usize, usize)> = (0..count)
        .map(|w| {
            let (from, to) = (w * n / count, (w + 1) * n / count);
            (median(size[from..to].to_vec()), from, to - 1)
        })
        .collect();
    let extreme = |better: fn(f64, f64) -> bool| {
        windows
            .iter()
            .copied()
            .reduce(|b, w| if better(w.0, b.0) { w } else { b })
            .expect("at least one window")
    };
    let (small, large) = (extreme(|a, b| a < b), extreme(|a, b| a > b));
    let change = large.0 / small.0 - 1.0;
    (change > SCALE_CHANGE_TOLERANCE).then(|| {
        format!(
            "the body's projected size changes by {:.0} % (all {links} links together: {:.2} of their medians over {:.3}-{:.3} s, {:.2} over {:.3}-{:.3} s): the gymnast moving toward or away from the camera, or a zoom? One scale turns the coordinates into metres, so lengths, the CM and the torques are off by up to that much in part of the trial",
            100.0 * change,
            small.0,
            time_s[small.1],
            time_s[small.2],
            large.0,
            time_s[large.1],
            time_s[large.2]
        )
    })
}

/// Least hip flexion (or extension) in some frame that tells the facing, °. Hip extension
/// beyond the straight line is at most about 30° (hyperextension in gymnasts), so a hip
/// bent 45° or more one way can only be flexion: the legs are then in front of the trunk.
pub const FACING_EVIDENCE_DEG: f64 = 45.0;

/// What the data say about the facing: the most bent frame and its flexion (positive: legs
/// in front for a gymnast facing +x), rad, from the trunk's and the legs' segment angles.
fn hip_evidence(trunk_and_legs_rad: impl Iterator<Item = (f64, f64)>) -> (usize, f64) {
    trunk_and_legs_rad
        .map(|(trunk, legs)| {
            // PI - hip angle, wrapped into (-PI, PI]: the flexion as seen facing +x.
            let flexion = legs - trunk;
            flexion - 2.0 * PI * ((flexion + PI) / (2.0 * PI)).floor()
        })
        .enumerate()
        .fold(
            (0, 0.0),
            |best, (k, f)| {
                if f.abs() > best.1.abs() {
                    (k, f)
                } else {
                    best
                }
            },
        )
}

/// Decides whether to mirror, with a note on the evidence: the trunk's and the legs' segment
/// angles of every frame, at `time_s`.
pub(crate) fn decide_facing(
    time_s: &[f64],
    trunk_and_legs_rad: impl Iterator<Item = (f64, f64)>,
    facing: Facing,
) -> (bool, String) {
    match facing {
        Facing::PositiveX => (false, "facing +x, as given".into()),
        Facing::NegativeX => (true, "facing -x, as given: x was mirrored".into()),
        Facing::Auto => {
            let (k, flexion) = hip_evidence(trunk_and_legs_rad);
            let deg = flexion.to_degrees();
            if deg.abs() >= FACING_EVIDENCE_DEG {
                let mirrored = deg < 0.0;
                (
                    mirrored,
                    format!(
                        "facing {} found from the data: the hip is bent {:.0}° with the legs on the {} side of the trunk at {:.3} s (the hip flexes forward only)",
                        if mirrored { "-x" } else { "+x" },
                        deg.abs(),
                        if mirrored { "-x" } else { "+x" },
                        time_s[k]
                    ),
                )
            } else {
                (
                    false,
                    format!(
                        "facing not evident (the hip bends at most {:.0}°, less than the {FACING_EVIDENCE_DEG:.0}° that tells flexion from extension): the data are taken as given, facing +x",
                        deg.abs()
                    ),
                )
            }
        }
    }
}

/// The trial on a uniform clock: a rounded uniform clock rebuilt, an irregular one resampled
/// (see `clock`), with a warning saying which. Readers in `handstand-io` do this already,
/// with the file's lines in the notes; this is for trials built by hand.
fn on_uniform_clock(trial: &Trial, warnings: &mut Vec<String>) -> Trial {
    let steps: Vec<f64> = trial.time_s.windows(2).map(|w| w[1] - w[0]).collect();
    let step = median(steps.clone());
    if steps.iter().all(|d| (d - step).abs() <= 1e-9 * step) {
        return trial.clone();
    }
    let clock = regularize(&trial.time_s);
    if let (Some(times), true) = (clock.times(), clock.dropped_frames().is_empty()) {
        if let Clock::Uniform {
            rate_hz,
            largest_change_s,
            ..
        } = clock
        {
            warnings.push(format!("the times are a uniform {rate_hz:.3} frames/s clock seen through rounding: rebuilt (times moved by up to {:.4} s)", largest_change_s));
        }
        return Trial {
            time_s: times,
            postures: trial.postures.clone(),
        };
    }
    let out = trial.resampled_uniformly();
    warnings.push(format!(
        "the time steps vary from {:.4} s to {:.4} s: the trial was resampled onto a uniform clock of as many frames by a natural cubic spline",
        steps.iter().copied().fold(f64::INFINITY, f64::min),
        steps.iter().copied().fold(0.0, f64::max)
    ));
    out
}

/// The subject's given link lengths against the digitized medians: a warning beyond
/// `plausibility::SUBJECT_LENGTH_WARNING`, an error beyond the error ratio.
fn check_subject_lengths(
    subject: &Subject,
    digitized_m: &[f64; 3],
    warnings: &mut Vec<String>,
) -> Result<(), AnalysisError> {
    for id in LinkId::ALL {
        let Some(given_m) = subject.overrides[id.index()].length_m else {
            continue;
        };
        let digitized_m = digitized_m[id.index()];
        match compare_lengths(given_m, digitized_m) {
            LengthAgreement::Agrees => {}
            LengthAgreement::Differs => warnings.push(format!(
                "the subject's {}.length_m is {given_m:.3} m but the trial's {} link is {digitized_m:.3} m (median over the frames), {:+.0} %: the model uses the subject's",
                id.key(), id.key(), 100.0 * (given_m / digitized_m - 1.0)
            )),
            LengthAgreement::Contradicts => {
                return Err(AnalysisError::SubjectLength { link: id, given_m, digitized_m })
            }
        }
    }
    Ok(())
}

/// The warning of a mirrored trial.
pub(crate) const MIRRORED_WARNING: &str = "the gymnast faces -x in the data: x was mirrored (x -> -x) and all results are in the mirrored frame";

/// The wrist's travel from its first position beyond 5 cm: the model pins it.
pub(crate) fn wrist_travel_warning(wrist: impl Iterator<Item = Vec2> + Clone) -> Option<String> {
    let first = wrist.clone().next()?;
    let travel = wrist.map(|w| (w - first).norm()).fold(0.0, f64::max);
    (travel > 0.05).then(|| {
        format!(
            "the wrist moves up to {:.1} cm from its first position; the model pins it to the bar",
            100.0 * travel
        )
    })
}

/// Coordinate `x` (named `name`) low-passed as `choice` says (not `None`), with the cutoff
/// used, Hz.
pub(crate) fn low_pass(
    x: &[f64],
    name: &'static str,
    choice: CutoffChoice,
    sample_rate_hz: f64,
) -> Result<(Vec<f64>, f64), AnalysisError> {
    let err = |error| AnalysisError::Filter {
        coordinate: name,
        error,
    };
    let cutoff_hz = match choice {
        CutoffChoice::Hz(hz) => hz,
        _ => residual_analysis(x, sample_rate_hz).map_err(err)?.cutoff_hz,
    };
    Ok((
        zero_lag_low_pass(x, cutoff_hz, sample_rate_hz).map_err(err)?,
        cutoff_hz,
    ))
}

/// The warnings the phases give: one per reason an event was not found (a trial that is no
/// press misses all three for one), and a final position short of the handstand
/// (`shoulder_at(fp)`, rad).
pub(crate) fn phase_warnings(
    phases: &PhaseEvents,
    shoulder_at: impl Fn(usize) -> f64,
) -> Vec<String> {
    let mut warnings = Vec::new();
    let mut reasons: Vec<(Vec<&str>, &str)> = Vec::new();
    for (event, why) in &phases.not_found {
        match reasons.iter_mut().find(|(_, w)| w == why) {
            Some((events, _)) => events.push(event),
            None => reasons.push((vec![event], why)),
        }
    }
    for (events, why) in reasons {
        warnings.push(format!("{} not found: {why}", events.join(", ")));
    }
    if let Some(s) = phases.fp.map(shoulder_at).filter(|&s| s < 0.75 * PI) {
        warnings.push(format!(
            "the shoulder angle at FP is only {:.0}°: the press may not reach the handstand",
            s.to_degrees()
        ));
    }
    warnings
}

/// Analyses one press (docs/MODEL.md §§2-7): filter, differentiate, inverse dynamics, CM,
/// balance, planche normalization, phases.
pub fn analyze(
    trial: &Trial,
    subject: &Subject,
    opts: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    analyze_with(trial, subject, opts, None)
}

/// Analyses a motion whose derivatives are known exactly (an optimized or otherwise
/// computed press): the same analysis as `analyze`, with `exact`'s angles, velocities,
/// accelerations and link CM accelerations in place of differences of the postures, no
/// filtering, the gymnast facing +x and the clock taken as given. `exact` must describe the
/// trial's frames (one entry per frame in every series).
pub fn analyze_exact(
    trial: &Trial,
    exact: &Kinematics,
    subject: &Subject,
    phases: PhaseOptions,
) -> Result<Analysis, AnalysisError> {
    if let Some(len) = exact
        .theta_rad
        .iter()
        .chain(&exact.omega_rad_s)
        .chain(&exact.alpha_rad_s2)
        .map(Vec::len)
        .chain(exact.com.iter().chain(&exact.com_accel).map(Vec::len))
        .find(|&len| len != trial.postures.len())
    {
        return Err(AnalysisError::LengthMismatch {
            times: len,
            postures: trial.postures.len(),
        });
    }
    let opts = AnalysisOptions {
        cutoff: CutoffChoice::None,
        facing: Facing::PositiveX,
        phases,
    };
    analyze_with(trial, subject, &opts, Some(exact))
}

fn analyze_with(
    trial: &Trial,
    subject: &Subject,
    opts: &AnalysisOptions,
    exact: Option<&Kinematics>,
) -> Result<Analysis, AnalysisError> {
    let needed = if matches!(opts.cutoff, CutoffChoice::None) {
        MIN_FRAMES
    } else {
        MIN_FRAMES_FILTERED
    };
    validate(trial, needed)?;
    let link_lengths: Vec<Vec<f64>> = (0..3)
        .map(|i| trial.postures.iter().map(|p| p.link_lengths()[i]).collect())
        .collect();
    for id in LinkId::ALL {
        if let Some(frame) = link_lengths[id.index()].iter().position(|&l| l < 1e-9) {
            return Err(AnalysisError::ZeroLengthLink { link: id, frame });
        }
    }
    let mut warnings = Vec::new();
    // An exact motion's clock is its own: resampling would separate it from its derivatives.
    let trial = &match exact {
        Some(_) => trial.clone(),
        None => on_uniform_clock(trial, &mut warnings),
    };
    let time_s = &trial.time_s;
    let sample_rate_hz = (time_s.len() - 1) as f64 / (time_s[time_s.len() - 1] - time_s[0]);

    let (mirrored, facing_note) = decide_facing(
        time_s,
        trial.postures.iter().map(|p| {
            let th = p.segment_angles();
            (th[1], th[2])
        }),
        opts.facing,
    );
    let mut data = trial.clone();
    if mirrored {
        data.postures.iter_mut().for_each(|p| *p = p.mirrored());
        warnings.push(MIRRORED_WARNING.into());
    }

    let measured_lengths_m = [0, 1, 2].map(|i| median(link_lengths[i].clone()));
    check_link_lengths(measured_lengths_m).map_err(AnalysisError::Implausible)?;
    check_subject_lengths(subject, &measured_lengths_m, &mut warnings)?;
    warnings.extend(length_warnings(&link_lengths, &measured_lengths_m, time_s));
    warnings.extend(scale_warning(&link_lengths, &measured_lengths_m, time_s));
    warnings.extend(wrist_travel_warning(data.postures.iter().map(|p| p.wrist)));

    let cutoff = match opts.cutoff {
        CutoffChoice::None => CutoffUsed::None,
        choice => {
            let mut chosen = [0.0; 8];
            for (c, slot) in chosen.iter_mut().enumerate() {
                let x;
                (x, *slot) = low_pass(
                    &data.coordinate(c),
                    COORDINATE_NAMES[c],
                    choice,
                    sample_rate_hz,
                )?;
                data.set_coordinate(c, &x);
            }
            match choice {
                CutoffChoice::Hz(hz) => CutoffUsed::Hz(hz),
                _ => CutoffUsed::PerCoordinate(chosen),
            }
        }
    };

    let model = subject
        .body_model(measured_lengths_m)
        .map_err(AnalysisError::Segment)?;
    let kin = match exact {
        Some(k) => k.clone(),
        None => kinematics(time_s, &data.postures, &model),
    };
    let planche = planche_torque_nm(&model);

    let mut theta = kin.theta_rad.clone();
    theta.iter_mut().for_each(|t| shift_into(t, 0.0));
    let mut shoulder: Vec<f64> = (0..time_s.len())
        .map(|k| shoulder_angle(theta[0][k], theta[1][k]))
        .collect();
    let mut hip: Vec<f64> = (0..time_s.len())
        .map(|k| hip_angle(theta[1][k], theta[2][k]))
        .collect();
    shift_into(&mut shoulder, -FRAC_PI_2);
    shift_into(&mut hip, -FRAC_PI_2);

    let frames: Vec<Frame> = (0..time_s.len())
        .map(|k| {
            let posture = data.postures[k];
            let loads = inverse_dynamics(&model, &posture, &kin.link_motion(k));
            let cm = center_of_mass(&model, &posture);
            Frame {
                time_s: time_s[k],
                posture,
                theta_rad: [theta[0][k], theta[1][k], theta[2][k]],
                omega_rad_s: [
                    kin.omega_rad_s[0][k],
                    kin.omega_rad_s[1][k],
                    kin.omega_rad_s[2][k],
                ],
                alpha_rad_s2: [
                    kin.alpha_rad_s2[0][k],
                    kin.alpha_rad_s2[1][k],
                    kin.alpha_rad_s2[2][k],
                ],
                shoulder_angle_rad: shoulder[k],
                hip_angle_rad: hip[k],
                cm,
                cm_angle_rad: center_of_mass_angle(cm),
                loads,
                shoulder_pct_planche: percent_of_planche(loads[SHOULDER].torque_nm, planche),
                balance_theta1_rad: balance_wrist_angle_for_posture(theta[0][k], cm),
            }
        })
        .collect();

    let phases = detect_phases(
        time_s,
        &kin.omega_rad_s[1],
        &kin.omega_rad_s[2],
        &shoulder,
        &hip,
        &opts.phases,
    )
    .map_err(AnalysisError::Phase)?;
    let timing = timing(time_s, &phases);
    warnings.extend(phase_warnings(&phases, |fp| frames[fp].shoulder_angle_rad));
    Ok(Analysis {
        frames,
        model,
        table_name: subject.table.name.to_string(),
        sample_rate_hz,
        cutoff,
        mirrored,
        facing_note,
        planche_torque_nm: planche,
        phases,
        timing,
        measured_lengths_m,
        warnings,
        apparatus: crate::apparatus::Apparatus::default(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Links of 0.6, 0.5 and 0.9 m scaled in frame k (of 60, at 30 frames/s) by `size(k)`,
    /// the trunk by `trunk(k)` on top.
    fn lengths(
        size: impl Fn(usize) -> f64,
        trunk: impl Fn(usize) -> f64,
    ) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>) {
        let l: Vec<Vec<f64>> = [0.6, 0.5, 0.9]
            .iter()
            .enumerate()
            .map(|(i, base)| {
                (0..60)
                    .map(|k| base * size(k) * if i == 1 { trunk(k) } else { 1.0 })
                    .collect()
            })
            .collect();
        let medians = l.iter().map(|x| median(x.clone())).collect();
        (l, medians, (0..60).map(|k| k as f64 / 30.0).collect())
    }

    #[test]
    fn a_body_that_grows_by_a_quarter_is_the_camera_not_the_links() {
        // The body's size from 0.88 to 1.12, linearly, with noise of ±1 % that alternates
        // frame by frame: the medians of the first and last half seconds are 0.91 and 1.09.
        let noise = |k: usize| if k.is_multiple_of(2) { 1.01 } else { 0.99 };
        let (l, m, t) = lengths(|k| (0.88 + 0.24 * k as f64 / 59.0) * noise(k), |_| 1.0);
        let w = scale_warning(&l, &m, &t).expect("a warning");
        assert!(
            w.starts_with("the body's projected size changes by 20 % (all three links together: 0.91 of their medians over 0.000-0.467 s, 1.09 over 1.500-1.967 s): the gymnast moving toward or away from the camera"),
            "{w}"
        );
        // 12 % is within what one scale may take.
        let (l, m, t) = lengths(|k| 0.94 + 0.12 * k as f64 / 59.0, |_| 1.0);
        assert_eq!(scale_warning(&l, &m, &t), None);
    }

    #[test]
    fn one_link_stretching_or_a_one_frame_jump_is_no_change_of_size() {
        // The trunk 40 % longer in the second half: a mistaken joint, for the link warnings.
        let (l, m, t) = lengths(|_| 1.0, |k| if k >= 30 { 1.4 } else { 1.0 });
        assert_eq!(scale_warning(&l, &m, &t), None);
        // Every link 30 % longer in two frames: the window's median takes them out.
        let (l, m, t) = lengths(|k| if k == 20 || k == 21 { 1.3 } else { 1.0 }, |_| 1.0);
        assert_eq!(scale_warning(&l, &m, &t), None);
    }
}
