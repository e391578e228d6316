//! The syntax error of [`parse`](super::parse): where, what was expected, what was found.

use std::fmt;

/// A syntax error: the position of the offending token, what the parser expected there and what
/// it found instead.
///
/// Displayed as `line 12, column 7: expected ';' after the declaration of 'J', found 'Real'`.
/// Lines and columns count from 1; columns count characters (a tab is one column).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// Line of the offending token (1-based).
    pub line: usize,
    /// Column of the offending token (1-based, in characters).
    pub column: usize,
    /// What was expected there, with its context, e.g. `';' after the declaration of 'J'`.
    pub expected: String,
    /// What was found instead, e.g. `'Real'` or `end of file`.
    pub found: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}, column {}: expected {}, found {}",
            self.line, self.column, self.expected, self.found
        )
    }
}

impl std::error::Error for ParseError {}

/// Writes a located problem as every error of the Modelica layers shows it:
/// `line 12, column 5: motor.resistor: what is wrong` (no position when the line is 0, no
/// element when it is empty).
pub fn write_located(f: &mut fmt::Formatter<'_>, line: usize, column: usize, element: &str, problem: &dyn fmt::Display) -> fmt::Result {
    if line > 0 {
        write!(f, "line {line}, column {column}: ")?;
    }
    if element.is_empty() {
        write!(f, "{problem}")
    } else {
        write!(f, "{element}: {problem}")
    }
}
