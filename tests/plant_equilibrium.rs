//! §4 initial state: at rest with PL holding the arm and the valve closed (u = 0), the arm
//! stays put apart from the leakage drift.
//!
//! Drift law. With xv = 0 the continuity equation is 0 = Dm ωm + Kt PL + (Vt/4βe) ṖL, so
//!   Dm Δθm(t) = −Kt ∫₀ᵗ PL dt − (Vt/4βe) (PL(t) − PL(0))                      (*)
//! The leakage lets the motor creep at ωm ≈ −Kt PL/Dm: the arm sags towards gravity. If PL stays
//! within a fraction ε of PL0 (it does while the pose barely moves),
//!   |Δθ| = ng |Δθm| ≤ ng |PL0| (Kt (1 + ε) t + ε Vt/4βe) / Dm.
//! With the §5 value Kt = 1e-12 the creep is not small: at 10 kg with the arm horizontal,
//! PL2 = 7.5 MPa and ωm = Kt PL/Dm = 4.7 rad/s, i.e. the shoulder sinks at 0.47 rad/s (27 °/s)
//! and has fallen ~1.2 rad after 4 s. So the default-Kt test checks (*) itself, an a-priori
//! bound from the largest possible holding pressure, and the creep law; the "stays put" bound
//! is checked on a tight motor (Kt = 1e-15); and with Kt = 0 only rounding remains.

use hydro_pismc::plant::{
    equilibrium, gravity, motor_acceleration, ActuatorParams, Plant, PlantParams,
};
use nalgebra::Vector3;

const T_END: f64 = 4.0;
const H: f64 = 1e-3;
const MAX_STEP: f64 = 1e-4;
const EPS: f64 = 0.01;

fn poses() -> Vec<(Vector3<f64>, f64)> {
    let d = f64::to_radians;
    vec![
        (Vector3::new(0.0, 0.0, 0.0), 0.0),
        (Vector3::new(0.0, 0.0, 0.0), 10.0),
        (Vector3::new(d(30.0), d(-90.0), 0.0), 10.0),
        (Vector3::new(0.0, d(-90.0), d(45.0)), 10.0),
        (Vector3::new(d(-45.0), d(-150.0), d(60.0)), 5.0),
        (Vector3::new(d(90.0), d(20.0), d(100.0)), 0.0),
    ]
}

/// Run 4 s at rest with u = 0; return the plant and the largest |PL − PL0| per joint.
fn run(params: PlantParams, theta0: &Vector3<f64>) -> (Plant, Vector3<f64>) {
    let mut plant = Plant::at_rest(params, theta0);
    let p0 = plant.state.p_l;
    let mut dp_max = Vector3::<f64>::zeros();
    let n = (T_END / H).round() as usize;
    for _ in 0..n {
        let rep = plant.step(H, MAX_STEP).expect("finite");
        assert_eq!(rep.pressure_saturated, [false; 3]);
        dp_max = dp_max.zip_map(&(plant.state.p_l - p0), |m, d| m.max(d.abs()));
    }
    (plant, dp_max)
}

#[test]
fn initial_pressure_holds_gravity() {
    // PL0 = ng g(θ0) / Dm (G = Gn = 0): at t = 0 the motors do not accelerate.
    let params = PlantParams {
        payload: 10.0,
        ..PlantParams::default()
    };
    let th = Vector3::new(0.2, -1.2, 0.9);
    let x = equilibrium(&params, &th);
    let g = gravity(&params.arm, 10.0, &th);
    assert!((x.p_l - g * (0.1 / 1.6e-6)).norm() <= 1e-9 * x.p_l.norm());
    assert!((x.theta_m - th * 10.0).norm() < 1e-12);
    assert_eq!(x.omega_m, Vector3::zeros());
    assert!(motor_acceleration(&params, &x).norm() < 1e-9);
    // With springs, PL also carries G θm + Gn θm³.
    let sp = PlantParams {
        actuator: ActuatorParams {
            g_spring: 0.3,
            gn: 1e-3,
            ..ActuatorParams::default()
        },
        payload: 10.0,
        ..PlantParams::default()
    };
    assert!(motor_acceleration(&sp, &equilibrium(&sp, &th)).norm() < 1e-9);
}

#[test]
fn tight_motor_stays_put_within_the_leakage_bound() {
    for (theta0, mp) in poses() {
        let params = PlantParams {
            actuator: ActuatorParams {
                kt: 1e-15,
                ..ActuatorParams::default()
            },
            payload: mp,
            ..PlantParams::default()
        };
        let a = params.actuator;
        let (plant, dp_max) = run(params, &theta0);
        let x0 = equilibrium(&params, &theta0);
        let drift = plant.theta() - theta0;
        for i in 0..3 {
            let p0 = x0.p_l[i].abs();
            assert!(
                dp_max[i] <= EPS * p0 + 1e-6,
                "pose {theta0:?}: PL{} moved by {}",
                i + 1,
                dp_max[i]
            );
            let sag = a.ng * a.kt * p0 * T_END / a.dm;
            let squeeze = a.ng * EPS * p0 * a.vt / (4.0 * a.beta_e * a.dm);
            let upper = sag * (1.0 + EPS) + squeeze + 1e-12;
            assert!(
                drift[i].abs() <= upper,
                "pose {theta0:?} mp {mp}: joint {} drift {:e} rad > bound {upper:e}",
                i + 1,
                drift[i]
            );
        }
        assert!(drift[0].abs() <= 1e-15, "waist moved by {:e}", drift[0]);
    }
}

#[test]
fn default_leakage_drift_follows_continuity() {
    for (theta0, mp) in poses() {
        let params = PlantParams {
            payload: mp,
            ..PlantParams::default()
        };
        let a = params.actuator;
        let mut plant = Plant::at_rest(params, &theta0);
        let x0 = plant.state;
        // ∫ PL dt by the trapezoid rule on the 1e-4 s grid.
        let dt = 1e-4;
        let n = (T_END / dt).round() as usize;
        let mut int_pl = Vector3::<f64>::zeros();
        let mut p_max = x0.p_l.abs();
        let mut early = x0;
        for k in 0..n {
            if k == n / 8 {
                early = plant.state; // t = 0.5 s: start-up transient gone, pose barely moved
            }
            let before = plant.state.p_l;
            plant.step(dt, MAX_STEP).expect("finite");
            int_pl += (before + plant.state.p_l) * (0.5 * dt);
            p_max = p_max.zip_map(&plant.state.p_l, |m, p| m.max(p.abs()));
        }
        let x = plant.state;
        let dtheta_m = x.theta_m - x0.theta_m;
        let capacitance = a.vt / (4.0 * a.beta_e);
        // Largest holding pressure anywhere: ng g_max / Dm with g_max = g0 (a + b), g0 b.
        let p = &params.arm;
        let a_mom = p.m2 * p.lc2 + (p.m3 + mp) * p.l2;
        let b_mom = p.m3 * p.lc3 + mp * p.l3;
        let g_max = [0.0, p.g0 * (a_mom + b_mom), p.g0 * b_mom];
        for i in 0..3 {
            // (*) holds to the trapezoid rule's accuracy.
            let rhs = -a.kt * int_pl[i] - capacitance * (x.p_l[i] - x0.p_l[i]);
            let lhs = a.dm * dtheta_m[i];
            assert!(
                (lhs - rhs).abs() <= 1e-6 * rhs.abs().max(1e-12),
                "pose {theta0:?} mp {mp} joint {}: Dm Δθm = {lhs:e}, leakage + squeeze = {rhs:e}",
                i + 1
            );
            // A-priori bound: PL stays below the largest static holding pressure plus an allowance
            // for the start-up ring of the oil-column modes, which the shoulder's transient
            // couples into the elbow through M23 (observed up to ~7%; 25% allowed).
            let p_cap = 1.25 * a.ng * g_max[i] / a.dm;
            eprintln!(
                "pose {theta0:?} mp {mp} joint {}: peak |PL| / static max = {:.4}",
                i + 1,
                p_max[i] / (p_cap / 1.25)
            );
            assert!(
                p_max[i] <= p_cap + 1.0,
                "joint {}: |PL| reached {:e} > {p_cap:e}",
                i + 1,
                p_max[i]
            );
            let bound = a.ng * (a.kt * T_END + 2.0 * capacitance) * p_cap / a.dm + 1e-12;
            let drift = a.ng * dtheta_m[i];
            assert!(
                drift.abs() <= bound,
                "joint {}: drift {drift:e} > a-priori bound {bound:e}",
                i + 1
            );
            if x0.p_l[i].abs() > 1e5 {
                // Sag goes against the holding pressure (towards gravity) ...
                assert!(
                    drift * x0.p_l[i] < 0.0,
                    "joint {}: drift {drift:e} not towards gravity",
                    i + 1
                );
                // ... at the quasi-static creep speed ωm = −Kt PL/Dm − ṖL/(4βe/Vt Dm) ≈ −Kt PL/Dm
                // (checked at 0.5 s: later the falling load makes the ṖL term matter).
                let creep = -a.kt * early.p_l[i] / a.dm;
                let w = early.omega_m[i];
                assert!(
                    (w - creep).abs() <= 0.05 * creep.abs() + 1e-9,
                    "pose {theta0:?} joint {}: ωm = {w:e}, creep law {creep:e}",
                    i + 1
                );
            }
        }
        assert!(
            x.theta_m[0] == x0.theta_m[0] && x.omega_m[0] == 0.0,
            "waist moved"
        );
    }
}

#[test]
fn without_leakage_rest_is_exact_to_rounding() {
    for (theta0, mp) in poses() {
        let params = PlantParams {
            actuator: ActuatorParams {
                kt: 0.0,
                ..ActuatorParams::default()
            },
            payload: mp,
            ..PlantParams::default()
        };
        let (plant, dp_max) = run(params, &theta0);
        let drift = (plant.theta() - theta0).abs().max();
        let speed = plant.omega().abs().max();
        let p_scale = equilibrium(&params, &theta0).p_l.abs().max().max(1.0);
        assert!(
            drift <= 1e-12,
            "pose {theta0:?} mp {mp}: drift {drift:e} rad with Kt = 0"
        );
        assert!(
            speed <= 1e-10,
            "pose {theta0:?} mp {mp}: speed {speed:e} rad/s with Kt = 0"
        );
        assert!(dp_max.max() <= 1e-9 * p_scale, "PL moved by {:?}", dp_max);
    }
}
