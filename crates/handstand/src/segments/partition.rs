//! Segment tables for a chain of any partition of the body (docs/SEGMENTS.md, "Chains of any
//! partition"): the links end at a chosen subset of the anatomical joints
//! [`CHAIN_JOINTS`], which always includes the wrist, shoulder, hip and ankle; the elbow and
//! the knee may split the arms and the legs. The three-link model is the partition wrist,
//! shoulder, hip, ankle, and gives the tables of [`dempster`](super::dempster) and
//! [`de_leva_male`](super::de_leva_male) exactly.

use super::{
    compose_link, dempster, DeLevaSegment, DeLevaSex, LinkFractions, PlacedSegment,
    DE_LEVA_SOURCE_PREFIX,
};
use crate::chain::{Chain, ChainError};
use crate::segments::{de_leva_female_segments, de_leva_male_segments, Link};
use std::fmt;

/// The joints a link may end at, from the hands to the feet.
pub const CHAIN_JOINTS: [&str; 6] = ["wrist", "elbow", "shoulder", "hip", "knee", "ankle"];

/// The joints every partition has: the hand's pin, the two ends of the trunk, the feet.
const REQUIRED_JOINTS: [&str; 4] = ["wrist", "shoulder", "hip", "ankle"];

/// A table's fractions for the links of one partition.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainTable {
    pub name: &'static str,
    pub source: String,
    /// The partition: the joints the links run between, from the wrist.
    pub joints: Vec<&'static str>,
    pub links: Vec<LinkFractions>,
}

/// Why a partition or table cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub enum PartitionError {
    UnknownTable(String),
    UnknownJoint(String),
    /// Joints not in the order of [`CHAIN_JOINTS`], or one twice.
    OutOfOrder(String),
    Missing(&'static str),
}

impl fmt::Display for PartitionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PartitionError::UnknownTable(t) => write!(f, "no segment table is called {t:?}"),
            PartitionError::UnknownJoint(j) => write!(
                f,
                "{j:?} is not a joint a link can end at (one of {})",
                CHAIN_JOINTS.join(", ")
            ),
            PartitionError::OutOfOrder(j) => write!(
                f,
                "joint {j:?} is out of order: joints go {}",
                CHAIN_JOINTS.join(", ")
            ),
            PartitionError::Missing(j) => write!(f, "every chain needs the {j} joint"),
        }
    }
}

impl std::error::Error for PartitionError {}

impl ChainTable {
    /// The chain of a body of `mass_kg` with the given link lengths: `m = f_m M`, `r = f_r l`,
    /// `I = m (f_k l)²`, as [`Subject::body_model`](super::Subject::body_model) scales a
    /// three-link table.
    pub fn chain(&self, mass_kg: f64, lengths_m: &[f64]) -> Result<Chain, ChainError> {
        if lengths_m.len() != self.links.len() {
            return Err(ChainError::JointNames {
                links: lengths_m.len(),
                names: self.joints.len(),
            });
        }
        let links = self
            .links
            .iter()
            .zip(lengths_m)
            .map(|(f, &length_m)| {
                let mass = f.mass * mass_kg;
                Link {
                    mass_kg: mass,
                    length_m,
                    com_m: f.com * length_m,
                    inertia_kgm2: mass * (f.gyration * length_m).powi(2),
                }
            })
            .collect();
        Chain::new(links, self.joints.iter().map(|j| j.to_string()).collect())
    }
}

/// The table `table` (one of [`TABLE_NAMES`](super::TABLE_NAMES)) lumped into the links
/// between `joints`.
pub fn chain_table(table: &str, joints: &[&str]) -> Result<ChainTable, PartitionError> {
    let joints = partition(joints)?;
    let spans: Vec<(usize, usize)> = joints.windows(2).map(|w| (w[0], w[1])).collect();
    let (name, source, links) = match table {
        "dempster" => (
            "dempster",
            format!(
                "{}; the elbow and knee rows of the same table",
                dempster().source
            ),
            spans.iter().map(|&s| dempster_span(s)).collect(),
        ),
        "de_leva_male" => (
            "de_leva_male",
            DE_LEVA_SOURCE_PREFIX.to_string(),
            de_leva_partition(&de_leva_male_segments(), &spans),
        ),
        "de_leva_female" => (
            "de_leva_female",
            DE_LEVA_SOURCE_PREFIX.to_string(),
            de_leva_partition(&de_leva_female_segments(), &spans),
        ),
        other => return Err(PartitionError::UnknownTable(other.to_string())),
    };
    Ok(ChainTable {
        name,
        source,
        joints: joints.iter().map(|&j| CHAIN_JOINTS[j]).collect(),
        links,
    })
}

/// The partition's joints as indices into [`CHAIN_JOINTS`], checked.
fn partition(joints: &[&str]) -> Result<Vec<usize>, PartitionError> {
    let mut indices: Vec<usize> = Vec::with_capacity(joints.len());
    for &j in joints {
        let k = CHAIN_JOINTS
            .iter()
            .position(|&c| c == j)
            .ok_or_else(|| PartitionError::UnknownJoint(j.to_string()))?;
        if indices.last().is_some_and(|&last| last >= k) {
            return Err(PartitionError::OutOfOrder(j.to_string()));
        }
        indices.push(k);
    }
    for required in REQUIRED_JOINTS {
        if !joints.contains(&required) {
            return Err(PartitionError::Missing(required));
        }
    }
    Ok(indices)
}

const fn fractions(mass: f64, com: f64, gyration: f64) -> LinkFractions {
    LinkFractions {
        mass,
        com,
        gyration,
    }
}

/// Winter's (2009) Table 4.1 row for a span between anatomical joints (indices into
/// [`CHAIN_JOINTS`]), both sides, with its CM from the chain-proximal end. Winter tabulates
/// every span a partition can make: forearm and hand (elbow to ulnar styloid), upper arm,
/// total arm, trunk-head-neck, thigh, foot and leg (femoral condyles to medial malleolus),
/// total leg.
fn dempster_span(span: (usize, usize)) -> LinkFractions {
    let three = dempster().links;
    match span {
        // CM 0.682 of the length from the elbow.
        (0, 1) => fractions(2.0 * 0.022, 1.0 - 0.682, 0.468),
        // CM 0.436 from the shoulder: 0.564 from the elbow.
        (1, 2) => fractions(2.0 * 0.028, 0.564, 0.322),
        (0, 2) => three[0],
        (2, 3) => three[1],
        (3, 4) => fractions(2.0 * 0.100, 0.433, 0.323),
        (4, 5) => fractions(2.0 * 0.061, 0.606, 0.416),
        (3, 5) => three[2],
        _ => unreachable!("a partition has the shoulder and the hip"),
    }
}

/// Where a de Leva segment lies along the span between two anatomical joints.
#[derive(Clone, Copy)]
enum Placement {
    /// Its CM at the span's proximal joint (the hand at the wrist).
    AtStart,
    /// Its CM at the span's distal joint (the foot at the ankle).
    AtEnd,
    /// Its origin landmark at the proximal joint (thigh, shank, trunk).
    FromStart,
    /// Its origin landmark at the distal joint (forearm from the elbow, upper arm from the
    /// shoulder: de Leva's origins are proximal in the standing body).
    FromEnd,
    /// Beyond the proximal joint, its origin farthest out (the head beyond the shoulders).
    BeyondStart,
}

/// The span between two consecutive anatomical joints: its length and its segments (`true`:
/// one on each side of the body).
fn anatomical_span(s: &DeLevaSex, k: usize) -> (f64, Vec<(Placement, &DeLevaSegment, bool)>) {
    use Placement::*;
    match k {
        0 => (
            s.forearm.length_m(),
            vec![(AtStart, &s.hand, true), (FromEnd, &s.forearm, true)],
        ),
        1 => (s.upper_arm.length_m(), vec![(FromEnd, &s.upper_arm, true)]),
        2 => (
            s.trunk.length_m(),
            vec![(BeyondStart, &s.head, false), (FromStart, &s.trunk, false)],
        ),
        3 => (s.thigh.length_m(), vec![(FromStart, &s.thigh, true)]),
        4 => (
            s.shank.length_m(),
            vec![(FromStart, &s.shank, true), (AtEnd, &s.foot, true)],
        ),
        _ => unreachable!("five spans between six joints"),
    }
}

/// Lumps de Leva's segments into one link per span (docs/SEGMENTS.md "Lumping"): laid out in
/// his mean lengths along the link, composed by parallel axes, the masses divided by their sum
/// so that the links add up to the body mass.
pub(super) fn de_leva_partition(s: &DeLevaSex, spans: &[(usize, usize)]) -> Vec<LinkFractions> {
    let links: Vec<LinkFractions> = spans
        .iter()
        .map(|&(from, to)| {
            let (mut offset_m, mut parts) = (0.0, Vec::new());
            for k in from..to {
                let (length_m, segments) = anatomical_span(s, k);
                for (placement, x, both) in segments {
                    let com_from_link_start_m = match placement {
                        Placement::AtStart => offset_m,
                        Placement::AtEnd => offset_m + length_m,
                        Placement::FromStart => offset_m + x.com_from_origin_m(),
                        Placement::FromEnd => offset_m + length_m - x.com_from_origin_m(),
                        Placement::BeyondStart => offset_m - (x.length_m() - x.com_from_origin_m()),
                    };
                    parts.push(PlacedSegment {
                        mass_fraction: if both { 2.0 } else { 1.0 } * x.mass_fraction(),
                        com_from_link_start_m,
                        gyration_m: x.gyration_m(),
                    });
                }
                offset_m += length_m;
            }
            compose_link(&parts, offset_m)
        })
        .collect();
    let total: f64 = links.iter().map(|l| l.mass).sum();
    links
        .into_iter()
        .map(|l| LinkFractions {
            mass: l.mass / total,
            ..l
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::{de_leva_female, de_leva_male, TABLE_NAMES};
    use super::*;

    const THREE: [&str; 4] = ["wrist", "shoulder", "hip", "ankle"];
    const BENT_ARM: [&str; 5] = ["wrist", "elbow", "shoulder", "hip", "ankle"];
    const FIVE: [&str; 6] = CHAIN_JOINTS;

    #[test]
    fn the_three_link_partition_is_the_three_link_table() {
        assert_eq!(
            chain_table("dempster", &THREE).unwrap().links,
            dempster().links
        );
        // Bit for bit: the three-link tables are this lumping.
        assert_eq!(
            chain_table("de_leva_male", &THREE).unwrap().links,
            de_leva_male().links
        );
        assert_eq!(
            chain_table("de_leva_female", &THREE).unwrap().links,
            de_leva_female().links
        );
    }

    #[test]
    fn every_partition_keeps_the_body_the_arms_and_the_legs() {
        // Splitting a link keeps its mass, its CM and (parallel axes) its moment of inertia
        // about the CM: for de Leva to rounding, since both are lumped from the same rows. For
        // Dempster the masses add up, but Winter's part rows put the arm's CM 0.49 of its
        // length from the wrist where his total-arm row says 0.47, and the leg's 0.436 where
        // the total leg says 0.447 (docs/SEGMENTS.md): 0.03 of the length bounds those
        // differences of the published rows.
        /// Two links lumped into one of their total length: [mass, CM, radius] fractions.
        fn lumped(a: LinkFractions, b: LinkFractions, lengths: [f64; 2]) -> [f64; 3] {
            let l = lengths[0] + lengths[1];
            let m = a.mass + b.mass;
            let (ca, cb) = (a.com * lengths[0], lengths[0] + b.com * lengths[1]);
            let c = (a.mass * ca + b.mass * cb) / m;
            let i = a.mass * ((a.gyration * lengths[0]).powi(2) + (ca - c).powi(2))
                + b.mass * ((b.gyration * lengths[1]).powi(2) + (cb - c).powi(2));
            [m, c / l, (i / m).sqrt() / l]
        }
        for table in TABLE_NAMES {
            let three = chain_table(table, &THREE).unwrap().links;
            // Forearm, upper arm, thigh and shank in the proportions the table lays out.
            let [arms, legs] = match table {
                "dempster" => [[0.25, 0.30], [0.42, 0.43]],
                "de_leva_male" => [[0.2689, 0.2817], [0.4222, 0.4403]],
                _ => [[0.2643, 0.2751], [0.3685, 0.4386]],
            };
            let tol = if table == "dempster" { 3e-2 } else { 1e-12 };
            let close = |got: [f64; 3], want: LinkFractions, what: &str| {
                assert!((got[0] - want.mass).abs() < 1e-12, "{table} {what} mass");
                assert!(
                    (got[1] - want.com).abs() < tol,
                    "{table} {what} CM {got:?} vs {want:?}"
                );
                assert!(
                    (got[2] - want.gyration).abs() < tol,
                    "{table} {what} radius {got:?} vs {want:?}"
                );
            };
            for joints in [&BENT_ARM[..], &FIVE[..]] {
                let t = chain_table(table, joints).unwrap();
                assert_eq!(t.links.len(), joints.len() - 1);
                let sum: f64 = t.links.iter().map(|l| l.mass).sum();
                assert!((sum - 1.0).abs() < 1e-12, "{table} {joints:?}: {sum}");
                close(lumped(t.links[0], t.links[1], arms), three[0], "arms");
                let same = |a: LinkFractions, b: LinkFractions| {
                    (a.mass - b.mass).abs() < 1e-12 && a.com == b.com && a.gyration == b.gyration
                };
                assert!(
                    same(t.links[2], three[1]),
                    "{table}: the trunk is the same link"
                );
                if joints.len() == 5 {
                    assert!(same(t.links[3], three[2]), "{table}: so are the legs");
                }
            }
            let five = chain_table(table, &FIVE).unwrap().links;
            close(lumped(five[3], five[4], legs), three[2], "legs");
        }
    }

    #[test]
    fn dempster_elbow_and_knee_rows_are_winters() {
        let t = chain_table("dempster", &FIVE).unwrap();
        assert_eq!(t.joints, FIVE.to_vec());
        let expect = [
            (0.044, 1.0 - 0.682, 0.468),
            (0.056, 0.564, 0.322),
            (0.578, 0.340, 0.503),
            (0.200, 0.433, 0.323),
            (0.122, 0.606, 0.416),
        ];
        for (got, (m, c, k)) in t.links.iter().zip(expect) {
            assert_eq!((got.mass, got.com, got.gyration), (m, c, k));
        }
        // Winter's composite rows are the sums of their parts.
        assert!((t.links[0].mass + t.links[1].mass - dempster().links[0].mass).abs() < 1e-12);
        assert!((t.links[3].mass + t.links[4].mass - dempster().links[2].mass).abs() < 1e-12);
    }

    #[test]
    fn a_table_scales_to_a_chain() {
        let t = chain_table("dempster", &BENT_ARM).unwrap();
        let chain = t.chain(60.0, &[0.26, 0.30, 0.55, 0.88]).unwrap();
        assert_eq!(chain.joint_names()[1], "elbow");
        let forearms = chain.links()[0];
        assert!((forearms.mass_kg - 2.64).abs() < 1e-12);
        assert!((forearms.com_m - (1.0 - 0.682) * 0.26).abs() < 1e-12);
        assert!((forearms.inertia_kgm2 - 2.64 * (0.468f64 * 0.26).powi(2)).abs() < 1e-12);
        assert!((chain.total_mass_kg() - 60.0).abs() < 1e-12);
        assert!(t.chain(60.0, &[0.26, 0.30]).is_err());
    }

    #[test]
    fn bad_partitions_are_named() {
        let err = |j: &[&str]| chain_table("dempster", j).unwrap_err().to_string();
        assert_eq!(
            err(&["wrist", "shoulder", "hip"]),
            "every chain needs the ankle joint"
        );
        assert!(
            err(&["wrist", "hip", "shoulder", "ankle"]).contains("\"shoulder\" is out of order")
        );
        assert!(
            err(&["wrist", "neck", "shoulder", "hip", "ankle"]).contains("\"neck\" is not a joint")
        );
        assert_eq!(
            chain_table("zatsiorsky", &THREE).unwrap_err().to_string(),
            "no segment table is called \"zatsiorsky\""
        );
    }
}
