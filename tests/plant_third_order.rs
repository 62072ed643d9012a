//! The §3 third-order equation, checked on the integrated §4 model:
//!
//! θ⃛m = a·[θm, θ̇m, θ̈m] + n θm³ + n_mixed θm² θ̇m + b u + f T + w Ṫ   (per joint)
//!
//! θ⃛m comes from central differences of the simulated θ̈m (`motor_acceleration`) and Ṫ from
//! central differences of `link_torque`; the coefficients come from `third_order` with Kq at the
//! current spool position and load pressure. Springs G, Gn are switched on so every term is live.

use hydro_pismc::plant::{
    flow_gain, link_torque, motor_acceleration, spool_displacement, third_order, ActuatorParams,
    Plant, PlantParams, PlantState,
};
use nalgebra::Vector3;

const HOLD: f64 = 1e-3;
const DELTA: f64 = 1e-5;
const MAX_STEP: f64 = 1e-5;

fn command(t: f64) -> Vector3<f64> {
    Vector3::from_fn(|i, _| 2.0 * (2.0 * std::f64::consts::PI * 3.0 * t + i as f64).sin())
}

#[test]
fn integrated_model_obeys_the_third_order_form() {
    let params = PlantParams {
        actuator: ActuatorParams {
            g_spring: 0.05,
            gn: 1e-3,
            ..ActuatorParams::default()
        },
        payload: 5.0,
        ..PlantParams::default()
    };
    let a = params.actuator;
    let mut plant = Plant::at_rest(params, &Vector3::new(0.3, -1.0, 0.8));
    let samples = [40usize, 90, 150, 210, 299];
    let mut checked = 0;
    for k in 0..300 {
        plant.u = command(k as f64 * HOLD);
        if !samples.contains(&k) {
            plant.step(HOLD, MAX_STEP).unwrap();
            continue;
        }
        // Three states δ apart in the middle of the hold (u constant across them).
        plant.step(0.5 * HOLD - DELTA, MAX_STEP).unwrap();
        let xa = plant.state;
        plant.step(DELTA, MAX_STEP).unwrap();
        let xb = plant.state;
        plant.step(DELTA, MAX_STEP).unwrap();
        let xc = plant.state;
        plant.step(0.5 * HOLD - DELTA, MAX_STEP).unwrap();
        check(&params, &xa, &xb, &xc, &plant.u, &a);
        checked += 1;
    }
    assert_eq!(checked, samples.len());
}

fn check(
    params: &PlantParams,
    xa: &PlantState,
    xb: &PlantState,
    xc: &PlantState,
    u: &Vector3<f64>,
    a: &ActuatorParams,
) {
    let jerk = (motor_acceleration(params, xc) - motor_acceleration(params, xa)) / (2.0 * DELTA);
    let t_dot = (link_torque(params, xc) - link_torque(params, xa)) / (2.0 * DELTA);
    let t = link_torque(params, xb);
    let alpha = motor_acceleration(params, xb);
    for i in 0..3 {
        let xv = spool_displacement(a, u[i]);
        let kq = flow_gain(a, xv, xb.p_l[i]);
        let c = third_order(a, kq, a.jm);
        let (th, w) = (xb.theta_m[i], xb.omega_m[i]);
        let terms = [
            c.a[0] * th,
            c.a[1] * w,
            c.a[2] * alpha[i],
            c.n * th * th * th,
            c.n_mixed * th * th * w,
            c.b * u[i],
            c.f * t[i],
            c.w * t_dot[i],
        ];
        let rhs: f64 = terms.iter().sum();
        let scale: f64 = terms.iter().map(|x| x.abs()).sum();
        // The terms cancel to ~1e-3 of their magnitude, so the check is against the sum of |terms|.
        // Central differences over δ = 1e-5 s leave ~1e-8 of it (truncation (ωδ)² on the small
        // net jerk plus rounding); a 1% error in any coefficient would show as ≳1e-4.
        let tol = 1e-6 * scale;
        assert!(
            (jerk[i] - rhs).abs() <= tol,
            "joint {}: θ⃛m (FD) = {:e}, §3 form = {rhs:e} (terms {terms:?})",
            i + 1,
            jerk[i]
        );
        // The sample must not be degenerate (a jerk lost in the tolerance proves nothing).
        assert!(
            jerk[i].abs() > 10.0 * tol,
            "joint {}: degenerate sample",
            i + 1
        );
    }
}
