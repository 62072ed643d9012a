//! Small dense solves for the plant, on the stack.

use nalgebra::{Matrix3, Vector3};

/// Solve A x = b for a 3×3 matrix expected to be symmetric positive definite.
///
/// Cholesky first (the (Jm I + ng² M) of §4 is SPD for any physical parameter set); LU with
/// partial pivoting if that fails (e.g. a negative inertia from bad parameters); NaNs if both fail,
/// so that the caller's finiteness check reports it instead of this function panicking.
pub fn solve_spd3(a: &Matrix3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    if let Some(ch) = a.cholesky() {
        return ch.solve(b);
    }
    a.lu().solve(b).unwrap_or_else(|| Vector3::repeat(f64::NAN))
}
