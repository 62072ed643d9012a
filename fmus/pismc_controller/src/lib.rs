//! The PismcController FMU binary: the shared FMI layer's exports over the controller model.
//!
//! No `unsafe` is written here; `export_fmu!` expands to the exported functions and their
//! `unsafe` blocks. rustc and clippy do not lint an external macro's code, so those blocks are
//! checked where the macro is defined (hydro_pismc's unit tests expand it); the lints below hold
//! for anything written in this crate.
#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]
#![deny(clippy::multiple_unsafe_ops_per_block)]

use hydro_pismc::fmus::PismcController;

#[cfg(not(feature = "fmi3"))]
hydro_pismc::export_fmu!(PismcController);
// The FMI 3.0 twin (`--features fmi3`): the same model behind the fmi3 functions.
#[cfg(feature = "fmi3")]
hydro_pismc::export_fmu3!(PismcController);
