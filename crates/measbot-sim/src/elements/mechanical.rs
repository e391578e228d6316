//! Mechanical elements (Modelica.Mechanics.Rotational and .Translational).
//!
//! Sign convention: every flange has a position `s` (rad or m) positive in the direction of
//! motion that lifts the arm. A two-flange element (a → b) transmits the force
//! `F = f(s_a − s_b) + d·(v_a − v_b)` from a to b: it acts with +F on b and −F on a.

use crate::dual::Real;

/// Rotational (angle in rad, torque in N·m) or translational (position in m, force in N).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Angle φ [rad], angular velocity ω [rad/s], torque τ [N·m].
    Rotational,
    /// Position s [m], velocity v [m/s], force f [N].
    Translational,
}

/// Handle of a flange (a connection point) in a [`crate::compose::Network`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FlangeId(pub usize);

/// A rigid body on one flange: J·φ̈ = Σ τ (rotational inertia) or m·s̈ = Σ f (mass).
#[derive(Clone, Debug)]
pub struct Inertia {
    /// Name shown in state reports (`motor.rotor`).
    pub name: String,
    /// The body's flange.
    pub flange: FlangeId,
    /// J [kg·m²] for rotational flanges, m [kg] for translational ones.
    pub inertia: f64,
}

/// Viscous damper between two flanges, or from a flange to the fixed frame:
/// τ = d·(ω_a − ω_b) opposing the relative motion.
#[derive(Clone, Debug)]
pub struct Damper {
    /// Name.
    pub name: String,
    /// Moving flange.
    pub a: FlangeId,
    /// Other flange; `None` is the fixed frame (Modelica `Fixed`).
    pub b: Option<FlangeId>,
    /// d [N·m·s/rad] or [N·s/m].
    pub damping: f64,
}

/// Force law of a spring as a function of its deflection δ = s_a − s_b (positive in compression
/// along the drive direction).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SpringLaw {
    /// Hooke: F = c·δ.
    Linear {
        /// c [N/m] or [N·m/rad].
        stiffness: f64,
    },
    /// The nonlinear spring of seed 001 eq. (2): F = (w·K/π)·tan(π·δ/w) with w = 0.0012 m.
    /// Stiffness K at δ = 0, singular at |δ| = w/2 = 0.6 mm.
    Tangent {
        /// K [N/m].
        stiffness: f64,
        /// Period w of the tangent [m]; the singularity lies at |δ| = w/2.
        period_m: f64,
    },
}

impl SpringLaw {
    /// Spring force F(δ).
    pub fn force<T: Real>(&self, deflection: T) -> T {
        match *self {
            SpringLaw::Linear { stiffness } => T::from(stiffness) * deflection,
            SpringLaw::Tangent { stiffness, period_m } => {
                T::from(period_m * stiffness / std::f64::consts::PI) * (T::from(std::f64::consts::PI / period_m) * deflection).tan()
            }
        }
    }

    /// Potential energy stored at deflection δ: ∫₀^δ F dδ.
    pub fn energy(&self, deflection: f64) -> f64 {
        match *self {
            SpringLaw::Linear { stiffness } => 0.5 * stiffness * deflection * deflection,
            SpringLaw::Tangent { stiffness, period_m } => {
                let a = std::f64::consts::PI / period_m;
                // ∫ (K/a)·tan(a·δ) dδ = −(K/a²)·ln cos(a·δ)
                -stiffness / (a * a) * (a * deflection).cos().ln()
            }
        }
    }

    /// Deflection beyond which the law is undefined (|δ| ≥ this is refused), if any.
    pub fn singular_deflection(&self) -> Option<f64> {
        match *self {
            SpringLaw::Linear { .. } => None,
            SpringLaw::Tangent { period_m, .. } => Some(0.5 * period_m),
        }
    }

    /// Deflection that carries a static force F (inverse of the law).
    pub fn deflection_for_force(&self, force: f64) -> f64 {
        match *self {
            SpringLaw::Linear { stiffness } => force / stiffness,
            SpringLaw::Tangent { stiffness, period_m } => {
                let a = std::f64::consts::PI / period_m;
                (force * a / stiffness).atan() / a
            }
        }
    }
}

/// A spring (with optional parallel damper, Modelica `SpringDamper`) between flanges a → b:
/// F = f(s_a − s_b) + d·(v_a − v_b).
#[derive(Clone, Debug)]
pub struct Spring {
    /// Name (`belt`, `arm.spring`).
    pub name: String,
    /// Driving flange.
    pub a: FlangeId,
    /// Driven flange.
    pub b: FlangeId,
    /// Force law.
    pub law: SpringLaw,
    /// Parallel damping d [N·s/m].
    pub damping: f64,
}

/// Ideal rotational-to-translational gear (Modelica `IdealGearR2T`): φ = ratio·s and
/// τ·ratio = f (power conserving, no inertia). A rigid constraint: the composer merges both
/// flanges into one body.
#[derive(Clone, Debug)]
pub struct IdealGearR2T {
    /// Name (`belt.small_disc.gear`).
    pub name: String,
    /// Rotational flange.
    pub rotational: FlangeId,
    /// Translational flange.
    pub translational: FlangeId,
    /// ratio [rad/m].
    pub ratio_rad_per_m: f64,
}

/// A constant force (Modelica `ConstantForce`) on a flange, e.g. gravity −m·g on the arm.
#[derive(Clone, Debug)]
pub struct ConstantForce {
    /// Name.
    pub name: String,
    /// Flange it acts on.
    pub flange: FlangeId,
    /// f [N] (or τ [N·m]); positive in the flange's positive direction.
    pub force: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangent_spring_matches_linear_for_small_deflections_and_inverts() {
        let lin = SpringLaw::Linear { stiffness: 75e3 };
        let tan = SpringLaw::Tangent {
            stiffness: 75e3,
            period_m: 0.0012,
        };
        let d = 1e-7;
        assert!((tan.force(d) - lin.force(d)).abs() / lin.force(d) < 1e-6);
        let f = 200.0;
        let dd = tan.deflection_for_force(f);
        assert!((tan.force(dd) - f).abs() < 1e-9);
        assert!(dd < 0.0006);
        assert_eq!(tan.singular_deflection(), Some(0.0006));
        // energy derivative is the force
        let h = 1e-9;
        let de = (tan.energy(3e-4 + h) - tan.energy(3e-4 - h)) / (2.0 * h);
        assert!((de - tan.force(3e-4)).abs() / tan.force(3e-4) < 1e-5);
    }
}
