//! Bond graphs the student draws (seed 001, Session 1 Preparation 1: "Draw a bond-graph of the
//! motor and mark causality. Is the graph conflict free? Which variables are suitable states?";
//! exercise 4: the same with two inductors in series).
//!
//! A [`StudentGraph`] holds what is drawn: junctions and elements with their positions, bonds
//! with their power direction (the half-arrow at [`StudentBond::to`]) and, once marked, the end
//! carrying the causal stroke (the element there receives the effort). It is serialisable
//! ([`StudentGraph::to_json`]) so the app keeps it with the student's answers.
//!
//! [`StudentGraph::check`] applies the causality rules, each finding named by element and bond:
//! * 0-junction (common effort): exactly one bond brings the effort in (its stroke at the
//!   junction); 1-junction (common flow): exactly one bond brings the flow in (its stroke at the
//!   other end);
//! * Se imposes effort (stroke away from it), Sf imposes flow (stroke at it);
//! * TF passes causality through (one stroke at it, one away), GY turns it (both at it or both
//!   away);
//! * I in integral causality receives the effort (stroke at the I: p = ∫e dt), C receives the
//!   flow (stroke at the junction: q = ∫f dt); otherwise derivative causality, no state;
//! * a one-port has one bond, a two-port two, a junction at least two.
//!
//! The states follow (p of each I, q of each C in integral causality), and
//! [`StudentGraph::compare`] sets them and the strokes beside measbot's SCAP result for the same
//! system, the elements matched by origin, name or lab symbol, position, or kind.

use super::{BondGraph, ElementKind, StrokeEnd};
use crate::params::{info_for, ParamKey, Parameters};
use serde::{Deserialize, Serialize};

/// The kinds a student places, in palette order.
pub const PALETTE: [ElementKind; 9] = [
    ElementKind::Se,
    ElementKind::Sf,
    ElementKind::R,
    ElementKind::C,
    ElementKind::I,
    ElementKind::TF,
    ElementKind::GY,
    ElementKind::Zero,
    ElementKind::One,
];

/// A junction or element of the drawing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudentNode {
    /// Unique in the drawing.
    pub id: u32,
    /// What it is.
    pub kind: ElementKind,
    /// Its name: a junction's `0₂`, an element's label (`L_a`, `J_1`, `1/k_b`, `motor.L`).
    pub name: String,
    /// Centre on the drawing [px].
    pub x: f64,
    /// Centre on the drawing [px], y down.
    pub y: f64,
    /// The element of measbot's graph it was started from ([`StudentGraph::from_measbot`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<usize>,
}

/// A bond of the drawing: power e·f positive from `from` to `to`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudentBond {
    /// Unique in the drawing; shown as `b{id}`.
    pub id: u32,
    /// Node the power leaves.
    pub from: u32,
    /// Node the power enters (the half-arrow).
    pub to: u32,
    /// The end with the causal stroke, once marked.
    #[serde(default)]
    pub stroke: Option<StrokeEnd>,
    /// The bond of measbot's graph it was started from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<usize>,
}

impl StudentBond {
    /// The node at the causal stroke (it receives the effort), once marked.
    pub fn effort_to(&self) -> Option<u32> {
        self.stroke.map(|s| self.end(s))
    }

    /// The node at an end.
    pub fn end(&self, end: StrokeEnd) -> u32 {
        match end {
            StrokeEnd::From => self.from,
            StrokeEnd::To => self.to,
        }
    }

    /// The other end from `node`.
    pub fn other(&self, node: u32) -> u32 {
        if self.from == node {
            self.to
        } else {
            self.from
        }
    }

    /// `b3`.
    pub fn name(&self) -> String {
        format!("b{}", self.id)
    }
}

/// What the student drew.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StudentGraph {
    /// Junctions and elements.
    pub nodes: Vec<StudentNode>,
    /// Bonds.
    pub bonds: Vec<StudentBond>,
    /// The title of measbot's graph it was started from, if it was.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub started_from: Option<String>,
}

/// How serious a finding is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// A rule is broken or a stroke is missing: no consistent causality.
    Error,
    /// Allowed, but worth a look (derivative causality, a junction with one bond).
    Warning,
}

/// Which rule a finding is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rule {
    /// Nothing is drawn.
    Empty,
    /// An element with the wrong number of bonds.
    Ports,
    /// A bond without a causal stroke.
    MissingStroke,
    /// 0-junction: one effort in; 1-junction: one flow in.
    Junction,
    /// Se imposes effort, Sf imposes flow.
    Source,
    /// TF: one stroke at it, one away.
    Transformer,
    /// GY: both strokes at it or both away.
    Gyrator,
    /// A storage in derivative causality.
    Derivative,
}

/// One finding of [`StudentGraph::check`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// Error or warning.
    pub severity: Severity,
    /// The rule.
    pub rule: Rule,
    /// The node it is about.
    pub node: Option<u32>,
    /// The bonds concerned.
    pub bonds: Vec<u32>,
    /// In words, naming the element and the bonds.
    pub text: String,
}

/// A state the drawn causality implies: p of an I or q of a C in integral causality.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudentState {
    /// The storage.
    pub node: u32,
    /// `p of I 'L_a'`.
    pub name: String,
    /// Why, in words.
    pub text: String,
}

/// The result of [`StudentGraph::check`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudentCheck {
    /// Every finding, errors first in drawing order.
    pub findings: Vec<Finding>,
    /// The states of the storages in integral causality.
    pub states: Vec<StudentState>,
}

impl StudentCheck {
    /// True when no rule is broken and every bond has its stroke.
    pub fn passed(&self) -> bool {
        self.findings.iter().all(|f| f.severity != Severity::Error)
    }

    /// The one-line verdict shown above the findings.
    pub fn verdict(&self) -> String {
        let errors = self.findings.iter().filter(|f| f.severity == Severity::Error).count();
        let derivative = self.findings.iter().filter(|f| f.rule == Rule::Derivative).count();
        match (errors, derivative) {
            (0, 0) => format!(
                "Causality consistent and conflict free: every storage in integral causality, {} state{}",
                self.states.len(),
                if self.states.len() == 1 { "" } else { "s" }
            ),
            (0, d) => format!(
                "Causality consistent, but not conflict free: {d} storage{} in derivative causality, {} state{}",
                if d == 1 { "" } else { "s" },
                self.states.len(),
                if self.states.len() == 1 { "" } else { "s" }
            ),
            (e, _) => format!("{e} problem{} to fix", if e == 1 { "" } else { "s" }),
        }
    }
}

/// How a drawn node was matched to an element of measbot's graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MatchHow {
    /// It was started from that element.
    Origin,
    /// By its name: the component, its last part, the parameter or the lab's symbol.
    Name,
    /// The only one of its kind on the junction matched to its neighbour (or, for a
    /// junction, the one joining the elements matched to its neighbours).
    Position,
    /// The only one of its kind left on both sides.
    Kind,
}

/// One drawn node and measbot's element it stands for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Matched {
    /// The drawn node.
    pub node: u32,
    /// Index in measbot's [`BondGraph::elements`].
    pub element: usize,
    /// How.
    pub how: MatchHow,
}

/// The drawing next to measbot's SCAP result ([`StudentGraph::compare`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudentComparison {
    /// The matched nodes.
    pub matched: Vec<Matched>,
    /// Drawn nodes with no counterpart.
    pub unmatched_nodes: Vec<u32>,
    /// measbot's elements with no counterpart.
    pub unmatched_elements: Vec<usize>,
    /// Drawn bonds whose stroke is elsewhere than SCAP's (or missing), with the text.
    pub stroke_differences: Vec<(u32, String)>,
    /// Whether the drawn states are SCAP's.
    pub same_states: bool,
    /// Everything in words, for the list beside the drawing.
    pub lines: Vec<String>,
}

const SUBSCRIPTS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];

fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| SUBSCRIPTS[c.to_digit(10).unwrap_or(0) as usize])
        .collect()
}

/// A name made comparable: kind prefix (`I:`), `1/`, spaces, `_`, braces and case dropped,
/// subscript digits as digits.
fn normalise(name: &str) -> String {
    let mut s = name.trim();
    if let Some((head, rest)) = s.split_once(':') {
        if PALETTE.iter().any(|k| k.symbol() == head.trim()) || ["MSe", "MSf"].contains(&head.trim()) {
            s = rest.trim();
        }
    }
    let s = s.strip_prefix("1/").unwrap_or(s);
    s.chars()
        .filter(|c| !c.is_whitespace() && !matches!(c, '_' | '{' | '}' | '(' | ')'))
        .map(|c| match SUBSCRIPTS.iter().position(|&d| d == c) {
            Some(k) => char::from_digit(k as u32, 10).unwrap_or(c),
            None => c,
        })
        .flat_map(char::to_lowercase)
        .collect()
}

impl StudentGraph {
    /// An empty drawing.
    pub fn new() -> Self {
        Self::default()
    }

    /// The node with this id.
    pub fn node(&self, id: u32) -> Option<&StudentNode> {
        self.nodes.iter().find(|n| n.id == id)
    }

    /// The bond with this id.
    pub fn bond(&self, id: u32) -> Option<&StudentBond> {
        self.bonds.iter().find(|b| b.id == id)
    }

    /// The bonds at a node, in drawing order.
    pub fn bonds_at(&self, node: u32) -> impl Iterator<Item = &StudentBond> + '_ {
        self.bonds.iter().filter(move |b| b.from == node || b.to == node)
    }

    /// `0₂` for a junction, `I 'L_a'` for an element (unknown id: `#7`).
    pub fn short(&self, id: u32) -> String {
        match self.node(id) {
            Some(n) if n.kind.is_junction() => n.name.clone(),
            Some(n) => format!("{} '{}'", n.kind.symbol(), n.name),
            None => format!("#{id}"),
        }
    }

    /// `0-junction '0₂'` or `I 'L_a'`: the subject of a finding.
    pub fn title(&self, id: u32) -> String {
        match self.node(id) {
            Some(n) if n.kind.is_junction() => format!("{}-junction '{}'", n.kind.symbol(), n.name),
            _ => self.short(id),
        }
    }

    /// `b3 (1₁ → I 'L_a')`.
    pub fn describe_bond(&self, b: &StudentBond) -> String {
        format!("{} ({} → {})", b.name(), self.short(b.from), self.short(b.to))
    }

    /// The label of a bond end's click target: `b3 end at I 'L_a'`.
    pub fn end_label(&self, b: &StudentBond, end: StrokeEnd) -> String {
        format!("{} end at {}", b.name(), self.short(b.end(end)))
    }

    fn next_node_id(&self) -> u32 {
        self.nodes.iter().map(|n| n.id).max().map_or(1, |m| m + 1)
    }

    fn next_bond_id(&self) -> u32 {
        self.bonds.iter().map(|b| b.id).max().map_or(1, |m| m + 1)
    }

    /// The first free default name for a node of `kind`: `0₁`, `1₂`, `R₁`, …
    pub fn default_name(&self, kind: ElementKind) -> String {
        (1..)
            .map(|k| format!("{}{}", kind.symbol(), subscript(k)))
            .find(|n| !self.nodes.iter().any(|m| m.kind == kind && &m.name == n))
            .unwrap_or_default()
    }

    /// Places a node; an empty name gets [`Self::default_name`]. Returns its id.
    pub fn add_node(&mut self, kind: ElementKind, name: &str, x: f64, y: f64) -> u32 {
        let id = self.next_node_id();
        let name = if name.trim().is_empty() {
            self.default_name(kind)
        } else {
            name.trim().to_string()
        };
        self.nodes.push(StudentNode {
            id,
            kind,
            name,
            x,
            y,
            origin: None,
        });
        id
    }

    /// Draws a bond from `from` to `to` (power in that direction, no stroke yet); refused when
    /// an end does not exist, both ends are one node or the two are bonded already.
    pub fn add_bond(&mut self, from: u32, to: u32) -> Result<u32, String> {
        if self.node(from).is_none() || self.node(to).is_none() {
            return Err(format!(
                "no bond: node #{} does not exist",
                if self.node(from).is_none() { from } else { to }
            ));
        }
        if from == to {
            return Err(format!("no bond: {} cannot be bonded to itself", self.short(from)));
        }
        if let Some(b) = self
            .bonds
            .iter()
            .find(|b| (b.from, b.to) == (from, to) || (b.from, b.to) == (to, from))
        {
            return Err(format!(
                "no bond: {} and {} are already bonded ({})",
                self.short(from),
                self.short(to),
                b.name()
            ));
        }
        let id = self.next_bond_id();
        self.bonds.push(StudentBond {
            id,
            from,
            to,
            stroke: None,
            origin: None,
        });
        Ok(id)
    }

    /// Deletes a node and its bonds.
    pub fn remove_node(&mut self, id: u32) {
        self.nodes.retain(|n| n.id != id);
        self.bonds.retain(|b| b.from != id && b.to != id);
    }

    /// Deletes a bond.
    pub fn remove_bond(&mut self, id: u32) {
        self.bonds.retain(|b| b.id != id);
    }

    /// Sets or clears the stroke of a bond.
    pub fn set_stroke(&mut self, bond: u32, stroke: Option<StrokeEnd>) {
        if let Some(b) = self.bonds.iter_mut().find(|b| b.id == bond) {
            b.stroke = stroke;
        }
    }

    /// A click on a bond end: puts the stroke there, or removes it if it was there.
    pub fn toggle_stroke(&mut self, bond: u32, end: StrokeEnd) {
        if let Some(b) = self.bonds.iter_mut().find(|b| b.id == bond) {
            b.stroke = if b.stroke == Some(end) { None } else { Some(end) };
        }
    }

    /// Turns a bond's power direction round, its stroke staying at the same node.
    pub fn reverse(&mut self, bond: u32) {
        if let Some(b) = self.bonds.iter_mut().find(|b| b.id == bond) {
            std::mem::swap(&mut b.from, &mut b.to);
            b.stroke = b.stroke.map(|s| match s {
                StrokeEnd::From => StrokeEnd::To,
                StrokeEnd::To => StrokeEnd::From,
            });
        }
    }

    /// Moves a node to (x, y) [px].
    pub fn move_node(&mut self, id: u32, x: f64, y: f64) {
        if let Some(n) = self.nodes.iter_mut().find(|n| n.id == id) {
            n.x = x;
            n.y = y;
        }
    }

    /// Renames a node; refused when empty.
    pub fn rename(&mut self, id: u32, name: &str) -> Result<(), String> {
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("{}: a name cannot be empty", self.title(id)));
        }
        if let Some(n) = self.nodes.iter_mut().find(|n| n.id == id) {
            n.name = name.to_string();
        }
        Ok(())
    }

    /// measbot's graph with the strokes hidden: the same junctions, elements (named by their
    /// components, junctions `0₁`, `1₁`, … in order), positions and bonds with their power
    /// directions, no causal strokes.
    pub fn from_measbot(graph: &BondGraph) -> StudentGraph {
        let mut s = StudentGraph {
            started_from: Some(graph.title.clone()),
            ..Default::default()
        };
        for e in &graph.elements {
            let name = e.component.clone().unwrap_or_default();
            let id = s.add_node(e.kind, &name, e.x, e.y);
            if let Some(n) = s.nodes.last_mut() {
                n.origin = Some(e.id);
                debug_assert_eq!(n.id, id);
            }
        }
        for b in &graph.bonds {
            let id = s.next_bond_id();
            s.bonds.push(StudentBond {
                id,
                from: b.from as u32 + 1,
                to: b.to as u32 + 1,
                stroke: None,
                origin: Some(b.id),
            });
        }
        s
    }

    /// As JSON (what the app keeps with the lab answers).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// From JSON, checked: unique ids, bonds between existing distinct nodes, finite positions.
    pub fn from_json(json: &str) -> Result<StudentGraph, String> {
        let g: StudentGraph = serde_json::from_str(json).map_err(|e| format!("the drawn bond graph cannot be read: {e}"))?;
        for (k, n) in g.nodes.iter().enumerate() {
            if g.nodes[..k].iter().any(|m| m.id == n.id) {
                return Err(format!("the drawn bond graph cannot be read: two nodes have the id {}", n.id));
            }
            if !(n.x.is_finite() && n.y.is_finite()) {
                return Err(format!(
                    "the drawn bond graph cannot be read: {} has no finite position",
                    g.title(n.id)
                ));
            }
        }
        for (k, b) in g.bonds.iter().enumerate() {
            if g.bonds[..k].iter().any(|c| c.id == b.id) {
                return Err(format!("the drawn bond graph cannot be read: two bonds are called {}", b.name()));
            }
            if g.node(b.from).is_none() || g.node(b.to).is_none() || b.from == b.to {
                return Err(format!(
                    "the drawn bond graph cannot be read: {} joins #{} and #{}, which are not two nodes of the drawing",
                    b.name(),
                    b.from,
                    b.to
                ));
            }
        }
        Ok(g)
    }

    /// Applies the causality rules (module doc), the findings named by element and bond, and
    /// derives the states.
    pub fn check(&self) -> StudentCheck {
        let mut errors = Vec::new();
        let mut warnings = Vec::new();
        let mut states = Vec::new();
        if self.nodes.is_empty() {
            errors.push(Finding {
                severity: Severity::Error,
                rule: Rule::Empty,
                node: None,
                bonds: Vec::new(),
                text: "The drawing is empty: place junctions and elements from the palette, or start from measbot's graph".into(),
            });
        }
        let names = |bonds: &[&StudentBond]| bonds.iter().map(|b| b.name()).collect::<Vec<_>>().join(", ");
        let ids = |bonds: &[&StudentBond]| bonds.iter().map(|b| b.id).collect::<Vec<_>>();
        for b in self.bonds.iter().filter(|b| b.stroke.is_none()) {
            errors.push(Finding {
                severity: Severity::Error,
                rule: Rule::MissingStroke,
                node: None,
                bonds: vec![b.id],
                text: format!(
                    "{} has no causal stroke: click the end that receives the effort",
                    self.describe_bond(b)
                ),
            });
        }
        for n in &self.nodes {
            let at: Vec<&StudentBond> = self.bonds_at(n.id).collect();
            let title = self.title(n.id);
            let finding = |severity, rule, bonds: &[&StudentBond], text: String| Finding {
                severity,
                rule,
                node: Some(n.id),
                bonds: ids(bonds),
                text,
            };
            let all_marked = at.iter().all(|b| b.stroke.is_some());
            let into = |b: &StudentBond| b.effort_to() == Some(n.id);
            let away = |b: &StudentBond| b.stroke.is_some() && b.effort_to() != Some(n.id);
            let wanted = if n.kind.is_junction() {
                2..=usize::MAX
            } else if n.kind.is_two_port() {
                2..=2
            } else {
                1..=1
            };
            if !wanted.contains(&at.len()) {
                let (severity, what) = if n.kind.is_junction() {
                    (
                        if at.is_empty() { Severity::Error } else { Severity::Warning },
                        "a junction joins at least two",
                    )
                } else if n.kind.is_two_port() {
                    (Severity::Error, "a two-port has exactly two")
                } else {
                    (Severity::Error, "a one-port has exactly one")
                };
                let text = if at.is_empty() {
                    format!("{title} is not connected: {what} bonds")
                } else {
                    format!(
                        "{title} has {} bond{} ({}); {what}",
                        at.len(),
                        if at.len() == 1 { "" } else { "s" },
                        names(&at)
                    )
                };
                let f = finding(severity, Rule::Ports, &at, text);
                if severity == Severity::Error {
                    errors.push(f);
                } else {
                    warnings.push(f);
                }
                if !n.kind.is_junction() {
                    continue;
                }
            }
            match n.kind {
                ElementKind::Zero | ElementKind::One => {
                    let zero = n.kind == ElementKind::Zero;
                    let what = if zero { "effort" } else { "flow" };
                    // 0: the effort comes in where the stroke is at the junction; 1: the flow
                    // comes in where the stroke is at the other end
                    let bringing: Vec<&StudentBond> = at.iter().copied().filter(|b| if zero { into(b) } else { away(b) }).collect();
                    if bringing.len() > 1 {
                        errors.push(finding(
                            Severity::Error,
                            Rule::Junction,
                            &bringing,
                            format!(
                                "{title}: {} bonds impose {what} ({}); exactly one may",
                                bringing.len(),
                                names(&bringing)
                            ),
                        ));
                    } else if bringing.is_empty() && all_marked && !at.is_empty() {
                        errors.push(finding(
                            Severity::Error,
                            Rule::Junction,
                            &at,
                            format!("{title}: no bond imposes {what} ({} all take it); exactly one must", names(&at)),
                        ));
                    }
                }
                ElementKind::Se | ElementKind::MSe => {
                    if let Some(b) = at.first().filter(|b| into(b)) {
                        errors.push(finding(
                            Severity::Error,
                            Rule::Source,
                            &[*b],
                            format!(
                                "{title}: the stroke of {} is at the source, so it would receive the effort; an effort source imposes its effort — the stroke belongs at the other end",
                                b.name()
                            ),
                        ));
                    }
                }
                ElementKind::Sf | ElementKind::MSf => {
                    if let Some(b) = at.first().filter(|b| away(b)) {
                        errors.push(finding(
                            Severity::Error,
                            Rule::Source,
                            &[*b],
                            format!(
                                "{title}: the stroke of {} is away from the source, so the source would impose the effort; a flow source imposes its flow — the stroke belongs at the source",
                                b.name()
                            ),
                        ));
                    }
                }
                ElementKind::TF | ElementKind::GY if all_marked => {
                    let at_it = at.iter().filter(|b| into(b)).count();
                    let tf = n.kind == ElementKind::TF;
                    let broken = if tf { at_it != 1 } else { at_it == 1 };
                    if broken {
                        let how = match at_it {
                            0 => format!("neither stroke is at it ({})", names(&at)),
                            2 => format!("both strokes are at it ({})", names(&at)),
                            _ => {
                                let (a, b): (Vec<&StudentBond>, Vec<&StudentBond>) = at.iter().copied().partition(|b| into(b));
                                format!("the stroke of {} is at it, that of {} away", names(&a), names(&b))
                            }
                        };
                        let rule = if tf {
                            "a transformer passes causality through: one stroke at it, one away"
                        } else {
                            "a gyrator turns causality: both strokes at it or both away"
                        };
                        errors.push(finding(
                            Severity::Error,
                            if tf { Rule::Transformer } else { Rule::Gyrator },
                            &at,
                            format!("{title}: {how}; {rule}"),
                        ));
                    }
                }
                ElementKind::I | ElementKind::C => {
                    let Some(b) = at.first().filter(|b| b.stroke.is_some()) else {
                        continue;
                    };
                    let i = n.kind == ElementKind::I;
                    let other = self.short(b.other(n.id));
                    if into(b) == i {
                        let (name, text) = if i {
                            (
                                format!("p of {title}"),
                                format!(
                                    "integral causality: the stroke of {} is at the I, it receives the effort and integrates it, p = ∫e dt; f = p/I",
                                    b.name()
                                ),
                            )
                        } else {
                            (
                                format!("q of {title}"),
                                format!(
                                    "integral causality: the stroke of {} is at {other}, the C receives the flow and integrates it, q = ∫f dt; e = q/C",
                                    b.name()
                                ),
                            )
                        };
                        states.push(StudentState { node: n.id, name, text });
                    } else {
                        let text = if i {
                            format!("{title}: derivative causality — the stroke of {} is at {other}, so the I receives the flow and gives e = dp/dt: no state of its own (allowed where it moves with another storage, as two inductors in series; otherwise give it integral causality)", b.name())
                        } else {
                            format!("{title}: derivative causality — the stroke of {} is at the C, so it receives the effort and gives f = dq/dt: no state of its own", b.name())
                        };
                        warnings.push(finding(Severity::Warning, Rule::Derivative, &[*b], text));
                    }
                }
                _ => {}
            }
        }
        errors.extend(warnings);
        StudentCheck { findings: errors, states }
    }

    /// Matches the drawing to measbot's graph of the same system (origin, then name or lab
    /// symbol — `params` gives the symbols' values —, then position, then kind) and says which
    /// strokes differ from SCAP's and whether the states are the same.
    pub fn compare(&self, measbot: &BondGraph, params: &Parameters) -> StudentComparison {
        let m = measbot;
        let mut matched: Vec<Matched> = Vec::new();
        let of_node = |matched: &[Matched], id: u32| matched.iter().find(|x| x.node == id).map(|x| x.element);
        let taken = |matched: &[Matched], e: usize| matched.iter().any(|x| x.element == e);
        // 1. origin, when the element is still of the same kind
        for n in &self.nodes {
            if let Some(e) = n.origin.filter(|&e| m.elements.get(e).is_some_and(|x| x.kind == n.kind)) {
                if !taken(&matched, e) {
                    matched.push(Matched {
                        node: n.id,
                        element: e,
                        how: MatchHow::Origin,
                    });
                }
            }
        }
        // 2. names of the one- and two-ports
        let keys = |k: usize| -> Vec<String> {
            let e = &m.elements[k];
            let mut keys = Vec::new();
            if let Some(c) = &e.component {
                keys.push(normalise(c));
                keys.extend(c.rsplit('.').next().map(normalise));
            }
            if let Some(p) = &e.parameter {
                keys.push(normalise(&p.symbol));
                for &key in ParamKey::ALL {
                    let v = params.get(key);
                    if v != 0.0 && ((v - p.value).abs() <= 1e-9 * v.abs()) {
                        keys.push(normalise(info_for(key).symbol));
                    }
                }
            }
            keys
        };
        let all_keys: Vec<Vec<String>> = (0..m.elements.len()).map(keys).collect();
        for n in self.nodes.iter().filter(|n| !n.kind.is_junction()) {
            if of_node(&matched, n.id).is_some() {
                continue;
            }
            let name = normalise(&n.name);
            let hits: Vec<usize> = (0..m.elements.len())
                .filter(|&k| m.elements[k].kind == n.kind && !taken(&matched, k) && all_keys[k].contains(&name))
                .collect();
            if let [k] = hits[..] {
                matched.push(Matched {
                    node: n.id,
                    element: k,
                    how: MatchHow::Name,
                });
            }
        }
        // 3. position and kind, until nothing changes
        let neighbours_m = |e: usize| m.neighbours(e);
        loop {
            let before = matched.len();
            for n in &self.nodes {
                if of_node(&matched, n.id).is_some() {
                    continue;
                }
                let around: Vec<u32> = self.bonds_at(n.id).map(|b| b.other(n.id)).collect();
                let mapped: Vec<usize> = around.iter().filter_map(|&o| of_node(&matched, o)).collect();
                let candidates: Vec<usize> = (0..m.elements.len())
                    .filter(|&k| m.elements[k].kind == n.kind && !taken(&matched, k))
                    .filter(|&k| {
                        let nb = neighbours_m(k);
                        !mapped.is_empty() && mapped.iter().all(|x| nb.contains(x))
                    })
                    .collect();
                if let [k] = candidates[..] {
                    matched.push(Matched {
                        node: n.id,
                        element: k,
                        how: MatchHow::Position,
                    });
                }
            }
            for kind in PALETTE.iter().chain(&[ElementKind::MSe, ElementKind::MSf]) {
                let left: Vec<u32> = self
                    .nodes
                    .iter()
                    .filter(|n| n.kind == *kind && of_node(&matched, n.id).is_none())
                    .map(|n| n.id)
                    .collect();
                let theirs: Vec<usize> = (0..m.elements.len())
                    .filter(|&k| m.elements[k].kind == *kind && !taken(&matched, k))
                    .collect();
                if let ([node], [element]) = (&left[..], &theirs[..]) {
                    matched.push(Matched {
                        node: *node,
                        element: *element,
                        how: MatchHow::Kind,
                    });
                }
            }
            if matched.len() == before {
                break;
            }
        }
        let label = |k: usize| m.elements[k].label.clone();
        let mut lines = Vec::new();
        let unmatched_nodes: Vec<u32> = self
            .nodes
            .iter()
            .map(|n| n.id)
            .filter(|&id| of_node(&matched, id).is_none())
            .collect();
        let unmatched_elements: Vec<usize> = (0..m.elements.len()).filter(|&k| !taken(&matched, k)).collect();
        let by_name: Vec<String> = matched
            .iter()
            .filter(|x| x.how != MatchHow::Origin && !self.node(x.node).is_some_and(|n| n.kind.is_junction()))
            .map(|x| {
                let how = match x.how {
                    MatchHow::Name => "by name",
                    MatchHow::Position => "by position",
                    _ => "the only one of its kind",
                };
                format!("{} = {} ({how})", self.short(x.node), label(x.element))
            })
            .collect();
        if !by_name.is_empty() {
            lines.push(format!("Matched to measbot's elements: {}", by_name.join("; ")));
        }
        if !unmatched_nodes.is_empty() {
            lines.push(format!(
                "No counterpart in measbot's graph for {} (measbot merges junctions of one type and drops those with only two bonds)",
                unmatched_nodes.iter().map(|&id| self.short(id)).collect::<Vec<_>>().join(", ")
            ));
        }
        if !unmatched_elements.is_empty() {
            lines.push(format!(
                "measbot's graph also has {}, which your drawing does not",
                unmatched_elements
                    .iter()
                    .map(|&k| if m.elements[k].kind.is_junction() {
                        format!("a {}-junction", m.elements[k].kind.symbol())
                    } else {
                        label(k)
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        // strokes bond by bond
        let mut stroke_differences = Vec::new();
        let mut compared = 0;
        for b in &self.bonds {
            let (Some(f), Some(t)) = (of_node(&matched, b.from), of_node(&matched, b.to)) else {
                continue;
            };
            let Some(mb) = m.bonds.iter().find(|x| (x.from, x.to) == (f, t) || (x.from, x.to) == (t, f)) else {
                lines.push(format!(
                    "{}: measbot's graph has no bond between {} and {}",
                    self.describe_bond(b),
                    label(f),
                    label(t)
                ));
                continue;
            };
            compared += 1;
            let theirs = mb.effort_to();
            let theirs_node = if theirs == f { b.from } else { b.to };
            match b.effort_to() {
                Some(x) if x == theirs_node => {}
                Some(x) => stroke_differences.push((
                    b.id,
                    format!(
                        "{}: your stroke is at {}, SCAP's at {}",
                        self.describe_bond(b),
                        self.short(x),
                        self.short(theirs_node)
                    ),
                )),
                None => stroke_differences.push((
                    b.id,
                    format!("{}: no stroke yet, SCAP's is at {}", self.describe_bond(b), self.short(theirs_node)),
                )),
            }
        }
        if stroke_differences.is_empty() {
            lines.push(format!("Strokes: all {compared} compared bonds have SCAP's causality"));
        } else {
            lines.push(format!(
                "Strokes: {} of {compared} compared bonds differ from SCAP's",
                stroke_differences.len()
            ));
            lines.extend(stroke_differences.iter().map(|(_, t)| format!("  {t}")));
        }
        // states
        let check = self.check();
        let yours: Vec<Option<usize>> = check.states.iter().map(|s| of_node(&matched, s.node)).collect();
        let scap: Vec<usize> = m.states.iter().map(|s| s.element).collect();
        let same_states = yours.len() == scap.len() && yours.iter().all(|y| y.is_some_and(|e| scap.contains(&e)));
        let your_names: Vec<String> = check.states.iter().map(|s| s.name.clone()).collect();
        let scap_names: Vec<String> = m.states.iter().map(|s| format!("{} [{}]", s.name, s.unit)).collect();
        if same_states {
            lines.push(format!(
                "States: yours are SCAP's — {} ({})",
                your_names.join(", "),
                scap_names.join(", ")
            ));
        } else {
            lines.push(format!(
                "States: yours {}; SCAP's {}",
                if your_names.is_empty() {
                    "none".to_string()
                } else {
                    your_names.join(", ")
                },
                scap_names.join(", ")
            ));
            for (s, e) in check.states.iter().zip(&yours) {
                if !e.is_some_and(|e| scap.contains(&e)) {
                    lines.push(format!("  {}: SCAP gives it no state", s.name));
                }
            }
            for st in &m.states {
                if !yours.contains(&Some(st.element)) {
                    lines.push(format!("  {}: a state in SCAP's graph ({}), not in yours", st.name, st.quantity));
                }
            }
        }
        if m.derivative_elements().next().is_some() && check.passed() && !stroke_differences.is_empty() {
            lines.push("Which of two dependent storages takes derivative causality is a choice (SCAP takes them in the network's order): a drawing that passes the check with the other one in derivative causality is as right".into());
        }
        StudentComparison {
            matched,
            unmatched_nodes,
            unmatched_elements,
            stroke_differences,
            same_states,
            lines,
        }
    }
}

#[cfg(test)]
mod tests {
    //! Each graph below is drawn by hand with its strokes typed from the rules, not from SCAP.
    use super::*;
    use crate::robot;
    use crate::scenario::Scenario;
    use StrokeEnd::{From, To};

    fn measbot(s: Scenario) -> BondGraph {
        BondGraph::from_network(&robot::network(&s.parameters(), &s.fidelity()).unwrap()).unwrap()
    }

    /// Draws `bonds` as (from, to, stroke) between the nodes in `nodes` order (ids 1, 2, …).
    fn drawn(nodes: &[(ElementKind, &str)], bonds: &[(u32, u32, StrokeEnd)]) -> StudentGraph {
        let mut g = StudentGraph::new();
        for (k, (kind, name)) in nodes.iter().enumerate() {
            g.add_node(*kind, name, 100.0 * k as f64, 50.0);
        }
        for &(f, t, s) in bonds {
            let b = g.add_bond(f, t).unwrap();
            g.set_stroke(b, Some(s));
        }
        g
    }

    fn errors(c: &StudentCheck) -> Vec<(Rule, Option<u32>, Vec<u32>)> {
        c.findings
            .iter()
            .filter(|f| f.severity == Severity::Error)
            .map(|f| (f.rule, f.node, f.bonds.clone()))
            .collect()
    }

    use ElementKind::{One, Se, Sf, Zero, C, GY, I, R, TF};

    /// Series RLC on a voltage source: Se → 1 {R, I, C}. By hand: the I sets the common
    /// current (stroke at the I, the only bond bringing flow in); Se, R and C take it (strokes
    /// at the 1-junction): R gives e = R·f, the C integrates its flow. States p of I, q of C.
    fn rlc(r_stroke: StrokeEnd) -> StudentGraph {
        drawn(
            &[(Se, "u"), (One, ""), (R, "R"), (I, "L"), (C, "C")],
            &[(1, 2, To), (2, 3, r_stroke), (2, 4, To), (2, 5, From)],
        )
    }

    #[test]
    fn a_correct_rlc_graph_passes_with_the_flux_and_the_charge_as_states() {
        let c = rlc(From).check();
        assert!(c.passed() && c.findings.is_empty(), "{:?}", c.findings);
        let states: Vec<&str> = c.states.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(states, ["p of I 'L'", "q of C 'C'"]);
        assert!(c.verdict().starts_with("Causality consistent and conflict free"), "{}", c.verdict());
    }

    /// The R's stroke moved to the R: the R now brings the flow in as well as the I.
    #[test]
    fn two_flows_into_a_1_junction_are_named_with_both_bonds() {
        let c = rlc(To).check();
        assert_eq!(errors(&c), [(Rule::Junction, Some(2), vec![2, 3])]);
        assert_eq!(c.findings[0].text, "1-junction '1₁': 2 bonds impose flow (b2, b3); exactly one may");
        assert_eq!(c.findings.len(), 1);
    }

    /// Sf → 0 {C, R} (parallel RC on a current source). By hand: the C gives the common effort
    /// (stroke at the 0-junction), the Sf and the R take it (strokes at them). Then the R's
    /// stroke at the junction: two bonds bring effort in.
    #[test]
    fn a_0_junction_with_two_efforts_in_is_named_once() {
        let ok = drawn(
            &[(Sf, "i"), (Zero, ""), (C, "C"), (R, "R")],
            &[(1, 2, From), (2, 3, From), (2, 4, To)],
        );
        assert!(ok.check().passed(), "{:?}", ok.check().findings);
        assert_eq!(ok.check().states.len(), 1);
        let bad = drawn(
            &[(Sf, "i"), (Zero, ""), (C, "C"), (R, "R")],
            &[(1, 2, From), (2, 3, From), (2, 4, From)],
        );
        let c = bad.check();
        assert_eq!(errors(&c), [(Rule::Junction, Some(2), vec![2, 3])]);
        assert_eq!(
            c.findings[0].text,
            "0-junction '0₁': 2 bonds impose effort (b2, b3); exactly one may"
        );
        // and none at all: every bond takes the effort
        let none = drawn(
            &[(Sf, "i"), (Zero, ""), (C, "C"), (R, "R")],
            &[(1, 2, From), (2, 3, To), (2, 4, To)],
        );
        let c = none.check();
        assert_eq!(errors(&c), [(Rule::Junction, Some(2), vec![1, 2, 3])]);
        assert!(c.findings[0].text.contains("no bond imposes effort (b1, b2, b3 all take it)"));
    }

    /// Se → I with the stroke at the Se: the source would receive the effort (and the I,
    /// given the flow, is in derivative causality: a warning, no second error).
    #[test]
    fn sources_must_impose_their_variable() {
        let c = drawn(&[(Se, "u"), (I, "L")], &[(1, 2, From)]).check();
        assert_eq!(errors(&c), [(Rule::Source, Some(1), vec![1])]);
        assert!(c.findings.iter().any(|f| f.rule == Rule::Derivative && f.node == Some(2)));
        let c = drawn(&[(Sf, "i"), (C, "C")], &[(1, 2, To)]).check();
        assert_eq!(errors(&c), [(Rule::Source, Some(1), vec![1])]);
        assert!(c.findings[0].text.starts_with("Sf 'i': the stroke of b1 is away from the source"));
        // the right way round: Se → I integral, Sf → C integral, no finding
        assert!(drawn(&[(Se, "u"), (I, "L")], &[(1, 2, To)]).check().findings.is_empty());
        assert!(drawn(&[(Sf, "i"), (C, "C")], &[(1, 2, From)]).check().findings.is_empty());
    }

    /// Se → TF → I: the TF passes the Se's effort on (stroke at the TF on b1, away on b2, the
    /// I integrates); with both strokes at the TF the rule is broken. Se → GY → C: the GY turns
    /// it (both strokes at the GY, the C integrates its flow); one at it, one away breaks it.
    #[test]
    fn two_ports_pass_or_turn_the_causality() {
        let tf = |s| drawn(&[(Se, "u"), (TF, "n"), (I, "J")], &[(1, 2, To), (2, 3, s)]);
        let c = tf(To).check();
        assert!(c.findings.is_empty(), "{:?}", c.findings);
        let c = tf(From).check();
        assert_eq!(errors(&c), [(Rule::Transformer, Some(2), vec![1, 2])]);
        assert_eq!(
            c.findings[0].text,
            "TF 'n': both strokes are at it (b1, b2); a transformer passes causality through: one stroke at it, one away"
        );
        let gy = |s| drawn(&[(Se, "u"), (GY, "k_τ"), (C, "k")], &[(1, 2, To), (2, 3, s)]);
        let c = gy(From).check();
        assert!(c.findings.is_empty(), "{:?}", c.findings);
        assert_eq!(c.states.len(), 1);
        let c = gy(To).check();
        assert_eq!(errors(&c), [(Rule::Gyrator, Some(2), vec![1, 2])]);
        assert!(c.findings[0].text.contains("the stroke of b1 is at it, that of b2 away"));
    }

    #[test]
    fn ports_missing_strokes_and_an_empty_drawing_are_named() {
        assert_eq!(errors(&StudentGraph::new().check()), [(Rule::Empty, None, vec![])]);
        let mut g = drawn(&[(Se, "u"), (One, ""), (R, "R"), (One, "")], &[(1, 2, To), (2, 3, To)]);
        let b = g.add_bond(3, 4).unwrap();
        let c = g.check();
        assert_eq!(
            errors(&c),
            [(Rule::MissingStroke, None, vec![b]), (Rule::Ports, Some(3), vec![2, 3])]
        );
        assert_eq!(c.findings[1].text, "R 'R' has 2 bonds (b2, b3); a one-port has exactly one");
        // the second 1-junction has one bond: a warning
        assert!(c
            .findings
            .iter()
            .any(|f| f.severity == Severity::Warning && f.rule == Rule::Ports && f.node == Some(4)));
        assert!(g.add_bond(2, 2).is_err() && g.add_bond(2, 1).unwrap_err().contains("already bonded (b1)"));
    }

    /// The free-shaft motor drawn by hand in the lab's symbols: Se 'u' → 1₁ {R 'R_a', I 'L_a',
    /// GY 'k_τ'} → 1₂ {I 'J_m', R 'b_m', Se 'T_load'}. By hand: L_a sets i (stroke at it), the
    /// Se, R_a and the GY take it (strokes at 1₁); the GY turns causality (its second stroke at
    /// 1₂, giving k_τ·i); J_m sets ω (stroke at it), b_m and T_load take it (strokes at 1₂).
    #[test]
    fn the_hand_drawn_motor_has_scaps_strokes_and_states() {
        let g = drawn(
            &[
                (Se, "u"),
                (One, ""),
                (R, "R_a"),
                (I, "L_a"),
                (GY, "k_τ"),
                (One, ""),
                (I, "J_m"),
                (R, "b_m"),
                (Se, "T_load"),
            ],
            &[
                (1, 2, To),
                (2, 3, From),
                (2, 4, To),
                (2, 5, From),
                (5, 6, To),
                (6, 7, To),
                (6, 8, From),
                (6, 9, From),
            ],
        );
        let c = g.check();
        assert!(c.passed() && c.findings.is_empty(), "{:?}", c.findings);
        let m = measbot(Scenario::MotorFreeShaft);
        let cmp = g.compare(&m, &Scenario::MotorFreeShaft.parameters());
        assert!(
            cmp.unmatched_nodes.is_empty() && cmp.unmatched_elements.is_empty(),
            "{:?}",
            cmp.lines
        );
        let element = |id: u32| {
            cmp.matched
                .iter()
                .find(|x| x.node == id)
                .map(|x| (m.elements[x.element].label.as_str(), x.how))
        };
        assert_eq!(
            element(7),
            Some(("I: motor", MatchHow::Name)),
            "J_m is the lab's symbol of the rotor inertia"
        );
        assert_eq!(element(8), Some(("R: motor.friction", MatchHow::Name)));
        assert_eq!(element(9), Some(("Se: T_load", MatchHow::Name)));
        assert_eq!(element(4).map(|e| e.0), Some("I: motor.L"));
        assert_eq!(element(1).map(|e| e.0), Some("Se: source"));
        assert!(cmp.stroke_differences.is_empty(), "{:?}", cmp.stroke_differences);
        assert!(cmp.same_states, "{:?}", cmp.lines);
        // R_a's stroke moved to the R: the R brings the flow into 1₁ as well as L_a — that
        // bond differs from SCAP's, and the check names the junction with both bonds
        let mut wrong = g.clone();
        wrong.set_stroke(2, Some(To));
        let cmp = wrong.compare(&m, &Scenario::MotorFreeShaft.parameters());
        assert_eq!(cmp.stroke_differences.len(), 1);
        assert_eq!(
            cmp.stroke_differences[0],
            (2, "b2 (1₁ → R 'R_a'): your stroke is at R 'R_a', SCAP's at 1₁".to_string())
        );
        assert!(cmp.same_states);
        assert_eq!(errors(&wrong.check()), [(Rule::Junction, Some(2), vec![2, 3])]);
    }

    /// measbot's graph with the strokes hidden, then every stroke set as SCAP set it: no
    /// difference, the same states, and the check agrees with SCAP on which storages are in
    /// derivative causality (the two inductors, the rigidly coupled inertias).
    #[test]
    fn starting_from_measbots_graph_with_scaps_strokes_gives_no_differences() {
        let mut tried = 0;
        for &s in Scenario::ALL {
            let m = measbot(s);
            let mut g = StudentGraph::from_measbot(&m);
            assert_eq!((g.nodes.len(), g.bonds.len()), (m.elements.len(), m.bonds.len()));
            assert!(g.bonds.iter().all(|b| b.stroke.is_none()), "strokes hidden");
            let hidden = g.check();
            assert_eq!(
                hidden.findings.iter().filter(|f| f.rule == Rule::MissingStroke).count(),
                m.bonds.len()
            );
            for b in &m.bonds {
                g.set_stroke(b.id as u32 + 1, Some(b.stroke));
            }
            let c = g.check();
            let cmp = g.compare(&m, &s.parameters());
            assert!(cmp.stroke_differences.is_empty(), "{}: {:?}", s.name(), cmp.stroke_differences);
            assert!(cmp.same_states, "{}: {:?}", s.name(), cmp.lines);
            if m.conflicts.iter().any(|c| {
                matches!(
                    c.kind,
                    super::super::ConflictKind::OverDetermined
                        | super::super::ConflictKind::Sources
                        | super::super::ConflictKind::AlgebraicLoop
                )
            }) {
                continue;
            }
            assert!(c.passed(), "{}: {:?}", s.name(), c.findings);
            let derivative: Vec<usize> = c
                .findings
                .iter()
                .filter(|f| f.rule == Rule::Derivative)
                .filter_map(|f| f.node.map(|n| n as usize - 1))
                .collect();
            let scap: Vec<usize> = m.derivative_elements().map(|e| e.id).collect();
            assert_eq!(derivative, scap, "{}", s.name());
            tried += 1;
        }
        assert!(tried >= 8, "{tried} scenarios compared");
    }

    #[test]
    fn the_drawing_survives_json_and_bad_json_is_refused_by_name() {
        let g = StudentGraph::from_measbot(&measbot(Scenario::MotorTwoInductors));
        let back = StudentGraph::from_json(&g.to_json()).unwrap();
        assert_eq!(back, g);
        let e = StudentGraph::from_json(r#"{"nodes":[{"id":1,"kind":"R","name":"R","x":0,"y":0}],"bonds":[{"id":1,"from":1,"to":5}]}"#)
            .unwrap_err();
        assert!(e.contains("b1 joins #1 and #5"), "{e}");
        assert!(StudentGraph::from_json("{")
            .unwrap_err()
            .starts_with("the drawn bond graph cannot be read"));
    }

    /// The lab's tip: the motor's graph has two effort sources, the voltage and the load
    /// torque. On the free shaft T_load = 0 is an Se on the rotor's 1-junction; a held shaft
    /// (locked rotor) or the robot's belt has no such source.
    #[test]
    fn the_free_shaft_motor_has_the_load_torque_as_second_effort_source() {
        let m = measbot(Scenario::MotorFreeShaft);
        let se: Vec<&str> = m.elements.iter().filter(|e| e.kind == Se).map(|e| e.label.as_str()).collect();
        assert_eq!(se, ["Se: source", "Se: T_load"]);
        let load = m.element_of("T_load").unwrap();
        let rotor = m.element_of("motor").unwrap().id;
        let j = m.neighbours(load.id)[0];
        assert!(m.elements[j].kind == One && m.neighbours(j).contains(&rotor));
        assert_eq!(load.parameter.as_ref().map(|p| (p.value, p.unit.as_str())), Some((0.0, "N·m")));
        assert!(m.conflicts.is_empty());
        for s in [Scenario::MotorLockedRotor, Scenario::RobotCurrentStep] {
            assert!(measbot(s).element_of("T_load").is_none(), "{}", s.name());
        }
    }
}
