//! Issue 9, point 4: the bands are calibrated. Presses with known torques are simulated
//! (`synthesis`), digitized with known Gaussian noise, and analysed with the noise model that
//! made them; the 90 % band of the peak shoulder torque must cover the true peak about 90 %
//! of the time. With every source off the bands have zero width; twice the noise gives about
//! twice the width.

use handstand::analysis::{analyze, Analysis, AnalysisOptions, CutoffChoice, Facing, Trial};
use handstand::inverse_dynamics::SHOULDER;
use handstand::posture::Posture;
use handstand::segments::{dempster, Subject};
use handstand::synthesis::{synthesize, PressPlan};
use handstand::uncertainty::{assess, NoiseModel, SplitMix64, UncertaintyOptions};
use handstand::vec2::Vec2;

const LENGTHS_M: [f64; 3] = [0.60, 0.53, 0.92];

fn subject() -> Subject {
    let mut s = Subject::new(68.0, dempster());
    for (o, l) in s.overrides.iter_mut().zip(LENGTHS_M) {
        o.length_m = Some(l);
    }
    s
}

/// Press `i` of a family like the paper's: 4-6 s, 35-40 % to GHJF, the hip at GHJF 30-45°,
/// 32 frames/s.
fn press(i: usize) -> Trial {
    let model = subject().body_model(LENGTHS_M).unwrap();
    let u = |k: usize| (i * 7 + k * 13) % 10;
    let deg = f64::to_radians;
    let mut plan = PressPlan::three_postures(
        (deg(10.0 + u(1) as f64), deg(90.0)),
        (deg(135.0 + u(2) as f64), deg(30.0 + 1.5 * u(3) as f64)),
        (deg(178.0), deg(178.0)),
        4.0 + 0.2 * u(4) as f64,
        0.35 + 0.005 * u(5) as f64,
    );
    plan.sample_rate_hz = 32.0;
    synthesize(&model, &plan).unwrap().trial
}

fn noisy(trial: &Trial, sd_m: f64, seed: u64) -> Trial {
    let mut r = SplitMix64::new(seed);
    let mut out = trial.clone();
    for p in &mut out.postures {
        *p = Posture::from_joints(
            p.joints()
                .map(|j| j + Vec2::new(sd_m * r.normal(), sd_m * r.normal())),
        );
    }
    out
}

fn options() -> AnalysisOptions {
    AnalysisOptions {
        cutoff: CutoffChoice::Hz(2.0),
        facing: Facing::PositiveX,
        ..Default::default()
    }
}

fn noise_only(sd_m: f64, draws: usize, seed: u64) -> UncertaintyOptions {
    UncertaintyOptions {
        draws,
        seed,
        noise: NoiseModel::Given(sd_m),
        segment_scale: 0.0,
        cutoff_sd_hz: 0.0,
        shares: false,
    }
}

fn analysed(trial: &Trial) -> Analysis {
    analyze(trial, &subject(), &options()).unwrap()
}

#[test]
fn the_90_percent_band_covers_the_true_peak_about_90_percent_of_the_time() {
    // The truth is the clean press analysed the same way (2 Hz): the noise model is about the
    // noise, not about the filter's own bias, which every draw shares. 80 presses: the count
    // covered is binomial(80, 0.9), SD 2.7; with 200 draws the percentiles themselves wobble,
    // widening it a little. 62-78 covered (0.78-0.97) is within about 3 SD. Measured: 66
    // (82 %), the truth 0.03 % of planche from the band's median on average.
    let presses = 80;
    let sd = 0.003;
    let mut covered = 0;
    let mut widths = Vec::new();
    for i in 0..presses {
        let clean = press(i);
        let truth = analysed(&clean).shoulder_peak().pct_planche;
        let trial = noisy(&clean, sd, 1000 + i as u64);
        let base = analysed(&trial);
        let u = assess(
            &trial,
            &subject(),
            &options(),
            &base,
            &noise_only(sd, 200, i as u64),
        );
        let band = u.peak_pct_planche.band.unwrap();
        widths.push(band.width());
        covered += band.contains(truth) as usize;
    }
    let mean_width = widths.iter().sum::<f64>() / widths.len() as f64;
    println!("covered {covered} of {presses}; mean 90 % width {mean_width:.2} % of planche");
    assert!(
        (62..=78).contains(&covered),
        "covered {covered} of {presses}"
    );
    // 3 mm at 32 frames/s and 2 Hz: a band of a few % of planche, neither nil nor huge.
    assert!(mean_width > 0.5 && mean_width < 15.0, "{mean_width}");
}

#[test]
fn no_source_gives_zero_width_and_twice_the_noise_about_twice_the_width() {
    let trial = noisy(&press(3), 0.003, 77);
    let base = analysed(&trial);
    let off = UncertaintyOptions {
        noise: NoiseModel::Off,
        ..noise_only(0.0, 20, 1)
    };
    let u = assess(&trial, &subject(), &options(), &base, &off);
    assert_eq!(u.peak_pct_planche.band.unwrap().width(), 0.0);
    assert_eq!(
        u.peak_pct_planche.band.unwrap().p50,
        base.shoulder_peak().pct_planche
    );
    for s in &u.series {
        assert!(
            s.p05.iter().zip(&s.p95).all(|(a, b)| a == b || a.is_nan()),
            "{}",
            s.name
        );
    }
    let t = u.series("T_shoulder_Nm").unwrap();
    assert_eq!(t.p05[50], base.frames[50].loads[SHOULDER].torque_nm);

    // A value at one frame is nearly linear in the noise: twice the noise, twice the width.
    // The peak is a maximum over frames, which noise moves between frames: its width grows
    // a little less than in proportion.
    let k = base.shoulder_peak().frame;
    let widths = |sd: f64| {
        let u = assess(
            &trial,
            &subject(),
            &options(),
            &base,
            &noise_only(sd, 300, 5),
        );
        let t = u.series("T_shoulder_pct_planche").unwrap();
        (
            t.p95[k] - t.p05[k],
            u.peak_pct_planche.band.unwrap().width(),
        )
    };
    let ((f3, p3), (f6, p6)) = (widths(0.003), widths(0.006));
    assert!(f3 > 0.5 && p3 > 0.5, "{f3} {p3}");
    assert!((1.8..2.2).contains(&(f6 / f3)), "frame {k}: {f3} {f6}");
    assert!((1.4..2.2).contains(&(p6 / p3)), "peak: {p3} {p6}");
}

#[test]
fn the_same_seed_gives_the_same_bands() {
    let trial = noisy(&press(5), 0.003, 3);
    let base = analysed(&trial);
    let all = UncertaintyOptions {
        draws: 40,
        seed: 11,
        ..Default::default()
    };
    let a = assess(&trial, &subject(), &options(), &base, &all);
    let b = assess(&trial, &subject(), &options(), &base, &all);
    assert_eq!(a, b);
    // Every source asked for is on; the estimated noise is the 3 mm put in.
    assert_eq!(a.shares.len(), 5);
    assert!(a.sources.noise_estimated);
    for s in a.sources.noise_sd_m.unwrap() {
        assert!((s - 0.003).abs() < 0.0008, "{s}");
    }
    let total: f64 = a.shares.iter().map(|s| s.share).sum();
    assert!((total - 1.0).abs() < 1e-12);
    let c = assess(
        &trial,
        &subject(),
        &options(),
        &base,
        &UncertaintyOptions { seed: 12, ..all },
    );
    assert_ne!(a.peak_pct_planche, c.peak_pct_planche);
}
