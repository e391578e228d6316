//! Robot arm (section 1.2.5, Task 6): mass m on a spring k_a from the screw nut, viscous
//! friction b_a, gravity −m·g (x positive up):
//!
//! m·ẍ = F_s − b_a·ẋ − m·g,  F_s = f(x_nut − x) + d_a·(ẋ_nut − ẋ).

use super::{friction, Compliance, Fidelity, SpringLawChoice};
use crate::compose::Network;
use crate::elements::{ConstantForce, Domain, Mass, RigidConnection, Spring, SpringLaw};
use crate::error::SimError;
use crate::params::{ParamKey as K, Parameters};

/// Name of the arm spring (spring or rigid connection), probed as `spring.force`.
pub const SPRING: &str = "arm.spring";

/// The arm's flange (its position is `arm.position`).
pub const FLANGE: &str = "arm.flange_a";

/// Period w of the nonlinear spring of seed 001 eq. (2) [m]: singular at |δ| = w/2 = 0.6 mm.
pub const TANGENT_PERIOD_M: f64 = 0.0012;

/// Adds the arm driven by the flange `nut`.
pub fn add(net: &mut Network, p: &Parameters, f: &Fidelity, nut: &str) -> Result<(), SimError> {
    let m = p.get(K::ArmMass);
    net.add("arm", Mass { mass: m })?;
    friction(net, "arm.friction", FLANGE, Domain::Translational, p.get(K::ArmFriction))?;
    net.add(
        "arm.gravity",
        ConstantForce {
            domain: Domain::Translational,
            force: -m * p.get(K::ArmGravity),
        },
    )?;
    net.connect(FLANGE, "arm.gravity.flange")?;
    let k = p.get(K::ArmSpringStiffness);
    match f.arm_coupling {
        Compliance::Elastic => {
            let law = match f.spring_law {
                SpringLawChoice::Linear => SpringLaw::Linear { stiffness: k },
                SpringLawChoice::Nonlinear => SpringLaw::Tangent {
                    stiffness: k,
                    period_m: TANGENT_PERIOD_M,
                },
            };
            net.add(
                SPRING,
                Spring {
                    domain: Domain::Translational,
                    law,
                    damping: p.get(K::ArmSpringDamping),
                },
            )?
        }
        Compliance::Rigid => net.add(
            SPRING,
            RigidConnection {
                domain: Domain::Translational,
            },
        )?,
    }
    net.connect(nut, "arm.spring.flange_a")?;
    net.connect("arm.spring.flange_b", "arm.flange_b")
}
