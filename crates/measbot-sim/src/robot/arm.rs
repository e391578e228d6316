//! Robot arm (section 1.2.5, Task 6): mass m on a spring k_a from the screw nut, viscous
//! friction b_a, gravity −m·g (x positive up):
//!
//! m·ẍ = F_s − b_a·ẋ − m·g,  F_s = f(x_nut − x) + d_a·(ẋ_nut − ẋ).

use super::{trans, Compliance, Fidelity, SpringLawChoice};
use crate::compose::Network;
use crate::elements::{FlangeId, SpringLaw};
use crate::params::{ParamKey as K, Parameters};

/// Name of the arm spring (spring or rigid connection), probed as `spring.force`.
pub const SPRING: &str = "arm.spring";

/// Period w of the nonlinear spring of seed 001 eq. (2) [m]: singular at |δ| = w/2 = 0.6 mm.
pub const TANGENT_PERIOD_M: f64 = 0.0012;

/// Adds the arm driven by `nut`; returns the arm flange.
pub fn add(net: &mut Network, p: &Parameters, f: &Fidelity, nut: FlangeId) -> FlangeId {
    let arm = trans(net, "arm");
    let m = p.get(K::ArmMass);
    net.inertia("arm", arm, m);
    net.damper("arm.friction", arm, None, p.get(K::ArmFriction));
    net.constant_force("arm.gravity", arm, -m * p.get(K::ArmGravity));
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
            net.spring(SPRING, nut, arm, law, p.get(K::ArmSpringDamping));
        }
        Compliance::Rigid => net.connect(SPRING, nut, arm),
    }
    arm
}
