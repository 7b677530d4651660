//! Inverse dynamics against Pinocchio's recursive Newton-Euler algorithm (rnea), on the
//! fixture written by `tools/make_pinocchio_fixture.py`: 60 random bodies, postures and
//! motions of the same planar chain (5 of them at rest); and the chain of any number of links
//! for N = 3, 4 and 5.

use handstand::chain::Chain;
use handstand::inverse_dynamics::{chain_inverse_dynamics, inverse_dynamics};
use handstand::kinematics::{chain_motion, exact_chain_motion};
use handstand::segments::{BodyModel, Link};
use handstand::vec2::Vec2;

#[test]
fn joint_torques_and_forces_match_pinocchio() {
    let text = include_str!("fixtures/pinocchio_rnea.csv");
    let mut cases = 0;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("m1"))
    {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let link = |i: usize| Link {
            mass_kg: v[i],
            length_m: v[3 + i],
            com_m: v[6 + i],
            inertia_kgm2: v[9 + i],
        };
        let model = BodyModel {
            links: [link(0), link(1), link(2)],
        };
        // Pinocchio's relative joint coordinates to absolute segment angles.
        let abs = |k: usize| [v[k], v[k] + v[k + 1], v[k] + v[k + 1] + v[k + 2]];
        let (posture, motion) = chain_motion(&model, Vec2::ZERO, abs(12), abs(15), abs(18));
        let loads = inverse_dynamics(&model, &posture, &motion);
        // Both compute the same recursion in f64 in different orders and frames: 1e-9 of
        // the loads' scale (~100-1000 N, N m) is a few thousand ulps; any modelling
        // difference (a sign, a missing term) is orders of magnitude larger.
        for j in 0..3 {
            let (ours, theirs) = (loads[j].torque_nm, v[21 + j]);
            assert!(
                (ours - theirs).abs() < 1e-9 * theirs.abs().max(1.0),
                "case {cases} joint {j}: torque {ours} vs Pinocchio {theirs}"
            );
            let (fx, fy) = (v[24 + 2 * j], v[25 + 2 * j]);
            assert!(
                (loads[j].force_n.x - fx).abs() < 1e-9 * fx.abs().max(1.0)
                    && (loads[j].force_n.y - fy).abs() < 1e-9 * fy.abs().max(1.0),
                "case {cases} joint {j}: force"
            );
        }
        cases += 1;
    }
    assert_eq!(cases, 60);
}

/// The chain of any number of links (docs/CHAIN.md) against Pinocchio, for N = 3, 4 and 5:
/// 40 random bodies, postures and motions each, 5 of them at rest.
#[test]
fn chains_of_three_four_and_five_links_match_pinocchio() {
    let fixtures = [
        (3, include_str!("fixtures/pinocchio_rnea_n3.csv")),
        (4, include_str!("fixtures/pinocchio_rnea_n4.csv")),
        (5, include_str!("fixtures/pinocchio_rnea_n5.csv")),
    ];
    for (n, text) in fixtures {
        let mut cases = 0;
        for line in text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("m1"))
        {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            assert_eq!(v.len(), 10 * n);
            let column = |block: usize| &v[block * n..(block + 1) * n];
            let links = (0..n)
                .map(|i| Link {
                    mass_kg: column(0)[i],
                    length_m: column(1)[i],
                    com_m: column(2)[i],
                    inertia_kgm2: column(3)[i],
                })
                .collect();
            let names = (0..=n).map(|j| format!("joint{j}")).collect();
            let chain = Chain::new(links, names).unwrap();
            // Relative joint coordinates to absolute segment angles, rates, accelerations.
            let absolute = |block: usize| -> Vec<f64> {
                column(block)
                    .iter()
                    .scan(0.0, |sum, x| {
                        *sum += x;
                        Some(*sum)
                    })
                    .collect()
            };
            let (posture, motion) =
                exact_chain_motion(&chain, Vec2::ZERO, &absolute(4), &absolute(5), &absolute(6));
            let loads = chain_inverse_dynamics(&chain, &posture, &motion);
            // The same tolerance as the three-link comparison above, for the same reason.
            for (j, load) in loads.iter().enumerate() {
                let theirs = column(7)[j];
                assert!(
                    (load.torque_nm - theirs).abs() < 1e-9 * theirs.abs().max(1.0),
                    "N {n} case {cases} joint {j}: torque {} vs Pinocchio {theirs}",
                    load.torque_nm
                );
                let (fx, fy) = (v[8 * n + 2 * j], v[8 * n + 2 * j + 1]);
                assert!(
                    (load.force_n.x - fx).abs() < 1e-9 * fx.abs().max(1.0)
                        && (load.force_n.y - fy).abs() < 1e-9 * fy.abs().max(1.0),
                    "N {n} case {cases} joint {j}: force"
                );
            }
            cases += 1;
        }
        assert_eq!(cases, 40, "N {n}");
    }
}
