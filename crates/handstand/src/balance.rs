//! Balance over the hands and the planche reference torque (docs/MODEL.md §5).

use crate::center_of_mass::link_center;
use crate::segments::{BodyModel, Link};
use crate::vec2::{Vec2, G_M_S2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The wrist angle theta1 (rad) that puts the whole-body CM exactly above the wrist for the
/// given shoulder and hip joint angles (rad), with the model's link lengths.
///
/// With S and H fixed the body is rigid, and changing theta1 turns it about the wrist. Let
/// `c0` be the wrist-to-CM vector with theta1 = 0; then theta1 turns it to angle
/// `theta1 + atan2(c0_y, c0_x)`, and the CM is above the wrist when that is pi/2:
///
/// ```text
/// theta1* = pi/2 - atan2(c0_y, c0_x)      (returned in [0, 2 pi))
/// ```
///
/// `None` when the CM coincides with the wrist (the body folded so that every direction
/// balances it, or none does): no wrist angle is singled out.
pub fn balance_wrist_angle(model: &BodyModel, shoulder_rad: f64, hip_rad: f64) -> Option<f64> {
    wrist_angle_for_cm_offset(model, shoulder_rad, hip_rad, 0.0)
}

/// The wrist angle theta1 (rad, in [0, 2 pi)) that puts the CM at horizontal offset `cm_x_m`
/// from the wrist, above it, for the given shoulder and hip joint angles: with `rho = |c0|`,
/// the CM vector must point at `acos(cm_x / rho)`, so `theta1 = acos(cm_x / rho) - angle(c0)`.
/// `None` when no rotation reaches that offset (`|cm_x| >= rho`, or the CM on the wrist).
/// `balance_wrist_angle` is the case `cm_x = 0`.
pub fn wrist_angle_for_cm_offset(
    model: &BodyModel,
    shoulder_rad: f64,
    hip_rad: f64,
    cm_x_m: f64,
) -> Option<f64> {
    chain_wrist_angle_for_cm_offset(&model.links, &[shoulder_rad, hip_rad], cm_x_m)
}

/// [`wrist_angle_for_cm_offset`] for a chain of any number of links (docs/CHAIN.md): the
/// pin's segment angle that puts the CM at horizontal offset `cm_x_m` from the pin, above it,
/// for the inner joint angles `joint_angles_rad` (one fewer than the links). Still closed
/// form: with the joint angles fixed the chain is rigid, and its CM turns with theta1.
pub fn chain_wrist_angle_for_cm_offset(
    links: &[Link],
    joint_angles_rad: &[f64],
    cm_x_m: f64,
) -> Option<f64> {
    debug_assert_eq!(joint_angles_rad.len() + 1, links.len());
    // The CM with theta1 = 0, walking the chain without building it.
    let (mut joint, mut theta, mut weighted) = (Vec2::ZERO, 0.0, Vec2::ZERO);
    for (i, link) in links.iter().enumerate() {
        if i > 0 {
            theta = theta + PI - joint_angles_rad[i - 1];
        }
        let distal = joint + Vec2::from_angle(theta) * link.length_m;
        weighted += link_center(link, joint, distal) * link.mass_kg;
        joint = distal;
    }
    let c0 = weighted / links.iter().map(|l| l.mass_kg).sum::<f64>();
    let rho = c0.norm();
    if rho <= 1e-12 * links.iter().map(|l| l.length_m).sum::<f64>() || cm_x_m.abs() >= rho {
        return None;
    }
    Some(((cm_x_m / rho).acos() - c0.angle()).rem_euclid(TAU))
}

/// The paper's Equation 2 solved for the wrist angle: with the trunk and leg angles theta2,
/// theta3 given, the CM's horizontal offset from the wrist is
/// `M x = A cos theta1 + B cos theta2 + C cos theta3`, `A = m1 r1 + (m2 + m3) l1`,
/// `B = m2 r2 + m3 l2`, `C = m3 r3`. Returns the theta1 in (0, pi) (arms up from the hands)
/// that gives offset `cm_x_m`, or `None` where none does.
pub fn wrist_angle_for_segments(
    model: &BodyModel,
    theta2_rad: f64,
    theta3_rad: f64,
    cm_x_m: f64,
) -> Option<f64> {
    let [arms, trunk, legs] = model.links;
    let a = arms.mass_kg * arms.com_m + (trunk.mass_kg + legs.mass_kg) * arms.length_m;
    let b = trunk.mass_kg * trunk.com_m + legs.mass_kg * trunk.length_m;
    let c = legs.mass_kg * legs.com_m;
    let cos1 = (model.total_mass_kg() * cm_x_m - b * theta2_rad.cos() - c * theta3_rad.cos()) / a;
    (cos1.abs() < 1.0).then(|| cos1.acos())
}

/// [`wrist_angle_for_segments`] for a chain of any number of links (docs/CHAIN.md): the first
/// `rigid_joint_angles_rad.len() + 1` links keep those inner joint angles and turn with
/// theta1 about the pin (a bent arm); the others keep their segment angles
/// `distal_theta_rad` (the trunk and the legs, as a plan joins them) and only move with the
/// end of the rigid part. The CM's offset is then `w_x cos theta1 - w_y sin theta1 + d`,
/// `w` the rigid part's mass moment (with the distal mass at its end) at theta1 = 0 over M
/// and `d` the distal links' own offset: `theta1 = acos((x - d) / |w|) - angle(w)`, the root
/// that lifts the rigid part's end above the pin (for one straight link, the theta1 in
/// (0, π) of [`wrist_angle_for_segments`]). `None` where no theta1 gives offset `cm_x_m`.
pub fn chain_wrist_angle_for_segments(
    links: &[Link],
    rigid_joint_angles_rad: &[f64],
    distal_theta_rad: &[f64],
    cm_x_m: f64,
) -> Option<f64> {
    let rigid = rigid_joint_angles_rad.len() + 1;
    debug_assert_eq!(rigid + distal_theta_rad.len(), links.len());
    let total_kg: f64 = links.iter().map(|l| l.mass_kg).sum();
    let distal_kg: f64 = links[rigid..].iter().map(|l| l.mass_kg).sum();
    let (mut joint, mut theta, mut moment) = (Vec2::ZERO, 0.0, Vec2::ZERO);
    for (i, link) in links[..rigid].iter().enumerate() {
        if i > 0 {
            theta = theta + PI - rigid_joint_angles_rad[i - 1];
        }
        let distal = joint + Vec2::from_angle(theta) * link.length_m;
        moment += link_center(link, joint, distal) * link.mass_kg;
        joint = distal;
    }
    let end = joint;
    let w = (moment + end * distal_kg) / total_kg;
    let (mut reach, mut d) = (Vec2::ZERO, 0.0);
    for (link, &th) in links[rigid..].iter().zip(distal_theta_rad) {
        let u = Vec2::from_angle(th);
        d += link.mass_kg * (reach + u * link.com_m).x;
        reach += u * link.length_m;
    }
    let cos = (cm_x_m - d / total_kg) / w.norm();
    if !(cos.abs() < 1.0) {
        return None;
    }
    let theta1 = cos.acos() - w.angle();
    (end.rotated(theta1).y > 0.0).then_some(theta1)
}

/// The balance angle for an observed posture: the wrist angle that turns this very posture
/// rigidly about the wrist until its CM is above it, `theta1 + pi/2 - angle(r_wcm)`, taken
/// within pi of the observed theta1. Uses the digitized geometry, so it agrees exactly with
/// the CM angle reported for the same frame.
pub fn balance_wrist_angle_for_posture(theta1_rad: f64, cm_from_wrist: Vec2) -> Option<f64> {
    if cm_from_wrist.norm() == 0.0 {
        return None;
    }
    let delta = FRAC_PI_2 - cm_from_wrist.angle();
    Some(theta1_rad + (delta + PI).rem_euclid(TAU) - PI)
}

/// Shoulder torque (N m) that holds a planche: trunk and legs horizontal behind the shoulder
/// and in line (theta2 = theta3 = pi), at rest. Only the trunk and legs are distal to the
/// shoulder, so the arm angle does not enter:
///
/// ```text
/// T_planche = -g (m2 r2 + m3 (l2 + r3))
/// ```
///
/// Negative (clockwise) for a gymnast facing +x; normalized shoulder torque is
/// `100 T_shoulder / T_planche`, so a planche-like effort is +100 %.
pub fn planche_torque_nm(model: &BodyModel) -> f64 {
    chain_planche_torque_nm(&model.links, 1)
}

/// The planche-style reference torque at joint `joint` of a chain of any number of links
/// (docs/CHAIN.md): the torque that holds every link distal to it horizontal behind it
/// (theta = pi), at rest,
///
/// ```text
/// T_planche,j = -g sum_{k >= j} m_k (l_j + ... + l_{k-1} + r_k)
/// ```
///
/// Joint 1 of the three-link chain is the shoulder: [`planche_torque_nm`].
pub fn chain_planche_torque_nm(links: &[Link], joint: usize) -> f64 {
    let (mut reach_m, mut moment) = (0.0, 0.0);
    for link in &links[joint..] {
        moment += link.mass_kg * (reach_m + link.com_m);
        reach_m += link.length_m;
    }
    -G_M_S2 * moment
}

/// `100 T / T_planche`.
pub fn percent_of_planche(torque_nm: f64, planche_torque_nm: f64) -> f64 {
    100.0 * torque_nm / planche_torque_nm
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::center_of_mass::center_of_mass;
    use crate::posture::{segment_angles_from_joints, Posture};
    use crate::segments::{dempster, Subject};

    fn model() -> BodyModel {
        Subject::new(62.0, dempster())
            .body_model([0.62, 0.52, 0.86])
            .unwrap()
    }

    /// The CM's horizontal offset from the wrist at wrist angle `t1` for fixed S and H.
    fn cm_x(m: &BodyModel, t1: f64, s: f64, h: f64) -> Vec2 {
        let th = segment_angles_from_joints(t1, s, h);
        center_of_mass(
            m,
            &Posture::from_angles(Vec2::ZERO, th, m.links.map(|l| l.length_m)),
        )
    }

    #[test]
    fn closed_form_matches_a_numerical_root() {
        let m = model();
        for (s, h) in [(0.2, 1.6), (1.8, 0.6), (2.4, 1.2), (3.1, 3.1), (1.0, 0.4)] {
            let closed = balance_wrist_angle(&m, s, h).unwrap();
            // Bisection on cm_x over the half turn where the CM is above the wrist.
            let (mut lo, mut hi) = (closed - 1.0, closed + 1.0);
            assert!(cm_x(&m, lo, s, h).x > 0.0 && cm_x(&m, hi, s, h).x < 0.0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if cm_x(&m, mid, s, h).x > 0.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            assert!((closed - 0.5 * (lo + hi)).abs() < 1e-12, "S {s} H {h}");
            assert!(cm_x(&m, closed, s, h).y > 0.0);
        }
    }

    #[test]
    fn offsets_and_equation_2_agree() {
        let m = model();
        let (s, h) = (1.9, 0.6);
        for x in [-0.05, 0.0, 0.03] {
            let t1 = wrist_angle_for_cm_offset(&m, s, h, x).unwrap();
            let c = cm_x(&m, t1, s, h);
            assert!((c.x - x).abs() < 1e-12 && c.y > 0.0);
            let th = segment_angles_from_joints(t1, s, h);
            let t1_eq2 = wrist_angle_for_segments(&m, th[1], th[2], x).unwrap();
            assert!(
                (t1_eq2 - t1.rem_euclid(TAU)).abs() < 1e-9,
                "{t1_eq2} vs {t1}"
            );
        }
        assert_eq!(wrist_angle_for_cm_offset(&m, s, h, 5.0), None);
        assert_eq!(wrist_angle_for_segments(&m, 1.0, 1.0, 5.0), None);
    }

    #[test]
    fn posture_form_agrees_with_the_closed_form() {
        let m = model();
        let (s, h, t1) = (2.0, 0.7, 1.3);
        let c = cm_x(&m, t1, s, h);
        let from_posture = balance_wrist_angle_for_posture(t1, c).unwrap();
        let closed = balance_wrist_angle(&m, s, h).unwrap();
        assert!(
            ((from_posture - closed).rem_euclid(TAU)).min((closed - from_posture).rem_euclid(TAU))
                < 1e-12
        );
        assert!((from_posture - t1).abs() <= PI);
    }

    #[test]
    fn a_cm_on_the_wrist_has_no_balance_angle() {
        // Arms 0.62 m, trunk 0.52 m folded back along them (S = 0), legs 0.10 m in line with
        // the trunk (H = pi), ending at the wrist, with all the mass at the ankle.
        let mut m = model();
        let link = |mass_kg, length_m, com_m| crate::segments::Link {
            mass_kg,
            length_m,
            com_m,
            inertia_kgm2: 0.1,
        };
        m.links = [
            link(1e-300, 0.62, 0.3),
            link(1e-300, 0.52, 0.2),
            link(10.0, 0.10, 0.10),
        ];
        assert_eq!(balance_wrist_angle(&m, 0.0, PI), None);
        assert_eq!(balance_wrist_angle_for_posture(0.3, Vec2::ZERO), None);
    }

    #[test]
    fn planche_torque_formula() {
        let m = model();
        let t = planche_torque_nm(&m);
        let expected = -9.81 * (0.578 * 62.0 * 0.34 * 0.52 + 0.322 * 62.0 * (0.52 + 0.447 * 0.86));
        assert!((t - expected).abs() < 1e-9);
        assert!((percent_of_planche(t, t) - 100.0).abs() < 1e-12);
    }
}
