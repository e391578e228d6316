//! Step 5, probe resolution: each declared [`Probe`] becomes something the system can evaluate
//! at (x, u) — a flange location, a coupling, or the force through a rigid element.
//!
//! The force through a rigid element (rigid connection or gear) is not a function of the
//! states alone: it follows from the motion of the flanges on its `b` side,
//! M_B·q̈ = Q_ext,B + ρ_b·f, so f = (M_B·q̈ − Q_ext,B)/ρ_b, where B is everything rigidly
//! connected to flange b without passing through the element.

use super::netlist::Netlist;
use super::network::{Network, Probe, ProbeKind};
use super::rigid::{FlangeLocation, RigidBodies};
use super::states::Coupling;
use crate::error::SimError;

/// A probe, resolved.
#[derive(Clone, Debug)]
pub(crate) enum ResolvedProbe {
    Position(FlangeLocation),
    Velocity(FlangeLocation),
    /// Force of coupling k.
    CouplingForce(usize),
    /// Deflection of coupling k (None: a rigid connection, δ ≡ 0).
    Deflection(Option<usize>),
    /// Force through a rigid element: the nodes on its b side, its b flange's body and ratio ρ_b.
    RigidForce {
        side_b: Vec<bool>,
        body: usize,
        ratio_b: f64,
    },
    Current,
    TerminalVoltage,
    /// The value of a block-diagram line (signal node).
    Signal(usize),
    Tachometer {
        location: FlangeLocation,
        gradient: f64,
        ripple: f64,
        cycles_per_rev: f64,
    },
}

/// The result of probe resolution, in the order the probes were declared.
#[derive(Clone, Debug)]
pub(crate) struct ResolvedProbes {
    pub probes: Vec<Probe>,
    pub resolved: Vec<ResolvedProbe>,
}

/// Resolves the network's probes.
pub(crate) fn resolve(
    net: &Network,
    list: &Netlist,
    rigid: &RigidBodies,
    couplings: &[Coupling],
    has_loop: bool,
) -> Result<ResolvedProbes, SimError> {
    let location = |port: &str| -> Result<FlangeLocation, SimError> { Ok(rigid.locations[list.node_of_port[net.port(port)?]]) };
    let mut resolved = Vec::new();
    for p in &net.probes {
        let r = match &p.kind {
            ProbeKind::Position(port) => ResolvedProbe::Position(location(port)?),
            ProbeKind::Velocity(port) => ResolvedProbe::Velocity(location(port)?),
            ProbeKind::Current | ProbeKind::TerminalVoltage if !has_loop => {
                return Err(SimError::invalid_model(
                    format!("probe {}", p.name),
                    "it measures the electrical loop, but the network has no electrical components",
                ))
            }
            ProbeKind::Current => ResolvedProbe::Current,
            ProbeKind::Deflection(name) => ResolvedProbe::Deflection(couplings.iter().position(|c| &c.name == name)),
            ProbeKind::Signal(port) => ResolvedProbe::Signal(list.node_of_port[net.port(port)?]),
            ProbeKind::TerminalVoltage => ResolvedProbe::TerminalVoltage,
            ProbeKind::Tachometer {
                port,
                gradient,
                ripple,
                cycles_per_rev,
            } => ResolvedProbe::Tachometer {
                location: location(port)?,
                gradient: *gradient,
                ripple: *ripple,
                cycles_per_rev: *cycles_per_rev,
            },
            ProbeKind::Force(name) => {
                if let Some(k) = couplings.iter().position(|c| &c.name == name) {
                    ResolvedProbe::CouplingForce(k)
                } else if let Some(li) = list.links.iter().position(|l| &l.name == name) {
                    let l = &list.links[li];
                    // nodes reachable from b through rigid links other than this one
                    let mut side = vec![false; list.nodes.len()];
                    let mut stack = vec![l.b];
                    side[l.b] = true;
                    while let Some(f) = stack.pop() {
                        for (j, o) in list.links.iter().enumerate() {
                            if j == li {
                                continue;
                            }
                            for (x, y) in [(o.a, o.b), (o.b, o.a)] {
                                if x == f && !side[y] {
                                    side[y] = true;
                                    stack.push(y);
                                }
                            }
                        }
                    }
                    match rigid.locations[l.b] {
                        FlangeLocation::OnBody { body, ratio } if !side[l.a] => ResolvedProbe::RigidForce {
                            side_b: side,
                            body,
                            ratio_b: ratio,
                        },
                        _ => {
                            return Err(SimError::invalid_model(
                                format!("probe {}", p.name),
                                format!("the force through '{name}' is not determined (fixed or in a rigid loop)"),
                            ))
                        }
                    }
                } else {
                    return Err(SimError::invalid_model(
                        format!("probe {}", p.name),
                        format!("'{name}' transmits no force between two flanges"),
                    ));
                }
            }
        };
        resolved.push(r);
    }
    Ok(ResolvedProbes {
        probes: net.probes.clone(),
        resolved,
    })
}
