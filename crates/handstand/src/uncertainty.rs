//! How sure are the numbers (issue 9): Monte Carlo bands from the sources of experimental
//! error. Each draw perturbs the trial and the subject and runs the very same
//! [`analysis::analyze`](crate::analysis::analyze) on them; the bands are the 5th, 50th and
//! 95th percentiles over the draws. The approach is that of Challis & Kerwin (1996),
//! *Quantification of the uncertainties in resultant joint moments computed in a dynamic
//! activity*, J. Sports Sci. 14:219-231.
//!
//! The sources ([`Source`]):
//! - **digitizing noise**: independent Gaussian noise added to every coordinate of every
//!   frame, σ per coordinate given or estimated ([`estimate_noise_m`]);
//! - **segment parameters**: each link's mass fraction, CM location and radius of gyration
//!   drawn from between-subject spreads ([`PUBLISHED_SPREAD`]), the masses renormalized so
//!   that they add up to the body mass;
//! - **segment table**: Dempster's table or de Leva's, with even odds ([`alternative_table`]);
//! - **cutoff**: the low-pass cutoff drawn around the chosen one (Gaussian, σ in Hz);
//! - **segment lengths**: each link length drawn around the one the analysis uses, σ the
//!   robust spread of the digitized distances over the frames ([`length_spread_m`]).
//!
//! Every draw is deterministic given the seed, whatever the number of threads: each draw and
//! each source has its own random stream ([`SplitMix64::stream`]), so a one-source run draws
//! the same perturbations of that source as the run with all of them.

use crate::analysis::{analyze, Analysis, AnalysisOptions, CutoffChoice, CutoffUsed, Frame, Trial};
use crate::filter::{zero_lag_low_pass, FilterError};
use crate::inverse_dynamics::{HIP, SHOULDER, WRIST};
use crate::posture::Posture;
use crate::segments::{de_leva_male, dempster, LinkFractions, SegmentTable, Subject};
use crate::statistics::median;
use crate::vec2::Vec2;
use rayon::prelude::*;

/// SplitMix64 (Steele, Lea & Flood 2014, *Fast splittable pseudorandom number generators*,
/// OOPSLA; constants of Vigna's reference `splitmix64.c`): a 64-bit counter through a
/// bijective mixer. It passes BigCrush, needs no dependency, and any 64-bit seed is a good
/// one, which makes one stream per (seed, draw, source) cheap. Normal deviates by the
/// Box-Muller transform, the second of each pair kept for the next call.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
    spare_normal: Option<f64>,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64 {
            state: seed,
            spare_normal: None,
        }
    }

    /// The stream of one draw and one source (source numbers from 0).
    pub fn stream(seed: u64, draw: usize, source: usize) -> Self {
        // Mixing each part through the generator's own output function keeps streams of
        // neighbouring draws and sources unrelated.
        let mut s = SplitMix64::new(seed);
        let a = s.next_u64();
        let mut d = SplitMix64::new(a ^ (draw as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let b = d.next_u64();
        SplitMix64::new(b ^ (source as u64 + 1).wrapping_mul(0xD1B5_4A32_D192_ED03))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in the open interval (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        let r = (-2.0 * self.uniform().ln()).sqrt();
        let phi = std::f64::consts::TAU * self.uniform();
        self.spare_normal = Some(r * phi.sin());
        r * phi.cos()
    }
}

/// A source of experimental error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    Noise,
    SegmentParameters,
    SegmentTable,
    Cutoff,
    SegmentLengths,
}

impl Source {
    pub const ALL: [Source; 5] = [
        Source::Noise,
        Source::SegmentParameters,
        Source::SegmentTable,
        Source::Cutoff,
        Source::SegmentLengths,
    ];

    /// The key the outputs use.
    pub fn key(self) -> &'static str {
        match self {
            Source::Noise => "digitizing_noise",
            Source::SegmentParameters => "segment_parameters",
            Source::SegmentTable => "segment_table",
            Source::Cutoff => "cutoff",
            Source::SegmentLengths => "segment_lengths",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Between-subject spread of one link's table fractions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkSpread {
    /// Coefficient of variation of the mass fraction.
    pub mass_cv: f64,
    /// SD of the CM location, as a fraction of the link length.
    pub com_sd: f64,
    /// Coefficient of variation of the radius of gyration.
    pub gyration_cv: f64,
}

/// Between-subject spreads of the table fractions, arms, trunk, legs. Representative values,
/// rounded to one significant figure, of the spreads reported for cadavers (Dempster 1955,
/// WADC TR 55-159, n = 8; Clauser, McConville & Young 1969, AMRL-TR-69-70, n = 13; Chandler
/// et al. 1975, AMRL-TR-74-137, n = 6) and for living subjects (Zatsiorsky & Seluyanov 1983,
/// gamma-ray scanning of 100 men, the data de Leva 1996 adjusts): segment mass fractions
/// vary between subjects by 5-10 % of their value, the limbs more than the trunk; CM
/// locations by about 2 % of the segment length; radii of gyration by about 5 %. They are a
/// summary of that literature, not one table transcribed; `segment_scale` scales them.
pub const PUBLISHED_SPREAD: [LinkSpread; 3] = [
    LinkSpread {
        mass_cv: 0.10,
        com_sd: 0.02,
        gyration_cv: 0.05,
    },
    LinkSpread {
        mass_cv: 0.04,
        com_sd: 0.02,
        gyration_cv: 0.05,
    },
    LinkSpread {
        mass_cv: 0.06,
        com_sd: 0.02,
        gyration_cv: 0.05,
    },
];

/// Default SD of the cutoff, Hz: a 2 Hz choice is then 1.5-2.5 Hz at ±2 SD, the range in
/// which Winter's residual analysis puts the cutoffs of the example presses' coordinates and
/// in which analysts of slow whole-body movements choose theirs.
pub const DEFAULT_CUTOFF_SD_HZ: f64 = 0.25;

/// The other table of the pair Dempster / de Leva: de Leva's male table for Dempster's (the
/// paper's gymnasts were men), Dempster's for either of de Leva's. None for a table of
/// another name.
pub fn alternative_table(table: &SegmentTable) -> Option<SegmentTable> {
    match table.name {
        "dempster" => Some(de_leva_male()),
        "de_leva_male" | "de_leva_female" => Some(dempster()),
        _ => None,
    }
}

/// Where the digitizing noise comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoiseModel {
    Off,
    /// σ per coordinate from the residual of the filter ([`estimate_noise_m`]).
    Estimated,
    /// The same σ for every coordinate, m.
    Given(f64),
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UncertaintyOptions {
    pub draws: usize,
    pub seed: u64,
    pub noise: NoiseModel,
    /// Multiplies `PUBLISHED_SPREAD` and the length spread; 0 switches the segment
    /// parameters, the table choice and the segment lengths off.
    pub segment_scale: f64,
    /// SD of the cutoff, Hz; 0 switches it off.
    pub cutoff_sd_hz: f64,
    /// Also run each source alone, for its share of the variance of the peak.
    pub shares: bool,
}

impl Default for UncertaintyOptions {
    fn default() -> Self {
        UncertaintyOptions {
            draws: 1000,
            seed: 1,
            noise: NoiseModel::Estimated,
            segment_scale: 1.0,
            cutoff_sd_hz: DEFAULT_CUTOFF_SD_HZ,
            shares: true,
        }
    }
}

/// The sources as they apply to one trial; `None` is a source switched off.
#[derive(Clone, Debug, PartialEq)]
pub struct Sources {
    /// σ of the noise per coordinate (`COORDINATE_NAMES` order), m.
    pub noise_sd_m: Option<[f64; 8]>,
    pub noise_estimated: bool,
    pub segment_spread: Option<[LinkSpread; 3]>,
    pub alternative_table: Option<SegmentTable>,
    /// (chosen cutoff, SD), Hz.
    pub cutoff_hz: Option<(f64, f64)>,
    /// (length the analysis used, SD) per link, m.
    pub lengths_m: Option<[(f64, f64); 3]>,
    /// Why a source asked for is off, or how it was set.
    pub notes: Vec<String>,
}

impl Sources {
    pub fn active(&self, s: Source) -> bool {
        match s {
            Source::Noise => self.noise_sd_m.is_some(),
            Source::SegmentParameters => self.segment_spread.is_some(),
            Source::SegmentTable => self.alternative_table.is_some(),
            Source::Cutoff => self.cutoff_hz.is_some(),
            Source::SegmentLengths => self.lengths_m.is_some(),
        }
    }
}

/// The RMS of `(I - F) w` per sample for unit white noise `w`, F the zero-lag low-pass at
/// `cutoff_hz`: `sqrt(||I - F||²_F / n)`, from the filter's response to each unit impulse
/// (edges included). For a trial longer than 512 frames it is computed on 512 samples, where
/// the edges already weigh little. An ideal low-pass passing the share `p = fc / (fs / 2)`
/// of white noise would give `sqrt(1 - p)`.
pub fn residual_gain(n: usize, cutoff_hz: f64, sample_rate_hz: f64) -> Result<f64, FilterError> {
    let m = n.min(512);
    let mut impulse = vec![0.0; m];
    let mut sum = 0.0;
    for k in 0..m {
        impulse[k] = 1.0;
        let y = zero_lag_low_pass(&impulse, cutoff_hz, sample_rate_hz)?;
        sum += y
            .iter()
            .zip(&impulse)
            .map(|(y, x)| (x - y).powi(2))
            .sum::<f64>();
        impulse[k] = 0.0;
    }
    Ok((sum / m as f64).sqrt())
}

/// σ of the digitizing noise per coordinate, m: the RMS residual between the raw and the
/// filtered coordinate divided by `residual_gain` (the share of white noise the filter
/// removes), so that white noise of σ gives back σ. Movement faster than the cutoff counts
/// as noise too, so this errs on the wide side. None without filtering.
pub fn estimate_noise_m(
    trial: &Trial,
    cutoff: CutoffUsed,
    sample_rate_hz: f64,
) -> Result<Option<[f64; 8]>, FilterError> {
    let per_coordinate = match cutoff {
        CutoffUsed::None => return Ok(None),
        CutoffUsed::Hz(hz) => [hz; 8],
        CutoffUsed::PerCoordinate(c) => c,
    };
    let n = trial.postures.len();
    let mut out = [0.0; 8];
    for (c, slot) in out.iter_mut().enumerate() {
        let x = trial.coordinate(c);
        let y = zero_lag_low_pass(&x, per_coordinate[c], sample_rate_hz)?;
        let rms = (x.iter().zip(&y).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n as f64).sqrt();
        *slot = rms / residual_gain(n, per_coordinate[c], sample_rate_hz)?;
    }
    Ok(Some(out))
}

/// Robust SD (1.4826 x the median absolute deviation) of each link's digitized length over
/// the frames, m.
pub fn length_spread_m(trial: &Trial) -> [f64; 3] {
    [0, 1, 2].map(|i| {
        let l: Vec<f64> = trial.postures.iter().map(|p| p.link_lengths()[i]).collect();
        let m = median(l.clone());
        1.4826 * median(l.iter().map(|x| (x - m).abs()).collect())
    })
}

/// Sets the sources up for a trial and its analysis `base`.
pub fn resolve_sources(
    trial: &Trial,
    subject: &Subject,
    opts: &AnalysisOptions,
    base: &Analysis,
    u: &UncertaintyOptions,
) -> Sources {
    let mut notes = Vec::new();
    let (noise_sd_m, noise_estimated) = match u.noise {
        NoiseModel::Off => (None, false),
        NoiseModel::Given(sd) if sd > 0.0 => (Some([sd; 8]), false),
        NoiseModel::Given(_) => (None, false),
        NoiseModel::Estimated => match estimate_noise_m(trial, base.cutoff, base.sample_rate_hz) {
            Ok(Some(sd)) => (Some(sd), true),
            Ok(None) => {
                notes.push("digitizing noise off: without filtering there is no residual to estimate it from (give its sigma)".into());
                (None, false)
            }
            Err(e) => {
                notes.push(format!("digitizing noise off: cannot estimate it ({e})"));
                (None, false)
            }
        },
    };
    let segments_on = u.segment_scale > 0.0;
    let segment_spread = segments_on.then(|| {
        PUBLISHED_SPREAD.map(|s| LinkSpread {
            mass_cv: s.mass_cv * u.segment_scale,
            com_sd: s.com_sd * u.segment_scale,
            gyration_cv: s.gyration_cv * u.segment_scale,
        })
    });
    let alternative = if segments_on {
        let alt = alternative_table(&subject.table);
        if alt.is_none() {
            notes.push(format!(
                "segment table choice off: no alternative to the table '{}'",
                subject.table.name
            ));
        }
        alt
    } else {
        None
    };
    let cutoff_hz = match (opts.cutoff, u.cutoff_sd_hz > 0.0) {
        (CutoffChoice::Hz(hz), true) => Some((hz, u.cutoff_sd_hz)),
        (CutoffChoice::Hz(_), false) => None,
        (_, true) => {
            notes.push("cutoff off: it is drawn only around a cutoff given in Hz".into());
            None
        }
        (_, false) => None,
    };
    let spread = length_spread_m(trial);
    let lengths_m = segments_on
        .then(|| [0, 1, 2].map(|i| (base.model.links[i].length_m, spread[i] * u.segment_scale)));
    Sources {
        noise_sd_m,
        noise_estimated,
        segment_spread,
        alternative_table: alternative,
        cutoff_hz,
        lengths_m,
        notes,
    }
}

/// A per-frame quantity given bands: its `timeseries.csv` column, and how to read it.
pub type SeriesDef = (&'static str, fn(&Frame) -> f64);

/// The quantities given per-frame bands, named as their `timeseries.csv` columns.
pub const SERIES: [SeriesDef; 13] = [
    ("cm_x_m", |f| f.cm.x),
    ("cm_y_m", |f| f.cm.y),
    ("F_wrist_x_N", |f| f.loads[WRIST].force_n.x),
    ("F_wrist_y_N", |f| f.loads[WRIST].force_n.y),
    ("T_wrist_Nm", |f| f.loads[WRIST].torque_nm),
    ("F_shoulder_x_N", |f| f.loads[SHOULDER].force_n.x),
    ("F_shoulder_y_N", |f| f.loads[SHOULDER].force_n.y),
    ("T_shoulder_Nm", |f| f.loads[SHOULDER].torque_nm),
    ("F_hip_x_N", |f| f.loads[HIP].force_n.x),
    ("F_hip_y_N", |f| f.loads[HIP].force_n.y),
    ("T_hip_Nm", |f| f.loads[HIP].torque_nm),
    ("T_shoulder_pct_planche", |f| f.shoulder_pct_planche),
    ("balance_theta1_deg", |f| {
        f.balance_theta1_rad.map_or(f64::NAN, f64::to_degrees)
    }),
];

/// The scalar results a draw gives, in this order: peak % of planche, peak N m, impulse
/// N m s, max |CM x| m, Table 1 (IP, GHJF, FP x wrist, shoulder, hip, CM angle; rad), Table 2
/// (total s, % to GHJF, % after). None where the draw's phase event was not found.
const SCALARS: usize = 4 + 12 + 3;

/// What one draw gives.
#[derive(Clone, Debug)]
struct Outcome {
    scalars: [Option<f64>; SCALARS],
    /// `SERIES` one after the other, one value per frame; empty when not asked for.
    series: Vec<f64>,
}

fn outcome(a: &Analysis, with_series: bool) -> Outcome {
    let peak = a.shoulder_peak();
    let mut scalars = [None; SCALARS];
    scalars[0] = Some(peak.pct_planche);
    scalars[1] = Some(a.frames[peak.frame].loads[SHOULDER].torque_nm);
    scalars[2] = Some(a.shoulder_impulse_nms());
    scalars[3] = Some(a.max_cm_horizontal_m());
    for (e, (_, k)) in a.phase_frames().into_iter().enumerate() {
        if let Some(k) = k {
            for (r, (_, v)) in a.phase_posture(k).rows().into_iter().enumerate() {
                scalars[4 + 4 * e + r] = Some(v);
            }
        }
    }
    scalars[16] = a.timing.total_time_s;
    scalars[17] = a.timing.pct_ip_to_ghjf;
    scalars[18] = a.timing.pct_ghjf_to_fp;
    let mut series = Vec::new();
    if with_series {
        series.reserve(SERIES.len() * a.frames.len());
        for (_, read) in SERIES {
            series.extend(a.frames.iter().map(read));
        }
    }
    Outcome { scalars, series }
}

/// A draw around `around` with SD `sd`, redrawn until it lies in `[lo, hi]` (a truncated
/// normal; after 100 misses, the nearer bound).
fn truncated_normal(rng: &mut SplitMix64, around: f64, sd: f64, lo: f64, hi: f64) -> f64 {
    for _ in 0..100 {
        let x = around + sd * rng.normal();
        if (lo..=hi).contains(&x) {
            return x;
        }
    }
    around.clamp(lo, hi)
}

/// The table fractions of one draw: masses log-normal (positive) and renormalized to add up
/// to 1, CM locations normal and kept within 5-95 % of the link, radii log-normal.
fn perturbed_fractions(
    links: &[LinkFractions; 3],
    spread: &[LinkSpread; 3],
    rng: &mut SplitMix64,
) -> [LinkFractions; 3] {
    let mut out = [0, 1, 2].map(|i| {
        let (f, s) = (links[i], spread[i]);
        LinkFractions {
            mass: f.mass * (s.mass_cv * rng.normal()).exp(),
            com: truncated_normal(rng, f.com, s.com_sd, 0.05, 0.95),
            gyration: f.gyration * (s.gyration_cv * rng.normal()).exp(),
        }
    });
    let total: f64 = out.iter().map(|f| f.mass).sum();
    out.iter_mut().for_each(|f| f.mass /= total);
    out
}

/// One draw: the trial and the subject perturbed by the sources in `on`, analysed.
#[allow(clippy::too_many_arguments)]
fn draw(
    trial: &Trial,
    subject: &Subject,
    opts: &AnalysisOptions,
    sources: &Sources,
    on: [bool; 5],
    seed: u64,
    index: usize,
    buf: &mut Trial,
    with_series: bool,
) -> Option<Outcome> {
    let rng = |s: Source| SplitMix64::stream(seed, index, s.index());
    buf.time_s.clone_from(&trial.time_s);
    buf.postures.clone_from(&trial.postures);
    if let (true, Some(sd)) = (on[Source::Noise.index()], sources.noise_sd_m) {
        let mut r = rng(Source::Noise);
        for p in buf.postures.iter_mut() {
            let mut j = p.joints();
            for (k, v) in j.iter_mut().enumerate() {
                *v += Vec2::new(sd[2 * k] * r.normal(), sd[2 * k + 1] * r.normal());
            }
            *p = Posture::from_joints(j);
        }
    }
    let mut subject = subject.clone();
    if let (true, Some(alt)) = (on[Source::SegmentTable.index()], &sources.alternative_table) {
        if rng(Source::SegmentTable).uniform() < 0.5 {
            subject.table = alt.clone();
        }
    }
    if let (true, Some(spread)) = (
        on[Source::SegmentParameters.index()],
        &sources.segment_spread,
    ) {
        subject.table.links = perturbed_fractions(
            &subject.table.links,
            spread,
            &mut rng(Source::SegmentParameters),
        );
    }
    if let (true, Some(lengths)) = (on[Source::SegmentLengths.index()], sources.lengths_m) {
        let mut r = rng(Source::SegmentLengths);
        for (o, (l, sd)) in subject.overrides.iter_mut().zip(lengths) {
            o.length_m = Some(truncated_normal(&mut r, l, sd, 0.5 * l, 1.5 * l));
        }
    }
    let mut opts = *opts;
    if let (true, Some((hz, sd))) = (on[Source::Cutoff.index()], sources.cutoff_hz) {
        let nyquist = 0.5 * sample_rate(trial);
        opts.cutoff = CutoffChoice::Hz(truncated_normal(
            &mut rng(Source::Cutoff),
            hz,
            sd,
            0.25 * hz,
            0.9 * nyquist,
        ));
    }
    analyze(buf, &subject, &opts)
        .ok()
        .map(|a| outcome(&a, with_series))
}

fn sample_rate(trial: &Trial) -> f64 {
    let t = &trial.time_s;
    (t.len() - 1) as f64 / (t[t.len() - 1] - t[0])
}

/// The 5th, 50th and 95th percentiles of a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    pub p05: f64,
    pub p50: f64,
    pub p95: f64,
}

impl Band {
    pub fn width(&self) -> f64 {
        self.p95 - self.p05
    }

    pub fn contains(&self, x: f64) -> bool {
        self.p05 <= x && x <= self.p95
    }

    pub fn map(self, f: impl Fn(f64) -> f64) -> Band {
        Band {
            p05: f(self.p05),
            p50: f(self.p50),
            p95: f(self.p95),
        }
    }
}

/// The percentile `q` (0-1) of sorted values, linear between order statistics (Hyndman &
/// Fan's type 7, numpy's default).
pub fn percentile_sorted(sorted: &[f64], q: f64) -> f64 {
    let h = q * (sorted.len() - 1) as f64;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + frac * (sorted[hi] - sorted[lo])
}

/// The band of the finite values, None if there are none; `values` is reordered.
pub fn band_of(values: &mut Vec<f64>) -> Option<Band> {
    values.retain(|v| v.is_finite());
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    Some(Band {
        p05: percentile_sorted(values, 0.05),
        p50: percentile_sorted(values, 0.50),
        p95: percentile_sorted(values, 0.95),
    })
}

/// A band and how many draws gave a value to it (a draw whose phase event was not found
/// gives none to the entries that need it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Counted {
    pub band: Option<Band>,
    pub count: usize,
}

fn counted(values: impl Iterator<Item = Option<f64>>) -> Counted {
    let mut v: Vec<f64> = values.flatten().collect();
    let count = v.iter().filter(|x| x.is_finite()).count();
    Counted {
        band: band_of(&mut v),
        count,
    }
}

/// Per-frame bands of one of `SERIES`.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesBand {
    pub name: &'static str,
    pub p05: Vec<f64>,
    pub p95: Vec<f64>,
}

/// One source's part in the variance of the peak (% of planche)².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SourceShare {
    pub source: Source,
    /// Variance of the peak with this source alone, (% of planche)².
    pub variance: f64,
    /// `variance` over the sum of the sources' variances.
    pub share: f64,
}

/// The result of `assess`.
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertainty {
    pub draws: usize,
    pub seed: u64,
    /// Draws whose analysis failed (they give nothing).
    pub failed: usize,
    pub sources: Sources,
    pub peak_pct_planche: Counted,
    pub peak_shoulder_nm: Counted,
    pub shoulder_impulse_nms: Counted,
    pub max_cm_horizontal_m: Counted,
    /// Table 1: IP, GHJF, FP x wrist, shoulder, hip, CM angle (rad).
    pub table1: [[Counted; 4]; 3],
    /// Table 2: total time (s), % IP to GHJF, % GHJF to FP.
    pub table2: [Counted; 3],
    /// One per `SERIES`, one value per frame of the analysis.
    pub series: Vec<SeriesBand>,
    /// Variance of the peak with every source on, (% of planche)².
    pub variance: f64,
    /// Each active source alone (empty unless asked for).
    pub shares: Vec<SourceShare>,
}

fn run_draws(
    trial: &Trial,
    subject: &Subject,
    opts: &AnalysisOptions,
    sources: &Sources,
    on: [bool; 5],
    u: &UncertaintyOptions,
    with_series: bool,
) -> Vec<Option<Outcome>> {
    (0..u.draws)
        .into_par_iter()
        .map_init(Trial::default, |buf, i| {
            draw(
                trial,
                subject,
                opts,
                sources,
                on,
                u.seed,
                i,
                buf,
                with_series,
            )
        })
        .collect()
}

fn variance(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64
}

fn peak_variance(outcomes: &[Option<Outcome>]) -> f64 {
    let peaks: Vec<f64> = outcomes
        .iter()
        .flatten()
        .filter_map(|o| o.scalars[0])
        .collect();
    variance(&peaks)
}

/// Per scalar, twice the bias the noise gives it: the median over the noise-only draws minus
/// the analysis's value, doubled (0 where either is missing).
///
/// Why: the draws add noise to data that already carry noise, so whatever bias noise gives
/// a result (a peak is a maximum, and noise raises a maximum) is in the analysis once and in
/// the draws twice. Shifting the draws back by twice the bias centres the band on the
/// bias-corrected estimate (Efron & Tibshirani 1993, *An Introduction to the Bootstrap*,
/// §10.3: `2 θ̂ - mean θ*`, with the median for robustness). Only the noise needs this: the
/// other sources are spreads around a value the data do not carry twice.
fn noise_bias_twice(base: &Outcome, noise_alone: &[Option<Outcome>]) -> [f64; SCALARS] {
    std::array::from_fn(|q| {
        let mut v: Vec<f64> = noise_alone
            .iter()
            .flatten()
            .filter_map(|o| o.scalars[q])
            .collect();
        match (band_of(&mut v), base.scalars[q]) {
            (Some(b), Some(x)) => 2.0 * (b.p50 - x),
            _ => 0.0,
        }
    })
}

/// Runs `u.draws` perturbed analyses of `trial` (the one `base` analysed with `opts`) and
/// gives the bands; with `u.shares`, each active source alone too, for its share. The bands
/// of the scalar results are corrected for the bias of the noise (`noise_bias_twice`); the
/// per-frame bands are not (a value at one frame is a smooth function of the coordinates,
/// which noise hardly biases).
pub fn assess(
    trial: &Trial,
    subject: &Subject,
    opts: &AnalysisOptions,
    base: &Analysis,
    u: &UncertaintyOptions,
) -> Uncertainty {
    let sources = resolve_sources(trial, subject, opts, base, u);
    let on = Source::ALL.map(|s| sources.active(s));
    let outcomes = run_draws(trial, subject, opts, &sources, on, u, true);
    let ok: Vec<&Outcome> = outcomes.iter().flatten().collect();
    let n = base.frames.len();
    let series: Vec<SeriesBand> = SERIES
        .par_iter()
        .enumerate()
        .map(|(s, (name, _))| {
            let mut column = Vec::with_capacity(ok.len());
            let (mut p05, mut p95) = (vec![f64::NAN; n], vec![f64::NAN; n]);
            for k in 0..n {
                column.clear();
                column.extend(ok.iter().filter_map(|o| o.series.get(s * n + k)));
                if let Some(b) = band_of(&mut column) {
                    (p05[k], p95[k]) = (b.p05, b.p95);
                }
            }
            SeriesBand { name, p05, p95 }
        })
        .collect();
    // Each active source alone: the noise's run also gives its bias.
    let alone: Vec<(Source, Vec<Option<Outcome>>)> = Source::ALL
        .into_iter()
        .filter(|&s| on[s.index()] && (u.shares || s == Source::Noise))
        .map(|s| {
            let only = Source::ALL.map(|t| t == s);
            let runs = if only == on {
                outcomes.clone()
            } else {
                run_draws(trial, subject, opts, &sources, only, u, false)
            };
            (s, runs)
        })
        .collect();
    let base_outcome = outcome(base, false);
    let shift = alone
        .iter()
        .find(|(s, _)| *s == Source::Noise)
        .map_or([0.0; SCALARS], |(_, runs)| {
            noise_bias_twice(&base_outcome, runs)
        });
    let scalar = |q: usize| counted(ok.iter().map(|o| o.scalars[q].map(|v| v - shift[q])));
    let mut shares: Vec<SourceShare> = Vec::new();
    if u.shares {
        for (s, runs) in &alone {
            shares.push(SourceShare {
                source: *s,
                variance: peak_variance(runs),
                share: 0.0,
            });
        }
        let total: f64 = shares.iter().map(|s| s.variance).sum();
        for s in &mut shares {
            s.share = if total > 0.0 { s.variance / total } else { 0.0 };
        }
    }
    Uncertainty {
        draws: u.draws,
        seed: u.seed,
        failed: outcomes.len() - ok.len(),
        peak_pct_planche: scalar(0),
        peak_shoulder_nm: scalar(1),
        shoulder_impulse_nms: scalar(2),
        max_cm_horizontal_m: scalar(3),
        table1: [0, 1, 2].map(|e| [0, 1, 2, 3].map(|r| scalar(4 + 4 * e + r))),
        table2: [0, 1, 2].map(|r| scalar(16 + r)),
        series,
        variance: peak_variance(&outcomes),
        shares,
        sources,
    }
}

impl Uncertainty {
    /// The per-frame band of a series by its column name.
    pub fn series(&self, name: &str) -> Option<&SeriesBand> {
        self.series.iter().find(|s| s.name == name)
    }

    /// The source with the largest share of the variance of the peak.
    pub fn largest_source(&self) -> Option<&SourceShare> {
        self.shares
            .iter()
            .max_by(|a, b| a.variance.total_cmp(&b.variance))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_normal() {
        let a: Vec<u64> = (0..4)
            .map(|_| SplitMix64::stream(7, 3, 1).next_u64())
            .collect();
        assert!(a.iter().all(|&x| x == a[0]));
        assert_ne!(
            SplitMix64::stream(7, 3, 1).next_u64(),
            SplitMix64::stream(7, 4, 1).next_u64()
        );
        assert_ne!(
            SplitMix64::stream(7, 3, 1).next_u64(),
            SplitMix64::stream(7, 3, 2).next_u64()
        );
        // Vigna's splitmix64.c from state 0: the first output is 0xE220A8397B1DCDAF.
        assert_eq!(SplitMix64::new(0).next_u64(), 0xE220_A839_7B1D_CDAF);
        let mut r = SplitMix64::new(42);
        let z: Vec<f64> = (0..100_000).map(|_| r.normal()).collect();
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        // Mean within 4 standard errors (0.0126), variance within 2 %.
        assert!(mean.abs() < 0.0126, "{mean}");
        assert!((variance(&z) - 1.0).abs() < 0.02, "{}", variance(&z));
        let beyond = z.iter().filter(|x| x.abs() > 1.6449).count() as f64 / z.len() as f64;
        assert!((beyond - 0.10).abs() < 0.005, "{beyond}");
    }

    #[test]
    fn percentiles_interpolate_like_numpy() {
        let mut v = vec![4.0, 1.0, f64::NAN, 3.0, 2.0, 5.0];
        let b = band_of(&mut v).unwrap();
        // numpy.percentile([1, 2, 3, 4, 5], [5, 50, 95]) = 1.2, 3, 4.8
        assert!((b.p05 - 1.2).abs() < 1e-12 && b.p50 == 3.0 && (b.p95 - 4.8).abs() < 1e-12);
        assert!((b.width() - 3.6).abs() < 1e-12 && b.contains(1.2) && !b.contains(5.0));
        assert_eq!(band_of(&mut vec![f64::NAN]), None);
    }

    #[test]
    fn the_residual_gain_is_the_share_the_filter_removes() {
        // Away from the edges the gain is the RMS over 0..fs/2 of 1 - H(f), H the dual-pass
        // response 1 / (1 + (w / wc)^4), w = tan(pi f / fs) the bilinear warp and
        // wc = tan(pi fc / fs) / 0.802 (Winter's correction, as `filter` applies it): 0.8900 at 2 Hz of 32 frames/s (an ideal
        // low-pass would give sqrt(1 - 2 / 16) = 0.935: the Butterworth's skirt passes more).
        let interior = |fc: f64, fs: f64| {
            let wc = (std::f64::consts::PI * fc / fs).tan() / 0.802;
            let n = 20_000;
            let s: f64 = (0..n)
                .map(|i| {
                    let f = (i as f64 + 0.5) / n as f64 * fs / 2.0;
                    let w = (std::f64::consts::PI * f / fs).tan();
                    (1.0 - 1.0 / (1.0 + (w / wc).powi(4))).powi(2)
                })
                .sum();
            (s / n as f64).sqrt()
        };
        for (fc, fs) in [(2.0, 32.0), (6.0, 32.0), (6.0, 100.0)] {
            let g = residual_gain(225, fc, fs).unwrap();
            assert!((g - interior(fc, fs)).abs() < 0.003, "{fc} {fs}: {g}");
        }
        assert!((interior(2.0, 32.0) - 0.8900).abs() < 1e-3);
    }

    #[test]
    fn the_noise_estimate_recovers_known_white_noise() {
        let n = 400;
        let mut r = SplitMix64::new(5);
        let time_s: Vec<f64> = (0..n).map(|k| k as f64 / 32.0).collect();
        let postures = time_s
            .iter()
            .map(|&t| {
                let th = 1.2 + 0.4 * (0.5 * t).sin();
                let p =
                    Posture::from_angles(Vec2::ZERO, [th, th + 2.0, th + 3.5], [0.6, 0.55, 0.9]);
                Posture::from_joints(
                    p.joints()
                        .map(|j| j + Vec2::new(0.004 * r.normal(), 0.004 * r.normal())),
                )
            })
            .collect();
        let trial = Trial { time_s, postures };
        let sd = estimate_noise_m(&trial, CutoffUsed::Hz(2.0), 32.0)
            .unwrap()
            .unwrap();
        for s in sd {
            // 400 samples: the estimate's own spread is about 4 mm / sqrt(2 x 400) = 0.14 mm.
            assert!((s - 0.004).abs() < 0.0005, "{sd:?}");
        }
        assert_eq!(estimate_noise_m(&trial, CutoffUsed::None, 32.0), Ok(None));
        let l = length_spread_m(&trial);
        // Two joints of 4 mm noise each: a length varies by about 4 mm x sqrt(2) = 5.7 mm.
        assert!(l.iter().all(|&x| (x - 0.0057).abs() < 0.001), "{l:?}");
    }

    #[test]
    fn drawn_fractions_keep_the_body_mass_and_their_spread() {
        let t = dempster();
        let mut r = SplitMix64::new(9);
        let draws: Vec<[LinkFractions; 3]> = (0..4000)
            .map(|_| perturbed_fractions(&t.links, &PUBLISHED_SPREAD, &mut r))
            .collect();
        for d in &draws {
            assert!((d.iter().map(|f| f.mass).sum::<f64>() - 1.0).abs() < 1e-12);
        }
        let arms: Vec<f64> = draws.iter().map(|d| d[0].mass / t.links[0].mass).collect();
        let cv = variance(&arms).sqrt();
        // The arms' 10 % less what renormalizing takes away (the other links' share).
        assert!((cv - 0.095).abs() < 0.01, "{cv}");
        let com: Vec<f64> = draws.iter().map(|d| d[2].com).collect();
        assert!((variance(&com).sqrt() - 0.02).abs() < 0.002);
    }

    #[test]
    fn dempster_and_de_leva_are_each_others_alternative() {
        assert_eq!(alternative_table(&dempster()).unwrap().name, "de_leva_male");
        assert_eq!(
            alternative_table(&crate::segments::de_leva_female())
                .unwrap()
                .name,
            "dempster"
        );
    }
}
