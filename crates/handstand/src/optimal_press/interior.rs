//! A dense convex quadratic program solved by Mehrotra's predictor-corrector interior-point
//! method (Nocedal & Wright, *Numerical Optimization*, 2nd ed., 2006, §16.6, Algorithm 16.4):
//!
//! ```text
//! minimize 1/2 x^T G x + c^T x   subject to   a_i^T x + s_i = b_i,  s >= 0
//! ```
//!
//! with G symmetric positive definite. Each iteration factors the normal matrix
//! `G + A^T (S^-1 Lambda) A` once (Cholesky) and solves with it twice, for the predictor
//! (affine-scaling) step and for the corrector. The start need not be feasible.
//!
//! Why a second QP solver: the epigraph QPs of the minimax objectives have a row per check
//! value (a thousand and more) and many of them pass through the solution (the capped torque
//! holds over spans). Without a working set from a previous step (the refinement's solve, on
//! a transcription no step has seen) the active-set method (`qp`) adds and drops them one at
//! a time, thousands of steps on the refinement's 112 spans, and cycles at the degenerate
//! vertices; an interior point takes the same few tens of iterations whatever the rows.
//! Where a working set is known the active-set method is the faster, and is used.

use super::qp::{cholesky, cholesky_solve, QpError, QpSolution, Row};

/// Stops when the residuals of stationarity and of the rows, and the mean complementarity,
/// are all below this, relative to the sizes of `c`, `b` and the objective's terms.
const TOLERANCE: f64 = 1e-12;

/// Iterations before giving up (the method needs 15-40 on the press's QPs).
const MAX_ITERATIONS: usize = 200;

/// `A^T v` for the sparse rows.
fn transpose_times(rows: &[Row], v: &[f64], n: usize) -> Vec<f64> {
    let mut out = vec![0.0; n];
    for (r, &vi) in rows.iter().zip(v) {
        for (&k, &a) in r.idx.iter().zip(&r.coef) {
            out[k] += a * vi;
        }
    }
    out
}

/// The largest step in (0, 1] along `d` that keeps every `v + alpha d` non-negative.
fn step_to_boundary(v: &[f64], d: &[f64]) -> f64 {
    v.iter()
        .zip(d)
        .filter(|(_, &di)| di < 0.0)
        .fold(1.0f64, |a, (&vi, &di)| a.min(-vi / di))
}

/// The Newton step of the perturbed KKT conditions, with the normal matrix's factor `l`:
/// `(G + A^T D A) dx = -r_d - A^T D (r_p - r_c / lambda)`, `D = lambda / s`, then
/// `dlambda = D (A dx + r_p - r_c / lambda)` and `ds = -(r_c + s dlambda) / lambda`.
struct Newton<'a> {
    rows: &'a [Row],
    l: Vec<f64>,
    n: usize,
    s: &'a [f64],
    lambda: &'a [f64],
    r_d: Vec<f64>,
    r_p: Vec<f64>,
}

impl<'a> Newton<'a> {
    /// The system at `(s, lambda)` with the residuals `(r_d, r_p)`: the normal matrix's lower
    /// triangle (all that `cholesky` reads), each pair of a row's entries once, a pair on
    /// one unknown (a row may name it twice) counted twice, then its factor.
    fn new(
        g: &[f64],
        rows: &'a [Row],
        s: &'a [f64],
        lambda: &'a [f64],
        (r_d, r_p): (Vec<f64>, Vec<f64>),
    ) -> Result<Self, QpError> {
        let n = r_d.len();
        let mut normal = g.to_vec();
        for (i, r) in rows.iter().enumerate() {
            let d = lambda[i] / s[i];
            for (p, (&a, &ca)) in r.idx.iter().zip(&r.coef).enumerate() {
                let da = d * ca;
                for (q, (&b, &cb)) in r.idx[..=p].iter().zip(&r.coef).enumerate() {
                    let twice = if q < p && a == b { 2.0 } else { 1.0 };
                    normal[a.max(b) * n + a.min(b)] += twice * da * cb;
                }
            }
        }
        let l = cholesky(&normal, n).ok_or(QpError::NotConvex)?;
        Ok(Newton {
            rows,
            l,
            n,
            s,
            lambda,
            r_d,
            r_p,
        })
    }

    fn step(&self, r_c: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (s, lambda) = (self.s, self.lambda);
        let shifted: Vec<f64> = (0..s.len())
            .map(|i| lambda[i] / s[i] * (self.r_p[i] - r_c[i] / lambda[i]))
            .collect();
        let at = transpose_times(self.rows, &shifted, self.n);
        let mut dx: Vec<f64> = self.r_d.iter().zip(&at).map(|(a, b)| -a - b).collect();
        cholesky_solve(&self.l, self.n, &mut dx);
        let dlambda: Vec<f64> = self
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| lambda[i] / s[i] * (r.dot(&dx) + self.r_p[i] - r_c[i] / lambda[i]))
            .collect();
        let ds: Vec<f64> = (0..s.len())
            .map(|i| -(r_c[i] + s[i] * dlambda[i]) / lambda[i])
            .collect();
        (dx, dlambda, ds)
    }
}

/// Solves the QP from `x0`; the solution's `working` lists the rows that bind (whose
/// multiplier is larger than their slack) and `multipliers` theirs.
pub fn solve(g: &[f64], c: &[f64], rows: &[Row], x0: Vec<f64>) -> Result<QpSolution, QpError> {
    let (n, m) = (c.len(), rows.len());
    let mut x = x0;
    let residuals = |x: &[f64], s: &[f64], lambda: &[f64]| {
        let at = transpose_times(rows, lambda, n);
        let r_d: Vec<f64> = (0..n)
            .map(|i| {
                g[i * n..(i + 1) * n]
                    .iter()
                    .zip(x)
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
                    + c[i]
                    + at[i]
            })
            .collect();
        let r_p: Vec<f64> = rows
            .iter()
            .zip(s)
            .map(|(r, si)| r.dot(x) + si - r.bound)
            .collect();
        (r_d, r_p)
    };
    let scale_c = 1.0 + c.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let scale_b = 1.0 + rows.iter().fold(0.0f64, |a, r| a.max(r.bound.abs()));
    // The start (Nocedal & Wright, p. 484): the rows' slacks at x0 and unit multipliers, moved
    // by one affine-scaling step and pushed away from zero.
    let mut s: Vec<f64> = rows
        .iter()
        .map(|r| (r.bound - r.dot(&x)).abs().max(1e-8 * scale_b))
        .collect();
    let mut lambda = vec![1.0; m];
    {
        let newton = Newton::new(g, rows, &s, &lambda, residuals(&x, &s, &lambda))?;
        let r_c: Vec<f64> = s.iter().zip(&lambda).map(|(a, b)| a * b).collect();
        let (_, dlambda, ds) = newton.step(&r_c);
        let floor = 1e-4 * scale_b.min(scale_c);
        s = s
            .iter()
            .zip(&ds)
            .map(|(a, b)| (a + b).abs().max(floor))
            .collect();
        lambda = lambda
            .iter()
            .zip(&dlambda)
            .map(|(a, b)| (a + b).abs().max(floor))
            .collect();
    }
    for _ in 0..MAX_ITERATIONS {
        let (r_d, r_p) = residuals(&x, &s, &lambda);
        let mu = s.iter().zip(&lambda).map(|(a, b)| a * b).sum::<f64>() / m.max(1) as f64;
        let worst = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if worst(&r_d) <= TOLERANCE * scale_c
            && worst(&r_p) <= TOLERANCE * scale_b
            && mu <= TOLERANCE * scale_b * scale_c
        {
            // A row binds where its multiplier outweighs its slack (their product is mu).
            let working: Vec<usize> = (0..m).filter(|&i| lambda[i] > s[i]).collect();

            return Ok(QpSolution {
                x,
                multipliers: working.iter().map(|&i| lambda[i]).collect(),
                working,
            });
        }
        let newton = Newton::new(g, rows, &s, &lambda, (r_d, r_p))?;
        // Predictor: the affine-scaling step, and how far it gets.
        let r_aff: Vec<f64> = s.iter().zip(&lambda).map(|(a, b)| a * b).collect();
        let (_, dl_aff, ds_aff) = newton.step(&r_aff);
        let alpha_aff = step_to_boundary(&s, &ds_aff).min(step_to_boundary(&lambda, &dl_aff));
        let mu_aff = (0..m)
            .map(|i| (s[i] + alpha_aff * ds_aff[i]) * (lambda[i] + alpha_aff * dl_aff[i]))
            .sum::<f64>()
            / m.max(1) as f64;
        let sigma = (mu_aff / mu).powi(3);
        // Corrector: the centring and the affine step's second-order term.
        let r_c: Vec<f64> = (0..m)
            .map(|i| s[i] * lambda[i] + ds_aff[i] * dl_aff[i] - sigma * mu)
            .collect();
        let (dx, dlambda, ds) = newton.step(&r_c);
        // Closer to the boundary as the iterates converge (N&W 16.66 with tau -> 1).
        let tau = (1.0 - mu).clamp(0.995, 1.0 - 1e-12);
        let alpha =
            (tau * step_to_boundary(&s, &ds).min(step_to_boundary(&lambda, &dlambda))).min(1.0);
        x.iter_mut().zip(&dx).for_each(|(a, b)| *a += alpha * b);
        s.iter_mut().zip(&ds).for_each(|(a, b)| *a += alpha * b);
        lambda
            .iter_mut()
            .zip(&dlambda)
            .for_each(|(a, b)| *a += alpha * b);
    }
    Err(QpError::IterationLimit)
}

#[cfg(test)]
mod tests {
    use super::super::qp::tests::{example_16_4, row};
    use super::*;

    #[test]
    fn nocedal_wright_example_16_4() {
        // The active-set method's example: the solution (1.4, 1.7), the first row binding
        // with multiplier 0.8, the others free.
        let (g, c, rows) = example_16_4();
        let s = solve(&g, &c, &rows, vec![2.0, 0.0]).unwrap();
        assert!(
            (s.x[0] - 1.4).abs() < 1e-9 && (s.x[1] - 1.7).abs() < 1e-9,
            "{:?}",
            s.x
        );
        assert_eq!(s.working, vec![0]);
        assert!((s.multipliers[0] - 0.8).abs() < 1e-9, "{:?}", s.multipliers);
    }

    #[test]
    fn a_degenerate_minimax_is_solved_as_the_active_set_method_solves_it() {
        // min z + 1e-3 |x|² + 1e-4 z² over x in [-1, 1]^3 with z >= v_k + g_k x for twelve
        // values, several through the same point: both solvers give the same solution and
        // the value rows' multipliers sum to the objective's z coefficient.
        let n = 4;
        let mut g = vec![0.0; n * n];
        (0..3).for_each(|i| g[i * n + i] = 2e-3);
        g[n * n - 1] = 2e-4;
        let c = [0.0, 0.0, 0.0, 1.0];
        let mut rows = Vec::new();
        for k in 0..12 {
            let t = k as f64 * 0.5;
            let coef = vec![t.cos(), t.sin(), 0.3 * (k % 3) as f64, -1.0];
            rows.push(row(&[0, 1, 2, 3], &coef, -((k % 4) as f64) * 0.01));
        }
        for i in 0..3 {
            rows.push(row(&[i], &[1.0], 1.0));
            rows.push(row(&[i], &[-1.0], 1.0));
        }
        let x0 = vec![0.0, 0.0, 0.0, 1.0];
        let ip = solve(&g, &c, &rows, x0.clone()).unwrap();
        let active = super::super::qp::solve(&g, &c, &rows, x0, &[], 100).unwrap();
        for i in 0..n {
            assert!(
                (ip.x[i] - active.x[i]).abs() < 1e-8,
                "{:?} {:?}",
                ip.x,
                active.x
            );
        }
        assert_eq!(ip.working, active.working);
        let sum: f64 = ip
            .multipliers
            .iter()
            .zip(&ip.working)
            .filter(|x| *x.1 < 12)
            .map(|x| x.0)
            .sum();
        assert!((sum - (1.0 + 2e-4 * ip.x[3])).abs() < 1e-9, "{sum}");
    }

    #[test]
    fn not_convex_is_refused() {
        let rows = [row(&[0], &[1.0], 1.0)];
        let g = [-1.0];
        assert_eq!(
            solve(&g, &[0.0], &rows, vec![0.0]).unwrap_err(),
            QpError::NotConvex
        );
    }
}
