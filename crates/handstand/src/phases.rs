//! The phases of a press (docs/MODEL.md §6, docs/PHASES.md): initial position (IP), greatest hip
//! joint flexion (GHJF) and final position (FP), and the paper's Table 2 timing.
//!
//! Criteria (the paper gives none):
//! - the body's angular speed is `s = max(|omega2|, |omega3|)`, trunk and legs;
//! - the movement is where `s` reaches `threshold` (default 5 %) of its peak over the trial
//!   and stays there for at least `MIN_MOVING_S` (0.25 s): digitizing noise in a rest
//!   position (and the filter's edge effects) makes brief bumps of speed, a press does not;
//! - a press opens a joint: over the movement the shoulder or the hip angle must change by
//!   at least `MIN_PRESS_CHANGE_DEG` (30°), mostly one way (travelling at most
//!   `MAX_TRAVEL_PER_CHANGE` times its net change). A hold or a sway (a few degrees), or a
//!   wobble (back and forth), is not a press, and has no IP, GHJF or FP;
//! - IP: from the first frame of that movement, step back while `s` is above a third of the
//!   threshold, and then while it keeps falling, to the local minimum of `s` before the
//!   movement (the last frame of the initial rest); IP is the frame after it, the first
//!   frame of the movement. IP exists only if that minimum is a rest (`s` below the
//!   threshold): a trial that starts in the middle of the movement has none;
//! - FP: likewise forward from the last frame of the movement to the minimum after it; FP is
//!   the frame before it, where the movement comes to rest (the handstand, or where a failed
//!   press stops). A trial that ends while moving has none;
//! - GHJF: the frame of the smallest hip angle from IP (or the first frame) to FP (or the
//!   last); it exists only if the hip angle there is at least `MIN_FLEXION_CHANGE_DEG` (10°)
//!   smaller than at both ends of that range, so that it is a real turning point and not the
//!   edge of a cut trial.
//!
//! Stepping back to the minimum makes IP and FP independent of the threshold for presses
//! that start and end at rest, and robust to pauses in the middle of the movement. Any of
//! the three can be given as a time instead; the others are still detected. An event that
//! is not found is `None`, with the reason in `PhaseEvents::not_found`.

use std::fmt;

/// Frame indices of the three phase events of a whole press.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Phases {
    pub ip: usize,
    pub ghjf: usize,
    pub fp: usize,
}

/// The phase events found in a trial: any of them may be missing (half a press, a hold, any
/// motion that is not a press), each with the reason.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PhaseEvents {
    pub ip: Option<usize>,
    pub ghjf: Option<usize>,
    pub fp: Option<usize>,
    /// Why each missing event was not found: (event name, reason).
    pub not_found: Vec<(&'static str, String)>,
}

impl PhaseEvents {
    /// The frames a press's measures are taken over, of a trial of `frames` frames: IP to FP,
    /// or from the first frame where IP was not found and to the last where FP was not.
    pub fn movement_range(&self, frames: usize) -> (usize, usize) {
        (self.ip.unwrap_or(0), self.fp.unwrap_or(frames - 1))
    }

    /// All three events, when the trial holds a whole press.
    pub fn complete(&self) -> Option<Phases> {
        Some(Phases {
            ip: self.ip?,
            ghjf: self.ghjf?,
            fp: self.fp?,
        })
    }

    /// The events with their names: IP, GHJF, FP.
    pub fn named(&self) -> [(&'static str, Option<usize>); 3] {
        [("IP", self.ip), ("GHJF", self.ghjf), ("FP", self.fp)]
    }
}

impl From<Phases> for PhaseEvents {
    fn from(p: Phases) -> Self {
        PhaseEvents {
            ip: Some(p.ip),
            ghjf: Some(p.ghjf),
            fp: Some(p.fp),
            not_found: Vec::new(),
        }
    }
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

/// Options that cannot be used: these are errors, not missing events.
#[derive(Clone, Debug, PartialEq)]
pub enum PhaseError {
    /// A given time lies outside the trial.
    TimeOutsideTrial { event: &'static str, time_s: f64 },
    /// Given (or given and detected) events are out of order: IP < GHJF < FP is required.
    OutOfOrder {
        ip: Option<f64>,
        ghjf: Option<f64>,
        fp: Option<f64>,
    },
    /// The threshold is not in (0, 1).
    BadThreshold(f64),
}

fn time_or_dash(t: Option<f64>) -> String {
    t.map_or("not found".into(), |t| format!("{t} s"))
}

impl fmt::Display for PhaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PhaseError::TimeOutsideTrial { event, time_s } => {
                write!(f, "{event} time {time_s} s lies outside the trial")
            }
            PhaseError::OutOfOrder { ip, ghjf, fp } => write!(
                f,
                "phases out of order: IP {}, GHJF {}, FP {} (need IP < GHJF < FP)",
                time_or_dash(*ip),
                time_or_dash(*ghjf),
                time_or_dash(*fp)
            ),
            PhaseError::BadThreshold(t) => {
                write!(f, "phase threshold {t} must be between 0 and 1")
            }
        }
    }
}

impl std::error::Error for PhaseError {}

/// Below this peak speed (about 3 °/s) a trial holds no movement to find.
pub const MIN_PEAK_SPEED_RAD_S: f64 = 0.05;

/// Shortest run above the threshold that counts as movement, s.
pub const MIN_MOVING_S: f64 = 0.25;

/// Smallest net change of the shoulder or hip angle over the movement that makes it a press,
/// °. A press opens the shoulder by 100° or more, or the hip by about 90° (docs/MODEL.md §1); sway
/// in a hold and digitizing noise change them by a few degrees.
pub const MIN_PRESS_CHANGE_DEG: f64 = 30.0;

/// A press opens the joints mostly one way: the angle's total travel over the movement is at
/// most this multiple of its net change. (A press from an L-support opens the shoulder
/// monotonically; the hip closes and opens, travelling about twice its net change, but the
/// shoulder then qualifies.) A wobble travels many times its net change.
pub const MAX_TRAVEL_PER_CHANGE: f64 = 2.0;

/// How much smaller than at both ends of its range the hip angle at GHJF must be, °.
pub const MIN_FLEXION_CHANGE_DEG: f64 = 10.0;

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

/// First and last frame of the runs of `speed >= threshold` lasting at least `MIN_MOVING_S`,
/// or None if no run lasts that long.
fn sustained_motion(time_s: &[f64], speed: &[f64], threshold: f64) -> Option<(usize, usize)> {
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
    let mut long = runs
        .iter()
        .filter(|(a, b)| time_s[*b] - time_s[*a] >= MIN_MOVING_S);
    let first = long.next()?;
    let last = long.next_back().unwrap_or(first);
    Some((first.0, last.1))
}

/// Net change and total travel of an angle over a stretch of frames, °.
fn change_and_travel_deg(x: &[f64]) -> (f64, f64) {
    let net = x[x.len() - 1] - x[0];
    let travel: f64 = x.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    (net.abs().to_degrees(), travel.to_degrees())
}

/// Whether an angle changes as a press changes it (see `MIN_PRESS_CHANGE_DEG`).
fn opens_like_a_press((change, travel): (f64, f64)) -> bool {
    change >= MIN_PRESS_CHANGE_DEG && travel <= MAX_TRAVEL_PER_CHANGE * change
}

/// The automatic IP and FP, each found or with the reason it was not; or, as the error, why
/// the trial holds no press at all.
type Ends = Result<(Result<usize, String>, Result<usize, String>), String>;

/// The automatic IP and FP (see the module documentation).
fn detect_ends(
    time_s: &[f64],
    speed: &[f64],
    shoulder: &[f64],
    hip: &[f64],
    fraction: f64,
) -> Ends {
    let n = speed.len();
    let peak = speed.iter().copied().fold(0.0, f64::max);
    if !(peak >= MIN_PEAK_SPEED_RAD_S) {
        return Err(format!(
            "no movement: the trunk and legs never turn faster than {:.3} rad/s",
            if peak.is_finite() { peak } else { 0.0 }
        ));
    }
    let threshold = fraction * peak;
    let Some((first, last)) = sustained_motion(time_s, speed, threshold) else {
        return Err(format!(
            "no sustained movement: the trunk and legs turn faster than {:.0} % of their peak speed for less than {MIN_MOVING_S} s at a time",
            100.0 * fraction
        ));
    };
    let (s, h) = (
        change_and_travel_deg(&shoulder[first..=last]),
        change_and_travel_deg(&hip[first..=last]),
    );
    if !opens_like_a_press(s) && !opens_like_a_press(h) {
        return Err(format!(
            "not a press: over the movement ({:.3} s to {:.3} s) the shoulder angle changes by {:.0}° (travelling {:.0}°) and the hip angle by {:.0}° (travelling {:.0}°); a press opens one of them by at least {MIN_PRESS_CHANGE_DEG:.0}°, mostly one way (a hold, a sway or a wobble?)",
            time_s[first], time_s[last], s.0, s.1, h.0, h.1
        ));
    }
    let low = threshold / 3.0;
    let mut rest = first;
    while rest > 0 && speed[rest - 1] >= low {
        rest -= 1;
    }
    while rest > 0 && speed[rest - 1] < speed[rest] {
        rest -= 1;
    }
    let ip = if rest < first && speed[rest] < threshold {
        Ok(rest + 1)
    } else {
        Err(format!(
            "the trial starts in the middle of the movement (trunk and legs at {:.2} rad/s, {:.0} % of their peak, at {:.3} s): no rest before it",
            speed[0],
            100.0 * speed[0] / peak,
            time_s[0]
        ))
    };
    let mut rest = last;
    while rest + 1 < n && speed[rest + 1] >= low {
        rest += 1;
    }
    while rest + 1 < n && speed[rest + 1] < speed[rest] {
        rest += 1;
    }
    let fp = if rest > last && speed[rest] < threshold {
        Ok(rest - 1)
    } else {
        Err(format!(
            "the trial ends in the middle of the movement (trunk and legs at {:.2} rad/s, {:.0} % of their peak, at {:.3} s): no rest after it",
            speed[n - 1],
            100.0 * speed[n - 1] / peak,
            time_s[n - 1]
        ))
    };
    Ok((ip, fp))
}

/// Finds IP, GHJF and FP. `omega_trunk` and `omega_legs` are omega2 and omega3 (rad/s),
/// `shoulder` and `hip` the joint angles (rad), all one entry per frame. Events given as
/// times are used as given; the others are detected, or reported missing with the reason.
pub fn detect_phases(
    time_s: &[f64],
    omega_trunk: &[f64],
    omega_legs: &[f64],
    shoulder: &[f64],
    hip: &[f64],
    opts: &PhaseOptions,
) -> Result<PhaseEvents, PhaseError> {
    if !(opts.threshold > 0.0 && opts.threshold < 1.0) {
        return Err(PhaseError::BadThreshold(opts.threshold));
    }
    let n = time_s.len();
    let given = |t: Option<f64>, event| t.map(|t| nearest_frame(time_s, t, event)).transpose();
    let (ip_given, ghjf_given, fp_given) = (
        given(opts.ip_time_s, "IP")?,
        given(opts.ghjf_time_s, "GHJF")?,
        given(opts.fp_time_s, "FP")?,
    );
    let ends = if ip_given.is_some() && fp_given.is_some() {
        Ok((Ok(0), Ok(0)))
    } else {
        let speed: Vec<f64> = omega_trunk
            .iter()
            .zip(omega_legs)
            .map(|(a, b)| a.abs().max(b.abs()))
            .collect();
        detect_ends(time_s, &speed, shoulder, hip, opts.threshold)
    };
    let no_press = ends.as_ref().err().cloned();
    let (ip, fp) = ends.unwrap_or_else(|why| (Err(why.clone()), Err(why)));
    let mut not_found = Vec::new();
    let mut take =
        |given: Option<usize>, detected: Result<usize, String>, name| match (given, detected) {
            (Some(k), _) | (None, Ok(k)) => Some(k),
            (None, Err(why)) => {
                not_found.push((name, why));
                None
            }
        };
    let (ip, fp) = (take(ip_given, ip, "IP"), take(fp_given, fp, "FP"));
    let mut events = PhaseEvents {
        ip,
        ghjf: None,
        fp,
        not_found,
    };
    events.ghjf = match (ghjf_given, no_press) {
        (Some(k), _) => Some(k),
        (None, Some(why)) if events.ip.is_none() && events.fp.is_none() => {
            events.not_found.push(("GHJF", why));
            None
        }
        (None, _) => {
            let (lo, hi) = (events.ip.unwrap_or(0), events.fp.unwrap_or(n - 1));
            let deepest =
                (lo..=hi.max(lo)).fold(lo, |best, k| if hip[k] < hip[best] { k } else { best });
            let margin = MIN_FLEXION_CHANGE_DEG.to_radians();
            if lo < hi && hip[lo] - hip[deepest] >= margin && hip[hi] - hip[deepest] >= margin {
                Some(deepest)
            } else {
                events.not_found.push((
                    "GHJF",
                    format!(
                        "the smallest hip angle from {:.3} s to {:.3} s, {:.0}° at {:.3} s, is not a turning point: the hip angle is {:.0}° at the start of that range and {:.0}° at its end (the trial may stop or start at the deepest pike)",
                        time_s[lo],
                        time_s[hi],
                        hip[deepest].to_degrees(),
                        time_s[deepest],
                        hip[lo].to_degrees(),
                        hip[hi].to_degrees()
                    ),
                ));
                None
            }
        }
    };
    let order = [events.ip, events.ghjf, events.fp];
    let known: Vec<usize> = order.iter().flatten().copied().collect();
    if known.windows(2).any(|w| w[0] >= w[1]) {
        let t = |k: Option<usize>| k.map(|k| time_s[k]);
        return Err(PhaseError::OutOfOrder {
            ip: t(events.ip),
            ghjf: t(events.ghjf),
            fp: t(events.fp),
        });
    }
    Ok(events)
}

/// The paper's Table 2 for one press; entries that need a missing event are `None`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timing {
    /// IP to FP, s.
    pub total_time_s: Option<f64>,
    pub pct_ip_to_ghjf: Option<f64>,
    pub pct_ghjf_to_fp: Option<f64>,
}

pub fn timing(time_s: &[f64], p: &PhaseEvents) -> Timing {
    let total = p.ip.zip(p.fp).map(|(ip, fp)| time_s[fp] - time_s[ip]);
    let before = p.ip.zip(p.ghjf).map(|(ip, g)| time_s[g] - time_s[ip]);
    let share = total.zip(before).map(|(t, b)| 100.0 * b / t);
    Timing {
        total_time_s: total,
        pct_ip_to_ghjf: share,
        pct_ghjf_to_fp: share.map(|s| 100.0 - s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rest until 1 s, a smooth bump of trunk speed to 4 s, rest after; the hip smallest at
    /// 2 s (radians: 1 + (t - 2)²), the shoulder opening 2 rad over the movement.
    fn press() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=160).map(|k| k as f64 / 32.0).collect();
        let moving = |s: f64| s > 1.0 && s < 4.0;
        let w = t
            .iter()
            .map(|&s| {
                if moving(s) {
                    -(std::f64::consts::PI * (s - 1.0) / 3.0).sin().powi(2)
                } else {
                    0.0
                }
            })
            .collect();
        let h = t.iter().map(|&s| 1.0 + (s - 2.0).powi(2)).collect();
        let sh = t
            .iter()
            .map(|&s| 2.0 * ((s - 1.0) / 3.0).clamp(0.0, 1.0))
            .collect();
        (t, w, sh, h)
    }

    fn detect(
        t: &[f64],
        w: &[f64],
        sh: &[f64],
        h: &[f64],
        o: &PhaseOptions,
    ) -> Result<PhaseEvents, PhaseError> {
        detect_phases(t, w, &vec![0.0; t.len()], sh, h, o)
    }

    #[test]
    fn finds_events_known_by_construction() {
        let (t, w, sh, h) = press();
        let p = detect(&t, &w, &sh, &h, &PhaseOptions::default()).unwrap();
        // Frames 32 (t = 1 s) and 128 (t = 4 s) have zero speed: the movement is 33 to 127.
        assert_eq!(
            p.complete(),
            Some(Phases {
                ip: 33,
                ghjf: 64,
                fp: 127
            })
        );
        assert!(p.not_found.is_empty());
        let tm = timing(&t, &p);
        assert!((tm.total_time_s.unwrap() - 94.0 / 32.0).abs() < 1e-12);
        assert!((tm.pct_ip_to_ghjf.unwrap() - 100.0 * 31.0 / 94.0).abs() < 1e-9);
        assert!((tm.pct_ghjf_to_fp.unwrap() - 100.0 * 63.0 / 94.0).abs() < 1e-9);
    }

    #[test]
    fn times_override_and_are_checked() {
        let (t, w, sh, h) = press();
        let o = PhaseOptions {
            ip_time_s: Some(0.5),
            fp_time_s: Some(4.51),
            ..Default::default()
        };
        let p = detect(&t, &w, &sh, &h, &o).unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (Some(16), Some(64), Some(144)));
        // A partial override: FP given, IP and GHJF detected.
        let o = PhaseOptions {
            fp_time_s: Some(4.5),
            ..Default::default()
        };
        let p = detect(&t, &w, &sh, &h, &o).unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (Some(33), Some(64), Some(144)));
        let o = PhaseOptions {
            ip_time_s: Some(9.0),
            ..Default::default()
        };
        assert_eq!(
            detect(&t, &w, &sh, &h, &o),
            Err(PhaseError::TimeOutsideTrial {
                event: "IP",
                time_s: 9.0
            })
        );
        let o = PhaseOptions {
            ghjf_time_s: Some(4.2),
            ..Default::default()
        };
        let e = detect(&t, &w, &sh, &h, &o).unwrap_err();
        assert_eq!(
            e.to_string(),
            "phases out of order: IP 1.03125 s, GHJF 4.1875 s, FP 3.96875 s (need IP < GHJF < FP)"
        );
        let o = PhaseOptions {
            threshold: 1.0,
            ..Default::default()
        };
        assert_eq!(
            detect(&t, &w, &sh, &h, &o),
            Err(PhaseError::BadThreshold(1.0))
        );
    }

    #[test]
    fn no_movement_and_holds_have_no_events() {
        let (t, w, sh, h) = press();
        let z = vec![0.0; t.len()];
        let p = detect(&t, &z, &sh, &h, &PhaseOptions::default()).unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (None, None, None));
        assert_eq!(p.not_found.len(), 3);
        assert!(
            p.not_found[0].1.starts_with("no movement"),
            "{:?}",
            p.not_found
        );
        // The trunk sways but the joint angles barely change: a hold, not a press.
        let still = vec![1.0; t.len()];
        let p = detect(&t, &w, &still, &still, &PhaseOptions::default()).unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (None, None, None));
        assert!(
            p.not_found[0].1.starts_with("not a press"),
            "{:?}",
            p.not_found
        );
        // A wobble: the hip goes back and forth by 60°, net change small.
        let wobble: Vec<f64> = t.iter().map(|s| 1.5 + 0.5 * (8.0 * s).sin()).collect();
        let speed: Vec<f64> = t.iter().map(|s| 4.0 * (8.0 * s).cos()).collect();
        let p = detect(&t, &speed, &still, &wobble, &PhaseOptions::default()).unwrap();
        assert_eq!(
            (p.ip, p.ghjf, p.fp),
            (None, None, None),
            "{:?}",
            p.not_found
        );
    }

    #[test]
    fn half_presses_have_the_events_they_hold() {
        let (t, w, sh, h) = press();
        // Cut at GHJF (frame 64): IP found, GHJF is the trial's edge, FP not reached.
        let cut = 65;
        let p = detect(
            &t[..cut],
            &w[..cut],
            &sh[..cut],
            &h[..cut],
            &PhaseOptions::default(),
        )
        .unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (Some(33), None, None));
        let names: Vec<&str> = p.not_found.iter().map(|n| n.0).collect();
        assert_eq!(names, ["FP", "GHJF"]);
        assert!(p.not_found[0]
            .1
            .starts_with("the trial ends in the middle of the movement"));
        // From GHJF to the end: FP found, IP not.
        let from = 64;
        let p = detect(
            &t[from..],
            &w[from..],
            &sh[from..],
            &h[from..],
            &PhaseOptions::default(),
        )
        .unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (None, None, Some(127 - from)));
        assert!(p.not_found[0]
            .1
            .starts_with("the trial starts in the middle"));
        // Cut after GHJF, before FP: the turning point is inside, so GHJF is found.
        let cut = 100;
        let p = detect(
            &t[..cut],
            &w[..cut],
            &sh[..cut],
            &h[..cut],
            &PhaseOptions::default(),
        )
        .unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (Some(33), Some(64), None));
        assert_eq!(timing(&t, &p), Timing::default());
    }

    #[test]
    fn events_convert_and_name_themselves() {
        let p = Phases {
            ip: 3,
            ghjf: 7,
            fp: 12,
        };
        let e = PhaseEvents::from(p);
        assert_eq!(
            e,
            PhaseEvents {
                ip: Some(3),
                ghjf: Some(7),
                fp: Some(12),
                not_found: Vec::new()
            }
        );
        assert_eq!(e.complete(), Some(p));
        let half = PhaseEvents { ghjf: None, ..e };
        assert_eq!(
            half.named(),
            [("IP", Some(3)), ("GHJF", None), ("FP", Some(12))]
        );
        assert_eq!(half.complete(), None);
    }

    #[test]
    fn given_times_snap_to_the_nearest_frame_within_half_a_step() {
        // Frames 1/8 s apart from 1 s: half a step (1/16 s) beyond either end is still in the
        // trial, a bit more is not.
        let t = [1.0, 1.125, 1.25, 1.375, 1.5];
        let at = |s: f64| nearest_frame(&t, s, "IP");
        let outside = |s: f64| {
            Err(PhaseError::TimeOutsideTrial {
                event: "IP",
                time_s: s,
            })
        };
        assert_eq!(at(0.9375), Ok(0));
        assert_eq!(at(0.94), Ok(0));
        assert_eq!(at(0.93), outside(0.93));
        assert_eq!(at(1.5625), Ok(4));
        assert_eq!(at(1.56), Ok(4));
        assert_eq!(at(1.57), outside(1.57));
        assert_eq!(at(1.5), Ok(4));
        // Nearest, and a time halfway between two frames takes the earlier.
        assert_eq!(at(1.2), Ok(2));
        assert_eq!(at(1.1875), Ok(1));
        assert_eq!(at(1.19), Ok(2));
        assert!(matches!(
            at(f64::NAN),
            Err(PhaseError::TimeOutsideTrial { event: "IP", .. })
        ));
        assert_eq!(at(f64::INFINITY), outside(f64::INFINITY));
        // A single frame has no step: only its own time is in the trial.
        assert_eq!(nearest_frame(&[2.0], 2.0, "FP"), Ok(0));
        assert_eq!(
            nearest_frame(&[2.0], 2.01, "FP"),
            Err(PhaseError::TimeOutsideTrial {
                event: "FP",
                time_s: 2.01
            })
        );
    }

    #[test]
    fn sustained_runs_last_a_quarter_second_from_the_threshold_up() {
        // Frames 1/8 s apart from 1 s. Runs at or above 0.5: frames 2-4 (0.25 s, long:
        // frame 2 sits exactly at the threshold, which counts as moving), 7 (short), 9-12
        // (long), 15 (short). The movement is from the first long run to the last.
        let t: Vec<f64> = (0..17).map(|k| 1.0 + k as f64 / 8.0).collect();
        let mut speed = vec![0.0; 17];
        for (k, v) in [(2, 0.5), (3, 1.0), (4, 1.0), (7, 2.0)] {
            speed[k] = v;
        }
        for k in [9, 10, 11, 12, 15] {
            speed[k] = 1.0;
        }
        assert_eq!(sustained_motion(&t, &speed, 0.5), Some((2, 12)));
        // A burst of 0.125 s, late in the trial, is not sustained.
        let mut burst = vec![0.0; 17];
        burst[13] = 1.0;
        burst[14] = 1.0;
        assert_eq!(sustained_motion(&t, &burst, 0.5), None);
    }

    #[test]
    fn a_press_opens_a_joint_by_30_degrees_mostly_one_way() {
        assert!(opens_like_a_press((30.0, 60.0)));
        assert!(opens_like_a_press((40.0, 70.0)));
        assert!(!opens_like_a_press((29.9, 29.9)));
        assert!(!opens_like_a_press((40.0, 80.5)));
    }

    /// The automatic ends of a trial of frames 1/32 s apart with the given speed, the
    /// shoulder opening 2 rad over the trial and the hip still.
    fn ends(speed: &[f64]) -> Ends {
        let n = speed.len();
        let t: Vec<f64> = (0..n).map(|k| k as f64 / 32.0).collect();
        let shoulder: Vec<f64> = (0..n).map(|k| 2.0 * k as f64 / (n - 1) as f64).collect();
        detect_ends(&t, speed, &shoulder, &vec![1.0; n], 0.05)
    }

    #[test]
    fn a_pause_just_before_the_press_belongs_to_it() {
        // Threshold 0.05 (5 % of the peak 1), a third of it 0.017. A brief start (frames
        // 10-12, 0.1) and a pause above a third of the threshold (13-15, 0.03) before the
        // sustained movement (16-47): IP steps back over the pause to the rest at frame 9.
        let mut speed = vec![0.0; 64];
        speed[10..13].fill(0.1);
        speed[13..16].fill(0.03);
        speed[16..48].fill(1.0);
        assert_eq!(ends(&speed), Ok((Ok(10), Ok(47))));
        // The same pause after the movement belongs to it too; FP is the frame before the
        // rest at frame 54, the first below a third of the threshold (noise at 0.01 after it
        // is no further fall).
        let mut mirrored: Vec<f64> = speed.iter().rev().copied().collect();
        mirrored[55..].fill(0.01);
        assert_eq!(ends(&mirrored), Ok((Ok(16), Ok(53))));
    }

    #[test]
    fn a_trial_that_starts_in_a_brief_movement_has_no_ip() {
        // Frames 0-1 at the threshold itself (0.05, a short run), a pause, then the sustained
        // movement (4-39): stepping back reaches the first frame, which is not at rest.
        let mut speed = vec![0.0; 64];
        speed[0..2].fill(0.05);
        speed[2..4].fill(0.03);
        speed[4..40].fill(1.0);
        assert_eq!(
            ends(&speed),
            Ok((
                Err("the trial starts in the middle of the movement (trunk and legs at 0.05 rad/s, 5 % of their peak, at 0.000 s): no rest before it".into()),
                Ok(39)
            ))
        );
        let mirrored: Vec<f64> = speed.iter().rev().copied().collect();
        assert_eq!(
            ends(&mirrored),
            Ok((
                Ok(24),
                Err("the trial ends in the middle of the movement (trunk and legs at 0.05 rad/s, 5 % of their peak, at 1.969 s): no rest after it".into())
            ))
        );
    }

    #[test]
    fn a_rest_with_noise_is_still_a_rest() {
        // The press at 4 times the speed, with 0.01 rad/s of noise everywhere: the noise is
        // below the threshold (5 % of 4.01 rad/s) and below a third of it, so the events are
        // those of the clean press.
        let (t, w, sh, h) = press();
        let noisy: Vec<f64> = w.iter().map(|v| 4.0 * v - 0.01).collect();
        let p = detect(&t, &noisy, &sh, &h, &PhaseOptions::default()).unwrap();
        assert_eq!(
            p.complete(),
            Some(Phases {
                ip: 33,
                ghjf: 64,
                fp: 127
            })
        );
    }

    #[test]
    fn the_threshold_must_lie_strictly_between_0_and_1() {
        let (t, w, sh, h) = press();
        for bad in [0.0, 1.0, -0.1, f64::NAN] {
            let o = PhaseOptions {
                threshold: bad,
                ..Default::default()
            };
            let e = detect(&t, &w, &sh, &h, &o).unwrap_err();
            assert!(matches!(e, PhaseError::BadThreshold(x) if x.to_bits() == bad.to_bits()));
        }
    }

    #[test]
    fn a_given_fp_still_lets_ghjf_be_found_without_movement() {
        // The speeds show no movement (so IP is not found), but with FP given the hip angle
        // from the first frame to FP still has its turning point at 2 s (frame 64).
        let (t, _, sh, h) = press();
        let z = vec![0.0; t.len()];
        let o = PhaseOptions {
            fp_time_s: Some(4.5),
            ..Default::default()
        };
        let p = detect(&t, &z, &sh, &h, &o).unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (None, Some(64), Some(144)));
        let names: Vec<&str> = p.not_found.iter().map(|n| n.0).collect();
        assert_eq!(names, ["IP"]);
        // Likewise with IP given.
        let o = PhaseOptions {
            ip_time_s: Some(0.5),
            ..Default::default()
        };
        let p = detect(&t, &z, &sh, &h, &o).unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (Some(16), Some(64), None));
    }

    #[test]
    fn a_held_pike_has_its_ghjf_at_its_first_frame() {
        // The hip stays at its smallest from 1.75 s to 2.25 s (frames 56 to 72).
        let (t, w, sh, _) = press();
        let h: Vec<f64> = t
            .iter()
            .map(|s| 1.0 + ((s - 2.0f64).abs() - 0.25).max(0.0).powi(2))
            .collect();
        let p = detect(&t, &w, &sh, &h, &PhaseOptions::default()).unwrap();
        assert_eq!((p.ip, p.ghjf, p.fp), (Some(33), Some(56), Some(127)));
    }
}
