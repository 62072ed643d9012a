//! Classical fourth-order Runge–Kutta for autonomous systems x' = f(x).
//!
//! The plant's input is held constant over a communication step (zero-order hold), so the
//! right-hand side is autonomous within a step and no time argument is needed.

use nalgebra::SVector;

/// One classical RK4 step of length `dt`.
pub fn rk4_step<const N: usize>(
    mut f: impl FnMut(&SVector<f64, N>) -> SVector<f64, N>,
    x: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let k1 = f(x);
    rk4_step_from(f, x, k1, dt)
}

/// One RK4 step whose first slope k1 = f(x) the caller already has.
pub fn rk4_step_from<const N: usize>(
    mut f: impl FnMut(&SVector<f64, N>) -> SVector<f64, N>,
    x: &SVector<f64, N>,
    k1: SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let k2 = f(&(x + k1 * (0.5 * dt)));
    let k3 = f(&(x + k2 * (0.5 * dt)));
    let k4 = f(&(x + k3 * dt));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0)
}

/// Number of equal sub-steps for an interval `h` with sub-steps no longer than `max_step`:
/// n = ceil(h / max_step), at least 1.
///
/// A ratio such as 3e-4 / 1e-4 can come out as 3.0000000000000004 from rounding; a plain ceil
/// would then take 4 steps. Ratios within a relative 1e-9 above an integer round down to it
/// (the sub-step is then longer than `max_step` by at most that fraction, which is harmless).
pub fn substep_count(h: f64, max_step: f64) -> usize {
    if h <= max_step {
        // The usual co-simulation step: no division at the head of the step's dependent chain.
        return 1;
    }
    let r = h / max_step;
    if r.is_nan() || r <= 1.0 {
        // h a rounding above max_step, or NaN: one step (of length h) is the only sensible answer.
        return 1;
    }
    let n = (r * (1.0 - 1e-9)).ceil();
    // `as` saturates for huge ratios; callers bound h / max_step beforehand.
    (n as usize).max(1)
}

/// Integrate over exactly `h` with n = [`substep_count`] equal RK4 sub-steps of h / n.
///
/// Equal sub-steps (rather than max_step-sized ones plus a remainder) land on t + h with no
/// sliver step. Returns the final state and n.
pub fn integrate<const N: usize>(
    f: impl FnMut(&SVector<f64, N>) -> SVector<f64, N>,
    x: &SVector<f64, N>,
    h: f64,
    max_step: f64,
) -> (SVector<f64, N>, usize) {
    integrate_from(f, x, None, h, max_step)
}

/// [`integrate`] with the first slope f(x) supplied when the caller already computed it.
pub fn integrate_from<const N: usize>(
    mut f: impl FnMut(&SVector<f64, N>) -> SVector<f64, N>,
    x: &SVector<f64, N>,
    first_slope: Option<SVector<f64, N>>,
    h: f64,
    max_step: f64,
) -> (SVector<f64, N>, usize) {
    let n = substep_count(h, max_step);
    // h / 1 is h exactly: a single sub-step needs no division.
    let dt = if n == 1 { h } else { h / n as f64 };
    let mut y = *x;
    let mut k1 = first_slope;
    for _ in 0..n {
        y = match k1.take() {
            Some(k1) => rk4_step_from(&mut f, &y, k1, dt),
            None => rk4_step(&mut f, &y, dt),
        };
    }
    (y, n)
}
