//! Strength (docs/MODEL.md §8, beyond the paper): can this gymnast produce the torques a press
//! demands? A joint can give only so much torque in each direction, depending on its angle
//! and angular velocity; the utilisation is demand / capacity, and a press is within
//! capacity while every utilisation stays at or below 1.
//!
//! **Directions and signs** (docs/MODEL.md §2, §4: torques on the distal link, counterclockwise
//! positive, the gymnast facing +x). Shoulder flexion raises S (the planche's direction,
//! clockwise on the trunk, T_shoulder < 0, a positive % of planche): its demand is
//! -T_shoulder, and it shortens (is concentric) while S' > 0. Shoulder extension: demand
//! T_shoulder, concentric while S' < 0. Hip flexion closes the pike (counterclockwise on the
//! legs, T_hip > 0, what holds the legs up in an L-support): demand T_hip, concentric while
//! H' < 0. Hip extension: demand -T_hip, concentric while H' > 0. A negative demand is the
//! other direction's, so each direction's utilisation is max(0, demand) / capacity.
//!
//! **Capacity** of one joint and direction ([`Capacity`]): `isometric_nm` times an angle
//! factor (linear interpolation of a table of the joint angle, constant beyond its ends) times
//! a Hill-type velocity factor of the concentric angular velocity w (negative: eccentric),
//! after the torque generators of Yeadon, King & Wilson (2006, J. Biomech. 39:476-482) and
//! Anderson, Madigan & Nussbaum (2007, J. Biomech. 40:3105-3113), normalized so that the
//! isometric value is 1 ([`HillVelocity`]). Without a table or a velocity law the factor is 1:
//! a bare number is a constant capacity.

use crate::analysis::Analysis;

/// Hill's hyperbola for the concentric side and its mirror for the eccentric side, of the
/// concentric angular velocity w (rad/s), normalized to 1 at w = 0:
/// - concentric (w >= 0): `(1 - w/w_max) / (1 + w / (k w_max))` (Hill 1938, the form of
///   Anderson et al. 2007 eq. 2), k = `curvature` (Hill's a/F0, about 0.25);
/// - eccentric (w < 0): `e - (e - 1) w_e / (w_e - w)`, rising from 1 towards the plateau
///   e = `eccentric_plateau` (Yeadon et al. 2006: T_ecc / T_0 about 1.4), with w_e chosen so
///   that the eccentric slope at w = 0 is `ECCENTRIC_SLOPE_RATIO` times the concentric one
///   (Yeadon et al. 2006 fixed that ratio at 4.3).
///
/// The factor is kept at least `MIN_VELOCITY_FACTOR`: beyond w_max no torque is left, and a
/// finite floor keeps the utilisation finite (huge) there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HillVelocity {
    /// The concentric velocity at which the torque falls to zero, rad/s.
    pub max_velocity_rad_s: f64,
    pub curvature: f64,
    pub eccentric_plateau: f64,
}

/// Eccentric over concentric slope of the velocity factor at w = 0 (Yeadon et al. 2006).
pub const ECCENTRIC_SLOPE_RATIO: f64 = 4.3;
/// Hill's a/F0 when a capacity file does not give one (Hill 1938; Anderson et al. 2007).
pub const DEFAULT_CURVATURE: f64 = 0.25;
/// The eccentric plateau when a capacity file does not give one (Yeadon et al. 2006).
pub const DEFAULT_ECCENTRIC_PLATEAU: f64 = 1.4;
/// The smallest velocity factor (see [`HillVelocity`]).
pub const MIN_VELOCITY_FACTOR: f64 = 1e-3;

impl HillVelocity {
    pub fn factor(&self, w: f64) -> f64 {
        let (wm, k, e) = (
            self.max_velocity_rad_s,
            self.curvature,
            self.eccentric_plateau,
        );
        let f = if w >= 0.0 {
            (1.0 - w / wm) / (1.0 + w / (k * wm))
        } else {
            let concentric_slope = (1.0 + 1.0 / k) / wm;
            let we = (e - 1.0) / (ECCENTRIC_SLOPE_RATIO * concentric_slope);
            e - (e - 1.0) * we / (we - w)
        };
        f.max(MIN_VELOCITY_FACTOR)
    }
}

/// A tabulated angle factor: linear interpolation in the joint angle, constant beyond the
/// first and last angles. Angles strictly increasing, factors positive.
#[derive(Clone, Debug, PartialEq)]
pub struct AngleCurve {
    pub angle_rad: Vec<f64>,
    pub factor: Vec<f64>,
}

impl AngleCurve {
    pub fn factor(&self, angle_rad: f64) -> f64 {
        let (a, f) = (&self.angle_rad, &self.factor);
        let k = a.partition_point(|&x| x <= angle_rad);
        if k == 0 {
            return f[0];
        }
        if k == a.len() {
            return f[a.len() - 1];
        }
        let u = (angle_rad - a[k - 1]) / (a[k] - a[k - 1]);
        f[k - 1] + u * (f[k] - f[k - 1])
    }
}

/// The largest torque of one joint in one direction, both sides of the body together, N m.
#[derive(Clone, Debug, PartialEq)]
pub struct Capacity {
    pub isometric_nm: f64,
    pub angle: Option<AngleCurve>,
    pub velocity: Option<HillVelocity>,
}

impl Capacity {
    /// A capacity independent of angle and velocity.
    pub fn constant(nm: f64) -> Self {
        Capacity {
            isometric_nm: nm,
            angle: None,
            velocity: None,
        }
    }

    /// The capacity at the joint angle (rad) and concentric angular velocity (rad/s).
    pub fn at(&self, angle_rad: f64, concentric_rad_s: f64) -> f64 {
        self.isometric_nm
            * self.angle.as_ref().map_or(1.0, |c| c.factor(angle_rad))
            * self
                .velocity
                .as_ref()
                .map_or(1.0, |v| v.factor(concentric_rad_s))
    }
}

/// Both directions of one joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointCapacity {
    pub flexion: Capacity,
    pub extension: Capacity,
}

/// The gymnast's capacities at the shoulder and the hip.
#[derive(Clone, Debug, PartialEq)]
pub struct Capacities {
    pub shoulder: JointCapacity,
    pub hip: JointCapacity,
}

/// One joint and direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    ShoulderFlexion,
    ShoulderExtension,
    HipFlexion,
    HipExtension,
}

impl Direction {
    pub const ALL: [Direction; 4] = [
        Direction::ShoulderFlexion,
        Direction::ShoulderExtension,
        Direction::HipFlexion,
        Direction::HipExtension,
    ];

    /// `shoulder_flexion`, ...: the name the outputs use.
    pub fn name(self) -> &'static str {
        match self {
            Direction::ShoulderFlexion => "shoulder_flexion",
            Direction::ShoulderExtension => "shoulder_extension",
            Direction::HipFlexion => "hip_flexion",
            Direction::HipExtension => "hip_extension",
        }
    }

    /// The joint's index in the loads (1 shoulder, 2 hip) and the sign that makes its torque
    /// this direction's demand; the concentric velocity is minus that sign times the joint
    /// angle's rate (see the module documentation).
    pub fn joint_and_sign(self) -> (usize, f64) {
        match self {
            Direction::ShoulderFlexion => (1, -1.0),
            Direction::ShoulderExtension => (1, 1.0),
            Direction::HipFlexion => (2, 1.0),
            Direction::HipExtension => (2, -1.0),
        }
    }
}

/// The joint angles and rates utilisation depends on, rad and rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState {
    pub shoulder_rad: f64,
    pub shoulder_rate_rad_s: f64,
    pub hip_rad: f64,
    pub hip_rate_rad_s: f64,
}

impl Capacities {
    fn of(&self, d: Direction) -> &Capacity {
        match d {
            Direction::ShoulderFlexion => &self.shoulder.flexion,
            Direction::ShoulderExtension => &self.shoulder.extension,
            Direction::HipFlexion => &self.hip.flexion,
            Direction::HipExtension => &self.hip.extension,
        }
    }

    /// The capacity of direction `d` in the state, N m.
    pub fn capacity(&self, d: Direction, state: &JointState) -> f64 {
        let (joint, sign) = d.joint_and_sign();
        let (angle, rate) = if joint == 1 {
            (state.shoulder_rad, state.shoulder_rate_rad_s)
        } else {
            (state.hip_rad, state.hip_rate_rad_s)
        };
        // Shoulder flexion (sign -1) shortens while S rises; hip flexion (+1) while H falls.
        self.of(d).at(angle, -sign * rate)
    }

    /// The signed demand / capacity of direction `d` for the joint torques (wrist, shoulder,
    /// hip, N m): negative when the torque is the other direction's. Smooth in the torques,
    /// which the minimax of the optimal press needs.
    pub fn signed_utilisation(&self, d: Direction, state: &JointState, torques: &[f64; 3]) -> f64 {
        let (joint, sign) = d.joint_and_sign();
        sign * torques[joint] / self.capacity(d, state)
    }

    /// The utilisation of each direction (`Direction::ALL` order): max(0, demand) / capacity.
    pub fn utilisation(&self, state: &JointState, torques: &[f64; 3]) -> [f64; 4] {
        Direction::ALL.map(|d| self.signed_utilisation(d, state, torques).max(0.0))
    }
}

/// The joint state of an analysed frame (S' = omega1 - omega2, H' = omega2 - omega3).
pub fn frame_state(a: &Analysis, k: usize) -> JointState {
    let f = &a.frames[k];
    JointState {
        shoulder_rad: f.shoulder_angle_rad,
        shoulder_rate_rad_s: f.omega_rad_s[0] - f.omega_rad_s[1],
        hip_rad: f.hip_angle_rad,
        hip_rate_rad_s: f.omega_rad_s[1] - f.omega_rad_s[2],
    }
}

/// The utilisation of every frame of an analysis (`Direction::ALL` order).
pub fn utilisation_series(a: &Analysis, caps: &Capacities) -> Vec<[f64; 4]> {
    (0..a.frames.len())
        .map(|k| {
            let tau = a.frames[k].loads.map(|l| l.torque_nm);
            caps.utilisation(&frame_state(a, k), &tau)
        })
        .collect()
}

/// How a motion fares against the capacities over its movement (`Analysis::movement_range`:
/// IP to FP; from the first frame when IP was not found, to the last when FP was not).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrengthCheck {
    /// The largest utilisation over the movement, and where.
    pub max_utilisation: f64,
    pub max_frame: usize,
    pub max_direction: Direction,
    /// The first frame of the movement whose utilisation exceeds 1 (None: within capacity).
    pub first_failure: Option<usize>,
}

/// Utilisations at or below this are within capacity.
pub const FEASIBLE_UTILISATION: f64 = 1.0;

pub fn check(a: &Analysis, caps: &Capacities) -> StrengthCheck {
    let u = utilisation_series(a, caps);
    let (first, last) = a.movement_range();
    let mut out = StrengthCheck {
        max_utilisation: f64::NEG_INFINITY,
        max_frame: first,
        max_direction: Direction::ShoulderFlexion,
        first_failure: None,
    };
    for (k, row) in u.iter().enumerate().take(last + 1).skip(first) {
        for (d, &v) in Direction::ALL.iter().zip(row) {
            if v > out.max_utilisation {
                (out.max_utilisation, out.max_frame, out.max_direction) = (v, k, *d);
            }
        }
        if out.first_failure.is_none() && row.iter().any(|&v| v > FEASIBLE_UTILISATION) {
            out.first_failure = Some(k);
        }
    }
    out
}

/// Coordination or strength? (issue 12.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The film stays within capacity.
    Feasible,
    /// The film exceeds capacity, the best press from the same start does not.
    Coordination,
    /// Both exceed it.
    Strength,
}

impl Verdict {
    pub fn of(film_max: f64, optimal_max: f64) -> Verdict {
        if film_max <= FEASIBLE_UTILISATION {
            Verdict::Feasible
        } else if optimal_max <= FEASIBLE_UTILISATION {
            Verdict::Coordination
        } else {
            Verdict::Strength
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Verdict::Feasible => "feasible",
            Verdict::Coordination => "coordination",
            Verdict::Strength => "strength",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn caps() -> Capacities {
        let j = |f: f64, e: f64| JointCapacity {
            flexion: Capacity::constant(f),
            extension: Capacity::constant(e),
        };
        Capacities {
            shoulder: j(200.0, 250.0),
            hip: j(300.0, 400.0),
        }
    }

    const REST: JointState = JointState {
        shoulder_rad: 1.0,
        shoulder_rate_rad_s: 0.0,
        hip_rad: 1.0,
        hip_rate_rad_s: 0.0,
    };

    #[test]
    fn each_direction_takes_its_sign_of_the_torque() {
        // A planche-like shoulder torque (clockwise, negative) is flexion; a counterclockwise
        // hip torque on the legs (holding an L) is hip flexion.
        let u = caps().utilisation(&REST, &[7.0, -100.0, 150.0]);
        assert_eq!(u, [0.5, 0.0, 0.5, 0.0]);
        let u = caps().utilisation(&REST, &[7.0, 125.0, -100.0]);
        assert_eq!(u, [0.0, 0.5, 0.0, 0.25]);
        assert_eq!(
            caps().signed_utilisation(Direction::ShoulderFlexion, &REST, &[0.0, 125.0, 0.0]),
            -0.625
        );
    }

    #[test]
    fn hill_factor_is_hill_concentric_and_rises_eccentric_with_the_slope_ratio() {
        let v = HillVelocity {
            max_velocity_rad_s: 10.0,
            curvature: 0.25,
            eccentric_plateau: 1.4,
        };
        assert_eq!(v.factor(0.0), 1.0);
        // (1 - 0.5) / (1 + 0.5 / 0.25) = 1/6; zero (the floor) at and beyond w_max.
        assert!((v.factor(5.0) - 1.0 / 6.0).abs() < 1e-15);
        assert_eq!(v.factor(10.0), MIN_VELOCITY_FACTOR);
        assert_eq!(v.factor(20.0), MIN_VELOCITY_FACTOR);
        // Eccentric: towards 1.4; slopes at 0 in the ratio 4.3.
        assert!((v.factor(-1e6) - 1.4).abs() < 1e-4);
        let h = 1e-7;
        let concentric = (v.factor(h) - 1.0) / h;
        let eccentric = (1.0 - v.factor(-h)) / h;
        assert!((eccentric / concentric - ECCENTRIC_SLOPE_RATIO).abs() < 1e-4);
    }

    #[test]
    fn capacity_follows_its_angle_curve_and_the_concentric_velocity() {
        let c = Capacity {
            isometric_nm: 100.0,
            angle: Some(AngleCurve {
                angle_rad: vec![0.0, 1.0, 2.0],
                factor: vec![0.5, 1.0, 0.8],
            }),
            velocity: Some(HillVelocity {
                max_velocity_rad_s: 10.0,
                curvature: 0.25,
                eccentric_plateau: 1.4,
            }),
        };
        assert!((c.at(0.5, 0.0) - 75.0).abs() < 1e-12);
        assert_eq!(c.at(-3.0, 0.0), 50.0);
        assert_eq!(c.at(5.0, 0.0), 80.0);
        assert!((c.at(1.0, 5.0) - 100.0 / 6.0).abs() < 1e-12);
        // Shoulder flexion shortens while S rises: a rising S lowers its capacity and raises
        // that of extension (eccentric); hip flexion shortens while H falls.
        let caps = Capacities {
            shoulder: JointCapacity {
                flexion: c.clone(),
                extension: c.clone(),
            },
            hip: JointCapacity {
                flexion: c.clone(),
                extension: c,
            },
        };
        let s = JointState {
            shoulder_rad: 1.0,
            shoulder_rate_rad_s: 5.0,
            hip_rad: 1.0,
            hip_rate_rad_s: -5.0,
        };
        assert!((caps.capacity(Direction::ShoulderFlexion, &s) - 100.0 / 6.0).abs() < 1e-12);
        assert!(caps.capacity(Direction::ShoulderExtension, &s) > 100.0);
        assert!((caps.capacity(Direction::HipFlexion, &s) - 100.0 / 6.0).abs() < 1e-12);
        assert!(caps.capacity(Direction::HipExtension, &s) > 100.0);
    }

    #[test]
    fn verdicts() {
        assert_eq!(Verdict::of(0.9, 0.5), Verdict::Feasible);
        assert_eq!(Verdict::of(1.0, 0.5), Verdict::Feasible);
        assert_eq!(Verdict::of(1.2, 0.8), Verdict::Coordination);
        assert_eq!(Verdict::of(1.2, 1.1), Verdict::Strength);
        assert_eq!(Verdict::Coordination.name(), "coordination");
    }
}
