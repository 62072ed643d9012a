//! The closed loop of MODEL.md §8 (10 kg, continuous law, h = 1e-4) for N steps (argv[1]),
//! through the FMI layer and the runner's master as benches/fmu.rs drives it (the benches'
//! `Loop`), for instruction counts under callgrind (`hydro-pismc instructions`): the plant's and
//! the controller's doStep sit behind non-inlined wrappers so that callgrind's inclusive counts
//! attribute them. Two runs of different N, differenced, cancel start-up and initialization.
#[path = "../benches/common/mod.rs"]
mod common;
use common::{vrs, Layer, Loop};
use hydro_pismc::fmi::{Failure, FmuModel, Instance};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};
use hydro_pismc_runner::closed_loop::Slave;
use std::hint::black_box;

#[inline(never)]
fn plant_do_step(p: &mut Instance<HydraulicManipulator>, t: f64, h: f64) {
    p.do_step(black_box(t), black_box(h)).unwrap();
}
#[inline(never)]
fn controller_do_step(c: &mut Instance<PismcController>, t: f64, h: f64) {
    c.do_step(black_box(t), black_box(h)).unwrap();
}

/// The model's doStep wrapper.
trait Wrapper: FmuModel {
    fn wrapped_do_step(i: &mut Instance<Self>, t: f64, h: f64);
}
impl Wrapper for HydraulicManipulator {
    fn wrapped_do_step(i: &mut Instance<Self>, t: f64, h: f64) {
        plant_do_step(i, t, h)
    }
}
impl Wrapper for PismcController {
    fn wrapped_do_step(i: &mut Instance<Self>, t: f64, h: f64) {
        controller_do_step(i, t, h)
    }
}

/// The layer adapter with its doStep through the model's wrapper.
struct Wrapped<M: FmuModel>(Layer<M>);

impl<M: Wrapper> Slave for Wrapped<M> {
    type Error = Failure;
    #[inline]
    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Failure> {
        self.0.get_reals(vrs, values)
    }
    #[inline]
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Failure> {
        self.0.set_reals(vrs, values)
    }
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Failure> {
        M::wrapped_do_step(&mut self.0 .0, t, h);
        Ok(())
    }
}

fn main() {
    let n: usize = std::env::args().nth(1).map_or(1000, |s| s.parse().unwrap());
    let mut closed_loop = Loop::around(10.0, Wrapped, Wrapped);
    for k in 0..n {
        closed_loop.step(k);
    }
    let mut theta_m = [0.0; 3];
    let vr = vrs::<HydraulicManipulator>(&["theta_m"]);
    closed_loop.plant.get_reals(&vr, &mut theta_m).unwrap();
    println!("{theta_m:?}");
}
