//! Variable metadata as build.rs generates it from the XML, and the standard's rules on which
//! variables may be set in which state (FMI 2.0 §2.2.7, table of `fmi2SetXXX`).

use super::state_machine::FmiState;

/// The value type as seen through the API (Enumerations travel as Integer).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
    None,
}

/// One `ScalarVariable` of the model description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub value_type: ValueType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Initial,
    /// Start value (Booleans as 0/1, Integers exactly representable).
    pub start: Option<f64>,
    /// Bounds from the XML (or the type's range); a value outside is rejected.
    pub min: f64,
    pub max: f64,
}

impl Variable {
    /// May `fmi2SetXXX` write this variable in `state`? (FMI 2.0 §2.2.7 and §4.2.4.)
    pub fn settable_in(&self, state: FmiState) -> bool {
        let input = self.causality == Causality::Input;
        match state {
            FmiState::Instantiated => {
                self.variability != Variability::Constant
                    && (input || matches!(self.initial, Initial::Exact | Initial::Approx))
            }
            FmiState::InitializationMode => {
                self.variability != Variability::Constant
                    && (input || self.initial == Initial::Exact)
            }
            FmiState::StepComplete => {
                input
                    || (self.causality == Causality::Parameter
                        && self.variability == Variability::Tunable)
            }
            _ => false,
        }
    }

    /// Is `value` acceptable for this variable: finite, and inside [min, max]?
    pub fn check_range(&self, value: f64) -> Result<(), String> {
        if self.in_range(value) {
            Ok(())
        } else {
            Err(self.range_error(value))
        }
    }

    /// [`Variable::check_range`] as a test, for the per-value path of fmi2SetXXX.
    #[inline]
    pub fn in_range(&self, value: f64) -> bool {
        value.is_finite() && value >= self.min && value <= self.max
    }

    /// Why `value` is refused (it is not finite or outside [min, max]).
    #[cold]
    #[inline(never)]
    pub fn range_error(&self, value: f64) -> String {
        if !value.is_finite() {
            format!("{} = {value} is not a finite number", self.name)
        } else {
            format!(
                "{} = {value} is outside its range [{}, {}]",
                self.name, self.min, self.max
            )
        }
    }
}
