//! The closed loop of MODEL.md §8 (10 kg, continuous law, h = 1e-4) for N steps (argv[1]),
//! through the FMI layer as benches/fmu.rs drives it (the benches' `Loop`), for instruction
//! counts under callgrind (`hydro-pismc instructions`): the plant's and the controller's doStep
//! sit behind non-inlined wrappers so that callgrind's inclusive counts attribute them. Two runs
//! of different N, differenced, cancel start-up and initialization.
#[path = "../benches/common/mod.rs"]
mod common;
use common::{vrs, Loop};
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
    let mut closed_loop = Loop::new(10.0);
    for k in 0..n {
        closed_loop.step_with(k, 1e-4, controller_do_step, plant_do_step);
    }
    let mut theta_m = [0.0; 3];
    let vr = vrs::<HydraulicManipulator>(&["theta_m"]);
    closed_loop.plant.get_reals(&vr, &mut theta_m).unwrap();
    println!("{theta_m:?}");
}
