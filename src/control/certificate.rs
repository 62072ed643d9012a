//! The gain certificate of MODEL.md §7.3: α, β_s and the γ lower bounds of eqs. (21)–(23),
//! with (1 − β) as the appendix derivation gives (§9 item 3).

use super::nominal::{flow_gain_at, JerkModel};
use super::pismc::PismcDesign;
use super::trajectory::SepticMove;
use crate::plant::PlantParams;
use nalgebra::{DMatrix, Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// α = max ‖B̄⁺ (A − Ā)‖₂ over the sampled operating points.
    pub alpha: f64,
    /// β_s = max (1 − λ_min(sym(C B (C B̄)⁻¹))): the worst shrink of the input gain.
    pub beta_s: f64,
    /// Lower bounds on γ1, γ2, γ3.
    pub gamma_min: [f64; 3],
}

/// Payloads, poses along the move, and load pressures at which the model is sampled.
pub const PAYLOADS: [f64; 6] = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0];
pub const POSES: usize = 41;
pub const PL_RATIOS: [f64; 3] = [-0.4, 0.0, 0.4];

/// Iteration cap for the SVD and eigen solvers: a non-finite matrix must fail, not spin.
const MAX_ITERATIONS: usize = 1000;

fn spectral_norm(m: DMatrix<f64>) -> Option<f64> {
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    Some(
        m.try_svd(false, false, f64::EPSILON, MAX_ITERATIONS)?
            .singular_values
            .max(),
    )
}

/// Samples §7.3's grid around the design's nominal model. `None` if a sample is singular or
/// not finite (a parameter set can overflow the model).
pub fn certify(p: &PlantParams, design: &PismcDesign, mv: &SepticMove) -> Option<Certificate> {
    let c = Matrix3::from_diagonal(&design.c);
    let mut alpha: f64 = 0.0;
    let mut beta_s: f64 = f64::NEG_INFINITY;
    for &payload in &PAYLOADS {
        for k in 0..POSES {
            let t = mv.move_time * k as f64 / (POSES - 1) as f64;
            let pose = mv.at(t).theta;
            for &ratio in &PL_RATIOS {
                let sample = JerkModel::at(p, payload, &pose, flow_gain_at(p, ratio))?;
                // B̄⁺ (A − Ā) = B₃⁻¹ (A₃ − Ā₃): only the θ⃛m rows differ.
                let e = design.b3_inv * (sample.a3 - design.nominal.a3);
                let e = DMatrix::from_iterator(3, 9, e.iter().copied());
                alpha = alpha.max(spectral_norm(e)?);
                let gain = c * sample.b3 * design.cb_inv;
                let sym = (gain + gain.transpose()) * 0.5;
                if !sym.iter().all(|v| v.is_finite()) {
                    return None;
                }
                let lambda_min = SymmetricEigen::try_new(sym, f64::EPSILON, MAX_ITERATIONS)?
                    .eigenvalues
                    .min();
                beta_s = beta_s.max(1.0 - lambda_min);
            }
        }
    }
    let cb = spectral_norm(DMatrix::from_iterator(3, 3, design.cb.iter().copied()))?;
    let cbk_m = design.cb * design.k;
    let cbk = spectral_norm(DMatrix::from_iterator(3, 9, cbk_m.iter().copied()))?;
    let margin = 1.0 - beta_s;
    Some(Certificate {
        alpha,
        beta_s,
        gamma_min: [
            (alpha * cb + cbk) / margin,
            alpha * cb / margin,
            beta_s * cb / margin,
        ],
    })
}
