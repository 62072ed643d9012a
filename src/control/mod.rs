//! The controllers of MODEL.md §6–7, plain Rust on top of the plant model: the reference move,
//! the nominal model Ā, B̄, PISMC with its gain certificate, and the IJC baseline.

pub mod certificate;
pub mod ijc;
pub mod nominal;
pub mod pismc;
pub mod trajectory;

pub use certificate::{certify, Certificate};
pub use ijc::IjcDesign;
pub use nominal::{desired_state, desired_state_scaled, flow_gain_at, idx, JerkModel, State9};
pub use pismc::{pismc_sample, Limit, PismcDesign, PismcOutput, PismcTuning, Switching};
pub use trajectory::{Reference, SepticMove};
