//! Clamped B-splines of degree 5 on [0, T] with one knot of multiplicity 3 at the time of
//! greatest hip flexion: the transcription of the optimal press (see the parent module).
//!
//! Basis functions and their first two derivatives by the Cox-de Boor recurrence as in
//! Piegl & Tiller, *The NURBS Book* (1997), algorithms A2.1 (span) and A2.3 (derivatives).

/// Degree of the splines: quintic, so that rest with zero acceleration at both ends leaves
/// the jerk free, as in the baseline (`bench/ocp/optimal_press.py`).
pub const DEGREE: usize = 5;

/// A knot vector: `DEGREE + 1` zeros, uniform interior knots on [0, t_g] and on [t_g, T]
/// with `t_g` three times (so the splines are C² there: accelerations, hence torques, stay
/// continuous), `DEGREE + 1` times T.
#[derive(Clone, Debug, PartialEq)]
pub struct Knots {
    pub t: Vec<f64>,
}

/// The values, first and second derivatives of the `DEGREE + 1` basis functions that do not
/// vanish at one time, with the index of the first of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalBasis {
    pub first: usize,
    pub ders: [[f64; DEGREE + 1]; 3],
}

impl Knots {
    /// `spans_before` uniform knot spans on [0, t_g], `spans_after` on [t_g, T].
    pub fn with_triple_knot(t_g: f64, total: f64, spans_before: usize, spans_after: usize) -> Self {
        let mut t = vec![0.0; DEGREE + 1];
        t.extend((1..spans_before).map(|k| t_g * k as f64 / spans_before as f64));
        t.extend([t_g; 3]);
        t.extend((1..spans_after).map(|k| t_g + (total - t_g) * k as f64 / spans_after as f64));
        t.extend([total; DEGREE + 1]);
        Knots { t }
    }

    /// Number of control points (basis functions).
    pub fn len(&self) -> usize {
        self.t.len() - DEGREE - 1
    }

    pub fn end(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// The Greville abscissa of control point `k` (the mean of its `DEGREE` inner knots):
    /// where a control point "sits" in time, for building starting guesses.
    pub fn greville(&self, k: usize) -> f64 {
        self.t[k + 1..=k + DEGREE].iter().sum::<f64>() / DEGREE as f64
    }

    /// The knot span `[t_s, t_{s+1})` holding `x` (the last non-empty one at the end).
    fn span(&self, x: f64) -> usize {
        let n = self.len();
        if x >= self.t[n] {
            return n - 1;
        }
        // The largest s with t_s <= x < t_{s+1}: that span has positive length.
        (self.t.partition_point(|&k| k <= x) - 1).clamp(DEGREE, n - 1)
    }

    /// The non-vanishing basis functions and their derivatives at `x` (clamped to [0, T]).
    pub fn basis(&self, x: f64) -> LocalBasis {
        const P: usize = DEGREE;
        let x = x.clamp(0.0, self.end());
        let s = self.span(x);
        let t = &self.t;
        // ndu: basis values (upper triangle incl. diagonal) and knot differences (lower).
        let mut ndu = [[0.0; P + 1]; P + 1];
        let (mut left, mut right) = ([0.0; P + 1], [0.0; P + 1]);
        ndu[0][0] = 1.0;
        for j in 1..=P {
            left[j] = x - t[s + 1 - j];
            right[j] = t[s + j] - x;
            let mut saved = 0.0;
            for r in 0..j {
                ndu[j][r] = right[r + 1] + left[j - r];
                let temp = ndu[r][j - 1] / ndu[j][r];
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }
        let mut ders = [[0.0; P + 1]; 3];
        for j in 0..=P {
            ders[0][j] = ndu[j][P];
        }
        for r in 0..=P {
            let (mut s1, mut s2) = (0usize, 1usize);
            let mut a = [[0.0; P + 1]; 2];
            a[0][0] = 1.0;
            for k in 1..=2 {
                let mut d = 0.0;
                let (rk, pk) = (r as isize - k as isize, P - k);
                if r >= k {
                    a[s2][0] = a[s1][0] / ndu[pk + 1][rk as usize];
                    d = a[s2][0] * ndu[rk as usize][pk];
                }
                let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
                let j2 = if r as isize - 1 <= pk as isize {
                    k - 1
                } else {
                    P - r
                };
                for j in j1..=j2 {
                    let idx = (rk + j as isize) as usize;
                    a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                    d += a[s2][j] * ndu[idx][pk];
                }
                if r <= pk {
                    a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
                    d += a[s2][k] * ndu[r][pk];
                }
                ders[k][r] = d;
                std::mem::swap(&mut s1, &mut s2);
            }
        }
        // Multiply by p!/(p-k)!.
        let mut f = P as f64;
        for k in 1..=2 {
            for v in ders[k].iter_mut() {
                *v *= f;
            }
            f *= (P - k) as f64;
        }
        LocalBasis { first: s - P, ders }
    }

    /// The value and first two derivatives at `x` of the spline with control points `c`.
    pub fn eval(&self, c: &[f64], x: f64) -> [f64; 3] {
        let b = self.basis(x);
        [0, 1, 2].map(|d| (0..=DEGREE).map(|j| b.ders[d][j] * c[b.first + j]).sum())
    }

    /// The control points on the finer knot vector `finer` (holding every knot of this one,
    /// with multiplicities) of the same spline: Boehm's knot insertion (Piegl & Tiller,
    /// algorithm A5.1), one knot at a time.
    pub fn refine(&self, c: &[f64], finer: &Knots) -> Vec<f64> {
        const P: usize = DEGREE;
        let (mut t, mut c) = (self.t.clone(), c.to_vec());
        let mut have = 0;
        for &u in &finer.t {
            if have < t.len() && t[have] == u {
                have += 1;
                continue;
            }
            // Insert u after the last knot <= u: span k, t_k <= u < t_{k+1}.
            let k = t.partition_point(|&x| x <= u) - 1;
            let mut q = Vec::with_capacity(c.len() + 1);
            for i in 0..=c.len() {
                q.push(if i + P <= k {
                    c[i]
                } else if i > k {
                    c[i - 1]
                } else {
                    let a = (u - t[i]) / (t[i + P] - t[i]);
                    a * c[i] + (1.0 - a) * c[i - 1]
                });
            }
            t.insert(k + 1, u);
            c = q;
            have += 1;
        }
        c
    }

    /// The knot spans of positive length, as (start, end).
    pub fn spans(&self) -> Vec<(f64, f64)> {
        self.t
            .windows(2)
            .filter(|w| w[1] > w[0])
            .map(|w| (w[0], w[1]))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn knots() -> Knots {
        Knots::with_triple_knot(1.9, 5.5, 4, 7)
    }

    #[test]
    fn basis_is_a_partition_of_unity_with_matching_derivatives() {
        let k = knots();
        assert_eq!(k.len(), 4 + 7 + 7);
        for x in [0.0, 0.3, 1.9, 1.95, 3.3, 5.5] {
            let b = k.basis(x);
            let sums = b.ders.map(|d| d.iter().sum::<f64>());
            assert!(
                (sums[0] - 1.0).abs() < 1e-14 && sums[1].abs() < 1e-9 && sums[2].abs() < 1e-7,
                "{x}: {sums:?}"
            );
        }
    }

    #[test]
    fn derivatives_match_differences() {
        let k = knots();
        let c: Vec<f64> = (0..k.len())
            .map(|i| ((i * 7) % 5) as f64 + 0.1 * i as f64)
            .collect();
        for x in [0.2, 1.0, 1.899, 1.901, 2.7, 5.3] {
            let h = 1e-5;
            let (p, m, v) = (k.eval(&c, x + h), k.eval(&c, x - h), k.eval(&c, x));
            assert!(
                ((p[0] - m[0]) / (2.0 * h) - v[1]).abs() < 1e-6 * (1.0 + v[1].abs()),
                "{x}"
            );
            assert!(
                ((p[1] - m[1]) / (2.0 * h) - v[2]).abs() < 1e-5 * (1.0 + v[2].abs()),
                "{x}"
            );
        }
    }

    #[test]
    fn refinement_keeps_the_spline() {
        // Halving every span of [0, t_g] and [t_g, T] inserts a knot in each: the finer
        // spline with the refined control points is the same function.
        let (coarse, fine) = (knots(), Knots::with_triple_knot(1.9, 5.5, 8, 14));
        let c: Vec<f64> = (0..coarse.len())
            .map(|i| ((i * 7) % 5) as f64 + 0.1 * i as f64)
            .collect();
        let f = coarse.refine(&c, &fine);
        assert_eq!(f.len(), fine.len());
        for k in 0..=110 {
            let x = 5.5 * k as f64 / 110.0;
            let (a, b) = (coarse.eval(&c, x), fine.eval(&f, x));
            for d in 0..3 {
                assert!((a[d] - b[d]).abs() < 1e-9 * (1.0 + a[d].abs()), "{x} {d}");
            }
        }
    }

    #[test]
    fn clamped_ends_interpolate_and_rest() {
        // Three equal control points at each end: the spline starts and ends at them with
        // zero velocity and acceleration.
        let k = knots();
        let n = k.len();
        let mut c = vec![0.3; n];
        for (i, v) in c.iter_mut().enumerate().skip(3).take(n - 6) {
            *v = 1.0 + i as f64;
        }
        c[n - 3..].fill(3.0);
        let (a, b) = (k.eval(&c, 0.0), k.eval(&c, 5.5));
        assert!((a[0] - 0.3).abs() < 1e-14 && a[1].abs() < 1e-12 && a[2].abs() < 1e-10);
        assert!((b[0] - 3.0).abs() < 1e-14 && b[1].abs() < 1e-12 && b[2].abs() < 1e-10);
    }
}
