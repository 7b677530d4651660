//! Physical identities that the Newton-Euler solution must satisfy for every posture and
//! motion (docs/MODEL.md §4), checked on random inputs. Kinematics come from `chain_motion`
//! (exact, no differentiation), so the identities hold to rounding: tolerances are 1e-9
//! relative to the loads' scale (hundreds of N, N m), far above f64 rounding (1e-13) and far
//! below any modelling term.

use handstand::center_of_mass::center_of_mass;
use handstand::inverse_dynamics::inverse_dynamics;
use handstand::inverse_dynamics::{HIP, SHOULDER, WRIST};
use handstand::kinematics::chain_motion;
use handstand::lagrangian::joint_torques;
use handstand::segments::{table_by_name, BodyModel, LinkOverrides, Subject, TABLE_NAMES};
use handstand::vec2::{Vec2, GRAVITY, G_M_S2};
use proptest::prelude::*;

fn model_strategy() -> impl Strategy<Value = BodyModel> {
    (
        40.0..110.0f64,
        0.45..0.75f64,
        0.40..0.70f64,
        0.70..1.05f64,
        0usize..TABLE_NAMES.len(),
        prop::option::of(0.1..2.0f64),
    )
        .prop_map(|(mass, l1, l2, l3, t, inertia)| {
            let mut s = Subject::new(mass, table_by_name(TABLE_NAMES[t]).unwrap());
            s.overrides[1] = LinkOverrides {
                inertia_kgm2: inertia,
                ..Default::default()
            };
            s.body_model([l1, l2, l3]).unwrap()
        })
}

fn angles() -> impl Strategy<Value = [f64; 3]> {
    [-7.0..7.0f64, -7.0..7.0f64, -7.0..7.0f64]
}

fn rates() -> impl Strategy<Value = [f64; 3]> {
    [-4.0..4.0f64, -4.0..4.0f64, -4.0..4.0f64]
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-9 * scale.max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// At rest each joint torque balances the moment of gravity of the links distal to it.
    #[test]
    fn statics(model in model_strategy(), theta in angles(), wrist in (-1.0..1.0f64, -1.0..1.0f64)) {
        let wrist = Vec2::new(wrist.0, wrist.1);
        let (posture, motion) = chain_motion(&model, wrist, theta, [0.0; 3], [0.0; 3]);
        let loads = inverse_dynamics(&model, &posture, &motion);
        let joints = posture.joints();
        for j in 0..3 {
            let gravity_moment: f64 = (j..3).map(|i| (motion[i].com - joints[j]).cross(GRAVITY * model.links[i].mass_kg)).sum();
            prop_assert!(close(loads[j].torque_nm, -gravity_moment, 1000.0), "joint {}: {} vs {}", j, loads[j].torque_nm, -gravity_moment);
            let weight: f64 = (j..3).map(|i| model.links[i].mass_kg * G_M_S2).sum();
            prop_assert!(close(loads[j].force_n.y, weight, 1000.0) && close(loads[j].force_n.x, 0.0, 1000.0));
        }
        // The wrist torque at rest is g M x_cm.
        let x_cm = center_of_mass(&model, &posture).x;
        prop_assert!(close(loads[WRIST].torque_nm, G_M_S2 * model.total_mass_kg() * x_cm, 1000.0));
    }

    /// The bar force is the whole body's momentum rate minus its weight: F_w = M (a_cm - g).
    #[test]
    fn wrist_force_is_total_momentum_rate(model in model_strategy(), theta in angles(), omega in rates(), alpha in rates()) {
        let (posture, motion) = chain_motion(&model, Vec2::ZERO, theta, omega, alpha);
        let loads = inverse_dynamics(&model, &posture, &motion);
        let momentum_rate = (0..3).fold(Vec2::ZERO, |acc, i| acc + motion[i].com_accel * model.links[i].mass_kg);
        let expected = momentum_rate - GRAVITY * model.total_mass_kg();
        prop_assert!(close(loads[WRIST].force_n.x, expected.x, 1000.0) && close(loads[WRIST].force_n.y, expected.y, 1000.0));
    }

    /// The wrist torque is the rate of change of angular momentum about the (fixed) wrist minus
    /// the moment of gravity about it: T_w = sum(I_i alpha_i + m_i c_i x a_i) - sum(c_i x m_i g).
    #[test]
    fn wrist_torque_is_angular_momentum_rate(model in model_strategy(), theta in angles(), omega in rates(), alpha in rates()) {
        let wrist = Vec2::new(0.3, -0.2);
        let (posture, motion) = chain_motion(&model, wrist, theta, omega, alpha);
        let loads = inverse_dynamics(&model, &posture, &motion);
        let mut expected = 0.0;
        for i in 0..3 {
            let (l, m) = (&model.links[i], &motion[i]);
            let r = m.com - wrist;
            expected += l.inertia_kgm2 * m.alpha_rad_s2 + l.mass_kg * r.cross(m.com_accel) - r.cross(GRAVITY * l.mass_kg);
        }
        prop_assert!(close(loads[WRIST].torque_nm, expected, 1000.0), "{} vs {}", loads[WRIST].torque_nm, expected);
    }

    /// Newton-Euler and the Lagrangian M(q) q'' + C q' + G in relative joint angles give the
    /// same joint torques.
    #[test]
    fn newton_euler_matches_lagrange(model in model_strategy(), theta in angles(), omega in rates(), alpha in rates()) {
        let (posture, motion) = chain_motion(&model, Vec2::ZERO, theta, omega, alpha);
        let loads = inverse_dynamics(&model, &posture, &motion);
        let rel = |v: [f64; 3]| [v[0], v[1] - v[0], v[2] - v[1]];
        let tau = joint_torques(&model, rel(theta), rel(omega), rel(alpha));
        for j in 0..3 {
            prop_assert!(close(loads[j].torque_nm, tau[j], 1000.0), "joint {}: NE {} vs Lagrange {}", j, loads[j].torque_nm, tau[j]);
        }
    }

    /// Power balance: the joint torques' power equals the rate of change of the chain's
    /// mechanical energy, sum_j T_j (omega_j - omega_{j-1}) = dE/dt.
    #[test]
    fn joint_power_is_energy_rate(model in model_strategy(), theta in angles(), omega in rates(), alpha in rates()) {
        let (posture, motion) = chain_motion(&model, Vec2::ZERO, theta, omega, alpha);
        let loads = inverse_dynamics(&model, &posture, &motion);
        let (_, vel) = chain_motion(&model, Vec2::ZERO, theta, [0.0; 3], omega);
        // chain_motion with (omega -> 0, alpha -> omega) gives each CM's velocity as its
        // "acceleration": v_i = sum_j omega_j k x r_j.
        let mut energy_rate = 0.0;
        for i in 0..3 {
            let (l, m) = (&model.links[i], &motion[i]);
            let v = vel[i].com_accel;
            energy_rate += l.mass_kg * v.dot(m.com_accel) + l.inertia_kgm2 * omega[i] * alpha[i] - l.mass_kg * v.dot(GRAVITY);
        }
        let power = loads[WRIST].torque_nm * omega[0] + loads[SHOULDER].torque_nm * (omega[1] - omega[0]) + loads[HIP].torque_nm * (omega[2] - omega[1]);
        prop_assert!(close(power, energy_rate, 10000.0), "{} vs {}", power, energy_rate);
    }
}
