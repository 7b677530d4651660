//! The design of a SYNTHETIC example press by optimization: the shoulder and hip angles
//! S(t), H(t) of least shoulder effort that follow what Prassas (1988) reports of his films.
//!
//! Unknowns: S and H as quintic B-splines on [0, T] with a triple knot at the planned time of
//! greatest hip flexion t_g (`optimal_press::spline`), their first and last three control
//! points fixed at IP's and FP's angles (rest at both ends: speed and acceleration zero). The
//! wrist angle follows from balance with the CM planned at a small horizontal offset from
//! the wrist, the films' lean (behind it before GHJF, in front after):
//!
//! ```text
//! x_cm(t) = -b sin²(pi t / t_g)                 t <  t_g
//! x_cm(t) = +f sin²(pi (t - t_g) / (T - t_g))   t >= t_g
//! ```
//!
//! so the torques are those of the model's own chain (`balance`, `kinematics::chain_motion`,
//! `inverse_dynamics`). With tau(t) the shoulder torque in % of planche (`balance`), the
//! design minimizes, by Gauss-Newton steps whose quadratic programs (`optimal_press::qp`)
//! keep the linear constraints,
//!
//! ```text
//! J = 1/T ∫ tau² dt  +  w_after / T ∫_{t_g}^{T} tau² dt  +  sum_c w_c max(0, g_c)²
//! ```
//!
//! (the least effort, plus a penalty for the torque after GHJF: the reported shape, one peak
//! before GHJF, declining to about zero at FP), subject to
//! - linear, kept exactly: H non-increasing before t_g and non-decreasing after (GHJF at
//!   t_g), S non-decreasing;
//! - penalized (`g_c <= 0`, weights large): H(t_g) the planned smallest hip angle; the trunk's
//!   angular speed after GHJF below its peak before it; the legs' speed over 20-50 % of the
//!   press within 15 % of its mean (the films: within 25 %, the rest left to the ripple),
//!   and below their speed in the last quarter before 70 % of the press; the CM height never
//!   falling; the hip's curvature at t_g at least `GHJF_CURVATURE_RAD_S2` (a sharp pike);
//!   where given, S(t_g) at least a least GHJF shoulder angle (the paper's smooth simulation
//!   through the film's IP, GHJF and FP postures peaks before GHJF only from a shoulder
//!   open enough at GHJF, as the films' and simulations' torques both do in Figure 6);
//!   for a failed press (subject 5), the hip open to within 5° of FP's by a given time
//!   after GHJF while the shoulder lags below a given angle (the rapid, badly timed hip
//!   extension of Figure 8), and no penalty on the torque after GHJF.
//!
//! Table 2's timing enters as T and t_g. The films' fluctuations and digitizing noise are
//! added afterwards by the caller (`handstand make-examples`).

use crate::balance::{planche_torque_nm, wrist_angle_for_cm_offset};
use crate::center_of_mass::center_of_mass;
use crate::inverse_dynamics::inverse_dynamics;
use crate::inverse_dynamics::SHOULDER;
use crate::kinematics::chain_motion;
use crate::optimal_press::qp::{self, Row};
use crate::optimal_press::spline::Knots;
use crate::posture::segment_angles_from_joints;
use crate::segments::BodyModel;
use crate::vec2::Vec2;
use std::f64::consts::PI;
use std::fmt;

/// What one example press must do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignProblem {
    pub model: BodyModel,
    /// T and t_g, s.
    pub total_time_s: f64,
    pub ghjf_time_s: f64,
    /// (shoulder, hip) joint angles at IP and FP, rad.
    pub ip_rad: (f64, f64),
    pub fp_rad: (f64, f64),
    /// The smallest hip angle, at t_g, rad.
    pub ghjf_hip_rad: f64,
    /// The shoulder angle at t_g of the starting guess, rad.
    pub guess_ghjf_shoulder_rad: f64,
    /// The least shoulder angle at t_g, rad (`None`: as the least effort has it).
    pub ghjf_shoulder_least_rad: Option<f64>,
    /// Largest CM offset behind the wrist before GHJF and in front after, m (both >= 0).
    pub cm_behind_m: f64,
    pub cm_front_m: f64,
    /// A failed press's hip extension: the time (s from IP) by which the hip is within 5° of
    /// FP's. `None` for a completed press, whose torque after GHJF is penalized instead.
    pub hip_open_by_s: Option<f64>,
    /// A failed press's lagging shoulder: at most this angle (rad) until the hip is open.
    pub shoulder_lag_rad: Option<f64>,
}

/// Weight of the torque after GHJF, against the effort.
const W_AFTER: f64 = 30.0;
/// Weight of the penalized constraints (their violations in rad, rad/s or m, scaled).
const W_CONSTRAINT: f64 = 3.0e3;
/// Samples of the design's integrals, per second.
const GRID_HZ: f64 = 40.0;
/// Half-step of the central differences in time for speeds and accelerations, s.
const DT_S: f64 = 1.0e-3;
/// Knot spans before and after t_g.
const SPANS: (usize, usize) = (5, 8);
/// The legs' speed over 20-50 % of the press within this share of its mean.
const LEGS_STEADY: f64 = 0.15;
const ITERATIONS: usize = 60;
/// Extra weight of the CM's rise among the penalties: its dips are millimetres, so they
/// count in decimetres, three times over.
const CM_WEIGHT: f64 = 30.0;
/// Least curvature of the hip angle at GHJF, rad/s²: a sharp smallest value, which the
/// phase criteria find to a frame through the digitizing noise (a flat valley wanders).
const GHJF_CURVATURE_RAD_S2: f64 = 3.0;

/// A designed press: S(t) and H(t) as splines, the CM's planned offset, and its torque.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignedPress {
    pub problem: DesignProblem,
    knots: Knots,
    shoulder: Vec<f64>,
    hip: Vec<f64>,
    /// The final cost J and its penalty part.
    pub cost: f64,
    pub penalty: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub enum DesignError {
    /// A posture of the press cannot be balanced at the planned CM offset (time, s).
    Unbalanced(f64),
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DesignError::Unbalanced(t) => {
                write!(f, "the posture at t = {t:.3} s cannot be balanced")
            }
        }
    }
}

impl std::error::Error for DesignError {}

/// One instant of a design: angles (rad), segment speeds (rad/s), shoulder torque (% of
/// planche), CM height (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignSample {
    pub time_s: f64,
    pub shoulder_rad: f64,
    pub hip_rad: f64,
    pub cm_x_m: f64,
    pub omega_rad_s: [f64; 3],
    pub shoulder_pct_planche: f64,
    pub cm_y_m: f64,
}

impl DesignProblem {
    /// The planned CM offset at `t` (module doc).
    pub fn cm_x_m(&self, t: f64) -> f64 {
        let (tg, total) = (self.ghjf_time_s, self.total_time_s);
        if t < tg {
            -self.cm_behind_m * (PI * t / tg).sin().powi(2)
        } else {
            self.cm_front_m * (PI * (t - tg) / (total - tg)).sin().powi(2)
        }
    }

    fn knots(&self) -> Knots {
        Knots::with_triple_knot(self.ghjf_time_s, self.total_time_s, SPANS.0, SPANS.1)
    }

    /// The sampling grid of the integrals, IP to FP.
    fn grid(&self) -> Vec<f64> {
        let n = (self.total_time_s * GRID_HZ).ceil() as usize;
        (0..=n)
            .map(|k| self.total_time_s * k as f64 / n as f64)
            .collect()
    }
}

/// The starting guess: control points on the broken line through IP, (guess, hip) at t_g and
/// FP at their Greville abscissae, monotone pieces, so the linear constraints hold.
fn guess(p: &DesignProblem, knots: &Knots) -> (Vec<f64>, Vec<f64>) {
    let (tg, total) = (p.ghjf_time_s, p.total_time_s);
    let line = |a: f64, g: f64, b: f64| {
        (0..knots.len())
            .map(|k| {
                let t = knots.greville(k);
                if t <= tg {
                    a + (g - a) * t / tg
                } else {
                    g + (b - g) * (t - tg) / (total - tg)
                }
            })
            .collect::<Vec<_>>()
    };
    let mut s = line(p.ip_rad.0, p.guess_ghjf_shoulder_rad, p.fp_rad.0);
    let mut h = line(p.ip_rad.1, p.ghjf_hip_rad, p.fp_rad.1);
    let n = knots.len();
    for c in [&mut s, &mut h] {
        let (a, b) = (c[0], c[n - 1]);
        c[..3].fill(a);
        c[n - 3..].fill(b);
    }
    (s, h)
}

/// The free control points (all but the three at each end of each spline).
fn free(n: usize) -> std::ops::Range<usize> {
    3..n - 3
}

impl DesignedPress {
    /// Designs the press (module doc).
    pub fn design(problem: &DesignProblem) -> Result<Self, DesignError> {
        let knots = problem.knots();
        let n = knots.len();
        let (s0, h0) = guess(problem, &knots);
        let mut press = DesignedPress {
            problem: *problem,
            knots,
            shoulder: s0,
            hip: h0,
            cost: 0.0,
            penalty: 0.0,
        };
        let unknowns = 2 * free(n).len();
        let rows = press.linear_rows();
        let mut r = press.residuals()?;
        let mut mu = 1e-3;
        for _ in 0..ITERATIONS {
            let x = press.unknowns();
            // Forward-difference Jacobian of the residuals.
            let h = 1e-6;
            let mut jac = vec![vec![0.0; unknowns]; r.len()];
            for j in 0..unknowns {
                let mut xp = x.clone();
                xp[j] += h;
                let rp = press.with_unknowns(&xp).residuals()?;
                for (row, (a, b)) in jac.iter_mut().zip(rp.iter().zip(&r)) {
                    row[j] = (a - b) / h;
                }
            }
            let mut g = vec![0.0; unknowns * unknowns];
            let mut c = vec![0.0; unknowns];
            for (row, ri) in jac.iter().zip(&r) {
                for i in 0..unknowns {
                    if row[i] == 0.0 {
                        continue;
                    }
                    c[i] += row[i] * ri;
                    for k in 0..unknowns {
                        g[i * unknowns + k] += row[i] * row[k];
                    }
                }
            }
            let cost0: f64 = r.iter().map(|v| v * v).sum();
            let mut improved = false;
            while mu < 1e8 {
                let mut gm = g.clone();
                for i in 0..unknowns {
                    gm[i * unknowns + i] += mu * (1.0 + g[i * unknowns + i]);
                }
                // The step dx keeps the rows: a.(x + dx) <= b.
                let step_rows: Vec<Row> = rows
                    .iter()
                    .map(|row| Row {
                        idx: row.idx.clone(),
                        coef: row.coef.clone(),
                        bound: (row.bound - row.dot(&x)).max(0.0),
                    })
                    .collect();
                // A QP that cycles under rounding is retried with more damping.
                let Ok(step) = qp::solve_v1(&gm, &c, &step_rows, vec![0.0; unknowns], &[]) else {
                    mu *= 10.0;
                    continue;
                };
                let xn: Vec<f64> = x.iter().zip(&step.x).map(|(a, b)| a + b).collect();
                let trial = press.with_unknowns(&xn);
                if let Ok(rn) = trial.residuals() {
                    let cost: f64 = rn.iter().map(|v| v * v).sum();
                    if cost < cost0 {
                        press = trial;
                        r = rn;
                        mu = (mu * 0.3).max(1e-6);
                        improved = cost0 - cost > 1e-7 * cost0;
                        break;
                    }
                }
                mu *= 10.0;
            }
            if !improved {
                break;
            }
        }
        let samples = press.samples()?;
        press.penalty = press.penalties(&samples).iter().map(|v| v * v).sum();
        press.cost = r.iter().map(|v| v * v).sum();
        Ok(press)
    }

    fn unknowns(&self) -> Vec<f64> {
        let f = free(self.knots.len());
        self.shoulder[f.clone()]
            .iter()
            .chain(&self.hip[f])
            .copied()
            .collect()
    }

    fn with_unknowns(&self, x: &[f64]) -> Self {
        let f = free(self.knots.len());
        let m = f.len();
        let mut d = self.clone();
        d.shoulder[f.clone()].copy_from_slice(&x[..m]);
        d.hip[f].copy_from_slice(&x[m..]);
        d
    }

    /// The rows `a.x <= b` on the unknowns: the control points of S non-decreasing, those of
    /// H non-increasing up to the one nearest t_g and non-decreasing after it (monotone
    /// control points make a monotone B-spline: H smallest near t_g, S opening throughout).
    fn linear_rows(&self) -> Vec<Row> {
        let n = self.knots.len();
        let f = free(n);
        let m = f.len();
        let tg = self.problem.ghjf_time_s;
        let lowest = (0..n)
            .min_by(|&a, &b| {
                (self.knots.greville(a) - tg)
                    .abs()
                    .total_cmp(&(self.knots.greville(b) - tg).abs())
            })
            .unwrap_or(0);
        let mut rows = Vec::new();
        // `sign (c[k+1] - c[k]) <= 0`, the fixed control points moved to the bound.
        let mut push = |sign: f64, spline: &[f64], offset: usize, k: usize| {
            let (mut idx, mut coef, mut bound) = (Vec::new(), Vec::new(), 0.0);
            for (j, w) in [(k, -sign), (k + 1, sign)] {
                if f.contains(&j) {
                    idx.push(offset + j - f.start);
                    coef.push(w);
                } else {
                    bound -= w * spline[j];
                }
            }
            if !idx.is_empty() {
                rows.push(Row { idx, coef, bound });
            }
        };
        for k in 0..n - 1 {
            push(-1.0, &self.shoulder, 0, k);
            push(if k < lowest { 1.0 } else { -1.0 }, &self.hip, m, k);
        }
        rows
    }

    /// S, H (rad) and their derivatives at `t`.
    fn angles(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        (
            self.knots.eval(&self.shoulder, t),
            self.knots.eval(&self.hip, t),
        )
    }

    /// The shoulder and hip joint angles (rad) at `t`, and the planned CM offset (m).
    pub fn posture_at(&self, t: f64) -> (f64, f64, f64) {
        let (s, h) = self.angles(t);
        (s[0], h[0], self.problem.cm_x_m(t))
    }

    fn segment_angles(&self, t: f64) -> Result<[f64; 3], DesignError> {
        let (s, h, x) = self.posture_at(t);
        let t1 = wrist_angle_for_cm_offset(&self.problem.model, s, h, x)
            .ok_or(DesignError::Unbalanced(t))?;
        // Keep theta1 near vertical (no wrap through 0).
        let t1 = if t1 > 1.5 * PI { t1 - 2.0 * PI } else { t1 };
        Ok(segment_angles_from_joints(t1, s, h))
    }

    /// The design's instants on its grid.
    pub fn samples(&self) -> Result<Vec<DesignSample>, DesignError> {
        let model = &self.problem.model;
        let planche = planche_torque_nm(model);
        let total = self.problem.total_time_s;
        self.problem
            .grid()
            .into_iter()
            .map(|t| {
                let th = self.segment_angles(t)?;
                let (omega, alpha) = if t - DT_S < 0.0 || t + DT_S > total {
                    ([0.0; 3], [0.0; 3])
                } else {
                    let (a, b) = (
                        self.segment_angles(t - DT_S)?,
                        self.segment_angles(t + DT_S)?,
                    );
                    (
                        [0, 1, 2].map(|i| (b[i] - a[i]) / (2.0 * DT_S)),
                        [0, 1, 2].map(|i| (b[i] - 2.0 * th[i] + a[i]) / (DT_S * DT_S)),
                    )
                };
                let (posture, motion) = chain_motion(model, Vec2::ZERO, th, omega, alpha);
                let loads = inverse_dynamics(model, &posture, &motion);
                let (s, h, x) = self.posture_at(t);
                Ok(DesignSample {
                    time_s: t,
                    shoulder_rad: s,
                    hip_rad: h,
                    cm_x_m: x,
                    omega_rad_s: omega,
                    shoulder_pct_planche: 100.0 * loads[SHOULDER].torque_nm / planche,
                    cm_y_m: center_of_mass(model, &posture).y,
                })
            })
            .collect()
    }

    /// The penalized constraints' violations, weighted (module doc).
    fn penalties(&self, m: &[DesignSample]) -> Vec<f64> {
        let p = &self.problem;
        let (tg, total) = (p.ghjf_time_s, p.total_time_s);
        let w = W_CONSTRAINT.sqrt() / (m.len() as f64).sqrt();
        let hinge = |v: f64| w * v.max(0.0);
        let (shoulder_g, hip_g) = self.angles(tg);
        let mut out = vec![
            W_CONSTRAINT.sqrt() * (hip_g[0] - p.ghjf_hip_rad),
            W_CONSTRAINT.sqrt() * (GHJF_CURVATURE_RAD_S2 - hip_g[2]).max(0.0),
        ];
        if let Some(least) = p.ghjf_shoulder_least_rad {
            out.push(W_CONSTRAINT.sqrt() * (least - shoulder_g[0]).max(0.0));
        }
        // Speeds: clockwise in a press.
        let trunk = |s: &DesignSample| -s.omega_rad_s[1];
        let legs = |s: &DesignSample| -s.omega_rad_s[2];
        let trunk_peak_before = m
            .iter()
            .filter(|s| s.time_s < tg)
            .map(trunk)
            .fold(0.0, f64::max);
        out.extend(
            m.iter()
                .filter(|s| s.time_s > tg)
                .map(|s| hinge(trunk(s) - 0.9 * trunk_peak_before)),
        );
        for s in m.windows(2) {
            out.push(CM_WEIGHT * hinge(s[0].cm_y_m - s[1].cm_y_m));
        }
        match p.hip_open_by_s {
            Some(by) => {
                out.extend(
                    m.iter()
                        .filter(|s| s.time_s >= by)
                        .map(|s| hinge(p.fp_rad.1 - 5f64.to_radians() - s.hip_rad)),
                );
                if let Some(lag) = p.shoulder_lag_rad {
                    out.extend(
                        m.iter()
                            .filter(|s| s.time_s <= by)
                            .map(|s| hinge(s.shoulder_rad - lag)),
                    );
                }
            }
            None => {
                let window: Vec<f64> = m
                    .iter()
                    .filter(|s| (0.2..=0.5).contains(&(s.time_s / total)))
                    .map(legs)
                    .collect();
                let mean = window.iter().sum::<f64>() / window.len() as f64;
                out.extend(
                    window
                        .iter()
                        .map(|v| hinge((v - mean).abs() - LEGS_STEADY * mean)),
                );
                let late_peak = m
                    .iter()
                    .filter(|s| s.time_s / total >= 0.75)
                    .map(legs)
                    .fold(0.0, f64::max);
                out.extend(
                    m.iter()
                        .filter(|s| s.time_s / total < 0.7)
                        .map(|s| hinge(legs(s) - 0.8 * late_peak)),
                );
            }
        }
        out
    }

    /// The residuals whose sum of squares is J.
    fn residuals(&self) -> Result<Vec<f64>, DesignError> {
        let m = self.samples()?;
        let p = &self.problem;
        let scale = (1.0 / m.len() as f64).sqrt() / 100.0;
        let after = if p.hip_open_by_s.is_some() {
            0.0
        } else {
            W_AFTER.sqrt()
        };
        let mut r: Vec<f64> = m.iter().map(|s| scale * s.shoulder_pct_planche).collect();
        r.extend(
            m.iter()
                .filter(|s| s.time_s > p.ghjf_time_s)
                .map(|s| after * scale * s.shoulder_pct_planche),
        );
        r.extend(self.penalties(&m));
        Ok(r)
    }
}

/// What a design's torque looks like: its peak (% of planche) and when (s), and its largest
/// value after GHJF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueShape {
    pub peak_pct_planche: f64,
    pub peak_time_s: f64,
    pub largest_after_ghjf_pct: f64,
}

impl TorqueShape {
    pub fn of(samples: &[DesignSample], ghjf_time_s: f64) -> Self {
        let peak = samples
            .iter()
            .max_by(|a, b| a.shoulder_pct_planche.total_cmp(&b.shoulder_pct_planche))
            .copied();
        TorqueShape {
            peak_pct_planche: peak.map_or(f64::NAN, |s| s.shoulder_pct_planche),
            peak_time_s: peak.map_or(f64::NAN, |s| s.time_s),
            largest_after_ghjf_pct: samples
                .iter()
                .filter(|s| s.time_s >= ghjf_time_s)
                .map(|s| s.shoulder_pct_planche)
                .fold(f64::MIN, f64::max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segments::{dempster, Subject};

    fn problem() -> DesignProblem {
        let d = f64::to_radians;
        let lengths = [0.60, 0.53, 0.92];
        let mut s = Subject::new(68.0, dempster());
        for (o, l) in s.overrides.iter_mut().zip(lengths) {
            o.length_m = Some(l);
        }
        DesignProblem {
            model: s.body_model(lengths).unwrap(),
            total_time_s: 6.0,
            ghjf_time_s: 2.2,
            ip_rad: (d(12.0), d(88.0)),
            fp_rad: (d(178.0), d(178.0)),
            ghjf_hip_rad: d(38.0),
            guess_ghjf_shoulder_rad: d(110.0),
            ghjf_shoulder_least_rad: None,
            cm_behind_m: 0.025,
            cm_front_m: 0.02,
            hip_open_by_s: None,
            shoulder_lag_rad: None,
        }
    }

    #[test]
    fn the_least_effort_press_peaks_before_ghjf_and_ends_near_zero() {
        let p = problem();
        let d = DesignedPress::design(&p).unwrap();
        let m = d.samples().unwrap();
        let shape = TorqueShape::of(&m, p.ghjf_time_s);
        println!("{shape:?} cost {} penalty {}", d.cost, d.penalty);
        assert!(shape.peak_time_s < p.ghjf_time_s, "{shape:?}");
        assert!(
            shape.largest_after_ghjf_pct < shape.peak_pct_planche - 5.0,
            "{shape:?}"
        );
        assert!((30.0..70.0).contains(&shape.peak_pct_planche), "{shape:?}");
        let last = m.last().unwrap();
        assert!(last.shoulder_pct_planche.abs() < 10.0, "{last:?}");
        // The ends are the problem's, at rest; GHJF's hip is met.
        let (s0, h0, _) = d.posture_at(0.0);
        assert!((s0 - p.ip_rad.0).abs() < 1e-12 && (h0 - p.ip_rad.1).abs() < 1e-12);
        let (_, hg, _) = d.posture_at(p.ghjf_time_s);
        assert!((hg - p.ghjf_hip_rad).abs() < 2f64.to_radians(), "{hg}");
        assert!(d.penalty < 1e-3, "penalty {}", d.penalty);
        // The CM rises.
        assert!(m.windows(2).all(|w| w[1].cm_y_m >= w[0].cm_y_m - 1e-3));
    }

    #[test]
    fn the_planned_lean_is_behind_before_ghjf_and_in_front_after() {
        let p = problem();
        assert!(p.cm_x_m(1.1) < -0.024 && p.cm_x_m(0.0).abs() < 1e-12);
        assert!(p.cm_x_m(4.1) > 0.019 && p.cm_x_m(6.0).abs() < 1e-12);
    }
}
