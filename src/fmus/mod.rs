//! The FMUs: each a model struct implementing [`crate::fmi::FmuModel`], with its variable table
//! generated from `modelDescription/<Model>.xml`.

/// The §5 parameters as variants of an FMU's generated `Real` enum (resolved where it is
/// used), dispatched by name through [`crate::plant::PlantParams::slot_mut`].
macro_rules! PHYSICAL_PARAMETERS {
    () => {
        Real::M2
            | Real::M3
            | Real::L2
            | Real::L3
            | Real::Lc2
            | Real::Lc3
            | Real::I1
            | Real::Ia2
            | Real::In2
            | Real::Ij2
            | Real::Ia3
            | Real::In3
            | Real::Ij3
            | Real::G0
            | Real::BetaE
            | Real::Vt
            | Real::Kt
            | Real::Dm
            | Real::Jm
            | Real::Bm
            | Real::G
            | Real::Gn
            | Real::Ng
            | Real::Cd
            | Real::W
            | Real::Rho
            | Real::Ps
            | Real::Kv
            | Real::UMax
    };
}

use crate::plant::PlantParams;

/// A §5 parameter's value by name. Off the per-step path (a name match; parameters are set and
/// read around initialization, the per-step inputs and outputs go through the `Io` block), so
/// kept out of line and out of the callers' code.
#[cold]
#[inline(never)]
fn parameter(params: &PlantParams, name: &str) -> f64 {
    params.get(name).unwrap_or(f64::NAN)
}

/// Sets the §5 parameter called `name` (nothing if there is none), out of line as [`parameter`].
#[cold]
#[inline(never)]
fn set_parameter(params: &mut PlantParams, name: &str, value: f64) {
    if let Some(slot) = params.slot_mut(name) {
        *slot = value;
    }
}

pub mod hydraulic_manipulator;
pub mod pass_through;
pub mod pismc_controller;

pub use hydraulic_manipulator::HydraulicManipulator;
pub use pismc_controller::PismcController;
