//! A Simulink-style block diagram (Preparation 2, Task 2): integrators, gains and sums wired
//! by signals, evaluated in order each time the solver asks for ẋ. Knows nothing about motors;
//! [`motor_state_space`] wires the Preparation 1 state-space form with it:
//!
//! di/dt = (u_m − R·i − k_τ·ω)/L,   dω/dt = (k_τ·i − b·ω − T_load)/J.
//!
//! A block may read only signals that exist when it is added, so the blocks are in evaluation
//! order and there are no algebraic loops; feedback goes through integrators, whose inputs are
//! wired afterwards ([`Diagram::wire_integrator`]).

use crate::dual::{Dual, Real};
use crate::elements::StepSignal;
use crate::error::SimError;
use crate::solve::{Dynamics, N_INPUTS};
use std::sync::atomic::{AtomicU64, Ordering};

/// Handle of a signal (a block's output). Opaque: made by [`Diagram::add`] and accepted only by
/// the diagram that made it (another diagram's handle is an error, never an index).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Signal {
    diagram: u64,
    index: usize,
}

/// One block.
#[derive(Clone, Debug)]
pub enum Block {
    /// Output = ∫ input dt, starting at `initial`. Its output is a state.
    Integrator {
        /// Input signal (set with [`Diagram::wire_integrator`]).
        input: Option<Signal>,
        /// Initial value.
        initial: f64,
    },
    /// Output = gain·input.
    Gain {
        /// Gain.
        gain: f64,
        /// Input.
        input: Signal,
    },
    /// Output = Σ sign_k·input_k.
    Sum {
        /// (sign, input) pairs.
        terms: Vec<(f64, Signal)>,
    },
    /// The external step input u₀(t).
    Step,
    /// A constant.
    Constant(f64),
}

static NEXT_DIAGRAM: AtomicU64 = AtomicU64::new(1);

/// A block diagram: blocks in evaluation order (each block reads only integrator outputs and
/// blocks before it, so there are no algebraic loops).
#[derive(Clone, Debug)]
pub struct Diagram {
    id: u64,
    blocks: Vec<Block>,
    integrators: Vec<usize>,
    /// The step driving the `Step` block.
    pub step: StepSignal,
}

impl Diagram {
    /// An empty diagram driven by `step`.
    pub fn new(step: StepSignal) -> Self {
        Self {
            id: NEXT_DIAGRAM.fetch_add(1, Ordering::Relaxed),
            blocks: Vec::new(),
            integrators: Vec::new(),
            step,
        }
    }

    /// Checks that a signal belongs to this diagram and exists; its block index.
    fn check(&self, s: Signal, context: &str) -> Result<usize, SimError> {
        let element = || format!("{context}: signal #{}", s.index);
        if s.diagram != self.id {
            return Err(SimError::invalid_model(element(), "the signal belongs to another diagram"));
        }
        if s.index >= self.blocks.len() {
            return Err(SimError::invalid_model(
                element(),
                format!("out of range: the diagram has {} blocks", self.blocks.len()),
            ));
        }
        Ok(s.index)
    }

    /// Adds a block and returns its output signal. The signals it reads must be this diagram's
    /// (they then exist already, which keeps the blocks in evaluation order).
    pub fn add(&mut self, block: Block) -> Result<Signal, SimError> {
        let context = format!("block {}", self.blocks.len());
        match &block {
            Block::Integrator { input: Some(s), .. } | Block::Gain { input: s, .. } => {
                self.check(*s, &context)?;
            }
            Block::Sum { terms } => {
                for (_, s) in terms {
                    self.check(*s, &context)?;
                }
            }
            Block::Integrator { input: None, .. } | Block::Step | Block::Constant(_) => {}
        }
        if let Block::Integrator { .. } = block {
            self.integrators.push(self.blocks.len());
        }
        self.blocks.push(block);
        Ok(Signal {
            diagram: self.id,
            index: self.blocks.len() - 1,
        })
    }

    /// Connects the input of an integrator (allows feedback loops through integrators).
    pub fn wire_integrator(&mut self, integrator: Signal, input: Signal) -> Result<(), SimError> {
        let k = self.check(integrator, "wire_integrator")?;
        self.check(input, "wire_integrator")?;
        match &mut self.blocks[k] {
            Block::Integrator { input: i, .. } => {
                *i = Some(input);
                Ok(())
            }
            _ => Err(SimError::invalid_model(
                format!("block {k}"),
                "it is not an integrator, so it has no input to wire later",
            )),
        }
    }

    /// Checks that every integrator is wired.
    pub fn validate(&self) -> Result<(), SimError> {
        for &k in &self.integrators {
            if let Block::Integrator { input: None, .. } = self.blocks[k] {
                return Err(SimError::invalid_model(format!("block {k}"), "the integrator's input is not wired"));
            }
        }
        Ok(())
    }

    /// Index of an integrator's output in the state vector (`None` for other blocks and for
    /// another diagram's signal).
    pub fn state_index(&self, s: Signal) -> Option<usize> {
        let k = self.check(s, "state_index").ok()?;
        self.integrators.iter().position(|&i| i == k)
    }

    /// Initial state (integrator initial values).
    pub fn initial_state(&self) -> Vec<f64> {
        self.integrators
            .iter()
            .map(|&k| match self.blocks[k] {
                Block::Integrator { initial, .. } => initial,
                _ => 0.0,
            })
            .collect()
    }

    /// Evaluates all signals for states x and step value u0; returns the signal values, one
    /// per block in the order they were added.
    pub fn signals<T: Real>(&self, x: &[T], u0: T) -> Vec<T> {
        let mut v = vec![T::from(0.0); self.blocks.len()];
        for (s, &k) in self.integrators.iter().enumerate() {
            v[k] = x[s];
        }
        for (k, b) in self.blocks.iter().enumerate() {
            v[k] = match b {
                Block::Integrator { .. } => v[k],
                Block::Gain { gain, input } => T::from(*gain) * v[input.index],
                Block::Sum { terms } => {
                    let mut acc = T::from(0.0);
                    for (sgn, s) in terms {
                        acc += T::from(*sgn) * v[s.index];
                    }
                    acc
                }
                Block::Step => u0,
                Block::Constant(c) => T::from(*c),
            };
        }
        v
    }

    /// ẋ: each integrator's input (an unwired integrator does not move).
    fn eval<T: Real>(&self, x: &[T], u0: T, dx: &mut [T]) {
        let v = self.signals(x, u0);
        for (s, &k) in self.integrators.iter().enumerate() {
            dx[s] = match self.blocks[k] {
                Block::Integrator { input: Some(i), .. } => v[i.index],
                _ => T::from(0.0),
            };
        }
    }
}

impl Dynamics for Diagram {
    fn n(&self) -> usize {
        self.integrators.len()
    }
    fn input(&self, t: f64) -> [f64; N_INPUTS] {
        [self.step.at(t), 1.0, 1.0]
    }
    fn step_time(&self) -> f64 {
        self.step.time
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.eval(x, u[0], dx)
    }
    fn rhs_dual(&self, x: &[Dual], u: &[Dual], dx: &mut [Dual]) {
        self.eval(x, u[0], dx)
    }
    fn is_linear(&self) -> bool {
        true
    }
}

/// Constants of the Preparation 1 motor model.
#[derive(Clone, Copy, Debug)]
pub struct MotorConstants {
    /// R [Ω].
    pub resistance: f64,
    /// L [H].
    pub inductance: f64,
    /// k_τ [N·m/A].
    pub torque_constant: f64,
    /// J [kg·m²].
    pub inertia: f64,
    /// b [N·m·s/rad].
    pub friction: f64,
}

/// Outputs of [`motor_state_space`].
#[derive(Clone, Debug)]
pub struct MotorDiagram {
    /// The diagram (states: i, ω).
    pub diagram: Diagram,
    /// Current signal.
    pub current: Signal,
    /// Speed signal.
    pub speed: Signal,
}

/// Wires the Preparation 1 state-space form from blocks, driven by the voltage step `step`.
/// `lock_shaft` multiplies ω by zero in the back-EMF and the speed integrator (Task 2 hint: "by
/// multiplying ω by zero the axle is fixed").
pub fn motor_state_space(c: MotorConstants, step: StepSignal, lock_shaft: bool) -> Result<MotorDiagram, SimError> {
    let mut d = Diagram::new(step);
    let i = d.add(Block::Integrator { input: None, initial: 0.0 })?;
    let w = d.add(Block::Integrator { input: None, initial: 0.0 })?;
    let u = d.add(Block::Step)?;
    let lock = if lock_shaft { 0.0 } else { 1.0 };
    let w_eff = d.add(Block::Gain { gain: lock, input: w })?;
    let ri = d.add(Block::Gain {
        gain: c.resistance,
        input: i,
    })?;
    let kw = d.add(Block::Gain {
        gain: c.torque_constant,
        input: w_eff,
    })?;
    let u_l = d.add(Block::Sum {
        terms: vec![(1.0, u), (-1.0, ri), (-1.0, kw)],
    })?;
    let di = d.add(Block::Gain {
        gain: 1.0 / c.inductance,
        input: u_l,
    })?;
    d.wire_integrator(i, di)?;
    let torque = d.add(Block::Gain {
        gain: c.torque_constant,
        input: i,
    })?;
    let fric = d.add(Block::Gain {
        gain: c.friction,
        input: w,
    })?;
    let load = d.add(Block::Constant(0.0))?;
    let net = d.add(Block::Sum {
        terms: vec![(1.0, torque), (-1.0, fric), (-1.0, load)],
    })?;
    let dw = d.add(Block::Gain {
        gain: 1.0 / c.inertia,
        input: net,
    })?;
    let dw_eff = d.add(Block::Gain { gain: lock, input: dw })?;
    d.wire_integrator(w, dw_eff)?;
    Ok(MotorDiagram {
        diagram: d,
        current: i,
        speed: w,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::InvalidConfig;

    fn step() -> StepSignal {
        StepSignal {
            before: 0.0,
            after: 1.0,
            time: 0.0,
        }
    }

    fn element(e: SimError) -> String {
        match e {
            SimError::Invalid(InvalidConfig::Model { element, .. }) => element,
            e => panic!("{e}"),
        }
    }

    #[test]
    fn signals_of_another_diagram_and_unwired_integrators_are_errors() {
        let mut a = Diagram::new(step());
        let mut b = Diagram::new(step());
        let sa = a.add(Block::Step).unwrap();
        let ib = b.add(Block::Integrator { input: None, initial: 0.0 }).unwrap();
        assert_eq!(
            element(b.add(Block::Gain { gain: 2.0, input: sa }).unwrap_err()),
            "block 1: signal #0"
        );
        assert!(b.wire_integrator(ib, sa).is_err());
        assert!(element(b.validate().unwrap_err()).contains("block 0"));
        let g = b.add(Block::Gain { gain: -1.0, input: ib }).unwrap();
        assert!(element(b.wire_integrator(g, ib).unwrap_err()).contains("block 1"));
        b.wire_integrator(ib, g).unwrap();
        b.validate().unwrap();
        assert_eq!(b.state_index(ib), Some(0));
        assert_eq!(b.state_index(g), None);
        assert_eq!(b.state_index(sa), None);
        // ẋ = −x
        let (am, bm) = b.jacobians(&[1.0], &b.input(1.0));
        assert_eq!((am[(0, 0)], bm[(0, 0)]), (-1.0, 0.0));
    }

    #[test]
    fn the_motor_diagram_has_the_preparation_1_jacobians() {
        let c = MotorConstants {
            resistance: 1.15,
            inductance: 3.39e-3,
            torque_constant: 0.056,
            inertia: 3.88e-5,
            friction: 3e-5,
        };
        let d = motor_state_space(c, step(), false).unwrap();
        assert_eq!(d.diagram.state_index(d.current), Some(0));
        assert_eq!(d.diagram.state_index(d.speed), Some(1));
        let (a, b) = d.diagram.jacobians(&[0.0, 0.0], &d.diagram.input(1.0));
        let l = c.inductance;
        let expected = [
            [-c.resistance / l, -c.torque_constant / l],
            [c.torque_constant / c.inertia, -c.friction / c.inertia],
        ];
        for r in 0..2 {
            for k in 0..2 {
                assert!((a[(r, k)] - expected[r][k]).abs() <= 1e-12 * expected[r][k].abs(), "A[{r},{k}]");
            }
        }
        assert!((b[(0, 0)] - 1.0 / l).abs() < 1e-12 / l && b[(1, 0)] == 0.0 && b[(0, 1)] == 0.0);
    }
}
