//! Simulated presses (the paper's "Computer Simulation", after Dainis 1974): body
//! configurations and the time between them chosen by the researcher, the torques they
//! require computed by the model.
//!
//! A plan gives key postures (shoulder and hip joint angles at IP, GHJF, FP and optionally
//! in between) at key times, and a velocity profile. The trunk and leg segment angles
//! theta2, theta3 of the key postures are joined by that profile, so that with the
//! constant-velocity profile the trunk and legs turn at constant angular velocity within
//! each phase, as in the paper. The wrist angle is either solved at every instant from the
//! paper's Equation 2 so that the CM stays exactly above the wrist (or at a planned
//! horizontal offset), or given at the keys and joined by the same profile. The result is a
//! `Trial` of joint coordinates, analysed by the very code that analyses films.

use crate::analysis::{
    analyze, Analysis, AnalysisError, AnalysisOptions, CutoffChoice, Facing, Trial,
};
use crate::balance::{wrist_angle_for_cm_offset, wrist_angle_for_segments};
use crate::chain::{self, Chain};
use crate::chain_analysis::{analyze_chain, variation_chain, ChainAnalysis, ChainTrial};
use crate::phases::PhaseOptions;
use crate::posture::{segment_angles_from_joints, Posture};
use crate::profiles::{Curve, Profile, ProfileError};
use crate::segments::{BodyModel, Subject};
use crate::variation::Variation;
use crate::vec2::Vec2;
use std::f64::consts::{PI, TAU};
use std::fmt;

/// One planned body configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeyPosture {
    /// From IP, s.
    pub time_s: f64,
    pub shoulder_rad: f64,
    pub hip_rad: f64,
    /// The wrist angle theta1, used when the wrist is `Given`.
    pub wrist_rad: Option<f64>,
    /// Planned horizontal CM offset from the wrist, m (0: exactly above it), when balanced.
    pub cm_x_m: f64,
    /// The elbow angle of a variation whose chain has an elbow (`None`: straight, π); the
    /// pike press has none.
    pub elbow_rad: Option<f64>,
}

impl KeyPosture {
    pub fn new(time_s: f64, shoulder_rad: f64, hip_rad: f64) -> Self {
        KeyPosture {
            time_s,
            shoulder_rad,
            hip_rad,
            wrist_rad: None,
            cm_x_m: 0.0,
            elbow_rad: None,
        }
    }
}

/// How the wrist angle is set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WristControl {
    /// Solved at every instant to keep the CM at the planned offset (0: above the wrist).
    Balance,
    /// Given at every key posture and joined by the profile.
    Given,
}

/// A simulated press.
#[derive(Clone, Debug, PartialEq)]
pub struct PressPlan {
    /// In time order; the first is IP, the last FP.
    pub keys: Vec<KeyPosture>,
    /// Which key is GHJF.
    pub ghjf: usize,
    pub profile: Profile,
    pub wrist: WristControl,
    /// Time held still in IP before the movement and in FP after it, s.
    pub rest_before_s: f64,
    pub rest_after_s: f64,
    pub sample_rate_hz: f64,
}

impl PressPlan {
    /// The paper's simulation: IP, GHJF, FP postures (shoulder, hip; rad), the total time and
    /// the share of it before GHJF, the constant-velocity profile, balance solved.
    pub fn three_postures(
        ip: (f64, f64),
        ghjf: (f64, f64),
        fp: (f64, f64),
        total_time_s: f64,
        share_before_ghjf: f64,
    ) -> Self {
        PressPlan {
            keys: vec![
                KeyPosture::new(0.0, ip.0, ip.1),
                KeyPosture::new(share_before_ghjf * total_time_s, ghjf.0, ghjf.1),
                KeyPosture::new(total_time_s, fp.0, fp.1),
            ],
            ghjf: 1,
            profile: Profile::ConstantVelocity { edge_s: 0.5 },
            wrist: WristControl::Balance,
            rest_before_s: 0.5,
            rest_after_s: 0.5,
            sample_rate_hz: 100.0,
        }
    }

    pub fn total_time_s(&self) -> f64 {
        self.keys.last().map_or(0.0, |k| k.time_s) - self.keys.first().map_or(0.0, |k| k.time_s)
    }

    /// The same postures in another time: the keys up to GHJF squeezed or stretched
    /// uniformly into `share_before_ghjf * total_time_s`, the keys after it into the rest
    /// (how the paper's simulations took their own times, Table 2's parenthesized values).
    pub fn retimed(&self, total_time_s: f64, share_before_ghjf: f64) -> Self {
        let t0 = self.keys[0].time_s;
        let (t_g, t_f) = (self.keys[self.ghjf].time_s - t0, self.total_time_s());
        let (new_g, new_f) = (share_before_ghjf * total_time_s, total_time_s);
        let mut p = self.clone();
        for (i, k) in p.keys.iter_mut().enumerate() {
            let t = k.time_s - t0;
            k.time_s = if i <= self.ghjf {
                t * new_g / t_g
            } else {
                new_g + (t - t_g) * (new_f - new_g) / (t_f - t_g)
            };
        }
        p
    }

    /// The same plan with the hip angle at GHJF smaller by `reduction_rad`.
    pub fn with_ghjf_hip_reduced(&self, reduction_rad: f64) -> Self {
        let mut p = self.clone();
        p.keys[p.ghjf].hip_rad -= reduction_rad;
        p
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum SynthesisError {
    /// Fewer than three keys, GHJF first or last, or key times not increasing.
    BadKeys(String),
    /// Frame rate or rest times not positive and finite.
    BadTiming(String),
    /// The wrist is `Given` but key `key` has no wrist angle.
    MissingWrist {
        key: usize,
    },
    /// No wrist angle with the hands below the shoulders puts the CM where planned.
    Unbalanceable {
        key: Option<usize>,
        time_s: f64,
    },
    Profile(ProfileError),
    Analysis(AnalysisError),
}

impl fmt::Display for SynthesisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SynthesisError::BadKeys(m) | SynthesisError::BadTiming(m) => f.write_str(m),
            SynthesisError::MissingWrist { key } => write!(f, "key posture {key} has no wrist angle, which a plan with a given wrist needs"),
            SynthesisError::Unbalanceable { key: Some(k), time_s } => write!(
                f,
                "key posture {k} (t = {time_s:.3} s) cannot be balanced: no wrist angle with the arms above the hands puts the CM at the planned place over the wrist"
            ),
            SynthesisError::Unbalanceable { key: None, time_s } => {
                write!(f, "at t = {time_s:.3} s the planned postures cannot be balanced over the wrist with the arms above the hands")
            }
            SynthesisError::Profile(e) => write!(f, "{e}"),
            SynthesisError::Analysis(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for SynthesisError {}

/// A synthesized press and the times (s, in the trial's clock) of its phase events.
#[derive(Clone, Debug, PartialEq)]
pub struct SynthesizedPress {
    pub trial: Trial,
    pub ip_time_s: f64,
    pub ghjf_time_s: f64,
    pub fp_time_s: f64,
}

fn check_plan(plan: &PressPlan) -> Result<(), SynthesisError> {
    let n = plan.keys.len();
    if n < 3 || plan.ghjf == 0 || plan.ghjf >= n - 1 {
        return Err(SynthesisError::BadKeys(format!(
            "a plan needs IP, GHJF and FP with GHJF strictly between them ({n} keys, GHJF at {})",
            plan.ghjf
        )));
    }
    if let Some(k) = plan
        .keys
        .windows(2)
        .position(|w| !(w[1].time_s > w[0].time_s))
    {
        return Err(SynthesisError::BadKeys(format!(
            "key times must increase: key {} at {} s is not after key {k} at {} s",
            k + 1,
            plan.keys[k + 1].time_s,
            plan.keys[k].time_s
        )));
    }
    let finite = |x: f64| x.is_finite() && x >= 0.0;
    if !(plan.sample_rate_hz.is_finite() && plan.sample_rate_hz > 0.0)
        || !finite(plan.rest_before_s)
        || !finite(plan.rest_after_s)
    {
        return Err(SynthesisError::BadTiming(
            "the sample rate must be positive and the rest times zero or more".into(),
        ));
    }
    Ok(())
}

/// Builds the press of a plan for a body model.
pub fn synthesize(model: &BodyModel, plan: &PressPlan) -> Result<SynthesizedPress, SynthesisError> {
    check_plan(plan)?;
    let t0 = plan.keys[0].time_s;
    let knots: Vec<f64> = plan.keys.iter().map(|k| k.time_s - t0).collect();
    // Segment angles of each key posture, continuous through the plan.
    let mut key_theta = Vec::with_capacity(plan.keys.len());
    for (i, k) in plan.keys.iter().enumerate() {
        let theta1 = match plan.wrist {
            WristControl::Given => k.wrist_rad.ok_or(SynthesisError::MissingWrist { key: i })?,
            WristControl::Balance => {
                wrist_angle_for_cm_offset(model, k.shoulder_rad, k.hip_rad, k.cm_x_m)
                    .filter(|t| t.sin() > 0.0)
                    .ok_or(SynthesisError::Unbalanceable {
                        key: Some(i),
                        time_s: knots[i],
                    })?
            }
        };
        key_theta.push(segment_angles_from_joints(
            theta1,
            k.shoulder_rad,
            k.hip_rad,
        ));
    }
    let curve = |values: Vec<f64>| {
        Curve::new(plan.profile, &knots, &values).map_err(SynthesisError::Profile)
    };
    let theta_curves: Vec<Curve> = (0..3)
        .map(|i| curve(key_theta.iter().map(|t| t[i]).collect()))
        .collect::<Result<_, _>>()?;
    let cm_x = curve(plan.keys.iter().map(|k| k.cm_x_m).collect())?;

    let duration = plan.rest_before_s + knots[knots.len() - 1] + plan.rest_after_s;
    let frames = (duration * plan.sample_rate_hz).round() as usize + 1;
    let lengths = model.links.map(|l| l.length_m);
    let mut trial = Trial {
        time_s: Vec::with_capacity(frames),
        postures: Vec::with_capacity(frames),
    };
    for f in 0..frames {
        let t = f as f64 / plan.sample_rate_hz;
        let tp = t - plan.rest_before_s;
        let (theta2, theta3) = (theta_curves[1].eval(tp).0, theta_curves[2].eval(tp).0);
        let theta1 = match plan.wrist {
            WristControl::Given => theta_curves[0].eval(tp).0,
            WristControl::Balance => {
                wrist_angle_for_segments(model, theta2, theta3, cm_x.eval(tp).0).ok_or(
                    SynthesisError::Unbalanceable {
                        key: None,
                        time_s: tp,
                    },
                )?
            }
        };
        trial.time_s.push(t);
        trial.postures.push(Posture::from_angles(
            Vec2::ZERO,
            [theta1, theta2, theta3],
            lengths,
        ));
    }
    let at = |k: usize| plan.rest_before_s + knots[k];
    Ok(SynthesizedPress {
        trial,
        ip_time_s: at(0),
        ghjf_time_s: at(plan.ghjf),
        fp_time_s: at(knots.len() - 1),
    })
}

/// Synthesizes a press for `subject` with link lengths `lengths_m` and analyses it like a
/// film, without filtering (the coordinates are exact), with its phases at the planned keys.
pub fn simulate(
    subject: &Subject,
    lengths_m: [f64; 3],
    plan: &PressPlan,
) -> Result<Analysis, SynthesisError> {
    let mut subject = subject.clone();
    let model = subject
        .body_model(lengths_m)
        .map_err(|e| SynthesisError::Analysis(AnalysisError::Segment(e)))?;
    for (o, l) in subject.overrides.iter_mut().zip(model.links) {
        o.length_m = Some(l.length_m);
    }
    let press = synthesize(&model, plan)?;
    let opts = as_planned(press.ip_time_s, press.ghjf_time_s, press.fp_time_s);
    analyze(&press.trial, &subject, &opts).map_err(SynthesisError::Analysis)
}

/// How a simulation is analysed: its coordinates exact (no filtering), facing +x, its phases
/// at the planned times (s).
fn as_planned(ip_time_s: f64, ghjf_time_s: f64, fp_time_s: f64) -> AnalysisOptions {
    AnalysisOptions {
        cutoff: CutoffChoice::None,
        facing: Facing::PositiveX,
        phases: PhaseOptions {
            ip_time_s: Some(ip_time_s),
            ghjf_time_s: Some(ghjf_time_s),
            fp_time_s: Some(fp_time_s),
            ..Default::default()
        },
    }
}

/// The shoulder and hip joint angles of a straight handstand, rad.
pub const HANDSTAND: (f64, f64) = (PI, PI);

/// Presses that end with the shoulder and hip both at least this open (rad, 165°) reached
/// the handstand.
pub const COMPLETED_ANGLE_RAD: f64 = 165.0 * PI / 180.0;

/// Share of the time after GHJF that a simulation gives a press that did not complete: the
/// paper's completed simulations spent 63-67 % of the press there.
pub const SHARE_AFTER_GHJF_IF_INCOMPLETE: f64 = 0.65;

/// The paper's per-gymnast simulation: a smooth press through the film's postures at IP,
/// GHJF and FP with the film's timing, constant-velocity profile, balance solved. A press
/// that did not reach the handstand is simulated to a straight handstand instead, keeping
/// the film's time to GHJF and giving the rest `SHARE_AFTER_GHJF_IF_INCOMPLETE` of the total
/// (as the paper's fifth simulation "deviated thereafter to allow completion").
/// Returns the plan and whether the film completed; None if the film lacks a phase event.
pub fn plan_like(film: &Analysis, sample_rate_hz: f64) -> Option<(PressPlan, bool)> {
    let phases = film.press_phases()?;
    let at = |k: usize| {
        (
            film.frames[k].shoulder_angle_rad,
            film.frames[k].hip_angle_rad,
        )
    };
    let fp = at(phases.fp);
    let completed = fp.0 >= COMPLETED_ANGLE_RAD && fp.1 >= COMPLETED_ANGLE_RAD;
    let t = |k: usize| film.frames[k].time_s;
    let before = t(phases.ghjf) - t(phases.ip);
    let (total, fp_target) = if completed {
        (t(phases.fp) - t(phases.ip), fp)
    } else {
        (before / (1.0 - SHARE_AFTER_GHJF_IF_INCOMPLETE), HANDSTAND)
    };
    let mut plan = PressPlan::three_postures(
        at(phases.ip),
        at(phases.ghjf),
        fp_target,
        total,
        before / total,
    );
    plan.sample_rate_hz = sample_rate_hz;
    Some((plan, completed))
}

/// The share of the arms' length (wrist to shoulder) below the elbow when a plan gives only
/// the arms' length: Winter's forearm and upper arm lengths, 0.146 and 0.186 of stature
/// (Winter 2009, Figure 4.1, after Drillis and Contini 1966).
pub const FOREARM_SHARE_OF_ARMS: f64 = 0.146 / (0.146 + 0.186);

/// The link lengths of `variation`'s chain from the three links' (arms, trunk, legs): the
/// arms split at the elbow by [`FOREARM_SHARE_OF_ARMS`] where the chain has one.
pub fn split_arms(variation: Variation, lengths_m: [f64; 3]) -> Vec<f64> {
    let [arms, trunk, legs] = lengths_m;
    match variation.joint_index("elbow") {
        Some(_) => vec![
            FOREARM_SHARE_OF_ARMS * arms,
            (1.0 - FOREARM_SHARE_OF_ARMS) * arms,
            trunk,
            legs,
        ],
        None => lengths_m.to_vec(),
    }
}

/// A synthesized press on a variation's chain and the times (s) of its phase events.
#[derive(Clone, Debug, PartialEq)]
pub struct SynthesizedChainPress {
    pub trial: ChainTrial,
    pub ip_time_s: f64,
    pub ghjf_time_s: f64,
    pub fp_time_s: f64,
}

/// Builds the press of a plan on the chain of `variation` ([`synthesize`] on any chain the
/// variations have): the trunk's and the legs' segment angles of the key postures joined by
/// the plan's profile, and so is every joint between the wrist and the shoulder (the elbow,
/// from the keys' `elbow_rad`, straight where a key gives none); the wrist angle solved at
/// every instant so that the CM is at the planned offset
/// ([`balance::chain_wrist_angle_for_segments`](crate::balance::chain_wrist_angle_for_segments)),
/// or given at the keys and joined too. With the elbow straight throughout, the bent-arm
/// chain makes the pike press's motion.
pub fn synthesize_chain(
    chain: &Chain,
    variation: Variation,
    plan: &PressPlan,
) -> Result<SynthesizedChainPress, SynthesisError> {
    check_plan(plan)?;
    let shoulder = variation
        .joint_index("shoulder")
        .expect("every chain has a shoulder");
    let links = chain.links();
    let t0 = plan.keys[0].time_s;
    let knots: Vec<f64> = plan.keys.iter().map(|k| k.time_s - t0).collect();
    // Inner joint angles of each key, pin side first: the arm's joints, then S and H.
    let arm_joints = |k: &KeyPosture| -> Vec<f64> {
        variation.inner_joints()[..shoulder - 1]
            .iter()
            .map(|j| match *j {
                // The chain's q of a joint measured on its flexion side.
                "elbow" => TAU - k.elbow_rad.unwrap_or(PI),
                other => unreachable!("no plan angle for the {other}"),
            })
            .collect()
    };
    let mut key_theta = Vec::with_capacity(plan.keys.len());
    for (i, k) in plan.keys.iter().enumerate() {
        let mut inner = arm_joints(k);
        inner.extend([k.shoulder_rad, k.hip_rad]);
        let theta1 = match plan.wrist {
            WristControl::Given => k.wrist_rad.ok_or(SynthesisError::MissingWrist { key: i })?,
            WristControl::Balance => {
                let unbalanceable = SynthesisError::Unbalanceable {
                    key: Some(i),
                    time_s: knots[i],
                };
                let th = crate::balance::chain_wrist_angle_for_cm_offset(links, &inner, k.cm_x_m)
                    .ok_or(unbalanceable.clone())?;
                // The arms above the hands: the shoulder above the wrist.
                let at = chain.posture(Vec2::ZERO, &chain::segment_angles_from_joints(th, &inner));
                if at.joints[shoulder].y <= 0.0 {
                    return Err(unbalanceable);
                }
                th
            }
        };
        key_theta.push(chain::segment_angles_from_joints(theta1, &inner));
    }
    let curve = |values: Vec<f64>| {
        Curve::new(plan.profile, &knots, &values).map_err(SynthesisError::Profile)
    };
    let theta_curves: Vec<Curve> = (0..links.len())
        .map(|i| curve(key_theta.iter().map(|t| t[i]).collect()))
        .collect::<Result<_, _>>()?;
    let arm_curves: Vec<Curve> = (0..shoulder - 1)
        .map(|j| curve(plan.keys.iter().map(|k| arm_joints(k)[j]).collect()))
        .collect::<Result<_, _>>()?;
    let cm_x = curve(plan.keys.iter().map(|k| k.cm_x_m).collect())?;

    let duration = plan.rest_before_s + knots[knots.len() - 1] + plan.rest_after_s;
    let frames = (duration * plan.sample_rate_hz).round() as usize + 1;
    let mut trial = ChainTrial {
        time_s: Vec::with_capacity(frames),
        postures: Vec::with_capacity(frames),
    };
    for f in 0..frames {
        let t = f as f64 / plan.sample_rate_hz;
        let tp = t - plan.rest_before_s;
        let arm: Vec<f64> = arm_curves.iter().map(|c| c.eval(tp).0).collect();
        let distal: Vec<f64> = theta_curves[shoulder..]
            .iter()
            .map(|c| c.eval(tp).0)
            .collect();
        let theta1 = match plan.wrist {
            WristControl::Given => theta_curves[0].eval(tp).0,
            WristControl::Balance => crate::balance::chain_wrist_angle_for_segments(
                links,
                &arm,
                &distal,
                cm_x.eval(tp).0,
            )
            .ok_or(SynthesisError::Unbalanceable {
                key: None,
                time_s: tp,
            })?,
        };
        let mut theta = chain::segment_angles_from_joints(theta1, &arm);
        theta.extend(distal);
        trial.time_s.push(t);
        trial.postures.push(chain.posture(Vec2::ZERO, &theta));
    }
    let at = |k: usize| plan.rest_before_s + knots[k];
    Ok(SynthesizedChainPress {
        trial,
        ip_time_s: at(0),
        ghjf_time_s: at(plan.ghjf),
        fp_time_s: at(knots.len() - 1),
    })
}

/// [`simulate`] on the chain of `variation`: the press of `plan` for `subject` with the
/// chain's link lengths `lengths_m` (pin first), analysed like a film without filtering, its
/// phases at the planned keys. [`split_arms`] gives a bent-arm chain's lengths from the
/// three links'.
pub fn simulate_chain(
    subject: &Subject,
    variation: Variation,
    lengths_m: &[f64],
    plan: &PressPlan,
) -> Result<ChainAnalysis, SynthesisError> {
    let mut subject = subject.clone();
    let n = lengths_m.len();
    let arms: f64 = lengths_m[..n - 2].iter().sum();
    let model = subject
        .body_model([arms, lengths_m[n - 2], lengths_m[n - 1]])
        .map_err(|e| SynthesisError::Analysis(AnalysisError::Segment(e)))?;
    for (o, l) in subject.overrides.iter_mut().zip(model.links) {
        o.length_m = Some(l.length_m);
    }
    if n > 3 {
        // The chain splits the arms: their lengths are `lengths_m`'s, the rest the table's.
        subject.overrides[0] = Default::default();
    }
    let mut chain_lengths = lengths_m.to_vec();
    chain_lengths[n - 2] = model.links[1].length_m;
    chain_lengths[n - 1] = model.links[2].length_m;
    let mut warnings = Vec::new();
    let chain = variation_chain(variation, &subject, &chain_lengths, &mut warnings)
        .map_err(SynthesisError::Analysis)?;
    let press = synthesize_chain(&chain, variation, plan)?;
    let opts = as_planned(press.ip_time_s, press.ghjf_time_s, press.fp_time_s);
    analyze_chain(&press.trial, variation, &subject, &opts).map_err(SynthesisError::Analysis)
}
