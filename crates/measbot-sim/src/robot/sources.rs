//! The motor winding and what drives it (Tasks 1 and 4, section 1.2.1): voltage step,
//! ideal current step (no inductance, Preparation 5) or a PI current controller with a
//! saturated ±u_max output.

use super::motor::MotorFlanges;
use super::{Electrical, Fidelity, InductanceModel};
use crate::compose::Network;
use crate::elements::{Circuit, Emf, Inductor, Resistor, Source, StepSignal};
use crate::params::{ParamKey as K, Parameters};

/// Adds the series loop (source, R, L, EMF).
pub fn add(net: &mut Network, p: &Parameters, f: &Fidelity, motor: &MotorFlanges) {
    let t = p.get(K::InputStepTime);
    let source = match f.electrical {
        Electrical::VoltageSource => Source::Voltage(StepSignal {
            before: 0.0,
            after: p.get(K::InputVoltage),
            time: t,
        }),
        Electrical::CurrentSource => Source::Current(StepSignal {
            before: 0.0,
            after: p.get(K::InputCurrent),
            time: t,
        }),
        Electrical::CurrentController => Source::PiController {
            reference: StepSignal {
                before: 0.0,
                after: p.get(K::InputCurrent),
                time: t,
            },
            kp: p.get(K::ControllerKp),
            ki: p.get(K::ControllerKi),
            voltage_limit: p.get(K::ControllerVoltageLimit),
        },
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
    net.circuit(Circuit {
        source,
        resistors: vec![Resistor {
            name: "motor.R".into(),
            resistance: p.get(K::MotorResistance),
        }],
        inductors,
        emf: Emf {
            constant: p.get(K::MotorTorqueConstant),
            flange: motor.shaft,
        },
    });
}
