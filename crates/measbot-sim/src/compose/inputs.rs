//! The physical inputs of a composed system, each with its column of B = ∂ẋ/∂u_k and of
//! D = ∂y/∂u_k (the state-space form of Preparation 1: inputs u_m and T_load).
//!
//! The solver's input vector u has [`super::N_INPUTS`] entries (u₀ the source signal, u₁ ≡ 1
//! scaling every constant force, …); a state space names *physical* inputs instead, each an
//! [`ExternalInput`] mapped onto the model by its [`InputKind`]:
//!
//! * [`InputKind::Source`]: the loop's source signal u₀ — `u_m` [V] for a voltage source, `i`
//!   [A] for the ideal current source, `i_ref` [A] for the PI controller. Its B column is
//!   ∂f/∂u₀ (exact, dual numbers).
//! * [`InputKind::ConstantForce`]: the force (or torque) F_k of one `ConstantForce` component,
//!   as if it could vary. It acts at its flange f on body b, s_f = ρ_f·q_b, so its column has
//!   ρ_f/M_b in the row of v_b (as [`System::eval`] applies it); u₁'s column is Σ_k F_k·column_k.
//! * [`InputKind::UnitStep`]: the unit step H(t − t_s) of a block diagram's `Step` blocks
//!   (each outputs offset + height·H), entry u₂ of the solver's input; a signal-driven source
//!   (`SignalVoltage`, `SignalCurrent`) has no source input of its own, the blocks drive it.
//! * [`InputKind::Signal`]: the output of a source block (`Constant`, `Step`) of a block
//!   diagram, as if it could vary: Preparation 1's u_m and T_load drawn as blocks. Its columns
//!   are the derivatives of ẋ and y with respect to that line's value (dual numbers, seeded on
//!   the line). These are a block diagram's default inputs; `step` (u₂) stays selectable.
//! * [`InputKind::FlangeForce`]: an external force or torque at any flange of the network,
//!   `sign` = +1 pushing in the flange's positive direction, −1 loading it: `T_load` on the motor
//!   shaft with J·dω/dt = k_τ·i − b·ω − T_load, as Preparation 1 writes it.
//!
//! The component names and flange domains come from the [`Network`] the system was composed
//! from; a network that does not match the system is refused with an error.

use super::network::Network;
use super::probes::ResolvedProbe;
use super::rigid::FlangeLocation;
use super::signals::Op;
use super::system::{FlangeId, System};
use crate::elements::{Block, Component, Domain, Inductor, PortKind, Source};
use crate::error::SimError;
use crate::solve::Dynamics;

/// Name of the default load torque on the motor shaft (Preparation 1).
pub const LOAD_TORQUE: &str = "T_load";

/// Name of the Step blocks' unit step input.
pub const UNIT_STEP: &str = "step";

/// Index of the Step blocks' unit step H(t − t_s) in the solver's input vector (see
/// [`super::N_INPUTS`]).
const UNIT_STEP_ENTRY: usize = 2;

/// How a physical input enters the model.
#[derive(Clone, Debug, PartialEq)]
pub enum InputKind {
    /// The source signal u₀ of the electrical loop.
    Source,
    /// The unit step H(t − t_s) of the Step blocks [1].
    UnitStep,
    /// The force or torque F [N or N·m] of a `ConstantForce` component.
    ConstantForce {
        /// The component's name (`arm.gravity`).
        component: String,
        /// Its value in the model, F [N or N·m] (the operating value of this input).
        value: f64,
        /// Its flange.
        flange: FlangeId,
    },
    /// The output line of a source block (`Constant`, `Step`) of a block diagram.
    Signal {
        /// The block's name (`Tload`).
        block: String,
        /// Its output's line (signal node).
        line: usize,
        /// Its value in the model after the step (the operating value of this input).
        value: f64,
    },
    /// An external force or torque at a flange: +1 pushes the flange in its positive
    /// direction, −1 loads it (the force acting on the flange is sign·u_k).
    FlangeForce {
        /// The flange port (`motor.flange_b`).
        port: String,
        /// Its handle.
        flange: FlangeId,
        /// +1 or −1.
        sign: f64,
    },
}

/// One physical input of a state space: name, unit and what it is.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalInput {
    /// Input name (`u_m`, `T_load`, `arm.gravity`, `F@arm.flange_a`).
    pub name: String,
    /// SI unit (`V`, `A`, `N`, `N·m`).
    pub unit: &'static str,
    /// What it is, in words, with its sign convention.
    pub description: String,
    /// How it enters the model.
    pub kind: InputKind,
}

/// The domain of a flange port of the network (`arm.flange_a`), or an error naming it.
fn port_domain(net: &Network, port: &str) -> Result<Domain, SimError> {
    match net.ports[net.port(port)?].spec.kind {
        PortKind::Flange(d) => Ok(d),
        PortKind::Pin => Err(SimError::invalid_model(
            port,
            "an electrical pin, not a flange: a force or torque cannot act there",
        )),
        PortKind::Signal(_) => Err(SimError::invalid_model(
            port,
            "a signal port of a block, not a flange: a force or torque cannot act there",
        )),
    }
}

/// The network's source component and its kind, if it has one.
fn source_of(net: &Network) -> Option<(&str, &Source)> {
    net.components().find_map(|(name, c)| match c {
        Component::Source(s) => Some((name, s)),
        _ => None,
    })
}

impl System {
    /// Checks that `net` is the network this system was composed from: the same constant
    /// forces, in the same order, at the same flanges.
    fn check_network(&self, net: &Network) -> Result<(), SimError> {
        let forces: Vec<(&str, f64)> = net
            .components()
            .filter_map(|(name, c)| match c {
                Component::ConstantForce(f) => Some((name, f.force)),
                _ => None,
            })
            .collect();
        let mismatch = || {
            SimError::invalid_model(
                "state-space inputs",
                "the network does not match the composed system (compose the system from this network)",
            )
        };
        if forces.len() != self.forces.len() {
            return Err(mismatch());
        }
        for (&(name, f), &(_, node, value)) in forces.iter().zip(&self.forces) {
            let id = self.flange(&format!("{name}.flange")).map_err(|_| mismatch())?;
            if self.node(id)? != node || f != value {
                return Err(mismatch());
            }
        }
        Ok(())
    }

    /// The source signal as an input: `u_m` [V], `i` [A] or `i_ref` [A]; `None` without a loop.
    fn source_input(&self, net: &Network) -> Option<ExternalInput> {
        self.circuit.as_ref()?;
        let (name, source) = source_of(net)?;
        let (input, unit, description) = match source {
            Source::Voltage(_) => ("u_m", "V", format!("motor voltage u_m of the voltage source (component {name})")),
            Source::Current(_) => (
                "i",
                "A",
                format!("motor current i imposed by the ideal current source (component {name}; Preparation 5: no inductance)"),
            ),
            Source::PiController { .. } => (
                "i_ref",
                "A",
                format!("current reference i_ref of the PI current controller (component {name})"),
            ),
            // the blocks set it: their Step blocks are the input
            Source::SignalVoltage | Source::SignalCurrent => return None,
        };
        Some(ExternalInput {
            name: input.into(),
            unit,
            description,
            kind: InputKind::Source,
        })
    }

    /// An external force (translational flange, `F@port` [N]) or torque (rotational flange,
    /// `T@port` [N·m]) at the flange `port`, pushing it in its positive direction.
    pub fn flange_input(&self, net: &Network, port: &str) -> Result<ExternalInput, SimError> {
        let domain = port_domain(net, port)?;
        let flange = self.flange(port)?;
        let (letter, what) = match domain {
            Domain::Rotational => ("T", "torque"),
            Domain::Translational => ("F", "force"),
        };
        let held = if self.flange_body(flange).is_none() {
            " (the flange is fixed: it moves nothing)"
        } else {
            ""
        };
        Ok(ExternalInput {
            name: format!("{letter}@{port}"),
            unit: domain.force_unit(),
            description: format!("external {what} on {port}, positive in the flange's positive direction{held}"),
            kind: InputKind::FlangeForce {
                port: port.into(),
                flange,
                sign: 1.0,
            },
        })
    }

    /// The load torque `T_load` [N·m] on the motor shaft `shaft` (a rotational flange), positive
    /// as a load: J·dω/dt = k_τ·i − b·ω − T_load (Preparation 1).
    pub fn load_torque_input(&self, net: &Network, shaft: &str) -> Result<ExternalInput, SimError> {
        if port_domain(net, shaft)? != Domain::Rotational {
            return Err(SimError::invalid_model(
                shaft,
                "a load torque needs a rotational flange (the motor shaft)",
            ));
        }
        let flange = self.flange(shaft)?;
        let held = if self.flange_body(flange).is_none() {
            "; the shaft is held, so T_load moves nothing"
        } else {
            ""
        };
        Ok(ExternalInput {
            name: LOAD_TORQUE.into(),
            unit: Domain::Rotational.force_unit(),
            description: format!(
                "load torque on the motor shaft {shaft}, positive against the motor: J·dω/dt = k_τ·i − b·ω − T_load{held}"
            ),
            kind: InputKind::FlangeForce {
                port: shaft.into(),
                flange,
                sign: -1.0,
            },
        })
    }

    /// Whether a Step block of the diagram steps (a nonzero height on the unit step u₂).
    fn has_step_blocks(&self) -> bool {
        self.flow
            .steps
            .iter()
            .any(|s| matches!(s.op, Op::Source { height, .. } if height != 0.0))
    }

    /// Every named input of the model: the source signal, the Step blocks' unit step, each
    /// constant force, and `T_load` on the shaft the EMF drives (when there is an EMF). These are
    /// also the default inputs.
    pub fn external_inputs(&self, net: &Network) -> Result<Vec<ExternalInput>, SimError> {
        self.check_network(net)?;
        let mut out: Vec<ExternalInput> = self.source_input(net).into_iter().collect();
        out.extend(self.block_inputs(net)?);
        for (name, c) in net.components() {
            if let Component::ConstantForce(f) = c {
                let flange = self.flange(&format!("{name}.flange"))?;
                let what = match f.domain {
                    Domain::Rotational => "torque",
                    Domain::Translational => "force",
                };
                out.push(ExternalInput {
                    name: name.to_string(),
                    unit: f.domain.force_unit(),
                    description: format!(
                        "constant {what} of {name} (F = {} {} in the model), positive in its flange's positive direction",
                        crate::params::fmt_num(f.force),
                        f.domain.force_unit()
                    ),
                    kind: InputKind::ConstantForce {
                        component: name.to_string(),
                        value: f.force,
                        flange,
                    },
                });
            }
        }
        let emf = net
            .components()
            .find_map(|(name, c)| matches!(c, Component::Emf(_)).then_some(name));
        if let Some(emf) = emf {
            if !out.iter().any(|i| i.name == LOAD_TORQUE) {
                out.push(self.load_torque_input(net, &format!("{emf}.flange"))?);
            }
        }
        Ok(out)
    }

    /// The source blocks' outputs as inputs, one per `Constant` and `Step` block, in the order
    /// they were added.
    fn block_inputs(&self, net: &Network) -> Result<Vec<ExternalInput>, SimError> {
        let list = super::netlist::Netlist::of(net);
        let mut out = Vec::new();
        for (name, c) in net.components() {
            let (value, what) = match c {
                Component::Block(Block::Constant { k }) => (*k, "constant".to_string()),
                Component::Block(Block::Step {
                    height,
                    offset,
                    start_time,
                }) => (
                    offset + height,
                    format!(
                        "step from {} to {} at {} s",
                        crate::params::fmt_num(*offset),
                        crate::params::fmt_num(offset + height),
                        crate::params::fmt_num(*start_time)
                    ),
                ),
                _ => continue,
            };
            let line = list.node_of_port[net.port(&format!("{name}.y"))?];
            out.push(ExternalInput {
                name: name.to_string(),
                unit: "1",
                description: format!(
                    "the output y of the block {name} ({what}; {} in the model after the step)",
                    crate::params::fmt_num(value)
                ),
                kind: InputKind::Signal {
                    block: name.to_string(),
                    line,
                    value,
                },
            });
        }
        Ok(out)
    }

    /// The input named `spec`: a name of [`Self::external_inputs`] (`u_m`, `T_load`,
    /// `arm.gravity`), or a flange port, optionally written `F@port` / `T@port`, for an
    /// external force or torque there ([`Self::flange_input`]). An unknown name is an error
    /// listing the valid ones.
    pub fn external_input(&self, net: &Network, spec: &str) -> Result<ExternalInput, SimError> {
        let spec = spec.trim();
        let named = self.external_inputs(net)?;
        if let Some(i) = named.iter().find(|i| i.name == spec) {
            return Ok(i.clone());
        }
        if spec == UNIT_STEP && self.has_step_blocks() {
            return Ok(ExternalInput {
                name: UNIT_STEP.into(),
                unit: "1",
                description: "the unit step H(t − t_s) of the Step blocks: each outputs offset + height·H".into(),
                kind: InputKind::UnitStep,
            });
        }
        let port = spec.strip_prefix("F@").or_else(|| spec.strip_prefix("T@")).unwrap_or(spec);
        let is_flange = net.port(port).is_ok_and(|p| matches!(net.ports[p].spec.kind, PortKind::Flange(_)));
        if is_flange {
            let input = self.flange_input(net, port)?;
            if spec != port && input.name != spec {
                return Err(SimError::invalid_model(
                    format!("input {spec}"),
                    format!("{port} takes a {} input: write {}", input.unit, input.name),
                ));
            }
            return Ok(input);
        }
        let names: Vec<&str> = named.iter().map(|i| i.name.as_str()).collect();
        // an example that works in this model: its first flange, with the letter of its domain
        let example = self
            .node_names
            .iter()
            .find_map(|port| self.flange_input(net, port).ok())
            .map(|i| format!(", e.g. {}", i.name))
            .unwrap_or_default();
        Err(SimError::invalid_model(
            format!("input {spec}"),
            format!(
                "no such input: the model's inputs are {}, or a flange port (F@component.port for a force, T@component.port for a torque{example}) for an external force or torque there",
                if names.is_empty() { "none".to_string() } else { names.join(", ") },
            ),
        ))
    }

    /// The node and sign of a force input; `None` for the source and the unit step.
    fn force_node(&self, input: &ExternalInput) -> Result<Option<(usize, f64)>, SimError> {
        Ok(match &input.kind {
            InputKind::Source | InputKind::UnitStep | InputKind::Signal { .. } => None,
            InputKind::ConstantForce { flange, .. } => Some((self.node(*flange)?, 1.0)),
            InputKind::FlangeForce { flange, sign, .. } => Some((self.node(*flange)?, *sign)),
        })
    }

    /// The column ∂ẋ/∂u_k of B for `input` at (x, u): for the source ∂f/∂u₀ and the unit step
    /// ∂f/∂u₂ (exact, dual numbers); for a force at flange f of body b, sign·ρ_f/M_b in the row
    /// of v_b. An error for a flange handle of another system.
    pub fn input_column(&self, input: &ExternalInput, x: &[f64], u: &[f64]) -> Result<Vec<f64>, SimError> {
        let n = self.n();
        let mut column = vec![0.0; n];
        if let InputKind::Signal { line, .. } = input.kind {
            // one dual-number evaluation with ε on the block's output line
            let xd: Vec<crate::dual::Dual> = x.iter().map(|&v| crate::dual::Dual::new(v, 0.0)).collect();
            let ud: Vec<crate::dual::Dual> = u.iter().map(|&v| crate::dual::Dual::new(v, 0.0)).collect();
            let mut dd = vec![crate::dual::Dual::from(0.0); n];
            self.eval_seeded(&xd, &ud, Some((line, crate::dual::Dual::new(0.0, 1.0))), &mut dd);
            for (c, d) in column.iter_mut().zip(&dd) {
                *c = d.d;
            }
            return Ok(column);
        }
        match self.force_node(input)? {
            None => {
                let entry = self.input_entry(input);
                if entry < u.len() {
                    let mut vu = vec![0.0; u.len()];
                    vu[entry] = 1.0;
                    self.directional_derivative(x, u, &vec![0.0; n], &vu, &mut column);
                }
            }
            Some((node, sign)) => {
                if let FlangeLocation::OnBody { body, ratio } = self.locations[node] {
                    column[self.bodies[body].v] = sign * ratio * self.inv_mass[body];
                }
            }
        }
        Ok(column)
    }

    /// The column ∂y/∂u_k of D for `input` at (x, u), one entry per probe. The source by
    /// differences of [`Self::outputs`] (for a linear model y(0, e₀) − y(0, 0), exact to
    /// rounding; central differences at (x, u) otherwise). A force acts directly only on the force through a rigid
    /// element, f = (M_B·q̈ − Q_ext,B)/ρ_b: a unit force at a flange of body b with ratio ρ changes
    /// q̈ by sign·ρ/M_b (when b is the element's body) and Q_ext,B by sign·ρ (when the flange is
    /// on the element's side B).
    pub fn input_output_column(&self, input: &ExternalInput, x: &[f64], u: &[f64]) -> Result<Vec<f64>, SimError> {
        let m = self.probes.len();
        let mut column = vec![0.0; m];
        if let InputKind::Signal { line, .. } = input.kind {
            // by differences of the outputs with the line shifted (exact to rounding when linear)
            let h = if self.linear { 1.0 } else { 1e-6 };
            let (mut yp, mut ym) = (vec![0.0; m], vec![0.0; m]);
            self.outputs_seeded(x, u, Some((line, h)), &mut yp);
            self.outputs_seeded(x, u, Some((line, -h)), &mut ym);
            for k in 0..m {
                column[k] = (yp[k] - ym[k]) / (2.0 * h);
            }
            return Ok(column);
        }
        match self.force_node(input)? {
            None => {
                let entry = self.input_entry(input);
                if entry >= u.len() {
                    return Ok(column);
                }
                let mut yp = vec![0.0; m];
                let mut ym = vec![0.0; m];
                let span = if self.linear {
                    // affine: the unit step from the origin, which rounds least
                    let (zero_x, mut e0) = (vec![0.0; x.len()], vec![0.0; u.len()]);
                    self.outputs(&zero_x, &e0, &mut ym);
                    e0[entry] = 1.0;
                    self.outputs(&zero_x, &e0, &mut yp);
                    1.0
                } else {
                    let h = 1e-6 * u[entry].abs().max(1e-3);
                    let (mut up, mut um) = (u.to_vec(), u.to_vec());
                    up[entry] += h;
                    um[entry] -= h;
                    self.outputs(x, &up, &mut yp);
                    self.outputs(x, &um, &mut ym);
                    2.0 * h
                };
                for k in 0..m {
                    column[k] = (yp[k] - ym[k]) / span;
                }
            }
            Some((node, sign)) => {
                let FlangeLocation::OnBody { body: b, ratio } = self.locations[node] else {
                    return Ok(column);
                };
                let ratio_of = |node: usize| match self.locations[node] {
                    FlangeLocation::OnBody { ratio, .. } => ratio,
                    FlangeLocation::Fixed => 0.0,
                };
                for (k, p) in self.resolved.iter().enumerate() {
                    if let ResolvedProbe::RigidForce { side_b, body, ratio_b } = p {
                        let m_b: f64 = self
                            .inertias
                            .iter()
                            .filter(|(nd, _)| side_b[*nd])
                            .map(|&(nd, j)| j * ratio_of(nd) * ratio_of(nd))
                            .sum();
                        let d_acc = if b == *body { sign * ratio * self.inv_mass[b] } else { 0.0 };
                        let d_q = if side_b[node] { sign * ratio } else { 0.0 };
                        column[k] = (m_b * d_acc - d_q) / ratio_b;
                    }
                }
            }
        }
        Ok(column)
    }

    /// The entry of the solver's input vector a signal input maps to: 0 for the source, 2 for
    /// the unit step; the length of u (none) for forces.
    fn input_entry(&self, input: &ExternalInput) -> usize {
        match input.kind {
            InputKind::Source => 0,
            InputKind::UnitStep => UNIT_STEP_ENTRY,
            _ => usize::MAX,
        }
    }

    /// The operating value of `input` in the model at input vector u: u₀ for the source, u₂ for
    /// the unit step, F for a constant force, 0 for an external force.
    pub fn input_value(&self, input: &ExternalInput, u: &[f64]) -> f64 {
        match &input.kind {
            InputKind::Source => u[0],
            InputKind::UnitStep => u.get(UNIT_STEP_ENTRY).copied().unwrap_or(0.0),
            InputKind::ConstantForce { value, .. } => *value,
            InputKind::Signal { value, .. } => *value,
            InputKind::FlangeForce { .. } => 0.0,
        }
    }

    /// What makes the model nonlinear, in words (empty for a linear model with affine outputs):
    /// a tangent spring, a saturating inductor, the PI controller's saturation, tachometer ripple.
    pub fn nonlinear_elements(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(c) = &self.circuit {
            if c.inductors.iter().any(|l| matches!(l, Inductor::Nonlinear { .. })) {
                out.push("the saturating inductor Φ = k₁·atan(k₂·i)".to_string());
            }
            if let Source::PiController { voltage_limit, .. } = c.source {
                out.push(format!(
                    "the PI controller's output saturation at ±{} V",
                    crate::params::fmt_num(voltage_limit)
                ));
            }
        }
        if !self.flow.linear {
            out.push("a nonlinear block (Product or Limiter)".to_string());
        }
        for c in &self.couplings {
            if c.law.is_some_and(|l| !l.is_linear()) {
                out.push(format!("the nonlinear spring {} (F = (w·K/π)·tan(π·δ/w))", c.name));
            }
        }
        if self
            .resolved
            .iter()
            .any(|p| matches!(p, ResolvedProbe::Tachometer { ripple, .. } if *ripple != 0.0))
        {
            out.push("the tachometer ripple u_t = k_t·ω·(1 + r/2·sin(n·φ))".to_string());
        }
        out
    }

    /// A flange of body `body` (its reference inertia's first flange), e.g. as the anchor of
    /// [`Self::static_equilibrium`]; `None` for an index out of range.
    pub fn body_flange(&self, body: usize) -> Option<FlangeId> {
        let name = &self.bodies.get(body)?.name;
        let (port, _) = self.port_nodes.get(name)?.first()?;
        self.flange(&format!("{name}.{port}")).ok()
    }
}
