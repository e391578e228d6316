//! The equation compiler against closed forms, against measbot's component importer on the
//! same MSL models, and its refusals.

use super::*;
use crate::modelica::{import, SimSettings};
use crate::solve::{Method, Tolerances};

const TIGHT: Tolerances = Tolerances { rtol: 1e-10, atol: 1e-12 };

fn run(src: &str, outputs: &[&str], t_end: f64, dt: f64) -> CompiledRun {
    let m = compile_source(src, None, &[]).unwrap_or_else(|e| panic!("{e}"));
    let outs: Vec<String> = outputs.iter().map(|s| s.to_string()).collect();
    m.simulate(&outs, t_end, dt, Method::Auto, TIGHT).unwrap_or_else(|e| panic!("{e}"))
}

fn channel<'a>(r: &'a CompiledRun, name: &str) -> &'a [f64] {
    &r.channels
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .values
}

#[test]
fn the_library_parses_and_every_model_in_it_is_found() {
    let lib = library().unwrap();
    for path in [
        "Modelica.Electrical.Analog.Basic.Resistor",
        "Modelica.Electrical.Analog.Interfaces.OnePort",
        "Modelica.Mechanics.Rotational.Interfaces.PartialElementaryOneFlangeAndSupport2",
        "Modelica.Mechanics.Translational.Components.Mass",
        "Modelica.Blocks.Interfaces.SISO",
    ] {
        assert!(lib.find_class(path).is_some(), "{path}");
    }
    // every class the workbench's palette writes compiles from text too (a file mixing them
    // with the student's own classes goes through the compiler), but TransferFunction (arrays)
    for class in crate::modelica::msl::CLASSES {
        if class.path.ends_with("TransferFunction") {
            continue;
        }
        assert!(
            lib.find_class(class.path).is_some(),
            "{} is not in the compiler's library",
            class.path
        );
    }
}

/// Preparation 5 / exercise 5's way of writing a component: extends OnePort, one equation.
const STUDENT_RL: &str = include_str!("testdata/student_rl.mo");

#[test]
fn an_equation_written_component_gives_the_first_order_closed_form() {
    let r = run(STUDENT_RL, &["branch.i", "branch.v", "branch.p.i", "branch.n.i"], 0.02, 1e-4);
    let (res, l, u, t0) = (1.15, 3.39e-3, 2.0, 0.001);
    for (k, t) in r.times.iter().enumerate() {
        let exact = if *t < t0 {
            0.0
        } else {
            u / res * (1.0 - (-(t - t0) * res / l).exp())
        };
        assert!(
            (channel(&r, "branch.i")[k] - exact).abs() <= 1e-8,
            "t = {t}: {} vs {exact}",
            channel(&r, "branch.i")[k]
        );
        // OnePort's equations: p.i = i, n.i = −i
        assert_eq!(channel(&r, "branch.p.i")[k], channel(&r, "branch.i")[k]);
        assert_eq!(channel(&r, "branch.n.i")[k], -channel(&r, "branch.i")[k]);
        assert_eq!(channel(&r, "branch.v")[k], if *t < t0 { 0.0 } else { 2.0 });
    }
    assert_eq!(r.channels.iter().find(|c| c.name == "branch.i").unwrap().unit, "A");
}

/// The importer's hand-written MSL motor, its step moved to 10 ms.
fn motor() -> String {
    crate::modelica::import_tests::MOTOR.replace("startTime = 0)", "startTime = 0.01)")
}

#[test]
fn the_msl_motor_compiled_from_equations_equals_measbots_component_model() {
    let outs = ["inductor.i", "rotor.w", "resistor.v", "emf.v", "friction.tau", "rotor.phi"];
    let src = motor();
    let compiled = run(&src, &outs, 0.2, 1e-4);
    let imported = import(&src, None).unwrap();
    let mut settings = SimSettings::new(0.2, 1e-4);
    settings.method = Method::Bdf;
    settings.tolerances = TIGHT;
    let reference = imported
        .simulate(&outs.iter().map(|s| s.to_string()).collect::<Vec<_>>(), settings)
        .unwrap();
    assert_eq!(compiled.times.len(), reference.times.len());
    for name in outs {
        let a = channel(&compiled, name);
        let b = &reference.channels.iter().find(|c| c.name == name).unwrap().values;
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(worst <= 1e-6 * scale, "{name}: worst {worst:e} of {scale:e}");
    }
    // before the step nothing moves; the states are the current and the damper's relative
    // angle and speed: MSL's Damper asks for them (stateSelect = prefer), and with its flange_b
    // fixed they are the rotor's angle and speed
    let m = compile_source(&src, None, &[]).unwrap();
    let mut states = m.state_names();
    states.sort();
    assert_eq!(states, vec!["friction.phi_rel", "friction.w_rel", "inductor.i"]);
    assert_eq!(channel(&compiled, "inductor.i")[50], 0.0);
}

#[test]
fn two_inertias_on_one_flange_need_index_reduction_and_keep_one_angle_and_one_speed() {
    // a torque step on J1, rigidly coupled to J2: w = T·t/(J1 + J2), phi = T·t²/(2(J1 + J2))
    let src = "model TwoInertias
  Modelica.Mechanics.Rotational.Sources.Torque torque;
  Modelica.Blocks.Sources.Constant T(k = 0.2);
  Modelica.Mechanics.Rotational.Components.Inertia j1(J = 1e-3);
  Modelica.Mechanics.Rotational.Components.Inertia j2(J = 3e-3);
equation
  connect(T.y, torque.tau);
  connect(torque.flange, j1.flange_a);
  connect(j1.flange_b, j2.flange_a);
end TwoInertias;";
    let m = compile_source(src, None, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.state_names().len(), 2, "{:?}", m.state_names());
    let r = m
        .simulate(
            &["j1.w".into(), "j2.w".into(), "j2.phi".into(), "j1.a".into()],
            1.0,
            0.01,
            Method::Auto,
            TIGHT,
        )
        .unwrap_or_else(|e| panic!("{e}"));
    let a = 0.2 / 4e-3;
    for (k, t) in r.times.iter().enumerate() {
        assert!((channel(&r, "j1.w")[k] - a * t).abs() <= 1e-8 * (1.0 + a * t));
        assert!((channel(&r, "j2.w")[k] - a * t).abs() <= 1e-8 * (1.0 + a * t));
        assert!((channel(&r, "j2.phi")[k] - 0.5 * a * t * t).abs() <= 1e-7 * (1.0 + a * t * t));
        assert!((channel(&r, "j1.a")[k] - a).abs() <= 1e-9 * a);
    }
}

#[test]
fn an_ideal_gear_between_two_inertias_reflects_the_load_through_the_ratio_squared() {
    // T on J1, gear ratio n to J2: (J1 + J2/n²)·dw1/dt = T
    let src = "model Geared
  Modelica.Mechanics.Rotational.Sources.Torque torque;
  Modelica.Blocks.Sources.Constant T(k = 0.1);
  Modelica.Mechanics.Rotational.Components.Inertia j1(J = 2e-4);
  Modelica.Mechanics.Rotational.Components.IdealGear gear(ratio = 4);
  Modelica.Mechanics.Rotational.Components.Inertia j2(J = 8e-3);
equation
  connect(T.y, torque.tau);
  connect(torque.flange, j1.flange_a);
  connect(j1.flange_b, gear.flange_a);
  connect(gear.flange_b, j2.flange_a);
end Geared;";
    let r = run(src, &["j1.w", "j2.w"], 0.5, 0.01);
    let a1 = 0.1 / (2e-4 + 8e-3 / 16.0);
    for (k, t) in r.times.iter().enumerate() {
        assert!((channel(&r, "j1.w")[k] - a1 * t).abs() <= 1e-8 * (1.0 + a1 * t), "t = {t}");
        assert!((channel(&r, "j2.w")[k] - a1 * t / 4.0).abs() <= 1e-8 * (1.0 + a1 * t));
    }
}

#[test]
fn a_current_source_forcing_an_inductor_is_index_two_and_says_what_it_did() {
    // Preparation 5: i is fixed by the source, so der(i) is fixed by its derivative; the
    // inductor voltage is L·di/dt = 0 between the steps (the impulse at the step is lost)
    let src = "model CurrentIntoInductor
  Modelica.Electrical.Analog.Sources.StepCurrent source(I = 3.9, startTime = 0.1);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 3.39e-3);
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(source.p, ground.p);
  connect(source.n, inductor.p);
  connect(inductor.n, ground.p);
end CurrentIntoInductor;";
    let m = compile_source(src, None, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert!(m.state_names().is_empty(), "{:?}", m.state_names());
    assert!(m.notes.iter().any(|n| n.contains("index reduction")), "{:?}", m.notes);
    let r = m
        .simulate(&["inductor.i".into(), "inductor.v".into()], 0.2, 0.01, Method::Auto, TIGHT)
        .unwrap_or_else(|e| panic!("{e}"));
    for (k, t) in r.times.iter().enumerate() {
        let i = if *t < 0.1 { 0.0 } else { 3.9 };
        assert!((channel(&r, "inductor.i")[k] - i).abs() < 1e-12, "t = {t}");
        assert_eq!(channel(&r, "inductor.v")[k], 0.0);
    }
}

#[test]
fn the_students_nonlinear_inductor_is_solved_by_newton_inside_each_step() {
    // Preparation 5: Φ = k1·atan(k2·i), dΦ/dt = k3·v, in series with R from a 2 V source.
    let src = "model Saturating
  model NonlinearInductor
    extends Modelica.Electrical.Analog.Interfaces.OnePort;
    parameter Real k1 = 0.004, k2 = 0.8, k3 = 1;
    Modelica.Units.SI.MagneticFlux Phi(start = 0, fixed = true);
  equation
    Phi = k1*atan(k2*i);
    der(Phi) = k3*v;
  end NonlinearInductor;
  Modelica.Electrical.Analog.Sources.ConstantVoltage source(V = 2);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.15);
  NonlinearInductor coil;
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(source.p, resistor.p);
  connect(resistor.n, coil.p);
  connect(coil.n, source.n);
  connect(source.n, ground.p);
end Saturating;";
    let r = run(src, &["coil.i", "coil.Phi"], 0.02, 1e-3);
    // reference: dΦ/dt = 2 − R·i(Φ) with i = tan(Φ/k1)/k2, classical RK4 with a fine step
    let (k1, k2, res) = (0.004, 0.8, 1.15);
    let f = |phi: f64| 2.0 - res * (phi / k1).tan() / k2;
    let mut phi = 0.0;
    let h = 1e-6;
    let mut t = 0.0;
    for (k, ts) in r.times.iter().enumerate() {
        while t < *ts - 1e-12 {
            let a = f(phi);
            let b = f(phi + 0.5 * h * a);
            let c = f(phi + 0.5 * h * b);
            let d = f(phi + h * c);
            phi += h / 6.0 * (a + 2.0 * b + 2.0 * c + d);
            t += h;
        }
        assert!(
            (channel(&r, "coil.Phi")[k] - phi).abs() <= 1e-9,
            "t = {ts}: {} vs {phi}",
            channel(&r, "coil.Phi")[k]
        );
        let i = (phi / k1).tan() / k2;
        assert!((channel(&r, "coil.i")[k] - i).abs() <= 1e-6 * (1.0 + i.abs()));
    }
}

#[test]
fn a_steady_state_initial_equation_starts_at_rest_under_load() {
    // der(w) = 0 at t = 0 with a constant voltage: w0 = k·u/(k² + R·d)
    let src = "model Steady
  Modelica.Electrical.Analog.Sources.ConstantVoltage source(V = 10);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.63);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 4.6e-3);
  Modelica.Electrical.Analog.Basic.RotationalEMF emf(k = 0.0533);
  Modelica.Electrical.Analog.Basic.Ground ground;
  Modelica.Mechanics.Rotational.Components.Inertia rotor(J = 2.5e-5);
  Modelica.Mechanics.Rotational.Components.Damper friction(d = 1e-5);
  Modelica.Mechanics.Rotational.Components.Fixed fixed;
initial equation
  der(rotor.w) = 0;
  der(inductor.i) = 0;
equation
  connect(source.p, resistor.p);
  connect(resistor.n, inductor.p);
  connect(inductor.n, emf.p);
  connect(emf.n, source.n);
  connect(source.n, ground.p);
  connect(emf.flange, rotor.flange_a);
  connect(rotor.flange_b, friction.flange_a);
  connect(friction.flange_b, fixed.flange);
end Steady;";
    let r = run(src, &["rotor.w", "inductor.i"], 0.05, 0.01);
    let (res, k, d, u) = (1.63, 0.0533, 1e-5, 10.0);
    let w0 = k * u / (k * k + res * d);
    for w in channel(&r, "rotor.w") {
        assert!((w - w0).abs() <= 1e-8 * w0, "{w} vs {w0}");
    }
}

#[test]
fn a_sine_source_drives_a_first_order_block_as_the_closed_form_says() {
    // FirstOrder(k, T) fed by sin(2π f t): the forced response plus the transient
    let src = "model Filtered
  Modelica.Blocks.Sources.Sine sine(f = 5);
  Modelica.Blocks.Continuous.FirstOrder lag(k = 2, T = 0.05);
equation
  connect(sine.y, lag.u);
end Filtered;";
    let r = run(src, &["lag.y"], 0.5, 0.005);
    let (k, tc, w) = (2.0, 0.05, 2.0 * std::f64::consts::PI * 5.0);
    for (j, t) in r.times.iter().enumerate() {
        // y' = (k sin wt − y)/T, y(0) = 0
        let den = 1.0 + (w * tc).powi(2);
        let exact = k / den * ((w * t).sin() - w * tc * (w * t).cos() + w * tc * (-t / tc).exp());
        assert!(
            (channel(&r, "lag.y")[j] - exact).abs() <= 1e-7,
            "t = {t}: {} vs {exact}",
            channel(&r, "lag.y")[j]
        );
    }
}

#[test]
fn conditional_support_when_enabled_carries_the_reaction_torque() {
    // a Torque source with its support on a second inertia: the housing turns the other way
    let src = "model Housing
  Modelica.Mechanics.Rotational.Sources.Torque torque(useSupport = true);
  Modelica.Blocks.Sources.Constant T(k = 1);
  Modelica.Mechanics.Rotational.Components.Inertia shaft(J = 1);
  Modelica.Mechanics.Rotational.Components.Inertia housing(J = 2);
equation
  connect(T.y, torque.tau);
  connect(torque.flange, shaft.flange_a);
  connect(torque.support, housing.flange_a);
end Housing;";
    let r = run(src, &["shaft.w", "housing.w"], 1.0, 0.1);
    let last = r.times.len() - 1;
    assert!((channel(&r, "shaft.w")[last] - 1.0).abs() < 1e-9);
    assert!((channel(&r, "housing.w")[last] + 0.5).abs() < 1e-9);
}

#[test]
fn problems_are_named_with_their_line_and_construct() {
    let cases: &[(&str, &str)] = &[
        (
            "model M\n  Real x;\nequation\n  when sample(0, 0.1) then\n  end when;\nend M;",
            "line 4, column 3: sample() (events and discrete variables) (in 'sample(0, 0.1)') is not compiled by measbot yet",
        ),
        (
            "model M\n  Modelica.Electrical.Analog.Basic.Resistr r;\nend M;",
            "unknown class 'Modelica.Electrical.Analog.Basic.Resistr'",
        ),
        (
            "model M\n  Modelica.Electrical.Analog.Basic.Resistor r(Rx = 1);\nend M;",
            "'Rx' is not an element of Modelica.Electrical.Analog.Basic.Resistor",
        ),
        (
            "model M\n  Real x;\n  Real y;\nequation\n  der(x) = -x;\nend M;",
            "nothing determines y",
        ),
        (
            "model M\n  Real x;\nequation\n  der(x) = -x;\n  x = 1;\nend M;",
            "these equations are one too many",
        ),
        (
            "model M\n  parameter Real a = b;\n  parameter Real b = a;\n  Real x;\nequation\n  der(x) = a;\nend M;",
            "cycle",
        ),
        ("model M\n  Real x[3];\nend M;", "arrays are not compiled"),
        (
            "model M\n  extends Modelica.Electrical.Analog.Interfaces.OnePort;\nend M;",
            "nothing determines",
        ),
    ];
    for (src, want) in cases {
        let e = match compile_source(src, None, &[]) {
            Ok(_) => panic!("{src} compiled"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(want), "{src}\n→ {e}\nwanted: {want}");
    }
}

#[test]
fn an_unknown_name_is_pointed_at_where_it_is_written() {
    let bad = STUDENT_RL.replace("v = R*i + L*der(i);", "v = Rx*i + L*der(i);");
    let e = compile_source(&bad, None, &[]).unwrap_err();
    assert_eq!((e.line, e.column), (7, 9), "{e}");
    assert!(matches!(&e.problem, Problem::UnknownName { name } if name == "Rx"), "{e}");
}

#[test]
fn a_set_override_replaces_a_parameter_and_an_unknown_one_is_refused() {
    let m = compile_source(STUDENT_RL, None, &[("branch.R".into(), 2.3)]).unwrap();
    let r = m.simulate(&["branch.i".into()], 1.0, 0.5, Method::Auto, TIGHT).unwrap();
    assert!((r.channels[0].values[2] - 2.0 / 2.3).abs() < 1e-9);
    let e = compile_source(STUDENT_RL, None, &[("branch.Rx".into(), 2.3)]).unwrap_err();
    assert!(matches!(e.problem, Problem::UnknownOverride { .. }), "{e}");
}

#[test]
fn a_conditional_component_reads_and_prints_back() {
    let src = "model M\n  parameter Boolean b = false;\n  Real x if b;\nend M;\n";
    let file = crate::modelica::parse(src).unwrap();
    assert_eq!(crate::modelica::print(&file), src);
}

#[test]
fn msl_3_2_units_are_read_as_msl_4_0s_with_a_note() {
    let src = "model M
  parameter Modelica.SIunits.Inductance L = 2;
  Modelica.SIunits.Current i(start = 0, fixed = true);
equation
  L*der(i) = 1;
end M;";
    let m = compile_source(src, None, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert!(m.notes.iter().any(|n| n.contains("Modelica.SIunits")), "{:?}", m.notes);
    let r = m.simulate(&["i".into()], 1.0, 0.5, Method::Auto, TIGHT).unwrap();
    assert_eq!(r.channels[0].unit, "A");
    assert!((r.channels[0].values[2] - 0.5).abs() < 1e-12);
}

#[test]
fn a_limiter_clips_and_an_elasto_backlash_transmits_nothing_inside_its_gap() {
    let src = "model Clip
  Modelica.Blocks.Sources.Ramp ramp(height = 4, duration = 1);
  Modelica.Blocks.Nonlinear.Limiter limiter(uMax = 1);
equation
  connect(ramp.y, limiter.u);
end Clip;";
    let r = run(src, &["limiter.y", "ramp.y"], 1.0, 0.125);
    for (k, t) in r.times.iter().enumerate() {
        let u = 4.0 * t;
        assert!((channel(&r, "limiter.y")[k] - u.clamp(-1.0, 1.0)).abs() < 1e-12, "t = {t}");
    }
    // a torque on J1 through a backlash of b: J2 stays at rest until J1 has turned b/2
    let src = "model Gap
  Modelica.Mechanics.Rotational.Sources.Torque torque;
  Modelica.Blocks.Sources.Constant T(k = 1);
  Modelica.Mechanics.Rotational.Components.Inertia j1(J = 1, phi(start = 0, fixed = true), w(start = 0, fixed = true));
  Modelica.Mechanics.Rotational.Components.ElastoBacklash backlash(c = 1e4, d = 10, b = 0.02);
  Modelica.Mechanics.Rotational.Components.Inertia j2(J = 1);
equation
  connect(T.y, torque.tau);
  connect(torque.flange, j1.flange_a);
  connect(j1.flange_b, backlash.flange_a);
  connect(backlash.flange_b, j2.flange_a);
end Gap;";
    let r = run(src, &["j1.phi", "j2.w"], 0.1, 0.01);
    // free flight of J1 over the half gap 0.01 rad: t = sqrt(2·0.01/1) = 0.141 s > 0.1 s
    for (k, t) in r.times.iter().enumerate() {
        assert!((channel(&r, "j1.phi")[k] - 0.5 * t * t).abs() < 1e-9, "t = {t}");
        assert_eq!(channel(&r, "j2.w")[k], 0.0);
    }
}

#[test]
fn a_bouncing_ball_reinits_its_speed_at_each_impact() {
    // h'' = −g; when h <= 0: v := −e·pre(v). First impact at t1 = sqrt(2·h0/g), then the
    // flights last 2·e·v1/g, 2·e²·v1/g, …
    let src = "model Ball
  parameter Real e = 0.8, g = 9.81;
  Real h(start = 1, fixed = true);
  Real v(start = 0, fixed = true);
equation
  der(h) = v;
  der(v) = -g;
  when h <= 0 then
    reinit(v, -e*pre(v));
  end when;
end Ball;";
    let r = run(src, &["h", "v"], 1.5, 0.001);
    let (g, e): (f64, f64) = (9.81, 0.8);
    let t1 = (2.0 / g).sqrt();
    let v1 = g * t1;
    let t2 = t1 + 2.0 * e * v1 / g;
    let h_at = |t: f64| -> f64 {
        if t < t1 {
            1.0 - 0.5 * g * t * t
        } else if t < t2 {
            let s = t - t1;
            e * v1 * s - 0.5 * g * s * s
        } else {
            let s = t - t2;
            e * e * v1 * s - 0.5 * g * s * s
        }
    };
    for (k, t) in r.times.iter().enumerate() {
        if *t > t2 + 2.0 * e * e * v1 / g {
            break;
        }
        assert!(
            (channel(&r, "h")[k] - h_at(*t)).abs() < 1e-6,
            "t = {t}: {} vs {}",
            channel(&r, "h")[k],
            h_at(*t)
        );
    }
    // a reinit of something that is not a state is named
    let bad = src.replace("reinit(v, -e*pre(v));", "reinit(g, 1);");
    let e = compile_source(&bad, None, &[]).unwrap_err().to_string();
    assert!(e.contains("reinit() needs a variable") || e.contains("not a state"), "{e}");
}

#[test]
fn check_reports_counts_states_index_reductions_and_loops() {
    use super::check::BlockKind;
    // a rigid joint: two inertias on one flange (index 2), the lab's "one angle, one speed"
    let src = "model Joint
  Modelica.Mechanics.Rotational.Sources.ConstantTorque tau(tau_constant = 1);
  Modelica.Mechanics.Rotational.Components.Inertia j1(J = 2);
  Modelica.Mechanics.Rotational.Components.Inertia j2(J = 3);
equation
  connect(tau.flange, j1.flange_a);
  connect(j1.flange_b, j2.flange_a);
end Joint;";
    let c = compile_source(src, None, &[]).unwrap_or_else(|e| panic!("{e}")).check;
    assert_eq!(c.class, "Joint");
    assert_eq!(c.equations, c.unknowns, "a balanced model");
    // per instance: an Inertia writes 5 equations and has 7 unknowns (phi, w, a and its flanges')
    let j1 = c.instances.iter().find(|i| i.instance == "j1").expect("j1 counted");
    assert_eq!((j1.equations, j1.unknowns), (5, 7));
    // the connector instances are counted in their component, not on their own
    assert!(c.instances.iter().all(|i| !i.instance.contains("flange")), "{:?}", c.instances);
    assert_eq!(c.instances.iter().map(|i| i.equations).sum::<usize>(), c.equations);
    assert_eq!(c.instances.iter().map(|i| i.unknowns).sum::<usize>(), c.unknowns);
    assert_eq!(c.states.len(), 2, "{:?}", c.states);
    assert!(c.states.iter().any(|s| s.name.ends_with(".phi") && s.unit == "rad"));
    assert!(c.states.iter().any(|s| s.name.ends_with(".w") && s.unit == "rad/s"));
    assert!(c.states.iter().all(|s| s.reason.contains("der(")), "{:?}", c.states);
    assert_eq!(
        c.index_reductions
            .iter()
            .filter(|r| r.starts_with("differentiated w = der(phi)"))
            .count(),
        2
    );
    assert_eq!(c.index_reductions.iter().filter(|r| r.starts_with("dummy derivative")).count(), 2);
    // the accelerations of the rigid joint are one linear loop
    let lp = c.loops.iter().find(|b| b.kind == BlockKind::LinearLoop).expect("a linear loop");
    assert!(
        lp.unknowns.len() >= 2 && lp.equations.iter().any(|e| e.starts_with("der of: w = der(phi)")),
        "{lp:?}"
    );
    let text = c.to_text();
    assert!(text.starts_with("Class Joint has "), "{text}");
    assert!(text.contains("linear algebraic loop, LU each evaluation"), "{text}");

    // a nonlinear inductor: one nonlinear scalar block; an RL circuit: no index reduction
    let src = "model Sat
  parameter Real k1 = 0.004, k2 = 0.8;
  Real Phi(start = 0, fixed = true);
  Real i;
equation
  Phi = k1*atan(k2*i);
  der(Phi) = 2 - 1.15*i;
end Sat;";
    let c = compile_source(src, None, &[]).unwrap_or_else(|e| panic!("{e}")).check;
    assert_eq!((c.equations, c.unknowns, c.parameters), (2, 2, 2));
    assert!(c.index_reductions.is_empty());
    assert_eq!(c.states.len(), 1);
    assert_eq!(c.states[0].reason, "its derivative appears in der(Phi) = 2 - 1.15*i (line 7)");
    assert_eq!(c.block_counts.get("nonlinear_scalar"), Some(&1), "{:?}", c.block_counts);
    assert!(c.to_text().contains("Index reduction: none needed"));
}

#[test]
fn the_labs_nonlinear_inductor_runs_at_every_step_height_and_equals_its_chain_rule_form() {
    // seed 001 S1 ex. 5 as the lab writes it (Φ = k1·atan(k2·i), dΦ/dt = k3·v), shaft locked:
    // a trial step of the solver can ask for a flux beyond k1·π/2 (no current gives it); that
    // evaluation fails, the solver steps back, and the run goes on (it used to stop "at t = 0")
    let circuit = |inductor: &str| {
        format!(
            "model Locked
  model Coil
    extends Modelica.Electrical.Analog.Interfaces.OnePort;
    parameter Real k1 = 3.39e-3, k2 = 1, k3 = 1;
    Real Phi;
  equation
    {inductor}
  end Coil;
  parameter Real U = 10;
  Modelica.Electrical.Analog.Sources.StepVoltage step(V = U, startTime = 0.1);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.15);
  Coil coil;
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(step.p, resistor.p);
  connect(resistor.n, coil.p);
  connect(coil.n, step.n);
  connect(step.n, ground.p);
end Locked;"
        )
    };
    let labs = circuit("Phi = k1*atan(k2*i);\n    der(Phi) = k3*v;");
    let chain_rule = circuit("Phi = k1*atan(k2*i);\n    k3*v = k1*k2/(1 + (k2*i)^2)*der(i);");
    for u in [1.0, 10.0, 60.0] {
        let set = [("U".to_string(), u)];
        let a = compile_source(&labs, None, &set).unwrap_or_else(|e| panic!("{e}"));
        let b = compile_source(&chain_rule, None, &set).unwrap_or_else(|e| panic!("{e}"));
        // the CLI's and the workbench's tolerances (at U = 60 V the coil is deep in saturation:
        // dΦ/di = k1·k2/(1 + (k2·i)²) ≈ 1.3 µH, a time constant of about 1 µs)
        let tol = SimSettings::new(0.2, 1e-3).tolerances;
        let ra = a
            .simulate(&["coil.i".into()], 0.2, 1e-3, Method::Auto, tol)
            .unwrap_or_else(|e| panic!("U = {u}: {e}"));
        let rb = b
            .simulate(&["coil.i".into()], 0.2, 1e-3, Method::Auto, tol)
            .unwrap_or_else(|e| panic!("U = {u}: {e}"));
        let (ia, ib) = (channel(&ra, "coil.i"), channel(&rb, "coil.i"));
        let last = ia[ia.len() - 1];
        assert!(
            (last - u / 1.15).abs() <= 1e-6 * u,
            "U = {u}: i(0.2 s) = {last}, U/R = {}",
            u / 1.15
        );
        for (k, (x, y)) in ia.iter().zip(ib).enumerate() {
            assert!((x - y).abs() <= 1e-5 * (1.0 + y.abs()), "U = {u}, t = {}: {x} vs {y}", ra.times[k]);
        }
    }
}

#[test]
fn every_exported_scenario_compiled_from_its_equations_equals_the_composer() {
    // the same exported file two ways: measbot's importer + composer (the elements it knows by
    // name) and the equation compiler (every class from its Modelica text: msl_subset.mo and
    // package Measbot), both on their exact ZOH path where linear, on every state the compiler
    // chose; 1e-9 of each variable's range
    let settings = SimSettings::new(0.5, 1e-3);
    let mut compared = Vec::new();
    for &scenario in crate::scenario::Scenario::ALL {
        let run = crate::scenario::Run::new(scenario);
        let text = match crate::modelica::export_run(&run) {
            Ok(t) => t,
            // the distance measurement's contact logic is not exported (its when-clauses: issue 19)
            Err(e) if scenario == crate::scenario::Scenario::RobotDistanceMeasurement => {
                assert!(e.to_string().contains("state events"), "{e}");
                continue;
            }
            Err(e) => panic!("{scenario:?}: {e}"),
        };
        let imported = import(&text, None).unwrap_or_else(|e| panic!("{scenario:?}: {e}"));
        let compiled = compile_source(&text, Some(&imported.class), &[]).unwrap_or_else(|e| panic!("{scenario:?}: {e}"));
        let outputs: Vec<String> = compiled.state_names().into_iter().filter(|s| s != "time").collect();
        let b = compiled
            .simulate(&outputs, settings.t_end, settings.dt, Method::Auto, settings.tolerances)
            .unwrap_or_else(|e| panic!("{scenario:?}: {e}"));
        // the composer reads a saturating inductor's and a PI controller's states by other names
        let Ok(a) = imported.simulate(&outputs, settings) else {
            assert!(
                matches!(
                    scenario,
                    crate::scenario::Scenario::MotorNonlinearInductor | crate::scenario::Scenario::RobotCurrentController
                ),
                "{scenario:?}: the composer cannot sample {outputs:?}"
            );
            continue;
        };
        if compiled.is_affine() {
            assert!(b.method.starts_with("exact-zoh"), "{scenario:?}: {}", b.method);
        }
        for (ca, cb) in a.channels.iter().zip(&b.channels) {
            let range = ca.values.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
            for (k, (x, y)) in ca.values.iter().zip(&cb.values).enumerate() {
                assert!(
                    (x - y).abs() <= 1e-9 * range,
                    "{scenario:?}: {} at t = {}: composer {x}, compiled {y}",
                    ca.name,
                    a.times[k]
                );
            }
        }
        compared.push(scenario);
    }
    assert!(compared.len() >= 7, "{compared:?}");
}

/// An unbalanced model says which component lacks equations (MLS §4.7: a component's own
/// equations = its unknowns less the flows at its connectors and its inputs): the student's
/// coil without its two equations; a block without its equation (its input counted as
/// determined outside); balanced components (a gain fed from outside) are not blamed.
#[test]
fn an_unbalanced_model_names_the_component_that_lacks_equations() {
    let coil = "model Coil
  extends Modelica.Electrical.Analog.Interfaces.OnePort;
  parameter Real k1 = 3.39e-3;
  Real Phi;
equation
end Coil;
model M
  Modelica.Electrical.Analog.Sources.StepVoltage source(V = 1);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1);
  Coil coil;
  Modelica.Electrical.Analog.Basic.Ground ground;
  Modelica.Blocks.Sources.Constant c(k = 2);
  Modelica.Blocks.Math.Gain gain(k = 3);
equation
  connect(source.p, resistor.p);
  connect(resistor.n, coil.p);
  connect(coil.n, source.n);
  connect(source.n, ground.p);
  connect(c.y, gain.u);
end M;";
    let e = compile_source(coil, Some("M"), &[])
        .expect_err("the coil has no equations")
        .to_string();
    assert!(
        e.contains("coil: 3 equations for 5 unknowns (7 variables less 2 flows at its connectors), 2 missing;"),
        "{e}"
    );
    assert!(!e.contains("gain:") && !e.contains("resistor:") && !e.contains("source:"), "{e}");
    // a block whose equation is missing: its input is determined outside
    let block = "block Twice
  extends Modelica.Blocks.Interfaces.SISO;
equation
end Twice;
model N
  Modelica.Blocks.Sources.Constant c(k = 2);
  Twice twice;
equation
  connect(c.y, twice.u);
end N;";
    let e = compile_source(block, Some("N"), &[]).expect_err("no equation in Twice").to_string();
    assert!(
        e.contains("twice: 0 equations for 1 unknowns (2 variables less 1 inputs), 1 missing;"),
        "{e}"
    );
    assert!(!e.contains("c:"), "{e}");
}

/// MSL 4.0's `Blocks.Math.Sin` (which the workbench writes for the distance measurement's
/// block diagrams) reads back: y = sin(u) on a ramp, sample by sample.
#[test]
fn the_sine_block_outputs_the_sine_of_its_input() {
    let src = "model T
  Modelica.Blocks.Sources.Ramp ramp(height = 3, duration = 1);
  Modelica.Blocks.Math.Sin s;
  Modelica.Blocks.Continuous.FirstOrder lag(k = 1, T = 0.1);
equation
  connect(ramp.y, s.u);
  connect(s.y, lag.u);
end T;";
    let m = compile_source(src, None, &[]).unwrap_or_else(|e| panic!("{e}"));
    let run = m
        .simulate(&["ramp.y".into(), "s.y".into()], 1.0, 0.01, Method::Auto, TIGHT)
        .unwrap_or_else(|e| panic!("{e}"));
    let (u, y) = (&run.channels[0].values, &run.channels[1].values);
    for (k, (u, y)) in u.iter().zip(y).enumerate() {
        assert!((y - u.sin()).abs() < 1e-12, "sample {k}: sin({u}) = {}, got {y}", u.sin());
    }
    assert!((u.last().unwrap() - 3.0).abs() < 1e-12);
}
