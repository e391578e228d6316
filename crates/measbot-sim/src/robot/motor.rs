//! DC servo motor M 586 0585 (Figure 1.5, Preparation 1):
//!
//! u_m = (R_r + R_I)·i + l_I·di/dt + k_τ·ω,   J_m·dω/dt = k_τ·i − b_m·ω − T_load.
//!
//! Here: the rotor inertia J_m (`motor`), the viscous friction b_m (`motor.friction`, a damper
//! to the frame) and the shaft [`SHAFT`]. The winding (R, L) and the EMF gyrator are added with
//! the source in [`super::sources`].

use super::friction;
use crate::compose::Network;
use crate::elements::{Domain, Inertia};
use crate::error::SimError;
use crate::params::{ParamKey as K, Parameters};

/// The motor shaft: the port the belt, the EMF and the tachometer attach to.
pub const SHAFT: &str = "motor.flange_b";

/// Adds rotor inertia and friction.
pub fn add(net: &mut Network, p: &Parameters) -> Result<(), SimError> {
    net.add(
        "motor",
        Inertia {
            inertia: p.get(K::MotorInertia),
        },
    )?;
    friction(net, "motor.friction", "motor.flange_a", Domain::Rotational, p.get(K::MotorFriction))
}
