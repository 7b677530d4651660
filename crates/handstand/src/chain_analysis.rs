//! The analysis of a press on the chain of its variation (docs/VARIATIONS.md): the steps of
//! [`crate::analysis::analyze`] (docs/MODEL.md §§2-7) on any number of links. Coordinates in;
//! filtered kinematics, the loads at every joint, the CM and balance, each inner joint's
//! torque as a percentage of its planche-style torque (docs/CHAIN.md), the phases and the
//! variation's own event out.
//!
//! The three-link press is the chain of [`Variation::Pike`]; its analysis here equals
//! `analyze`'s (the test `the_pike_chain_is_the_three_link_analysis`). The bent-arm press is
//! [`Variation::BentArm`]: its shoulder and hip loads depend only on the links beyond them,
//! so they are the three-link model's for the same trunk and legs; its wrist loads, CM and
//! balance angle take the arms' bend into account, and the elbow has loads of its own.

use crate::analysis::{
    decide_facing, low_pass, named_length_warnings, phase_warnings, scale_warning, validate_points,
    wrist_travel_warning, AnalysisError, AnalysisOptions, CutoffChoice, Trial, MIN_FRAMES,
    MIN_FRAMES_FILTERED, MIRRORED_WARNING,
};
use crate::apparatus::Apparatus;
use crate::balance::{
    balance_wrist_angle_for_posture, chain_planche_torque_nm, percent_of_planche,
};
use crate::center_of_mass::{center_of_mass_angle, chain_center_of_mass};
use crate::chain::{Chain, ChainPosture};
use crate::clock::resample_uniform;
use crate::differentiation::abs_integral;
use crate::inverse_dynamics::{chain_inverse_dynamics, JointLoad};
use crate::kinematics::{chain_kinematics, ChainKinematics};
use crate::phases::{detect_phases, timing, PhaseEvents, Timing};
use crate::plausibility::check_link_lengths;
use crate::posture::shift_into;
use crate::segments::{chain_table, LinkId, Subject};
use crate::statistics::median;
use crate::variation::Variation;
use crate::vec2::Vec2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A press on a chain: one posture (every joint of the variation, pin first) per frame, in
/// metres, times in seconds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChainTrial {
    pub time_s: Vec<f64>,
    pub postures: Vec<ChainPosture>,
}

impl ChainTrial {
    /// The three-link trial as the chain of [`Variation::Pike`].
    pub fn from_trial(trial: &Trial) -> ChainTrial {
        ChainTrial {
            time_s: trial.time_s.clone(),
            postures: trial
                .postures
                .iter()
                .map(|p| ChainPosture {
                    joints: p.joints().to_vec(),
                })
                .collect(),
        }
    }

    /// The three-link trial with the elbow of every frame between the wrist and the
    /// shoulder: the chain of [`Variation::BentArm`].
    pub fn with_elbow(trial: &Trial, elbow: &[Vec2]) -> ChainTrial {
        ChainTrial {
            time_s: trial.time_s.clone(),
            postures: trial
                .postures
                .iter()
                .zip(elbow)
                .map(|(p, &e)| ChainPosture {
                    joints: vec![p.wrist, e, p.shoulder, p.hip, p.ankle],
                })
                .collect(),
        }
    }
}

/// `<joint>_x` and `<joint>_y` of every joint a chain may have, as errors name coordinates.
const COORDINATES: [[&str; 2]; 6] = [
    ["wrist_x", "wrist_y"],
    ["elbow_x", "elbow_y"],
    ["shoulder_x", "shoulder_y"],
    ["hip_x", "hip_y"],
    ["knee_x", "knee_y"],
    ["ankle_x", "ankle_y"],
];

/// The coordinate names of a variation's joints, x then y of each, pin first.
pub fn coordinate_names(variation: Variation) -> Vec<&'static str> {
    variation
        .joints()
        .iter()
        .flat_map(|j| {
            let k = crate::segments::CHAIN_JOINTS
                .iter()
                .position(|c| c == j)
                .expect("a variation's joints are chain joints");
            COORDINATES[k]
        })
        .collect()
}

/// Everything computed for one frame. Angles in radians, continuous through the trial.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainFrame {
    pub time_s: f64,
    /// Filtered joint centres, pin first (mirrored if the trial was).
    pub joints: Vec<Vec2>,
    /// One per link.
    pub theta_rad: Vec<f64>,
    pub omega_rad_s: Vec<f64>,
    pub alpha_rad_s2: Vec<f64>,
    /// The inner joints' angles ([`Variation::inner_joints`]): π straight.
    pub joint_angles_rad: Vec<f64>,
    /// Whole-body CM relative to the wrist, m.
    pub cm: Vec2,
    pub cm_angle_rad: f64,
    /// One per link, at its proximal joint: the wrist's first.
    pub loads: Vec<JointLoad>,
    /// Each inner joint's torque as a percentage of its planche-style torque.
    pub pct_planche: Vec<f64>,
    /// The wrist angle that would put the CM above the wrist (`None` if the CM is on it).
    pub balance_theta1_rad: Option<f64>,
}

/// The low-pass cutoffs applied.
#[derive(Clone, Debug, PartialEq)]
pub enum ChainCutoff {
    None,
    Hz(f64),
    /// One per coordinate, in [`coordinate_names`] order.
    PerCoordinate(Vec<f64>),
}

/// The result of [`analyze_chain`].
#[derive(Clone, Debug, PartialEq)]
pub struct ChainAnalysis {
    pub variation: Variation,
    pub frames: Vec<ChainFrame>,
    pub chain: Chain,
    pub table_name: String,
    pub sample_rate_hz: f64,
    pub cutoff: ChainCutoff,
    pub mirrored: bool,
    pub facing_note: String,
    /// The planche-style reference torque of every inner joint, N m.
    pub planche_torque_nm: Vec<f64>,
    pub phases: PhaseEvents,
    pub timing: Timing,
    /// The frame where the variation's flexing joint ([`Variation::flexing_joint`]) is most
    /// bent between IP and FP (the whole trial where they are missing).
    pub greatest_flexion: Option<usize>,
    /// Median digitized link lengths, m.
    pub measured_lengths_m: Vec<f64>,
    pub warnings: Vec<String>,
    pub apparatus: Apparatus,
}

impl ChainAnalysis {
    /// The index of inner joint `name` in `joint_angles_rad` and `pct_planche`.
    pub fn inner_index(&self, name: &str) -> Option<usize> {
        self.variation
            .inner_joints()
            .iter()
            .position(|j| *j == name)
    }

    /// The index of the load at joint `name` (the link it is proximal to).
    pub fn load_index(&self, name: &str) -> Option<usize> {
        self.variation
            .joint_index(name)
            .filter(|&j| j < self.chain.link_count())
    }

    /// IP to FP, or the first frame where IP was not found and the last where FP was not.
    pub fn movement_range(&self) -> (usize, usize) {
        self.phases.movement_range(self.frames.len())
    }

    fn movement(&self) -> &[ChainFrame] {
        let (a, b) = self.movement_range();
        &self.frames[a..=b]
    }

    /// The frame of the largest |torque as % of planche| of inner joint `inner` over the
    /// movement, with that signed percentage.
    pub fn peak_pct_planche(&self, inner: usize) -> (usize, f64) {
        let start = self.movement_range().0;
        self.movement()
            .iter()
            .enumerate()
            .map(|(k, f)| (start + k, f.pct_planche[inner]))
            .fold((start, 0.0), |best, x| {
                if x.1.abs() > best.1.abs() {
                    x
                } else {
                    best
                }
            })
    }

    /// The integral of |T| dt of load `load` over the movement (trapezoids), N m s.
    pub fn torque_impulse_nms(&self, load: usize) -> f64 {
        abs_integral(
            self.movement()
                .iter()
                .map(|f| (f.time_s, f.loads[load].torque_nm)),
        )
    }

    /// The analysis on `apparatus`, with its warning where the ankle goes where that
    /// apparatus does not let it (`apparatus::warning`).
    pub fn on_apparatus(mut self, apparatus: Apparatus) -> ChainAnalysis {
        self.apparatus = apparatus;
        let warning = crate::apparatus::warning(&self.three_link_view(), apparatus);
        self.warnings.extend(warning);
        self
    }

    /// The press as the three-link model states it, for what every variation reports alike
    /// (the summary's balance, peaks, phases and Table 1 and 2): the wrist, shoulder, hip
    /// and ankle; θ1, ω1, α1 of the link on the wrist and those of the trunk and the legs;
    /// the shoulder and hip angles; the CM, balance angle and the loads at the wrist,
    /// shoulder and hip, all as the chain has them. The arms between the wrist and the
    /// shoulder are lumped into one link held straight (masses summed, the CM and the
    /// moment of inertia by parallel axes), which only the body's mass and the arms'
    /// `segments` entry read. For [`Variation::Pike`] it is `analysis::analyze`'s analysis.
    pub fn three_link_view(&self) -> crate::analysis::Analysis {
        use crate::analysis::{Analysis, CutoffUsed, Frame};
        use crate::posture::Posture;
        use crate::segments::{BodyModel, Link};
        let v = self.variation;
        let index = |name: &str| v.joint_index(name).expect("every chain has it");
        let (shoulder, hip, ankle) = (index("shoulder"), index("hip"), index("ankle"));
        let links = self.chain.links();
        let arms = &links[..shoulder];
        let mass_kg: f64 = arms.iter().map(|l| l.mass_kg).sum();
        let mut reach_m = 0.0;
        let placed: Vec<(f64, &Link)> = arms
            .iter()
            .map(|l| {
                let at = reach_m + l.com_m;
                reach_m += l.length_m;
                (at, l)
            })
            .collect();
        let com_m = placed.iter().map(|(at, l)| at * l.mass_kg).sum::<f64>() / mass_kg;
        let inertia_kgm2 = placed
            .iter()
            .map(|(at, l)| l.inertia_kgm2 + l.mass_kg * (at - com_m).powi(2))
            .sum();
        let model = BodyModel {
            links: [
                Link {
                    mass_kg,
                    length_m: reach_m,
                    com_m,
                    inertia_kgm2,
                },
                links[hip - 1],
                links[hip],
            ],
        };
        let three = |x: &[f64]| [x[0], x[hip - 1], x[hip]];
        let frames = self
            .frames
            .iter()
            .map(|f| {
                let j = &f.joints;
                Frame {
                    time_s: f.time_s,
                    posture: Posture::from_joints([j[0], j[shoulder], j[hip], j[ankle]]),
                    theta_rad: three(&f.theta_rad),
                    omega_rad_s: three(&f.omega_rad_s),
                    alpha_rad_s2: three(&f.alpha_rad_s2),
                    shoulder_angle_rad: f.joint_angles_rad[shoulder - 1],
                    hip_angle_rad: f.joint_angles_rad[hip - 1],
                    cm: f.cm,
                    cm_angle_rad: f.cm_angle_rad,
                    loads: [f.loads[0], f.loads[shoulder], f.loads[hip]],
                    shoulder_pct_planche: f.pct_planche[shoulder - 1],
                    balance_theta1_rad: f.balance_theta1_rad,
                }
            })
            .collect();
        let coordinates: Vec<usize> = [0, shoulder, hip, ankle]
            .iter()
            .flat_map(|&j| [2 * j, 2 * j + 1])
            .collect();
        let measured = &self.measured_lengths_m;
        Analysis {
            frames,
            model,
            table_name: self.table_name.clone(),
            sample_rate_hz: self.sample_rate_hz,
            cutoff: match &self.cutoff {
                ChainCutoff::None => CutoffUsed::None,
                ChainCutoff::Hz(hz) => CutoffUsed::Hz(*hz),
                ChainCutoff::PerCoordinate(c) => {
                    CutoffUsed::PerCoordinate(std::array::from_fn(|k| c[coordinates[k]]))
                }
            },
            mirrored: self.mirrored,
            facing_note: self.facing_note.clone(),
            planche_torque_nm: self.planche_torque_nm[shoulder - 1],
            phases: self.phases.clone(),
            timing: self.timing,
            measured_lengths_m: [
                measured[..shoulder].iter().sum(),
                measured[hip - 1],
                measured[hip],
            ],
            warnings: self.warnings.clone(),
            apparatus: self.apparatus,
        }
    }
}

/// The trial on a uniform clock: as given when its steps agree to 1e-9, else resampled onto
/// as many frames by a natural cubic spline (`clock::resample_uniform`), with a warning.
/// The readers give uniform clocks already; this is for trials built by hand.
fn on_uniform_clock(trial: &ChainTrial, warnings: &mut Vec<String>) -> ChainTrial {
    let steps: Vec<f64> = trial.time_s.windows(2).map(|w| w[1] - w[0]).collect();
    let step = median(steps.clone());
    if steps.iter().all(|d| (d - step).abs() <= 1e-9 * step) {
        return trial.clone();
    }
    let joints = trial.postures[0].joints.len();
    let series: Vec<Vec<f64>> = (0..2 * joints)
        .map(|c| {
            trial
                .postures
                .iter()
                .map(|p| p.joints[c / 2].coordinate(c % 2))
                .collect()
        })
        .collect();
    let (time_s, resampled) = resample_uniform(&trial.time_s, &series);
    warnings.push(format!(
        "the time steps vary from {:.4} s to {:.4} s: the trial was resampled onto a uniform clock of as many frames by a natural cubic spline",
        steps.iter().copied().fold(f64::INFINITY, f64::min),
        steps.iter().copied().fold(0.0, f64::max)
    ));
    ChainTrial {
        postures: (0..time_s.len())
            .map(|k| ChainPosture {
                joints: (0..joints)
                    .map(|j| Vec2::new(resampled[2 * j][k], resampled[2 * j + 1][k]))
                    .collect(),
            })
            .collect(),
        time_s,
    }
}

/// The chain of `variation` for `subject`, with the digitized link lengths: the table's rows
/// lumped for the variation's partition (`segments::chain_table`), scaled to the body mass.
/// The links the three-link model shares with the chain (the trunk and the legs) take the
/// subject's overrides as `Subject::body_model` does; the arms' overrides do not apply to
/// a chain that splits them, and are reported.
pub fn variation_chain(
    variation: Variation,
    subject: &Subject,
    lengths_m: &[f64],
    warnings: &mut Vec<String>,
) -> Result<Chain, AnalysisError> {
    let table =
        chain_table(subject.table.name, variation.joints()).map_err(AnalysisError::Partition)?;
    let n = lengths_m.len();
    let arms_m: f64 = lengths_m[..n - 2].iter().sum();
    let three = subject
        .body_model([arms_m, lengths_m[n - 2], lengths_m[n - 1]])
        .map_err(AnalysisError::Segment)?;
    let mut scaled = lengths_m.to_vec();
    scaled[n - 2] = three.links[LinkId::Trunk.index()].length_m;
    scaled[n - 1] = three.links[LinkId::Legs.index()].length_m;
    let chain = table
        .chain(subject.mass_kg, &scaled)
        .map_err(|e| chain_error(&e))?;
    if n == 3 {
        return Chain::new(three.links.to_vec(), chain.joint_names().to_vec())
            .map_err(|e| chain_error(&e));
    }
    let arms = subject.overrides[LinkId::Arms.index()];
    if arms != Default::default() {
        warnings.push(format!(
            "the subject's arms values do not apply to the {variation} chain, which splits the arms at the elbow: its forearms and upper arms come from the {} table, with the digitized lengths",
            table.name
        ));
    }
    let mut links = chain.links().to_vec();
    links[n - 2] = three.links[LinkId::Trunk.index()];
    links[n - 1] = three.links[LinkId::Legs.index()];
    Chain::new(links, chain.joint_names().to_vec()).map_err(|e| chain_error(&e))
}

fn chain_error(e: &crate::chain::ChainError) -> AnalysisError {
    AnalysisError::Chain(e.clone())
}

/// Analyses a press on the chain of `variation` (module docs). `trial`'s postures hold the
/// variation's joints, pin first.
pub fn analyze_chain(
    trial: &ChainTrial,
    variation: Variation,
    subject: &Subject,
    opts: &AnalysisOptions,
) -> Result<ChainAnalysis, AnalysisError> {
    let names = coordinate_names(variation);
    let joint_count = variation.joints().len();
    if trial.time_s.len() != trial.postures.len() {
        return Err(AnalysisError::LengthMismatch {
            times: trial.time_s.len(),
            postures: trial.postures.len(),
        });
    }
    if let Some(p) = trial
        .postures
        .iter()
        .find(|p| p.joints.len() != joint_count)
    {
        return Err(AnalysisError::LengthMismatch {
            times: joint_count,
            postures: p.joints.len(),
        });
    }
    let needed = if matches!(opts.cutoff, CutoffChoice::None) {
        MIN_FRAMES
    } else {
        MIN_FRAMES_FILTERED
    };
    validate_points(&trial.time_s, needed, &names, |frame, c| {
        trial.postures[frame].joints[c / 2].coordinate(c % 2)
    })?;
    let links = variation.link_names();
    let link_lengths: Vec<Vec<f64>> = (0..links.len())
        .map(|i| trial.postures.iter().map(|p| p.link_lengths()[i]).collect())
        .collect();
    for (i, lengths) in link_lengths.iter().enumerate() {
        if let Some(frame) = lengths.iter().position(|&l| l < 1e-9) {
            return Err(AnalysisError::ZeroChainLink {
                link: links[i],
                frame,
            });
        }
    }
    let mut warnings = Vec::new();
    let trial = &on_uniform_clock(trial, &mut warnings);
    let time_s = &trial.time_s;
    let n = time_s.len();
    let sample_rate_hz = (n - 1) as f64 / (time_s[n - 1] - time_s[0]);
    let hip = variation.joint_index("hip").expect("every chain has a hip");
    let shoulder = variation
        .joint_index("shoulder")
        .expect("every chain has a shoulder");
    let (mirrored, facing_note) = decide_facing(
        time_s,
        trial.postures.iter().map(|p| {
            let th = p.segment_angles();
            (th[hip - 1], th[hip])
        }),
        opts.facing,
    );
    let mut postures = trial.postures.clone();
    if mirrored {
        for p in &mut postures {
            p.joints.iter_mut().for_each(|j| j.x = -j.x);
        }
        warnings.push(MIRRORED_WARNING.into());
    }

    let measured_lengths_m: Vec<f64> = link_lengths.iter().map(|l| median(l.clone())).collect();
    let arms_m: f64 = measured_lengths_m[..shoulder].iter().sum();
    check_link_lengths([arms_m, measured_lengths_m[hip - 1], measured_lengths_m[hip]])
        .map_err(AnalysisError::Implausible)?;
    let joints = variation.joints();
    let link_names: Vec<(&str, &str, &str)> = (0..links.len())
        .map(|i| (links[i], joints[i], joints[i + 1]))
        .collect();
    warnings.extend(named_length_warnings(
        &link_names,
        &link_lengths,
        &measured_lengths_m,
        time_s,
    ));
    warnings.extend(scale_warning(&link_lengths, &measured_lengths_m, time_s));
    warnings.extend(wrist_travel_warning(postures.iter().map(|p| p.joints[0])));

    let cutoff = match opts.cutoff {
        CutoffChoice::None => ChainCutoff::None,
        choice => {
            let mut chosen = Vec::with_capacity(names.len());
            for (c, &name) in names.iter().enumerate() {
                let x: Vec<f64> = postures
                    .iter()
                    .map(|p| p.joints[c / 2].coordinate(c % 2))
                    .collect();
                let (filtered, hz) = low_pass(&x, name, choice, sample_rate_hz)?;
                for (p, v) in postures.iter_mut().zip(filtered) {
                    let j = &mut p.joints[c / 2];
                    *j = if c % 2 == 0 {
                        Vec2::new(v, j.y)
                    } else {
                        Vec2::new(j.x, v)
                    };
                }
                chosen.push(hz);
            }
            match choice {
                CutoffChoice::Hz(hz) => ChainCutoff::Hz(hz),
                _ => ChainCutoff::PerCoordinate(chosen),
            }
        }
    };

    let chain = variation_chain(variation, subject, &measured_lengths_m, &mut warnings)?;
    let kin = chain_kinematics(time_s, &postures, &chain);
    let frames = chain_frames(time_s, &postures, &chain, variation, kin);
    let inner_count = variation.inner_joints().len();
    let planche_torque_nm: Vec<f64> = (1..=inner_count)
        .map(|j| chain_planche_torque_nm(chain.links(), j))
        .collect();
    let angle = |joint: usize| -> Vec<f64> {
        frames
            .iter()
            .map(|f| f.joint_angles_rad[joint - 1])
            .collect()
    };
    let phases = detect_phases(
        time_s,
        &frames
            .iter()
            .map(|f| f.omega_rad_s[hip - 1])
            .collect::<Vec<_>>(),
        &frames
            .iter()
            .map(|f| f.omega_rad_s[hip])
            .collect::<Vec<_>>(),
        &angle(shoulder),
        &angle(hip),
        &opts.phases,
    )
    .map_err(AnalysisError::Phase)?;
    let timing = timing(time_s, &phases);
    warnings.extend(phase_warnings(&phases, |fp| {
        frames[fp].joint_angles_rad[shoulder - 1]
    }));
    let mut analysis = ChainAnalysis {
        variation,
        frames,
        chain,
        table_name: subject.table.name.to_string(),
        sample_rate_hz,
        cutoff,
        mirrored,
        facing_note,
        planche_torque_nm,
        phases,
        timing,
        greatest_flexion: None,
        measured_lengths_m,
        warnings,
        apparatus: Apparatus::default(),
    };
    analysis.greatest_flexion = variation.flexing_joint().map(|joint| {
        let q = analysis
            .inner_index(joint)
            .expect("the flexing joint is inner");
        let (a, b) = analysis.movement_range();
        (a..=b)
            .min_by(|&i, &k| {
                analysis.frames[i].joint_angles_rad[q]
                    .total_cmp(&analysis.frames[k].joint_angles_rad[q])
            })
            .expect("a movement has frames")
    });
    for f in &mut analysis.frames {
        for (j, pct) in f.pct_planche.iter_mut().enumerate() {
            *pct = percent_of_planche(f.loads[j + 1].torque_nm, analysis.planche_torque_nm[j]);
        }
    }
    Ok(analysis)
}

/// The frames of a differentiated chain: loads by Newton-Euler, CM, balance angle; angles
/// continuous, joint angles (the elbow's on its flexion side,
/// `Variation::measured_on_the_flexion_side`) first in [-π/2, 3π/2) as docs/MODEL.md §2
/// fixes S and H.
fn chain_frames(
    time_s: &[f64],
    postures: &[ChainPosture],
    chain: &Chain,
    variation: Variation,
    mut kin: ChainKinematics,
) -> Vec<ChainFrame> {
    kin.theta_rad.iter_mut().for_each(|t| shift_into(t, 0.0));
    let inner: Vec<Vec<f64>> = kin
        .theta_rad
        .windows(2)
        .zip(variation.inner_joints())
        .map(|(w, joint)| {
            let flexion_side = Variation::measured_on_the_flexion_side(joint);
            let mut q: Vec<f64> = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| {
                    let q = a + PI - b;
                    if flexion_side {
                        TAU - q
                    } else {
                        q
                    }
                })
                .collect();
            shift_into(&mut q, -FRAC_PI_2);
            q
        })
        .collect();
    (0..time_s.len())
        .map(|k| {
            let joints = postures[k].joints.clone();
            let loads = chain_inverse_dynamics(chain, &postures[k], &kin.link_motion(k));
            let cm = chain_center_of_mass(chain.links(), &joints);
            let theta1 = kin.theta_rad[0][k];
            ChainFrame {
                time_s: time_s[k],
                joints,
                theta_rad: kin.theta_rad.iter().map(|t| t[k]).collect(),
                omega_rad_s: kin.omega_rad_s.iter().map(|t| t[k]).collect(),
                alpha_rad_s2: kin.alpha_rad_s2.iter().map(|t| t[k]).collect(),
                joint_angles_rad: inner.iter().map(|q| q[k]).collect(),
                cm,
                cm_angle_rad: center_of_mass_angle(cm),
                loads,
                pct_planche: vec![0.0; inner.len()],
                balance_theta1_rad: balance_wrist_angle_for_posture(theta1, cm),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{analyze, Frame};
    use crate::inverse_dynamics::{HIP, SHOULDER, WRIST};
    use crate::posture::Posture;
    use crate::segments::dempster;
    use crate::vec2::G_M_S2;

    /// A press-like motion, 3 s at 50 frames/s: at rest for 0.5 s at each end, the shoulder
    /// opening from 20° to 175° and the hip closing to 50° and opening to 175°, the wrist
    /// angle balancing a 65 kg body roughly; with `elbow_deg(t)` the elbow's angle.
    fn motion(elbow_deg: impl Fn(f64) -> f64) -> (Trial, Vec<Vec2>) {
        let subject = Subject::new(65.0, dempster());
        let model = subject.body_model([0.6, 0.55, 0.9]).unwrap();
        let (forearm, upper) = (0.28, 0.32);
        let time_s: Vec<f64> = (0..150).map(|k| k as f64 / 50.0).collect();
        let mut elbows = Vec::new();
        let postures = time_s
            .iter()
            .map(|&t| {
                let u = ((t - 0.5) / 2.0).clamp(0.0, 1.0);
                let smooth = u * u * (3.0 - 2.0 * u);
                let s = (20.0 + 155.0 * smooth).to_radians();
                let h = (175.0 - 125.0 * (PI * smooth).sin() - 0.0 * smooth).to_radians();
                let th1 = crate::balance::balance_wrist_angle(&model, s, h).unwrap();
                let th = crate::posture::segment_angles_from_joints(th1, s, h);
                // The elbow bends the way elbows do: behind (-x of) the wrist-shoulder line of
                // arms that rise from the hands (docs/CHAIN.md).
                let q = elbow_deg(t).to_radians();
                let chord =
                    (forearm * forearm + upper * upper - 2.0 * forearm * upper * q.cos()).sqrt();
                let p = Posture::from_angles(Vec2::ZERO, th, [chord, 0.55, 0.9]);
                let lean = (upper * q.sin() / chord).asin();
                elbows.push(Vec2::from_angle(th[0] + lean) * forearm);
                p
            })
            .collect();
        (Trial { time_s, postures }, elbows)
    }

    fn close(a: f64, b: f64, scale: f64) -> bool {
        (a - b).abs() <= 1e-9 * scale.max(1.0)
    }

    #[test]
    fn the_pike_chain_is_the_three_link_analysis() {
        let (trial, _) = motion(|_| 180.0);
        let subject = Subject::new(65.0, dempster());
        let opts = AnalysisOptions::default();
        let three = analyze(&trial, &subject, &opts).unwrap();
        let chain = analyze_chain(
            &ChainTrial::from_trial(&trial),
            Variation::Pike,
            &subject,
            &opts,
        )
        .unwrap();
        assert!(three.phases.complete().is_some(), "{:?}", three.phases);
        assert_eq!(chain.phases, three.phases);
        assert_eq!(chain.timing, three.timing);
        assert_eq!(chain.warnings, three.warnings);
        assert_eq!(chain.facing_note, three.facing_note);
        assert_eq!(chain.chain.links(), &three.model.links[..]);
        assert_eq!(chain.planche_torque_nm[0], three.planche_torque_nm);
        assert_eq!(chain.greatest_flexion, None);
        for (c, f) in chain.frames.iter().zip(&three.frames) {
            let Frame { posture, loads, .. } = f;
            assert_eq!(c.joints, posture.joints().to_vec());
            assert_eq!(c.theta_rad, f.theta_rad.to_vec());
            assert_eq!(c.omega_rad_s, f.omega_rad_s.to_vec());
            assert_eq!(
                c.joint_angles_rad,
                vec![f.shoulder_angle_rad, f.hip_angle_rad]
            );
            assert_eq!(c.loads, loads.to_vec());
            assert!(close(c.cm.x, f.cm.x, 1.0) && close(c.cm.y, f.cm.y, 1.0));
            assert_eq!(c.pct_planche[0], f.shoulder_pct_planche);
            assert_eq!(
                c.balance_theta1_rad.is_some(),
                f.balance_theta1_rad.is_some()
            );
        }
        assert_eq!(chain.peak_pct_planche(0), {
            let p = three.shoulder_peak();
            (p.frame, p.pct_planche)
        });
        assert_eq!(
            chain.torque_impulse_nms(SHOULDER),
            three.shoulder_impulse_nms()
        );
        let mut view = chain.three_link_view();
        // The CM is summed in another order (below 1e-15 m), the rest is the same numbers.
        for (v, f) in view.frames.iter_mut().zip(&three.frames) {
            assert!(close(v.cm.x, f.cm.x, 1.0) && close(v.cm_angle_rad, f.cm_angle_rad, 1.0));
            (v.cm, v.cm_angle_rad, v.balance_theta1_rad) =
                (f.cm, f.cm_angle_rad, f.balance_theta1_rad);
        }
        assert_eq!(view, three);
    }

    #[test]
    fn bent_arms_leave_the_shoulder_and_hip_loads_to_the_trunk_and_legs() {
        // The elbow from straight to 110° at the middle of the press and back.
        let (trial, elbow) = motion(|t| {
            let u = ((t - 0.5) / 2.0).clamp(0.0, 1.0);
            180.0 - 70.0 * (PI * u).sin().powi(2)
        });
        let subject = Subject::new(65.0, dempster());
        let opts = AnalysisOptions {
            cutoff: CutoffChoice::None,
            ..Default::default()
        };
        let bent = analyze_chain(
            &ChainTrial::with_elbow(&trial, &elbow),
            Variation::BentArm,
            &subject,
            &opts,
        )
        .unwrap();
        // The three-link model takes the wrist-shoulder chord for a rigid arm: its own arm
        // loads are wrong, its shoulder and hip loads are not.
        let three = analyze(&trial, &subject, &opts).unwrap();
        assert_eq!(bent.load_index("shoulder"), Some(2));
        assert_eq!(bent.load_index("ankle"), None);
        for (b, t) in bent.frames.iter().zip(&three.frames) {
            for (joint, k) in [("shoulder", SHOULDER), ("hip", HIP)] {
                let l = &b.loads[bent.load_index(joint).unwrap()];
                let scale = t.loads[k].force_n.norm() + t.loads[k].torque_nm.abs();
                assert!(close(l.torque_nm, t.loads[k].torque_nm, scale), "{joint}");
                assert!(close(l.force_n.x, t.loads[k].force_n.x, scale), "{joint}");
            }
        }
        let q = bent.inner_index("elbow").unwrap();
        assert_eq!(q, 0);
        assert_eq!(bent.inner_index("shoulder"), Some(1));
        assert_eq!(bent.inner_index("hip"), Some(2));
        assert_eq!(bent.inner_index("wrist"), None);
        let g = bent.greatest_flexion.unwrap();
        assert!((bent.frames[g].joint_angles_rad[q].to_degrees() - 110.0).abs() < 0.1);
        assert!((bent.frames[g].time_s - 1.5).abs() <= 0.02);
        let lengths = &bent.measured_lengths_m;
        assert!((lengths[0] - 0.28).abs() < 1e-9 && (lengths[1] - 0.32).abs() < 1e-9);
        // The forearms and upper arms weigh what Dempster's arms do.
        let arms = bent.chain.links()[0].mass_kg + bent.chain.links()[1].mass_kg;
        assert!((arms - three.model.links[WRIST].mass_kg).abs() < 1e-9);
        // The view lumps the arms straight: Dempster's forearm-and-hand and upper-arm rows
        // put together give his whole arm's CM and radius of gyration to within 3 % of the
        // arm (docs/SEGMENTS.md).
        let view = bent.three_link_view();
        let (lumped, dempster_arms) = (view.model.links[WRIST], three.model.links[WRIST]);
        // Lumped by parallel axes: the CM of the two, each link's inertia moved to it.
        let [f, u] = [bent.chain.links()[0], bent.chain.links()[1]];
        let com = (f.mass_kg * f.com_m + u.mass_kg * (f.length_m + u.com_m)) / lumped.mass_kg;
        let inertia = f.inertia_kgm2
            + f.mass_kg * (f.com_m - com).powi(2)
            + u.inertia_kgm2
            + u.mass_kg * (f.length_m + u.com_m - com).powi(2);
        assert!((lumped.com_m - com).abs() < 1e-12);
        assert!((lumped.inertia_kgm2 - inertia).abs() < 1e-12);
        assert!((lumped.length_m - 0.6).abs() < 1e-9);
        assert!(
            (lumped.com_m - dempster_arms.com_m * 0.6 / dempster_arms.length_m).abs() < 0.03 * 0.6
        );
        assert_eq!(view.model.links[1..], three.model.links[1..]);
        assert_eq!(view.frames[40].loads[SHOULDER], bent.frames[40].loads[2]);
        assert_eq!(view.frames[40].theta_rad[0], bent.frames[40].theta_rad[0]);
        assert_eq!(
            view.frames[40].shoulder_angle_rad,
            bent.frames[40].joint_angles_rad[1]
        );
        assert_eq!(view.measured_lengths_m[0], lengths[0] + lengths[1]);
    }

    #[test]
    fn an_irregular_clock_is_resampled_with_a_warning() {
        let (mut trial, elbow) = motion(|_| 150.0);
        for (k, t) in trial.time_s.iter_mut().enumerate() {
            *t += if k % 2 == 1 { 0.004 } else { 0.0 };
        }
        let opts = AnalysisOptions {
            cutoff: CutoffChoice::None,
            ..Default::default()
        };
        let chain = ChainTrial::with_elbow(&trial, &elbow);
        let a = analyze_chain(
            &chain,
            Variation::BentArm,
            &Subject::new(65.0, dempster()),
            &opts,
        )
        .unwrap();
        assert!(
            a.warnings.iter().any(|w| w.starts_with(
                "the time steps vary from 0.0160 s to 0.0240 s: the trial was resampled"
            )),
            "{:?}",
            a.warnings
        );
        let step = a.frames[1].time_s - a.frames[0].time_s;
        assert!((step - 2.984 / 149.0).abs() < 1e-12, "{step}");
    }

    #[test]
    fn the_view_keeps_each_joints_own_cutoff() {
        let (trial, elbow) = motion(|t| {
            let u = ((t - 0.5) / 2.0).clamp(0.0, 1.0);
            180.0 - 40.0 * (PI * u).sin()
        });
        let opts = AnalysisOptions {
            cutoff: CutoffChoice::Auto,
            ..Default::default()
        };
        let a = analyze_chain(
            &ChainTrial::with_elbow(&trial, &elbow),
            Variation::BentArm,
            &Subject::new(65.0, dempster()),
            &opts,
        )
        .unwrap();
        let ChainCutoff::PerCoordinate(c) = &a.cutoff else {
            panic!("{:?}", a.cutoff)
        };
        assert_eq!(c.len(), 10);
        assert!(c.iter().any(|&hz| hz != c[0]), "{c:?}");
        let crate::analysis::CutoffUsed::PerCoordinate(v) = a.three_link_view().cutoff else {
            panic!("the view has the chain's cutoffs")
        };
        // Wrist, shoulder, hip and ankle: the chain's coordinates 0-1 and 4-9.
        assert_eq!(v, [c[0], c[1], c[4], c[5], c[6], c[7], c[8], c[9]]);
    }

    #[test]
    fn at_rest_the_elbow_holds_the_moment_of_the_body_beyond_it() {
        let (trial, elbow) = motion(|_| 120.0);
        let still = Trial {
            time_s: trial.time_s[..20].to_vec(),
            postures: vec![trial.postures[10]; 20],
        };
        let elbows = vec![elbow[10]; 20];
        let subject = Subject::new(65.0, dempster());
        let opts = AnalysisOptions {
            cutoff: CutoffChoice::None,
            ..Default::default()
        };
        let a = analyze_chain(
            &ChainTrial::with_elbow(&still, &elbows),
            Variation::BentArm,
            &subject,
            &opts,
        )
        .unwrap();
        let f = &a.frames[10];
        let links = a.chain.links();
        // T_j = g sum_{k >= j} m_k (c_k - P_j).x at rest: the joint holds gravity's moment.
        for j in 0..4 {
            let moment: f64 = (j..4)
                .map(|k| {
                    let c =
                        crate::center_of_mass::link_center(&links[k], f.joints[k], f.joints[k + 1]);
                    links[k].mass_kg * (c.x - f.joints[j].x)
                })
                .sum();
            assert!(
                (f.loads[j].torque_nm - G_M_S2 * moment).abs() < 1e-9,
                "joint {j}: {} against {}",
                f.loads[j].torque_nm,
                G_M_S2 * moment
            );
        }
        assert!((f.joint_angles_rad[0].to_degrees() - 120.0).abs() < 1e-9);
        let pct = 100.0 * f.loads[1].torque_nm / a.planche_torque_nm[0];
        assert_eq!(f.pct_planche[0], pct);
        assert!(a.planche_torque_nm.iter().all(|t| *t < 0.0));
    }

    #[test]
    fn a_chain_trial_of_the_wrong_shape_is_refused() {
        let (trial, elbow) = motion(|_| 180.0);
        let subject = Subject::new(65.0, dempster());
        let opts = AnalysisOptions::default();
        let pike = ChainTrial::from_trial(&trial);
        assert_eq!(
            analyze_chain(&pike, Variation::BentArm, &subject, &opts).unwrap_err(),
            AnalysisError::LengthMismatch {
                times: 5,
                postures: 4
            }
        );
        let mut broken = ChainTrial::with_elbow(&trial, &elbow);
        broken.postures[7].joints[1] = Vec2::new(f64::NAN, 0.0);
        assert_eq!(
            analyze_chain(&broken, Variation::BentArm, &subject, &opts).unwrap_err(),
            AnalysisError::NotFinite {
                frame: 7,
                coordinate: "elbow_x"
            }
        );
        broken.postures[7].joints[1] = broken.postures[7].joints[0];
        assert_eq!(
            analyze_chain(&broken, Variation::BentArm, &subject, &opts)
                .unwrap_err()
                .to_string(),
            "the forearms link has zero length at frame 7"
        );
    }
}
