//! Network → junction structure, the standard way:
//!
//! * mechanical: a 1-junction per node (its velocity ω or v); an inertia or mass is an `I` on
//!   it; a spring or damper between nodes a and b is a 0-junction (its force) between their
//!   1-junctions, the `C` (and with parallel damping the `R`, both on the 1-junction of the
//!   relative velocity v_a − v_b) on it; a gear is a `TF` between the two 1-junctions, a rigid
//!   connection a bond (the junctions then merge), a constant force an `Se`, a `Fixed` the frame;
//! * electrical: a 0-junction per node (its potential), a 1-junction per two-pin component (its
//!   current) between the 0-junctions of its pins with the element on it; the EMF is a `GY`
//!   from its branch current to its flange's velocity;
//! * then the references go: the frame's 1-junction (v = 0) and the ground's 0-junction
//!   (u = 0) with their bonds, and what only they fed (an inertia held by the frame keeps no
//!   state, an EMF on a held shaft carries no power); adjacent junctions of one type merge;
//!   2-port junctions (one bond in, one out) become one bond.
//!
//! Bonds between mechanical nodes point away from the source (the power path); electrical
//! branches follow Modelica's orientation p → n; sources give power, the other one-ports take it.
//!
//! A motor turning alone on a free shaft gets its load torque as the effort source
//! `Se: T_load` = 0 N·m on the rotor's 1-junction (the power pointing into the load), the
//! second Se of seed 001's Preparation 1.

use super::{BondDomain, Element, ElementKind, Parameter, SignalPart};
use crate::compose::netlist::Netlist;
use crate::compose::Network;
use crate::elements::{Component, Domain, Inductor, Source, SpringLaw, StepSignal};
use crate::error::SimError;
use crate::params::fmt_num;
use std::collections::VecDeque;

/// The simplified structure, before causality: elements (junctions included) and bonds
/// (from, to, domain), with what the simplification did in words.
#[derive(Clone, Debug)]
pub(crate) struct Structure {
    pub elements: Vec<Element>,
    pub bonds: Vec<(usize, usize, BondDomain)>,
    pub notes: Vec<String>,
    pub signal_parts: Vec<SignalPart>,
}

/// A node under construction.
#[derive(Clone, Debug)]
struct Node {
    kind: ElementKind,
    component: Option<String>,
    members: Vec<String>,
    domain: BondDomain,
    parameter: Option<Parameter>,
    alive: bool,
}

#[derive(Clone, Copy, Debug)]
struct RawBond {
    from: usize,
    to: usize,
    domain: BondDomain,
    alive: bool,
}

/// Which variable a removed bond fixed at zero.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Zero {
    Flow,
    Effort,
}

#[derive(Default)]
struct Graph {
    nodes: Vec<Node>,
    bonds: Vec<RawBond>,
    notes: Vec<String>,
}

impl Graph {
    fn node(&mut self, kind: ElementKind, domain: BondDomain, component: Option<&str>, parameter: Option<Parameter>) -> usize {
        self.nodes.push(Node {
            kind,
            component: component.map(String::from),
            members: component.map(|c| vec![c.to_string()]).unwrap_or_default(),
            domain,
            parameter,
            alive: true,
        });
        self.nodes.len() - 1
    }

    fn junction(&mut self, kind: ElementKind, domain: BondDomain) -> usize {
        self.node(kind, domain, None, None)
    }

    fn bond(&mut self, from: usize, to: usize, domain: BondDomain) {
        self.bonds.push(RawBond {
            from,
            to,
            domain,
            alive: true,
        });
    }

    fn alive_bonds(&self, n: usize) -> Vec<usize> {
        (0..self.bonds.len())
            .filter(|&b| self.bonds[b].alive && (self.bonds[b].from == n || self.bonds[b].to == n))
            .collect()
    }

    fn other(&self, b: usize, n: usize) -> usize {
        if self.bonds[b].from == n {
            self.bonds[b].to
        } else {
            self.bonds[b].from
        }
    }

    fn name(&self, n: usize) -> String {
        self.nodes[n]
            .component
            .clone()
            .unwrap_or_else(|| self.nodes[n].kind.symbol().to_string())
    }

    /// Removes junction or element `n` and its bonds; queues the zero each bond carried.
    fn remove_all(&mut self, n: usize, zero: Zero, queue: &mut VecDeque<(usize, Zero)>) {
        self.nodes[n].alive = false;
        for b in self.alive_bonds(n) {
            self.bonds[b].alive = false;
            queue.push_back((self.other(b, n), zero));
        }
    }

    /// Propagates zero flows and efforts from removed references until nothing changes.
    fn propagate(&mut self, queue: &mut VecDeque<(usize, Zero)>) -> Result<(), SimError> {
        while let Some((n, zero)) = queue.pop_front() {
            if !self.nodes[n].alive {
                continue;
            }
            let kind = self.nodes[n].kind;
            let name = self.name(n);
            match (kind, zero) {
                // a zero flow at a 1-junction (zero effort at a 0-junction) is the whole junction's
                (ElementKind::One, Zero::Flow) | (ElementKind::Zero, Zero::Effort) => self.remove_all(n, zero, queue),
                // a bond of zero effort at a 1-junction (zero flow at a 0-junction) adds nothing;
                // the last bond left carries that zero on
                (ElementKind::One, Zero::Effort) | (ElementKind::Zero, Zero::Flow) => {
                    if self.alive_bonds(n).len() <= 1 {
                        self.remove_all(n, zero, queue);
                    }
                }
                (ElementKind::TF, _) => {
                    self.notes.push(format!(
                        "{name}: one side {} (held or open), so the other is too: the TF carries no power and is left out",
                        zero_words(zero)
                    ));
                    self.remove_all(n, zero, queue);
                }
                (ElementKind::GY, _) => {
                    self.notes.push(format!(
                        "{name}: one side {}, so the gyrator's other side has zero {} (for the EMF: a held shaft, ω = 0, gives no back-EMF k_τ·ω): it carries no power and is left out",
                        zero_words(zero),
                        if zero == Zero::Flow { "effort" } else { "flow" }
                    ));
                    let flipped = if zero == Zero::Flow { Zero::Effort } else { Zero::Flow };
                    self.remove_all(n, flipped, queue);
                }
                (ElementKind::I, Zero::Flow) => {
                    self.notes.push(format!(
                        "{name}: held by the frame (zero {}): it stores no energy and has no state",
                        self.nodes[n].domain.flow()
                    ));
                    self.nodes[n].alive = false;
                }
                (ElementKind::I, Zero::Effort) => {
                    self.notes.push(format!(
                        "{name}: nothing acts on it (zero effort): its momentum stays constant, it keeps its state"
                    ));
                }
                (ElementKind::C, _) => {
                    self.notes.push(format!(
                        "{name}: {}: it stores no energy and has no state",
                        if zero == Zero::Flow {
                            "both ends held (zero deflection rate)"
                        } else {
                            "one end free and massless (zero force)"
                        }
                    ));
                    self.nodes[n].alive = false;
                }
                (ElementKind::R, _) | (ElementKind::Se | ElementKind::MSe, Zero::Flow) | (ElementKind::Sf | ElementKind::MSf, Zero::Effort) => {
                    self.notes.push(format!(
                        "{name}: {} (held or open), it carries no power and is left out",
                        zero_words(zero)
                    ));
                    self.nodes[n].alive = false;
                }
                (ElementKind::Sf | ElementKind::MSf, Zero::Flow) => {
                    return Err(SimError::invalid_model(
                        name,
                        "the current source is connected where the current must be zero (an open circuit or a held flange): it cannot impose its flow",
                    ))
                }
                (ElementKind::Se | ElementKind::MSe, Zero::Effort) => {
                    return Err(SimError::invalid_model(
                        name,
                        "the source is short-circuited (its pins at one potential): it cannot impose its effort",
                    ))
                }
            }
        }
        Ok(())
    }

    /// Merges adjacent junctions of one type, removes 2-port junctions and pairs of opposite
    /// bonds between two junctions (their powers cancel), until none applies; whether anything
    /// changed.
    fn simplify(&mut self, rank: &[usize]) -> bool {
        let mut any = false;
        loop {
            let mut changed = false;
            // a bond there and one back between the same two junctions carry e·f both ways: nothing
            for b in 0..self.bonds.len() {
                let RawBond { from, to, alive, .. } = self.bonds[b];
                if !alive || !self.nodes[from].kind.is_junction() || !self.nodes[to].kind.is_junction() {
                    continue;
                }
                let back = (b + 1..self.bonds.len()).find(|&c| self.bonds[c].alive && self.bonds[c].from == to && self.bonds[c].to == from);
                if let Some(c) = back {
                    self.bonds[b].alive = false;
                    self.bonds[c].alive = false;
                    changed = true;
                }
            }
            // same-type neighbours merge (the joining bond goes; a bond that becomes a loop too)
            for b in 0..self.bonds.len() {
                let RawBond { from, to, alive, .. } = self.bonds[b];
                if !alive || !self.nodes[from].alive || !self.nodes[to].alive {
                    continue;
                }
                if from == to {
                    // a junction bonded to itself (a rigid connection from a node to itself)
                    self.bonds[b].alive = false;
                    changed = true;
                    continue;
                }
                let (kf, kt) = (self.nodes[from].kind, self.nodes[to].kind);
                if kf.is_junction() && kf == kt {
                    let (keep, gone) = (from.min(to), from.max(to));
                    self.bonds[b].alive = false;
                    for c in self.alive_bonds(gone) {
                        let bond = &mut self.bonds[c];
                        if bond.from == gone {
                            bond.from = keep;
                        }
                        if bond.to == gone {
                            bond.to = keep;
                        }
                        if bond.from == bond.to {
                            bond.alive = false;
                        }
                    }
                    let members = std::mem::take(&mut self.nodes[gone].members);
                    for m in members {
                        if !self.nodes[keep].members.contains(&m) {
                            self.nodes[keep].members.push(m);
                        }
                    }
                    self.nodes[gone].alive = false;
                    changed = true;
                }
            }
            // a junction with two bonds passes its effort and flow through unchanged
            for n in 0..self.nodes.len() {
                if !self.nodes[n].alive || !self.nodes[n].kind.is_junction() {
                    continue;
                }
                let bonds = self.alive_bonds(n);
                let [a, b] = bonds[..] else { continue };
                let (ea, eb) = (self.other(a, n), self.other(b, n));
                if ea == eb {
                    continue;
                }
                let a_in = self.bonds[a].to == n;
                let b_in = self.bonds[b].to == n;
                let (from, to) = match (a_in, b_in) {
                    (true, false) => (ea, eb),
                    (false, true) => (eb, ea),
                    // both in or both out: one is turned round (a sign), the new bond points
                    // along the power path
                    _ if rank[ea] <= rank[eb] => (ea, eb),
                    _ => (eb, ea),
                };
                let domain = self.bonds[a].domain;
                self.bonds[a].alive = false;
                self.bonds[b].alive = false;
                self.nodes[n].alive = false;
                self.bond(from, to, domain);
                changed = true;
            }
            if !changed {
                return any;
            }
            any = true;
        }
    }

    /// Removes the junctions left with one bond (an open pin, a free end), carrying on the zero
    /// they impose, until there are none.
    fn settle(&mut self, queue: &mut VecDeque<(usize, Zero)>) -> Result<(), SimError> {
        self.propagate(queue)?;
        loop {
            let dangling: Vec<usize> = (0..self.nodes.len())
                .filter(|&n| self.nodes[n].alive && self.nodes[n].kind.is_junction() && self.alive_bonds(n).len() <= 1)
                .collect();
            if dangling.is_empty() {
                return Ok(());
            }
            for n in dangling {
                if self.nodes[n].alive {
                    let zero = if self.nodes[n].kind == ElementKind::One {
                        Zero::Effort
                    } else {
                        Zero::Flow
                    };
                    self.remove_all(n, zero, queue);
                }
            }
            self.propagate(queue)?;
        }
    }
}

fn zero_words(zero: Zero) -> &'static str {
    match zero {
        Zero::Flow => "has zero flow",
        Zero::Effort => "has zero effort",
    }
}

fn parameter(symbol: &str, value: f64, unit: &str, law: impl Into<String>) -> Option<Parameter> {
    Some(Parameter {
        symbol: symbol.into(),
        value,
        unit: unit.into(),
        law: law.into(),
    })
}

/// The value, or an error naming the component when it is not finite.
fn finite(component: &str, symbol: &str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SimError::invalid_model(
            component,
            format!("{symbol} = {value} is not a finite number: the bond graph needs a value for every element"),
        ))
    }
}

fn step_text(s: &StepSignal, unit: &str) -> String {
    format!(
        "step {} → {} {unit} at t = {} s",
        fmt_num(s.before),
        fmt_num(s.after),
        fmt_num(s.time)
    )
}

/// Breadth-first distance of every netlist node (mechanical first, then electrical) from the
/// nodes of the root source: which side of a two-flange element is nearer the source.
fn distances(net: &Network, list: &Netlist) -> Vec<usize> {
    let nm = list.nodes.len();
    let n = nm + list.electrical_nodes.len();
    let mut adjacent = vec![Vec::new(); n];
    let mut roots = Vec::new();
    let mut force_roots = Vec::new();
    for e in &net.entries {
        let node = |k: usize| list.node_of_port[e.first_port + k];
        let mut edge = |a: usize, b: usize| {
            adjacent[a].push(b);
            adjacent[b].push(a);
        };
        match &e.component {
            Component::Damper(_) | Component::Spring(_) | Component::Rigid(_) | Component::IdealGearR2T(_) | Component::IdealGear(_) => {
                edge(node(0), node(1))
            }
            Component::Resistor(_) | Component::Inductor(_) => edge(nm + node(0), nm + node(1)),
            Component::Emf(_) => {
                edge(nm + node(0), nm + node(1));
                edge(nm + node(0), node(2));
                edge(nm + node(1), node(2));
            }
            Component::Source(_) => {
                edge(nm + node(0), nm + node(1));
                if roots.is_empty() {
                    roots = vec![nm + node(0), nm + node(1)];
                }
            }
            Component::ConstantForce(_) | Component::SignalForce(_) => force_roots.push(node(0)),
            Component::CurrentSensor(_) => edge(nm + node(0), nm + node(1)),
            Component::Inertia(_)
            | Component::Mass(_)
            | Component::Fixed(_)
            | Component::Ground(_)
            | Component::Block(_)
            | Component::MotionSensor(_) => {}
        }
    }
    if roots.is_empty() {
        roots = force_roots.into_iter().take(1).collect();
    }
    let mut dist = vec![usize::MAX; n];
    let mut queue: VecDeque<usize> = VecDeque::new();
    for r in roots {
        dist[r] = 0;
        queue.push_back(r);
    }
    while let Some(v) = queue.pop_front() {
        for &w in &adjacent[v] {
            if dist[w] == usize::MAX {
                dist[w] = dist[v] + 1;
                queue.push_back(w);
            }
        }
    }
    dist
}

/// Builds the simplified junction structure of a network.
pub(crate) fn build(net: &Network) -> Result<Structure, SimError> {
    if net.entries.is_empty() {
        return Err(SimError::invalid_model(
            "network",
            "it has no components: there is no bond graph to draw",
        ));
    }
    let list = Netlist::of(net);
    let dist = distances(net, &list);
    let mut g = Graph::default();
    let mech: Vec<usize> = list
        .nodes
        .iter()
        .map(|n| g.junction(ElementKind::One, BondDomain::of(n.domain)))
        .collect();
    let elec: Vec<usize> = (0..list.electrical_nodes.len())
        .map(|_| g.junction(ElementKind::Zero, BondDomain::Electrical))
        .collect();
    let mut frames: Vec<(usize, String)> = Vec::new();
    let mut grounds: Vec<(usize, String)> = Vec::new();
    let mut signal_parts = Vec::new();
    let mut sources = Vec::new();
    let mut forces = Vec::new();
    // the first source's n pin: the reference when no ground is connected
    let mut source_n = None;
    for e in &net.entries {
        let name = e.name.as_str();
        let node = |k: usize| list.node_of_port[e.first_port + k];
        // a two-port between mechanical nodes a and b, oriented away from the source
        let oriented = |a: usize, b: usize| if dist[b] < dist[a] { (b, a) } else { (a, b) };
        match &e.component {
            Component::Inertia(i) => {
                let j = finite(name, "J", i.inertia)?;
                let d = BondDomain::of(Domain::Rotational);
                let el = g.node(ElementKind::I, d, Some(name), parameter("J", j, "kg·m²", "p = J·ω"));
                g.bond(mech[node(0)], el, d);
                g.nodes[mech[node(0)]].members.push(name.into());
            }
            Component::Mass(m) => {
                let mass = finite(name, "m", m.mass)?;
                let d = BondDomain::Translational;
                let el = g.node(ElementKind::I, d, Some(name), parameter("m", mass, "kg", "p = m·v"));
                g.bond(mech[node(0)], el, d);
                g.nodes[mech[node(0)]].members.push(name.into());
            }
            Component::Damper(dm) => {
                let d = BondDomain::of(dm.domain);
                let damping = finite(name, "d", dm.damping)?;
                let (a, b) = oriented(node(0), node(1));
                let force = g.node(ElementKind::Zero, d, None, None);
                g.nodes[force].members.push(name.into());
                g.bond(mech[a], force, d);
                g.bond(force, mech[b], d);
                let unit = if dm.domain == Domain::Rotational { "N·m·s/rad" } else { "N·s/m" };
                let law = if dm.domain == Domain::Rotational {
                    "τ = d·ω_rel"
                } else {
                    "F = d·v_rel"
                };
                let r = g.node(ElementKind::R, d, Some(name), parameter("d", damping, unit, law));
                g.bond(force, r, d);
            }
            Component::Spring(s) => {
                let d = BondDomain::of(s.domain);
                let (a, b) = oriented(node(0), node(1));
                let force = g.node(ElementKind::Zero, d, None, None);
                g.nodes[force].members.push(name.into());
                g.bond(mech[a], force, d);
                g.bond(force, mech[b], d);
                let rot = s.domain == Domain::Rotational;
                let unit = if rot { "N·m/rad" } else { "N/m" };
                let c = match s.law {
                    SpringLaw::Linear { stiffness } => {
                        let k = finite(name, "k", stiffness)?;
                        parameter("k", k, unit, if rot { "τ = k·δ (C = 1/k)" } else { "F = k·δ (C = 1/k)" })
                    }
                    SpringLaw::Tangent { stiffness, period_m } => {
                        let k = finite(name, "K", stiffness)?;
                        finite(name, "w", period_m)?;
                        parameter(
                            "K",
                            k,
                            unit,
                            format!(
                                "nonlinear C: F = (w·K/π)·tan(π·δ/w), w = {} m (seed 001 eq. (2))",
                                fmt_num(period_m)
                            ),
                        )
                    }
                    SpringLaw::ElastoGap {
                        stiffness,
                        damping,
                        s_rel0,
                    } => {
                        let c = finite(name, "c", stiffness)?;
                        finite(name, "d", damping)?;
                        parameter(
                            "c",
                            c,
                            unit,
                            format!(
                                "contact C (MSL ElastoGap): pushes with c·penetration (+ limited d = {} N·s/m) once s_b − s_a < s_rel0 = {} m, nothing before",
                                fmt_num(damping),
                                fmt_num(s_rel0)
                            ),
                        )
                    }
                };
                let damping = finite(name, "d", s.damping)?;
                let storage = if damping != 0.0 {
                    // spring and damper in parallel: one relative velocity, their forces add
                    let rel = g.junction(ElementKind::One, d);
                    g.nodes[rel].members.push(name.into());
                    g.bond(force, rel, d);
                    let dunit = if rot { "N·m·s/rad" } else { "N·s/m" };
                    let r = g.node(
                        ElementKind::R,
                        d,
                        Some(name),
                        parameter("d", damping, dunit, "parallel damping of the spring: F_d = d·v_rel"),
                    );
                    g.bond(rel, r, d);
                    rel
                } else {
                    force
                };
                let el = g.node(ElementKind::C, d, Some(name), c);
                g.bond(storage, el, d);
            }
            Component::Rigid(r) => {
                let (a, b) = oriented(node(0), node(1));
                g.bond(mech[a], mech[b], BondDomain::of(r.domain));
                g.nodes[mech[a]].members.push(name.into());
            }
            Component::IdealGearR2T(gear) => {
                let n = finite(name, "n", gear.ratio_rad_per_m)?;
                if n == 0.0 {
                    return Err(SimError::invalid_model(name, "ratio 0: a transformer needs a nonzero modulus"));
                }
                let (a, b) = oriented(node(0), node(1));
                let (da, db) = (BondDomain::of(list.nodes[a].domain), BondDomain::of(list.nodes[b].domain));
                let tf = g.node(
                    ElementKind::TF,
                    da,
                    Some(name),
                    parameter("n", n, "rad/m", "φ = n·s: ω = n·v, F = n·τ"),
                );
                g.bond(mech[a], tf, da);
                g.bond(tf, mech[b], db);
            }
            Component::IdealGear(gear) => {
                let n = finite(name, "ratio", gear.ratio)?;
                if n == 0.0 {
                    return Err(SimError::invalid_model(name, "ratio 0: a transformer needs a nonzero modulus"));
                }
                let (a, b) = oriented(node(0), node(1));
                let d = BondDomain::Rotational;
                let tf = g.node(
                    ElementKind::TF,
                    d,
                    Some(name),
                    parameter("ratio", n, "1", "φ_a = ratio·φ_b: ω_a = ratio·ω_b, τ_b = ratio·τ_a"),
                );
                g.bond(mech[a], tf, d);
                g.bond(tf, mech[b], d);
            }
            Component::Fixed(_) => frames.push((mech[node(0)], name.to_string())),
            Component::ConstantForce(c) => {
                let d = BondDomain::of(c.domain);
                let f = finite(name, "F", c.force)?;
                let (symbol, unit) = if c.domain == Domain::Rotational {
                    ("τ", "N·m")
                } else {
                    ("F", "N")
                };
                let se = g.node(ElementKind::Se, d, Some(name), parameter(symbol, f, unit, "constant effort"));
                g.bond(se, mech[node(0)], d);
                forces.push(se);
            }
            Component::Resistor(r) => {
                let value = finite(name, "R", r.resistance)?;
                let branch = electrical_branch(&mut g, &elec, node(0), node(1), name);
                let el = g.node(
                    ElementKind::R,
                    BondDomain::Electrical,
                    Some(name),
                    parameter("R", value, "Ω", "u = R·i"),
                );
                g.bond(branch, el, BondDomain::Electrical);
            }
            Component::Inductor(l) => {
                let p = match l {
                    Inductor::Linear { inductance, .. } => {
                        parameter("L", finite(name, "L", *inductance)?, "H", "flux linkage p = L·i, u = dp/dt")
                    }
                    Inductor::Nonlinear { k1, k2, k3, .. } => {
                        finite(name, "k₂", *k2)?;
                        finite(name, "k₃", *k3)?;
                        parameter(
                            "k₁",
                            finite(name, "k₁", *k1)?,
                            "Wb",
                            format!(
                                "nonlinear I: Φ = k₁·atan(k₂·i), dΦ/dt = k₃·u (k₂ = {} 1/A, k₃ = {}); p = Φ/k₃",
                                fmt_num(*k2),
                                fmt_num(*k3)
                            ),
                        )
                    }
                };
                let branch = electrical_branch(&mut g, &elec, node(0), node(1), name);
                let el = g.node(ElementKind::I, BondDomain::Electrical, Some(name), p);
                g.bond(branch, el, BondDomain::Electrical);
            }
            Component::Emf(k) => {
                let kt = finite(name, "k_τ", k.constant)?;
                let branch = electrical_branch(&mut g, &elec, node(0), node(1), name);
                let d = BondDomain::of(list.nodes[node(2)].domain);
                let gy = g.node(
                    ElementKind::GY,
                    BondDomain::Electrical,
                    Some(name),
                    parameter("k_τ", kt, "N·m/A", "U = k_τ·ω, τ = k_τ·i"),
                );
                g.bond(branch, gy, BondDomain::Electrical);
                g.bond(gy, mech[node(2)], d);
            }
            Component::Source(s) => {
                let (kind, p) = match s {
                    Source::Voltage(v) => (
                        ElementKind::Se,
                        parameter(
                            "u_m",
                            finite(name, "u_m", v.after)?,
                            "V",
                            format!("voltage source u_m(t): {}", step_text(v, "V")),
                        ),
                    ),
                    Source::Current(c) => (
                        ElementKind::Sf,
                        parameter(
                            "i",
                            finite(name, "i", c.after)?,
                            "A",
                            format!("ideal current source i(t): {}", step_text(c, "A")),
                        ),
                    ),
                    // set by a signal: no parameter of their own
                    Source::SignalVoltage => (ElementKind::MSe, None),
                    Source::SignalCurrent => (ElementKind::MSf, None),
                    Source::PiController {
                        reference,
                        kp,
                        ki,
                        voltage_limit,
                    } => {
                        signal_parts.push(SignalPart {
                            component: name.to_string(),
                            description: format!(
                                "the PI law u = sat(K_p·e + K_i·z, ±u_max), e = i_ref − i, ż = e (with anti-windup), K_p = {} V/A, K_i = {} V/(A·s), u_max = {} V, i_ref: {}; it measures the loop current i and sets the voltage of the modulated source MSe",
                                fmt_num(*kp),
                                fmt_num(*ki),
                                fmt_num(*voltage_limit),
                                step_text(reference, "A")
                            ),
                            states: vec![format!("{name}.integral")],
                        });
                        (
                            ElementKind::MSe,
                            parameter(
                                "u_max",
                                finite(name, "u_max", *voltage_limit)?,
                                "V",
                                "modulated effort source: the PI current controller's output u = sat(K_p·(i_ref − i) + K_i·z, ±u_max)",
                            ),
                        )
                    }
                };
                let (p_node, n_node) = (node(0), node(1));
                // the loop current leaves through p: the source gives power u·i
                let branch = g.junction(ElementKind::One, BondDomain::Electrical);
                g.nodes[branch].members.push(name.into());
                let el = g.node(kind, BondDomain::Electrical, Some(name), p);
                g.bond(el, branch, BondDomain::Electrical);
                g.bond(branch, elec[p_node], BondDomain::Electrical);
                g.bond(elec[n_node], branch, BondDomain::Electrical);
                sources.push(el);
                source_n.get_or_insert(n_node);
            }
            Component::Ground(_) => grounds.push((elec[node(0)], name.to_string())),
            Component::CurrentSensor(_) => {
                // an ammeter: no voltage drop, its pins one node for the power; it only reads i
                electrical_branch(&mut g, &elec, node(0), node(1), name);
                signal_parts.push(SignalPart {
                    component: name.to_string(),
                    description: "current sensor: reads the loop current i as a signal (no voltage drop, no power)".into(),
                    states: Vec::new(),
                });
            }
            Component::SignalForce(f) => {
                let d = BondDomain::of(f.domain);
                // the torque or force is the signal at its input: no parameter of its own
                let el = g.node(ElementKind::MSe, d, Some(name), None);
                g.bond(el, mech[node(0)], d);
                forces.push(el);
            }
            Component::MotionSensor(m) => signal_parts.push(SignalPart {
                component: name.to_string(),
                description: format!(
                    "{} sensor: reads the flange's {} as a signal (no force, no power)",
                    if m.velocity { "speed" } else { "position" },
                    if m.velocity { "velocity" } else { "position" }
                ),
                states: Vec::new(),
            }),
            Component::Block(b) => signal_parts.push(SignalPart {
                component: name.to_string(),
                description: format!("{} block: signal flow, no power", b.type_name()),
                states: match b {
                    crate::elements::Block::Integrator { .. } => vec![format!("{name}.y")],
                    crate::elements::Block::TransferFunction { a, .. } => (1..a.len()).map(|k| format!("{name}.x_scaled[{k}]")).collect(),
                    _ => Vec::new(),
                },
            }),
        }
    }
    // the motor alone on a free shaft: its load torque T_load = 0 is the second effort source
    // of J_m·dω/dt = k_τ·i − b_m·ω − T_load (seed 001 S1 tips: "2 effort sources Se")
    if let Some(shaft) = free_shaft(net, &list) {
        let d = BondDomain::Rotational;
        let se = g.node(
            ElementKind::Se,
            d,
            Some(LOAD_TORQUE),
            parameter(
                LOAD_TORQUE,
                0.0,
                "N·m",
                "load torque on the free shaft (no load component: T_load = 0); the motor gives it the power T_load·ω",
            ),
        );
        g.bond(mech[shaft], se, d);
        g.notes.push(format!(
            "{LOAD_TORQUE}: nothing loads the motor shaft, so its load torque is zero — drawn as the effort source T_load = 0 N·m of J_m·dω/dt = k_τ·i − b_m·ω − T_load (the lab's second Se), the power pointing into the load"
        ));
    }
    // the root: the loop's source, else the first constant force
    let root = sources.first().or(forces.first()).copied();

    // references: the frame (v = 0), the ground (u = 0), or one node per electrical network
    let mut queue = VecDeque::new();
    let mut frame_names: Vec<String> = frames.iter().map(|(_, n)| n.clone()).collect();
    frame_names.dedup();
    if !frames.is_empty() {
        g.notes.push(format!(
            "the frame ({}): its zero-velocity 1-junction is removed with its bonds",
            frame_names.join(", ")
        ));
    }
    for (j, _) in &frames {
        if g.nodes[*j].alive {
            g.remove_all(*j, Zero::Flow, &mut queue);
        }
    }
    for (j, name) in &grounds {
        if g.nodes[*j].alive {
            g.notes
                .push(format!("{name}: ground, its zero-potential 0-junction is removed with its bonds"));
            g.remove_all(*j, Zero::Effort, &mut queue);
        }
    }
    // an electrical network without a ground: the source's n pin is the reference
    let grounded: Vec<usize> = grounds.iter().map(|(j, _)| *j).collect();
    let components = electrical_components(&list, net);
    for comp in components {
        if comp.iter().any(|&k| grounded.contains(&elec[k])) {
            continue;
        }
        let reference = source_n.filter(|k| comp.contains(k)).unwrap_or(comp[0]);
        g.notes.push(format!(
            "no ground at {}: its potential is taken as the reference (0-junction removed)",
            list.electrical_nodes[reference].join(", ")
        ));
        if g.nodes[elec[reference]].alive {
            g.remove_all(elec[reference], Zero::Effort, &mut queue);
        }
    }
    // a junction left with one bond fixes the zero it cannot balance (an open pin, a free end);
    // simplifying can leave such junctions again
    loop {
        g.settle(&mut queue)?;
        let rank = ranks(&g, root);
        if !g.simplify(&rank) {
            break;
        }
    }
    Ok(compact(g, signal_parts))
}

/// Name of the load-torque source added on a free motor shaft.
pub(crate) const LOAD_TORQUE: &str = "T_load";

/// The mechanical node of the EMF's flange when the motor turns alone on a free shaft: one EMF,
/// no Fixed on its flange, and no mechanical component besides inertias, dampers, the frame and
/// sensors (a spring, gear, mass, rigid connection or torque source is a load).
fn free_shaft(net: &Network, list: &Netlist) -> Option<usize> {
    let mut emfs = net.entries.iter().filter(|e| matches!(e.component, Component::Emf(_)));
    let emf = emfs.next()?;
    if emfs.next().is_some() {
        return None;
    }
    let shaft = list.node_of_port[emf.first_port + 2];
    let loaded = net.entries.iter().any(|e| match &e.component {
        Component::Fixed(_) => list.node_of_port[e.first_port] == shaft,
        Component::Spring(_)
        | Component::Rigid(_)
        | Component::IdealGearR2T(_)
        | Component::IdealGear(_)
        | Component::Mass(_)
        | Component::ConstantForce(_)
        | Component::SignalForce(_) => true,
        _ => false,
    });
    (!loaded && list.nodes[shaft].domain == Domain::Rotational).then_some(shaft)
}

/// Adds the 1-junction of a two-pin component between the 0-junctions of its pins (p → n).
fn electrical_branch(g: &mut Graph, elec: &[usize], p: usize, n: usize, name: &str) -> usize {
    let branch = g.junction(ElementKind::One, BondDomain::Electrical);
    g.nodes[branch].members.push(name.into());
    g.bond(elec[p], branch, BondDomain::Electrical);
    g.bond(branch, elec[n], BondDomain::Electrical);
    branch
}

/// The connected electrical networks, as lists of electrical node indices.
fn electrical_components(list: &Netlist, net: &Network) -> Vec<Vec<usize>> {
    let ne = list.electrical_nodes.len();
    let mut parent: Vec<usize> = (0..ne).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    for e in &net.entries {
        if matches!(
            e.component,
            Component::Resistor(_) | Component::Inductor(_) | Component::Emf(_) | Component::Source(_)
        ) {
            let (a, b) = (list.node_of_port[e.first_port], list.node_of_port[e.first_port + 1]);
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            parent[ra.max(rb)] = ra.min(rb);
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut index_of_root = vec![usize::MAX; ne];
    for k in 0..ne {
        let r = find(&mut parent, k);
        if index_of_root[r] == usize::MAX {
            index_of_root[r] = groups.len();
            groups.push(Vec::new());
        }
        groups[index_of_root[r]].push(k);
    }
    groups
}

/// Breadth-first distance of every node from the root over the live bonds (unreached: large).
fn ranks(g: &Graph, root: Option<usize>) -> Vec<usize> {
    let mut rank = vec![usize::MAX / 2; g.nodes.len()];
    let Some(root) = root.filter(|&r| g.nodes[r].alive) else {
        return rank;
    };
    rank[root] = 0;
    let mut queue = VecDeque::from([root]);
    while let Some(v) = queue.pop_front() {
        for b in g.alive_bonds(v) {
            let w = g.other(b, v);
            if rank[w] == usize::MAX / 2 {
                rank[w] = rank[v] + 1;
                queue.push_back(w);
            }
        }
    }
    rank
}

/// The live nodes and bonds, renumbered.
fn compact(g: Graph, signal_parts: Vec<SignalPart>) -> Structure {
    let mut index = vec![usize::MAX; g.nodes.len()];
    let mut elements = Vec::new();
    for (k, n) in g.nodes.iter().enumerate() {
        if !n.alive {
            continue;
        }
        index[k] = elements.len();
        let label = match &n.component {
            Some(c) => format!("{}: {c}", n.kind.symbol()),
            None => n.kind.symbol().to_string(),
        };
        elements.push(Element {
            id: elements.len(),
            kind: n.kind,
            label,
            component: n.component.clone(),
            members: n.members.clone(),
            domain: n.domain,
            parameter: n.parameter.clone(),
            causality: None,
            note: None,
            x: 0.0,
            y: 0.0,
            width: 0.0,
            height: 0.0,
        });
    }
    let bonds = g
        .bonds
        .iter()
        .filter(|b| b.alive && g.nodes[b.from].alive && g.nodes[b.to].alive)
        .map(|b| (index[b.from], index[b.to], b.domain))
        .collect();
    Structure {
        elements,
        bonds,
        notes: g.notes,
        signal_parts,
    }
}
