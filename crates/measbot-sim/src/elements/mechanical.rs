//! Mechanical elements (Modelica.Mechanics.Rotational and .Translational).
//!
//! Sign convention: every flange has a position `s` (rad or m) positive in the direction of
//! motion that lifts the arm. A two-flange element (a → b) transmits the force
//! `F = f(s_a − s_b) + d·(v_a − v_b)` from a to b: it acts with +F on b and −F on a.
//!
//! The structs hold parameters only; where an element sits is given by connecting its ports in a
//! [`crate::compose::Network`] (ports named as in Modelica: `flange_a`, `flange_b`, `flangeR`,
//! `flangeT`, `flange`; see [`crate::elements::Component::ports`]).

use crate::dual::Real;

/// Rotational (angle in rad, torque in N·m) or translational (position in m, force in N).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Domain {
    /// Angle φ [rad], angular velocity ω [rad/s], torque τ [N·m].
    Rotational,
    /// Position s [m], velocity v [m/s], force f [N].
    Translational,
}

impl Domain {
    /// The domain in words (`rotational`).
    pub fn as_str(self) -> &'static str {
        match self {
            Domain::Rotational => "rotational",
            Domain::Translational => "translational",
        }
    }
    /// Unit of a position: rad or m.
    pub fn position_unit(self) -> &'static str {
        match self {
            Domain::Rotational => "rad",
            Domain::Translational => "m",
        }
    }
    /// Unit of a velocity: rad/s or m/s.
    pub fn velocity_unit(self) -> &'static str {
        match self {
            Domain::Rotational => "rad/s",
            Domain::Translational => "m/s",
        }
    }
    /// Unit of a force: N·m (torque) or N.
    pub fn force_unit(self) -> &'static str {
        match self {
            Domain::Rotational => "N·m",
            Domain::Translational => "N",
        }
    }
    /// Unit of an inertia: kg·m² (J) or kg (m).
    pub fn inertia_unit(self) -> &'static str {
        match self {
            Domain::Rotational => "kg·m²",
            Domain::Translational => "kg",
        }
    }
}

/// A rotating rigid body (Modelica `Rotational.Components.Inertia`): J·φ̈ = τ_a + τ_b.
/// Ports `flange_a`, `flange_b` (both at the same angle φ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// J [kg·m²].
    pub inertia: f64,
}

/// A sliding rigid body (Modelica `Translational.Components.Mass`): m·s̈ = f_a + f_b.
/// Ports `flange_a`, `flange_b` (both at the same position s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mass {
    /// m [kg].
    pub mass: f64,
}

/// Viscous damper (Modelica `Damper`) between `flange_a` and `flange_b`:
/// F = d·(v_a − v_b) from a to b, opposing the relative motion. Connect `flange_b` to a
/// [`Fixed`] for friction against the frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damper {
    /// Rotational or translational.
    pub domain: Domain,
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
    /// MSL 4.0 `Translational.Components.ElastoGap` (n = 1): a contact that only pushes. In MSL's
    /// variables s_rel = s_b − s_a = −δ, v_rel = −δ̇: contact = s_rel < s_rel0,
    /// f_c = c·(s_rel − s_rel0), f_d2 = d·v_rel, f_d = f_d2 limited to [f_c, −f_c] (so the
    /// contact never pulls), f = f_c + f_d in contact and 0 otherwise, flange_b.f = f; the force
    /// on flange b's body is −f. Its damping is the law's `damping` (the `Spring`'s own is 0).
    ElastoGap {
        /// c [N/m].
        stiffness: f64,
        /// d [N·s/m].
        damping: f64,
        /// s_rel0 [m]: the gap at which contact begins (s_b − s_a at first touch).
        s_rel0: f64,
    },
}

impl SpringLaw {
    /// Force F on flange b's body (positive in its direction, −F on flange a's) at deflection
    /// δ = s_a − s_b and its rate δ̇: f(δ) + d·δ̇ for a spring with parallel damping d, the
    /// ElastoGap's limited contact force for a gap.
    pub fn force_with_rate<T: Real>(&self, deflection: T, rate: T, damping: f64) -> T {
        match *self {
            SpringLaw::ElastoGap {
                stiffness,
                damping,
                s_rel0,
            } => {
                let s_rel = -deflection;
                if s_rel.re() >= s_rel0 {
                    return T::from(0.0);
                }
                let f_c = T::from(stiffness) * (s_rel - T::from(s_rel0));
                let f_d2 = T::from(-damping) * rate;
                let f_d = if f_d2.re() < f_c.re() {
                    f_c
                } else if f_d2.re() > -f_c.re() {
                    -f_c
                } else {
                    f_d2
                };
                -(f_c + f_d)
            }
            _ => T::from(damping) * rate + self.force(deflection),
        }
    }

    /// Spring force F(δ) (for a gap: its spring part alone, without the damping).
    pub fn force<T: Real>(&self, deflection: T) -> T {
        match *self {
            SpringLaw::ElastoGap { stiffness, s_rel0, .. } => {
                if (-deflection).re() < s_rel0 {
                    T::from(stiffness) * (deflection + T::from(s_rel0))
                } else {
                    T::from(0.0)
                }
            }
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
            SpringLaw::ElastoGap { stiffness, s_rel0, .. } => {
                let penetration = (s_rel0 + deflection).max(0.0);
                0.5 * stiffness * penetration * penetration
            }
        }
    }

    /// Deflection beyond which the law is undefined (|δ| ≥ this is refused), if any.
    pub fn singular_deflection(&self) -> Option<f64> {
        match *self {
            SpringLaw::Linear { .. } => None,
            SpringLaw::Tangent { period_m, .. } => Some(0.5 * period_m),
            SpringLaw::ElastoGap { .. } => None,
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
            // a pushing force F > 0 on b compresses the gap by F/c past its contact point
            SpringLaw::ElastoGap { stiffness, s_rel0, .. } => force.max(0.0) / stiffness - s_rel0,
        }
    }

    /// True for Hooke's law (the composed system stays linear).
    pub fn is_linear(&self) -> bool {
        matches!(self, SpringLaw::Linear { .. })
    }
}

/// A spring with a parallel damper (Modelica `SpringDamper`) from `flange_a` to `flange_b`:
/// F = f(s_a − s_b) + d·(v_a − v_b).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    /// Rotational or translational.
    pub domain: Domain,
    /// Force law f(δ).
    pub law: SpringLaw,
    /// Parallel damping d [N·s/m] or [N·m·s/rad] (0 for a pure spring).
    pub damping: f64,
}

/// A massless rigid connection from `flange_a` to `flange_b` (s_a = s_b; Modelica's
/// `Translational.Components.Rod` of length 0, or a rotational `IdealGear` with ratio 1).
/// Unlike a plain `connect`, it has a name, so the force it transmits can be probed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidConnection {
    /// Rotational or translational.
    pub domain: Domain,
}

/// Ideal rotational-to-translational gear (Modelica `IdealGearR2T`) from `flangeR` (rotational)
/// to `flangeT` (translational): φ = ratio·s and τ·ratio = f (power conserving, no inertia).
/// A rigid constraint: the composer merges both flanges into one body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdealGearR2T {
    /// ratio [rad/m].
    pub ratio_rad_per_m: f64,
}

/// Ideal rotational gear (Modelica `Rotational.Components.IdealGear`, without support) from
/// `flange_a` to `flange_b`: φ_a = ratio·φ_b and ratio·τ_a + τ_b = 0 (power conserving, no
/// inertia). A rigid constraint like [`IdealGearR2T`]: the composer merges both flanges into one
/// body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdealGear {
    /// ratio = φ_a/φ_b [1].
    pub ratio: f64,
}

/// The fixed frame (Modelica `Fixed`): its `flange` does not move.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fixed {
    /// Rotational or translational.
    pub domain: Domain,
}

/// A constant force f (Modelica `ConstantForce`) or torque τ (`ConstantTorque`) on its `flange`,
/// e.g. gravity −m·g on the arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantForce {
    /// Rotational (a torque) or translational (a force).
    pub domain: Domain,
    /// f [N] or τ [N·m]; positive in the flange's positive direction.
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
