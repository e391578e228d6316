//! Toothed belt transmission (section 1.2.3, Task 5): two aluminium discs and an elastic belt.
//!
//! Small disc: J_1·φ̈_1 = τ_in − b_1·φ̇_1 − r_1·F_b;  large disc: J_2·φ̈_2 = r_2·F_b − b_2·φ̇_2 − τ_out.
//! Each disc is an IdealGearR2T with ratio 1/r to the belt; the belt is a spring
//! F_b = k_b·(r_1·φ_1 − r_2·φ_2) + d_b·(r_1·ω_1 − r_2·ω_2), or rigid (r_1·φ_1 = r_2·φ_2).

use super::{friction, Compliance, Fidelity};
use crate::compose::Network;
use crate::elements::{Domain, IdealGearR2T, Inertia, RigidConnection, Spring, SpringLaw};
use crate::error::SimError;
use crate::params::{ParamKey as K, Parameters};

/// Name of the belt element (spring or rigid connection), probed as `belt.force`.
pub const BELT: &str = "belt";

/// The large disc's output flange (drives the screw).
pub const OUTPUT: &str = "belt.large_disc.flange_b";

/// Adds one disc `name` (inertia, friction to the frame, gear R2T to the belt).
fn disc(net: &mut Network, name: &str, inertia: f64, damping: f64, radius: f64) -> Result<(), SimError> {
    net.add(name, Inertia { inertia })?;
    friction(
        net,
        &format!("{name}.friction"),
        &format!("{name}.flange_a"),
        Domain::Rotational,
        damping,
    )?;
    let gear = format!("{name}.gear");
    net.add(
        &gear,
        IdealGearR2T {
            ratio_rad_per_m: 1.0 / radius,
        },
    )?;
    net.connect(&format!("{name}.flange_a"), &format!("{gear}.flangeR"))
}

/// Adds both discs and the belt; connects the small disc to the flange `input`.
pub fn add(net: &mut Network, p: &Parameters, f: &Fidelity, input: &str) -> Result<(), SimError> {
    disc(
        net,
        "belt.small_disc",
        p.get(K::BeltSmallDiscInertia),
        p.get(K::BeltSmallDiscFriction),
        p.get(K::BeltSmallDiscRadius),
    )?;
    net.connect(input, "belt.small_disc.flange_b")?;
    disc(
        net,
        "belt.large_disc",
        p.get(K::BeltLargeDiscInertia),
        p.get(K::BeltLargeDiscFriction),
        p.get(K::BeltLargeDiscRadius),
    )?;
    match f.belt {
        Compliance::Elastic => net.add(
            BELT,
            Spring {
                domain: Domain::Translational,
                law: SpringLaw::Linear {
                    stiffness: p.get(K::BeltStiffness),
                },
                damping: p.get(K::BeltDamping),
            },
        )?,
        Compliance::Rigid => net.add(
            BELT,
            RigidConnection {
                domain: Domain::Translational,
            },
        )?,
    }
    net.connect("belt.small_disc.gear.flangeT", "belt.flange_a")?;
    net.connect("belt.flange_b", "belt.large_disc.gear.flangeT")
}
