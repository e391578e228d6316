//! Lead screw B-8000 (section 1.2.4, Task 6): inertia J_s (1 m of screw) on the large disc's
//! shaft and an IdealGearR2T φ = n_s·x with n_s = 2π rad/inch; no friction.

use crate::compose::Network;
use crate::elements::{IdealGearR2T, Inertia};
use crate::error::SimError;
use crate::params::{ParamKey as K, Parameters};

/// The nut (translational) flange: the screw gear's `flangeT`.
pub const NUT: &str = "screw.gear.flangeT";

/// Adds the screw driven by the flange `shaft`.
pub fn add(net: &mut Network, p: &Parameters, shaft: &str) -> Result<(), SimError> {
    net.add(
        "screw",
        Inertia {
            inertia: p.get(K::ScrewInertia),
        },
    )?;
    net.connect(shaft, "screw.flange_a")?;
    net.add(
        "screw.gear",
        IdealGearR2T {
            ratio_rad_per_m: p.get(K::ScrewRatio),
        },
    )?;
    net.connect("screw.flange_b", "screw.gear.flangeR")
}
