//! The five SYNTHETIC example presses shipped in `examples/`, modeled on what Prassas (1988)
//! reports of his five gymnasts. No public recording of a press exists: these are generated
//! by the model itself (`handstand make-examples`), never measured.
//!
//! Each press follows what the paper's Results and Discussion say of its films:
//! - the film's timing of Table 2 (total time, share before GHJF; `handstand::paper`);
//! - straight arms and flexed hips, from an L-support (IP) through a pike (GHJF) to the
//!   handstand (FP), the postures docs/MODEL.md §1 describes (Table 1's values were lost);
//! - the trunk's angular speed rising progressively to its largest before GHJF and
//!   decreasing gradually thereafter; the legs' fairly constant in the first part of the
//!   movement, peaking in its last third or fourth, and back to zero at FP (Figure 3);
//! - a ripple on both speeds, differing between the gymnasts: the "fluctuations" that the
//!   paper reads as less smooth execution (the same angle on trunk and legs, so that the hip
//!   angle, and with it GHJF, is untouched);
//! - the CM a few centimetres behind the wrist before GHJF and in front after (Figures 4
//!   and 5), rising throughout;
//! - subject 5 in a semi-straight body (hip near 80° at GHJF), with a rapid hip extension
//!   right after GHJF while the shoulders lag, so that the press stops short of the handstand
//!   (Figure 8);
//!
//! then sampled at 32 frames/s, as the paper's film, with 3 mm of Gaussian digitizing noise
//! on every coordinate from a fixed seed, so that the files are reproducible to the byte.

use handstand::analysis::{analyze, AnalysisOptions, Trial};
use handstand::balance::{wrist_angle_for_cm_offset, wrist_angle_for_segments};
use handstand::paper::{PaperTiming, TABLE2};
use handstand::posture::segment_angles_from_joints;
use handstand::profiles::Profile;
use handstand::segments::{dempster, BodyModel, Subject};
use handstand::synthesis::{synthesize, KeyPosture, PressPlan, WristControl};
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
    /// Share of the trunk's turn from IP to FP done by GHJF.
    pub trunk_share_at_ghjf: f64,
    /// When the trunk turns fastest, as a fraction of the time from IP to GHJF.
    pub trunk_peak_at: f64,
    /// When the legs start to turn and when they reach their steady speed, as fractions of
    /// the time from IP to GHJF.
    pub legs_start_at: f64,
    pub legs_steady_at: f64,
    /// When the legs leave their steady speed and when they turn fastest, as fractions of
    /// the time from IP to FP.
    pub legs_rise: (f64, f64),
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
/// follows the designed speeds (whose content lies below 2 Hz).
const KEY_SPACING_S: f64 = 0.125;
/// How much the legs speed up over their "fairly constant" first part (Figure 3): 20 %.
const LEGS_STEADY_GAIN: f64 = 1.2;
/// When the trunk starts slowing down towards GHJF, as a fraction of the time to GHJF.
const TRUNK_DESCENT_LEAD: f64 = 0.3;
/// Largest shift, in frames, of the planned times to meet Table 2's timing as the analysis
/// detects it.
const CALIBRATION_FRAMES: i32 = 8;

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
        trunk_share_at_ghjf: 0.65,
        trunk_peak_at: 0.3,
        legs_start_at: 0.1,
        legs_steady_at: 0.5,
        legs_rise: (0.55, 0.78),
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
        ghjf_hip_deg: 45.0,
        trunk_share_at_ghjf: 0.6,
        trunk_peak_at: 0.3,
        legs_start_at: 0.1,
        legs_steady_at: 0.5,
        legs_rise: (0.55, 0.75),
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
        ip_deg: (15.0, 85.0),
        fp_deg: (179.0, 179.0),
        ghjf_hip_deg: 30.0,
        trunk_share_at_ghjf: 0.65,
        trunk_peak_at: 0.3,
        legs_start_at: 0.1,
        legs_steady_at: 0.5,
        legs_rise: (0.55, 0.8),
        fluctuation: (0.8, 7.0),
        cm_behind_m: -0.02,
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
        trunk_share_at_ghjf: 0.5,
        trunk_peak_at: 0.3,
        legs_start_at: 0.1,
        legs_steady_at: 0.5,
        legs_rise: (0.45, 0.75),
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
        ghjf_hip_deg: 70.0,
        trunk_share_at_ghjf: 0.6,
        trunk_peak_at: 0.5,
        legs_start_at: 0.1,
        legs_steady_at: 0.5,
        legs_rise: (0.46, 0.55),
        fluctuation: (1.0, 4.5),
        cm_behind_m: -0.03,
        cm_front_m: 0.04,
        seed: 5,
    },
];

/// An angular speed (rad/s) joined between knots (time s, speed) by smoothstep, zero
/// outside them, and the angle it turns from the first knot. The first interval may start
/// abruptly and the last stop abruptly instead (`e(u) = 2u - u^2`, `e(u) = u^2`: the speed
/// leaves or reaches zero with a finite slope), so that the analysis finds the start and
/// the stop of the movement to a frame, where a smoothstep fades into the digitizing noise.
struct Speed {
    knots: Vec<(f64, f64)>,
    abrupt_start: bool,
    abrupt_stop: bool,
}

/// How an interval goes from its first knot's speed to its second's.
#[derive(Clone, Copy)]
enum Ease {
    Smooth,
    Start,
    Stop,
}

impl Ease {
    /// The share `e(u)` of the change done at `u` in [0, 1], and its integral from 0 to u.
    fn at(self, u: f64) -> (f64, f64) {
        match self {
            Ease::Smooth => (u * u * (3.0 - 2.0 * u), u * u * u - 0.5 * u * u * u * u),
            Ease::Start => (u * (2.0 - u), u * u - u * u * u / 3.0),
            Ease::Stop => (u * u, u * u * u / 3.0),
        }
    }
}

impl Speed {
    fn smooth(knots: Vec<(f64, f64)>) -> Self {
        Speed {
            knots,
            abrupt_start: false,
            abrupt_stop: false,
        }
    }

    fn intervals(&self) -> impl Iterator<Item = ((f64, f64), (f64, f64), Ease)> + '_ {
        let n = self.knots.len() - 1;
        self.knots.windows(2).enumerate().map(move |(k, w)| {
            let ease = if k == 0 && self.abrupt_start {
                Ease::Start
            } else if k + 1 == n && self.abrupt_stop {
                Ease::Stop
            } else {
                Ease::Smooth
            };
            (w[0], w[1], ease)
        })
    }

    /// The speed at `t`.
    fn at(&self, t: f64) -> f64 {
        self.intervals()
            .find(|((t0, _), (t1, _), _)| t >= *t0 && t <= *t1)
            .map_or(0.0, |((t0, v0), (t1, v1), ease)| {
                v0 + (v1 - v0) * ease.at((t - t0) / (t1 - t0)).0
            })
    }

    /// `integral of v dt` from the first knot to `t`: over an interval of width h from v0
    /// to v1, `v0 (t - t0) + (v1 - v0) h E(u)` with E the integral of the ease.
    fn turned_rad(&self, t: f64) -> f64 {
        self.intervals()
            .map(|((t0, v0), (t1, v1), ease)| {
                let h = t1 - t0;
                let u = ((t - t0) / h).clamp(0.0, 1.0);
                v0 * u * h + (v1 - v0) * h * ease.at(u).1
            })
            .sum()
    }
}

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

    /// The plan of this gymnast's press, at 32 frames/s: key postures every
    /// `KEY_SPACING_S` (and at GHJF) on the designed trunk and leg angles, joined by the
    /// minimum-jerk spline, the wrist solved for the planned CM offset.
    ///
    /// The designed speeds (rad/s, trunk and legs both turning clockwise, theta decreasing),
    /// with T the press time, tg the time to GHJF:
    /// - legs: 0 at IP, a steady `a` from `legs_steady_at * tg` until `legs_rise.0 * T`, a peak
    ///   `p3` at `legs_rise.1 * T`, 0 at FP;
    /// - trunk: 0 at IP, a peak `p2` at `trunk_peak_at * tg`, `a` at GHJF (where trunk and legs
    ///   turn alike, so the hip angle is smallest there), 0 once it has turned the rest;
    ///
    /// `a`, `p2`, `p3` and when the trunk stops follow from the angles each must turn in each
    /// phase (the interval of smoothstep from v0 to v1 over h turns `h (v0 + v1) / 2`).
    fn plan(&self, total_time_s: f64, ghjf_time_s: f64) -> Result<PressPlan, String> {
        let model = self.model()?;
        let err = |what: &str| format!("{}: {what}", self.id);
        let d = f64::to_radians;
        let (total, tg) = (total_time_s, ghjf_time_s);
        let theta_at = |(s, h): (f64, f64)| {
            wrist_angle_for_cm_offset(&model, d(s), d(h), 0.0)
                .map(|t1| segment_angles_from_joints(t1, d(s), d(h)))
                .ok_or_else(|| err("IP or FP cannot be balanced over the wrist"))
        };
        let (ip, fp) = (theta_at(self.ip_deg)?, theta_at(self.fp_deg)?);
        let trunk_total = ip[1] - fp[1];
        let trunk_before = self.trunk_share_at_ghjf * trunk_total;
        let theta2_g = ip[1] - trunk_before;
        let legs_before = ip[2] - (theta2_g + PI - d(self.ghjf_hip_deg));
        let legs_after = ip[2] - fp[2] - legs_before;

        // The legs: still until `legs_start_at * tg` (the trunk turning alone first closes
        // the pike and lifts the hips, where legs turning at once would lower the CM), a at tr, gaining LEGS_STEADY_GAIN by tq (their speed still
        // rising at GHJF, so that the hip angle has a clear smallest value there), a peak p3
        // at tk, 0 at FP. Their turn by GHJF is linear in a.
        let tr = self.legs_steady_at * tg;
        let (tq, tk) = (self.legs_rise.0 * total, self.legs_rise.1 * total);
        let legs_with = |a: f64, p3: f64| Speed {
            abrupt_stop: true,
            ..Speed::smooth(vec![
                (0.0, 0.0),
                (self.legs_start_at * tg, 0.0),
                (tr, a),
                (tq, LEGS_STEADY_GAIN * a),
                (tk, p3),
                (total, 0.0),
            ])
        };
        let a = legs_before / legs_with(1.0, 0.0).turned_rad(tg);
        let after_with = |p3: f64| {
            let l = legs_with(a, p3);
            l.turned_rad(total) - l.turned_rad(tg)
        };
        // The turn after GHJF is linear in p3 too.
        let (base, unit) = (after_with(0.0), after_with(1.0) - after_with(0.0));
        let p3 = (legs_after - base) / unit;
        let legs = legs_with(a, p3);
        // The trunk: 0 at IP, a peak p2 at tp, c at tm = tg - TRUNK_DESCENT_LEAD tg, 0 at te.
        // At GHJF it is slowing down to the legs' speed a_g (trunk and legs turn alike there,
        // so the hip angle is smallest, and the trunk's slowing makes that smallest value
        // sharp). Given te, c follows from the speed at GHJF and p2 from the turn by GHJF;
        // te is where the whole turn is trunk_total (bisection).
        let a_g = legs.at(tg);
        let tp = self.trunk_peak_at * tg;
        let tm = tg - TRUNK_DESCENT_LEAD * tg;
        let trunk_with = |te: f64| {
            let c = a_g / Speed::smooth(vec![(tm, 1.0), (te, 0.0)]).at(tg);
            let with_peak = |p2: f64| Speed {
                abrupt_start: true,
                ..Speed::smooth(vec![(0.0, 0.0), (tp, p2), (tm, c), (te, 0.0)])
            };
            // The turn by GHJF is linear in p2.
            let base = with_peak(0.0).turned_rad(tg);
            with_peak((trunk_before - base) / (with_peak(1.0).turned_rad(tg) - base))
        };
        let excess = |te: f64| trunk_with(te).turned_rad(total) - trunk_total;
        let (mut lo, mut hi) = (tg + 1e-6, total);
        if excess(lo).signum() == excess(hi).signum() {
            return Err(err(
                "no trunk speed turns the planned share by GHJF and stops by FP",
            ));
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if excess(mid).signum() == excess(hi).signum() {
                hi = mid
            } else {
                lo = mid
            }
        }
        let trunk = trunk_with(hi);
        let (p2, c) = (trunk.knots[1].1, trunk.knots[2].1);
        if !(tr < tg
            && tg < tq
            && tq < tk
            && tk < total
            && p2 > c
            && c > a_g
            && p3 > LEGS_STEADY_GAIN * a)
        {
            return Err(err(&format!(
                "the designed speeds do not fit the timing (legs {a:.2} rad/s at first, {a_g:.2} at GHJF, peak {p3:.2}; trunk peak {p2:.2}, {c:.2} before GHJF)"
            )));
        }
        let (amp, cycles) = (d(self.fluctuation.0), self.fluctuation.1);
        let ripple =
            |t: f64| amp * (PI * t / total).sin().powi(2) * (2.0 * PI * cycles * t / total).sin();
        let cm_x = |t: f64| {
            if t < tg {
                -self.cm_behind_m.abs() * (PI * t / tg).sin().powi(2)
            } else {
                self.cm_front_m * (PI * (t - tg) / (total - tg)).sin().powi(2)
            }
        };
        let key = |t: f64| -> Result<KeyPosture, String> {
            let theta2 = ip[1] - trunk.turned_rad(t) + ripple(t);
            let theta3 = ip[2] - legs.turned_rad(t) + ripple(t);
            let x = cm_x(t);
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

    /// The digitized press: the press planned to Table 2's timing as the analysis finds it.
    /// The phase criteria (docs/PHASES.md) find IP, GHJF and FP on the filtered, noisy
    /// coordinates, some frames off the designed start, pike and stop (the speeds start and
    /// stop gently into the noise); so the plan's total time and time to GHJF are moved by
    /// whole frames, up to `CALIBRATION_FRAMES` either way, nearest first, until the default
    /// analysis (2 Hz) finds the paper's times to within half a frame; failing that, the
    /// plan found nearest.
    pub fn trial(&self) -> Result<Trial, String> {
        let target = (
            self.timing.total_time_s,
            self.timing.total_time_s * self.timing.share_before_ghjf(),
        );
        let subject = self.subject();
        let frame = 1.0 / FRAME_RATE_HZ;
        let n = CALIBRATION_FRAMES;
        let mut offsets: Vec<(i32, i32)> = (-n..=n)
            .flat_map(|a| (-n..=n).map(move |b| (a, b)))
            .collect();
        offsets.sort_by_key(|&(a, b)| (a.abs().max(b.abs()), a.abs() + b.abs()));
        let mut best: Option<(f64, Trial)> = None;
        for (dt, dg) in offsets {
            let planned = (target.0 + dt as f64 * frame, target.1 + dg as f64 * frame);
            let Ok(plan) = self.plan(planned.0, planned.1) else {
                continue;
            };
            let trial = self.digitized(&plan)?;
            let a = analyze(&trial, &subject, &AnalysisOptions::default())
                .map_err(|e| format!("{}: {e}", self.id))?;
            let (Some(total), Some(pct)) = (a.timing.total_time_s, a.timing.pct_ip_to_ghjf) else {
                continue;
            };
            let worst = (target.0 - total)
                .abs()
                .max((target.1 - total * pct / 100.0).abs());
            if best.as_ref().is_none_or(|b| worst < b.0) {
                best = Some((worst, trial));
            }
            if worst <= 0.5 * frame {
                break;
            }
        }
        match best {
            Some((_, trial)) => Ok(trial),
            None => self
                .plan(target.0, target.1)
                .and_then(|p| self.digitized(&p)),
        }
    }

    /// The plan's exact coordinates plus the digitizing noise.
    fn digitized(&self, plan: &PressPlan) -> Result<Trial, String> {
        let model = self.model()?;
        let mut trial = synthesize(&model, plan)
            .map_err(|e| format!("{}: {e}", self.id))?
            .trial;
        let mut rng = SplitMix64(self.seed);
        for p in &mut trial.postures {
            let mut j = p.joints();
            for v in &mut j {
                *v += Vec2::new(rng.gaussian(), rng.gaussian()) * DIGITIZING_NOISE_M;
            }
            *p = handstand::posture::Posture::from_joints(j);
        }
        Ok(trial)
    }

    pub fn header_comments(&self) -> Vec<String> {
        vec![
            "SYNTHETIC press handstand, not a measurement.".into(),
            format!("Generated by `handstand make-examples` (crates/handstand-cli/src/example_presses.rs), {}.", self.description),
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

/// A small, well-known generator (Steele et al. 2014), so the examples reproduce exactly.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal by the Box-Muller transform.
    fn gaussian(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}
