//! The measurement robot, assembled from its physical components (Preparation 9):
//! [`motor`] → [`belt`] → [`screw`] → [`arm`], driven by one of the [`sources`].
//!
//! Each submodule adds its components to a [`Network`] by name and connects their ports
//! (the robot is the first user of the network-building API); [`build`] assembles them
//! according to the chosen [`Fidelity`] and composes the state-space system.

pub mod arm;
pub mod belt;
pub mod distance;
pub mod motor;
pub mod screw;
pub mod sources;
pub mod speed_loop;

use crate::choice::choice;
use crate::compose::{CausalityConflict, FlangeId, Network, ProbeKind, System};
use crate::elements::{Damper, Domain, Fixed, StepSignal};
use crate::error::{InvalidConfig, SimError};
use crate::params::{ParamKey as K, Parameters};
use crate::signals::Signal;

choice!(
    /// What drives the motor loop.
    Electrical, "fidelity.source" {
        /// Voltage source with R and L (Task 1).
        VoltageSource => "voltage",
        /// Ideal current source, no inductance (Tasks 4–8).
        CurrentSource => "current",
        /// PI current controller with ±60 V output driving R and L (section 1.2.1).
        CurrentController => "controller",
    }
);
choice!(
    /// Inductance model of the motor winding.
    InductanceModel, "fidelity.inductance" {
        /// No inductance (required with the ideal current source).
        None => "none",
        /// One linear inductor l_I.
        Linear => "linear",
        /// Two inductors in series with the same total (seed 001, exercise 4).
        TwoInSeries => "two-in-series",
        /// Φ = k₁·atan(k₂·i), dΦ/dt = k₃·u (seed 001, exercise 5).
        Nonlinear => "nonlinear",
    }
);
choice!(
    /// Elastic or rigid connection.
    Compliance, "fidelity.belt" {
        /// A spring (with optional damping).
        Elastic => "elastic",
        /// Ideal rigid connection: the two sides merge into one body.
        Rigid => "rigid",
    }
);
choice!(
    /// Force law of the arm spring.
    SpringLawChoice, "fidelity.spring_law" {
        /// F = k·δ.
        Linear => "linear",
        /// F = (0.0012·K/π)·tan(π/0.0012·δ), seed 001 eq. (2).
        Nonlinear => "nonlinear",
    }
);
choice!(
    /// What the motor drives.
    Load, "fidelity.load" {
        /// Motor alone, shaft free (mechanical time constant).
        FreeShaft => "free-shaft",
        /// Motor alone, shaft held (electrical time constant).
        LockedShaft => "locked-shaft",
        /// Belt, screw and arm (the whole robot).
        Robot => "robot",
    }
);
choice!(
    /// Initial state.
    Start, "fidelity.start" {
        /// At rest, all springs relaxed, x = 0 (the lab's setting: the arm first falls under gravity).
        Rest => "rest",
        /// Static equilibrium: the holding current (or voltage) balances gravity before the step.
        Equilibrium => "equilibrium",
    }
);
choice!(
    /// Tachometer ripple.
    Ripple, "fidelity.tacho_ripple" {
        /// Ideal tachometer.
        Off => "off",
        /// 5 % peak-to-peak ripple at 11 cycles per revolution.
        On => "on",
    }
);

choice!(
    /// Speed loop on the tachometer (section 1.2.2).
    SpeedLoop, "fidelity.speed_loop" {
        /// No speed loop: the source follows its own step (current, voltage or current reference).
        Off => "off",
        /// PI speed controller on the tachometer voltage commanding the motor current (through
        /// the ideal current source or the PI current controller).
        Pi => "pi",
    }
);

/// The modelling choices (fidelity switches) of one model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Fidelity {
    /// Source type.
    pub electrical: Electrical,
    /// Inductance model.
    pub inductance: InductanceModel,
    /// Belt elastic or rigid.
    pub belt: Compliance,
    /// Screw-to-arm spring elastic or rigid.
    pub arm_coupling: Compliance,
    /// Spring law of the arm spring.
    pub spring_law: SpringLawChoice,
    /// What the motor drives.
    pub load: Load,
    /// Initial state.
    pub start: Start,
    /// Tachometer ripple.
    pub tacho_ripple: Ripple,
    /// Speed loop on the tachometer.
    pub speed_loop: SpeedLoop,
}

impl Default for Fidelity {
    /// The whole robot with an ideal current source (Tasks 7–8).
    fn default() -> Self {
        Fidelity {
            electrical: Electrical::CurrentSource,
            inductance: InductanceModel::None,
            belt: Compliance::Elastic,
            arm_coupling: Compliance::Elastic,
            spring_law: SpringLawChoice::Linear,
            load: Load::Robot,
            start: Start::Rest,
            tacho_ripple: Ripple::Off,
            speed_loop: SpeedLoop::Off,
        }
    }
}

impl Fidelity {
    /// Option keys and current values, for reports and URLs.
    pub fn options(&self) -> Vec<(&'static str, &'static str)> {
        vec![
            (Electrical::KEY, self.electrical.as_str()),
            (InductanceModel::KEY, self.inductance.as_str()),
            (Compliance::KEY, self.belt.as_str()),
            ("fidelity.arm_coupling", self.arm_coupling.as_str()),
            (SpringLawChoice::KEY, self.spring_law.as_str()),
            (Load::KEY, self.load.as_str()),
            (Start::KEY, self.start.as_str()),
            (Ripple::KEY, self.tacho_ripple.as_str()),
            (SpeedLoop::KEY, self.speed_loop.as_str()),
        ]
    }

    /// Sets one option by key; `Ok(false)` when the key is not a fidelity option.
    pub fn set(&mut self, key: &str, value: &str) -> Result<bool, SimError> {
        match key {
            Electrical::KEY => self.electrical = Electrical::parse(value)?,
            InductanceModel::KEY => self.inductance = InductanceModel::parse(value)?,
            Compliance::KEY => self.belt = Compliance::parse(value)?,
            "fidelity.arm_coupling" => {
                self.arm_coupling = Compliance::parse(value).map_err(|e| match e {
                    SimError::Invalid(InvalidConfig::BadChoice { value, allowed, .. }) => InvalidConfig::BadChoice {
                        key: key.into(),
                        value,
                        allowed,
                    }
                    .into(),
                    e => e,
                })?
            }
            SpringLawChoice::KEY => self.spring_law = SpringLawChoice::parse(value)?,
            Load::KEY => self.load = Load::parse(value)?,
            Start::KEY => self.start = Start::parse(value)?,
            Ripple::KEY => self.tacho_ripple = Ripple::parse(value)?,
            SpeedLoop::KEY => self.speed_loop = SpeedLoop::parse(value)?,
            _ => return Ok(false),
        }
        Ok(true)
    }
}

/// A composed model: the system and its initial state.
#[derive(Clone, Debug)]
pub struct Model {
    /// The state-space system.
    pub system: System,
    /// Initial state x(0).
    pub x0: Vec<f64>,
    /// The arm flange (when the robot is built).
    pub arm_flange: Option<FlangeId>,
    /// The motor shaft flange.
    pub motor_flange: FlangeId,
    /// Holding value of the source signal when starting at equilibrium.
    pub holding_input: Option<f64>,
}

/// The composer's causality rule for the motor loop, worded in the fidelity keys that produce
/// the conflicting combination.
fn refusal(conflict: &CausalityConflict, f: &Fidelity) -> SimError {
    let remedy = match conflict {
        CausalityConflict::CurrentSourceWithInductance { .. } => {
            "Use fidelity.inductance=none (the lab's choice), or fidelity.source=voltage or controller"
        }
        CausalityConflict::VoltageSourceWithoutInductance { .. } => "Choose fidelity.inductance=linear, two-in-series or nonlinear",
    };
    SimError::invalid_model(
        "motor circuit",
        format!(
            "{}={} with {}={}: {conflict}. {remedy}",
            Electrical::KEY,
            f.electrical.as_str(),
            InductanceModel::KEY,
            f.inductance.as_str()
        ),
    )
}

/// Adds a damper `name` from the flange `port` to the frame (its own `Fixed`, `name.frame`).
pub(crate) fn friction(net: &mut Network, name: &str, port: &str, domain: Domain, damping: f64) -> Result<(), SimError> {
    net.add(name, Damper { domain, damping })?;
    let frame = format!("{name}.frame");
    net.add(&frame, Fixed { domain })?;
    net.connect(port, &format!("{name}.flange_a"))?;
    net.connect(&format!("{name}.flange_b"), &format!("{frame}.flange"))
}

/// The robot's network for these parameters and modelling choices, not yet composed.
pub fn network(p: &Parameters, f: &Fidelity) -> Result<Network, SimError> {
    network_with_reference(p, f, speed_loop::reference_from(p))
}

/// [`network`] with the speed loop following `speed_reference` [rad/s] instead of the
/// parameters' step (the distance measurement's phases); without the speed loop it is unused.
pub fn network_with_reference(p: &Parameters, f: &Fidelity, speed_reference: StepSignal) -> Result<Network, SimError> {
    let mut net = Network::new();
    motor::add(&mut net, p)?;
    match f.load {
        Load::FreeShaft => {}
        Load::LockedShaft => {
            net.add(
                "motor.lock",
                Fixed {
                    domain: Domain::Rotational,
                },
            )?;
            net.connect(motor::SHAFT, "motor.lock.flange")?;
        }
        Load::Robot => {
            belt::add(&mut net, p, f, motor::SHAFT)?;
            screw::add(&mut net, p, belt::OUTPUT)?;
            arm::add(&mut net, p, f, screw::NUT)?;
            net.probe(Signal::ArmPosition.name(), ProbeKind::Position(arm::FLANGE.into()))?;
            net.probe(Signal::ArmVelocity.name(), ProbeKind::Velocity(arm::FLANGE.into()))?;
        }
    }
    net.probe(Signal::MotorSpeed.name(), ProbeKind::Velocity(motor::SHAFT.into()))?;
    net.probe(Signal::MotorCurrent.name(), ProbeKind::Current)?;
    net.probe(Signal::MotorVoltage.name(), ProbeKind::TerminalVoltage)?;
    if f.load == Load::Robot {
        net.probe(Signal::SpringForce.name(), ProbeKind::Force(arm::SPRING.into()))?;
        net.probe(Signal::BeltForce.name(), ProbeKind::Force(belt::BELT.into()))?;
        net.probe(Signal::SpringDeflection.name(), ProbeKind::Deflection(arm::SPRING.into()))?;
        net.probe(Signal::BeltElongation.name(), ProbeKind::Deflection(belt::BELT.into()))?;
        // what the schematic draws: the screw's angle and the spring's lower end
        net.probe(Signal::LargeDiscAngle.name(), ProbeKind::Position(belt::OUTPUT.into()))?;
        net.probe(Signal::NutPosition.name(), ProbeKind::Position(screw::NUT.into()))?;
    }
    net.probe(Signal::MotorAngle.name(), ProbeKind::Position(motor::SHAFT.into()))?;
    net.probe(
        Signal::TachoVoltage.name(),
        ProbeKind::Tachometer {
            port: motor::SHAFT.into(),
            gradient: p.get(K::TachoGradient),
            ripple: if f.tacho_ripple == Ripple::On { p.get(K::TachoRipple) } else { 0.0 },
            cycles_per_rev: p.get(K::TachoRippleCycles),
        },
    )?;
    sources::add(&mut net, p, f, motor::SHAFT, speed_reference)?;
    Ok(net)
}

/// Builds and composes the model for these parameters and modelling choices.
pub fn build(p: &Parameters, f: &Fidelity) -> Result<Model, SimError> {
    compose_model(&network(p, f)?, p, f)
}

/// Composes a robot network built for `p` and `f` (by [`network`], possibly with more
/// components added) and chooses its initial state.
pub fn compose_model(net: &Network, p: &Parameters, f: &Fidelity) -> Result<Model, SimError> {
    // compose refuses a causality conflict itself; only then is it worded with the fidelity keys
    // (checking first would build the netlist twice on every slider step)
    let mut system = match net.compose() {
        Ok(system) => system,
        Err(e) => {
            return Err(match net.causality_conflict()? {
                Some(conflict) => refusal(&conflict, f),
                None => e,
            })
        }
    };
    let arm_flange = match f.load {
        Load::Robot => Some(system.flange(arm::FLANGE)?),
        _ => None,
    };
    let motor_flange = system.flange(motor::SHAFT)?;
    let mut x0 = vec![0.0; system.n()];
    for &(k, v) in system.block_initial_values() {
        x0[k] = v;
    }
    let mut holding_input = None;
    if f.start == Start::Equilibrium {
        let anchor = arm_flange.ok_or_else(|| {
            SimError::invalid_model(
                "fidelity.start=equilibrium",
                "it needs the whole robot (fidelity.load=robot): the motor alone has no static load",
            )
        })?;
        if f.speed_loop == SpeedLoop::Pi {
            let (x, hold) = speed_loop_equilibrium(&system, p, f)?;
            x0 = x;
            holding_input = Some(hold);
        } else {
            let equilibrium = system.static_equilibrium(anchor)?;
            x0 = equilibrium.state;
            let hold = equilibrium.holding_input;
            let s = system.signal;
            system.signal = StepSignal {
                before: hold,
                after: hold + (s.after - s.before),
                time: s.time,
            };
            holding_input = Some(hold);
        }
    }
    Ok(Model {
        system,
        x0,
        arm_flange,
        motor_flange,
        holding_input,
    })
}

/// The holding state under the speed loop: the same robot's static equilibrium under the ideal
/// current source (holding current i_h, arm at 0), its states carried over by name; the speed
/// controller's integral part holds i_h (the speed error is 0 at rest), the current
/// controller's integral part the holding voltage R·i_h; springs not in the open-loop model
/// (contact gaps) take the deflection of their flanges' positions. Returns (x₀, i_h).
fn speed_loop_equilibrium(system: &System, p: &Parameters, f: &Fidelity) -> Result<(Vec<f64>, f64), SimError> {
    let open = Fidelity {
        speed_loop: SpeedLoop::Off,
        electrical: Electrical::CurrentSource,
        inductance: InductanceModel::None,
        ..*f
    };
    let open_model = build(p, &open)?;
    let hold = open_model.holding_input.unwrap_or(0.0);
    let mut x0 = vec![0.0; system.n()];
    let mut unmatched = Vec::new();
    for (k, s) in system.states.iter().enumerate() {
        match open_model.system.state_index(&s.name) {
            Some(j) => x0[k] = open_model.x0[j],
            None => unmatched.push(k),
        }
    }
    for k in unmatched {
        let name = system.states[k].name.as_str();
        x0[k] = if name == format!("{}.y", speed_loop::INTEGRATOR) {
            hold
        } else if name == "controller.integral.y" {
            p.get(K::MotorResistance) * hold
        } else if system.current_state() == Some(k) {
            hold
        } else {
            0.0
        };
    }
    for k in 0..system.n() {
        if let Some(d) = system.deflection_from_positions(k, &x0) {
            if open_model.system.state_index(&system.states[k].name).is_none() {
                x0[k] = d;
            }
        }
    }
    if p.get(K::SpeedLoopKi) == 0.0 && hold != 0.0 {
        return Err(SimError::invalid_model(
            "fidelity.start=equilibrium",
            format!(
                "with speed_loop.ki = 0 the speed loop holds the arm only with a speed error (it needs {} A): use fidelity.start=rest or a nonzero speed_loop.ki",
                crate::params::fmt_num(hold)
            ),
        ));
    }
    Ok((x0, hold))
}

#[cfg(test)]
mod tests {
    use crate::params::ParamKey as K;
    use crate::scenario::{Run, Scenario};
    use crate::signals::Signal;

    /// The deflection channels against the positions they are defined by: δ = x_nut − x_arm
    /// (every body starts at 0, relaxed) and δ_b = r_1·φ_motor − r_2·φ_2 (the small disc turns
    /// with the motor), and against the force laws F = k_a·δ, F_b = k_b·δ_b (no dampers), over the
    /// robot's current-step run; under gravity at rest δ → m·g/k_a > 0.
    #[test]
    fn spring_deflection_and_belt_elongation_channels() {
        let run = Run::new(Scenario::RobotCurrentStep);
        let res = run.simulate().unwrap();
        let p = &run.params;
        let ch = |s: Signal| res.require(s).unwrap();
        let (d, e) = (ch(Signal::SpringDeflection), ch(Signal::BeltElongation));
        let (nut, arm) = (ch(Signal::NutPosition), ch(Signal::ArmPosition));
        let (phi_m, phi_2) = (ch(Signal::MotorAngle), ch(Signal::LargeDiscAngle));
        let (f, fb) = (ch(Signal::SpringForce), ch(Signal::BeltForce));
        let (r1, r2) = (p.get(K::BeltSmallDiscRadius), p.get(K::BeltLargeDiscRadius));
        let mut peak = (0.0_f64, 0.0_f64);
        for k in 0..res.times.len() {
            peak = (peak.0.max(d[k].abs()), peak.1.max(e[k].abs()));
            assert!(
                (d[k] - (nut[k] - arm[k])).abs() <= 1e-9 * (1e-3 + nut[k].abs()),
                "t = {}",
                res.times[k]
            );
            assert!((e[k] - (r1 * phi_m[k] - r2 * phi_2[k])).abs() <= 1e-9 * (1e-3 + (r1 * phi_m[k]).abs()));
            assert!((f[k] - p.get(K::ArmSpringStiffness) * d[k]).abs() <= 1e-9 * f[k].abs().max(1.0));
            assert!((fb[k] - p.get(K::BeltStiffness) * e[k]).abs() <= 1e-9 * fb[k].abs().max(1.0));
        }
        assert!(peak.0 > 1e-4 && peak.1 > 1e-6, "the channels move: {peak:?}");
        let col = res.to_csv();
        let header = col.lines().next().unwrap();
        assert!(
            header.contains("spring.deflection [m]") && header.contains("belt.elongation [m]"),
            "{header}"
        );
        // held at equilibrium the arm hangs m·g/k_a below the nut (δ > 0)
        let mut held = Run::new(Scenario::RobotCurrentStep);
        held.fidelity.start = super::Start::Equilibrium;
        let res = held.simulate().unwrap();
        let d0 = res.require(Signal::SpringDeflection).unwrap()[0];
        let sag = p.get(K::ArmMass) * p.get(K::ArmGravity) / p.get(K::ArmSpringStiffness);
        assert!((d0 - sag).abs() < 1e-12 * sag, "δ(0) = {d0}, m·g/k = {sag}");
    }
}
