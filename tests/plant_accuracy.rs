//! Integration accuracy requirement: at max_step = 1e-4 s, 4 s of open-loop motion with a
//! varying command (u_i = 0.3 sin(2π·0.5 t + i) V, held over 1e-4 s communication steps) agrees
//! with a 16× finer run to 1e-6 relative to each state's range over the run.
//!
//! `accuracy_sweep` (ignored; run with `--release -- --ignored --nocapture`) prints the
//! deviation for a range of max_step values.

use hydro_pismc::plant::{Plant, PlantParams};
use nalgebra::{SVector, Vector3};

const H: f64 = 1e-4;
const T_END: f64 = 4.0;

fn command(t: f64) -> Vector3<f64> {
    Vector3::from_fn(|i, _| 0.3 * (2.0 * std::f64::consts::PI * 0.5 * t + i as f64).sin())
}

/// The state at every communication point (step H).
fn run(theta0: &Vector3<f64>, mp: f64, max_step: f64) -> Vec<SVector<f64, 9>> {
    run_with(theta0, mp, H, max_step)
}

/// The state at every communication point of step `h` (u sampled and held over each).
fn run_with(theta0: &Vector3<f64>, mp: f64, h: f64, max_step: f64) -> Vec<SVector<f64, 9>> {
    let params = PlantParams {
        payload: mp,
        ..PlantParams::default()
    };
    let mut plant = Plant::at_rest(params, theta0);
    let n = (T_END / h).round() as usize;
    let mut out = Vec::with_capacity(n + 1);
    out.push(plant.state.to_vector());
    for k in 0..n {
        plant.u = command(k as f64 * h);
        plant.step(h, max_step).expect("finite");
        out.push(plant.state.to_vector());
    }
    out
}

/// max over time and states of |coarse − fine| / (range of that state in the fine run).
fn relative_deviation(coarse: &[SVector<f64, 9>], fine: &[SVector<f64, 9>]) -> (f64, usize) {
    let mut worst = (0.0, 0);
    for i in 0..9 {
        let (lo, hi) = fine
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                (l.min(x[i]), h.max(x[i]))
            });
        let range = (hi - lo).max(1e-300);
        let dev = coarse
            .iter()
            .zip(fine)
            .map(|(c, f)| (c[i] - f[i]).abs())
            .fold(0.0, f64::max)
            / range;
        if dev > worst.0 {
            worst = (dev, i);
        }
    }
    worst
}

fn cases() -> Vec<(Vector3<f64>, f64)> {
    let d = f64::to_radians;
    vec![
        (Vector3::zeros(), 0.0),
        (Vector3::zeros(), 10.0),
        (Vector3::new(0.0, d(-90.0), d(45.0)), 10.0),
    ]
}

fn check_case(theta0: Vector3<f64>, mp: f64) {
    let fine = run(&theta0, mp, H / 16.0);
    let coarse = run(&theta0, mp, H);
    let (dev, which) = relative_deviation(&coarse, &fine);
    eprintln!(
        "θ0 = {:?}, mp = {mp}: max relative deviation {dev:e} (state {which})",
        theta0.as_slice()
    );
    assert!(
        dev <= 1e-6,
        "θ0 = {theta0:?}, mp = {mp}: deviation {dev:e} in state {which}"
    );
}

// One test per case so the harness runs them in parallel.
#[test]
fn rk4_at_1e_4_meets_1e_6_relative_upright_empty() {
    let (theta0, mp) = cases()[0];
    check_case(theta0, mp);
}

#[test]
fn rk4_at_1e_4_meets_1e_6_relative_upright_10kg() {
    let (theta0, mp) = cases()[1];
    check_case(theta0, mp);
}

#[test]
fn rk4_at_1e_4_meets_1e_6_relative_reach_10kg() {
    let (theta0, mp) = cases()[2];
    check_case(theta0, mp);
}

#[test]
#[ignore = "measurement: prints deviation vs max_step"]
fn accuracy_sweep() {
    for (theta0, mp) in cases() {
        let fine = run(&theta0, mp, H / 64.0);
        for div in [1.0, 2.0, 4.0, 16.0] {
            let (dev, which) = relative_deviation(&run(&theta0, mp, H / div), &fine);
            eprintln!(
                "θ0 = {:?}, mp = {mp}: max_step = 1e-4/{div}: {dev:e} (state {which})",
                theta0.as_slice()
            );
        }
        // A sub-step longer than 1e-4 needs a longer communication step (the input changes at
        // every communication point); hold u over h and compare with h/64 at the same h.
        for h in [2e-4, 3e-4, 4e-4, 5e-4] {
            let fine = run_with(&theta0, mp, h, h / 64.0);
            let (dev, which) = relative_deviation(&run_with(&theta0, mp, h, h), &fine);
            eprintln!(
                "θ0 = {:?}, mp = {mp}: h = max_step = {h:e}: {dev:e} (state {which})",
                theta0.as_slice()
            );
        }
    }
}
