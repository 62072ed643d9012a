//! The exact Jacobian of the plant of MODEL.md §4: the partials of θ̈m (α), ṖL, the link torque T,
//! p_tip and v_tip with respect to the state (θm, ωm, PL), the command u and the external load
//! (τ_ext, f_tip), analytically (to rounding; no finite differences). It is what
//! fmi2GetDirectionalDerivative and a Model Exchange importer's Newton iterations need.
//!
//! The torque balance (Jm I + ng² M(θ)) α = r with r = Dm PL − Bm ωm − G θm − Gn θm³
//! − ng (c(θ, θ̇) + g(θ)) + ng T_ext(θ) (θ = ng θm, θ̇ = ng ωm, T_ext = τ_ext + Jᵀ f_tip)
//! differentiates to (Jm I + ng² M) ∂α = ∂r − ng (∂M/∂θ · θ̈) ∂θ. Its pose and speed terms group
//! into the inverse dynamics τ_id = M θ̈ + c + g − T_ext held at θ̈ = ng α
//! ([`crate::plant::arm::InverseDynamicsPartials`], [`Reach::hessian_at`]): (Jm I + ng² M) ∂α/∂θm = −diag(G + 3 Gn θm²) − ng² ∂τ_id/∂θ and
//! (Jm I + ng² M) ∂α/∂ωm = −Bm I − ng² ∂c/∂θ̇. The link torque T = τ_id then has
//! ∂T = ∂τ_id + ng M ∂α.
//!
//! ṖL = (4βe/Vt)(Kq xv − Dm ωm − Kt PL) is piecewise smooth; at its kinks this module takes:
//! - |u| = u_max exactly: ∂xv/∂u = Kv (the linear branch [`spool_displacement`] takes there; the
//!   left derivative at +u_max); beyond it 0.
//! - u = 0 (xv = 0): ∂ṖL/∂u = (4βe/Vt) Kq Kv with Kq on the side sgn(0) = +1 opens (the right
//!   derivative; the left one has Kq at Ps + PL). ∂ṖL/∂PL is continuous there (xv ∂Kq/∂PL = 0).
//! - margin Ps − sgn(xv) PL ≤ 0 (the square root's clamp): ∂Kq/∂PL = 0, so ∂ṖL/∂PL = −(4βe/Vt) Kt.
//!   As the margin → 0+ the slope −sgn(xv) Cd w / (2 √(ρ · margin)) is unbounded: a Newton
//!   iteration near a valve side's supply pressure sees a steep but finite Jacobian.
//!
//! [`paper_coordinates`] relates the state matrix to the controller's nominal model (§7.1).

use nalgebra::{Matrix3, SMatrix, Scalar, Vector3};

use super::actuator::{flow_gain_from, open_side, pressure_margin, spool_displacement};
use super::dynamics::Dynamics;
use super::linalg::inverse_waist_decoupled;
use super::load::{ExternalLoad, Reach, TipTrig};
use super::params::{ActuatorParams, PlantParams};
use super::state::PlantState;

pub mod paper_coordinates;
mod sparsity;

pub use paper_coordinates::{in_nominal_coordinates, PaperLinearization};
pub use sparsity::sparsity;

/// Number of knowns (columns): θm, ωm, PL, u, τ_ext, f_tip, three each.
pub const KNOWNS: usize = 18;
/// First column of θm (motor angles).
pub const THETA_M: usize = 0;
/// First column of ωm (motor speeds).
pub const OMEGA_M: usize = 3;
/// First column of PL (load pressures).
pub const P_L: usize = 6;
/// First column of u (valve commands).
pub const U: usize = 9;
/// First column of τ_ext (external joint torques).
pub const TAU_EXT: usize = 12;
/// First column of f_tip (force at the wrist centre).
pub const F_TIP: usize = 15;

/// One 3×18 block per unknown: rows are joints (or x, y, z for the tip), columns the knowns
/// ([`THETA_M`] … [`F_TIP`]). `T = f64` holds values ([`PlantJacobian`]), `T = bool` a pattern
/// ([`PlantSparsity`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantPartials<T: Scalar> {
    /// ∂α/∂(knowns), α = θ̈m the motor accelerations.
    pub alpha_m: SMatrix<T, 3, KNOWNS>,
    /// ∂ṖL/∂(knowns).
    pub p_rate: SMatrix<T, 3, KNOWNS>,
    /// ∂T/∂(knowns), T = M θ̈ + c + g − T_ext the link torque the actuators deliver.
    pub tau: SMatrix<T, 3, KNOWNS>,
    /// ∂p_tip/∂(knowns), the wrist centre's position.
    pub p_tip: SMatrix<T, 3, KNOWNS>,
    /// ∂v_tip/∂(knowns), the wrist centre's velocity.
    pub v_tip: SMatrix<T, 3, KNOWNS>,
}

/// The partials' values at one point.
pub type PlantJacobian = PlantPartials<f64>;
/// Which partials may be non-zero ([`sparsity`]).
pub type PlantSparsity = PlantPartials<bool>;

impl<T: Scalar> PlantPartials<T> {
    /// The five blocks with their unknowns' names, in the struct's order.
    pub fn blocks(&self) -> [(&'static str, &SMatrix<T, 3, KNOWNS>); 5] {
        [
            ("alpha_m", &self.alpha_m),
            ("p_rate", &self.p_rate),
            ("tau", &self.tau),
            ("p_tip", &self.p_tip),
            ("v_tip", &self.v_tip),
        ]
    }
}

impl PlantJacobian {
    /// The Jacobian for the parameters `params` at state `x`, command `u` (V) and `load`.
    pub fn at(params: &PlantParams, x: &PlantState, u: &Vector3<f64>, load: &ExternalLoad) -> Self {
        Self::of(&Dynamics::new(params), &Reach::of(&params.arm), x, u, load)
    }

    /// [`PlantJacobian::at`] with the right-hand side's constants prepared (`reach`: same arm).
    pub fn of(
        dynamics: &Dynamics,
        reach: &Reach,
        x: &PlantState,
        u: &Vector3<f64>,
        load: &ExternalLoad,
    ) -> Self {
        let a = dynamics.actuator();
        let ng = a.ng;
        let pose = dynamics.pose(x);
        let (alpha, _) = dynamics.motor_acceleration_and_link_torque_under(x, load);
        let omega = x.omega_m * ng;
        let arm =
            dynamics
                .arm_coefficients()
                .inverse_dynamics_partials(&pose, &omega, &(alpha * ng));
        let tip = TipTrig::at(x.theta_m[0] * ng, &pose);
        let jac = reach.jacobian_at(&tip);
        let jac_t = jac.transpose();
        let hess = reach.hessian_at(&tip);
        let f = &load.f_tip;
        // ∂(Jᵀ f)/∂θ and ∂(J θ̇)/∂θ: two contractions of the tip's Hessians.
        let load_stiffness = hess[0] * f[0] + hess[1] * f[1] + hess[2] * f[2];
        let tip_rate = Matrix3::from_rows(&[
            (hess[0] * omega).transpose(),
            (hess[1] * omega).transpose(),
            (hess[2] * omega).transpose(),
        ]);

        let inv = inverse_waist_decoupled(&reflected_inertia(&arm.m, ng, a.jm));
        let ng2 = ng * ng;
        // ∂τ_id/∂θ at fixed θ̈, with the load's stiffness.
        let d_theta = arm.d_theta - load_stiffness;
        let springs = Matrix3::from_diagonal(&x.theta_m.map(|t| a.g_spring + 3.0 * a.gn * t * t));
        let alpha_theta = -inv * (springs + d_theta * ng2);
        let alpha_omega = -inv * (Matrix3::identity() * a.bm + arm.d_omega * ng2);
        let alpha_pl = inv * a.dm;
        let alpha_tau = inv * ng;
        let alpha_f = alpha_tau * jac_t;
        let m_ng = arm.m * ng;

        PlantPartials {
            alpha_m: assemble([alpha_theta, alpha_omega, alpha_pl, Z, alpha_tau, alpha_f]),
            p_rate: pressure_rate_partials(dynamics, x, u),
            tau: assemble([
                d_theta * ng + m_ng * alpha_theta,
                arm.d_omega * ng + m_ng * alpha_omega,
                m_ng * alpha_pl,
                Z,
                m_ng * alpha_tau - Matrix3::identity(),
                m_ng * alpha_f - jac_t,
            ]),
            p_tip: assemble([jac * ng, Z, Z, Z, Z, Z]),
            v_tip: assemble([tip_rate * ng, jac * ng, Z, Z, Z, Z]),
        }
    }

    /// A = ∂f/∂x (9×9) of f = (ωm, α, ṖL), x = (θm, ωm, PL) in [`PlantState::to_vector`]'s order.
    pub fn state_matrix(&self) -> SMatrix<f64, 9, 9> {
        let mut a = SMatrix::<f64, 9, 9>::zeros();
        a.fixed_view_mut::<3, 3>(0, OMEGA_M)
            .copy_from(&Matrix3::identity());
        a.fixed_view_mut::<3, 9>(3, 0)
            .copy_from(&self.alpha_m.fixed_columns::<9>(THETA_M));
        a.fixed_view_mut::<3, 9>(6, 0)
            .copy_from(&self.p_rate.fixed_columns::<9>(THETA_M));
        a
    }

    /// B = ∂f/∂(u, τ_ext, f_tip) (9×9) of f = (ωm, α, ṖL).
    pub fn input_matrix(&self) -> SMatrix<f64, 9, 9> {
        let mut b = SMatrix::<f64, 9, 9>::zeros();
        b.fixed_view_mut::<3, 9>(3, 0)
            .copy_from(&self.alpha_m.fixed_columns::<9>(U));
        b.fixed_view_mut::<3, 9>(6, 0)
            .copy_from(&self.p_rate.fixed_columns::<9>(U));
        b
    }

    /// The entries that are non-zero here (to compare with [`sparsity`]).
    pub fn pattern(&self) -> PlantSparsity {
        let nz = |m: &SMatrix<f64, 3, KNOWNS>| m.map(|v| v != 0.0);
        PlantPartials {
            alpha_m: nz(&self.alpha_m),
            p_rate: nz(&self.p_rate),
            tau: nz(&self.tau),
            p_tip: nz(&self.p_tip),
            v_tip: nz(&self.v_tip),
        }
    }
}

const Z: Matrix3<f64> = Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);

/// A 3×18 block from its six 3×3 column groups (θm, ωm, PL, u, τ_ext, f_tip).
fn assemble(groups: [Matrix3<f64>; 6]) -> SMatrix<f64, 3, KNOWNS> {
    let mut m = SMatrix::<f64, 3, KNOWNS>::zeros();
    for (k, g) in groups.iter().enumerate() {
        m.fixed_view_mut::<3, 3>(0, 3 * k).copy_from(g);
    }
    m
}

/// Jm I + ng² M entry by entry, M's structural zeros kept (as the plant's solve builds it).
fn reflected_inertia(m: &Matrix3<f64>, ng: f64, jm: f64) -> Matrix3<f64> {
    let mut lhs = m * (ng * ng);
    for i in 0..3 {
        lhs[(i, i)] += jm;
    }
    lhs.fixed_view_mut::<1, 2>(0, 1).fill(0.0);
    lhs.fixed_view_mut::<2, 1>(1, 0).fill(0.0);
    lhs
}

/// ∂ṖL/∂(knowns): per joint, −h Dm on ωm, h (xv ∂Kq/∂PL − Kt) on PL, h Kq ∂xv/∂u on u (h = 4βe/Vt).
fn pressure_rate_partials(
    dynamics: &Dynamics,
    x: &PlantState,
    u: &Vector3<f64>,
) -> SMatrix<f64, 3, KNOWNS> {
    let a = dynamics.actuator();
    let (h, orifice) = (dynamics.four_beta_over_vt(), dynamics.orifice());
    let mut m = SMatrix::<f64, 3, KNOWNS>::zeros();
    for i in 0..3 {
        let xv = spool_displacement(a, u[i]);
        let kq = flow_gain_from(orifice, a.ps, xv, x.p_l[i]);
        m[(i, OMEGA_M + i)] = -h * a.dm;
        m[(i, P_L + i)] = h * (xv * flow_gain_slope(orifice, a.ps, xv, x.p_l[i]) - a.kt);
        m[(i, U + i)] = h * kq * spool_gain(a, u[i]);
    }
    m
}

/// ∂xv/∂u: Kv inside |u| ≤ u_max (the linear branch of [`spool_displacement`], which it also
/// takes at |u| = u_max), 0 in saturation; NaN for a NaN command.
fn spool_gain(a: &ActuatorParams, u: f64) -> f64 {
    if u.abs() <= a.u_max {
        a.kv
    } else if u.is_nan() {
        u
    } else {
        0.0
    }
}

/// ∂Kq/∂PL = −sgn(xv) Cd w / (2 √(ρ · margin)) while the margin Ps − sgn(xv) PL is > 0; 0 once the
/// clamp holds Kq at 0 (margin ≤ 0). Kq's side is fixed by xv, so PL moves only the margin.
fn flow_gain_slope(orifice: f64, ps: f64, xv: f64, p_l: f64) -> f64 {
    let side = open_side(xv);
    let margin = pressure_margin(ps, side, p_l);
    if margin > 0.0 {
        -side * orifice / (2.0 * margin.sqrt())
    } else {
        0.0
    }
}
