//! The optimal press (docs/MODEL.md §8, beyond the paper): the path of the shoulder and hip joint
//! angles S(t), H(t) from rest in the initial position to rest in the handstand that needs
//! least effort, or the smallest peak shoulder torque, with balance exact at every instant.
//!
//! **The problem** (as stated in `bench/ocp/optimal_press.py`, the CasADi + Ipopt baseline):
//! the three-link chain pinned at the wrist; S and H on [0, T] from rest at (S_ip, H_ip) to
//! rest at (180°, 180°), zero velocity and acceleration at both ends; the wrist angle theta1
//! is the paper's Equation 2 at every instant (`balance::balance_wrist_angle`: the CM
//! straight above the wrist), so its rate and acceleration follow from S and H; and at every
//! instant `H_min <= H <= 180°`, `S' >= 0`, `H' <= 0` before `t_g = share T` and `H' >= 0`
//! after. Objectives ([`Objective`]): `Effort`, `J = ∫ (T_wrist² + T_shoulder² + T_hip²) /
//! T_planche² dt` (s); `PeakShoulder`, the largest |T_shoulder| / |T_planche|, and
//! `PeakShoulderFlexion`, the largest flexion (planche-sign) shoulder torque over it, each
//! plus `MINIMAX_EFFORT_WEIGHT` J to pick one of the minimax paths, as the baseline does.
//!
//! **Transcription.** S and H are clamped quintic B-splines (`spline`) whose knot vector
//! has `spans` uniform spans, divided between [0, t_g] and [t_g, T] in proportion, and t_g
//! as a triple knot (C² there, so torques stay continuous). The first and last three control
//! points are fixed: rest with zero acceleration at both ends. One of H's control points
//! around t_g is tied to its neighbours so that H'(t_g) = 0 exactly (H closes, then opens).
//! The constraints are imposed on control points, where a B-spline's convex-hull property
//! makes them hold at EVERY instant, not only at grid points: S's non-decreasing (then
//! S' >= 0 and S <= 180°); H's, on its knots with t_g inserted to multiplicity 5 (Boehm's
//! insertion, linear in the unknowns; the spline is unchanged), non-increasing up to the
//! point that is H(t_g), non-decreasing after, and that point at least H_min. Split so, the
//! rows ask nothing at GHJF beyond H'(t_g) = 0: on H's own control points, the derivative's
//! two basis functions that straddle t_g would have to vanish, which holds H flat over
//! spans around the deepest pike (the earlier transcription; 15 % above the optimum at 20
//! spans). Every constraint is linear. The effort integral is a 4-point Gauss-Legendre rule
//! on each knot span; the peak is taken over `check_points_per_span` evenly spaced instants
//! of each span. The default 56 spans are within 0.5 % of twice as many on the baseline's
//! cases (`SolverOptions::refine` solves there too and `SolverReport::refinement` says).
//!
//! **Solver.** Torques come from the project's own model: `balance::balance_wrist_angle`
//! for theta1, `kinematics::ChainPose` for the link motions (theta1' and theta1'' make the
//! CM's horizontal velocity and acceleration zero, both affine in them), and
//! `inverse_dynamics`. Their derivatives with respect to (S, S', S'', H, H', H'') are exact
//! differences for the rates and accelerations (the torques are quadratic in the rates and
//! affine in the accelerations, so a central difference of step 1 is exact) and central
//! differences of step `ANGLE_STEP_RAD` for the angles. The effort objective is a sum of
//! squares, solved by a sequential quadratic programming method with the Gauss-Newton
//! Hessian: each step a convex QP (`qp`, a primal active-set method) with the linear
//! constraints exactly, a backtracking (Armijo) line search on J; every iterate is
//! feasible, since the constraints are linear. The minimax objectives (peak, peak-flexion,
//! utilisation) are solved from the effort optimum as epigraph problems, a slack z and one
//! row `v_k <= z` per check value, by a trust-region SQP (`solve_minimax`), which reports
//! its KKT residual.
//!
//! **Starts and continuation.** The starts (different depths of pike and timings of the
//! shoulder) are solved on a coarse transcription (half the spans, at least `COARSE_SPANS`),
//! where they are cheap and, from 24 spans on, reach the same optimum on the baseline's
//! cases (below, coarse transcriptions have several); the distinct coarse optima are carried
//! to the full spans and solved there. The best is kept, the spread reported and the starts
//! that reached another optimum named. A `Free` share is found by an outer one-dimensional
//! search on the coarse transcription: a scan of shares with one start, then golden-section
//! refinement around the best, each of its shares warm-started from the nearest share
//! solved (its motion's time warped onto the new GHJF), then all starts at the best share
//! found.

mod interior;
pub(crate) mod qp;
pub(crate) mod spline;

use crate::analysis::{analyze_exact, Analysis, AnalysisError, Trial};
use crate::balance::{balance_wrist_angle, planche_torque_nm};
use crate::center_of_mass::center_of_mass;
use crate::inverse_dynamics::{inverse_dynamics, JointLoads};
use crate::kinematics::{ChainPose, Kinematics, LinkMotion};
use crate::phases::PhaseOptions;
use crate::posture::{segment_angles_from_joints, Posture};
use crate::segments::{BodyModel, Subject};
use crate::strength::{Capacities, Direction, JointState};
use crate::vec2::Vec2;
use qp::Row;
use rayon::prelude::*;
use spline::{Knots, DEGREE};
use std::f64::consts::PI;
use std::fmt;

/// What the optimal press minimizes.
#[derive(Clone, Debug, PartialEq)]
pub enum Objective {
    /// `J = ∫ (T_wrist² + T_shoulder² + T_hip²) / T_planche² dt`, s.
    Effort,
    /// The largest |T_shoulder| / |T_planche| (plus `MINIMAX_EFFORT_WEIGHT` J).
    PeakShoulder,
    /// The largest flexion shoulder torque, the planche's direction, over |T_planche|
    /// (plus `MINIMAX_EFFORT_WEIGHT` J).
    PeakShoulderFlexion,
    /// The largest utilisation, demand / capacity, over the shoulder and the hip in both
    /// directions (`strength`; the capacities may depend on the joint angles and rates), plus
    /// `MINIMAX_EFFORT_WEIGHT` J.
    Utilisation(Box<Capacities>),
}

impl Objective {
    /// The name the command line and the outputs use.
    pub fn name(&self) -> &'static str {
        match self {
            Objective::Effort => "effort",
            Objective::PeakShoulder => "peak",
            Objective::PeakShoulderFlexion => "peak-flexion",
            Objective::Utilisation(_) => "utilisation",
        }
    }

    /// The values whose maximum a minimax objective minimizes at one instant, with their
    /// derivatives with respect to the local unknowns (S, S', S'', H, H', H''), from the
    /// torques and their Jacobian; empty for `Effort`. The peaks are torques over |T_planche|
    /// (T_planche is negative, so a flexion torque is positive); the utilisations are the
    /// signed ones of `strength::Capacities::signed_utilisation`, whose capacities depend on
    /// S, S', H and H' (their derivatives by central differences of `CAPACITY_STEP`).
    fn minimax_terms(
        &self,
        u: &Local,
        tau: &[f64; 3],
        jac: &[[f64; 6]; 3],
        planche: f64,
    ) -> Vec<(f64, [f64; 6])> {
        let torque = |w: [f64; 3]| {
            let v = (0..3).map(|j| w[j] * tau[j]).sum::<f64>() / planche;
            let g =
                [0, 1, 2, 3, 4, 5].map(|c| (0..3).map(|j| w[j] * jac[j][c]).sum::<f64>() / planche);
            (v, g)
        };
        match self {
            Objective::Effort => vec![],
            Objective::PeakShoulder => vec![torque([0.0, 1.0, 0.0]), torque([0.0, -1.0, 0.0])],
            Objective::PeakShoulderFlexion => vec![torque([0.0, 1.0, 0.0])],
            Objective::Utilisation(caps) => {
                let state = |u: &Local| JointState {
                    shoulder_rad: u[0],
                    shoulder_rate_rad_s: u[1],
                    hip_rad: u[3],
                    hip_rate_rad_s: u[4],
                };
                Direction::ALL
                    .iter()
                    .map(|&d| {
                        let c = caps.capacity(d, &state(u));
                        let (joint, sign) = d.joint_and_sign();
                        let v = sign * tau[joint] / c;
                        let mut g = jac[joint].map(|x| sign * x / c);
                        // The capacity's own dependence on the angles and rates.
                        for col in [0, 1, 3, 4] {
                            let (mut a, mut b) = (*u, *u);
                            a[col] += CAPACITY_STEP;
                            b[col] -= CAPACITY_STEP;
                            let dc = (caps.capacity(d, &state(&a)) - caps.capacity(d, &state(&b)))
                                / (2.0 * CAPACITY_STEP);
                            g[col] -= v * dc / c;
                        }
                        (v, g)
                    })
                    .collect()
            }
        }
    }
}

/// Step of the central differences of a capacity in the joint angles (rad) and rates
/// (rad/s): the capacity laws are smooth or piecewise linear, so a small step is exact but
/// for the kinks of an angle table.
const CAPACITY_STEP: f64 = 1e-6;

/// Weight of the effort J added to a minimax objective, as in the baseline: it picks one of
/// the many paths with the same peak.
pub const MINIMAX_EFFORT_WEIGHT: f64 = 1e-3;

/// When GHJF comes, as a share of the press time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GhjfShare {
    /// Strictly between 0 and 1.
    Fixed(f64),
    /// Chosen by the optimization (an outer search over shares within `FREE_SHARE_RANGE`).
    Free,
}

/// The shares a `Free` search considers: GHJF neither at the very start nor the very end.
pub const FREE_SHARE_RANGE: (f64, f64) = (0.05, 0.95);

/// The size of the transcription.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transcription {
    /// Knot spans of each spline (at least 4; 2 more control points than spans + 5 each).
    pub spans: usize,
    /// Instants per span at which a minimax objective's values are taken.
    pub check_points_per_span: usize,
}

impl Default for Transcription {
    fn default() -> Self {
        Transcription {
            spans: 56,
            check_points_per_span: 8,
        }
    }
}

/// How hard the solver tries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverOptions {
    /// Starting guesses solved (at least 1; the first `STARTS.len()` are distinct).
    pub starts: usize,
    /// SQP iterations per start at most.
    pub max_iterations: usize,
    /// Converged when a step's predicted decrease is below this times (1 + objective).
    pub tolerance: f64,
    /// Also solve on twice the spans, from the optimum, to report the transcription's error
    /// (`SolverReport::refinement`).
    pub refine: bool,
    /// The QP method of the minimax objectives' steps.
    pub minimax_qp: MinimaxQp,
}

/// How the epigraph QPs of the minimax objectives are solved (see `solve_minimax`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MinimaxQp {
    /// The active-set method, from the previous step's working set (`qp`).
    ActiveSet,
    /// Mehrotra's interior point (`interior`): the refinement's, which starts on a
    /// transcription without a working set.
    InteriorPoint,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            starts: 4,
            max_iterations: 300,
            tolerance: 1e-10,
            refine: false,
            minimax_qp: MinimaxQp::ActiveSet,
        }
    }
}

/// An optimal-press problem. Angles in radians, time in seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct PressProblem {
    pub model: BodyModel,
    /// T, from IP to the handstand.
    pub time_s: f64,
    pub ip_shoulder_rad: f64,
    pub ip_hip_rad: f64,
    /// The flexibility limit H_min.
    pub hip_min_rad: f64,
    pub ghjf_share: GhjfShare,
    pub objective: Objective,
    pub transcription: Transcription,
    pub solver: SolverOptions,
    /// A motion to start from instead of the starting guesses (S and H sampled at the control
    /// points, within the limits): a neighbouring problem's optimum, e.g. the previous limit
    /// of a sweep. Then only it is solved, on the full spans.
    pub warm_start: Option<PressMotion>,
}

impl PressProblem {
    /// The effort-optimal press with the default transcription and solver.
    pub fn new(
        model: BodyModel,
        time_s: f64,
        ip_rad: (f64, f64),
        hip_min_rad: f64,
        ghjf_share: GhjfShare,
    ) -> Self {
        PressProblem {
            model,
            time_s,
            ip_shoulder_rad: ip_rad.0,
            ip_hip_rad: ip_rad.1,
            hip_min_rad,
            ghjf_share,
            objective: Objective::Effort,
            transcription: Transcription::default(),
            solver: SolverOptions::default(),
            warm_start: None,
        }
    }
}

/// The optimal press "like this film" (docs/MODEL.md §8, "The press like a film"): one set of
/// rules for `optimize --like`, `strength` and the study, so that they ask one question.
#[derive(Clone, Debug, PartialEq)]
pub struct FilmPress {
    /// The press of least effort, with GHJF where the optimization chooses; callers change
    /// the objective, the share or a limit where their question differs.
    pub problem: PressProblem,
    /// The film's frames where the press starts and ends: IP and FP, or the first and the
    /// last frame where those were not found.
    pub start: usize,
    pub end: usize,
    /// What was assumed for a film without IP or FP, in words.
    pub notes: Vec<String>,
}

impl PressProblem {
    /// The press like `film`:
    /// - the film's body (its model, with the lengths measured from it);
    /// - from the film's posture at IP (its first frame if IP was not found) at rest,
    /// - to the handstand, in the film's time from there to FP (its last frame if FP was not
    ///   found),
    /// - with no deeper pike than the film's deepest in that range (the hip angle at GHJF,
    ///   when GHJF was found there as the smallest hip angle);
    /// - the GHJF share free, the objective effort.
    pub fn like_film(film: &Analysis) -> FilmPress {
        let (start, end) = film.movement_range();
        let mut notes = Vec::new();
        if film.phases.ip.is_none() {
            notes.push("IP not found: the press starts from the film's first frame".to_string());
        }
        if film.phases.fp.is_none() {
            notes.push(
                "FP not found: the press lasts as long as the film from its start to its end"
                    .to_string(),
            );
        }
        let first = &film.frames[start];
        let deepest_pike_rad = film.frames[start..=end]
            .iter()
            .map(|f| f.hip_angle_rad)
            .fold(f64::INFINITY, f64::min);
        FilmPress {
            problem: PressProblem::new(
                film.model,
                film.frames[end].time_s - first.time_s,
                (first.shoulder_angle_rad, first.hip_angle_rad),
                deepest_pike_rad,
                GhjfShare::Free,
            ),
            start,
            end,
            notes,
        }
    }
}

/// Why no optimal press was found.
#[derive(Clone, Debug, PartialEq)]
pub enum OptimizeError {
    /// A time, rate or count that must be positive and finite is not.
    NotPositive {
        what: &'static str,
        value: f64,
    },
    /// An angle is not a finite number.
    NotFinite {
        what: &'static str,
    },
    ShareOutside {
        share: f64,
    },
    /// The flexibility limit is deeper than nothing (0° or less) or beyond straight.
    HipMinOutside {
        hip_min_rad: f64,
    },
    /// The hip would have to open before GHJF to respect the limit.
    HipMinAboveIp {
        hip_min_rad: f64,
        ip_hip_rad: f64,
    },
    /// H <= 180° holds from the start.
    IpHipBeyondStraight {
        ip_hip_rad: f64,
    },
    /// S never decreases, so it cannot start beyond the handstand's 180°.
    IpShoulderBeyondHandstand {
        ip_shoulder_rad: f64,
    },
    /// No wrist angle with the arms above the hands puts the IP posture's CM over the wrist.
    IpNotBalanceable {
        ip_shoulder_rad: f64,
        ip_hip_rad: f64,
    },
    /// Too few spans for the transcription (or for one side of GHJF).
    TranscriptionTooSmall {
        spans: usize,
    },
    /// Every start failed: no balanced motion could be evaluated.
    NoStart,
    /// The subject given for the analysis does not make the press's body model.
    SubjectMismatch,
    Analysis(AnalysisError),
}

impl fmt::Display for OptimizeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let deg = |r: &f64| r.to_degrees();
        match self {
            OptimizeError::NotPositive { what, value } => write!(f, "{what} must be a positive number (got {value})"),
            OptimizeError::NotFinite { what } => write!(f, "{what} is not a finite number"),
            OptimizeError::ShareOutside { share } => write!(f, "the GHJF share must lie strictly between 0 and 1 (got {share})"),
            OptimizeError::HipMinOutside { hip_min_rad } => write!(f, "the smallest hip angle must lie between 0° and 180° (got {:.1}°)", deg(hip_min_rad)),
            OptimizeError::HipMinAboveIp { hip_min_rad, ip_hip_rad } => write!(
                f,
                "no press is possible: the smallest hip angle allowed ({:.1}°) is above the hip angle at IP ({:.1}°), but the hip may only close until GHJF",
                deg(hip_min_rad), deg(ip_hip_rad)
            ),
            OptimizeError::IpHipBeyondStraight { ip_hip_rad } => write!(f, "no press is possible: the hip angle at IP ({:.1}°) is beyond straight (180°), and H <= 180° at every instant", deg(ip_hip_rad)),
            OptimizeError::IpShoulderBeyondHandstand { ip_shoulder_rad } => write!(f, "no press is possible: the shoulder angle at IP ({:.1}°) is beyond the handstand's 180°, and the shoulders never go back", deg(ip_shoulder_rad)),
            OptimizeError::IpNotBalanceable { ip_shoulder_rad, ip_hip_rad } => write!(
                f,
                "the IP posture (shoulder {:.1}°, hip {:.1}°) cannot be balanced: no wrist angle with the arms above the hands puts the CM over the wrist",
                deg(ip_shoulder_rad), deg(ip_hip_rad)
            ),
            OptimizeError::TranscriptionTooSmall { spans } => write!(f, "a transcription of {spans} knot spans is too small: at least {MIN_SPANS}, with one on each side of GHJF"),
            OptimizeError::NoStart => f.write_str("no start could be evaluated: the guessed presses cannot be balanced over the wrist"),
            OptimizeError::SubjectMismatch => f.write_str("the subject given for the analysis does not make the body model the press was optimized for"),
            OptimizeError::Analysis(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for OptimizeError {}

/// Fewest knot spans a transcription may have.
pub const MIN_SPANS: usize = 4;

/// The shoulder and hip angles and their first two time derivatives at one instant:
/// `[value (rad), rate (rad/s), acceleration (rad/s²)]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointMotion {
    pub shoulder: [f64; 3],
    pub hip: [f64; 3],
}

/// The balanced chain at one instant of a press: exact segment angles, rates and
/// accelerations, link motions and joint loads (Newton-Euler).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressState {
    pub theta_rad: [f64; 3],
    pub omega_rad_s: [f64; 3],
    pub alpha_rad_s2: [f64; 3],
    pub posture: Posture,
    pub links: [LinkMotion; 3],
    pub loads: JointLoads,
}

impl PressState {
    /// The balanced chain for any S and H with their rates and accelerations (Equation 2
    /// at every instant, see `press_state`); None where the CM is on the wrist.
    pub fn of(model: &BodyModel, joints: &JointMotion) -> Option<PressState> {
        let (s, h) = (joints.shoulder, joints.hip);
        let pose = balanced_pose(model, s[0], h[0])?;
        Some(press_state(model, &pose, [s[1], s[2], h[1], h[2]]))
    }
}

/// The balanced posture for given S and H: theta from Equation 2, the height of the CM
/// above the wrist (positive: it is straight above), and the levers of its horizontal
/// acceleration (`cm_accel_x`).
struct Pose {
    theta: [f64; 3],
    chain: ChainPose,
    cm_height_m: f64,
    levers: [Vec2; 3],
}

fn balanced_pose(model: &BodyModel, shoulder: f64, hip: f64) -> Option<Pose> {
    let theta1 = balance_wrist_angle(model, shoulder, hip)?;
    let theta = segment_angles_from_joints(theta1, shoulder, hip);
    let chain = ChainPose::new(model, Vec2::ZERO, theta);
    let l = &model.links;
    let m = model.total_mass_kg();
    // k_i: the mass-weighted distance from joint i to the CMs its rotation carries.
    let k = [0, 1, 2].map(|i| {
        (l[i].mass_kg * l[i].com_m
            + l[i].length_m * l[i + 1..].iter().map(|x| x.mass_kg).sum::<f64>())
            / m
    });
    let unit = chain.unit();
    Some(Pose {
        theta,
        cm_height_m: center_of_mass(model, &chain.posture).y,
        levers: [0, 1, 2].map(|i| unit[i] * k[i]),
        chain,
    })
}

/// The whole-body CM's horizontal acceleration in a pose, for segment rates and
/// accelerations. With the wrist fixed, each link's rotation moves every CM beyond its
/// proximal joint, so `a_x = -sum_i k_i (sin(theta_i) alpha_i + cos(theta_i) omega_i²)`,
/// `k_i = (m_i c_i + l_i sum_{j>i} m_j) / M` (`c_i` the link's CM from its proximal joint):
/// the CM's acceleration of `chain_motion`, without computing each link's.
fn cm_accel_x(pose: &Pose, omega: [f64; 3], alpha: [f64; 3]) -> f64 {
    -(0..3)
        .map(|i| pose.levers[i].y * alpha[i] + pose.levers[i].x * omega[i] * omega[i])
        .sum::<f64>()
}

/// The state of the balanced chain for a pose and the joint rates `(S', S'', H', H'')`.
///
/// With S and H given, theta2 = theta1 + pi - S and theta3 = theta2 + pi - H, so the segment
/// rates are `omega_j = omega1 - s_j`, `s = (0, S', S' + H')`, and likewise the
/// accelerations. Balance holds at every instant, so the CM's horizontal velocity and
/// acceleration are zero. Both are affine in omega1 (alpha1) with slope -y_cm: the velocity
/// is the same linear map of the rates as the tangential part of the acceleration is of the
/// angular accelerations (`cm_accel_x` with zero rates), so
/// `omega1 = a_x(0, -s) / y_cm` and `alpha1 = a_x(omega, (0, -a2, -a3)) / y_cm`.
fn press_state(model: &BodyModel, pose: &Pose, rates: [f64; 4]) -> PressState {
    let [sd, sdd, hd, hdd] = rates;
    let w1 = cm_accel_x(pose, [0.0; 3], [0.0, -sd, -sd - hd]) / pose.cm_height_m;
    let omega = [w1, w1 - sd, w1 - sd - hd];
    let a1 = cm_accel_x(pose, omega, [0.0, -sdd, -sdd - hdd]) / pose.cm_height_m;
    let alpha = [a1, a1 - sdd, a1 - sdd - hdd];
    let chain = &pose.chain;
    let links = chain.motion(model, omega, alpha);
    PressState {
        theta_rad: pose.theta,
        omega_rad_s: omega,
        alpha_rad_s2: alpha,
        posture: chain.posture,
        links,
        loads: inverse_dynamics(model, &chain.posture, &links),
    }
}

/// The local unknowns at one instant: (S, S', S'', H, H', H'').
type Local = [f64; 6];

fn torques(model: &BodyModel, u: &Local) -> Option<[f64; 3]> {
    let pose = balanced_pose(model, u[0], u[3])?;
    Some(
        press_state(model, &pose, [u[1], u[2], u[4], u[5]])
            .loads
            .map(|l| l.torque_nm),
    )
}

/// Step of the central differences in S and H, rad: truncation (h² times the third
/// derivative) and rounding (1e-16 / h) both near 1e-10 of the torques.
const ANGLE_STEP_RAD: f64 = 1e-5;

/// The torques and their derivatives with respect to the local unknowns (column per unknown).
fn torque_jacobian(model: &BodyModel, u: &Local) -> Option<([f64; 3], [[f64; 6]; 3])> {
    let pose = balanced_pose(model, u[0], u[3])?;
    let rates = [u[1], u[2], u[4], u[5]];
    let at = |pose: &Pose, r: [f64; 4]| press_state(model, pose, r).loads.map(|l| l.torque_nm);
    let tau = at(&pose, rates);
    let mut jac = [[0.0; 6]; 3];
    let mut set = |col: usize, d: [f64; 3]| (0..3).for_each(|j| jac[j][col] = d[j]);
    // Rates: quadratic, so a central difference of any step is exact; accelerations: affine.
    for (col, k) in [(1, 0), (4, 2)] {
        let (mut up, mut down) = (rates, rates);
        up[k] += 1.0;
        down[k] -= 1.0;
        let (a, b) = (at(&pose, up), at(&pose, down));
        set(col, [0, 1, 2].map(|j| 0.5 * (a[j] - b[j])));
    }
    for (col, k) in [(2, 1), (5, 3)] {
        let mut up = rates;
        up[k] += 1.0;
        let a = at(&pose, up);
        set(col, [0, 1, 2].map(|j| a[j] - tau[j]));
    }
    for (col, is_hip) in [(0, false), (3, true)] {
        let h = ANGLE_STEP_RAD;
        let shifted = |d: f64| {
            let (s, hh) = if is_hip {
                (u[0], u[3] + d)
            } else {
                (u[0] + d, u[3])
            };
            balanced_pose(model, s, hh).map(|p| at(&p, rates))
        };
        let (a, b) = (shifted(h)?, shifted(-h)?);
        set(col, [0, 1, 2].map(|j| (a[j] - b[j]) / (2.0 * h)));
    }
    Some((tau, jac))
}

/// A control point: fixed, one of the unknowns, or tied to two of them (an affine function:
/// the hip point that makes H'(t_g) = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    Fixed(f64),
    Unknown(usize),
    Tied {
        constant: f64,
        terms: [(usize, f64); 2],
    },
}

impl Slot {
    /// `(constant, [(unknown, weight)])`: the control point is `constant + sum weight p_u`.
    fn affine(&self) -> (f64, Vec<(usize, f64)>) {
        match *self {
            Slot::Fixed(v) => (v, vec![]),
            Slot::Unknown(u) => (0.0, vec![(u, 1.0)]),
            Slot::Tied { constant, terms } => (constant, terms.to_vec()),
        }
    }

    fn value(&self, p: &[f64]) -> f64 {
        let (c, terms) = self.affine();
        c + terms.iter().map(|&(u, w)| w * p[u]).sum::<f64>()
    }
}

/// One instant of the transcription: its weight in the effort integral (0 for check
/// instants), the fixed control points' share of the local unknowns, and each unknown's.
#[derive(Clone, Debug)]
struct Instant {
    weight: f64,
    base: Local,
    /// (unknown, local index of its value: 0 for S, 3 for H, then the two derivatives).
    terms: Vec<(usize, usize, [f64; 3])>,
}

impl Instant {
    fn local(&self, p: &[f64]) -> Local {
        let mut u = self.base;
        for &(k, at, n) in &self.terms {
            for d in 0..3 {
                u[at + d] += n[d] * p[k];
            }
        }
        u
    }

    /// d f_j / d p_k for the unknowns this instant depends on, from the derivatives of R
    /// local functions f_j (rows of `jac`) with respect to the local unknowns.
    fn chain<const R: usize>(&self, jac: &[[f64; 6]; R]) -> Vec<(usize, [f64; R])> {
        let mut out: Vec<(usize, [f64; R])> = Vec::with_capacity(self.terms.len());
        for &(k, at, n) in &self.terms {
            let g: [f64; R] =
                std::array::from_fn(|j| (0..3).map(|d| jac[j][at + d] * n[d]).sum::<f64>());
            match out.iter_mut().find(|e| e.0 == k) {
                Some(e) => (0..R).for_each(|j| e.1[j] += g[j]),
                None => out.push((k, g)),
            }
        }
        out
    }
}

/// Gauss-Legendre nodes and weights on [-1, 1], 4 points: exact for degree 7.
const GAUSS_4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// The transcribed problem at one GHJF share.
#[derive(Clone)]
struct Transcribed {
    knots: Knots,
    t_g: f64,
    hip_min_rad: f64,
    slots: [Vec<Slot>; 2],
    unknowns: usize,
    rows: Vec<Row>,
    quadrature: Vec<Instant>,
    checks: Vec<Instant>,
}

/// Makes H'(t_g) = 0 hold exactly (H closes up to GHJF and opens after, and is C² there):
/// the control point with the largest weight in H'(t_g) that is an unknown becomes the
/// affine function of the others that zeroes it; returns the unknown it was, now unused.
/// None when the points are all fixed.
fn tie_hip_rate_at_ghjf(knots: &Knots, t_g: f64, hip: &mut [Slot]) -> Option<usize> {
    let b = knots.basis(t_g);
    let weights: Vec<(usize, f64)> = (0..=DEGREE)
        .map(|j| (b.first + j, b.ders[1][j]))
        .filter(|&(_, w)| w.abs() > 1e-12 * b.ders[1].iter().map(|x| x.abs()).sum::<f64>())
        .collect();
    let &(tied, wt) = weights
        .iter()
        .filter(|(k, _)| matches!(hip[*k], Slot::Unknown(_)))
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
    let mut constant = 0.0;
    let mut terms = [(0, 0.0); 2];
    let mut next = 0;
    for &(k, w) in &weights {
        if k == tied {
            continue;
        }
        let (c, unknowns) = hip[k].affine();
        constant -= w / wt * c;
        for (u, x) in unknowns {
            *terms.get_mut(next)? = (u, -w / wt * x);
            next += 1;
        }
    }
    let Slot::Unknown(freed) = hip[tied] else {
        return None;
    };
    hip[tied] = Slot::Tied { constant, terms };
    Some(freed)
}

/// Renumbers the unknowns above `freed` one down, so that none is left unused (an unused
/// unknown would make the QPs' Hessian singular).
fn renumber_without(slots: &mut [Vec<Slot>; 2], freed: usize) {
    let shift = |u: usize| if u > freed { u - 1 } else { u };
    for slot in slots.iter_mut().flatten() {
        *slot = match *slot {
            Slot::Unknown(u) => Slot::Unknown(shift(u)),
            Slot::Tied { constant, terms } => Slot::Tied {
                constant,
                terms: terms.map(|(u, w)| (shift(u), w)),
            },
            fixed => fixed,
        };
    }
}

/// An affine function of the unknowns: `sum coef * slot`.
type Affine = Vec<(Slot, f64)>;

impl Transcribed {
    fn new(pb: &PressProblem, share: f64, spans: usize) -> Result<Self, OptimizeError> {
        let total = pb.time_s;
        let t_g = share * total;
        let before =
            ((spans as f64 * share).round() as usize).clamp(1, spans.saturating_sub(1).max(1));
        let after = spans.saturating_sub(before);
        if spans < MIN_SPANS || after < 1 {
            return Err(OptimizeError::TranscriptionTooSmall { spans });
        }
        let knots = Knots::with_triple_knot(t_g, total, before, after);
        let n = knots.len();
        let mut next = 0;
        let mut spline = |first: f64, last: f64| -> Vec<Slot> {
            (0..n)
                .map(|k| {
                    if k < 3 {
                        Slot::Fixed(first)
                    } else if k >= n - 3 {
                        Slot::Fixed(last)
                    } else {
                        next += 1;
                        Slot::Unknown(next - 1)
                    }
                })
                .collect()
        };
        let mut slots = [spline(pb.ip_shoulder_rad, PI), spline(pb.ip_hip_rad, PI)];
        let freed = tie_hip_rate_at_ghjf(&knots, t_g, &mut slots[1])
            .ok_or(OptimizeError::TranscriptionTooSmall { spans })?;
        renumber_without(&mut slots, freed);
        let mut tr = Transcribed {
            knots,
            t_g,
            hip_min_rad: pb.hip_min_rad,
            slots,
            unknowns: next - 1,
            rows: Vec::new(),
            quadrature: Vec::new(),
            checks: Vec::new(),
        };
        // S: control points non-decreasing.
        let (shoulder, _) = tr.control_polygon(0, &[]);
        for w in shoulder.windows(2) {
            tr.push_row(&w[0], &w[1]);
        }
        // H: on its knots with t_g inserted twice more (DEGREE times in all), where H's
        // control points split at the one that is H(t_g): non-increasing up to it and
        // non-decreasing after, and that one at least H_min.
        let (hip, at_ghjf) = tr.control_polygon(1, &[t_g; DEGREE - 3]);
        for (k, w) in hip.windows(2).enumerate() {
            if k < at_ghjf {
                tr.push_row(&w[1], &w[0]);
            } else {
                tr.push_row(&w[0], &w[1]);
            }
        }
        tr.push_row(&vec![(Slot::Fixed(pb.hip_min_rad), 1.0)], &hip[at_ghjf]);

        let spans_list = tr.knots.spans();
        tr.quadrature = spans_list
            .iter()
            .flat_map(|&(a, b)| {
                GAUSS_4.map(|(x, w)| (0.5 * (a + b) + 0.5 * (b - a) * x, 0.5 * (b - a) * w))
            })
            .map(|(x, w)| tr.instant(x, w))
            .collect();
        let c = pb.transcription.check_points_per_span.max(1);
        let mut checks: Vec<Instant> = spans_list
            .iter()
            .flat_map(|&(a, b)| (0..c).map(move |j| a + (b - a) * j as f64 / c as f64))
            .map(|x| tr.instant(x, 0.0))
            .collect();
        checks.push(tr.instant(total, 0.0));
        tr.checks = checks;
        Ok(tr)
    }

    /// The control points of spline `spline` (0 S, 1 H) on its knots with `insert` added, as
    /// affine functions of the unknowns (Boehm's knot insertion is linear in the control
    /// points), and the index of the point with the largest basis function at t_g (H(t_g)
    /// itself when t_g is in the knots DEGREE times).
    ///
    /// By the convex hull property, constraints on these points hold at every instant. On
    /// H's own points they would ask much more than the constraint on the curve at GHJF: the derivative's two basis functions that straddle t_g would have to vanish, so
    /// H would stay flat over spans around its deepest pike. Split at t_g, the points only
    /// ask H'(t_g) = 0, which H closing then opening (and C² there) asks anyway.
    fn control_polygon(&self, spline: usize, insert: &[f64]) -> (Vec<Affine>, usize) {
        let mut t = self.knots.t.clone();
        t.extend_from_slice(insert);
        t.sort_by(f64::total_cmp);
        let finer = Knots { t };
        let n = self.knots.len();
        let columns: Vec<Vec<f64>> = (0..n)
            .map(|k| {
                let mut e = vec![0.0; n];
                e[k] = 1.0;
                self.knots.refine(&e, &finer)
            })
            .collect();
        let points = (0..finer.len())
            .map(|i| {
                (0..n)
                    .filter(|&k| columns[k][i] != 0.0)
                    .map(|k| (self.slots[spline][k], columns[k][i]))
                    .collect()
            })
            .collect();
        let b = finer.basis(self.t_g);
        let at_ghjf = (0..=DEGREE)
            .max_by(|&i, &j| b.ders[0][i].total_cmp(&b.ders[0][j]))
            .map_or(0, |i| b.first + i);
        (points, at_ghjf)
    }

    /// Adds the row `lower <= upper`, the fixed control points moved to the bound; a row with
    /// no unknown left (between fixed points) is dropped.
    fn push_row(&mut self, lower: &Affine, upper: &Affine) {
        let mut row = Row {
            idx: vec![],
            coef: vec![],
            bound: 0.0,
        };
        let terms = lower
            .iter()
            .copied()
            .chain(upper.iter().map(|&(s, c)| (s, -c)));
        // Coefficients that cancel to rounding are dropped: their scale is the terms'.
        let mut scale = 0.0;
        for (slot, c) in terms {
            let (constant, unknowns) = slot.affine();
            row.bound -= c * constant;
            for (u, w) in unknowns {
                scale += (c * w).abs();
                match row.idx.iter().position(|&i| i == u) {
                    Some(at) => row.coef[at] += c * w,
                    None => {
                        row.idx.push(u);
                        row.coef.push(c * w);
                    }
                }
            }
        }
        let keep: Vec<bool> = row.coef.iter().map(|c| c.abs() > 1e-12 * scale).collect();
        let mut k = keep.iter();
        row.idx.retain(|_| *k.next().unwrap_or(&false));
        let mut k = keep.iter();
        row.coef.retain(|_| *k.next().unwrap_or(&false));
        if !row.coef.is_empty() {
            self.rows.push(row);
        }
    }

    /// One instant: its quadrature weight, the fixed control points' share of the local
    /// unknowns, and each unknown's.
    fn instant(&self, x: f64, weight: f64) -> Instant {
        let b = self.knots.basis(x);
        let mut inst = Instant {
            weight,
            base: [0.0; 6],
            terms: Vec::with_capacity(12),
        };
        for (a, slots) in self.slots.iter().enumerate() {
            for j in 0..=DEGREE {
                let n3 = [b.ders[0][j], b.ders[1][j], b.ders[2][j]];
                let (constant, unknowns) = slots[b.first + j].affine();
                (0..3).for_each(|d| inst.base[3 * a + d] += n3[d] * constant);
                for (u, w) in unknowns {
                    inst.terms.push((u, 3 * a, n3.map(|x| w * x)));
                }
            }
        }
        inst
    }

    fn controls(&self, p: &[f64]) -> [Vec<f64>; 2] {
        self.slots
            .clone()
            .map(|s| s.iter().map(|slot| slot.value(p)).collect())
    }

    /// The unknowns of given control points (the inverse of `controls`).
    fn unknowns_from(&self, controls: &[Vec<f64>; 2]) -> Vec<f64> {
        let mut p = vec![0.0; self.unknowns];
        for (slots, c) in self.slots.iter().zip(controls) {
            for (slot, v) in slots.iter().zip(c) {
                if let Slot::Unknown(u) = *slot {
                    p[u] = *v;
                }
            }
        }
        p
    }

    /// The unknowns of a guess that closes H up to GHJF and opens it after (within
    /// rounding): S and H at each control point's Greville abscissa, within the ends and
    /// H_min and made monotone (S non-decreasing, H non-increasing then non-decreasing:
    /// against rounding), with H's points whose derivative's basis function straddles GHJF
    /// set to the smallest of them. The control points are then monotone on each side of GHJF, and so are
    /// those split at GHJF (knot insertion cuts corners: each new point lies between two old
    /// ones), so the guess meets every row.
    fn unknowns_of(&self, guess: impl Fn(f64) -> (f64, f64)) -> Vec<f64> {
        let n = self.knots.len();
        let g: Vec<(f64, f64)> = (0..n).map(|k| guess(self.knots.greville(k))).collect();
        // Between the fixed ends (and H above H_min): clamping keeps the points monotone.
        let ends = self
            .controls(&vec![0.0; self.unknowns])
            .map(|c| (c[0], c[n - 1]));
        let (s_ends, h_ends) = (ends[0], ends[1]);
        let mut shoulder: Vec<f64> = g.iter().map(|x| x.0.clamp(s_ends.0, s_ends.1)).collect();
        let mut hip: Vec<f64> = g
            .iter()
            .map(|x| x.1.clamp(self.hip_min_rad, h_ends.1))
            .collect();
        for k in 1..n {
            shoulder[k] = shoulder[k].max(shoulder[k - 1]);
        }
        let t = &self.knots.t;
        let straddles: Vec<usize> = (0..n - 1)
            .filter(|&k| t[k + 1] < self.t_g && t[k + DEGREE + 1] > self.t_g)
            .collect();
        if let (Some(&a), Some(&b)) = (straddles.first(), straddles.last()) {
            for k in 1..=a {
                hip[k] = hip[k].min(hip[k - 1]).min(h_ends.0);
            }
            for k in (b + 1..n - 1).rev() {
                hip[k] = hip[k].min(hip[k + 1]);
            }
            let low = hip[a..=b + 1]
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
                .max(self.hip_min_rad);
            hip[a..=b + 1].fill(low);
        }
        self.unknowns_from(&[shoulder, hip])
    }

    fn feasible(&self, p: &[f64]) -> bool {
        self.rows
            .iter()
            .all(|r| r.dot(p) <= r.bound + 1e-12 * (1.0 + r.bound.abs()))
    }
}

/// Golden-section search for the minimum of `f` on [lo, hi], to a bracket of `width`: `f`
/// is evaluated where the search goes (the caller keeps what it found).
fn golden_section_search(mut f: impl FnMut(f64) -> f64, lo: f64, hi: f64, width: f64) {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let (mut x1, mut x2) = (b - r * (b - a), a + r * (b - a));
    let (mut f1, mut f2) = (f(x1), f(x2));
    while b - a > width {
        if f1 <= f2 {
            (b, x2, f2) = (x2, x1, f1);
            x1 = b - r * (b - a);
            f1 = f(x1);
        } else {
            (a, x1, f1) = (x1, x2, f2);
            x2 = a + r * (b - a);
            f2 = f(x2);
        }
    }
}

/// What a solve of one start found.
#[derive(Clone, Debug)]
struct Outcome {
    p: Vec<f64>,
    value: f64,
    iterations: usize,
    converged: bool,
    /// For a minimax objective: the KKT residual at the last iterate.
    kkt_residual: Option<f64>,
}

/// The effort J at the unknowns, or None where a posture cannot be balanced.
fn effort(tr: &Transcribed, model: &BodyModel, planche: f64, p: &[f64]) -> Option<f64> {
    let mut j = 0.0;
    for q in &tr.quadrature {
        let tau = torques(model, &q.local(p))?;
        j += q.weight * tau.iter().map(|t| t * t).sum::<f64>();
    }
    Some(j / (planche * planche))
}

/// J, its gradient and its Gauss-Newton Hessian (row major).
fn effort_model(
    tr: &Transcribed,
    model: &BodyModel,
    planche: f64,
    p: &[f64],
) -> Option<(f64, Vec<f64>, Vec<f64>)> {
    let n = tr.unknowns;
    let (mut j, mut g, mut h) = (0.0, vec![0.0; n], vec![0.0; n * n]);
    let scale = 1.0 / (planche * planche);
    for q in &tr.quadrature {
        let (tau, jac) = torque_jacobian(model, &q.local(p))?;
        let w = q.weight * scale;
        j += w * tau.iter().map(|t| t * t).sum::<f64>();
        let d = q.chain(&jac);
        for &(a, da) in &d {
            g[a] += 2.0 * w * (0..3).map(|k| da[k] * tau[k]).sum::<f64>();
            for &(b, db) in &d {
                h[a * n + b] += 2.0 * w * (0..3).map(|k| da[k] * db[k]).sum::<f64>();
            }
        }
    }
    Some((j, g, h))
}

/// The linear rows shifted to the step `d` from `p`: `a (p + d) <= b`.
fn shifted_rows(rows: &[Row], p: &[f64]) -> Vec<Row> {
    rows.iter()
        .map(|r| Row {
            idx: r.idx.clone(),
            coef: r.coef.clone(),
            bound: r.bound - r.dot(p),
        })
        .collect()
}

/// Adds `mu` (relative to the mean diagonal) to the diagonal: keeps the QP strictly convex.
fn regularized(h: &[f64], n: usize, mu: f64) -> Vec<f64> {
    let mean = (0..n).map(|i| h[i * n + i]).sum::<f64>() / n as f64;
    let mut out = h.to_vec();
    (0..n).for_each(|i| out[i * n + i] += mu * mean.max(1e-300));
    out
}

/// Armijo backtracking from `p` along `d`: the first step 1, 1/2, ... whose value is at
/// most `f + ARMIJO alpha slope`.
fn line_search(
    p: &[f64],
    d: &[f64],
    f: f64,
    slope: f64,
    value: impl Fn(&[f64]) -> Option<f64>,
) -> Option<(Vec<f64>, f64)> {
    const ARMIJO: f64 = 1e-4;
    let mut alpha = 1.0;
    while alpha > 1e-10 {
        let trial: Vec<f64> = p.iter().zip(d).map(|(a, b)| a + alpha * b).collect();
        if let Some(v) = value(&trial) {
            if v <= f + ARMIJO * alpha * slope {
                return Some((trial, v));
            }
        }
        alpha *= 0.5;
    }
    None
}

/// The effort SQP from the feasible `p`.
fn solve_effort(
    tr: &Transcribed,
    model: &BodyModel,
    planche: f64,
    p: Vec<f64>,
    opts: &SolverOptions,
) -> Option<Outcome> {
    solve_smooth(
        tr,
        p,
        opts,
        |x| effort_model(tr, model, planche, x),
        |x| effort(tr, model, planche, x),
    )
}

/// The diagonal regularizations (relative to the mean diagonal) the QP of `solve_smooth`
/// tries in turn: the first keeps the step the model's, the others damp it
/// (Levenberg-Marquardt) when the QP fails.
const QP_REGULARIZATION: [f64; 4] = [1e-10, 1e-7, 1e-4, 1e-2];

/// The SQP for a smooth objective under the linear rows, from the feasible `p`: `model`
/// gives the value, the gradient and a positive semidefinite model Hessian (Gauss-Newton for
/// a sum of squares), `value` the value alone. Each step is the convex QP on the model
/// Hessian plus the curvature it misses, learnt by `secant_update`, then an Armijo line
/// search on the value; converged when the QP's predicted decrease is below the tolerance.
fn solve_smooth(
    tr: &Transcribed,
    p: Vec<f64>,
    opts: &SolverOptions,
    model: impl Fn(&[f64]) -> Option<(f64, Vec<f64>, Vec<f64>)>,
    value: impl Fn(&[f64]) -> Option<f64>,
) -> Option<Outcome> {
    let n = tr.unknowns;
    let (mut f, mut g, mut h) = model(&p)?;
    let mut p = p;
    // Every row active at the start: the QP keeps an independent subset (a start may sit on
    // many rows at once, where a rate is zero over whole spans).
    let mut working: Vec<usize> = Vec::new();
    // The residuals' curvature, sum_q w_q tau_q . d²tau_q, learnt by secant updates.
    let mut curv = vec![0.0; n * n];
    let mut reg: usize = 0;
    for it in 1..=opts.max_iterations {
        let rows = shifted_rows(&tr.rows, &p);
        let mut full: Vec<f64> = h.iter().zip(&curv).map(|(a, b)| a + b).collect();
        // An ill-conditioned model (the sharp minimax stages) can make the QP's working set
        // degenerate under rounding: then a larger regularization, a shorter, safer step.
        // Start from one step below the regularization that last worked. Where the learnt
        // curvature makes the model not convex, it is forgotten (Gauss-Newton alone is).
        let first = reg.saturating_sub(1);
        let Some((sol, h_used)) = (first..QP_REGULARIZATION.len()).find_map(|k| {
            let mut gmat = regularized(&full, n, QP_REGULARIZATION[k]);
            let steps = qp::step_limit(n, rows.len());
            let mut sol = qp::solve(&gmat, &g, &rows, vec![0.0; n], &working, steps);
            if sol == Err(qp::QpError::NotConvex) && curv.iter().any(|&c| c != 0.0) {
                curv.fill(0.0);
                full.clone_from(&h);
                gmat = regularized(&full, n, QP_REGULARIZATION[k]);
                sol = qp::solve(&gmat, &g, &rows, vec![0.0; n], &working, steps);
            }
            let sol = sol.ok()?;
            reg = k;
            Some((sol, gmat))
        }) else {
            return Some(Outcome {
                p,
                value: f,
                iterations: it,
                converged: false,
                kkt_residual: None,
            });
        };
        let d = sol.x;
        working = sol.working;
        let slope: f64 = g.iter().zip(&d).map(|(a, b)| a * b).sum();
        let curvature: f64 = (0..n)
            .map(|i| d[i] * (0..n).map(|k| h_used[i * n + k] * d[k]).sum::<f64>())
            .sum();
        let predicted = -(slope + 0.5 * curvature);
        if predicted <= opts.tolerance * (1.0 + f) {
            return Some(Outcome {
                p,
                value: f,
                iterations: it,
                converged: true,
                kkt_residual: None,
            });
        }
        let Some((next, _)) = line_search(&p, &d, f, slope, &value) else {
            return Some(Outcome {
                p,
                value: f,
                iterations: it,
                converged: predicted <= 1e3 * opts.tolerance * (1.0 + f),
                kkt_residual: None,
            });
        };
        let (f2, g2, h2) = model(&next)?;
        let step: Vec<f64> = next.iter().zip(&p).map(|(a, b)| a - b).collect();
        secant_update(&mut curv, &h2, n, &step, &g2, &g);
        p = next;
        (f, g, h) = (f2, g2, h2);
    }
    Some(Outcome {
        p,
        value: f,
        iterations: opts.max_iterations,
        converged: false,
        kkt_residual: None,
    })
}

/// The minimax values at every check instant (the objective's `minimax_terms`), with their
/// gradients in the unknowns (sparse) when `with_gradients`.
fn minimax_values(
    tr: &Transcribed,
    model: &BodyModel,
    planche: f64,
    objective: &Objective,
    p: &[f64],
    with_gradients: bool,
) -> Option<Vec<MinimaxTerm>> {
    let mut out = Vec::with_capacity(tr.checks.len() * 4);
    for c in &tr.checks {
        let u = c.local(p);
        let (tau, jac) = if with_gradients {
            torque_jacobian(model, &u)?
        } else {
            (torques(model, &u)?, [[0.0; 6]; 3])
        };
        for (v, g) in objective.minimax_terms(&u, &tau, &jac, planche) {
            let grad = if with_gradients {
                c.chain(&[g]).into_iter().map(|(k, d)| (k, d[0])).collect()
            } else {
                vec![]
            };
            out.push((v, grad));
        }
    }
    Some(out)
}

/// One minimax value and its gradient (sparse: unknown, derivative).
type MinimaxTerm = (f64, Vec<(usize, f64)>);

/// The largest of the values.
fn top_of(values: &[MinimaxTerm]) -> f64 {
    values.iter().fold(f64::NEG_INFINITY, |m, x| m.max(x.0))
}

/// The exact minimax objective, max v + eps J.
fn minimax_objective(
    tr: &Transcribed,
    model: &BodyModel,
    planche: f64,
    objective: &Objective,
    p: &[f64],
) -> Option<f64> {
    let vals = minimax_values(tr, model, planche, objective, p, false)?;
    Some(top_of(&vals) + MINIMAX_EFFORT_WEIGHT * effort(tr, model, planche, p)?)
}

/// Initial trust-region radius of the epigraph SQP, rad (of a control point's move).
const TRUST_RADIUS_RAD: f64 = 0.2;

/// Curvature given the epigraph variable in its QP: keeps the QP strictly convex while
/// hardly weighing on the step (the step's `dz` is a change of the objective, O(1e-2)).
const EPIGRAPH_CURVATURE: f64 = 1e-4;

/// The minimax objectives from the feasible `p` (the effort optimum) as the epigraph
/// problem `min z + eps J` subject to `v_k(p) <= z` at every check instant and the linear
/// rows, by a trust-region SQP in the manner of Fletcher's Sl1QP (Fletcher, *Practical
/// Methods of Optimization*, 2nd ed., 1987, §14.5): each step is the convex QP in `(dp, dz)`
/// with the values linearized, `eps J` quadratic (its Gauss-Newton Hessian) plus the
/// Lagrangian's curvature by damped BFGS updates (Powell 1978, Nocedal & Wright Procedure
/// 18.2), and a box `|dp| <= radius`; the step is taken when the exact objective
/// `max v + eps J` falls by at least a tenth of the QP model's prediction, and the radius
/// grows or shrinks with their ratio. Converged when the predicted decrease is below the
/// tolerance; the KKT residual (the Lagrangian's gradient, with the QP's multipliers, over
/// the unknowns and the multipliers' sum against 1) is reported.
fn solve_minimax(
    tr: &Transcribed,
    model: &BodyModel,
    planche: f64,
    objective: &Objective,
    p: Vec<f64>,
    opts: &SolverOptions,
) -> Option<Outcome> {
    let n = tr.unknowns;
    let eps = MINIMAX_EFFORT_WEIGHT;
    let merit = |x: &[f64]| minimax_objective(tr, model, planche, objective, x);
    let mut p = p;
    let mut radius = TRUST_RADIUS_RAD;
    let (_, _, h0) = effort_model(tr, model, planche, &p)?;
    // The Lagrangian's Hessian, eps GN(J) and the values' curvature, learnt.
    let mut b: Vec<f64> = h0.iter().map(|x| eps * x).collect();
    let mean = (0..n).map(|i| b[i * n + i]).sum::<f64>() / n as f64;
    (0..n).for_each(|i| b[i * n + i] += 1e-3 * mean.max(1e-12) + 1e-8);
    let mut working: Vec<QpRow> = Vec::new();
    let mut kkt = f64::INFINITY;
    let mut at_p: Option<(f64, Vec<f64>, Vec<MinimaxTerm>)> = None;
    for it in 1..=opts.max_iterations {
        // J, its gradient and the values with theirs at p: from the step that accepted p.
        let (j, gj, vals) = match at_p.take() {
            Some(known) => known,
            None => {
                let (j, gj, _) = effort_model(tr, model, planche, &p)?;
                (
                    j,
                    gj,
                    minimax_values(tr, model, planche, objective, &p, true)?,
                )
            }
        };
        let top = top_of(&vals);
        let f = top + eps * j;
        let qp = EpigraphQp::new(tr, &p, &vals, top, radius);
        let mut g = vec![0.0; (n + 1) * (n + 1)];
        for i in 0..n {
            g[i * (n + 1)..i * (n + 1) + n].copy_from_slice(&b[i * n..(i + 1) * n]);
        }
        g[(n + 1) * (n + 1) - 1] = EPIGRAPH_CURVATURE;
        let mut c: Vec<f64> = gj.iter().map(|x| eps * x).collect();
        c.push(1.0);
        // A QP that fails (cycling at a degenerate vertex the tie-breaking missed, or the
        // interior point's iteration limit) is retried in a smaller trust region, from an
        // empty working set.
        let zero = vec![0.0; n + 1];
        let sol = match opts.minimax_qp {
            MinimaxQp::ActiveSet => {
                let steps = qp::step_limit(n + 1, qp.rows.len());
                qp::solve(&g, &c, &qp.rows, zero, &qp.working(&working), steps)
            }
            MinimaxQp::InteriorPoint => interior::solve(&g, &c, &qp.rows, zero),
        };
        let Ok(sol) = sol else {
            radius *= 0.25;
            working.clear();
            if radius < 1e-12 {
                break;
            }
            continue;
        };
        working = qp.keys_of(&sol);
        let d = &sol.x[..n];
        let model_top = vals
            .iter()
            .map(|(v, gr)| v + gr.iter().map(|&(k, x)| x * d[k]).sum::<f64>())
            .fold(f64::NEG_INFINITY, f64::max);
        let quad: f64 = (0..n)
            .map(|i| d[i] * (0..n).map(|k| b[i * n + k] * d[k]).sum::<f64>())
            .sum();
        let predicted = f - (model_top + eps * (j + dot(&gj, d)) + 0.5 * quad);
        // The Lagrangian's gradient with the QP's multipliers (its value rows' sum to 1).
        let (mu, lambda) = qp.multipliers(&sol);
        let lagrangian = |gj: &[f64], vals: &[MinimaxTerm]| {
            let mut l: Vec<f64> = gj.iter().map(|x| eps * x).collect();
            for &(k, m) in &mu {
                for &(u, x) in &vals[k].1 {
                    l[u] += m * x;
                }
            }
            l
        };
        let l0 = lagrangian(&gj, &vals);
        let mut residual = l0.clone();
        for &(r, m) in &lambda {
            for (&u, &a) in tr.rows[r].idx.iter().zip(&tr.rows[r].coef) {
                residual[u] += m * a;
            }
        }
        let mu_sum: f64 = mu.iter().map(|x| x.1).sum();
        kkt = residual
            .iter()
            .fold((1.0 - mu_sum).abs(), |m, x| m.max(x.abs()));
        if predicted <= opts.tolerance * (1.0 + f.abs()) {
            return Some(Outcome {
                value: f,
                p,
                iterations: it,
                converged: true,
                kkt_residual: Some(kkt),
            });
        }
        let trial: Vec<f64> = p.iter().zip(d).map(|(a, b)| a + b).collect();
        let ratio = merit(&trial).map_or(f64::NEG_INFINITY, |f2| (f - f2) / predicted);
        let step_norm = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if ratio < 0.25 {
            radius = 0.25 * step_norm.min(radius);
        } else if ratio > 0.75 && step_norm > 0.99 * radius {
            radius *= 2.0;
        }
        if ratio > 0.1 {
            let (j2, gj2, _) = effort_model(tr, model, planche, &trial)?;
            let vals2 = minimax_values(tr, model, planche, objective, &trial, true)?;
            let y: Vec<f64> = lagrangian(&gj2, &vals2)
                .iter()
                .zip(&l0)
                .map(|(a, b)| a - b)
                .collect();
            damped_bfgs(&mut b, n, d, &y);
            p = trial;
            at_p = Some((j2, gj2, vals2));
        }
        if radius < 1e-12 {
            break;
        }
    }
    Some(Outcome {
        value: merit(&p)?,
        p,
        iterations: opts.max_iterations,
        converged: false,
        kkt_residual: Some(kkt),
    })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The QP of one epigraph SQP step in `(dp, dz)`: the linear rows shifted to `p`, a row
/// `v_k + g_k dp <= top + dz` per value that can bind (z is taken at the largest value,
/// `top`, so the zero step is feasible), and the trust region's box. Within the box a value
/// moves by at most `|g_k|_1 radius`, so one that stays below the largest value's lowest
/// (`top - |g_top|_1 radius`) can never be the maximum: its row is left out, which keeps
/// the QP small as the radius shrinks.
struct EpigraphQp {
    rows: Vec<Row>,
    /// What each row is, to carry a working set from one step's QP to the next.
    keys: Vec<QpRow>,
}

/// A distinct tiny number (1e-13 to 1e-10) for each index: the value rows' bounds (and the
/// box's) are loosened by it, so that no vertex of the QP lies on more rows than it has
/// unknowns. Many values tie at a minimax (the capped torque holds over spans), and such
/// degenerate vertices make the active-set method cycle. The objective moves by 1e-10 at
/// most; the press's own constraints are not loosened.
fn tie_breaker(k: usize) -> f64 {
    1e-13 * ((k * 7919) % 1000 + 1) as f64
}

/// Multipliers by what they belong to: (value or row index, multiplier).
type Multipliers = Vec<(usize, f64)>;

/// A row of the epigraph QP.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum QpRow {
    Linear(usize),
    Value(usize),
    Box(usize, bool),
}

impl EpigraphQp {
    fn new(tr: &Transcribed, p: &[f64], vals: &[MinimaxTerm], top: f64, radius: f64) -> Self {
        let n = tr.unknowns;
        let mut rows = shifted_rows(&tr.rows, p);
        let mut keys: Vec<QpRow> = (0..rows.len()).map(QpRow::Linear).collect();
        let reach = |g: &[(usize, f64)]| radius * g.iter().map(|x| x.1.abs()).sum::<f64>();
        let floor = vals
            .iter()
            .filter(|v| v.0 == top)
            .map(|v| top - reach(&v.1))
            .fold(f64::NEG_INFINITY, f64::max);
        for (k, (v, g)) in vals.iter().enumerate() {
            if v + reach(g) < floor {
                continue;
            }
            let mut row = Row {
                idx: g.iter().map(|x| x.0).collect(),
                coef: g.iter().map(|x| x.1).collect(),
                bound: top - v + tie_breaker(k),
            };
            row.idx.push(n);
            row.coef.push(-1.0);
            rows.push(row);
            keys.push(QpRow::Value(k));
        }
        for i in 0..n {
            for upper in [true, false] {
                rows.push(Row {
                    idx: vec![i],
                    coef: vec![if upper { 1.0 } else { -1.0 }],
                    bound: radius * (1.0 + 1e3 * tie_breaker(2 * i + upper as usize)),
                });
                keys.push(QpRow::Box(i, upper));
            }
        }
        EpigraphQp { rows, keys }
    }

    /// The rows of this QP that were in a previous one's working set (given by key).
    fn working(&self, previous: &[QpRow]) -> Vec<usize> {
        (0..self.keys.len())
            .filter(|&i| previous.binary_search(&self.keys[i]).is_ok())
            .collect()
    }

    /// A solution's working set, by key (sorted).
    fn keys_of(&self, sol: &qp::QpSolution) -> Vec<QpRow> {
        let mut k: Vec<QpRow> = sol.working.iter().map(|&r| self.keys[r]).collect();
        k.sort_unstable();
        k
    }

    /// The multipliers of the value rows (value index, multiplier) and of the linear rows
    /// (row index, multiplier), from a solution.
    fn multipliers(&self, sol: &qp::QpSolution) -> (Multipliers, Multipliers) {
        let (mut mu, mut lambda) = (Vec::new(), Vec::new());
        for (&r, &m) in sol.working.iter().zip(&sol.multipliers) {
            match self.keys[r] {
                QpRow::Linear(i) => lambda.push((i, m)),
                QpRow::Value(k) => mu.push((k, m)),
                QpRow::Box(..) => {}
            }
        }
        (mu, lambda)
    }
}

/// Powell's damped BFGS update of `b` (n x n, positive definite) with the step `s` and the
/// gradient change `y`: `y` is blended with `B s` so that `s.y >= 0.2 s.B s`, which keeps
/// `b` positive definite.
fn damped_bfgs(b: &mut [f64], n: usize, s: &[f64], y: &[f64]) {
    let bs: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|k| b[i * n + k] * s[k]).sum())
        .collect();
    let sbs = dot(s, &bs);
    let sy = dot(s, y);
    if !(sbs > 0.0) {
        return;
    }
    let theta = if sy >= 0.2 * sbs {
        1.0
    } else {
        0.8 * sbs / (sbs - sy)
    };
    let r: Vec<f64> = y
        .iter()
        .zip(&bs)
        .map(|(y, bs)| theta * y + (1.0 - theta) * bs)
        .collect();
    let sr = dot(s, &r);
    for i in 0..n {
        for k in 0..n {
            b[i * n + k] += r[i] * r[k] / sr - bs[i] * bs[k] / sbs;
        }
    }
}

/// Dennis, Gay & Welsch's (1981, NL2SOL) secant update of the residual-curvature part
/// `curv` of a sum of squares' Hessian: with the step `s`, the gradient change `y` and
/// `y# = y - GN(p+) s` (the change the Gauss-Newton part does not explain), `curv` is sized
/// by `min(1, |s.y#| / |s.curv s|)` and then made to satisfy `(GN + curv) s = y` by a
/// symmetric rank-two correction.
fn secant_update(curv: &mut [f64], gn: &[f64], n: usize, s: &[f64], g_new: &[f64], g_old: &[f64]) {
    let mv = |m: &[f64], v: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|i| (0..n).map(|k| m[i * n + k] * v[k]).sum())
            .collect()
    };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let y: Vec<f64> = g_new.iter().zip(g_old).map(|(a, b)| a - b).collect();
    let gs = mv(gn, s);
    let ysharp: Vec<f64> = y.iter().zip(&gs).map(|(a, b)| a - b).collect();
    let ys = dot(&y, s);
    if !(ys > 0.0) {
        return;
    }
    let cs = mv(curv, s);
    let scs = dot(s, &cs);
    if scs.abs() > 0.0 {
        let size = (dot(s, &ysharp).abs() / scs.abs()).min(1.0);
        curv.iter_mut().for_each(|c| *c *= size);
    }
    let cs = mv(curv, s);
    let r: Vec<f64> = ysharp.iter().zip(&cs).map(|(a, b)| a - b).collect();
    let rs = dot(&r, s);
    for i in 0..n {
        for k in 0..n {
            curv[i * n + k] += (r[i] * y[k] + y[i] * r[k]) / ys - rs * y[i] * y[k] / (ys * ys);
        }
    }
}

/// The starting guesses: (depth of the pike at GHJF as a fraction of the way from H_min to
/// H_ip, when the shoulder starts to open as a fraction of t_g). The first is the baseline's
/// first start (hip 5° above the limit, at least 40°); the others are a deep pike with a late
/// shoulder, a shallow pike and one in between.
const STARTS: [(Option<f64>, f64); 4] = [
    (None, 0.0),
    (Some(0.0), 1.0),
    (Some(0.5), 0.0),
    (Some(0.25), 0.5),
];

/// `u² (3 - 2 u)` on [0, 1]: a smooth step.
fn smooth_step(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// The guess of start `k`: S and H as smooth steps through the GHJF posture.
fn start_guess(pb: &PressProblem, share: f64, k: usize) -> impl Fn(f64) -> (f64, f64) {
    let (s0, h0, hmin, total) = (pb.ip_shoulder_rad, pb.ip_hip_rad, pb.hip_min_rad, pb.time_s);
    let (depth, shoulder_delay) = STARTS[k % STARTS.len()];
    let hg = match depth {
        None => (hmin + 5f64.to_radians()).max(40f64.to_radians()),
        Some(f) => hmin + f * (h0 - hmin),
    }
    .clamp(hmin, h0);
    move |t: f64| {
        let u = t / total;
        let start = shoulder_delay * share;
        let s = s0 + (PI - s0) * smooth_step((u - start) / (1.0 - start));
        let h = if u <= share {
            h0 + (hg - h0) * smooth_step(u / share)
        } else {
            hg + (PI - hg) * smooth_step((u - share) / (1.0 - share))
        };
        (s, h)
    }
}

/// Solves one start at one share.
fn solve_start(
    pb: &PressProblem,
    tr: &Transcribed,
    planche: f64,
    share: f64,
    k: usize,
) -> Option<Outcome> {
    let p0 = tr.unknowns_of(start_guess(pb, share, k));
    if !tr.feasible(&p0) {
        return None;
    }
    if pb.objective == Objective::Effort {
        return solve_objective(pb, tr, planche, p0);
    }
    let eff = solve_effort(tr, &pb.model, planche, p0, &pb.solver)?;
    let mut out = solve_objective(pb, tr, planche, eff.p)?;
    out.iterations += eff.iterations;
    Some(out)
}

/// The objective's own solve from the feasible `p`.
fn solve_objective(
    pb: &PressProblem,
    tr: &Transcribed,
    planche: f64,
    p: Vec<f64>,
) -> Option<Outcome> {
    match &pb.objective {
        Objective::Effort => solve_effort(tr, &pb.model, planche, p, &pb.solver),
        o => solve_minimax(tr, &pb.model, planche, o, p, &pb.solver),
    }
}

/// The objective's solve on `tr` from a motion (S and H of t, e.g. an optimum on another
/// transcription): sampled at the control points (`Transcribed::unknowns_of`, which keeps
/// them feasible).
fn solve_from_motion(
    pb: &PressProblem,
    tr: &Transcribed,
    planche: f64,
    motion: impl Fn(f64) -> (f64, f64),
) -> Option<Outcome> {
    let start = tr.unknowns_of(motion);
    if !tr.feasible(&start) {
        return None;
    }
    solve_objective(pb, tr, planche, start)
}

/// S and H of t of the spline motion with unknowns `p` on `tr`.
fn motion_of<'a>(tr: &'a Transcribed, p: &[f64]) -> impl Fn(f64) -> (f64, f64) + 'a {
    let [s, h] = tr.controls(p);
    move |t| (tr.knots.eval(&s, t)[0], tr.knots.eval(&h, t)[0])
}

/// The tolerance of the refinement's solve (on its predicted decrease, relative; the press
/// itself is solved to `SolverOptions::tolerance`): its optimum only measures the
/// transcription's error, which matters from 0.1 % up (`REFINEMENT_TOLERANCE` is 0.5 %), and
/// a solve stopped here is within about 1e-6 of its optimum.
pub const REFINEMENT_SOLVE_TOLERANCE: f64 = 1e-7;

/// The optimum on twice the spans, from the one found: the transcription's error is about
/// their difference.
fn refined(
    pb: &PressProblem,
    planche: f64,
    share: f64,
    sol: &ShareSolution,
) -> Result<Refinement, OptimizeError> {
    let spans = 2 * pb.transcription.spans;
    let fine = Transcribed::new(pb, share, spans)?;
    let mut loose = pb.clone();
    loose.solver.tolerance = loose.solver.tolerance.max(REFINEMENT_SOLVE_TOLERANCE);
    loose.solver.minimax_qp = MinimaxQp::InteriorPoint;
    let out = solve_from_motion(&loose, &fine, planche, motion_of(&sol.tr, &sol.best.p))
        .ok_or(OptimizeError::NoStart)?;
    Ok(Refinement {
        spans,
        value: out.value,
        converged: out.converged,
    })
}

/// The best of several starts at one share, with how the starts agreed.
struct ShareSolution {
    tr: Transcribed,
    best: Outcome,
    starts: usize,
    converged_starts: usize,
    spread: f64,
    differing_starts: Vec<usize>,
}

/// Two optima are the same when their objectives agree within this, relative.
pub const STARTS_AGREE: f64 = 1e-4;

/// The default transcription is meant to be within this of the refined one, relative
/// (`Refinement::relative_change`); the command line warns beyond it.
pub const REFINEMENT_TOLERANCE: f64 = 5e-3;

/// The spans of the continuation's coarse level: half the spans, but not below this (fewer
/// spans give coarse optima in different basins, see `solve_share`).
const COARSE_SPANS: usize = 24;

/// The continuation's coarse level for `spans`.
fn coarse_spans(spans: usize) -> usize {
    (spans / 2).max(COARSE_SPANS).min(spans)
}

/// The optimum at one share by continuation from a coarse transcription: every start is
/// solved on half the spans (at least `COARSE_SPANS`: cheap, and where the starts' optima
/// have merged), the distinct coarse optima are carried to the full spans (sampled at the
/// control points) and solved there, and the best is kept. Starts whose optimum differs
/// from the best by more than `STARTS_AGREE` are named.
fn solve_share(
    pb: &PressProblem,
    planche: f64,
    share: f64,
    starts: usize,
) -> Result<ShareSolution, OptimizeError> {
    let spans = pb.transcription.spans;
    let tr = Transcribed::new(pb, share, spans)?;
    if let Some(m) = &pb.warm_start {
        let joints = |t: f64| {
            let j = m.joints(t * m.duration_s() / pb.time_s);
            (j.shoulder[0], j.hip[0])
        };
        let best = solve_from_motion(pb, &tr, planche, joints).ok_or(OptimizeError::NoStart)?;
        return Ok(ShareSolution {
            tr,
            converged_starts: usize::from(best.converged),
            best,
            starts: 1,
            spread: 0.0,
            differing_starts: vec![],
        });
    }
    let coarse = if coarse_spans(spans) < spans {
        Some(Transcribed::new(pb, share, coarse_spans(spans))?)
    } else {
        None
    };
    let first = coarse.as_ref().unwrap_or(&tr);
    let seeds: Vec<(usize, Outcome)> = (0..starts)
        .into_par_iter()
        .filter_map(|k| Some((k, solve_start(pb, first, planche, share, k)?)))
        .collect();
    let agree = |a: f64, b: f64| (a - b).abs() <= STARTS_AGREE * a.abs().max(b.abs());
    // The distinct coarse optima (indices into seeds): each seed's, unless an earlier one
    // agrees with it; and for each seed, the distinct one it agrees with.
    let mut distinct: Vec<usize> = Vec::new();
    let mut same_as: Vec<usize> = Vec::with_capacity(seeds.len());
    for (i, (_, o)) in seeds.iter().enumerate() {
        match distinct
            .iter()
            .position(|&j| agree(seeds[j].1.value, o.value))
        {
            Some(d) => same_as.push(d),
            None => {
                same_as.push(distinct.len());
                distinct.push(i);
            }
        }
    }
    let finals: Vec<Option<Outcome>> = match &coarse {
        None => distinct.iter().map(|&i| Some(seeds[i].1.clone())).collect(),
        Some(c) => distinct
            .par_iter()
            .map(|&i| solve_from_motion(pb, &tr, planche, motion_of(c, &seeds[i].1.p)))
            .collect(),
    };
    // Each start's final outcome: that of the distinct optimum its coarse one agreed with.
    let per_start: Vec<(usize, &Outcome)> = seeds
        .iter()
        .zip(&same_as)
        .filter_map(|((k, _), &d)| Some((*k, finals[d].as_ref()?)))
        .collect();
    let converged: Vec<f64> = per_start
        .iter()
        .filter(|s| s.1.converged)
        .map(|s| s.1.value)
        .collect();
    let spread = converged.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - converged.iter().copied().fold(f64::INFINITY, f64::min);
    // The best converged outcome, or the best of all when none converged.
    let best = finals
        .iter()
        .flatten()
        .filter(|o| o.converged || converged.is_empty())
        .min_by(|a, b| a.value.total_cmp(&b.value))
        .cloned()
        .ok_or(OptimizeError::NoStart)?;
    let differing_starts = per_start
        .iter()
        .filter(|s| !agree(s.1.value, best.value))
        .map(|s| s.0)
        .collect();
    Ok(ShareSolution {
        tr,
        best,
        starts,
        converged_starts: converged.len(),
        spread: if converged.is_empty() { 0.0 } else { spread },
        differing_starts,
    })
}

/// The share of a `Free` GHJF: a scan of `FREE_SHARE_SCAN` shares on the continuation's
/// coarse level, then golden-section search on the bracket around the best to
/// `FREE_SHARE_TOLERANCE`; the share of least value among all those solved (the coarse
/// optimum is not smooth in the share: the knots move with GHJF). The scan's shares are
/// solved from one start each (cold, so that no basin is carried across the scan); the
/// golden section's from the optimum of the nearest share solved so far, its time warped
/// onto the new share (`warped_motion`), and from the start where that does not converge:
/// shares that close have neighbouring optima, so a warm start needs a few iterations where
/// a start needs tens, and lands in the basin of its neighbour. Returns the share and its
/// coarse optimum.
fn free_share(pb: &PressProblem, planche: f64) -> Result<(f64, f64), OptimizeError> {
    let mut coarse = pb.clone();
    coarse.transcription.spans = coarse_spans(pb.transcription.spans);
    let mut solved: Vec<(f64, Transcribed, Outcome)> = Vec::new();
    let mut value = |s: f64, warm_start: bool| {
        let nearest = solved
            .iter()
            .min_by(|a, b| (a.0 - s).abs().total_cmp(&(b.0 - s).abs()));
        let warm = nearest.filter(|_| warm_start).and_then(|(from, tr, o)| {
            let here = Transcribed::new(&coarse, s, coarse.transcription.spans).ok()?;
            let motion = warped_motion(tr, &o.p, *from, s, pb.time_s);
            let out = solve_from_motion(&coarse, &here, planche, motion)?;
            out.converged.then_some((here, out))
        });
        let Some((tr, out)) = warm.or_else(|| {
            let cold = solve_share(&coarse, planche, s, 1).ok()?;
            Some((cold.tr, cold.best))
        }) else {
            return f64::INFINITY;
        };
        let v = out.value;
        solved.push((s, tr, out));
        v
    };
    let (lo, hi) = FREE_SHARE_RANGE;
    let grid: Vec<f64> = (0..FREE_SHARE_SCAN)
        .map(|k| lo + (hi - lo) * k as f64 / (FREE_SHARE_SCAN - 1) as f64)
        .collect();
    let values: Vec<f64> = grid.iter().map(|&s| value(s, false)).collect();
    let k = (0..grid.len())
        .min_by(|&a, &b| values[a].total_cmp(&values[b]))
        .unwrap_or(0);
    if !values[k].is_finite() {
        return Err(OptimizeError::NoStart);
    }
    let (a, b) = (grid[k.saturating_sub(1)], grid[(k + 1).min(grid.len() - 1)]);
    golden_section_search(|s| value(s, true), a, b, FREE_SHARE_TOLERANCE);
    solved
        .iter()
        .min_by(|a, b| a.2.value.total_cmp(&b.2.value))
        .map(|x| (x.0, x.2.value))
        .ok_or(OptimizeError::NoStart)
}

/// The motion with unknowns `p` on `tr`, solved at GHJF share `from`, on the clock of share
/// `to`: each phase (IP to GHJF, GHJF to the handstand) stretched linearly, so that the
/// deepest pike and the rest at both ends stay where the new share wants them.
fn warped_motion<'a>(
    tr: &'a Transcribed,
    p: &[f64],
    from: f64,
    to: f64,
    total_s: f64,
) -> impl Fn(f64) -> (f64, f64) + 'a {
    let motion = motion_of(tr, p);
    move |t| {
        let u = t / total_s;
        let source = if u <= to {
            u * from / to
        } else {
            from + (u - to) * (1.0 - from) / (1.0 - to)
        };
        motion(source * total_s)
    }
}

/// Shares scanned by the `Free` search.
pub const FREE_SHARE_SCAN: usize = 10;
/// Width of the final bracket of the `Free` search.
pub const FREE_SHARE_TOLERANCE: f64 = 0.005;

/// How the solver did.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverReport {
    /// The best start converged (its predicted decrease fell below the tolerance).
    pub converged: bool,
    /// SQP iterations of the best start (effort then minimax, for a minimax objective).
    pub iterations: usize,
    pub starts: usize,
    pub converged_starts: usize,
    /// Worst minus best objective value over the converged starts (0 with one).
    pub spread: f64,
    /// For a minimax objective, the KKT residual of the epigraph problem at the optimum
    /// (`solve_minimax`): the largest component of the Lagrangian's gradient, and of the
    /// multipliers' sum against 1.
    pub kkt_residual: Option<f64>,
    /// The starts whose optimum differs from the best by more than `STARTS_AGREE`
    /// (relative): other local optima.
    pub differing_starts: Vec<usize>,
    /// The optimum on twice the spans, when `SolverOptions::refine` asked for it.
    pub refinement: Option<Refinement>,
}

/// The same problem solved on a finer transcription: how far the answer is from the
/// continuous problem's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refinement {
    pub spans: usize,
    /// The objective's value there.
    pub value: f64,
    pub converged: bool,
}

impl Refinement {
    /// `|value at the spans used - refined value| / |refined value|`.
    pub fn relative_change(&self, value: f64) -> f64 {
        (value - self.value).abs() / self.value.abs().max(f64::MIN_POSITIVE)
    }
}

/// The optimal motion: S(t) and H(t) as splines, with exact derivatives at any time.
#[derive(Clone, Debug, PartialEq)]
pub struct PressMotion {
    knots: Knots,
    shoulder: Vec<f64>,
    hip: Vec<f64>,
}

impl PressMotion {
    pub fn duration_s(&self) -> f64 {
        self.knots.end()
    }

    /// S and H with their rates and accelerations at `t` (clamped to [0, T]).
    pub fn joints(&self, t: f64) -> JointMotion {
        JointMotion {
            shoulder: self.knots.eval(&self.shoulder, t),
            hip: self.knots.eval(&self.hip, t),
        }
    }

    /// The balanced chain at `t`; None where the CM is on the wrist (no balance angle).
    pub fn state(&self, model: &BodyModel, t: f64) -> Option<PressState> {
        PressState::of(model, &self.joints(t))
    }
}

/// The result of `optimize`.
#[derive(Clone, Debug, PartialEq)]
pub struct OptimalPress {
    pub model: BodyModel,
    pub motion: PressMotion,
    pub objective: Objective,
    /// The minimized value: J (s) for `Effort`; the largest value / |T_planche| plus
    /// `MINIMAX_EFFORT_WEIGHT` J for the minimax objectives.
    pub objective_value: f64,
    /// J of the optimal motion, s (the objective for `Effort`).
    pub effort: f64,
    /// The GHJF share used (the one found, for `Free`) and its time from IP, s.
    pub ghjf_share: f64,
    pub ghjf_time_s: f64,
    pub solver: SolverReport,
}

/// Checks the problem, then solves it (see the module documentation).
pub fn optimize(pb: &PressProblem) -> Result<OptimalPress, OptimizeError> {
    check(pb)?;
    let planche = planche_torque_nm(&pb.model);
    let share = match pb.ghjf_share {
        GhjfShare::Fixed(s) => s,
        GhjfShare::Free => free_share(pb, planche)?.0,
    };
    let sol = solve_share(pb, planche, share, pb.solver.starts)?;
    let refinement = if pb.solver.refine {
        Some(refined(pb, planche, share, &sol)?)
    } else {
        None
    };
    let [shoulder, hip] = sol.tr.controls(&sol.best.p);
    let effort = effort(&sol.tr, &pb.model, planche, &sol.best.p).ok_or(OptimizeError::NoStart)?;
    Ok(OptimalPress {
        model: pb.model,
        motion: PressMotion {
            knots: sol.tr.knots.clone(),
            shoulder,
            hip,
        },
        objective: pb.objective.clone(),
        objective_value: match pb.objective {
            Objective::Effort => effort,
            _ => sol.best.value,
        },
        effort,
        ghjf_share: share,
        ghjf_time_s: share * pb.time_s,
        solver: SolverReport {
            converged: sol.best.converged,
            iterations: sol.best.iterations,
            starts: sol.starts,
            converged_starts: sol.converged_starts,
            spread: sol.spread,
            kkt_residual: sol.best.kkt_residual,
            differing_starts: sol.differing_starts,
            refinement,
        },
    })
}

fn check(pb: &PressProblem) -> Result<(), OptimizeError> {
    if !(pb.time_s.is_finite() && pb.time_s > 0.0) {
        return Err(OptimizeError::NotPositive {
            what: "the press time",
            value: pb.time_s,
        });
    }
    for (what, v) in [
        ("the shoulder angle at IP", pb.ip_shoulder_rad),
        ("the hip angle at IP", pb.ip_hip_rad),
        ("the smallest hip angle", pb.hip_min_rad),
    ] {
        if !v.is_finite() {
            return Err(OptimizeError::NotFinite { what });
        }
    }
    if let GhjfShare::Fixed(share) = pb.ghjf_share {
        if !(share > 0.0 && share < 1.0) {
            return Err(OptimizeError::ShareOutside { share });
        }
    }
    if pb.solver.starts == 0 {
        return Err(OptimizeError::NotPositive {
            what: "the number of starts",
            value: 0.0,
        });
    }
    if !(pb.hip_min_rad > 0.0 && pb.hip_min_rad <= PI) {
        return Err(OptimizeError::HipMinOutside {
            hip_min_rad: pb.hip_min_rad,
        });
    }
    if pb.ip_hip_rad > PI {
        return Err(OptimizeError::IpHipBeyondStraight {
            ip_hip_rad: pb.ip_hip_rad,
        });
    }
    if pb.hip_min_rad > pb.ip_hip_rad {
        return Err(OptimizeError::HipMinAboveIp {
            hip_min_rad: pb.hip_min_rad,
            ip_hip_rad: pb.ip_hip_rad,
        });
    }
    if pb.ip_shoulder_rad > PI {
        return Err(OptimizeError::IpShoulderBeyondHandstand {
            ip_shoulder_rad: pb.ip_shoulder_rad,
        });
    }
    let arms_up = balance_wrist_angle(&pb.model, pb.ip_shoulder_rad, pb.ip_hip_rad)
        .is_some_and(|t| t.sin() > 0.0);
    if !arms_up {
        return Err(OptimizeError::IpNotBalanceable {
            ip_shoulder_rad: pb.ip_shoulder_rad,
            ip_hip_rad: pb.ip_hip_rad,
        });
    }
    if pb.transcription.spans < MIN_SPANS {
        return Err(OptimizeError::TranscriptionTooSmall {
            spans: pb.transcription.spans,
        });
    }
    Ok(())
}

impl OptimalPress {
    /// The motion sampled at the rate nearest `rate_hz` that divides [0, T] evenly (so the
    /// first sample is IP and the last the handstand): the postures, and their exact
    /// kinematics.
    pub fn sample(&self, rate_hz: f64) -> Result<(Trial, Kinematics), OptimizeError> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(OptimizeError::NotPositive {
                what: "the sample rate",
                value: rate_hz,
            });
        }
        let total = self.motion.duration_s();
        let frames = ((total * rate_hz).round() as usize).max(2) + 1;
        let mut trial = Trial {
            time_s: Vec::with_capacity(frames),
            postures: Vec::with_capacity(frames),
        };
        let mut kin = Kinematics::default();
        for k in 0..frames {
            let t = total * k as f64 / (frames - 1) as f64;
            let s = self
                .motion
                .state(&self.model, t)
                .ok_or(OptimizeError::NoStart)?;
            trial.time_s.push(t);
            trial.postures.push(s.posture);
            for i in 0..3 {
                kin.theta_rad[i].push(s.theta_rad[i]);
                kin.omega_rad_s[i].push(s.omega_rad_s[i]);
                kin.alpha_rad_s2[i].push(s.alpha_rad_s2[i]);
                kin.com[i].push(s.links[i].com);
                kin.com_accel[i].push(s.links[i].com_accel);
            }
        }
        Ok((trial, kin))
    }

    /// The optimal press analysed as `analysis::analyze` analyses a film, with the motion's
    /// exact derivatives (`analysis::analyze_exact`) and its phases at IP (0), GHJF and the
    /// handstand (T). `subject` must be the one whose body the press was optimized for
    /// (its link lengths are taken from the press).
    pub fn analyze(&self, subject: &Subject, rate_hz: f64) -> Result<Analysis, OptimizeError> {
        let (trial, kin) = self.sample(rate_hz)?;
        let mut subject = subject.clone();
        for (o, l) in subject.overrides.iter_mut().zip(self.model.links) {
            o.length_m = Some(l.length_m);
        }
        let phases = PhaseOptions {
            ip_time_s: Some(0.0),
            ghjf_time_s: Some(self.ghjf_time_s),
            fp_time_s: Some(self.motion.duration_s()),
            ..Default::default()
        };
        let a = analyze_exact(&trial, &kin, &subject, phases).map_err(OptimizeError::Analysis)?;
        if a.model != self.model {
            return Err(OptimizeError::SubjectMismatch);
        }
        Ok(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segments::dempster;

    fn model() -> BodyModel {
        Subject::new(65.0, dempster())
            .body_model([0.60, 0.55, 0.90])
            .unwrap()
    }

    fn problem() -> PressProblem {
        PressProblem::new(
            model(),
            5.5,
            (10f64.to_radians(), 90f64.to_radians()),
            35f64.to_radians(),
            GhjfShare::Fixed(0.35),
        )
    }

    #[test]
    fn the_cm_acceleration_levers_are_the_kinematics() {
        // Any rates, any accelerations (not only balanced ones): the closed form equals the
        // mass-weighted CM accelerations of the links' own motions, to rounding.
        let m = model();
        for (s, h, omega, alpha) in [
            (0.3, 1.4, [0.7, -1.2, 2.5], [3.0, -0.4, 1.1]),
            (2.2, 0.8, [-2.0, 0.3, -0.9], [-1.5, 2.2, -3.3]),
        ] {
            let pose = balanced_pose(&m, s, h).unwrap();
            let links = pose.chain.motion(&m, omega, alpha);
            let kinematics = (0..3)
                .map(|i| m.links[i].mass_kg * links[i].com_accel.x)
                .sum::<f64>()
                / m.total_mass_kg();
            let closed = cm_accel_x(&pose, omega, alpha);
            assert!(
                (closed - kinematics).abs() < 1e-12,
                "{closed} vs {kinematics}"
            );
            assert!(kinematics.abs() > 0.1, "a case that tests something");
        }
    }

    #[test]
    fn balance_holds_and_theta1_rates_are_its_derivatives() {
        // A motion of S and H; theta1 from Equation 2 at t ± h differentiated numerically
        // must equal the state's omega1 and alpha1, and the CM stays over the wrist.
        let m = model();
        let path = |t: f64| {
            (
                0.3 + 0.8 * t + 0.2 * t * t,
                1.4 - 0.5 * t + 0.3 * (2.0 * t).sin(),
            )
        };
        let rates = |t: f64| {
            [
                0.8 + 0.4 * t,
                0.4,
                -0.5 + 0.6 * (2.0 * t).cos(),
                -1.2 * (2.0 * t).sin(),
            ]
        };
        for t in [0.2, 0.9, 1.6] {
            let (s, h) = path(t);
            let st = press_state(&m, &balanced_pose(&m, s, h).unwrap(), rates(t));
            let th1 = |t: f64| balanced_pose(&m, path(t).0, path(t).1).unwrap().theta[0];
            let dt = 1e-4;
            let w = (th1(t + dt) - th1(t - dt)) / (2.0 * dt);
            let a = (th1(t + dt) - 2.0 * th1(t) + th1(t - dt)) / (dt * dt);
            assert!(
                (st.omega_rad_s[0] - w).abs() < 1e-7,
                "{} vs {w}",
                st.omega_rad_s[0]
            );
            assert!(
                (st.alpha_rad_s2[0] - a).abs() < 1e-5,
                "{} vs {a}",
                st.alpha_rad_s2[0]
            );
            assert!(center_of_mass(&m, &st.posture).x.abs() < 1e-12);
            // The CM's acceleration of the links' own motions: balance holds at every
            // instant, so it is zero (the levers of `cm_accel_x` are the kinematics').
            let cm_accel = (0..3)
                .map(|i| m.links[i].mass_kg * st.links[i].com_accel.x)
                .sum::<f64>()
                / m.total_mass_kg();
            assert!(cm_accel.abs() < 1e-10, "{cm_accel}");
        }
    }

    #[test]
    fn torque_jacobian_matches_differences() {
        let m = model();
        let u: Local = [1.2, 0.9, -0.4, 0.8, -0.3, 0.7];
        let (tau, jac) = torque_jacobian(&m, &u).unwrap();
        assert_eq!(tau, torques(&m, &u).unwrap());
        for col in 0..6 {
            let h = 1e-6;
            let (mut a, mut b) = (u, u);
            a[col] += h;
            b[col] -= h;
            let (ta, tb) = (torques(&m, &a).unwrap(), torques(&m, &b).unwrap());
            for j in 0..3 {
                let fd = (ta[j] - tb[j]) / (2.0 * h);
                assert!(
                    (fd - jac[j][col]).abs() < 1e-5 * (1.0 + fd.abs()),
                    "col {col} joint {j}: {fd} vs {}",
                    jac[j][col]
                );
            }
        }
    }

    #[test]
    fn utilisation_terms_have_their_derivatives() {
        // Capacities that depend on angle and velocity: the chain rule through the torques
        // and through the capacities must match differences of the values.
        use crate::strength::{AngleCurve, Capacity, HillVelocity, JointCapacity};
        let c = |nm: f64| Capacity {
            isometric_nm: nm,
            angle: Some(AngleCurve {
                angle_rad: vec![0.0, 3.0],
                factor: vec![0.6, 1.1],
            }),
            velocity: Some(HillVelocity {
                max_velocity_rad_s: 12.0,
                curvature: 0.25,
                eccentric_plateau: 1.4,
            }),
        };
        let j = |a: f64, b: f64| JointCapacity {
            flexion: c(a),
            extension: c(b),
        };
        let o = Objective::Utilisation(Box::new(Capacities {
            shoulder: j(180.0, 250.0),
            hip: j(300.0, 350.0),
        }));
        let m = model();
        let planche = planche_torque_nm(&m);
        let u: Local = [1.2, 0.9, -0.4, 0.8, -0.3, 0.7];
        let terms = |u: &Local| {
            let (tau, jac) = torque_jacobian(&m, u).unwrap();
            o.minimax_terms(u, &tau, &jac, planche)
        };
        let at = terms(&u);
        assert_eq!(at.len(), 4);
        for col in 0..6 {
            let h = 1e-6;
            let (mut a, mut b) = (u, u);
            a[col] += h;
            b[col] -= h;
            let (ta, tb) = (terms(&a), terms(&b));
            for k in 0..4 {
                let fd = (ta[k].0 - tb[k].0) / (2.0 * h);
                assert!(
                    (fd - at[k].1[col]).abs() < 1e-5 * (1.0 + fd.abs()),
                    "term {k} col {col}: {fd} vs {}",
                    at[k].1[col]
                );
            }
        }
    }

    #[test]
    fn starts_meet_every_row_and_the_limit_is_on_h_at_ghjf() {
        let pb = problem();
        let tr = Transcribed::new(&pb, 0.35, 20).unwrap();
        for k in 0..STARTS.len() {
            assert!(
                tr.feasible(&tr.unknowns_of(start_guess(&pb, 0.35, k))),
                "start {k}"
            );
        }
        // 20 spans + 7 control points per spline, 3 fixed at each end, one tied; every
        // unknown is used.
        assert_eq!(tr.unknowns, 2 * (27 - 6) - 1);
        let mut used = vec![false; tr.unknowns];
        for slot in tr.slots.iter().flatten() {
            slot.affine().1.iter().for_each(|&(u, _)| used[u] = true);
        }
        assert!(used.iter().all(|&u| u));
        // A row per pair of neighbouring control points but between two fixed ones: 26 - 4
        // for S; 28 - 4 for H split at GHJF (two more points), less the pair on either side
        // of H(t_g), zero since the tie makes H'(t_g) zero; then the limit.
        assert_eq!(tr.rows.len(), 22 + 22 + 1);
        // H'(t_g) = 0 whatever the unknowns: one hip point is tied to the others.
        let any: Vec<f64> = (0..tr.unknowns)
            .map(|k| ((k * 37) % 11) as f64 * 0.1)
            .collect();
        let rate = tr.knots.eval(&tr.controls(&any)[1], tr.t_g)[1];
        assert!(rate.abs() < 1e-12, "{rate}");
        assert_eq!(
            tr.slots[1]
                .iter()
                .filter(|s| matches!(s, Slot::Tied { .. }))
                .count(),
            1
        );
        // The limit's row is H(t_g) >= H_min, whatever the unknowns.
        let limit = tr.rows.last().unwrap();
        for k in 0..STARTS.len() {
            let p = tr.unknowns_of(start_guess(&pb, 0.35, k));
            let h = tr.knots.eval(&tr.controls(&p)[1], tr.t_g)[0];
            assert!(
                (limit.dot(&p) - limit.bound - (pb.hip_min_rad - h)).abs() < 1e-12,
                "start {k}"
            );
        }
    }

    #[test]
    fn the_docstring_case_is_solved_and_feasible_everywhere() {
        let mut pb = problem();
        pb.solver.refine = true;
        let r = optimize(&pb).unwrap();
        assert!(r.solver.converged, "{:?}", r.solver);
        // The baseline (CasADi + Ipopt, constraints at 201 instants) gives J = 0.37145 at 48
        // spans, about the continuous optimum (tests/optimal_press_baseline.rs checks the
        // fixture): the default transcription is within 0.5 % of it, above it (the convex
        // hull's constraints are sufficient, so a little conservative), and within 0.5 % of
        // the optimum on twice the spans.
        assert!(
            r.effort > 0.37145 && r.effort < 0.37145 * 1.005,
            "{}",
            r.effort
        );
        let f = r.solver.refinement.unwrap();
        assert_eq!(f.spans, 2 * Transcription::default().spans);
        assert!(f.converged && f.value < r.effort, "{f:?}");
        assert!(f.relative_change(r.effort) < REFINEMENT_TOLERANCE, "{f:?}");
        // Every start reaches the same optimum.
        assert!(r.solver.differing_starts.is_empty(), "{:?}", r.solver);
        assert!(r.solver.spread < STARTS_AGREE * r.effort, "{:?}", r.solver);
        assert_eq!(r.solver.converged_starts, 4);
        assert_eq!(r.objective_value, r.effort);
        let hmin = pb.hip_min_rad;
        for k in 0..=5500 {
            let t = k as f64 * 1e-3;
            let j = r.motion.joints(t);
            assert!(
                j.shoulder[1] >= -1e-12 && j.shoulder[0] <= PI + 1e-12,
                "t {t}"
            );
            assert!(j.hip[0] >= hmin - 1e-12 && j.hip[0] <= PI + 1e-12, "t {t}");
            let sign = if t <= r.ghjf_time_s { -1.0 } else { 1.0 };
            assert!(sign * j.hip[1] >= -1e-12, "t {t}: H' {}", j.hip[1]);
        }
        let (a, b) = (r.motion.joints(0.0), r.motion.joints(5.5));
        assert_eq!(
            (a.shoulder[0], a.hip[0]),
            (pb.ip_shoulder_rad, pb.ip_hip_rad)
        );
        assert!((b.shoulder[0] - PI).abs() < 1e-14 && (b.hip[0] - PI).abs() < 1e-14);
        assert!(a.shoulder[1].abs() + a.shoulder[2].abs() + b.hip[1].abs() + b.hip[2].abs() < 1e-9);
    }

    #[test]
    fn a_warped_motion_moves_ghjf_and_keeps_the_ends() {
        let mut pb = problem();
        pb.transcription.spans = COARSE_SPANS;
        let planche = planche_torque_nm(&pb.model);
        let sol = solve_share(&pb, planche, 0.35, 1).unwrap();
        let motion = motion_of(&sol.tr, &sol.best.p);
        let warped = warped_motion(&sol.tr, &sol.best.p, 0.35, 0.5, pb.time_s);
        // (target share of T, source share): the ends, GHJF, and a point in each phase.
        for (to, from) in [
            (0.0, 0.0),
            (0.25, 0.175),
            (0.5, 0.35),
            (0.75, 0.675),
            (1.0, 1.0),
        ] {
            let (a, b) = (warped(to * pb.time_s), motion(from * pb.time_s));
            assert!(
                (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                "{to}: {a:?} {b:?}"
            );
        }
    }

    #[test]
    fn the_free_share_is_the_best_share_solved() {
        // No share of the scan, solved from a start, does better than the share found.
        let mut pb = problem();
        pb.ghjf_share = GhjfShare::Free;
        pb.transcription.spans = COARSE_SPANS;
        let planche = planche_torque_nm(&pb.model);
        let (share, value) = free_share(&pb, planche).unwrap();
        assert!(
            share > FREE_SHARE_RANGE.0 && share < FREE_SHARE_RANGE.1,
            "{share}"
        );
        let (lo, hi) = FREE_SHARE_RANGE;
        for k in 0..FREE_SHARE_SCAN {
            let s = lo + (hi - lo) * k as f64 / (FREE_SHARE_SCAN - 1) as f64;
            let cold = solve_share(&pb, planche, s, 1).unwrap().best.value;
            assert!(
                value <= cold + 1e-12,
                "share {s}: {cold} < {value} at {share}"
            );
        }
    }

    #[test]
    fn a_warm_start_solves_from_the_motion_given() {
        // From the problem's own optimum: the same optimum in a few iterations, one start.
        // From it with a deeper limit allowed: no worse (the motion still meets the limit).
        let pb = problem();
        let cold = optimize(&pb).unwrap();
        let mut warm = pb.clone();
        warm.warm_start = Some(cold.motion.clone());
        let again = optimize(&warm).unwrap();
        assert_eq!((again.solver.starts, again.solver.converged_starts), (1, 1));
        assert!(
            (again.effort - cold.effort).abs() < 1e-6 * cold.effort,
            "{} vs {}",
            again.effort,
            cold.effort
        );
        assert!(again.solver.iterations < cold.solver.iterations);
        warm.hip_min_rad = 25f64.to_radians();
        let deeper = optimize(&warm).unwrap();
        assert!(deeper.solver.converged && deeper.effort <= cold.effort + 1e-9);
    }

    #[test]
    fn impossible_problems_say_why() {
        let mut pb = problem();
        pb.hip_min_rad = 100f64.to_radians();
        let e = optimize(&pb).unwrap_err();
        assert_eq!(e.to_string(), "no press is possible: the smallest hip angle allowed (100.0°) is above the hip angle at IP (90.0°), but the hip may only close until GHJF");
        pb = problem();
        pb.time_s = 0.0;
        assert_eq!(
            optimize(&pb).unwrap_err(),
            OptimizeError::NotPositive {
                what: "the press time",
                value: 0.0
            }
        );
        pb = problem();
        pb.ghjf_share = GhjfShare::Fixed(1.0);
        assert_eq!(
            optimize(&pb).unwrap_err(),
            OptimizeError::ShareOutside { share: 1.0 }
        );
        pb = problem();
        pb.ip_hip_rad = 190f64.to_radians();
        assert!(matches!(
            optimize(&pb).unwrap_err(),
            OptimizeError::IpHipBeyondStraight { .. }
        ));
        pb = problem();
        pb.transcription.spans = 3;
        assert_eq!(
            optimize(&pb).unwrap_err(),
            OptimizeError::TranscriptionTooSmall { spans: 3 }
        );
    }
}
