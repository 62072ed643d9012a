//! A third importer: the Rust `fmi` crate (crates.io, 0.8) loads both packaged FMUs from dist/
//! (zip, modelDescription.xml parsed by its strict schema, the .so through libloading) and the
//! runner's master runs the closed loop Gauss–Seidel for 0.5 s on its instances; the result
//! matches the same loop run in-process on the FMI layer, and an FMU state survives a
//! serialize/deserialize round trip through it.
//!
//! Needs `.venv/bin/hydro-pismc package --out dist` first (scripts/test.sh packages before
//! `cargo test`); a missing dist/ is a failure, not a skip.

mod common;

use common::layer::Layer;
use common::vr_of;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::traits::{FmiImport, FmiStatus};
use fmi::CS;
use hydro_pismc::fmi::{Instance as LayerInstance, Logger};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};
use hydro_pismc_runner::closed_loop::{Cosim, Master, Trace};
use std::path::PathBuf;

const H: f64 = 1e-4;
const STEPS: usize = 5000; // 0.5 s

fn packaged(name: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("dist")
        .join(name);
    assert!(
        path.is_file(),
        "{} is missing: run `.venv/bin/hydro-pismc package --out dist` \
         (bash scripts/test.sh does) before cargo test",
        path.display()
    );
    path
}

fn import(name: &str) -> Fmi2Import {
    fmi::import::from_path(packaged(name))
        .unwrap_or_else(|e| panic!("the fmi crate cannot import {name}: {e}"))
}

/// Value references by name, from the importer's own parse of modelDescription.xml.
fn vrs(import: &Fmi2Import, names: &[&str]) -> Vec<u32> {
    let vars = &import.model_description().model_variables.variables;
    names
        .iter()
        .map(|n| {
            vars.iter()
                .find(|v| v.name == *n)
                .unwrap_or_else(|| panic!("no variable {n}"))
                .value_reference
        })
        .collect()
}

fn start(instance: &mut Instance<CS>, reals: &[(u32, f64)]) {
    instance.setup_experiment(None, 0.0, None).unwrap();
    for &(vr, value) in reals {
        instance.set_real(&[vr], &[value]).unwrap();
    }
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
}

/// The tracking error e (rad) of each sample of the closed loop: the shared master's cosim
/// wiring, Gauss–Seidel (the sample's e is read after the controller's step).
fn errors(trace: &Trace) -> Vec<[f64; 3]> {
    trace.ctrl.iter().map(|c| [c[9], c[10], c[11]]).collect()
}

/// The closed loop through the `fmi` crate's instances (the runner's master drives them).
fn closed_loop_through_the_fmi_crate(payload: f64) -> Vec<[f64; 3]> {
    let (pi, ci) = (
        import("HydraulicManipulator.fmu"),
        import("PismcController.fmu"),
    );
    let mut plant = pi.instantiate_cs("plant", false, false).unwrap();
    let mut ctrl = ci.instantiate_cs("controller", false, false).unwrap();
    assert_eq!(plant.get_version(), "2.0");
    assert_eq!(ctrl.get_types_platform(), "default");
    start(&mut plant, &[(vrs(&pi, &["payload"])[0], payload)]);
    start(&mut ctrl, &[]);
    let closed_loop =
        Cosim::cosim(H, |n| Ok(vrs(&pi, &[n])[0]), |n| Ok(vrs(&ci, &[n])[0])).unwrap();
    // u_max: only the metrics need it.
    let mut trace = Trace::new(H, STEPS as f64 * H, f64::NAN);
    assert_eq!(trace.ctrl.len(), STEPS);
    closed_loop
        .record(Master::GaussSeidel, &mut plant, &mut ctrl, &mut trace)
        .unwrap();
    assert_eq!(plant.last_successful_time().unwrap(), STEPS as f64 * H);
    plant.terminate().unwrap();
    ctrl.terminate().unwrap();
    errors(&trace)
}

/// The same loop on the FMI layer in this process (no shared library, no importer).
fn closed_loop_in_process(payload: f64) -> Vec<[f64; 3]> {
    type P = HydraulicManipulator;
    type C = PismcController;
    let mut plant = LayerInstance::<P>::new(Logger::silent());
    let mut ctrl = LayerInstance::<C>::new(Logger::silent());
    plant
        .set_reals(&[vr_of::<P>("payload")], &[payload])
        .unwrap();
    plant.enter_initialization_mode().unwrap();
    plant.exit_initialization_mode().unwrap();
    ctrl.enter_initialization_mode().unwrap();
    ctrl.exit_initialization_mode().unwrap();
    let closed_loop = Cosim::cosim(H, |n| Ok(vr_of::<P>(n)), |n| Ok(vr_of::<C>(n))).unwrap();
    let mut trace = Trace::new(H, STEPS as f64 * H, f64::NAN);
    closed_loop
        .record(
            Master::GaussSeidel,
            &mut Layer(plant),
            &mut Layer(ctrl),
            &mut trace,
        )
        .unwrap();
    errors(&trace)
}

#[test]
fn the_fmi_crate_runs_both_fmus_in_closed_loop() {
    let through = closed_loop_through_the_fmi_crate(10.0);
    let here = closed_loop_in_process(10.0);
    let worst = |run: &[[f64; 3]]| {
        let mut m = [0.0f64; 3];
        for e in run {
            for j in 0..3 {
                m[j] = m[j].max(e[j].abs().to_degrees());
            }
        }
        m
    };
    let (a, b) = (worst(&through), worst(&here));
    println!("fmi crate, 10 kg, 0.5 s: max |e| = {a:?} deg (in-process {b:?})");
    // PISMC tracks within a fraction of a degree (README: 0.017 / 0.19 / 0.35 deg over 4 s).
    assert!(a.iter().all(|&x| x.is_finite() && x < 0.5), "{a:?}");
    // The packaged binary and the layer in this process compute the same loop.
    for (k, (x, y)) in through.iter().zip(&here).enumerate() {
        for j in 0..3 {
            assert!(
                (x[j] - y[j]).abs() <= 1e-12 * (1.0 + y[j].abs()),
                "step {k}, joint {}: {} vs {}",
                j + 1,
                x[j],
                y[j]
            );
        }
    }
}

#[test]
fn the_fmi_crate_round_trips_a_serialized_state() {
    for name in ["HydraulicManipulator.fmu", "PismcController.fmu"] {
        let imp = import(name);
        let mut a = imp.instantiate_cs("a", false, false).unwrap();
        start(&mut a, &[]);
        let input = vrs(
            &imp,
            &[if name.starts_with("Hydraulic") {
                "u[2]"
            } else {
                "theta_m[2]"
            }],
        );
        let output = vrs(
            &imp,
            &[if name.starts_with("Hydraulic") {
                "theta[2]"
            } else {
                "u[2]"
            }],
        );
        let drive = |i: &mut Instance<CS>, k0: usize, n: usize| -> Vec<f64> {
            let mut out = Vec::new();
            for k in k0..k0 + n {
                let t = k as f64 * H;
                i.set_real(&input, &[0.3 * (7.0 * t).sin()]).unwrap();
                i.do_step(t, H, true).unwrap();
                let mut y = [0.0];
                i.get_real(&output, &mut y).unwrap();
                out.push(y[0]);
            }
            out
        };
        drive(&mut a, 0, 300);
        let state = a.get_fmu_state().unwrap();
        let blob = a.serialize_fmu_state(&state).unwrap();
        assert_eq!(&blob[..8], b"HPFMUST\0");
        let first = drive(&mut a, 300, 300);
        let mut b = imp.instantiate_cs("b", false, false).unwrap();
        let restored = b.deserialize_fmu_state(&blob).unwrap();
        b.set_fmu_state(&restored).ok().unwrap();
        let again = drive(&mut b, 300, 300);
        assert_eq!(
            first.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            again.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            "{name}: the restored instance must continue bit-identically"
        );
        // A damaged blob is refused through this importer too.
        let mut bad = blob.clone();
        bad[blob.len() / 2] ^= 0x10;
        assert!(b.deserialize_fmu_state(&bad).is_err());
    }
}
