//! Simulated presses reproduce their plans, and the analysis of a press recovers what was
//! built into it.

use handstand::analysis::{analyze, AnalysisOptions, CutoffChoice, Facing};
use handstand::inverse_dynamics::SHOULDER;
use handstand::phases::PhaseOptions;
use handstand::profiles::Profile;
use handstand::segments::{dempster, Subject};
use handstand::synthesis::{
    simulate, simulate_chain, split_arms, synthesize, KeyPosture, PressPlan, SynthesisError,
    WristControl, FOREARM_SHARE_OF_ARMS,
};
use handstand::variation::Variation;

const LENGTHS: [f64; 3] = [0.60, 0.52, 0.90];

fn subject() -> Subject {
    Subject::new(65.0, dempster())
}

/// An L-support to handstand press like subject 1's (6 s, 37 % before GHJF), with the
/// postures docs/MODEL.md §1 describes: at GHJF the hips are above the shoulders (S 140°) and the
/// legs folded (H 35°).
fn plan() -> PressPlan {
    let d = f64::to_radians;
    PressPlan::three_postures(
        (d(10.0), d(90.0)),
        (d(140.0), d(35.0)),
        (d(180.0), d(180.0)),
        6.0,
        0.37,
    )
}

#[test]
fn synthesis_reproduces_its_plan() {
    for profile in [
        Profile::ConstantVelocity { edge_s: 0.5 },
        Profile::MinimumJerk,
    ] {
        let p = PressPlan { profile, ..plan() };
        let a = simulate(&subject(), LENGTHS, &p).unwrap();
        // Timing: 100 Hz and key times on the sample grid, so the events are exact frames.
        assert!((a.timing.total_time_s.unwrap() - 6.0).abs() < 1e-9);
        assert!((a.timing.pct_ip_to_ghjf.unwrap() - 37.0).abs() < 1e-6);
        for (k, key) in [
            a.phases.ip.unwrap(),
            a.phases.ghjf.unwrap(),
            a.phases.fp.unwrap(),
        ]
        .into_iter()
        .zip(&p.keys)
        {
            let f = &a.frames[k];
            assert!(
                (f.shoulder_angle_rad - key.shoulder_rad).abs() < 1e-9,
                "{profile:?}: S at {k}"
            );
            assert!(
                (f.hip_angle_rad - key.hip_rad).abs() < 1e-9,
                "{profile:?}: H at {k}"
            );
        }
        // Balance solved at every instant: the CM is above the wrist to rounding.
        let worst = a.frames.iter().map(|f| f.cm.x.abs()).fold(0.0, f64::max);
        assert!(worst < 1e-9, "{worst}");
        assert!(a.frames.iter().all(|f| f.cm.y > 0.0));
    }
}

#[test]
fn constant_velocity_is_constant_in_the_middle_of_each_phase() {
    let a = simulate(&subject(), LENGTHS, &plan()).unwrap();
    // Edges are 0.5 s wide (0.25 s either side of GHJF, 0.5 s at IP and FP): the middle
    // 40 % of each phase is plateau, where central differences of a linear angle are exact
    // to rounding (1e-9 rad/s).
    for (from, to) in [
        (a.phases.ip.unwrap(), a.phases.ghjf.unwrap()),
        (a.phases.ghjf.unwrap(), a.phases.fp.unwrap()),
    ] {
        let len = to - from;
        let mid = &a.frames[from + 3 * len / 10..to - 3 * len / 10];
        for i in 1..3 {
            let w0 = mid[0].omega_rad_s[i];
            assert!(w0.abs() > 0.1, "the segment should be turning");
            assert!(
                mid.iter().all(|f| (f.omega_rad_s[i] - w0).abs() < 1e-9),
                "omega{} varies in the middle of a phase",
                i + 1
            );
        }
    }
    // And it must differ between the two phases (the trunk slows after GHJF here).
    let w = |k: usize| a.frames[k].omega_rad_s[1];
    assert!((w(a.phases.ip.unwrap() + 100) - w(a.phases.fp.unwrap() - 100)).abs() > 0.01);
}

#[test]
fn analysis_of_simulated_coordinates_matches_the_simulation() {
    // Feeding the simulated coordinates to analyze without filtering gives the simulation's
    // numbers: one code path for film and simulation. Phases are found automatically here.
    let p = plan();
    let model = subject().body_model(LENGTHS).unwrap();
    let press = synthesize(&model, &p).unwrap();
    let sim = simulate(&subject(), LENGTHS, &p).unwrap();
    let opts = AnalysisOptions {
        cutoff: CutoffChoice::None,
        ..Default::default()
    };
    let a = analyze(&press.trial, &subject(), &opts).unwrap();
    assert!(!a.mirrored);
    for (x, y) in a.frames.iter().zip(&sim.frames) {
        for j in 0..3 {
            assert!((x.loads[j].torque_nm - y.loads[j].torque_nm).abs() < 1e-9);
        }
        assert!((x.shoulder_pct_planche - y.shoulder_pct_planche).abs() < 1e-9);
    }
    // Rest of 0.5 s at 100 Hz before and after: IP at frame 50, FP at frame 650, found by the
    // speed criterion exactly (the speed is 0 at rest and rises from the first moving frame).
    assert_eq!((a.phases.ip.unwrap(), a.phases.fp.unwrap()), (50, 650));
    // The smallest hip angle lies where omega2 = omega3, inside the 0.5 s velocity edge
    // centred on the planned GHJF, and is no larger than the planned one.
    assert!(
        a.phases.ghjf.unwrap().abs_diff(sim.phases.ghjf.unwrap()) <= 25,
        "{} vs {}",
        a.phases.ghjf.unwrap(),
        sim.phases.ghjf.unwrap()
    );
    assert!(
        a.frames[a.phases.ghjf.unwrap()].hip_angle_rad
            <= sim.frames[sim.phases.ghjf.unwrap()].hip_angle_rad
    );
}

#[test]
fn mirrored_data_is_detected_and_gives_the_same_torques() {
    let model = subject().body_model(LENGTHS).unwrap();
    let mut press = synthesize(&model, &plan()).unwrap();
    let unfiltered = AnalysisOptions {
        cutoff: CutoffChoice::None,
        ..Default::default()
    };
    let direct = analyze(&press.trial, &subject(), &unfiltered).unwrap();
    press
        .trial
        .postures
        .iter_mut()
        .for_each(|p| *p = p.mirrored());
    let a = analyze(&press.trial, &subject(), &unfiltered).unwrap();
    assert!(a.mirrored && a.warnings.iter().any(|w| w.contains("mirrored")));
    for (x, y) in a.frames.iter().zip(&direct.frames) {
        assert!((x.loads[SHOULDER].torque_nm - y.loads[SHOULDER].torque_nm).abs() < 1e-9);
    }
    // Forcing +x keeps the data as it is; its joint angles then run the wrong way, so the
    // phases must be given.
    let phases = PhaseOptions {
        ip_time_s: Some(0.5),
        ghjf_time_s: Some(2.72),
        fp_time_s: Some(6.5),
        ..Default::default()
    };
    let forced = analyze(
        &press.trial,
        &subject(),
        &AnalysisOptions {
            cutoff: CutoffChoice::None,
            facing: Facing::PositiveX,
            phases,
        },
    )
    .unwrap();
    assert!(!forced.mirrored);
    assert!((forced.frames[100].posture.hip.x + a.frames[100].posture.hip.x).abs() < 1e-12);
}

#[test]
fn the_press_shows_the_papers_torque_shape() {
    // Parabolic: rises, peaks before GHJF, falls to about zero at FP (docs/MODEL.md §1).
    let a = simulate(&subject(), LENGTHS, &plan()).unwrap();
    let peak = a.shoulder_peak();
    assert!(
        peak.pct_planche > 0.0,
        "flexor effort is positive % of planche"
    );
    assert!(
        peak.frame < a.phases.ghjf.unwrap(),
        "peak at frame {} after GHJF {}",
        peak.frame,
        a.phases.ghjf.unwrap()
    );
    assert!(a.frames[a.phases.fp.unwrap()].shoulder_pct_planche.abs() < 5.0);
}

#[test]
fn a_trial_with_more_times_than_postures_is_an_error() {
    let model = subject().body_model(LENGTHS).unwrap();
    let mut trial = synthesize(&model, &plan()).unwrap().trial;
    trial.time_s.push(99.0);
    let e = analyze(&trial, &subject(), &AnalysisOptions::default()).unwrap_err();
    assert_eq!(
        e,
        handstand::analysis::AnalysisError::LengthMismatch {
            times: 702,
            postures: 701
        }
    );
}

#[test]
fn bad_plans_are_errors() {
    let mut p = plan();
    p.keys[1].time_s = 7.0;
    assert!(matches!(
        simulate(&subject(), LENGTHS, &p),
        Err(SynthesisError::BadKeys(_))
    ));
    let mut p = plan();
    p.wrist = WristControl::Given;
    assert_eq!(
        simulate(&subject(), LENGTHS, &p),
        Err(SynthesisError::MissingWrist { key: 0 })
    );
    // Legs straight down below a horizontal trunk and arms: the CM lies below shoulder
    // height far behind the wrist, beyond reach of any wrist angle.
    let mut p = plan();
    p.keys.insert(
        1,
        KeyPosture {
            cm_x_m: 0.9,
            ..KeyPosture::new(1.0, 1.5, 1.5)
        },
    );
    p.ghjf = 2;
    assert!(matches!(
        simulate(&subject(), LENGTHS, &p),
        Err(SynthesisError::Unbalanceable { key: Some(1), .. })
    ));
    let mut p = plan();
    p.sample_rate_hz = 0.0;
    assert!(matches!(
        simulate(&subject(), LENGTHS, &p),
        Err(SynthesisError::BadTiming(_))
    ));
}

#[test]
fn a_bent_arm_press_with_straight_elbows_is_the_pike_press() {
    let straight = simulate_chain(
        &subject(),
        Variation::BentArm,
        &split_arms(Variation::BentArm, LENGTHS),
        &plan(),
    )
    .unwrap();
    // The pike press of the same body: its arms the forearms and upper arms lumped (the
    // table's whole-arm row puts the arm's CM 0.5 mm elsewhere, which moves the balance).
    let model = straight.three_link_view().model;
    let mut lumped = subject();
    for (o, l) in lumped.overrides.iter_mut().zip(model.links) {
        *o = handstand::segments::LinkOverrides {
            length_m: Some(l.length_m),
            mass_kg: Some(l.mass_kg),
            com_m: Some(l.com_m),
            inertia_kgm2: Some(l.inertia_kgm2),
        };
    }
    let pike = simulate(&lumped, LENGTHS, &plan()).unwrap();
    assert_eq!(straight.frames.len(), pike.frames.len());
    assert_eq!(straight.phases, pike.phases);
    let shoulder = 2;
    for (c, p) in straight.frames.iter().zip(&pike.frames) {
        // The same joints to rounding (the balance is solved by another formula), the elbow
        // on the wrist-shoulder line at Winter's share of it.
        for (a, b) in [(0, 0), (2, 1), (3, 2), (4, 3)] {
            assert!((c.joints[a] - p.posture.joints()[b]).norm() < 1e-9);
        }
        let on_line =
            p.posture.wrist + (p.posture.shoulder - p.posture.wrist) * FOREARM_SHARE_OF_ARMS;
        assert!((c.joints[1] - on_line).norm() < 1e-9);
        assert!((c.joint_angles_rad[0] - std::f64::consts::PI).abs() < 1e-9);
        // The shoulder and the hip hold the same trunk and legs in the same motion.
        let scale = 1.0 + p.loads[SHOULDER].torque_nm.abs();
        assert!((c.loads[shoulder].torque_nm - p.loads[SHOULDER].torque_nm).abs() < 1e-6 * scale);
    }
}

#[test]
fn a_bent_arm_press_bends_the_elbows_as_planned_and_stays_balanced() {
    let d = f64::to_radians;
    let mut p = plan();
    p.keys[1].elbow_rad = Some(d(100.0));
    let a = simulate_chain(
        &subject(),
        Variation::BentArm,
        &split_arms(Variation::BentArm, LENGTHS),
        &p,
    )
    .unwrap();
    let q = a.inner_index("elbow").unwrap();
    let at_key = |time_s: f64| {
        a.frames
            .iter()
            .min_by(|x, y| {
                (x.time_s - time_s)
                    .abs()
                    .total_cmp(&(y.time_s - time_s).abs())
            })
            .unwrap()
    };
    assert!((at_key(0.5).joint_angles_rad[q].to_degrees() - 180.0).abs() < 1e-6);
    assert!((at_key(0.5 + 0.37 * 6.0).joint_angles_rad[q].to_degrees() - 100.0).abs() < 1e-6);
    assert!((at_key(6.5).joint_angles_rad[q].to_degrees() - 180.0).abs() < 1e-6);
    // The profile rounds the turn at GHJF: the elbow bends a little past the key, a little
    // after it.
    let g = a.greatest_flexion.unwrap();
    let (least, when) = (
        a.frames[g].joint_angles_rad[q].to_degrees(),
        a.frames[g].time_s,
    );
    assert!(
        (99.0..100.0).contains(&least) && (when - 2.72).abs() < 0.1,
        "{least} at {when}"
    );
    for f in &a.frames {
        assert!(
            f.cm.x.abs() < 1e-9,
            "the CM {} m off the wrist at {} s",
            f.cm.x,
            f.time_s
        );
    }
    // With the elbows bent (behind the wrist-shoulder line, as elbows bend) the body beyond
    // them lies in front of them: gravity would flex them further, and the elbow holds it
    // with a counterclockwise (extensor) torque, about a third of the elbow's planche torque
    // at its peak (negative: the planche holds the body behind the joint). Straight, the elbow carries less than half of that (13 %:
    // the body beyond it is never quite on the arm's line; a locked elbow takes it).
    let k = a.phases.ghjf.unwrap();
    let elbow = a.load_index("elbow").unwrap();
    assert!(
        a.frames[k].loads[elbow].torque_nm > 100.0,
        "{}",
        a.frames[k].loads[elbow].torque_nm
    );
    let (_, peak) = a.peak_pct_planche(q);
    assert!((-45.0..-20.0).contains(&peak), "{peak}");
    let straight = simulate_chain(
        &subject(),
        Variation::BentArm,
        &split_arms(Variation::BentArm, LENGTHS),
        &plan(),
    )
    .unwrap();
    let (_, straight_peak) = straight.peak_pct_planche(q);
    assert!(straight_peak.abs() < peak.abs() / 2.0, "{straight_peak}");
}
