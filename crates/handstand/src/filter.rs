//! Zero-lag low-pass filtering of digitized coordinates (docs/MODEL.md §7) and Winter's residual
//! analysis for choosing the cutoff.
//!
//! The filter is a second-order Butterworth low-pass (bilinear transform with pre-warping)
//! run forward and then backward, as Winter (2009, §3.4) prescribes. Two passes square the
//! magnitude response, so the single-pass cutoff is raised until the combined response is
//! -3 dB at the requested cutoff: with `K = tan(pi f / fs)`, the single pass needs
//! `K1 = K / c` with `c = (sqrt 2 - 1)^(1/4) = 0.8019...`, the exact value of Winter's 0.802.
//!
//! Edges: before filtering, the signal is extended at both ends by odd reflection about its
//! end values (`2 x0 - x[k]`), and each pass starts from the filter's steady state for its
//! first input sample, as scipy's `filtfilt(padtype="odd")` does. The reflection length is
//! `pad_length` below. Odd reflection keeps the end value and slope, so a press that starts
//! and ends at rest keeps its first and last postures.

use std::fmt;

/// Winter's correction factor for two passes of a second-order Butterworth filter:
/// `(sqrt(2) - 1)^(1/4)`.
pub fn dual_pass_correction() -> f64 {
    (std::f64::consts::SQRT_2 - 1.0).powf(0.25)
}

/// Why a signal cannot be filtered as asked.
#[derive(Clone, Debug, PartialEq)]
pub enum FilterError {
    /// The cutoff is not in (0, fs / 2).
    CutoffOutOfRange { cutoff_hz: f64, sample_rate_hz: f64 },
    /// Fewer samples than the filter needs.
    TooShort { samples: usize, needed: usize },
    /// The signal contains NaN or infinity.
    NotFinite { index: usize },
}

impl fmt::Display for FilterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FilterError::CutoffOutOfRange { cutoff_hz, sample_rate_hz } => write!(
                f,
                "cutoff {cutoff_hz} Hz is not between 0 and the Nyquist frequency {} Hz of data sampled at {sample_rate_hz} Hz",
                sample_rate_hz / 2.0
            ),
            FilterError::TooShort { samples, needed } => {
                write!(f, "{samples} samples are too few to filter (at least {needed} are needed)")
            }
            FilterError::NotFinite { index } => write!(f, "sample {index} is not a finite number"),
        }
    }
}

impl std::error::Error for FilterError {}

/// The fewest samples `zero_lag_low_pass` accepts.
pub const MIN_SAMPLES: usize = 4;

/// Coefficients of a second-order IIR section, `a0 = 1`:
/// `y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    pub b: [f64; 3],
    pub a: [f64; 2],
}

impl Biquad {
    /// Second-order Butterworth low-pass with its -3 dB point at `cutoff_hz` (one pass).
    pub fn butterworth_low_pass(cutoff_hz: f64, sample_rate_hz: f64) -> Result<Self, FilterError> {
        check_cutoff(cutoff_hz, sample_rate_hz)?;
        Ok(Self::from_warped(
            (std::f64::consts::PI * cutoff_hz / sample_rate_hz).tan(),
        ))
    }

    /// The single pass whose forward-backward application is -3 dB at `cutoff_hz` (Winter).
    pub fn winter_dual_pass(cutoff_hz: f64, sample_rate_hz: f64) -> Result<Self, FilterError> {
        check_cutoff(cutoff_hz, sample_rate_hz)?;
        let k = (std::f64::consts::PI * cutoff_hz / sample_rate_hz).tan();
        Ok(Self::from_warped(k / dual_pass_correction()))
    }

    fn from_warped(k: f64) -> Self {
        let s2 = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + s2 * k + k * k);
        let b0 = k * k * norm;
        Biquad {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - s2 * k + k * k) * norm],
        }
    }

    /// Magnitude of the frequency response of one pass at `f_hz`.
    pub fn gain(&self, f_hz: f64, sample_rate_hz: f64) -> f64 {
        let w = std::f64::consts::TAU * f_hz / sample_rate_hz;
        let (z1, z2) = ((-w).sin_cos(), (-2.0 * w).sin_cos());
        let num = (
            self.b[0] + self.b[1] * z1.1 + self.b[2] * z2.1,
            self.b[1] * z1.0 + self.b[2] * z2.0,
        );
        let den = (
            1.0 + self.a[0] * z1.1 + self.a[1] * z2.1,
            self.a[0] * z1.0 + self.a[1] * z2.0,
        );
        num.0.hypot(num.1) / den.0.hypot(den.1)
    }

    /// Steady-state internal state of the transposed direct form II for a unit input
    /// (scipy's `lfilter_zi`).
    fn unit_steady_state(&self) -> [f64; 2] {
        let y = (self.b[0] + self.b[1] + self.b[2]) / (1.0 + self.a[0] + self.a[1]);
        let z2 = self.b[2] - self.a[1] * y;
        [self.b[1] - self.a[0] * y + z2, z2]
    }

    /// Runs the filter over `x` in place, starting from the steady state for `x[0]`.
    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        let zi = self.unit_steady_state();
        let (mut z1, mut z2) = (zi[0] * x0, zi[1] * x0);
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        for v in x.iter_mut() {
            let xin = *v;
            let y = b0 * xin + z1;
            z1 = b1 * xin - a1 * y + z2;
            z2 = b2 * xin - a2 * y;
            *v = y;
        }
    }

    /// Forward-backward filtering with odd-reflection padding of `pad` samples at each end
    /// (scipy's `filtfilt(b, a, x, padtype="odd", padlen=pad)`); `pad` is capped at `n - 1`.
    pub fn filtfilt(&self, x: &[f64], pad: usize) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let pad = pad.min(n - 1);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|k| 2.0 * x[0] - x[k]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|k| 2.0 * x[n - 1] - x[n - 1 - k]));
        self.run(&mut ext);
        ext.reverse();
        self.run(&mut ext);
        ext.reverse();
        ext[pad..pad + n].to_vec()
    }
}

fn check_cutoff(cutoff_hz: f64, sample_rate_hz: f64) -> Result<(), FilterError> {
    if cutoff_hz.is_finite()
        && sample_rate_hz.is_finite()
        && cutoff_hz > 0.0
        && cutoff_hz < sample_rate_hz / 2.0
    {
        Ok(())
    } else {
        Err(FilterError::CutoffOutOfRange {
            cutoff_hz,
            sample_rate_hz,
        })
    }
}

/// Reflection length used by `zero_lag_low_pass`: three time constants of the filter
/// (`3 fs / fc` samples, at least scipy's default of 9), capped at `n - 1`. Long enough for
/// the start-up transient of the reflected part to die out before the real data begin.
pub fn pad_length(samples: usize, cutoff_hz: f64, sample_rate_hz: f64) -> usize {
    let three_time_constants = (3.0 * sample_rate_hz / cutoff_hz).ceil() as usize;
    three_time_constants.max(9).min(samples.saturating_sub(1))
}

/// Winter's zero-lag low-pass: `winter_dual_pass` run forward and backward with odd
/// reflection of `pad_length` samples. Never panics: bad cutoffs, short or non-finite
/// signals are errors.
pub fn zero_lag_low_pass(
    x: &[f64],
    cutoff_hz: f64,
    sample_rate_hz: f64,
) -> Result<Vec<f64>, FilterError> {
    if x.len() < MIN_SAMPLES {
        return Err(FilterError::TooShort {
            samples: x.len(),
            needed: MIN_SAMPLES,
        });
    }
    if let Some(index) = x.iter().position(|v| !v.is_finite()) {
        return Err(FilterError::NotFinite { index });
    }
    let filter = Biquad::winter_dual_pass(cutoff_hz, sample_rate_hz)?;
    Ok(filter.filtfilt(x, pad_length(x.len(), cutoff_hz, sample_rate_hz)))
}

/// The outcome of Winter's residual analysis on one signal.
#[derive(Clone, Debug, PartialEq)]
pub struct ResidualAnalysis {
    /// The chosen cutoff, Hz.
    pub cutoff_hz: f64,
    /// The estimated noise RMS (the intercept `a` of the line fitted to the noise region).
    pub noise_rms: f64,
    /// (cutoff Hz, residual RMS) at every cutoff tried.
    pub residuals: Vec<(f64, f64)>,
}

/// Winter's residual analysis (Winter 2009, §3.4.4.3): the RMS difference
/// `R(fc) = sqrt(mean((x - x_fc)²))` between the signal and its filtered version is computed
/// for cutoffs from `fs/100` to `0.4 fs`. At high cutoffs it is dominated by white noise and
/// falls on a straight line; the line's intercept `a` at `fc = 0` estimates the noise RMS. The
/// chosen cutoff is where `R(fc)` first falls to `a`: below it, more signal than noise is
/// removed. The line is fitted to the upper half of the range (`0.2 fs` to `0.4 fs`).
pub fn residual_analysis(x: &[f64], sample_rate_hz: f64) -> Result<ResidualAnalysis, FilterError> {
    const STEPS: usize = 80;
    let (lo, hi) = (sample_rate_hz / 100.0, 0.4 * sample_rate_hz);
    let mut residuals = Vec::with_capacity(STEPS);
    for k in 0..STEPS {
        let fc = lo + (hi - lo) * k as f64 / (STEPS - 1) as f64;
        let y = zero_lag_low_pass(x, fc, sample_rate_hz)?;
        let r =
            (x.iter().zip(&y).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
        residuals.push((fc, r));
    }
    let tail: Vec<_> = residuals
        .iter()
        .filter(|(f, _)| *f >= 0.2 * sample_rate_hz)
        .copied()
        .collect();
    let n = tail.len() as f64;
    let (mf, mr) = (
        tail.iter().map(|p| p.0).sum::<f64>() / n,
        tail.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = tail.iter().map(|p| (p.0 - mf) * (p.1 - mr)).sum::<f64>()
        / tail.iter().map(|p| (p.0 - mf).powi(2)).sum::<f64>();
    let noise_rms = (mr - slope * mf).max(0.0);
    let cutoff_hz = residuals
        .windows(2)
        .find(|w| w[0].1 >= noise_rms && w[1].1 <= noise_rms)
        .map(|w| {
            let ((f0, r0), (f1, r1)) = (w[0], w[1]);
            if r0 == r1 {
                f0
            } else {
                f0 + (f1 - f0) * (r0 - noise_rms) / (r0 - r1)
            }
        })
        .unwrap_or(if residuals[0].1 <= noise_rms { lo } else { hi });
    Ok(ResidualAnalysis {
        cutoff_hz,
        noise_rms,
        residuals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_pass_is_minus_3_db_at_the_cutoff() {
        for (fc, fs) in [(2.0, 32.0), (6.0, 69.95), (2.0, 1000.0), (10.0, 25.0)] {
            let f = Biquad::winter_dual_pass(fc, fs).unwrap();
            let combined = f.gain(fc, fs).powi(2);
            assert!(
                (combined - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12,
                "{fc} {fs}: {combined}"
            );
            // Everywhere, the bilinear Butterworth's combined amplitude is exactly
            // 1 / (1 + (tan(pi f / fs) / K1)^4), K1 the warped single-pass cutoff; 1e-9 allows
            // for rounding in coefficients of order K1² (6e-5 at 2 Hz and 1 kHz).
            let k1 = (std::f64::consts::PI * fc / fs).tan() / dual_pass_correction();
            for r in [0.0, 0.25, 0.5, 1.5, 2.0, 3.0] {
                let fr = (r * fc).min(0.49 * fs);
                let expected = 1.0 / (1.0 + ((std::f64::consts::PI * fr / fs).tan() / k1).powi(4));
                assert!(
                    (f.gain(fr, fs).powi(2) - expected).abs() < 1e-9,
                    "{fc} {fs} {fr}: {} vs {expected}",
                    f.gain(fr, fs).powi(2)
                );
            }
        }
        // Winter's rounded constant is this exact one.
        assert!((dual_pass_correction() - 0.802).abs() < 5e-4);
    }

    #[test]
    fn single_pass_is_minus_3_db_at_its_cutoff() {
        let f = Biquad::butterworth_low_pass(5.0, 100.0).unwrap();
        assert!((f.gain(5.0, 100.0) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
    }

    #[test]
    fn a_sinusoid_comes_out_scaled_by_the_combined_gain() {
        let (fs, fc, f0) = (200.0, 10.0, 10.0);
        let x: Vec<f64> = (0..4000)
            .map(|i| (std::f64::consts::TAU * f0 * i as f64 / fs).sin())
            .collect();
        let y = zero_lag_low_pass(&x, fc, fs).unwrap();
        // Amplitude in the middle, away from edge effects: -3 dB (1/sqrt 2) to 1e-3, the
        // discretization error of reading a peak off 20 samples per period.
        let amp = y[1000..3000].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            (amp - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-3,
            "{amp}"
        );
    }

    #[test]
    fn constants_and_lines_pass_unchanged() {
        let c = vec![0.3; 50];
        for (a, b) in c.iter().zip(&zero_lag_low_pass(&c, 2.0, 32.0).unwrap()) {
            assert!((a - b).abs() < 1e-12);
        }
        // A ramp: odd reflection continues it, so only the start-up transient of the
        // constant-state initial conditions remains, decayed over the padding.
        let x: Vec<f64> = (0..200).map(|i| 0.3 + 0.01 * i as f64).collect();
        let y = zero_lag_low_pass(&x, 2.0, 32.0).unwrap();
        let worst = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6, "{worst}");
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(matches!(
            zero_lag_low_pass(&[1.0; 3], 2.0, 32.0),
            Err(FilterError::TooShort { .. })
        ));
        assert!(matches!(
            zero_lag_low_pass(&[1.0; 10], 16.0, 32.0),
            Err(FilterError::CutoffOutOfRange { .. })
        ));
        assert!(matches!(
            zero_lag_low_pass(&[1.0; 10], f64::NAN, 32.0),
            Err(FilterError::CutoffOutOfRange { .. })
        ));
        let mut x = vec![1.0; 10];
        x[4] = f64::NAN;
        assert_eq!(
            zero_lag_low_pass(&x, 2.0, 32.0),
            Err(FilterError::NotFinite { index: 4 })
        );
    }

    #[test]
    fn residual_analysis_finds_a_cutoff_between_signal_and_noise() {
        // A 1 Hz signal plus deterministic pseudo-noise: the cutoff must lie above the signal
        // and well below the Nyquist frequency.
        let fs = 100.0;
        let mut seed = 12345u64;
        let x: Vec<f64> = (0..500)
            .map(|i| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let noise = ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.02;
                (std::f64::consts::TAU * i as f64 / fs).sin() + noise
            })
            .collect();
        let r = residual_analysis(&x, fs).unwrap();
        assert!(r.cutoff_hz > 1.0 && r.cutoff_hz < 15.0, "{}", r.cutoff_hz);
        // Uniform noise of width 0.02 has RMS 0.02 / sqrt 12 = 0.0058.
        assert!((r.noise_rms - 0.0058).abs() < 0.002, "{}", r.noise_rms);
    }
}
