//! Numerical derivatives of sampled signals (docs/MODEL.md §7), and the one trapezoid
//! integral the impulses take.
//!
//! Interior samples use the three-point central formulas for non-uniform spacing, which
//! reduce to `(x[i+1] - x[i-1]) / 2h` and `(x[i+1] - 2 x[i] + x[i-1]) / h²` at a constant step.
//! The end samples take one-sided first differences for the velocity, and the end
//! second difference is the neighbour's (the three-point estimate over the first or last three
//! samples). Both are documented edge choices; at the ends of a press the body is at rest.

/// First derivative of `x` sampled at times `t` (strictly increasing, at least 2 samples).
pub fn first_derivative(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut d = vec![0.0; n];
    if n < 2 {
        return d;
    }
    d[0] = (x[1] - x[0]) / (t[1] - t[0]);
    d[n - 1] = (x[n - 1] - x[n - 2]) / (t[n - 1] - t[n - 2]);
    for i in 1..n - 1 {
        let (h1, h2) = (t[i] - t[i - 1], t[i + 1] - t[i]);
        d[i] = (h1 * h1 * (x[i + 1] - x[i]) + h2 * h2 * (x[i] - x[i - 1])) / (h1 * h2 * (h1 + h2));
    }
    d
}

/// Second derivative of `x` sampled at times `t` (strictly increasing, at least 3 samples).
pub fn second_derivative(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut d = vec![0.0; n];
    if n < 3 {
        return d;
    }
    for i in 1..n - 1 {
        let (h1, h2) = (t[i] - t[i - 1], t[i + 1] - t[i]);
        d[i] = 2.0 * ((x[i + 1] - x[i]) / h2 - (x[i] - x[i - 1]) / h1) / (h1 + h2);
    }
    d[0] = d[1];
    d[n - 1] = d[n - 2];
    d
}

/// The integral of |y| dt by trapezoids over `(t, y)` samples in time order.
pub fn abs_integral(samples: impl Iterator<Item = (f64, f64)>) -> f64 {
    let mut previous: Option<(f64, f64)> = None;
    let mut total = 0.0;
    for (t, y) in samples {
        if let Some((t0, y0)) = previous {
            total += 0.5 * (y0.abs() + y.abs()) * (t - t0);
        }
        previous = Some((t, y));
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_abs_integral_takes_trapezoids_of_the_magnitude() {
        let samples = [(0.0, 1.0), (1.0, -1.0), (3.0, 2.0)];
        assert_eq!(abs_integral(samples.into_iter()), 1.0 + 3.0);
        assert_eq!(abs_integral([(2.0, 5.0)].into_iter()), 0.0);
    }

    #[test]
    fn exact_on_quadratics_even_with_uneven_steps() {
        let t = [0.0, 0.1, 0.25, 0.3, 0.5, 0.55];
        let x: Vec<f64> = t.iter().map(|&s| 2.0 + 3.0 * s - 4.0 * s * s).collect();
        let v = first_derivative(&t, &x);
        let a = second_derivative(&t, &x);
        for i in 1..t.len() - 1 {
            assert!((v[i] - (3.0 - 8.0 * t[i])).abs() < 1e-12);
            assert!((a[i] + 8.0).abs() < 1e-9);
        }
        assert!((a[0] + 8.0).abs() < 1e-9 && (a[5] + 8.0).abs() < 1e-9);
    }

    #[test]
    fn second_order_accurate_on_a_sine() {
        // Error of the central difference is h²/6 x''' for velocity: at h = 0.01, below 2e-5.
        let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
        let x: Vec<f64> = t.iter().map(|s| s.sin()).collect();
        let v = first_derivative(&t, &x);
        let a = second_derivative(&t, &x);
        for i in 1..199 {
            assert!((v[i] - t[i].cos()).abs() < 2e-5);
            assert!((a[i] + t[i].sin()).abs() < 2e-5);
        }
    }
}
