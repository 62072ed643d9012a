//! What the Rust tests of the FMI layer share: a variable's value reference by name, an instance
//! initialized through the layer, and the layer as an instance of the shared closed-loop master.
//! Each test crate uses a part of it.
#![allow(dead_code)]

pub mod layer;
pub mod rng;
pub mod rotations;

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

/// ModelStructure/Outputs of the committed model description, read by the `fmi` crate's schema:
/// each output's name and the names of the inputs it depends on directly.
pub fn output_dependencies<M: FmuModel>() -> std::collections::BTreeMap<String, Vec<String>> {
    use fmi::fmi2::schema::Fmi2ModelDescription;
    use std::str::FromStr;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription")
        .join(format!("{}.xml", M::MODEL_IDENTIFIER));
    let text = std::fs::read_to_string(path).expect("the committed XML");
    let md = Fmi2ModelDescription::from_str(&text).expect("a valid model description");
    let vars = &md.model_variables.variables;
    let name = |index: u32| vars[index as usize - 1].name.clone();
    md.model_structure
        .outputs
        .unknowns
        .iter()
        .map(|u| {
            (
                name(u.index),
                u.dependencies.iter().map(|&d| name(d)).collect(),
            )
        })
        .collect()
}
