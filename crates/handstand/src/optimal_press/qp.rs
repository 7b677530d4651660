//! A small dense convex quadratic program solver: the primal active-set method
//! (Nocedal & Wright, *Numerical Optimization*, 2nd ed., 2006, Algorithm 16.3) for
//!
//! ```text
//! minimize 1/2 x^T G x + c^T x   subject to   a_i^T x <= b_i
//! ```
//!
//! with G symmetric positive definite, started from a feasible point. Each step solves the
//! equality-constrained problem on the working set by the range-space (Schur complement)
//! method with an explicit G^-1, the Schur complement's Cholesky factor grown by a row as a
//! constraint joins (so each step costs O(m² + n²) for m constraints held and n unknowns).

/// One linear constraint `sum coef_k x[idx_k] <= bound`.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub idx: Vec<usize>,
    pub coef: Vec<f64>,
    pub bound: f64,
}

impl Row {
    pub fn dot(&self, x: &[f64]) -> f64 {
        self.idx
            .iter()
            .zip(&self.coef)
            .map(|(&i, c)| c * x[i])
            .sum()
    }
}

/// The solution, the working set at it and the rows' multipliers (same order).
#[derive(Clone, Debug, PartialEq)]
pub struct QpSolution {
    pub x: Vec<f64>,
    pub working: Vec<usize>,
    pub multipliers: Vec<f64>,
}

/// Why the QP was not solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QpError {
    /// G is not positive definite.
    NotConvex,
    /// The active-set iterations did not finish (cycling under rounding).
    IterationLimit,
}

/// Cholesky factor (lower, row major) of the n x n matrix `a`, or None if not positive
/// definite.
pub fn cholesky(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let s = a[i * n + j]
                - l[i * n..i * n + j]
                    .iter()
                    .zip(&l[j * n..j * n + j])
                    .map(|(x, y)| x * y)
                    .sum::<f64>();
            if i == j {
                if !(s > 0.0) {
                    return None;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    Some(l)
}

/// Solves `L L^T x = b` in place.
pub fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        b[i] = (b[i] - (0..i).map(|k| l[i * n + k] * b[k]).sum::<f64>()) / l[i * n + i];
    }
    for i in (0..n).rev() {
        b[i] = (b[i] - (i + 1..n).map(|k| l[k * n + i] * b[k]).sum::<f64>()) / l[i * n + i];
    }
}

/// `G^-1` (row major) by its Cholesky factor, or `NotConvex`: `L^-1` row by row (each row a
/// sum of the rows above, so the loops run along rows), then `G^-1 = L^-T L^-1`, the sum
/// of the outer products of `L^-1`'s rows. About `2n³/3` flops, a third of `n` solves.
fn inverse(g: &[f64], n: usize) -> Result<Vec<f64>, QpError> {
    let l = cholesky(g, n).ok_or(QpError::NotConvex)?;
    let mut l_inv = vec![0.0; n * n];
    for i in 0..n {
        let (above, rest) = l_inv.split_at_mut(i * n);
        let row = &mut rest[..n];
        for k in 0..i {
            let c = l[i * n + k];
            for (r, v) in row[..=k].iter_mut().zip(&above[k * n..=k * n + k]) {
                *r -= c * v;
            }
        }
        let d = 1.0 / l[i * n + i];
        row[..i].iter_mut().for_each(|r| *r *= d);
        row[i] = d;
    }
    let mut ginv = vec![0.0; n * n];
    for k in 0..n {
        let rk = &l_inv[k * n..=k * n + k];
        for (i, &a) in rk.iter().enumerate() {
            for (gij, b) in ginv[i * n..=i * n + i].iter_mut().zip(rk) {
                *gij += a * b;
            }
        }
    }
    for i in 0..n {
        for j in 0..i {
            ginv[j * n + i] = ginv[i * n + j];
        }
    }
    Ok(ginv)
}

/// `G^-1` by `n` solves with the Cholesky factor: `solve_v1`'s, whose rounding the SYNTHETIC
/// example presses depend on.
fn inverse_v1(g: &[f64], n: usize) -> Result<Vec<f64>, QpError> {
    let l = cholesky(g, n).ok_or(QpError::NotConvex)?;
    let mut ginv = vec![0.0; n * n];
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        cholesky_solve(&l, n, &mut e);
        for i in 0..n {
            ginv[i * n + j] = e[i];
        }
    }
    Ok(ginv)
}

/// Row `r` holds with equality at `x`, to rounding relative to its size.
fn is_active(r: &Row, x: &[f64]) -> bool {
    let scale = 1.0 + r.bound.abs() + r.coef.iter().map(|c| c.abs()).sum::<f64>();
    (r.dot(x) - r.bound).abs() <= 1e-11 * scale
}

/// Degenerate steps in a row after which rows leave by Bland's rule (anti-cycling).
const DEGENERATE_RUN: usize = 50;

/// The steps after which `solve` gives up on a QP of `n` unknowns and `rows` rows: the
/// press's QPs finish in at most a few hundred (every row in or out a few times); past this
/// the method is cycling under rounding, and the caller retries with a safer QP sooner.
pub fn step_limit(n: usize, rows: usize) -> usize {
    5 * n + rows + 100
}

/// Solves the QP from the feasible `x0`, starting with the rows of `working` that are
/// active at `x0` (a warm start), in at most `max_steps` steps (`IterationLimit` beyond).
pub fn solve(
    g: &[f64],
    c: &[f64],
    rows: &[Row],
    x0: Vec<f64>,
    working: &[usize],
    max_steps: usize,
) -> Result<QpSolution, QpError> {
    let n = c.len();
    let ginv = inverse(g, n)?;
    let mut x = x0;
    let mut w = WorkingSet::new(&ginv, n, rows);
    let mut start: Vec<usize> = working
        .iter()
        .copied()
        .filter(|&i| i < rows.len() && is_active(&rows[i], &x))
        .collect();
    start.sort_unstable();
    start.dedup();
    // A warm start's rows may have become dependent: keep an independent subset.
    for i in start {
        w.add(i);
    }
    // After a full step x minimizes on the working set, though rounding leaves p a little
    // off zero (the more, the worse conditioned G is): then the multipliers decide.
    let mut at_minimum = false;
    let mut degenerate_run = 0;
    for _ in 0..max_steps {
        let q: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| g[i * n + j] * x[j]).sum::<f64>() + c[i])
            .collect();
        let (p, lambda) = w.step(&q);
        let pnorm = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let xnorm = x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        // With n rows held, x is a vertex: p is zero but for rounding.
        if at_minimum || w.rows.len() >= n || pnorm <= 1e-13 * xnorm {
            at_minimum = false;
            let largest = lambda.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let negative = |l: f64| l < -1e-12 * (1.0 + largest);
            // The most negative multiplier leaves; after a run of degenerate steps (zero
            // length, which may cycle), Bland's rule: the lowest-numbered row.
            let leaving = if degenerate_run > DEGENERATE_RUN {
                (0..w.rows.len())
                    .filter(|&k| negative(lambda[k]))
                    .min_by_key(|&k| w.rows[k])
                    .map(|k| (k, lambda[k]))
            } else {
                lambda
                    .iter()
                    .copied()
                    .enumerate()
                    .min_by(|a, b| a.1.total_cmp(&b.1))
            };
            match leaving {
                Some((k, lmin)) if negative(lmin) => {
                    if !w.remove(k) {
                        return Err(QpError::IterationLimit);
                    }
                }
                _ => {
                    let mut order: Vec<usize> = (0..w.rows.len()).collect();
                    order.sort_by_key(|&k| w.rows[k]);
                    return Ok(QpSolution {
                        x,
                        working: order.iter().map(|&k| w.rows[k]).collect(),
                        multipliers: order.iter().map(|&k| lambda[k]).collect(),
                    });
                }
            }
            continue;
        }
        // Ratio test over the rows outside the working set: the nearest row that blocks the
        // step, among those independent of the working set (a dependent row has a.p = 0 but
        // for rounding, so it cannot block; adding it would make the Schur complement
        // singular).
        let mut candidates: Vec<(f64, usize)> = Vec::new();
        for (i, r) in rows.iter().enumerate() {
            let ap = r.dot(&p);
            let anorm: f64 = r.coef.iter().map(|c| c.abs()).sum();
            if ap <= 1e-9 * anorm * pnorm || w.holds(i) {
                continue;
            }
            let step = ((r.bound - r.dot(&x)) / ap).max(0.0);
            if step < 1.0 {
                candidates.push((step, i));
            }
        }
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut alpha = 1.0;
        for &(step, i) in &candidates {
            if w.add(i) {
                alpha = step;
                break;
            }
        }
        at_minimum = alpha == 1.0;
        degenerate_run = if alpha == 0.0 { degenerate_run + 1 } else { 0 };
        if degenerate_run > 20 * DEGENERATE_RUN {
            // Cycling, Bland's rule notwithstanding (rounding blurs which rows tie).
            return Err(QpError::IterationLimit);
        }
        for (xi, pi) in x.iter_mut().zip(&p) {
            *xi += alpha * pi;
        }
    }
    Err(QpError::IterationLimit)
}

/// The working set of the active-set method with what its steps need, kept up to date as
/// rows come and go: `U = A_W G^-1` row by row and the Cholesky factor of the Schur
/// complement `A_W G^-1 A_W^T`, grown by one row per added constraint (so adding costs
/// O(m² + n nnz), and tells whether the row is independent of the others), rebuilt when one
/// leaves.
struct WorkingSet<'a> {
    ginv: &'a [f64],
    n: usize,
    all: &'a [Row],
    rows: Vec<usize>,
    member: Vec<bool>,
    u: Vec<Vec<f64>>,
    /// Lower triangular, row k of length k + 1.
    chol: Vec<Vec<f64>>,
}

impl<'a> WorkingSet<'a> {
    fn new(ginv: &'a [f64], n: usize, all: &'a [Row]) -> Self {
        WorkingSet {
            ginv,
            n,
            all,
            rows: Vec::new(),
            member: vec![false; all.len()],
            u: Vec::new(),
            chol: Vec::new(),
        }
    }

    fn holds(&self, i: usize) -> bool {
        self.member[i]
    }

    /// `G^-1 a_i`.
    fn ginv_row(&self, i: usize) -> Vec<f64> {
        let n = self.n;
        let mut u = vec![0.0; n];
        for (&k, &c) in self.all[i].idx.iter().zip(&self.all[i].coef) {
            for (uj, gj) in u.iter_mut().zip(&self.ginv[k * n..(k + 1) * n]) {
                *uj += c * gj;
            }
        }
        u
    }

    /// Adds row `i` if it is independent of the rows held (the new pivot of the Schur
    /// complement's factor is clear of rounding); says whether it was added.
    fn add(&mut self, i: usize) -> bool {
        if self.member[i] {
            return false;
        }
        let u = self.ginv_row(i);
        let r = &self.all[i];
        let diag = r.dot(&u);
        let mut y: Vec<f64> = self.rows.iter().map(|&j| self.all[j].dot(&u)).collect();
        for k in 0..y.len() {
            let s: f64 = (0..k).map(|j| self.chol[k][j] * y[j]).sum();
            y[k] = (y[k] - s) / self.chol[k][k];
        }
        let d2 = diag - y.iter().map(|v| v * v).sum::<f64>();
        if !(d2 > 1e-10 * diag.abs().max(1e-300)) {
            return false;
        }
        y.push(d2.sqrt());
        self.chol.push(y);
        self.u.push(u);
        self.rows.push(i);
        self.member[i] = true;
        true
    }

    /// Drops the `k`-th row held and refactors the Schur complement; false if rounding
    /// left it not positive definite (the rows kept were independent with the removed one,
    /// so without it too, but only up to rounding).
    fn remove(&mut self, k: usize) -> bool {
        let i = self.rows.remove(k);
        self.member[i] = false;
        self.u.remove(k);
        let m = self.rows.len();
        let mut s = vec![0.0; m * m];
        for a in 0..m {
            for b in 0..=a {
                let v = self.all[self.rows[b]].dot(&self.u[a]);
                s[a * m + b] = v;
                s[b * m + a] = v;
            }
        }
        let Some(l) = cholesky(&s, m) else {
            return false;
        };
        self.chol = (0..m).map(|a| l[a * m..a * m + a + 1].to_vec()).collect();
        true
    }

    /// The step of the equality-constrained QP on the working set and its multipliers:
    /// `(A G^-1 A^T) lambda = -A G^-1 q`, `p = -G^-1 (q + A^T lambda)`.
    fn step(&self, q: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.n;
        let m = self.rows.len();
        let mut lambda: Vec<f64> = self
            .u
            .iter()
            .map(|ui| -ui.iter().zip(q).map(|(a, b)| a * b).sum::<f64>())
            .collect();
        for k in 0..m {
            let s: f64 = (0..k).map(|j| self.chol[k][j] * lambda[j]).sum();
            lambda[k] = (lambda[k] - s) / self.chol[k][k];
        }
        for k in (0..m).rev() {
            let s: f64 = (k + 1..m).map(|j| self.chol[j][k] * lambda[j]).sum();
            lambda[k] = (lambda[k] - s) / self.chol[k][k];
        }
        let mut p: Vec<f64> = (0..n)
            .map(|i| -(0..n).map(|j| self.ginv[i * n + j] * q[j]).sum::<f64>())
            .collect();
        for (ui, li) in self.u.iter().zip(&lambda) {
            for (pj, uj) in p.iter_mut().zip(ui) {
                *pj -= li * uj;
            }
        }
        (p, lambda)
    }
}

/// The first version of `solve`, kept unchanged for `example_design` alone: the SYNTHETIC
/// example presses are its output, byte for byte (`handstand make-examples`), and any change
/// of the QP's iterates changes them. It recomputes the Schur complement at every step and
/// does not guard against a dependent working set (its Levenberg-Marquardt caller retries
/// with more damping when it fails); `solve` is the solver to use.
pub fn solve_v1(
    g: &[f64],
    c: &[f64],
    rows: &[Row],
    x0: Vec<f64>,
    working: &[usize],
) -> Result<QpSolution, QpError> {
    let n = c.len();
    let ginv = inverse_v1(g, n)?;
    let mut x = x0;
    let mut w: Vec<usize> = working
        .iter()
        .copied()
        .filter(|&i| is_active(&rows[i], &x))
        .collect();
    w.sort_unstable();
    w.dedup();
    // A warm start's rows may have become dependent: keep an independent subset.
    w = independent_subset_v1(&ginv, n, rows, &w);
    let max_iterations = 20 * (n + rows.len()).max(10);
    for _ in 0..max_iterations {
        let q: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| g[i * n + j] * x[j]).sum::<f64>() + c[i])
            .collect();
        let (p, lambda) = eqp_step_v1(&ginv, n, rows, &w, &q);
        let pnorm = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let xnorm = x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        if pnorm <= 1e-13 * xnorm {
            match lambda.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)) {
                Some((k, &lmin))
                    if lmin
                        < -1e-12 * (1.0 + lambda.iter().fold(0.0f64, |m, v| m.max(v.abs()))) =>
                {
                    w.remove(k);
                }
                _ => {
                    return Ok(QpSolution {
                        x,
                        working: w,
                        multipliers: lambda,
                    })
                }
            }
            continue;
        }
        // Ratio test over the rows outside the working set.
        let mut alpha = 1.0;
        let mut blocking = None;
        for (i, r) in rows.iter().enumerate() {
            // A row in the span of the working set has a.p = 0 but for rounding: it does not
            // block (adding it would make the working set dependent).
            let ap = r.dot(&p);
            let anorm: f64 = r.coef.iter().map(|c| c.abs()).sum();
            if ap <= 1e-9 * anorm * pnorm || w.binary_search(&i).is_ok() {
                continue;
            }
            let step = ((r.bound - r.dot(&x)) / ap).max(0.0);
            if step < alpha {
                alpha = step;
                blocking = Some(i);
            }
        }
        for (xi, pi) in x.iter_mut().zip(&p) {
            *xi += alpha * pi;
        }
        if let Some(i) = blocking {
            let at = w.binary_search(&i).unwrap_err();
            w.insert(at, i);
            if w.len() > n {
                return Err(QpError::IterationLimit);
            }
        }
    }
    Err(QpError::IterationLimit)
}

/// `U = A_W G^-1` row by row, for the sparse rows of the working set.
fn rows_times_ginv_v1(ginv: &[f64], n: usize, rows: &[Row], w: &[usize]) -> Vec<Vec<f64>> {
    w.iter()
        .map(|&r| {
            let mut u = vec![0.0; n];
            for (&i, &c) in rows[r].idx.iter().zip(&rows[r].coef) {
                for (uj, gj) in u.iter_mut().zip(&ginv[i * n..(i + 1) * n]) {
                    *uj += c * gj;
                }
            }
            u
        })
        .collect()
}

/// The Schur complement `A_W G^-1 A_W^T`.
fn schur_v1(rows: &[Row], w: &[usize], u: &[Vec<f64>]) -> Vec<f64> {
    let m = w.len();
    let mut s = vec![0.0; m * m];
    for a in 0..m {
        for b in 0..m {
            s[a * m + b] = rows[w[b]].dot(&u[a]);
        }
    }
    s
}

/// The step of the equality-constrained QP on the working set and its multipliers:
/// `(A G^-1 A^T) lambda = -A G^-1 q`, `p = -G^-1 (q + A^T lambda)`.
fn eqp_step_v1(
    ginv: &[f64],
    n: usize,
    rows: &[Row],
    w: &[usize],
    q: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let u = rows_times_ginv_v1(ginv, n, rows, w);
    let m = w.len();
    let mut lambda: Vec<f64> = u
        .iter()
        .map(|ui| -ui.iter().zip(q).map(|(a, b)| a * b).sum::<f64>())
        .collect();
    if m > 0 {
        let s = schur_v1(rows, w, &u);
        match cholesky(&s, m) {
            Some(ls) => cholesky_solve(&ls, m, &mut lambda),
            None => lambda.fill(0.0),
        }
    }
    let mut p: Vec<f64> = (0..n)
        .map(|i| -(0..n).map(|j| ginv[i * n + j] * q[j]).sum::<f64>())
        .collect();
    for (ui, li) in u.iter().zip(&lambda) {
        for (pj, uj) in p.iter_mut().zip(ui) {
            *pj -= li * uj;
        }
    }
    (p, lambda)
}

/// The rows of `w`, in order, that are linearly independent of those kept before them
/// (Cholesky of the growing Schur complement succeeds).
fn independent_subset_v1(ginv: &[f64], n: usize, rows: &[Row], w: &[usize]) -> Vec<usize> {
    let mut kept: Vec<usize> = Vec::with_capacity(w.len());
    for &r in w {
        kept.push(r);
        let u = rows_times_ginv_v1(ginv, n, rows, &kept);
        let s = schur_v1(rows, &kept, &u);
        let m = kept.len();
        let ok = cholesky(&s, m).is_some_and(|l| {
            let d = l[(m - 1) * m + m - 1];
            d * d > 1e-10 * s[(m - 1) * m + m - 1].abs().max(1e-300)
        });
        if !ok {
            kept.pop();
        }
    }
    kept
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    pub(in crate::optimal_press) fn row(idx: &[usize], coef: &[f64], bound: f64) -> Row {
        Row {
            idx: idx.to_vec(),
            coef: coef.to_vec(),
            bound,
        }
    }

    /// Nocedal & Wright's Example 16.4: min (x1 - 1)² + (x2 - 2.5)² under five rows, as
    /// `(G, c, rows)`; the solution is (1.4, 1.7), the first row binding with multiplier 0.8.
    pub(in crate::optimal_press) fn example_16_4() -> ([f64; 4], [f64; 2], [Row; 5]) {
        (
            [2.0, 0.0, 0.0, 2.0],
            [-2.0, -5.0],
            [
                row(&[0, 1], &[-1.0, 2.0], 2.0),
                row(&[0, 1], &[1.0, 2.0], 6.0),
                row(&[0, 1], &[1.0, -2.0], 2.0),
                row(&[0], &[-1.0], 0.0),
                row(&[1], &[-1.0], 0.0),
            ],
        )
    }

    #[test]
    fn both_inverses_invert() {
        // A 7 x 7 symmetric positive definite matrix, M M^T + I from a fixed pseudo-random M:
        // G G^-1 is the identity to rounding (its condition number is below 1e3), for the
        // outer-product inverse and for the column-by-column one of solve_v1.
        let n = 7;
        let m: Vec<f64> = (0..n * n)
            .map(|k| ((k * 37 % 11) as f64 - 5.0) / 3.0)
            .collect();
        let mut g = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                g[i * n + j] = (0..n).map(|k| m[i * n + k] * m[j * n + k]).sum::<f64>();
            }
            g[i * n + i] += 1.0;
        }
        for ginv in [inverse(&g, n).unwrap(), inverse_v1(&g, n).unwrap()] {
            for i in 0..n {
                for j in 0..n {
                    let v: f64 = (0..n).map(|k| g[i * n + k] * ginv[k * n + j]).sum();
                    let id = if i == j { 1.0 } else { 0.0 };
                    assert!((v - id).abs() < 1e-12, "({i}, {j}): {v}");
                }
            }
        }
        let not_convex = [1.0, 2.0, 2.0, 1.0];
        assert_eq!(inverse(&not_convex, 2), Err(QpError::NotConvex));
    }

    #[test]
    fn nocedal_wright_example_16_4() {
        // From (2, 0), with rows 2 and 4 active there.
        let (g, c, rows) = example_16_4();
        let s = solve(&g, &c, &rows, vec![2.0, 0.0], &[2, 4], 100).unwrap();
        assert!(
            (s.x[0] - 1.4).abs() < 1e-12 && (s.x[1] - 1.7).abs() < 1e-12,
            "{:?}",
            s.x
        );
        assert_eq!(s.working, vec![0]);
        assert!((s.multipliers[0] - 0.8).abs() < 1e-12);
    }

    #[test]
    fn a_degenerate_vertex_is_solved() {
        // min (x - 2)² + (y - 2)² with five rows through the solution (1, 1), two of them
        // multiples of another: the working set keeps an independent pair, and the
        // multipliers of the rows held balance the gradient (2, 2).
        let g = [2.0, 0.0, 0.0, 2.0];
        let c = [-4.0, -4.0];
        let rows = [
            row(&[0], &[1.0], 1.0),
            row(&[1], &[1.0], 1.0),
            row(&[0, 1], &[1.0, 1.0], 2.0),
            row(&[0, 1], &[2.0, 2.0], 4.0),
            row(&[0, 1], &[1.0, 2.0], 3.0),
        ];
        for working in [vec![], vec![2, 3], vec![0, 1, 2, 3, 4]] {
            let s = solve(&g, &c, &rows, vec![0.0, 0.0], &working, 100).unwrap();
            assert!((s.x[0] - 1.0).abs() < 1e-12 && (s.x[1] - 1.0).abs() < 1e-12);
            assert!(s.working.len() <= 2 && s.multipliers.iter().all(|&m| m >= 0.0));
            let mut grad = [2.0 * s.x[0] - 4.0, 2.0 * s.x[1] - 4.0];
            for (&r, &m) in s.working.iter().zip(&s.multipliers) {
                for (&i, &a) in rows[r].idx.iter().zip(&rows[r].coef) {
                    grad[i] += m * a;
                }
            }
            assert!(grad.iter().all(|v| v.abs() < 1e-12), "{grad:?}");
        }
    }

    #[test]
    fn unconstrained_minimum_when_nothing_binds() {
        let g = [4.0, 1.0, 1.0, 3.0];
        let c = [1.0, 2.0];
        let rows = [row(&[0], &[1.0], 10.0)];
        let s = solve(&g, &c, &rows, vec![0.0, 0.0], &[], 100).unwrap();
        // G x = -c: x = (-1/11, -7/11).
        assert!((s.x[0] + 1.0 / 11.0).abs() < 1e-14 && (s.x[1] + 7.0 / 11.0).abs() < 1e-14);
        assert!(s.working.is_empty());
        assert_eq!(
            solve(&[0.0, 0.0, 0.0, -1.0], &c, &rows, vec![0.0; 2], &[], 100),
            Err(QpError::NotConvex)
        );
    }
}
