//! The in-process FMI layer (`hydro_pismc::fmi::Instance<M>`: state machine, checks, held
//! outputs; no C ABI) as an instance the shared closed-loop master drives
//! (`hydro_pismc_runner::closed_loop`). Used by the tests and, through benches/common, the
//! benches and the instructions example.

use hydro_pismc::fmi::{Failure, FmuModel, Instance};
use hydro_pismc_runner::closed_loop::Slave;

pub struct Layer<M: FmuModel>(pub Instance<M>);

impl<M: FmuModel> Slave for Layer<M> {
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
        self.0.do_step(t, h).map(|_| ())
    }
}
