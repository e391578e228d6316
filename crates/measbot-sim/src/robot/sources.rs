//! The motor winding and what drives it (Tasks 1 and 4, section 1.2.1): voltage step,
//! ideal current step (no inductance, Preparation 5) or a PI current controller with a
//! saturated ±u_max output.
//!
//! One series loop: source `p` → `motor.R` → the inductors → `motor.emf` → source `n` (grounded),
//! the EMF's flange on the motor shaft.

use super::{speed_loop, Electrical, Fidelity, InductanceModel, Ripple, SpeedLoop};
use crate::compose::Network;
use crate::elements::{Emf, Ground, Inductor, Resistor, Source, StepSignal};
use crate::error::SimError;
use crate::params::{ParamKey as K, Parameters};

/// Adds the series loop (source, R, L, EMF) driving the flange `shaft`; with the speed loop
/// (`fidelity.speed_loop=pi`) the source is set by the speed controller
/// ([`speed_loop::add`]) following `speed_reference` [rad/s].
pub fn add(net: &mut Network, p: &Parameters, f: &Fidelity, shaft: &str, speed_reference: StepSignal) -> Result<(), SimError> {
    let t = p.get(K::InputStepTime);
    let name = if f.speed_loop == SpeedLoop::Pi {
        if f.electrical == Electrical::VoltageSource {
            return Err(SimError::invalid_model(
                "fidelity.speed_loop=pi with fidelity.source=voltage",
                "the speed controller commands a current: use fidelity.source=current (ideal current source) or controller (PI current controller, ±60 V)",
            ));
        }
        let controller = f.electrical == Electrical::CurrentController;
        speed_loop::add(net, p, f.tacho_ripple == Ripple::On, controller, speed_reference, shaft)?
    } else {
        ""
    };
    let (name, source) = match f.electrical {
        _ if !name.is_empty() => (name, None),
        Electrical::VoltageSource => (
            "source",
            Some(Source::Voltage(StepSignal {
                before: 0.0,
                after: p.get(K::InputVoltage),
                time: t,
            })),
        ),
        Electrical::CurrentSource => (
            "source",
            Some(Source::Current(StepSignal {
                before: 0.0,
                after: p.get(K::InputCurrent),
                time: t,
            })),
        ),
        Electrical::CurrentController => (
            "controller",
            Some(Source::PiController {
                reference: StepSignal {
                    before: 0.0,
                    after: p.get(K::InputCurrent),
                    time: t,
                },
                kp: p.get(K::ControllerKp),
                ki: p.get(K::ControllerKi),
                voltage_limit: p.get(K::ControllerVoltageLimit),
            }),
        ),
    };
    let l = p.get(K::MotorInductance);
    let inductors = match f.inductance {
        InductanceModel::None => vec![],
        InductanceModel::Linear => vec![Inductor::Linear {
            name: "motor.L".into(),
            inductance: l,
        }],
        InductanceModel::TwoInSeries => {
            let s = p.get(K::MotorInductanceSplit);
            vec![
                Inductor::Linear {
                    name: "motor.L1".into(),
                    inductance: s * l,
                },
                Inductor::Linear {
                    name: "motor.L2".into(),
                    inductance: (1.0 - s) * l,
                },
            ]
        }
        InductanceModel::Nonlinear => vec![Inductor::Nonlinear {
            name: "motor.L(i)".into(),
            k1: p.get(K::InductorK1),
            k2: p.get(K::InductorK2),
            k3: p.get(K::InductorK3),
        }],
    };
    let signal_driven = source.is_none();
    if let Some(source) = source {
        net.add(name, source)?;
    }
    // the speed loop's PI current controller measures the loop current with its ammeter
    let first = if name == "controller" && signal_driven {
        net.connect("controller.p", "controller.ammeter.p")?;
        "controller.ammeter.n".to_string()
    } else {
        format!("{name}.p")
    };
    net.add(
        "motor.R",
        Resistor {
            resistance: p.get(K::MotorResistance),
        },
    )?;
    net.connect(&first, "motor.R.p")?;
    let mut last = "motor.R.n".to_string();
    for inductor in inductors {
        let name = inductor.name().to_string();
        net.add(&name, inductor)?;
        net.connect(&last, &format!("{name}.p"))?;
        last = format!("{name}.n");
    }
    net.add(
        "motor.emf",
        Emf {
            constant: p.get(K::MotorTorqueConstant),
        },
    )?;
    net.connect(&last, "motor.emf.p")?;
    net.connect("motor.emf.n", &format!("{name}.n"))?;
    net.add("motor.ground", Ground)?;
    net.connect(&format!("{name}.n"), "motor.ground.p")?;
    net.connect("motor.emf.flange", shaft)
}
