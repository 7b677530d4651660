//! The planar chain of N ≥ 2 rigid links pinned at the hand, with named joints (docs/CHAIN.md).
//!
//! Link i runs from joint i, its chain-proximal end, to joint i + 1; joint 0 is the pin on the
//! apparatus and joint N the chain's free end. The segment angle θ_i is counterclockwise from
//! the right horizontal, and the angle of inner joint j (1 ≤ j < N) is
//!
//! ```text
//! q_j = θ_{j-1} + π - θ_j        (π with the two links in line)
//! ```
//!
//! as the shoulder and hip angles S and H of docs/MODEL.md §2. The press model of the paper is
//! the chain with N = 3 and the joints wrist, shoulder, hip, ankle ([`Chain::from_body_model`]);
//! a bent-arm press splits the arms at the elbow, N = 4. The algorithms live in their own
//! modules and take the chain's links as a slice, so the three-link model runs the very same
//! code: [`crate::center_of_mass::chain_center_of_mass`],
//! [`crate::kinematics::exact_chain_motion`], [`crate::inverse_dynamics::newton_euler`],
//! [`crate::balance::chain_wrist_angle_for_cm_offset`] and
//! [`crate::balance::chain_planche_torque_nm`].

use crate::posture::JOINT_NAMES;
use crate::segments::{BodyModel, Link};
use crate::vec2::Vec2;
use std::f64::consts::{PI, TAU};
use std::fmt;

/// The links of a chain, pin first, and the names of its N + 1 joints.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    links: Vec<Link>,
    joint_names: Vec<String>,
}

/// Why a chain cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum ChainError {
    /// Fewer than two links.
    TooFewLinks(usize),
    /// Not one name per joint (links + 1).
    JointNames { links: usize, names: usize },
    /// An empty name, or one used twice.
    JointName(String),
    /// A mass, length or moment of inertia that is not positive and finite, or a centre of
    /// mass outside its link.
    Link { index: usize, problem: &'static str },
}

impl fmt::Display for ChainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ChainError::TooFewLinks(n) => write!(f, "a chain needs at least 2 links, not {n}"),
            ChainError::JointNames { links, names } => write!(
                f,
                "a chain of {links} links has {} joints, but {names} names were given",
                links + 1
            ),
            ChainError::JointName(name) => {
                write!(f, "joint name {name:?} is empty or used twice")
            }
            ChainError::Link { index, problem } => write!(f, "link {index}: {problem}"),
        }
    }
}

impl std::error::Error for ChainError {}

impl Chain {
    pub fn new(links: Vec<Link>, joint_names: Vec<String>) -> Result<Chain, ChainError> {
        if links.len() < 2 {
            return Err(ChainError::TooFewLinks(links.len()));
        }
        if joint_names.len() != links.len() + 1 {
            return Err(ChainError::JointNames {
                links: links.len(),
                names: joint_names.len(),
            });
        }
        for (k, name) in joint_names.iter().enumerate() {
            if name.is_empty() || joint_names[..k].contains(name) {
                return Err(ChainError::JointName(name.clone()));
            }
        }
        for (index, l) in links.iter().enumerate() {
            let problem = if !(l.mass_kg > 0.0 && l.mass_kg.is_finite()) {
                Some("mass must be positive and finite")
            } else if !(l.length_m > 0.0 && l.length_m.is_finite()) {
                Some("length must be positive and finite")
            } else if !(l.inertia_kgm2 > 0.0 && l.inertia_kgm2.is_finite()) {
                Some("moment of inertia must be positive and finite")
            } else if !(l.com_m.is_finite() && l.com_m.abs() < l.length_m) {
                Some("centre of mass must lie within a link length of the proximal joint")
            } else {
                None
            };
            if let Some(problem) = problem {
                return Err(ChainError::Link { index, problem });
            }
        }
        Ok(Chain { links, joint_names })
    }

    /// The paper's three links: arms, trunk with head, legs; joints wrist, shoulder, hip, ankle.
    pub fn from_body_model(model: &BodyModel) -> Chain {
        Chain {
            links: model.links.to_vec(),
            joint_names: JOINT_NAMES.map(String::from).to_vec(),
        }
    }

    pub fn links(&self) -> &[Link] {
        &self.links
    }

    pub fn link_count(&self) -> usize {
        self.links.len()
    }

    /// The N + 1 joint names, pin first.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joint_names.iter().position(|n| n == name)
    }

    pub fn total_mass_kg(&self) -> f64 {
        self.links.iter().map(|l| l.mass_kg).sum()
    }

    /// The chain's joints with the pin at `hand` and segment angles `theta_rad` (one per link).
    pub fn posture(&self, hand: Vec2, theta_rad: &[f64]) -> ChainPosture {
        assert_eq!(theta_rad.len(), self.links.len(), "one angle per link");
        let mut joints = Vec::with_capacity(self.links.len() + 1);
        joints.push(hand);
        for (link, &theta) in self.links.iter().zip(theta_rad) {
            let last = joints[joints.len() - 1];
            joints.push(last + Vec2::from_angle(theta) * link.length_m);
        }
        ChainPosture { joints }
    }
}

/// A chain's joint centres at one instant, in metres, pin first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChainPosture {
    pub joints: Vec<Vec2>,
}

impl ChainPosture {
    pub fn link_count(&self) -> usize {
        self.joints.len() - 1
    }

    /// Link `i`'s chain-proximal and distal joint centres.
    pub fn link_ends(&self, i: usize) -> (Vec2, Vec2) {
        (self.joints[i], self.joints[i + 1])
    }

    /// Segment angles, each in (-π, π].
    pub fn segment_angles(&self) -> Vec<f64> {
        self.joints
            .windows(2)
            .map(|w| (w[1] - w[0]).angle())
            .collect()
    }

    /// Inner joint angles q_1..q_{N-1}, each in [0, 2π).
    pub fn joint_angles(&self) -> Vec<f64> {
        joint_angles(&self.segment_angles())
            .into_iter()
            .map(|q| q.rem_euclid(TAU))
            .collect()
    }

    pub fn link_lengths(&self) -> Vec<f64> {
        self.joints
            .windows(2)
            .map(|w| (w[1] - w[0]).norm())
            .collect()
    }
}

/// `q_j = θ_{j-1} + π - θ_j` for every inner joint, from continuous segment angles.
pub fn joint_angles(theta_rad: &[f64]) -> Vec<f64> {
    theta_rad.windows(2).map(|w| w[0] + PI - w[1]).collect()
}

/// Segment angles from the pin's segment angle and the inner joint angles: the inverse of
/// [`joint_angles`].
pub fn segment_angles_from_joints(theta1_rad: f64, joint_angles_rad: &[f64]) -> Vec<f64> {
    let mut theta = Vec::with_capacity(joint_angles_rad.len() + 1);
    theta.push(theta1_rad);
    for q in joint_angles_rad {
        let previous = theta[theta.len() - 1];
        theta.push(previous + PI - q);
    }
    theta
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segments::{dempster, Subject};

    fn link(mass_kg: f64, length_m: f64) -> Link {
        Link {
            mass_kg,
            length_m,
            com_m: 0.4 * length_m,
            inertia_kgm2: 0.1 * mass_kg * length_m * length_m,
        }
    }

    fn names(n: &[&str]) -> Vec<String> {
        n.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn a_chain_checks_its_links_and_names() {
        let two = vec![link(5.0, 0.5), link(20.0, 0.8)];
        assert!(Chain::new(two.clone(), names(&["wrist", "shoulder", "toe"])).is_ok());
        assert_eq!(
            Chain::new(vec![link(5.0, 0.5)], names(&["a", "b"])),
            Err(ChainError::TooFewLinks(1))
        );
        assert_eq!(
            Chain::new(two.clone(), names(&["a", "b"])),
            Err(ChainError::JointNames { links: 2, names: 2 })
        );
        assert_eq!(
            Chain::new(two.clone(), names(&["a", "b", "a"])),
            Err(ChainError::JointName("a".into()))
        );
        let mut bad = two.clone();
        bad[1].com_m = 0.9;
        assert!(matches!(
            Chain::new(bad, names(&["a", "b", "c"])),
            Err(ChainError::Link { index: 1, .. })
        ));
        let mut massless = two;
        massless[0].mass_kg = 0.0;
        let err = Chain::new(massless, names(&["a", "b", "c"])).unwrap_err();
        assert_eq!(err.to_string(), "link 0: mass must be positive and finite");
    }

    #[test]
    fn the_press_model_is_the_three_link_chain() {
        let model = Subject::new(65.0, dempster())
            .body_model([0.6, 0.55, 0.9])
            .unwrap();
        let chain = Chain::from_body_model(&model);
        assert_eq!(chain.link_count(), 3);
        assert_eq!(chain.joint_index("hip"), Some(2));
        assert_eq!(chain.links()[1], model.links[1]);
        assert!((chain.total_mass_kg() - 65.0).abs() < 1e-12);
    }

    #[test]
    fn joint_and_segment_angles_invert_each_other() {
        let chain = Chain::new(
            vec![
                link(3.0, 0.3),
                link(4.0, 0.3),
                link(40.0, 0.55),
                link(20.0, 0.9),
            ],
            names(&["wrist", "elbow", "shoulder", "hip", "ankle"]),
        )
        .unwrap();
        let q = [2.6, 2.9, 0.8];
        let theta = segment_angles_from_joints(1.4, &q);
        assert_eq!(theta.len(), 4);
        let back = joint_angles(&theta);
        for (a, b) in q.iter().zip(&back) {
            assert!((a - b).abs() < 1e-12);
        }
        let posture = chain.posture(Vec2::new(0.1, 0.2), &theta);
        assert_eq!(posture.link_count(), 4);
        for (a, b) in q.iter().zip(posture.joint_angles()) {
            assert!((a - b).abs() < 1e-12);
        }
        assert_eq!(posture.link_lengths().len(), 4);
        for (l, got) in chain.links().iter().zip(posture.link_lengths()) {
            assert!((l.length_m - got).abs() < 1e-12);
        }
        // A straight elbow is π: the forearm and upper arm in line.
        let straight = chain.posture(Vec2::ZERO, &[1.0, 1.0, 1.0, 1.0]);
        assert!((straight.joint_angles()[0] - PI).abs() < 1e-12);
        assert!((straight.joints[4].norm() - 2.05).abs() < 1e-12);
    }
}
