//! The plant's error-controlled RK4 (issue 12, items 4 and 14), on the plant directly.
//!
//! Scenario (the issue's): payload 0, θ0 = 0, u = +10 V on every joint reversing every 50 ms,
//! h = 1e-4 s for 0.2 s. Deviation: per state, max over the communication points of
//! |x − x_ref| / max(max |x_ref|, nominal) (nominal: [`StepControl::nominal`]), the worst state.
//! The heavy cases (stiff valves, a stiff spring: long references in a debug build) and the
//! references' own convergence check run through the FMU in tests/python/test_integrator_accuracy.py.

use hydro_pismc::plant::stiffness::StiffTerm;
use hydro_pismc::plant::{
    derivatives, substep_budget, ActuatorParams, Dynamics, Plant, PlantError, PlantParams,
    PlantState, StepControl,
};
use nalgebra::{SMatrix, SVector, Vector3};

const H: f64 = 1e-4;
const STEPS: usize = 2000;

fn square(k: usize) -> f64 {
    if (k / 500).is_multiple_of(2) {
        10.0
    } else {
        -10.0
    }
}

/// States at every communication point; every step's work within the bound.
fn run(params: PlantParams, control: StepControl) -> Result<Vec<SVector<f64, 9>>, PlantError> {
    let mut plant = Plant::at_rest(params, &Vector3::zeros());
    let mut out = vec![plant.state.to_vector()];
    for k in 0..STEPS {
        plant.u = Vector3::repeat(square(k));
        let before = plant;
        match plant.step_with_outputs(H, &control, None) {
            Ok((report, _, _)) => {
                assert!(report.substeps + report.rejected <= substep_budget(H));
            }
            Err(e) => {
                assert_eq!(plant, before, "a failed step changed the plant");
                return Err(e);
            }
        }
        out.push(plant.state.to_vector());
    }
    Ok(out)
}

fn deviation(a: &[SVector<f64, 9>], reference: &[SVector<f64, 9>], params: &PlantParams) -> f64 {
    let nominal = StepControl::nominal(params);
    (0..9)
        .map(|i| {
            let scale = reference
                .iter()
                .map(|x| x[i].abs())
                .fold(nominal[i / 3], f64::max);
            a.iter()
                .zip(reference)
                .map(|(x, r)| (x[i] - r[i]).abs())
                .fold(0.0, f64::max)
                / scale
        })
        .fold(0.0, f64::max)
}

/// The converged reference: tolerance 1e-9 with sub-steps of at most 1e-6 s (3.5e-13 from a
/// tolerance 1e-10 / 1e-7 s run at defaults, measured in the Python test).
fn reference(params: PlantParams) -> Vec<SVector<f64, 9>> {
    run(params, StepControl::new(1e-6, Some(1e-9))).expect("the reference completes")
}

fn accurate_by_default(params: PlantParams) {
    let got = run(params, StepControl::new(1e-4, None)).expect("completes");
    let d = deviation(&got, &reference(params), &params);
    eprintln!("deviation {d:e}");
    assert!(d <= 1e-6, "deviation {d:e}");
}

fn with(change: impl FnOnce(&mut ActuatorParams)) -> PlantParams {
    let mut p = PlantParams::default();
    change(&mut p.actuator);
    p
}

// The fixed-step RK4 was 1.3e-4 away here (the valve clamp's kinks at ±Ps).
#[test]
fn defaults_meet_1e_6_on_the_square_wave() {
    accurate_by_default(PlantParams::default());
}

// Fixed-step: non-finite after 8 fmi2OK steps (the viscous pole Bm/Jm = 1e5 /s).
#[test]
fn heavy_damping_meets_1e_6() {
    accurate_by_default(with(|a| a.bm = 100.0));
}

// Fixed-step: non-finite after 9 steps (the leakage pole 4 βe Kt / Vt = 5.5e4 /s).
#[test]
fn heavy_leakage_meets_1e_6() {
    accurate_by_default(with(|a| a.kt = 1e-9));
}

#[test]
fn a_plant_too_stiff_for_the_work_bound_is_declined_naming_the_valve() {
    // Ps = 1 Pa: the load pressure sits within a fraction of a pascal of the supply, where the
    // valve's square root makes the pressure pole unbounded.
    let params = with(|a| a.ps = 1.0);
    match run(params, StepControl::new(1e-4, None)) {
        Err(e @ PlantError::TooMuchWork { stiffest, .. }) => {
            assert!(e.is_declined());
            assert!(matches!(stiffest, StiffTerm::Valve { .. }), "{e}");
            assert!(e.to_string().contains("per-call work bound"), "{e}");
        }
        other => panic!("expected a declined step, got {:?}", other.map(|r| r.len())),
    }
}

#[test]
fn a_grid_beyond_the_work_bound_is_declined_before_any_work() {
    let mut plant = Plant::at_rest(PlantParams::default(), &Vector3::zeros());
    let before = plant;
    // 1e8 sub-steps of 1e-9 s (the old bound allowed that: about 40 s in one call).
    let e = plant.step(0.1, 1e-9).unwrap_err();
    assert!(
        matches!(e, PlantError::TooManySubsteps { budget, .. } if budget == substep_budget(0.1))
    );
    assert!(e.is_declined());
    assert_eq!(plant, before);
    assert_eq!(substep_budget(1e-4), 10_000);
    assert_eq!(substep_budget(1e-7), 1_000);
    assert_eq!(substep_budget(1e3), 1_000_000);
    // ceil(h · 1e8) between the bounds, at and just off integers.
    for h in [
        1.5e-5f64,
        2.5e-5 + 1e-13,
        1e-4 - 1e-13,
        9.999_999e-3,
        1e-2 - 1e-12,
    ] {
        let n = h * 1e8;
        let ceil = (n.ceil() as usize).clamp(1_000, 1_000_000);
        assert_eq!(substep_budget(h), ceil, "h = {h:e}");
    }
}

#[test]
fn the_default_path_is_the_fixed_step_rk4_bit_for_bit() {
    // The open-loop reference run's setting (10 kg, reach pose, ±0.5 V sines): the error
    // estimate passes every sub-step, so nothing changes from the plain RK4.
    let d = f64::to_radians;
    let params = PlantParams {
        payload: 10.0,
        ..PlantParams::default()
    };
    let mut a = Plant::at_rest(params, &Vector3::new(0.0, d(-90.0), d(45.0)));
    let mut b = a;
    for k in 0..4000 {
        let t = k as f64 * H;
        let w = 2.0 * std::f64::consts::PI * t;
        let u = Vector3::new(0.5 * (0.5 * w).sin(), 0.5 * (0.75 * w).sin(), 0.5 * w.sin());
        (a.u, b.u) = (u, u);
        let report = a.step(H, 1e-4).unwrap();
        assert_eq!((report.substeps, report.rejected), (1, 0));
        b.step_fixed(H, 1e-4).unwrap();
        assert_eq!(a.state, b.state, "step {k}");
    }
}

/// The numerical Jacobian of the right-hand side at `x`.
fn jacobian(params: &PlantParams, x: &PlantState, u: &Vector3<f64>) -> SMatrix<f64, 9, 9> {
    let v = x.to_vector();
    let f = |v: &SVector<f64, 9>| derivatives(params, &PlantState::from_vector(v), u).to_vector();
    let mut j = SMatrix::<f64, 9, 9>::zeros();
    for c in 0..9 {
        let dv = 1e-7 * v[c].abs().max(1e-3);
        let mut up = v;
        let mut down = v;
        up[c] += dv;
        down[c] -= dv;
        j.set_column(c, &((f(&up) - f(&down)) / (2.0 * dv)));
    }
    j
}

#[test]
fn the_stiffness_bound_bounds_the_jacobian_eigenvalues() {
    let d = f64::to_radians;
    let cases = [
        (PlantParams::default(), Vector3::zeros()),
        (with(|a| a.g_spring = 1e6), Vector3::new(0.1, -0.5, 0.4)),
        (with(|a| a.bm = 100.0), Vector3::new(0.0, d(-90.0), d(45.0))),
        (with(|a| a.vt = 1e-7), Vector3::new(0.3, -1.0, 1.0)),
        (with(|a| a.beta_e = 1e12), Vector3::zeros()),
        (with(|a| a.kt = 1e-9), Vector3::new(0.0, d(-45.0), 0.0)),
    ];
    for (params, theta0) in cases {
        let mut x = Plant::at_rest(params, &theta0).state;
        x.omega_m = Vector3::new(3.0, -2.0, 1.0);
        x.p_l = Vector3::new(0.3, -0.5, 0.1) * params.actuator.ps;
        let u = Vector3::new(10.0, -4.0, 2.0);
        let largest = jacobian(&params, &x, &u)
            .complex_eigenvalues()
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max);
        let bound = Dynamics::new(&params).stiffness(&x, &u).rate();
        eprintln!("largest |λ| {largest:.4e}, bound {bound:.4e}");
        assert!(
            largest <= bound,
            "|λ| = {largest:e} above the bound {bound:e}"
        );
    }
}
