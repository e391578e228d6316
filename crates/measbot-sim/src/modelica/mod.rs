//! The Modelica syntax layer of the model workbench: Modelica source text ⇄ syntax tree, and
//! constant-expression evaluation. It knows nothing about physics (a later step maps the tree
//! onto the component network).
//!
//! * [`parse`]: text → [`StoredDefinition`], or a [`ParseError`] naming line, column, what was
//!   expected and what was found (it never panics, whatever the input).
//! * [`print`](fn@print): tree → canonical, readable text (two-space indentation, one declaration or
//!   equation per line, annotations after them, as OMEdit writes them); `parse(print(x)) == x`.
//! * [`eval`](fn@eval): the value of a constant expression such as `2*Rhalf` or `Modelica.Constants.pi/4`.
//! * Lookups ([`StoredDefinition::find_class`], [`StoredDefinition::last_model`],
//!   [`ClassDef::components`], [`ClassDef::connections`], [`ClassDef::parameters`],
//!   [`ClassDef::parameter_values`], [`ClassDef::experiment`]).
//!
//! # The subset
//!
//! Read and written: `within`; class definitions (`package model block connector record type
//! function class`, `expandable connector`, prefixes `partial encapsulated final inner outer
//! replaceable`), short class definitions (`type Voltage = Real(unit = "V");`) and
//! enumerations; `import` in its four forms; `extends` with modifications; `public`,
//! `protected`, `equation`, `initial equation`, `algorithm`, `initial algorithm` sections;
//! component clauses with all type prefixes, array dimensions, modifications (`each`, `final`,
//! nested, dotted names), bindings, conditions (`… if useSupport`), description strings and annotations; equations (`=`,
//! `connect`, `if`, `for`, `when`, calls such as `assert(…)`); statements (`:=`, calls, `if`,
//! `for`, `while`, `when`, `return`, `break`); expressions with Modelica's precedence
//! (`-2^2` is `-(2^2)`, `^` is not associative, comparisons do not chain), `if` expressions,
//! ranges, arrays `{…}`, matrices `[…; …]`, calls with positional and named arguments.
//! Comments are kept as items of the element, equation and statement lists (and between the
//! top-level classes) and written back as they were written; a comment inside an element comes
//! after it. Numbers and strings keep their text, so that a file is written back as it was
//! written.
//!
//! Refused with a [`ParseError`] saying so: `redeclare` and `replaceable` inside modifications,
//! `constrainedby`, `:=` bindings and modifications,
//! `external` functions, `class extends`, `der` class definitions, `operator`/`pure`/`impure`
//! classes, `enumeration(:)`, names starting with `.`, element-wise operators (`.+` …),
//! reductions and array comprehensions (`sum(x for …)`), tuple expressions and assignments,
//! function partial application, a sign directly after an operator (`a*-b`: write `a*(-b)`),
//! and nesting deeper than [`MAX_DEPTH`].
//!
//! ```
//! use measbot_sim::modelica::{parse, print, eval};
//! let src = "model M\n  parameter Real Rhalf = 0.5;\n  parameter Real R = 2*Rhalf;\nend M;\n";
//! let file = parse(src).unwrap();
//! assert_eq!(print(&file), src);
//! let m = file.find_class("M").unwrap();
//! assert_eq!(m.parameter_values()["R"], Ok(1.0));
//! ```

pub mod ast;
pub mod error;
pub mod eval;
pub mod export;
pub mod highlight;
pub mod import;
mod lexer;
pub mod lookup;
pub mod msl;
pub mod parser;
pub mod printer;

#[cfg(test)]
mod block_tests;
#[cfg(test)]
pub(crate) mod import_tests;
#[cfg(test)]
mod tests;

pub use ast::*;
pub use error::ParseError;
pub use eval::{builtin_constant, eval, eval_elements, EvalError};
pub use export::{export_network, export_run, export_tree, identifier, is_identifier, model_name};
pub use import::{
    import, import_file, import_with, resolve_type, ImportError, ImportedModel, Instrumented, Resolved, SimSettings, Simulation,
};
pub use lookup::{Component, Connect, Experiment};
pub use parser::{parse, parse_expression, MAX_DEPTH};
pub use printer::{print, print_expr, print_modification};
