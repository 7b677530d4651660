//! The sampling clock of a trial (docs/INPUT.md, "Time").
//!
//! Cameras and motion capture sample at a uniform rate, but the times people have are often
//! that clock seen through rounding: a spreadsheet or exporter that writes 240 frames/s to
//! the millisecond gives steps of 4 and 5 ms, and 32 frames/s to 0.01 s gives 30 and 40 ms.
//! Differentiating those times as they are multiplies the rounding into the accelerations
//! (a 1 ms error in a 4.2 ms step is 24 %). [`regularize`] recognizes such a clock and
//! rebuilds it; frames missing from it (dropped rows) are found too, for the caller to treat
//! as gaps. A clock that is really non-uniform is left for [`resample_uniform`], which
//! interpolates the coordinates onto a uniform clock with a natural cubic spline, so that the
//! filter (which assumes uniform sampling) and the derivatives see a uniform grid.

use crate::statistics::upper_median;

/// The nominal frame rates that are not whole numbers: the NTSC video rates 24, 30, 60 and
/// 120 x 1000/1001 frames/s. A fitted rate within `NOMINAL_RATE_TOLERANCE` of one of these,
/// or of a whole number (every other camera and motion-capture rate), is taken to be it.
pub const NOMINAL_RATES_HZ: [f64; 4] = [
    24000.0 / 1001.0,
    30000.0 / 1001.0,
    60000.0 / 1001.0,
    120000.0 / 1001.0,
];

/// Relative distance from a nominal rate within which the fitted rate is snapped to it.
pub const NOMINAL_RATE_TOLERANCE: f64 = 0.002;

/// Steps that vary by less than this fraction of the median step count as uniform.
pub const UNIFORM_TOLERANCE: f64 = 1e-6;

/// What [`regularize`] found.
#[derive(Clone, Debug, PartialEq)]
pub enum Clock {
    /// A uniform clock: `time_s[j] = start_s + j / rate_hz` for frames `j = 0..frames`; the
    /// sample `k` of the input is frame `frame_of_sample[k]` (consecutive unless frames were
    /// dropped).
    Uniform {
        start_s: f64,
        rate_hz: f64,
        frames: usize,
        frame_of_sample: Vec<usize>,
        /// The rounding quantum the input times show, s (None: not rounded, or not decimal).
        quantum_s: Option<f64>,
        /// Largest change from the input times, s.
        largest_change_s: f64,
    },
    /// The steps vary more than rounding explains.
    Irregular {
        smallest_step_s: f64,
        largest_step_s: f64,
    },
}

impl Clock {
    /// The times of the uniform clock, if it is one.
    pub fn times(&self) -> Option<Vec<f64>> {
        match self {
            Clock::Uniform {
                start_s,
                rate_hz,
                frames,
                ..
            } => Some((0..*frames).map(|j| start_s + j as f64 / rate_hz).collect()),
            Clock::Irregular { .. } => None,
        }
    }

    /// Frames of the uniform clock with no sample (dropped), in order.
    pub fn dropped_frames(&self) -> Vec<usize> {
        match self {
            Clock::Uniform {
                frames,
                frame_of_sample,
                ..
            } => {
                let mut have = vec![false; *frames];
                frame_of_sample.iter().for_each(|&j| have[j] = true);
                (0..*frames).filter(|&j| !have[j]).collect()
            }
            Clock::Irregular { .. } => Vec::new(),
        }
    }
}

/// The coarsest decimal quantum (1 s, 0.1 s, ... 1 ns) of which every time is a multiple.
pub fn decimal_quantum(time_s: &[f64]) -> Option<f64> {
    (0..=9).map(|m| 10f64.powi(-m)).find(|&q| {
        time_s.iter().all(|&t| {
            let units = t / q;
            (units - units.round()).abs() <= 1e-6 + 1e-12 * units.abs()
        })
    })
}

/// Least-squares line `t = a + b m` through the points (m, t).
fn fit_line(m: &[f64], t: &[f64]) -> (f64, f64) {
    let n = m.len() as f64;
    let (mm, tm) = (m.iter().sum::<f64>() / n, t.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (x, y) in m.iter().zip(t) {
        sxy += (x - mm) * (y - tm);
        sxx += (x - mm) * (x - mm);
    }
    let b = sxy / sxx;
    (tm - b * mm, b)
}

fn largest_residual(m: &[f64], t: &[f64], a: f64, b: f64) -> f64 {
    m.iter()
        .zip(t)
        .map(|(x, y)| (y - a - b * x).abs())
        .fold(0.0, f64::max)
}

/// Recognizes a uniform clock, possibly rounded and with dropped frames, in strictly
/// increasing times (at least 3).
///
/// With `h` the median step, every sample gets the frame number `m = round((t - t0) / h)`;
/// the clock is uniform if those numbers increase and a straight line `t = a + m / rate`
/// passes within the rounding of every time: 0.6 of the decimal quantum the times are written
/// to (half a quantum is the rounding itself; the rest allows for the fit), or
/// `UNIFORM_TOLERANCE` of a step if they are not written to a decimal quantum coarser than
/// the steps allow. The rate is then snapped to a nominal one (`NOMINAL_RATES_HZ` or a whole
/// number) and the start to the first time when the line still passes within that bound.
pub fn regularize(time_s: &[f64]) -> Clock {
    let n = time_s.len();
    let steps: Vec<f64> = time_s.windows(2).map(|w| w[1] - w[0]).collect();
    let (lo, hi) = steps
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &d| {
            (lo.min(d), hi.max(d))
        });
    let irregular = Clock::Irregular {
        smallest_step_s: lo,
        largest_step_s: hi,
    };
    if n < 3 || !(lo > 0.0) {
        return irregular;
    }
    // The step: the mean of the steps near the median, 0.4 to 1.6 times it (rounding makes
    // steps of 4 and 5 ms at 240 frames/s, whose median is 4, and of 10 and 20 ms at 60
    // frames/s written to 0.01 s, whose median is 20), leaving out dropped frames (steps of
    // 2 h or more, at least 1.67 times the median).
    let median_step = upper_median(steps.clone()).unwrap_or(f64::NAN);
    let near: Vec<f64> = steps
        .iter()
        .copied()
        .filter(|d| *d >= 0.4 * median_step && *d <= 1.6 * median_step)
        .collect();
    let mut b = near.iter().sum::<f64>() / near.len() as f64;
    // A quantum up to the step still numbers the frames unambiguously (60 frames/s written
    // to 0.01 s gives steps of 10 and 20 ms).
    let quantum_s = decimal_quantum(time_s).filter(|&q| q < b);
    let tolerance = quantum_s.map_or(UNIFORM_TOLERANCE * b, |q| {
        (0.6 * q).max(UNIFORM_TOLERANCE * b)
    });
    // Frame numbers from the step, then the step from the frame numbers, twice: the second
    // pass corrects numbers that drifted over a long trial.
    let mut frame_of_sample = Vec::new();
    let mut m = Vec::new();
    let mut a = time_s[0];
    for _ in 0..2 {
        frame_of_sample = time_s
            .iter()
            .map(|t| ((t - a) / b).round().max(0.0) as usize)
            .collect();
        if frame_of_sample.windows(2).any(|w| w[1] <= w[0]) {
            return irregular;
        }
        m = frame_of_sample.iter().map(|&j| j as f64).collect();
        (a, b) = fit_line(&m, time_s);
        if !(b > 0.0) {
            return irregular;
        }
    }
    if largest_residual(&m, time_s, a, b) > tolerance {
        return irregular;
    }
    let fitted_rate = 1.0 / b;
    let nominal = NOMINAL_RATES_HZ
        .iter()
        .copied()
        .chain([fitted_rate.round()])
        .filter(|r| *r > 0.0 && (fitted_rate - r).abs() <= NOMINAL_RATE_TOLERANCE * r)
        .map(|r| {
            let step = 1.0 / r;
            let start = m.iter().zip(time_s).map(|(x, t)| t - step * x).sum::<f64>() / n as f64;
            (r, start, largest_residual(&m, time_s, start, step))
        })
        .filter(|c| c.2 <= tolerance)
        .min_by(|x, y| x.2.total_cmp(&y.2));
    let (rate_hz, start_s) = nominal.map_or((fitted_rate, a), |(r, s, _)| (r, s));
    let start_s = if largest_residual(&m, time_s, time_s[0], 1.0 / rate_hz) <= tolerance {
        time_s[0]
    } else {
        start_s
    };
    let largest_change_s = largest_residual(&m, time_s, start_s, 1.0 / rate_hz);
    Clock::Uniform {
        start_s,
        rate_hz,
        frames: frame_of_sample[n - 1] + 1,
        frame_of_sample,
        quantum_s,
        largest_change_s,
    }
}

/// A natural cubic spline through (t, x), evaluated at `at` (inside the range of t).
pub fn natural_cubic_spline(t: &[f64], x: &[f64], at: &[f64]) -> Vec<f64> {
    let n = t.len();
    if n < 3 {
        return at
            .iter()
            .map(|&s| {
                let u = if n == 2 {
                    (s - t[0]) / (t[1] - t[0])
                } else {
                    0.0
                };
                x[0] + u * (x[n - 1] - x[0])
            })
            .collect();
    }
    // Second derivatives M with M[0] = M[n-1] = 0 (natural), by the tridiagonal system
    // h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (slope[i] - slope[i-1]).
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let slope: Vec<f64> = (0..n - 1).map(|i| (x[i + 1] - x[i]) / h[i]).collect();
    let mut diag = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    for i in 1..n - 1 {
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        rhs[i] = 6.0 * (slope[i] - slope[i - 1]);
    }
    for i in 2..n - 1 {
        let w = h[i - 1] / diag[i - 1];
        diag[i] -= w * h[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    let mut second = vec![0.0; n];
    for i in (1..n - 1).rev() {
        second[i] = (rhs[i] - h[i] * second[i + 1]) / diag[i];
    }
    at.iter()
        .map(|&s| {
            let i = t.partition_point(|&ti| ti <= s).clamp(1, n - 1) - 1;
            let (a, b) = (t[i + 1] - s, s - t[i]);
            (second[i] * a.powi(3) + second[i + 1] * b.powi(3)) / (6.0 * h[i])
                + (x[i] / h[i] - second[i] * h[i] / 6.0) * a
                + (x[i + 1] / h[i] - second[i + 1] * h[i] / 6.0) * b
        })
        .collect()
}

/// The uniform clock that [`resample_uniform`] puts an irregular trial on: as many frames,
/// from the first time to the last.
pub fn uniform_times(time_s: &[f64]) -> Vec<f64> {
    let n = time_s.len();
    let (t0, t1) = (time_s[0], time_s[n - 1]);
    (0..n)
        .map(|j| t0 + (t1 - t0) * j as f64 / (n - 1).max(1) as f64)
        .collect()
}

/// Each of `series` (sampled at the irregular `time_s`) at the times `uniform_times(time_s)`,
/// by a natural cubic spline.
pub fn resample_uniform(time_s: &[f64], series: &[Vec<f64>]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let grid = uniform_times(time_s);
    let out = series
        .iter()
        .map(|x| natural_cubic_spline(time_s, x, &grid))
        .collect();
    (grid, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rounded(rate: f64, n: usize, quantum: f64, start: f64) -> Vec<f64> {
        (0..n)
            .map(|k| ((start + k as f64 / rate) / quantum).round() * quantum)
            .collect()
    }

    #[test]
    fn rebuilds_rounded_clocks_at_their_nominal_rate() {
        for (rate, q) in [
            (240.0, 1e-3),
            (32.0, 1e-2),
            (30000.0 / 1001.0, 1e-3),
            (120.0, 1e-4),
            (60.0, 1e-2),
        ] {
            let t = rounded(rate, 500, q, 0.0);
            let c = regularize(&t);
            let Clock::Uniform {
                rate_hz,
                start_s,
                frames,
                quantum_s,
                largest_change_s,
                ..
            } = &c
            else {
                panic!("{rate} Hz rounded to {q} s: {c:?}");
            };
            assert_eq!((*rate_hz, *start_s, *frames), (rate, 0.0, 500), "{rate}");
            assert!((quantum_s.unwrap() - q).abs() < 1e-15, "{quantum_s:?}");
            assert!(*largest_change_s <= 0.5 * q + 1e-12 && *largest_change_s > 0.1 * q);
            let times = c.times().unwrap();
            assert!((times[499] - 499.0 / rate).abs() < 1e-12);
            assert!(c.dropped_frames().is_empty());
        }
    }

    #[test]
    fn an_odd_rate_is_kept_as_fitted() {
        // 41.3 frames/s is no nominal rate: the fitted rate is kept, within rounding.
        let t = rounded(41.3, 400, 1e-3, 0.25);
        let Clock::Uniform { rate_hz, .. } = regularize(&t) else {
            panic!()
        };
        assert!(
            (rate_hz - 41.3).abs() < 1e-3 && rate_hz != 41.0,
            "{rate_hz}"
        );
    }

    #[test]
    fn dropped_frames_are_found() {
        let mut t = rounded(100.0, 50, 1e-3, 1.0);
        t.remove(20);
        t.remove(20);
        let c = regularize(&t);
        assert_eq!(c.dropped_frames(), vec![20, 21]);
        let Clock::Uniform {
            frames, start_s, ..
        } = c
        else {
            panic!()
        };
        assert_eq!((frames, start_s), (50, 1.0));
    }

    #[test]
    fn jittered_clocks_are_irregular() {
        let mut t = vec![0.0];
        let mut state = 7u64;
        for _ in 0..100 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            t.push(t.last().unwrap() + 0.025 + 0.012 * u);
        }
        assert!(matches!(regularize(&t), Clock::Irregular { .. }));
        // Exact uniform times (not decimal) stay exactly as they are.
        let exact: Vec<f64> = (0..90).map(|k| k as f64 / 3.0).collect();
        let c = regularize(&exact);
        let Clock::Uniform {
            rate_hz,
            largest_change_s,
            quantum_s,
            ..
        } = &c
        else {
            panic!()
        };
        assert_eq!((*rate_hz, *quantum_s), (3.0, None));
        assert!(*largest_change_s < 1e-12);
    }

    #[test]
    fn spline_reproduces_cubics_inside_and_lines_exactly() {
        let t = [0.0, 0.3, 0.35, 0.9, 1.2, 1.6, 2.0];
        let line: Vec<f64> = t.iter().map(|s| 2.0 - 3.0 * s).collect();
        let at = [0.1, 0.5, 1.9];
        let y = natural_cubic_spline(&t, &line, &at);
        for (s, v) in at.iter().zip(&y) {
            assert!((v - (2.0 - 3.0 * s)).abs() < 1e-12);
        }
        // A smooth signal on an irregular grid comes back close to the truth.
        let t: Vec<f64> = (0..60)
            .map(|k| k as f64 * 0.03 + 0.004 * ((k * 7) % 5) as f64)
            .collect();
        let x: Vec<f64> = t.iter().map(|s| (2.0 * s).sin()).collect();
        let (grid, out) = resample_uniform(&t, &[x]);
        assert_eq!(grid.len(), 60);
        assert!((grid[1] - grid[0] - (t[59] - t[0]) / 59.0).abs() < 1e-12);
        for (g, v) in grid.iter().zip(&out[0]).skip(3).take(50) {
            assert!((v - (2.0 * g).sin()).abs() < 1e-5, "{g}: {v}");
        }
    }

    /// `t` with sample `k` moved by `dt` seconds.
    fn moved(mut t: Vec<f64>, k: usize, dt: f64) -> Vec<f64> {
        t[k] += dt;
        t
    }

    #[test]
    fn every_ntsc_rate_is_snapped_to_exactly() {
        // 24000/1001 is also within 0.2 % of 24 frames/s: over 300 frames the residual
        // decides, and only the NTSC rate fits within the rounding.
        for rate in NOMINAL_RATES_HZ {
            let c = regularize(&rounded(rate, 300, 1e-4, 0.0));
            let Clock::Uniform { rate_hz, .. } = c else {
                panic!("{rate}: {c:?}")
            };
            assert_eq!(rate_hz, rate);
        }
    }

    #[test]
    fn too_few_times_are_no_clock_and_three_are_enough() {
        assert_eq!(
            regularize(&[0.0, 0.5]),
            Clock::Irregular {
                smallest_step_s: 0.5,
                largest_step_s: 0.5
            }
        );
        let c = regularize(&[0.0, 0.5, 1.0]);
        let Clock::Uniform {
            start_s,
            rate_hz,
            frames,
            ref frame_of_sample,
            quantum_s,
            largest_change_s,
        } = c
        else {
            panic!("{c:?}")
        };
        assert_eq!(
            (start_s, rate_hz, frames, frame_of_sample.clone()),
            (0.0, 2.0, 3, vec![0, 1, 2])
        );
        // Times written to 0.1 s, a fifth of the step: that is the rounding they show.
        assert!((quantum_s.unwrap() - 0.1).abs() < 1e-15, "{quantum_s:?}");
        assert_eq!(largest_change_s, 0.0);
    }

    #[test]
    fn a_quantum_up_to_a_step_is_rounding_and_beyond_it_is_not() {
        // Whole seconds, 2 s apart: a quantum of 1 s is finer than the step, so it is the
        // rounding (of a clock that is exact anyway).
        let c = regularize(&[0.0, 2.0, 4.0, 6.0, 8.0]);
        let Clock::Uniform {
            rate_hz,
            frames,
            quantum_s,
            largest_change_s,
            ..
        } = c
        else {
            panic!("{c:?}")
        };
        assert_eq!(
            (rate_hz, frames, quantum_s, largest_change_s),
            (0.5, 5, Some(1.0), 0.0)
        );
        // Whole seconds 1 s apart: the quantum is the step, no rounding is seen.
        let Clock::Uniform { quantum_s, .. } = regularize(&[0.0, 1.0, 2.0, 3.0]) else {
            panic!()
        };
        assert_eq!(quantum_s, None);
        // 60 frames/s written to 0.01 s: steps of 10 and 20 ms around 16.7 ms, a quantum of
        // 0.6 step, still numbers the frames unambiguously: rebuilt, not taken for a 100
        // frames/s clock with frames dropped.
        let c = regularize(&rounded(60.0, 60, 1e-2, 0.0));
        let Clock::Uniform {
            rate_hz,
            frames,
            quantum_s,
            ..
        } = c
        else {
            panic!("{c:?}")
        };
        assert_eq!((rate_hz, frames), (60.0, 60));
        assert!((quantum_s.unwrap() - 0.01).abs() < 1e-15);
    }

    #[test]
    fn a_clock_that_starts_before_zero_is_rebuilt() {
        // Times from a trigger start negative; the first frame numbers are then from t - t0.
        let c = regularize(&rounded(240.0, 200, 1e-3, -0.5));
        let Clock::Uniform {
            start_s,
            rate_hz,
            frames,
            ..
        } = c
        else {
            panic!("{c:?}")
        };
        assert_eq!((start_s, rate_hz, frames), (-0.5, 240.0, 200));
    }

    #[test]
    fn unix_times_to_the_millisecond_have_a_millisecond_quantum() {
        // At 1.7e9 s a double holds a time to 0.24 µs, 2.4e-4 of a millisecond: beyond the
        // absolute 1e-6 of a unit, within the relative 1e-12 of the value.
        let t = rounded(240.0, 100, 1e-3, 1.7e9);
        let q = decimal_quantum(&t).unwrap();
        assert!((q - 1e-3).abs() < 1e-18, "{q}");
        // Whole seconds and tenths are not (the steps are 4 and 5 ms).
        assert_eq!(decimal_quantum(&[0.0, 0.004, 0.25]), Some(1e-3));
        assert_eq!(decimal_quantum(&[0.0, 1.0, 7.0]), Some(1.0));
        assert_eq!(decimal_quantum(&[0.0, 1.0 / 3.0]), None);
    }

    #[test]
    fn the_tolerance_is_the_rounding_or_a_millionth_of_a_step() {
        // Rounded to 1 ms, 0.6 ms is allowed: sample 100 (416.667 ms, written 417) moved by
        // a further 1 ms is 1.33 ms off the line, a real departure.
        let t = moved(rounded(240.0, 200, 1e-3, 0.0), 100, 1e-3);
        assert!(matches!(regularize(&t), Clock::Irregular { .. }));
        // Written to the nanosecond, the floor of 1e-6 of the 4.17 ms step (4.2 ns) applies:
        // a sample 1 µs off is a departure.
        let t = moved(rounded(240.0, 200, 1e-9, 0.0), 100, 1e-6);
        assert_eq!(decimal_quantum(&t), Some(10f64.powi(-9)));
        assert!(matches!(regularize(&t), Clock::Irregular { .. }));
        // Not written to a decimal quantum (steps of 1/3 s): 1e-6 of the step is 0.33 µs; a
        // sample 0.1 µs off is within it, 1 µs off is not.
        let exact: Vec<f64> = (0..90).map(|k| k as f64 / 3.0).collect();
        let c = regularize(&moved(exact.clone(), 40, 1e-7));
        let Clock::Uniform {
            rate_hz,
            largest_change_s,
            ..
        } = c
        else {
            panic!("{c:?}")
        };
        assert_eq!(rate_hz, 3.0);
        assert!((largest_change_s - 1e-7).abs() < 1e-9, "{largest_change_s}");
        assert!(matches!(
            regularize(&moved(exact, 40, 1e-6)),
            Clock::Irregular { .. }
        ));
    }

    #[test]
    fn only_rates_within_the_snap_window_are_snapped() {
        // Three samples 17 and 16 ms apart fit 1/16.5 ms = 60.6 frames/s; 61 and 59.94 frames/s
        // pass within the 1 ms rounding too, but they are 0.6 % and 1.1 % away, outside the
        // 0.2 % window: the fitted rate is kept.
        let c = regularize(&[0.0, 0.017, 0.033]);
        let Clock::Uniform {
            rate_hz, start_s, ..
        } = c
        else {
            panic!("{c:?}")
        };
        assert!((rate_hz - 1.0 / 0.0165).abs() < 1e-9, "{rate_hz}");
        assert_eq!(start_s, 0.0);
    }

    #[test]
    fn splines_of_few_points_and_a_bump() {
        // One point: constant; two: the straight line between them.
        assert_eq!(
            natural_cubic_spline(&[1.0], &[5.0], &[1.0, 1.2]),
            [5.0, 5.0]
        );
        assert_eq!(
            natural_cubic_spline(&[1.0, 3.0], &[1.0, 5.0], &[1.5, 2.5]),
            [2.0, 4.0]
        );
        // Three points (0, 0), (1, 1), (2, 0): the natural spline has M1 = -3 (from
        // 2 (1 + 1) M1 = 6 (-1 - 1)), so at 0.5 it is -3/8/6 + 1.5 x 0.5 = 0.6875.
        assert_eq!(
            natural_cubic_spline(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], &[0.5, 1.0, 1.5]),
            [0.6875, 1.0, 0.6875]
        );
    }

    #[test]
    fn uniform_times_span_the_trial_from_its_first_time() {
        // As many frames as times, from the first to the last, whatever the start.
        assert_eq!(uniform_times(&[1.0, 1.5, 3.0]), [1.0, 2.0, 3.0]);
        assert_eq!(uniform_times(&[2.0]), [2.0]);
    }
}
