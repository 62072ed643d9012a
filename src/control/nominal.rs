//! The nominal model of MODEL.md §7.1: the paper's A(X, ξ), B(X, ξ) of eq. (6) at θ̇ = 0.
//!
//! Per joint the state is X_i = [θm, θ̇m, θ̈m]; rows 3i and 3i+1 (0-based) are the integrator
//! chain, so only the θ⃛m rows vary: a 3×9 block A₃ and a 3×3 block B₃. They come from the
//! same plant functions the HydraulicManipulator FMU integrates (no second copy of the dynamics).

use crate::plant::{
    flow_gain, gravity_hat, gravity_jacobian, mass_matrix, third_order, PlantParams,
};
use nalgebra::{Matrix3, SMatrix, Vector3};
use serde::{Deserialize, Serialize};

/// 9-entry paper state X = [X_1, X_2, X_3].
pub type State9 = nalgebra::SVector<f64, 9>;

/// The θ⃛m rows of the model at one operating point: θ⃛m = A₃ X + B₃ u.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JerkModel {
    /// A₃ (3×9).
    pub a3: SMatrix<f64, 3, 9>,
    /// B₃ (3×3), rad/(s³ V).
    pub b3: Matrix3<f64>,
}

/// Index of joint `i`'s entry `k` (0 = θm, 1 = θ̇m, 2 = θ̈m) in X.
pub const fn idx(i: usize, k: usize) -> usize {
    3 * i + k
}

/// Kq at a load pressure PL = ratio · Ps on the open side: Cd w sqrt((1 − ratio) Ps / ρ).
pub fn flow_gain_at(p: &PlantParams, pl_ratio: f64) -> f64 {
    flow_gain(&p.actuator, 1.0, pl_ratio * p.actuator.ps)
}

impl JerkModel {
    /// A₃, B₃ at link pose θ, payload mp and flow gain Kq (§7.1); `None` if singular or not finite.
    pub fn at(p: &PlantParams, payload: f64, theta: &Vector3<f64>, kq: f64) -> Option<Self> {
        let act = &p.actuator;
        let ng = act.ng;
        let m = mass_matrix(&p.arm, payload, theta);
        let g_hat = gravity_hat(&p.arm, payload, theta);
        let dg = gravity_jacobian(&p.arm, payload, theta);
        let third = third_order(act, kq, act.jm);
        // S = I + (ng²/Jm) M: the link inertia the motor feels through Ṫ.
        let s = Matrix3::identity() + m * (ng * ng / act.jm);
        let f2 = -act.four_beta_over_vt() * act.kt * ng * ng / act.jm;
        let w2 = -ng * ng / act.jm;
        let mut rows = SMatrix::<f64, 3, 9>::zeros();
        for i in 0..3 {
            // The cubic spring Gn θm³ enters as a pose-dependent θm coefficient (paper's N_i).
            let thm2 = (theta[i] / ng).powi(2);
            rows[(i, idx(i, 0))] += third.a[0] + third.n * thm2;
            rows[(i, idx(i, 1))] += third.a[1] + third.n_mixed * thm2;
            rows[(i, idx(i, 2))] += third.a[2];
            for j in 0..3 {
                rows[(i, idx(j, 0))] += f2 * g_hat[(i, j)];
                rows[(i, idx(j, 1))] += w2 * dg[(i, j)];
                rows[(i, idx(j, 2))] += f2 * m[(i, j)];
            }
        }
        let s_inv = s.try_inverse()?;
        let model = JerkModel {
            a3: s_inv * rows,
            b3: s_inv * third.b,
        };
        // Extreme parameters can overflow; a non-finite model is no model.
        let finite = model
            .a3
            .iter()
            .chain(model.b3.iter())
            .all(|v| v.is_finite());
        finite.then_some(model)
    }

    /// The full Ā (9×9) and B̄ (9×3): integrator chains plus the θ⃛m rows.
    pub fn full(&self) -> (SMatrix<f64, 9, 9>, SMatrix<f64, 9, 3>) {
        let mut a = SMatrix::<f64, 9, 9>::zeros();
        let mut b = SMatrix::<f64, 9, 3>::zeros();
        for i in 0..3 {
            a[(idx(i, 0), idx(i, 1))] = 1.0;
            a[(idx(i, 1), idx(i, 2))] = 1.0;
            for c in 0..9 {
                a[(idx(i, 2), c)] = self.a3[(i, c)];
            }
            for c in 0..3 {
                b[(idx(i, 2), c)] = self.b3[(i, c)];
            }
        }
        (a, b)
    }
}

/// X_d = [θd, θ̇d, θ̈d] / ng per joint.
pub fn desired_state(
    theta: &Vector3<f64>,
    omega: &Vector3<f64>,
    alpha: &Vector3<f64>,
    ng: f64,
) -> State9 {
    desired_state_scaled(theta, omega, alpha, 1.0 / ng)
}

/// [`desired_state`] with 1/ng given (computed once per design: a per-sample division would head
/// the controller's dependent chain).
pub fn desired_state_scaled(
    theta: &Vector3<f64>,
    omega: &Vector3<f64>,
    alpha: &Vector3<f64>,
    inv_ng: f64,
) -> State9 {
    let mut x = State9::zeros();
    for i in 0..3 {
        x[idx(i, 0)] = theta[i] * inv_ng;
        x[idx(i, 1)] = omega[i] * inv_ng;
        x[idx(i, 2)] = alpha[i] * inv_ng;
    }
    x
}

/// The monic characteristic polynomial's coefficients [c0, c1, c2] of (s − p1)(s − p2)(s − p3);
/// the desired θ⃛m row is then [−c0, −c1, −c2].
pub fn characteristic(poles: &[f64; 3]) -> [f64; 3] {
    let [p1, p2, p3] = *poles;
    [-p1 * p2 * p3, p1 * p2 + p1 * p3 + p2 * p3, -(p1 + p2 + p3)]
}
