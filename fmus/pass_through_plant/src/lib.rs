//! The PassThroughPlant FMU binary: the shared FMI layer's exports over a trivial pass-through (the
//! benchmark floor, see hydro_pismc::fmus::pass_through).
use hydro_pismc::fmus::pass_through::PassThroughPlant;

hydro_pismc::export_fmu!(PassThroughPlant);
