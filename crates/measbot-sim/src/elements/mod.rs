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

pub mod electrical;
pub mod mechanical;

pub use electrical::{Emf, Ground, Inductor, Resistor, Source, StepSignal};
pub use mechanical::{ConstantForce, Damper, Domain, Fixed, IdealGear, IdealGearR2T, Inertia, Mass, RigidConnection, Spring, SpringLaw};

/// What a port connects to: a mechanical flange of one domain or an electrical pin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PortKind {
    /// A flange: position s (or angle φ) and the force (or torque) cut there.
    Flange(Domain),
    /// An electrical pin: potential v and current i.
    Pin,
}

impl PortKind {
    /// The kind in words (`rotational flange`, `electrical pin`).
    pub fn describe(self) -> &'static str {
        match self {
            PortKind::Flange(Domain::Rotational) => "rotational flange",
            PortKind::Flange(Domain::Translational) => "translational flange",
            PortKind::Pin => "electrical pin",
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

const ROT_AB: &[PortSpec] = &[flange("flange_a", Domain::Rotational), flange("flange_b", Domain::Rotational)];
const TRANS_AB: &[PortSpec] = &[flange("flange_a", Domain::Translational), flange("flange_b", Domain::Translational)];
const ROT_ONE: &[PortSpec] = &[flange("flange", Domain::Rotational)];
const TRANS_ONE: &[PortSpec] = &[flange("flange", Domain::Translational)];
const GEAR_R2T: &[PortSpec] = &[flange("flangeR", Domain::Rotational), flange("flangeT", Domain::Translational)];
const PINS: &[PortSpec] = &[pin("p"), pin("n")];
const EMF: &[PortSpec] = &[pin("p"), pin("n"), flange("flange", Domain::Rotational)];
const GROUND: &[PortSpec] = &[pin("p")];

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
            Component::Resistor(_) | Component::Inductor(_) | Component::Source(_) => PINS,
            Component::Emf(_) => EMF,
            Component::Ground(_) => GROUND,
        }
    }

    /// The component's type in words, as in the Modelica library (`Inertia`, `SpringDamper`).
    pub fn type_name(&self) -> &'static str {
        match self {
            Component::Inertia(_) => "Inertia",
            Component::Mass(_) => "Mass",
            Component::Damper(_) => "Damper",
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
            Component::Ground(_) => "Ground",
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
    Ground
);

impl From<RigidConnection> for Component {
    fn from(c: RigidConnection) -> Self {
        Component::Rigid(c)
    }
}
