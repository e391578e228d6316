//! The document: a Modelica file (its syntax tree) and the model of it being edited, seen as
//! a diagram — components with their placements, ports and parameters, and connections with
//! their lines.

use super::placement::{Placement, ICON_HALF};
use super::routing::{self, Body, End};
use crate::elements::PortKind;
use crate::modelica::ast::*;
pub use crate::modelica::export::orthogonal_route;
use crate::modelica::msl::{ClassRole, MslClass};
use crate::modelica::{self, resolve_type, ImportError, Resolved};
use std::fmt;

/// A problem with an edit: the component, port or name concerned and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EditError {
    /// The component, port, connection or name concerned.
    pub element: String,
    /// What is wrong.
    pub problem: String,
}

impl EditError {
    /// An error about `element`.
    pub fn new(element: impl Into<String>, problem: impl Into<String>) -> Self {
        EditError {
            element: element.into(),
            problem: problem.into(),
        }
    }
}

impl fmt::Display for EditError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.element.is_empty() {
            f.write_str(&self.problem)
        } else {
            write!(f, "{}: {}", self.element, self.problem)
        }
    }
}

impl std::error::Error for EditError {}

/// What a placed component is an instance of.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// A class of the table (MSL or `Measbot.…`).
    Table(&'static MslClass),
    /// A model of the file (a subsystem), by its full path.
    Subsystem(String),
}

/// One port of a placed component.
#[derive(Clone, Debug, PartialEq)]
pub struct PortView {
    /// The port's name (`flange_a`); empty for a subsystem's own connector, whose component
    /// is itself the port.
    pub name: String,
    /// Its kind (domain).
    pub kind: PortKind,
    /// Where it is drawn, in diagram coordinates.
    pub position: [f64; 2],
}

/// One parameter of a placed component.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamView {
    /// Its name (`R`).
    pub name: String,
    /// Its unit as MSL writes it (`Ohm`).
    pub unit: String,
    /// The modifier's expression as written (`2*Rhalf`), `None` when the default applies.
    pub text: Option<String>,
    /// Its value, or why it has none (an undefined name, a required parameter not set, an
    /// array parameter: see `elements`).
    pub value: Result<f64, String>,
    /// The elements of an array parameter (`TransferFunction.b`), or why they do not evaluate;
    /// `None` for a scalar.
    pub elements: Option<Result<Vec<f64>, String>>,
}

/// A component of the diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct Placed {
    /// Its name (`resistor`).
    pub name: String,
    /// Its type as written in the file.
    pub type_name: String,
    /// What it is.
    pub kind: Kind,
    /// Where it sits (a component without a `Placement` is laid out in a row).
    pub placement: Placement,
    /// Its ports.
    pub ports: Vec<PortView>,
    /// Its parameters.
    pub params: Vec<ParamView>,
}

impl Placed {
    /// The port named `name` (`""` for a connector component).
    pub fn port(&self, name: &str) -> Option<&PortView> {
        self.ports.iter().find(|p| p.name == name)
    }

    /// The connector reference of port `port` in a connect equation (`resistor.p`, or the
    /// connector's own name).
    pub fn port_ref(&self, port: &str) -> String {
        if port.is_empty() {
            self.name.clone()
        } else {
            format!("{}.{port}", self.name)
        }
    }

    /// The class's short name (`Resistor`, or the subsystem's model name).
    pub fn class_name(&self) -> &str {
        match &self.kind {
            Kind::Table(c) => c.short_name(),
            Kind::Subsystem(p) => p.rsplit('.').next().unwrap_or(p),
        }
    }
}

/// A connection of the diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct Wire {
    /// Its index among the model's connect equations.
    pub index: usize,
    /// The first connector (`resistor.n`).
    pub a: String,
    /// The second connector.
    pub b: String,
    /// The line's points (its `Line(points = …)`, else a straight line between the ports).
    pub points: Vec<[f64; 2]>,
}

/// A subsystem's connector: name, kind, position on its icon.
pub(super) type SubsystemPort = (String, PortKind, [f64; 2]);
/// A subsystem's parameter: name, default value or why it has none.
pub(super) type SubsystemParam = (String, Result<f64, String>);

/// A Modelica file being edited and the model of it shown as the diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    pub(super) file: StoredDefinition,
    pub(super) class: String,
}

/// Default experiment of a new model: 0.5 s sampled every 0.5 ms.
const NEW_STOP_TIME_S: f64 = 0.5;
const NEW_INTERVAL_S: f64 = 5e-4;

impl Document {
    /// An empty model `package.model` with an `experiment` annotation.
    pub fn new(package: &str, model: &str) -> Document {
        let text = format!(
            "package {package}\n  model {model}\n  annotation(experiment(StopTime = {NEW_STOP_TIME_S}, Interval = {NEW_INTERVAL_S}));\n  end {model};\n  annotation(uses(Modelica(version = \"4.0.0\")));\nend {package};\n"
        );
        match Document::open(&text) {
            Ok(d) => d,
            // `package` or `model` is not an identifier: fall back to the default names
            Err(_) => Document::new("Lab", "MyModel"),
        }
    }

    /// Opens Modelica text: parses it and picks its last model; refused with the line, the
    /// column and what is wrong on a syntax error, a file without a model, or a component of
    /// a class measbot does not know (in the model or its subsystems).
    pub fn open(text: &str) -> Result<Document, ImportError> {
        let file = modelica::parse(text).map_err(|e| ImportError {
            line: e.line,
            column: e.column,
            element: String::new(),
            problem: format!("syntax error: expected {}, found {}", e.expected, e.found),
        })?;
        let (class, _) = file.last_model().ok_or_else(|| ImportError {
            line: 0,
            column: 0,
            element: String::new(),
            problem: "the file has no model".into(),
        })?;
        Document::from_tree(file, &class)
    }

    /// A document over a parsed file, editing model `class` (a full path); checked as
    /// [`open`](Self::open) checks.
    pub fn from_tree(file: StoredDefinition, class: &str) -> Result<Document, ImportError> {
        let doc = Document {
            file,
            class: class.to_string(),
        };
        let Some(def) = doc.file.find_class(class) else {
            return Err(ImportError {
                line: 0,
                column: 0,
                element: class.to_string(),
                problem: "no such model in the file".into(),
            });
        };
        let mut seen = vec![class.to_string()];
        doc.check_types(class, def, &mut seen)?;
        Ok(doc)
    }

    /// Every component of `def` (full path `path`) and of the subsystems it uses resolves to
    /// a class measbot knows.
    fn check_types(&self, path: &str, def: &ClassDef, seen: &mut Vec<String>) -> Result<(), ImportError> {
        for c in def.components() {
            match resolve_type(&self.file, path, &c.type_path().to_string()) {
                Some(Resolved::Local(sub, sub_def)) if !seen.contains(&sub) => {
                    seen.push(sub.clone());
                    self.check_types(&sub, sub_def, seen)?;
                }
                Some(_) => {}
                // a class of measbot's MSL subset that only the equation compiler knows
                None if crate::compile::library().is_ok_and(|lib| lib.find_class(&c.type_path().to_string()).is_some()) => {}
                None => {
                    return Err(ImportError {
                        line: c.decl.pos.line,
                        column: c.decl.pos.column,
                        element: c.name().to_string(),
                        problem: format!(
                            "unknown class '{}' (measbot knows the MSL 4.0 classes of its palette, the Measbot package and the models of the file)",
                            c.type_path()
                        ),
                    })
                }
            }
        }
        Ok(())
    }

    /// The file's syntax tree.
    pub fn file(&self) -> &StoredDefinition {
        &self.file
    }

    /// The full path of the model being edited (`Lab.Motor`).
    pub fn class_path(&self) -> &str {
        &self.class
    }

    /// The Modelica text of the whole file.
    pub fn text(&self) -> String {
        modelica::print(&self.file)
    }

    /// The model being edited.
    pub(super) fn def(&self) -> &ClassDef {
        // `class` always names a class of `file`: set by `from_tree` and `open_subsystem`, kept
        // by every edit (none removes or renames the edited class)
        self.file.find_class(&self.class).unwrap_or_else(|| unreachable_class(&self.class))
    }

    pub(super) fn def_mut(&mut self) -> &mut ClassDef {
        let class = self.class.clone();
        match self.file.find_class_mut(&class) {
            Some(d) => d,
            None => unreachable_class(&class),
        }
    }

    /// Every model of the file with its full path, in file order.
    pub fn models(&self) -> Vec<String> {
        self.file
            .all_classes()
            .into_iter()
            .filter(|(_, c)| c.kind == ClassKind::Model)
            .map(|(p, _)| p)
            .collect()
    }

    /// Edits model `class` of the same file instead (a subsystem opened by a double-click).
    pub fn open_class(&mut self, class: &str) -> Result<(), EditError> {
        if self.file.find_class(class).is_none_or(|c| c.kind != ClassKind::Model) {
            return Err(EditError::new(class, "no such model in the file"));
        }
        self.class = class.to_string();
        Ok(())
    }

    /// The declared model parameters (`parameter Real Rhalf = 0.5`) and their values.
    pub fn model_parameters(&self) -> Vec<(String, Result<f64, String>)> {
        self.def()
            .parameter_values()
            .into_iter()
            .map(|(k, v)| (k, v.map_err(|e| e.to_string())))
            .collect()
    }

    /// The components of the diagram, in declaration order.
    pub fn components(&self) -> Vec<Placed> {
        let def = self.def();
        let env = self.def().parameter_values();
        let lookup = |name: &str| env.get(name).and_then(|v| v.as_ref().ok()).copied();
        let mut out = Vec::new();
        for (k, c) in def.components().into_iter().enumerate() {
            let kind = match resolve_type(&self.file, &self.class, &c.type_path().to_string()) {
                Some(Resolved::Table(t)) => Kind::Table(t),
                Some(Resolved::Local(path, _)) => Kind::Subsystem(path),
                _ => continue,
            };
            // a component without a Placement: a slot of a grid by its declaration's index, so
            // that placing one does not move the others
            let placement = Placement::from_annotation(c.annotation())
                .unwrap_or_else(|| Placement::at([-80.0 + 40.0 * (k % 5) as f64, 60.0 - 40.0 * (k / 5) as f64]));
            let (ports, params) = match &kind {
                Kind::Table(t) => (
                    t.ports
                        .iter()
                        .map(|(name, kind)| PortView {
                            name: name.to_string(),
                            kind: *kind,
                            position: placement.transform(t.port_position(name)),
                        })
                        .collect(),
                    t.params
                        .iter()
                        .map(|p| {
                            let expr = c.modifier(p.name);
                            let elements = p.array.then(|| match expr {
                                Some(e) => modelica::eval_elements(e, &lookup).map_err(|e| e.to_string()),
                                None => Ok(p.default.into_iter().collect()),
                            });
                            ParamView {
                                name: p.name.to_string(),
                                unit: p.unit.to_string(),
                                text: expr.map(modelica::print_expr),
                                elements,
                                value: match (expr, p.default) {
                                    _ if p.array => Err("an array: write its elements as {a, b, …}".into()),
                                    (Some(e), _) => modelica::eval(e, &lookup).map_err(|e| e.to_string()),
                                    (None, Some(d)) => Ok(d),
                                    (None, None) => Err("required: no default".into()),
                                },
                            }
                        })
                        .collect(),
                ),
                Kind::Subsystem(path) => {
                    let (ports, params) = self.subsystem_interface(path);
                    let sub_def = self.file.find_class(path);
                    // a parameter's unit: its own `unit`, else its SI type's
                    let unit_of = |name: &str| -> String {
                        let Some(decl) = sub_def.and_then(|d| d.component(name)) else {
                            return String::new();
                        };
                        match decl.decl.modification.as_ref().and_then(|m| m.value(&["unit"])) {
                            Some(Expr::String(s)) => s.value(),
                            _ => crate::compile::unit_of_type(&decl.type_path().to_string()).unwrap_or_default(),
                        }
                    };
                    (
                        ports
                            .into_iter()
                            .map(|(name, kind, icon)| PortView {
                                name,
                                kind,
                                position: placement.transform(icon),
                            })
                            .collect(),
                        params
                            .into_iter()
                            .map(|(name, default)| {
                                let expr = c.modifier(&name);
                                ParamView {
                                    unit: unit_of(&name),
                                    elements: None,
                                    text: expr.map(modelica::print_expr),
                                    value: match expr {
                                        Some(e) => modelica::eval(e, &lookup).map_err(|e| e.to_string()),
                                        None => default,
                                    },
                                    name,
                                }
                            })
                            .collect(),
                    )
                }
            };
            // a connector of this model (a subsystem's own port) is itself the port
            let ports = if let Kind::Table(MslClass {
                role: ClassRole::Connector(k),
                ..
            }) = &kind
            {
                vec![PortView {
                    name: String::new(),
                    kind: *k,
                    position: placement.centre(),
                }]
            } else {
                ports
            };
            out.push(Placed {
                name: c.name().to_string(),
                type_name: c.type_path().to_string(),
                kind,
                placement,
                ports,
                params,
            });
        }
        out
    }

    /// The connector class (`Modelica.Electrical.Analog.Interfaces.NegativePin`) port `port`
    /// of component `c` is declared with: in its library class (`Resistor.n` is a
    /// `NegativePin`, `Fixed.flange` a `Flange_b`) or, for a subsystem, in its model; `None`
    /// for a connector component (which is itself the port) or a port it does not declare.
    pub(super) fn port_connector_class(&self, c: &Placed, port: &str) -> Option<&'static str> {
        let mut class = None;
        let mut found = |name: &str, t: &'static MslClass| {
            if class.is_none() && name == port && matches!(t.role, ClassRole::Connector(_)) {
                class = Some(t.path);
            }
        };
        match &c.kind {
            Kind::Table(MslClass {
                role: ClassRole::Connector(_),
                ..
            }) => return None,
            Kind::Table(t) => library_connectors(t.path, "", &mut found),
            Kind::Subsystem(path) => {
                let def = self.file.find_class(path)?;
                for ext in def.extends() {
                    library_connectors(&ext.base.to_string(), path, &mut found);
                }
                for d in def.components() {
                    if let Some(Resolved::Table(t)) = resolve_type(&self.file, path, &d.type_path().to_string()) {
                        found(d.name(), t);
                    }
                }
            }
        }
        class
    }

    /// The connectors of subsystem `path` (name, kind, position on its icon) and its
    /// parameters (name, default value). Connectors with an `iconTransformation` sit where it
    /// says; the others on the left (`…_a`, `PositivePin`, `Pin`) or the right (`…_b`,
    /// `NegativePin`), spread evenly.
    pub(super) fn subsystem_interface(&self, path: &str) -> (Vec<SubsystemPort>, Vec<SubsystemParam>) {
        let Some(def) = self.file.find_class(path) else {
            return (Vec::new(), Vec::new());
        };
        let mut ports: Vec<(String, PortKind, Option<[f64; 2]>, bool)> = Vec::new();
        // connectors inherited from the MSL interfaces a student's class extends (OnePort's p, n)
        for ext in def.extends() {
            library_connectors(&ext.base.to_string(), path, &mut |name, t| {
                if let ClassRole::Connector(kind) = t.role {
                    let left = !(t.path.ends_with("_b") || t.path.ends_with("NegativePin"));
                    if !ports.iter().any(|p| p.0 == name) {
                        ports.push((name.to_string(), kind, None, left));
                    }
                }
            });
        }
        // a conditional connector (`support if useSupport`) is not drawn: MSL's default is off
        for c in def.components().into_iter().filter(|c| c.decl.condition.is_none()) {
            if let Some(Resolved::Table(t)) = resolve_type(&self.file, path, &c.type_path().to_string()) {
                if let ClassRole::Connector(kind) = t.role {
                    let icon = icon_origin(c.annotation());
                    let left = !(t.path.ends_with("_b") || t.path.ends_with("NegativePin"));
                    ports.push((c.name().to_string(), kind, icon, left));
                }
            }
        }
        let count = |left: bool| ports.iter().filter(|p| p.3 == left && p.2.is_none()).count();
        let (n_left, n_right) = (count(true), count(false));
        let (mut k_left, mut k_right) = (0, 0);
        let ports = ports
            .into_iter()
            .map(|(name, kind, icon, left)| {
                let at = icon.unwrap_or_else(|| {
                    let (k, n) = if left {
                        k_left += 1;
                        (k_left, n_left)
                    } else {
                        k_right += 1;
                        (k_right, n_right)
                    };
                    let y = ICON_HALF - 2.0 * ICON_HALF * k as f64 / (n + 1) as f64;
                    [if left { -ICON_HALF } else { ICON_HALF }, y]
                });
                (name, kind, at)
            })
            .collect();
        let params = def
            .parameter_values()
            .into_iter()
            .map(|(k, v)| (k, v.map_err(|e| e.to_string())))
            .collect();
        (ports, params)
    }

    /// The component named `name`.
    pub fn component(&self, name: &str) -> Option<Placed> {
        self.components().into_iter().find(|c| c.name == name)
    }

    /// The connections of the diagram, in equation order.
    pub fn wires(&self) -> Vec<Wire> {
        let comps = self.components();
        let at = |r: &ComponentRef| -> Option<[f64; 2]> {
            let name = r.as_name()?;
            let (c, p) = match comps.iter().find(|c| c.name == name) {
                Some(c) => (c, ""),
                None => {
                    let (c, p) = name.rsplit_once('.')?;
                    (comps.iter().find(|k| k.name == c)?, p)
                }
            };
            c.port(p).map(|p| p.position)
        };
        let bodies = bodies(&comps);
        self.def()
            .connections()
            .iter()
            .enumerate()
            .map(|(index, k)| {
                let ends = [at(k.a), at(k.b)];
                // the file's line as it is; without one, a line routed around the bodies for
                // the drawing (nothing is written: OMEdit too writes a line only when one is drawn)
                let points = match (k.line_points(), ends) {
                    (Some(p), _) if p.len() >= 2 => p,
                    (_, [Some(a), Some(b)]) => route_among(&bodies, a, b),
                    _ => Vec::new(),
                };
                Wire {
                    index,
                    a: k.a.to_string(),
                    b: k.b.to_string(),
                    points,
                }
            })
            .collect()
    }
}

impl Document {
    /// A line from port position `a` to port position `b` routed around the components' bodies
    /// ([`routing`](super::routing)): what a newly drawn connection, or one of a moved
    /// component, is given as its `Line(points = …)` (as OMEdit writes a line for each
    /// connection it draws).
    pub fn route_points(&self, a: [f64; 2], b: [f64; 2]) -> Vec<[f64; 2]> {
        route_among(&bodies(&self.components()), a, b)
    }
}

/// The bodies of `comps`, in order.
fn bodies(comps: &[Placed]) -> Vec<Body> {
    comps
        .iter()
        .map(|c| Body::around(c.placement.centre(), c.placement.half_size()))
        .collect()
}

/// A line from `a` to `b` around `bodies`; each end on the body that holds it (the nearest
/// centre, when bodies overlap), or on none (a connector of the model itself).
fn route_among(bodies: &[Body], a: [f64; 2], b: [f64; 2]) -> Vec<[f64; 2]> {
    let end = |p: [f64; 2]| End {
        at: p,
        body: bodies
            .iter()
            .enumerate()
            .filter(|(_, q)| q.holds(p, 1e-6))
            .min_by(|(_, q), (_, r)| centre_distance(q, p).total_cmp(&centre_distance(r, p)))
            .map(|(k, _)| k),
    };
    routing::route(end(a), end(b), bodies)
}

fn centre_distance(b: &Body, p: [f64; 2]) -> f64 {
    ((b.lo[0] + b.hi[0]) / 2.0 - p[0]).hypot((b.lo[1] + b.hi[1]) / 2.0 - p[1])
}

/// The `iconTransformation`'s origin of a connector's annotation.
fn icon_origin(annotation: Option<&Modification>) -> Option<[f64; 2]> {
    let t = annotation?.find(&["Placement", "iconTransformation"])?.modification.as_ref()?;
    let none = |_: &str| None;
    match t.value(&["origin"]) {
        Some(Expr::Array(xy)) if xy.len() == 2 => Some([modelica::eval(&xy[0], &none).ok()?, modelica::eval(&xy[1], &none).ok()?]),
        _ => {
            let p = t.value(&["extent"])?.to_points()?;
            (p.len() == 2).then(|| [(p[0][0] + p[1][0]) / 2.0, (p[0][1] + p[1][1]) / 2.0])
        }
    }
}

#[cold]
fn unreachable_class(class: &str) -> ! {
    // an invariant of `Document`, not a user path: every constructor checks the class exists
    panic!("the edited class {class} is missing from the document")
}

/// Calls `found` with each unconditional connector of the class `base` of measbot's MSL subset
/// (written in class `context`; followed through its own extends) whose class the importer's
/// table knows: what a student's class inherits when it extends an MSL interface.
fn library_connectors(base: &str, context: &str, found: &mut dyn FnMut(&str, &'static MslClass)) {
    let Ok(lib) = crate::compile::library() else { return };
    // the base as written, or relative to the enclosing packages of `context`
    let mut scope = context.to_string();
    let full = loop {
        let candidate = if scope.is_empty() {
            base.to_string()
        } else {
            format!("{scope}.{base}")
        };
        if lib.find_class(&candidate).is_some() {
            break candidate;
        }
        if scope.is_empty() {
            return;
        }
        scope = scope.rsplit_once('.').map_or(String::new(), |(p, _)| p.to_string());
    };
    let Some(def) = lib.find_class(&full) else { return };
    for ext in def.extends() {
        library_connectors(&ext.base.to_string(), &full, found);
    }
    for c in def.components() {
        if c.decl.condition.is_some() {
            continue;
        }
        let written = c.type_path().to_string();
        let mut scope = full.clone();
        loop {
            let candidate = if scope.is_empty() {
                written.clone()
            } else {
                format!("{scope}.{written}")
            };
            if let Some(t) = crate::modelica::msl::lookup(&candidate) {
                found(c.name(), t);
                break;
            }
            if scope.is_empty() {
                break;
            }
            scope = scope.rsplit_once('.').map_or(String::new(), |(p, _)| p.to_string());
        }
    }
}
