//! The paper's study of one press: the film analysed, its smooth simulation, and the
//! simulations with a deeper pike; and the measures by which the paper compares them.

use crate::analysis::{analyze, Analysis, AnalysisError, AnalysisOptions, Trial};
use crate::chain_analysis::ChainAnalysis;
use crate::optimal_press::{
    optimize, FilmPress, GhjfShare, Objective, OptimalPress, OptimizeError, PressProblem,
};
use crate::paper::PaperTiming;
use crate::phases::Phases;
use crate::segments::Subject;
use crate::strength::{check, Capacities, StrengthCheck, Verdict};
use crate::synthesis::{
    plan_like, simulate, simulate_chain, split_arms, PressPlan, SynthesisError,
};
use crate::variation::Variation;
use std::fmt;

/// A simulation with the hip angle at GHJF reduced, against its base simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct HipVariant {
    pub reduction_deg: f64,
    pub analysis: Analysis,
    /// Peak normalized shoulder torque of the variant minus the base's, % of planche.
    pub peak_change_pct_points: f64,
    /// Shoulder torque impulse (integral of |T| dt, IP to FP) of the variant relative to the
    /// base's, %.
    pub impulse_change_pct: f64,
}

/// Simulates the plan with each hip reduction (degrees) and compares with `base`.
pub fn hip_variants(
    subject: &Subject,
    lengths_m: [f64; 3],
    plan: &PressPlan,
    base: &Analysis,
    reductions_deg: &[f64],
) -> Result<Vec<HipVariant>, SynthesisError> {
    reductions_deg
        .iter()
        .map(|&d| {
            let analysis = simulate(
                subject,
                lengths_m,
                &plan.with_ghjf_hip_reduced(d.to_radians()),
            )?;
            Ok(HipVariant {
                reduction_deg: d,
                peak_change_pct_points: analysis.shoulder_peak().pct_planche
                    - base.shoulder_peak().pct_planche,
                impulse_change_pct: 100.0
                    * (analysis.shoulder_impulse_nms() / base.shoulder_impulse_nms() - 1.0),
                analysis,
            })
        })
        .collect()
}

/// One press of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct PressStudy {
    pub film: Analysis,
    pub plan: PressPlan,
    pub simulation: Analysis,
    /// Whether the film reached the handstand (else the simulation completes it).
    pub completed: bool,
    pub hip_variants: Vec<HipVariant>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum StudyError {
    Film(AnalysisError),
    /// The film holds no whole press: which events are missing, and why.
    NotAPress(Vec<(&'static str, String)>),
    Simulation(SynthesisError),
}

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StudyError::Film(e) => write!(f, "analysing the film: {e}"),
            StudyError::NotAPress(missing) => write!(
                f,
                "the film is not a whole press: {}",
                missing
                    .iter()
                    .map(|(event, why)| format!("{event} not found ({why})"))
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
            StudyError::Simulation(e) => write!(f, "simulating the press: {e}"),
        }
    }
}

impl std::error::Error for StudyError {}

/// Analyses a film, simulates it smoothly (`plan_like`), and simulates the hip variants.
/// The simulation takes the film's timing, or `sim_timing` where given (the paper's own
/// simulation times, Table 2's parenthesized values, for the presses modeled on its five).
pub fn study_press(
    trial: &Trial,
    subject: &Subject,
    opts: &AnalysisOptions,
    sim_rate_hz: f64,
    reductions_deg: &[f64],
    sim_timing: Option<PaperTiming>,
) -> Result<PressStudy, StudyError> {
    let film = analyze(trial, subject, opts).map_err(StudyError::Film)?;
    let lengths = film.model.links.map(|l| l.length_m);
    let (plan, completed) = plan_like(&film, sim_rate_hz)
        .ok_or_else(|| StudyError::NotAPress(film.phases.not_found.clone()))?;
    let plan = match sim_timing {
        Some(t) => plan.retimed(t.total_time_s, t.share_before_ghjf()),
        None => plan,
    };
    let simulation = simulate(subject, lengths, &plan).map_err(StudyError::Simulation)?;
    let hip_variants = hip_variants(subject, lengths, &plan, &simulation, reductions_deg)
        .map_err(StudyError::Simulation)?;
    Ok(PressStudy {
        film,
        plan,
        simulation,
        completed,
        hip_variants,
    })
}

/// The hip flexibility limits (smallest hip angle allowed, degrees) at which the paper's
/// second open question is asked: does more flexion than the film's buy much?
pub const FLEXIBILITY_LIMITS_DEG: [f64; 4] = [15.0, 25.0, 35.0, 45.0];

/// Samples per second at which optimal presses are analysed in a study.
pub const OPTIMAL_RATE_HZ: f64 = 100.0;

/// The press of least peak shoulder torque at one flexibility limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlexibilityPoint {
    pub hip_min_deg: f64,
    /// Its largest |shoulder torque| over the samples, % of planche: the least any press
    /// within the limit needs.
    pub peak_pct_planche: f64,
    /// Its J, s.
    pub effort: f64,
    /// Whether its minimax met the convergence test; false where it stopped at the
    /// iteration limit (its press is still feasible, so the peak an upper bound of the least).
    pub converged: bool,
    /// The minimax's KKT residual at its last iterate (`SolverReport::kkt_residual`).
    pub kkt_residual: f64,
}

/// The paper's open questions for one press (its Discussion): the press of least effort
/// like the film (`PressProblem::like_film`: from the film's IP to the handstand in the film's
/// time, IP to FP, no deeper pike than the film's, GHJF when the optimization chooses); and that press again as the hip flexibility
/// limit goes from 15° to 45° (GHJF share kept at the optimum's): at each limit the press of
/// least peak shoulder torque (`Objective::PeakShoulder`, the paper's question being about
/// the peak), with that peak and its effort, solved from 45° down, each from the last.
#[derive(Clone, Debug, PartialEq)]
pub struct OptimalAnswers {
    pub optimal: Analysis,
    /// The optimal GHJF share of the press time.
    pub ghjf_share: f64,
    /// J of the optimal press, s.
    pub effort: f64,
    pub flexibility: Vec<FlexibilityPoint>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum OptimalError {
    /// The film lacks a phase event (which, and why).
    NotAPress(Vec<(&'static str, String)>),
    Optimize(OptimizeError),
}

impl fmt::Display for OptimalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptimalError::NotAPress(missing) => write!(
                f,
                "the film is not a whole press ({} not found)",
                missing.iter().map(|m| m.0).collect::<Vec<_>>().join(", ")
            ),
            OptimalError::Optimize(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for OptimalError {}

/// Answers the open questions for `film` (see `OptimalAnswers`).
pub fn optimal_answers(film: &Analysis, subject: &Subject) -> Result<OptimalAnswers, OptimalError> {
    film.press_phases()
        .ok_or_else(|| OptimalError::NotAPress(film.phases.not_found.clone()))?;
    let like = PressProblem::like_film(film).problem;
    let problem = |hip_min_rad: f64, share| PressProblem {
        hip_min_rad,
        ghjf_share: share,
        ..like.clone()
    };
    let best = optimize(&like).map_err(OptimalError::Optimize)?;
    let optimal = best
        .analyze(subject, OPTIMAL_RATE_HZ)
        .map_err(OptimalError::Optimize)?;
    // From the stiffest limit down, each limit's least-peak press warm-started from the
    // previous one's, which meets the new (looser) limit too: the least peak can only fall.
    let mut flexibility = Vec::with_capacity(FLEXIBILITY_LIMITS_DEG.len());
    let mut previous: Option<OptimalPress> = None;
    for &h in FLEXIBILITY_LIMITS_DEG
        .iter()
        .rev()
        .filter(|&&h| h.to_radians() < like.ip_hip_rad)
    {
        let mut least_peak = problem(h.to_radians(), GhjfShare::Fixed(best.ghjf_share));
        least_peak.objective = Objective::PeakShoulder;
        least_peak.warm_start = previous.as_ref().map(|o| o.motion.clone());
        let o = optimize(&least_peak).map_err(OptimalError::Optimize)?;
        let a = o
            .analyze(subject, OPTIMAL_RATE_HZ)
            .map_err(OptimalError::Optimize)?;
        flexibility.push(FlexibilityPoint {
            hip_min_deg: h,
            peak_pct_planche: a.shoulder_peak().pct_planche.abs(),
            effort: o.effort,
            converged: o.solver.converged,
            kkt_residual: o.solver.kkt_residual.unwrap_or(f64::NAN),
        });
        previous = Some(o);
    }
    flexibility.reverse();
    Ok(OptimalAnswers {
        optimal,
        ghjf_share: best.ghjf_share,
        effort: best.effort,
        flexibility,
    })
}

/// What the best press of the strength question may do; `None` takes the film's (see
/// `strength_answers`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrengthLimits {
    /// Its time from the film's start to the handstand, s.
    pub time_s: Option<f64>,
    /// The smallest hip angle it may reach, rad.
    pub hip_min_rad: Option<f64>,
    pub ghjf_share: GhjfShare,
}

impl Default for StrengthLimits {
    /// The film's time and deepest pike, GHJF when the optimization chooses.
    fn default() -> Self {
        StrengthLimits {
            time_s: None,
            hip_min_rad: None,
            ghjf_share: GhjfShare::Free,
        }
    }
}

/// The paper's third open question for one press: did it fail for lack of strength or of
/// coordination? The film's demand against the capacities, and the press from the film's
/// start to the handstand that keeps the largest utilisation smallest. Its times, the
/// film's checked frames included, count from the film's start (`film_start_s`).
#[derive(Clone, Debug, PartialEq)]
pub struct StrengthAnswers {
    pub capacities: Capacities,
    pub film: StrengthCheck,
    /// The film's frame where the best press starts (and from whose time every time of the
    /// answer counts): IP, or the first frame where IP was not found.
    pub film_start: usize,
    /// The film's time of `film_start`, s on the file's clock.
    pub film_start_s: f64,
    pub problem: PressProblem,
    pub press: OptimalPress,
    pub best: Analysis,
    pub best_check: StrengthCheck,
    pub verdict: Verdict,
    /// The factors by which every capacity may be scaled for the verdict to be
    /// `coordination`: from the best press's largest utilisation to the film's (utilisation
    /// scales as one over the capacity, and the best press does not change with the scale).
    pub coordination_scales: (f64, f64),
    /// What was assumed for a film without IP or FP.
    pub notes: Vec<String>,
}

impl StrengthAnswers {
    /// Time of the film's frame `k` from the film's start, s.
    pub fn film_time_s(&self, film: &Analysis, k: usize) -> f64 {
        film.frames[k].time_s - self.film_start_s
    }
}

/// Answers the third question for `film` (see `StrengthAnswers`). The best press is the press
/// like the film (`PressProblem::like_film`: from its start, IP or its first frame, for as
/// long as its movement, no deeper pike than its deepest) of least largest utilisation;
/// `limits` may change the time, the limit and the share. `handstand strength` and the study ask this one
/// question, so that both give one answer.
pub fn strength_answers(
    film: &Analysis,
    subject: &Subject,
    capacities: &Capacities,
    limits: &StrengthLimits,
    rate_hz: f64,
) -> Result<StrengthAnswers, OptimizeError> {
    let FilmPress {
        problem: like,
        start: first,
        mut notes,
        ..
    } = PressProblem::like_film(film);
    if !notes.is_empty() {
        notes.push("the film is checked over the same frames as the press".to_string());
    }
    let mut problem = PressProblem {
        time_s: limits.time_s.unwrap_or(like.time_s),
        hip_min_rad: limits.hip_min_rad.unwrap_or(like.hip_min_rad),
        ghjf_share: limits.ghjf_share,
        ..like
    };
    problem.objective = Objective::Utilisation(Box::new(capacities.clone()));
    let press = optimize(&problem)?;
    let best = press.analyze(subject, rate_hz)?;
    let (film_check, best_check) = (check(film, capacities), check(&best, capacities));
    Ok(StrengthAnswers {
        verdict: Verdict::of(film_check.max_utilisation, best_check.max_utilisation),
        coordination_scales: (best_check.max_utilisation, film_check.max_utilisation),
        film: film_check,
        film_start: first,
        film_start_s: film.frames[first].time_s,
        problem,
        press,
        best,
        best_check,
        capacities: capacities.clone(),
        notes,
    })
}

/// The measures the paper's findings are about, for one analysed press (IP to FP).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressMeasures {
    /// RMS angular acceleration of trunk and legs, rad/s²: how much their angular velocity
    /// fluctuates.
    pub velocity_fluctuation_rad_s2: f64,
    /// RMS rate of change of the normalized shoulder torque, % of planche per s: how smooth
    /// the torque is.
    pub torque_roughness_pct_s: f64,
    /// Peak normalized shoulder torque lies before GHJF.
    pub peak_before_ghjf: bool,
    pub peak_pct_planche: f64,
    /// Normalized shoulder torque at FP, % of planche.
    pub torque_at_fp_pct: f64,
    /// CM height rise from IP to FP, m, and the largest drop below its running maximum.
    pub cm_rise_m: f64,
    pub cm_largest_drop_m: f64,
    /// The shoulder angle at the bottom of that drop, rad (NaN if the CM never drops).
    pub cm_largest_drop_at_shoulder_rad: f64,
    pub max_cm_horizontal_m: f64,
    pub mean_cm_x_before_ghjf_m: f64,
    pub mean_cm_x_after_ghjf_m: f64,
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    (s / n.max(1) as f64).sqrt()
}

impl PressMeasures {
    /// The measures of a whole press, between its phases `p`.
    pub fn of(a: &Analysis, p: Phases) -> Self {
        let Phases { ip, ghjf: g, fp } = p;
        let m = &a.frames[ip..=fp];
        let torque_rate = m.windows(2).map(|w| {
            (w[1].shoulder_pct_planche - w[0].shoulder_pct_planche) / (w[1].time_s - w[0].time_s)
        });
        let mut running_max = f64::MIN;
        let (mut drop, mut drop_at): (f64, f64) = (0.0, f64::NAN);
        for f in m {
            running_max = running_max.max(f.cm.y);
            if running_max - f.cm.y > drop {
                (drop, drop_at) = (running_max - f.cm.y, f.shoulder_angle_rad);
            }
        }
        let mean_x = |s: &[crate::analysis::Frame]| {
            s.iter().map(|f| f.cm.x).sum::<f64>() / s.len().max(1) as f64
        };
        let peak = a.shoulder_peak();
        PressMeasures {
            velocity_fluctuation_rad_s2: rms(m
                .iter()
                .flat_map(|f| [f.alpha_rad_s2[1], f.alpha_rad_s2[2]])),
            torque_roughness_pct_s: rms(torque_rate),
            peak_before_ghjf: peak.frame < g,
            peak_pct_planche: peak.pct_planche,
            torque_at_fp_pct: a.frames[fp].shoulder_pct_planche,
            cm_rise_m: a.frames[fp].cm.y - a.frames[ip].cm.y,
            cm_largest_drop_m: drop,
            cm_largest_drop_at_shoulder_rad: drop_at,
            max_cm_horizontal_m: a.max_cm_horizontal_m(),
            mean_cm_x_before_ghjf_m: mean_x(&a.frames[ip..g]),
            mean_cm_x_after_ghjf_m: mean_x(&a.frames[g..=fp]),
        }
    }
}

/// A quantity sampled over a press, resampled at `n` evenly spaced points of normalized
/// time from IP (0) to FP (1) by linear interpolation, to compare presses of different
/// durations (from the first frame where IP is missing, to the last where FP is).
pub fn over_normalized_time(
    a: &Analysis,
    n: usize,
    value: impl Fn(&crate::analysis::Frame) -> f64,
) -> Vec<f64> {
    let (ip, fp) = a.movement_range();
    let (t0, t1) = (a.frames[ip].time_s, a.frames[fp].time_s);
    let m = &a.frames[ip..=fp];
    (0..n)
        .map(|i| {
            let t = t0 + (t1 - t0) * i as f64 / (n - 1).max(1) as f64;
            let k = m.partition_point(|f| f.time_s < t).clamp(1, m.len() - 1);
            let (a0, a1) = (&m[k - 1], &m[k]);
            let u = ((t - a0.time_s) / (a1.time_s - a0.time_s)).clamp(0.0, 1.0);
            value(a0) + u * (value(a1) - value(a0))
        })
        .collect()
}

/// The same press of the same body with straight and with bent arms (docs/VARIATIONS.md):
/// both on the bent-arm chain, one with the elbows straight throughout, the other with the
/// plan's elbow angles; what bending the arms saves the shoulders, and what it costs the
/// elbows.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmComparison {
    pub straight: ChainAnalysis,
    pub bent: ChainAnalysis,
}

/// One press's measures in an [`ArmComparison`], over IP to FP.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmMeasures {
    pub peak_shoulder_pct_planche: f64,
    pub shoulder_impulse_nms: f64,
    /// The largest |elbow torque| and its signed value, N m.
    pub peak_elbow_torque_nm: f64,
    pub peak_elbow_pct_planche: f64,
    pub elbow_impulse_nms: f64,
    /// The least elbow angle, rad.
    pub least_elbow_angle_rad: f64,
}

impl ArmMeasures {
    pub fn of(a: &ChainAnalysis) -> ArmMeasures {
        let [shoulder, elbow] = ["shoulder", "elbow"].map(|j| {
            (
                a.inner_index(j).expect("the bent-arm chain has it"),
                a.load_index(j).expect("the bent-arm chain has it"),
            )
        });
        let (k, _) = a.peak_pct_planche(elbow.0);
        let (first, last) = a.movement_range();
        ArmMeasures {
            peak_shoulder_pct_planche: a.peak_pct_planche(shoulder.0).1,
            shoulder_impulse_nms: a.torque_impulse_nms(shoulder.1),
            peak_elbow_torque_nm: a.frames[k].loads[elbow.1].torque_nm,
            peak_elbow_pct_planche: a.frames[k].pct_planche[elbow.0],
            elbow_impulse_nms: a.torque_impulse_nms(elbow.1),
            least_elbow_angle_rad: a.frames[first..=last]
                .iter()
                .map(|f| f.joint_angles_rad[elbow.0])
                .fold(f64::INFINITY, f64::min),
        }
    }
}

/// Simulates `plan` for `subject` (arms, trunk and legs of `lengths_m`, the arms split at
/// the elbow by Winter's proportions) with the elbows straight and as the plan bends them.
pub fn compare_arms(
    subject: &Subject,
    lengths_m: [f64; 3],
    plan: &PressPlan,
) -> Result<ArmComparison, SynthesisError> {
    let variation = Variation::BentArm;
    let lengths = split_arms(variation, lengths_m);
    let mut straight_plan = plan.clone();
    straight_plan
        .keys
        .iter_mut()
        .for_each(|k| k.elbow_rad = None);
    Ok(ArmComparison {
        straight: simulate_chain(subject, variation, &lengths, &straight_plan)?,
        bent: simulate_chain(subject, variation, &lengths, plan)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segments::dempster;
    use crate::synthesis::{synthesize, PressPlan};
    use std::f64::consts::PI;

    /// A smooth 6 s press of a 65 kg body (links 0.60/0.52/0.90 m), GHJF at 37 % of the time,
    /// S 140° and H 35° there: the subject and the press as if filmed.
    fn smooth_press() -> (Subject, Trial) {
        let d = f64::to_radians;
        let subject = Subject::new(65.0, dempster());
        let model = subject.body_model([0.6, 0.52, 0.9]).unwrap();
        let plan = PressPlan::three_postures(
            (d(10.0), d(90.0)),
            (d(140.0), d(35.0)),
            (d(180.0), d(180.0)),
            6.0,
            0.37,
        );
        (subject, synthesize(&model, &plan).unwrap().trial)
    }

    #[test]
    fn a_study_of_a_simulated_press_simulates_it_again() {
        // A smooth press studied as if filmed: its simulation has the same timing, and the
        // deeper pikes change the peak torque by a few % of planche at most.
        let d = f64::to_radians;
        let (subject, trial) = smooth_press();
        let mut s = subject.clone();
        for (o, l) in s.overrides.iter_mut().zip([0.6, 0.52, 0.9]) {
            o.length_m = Some(l);
        }
        let opts = AnalysisOptions {
            cutoff: crate::analysis::CutoffChoice::None,
            ..Default::default()
        };
        let st = study_press(&trial, &s, &opts, 100.0, &[5.0, 10.0], None).unwrap();
        assert!(st.completed);
        // Given the paper's timing of subject 4's simulation (5.4 s, 33 % to GHJF), the
        // simulation takes it whatever the film's (6 s, 37 %), through the same postures.
        let paper = crate::paper::TABLE2[3].simulation;
        let retimed = study_press(&trial, &s, &opts, 100.0, &[], Some(paper)).unwrap();
        let t = retimed.simulation.timing;
        assert!((t.total_time_s.unwrap() - 5.4).abs() < 1e-9, "{t:?}");
        // GHJF falls on the 100/s grid: within one sample (0.01 s of 5.4 s) of 33 %.
        assert!(
            (t.pct_ip_to_ghjf.unwrap() - 33.0).abs() <= 100.0 * 0.01 / 5.4,
            "{t:?}"
        );
        let g = |a: &Analysis| a.frames[a.phases.ghjf.unwrap()].hip_angle_rad;
        // The same pike at GHJF, to the second-order change of a minimum 2 ms off the key.
        let pike = (g(&retimed.simulation) - g(&st.simulation)).abs();
        assert!(pike < 1e-4, "{pike}");
        assert!(
            (st.simulation.timing.total_time_s.unwrap() - st.film.timing.total_time_s.unwrap())
                .abs()
                < 0.02
        );
        assert_eq!(st.hip_variants.len(), 2);
        let v = &st.hip_variants[1];
        assert!(
            v.reduction_deg == 10.0 && v.peak_change_pct_points.abs() < 10.0,
            "{}",
            v.peak_change_pct_points
        );
        let ghjf = v.analysis.phases.ghjf.unwrap();
        assert!(
            (v.analysis.frames[ghjf].hip_angle_rad
                - (st.plan.keys[st.plan.ghjf].hip_rad - d(10.0)))
            .abs()
                < 1e-9
        );
        let m = PressMeasures::of(&st.simulation, st.simulation.press_phases().unwrap());
        assert!(m.max_cm_horizontal_m < 1e-9 && m.cm_rise_m > 0.3);
        // The open questions: the optimal press takes the film's time from its IP to the
        // handstand, and more flexibility (a smaller H_min) never raises the least peak (the
        // set of allowed presses only grows; 0.5 % of planche allows for the samples falling
        // between the solver's check instants).
        let ans = optimal_answers(&st.film, &s).unwrap();
        let film_phases = st.film.press_phases().unwrap();
        let film_time =
            st.film.frames[film_phases.fp].time_s - st.film.frames[film_phases.ip].time_s;
        assert!((ans.optimal.timing.total_time_s.unwrap() - film_time).abs() < 0.011);
        let last = ans.optimal.frames.last().unwrap();
        assert!(
            (last.shoulder_angle_rad - PI).abs() < 1e-6 && (last.hip_angle_rad - PI).abs() < 1e-6
        );
        assert!(ans.ghjf_share > 0.0 && ans.ghjf_share < 1.0);
        let limits: Vec<f64> = ans.flexibility.iter().map(|p| p.hip_min_deg).collect();
        assert_eq!(limits, FLEXIBILITY_LIMITS_DEG);
        // Peaks are magnitudes of a real press: between the paper's range for films and zero;
        // each minimax reports its KKT residual, small where it says it converged.
        for p in &ans.flexibility {
            assert!(
                p.peak_pct_planche > 20.0 && p.peak_pct_planche < 100.0,
                "{p:?}"
            );
            assert!(p.kkt_residual.is_finite() && p.kkt_residual >= 0.0, "{p:?}");
            assert!(!p.converged || p.kkt_residual < 1e-4, "{p:?}");
        }
        for w in ans.flexibility.windows(2) {
            assert!(
                w[0].peak_pct_planche <= w[1].peak_pct_planche + 0.5,
                "{:?}",
                ans.flexibility
            );
        }
        let norm = over_normalized_time(&st.simulation, 11, |f| f.time_s);
        assert!(
            (norm[0] - st.simulation.frames[st.simulation.phases.ip.unwrap()].time_s).abs() < 1e-12
        );
        assert!(
            (norm[10] - st.simulation.frames[st.simulation.phases.fp.unwrap()].time_s).abs()
                < 1e-12
        );
    }

    #[test]
    fn the_press_like_a_whole_film_runs_from_ip_to_fp_and_pikes_to_ghjf() {
        let (subject, trial) = smooth_press();
        let opts = AnalysisOptions {
            cutoff: crate::analysis::CutoffChoice::None,
            ..Default::default()
        };
        let film = analyze(&trial, &subject, &opts).unwrap();
        let p = film.press_phases().unwrap();
        let like = PressProblem::like_film(&film);
        assert_eq!((like.start, like.end), (p.ip, p.fp));
        assert!(like.notes.is_empty());
        let (ip, ghjf) = (&film.frames[p.ip], &film.frames[p.ghjf]);
        let pb = &like.problem;
        assert_eq!(pb.time_s, film.frames[p.fp].time_s - ip.time_s);
        assert_eq!(
            (pb.ip_shoulder_rad, pb.ip_hip_rad),
            (ip.shoulder_angle_rad, ip.hip_angle_rad)
        );
        // The deepest pike between IP and FP is the hip angle at the detected GHJF.
        assert_eq!(pb.hip_min_rad, ghjf.hip_angle_rad);
        assert!((pb.hip_min_rad - 35f64.to_radians()).abs() < 0.02);
        assert_eq!(
            (pb.ghjf_share, &pb.objective),
            (GhjfShare::Free, &Objective::Effort)
        );
        assert_eq!(pb.model, film.model);
        // Without IP the press starts at the first frame, and says so.
        let mut cut = trial.clone();
        let from = trial.time_s.partition_point(|&t| t < 1.5);
        cut.time_s.drain(..from);
        cut.postures.drain(..from);
        let late = analyze(&cut, &subject, &opts).unwrap();
        assert!(late.phases.ip.is_none());
        let like = PressProblem::like_film(&late);
        assert_eq!(like.start, 0);
        assert_eq!(
            like.notes,
            ["IP not found: the press starts from the film's first frame"]
        );
        assert_eq!(like.problem.ip_hip_rad, late.frames[0].hip_angle_rad);
    }

    #[test]
    fn the_strength_question_of_a_film_cut_before_fp_lasts_to_its_end() {
        // A press cut at 4.5 s (FP at 6.5 s, after 0.5 s still in IP): the best press starts
        // at the film's IP, lasts to the film's end, pikes no deeper than the film, and the
        // answer says what it assumed.
        use crate::strength::{Capacity, JointCapacity};
        let (subject, mut trial) = smooth_press();
        let keep = trial.time_s.partition_point(|&t| t <= 4.5);
        trial.time_s.truncate(keep);
        trial.postures.truncate(keep);
        let opts = AnalysisOptions {
            cutoff: crate::analysis::CutoffChoice::None,
            ..Default::default()
        };
        let film = analyze(&trial, &subject, &opts).unwrap();
        assert!(film.phases.fp.is_none() && film.phases.ip.is_some());
        let joint = |nm: f64| JointCapacity {
            flexion: Capacity::constant(nm),
            extension: Capacity::constant(nm),
        };
        let caps = Capacities {
            shoulder: joint(200.0),
            hip: joint(300.0),
        };
        let limits = StrengthLimits {
            ghjf_share: GhjfShare::Fixed(0.37),
            ..Default::default()
        };
        let ans = strength_answers(&film, &subject, &caps, &limits, 50.0).unwrap();
        let ip = film.phases.ip.unwrap();
        assert_eq!(ans.film_start, ip);
        assert_eq!(ans.film_start_s, film.frames[ip].time_s);
        let last = film.frames.last().unwrap();
        assert!((ans.problem.time_s - (last.time_s - ans.film_start_s)).abs() < 1e-12);
        let deepest = film.frames[ip..]
            .iter()
            .map(|f| f.hip_angle_rad)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(ans.problem.hip_min_rad, deepest);
        assert_eq!(
            ans.notes,
            [
                "FP not found: the press lasts as long as the film from its start to its end",
                "the film is checked over the same frames as the press"
            ]
        );
        // The best press runs on the answer's clock: from 0 at the film's IP to its end.
        let best_end = ans.best.frames.last().unwrap().time_s;
        assert!((best_end - ans.problem.time_s).abs() < 0.021, "{best_end}");
        assert_eq!(ans.film_time_s(&film, ip), 0.0);
        assert_eq!(
            ans.coordination_scales,
            (ans.best_check.max_utilisation, ans.film.max_utilisation)
        );
        // The film's check is over its movement, IP to its end.
        assert!(ans.film.max_frame >= ip);
    }
}
