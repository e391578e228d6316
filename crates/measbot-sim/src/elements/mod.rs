//! The component library: one type per physical element, in the lab's symbols, mirroring the
//! Modelica Standard Library blocks the lab names (Inertia, Mass, Damper, SpringDamper,
//! IdealGearR2T, Fixed, ConstantForce, Resistor, Inductor, RotationalEMF, Ground, voltage and
//! current sources).
//!
//! Each element is a [`Component`] with named ports ([`Component::ports`]): mechanical flanges
//! (`flange_a`, `flange_b`, …) of one [`Domain`] and electrical pins (`p`, `n`). A
//! [`crate::compose::Network`] holds named components, connects their ports Modelica style
//! (`connect("motor.flange_b", "belt.small_disc.flange_a")`) and composes them into a
//! state-space system.

pub mod blocks;
pub mod electrical;
pub mod mechanical;

pub use blocks::{Block, CurrentSensor, MotionSensor, SignalDirection, SignalForce};
pub use electrical::{Emf, Ground, Inductor, Resistor, Source, StepSignal};
pub use mechanical::{ConstantForce, Damper, Domain, Fixed, IdealGear, IdealGearR2T, Inertia, Mass, RigidConnection, Spring, SpringLaw};

/// What a port connects to: a mechanical flange of one domain or an electrical pin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PortKind {
    /// A flange: position s (or angle φ) and the force (or torque) cut there.
    Flange(Domain),
    /// An electrical pin: potential v and current i.
    Pin,
    /// A signal port of a block (`RealInput`, `RealOutput`): one value, no flow.
    Signal(SignalDirection),
}

impl PortKind {
    /// The kind in words (`rotational flange`, `electrical pin`).
    pub fn describe(self) -> &'static str {
        match self {
            PortKind::Flange(Domain::Rotational) => "rotational flange",
            PortKind::Flange(Domain::Translational) => "translational flange",
            PortKind::Pin => "electrical pin",
            PortKind::Signal(SignalDirection::Input) => "signal input",
            PortKind::Signal(SignalDirection::Output) => "signal output",
        }
    }

    /// Whether ports of these two kinds may be connected: flanges of one domain, pins, or
    /// signal ports of either direction (which line drives which is checked when composing).
    pub fn connects_to(self, other: PortKind) -> bool {
        match (self, other) {
            (PortKind::Signal(_), PortKind::Signal(_)) => true,
            (a, b) => a == b,
        }
    }
}

/// One port of a component: its Modelica name and kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PortSpec {
    /// Port name (`flange_a`, `flangeR`, `p`).
    pub name: &'static str,
    /// What it connects to.
    pub kind: PortKind,
}

const fn flange(name: &'static str, domain: Domain) -> PortSpec {
    PortSpec {
        name,
        kind: PortKind::Flange(domain),
    }
}
const fn pin(name: &'static str) -> PortSpec {
    PortSpec { name, kind: PortKind::Pin }
}
const fn input(name: &'static str) -> PortSpec {
    PortSpec {
        name,
        kind: PortKind::Signal(SignalDirection::Input),
    }
}
const fn output(name: &'static str) -> PortSpec {
    PortSpec {
        name,
        kind: PortKind::Signal(SignalDirection::Output),
    }
}

const ROT_AB: &[PortSpec] = &[flange("flange_a", Domain::Rotational), flange("flange_b", Domain::Rotational)];
const TRANS_AB: &[PortSpec] = &[flange("flange_a", Domain::Translational), flange("flange_b", Domain::Translational)];
const ROT_ONE: &[PortSpec] = &[flange("flange", Domain::Rotational)];
const TRANS_ONE: &[PortSpec] = &[flange("flange", Domain::Translational)];
const GEAR_R2T: &[PortSpec] = &[flange("flangeR", Domain::Rotational), flange("flangeT", Domain::Translational)];
const PINS: &[PortSpec] = &[pin("p"), pin("n")];
const EMF: &[PortSpec] = &[pin("p"), pin("n"), flange("flange", Domain::Rotational)];
const GROUND: &[PortSpec] = &[pin("p")];
const SISO: &[PortSpec] = &[input("u"), output("y")];
const MISO2: &[PortSpec] = &[input("u1"), input("u2"), output("y")];
const MISO3: &[PortSpec] = &[input("u1"), input("u2"), input("u3"), output("y")];
const SOURCE_ONLY: &[PortSpec] = &[output("y")];
const SINK_ONLY: &[PortSpec] = &[input("u")];
const SIGNAL_VOLTAGE: &[PortSpec] = &[pin("p"), pin("n"), input("v")];
const SIGNAL_CURRENT: &[PortSpec] = &[pin("p"), pin("n"), input("i")];
const CURRENT_SENSOR: &[PortSpec] = &[pin("p"), pin("n"), output("i")];
const ANGLE_SENSOR: &[PortSpec] = &[flange("flange", Domain::Rotational), output("phi")];
const SPEED_SENSOR_ROT: &[PortSpec] = &[flange("flange", Domain::Rotational), output("w")];
const POSITION_SENSOR: &[PortSpec] = &[flange("flange", Domain::Translational), output("s")];
const SPEED_SENSOR_TRA: &[PortSpec] = &[flange("flange", Domain::Translational), output("v")];
const TORQUE: &[PortSpec] = &[flange("flange", Domain::Rotational), input("tau")];
const FORCE: &[PortSpec] = &[flange("flange", Domain::Translational), input("f")];

fn two_flanges(domain: Domain) -> &'static [PortSpec] {
    match domain {
        Domain::Rotational => ROT_AB,
        Domain::Translational => TRANS_AB,
    }
}
fn one_flange(domain: Domain) -> &'static [PortSpec] {
    match domain {
        Domain::Rotational => ROT_ONE,
        Domain::Translational => TRANS_ONE,
    }
}

/// Any element of the library, as added to a [`crate::compose::Network`] under a name.
#[derive(Clone, Debug)]
pub enum Component {
    /// Rotating body J (`flange_a`, `flange_b`).
    Inertia(Inertia),
    /// Sliding body m (`flange_a`, `flange_b`).
    Mass(Mass),
    /// Viscous damper d (`flange_a`, `flange_b`).
    Damper(Damper),
    /// Spring with parallel damper (`flange_a`, `flange_b`).
    Spring(Spring),
    /// Named massless rigid connection (`flange_a`, `flange_b`).
    Rigid(RigidConnection),
    /// Ideal gear φ = ratio·s (`flangeR`, `flangeT`).
    IdealGearR2T(IdealGearR2T),
    /// Ideal rotational gear φ_a = ratio·φ_b (`flange_a`, `flange_b`).
    IdealGear(IdealGear),
    /// The fixed frame (`flange`).
    Fixed(Fixed),
    /// Constant force or torque (`flange`).
    ConstantForce(ConstantForce),
    /// Resistor R (`p`, `n`).
    Resistor(Resistor),
    /// Inductor L or L(i) (`p`, `n`). In a network the component's name names it; the
    /// inductor's own `name` field is not used there.
    Inductor(Inductor),
    /// Rotational EMF k_τ (`p`, `n`, `flange`).
    Emf(Emf),
    /// Voltage source, current source or PI current controller (`p`, `n`).
    Source(Source),
    /// Electrical ground (`p`).
    Ground(Ground),
    /// A signal block (`u`, `u1`, `u2`, `u3` in; `y` out).
    Block(Block),
    /// Angle, position or speed sensor on a flange (`flange`; `phi`, `w`, `s` or `v` out).
    MotionSensor(MotionSensor),
    /// Signal-driven torque or force (`flange`; `tau` or `f` in).
    SignalForce(SignalForce),
    /// Current sensor in the loop (`p`, `n`; `i` out).
    CurrentSensor(CurrentSensor),
}

impl Component {
    /// The component's ports, in Modelica's names.
    pub fn ports(&self) -> &'static [PortSpec] {
        match self {
            Component::Inertia(_) => ROT_AB,
            Component::Mass(_) => TRANS_AB,
            Component::Damper(d) => two_flanges(d.domain),
            Component::Spring(s) => two_flanges(s.domain),
            Component::Rigid(r) => two_flanges(r.domain),
            Component::IdealGearR2T(_) => GEAR_R2T,
            Component::IdealGear(_) => ROT_AB,
            Component::Fixed(f) => one_flange(f.domain),
            Component::ConstantForce(c) => one_flange(c.domain),
            Component::Source(Source::SignalVoltage) => SIGNAL_VOLTAGE,
            Component::Source(Source::SignalCurrent) => SIGNAL_CURRENT,
            Component::Resistor(_) | Component::Inductor(_) | Component::Source(_) => PINS,
            Component::Emf(_) => EMF,
            Component::Ground(_) => GROUND,
            Component::Block(b) => match b {
                Block::Integrator { .. } | Block::Gain { .. } | Block::Limiter { .. } | Block::TransferFunction { .. } | Block::Sin => SISO,
                Block::Add { .. } | Block::Feedback | Block::Product => MISO2,
                Block::Add3 { .. } => MISO3,
                Block::Constant { .. } | Block::Step { .. } => SOURCE_ONLY,
                Block::Scope => SINK_ONLY,
            },
            Component::MotionSensor(m) => match (m.domain, m.velocity) {
                (Domain::Rotational, false) => ANGLE_SENSOR,
                (Domain::Rotational, true) => SPEED_SENSOR_ROT,
                (Domain::Translational, false) => POSITION_SENSOR,
                (Domain::Translational, true) => SPEED_SENSOR_TRA,
            },
            Component::SignalForce(f) => match f.domain {
                Domain::Rotational => TORQUE,
                Domain::Translational => FORCE,
            },
            Component::CurrentSensor(_) => CURRENT_SENSOR,
        }
    }

    /// The component's type in words, as in the Modelica library (`Inertia`, `SpringDamper`).
    pub fn type_name(&self) -> &'static str {
        match self {
            Component::Inertia(_) => "Inertia",
            Component::Mass(_) => "Mass",
            Component::Damper(_) => "Damper",
            Component::Spring(s) if matches!(s.law, SpringLaw::ElastoGap { .. }) => "ElastoGap",
            Component::Spring(_) => "SpringDamper",
            Component::Rigid(_) => "RigidConnection",
            Component::IdealGearR2T(_) => "IdealGearR2T",
            Component::IdealGear(_) => "IdealGear",
            Component::Fixed(_) => "Fixed",
            Component::ConstantForce(_) => "ConstantForce",
            Component::Resistor(_) => "Resistor",
            Component::Inductor(_) => "Inductor",
            Component::Emf(_) => "RotationalEMF",
            Component::Source(Source::Voltage(_)) => "SignalVoltage",
            Component::Source(Source::Current(_)) => "SignalCurrent",
            Component::Source(Source::PiController { .. }) => "PI current controller",
            Component::Source(Source::SignalVoltage) => "SignalVoltage",
            Component::Source(Source::SignalCurrent) => "SignalCurrent",
            Component::Ground(_) => "Ground",
            Component::Block(b) => b.type_name(),
            Component::MotionSensor(m) => match (m.domain, m.velocity) {
                (Domain::Rotational, false) => "AngleSensor",
                (Domain::Translational, false) => "PositionSensor",
                (_, true) => "SpeedSensor",
            },
            Component::SignalForce(f) => match f.domain {
                Domain::Rotational => "Torque",
                Domain::Translational => "Force",
            },
            Component::CurrentSensor(_) => "CurrentSensor",
        }
    }
}

macro_rules! into_component {
    ($($t:ident),*) => { $(
        impl From<$t> for Component {
            fn from(c: $t) -> Self {
                Component::$t(c)
            }
        }
    )* };
}
into_component!(
    Inertia,
    Mass,
    Damper,
    Spring,
    IdealGearR2T,
    IdealGear,
    Fixed,
    ConstantForce,
    Resistor,
    Inductor,
    Emf,
    Source,
    Ground,
    Block,
    MotionSensor,
    SignalForce,
    CurrentSensor
);

impl From<RigidConnection> for Component {
    fn from(c: RigidConnection) -> Self {
        Component::Rigid(c)
    }
}
