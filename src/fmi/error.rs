//! The layer's refusals and failures, each with the FMI status it returns (FMI 2.0 §2.1.3).

use std::fmt;

/// Which FMI status a refused or failed call returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// fmi2Discard: the model declined this request for its own reasons (a step it cannot take
    /// accurately, a status it cannot answer); the instance stays consistent and the master can
    /// recover (a smaller step after restoring an FMU state, another query).
    Discard,
    /// fmi2Error: a caller error (refused before anything changed) or a failed computation
    /// (the instance then enters the error state).
    Error,
}

/// A refused or failed call: its message is logged with the kind's status, and the call
/// returns that status.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    pub kind: Kind,
    pub message: String,
}

impl Failure {
    pub fn error(message: impl Into<String>) -> Self {
        Failure {
            kind: Kind::Error,
            message: message.into(),
        }
    }

    pub fn discard(message: impl Into<String>) -> Self {
        Failure {
            kind: Kind::Discard,
            message: message.into(),
        }
    }

    /// The same failure with `prefix: ` before its message (the function's name, a time).
    pub fn context(self, prefix: impl fmt::Display) -> Self {
        Failure {
            kind: self.kind,
            message: format!("{prefix}: {}", self.message),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// A bare message is an error: caller errors are the common case.
impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::error(message)
    }
}

impl From<&str> for Failure {
    fn from(message: &str) -> Self {
        Failure::error(message)
    }
}
