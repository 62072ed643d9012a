//! What the FMU benches share: value references by name and instances initialized through the
//! FMI layer (state machine, checks, held outputs; no C ABI). Each bench crate (and the
//! instructions example) uses a part of it.
#![allow(dead_code)]

#[path = "../../tests/common/layer.rs"]
mod layer;

pub use layer::Layer;

use hydro_pismc::fmi::{Failure, FmuModel, Instance, Logger};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};
use hydro_pismc_runner::closed_loop::{self, ClosedLoop, Master, Slave, STATE, U};

pub fn vr<M: FmuModel>(name: &str) -> u32 {
    M::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .expect("variable")
        .value_reference
}

/// `base[1]`, `base[2]`, `base[3]` for each base.
pub fn names(bases: &[&str]) -> Vec<String> {
    bases
        .iter()
        .flat_map(|b| (1..=3).map(move |i| format!("{b}[{i}]")))
        .collect()
}

pub fn vrs<M: FmuModel>(bases: &[&str]) -> Vec<u32> {
    names(bases).iter().map(|n| vr::<M>(n)).collect()
}

pub fn initialized<M: FmuModel>(start: &[(&str, f64)]) -> Instance<M> {
    let mut i = Instance::<M>::new(Logger::silent());
    for (n, v) in start {
        i.set_reals(&[vr::<M>(n)], &[*v]).unwrap();
    }
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

/// An instance in the same state (through the layer's own FMU-state path).
pub fn copy<M: FmuModel>(i: &Instance<M>) -> Instance<M> {
    let mut c = Instance::new(Logger::silent());
    c.restore(&i.snapshot("bench").unwrap()).unwrap();
    c
}

/// The closed loop of MODEL.md §8 through the FMI layer and the runner's master: the plant at
/// `payload`, the controller at its defaults, Gauss–Seidel with the controller first, on the
/// exact grid t_k = k h, h = 1e-4; the state and the command exchanged, nothing else read.
/// `P` and `C` are the layer instances inside an adapter ([`Layer`] unless the caller wraps
/// them).
pub struct Loop<P = Layer<HydraulicManipulator>, C = Layer<PismcController>> {
    pub plant: P,
    pub ctrl: C,
    pub coupling: ClosedLoop<9, 9, 3, 3>,
}

pub const H: f64 = 1e-4;

impl Loop {
    pub fn new(payload: f64) -> Self {
        Loop::around(payload, |p| p, |c| c)
    }
}

impl<P: Slave<Error = Failure>, C: Slave<Error = Failure>> Loop<P, C> {
    /// [`Loop::new`] with the plant and the controller each inside the caller's adapter.
    pub fn around(
        payload: f64,
        plant: impl FnOnce(Layer<HydraulicManipulator>) -> P,
        ctrl: impl FnOnce(Layer<PismcController>) -> C,
    ) -> Self {
        type Pl = HydraulicManipulator;
        type Co = PismcController;
        let pvr = |n: &str| Ok(vr::<Pl>(n));
        let cvr = |n: &str| Ok(vr::<Co>(n));
        Loop {
            plant: plant(Layer(initialized::<Pl>(&[("payload", payload)]))),
            ctrl: ctrl(Layer(initialized::<Co>(&[]))),
            coupling: ClosedLoop {
                h: H,
                plant_out: closed_loop::vrs(STATE, pvr).unwrap(),
                ctrl_in: closed_loop::vrs(STATE, cvr).unwrap(),
                ctrl_out: closed_loop::vrs(U, cvr).unwrap(),
                plant_in: closed_loop::vrs(U, pvr).unwrap(),
            },
        }
    }

    /// Step k.
    #[inline]
    pub fn step(&mut self, k: usize) {
        let mut x = [0.0; 9];
        let mut u = [0.0; 3];
        self.coupling
            .step(
                Master::GaussSeidel,
                &mut self.plant,
                &mut self.ctrl,
                k,
                &mut x,
                &mut u,
            )
            .unwrap();
    }
}
