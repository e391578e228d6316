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
    net.add(
        "tacho.gain",
        Block::Gain {
            k: p.get(K::TachoGradient),
        },
    )?;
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
    net.add(
        "tacho.cycles",
        Block::Gain {
            k: p.get(K::TachoRippleCycles),
        },
    )?;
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
pub fn add(
    net: &mut Network,
    p: &Parameters,
    ripple: bool,
    controller: bool,
    reference: StepSignal,
    shaft: &str,
) -> Result<&'static str, SimError> {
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

#[cfg(test)]
mod tests {
    use crate::compose::ProbeKind;
    use crate::params::{ParamKey as K, Parameters};
    use crate::robot::{self, Compliance, Electrical, Fidelity, InductanceModel, Ripple, SpeedLoop, Start};
    use crate::scenario::{Run, Scenario};
    use crate::signals::Signal;

    /// The rigid robot (belt and arm spring rigid) under the speed loop with the ideal current
    /// source. One body, the motor shaft, with everything reflected to it:
    ///
    /// J = J_m + J_1 + (r_1/r_2)²·(J_2 + J_s) + m·ρ²,  b = b_m + b_1 + (r_1/r_2)²·b_2 + b_a·ρ²,
    /// ρ = r_1/(r_2·n_s) (arm travel per motor radian). With u_t = k_t·ω, e = k_t·(ω_ref − ω),
    /// i = K_p·e + y, ẏ = K_i·e and the gravity torque T_g constant:
    ///
    /// J·ω̇ = k_τ·(K_p·k_t·(ω_ref − ω) + y) − b·ω − T_g,   ẏ = K_i·k_t·(ω_ref − ω).
    ///
    /// Laplace, eliminating y: (J·s² + (b + k_τ·k_t·K_p)·s + k_τ·k_t·K_i)·ω = (…)·ω_ref, so the
    /// closed-loop poles are the roots of J·s² + (b + k_τ·k_t·K_p)·s + k_τ·k_t·K_i (the motor
    /// angle adds the pole s = 0, an integrator of ω).
    #[test]
    fn rigid_robot_closed_loop_poles_match_the_hand_derivation() {
        for (kp, ki) in [(0.5, 20.0), (0.05, 300.0), (2.0, 0.0)] {
            let mut p = Parameters::default();
            p.set(K::SpeedLoopKp, kp).unwrap();
            p.set(K::SpeedLoopKi, ki).unwrap();
            let f = Fidelity {
                belt: Compliance::Rigid,
                arm_coupling: Compliance::Rigid,
                speed_loop: SpeedLoop::Pi,
                ..Fidelity::default()
            };
            let model = robot::build(&p, &f).unwrap();
            let sys = &model.system;
            let (a, _) = sys.jacobians(&model.x0, &sys.input(1.0));
            let mut eig: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
            eig.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
            assert_eq!(eig.len(), 3, "q, ω and the integrator");
            assert!(eig[0].norm() < 1e-9, "the angle's integrator pole, got {}", eig[0]);
            // the hand derivation, from the parameters
            let g2 = (p.get(K::BeltSmallDiscRadius) / p.get(K::BeltLargeDiscRadius)).powi(2);
            let rho = p.get(K::BeltSmallDiscRadius) / (p.get(K::BeltLargeDiscRadius) * p.get(K::ScrewRatio));
            let j = p.get(K::MotorInertia)
                + p.get(K::BeltSmallDiscInertia)
                + g2 * (p.get(K::BeltLargeDiscInertia) + p.get(K::ScrewInertia))
                + p.get(K::ArmMass) * rho * rho;
            let b = p.get(K::MotorFriction)
                + p.get(K::BeltSmallDiscFriction)
                + g2 * p.get(K::BeltLargeDiscFriction)
                + p.get(K::ArmFriction) * rho * rho;
            let g = p.get(K::MotorTorqueConstant) * p.get(K::TachoGradient);
            let (c1, c0) = ((b + g * kp) / j, g * ki / j);
            let disc = nalgebra::Complex::new(c1 * c1 - 4.0 * c0, 0.0).sqrt();
            let mut roots = [(-c1 + disc) / 2.0, (-c1 - disc) / 2.0];
            roots.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
            for (got, want) in eig[1..].iter().zip(roots) {
                assert!(
                    (got - want).norm() <= 1e-9 * want.norm().max(1.0),
                    "K_p = {kp}, K_i = {ki}: pole {got} vs hand derivation {want}"
                );
            }
        }
    }

    /// The default gains are the stated pole placement: ω_n = 30 rad/s, ζ = 0.7 on the rigid robot.
    #[test]
    fn default_gains_place_the_rigid_poles_as_stated() {
        let f = Fidelity {
            belt: Compliance::Rigid,
            arm_coupling: Compliance::Rigid,
            speed_loop: SpeedLoop::Pi,
            ..Fidelity::default()
        };
        let model = robot::build(&Parameters::default(), &f).unwrap();
        let (a, _) = model.system.jacobians(&model.x0, &model.system.input(1.0));
        let l = a
            .complex_eigenvalues()
            .iter()
            .copied()
            .find(|l| l.im > 0.0)
            .expect("a complex pair");
        assert!((l.norm() - 30.0).abs() < 1e-9, "ω_n = {}", l.norm());
        assert!((-l.re / l.norm() - 0.7).abs() < 1e-12, "ζ = {}", -l.re / l.norm());
    }

    /// The tachometer drawn from blocks (with ripple) reads what the tachometer probe reads,
    /// u_t = k_t·ω·(1 + r/2·sin(n·φ)), at states away from zero.
    #[test]
    fn block_tachometer_with_ripple_equals_the_probe() {
        let p = Parameters::default();
        let f = Fidelity {
            speed_loop: SpeedLoop::Pi,
            tacho_ripple: Ripple::On,
            ..Fidelity::default()
        };
        let mut net = robot::network(&p, &f).unwrap();
        net.probe("feedback", ProbeKind::Signal(super::TACHO_OUTPUT_LINE.into())).unwrap();
        let sys = net.compose().unwrap();
        assert!(!sys.is_linear(), "the ripple's sin(n·φ) is nonlinear");
        let tacho = sys.probes.iter().position(|q| q.name == Signal::TachoVoltage.name()).unwrap();
        let feedback = sys.probes.iter().position(|q| q.name == "feedback").unwrap();
        let mut out = vec![0.0; sys.probes.len()];
        for seed in 1..6 {
            let x: Vec<f64> = (0..sys.n()).map(|k| ((k * 7 + seed * 13) % 17) as f64 * 0.37 - 2.0).collect();
            sys.outputs(&x, &sys.input(3.0), &mut out);
            assert!(out[tacho].abs() > 1e-3);
            assert!(
                (out[tacho] - out[feedback]).abs() <= 1e-12 * out[tacho].abs(),
                "{} vs {}",
                out[tacho],
                out[feedback]
            );
        }
    }

    /// Integral action: after the step the motor turns at the reference (the tachometer then
    /// reads k_t·ω_ref = 14 V at 1000 rpm), from the held arm (start at equilibrium: the speed
    /// and the arm stay put before the step).
    #[test]
    fn speed_step_settles_on_the_reference_through_either_current_drive() {
        for (electrical, inductance) in [
            (Electrical::CurrentSource, InductanceModel::None),
            (Electrical::CurrentController, InductanceModel::Linear),
        ] {
            let mut run = Run::new(Scenario::RobotSpeedControl);
            run.fidelity.electrical = electrical;
            run.fidelity.inductance = inductance;
            run.fidelity.start = Start::Equilibrium;
            let res = run.simulate().unwrap();
            let w = res.require(Signal::MotorSpeed).unwrap();
            let t_step = run.params.get(K::InputStepTime);
            let k_step = res.times.iter().position(|&t| t >= t_step).unwrap();
            let x = res.require(Signal::ArmPosition).unwrap();
            assert!(w[..k_step].iter().all(|v| v.abs() < 1e-9), "{electrical:?}: held before the step");
            assert!(x[..k_step].iter().all(|v| v.abs() < 1e-9), "{electrical:?}: the arm stays put");
            let w_ref = run.params.get(K::SpeedLoopReference);
            let last = *w.last().unwrap();
            assert!(
                (last - w_ref).abs() < 1e-3 * w_ref,
                "{electrical:?}: ω(t_end) = {last}, reference {w_ref}"
            );
            let ut = *res.require(Signal::TachoVoltage).unwrap().last().unwrap();
            assert!((ut - 14.0).abs() < 0.02, "{electrical:?}: u_t = {ut} V at 1000 rpm");
            if electrical == Electrical::CurrentController {
                let u = res.require(Signal::MotorVoltage).unwrap();
                assert!(u.iter().all(|v| v.abs() <= 60.0 + 1e-9), "the ±60 V limit");
            }
        }
    }
}
