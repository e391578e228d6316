//! Step 0, the network builder: named components, Modelica-style connections between their
//! named ports, and the probes (output channels). Every reference is checked when it is made,
//! so a bad one is an [`SimError`] naming it, never a panic.

use crate::elements::{Component, Domain, PortKind, PortSpec};
use crate::error::SimError;
use std::collections::BTreeMap;

/// What a probe measures. Ports are named `component.port` (`arm.flange_a`).
#[derive(Clone, Debug, PartialEq)]
pub enum ProbeKind {
    /// Position s [m] or angle φ [rad] of a flange.
    Position(String),
    /// Velocity v [m/s] or ω [rad/s] of a flange.
    Velocity(String),
    /// Force [N] (or torque [N·m]) transmitted through the spring, damper, rigid connection or
    /// gear of that name, from its first flange to its second, positive in the second flange's
    /// direction (for a gear: the force f on `flangeT`).
    Force(String),
    /// Deflection δ [m] (or [rad]) of the spring of that name: the composer's deflection state,
    /// δ = s_a − s_b (its first flange's position minus its second's), the δ of its law
    /// F = f(δ) + d·(v_a − v_b), F acting on the second flange in its positive direction;
    /// 0 for a rigid connection of that name.
    Deflection(String),
    /// Loop current i [A] (leaving the source's pin `p`).
    Current,
    /// The value on a signal port's line (`gain1.y`, `scope1.u`): a block diagram's signal.
    Signal(String),
    /// Terminal voltage of the loop's source u = R·i + L(i)·di/dt + k_τ·ω [V].
    TerminalVoltage,
    /// Tachometer u_t = k_t·ω·(1 + r/2·sin(n·φ)) [V] on a rotational flange.
    Tachometer {
        /// The flange whose speed it measures (`motor.flange_b`).
        port: String,
        /// k_t [V·s/rad].
        gradient: f64,
        /// Peak-to-peak ripple r as a fraction (0 = off).
        ripple: f64,
        /// Ripple cycles n per revolution.
        cycles_per_rev: f64,
    },
}

/// A named output channel.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// Column name (`arm.position`).
    pub name: String,
    /// SI unit, from what it measures and the domain of its port.
    pub unit: &'static str,
    /// What it measures.
    pub kind: ProbeKind,
}

/// A component under its name.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    pub name: String,
    pub component: Component,
    /// Index of its first port in [`Network::ports`]; its ports follow in [`Component::ports`] order.
    pub first_port: usize,
}

/// A port of a component in the network.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Port {
    /// Index of the component in [`Network::entries`].
    pub component: usize,
    /// Name and kind.
    pub spec: PortSpec,
}

/// A set of connected components, before composition: components added by name
/// ([`Network::add`]), ports connected by name ([`Network::connect`]), outputs declared by name
/// ([`Network::probe`]); [`Network::compose`] turns it into a state-space [`super::System`].
///
/// ```
/// use measbot_sim::compose::{Network, ProbeKind};
/// use measbot_sim::elements::{Damper, Domain, Fixed, Inertia};
/// # fn main() -> Result<(), measbot_sim::SimError> {
/// let mut net = Network::new();
/// net.add("inertia1", Inertia { inertia: 0.01 })?;
/// net.add("damper1", Damper { domain: Domain::Rotational, damping: 0.1 })?;
/// net.add("fixed", Fixed { domain: Domain::Rotational })?;
/// net.connect("inertia1.flange_b", "damper1.flange_a")?;
/// net.connect("damper1.flange_b", "fixed.flange")?;
/// net.probe("speed", ProbeKind::Velocity("inertia1.flange_a".into()))?;
/// assert!(net.connect("inertia1.flange_c", "fixed.flange").is_err()); // no such port
/// let sys = net.compose()?;
/// assert_eq!(sys.n(), 2); // φ and ω of the inertia
/// # Ok(()) }
/// ```
#[derive(Clone, Debug, Default)]
pub struct Network {
    pub(crate) entries: Vec<Entry>,
    by_name: BTreeMap<String, usize>,
    pub(crate) ports: Vec<Port>,
    /// Pairs of connected ports (indices into `ports`), in the order they were connected.
    pub(crate) connections: Vec<(usize, usize)>,
    pub(crate) probes: Vec<Probe>,
}

impl Network {
    /// An empty network.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a component under a name that is unique in the network (hierarchical names with
    /// dots, like `belt.small_disc`, are fine). Its ports are then `name.port`.
    pub fn add(&mut self, name: &str, component: impl Into<Component>) -> Result<(), SimError> {
        let component = component.into();
        if name.trim().is_empty() || name != name.trim() {
            return Err(SimError::invalid_model(
                format!("component '{name}'"),
                "a component name must be non-empty, without leading or trailing spaces",
            ));
        }
        if let Some(&k) = self.by_name.get(name) {
            return Err(SimError::invalid_model(
                name,
                format!(
                    "a component of this name exists already (a {})",
                    self.entries[k].component.type_name()
                ),
            ));
        }
        let k = self.entries.len();
        self.by_name.insert(name.to_string(), k);
        let first_port = self.ports.len();
        self.ports.extend(component.ports().iter().map(|&spec| Port { component: k, spec }));
        self.entries.push(Entry {
            name: name.to_string(),
            component,
            first_port,
        });
        Ok(())
    }

    /// Connects two ports (Modelica `connect(a, b)`): equal positions and a force balance for
    /// flanges, equal potentials and a current balance for pins. Both ports must exist and be of
    /// the same kind (two rotational flanges, two translational flanges or two pins).
    pub fn connect(&mut self, a: &str, b: &str) -> Result<(), SimError> {
        let pa = self.port(a)?;
        let pb = self.port(b)?;
        let (ka, kb) = (self.ports[pa].spec.kind, self.ports[pb].spec.kind);
        if !ka.connects_to(kb) {
            return Err(SimError::invalid_model(
                format!("connect({a}, {b})"),
                format!(
                    "{a} is a {} and {b} a {}: only ports of the same kind connect{}",
                    ka.describe(),
                    kb.describe(),
                    if matches!((ka, kb), (PortKind::Flange(_), PortKind::Flange(_))) {
                        " (an IdealGearR2T converts rotation to translation)"
                    } else {
                        ""
                    }
                ),
            ));
        }
        self.connections.push((pa, pb));
        Ok(())
    }

    /// Declares an output channel. Its unit follows from what it measures (and the domain of
    /// the port). The names must be unique; the ports and components it names must exist.
    pub fn probe(&mut self, name: &str, kind: ProbeKind) -> Result<(), SimError> {
        let element = || format!("probe {name}");
        if self.probes.iter().any(|p| p.name == name) {
            return Err(SimError::invalid_model(element(), "a probe of this name exists already"));
        }
        let unit = match &kind {
            ProbeKind::Position(port) => self.flange_domain(port)?.position_unit(),
            ProbeKind::Velocity(port) => self.flange_domain(port)?.velocity_unit(),
            ProbeKind::Tachometer { port, .. } => {
                if self.flange_domain(port)? != Domain::Rotational {
                    return Err(SimError::invalid_model(
                        element(),
                        format!("a tachometer needs a rotational flange, {port} is translational"),
                    ));
                }
                "V"
            }
            ProbeKind::Force(component) => {
                let k = *self
                    .by_name
                    .get(component.as_str())
                    .ok_or_else(|| SimError::invalid_model(element(), format!("there is no component named '{component}'")))?;
                match &self.entries[k].component {
                    Component::Spring(s) => s.domain.force_unit(),
                    Component::Damper(d) => d.domain.force_unit(),
                    Component::Rigid(r) => r.domain.force_unit(),
                    Component::IdealGearR2T(_) => Domain::Translational.force_unit(),
                    Component::IdealGear(_) => Domain::Rotational.force_unit(),
                    c => {
                        return Err(SimError::invalid_model(
                            element(),
                            format!(
                                "'{component}' is a {}, which transmits no force between two flanges (probe a spring, damper, rigid connection or gear)",
                                c.type_name()
                            ),
                        ))
                    }
                }
            }
            ProbeKind::Deflection(component) => {
                let k = *self
                    .by_name
                    .get(component.as_str())
                    .ok_or_else(|| SimError::invalid_model(element(), format!("there is no component named '{component}'")))?;
                match &self.entries[k].component {
                    Component::Spring(s) => s.domain.position_unit(),
                    Component::Rigid(r) => r.domain.position_unit(),
                    c => {
                        return Err(SimError::invalid_model(
                            element(),
                            format!(
                                "'{component}' is a {}, which has no deflection (probe a spring or a rigid connection)",
                                c.type_name()
                            ),
                        ))
                    }
                }
            }
            ProbeKind::Current => "A",
            ProbeKind::TerminalVoltage => "V",
            ProbeKind::Signal(port) => {
                let p = self.port(port)?;
                if !matches!(self.ports[p].spec.kind, PortKind::Signal(_)) {
                    return Err(SimError::invalid_model(
                        element(),
                        format!("{port} is a {}, not a signal port", self.ports[p].spec.kind.describe()),
                    ));
                }
                self.signal_unit(p)
            }
        };
        self.probes.push(Probe {
            name: name.to_string(),
            unit,
            kind,
        });
        Ok(())
    }

    /// The components in the order they were added, with their names.
    pub fn components(&self) -> impl Iterator<Item = (&str, &Component)> + '_ {
        self.entries.iter().map(|e| (e.name.as_str(), &e.component))
    }

    /// The connections in the order they were made, as `component.port` pairs.
    pub fn connections(&self) -> impl Iterator<Item = (String, String)> + '_ {
        self.connections.iter().map(|&(a, b)| (self.port_name(a), self.port_name(b)))
    }

    /// The declared probes.
    pub fn probes(&self) -> &[Probe] {
        &self.probes
    }

    /// Full name `component.port` of port `p`.
    pub(crate) fn port_name(&self, p: usize) -> String {
        let port = &self.ports[p];
        format!("{}.{}", self.entries[port.component].name, port.spec.name)
    }

    /// Resolves `component.port` to a port index, or says what is wrong with the reference.
    pub(crate) fn port(&self, reference: &str) -> Result<usize, SimError> {
        let ports_of = |k: usize| {
            self.entries[k]
                .component
                .ports()
                .iter()
                .map(|p| p.name)
                .collect::<Vec<_>>()
                .join(", ")
        };
        if let Some(&k) = self.by_name.get(reference) {
            return Err(SimError::invalid_model(
                reference,
                format!(
                    "this is a component ({}), not a port: name one of its ports ({})",
                    self.entries[k].component.type_name(),
                    ports_of(k)
                ),
            ));
        }
        let Some((component, port)) = reference.rsplit_once('.') else {
            return Err(SimError::invalid_model(
                reference,
                "not a port reference: write component.port, e.g. inertia1.flange_a",
            ));
        };
        let k = *self
            .by_name
            .get(component)
            .ok_or_else(|| SimError::invalid_model(reference, format!("there is no component named '{component}'")))?;
        let e = &self.entries[k];
        let index = e.component.ports().iter().position(|p| p.name == port).ok_or_else(|| {
            SimError::invalid_model(
                reference,
                format!(
                    "the {} '{component}' has no port '{port}' (its ports: {})",
                    e.component.type_name(),
                    ports_of(k)
                ),
            )
        })?;
        Ok(e.first_port + index)
    }

    /// The unit of the signal on port `p`'s line when a sensor drives it (rad/s for a speed
    /// sensor, A for a current sensor); block signals carry no unit ("").
    fn signal_unit(&self, p: usize) -> &'static str {
        let component = &self.entries[self.ports[p].component].component;
        match component {
            Component::MotionSensor(m) => m.unit(),
            Component::CurrentSensor(_) => "A",
            _ => {
                // a sensor elsewhere on the same line, directly connected
                for &(a, b) in &self.connections {
                    let other = if a == p {
                        b
                    } else if b == p {
                        a
                    } else {
                        continue;
                    };
                    match &self.entries[self.ports[other].component].component {
                        Component::MotionSensor(m) => return m.unit(),
                        Component::CurrentSensor(_) => return "A",
                        _ => {}
                    }
                }
                ""
            }
        }
    }

    /// Domain of a flange port, or an error when the reference is bad or names a pin.
    fn flange_domain(&self, reference: &str) -> Result<Domain, SimError> {
        match self.ports[self.port(reference)?].spec.kind {
            PortKind::Flange(d) => Ok(d),
            PortKind::Pin => Err(SimError::invalid_model(
                reference,
                "an electrical pin, not a flange: it has no position or velocity",
            )),
            PortKind::Signal(_) => Err(SimError::invalid_model(
                reference,
                "a signal port, not a flange: it has no position or velocity",
            )),
        }
    }
}
