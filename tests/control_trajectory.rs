//! The reference move of MODEL.md §6 against its closed form and finite differences, and the
//! controller's external-reference inputs against the built-in move.

use hydro_pismc::control::SepticMove;
use hydro_pismc::fmi::{FmuVariables, Instance, Logger};
use hydro_pismc::fmus::PismcController;

#[test]
fn septic_move_has_exact_derivatives_and_the_printed_peak_speeds() {
    let mv = SepticMove::default();
    let d = 1e-6;
    for k in 1..200 {
        let t = k as f64 * 0.01;
        let (a, b, r) = (mv.at(t - d), mv.at(t + d), mv.at(t));
        for i in 0..3 {
            let fd = |x: f64, y: f64| (y - x) / (2.0 * d);
            assert!((fd(a.theta[i], b.theta[i]) - r.omega[i]).abs() < 1e-6);
            assert!((fd(a.omega[i], b.omega[i]) - r.alpha[i]).abs() < 1e-5);
            assert!((fd(a.alpha[i], b.alpha[i]) - r.jerk[i]).abs() < 1e-4);
        }
    }
    // Rest to rest: at 0 and T everything but θ is zero, and θ hits start and goal exactly.
    for (t, theta) in [(0.0, mv.start), (mv.move_time, mv.goal), (3.5, mv.goal)] {
        let r = mv.at(t);
        for (i, want) in theta.iter().enumerate() {
            assert_eq!(r.theta[i], *want);
            assert_eq!([r.omega[i], r.alpha[i], r.jerk[i]], [0.0; 3]);
        }
    }
    // Peak speed of s(τ) = 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷ is ṡ(½) = 35/16: 90° in 2 s → 98.4 °/s.
    let peak = mv.at(1.0).omega.map(f64::to_degrees);
    for (got, want) in peak.iter().zip([98.4375, -98.4375, 49.21875]) {
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    }
}

fn vr(name: &str) -> u32 {
    PismcController::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .expect(name)
        .value_reference
}

fn names(base: &str) -> Vec<u32> {
    (1..=3).map(|i| vr(&format!("{base}[{i}]"))).collect()
}

#[test]
fn external_reference_inputs_reproduce_the_built_in_move() {
    let mv = SepticMove::default();
    let init = |external: bool| {
        let mut c = Instance::<PismcController>::new(Logger::silent());
        c.set_booleans(&[vr("external_reference")], &[external])
            .unwrap();
        c.enter_initialization_mode().unwrap();
        c.exit_initialization_mode().unwrap();
        c
    };
    let (mut built_in, mut external) = (init(false), init(true));
    let h = 1e-4;
    let x_in: Vec<u32> = ["theta_m", "omega_m", "alpha_m"]
        .iter()
        .flat_map(|b| names(b))
        .collect();
    let refs: Vec<u32> = ["theta_ref", "omega_ref", "alpha_ref", "jerk_ref"]
        .iter()
        .flat_map(|b| names(b))
        .collect();
    let outputs: Vec<u32> = ["u", "sigma", "theta_d", "e"]
        .iter()
        .flat_map(|b| names(b))
        .collect();
    for k in 0..20_000 {
        let t = k as f64 * h;
        // A plant-like input: the move itself with a small, varying offset.
        let r = mv.at(t);
        let x: Vec<f64> = [r.theta, r.omega, r.alpha]
            .iter()
            .flat_map(|v| (0..3).map(move |i| (v[i] + 1e-3 * (t * (i + 1) as f64).sin()) / 0.1))
            .collect();
        let reference: Vec<f64> = [r.theta, r.omega, r.alpha, r.jerk]
            .iter()
            .flat_map(|v| v.iter().copied().collect::<Vec<_>>())
            .collect();
        for c in [&mut built_in, &mut external] {
            c.set_reals(&x_in, &x).unwrap();
        }
        external.set_reals(&refs, &reference).unwrap();
        built_in.do_step(t, h).unwrap();
        external.do_step(t, h).unwrap();
        let (mut a, mut b) = ([0.0; 12], [0.0; 12]);
        built_in.get_reals(&outputs, &mut a).unwrap();
        external.get_reals(&outputs, &mut b).unwrap();
        assert_eq!(a, b, "t = {t}");
    }
}
