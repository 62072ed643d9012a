//! The partial derivatives of the inverse dynamics τ_id(θ, θ̇, θ̈) = M(θ) θ̈ + c(θ, θ̇) + g(θ) of
//! MODEL.md §2, exactly: what the plant's Jacobian ([`crate::plant::jacobian`]) differentiates the
//! torque balance of §4 with.
//!
//! M depends on θ2 and θ3 only (θ1 is the waist: nothing of the arm's own dynamics turns with it).
//! c is linear in (d2, d3, hh), the three independent first partials of M, so ∂c/∂θk is c with
//! those replaced by their own partials, the second partials of M (of M11 and of hh = l2 b s3).
//! ∂c/∂θ̇ = 2C with the Christoffel C ([`super::christoffel`]): c_k = Σ Γ_kij θ̇_i θ̇_j.

use nalgebra::{Matrix3, Vector3};

use super::{christoffel_from, coriolis_from, ArmCoefficients, PoseTrig, Trig};

/// M and the partials of τ_id = M θ̈ + c + g at one (θ, θ̇, θ̈); ∂τ_id/∂θ̈ = M.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseDynamicsPartials {
    /// M(θ), kg m².
    pub m: Matrix3<f64>,
    /// ∂τ_id/∂θ at fixed θ̇, θ̈: column k is (∂M/∂θk) θ̈ + ∂c/∂θk + ∂g/∂θk, N m/rad.
    pub d_theta: Matrix3<f64>,
    /// ∂τ_id/∂θ̇ = ∂c/∂θ̇ = 2 C(θ, θ̇), N m s/rad.
    pub d_omega: Matrix3<f64>,
}

impl ArmCoefficients {
    /// The partials of M θ̈ + c + g at the pose `pose`, link speeds `omega`, accelerations `acc`.
    pub fn inverse_dynamics_partials(
        &self,
        pose: &PoseTrig,
        omega: &Vector3<f64>,
        acc: &Vector3<f64>,
    ) -> InverseDynamicsPartials {
        let t = Trig::from_pose(pose);
        let (m, d2, d3, hh) = self.mass_and_partials(&t);
        let (d22, d23, d33, dhh3) = self.second_partials(&t);
        // (∂M/∂θ2) θ̈ has only M11's term; (∂M/∂θ3) θ̈ uses ∂M22/∂θ3 = −2 hh, ∂M23/∂θ3 = −hh.
        let dm2 = Vector3::new(d2 * acc[0], 0.0, 0.0);
        let dm3 = Vector3::new(d3 * acc[0], -hh * (2.0 * acc[1] + acc[2]), -hh * acc[1]);
        let dc2 = coriolis_from(d22, d23, 0.0, omega);
        let dc3 = coriolis_from(d23, d33, dhh3, omega);
        let dg = self.gravity_jacobian_from(&t);
        let col2 = dm2 + dc2 + dg.column(1);
        let col3 = dm3 + dc3 + dg.column(2);
        InverseDynamicsPartials {
            m,
            d_theta: Matrix3::from_columns(&[Vector3::zeros(), col2, col3]),
            d_omega: christoffel_from(d2, d3, hh, omega) * 2.0,
        }
    }

    /// ∂d2/∂θ2, ∂d2/∂θ3 = ∂d3/∂θ2, ∂d3/∂θ3 (the Hessian of M11) and ∂hh/∂θ3 = l2 b c3.
    ///
    /// With 2 s c = sin 2x, d2 = (K2 − Ia2) sin 2θ2 + (K23 − Ia3) sin 2θ23 + 2 l2b sin(θ2 + θ23)
    /// and d3 = (K23 − Ia3) sin 2θ23 + 2 l2b s2 c23 (θ23 = θ2 + θ3); cos 2x = c² − s².
    fn second_partials(&self, t: &Trig) -> (f64, f64, f64, f64) {
        let k = self;
        let forearm = 2.0 * (k.k23 - k.ia3) * (t.c23 * t.c23 - t.s23 * t.s23);
        // 2 l2b cos(θ2 + θ23): the θ3 partial of the coupling term 2 l2b sin(θ2 + θ23).
        let coupling = 2.0 * k.l2b * (t.c2 * t.c23 - t.s2 * t.s23);
        let d22 = 2.0 * (k.k2 - k.ia2) * (t.c2 * t.c2 - t.s2 * t.s2) + forearm + 2.0 * coupling;
        let d23 = forearm + coupling;
        let d33 = forearm - 2.0 * k.l2b * t.s2 * t.s23;
        (d22, d23, d33, k.l2b * t.c3)
    }
}
