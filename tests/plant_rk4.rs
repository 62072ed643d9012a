//! Classical RK4: exactness on a linear ODE, fourth-order convergence (error ratio ≈ 16 per
//! halving) on a closed-form ODE and on the plant, and equal sub-steps that land on t + h.

use hydro_pismc::plant::{
    derivatives, integrate, rk4_step, substep_count, Plant, PlantParams, PlantState,
};
use nalgebra::{Matrix2, SVector, Vector2, Vector3};

/// Damped rotation x' = A x, exact solution e^{-ζt} R(t) x0.
fn a_mat() -> Matrix2<f64> {
    Matrix2::new(-0.1, 1.0, -1.0, -0.1)
}

fn exact(t: f64, x0: &Vector2<f64>) -> Vector2<f64> {
    let (s, c) = t.sin_cos();
    Matrix2::new(c, s, -s, c) * x0 * (-0.1 * t).exp()
}

#[test]
fn one_step_on_linear_ode_is_the_quartic_taylor_polynomial() {
    // For x' = A x, one RK4 step is exactly (I + Ah + (Ah)²/2 + (Ah)³/6 + (Ah)⁴/24) x.
    let a = a_mat();
    let x0 = Vector2::new(1.0, 0.5);
    let h = 0.3;
    let ah = a * h;
    let taylor =
        Matrix2::identity() + ah + ah * ah / 2.0 + ah * ah * ah / 6.0 + ah * ah * ah * ah / 24.0;
    let y = rk4_step(|x: &SVector<f64, 2>| a * x, &x0, h);
    assert!((y - taylor * x0).norm() < 1e-15);
}

#[test]
fn convergence_order_on_closed_form_ode() {
    let a = a_mat();
    let x0 = Vector2::new(1.0, 0.5);
    let t_end = 2.0;
    let err = |dt: f64| {
        (integrate(|x: &SVector<f64, 2>| a * x, &x0, t_end, dt).0 - exact(t_end, &x0)).norm()
    };
    assert_fourth_order("linear ODE", [err(0.1), err(0.05), err(0.025)]);
}

/// Errors at steps dt, dt/2, dt/4 of a fourth-order method shrink by 2⁴ = 16 per halving.
fn assert_fourth_order(what: &str, [e1, e2, e3]: [f64; 3]) {
    eprintln!(
        "{what}: RK4 errors {e1:e} {e2:e} {e3:e}, ratios {} {}",
        e1 / e2,
        e2 / e3
    );
    for r in [e1 / e2, e2 / e3] {
        assert!(
            (12.0..20.0).contains(&r),
            "{what}: error ratio {r} (errors {e1:e}, {e2:e}, {e3:e})"
        );
    }
}

/// Scaled error between two plant states: rad, rad/s and MPa are each O(1).
fn scaled_err(a: &SVector<f64, 9>, b: &SVector<f64, 9>) -> f64 {
    let sa = PlantState::from_vector(a);
    let sb = PlantState::from_vector(b);
    let e = [
        (sa.theta_m - sb.theta_m).amax(),
        (sa.omega_m - sb.omega_m).amax(),
        (sa.p_l - sb.p_l).amax() / 1e6,
    ];
    e.into_iter().fold(0.0, f64::max)
}

#[test]
fn convergence_order_on_the_plant() {
    // Constant (held) command: a smooth, autonomous right-hand side away from spool reversals.
    let params = PlantParams {
        payload: 5.0,
        ..PlantParams::default()
    };
    let plant = Plant::at_rest(params, &Vector3::new(0.2, -0.8, 0.6));
    let u = Vector3::new(0.5, -0.3, 0.4);
    let f = |v: &SVector<f64, 9>| derivatives(&params, &PlantState::from_vector(v), &u).to_vector();
    let x0 = plant.state.to_vector();
    let t_end = 0.05;
    let reference = integrate(f, &x0, t_end, 1e-4 / 64.0).0;
    let err = |dt: f64| scaled_err(&integrate(f, &x0, t_end, dt).0, &reference);
    assert_fourth_order("plant", [err(4e-4), err(2e-4), err(1e-4)]);
}

#[test]
fn substep_count_rounds_sensibly() {
    assert_eq!(substep_count(1e-4, 1e-4), 1);
    assert_eq!(substep_count(3e-4, 1e-4), 3);
    assert_eq!(substep_count(1e-4 / 3.0, 1e-4), 1);
    assert_eq!(substep_count(7e-4, 1e-4), 7);
    assert_eq!(substep_count(1e-3, 1e-4), 10);
    // Rounding noise above an integer ratio does not add a step ...
    assert_eq!(substep_count((0.1 + 0.2) * 1e-3, 1e-4), 3);
    assert_eq!(substep_count(3e-4 * (1.0 + 1e-12), 1e-4), 3);
    // ... a real excess does.
    assert_eq!(substep_count(3e-4 * (1.0 + 1e-6), 1e-4), 4);
    assert_eq!(substep_count(2.5e-4, 1e-4), 3);
    // Degenerate ratios give one step rather than zero or a panic.
    assert_eq!(substep_count(0.0, 1e-4), 1);
    assert_eq!(substep_count(f64::NAN, 1e-4), 1);
}

#[test]
fn integrate_lands_exactly_on_t_plus_h() {
    // State [t, t²/2]: RK4 integrates this polynomial exactly, so any error would be a wrong
    // total step length.
    let f = |x: &SVector<f64, 2>| Vector2::new(1.0, x[0]);
    for (h, max_step, n_want) in [
        (3e-4, 1e-4, 3),
        (1e-4 / 3.0, 1e-4, 1),
        (1e-3, 1e-4, 10),
        (0.7e-3, 1e-4, 7),
        (1e-4, 1e-4 / 16.0, 16),
    ] {
        let (x, n) = integrate(f, &Vector2::zeros(), h, max_step);
        assert_eq!(n, n_want, "h = {h:e}");
        assert!(
            (x[0] - h).abs() <= 4.0 * f64::EPSILON * h,
            "h = {h:e}: t = {:e}",
            x[0]
        );
        assert!((x[1] - 0.5 * h * h).abs() <= 1e-14 * h * h, "h = {h:e}");
    }
}

#[test]
fn one_long_step_equals_equal_short_steps() {
    // A 3e-4 s step at max_step 1e-4 is three 1e-4 sub-steps: the same as three 1e-4 calls.
    let params = PlantParams::default();
    let mut a = Plant::at_rest(params, &Vector3::new(0.1, -0.5, 0.4));
    a.u = Vector3::new(1.0, -2.0, 0.5);
    let mut b = a;
    let rep = a.step(3e-4, 1e-4).unwrap();
    assert_eq!(rep.substeps, 3);
    for _ in 0..3 {
        assert_eq!(b.step(1e-4, 1e-4).unwrap().substeps, 1);
    }
    let (va, vb) = (a.state.to_vector(), b.state.to_vector());
    for i in 0..9 {
        assert!(
            (va[i] - vb[i]).abs() <= 1e-12 * va[i].abs().max(1e-6),
            "state {i}: {} vs {}",
            va[i],
            vb[i]
        );
    }
}
