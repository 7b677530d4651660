//! Kinematics from joint coordinates: segment angles (unwrapped), angular velocities and
//! accelerations, segment CM positions and accelerations (Winter 2009, ch. 2-3).

use crate::center_of_mass::link_center_of_mass;
use crate::differentiation::{first_derivative, second_derivative};
use crate::posture::{unwrap, Posture};
use crate::segments::BodyModel;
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
    let angles: Vec<[f64; 3]> = postures.iter().map(Posture::segment_angles).collect();
    for i in 0..3 {
        let mut theta: Vec<f64> = angles.iter().map(|a| a[i]).collect();
        unwrap(&mut theta);
        k.omega_rad_s[i] = first_derivative(time_s, &theta);
        k.alpha_rad_s2[i] = second_derivative(time_s, &theta);
        k.theta_rad[i] = theta;
        let com: Vec<Vec2> = postures
            .iter()
            .map(|p| link_center_of_mass(model, p, i))
            .collect();
        let ax = second_derivative(time_s, &com.iter().map(|c| c.x).collect::<Vec<_>>());
        let ay = second_derivative(time_s, &com.iter().map(|c| c.y).collect::<Vec<_>>());
        k.com_accel[i] = ax
            .into_iter()
            .zip(ay)
            .map(|(x, y)| Vec2::new(x, y))
            .collect();
        k.com[i] = com;
    }
    k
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
    pub fn motion(&self, model: &BodyModel, omega: [f64; 3], alpha: [f64; 3]) -> [LinkMotion; 3] {
        let accel_along = |j: usize, d: f64| {
            let r = self.unit[j] * d;
            Vec2::new(-r.y, r.x) * alpha[j] - r * omega[j].powi(2)
        };
        let mut joint_accel = Vec2::ZERO;
        [0, 1, 2].map(|i| {
            let l = &model.links[i];
            let m = LinkMotion {
                com: link_center_of_mass(model, &self.posture, i),
                com_accel: joint_accel + accel_along(i, l.com_m),
                alpha_rad_s2: alpha[i],
            };
            joint_accel += accel_along(i, l.length_m);
            m
        })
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
