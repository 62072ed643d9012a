//! The wrist centre's position and velocity in a base frame, and external loads on the links.
//!
//! Base frame: origin at the shoulder joint on the waist axis, z up, x along the arm's plane at
//! θ1 = 0. With the upright zero of MODEL.md §1 and rp = l2 sin θ2 + l3 sin(θ2+θ3), the reach from
//! the waist axis,
//!
//! p_tip = [rp cos θ1, rp sin θ1, l2 cos θ2 + l3 cos(θ2+θ3)],
//!
//! v_tip = J(θ) θ̇ with J = ∂p_tip/∂θ. A force f at the wrist centre acts on the joints as
//! Jᵀ f (virtual work); with the external joint torques τ_ext, T_ext = τ_ext + Jᵀ f_tip adds to
//! the torque the actuators deliver: M θ̈ + c + g = T + T_ext.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::arm::PoseTrig;
use super::params::ArmParams;

/// Loads from outside the arm, held over a step like the valve command.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExternalLoad {
    /// τ_ext: torque on link i about joint i's axis, positive in the sense of positive θi, N m.
    #[serde(with = "super::state::vec3")]
    pub tau_ext: Vector3<f64>,
    /// f_tip: force at the wrist centre, base frame, N.
    #[serde(with = "super::state::vec3")]
    pub f_tip: Vector3<f64>,
}

impl ExternalLoad {
    /// No load: the plant of MODEL.md §4 as specified.
    pub const NONE: ExternalLoad = ExternalLoad {
        tau_ext: Vector3::new(0.0, 0.0, 0.0),
        f_tip: Vector3::new(0.0, 0.0, 0.0),
    };

    /// Exactly zero (then the right-hand side skips the load and keeps the unloaded bits).
    #[inline]
    pub fn is_none(&self) -> bool {
        // x == 0.0 (either sign) exactly when its bits without the sign are 0: one test for
        // the six rather than six compares and branches (asked every step).
        self.bits().iter().fold(0, |any, b| any | b << 1) == 0
    }

    /// The same bits as `other` (a sufficient test of equality, cheaper than six float
    /// compares: 0.0 and −0.0 count as different).
    #[inline]
    pub fn same_bits(&self, other: &Self) -> bool {
        let (a, b) = (self.bits(), other.bits());
        (0..6).fold(0, |diff, i| diff | (a[i] ^ b[i])) == 0
    }

    fn bits(&self) -> [u64; 6] {
        let (t, f) = (&self.tau_ext, &self.f_tip);
        [t[0], t[1], t[2], f[0], f[1], f[2]].map(f64::to_bits)
    }

    /// `None` for no load, else the load: what the right-hand side takes.
    #[inline]
    pub fn active(&self) -> Option<&Self> {
        (!self.is_none()).then_some(self)
    }

    /// T_ext = τ_ext + Jᵀ f_tip at waist angle θ1 and the pose's sines and cosines.
    pub fn joint_torque(&self, reach: &Reach, theta1: f64, pose: &PoseTrig) -> Vector3<f64> {
        if self.f_tip == Vector3::zeros() {
            return self.tau_ext;
        }
        let t = TipTrig::at(theta1, pose);
        self.tau_ext + reach.jacobian_at(&t).transpose() * self.f_tip
    }
}

/// The link lengths that place the wrist centre: l2 (shoulder → elbow), l3 (elbow → wrist).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    pub l2: f64,
    pub l3: f64,
}

/// The sines and cosines the tip needs: θ1's own, θ2's and θ2+θ3's from the pose (by angle
/// addition).
pub struct TipTrig {
    s1: f64,
    c1: f64,
    s2: f64,
    c2: f64,
    s23: f64,
    c23: f64,
}

impl TipTrig {
    /// At link angles `theta`.
    pub fn of(theta: &Vector3<f64>) -> Self {
        Self::at(theta[0], &PoseTrig::of(theta))
    }

    /// At waist angle `theta1` and a pose whose θ2, θ3 sines and cosines are known.
    pub fn at(theta1: f64, pose: &PoseTrig) -> Self {
        let (s1, c1) = libm::sincos(theta1);
        let [s2, c2, s3, c3] = pose.sin_cos();
        TipTrig {
            s1,
            c1,
            s2,
            c2,
            s23: s2 * c3 + c2 * s3,
            c23: c2 * c3 - s2 * s3,
        }
    }
}

impl Reach {
    /// The reach of an arm's parameters.
    pub fn of(arm: &ArmParams) -> Self {
        Reach {
            l2: arm.l2,
            l3: arm.l3,
        }
    }

    /// p_tip at link angles `theta`, m.
    pub fn position(&self, theta: &Vector3<f64>) -> Vector3<f64> {
        self.position_at(&TipTrig::of(theta))
    }

    /// p_tip from the angles' sines and cosines.
    pub fn position_at(&self, t: &TipTrig) -> Vector3<f64> {
        let rp = self.l2 * t.s2 + self.l3 * t.s23;
        Vector3::new(rp * t.c1, rp * t.s1, self.l2 * t.c2 + self.l3 * t.c23)
    }

    /// J = ∂p_tip/∂θ at `theta`: column j is the tip's velocity per unit θ̇j.
    pub fn jacobian(&self, theta: &Vector3<f64>) -> Matrix3<f64> {
        self.jacobian_at(&TipTrig::of(theta))
    }

    /// J from the angles' sines and cosines.
    pub fn jacobian_at(&self, t: &TipTrig) -> Matrix3<f64> {
        let rp = self.l2 * t.s2 + self.l3 * t.s23;
        // ∂rp/∂θ2 and ∂rp/∂θ3; the height's derivatives are −rp and −l3 s23.
        let drp2 = self.l2 * t.c2 + self.l3 * t.c23;
        let drp3 = self.l3 * t.c23;
        Matrix3::new(
            -rp * t.s1,
            drp2 * t.c1,
            drp3 * t.c1,
            rp * t.c1,
            drp2 * t.s1,
            drp3 * t.s1,
            0.0,
            -rp,
            -self.l3 * t.s23,
        )
    }

    /// The Hessians ∂²p_i/∂θ∂θ of the tip's three coordinates (x, y, z) from the angles' sines and
    /// cosines: with a force f held, Σ f_i H_i = ∂(Jᵀ f)/∂θ; with θ̇ held, row i of
    /// ∂(J θ̇)/∂θ is (H_i θ̇)ᵀ.
    pub fn hessian_at(&self, t: &TipTrig) -> [Matrix3<f64>; 3] {
        let rp = self.l2 * t.s2 + self.l3 * t.s23;
        // ∂rp/∂θ2 is the height z, ∂rp/∂θ3 = l3 c23; ∂z/∂θ2 = −rp, ∂z/∂θ3 = −l3 s23.
        let z = self.l2 * t.c2 + self.l3 * t.c23;
        let (rp3, z3) = (self.l3 * t.c23, -self.l3 * t.s23);
        // x = rp c1 and y = rp s1 share the in-plane Hessian of rp: [[−rp, ·, ·], [·, −rp, z3],
        // [·, z3, z3]] times c1 (x) or s1 (y), and the waist cross terms ∂rp/∂θk times −s1 or c1.
        let planar = |c: f64, s: f64| {
            let (h12, h13) = (-z * s, -rp3 * s);
            let (h11, h22, h23) = (-rp * c, -rp * c, z3 * c);
            Matrix3::new(h11, h12, h13, h12, h22, h23, h13, h23, h23)
        };
        let height = Matrix3::new(0.0, 0.0, 0.0, 0.0, -z, -rp3, 0.0, -rp3, -rp3);
        [planar(t.c1, t.s1), planar(t.s1, -t.c1), height]
    }

    /// v_tip = J(θ) θ̇, m/s.
    pub fn velocity(&self, theta: &Vector3<f64>, omega: &Vector3<f64>) -> Vector3<f64> {
        self.jacobian(theta) * omega
    }
}
