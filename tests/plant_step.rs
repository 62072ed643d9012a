//! `Plant`: outputs, error handling (state untouched on failure) and the step report.

use hydro_pismc::plant::{gravity, Plant, PlantError, PlantParams, PlantState};
use nalgebra::Vector3;

#[test]
fn outputs_at_rest() {
    let params = PlantParams {
        payload: 10.0,
        ..PlantParams::default()
    };
    let th = Vector3::new(0.4, -1.1, 0.7);
    let plant = Plant::at_rest(params, &th);
    assert!((plant.theta() - th).norm() < 1e-15);
    assert_eq!(plant.omega(), Vector3::zeros());
    assert!(plant.alpha_m().norm() < 1e-9);
    // Holding still, the joints deliver exactly the gravity torque.
    let g = gravity(&params.arm, 10.0, &th);
    assert!((plant.tau() - g).norm() <= 1e-9 * g.norm());
    assert_eq!(plant.excursion(&Default::default()), [false; 3]);
}

#[test]
fn non_finite_results_leave_the_state_alone() {
    let mut plant = Plant::at_rest(PlantParams::default(), &Vector3::new(0.1, -0.3, 0.2));
    let before = plant.state;
    plant.u = Vector3::new(0.0, f64::NAN, 0.0);
    assert_eq!(plant.step(1e-4, 1e-4), Err(PlantError::NonFinite));
    assert_eq!(plant.state, before);

    // An inertia that makes the solve fail (NaN parameters) is reported, not a panic.
    let mut bad = plant;
    bad.u = Vector3::zeros();
    bad.params.arm.m2 = f64::NAN;
    assert_eq!(bad.step(1e-4, 1e-4), Err(PlantError::NonFinite));
    assert_eq!(bad.state, before);

    for (h, m) in [
        (-1e-4, 1e-4),
        (f64::NAN, 1e-4),
        (1e-4, 0.0),
        (1e-4, -1.0),
        (1e-4, f64::INFINITY),
    ] {
        assert!(
            matches!(plant.step(h, m), Err(PlantError::InvalidStep { .. })),
            "h = {h}, max_step = {m}"
        );
        assert_eq!(plant.state, before);
    }
    // 1e12 sub-steps: beyond the per-call work bound, declined before any work.
    assert!(matches!(
        plant.step(1.0, 1e-12),
        Err(PlantError::TooManySubsteps { .. })
    ));
    assert_eq!(plant.state, before);
    plant.u = Vector3::zeros();
    let rep = plant.step(0.0, 1e-4).unwrap();
    assert_eq!(rep.substeps, 0);
    assert_eq!(plant.state, before);
}

#[test]
fn report_flags_pressure_saturation_at_the_end_of_the_step() {
    let params = PlantParams::default();
    let ps = params.actuator.ps;
    // Joint 1 above supply with the valve opened towards it; joint 3 far below with it opened
    // the other way; joint 2 ordinary.
    let state = PlantState {
        theta_m: Vector3::zeros(),
        omega_m: Vector3::zeros(),
        p_l: Vector3::new(1.5 * ps, 0.2 * ps, -1.5 * ps),
    };
    let mut plant = Plant::new(params, state);
    plant.u = Vector3::new(1.0, 1.0, -1.0);
    let rep = plant.step(1e-6, 1e-6).unwrap();
    assert_eq!(rep.pressure_saturated, [true, false, true]);
    // Reversing the spools opens the other side: no clamp.
    plant.u = -plant.u;
    assert_eq!(plant.pressure_saturated(), [false, false, false]);
}

#[test]
fn state_and_params_round_trip_through_serde() {
    // The FMU layer serializes these (postcard); the Vector3 fields go through [f64; 3].
    let s = PlantState {
        theta_m: Vector3::new(1.0, -2.0, 3.5),
        omega_m: Vector3::new(0.25, 0.0, -1e-300),
        p_l: Vector3::new(2.1e7, -4.0, 0.5),
    };
    let bytes = postcard::to_allocvec(&s).unwrap();
    assert_eq!(bytes.len(), 9 * 8, "nine plain f64s");
    assert_eq!(postcard::from_bytes::<PlantState>(&bytes).unwrap(), s);
    let p = PlantParams {
        payload: 7.5,
        ..PlantParams::default()
    };
    let bytes = postcard::to_allocvec(&p).unwrap();
    assert_eq!(postcard::from_bytes::<PlantParams>(&bytes).unwrap(), p);
}

/// A gear ratio whose square overflows (ng is only required to be > 0) must give a non-finite
/// acceleration and a refused step, not a panic: found by the `fmu_state` fuzz target, where
/// scaling M as a whole turned its structural zeros into 0 · ∞ = NaN and tripped the
/// waist-decoupled solve's structure check.
#[test]
fn an_overflowing_gear_ratio_is_refused_not_a_panic() {
    let mut params = PlantParams::default();
    params.actuator.ng = 1e200;
    let state = PlantState {
        theta_m: Vector3::new(1e-200, -2e-200, 3e-200),
        omega_m: Vector3::zeros(),
        p_l: Vector3::new(1e6, 2e6, -1e6),
    };
    let mut plant = Plant::new(params, state);
    assert!(!plant.alpha_m().iter().all(|v| v.is_finite()));
    assert_eq!(plant.step(1e-4, 1e-4), Err(PlantError::NonFinite));
    assert_eq!(plant.state, state);
}
