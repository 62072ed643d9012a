//! hydro-pismc: a hydraulic 3-DOF manipulator and its PISMC controller as FMI 2.0
//! Co-Simulation units.
//!
//! - [`fmi`]: the one FMI 2.0 layer every FMU uses (ABI, state machine, logging, values, FMU state).
//! - [`plant`]: the integrated link + electrohydraulic actuator model (MODEL.md §1–5), plain Rust.
//! - [`fmus`]: each FMU's model struct on top of the layer.

pub mod control;
pub mod fmi;
pub mod fmus;
pub mod plant;

/// Re-exported for `export_fmu!`'s expansion in the FMU crates.
pub use fmi_sys;
