//! Step 1, connection sets: the connected ports become nodes (Modelica's connection sets).
//! Flanges connected to each other share one node (one position, forces summing to zero);
//! both flanges of an inertia or mass are one node too (the body is rigid). Pins connected to
//! each other form one electrical node. The components become elements between nodes, in the
//! order they were added: the `Netlist`.

use super::network::Network;
use crate::elements::{Block, Component, Domain, Emf, Inductor, PortKind, SignalDirection, Source, SpringLaw};

/// A mechanical node: the flanges of one connection set.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    /// Name of its first port (`motor.flange_a`), for messages.
    pub name: String,
    /// Rotational or translational.
    pub domain: Domain,
}

/// An inertia J or mass m on a node.
#[derive(Clone, Debug)]
pub(crate) struct BodyElement {
    pub name: String,
    pub node: usize,
    pub inertia: f64,
}

/// A spring(-damper) or damper from node `a` to node `b`.
#[derive(Clone, Debug)]
pub(crate) struct TwoFlangeElement {
    pub name: String,
    pub a: usize,
    pub b: usize,
    /// The force law (springs only).
    pub law: Option<SpringLaw>,
    pub damping: f64,
}

/// A rigid constraint s_a = ratio·s_b (a gear R2T, or a rigid connection with ratio 1).
#[derive(Clone, Debug)]
pub(crate) struct RigidLink {
    pub name: String,
    pub a: usize,
    pub b: usize,
    pub ratio: f64,
}

/// A constant force on a node.
#[derive(Clone, Debug)]
pub(crate) struct ForceElement {
    pub node: usize,
    pub force: f64,
}

/// What an electrical two-pin element is.
#[derive(Clone, Debug)]
pub(crate) enum ElectricalKind {
    Resistor(f64),
    Inductor(Inductor),
    Emf(Emf, usize),
    Source(Source),
    /// An ammeter: no voltage drop; its output signal node.
    CurrentSensor(usize),
}

/// An electrical element between nodes `p` and `n` (indices of electrical nodes).
#[derive(Clone, Debug)]
pub(crate) struct ElectricalElement {
    pub name: String,
    pub kind: ElectricalKind,
    pub p: usize,
    pub n: usize,
    /// The signal node of its signal port: the input of `SignalVoltage`/`SignalCurrent`, the
    /// output of a current sensor.
    pub signal: Option<usize>,
}

/// A signal node: the signal ports of one connection set (one line of a block diagram).
#[derive(Clone, Debug, Default)]
pub(crate) struct SignalNode {
    /// The ports on the line, `component.port`, with their directions.
    pub ports: Vec<(String, SignalDirection)>,
}

/// A signal block between signal nodes.
#[derive(Clone, Debug)]
pub(crate) struct BlockElement {
    pub name: String,
    pub block: Block,
    /// Signal node of each input (`u`, or `u1`, `u2`, `u3`), in port order.
    pub inputs: Vec<usize>,
    /// Signal node of the output `y`.
    pub output: Option<usize>,
}

/// A sensor reading a flange's position or velocity onto a signal node.
#[derive(Clone, Debug)]
pub(crate) struct SensorElement {
    pub name: String,
    /// Mechanical node of its flange.
    pub node: usize,
    /// Velocity (true) or position.
    pub velocity: bool,
    /// Signal node of its output.
    pub output: usize,
}

/// A torque or force set by a signal.
#[derive(Clone, Debug)]
pub(crate) struct SignalForceElement {
    /// Mechanical node of its flange.
    pub node: usize,
    /// Signal node of its input.
    pub input: usize,
}

/// The network as elements between nodes.
#[derive(Clone, Debug, Default)]
pub(crate) struct Netlist {
    /// Mechanical nodes, in the order of their first port.
    pub nodes: Vec<Node>,
    /// Electrical nodes: the pins of each, `component.pin`.
    pub electrical_nodes: Vec<Vec<String>>,
    pub inertias: Vec<BodyElement>,
    pub springs: Vec<TwoFlangeElement>,
    pub dampers: Vec<TwoFlangeElement>,
    pub links: Vec<RigidLink>,
    /// Nodes held by a `Fixed`.
    pub fixed: Vec<usize>,
    pub forces: Vec<ForceElement>,
    pub electrical: Vec<ElectricalElement>,
    /// Electrical nodes with a ground, with the ground's name.
    pub grounds: Vec<(String, usize)>,
    /// Signal nodes (lines of the block diagram).
    pub signal_nodes: Vec<SignalNode>,
    pub blocks: Vec<BlockElement>,
    pub sensors: Vec<SensorElement>,
    pub signal_forces: Vec<SignalForceElement>,
    /// Node of each port of the network (mechanical or electrical index by the port's kind).
    pub node_of_port: Vec<usize>,
}

/// Joins the sets of ports a and b; the smaller index stays the root, so that a node is named by
/// its first port.
fn join(parent: &mut [usize], a: usize, b: usize) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    parent[ra.max(rb)] = ra.min(rb);
}

fn find(parent: &mut [usize], p: usize) -> usize {
    let mut r = p;
    while parent[r] != r {
        r = parent[r];
    }
    let mut q = p;
    while parent[q] != r {
        let next = parent[q];
        parent[q] = r;
        q = next;
    }
    r
}

impl Netlist {
    /// Groups the ports into nodes and lists the elements between them.
    pub fn of(net: &Network) -> Netlist {
        let np = net.ports.len();
        let mut parent: Vec<usize> = (0..np).collect();
        for e in &net.entries {
            if matches!(e.component, Component::Inertia(_) | Component::Mass(_)) {
                join(&mut parent, e.first_port, e.first_port + 1);
            }
        }
        for &(a, b) in &net.connections {
            join(&mut parent, a, b);
        }
        let mut list = Netlist {
            node_of_port: vec![usize::MAX; np],
            ..Netlist::default()
        };
        for p in 0..np {
            let r = find(&mut parent, p);
            if r == p {
                list.node_of_port[p] = match net.ports[p].spec.kind {
                    PortKind::Flange(domain) => {
                        // one name per node (its first port), formatted once: the composer runs
                        // on every slider step and once per parameter for the sensitivities
                        list.nodes.push(Node {
                            name: net.port_name(p),
                            domain,
                        });
                        list.nodes.len() - 1
                    }
                    PortKind::Pin => {
                        list.electrical_nodes.push(vec![]);
                        list.electrical_nodes.len() - 1
                    }
                    PortKind::Signal(_) => {
                        list.signal_nodes.push(SignalNode::default());
                        list.signal_nodes.len() - 1
                    }
                };
            } else {
                list.node_of_port[p] = list.node_of_port[r];
            }
            if let PortKind::Pin = net.ports[p].spec.kind {
                // the pins' names are what the loop's messages quote
                list.electrical_nodes[list.node_of_port[p]].push(net.port_name(p));
            }
            if let PortKind::Signal(direction) = net.ports[p].spec.kind {
                list.signal_nodes[list.node_of_port[p]].ports.push((net.port_name(p), direction));
            }
        }
        for e in &net.entries {
            let port = |k: usize| list.node_of_port[e.first_port + k];
            let name = e.name.clone();
            match &e.component {
                Component::Inertia(i) => list.inertias.push(BodyElement {
                    name,
                    node: port(0),
                    inertia: i.inertia,
                }),
                Component::Mass(m) => list.inertias.push(BodyElement {
                    name,
                    node: port(0),
                    inertia: m.mass,
                }),
                Component::Damper(d) => list.dampers.push(TwoFlangeElement {
                    name,
                    a: port(0),
                    b: port(1),
                    law: None,
                    damping: d.damping,
                }),
                Component::Spring(s) => list.springs.push(TwoFlangeElement {
                    name,
                    a: port(0),
                    b: port(1),
                    law: Some(s.law),
                    damping: s.damping,
                }),
                Component::Rigid(_) => list.links.push(RigidLink {
                    name,
                    a: port(0),
                    b: port(1),
                    ratio: 1.0,
                }),
                Component::IdealGearR2T(g) => list.links.push(RigidLink {
                    name,
                    a: port(0),
                    b: port(1),
                    ratio: g.ratio_rad_per_m,
                }),
                Component::IdealGear(g) => list.links.push(RigidLink {
                    name,
                    a: port(0),
                    b: port(1),
                    ratio: g.ratio,
                }),
                Component::Fixed(_) => list.fixed.push(port(0)),
                Component::ConstantForce(c) => list.forces.push(ForceElement {
                    node: port(0),
                    force: c.force,
                }),
                Component::Resistor(r) => list.electrical.push(ElectricalElement {
                    name,
                    kind: ElectricalKind::Resistor(r.resistance),
                    p: port(0),
                    n: port(1),
                    signal: None,
                }),
                Component::Inductor(l) => list.electrical.push(ElectricalElement {
                    name,
                    kind: ElectricalKind::Inductor(l.clone()),
                    p: port(0),
                    n: port(1),
                    signal: None,
                }),
                Component::Emf(k) => list.electrical.push(ElectricalElement {
                    name,
                    kind: ElectricalKind::Emf(*k, port(2)),
                    p: port(0),
                    n: port(1),
                    signal: None,
                }),
                Component::Source(s) => list.electrical.push(ElectricalElement {
                    name,
                    kind: ElectricalKind::Source(*s),
                    p: port(0),
                    n: port(1),
                    signal: matches!(s, Source::SignalVoltage | Source::SignalCurrent).then(|| port(2)),
                }),
                Component::Ground(_) => list.grounds.push((name, port(0))),
                Component::CurrentSensor(_) => list.electrical.push(ElectricalElement {
                    name,
                    kind: ElectricalKind::CurrentSensor(port(2)),
                    p: port(0),
                    n: port(1),
                    signal: Some(port(2)),
                }),
                Component::Block(b) => {
                    let specs = e.component.ports();
                    let inputs = (0..specs.len())
                        .filter(|&k| specs[k].kind == PortKind::Signal(SignalDirection::Input))
                        .map(port)
                        .collect();
                    let output = (0..specs.len())
                        .find(|&k| specs[k].kind == PortKind::Signal(SignalDirection::Output))
                        .map(port);
                    list.blocks.push(BlockElement {
                        name,
                        block: b.clone(),
                        inputs,
                        output,
                    })
                }
                Component::MotionSensor(m) => list.sensors.push(SensorElement {
                    name,
                    node: port(0),
                    velocity: m.velocity,
                    output: port(1),
                }),
                Component::SignalForce(_) => list.signal_forces.push(SignalForceElement {
                    node: port(0),
                    input: port(1),
                }),
            }
        }
        list
    }

    /// True when a spring, damper, force (constant or signal-driven) or EMF acts on mechanical node `f`.
    pub fn acted_on(&self, f: usize) -> bool {
        self.springs.iter().chain(&self.dampers).any(|s| s.a == f || s.b == f)
            || self.forces.iter().any(|c| c.node == f)
            || self.signal_forces.iter().any(|c| c.node == f)
            || self
                .electrical
                .iter()
                .any(|e| matches!(e.kind, ElectricalKind::Emf(_, node) if node == f))
    }
}
