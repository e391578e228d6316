//! What can go wrong between Modelica text and a simulation: one enum of problems, each with
//! the fields a caller matches on, and the place (line, column, element) it was found.

use crate::modelica::Pos;
use std::fmt;

/// A problem found by the equation compiler, where it was found.
///
/// Displayed as `line 7, column 3: motor.L: parameter 'L' has no value (…)`.
#[derive(Clone, Debug, PartialEq)]
pub struct CompileError {
    /// Line (1-based; 0 when the problem has no single position, such as a count of equations).
    pub line: usize,
    /// Column (1-based; 0 when unknown).
    pub column: usize,
    /// The instance, variable, equation or class concerned (`motor.resistor.R`, `connect(a, b)`).
    pub element: String,
    /// What is wrong.
    pub problem: Problem,
}

/// The kinds of problem, with their data.
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    /// The file does not parse.
    Syntax {
        /// What the parser expected.
        expected: String,
        /// What it found.
        found: String,
    },
    /// A class name that resolves to nothing (neither the file nor measbot's MSL 4.0 subset).
    UnknownClass {
        /// The name as written.
        name: String,
    },
    /// A name in an expression that is no variable, parameter or constant in scope.
    UnknownName {
        /// The name as written.
        name: String,
    },
    /// A modifier naming no element of the modified class.
    UnknownModifier {
        /// The modifier's name.
        name: String,
        /// The class it was applied to.
        class: String,
    },
    /// A `--set` override that names no parameter of the model.
    UnknownOverride {
        /// The path given.
        path: String,
    },
    /// A language construct the compiler does not translate (yet); never silently dropped.
    Unsupported {
        /// The construct, in words (`when-equations`, `arrays`, `pre()`).
        construct: String,
    },
    /// A parameter (or a condition, an attribute) that must have a value at translation time
    /// and has none, or whose value is not a number.
    NotEvaluable {
        /// Why.
        reason: String,
    },
    /// A parameter whose binding refers to itself through other parameters.
    ParameterCycle {
        /// The parameters on the cycle.
        cycle: Vec<String>,
    },
    /// Two elements of one class (its own or inherited) with the same name.
    Duplicate {
        /// The name declared twice.
        name: String,
        /// The line of its first declaration (in the file, or in measbot's MSL subset for an
        /// inherited one).
        first_line: usize,
    },
    /// A class that contains an instance of itself (directly or through other classes): the
    /// model would be infinite.
    Recursive {
        /// The classes from the first one to its instance inside (the first one again last).
        chain: Vec<String>,
    },
    /// Nesting beyond a budget of the compiler (instances in instances, extends of extends).
    TooDeep {
        /// What is nested.
        what: String,
        /// The most levels allowed.
        limit: usize,
    },
    /// Two connectors that cannot be connected.
    BadConnect {
        /// Why.
        reason: String,
    },
    /// An `if`-equation whose condition changes during simulation and whose branches have
    /// different numbers of equations.
    UnbalancedIf {
        /// The number of equations of each branch, `else` last.
        counts: Vec<usize>,
    },
    /// More unknowns than equations, or more equations than unknowns.
    Unbalanced {
        /// Number of equations.
        equations: usize,
        /// Number of unknowns.
        unknowns: usize,
        /// The unknowns no equation determines, or the equations left over (names).
        detail: Vec<String>,
        /// The components that are not balanced themselves (MLS §4.7): where the equations
        /// are missing or extra.
        components: Vec<super::check::InstanceCount>,
    },
    /// The equations cannot be solved for the unknowns whatever the values (structurally
    /// singular), even after index reduction.
    Singular {
        /// The equations concerned (as written).
        equations: Vec<String>,
        /// The unknowns concerned.
        unknowns: Vec<String>,
    },
    /// An output requested that the model does not have.
    UnknownOutput {
        /// The path asked for.
        path: String,
        /// A few of the variables the model has.
        known: Vec<String>,
    },
    /// The numerics failed (a Newton iteration, the integrator, a min/max bound or an assert).
    Simulation {
        /// Time of the failure [s] (NaN when not at a time).
        time: f64,
        /// What failed.
        reason: String,
    },
}

impl CompileError {
    /// A problem at `pos` concerning `element`.
    pub fn at(pos: Pos, element: impl Into<String>, problem: Problem) -> Self {
        CompileError {
            line: pos.line,
            column: pos.column,
            element: element.into(),
            problem,
        }
    }

    /// A problem without a position.
    pub fn whole(element: impl Into<String>, problem: Problem) -> Self {
        Self::at(Pos::default(), element, problem)
    }

    /// The error with its column moved from the start of its equation to the name it is
    /// about, when `source` (the text it was compiled from) shows that name on its line at or
    /// after the column (`v = Rx*i` → the column of `Rx`).
    pub fn pointed_in(mut self, source: &str) -> CompileError {
        let Problem::UnknownName { name } = &self.problem else {
            return self;
        };
        let Some(line) = source.lines().nth(self.line.wrapping_sub(1)) else {
            return self;
        };
        let chars: Vec<char> = line.chars().collect();
        let word: Vec<char> = name.chars().collect();
        let is_ident = |c: char| c.is_alphanumeric() || c == '_' || c == '.';
        let from = self.column.saturating_sub(1);
        let found = (from..chars.len().saturating_sub(word.len().max(1) - 1)).find(|&k| {
            chars[k..k + word.len()] == word[..]
                && (k == 0 || !is_ident(chars[k - 1]))
                && chars.get(k + word.len()).is_none_or(|c| !is_ident(*c))
        });
        if let Some(k) = found {
            self.column = k + 1;
        }
        self
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::Syntax { expected, found } => write!(f, "syntax error: expected {expected}, found {found}"),
            Problem::UnknownClass { name } => write!(f, "unknown class '{name}' (not in the file, nor in measbot's part of MSL 4.0)"),
            Problem::UnknownName { name } => write!(f, "'{name}' is no variable, parameter or constant here"),
            Problem::UnknownModifier { name, class } => write!(f, "'{name}' is not an element of {class}"),
            Problem::UnknownOverride { path } => write!(f, "--set {path}: the model has no parameter '{path}'"),
            Problem::Unsupported { construct } => write!(f, "{construct} not compiled by measbot yet"),
            Problem::NotEvaluable { reason } => write!(f, "{reason}"),
            Problem::ParameterCycle { cycle } => write!(f, "parameters depend on each other in a cycle: {}", cycle.join(" → ")),
            Problem::Duplicate { name, first_line } => {
                write!(f, "'{name}' is declared twice (first on line {first_line}): every element of a class needs its own name")
            }
            Problem::Recursive { chain } => write!(
                f,
                "the class {} contains an instance of itself ({}): the model would be infinite",
                chain.first().map_or("", String::as_str),
                chain.join(" → ")
            ),
            Problem::TooDeep { what, limit } => write!(f, "{what} nested more than {limit} levels deep"),
            Problem::BadConnect { reason } => write!(f, "{reason}"),
            Problem::UnbalancedIf { counts } => write!(
                f,
                "the branches of this if-equation have {} equations: a condition that changes during simulation needs the same number in every branch (else last)",
                counts.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", ")
            ),
            Problem::Unbalanced {
                equations,
                unknowns,
                detail,
                components,
            } => {
                for c in components {
                    let needed = c.equations_needed();
                    let outside = match (c.flows, c.inputs) {
                        (0, 0) => String::new(),
                        (f, 0) => format!(" less {f} flows at its connectors"),
                        (0, i) => format!(" less {i} inputs"),
                        (f, i) => format!(" less {f} flows at its connectors and {i} inputs"),
                    };
                    let (n, what) = if c.equations < needed {
                        (needed - c.equations, "missing")
                    } else {
                        (c.equations - needed, "too many")
                    };
                    write!(
                        f,
                        "{}: {} equations for {needed} unknowns ({} variables{outside}), {n} {what}; ",
                        c.instance, c.equations, c.unknowns
                    )?;
                }
                if !components.is_empty() {
                    f.write_str("the model: ")?;
                }
                if equations < unknowns {
                    write!(
                        f,
                        "{equations} equations for {unknowns} unknowns: nothing determines {}",
                        detail.join(", ")
                    )
                } else {
                    write!(
                        f,
                        "{equations} equations for {unknowns} unknowns: these equations are one too many: {}",
                        detail.join("; ")
                    )
                }
            }
            Problem::Singular { equations, unknowns } => write!(
                f,
                "structurally singular: the equations {} cannot be solved for {} (two equations fix the same unknowns)",
                equations.join("; "),
                unknowns.join(", ")
            ),
            Problem::UnknownOutput { path, known } => write!(f, "the model has no variable '{path}' (it has {}, …)", known.join(", ")),
            Problem::Simulation { time, reason } => {
                if time.is_finite() {
                    write!(f, "at t = {time} s: {reason}")
                } else {
                    write!(f, "{reason}")
                }
            }
        }
    }
}

impl fmt::Display for CompileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        crate::modelica::error::write_located(f, self.line, self.column, &self.element, &self.problem)
    }
}

impl std::error::Error for CompileError {}
