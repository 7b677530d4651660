//! The five SYNTHETIC example presses shipped in `examples/`, modeled on what Prassas (1988)
//! reports of his five gymnasts. No public recording of a press exists: these are generated
//! by the model itself (`handstand make-examples`), never measured.
//!
//! Each press is a plan for the simulator with
//! - Table 2's total time and share before GHJF;
//! - straight arms and flexed hips, from an L-support (IP) through a deep pike (GHJF) to
//!   the handstand (FP), the postures MODEL.md §1 describes;
//! - extra key postures inside each phase whose times are shifted from the even pace, by an
//!   amount that differs between the gymnasts: the trunk and legs speed up and slow down,
//!   the "fluctuations" the paper attributes to less skilled execution;
//! - the CM held a few centimetres behind the wrist before GHJF and in front after;
//! - subject 5 in a semi-straight body (hip barely below 80° at GHJF), with a rapid hip
//!   extension right after GHJF while the shoulders lag, so that the press never reaches
//!   the handstand (the paper's Figure 8);
//!
//! then sampled at 32 frames/s, as the paper's film, with 3 mm of Gaussian digitizing noise
//! on every coordinate from a fixed seed, so that the files are reproducible to the byte.

use handstand::analysis::Trial;
use handstand::profiles::Profile;
use handstand::segments::{dempster, Subject};
use handstand::synthesis::{synthesize, KeyPosture, PressPlan, WristControl};
use handstand::vec2::Vec2;

/// One synthetic gymnast.
pub struct ExampleGymnast {
    pub id: &'static str,
    pub description: &'static str,
    pub mass_kg: f64,
    /// Arms (wrist to shoulder), trunk (shoulder to hip), legs (hip to ankle), m.
    pub lengths_m: [f64; 3],
    pub total_time_s: f64,
    pub pct_ip_to_ghjf: f64,
    /// (shoulder, hip) joint angles in degrees at IP, GHJF and FP.
    pub ip_deg: (f64, f64),
    pub ghjf_deg: (f64, f64),
    pub fp_deg: (f64, f64),
    /// Key postures inside the phases: (fraction of the phase's time, fraction of its angle
    /// change in S, in H). Times off the even pace make the velocity fluctuate.
    pub before_ghjf: &'static [(f64, f64, f64)],
    pub after_ghjf: &'static [(f64, f64, f64)],
    /// Horizontal CM offset from the wrist inside each phase, m (negative: behind).
    pub cm_behind_m: f64,
    pub cm_front_m: f64,
    pub seed: u64,
}

pub const DIGITIZING_NOISE_M: f64 = 0.003;
pub const FRAME_RATE_HZ: f64 = 32.0;
pub const REST_S: f64 = 0.5;

pub const GYMNASTS: [ExampleGymnast; 5] = [
    ExampleGymnast {
        id: "subject1",
        description: "modeled on subject 1 (international competitor): 6 s, 37 % to GHJF",
        mass_kg: 68.0,
        lengths_m: [0.60, 0.53, 0.92],
        total_time_s: 6.0,
        pct_ip_to_ghjf: 37.0,
        ip_deg: (12.0, 88.0),
        ghjf_deg: (140.0, 38.0),
        fp_deg: (178.0, 178.0),
        before_ghjf: &[(0.35, 0.22, 0.20), (0.70, 0.62, 0.60)],
        after_ghjf: &[(0.35, 0.40, 0.22), (0.70, 0.78, 0.55)],
        cm_behind_m: -0.025,
        cm_front_m: 0.02,
        seed: 1,
    },
    ExampleGymnast {
        id: "subject2",
        description: "modeled on subject 2 (college competitor): 5.5 s, 33 % to GHJF",
        mass_kg: 72.0,
        lengths_m: [0.62, 0.55, 0.95],
        total_time_s: 5.5,
        pct_ip_to_ghjf: 33.0,
        ip_deg: (8.0, 95.0),
        ghjf_deg: (135.0, 45.0),
        fp_deg: (177.0, 176.0),
        before_ghjf: &[(0.35, 0.18, 0.22), (0.70, 0.60, 0.55)],
        after_ghjf: &[(0.25, 0.33, 0.15), (0.55, 0.62, 0.38), (0.80, 0.86, 0.62)],
        cm_behind_m: -0.03,
        cm_front_m: 0.025,
        seed: 2,
    },
    ExampleGymnast {
        id: "subject3",
        description: "modeled on subject 3 (acrobat, the best press): 6 s, 35 % to GHJF",
        mass_kg: 60.0,
        lengths_m: [0.57, 0.50, 0.86],
        total_time_s: 6.0,
        pct_ip_to_ghjf: 35.0,
        ip_deg: (15.0, 85.0),
        ghjf_deg: (145.0, 30.0),
        fp_deg: (179.0, 179.0),
        before_ghjf: &[(0.50, 0.40, 0.38)],
        after_ghjf: &[(0.60, 0.66, 0.45)],
        cm_behind_m: -0.015,
        cm_front_m: 0.012,
        seed: 3,
    },
    ExampleGymnast {
        id: "subject4",
        description: "modeled on subject 4 (college competitor, the least smooth of the three the paper plots): 5.3 s, 28 % to GHJF",
        mass_kg: 70.0,
        lengths_m: [0.61, 0.54, 0.93],
        total_time_s: 5.3,
        pct_ip_to_ghjf: 28.0,
        ip_deg: (10.0, 92.0),
        ghjf_deg: (130.0, 48.0),
        fp_deg: (176.0, 177.0),
        before_ghjf: &[(0.30, 0.12, 0.18), (0.60, 0.55, 0.42)],
        after_ghjf: &[(0.20, 0.30, 0.08), (0.45, 0.48, 0.32), (0.75, 0.86, 0.48)],
        cm_behind_m: -0.035,
        cm_front_m: 0.03,
        seed: 4,
    },
    ExampleGymnast {
        id: "subject5",
        description: "modeled on subject 5 (novice, failed press: semi-straight body, rapid badly timed hip extension after GHJF): 3.7 s, 43 % to GHJF",
        mass_kg: 66.0,
        lengths_m: [0.60, 0.54, 0.92],
        total_time_s: 3.7,
        pct_ip_to_ghjf: 43.0,
        ip_deg: (5.0, 100.0),
        ghjf_deg: (118.0, 78.0),
        fp_deg: (138.0, 172.0),
        before_ghjf: &[(0.40, 0.45, 0.40)],
        after_ghjf: &[(0.30, 0.30, 0.80), (0.75, 0.90, 0.97)],
        cm_behind_m: -0.03,
        cm_front_m: 0.04,
        seed: 5,
    },
];

impl ExampleGymnast {
    pub fn subject(&self) -> Subject {
        let mut s = Subject::new(self.mass_kg, dempster());
        for (o, l) in s.overrides.iter_mut().zip(self.lengths_m) {
            o.length_m = Some(l);
        }
        s
    }

    /// The plan of this gymnast's press, at 32 frames/s.
    pub fn plan(&self) -> PressPlan {
        let d = f64::to_radians;
        let t_ghjf = self.total_time_s * self.pct_ip_to_ghjf / 100.0;
        let key = |t: f64, s: f64, h: f64, cm: f64| KeyPosture {
            cm_x_m: cm,
            ..KeyPosture::new(t, d(s), d(h))
        };
        let between =
            |t0: f64, t1: f64, a: (f64, f64), b: (f64, f64), cm: f64, v: &(f64, f64, f64)| {
                key(
                    t0 + v.0 * (t1 - t0),
                    a.0 + v.1 * (b.0 - a.0),
                    a.1 + v.2 * (b.1 - a.1),
                    cm,
                )
            };
        let mut keys = vec![key(0.0, self.ip_deg.0, self.ip_deg.1, 0.0)];
        keys.extend(
            self.before_ghjf
                .iter()
                .map(|v| between(0.0, t_ghjf, self.ip_deg, self.ghjf_deg, self.cm_behind_m, v)),
        );
        let ghjf = keys.len();
        keys.push(key(t_ghjf, self.ghjf_deg.0, self.ghjf_deg.1, 0.0));
        keys.extend(self.after_ghjf.iter().map(|v| {
            between(
                t_ghjf,
                self.total_time_s,
                self.ghjf_deg,
                self.fp_deg,
                self.cm_front_m,
                v,
            )
        }));
        keys.push(key(self.total_time_s, self.fp_deg.0, self.fp_deg.1, 0.005));
        PressPlan {
            keys,
            ghjf,
            profile: Profile::ConstantVelocity { edge_s: 0.4 },
            wrist: WristControl::Balance,
            rest_before_s: REST_S,
            rest_after_s: REST_S,
            sample_rate_hz: FRAME_RATE_HZ,
        }
    }

    /// The digitized press: the exact synthetic coordinates plus noise.
    pub fn trial(&self) -> Result<Trial, String> {
        let model = self
            .subject()
            .body_model(self.lengths_m)
            .map_err(|e| e.to_string())?;
        let mut trial = synthesize(&model, &self.plan())
            .map_err(|e| format!("{}: {e}", self.id))?
            .trial;
        let mut rng = SplitMix64(self.seed);
        for p in &mut trial.postures {
            let mut j = p.joints();
            for v in &mut j {
                *v += Vec2::new(rng.gaussian(), rng.gaussian()) * DIGITIZING_NOISE_M;
            }
            *p = handstand::posture::Posture::from_joints(j);
        }
        Ok(trial)
    }

    pub fn header_comments(&self) -> Vec<String> {
        vec![
            "SYNTHETIC press handstand, not a measurement.".into(),
            format!("Generated by `handstand make-examples` (crates/handstand-cli/src/example_presses.rs), {}.", self.description),
            format!("Model press sampled at {FRAME_RATE_HZ} frames/s plus {} mm Gaussian digitizing noise (seed {}); metres, gymnast facing +x.", DIGITIZING_NOISE_M * 1000.0, self.seed),
        ]
    }

    pub fn subject_toml(&self) -> String {
        let [a, t, l] = self.lengths_m;
        format!(
            "# SYNTHETIC gymnast for examples/{id}.csv ({desc}).\nname = \"{id} (synthetic)\"\nmass_kg = {m:.1}\ntable = \"dempster\"\n\n[arms]\nlength_m = {a:.2}\n\n[trunk]\nlength_m = {t:.2}\n\n[legs]\nlength_m = {l:.2}\n",
            id = self.id,
            desc = self.description,
            m = self.mass_kg
        )
    }
}

/// A small, well-known generator (Steele et al. 2014), so the examples reproduce exactly.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal by the Box-Muller transform.
    fn gaussian(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}
