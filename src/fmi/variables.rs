//! Variable metadata as build.rs generates it from the declarations, the standard's rules on
//! which variables may be set in which state (FMI 2.0 §2.2.7, table of `fmi2SetXXX`), and the
//! rules a declaration adds (positivity, an enumeration's items).

use super::state_machine::FmiState;

/// The value type as seen through the API (Enumerations travel as Integer).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
}

pub use super::declare::{Causality, Initial, Variability};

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
    /// [min, max] with its infinite ends replaced by ±f64::MAX: `lo <= v <= hi` holds exactly
    /// when v is finite and inside [min, max] (NaN fails both compares), so the per-value test
    /// of fmi2SetXXX is two compares.
    pub lo: f64,
    pub hi: f64,
    /// [`Variable::settable_states`] of this variable's causality, variability and initial.
    pub settable: u8,
    /// The slot in the model's `Io` block of a Real input or output ([`Variable::NO_SLOT`] for
    /// every other variable): fmi2SetReal keeps it from its check pass for the write.
    pub io_slot: u16,
    /// A declared rule beyond [min, max] (`positive`) that `FmuVariables::check_real` tests.
    pub checked: bool,
    /// An input some output depends on directly (ModelStructure/Outputs): setting it calls
    /// `FmuModel::inputs_changed`.
    pub feeds_output: bool,
}

/// The bit of `state` in [`Variable::settable`].
const fn state_bit(state: FmiState) -> u8 {
    1 << state as u8
}

impl Variable {
    /// [`Variable::io_slot`] of a variable outside the `Io` block.
    pub const NO_SLOT: u16 = u16::MAX;

    /// May `fmi2SetXXX` write this variable in `state`? (FMI 2.0 §2.2.7 and §4.2.4.)
    #[inline]
    pub fn settable_in(&self, state: FmiState) -> bool {
        self.settable & state_bit(state) != 0
    }

    /// The states in which `fmi2SetXXX` may write a variable of this kind, one bit per
    /// [`FmiState`]: build.rs stores it in every generated [`Variable`], so the per-value check
    /// of fmi2SetXXX is one bit test.
    pub const fn settable_states(
        causality: Causality,
        variability: Variability,
        initial: Initial,
    ) -> u8 {
        let input = matches!(causality, Causality::Input);
        let constant = matches!(variability, Variability::Constant);
        let mut mask = 0;
        if !constant && (input || matches!(initial, Initial::Exact | Initial::Approx)) {
            mask |= state_bit(FmiState::Instantiated);
        }
        if !constant && (input || matches!(initial, Initial::Exact)) {
            mask |= state_bit(FmiState::InitializationMode);
        }
        let tunable_parameter = matches!(causality, Causality::Parameter)
            && matches!(variability, Variability::Tunable);
        if input || tunable_parameter {
            mask |= state_bit(FmiState::StepComplete) | state_bit(FmiState::EventMode);
        }
        // Between events only continuous inputs change (§3.2.3).
        if input && matches!(variability, Variability::Continuous) {
            mask |= state_bit(FmiState::ContinuousTimeMode);
        }
        mask
    }

    /// Is `value` acceptable for this variable: finite, and inside [min, max]?
    pub fn check_range(&self, value: f64) -> Result<(), String> {
        if self.in_range(value) {
            Ok(())
        } else {
            Err(self.range_error(value))
        }
    }

    /// [`Variable::check_range`] as a test, for the per-value path of fmi2SetXXX: finite and in
    /// [min, max], by the finite bounds.
    #[inline]
    pub fn in_range(&self, value: f64) -> bool {
        value >= self.lo && value <= self.hi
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

/// The declared rule `positive`: FMI's `min` is inclusive, so a strict `> 0` is checked here.
#[cold]
pub fn positive(name: &str, value: f64) -> Result<(), String> {
    if value > 0.0 {
        Ok(())
    } else {
        Err(format!("{name} = {value} must be > 0"))
    }
}

/// A model's field holding an Enumeration variable: a generated enum, or a plain `i32`.
pub trait EnumerationValue: Sized {
    fn to_i32(self) -> i32;
    /// `None` for a value that is not one of the items.
    fn from_i32(value: i32) -> Option<Self>;
}

impl EnumerationValue for i32 {
    fn to_i32(self) -> i32 {
        self
    }
    fn from_i32(value: i32) -> Option<Self> {
        Some(value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn states(c: Causality, v: Variability, i: Initial) -> Vec<FmiState> {
        let var = Variable {
            name: "x",
            value_reference: 0,
            value_type: ValueType::Real,
            causality: c,
            variability: v,
            initial: i,
            start: Some(0.0),
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            lo: -f64::MAX,
            hi: f64::MAX,
            settable: Variable::settable_states(c, v, i),
            io_slot: Variable::NO_SLOT,
            checked: false,
            feeds_output: false,
        };
        [
            FmiState::Instantiated,
            FmiState::InitializationMode,
            FmiState::StepComplete,
            FmiState::StepFailed,
            FmiState::Terminated,
            FmiState::Error,
        ]
        .into_iter()
        .filter(|&s| var.settable_in(s))
        .collect()
    }

    /// The fmi2SetXXX rows of FMI 2.0 §4.2.4's state table for the kinds of variable our XMLs use.
    #[test]
    fn settable_states_follow_the_standard() {
        use FmiState::*;
        let all = vec![Instantiated, InitializationMode, StepComplete];
        let before_end_of_init = vec![Instantiated, InitializationMode];
        let c = |c, v, i| states(c, v, i);
        assert_eq!(
            c(Causality::Input, Variability::Continuous, Initial::None),
            all
        );
        assert_eq!(
            c(Causality::Parameter, Variability::Tunable, Initial::Exact),
            all
        );
        assert_eq!(
            c(Causality::Parameter, Variability::Fixed, Initial::Exact),
            before_end_of_init
        );
        // initial = approx: only before initialization mode (an iteration start value).
        assert_eq!(
            c(Causality::Local, Variability::Continuous, Initial::Approx),
            vec![Instantiated]
        );
        assert!(c(
            Causality::Output,
            Variability::Continuous,
            Initial::Calculated
        )
        .is_empty());
        assert!(c(
            Causality::CalculatedParameter,
            Variability::Fixed,
            Initial::Calculated
        )
        .is_empty());
        assert!(c(Causality::Parameter, Variability::Constant, Initial::Exact).is_empty());
    }
}
