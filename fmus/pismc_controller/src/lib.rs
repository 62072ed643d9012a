//! The PismcController FMU binary: the shared FMI layer's exports over the controller model.
use hydro_pismc::fmus::PismcController;

hydro_pismc::export_fmu!(PismcController);
