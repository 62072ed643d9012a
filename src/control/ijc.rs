//! The Independent Joint Control baseline, MODEL.md §7.4 (paper eq. 26): each joint alone,
//! linkage coupling, gravity and payload ignored, the link inertia lumped into J_eff.

use super::nominal::{characteristic, flow_gain_at};
use crate::plant::{mass_matrix, third_order, PlantParams};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Per-joint gains and the single-joint model they were placed on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IjcDesign {
    /// a_i: third row of A_i with J_eff,i.
    pub a: [[f64; 3]; 3],
    /// b_i, rad/(s³ V).
    pub b: [f64; 3],
    /// K_i = (A_des − a_i) / b_i.
    pub k: [[f64; 3]; 3],
}

impl IjcDesign {
    /// J_eff,i = Jm + ng² M_ii at `pose` (the mid-move pose) with `payload` (5 kg in §7.4);
    /// Kq at PL = 0.
    pub fn new(p: &PlantParams, pose: &Vector3<f64>, payload: f64, poles: &[f64; 3]) -> Self {
        let act = &p.actuator;
        let m = mass_matrix(&p.arm, payload, pose);
        let kq = flow_gain_at(p, 0.0);
        let [c0, c1, c2] = characteristic(poles);
        let desired = [-c0, -c1, -c2];
        let mut design = IjcDesign {
            a: [[0.0; 3]; 3],
            b: [0.0; 3],
            k: [[0.0; 3]; 3],
        };
        for i in 0..3 {
            let j_eff = act.jm + act.ng * act.ng * m[(i, i)];
            let third = third_order(act, kq, j_eff);
            design.a[i] = third.a;
            design.b[i] = third.b;
            design.k[i] = core::array::from_fn(|c| (desired[c] - third.a[c]) / third.b);
        }
        design
    }

    /// u_i = K_i Z_i + Ω_i with Ω_i = (θ⃛md_i − a_i · X_d,i) / b_i, clipped to ±u_max.
    pub fn sample(
        &self,
        x: &[[f64; 3]; 3],
        x_d: &[[f64; 3]; 3],
        jerk_m: &Vector3<f64>,
        u_max: f64,
    ) -> Vector3<f64> {
        Vector3::from_fn(|i, _| {
            let dot = |r: &[f64; 3], v: &[f64; 3]| r.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
            let z: [f64; 3] = core::array::from_fn(|c| x[i][c] - x_d[i][c]);
            let omega = (jerk_m[i] - dot(&self.a[i], &x_d[i])) / self.b[i];
            (dot(&self.k[i], &z) + omega).clamp(-u_max, u_max)
        })
    }
}
