//! hydro_pismc_runner: the closed-loop master of the Rust code ([`closed_loop`]), used by the
//! native runner `hydro-pismc-run` (src/main.rs), the main crate's tests and its benches; and the
//! runner's importer ([`fmu`]: packaged .fmu files loaded through the FMI 2.0 C ABI) and
//! scenario ([`scenario`]).
//!
//! Its `unsafe` is in `fmu.rs` only: loading the binary and calling the fmi2* functions through
//! fmi-sys's `Fmi2Binding` (README, "Where `unsafe` lives").

#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]
#![deny(clippy::multiple_unsafe_ops_per_block)]

pub mod closed_loop;
pub mod fmu;
mod model_description;
pub mod scenario;
