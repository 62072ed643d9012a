//! The PassThroughController FMU binary: the shared FMI layer's exports over a trivial pass-through (the
//! benchmark floor, see hydro_pismc::fmus::pass_through).
use hydro_pismc::fmus::pass_through::PassThroughController;

hydro_pismc::export_fmu!(PassThroughController);
