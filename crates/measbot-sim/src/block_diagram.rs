//! A Simulink-style block diagram (Preparation 2, Task 2): integrators, gains and sums wired
//! by signals, evaluated in order each time the solver asks for ẋ. Knows nothing about motors;
//! [`motor_state_space`] wires the Preparation 1 state-space form with it:
//!
//! di/dt = (u_m − R·i − k_τ·ω)/L,   dω/dt = (k_τ·i − b·ω − T_load)/J.

use crate::dual::{Dual, Real};
use crate::error::SimError;
use crate::solve::{Dynamics, N_INPUTS};
use nalgebra::DMatrix;

/// Index of a signal (a block's output).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Signal(pub usize);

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

/// A block diagram: blocks in evaluation order (each block reads only integrator outputs and
/// blocks before it, so there are no algebraic loops).
#[derive(Clone, Debug)]
pub struct Diagram {
    blocks: Vec<Block>,
    integrators: Vec<usize>,
    /// The step driving the `Step` block: (before, after, time).
    pub step: (f64, f64, f64),
}

impl Diagram {
    /// An empty diagram driven by a step from `before` to `after` at `time`.
    pub fn new(before: f64, after: f64, time: f64) -> Self {
        Self {
            blocks: Vec::new(),
            integrators: Vec::new(),
            step: (before, after, time),
        }
    }

    /// Adds a block and returns its output signal.
    pub fn add(&mut self, block: Block) -> Signal {
        if let Block::Integrator { .. } = block {
            self.integrators.push(self.blocks.len());
        }
        self.blocks.push(block);
        Signal(self.blocks.len() - 1)
    }

    /// Connects the input of an integrator (allows feedback loops through integrators).
    pub fn wire_integrator(&mut self, integrator: Signal, input: Signal) {
        if let Block::Integrator { input: i, .. } = &mut self.blocks[integrator.0] {
            *i = Some(input);
        }
    }

    /// Checks that every block reads only integrators or earlier blocks, and every integrator is wired.
    pub fn validate(&self) -> Result<(), SimError> {
        for (k, b) in self.blocks.iter().enumerate() {
            let ok = |s: &Signal| s.0 < k || matches!(self.blocks[s.0], Block::Integrator { .. });
            let fine = match b {
                Block::Integrator { input, .. } => input.is_some(),
                Block::Gain { input, .. } => ok(input),
                Block::Sum { terms } => terms.iter().all(|(_, s)| ok(s)),
                _ => true,
            };
            if !fine {
                return Err(SimError::invalid_model(
                    format!("block {k}"),
                    "it has an unwired input or is in an algebraic loop",
                ));
            }
        }
        Ok(())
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

    /// Evaluates all signals for states x and step value u0; returns the signal values.
    pub fn signals<T: Real>(&self, x: &[T], u0: T) -> Vec<T> {
        let mut v = vec![T::from(0.0); self.blocks.len()];
        for (s, &k) in self.integrators.iter().enumerate() {
            v[k] = x[s];
        }
        for (k, b) in self.blocks.iter().enumerate() {
            v[k] = match b {
                Block::Integrator { .. } => v[k],
                Block::Gain { gain, input } => T::from(*gain) * v[input.0],
                Block::Sum { terms } => {
                    let mut acc = T::from(0.0);
                    for (sgn, s) in terms {
                        acc += T::from(*sgn) * v[s.0];
                    }
                    acc
                }
                Block::Step => u0,
                Block::Constant(c) => T::from(*c),
            };
        }
        v
    }

    fn eval<T: Real>(&self, x: &[T], u0: T, dx: &mut [T]) {
        let v = self.signals(x, u0);
        for (s, &k) in self.integrators.iter().enumerate() {
            if let Block::Integrator { input: Some(i), .. } = self.blocks[k] {
                dx[s] = v[i.0];
            }
        }
    }
}

impl Dynamics for Diagram {
    fn n(&self) -> usize {
        self.integrators.len()
    }
    fn input(&self, t: f64) -> [f64; N_INPUTS] {
        [if t < self.step.2 { self.step.0 } else { self.step.1 }, 1.0]
    }
    fn step_time(&self) -> f64 {
        self.step.2
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.eval(x, u[0], dx)
    }
    fn jac_vec(&self, x: &[f64], u: &[f64], v: &[f64], out: &mut [f64]) {
        let xd: Vec<Dual> = x.iter().zip(v).map(|(&a, &b)| Dual::new(a, b)).collect();
        let mut dd = vec![Dual::from(0.0); x.len()];
        self.eval(&xd, Dual::from(u[0]), &mut dd);
        for (o, d) in out.iter_mut().zip(dd) {
            *o = d.d;
        }
    }
    fn jacobians(&self, x: &[f64], u: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = x.len();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, N_INPUTS);
        let mut e = vec![0.0; n];
        let mut col = vec![0.0; n];
        for j in 0..n {
            e.fill(0.0);
            e[j] = 1.0;
            self.jac_vec(x, u, &e, &mut col);
            a.set_column(j, &nalgebra::DVector::from_column_slice(&col));
        }
        let xd: Vec<Dual> = x.iter().map(|&a| Dual::from(a)).collect();
        let mut dd = vec![Dual::from(0.0); n];
        self.eval(&xd, Dual::new(u[0], 1.0), &mut dd);
        for k in 0..n {
            b[(k, 0)] = dd[k].d;
        }
        (a, b)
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

/// Wires the Preparation 1 state-space form from blocks. `lock_shaft` multiplies ω by zero in
/// the back-EMF and the speed integrator (Task 2 hint: "by multiplying ω by zero the axle is fixed").
pub fn motor_state_space(c: MotorConstants, step: (f64, f64, f64), lock_shaft: bool) -> MotorDiagram {
    let mut d = Diagram::new(step.0, step.1, step.2);
    let i = d.add(Block::Integrator { input: None, initial: 0.0 });
    let w = d.add(Block::Integrator { input: None, initial: 0.0 });
    let u = d.add(Block::Step);
    let lock = if lock_shaft { 0.0 } else { 1.0 };
    let w_eff = d.add(Block::Gain { gain: lock, input: w });
    let ri = d.add(Block::Gain {
        gain: c.resistance,
        input: i,
    });
    let kw = d.add(Block::Gain {
        gain: c.torque_constant,
        input: w_eff,
    });
    let u_l = d.add(Block::Sum {
        terms: vec![(1.0, u), (-1.0, ri), (-1.0, kw)],
    });
    let di = d.add(Block::Gain {
        gain: 1.0 / c.inductance,
        input: u_l,
    });
    d.wire_integrator(i, di);
    let torque = d.add(Block::Gain {
        gain: c.torque_constant,
        input: i,
    });
    let fric = d.add(Block::Gain {
        gain: c.friction,
        input: w,
    });
    let load = d.add(Block::Constant(0.0));
    let net = d.add(Block::Sum {
        terms: vec![(1.0, torque), (-1.0, fric), (-1.0, load)],
    });
    let dw = d.add(Block::Gain {
        gain: 1.0 / c.inertia,
        input: net,
    });
    let dw_eff = d.add(Block::Gain { gain: lock, input: dw });
    d.wire_integrator(w, dw_eff);
    MotorDiagram {
        diagram: d,
        current: i,
        speed: w,
    }
}
