//! The plant FMU keeps its step's constants (src/plant/simulator.rs `PreparedStep`) between
//! steps behind a dirty flag. Whatever changes them mid-run (the tunable payload, a restored FMU
//! state) must give the bits of the bare plant that rebuilds them every step.

mod common;

use common::{initialized, vr_of};
use hydro_pismc::fmi::Instance;
use hydro_pismc::fmus::HydraulicManipulator;
use hydro_pismc::plant::{Plant, PlantParams, StepControl};
use nalgebra::Vector3;

type P = HydraulicManipulator;
const H: f64 = 1e-4;

fn command(k: usize) -> [f64; 3] {
    let s = if (k / 500).is_multiple_of(2) {
        1.0
    } else {
        -1.0
    };
    [3.0 * s, -2.0 * s, 1.5]
}

fn step_fmu(i: &mut Instance<P>, k: usize) -> [f64; 9] {
    let u: Vec<u32> = (1..=3).map(|j| vr_of::<P>(&format!("u[{j}]"))).collect();
    i.set_reals(&u, &command(k)).unwrap();
    i.do_step(k as f64 * H, H).unwrap();
    let names = ["theta_m", "omega_m", "p_L"];
    let vrs: Vec<u32> = names
        .iter()
        .flat_map(|n| (1..=3).map(move |j| vr_of::<P>(&format!("{n}[{j}]"))))
        .collect();
    let mut x = [0.0; 9];
    i.get_reals(&vrs, &mut x).unwrap();
    x
}

fn step_bare(plant: &mut Plant, k: usize) -> [f64; 9] {
    plant.u = Vector3::from(command(k));
    plant
        .step_with_outputs(H, &StepControl::new(1e-4, None), None)
        .unwrap();
    let s = plant.state;
    let mut x = [0.0; 9];
    x[..3].copy_from_slice(s.theta_m.as_slice());
    x[3..6].copy_from_slice(s.omega_m.as_slice());
    x[6..].copy_from_slice(s.p_l.as_slice());
    x
}

#[test]
fn a_payload_set_mid_run_takes_effect_at_the_next_step() {
    let mut fmu = initialized::<P>();
    let mut bare = Plant::at_rest(PlantParams::default(), &Vector3::zeros());
    for k in 0..3000 {
        if k == 1000 || k == 2000 {
            let payload = if k == 1000 { 10.0 } else { 4.0 };
            fmu.set_reals(&[vr_of::<P>("payload")], &[payload]).unwrap();
            bare.params.payload = payload;
        }
        assert_eq!(step_fmu(&mut fmu, k), step_bare(&mut bare, k), "step {k}");
    }
}

#[test]
fn a_restored_state_steps_with_its_own_payload() {
    // Snapshot at 0 kg, step on at 10 kg, restore: the next steps are the 0 kg ones again.
    let mut fmu = initialized::<P>();
    for k in 0..500 {
        step_fmu(&mut fmu, k);
    }
    let at_zero = fmu.snapshot("zero kg").unwrap();
    let mut twin = initialized::<P>();
    twin.restore(&at_zero).unwrap();
    let expected: Vec<[f64; 9]> = (500..800).map(|k| step_fmu(&mut twin, k)).collect();
    fmu.set_reals(&[vr_of::<P>("payload")], &[10.0]).unwrap();
    for k in 500..800 {
        step_fmu(&mut fmu, k);
    }
    fmu.restore(&at_zero).unwrap();
    let again: Vec<[f64; 9]> = (500..800).map(|k| step_fmu(&mut fmu, k)).collect();
    assert_eq!(again, expected);
}
