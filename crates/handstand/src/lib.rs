//! # handstand
//!
//! The biomechanical model of the press handstand of Prassas (1988): a planar chain of three
//! rigid links (arms, trunk with head and neck, legs) pinned at the wrist, with conventions
//! as fixed in the project's docs/MODEL.md. The crate does no I/O: build a [`segments::Subject`],
//! give it a [`analysis::Trial`] of postures over time, and read the [`analysis::Analysis`].
//! The mechanics also hold for a chain of any number of links ([`chain`], docs/CHAIN.md): the
//! three-link functions are that chain's with N = 3.
//!
//! ```
//! use handstand::{analysis::*, inverse_dynamics::SHOULDER, posture::Posture, segments::*, vec2::Vec2};
//! // A body turning slowly about the wrist, straight arms and a fixed pike.
//! let time_s: Vec<f64> = (0..64).map(|k| k as f64 / 32.0).collect();
//! let postures = time_s.iter().map(|&t| {
//!     let th1 = 1.6 - 0.3 * (1.0 - (t * 1.5).cos());
//!     Posture::from_angles(Vec2::ZERO, [th1, th1 + 2.0, th1 + 4.0], [0.6, 0.55, 0.9])
//! }).collect();
//! let subject = Subject::new(65.0, dempster());
//! let opts = AnalysisOptions { cutoff: CutoffChoice::None, ..Default::default() };
//! let a = analyze(&Trial { time_s, postures }, &subject, &opts).unwrap();
//! println!("shoulder torque at frame 10: {:.1} N m", a.frames[10].loads[SHOULDER].torque_nm);
//! ```

pub mod analysis;
pub mod apparatus;
pub mod balance;
pub mod center_of_mass;
pub mod chain;
pub mod chain_analysis;
pub mod clock;
pub mod differentiation;
pub mod example_design;
pub mod filter;
pub mod gaps;
pub mod inverse_dynamics;
pub mod kinematics;
pub mod lagrangian;
pub mod optimal_press;
pub mod paper;
pub mod phases;
pub mod plausibility;
pub mod posture;
pub mod profiles;
pub mod segments;
pub mod statistics;
pub mod strength;
pub mod study;
pub mod synthesis;
pub mod uncertainty;
pub mod variation;
pub mod vec2;
