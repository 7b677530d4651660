//! Is this a human body? Checks on the digitized segment lengths before any physics
//! (docs/INPUT.md, "Plausibility").
//!
//! A file in millimetres read as metres gives a 600 m arm; in metres read as millimetres, a
//! 0.6 mm one. Both give joint torques, and both are wrong by a factor of 10⁶ or more. The
//! median link lengths are compared with those of human bodies; when they are off, the factor
//! of 10, 100 or 1000 that would make them human is reported, so that the unit can be named.

use crate::segments::LinkId;
use std::fmt;

/// Plausible median link lengths, m: (shortest, longest) for arms (wrist to shoulder), trunk
/// (shoulder to hip) and legs (hip to ankle).
///
/// Winter's body-segment proportions (Biomechanics and Motor Control of Human Movement, 4th
/// ed., Fig. 4.1) give shoulder to wrist 0.332 H, shoulder to hip (greater trochanter) 0.288 H
/// and hip to ankle 0.491 H for a stature H. Statures from 1.0 m (a small child) to 2.2 m give
/// arms 0.33-0.73 m, trunk 0.29-0.63 m, legs 0.49-1.08 m. Markers and video keypoints do not
/// sit on the joint centres, and a link seen out of the camera's plane looks shorter: the
/// ranges are widened to 0.7 x the shortest and 1.3 x the longest.
pub const HUMAN_LINK_LENGTHS_M: [(f64, f64); 3] = [(0.23, 0.95), (0.20, 0.82), (0.34, 1.40)];

/// Factors tried to explain implausible lengths: a wrong unit.
pub const UNIT_FACTORS: [f64; 6] = [1e-3, 1e-2, 1e-1, 1e1, 1e2, 1e3];

/// The digitized lengths are not those of a human body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImplausibleLengths {
    /// Median link lengths, m, as read.
    pub medians_m: [f64; 3],
    /// The factor (one of `UNIT_FACTORS`) that would make every link plausible, if any.
    pub plausible_factor: Option<f64>,
}

fn plausible(lengths_m: &[f64; 3]) -> bool {
    lengths_m
        .iter()
        .zip(HUMAN_LINK_LENGTHS_M)
        .all(|(l, (lo, hi))| *l >= lo && *l <= hi)
}

/// Checks the median link lengths (arms, trunk, legs), m.
pub fn check_link_lengths(medians_m: [f64; 3]) -> Result<(), ImplausibleLengths> {
    if plausible(&medians_m) {
        return Ok(());
    }
    Err(ImplausibleLengths {
        medians_m,
        plausible_factor: UNIT_FACTORS
            .into_iter()
            .find(|f| plausible(&medians_m.map(|l| l * f))),
    })
}

impl fmt::Display for ImplausibleLengths {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let describe = |l: [f64; 3]| {
            LinkId::ALL
                .iter()
                .map(|id| format!("{} {}", id.key(), metres(l[id.index()])))
                .collect::<Vec<_>>()
                .join(", ")
        };
        write!(
            f,
            "the digitized segment lengths are not those of a human body: median {} where a body has {}",
            describe(self.medians_m),
            LinkId::ALL
                .iter()
                .map(|id| {
                    let (lo, hi) = HUMAN_LINK_LENGTHS_M[id.index()];
                    format!("{} {lo}-{hi} m", id.key())
                })
                .collect::<Vec<_>>()
                .join(", ")
        )?;
        if let Some(k) = self.plausible_factor {
            write!(
                f,
                "; scaled by {} they would be ({})",
                if k < 1.0 {
                    format!("1/{:.0}", 1.0 / k)
                } else {
                    format!("{k:.0}")
                },
                describe(self.medians_m.map(|l| l * k))
            )?;
        }
        Ok(())
    }
}

/// A length for a message: enough digits whatever its size.
fn metres(l: f64) -> String {
    if l >= 10.0 {
        format!("{l:.0} m")
    } else if l >= 0.1 {
        format!("{l:.3} m")
    } else {
        format!("{l:.2e} m")
    }
}

impl std::error::Error for ImplausibleLengths {}

/// A subject's given link length against the digitized median: beyond this relative
/// difference a warning.
pub const SUBJECT_LENGTH_WARNING: f64 = 0.15;

/// Beyond this ratio (either way) between a given and a digitized length, an error: the
/// subject file belongs to someone else, or the trial is scaled wrongly.
pub const SUBJECT_LENGTH_ERROR_RATIO: f64 = 1.5;

/// How a subject's given link length compares with the digitized one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LengthAgreement {
    Agrees,
    /// More than `SUBJECT_LENGTH_WARNING` apart.
    Differs,
    /// More than `SUBJECT_LENGTH_ERROR_RATIO` apart.
    Contradicts,
}

pub fn compare_lengths(given_m: f64, digitized_m: f64) -> LengthAgreement {
    let ratio = given_m / digitized_m;
    if !(1.0 / SUBJECT_LENGTH_ERROR_RATIO..=SUBJECT_LENGTH_ERROR_RATIO).contains(&ratio) {
        LengthAgreement::Contradicts
    } else if (ratio - 1.0).abs() > SUBJECT_LENGTH_WARNING {
        LengthAgreement::Differs
    } else {
        LengthAgreement::Agrees
    }
}

/// Body masses, kg, of people who press to a handstand: from a young child (a 6-year-old
/// weighs about 20 kg) to a heavy adult athlete. Outside it the mass is more likely a wrong
/// unit (158 kg is 158 lb, 71.7 kg) than a gymnast, so it is a warning, not an error.
pub const PLAUSIBLE_BODY_MASS_KG: (f64, f64) = (20.0, 150.0);

/// Kilograms in a pound (avoirdupois), exact by definition.
pub const KG_PER_POUND: f64 = 0.453_592_37;

/// Whether a body mass is a person's who presses (`PLAUSIBLE_BODY_MASS_KG`, ends included).
pub fn body_mass_plausible(mass_kg: f64) -> bool {
    (PLAUSIBLE_BODY_MASS_KG.0..=PLAUSIBLE_BODY_MASS_KG.1).contains(&mass_kg)
}

/// Durations, s, of a press from IP to FP: the paper's films took 3.7-6.0 s (Table 2), and a
/// slow, controlled press in training about twice that. Far outside, the torques describe a
/// throw or a hold, not a press.
pub const PLAUSIBLE_PRESS_TIME_S: (f64, f64) = (2.0, 12.0);

/// Whether a press of this duration, IP to FP, is one a gymnast performs.
pub fn press_time_plausible(time_s: f64) -> bool {
    (PLAUSIBLE_PRESS_TIME_S.0..=PLAUSIBLE_PRESS_TIME_S.1).contains(&time_s)
}

/// Winter's body-segment proportions (the source of `HUMAN_LINK_LENGTHS_M`): shoulder to
/// wrist, shoulder to hip (greater trochanter) and hip to ankle as shares of the stature.
pub const LINK_SHARES_OF_STATURE: [f64; 3] = [0.332, 0.288, 0.491];

/// Beyond this relative difference a digitized link disagrees with the subject's stature:
/// people differ from Winter's proportions by about a tenth, and markers and a camera's
/// projection add as much again.
pub const STATURE_LENGTH_WARNING: f64 = 0.25;

/// Statures, m, a subject file may give: outside, the number is in another unit.
pub const PLAUSIBLE_STATURE_M: (f64, f64) = (0.8, 2.5);

/// The links (index, length from the stature, m) whose digitized median differs from what
/// the stature gives by more than `STATURE_LENGTH_WARNING`.
pub fn stature_disagreements(stature_m: f64, medians_m: [f64; 3]) -> Vec<(usize, f64)> {
    (0..3)
        .map(|i| (i, LINK_SHARES_OF_STATURE[i] * stature_m))
        .filter(|&(i, expected)| (medians_m[i] / expected - 1.0).abs() > STATURE_LENGTH_WARNING)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_are_checked_against_the_stature_by_winters_proportions() {
        // 1.70 m: arms 0.564, trunk 0.490, legs 0.835 m.
        assert!(stature_disagreements(1.70, [0.60, 0.53, 0.92]).is_empty());
        let off = stature_disagreements(1.70, [0.60, 0.70, 0.92]);
        assert_eq!(off.len(), 1);
        assert_eq!(off[0].0, 1);
        assert!((off[0].1 - 0.4896).abs() < 1e-9);
        // A trial scaled in centimetres disagrees everywhere.
        assert_eq!(stature_disagreements(1.70, [60.0, 53.0, 92.0]).len(), 3);
    }

    #[test]
    fn body_masses_and_press_times_have_closed_ranges() {
        for (kg, ok) in [
            (19.9, false),
            (20.0, true),
            (68.0, true),
            (150.0, true),
            (158.0, false),
        ] {
            assert_eq!(body_mass_plausible(kg), ok, "{kg} kg");
        }
        for (s, ok) in [
            (0.5, false),
            (1.99, false),
            (2.0, true),
            (5.9, true),
            (12.0, true),
            (12.5, false),
        ] {
            assert_eq!(press_time_plausible(s), ok, "{s} s");
        }
        assert!((158.0 * KG_PER_POUND - 71.667).abs() < 1e-3);
    }

    const BODY: [f64; 3] = [0.60, 0.53, 0.92];

    #[test]
    fn human_lengths_pass_and_wrong_units_are_named() {
        assert_eq!(check_link_lengths(BODY), Ok(()));
        for (k, factor) in [(1000.0, 1e-3), (100.0, 1e-2), (0.001, 1e3), (0.1, 1e1)] {
            let e = check_link_lengths(BODY.map(|l| l * k)).unwrap_err();
            assert_eq!(e.plausible_factor, Some(factor), "x{k}");
        }
        let e = check_link_lengths([600.1, 530.0, 920.0]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the digitized segment lengths are not those of a human body: median arms 600 m, trunk 530 m, legs 920 m where a body has arms 0.23-0.95 m, trunk 0.2-0.82 m, legs 0.34-1.4 m; scaled by 1/1000 they would be (arms 0.600 m, trunk 0.530 m, legs 0.920 m)"
        );
        // A body no factor explains: a 2 m trunk on 0.6 m arms.
        assert_eq!(
            check_link_lengths([0.6, 2.0, 0.9])
                .unwrap_err()
                .plausible_factor,
            None
        );
        // Each range's ends are inside, just beyond is not.
        for i in 0..3 {
            let (lo, hi) = HUMAN_LINK_LENGTHS_M[i];
            let mut l = BODY;
            l[i] = lo;
            assert!(check_link_lengths(l).is_ok());
            l[i] = hi;
            assert!(check_link_lengths(l).is_ok());
            l[i] = hi * 1.01;
            assert!(check_link_lengths(l).is_err());
            l[i] = lo * 0.99;
            assert!(check_link_lengths(l).is_err());
        }
    }

    #[test]
    fn subject_lengths_agree_differ_or_contradict() {
        use LengthAgreement::*;
        assert_eq!(compare_lengths(0.60, 0.60), Agrees);
        assert_eq!(compare_lengths(0.68, 0.60), Agrees);
        assert_eq!(compare_lengths(0.70, 0.60), Differs);
        assert_eq!(compare_lengths(0.50, 0.60), Differs);
        assert_eq!(compare_lengths(0.91, 0.60), Contradicts);
        assert_eq!(compare_lengths(0.39, 0.60), Contradicts);
        assert_eq!(compare_lengths(f64::NAN, 0.60), Contradicts);
    }
}
