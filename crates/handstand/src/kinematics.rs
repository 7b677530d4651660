//! Kinematics from joint coordinates: segment angles (unwrapped), angular velocities and
//! accelerations, segment CM positions and accelerations (Winter 2009, ch. 2-3).

use crate::center_of_mass::link_center;
use crate::chain::{Chain, ChainPosture};
use crate::differentiation::{first_derivative, second_derivative};
use crate::posture::{unwrap, Posture};
use crate::segments::{BodyModel, Link};
use crate::vec2::Vec2;

/// What inverse dynamics needs to know of one link's motion at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinkMotion {
    /// Centre of mass position, m.
    pub com: Vec2,
    /// Centre of mass acceleration, m/s².
    pub com_accel: Vec2,
    /// Angular acceleration, rad/s² (counterclockwise positive).
    pub alpha_rad_s2: f64,
}

/// Segment kinematics of a whole trial, one entry per frame in each series.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Kinematics {
    /// Continuous segment angles theta1..3, rad.
    pub theta_rad: [Vec<f64>; 3],
    pub omega_rad_s: [Vec<f64>; 3],
    pub alpha_rad_s2: [Vec<f64>; 3],
    /// Link centres of mass, m, and their accelerations, m/s².
    pub com: [Vec<Vec2>; 3],
    pub com_accel: [Vec<Vec2>; 3],
}

impl Kinematics {
    /// The motion of the three links at frame `k`.
    pub fn link_motion(&self, k: usize) -> [LinkMotion; 3] {
        [0, 1, 2].map(|i| LinkMotion {
            com: self.com[i][k],
            com_accel: self.com_accel[i][k],
            alpha_rad_s2: self.alpha_rad_s2[i][k],
        })
    }
}

/// Differentiates a trial: angles by `atan2` of each link's joint-to-joint vector, made
/// continuous; velocities and accelerations by central differences; link CMs at the table's
/// fraction of each digitized link, accelerations by second differences of their positions.
pub fn kinematics(time_s: &[f64], postures: &[Posture], model: &BodyModel) -> Kinematics {
    let mut k = Kinematics::default();
    for i in 0..3 {
        let s = link_series(
            time_s,
            &model.links[i],
            postures.iter().map(|p| p.link_ends(i)),
        );
        (k.theta_rad[i], k.omega_rad_s[i], k.alpha_rad_s2[i]) = (s.theta, s.omega, s.alpha);
        (k.com[i], k.com_accel[i]) = (s.com, s.com_accel);
    }
    k
}

/// [`Kinematics`] of a chain of any number of links (docs/CHAIN.md): one entry per link in
/// each field, then one per frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChainKinematics {
    pub theta_rad: Vec<Vec<f64>>,
    pub omega_rad_s: Vec<Vec<f64>>,
    pub alpha_rad_s2: Vec<Vec<f64>>,
    pub com: Vec<Vec<Vec2>>,
    pub com_accel: Vec<Vec<Vec2>>,
}

impl ChainKinematics {
    /// The motion of every link at frame `k`.
    pub fn link_motion(&self, k: usize) -> Vec<LinkMotion> {
        (0..self.theta_rad.len())
            .map(|i| LinkMotion {
                com: self.com[i][k],
                com_accel: self.com_accel[i][k],
                alpha_rad_s2: self.alpha_rad_s2[i][k],
            })
            .collect()
    }
}

/// [`kinematics`] for a chain of any number of links.
pub fn chain_kinematics(
    time_s: &[f64],
    postures: &[ChainPosture],
    chain: &Chain,
) -> ChainKinematics {
    let mut k = ChainKinematics::default();
    for (i, link) in chain.links().iter().enumerate() {
        let s = link_series(time_s, link, postures.iter().map(|p| p.link_ends(i)));
        k.theta_rad.push(s.theta);
        k.omega_rad_s.push(s.omega);
        k.alpha_rad_s2.push(s.alpha);
        k.com.push(s.com);
        k.com_accel.push(s.com_accel);
    }
    k
}

/// One link's differentiated series.
struct LinkSeries {
    theta: Vec<f64>,
    omega: Vec<f64>,
    alpha: Vec<f64>,
    com: Vec<Vec2>,
    com_accel: Vec<Vec2>,
}

fn link_series(
    time_s: &[f64],
    link: &Link,
    ends: impl Iterator<Item = (Vec2, Vec2)> + Clone,
) -> LinkSeries {
    let mut theta: Vec<f64> = ends.clone().map(|(p, d)| (d - p).angle()).collect();
    unwrap(&mut theta);
    let com: Vec<Vec2> = ends.map(|(p, d)| link_center(link, p, d)).collect();
    let ax = second_derivative(time_s, &com.iter().map(|c| c.x).collect::<Vec<_>>());
    let ay = second_derivative(time_s, &com.iter().map(|c| c.y).collect::<Vec<_>>());
    LinkSeries {
        omega: first_derivative(time_s, &theta),
        alpha: second_derivative(time_s, &theta),
        theta,
        com,
        com_accel: ax
            .into_iter()
            .zip(ay)
            .map(|(x, y)| Vec2::new(x, y))
            .collect(),
    }
}

/// Exact motion of a chain pinned at a fixed wrist, from its segment angles, angular
/// velocities and accelerations: each CM's acceleration is the sum over the links before it
/// of `alpha_j k x r_j - omega_j² r_j` along their lengths. For simulation and for tests
/// that need kinematics free of differentiation error.
pub fn chain_motion(
    model: &BodyModel,
    wrist: Vec2,
    theta: [f64; 3],
    omega: [f64; 3],
    alpha: [f64; 3],
) -> (Posture, [LinkMotion; 3]) {
    let pose = ChainPose::new(model, wrist, theta);
    let motion = pose.motion(model, omega, alpha);
    (pose.posture, motion)
}

/// A chain's posture with its links' unit vectors, for `chain_motion` at many rates and
/// accelerations in one posture (the optimal press): the sines and cosines once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainPose {
    pub posture: Posture,
    unit: [Vec2; 3],
}

impl ChainPose {
    pub fn new(model: &BodyModel, wrist: Vec2, theta: [f64; 3]) -> Self {
        let unit = theta.map(Vec2::from_angle);
        ChainPose {
            posture: Posture::from_directions(wrist, unit, model.links.map(|l| l.length_m)),
            unit,
        }
    }

    /// The links' motion for segment angular velocities and accelerations (`chain_motion`).
    /// Each link's unit vector, proximal to distal joint.
    pub fn unit(&self) -> &[Vec2; 3] {
        &self.unit
    }

    pub fn motion(&self, model: &BodyModel, omega: [f64; 3], alpha: [f64; 3]) -> [LinkMotion; 3] {
        let mut motion = [LinkMotion::default(); 3];
        motion_along(
            &model.links,
            &self.unit,
            &self.posture.joints(),
            &omega,
            &alpha,
            &mut motion,
        );
        motion
    }
}

/// [`chain_motion`] for a chain of any number of links (docs/CHAIN.md): the posture with the
/// pin at `hand`, and each link's motion.
pub fn exact_chain_motion(
    chain: &Chain,
    hand: Vec2,
    theta: &[f64],
    omega: &[f64],
    alpha: &[f64],
) -> (ChainPosture, Vec<LinkMotion>) {
    let posture = chain.posture(hand, theta);
    let unit: Vec<Vec2> = theta.iter().map(|&t| Vec2::from_angle(t)).collect();
    let mut motion = vec![LinkMotion::default(); chain.link_count()];
    motion_along(
        chain.links(),
        &unit,
        &posture.joints,
        omega,
        alpha,
        &mut motion,
    );
    (posture, motion)
}

/// Each CM's acceleration is the sum over the links before it of
/// `alpha_j k x r_j - omega_j² r_j`, `r_j` along link j's unit vector.
fn motion_along(
    links: &[Link],
    unit: &[Vec2],
    joints: &[Vec2],
    omega: &[f64],
    alpha: &[f64],
    motion: &mut [LinkMotion],
) {
    let accel_along = |j: usize, d: f64| {
        let r = unit[j] * d;
        Vec2::new(-r.y, r.x) * alpha[j] - r * omega[j].powi(2)
    };
    let mut joint_accel = Vec2::ZERO;
    for (i, (link, m)) in links.iter().zip(motion.iter_mut()).enumerate() {
        *m = LinkMotion {
            com: link_center(link, joints[i], joints[i + 1]),
            com_accel: joint_accel + accel_along(i, link.com_m),
            alpha_rad_s2: alpha[i],
        };
        joint_accel += accel_along(i, link.length_m);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segments::{dempster, Subject};

    #[test]
    fn differentiated_kinematics_match_the_exact_chain_motion() {
        // A smooth motion sampled at 1 kHz: central differences are O(h²) = 1e-6 relative,
        // so 1e-3 m/s² and rad/s² bound the error with room to spare.
        let model = Subject::new(65.0, dempster())
            .body_model([0.6, 0.55, 0.9])
            .unwrap();
        let angle = |t: f64| {
            [
                1.5 + 0.2 * t.sin(),
                2.0 - 0.8 * t,
                3.0 - 1.1 * (0.7 * t).sin(),
            ]
        };
        let omega = |t: f64| [0.2 * t.cos(), -0.8, -0.77 * (0.7 * t).cos()];
        let alpha = |t: f64| [-0.2 * t.sin(), 0.0, 0.539 * (0.7 * t).sin()];
        let time: Vec<f64> = (0..2001).map(|i| i as f64 * 1e-3).collect();
        let postures: Vec<Posture> = time
            .iter()
            .map(|&t| Posture::from_angles(Vec2::ZERO, angle(t), [0.6, 0.55, 0.9]))
            .collect();
        let k = kinematics(&time, &postures, &model);
        for f in [1, 500, 1000, 1999] {
            let t = time[f];
            let (_, exact) = chain_motion(&model, Vec2::ZERO, angle(t), omega(t), alpha(t));
            let got = k.link_motion(f);
            for i in 0..3 {
                assert!((k.omega_rad_s[i][f] - omega(t)[i]).abs() < 1e-3);
                assert!((got[i].alpha_rad_s2 - exact[i].alpha_rad_s2).abs() < 1e-3);
                assert!((got[i].com - exact[i].com).norm() < 1e-12);
                assert!(
                    (got[i].com_accel - exact[i].com_accel).norm() < 1e-3,
                    "frame {f} link {i}"
                );
            }
        }
    }
}
