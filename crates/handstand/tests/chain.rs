//! The chain of any number of links (docs/CHAIN.md) against the three-link model and against
//! physics, on random bodies, postures and motions. Kinematics are exact (`exact_chain_motion`),
//! so the identities hold to rounding: 1e-9 relative to the loads' scale (hundreds of N, N m)
//! is far above f64 rounding and far below any modelling term.

use handstand::balance::{
    chain_planche_torque_nm, chain_wrist_angle_for_cm_offset, planche_torque_nm,
    wrist_angle_for_cm_offset,
};
use handstand::center_of_mass::chain_center_of_mass;
use handstand::chain::{segment_angles_from_joints, Chain};
use handstand::inverse_dynamics::{chain_inverse_dynamics, inverse_dynamics};
use handstand::inverse_dynamics::{SHOULDER, WRIST};
use handstand::kinematics::{chain_kinematics, chain_motion, exact_chain_motion};
use handstand::segments::{chain_table, compose_link, BodyModel, Link, PlacedSegment, TABLE_NAMES};
use handstand::vec2::Vec2;
use proptest::prelude::*;
use std::f64::consts::PI;

const BENT_ARM: [&str; 5] = ["wrist", "elbow", "shoulder", "hip", "ankle"];
const FIVE: [&str; 6] = ["wrist", "elbow", "shoulder", "hip", "knee", "ankle"];

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9 * b.abs().max(1.0)
}

/// A body of one of the tables, lumped into the links between `joints`, with random lengths.
fn chain_strategy(joints: &'static [&'static str]) -> impl Strategy<Value = Chain> {
    (
        40.0..110.0f64,
        0usize..TABLE_NAMES.len(),
        prop::collection::vec(0.2..1.0f64, joints.len() - 1),
    )
        .prop_map(move |(mass, t, lengths)| {
            chain_table(TABLE_NAMES[t], joints)
                .unwrap()
                .chain(mass, &lengths)
                .unwrap()
        })
}

/// The three-link model whose arms are the bent-arm chain's forearms and upper arms locked in
/// line: masses added, CM their mass-weighted mean, inertia by parallel axes.
fn with_locked_elbow(chain: &Chain) -> BodyModel {
    let [fore, upper, trunk, legs] = [0, 1, 2, 3].map(|i| chain.links()[i]);
    let length = fore.length_m + upper.length_m;
    let part = |l: &Link, start: f64| PlacedSegment {
        mass_fraction: l.mass_kg,
        com_from_link_start_m: start + l.com_m,
        gyration_m: (l.inertia_kgm2 / l.mass_kg).sqrt(),
    };
    let f = compose_link(&[part(&fore, 0.0), part(&upper, fore.length_m)], length);
    let arms = Link {
        mass_kg: f.mass,
        length_m: length,
        com_m: f.com * length,
        inertia_kgm2: f.mass * (f.gyration * length).powi(2),
    };
    BodyModel {
        links: [arms, trunk, legs],
    }
}

proptest! {
    #[test]
    fn a_straight_elbow_is_the_three_link_model(
        chain in chain_strategy(&BENT_ARM),
        theta in [-7.0..7.0f64, -7.0..7.0f64, -7.0..7.0f64],
        omega in [-4.0..4.0f64, -4.0..4.0f64, -4.0..4.0f64],
        alpha in [-8.0..8.0f64, -8.0..8.0f64, -8.0..8.0f64],
    ) {
        // The forearm and upper arm turn together: the elbow stays straight.
        let four = |x: [f64; 3]| [x[0], x[0], x[1], x[2]];
        let (posture, motion) =
            exact_chain_motion(&chain, Vec2::ZERO, &four(theta), &four(omega), &four(alpha));
        let loads = chain_inverse_dynamics(&chain, &posture, &motion);
        let model = with_locked_elbow(&chain);
        let (p3, m3) = chain_motion(&model, Vec2::ZERO, theta, omega, alpha);
        let three = inverse_dynamics(&model, &p3, &m3);
        // Wrist, shoulder, hip of the four links are joints 0, 2, 3.
        for (j4, j3) in [(0, 0), (2, 1), (3, 2)] {
            prop_assert!(close(loads[j4].torque_nm, three[j3].torque_nm),
                "joint {j4}: {} vs {}", loads[j4].torque_nm, three[j3].torque_nm);
            prop_assert!(close(loads[j4].force_n.x, three[j3].force_n.x));
            prop_assert!(close(loads[j4].force_n.y, three[j3].force_n.y));
        }
        prop_assert!(close(chain_center_of_mass(chain.links(), &posture.joints).x,
            chain_center_of_mass(&model.links, &p3.joints()).x));
    }

    #[test]
    fn the_balance_angle_puts_the_cm_at_its_offset(
        chain in chain_strategy(&FIVE),
        q in prop::collection::vec(0.3..3.1f64, 4),
        offset in -0.05..0.05f64,
    ) {
        // `None` only where the CM is too near the hand to reach the offset.
        if let Some(theta1) = chain_wrist_angle_for_cm_offset(chain.links(), &q, offset) {
            let theta = segment_angles_from_joints(theta1, &q);
            let posture = chain.posture(Vec2::new(0.3, -0.2), &theta);
            let cm = chain_center_of_mass(chain.links(), &posture.joints);
            prop_assert!((cm.x - offset).abs() < 1e-12, "{} vs {offset}", cm.x);
            prop_assert!(cm.y > 0.0, "the CM above the hand");
        } else {
            let theta = segment_angles_from_joints(0.0, &q);
            let cm = chain_center_of_mass(chain.links(), &chain.posture(Vec2::ZERO, &theta).joints);
            prop_assert!(cm.norm() <= offset.abs());
        }
    }

    #[test]
    fn the_planche_torque_holds_the_distal_links_horizontal(
        chain in chain_strategy(&FIVE),
        theta0 in 0.2..2.9f64,
    ) {
        for joint in 0..chain.link_count() {
            // The links before `joint` anywhere, the rest horizontal behind (theta = pi), at rest.
            let theta: Vec<f64> = (0..chain.link_count())
                .map(|i| if i < joint { theta0 + 0.3 * i as f64 } else { PI })
                .collect();
            let zero = vec![0.0; chain.link_count()];
            let (posture, motion) = exact_chain_motion(&chain, Vec2::ZERO, &theta, &zero, &zero);
            let loads = chain_inverse_dynamics(&chain, &posture, &motion);
            let planche = chain_planche_torque_nm(chain.links(), joint);
            prop_assert!(close(loads[joint].torque_nm, planche),
                "joint {joint}: {} vs {planche}", loads[joint].torque_nm);
            prop_assert!(planche < 0.0, "a flexor (clockwise) torque");
        }
    }
}

#[test]
fn the_three_link_chain_runs_the_same_code_as_the_model() {
    let chain = chain_table("de_leva_female", &["wrist", "shoulder", "hip", "ankle"])
        .unwrap()
        .chain(58.0, &[0.55, 0.52, 0.84])
        .unwrap();
    let model = BodyModel {
        links: [0, 1, 2].map(|i| chain.links()[i]),
    };
    assert_eq!(Chain::from_body_model(&model).links(), chain.links());
    let (theta, omega, alpha) = ([1.2, 2.9, 4.1], [0.4, -1.1, 2.0], [3.0, -2.0, 0.5]);
    let (posture, motion) = exact_chain_motion(&chain, Vec2::ZERO, &theta, &omega, &alpha);
    let (p3, m3) = chain_motion(&model, Vec2::ZERO, theta, omega, alpha);
    // Bit for bit: the model's functions are these, for N = 3.
    assert_eq!(posture.joints, p3.joints().to_vec());
    assert_eq!(motion, m3.to_vec());
    assert_eq!(
        chain_inverse_dynamics(&chain, &posture, &motion),
        inverse_dynamics(&model, &p3, &m3).to_vec()
    );
    assert_eq!(
        chain_planche_torque_nm(chain.links(), 1),
        planche_torque_nm(&model)
    );
    assert_eq!(
        chain_wrist_angle_for_cm_offset(chain.links(), &[2.4, 1.1], 0.02),
        wrist_angle_for_cm_offset(&model, 2.4, 1.1, 0.02)
    );
}

#[test]
fn bending_the_elbows_moves_the_balance() {
    // A four-link body in a handstand: with the elbows bent (q_elbow < pi) the balance angle
    // of the forearms changes, the wrist carries no torque, and the bent elbow does.
    let chain = chain_table("dempster", &BENT_ARM)
        .unwrap()
        .chain(60.0, &[0.26, 0.30, 0.55, 0.88])
        .unwrap();
    let straight = chain_wrist_angle_for_cm_offset(chain.links(), &[PI, PI, PI], 0.0).unwrap();
    assert!(
        (straight - PI / 2.0).abs() < 1e-12,
        "a straight body stands vertical"
    );
    let bent = chain_wrist_angle_for_cm_offset(chain.links(), &[2.2, PI, PI], 0.0).unwrap();
    assert!((bent - PI / 2.0).abs() > 0.1);
    let theta = segment_angles_from_joints(bent, &[2.2, PI, PI]);
    let zero = [0.0; 4];
    let (posture, motion) = exact_chain_motion(&chain, Vec2::ZERO, &theta, &zero, &zero);
    let loads = chain_inverse_dynamics(&chain, &posture, &motion);
    assert!(
        loads[WRIST].torque_nm.abs() < 1e-9,
        "balanced: no wrist torque"
    );
    assert!((loads[WRIST].force_n.y - 60.0 * 9.81).abs() < 1e-9);
    assert!(
        loads[SHOULDER].torque_nm.abs() > 1.0,
        "the bent elbow is loaded"
    );
}

#[test]
fn differentiated_chain_kinematics_match_the_exact_motion() {
    // Four links moving smoothly, sampled at 1 kHz: central differences are O(h²) = 1e-6
    // relative, so 1e-3 rad/s, rad/s² and m/s² bound their error with room to spare.
    let chain = chain_table("de_leva_male", &BENT_ARM)
        .unwrap()
        .chain(70.0, &[0.27, 0.29, 0.58, 0.9])
        .unwrap();
    let theta = |t: f64| {
        [
            1.4 + 0.2 * t.sin(),
            1.6 - 0.5 * t,
            2.0 - 0.8 * t,
            3.0 - 1.1 * (0.7 * t).sin(),
        ]
    };
    let omega = |t: f64| [0.2 * t.cos(), -0.5, -0.8, -0.77 * (0.7 * t).cos()];
    let alpha = |t: f64| [-0.2 * t.sin(), 0.0, 0.0, 0.539 * (0.7 * t).sin()];
    let time: Vec<f64> = (0..2001).map(|i| i as f64 * 1e-3).collect();
    let postures: Vec<_> = time
        .iter()
        .map(|&t| chain.posture(Vec2::ZERO, &theta(t)))
        .collect();
    let k = chain_kinematics(&time, &postures, &chain);
    assert_eq!(k.theta_rad.len(), 4);
    for f in [1, 700, 1999] {
        let t = time[f];
        let (_, exact) = exact_chain_motion(&chain, Vec2::ZERO, &theta(t), &omega(t), &alpha(t));
        let got = k.link_motion(f);
        for i in 0..4 {
            assert!((k.theta_rad[i][f] - theta(t)[i]).abs() < 1e-12, "link {i}");
            assert!((k.omega_rad_s[i][f] - omega(t)[i]).abs() < 1e-3, "link {i}");
            assert!((got[i].alpha_rad_s2 - exact[i].alpha_rad_s2).abs() < 1e-3);
            assert!((got[i].com - exact[i].com).norm() < 1e-12);
            assert!(
                (got[i].com_accel - exact[i].com_accel).norm() < 1e-3,
                "frame {f} link {i}"
            );
        }
    }
}

#[test]
fn a_chain_folded_onto_its_pin_has_no_balance_angle() {
    // Two links, the second folded back (q = 0) so that the CM lies 1e-12 m from the pin,
    // within 1e-12 of the chain's length: no direction of the chain is singled out.
    let link = |length_m: f64, com_m: f64| Link {
        mass_kg: 1.0,
        length_m,
        com_m,
        inertia_kgm2: 0.01,
    };
    let names = ["hand", "elbow", "tip"].map(String::from).to_vec();
    let folded = |shift_m: f64| {
        Chain::new(
            vec![link(0.5, 0.25), link(1.0, 0.75 + shift_m)],
            names.clone(),
        )
        .unwrap()
    };
    let chain = folded(2e-12);
    let cm = chain_center_of_mass(chain.links(), &chain.posture(Vec2::ZERO, &[0.0, PI]).joints);
    assert!((cm.norm() - 1e-12).abs() < 1e-13, "{cm:?}");
    assert_eq!(
        chain_wrist_angle_for_cm_offset(chain.links(), &[0.0], 0.0),
        None
    );
    // 1 mm from the pin it has one: the CM straight above it.
    let chain = folded(2e-3);
    let theta1 = chain_wrist_angle_for_cm_offset(chain.links(), &[0.0], 0.0).unwrap();
    let cm = chain_center_of_mass(
        chain.links(),
        &chain.posture(Vec2::ZERO, &[theta1, theta1 + PI]).joints,
    );
    assert!(cm.x.abs() < 1e-15 && (cm.y - 1e-3).abs() < 1e-12, "{cm:?}");
}
