//! The HydraulicManipulator FMU binary: the shared FMI layer's exports over the plant model.
use hydro_pismc::fmus::HydraulicManipulator;

hydro_pismc::export_fmu!(HydraulicManipulator);
