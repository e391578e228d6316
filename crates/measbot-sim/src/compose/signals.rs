//! Step 4b, the signal flow: the block diagram's lines (signal nodes) each driven by exactly one
//! output — a block's `y`, a sensor's output or a current sensor's `i` — and read by inputs;
//! the drivers sorted so that each is computed after everything it reads at the same instant
//! (a Simulink-style evaluation order). A cycle through blocks that feed through (gains, sums,
//! limiters, …) is an algebraic loop, refused with the lines it runs through; integrators and
//! strictly proper transfer functions break loops, as in Simulink.
//!
//! The blocks' states follow the physical ones: an integrator's output y (der(y) = k·u) and a
//! transfer function's x_scaled (MSL's controller canonical form, see
//! [`crate::elements::blocks`]). Step blocks read the unit step u₂ = H(t − t_s) of the input
//! vector and constants u₁ ≡ 1, so a linear diagram keeps ẋ = A·x + B·u exact.

use super::netlist::Netlist;
use super::rigid::{FlangeLocation, RigidBodies};
use super::states::{LoopCircuit, StateInfo, StateRole};
use crate::elements::blocks::transfer_function_constants;
use crate::elements::{Block, SignalDirection, Source};
use crate::error::SimError;

/// How one signal value is computed.
#[derive(Clone, Debug)]
pub(crate) enum Op {
    /// y = k·u.
    Gain { k: f64, u: usize },
    /// y = Σ k_j·u_j.
    Sum { terms: Vec<(f64, usize)> },
    /// y = u1·u2.
    Product { u1: usize, u2: usize },
    /// y = sin(u).
    Sin { u: usize },
    /// y = offset·u₁ + height·u₂ (u₁ ≡ 1, u₂ the unit step).
    Source { offset: f64, height: f64 },
    /// y = clamp(u, lo, hi).
    Limiter { lo: f64, hi: f64, u: usize },
    /// y = x[state].
    State { state: usize },
    /// y = Σ c_k·x[first + k]/a_end + d·u.
    TransferOutput {
        first: usize,
        c: Vec<f64>,
        a_end: f64,
        d: f64,
        u: usize,
    },
    /// A flange's position (velocity = false) or velocity.
    Motion { location: FlangeLocation, velocity: bool },
    /// sign·(loop current).
    LoopCurrent { sign: f64 },
}

/// One computed signal: its value goes to signal node `out`.
#[derive(Clone, Debug)]
pub(crate) struct FlowStep {
    pub out: usize,
    pub op: Op,
}

/// An integrator's state equation der(x[state]) = k·u.
#[derive(Clone, Debug)]
pub(crate) struct IntegratorState {
    pub state: usize,
    pub k: f64,
    pub u: usize,
}

/// A transfer function's state equations: der(x₁) = (−Σ a_k·x_k + a_end·u)/a₁ over
/// a[2:na], der(x_k) = x_{k−1}.
#[derive(Clone, Debug)]
pub(crate) struct TransferStates {
    pub first: usize,
    /// a[2:na].
    pub tail: Vec<f64>,
    pub a1: f64,
    pub a_end: f64,
    pub u: usize,
}

/// The composed signal flow.
#[derive(Clone, Debug, Default)]
pub(crate) struct SignalFlow {
    /// Number of signal nodes (the length of the value vector).
    pub n_values: usize,
    /// The drivers in evaluation order.
    pub steps: Vec<FlowStep>,
    pub integrators: Vec<IntegratorState>,
    pub transfers: Vec<TransferStates>,
    /// (where, node, signal node) of each signal-driven torque or force.
    pub forces: Vec<(FlangeLocation, usize, usize)>,
    /// The common step time of the Step blocks [s], when one steps after t = 0.
    pub step_time: Option<f64>,
    /// Initial values of the block states (y_start of integrators; 0 for x_scaled).
    pub initial: Vec<(usize, f64)>,
    /// Whether every block is linear.
    pub linear: bool,
}

/// Builds the signal flow; block states are appended to `states`.
pub(crate) fn compose(
    list: &Netlist,
    rigid: &RigidBodies,
    circuit: Option<&LoopCircuit>,
    states: &mut Vec<StateInfo>,
) -> Result<SignalFlow, SimError> {
    let n_values = list.signal_nodes.len();
    let mut flow = SignalFlow {
        n_values,
        linear: true,
        ..SignalFlow::default()
    };
    if n_values == 0 {
        return Ok(flow);
    }
    let line = |node: usize| -> String {
        list.signal_nodes[node]
            .ports
            .iter()
            .map(|(p, _)| p.as_str())
            .collect::<Vec<_>>()
            .join(" — ")
    };
    // every line needs exactly one driving output
    for (node, n) in list.signal_nodes.iter().enumerate() {
        let outputs: Vec<&str> = n
            .ports
            .iter()
            .filter(|(_, d)| *d == SignalDirection::Output)
            .map(|(p, _)| p.as_str())
            .collect();
        if outputs.len() > 1 {
            return Err(SimError::invalid_model(
                outputs.join(", "),
                format!(
                    "{} outputs drive one line ({}): a line has exactly one output",
                    outputs.len(),
                    line(node)
                ),
            ));
        }
        if outputs.is_empty() {
            let inputs: Vec<&str> = n.ports.iter().map(|(p, _)| p.as_str()).collect();
            return Err(SimError::invalid_model(
                inputs.join(", "),
                if inputs.len() == 1 {
                    "this input is not connected to any output: connect it to a block's y or a sensor".to_string()
                } else {
                    "no output drives this line of inputs: connect one output to it".to_string()
                },
            ));
        }
    }
    // the drivers, each with the lines it reads at the same instant
    struct Driver {
        name: String,
        out: usize,
        op: Op,
        reads: Vec<usize>,
    }
    let mut drivers: Vec<Driver> = Vec::new();
    for b in &list.blocks {
        if let Some(problem) = b.block.check() {
            return Err(SimError::invalid_model(&b.name, problem));
        }
        if !b.block.is_linear() {
            flow.linear = false;
        }
        let u = |k: usize| b.inputs[k];
        let Some(out) = b.output else {
            continue; // a scope: a sink
        };
        let (op, reads) = match &b.block {
            Block::Gain { k } => (Op::Gain { k: *k, u: u(0) }, vec![u(0)]),
            Block::Add { k1, k2 } => (
                Op::Sum {
                    terms: vec![(*k1, u(0)), (*k2, u(1))],
                },
                vec![u(0), u(1)],
            ),
            Block::Add3 { k1, k2, k3 } => (
                Op::Sum {
                    terms: vec![(*k1, u(0)), (*k2, u(1)), (*k3, u(2))],
                },
                vec![u(0), u(1), u(2)],
            ),
            Block::Feedback => (
                Op::Sum {
                    terms: vec![(1.0, u(0)), (-1.0, u(1))],
                },
                vec![u(0), u(1)],
            ),
            Block::Product => (Op::Product { u1: u(0), u2: u(1) }, vec![u(0), u(1)]),
            Block::Sin => (Op::Sin { u: u(0) }, vec![u(0)]),
            Block::Constant { k } => (Op::Source { offset: *k, height: 0.0 }, vec![]),
            Block::Step {
                height,
                offset,
                start_time,
            } => {
                if *start_time <= 0.0 {
                    (
                        Op::Source {
                            offset: offset + height,
                            height: 0.0,
                        },
                        vec![],
                    )
                } else {
                    match flow.step_time {
                        Some(t) if t != *start_time => {
                            return Err(SimError::invalid_model(
                                &b.name,
                                format!(
                                    "its startTime {start_time} s differs from another Step's {t} s: measbot steps every input of a model at one time (give the Steps one startTime)"
                                ),
                            ))
                        }
                        _ => flow.step_time = Some(*start_time),
                    }
                    (
                        Op::Source {
                            offset: *offset,
                            height: *height,
                        },
                        vec![],
                    )
                }
            }
            Block::Limiter { u_max, u_min } => (
                Op::Limiter {
                    lo: *u_min,
                    hi: *u_max,
                    u: u(0),
                },
                vec![u(0)],
            ),
            Block::Integrator { k, y_start } => {
                states.push(StateInfo {
                    name: format!("{}.y", b.name),
                    unit: "",
                    role: StateRole::Block,
                    reason: format!("output of the integrator {} (der(y) = k·u)", b.name),
                });
                let state = states.len() - 1;
                flow.integrators.push(IntegratorState { state, k: *k, u: u(0) });
                flow.initial.push((state, *y_start));
                (Op::State { state }, vec![])
            }
            Block::TransferFunction { b: num, a } => {
                let (bb, d, a_end) = transfer_function_constants(num, a);
                let nx = a.len() - 1;
                let first = states.len();
                for k in 0..nx {
                    states.push(StateInfo {
                        name: format!("{}.x_scaled[{}]", b.name, k + 1),
                        unit: "",
                        role: StateRole::Block,
                        reason: format!(
                            "state {} of {} of the transfer function {} in controller canonical form (MSL's x_scaled = a_end·x)",
                            k + 1,
                            nx,
                            b.name
                        ),
                    });
                    flow.initial.push((first + k, 0.0));
                }
                if nx > 0 {
                    flow.transfers.push(TransferStates {
                        first,
                        tail: a[1..].to_vec(),
                        a1: a[0],
                        a_end,
                        u: u(0),
                    });
                }
                let c = (1..a.len()).map(|k| bb[k] - d * a[k]).collect();
                let reads = if d != 0.0 { vec![u(0)] } else { vec![] };
                (
                    Op::TransferOutput {
                        first,
                        c,
                        a_end,
                        d,
                        u: u(0),
                    },
                    reads,
                )
            }
            Block::Scope => continue,
        };
        drivers.push(Driver {
            name: b.name.clone(),
            out,
            op,
            reads,
        });
    }
    for s in &list.sensors {
        drivers.push(Driver {
            name: s.name.clone(),
            out: s.output,
            op: Op::Motion {
                location: rigid.locations[s.node],
                velocity: s.velocity,
            },
            reads: vec![],
        });
    }
    for e in &list.electrical {
        if let super::netlist::ElectricalKind::CurrentSensor(out) = e.kind {
            let Some(c) = circuit else {
                return Err(SimError::invalid_model(&e.name, "the current sensor is in no electrical loop"));
            };
            let sign = c.current_sensors.iter().find(|(o, _)| *o == out).map(|s| s.1).unwrap_or(1.0);
            // under a signal-driven current source the loop current is that source's input
            let reads = match (c.source, c.source_input) {
                (Source::SignalCurrent, Some(input)) => vec![input],
                _ => vec![],
            };
            drivers.push(Driver {
                name: e.name.clone(),
                out,
                op: Op::LoopCurrent { sign },
                reads,
            });
        }
    }
    // topological order over the lines: a driver is ready when every line it reads is computed
    let mut driver_of = vec![usize::MAX; n_values];
    for (k, d) in drivers.iter().enumerate() {
        driver_of[d.out] = k;
    }
    let mut mark = vec![0u8; drivers.len()]; // 0 new, 1 on the stack, 2 done
    let mut order = Vec::with_capacity(drivers.len());
    for start in 0..drivers.len() {
        if mark[start] != 0 {
            continue;
        }
        // iterative depth-first search, keeping the path for the message
        let mut path: Vec<(usize, usize)> = vec![(start, 0)];
        mark[start] = 1;
        while let Some(&(k, next)) = path.last() {
            if next < drivers[k].reads.len() {
                if let Some(top) = path.last_mut() {
                    top.1 += 1;
                }
                let j = driver_of[drivers[k].reads[next]];
                if j == usize::MAX {
                    continue; // checked above: every read line has a driver
                }
                match mark[j] {
                    0 => {
                        mark[j] = 1;
                        path.push((j, 0));
                    }
                    1 => {
                        let from = path.iter().position(|&(p, _)| p == j).unwrap_or(0);
                        let mut names: Vec<&str> = path[from..].iter().map(|&(p, _)| drivers[p].name.as_str()).collect();
                        names.push(drivers[j].name.as_str());
                        return Err(SimError::invalid_model(
                            names.join(" → "),
                            "an algebraic loop: these blocks feed through each other at the same instant with no integrator in between (add an integrator or a transfer function with more poles than zeros, or remove the loop)",
                        ));
                    }
                    _ => {}
                }
            } else {
                mark[k] = 2;
                order.push(k);
                path.pop();
            }
        }
    }
    let mut drivers: Vec<Option<Driver>> = drivers.into_iter().map(Some).collect();
    for k in order {
        if let Some(d) = drivers[k].take() {
            flow.steps.push(FlowStep { out: d.out, op: d.op });
        }
    }
    for f in &list.signal_forces {
        flow.forces.push((rigid.locations[f.node], f.node, f.input));
    }
    Ok(flow)
}
