//! Newton-Euler inverse dynamics of the three-link chain (the paper's Appendix; docs/MODEL.md §4),
//! and of a chain of any number of links (docs/CHAIN.md) by the same recursion.
//!
//! For link i with proximal joint P_i, distal joint D_i, CM c_i accelerating at a_i, and
//! F_i, T_i the force and torque exerted on it at P_i by the body proximal to it (the bar for
//! the wrist), Newton and Euler about the CM give, solved from the legs inward:
//!
//! ```text
//! F_i = m_i (a_i - g) + F_{i+1}                                   (F_4 = 0)
//! T_i = I_i alpha_i + T_{i+1} + (c_i - P_i) x F_i + (D_i - c_i) x F_{i+1}    (T_4 = 0)
//! ```
//!
//! with `g = (0, -9.81) m/s²` and `r x F = r_x F_y - r_y F_x`; counterclockwise positive.

use crate::chain::{Chain, ChainPosture};
use crate::kinematics::LinkMotion;
use crate::posture::Posture;
use crate::segments::{BodyModel, Link};
use crate::vec2::{Vec2, GRAVITY};

/// The resultant force (N) and torque (N m) at one joint, on the distal link by the proximal
/// body.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointLoad {
    pub force_n: Vec2,
    pub torque_nm: f64,
}

/// Joint loads at the wrist, shoulder and hip (`WRIST`, `SHOULDER`, `HIP`: the proximal
/// joint of each link).
pub type JointLoads = [JointLoad; 3];

/// The index of each joint's load in `JointLoads` (and of the link it is proximal to).
pub const WRIST: usize = 0;
pub const SHOULDER: usize = 1;
pub const HIP: usize = 2;

/// Solves the Appendix's equations for one frame.
#[inline]
pub fn inverse_dynamics(
    model: &BodyModel,
    posture: &Posture,
    motion: &[LinkMotion; 3],
) -> JointLoads {
    let mut loads = [JointLoad::default(); 3];
    newton_euler(&model.links, &posture.joints(), motion, &mut loads);
    loads
}

/// The same recursion on a chain of any number of links (docs/CHAIN.md): link i between
/// `joints[i]` and `joints[i + 1]`, and `loads[i]` the load at its proximal joint. The
/// three-link model is the case N = 3.
#[inline]
pub fn newton_euler(
    links: &[Link],
    joints: &[Vec2],
    motion: &[LinkMotion],
    loads: &mut [JointLoad],
) {
    let n = links.len();
    debug_assert!(joints.len() == n + 1 && motion.len() == n && loads.len() == n);
    let mut distal = JointLoad::default();
    for i in (0..n).rev() {
        let (link, m) = (&links[i], &motion[i]);
        let (p, d) = (joints[i], joints[i + 1]);
        let force_n = (m.com_accel - GRAVITY) * link.mass_kg + distal.force_n;
        let torque_nm = link.inertia_kgm2 * m.alpha_rad_s2
            + distal.torque_nm
            + (m.com - p).cross(force_n)
            + (d - m.com).cross(distal.force_n);
        distal = JointLoad { force_n, torque_nm };
        loads[i] = distal;
    }
}

/// [`newton_euler`] for a [`Chain`] in a [`ChainPosture`]: one load per link, at its proximal
/// joint.
pub fn chain_inverse_dynamics(
    chain: &Chain,
    posture: &ChainPosture,
    motion: &[LinkMotion],
) -> Vec<JointLoad> {
    let mut loads = vec![JointLoad::default(); chain.link_count()];
    newton_euler(chain.links(), &posture.joints, motion, &mut loads);
    loads
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::center_of_mass::center_of_mass;
    use crate::kinematics::chain_motion;
    use crate::segments::{dempster, Subject};
    use crate::vec2::G_M_S2;

    #[test]
    fn planche_posture_at_rest_needs_the_planche_torque() {
        let model = Subject::new(70.0, dempster())
            .body_model([0.6, 0.55, 0.9])
            .unwrap();
        let pi = std::f64::consts::PI;
        let (posture, motion) = chain_motion(&model, Vec2::ZERO, [1.2, pi, pi], [0.0; 3], [0.0; 3]);
        let loads = inverse_dynamics(&model, &posture, &motion);
        let [_, trunk, legs] = model.links;
        let expected =
            -G_M_S2 * (trunk.mass_kg * trunk.com_m + legs.mass_kg * (trunk.length_m + legs.com_m));
        assert!((loads[SHOULDER].torque_nm - expected).abs() < 1e-9);
        assert!(
            loads[SHOULDER].torque_nm < 0.0,
            "the planche needs a clockwise (flexor) shoulder torque"
        );
        // Hip holds the legs: -g m3 r3 with the legs horizontal behind.
        assert!((loads[HIP].torque_nm + G_M_S2 * legs.mass_kg * legs.com_m).abs() < 1e-9);
        // Wrist: T = g M x_cm.
        let x_cm = center_of_mass(&model, &posture).x;
        assert!((loads[WRIST].torque_nm - G_M_S2 * model.total_mass_kg() * x_cm).abs() < 1e-9);
        assert!((loads[WRIST].force_n.y - G_M_S2 * model.total_mass_kg()).abs() < 1e-9);
    }
}
