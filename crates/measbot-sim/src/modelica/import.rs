//! Import: a Modelica model (AST) → a [`Network`] of measbot elements, the front end of the one
//! composer.
//!
//! [`import`] parses the text, picks the class (by default the file's last model), flattens
//! it (a subsystem `motor` with its own connectors becomes components `motor.resistor`, … and
//! its connectors disappear into the connection sets), evaluates every parameter declaration and
//! modifier (`R = 2*Rhalf`, `Modelica.Constants.pi`, `g_n` through imports), reads
//! `experiment(StopTime, Interval)` and the start values (`w(start = 1, fixed = true)`), and maps
//! every instance of a class of the table ([`super::msl`]) onto its measbot element. Every
//! problem is an [`ImportError`] with the file position, the component or port and what is wrong.
//!
//! Variables are addressed by MSL paths ([`ImportedModel::output`]): `arm.s`, `arm.v`,
//! `rotor.phi`, `rotor.w`, `motor.rotor.w`, `inductor.i`, `resistor.v`, `spring.f`,
//! `spring.s_rel`, `emf.i`, `emf.w`, `source.v`, `tacho.u`, `inertia.flange_b.phi`, …

use super::ast::*;
use super::eval::{builtin_constant, eval, EvalError};
use super::lookup::Experiment;
use super::msl::{self, ClassRole, MslClass};
use crate::compose::{Network, ProbeKind, System};
use crate::elements::{
    Block, Component, ConstantForce, CurrentSensor, Damper, Domain, Emf, Fixed, Ground, IdealGear, IdealGearR2T, Inductor, Inertia, Mass,
    MotionSensor, PortKind, Resistor, RigidConnection, SignalForce, Source, Spring, SpringLaw, StepSignal,
};
use crate::error::SimError;
use crate::scenario::Channel;
use crate::solve::{self, Method, Tolerances};
use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};
use std::fmt;

/// A problem with a Modelica model: where (line and column, 1-based; 0 when unknown), which
/// component or port, and what is wrong.
///
/// Displayed as `line 12, column 5: motor.resistor: unknown parameter 'Rx' of Modelica…Resistor (its parameters: R, T_ref, alpha)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImportError {
    /// Line (1-based; 0 when the problem has no position).
    pub line: usize,
    /// Column (1-based; 0 when the problem has no position).
    pub column: usize,
    /// The component, port, parameter or class concerned (`motor.resistor.R`, `connect(a, b)`).
    pub element: String,
    /// What is wrong.
    pub problem: String,
}

impl ImportError {
    fn at(pos: Pos, element: impl Into<String>, problem: impl Into<String>) -> Self {
        ImportError {
            line: pos.line,
            column: pos.column,
            element: element.into(),
            problem: problem.into(),
        }
    }
}

impl ImportError {
    /// Whether the importer refused the model for what it does not map onto measbot's
    /// elements — equations other than `connect`, `extends`, a class outside its table, a
    /// conditional component, an algebraic loop — rather than for an error in the model: the
    /// equation compiler ([`crate::compile`]) takes such a model.
    pub fn is_outside_the_importer(&self) -> bool {
        [
            "only connect equations",
            "extends is not simulated",
            "unknown class",
            "conditional component",
            "algebraic loop",
            "is not simulated",
            "is not supported yet",
            "only with its default",
            // a flange or node without inertia: a DAE the compiler's index reduction solves
            // (a free damper end carries no torque), as a Modelica tool does
            "massless node",
        ]
        .iter()
        .any(|p| self.problem.contains(p))
    }
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        super::error::write_located(f, self.line, self.column, &self.element, &self.problem)
    }
}

impl std::error::Error for ImportError {}

/// One instance of a table class in the flattened model.
#[derive(Clone, Debug)]
pub struct ImportedComponent {
    /// Flattened name (`motor.resistor`).
    pub name: String,
    /// The table class.
    pub class: &'static MslClass,
    /// Every scalar parameter of the class with its value (set or default), in the table's order.
    pub params: Vec<(&'static str, f64)>,
    /// Every array parameter (`TransferFunction.b`, `.a`) with its value.
    pub arrays: Vec<(&'static str, Vec<f64>)>,
    /// Where it is declared.
    pub pos: Pos,
}

/// A tachometer (`Measbot.Tachometer`): a sensor, a probe on the shaft it is connected to.
#[derive(Clone, Debug)]
pub struct Sensor {
    /// Flattened name (`tacho`).
    pub name: String,
    /// The network port it measures (`motor.flange_b`).
    pub port: String,
    /// Gradient k [V·s/rad], ripple r [1], cycles per revolution n.
    pub k: f64,
    /// Peak-to-peak ripple r as a fraction.
    pub r: f64,
    /// Ripple cycles per revolution n.
    pub n: f64,
}

/// A flattened, mapped model: the network (what the composer composes), the table instances it
/// came from, the experiment, the start values and the sensors.
#[derive(Clone, Debug)]
pub struct ImportedModel {
    /// Full path of the imported class (`Measbot.RobotCurrentStep`).
    pub class: String,
    /// The network of measbot elements (component names are the flattened instance names).
    pub network: Network,
    /// The table instances, in declaration order (flattened).
    pub components: Vec<ImportedComponent>,
    /// Tachometers.
    pub sensors: Vec<Sensor>,
    /// `experiment(…)` of the class, if any.
    pub experiment: Option<Experiment>,
    /// Start values (`inertia.w(start = 2)`) by MSL variable path (`inertia.w`).
    pub starts: Vec<(String, f64)>,
    /// What the import ignored or assumed (a parameter left at MSL's start value, a variable
    /// declaration that is not simulated).
    pub notes: Vec<String>,
    /// The position of each flange rigidly attached to a `Fixed(s0 ≠ 0)` (flattened port
    /// name → s0, through gears scaled by their ratios); measbot measures positions from the
    /// frames, these are added to what is reported.
    pub position_offsets: HashMap<String, f64>,
    /// Each linear spring's constant force part c·(s_rel0 + s_a0 − s_b0) (only the nonzero ones).
    pub rest_forces: HashMap<String, f64>,
    /// A subsystem's own connectors (`controller.u`, `motor.flange`) → the component port
    /// their connection set resolves to (`controller.pi.y`, `motor.emf.flange`): the port
    /// whose potential variables (a signal's value, a flange's angle or position and speed)
    /// are the connector's.
    pub connector_ports: HashMap<String, String>,
}

/// A variable of the model as a linear combination Σ c_k·probe_k of composer probes.
#[derive(Clone, Debug)]
pub struct Output {
    /// Its MSL path (`arm.s`).
    pub name: String,
    /// SI unit.
    pub unit: &'static str,
    /// (probe, coefficient) terms.
    pub terms: Vec<(ProbeKind, f64)>,
    /// A constant added to the sum (a spring's −c·s_rel0).
    pub offset: f64,
}

/// The samples of a simulated imported model.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// Sample times [s].
    pub times: Vec<f64>,
    /// The requested outputs, in order.
    pub channels: Vec<Channel>,
}

/// Settings of a simulation of an imported model.
#[derive(Clone, Copy, Debug)]
pub struct SimSettings {
    /// Horizon [s].
    pub t_end: f64,
    /// Sample step [s].
    pub dt: f64,
    /// Integration method.
    pub method: Method,
    /// Tolerances of the adaptive solvers.
    pub tolerances: Tolerances,
}

/// Parses `source` and imports class `class` (a full dotted path; by default the file's last
/// model), see the [module documentation](self).
pub fn import(source: &str, class: Option<&str>) -> Result<ImportedModel, ImportError> {
    import_with(source, class, &[])
}

/// [`import`] with parameter overrides by flattened path: `("motor.resistor.R", 2.5)` sets a
/// component's parameter, `("Rhalf", 0.8)` or `("motor.Rhalf", 0.8)` a model's parameter
/// declaration (the value replaces its binding and any modifier). An override that names
/// nothing is an error.
pub fn import_with(source: &str, class: Option<&str>, sets: &[(String, f64)]) -> Result<ImportedModel, ImportError> {
    let file = super::parse(source).map_err(|e| ImportError {
        line: e.line,
        column: e.column,
        element: String::new(),
        problem: format!("syntax error: expected {}, found {}", e.expected, e.found),
    })?;
    import_file(&file, class, sets)
}

/// [`import_with`] of a parsed file (the workbench edits the tree and imports it on every
/// change, without printing and parsing it again).
pub fn import_file(file: &StoredDefinition, class: Option<&str>, sets: &[(String, f64)]) -> Result<ImportedModel, ImportError> {
    let (path, def) = match class {
        Some(name) => {
            let def = file.find_class(name).ok_or_else(|| {
                let models: Vec<String> = file
                    .all_classes()
                    .into_iter()
                    .filter(|(_, c)| c.kind == ClassKind::Model)
                    .map(|(p, _)| p)
                    .collect();
                ImportError::at(
                    Pos::default(),
                    name,
                    format!("no such class in the file (its models: {})", models.join(", ")),
                )
            })?;
            let full = file
                .all_classes()
                .into_iter()
                .find(|(_, c)| std::ptr::eq(*c, def))
                .map(|(p, _)| p)
                .unwrap_or_else(|| name.to_string());
            (full, def)
        }
        None => file
            .last_model()
            .ok_or_else(|| ImportError::at(Pos::default(), "", "the file has no model to simulate"))?,
    };
    let mut flat = Flattener {
        file,
        sets: sets.iter().map(|(k, v)| (k.clone(), (*v, false))).collect(),
        components: Vec::new(),
        connectors: HashMap::new(),
        connections: Vec::new(),
        starts: Vec::new(),
        notes: Vec::new(),
        tachometers: Vec::new(),
        leaf_kinds: HashMap::new(),
        nested: BTreeMap::new(),
    };
    flat.instantiate(def, &path, "", &BTreeMap::new(), 0)?;
    if let Some((k, (_, _, pos))) = flat.nested.iter().find(|(_, (_, used, _))| !used) {
        return Err(ImportError::at(
            *pos,
            k.as_str(),
            "the modifier names no parameter of the subsystem's components (write instance(component(parameter = value)))",
        ));
    }
    if let Some((k, _)) = flat.sets.iter().find(|(_, (_, used))| !used) {
        return Err(ImportError::at(
            def.pos,
            k.as_str(),
            "--set names no parameter of the model (write component.parameter, e.g. motor.resistor.R, or a declared parameter)",
        ));
    }
    let experiment = def
        .experiment()
        .map_err(|e| ImportError::at(def.pos, "experiment", e.to_string()))?;
    flat.finish(path, experiment, def.pos)
}

/// What a type name in a class resolves to.
#[derive(Clone, Debug)]
pub enum Resolved<'a> {
    /// A class of the table ([`super::msl`]).
    Table(&'static MslClass),
    /// A class of the file (a subsystem), with its full path as found.
    Local(String, &'a ClassDef),
    /// A scalar type (`Real`, `Modelica.Units.SI.Resistance`, a short type of the file).
    Scalar,
}

/// The class the type name `name` written in class `context` (a full path) denotes, by
/// Modelica's lookup: imports, then the enclosing classes from the innermost, then the top
/// level; `None` when it denotes nothing measbot knows.
pub fn resolve_type<'a>(file: &'a StoredDefinition, context: &str, name: &str) -> Option<Resolved<'a>> {
    for c in candidates(file, context, name) {
        if let Some(t) = msl::lookup(&c) {
            return Some(Resolved::Table(t));
        }
        if scalar_type(&c) {
            return Some(Resolved::Scalar);
        }
        if let Some(def) = file.find_class(&c) {
            if matches!(def.kind, ClassKind::Type) || matches!(def.body, ClassBody::Short(_) | ClassBody::Enumeration(_)) {
                return Some(Resolved::Scalar);
            }
            return Some(Resolved::Local(c, def));
        }
    }
    None
}

struct Flattener<'a> {
    file: &'a StoredDefinition,
    sets: BTreeMap<String, (f64, bool)>,
    components: Vec<ImportedComponent>,
    /// Pseudo connectors (a subsystem's own ports, a sensor's flange): full name → kind, position.
    connectors: HashMap<String, (PortKind, Pos)>,
    /// (a, b, position) with flattened names of MSL ports.
    connections: Vec<(String, String, Pos)>,
    starts: Vec<(String, f64)>,
    notes: Vec<String>,
    tachometers: Vec<(String, f64, f64, f64)>,
    /// Leaf port (flattened MSL name) → kind.
    leaf_kinds: HashMap<String, PortKind>,
    /// Modifiers reaching into a subsystem (`motor(resistor(R = 2))`) by flattened path
    /// (`motor.resistor.R`): value, whether a declaration took it, where it is written.
    nested: BTreeMap<String, (f64, bool, Pos)>,
}

/// The leaves `path.to.parameter = value` of the modification arguments `args` of instance
/// `prefix`, or (element, problem) for an argument without a value.
fn collect_leaves<'e>(prefix: &str, args: &'e [Arg], out: &mut Vec<(String, &'e Expr)>) -> Result<(), (String, String)> {
    for a in args {
        let key = format!("{prefix}.{}", a.name);
        match (&a.value, &a.modification) {
            (Some(v), None) => out.push((key, v)),
            (None, Some(m)) => collect_leaves(&key, &m.args, out)?,
            (Some(_), Some(_)) => {
                return Err((
                    key,
                    "a modification with both a value and nested modifiers is not read: write the value of each parameter".into(),
                ))
            }
            (None, None) => return Err((key, "the modifier has no value (write name = value)".into())),
        }
    }
    Ok(())
}

/// The deepest nesting of subsystems that is flattened.
const MAX_INSTANCE_DEPTH: usize = 32;

fn scalar_type(path: &str) -> bool {
    matches!(path, "Real" | "Integer" | "Boolean" | "String" | "StateSelect")
        || path.starts_with("Modelica.Units.SI.")
        || path.starts_with("Modelica.SIunits.")
        || path.starts_with("Modelica.Units.NonSI.")
        || path.starts_with("Modelica.Blocks.Interfaces.Real")
}

/// The imports visible in class `path` (its own and its enclosing classes'), innermost first.
fn imports_of<'a>(file: &'a StoredDefinition, path: &str) -> Vec<&'a Import> {
    let parts: Vec<&str> = path.split('.').collect();
    let mut out = Vec::new();
    for k in (1..=parts.len()).rev() {
        if let Some(c) = file.find_class(&parts[..k].join(".")) {
            out.extend(c.imports());
        }
    }
    out
}

/// Full-path candidates for the dotted name `name` seen from class `context`.
fn candidates(file: &StoredDefinition, context: &str, name: &str) -> Vec<String> {
    let (first, rest) = name.split_once('.').map_or((name, None), |(a, b)| (a, Some(b)));
    let join = |base: String| match rest {
        Some(r) => format!("{base}.{r}"),
        None => base,
    };
    let mut out = Vec::new();
    for i in imports_of(file, context) {
        match &i.kind {
            ImportKind::Qualified(p) if p.last() == first => out.push(join(p.to_string())),
            ImportKind::Renamed { alias, path } if alias == first => out.push(join(path.to_string())),
            ImportKind::Multiple { package, names } if names.iter().any(|n| n == first) => out.push(join(format!("{package}.{first}"))),
            ImportKind::Unqualified(p) => out.push(format!("{p}.{name}")),
            _ => {}
        }
    }
    let parts: Vec<&str> = context.split('.').collect();
    for k in (1..=parts.len()).rev() {
        out.push(format!("{}.{name}", parts[..k].join(".")));
    }
    out.push(name.to_string());
    out
}

impl<'a> Flattener<'a> {
    fn resolve(&self, context: &str, name: &str) -> Option<Resolved<'a>> {
        resolve_type(self.file, context, name)
    }

    /// Flattens class `def` (full path `path`) as instance `prefix` (`""` at the top, else
    /// ending in '.'), its parameter declarations overridden by `overrides`.
    fn instantiate(
        &mut self,
        def: &'a ClassDef,
        path: &str,
        prefix: &str,
        overrides: &BTreeMap<String, f64>,
        depth: usize,
    ) -> Result<(), ImportError> {
        if depth > MAX_INSTANCE_DEPTH {
            return Err(ImportError::at(
                def.pos,
                path,
                format!("subsystems nested deeper than {MAX_INSTANCE_DEPTH} (a class containing itself?)"),
            ));
        }
        for e in def.extends() {
            let base = e.base.to_string();
            if !base.starts_with("Modelica.Icons.") {
                return Err(ImportError::at(
                    e.pos,
                    format!("{prefix}extends {base}"),
                    "extends is not simulated by measbot (only Modelica.Icons.*): declare the components in the model",
                ));
            }
        }
        // the parameter scope of this instance
        let mut scope = Scope {
            file: self.file,
            context: path.to_string(),
            defs: BTreeMap::new(),
            fixed: BTreeMap::new(),
            cache: RefCell::new(BTreeMap::new()),
            stack: RefCell::new(Vec::new()),
        };
        let comps = def.components();
        for c in &comps {
            if c.decl.condition.is_some() {
                return Err(ImportError::at(
                    c.decl.pos,
                    format!("{prefix}{}", c.name()),
                    "a conditional component ('… if condition') is not mapped onto measbot's elements (the equation compiler takes it)",
                ));
            }
            let scalar = matches!(self.resolve(path, &c.type_path().to_string()), Some(Resolved::Scalar));
            if !scalar {
                continue;
            }
            let is_param = matches!(c.clause.variability, Variability::Parameter | Variability::Constant);
            if !is_param {
                self.notes.push(format!(
                    "{prefix}{}: a variable declaration, not simulated (use --output with MSL paths such as inertia.w)",
                    c.name()
                ));
                continue;
            }
            let full = format!("{prefix}{}", c.name());
            if let Some((v, used)) = self.sets.get_mut(&full) {
                *used = true;
                scope.fixed.insert(c.name().to_string(), *v);
            } else if let Some((v, used, _)) = self.nested.get_mut(&full) {
                *used = true;
                scope.fixed.insert(c.name().to_string(), *v);
            } else if let Some(v) = overrides.get(c.name()) {
                scope.fixed.insert(c.name().to_string(), *v);
            } else if let Some(b) = c.binding() {
                scope.defs.insert(c.name().to_string(), (b, c.decl.pos));
            } else if let Some(start) = c.modifier("start") {
                scope.defs.insert(c.name().to_string(), (start, c.decl.pos));
            }
        }
        for name in overrides.keys() {
            if !comps.iter().any(|c| c.name() == name && c.is_parameter()) {
                return Err(ImportError::at(
                    def.pos,
                    format!("{prefix}{name}"),
                    format!("unknown parameter '{name}' of {path}"),
                ));
            }
        }
        // every parameter must evaluate
        for (name, (_, pos)) in &scope.defs {
            if let Err(e) = scope.value(name) {
                return Err(ImportError::at(
                    *pos,
                    format!("{prefix}{name}"),
                    format!("the value does not evaluate: {e}"),
                ));
            }
        }
        for c in &comps {
            let type_name = c.type_path().to_string();
            let name = format!("{prefix}{}", c.name());
            if !c.decl.dims.is_empty() || !c.clause.dims.is_empty() {
                if matches!(self.resolve(path, &type_name), Some(Resolved::Scalar)) {
                    continue;
                }
                return Err(ImportError::at(c.decl.pos, name, "arrays of components are not simulated"));
            }
            match self.resolve(path, &type_name) {
                Some(Resolved::Scalar) => {}
                Some(Resolved::Table(t)) => self.table_instance(t, &name, c, &scope)?,
                Some(Resolved::Local(sub_path, sub)) => {
                    if sub.kind == ClassKind::Connector || sub.kind == ClassKind::Package || sub.kind == ClassKind::Function {
                        return Err(ImportError::at(
                            c.decl.pos,
                            name,
                            format!(
                                "{sub_path} is a {} of the file; measbot simulates models built from the Modelica Standard Library classes it knows (connectors: Modelica.Mechanics.*.Interfaces.Flange_a/Flange_b, Modelica.Electrical.Analog.Interfaces.PositivePin/NegativePin)",
                                sub.kind.keyword()
                            ),
                        ));
                    }
                    let mut sub_overrides = BTreeMap::new();
                    if let Some(m) = c.modification() {
                        // `Rhalf = 0.8` sets the subsystem's parameter; `resistor(R = 2)` and
                        // `resistor.R = 2` reach into its components (an outer modification
                        // wins over the inner one, as in Modelica)
                        let mut leaves: Vec<(String, &Expr)> = Vec::new();
                        collect_leaves(&name, &m.args, &mut leaves).map_err(|(el, problem)| ImportError::at(c.decl.pos, el, problem))?;
                        for (key, v) in leaves {
                            let value = scope
                                .eval(v)
                                .map_err(|e| ImportError::at(c.decl.pos, &key, format!("the value does not evaluate: {e}")))?;
                            let rest = &key[name.len() + 1..];
                            if rest.contains('.') {
                                self.nested.entry(key).or_insert((value, false, c.decl.pos));
                            } else {
                                sub_overrides.insert(rest.to_string(), value);
                            }
                        }
                    }
                    self.instantiate(sub, &sub_path, &format!("{name}."), &sub_overrides, depth + 1)?;
                }
                None => {
                    return Err(ImportError::at(
                        c.decl.pos,
                        name,
                        format!("unknown class '{type_name}' (measbot knows {} and the models of the file)", {
                            let mut names: Vec<&str> = msl::CLASSES.iter().map(|c| c.short_name()).collect();
                            names.sort_unstable();
                            names.dedup();
                            names.join(", ")
                        }),
                    ))
                }
            }
        }
        for eq in def.equations() {
            match &eq.kind {
                EquationKind::Connect(a, b) => {
                    let ra = self.connector_ref(def, path, prefix, a, eq.pos)?;
                    let rb = self.connector_ref(def, path, prefix, b, eq.pos)?;
                    let (ka, kb) = (self.kind_of(&ra), self.kind_of(&rb));
                    if let (Some(ka), Some(kb)) = (ka, kb) {
                        if !ka.connects_to(kb) {
                            return Err(ImportError::at(
                                eq.pos,
                                format!("connect({ra}, {rb})"),
                                format!(
                                    "cross-domain connect: {ra} is a {} and {rb} a {} (an IdealGearR2T converts rotation to translation, a RotationalEMF current to torque)",
                                    ka.describe(),
                                    kb.describe()
                                ),
                            ));
                        }
                    }
                    self.connections.push((ra, rb, eq.pos));
                }
                EquationKind::Comment(_) => {}
                _ => {
                    return Err(ImportError::at(
                        eq.pos,
                        format!("{prefix}{}", path.rsplit('.').next().unwrap_or(path)),
                        "only connect equations are simulated in a model: write the physics as components (measbot's own elements are in package Measbot)",
                    ))
                }
            }
        }
        Ok(())
    }

    fn kind_of(&self, full: &str) -> Option<PortKind> {
        self.leaf_kinds
            .get(full)
            .copied()
            .or_else(|| self.connectors.get(full).map(|c| c.0))
    }

    /// The flattened name of a connect argument, checked against the declarations.
    fn connector_ref(&self, def: &ClassDef, path: &str, prefix: &str, r: &ComponentRef, pos: Pos) -> Result<String, ImportError> {
        let Some(name) = r.as_name() else {
            return Err(ImportError::at(
                pos,
                format!("{prefix}{r:?}"),
                "subscripted connectors are not simulated",
            ));
        };
        let full = format!("{prefix}{name}");
        let (head, _) = name.split_once('.').unwrap_or((&name, ""));
        let Some(c) = def.component(head) else {
            return Err(ImportError::at(pos, full, format!("'{head}' is not a component of {path}")));
        };
        if self.leaf_kinds.contains_key(&full) || self.connectors.contains_key(&full) {
            return Ok(full);
        }
        let ports: Vec<String> = match self.resolve(path, &c.type_path().to_string()) {
            Some(Resolved::Table(t)) => t.ports.iter().map(|p| p.0.to_string()).collect(),
            Some(Resolved::Local(..)) => {
                let inner = format!("{prefix}{head}.");
                let mut v: Vec<String> = self
                    .connectors
                    .keys()
                    .filter_map(|k| k.strip_prefix(&inner))
                    .filter(|k| !k.contains('.'))
                    .map(str::to_string)
                    .collect();
                v.sort();
                v
            }
            _ => Vec::new(),
        };
        Err(ImportError::at(
            pos,
            full,
            format!(
                "unknown port: '{head}' ({}) has {}",
                c.type_path(),
                if ports.is_empty() {
                    "no ports".to_string()
                } else {
                    format!("the ports {}", ports.join(", "))
                }
            ),
        ))
    }

    fn table_instance(
        &mut self,
        t: &'static MslClass,
        name: &str,
        c: &super::lookup::Component<'_>,
        scope: &Scope<'_>,
    ) -> Result<(), ImportError> {
        let pos = c.decl.pos;
        if let ClassRole::Connector(kind) = t.role {
            self.connectors.insert(name.to_string(), (kind, pos));
            return Ok(());
        }
        let mut values: BTreeMap<&'static str, f64> = BTreeMap::new();
        let mut arrays: BTreeMap<&'static str, Vec<f64>> = BTreeMap::new();
        if let Some(m) = c.modification() {
            for arg in &m.args {
                let arg_name = arg.name.to_string();
                let element = format!("{name}.{arg_name}");
                if let Some(spec) = t.param(&arg_name) {
                    let Some(v) = &arg.value else {
                        return Err(ImportError::at(pos, element, "the parameter has no value (write name = value)"));
                    };
                    if spec.array {
                        let items: Vec<&Expr> = match v {
                            Expr::Array(items) => items.iter().collect(),
                            other => vec![other],
                        };
                        let mut list = Vec::with_capacity(items.len());
                        for item in items {
                            list.push(
                                scope.eval(item).map_err(|e| {
                                    ImportError::at(pos, &element, format!("an element of the array does not evaluate: {e}"))
                                })?,
                            );
                        }
                        arrays.insert(spec.name, list);
                        continue;
                    }
                    let value = scope
                        .eval(v)
                        .map_err(|e| ImportError::at(pos, &element, format!("the value does not evaluate: {e}")))?;
                    values.insert(spec.name, value);
                } else if let Some(note) =
                    block_option(t.role, &arg_name, arg.value.as_ref(), scope).map_err(|problem| ImportError::at(pos, &element, problem))?
                {
                    // MSL options that leave measbot's equations as they are (initType, strict,
                    // homotopyType, zero start values); the others are refused by name above
                    if !note.is_empty() {
                        self.notes.push(format!("{element}: {note}"));
                    }
                } else if let Some((_, default)) = t.ignored.iter().find(|i| i.0 == arg_name) {
                    let ok = match &arg.value {
                        Some(Expr::Bool(b)) => (*b as u8 as f64) == *default,
                        Some(v) => scope.eval(v).map(|x| x == *default).unwrap_or(false),
                        None => false,
                    };
                    if !ok {
                        return Err(ImportError::at(
                            pos,
                            element,
                            "measbot simulates this class only with its default here (false)",
                        ));
                    }
                } else if let (Some(m), true) = (&arg.modification, is_variable(t.role, &arg_name)) {
                    if let Some(start) = m.value(&["start"]) {
                        let v = scope
                            .eval(start)
                            .map_err(|e| ImportError::at(pos, format!("{element}.start"), format!("the value does not evaluate: {e}")))?;
                        self.starts.push((element.clone(), v));
                    }
                } else {
                    return Err(ImportError::at(
                        pos,
                        element,
                        format!(
                            "unknown parameter '{arg_name}' of {} (its parameters: {})",
                            t.path,
                            t.params.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
                        ),
                    ));
                }
            }
        }
        for spec in t.params {
            let key = format!("{name}.{}", spec.name);
            if let Some((v, used, _)) = self.nested.get_mut(&key) {
                *used = true;
                values.insert(spec.name, *v);
            }
            if let Some((v, used)) = self.sets.get_mut(&key) {
                *used = true;
                values.insert(spec.name, *v);
            }
        }
        let mut params = Vec::new();
        let mut array_params = Vec::new();
        for spec in t.params.iter().filter(|p| p.array) {
            let v = arrays.remove(spec.name).unwrap_or_else(|| spec.default.into_iter().collect());
            array_params.push((spec.name, v));
        }
        // Limiter: uMin defaults to −uMax
        if t.role == ClassRole::Limiter && !values.contains_key("uMin") {
            let u_max = values
                .get("uMax")
                .copied()
                .or(t.param("uMax").and_then(|p| p.default))
                .unwrap_or(1.0);
            values.insert("uMin", -u_max);
        }
        for spec in t.params.iter().filter(|p| !p.array) {
            let v = match (values.get(spec.name), spec.default) {
                (Some(v), _) => *v,
                (None, Some(d)) => {
                    if spec.start_only {
                        self.notes.push(format!(
                            "{name}.{} is not set: MSL's start value {} {} is used (as a Modelica tool does, with a warning)",
                            spec.name,
                            crate::params::fmt_num(d),
                            spec.unit
                        ));
                    }
                    d
                }
                (None, None) => {
                    return Err(ImportError::at(
                        pos,
                        format!("{name}.{}", spec.name),
                        format!("the parameter {} of {} has no default: set it", spec.name, t.short_name()),
                    ))
                }
            };
            // offsets the composer does not model (it composes deflections and positions from 0):
            // refused when nonzero, never simulated as if they were 0
            let mechanical = !matches!(t.role, ClassRole::Inductor | ClassRole::SaturatingInductor);
            // a linear spring's rest offset is modelled (a constant force pair, see `element`)
            let rest_offset = (matches!(t.role, ClassRole::Spring(_) | ClassRole::SpringDamper(_))
                && matches!(spec.name, "s_rel0" | "phi_rel0"))
                || (matches!(t.role, ClassRole::Fixed(_)) && matches!(spec.name, "s0" | "phi0"));
            if mechanical && !rest_offset && UNMODELLED_OFFSETS.contains(&spec.name) && v != 0.0 {
                return Err(ImportError::at(
                    pos,
                    format!("{name}.{}", spec.name),
                    format!(
                        "{} = {} {} is not supported yet: measbot composes {} from 0; set it to 0 (shift the positions instead)",
                        spec.name,
                        crate::params::fmt_num(v),
                        spec.unit,
                        match spec.name {
                            "L" => "bodies as points (a mass or rod length L would shift its flanges)",
                            "s0" | "phi0" => "the fixed frame at position 0",
                            _ => "spring deflections with no rest offset",
                        }
                    ),
                ));
            }
            params.push((spec.name, v));
        }
        if t.role == ClassRole::Tachometer {
            let get = |n: &str| params.iter().find(|p| p.0 == n).map_or(0.0, |p| p.1);
            self.connectors
                .insert(format!("{name}.flange"), (PortKind::Flange(Domain::Rotational), pos));
            self.tachometers.push((name.to_string(), get("k"), get("r"), get("n")));
        } else {
            for (port, kind) in t.ports {
                self.leaf_kinds.insert(format!("{name}.{port}"), *kind);
            }
        }
        self.components.push(ImportedComponent {
            name: name.to_string(),
            class: t,
            params,
            arrays: array_params,
            pos,
        });
        Ok(())
    }

    fn finish(self, class: String, experiment: Option<Experiment>, class_pos: Pos) -> Result<ImportedModel, ImportError> {
        // connection sets over leaf ports and pseudo connectors
        let mut index: HashMap<&str, usize> = HashMap::new();
        let mut names: Vec<&str> = Vec::new();
        for (a, b, _) in &self.connections {
            for n in [a, b] {
                if !index.contains_key(n.as_str()) {
                    index.insert(n, names.len());
                    names.push(n);
                }
            }
        }
        let mut parent: Vec<usize> = (0..names.len()).collect();
        fn root(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        for (a, b, _) in &self.connections {
            let (ra, rb) = (root(&mut parent, index[a.as_str()]), root(&mut parent, index[b.as_str()]));
            if ra != rb {
                parent[rb] = ra;
            }
        }
        // representative leaf port of each set: the first leaf port in order of appearance
        let mut rep: HashMap<usize, &str> = HashMap::new();
        for (k, n) in names.iter().enumerate() {
            if self.leaf_kinds.contains_key(*n) {
                let r = root(&mut parent, k);
                rep.entry(r).or_insert(n);
            }
        }
        let mut connectors: Vec<(&String, &(PortKind, Pos))> = self.connectors.iter().collect();
        connectors.sort_by_key(|c| (c.1 .1.line, c.1 .1.column, c.0.clone()));
        let mut resolved_connector: HashMap<&str, &str> = HashMap::new();
        for (name, (_, pos)) in &connectors {
            let leaf = index.get(name.as_str()).and_then(|&k| {
                let r = root(&mut parent, k);
                rep.get(&r).copied()
            });
            match leaf {
                Some(l) => {
                    resolved_connector.insert(name.as_str(), l);
                }
                None => {
                    return Err(ImportError::at(
                        *pos,
                        name.as_str(),
                        "the connector is connected to nothing (connect it to a component's port)",
                    ))
                }
            }
        }
        let connector_ports: HashMap<String, String> = resolved_connector.iter().map(|(c, l)| (c.to_string(), l.to_string())).collect();
        let comp_of = |port: &str| -> Option<&ImportedComponent> {
            let (c, _) = port.rsplit_once('.')?;
            self.components.iter().find(|x| x.name == c)
        };
        let net_port = |port: &str| -> String {
            // MSL's current sources: p/n are measbot's n/p (see msl)
            match (comp_of(port), port.rsplit_once('.')) {
                (Some(c), Some((name, pin)))
                    if matches!(
                        c.class.role,
                        ClassRole::StepCurrent | ClassRole::ConstantCurrent | ClassRole::SignalCurrent
                    ) =>
                {
                    let swapped = match pin {
                        "p" => "n",
                        "n" => "p",
                        signal => signal,
                    };
                    format!("{name}.{swapped}")
                }
                _ => port.to_string(),
            }
        };
        // where a Fixed(s0) puts the flanges rigidly attached to it: through connections,
        // bodies (points: both flanges at the body's position), rods and ideal gears
        let mut offsets: HashMap<String, f64> = HashMap::new();
        let mut queue: std::collections::VecDeque<(String, f64, Pos)> = self
            .components
            .iter()
            .filter(|c| matches!(c.class.role, ClassRole::Fixed(_)))
            .map(|c| {
                // every frame, at 0 too: two frames at different positions joined rigidly are
                // found whichever of them is at 0
                let v: f64 = c.params.iter().filter(|p| p.0 == "s0" || p.0 == "phi0").map(|p| p.1).sum();
                (format!("{}.flange", c.name), v, c.pos)
            })
            .collect();
        while let Some((port, x, pos)) = queue.pop_front() {
            if let Some(old) = offsets.get(&port) {
                if (old - x).abs() > 1e-12 * x.abs().max(1.0) {
                    return Err(ImportError::at(
                        pos,
                        port.as_str(),
                        format!(
                            "rigidly attached to fixed frames at two positions ({} and {}): the model has no solution",
                            crate::params::fmt_num(*old),
                            crate::params::fmt_num(x)
                        ),
                    ));
                }
                continue;
            }
            offsets.insert(port.clone(), x);
            if let Some(&k) = index.get(port.as_str()) {
                let r = root(&mut parent, k);
                for (j, n) in names.iter().enumerate() {
                    if root(&mut parent, j) == r && self.leaf_kinds.contains_key(*n) {
                        queue.push_back((n.to_string(), x, pos));
                    }
                }
            }
            let Some((cname, p)) = port.rsplit_once('.') else { continue };
            let Some(c) = self.components.iter().find(|c| c.name == cname) else {
                continue;
            };
            let ratio = c.params.iter().find(|q| q.0 == "ratio").map_or(1.0, |q| q.1);
            let next = match c.class.role {
                ClassRole::Rod | ClassRole::Inertia | ClassRole::Mass => Some((if p == "flange_a" { "flange_b" } else { "flange_a" }, x)),
                // flange_a.phi = ratio·flange_b.phi; flangeR.phi = ratio·flangeT.s
                ClassRole::IdealGear => Some(if p == "flange_a" {
                    ("flange_b", x / ratio)
                } else {
                    ("flange_a", ratio * x)
                }),
                ClassRole::IdealGearR2T => Some(if p == "flangeR" {
                    ("flangeT", x / ratio)
                } else {
                    ("flangeR", ratio * x)
                }),
                _ => None,
            };
            if let Some((q, v)) = next {
                queue.push_back((format!("{cname}.{q}"), v, pos));
            }
        }
        // a nonlinear spring on an offset frame would need its law shifted: refused
        for c in self.components.iter().filter(|c| c.class.role == ClassRole::TanSpring) {
            if ["flange_a", "flange_b"]
                .iter()
                .any(|p| offsets.get(&format!("{}.{p}", c.name)).is_some_and(|v| *v != 0.0))
            {
                return Err(ImportError::at(
                    c.pos,
                    c.name.as_str(),
                    "a Measbot.TanSpring attached to a Fixed with s0 ≠ 0 is not simulated: put the fixed frame at 0",
                ));
            }
        }
        let rest_forces: HashMap<String, f64> = self
            .components
            .iter()
            .map(|c| (c.name.clone(), rest_force(c, &offsets)))
            .filter(|(_, f)| *f != 0.0)
            .collect();
        let mut network = Network::new();
        let mut positions: HashMap<String, Pos> = HashMap::new();
        for c in &self.components {
            positions.insert(c.name.clone(), c.pos);
            if let Some(component) = element(c) {
                network
                    .add(&c.name, component)
                    .map_err(|e| ImportError::at(c.pos, &c.name, sim_problem(&e)))?;
            }
            let rest = rest_forces.get(&c.name).copied().unwrap_or(0.0);
            if rest != 0.0 {
                let domain = match c.class.role {
                    ClassRole::Spring(d) | ClassRole::SpringDamper(d) => d,
                    _ => Domain::Translational,
                };
                for (port, force) in [("flange_a", -rest), ("flange_b", rest)] {
                    let name = format!("{}#rest_{port}", c.name);
                    let at = |e: SimError| ImportError::at(c.pos, &c.name, sim_problem(&e));
                    network
                        .add(&name, Component::ConstantForce(ConstantForce { domain, force }))
                        .map_err(at)?;
                    network
                        .connect(&format!("{name}.flange"), &format!("{}.{port}", c.name))
                        .map_err(at)?;
                }
            }
        }
        // a tachometer's flange connected once, to a component's port: a probe on that port,
        // no connection (it carries no torque)
        let mut sensor_port: HashMap<String, String> = HashMap::new();
        for (name, ..) in &self.tachometers {
            let flange = format!("{name}.flange");
            let uses: Vec<&(String, String, Pos)> = self.connections.iter().filter(|(a, b, _)| *a == flange || *b == flange).collect();
            if let [(a, b, _)] = uses.as_slice() {
                let other = if *a == flange { b } else { a };
                if self.leaf_kinds.contains_key(other) {
                    sensor_port.insert(flange, net_port(other));
                }
            }
        }
        for (a, b, pos) in &self.connections {
            if sensor_port.contains_key(a) || sensor_port.contains_key(b) {
                continue;
            }
            let map = |n: &str| -> String { resolved_connector.get(n).map_or_else(|| n.to_string(), |l| l.to_string()) };
            let (ma, mb) = (map(a), map(b));
            if ma == mb {
                continue;
            }
            network
                .connect(&net_port(&ma), &net_port(&mb))
                .map_err(|e| ImportError::at(*pos, format!("connect({a}, {b})"), sim_problem(&e)))?;
        }
        let has_pins = self.components.iter().any(|c| c.class.ports.iter().any(|p| p.1 == PortKind::Pin));
        let has_ground = self.components.iter().any(|c| c.class.role == ClassRole::Ground);
        if has_pins && !has_ground {
            return Err(ImportError::at(
                class_pos,
                class.as_str(),
                "missing ground: the circuit needs a Modelica.Electrical.Analog.Basic.Ground connected to it (a Modelica tool refuses a floating circuit)",
            ));
        }
        let has_moving = self.components.iter().any(|c| {
            matches!(
                c.class.role,
                ClassRole::Damper(_)
                    | ClassRole::Spring(_)
                    | ClassRole::SpringDamper(_)
                    | ClassRole::TanSpring
                    | ClassRole::ConstantForce(_)
            )
        });
        let has_fixed = self.components.iter().any(|c| matches!(c.class.role, ClassRole::Fixed(_)));
        if has_moving && !has_fixed && !self.components.iter().any(|c| c.class.role == ClassRole::Emf) {
            return Err(ImportError::at(
                class_pos,
                class.as_str(),
                "missing fixed reference: springs, dampers and forces act against a Fixed (Modelica.Mechanics.*.Components.Fixed)",
            ));
        }
        let mut sensors = Vec::new();
        for (name, k, r, n) in &self.tachometers {
            let flange = format!("{name}.flange");
            let port = match sensor_port.get(&flange) {
                Some(p) => p.clone(),
                None => resolved_connector.get(flange.as_str()).map_or(flange, |s| net_port(s)),
            };
            network
                .probe(
                    &format!("{name}.u"),
                    ProbeKind::Tachometer {
                        port: port.clone(),
                        gradient: *k,
                        ripple: *r,
                        cycles_per_rev: *n,
                    },
                )
                .map_err(|e| {
                    ImportError::at(
                        self.components.iter().find(|c| &c.name == name).map_or(class_pos, |c| c.pos),
                        name.as_str(),
                        sim_problem(&e),
                    )
                })?;
            sensors.push(Sensor {
                name: name.clone(),
                port,
                k: *k,
                r: *r,
                n: *n,
            });
        }
        Ok(ImportedModel {
            class,
            network,
            components: self.components,
            sensors,
            experiment,
            starts: self.starts,
            notes: self.notes,
            position_offsets: offsets,
            rest_forces,
            connector_ports,
        })
    }
}

/// Parameters of MSL classes that shift positions (`s0`, `phi0` of `Fixed`, the length `L` of a
/// `Mass` or `Rod`, and the rest offset of a spring measbot has no linear law for): accepted
/// only at 0. (The inductance `L` of an `Inductor` is its inductance: the check applies to the
/// mechanical classes only; the linear springs' `s_rel0`, `phi_rel0` are modelled.)
const UNMODELLED_OFFSETS: &[&str] = &["s_rel0", "phi_rel0", "s0", "phi0", "L"];

/// The constant part of a linear spring's force, −c·(s_rel0 + s_a0 − s_b0), of MSL's
/// f = c·(s_rel − s_rel0) where s_a0, s_b0 are the positions of a `Fixed(s0)` its flanges are
/// rigidly attached to (0 on a moving body): measbot's spring is f = c·s_rel over positions
/// measured from those frames, the rest is a constant force pair +c·(…) on the body at
/// `flange_b` and −c·(…) on the one at `flange_a` (the force on the body at `flange_b` is −f).
fn rest_force(c: &ImportedComponent, offsets: &HashMap<String, f64>) -> f64 {
    let g = |n: &str| c.params.iter().find(|p| p.0 == n).map_or(0.0, |p| p.1);
    let off = |port: &str| offsets.get(&format!("{}.{port}", c.name)).copied().unwrap_or(0.0);
    match c.class.role {
        ClassRole::Spring(_) | ClassRole::SpringDamper(_) => g("c") * (g("s_rel0") + g("phi_rel0") + off("flange_a") - off("flange_b")),
        _ => 0.0,
    }
}

/// The options of Modelica.Blocks classes that do not change what measbot simulates, checked:
/// `Ok(Some(note))` when `name` is such an option and its value is accepted (the note, maybe
/// empty, says how it was read), `Ok(None)` when `name` is not one, `Err` naming a value
/// measbot does not simulate.
///
/// * `initType` (an `Modelica.Blocks.Types.Init` literal): the Integrator starts at y = y_start
///   under InitialState (MSL's default) and InitialOutput; NoInit uses the start value y_start,
///   as a Modelica tool does. The TransferFunction starts at x_scaled = 0 under NoInit (its
///   default) and InitialState with x_start = 0. SteadyState (and the TransferFunction's
///   InitialOutput) would need a solve at t = 0: refused.
/// * a TransferFunction's `x_start` (only zeros) and `y_start` (used by InitialOutput only).
/// * the Limiter's `strict` (it only wraps the clamp in noEvent) and `homotopyType` (only the
///   initialization's homotopy).
fn block_option(role: ClassRole, name: &str, value: Option<&Expr>, scope: &Scope<'_>) -> Result<Option<String>, String> {
    let literal = || -> String {
        match value {
            Some(Expr::Ref(r)) => r.to_string().rsplit('.').next().unwrap_or_default().to_string(),
            _ => String::new(),
        }
    };
    Ok(Some(match (role, name) {
        (ClassRole::Integrator, "initType") => match literal().as_str() {
            "InitialState" | "InitialOutput" => String::new(),
            "NoInit" => "NoInit: y starts at its start value y_start, as a Modelica tool uses it".into(),
            other => {
                return Err(format!(
                    "initType = {other} is not simulated: measbot starts the integrator at y = y_start (InitialState, InitialOutput or NoInit)"
                ))
            }
        },
        (ClassRole::TransferFunction, "initType") => match literal().as_str() {
            "NoInit" | "InitialState" => String::new(),
            other => {
                return Err(format!(
                    "initType = {other} is not simulated: measbot starts the transfer function at x_scaled = x_start·a_end with x_start = 0 (NoInit or InitialState)"
                ))
            }
        },
        (ClassRole::TransferFunction, "x_start") => {
            let zeros = match value {
                Some(v) => eval_elements_in(v, scope)?.iter().all(|x| *x == 0.0),
                None => true,
            };
            if !zeros {
                return Err("a nonzero x_start is not simulated: measbot starts the transfer function's states at 0".into());
            }
            String::new()
        }
        (ClassRole::TransferFunction, "y_start") => "y_start is used by initType = InitialOutput only: it has no effect here".into(),
        (ClassRole::Limiter, "strict") => String::new(),
        (ClassRole::Limiter, "homotopyType") => "homotopyType changes only a Modelica tool's initialization homotopy: no effect here".into(),
        _ => return Ok(None),
    }))
}

/// The elements of an array (or scalar) expression in `scope`.
fn eval_elements_in(expr: &Expr, scope: &Scope<'_>) -> Result<Vec<f64>, String> {
    let items: Vec<&Expr> = match expr {
        Expr::Array(items) => items.iter().collect(),
        other => vec![other],
    };
    items.into_iter().map(|e| scope.eval(e).map_err(|e| e.to_string())).collect()
}

/// Whether `name` is a variable of the class whose `start` may be modified.
fn is_variable(role: ClassRole, name: &str) -> bool {
    match role {
        ClassRole::Inertia => matches!(name, "phi" | "w" | "a"),
        ClassRole::Mass => matches!(name, "s" | "v" | "a"),
        ClassRole::Inductor | ClassRole::SaturatingInductor => matches!(name, "i" | "v"),
        ClassRole::Spring(_) | ClassRole::SpringDamper(_) | ClassRole::Damper(_) | ClassRole::TanSpring => {
            matches!(name, "s_rel" | "phi_rel" | "v_rel" | "w_rel" | "f" | "tau")
        }
        ClassRole::Emf => matches!(name, "phi" | "w" | "i" | "v"),
        ClassRole::PiController => matches!(name, "z" | "i" | "v"),
        _ => matches!(name, "i" | "v"),
    }
}

fn sim_problem(e: &SimError) -> String {
    e.to_string()
}

/// The measbot element of a table instance (`None` for a sensor).
fn element(c: &ImportedComponent) -> Option<Component> {
    let g = |n: &str| c.params.iter().find(|p| p.0 == n).map_or(0.0, |p| p.1);
    let step = |height: f64, offset: f64, time: f64| StepSignal {
        before: offset,
        after: offset + height,
        time,
    };
    Some(match c.class.role {
        ClassRole::Ground => Ground.into(),
        ClassRole::Resistor => Resistor { resistance: g("R") }.into(),
        ClassRole::Inductor => Inductor::Linear {
            name: c.name.clone(),
            inductance: g("L"),
        }
        .into(),
        ClassRole::SaturatingInductor => Inductor::Nonlinear {
            name: c.name.clone(),
            k1: g("k1"),
            k2: g("k2"),
            k3: g("k3"),
        }
        .into(),
        ClassRole::Emf => Emf { constant: g("k") }.into(),
        ClassRole::StepVoltage => Source::Voltage(step(g("V"), g("offset"), g("startTime"))).into(),
        ClassRole::ConstantVoltage => Source::Voltage(step(0.0, g("V"), 0.0)).into(),
        ClassRole::StepCurrent => Source::Current(step(g("I"), g("offset"), g("startTime"))).into(),
        ClassRole::ConstantCurrent => Source::Current(step(0.0, g("I"), 0.0)).into(),
        ClassRole::PiController => Source::PiController {
            reference: step(g("I"), g("offset"), g("startTime")),
            kp: g("Kp"),
            ki: g("Ki"),
            voltage_limit: g("Umax"),
        }
        .into(),
        ClassRole::Inertia => Inertia { inertia: g("J") }.into(),
        ClassRole::Mass => Mass { mass: g("m") }.into(),
        ClassRole::Damper(domain) => Damper { domain, damping: g("d") }.into(),
        ClassRole::Spring(domain) => Spring {
            domain,
            law: SpringLaw::Linear { stiffness: g("c") },
            damping: 0.0,
        }
        .into(),
        ClassRole::SpringDamper(domain) => Spring {
            domain,
            law: SpringLaw::Linear { stiffness: g("c") },
            damping: g("d"),
        }
        .into(),
        ClassRole::TanSpring => Spring {
            domain: Domain::Translational,
            law: SpringLaw::Tangent {
                stiffness: g("c"),
                period_m: g("w"),
            },
            damping: g("d"),
        }
        .into(),
        ClassRole::IdealGear => IdealGear { ratio: g("ratio") }.into(),
        ClassRole::Rod => RigidConnection {
            domain: Domain::Translational,
        }
        .into(),
        ClassRole::IdealGearR2T => IdealGearR2T {
            ratio_rad_per_m: g("ratio"),
        }
        .into(),
        ClassRole::Fixed(domain) => Fixed { domain }.into(),
        ClassRole::ConstantForce(domain) => ConstantForce {
            domain,
            force: g(if domain == Domain::Rotational {
                "tau_constant"
            } else {
                "f_constant"
            }),
        }
        .into(),
        ClassRole::Integrator => Block::Integrator {
            k: g("k"),
            y_start: g("y_start"),
        }
        .into(),
        ClassRole::Gain => Block::Gain { k: g("k") }.into(),
        ClassRole::Add => Block::Add { k1: g("k1"), k2: g("k2") }.into(),
        ClassRole::Add3 => Block::Add3 {
            k1: g("k1"),
            k2: g("k2"),
            k3: g("k3"),
        }
        .into(),
        ClassRole::Feedback => Block::Feedback.into(),
        ClassRole::Product => Block::Product.into(),
        ClassRole::Constant => Block::Constant { k: g("k") }.into(),
        ClassRole::Step => Block::Step {
            height: g("height"),
            offset: g("offset"),
            start_time: g("startTime"),
        }
        .into(),
        ClassRole::Limiter => Block::Limiter {
            u_max: g("uMax"),
            u_min: g("uMin"),
        }
        .into(),
        ClassRole::TransferFunction => {
            let arr = |n: &str| c.arrays.iter().find(|p| p.0 == n).map_or_else(|| vec![1.0], |p| p.1.clone());
            Block::TransferFunction { b: arr("b"), a: arr("a") }.into()
        }
        ClassRole::Scope => Block::Scope.into(),
        ClassRole::SignalVoltage => Source::SignalVoltage.into(),
        ClassRole::SignalCurrent => Source::SignalCurrent.into(),
        ClassRole::SignalForce(domain) => SignalForce { domain }.into(),
        ClassRole::MotionSensor(domain, velocity) => MotionSensor { domain, velocity }.into(),
        ClassRole::CurrentSensor => CurrentSensor.into(),
        ClassRole::Tachometer | ClassRole::Connector(_) => return None,
    })
}

/// Values of a class's parameter declarations, evaluated on demand (`R = 2*Rhalf`).
struct Scope<'a> {
    file: &'a StoredDefinition,
    context: String,
    defs: BTreeMap<String, (&'a Expr, Pos)>,
    fixed: BTreeMap<String, f64>,
    cache: RefCell<BTreeMap<String, Result<f64, EvalError>>>,
    stack: RefCell<Vec<String>>,
}

impl Scope<'_> {
    fn value(&self, name: &str) -> Result<f64, EvalError> {
        if let Some(v) = self.fixed.get(name) {
            return Ok(*v);
        }
        if let Some(r) = self.cache.borrow().get(name) {
            return r.clone();
        }
        let Some((expr, _)) = self.defs.get(name) else {
            return Err(EvalError::UnknownReference { name: name.to_string() });
        };
        if let Some(i) = self.stack.borrow().iter().position(|n| n == name) {
            let mut names = self.stack.borrow()[i..].to_vec();
            names.push(name.to_string());
            return Err(EvalError::Circular { names });
        }
        if self.stack.borrow().len() > 64 {
            return Err(EvalError::TooDeep {
                name: name.to_string(),
                depth: 64,
            });
        }
        self.stack.borrow_mut().push(name.to_string());
        let r = self.eval(expr);
        self.stack.borrow_mut().pop();
        self.cache.borrow_mut().insert(name.to_string(), r.clone());
        r
    }

    fn eval(&self, expr: &Expr) -> Result<f64, EvalError> {
        let failed: RefCell<Option<EvalError>> = RefCell::new(None);
        let env = |n: &str| -> Option<f64> {
            if self.defs.contains_key(n) || self.fixed.contains_key(n) {
                return match self.value(n) {
                    Ok(v) => Some(v),
                    Err(e) => {
                        failed.borrow_mut().get_or_insert(e);
                        None
                    }
                };
            }
            candidates(self.file, &self.context, n).iter().find_map(|c| builtin_constant(c))
        };
        match eval(expr, &env) {
            Err(EvalError::UnknownReference { name }) => Err(failed.into_inner().unwrap_or(EvalError::UnknownReference { name })),
            r => r,
        }
    }
}

impl ImportedModel {
    /// The table instance named `name`.
    pub fn component(&self, name: &str) -> Option<&ImportedComponent> {
        self.components.iter().find(|c| c.name == name)
    }

    /// The position of the declaration of the component `name` (or of the component a dotted
    /// name starts with).
    fn pos_of(&self, element: &str) -> Pos {
        self.components
            .iter()
            .filter(|c| element.contains(c.name.as_str()))
            .max_by_key(|c| c.name.len())
            .map_or(Pos::default(), |c| c.pos)
    }

    /// The variables shown by default: every state in MSL's terms (`phi`, `w` of each inertia,
    /// `s`, `v` of each mass, `i` of each inductor; with a current source and no inductor, the
    /// source's `i`) and every tachometer's `u`.
    pub fn default_outputs(&self) -> Vec<String> {
        let mut out = Vec::new();
        for c in &self.components {
            match c.class.role {
                ClassRole::Inertia => out.extend([format!("{}.phi", c.name), format!("{}.w", c.name)]),
                ClassRole::Mass => out.extend([format!("{}.s", c.name), format!("{}.v", c.name)]),
                ClassRole::Inductor | ClassRole::SaturatingInductor => out.push(format!("{}.i", c.name)),
                ClassRole::Tachometer => out.push(format!("{}.u", c.name)),
                ClassRole::Integrator | ClassRole::TransferFunction => out.push(format!("{}.y", c.name)),
                ClassRole::Scope => out.push(format!("{}.u", c.name)),
                _ => {}
            }
        }
        let inductors = self
            .components
            .iter()
            .any(|c| matches!(c.class.role, ClassRole::Inductor | ClassRole::SaturatingInductor));
        if !inductors {
            if let Some(s) = self.components.iter().find(|c| is_source(c.class.role)) {
                out.push(format!("{}.i", s.name));
            }
        }
        out
    }

    /// The variable at MSL path `path` as a combination of composer probes, or an error naming
    /// what it can be.
    pub fn output(&self, path: &str) -> Result<Output, ImportError> {
        let mut o = self.output_terms(path)?;
        // positions on an offset frame: measbot measures them from the frame
        for (kind, coef) in &o.terms {
            if let ProbeKind::Position(port) = kind {
                o.offset += coef * self.position_offsets.get(port).copied().unwrap_or(0.0);
            }
        }
        Ok(o)
    }

    fn output_terms(&self, path: &str) -> Result<Output, ImportError> {
        let bad = |problem: String| ImportError::at(self.pos_of(path), path, problem);
        // a subsystem's own connector: a signal connector is a value itself (`controller.u`),
        // a flange connector has the variables of the port it is connected to (`motor.flange.w`)
        if let Some(port) = self.connector_ports.get(path) {
            return self.connector_output(path, port.clone());
        }
        let (comp, var) = path
            .rsplit_once('.')
            .ok_or_else(|| bad("not a variable path: write component.variable, e.g. inertia.w".into()))?;
        if let Some(port) = self.connector_ports.get(comp) {
            return self.connector_output(path, format!("{port}.{var}"));
        }
        // flange variables: component.flange_a.phi
        if let Some((c2, port)) = comp.rsplit_once('.') {
            if let Some(c) = self.component(c2) {
                if c.class.port(port).is_some() {
                    return self.flange_var(path, c, port, var);
                }
            }
        }
        if let Some(s) = self.sensors.iter().find(|s| s.name == comp) {
            let tacho = ProbeKind::Tachometer {
                port: s.port.clone(),
                gradient: s.k,
                ripple: s.r,
                cycles_per_rev: s.n,
            };
            return match var {
                "u" => Ok(out(path, "V", vec![(tacho, 1.0)])),
                "w" => Ok(out(path, "rad/s", vec![(ProbeKind::Velocity(s.port.clone()), 1.0)])),
                "phi" => Ok(out(path, "rad", vec![(ProbeKind::Position(s.port.clone()), 1.0)])),
                _ => Err(bad(format!("a Tachometer has the variables u, w, phi, not '{var}'"))),
            };
        }
        let c = self.component(comp).ok_or_else(|| {
            bad(format!(
                "there is no component '{comp}' (components: {})",
                self.components.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ")
            ))
        })?;
        let n = &c.name;
        if let Some(PortKind::Signal(_)) = c.class.port(var) {
            let unit = match c.class.role {
                ClassRole::MotionSensor(d, true) => d.velocity_unit(),
                ClassRole::MotionSensor(d, false) => d.position_unit(),
                ClassRole::CurrentSensor | ClassRole::SignalCurrent => "A",
                ClassRole::SignalVoltage => "V",
                ClassRole::SignalForce(d) => d.force_unit(),
                _ => "",
            };
            return Ok(out(path, unit, vec![(ProbeKind::Signal(format!("{n}.{var}")), 1.0)]));
        }
        let pos = |port: &str, k: f64| (ProbeKind::Position(format!("{n}.{port}")), k);
        let vel = |port: &str, k: f64| (ProbeKind::Velocity(format!("{n}.{port}")), k);
        let role = c.class.role;
        let no = |vars: &str| Err(bad(format!("a {} has the variables {vars}, not '{var}'", c.class.short_name())));
        match role {
            ClassRole::Inertia => match var {
                "phi" => Ok(out(path, "rad", vec![pos("flange_a", 1.0)])),
                "w" => Ok(out(path, "rad/s", vec![vel("flange_a", 1.0)])),
                _ => no("phi, w"),
            },
            ClassRole::Mass => match var {
                "s" => Ok(out(path, "m", vec![pos("flange_a", 1.0)])),
                "v" => Ok(out(path, "m/s", vec![vel("flange_a", 1.0)])),
                _ => no("s, v"),
            },
            ClassRole::Spring(d) | ClassRole::SpringDamper(d) | ClassRole::Damper(d) => self.compliant(path, n, d, var, &no),
            ClassRole::TanSpring => self.compliant(path, n, Domain::Translational, var, &no),
            ClassRole::Resistor
            | ClassRole::Inductor
            | ClassRole::SaturatingInductor
            | ClassRole::Emf
            | ClassRole::StepVoltage
            | ClassRole::ConstantVoltage
            | ClassRole::StepCurrent
            | ClassRole::ConstantCurrent
            | ClassRole::SignalVoltage
            | ClassRole::SignalCurrent
            | ClassRole::PiController => {
                let o = self.orientation(n).map_err(&bad)?;
                let i = |k: f64| (ProbeKind::Current, k);
                match (role, var) {
                    (ClassRole::Emf, "w") => Ok(out(path, "rad/s", vec![vel("flange", 1.0)])),
                    (ClassRole::Emf, "v") => {
                        let k = c.params.iter().find(|p| p.0 == "k").map_or(0.0, |p| p.1);
                        Ok(out(path, "V", vec![vel("flange", k)]))
                    }
                    (ClassRole::Resistor, "v") => {
                        let r = c.params.iter().find(|p| p.0 == "R").map_or(0.0, |p| p.1);
                        Ok(out(path, "V", vec![i(o * r)]))
                    }
                    (ClassRole::StepVoltage | ClassRole::ConstantVoltage | ClassRole::PiController, "v") => {
                        Ok(out(path, "V", vec![(ProbeKind::TerminalVoltage, 1.0)]))
                    }
                    (ClassRole::StepCurrent | ClassRole::ConstantCurrent | ClassRole::SignalCurrent, "v") => {
                        Ok(out(path, "V", vec![(ProbeKind::TerminalVoltage, -1.0)]))
                    }
                    // i = p.i: a voltage source's p is measbot's p (the loop current leaves it),
                    // a current source's p is measbot's n
                    (ClassRole::StepVoltage | ClassRole::ConstantVoltage | ClassRole::PiController | ClassRole::SignalVoltage, "i") => {
                        Ok(out(path, "A", vec![i(-1.0)]))
                    }
                    (ClassRole::StepCurrent | ClassRole::ConstantCurrent, "i") => Ok(out(path, "A", vec![i(1.0)])),
                    (_, "i") => Ok(out(path, "A", vec![i(o)])),
                    (ClassRole::Emf, _) => no("i, v, w"),
                    (ClassRole::Resistor, _) => no("i, v"),
                    (ClassRole::Inductor | ClassRole::SaturatingInductor, _) => no("i"),
                    _ => no("i, v"),
                }
            }
            _ => Err(bad(format!(
                "a {} has no variable measbot outputs (ask for a flange: {}.<port>.s or .phi)",
                c.class.short_name(),
                n
            ))),
        }
    }

    fn compliant(
        &self,
        path: &str,
        n: &str,
        d: Domain,
        var: &str,
        no: &dyn Fn(&str) -> Result<Output, ImportError>,
    ) -> Result<Output, ImportError> {
        let (rel, vrel, force) = match d {
            Domain::Rotational => ("phi_rel", "w_rel", "tau"),
            Domain::Translational => ("s_rel", "v_rel", "f"),
        };
        let a = format!("{n}.flange_a");
        let b = format!("{n}.flange_b");
        if var == rel {
            Ok(out(
                path,
                d.position_unit(),
                vec![(ProbeKind::Position(b), 1.0), (ProbeKind::Position(a), -1.0)],
            ))
        } else if var == vrel {
            Ok(out(
                path,
                d.velocity_unit(),
                vec![(ProbeKind::Velocity(b), 1.0), (ProbeKind::Velocity(a), -1.0)],
            ))
        } else if var == force {
            // MSL's f = flange_b.f is minus measbot's F (which acts with +F on flange_b), and its
            // rest offset's constant part
            let mut o = out(path, d.force_unit(), vec![(ProbeKind::Force(n.to_string()), -1.0)]);
            o.offset = -self.rest_forces.get(n).copied().unwrap_or(0.0);
            Ok(o)
        } else {
            no(&format!("{rel}, {vrel}, {force}"))
        }
    }

    /// The variable `path` of a subsystem's connector, as the variable `leaf` of the component
    /// port it resolves to (potentials are equal across a connection set). Flow variables are
    /// not potentials and pins have none that is output: those are refused naming the
    /// connector.
    fn connector_output(&self, path: &str, leaf: String) -> Result<Output, ImportError> {
        let mut o = self.output_terms(&leaf).map_err(|e| {
            ImportError::at(
                self.pos_of(path),
                path,
                format!("the subsystem connector resolves to {leaf}: {}", e.problem),
            )
        })?;
        o.name = path.to_string();
        Ok(o)
    }

    fn flange_var(&self, path: &str, c: &ImportedComponent, port: &str, var: &str) -> Result<Output, ImportError> {
        let bad = |problem: String| ImportError::at(c.pos, path, problem);
        let kind = c.class.port(port).ok_or_else(|| bad(format!("no port {port}")))?;
        let name = format!("{}.{port}", c.name);
        match (kind, var) {
            (PortKind::Flange(Domain::Rotational), "phi") | (PortKind::Flange(Domain::Translational), "s") => {
                let d = if var == "phi" { Domain::Rotational } else { Domain::Translational };
                Ok(out(path, d.position_unit(), vec![(ProbeKind::Position(name), 1.0)]))
            }
            (PortKind::Flange(Domain::Rotational), "w") | (PortKind::Flange(Domain::Translational), "v") => {
                let d = if var == "w" { Domain::Rotational } else { Domain::Translational };
                Ok(out(path, d.velocity_unit(), vec![(ProbeKind::Velocity(name), 1.0)]))
            }
            (PortKind::Flange(Domain::Rotational), _) => Err(bad(format!("a rotational flange has phi (and its speed w), not '{var}'"))),
            (PortKind::Flange(Domain::Translational), _) => {
                Err(bad(format!("a translational flange has s (and its speed v), not '{var}'")))
            }
            (PortKind::Pin, _) => Err(bad("pin potentials are not output (ask for the component's v or i)".into())),
            (PortKind::Signal(_), _) => Err(bad(format!("a signal port is a value itself: ask for {}.{port}", c.name))),
        }
    }

    /// +1 when the loop current (leaving the source's measbot pin p) flows from p to n through
    /// element `name`, −1 when from n to p.
    fn orientation(&self, name: &str) -> Result<f64, String> {
        let pins: Vec<(String, String)> = self.network.connections().collect();
        let mut parent: HashMap<String, String> = HashMap::new();
        fn root(p: &HashMap<String, String>, x: &str) -> String {
            let mut x = x.to_string();
            while let Some(n) = p.get(&x).cloned() {
                if n == x {
                    break;
                }
                x = n;
            }
            x
        }
        for (a, b) in &pins {
            let (ra, rb) = (root(&parent, a), root(&parent, b));
            parent.entry(ra.clone()).or_insert(ra.clone());
            if ra != rb {
                parent.insert(rb, ra);
            }
        }
        let two_pin: Vec<&str> = self
            .network
            .components()
            .filter(|(_, c)| {
                matches!(
                    c,
                    Component::Resistor(_)
                        | Component::Inductor(_)
                        | Component::Emf(_)
                        | Component::Source(_)
                        | Component::CurrentSensor(_)
                )
            })
            .map(|(n, _)| n)
            .collect();
        let source = self
            .network
            .components()
            .find(|(_, c)| matches!(c, Component::Source(_)))
            .map(|(n, _)| n)
            .ok_or("the circuit has no source")?;
        if source == name {
            return Ok(1.0);
        }
        let node = |pin: String| root(&parent, &pin);
        let mut at = node(format!("{source}.p"));
        let mut current = source;
        for _ in 0..two_pin.len() + 1 {
            let Some((next, entered_p)) = two_pin.iter().filter(|&&c| c != current).find_map(|&c| {
                if node(format!("{c}.p")) == at {
                    Some((c, true))
                } else if node(format!("{c}.n")) == at {
                    Some((c, false))
                } else {
                    None
                }
            }) else {
                break;
            };
            if next == source {
                break;
            }
            if next == name {
                return Ok(if entered_p { 1.0 } else { -1.0 });
            }
            at = node(format!("{next}.{}", if entered_p { "n" } else { "p" }));
            current = next;
        }
        Err(format!("'{name}' is not in the loop of the source {source}"))
    }

    /// Composes the network; an error names the declaration of the component concerned.
    pub fn compose(&self) -> Result<System, ImportError> {
        self.network.compose().map_err(|e| self.locate(e))
    }

    fn locate(&self, e: SimError) -> ImportError {
        let element = match &e {
            SimError::Invalid(crate::error::InvalidConfig::Model { element, .. }) => element.clone(),
            _ => String::new(),
        };
        ImportError::at(self.pos_of(&element), "", e.to_string())
    }

    /// The initial state for the composed system `sys` from the start values: positions and
    /// velocities of inertias and masses, currents of inductors (the rest start at 0, as
    /// OpenModelica starts them).
    pub fn initial_state(&self, sys: &System) -> Result<Vec<f64>, ImportError> {
        let mut x0 = vec![0.0; sys.n()];
        // integrators start at y_start
        for &(k, v) in sys.block_initial_values() {
            x0[k] = v;
        }
        let mut position_set = false;
        for (var, value) in &self.starts {
            if *value == 0.0 {
                continue;
            }
            let bad = |problem: String| ImportError::at(self.pos_of(var), format!("{var}.start"), problem);
            let (comp, v) = var.rsplit_once('.').unwrap_or((var, ""));
            let c = self.component(comp).ok_or_else(|| bad("no such component".into()))?;
            match (c.class.role, v) {
                (ClassRole::Inertia, "phi" | "w") | (ClassRole::Mass, "s" | "v") => {
                    let f = sys.flange(&format!("{comp}.flange_a")).map_err(|e| bad(e.to_string()))?;
                    let (b, ratio) = sys
                        .flange_body(f)
                        .ok_or_else(|| bad("the body is fixed: its start value must be 0".into()))?;
                    let body = &sys.bodies[b];
                    let k = if matches!(v, "phi" | "s") {
                        position_set = true;
                        body.q
                    } else {
                        body.v
                    };
                    x0[k] = value / ratio;
                }
                (ClassRole::Inductor | ClassRole::SaturatingInductor, "i") => {
                    let k = sys.current_state().ok_or_else(|| bad("the loop current is not a state".into()))?;
                    let o = self.orientation(comp).map_err(bad)?;
                    x0[k] = o * value;
                }
                _ => {
                    return Err(bad(
                        "measbot sets only start values of phi, w (Inertia), s, v (Mass) and i (Inductor) that are not 0".into(),
                    ))
                }
            }
        }
        if position_set {
            // deflections follow from the positions: δ = s_a − s_b
            for cpl in &sys.couplings {
                if let Some(k) = cpl.deflection_state {
                    let s = |l: crate::compose::FlangeLocation| match l {
                        crate::compose::FlangeLocation::Fixed => 0.0,
                        crate::compose::FlangeLocation::OnBody { body, ratio } => ratio * x0[sys.bodies[body].q],
                    };
                    x0[k] = s(cpl.a) - s(cpl.b);
                }
            }
        }
        Ok(x0)
    }

    /// The composed system with a probe for every term of the variables `outputs` (MSL paths;
    /// empty: the [default outputs](Self::default_outputs)), and its initial state: what a
    /// simulation, or an FMU of the model, evaluates.
    pub fn instrumented(&self, outputs: &[String]) -> Result<Instrumented, ImportError> {
        let names = if outputs.is_empty() {
            self.default_outputs()
        } else {
            outputs.to_vec()
        };
        let outs: Vec<Output> = names.iter().map(|n| self.output(n)).collect::<Result<_, _>>()?;
        let mut net = self.network.clone();
        let mut combinations: Vec<(Vec<(usize, f64)>, f64)> = Vec::new();
        // the network's own probes (tachometers) come first in the system's outputs
        let first = net.probes().len();
        let mut count = first;
        for o in &outs {
            let mut terms = Vec::new();
            for (kind, k) in &o.terms {
                let name = format!("#{} {}", count - first, o.name);
                net.probe(&name, kind.clone())
                    .map_err(|e| ImportError::at(self.pos_of(&o.name), &o.name, e.to_string()))?;
                terms.push((count, *k));
                count += 1;
            }
            combinations.push((terms, o.offset));
        }
        let system = net.compose().map_err(|e| self.locate(e))?;
        let x0 = self.initial_state(&system)?;
        Ok(Instrumented {
            system,
            x0,
            outputs: outs,
            combinations,
            probes: count,
        })
    }

    /// Simulates the model and samples the outputs at `outputs` (MSL paths; empty: the
    /// [default outputs](Self::default_outputs)).
    pub fn simulate(&self, outputs: &[String], settings: SimSettings) -> Result<Simulation, ImportError> {
        let ins = self.instrumented(outputs)?;
        let sys = &ins.system;
        let samples = solve::integrate(sys, &ins.x0, settings.t_end, settings.dt, settings.method, settings.tolerances)
            .map_err(|e| ImportError::at(Pos::default(), "", e.to_string()))?;
        let mut channels: Vec<Channel> = ins
            .outputs
            .iter()
            .map(|o| Channel {
                name: o.name.clone(),
                unit: o.unit,
                values: Vec::with_capacity(samples.times.len()),
            })
            .collect();
        let mut buf = vec![0.0; ins.probes];
        let mut values = vec![0.0; channels.len()];
        let affine = sys.affine_outputs();
        for (t, x) in samples.times.iter().zip(samples.states.iter()) {
            match &affine {
                Some(map) => map.apply(x, &sys.input(*t), &mut buf),
                None => sys.outputs(x, &sys.input(*t), &mut buf),
            }
            ins.combine(&buf, &mut values);
            for (c, v) in channels.iter_mut().zip(&values) {
                c.values.push(*v);
            }
        }
        if let Some(c) = channels.iter().find(|c| c.values.iter().any(|v| !v.is_finite())) {
            return Err(ImportError::at(
                Pos::default(),
                c.name.clone(),
                "the output is not finite (the simulation diverged)",
            ));
        }
        Ok(Simulation {
            times: samples.times,
            channels,
        })
    }
}

/// An imported model composed with probes for its variables ([`ImportedModel::instrumented`]).
#[derive(Clone, Debug)]
pub struct Instrumented {
    /// The composed system; its probes are the terms of [`Self::outputs`].
    pub system: System,
    /// The initial state from the start values.
    pub x0: Vec<f64>,
    /// The variables, in order.
    pub outputs: Vec<Output>,
    /// Each variable as Σ c_k·probe_k + offset: (probe index, c_k) terms and the offset.
    combinations: Vec<(Vec<(usize, f64)>, f64)>,
    /// Number of the system's probes.
    probes: usize,
}

impl Instrumented {
    /// The variables' values from the system's probe values `probes` (from [`System::outputs`]).
    pub fn combine(&self, probes: &[f64], out: &mut [f64]) {
        for (o, (terms, offset)) in out.iter_mut().zip(&self.combinations) {
            // + 0.0 turns −0 into 0
            *o = terms.iter().map(|(k, coef)| coef * probes[*k]).sum::<f64>() + offset + 0.0;
        }
    }

    /// The variables' values at state x and input u.
    pub fn values(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        let mut buf = vec![0.0; self.probes];
        self.system.outputs(x, u, &mut buf);
        self.combine(&buf, out);
    }
}

fn is_source(role: ClassRole) -> bool {
    matches!(
        role,
        ClassRole::StepVoltage
            | ClassRole::ConstantVoltage
            | ClassRole::StepCurrent
            | ClassRole::ConstantCurrent
            | ClassRole::PiController
            | ClassRole::SignalVoltage
            | ClassRole::SignalCurrent
    )
}

fn out(name: &str, unit: &'static str, terms: Vec<(ProbeKind, f64)>) -> Output {
    Output {
        name: name.to_string(),
        unit,
        terms,
        offset: 0.0,
    }
}

impl SimSettings {
    /// `t_end`, `dt`, the automatic method and the default tolerances of measbot's parameters.
    pub fn new(t_end: f64, dt: f64) -> Self {
        let p = crate::params::Parameters::default();
        SimSettings {
            t_end,
            dt,
            method: Method::Auto,
            tolerances: Tolerances {
                rtol: p.get(crate::params::ParamKey::SolverRtol),
                atol: p.get(crate::params::ParamKey::SolverAtol),
            },
        }
    }
}
