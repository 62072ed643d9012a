//! The plant's linearization in the paper's coordinates X_i = [θm, θ̇m, θ̈m] (MODEL.md §1), and how
//! it relates to the controller's nominal model Ā, B̄ (§7.1, `control::nominal::JerkModel`).
//!
//! The change of coordinates y = (θm, ωm, α(x)) has T = ∂y/∂x = [[I, 0, 0], [0, I, 0],
//! [α_θ, α_ω, P]] with α_θ = ∂α/∂θm, α_ω = ∂α/∂ωm and P = ∂α/∂PL = Dm 𝒜⁻¹, 𝒜 = Jm I + ng² M
//! (= Jm S of §7.1). With A = ∂f/∂x, B = ∂f/∂u, h = 4βe/Vt and Π = ∂ṖL/∂PL =
//! h diag(xv ∂Kq/∂PL − Kt), the plant linearized in y is δẏ = T A T⁻¹ δy + T B δu with
//!
//! ```text
//! T A T⁻¹ = [[0, I, 0], [0, 0, I], [−Q α_θ, α_θ − h Dm P − Q α_ω, α_ω + Q]],   Q = P Π P⁻¹
//! T B     = [0; 0; h Dm 𝒜⁻¹ diag(Kq_i Kv ∂sat/∂u)]
//! ```
//! (grouped by kind; [`in_nominal_coordinates`] returns them interleaved per joint, as X is).
//!
//! At a rest point (ωm = 0, so ∂c/∂θ = ∂c/∂θ̇ = 0; u = 0, so xv = 0, the ∂Kq/∂PL term vanishes and
//! Q = −h Kt I; no load; α = 0, PL holding the arm as [`crate::plant::equilibrium`] sets it):
//! α_ω = −Bm 𝒜⁻¹ and α_θ = −𝒜⁻¹ (G + 3 Gn θm² + ng² ∂g/∂θ), and against §7.1's θ⃛m rows
//! (pos = −h Kt 𝒜⁻¹ (G + Gn θm² + ng² Ĝ), vel = −𝒜⁻¹ (h Kt Bm + G + 3 Gn θm² + h Dm² + ng² ∂g/∂θ),
//! acc = −Bm 𝒜⁻¹ − h Kt I, B₃ = h Dm Kq̄ Kv 𝒜⁻¹):
//! - the integrator chain rows, and the θ̇m and θ̈m columns of the θ⃛m rows, are equal (to
//!   rounding);
//! - the θm columns differ by the leakage acting on tangent minus secant stiffness:
//!   plant − nominal = −h Kt 𝒜⁻¹ [ng² (∂g/∂θ − Ĝ) + 2 Gn diag(θm²)]: the third-order form keeps
//!   g = Ĝ θ and Gn θm³ = (Gn θm²) θm as factors of the state (the paper's eq. 6), the
//!   linearization differentiates them (both are the same at θ = 0);
//! - T B = B̄ diag(Kq_i / Kq̄): equal where the plant's Kq at its PL_i (open side sgn(0) = +1)
//!   is the nominal's Kq̄ (taken at PL = 0.4 Ps).
//!
//! Off a rest point: u ≠ 0 adds E = P h diag(xv ∂Kq/∂PL) P⁻¹ (the ∂Kq/∂PL term the third-order
//! form omits, as it keeps QL = Kq xv undifferentiated) as −E α_θ, −E α_ω and +E to the three
//! column groups; ωm ≠ 0 adds ∂c/∂θ and ∂c/∂θ̇ (the nominal is at θ̇ = 0); α ≠ 0 adds
//! −ng³ 𝒜⁻¹ (∂M/∂θ) α to α_θ. And off an equilibrium T A T⁻¹ is the plant's linearization seen in
//! y, not the Jacobian of ẏ = T f (which adds (∂T/∂x) f).

use nalgebra::{Matrix3, SMatrix};

use super::{PlantJacobian, OMEGA_M, P_L, THETA_M};

/// The plant linearized in X = [θm1, θ̇m1, θ̈m1, θm2, …] (MODEL.md §1): δẊ = a δX + b δu.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperLinearization {
    /// T A T⁻¹ (9×9), X's order.
    pub a: SMatrix<f64, 9, 9>,
    /// T B (9×3), rad/(s³ V) in the θ̈m rows.
    pub b: SMatrix<f64, 9, 3>,
}

impl PaperLinearization {
    /// The θ⃛m rows (3i + 2): comparable with §7.1's A₃ (3×9) and B₃ (3×3).
    pub fn jerk_rows(&self) -> (SMatrix<f64, 3, 9>, Matrix3<f64>) {
        (
            SMatrix::from_fn(|i, c| self.a[(3 * i + 2, c)]),
            Matrix3::from_fn(|i, c| self.b[(3 * i + 2, c)]),
        )
    }
}

/// T A T⁻¹ and T B of the plant's Jacobian `j`, in the paper's order; `None` if ∂α/∂PL is
/// singular (Dm = 0: PL does not reach α, and α is no coordinate).
pub fn in_nominal_coordinates(j: &PlantJacobian) -> Option<PaperLinearization> {
    let a = j.state_matrix();
    let b = j.input_matrix().fixed_columns::<3>(0).into_owned();
    let alpha = j.alpha_m.fixed_columns::<9>(THETA_M).into_owned();
    let p_inv = alpha.fixed_columns::<3>(P_L).into_owned().try_inverse()?;
    let mut t = SMatrix::<f64, 9, 9>::identity();
    t.fixed_rows_mut::<3>(6).copy_from(&alpha);
    let mut t_inv = SMatrix::<f64, 9, 9>::identity();
    t_inv
        .fixed_view_mut::<3, 3>(6, THETA_M)
        .copy_from(&(-p_inv * alpha.fixed_columns::<3>(THETA_M)));
    t_inv
        .fixed_view_mut::<3, 3>(6, OMEGA_M)
        .copy_from(&(-p_inv * alpha.fixed_columns::<3>(OMEGA_M)));
    t_inv.fixed_view_mut::<3, 3>(6, P_L).copy_from(&p_inv);
    let grouped_a = t * a * t_inv;
    let grouped_b = t * b;
    // Grouped index 3k + i (kind k, joint i) to X's 3i + k.
    let g = |x: usize| 3 * (x % 3) + x / 3;
    Some(PaperLinearization {
        a: SMatrix::from_fn(|r, c| grouped_a[(g(r), g(c))]),
        b: SMatrix::from_fn(|r, c| grouped_b[(g(r), c)]),
    })
}
