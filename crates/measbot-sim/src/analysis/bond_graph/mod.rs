//! Bond graphs (seed 001, Session 1 Preparation 1 and exercises 3–4): the power structure of a
//! component [`Network`] as 0- and 1-junctions, sources `Se`/`Sf`/`MSe`, storages `I` and `C`,
//! dissipators `R`, transformers `TF` and gyrators `GY`, joined by power bonds; causality by the
//! sequential causality assignment procedure (SCAP); the states it implies, compared with the
//! states the composer chose.
//!
//! Variables: effort e = voltage u [V], torque τ [N·m] or force F [N]; flow f = current i [A],
//! angular velocity ω [rad/s] or velocity v [m/s]. Energy variables: the momentum p = ∫e dt of an
//! `I` (flux linkage of an inductor [V·s], angular momentum J·ω [N·m·s], momentum m·v [N·s]) and
//! the displacement q = ∫f dt of a `C` (spring deflection δ [m] or [rad]).
//!
//! The steps, one module each:
//! 1. `build` — network → junction structure: a 0-junction per electrical node and per
//!    spring/damper force, a 1-junction per velocity and per electrical branch current; the
//!    references removed (ground: zero effort, frame: zero flow), adjacent junctions of the same
//!    type merged, 2-port pass-through junctions removed.
//! 2. `causality` — SCAP: sources first, then storages one at a time preferring integral
//!    causality, then the R's, each followed by propagation through the junction rules and
//!    TF/GY; storages in derivative causality explained ([`Conflict`]); the states.
//! 3. `compare` — the bond graph's states next to [`Network::compose`]'s.
//! 4. `layout` — coordinates, left to right along the power path from the source.
//! 5. `svg` — [`BondGraph::to_svg`]; the structure is serialisable (serde) as JSON.
//!
//! ```
//! use measbot_sim::analysis::bond_graph::{BondGraph, Causality};
//! use measbot_sim::robot::{self, Fidelity};
//! use measbot_sim::scenario::Scenario;
//! # fn main() -> Result<(), measbot_sim::SimError> {
//! let s = Scenario::MotorFreeShaft;
//! let graph = BondGraph::from_network(&robot::network(&s.parameters(), &s.fidelity())?)?;
//! // Preparation 1: conflict free, the states are the flux linkage of the inductor and the
//! // angular momentum of the rotor
//! assert!(graph.conflicts.is_empty());
//! let states: Vec<&str> = graph.states.iter().map(|s| s.name.as_str()).collect();
//! assert_eq!(states, ["motor.p", "motor.L.p"]);
//! assert!(graph.elements.iter().all(|e| e.causality != Some(Causality::Derivative)));
//! # Ok(()) }
//! ```

mod build;
mod causality;
mod compare;
mod layout;
pub mod student;
mod svg;
#[cfg(test)]
mod tests;

pub use layout::{BondMarks, ANNOTATION_PX, JUNCTION_PX, MARK_PX, NAME_PX, SYMBOL_PX};

use crate::compose::Network;
use crate::error::SimError;
use serde::{Deserialize, Serialize};

/// What a bond-graph element is.
///
/// Components that carry no power (signal blocks such as Gain or Integrator, sensors) are not
/// elements: they belong in [`BondGraph::signal_parts`]; a modulated source driven by a signal
/// is `MSe` (an `MSf` variant joins it when a signal-driven current source exists).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ElementKind {
    /// 0-junction: common effort, flows sum to zero (Σ ± f = 0).
    #[serde(rename = "0")]
    Zero,
    /// 1-junction: common flow, efforts sum to zero (Σ ± e = 0).
    #[serde(rename = "1")]
    One,
    /// Effort source: e imposed (voltage source u_m, constant force −m·g).
    Se,
    /// Flow source: f imposed (ideal current source i).
    Sf,
    /// Modulated effort source: e set by a signal (the PI current controller's voltage
    /// u = sat(K_p·e + K_i·z), e = i_ref − i).
    MSe,
    /// Modulated flow source: f set by a signal (`SignalCurrent`: the loop current is its input).
    MSf,
    /// Resistor: e = R·f (resistance R, viscous friction b, damping d).
    R,
    /// Capacitor: q = ∫f dt, e = q/C (a spring: C = 1/k, e = k·δ).
    C,
    /// Inertia: p = ∫e dt, f = p/I (an inductor: p = Φ, i = Φ/L; a body: p = J·ω or m·v).
    I,
    /// Transformer: e₁ = n·e₂, f₂ = n·f₁ (a gear: φ = n·s, IdealGearR2T, IdealGear).
    TF,
    /// Gyrator: e₁ = r·f₂, e₂ = r·f₁ (the rotational EMF: U = k_τ·ω, τ = k_τ·i).
    GY,
}

impl ElementKind {
    /// The symbol drawn for it (`0`, `1`, `Se`, `I`, `TF`, …).
    pub fn symbol(self) -> &'static str {
        match self {
            ElementKind::Zero => "0",
            ElementKind::One => "1",
            ElementKind::Se => "Se",
            ElementKind::Sf => "Sf",
            ElementKind::MSe => "MSe",
            ElementKind::MSf => "MSf",
            ElementKind::R => "R",
            ElementKind::C => "C",
            ElementKind::I => "I",
            ElementKind::TF => "TF",
            ElementKind::GY => "GY",
        }
    }

    /// True for the flow sources Sf and MSf (they impose f).
    pub fn imposes_flow(self) -> bool {
        matches!(self, ElementKind::Sf | ElementKind::MSf)
    }

    /// True for the junctions 0 and 1.
    pub fn is_junction(self) -> bool {
        matches!(self, ElementKind::Zero | ElementKind::One)
    }

    /// True for the storages I and C (the elements that can carry a state).
    pub fn is_storage(self) -> bool {
        matches!(self, ElementKind::I | ElementKind::C)
    }

    /// True for the sources Se, Sf, MSe, MSf.
    pub fn is_source(self) -> bool {
        matches!(self, ElementKind::Se | ElementKind::Sf | ElementKind::MSe | ElementKind::MSf)
    }

    /// True for the two-ports TF and GY.
    pub fn is_two_port(self) -> bool {
        matches!(self, ElementKind::TF | ElementKind::GY)
    }
}

/// The energy domain of a bond: what its effort and flow are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BondDomain {
    /// Effort u [V], flow i [A].
    Electrical,
    /// Effort τ [N·m], flow ω [rad/s].
    Rotational,
    /// Effort F [N], flow v [m/s].
    Translational,
}

impl BondDomain {
    /// The effort's symbol and unit (`u [V]`).
    pub fn effort(self) -> &'static str {
        match self {
            BondDomain::Electrical => "u [V]",
            BondDomain::Rotational => "τ [N·m]",
            BondDomain::Translational => "F [N]",
        }
    }

    /// The flow's symbol and unit (`i [A]`).
    pub fn flow(self) -> &'static str {
        match self {
            BondDomain::Electrical => "i [A]",
            BondDomain::Rotational => "ω [rad/s]",
            BondDomain::Translational => "v [m/s]",
        }
    }

    /// Unit of the momentum p = ∫e dt of an I in this domain.
    pub fn momentum_unit(self) -> &'static str {
        match self {
            BondDomain::Electrical => "V·s",
            BondDomain::Rotational => "N·m·s",
            BondDomain::Translational => "N·s",
        }
    }

    /// Unit of the displacement q = ∫f dt of a C in this domain.
    pub fn displacement_unit(self) -> &'static str {
        match self {
            BondDomain::Electrical => "A·s",
            BondDomain::Rotational => "rad",
            BondDomain::Translational => "m",
        }
    }

    /// The domain of a mechanical flange's domain.
    pub fn of(domain: crate::elements::Domain) -> BondDomain {
        match domain {
            crate::elements::Domain::Rotational => BondDomain::Rotational,
            crate::elements::Domain::Translational => BondDomain::Translational,
        }
    }
}

/// The causality an element ended up with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Causality {
    /// Storage with its effort (I) or flow (C) as input: p = ∫e dt or q = ∫f dt, a state.
    Integral,
    /// Storage with its output as input: e = dp/dt or f = dq/dt, no state of its own.
    Derivative,
    /// Receives the flow, gives the effort: R as e = R·f, an effort source.
    FlowIn,
    /// Receives the effort, gives the flow: R as f = e/R, a flow source.
    EffortIn,
}

impl Causality {
    /// In words, for the hover text.
    pub fn describe(self) -> &'static str {
        match self {
            Causality::Integral => "integral causality (a state)",
            Causality::Derivative => "derivative causality (no state of its own)",
            Causality::FlowIn => "flow in, effort out",
            Causality::EffortIn => "effort in, flow out",
        }
    }
}

/// A parameter of an element with its value and unit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// Symbol in the lab's terms (`R`, `L`, `J`, `k_τ`, `k`, `n`).
    pub symbol: String,
    /// Value in SI units.
    pub value: f64,
    /// SI unit.
    pub unit: String,
    /// The element's law in the lab's symbols (`u = R·i`, `p = J·ω`).
    pub law: String,
}

/// One node of the graph: a junction or an element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Element {
    /// Index in [`BondGraph::elements`].
    pub id: usize,
    /// What it is.
    pub kind: ElementKind,
    /// What is drawn: the symbol with the component (`I: motor.L`), or the junction's symbol.
    pub label: String,
    /// The network component it came from (none for junctions).
    pub component: Option<String>,
    /// Junctions: the components sharing its common variable (the inertias on one velocity,
    /// the spring and damper carrying one force); elements: their component.
    pub members: Vec<String>,
    /// Its domain (two-ports: the domain of the side nearer the source).
    pub domain: BondDomain,
    /// Value and law, for elements with a parameter.
    pub parameter: Option<Parameter>,
    /// The causality after SCAP (none for junctions and two-ports).
    pub causality: Option<Causality>,
    /// Why a storage is in derivative causality, or other remarks about the element.
    pub note: Option<String>,
    /// Centre of its label in the layout [px].
    pub x: f64,
    /// Centre of its label in the layout [px], y down.
    pub y: f64,
    /// Width of its label box [px].
    pub width: f64,
    /// Height of its label box [px].
    pub height: f64,
}

/// Which end of a bond carries the causal stroke: the element at that end receives the effort.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StrokeEnd {
    /// At [`Bond::from`].
    From,
    /// At [`Bond::to`].
    To,
}

/// A power bond: positive power e·f flows from `from` to `to` (the half-arrow at `to`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bond {
    /// Index in [`BondGraph::bonds`].
    pub id: usize,
    /// Element the power leaves.
    pub from: usize,
    /// Element the power enters.
    pub to: usize,
    /// Its effort and flow.
    pub domain: BondDomain,
    /// Where the causal stroke is.
    pub stroke: StrokeEnd,
}

impl Bond {
    /// The element that receives this bond's effort (the one at the causal stroke).
    pub fn effort_to(&self) -> usize {
        match self.stroke {
            StrokeEnd::From => self.from,
            StrokeEnd::To => self.to,
        }
    }

    /// The other end of the bond from `element`.
    pub fn other(&self, element: usize) -> usize {
        if self.from == element {
            self.to
        } else {
            self.from
        }
    }
}

/// A state variable that follows from the causality: p of an I or q of a C in integral causality.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BondState {
    /// `component.p` or `component.q`.
    pub name: String,
    /// The element it belongs to.
    pub element: usize,
    /// Its component.
    pub component: String,
    /// What it is, in words (`flux linkage p = L·i of motor.L`).
    pub quantity: String,
    /// SI unit (V·s, N·m·s, N·s, m, rad).
    pub unit: String,
    /// The co-energy variable it gives (`i = p/L`), which the composer's state is.
    pub gives: String,
}

/// What kind of causality problem a [`Conflict`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConflictKind {
    /// A storage whose variable is fixed by another storage (two inductors in series,
    /// rigidly connected inertias): derivative causality, one state fewer.
    DependentStorage,
    /// A source imposes the variable of a storage (an ideal current source driving an
    /// inductor, Preparation 5): derivative causality, an algebraic and at a step infinite
    /// effort or flow.
    ImposedBySource,
    /// Two sources impose the same variable at a junction (two current sources in series):
    /// no consistent causality exists.
    Sources,
    /// Bonds left free after the R's (an algebraic loop of resistors): causality chosen arbitrarily.
    AlgebraicLoop,
    /// A junction whose common variable more than one bond sets (a loop in the junction
    /// structure with no storage to break it): no consistent causality there.
    OverDetermined,
}

/// A causality problem in words, with the elements concerned.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Conflict {
    /// What kind of problem.
    pub kind: ConflictKind,
    /// The element the problem shows at (the storage in derivative causality).
    pub element: usize,
    /// The components concerned: the element's first, then the one that caused it.
    pub components: Vec<String>,
    /// The explanation.
    pub explanation: String,
}

/// A signal part of the network: a component (or part of one) that is no bond-graph element
/// because it carries signals, not power, such as the PI law of the current controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SignalPart {
    /// The component.
    pub component: String,
    /// What it computes, in the lab's symbols.
    pub description: String,
    /// The signal states it carries (they are no bond-graph states).
    pub states: Vec<String>,
}

/// One row of the states comparison: a bond-graph state and the composer's state it matches,
/// or one of them alone, with the relation or the difference in words.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComparisonRow {
    /// The bond graph's state (`motor.L.p`), if any.
    pub bond_graph: Option<String>,
    /// The composer's state (`motor.current`), if any.
    pub composer: Option<String>,
    /// Unit of the composer's state.
    pub composer_unit: Option<String>,
    /// Whether both sides have the state.
    pub matched: bool,
    /// The relation (`i = p/L`) or why only one side has it.
    pub explanation: String,
}

/// The bond graph's states next to the composer's (exercise 3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateComparison {
    /// Row by row.
    pub rows: Vec<ComparisonRow>,
    /// Why the composer refused the network, when it did (then only the bond graph has states).
    pub composer_error: Option<String>,
    /// The differences in words (positions as pure integrators, merged bodies and inductors).
    pub differences: Vec<String>,
}

/// A bond graph with causality, states, conflicts, the composer comparison and a layout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BondGraph {
    /// A title (set by the caller: the scenario or model name).
    pub title: String,
    /// Junctions and elements.
    pub elements: Vec<Element>,
    /// The power bonds.
    pub bonds: Vec<Bond>,
    /// The states, in the order SCAP chose them.
    pub states: Vec<BondState>,
    /// Causality problems, explained.
    pub conflicts: Vec<Conflict>,
    /// Signal parts (not bond-graph elements).
    pub signal_parts: Vec<SignalPart>,
    /// What the simplification removed or decided, in words.
    pub notes: Vec<String>,
    /// The states compared with the composer's.
    pub comparison: StateComparison,
    /// Width of the layout [px].
    pub width: f64,
    /// Height of the layout [px].
    pub height: f64,
}

impl BondGraph {
    /// The bond graph of a network: structure, SCAP causality, states, conflicts, the
    /// comparison with [`Network::compose`] and the layout. It is built even when the composer
    /// refuses the network (an ideal current source driving an inductor); an error names a
    /// component the graph cannot represent.
    pub fn from_network(net: &Network) -> Result<BondGraph, SimError> {
        let built = build::build(net)?;
        let mut graph = causality::assign(built)?;
        graph.comparison = compare::compare(&graph, net);
        layout::layout(&mut graph);
        Ok(graph)
    }

    /// The same graph with a title (drawn on top of the SVG).
    pub fn with_title(mut self, title: impl Into<String>) -> Self {
        self.title = title.into();
        self
    }

    /// The element made from `component`, if any.
    pub fn element_of(&self, component: &str) -> Option<&Element> {
        self.elements
            .iter()
            .find(|e| !e.kind.is_junction() && e.component.as_deref() == Some(component))
    }

    /// The bonds at an element.
    pub fn bonds_at(&self, element: usize) -> impl Iterator<Item = &Bond> + '_ {
        self.bonds.iter().filter(move |b| b.from == element || b.to == element)
    }

    /// The elements joined to `element` by a bond, in bond order.
    pub fn neighbours(&self, element: usize) -> Vec<usize> {
        self.bonds_at(element).map(|b| b.other(element)).collect()
    }

    /// The short text drawn under a storage in derivative causality (`derivative: set by
    /// motor.L1`): which source or storage fixed its variable. The reason in full is its note.
    pub fn annotation(&self, element: usize) -> Option<String> {
        let e = self.elements.get(element)?;
        if e.causality != Some(Causality::Derivative) {
            return None;
        }
        let by = self
            .conflicts
            .iter()
            .find(|c| c.element == element)
            .and_then(|c| c.components.get(1))?;
        Some(format!("derivative: set by {by}"))
    }

    /// The elements in derivative causality.
    pub fn derivative_elements(&self) -> impl Iterator<Item = &Element> + '_ {
        self.elements.iter().filter(|e| e.causality == Some(Causality::Derivative))
    }

    /// The hover text of an element: component, parameter with its law, causality and note.
    pub fn describe(&self, element: usize) -> String {
        let Some(e) = self.elements.get(element) else {
            return String::new();
        };
        let mut lines = Vec::new();
        match (&e.component, e.kind) {
            (Some(c), _) => lines.push(format!("{} — component {c}", e.kind.symbol())),
            (None, ElementKind::Zero) => lines.push(format!("0-junction: common effort {}", e.domain.effort())),
            (None, _) => lines.push(format!("1-junction: common flow {}", e.domain.flow())),
        }
        if e.kind.is_junction() && !e.members.is_empty() {
            lines.push(format!("shared by {}", e.members.join(", ")));
        }
        if let Some(p) = &e.parameter {
            lines.push(format!(
                "{} = {} {}   ({})",
                p.symbol,
                crate::params::fmt_num(p.value),
                p.unit,
                p.law
            ));
        }
        if let Some(c) = e.causality {
            lines.push(c.describe().to_string());
        }
        if let Some(n) = &e.note {
            lines.push(n.clone());
        }
        lines.join("\n")
    }

    /// The graph as text: elements, bonds with their causal strokes, states, conflicts, the
    /// comparison and the notes (`measbot-cli bondgraph --format text`).
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        if !self.title.is_empty() {
            s.push_str(&format!("{}\n\n", self.title));
        }
        s.push_str("ELEMENTS\n");
        for e in &self.elements {
            let parameter = e
                .parameter
                .as_ref()
                .map(|p| format!("  {} = {} {}", p.symbol, crate::params::fmt_num(p.value), p.unit))
                .unwrap_or_default();
            let causality = e.causality.map(|c| format!("  [{}]", c.describe())).unwrap_or_default();
            let members = if e.kind.is_junction() && !e.members.is_empty() {
                format!("  ({})", e.members.join(", "))
            } else {
                String::new()
            };
            s.push_str(&format!("  #{:<3} {:<34}{members}{parameter}{causality}\n", e.id, e.label));
        }
        s.push_str("\nBONDS (power from → to; | marks the causal stroke, at the element receiving the effort)\n");
        for b in &self.bonds {
            let (f, t) = (&self.elements[b.from].label, &self.elements[b.to].label);
            let text = match b.stroke {
                StrokeEnd::From => format!("|{f} → {t}"),
                StrokeEnd::To => format!("{f} → {t}|"),
            };
            s.push_str(&format!("  #{:<3} {text}\n", b.id));
        }
        s.push_str(&format!("\nSTATES ({})\n", self.states.len()));
        for st in &self.states {
            s.push_str(&format!("  {:<28} [{}]  {} → {}\n", st.name, st.unit, st.quantity, st.gives));
        }
        if self.conflicts.is_empty() {
            s.push_str("\nCONFLICTS: none (every storage in integral causality)\n");
        } else {
            s.push_str("\nCONFLICTS\n");
            for c in &self.conflicts {
                s.push_str(&format!("  - {}\n", c.explanation));
            }
        }
        s.push_str("\nSTATES COMPARED WITH THE COMPOSER'S\n");
        if let Some(e) = &self.comparison.composer_error {
            s.push_str(&format!("  the composer refuses this model: {e}\n"));
        }
        for r in &self.comparison.rows {
            s.push_str(&format!(
                "  {:<24} {:<26} {}\n",
                r.bond_graph.as_deref().unwrap_or("—"),
                r.composer.as_deref().unwrap_or("—"),
                r.explanation
            ));
        }
        for d in &self.comparison.differences {
            s.push_str(&format!("  * {d}\n"));
        }
        if !self.signal_parts.is_empty() {
            s.push_str("\nSIGNAL PARTS (not bond-graph elements)\n");
            for p in &self.signal_parts {
                s.push_str(&format!("  {}: {}\n", p.component, p.description));
            }
        }
        if !self.notes.is_empty() {
            s.push_str("\nNOTES\n");
            for n in &self.notes {
                s.push_str(&format!("  - {n}\n"));
            }
        }
        s
    }
}
