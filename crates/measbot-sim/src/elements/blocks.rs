//! Signal blocks (Modelica.Blocks) and the parts that join signals to the physical domains:
//! sensors (a flange's angle or speed, a loop's current → a signal) and signal-driven sources
//! (a signal → a torque or force on a flange; `SignalVoltage`, `SignalCurrent` are
//! [`crate::elements::Source`]s). A block diagram is components like any other: their ports are
//! signal inputs and outputs ([`crate::elements::PortKind::Signal`]), connected in a
//! [`crate::compose::Network`] and composed by the one composer (`compose::signals`).
//!
//! Each block's equations are MSL 4.0's, in MSL's parameter names:
//!
//! * `Continuous.Integrator`: der(y) = k·u, y(0) = y_start.
//! * `Math.Gain`: y = k·u. `Math.Add`: y = k1·u1 + k2·u2. `Math.Add3`: y = k1·u1 + k2·u2 + k3·u3.
//!   `Math.Feedback`: y = u1 − u2. `Math.Product`: y = u1·u2. `Math.Sin`: y = sin(u).
//! * `Sources.Constant`: y = k. `Sources.Step`: y = offset + (if time < startTime then 0 else height).
//! * `Nonlinear.Limiter`: y = uMax if u > uMax, uMin if u < uMin, else u.
//! * `Continuous.TransferFunction` y/u = b(s)/a(s) in controller canonical form, scaled by
//!   a_end = a[na] (MSL's x_scaled): der(x₁) = (−a[2:na]·x + a_end·u)/a[1],
//!   der(x_k) = x_{k−1}, y = (bb[2:na] − d·a[2:na])·x/a_end + d·u with bb = b padded in front
//!   with zeros to length na and d = bb[1]/a[1].

use super::mechanical::Domain;

/// A signal block of Modelica.Blocks (plus measbot's `Scope`, a plotting sink).
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// `Continuous.Integrator`: der(y) = k·u, y(0) = y_start. Its output is a state.
    Integrator {
        /// k [1].
        k: f64,
        /// y(0).
        y_start: f64,
    },
    /// `Math.Gain`: y = k·u.
    Gain {
        /// k.
        k: f64,
    },
    /// `Math.Add`: y = k1·u1 + k2·u2 (the signs of a Simulink sum).
    Add {
        /// k1.
        k1: f64,
        /// k2.
        k2: f64,
    },
    /// `Math.Add3`: y = k1·u1 + k2·u2 + k3·u3.
    Add3 {
        /// k1.
        k1: f64,
        /// k2.
        k2: f64,
        /// k3.
        k3: f64,
    },
    /// `Math.Feedback`: y = u1 − u2.
    Feedback,
    /// `Math.Product`: y = u1·u2.
    Product,
    /// `Math.Sin`: y = sin(u) (u in rad; the tachometer's ripple sin(n·φ)).
    Sin,
    /// `Sources.Constant`: y = k.
    Constant {
        /// k.
        k: f64,
    },
    /// `Sources.Step`: y = offset + (if time < startTime then 0 else height).
    Step {
        /// height.
        height: f64,
        /// offset.
        offset: f64,
        /// startTime [s].
        start_time: f64,
    },
    /// `Nonlinear.Limiter`: y = clamp(u, uMin, uMax).
    Limiter {
        /// uMax.
        u_max: f64,
        /// uMin.
        u_min: f64,
    },
    /// `Continuous.TransferFunction`: y(s)/u(s) = b(s)/a(s), coefficients from the highest power
    /// of s down (2·s + 3 is {2, 3}); states x_scaled in controller canonical form.
    TransferFunction {
        /// Numerator b.
        b: Vec<f64>,
        /// Denominator a.
        a: Vec<f64>,
    },
    /// `Measbot.Scope`: plots its input (a sink; no equation).
    Scope,
}

/// Direction of a signal port.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SignalDirection {
    /// `RealInput`: reads the line it is connected to.
    Input,
    /// `RealOutput`: drives every input on its line.
    Output,
}

/// A sensor on a flange (Modelica.Mechanics.*.Sensors): outputs the flange's position or
/// velocity as a signal; exerts no force (flange.tau = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionSensor {
    /// Rotational (`AngleSensor` φ, `SpeedSensor` ω) or translational (`PositionSensor` s,
    /// `SpeedSensor` v).
    pub domain: Domain,
    /// Velocity (true) or position (false).
    pub velocity: bool,
}

impl MotionSensor {
    /// MSL's name of the output port (`phi`, `w`, `s`, `v`).
    pub fn output(&self) -> &'static str {
        match (self.domain, self.velocity) {
            (Domain::Rotational, false) => "phi",
            (Domain::Rotational, true) => "w",
            (Domain::Translational, false) => "s",
            (Domain::Translational, true) => "v",
        }
    }
    /// Unit of the measured quantity.
    pub fn unit(&self) -> &'static str {
        if self.velocity {
            self.domain.velocity_unit()
        } else {
            self.domain.position_unit()
        }
    }
}

/// A torque or force on a flange set by a signal (`Rotational.Sources.Torque`, input `tau`;
/// `Translational.Sources.Force`, input `f`): flange.tau = −tau, i.e. it drives the connected
/// body with +tau, like a constant torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignalForce {
    /// Rotational (torque) or translational (force).
    pub domain: Domain,
}

impl SignalForce {
    /// MSL's name of the input port (`tau`, `f`).
    pub fn input(&self) -> &'static str {
        match self.domain {
            Domain::Rotational => "tau",
            Domain::Translational => "f",
        }
    }
}

/// An ammeter in the loop (`Analog.Sensors.CurrentSensor`): p.v = n.v, output i = p.i, the
/// current flowing from `p` through the sensor to `n`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct CurrentSensor;

impl Block {
    /// Whether the block's output depends on its inputs at the same instant (algebraic
    /// feed-through): everything but integrators, sources and strictly proper transfer functions.
    pub fn feeds_through(&self) -> bool {
        match self {
            Block::Integrator { .. } | Block::Constant { .. } | Block::Step { .. } | Block::Scope => false,
            Block::TransferFunction { b, a } => b.len() >= a.len() && b.first().is_some_and(|&b0| b0 != 0.0),
            _ => true,
        }
    }

    /// Whether the block is linear in its inputs and states.
    pub fn is_linear(&self) -> bool {
        !matches!(self, Block::Product | Block::Limiter { .. } | Block::Sin)
    }

    /// Number of states (integrator 1, transfer function na − 1).
    pub fn state_count(&self) -> usize {
        match self {
            Block::Integrator { .. } => 1,
            Block::TransferFunction { a, .. } => a.len().saturating_sub(1),
            _ => 0,
        }
    }

    /// The block's type as MSL names it (`Integrator`, `Gain`, …).
    pub fn type_name(&self) -> &'static str {
        match self {
            Block::Integrator { .. } => "Integrator",
            Block::Gain { .. } => "Gain",
            Block::Add { .. } => "Add",
            Block::Add3 { .. } => "Add3",
            Block::Feedback => "Feedback",
            Block::Product => "Product",
            Block::Sin => "Sin",
            Block::Constant { .. } => "Constant",
            Block::Step { .. } => "Step",
            Block::Limiter { .. } => "Limiter",
            Block::TransferFunction { .. } => "TransferFunction",
            Block::Scope => "Scope",
        }
    }

    /// What is wrong with the block's parameters, if anything (a transfer function that is not
    /// proper or has a zero leading denominator coefficient, a limiter with uMax < uMin).
    pub fn check(&self) -> Option<String> {
        match self {
            Block::TransferFunction { b, a } => {
                if a.is_empty() || b.is_empty() {
                    Some("a and b need at least one coefficient each".into())
                } else if b.len() > a.len() {
                    Some(format!(
                        "not proper: the numerator b has {} coefficients, more than the denominator a ({})",
                        b.len(),
                        a.len()
                    ))
                } else if a[0] == 0.0 {
                    Some("the leading denominator coefficient a[1] is 0".into())
                } else if a.iter().chain(b).any(|v| !v.is_finite()) {
                    Some("a coefficient is not a finite number".into())
                } else {
                    None
                }
            }
            Block::Limiter { u_max, u_min } if u_max.is_nan() || u_min.is_nan() => Some("uMax or uMin is not a number".into()),
            Block::Limiter { u_max, u_min } if u_max < u_min => Some(format!("uMax = {u_max} is below uMin = {u_min}")),
            _ => None,
        }
    }
}

/// The transfer function's constants in MSL's form: (bb, d, a_end) with bb = b padded in front
/// to the length of a, d = bb[1]/a[1], a_end = a[na] unless it is (nearly) zero, then 1.
pub(crate) fn transfer_function_constants(b: &[f64], a: &[f64]) -> (Vec<f64>, f64, f64) {
    let na = a.len();
    let mut bb = vec![0.0; na.saturating_sub(b.len())];
    bb.extend_from_slice(b);
    let d = bb[0] / a[0];
    let norm = a.iter().map(|v| v * v).sum::<f64>().sqrt();
    let a_end = if a[na - 1] > 100.0 * f64::EPSILON * norm { a[na - 1] } else { 1.0 };
    (bb, d, a_end)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transfer_function_constants_follow_msl() {
        // 2/(s + 4): bb = {0, 2}, d = 0, a_end = 4
        let (bb, d, a_end) = transfer_function_constants(&[2.0], &[1.0, 4.0]);
        assert_eq!(bb, vec![0.0, 2.0]);
        assert_eq!(d, 0.0);
        assert_eq!(a_end, 4.0);
        // (s + 1)/(s): a_end falls back to 1
        let (_, d, a_end) = transfer_function_constants(&[1.0, 1.0], &[1.0, 0.0]);
        assert_eq!((d, a_end), (1.0, 1.0));
    }

    #[test]
    fn feed_through_and_checks() {
        assert!(!Block::TransferFunction {
            b: vec![1.0],
            a: vec![1.0, 1.0]
        }
        .feeds_through());
        assert!(Block::TransferFunction {
            b: vec![1.0, 0.0],
            a: vec![1.0, 1.0]
        }
        .feeds_through());
        assert!(Block::TransferFunction {
            b: vec![1.0, 0.0, 0.0],
            a: vec![1.0, 1.0]
        }
        .check()
        .unwrap()
        .contains("not proper"));
        assert!(Block::Limiter { u_max: -1.0, u_min: 1.0 }.check().is_some());
    }
}
