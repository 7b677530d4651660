//! The equations of motion of the chain in Lagrangian form, in the relative joint angles:
//!
//! ```text
//! M(q) q'' + C(q, q') q' + G(q) = tau
//! ```
//!
//! with `q = (theta1, theta2 - theta1, theta3 - theta2)` (wrist angle, then the relative
//! angles at the shoulder and hip; S = pi - q2, H = pi - q3) and `tau = (T_wrist, T_shoulder,
//! T_hip)` the joint torques of the Newton-Euler solution, which are the generalized forces
//! of these coordinates. An independent formulation of the same physics, for checking
//! `inverse_dynamics` and for forward simulation.
//!
//! Derivation (absolute angles first): link i's CM is `c_i = sum_j a_ij u(theta_j)`, with
//! `a_ij = l_j` for `j < i`, `r_i` for `j = i`, 0 after, and `u(t) = (cos t, sin t)`. With
//! `B_jk = sum_i m_i a_ij a_ik`, the kinetic energy gives
//! `M_jk = B_jk cos(theta_j - theta_k) + I_j delta_jk`, the velocity terms
//! `h_j = sum_k B_jk sin(theta_j - theta_k) omega_k²`, gravity `G_j = g cos(theta_j) sum_i m_i a_ij`;
//! the generalized forces of the absolute angles are `(T1 - T2, T2 - T3, T3)`. With
//! `theta = J q` (J lower triangular ones): `M(q) = J^T M J`, `C q' = J^T h`, `G(q) = J^T G`.

use crate::segments::BodyModel;
use crate::vec2::G_M_S2;

pub type Vector3 = [f64; 3];
pub type Matrix3 = [[f64; 3]; 3];

/// Absolute angles from the relative coordinates: `theta = J q`.
pub fn absolute_angles(q: Vector3) -> Vector3 {
    [q[0], q[0] + q[1], q[0] + q[1] + q[2]]
}

fn lever_arms(model: &BodyModel) -> [[f64; 3]; 3] {
    let mut a = [[0.0; 3]; 3];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate().take(i + 1) {
            *v = if j < i {
                model.links[j].length_m
            } else {
                model.links[i].com_m
            };
        }
    }
    a
}

fn coupling(model: &BodyModel) -> Matrix3 {
    let a = lever_arms(model);
    let mut b = [[0.0; 3]; 3];
    for (j, row) in b.iter_mut().enumerate() {
        for (k, v) in row.iter_mut().enumerate() {
            *v = (0..3)
                .map(|i| model.links[i].mass_kg * a[i][j] * a[i][k])
                .sum();
        }
    }
    b
}

/// `J^T v`: generalized forces of the relative coordinates from those of the absolute angles.
fn to_relative(v: Vector3) -> Vector3 {
    [v[0] + v[1] + v[2], v[1] + v[2], v[2]]
}

fn absolute_mass_matrix(model: &BodyModel, theta: Vector3) -> Matrix3 {
    let b = coupling(model);
    let mut m = [[0.0; 3]; 3];
    for j in 0..3 {
        for k in 0..3 {
            m[j][k] = b[j][k] * (theta[j] - theta[k]).cos()
                + if j == k {
                    model.links[j].inertia_kgm2
                } else {
                    0.0
                };
        }
    }
    m
}

/// The mass matrix `M(q) = J^T M_theta J`.
pub fn mass_matrix(model: &BodyModel, q: Vector3) -> Matrix3 {
    let ma = absolute_mass_matrix(model, absolute_angles(q));
    // (M J)_jk = sum_{l >= k} M_jl, then J^T from the left sums rows j' >= j.
    let mut mj = [[0.0; 3]; 3];
    for j in 0..3 {
        for k in 0..3 {
            mj[j][k] = (k..3).map(|l| ma[j][l]).sum();
        }
    }
    let mut m = [[0.0; 3]; 3];
    for j in 0..3 {
        for k in 0..3 {
            m[j][k] = (j..3).map(|l| mj[l][k]).sum();
        }
    }
    m
}

/// The velocity-product terms `C(q, q') q'` (centrifugal and Coriolis).
pub fn velocity_terms(model: &BodyModel, q: Vector3, q_dot: Vector3) -> Vector3 {
    let (theta, omega) = (absolute_angles(q), absolute_angles(q_dot));
    let b = coupling(model);
    to_relative([0, 1, 2].map(|j| {
        (0..3)
            .map(|k| b[j][k] * (theta[j] - theta[k]).sin() * omega[k].powi(2))
            .sum()
    }))
}

/// The gravity terms `G(q)`.
pub fn gravity_terms(model: &BodyModel, q: Vector3) -> Vector3 {
    let theta = absolute_angles(q);
    let a = lever_arms(model);
    to_relative([0, 1, 2].map(|j| {
        G_M_S2
            * theta[j].cos()
            * (0..3)
                .map(|i| model.links[i].mass_kg * a[i][j])
                .sum::<f64>()
    }))
}

/// The joint torques `tau = M(q) q'' + C(q, q') q' + G(q)`.
pub fn joint_torques(model: &BodyModel, q: Vector3, q_dot: Vector3, q_ddot: Vector3) -> Vector3 {
    let (m, c, g) = (
        mass_matrix(model, q),
        velocity_terms(model, q, q_dot),
        gravity_terms(model, q),
    );
    [0, 1, 2].map(|j| (0..3).map(|k| m[j][k] * q_ddot[k]).sum::<f64>() + c[j] + g[j])
}

/// Forward dynamics: `q'' = M(q)^-1 (tau - C q' - G)`, by Cramer's rule (M is symmetric
/// positive definite, so the determinant is positive).
pub fn forward_dynamics(model: &BodyModel, q: Vector3, q_dot: Vector3, tau: Vector3) -> Vector3 {
    let (m, c, g) = (
        mass_matrix(model, q),
        velocity_terms(model, q, q_dot),
        gravity_terms(model, q),
    );
    let rhs = [0, 1, 2].map(|j| tau[j] - c[j] - g[j]);
    let det = |a: &Matrix3| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(&m);
    [0, 1, 2].map(|col| {
        let mut a = m;
        for (row, r) in a.iter_mut().enumerate() {
            r[col] = rhs[row];
        }
        det(&a) / d
    })
}

/// Kinetic energy `1/2 q'^T M(q) q'`, J.
pub fn kinetic_energy(model: &BodyModel, q: Vector3, q_dot: Vector3) -> f64 {
    let m = mass_matrix(model, q);
    0.5 * (0..3)
        .map(|j| (0..3).map(|k| q_dot[j] * m[j][k] * q_dot[k]).sum::<f64>())
        .sum::<f64>()
}

/// Potential energy `g sum_i m_i y_i` with the wrist at height 0, J.
pub fn potential_energy(model: &BodyModel, q: Vector3) -> f64 {
    let theta = absolute_angles(q);
    let a = lever_arms(model);
    G_M_S2
        * (0..3)
            .map(|i| model.links[i].mass_kg * (0..3).map(|j| a[i][j] * theta[j].sin()).sum::<f64>())
            .sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segments::{dempster, Subject};

    fn model() -> BodyModel {
        Subject::new(70.0, dempster())
            .body_model([0.6, 0.55, 0.9])
            .unwrap()
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite() {
        let m = mass_matrix(&model(), [0.3, 1.2, -2.0]);
        for j in 0..3 {
            for k in 0..3 {
                assert!((m[j][k] - m[k][j]).abs() < 1e-12);
            }
        }
        let minors = [m[0][0], m[0][0] * m[1][1] - m[0][1] * m[1][0]];
        assert!(minors.iter().all(|&x| x > 0.0));
    }

    #[test]
    fn forward_then_inverse_returns_the_torques() {
        let (md, q, qd, tau) = (
            model(),
            [1.4, -2.1, 0.9],
            [0.3, -0.5, 1.1],
            [12.0, -80.0, 30.0],
        );
        let qdd = forward_dynamics(&md, q, qd, tau);
        let back = joint_torques(&md, q, qd, qdd);
        for j in 0..3 {
            assert!((back[j] - tau[j]).abs() < 1e-9);
        }
    }

    #[test]
    fn a_free_chain_conserves_energy() {
        // Passive triple pendulum, RK4 at 0.1 ms for 1 s: the energy error of RK4 is O(h^4),
        // far below 1e-6 of the ~500 J energy scale.
        let md = model();
        let (mut q, mut qd) = ([1.0, -0.5, 0.8], [0.0, 0.0, 0.0]);
        let energy = |q, qd| kinetic_energy(&md, q, qd) + potential_energy(&md, q);
        let e0 = energy(q, qd);
        let h = 1e-4;
        let f = |q: Vector3, qd: Vector3| (qd, forward_dynamics(&md, q, qd, [0.0; 3]));
        let add =
            |a: Vector3, b: Vector3, s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
        for _ in 0..10_000 {
            let (k1q, k1v) = f(q, qd);
            let (k2q, k2v) = f(add(q, k1q, h / 2.0), add(qd, k1v, h / 2.0));
            let (k3q, k3v) = f(add(q, k2q, h / 2.0), add(qd, k2v, h / 2.0));
            let (k4q, k4v) = f(add(q, k3q, h), add(qd, k3v, h));
            for j in 0..3 {
                q[j] += h / 6.0 * (k1q[j] + 2.0 * k2q[j] + 2.0 * k3q[j] + k4q[j]);
                qd[j] += h / 6.0 * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j]);
            }
        }
        assert!(
            qd.iter().any(|v| v.abs() > 0.5),
            "the pendulum should have moved"
        );
        assert!(
            (energy(q, qd) - e0).abs() < 1e-6,
            "{} vs {e0}",
            energy(q, qd)
        );
    }
}
