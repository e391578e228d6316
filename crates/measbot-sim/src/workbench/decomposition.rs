//! Check of the student's decomposition (Preparation 9, Tasks 3–7): which subsystem holds which
//! data-sheet element, what is missing, and what is connected where the lab's figure 1.3 and
//! its section 1.2 say otherwise.
//!
//! Figure 1.3 chains the robot's components: current source → motor → belt transmission →
//! screw → arm. Inside them (sections 1.2.2–1.2.5 and the hints of Tasks 1, 5 and 6):
//!
//! * motor: R_r + R_I, l_I, the EMF k_τ, the rotor J_m and its friction b_m to the frame;
//! * belt: the small disc J_1 (friction b_1) on the motor shaft, its IdealGearR2T 1/r_1 to the
//!   belt spring k_b, the large disc's IdealGearR2T 1/r_2, the large disc J_2 (friction b_2);
//! * screw and arm: the screw J_s on the large disc's shaft, its IdealGearR2T n_s, the spring
//!   k_a from the screw's nut to the arm m, the arm's friction b_a and its weight m·g.
//!
//! A component is taken for a data-sheet element by its class and its value (within 2 % of the
//! catalogue's, [`crate::params`]); one whose value differs is taken by its class and the
//! subsystem it sits in. The model is flattened by the one import
//! ([`crate::modelica::import_file`]), so connections through subsystem connectors count as
//! they do in the simulation.

use super::check::{Finding, Severity};
use super::document::Document;
use super::starters::BuildStep;
use crate::elements::Domain;
use crate::modelica::ast::StoredDefinition;
use crate::modelica::msl::ClassRole;
use crate::modelica::{import_file, resolve_type, ImportedModel, Resolved};
use crate::params::{info_for, ParamKey as K, Parameters};
use std::collections::BTreeMap;

/// A component of figure 1.3 that the lab models as a subsystem (the current source stays in
/// the top model).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Part {
    /// The DC motor (section 1.2.2, Tasks 1–4).
    Motor,
    /// The belt transmission (section 1.2.3, Task 5).
    Belt,
    /// The screw transmission and the robot arm (sections 1.2.4–1.2.5, Task 6).
    ScrewArm,
    /// The ideal current source in place of the current controller (section 1.2.1, Task 4).
    Source,
}

impl Part {
    /// The three subsystems of Preparation 9's plan, in figure 1.3's order.
    pub const SUBSYSTEMS: [Part; 3] = [Part::Motor, Part::Belt, Part::ScrewArm];

    /// Its name in words (`the belt transmission`).
    pub fn name(self) -> &'static str {
        match self {
            Part::Motor => "the motor",
            Part::Belt => "the belt transmission",
            Part::ScrewArm => "the screw and arm",
            Part::Source => "the current source",
        }
    }

    /// The name of its model in Preparation 9's plan (`Belt`).
    pub fn plan_class(self) -> &'static str {
        match self {
            Part::Motor => "Motor",
            Part::Belt => "Belt",
            Part::ScrewArm => "ScrewArm",
            Part::Source => "Robot",
        }
    }

    /// A part a model's name suggests (`Motor`, `myBelt`, `Screw_and_arm`).
    pub(super) fn from_name(class: &str) -> Option<Part> {
        let n = class.rsplit('.').next().unwrap_or(class).to_ascii_lowercase();
        if n.contains("belt") {
            Some(Part::Belt)
        } else if n.contains("screw") || n.contains("arm") {
            Some(Part::ScrewArm)
        } else if n.contains("motor") {
            Some(Part::Motor)
        } else {
            None
        }
    }
}

/// A data-sheet element of the robot (one component of the lab's model).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Element {
    /// Terminal resistance R_r + R_I (Resistor).
    Resistance,
    /// Armature inductance l_I (Inductor).
    Inductance,
    /// Torque constant k_τ (RotationalEMF).
    TorqueConstant,
    /// Rotor inertia J_m (Inertia).
    RotorInertia,
    /// Motor friction b_m (Damper to a Fixed).
    MotorFriction,
    /// Small disc inertia J_1.
    SmallDiscInertia,
    /// Small disc friction b_1.
    SmallDiscFriction,
    /// Small disc to belt, IdealGearR2T ratio 1/r_1.
    SmallDiscGear,
    /// Belt stiffness k_b (translational Spring).
    BeltStiffness,
    /// Large disc to belt, IdealGearR2T ratio 1/r_2.
    LargeDiscGear,
    /// Large disc inertia J_2.
    LargeDiscInertia,
    /// Large disc friction b_2.
    LargeDiscFriction,
    /// Screw inertia J_s.
    ScrewInertia,
    /// Screw ratio n_s (IdealGearR2T).
    ScrewGear,
    /// Arm spring k_a (translational Spring).
    ArmSpring,
    /// Arm mass m (Mass).
    ArmMass,
    /// Arm friction b_a (translational Damper to a Fixed).
    ArmFriction,
    /// The arm's weight m·g (ConstantForce).
    Gravity,
    /// The ideal current source (StepCurrent, 3.9 A).
    CurrentSource,
}

use Element as E;

impl Element {
    /// Every element, part by part in figure 1.3's order.
    pub const ALL: [Element; 19] = [
        E::Resistance,
        E::Inductance,
        E::TorqueConstant,
        E::RotorInertia,
        E::MotorFriction,
        E::SmallDiscInertia,
        E::SmallDiscFriction,
        E::SmallDiscGear,
        E::BeltStiffness,
        E::LargeDiscGear,
        E::LargeDiscInertia,
        E::LargeDiscFriction,
        E::ScrewInertia,
        E::ScrewGear,
        E::ArmSpring,
        E::ArmMass,
        E::ArmFriction,
        E::Gravity,
        E::CurrentSource,
    ];

    /// The part figure 1.3 puts it in.
    pub fn part(self) -> Part {
        match self {
            E::Resistance | E::Inductance | E::TorqueConstant | E::RotorInertia | E::MotorFriction => Part::Motor,
            E::SmallDiscInertia
            | E::SmallDiscFriction
            | E::SmallDiscGear
            | E::BeltStiffness
            | E::LargeDiscGear
            | E::LargeDiscInertia
            | E::LargeDiscFriction => Part::Belt,
            E::ScrewInertia | E::ScrewGear | E::ArmSpring | E::ArmMass | E::ArmFriction | E::Gravity => Part::ScrewArm,
            E::CurrentSource => Part::Source,
        }
    }

    /// Its catalogue entry and the words before the symbol.
    fn catalogue(self) -> (K, &'static str) {
        match self {
            E::Resistance => (K::MotorResistance, "terminal resistance"),
            E::Inductance => (K::MotorInductance, "armature inductance"),
            E::TorqueConstant => (K::MotorTorqueConstant, "EMF, torque constant"),
            E::RotorInertia => (K::MotorInertia, "rotor inertia"),
            E::MotorFriction => (K::MotorFriction, "motor friction"),
            E::SmallDiscInertia => (K::BeltSmallDiscInertia, "small disc inertia"),
            E::SmallDiscFriction => (K::BeltSmallDiscFriction, "small disc friction"),
            E::SmallDiscGear => (K::BeltSmallDiscRadius, "small disc's gear to the belt, ratio 1/"),
            E::BeltStiffness => (K::BeltStiffness, "belt stiffness"),
            E::LargeDiscGear => (K::BeltLargeDiscRadius, "large disc's gear to the belt, ratio 1/"),
            E::LargeDiscInertia => (K::BeltLargeDiscInertia, "large disc inertia"),
            E::LargeDiscFriction => (K::BeltLargeDiscFriction, "large disc friction"),
            E::ScrewInertia => (K::ScrewInertia, "screw inertia"),
            E::ScrewGear => (K::ScrewRatio, "screw's gear, ratio"),
            E::ArmSpring => (K::ArmSpringStiffness, "arm spring"),
            E::ArmMass => (K::ArmMass, "arm mass"),
            E::ArmFriction => (K::ArmFriction, "arm friction"),
            E::Gravity => (K::ArmMass, "arm's weight"),
            E::CurrentSource => (K::InputCurrent, "current source"),
        }
    }

    /// Its name with the lab's symbol (`belt stiffness k_b`, `small disc's gear to the belt,
    /// ratio 1/r_1`).
    pub fn name(self) -> String {
        let (key, words) = self.catalogue();
        match self {
            E::Gravity => format!("{words} m·g"),
            E::CurrentSource => format!("{words} ({} A step)", crate::params::fmt_num(info_for(key).value)),
            _ if words.ends_with('/') => format!("{words}{}", info_for(key).symbol),
            _ => format!("{words} {}", info_for(key).symbol),
        }
    }

    /// The MSL class the lab's hints name for it.
    pub fn class_hint(self) -> &'static str {
        match self {
            E::Resistance => "Resistor",
            E::Inductance => "Inductor",
            E::TorqueConstant => "RotationalEMF",
            E::RotorInertia | E::SmallDiscInertia | E::LargeDiscInertia | E::ScrewInertia => "Inertia",
            E::MotorFriction | E::SmallDiscFriction | E::LargeDiscFriction | E::ArmFriction => "Damper to a Fixed",
            E::SmallDiscGear | E::LargeDiscGear | E::ScrewGear => "IdealGearR2T",
            E::BeltStiffness | E::ArmSpring => "Spring",
            E::ArmMass => "Mass",
            E::Gravity => "ConstantForce",
            E::CurrentSource => "StepCurrent",
        }
    }

    /// Whether a component of class role `role` can be this element, and the parameter that
    /// carries its value.
    fn parameter(self, role: ClassRole) -> Option<&'static str> {
        use ClassRole as R;
        let rot = Domain::Rotational;
        let tr = Domain::Translational;
        match (self, role) {
            (E::Resistance, R::Resistor) => Some("R"),
            (E::Inductance, R::Inductor) => Some("L"),
            (E::Inductance, R::SaturatingInductor) => Some("k1"),
            (E::TorqueConstant, R::Emf) => Some("k"),
            (E::RotorInertia | E::SmallDiscInertia | E::LargeDiscInertia | E::ScrewInertia, R::Inertia) => Some("J"),
            (E::MotorFriction | E::SmallDiscFriction | E::LargeDiscFriction, R::Damper(d)) if d == rot => Some("d"),
            (E::SmallDiscGear | E::LargeDiscGear | E::ScrewGear, R::IdealGearR2T) => Some("ratio"),
            (E::BeltStiffness | E::ArmSpring, R::Spring(d) | R::SpringDamper(d)) if d == tr => Some("c"),
            (E::ArmSpring, R::TanSpring) => Some("c"),
            (E::ArmMass, R::Mass) => Some("m"),
            (E::ArmFriction, R::Damper(d)) if d == tr => Some("d"),
            (E::Gravity, R::ConstantForce(d)) if d == tr => Some("f_constant"),
            (E::CurrentSource, R::StepCurrent | R::ConstantCurrent) => Some("I"),
            (E::CurrentSource, R::SignalCurrent) => Some(""),
            _ => None,
        }
    }

    /// The data-sheet value of its parameter (magnitude; SI units): ratios 1/r, the weight m·g.
    pub fn datasheet_value(self, p: &Parameters) -> f64 {
        let (key, _) = self.catalogue();
        match self {
            E::SmallDiscGear | E::LargeDiscGear => 1.0 / p.get(key),
            E::Gravity => p.get(K::ArmMass) * p.get(K::ArmGravity),
            E::Inductance => p.get(key),
            _ => p.get(key),
        }
    }
}

/// One data-sheet element found in the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Holding {
    /// The element.
    pub element: Element,
    /// The component (flattened name, `motor.emf`).
    pub component: String,
    /// The model that declares it (`RobotLab.Motor`).
    pub class: String,
    /// Its parameter's value (SI).
    pub value: f64,
    /// The data sheet's (SI, magnitude).
    pub datasheet: f64,
    /// Whether it was recognised by its value (else by its class and where it sits).
    pub by_value: bool,
}

/// The decomposition of a model.
#[derive(Clone, Debug, Default)]
pub struct Decomposition {
    /// The model checked (`RobotLab.Robot`).
    pub class: String,
    /// Each model of the tree with the part it holds (`None`: no part, the top of the robot).
    pub parts: Vec<(String, Option<Part>)>,
    /// Which model holds which data-sheet element.
    pub holdings: Vec<Holding>,
    /// What is missing, misplaced or connected otherwise than figure 1.3; errors first.
    pub findings: Vec<Finding>,
}

impl Decomposition {
    /// The model holding `element`, if any.
    pub fn holder(&self, element: Element) -> Option<&Holding> {
        self.holdings.iter().find(|h| h.element == element)
    }

    /// The model that holds `part` (a subsystem, or the checked model itself).
    pub fn class_of(&self, part: Part) -> Option<&str> {
        self.parts.iter().find(|(_, p)| *p == Some(part)).map(|(c, _)| c.as_str())
    }
}

/// The models instantiated under `class` (flattened instance prefix → model path), depth first.
fn instances(file: &StoredDefinition, class: &str, prefix: &str, out: &mut Vec<(String, String)>, depth: usize) {
    let Some(def) = file.find_class(class) else { return };
    if depth > 8 {
        return;
    }
    for c in def.components() {
        if let Some(Resolved::Local(sub, _)) = resolve_type(file, class, &c.type_path().to_string()) {
            let name = if prefix.is_empty() {
                c.name().to_string()
            } else {
                format!("{prefix}.{}", c.name())
            };
            out.push((name.clone(), sub.clone()));
            instances(file, &sub, &name, out, depth + 1);
        }
    }
}

/// Whether model `class` has connectors of its own (is usable as a subsystem).
fn has_connectors(file: &StoredDefinition, class: &str) -> bool {
    file.find_class(class).is_some_and(|def| {
        def.components().iter().any(|c| {
            matches!(
                resolve_type(file, class, &c.type_path().to_string()),
                Some(Resolved::Table(t)) if matches!(t.role, ClassRole::Connector(_))
            )
        })
    })
}

/// What each step expects: the parts, whether they must be subsystems, whether the motor runs
/// on the ideal current source (no inductance, Task 4 on).
fn expectation(step: BuildStep) -> (&'static [Part], bool, bool) {
    match step {
        BuildStep::Prep2BlockDiagram | BuildStep::Ex5NonlinearInductor => (&[], false, false),
        BuildStep::Task1Motor => (&[Part::Motor], false, false),
        BuildStep::Task3Subsystem => (&[Part::Motor], true, false),
        BuildStep::Task4CurrentSource => (&[Part::Motor, Part::Source], true, true),
        BuildStep::Task5Belt => (&[Part::Belt], true, false),
        BuildStep::Task6ScrewArm => (&[Part::ScrewArm], true, false),
        BuildStep::Prep9Plan | BuildStep::Task7Robot => (&[Part::Motor, Part::Belt, Part::ScrewArm, Part::Source], true, true),
    }
}

/// Checks the decomposition of the document's edited model against what `step` asks for,
/// with the data-sheet values of `p` (see the [module documentation](self)).
pub fn check(doc: &Document, step: BuildStep, p: &Parameters) -> Decomposition {
    let class = doc.class_path().to_string();
    let mut out = Decomposition {
        class: class.clone(),
        ..Default::default()
    };
    let mut tree = Vec::new();
    instances(doc.file(), &class, "", &mut tree, 0);
    // the components from the import (flattened as simulated), else read off the diagrams (a
    // plan's blank subsystems do not import: their connectors are open)
    let imported = import_file(doc.file(), Some(&class), &[]);
    let comps: Vec<Comp> = match &imported {
        Ok(m) => m
            .components
            .iter()
            .map(|c| (c.name.clone(), c.class.role, c.params.clone()))
            .collect(),
        Err(_) => from_diagrams(doc, &class, &tree),
    };
    // the model declaring each flattened component: its longest instance prefix's
    let holder = |name: &str| -> String {
        tree.iter()
            .filter(|(prefix, _)| name.strip_prefix(prefix.as_str()).is_some_and(|r| r.starts_with('.')))
            .max_by_key(|(prefix, _)| prefix.len())
            .map_or(class.clone(), |(_, c)| c.clone())
    };
    let mut classes: Vec<String> = vec![class.clone()];
    for (_, c) in &tree {
        if !classes.contains(c) {
            classes.push(c.clone());
        }
    }
    out.holdings = identify(&comps, &holder, &classes, &class, p);
    // the part of each model: most of its elements', else its name's
    for c in &classes {
        let part = if *c == class && !tree.is_empty() {
            None
        } else {
            majority(out.holdings.iter().filter(|h| h.class == *c).map(|h| h.element.part())).or_else(|| Part::from_name(c))
        };
        out.parts.push((c.clone(), part));
    }
    findings(&mut out, &comps, imported.as_ref().map_err(|e| e.to_string()), doc.file(), step);
    out.findings.sort_by_key(|f| f.severity != Severity::Error);
    out
}

/// A component of the flattened model: its name, class role and parameter values.
type Comp = (String, ClassRole, Vec<(&'static str, f64)>);

/// The table components of `class` and of the models under it (`tree`), by flattened name,
/// as their diagrams show them (parameters that evaluate).
fn from_diagrams(doc: &Document, class: &str, tree: &[(String, String)]) -> Vec<Comp> {
    let mut out = Vec::new();
    let top = (String::new(), class.to_string());
    for (prefix, model) in std::iter::once(&top).chain(tree) {
        let mut d = doc.clone();
        if d.open_class(model).is_err() {
            continue;
        }
        for c in d.components() {
            let super::document::Kind::Table(t) = c.kind else { continue };
            if matches!(t.role, ClassRole::Connector(_)) {
                continue;
            }
            let params = t
                .params
                .iter()
                .filter_map(|spec| {
                    let v = c.params.iter().find(|v| v.name == spec.name)?.value.clone().ok()?;
                    Some((spec.name, v))
                })
                .collect();
            let name = if prefix.is_empty() {
                c.name.clone()
            } else {
                format!("{prefix}.{}", c.name)
            };
            out.push((name, t.role, params));
        }
    }
    out
}

/// The most frequent part of `parts` (not the source), if one is.
fn majority(parts: impl Iterator<Item = Part>) -> Option<Part> {
    let mut count: BTreeMap<Part, usize> = BTreeMap::new();
    for p in parts.filter(|p| *p != Part::Source) {
        *count.entry(p).or_default() += 1;
    }
    let best = count.values().copied().max()?;
    let mut top = count.iter().filter(|(_, n)| **n == best);
    match (top.next(), top.next()) {
        (Some((p, _)), None) => Some(*p),
        _ => None,
    }
}

/// Takes each component for a data-sheet element: by class and value first, then by class and
/// the part of the model it sits in.
fn identify(comps: &[Comp], holder: &dyn Fn(&str) -> String, classes: &[String], top: &str, p: &Parameters) -> Vec<Holding> {
    let mut out: Vec<Holding> = Vec::new();
    let mut pending = Vec::new();
    for (name, role, params) in comps {
        let value_of = |param: &str| params.iter().find(|(n, _)| *n == param).map(|(_, v)| *v);
        let fits: Vec<(Element, f64)> = Element::ALL
            .iter()
            .filter_map(|e| e.parameter(*role).map(|param| (*e, value_of(param).unwrap_or(f64::NAN))))
            .collect();
        if fits.is_empty() {
            continue;
        }
        let by_value = fits.iter().find(|(e, v)| {
            let d = e.datasheet_value(p);
            v.is_finite() && d != 0.0 && (v.abs() / d - 1.0).abs() <= 0.02
        });
        let class = holder(name);
        match by_value {
            Some((e, v)) => out.push(Holding {
                element: *e,
                component: name.clone(),
                class,
                value: *v,
                datasheet: e.datasheet_value(p),
                by_value: true,
            }),
            None => pending.push((name.clone(), class, fits)),
        }
    }
    // the rest by the part of their model (by what was recognised there, else by its name)
    for (name, class, fits) in pending {
        let part = if class == top && classes.len() > 1 {
            None
        } else {
            majority(out.iter().filter(|h| h.class == class).map(|h| h.element.part())).or_else(|| Part::from_name(&class))
        };
        let taken = |e: Element| out.iter().any(|h| h.element == e && h.class == class);
        let pick = fits
            .iter()
            .find(|(e, _)| Some(e.part()) == part && !taken(*e))
            .or_else(|| fits.iter().find(|(e, _)| e.part() == Part::Source))
            .or_else(|| if part.is_none() && fits.len() == 1 { fits.first() } else { None });
        if let Some((e, v)) = pick {
            out.push(Holding {
                element: *e,
                component: name,
                class,
                value: *v,
                datasheet: e.datasheet_value(p),
                by_value: false,
            });
        }
    }
    out.sort_by_key(|h| h.element);
    out
}

/// Connection sets of the flattened mechanics: every port (`motor.inertia.flange_a`) to its
/// body's index, a rigid Inertia or Mass joining its two flanges.
struct Bodies {
    of: BTreeMap<String, usize>,
}

impl Bodies {
    fn new(model: &ImportedModel) -> Bodies {
        let mut parent: BTreeMap<String, String> = BTreeMap::new();
        fn root(parent: &BTreeMap<String, String>, mut x: String) -> String {
            while let Some(p) = parent.get(&x) {
                if *p == x {
                    break;
                }
                x = p.clone();
            }
            x
        }
        let join = |a: String, b: String, parent: &mut BTreeMap<String, String>| {
            let (ra, rb) = (root(parent, a), root(parent, b));
            if ra != rb {
                parent.insert(ra, rb);
            }
        };
        for (a, b) in model.network.connections() {
            join(a, b, &mut parent);
        }
        for c in &model.components {
            if matches!(c.class.role, ClassRole::Inertia | ClassRole::Mass) {
                join(format!("{}.flange_a", c.name), format!("{}.flange_b", c.name), &mut parent);
            }
        }
        let mut of = BTreeMap::new();
        let mut ids: BTreeMap<String, usize> = BTreeMap::new();
        let ports: Vec<String> = parent.keys().cloned().chain(parent.values().cloned()).collect();
        for port in ports {
            let r = root(&parent, port.clone());
            let n = ids.len();
            let id = *ids.entry(r).or_insert(n);
            of.insert(port, id);
        }
        Bodies { of }
    }

    /// The body of `port`, if it is connected to anything.
    fn of(&self, port: &str) -> Option<usize> {
        self.of.get(port).copied()
    }

    /// The ports on body `id`.
    fn members(&self, id: usize) -> impl Iterator<Item = &str> {
        self.of.iter().filter(move |(_, b)| **b == id).map(|(p, _)| p.as_str())
    }
}

/// A rule of figure 1.3 and section 1.2 between two elements' ports.
enum Rule {
    /// Port of A on the same body as port of B.
    Same(Element, &'static str, Element, &'static str, &'static str),
    /// A damper: one flange on the body of B's port, the other on a Fixed.
    Grounded(Element, Element, &'static str),
    /// A spring between B's port and C's port (either way round).
    Between(Element, (Element, &'static str), (Element, &'static str), &'static str),
}

const RULES: &[Rule] = &[
    Rule::Same(
        E::TorqueConstant,
        "flange",
        E::RotorInertia,
        "flange_a",
        "the EMF drives the rotor: its flange and the rotor inertia J_m are one shaft",
    ),
    Rule::Grounded(
        E::MotorFriction,
        E::RotorInertia,
        "the motor's friction is a damper between the rotor's shaft and a Fixed",
    ),
    Rule::Same(
        E::SmallDiscInertia,
        "flange_a",
        E::RotorInertia,
        "flange_a",
        "the motor drives the belt: the motor's shaft is the small disc's",
    ),
    Rule::Grounded(
        E::SmallDiscFriction,
        E::SmallDiscInertia,
        "the small disc's friction is a damper between its shaft and a Fixed",
    ),
    Rule::Same(
        E::SmallDiscGear,
        "flangeR",
        E::SmallDiscInertia,
        "flange_a",
        "the small disc turns its IdealGearR2T (flangeR)",
    ),
    Rule::Between(
        E::BeltStiffness,
        (E::SmallDiscGear, "flangeT"),
        (E::LargeDiscGear, "flangeT"),
        "the belt is a spring between the two discs' IdealGearR2T (flangeT of each)",
    ),
    Rule::Same(
        E::LargeDiscGear,
        "flangeR",
        E::LargeDiscInertia,
        "flange_a",
        "the belt turns the large disc through its IdealGearR2T (flangeR)",
    ),
    Rule::Grounded(
        E::LargeDiscFriction,
        E::LargeDiscInertia,
        "the large disc's friction is a damper between its shaft and a Fixed",
    ),
    Rule::Same(
        E::ScrewInertia,
        "flange_a",
        E::LargeDiscInertia,
        "flange_a",
        "the belt drives the screw: the large disc's shaft is the screw's",
    ),
    Rule::Same(
        E::ScrewGear,
        "flangeR",
        E::ScrewInertia,
        "flange_a",
        "the screw turns its IdealGearR2T (flangeR)",
    ),
    Rule::Between(
        E::ArmSpring,
        (E::ScrewGear, "flangeT"),
        (E::ArmMass, "flange_a"),
        "the screw is connected to the arm through the spring: one end on the screw's IdealGearR2T (flangeT), the other on the arm's mass",
    ),
    Rule::Grounded(
        E::ArmFriction,
        E::ArmMass,
        "the arm's friction is a damper between the arm and a Fixed",
    ),
    Rule::Same(
        E::Gravity,
        "flange",
        E::ArmMass,
        "flange_a",
        "the weight m·g acts on the arm's mass",
    ),
];

/// What is on a body, in words: the data-sheet elements and other components there.
fn describe(bodies: &Bodies, id: Option<usize>, holdings: &[Holding], own: &str) -> String {
    let Some(id) = id else { return "nothing".into() };
    let mut names: Vec<String> = Vec::new();
    for port in bodies.members(id) {
        let (comp, p) = port.rsplit_once('.').unwrap_or((port, ""));
        if comp == own {
            continue;
        }
        let what = match holdings.iter().find(|h| h.component == comp) {
            Some(h) => format!("{} ({comp}.{p})", h.element.name()),
            None => format!("{comp}.{p}"),
        };
        if !names.contains(&what) {
            names.push(what);
        }
    }
    if names.is_empty() {
        "nothing".into()
    } else {
        names.join(", ")
    }
}

fn findings(out: &mut Decomposition, comps: &[Comp], model: Result<&ImportedModel, String>, file: &StoredDefinition, step: BuildStep) {
    let (parts, subsystems, current_source) = expectation(step);
    let add = |severity: Severity, element: &str, text: String, out: &mut Decomposition| {
        out.findings.push(Finding {
            severity,
            element: element.to_string(),
            text,
        })
    };
    for &part in parts {
        let elements: Vec<Element> = Element::ALL
            .iter()
            .copied()
            .filter(|e| e.part() == part && !(current_source && *e == E::Inductance))
            .collect();
        let holder_class = out.class_of(part).map(str::to_string);
        let found: Vec<Element> = elements.iter().copied().filter(|e| out.holder(*e).is_some()).collect();
        if part == Part::Source {
            if found.is_empty() {
                let voltage = comps
                    .iter()
                    .find(|c| matches!(c.1, ClassRole::StepVoltage | ClassRole::ConstantVoltage | ClassRole::SignalVoltage));
                let text = match voltage {
                    Some(v) => format!(
                        "{} drives the motor with a voltage: Tasks 4–8 use an ideal current source (a StepCurrent of the continuous stall current {} A) in place of the current controller",
                        v.0,
                        crate::params::fmt_num(E::CurrentSource.datasheet_value(&Parameters::default()))
                    ),
                    None => "there is no current source: figure 1.3's current controller is an ideal current source here (a StepCurrent)".into(),
                };
                add(Severity::Error, "current source", text, out);
            }
            continue;
        }
        if found.is_empty() && holder_class.is_none() {
            let list: Vec<String> = elements.iter().map(|e| e.name()).collect();
            add(
                Severity::Error,
                part.plan_class(),
                format!(
                    "{} is missing: figure 1.3 has it {}; no model holds its elements ({})",
                    part.name(),
                    match part {
                        Part::Motor => "between the current source and the belt",
                        Part::Belt => "between the motor and the screw",
                        _ => "after the belt, carrying the arm",
                    },
                    list.join(", ")
                ),
                out,
            );
            continue;
        }
        let holder_name = holder_class.clone().unwrap_or_else(|| part.plan_class().to_string());
        if subsystems && !holder_class.as_deref().is_some_and(|c| has_connectors(file, c)) {
            add(
                Severity::Error,
                &holder_name,
                format!(
                    "{} is not a subsystem yet: select its components, \"Make subsystem\" (name it {}) and tick the ports that connect it (Task 3: flanges in each sub-model)",
                    part.name(),
                    part.plan_class()
                ),
                out,
            );
        }
        for e in &elements {
            if out.holder(*e).is_none() {
                add(
                    Severity::Warning,
                    &holder_name,
                    format!(
                        "missing from {} ({holder_name}): the {} (a {})",
                        part.name(),
                        e.name(),
                        e.class_hint()
                    ),
                    out,
                );
            }
        }
    }
    if current_source {
        if let Some(h) = out.holder(E::Inductance).cloned() {
            add(
                Severity::Error,
                &h.component,
                format!(
                    "the {} is still in the motor ({}): with an ideal current source it must go — the source fixes the current, so L·di/dt would need an infinite voltage at the step (Preparation 5)",
                    E::Inductance.name(),
                    h.class
                ),
                out,
            );
        }
    }
    // elements held where figure 1.3 does not put them
    if subsystems {
        let holdings = out.holdings.clone();
        for h in holdings.iter().filter(|h| h.element.part() != Part::Source) {
            let part = h.element.part();
            let held_in = out.parts.iter().find(|(c, _)| *c == h.class).and_then(|(_, p)| *p);
            if held_in == Some(part) || !parts.contains(&part) && held_in.is_none() {
                continue;
            }
            let target = out.class_of(part).map_or_else(|| part.plan_class().to_string(), str::to_string);
            let text = match held_in {
                None => format!(
                    "the {} ({}) is outside {} subsystem ({target}): it sits in {}; figure 1.3 puts it in {}",
                    h.element.name(),
                    h.component,
                    part.name(),
                    h.class,
                    part.name()
                ),
                Some(other) => format!(
                    "the {} ({}) is in {} ({}); figure 1.3 puts it in {} ({target})",
                    h.element.name(),
                    h.component,
                    h.class,
                    other.name(),
                    part.name()
                ),
            };
            add(Severity::Error, &h.component, text, out);
        }
    }
    // connections, as simulated (a step without parts of figure 1.3 has none to check)
    if parts.is_empty() {
        return;
    }
    let model = match model {
        Ok(m) => m,
        Err(e) => {
            add(
                Severity::Warning,
                "",
                format!("the connections are checked against figure 1.3 once the model imports ({e})"),
                out,
            );
            return;
        }
    };
    let bodies = Bodies::new(model);
    let fixed: Vec<&str> = model
        .components
        .iter()
        .filter(|c| matches!(c.class.role, ClassRole::Fixed(_)))
        .map(|c| c.name.as_str())
        .collect();
    let on_fixed = |id: Option<usize>| {
        id.is_some_and(|id| {
            bodies
                .members(id)
                .any(|p| fixed.iter().any(|f| p.strip_prefix(f).is_some_and(|r| r.starts_with('.'))))
        })
    };
    let comp = |e: Element| out.holder(e).map(|h| h.component.clone());
    let mut broken = Vec::new();
    for rule in RULES {
        match *rule {
            Rule::Same(a, pa, b, pb, says) => {
                let (Some(ca), Some(cb)) = (comp(a), comp(b)) else { continue };
                let (ia, ib) = (bodies.of(&format!("{ca}.{pa}")), bodies.of(&format!("{cb}.{pb}")));
                if ia.is_none() || ia != ib {
                    broken.push((
                        ca.clone(),
                        format!(
                            "the {} ({ca}.{pa}) is connected to {}; figure 1.3: {says}",
                            a.name(),
                            describe(&bodies, ia, &out.holdings, &ca)
                        ),
                    ));
                }
            }
            Rule::Grounded(d, b, says) => {
                let (Some(cd), Some(cb)) = (comp(d), comp(b)) else { continue };
                let body = bodies.of(&format!("{cb}.flange_a"));
                let (ia, ib) = (bodies.of(&format!("{cd}.flange_a")), bodies.of(&format!("{cd}.flange_b")));
                let ok = (ia == body && body.is_some() && on_fixed(ib)) || (ib == body && body.is_some() && on_fixed(ia));
                if !ok {
                    broken.push((
                        cd.clone(),
                        format!(
                            "the {} ({cd}) connects {} and {}; {says}",
                            d.name(),
                            describe(&bodies, ia, &out.holdings, &cd),
                            describe(&bodies, ib, &out.holdings, &cd)
                        ),
                    ));
                }
            }
            Rule::Between(s, (x, px), (y, py), says) => {
                let Some(cs) = comp(s) else { continue };
                let (ia, ib) = (bodies.of(&format!("{cs}.flange_a")), bodies.of(&format!("{cs}.flange_b")));
                let end = |e: Element, port: &str| comp(e).and_then(|c| bodies.of(&format!("{c}.{port}")));
                let (ix, iy) = (end(x, px), end(y, py));
                let matches = |i: Option<usize>, j: Option<usize>| i.is_some() && i == j;
                let known = comp(x).is_some() as u8 + comp(y).is_some() as u8;
                let ok = match known {
                    2 => (matches(ia, ix) && matches(ib, iy)) || (matches(ia, iy) && matches(ib, ix)),
                    1 => [ix, iy].iter().flatten().any(|&i| Some(i) == ia || Some(i) == ib),
                    _ => true,
                };
                if !ok {
                    broken.push((
                        cs.clone(),
                        format!(
                            "the {} ({cs}): flange_a is connected to {}, flange_b to {}; figure 1.3: {says}",
                            s.name(),
                            describe(&bodies, ia, &out.holdings, &cs),
                            describe(&bodies, ib, &out.holdings, &cs)
                        ),
                    ));
                }
            }
        }
    }
    for (element, text) in broken {
        add(Severity::Warning, &element, text, out);
    }
}

/// The model of the file that holds `part` for the student: the plan's name when that model
/// holds it or is empty, else a model with connectors whose elements are mostly `part`'s.
pub fn find_part(doc: &Document, part: Part, p: &Parameters) -> Option<String> {
    let package = doc.class_path().rsplit_once('.').map(|(p, _)| p.to_string());
    let plan = package
        .as_ref()
        .map_or(part.plan_class().to_string(), |pk| format!("{pk}.{}", part.plan_class()));
    if doc.file().find_class(&plan).is_some() {
        return Some(plan);
    }
    let mut best: Option<(usize, String)> = None;
    for m in doc.models() {
        if !has_connectors(doc.file(), &m) {
            continue;
        }
        let mut d = doc.clone();
        if d.open_class(&m).is_err() {
            continue;
        }
        let comps = from_diagrams(&d, &m, &[]);
        let holder = |_: &str| m.clone();
        let held = identify(&comps, &holder, std::slice::from_ref(&m), "", p);
        if majority(held.iter().map(|h| h.element.part())) == Some(part) {
            let n = held.len();
            if best.as_ref().is_none_or(|(k, _)| n > *k) {
                best = Some((n, m.clone()));
            }
        }
    }
    best.map(|(_, m)| m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modelica::SimSettings;
    use crate::workbench::compare;
    use crate::workbench::starters::{
        add_measbot_part, build, measbots, open_step, step_source, BUILD_PACKAGE, EMF, INDUCTOR, INERTIA, RESISTOR, ROT_DAMPER, ROT_FIXED,
    };

    fn p() -> Parameters {
        Parameters::default()
    }

    fn texts(d: &Decomposition) -> Vec<String> {
        d.findings.iter().map(|f| format!("{}: {}", f.element, f.text)).collect()
    }

    /// The student's Task 1 motor, built as a student would (their own names and places), made a
    /// subsystem `Motor` with "Make subsystem" (Task 3); `r` is their resistance. Returns the
    /// document editing `RobotLab.Task1Motor`.
    fn student_task3_motor(r: f64, with_emf: bool) -> Document {
        let p = p();
        let mut d = open_step(BuildStep::Task1Motor, None, &p).expect("Task 1 starter");
        assert_eq!(d.class_path(), "RobotLab.Task1Motor");
        build(
            &mut d,
            vec![
                ("R1", RESISTOR, [-40.0, 30.0], 0, false, vec![("R", r)]),
                ("L1", INDUCTOR, [-10.0, 30.0], 0, false, vec![("L", p.get(K::MotorInductance))]),
                ("motorEmf", EMF, [20.0, 10.0], 0, false, vec![("k", p.get(K::MotorTorqueConstant))]),
                ("rotor", INERTIA, [50.0, 10.0], 0, false, vec![("J", p.get(K::MotorInertia))]),
                ("bm", ROT_DAMPER, [50.0, -20.0], 1, false, vec![("d", p.get(K::MotorFriction))]),
                ("frame", ROT_FIXED, [50.0, -45.0], 0, false, vec![]),
            ],
            &[
                ("voltageStep.p", "R1.p"),
                ("R1.n", "L1.p"),
                ("L1.n", "motorEmf.p"),
                ("motorEmf.n", "voltageStep.n"),
                ("motorEmf.flange", "rotor.flange_a"),
                ("bm.flange_a", "rotor.flange_a"),
                ("bm.flange_b", "frame.flange"),
            ],
        )
        .expect("the student's motor");
        let mut members: Vec<String> = ["R1", "L1", "rotor", "bm", "frame"].map(String::from).to_vec();
        if with_emf {
            members.push("motorEmf".into());
        }
        let mut exposed = d.boundary_ports(&members);
        exposed.push("rotor.flange_b".into());
        d.make_subsystem(&members, "Motor", &exposed).expect("Make subsystem");
        d
    }

    #[test]
    fn measbots_robot_holds_every_element_where_figure_1_3_puts_it_and_runs_as_the_scenario() {
        let d = measbots(BuildStep::Task7Robot, &p()).expect("builds");
        let dec = check(&d, BuildStep::Task7Robot, &p());
        assert!(dec.findings.is_empty(), "{:#?}", texts(&dec));
        for e in Element::ALL.iter().filter(|e| **e != Element::Inductance) {
            let h = dec.holder(*e).unwrap_or_else(|| panic!("{e:?} not found"));
            let expected = match e.part() {
                Part::Source => "MeasbotLab.Robot".to_string(),
                part => format!("MeasbotLab.{}", part.plan_class()),
            };
            assert_eq!(h.class, expected, "{e:?}");
            assert!(h.by_value, "{e:?}");
        }
        // the subsystems assembled as figure 1.3 are the built-in robot: its arm position and motor
        // speed, simulated on the same grid, agree to the solver's tolerance
        let ours = d.check().model.expect("imports");
        let theirs = Document::from_run(&crate::scenario::Run::new(crate::scenario::Scenario::RobotCurrentStep))
            .expect("exports")
            .check()
            .model
            .expect("imports");
        let c = compare::compare(&ours, &theirs, SimSettings::new(3.0, 1e-3)).expect("compares");
        let arm = c
            .iter()
            .find(|c| c.ours.ends_with(".s") && c.ours.contains("arm"))
            .expect("the arm's position is compared");
        assert!(arm.reference_peak > 0.1, "{}", arm.reference_peak);
        assert!(
            arm.largest_difference <= 1e-4 * arm.reference_peak,
            "{} of {}",
            arm.largest_difference,
            arm.reference_peak
        );
    }

    #[test]
    fn a_missing_belt_is_named_with_its_elements() {
        let p = p();
        let mut d = Document::new(BUILD_PACKAGE, "Robot");
        let motor = add_measbot_part(&mut d, Part::Motor, "Motor", true, &p).expect("motor");
        let screw = add_measbot_part(&mut d, Part::ScrewArm, "ScrewArm", true, &p).expect("screw");
        build(&mut d, step_source(true, -90.0, 0.01, &p), &[("currentStep.n", "ground.p")]).expect("source");
        let m = d.add_instance(&motor, [0.0, 0.0]).expect("motor instance");
        let s = d.add_instance(&screw, [40.0, 0.0]).expect("screw instance");
        for (a, b) in [
            ("currentStep.p".to_string(), format!("{m}.p")),
            ("currentStep.n".into(), format!("{m}.n")),
            (format!("{m}.flange_b"), format!("{s}.flange_a")),
        ] {
            d.connect(&a, &b).expect("connects");
        }
        let dec = check(&d, BuildStep::Task7Robot, &p);
        let t = texts(&dec);
        let missing = t
            .iter()
            .find(|t| t.contains("the belt transmission is missing"))
            .unwrap_or_else(|| panic!("{t:#?}"));
        for name in [
            "small disc inertia J_1",
            "belt stiffness k_b",
            "large disc's gear to the belt, ratio 1/r_2",
        ] {
            assert!(missing.contains(name), "{missing}");
        }
        // the motor now drives the screw directly: the screw's shaft is not the large disc's, but
        // without a large disc there is nothing to name — no finding about the motor or the screw
        assert!(!t.iter().any(|t| t.contains("is outside") || t.contains("is in ")), "{t:#?}");
        // and the same through the workbench's Check panel, as advice
        let findings = d.check().findings;
        assert!(
            findings.iter().any(|f| f.severity == crate::workbench::Severity::Warning
                && f.text.starts_with("Task 7 (figure 1.3): the belt transmission is missing")),
            "{findings:#?}"
        );
    }

    #[test]
    fn an_emf_outside_the_motor_subsystem_is_named() {
        let d = student_task3_motor(p().get(K::MotorResistance), false);
        let dec = check(&d, BuildStep::Task3Subsystem, &p());
        let t = texts(&dec);
        assert!(
            t.iter().any(|t| t.starts_with("motorEmf: the EMF, torque constant k_τ (motorEmf) is outside the motor subsystem (RobotLab.Motor)")),
            "{t:#?}"
        );
        // with the EMF inside, the motor is clean
        let d = student_task3_motor(p().get(K::MotorResistance), true);
        let dec = check(&d, BuildStep::Task3Subsystem, &p());
        assert!(dec.findings.is_empty(), "{:#?}", texts(&dec));
        assert_eq!(
            dec.holder(Element::TorqueConstant).map(|h| h.class.as_str()),
            Some("RobotLab.Motor")
        );
        // Task 4 asks for the current source and no inductance
        let dec = check(&d, BuildStep::Task4CurrentSource, &p());
        let t = texts(&dec);
        assert!(
            t.iter().any(|t| t.contains("the armature inductance l_I is still in the motor")),
            "{t:#?}"
        );
        assert!(
            t.iter().any(|t| t.contains("voltageStep drives the motor with a voltage")),
            "{t:#?}"
        );
    }

    #[test]
    fn a_spring_on_the_wrong_flange_is_named() {
        let mut d = measbots(BuildStep::Task6ScrewArm, &p()).expect("builds");
        assert!(check(&d, BuildStep::Task6ScrewArm, &p()).findings.is_empty());
        // the arm spring's lower end on the frame instead of the arm
        let w = d
            .wires()
            .into_iter()
            .find(|w| w.a == "spring.flange_b" && w.b == "arm.flange_b")
            .expect("the spring's wire");
        d.disconnect(w.index).expect("disconnects");
        d.connect("spring.flange_b", "armFixed.flange").expect("connects");
        let dec = check(&d, BuildStep::Task6ScrewArm, &p());
        let t = texts(&dec);
        let spring = t
            .iter()
            .find(|t| t.starts_with("spring: the arm spring k_a (spring)"))
            .unwrap_or_else(|| panic!("{t:#?}"));
        assert!(spring.contains("flange_b to armFixed.flange"), "{spring}");
        assert!(spring.contains("the other on the arm's mass"), "{spring}");
        // the belt spring between a gear and the frame, likewise
        let mut d = measbots(BuildStep::Task5Belt, &p()).expect("builds");
        let w = d.wires().into_iter().find(|w| w.a == "belt.flange_b").expect("the belt's wire");
        d.disconnect(w.index).expect("disconnects");
        let dec = check(&d, BuildStep::Task5Belt, &p());
        let t = texts(&dec);
        assert!(t.iter().any(|t| t.starts_with("belt: the belt stiffness k_b (belt): flange_a is connected to small disc's gear to the belt, ratio 1/r_1 (smallGear.flangeT), flange_b to nothing")), "{t:#?}");
    }

    #[test]
    fn the_students_task3_motor_is_carried_into_task4_and_task7_unchanged() {
        let mut d = student_task3_motor(1.3, true);
        d.set_placement("motor", crate::workbench::Placement::at([12.5, -7.0]))
            .expect("moves");
        let motor_before = d.file().find_class("RobotLab.Motor").cloned().expect("the Motor");
        let task1_before = d.file().find_class("RobotLab.Task1Motor").cloned().expect("the Task 1 test");
        let task4 = open_step(BuildStep::Task4CurrentSource, Some(&d), &p()).expect("Task 4");
        assert_eq!(task4.class_path(), "RobotLab.Task4Motor");
        assert_eq!(task4.file().find_class("RobotLab.Motor"), Some(&motor_before));
        assert_eq!(task4.file().find_class("RobotLab.Task1Motor"), Some(&task1_before));
        // Task 4's model is the student's Task 1 test, layout and all
        let copy = task4.component("motor").expect("the Motor instance");
        assert_eq!(copy.placement.centre(), [12.5, -7.0]);
        assert_eq!(copy.kind, crate::workbench::Kind::Subsystem("RobotLab.Motor".into()));
        // Task 7 on top of Task 4: the same Motor, in the robot with the plan's blank belt and screw
        let task7 = open_step(BuildStep::Task7Robot, Some(&task4), &p()).expect("Task 7");
        assert_eq!(task7.class_path(), "RobotLab.Robot");
        assert_eq!(task7.file().find_class("RobotLab.Motor"), Some(&motor_before));
        let kinds: Vec<_> = task7.components().into_iter().map(|c| c.kind).collect();
        for m in ["RobotLab.Motor", "RobotLab.Belt", "RobotLab.ScrewArm"] {
            assert!(kinds.contains(&crate::workbench::Kind::Subsystem(m.into())), "{m}: {kinds:?}");
        }
        let r = {
            let mut m = task7.clone();
            m.open_class("RobotLab.Motor").expect("opens");
            m.component("R1")
                .expect("the student's resistor")
                .params
                .iter()
                .find(|p| p.name == "R")
                .expect("R")
                .value
                .clone()
        };
        assert_eq!(r, Ok(1.3));
        // opening Task 7 again changes nothing
        let again = open_step(BuildStep::Task7Robot, Some(&task7), &p()).expect("Task 7 again");
        assert_eq!(again.text(), task7.text());
    }

    #[test]
    fn a_correct_student_motor_compares_equal_to_measbots_and_a_wrong_one_does_not() {
        let p = p();
        let d = student_task3_motor(p.get(K::MotorResistance), true);
        let c = compare::part(&d, "RobotLab.Motor", Part::Motor, false, &p).expect("compares");
        assert!(c.signals.len() >= 3, "{:?}", c.signals.iter().map(|s| &s.ours).collect::<Vec<_>>());
        // the current and the speed are among them, and they moved
        for var in [".i", ".w"] {
            let s = c.signals.iter().find(|s| s.ours.ends_with(var)).unwrap_or_else(|| panic!("{var}"));
            assert!(s.reference_peak > 0.1, "{}: {}", s.ours, s.reference_peak);
        }
        assert!(c.largest_relative_difference() <= 1e-9, "{}", c.largest_relative_difference());
        // twice the resistance: the current's peak differs by far more than the solver
        let wrong = student_task3_motor(2.0 * p.get(K::MotorResistance), true);
        let c = compare::part(&wrong, "RobotLab.Motor", Part::Motor, false, &p).expect("compares");
        assert!(c.largest_relative_difference() > 0.1, "{}", c.largest_relative_difference());
        // the belt alone, on its bench: measbot's against itself built by the plan
        let mut d = open_step(BuildStep::Task5Belt, None, &p).expect("Task 5");
        let mine = add_measbot_part(&mut d, Part::Belt, "MyBelt", false, &p).expect("a belt");
        let c = compare::part(&d, &mine, Part::Belt, false, &p).expect("compares");
        assert!(!c.signals.is_empty() && c.largest_relative_difference() <= 1e-9, "{c:#?}");
        assert!(c.signals.iter().any(|s| s.reference_peak > 0.0), "{c:#?}");
    }

    #[test]
    fn build_starters_are_partial_and_measbots_are_finished() {
        let p = p();
        // Preparation 2: sources, scopes and parameters; the blocks are the student's
        let start = open_step(BuildStep::Prep2BlockDiagram, None, &p).expect("Prep 2");
        let roles: Vec<ClassRole> = start
            .components()
            .iter()
            .filter_map(|c| match c.kind {
                crate::workbench::Kind::Table(t) => Some(t.role),
                _ => None,
            })
            .collect();
        assert!(
            !roles
                .iter()
                .any(|r| matches!(r, ClassRole::Integrator | ClassRole::Gain | ClassRole::Add3)),
            "{roles:?}"
        );
        assert_eq!(start.model_parameters().len(), 5);
        let finished = measbots(BuildStep::Prep2BlockDiagram, &p).expect("measbot's");
        assert_eq!(
            finished.components().iter().filter(|c| c.type_name.ends_with("Integrator")).count(),
            2
        );
        // the plan: blank subsystems with their flanges, each importable
        let plan = open_step(BuildStep::Prep9Plan, None, &p).expect("plan");
        for (m, n) in [("RobotLab.Motor", 3), ("RobotLab.Belt", 2), ("RobotLab.ScrewArm", 1)] {
            let mut d = plan.clone();
            d.open_class(m).expect("opens");
            let comps = d.components();
            assert_eq!(comps.len(), n, "{m}");
            assert!(comps
                .iter()
                .all(|c| matches!(c.kind, crate::workbench::Kind::Table(t) if matches!(t.role, ClassRole::Connector(_)))));
        }
        let dec = check(&plan, BuildStep::Prep9Plan, &p);
        assert!(
            texts(&dec)
                .iter()
                .any(|t| t.contains("missing from the belt transmission (RobotLab.Belt): the belt stiffness k_b")),
            "{:#?}",
            texts(&dec)
        );
        // every finished model of a build step checks clean and simulates
        for step in [
            BuildStep::Task1Motor,
            BuildStep::Task3Subsystem,
            BuildStep::Task4CurrentSource,
            BuildStep::Task5Belt,
            BuildStep::Task6ScrewArm,
            BuildStep::Task7Robot,
        ] {
            let d = measbots(step, &p).expect("builds");
            let c = d.check();
            if let Some(n) = match step {
                BuildStep::Task3Subsystem => Some(5),
                BuildStep::Task5Belt => Some(7),
                BuildStep::Task6ScrewArm => Some(6),
                _ => None,
            } {
                // a subsystem alone does not simulate (its connectors are open); it holds its part
                let dec = check(&d, step, &p);
                assert_eq!(dec.holdings.len(), n, "{step:?}: {:?}", dec.holdings);
                assert!(
                    dec.findings.iter().all(|f| f.severity != Severity::Error),
                    "{step:?}: {:#?}",
                    texts(&dec)
                );
            } else {
                assert!(
                    c.is_ok() && c.findings.iter().all(|f| f.severity != crate::workbench::Severity::Error),
                    "{step:?}: {:?}",
                    c.findings
                );
                assert!(
                    !c.findings.iter().any(|f| f.text.contains("figure 1.3")),
                    "{step:?}: {:?}",
                    c.findings
                );
            }
        }
    }
}
