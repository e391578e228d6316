//! Typed errors. Every message names the problem: which parameter, which value, which range,
//! which model element, at which time.
//!
//! Two kinds, kept apart in the type so that a caller can act on them differently (the app
//! reverts an invalid change but shows a solver failure as one):
//! * [`SimError::Invalid`]: the configuration cannot be simulated as given ([`InvalidConfig`]);
//! * [`SimError::SolveFailed`]: the configuration is valid, the numerics failed ([`SolveFailure`]).
//!
//! This module depends on nothing else in the crate.

use std::fmt;

/// Everything that can go wrong when configuring or running a simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// The configuration is invalid: nothing was (or could be) simulated.
    Invalid(InvalidConfig),
    /// The configuration is valid but the solver or an analysis failed on it.
    SolveFailed(SolveFailure),
}

/// A configuration that cannot be simulated as given.
#[derive(Clone, Debug, PartialEq)]
pub enum InvalidConfig {
    /// A parameter or option key that does not exist.
    UnknownKey {
        /// The key that was given.
        key: String,
    },
    /// A scenario name that does not exist.
    UnknownScenario {
        /// The name that was given.
        name: String,
        /// The names that exist.
        known: Vec<String>,
    },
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
    /// A model that cannot be built: a bad reference, a structure the composer cannot turn into
    /// an ODE (ideal current source in series with an inductance, a massless node), a bad value.
    Model {
        /// The element, port or part of the model the problem is in (`motor circuit`,
        /// `belt.large_disc`, `probe arm.position`).
        element: String,
        /// What is wrong with it, in words.
        problem: String,
    },
}

/// Which computation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolveStage {
    /// The time simulation.
    Simulation,
    /// The static equilibrium (holding state) search.
    Equilibrium,
    /// The linearisation (A, B and their eigenvalues).
    Linearisation,
    /// The time-constant experiments.
    TimeConstant,
}

impl SolveStage {
    /// The stage in words.
    pub fn as_str(self) -> &'static str {
        match self {
            SolveStage::Simulation => "simulation",
            SolveStage::Equilibrium => "static equilibrium",
            SolveStage::Linearisation => "linearisation",
            SolveStage::TimeConstant => "time constant",
        }
    }
}

/// A valid configuration on which a computation failed.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveFailure {
    /// Which computation failed.
    pub stage: SolveStage,
    /// Simulated time at which it failed [s], when there is one.
    pub time_s: Option<f64>,
    /// Why, in words.
    pub reason: String,
}

impl SimError {
    /// An invalid model: `problem` in `element`.
    pub fn invalid_model(element: impl Into<String>, problem: impl Into<String>) -> Self {
        SimError::Invalid(InvalidConfig::Model {
            element: element.into(),
            problem: problem.into(),
        })
    }

    /// A failed computation without a time.
    pub fn solve_failed(stage: SolveStage, reason: impl Into<String>) -> Self {
        SimError::SolveFailed(SolveFailure {
            stage,
            time_s: None,
            reason: reason.into(),
        })
    }

    /// A simulation that failed at simulated time `time_s`.
    pub fn simulation_failed_at(time_s: f64, reason: impl Into<String>) -> Self {
        SimError::SolveFailed(SolveFailure {
            stage: SolveStage::Simulation,
            time_s: Some(time_s),
            reason: reason.into(),
        })
    }

    /// An unknown parameter or option key.
    pub fn unknown_key(key: impl Into<String>) -> Self {
        SimError::Invalid(InvalidConfig::UnknownKey { key: key.into() })
    }

    /// True when the configuration is invalid (as opposed to a solver failure).
    pub fn is_invalid(&self) -> bool {
        matches!(self, SimError::Invalid(_))
    }

    /// The parameter or option key the error is about, when it is about one.
    pub fn key(&self) -> Option<&str> {
        match self {
            SimError::Invalid(
                InvalidConfig::UnknownKey { key }
                | InvalidConfig::NotANumber { key, .. }
                | InvalidConfig::OutOfRange { key, .. }
                | InvalidConfig::BadChoice { key, .. },
            ) => Some(key),
            _ => None,
        }
    }
}

impl From<InvalidConfig> for SimError {
    fn from(e: InvalidConfig) -> Self {
        SimError::Invalid(e)
    }
}

impl From<SolveFailure> for SimError {
    fn from(e: SolveFailure) -> Self {
        SimError::SolveFailed(e)
    }
}

impl fmt::Display for InvalidConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InvalidConfig::UnknownKey { key } => {
                write!(f, "unknown parameter or option '{key}' (see `measbot-cli params` for the keys)")
            }
            InvalidConfig::UnknownScenario { name, known } => {
                write!(f, "unknown scenario '{name}'; choose one of: {}", known.join(", "))
            }
            InvalidConfig::NotANumber { key, value } => {
                write!(f, "{key}: '{value}' is not a number (write e.g. 75000, 7.5e4, 7,5e4 or 75 000)")
            }
            InvalidConfig::OutOfRange { key, value, range } => {
                write!(f, "{key} = {} is out of range: allowed {range}", readable(*value))
            }
            InvalidConfig::BadChoice { key, value, allowed } => write!(f, "{key}: '{value}' is not one of {allowed}"),
            InvalidConfig::Model { element, problem } => write!(f, "invalid model: {element}: {problem}"),
        }
    }
}

/// A number as typed: plain decimals for ordinary magnitudes, an exponent for tiny or huge
/// ones (1e-160, not 160 zeros), the shortest text that reads back to the same value.
fn readable(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || !a.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

impl fmt::Display for SolveFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} failed", self.stage.as_str())?;
        if let Some(t) = self.time_s {
            write!(f, " at t = {t:.6} s")?;
        }
        write!(f, ": {}", self.reason)
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Invalid(e) => e.fmt(f),
            SimError::SolveFailed(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SimError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_key_element_and_time() {
        let e = SimError::from(InvalidConfig::OutOfRange {
            key: "arm.mass".into(),
            value: -1.0,
            range: "> 0 kg".into(),
        });
        assert!(e.is_invalid() && e.key() == Some("arm.mass"));
        assert_eq!(e.to_string(), "arm.mass = -1 is out of range: allowed > 0 kg");
        let tiny = SimError::from(InvalidConfig::OutOfRange {
            key: "motor.torque_constant".into(),
            value: 1e-160,
            range: "> 1e-11".into(),
        });
        assert_eq!(tiny.to_string(), "motor.torque_constant = 1e-160 is out of range: allowed > 1e-11");
        let e = SimError::invalid_model("belt.large_disc", "no inertia");
        assert_eq!(e.to_string(), "invalid model: belt.large_disc: no inertia");
        let e = SimError::simulation_failed_at(1.25, "step size too small");
        assert!(!e.is_invalid() && e.key().is_none());
        assert_eq!(e.to_string(), "simulation failed at t = 1.250000 s: step size too small");
    }
}
