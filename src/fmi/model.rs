//! What an FMU's model provides to the layer: a plain struct behind this trait. The layer does
//! every FMI check (call order, value references, types, ranges, NaN) before calling these, so an
//! implementation only moves values and does physics or control.

use super::error::Failure;
use super::logging::Logger;
use super::variables::{ValueType, Variable};
use serde::{de::DeserializeOwned, Serialize};

pub trait FmuModel: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// From the generated table (`<Model>_variables.rs`).
    const MODEL_IDENTIFIER: &'static str;
    const GUID: &'static str;
    const VARIABLES: &'static [Variable];

    /// The variable of a (type, value reference): the generated `lookup` of `<Model>_variables.rs`.
    fn lookup(value_type: ValueType, vr: u32) -> Option<&'static Variable>;

    /// A fresh model; the layer then writes every XML start value (into the `Io` block or through
    /// the setters).
    fn new() -> Self;

    /// The slot in [`FmuModel::io`] of a Real input or output: the generated `io_slot`.
    fn io_slot(vr: u32) -> Option<usize>;

    /// The Real inputs and outputs, the model's generated `Io` block as a slice: fmi2GetReal and
    /// fmi2SetReal move them by slot, so the per-step values pass no getter or setter. The model
    /// reads its inputs there and writes its outputs there (at initialization and every step).
    fn io(&self) -> &[f64];
    fn io_mut(&mut self) -> &mut [f64];

    // Value access to every other variable. A getter answers `None` exactly when no variable of
    // its type outside the `Io` block has `vr`: it resolves the reference through the generated
    // table, so fmi2GetXXX resolves each reference once. A setter's `vr` is known to be settable
    // (the layer checked).
    fn get_real(&self, vr: u32) -> Option<f64>;
    fn set_real(&mut self, vr: u32, value: f64);
    fn get_integer(&self, _vr: u32) -> Option<i32> {
        None
    }
    fn set_integer(&mut self, _vr: u32, _value: i32) {}
    fn get_boolean(&self, vr: u32) -> Option<bool>;
    fn set_boolean(&mut self, _vr: u32, _value: bool) {}

    /// Checks beyond the XML's [min, max] (a strict `> 0`, say), before anything is written.
    /// The layer asks only about parameters and other non-inputs: an input's admissible values
    /// are its [min, max] (FMI gives inputs no other rule), and inputs are set every step.
    fn check_real(&self, _vr: u32, _value: f64) -> Result<(), String> {
        Ok(())
    }

    /// At fmi2ExitInitializationMode: validate the parameter set as a whole and compute the
    /// initial state. An error names the offending parameter; the instance stays in
    /// initialization mode so the caller can correct it.
    fn initialize(&mut self, start_time: f64, log: &Logger) -> Result<(), String>;

    /// fmi2SetupExperiment's tolerance (`None` when toleranceDefined is false): a model that
    /// integrates honours it from the next step on. Refuse a value it cannot honour.
    fn set_tolerance(&mut self, _tolerance: Option<f64>) -> Result<(), String> {
        Ok(())
    }

    /// Refuse a step the model cannot take sensibly, before anything changes: a
    /// [`Failure::discard`] when the model declines it for its own reasons (the master may
    /// restore a state and retry with a smaller step), an error for a caller error.
    fn check_step(&self, _h: f64) -> Result<(), Failure> {
        Ok(())
    }

    /// Advance from `time` to `time + h` with the inputs held. On failure the model must be
    /// left as it was before the call; a discard leaves the instance in stepFailed, an error
    /// in the error state.
    fn do_step(&mut self, time: f64, h: f64, log: &Logger) -> Result<(), Failure>;

    /// Whole-model consistency of a deserialized FMU state, beyond each variable's range.
    fn validate(&self) -> Result<(), String> {
        Ok(())
    }

    /// After a deserialized FMU state passed [`FmuModel::validate`]: recompute everything the
    /// model derives from its parameters and state (held outputs, a design), so a blob cannot
    /// carry forged derived data. The default keeps the blob's values (a model with none).
    fn rederive(&mut self) -> Result<(), String> {
        Ok(())
    }
}

/// The generated metadata items of an [`FmuModel`] impl, from a build.rs-generated `vars` module,
/// and the `Io` accessors on the model's field holding its `vars::Io` block:
/// `impl FmuModel for M { generated_metadata!(vars, io); ... }`.
#[macro_export]
macro_rules! generated_metadata {
    ($vars:ident, $io:ident) => {
        const MODEL_IDENTIFIER: &'static str = $vars::MODEL_IDENTIFIER;
        const GUID: &'static str = $vars::GUID;
        const VARIABLES: &'static [$crate::fmi::variables::Variable] = $vars::VARIABLES;

        fn lookup(
            value_type: $crate::fmi::variables::ValueType,
            vr: u32,
        ) -> Option<&'static $crate::fmi::variables::Variable> {
            $vars::lookup(value_type, vr)
        }

        #[inline]
        fn io_slot(vr: u32) -> Option<usize> {
            $vars::io_slot(vr)
        }

        #[inline]
        fn io(&self) -> &[f64] {
            self.$io.as_slice()
        }

        #[inline]
        fn io_mut(&mut self) -> &mut [f64] {
            self.$io.as_mut_slice()
        }
    };
}
