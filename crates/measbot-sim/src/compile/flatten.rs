//! Flattening (MLS 3.6 chapters 5, 7 and 9): a class of the student's file, with the classes
//! it uses from the file and from measbot's MSL 4.0 subset, becomes one flat list of scalar
//! variables and equations.
//!
//! * Lookup (§5.3): a name is searched in the class where it is written, its imports, then
//!   the enclosing classes outwards, then the top level.
//! * Inheritance (§7.1): `extends` copies the base's elements and equations into the class;
//!   the extends clause's modification applies to them.
//! * Modification (§7.2): the outer modification wins (`Inductor L1(i(start = 1))` over
//!   `extends OnePort(i(start = 0))` over the declaration's own); a binding expression is
//!   evaluated in the scope where it was written.
//! * Conditional components (§4.4.5): a component whose condition is false is removed, with
//!   every connect equation that names it.
//! * Connections (§9.2): potentials of a connection set are equal; Σ flows of inside
//!   connectors − Σ flows of outside connectors = 0; a flow whose connector is connected to
//!   nothing from outside gets the equation flow = 0.
//! * Parameters and constants are folded to numbers (a `--set` override replaces a value);
//!   `if` with a parameter condition keeps only the branch taken.

use super::error::{CompileError, Problem};
use super::expr::{Builtin, FExpr, Op};
use crate::modelica::ast::*;
use crate::modelica::print_expr;
use crate::modelica::Experiment;
use std::collections::{BTreeMap, HashMap, HashSet};

/// A scalar unknown of the flat model.
#[derive(Clone, Debug)]
pub struct FlatVar {
    /// Its flattened name (`motor.inductor.i`).
    pub name: String,
    /// Its unit (`A`; empty when it has none).
    pub unit: String,
    /// `start`.
    pub start: Option<f64>,
    /// `fixed`.
    pub fixed: Option<bool>,
    /// `nominal`.
    pub nominal: Option<f64>,
    /// `min`.
    pub min: Option<f64>,
    /// `max`.
    pub max: Option<f64>,
    /// `stateSelect` as an ordinal: never 1, avoid 2, default 3, prefer 4, always 5.
    pub state_select: u8,
    /// A `flow` variable.
    pub flow: bool,
    /// An `input` (declared so, or of an input type: `RealInput`): its value comes from outside
    /// the instance that declares it.
    pub input: bool,
    /// Where it is declared.
    pub pos: Pos,
}

impl FlatVar {
    /// A variable without attributes (stateSelect = default).
    pub fn new(name: String, unit: String, flow: bool, pos: Pos) -> FlatVar {
        FlatVar {
            name,
            unit,
            start: None,
            fixed: None,
            nominal: None,
            min: None,
            max: None,
            state_select: 3,
            flow,
            input: false,
            pos,
        }
    }
}

/// One scalar equation 0 = residual.
#[derive(Clone, Debug)]
pub struct FlatEq {
    /// lhs − rhs.
    pub residual: FExpr,
    /// The equation as written (or what generated it: `connect(a, b)`, `flow = 0`).
    pub text: String,
    /// Where it is written.
    pub pos: Pos,
    /// The instance it belongs to.
    pub instance: String,
}

/// An `assert(condition, message)`.
#[derive(Clone, Debug)]
pub struct FlatAssert {
    /// The condition (nonzero: holds).
    pub condition: FExpr,
    /// The message.
    pub message: String,
    /// Its instance.
    pub instance: String,
    /// Where it is written.
    pub pos: Pos,
}

/// A `when condition then reinit(x, value); … end when` clause: at the instant the condition
/// becomes true, each state x jumps to its value (computed with the values just before).
#[derive(Clone, Debug)]
pub struct FlatWhen {
    /// The condition.
    pub condition: FExpr,
    /// `reinit(x, value)`: (variable, value).
    pub reinits: Vec<(usize, FExpr)>,
    /// The clause as written (its condition).
    pub text: String,
    /// Its instance.
    pub instance: String,
    /// Where it is written.
    pub pos: Pos,
}

/// The flat model.
#[derive(Clone, Debug, Default)]
pub struct Flat {
    /// The class's full name.
    pub class: String,
    /// Unknowns.
    pub vars: Vec<FlatVar>,
    /// Equations.
    pub equations: Vec<FlatEq>,
    /// Initial equations (with `fixed = true` start values).
    pub initial: Vec<FlatEq>,
    /// Every parameter and constant with its value and unit (in declaration order).
    pub parameters: Vec<(String, f64, String)>,
    /// Asserts.
    pub asserts: Vec<FlatAssert>,
    /// `when` clauses (with `reinit`).
    pub whens: Vec<FlatWhen>,
    /// `experiment(…)` of the class.
    pub experiment: Option<Experiment>,
    /// What the compiler assumed (a parameter at its start value …).
    pub notes: Vec<String>,
}

const BUILTIN_TYPES: [&str; 4] = ["Real", "Integer", "Boolean", "String"];
/// `StateSelect`'s literals, in order (their ordinals are 1-based).
const STATE_SELECT: [&str; 5] = ["never", "avoid", "default", "prefer", "always"];

/// Every class of the files, by full path.
pub(super) struct ClassIndex<'a> {
    classes: HashMap<String, &'a ClassDef>,
    /// The classes of the first file (the user's; the others are measbot's MSL subset).
    in_file: HashSet<String>,
}

impl<'a> ClassIndex<'a> {
    pub(super) fn new(files: &[&'a StoredDefinition]) -> Self {
        fn walk<'a>(prefix: &str, def: &'a ClassDef, out: &mut HashMap<String, &'a ClassDef>) {
            let path = join(prefix, &def.name);
            for c in def.classes() {
                walk(&path, c, out);
            }
            out.entry(path).or_insert(def);
        }
        let mut classes = HashMap::new();
        let mut in_file = HashSet::new();
        for (k, file) in files.iter().enumerate() {
            let within = file.within.as_ref().map(|p| p.to_string()).unwrap_or_default();
            for c in &file.classes {
                walk(&within, c, &mut classes);
            }
            if k == 0 {
                in_file = classes.keys().cloned().collect();
            }
        }
        ClassIndex { classes, in_file }
    }

    /// Whether class `path` is written in measbot's MSL subset rather than the user's file
    /// (its positions are lines of the library, not of the file).
    fn is_library(&self, path: &str) -> bool {
        !self.in_file.contains(path)
    }

    /// The full path that `name`, written in class `ctx`, refers to (MLS §5.3: the class
    /// itself and its imports, then the enclosing classes outwards). The path need not be a
    /// class (`Modelica.Constants.pi`).
    pub(super) fn resolve(&self, name: &[String], ctx: &str) -> Option<String> {
        // MSL 3.2's unit package, renamed in 4.0
        if name.len() > 2 && name[0] == "Modelica" && name[1] == "SIunits" {
            let mut renamed = vec!["Modelica".to_string(), "Units".to_string(), "SI".to_string()];
            renamed.extend(name[2..].iter().cloned());
            return self.resolve(&renamed, "");
        }
        let (first, rest) = name.split_first()?;
        let with_rest = |base: String| {
            let mut p = base;
            for r in rest {
                p = join(&p, r);
            }
            p
        };
        let mut scope = Some(ctx.to_string());
        while let Some(s) = scope {
            let candidate = join(&s, first);
            if self.classes.contains_key(&candidate) || self.has_element(&s, first) {
                return Some(with_rest(candidate));
            }
            if let Some(def) = self.classes.get(&s) {
                for imp in def.imports() {
                    let hit = match &imp.kind {
                        ImportKind::Qualified(p) if p.last() == first => Some(p.to_string()),
                        ImportKind::Renamed { alias, path } if alias == first => Some(path.to_string()),
                        ImportKind::Unqualified(p) => {
                            let c = join(&p.to_string(), first);
                            (self.classes.contains_key(&c) || self.has_element(&p.to_string(), first)).then_some(c)
                        }
                        ImportKind::Multiple { package, names } if names.iter().any(|n| n == first) => {
                            Some(join(&package.to_string(), first))
                        }
                        _ => None,
                    };
                    if let Some(h) = hit {
                        return Some(with_rest(h));
                    }
                }
            }
            scope = if s.is_empty() { None } else { Some(parent(&s).to_string()) };
        }
        None
    }

    /// Whether class `class` declares a component (a constant) named `name`.
    fn has_element(&self, class: &str, name: &str) -> bool {
        self.classes
            .get(class)
            .is_some_and(|def| def.components().iter().any(|c| c.decl.name == name))
    }
}

fn join(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}.{name}")
    }
}

/// The instance a flattened name belongs to: `motor.inductor.i` → `motor.inductor` ("" at the top).
pub(crate) fn parent(path: &str) -> &str {
    path.rfind('.').map_or("", |i| &path[..i])
}

/// Where an expression is written: the instance whose elements it names, and the class whose
/// scope resolves class names.
#[derive(Clone, Debug)]
struct Scope {
    instance: String,
    class: String,
}

/// A modification with the scope of each value.
#[derive(Clone, Debug, Default)]
struct Mod {
    value: Option<(Expr, Scope, Pos)>,
    subs: BTreeMap<String, Mod>,
}

impl Mod {
    fn from_ast(m: &Modification, scope: &Scope, pos: Pos) -> Mod {
        let mut out = Mod::default();
        for arg in &m.args {
            let mut node = &mut out;
            for part in &arg.name.0 {
                node = node.subs.entry(part.clone()).or_default();
            }
            if let Some(v) = &arg.value {
                node.value = Some((v.clone(), scope.clone(), pos));
            }
            if let Some(inner) = &arg.modification {
                let merged = Mod::merge(node, &Mod::from_ast(inner, scope, pos));
                *node = merged;
            }
        }
        out
    }

    /// `outer` applied over `inner`: the outer value and sub-modifications win.
    fn merge(outer: &Mod, inner: &Mod) -> Mod {
        let mut subs = inner.subs.clone();
        for (k, v) in &outer.subs {
            let merged = match subs.get(k) {
                Some(i) => Mod::merge(v, i),
                None => v.clone(),
            };
            subs.insert(k.clone(), merged);
        }
        Mod {
            value: outer.value.clone().or_else(|| inner.value.clone()),
            subs,
        }
    }
}

/// A declared parameter or constant.
#[derive(Clone, Debug)]
struct ParamDecl {
    binding: Option<(Expr, Scope, Pos)>,
    start: Option<(Expr, Scope, Pos)>,
    unit: String,
    pos: Pos,
    enum_type: Option<String>,
}

/// An equation waiting for phase 2 (names resolve once every instance is declared).
struct Pending<'a> {
    eq: &'a Equation,
    scope: Scope,
    initial: bool,
}

/// One element of a class after inheritance: the clause, the declaration, the class whose
/// scope its type names resolve in, and the modification from extends clauses.
struct Collected<'a> {
    clause: &'a ComponentClause,
    decl: &'a ComponentDecl,
    class: String,
    extends_mod: Mod,
}

/// A type resolved down to a scalar or a class.
enum TypeOf<'a> {
    Scalar {
        builtin: &'static str,
        attrs: Mod,
        connector: bool,
        /// Of an input type (`connector RealInput = input Real`).
        input: bool,
        enum_type: Option<String>,
    },
    Class {
        path: String,
        def: &'a ClassDef,
        mods: Mod,
    },
}

struct Flattener<'a> {
    index: ClassIndex<'a>,
    vars: Vec<FlatVar>,
    var_ids: BTreeMap<String, usize>,
    params: BTreeMap<String, ParamDecl>,
    param_order: Vec<String>,
    values: HashMap<String, f64>,
    evaluating: Vec<String>,
    overrides: HashMap<String, f64>,
    used_overrides: HashSet<String>,
    instances: HashSet<String>,
    connectors: HashSet<String>,
    disabled: Vec<String>,
    pending: Vec<Pending<'a>>,
    bindings: Vec<(usize, Expr, Scope, Pos)>,
    attributes: Vec<(usize, Mod)>,
    notes: Vec<String>,
    whens: Vec<FlatWhen>,
    /// The classes of the instances being elaborated, outermost first (a class that contains
    /// itself would be infinite).
    nesting: Vec<String>,
    /// For each instance, the place in the user's file it comes from: its declaration there,
    /// or (for an instance declared in a library class) its enclosing instance's place.
    /// Problems found in library text are reported there.
    anchors: HashMap<String, Pos>,
}

/// The deepest nesting of instances (a motor in a drive in a robot is 3).
const MAX_NESTING: usize = 32;

/// Flattens class `class` (full path; `None`: the file's last model) of `file`, with
/// measbot's MSL subset `library`, and the parameter overrides `sets` (flattened paths).
pub fn flatten(
    file: &StoredDefinition,
    library: &StoredDefinition,
    class: Option<&str>,
    sets: &[(String, f64)],
) -> Result<Flat, CompileError> {
    let index = ClassIndex::new(&[file, library]);
    let within = file.within.as_ref().map(|p| p.to_string()).unwrap_or_default();
    let path = match class {
        Some(c) => {
            let full = if index.classes.contains_key(c) {
                c.to_string()
            } else {
                join(&within, c)
            };
            if !index.classes.contains_key(&full) {
                return Err(CompileError::whole(c, Problem::UnknownClass { name: c.to_string() }));
            }
            full
        }
        None => {
            // the file's last model (as the importer opens it), else its last block or class
            match file.last_model() {
                Some((p, _)) => p,
                None => {
                    let last = file
                        .classes
                        .iter()
                        .rev()
                        .find(|c| matches!(c.kind, ClassKind::Block | ClassKind::Class))
                        .ok_or_else(|| {
                            CompileError::whole(
                                "",
                                Problem::UnknownClass {
                                    name: "(a model in the file)".into(),
                                },
                            )
                        })?;
                    join(&within, &last.name)
                }
            }
        }
    };
    let def = index.classes[&path];
    let mut f = Flattener {
        index,
        vars: Vec::new(),
        var_ids: BTreeMap::new(),
        params: BTreeMap::new(),
        param_order: Vec::new(),
        values: HashMap::new(),
        evaluating: Vec::new(),
        overrides: sets.iter().cloned().collect(),
        used_overrides: HashSet::new(),
        instances: HashSet::new(),
        connectors: HashSet::new(),
        disabled: Vec::new(),
        pending: Vec::new(),
        bindings: Vec::new(),
        attributes: Vec::new(),
        notes: Vec::new(),
        whens: Vec::new(),
        nesting: Vec::new(),
        anchors: HashMap::new(),
    };
    f.instances.insert(String::new());
    f.anchors.insert(String::new(), def.pos);
    f.elaborate("", &path, def, &Mod::default(), def.pos)?;
    for (name, _) in sets {
        if !f.params.contains_key(name) {
            return Err(CompileError::whole(name.clone(), Problem::UnknownOverride { path: name.clone() }));
        }
    }
    f.finish(path, def)
}

impl<'a> Flattener<'a> {
    /// The elements and equations of class `path` with its bases (MLS §7.1), each element with
    /// the modification its extends clauses put on it.
    #[allow(clippy::type_complexity)]
    fn collect(
        &self,
        path: &str,
        def: &'a ClassDef,
        depth: usize,
    ) -> Result<(Vec<Collected<'a>>, Vec<(&'a Equation, String, bool)>), CompileError> {
        if depth > 32 {
            return Err(CompileError::at(
                def.pos,
                path,
                Problem::NotEvaluable {
                    reason: "extends nested more than 32 deep (a class extends itself?)".into(),
                },
            ));
        }
        let mut elements = Vec::new();
        let mut equations = Vec::new();
        let ClassBody::Long(sections) = &def.body else {
            return Ok((elements, equations));
        };
        for section in sections {
            match section {
                Section::Public(els) | Section::Protected(els) => {
                    for e in els {
                        match e {
                            Element::Component(clause) => {
                                for decl in &clause.components {
                                    elements.push(Collected {
                                        clause,
                                        decl,
                                        class: path.to_string(),
                                        extends_mod: Mod::default(),
                                    });
                                }
                            }
                            Element::Extends(ext) => {
                                let base_name = ext.base.to_string();
                                if base_name.starts_with("Modelica.Icons.") || base_name.contains(".Icons.") {
                                    continue;
                                }
                                let base = self
                                    .index
                                    .resolve(&ext.base.0, path)
                                    .filter(|b| self.index.classes.contains_key(b))
                                    .ok_or_else(|| {
                                        CompileError::at(
                                            ext.pos,
                                            format!("extends {base_name}"),
                                            Problem::UnknownClass { name: base_name.clone() },
                                        )
                                    })?;
                                let base_def = self.index.classes[&base];
                                let scope = Scope {
                                    instance: String::new(),
                                    class: path.to_string(),
                                };
                                let ext_mod = ext
                                    .modification
                                    .as_ref()
                                    .map(|m| Mod::from_ast(m, &scope, ext.pos))
                                    .unwrap_or_default();
                                let (base_elements, base_equations) = self.collect(&base, base_def, depth + 1)?;
                                for key in ext_mod.subs.keys() {
                                    if !base_elements.iter().any(|c| &c.decl.name == key) {
                                        return Err(CompileError::at(
                                            ext.pos,
                                            format!("extends {base_name}"),
                                            Problem::UnknownModifier {
                                                name: key.clone(),
                                                class: base.clone(),
                                            },
                                        ));
                                    }
                                }
                                for mut c in base_elements {
                                    if let Some(m) = ext_mod.subs.get(&c.decl.name) {
                                        c.extends_mod = Mod::merge(m, &c.extends_mod);
                                    }
                                    elements.push(c);
                                }
                                equations.extend(base_equations);
                            }
                            _ => {}
                        }
                    }
                }
                Section::Equations { initial, equations: eqs } => {
                    for eq in eqs {
                        equations.push((eq, path.to_string(), *initial));
                    }
                }
                Section::Algorithm { .. } => {
                    return Err(CompileError::at(
                        def.pos,
                        path,
                        Problem::Unsupported {
                            construct: "algorithm sections are".into(),
                        },
                    ))
                }
            }
        }
        Ok((elements, equations))
    }

    /// Resolves a declared type (written in class `ctx`) down to a scalar or a long class,
    /// gathering the modifications of short class definitions on the way.
    fn type_of(&self, name: &Path, ctx: &str, pos: Pos, element: &str) -> Result<TypeOf<'a>, CompileError> {
        let mut attrs = Mod::default();
        let mut connector = false;
        let mut input = false;
        let mut name = name.clone();
        let mut ctx = ctx.to_string();
        for _ in 0..32 {
            let written = name.to_string();
            if BUILTIN_TYPES.contains(&written.as_str()) {
                let builtin = BUILTIN_TYPES.iter().find(|b| **b == written).copied().unwrap_or("Real");
                return Ok(TypeOf::Scalar {
                    builtin,
                    attrs,
                    connector,
                    input,
                    enum_type: None,
                });
            }
            if written == "StateSelect" {
                return Ok(TypeOf::Scalar {
                    builtin: "Integer",
                    attrs,
                    connector,
                    input,
                    enum_type: Some("StateSelect".into()),
                });
            }
            let path = self
                .index
                .resolve(&name.0, &ctx)
                .filter(|p| self.index.classes.contains_key(p))
                .ok_or_else(|| CompileError::at(pos, element, Problem::UnknownClass { name: written.clone() }))?;
            let def = self.index.classes[&path];
            connector |= def.kind == ClassKind::Connector;
            match &def.body {
                ClassBody::Short(short) => {
                    if !short.dims.is_empty() {
                        return Err(CompileError::at(
                            pos,
                            element,
                            Problem::Unsupported {
                                construct: "array types are".into(),
                            },
                        ));
                    }
                    if let Some(m) = &short.modification {
                        let scope = Scope {
                            instance: String::new(),
                            class: path.clone(),
                        };
                        attrs = Mod::merge(&attrs, &Mod::from_ast(m, &scope, def.pos));
                    }
                    input |= short.causality == Causality::Input;
                    name = short.base.clone();
                    ctx = path;
                }
                ClassBody::Enumeration(_) => {
                    return Ok(TypeOf::Scalar {
                        builtin: "Integer",
                        attrs,
                        connector,
                        input,
                        enum_type: Some(path),
                    })
                }
                ClassBody::Long(_) => {
                    if def.kind == ClassKind::Function {
                        return Err(CompileError::at(
                            pos,
                            element,
                            Problem::Unsupported {
                                construct: "components of a function type are".into(),
                            },
                        ));
                    }
                    return Ok(TypeOf::Class { path, def, mods: attrs });
                }
            }
        }
        Err(CompileError::at(
            pos,
            element,
            Problem::NotEvaluable {
                reason: format!("the type {name} is defined through more than 32 short classes (a cycle?)"),
            },
        ))
    }

    /// Declares the instance `prefix` of class `path` with modification `outer`.
    fn elaborate(&mut self, prefix: &str, path: &str, def: &'a ClassDef, outer: &Mod, pos: Pos) -> Result<(), CompileError> {
        if def.prefixes.partial && prefix.is_empty() {
            return Err(CompileError::at(
                def.pos,
                path,
                Problem::NotEvaluable {
                    reason: "a partial class cannot be simulated: extend it in a model and complete it".into(),
                },
            ));
        }
        if let Some(k) = self.nesting.iter().position(|c| c == path) {
            let mut chain = self.nesting[k..].to_vec();
            chain.push(path.to_string());
            return Err(CompileError::at(pos, prefix, Problem::Recursive { chain }));
        }
        if self.nesting.len() >= MAX_NESTING {
            return Err(CompileError::at(
                pos,
                prefix,
                Problem::TooDeep {
                    what: "components within components".into(),
                    limit: MAX_NESTING,
                },
            ));
        }
        self.nesting.push(path.to_string());
        let elaborated = self.elaborate_body(prefix, path, def, outer, pos);
        self.nesting.pop();
        // a problem inside a library class: at the place in the file it comes from
        match elaborated {
            Err(e) if self.index.is_library(path) => Err(self.anchored(e, prefix)),
            other => other,
        }
    }

    /// Where element `c` of instance `prefix` is declared in the user's file: its declaration,
    /// or for one declared in a library class, the place of the instance.
    fn place(&self, c: &Collected, prefix: &str) -> Pos {
        match self.anchors.get(prefix) {
            Some(&at) if self.index.is_library(&c.class) => at,
            _ => c.decl.pos,
        }
    }

    /// `e` moved to the place in the user's file of `instance` (when it has a position).
    fn anchored(&self, mut e: CompileError, instance: &str) -> CompileError {
        if let (true, Some(at)) = (e.line > 0, self.anchors.get(instance)) {
            e.line = at.line;
            e.column = at.column;
        }
        e
    }

    /// [`Self::elaborate`] once the nesting is checked.
    fn elaborate_body(&mut self, prefix: &str, path: &str, def: &'a ClassDef, outer: &Mod, pos: Pos) -> Result<(), CompileError> {
        let (elements, equations) = self.collect(path, def, 0)?;
        for (k, c) in elements.iter().enumerate() {
            if let Some(first) = elements[..k].iter().find(|d| d.decl.name == c.decl.name) {
                return Err(CompileError::at(
                    self.place(c, prefix),
                    join(prefix, &c.decl.name),
                    Problem::Duplicate {
                        name: c.decl.name.clone(),
                        first_line: self.place(first, prefix).line,
                    },
                ));
            }
        }
        for key in outer.subs.keys() {
            if !elements.iter().any(|c| &c.decl.name == key) {
                return Err(CompileError::at(
                    pos,
                    prefix,
                    Problem::UnknownModifier {
                        name: key.clone(),
                        class: path.to_string(),
                    },
                ));
            }
        }
        let here = |c: &Collected| Scope {
            instance: prefix.to_string(),
            class: c.class.clone(),
        };
        // the effective modification of each element: outer, then extends, then its own
        let mut effective = Vec::with_capacity(elements.len());
        for c in &elements {
            let mut own = c
                .decl
                .modification
                .as_ref()
                .map(|m| Mod::from_ast(m, &here(c), c.decl.pos))
                .unwrap_or_default();
            if let Some(b) = &c.decl.binding {
                own.value = Some((b.clone(), here(c), c.decl.pos));
            }
            // the extends modification was written in the extending class, for this instance
            let mut ext = c.extends_mod.clone();
            rescope(&mut ext, prefix);
            let inner = Mod::merge(&ext, &own);
            let m = match outer.subs.get(&c.decl.name) {
                Some(o) => Mod::merge(o, &inner),
                None => inner,
            };
            effective.push(m);
        }
        // parameters first: conditions and if-equations of this instance read them
        let mut declared = Vec::new();
        for (c, m) in elements.iter().zip(&effective) {
            let name = join(prefix, &c.decl.name);
            if !c.decl.dims.is_empty() || !c.clause.dims.is_empty() {
                return Err(CompileError::at(
                    self.place(c, prefix),
                    name,
                    Problem::Unsupported {
                        construct: "arrays are".into(),
                    },
                ));
            }
            let ty = self.type_of(&c.clause.type_path, &c.class, self.place(c, prefix), &name)?;
            if c.clause.type_path.0.get(1).is_some_and(|s| s == "SIunits") && c.clause.type_path.0[0] == "Modelica" {
                let note = "Modelica.SIunits (MSL 3.2) is read as Modelica.Units.SI (its name in MSL 4.0)".to_string();
                if !self.notes.contains(&note) {
                    self.notes.push(note);
                }
            }
            if matches!(c.clause.variability, Variability::Parameter | Variability::Constant) {
                let TypeOf::Scalar { attrs, enum_type, .. } = &ty else {
                    return Err(CompileError::at(
                        self.place(c, prefix),
                        name,
                        Problem::Unsupported {
                            construct: "parameters of a record or model type are".into(),
                        },
                    ));
                };
                let m = Mod::merge(m, attrs);
                self.declare_param(&name, &m, self.place(c, prefix), enum_type.clone())?;
            } else {
                declared.push((c, m.clone(), ty, name));
            }
        }
        for (c, m, ty, name) in declared {
            if let Some(cond) = &c.decl.condition {
                let scope = here(c);
                if !self.condition(cond, &scope, self.place(c, prefix), &name)? {
                    self.disabled.push(name);
                    continue;
                }
            }
            match ty {
                TypeOf::Scalar {
                    builtin,
                    attrs,
                    connector,
                    input,
                    enum_type,
                } => {
                    if builtin != "Real" || enum_type.is_some() {
                        return Err(CompileError::at(
                            self.place(c, prefix),
                            name,
                            Problem::Unsupported {
                                construct: format!("{builtin} variables (discrete; use a parameter, or Real) are"),
                            },
                        ));
                    }
                    let m = Mod::merge(&m, &attrs);
                    self.declare_var(&name, c.clause.flow == FlowPrefix::Flow, &m, self.place(c, prefix))?;
                    if let Some(v) = self.vars.last_mut() {
                        v.input = input || c.clause.causality == Causality::Input;
                    }
                    if connector {
                        self.connectors.insert(name.clone());
                    }
                }
                TypeOf::Class {
                    path: sub,
                    def: sub_def,
                    mods,
                } => {
                    if c.clause.flow == FlowPrefix::Stream || c.clause.element_prefixes.inner || c.clause.element_prefixes.outer {
                        return Err(CompileError::at(
                            self.place(c, prefix),
                            name,
                            Problem::Unsupported {
                                construct: "stream connectors and inner/outer are".into(),
                            },
                        ));
                    }
                    if m.value.is_some() {
                        return Err(CompileError::at(
                            self.place(c, prefix),
                            name,
                            Problem::Unsupported {
                                construct: "a binding '= …' of a whole component is".into(),
                            },
                        ));
                    }
                    let m = Mod::merge(&m, &mods);
                    self.instances.insert(name.clone());
                    let anchor = if self.index.is_library(&c.class) {
                        self.anchors.get(prefix).copied().unwrap_or(c.decl.pos)
                    } else {
                        c.decl.pos
                    };
                    self.anchors.insert(name.clone(), anchor);
                    if sub_def.kind == ClassKind::Connector {
                        self.connectors.insert(name.clone());
                    }
                    self.elaborate(&name, &sub, sub_def, &m, c.decl.pos)?;
                }
            }
        }
        for (eq, class, initial) in equations {
            self.pending.push(Pending {
                eq,
                scope: Scope {
                    instance: prefix.to_string(),
                    class,
                },
                initial,
            });
        }
        Ok(())
    }

    fn declare_param(&mut self, name: &str, m: &Mod, pos: Pos, enum_type: Option<String>) -> Result<(), CompileError> {
        check_attributes(m, name, pos, "a parameter")?;
        let unit = string_attr(m, "unit");
        self.params.insert(
            name.to_string(),
            ParamDecl {
                binding: m.value.clone(),
                start: m.subs.get("start").and_then(|s| s.value.clone()),
                unit,
                pos,
                enum_type,
            },
        );
        self.param_order.push(name.to_string());
        Ok(())
    }

    fn declare_var(&mut self, name: &str, flow: bool, m: &Mod, pos: Pos) -> Result<(), CompileError> {
        check_attributes(m, name, pos, "Real")?;
        let id = self.vars.len();
        self.vars.push(FlatVar::new(name.to_string(), string_attr(m, "unit"), flow, pos));
        self.var_ids.insert(name.to_string(), id);
        if let Some((e, scope, p)) = &m.value {
            self.bindings.push((id, e.clone(), scope.clone(), *p));
        }
        self.attributes.push((id, m.clone()));
        Ok(())
    }

    fn condition(&mut self, cond: &Expr, scope: &Scope, pos: Pos, element: &str) -> Result<bool, CompileError> {
        let e = self.lower(cond, scope, pos)?;
        e.constant_value().map(|v| v != 0.0).ok_or_else(|| {
            CompileError::at(
                pos,
                element,
                Problem::NotEvaluable {
                    reason: format!("the condition '{}' must be a parameter expression", print_expr(cond)),
                },
            )
        })
    }

    /// The value of parameter `name` (evaluated once, in the scope of its binding).
    fn param_value(&mut self, name: &str, pos: Pos) -> Result<f64, CompileError> {
        if let Some(v) = self.values.get(name) {
            return Ok(*v);
        }
        if let Some(v) = self.overrides.get(name) {
            self.used_overrides.insert(name.to_string());
            self.values.insert(name.to_string(), *v);
            return Ok(*v);
        }
        if let Some(i) = self.evaluating.iter().position(|n| n == name) {
            let mut cycle = self.evaluating[i..].to_vec();
            cycle.push(name.to_string());
            return Err(CompileError::at(pos, name, Problem::ParameterCycle { cycle }));
        }
        let decl = self.params[name].clone();
        let (expr, scope, p, from_start) = match (&decl.binding, &decl.start) {
            (Some((e, s, p)), _) => (e.clone(), s.clone(), *p, false),
            (None, Some((e, s, p))) => (e.clone(), s.clone(), *p, true),
            (None, None) => {
                return Err(CompileError::at(
                    decl.pos,
                    name,
                    Problem::NotEvaluable {
                        reason: format!("parameter '{name}' has no value: give it one (`{}(… = value)`)", parent(name)),
                    },
                ))
            }
        };
        self.evaluating.push(name.to_string());
        let lowered = if let (Some(ty), Expr::Ref(r)) = (&decl.enum_type, &expr) {
            enum_literal(ty, r)
                .map(FExpr::Const)
                .map_or_else(|| self.lower(&expr, &scope, p), Ok)
        } else {
            self.lower(&expr, &scope, p)
        };
        self.evaluating.pop();
        let lowered = lowered?;
        let v = lowered.constant_value().ok_or_else(|| {
            CompileError::at(
                p,
                name,
                Problem::NotEvaluable {
                    reason: format!(
                        "the value '{}' of parameter '{name}' depends on variables or time",
                        print_expr(&expr)
                    ),
                },
            )
        })?;
        if from_start {
            self.notes.push(format!(
                "parameter {name} has no value: its start value {v} is used (as OpenModelica does, with a warning)"
            ));
        }
        self.values.insert(name.to_string(), v);
        Ok(v)
    }

    /// A constant of a package (`Modelica.Constants.pi`): its value.
    fn package_constant(&mut self, full: &str, pos: Pos) -> Result<Option<f64>, CompileError> {
        let class = parent(full).to_string();
        let leaf = &full[class.len() + usize::from(!class.is_empty())..];
        // an enumeration literal
        if let Some(def) = self.index.classes.get(class.as_str()) {
            if let ClassBody::Enumeration(lits) = &def.body {
                return Ok(lits.iter().position(|l| l.name == leaf).map(|i| (i + 1) as f64));
            }
        }
        if class == "StateSelect" {
            return Ok(STATE_SELECT.iter().position(|l| *l == leaf).map(|i| (i + 1) as f64));
        }
        let Some(def) = self.index.classes.get(class.as_str()).copied() else {
            return Ok(None);
        };
        let key = format!("<package>.{full}");
        if let Some(v) = self.values.get(&key) {
            return Ok(Some(*v));
        }
        let Some(c) = def.components().into_iter().find(|c| c.decl.name == leaf) else {
            return Ok(None);
        };
        if c.clause.variability != Variability::Constant {
            return Ok(None);
        }
        let Some(b) = &c.decl.binding else {
            return Ok(None);
        };
        let scope = Scope {
            instance: format!("<package>.{class}"),
            class: class.clone(),
        };
        let v = self.lower(b, &scope, pos)?.constant_value();
        if let Some(v) = v {
            self.values.insert(key, v);
        }
        Ok(v)
    }

    /// An expression written in `scope`, with its names resolved (MLS §5.3) and parameters
    /// folded.
    fn lower(&mut self, e: &Expr, scope: &Scope, pos: Pos) -> Result<FExpr, CompileError> {
        let unsupported = |what: &str| {
            CompileError::at(
                pos,
                scope.instance.clone(),
                Problem::Unsupported {
                    construct: in_context(what, &print_expr(e)),
                },
            )
        };
        Ok(match e {
            // a literal beyond the range of Real (1e400) reads as infinity
            Expr::Number(n) if !n.value.is_finite() => {
                return Err(CompileError::at(
                    pos,
                    scope.instance.clone(),
                    Problem::NotEvaluable {
                        reason: format!("'{}' has no finite value (a Real is at most about 1.8e308)", n.text),
                    },
                ))
            }
            Expr::Number(n) => FExpr::Const(n.value),
            Expr::Bool(b) => FExpr::Const(if *b { 1.0 } else { 0.0 }),
            Expr::String(_) => {
                return Err(CompileError::at(
                    pos,
                    scope.instance.clone(),
                    Problem::NotEvaluable {
                        reason: format!("a string '{}' where a number is needed", print_expr(e)),
                    },
                ))
            }
            Expr::Ref(r) => {
                let Some(name) = r.as_name() else {
                    return Err(unsupported("array subscripts are"));
                };
                self.reference(&name, scope, pos)?
            }
            Expr::Call(call) => self.lower_call(call, e, scope, pos)?,
            Expr::Unary(op, a) => {
                let a = self.lower(a, scope, pos)?;
                match op {
                    UnaryOp::Plus => a,
                    UnaryOp::Neg => match a {
                        FExpr::Const(v) => FExpr::Const(-v),
                        a => FExpr::Neg(Box::new(a)),
                    },
                    UnaryOp::Not => match a {
                        FExpr::Const(v) => FExpr::Const(if v == 0.0 { 1.0 } else { 0.0 }),
                        a => FExpr::Not(Box::new(a)),
                    },
                }
            }
            Expr::Binary(op, a, b) => {
                let a = self.lower(a, scope, pos)?;
                let b = self.lower(b, scope, pos)?;
                let op = match op {
                    BinaryOp::Or => Op::Or,
                    BinaryOp::And => Op::And,
                    BinaryOp::Lt => Op::Lt,
                    BinaryOp::Le => Op::Le,
                    BinaryOp::Gt => Op::Gt,
                    BinaryOp::Ge => Op::Ge,
                    BinaryOp::Eq => Op::Eq,
                    BinaryOp::Ne => Op::Ne,
                    BinaryOp::Add => Op::Add,
                    BinaryOp::Sub => Op::Sub,
                    BinaryOp::Mul => Op::Mul,
                    BinaryOp::Div => Op::Div,
                    BinaryOp::Pow => Op::Pow,
                };
                let out = FExpr::Bin(op, Box::new(a), Box::new(b));
                match out.constant_value() {
                    Some(v) => FExpr::Const(v),
                    None => out,
                }
            }
            Expr::If { branches, otherwise } => {
                let mut bs = Vec::new();
                for (c, v) in branches {
                    let c = self.lower(c, scope, pos)?;
                    let v = self.lower(v, scope, pos)?;
                    match c.constant_value() {
                        Some(x) if x != 0.0 && bs.is_empty() => return Ok(v),
                        Some(_) => {}
                        None => bs.push((c, v)),
                    }
                }
                let o = self.lower(otherwise, scope, pos)?;
                if bs.is_empty() {
                    o
                } else {
                    FExpr::If(bs, Box::new(o))
                }
            }
            Expr::Array(_) | Expr::Matrix(_) | Expr::Range { .. } | Expr::End => return Err(unsupported("arrays are")),
        })
    }

    fn reference(&mut self, name: &str, scope: &Scope, pos: Pos) -> Result<FExpr, CompileError> {
        if name == "time" {
            return Ok(FExpr::Time);
        }
        let is_package = scope.instance.starts_with("<package>.");
        if !is_package {
            let full = join(&scope.instance, name);
            if let Some(&id) = self.var_ids.get(&full) {
                return Ok(FExpr::Var(id));
            }
            if self.params.contains_key(&full) {
                return Ok(FExpr::Const(self.param_value(&full, pos)?));
            }
            let first = join(&scope.instance, name.split('.').next().unwrap_or(name));
            if self.instances.contains(&first) || self.var_ids.contains_key(&first) {
                return Err(CompileError::at(pos, full.clone(), Problem::UnknownName { name: name.to_string() }));
            }
            if self.disabled.iter().any(|d| full == *d || full.starts_with(&format!("{d}."))) {
                return Err(CompileError::at(
                    pos,
                    full.clone(),
                    Problem::NotEvaluable {
                        reason: format!("'{name}' belongs to a conditional component that is switched off"),
                    },
                ));
            }
        }
        let parts: Vec<String> = name.split('.').map(str::to_string).collect();
        if let Some(full) = self.index.resolve(&parts, &scope.class) {
            if let Some(v) = self.package_constant(&full, pos)? {
                return Ok(FExpr::Const(v));
            }
        }
        if let Some(v) = self.package_constant(name, pos)? {
            return Ok(FExpr::Const(v));
        }
        Err(CompileError::at(
            pos,
            scope.instance.clone(),
            Problem::UnknownName { name: name.to_string() },
        ))
    }

    fn lower_call(&mut self, call: &Call, whole: &Expr, scope: &Scope, pos: Pos) -> Result<FExpr, CompileError> {
        let func = call.func.to_string();
        let unsupported = |what: String| {
            CompileError::at(
                pos,
                scope.instance.clone(),
                Problem::Unsupported {
                    construct: in_context(&what, &print_expr(whole)),
                },
            )
        };
        let arity = |n: usize| -> Result<(), CompileError> {
            if call.args.len() == n && call.named.is_empty() {
                Ok(())
            } else {
                Err(CompileError::at(
                    pos,
                    scope.instance.clone(),
                    Problem::NotEvaluable {
                        reason: format!("{func}() takes {n} argument(s) (in '{}')", print_expr(whole)),
                    },
                ))
            }
        };
        match func.as_str() {
            "der" => {
                arity(1)?;
                match self.lower(&call.args[0], scope, pos)? {
                    FExpr::Var(k) => Ok(FExpr::Der(k)),
                    FExpr::Const(_) => Ok(FExpr::Const(0.0)),
                    _ => Err(unsupported("der() of an expression (write der() of a variable) is".into())),
                }
            }
            "initial" => {
                arity(0)?;
                Ok(FExpr::Initial)
            }
            "terminal" => {
                arity(0)?;
                Ok(FExpr::Const(0.0))
            }
            "noEvent" => {
                arity(1)?;
                self.lower(&call.args[0], scope, pos)
            }
            "smooth" => {
                arity(2)?;
                self.lower(&call.args[1], scope, pos)
            }
            "homotopy" => {
                let actual = call
                    .named
                    .iter()
                    .find(|(n, _)| n == "actual")
                    .map(|(_, e)| e)
                    .or(call.args.first())
                    .ok_or_else(|| unsupported("homotopy() without 'actual' is".into()))?;
                self.lower(actual, scope, pos)
            }
            "semiLinear" => {
                arity(3)?;
                let x = self.lower(&call.args[0], scope, pos)?;
                let a = self.lower(&call.args[1], scope, pos)?;
                let b = self.lower(&call.args[2], scope, pos)?;
                Ok(FExpr::If(
                    vec![(
                        FExpr::Bin(Op::Ge, Box::new(x.clone()), Box::new(FExpr::Const(0.0))),
                        FExpr::Bin(Op::Mul, Box::new(a), Box::new(x.clone())),
                    )],
                    Box::new(FExpr::Bin(Op::Mul, Box::new(b), Box::new(x))),
                ))
            }
            // the left limit of a continuous variable: at an event the value just before it,
            // otherwise the value itself
            "pre" => {
                arity(1)?;
                match self.lower(&call.args[0], scope, pos)? {
                    v @ FExpr::Var(_) => Ok(v),
                    _ => Err(unsupported("pre() of an expression (write pre() of a variable) is".into())),
                }
            }
            "edge" | "change" | "sample" | "reinit" | "delay" | "spatialDistribution" | "cardinality" => {
                Err(unsupported(format!("{func}() (events and discrete variables) is")))
            }
            _ => {
                let Some((f, n)) = Builtin::named(&func) else {
                    return Err(unsupported(format!("calling the function '{func}' is")));
                };
                arity(n)?;
                let mut args = Vec::with_capacity(n);
                for a in &call.args {
                    args.push(self.lower(a, scope, pos)?);
                }
                let out = FExpr::Call(f, args);
                Ok(match out.constant_value() {
                    Some(v) if v.is_finite() => FExpr::Const(v),
                    _ => out,
                })
            }
        }
    }

    /// Phase 2: attributes, bindings, equations and connection sets.
    fn finish(mut self, class: String, def: &ClassDef) -> Result<Flat, CompileError> {
        let mut flat = Flat {
            class,
            experiment: def.experiment().map_err(|e| {
                CompileError::at(
                    def.pos,
                    "experiment",
                    Problem::NotEvaluable {
                        reason: format!("the experiment annotation: {e}"),
                    },
                )
            })?,
            ..Flat::default()
        };
        // every parameter, for the listing (and so that an unused one with no value is named)
        for name in self.param_order.clone() {
            let pos = self.params[&name].pos;
            let v = self.param_value(&name, pos)?;
            let unit = self.params[&name].unit.clone();
            flat.parameters.push((name, v, unit));
        }
        for (id, m) in std::mem::take(&mut self.attributes) {
            let name = self.vars[id].name.clone();
            let num = |this: &mut Self, key: &str| -> Result<Option<f64>, CompileError> {
                let Some((e, scope, p)) = m.subs.get(key).and_then(|s| s.value.clone()) else {
                    return Ok(None);
                };
                if key == "stateSelect" {
                    if let Expr::Ref(r) = &e {
                        if let Some(v) = enum_literal("StateSelect", r) {
                            return Ok(Some(v));
                        }
                    }
                }
                let v = this.lower(&e, &scope, p)?.constant_value().ok_or_else(|| {
                    CompileError::at(
                        p,
                        format!("{name}.{key}"),
                        Problem::NotEvaluable {
                            reason: format!("the attribute {key} = {} must be a parameter expression", print_expr(&e)),
                        },
                    )
                })?;
                Ok(Some(v))
            };
            let start = num(&mut self, "start")?;
            let fixed = num(&mut self, "fixed")?.map(|v| v != 0.0);
            let nominal = num(&mut self, "nominal")?;
            let min = num(&mut self, "min")?;
            let max = num(&mut self, "max")?;
            let ss = num(&mut self, "stateSelect")?;
            let v = &mut self.vars[id];
            v.start = start;
            v.fixed = fixed;
            v.nominal = nominal;
            v.min = min;
            v.max = max;
            if let Some(s) = ss {
                v.state_select = s as u8;
            }
        }
        for (id, e, scope, pos) in std::mem::take(&mut self.bindings) {
            let pos = match self.anchors.get(&scope.instance) {
                Some(&at) if self.index.is_library(&scope.class) => at,
                _ => pos,
            };
            let rhs = self.lower(&e, &scope, pos)?;
            let name = self.vars[id].name.clone();
            flat.equations.push(FlatEq {
                residual: FExpr::minus(FExpr::Var(id), rhs),
                text: format!("{name} = {}", print_expr(&e)),
                pos,
                instance: scope.instance,
            });
        }
        let mut connects = Vec::new();
        for p in std::mem::take(&mut self.pending) {
            let mut out = Vec::new();
            let (n_connects, n_asserts, n_whens) = (connects.len(), flat.asserts.len(), self.whens.len());
            let lowered = self.equation(p.eq, &p.scope, &mut out, &mut connects, &mut flat.asserts);
            if self.index.is_library(&p.scope.class) {
                // written in the library: reported at the place in the file it comes from
                lowered.map_err(|e| self.anchored(e, &p.scope.instance))?;
                if let Some(&at) = self.anchors.get(&p.scope.instance) {
                    out.iter_mut().for_each(|e| e.pos = at);
                    connects[n_connects..].iter_mut().for_each(|c| c.4 = at);
                    flat.asserts[n_asserts..].iter_mut().for_each(|a| a.pos = at);
                    self.whens[n_whens..].iter_mut().for_each(|w| w.pos = at);
                }
            } else {
                lowered?;
            }
            if p.initial {
                flat.initial.extend(out);
            } else {
                flat.equations.extend(out);
            }
        }
        self.connection_sets(&connects, &mut flat.equations)?;
        for v in &self.vars {
            if v.fixed == Some(true) {
                if let Some(s) = v.start {
                    let id = self.var_ids[&v.name];
                    flat.initial.push(FlatEq {
                        residual: FExpr::minus(FExpr::Var(id), FExpr::Const(s)),
                        text: format!("{} = {s} (start, fixed = true)", v.name),
                        pos: v.pos,
                        instance: parent(&v.name).to_string(),
                    });
                }
            }
        }
        flat.vars = self.vars;
        flat.notes = self.notes;
        flat.whens = self.whens;
        Ok(flat)
    }

    fn equation(
        &mut self,
        eq: &Equation,
        scope: &Scope,
        out: &mut Vec<FlatEq>,
        connects: &mut Vec<(String, bool, String, bool, Pos)>,
        asserts: &mut Vec<FlatAssert>,
    ) -> Result<(), CompileError> {
        let unsupported = |what: &str| {
            CompileError::at(
                eq.pos,
                scope.instance.clone(),
                Problem::Unsupported {
                    construct: what.to_string(),
                },
            )
        };
        match &eq.kind {
            EquationKind::Comment(_) => {}
            EquationKind::Eq { lhs, rhs } => {
                let l = self.lower(lhs, scope, eq.pos)?;
                let r = self.lower(rhs, scope, eq.pos)?;
                out.push(FlatEq {
                    residual: FExpr::minus(l, r),
                    text: format!("{} = {}", print_expr(lhs), print_expr(rhs)),
                    pos: eq.pos,
                    instance: scope.instance.clone(),
                });
            }
            EquationKind::Connect(a, b) => {
                let (Some(an), Some(bn)) = (a.as_name(), b.as_name()) else {
                    return Err(unsupported("connect() of array elements is"));
                };
                let fa = join(&scope.instance, &an);
                let fb = join(&scope.instance, &bn);
                let off = |p: &str| self.disabled.iter().any(|d| p == d || p.starts_with(&format!("{d}.")));
                if off(&fa) || off(&fb) {
                    return Ok(());
                }
                for (full, written) in [(&fa, &an), (&fb, &bn)] {
                    if !self.connectors.contains(full) {
                        return Err(CompileError::at(
                            eq.pos,
                            format!("connect({an}, {bn})"),
                            Problem::BadConnect {
                                reason: if self.instances.contains(full) || self.var_ids.contains_key(full) {
                                    format!("'{written}' is not a connector")
                                } else {
                                    format!("there is no connector '{written}'")
                                },
                            },
                        ));
                    }
                }
                connects.push((fa, an.contains('.'), fb, bn.contains('.'), eq.pos));
            }
            EquationKind::If { branches, otherwise } => {
                // a parameter condition keeps one branch
                let mut lowered = Vec::new();
                for (c, body) in branches {
                    let c = self.lower(c, scope, eq.pos)?;
                    match c.constant_value() {
                        Some(v) if v != 0.0 && lowered.is_empty() => {
                            for e in body {
                                self.equation(e, scope, out, connects, asserts)?;
                            }
                            return Ok(());
                        }
                        Some(_) => {}
                        None => lowered.push((c, body)),
                    }
                }
                if lowered.is_empty() {
                    for e in otherwise {
                        self.equation(e, scope, out, connects, asserts)?;
                    }
                    return Ok(());
                }
                // a condition that changes: every branch the same number of equations, one
                // residual per position: if c₁ then r₁ₖ elseif … else rₑₖ
                let mut bodies = Vec::new();
                for (_, body) in &lowered {
                    let mut eqs = Vec::new();
                    let n_connects = connects.len();
                    for e in *body {
                        self.equation(e, scope, &mut eqs, connects, asserts)?;
                    }
                    if connects.len() != n_connects {
                        return Err(unsupported("connect() inside an if-equation whose condition is not a parameter is"));
                    }
                    bodies.push(eqs);
                }
                let mut other = Vec::new();
                for e in otherwise {
                    self.equation(e, scope, &mut other, connects, asserts)?;
                }
                let mut counts: Vec<usize> = bodies.iter().map(Vec::len).collect();
                counts.push(other.len());
                if counts.iter().any(|&c| c != counts[0]) {
                    return Err(CompileError::at(eq.pos, scope.instance.clone(), Problem::UnbalancedIf { counts }));
                }
                for k in 0..counts[0] {
                    let branches = lowered
                        .iter()
                        .zip(&bodies)
                        .map(|((c, _), b)| (c.clone(), b[k].residual.clone()))
                        .collect();
                    out.push(FlatEq {
                        residual: FExpr::If(branches, Box::new(other[k].residual.clone())),
                        text: format!("if-equation, equation {} of each branch ({})", k + 1, other[k].text),
                        pos: eq.pos,
                        instance: scope.instance.clone(),
                    });
                }
            }
            EquationKind::For { .. } => return Err(unsupported("for-equations are")),
            EquationKind::When { branches } => {
                if branches.len() > 1 {
                    return Err(unsupported("elsewhen is"));
                }
                let Some((cond, body)) = branches.first() else {
                    return Ok(());
                };
                let condition = self.lower(cond, scope, eq.pos)?;
                let mut reinits = Vec::new();
                for e in body {
                    match &e.kind {
                        EquationKind::Comment(_) => {}
                        EquationKind::Call(call) if call.func.to_string() == "reinit" && call.args.len() == 2 => {
                            let target = self.lower(&call.args[0], scope, e.pos)?;
                            let FExpr::Var(v) = target else {
                                return Err(CompileError::at(
                                    e.pos,
                                    scope.instance.clone(),
                                    Problem::NotEvaluable {
                                        reason: format!("reinit() needs a variable, not '{}'", print_expr(&call.args[0])),
                                    },
                                ));
                            };
                            let value = self.lower(&call.args[1], scope, e.pos)?;
                            reinits.push((v, value));
                        }
                        EquationKind::Call(call) if call.func.to_string() == "assert" => {
                            self.equation(e, scope, out, connects, asserts)?;
                        }
                        _ => {
                            return Err(CompileError::at(
                                e.pos,
                                scope.instance.clone(),
                                Problem::Unsupported {
                                    construct: "equations of discrete variables inside when (only reinit and assert) are".into(),
                                },
                            ))
                        }
                    }
                }
                self.whens.push(FlatWhen {
                    condition,
                    reinits,
                    text: format!("when {}", print_expr(cond)),
                    instance: scope.instance.clone(),
                    pos: eq.pos,
                });
            }
            EquationKind::Call(call) => match call.func.to_string().as_str() {
                "assert" => {
                    let cond = call.args.first().ok_or_else(|| unsupported("assert() without a condition is"))?;
                    let message = match call.args.get(1) {
                        Some(Expr::String(s)) => s.value(),
                        Some(other) => print_expr(other),
                        None => String::new(),
                    };
                    let condition = self.lower(cond, scope, eq.pos)?;
                    if condition.constant_value() == Some(0.0) {
                        return Err(CompileError::at(
                            eq.pos,
                            scope.instance.clone(),
                            Problem::Simulation {
                                time: f64::NAN,
                                reason: format!("assert fails for the parameters: {message}"),
                            },
                        ));
                    }
                    asserts.push(FlatAssert {
                        condition,
                        message,
                        instance: scope.instance.clone(),
                        pos: eq.pos,
                    });
                }
                other => return Err(unsupported(&format!("the equation {other}(…) is"))),
            },
        }
        Ok(())
    }

    /// The scalar leaves of connector `path` (relative names; `""` for a scalar connector).
    fn leaves(&self, path: &str) -> Vec<(String, usize)> {
        if let Some(&id) = self.var_ids.get(path) {
            return vec![(String::new(), id)];
        }
        let start = format!("{path}.");
        self.var_ids
            .range(start.clone()..)
            .take_while(|(k, _)| k.starts_with(&start))
            .map(|(k, &id)| (k[start.len()..].to_string(), id))
            .collect()
    }

    /// Connection sets (MLS §9.2) → equations.
    fn connection_sets(&self, connects: &[(String, bool, String, bool, Pos)], out: &mut Vec<FlatEq>) -> Result<(), CompileError> {
        // union-find over nodes: potentials by variable, flows by (variable, inside?)
        let n = self.vars.len();
        let mut uf: Vec<usize> = (0..3 * n).collect();
        fn find(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        let node = |id: usize, flow: bool, inside: bool| {
            if !flow {
                id
            } else if inside {
                n + id
            } else {
                2 * n + id
            }
        };
        let mut touched = HashSet::new();
        let mut first_pos = HashMap::new();
        for (a, a_in, b, b_in, pos) in connects {
            let la = self.leaves(a);
            let lb = self.leaves(b);
            let names = |l: &[(String, usize)]| l.iter().map(|(s, _)| s.clone()).collect::<Vec<_>>();
            if names(&la) != names(&lb) {
                return Err(CompileError::at(
                    *pos,
                    format!("connect({a}, {b})"),
                    Problem::BadConnect {
                        reason: format!(
                            "the connectors have different variables ({} has {}; {} has {})",
                            a,
                            names(&la).join(", "),
                            b,
                            names(&lb).join(", ")
                        ),
                    },
                ));
            }
            for ((_, ia), (_, ib)) in la.iter().zip(&lb) {
                let fa = self.vars[*ia].flow;
                if fa != self.vars[*ib].flow {
                    return Err(CompileError::at(
                        *pos,
                        format!("connect({a}, {b})"),
                        Problem::BadConnect {
                            reason: format!("{} is a flow and {} is not", self.vars[*ia].name, self.vars[*ib].name),
                        },
                    ));
                }
                let x = node(*ia, fa, *a_in);
                let y = node(*ib, fa, *b_in);
                touched.insert(x);
                touched.insert(y);
                first_pos.entry(x).or_insert(*pos);
                let (rx, ry) = (find(&mut uf, x), find(&mut uf, y));
                if rx != ry {
                    uf[rx] = ry;
                }
            }
        }
        let mut sets: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        let mut nodes: Vec<usize> = touched.iter().copied().collect();
        nodes.sort_unstable();
        for x in nodes {
            let r = find(&mut uf, x);
            sets.entry(r).or_default().push(x);
        }
        for members in sets.values() {
            let pos = first_pos.get(&members[0]).copied().unwrap_or_default();
            let var_of = |x: usize| x % n.max(1);
            let names: Vec<String> = members.iter().map(|&x| self.vars[var_of(x)].name.clone()).collect();
            if members[0] < n {
                for &x in &members[1..] {
                    out.push(FlatEq {
                        residual: FExpr::minus(FExpr::Var(members[0]), FExpr::Var(x)),
                        text: format!("{} = {} (connection set)", names[0], self.vars[x].name),
                        pos,
                        instance: String::new(),
                    });
                }
            } else {
                // Σ inside − Σ outside = 0
                let mut sum: Option<FExpr> = None;
                for &x in members {
                    let id = var_of(x);
                    let term = FExpr::Var(id);
                    let inside = x < 2 * n;
                    sum = Some(match (sum, inside) {
                        (None, true) => term,
                        (None, false) => FExpr::Neg(Box::new(term)),
                        (Some(s), true) => FExpr::Bin(Op::Add, Box::new(s), Box::new(term)),
                        (Some(s), false) => FExpr::Bin(Op::Sub, Box::new(s), Box::new(term)),
                    });
                }
                if let Some(s) = sum {
                    out.push(FlatEq {
                        residual: s,
                        text: format!("flows of a connection set sum to zero: {}", names.join(", ")),
                        pos,
                        instance: String::new(),
                    });
                }
            }
        }
        // a flow whose connector nothing connects from outside: flow = 0
        for (id, v) in self.vars.iter().enumerate() {
            if v.flow && !touched.contains(&node(id, true, true)) {
                out.push(FlatEq {
                    residual: FExpr::Var(id),
                    text: format!("{} = 0 (an unconnected flow)", v.name),
                    pos: v.pos,
                    instance: parent(&v.name).to_string(),
                });
            }
        }
        Ok(())
    }
}

/// "arrays are" in expression `e` → "arrays (in 'e') are": the construct, where, then its verb.
fn in_context(what: &str, e: &str) -> String {
    for verb in [" are", " is"] {
        if let Some(subject) = what.strip_suffix(verb) {
            return format!("{subject} (in '{e}'){verb}");
        }
    }
    format!("{what} (in '{e}')")
}

/// The ordinal of an enumeration literal written as `Type.literal`.
fn enum_literal(ty: &str, r: &ComponentRef) -> Option<f64> {
    let name = r.as_name()?;
    let (t, lit) = name.rsplit_once('.')?;
    if ty == "StateSelect" && t == "StateSelect" {
        return STATE_SELECT.iter().position(|l| *l == lit).map(|i| (i + 1) as f64);
    }
    None
}

/// The attributes a scalar declaration may modify (MLS §4.8): any other name is refused.
fn check_attributes(m: &Mod, name: &str, pos: Pos, class: &str) -> Result<(), CompileError> {
    const ATTRS: [&str; 9] = [
        "start",
        "fixed",
        "min",
        "max",
        "unit",
        "displayUnit",
        "quantity",
        "nominal",
        "stateSelect",
    ];
    match m.subs.keys().find(|k| !ATTRS.contains(&k.as_str())) {
        Some(k) => Err(CompileError::at(
            pos,
            name,
            Problem::UnknownModifier {
                name: k.clone(),
                class: class.into(),
            },
        )),
        None => Ok(()),
    }
}

fn string_attr(m: &Mod, key: &str) -> String {
    match m.subs.get(key).and_then(|s| s.value.as_ref()) {
        Some((Expr::String(s), _, _)) => s.value(),
        _ => String::new(),
    }
}

/// The values of an extends modification name elements of the instance `prefix`.
fn rescope(m: &mut Mod, prefix: &str) {
    if let Some((_, scope, _)) = &mut m.value {
        if scope.instance.is_empty() {
            scope.instance = prefix.to_string();
        }
    }
    for s in m.subs.values_mut() {
        rescope(s, prefix);
    }
}
