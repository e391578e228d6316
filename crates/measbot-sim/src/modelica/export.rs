//! Export: a [`Network`] → Modelica text (through the syntax tree and [`print`](fn@super::print)),
//! loadable as it is by a Modelica tool with MSL 4.0: `package Measbot` holds the measbot-own
//! classes the model uses ([`super::msl::MEASBOT_PACKAGE`]) and the system model, whose
//! components are MSL classes with their parameters as modifiers, `connect` equations with
//! `Line` annotations, `Placement` annotations laid out left to right (source, motor, belt,
//! screw, spring, arm, as in the lab's Figure 1.3) and `experiment(StopTime, Interval)`.
//!
//! # Names
//!
//! A measbot component name becomes a Modelica identifier by [`identifier`]: every character
//! that is not a letter, digit or `_` becomes `_`, runs of `_` collapse, a trailing `_` is
//! dropped and a leading digit gets a `_` before it (`motor.R` → `motor_R`,
//! `belt.small_disc.gear` → `belt_small_disc_gear`, `motor.L(i)` → `motor_L_i`; the arm's mass
//! stays `arm`). Names that collide get `_2`, `_3`, …. The model stays flat (no subsystems),
//! so the imported names are these identifiers and a second export writes the same text. The
//! tachometer probe `tacho.voltage` becomes a `Measbot.Tachometer` named `tacho`.
//!
//! Signs: measbot's current source drives its loop current out of its pin `p`; MSL's
//! `StepCurrent` drives `i` from `p` through itself to `n`, so the export connects the MSL
//! source's `n` where measbot's `p` was. Gravity is a `ConstantForce` with
//! `f_constant = −m·g` (MSL's flange.f = −f_constant pushes the arm with f_constant).

use super::ast::*;
use super::lookup::Experiment;
use super::msl::MEASBOT_PACKAGE;
use crate::compose::{Network, ProbeKind};
use crate::elements::{Block, Component, Domain, Inductor, Source, SpringLaw};
use crate::error::SimError;
use crate::scenario::Run;
use std::collections::HashMap;

/// A Modelica identifier for a measbot component name (see the [module documentation](self)).
pub fn identifier(name: &str) -> String {
    let mut s = String::with_capacity(name.len());
    for c in name.chars() {
        let c = if c.is_ascii_alphanumeric() { c } else { '_' };
        if c == '_' && (s.ends_with('_') || s.is_empty()) {
            continue;
        }
        s.push(c);
    }
    while s.ends_with('_') {
        s.pop();
    }
    if s.is_empty() {
        s.push_str("component");
    }
    if s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    // a reserved word, or `time` (the built-in variable), would not name a component
    if super::lexer::is_keyword(&s) || s == "time" {
        s.push('_');
    }
    s
}

/// Whether `name` is a valid Modelica identifier for a component: a letter or `_`, then
/// letters, digits and `_` (ASCII), and neither a reserved word nor `time`.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !super::lexer::is_keyword(name)
        && name != "time"
}

/// `robot-current-step` → `RobotCurrentStep`.
pub fn model_name(scenario: &str) -> String {
    let mut out = String::new();
    for part in scenario.split(|c: char| !c.is_ascii_alphanumeric()).filter(|p| !p.is_empty()) {
        let mut chars = part.chars();
        if let Some(f) = chars.next() {
            out.push(f.to_ascii_uppercase());
            out.extend(chars);
        }
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'M');
    }
    out
}

/// One exported component: its identifier, class path, modifiers and ports (MSL name of each
/// measbot port).
struct Exported {
    name: String,
    class: &'static str,
    mods: Vec<(&'static str, f64)>,
    /// Array modifiers (`TransferFunction.b = {1, 2}`).
    arrays: Vec<(&'static str, Vec<f64>)>,
}

/// An MSL class path and the modifiers (parameter name, value) of one exported component.
type ClassAndModifiers = (&'static str, Vec<(&'static str, f64)>);

/// The MSL (or Measbot) class of a network component with its modifiers.
fn class_of(c: &Component) -> Result<ClassAndModifiers, String> {
    Ok(match c {
        Component::Inertia(i) => ("Modelica.Mechanics.Rotational.Components.Inertia", vec![("J", i.inertia)]),
        Component::Mass(m) => ("Modelica.Mechanics.Translational.Components.Mass", vec![("m", m.mass)]),
        Component::Damper(d) => (
            match d.domain {
                Domain::Rotational => "Modelica.Mechanics.Rotational.Components.Damper",
                Domain::Translational => "Modelica.Mechanics.Translational.Components.Damper",
            },
            vec![("d", d.damping)],
        ),
        Component::Spring(s) => match (s.law, s.domain) {
            (SpringLaw::Linear { stiffness }, d) if s.damping == 0.0 => (
                match d {
                    Domain::Rotational => "Modelica.Mechanics.Rotational.Components.Spring",
                    Domain::Translational => "Modelica.Mechanics.Translational.Components.Spring",
                },
                vec![("c", stiffness)],
            ),
            (SpringLaw::Linear { stiffness }, d) => (
                match d {
                    Domain::Rotational => "Modelica.Mechanics.Rotational.Components.SpringDamper",
                    Domain::Translational => "Modelica.Mechanics.Translational.Components.SpringDamper",
                },
                vec![("c", stiffness), ("d", s.damping)],
            ),
            (SpringLaw::Tangent { stiffness, period_m }, Domain::Translational) => {
                ("Measbot.TanSpring", vec![("c", stiffness), ("w", period_m), ("d", s.damping)])
            }
            (SpringLaw::Tangent { .. }, Domain::Rotational) => return Err("a rotational tangent spring has no Modelica class".into()),
            (
                SpringLaw::ElastoGap {
                    stiffness,
                    damping,
                    s_rel0,
                },
                Domain::Translational,
            ) => (
                "Modelica.Mechanics.Translational.Components.ElastoGap",
                vec![("c", stiffness), ("d", damping), ("s_rel0", s_rel0)],
            ),
            (SpringLaw::ElastoGap { .. }, Domain::Rotational) => {
                return Err("a rotational gap has no Modelica class here (MSL's is ElastoBacklash)".into())
            }
        },
        Component::Rigid(r) => match r.domain {
            Domain::Translational => ("Modelica.Mechanics.Translational.Components.Rod", vec![]),
            Domain::Rotational => ("Modelica.Mechanics.Rotational.Components.IdealGear", vec![("ratio", 1.0)]),
        },
        Component::IdealGearR2T(g) => (
            "Modelica.Mechanics.Translational.Components.IdealGearR2T",
            vec![("ratio", g.ratio_rad_per_m)],
        ),
        Component::IdealGear(g) => ("Modelica.Mechanics.Rotational.Components.IdealGear", vec![("ratio", g.ratio)]),
        Component::Fixed(f) => (
            match f.domain {
                Domain::Rotational => "Modelica.Mechanics.Rotational.Components.Fixed",
                Domain::Translational => "Modelica.Mechanics.Translational.Components.Fixed",
            },
            vec![],
        ),
        Component::ConstantForce(f) => match f.domain {
            Domain::Rotational => (
                "Modelica.Mechanics.Rotational.Sources.ConstantTorque",
                vec![("tau_constant", f.force)],
            ),
            Domain::Translational => (
                "Modelica.Mechanics.Translational.Sources.ConstantForce",
                vec![("f_constant", f.force)],
            ),
        },
        Component::Resistor(r) => ("Modelica.Electrical.Analog.Basic.Resistor", vec![("R", r.resistance)]),
        Component::Inductor(Inductor::Linear { inductance, .. }) => ("Modelica.Electrical.Analog.Basic.Inductor", vec![("L", *inductance)]),
        Component::Inductor(Inductor::Nonlinear { k1, k2, k3, .. }) => {
            ("Measbot.SaturatingInductor", vec![("k1", *k1), ("k2", *k2), ("k3", *k3)])
        }
        Component::Emf(e) => ("Modelica.Electrical.Analog.Basic.RotationalEMF", vec![("k", e.constant)]),
        Component::Ground(_) => ("Modelica.Electrical.Analog.Basic.Ground", vec![]),
        Component::Source(Source::Voltage(s)) => (
            "Modelica.Electrical.Analog.Sources.StepVoltage",
            vec![("V", s.after - s.before), ("offset", s.before), ("startTime", s.time)],
        ),
        Component::Source(Source::Current(s)) => (
            "Modelica.Electrical.Analog.Sources.StepCurrent",
            vec![("I", s.after - s.before), ("offset", s.before), ("startTime", s.time)],
        ),
        Component::Source(Source::PiController {
            reference,
            kp,
            ki,
            voltage_limit,
        }) => (
            "Measbot.PIController",
            vec![
                ("Kp", *kp),
                ("Ki", *ki),
                ("Umax", *voltage_limit),
                ("I", reference.after - reference.before),
                ("offset", reference.before),
                ("startTime", reference.time),
            ],
        ),
        Component::Source(Source::SignalVoltage) => ("Modelica.Electrical.Analog.Sources.SignalVoltage", vec![]),
        Component::Source(Source::SignalCurrent) => ("Modelica.Electrical.Analog.Sources.SignalCurrent", vec![]),
        Component::Block(b) => match b {
            Block::Integrator { k, y_start } => ("Modelica.Blocks.Continuous.Integrator", vec![("k", *k), ("y_start", *y_start)]),
            Block::Gain { k } => ("Modelica.Blocks.Math.Gain", vec![("k", *k)]),
            Block::Add { k1, k2 } => ("Modelica.Blocks.Math.Add", vec![("k1", *k1), ("k2", *k2)]),
            Block::Add3 { k1, k2, k3 } => ("Modelica.Blocks.Math.Add3", vec![("k1", *k1), ("k2", *k2), ("k3", *k3)]),
            Block::Feedback => ("Modelica.Blocks.Math.Feedback", vec![]),
            Block::Product => ("Modelica.Blocks.Math.Product", vec![]),
            Block::Sin => ("Modelica.Blocks.Math.Sin", vec![]),
            Block::Constant { k } => ("Modelica.Blocks.Sources.Constant", vec![("k", *k)]),
            Block::Step {
                height,
                offset,
                start_time,
            } => (
                "Modelica.Blocks.Sources.Step",
                vec![("height", *height), ("offset", *offset), ("startTime", *start_time)],
            ),
            Block::Limiter { u_max, u_min } => ("Modelica.Blocks.Nonlinear.Limiter", vec![("uMax", *u_max), ("uMin", *u_min)]),
            Block::TransferFunction { .. } => ("Modelica.Blocks.Continuous.TransferFunction", vec![]),
            Block::Scope => ("Measbot.Scope", vec![]),
        },
        Component::MotionSensor(m) => (
            match (m.domain, m.velocity) {
                (Domain::Rotational, true) => "Modelica.Mechanics.Rotational.Sensors.SpeedSensor",
                (Domain::Rotational, false) => "Modelica.Mechanics.Rotational.Sensors.AngleSensor",
                (Domain::Translational, true) => "Modelica.Mechanics.Translational.Sensors.SpeedSensor",
                (Domain::Translational, false) => "Modelica.Mechanics.Translational.Sensors.PositionSensor",
            },
            vec![],
        ),
        Component::SignalForce(f) => (
            match f.domain {
                Domain::Rotational => "Modelica.Mechanics.Rotational.Sources.Torque",
                Domain::Translational => "Modelica.Mechanics.Translational.Sources.Force",
            },
            vec![],
        ),
        Component::CurrentSensor(_) => ("Modelica.Electrical.Analog.Sensors.CurrentSensor", vec![]),
    })
}

fn num(v: f64) -> Expr {
    Expr::number(v)
}

fn points(ps: &[[f64; 2]]) -> Expr {
    Expr::Array(ps.iter().map(|p| Expr::Array(vec![num(p[0]), num(p[1])])).collect())
}

/// The Modelica text of network `net` as model `Measbot.<model>` (an identifier), with the
/// experiment `experiment` (StopTime, Interval); see the [module documentation](self).
/// Refused (naming the component): an element without a Modelica class (a rotational
/// tangent spring).
pub fn export_network(net: &Network, model: &str, experiment: Option<Experiment>) -> Result<String, SimError> {
    Ok(super::print(&export_tree(net, model, experiment)?))
}

/// The syntax tree [`export_network`] prints.
pub fn export_tree(net: &Network, model: &str, experiment: Option<Experiment>) -> Result<StoredDefinition, SimError> {
    let mut ids: HashMap<String, String> = HashMap::new();
    let mut used: Vec<String> = Vec::new();
    let unique = |name: &str, used: &mut Vec<String>| {
        let base = identifier(name);
        let mut id = base.clone();
        let mut k = 2;
        while used.contains(&id) {
            id = format!("{base}_{k}");
            k += 1;
        }
        used.push(id.clone());
        id
    };
    let mut comps: Vec<Exported> = Vec::new();
    let mut current_sources: Vec<String> = Vec::new();
    for (name, c) in net.components() {
        let (class, mods) = class_of(c).map_err(|e| SimError::invalid_model(name, e))?;
        let arrays = match c {
            Component::Block(Block::TransferFunction { b, a }) => vec![("b", b.clone()), ("a", a.clone())],
            _ => Vec::new(),
        };
        let id = unique(name, &mut used);
        if matches!(c, Component::Source(Source::Current(_) | Source::SignalCurrent)) {
            current_sources.push(id.clone());
        }
        ids.insert(name.to_string(), id.clone());
        comps.push(Exported {
            name: id,
            class,
            mods,
            arrays,
        });
    }
    // tachometers
    let mut tacho_links: Vec<(String, String)> = Vec::new();
    for p in net.probes() {
        if let ProbeKind::Tachometer {
            port,
            gradient,
            ripple,
            cycles_per_rev,
        } = &p.kind
        {
            let base = p.name.rsplit_once('.').map_or(p.name.as_str(), |x| x.0);
            let id = unique(base, &mut used);
            comps.push(Exported {
                name: id.clone(),
                class: "Measbot.Tachometer",
                mods: vec![("k", *gradient), ("r", *ripple), ("n", *cycles_per_rev)],
                arrays: Vec::new(),
            });
            tacho_links.push((port.clone(), format!("{id}.flange")));
        }
    }
    let port_ref = |measbot_port: &str| -> String {
        let (comp, port) = measbot_port.rsplit_once('.').unwrap_or((measbot_port, ""));
        let id = ids.get(comp).cloned().unwrap_or_else(|| identifier(comp));
        let port = if current_sources.contains(&id) {
            match port {
                "p" => "n",
                "n" => "p",
                p => p,
            }
        } else {
            port
        };
        format!("{id}.{port}")
    };
    let mut links: Vec<(String, String)> = net.connections().map(|(a, b)| (port_ref(&a), port_ref(&b))).collect();
    links.extend(tacho_links.iter().map(|(a, b)| (port_ref(a), b.clone())));
    let origin = layout(&comps, &links);
    let mut elements: Vec<Element> = Vec::new();
    for c in &comps {
        let o = origin.get(&c.name).copied().unwrap_or([0.0, 0.0]);
        let placement = Modification {
            args: vec![Arg::nested(
                "Placement",
                vec![Arg::nested(
                    "transformation",
                    vec![
                        Arg::value("origin", points(&[o]).array_first()),
                        Arg::value("extent", points(&[[-10.0, -10.0], [10.0, 10.0]])),
                    ],
                )],
            )],
        };
        elements.push(Element::Component(ComponentClause {
            pos: Pos::default(),
            element_prefixes: ElementPrefixes::default(),
            flow: FlowPrefix::None,
            variability: Variability::Continuous,
            causality: Causality::None,
            type_path: Path::new(c.class),
            dims: vec![],
            components: vec![ComponentDecl {
                pos: Pos::default(),
                name: c.name.clone(),
                dims: vec![],
                modification: (!c.mods.is_empty() || !c.arrays.is_empty()).then(|| Modification {
                    args: c
                        .mods
                        .iter()
                        .map(|(n, v)| Arg::value(n, num(*v)))
                        .chain(
                            c.arrays
                                .iter()
                                .map(|(n, v)| Arg::value(n, Expr::Array(v.iter().map(|x| num(*x)).collect()))),
                        )
                        .collect(),
                }),
                binding: None,
                condition: None,
                description: None,
                annotation: Some(placement),
            }],
        }));
    }
    let mut equations = Vec::new();
    for (a, b) in links {
        let at = |r: &str| {
            let (c, p) = r.rsplit_once('.').unwrap_or((r, ""));
            let o = origin.get(c).copied().unwrap_or([0.0, 0.0]);
            // the icon spans ±100, the placement's extent ±10
            let d = comps
                .iter()
                .find(|e| e.name == c)
                .and_then(|e| super::msl::lookup(e.class))
                .map_or([0.0, 0.0], |k| k.port_position(p));
            [o[0] + d[0] / 10.0, o[1] + d[1] / 10.0]
        };
        let electrical = matches!(b.rsplit('.').next(), Some("p" | "n"));
        let mut line = vec![Arg::value("points", points(&orthogonal_route(at(&a), at(&b))))];
        if electrical {
            line.push(Arg::value(
                "color",
                Expr::Array(vec![Expr::integer(0), Expr::integer(0), Expr::integer(255)]),
            ));
        }
        equations.push(Equation {
            pos: Pos::default(),
            kind: EquationKind::Connect(ComponentRef::new(&a), ComponentRef::new(&b)),
            description: None,
            annotation: Some(Modification {
                args: vec![Arg::nested("Line", line)],
            }),
        });
    }
    let mut exp_args = Vec::new();
    if let Some(e) = experiment {
        for (n, v) in [
            ("StartTime", e.start_time),
            ("StopTime", e.stop_time),
            ("Tolerance", e.tolerance),
            ("Interval", e.interval),
        ] {
            if let Some(v) = v {
                exp_args.push(Arg::value(n, num(v)));
            }
        }
    }
    let system = ClassDef {
        pos: Pos::default(),
        element_prefixes: ElementPrefixes::default(),
        prefixes: ClassPrefixes::default(),
        kind: ClassKind::Model,
        name: model.to_string(),
        description: None,
        body: ClassBody::Long(vec![Section::Public(elements), Section::Equations { initial: false, equations }]),
        annotation: (!exp_args.is_empty()).then(|| Modification {
            args: vec![Arg::nested("experiment", exp_args)],
        }),
    };
    let lib = super::parse(MEASBOT_PACKAGE).map_err(|e| SimError::invalid_model("package Measbot", e.to_string()))?;
    let mut package = lib
        .classes
        .into_iter()
        .next()
        .ok_or_else(|| SimError::invalid_model("package Measbot", "empty"))?;
    let own: Vec<ClassDef> = package
        .classes()
        .filter(|k| comps.iter().any(|c| c.class.strip_prefix("Measbot.") == Some(k.name.as_str())))
        .cloned()
        .collect();
    let mut els: Vec<Element> = own.into_iter().map(Element::Class).collect();
    els.push(Element::Class(system));
    package.body = ClassBody::Long(vec![Section::Public(els)]);
    Ok(StoredDefinition {
        within: None,
        classes: vec![package],
        comments: Vec::new(),
    })
}

/// A line from `a` to `b` of horizontal and vertical segments: straight when they share an x
/// or a y, else over, across at the middle and over again.
pub fn orthogonal_route(a: [f64; 2], b: [f64; 2]) -> Vec<[f64; 2]> {
    if a[0] == b[0] || a[1] == b[1] {
        return vec![a, b];
    }
    let mid = (a[0] + b[0]) / 2.0;
    vec![a, [mid, a[1]], [mid, b[1]], b]
}

/// Diagram units between the columns of the layout.
const LAYOUT_STEP: f64 = 40.0;
/// Diagram units between its rows.
const ROW_STEP: f64 = 30.0;

/// Where each exported component goes: the chain that carries the power (source, motor,
/// belt, screw, spring, arm) left to right in the order the connections reach it from the
/// first component, as in the lab's Figure 1.3; supports (`Fixed`, `Ground`, constant forces,
/// sensors) and what only ties a chain component to a support (a friction damper to the
/// frame) hang below the chain component they belong to.
fn layout(comps: &[Exported], links: &[(String, String)]) -> HashMap<String, [f64; 2]> {
    let head = |r: &str| r.split('.').next().unwrap_or(r).to_string();
    let neighbours = |n: &str| -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        for (a, b) in links {
            for (x, y) in [(head(a), head(b)), (head(b), head(a))] {
                if x == n && y != n && !v.contains(&y) {
                    v.push(y);
                }
            }
        }
        v
    };
    let support = |c: &Exported| {
        c.class.ends_with(".Fixed")
            || c.class.ends_with(".Ground")
            || c.class.ends_with(".ConstantForce")
            || c.class.ends_with(".ConstantTorque")
            || c.class.ends_with(".Tachometer")
    };
    let is_support = |n: &str| comps.iter().any(|c| c.name == n && support(c));
    // a hanger ties one chain component to supports only
    let is_hanger = |c: &Exported| {
        let nb = neighbours(&c.name);
        !support(c)
            && nb.iter().any(|n| is_support(n))
            && nb.iter().filter(|n| !is_support(n)).count() <= 1
            && !c.class.contains(".Sources.")
    };
    let mut main: Vec<&Exported> = comps.iter().filter(|c| !support(c) && !is_hanger(c)).collect();
    // the chain starts at the source, where the power comes from
    let source =
        |c: &&Exported| c.class.contains(".Sources.Step") || c.class.contains(".Sources.Constant") || c.class == "Measbot.PIController";
    if let Some(k) = main.iter().position(source) {
        let s = main.remove(k);
        main.insert(0, s);
    }
    let mut column: HashMap<String, usize> = HashMap::new();
    let mut next_column = 0usize;
    // the power's path first, one column each: from the source's pin through each two-port
    // (in at one port, out at the other: p → n, flange_a → flange_b, flangeR → flangeT), the
    // EMF turning it from the circuit to its flange
    if let Some(first) = main.first() {
        let is_main = |n: &str| main.iter().any(|c| c.name == n);
        let partner = |class: &str, port: &str| -> Option<&'static str> {
            Some(match port {
                "p" if class.ends_with(".RotationalEMF") => "flange",
                "p" => "n",
                "n" => "p",
                "flange_a" => "flange_b",
                "flange_b" => "flange_a",
                "flangeR" => "flangeT",
                "flangeT" => "flangeR",
                _ => return None,
            })
        };
        let class_of = |n: &str| comps.iter().find(|c| c.name == n).map_or("", |c| c.class);
        // a voltage source drives its current out of p; MSL's current sources out of n
        let start = if first.class.contains("Current") && first.class.contains(".Sources.") {
            "n"
        } else if first.class.contains(".Sources.") || first.class == "Measbot.PIController" {
            "p"
        } else {
            "flange_b"
        };
        let mut at = (first.name.clone(), start);
        column.insert(at.0.clone(), 0);
        next_column = 1;
        loop {
            let here = format!("{}.{}", at.0, at.1);
            let next = links.iter().find_map(|(a, b)| {
                let other = if *a == here {
                    b
                } else if *b == here {
                    a
                } else {
                    return None;
                };
                let (c, p) = other.rsplit_once('.')?;
                (is_main(c) && !column.contains_key(c)).then(|| (c.to_string(), p.to_string()))
            });
            let Some((c, p)) = next else { break };
            column.insert(c.clone(), next_column);
            next_column += 1;
            let Some(out) = partner(class_of(&c), &p) else { break };
            at = (c, out);
        }
    }
    for start in &main {
        if column.contains_key(&start.name) {
            continue;
        }
        let base = next_column;
        let mut queue = std::collections::VecDeque::from([(start.name.clone(), base)]);
        column.insert(start.name.clone(), base);
        // what the path reached spreads to its neighbours too
        queue.extend(column.iter().map(|(n, k)| (n.clone(), *k)));
        while let Some((n, k)) = queue.pop_front() {
            next_column = next_column.max(k + 1);
            for m in neighbours(&n) {
                if main.iter().any(|c| c.name == m) && !column.contains_key(&m) {
                    column.insert(m.clone(), k + 1);
                    queue.push_back((m, k + 1));
                }
            }
        }
    }
    let mut origin: HashMap<String, [f64; 2]> = HashMap::new();
    let mut filled: HashMap<usize, usize> = HashMap::new();
    for c in &main {
        let k = column[&c.name];
        let row = filled.entry(k).or_insert(0);
        origin.insert(c.name.clone(), [LAYOUT_STEP * k as f64, -ROW_STEP * *row as f64]);
        *row += 1;
    }
    // hangers, then supports, below what they hang on (free columns to the right otherwise)
    for pass in 0..2 {
        for c in comps.iter().filter(|c| if pass == 0 { is_hanger(c) } else { support(c) }) {
            let anchor = neighbours(&c.name)
                .into_iter()
                .find_map(|n| origin.get(&n).copied().map(|o| (n, o)));
            let (k, x) = match anchor {
                Some((_, o)) => ((o[0] / LAYOUT_STEP).round() as usize, o[0]),
                None => {
                    next_column += 1;
                    (next_column, LAYOUT_STEP * next_column as f64)
                }
            };
            let row = filled.entry(k).or_insert(0);
            origin.insert(c.name.clone(), [x, -ROW_STEP * *row as f64]);
            *row += 1;
        }
    }
    origin
}

trait ArrayFirst {
    fn array_first(self) -> Expr;
}
impl ArrayFirst for Expr {
    fn array_first(self) -> Expr {
        match self {
            Expr::Array(mut v) if !v.is_empty() => v.remove(0),
            e => e,
        }
    }
}

/// The Modelica text of a configured run: `robot::network(params, fidelity)` as
/// `Measbot.<CamelCase scenario name>` with `experiment(StopTime = t_end, Interval = dt)`.
/// Refused: a start at equilibrium (its nonzero start values are not exported yet).
pub fn export_run(run: &Run) -> Result<String, SimError> {
    if run.scenario == crate::scenario::Scenario::RobotDistanceMeasurement {
        return Err(SimError::invalid_model(
            "scenario robot-distance-measurement",
            "its speed reference switches when the contact sensor triggers (state events measbot's solver locates), which the exported component model cannot express: export robot-speed-control for the robot with its speed loop",
        ));
    }
    if run.fidelity.start == crate::robot::Start::Equilibrium {
        return Err(SimError::invalid_model(
            "fidelity.start=equilibrium",
            "the Modelica export writes a start at rest only (the equilibrium's start values are not exported yet)",
        ));
    }
    let net = crate::robot::network(&run.params, &run.fidelity)?;
    export_network(
        &net,
        &model_name(run.scenario.name()),
        Some(Experiment {
            start_time: None,
            stop_time: Some(run.t_end),
            tolerance: None,
            interval: Some(run.dt),
        }),
    )
}
