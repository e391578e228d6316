//! Block diagrams (Preparation 2, Task 2) through the Modelica front end and the one composer:
//! each against a component model or a closed form.

use super::import::{import, SimSettings};
use crate::workbench::time_constants;

/// The motor of Preparation 1 from blocks, di/dt = (u_m − R·i − k·ω)/L, dω/dt = (k·i − b·ω −
/// T_load)/J, driven by a 10 V step at 0.01 s; `extra` is spliced into the model.
fn block_motor(t_load: f64) -> String {
    format!(
        r#"model BlockMotor
  parameter Real R = 1.9;
  parameter Real L = 0.0031;
  parameter Real k = 0.0487;
  parameter Real J = 5.2e-5;
  parameter Real b = 1.8e-5;
  Modelica.Blocks.Sources.Step um(height = 10, startTime = 0.01);
  Modelica.Blocks.Math.Add3 uL(k1 = 1, k2 = -1, k3 = -1);
  Modelica.Blocks.Math.Gain invL(k = 1/L);
  Modelica.Blocks.Continuous.Integrator i;
  Modelica.Blocks.Math.Gain Ri(k = R);
  Modelica.Blocks.Math.Gain emf(k = k);
  Modelica.Blocks.Math.Gain torque(k = k);
  Modelica.Blocks.Math.Add3 net(k1 = 1, k2 = -1, k3 = -1);
  Modelica.Blocks.Math.Gain invJ(k = 1/J);
  Modelica.Blocks.Continuous.Integrator w;
  Modelica.Blocks.Math.Gain friction(k = b);
  Modelica.Blocks.Sources.Constant Tload(k = {t_load});
  Measbot.Scope speed;
equation
  connect(um.y, uL.u1);
  connect(Ri.y, uL.u2);
  connect(emf.y, uL.u3);
  connect(uL.y, invL.u);
  connect(invL.y, i.u);
  connect(i.y, Ri.u);
  connect(w.y, emf.u);
  connect(i.y, torque.u);
  connect(torque.y, net.u1);
  connect(friction.y, net.u2);
  connect(Tload.y, net.u3);
  connect(net.y, invJ.u);
  connect(invJ.y, w.u);
  connect(w.y, friction.u);
  connect(w.y, speed.u);
end BlockMotor;
"#
    )
}

/// The same motor from components (MSL's StepVoltage, Resistor, Inductor, RotationalEMF,
/// Inertia, Damper), with a load torque −T_load.
fn component_motor(t_load: f64) -> String {
    format!(
        r#"model ComponentMotor
  Modelica.Electrical.Analog.Sources.StepVoltage source(V = 10, startTime = 0.01);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.9);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 0.0031);
  Modelica.Electrical.Analog.Basic.RotationalEMF emf(k = 0.0487);
  Modelica.Electrical.Analog.Basic.Ground ground;
  Modelica.Mechanics.Rotational.Components.Inertia rotor(J = 5.2e-5);
  Modelica.Mechanics.Rotational.Components.Damper friction(d = 1.8e-5);
  Modelica.Mechanics.Rotational.Components.Fixed fixed;
  Modelica.Mechanics.Rotational.Sources.ConstantTorque load(tau_constant = {minus});
equation
  connect(source.p, resistor.p);
  connect(resistor.n, inductor.p);
  connect(inductor.n, emf.p);
  connect(emf.n, source.n);
  connect(source.n, ground.p);
  connect(emf.flange, rotor.flange_a);
  connect(rotor.flange_b, friction.flange_a);
  connect(friction.flange_b, fixed.flange);
  connect(rotor.flange_b, load.flange);
end ComponentMotor;
"#,
        minus = -t_load
    )
}

fn simulate(source: &str, outputs: &[&str]) -> Vec<Vec<f64>> {
    let m = import(source, None).unwrap_or_else(|e| panic!("imports: {e}"));
    let outs: Vec<String> = outputs.iter().map(|s| s.to_string()).collect();
    let sim = m
        .simulate(&outs, SimSettings::new(0.3, 1e-3))
        .unwrap_or_else(|e| panic!("simulates: {e}"));
    sim.channels.into_iter().map(|c| c.values).collect()
}

fn largest_relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale
}

#[test]
fn the_motor_from_blocks_is_the_motor_from_components() {
    for t_load in [0.0, 0.02] {
        let blocks = simulate(&block_motor(t_load), &["i.y", "w.y", "speed.u"]);
        let parts = simulate(&component_motor(t_load), &["inductor.i", "rotor.w"]);
        assert!(
            largest_relative_difference(&blocks[0], &parts[0]) < 1e-9,
            "current, T_load = {t_load}"
        );
        assert!(
            largest_relative_difference(&blocks[1], &parts[1]) < 1e-9,
            "speed, T_load = {t_load}"
        );
        assert_eq!(blocks[1], blocks[2], "the scope shows the speed line");
        // the speed settles where k·i = b·ω + T_load, i = (u − k·ω)/R
        let (r, k, b) = (1.9, 0.0487, 1.8e-5);
        let w_inf = (k * 10.0 / r - t_load) / (k * k / r + b);
        let w_end = *blocks[1].last().unwrap();
        assert!((w_end - w_inf).abs() < 1e-3 * w_inf.abs(), "{w_end} vs {w_inf}");
    }
}

#[test]
fn the_block_motor_has_the_component_motors_time_constants() {
    let poles = |src: &str| {
        let m = import(src, None).unwrap();
        let sys = m.compose().unwrap();
        let x0 = m.initial_state(&sys).unwrap();
        let mut tau: Vec<f64> = time_constants(&sys, &x0)
            .unwrap()
            .iter()
            .filter_map(|p| p.time_constant_s())
            .collect();
        tau.sort_by(f64::total_cmp);
        tau
    };
    let (a, b) = (poles(&block_motor(0.0)), poles(&component_motor(0.0)));
    // the block motor has no angle state (the component motor's φ is a pure integrator)
    assert_eq!(a.len(), 2, "{a:?}");
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-9 * y, "{x} vs {y}");
    }
    // the closed form: eigenvalues of [[−R/L, −k/L], [k/J, −b/J]]
    let (r, l, k, j, d): (f64, f64, f64, f64, f64) = (1.9, 0.0031, 0.0487, 5.2e-5, 1.8e-5);
    let tr = -r / l - d / j;
    let det = (r * d + k * k) / (l * j);
    let disc = (tr * tr - 4.0 * det).sqrt();
    let mut closed = [-2.0 / (tr - disc), -2.0 / (tr + disc)];
    closed.sort_by(f64::total_cmp);
    for (x, y) in a.iter().zip(&closed) {
        assert!((x - y).abs() < 1e-9 * y, "{x} vs closed form {y}");
    }
}

#[test]
fn a_first_order_transfer_function_follows_its_closed_form() {
    // y/u = 2/(0.05 s + 1), a unit step at 0.1 s: y = 2·(1 − e^{−(t − 0.1)/0.05})
    let src = r#"model Tf
  Modelica.Blocks.Sources.Step step(startTime = 0.1);
  Modelica.Blocks.Continuous.TransferFunction tf(b = {2}, a = {0.05, 1});
  Modelica.Blocks.Continuous.TransferFunction lead(b = {0.02, 1}, a = {0.05, 1});
equation
  connect(step.y, tf.u);
  connect(step.y, lead.u);
end Tf;
"#;
    let m = import(src, None).unwrap();
    let sim = m.simulate(&["tf.y".into(), "lead.y".into()], SimSettings::new(0.5, 1e-3)).unwrap();
    for (k, t) in sim.times.iter().enumerate() {
        let y = if *t < 0.1 { 0.0 } else { 2.0 * (1.0 - (-(t - 0.1) / 0.05).exp()) };
        assert!((sim.channels[0].values[k] - y).abs() < 1e-9, "t = {t}");
        // (0.02 s + 1)/(0.05 s + 1): y = 1 − (1 − 0.02/0.05)·e^{−(t − 0.1)/0.05}
        let lead = if *t < 0.1 { 0.0 } else { 1.0 - 0.6 * (-(t - 0.1) / 0.05).exp() };
        assert!((sim.channels[1].values[k] - lead).abs() < 1e-9, "lead at t = {t}");
    }
}

#[test]
fn a_speed_loop_drawn_with_a_sensor_and_a_torque_source_has_its_closed_loop_pole() {
    // J·dω/dt = K·(ω_ref − ω): one pole at −K/J
    let src = r#"model SpeedLoop
  Modelica.Mechanics.Rotational.Components.Inertia shaft(J = 0.01);
  Modelica.Mechanics.Rotational.Sensors.SpeedSensor sensor;
  Modelica.Mechanics.Rotational.Sources.Torque drive;
  Modelica.Blocks.Sources.Step reference(height = 100);
  Modelica.Blocks.Math.Feedback error;
  Modelica.Blocks.Math.Gain controller(k = 0.5);
equation
  connect(reference.y, error.u1);
  connect(sensor.w, error.u2);
  connect(error.y, controller.u);
  connect(controller.y, drive.tau);
  connect(drive.flange, shaft.flange_a);
  connect(shaft.flange_b, sensor.flange);
end SpeedLoop;
"#;
    let m = import(src, None).unwrap();
    let sim = m
        .simulate(&["shaft.w".into(), "sensor.w".into()], SimSettings::new(0.2, 1e-3))
        .unwrap();
    for (k, t) in sim.times.iter().enumerate() {
        let w = 100.0 * (1.0 - (-50.0 * t).exp());
        assert!((sim.channels[0].values[k] - w).abs() < 1e-9 * 100.0, "t = {t}");
    }
    assert_eq!(sim.channels[1].unit, "rad/s");
}

#[test]
fn a_signal_voltage_and_a_current_sensor_are_the_step_voltage_and_the_inductor_current() {
    let src = r#"model Rl
  Modelica.Blocks.Sources.Step step(height = 5, startTime = 0.01);
  Modelica.Electrical.Analog.Sources.SignalVoltage source;
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 2);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 0.1);
  Modelica.Electrical.Analog.Sensors.CurrentSensor ammeter;
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(step.y, source.v);
  connect(source.p, ammeter.p);
  connect(ammeter.n, resistor.p);
  connect(resistor.n, inductor.p);
  connect(inductor.n, source.n);
  connect(source.n, ground.p);
end Rl;
"#;
    let m = import(src, None).unwrap();
    let sim = m
        .simulate(&["inductor.i".into(), "ammeter.i".into()], SimSettings::new(0.3, 1e-3))
        .unwrap();
    for (k, t) in sim.times.iter().enumerate() {
        let i = if *t < 0.01 { 0.0 } else { 2.5 * (1.0 - (-(t - 0.01) * 20.0).exp()) };
        assert!((sim.channels[0].values[k] - i).abs() < 1e-9, "t = {t}");
        assert!((sim.channels[1].values[k] - i).abs() < 1e-9, "ammeter at t = {t}");
    }
}

#[test]
fn a_limiter_clamps_and_a_product_multiplies() {
    let src = r#"model NonLinear
  Modelica.Blocks.Sources.Constant c(k = 3);
  Modelica.Blocks.Math.Product square;
  Modelica.Blocks.Nonlinear.Limiter limit(uMax = 5);
  Modelica.Blocks.Continuous.Integrator ramp(k = 1, y_start = -2);
equation
  connect(c.y, square.u1);
  connect(c.y, square.u2);
  connect(square.y, limit.u);
  connect(limit.y, ramp.u);
end NonLinear;
"#;
    let m = import(src, None).unwrap();
    let sim = m
        .simulate(&["square.y".into(), "limit.y".into(), "ramp.y".into()], SimSettings::new(1.0, 0.1))
        .unwrap();
    assert!(sim.channels[0].values.iter().all(|v| (*v - 9.0).abs() < 1e-12));
    assert!(
        sim.channels[1].values.iter().all(|v| (*v - 5.0).abs() < 1e-12),
        "uMin = −uMax, uMax = 5"
    );
    let last = *sim.channels[2].values.last().unwrap();
    assert!((last - 3.0).abs() < 1e-6, "−2 + 5·1 s = 3, got {last}");
}

#[test]
fn an_algebraic_loop_is_named() {
    let src = r#"model Loop
  Modelica.Blocks.Sources.Constant c(k = 1);
  Modelica.Blocks.Math.Add sum;
  Modelica.Blocks.Math.Gain g(k = 0.5);
equation
  connect(c.y, sum.u1);
  connect(g.y, sum.u2);
  connect(sum.y, g.u);
end Loop;
"#;
    let m = import(src, None).unwrap();
    let e = m.compose().unwrap_err().to_string();
    assert!(e.contains("algebraic loop"), "{e}");
    assert!(e.contains("sum") && e.contains('g'), "{e}");
}

#[test]
fn an_unconnected_input_and_two_outputs_on_a_line_are_refused_by_name() {
    let open = r#"model Open
  Modelica.Blocks.Math.Gain g(k = 2);
  Modelica.Blocks.Continuous.Integrator x;
equation
  connect(g.y, x.u);
end Open;
"#;
    let e = import(open, None).and_then(|m| m.compose()).unwrap_err().to_string();
    assert!(e.contains("g.u") && e.contains("not connected"), "{e}");
    let two = r#"model Two
  Modelica.Blocks.Sources.Constant a(k = 1);
  Modelica.Blocks.Sources.Constant b(k = 2);
  Modelica.Blocks.Continuous.Integrator x;
equation
  connect(a.y, x.u);
  connect(b.y, x.u);
end Two;
"#;
    let e = import(two, None).and_then(|m| m.compose()).unwrap_err().to_string();
    assert!(e.contains("a.y") && e.contains("b.y"), "{e}");
}

#[test]
fn steps_at_two_times_are_refused_naming_the_step() {
    let src = r#"model TwoSteps
  Modelica.Blocks.Sources.Step s1(startTime = 0.1);
  Modelica.Blocks.Sources.Step s2(startTime = 0.2);
  Modelica.Blocks.Math.Add sum;
  Modelica.Blocks.Continuous.Integrator x;
equation
  connect(s1.y, sum.u1);
  connect(s2.y, sum.u2);
  connect(sum.y, x.u);
end TwoSteps;
"#;
    let e = import(src, None).and_then(|m| m.compose()).unwrap_err().to_string();
    assert!(e.contains("s2") && e.contains("one time"), "{e}");
}

#[test]
fn an_improper_transfer_function_is_refused() {
    let src = r#"model Improper
  Modelica.Blocks.Sources.Step s;
  Modelica.Blocks.Continuous.TransferFunction tf(b = {1, 0, 0}, a = {1, 1});
equation
  connect(s.y, tf.u);
end Improper;
"#;
    let e = import(src, None).and_then(|m| m.compose()).unwrap_err().to_string();
    assert!(e.contains("tf") && e.contains("not proper"), "{e}");
}

#[test]
fn msl_options_that_keep_the_equations_are_accepted_and_the_others_named() {
    let model = |integrator: &str, limiter: &str, tf: &str| {
        format!(
            r#"model Options
  Modelica.Blocks.Sources.Constant c(k = 1);
  Modelica.Blocks.Continuous.Integrator x({integrator});
  Modelica.Blocks.Nonlinear.Limiter lim({limiter});
  Modelica.Blocks.Continuous.TransferFunction tf({tf});
equation
  connect(c.y, x.u);
  connect(x.y, lim.u);
  connect(lim.y, tf.u);
end Options;
"#
        )
    };
    let ok = model(
        "initType = Modelica.Blocks.Types.Init.InitialState, y_start = 0.5",
        "uMax = 1, strict = true, homotopyType = Modelica.Blocks.Types.LimiterHomotopy.NoHomotopy",
        "b = {1}, a = {0.1, 1}, initType = Modelica.Blocks.Types.Init.NoInit, x_start = {0}, y_start = 0",
    );
    let m = import(&ok, None).unwrap_or_else(|e| panic!("{e}"));
    let sim = m.simulate(&["x.y".into(), "lim.y".into()], SimSettings::new(1.0, 0.5)).unwrap();
    let near = |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
    assert!(
        near(&sim.channels[0].values, &[0.5, 1.0, 1.5]),
        "y(0) = y_start, der(y) = 1: {:?}",
        sim.channels[0].values
    );
    assert!(
        near(&sim.channels[1].values, &[0.5, 1.0, 1.0]),
        "clamped at uMax: {:?}",
        sim.channels[1].values
    );
    for (integrator, tf, named) in [
        (
            "initType = Modelica.Blocks.Types.Init.SteadyState",
            "b = {1}, a = {1, 1}",
            "SteadyState",
        ),
        (
            "k = 1",
            "b = {1}, a = {1, 1}, initType = Modelica.Blocks.Types.Init.InitialOutput",
            "InitialOutput",
        ),
        ("k = 1", "b = {1}, a = {1, 1}, x_start = {2}", "x_start"),
    ] {
        let e = import(&model(integrator, "uMax = 1", tf), None).unwrap_err().to_string();
        assert!(e.contains(named), "{e}");
    }
}

/// A signal-driven current source through a resistor, an ammeter each way round: MSL's
/// SignalCurrent.i flows from p through the source to n, CurrentSensor.i from p to n.
#[test]
fn a_signal_current_and_ammeters_either_way_round_have_msls_signs() {
    let src = r#"model Driven
  Modelica.Blocks.Sources.Constant c(k = 2);
  Modelica.Electrical.Analog.Sources.SignalCurrent source;
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 3);
  Modelica.Electrical.Analog.Sensors.CurrentSensor forward;
  Modelica.Electrical.Analog.Sensors.CurrentSensor backward;
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(c.y, source.i);
  connect(source.n, forward.p);
  connect(forward.n, resistor.p);
  connect(resistor.n, backward.n);
  connect(backward.p, source.p);
  connect(source.p, ground.p);
end Driven;
"#;
    let m = import(src, None).unwrap();
    let outs = ["resistor.i", "forward.i", "backward.i", "resistor.v", "source.v"];
    let sim = m
        .simulate(&outs.iter().map(|s| s.to_string()).collect::<Vec<_>>(), SimSettings::new(0.1, 0.1))
        .unwrap();
    let last = |k: usize| *sim.channels[k].values.last().unwrap();
    // the source drives 2 A out of its n into the resistor's p
    assert!((last(0) - 2.0).abs() < 1e-12, "resistor.i = {}", last(0));
    assert!((last(1) - 2.0).abs() < 1e-12, "forward.i = {}", last(1));
    assert!((last(2) + 2.0).abs() < 1e-12, "backward.i = {}", last(2));
    assert!((last(3) - 6.0).abs() < 1e-12, "resistor.v = {}", last(3));
    assert!((last(4) + 6.0).abs() < 1e-12, "source.v = p.v − n.v = {}", last(4));
}

/// Force and PositionSensor: m·s̈ = f, a constant 3 N on 1.5 kg from rest: s = t², v = 2·t.
#[test]
fn a_signal_force_pushes_and_a_position_sensor_reads() {
    let src = r#"model Pushed
  Modelica.Blocks.Sources.Constant f(k = 3);
  Modelica.Mechanics.Translational.Sources.Force push;
  Modelica.Mechanics.Translational.Components.Mass body(m = 1.5);
  Modelica.Mechanics.Translational.Sensors.PositionSensor where;
  Modelica.Mechanics.Translational.Sensors.SpeedSensor speed;
equation
  connect(f.y, push.f);
  connect(push.flange, body.flange_a);
  connect(body.flange_b, where.flange);
  connect(body.flange_b, speed.flange);
end Pushed;
"#;
    let m = import(src, None).unwrap();
    let sim = m
        .simulate(&["where.s".into(), "speed.v".into()], SimSettings::new(1.0, 0.25))
        .unwrap();
    for (k, t) in sim.times.iter().enumerate() {
        assert!((sim.channels[0].values[k] - t * t).abs() < 1e-12, "s({t})");
        assert!((sim.channels[1].values[k] - 2.0 * t).abs() < 1e-12, "v({t})");
    }
    assert_eq!((sim.channels[0].unit, sim.channels[1].unit), ("m", "m/s"));
}

/// The motor with the voltage step at 0.01 s and a load torque step at 0.05 s from a Step block
/// through a Torque (Preparation 1's two inputs stepping at their own times): by superposition
/// (the model is linear) the speed is the voltage step's response minus the load step's.
#[test]
fn a_source_step_and_a_step_block_at_another_time_superpose() {
    let motor = |volts: f64, load: f64| {
        format!(
            r#"model Loaded
  Modelica.Electrical.Analog.Sources.StepVoltage source(V = {volts}, startTime = 0.01);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.9);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 0.0031);
  Modelica.Electrical.Analog.Basic.RotationalEMF emf(k = 0.0487);
  Modelica.Electrical.Analog.Basic.Ground ground;
  Modelica.Mechanics.Rotational.Components.Inertia rotor(J = 5.2e-5);
  Modelica.Mechanics.Rotational.Components.Damper friction(d = 1.8e-5);
  Modelica.Mechanics.Rotational.Components.Fixed fixed;
  Modelica.Blocks.Sources.Step Tload(height = {minus}, startTime = 0.05);
  Modelica.Mechanics.Rotational.Sources.Torque load;
equation
  connect(source.p, resistor.p);
  connect(resistor.n, inductor.p);
  connect(inductor.n, emf.p);
  connect(emf.n, source.n);
  connect(source.n, ground.p);
  connect(emf.flange, rotor.flange_a);
  connect(rotor.flange_b, friction.flange_a);
  connect(friction.flange_b, fixed.flange);
  connect(Tload.y, load.tau);
  connect(load.flange, rotor.flange_b);
end Loaded;
"#,
            minus = -load
        )
    };
    let both = simulate(&motor(10.0, 0.02), &["rotor.w"]);
    let voltage = simulate(&motor(10.0, 0.0), &["rotor.w"]);
    let torque = simulate(&motor(0.0, 0.02), &["rotor.w"]);
    let sum: Vec<f64> = voltage[0].iter().zip(&torque[0]).map(|(a, b)| a + b).collect();
    assert!(largest_relative_difference(&both[0], &sum) < 1e-9);
    // the load really steps at 0.05 s: nothing of it before, a speed drop after
    let k = 50; // t = 0.05 s at 1 ms
    assert!(torque[0][..=k].iter().all(|w| *w == 0.0), "no load response before 0.05 s");
    assert!(torque[0][k + 20] < 0.0, "the load slows the rotor after 0.05 s");
}
