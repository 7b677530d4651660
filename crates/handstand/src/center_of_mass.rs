//! Segment and whole-body centres of mass (the paper's equations 1-3; docs/MODEL.md §5).

use crate::posture::Posture;
use crate::segments::{BodyModel, Link};
use crate::vec2::Vec2;

/// Centre of mass of a link between its joint centres `p` (chain-proximal) and `d`:
/// `c = p + (r / l)(d - p)`, at the table's fraction of the digitized length.
pub fn link_center(link: &Link, p: Vec2, d: Vec2) -> Vec2 {
    p + (d - p) * link.com_fraction()
}

/// Whole-body centre of mass relative to the wrist: `r_wcm = (sum m_i c_i) / M - wrist`.
pub fn center_of_mass(model: &BodyModel, posture: &Posture) -> Vec2 {
    chain_center_of_mass(&model.links, &posture.joints())
}

/// The centre of mass of a chain of any number of links (docs/CHAIN.md) relative to its pin
/// `joints[0]`: `(sum m_i c_i) / M - joints[0]`, link i between `joints[i]` and `joints[i + 1]`.
pub fn chain_center_of_mass(links: &[Link], joints: &[Vec2]) -> Vec2 {
    debug_assert_eq!(joints.len(), links.len() + 1);
    let weighted = links.iter().enumerate().fold(Vec2::ZERO, |acc, (i, link)| {
        acc + link_center(link, joints[i], joints[i + 1]) * link.mass_kg
    });
    weighted / links.iter().map(|l| l.mass_kg).sum::<f64>() - joints[0]
}

/// Table 1's "CM position": the angle of the wrist-to-CM vector, counterclockwise from the
/// right horizontal, in radians (pi/2 = straight above the wrist).
pub fn center_of_mass_angle(cm_from_wrist: Vec2) -> f64 {
    cm_from_wrist.angle()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segments::{dempster, Subject};

    #[test]
    fn straight_vertical_body_has_its_cm_above_the_wrist() {
        let m = Subject::new(70.0, dempster())
            .body_model([0.6, 0.55, 0.9])
            .unwrap();
        let p = Posture::from_angles(
            Vec2::new(1.0, 2.0),
            [std::f64::consts::FRAC_PI_2; 3],
            [0.6, 0.55, 0.9],
        );
        let c = center_of_mass(&m, &p);
        let expected =
            (7.0 * 0.47 * 0.6 + 40.46 * (0.6 + 0.34 * 0.55) + 22.54 * (1.15 + 0.447 * 0.9)) / 70.0;
        assert!(c.x.abs() < 1e-12 && (c.y - expected).abs() < 1e-12);
        assert!((center_of_mass_angle(c) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}
