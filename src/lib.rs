//! hydro-pismc: a hydraulic 3-DOF manipulator and its PISMC controller as FMI 2.0
//! Co-Simulation units.
//!
//! - [`fmi`]: the one FMI 2.0 layer every FMU uses (ABI, state machine, logging, values, FMU state).
//! - [`plant`]: the integrated link + electrohydraulic actuator model (MODEL.md §1–5), plain Rust.
//! - [`control`]: the controller design (MODEL.md §7): nominal model, PISMC, IJC; plain Rust.
//! - [`fmus`]: each FMU's interface declaration and its model struct on top of the layer.
//!
//! build.rs generates each FMU's model description and variable access from its declaration
//! (`codegen/`). In this crate `unsafe` lives in `fmi/abi.rs` and `fmi/logging.rs` only (README,
//! "Where `unsafe` lives"); the plant, the controller and the rest of the layer are safe Rust. Each unsafe operation has its
//! own `unsafe { }` block and a `// SAFETY:` comment, which the lints below enforce.

#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]
#![deny(clippy::multiple_unsafe_ops_per_block)]

pub mod control;
pub mod fmi;
pub mod fmus;
pub mod plant;

/// Re-exported for `export_fmu!`'s expansion in the FMU crates.
pub use fmi_sys;
