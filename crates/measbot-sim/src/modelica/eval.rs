//! Constant expression evaluation: the value of a parameter binding or a modifier such as
//! `R = 2*Rhalf` or `J = 0.5*m*r^2`, with references resolved by the caller.

use super::ast::{BinaryOp, Expr, UnaryOp};
use super::printer::print_expr;
use std::fmt;

/// Why an expression has no constant numeric value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EvalError {
    /// A reference that is neither a known constant nor resolved by the environment.
    UnknownReference {
        /// The reference as written.
        name: String,
    },
    /// A call of a function that is not evaluated here.
    UnknownFunction {
        /// The function's name.
        name: String,
    },
    /// A known function called with the wrong arguments.
    WrongArguments {
        /// The call as written.
        call: String,
        /// What the function takes.
        expected: &'static str,
    },
    /// A division whose divisor evaluates to zero.
    DivisionByZero {
        /// The division as written.
        expr: String,
    },
    /// A sub-expression whose value is infinite or not a number (`sqrt(-1)`, `log(0)`, overflow).
    NotFinite {
        /// The sub-expression as written.
        expr: String,
    },
    /// An expression that is not numeric arithmetic (a string, a Boolean, an array, a comparison…).
    NotNumeric {
        /// The expression as written.
        expr: String,
    },
    /// A parameter whose value depends on itself.
    Circular {
        /// The parameters of the cycle, in order of dependence.
        names: Vec<String>,
    },
    /// A parameter at the end of a chain of dependent parameters longer than is evaluated.
    TooDeep {
        /// The parameter.
        name: String,
        /// The longest chain evaluated.
        depth: usize,
    },
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::UnknownReference { name } => write!(f, "unknown reference '{name}' (not a parameter with a numeric value)"),
            EvalError::UnknownFunction { name } => {
                write!(
                    f,
                    "unknown function '{name}' (known: sqrt, sin, cos, tan, asin, acos, atan, atan2, exp, log, log10, abs, min, max)"
                )
            }
            EvalError::WrongArguments { call, expected } => write!(f, "'{call}': {expected}"),
            EvalError::DivisionByZero { expr } => write!(f, "division by zero in '{expr}'"),
            EvalError::NotFinite { expr } => write!(f, "'{expr}' has no finite value"),
            EvalError::NotNumeric { expr } => write!(f, "'{expr}' is not a numeric constant expression"),
            EvalError::Circular { names } => write!(f, "circular definition: {}", names.join(" → ")),
            EvalError::TooDeep { name, depth } => write!(f, "'{name}' depends on a chain of more than {depth} parameters"),
        }
    }
}

impl std::error::Error for EvalError {}

/// The value of a constant known without an environment (`Modelica.Constants.pi`, `…g_n`, `…e`).
pub fn builtin_constant(name: &str) -> Option<f64> {
    match name {
        "Modelica.Constants.pi" => Some(std::f64::consts::PI),
        "Modelica.Constants.e" => Some(std::f64::consts::E),
        "Modelica.Constants.g_n" => Some(9.80665),
        _ => None,
    }
}

/// Evaluates a constant numeric expression: numbers, `+ - * / ^`, unary `-`/`+`, references
/// (first the constants of [`builtin_constant`], then `env`, which resolves model parameters
/// by their dotted name) and the functions `sqrt sin cos tan asin acos atan atan2 exp log log10
/// abs min max` (also under `Modelica.Math.`).
///
/// Errors name the unknown reference or function; a division by zero or a sub-expression
/// without a finite value is an error naming that sub-expression.
pub fn eval(expr: &Expr, env: &dyn Fn(&str) -> Option<f64>) -> Result<f64, EvalError> {
    let v = eval_inner(expr, env)?;
    finite(v, expr)
}

/// The elements of an array expression `{a, b, c}` (a scalar is a one-element array), each
/// evaluated as [`eval`] does — the coefficients of a `TransferFunction`.
pub fn eval_elements(expr: &Expr, env: &dyn Fn(&str) -> Option<f64>) -> Result<Vec<f64>, EvalError> {
    match expr {
        Expr::Array(items) => items.iter().map(|e| eval(e, env)).collect(),
        e => Ok(vec![eval(e, env)?]),
    }
}

fn finite(v: f64, e: &Expr) -> Result<f64, EvalError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(EvalError::NotFinite { expr: print_expr(e) })
    }
}

fn eval_inner(expr: &Expr, env: &dyn Fn(&str) -> Option<f64>) -> Result<f64, EvalError> {
    match expr {
        Expr::Number(n) => finite(n.value, expr),
        Expr::Ref(cref) => {
            let Some(name) = cref.as_name() else {
                return Err(EvalError::NotNumeric { expr: print_expr(expr) });
            };
            builtin_constant(&name)
                .or_else(|| env(&name))
                .ok_or(EvalError::UnknownReference { name })
        }
        Expr::Unary(UnaryOp::Neg, x) => Ok(-eval(x, env)?),
        Expr::Unary(UnaryOp::Plus, x) => eval(x, env),
        Expr::Binary(op, l, r) => {
            if !matches!(op, BinaryOp::Add | BinaryOp::Sub | BinaryOp::Mul | BinaryOp::Div | BinaryOp::Pow) {
                return Err(EvalError::NotNumeric { expr: print_expr(expr) });
            }
            let (a, b) = (eval(l, env)?, eval(r, env)?);
            let v = match op {
                BinaryOp::Add => a + b,
                BinaryOp::Sub => a - b,
                BinaryOp::Mul => a * b,
                BinaryOp::Div if b == 0.0 => return Err(EvalError::DivisionByZero { expr: print_expr(expr) }),
                BinaryOp::Div => a / b,
                BinaryOp::Pow => a.powf(b),
                _ => return Err(EvalError::NotNumeric { expr: print_expr(expr) }),
            };
            finite(v, expr)
        }
        Expr::Call(call) => {
            let full = call.func.to_string();
            let name = full.strip_prefix("Modelica.Math.").unwrap_or(&full);
            let unary: Option<fn(f64) -> f64> = match name {
                "sqrt" if full == name => Some(f64::sqrt),
                "abs" if full == name => Some(f64::abs),
                "sin" => Some(f64::sin),
                "cos" => Some(f64::cos),
                "tan" => Some(f64::tan),
                "asin" => Some(f64::asin),
                "acos" => Some(f64::acos),
                "atan" => Some(f64::atan),
                "exp" => Some(f64::exp),
                "log" => Some(f64::ln),
                "log10" => Some(f64::log10),
                _ => None,
            };
            let binary: Option<fn(f64, f64) -> f64> = match name {
                "atan2" => Some(f64::atan2),
                "min" if full == name => Some(f64::min),
                "max" if full == name => Some(f64::max),
                _ => None,
            };
            let wrong = |expected| EvalError::WrongArguments {
                call: print_expr(expr),
                expected,
            };
            let v = if let Some(f) = unary {
                if call.args.len() != 1 || !call.named.is_empty() {
                    return Err(wrong("takes one positional argument"));
                }
                f(eval(&call.args[0], env)?)
            } else if let Some(f) = binary {
                if call.args.len() != 2 || !call.named.is_empty() {
                    return Err(wrong("takes two positional arguments"));
                }
                f(eval(&call.args[0], env)?, eval(&call.args[1], env)?)
            } else {
                return Err(EvalError::UnknownFunction { name: full });
            };
            finite(v, expr)
        }
        _ => Err(EvalError::NotNumeric { expr: print_expr(expr) }),
    }
}
