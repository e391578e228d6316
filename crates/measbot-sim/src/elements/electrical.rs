//! Electrical elements of the motor circuit (Modelica.Electrical.Analog): sources, resistor,
//! inductor, the rotational EMF (gyrator) and the ground. The lab's motor is one series loop
//! (Figure 1.5): source → R_r → R_I → l_I → EMF, so the loop current i is shared by all.
//!
//! The structs hold parameters only; the loop is formed by connecting their pins `p` and `n` in a
//! [`crate::compose::Network`]. Modelica's sign convention: a component's current flows from `p`
//! to `n` through it, its voltage is v = v_p − v_n.

use crate::dual::Real;

/// A step from `before` to `after` at time `time` [s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSignal {
    /// Value for t < time.
    pub before: f64,
    /// Value for t ≥ time.
    pub after: f64,
    /// Step time [s].
    pub time: f64,
}

impl StepSignal {
    /// Value at time t.
    pub fn at(&self, t: f64) -> f64 {
        if t < self.time {
            self.before
        } else {
            self.after
        }
    }
}

/// What drives the loop, between its pins `p` and `n` (the loop current i leaves through `p`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// Ideal voltage source u_m(t) [V] (Modelica `SignalVoltage` with `Step`).
    Voltage(StepSignal),
    /// Ideal current source i(t) [A]: the loop current is imposed (no inductance allowed).
    Current(StepSignal),
    /// PI current controller (section 1.2.1) acting as a voltage source:
    /// u = sat(K_p·e + K_i·z, ±u_max), e = i_ref − i, ż = e + (u − u_unsat)/K_p (back-calculation anti-windup).
    PiController {
        /// Current reference i_ref(t) [A].
        reference: StepSignal,
        /// K_p [V/A].
        kp: f64,
        /// K_i [V/(A·s)].
        ki: f64,
        /// Output saturation u_max [V].
        voltage_limit: f64,
    },
    /// Ideal voltage source set by a signal (`Sources.SignalVoltage`, input `v`): u = v.
    SignalVoltage,
    /// Ideal current source set by a signal (`Sources.SignalCurrent`, input `i`): the loop
    /// current is the signal (no inductance allowed, as for [`Source::Current`]).
    SignalCurrent,
}

impl Source {
    /// The step signal (voltage, current or reference); zero for the signal-driven sources,
    /// whose value comes from their input.
    pub fn signal(&self) -> StepSignal {
        match *self {
            Source::Voltage(s) | Source::Current(s) => s,
            Source::PiController { reference, .. } => reference,
            Source::SignalVoltage | Source::SignalCurrent => StepSignal {
                before: 0.0,
                after: 0.0,
                time: 0.0,
            },
        }
    }

    /// Whether the source imposes the loop current (an ideal current source).
    pub fn imposes_current(&self) -> bool {
        matches!(self, Source::Current(_) | Source::SignalCurrent)
    }
}

/// Resistor (Modelica `Resistor`) between `p` and `n`: u = R·i.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resistor {
    /// R [Ω].
    pub resistance: f64,
}

/// Inductor: u_L = L·di_L/dt (linear) or the saturating coil of seed 001, Session 1
/// exercise 5, relation (1): Φ = k₁·atan(k₂·i_L) and dΦ/dt = k₃·u_L (the text extraction lost
/// the dot over the second Φ). So u_L = (1/k₃)·dΦ/dt = L(i_L)·di_L/dt with the incremental
/// inductance L(i) = k₁k₂/(k₃·(1 + (k₂i)²)); at the lab's k₃ = 1 that is k₁k₂/(1 + (k₂i)²).
#[derive(Clone, Debug)]
pub enum Inductor {
    /// Constant inductance L [H].
    Linear {
        /// Name.
        name: String,
        /// L [H].
        inductance: f64,
    },
    /// Φ = k₁·atan(k₂·i_L), dΦ/dt = k₃·u_L (seed 001, Session 1 exercise 5).
    Nonlinear {
        /// Name.
        name: String,
        /// k₁ [Wb].
        k1: f64,
        /// k₂ [1/A].
        k2: f64,
        /// k₃ [1]: dΦ/dt = k₃·u_L, so a larger k₃ means a smaller voltage for the same flux change.
        k3: f64,
    },
}

impl Inductor {
    /// Incremental inductance L(i) = u_L/(di_L/dt) [H]: the constant L, or for the saturating coil
    /// (1/k₃)·dΦ/di = k₁k₂/(k₃·(1 + (k₂i)²)).
    pub fn inductance<T: Real>(&self, current: T) -> T {
        match self {
            Inductor::Linear { inductance, .. } => T::from(*inductance),
            Inductor::Nonlinear { k1, k2, k3, .. } => {
                let x = T::from(*k2) * current;
                T::from(k1 * k2 / k3) / (T::from(1.0) + x * x)
            }
        }
    }

    /// Flux linkage Φ(i) [Wb]: L·i for the linear coil, k₁·atan(k₂·i) for the saturating one
    /// (seed 001, relation (1)); dΦ/di = k₃·L(i).
    pub fn flux(&self, current: f64) -> f64 {
        match self {
            Inductor::Linear { inductance, .. } => inductance * current,
            Inductor::Nonlinear { k1, k2, .. } => k1 * (k2 * current).atan(),
        }
    }

    /// Magnetic energy stored at current i [J]: the work ∫ i·u_L dt done on the coil from i = 0,
    /// ½·L·i² for the linear one, ∫ i dΦ/k₃ for the saturating one.
    pub fn energy(&self, current: f64) -> f64 {
        match self {
            Inductor::Linear { inductance, .. } => 0.5 * inductance * current * current,
            Inductor::Nonlinear { k1, k2, k3, .. } => {
                // ∫₀^i i'·k₁k₂/(k₃·(1+(k₂i')²)) di' = (k₁/(2k₂k₃))·ln(1+(k₂i)²)
                k1 / (2.0 * k2 * k3) * (1.0 + (k2 * current).powi(2)).ln()
            }
        }
    }

    /// Name.
    pub fn name(&self) -> &str {
        match self {
            Inductor::Linear { name, .. } | Inductor::Nonlinear { name, .. } => name,
        }
    }
}

/// Rotational EMF (Modelica `RotationalEMF`, a gyrator) with pins `p`, `n` and the rotor
/// `flange`: U = k_τ·ω between the pins, τ = k_τ·i on the flange (i from `p` to `n`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Emf {
    /// k_τ [N·m/A] = [V·s/rad].
    pub constant: f64,
}

/// The electrical ground (Modelica `Ground`, pin `p`): v = 0. Optional for the composer (a
/// single series loop has no other node potentials to fix), allowed for Modelica models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ground;
