//! Typed errors. Every message names the problem: which parameter, which value, which range.

use std::fmt;

/// Everything that can go wrong when configuring or running a simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// A parameter or option key that does not exist.
    UnknownKey(String),
    /// A scenario name that does not exist.
    UnknownScenario(String),
    /// A value that does not parse as a number.
    NotANumber {
        /// Offending key.
        key: String,
        /// Text that was given.
        value: String,
    },
    /// A value outside its physically meaningful range.
    OutOfRange {
        /// Offending key.
        key: String,
        /// Value that was given.
        value: f64,
        /// Allowed range in words.
        range: String,
    },
    /// An option value that is not one of the allowed choices.
    BadChoice {
        /// Option key.
        key: String,
        /// Value that was given.
        value: String,
        /// Allowed choices.
        allowed: String,
    },
    /// A model that cannot be built (e.g. ideal current source in series with an inductance).
    InvalidModel(String),
    /// A simulation that failed while running (singularity, solver failure).
    SolveFailed(String),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::UnknownKey(k) => write!(f, "unknown parameter or option '{k}' (see `measbot-cli params` for the keys)"),
            SimError::UnknownScenario(s) => write!(
                f,
                "unknown scenario '{s}'; choose one of: {}",
                crate::scenario::Scenario::names().join(", ")
            ),
            SimError::NotANumber { key, value } => write!(f, "{key}: '{value}' is not a number (write e.g. 75000, 7.5e4, 7,5e4 or 75 000)"),
            SimError::OutOfRange { key, value, range } => write!(f, "{key} = {value} is out of range: allowed {range}"),
            SimError::BadChoice { key, value, allowed } => write!(f, "{key}: '{value}' is not one of {allowed}"),
            SimError::InvalidModel(m) => write!(f, "invalid model: {m}"),
            SimError::SolveFailed(m) => write!(f, "simulation failed: {m}"),
        }
    }
}

impl std::error::Error for SimError {}
