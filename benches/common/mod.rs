//! What the FMU benches share: value references by name and instances initialized through the
//! FMI layer (state machine, checks, held outputs; no C ABI).

use hydro_pismc::fmi::{FmuModel, Instance, Logger};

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
