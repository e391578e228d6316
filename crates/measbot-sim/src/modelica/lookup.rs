//! Lookups over a parsed file for the mapping step: classes by dotted path, a class's
//! components, connect equations, parameters (with their values) and `experiment` annotation.

use super::ast::*;
use super::eval::{eval, EvalError};
use std::cell::RefCell;
use std::collections::BTreeMap;

impl StoredDefinition {
    /// The class at dotted path `path` (`"Measbot.RobotCurrentStep"`), looked up from the
    /// file's top-level classes; a path that starts with the file's `within` package may
    /// include it (`within Measbot; model M …` is found as `"M"` and as `"Measbot.M"`).
    pub fn find_class(&self, path: &str) -> Option<&ClassDef> {
        let parts: Vec<&str> = path.split('.').collect();
        find_in(&self.classes, &parts).or_else(|| find_in(&self.classes, self.strip_within(&parts)?))
    }

    /// Like [`find_class`](Self::find_class), for editing.
    pub fn find_class_mut(&mut self, path: &str) -> Option<&mut ClassDef> {
        let parts: Vec<&str> = path.split('.').collect();
        if find_in(&self.classes, &parts).is_some() {
            return find_in_mut(&mut self.classes, &parts);
        }
        let stripped: Vec<&str> = self.strip_within(&parts)?.to_vec();
        find_in_mut(&mut self.classes, &stripped)
    }

    fn strip_within<'p>(&self, parts: &'p [&'p str]) -> Option<&'p [&'p str]> {
        let within = self.within.as_ref()?;
        if within.0.is_empty() || parts.len() <= within.0.len() || !within.0.iter().zip(parts).all(|(a, b)| a == b) {
            return None;
        }
        Some(&parts[within.0.len()..])
    }

    /// Every class of the file (nested ones included, each before its nested classes, in
    /// file order) with its full dotted path (prefixed by the `within` package).
    pub fn all_classes(&self) -> Vec<(String, &ClassDef)> {
        fn walk<'a>(prefix: &str, classes: Vec<&'a ClassDef>, out: &mut Vec<(String, &'a ClassDef)>) {
            for c in classes {
                let path = if prefix.is_empty() {
                    c.name.clone()
                } else {
                    format!("{prefix}.{}", c.name)
                };
                out.push((path.clone(), c));
                walk(&path, c.classes().collect(), out);
            }
        }
        let prefix = self.within.as_ref().map(|w| w.to_string()).unwrap_or_default();
        let mut out = Vec::new();
        walk(&prefix, self.classes.iter().collect(), &mut out);
        out
    }

    /// The last `model` of the file in file order among its top-level classes and the classes
    /// of its packages (not the classes nested in models), with its full path: the model to
    /// open when a file is opened without naming one.
    pub fn last_model(&self) -> Option<(String, &ClassDef)> {
        fn walk<'a>(prefix: &str, classes: Vec<&'a ClassDef>, found: &mut Option<(String, &'a ClassDef)>) {
            for c in classes {
                let path = if prefix.is_empty() {
                    c.name.clone()
                } else {
                    format!("{prefix}.{}", c.name)
                };
                match c.kind {
                    ClassKind::Model => *found = Some((path, c)),
                    ClassKind::Package => walk(&path, c.classes().collect(), found),
                    _ => {}
                }
            }
        }
        let prefix = self.within.as_ref().map(|w| w.to_string()).unwrap_or_default();
        let mut found = None;
        walk(&prefix, self.classes.iter().collect(), &mut found);
        found
    }
}

fn find_in<'a>(classes: &'a [ClassDef], parts: &[&str]) -> Option<&'a ClassDef> {
    let (first, rest) = parts.split_first()?;
    let mut c = classes.iter().find(|c| c.name == *first)?;
    for name in rest {
        c = c.classes().find(|n| n.name == *name)?;
    }
    Some(c)
}

fn find_in_mut<'a>(classes: &'a mut [ClassDef], parts: &[&str]) -> Option<&'a mut ClassDef> {
    let (first, rest) = parts.split_first()?;
    let c = classes.iter_mut().find(|c| c.name == *first)?;
    let mut c = c;
    for name in rest {
        let ClassBody::Long(sections) = &mut c.body else { return None };
        c = sections
            .iter_mut()
            .flat_map(|s| match s {
                Section::Public(els) | Section::Protected(els) => els.as_mut_slice(),
                _ => &mut [],
            })
            .find_map(|e| match e {
                Element::Class(c) if c.name == *name => Some(c),
                _ => None,
            })?;
    }
    Some(c)
}

impl Expr {
    /// The points of an array of pairs such as `{{-10, -10}, {10, 10}}` (each coordinate a
    /// constant expression), or `None` if it is not one.
    pub fn to_points(&self) -> Option<Vec<[f64; 2]>> {
        let Expr::Array(items) = self else { return None };
        items
            .iter()
            .map(|p| match p {
                Expr::Array(xy) if xy.len() == 2 => {
                    let none = |_: &str| None;
                    Some([eval(&xy[0], &none).ok()?, eval(&xy[1], &none).ok()?])
                }
                _ => None,
            })
            .collect()
    }
}

/// One declared component with its clause (type, prefixes) and declaration (name,
/// modification, binding, description, annotation).
#[derive(Clone, Copy, Debug)]
pub struct Component<'a> {
    /// The clause that declares it (`parameter Real a, b;` declares two components).
    pub clause: &'a ComponentClause,
    /// Its own declaration.
    pub decl: &'a ComponentDecl,
    /// Whether it is declared in a `protected` section.
    pub protected: bool,
}

impl<'a> Component<'a> {
    /// Its name.
    pub fn name(&self) -> &'a str {
        &self.decl.name
    }

    /// Its type, e.g. `Modelica.Mechanics.Rotational.Components.Inertia`.
    pub fn type_path(&self) -> &'a Path {
        &self.clause.type_path
    }

    /// Its modification `(J = 2.5e-5, …)`, if any.
    pub fn modification(&self) -> Option<&'a Modification> {
        self.decl.modification.as_ref()
    }

    /// The value of modifier `name` (`modifier("J")` of `inertia(J = 2.5e-5)`), if given.
    pub fn modifier(&self, name: &str) -> Option<&'a Expr> {
        self.decl.modification.as_ref()?.get(name)?.value.as_ref()
    }

    /// Its binding `= expr`, if any.
    pub fn binding(&self) -> Option<&'a Expr> {
        self.decl.binding.as_ref()
    }

    /// Its description string's value.
    pub fn description(&self) -> Option<String> {
        self.decl.description.as_ref().map(StringLit::value)
    }

    /// Its annotation, if any.
    pub fn annotation(&self) -> Option<&'a Modification> {
        self.decl.annotation.as_ref()
    }

    /// Whether it is a `parameter`.
    pub fn is_parameter(&self) -> bool {
        self.clause.variability == Variability::Parameter
    }
}

/// A connect equation `connect(a, b) annotation(Line(…))`.
#[derive(Clone, Copy, Debug)]
pub struct Connect<'a> {
    /// The first connector.
    pub a: &'a ComponentRef,
    /// The second connector.
    pub b: &'a ComponentRef,
    /// The whole equation (position, description, annotation).
    pub equation: &'a Equation,
}

impl<'a> Connect<'a> {
    /// Its annotation, if any.
    pub fn annotation(&self) -> Option<&'a Modification> {
        self.equation.annotation.as_ref()
    }

    /// The points of its `Line(points = {{x, y}, …})` annotation, if it has one.
    pub fn line_points(&self) -> Option<Vec<[f64; 2]>> {
        self.annotation()?.value(&["Line", "points"])?.to_points()
    }
}

/// The `experiment(StartTime = …, StopTime = …, Tolerance = …, Interval = …)` annotation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Experiment {
    /// `StartTime`
    pub start_time: Option<f64>,
    /// `StopTime`
    pub stop_time: Option<f64>,
    /// `Tolerance`
    pub tolerance: Option<f64>,
    /// `Interval`
    pub interval: Option<f64>,
}

impl ClassDef {
    /// The elements of all its public and protected sections, with whether each is protected.
    pub fn elements(&self) -> impl Iterator<Item = (&Element, bool)> {
        let sections: &[Section] = match &self.body {
            ClassBody::Long(s) => s,
            _ => &[],
        };
        sections.iter().flat_map(|s| match s {
            Section::Public(els) => els.iter().map(|e| (e, false)).collect::<Vec<_>>(),
            Section::Protected(els) => els.iter().map(|e| (e, true)).collect(),
            _ => Vec::new(),
        })
    }

    /// Its nested class definitions.
    pub fn classes(&self) -> impl Iterator<Item = &ClassDef> {
        self.elements()
            .filter_map(|(e, _)| if let Element::Class(c) = e { Some(c) } else { None })
    }

    /// Its extends clauses.
    pub fn extends(&self) -> impl Iterator<Item = &Extends> {
        self.elements()
            .filter_map(|(e, _)| if let Element::Extends(x) = e { Some(x) } else { None })
    }

    /// Its import clauses.
    pub fn imports(&self) -> impl Iterator<Item = &Import> {
        self.elements()
            .filter_map(|(e, _)| if let Element::Import(i) = e { Some(i) } else { None })
    }

    /// Its components (declared in this class, not inherited), in declaration order.
    pub fn components(&self) -> Vec<Component<'_>> {
        let mut out = Vec::new();
        for (e, protected) in self.elements() {
            if let Element::Component(clause) = e {
                out.extend(clause.components.iter().map(|decl| Component { clause, decl, protected }));
            }
        }
        out
    }

    /// The component named `name`.
    pub fn component(&self, name: &str) -> Option<Component<'_>> {
        self.components().into_iter().find(|c| c.name() == name)
    }

    /// Its `parameter` components.
    pub fn parameters(&self) -> Vec<Component<'_>> {
        self.components().into_iter().filter(Component::is_parameter).collect()
    }

    /// The equations of its (non-initial) equation sections, in order.
    pub fn equations(&self) -> impl Iterator<Item = &Equation> {
        let sections: &[Section] = match &self.body {
            ClassBody::Long(s) => s,
            _ => &[],
        };
        sections.iter().flat_map(|s| match s {
            Section::Equations { initial: false, equations } => equations.as_slice(),
            _ => &[],
        })
    }

    /// Its connect equations (those directly in its equation sections), in order.
    pub fn connections(&self) -> Vec<Connect<'_>> {
        self.equations()
            .filter_map(|equation| match &equation.kind {
                EquationKind::Connect(a, b) => Some(Connect { a, b, equation }),
                _ => None,
            })
            .collect()
    }

    /// Its `experiment` annotation, each value evaluated as a constant expression.
    pub fn experiment(&self) -> Result<Option<Experiment>, EvalError> {
        let Some(exp) = self.annotation.as_ref().and_then(|a| a.get("experiment")) else {
            return Ok(None);
        };
        let mut out = Experiment::default();
        let none = |_: &str| None;
        if let Some(m) = &exp.modification {
            for arg in &m.args {
                let slot = match arg.name.to_string().as_str() {
                    "StartTime" => &mut out.start_time,
                    "StopTime" => &mut out.stop_time,
                    "Tolerance" => &mut out.tolerance,
                    "Interval" => &mut out.interval,
                    _ => continue,
                };
                if let Some(v) = &arg.value {
                    *slot = Some(eval(v, &none)?);
                }
            }
        }
        Ok(Some(out))
    }

    /// The values of its parameters and constants that have a binding (or else a `start`
    /// modifier), each evaluated as a constant expression in which the other parameters are
    /// known by name (`R = 2*Rhalf`). A parameter that cannot be evaluated maps to its error
    /// (a circular definition is [`EvalError::Circular`]).
    pub fn parameter_values(&self) -> BTreeMap<String, Result<f64, EvalError>> {
        let mut defs: BTreeMap<&str, &Expr> = BTreeMap::new();
        for c in self.components() {
            if !matches!(c.clause.variability, Variability::Parameter | Variability::Constant) {
                continue;
            }
            let start = c
                .decl
                .modification
                .as_ref()
                .and_then(|m| m.get("start"))
                .and_then(|a| a.value.as_ref());
            if let Some(e) = c.decl.binding.as_ref().or(start) {
                defs.entry(c.name()).or_insert(e);
            }
        }
        let state = ParamEval {
            defs: &defs,
            cache: RefCell::new(BTreeMap::new()),
            stack: RefCell::new(Vec::new()),
        };
        for name in defs.keys() {
            let _ = state.value(name);
        }
        state.cache.into_inner()
    }
}

/// The longest chain of parameters whose values depend on each other that is evaluated.
const MAX_PARAMETER_CHAIN: usize = 64;

struct ParamEval<'a> {
    defs: &'a BTreeMap<&'a str, &'a Expr>,
    cache: RefCell<BTreeMap<String, Result<f64, EvalError>>>,
    stack: RefCell<Vec<String>>,
}

impl ParamEval<'_> {
    fn value(&self, name: &str) -> Result<f64, EvalError> {
        if let Some(r) = self.cache.borrow().get(name) {
            return r.clone();
        }
        let Some(expr) = self.defs.get(name) else {
            return Err(EvalError::UnknownReference { name: name.to_string() });
        };
        {
            let stack = self.stack.borrow();
            if let Some(i) = stack.iter().position(|n| n == name) {
                let mut names = stack[i..].to_vec();
                names.push(name.to_string());
                return Err(EvalError::Circular { names });
            }
            if stack.len() >= MAX_PARAMETER_CHAIN {
                return Err(EvalError::TooDeep {
                    name: name.to_string(),
                    depth: MAX_PARAMETER_CHAIN,
                });
            }
        }
        self.stack.borrow_mut().push(name.to_string());
        let dependency_error = RefCell::new(None);
        let env = |n: &str| match self.value(n) {
            Ok(v) => Some(v),
            Err(e) => {
                if self.defs.contains_key(n) {
                    dependency_error.borrow_mut().get_or_insert(e);
                }
                None
            }
        };
        let r = match eval(expr, &env) {
            Err(EvalError::UnknownReference { name: dep }) if self.defs.contains_key(dep.as_str()) => {
                Err(dependency_error.into_inner().unwrap_or(EvalError::UnknownReference { name: dep }))
            }
            r => r,
        };
        self.stack.borrow_mut().pop();
        self.cache.borrow_mut().insert(name.to_string(), r.clone());
        r
    }
}
