//! Tests of the import, the export and their round trip against measbot's own scenarios.

use super::export::{export_run, identifier};
use super::import::{import, import_with, SimSettings};
use crate::scenario::{Run, Scenario};

/// The MSL path (and sign) of a scenario channel in the exported model, if it has one.
fn msl_path(run: &Run, channel: &str) -> Option<(String, f64)> {
    let current_source = run.fidelity.electrical == crate::robot::Electrical::CurrentSource;
    let source = if run.fidelity.electrical == crate::robot::Electrical::CurrentController {
        "controller"
    } else {
        "source"
    };
    Some(match channel {
        "arm.position" => ("arm.s".into(), 1.0),
        "arm.velocity" => ("arm.v".into(), 1.0),
        "motor.speed" => ("motor.w".into(), 1.0),
        "motor.angle" => ("motor.phi".into(), 1.0),
        "motor.current" => ("motor_R.i".into(), 1.0),
        "motor.voltage" => (format!("{source}.v"), if current_source { -1.0 } else { 1.0 }),
        "spring.force" if run.fidelity.arm_coupling == crate::robot::Compliance::Elastic => ("arm_spring.f".into(), -1.0),
        "belt.force" if run.fidelity.belt == crate::robot::Compliance::Elastic => ("belt.f".into(), -1.0),
        "tacho.voltage" => ("tacho.u".into(), 1.0),
        "belt.large_disc.angle" => (format!("{}.flange_b.phi", identifier("belt.large_disc")), 1.0),
        "screw.nut.position" => (format!("{}.flangeT.s", identifier("screw.gear")), 1.0),
        _ => return None,
    })
}

fn round_trip(run: &Run) -> (usize, f64) {
    let own = run.simulate().expect("scenario simulates");
    let text = export_run(run).expect("exports");
    let model = import(&text, None).unwrap_or_else(|e| panic!("{}: {e}\n{text}", run.scenario.name()));
    assert_eq!(model.class, format!("Measbot.{}", super::export::model_name(run.scenario.name())));
    let again = super::export::export_network(&model.network, &super::export::model_name(run.scenario.name()), model.experiment)
        .expect("exports again");
    for (x, y) in again.lines().zip(text.lines()) {
        assert_eq!(x, y, "{}: export → import → export is a fixed point", run.scenario.name());
    }
    assert_eq!(again, text, "export → import → export is a fixed point");
    let exp = model.experiment.expect("experiment");
    assert_eq!(exp.stop_time, Some(run.t_end));
    assert_eq!(exp.interval, Some(run.dt));
    let mut pairs = Vec::new();
    for c in &own.channels {
        if let Some((path, sign)) = msl_path(run, &c.name) {
            pairs.push((c, path, sign));
        }
    }
    let outputs: Vec<String> = pairs.iter().map(|p| p.1.clone()).collect();
    let mut settings = SimSettings::new(run.t_end, run.dt);
    settings.method = run.method;
    settings.tolerances = run.tolerances();
    let sim = model
        .simulate(&outputs, settings)
        .unwrap_or_else(|e| panic!("{}: {e}", run.scenario.name()));
    assert_eq!(sim.times.len(), own.times.len());
    let mut worst: f64 = 0.0;
    for ((c, path, sign), ch) in pairs.iter().zip(&sim.channels) {
        let peak = c.values.iter().map(|v| v.abs()).fold(0.0, f64::max).max(1e-300);
        let diff = c
            .values
            .iter()
            .zip(&ch.values)
            .map(|(a, b)| (a - sign * b).abs())
            .fold(0.0, f64::max);
        let rel = diff / peak;
        if rel > 1e-9 {
            eprintln!(
                "{:?}\n{:?}",
                &c.values[..c.values.len().min(5)],
                &ch.values[..ch.values.len().min(5)]
            );
            eprintln!("{:?}\n{:?}", &c.values[c.values.len() - 3..], &ch.values[ch.values.len() - 3..]);
        }
        assert!(rel <= 1e-9, "{}: {} vs {path}: {rel:e} of the peak", run.scenario.name(), c.name);
        worst = worst.max(rel);
    }
    (pairs.len(), worst)
}

#[test]
fn every_scenario_round_trips_through_modelica_to_1e_9() {
    // the distance measurement switches its reference at state events: refused by export_run
    // (`the_distance_measurement_is_not_exported`)
    for s in Scenario::ALL.iter().filter(|s| **s != Scenario::RobotDistanceMeasurement) {
        let (n, worst) = round_trip(&Run::new(*s));
        assert!(n >= 4, "{}: {n} channels compared", s.name());
        eprintln!("{}: {n} channels, worst {worst:e}", s.name());
    }
}

#[test]
fn the_distance_measurement_is_not_exported() {
    let e = export_run(&Run::new(Scenario::RobotDistanceMeasurement)).unwrap_err().to_string();
    assert!(e.contains("robot-distance-measurement") && e.contains("state events"), "{e}");
}

#[test]
fn fidelity_variants_round_trip() {
    let variants: &[(Scenario, &[(&str, &str)])] = &[
        (Scenario::RobotCurrentStep, &[("fidelity.belt", "rigid")]),
        (
            Scenario::RobotCurrentStep,
            &[("fidelity.arm_coupling", "rigid"), ("fidelity.tacho_ripple", "on")],
        ),
        (
            Scenario::RobotCurrentStep,
            &[("fidelity.source", "voltage"), ("fidelity.inductance", "linear")],
        ),
        (
            Scenario::RobotCurrentStep,
            &[("fidelity.source", "voltage"), ("fidelity.inductance", "nonlinear")],
        ),
        (Scenario::MotorLockedRotor, &[("fidelity.inductance", "two-in-series")]),
        (Scenario::RobotCurrentStep, &[("arm.spring_damping", "3"), ("belt.damping", "2")]),
    ];
    for (s, sets) in variants {
        let mut run = Run::new(*s);
        for (k, v) in *sets {
            run.set(k, v).unwrap_or_else(|e| panic!("{k}={v}: {e}"));
        }
        let (n, worst) = round_trip(&run);
        eprintln!("{} {sets:?}: {n} channels, worst {worst:e}", s.name());
    }
}

#[test]
fn equilibrium_start_is_refused_by_the_export_with_its_key() {
    let mut run = Run::new(Scenario::RobotCurrentStep);
    run.set("fidelity.start", "equilibrium").unwrap();
    let e = export_run(&run).unwrap_err().to_string();
    assert!(e.contains("fidelity.start=equilibrium"), "{e}");
}

/// A voltage step into a DC motor, written by hand with MSL 4.0 classes (also the equation
/// compiler's test model).
pub(crate) const MOTOR: &str = r#"model Motor "a voltage step into a DC motor"
  Modelica.Electrical.Analog.Sources.StepVoltage step(V = 10, startTime = 0);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.63);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 4.6e-3);
  Modelica.Electrical.Analog.Basic.RotationalEMF emf(k = 0.0533);
  Modelica.Electrical.Analog.Basic.Ground ground;
  Modelica.Mechanics.Rotational.Components.Inertia rotor(J = 2.5e-5);
  Modelica.Mechanics.Rotational.Components.Damper friction(d = 1e-5);
  Modelica.Mechanics.Rotational.Components.Fixed fixed;
equation
  connect(step.p, resistor.p);
  connect(resistor.n, inductor.p);
  connect(inductor.n, emf.p);
  connect(emf.n, step.n);
  connect(step.n, ground.p);
  connect(emf.flange, rotor.flange_a);
  connect(rotor.flange_b, friction.flange_a);
  connect(friction.flange_b, fixed.flange);
  annotation(experiment(StopTime = 0.2, Interval = 1e-4));
end Motor;
"#;

#[test]
fn a_hand_written_motor_matches_the_closed_form_two_pole_solution() {
    let m = import(MOTOR, None).unwrap();
    let exp = m.experiment.unwrap();
    let sim = m
        .simulate(
            &["inductor.i".into(), "rotor.w".into(), "resistor.v".into(), "emf.i".into()],
            SimSettings::new(exp.stop_time.unwrap(), exp.interval.unwrap()),
        )
        .unwrap();
    // L di/dt = u − R i − k w, J dw/dt = k i − d w: eigenvalues of A, response by modal sum
    let (r, l, k, j, d, u): (f64, f64, f64, f64, f64, f64) = (1.63, 4.6e-3, 0.0533, 2.5e-5, 1e-5, 10.0);
    let a = [[-r / l, -k / l], [k / j, -d / j]];
    let tr = a[0][0] + a[1][1];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let disc = tr * tr / 4.0 - det;
    assert!(disc > 0.0, "two real poles");
    let (l1, l2) = (tr / 2.0 + disc.sqrt(), tr / 2.0 - disc.sqrt());
    // steady state
    let i_inf = u * d / (r * d + k * k);
    let w_inf = k * i_inf / d;
    // x(t) = x_inf + c1 v1 e^{l1 t} + c2 v2 e^{l2 t}, x(0) = 0; v = (a01, l − a00)
    let v1 = [a[0][1], l1 - a[0][0]];
    let v2 = [a[0][1], l2 - a[0][0]];
    let detv = v1[0] * v2[1] - v2[0] * v1[1];
    let c1 = (-i_inf * v2[1] + w_inf * v2[0]) / detv;
    let c2 = (-w_inf * v1[0] + i_inf * v1[1]) / detv;
    let ch = |n: &str| &sim.channels.iter().find(|c| c.name == n).unwrap().values;
    let (i, w, vr, ie) = (ch("inductor.i"), ch("rotor.w"), ch("resistor.v"), ch("emf.i"));
    for (kk, t) in sim.times.iter().enumerate() {
        let ie_ = i_inf + c1 * v1[0] * (l1 * t).exp() + c2 * v2[0] * (l2 * t).exp();
        let we_ = w_inf + c1 * v1[1] * (l1 * t).exp() + c2 * v2[1] * (l2 * t).exp();
        assert!((i[kk] - ie_).abs() < 1e-8 * 6.0, "i at {t}: {} vs {ie_}", i[kk]);
        assert!((w[kk] - we_).abs() < 1e-8 * w_inf, "w at {t}: {} vs {we_}", w[kk]);
        assert!((vr[kk] - r * i[kk]).abs() < 1e-12);
        assert_eq!(ie[kk], i[kk]);
    }
    assert!((w.last().unwrap() - w_inf).abs() < 1e-6 * w_inf, "steady speed");
    // locked rotor: τe = L/R
    let locked = MOTOR.replace(
        "connect(emf.flange, rotor.flange_a);",
        "connect(emf.flange, rotor.flange_a);\n  connect(rotor.flange_a, fixed.flange);",
    );
    let m = import(&locked, None).unwrap();
    let sim = m.simulate(&["inductor.i".into()], SimSettings::new(0.05, 1e-5)).unwrap();
    let tau = l / r;
    for (t, i) in sim.times.iter().zip(&sim.channels[0].values) {
        let e = u / r * (1.0 - (-t / tau).exp());
        assert!((i - e).abs() < 1e-9 * u / r, "{t}: {i} vs {e}");
    }
}

const TASK7: &str = r#"within;
package Student "Task 7: the robot, with the motor as a subsystem"
  import SI = Modelica.Units.SI;
  import Modelica.Constants.g_n;
  import Modelica.Mechanics.Translational.Components;
  model Motor "DC motor M 586 0585"
    parameter SI.Resistance Rhalf = 0.815;
    parameter SI.Resistance R = 2*Rhalf;
    parameter Real k = 0.0533;
    parameter SI.Inertia J = 2.5e-5;
    Modelica.Electrical.Analog.Interfaces.PositivePin p;
    Modelica.Electrical.Analog.Interfaces.NegativePin n;
    Modelica.Mechanics.Rotational.Interfaces.Flange_b flange;
    Modelica.Electrical.Analog.Basic.Resistor resistor(R = R);
    Modelica.Electrical.Analog.Basic.RotationalEMF emf(k = k);
    Modelica.Mechanics.Rotational.Components.Inertia rotor(J = J);
  equation
    connect(p, resistor.p);
    connect(resistor.n, emf.p);
    connect(emf.n, n);
    connect(emf.flange, rotor.flange_a);
    connect(rotor.flange_b, flange);
  end Motor;
  model Robot
    parameter Real m = 5.5 "arm mass";
    parameter Real ratio = 2*Modelica.Constants.pi/0.0254;
    Motor motor(Rhalf = 0.8);
    Modelica.Electrical.Analog.Sources.StepCurrent source(I = 8, startTime = 0.1);
    Modelica.Electrical.Analog.Basic.Ground ground;
    Modelica.Mechanics.Rotational.Components.Inertia screw(J = 1e-5);
    Components.IdealGearR2T gear(ratio = ratio);
    Components.Spring spring(c = 75e3);
    Components.Mass arm(m = m);
    Modelica.Mechanics.Translational.Sources.ConstantForce gravity(f_constant = -m*g_n);
    Components.Fixed fixed;
  equation
    connect(source.n, motor.p);
    connect(motor.n, source.p);
    connect(source.p, ground.p);
    connect(motor.flange, screw.flange_a);
    connect(screw.flange_b, gear.flangeR);
    connect(gear.flangeT, spring.flange_a);
    connect(spring.flange_b, arm.flange_a);
    connect(arm.flange_b, gravity.flange);
    annotation(experiment(StopTime = 0.5, Interval = 1e-4));
  end Robot;
end Student;
"#;

#[test]
fn a_student_task7_robot_with_a_motor_subsystem_matches_an_independent_integration() {
    let m = import(TASK7, None).unwrap();
    assert_eq!(m.class, "Student.Robot");
    assert!(m.component("motor.resistor").is_some());
    assert_eq!(m.component("motor.resistor").unwrap().params[0], ("R", 1.6));
    let outs: Vec<String> = [
        "arm.s",
        "arm.v",
        "motor.rotor.w",
        "spring.f",
        "spring.s_rel",
        "source.i",
        "motor.emf.i",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let sim = m.simulate(&outs, SimSettings::new(0.5, 1e-4)).unwrap();
    // independent model: one rotating body (rotor + screw, J) at angle φ, the arm at x:
    // J φ̈ = k i − (c (φ/n − x))/n, m ẍ = c (φ/n − x) − m g; i = 3.9 A from 0.1 s (the current
    // enters the motor at p: MSL's StepCurrent pushes i out of its n)
    let (jt, k, n, c, m_, g) = (2.5e-5 + 1e-5, 0.0533, 2.0 * std::f64::consts::PI / 0.0254, 75e3, 5.5, 9.80665);
    let f = |i: f64, y: [f64; 4]| {
        let fs = c * (y[0] / n - y[2]);
        [y[1], (k * i - fs / n) / jt, y[3], (fs - m_ * g) / m_]
    };
    let mut y = [0.0; 4];
    let h: f64 = 1e-6;
    let mut t: f64 = 0.0;
    let ch = |name: &str| &sim.channels.iter().find(|c| c.name == name).unwrap().values;
    let mut steps = 0usize;
    for (kk, ts) in sim.times.iter().enumerate() {
        while t < ts - 1e-12 {
            let step = h;
            // the current over the step: its value at the step's start (the step at 0.1 s falls on a grid point)
            let i = if steps < 100_000 { 0.0 } else { 8.0 };
            // RK4 (the step at 0.1 s falls on a grid point)
            let k1 = f(i, y);
            let a = |kv: [f64; 4], s: f64| [y[0] + s * kv[0], y[1] + s * kv[1], y[2] + s * kv[2], y[3] + s * kv[3]];
            let k2 = f(i, a(k1, step / 2.0));
            let k3 = f(i, a(k2, step / 2.0));
            let k4 = f(i, a(k3, step));
            for q in 0..4 {
                y[q] += step / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
            }
            steps += 1;
            t = steps as f64 * h;
        }
        let tol = 1e-6;
        assert!(
            (ch("arm.s")[kk] - y[2]).abs() < tol * 0.01 + 1e-9,
            "arm.s at {ts}: {} vs {}",
            ch("arm.s")[kk],
            y[2]
        );
        assert!((ch("motor.rotor.w")[kk] - y[1]).abs() < tol * 100.0, "w at {ts}");
        let fs = c * (y[0] / n - y[2]);
        assert!(
            (ch("spring.f")[kk] + fs).abs() < 1e-3,
            "spring.f at {ts}: {} vs {}",
            ch("spring.f")[kk],
            -fs
        );
        assert!((ch("spring.s_rel")[kk] - (y[2] - y[0] / n)).abs() < 1e-9);
        let i = if *ts < 0.1 { 0.0 } else { 8.0 };
        assert_eq!(ch("source.i")[kk], i);
        assert_eq!(ch("motor.emf.i")[kk], i, "the current enters the motor at p");
    }
    // the motor turns up (lifts the arm) after the step
    assert!(ch("motor.rotor.w").last().unwrap() > &0.0);
    // overriding a parameter of the subsystem and of a component
    let m2 = import_with(TASK7, None, &[("motor.Rhalf".into(), 1.0), ("arm.m".into(), 6.0)]).unwrap();
    assert_eq!(m2.component("motor.resistor").unwrap().params[0], ("R", 2.0));
    assert_eq!(m2.component("arm").unwrap().params[0], ("m", 6.0));
    assert!(import_with(TASK7, None, &[("motor.nothing".into(), 1.0)]).is_err());
}

#[test]
fn the_omedit_style_testdata_file_imports_and_simulates() {
    let src = include_str!("testdata/omedit_motor_step.mo");
    let m = import(src, None).unwrap();
    assert_eq!(m.class, "MotorStep");
    assert_eq!(m.experiment.unwrap().stop_time, Some(10.0));
    let sim = m.simulate(&[], SimSettings::new(0.5, 1e-4)).unwrap();
    let names: Vec<&str> = sim.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["inductor.i", "inertia.phi", "inertia.w"]);
    // free inertia driven by the EMF: steady speed V/k once the current has died
    let (w, i) = (&sim.channels[2].values, &sim.channels[0].values);
    assert!(i.iter().all(|x| x.is_finite()));
    assert!(w.last().unwrap() > &0.0);
}

#[test]
fn errors_name_line_column_and_component() {
    let cases: &[(&str, &str, usize, &[&str])] = &[
        (
            "unknown class",
            "  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.63);",
            3,
            &["Resistorx", "unknown class"],
        ),
        (
            "unknown parameter",
            "  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.63);",
            3,
            &["resistor.Rx", "unknown parameter"],
        ),
        (
            "unknown port",
            "  connect(resistor.n, inductor.p);",
            12,
            &["resistor.x", "unknown port"],
        ),
        ("cross-domain", "  connect(resistor.n, inductor.p);", 12, &["cross-domain"]),
        (
            "value",
            "  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.63);",
            3,
            &["resistor.R", "does not evaluate", "Rq"],
        ),
    ];
    for (what, line, lineno, needles) in cases {
        let bad = match *what {
            "unknown class" => line.replace("Resistor resistor", "Resistorx resistor"),
            "unknown parameter" => line.replace("R = 1.63", "Rx = 1.63"),
            "unknown port" => line.replace("resistor.n", "resistor.x"),
            "cross-domain" => line.replace("inductor.p", "rotor.flange_a"),
            _ => line.replace("1.63", "2*Rq"),
        };
        let src = MOTOR.replace(line, &bad);
        let e = import(&src, None).unwrap_err();
        assert_eq!(e.line, *lineno, "{what}: {e}");
        assert!(e.column > 0, "{what}: {e}");
        let text = e.to_string();
        for n in *needles {
            assert!(text.contains(n), "{what}: {text}");
        }
    }
    // missing ground
    let e = import(
        &MOTOR
            .replace("  connect(step.n, ground.p);\n", "")
            .replace("  Modelica.Electrical.Analog.Basic.Ground ground;\n", ""),
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("missing ground"), "{e}");
    assert_eq!(e.line, 1);
    // a subsystem connector connected to nothing
    let e = import(
        &TASK7
            .replace("    connect(rotor.flange_b, flange);\n", "")
            .replace("    connect(motor.flange, screw.flange_a);\n", ""),
        None,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("motor.flange") && e.to_string().contains("connected to nothing"),
        "{e}"
    );
    assert_eq!(e.line, 13);
    // a syntax error
    let e = import("model M\n  Real x\nend M;\n", None).unwrap_err();
    assert_eq!((e.line, e.column), (3, 1), "{e}");
    // an equation that is not a connect
    let e = import(&MOTOR.replace("equation\n", "equation\n  resistor.v = 1;\n"), None).unwrap_err();
    assert!(e.to_string().contains("only connect equations"), "{e}");
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    const SNIPPETS: &[&str] = &[
        "connect(a.p, b.n);",
        "Modelica.Mechanics.Rotational.Components.Inertia j(J = 0);",
        "(",
        ")",
        ";",
        "= -1",
        "parameter Real q = q;",
        "Motor",
        ".flange",
        "1e400",
        "0",
        "end",
        "Modelica.Electrical.Analog.Sources.StepCurrent",
        "extends X;",
        "x(start = 1/0)",
    ];

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, .. ProptestConfig::default() })]
        /// Whatever a file becomes, the import (and a short simulation of what imports) returns
        /// without panicking.
        #[test]
        fn mutated_files_never_panic(which in 0usize..3, cuts in proptest::collection::vec((0usize..4000, 0usize..40, 0usize..SNIPPETS.len() + 1), 1..6)) {
            let base = match which {
                0 => MOTOR.to_string(),
                1 => TASK7.to_string(),
                _ => export_run(&Run::new(Scenario::RobotCurrentController)).unwrap(),
            };
            let mut text: Vec<char> = base.chars().collect();
            for (at, len, snippet) in cuts {
                let at = at % (text.len() + 1);
                let end = (at + len).min(text.len());
                let insert: Vec<char> = SNIPPETS.get(snippet).map_or(Vec::new(), |s| s.chars().collect());
                text.splice(at..end, insert);
            }
            let text: String = text.into_iter().collect();
            if let Ok(m) = import(&text, None) {
                let _ = m.simulate(&[], SimSettings::new(0.01, 1e-3));
                for c in &m.components {
                    let _ = m.output(&format!("{}.w", c.name));
                    let _ = m.output(&format!("{}.i", c.name));
                }
            }
        }
    }
}

/// Offsets the composer does not model are refused with the parameter named, never simulated as 0.
#[test]
fn position_offsets_are_refused_not_ignored() {
    // a body length (MSL's L) shifts the flanges: refused, naming it
    let src = "model Offsets\n  Modelica.Mechanics.Translational.Components.Mass mass(m = 1, L = 0.1);\n  Modelica.Mechanics.Translational.Components.Mass arm(m = 2);\nequation\nend Offsets;\n";
    let e = import(src, None).expect_err("L refused");
    assert!(e.to_string().contains("mass.L") && e.to_string().contains("not supported"), "{e}");
    assert_eq!(e.line, 2, "{e}");
    // a tan-law spring on a frame off zero: refused, naming it
    let src = "model Offsets\n  Modelica.Mechanics.Translational.Components.Fixed fixed(s0 = 0.2);\n  Measbot.TanSpring spring(c = 100, w = 0.01);\n  Modelica.Mechanics.Translational.Components.Mass arm(m = 2);\nequation\n  connect(fixed.flange, spring.flange_a);\n  connect(spring.flange_b, arm.flange_a);\nend Offsets;\n";
    let e = import(src, None).expect_err("tan spring on an offset frame refused");
    assert!(e.to_string().contains("spring") && e.to_string().contains("s0"), "{e}");
    assert_eq!(e.line, 3, "{e}");
}

/// MSL's f = c·(s_rel − s_rel0): a mass on a spring with a rest offset, released at s = 0,
/// swings about s = s_rel0: s(t) = s_rel0·(1 − cos ω t), f = −c·s_rel0·cos ω t, ω = √(c/m); the
/// rotational spring with phi_rel0 likewise.
#[test]
fn a_spring_rest_offset_follows_the_closed_form() {
    let (c, m, rest) = (400.0_f64, 2.0_f64, 0.1_f64);
    for (domain, body, var, force, offset, mass) in [
        ("Translational", "Mass", "s", "f", "s_rel0", "m"),
        ("Rotational", "Inertia", "phi", "tau", "phi_rel0", "J"),
    ] {
        let src = format!(
            "model Rest
  Modelica.Mechanics.{domain}.Components.Fixed fixed;
  Modelica.Mechanics.{domain}.Components.Spring spring(c = {c}, {offset} = {rest});
  Modelica.Mechanics.{domain}.Components.{body} body({mass} = {m});
equation
  connect(fixed.flange, spring.flange_a);
  connect(spring.flange_b, body.flange_a);
end Rest;
"
        );
        let model = import(&src, None).unwrap_or_else(|e| panic!("{domain}: {e}"));
        let sim = model
            .simulate(&[format!("body.{var}"), format!("spring.{force}")], SimSettings::new(1.0, 1e-3))
            .unwrap_or_else(|e| panic!("{domain}: {e}"));
        let w = (c / m).sqrt();
        for (k, t) in sim.times.iter().enumerate() {
            let s = rest * (1.0 - (w * t).cos());
            let f = -c * rest * (w * t).cos();
            assert!(
                (sim.channels[0].values[k] - s).abs() < 1e-6 * rest,
                "{domain} s at {t}: {} vs {s}",
                sim.channels[0].values[k]
            );
            assert!(
                (sim.channels[1].values[k] - f).abs() < 1e-6 * c * rest,
                "{domain} f at {t}: {} vs {f}",
                sim.channels[1].values[k]
            );
        }
    }
}

/// `motor(resistor(R = 2))` and `motor(resistor.R = 2)` reach into the subsystem (an outer
/// modification wins over the inner one); one that names nothing is refused with its path.
#[test]
fn nested_modifiers_reach_into_a_subsystem() {
    let motor = "  model Motor\n    parameter Real Rhalf = 0.5;\n    Modelica.Electrical.Analog.Interfaces.PositivePin p;\n    Modelica.Electrical.Analog.Interfaces.NegativePin n;\n    Modelica.Mechanics.Rotational.Interfaces.Flange_b flange;\n    Modelica.Electrical.Analog.Basic.Resistor resistor(R = 2*Rhalf);\n    Modelica.Electrical.Analog.Basic.Inductor inductor(L = 1e-3);\n    Modelica.Electrical.Analog.Basic.RotationalEMF emf(k = 0.05);\n    Modelica.Mechanics.Rotational.Components.Inertia rotor(J = 1e-4);\n  equation\n    connect(p, resistor.p);\n    connect(resistor.n, inductor.p);\n    connect(inductor.n, emf.p);\n    connect(emf.n, n);\n    connect(emf.flange, rotor.flange_a);\n    connect(rotor.flange_b, flange);\n  end Motor;\n";
    let top = |modifier: &str| {
        format!(
            "package Lab\n{motor}  model Drive\n    Motor motor{modifier};\n    Modelica.Electrical.Analog.Sources.StepVoltage source(V = 10);\n    Modelica.Electrical.Analog.Basic.Ground ground;\n  equation\n    connect(source.p, motor.p);\n    connect(motor.n, source.n);\n    connect(source.n, ground.p);\n  end Drive;\nend Lab;\n"
        )
    };
    let speed = |modifier: &str| -> Vec<f64> {
        let m = import(&top(modifier), None).unwrap_or_else(|e| panic!("{modifier}: {e}"));
        m.simulate(&["motor.rotor.w".into()], SimSettings::new(0.05, 1e-3))
            .expect("simulates")
            .channels[0]
            .values
            .clone()
    };
    let base = speed("");
    let two_ohm = speed("(Rhalf = 1)");
    assert_ne!(base, two_ohm);
    for modifier in ["(resistor(R = 2))", "(resistor.R = 2)", "(Rhalf = 0.1, resistor(R = 2))"] {
        let v = speed(modifier);
        assert!(
            v.iter().zip(&two_ohm).all(|(a, b)| (a - b).abs() <= 1e-12 * b.abs().max(1.0)),
            "{modifier}"
        );
    }
    // --set still wins over the file's nested modifier
    let m = import_with(&top("(resistor(R = 2))"), None, &[("motor.resistor.R".into(), 1.0)]).expect("imports");
    let v = m
        .simulate(&["motor.rotor.w".into()], SimSettings::new(0.05, 1e-3))
        .expect("simulates")
        .channels[0]
        .values
        .clone();
    assert!(v.iter().zip(&base).all(|(a, b)| (a - b).abs() <= 1e-12 * b.abs().max(1.0)));
    let e = import(&top("(resistor(Rx = 2))"), None).expect_err("names nothing");
    assert!(e.to_string().contains("motor.resistor.Rx") && e.line > 0, "{e}");
}

/// A mass between two springs to fixed frames at s0 = 0 and s0 = 1 m, released at s = 0:
/// s(t) = s*·(1 − cos ωt) about s* = c2/(c1 + c2), ω = √((c1 + c2)/m); the second spring's
/// f = c2·(1 − s) and s_rel = 1 − s, the frame's flange at 1 m.
#[test]
fn a_fixed_frame_off_zero_follows_the_closed_form() {
    let (c1, c2, m) = (300.0_f64, 100.0_f64, 4.0_f64);
    let src = format!(
        "model TwoFrames\n  Modelica.Mechanics.Translational.Components.Fixed left;\n  Modelica.Mechanics.Translational.Components.Fixed right(s0 = 1);\n  Modelica.Mechanics.Translational.Components.Spring s1(c = {c1});\n  Modelica.Mechanics.Translational.Components.Spring s2(c = {c2});\n  Modelica.Mechanics.Translational.Components.Mass mass(m = {m});\nequation\n  connect(left.flange, s1.flange_a);\n  connect(s1.flange_b, mass.flange_a);\n  connect(mass.flange_b, s2.flange_a);\n  connect(s2.flange_b, right.flange);\nend TwoFrames;\n"
    );
    let model = import(&src, None).unwrap_or_else(|e| panic!("{e}"));
    let outs = ["mass.s", "s2.f", "s2.s_rel", "right.flange.s"].map(String::from);
    let sim = model.simulate(&outs, SimSettings::new(1.0, 1e-3)).expect("simulates");
    let (star, w) = (c2 / (c1 + c2), ((c1 + c2) / m).sqrt());
    for (k, t) in sim.times.iter().enumerate() {
        let s = star * (1.0 - (w * t).cos());
        let v = |i: usize| sim.channels[i].values[k];
        assert!((v(0) - s).abs() < 1e-6, "s at {t}: {} vs {s}", v(0));
        assert!((v(1) - c2 * (1.0 - s)).abs() < 1e-6 * c2, "f at {t}");
        assert!((v(2) - (1.0 - s)).abs() < 1e-6, "s_rel at {t}");
        assert!((v(3) - 1.0).abs() < 1e-12, "the frame at {t}");
    }
    // two frames at different positions rigidly joined: refused, naming the flange
    let bad = "model Clash\n  Modelica.Mechanics.Translational.Components.Fixed a(s0 = 1);\n  Modelica.Mechanics.Translational.Components.Fixed b(s0 = 2);\n  Modelica.Mechanics.Translational.Components.Mass m(m = 1);\nequation\n  connect(a.flange, m.flange_a);\n  connect(m.flange_b, b.flange);\nend Clash;\n";
    let e = import(bad, None).expect_err("two positions");
    assert!(e.to_string().contains("two positions"), "{e}");
    // also when one of them is at 0
    let e = import(&bad.replace("a(s0 = 1)", "a"), None).expect_err("0 and 2");
    assert!(e.to_string().contains("two positions"), "{e}");
}

/// A subsystem's own connectors are outputs (issue 18): a signal connector is its value, a
/// flange connector has the variables of the port it is connected to.
#[test]
fn subsystem_connectors_are_outputs() {
    let text = "package P
  block Controller
    Modelica.Blocks.Interfaces.RealInput e;
    Modelica.Blocks.Interfaces.RealOutput u;
    Modelica.Blocks.Math.Gain gain(k = 3);
  equation
    connect(e, gain.u);
    connect(gain.y, u);
  end Controller;
  model Test
    Modelica.Blocks.Sources.Step step(height = 2, startTime = 0.1);
    Controller controller;
    Modelica.Blocks.Continuous.Integrator integrator;
  equation
    connect(step.y, controller.e);
    connect(controller.u, integrator.u);
    annotation(experiment(StopTime = 1, Interval = 0.01));
  end Test;
end P;";
    let model = import(text, Some("P.Test")).expect("imports");
    let sim = model
        .simulate(
            &["controller.u".into(), "controller.e".into(), "integrator.y".into()],
            SimSettings::new(1.0, 0.01),
        )
        .expect("simulates");
    assert_eq!(sim.channels[0].name, "controller.u");
    for (k, t) in sim.times.iter().enumerate() {
        // u = 3·e, e = 2 after the step at 0.1 s; y = ∫u = 6·(t − 0.1)
        let e = if *t < 0.1 - 1e-12 { 0.0 } else { 2.0 };
        if (t - 0.1).abs() > 1e-9 {
            assert!((sim.channels[1].values[k] - e).abs() < 1e-12, "e at t = {t}");
            assert!((sim.channels[0].values[k] - 3.0 * e).abs() < 1e-12, "u at t = {t}");
        }
        let y = 6.0 * (t - 0.1).max(0.0);
        assert!(
            (sim.channels[2].values[k] - y).abs() < 1e-9,
            "integrator.y at t = {t}: {}",
            sim.channels[2].values[k]
        );
    }
    // a flange connector of a subsystem: the motor's shaft turns with the load
    let robot = import(include_str!("testdata/package_robot.mo"), Some("Robot.System")).expect("imports");
    let sim = robot
        .simulate(
            &[
                "motor.flange.w".into(),
                "load.w".into(),
                "motor.flange.phi".into(),
                "load.phi".into(),
            ],
            SimSettings::new(2.0, 1e-3),
        )
        .expect("simulates");
    assert!(sim.channels[1].values.last().copied().unwrap_or(0.0) > 1.0, "the load turns");
    for (a, b) in [(0, 1), (2, 3)] {
        assert_eq!(
            sim.channels[a].values, sim.channels[b].values,
            "{} = {}",
            sim.channels[a].name, sim.channels[b].name
        );
    }
    // a flow through a connector is refused, naming the connector and the port it resolves to
    let e = robot
        .simulate(&["motor.flange.tau".into()], SimSettings::new(2.0, 1e-3))
        .unwrap_err();
    assert!(
        e.element == "motor.flange.tau" && e.problem.contains("resolves to") && e.problem.contains("not 'tau'"),
        "{e}"
    );
    // a name that is neither a component nor a connector is still refused as before
    let e = robot.simulate(&["controller.u".into()], SimSettings::new(2.0, 1e-3)).unwrap_err();
    assert!(e.problem.contains("there is no component 'controller'"), "{e}");
}
