//! The class table: the Modelica Standard Library 4.0 classes measbot reads and writes, under
//! their exact class paths, with MSL's port names, parameter names and defaults, and the
//! measbot-own classes of [`MEASBOT_PACKAGE`] (what MSL lacks), written as real Modelica models.
//!
//! Sign conventions (MSL's, which the import maps onto measbot's elements):
//!
//! * Electrical: every two-pin class has `i = p.i` flowing from `p` through the component to
//!   `n` and `v = p.v − n.v`. A current source (`StepCurrent`, `ConstantCurrent`) imposes that
//!   `i`, so its current *enters* the external circuit at `n`; measbot's current source drives
//!   its loop current out of its `p`, hence MSL's `p`/`n` are measbot's `n`/`p`.
//! * `RotationalEMF`: v = k·w, flange.tau = −k·i (the rotor is driven by +k·i).
//! * Mechanics: `flange.f` (`flange.tau`) is the cut force acting *on* the component, so
//!   `ConstantForce` (flange.f = −f_constant) pushes the connected body with +f_constant, and
//!   `ConstantTorque` likewise with +tau_constant.
//! * Springs: f = c·(s_rel − s_rel0), s_rel = flange_b.s − flange_a.s, f = flange_b.f; the force
//!   on the body at `flange_b` is −f. measbot's spring force F = c·δ with δ = s_a − s_b acts with
//!   +F on `flange_b`: F = −f.
//! * `IdealGearR2T`: flangeR.phi = ratio·flangeT.s (ratio in rad/m); `IdealGear`:
//!   flange_a.phi = ratio·flange_b.phi.

use crate::elements::{Domain, PortKind, SignalDirection};

/// What a class of the table is, as measbot builds it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ClassRole {
    /// `Basic.Ground`: v = 0 at `p`.
    Ground,
    /// `Basic.Resistor`: v = R·i.
    Resistor,
    /// `Basic.Inductor`: v = L·der(i).
    Inductor,
    /// `Basic.RotationalEMF`: v = k·w, flange.tau = −k·i.
    Emf,
    /// `Sources.StepVoltage`: v = offset + (if time < startTime then 0 else V).
    StepVoltage,
    /// `Sources.ConstantVoltage`: v = V.
    ConstantVoltage,
    /// `Sources.StepCurrent`: i = offset + (if time < startTime then 0 else I).
    StepCurrent,
    /// `Sources.ConstantCurrent`: i = I.
    ConstantCurrent,
    /// `Rotational.Components.Inertia`: J·der(w) = flange_a.tau + flange_b.tau.
    Inertia,
    /// `Rotational.Components.Damper` or `Translational.Components.Damper`: f = d·v_rel.
    Damper(Domain),
    /// `…Components.Spring`: f = c·(s_rel − s_rel0).
    Spring(Domain),
    /// `…Components.SpringDamper`: f = c·(s_rel − s_rel0) + d·v_rel.
    SpringDamper(Domain),
    /// `Rotational.Components.IdealGear`: flange_a.phi = ratio·flange_b.phi.
    IdealGear,
    /// `Translational.Components.Rod` (of length L = 0): flange_a.s = flange_b.s.
    Rod,
    /// `…Components.Fixed`: flange.phi = phi0 (flange.s = s0).
    Fixed(Domain),
    /// `Rotational.Sources.ConstantTorque` / `Translational.Sources.ConstantForce`.
    ConstantForce(Domain),
    /// `Translational.Components.Mass`: m·der(v) = flange_a.f + flange_b.f.
    Mass,
    /// `Translational.Components.IdealGearR2T`: flangeR.phi = ratio·flangeT.s.
    IdealGearR2T,
    /// `Measbot.SaturatingInductor`: Φ = k1·atan(k2·i), der(Φ) = k3·v.
    SaturatingInductor,
    /// `Measbot.TanSpring`: f = (w·c/π)·tan(π·s_rel/w) + d·der(s_rel).
    TanSpring,
    /// `Measbot.PIController`: PI current controller acting as a voltage source, limited to ±Umax.
    PiController,
    /// `Measbot.Tachometer`: u = k·w·(1 + r/2·sin(n·phi)), a sensor (no torque on its flange).
    Tachometer,
    /// `Blocks.Continuous.Integrator`: der(y) = k·u.
    Integrator,
    /// `Blocks.Math.Gain`: y = k·u.
    Gain,
    /// `Blocks.Math.Add`: y = k1·u1 + k2·u2.
    Add,
    /// `Blocks.Math.Add3`: y = k1·u1 + k2·u2 + k3·u3.
    Add3,
    /// `Blocks.Math.Feedback`: y = u1 − u2.
    Feedback,
    /// `Blocks.Math.Product`: y = u1·u2.
    Product,
    /// `Blocks.Sources.Constant`: y = k.
    Constant,
    /// `Blocks.Sources.Step`: y = offset + (if time < startTime then 0 else height).
    Step,
    /// `Blocks.Nonlinear.Limiter`: y = clamp(u, uMin, uMax).
    Limiter,
    /// `Blocks.Continuous.TransferFunction`: y/u = b(s)/a(s).
    TransferFunction,
    /// `Measbot.Scope`: plots its input.
    Scope,
    /// `Analog.Sources.SignalVoltage`: v = p.v − n.v set by the input `v`.
    SignalVoltage,
    /// `Analog.Sources.SignalCurrent`: i = p.i set by the input `i`.
    SignalCurrent,
    /// `Rotational.Sources.Torque` / `Translational.Sources.Force`: flange.tau = −tau.
    SignalForce(Domain),
    /// `…Sensors.AngleSensor`, `PositionSensor` (false) or `SpeedSensor` (true).
    MotionSensor(Domain, bool),
    /// `Analog.Sensors.CurrentSensor`: i = p.i, p.v = n.v.
    CurrentSensor,
    /// A connector class (a subsystem's own port).
    Connector(PortKind),
}

/// A parameter of a class: its MSL name, its default (a binding or MSL's `start` value, which
/// a Modelica tool uses, with a warning, when the parameter is not set) and its unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// The parameter's name (`R`, `tau_constant`).
    pub name: &'static str,
    /// Its default value, if MSL has one.
    pub default: Option<f64>,
    /// Whether the default is only MSL's `start` value (the tool warns when it is used).
    pub start_only: bool,
    /// Its SI unit as MSL writes it (`Ohm`, `N.m`).
    pub unit: &'static str,
    /// Whether it is an array of reals (`TransferFunction.b = {1, 2}`); `default` is then its
    /// only element's default.
    pub array: bool,
}

/// One class of the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MslClass {
    /// The full class path (`Modelica.Electrical.Analog.Basic.Resistor`).
    pub path: &'static str,
    /// What measbot builds from it.
    pub role: ClassRole,
    /// Its ports (MSL names) and their kinds.
    pub ports: &'static [(&'static str, PortKind)],
    /// Its parameters.
    pub params: &'static [ParamSpec],
    /// Modifiers that are accepted and ignored when they have their default value
    /// (`useHeatPort = false`), with that value.
    pub ignored: &'static [(&'static str, f64)],
    /// Its equations, in MSL's symbols.
    pub equations: &'static str,
}

impl MslClass {
    /// The parameter named `name`.
    pub fn param(&self, name: &str) -> Option<&'static ParamSpec> {
        self.params.iter().find(|p| p.name == name)
    }

    /// The kind of port `name`.
    pub fn port(&self, name: &str) -> Option<PortKind> {
        self.ports.iter().find(|p| p.0 == name).map(|p| p.1)
    }

    /// The class's name without its package (`Resistor`).
    pub fn short_name(&self) -> &'static str {
        self.path.rsplit('.').next().unwrap_or(self.path)
    }

    /// MSL's sign of the class's cut force or torque `var`, in words, for a variable whose
    /// sign is not obvious from its name (shown beside it wherever it is plotted). A compliant
    /// element's `f` (`tau`) is the force on it at `flange_b`: f = c·(s_rel − s_rel0) + d·v_rel
    /// with s_rel = flange_b.s − flange_a.s, so f > 0 means tension only where flange_b lies
    /// on the +s side of flange_a (the exported robot's arm spring has its flange_b, the arm,
    /// below the nut: there f < 0 holds the arm up).
    pub fn sign_note(&self, var: &str) -> Option<&'static str> {
        match (self.role, var) {
            (ClassRole::Spring(Domain::Translational) | ClassRole::SpringDamper(Domain::Translational) | ClassRole::Damper(Domain::Translational) | ClassRole::TanSpring, "f") => {
                Some("MSL's sign: f = flange_b.f, > 0 when s_rel = flange_b.s − flange_a.s is above s_rel0 (or growing): tension if flange_b lies on the +s side of flange_a, compression if on the −s side")
            }
            (ClassRole::Spring(Domain::Rotational) | ClassRole::SpringDamper(Domain::Rotational) | ClassRole::Damper(Domain::Rotational), "tau") => {
                Some("MSL's sign: tau = flange_b.tau, > 0 when phi_rel = flange_b.phi − flange_a.phi is above phi_rel0, or growing")
            }
            _ => None,
        }
    }

    /// Whether the class is one of measbot's own (`Measbot.…`).
    pub fn is_measbot(&self) -> bool {
        self.path.starts_with("Measbot.")
    }

    /// Where port `port` sits on the class's icon, in MSL's icon coordinates (the icon spans
    /// {{-100,-100},{100,100}}): two-port classes have `p`, `flange_a`, `flangeR` at the left
    /// (−100, 0) and `n`, `flange_b`, `flangeT` at the right (100, 0); `Ground.p` and
    /// `RotationalEMF.p` at the top (0, 100), `RotationalEMF.n` at the bottom, its `flange` at
    /// the right; a source's `flange` at the right, `Fixed.flange` and a connector at the
    /// centre, a tachometer's `flange` at the left — as the MSL 4.0 icons place them.
    pub fn port_position(&self, port: &str) -> [f64; 2] {
        match (self.role, port) {
            // blocks: inputs on the left, the output on the right; Feedback's u2 below
            (ClassRole::Feedback, "u2") => [0.0, -100.0],
            (ClassRole::Add | ClassRole::Product, "u1") => [-100.0, 60.0],
            (ClassRole::Add | ClassRole::Product, "u2") => [-100.0, -60.0],
            (ClassRole::Add3, "u1") => [-100.0, 80.0],
            (ClassRole::Add3, "u3") => [-100.0, -80.0],
            (_, "u" | "u1" | "u2" | "tau") => [-100.0, 0.0],
            (ClassRole::SignalForce(Domain::Translational), "f") => [-100.0, 0.0],
            (_, "y") => [100.0, 0.0],
            (ClassRole::SignalVoltage, "v") | (ClassRole::SignalCurrent, "i") => [0.0, 100.0],
            (ClassRole::CurrentSensor, "i") => [0.0, -100.0],
            (ClassRole::MotionSensor(..), "flange") => [-100.0, 0.0],
            (ClassRole::MotionSensor(..), _) => [100.0, 0.0],
            (ClassRole::SignalForce(_), "flange") => [100.0, 0.0],
            (ClassRole::Ground, _) | (ClassRole::Emf, "p") => [0.0, 100.0],
            (ClassRole::Emf, "n") => [0.0, -100.0],
            (ClassRole::Emf, _) | (ClassRole::ConstantForce(_), _) => [100.0, 0.0],
            (ClassRole::Fixed(_), _) | (ClassRole::Connector(_), _) => [0.0, 0.0],
            (ClassRole::Tachometer, _) => [-100.0, 0.0],
            (_, "p" | "flange_a" | "flangeR") => [-100.0, 0.0],
            (_, "n" | "flange_b" | "flangeT") => [100.0, 0.0],
            _ => [0.0, -100.0],
        }
    }

    /// The palette group the class belongs to.
    pub fn library(&self) -> Library {
        if self.path.starts_with("Modelica.Blocks.") && !matches!(self.role, ClassRole::Connector(_)) || self.role == ClassRole::Scope {
            Library::Blocks
        } else if self.path.contains(".Sensors.") {
            Library::Sensors
        } else if self.is_measbot() {
            Library::Measbot
        } else if matches!(self.role, ClassRole::Connector(_)) {
            Library::Connectors
        } else if self.path.contains(".Sources.") {
            Library::Sources
        } else if self.path.starts_with("Modelica.Electrical.") {
            Library::Electrical
        } else if self.path.starts_with("Modelica.Mechanics.Rotational.") {
            Library::Rotational
        } else {
            Library::Translational
        }
    }
}

/// The palette groups of the workbench, by domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Library {
    /// `Modelica.Electrical.Analog.Basic`.
    Electrical,
    /// `Modelica.Mechanics.Rotational.Components`.
    Rotational,
    /// `Modelica.Mechanics.Translational.Components`.
    Translational,
    /// Voltage, current, torque and force sources.
    Sources,
    /// measbot's own classes (`Measbot.…`).
    Measbot,
    /// Signal blocks (`Modelica.Blocks`: integrator, gain, sums, step, …; measbot's scope).
    Blocks,
    /// Sensors turning a flange's motion or a loop's current into a signal.
    Sensors,
    /// A subsystem's own connectors (`…Interfaces.Flange_a`, `PositivePin`, …).
    Connectors,
}

impl Library {
    /// Every group, in the palette's order.
    pub const ALL: [Library; 8] = [
        Library::Electrical,
        Library::Rotational,
        Library::Translational,
        Library::Sources,
        Library::Blocks,
        Library::Sensors,
        Library::Measbot,
        Library::Connectors,
    ];

    /// The group's title.
    pub fn title(self) -> &'static str {
        match self {
            Library::Electrical => "Electrical",
            Library::Rotational => "Rotational",
            Library::Translational => "Translational",
            Library::Sources => "Sources",
            Library::Measbot => "measbot",
            Library::Blocks => "Blocks",
            Library::Sensors => "Sensors",
            Library::Connectors => "Subsystem connectors",
        }
    }

    /// The classes of the group, in the table's order.
    pub fn classes(self) -> impl Iterator<Item = &'static MslClass> {
        CLASSES.iter().filter(move |c| c.library() == self)
    }
}

const fn p(name: &'static str, default: f64, unit: &'static str) -> ParamSpec {
    ParamSpec {
        name,
        default: Some(default),
        start_only: false,
        unit,
        array: false,
    }
}
const fn s(name: &'static str, start: f64, unit: &'static str) -> ParamSpec {
    ParamSpec {
        name,
        default: Some(start),
        start_only: true,
        unit,
        array: false,
    }
}
const fn r(name: &'static str, unit: &'static str) -> ParamSpec {
    ParamSpec {
        name,
        default: None,
        start_only: false,
        unit,
        array: false,
    }
}
/// An array parameter whose default is the one-element array {default}.
const fn arr(name: &'static str, default: f64) -> ParamSpec {
    ParamSpec {
        name,
        default: Some(default),
        start_only: false,
        unit: "",
        array: true,
    }
}

const PIN: PortKind = PortKind::Pin;
const ROT: PortKind = PortKind::Flange(Domain::Rotational);
const TRA: PortKind = PortKind::Flange(Domain::Translational);
const PINS: &[(&str, PortKind)] = &[("p", PIN), ("n", PIN)];
const ROT_AB: &[(&str, PortKind)] = &[("flange_a", ROT), ("flange_b", ROT)];
const TRA_AB: &[(&str, PortKind)] = &[("flange_a", TRA), ("flange_b", TRA)];
const HEAT: &[(&str, f64)] = &[("useHeatPort", 0.0)];
const SUPPORT: &[(&str, f64)] = &[("useSupport", 0.0)];
const IN: PortKind = PortKind::Signal(SignalDirection::Input);
const OUT: PortKind = PortKind::Signal(SignalDirection::Output);
const SISO: &[(&str, PortKind)] = &[("u", IN), ("y", OUT)];
const MISO2: &[(&str, PortKind)] = &[("u1", IN), ("u2", IN), ("y", OUT)];

/// The table: every class measbot reads and writes.
pub const CLASSES: &[MslClass] = &[
    MslClass {
        path: "Modelica.Electrical.Analog.Basic.Ground",
        role: ClassRole::Ground,
        ports: &[("p", PIN)],
        params: &[],
        ignored: &[],
        equations: "p.v = 0",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Basic.Resistor",
        role: ClassRole::Resistor,
        ports: PINS,
        params: &[s("R", 1.0, "Ohm"), p("T_ref", 300.15, "K"), p("alpha", 0.0, "1/K")],
        ignored: HEAT,
        equations: "v = R*(1 + alpha*(T_heatPort - T_ref))*i (measbot: alpha = 0)",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Basic.Inductor",
        role: ClassRole::Inductor,
        ports: PINS,
        params: &[s("L", 1.0, "H")],
        ignored: &[],
        equations: "L*der(i) = v",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Basic.RotationalEMF",
        role: ClassRole::Emf,
        ports: &[("p", PIN), ("n", PIN), ("flange", ROT)],
        params: &[s("k", 1.0, "N.m/A")],
        ignored: SUPPORT,
        equations: "v = p.v - n.v; 0 = p.i + n.i; i = p.i; w = der(flange.phi); k*w = v; flange.tau = -k*i",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Sources.StepVoltage",
        role: ClassRole::StepVoltage,
        ports: PINS,
        params: &[s("V", 1.0, "V"), p("offset", 0.0, "V"), p("startTime", 0.0, "s")],
        ignored: &[],
        equations: "v = offset + (if time < startTime then 0 else V)",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Sources.ConstantVoltage",
        role: ClassRole::ConstantVoltage,
        ports: PINS,
        params: &[s("V", 1.0, "V")],
        ignored: &[],
        equations: "v = V",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Sources.StepCurrent",
        role: ClassRole::StepCurrent,
        ports: PINS,
        params: &[s("I", 1.0, "A"), p("offset", 0.0, "A"), p("startTime", 0.0, "s")],
        ignored: &[],
        equations: "i = offset + (if time < startTime then 0 else I) (i = p.i flows from p through the source to n)",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Sources.ConstantCurrent",
        role: ClassRole::ConstantCurrent,
        ports: PINS,
        params: &[s("I", 1.0, "A")],
        ignored: &[],
        equations: "i = I (i = p.i flows from p through the source to n)",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Components.Inertia",
        role: ClassRole::Inertia,
        ports: ROT_AB,
        params: &[s("J", 1.0, "kg.m2")],
        ignored: &[],
        equations: "phi = flange_a.phi = flange_b.phi; w = der(phi); a = der(w); J*a = flange_a.tau + flange_b.tau",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Components.Damper",
        role: ClassRole::Damper(Domain::Rotational),
        ports: ROT_AB,
        params: &[s("d", 0.0, "N.m.s/rad")],
        ignored: HEAT,
        equations: "phi_rel = flange_b.phi - flange_a.phi; w_rel = der(phi_rel); tau = d*w_rel; flange_b.tau = tau; flange_a.tau = -tau",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Components.Spring",
        role: ClassRole::Spring(Domain::Rotational),
        ports: ROT_AB,
        params: &[s("c", 1.0e5, "N.m/rad"), p("phi_rel0", 0.0, "rad")],
        ignored: &[],
        equations: "phi_rel = flange_b.phi - flange_a.phi; tau = c*(phi_rel - phi_rel0); flange_b.tau = tau; flange_a.tau = -tau",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Components.SpringDamper",
        role: ClassRole::SpringDamper(Domain::Rotational),
        ports: ROT_AB,
        params: &[s("c", 1.0e5, "N.m/rad"), s("d", 0.0, "N.m.s/rad"), p("phi_rel0", 0.0, "rad")],
        ignored: HEAT,
        equations: "tau = c*(phi_rel - phi_rel0) + d*w_rel",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Components.IdealGear",
        role: ClassRole::IdealGear,
        ports: ROT_AB,
        params: &[s("ratio", 1.0, "1")],
        ignored: SUPPORT,
        equations: "flange_a.phi = ratio*flange_b.phi; 0 = ratio*flange_a.tau + flange_b.tau",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Components.Fixed",
        role: ClassRole::Fixed(Domain::Rotational),
        ports: &[("flange", ROT)],
        params: &[p("phi0", 0.0, "rad")],
        ignored: &[],
        equations: "flange.phi = phi0",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Sources.ConstantTorque",
        role: ClassRole::ConstantForce(Domain::Rotational),
        ports: &[("flange", ROT)],
        params: &[r("tau_constant", "N.m")],
        ignored: SUPPORT,
        equations: "tau = -flange.tau; tau = tau_constant (drives the connected body with +tau_constant)",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Components.Mass",
        role: ClassRole::Mass,
        ports: TRA_AB,
        params: &[s("m", 1.0, "kg"), p("L", 0.0, "m")],
        ignored: &[],
        equations: "flange_a.s = s - L/2; flange_b.s = s + L/2; v = der(s); a = der(v); m*a = flange_a.f + flange_b.f",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Components.Spring",
        role: ClassRole::Spring(Domain::Translational),
        ports: TRA_AB,
        params: &[s("c", 1.0, "N/m"), p("s_rel0", 0.0, "m")],
        ignored: &[],
        equations: "s_rel = flange_b.s - flange_a.s; f = c*(s_rel - s_rel0); flange_b.f = f; flange_a.f = -f",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Components.SpringDamper",
        role: ClassRole::SpringDamper(Domain::Translational),
        ports: TRA_AB,
        params: &[s("c", 1.0, "N/m"), s("d", 0.0, "N.s/m"), p("s_rel0", 0.0, "m")],
        ignored: HEAT,
        equations: "f = c*(s_rel - s_rel0) + d*v_rel",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Components.Damper",
        role: ClassRole::Damper(Domain::Translational),
        ports: TRA_AB,
        params: &[s("d", 0.0, "N.s/m")],
        ignored: HEAT,
        equations: "s_rel = flange_b.s - flange_a.s; v_rel = der(s_rel); f = d*v_rel; flange_b.f = f; flange_a.f = -f",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Components.Rod",
        role: ClassRole::Rod,
        ports: TRA_AB,
        params: &[p("L", 0.0, "m")],
        ignored: &[],
        equations: "flange_a.s = s - L/2; flange_b.s = s + L/2; 0 = flange_a.f + flange_b.f",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Components.IdealGearR2T",
        role: ClassRole::IdealGearR2T,
        ports: &[("flangeR", ROT), ("flangeT", TRA)],
        params: &[s("ratio", 1.0, "rad/m")],
        ignored: SUPPORT,
        equations: "flangeR.phi = ratio*flangeT.s; 0 = ratio*flangeR.tau + flangeT.f",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Components.Fixed",
        role: ClassRole::Fixed(Domain::Translational),
        ports: &[("flange", TRA)],
        params: &[p("s0", 0.0, "m")],
        ignored: &[],
        equations: "flange.s = s0",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Sources.ConstantForce",
        role: ClassRole::ConstantForce(Domain::Translational),
        ports: &[("flange", TRA)],
        params: &[r("f_constant", "N")],
        ignored: SUPPORT,
        equations: "f = -flange.f; f = f_constant (pushes the connected body with +f_constant)",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Interfaces.Flange_a",
        role: ClassRole::Connector(ROT),
        ports: &[],
        params: &[],
        ignored: &[],
        equations: "connector: SI.Angle phi; flow SI.Torque tau",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Interfaces.Flange_b",
        role: ClassRole::Connector(ROT),
        ports: &[],
        params: &[],
        ignored: &[],
        equations: "connector: SI.Angle phi; flow SI.Torque tau",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Interfaces.Flange_a",
        role: ClassRole::Connector(TRA),
        ports: &[],
        params: &[],
        ignored: &[],
        equations: "connector: SI.Position s; flow SI.Force f",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Interfaces.Flange_b",
        role: ClassRole::Connector(TRA),
        ports: &[],
        params: &[],
        ignored: &[],
        equations: "connector: SI.Position s; flow SI.Force f",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Interfaces.PositivePin",
        role: ClassRole::Connector(PIN),
        ports: &[],
        params: &[],
        ignored: &[],
        equations: "connector: SI.ElectricPotential v; flow SI.Current i",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Interfaces.NegativePin",
        role: ClassRole::Connector(PIN),
        ports: &[],
        params: &[],
        ignored: &[],
        equations: "connector: SI.ElectricPotential v; flow SI.Current i",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Interfaces.Pin",
        role: ClassRole::Connector(PIN),
        ports: &[],
        params: &[],
        ignored: &[],
        equations: "connector: SI.ElectricPotential v; flow SI.Current i",
    },
    MslClass {
        path: "Modelica.Blocks.Continuous.Integrator",
        role: ClassRole::Integrator,
        ports: SISO,
        params: &[p("k", 1.0, "1"), p("y_start", 0.0, "")],
        ignored: &[("use_reset", 0.0), ("use_set", 0.0)],
        equations: "der(y) = k*u; y(0) = y_start",
    },
    MslClass {
        path: "Modelica.Blocks.Math.Gain",
        role: ClassRole::Gain,
        ports: SISO,
        params: &[s("k", 1.0, "1")],
        ignored: &[],
        equations: "y = k*u",
    },
    MslClass {
        path: "Modelica.Blocks.Math.Add",
        role: ClassRole::Add,
        ports: MISO2,
        params: &[p("k1", 1.0, ""), p("k2", 1.0, "")],
        ignored: &[],
        equations: "y = k1*u1 + k2*u2",
    },
    MslClass {
        path: "Modelica.Blocks.Math.Add3",
        role: ClassRole::Add3,
        ports: &[("u1", IN), ("u2", IN), ("u3", IN), ("y", OUT)],
        params: &[p("k1", 1.0, ""), p("k2", 1.0, ""), p("k3", 1.0, "")],
        ignored: &[],
        equations: "y = k1*u1 + k2*u2 + k3*u3",
    },
    MslClass {
        path: "Modelica.Blocks.Math.Feedback",
        role: ClassRole::Feedback,
        ports: MISO2,
        params: &[],
        ignored: &[],
        equations: "y = u1 - u2",
    },
    MslClass {
        path: "Modelica.Blocks.Math.Product",
        role: ClassRole::Product,
        ports: MISO2,
        params: &[],
        ignored: &[],
        equations: "y = u1*u2",
    },
    MslClass {
        path: "Modelica.Blocks.Sources.Constant",
        role: ClassRole::Constant,
        ports: &[("y", OUT)],
        params: &[s("k", 1.0, "")],
        ignored: &[],
        equations: "y = k",
    },
    MslClass {
        path: "Modelica.Blocks.Sources.Step",
        role: ClassRole::Step,
        ports: &[("y", OUT)],
        params: &[p("height", 1.0, ""), p("offset", 0.0, ""), p("startTime", 0.0, "s")],
        ignored: &[],
        equations: "y = offset + (if time < startTime then 0 else height)",
    },
    MslClass {
        path: "Modelica.Blocks.Nonlinear.Limiter",
        role: ClassRole::Limiter,
        ports: SISO,
        params: &[s("uMax", 1.0, ""), r("uMin", "")],
        ignored: &[],
        equations: "y = if u > uMax then uMax else if u < uMin then uMin else u (uMin = -uMax unless set)",
    },
    MslClass {
        path: "Modelica.Blocks.Continuous.TransferFunction",
        role: ClassRole::TransferFunction,
        ports: SISO,
        params: &[arr("b", 1.0), arr("a", 1.0)],
        ignored: &[],
        equations: "y(s)/u(s) = (b[1]*s^(nb-1) + ... + b[nb])/(a[1]*s^(na-1) + ... + a[na]); controller canonical form in x_scaled",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Sources.SignalVoltage",
        role: ClassRole::SignalVoltage,
        ports: &[("p", PIN), ("n", PIN), ("v", IN)],
        params: &[],
        ignored: &[],
        equations: "v = p.v - n.v (v is the input)",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Sources.SignalCurrent",
        role: ClassRole::SignalCurrent,
        ports: &[("p", PIN), ("n", PIN), ("i", IN)],
        params: &[],
        ignored: &[],
        equations: "i = p.i (the input; flows from p through the source to n)",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Sources.Torque",
        role: ClassRole::SignalForce(Domain::Rotational),
        ports: &[("flange", ROT), ("tau", IN)],
        params: &[],
        ignored: SUPPORT,
        equations: "flange.tau = -tau (drives the connected body with +tau)",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Sources.Force",
        role: ClassRole::SignalForce(Domain::Translational),
        ports: &[("flange", TRA), ("f", IN)],
        params: &[],
        ignored: SUPPORT,
        equations: "flange.f = -f (pushes the connected body with +f)",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Sensors.SpeedSensor",
        role: ClassRole::MotionSensor(Domain::Rotational, true),
        ports: &[("flange", ROT), ("w", OUT)],
        params: &[],
        ignored: &[],
        equations: "w = der(flange.phi); flange.tau = 0",
    },
    MslClass {
        path: "Modelica.Mechanics.Rotational.Sensors.AngleSensor",
        role: ClassRole::MotionSensor(Domain::Rotational, false),
        ports: &[("flange", ROT), ("phi", OUT)],
        params: &[],
        ignored: &[],
        equations: "phi = flange.phi; flange.tau = 0",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Sensors.SpeedSensor",
        role: ClassRole::MotionSensor(Domain::Translational, true),
        ports: &[("flange", TRA), ("v", OUT)],
        params: &[],
        ignored: &[],
        equations: "v = der(flange.s); flange.f = 0",
    },
    MslClass {
        path: "Modelica.Mechanics.Translational.Sensors.PositionSensor",
        role: ClassRole::MotionSensor(Domain::Translational, false),
        ports: &[("flange", TRA), ("s", OUT)],
        params: &[],
        ignored: &[],
        equations: "s = flange.s; flange.f = 0",
    },
    MslClass {
        path: "Modelica.Electrical.Analog.Sensors.CurrentSensor",
        role: ClassRole::CurrentSensor,
        ports: &[("p", PIN), ("n", PIN), ("i", OUT)],
        params: &[],
        ignored: &[],
        equations: "p.v = n.v; i = p.i (from p through the sensor to n)",
    },
    MslClass {
        path: "Modelica.Blocks.Interfaces.RealInput",
        role: ClassRole::Connector(IN),
        ports: &[],
        params: &[],
        ignored: &[],
        equations: "connector RealInput = input Real",
    },
    MslClass {
        path: "Modelica.Blocks.Interfaces.RealOutput",
        role: ClassRole::Connector(OUT),
        ports: &[],
        params: &[],
        ignored: &[],
        equations: "connector RealOutput = output Real",
    },
    MslClass {
        path: "Measbot.Scope",
        role: ClassRole::Scope,
        ports: &[("u", IN)],
        params: &[],
        ignored: &[],
        equations: "(plots u; no equation)",
    },
    MslClass {
        path: "Measbot.SaturatingInductor",
        role: ClassRole::SaturatingInductor,
        ports: PINS,
        params: &[p("k1", 1.0, "Wb"), p("k2", 1.0, "1/A"), p("k3", 1.0, "1")],
        ignored: &[],
        equations: "Phi = k1*atan(k2*i); der(Phi) = k3*v",
    },
    MslClass {
        path: "Measbot.TanSpring",
        role: ClassRole::TanSpring,
        ports: TRA_AB,
        params: &[p("c", 75000.0, "N/m"), p("w", 0.0012, "m"), p("d", 0.0, "N.s/m")],
        ignored: &[],
        equations: "s_rel = flange_b.s - flange_a.s; f = w*c/pi*tan(pi*s_rel/w) + d*der(s_rel); flange_b.f = f; flange_a.f = -f",
    },
    MslClass {
        path: "Measbot.PIController",
        role: ClassRole::PiController,
        ports: PINS,
        params: &[
            r("Kp", "V/A"),
            r("Ki", "V/(A.s)"),
            r("Umax", "V"),
            p("I", 1.0, "A"),
            p("offset", 0.0, "A"),
            p("startTime", 0.0, "s"),
        ],
        ignored: &[],
        equations: "iref = offset + (if time < startTime then 0 else I); e = iref + i; u_unsat = Kp*e + Ki*z; v = max(-Umax, min(Umax, u_unsat)); der(z) = e + (v - u_unsat)/Kp",
    },
    MslClass {
        path: "Measbot.Tachometer",
        role: ClassRole::Tachometer,
        ports: &[("flange", ROT)],
        params: &[r("k", "V.s/rad"), p("r", 0.0, "1"), p("n", 11.0, "1")],
        ignored: &[],
        equations: "flange.tau = 0; u = k*w*(1 + r/2*sin(n*phi))",
    },
];

/// A unit as MSL writes it (`Ohm`, `kg.m2`, `N.m.s/rad`) as measbot shows units (`Ω`,
/// `kg·m²`, `N·m·s/rad`).
pub fn pretty_unit(unit: &str) -> String {
    unit.replace("Ohm", "Ω").replace("m2", "m²").replace('.', "·")
}

/// The class at full path `path`, if the table has it.
pub fn lookup(path: &str) -> Option<&'static MslClass> {
    CLASSES.iter().find(|c| c.path == path)
}

/// The table's class of role `role` (the first, for roles two paths share).
pub fn by_role(role: ClassRole) -> Option<&'static MslClass> {
    CLASSES.iter().find(|c| c.role == role)
}

/// `package Measbot`: measbot's own classes as Modelica models with their equations, over MSL
/// connectors, so that another tool (OpenModelica) loads an exported file as it is. The import
/// recognises `Measbot.<Name>` by name and builds measbot's element; these equations document
/// the same physics for other tools.
pub const MEASBOT_PACKAGE: &str = r#"package Measbot "measbot's own components (what MSL 4.0 lacks) and the exported system models"
  model SaturatingInductor "Saturating coil of seed 001, Session 1 ex. 5: Phi = k1*atan(k2*i), der(Phi) = k3*v"
    extends Modelica.Electrical.Analog.Interfaces.OnePort;
    parameter Real k1(unit = "Wb") = 1 "Flux scale k1";
    parameter Real k2(unit = "1/A") = 1 "Current scale k2";
    parameter Real k3 = 1 "Voltage factor k3";
    Real Phi(unit = "Wb") "Flux linkage";
  equation
    Phi = k1*atan(k2*i);
    der(Phi) = k3*v;
  end SaturatingInductor;
  model TanSpring "Nonlinear spring of seed 001 eq. (2): f = (w*c/pi)*tan(pi*s_rel/w) + d*der(s_rel)"
    extends Modelica.Mechanics.Translational.Interfaces.PartialCompliant;
    parameter Real c(unit = "N/m") = 75000 "Stiffness at s_rel = 0";
    parameter Real w(unit = "m") = 0.0012 "Period of the tangent (singular at |s_rel| = w/2)";
    parameter Real d(unit = "N.s/m") = 0 "Parallel damping";
  equation
    f = w*c/Modelica.Constants.pi*tan(Modelica.Constants.pi*s_rel/w) + d*der(s_rel);
  end TanSpring;
  model PIController "PI current controller with anti-windup acting as a voltage source, output limited to +-Umax"
    extends Modelica.Electrical.Analog.Interfaces.OnePort;
    parameter Real Kp(unit = "V/A") "Proportional gain";
    parameter Real Ki(unit = "V/(A.s)") "Integral gain";
    parameter Real Umax(unit = "V") "Output limit";
    parameter Real I(unit = "A") = 1 "Height of the current reference step";
    parameter Real offset(unit = "A") = 0 "Current reference before the step";
    parameter Real startTime(unit = "s") = 0 "Step time";
    Real iref(unit = "A") "Current reference";
    Real e(unit = "A") "Control error: iref minus the current leaving p";
    Real z(unit = "A.s", start = 0, fixed = true) "Integral of the error";
    Real u_unsat(unit = "V") "Unlimited output";
  equation
    iref = offset + (if time < startTime then 0 else I);
    e = iref + i;
    u_unsat = Kp*e + Ki*z;
    v = max(-Umax, min(Umax, u_unsat));
    der(z) = e + (v - u_unsat)/Kp;
  end PIController;
  model Tachometer "Tachometer on a shaft: u = k*w*(1 + r/2*sin(n*phi)), no torque"
    parameter Real k(unit = "V.s/rad") "Gradient";
    parameter Real r = 0 "Peak-to-peak ripple as a fraction";
    parameter Real n = 11 "Ripple cycles per revolution";
    Modelica.Mechanics.Rotational.Interfaces.Flange_a flange "Measured shaft";
    Real phi(unit = "rad") "Shaft angle";
    Real w(unit = "rad/s") "Shaft speed";
    output Real u(unit = "V") "Tachometer voltage";
  equation
    phi = flange.phi;
    w = der(phi);
    flange.tau = 0;
    u = k*w*(1 + r/2*sin(n*phi));
  end Tachometer;
  block Scope "Plots its input in measbot (a sink: no equation)"
    Modelica.Blocks.Interfaces.RealInput u "The plotted signal";
  end Scope;
  annotation(uses(Modelica(version = "4.0.0")));
end Measbot;
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_measbot_package_parses_and_declares_every_measbot_class_of_the_table() {
        let file = crate::modelica::parse(MEASBOT_PACKAGE).expect("parses");
        for c in CLASSES.iter().filter(|c| c.is_measbot()) {
            let class = file.find_class(c.path).unwrap_or_else(|| panic!("{} declared", c.path));
            let declared: Vec<String> = class.parameters().iter().map(|p| p.name().to_string()).collect();
            for p in c.params {
                assert!(declared.iter().any(|d| d == p.name), "{}.{}", c.path, p.name);
            }
        }
    }

    #[test]
    fn units_read_as_the_catalogue_writes_them() {
        assert_eq!(pretty_unit("Ohm"), "Ω");
        assert_eq!(pretty_unit("kg.m2"), "kg·m²");
        assert_eq!(pretty_unit("N.m.s/rad"), "N·m·s/rad");
        assert_eq!(pretty_unit("V/(A.s)"), "V/(A·s)");
        assert_eq!(pretty_unit("1/A"), "1/A");
    }

    #[test]
    fn paths_are_unique() {
        for (i, a) in CLASSES.iter().enumerate() {
            assert!(CLASSES[i + 1..].iter().all(|b| b.path != a.path), "{}", a.path);
        }
    }
}
