//! Postures: the four joint centres at one instant, and the angles docs/MODEL.md §2 defines on them.

use crate::vec2::Vec2;

/// The digitized joint centres at one instant, in metres, in the model's frame (origin
/// anywhere; the wrist is the pin).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Posture {
    pub wrist: Vec2,
    pub shoulder: Vec2,
    pub hip: Vec2,
    pub ankle: Vec2,
}

/// The names of the four joints, in chain order.
pub const JOINT_NAMES: [&str; 4] = ["wrist", "shoulder", "hip", "ankle"];

impl Posture {
    pub fn joints(&self) -> [Vec2; 4] {
        [self.wrist, self.shoulder, self.hip, self.ankle]
    }

    pub fn from_joints(j: [Vec2; 4]) -> Self {
        Posture {
            wrist: j[0],
            shoulder: j[1],
            hip: j[2],
            ankle: j[3],
        }
    }

    /// Link `i`'s chain-proximal and distal joint centres (0 = arms, 1 = trunk, 2 = legs).
    pub fn link_ends(&self, i: usize) -> (Vec2, Vec2) {
        let j = self.joints();
        (j[i], j[i + 1])
    }

    /// The segment angles theta1..3 in radians, counterclockwise from the right horizontal,
    /// each in (-pi, pi]; `unwrap` makes a series of them continuous.
    pub fn segment_angles(&self) -> [f64; 3] {
        [0, 1, 2].map(|i| {
            let (p, d) = self.link_ends(i);
            (d - p).angle()
        })
    }

    pub fn link_lengths(&self) -> [f64; 3] {
        [0, 1, 2].map(|i| {
            let (p, d) = self.link_ends(i);
            (d - p).norm()
        })
    }

    /// The same posture with x mirrored (x -> -x), for data filmed with the gymnast facing -x.
    pub fn mirrored(&self) -> Self {
        Posture::from_joints(self.joints().map(|p| Vec2::new(-p.x, p.y)))
    }

    /// Builds a posture from the wrist position, segment angles (radians) and link lengths.
    pub fn from_angles(wrist: Vec2, theta_rad: [f64; 3], lengths_m: [f64; 3]) -> Self {
        Posture::from_directions(wrist, theta_rad.map(Vec2::from_angle), lengths_m)
    }

    /// The posture with each link along its unit vector `(cos theta_i, sin theta_i)`.
    pub fn from_directions(wrist: Vec2, unit: [Vec2; 3], lengths_m: [f64; 3]) -> Self {
        let shoulder = wrist + unit[0] * lengths_m[0];
        let hip = shoulder + unit[1] * lengths_m[1];
        let ankle = hip + unit[2] * lengths_m[2];
        Posture {
            wrist,
            shoulder,
            hip,
            ankle,
        }
    }
}

/// Shoulder joint angle S = theta1 + pi - theta2 (docs/MODEL.md §2): 0 with the arms along the
/// trunk, pi with the arms overhead in line with the trunk.
pub fn shoulder_angle(theta1: f64, theta2: f64) -> f64 {
    theta1 + std::f64::consts::PI - theta2
}

/// Hip joint angle H = theta2 + pi - theta3: pi straight, pi/2 in an L, small when piked.
pub fn hip_angle(theta2: f64, theta3: f64) -> f64 {
    theta2 + std::f64::consts::PI - theta3
}

/// Segment angles from the wrist angle and the shoulder and hip joint angles (the inverse of
/// `shoulder_angle` and `hip_angle`).
pub fn segment_angles_from_joints(theta1: f64, shoulder: f64, hip: f64) -> [f64; 3] {
    let theta2 = theta1 + std::f64::consts::PI - shoulder;
    let theta3 = theta2 + std::f64::consts::PI - hip;
    [theta1, theta2, theta3]
}

/// Makes a series of angles continuous in place: each step is taken as the one in (-pi, pi]
/// nearest the previous value (as numpy's `unwrap`).
pub fn unwrap(angles: &mut [f64]) {
    let tau = std::f64::consts::TAU;
    for i in 1..angles.len() {
        let step = angles[i] - angles[i - 1];
        angles[i] = angles[i - 1] + (step - tau * (step / tau).round());
    }
}

/// Shifts a continuous series by a whole number of turns so that its first value lies in
/// [lo, lo + 2 pi).
pub fn shift_into(angles: &mut [f64], lo: f64) {
    if let Some(&first) = angles.first() {
        let tau = std::f64::consts::TAU;
        let shift = tau * ((first - lo) / tau).floor();
        angles.iter_mut().for_each(|a| *a -= shift);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn l_support_and_handstand_angles() {
        // L-support: arms up from the wrist, trunk down from the shoulder, legs forward.
        let l = Posture::from_angles(Vec2::ZERO, [FRAC_PI_2, -FRAC_PI_2, 0.0], [0.6, 0.5, 0.9]);
        let [t1, t2, t3] = l.segment_angles();
        let mut s = [shoulder_angle(t1, t2)];
        shift_into(&mut s, -FRAC_PI_2);
        let mut h = [hip_angle(t2, t3)];
        shift_into(&mut h, -FRAC_PI_2);
        assert!(s[0].abs() < 1e-12);
        assert!((h[0] - FRAC_PI_2).abs() < 1e-12);
        let hs = Posture::from_angles(Vec2::ZERO, [FRAC_PI_2; 3], [0.6, 0.5, 0.9]);
        let [t1, t2, t3] = hs.segment_angles();
        assert!(
            (shoulder_angle(t1, t2) - PI).abs() < 1e-12 && (hip_angle(t2, t3) - PI).abs() < 1e-12
        );
    }

    #[test]
    fn unwrap_and_shift_make_continuous_series() {
        let mut a: Vec<f64> = (0..50)
            .map(|i| {
                (-0.2 * i as f64 + PI)
                    .sin()
                    .atan2((-0.2 * i as f64 + PI).cos())
            })
            .collect();
        unwrap(&mut a);
        for w in a.windows(2) {
            assert!((w[1] - w[0] + 0.2).abs() < 1e-12);
        }
        shift_into(&mut a, 0.0);
        assert!((0.0..std::f64::consts::TAU).contains(&a[0]));
    }

    #[test]
    fn joint_angles_round_trip() {
        let th = segment_angles_from_joints(1.4, 2.0, 0.7);
        assert!((shoulder_angle(th[0], th[1]) - 2.0).abs() < 1e-15);
        assert!((hip_angle(th[1], th[2]) - 0.7).abs() < 1e-15);
    }
}
