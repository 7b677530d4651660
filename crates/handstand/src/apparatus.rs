//! What the hands are on. The paper's presses are on the parallel bars: the hands grip a
//! bar above the floor, so the legs may pass below the hands' level (docs/MODEL.md §1; its
//! subject 5's ankle goes 34 cm below the wrist). On the floor they cannot: an ankle below
//! the hands there is a digitizing or labelling error, or a press that was not on the floor.
//! The model is the same on both (a chain pinned at the wrist); only what is plausible and
//! what the figures draw differ.

use crate::analysis::Analysis;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Apparatus {
    /// The paper's: hands on the rails of parallel bars.
    #[default]
    ParallelBars,
    Floor,
}

/// The names a subject or trial file gives, in `Apparatus` order.
pub const APPARATUS_NAMES: [&str; 2] = ["parallel-bars", "floor"];

/// How far below the hands (m) an ankle may be digitized on the floor before it is a
/// warning: a foot on the floor puts the ankle some centimetres above the hands' level, and
/// digitizing noise is millimetres.
pub const FLOOR_TOLERANCE_M: f64 = 0.01;

impl Apparatus {
    pub fn name(self) -> &'static str {
        match self {
            Apparatus::ParallelBars => APPARATUS_NAMES[0],
            Apparatus::Floor => APPARATUS_NAMES[1],
        }
    }

    /// The apparatus of a name in `APPARATUS_NAMES` (case-insensitive), if it is one.
    pub fn from_name(name: &str) -> Option<Apparatus> {
        [Apparatus::ParallelBars, Apparatus::Floor]
            .into_iter()
            .find(|a| a.name().eq_ignore_ascii_case(name.trim()))
    }
}

/// The ankle's lowest point below the wrist over the press (IP to FP, or the whole trial
/// where those are missing): (how far below, m, positive downwards; the first frame there),
/// if it is below.
pub fn lowest_ankle_below_wrist(a: &Analysis) -> Option<(f64, usize)> {
    let (first, last) = a.movement_range();
    (first..=last)
        .map(|k| {
            let p = &a.frames[k].posture;
            (p.wrist.y - p.ankle.y, k)
        })
        .filter(|(below, _)| *below > 0.0)
        // The first frame of the lowest point, where a still ankle stays low.
        .fold(None, |lowest, (below, k)| match lowest {
            Some((deepest, _)) if deepest >= below => lowest,
            _ => Some((below, k)),
        })
}

/// The warning for a press on `apparatus` whose ankle goes where that apparatus does not
/// let it: on the floor, more than `FLOOR_TOLERANCE_M` below the hands.
pub fn warning(a: &Analysis, apparatus: Apparatus) -> Option<String> {
    if apparatus != Apparatus::Floor {
        return None;
    }
    let (below, k) = lowest_ankle_below_wrist(a).filter(|(b, _)| *b > FLOOR_TOLERANCE_M)?;
    Some(format!(
        "the press is on the floor (apparatus = \"floor\"), but the ankle goes {:.1} cm below the hands at {:.2} s (frame {k}): on a floor the feet would go through it; check the markers, or declare apparatus = \"parallel-bars\"",
        100.0 * below,
        a.frames[k].time_s
    ))
}

impl Analysis {
    /// This analysis of a press on `apparatus`: it records it, and warns where the press
    /// goes where the apparatus does not let it (`warning`).
    pub fn on_apparatus(mut self, apparatus: Apparatus) -> Analysis {
        self.apparatus = apparatus;
        self.warnings.extend(warning(&self, apparatus));
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{analyze, AnalysisOptions, CutoffChoice, Trial};
    use crate::posture::Posture;
    use crate::segments::{table_by_name, Subject};
    use crate::vec2::Vec2;

    /// A still pike on the hands, legs 0.95 m long, the ankle `ankle_y` m from the wrist's
    /// level.
    fn still(ankle_y: f64) -> Analysis {
        let hip = Vec2::new(0.6, 0.4);
        let drop = hip.y - ankle_y;
        let posture = Posture {
            wrist: Vec2::new(0.0, 0.0),
            shoulder: Vec2::new(0.1, 0.55),
            hip,
            ankle: Vec2::new(hip.x - (0.95f64.powi(2) - drop * drop).sqrt(), ankle_y),
        };
        let trial = Trial {
            time_s: (0..12).map(|k| k as f64 / 30.0).collect(),
            postures: vec![posture; 12],
        };
        let subject = Subject::new(60.0, table_by_name("dempster").expect("a known table"));
        let opts = AnalysisOptions {
            cutoff: CutoffChoice::None,
            ..Default::default()
        };
        analyze(&trial, &subject, &opts).expect("a still pike analyses")
    }

    #[test]
    fn names_round_trip_and_the_paper_default_is_the_bars() {
        assert_eq!(Apparatus::default(), Apparatus::ParallelBars);
        for a in [Apparatus::ParallelBars, Apparatus::Floor] {
            assert_eq!(Apparatus::from_name(a.name()), Some(a));
        }
        assert_eq!(Apparatus::from_name(" Floor "), Some(Apparatus::Floor));
        assert_eq!(Apparatus::from_name("rings"), None);
    }

    #[test]
    fn a_floor_press_with_the_ankle_below_the_hands_is_warned_of_with_depth_and_time() {
        let low = still(-0.34);
        assert_eq!(
            lowest_ankle_below_wrist(&low).map(|l| (l.0 * 100.0).round()),
            Some(34.0)
        );
        let w = warning(&low, Apparatus::Floor).expect("34 cm below the hands on a floor");
        assert!(
            w.contains("34.0 cm below the hands at 0.00 s (frame 0)"),
            "{w}"
        );
        assert_eq!(warning(&low, Apparatus::ParallelBars), None);
        let floor = low.clone().on_apparatus(Apparatus::Floor);
        assert_eq!(floor.apparatus, Apparatus::Floor);
        assert_eq!(floor.warnings.len(), low.warnings.len() + 1);
        // Within the tolerance, and above the hands, nothing to say.
        assert_eq!(warning(&still(-0.005), Apparatus::Floor), None);
        assert_eq!(lowest_ankle_below_wrist(&still(0.2)), None);
    }
}
