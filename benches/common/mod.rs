//! What the FMU benches share: value references by name and instances initialized through the
//! FMI layer (state machine, checks, held outputs; no C ABI). Each bench crate (and the
//! instructions example) uses a part of it.
#![allow(dead_code)]

use hydro_pismc::fmi::{FmuModel, Instance, Logger};
use hydro_pismc::fmus::{HydraulicManipulator, PismcController};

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

/// The closed loop of MODEL.md §8 through the FMI layer: the plant at `payload`, the controller
/// at its defaults, Gauss–Seidel with the controller first, on the exact grid t_k = k h.
pub struct Loop {
    pub plant: Instance<HydraulicManipulator>,
    pub ctrl: Instance<PismcController>,
    pub x_out: Vec<u32>,
    pub x_in: Vec<u32>,
    pub u_out: Vec<u32>,
    pub u_in: Vec<u32>,
}

impl Loop {
    pub fn new(payload: f64) -> Self {
        type P = HydraulicManipulator;
        type C = PismcController;
        let x = ["theta_m", "omega_m", "alpha_m"];
        Loop {
            plant: initialized::<P>(&[("payload", payload)]),
            ctrl: initialized::<C>(&[]),
            x_out: vrs::<P>(&x),
            x_in: vrs::<C>(&x),
            u_out: vrs::<C>(&["u"]),
            u_in: vrs::<P>(&["u"]),
        }
    }

    /// Step k of length h.
    pub fn step(&mut self, k: usize, h: f64) {
        self.step_with(
            k,
            h,
            |c, t, h| {
                c.do_step(t, h).unwrap();
            },
            |p, t, h| {
                p.do_step(t, h).unwrap();
            },
        );
    }

    /// [`Loop::step`] with each FMU's doStep made by the caller (behind a non-inlined wrapper,
    /// for callgrind's attribution).
    pub fn step_with(
        &mut self,
        k: usize,
        h: f64,
        ctrl_step: impl FnOnce(&mut Instance<PismcController>, f64, f64),
        plant_step: impl FnOnce(&mut Instance<HydraulicManipulator>, f64, f64),
    ) {
        let t = k as f64 * h;
        let mut x = [0.0; 9];
        let mut u = [0.0; 3];
        self.plant.get_reals(&self.x_out, &mut x).unwrap();
        self.ctrl.set_reals(&self.x_in, &x).unwrap();
        ctrl_step(&mut self.ctrl, t, h);
        self.ctrl.get_reals(&self.u_out, &mut u).unwrap();
        self.plant.set_reals(&self.u_in, &u).unwrap();
        plant_step(&mut self.plant, t, h);
    }
}
