//! Step 4, state choice: which variables are states, and why (each [`StateInfo`] carries its
//! [`StateRole`] and its reason in words).
//!
//! * The loop current i when the loop has inductance (series inductors share one current, so
//!   they are merged into one state with L = Σ L_k), none under an ideal current source (which
//!   is refused with inductance: a [`CausalityConflict`]), and the integral z of a PI
//!   controller.
//! * Each body with inertia: its reference position q_b and velocity v_b (a body on the frame
//!   gets none).
//! * Each spring between moving flanges: its deflection δ = s_a − s_b.
//!
//! The order is electrical states, then (q, v) per body, then the deflections; code that needs
//! a particular state looks it up by role ([`super::System::states_with_role`]).

use super::circuit::SeriesLoop;
use super::netlist::Netlist;
use super::rigid::{FlangeLocation, RigidBodies};
use crate::elements::{Domain, Inductor, Source, SpringLaw};
use crate::error::SimError;
use std::fmt;

/// What a state is, so that code picks states by role rather than by name, unit or index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StateRole {
    /// The loop current i through the (merged) inductance [A].
    Current,
    /// The integral z = ∫(i_ref − i) dt of the PI current controller [A·s].
    ControllerIntegral,
    /// The reference position q_b of a rigid body [rad or m].
    BodyPosition,
    /// The reference velocity v_b = q̇_b of a rigid body [rad/s or m/s].
    BodyVelocity,
    /// The deflection δ = s_a − s_b of a spring [rad or m].
    SpringDeflection,
    /// A state of a signal block: an integrator's output y or a transfer function's x_scaled.
    Block,
}

/// One state of the composed system and why the composer chose it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StateInfo {
    /// State name (`motor.w`).
    pub name: String,
    /// SI unit.
    pub unit: &'static str,
    /// What kind of state it is.
    pub role: StateRole,
    /// Why this variable is a state.
    pub reason: String,
}

/// A rigid body after merging.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BodyInfo {
    /// Name of the reference inertia.
    pub name: String,
    /// Names of the merged inertias.
    pub members: Vec<String>,
    /// Generalised inertia M_b = Σ J_i·ρ_i² [kg·m² or kg].
    pub generalized_inertia: f64,
    /// Unit of the generalised inertia (kg·m² or kg).
    pub unit: &'static str,
    /// Index of the position state q_b.
    pub q: usize,
    /// Index of the velocity state v_b.
    pub v: usize,
}

/// Why a loop cannot be turned into an ODE as it is: the rule the composer applies to every
/// electrical loop (the robot builder words it in its fidelity keys).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CausalityConflict {
    /// An ideal current source in series with inductance (Preparation 5): the source imposes i,
    /// the inductor would need u = L·di/dt, infinite at the step.
    CurrentSourceWithInductance {
        /// The source component.
        source: String,
        /// The inductors it would drive.
        inductors: Vec<String>,
    },
    /// A voltage source or current controller driving the loop through resistance alone: the
    /// current would be algebraic, i = (u − k_τ·ω)/R, not a state, which this composer does not
    /// solve.
    VoltageSourceWithoutInductance {
        /// The source component.
        source: String,
    },
}

impl CausalityConflict {
    /// The conflict of a loop, if any.
    pub(crate) fn of(circuit: &SeriesLoop) -> Option<CausalityConflict> {
        let source = circuit.source_name.clone();
        match (circuit.source.imposes_current(), circuit.inductors.is_empty()) {
            (true, false) => Some(CausalityConflict::CurrentSourceWithInductance {
                source,
                inductors: circuit.inductors.iter().map(|(name, _)| name.clone()).collect(),
            }),
            (false, true) => Some(CausalityConflict::VoltageSourceWithoutInductance { source }),
            _ => None,
        }
    }

    /// The source component the conflict is about.
    pub fn source(&self) -> &str {
        match self {
            CausalityConflict::CurrentSourceWithInductance { source, .. }
            | CausalityConflict::VoltageSourceWithoutInductance { source } => source,
        }
    }

    /// The error the composer reports for it: the conflict and how to resolve it.
    pub fn to_error(&self) -> SimError {
        let remedy = match self {
            CausalityConflict::CurrentSourceWithInductance { .. } => {
                "Remove the inductance (the lab's choice) or drive the loop with a voltage source or the current controller"
            }
            CausalityConflict::VoltageSourceWithoutInductance { .. } => {
                "Add an inductor to the loop, or drive it with an ideal current source"
            }
        };
        SimError::invalid_model(self.source(), format!("{self}. {remedy}"))
    }
}

impl fmt::Display for CausalityConflict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CausalityConflict::CurrentSourceWithInductance { inductors, .. } => write!(
                f,
                "an ideal current source cannot drive the inductance {} (Preparation 5): the current step would need di/dt → ∞, i.e. an infinite voltage u = L·di/dt",
                inductors.join(" + ")
            ),
            CausalityConflict::VoltageSourceWithoutInductance { .. } => write!(
                f,
                "a voltage source drives the loop through resistance alone, so the current would be algebraic, i = (u − k_τ·ω)/R, not a state; the composer needs an inductance in the loop"
            ),
        }
    }
}

/// A spring or damper between two flanges, located on the bodies.
#[derive(Clone, Debug)]
pub(crate) struct Coupling {
    /// Component name.
    pub name: String,
    /// Where its flange_a and flange_b move.
    pub a: FlangeLocation,
    pub b: FlangeLocation,
    /// Nodes of flange_a and flange_b.
    pub node_a: usize,
    pub node_b: usize,
    /// Force law (springs only).
    pub law: Option<SpringLaw>,
    /// d [N·s/m or N·m·s/rad].
    pub damping: f64,
    /// State index of the deflection δ = s_a − s_b (springs between moving flanges).
    pub deflection_state: Option<usize>,
}

/// The electrical loop with its states.
#[derive(Clone, Debug)]
pub(crate) struct LoopCircuit {
    pub source: Source,
    /// R = Σ R_k.
    pub resistance: f64,
    /// The inductors in series (L = Σ L_k(i)).
    pub inductors: Vec<Inductor>,
    /// k_τ, signed by the EMF's orientation (0 without an EMF).
    pub emf_constant: f64,
    /// Where the EMF's flange moves.
    pub emf_location: FlangeLocation,
    /// Node of the EMF's flange.
    pub emf_node: Option<usize>,
    /// State index of i (None under an ideal current source: i = u₀).
    pub current_state: Option<usize>,
    /// State index of the PI controller's integral z.
    pub integral_state: Option<usize>,
    /// Signal node setting a signal-driven source (`SignalVoltage.v`, `SignalCurrent.i`).
    pub source_input: Option<usize>,
    /// Current sensors: (output signal node, orientation ±1).
    pub current_sensors: Vec<(usize, f64)>,
}

/// The result of state choice.
#[derive(Clone, Debug)]
pub(crate) struct StateChoice {
    pub states: Vec<StateInfo>,
    pub bodies: Vec<BodyInfo>,
    /// Springs (in order), then dampers (in order).
    pub couplings: Vec<Coupling>,
    pub circuit: Option<LoopCircuit>,
    /// Whether f(x, u) is linear (no tangent spring, no saturating inductor, no controller).
    pub linear: bool,
    /// Decisions in words (refusals avoided, merges).
    pub notes: Vec<String>,
}

/// Name of the loop current state: `<prefix>.current` with the common prefix of the names of
/// the loop's passive components (`motor` for `motor.R`, `motor.L`, `motor.emf`), else after
/// the first inductor.
fn current_state_name(passive: &[&str], first_inductor: &str) -> String {
    let parent = |n: &str| n.rsplit_once('.').map(|(p, _)| p.to_string()).unwrap_or_default();
    let mut prefix: Option<Vec<String>> = None;
    for name in passive {
        let segments: Vec<String> = parent(name).split('.').filter(|s| !s.is_empty()).map(String::from).collect();
        prefix = Some(match prefix {
            None => segments,
            Some(p) => p
                .iter()
                .zip(&segments)
                .take_while(|(a, b)| a == b)
                .map(|(a, _)| a.clone())
                .collect(),
        });
    }
    match prefix {
        Some(p) if !p.is_empty() => format!("{}.current", p.join(".")),
        _ => format!("{first_inductor}.current"),
    }
}

/// Chooses the states.
pub(crate) fn choose(list: &Netlist, rigid: &RigidBodies, circuit: Option<&SeriesLoop>) -> Result<StateChoice, SimError> {
    let mut states = Vec::new();
    let mut notes = Vec::new();
    let mut linear = true;
    let mut loop_circuit = None;
    if let Some(c) = circuit {
        if let Some(conflict) = CausalityConflict::of(c) {
            return Err(conflict.to_error());
        }
        let inductor_names = || c.inductors.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>().join(" + ");
        let (current_state, integral_state) = match c.source {
            Source::Current(_) | Source::SignalCurrent => {
                notes.push("ideal current source: the loop current i is imposed (an input), so the circuit has no state; no inductance (Preparation 5)".into());
                (None, None)
            }
            Source::Voltage(_) | Source::PiController { .. } | Source::SignalVoltage => {
                let passive: Vec<&str> = list
                    .electrical
                    .iter()
                    .filter(|e| {
                        !matches!(
                            e.kind,
                            super::netlist::ElectricalKind::Source(_) | super::netlist::ElectricalKind::CurrentSensor(_)
                        )
                    })
                    .map(|e| e.name.as_str())
                    .collect();
                states.push(StateInfo {
                    name: current_state_name(&passive, &c.inductors[0].0),
                    unit: "A",
                    role: StateRole::Current,
                    reason: if c.inductors.len() > 1 {
                        format!(
                            "the {} inductors in series ({}) carry the same current, so only one of their currents can be a state (in the bond graph the second inductor gets derivative causality: a causality conflict). The composer merges them into one state i with L = Σ L_k",
                            c.inductors.len(),
                            c.inductors.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ")
                        )
                    } else {
                        format!("current through the inductor {} (its energy variable)", c.inductors[0].0)
                    },
                });
                let current = states.len() - 1;
                let integral = if let Source::PiController { .. } = c.source {
                    states.push(StateInfo {
                        name: format!("{}.integral", c.source_name),
                        unit: "A·s",
                        role: StateRole::ControllerIntegral,
                        reason: "integral of the current error in the PI controller".into(),
                    });
                    Some(states.len() - 1)
                } else {
                    None
                };
                (Some(current), integral)
            }
        };
        if c.inductors.len() > 1 {
            notes.push(format!(
                "{} merged into one current state (series inductors share one current)",
                inductor_names()
            ));
        }
        if c.inductors.iter().any(|(_, l)| matches!(l, Inductor::Nonlinear { .. })) || matches!(c.source, Source::PiController { .. }) {
            linear = false;
        }
        loop_circuit = Some(LoopCircuit {
            source: c.source,
            resistance: c.resistances.iter().sum(),
            inductors: c.inductors.iter().map(|(_, l)| l.clone()).collect(),
            emf_constant: c.emf.as_ref().map(|e| e.constant).unwrap_or(0.0),
            emf_location: c.emf.as_ref().map(|e| e.location).unwrap_or(FlangeLocation::Fixed),
            emf_node: c.emf.as_ref().map(|e| e.node),
            current_state,
            integral_state,
            source_input: c.source_input,
            current_sensors: c.current_sensors.clone(),
        });
    }
    let mut bodies = Vec::new();
    for body in &rigid.bodies {
        let (position, velocity) = match body.domain {
            Domain::Rotational => ("phi", "w"),
            Domain::Translational => ("s", "v"),
        };
        let unit = body.domain.inertia_unit();
        let description = if body.members.len() > 1 {
            format!(
                "{} are rigidly connected and form one body; inertia reflected to {}: M = Σ J·ρ² = {:.6e} {unit}",
                body.members.join(" + "),
                body.name,
                body.generalized_inertia
            )
        } else {
            format!(
                "body {} with {} = {:.6e} {unit}",
                body.name,
                match body.domain {
                    Domain::Rotational => "J",
                    Domain::Translational => "m",
                },
                body.generalized_inertia
            )
        };
        states.push(StateInfo {
            name: format!("{}.{position}", body.name),
            unit: body.domain.position_unit(),
            role: StateRole::BodyPosition,
            reason: format!("position of {description}"),
        });
        states.push(StateInfo {
            name: format!("{}.{velocity}", body.name),
            unit: body.domain.velocity_unit(),
            role: StateRole::BodyVelocity,
            reason: format!("velocity of {description}"),
        });
        bodies.push(BodyInfo {
            name: body.name.clone(),
            members: body.members.clone(),
            generalized_inertia: body.generalized_inertia,
            unit,
            q: states.len() - 2,
            v: states.len() - 1,
        });
        if body.members.len() > 1 {
            notes.push(format!("merged body {}: {}", body.name, body.members.join(" + ")));
        }
    }

    let mut couplings = Vec::new();
    for s in &list.springs {
        if s.law.is_some_and(|law| !law.is_linear()) {
            linear = false;
        }
        let (a, b) = (rigid.locations[s.a], rigid.locations[s.b]);
        let deflection_state = if a == FlangeLocation::Fixed && b == FlangeLocation::Fixed {
            None
        } else {
            states.push(StateInfo {
                name: format!("{}.deflection", s.name),
                unit: list.nodes[s.a].domain.position_unit(),
                role: StateRole::SpringDeflection,
                reason: format!(
                    "deflection δ = s_a − s_b of the spring {} (its energy variable, like Modelica's s_rel): integrated directly, so a deflection of fractions of a millimetre is not computed as the difference of two large positions",
                    s.name
                ),
            });
            Some(states.len() - 1)
        };
        couplings.push(Coupling {
            name: s.name.clone(),
            a,
            b,
            node_a: s.a,
            node_b: s.b,
            law: s.law,
            damping: s.damping,
            deflection_state,
        });
    }
    for d in &list.dampers {
        couplings.push(Coupling {
            name: d.name.clone(),
            a: rigid.locations[d.a],
            b: rigid.locations[d.b],
            node_a: d.a,
            node_b: d.b,
            law: None,
            damping: d.damping,
            deflection_state: None,
        });
    }
    Ok(StateChoice {
        states,
        bodies,
        couplings,
        circuit: loop_circuit,
        linear,
        notes,
    })
}
