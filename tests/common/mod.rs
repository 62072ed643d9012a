//! What the Rust tests of the FMI layer share: a variable's value reference by name, an instance
//! initialized through the layer, and the layer as an instance of the shared closed-loop master.
//! Each test crate uses a part of it.
#![allow(dead_code)]

pub mod layer;

use hydro_pismc::fmi::{FmuModel, Instance, Logger};

pub fn vr_of<M: FmuModel>(name: &str) -> u32 {
    M::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

pub fn initialized<M: FmuModel>() -> Instance<M> {
    let mut i = Instance::<M>::new(Logger::silent());
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}
