//! Generates every FMU's interface from its declaration (`src/fmus/*/interface.rs`, in the words
//! of `src/fmi/declare.rs`): per FMU, `OUT_DIR/<modelIdentifier>.xml` (the modelDescription, with
//! its GUID a hash of the text) and `OUT_DIR/<modelIdentifier>.rs` (the variable table, the `Io`
//! block and the typed get/set/check the model's module includes); once, the enumeration types
//! the defaults of the plant's parameter structs and the list of every FMU's description. `modelDescription/` holds the committed
//! copies of the XML; `tests/model_descriptions.rs` keeps them equal to these.

use std::{env, fs, path::Path};

// The declarations are plain data in the library's own files, compiled here too; these modules
// give them the paths they have in the library (`crate::fmi::declare`, `crate::fmus::...`).
#[path = "src/fmi/declare.rs"]
pub mod declare;
#[path = "src/fmus/hydraulic_manipulator/interface.rs"]
pub mod hydraulic_manipulator_interface;
#[path = "src/fmus/pass_through/interface.rs"]
pub mod pass_through_interface;
#[path = "src/fmus/pismc_controller/interface.rs"]
pub mod pismc_controller_interface;
#[path = "src/fmus/plant_parameters.rs"]
pub mod plant_parameters;
#[path = "src/fmus/units.rs"]
pub mod units;

mod fmi {
    pub use crate::declare;
}
mod fmus {
    pub use crate::plant_parameters;
    pub mod hydraulic_manipulator {
        pub use crate::hydraulic_manipulator_interface as interface;
    }
    pub mod pismc_controller {
        pub use crate::pismc_controller_interface as interface;
    }
}

#[path = "codegen/rust.rs"]
mod rust;
#[path = "codegen/scalars.rs"]
mod scalars;
#[path = "codegen/xml.rs"]
mod xml;

use declare::{Enumeration, Fmu, Type};

/// Every FMU of the project.
const FMUS: &[&Fmu] = &[
    &hydraulic_manipulator_interface::INTERFACE,
    &pismc_controller_interface::INTERFACE,
    &pass_through_interface::PLANT,
    &pass_through_interface::CONTROLLER,
];

fn main() {
    for dir in ["src/fmi/declare.rs", "src/fmus", "codegen"] {
        println!("cargo:rerun-if-changed={dir}");
    }
    let out_dir = env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let out = Path::new(&out_dir);
    let package = xml::Package {
        version: env!("CARGO_PKG_VERSION"),
        license: env!("CARGO_PKG_LICENSE"),
    };
    let mut enumerations: Vec<&Enumeration> = Vec::new();
    let mut descriptions = Vec::new();
    for fmu in FMUS {
        let scalars = scalars::flatten(fmu);
        let (description, guid) = xml::model_description(fmu, &scalars, units::UNITS, &package);
        let id = fmu.model_identifier;
        fs::write(out.join(format!("{id}.xml")), description).expect("writable OUT_DIR");
        let code = rust::model_code(fmu, &scalars, &guid);
        descriptions.push((id, guid.clone()));
        fs::write(out.join(format!("{id}.rs")), code).expect("writable OUT_DIR");
        for s in &scalars {
            if let Type::Enumeration(e) = s.ty {
                if !enumerations.iter().any(|known| known.name == e.name) {
                    enumerations.push(e);
                }
            }
        }
    }
    let write =
        |name: &str, text: String| fs::write(out.join(name), text).expect("writable OUT_DIR");
    write(
        "model_descriptions.rs",
        rust::description_list(&descriptions),
    );
    write("enumerations.rs", rust::enumerations(&enumerations));
    let defaults = rust::defaults(plant_parameters::PHYSICAL, plant_parameters::DEFAULTS_OF);
    write("plant_parameters.rs", defaults);
}
