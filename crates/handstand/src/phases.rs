//! The phases of a press (MODEL.md §6): initial position (IP), greatest hip joint flexion
//! (GHJF) and final position (FP), and the paper's Table 2 timing.
//!
//! Criteria (the paper gives none):
//! - the body's angular speed is `s = max(|omega2|, |omega3|)`, trunk and legs;
//! - the movement is where `s` reaches `threshold` (default 5 %) of its peak over the trial
//!   and stays there for at least `MIN_MOVING_S` (0.25 s): digitizing noise in a rest
//!   position (and the filter's edge effects) makes brief bumps of speed, a press does not;
//! - IP: from the first frame of that movement, step back while `s` is above a third of the
//!   threshold, and then while it keeps falling, to the local minimum of `s` before the
//!   movement (the last frame of the initial rest); IP is the frame after it, the first
//!   frame of the movement;
//! - FP: likewise forward from the last frame of the movement to the minimum after it; FP is
//!   the frame before it, where the handstand is reached;
//! - GHJF: the frame of the smallest hip angle from IP to FP.
//!
//! Stepping back to the minimum makes IP and FP independent of the threshold for presses
//! that start and end at rest, and robust to pauses in the middle of the movement. Any of
//! the three can be given as a time instead.

use std::fmt;

/// Frame indices of the three phase events.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Phases {
    pub ip: usize,
    pub ghjf: usize,
    pub fp: usize,
}

/// How to find the phases; times override the automatic criteria.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseOptions {
    /// Fraction of the peak angular speed that counts as moving.
    pub threshold: f64,
    pub ip_time_s: Option<f64>,
    pub ghjf_time_s: Option<f64>,
    pub fp_time_s: Option<f64>,
}

impl Default for PhaseOptions {
    fn default() -> Self {
        PhaseOptions {
            threshold: 0.05,
            ip_time_s: None,
            ghjf_time_s: None,
            fp_time_s: None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum PhaseError {
    /// The trunk and legs never turn faster than `peak_rad_s`: no press in the data.
    NoMovement { peak_rad_s: f64 },
    /// A given time lies outside the trial.
    TimeOutsideTrial { event: &'static str, time_s: f64 },
    /// The events are out of order (IP before GHJF before FP is required).
    OutOfOrder { ip: f64, ghjf: f64, fp: f64 },
    /// The threshold is not in (0, 1).
    BadThreshold(f64),
}

impl fmt::Display for PhaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PhaseError::NoMovement { peak_rad_s } => write!(
                f,
                "no movement found: the trunk and legs never turn faster than {peak_rad_s:.3} rad/s; give --ip-time and --fp-time"
            ),
            PhaseError::TimeOutsideTrial { event, time_s } => write!(f, "{event} time {time_s} s lies outside the trial"),
            PhaseError::OutOfOrder { ip, ghjf, fp } => {
                write!(f, "phases out of order: IP at {ip} s, GHJF at {ghjf} s, FP at {fp} s (need IP < GHJF < FP)")
            }
            PhaseError::BadThreshold(t) => write!(f, "phase threshold {t} must be between 0 and 1"),
        }
    }
}

impl std::error::Error for PhaseError {}

/// Below this peak speed (about 3 °/s) a trial holds no press to find.
pub const MIN_PEAK_SPEED_RAD_S: f64 = 0.05;

fn nearest_frame(time_s: &[f64], t: f64, event: &'static str) -> Result<usize, PhaseError> {
    let (first, last) = (time_s[0], time_s[time_s.len() - 1]);
    let half_step = if time_s.len() > 1 {
        0.5 * (last - first) / (time_s.len() - 1) as f64
    } else {
        0.0
    };
    if !t.is_finite() || t < first - half_step || t > last + half_step {
        return Err(PhaseError::TimeOutsideTrial { event, time_s: t });
    }
    let k = time_s.partition_point(|&x| x < t);
    Ok(match k {
        0 => 0,
        k if k == time_s.len() => k - 1,
        k => {
            if t - time_s[k - 1] <= time_s[k] - t {
                k - 1
            } else {
                k
            }
        }
    })
}

/// Shortest run above the threshold that counts as movement, s.
pub const MIN_MOVING_S: f64 = 0.25;

/// First and last frame of the runs of `speed >= threshold` lasting at least `MIN_MOVING_S`
/// (the longest run if none lasts that long).
fn sustained_motion(time_s: &[f64], speed: &[f64], threshold: f64) -> (usize, usize) {
    let mut runs = Vec::new();
    let mut k = 0;
    while k < speed.len() {
        if speed[k] < threshold {
            k += 1;
            continue;
        }
        let start = k;
        while k < speed.len() && speed[k] >= threshold {
            k += 1;
        }
        runs.push((start, k - 1));
    }
    let long: Vec<_> = runs
        .iter()
        .filter(|(a, b)| time_s[*b] - time_s[*a] >= MIN_MOVING_S)
        .collect();
    match (long.first(), long.last()) {
        (Some(f), Some(l)) => (f.0, l.1),
        _ => runs
            .iter()
            .copied()
            .max_by_key(|(a, b)| b - a)
            .unwrap_or((0, speed.len() - 1)),
    }
}

/// Finds IP, GHJF and FP. `omega_trunk` and `omega_legs` are omega2 and omega3 (rad/s),
/// `hip_angle` the hip joint angle (any unit), all one entry per frame.
pub fn detect_phases(
    time_s: &[f64],
    omega_trunk: &[f64],
    omega_legs: &[f64],
    hip_angle: &[f64],
    opts: &PhaseOptions,
) -> Result<Phases, PhaseError> {
    if !(opts.threshold > 0.0 && opts.threshold < 1.0) {
        return Err(PhaseError::BadThreshold(opts.threshold));
    }
    let speed: Vec<f64> = omega_trunk
        .iter()
        .zip(omega_legs)
        .map(|(a, b)| a.abs().max(b.abs()))
        .collect();
    let need_auto = opts.ip_time_s.is_none() || opts.fp_time_s.is_none();
    let (mut ip, mut fp) = (0, speed.len().saturating_sub(1));
    if need_auto {
        let peak = speed.iter().copied().fold(0.0, f64::max);
        if !(peak >= MIN_PEAK_SPEED_RAD_S) {
            return Err(PhaseError::NoMovement {
                peak_rad_s: if peak.is_finite() { peak } else { 0.0 },
            });
        }
        let threshold = opts.threshold * peak;
        let (first, last) = sustained_motion(time_s, &speed, threshold);
        let low = threshold / 3.0;
        let mut rest = first;
        while rest > 0 && speed[rest - 1] >= low {
            rest -= 1;
        }
        while rest > 0 && speed[rest - 1] < speed[rest] {
            rest -= 1;
        }
        ip = if rest < first { rest + 1 } else { first };
        let mut rest = last;
        while rest + 1 < speed.len() && speed[rest + 1] >= low {
            rest += 1;
        }
        while rest + 1 < speed.len() && speed[rest + 1] < speed[rest] {
            rest += 1;
        }
        fp = if rest > last { rest - 1 } else { last };
    }
    if let Some(t) = opts.ip_time_s {
        ip = nearest_frame(time_s, t, "IP")?;
    }
    if let Some(t) = opts.fp_time_s {
        fp = nearest_frame(time_s, t, "FP")?;
    }
    let ghjf = match opts.ghjf_time_s {
        Some(t) => nearest_frame(time_s, t, "GHJF")?,
        None if ip <= fp => (ip..=fp).fold(ip, |best, k| {
            if hip_angle[k] < hip_angle[best] {
                k
            } else {
                best
            }
        }),
        None => ip,
    };
    if !(ip < ghjf && ghjf < fp) {
        return Err(PhaseError::OutOfOrder {
            ip: time_s[ip],
            ghjf: time_s[ghjf],
            fp: time_s[fp.min(time_s.len() - 1)],
        });
    }
    Ok(Phases { ip, ghjf, fp })
}

/// The paper's Table 2 for one press.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// IP to FP, s.
    pub total_time_s: f64,
    pub pct_ip_to_ghjf: f64,
    pub pct_ghjf_to_fp: f64,
}

pub fn timing(time_s: &[f64], p: &Phases) -> Timing {
    let total = time_s[p.fp] - time_s[p.ip];
    let before = time_s[p.ghjf] - time_s[p.ip];
    Timing {
        total_time_s: total,
        pct_ip_to_ghjf: 100.0 * before / total,
        pct_ghjf_to_fp: 100.0 * (total - before) / total,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rest until 1 s, a smooth bump of speed to 4 s, rest after; hip smallest at 2 s.
    fn press() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=160).map(|k| k as f64 / 32.0).collect();
        let w = t
            .iter()
            .map(|&s| {
                if s > 1.0 && s < 4.0 {
                    -(std::f64::consts::PI * (s - 1.0) / 3.0).sin().powi(2)
                } else {
                    0.0
                }
            })
            .collect();
        let h = t.iter().map(|&s| 1.0 + (s - 2.0).powi(2)).collect();
        (t, w, h)
    }

    #[test]
    fn finds_events_known_by_construction() {
        let (t, w, h) = press();
        let p = detect_phases(&t, &w, &vec![0.0; t.len()], &h, &PhaseOptions::default()).unwrap();
        // Frames 32 (t = 1 s) and 128 (t = 4 s) have zero speed: the movement is 33 to 127.
        assert_eq!(
            p,
            Phases {
                ip: 33,
                ghjf: 64,
                fp: 127
            }
        );
        let tm = timing(&t, &p);
        assert!(
            (tm.total_time_s - 94.0 / 32.0).abs() < 1e-12
                && (tm.pct_ip_to_ghjf - 100.0 * 31.0 / 94.0).abs() < 1e-9
        );
    }

    #[test]
    fn times_override_and_are_checked() {
        let (t, w, h) = press();
        let o = PhaseOptions {
            ip_time_s: Some(0.5),
            fp_time_s: Some(4.51),
            ..Default::default()
        };
        let p = detect_phases(&t, &w, &w, &h, &o).unwrap();
        assert_eq!((p.ip, p.fp), (16, 144));
        let o = PhaseOptions {
            ip_time_s: Some(9.0),
            ..Default::default()
        };
        assert!(matches!(
            detect_phases(&t, &w, &w, &h, &o),
            Err(PhaseError::TimeOutsideTrial { .. })
        ));
        let o = PhaseOptions {
            ghjf_time_s: Some(4.2),
            ..Default::default()
        };
        assert!(matches!(
            detect_phases(&t, &w, &w, &h, &o),
            Err(PhaseError::OutOfOrder { .. })
        ));
        let z = vec![0.0; t.len()];
        assert!(matches!(
            detect_phases(&t, &z, &z, &h, &PhaseOptions::default()),
            Err(PhaseError::NoMovement { .. })
        ));
    }
}
