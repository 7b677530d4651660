//! Smooth curves through key values at key times, from rest to rest: the velocity profiles
//! of simulated presses.
//!
//! - **Constant velocity** (the paper's "fairly constant angular velocity", after Dainis
//!   1974): between consecutive keys the velocity is constant; it changes at each key, and
//!   starts and ends at rest, through smoothstep edges `s(u) = 3u² - 2u³` (velocity C1,
//!   acceleration continuous, jerk finite). The plateau velocities are solved so that the
//!   curve passes through every key value exactly.
//! - **Minimum jerk** (Flash & Hogan 1985): the curve through the keys that minimizes
//!   the integral of squared jerk, starting and ending at rest with zero acceleration; it is
//!   a piecewise quintic, continuous to the fourth derivative at interior keys.

use std::fmt;

/// Which velocity profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    /// Constant velocity between keys, with smoothstep edges at most `edge_s` wide.
    ConstantVelocity {
        edge_s: f64,
    },
    MinimumJerk,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ProfileError {
    /// Key times must increase strictly; at least two keys.
    BadKnots,
    /// The linear system for the curve is singular (never for valid knots).
    Singular,
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProfileError::BadKnots => write!(
                f,
                "key times must increase strictly, with at least two keys"
            ),
            ProfileError::Singular => write!(f, "the curve's equations are singular"),
        }
    }
}

impl std::error::Error for ProfileError {}

/// A curve that can be evaluated with its first two derivatives; constant outside the keys.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    knots: Vec<f64>,
    values: Vec<f64>,
    shape: Shape,
}

#[derive(Clone, Debug, PartialEq)]
enum Shape {
    /// Edge j starts at `edges[j].0`, is `edges[j].1` wide; plateau velocities per segment.
    Plateaus {
        edges: Vec<(f64, f64)>,
        velocity: Vec<f64>,
    },
    /// Quintic coefficients per segment in `tau = t - knot`.
    Quintics(Vec<[f64; 6]>),
}

/// Gaussian elimination with partial pivoting; `a` is n x n row-major.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Result<Vec<f64>, ProfileError> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .ok_or(ProfileError::Singular)?;
        if a[pivot][col].abs() < 1e-300 {
            return Err(ProfileError::Singular);
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            if f != 0.0 {
                for k in col..n {
                    a[row][k] -= f * a[col][k];
                }
                b[row] -= f * b[col];
            }
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let s: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    Ok(x)
}

/// Smoothstep and its integral, clamped: `s(u)` rises from 0 to 1 on [0, 1].
fn smoothstep(u: f64) -> (f64, f64) {
    if u <= 0.0 {
        (0.0, 0.0)
    } else if u >= 1.0 {
        (1.0, 0.0)
    } else {
        (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u))
    }
}

/// `P(u) = integral of s from 0 to u`.
fn smoothstep_integral(u: f64) -> f64 {
    if u <= 0.0 {
        0.0
    } else if u >= 1.0 {
        0.5 + (u - 1.0)
    } else {
        u * u * u - 0.5 * u * u * u * u
    }
}

impl Curve {
    pub fn new(profile: Profile, knots: &[f64], values: &[f64]) -> Result<Curve, ProfileError> {
        if knots.len() < 2
            || knots.len() != values.len()
            || knots.windows(2).any(|w| !(w[1] > w[0]))
            || knots.iter().chain(values).any(|v| !v.is_finite())
        {
            return Err(ProfileError::BadKnots);
        }
        let shape = match profile {
            Profile::ConstantVelocity { edge_s } => Self::plateaus(knots, values, edge_s)?,
            Profile::MinimumJerk => Self::quintics(knots, values)?,
        };
        Ok(Curve {
            knots: knots.to_vec(),
            values: values.to_vec(),
            shape,
        })
    }

    fn plateaus(knots: &[f64], values: &[f64], edge_s: f64) -> Result<Shape, ProfileError> {
        let n = knots.len() - 1;
        let len = |k: usize| knots[k + 1] - knots[k];
        let edge = edge_s.max(0.0);
        // Edge 0 rises from rest inside segment 0, edge n falls to rest inside segment n - 1;
        // interior edges are centred on their key. Widths keep the edges of one segment apart.
        let mut edges = Vec::with_capacity(n + 1);
        edges.push((knots[0], edge.min(0.5 * len(0)).max(1e-9 * len(0))));
        for j in 1..n {
            let w = edge.min(0.5 * len(j - 1).min(len(j))).max(1e-9 * len(j));
            edges.push((knots[j] - 0.5 * w, w));
        }
        let w = edge.min(0.5 * len(n - 1)).max(1e-9 * len(n - 1));
        edges.push((knots[n] - w, w));
        // Velocity = sum_k c_k (s_k(t) - s_{k+1}(t)), so position - x0 = sum_k c_k (I_k - I_{k+1})
        // with I_j(t) = w_j P((t - e_j) / w_j). Match every key value.
        let integral =
            |j: usize, t: f64| edges[j].1 * smoothstep_integral((t - edges[j].0) / edges[j].1);
        let mut a = vec![vec![0.0; n]; n];
        let mut b = vec![0.0; n];
        for row in 0..n {
            let t = knots[row + 1];
            for (k, v) in a[row].iter_mut().enumerate() {
                *v = integral(k, t) - integral(k + 1, t);
            }
            b[row] = values[row + 1] - values[0];
        }
        Ok(Shape::Plateaus {
            edges,
            velocity: solve(a, b)?,
        })
    }

    fn quintics(knots: &[f64], values: &[f64]) -> Result<Shape, ProfileError> {
        let n = knots.len() - 1;
        let m = 6 * n;
        let mut a = vec![vec![0.0; m]; m];
        let mut b = vec![0.0; m];
        // Row of the d-th derivative of segment k's quintic at tau.
        let deriv = |d: usize, tau: f64| -> [f64; 6] {
            let mut r = [0.0; 6];
            for (p, v) in r.iter_mut().enumerate().skip(d) {
                let coef: f64 = ((p - d + 1)..=p).map(|x| x as f64).product();
                *v = coef * tau.powi((p - d) as i32);
            }
            r
        };
        let mut row = 0;
        let put = |a: &mut Vec<Vec<f64>>, row: usize, k: usize, r: [f64; 6], sign: f64| {
            for p in 0..6 {
                a[row][6 * k + p] += sign * r[p];
            }
        };
        for k in 0..n {
            let h = knots[k + 1] - knots[k];
            put(&mut a, row, k, deriv(0, 0.0), 1.0);
            b[row] = values[k];
            row += 1;
            put(&mut a, row, k, deriv(0, h), 1.0);
            b[row] = values[k + 1];
            row += 1;
        }
        for d in 1..=2 {
            put(&mut a, row, 0, deriv(d, 0.0), 1.0);
            row += 1;
            put(&mut a, row, n - 1, deriv(d, knots[n] - knots[n - 1]), 1.0);
            row += 1;
        }
        for k in 0..n.saturating_sub(1) {
            let h = knots[k + 1] - knots[k];
            for d in 1..=4 {
                put(&mut a, row, k, deriv(d, h), 1.0);
                put(&mut a, row, k + 1, deriv(d, 0.0), -1.0);
                row += 1;
            }
        }
        let x = solve(a, b)?;
        Ok(Shape::Quintics(
            (0..n)
                .map(|k| {
                    [
                        x[6 * k],
                        x[6 * k + 1],
                        x[6 * k + 2],
                        x[6 * k + 3],
                        x[6 * k + 4],
                        x[6 * k + 5],
                    ]
                })
                .collect(),
        ))
    }

    /// Value, first and second derivative at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (first, last) = (self.knots[0], self.knots[self.knots.len() - 1]);
        if t <= first {
            return (self.values[0], 0.0, 0.0);
        }
        if t >= last {
            return (self.values[self.values.len() - 1], 0.0, 0.0);
        }
        match &self.shape {
            Shape::Plateaus { edges, velocity } => {
                let (mut x, mut v, mut acc) = (self.values[0], 0.0, 0.0);
                for (k, c) in velocity.iter().enumerate() {
                    let (e0, e1) = (edges[k], edges[k + 1]);
                    let (s0, ds0) = smoothstep((t - e0.0) / e0.1);
                    let (s1, ds1) = smoothstep((t - e1.0) / e1.1);
                    x += c
                        * (e0.1 * smoothstep_integral((t - e0.0) / e0.1)
                            - e1.1 * smoothstep_integral((t - e1.0) / e1.1));
                    v += c * (s0 - s1);
                    acc += c * (ds0 / e0.1 - ds1 / e1.1);
                }
                (x, v, acc)
            }
            Shape::Quintics(coef) => {
                let k = self
                    .knots
                    .partition_point(|&x| x <= t)
                    .saturating_sub(1)
                    .min(coef.len() - 1);
                let (c, tau) = (&coef[k], t - self.knots[k]);
                let x = c.iter().rev().fold(0.0, |acc, &ci| acc * tau + ci);
                let v = c[1]
                    + tau
                        * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
                let a = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
                (x, v, a)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KNOTS: [f64; 4] = [0.0, 1.5, 2.0, 4.0];
    const VALUES: [f64; 4] = [1.0, -0.5, 0.3, 2.0];

    fn check_passes_through_keys_from_rest(c: &Curve) {
        for (t, x) in KNOTS.iter().zip(VALUES) {
            assert!(
                (c.eval(*t).0 - x).abs() < 1e-12,
                "at {t}: {} vs {x}",
                c.eval(*t).0
            );
        }
        for t in [KNOTS[0], KNOTS[3]] {
            let (_, v, a) = c.eval(t);
            assert!(v.abs() < 1e-9 && a.abs() < 1e-6);
        }
    }

    /// Derivatives agree with central differences (step 1e-5: truncation error ~1e-10 times
    /// the third derivative). Sample times avoid the ends of the smoothstep edges, where the
    /// jerk jumps and a central difference of the velocity errs by ~3 c h / w².
    fn check_derivatives(c: &Curve) {
        let h = 1e-5;
        for k in 0..400 {
            let t = 0.0037 + k as f64 * 0.01;
            let (xm, vm, _) = c.eval(t - h);
            let (_, v, a) = c.eval(t);
            let (xp, vp, _) = c.eval(t + h);
            assert!((v - (xp - xm) / (2.0 * h)).abs() < 1e-6, "v at {t}");
            assert!((a - (vp - vm) / (2.0 * h)).abs() < 1e-5, "a at {t}");
        }
    }

    #[test]
    fn constant_velocity_plateaus() {
        let c = Curve::new(Profile::ConstantVelocity { edge_s: 0.3 }, &KNOTS, &VALUES).unwrap();
        check_passes_through_keys_from_rest(&c);
        check_derivatives(&c);
        // Inside the last segment, away from its edges, the velocity is constant.
        let (v1, v2) = (c.eval(2.6).1, c.eval(3.3).1);
        assert!((v1 - v2).abs() < 1e-12 && c.eval(2.6).2.abs() < 1e-12);
    }

    #[test]
    fn minimum_jerk_is_a_smooth_quintic_spline() {
        let c = Curve::new(Profile::MinimumJerk, &KNOTS, &VALUES).unwrap();
        check_passes_through_keys_from_rest(&c);
        check_derivatives(&c);
        // One segment from rest to rest is the classic 10-15-6 polynomial.
        let single = Curve::new(Profile::MinimumJerk, &[0.0, 2.0], &[0.0, 1.0]).unwrap();
        let u: f64 = 0.3;
        assert!(
            (single.eval(0.6).0 - (10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5))).abs()
                < 1e-12
        );
    }

    #[test]
    fn bad_knots_are_errors() {
        assert_eq!(
            Curve::new(Profile::MinimumJerk, &[0.0], &[1.0]),
            Err(ProfileError::BadKnots)
        );
        assert_eq!(
            Curve::new(Profile::MinimumJerk, &[0.0, 0.0], &[1.0, 2.0]),
            Err(ProfileError::BadKnots)
        );
        assert_eq!(
            Curve::new(Profile::MinimumJerk, &[0.0, f64::NAN], &[1.0, 2.0]),
            Err(ProfileError::BadKnots)
        );
    }
}
