//! Lead screw B-8000 (section 1.2.4, Task 6): inertia J_s (1 m of screw) on the large disc's
//! shaft and an IdealGearR2T φ = n_s·x with n_s = 2π rad/inch; no friction.

use super::{rot, trans};
use crate::compose::Network;
use crate::elements::{FlangeId, IdealGearR2T};
use crate::params::{ParamKey as K, Parameters};

/// Adds the screw driven by `shaft`; returns the nut (translational) flange.
pub fn add(net: &mut Network, p: &Parameters, shaft: FlangeId) -> FlangeId {
    let screw = rot(net, "screw");
    net.connect("screw.coupling", shaft, screw);
    net.inertia("screw", screw, p.get(K::ScrewInertia));
    let nut = trans(net, "screw.nut");
    net.gear_r2t(IdealGearR2T {
        name: "screw.gear".into(),
        rotational: screw,
        translational: nut,
        ratio_rad_per_m: p.get(K::ScrewRatio),
    });
    nut
}
