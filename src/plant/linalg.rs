//! Small dense solves for the plant, on the stack.

use nalgebra::{Matrix3, Vector3};

/// Solve A x = b for the reflected inertia A = Jm I + ng² M(θ) of §4.
///
/// M12 = M13 = 0 (§2: the waist axis is perpendicular to the shoulder and elbow axes), so A is
/// block-diagonal: the waist is one division and the shoulder–elbow block a 2×2 solve by
/// Cramer's rule. That is a third of the dependent divisions and none of the square roots of a
/// Cholesky factorisation, on the plant's hot path (four solves per RK4 step). For an SPD block
/// (every physical parameter set) Cramer's rule is backward stable; a singular block, possible
/// only with non-physical parameters, gives non-finite entries that the caller's finiteness check
/// reports.
pub fn solve_waist_decoupled(a: &Matrix3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    debug_assert!(a[(0, 1)] == 0.0 && a[(0, 2)] == 0.0 && a[(1, 0)] == 0.0 && a[(2, 0)] == 0.0);
    let (a22, a23, a32, a33) = (a[(1, 1)], a[(1, 2)], a[(2, 1)], a[(2, 2)]);
    let det = a22 * a33 - a23 * a32;
    // Two reciprocals (one packed division) and products instead of three quotients: the
    // divider is the slowest unit on this chain and a third division queues behind the others.
    // Each entry is then within about one ulp of the quotient.
    let (inv_a11, inv_det) = (1.0 / a[(0, 0)], 1.0 / det);
    Vector3::new(
        b[0] * inv_a11,
        (a33 * b[1] - a23 * b[2]) * inv_det,
        (a22 * b[2] - a32 * b[1]) * inv_det,
    )
}

/// A v for a waist-decoupled A (A12 = A13 = A21 = A31 = 0, as in [`solve_waist_decoupled`]):
/// the products with the structural zeros left out (they cannot be folded away: 0 · ∞ is NaN).
/// The same bits as `a * v` for finite v, up to the sign of a zero.
#[inline(always)]
pub fn times_waist_decoupled(a: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        a[(0, 0)] * v[0],
        a[(1, 1)] * v[1] + a[(1, 2)] * v[2],
        a[(2, 1)] * v[1] + a[(2, 2)] * v[2],
    )
}

/// A⁻¹ for the waist-decoupled A of [`solve_waist_decoupled`]: for a caller that applies it to
/// many right-hand sides (the plant's Jacobian has twelve). Its zeros stay exact zeros.
pub fn inverse_waist_decoupled(a: &Matrix3<f64>) -> Matrix3<f64> {
    let (a22, a23, a32, a33) = (a[(1, 1)], a[(1, 2)], a[(2, 1)], a[(2, 2)]);
    let inv_det = 1.0 / (a22 * a33 - a23 * a32);
    Matrix3::new(
        1.0 / a[(0, 0)],
        0.0,
        0.0,
        0.0,
        a33 * inv_det,
        -a23 * inv_det,
        0.0,
        -a32 * inv_det,
        a22 * inv_det,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_general_lu_solve() {
        // A waist-decoupled SPD matrix with a strongly coupled shoulder–elbow block.
        let a = Matrix3::new(3.0, 0.0, 0.0, 0.0, 2.0, 1.5, 0.0, 1.5, 1.25);
        let b = Vector3::new(1.0, -2.0, 0.5);
        let x = solve_waist_decoupled(&a, &b);
        let reference = a.lu().solve(&b).unwrap();
        assert!(
            (x - reference).norm() <= 1e-14 * reference.norm(),
            "{x} vs {reference}"
        );
        assert!((a * x - b).norm() <= 1e-14 * b.norm());
    }

    #[test]
    fn the_inverse_solves_like_the_solve() {
        let a = Matrix3::new(3.0, 0.0, 0.0, 0.0, 2.0, 1.5, 0.0, 1.5, 1.25);
        let b = Vector3::new(1.0, -2.0, 0.5);
        let x = inverse_waist_decoupled(&a) * b;
        assert!((x - solve_waist_decoupled(&a, &b)).norm() <= 1e-14 * x.norm());
    }

    #[test]
    fn the_structured_product_is_the_dense_one_bit_for_bit() {
        // nalgebra's product sums column by column, (a_i1 v1 + a_i2 v2) + a_i3 v3: with the
        // zeros' products (±0) left out the finite sums are the same bits.
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for _ in 0..1000 {
            let (a11, a22, a23, a33) = (next(), next(), next(), next());
            let a = Matrix3::new(a11, 0.0, 0.0, 0.0, a22, a23, 0.0, a23, a33);
            let v = Vector3::new(next(), next(), next());
            let (dense, structured) = (a * v, times_waist_decoupled(&a, &v));
            for i in 0..3 {
                assert_eq!(dense[i].to_bits(), structured[i].to_bits(), "{a} {v}");
            }
        }
    }

    #[test]
    fn a_singular_block_gives_non_finite_entries_not_a_panic() {
        let a = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0);
        let x = solve_waist_decoupled(&a, &Vector3::new(1.0, 1.0, 2.0));
        assert!(x[0].is_finite() && !x[1].is_finite() && !x[2].is_finite());
    }
}
