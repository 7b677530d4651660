//! The optimal press against the CasADi + Ipopt baseline (`bench/ocp/optimal_press.py`),
//! stored by `tools/make_optimal_press_fixture.py`: the same body (planche torque), the same
//! torques on the baseline's own optimal motion, and an optimum no worse than its.

use handstand::balance::planche_torque_nm;
use handstand::optimal_press::{
    optimize, GhjfShare, JointMotion, Objective, PressProblem, PressState,
};
use handstand::segments::{dempster, BodyModel, Subject};

const CASES: &str = include_str!("fixtures/optimal_press_baseline.csv");
const MOTION: &str = include_str!("fixtures/optimal_press_baseline_motion.csv");

struct Case {
    name: String,
    model: BodyModel,
    problem: PressProblem,
    objective_value: f64,
    j: f64,
    peak_pct: f64,
    planche: f64,
}

fn cases() -> Vec<Case> {
    CASES
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let x = |i: usize| f[i].parse::<f64>().unwrap();
            let model = Subject::new(x(1), dempster())
                .body_model([x(2), x(3), x(4)])
                .unwrap();
            let mut problem = PressProblem::new(
                model,
                x(5),
                (x(6).to_radians(), x(7).to_radians()),
                x(8).to_radians(),
                GhjfShare::Fixed(x(9)),
            );
            problem.objective = match f[10] {
                "effort" => Objective::Effort,
                "peak" => Objective::PeakShoulder,
                "peak-flexion" => Objective::PeakShoulderFlexion,
                other => panic!("objective {other}"),
            };
            Case {
                name: f[0].into(),
                model,
                problem,
                objective_value: x(11),
                j: x(12),
                peak_pct: x(13),
                planche: x(14),
            }
        })
        .collect()
}

#[test]
fn the_body_is_the_baselines() {
    // Dempster's fractions via Winter (docs/MODEL.md §3), the project's default table: the
    // planche torque -g (m2 r2 + m3 (l2 + r3)) agrees to the digits stored.
    for c in cases() {
        let ours = planche_torque_nm(&c.model);
        assert!(
            (ours - c.planche).abs() < 1e-8 * c.planche.abs(),
            "{}: {ours} vs {}",
            c.name,
            c.planche
        );
    }
}

#[test]
fn the_torques_on_the_baselines_motion_are_the_baselines() {
    let model = cases()[0].model;
    let mut worst: f64 = 0.0;
    for l in MOTION.lines().skip(1) {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let joints = JointMotion {
            shoulder: [v[1], v[2], v[3]],
            hip: [v[4], v[5], v[6]],
        };
        let state = PressState::of(&model, &joints).unwrap();
        for j in 0..3 {
            worst = worst.max((state.loads[j].torque_nm - v[7 + j]).abs());
        }
    }
    // The rates and accelerations are central differences of the baseline's 1 kHz samples
    // (9 digits): 0.5 N m covers that, 0.2 % of the planche torque; a different body or
    // balance rule is off by newton metres.
    assert!(worst < 0.5, "largest difference {worst} N m");
}

/// Our optimum of case `c` and its peak |T_shoulder| in % of planche over 100 Hz samples.
fn solve(c: &Case) -> (handstand::optimal_press::OptimalPress, f64) {
    let r = optimize(&c.problem).unwrap();
    let a = r
        .analyze(&Subject::new(c.model.total_mass_kg(), dempster()), 100.0)
        .unwrap();
    let peak = a.shoulder_peak().pct_planche.abs();
    (r, peak)
}

#[test]
fn the_effort_optimum_is_no_worse_than_the_baselines() {
    for c in cases()
        .iter()
        .filter(|c| c.problem.objective == Objective::Effort)
    {
        let (r, peak) = solve(c);
        assert!(r.solver.converged, "{}: {:?}", c.name, r.solver);
        // No worse than the baseline + 0.5 %: it imposes the constraints at 201 instants,
        // this transcription on the control points (at every instant, a little
        // conservatively), both near the continuous optimum (0.37 % above on the docstring
        // case). With GHJF at half the time the baseline's best start stops in a worse local
        // optimum (J 0.451 against 0.424 here).
        assert!(
            r.effort <= 1.005 * c.j,
            "{}: J {} vs the baseline's {}",
            c.name,
            r.effort,
            c.j
        );
        // Another, better optimum of the same problem: its peak is near the baseline's.
        assert!(
            (peak - c.peak_pct).abs() < 5.0,
            "{}: peak {peak} vs {}",
            c.name,
            c.peak_pct
        );
    }
}

/// The minimax objectives (the epigraph SQP, `optimal_press::solve_minimax`): converged,
/// with a KKT residual below 1e-4 (per radian of a control point; 2e-6 for peak, 3e-5 for
/// peak-flexion when written), the objective no worse than the baseline's + 0.5 %, and
/// the peak over 100 Hz samples (between our check instants too) within 0.5 % of planche of
/// the baseline's (for `peak`).
#[test]
fn the_peak_optimum_is_no_worse_than_the_baselines() {
    for c in cases()
        .iter()
        .filter(|c| c.problem.objective != Objective::Effort)
    {
        let (r, peak) = solve(c);
        assert!(
            r.solver.converged,
            "{}: {:?} value {}",
            c.name, r.solver, r.objective_value
        );
        assert!(
            r.solver.kkt_residual.unwrap() < 1e-4,
            "{}: {:?}",
            c.name,
            r.solver
        );
        assert!(
            r.objective_value <= c.objective_value * 1.005,
            "{}: {} vs {}",
            c.name,
            r.objective_value,
            c.objective_value
        );
        // The largest |T_shoulder| is the peak objective's value; peak-flexion leaves the
        // extension torque free.
        assert!(
            c.problem.objective != Objective::PeakShoulder || peak <= c.peak_pct + 0.5,
            "{}: peak {peak} vs {}",
            c.name,
            c.peak_pct
        );
    }
}
