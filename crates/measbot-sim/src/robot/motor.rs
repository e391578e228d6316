//! DC servo motor M 586 0585 (Figure 1.5, Preparation 1):
//!
//! u_m = (R_r + R_I)·i + l_I·di/dt + k_τ·ω,   J_m·dω/dt = k_τ·i − b_m·ω − T_load.
//!
//! Here: the rotor inertia J_m, the viscous friction b_m (a damper to the frame) and the shaft
//! flange. The winding (R, L) and the EMF gyrator are added with the source in [`super::sources`].

use super::{rot, Fidelity};
use crate::compose::Network;
use crate::elements::FlangeId;
use crate::params::{ParamKey as K, Parameters};

/// Flanges of the motor.
pub struct MotorFlanges {
    /// The motor shaft (rotational).
    pub shaft: FlangeId,
}

/// Adds rotor inertia and friction.
pub fn add(net: &mut Network, p: &Parameters, _f: &Fidelity) -> MotorFlanges {
    let shaft = rot(net, "motor.shaft");
    net.inertia("motor", shaft, p.get(K::MotorInertia));
    net.damper("motor.friction", shaft, None, p.get(K::MotorFriction));
    MotorFlanges { shaft }
}
