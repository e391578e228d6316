//! Task 2 through the UI as a student does it (egui_kittest over AccessKit): the motor of
//! Preparation 1 wired from integrators, gains and sums dragged from the palette, its time
//! constants against the component model's; signal-line rules refused with messages; the
//! Preparation 1 starting point compared with the component motor.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::AppState;

mod support;
use measbot_sim::params::{ParamKey as K, Parameters};
use measbot_sim::scenario::{Run, Scenario};
use measbot_sim::workbench::{time_constants, Document};
use support::pointer::{centre_of, drag, type_into};

fn harness() -> Harness<'static, AppState> {
    support::workbench::open(1600.0, 1000.0)
}

/// Drags palette entry `class` onto the canvas at `at` (a fraction of the canvas); returns the
/// new component's name.
fn place(h: &mut Harness<'static, AppState>, class: &str, at: (f32, f32)) -> String {
    let canvas = h.get_by_label("diagram canvas").rect();
    let to = egui::pos2(canvas.left() + canvas.width() * at.0, canvas.top() + canvas.height() * at.1);
    // the palette's button (the inspector names the selected component's class too)
    let from = h.get_by_role_and_label(egui::accesskit::Role::Button, class).rect().center();
    drag(h, from, to);
    let comps = h.state().workbench.doc().components();
    comps.last().map(|c| c.name.clone()).expect("placed")
}

fn connect(h: &mut Harness<'static, AppState>, a: &str, b: &str) {
    let (pa, pb) = (centre_of(h, a), centre_of(h, b));
    drag(h, pa, pb);
    let wires = h.state().workbench.doc().wires();
    assert!(
        wires.iter().any(|w| (w.a == a && w.b == b) || (w.a == b && w.b == a)),
        "{a} → {b}: {:?} ({:?})",
        wires.iter().map(|w| (&w.a, &w.b)).collect::<Vec<_>>(),
        h.state().workbench.messages
    );
}

fn set(h: &mut Harness<'static, AppState>, component: &str, param: &str, value: f64) {
    h.get_by_label(component).click();
    h.run();
    type_into(h, &format!("{component}.{param}"), &format!("{value:e}"));
}

const GAIN: &str = "Modelica.Blocks.Math.Gain";
const ADD3: &str = "Modelica.Blocks.Math.Add3";
const INTEGRATOR: &str = "Modelica.Blocks.Continuous.Integrator";

/// The component motor's poles as time constants −1/λ (the built-in free-shaft motor, same
/// catalogue): the coupled model's eigenvalues, not the lab's τe (shaft held) and τm (the
/// speed's 63.2 % time).
fn component_pole_time_constants() -> Vec<f64> {
    let model = Document::from_run(&Run::new(Scenario::MotorFreeShaft))
        .expect("exports")
        .check()
        .model
        .expect("imports");
    let sys = model.compose().expect("composes");
    let x0 = model.initial_state(&sys).expect("x0");
    let mut tau: Vec<f64> = time_constants(&sys, &x0)
        .expect("poles")
        .iter()
        .filter_map(|p| p.time_constant_s())
        .collect();
    tau.sort_by(f64::total_cmp);
    tau
}

#[test]
fn the_motor_wired_from_blocks_has_the_component_models_poles() {
    let mut h = harness();
    let p = Parameters::default();
    let (r, l, k, j, b) = (
        p.get(K::MotorResistance),
        p.get(K::MotorInductance),
        p.get(K::MotorTorqueConstant),
        p.get(K::MotorInertia),
        p.get(K::MotorFriction),
    );
    // a grid wide enough that no port lands on another block
    let step = place(&mut h, "Modelica.Blocks.Sources.Step", (0.08, 0.25));
    let sum_u = place(&mut h, ADD3, (0.22, 0.25));
    let inv_l = place(&mut h, GAIN, (0.36, 0.25));
    let int_i = place(&mut h, INTEGRATOR, (0.50, 0.25));
    let torque = place(&mut h, GAIN, (0.64, 0.25));
    let sum_t = place(&mut h, ADD3, (0.78, 0.25));
    let inv_j = place(&mut h, GAIN, (0.92, 0.25));
    let int_w = place(&mut h, INTEGRATOR, (0.92, 0.55));
    let ri = place(&mut h, GAIN, (0.36, 0.55));
    let back_emf = place(&mut h, GAIN, (0.50, 0.80));
    let friction = place(&mut h, GAIN, (0.78, 0.55));
    let load = place(&mut h, "Modelica.Blocks.Sources.Constant", (0.64, 0.80));
    for (a, c) in [
        (format!("{step}.y"), format!("{sum_u}.u1")),
        (format!("{ri}.y"), format!("{sum_u}.u2")),
        (format!("{back_emf}.y"), format!("{sum_u}.u3")),
        (format!("{sum_u}.y"), format!("{inv_l}.u")),
        (format!("{inv_l}.y"), format!("{int_i}.u")),
        (format!("{int_i}.y"), format!("{ri}.u")),
        (format!("{int_i}.y"), format!("{torque}.u")),
        (format!("{torque}.y"), format!("{sum_t}.u1")),
        (format!("{friction}.y"), format!("{sum_t}.u2")),
        (format!("{load}.y"), format!("{sum_t}.u3")),
        (format!("{sum_t}.y"), format!("{inv_j}.u")),
        (format!("{inv_j}.y"), format!("{int_w}.u")),
        (format!("{int_w}.y"), format!("{friction}.u")),
        (format!("{int_w}.y"), format!("{back_emf}.u")),
    ] {
        connect(&mut h, &a, &c);
    }
    // a second line into an input is refused, naming it
    let second = format!("{step}.y");
    let taken = format!("{inv_l}.u");
    let (from, to) = (centre_of(&h, &second), centre_of(&h, &taken));
    drag(&mut h, from, to);
    assert!(
        h.state()
            .workbench
            .messages
            .iter()
            .any(|m| m.contains(&taken) && m.contains("exactly one line")),
        "{:?}",
        h.state().workbench.messages
    );
    set(&mut h, &sum_u, "k2", -1.0);
    set(&mut h, &sum_u, "k3", -1.0);
    set(&mut h, &sum_t, "k2", -1.0);
    set(&mut h, &sum_t, "k3", -1.0);
    set(&mut h, &inv_l, "k", 1.0 / l);
    set(&mut h, &ri, "k", r);
    set(&mut h, &back_emf, "k", k);
    set(&mut h, &torque, "k", k);
    set(&mut h, &inv_j, "k", 1.0 / j);
    set(&mut h, &friction, "k", b);
    set(&mut h, &load, "k", 0.0);
    let wb = &h.state().workbench;
    assert!(wb.check.is_ok(), "{:?}", wb.check.findings);
    let run = wb.run.as_ref().expect("simulated");
    let mut ours: Vec<f64> = run.poles.iter().filter_map(|p| p.time_constant_s()).collect();
    ours.sort_by(f64::total_cmp);
    let theirs = component_pole_time_constants();
    assert_eq!(ours.len(), 2, "two real poles of the coupled motor: {:?}", run.poles);
    assert_eq!(ours.len(), theirs.len(), "{ours:?} vs {theirs:?}");
    for (a, c) in ours.iter().zip(&theirs) {
        assert!((a - c).abs() < 1e-9 * c, "{a} s vs the component model's {c} s");
    }
    // both poles are on screen as poles, in ms, with how they differ from the lab's τe and τm
    for tau in &ours {
        let shown = format!("1/|pole| = {} ms (not the lab's τ)", measbot_sim::params::fmt_num(tau * 1e3));
        assert!(h.query_by_label_contains(&shown).is_some(), "{shown} shown");
    }
    assert!(h.query_by_label_contains("so neither pole is the lab's τe or τm").is_some());
}

#[test]
fn the_preparation_1_starting_point_matches_the_component_motor() {
    let mut h = harness();
    h.get_by_label("Start from").click();
    h.run();
    h.get_by_label("motor-block-diagram").click();
    h.run();
    let wb = &h.state().workbench;
    assert!(wb.check.is_ok(), "{:?}", wb.check.findings);
    assert!(wb.doc().components().iter().any(|c| c.name == "invL"));
    // compared with the component model: the current and the speed, both to solver accuracy
    assert_eq!(
        wb.comparison.len(),
        2,
        "{:?}",
        wb.comparison.iter().map(|c| (&c.ours, &c.theirs)).collect::<Vec<_>>()
    );
    for c in &wb.comparison {
        assert!(
            c.largest_difference <= 1e-6 * c.reference_peak,
            "{} vs {}: {} of {}",
            c.ours,
            c.theirs,
            c.largest_difference,
            c.reference_peak
        );
    }
    // its state space names Preparation 1's inputs: the Step's u_m and the constant T_load
    let ss = wb.state_space.as_ref().expect("computed").as_ref().expect("a state space");
    let inputs: Vec<&str> = ss.inputs.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(inputs, ["um", "Tload"]);
    // the scopes are plotted
    let plotted = wb.shown_variables();
    assert!(
        plotted.iter().any(|v| v == "current.u") && plotted.iter().any(|v| v == "speed.u"),
        "{plotted:?}"
    );
    // what the student sees, rendered (Mesa's software Vulkan): not blank
    match h.render() {
        Ok(image) => {
            let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("preparation1-blocks.png");
            image.save(&path).expect("saved");
            let first = *image.get_pixel(0, 0);
            assert!(image.pixels().any(|p| *p != first), "the rendered window is blank");
        }
        Err(e) => println!("no renderer on this machine, screenshot skipped: {e}"),
    }
}

#[test]
fn a_block_model_is_compared_with_a_component_model_of_the_same_file() {
    // J·dω/dt = τ − d·ω twice: from an inertia, a damper and a constant torque, and from blocks
    let text = r#"package Lab
  model Parts
    Modelica.Mechanics.Rotational.Components.Inertia shaft(J = 0.01);
    Modelica.Mechanics.Rotational.Components.Damper bearing(d = 0.2);
    Modelica.Mechanics.Rotational.Components.Fixed fixed;
    Modelica.Mechanics.Rotational.Sources.ConstantTorque drive(tau_constant = 0.5);
  equation
    connect(drive.flange, shaft.flange_a);
    connect(shaft.flange_b, bearing.flange_a);
    connect(bearing.flange_b, fixed.flange);
  end Parts;
  model Blocks
    Modelica.Blocks.Sources.Constant tau(k = 0.5);
    Modelica.Blocks.Math.Add net(k2 = -1);
    Modelica.Blocks.Math.Gain invJ(k = 1/0.01);
    Modelica.Blocks.Continuous.Integrator w;
    Modelica.Blocks.Math.Gain bearing(k = 0.2);
  equation
    connect(tau.y, net.u1);
    connect(bearing.y, net.u2);
    connect(net.y, invJ.u);
    connect(invJ.y, w.u);
    connect(w.y, bearing.u);
    annotation(experiment(StopTime = 0.5, Interval = 0.001));
  end Blocks;
end Lab;
"#;
    let mut h = harness();
    h.state_mut().workbench.open_text("two.mo", text).expect("opens");
    h.run();
    assert_eq!(h.state().workbench.doc().class_path(), "Lab.Blocks");
    h.get_by_label("Compare with").click();
    h.run();
    h.get_by_label("this file: Lab.Parts").click();
    h.run();
    let wb = &h.state().workbench;
    assert_eq!(wb.compare_with, Some(measbot::workbench::CompareTarget::Model("Lab.Parts".into())));
    let pairs: Vec<(&str, &str)> = wb.comparison.iter().map(|c| (c.ours.as_str(), c.theirs.as_str())).collect();
    assert_eq!(pairs, [("w.y", "shaft.w")]);
    let c = &wb.comparison[0];
    // ω∞ = τ/d = 2.5 rad/s, reached within 0.5 s (τm = J/d = 0.05 s)
    assert!((c.reference_peak - 2.5).abs() < 1e-3, "{}", c.reference_peak);
    assert!(c.largest_difference < 1e-9, "{}", c.largest_difference);
}
