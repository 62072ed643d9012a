//! The FMUs: each a model struct implementing [`crate::fmi::FmuModel`], with its variable table
//! generated from `modelDescription/<Model>.xml`.

pub mod hydraulic_manipulator;

pub use hydraulic_manipulator::HydraulicManipulator;
