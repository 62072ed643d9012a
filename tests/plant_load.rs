//! The wrist centre and external loads (src/plant/load.rs) against independent expectations:
//! p_tip from rotation matrices (as tests/plant_lagrangian.rs builds the arm), J against central
//! finite differences of p_tip, a payload against the tip force of its weight, the energy balance
//! under an external torque and a tip force, and the FMU's direct feedthrough: θ̈m and T follow a
//! new load at once, exactly on the inputs its ModelStructure/Outputs names.

mod common;

use common::rotations::{ry, rz};

use hydro_pismc::fmi::{Instance, Logger};
use hydro_pismc::fmus::HydraulicManipulator;
use hydro_pismc::plant::{
    equilibrium, mass_matrix, ArmParams, Dynamics, ExternalLoad, Plant, PlantParams, PlantState,
    Reach,
};
use nalgebra::Vector3;

/// The wrist from the links' rotations: shoulder at the origin, each link along its body z.
fn wrist(p: &ArmParams, th: &Vector3<f64>) -> Vector3<f64> {
    let z = Vector3::z();
    let r1 = rz(th[0]);
    r1 * ry(th[1]) * z * p.l2 + r1 * ry(th[1] + th[2]) * z * p.l3
}

/// Angles spread over the Table 1 ranges.
fn poses() -> Vec<Vector3<f64>> {
    let mut out = Vec::new();
    for (i, a) in [-2.5, -1.0, 0.3, 1.7, 2.6].iter().enumerate() {
        out.push(Vector3::new(
            *a,
            -3.0 + 0.9 * i as f64,
            -0.7 + 0.8 * i as f64,
        ));
    }
    out
}

#[test]
fn tip_position_is_the_wrist_of_the_rotated_links() {
    let p = ArmParams::default();
    for th in poses() {
        let d = Reach::of(&p).position(&th) - wrist(&p, &th);
        assert!(d.norm() < 1e-15, "{th:?}: {d:?}");
    }
}

#[test]
fn jacobian_is_the_derivative_of_the_tip_position() {
    let p = ArmParams::default();
    let r = Reach::of(&p);
    let eps = 1e-6;
    for th in poses() {
        let j = r.jacobian(&th);
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = eps;
            let fd = (r.position(&(th + e)) - r.position(&(th - e))) / (2.0 * eps);
            let d = (j.column(k) - fd).norm();
            assert!(d < 1e-9, "{th:?}, column {k}: {d:e}");
        }
        // v_tip = J θ̇ is the time derivative along a motion.
        let w = Vector3::new(0.3, -0.7, 1.1);
        let fd = (r.position(&(th + w * eps)) - r.position(&(th - w * eps))) / (2.0 * eps);
        assert!((r.velocity(&th, &w) - fd).norm() < 1e-9);
    }
}

/// A payload m at the wrist weighs f = −m g0 ẑ there: an arm without payload under that tip force
/// is held at rest by the load pressures that hold the arm with the payload.
#[test]
fn a_tip_force_of_the_payload_s_weight_is_held_like_the_payload() {
    let m = 7.5;
    for th in poses() {
        let with_payload = PlantParams {
            payload: m,
            ..Default::default()
        };
        let held = equilibrium(&with_payload, &th);
        let bare = PlantParams::default();
        let weight = ExternalLoad {
            tau_ext: Vector3::zeros(),
            f_tip: Vector3::new(0.0, 0.0, -m * bare.arm.g0),
        };
        let d = Dynamics::new(&bare);
        let (loaded, _) = d.motor_acceleration_and_link_torque_under(&held, &weight);
        let (unloaded, _) = d.motor_acceleration_and_link_torque_under(&held, &ExternalLoad::NONE);
        // Without the force the same pressures throw the arm; with it, rounding is left.
        assert!(unloaded.norm() > 1.0, "{th:?}: {unloaded:?}");
        assert!(loaded.norm() < 1e-9 * unloaded.norm(), "{th:?}: {loaded:?}");
    }
}

/// Mechanical energy: the arm's kinetic and potential energy plus the motors' kinetic energy
/// (G = Gn = 0: no spring energy).
fn energy(p: &PlantParams, x: &PlantState) -> f64 {
    let a = &p.actuator;
    let (th, w) = (x.theta_m * a.ng, x.omega_m * a.ng);
    let m = mass_matrix(&p.arm, p.payload, &th);
    let arm = &p.arm;
    let (c2, c23) = (th[1].cos(), (th[1] + th[2]).cos());
    let height2 = arm.lc2 * c2;
    let height3 = arm.l2 * c2 + arm.lc3 * c23;
    let height_p = arm.l2 * c2 + arm.l3 * c23;
    let potential = arm.g0 * (arm.m2 * height2 + arm.m3 * height3 + p.payload * height_p);
    0.5 * w.dot(&(m * w)) + potential + 0.5 * a.jm * x.omega_m.norm_squared()
}

/// Power into the mechanics: the motors' Dm PL ωm, minus the viscous Bm ωm², plus the external
/// load's θ̇ · τ_ext + v_tip · f_tip.
fn power(p: &PlantParams, x: &PlantState, load: &ExternalLoad) -> f64 {
    let a = &p.actuator;
    let (th, w) = (x.theta_m * a.ng, x.omega_m * a.ng);
    let v_tip = Reach::of(&p.arm).velocity(&th, &w);
    x.omega_m.dot(&(x.p_l * a.dm)) - a.bm * x.omega_m.norm_squared()
        + w.dot(&load.tau_ext)
        + v_tip.dot(&load.f_tip)
}

#[test]
fn the_external_load_s_work_is_the_change_of_energy_less_the_dissipation() {
    let params = PlantParams {
        payload: 3.0,
        ..Default::default()
    };
    let load = ExternalLoad {
        tau_ext: Vector3::new(4.0, -25.0, 12.0),
        f_tip: Vector3::new(30.0, -20.0, 15.0),
    };
    let mut plant = Plant::at_rest(params, &Vector3::new(0.2, -0.6, 0.9));
    plant.u = Vector3::new(0.5, -0.3, 0.2);
    plant.load = load;
    // 0.04 s at h = 1e-5; Simpson's rule on the step grid for the work.
    let (h, n) = (1e-5, 4000);
    let e0 = energy(&params, &plant.state);
    let load_power =
        |x: &PlantState| power(&params, x, &load) - power(&params, x, &ExternalLoad::NONE);
    let mut powers = vec![power(&params, &plant.state, &load)];
    let mut load_powers = vec![load_power(&plant.state)];
    for _ in 0..n {
        plant.step_fixed(h, h).expect("a step");
        powers.push(power(&params, &plant.state, &load));
        load_powers.push(load_power(&plant.state));
    }
    let simpson = |f: &[f64]| -> f64 {
        (0..n / 2)
            .map(|k| h / 3.0 * (f[2 * k] + 4.0 * f[2 * k + 1] + f[2 * k + 2]))
            .sum()
    };
    let (work, load_work) = (simpson(&powers), simpson(&load_powers));
    let scale: f64 = powers.iter().map(|p| p.abs() * h).sum();
    let de = energy(&params, &plant.state) - e0;
    // Measured: |ΔE − work| = 2e-13 of the scale (RK4 and Simpson at h = 1e-5).
    assert!(
        (de - work).abs() < 1e-10 * scale,
        "ΔE = {de}, work = {work} (scale {scale})"
    );
    // The load's share of the work is far above that residual.
    assert!(load_work.abs() > 1e-3 * scale, "{load_work} of {scale}");
}

fn vr(name: &str) -> u32 {
    common::vr_of::<HydraulicManipulator>(name)
}

fn initialized() -> Instance<HydraulicManipulator> {
    let mut i = Instance::<HydraulicManipulator>::new(Logger::silent());
    i.set_reals(
        &[
            vr("theta0[1]"),
            vr("theta0[2]"),
            vr("theta0[3]"),
            vr("payload"),
        ],
        &[0.3, -0.8, 1.0, 4.0],
    )
    .unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn outputs(i: &mut Instance<HydraulicManipulator>, names: &[String]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let mut out = vec![0.0; vrs.len()];
    i.get_reals(&vrs, &mut out).unwrap();
    out
}

/// Setting a load input changes θ̈m and T before any step, to the plant's own values, and changes
/// exactly the outputs ModelStructure/Outputs says depend on that input.
#[test]
fn alpha_m_and_tau_follow_the_load_inputs_at_once_as_declared() {
    let outs: Vec<String> = ["alpha_m", "tau", "theta_m", "p_L", "p_tip", "v_tip"]
        .iter()
        .flat_map(|b| (1..=3).map(move |k| format!("{b}[{k}]")))
        .collect();
    let inputs: Vec<String> = ["tau_ext", "f_tip", "u"]
        .iter()
        .flat_map(|b| (1..=3).map(move |k| format!("{b}[{k}]")))
        .collect();
    let declared = common::output_dependencies::<HydraulicManipulator>();
    for input in &inputs {
        let mut i = initialized();
        let before = outputs(&mut i, &outs);
        i.set_reals(&[vr(input)], &[37.0]).unwrap();
        let after = outputs(&mut i, &outs);
        for (k, name) in outs.iter().enumerate() {
            let changed = before[k] != after[k];
            let says = declared
                .get(name.as_str())
                .is_some_and(|d| d.iter().any(|n| n == input));
            assert_eq!(changed, says, "{name} after setting {input}");
        }
    }
    // The values are the plant's under that load.
    let mut i = initialized();
    let load = ExternalLoad {
        tau_ext: Vector3::new(5.0, -12.0, 3.0),
        f_tip: Vector3::new(-8.0, 20.0, -40.0),
    };
    let names: Vec<String> = ["tau_ext", "f_tip"]
        .iter()
        .flat_map(|b| (1..=3).map(move |k| format!("{b}[{k}]")))
        .collect();
    let values: Vec<f64> = load
        .tau_ext
        .iter()
        .chain(load.f_tip.iter())
        .copied()
        .collect();
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    i.set_reals(&vrs, &values).unwrap();
    let got = outputs(&mut i, &outs[..6]);
    let params = PlantParams {
        payload: 4.0,
        ..Default::default()
    };
    let x = equilibrium(&params, &Vector3::new(0.3, -0.8, 1.0));
    let (alpha_m, tau) = Dynamics::new(&params).motor_acceleration_and_link_torque_under(&x, &load);
    for k in 0..3 {
        assert_eq!(got[k], alpha_m[k]);
        assert_eq!(got[3 + k], tau[k]);
    }
}
