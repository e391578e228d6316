//! Toothed belt transmission (section 1.2.3, Task 5): two aluminium discs and an elastic belt.
//!
//! Small disc: J_1·φ̈_1 = τ_in − b_1·φ̇_1 − r_1·F_b;  large disc: J_2·φ̈_2 = r_2·F_b − b_2·φ̇_2 − τ_out.
//! Each disc is an IdealGearR2T with ratio 1/r to the belt; the belt is a spring
//! F_b = k_b·(r_1·φ_1 − r_2·φ_2) + d_b·(r_1·ω_1 − r_2·ω_2), or rigid (r_1·φ_1 = r_2·φ_2).

use super::{rot, trans, Compliance, Fidelity};
use crate::compose::Network;
use crate::elements::{FlangeId, IdealGearR2T, SpringLaw};
use crate::params::{ParamKey as K, Parameters};

/// Name of the belt element (spring or rigid connection), probed as `belt.force`.
pub const BELT: &str = "belt";

/// Adds both discs and the belt; connects the small disc to `input`; returns the large disc flange.
pub fn add(net: &mut Network, p: &Parameters, f: &Fidelity, input: FlangeId) -> FlangeId {
    let small = rot(net, "belt.small_disc");
    net.connect("belt.small_disc.shaft", input, small);
    net.inertia("belt.small_disc", small, p.get(K::BeltSmallDiscInertia));
    net.damper("belt.small_disc.friction", small, None, p.get(K::BeltSmallDiscFriction));
    let small_side = trans(net, "belt.small_side");
    net.gear_r2t(IdealGearR2T {
        name: "belt.small_disc.gear".into(),
        rotational: small,
        translational: small_side,
        ratio_rad_per_m: 1.0 / p.get(K::BeltSmallDiscRadius),
    });
    let large = rot(net, "belt.large_disc");
    net.inertia("belt.large_disc", large, p.get(K::BeltLargeDiscInertia));
    net.damper("belt.large_disc.friction", large, None, p.get(K::BeltLargeDiscFriction));
    let large_side = trans(net, "belt.large_side");
    net.gear_r2t(IdealGearR2T {
        name: "belt.large_disc.gear".into(),
        rotational: large,
        translational: large_side,
        ratio_rad_per_m: 1.0 / p.get(K::BeltLargeDiscRadius),
    });
    match f.belt {
        Compliance::Elastic => net.spring(
            BELT,
            small_side,
            large_side,
            SpringLaw::Linear {
                stiffness: p.get(K::BeltStiffness),
            },
            p.get(K::BeltDamping),
        ),
        Compliance::Rigid => net.connect(BELT, small_side, large_side),
    }
    large
}
