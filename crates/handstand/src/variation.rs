//! The variations of the press (docs/VARIATIONS.md): each declares its chain (the joints its
//! links run between, and the names of its links), its events and the joint whose bending
//! characterises it. The chain analysis ([`crate::chain_analysis`]), the readers and the
//! writers take everything they need from here.
//!
//! The paper's press is [`Variation::Pike`]: three links, arms straight. [`Variation::BentArm`]
//! splits the arms at the elbow (four links: forearms, upper arms, trunk with head, legs), as
//! in a press with bent arms, where the elbows bend on the way up and extend into the
//! handstand.

use std::fmt;

/// A press variation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Variation {
    /// The paper's straight-arm press: wrist, shoulder, hip, ankle.
    #[default]
    Pike,
    /// The arms split at the elbow: wrist, elbow, shoulder, hip, ankle.
    BentArm,
}

impl Variation {
    pub const ALL: [Variation; 2] = [Variation::Pike, Variation::BentArm];

    /// The name an option gives it (`--variation bent-arm`).
    pub fn key(self) -> &'static str {
        match self {
            Variation::Pike => "pike",
            Variation::BentArm => "bent-arm",
        }
    }

    pub fn from_key(key: &str) -> Option<Variation> {
        Variation::ALL.into_iter().find(|v| v.key() == key)
    }

    /// What it is, for an option's help.
    pub fn describe(self) -> &'static str {
        match self {
            Variation::Pike => {
                "The paper's press: three links (arms, trunk with head, legs), the arms straight."
            }
            Variation::BentArm => {
                "Four links (forearms, upper arms, trunk with head, legs): the elbows bend and extend; the input needs the elbow."
            }
        }
    }

    /// The chain's joints, from the pin on the apparatus to the feet (names of
    /// `segments::CHAIN_JOINTS`).
    pub fn joints(self) -> &'static [&'static str] {
        match self {
            Variation::Pike => &["wrist", "shoulder", "hip", "ankle"],
            Variation::BentArm => &["wrist", "elbow", "shoulder", "hip", "ankle"],
        }
    }

    /// The links' names, pin first: the keys of `summary.json`'s `segments`.
    pub fn link_names(self) -> &'static [&'static str] {
        match self {
            Variation::Pike => &["arms", "trunk", "legs"],
            Variation::BentArm => &["forearms", "upper_arms", "trunk", "legs"],
        }
    }

    /// The inner joints (with an angle), pin side first.
    pub fn inner_joints(self) -> &'static [&'static str] {
        let j = self.joints();
        &j[1..j.len() - 1]
    }

    /// The index of joint `name` in [`Variation::joints`].
    pub fn joint_index(self, name: &str) -> Option<usize> {
        self.joints().iter().position(|j| *j == name)
    }

    /// Whether inner joint `name`'s angle is measured on the side it flexes to: the elbow and
    /// the knee, whose flexion turns the chain's `q_j` (docs/CHAIN.md) above π, report
    /// `2π - q_j`, so that like the hip they read 180° straight and less as they flex.
    pub fn measured_on_the_flexion_side(name: &str) -> bool {
        matches!(name, "elbow" | "knee")
    }

    /// The joint whose flexion is this variation's own event, beyond IP, GHJF and FP: the
    /// elbow's greatest flexion for the bent-arm press.
    pub fn flexing_joint(self) -> Option<&'static str> {
        match self {
            Variation::Pike => None,
            Variation::BentArm => Some("elbow"),
        }
    }
}

impl fmt::Display for Variation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segments::{chain_table, CHAIN_JOINTS};

    #[test]
    fn every_variation_is_a_partition_of_the_body() {
        for v in Variation::ALL {
            assert_eq!(Variation::from_key(v.key()), Some(v));
            assert_eq!(v.link_names().len() + 1, v.joints().len());
            assert!(v.joints().iter().all(|j| CHAIN_JOINTS.contains(j)));
            let table = chain_table("dempster", v.joints()).unwrap();
            assert_eq!(table.links.len(), v.link_names().len());
            for joint in ["shoulder", "hip"] {
                assert!(v.inner_joints().contains(&joint), "{v}: {joint}");
            }
        }
        assert_eq!(
            Variation::BentArm.inner_joints(),
            ["elbow", "shoulder", "hip"]
        );
        assert_eq!(Variation::BentArm.joint_index("shoulder"), Some(2));
        assert_eq!(Variation::Pike.joint_index("elbow"), None);
        assert_eq!(Variation::from_key("straddle"), None);
        assert_eq!(Variation::default(), Variation::Pike);
    }
}
