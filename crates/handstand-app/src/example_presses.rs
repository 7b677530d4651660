//! The five SYNTHETIC example presses shipped in `examples/`, modeled on what Prassas (1988)
//! reports of his five gymnasts. No public recording of a press exists: these are generated
//! by the model itself (`handstand make-examples`), never measured.
//!
//! Each press is designed by optimization (`handstand::example_design`, docs/EXAMPLES.md):
//! the shoulder and hip angles of least shoulder effort, with a penalty on the torque after
//! GHJF, under what the paper's Results and Discussion say of its films:
//! - the film's timing of Table 2 (total time, share before GHJF; `handstand::paper`);
//! - straight arms and flexed hips, from an L-support (IP) through a pike (GHJF) to the
//!   handstand (FP), the postures docs/MODEL.md §1 describes (Table 1's values were lost);
//! - the trunk's angular speed largest before GHJF; the legs' fairly constant over 20-50 %
//!   of the movement, peaking in its last fourth, and back to zero at FP (Figure 3);
//! - the CM a few centimetres behind the wrist before GHJF and in front after (Figures 4
//!   and 5), rising throughout;
//! - subject 5 in a semi-straight body (hip near 75° at GHJF, the shoulder 100° open), with
//!   a rapid hip extension right after GHJF while the shoulders lag, so that the press stops
//!   short of the handstand (Figure 8);
//!
//! then a ripple on trunk and leg angles, differing between the gymnasts: the "fluctuations"
//! that the paper reads as less smooth execution (the same angle on trunk and legs, so that
//! the hip angle, and with it GHJF, is untouched); sampled at 32 frames/s, as the paper's
//! film, with 3 mm of Gaussian digitizing noise on every coordinate from a fixed seed, so
//! that the files are reproducible to the byte.

use handstand::analysis::{analyze, AnalysisOptions, Trial};
use handstand::balance::{wrist_angle_for_cm_offset, wrist_angle_for_segments};
use handstand::chain_analysis::{variation_chain, ChainTrial};
use handstand::example_design::{DesignProblem, DesignedPress};
use handstand::paper::{PaperTiming, TABLE2};
use handstand::posture::segment_angles_from_joints;
use handstand::profiles::Profile;
use handstand::segments::{dempster, BodyModel, Subject};
use handstand::synthesis::{
    split_arms, synthesize, synthesize_chain, KeyPosture, PressPlan, WristControl,
};
use handstand::uncertainty::SplitMix64;
use handstand::variation::Variation;
use handstand::vec2::Vec2;
use std::f64::consts::PI;

/// One synthetic gymnast.
pub struct ExampleGymnast {
    pub id: &'static str,
    pub description: &'static str,
    pub mass_kg: f64,
    /// Arms (wrist to shoulder), trunk (shoulder to hip), legs (hip to ankle), m.
    pub lengths_m: [f64; 3],
    /// The film's timing, Table 2 of the paper.
    pub timing: PaperTiming,
    /// (shoulder, hip) joint angles in degrees at IP and FP.
    pub ip_deg: (f64, f64),
    pub fp_deg: (f64, f64),
    /// The hip joint angle at GHJF, degrees.
    pub ghjf_hip_deg: f64,
    /// The least shoulder joint angle at GHJF, degrees (`None`: the least effort's): open
    /// enough that the study's smooth simulation through the film's postures peaks where
    /// the paper's do (before GHJF; for subject 5, below the film after GHJF).
    pub ghjf_shoulder_least_deg: Option<f64>,
    /// A failed press's hip extension: the hip within 5° of FP's this share of the time
    /// from GHJF to FP after GHJF (`None`: a completed press).
    pub hip_open_by: Option<f64>,
    /// A failed press's lagging shoulder: at most this angle (degrees) until the hip is open.
    pub shoulder_lag_deg: Option<f64>,
    /// Ripple on the trunk and leg angles: amplitude (degrees) and cycles over the press.
    pub fluctuation: (f64, f64),
    /// Largest horizontal CM offset from the wrist before GHJF (negative: behind) and after, m.
    pub cm_behind_m: f64,
    pub cm_front_m: f64,
    pub seed: u64,
}

pub const DIGITIZING_NOISE_M: f64 = 0.003;
pub const FRAME_RATE_HZ: f64 = 32.0;
pub const REST_S: f64 = 0.5;
/// Spacing of the plan's key postures, s: dense enough that the quintic spline through them
/// follows the designed press (whose content lies below 2 Hz).
const KEY_SPACING_S: f64 = 0.125;
/// The shoulder angle at GHJF of the design's starting guess, degrees.
const GUESS_GHJF_SHOULDER_DEG: f64 = 110.0;
/// Largest shift, in frames, of the planned times to meet Table 2's timing as the analysis
/// detects it.
const CALIBRATION_FRAMES: i32 = 8;
/// Most designs of one press, each in the times moved by what the analysis of the last
/// missed of Table 2's.
const DESIGN_ROUNDS: usize = 5;

pub const GYMNASTS: [ExampleGymnast; 5] = [
    ExampleGymnast {
        id: "subject1",
        description: "modeled on subject 1 (international competitor): 6 s, 37 % to GHJF",
        mass_kg: 68.0,
        lengths_m: [0.60, 0.53, 0.92],
        timing: TABLE2[0].film,
        ip_deg: (12.0, 88.0),
        fp_deg: (178.0, 178.0),
        ghjf_hip_deg: 38.0,
        ghjf_shoulder_least_deg: None,
        hip_open_by: None,
        shoulder_lag_deg: None,
        fluctuation: (1.0, 8.0),
        cm_behind_m: -0.025,
        cm_front_m: 0.02,
        seed: 1,
    },
    ExampleGymnast {
        id: "subject2",
        description: "modeled on subject 2 (college competitor): 5.5 s, 33 % to GHJF",
        mass_kg: 72.0,
        lengths_m: [0.62, 0.55, 0.95],
        timing: TABLE2[1].film,
        ip_deg: (8.0, 95.0),
        fp_deg: (177.0, 176.0),
        ghjf_hip_deg: 40.0,
        ghjf_shoulder_least_deg: None,
        hip_open_by: None,
        shoulder_lag_deg: None,
        fluctuation: (1.2, 7.5),
        cm_behind_m: -0.03,
        cm_front_m: 0.025,
        seed: 2,
    },
    ExampleGymnast {
        id: "subject3",
        description: "modeled on subject 3 (acrobat, the best press): 6 s, 35 % to GHJF",
        mass_kg: 60.0,
        lengths_m: [0.57, 0.50, 0.86],
        timing: TABLE2[2].film,
        ip_deg: (15.0, 80.0),
        fp_deg: (179.0, 179.0),
        ghjf_hip_deg: 30.0,
        ghjf_shoulder_least_deg: Some(145.0),
        hip_open_by: None,
        shoulder_lag_deg: None,
        fluctuation: (0.8, 7.0),
        cm_behind_m: -0.03,
        cm_front_m: 0.025,
        seed: 3,
    },
    ExampleGymnast {
        id: "subject4",
        description: "modeled on subject 4 (college competitor, the least smooth of the three the paper plots): 5.3 s, 28 % to GHJF",
        mass_kg: 70.0,
        lengths_m: [0.61, 0.54, 0.93],
        timing: TABLE2[3].film,
        ip_deg: (10.0, 92.0),
        fp_deg: (176.0, 177.0),
        ghjf_hip_deg: 48.0,
        ghjf_shoulder_least_deg: Some(130.0),
        hip_open_by: None,
        shoulder_lag_deg: None,
        fluctuation: (0.9, 5.0),
        cm_behind_m: -0.035,
        cm_front_m: 0.03,
        seed: 4,
    },
    ExampleGymnast {
        id: "subject5",
        description: "modeled on subject 5 (novice, failed press: semi-straight body, rapid badly timed hip extension after GHJF): 3.7 s, 43 % to GHJF",
        mass_kg: 66.0,
        lengths_m: [0.60, 0.54, 0.92],
        timing: TABLE2[4].film,
        ip_deg: (15.0, 100.0),
        fp_deg: (130.0, 178.0),
        ghjf_hip_deg: 75.0,
        ghjf_shoulder_least_deg: Some(100.0),
        hip_open_by: Some(0.15),
        shoulder_lag_deg: Some(105.0),
        fluctuation: (1.5, 4.5),
        cm_behind_m: -0.03,
        cm_front_m: 0.04,
        seed: 5,
    },
];

impl ExampleGymnast {
    pub fn subject(&self) -> Subject {
        let mut s = Subject::new(self.mass_kg, dempster());
        for (o, l) in s.overrides.iter_mut().zip(self.lengths_m) {
            o.length_m = Some(l);
        }
        s
    }

    fn model(&self) -> Result<BodyModel, String> {
        self.subject()
            .body_model(self.lengths_m)
            .map_err(|e| format!("{}: {e}", self.id))
    }

    /// Table 2's film times: IP to FP and IP to GHJF, s.
    fn paper_times_s(&self) -> (f64, f64) {
        let total = self.timing.total_time_s;
        (total, total * self.timing.share_before_ghjf())
    }

    /// The design problem of this gymnast's press in the given times (module doc).
    pub fn design_problem(&self, total: f64, tg: f64) -> Result<DesignProblem, String> {
        let d = f64::to_radians;
        Ok(DesignProblem {
            model: self.model()?,
            total_time_s: total,
            ghjf_time_s: tg,
            ip_rad: (d(self.ip_deg.0), d(self.ip_deg.1)),
            fp_rad: (d(self.fp_deg.0), d(self.fp_deg.1)),
            ghjf_hip_rad: d(self.ghjf_hip_deg),
            guess_ghjf_shoulder_rad: d(self
                .ghjf_shoulder_least_deg
                .map_or(GUESS_GHJF_SHOULDER_DEG, |l| l.max(GUESS_GHJF_SHOULDER_DEG))),
            ghjf_shoulder_least_rad: self.ghjf_shoulder_least_deg.map(d),
            cm_behind_m: self.cm_behind_m.abs(),
            cm_front_m: self.cm_front_m,
            hip_open_by_s: self.hip_open_by.map(|f| tg + f * (total - tg)),
            shoulder_lag_rad: self.shoulder_lag_deg.map(d),
        })
    }

    /// The plan of this gymnast's press, at 32 frames/s: key postures every
    /// `KEY_SPACING_S` (and at GHJF) on the designed press with the ripple of its
    /// fluctuations on trunk and legs alike, joined by the minimum-jerk spline, the wrist
    /// solved for the planned CM offset.
    fn plan(&self, design: &DesignedPress) -> Result<PressPlan, String> {
        let model = self.model()?;
        let err = |what: &str| format!("{}: {what}", self.id);
        let (total, tg) = (design.problem.total_time_s, design.problem.ghjf_time_s);
        let (amp, cycles) = (self.fluctuation.0.to_radians(), self.fluctuation.1);
        let ripple =
            |t: f64| amp * (PI * t / total).sin().powi(2) * (2.0 * PI * cycles * t / total).sin();
        let key = |t: f64| -> Result<KeyPosture, String> {
            let (s, h, x) = design.posture_at(t);
            let theta1 = wrist_angle_for_cm_offset(&model, s, h, x)
                .ok_or_else(|| err(&format!("t = {t:.3} s cannot be balanced")))?;
            let [_, theta2, theta3] = segment_angles_from_joints(theta1, s, h);
            let (theta2, theta3) = (theta2 + ripple(t), theta3 + ripple(t));
            let theta1 = wrist_angle_for_segments(&model, theta2, theta3, x)
                .ok_or_else(|| err(&format!("t = {t:.3} s cannot be balanced")))?;
            Ok(KeyPosture {
                cm_x_m: x,
                ..KeyPosture::new(t, theta1 + PI - theta2, theta2 + PI - theta3)
            })
        };
        let spaced = |t0: f64, t1: f64| {
            let n = ((t1 - t0) / KEY_SPACING_S).ceil() as usize;
            (0..n).map(move |k| t0 + (t1 - t0) * k as f64 / n as f64)
        };
        let mut keys = spaced(0.0, tg).map(key).collect::<Result<Vec<_>, _>>()?;
        let ghjf = keys.len();
        for t in spaced(tg, total).chain([total]) {
            keys.push(key(t)?);
        }
        Ok(PressPlan {
            keys,
            ghjf,
            profile: Profile::MinimumJerk,
            wrist: WristControl::Balance,
            rest_before_s: REST_S,
            rest_after_s: REST_S,
            sample_rate_hz: FRAME_RATE_HZ,
        })
    }

    /// IP to FP and IP to GHJF (s) as the default analysis (2 Hz) finds them in `trial`.
    fn detected_times_s(&self, trial: &Trial) -> Result<Option<(f64, f64)>, String> {
        let a = analyze(trial, &self.subject(), &AnalysisOptions::default())
            .map_err(|e| format!("{}: {e}", self.id))?;
        Ok(a.timing
            .total_time_s
            .zip(a.timing.pct_ip_to_ghjf)
            .map(|(total, pct)| (total, total * pct / 100.0)))
    }

    /// The digitized press: the designed press planned to Table 2's timing as the analysis
    /// finds it. The phase criteria (docs/PHASES.md) find IP, GHJF and FP on the filtered,
    /// noisy coordinates, off the designed start, pike and stop (the press starts and stops
    /// gently into the noise). So the press is designed again in times moved by what the
    /// analysis missed, up to `DESIGN_ROUNDS` times; then its plan is retimed (its keys
    /// before and after GHJF stretched uniformly) by whole frames, up to
    /// `CALIBRATION_FRAMES` either way, nearest first, until the analysis finds the paper's
    /// times to within half a frame; failing that, the plan found nearest.
    pub fn trial(&self) -> Result<Trial, String> {
        let target = self.paper_times_s();
        let frame = 1.0 / FRAME_RATE_HZ;
        let miss = |found: (f64, f64)| (target.0 - found.0).abs().max((target.1 - found.1).abs());
        let mut times = target;
        // The round whose analysis came nearest Table 2's times.
        let mut nearest: Option<(f64, (f64, f64), PressPlan)> = None;
        for _ in 0..DESIGN_ROUNDS {
            let problem = self.design_problem(times.0, times.1)?;
            let design =
                DesignedPress::design(&problem).map_err(|e| format!("{}: {e}", self.id))?;
            let p = self.plan(&design)?;
            let Some(found) = self.detected_times_s(&self.digitized(&p)?)? else {
                break;
            };
            let missed = miss(found);
            if nearest.as_ref().is_none_or(|b| missed < b.0) {
                nearest = Some((missed, times, p));
            }
            if missed <= 0.5 * frame {
                break;
            }
            times = (times.0 + target.0 - found.0, times.1 + target.1 - found.1);
        }
        let Some((_, planned_times, plan)) = nearest else {
            return Err(format!(
                "{}: the analysis finds no press in its design",
                self.id
            ));
        };
        let n = CALIBRATION_FRAMES;
        let mut offsets: Vec<(i32, i32)> = (-n..=n)
            .flat_map(|a| (-n..=n).map(move |b| (a, b)))
            .collect();
        offsets.sort_by_key(|&(a, b)| (a.abs().max(b.abs()), a.abs() + b.abs()));
        let mut best: Option<(f64, Trial)> = None;
        for (dt, dg) in offsets {
            let planned = (
                planned_times.0 + dt as f64 * frame,
                planned_times.1 + dg as f64 * frame,
            );
            let trial = self.digitized(&plan.retimed(planned.0, planned.1 / planned.0))?;
            let Some(found) = self.detected_times_s(&trial)? else {
                continue;
            };
            let worst = miss(found);
            if best.as_ref().is_none_or(|b| worst < b.0) {
                best = Some((worst, trial));
            }
            if worst <= 0.5 * frame {
                break;
            }
        }
        match best {
            Some((_, trial)) => Ok(trial),
            None => self.digitized(&plan),
        }
    }

    /// The plan's exact coordinates plus the digitizing noise.
    fn digitized(&self, plan: &PressPlan) -> Result<Trial, String> {
        let model = self.model()?;
        let mut trial = synthesize(&model, plan)
            .map_err(|e| format!("{}: {e}", self.id))?
            .trial;
        let mut rng = SplitMix64::new(self.seed);
        for p in &mut trial.postures {
            let mut j = p.joints();
            for v in &mut j {
                *v += Vec2::new(gaussian(&mut rng), gaussian(&mut rng)) * DIGITIZING_NOISE_M;
            }
            *p = handstand::posture::Posture::from_joints(j);
        }
        Ok(trial)
    }

    pub fn header_comments(&self) -> Vec<String> {
        vec![
            "SYNTHETIC press handstand, not a measurement.".into(),
            format!("Generated by `handstand make-examples` (crates/handstand-app/src/example_presses.rs), {}.", self.description),
            format!("Model press sampled at {FRAME_RATE_HZ} frames/s plus {} mm Gaussian digitizing noise (seed {}); metres, gymnast facing +x.", DIGITIZING_NOISE_M * 1000.0, self.seed),
        ]
    }

    pub fn subject_toml(&self) -> String {
        let [a, t, l] = self.lengths_m;
        format!(
            "# SYNTHETIC gymnast for examples/{id}.csv ({desc}).\nname = \"{id} (synthetic)\"\nmass_kg = {m:.1}\ntable = \"dempster\"\n\n[arms]\nlength_m = {a:.2}\n\n[trunk]\nlength_m = {t:.2}\n\n[legs]\nlength_m = {l:.2}\n",
            id = self.id,
            desc = self.description,
            m = self.mass_kg
        )
    }
}

/// The SYNTHETIC bent-arm press of `examples/bent-arm/` (`--variation bent-arm`): subject 1's
/// body and timing (68 kg, arms 0.60 m split at the elbow by Winter's proportions, 6 s, 37 %
/// to GHJF), from the L-support to the handstand through a pike with the elbows bent to
/// `BENT_ARM_ELBOW_DEG` at GHJF, straight at IP and FP; joined at constant velocity within
/// each phase (the paper's simulation), the CM above the wrist, at 32 frames/s with 3 mm of
/// digitizing noise.
pub struct BentArmExample;

/// The elbow angle of the bent-arm example at GHJF, degrees (180 straight).
pub const BENT_ARM_ELBOW_DEG: f64 = 110.0;

/// The seed of the bent-arm example's noise.
const BENT_ARM_SEED: u64 = 6;

impl BentArmExample {
    pub const ID: &'static str = "press";
    pub const FOLDER: &'static str = "bent-arm";

    fn gymnast() -> &'static ExampleGymnast {
        &GYMNASTS[0]
    }

    /// The plan: the shoulder and hip of subject 1's IP and FP, the paper's GHJF pike
    /// (S 140°, H 38°), the elbow bent at GHJF.
    pub fn plan() -> PressPlan {
        let g = Self::gymnast();
        let d = f64::to_radians;
        let mut plan = PressPlan::three_postures(
            (d(g.ip_deg.0), d(g.ip_deg.1)),
            (d(140.0), d(g.ghjf_hip_deg)),
            (d(g.fp_deg.0), d(g.fp_deg.1)),
            g.timing.total_time_s,
            g.timing.pct_ip_to_ghjf / 100.0,
        );
        plan.keys[plan.ghjf].elbow_rad = Some(d(BENT_ARM_ELBOW_DEG));
        plan.rest_before_s = REST_S;
        plan.rest_after_s = REST_S;
        plan.sample_rate_hz = FRAME_RATE_HZ;
        plan
    }

    /// The digitized press: the plan's exact joints plus the noise.
    pub fn trial() -> Result<ChainTrial, String> {
        let g = Self::gymnast();
        let v = Variation::BentArm;
        let lengths = split_arms(v, g.lengths_m);
        let chain = variation_chain(v, &g.subject(), &lengths, &mut Vec::new())
            .map_err(|e| format!("bent-arm example: {e}"))?;
        let mut trial = synthesize_chain(&chain, v, &Self::plan())
            .map_err(|e| format!("bent-arm example: {e}"))?
            .trial;
        let mut rng = SplitMix64::new(BENT_ARM_SEED);
        for p in &mut trial.postures {
            for j in &mut p.joints {
                *j += Vec2::new(gaussian(&mut rng), gaussian(&mut rng)) * DIGITIZING_NOISE_M;
            }
        }
        Ok(trial)
    }

    pub fn header_comments() -> Vec<String> {
        vec![
            "SYNTHETIC bent-arm press handstand, not a measurement: analyse with --variation bent-arm.".into(),
            format!("Generated by `handstand make-examples` (crates/handstand-app/src/example_presses.rs): subject 1's body and timing, the elbows bent to {BENT_ARM_ELBOW_DEG} degrees at GHJF."),
            format!("Model press sampled at {FRAME_RATE_HZ} frames/s plus {} mm Gaussian digitizing noise (seed {BENT_ARM_SEED}); metres, gymnast facing +x.", DIGITIZING_NOISE_M * 1000.0),
        ]
    }

    pub fn subject_toml() -> String {
        let g = Self::gymnast();
        let [_, t, l] = g.lengths_m;
        format!(
            "# SYNTHETIC gymnast for examples/{folder}/{id}.csv: subject 1's body, pressing with bent arms.\n# The forearms and upper arms come from the table with the digitized lengths.\nname = \"bent-arm press (synthetic)\"\nmass_kg = {m:.1}\ntable = \"dempster\"\n\n[trunk]\nlength_m = {t:.2}\n\n[legs]\nlength_m = {l:.2}\n",
            folder = Self::FOLDER,
            id = Self::ID,
            m = g.mass_kg
        )
    }
}

/// A standard normal deviate by the Box-Muller transform from two uniforms, the cosine
/// branch only (the examples' noise since they were first made).
fn gaussian(rng: &mut SplitMix64) -> f64 {
    let (u1, u2) = (rng.uniform(), rng.uniform());
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}
