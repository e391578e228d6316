//! The equation compiler: a Modelica model written as equations — `extends`, `der()`,
//! `connect`, `if`, parameters — compiled to a simulation, in the core (so in the browser too).
//!
//! Text → [`crate::modelica::parse`] → [`flatten`] (instances, inheritance, modifiers,
//! conditional components, connection sets; classes from the file and from measbot's part of
//! MSL 4.0, [`LIBRARY_SOURCE`]) → [`structure`] (alias elimination, Pantelides index reduction
//! with dummy derivatives, matching, BLT) → [`model::CompiledModel`], a
//! [`crate::solve::Dynamics`] for the one solver layer.
//!
//! ```
//! use measbot_sim::compile::compile_source;
//! let src = "model RL
//!   parameter Real R = 1.15, L = 3.39e-3;
//!   Real i(start = 0, fixed = true) \"current [A]\";
//! equation
//!   L*der(i) + R*i = 1;
//! end RL;";
//! let m = compile_source(src, None, &[]).unwrap();
//! assert_eq!(m.state_names(), vec!["i"]);
//! ```
//!
//! Events: `when` conditions made of comparisons (joined by `and`/`or`/`not`) are state
//! events located by the solver layer; `reinit(x, …)` of a state, with `pre(x)` the value
//! just before. Not compiled yet, and refused by name with the line: arrays, `for`-equations,
//! `elsewhen`, `edge`/`change`/`sample`, equations of discrete variables, algorithm sections
//! and functions, discrete Integer/Boolean variables, stream connectors, inner/outer.

pub mod check;
pub mod copy;
pub mod error;
pub mod expr;
pub mod flatten;
pub mod model;
pub mod structure;

pub use check::CheckReport;
pub use copy::{copy_library_class, library_class_source};
pub use error::{CompileError, Problem};
pub use model::{CompiledModel, CompiledRun};

use crate::modelica::{parse, StoredDefinition};
use std::sync::OnceLock;

/// measbot's part of the Modelica Standard Library 4.0.0 (units, constants, the interfaces and
/// partial classes students extend, the lab's components), as Modelica text.
pub const LIBRARY_SOURCE: &str = include_str!("msl_subset.mo");

/// The library, parsed once: [`LIBRARY_SOURCE`] and measbot's own package `Measbot`
/// ([`crate::modelica::msl::MEASBOT_PACKAGE`]: the saturating inductor, the tan spring … that the
/// workbench writes), so a file that uses them without carrying the package compiles too (an
/// error names the line of the text it is in; its test parses both).
pub fn library() -> Result<&'static StoredDefinition, CompileError> {
    static LIB: OnceLock<Result<StoredDefinition, CompileError>> = OnceLock::new();
    LIB.get_or_init(|| {
        let mut lib = parse(LIBRARY_SOURCE).map_err(|e| syntax_error(&e, "measbot's MSL subset"))?;
        let own = parse(crate::modelica::msl::MEASBOT_PACKAGE).map_err(|e| syntax_error(&e, "measbot's package Measbot"))?;
        lib.classes.extend(own.classes);
        Ok(lib)
    })
    .as_ref()
    .map_err(Clone::clone)
}

fn syntax_error(e: &crate::modelica::ParseError, element: &str) -> CompileError {
    CompileError {
        line: e.line,
        column: e.column,
        element: element.to_string(),
        problem: Problem::Syntax {
            expected: e.expected.clone(),
            found: e.found.clone(),
        },
    }
}

/// Which message to show when measbot's component importer and the equation compiler both
/// refuse a model: the importer's when it found an error in the model itself (an unknown
/// parameter, listing the class's parameters) or when the compiler lacks a class that only the
/// importer maps (measbot's own elements); the compiler's otherwise (it names what it does not
/// compile yet, and where).
pub fn prefer_importers_message(import: &crate::modelica::ImportError, compiled: &CompileError) -> bool {
    !import.is_outside_the_importer() || matches!(&compiled.problem, Problem::UnknownClass { name } if name.starts_with("Measbot"))
}

/// The unit of a type of measbot's MSL subset (`Modelica.Units.SI.Resistance` → `Ohm`; `SI.`
/// as MSL's packages import it), through its short class definitions; None for a type without
/// one or outside the subset.
pub fn unit_of_type(type_path: &str) -> Option<String> {
    let lib = library().ok()?;
    let mut path = match type_path.strip_prefix("SI.") {
        Some(rest) => format!("Modelica.Units.SI.{rest}"),
        None => type_path.replace("Modelica.SIunits.", "Modelica.Units.SI."),
    };
    for _ in 0..8 {
        let def = lib.find_class(&path)?;
        let crate::modelica::ClassBody::Short(short) = &def.body else {
            return None;
        };
        if let Some(crate::modelica::Expr::String(s)) = short.modification.as_ref().and_then(|m| m.value(&["unit"])) {
            return Some(s.value());
        }
        // the base, in the same package
        let base = short.base.to_string();
        path = if base.contains('.') {
            base
        } else {
            format!("{}.{base}", path.rsplit_once('.').map_or("", |(p, _)| p))
        };
    }
    None
}

/// Compiles class `class` (None: the file's last model) of a parsed file with parameter
/// overrides `sets` (flattened names: `inductor.L`).
pub fn compile_file(file: &StoredDefinition, class: Option<&str>, sets: &[(String, f64)]) -> Result<CompiledModel, CompileError> {
    let flat = flatten::flatten(file, library()?, class, sets)?;
    CompiledModel::new(flat)
}

/// Parses and compiles Modelica text, see [`compile_file`].
pub fn compile_source(source: &str, class: Option<&str>, sets: &[(String, f64)]) -> Result<CompiledModel, CompileError> {
    let file = parse(source).map_err(|e| syntax_error(&e, ""))?;
    compile_file(&file, class, sets).map_err(|e| e.pointed_in(source))
}

#[cfg(test)]
mod fuzz_tests;
#[cfg(test)]
mod tests;

#[cfg(test)]
mod unit_tests {
    #[test]
    fn units_come_from_the_si_types_through_their_aliases() {
        assert_eq!(super::unit_of_type("Modelica.Units.SI.Resistance").as_deref(), Some("Ohm"));
        assert_eq!(super::unit_of_type("SI.Inductance").as_deref(), Some("H"));
        // Voltage = ElectricPotential = Real(unit = "V")
        assert_eq!(super::unit_of_type("Modelica.Units.SI.Voltage").as_deref(), Some("V"));
        assert_eq!(super::unit_of_type("Modelica.SIunits.Inertia").as_deref(), Some("kg.m2"));
        assert_eq!(super::unit_of_type("Real"), None);
    }
}
