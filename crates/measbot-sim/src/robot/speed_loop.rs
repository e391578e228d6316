//! The speed loop on the tachometer (seed 000 §1.2.2: "design a controller which controls the
//! motor angular velocity by feedback from the tachometer"), drawn from Modelica.Blocks in the
//! network like any other component:
//!
//! u_t = k_t·ω·(1 + r_t/2·sin(n_t·φ))            (tachometer, ripple only with fidelity.tacho_ripple=on)
//! e = k_t·ω_ref − u_t                           [V]
//! i_cmd = K_p,ω·e + y_I,  dy_I/dt = K_i,ω·e     [A]  (y_I: the integral part, a state)
//!
//! The command drives the motor current through a `SignalCurrent` (the ideal current source) or
//! through the PI current controller of §1.2.1, also drawn from blocks, into a `SignalVoltage`:
//!
//! e_i = i_cmd − i,  u* = K_p·e_i + y_c,  u = clamp(u*, ±u_max),
//! dy_c/dt = K_i·(e_i + (u − u*)/K_p)            (the same back-calculation anti-windup as the
//!                                                 built-in controller, [`crate::compose::System`])

use crate::compose::Network;
use crate::elements::{Block, CurrentSensor, Domain, MotionSensor, Source, StepSignal};
use crate::error::SimError;
use crate::params::{ParamKey as K, Parameters};

/// The speed controller's integrator (its output y_I [A] is a state).
pub const INTEGRATOR: &str = "speed.integral";

/// The line carrying the tachometer voltage u_t [V] as the controller reads it.
pub const TACHO_OUTPUT_LINE: &str = "speed.error.u2";

/// The speed reference ω_ref(t) [rad/s] from the parameters: 0 before `input.step_time`,
/// `speed_loop.reference` after.
pub fn reference_from(p: &Parameters) -> StepSignal {
    StepSignal {
        before: 0.0,
        after: p.get(K::SpeedLoopReference),
        time: p.get(K::InputStepTime),
    }
}

/// Adds the tachometer signal chain on the flange `shaft`; returns the port of its output u_t.
fn tachometer(net: &mut Network, p: &Parameters, ripple: bool, shaft: &str) -> Result<String, SimError> {
    let speed = MotionSensor {
        domain: Domain::Rotational,
        velocity: true,
    };
    net.add("tacho.speed", speed)?;
    net.connect(shaft, "tacho.speed.flange")?;
    net.add("tacho.gain", Block::Gain { k: p.get(K::TachoGradient) })?;
    net.connect("tacho.speed.w", "tacho.gain.u")?;
    if !ripple {
        return Ok("tacho.gain.y".into());
    }
    // u_t = (k_t·ω)·(1 + r_t/2·sin(n_t·φ))
    let angle = MotionSensor {
        domain: Domain::Rotational,
        velocity: false,
    };
    net.add("tacho.angle", angle)?;
    net.connect(shaft, "tacho.angle.flange")?;
    net.add("tacho.cycles", Block::Gain { k: p.get(K::TachoRippleCycles) })?;
    net.connect("tacho.angle.phi", "tacho.cycles.u")?;
    net.add("tacho.sin", Block::Sin)?;
    net.connect("tacho.cycles.y", "tacho.sin.u")?;
    net.add("tacho.one", Block::Constant { k: 1.0 })?;
    net.add(
        "tacho.ripple",
        Block::Add {
            k1: 0.5 * p.get(K::TachoRipple),
            k2: 1.0,
        },
    )?;
    net.connect("tacho.sin.y", "tacho.ripple.u1")?;
    net.connect("tacho.one.y", "tacho.ripple.u2")?;
    net.add("tacho.output", Block::Product)?;
    net.connect("tacho.gain.y", "tacho.output.u1")?;
    net.connect("tacho.ripple.y", "tacho.output.u2")?;
    Ok("tacho.output.y".into())
}

/// Adds the PI speed controller with its reference `reference` [rad/s]; returns the port of its
/// current command i_cmd [A].
fn speed_controller(net: &mut Network, p: &Parameters, reference: StepSignal, tacho: &str) -> Result<String, SimError> {
    let kt = p.get(K::TachoGradient);
    net.add(
        "speed.reference",
        Block::Step {
            height: reference.after - reference.before,
            offset: reference.before,
            start_time: reference.time,
        },
    )?;
    net.add("speed.reference_voltage", Block::Gain { k: kt })?;
    net.connect("speed.reference.y", "speed.reference_voltage.u")?;
    net.add("speed.error", Block::Feedback)?;
    net.connect("speed.reference_voltage.y", "speed.error.u1")?;
    net.connect(tacho, TACHO_OUTPUT_LINE)?;
    net.add("speed.proportional", Block::Gain { k: p.get(K::SpeedLoopKp) })?;
    net.connect("speed.error.y", "speed.proportional.u")?;
    net.add(
        INTEGRATOR,
        Block::Integrator {
            k: p.get(K::SpeedLoopKi),
            y_start: 0.0,
        },
    )?;
    net.connect("speed.error.y", &format!("{INTEGRATOR}.u"))?;
    net.add("speed.command", Block::Add { k1: 1.0, k2: 1.0 })?;
    net.connect("speed.proportional.y", "speed.command.u1")?;
    net.connect(&format!("{INTEGRATOR}.y"), "speed.command.u2")?;
    Ok("speed.command.y".into())
}

/// Adds the speed loop: the tachometer on `shaft`, the PI speed controller, and what turns its
/// command into the motor current — an ideal `SignalCurrent` named `source` (`controller` =
/// false) or the PI current controller into a `SignalVoltage` named `controller` with an
/// ammeter. Returns the source's name: its pins `p` and `n` close the motor loop.
pub fn add(net: &mut Network, p: &Parameters, ripple: bool, controller: bool, reference: StepSignal, shaft: &str) -> Result<&'static str, SimError> {
    let tacho = tachometer(net, p, ripple, shaft)?;
    let command = speed_controller(net, p, reference, &tacho)?;
    if !controller {
        net.add("source", Source::SignalCurrent)?;
        net.connect(&command, "source.i")?;
        return Ok("source");
    }
    let kp = p.get(K::ControllerKp);
    let u_max = p.get(K::ControllerVoltageLimit);
    net.add("controller", Source::SignalVoltage)?;
    net.add("controller.ammeter", CurrentSensor)?;
    net.add("controller.error", Block::Feedback)?;
    net.connect(&command, "controller.error.u1")?;
    net.connect("controller.ammeter.i", "controller.error.u2")?;
    net.add("controller.proportional", Block::Gain { k: kp })?;
    net.connect("controller.error.y", "controller.proportional.u")?;
    net.add(
        "controller.integral",
        Block::Integrator {
            k: p.get(K::ControllerKi),
            y_start: 0.0,
        },
    )?;
    net.add("controller.unsaturated", Block::Add { k1: 1.0, k2: 1.0 })?;
    net.connect("controller.proportional.y", "controller.unsaturated.u1")?;
    net.connect("controller.integral.y", "controller.unsaturated.u2")?;
    net.add("controller.limiter", Block::Limiter { u_max, u_min: -u_max })?;
    net.connect("controller.unsaturated.y", "controller.limiter.u")?;
    net.connect("controller.limiter.y", "controller.v")?;
    // anti-windup: the integrator reads e_i + (u − u*)/K_p
    net.add("controller.saturation", Block::Feedback)?;
    net.connect("controller.limiter.y", "controller.saturation.u1")?;
    net.connect("controller.unsaturated.y", "controller.saturation.u2")?;
    net.add(
        "controller.back_calculation",
        Block::Gain {
            k: if kp > 0.0 { 1.0 / kp } else { 0.0 },
        },
    )?;
    net.connect("controller.saturation.y", "controller.back_calculation.u")?;
    net.add("controller.windup", Block::Add { k1: 1.0, k2: 1.0 })?;
    net.connect("controller.error.y", "controller.windup.u1")?;
    net.connect("controller.back_calculation.y", "controller.windup.u2")?;
    net.connect("controller.windup.y", "controller.integral.u")?;
    Ok("controller")
}
