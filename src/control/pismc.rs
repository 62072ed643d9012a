//! Proportional-Integral Sliding Mode Control, MODEL.md §7.2 (paper eqs. 15–25).

use super::nominal::{characteristic, idx, JerkModel, State9};
use crate::plant::linalg::times_waist_decoupled;
use nalgebra::{Matrix3, SMatrix, Vector3};
use serde::{Deserialize, Serialize};

/// The switching function applied to the sliding variable σ.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Switching {
    /// S_i = sgn(σ_i): the classical discontinuous law (chatters).
    Sign,
    /// S_i = σ_i / (|σ_i| + δ0_i + δ1_i |θm_i − θmd_i|): the continuous law (25).
    Continuous,
}

/// How the command is kept within ±u_max.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Limit {
    /// Scale the switching term by the largest s ∈ [0, 1] that keeps every joint inside.
    DirectionPreserving,
    /// Clip each component alone (what the valve does by itself); mixes the joints' signs.
    PerComponent,
}

/// Everything fixed at design time from the nominal point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PismcDesign {
    pub nominal: JerkModel,
    pub b3_inv: Matrix3<f64>,
    /// K (3×9): eig(Ā + B̄K) = the requested poles, per joint.
    pub k: SMatrix<f64, 3, 9>,
    /// Diagonal of C's θ̈m columns: c_i = 1/b̂_i, so σ is in volts.
    pub c: Vector3<f64>,
    /// C B̄ and its inverse.
    pub cb: Matrix3<f64>,
    pub cb_inv: Matrix3<f64>,
    /// C Ā + C B̄ K (3×9): the integral term's rate.
    pub integral_rate: SMatrix<f64, 3, 9>,
    /// A₃, B₃⁻¹, (C B̄)⁻¹ and the integral rate have exact zeros between the waist and the other
    /// two joints (M12 = M13 = 0 make them so): the sample's products skip them, with the same
    /// sums as the dense products (a zero term added is exact). Not serialized: a decoded design
    /// takes the dense products until it is derived again.
    #[serde(skip)]
    pub waist_decoupled: bool,
}

/// Row 0 reads only the waist's columns, rows 1 and 2 only the other joints'.
fn decoupled_3x9(m: &SMatrix<f64, 3, 9>) -> bool {
    (3..9).all(|j| m[(0, j)] == 0.0) && (1..3).all(|i| (0..3).all(|j| m[(i, j)] == 0.0))
}

fn decoupled_3x3(m: &Matrix3<f64>) -> bool {
    [m[(0, 1)], m[(0, 2)], m[(1, 0)], m[(2, 0)]] == [0.0; 4]
}

impl PismcDesign {
    /// `b_hat[i]` = b̂_i = 4βe Dm Kq Kv / (Vt (Jm + ng² M_ii)) at the nominal point.
    pub fn new(nominal: JerkModel, poles: &[f64; 3], b_hat: &Vector3<f64>) -> Option<Self> {
        let b3_inv = nominal.b3.try_inverse()?;
        let [c0, c1, c2] = characteristic(poles);
        let mut a_des = SMatrix::<f64, 3, 9>::zeros();
        for i in 0..3 {
            a_des[(i, idx(i, 0))] = -c0;
            a_des[(i, idx(i, 1))] = -c1;
            a_des[(i, idx(i, 2))] = -c2;
        }
        let k = b3_inv * (a_des - nominal.a3);
        let c = b_hat.map(|b| 1.0 / b);
        let cb = Matrix3::from_diagonal(&c) * nominal.b3;
        let cb_inv = cb.try_inverse()?;
        // C only reads the θ̈m entries, whose rows in Ā + B̄K are A₃ + B₃K = A_des.
        let integral_rate = Matrix3::from_diagonal(&c) * (nominal.a3 + nominal.b3 * k);
        let waist_decoupled = decoupled_3x9(&nominal.a3)
            && decoupled_3x9(&integral_rate)
            && decoupled_3x3(&b3_inv)
            && decoupled_3x3(&cb_inv);
        Some(PismcDesign {
            nominal,
            b3_inv,
            k,
            c,
            cb,
            cb_inv,
            integral_rate,
            waist_decoupled,
        })
    }

    /// `m v` for one of this design's 3×9 matrices, skipping the waist's zeros when it can. The
    /// terms are summed in the dense product's order (column by column), so the result is the
    /// same.
    #[inline(always)]
    fn times9(&self, m: &SMatrix<f64, 3, 9>, v: &State9) -> Vector3<f64> {
        if !self.waist_decoupled {
            return m * v;
        }
        let mut waist = m[(0, 0)] * v[0];
        waist += m[(0, 1)] * v[1];
        waist += m[(0, 2)] * v[2];
        // Rows 1 and 2 together, column by column (adjacent in the column-major storage).
        let (mut y1, mut y2) = (m[(1, 3)] * v[3], m[(2, 3)] * v[3]);
        for j in 4..9 {
            y1 += m[(1, j)] * v[j];
            y2 += m[(2, j)] * v[j];
        }
        Vector3::new(waist, y1, y2)
    }

    /// `m v` for one of this design's 3×3 matrices, as [`PismcDesign::times9`].
    #[inline(always)]
    fn times3(&self, m: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        if !self.waist_decoupled {
            return m * v;
        }
        times_waist_decoupled(m, v)
    }

    /// The integral term's rate times the error: (C Ā + C B̄ K) Z.
    #[inline(always)]
    pub fn integral_rate_times(&self, z: &State9) -> Vector3<f64> {
        self.times9(&self.integral_rate, z)
    }

    /// C Z for the 3×9 C of this design.
    pub fn c_times(&self, z: &State9) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.c[i] * z[idx(i, 2)])
    }

    /// Ω = B₃⁻¹ (θ⃛md − A₃ X_d): the feedforward with Ẋ_d = Ā X_d + B̄ Ω (assumption c).
    #[inline(always)]
    pub fn feedforward(&self, x_d: &State9, jerk_m: &Vector3<f64>) -> Vector3<f64> {
        self.times3(&self.b3_inv, &(jerk_m - self.times9(&self.nominal.a3, x_d)))
    }
}

/// Tuning that may change without redesign.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PismcTuning {
    /// γ1, γ2, γ3 of ρ = γ1‖Z‖ + γ2‖X_d‖ + γ3‖Ω‖.
    pub gamma: [f64; 3],
    /// δ0_i, V; δ1_i, V/rad.
    pub delta0: [f64; 3],
    pub delta1: [f64; 3],
    pub switching: Switching,
    pub limit: Limit,
    pub u_max: f64,
}

/// One sample's results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PismcOutput {
    pub u: Vector3<f64>,
    /// σ = C Z − ξ, V.
    pub sigma: Vector3<f64>,
}

/// σ-law sample: returns u and σ and advances the integral state ξ by one period h.
#[inline(always)]
pub fn pismc_sample(
    design: &PismcDesign,
    tuning: &PismcTuning,
    xi: &mut Vector3<f64>,
    x: &State9,
    x_d: &State9,
    jerk_m: &Vector3<f64>,
    h: f64,
) -> PismcOutput {
    let z = x - x_d;
    let omega = design.feedforward(x_d, jerk_m);
    let sigma = design.c_times(&z) - *xi;
    let [g1, g2, g3] = tuning.gamma;
    let rho = g1 * z.norm() + g2 * x_d.norm() + g3 * omega.norm();
    // Written out per joint (nalgebra's `from_fn` and `map` stayed calls in the FMU's step).
    let switching = |i: usize| match tuning.switching {
        Switching::Sign => {
            if sigma[i] >= 0.0 {
                1.0
            } else {
                -1.0
            }
        }
        Switching::Continuous => {
            let position_error = z[idx(i, 0)].abs();
            sigma[i] / (sigma[i].abs() + tuning.delta0[i] + tuning.delta1[i] * position_error)
        }
    };
    let s = Vector3::new(switching(0), switching(1), switching(2));
    let u_sw = -design.times3(&design.cb_inv, &s) * rho;
    let scale = match tuning.limit {
        Limit::DirectionPreserving => switching_scale(&omega, &u_sw, tuning.u_max),
        Limit::PerComponent => 1.0,
    };
    let u = (omega + u_sw * scale).map(|v| v.clamp(-tuning.u_max, tuning.u_max));
    *xi += design.integral_rate_times(&z) * h;
    PismcOutput { u, sigma }
}

/// The largest s ∈ [0, 1] with |Ω_i + s u_sw,i| ≤ u_max for every i (0 if Ω alone is outside).
#[inline(always)]
pub fn switching_scale(omega: &Vector3<f64>, u_sw: &Vector3<f64>, u_max: f64) -> f64 {
    // The common case, every joint inside with and without the whole switching term: s = 1
    // without the divisions (they end the sample's dependent chain).
    // No short circuit and no iterator (a range's `all` or `fold` stayed a call): six compares,
    // then one test.
    let within = |i: usize| (omega[i].abs() <= u_max) & ((omega[i] + u_sw[i]).abs() <= u_max);
    let inside = within(0) & within(1) & within(2);
    if inside {
        return 1.0;
    }
    let mut s: f64 = 1.0;
    for i in 0..3 {
        let (o, w) = (omega[i], u_sw[i]);
        if o.abs() > u_max {
            return 0.0;
        }
        if w > 0.0 {
            s = s.min((u_max - o) / w);
        } else if w < 0.0 {
            s = s.min((u_max + o) / -w);
        }
    }
    s.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest s ∈ [0, 1] with every |Ω_i + s u_sw,i| ≤ u_max, by bisection on the
    /// definition (independent of the closed form above).
    fn bisected(omega: &Vector3<f64>, u_sw: &Vector3<f64>, u_max: f64) -> f64 {
        let inside = |s: f64| (0..3).all(|i| (omega[i] + s * u_sw[i]).abs() <= u_max);
        if !inside(0.0) {
            return 0.0;
        }
        if inside(1.0) {
            return 1.0;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if inside(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    #[test]
    fn switching_scale_is_the_largest_admissible_fraction() {
        let u_max = 10.0;
        let cases = [
            (Vector3::new(1.0, -2.0, 3.0), Vector3::new(2.0, 1.0, -4.0)), // inside: 1
            (Vector3::new(4.0, 0.0, 0.0), Vector3::new(12.0, 1.0, -1.0)), // joint 1 limits
            (Vector3::new(-9.0, 5.0, 0.0), Vector3::new(-4.0, 20.0, 30.0)), // several limit
            (Vector3::new(10.5, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0)), // Ω outside: 0
            (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.0)),   // nothing to scale
            (Vector3::new(9.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0)),   // exactly at the limit
        ];
        for (omega, u_sw) in cases {
            let s = switching_scale(&omega, &u_sw, u_max);
            let expected = bisected(&omega, &u_sw, u_max);
            assert!(
                (s - expected).abs() <= 1e-12,
                "Ω = {omega:?}, u_sw = {u_sw:?}: {s} vs {expected}"
            );
            if omega.iter().all(|o| o.abs() <= u_max) {
                assert!((0..3).all(|i| (omega[i] + s * u_sw[i]).abs() <= u_max * (1.0 + 1e-15)));
            }
        }
    }
}
