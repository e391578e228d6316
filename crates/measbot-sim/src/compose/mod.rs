//! The composer: connects named components through their ports (Modelica style) and produces
//! the state-space system ẋ = f(x, u).
//!
//! [`Network::compose`] runs these steps, one module each, each producing a named result:
//!
//! 0. [`network`] — the builder: [`Network::add`] components by name,
//!    [`Network::connect`] ports by name (`inertia1.flange_b`), [`Network::probe`] outputs.
//! 1. [`netlist`] — connection sets: connected ports become nodes; components become
//!    elements between nodes (`Netlist`).
//! 2. [`rigid`] — rigid merging: nodes joined by gears R2T, rigid connections or `Fixed` become
//!    one body (or the frame); every flange f of body b moves as s_f = ρ_f·q_b, and the body's
//!    generalised inertia is M_b = Σ J_i·ρ_i² (`RigidBodies`, [`FlangeLocation`]).
//! 3. [`circuit`] — the electrical components as one series loop, orientations resolved
//!    (`SeriesLoop`).
//! 4. [`states`] — state choice: the loop current i when the loop has inductance (series
//!    inductors merged into one state), none under an ideal current source (refused with
//!    inductance: [`CausalityConflict`]), the PI controller's integral, (q_b, v_b) per body,
//!    the deflection δ of each spring; each state with its [`StateRole`] and reason
//!    (`StateChoice`, [`StateInfo`]).
//! 5. [`probes`] — probe resolution: each [`Probe`] as a location, a coupling or the force
//!    through a rigid element (`ResolvedProbes`).
//! 6. [`system`] — the evaluated [`System`]: f(x, u) over [`crate::dual::Real`], Jacobians
//!    through [`crate::solve::Dynamics`], outputs, the affine output map.
//! 7. [`energy`] — stored energy and power terms ([`EnergyBalance`]).
//! 8. [`equilibrium`] — the static holding state ([`Equilibrium`]).
//!
//! The composer records why it chose each state ([`StateInfo::reason`], [`System::notes`]).
//!
//! ```
//! use measbot_sim::compose::{Network, ProbeKind};
//! use measbot_sim::elements::{Damper, Domain, Fixed, Mass, Spring, SpringLaw};
//! # fn main() -> Result<(), measbot_sim::SimError> {
//! // a mass on a spring to the frame, with a damper: m·s̈ = −c·s − d·ṡ
//! let mut net = Network::new();
//! net.add("mass1", Mass { mass: 2.0 })?;
//! net.add("spring1", Spring { domain: Domain::Translational, law: SpringLaw::Linear { stiffness: 800.0 }, damping: 0.0 })?;
//! net.add("damper1", Damper { domain: Domain::Translational, damping: 4.0 })?;
//! net.add("fixed", Fixed { domain: Domain::Translational })?;
//! net.connect("fixed.flange", "spring1.flange_a")?;
//! net.connect("spring1.flange_b", "mass1.flange_a")?;
//! net.connect("mass1.flange_b", "damper1.flange_a")?;
//! net.connect("damper1.flange_b", "fixed.flange")?;
//! net.probe("mass1.s", ProbeKind::Position("mass1.flange_a".into()))?;
//! let sys = net.compose()?;
//! let (a, _) = sys.jacobians(&vec![0.0; sys.n()], &sys.input(0.0));
//! // the mass's position is a pure integrator; the rest oscillates at ω₀ = √(c/m) = 20 rad/s
//! assert!(a.complex_eigenvalues().iter().any(|l| (l.norm() - 20.0).abs() < 1e-9));
//! # Ok(()) }
//! ```

pub mod circuit;
pub mod energy;
pub mod equilibrium;
pub mod inputs;
pub mod netlist;
pub mod network;
pub mod probes;
pub mod rigid;
pub mod signals;
pub mod states;
pub mod system;
#[cfg(test)]
mod tests;

pub use energy::EnergyBalance;
pub use equilibrium::Equilibrium;
pub use inputs::{ExternalInput, InputKind};
pub use network::{Network, Probe, ProbeKind};
pub use rigid::FlangeLocation;
pub use states::{BodyInfo, CausalityConflict, StateInfo, StateRole};
pub use system::{AffineOutputs, FlangeId, System};

pub use crate::solve::N_INPUTS;

use crate::elements::{PortKind, StepSignal};
use crate::error::SimError;

impl Network {
    /// The causality conflict of the network's electrical loop, if it has one (an ideal current
    /// source driving an inductance, or a voltage source without one): the rule
    /// [`Network::compose`] refuses, available to callers that word it in their own terms.
    pub fn causality_conflict(&self) -> Result<Option<CausalityConflict>, SimError> {
        let list = netlist::Netlist::of(self);
        Ok(circuit::SeriesLoop::find(&list, None)?.as_ref().and_then(CausalityConflict::of))
    }

    /// Composes the network into a state-space [`System`].
    pub fn compose(&self) -> Result<System, SimError> {
        let list = netlist::Netlist::of(self);
        let rigid = rigid::merge(&list)?;
        let series_loop = circuit::SeriesLoop::find(&list, Some(&rigid))?;
        let mut choice = states::choose(&list, &rigid, series_loop.as_ref())?;
        let flow = signals::compose(&list, &rigid, choice.circuit.as_ref(), &mut choice.states)?;
        let probes = probes::resolve(self, &list, &rigid, &choice.couplings, choice.circuit.is_some())?;
        let signal = series_loop.as_ref().map(|c| c.source.signal()).unwrap_or(StepSignal {
            before: 0.0,
            after: 0.0,
            time: 0.0,
        });
        // by component, then port: one name per component, not a formatted name per port
        let port_nodes = self
            .entries
            .iter()
            .map(|e| {
                let flanges = (e.first_port..e.first_port + e.component.ports().len())
                    .filter(|&p| matches!(self.ports[p].spec.kind, PortKind::Flange(_)))
                    .map(|p| (self.ports[p].spec.name, list.node_of_port[p]))
                    .collect();
                (e.name.clone(), flanges)
            })
            .collect();
        let mut notes = rigid.notes;
        notes.extend(choice.notes);
        Ok(System {
            states: choice.states,
            inv_mass: choice.bodies.iter().map(|b| 1.0 / b.generalized_inertia).collect(),
            bodies: choice.bodies,
            notes,
            probes: probes.probes,
            signal,
            id: system::next_system_id(),
            locations: rigid.locations.clone(),
            node_names: list.nodes.iter().map(|n| n.name.clone()).collect(),
            port_nodes,
            couplings: choice.couplings,
            forces: list.forces.iter().map(|f| (rigid.locations[f.node], f.node, f.force)).collect(),
            inertias: rigid.inertias,
            circuit: choice.circuit,
            resolved: probes.resolved,
            linear: choice.linear && flow.linear,
            flow,
        })
    }
}
