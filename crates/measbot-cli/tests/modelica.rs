//! The Modelica commands: `simulate --model`, `export --format modelica`, and one-line errors
//! naming the file, line and problem (exit status 2).

mod support;
use support::cli;

fn tmp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("measbot-cli-modelica-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name).to_string_lossy().into_owned()
}

#[test]
fn exported_scenario_simulates_to_the_scenarios_own_numbers() {
    let file = tmp("robot.mo");
    let (code, _, err) = cli(&["export", "--scenario", "robot-current-step", "--format", "modelica", "--out", &file]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.starts_with("package Measbot"));
    assert!(text.contains("model RobotCurrentStep"));
    assert!(text.contains("experiment(StopTime = 10, Interval = 0.001)"));
    let (code, out, err) = cli(&["simulate", "--model", &file, "--output", "arm.s,motor.w", "--t-end", "3"]);
    assert_eq!(code, 0, "{err}");
    let (code2, own, _) = cli(&["simulate", "--scenario", "robot-current-step", "--t-end", "3"]);
    assert_eq!(code2, 0);
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("time [s],arm.s [m],motor.w [rad/s]"));
    let header: Vec<&str> = own.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| h.starts_with(name)).unwrap();
    let (cx, cw) = (col("arm.position"), col("motor.speed"));
    let mut n = 0;
    for (a, b) in lines.zip(own.lines().skip(1)) {
        let a: Vec<f64> = a.split(',').map(|x| x.parse().unwrap()).collect();
        let b: Vec<f64> = b.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(a[0], b[0]);
        assert!((a[1] - b[cx]).abs() <= 1e-9 * 2.0, "{a:?} {b:?}");
        assert!((a[2] - b[cw]).abs() <= 1e-9 * 300.0, "{a:?} {b:?}");
        n += 1;
    }
    assert_eq!(n, 3001);
    // --set on a component parameter changes the run
    let (code, out2, err) = cli(&[
        "simulate", "--model", &file, "--output", "arm.s", "--t-end", "1", "--dt", "0.5", "--set", "arm.m=7", "--format", "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out2).unwrap();
    assert_eq!(v["class"], "Measbot.RobotCurrentStep");
    assert_eq!(v["channels"][0]["name"], "arm.s");
    assert_eq!(v["times"].as_array().unwrap().len(), 3);
}

#[test]
fn errors_are_one_line_with_file_line_and_problem() {
    let file = tmp("bad.mo");
    std::fs::write(
        &file,
        "model M\n  Modelica.Mechanics.Rotational.Components.Inertia j(J = 1, Jx = 2);\nend M;\n",
    )
    .unwrap();
    let (code, _, err) = cli(&["simulate", "--model", &file]);
    assert_eq!(code, 2);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains(&file) && err.contains("line 2, column") && err.contains("j.Jx") && err.contains("unknown parameter"),
        "{err}"
    );
    std::fs::write(&file, "model M\n  Real x\nend M;\n").unwrap();
    let (code, _, err) = cli(&["simulate", "--model", &file, "--t-end", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("line 3, column 1") && err.contains("syntax error"), "{err}");
    let (code, _, err) = cli(&["simulate", "--model", "/nonexistent/x.mo"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"), "{err}");
    let (code, _, err) = cli(&["export", "--scenario", "robot-current-step"]);
    assert_eq!(code, 2);
    assert!(err.contains("--format modelica"), "{err}");
    let (code, _, err) = cli(&["export", "--scenario", "nope", "--format", "modelica"]);
    assert_eq!(code, 2, "{err}");
}

/// A block diagram written by hand in OMEdit's style (annotations, MSL connector names): the
/// first-order lag y/u = 1/(τ·s + 1) from a feedback loop, ẏ = (u − y)/τ, simulates to its
/// closed form; `--set` reaches a gain.
#[test]
fn a_hand_written_block_diagram_simulates() {
    let file = tmp("lag.mo");
    std::fs::write(
        &file,
        r#"within ;
model Lag "first-order lag from an integrator in a loop"
  parameter Real tau = 0.2 "time constant [s]";
  Modelica.Blocks.Sources.Step step(height = 2, startTime = 0.1) annotation(Placement(transformation(origin = {-80, 0}, extent = {{-10, -10}, {10, 10}})));
  Modelica.Blocks.Math.Feedback error annotation(Placement(transformation(origin = {-40, 0}, extent = {{-10, -10}, {10, 10}})));
  Modelica.Blocks.Math.Gain gain(k = 1/tau) annotation(Placement(transformation(origin = {0, 0}, extent = {{-10, -10}, {10, 10}})));
  Modelica.Blocks.Continuous.Integrator y annotation(Placement(transformation(origin = {40, 0}, extent = {{-10, -10}, {10, 10}})));
equation
  connect(step.y, error.u1) annotation(Line(points = {{-69, 0}, {-48, 0}}, color = {0, 0, 127}));
  connect(error.y, gain.u) annotation(Line(points = {{-31, 0}, {-12, 0}}, color = {0, 0, 127}));
  connect(gain.y, y.u) annotation(Line(points = {{11, 0}, {28, 0}}, color = {0, 0, 127}));
  connect(y.y, error.u2) annotation(Line(points = {{51, 0}, {60, 0}, {60, -20}, {-40, -20}, {-40, -8}}, color = {0, 0, 127}));
  annotation(experiment(StopTime = 1, Interval = 0.01));
end Lag;
"#,
    )
    .unwrap();
    let (code, out, err) = cli(&["simulate", "--model", &file, "--output", "y.y,error.y"]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("time [s],y.y,error.y"));
    let mut n = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let t = v[0];
        let y = if t < 0.1 { 0.0 } else { 2.0 * (1.0 - (-(t - 0.1) / 0.2).exp()) };
        assert!((v[1] - y).abs() < 1e-9, "t = {t}: {} vs {y}", v[1]);
        n += 1;
    }
    assert_eq!(n, 101, "StopTime and Interval from the experiment annotation");
    let (code, out, err) = cli(&[
        "simulate",
        "--model",
        &file,
        "--output",
        "y.y",
        "--set",
        "gain.k=10",
        "--t-end",
        "0.3",
    ]);
    assert_eq!(code, 0, "{err}");
    let last: f64 = out.lines().last().unwrap().split(',').nth(1).unwrap().parse().unwrap();
    let expected = 2.0 * (1.0 - (-(0.3f64 - 0.1) * 10.0).exp());
    assert!((last - expected).abs() < 1e-9, "{last} vs {expected}");
    // an algebraic loop is one line naming the blocks
    std::fs::write(
        &file,
        std::fs::read_to_string(&file)
            .unwrap()
            .replace("Modelica.Blocks.Continuous.Integrator y", "Modelica.Blocks.Math.Gain y"),
    )
    .unwrap();
    // an algebraic loop (y = (u − y)/τ) is not for the composer; the equation compiler solves
    // it, as OpenModelica does: y = (1/τ)/(1 + 1/τ)·u after the step
    let (code, out, err) = cli(&["simulate", "--model", &file, "--output", "y.y", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let ys = v["channels"][0]["values"].as_array().unwrap();
    let last = ys.last().unwrap().as_f64().unwrap();
    assert!((last - 5.0 / 6.0 * 2.0).abs() < 1e-12, "{last}");
    assert_eq!(ys[0].as_f64(), Some(0.0));
    assert!(v["notes"].to_string().contains("compiled from its equations"), "{}", v["notes"]);
}

/// Preparation 5 and exercise 5: the student writes a component as equations — `extends
/// OnePort`, the nonlinear inductor Φ = k₁·atan(k₂·i), dΦ/dt = k₃·v — and simulates it.
#[test]
fn an_equation_based_component_of_the_students_simulates_and_its_problems_are_one_line() {
    let file = tmp("saturating.mo");
    let src = r#"package Lab
  model NonlinearInductor "Φ = k1·atan(k2·i), dΦ/dt = k3·v"
    extends Modelica.Electrical.Analog.Interfaces.OnePort;
    parameter Real k1 = 0.004, k2 = 0.8, k3 = 1;
    Modelica.Units.SI.MagneticFlux Phi(start = 0, fixed = true);
  equation
    Phi = k1*atan(k2*i);
    der(Phi) = k3*v;
  end NonlinearInductor;
  model Circuit
    Modelica.Electrical.Analog.Sources.StepVoltage source(V = 2, startTime = 0.001);
    Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.15);
    NonlinearInductor coil;
    Modelica.Electrical.Analog.Basic.Ground ground;
  equation
    connect(source.p, resistor.p);
    connect(resistor.n, coil.p);
    connect(coil.n, source.n);
    connect(source.n, ground.p);
    annotation(experiment(StopTime = 0.05, Interval = 0.001));
  end Circuit;
end Lab;
"#;
    std::fs::write(&file, src).unwrap();
    let (code, out, err) = cli(&["simulate", "--model", &file, "--output", "coil.i,coil.Phi,resistor.v"]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("time [s],coil.i [A],coil.Phi [Wb],resistor.v [V]"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 51);
    // settles at i = V/R with Φ = k1·atan(k2·V/R); the resistor takes the whole voltage
    let last = rows.last().unwrap();
    let i_end = 2.0 / 1.15;
    assert!((last[1] - i_end).abs() < 1e-6 * i_end, "{last:?}");
    assert!((last[2] - 0.004 * (0.8 * i_end).atan()).abs() < 1e-9, "{last:?}");
    assert!(rows[1][1] == 0.0 && rows[2][1] > 0.0, "nothing before the step at 1 ms");
    // a parameter override reaches the student's own component
    let (code, out, err) = cli(&["simulate", "--model", &file, "--output", "coil.Phi", "--set", "coil.k1=0.008"]);
    assert_eq!(code, 0, "{err}");
    let phi_end: f64 = out.lines().last().unwrap().split(',').nth(1).unwrap().parse().unwrap();
    assert!((phi_end - 0.008 * (0.8 * i_end).atan()).abs() < 1e-9, "{phi_end}");
    // what is not compiled is one line with its line and construct
    std::fs::write(
        &file,
        src.replace(
            "    der(Phi) = k3*v;\n",
            "    der(Phi) = k3*v;\n    when sample(0, 0.01) then\n    end when;\n",
        ),
    )
    .unwrap();
    let (code, _, err) = cli(&["simulate", "--model", &file]);
    assert_eq!(code, 2);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("line 9, column 5") && err.contains("sample()") && err.contains("not compiled"),
        "{err}"
    );
}

#[test]
fn check_prints_what_the_compiler_did_as_text_and_json_and_names_a_bad_model() {
    let file = tmp("current_into_inductor.mo");
    // Preparation 5: a current source forcing an inductor (index 2: no state is left)
    std::fs::write(
        &file,
        "model CurrentIntoInductor
  Modelica.Electrical.Analog.Sources.StepCurrent source(I = 3.9, startTime = 0.1);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 3.39e-3);
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(source.p, ground.p);
  connect(source.n, inductor.p);
  connect(inductor.n, ground.p);
end CurrentIntoInductor;
",
    )
    .unwrap();
    let (code, out, err) = cli(&["check", "--model", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("Class CurrentIntoInductor has "), "{out}");
    assert!(out.contains("0 state(s)"), "{out}");
    assert!(out.contains("differentiated"), "{out}");
    let (code, out, err) = cli(&["check", "--model", &file, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["class"], "CurrentIntoInductor");
    assert_eq!(v["equations"], v["unknowns"]);
    assert_eq!(v["states"].as_array().map(Vec::len), Some(0));
    assert!(v["index_reductions"].as_array().is_some_and(|r| !r.is_empty()));
    // unbalanced: one equation too few, named with the unknown no equation determines
    let bad = tmp("unbalanced.mo");
    std::fs::write(
        &bad,
        "model U\n  Real x(start = 1, fixed = true);\n  Real y;\nequation\n  der(x) = -x;\nend U;\n",
    )
    .unwrap();
    let (code, out, err) = cli(&["check", "--model", &bad]);
    assert_eq!(code, 2, "{out}");
    assert!(err.contains("unbalanced.mo") && err.contains("nothing determines y"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let (code, _, err) = cli(&["check", "--scenario", "robot-current-step"]);
    assert_eq!(code, 2);
    assert!(err.contains("--model"), "{err}");
}

#[test]
fn a_damper_with_a_free_end_carries_no_torque_and_the_model_simulates() {
    // a half-built motor: the damper hangs on the rotor with its other flange free. A Modelica
    // tool simulates it (the free flange's torque is 0, so is the damper's); the composer's
    // "massless node" refusal hands it to the equation compiler
    let file = tmp("dangling_damper.mo");
    std::fs::write(
        &file,
        "model Dangle
  Modelica.Electrical.Analog.Sources.ConstantVoltage source(V = 10);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.15);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 3.39e-3);
  Modelica.Electrical.Analog.Basic.RotationalEMF emf(k = 0.056);
  Modelica.Electrical.Analog.Basic.Ground ground;
  Modelica.Mechanics.Rotational.Components.Inertia rotor(J = 3.88e-5);
  Modelica.Mechanics.Rotational.Components.Damper damper(d = 3e-5);
equation
  connect(source.p, resistor.p);
  connect(resistor.n, inductor.p);
  connect(inductor.n, emf.p);
  connect(emf.n, source.n);
  connect(source.n, ground.p);
  connect(emf.flange, rotor.flange_a);
  connect(rotor.flange_b, damper.flange_a);
end Dangle;
",
    )
    .unwrap();
    let (code, out, err) = cli(&[
        "simulate",
        "--model",
        &file,
        "--output",
        "rotor.w,damper.tau",
        "--t-end",
        "1",
        "--dt",
        "0.01",
    ]);
    assert_eq!(code, 0, "{err}");
    let last: Vec<f64> = out.lines().last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    // no friction: the free-shaft speed is V/k (the back EMF balances the source)
    assert!((last[1] - 10.0 / 0.056).abs() <= 1e-6 * 178.6, "{last:?}");
    assert!(
        out.lines()
            .skip(1)
            .all(|l| l.split(',').nth(2) == Some("0.0") || l.split(',').nth(2) == Some("-0.0")),
        "{out}"
    );
}
