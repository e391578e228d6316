//! Step 7, energy: what the model stores and exchanges, for checks such as the power balance
//! P_in = P_d + dE/dt (every element is either lossless or a resistor/damper).
//!
//! E = Σ ½·M_b·v_b² + Σ ∫f(δ)dδ − Σ f·s + Σ ∫i·u_L dt (kinetic, springs, constant forces,
//! inductors), P_in = u·i at the source, P_d = Σ d·(v_a − v_b)² + R·i².

use super::system::System;

/// The energy terms of a system at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyBalance {
    /// Stored energy E [J].
    pub stored_j: f64,
    /// Power delivered by the source, P_in = u·i [W].
    pub input_power_w: f64,
    /// Power dissipated in resistors and dampers, P_d [W].
    pub dissipated_power_w: f64,
}

impl System {
    /// Stored energy: kinetic ½·M·v², spring potential, gravity potential −f·s and magnetic energy [J].
    pub fn stored_energy(&self, x: &[f64], u: &[f64]) -> f64 {
        let mut e = 0.0;
        for (b, body) in self.bodies.iter().enumerate() {
            e += 0.5 * (1.0 / self.inv_mass[b]) * x[body.v] * x[body.v];
        }
        for c in &self.couplings {
            if let Some(law) = &c.law {
                e += law.energy(self.deflection(c, x));
            }
        }
        for &(loc, _, f) in &self.forces {
            e -= f * u[1] * self.pos(loc, x);
        }
        if let Some(c) = &self.circuit {
            let i = self.current(x, u);
            e += c.inductors.iter().map(|l| l.energy(i)).sum::<f64>();
        }
        e
    }

    /// Power delivered by the source to the loop [W] (0 without a loop).
    pub fn input_power(&self, x: &[f64], u: &[f64]) -> f64 {
        if self.circuit.is_none() {
            return 0.0;
        }
        let y = self.signal_values(x, u);
        let (v, _) = self.source_voltage(x, u, &y);
        v * self.current(x, u)
    }

    /// Power dissipated in resistors and dampers [W].
    pub fn dissipated_power(&self, x: &[f64], u: &[f64]) -> f64 {
        let mut p = 0.0;
        for c in &self.couplings {
            let r = self.vel(c.a, x) - self.vel(c.b, x);
            p += c.damping * r * r;
        }
        if let Some(c) = &self.circuit {
            let i = self.current(x, u);
            p += c.resistance * i * i;
        }
        p
    }

    /// All three terms at (x, u).
    pub fn energy_balance(&self, x: &[f64], u: &[f64]) -> EnergyBalance {
        EnergyBalance {
            stored_j: self.stored_energy(x, u),
            input_power_w: self.input_power(x, u),
            dissipated_power_w: self.dissipated_power(x, u),
        }
    }
}
