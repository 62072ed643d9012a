//! The closed loop of MODEL.md §8 (10 kg, continuous law, h = 1e-4) for N steps (argv[1]),
//! through the FMI layer as benches/fmu.rs drives it, for instruction counts under callgrind
//! (`hydro-pismc instructions`): the plant's and the controller's doStep sit behind
//! non-inlined wrappers so that callgrind's inclusive counts attribute them. Two runs of
//! different N, differenced, cancel start-up and initialization.
#[path = "../benches/common/mod.rs"]
#[allow(dead_code)]
mod common;
use common::{initialized, vrs};
use hydro_pismc::fmi::Instance;
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};
use std::hint::black_box;

#[inline(never)]
fn plant_do_step(p: &mut Instance<HydraulicManipulator>, t: f64, h: f64) {
    p.do_step(black_box(t), black_box(h)).unwrap();
}
#[inline(never)]
fn controller_do_step(c: &mut Instance<PismcController>, t: f64, h: f64) {
    c.do_step(black_box(t), black_box(h)).unwrap();
}

fn main() {
    let n: usize = std::env::args().nth(1).map_or(1000, |s| s.parse().unwrap());
    type P = HydraulicManipulator;
    type C = PismcController;
    let x = ["theta_m", "omega_m", "alpha_m"];
    let mut plant = initialized::<P>(&[("payload", 10.0)]);
    let mut ctrl = initialized::<C>(&[]);
    let (x_out, x_in) = (vrs::<P>(&x), vrs::<C>(&x));
    let (u_out, u_in) = (vrs::<C>(&["u"]), vrs::<P>(&["u"]));
    let h = 1e-4;
    for k in 0..n {
        let t = k as f64 * h;
        let mut xv = [0.0; 9];
        let mut u = [0.0; 3];
        plant.get_reals(&x_out, &mut xv).unwrap();
        ctrl.set_reals(&x_in, &xv).unwrap();
        controller_do_step(&mut ctrl, t, h);
        ctrl.get_reals(&u_out, &mut u).unwrap();
        plant.set_reals(&u_in, &u).unwrap();
        plant_do_step(&mut plant, t, h);
    }
    let mut xv = [0.0; 9];
    plant.get_reals(&x_out, &mut xv).unwrap();
    println!("{:?}", &xv[..3]);
}
