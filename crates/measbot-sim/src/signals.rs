//! The output channels of the lab's models, named once.
//!
//! The robot builder names its probes with these, and the analyses, the CLI and the app look
//! channels up with them, so a renamed channel is renamed everywhere, and a lookup that misses is
//! an error naming the channel ([`crate::scenario::SimResult::require`]) instead of a limit check
//! or a difference that silently disappears.

use std::fmt;

/// One output channel: a column of the CSV, a key of the JSON, a trace of the plots.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Signal {
    /// Arm position x_a [m] (0 = mid-screw, up positive).
    ArmPosition,
    /// Arm velocity v_a [m/s].
    ArmVelocity,
    /// Force in the arm's spring(-damper), nut to arm [N].
    SpringForce,
    /// Motor shaft speed ω [rad/s].
    MotorSpeed,
    /// Motor (loop) current i [A].
    MotorCurrent,
    /// Motor terminal voltage u = R·i + L(i)·di/dt + k_τ·ω [V].
    MotorVoltage,
    /// Motor shaft angle φ [rad].
    MotorAngle,
    /// Force transmitted by the toothed belt [N].
    BeltForce,
    /// Deflection of the arm spring δ = x_nut − x_arm [m]: the δ of its law F = k·δ (seed 001
    /// eq. (2): tan law in δ), positive when the arm hangs below the nut (the spring then pushes
    /// it up; 0.72 mm = m·g/k_a at rest under gravity).
    SpringDeflection,
    /// Belt elongation δ_b = r_1·φ_1 − r_2·φ_2 [m]: the δ of F_b = k_b·δ_b, positive when the
    /// small (driving) disc leads the large one, i.e. the belt's pulling side is stretched.
    BeltElongation,
    /// Angle of the large belt disc, i.e. of the lead screw, φ₂ [rad].
    LargeDiscAngle,
    /// Position of the nut on the lead screw [m] (the spring's lower end).
    NutPosition,
    /// Tachometer voltage u_t [V].
    TachoVoltage,
    /// Force of the lower surface's contact on the arm, pushing it up (≥ 0) [N].
    LowerContactForce,
    /// Force of the upper surface's contact, pushing the arm down (≥ 0) [N].
    UpperContactForce,
    /// The block diagram's motor current (Task 2) [A].
    BlockDiagramMotorCurrent,
    /// The block diagram's motor speed (Task 2) [rad/s].
    BlockDiagramMotorSpeed,
}

impl Signal {
    /// Every channel, in the order the robot builder adds them.
    pub const ALL: &'static [Signal] = &[
        Signal::ArmPosition,
        Signal::ArmVelocity,
        Signal::MotorSpeed,
        Signal::MotorCurrent,
        Signal::MotorVoltage,
        Signal::SpringForce,
        Signal::BeltForce,
        Signal::SpringDeflection,
        Signal::BeltElongation,
        Signal::LargeDiscAngle,
        Signal::NutPosition,
        Signal::MotorAngle,
        Signal::TachoVoltage,
        Signal::LowerContactForce,
        Signal::UpperContactForce,
        Signal::BlockDiagramMotorCurrent,
        Signal::BlockDiagramMotorSpeed,
    ];

    /// The channel's name (`arm.position`): CSV column, JSON key, `--set`-style reference.
    pub fn name(self) -> &'static str {
        match self {
            Signal::ArmPosition => "arm.position",
            Signal::ArmVelocity => "arm.velocity",
            Signal::SpringForce => "spring.force",
            Signal::MotorSpeed => "motor.speed",
            Signal::MotorCurrent => "motor.current",
            Signal::MotorVoltage => "motor.voltage",
            Signal::MotorAngle => "motor.angle",
            Signal::BeltForce => "belt.force",
            Signal::SpringDeflection => "spring.deflection",
            Signal::BeltElongation => "belt.elongation",
            Signal::LargeDiscAngle => "belt.large_disc.angle",
            Signal::NutPosition => "screw.nut.position",
            Signal::TachoVoltage => "tacho.voltage",
            Signal::LowerContactForce => "surface.lower.force",
            Signal::UpperContactForce => "surface.upper.force",
            Signal::BlockDiagramMotorCurrent => "block_diagram.motor.current",
            Signal::BlockDiagramMotorSpeed => "block_diagram.motor.speed",
        }
    }

    /// SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Signal::ArmPosition | Signal::NutPosition | Signal::SpringDeflection | Signal::BeltElongation => "m",
            Signal::ArmVelocity => "m/s",
            Signal::SpringForce | Signal::BeltForce | Signal::LowerContactForce | Signal::UpperContactForce => "N",
            Signal::MotorSpeed | Signal::BlockDiagramMotorSpeed => "rad/s",
            Signal::MotorCurrent | Signal::BlockDiagramMotorCurrent => "A",
            Signal::MotorVoltage | Signal::TachoVoltage => "V",
            Signal::MotorAngle | Signal::LargeDiscAngle => "rad",
        }
    }

    /// The sign convention of a channel whose sign is not obvious from its name (shown next to
    /// its label in the app).
    pub fn sign_convention(self) -> Option<&'static str> {
        match self {
            // measbot's friendly channels, each defined once from the element's law; the MSL
            // variable of the exported model keeps MSL's sign (f = c·(flange_b.s − flange_a.s)
            // with flange_a at the nut, the small disc): it is −F there
            Signal::SpringForce => Some("tension positive: F = k·δ, δ = x_nut − x_arm; the exported arm_spring.f = −F (MSL's sign)"),
            Signal::BeltForce => Some("> 0 drives the large disc: F_b = k_b·δ_b + d_b·dδ_b/dt; the exported belt.f = −F_b (MSL's sign)"),
            Signal::SpringDeflection => Some("δ = x_nut − x_arm, F = k·δ pushes the arm up when δ > 0"),
            Signal::BeltElongation => Some("δ_b = r₁·φ₁ − r₂·φ₂, F_b = k_b·δ_b; > 0 when the small disc leads"),
            _ => None,
        }
    }

    /// The channel of a name, if it is one.
    pub fn from_name(name: &str) -> Option<Signal> {
        Signal::ALL.iter().copied().find(|s| s.name() == name)
    }
}

impl fmt::Display for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// `name [unit]`, or `name` alone for a quantity without a unit (a block diagram's signal):
/// how every column header and label writes a variable.
pub fn with_unit(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} [{unit}]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_round_trip() {
        for (i, a) in Signal::ALL.iter().enumerate() {
            assert_eq!(Signal::from_name(a.name()), Some(*a));
            for b in &Signal::ALL[i + 1..] {
                assert_ne!(a.name(), b.name());
            }
        }
        assert_eq!(Signal::from_name("motor.spede"), None);
    }
}
