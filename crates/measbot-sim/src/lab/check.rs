//! Numeric checks of the lab guide: a student's number (with or without its unit) against
//! measbot's own value, within a stated tolerance.
//!
//! The student may type the number in the expected SI unit (`2.95e-3`), or with a unit that is
//! the expected one with an SI prefix on its numerator or denominator (`2.95 ms` for s,
//! `75 kN/m` or `75 N/mm` for N/m, `3.39 mH` for H); anything else is refused with a message
//! naming the unit expected.

use crate::params::fmt_num;

/// How far a student's value may be from measbot's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// |student − measbot| ≤ fraction·|measbot|.
    Relative(f64),
    /// lo ≤ student ≤ hi (for a value that is itself an estimate, e.g. a diagram reading).
    Range(f64, f64),
}

impl Tolerance {
    /// The tolerance in words (`±2 %`, `between 1e-5 and 6e-5 N·m·s/rad`).
    pub fn text(&self, unit: &str) -> String {
        match *self {
            Tolerance::Relative(f) => format!("±{} %", fmt_num(f * 100.0)),
            Tolerance::Range(lo, hi) => format!("between {} and {} {unit}", fmt_num(lo), fmt_num(hi)),
        }
    }

    /// Whether `value` is accepted around `expected`.
    pub fn accepts(&self, expected: f64, value: f64) -> bool {
        match *self {
            Tolerance::Relative(f) => (value - expected).abs() <= f * expected.abs(),
            Tolerance::Range(lo, hi) => (lo..=hi).contains(&value),
        }
    }
}

/// One number a step asks for, with measbot's value.
#[derive(Clone, Debug)]
pub struct NumericCheck {
    /// Key of the answer (`prep4.resistance`): unique in the guide, kept in the saved answers.
    pub id: &'static str,
    /// What is asked for, with its symbol (`terminal resistance R_r + R_I`).
    pub quantity: &'static str,
    /// SI unit the value is expected in (`Ω`, `s`, `1` for a pure number).
    pub unit: &'static str,
    /// measbot's value [unit].
    pub expected: f64,
    /// Accepted deviation.
    pub tolerance: Tolerance,
    /// How measbot obtains its value, with numbers (shown when the student asks).
    pub derivation: String,
}

/// The outcome of checking one answer.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// Nothing typed yet.
    Empty,
    /// The text is not a number, or its unit is not the expected one: why.
    Unreadable(String),
    /// Within the tolerance.
    Accepted {
        /// The value in the expected unit.
        value: f64,
        /// (value − measbot)/|measbot|.
        relative_error: f64,
    },
    /// Outside the tolerance.
    Rejected {
        /// The value in the expected unit.
        value: f64,
        /// (value − measbot)/|measbot|.
        relative_error: f64,
    },
}

impl Verdict {
    /// Whether the answer was accepted.
    pub fn is_accepted(&self) -> bool {
        matches!(self, Verdict::Accepted { .. })
    }

    /// The value read from the student's text, in the expected unit.
    pub fn value(&self) -> Option<f64> {
        match self {
            Verdict::Accepted { value, .. } | Verdict::Rejected { value, .. } => Some(*value),
            _ => None,
        }
    }
}

impl NumericCheck {
    /// Checks the student's text against measbot's value.
    pub fn check(&self, text: &str) -> Verdict {
        if text.trim().is_empty() {
            return Verdict::Empty;
        }
        let value = match read_value(self.quantity, text, self.unit) {
            Ok(v) => v,
            Err(e) => return Verdict::Unreadable(e),
        };
        let relative_error = if self.expected != 0.0 {
            (value - self.expected) / self.expected.abs()
        } else {
            value
        };
        if self.tolerance.accepts(self.expected, value) {
            Verdict::Accepted { value, relative_error }
        } else {
            Verdict::Rejected { value, relative_error }
        }
    }

    /// measbot's value with its unit (`2.947826 ms` style: the SI value and unit).
    pub fn expected_text(&self) -> String {
        unit_text(self.expected, self.unit)
    }

    /// The verdict in words: accepted or not, the deviation, the tolerance.
    pub fn verdict_text(&self, v: &Verdict) -> String {
        let tol = self.tolerance.text(self.unit);
        match v {
            Verdict::Empty => format!("type a number in {} (tolerance {tol})", unit_name(self.unit)),
            Verdict::Unreadable(e) => e.clone(),
            Verdict::Accepted { value, relative_error } => format!(
                "✔ {} agrees with measbot's {} ({:+.1} %, tolerance {tol})",
                unit_text(*value, self.unit),
                self.expected_text(),
                relative_error * 100.0
            ),
            Verdict::Rejected { value, relative_error } => format!(
                "✗ {} is {:+.1} % from measbot's {} (tolerance {tol}): check the units and the derivation",
                unit_text(*value, self.unit),
                relative_error * 100.0,
                self.expected_text()
            ),
        }
    }
}

fn unit_name(unit: &str) -> String {
    if unit == "1" {
        "no unit (a pure number)".into()
    } else {
        unit.to_string()
    }
}

fn unit_text(v: f64, unit: &str) -> String {
    if unit == "1" {
        fmt_num(v)
    } else {
        format!("{} {unit}", fmt_num(v))
    }
}

/// Reads a number with an optional unit (`2.95 ms`, `2,95e-3 s`, `75 kN/m`) as a value in
/// `expected` units: the one reader of every number field ([`crate::quantity`]).
pub use crate::quantity::read_value;
