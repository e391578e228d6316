//! The workbench's document model against closed forms and the import it shares with the CLI.

use super::*;
use crate::compose::StateRole;
use crate::modelica::msl::{self, MslClass};
use crate::scenario::{Run, Scenario};

fn path(p: &str) -> &'static MslClass {
    msl::lookup(p).unwrap_or_else(|| panic!("{p}"))
}

const R_OHM: f64 = 1.63;
const L_H: f64 = 4.6e-3;
const K_NM_PER_A: f64 = 0.0533;
const J_KG_M2: f64 = 2.5e-5;

/// The lab's motor (Preparation 3) wired through the document API as a student wires it:
/// step voltage → resistor → inductor → EMF → ground, EMF → inertia.
fn motor() -> Document {
    let mut d = Document::new("Lab", "Motor");
    let src = d.add(path("Modelica.Electrical.Analog.Sources.StepVoltage"), [-60.0, 10.0]);
    let r = d.add(path("Modelica.Electrical.Analog.Basic.Resistor"), [-30.0, 40.0]);
    let l = d.add(path("Modelica.Electrical.Analog.Basic.Inductor"), [10.0, 40.0]);
    let emf = d.add(path("Modelica.Electrical.Analog.Basic.RotationalEMF"), [40.0, 10.0]);
    let g = d.add(path("Modelica.Electrical.Analog.Basic.Ground"), [-60.0, -30.0]);
    let j = d.add(path("Modelica.Mechanics.Rotational.Components.Inertia"), [80.0, 10.0]);
    assert_eq!(
        [&src, &r, &l, &emf, &g, &j],
        ["stepVoltage", "resistor", "inductor", "rotationalEMF", "ground", "inertia"]
    );
    for (a, b) in [
        ("stepVoltage.p", "resistor.p"),
        ("resistor.n", "inductor.p"),
        ("inductor.n", "rotationalEMF.p"),
        ("rotationalEMF.n", "ground.p"),
        ("stepVoltage.n", "ground.p"),
        ("rotationalEMF.flange", "inertia.flange_a"),
    ] {
        d.connect(a, b).unwrap_or_else(|e| panic!("{e}"));
    }
    d.set_param("resistor", "R", R_OHM).expect("R");
    d.set_param("inductor", "L", L_H).expect("L");
    d.set_param("rotationalEMF", "k", K_NM_PER_A).expect("k");
    d.set_param("inertia", "J", J_KG_M2).expect("J");
    d.set_param("stepVoltage", "V", 10.0).expect("V");
    d
}

#[test]
fn a_motor_built_from_parts_has_the_closed_form_poles() {
    let d = motor();
    let check = d.check();
    assert!(check.is_ok(), "{:?}", check.findings);
    assert!(check.errors().next().is_none());
    let roles: Vec<StateRole> = check.states.iter().map(|s| s.role).collect();
    assert_eq!(roles, [StateRole::Current, StateRole::BodyPosition, StateRole::BodyVelocity]);
    assert_eq!(check.equations, check.unknowns);
    // 6 components with 2 + 2 + 2 + 3 + 1 + 2 ports
    assert_eq!(check.unknowns, 2 * 12);
    let model = check.model.as_ref().expect("imports");
    let run = simulate(model, &["inertia.w".into(), "inductor.i".into()], 0.2, 1e-4).expect("simulates");
    // L·di/dt = V − R·i − k·w, J·dw/dt = k·i: λ² + (R/L)·λ + k²/(L·J) = 0
    let (a, b) = (R_OHM / L_H, K_NM_PER_A * K_NM_PER_A / (L_H * J_KG_M2));
    let disc = a * a - 4.0 * b;
    assert!(disc > 0.0, "two real poles for these values");
    let expect = [(-a + disc.sqrt()) / 2.0, (-a - disc.sqrt()) / 2.0];
    assert_eq!(run.poles.len(), 2);
    for (p, e) in run.poles.iter().zip(expect) {
        assert!((p.re - e).abs() < 1e-9 * e.abs(), "{} vs {e}", p.re);
        assert_eq!(p.im, 0.0);
    }
    // the final speed: V/k (no friction, no load)
    let w = &run.simulation.channels[0].values;
    let w_end = *w.last().expect("samples");
    assert!((w_end - 10.0 / K_NM_PER_A).abs() < 1e-4 * 10.0 / K_NM_PER_A, "{w_end}");
}

#[test]
fn with_the_rotor_held_the_electrical_time_constant_is_l_over_r() {
    let mut d = motor();
    d.add(path("Modelica.Mechanics.Rotational.Components.Fixed"), [100.0, 10.0]);
    d.connect("inertia.flange_b", "fixed.flange").expect("connects");
    let check = d.check();
    assert!(check.is_ok(), "{:?}", check.findings);
    let model = check.model.as_ref().expect("imports");
    let run = simulate(model, &["inductor.i".into()], 0.05, 1e-5).expect("simulates");
    assert_eq!(run.poles.len(), 1);
    let tau = run.poles[0].time_constant_s().expect("a real pole");
    assert!((tau - L_H / R_OHM).abs() < 1e-12, "{tau}");
    // and the current reaches V/R·(1 − e^(−t/τ)) at t = τ
    let k = (tau / 1e-5).round() as usize;
    let i = run.simulation.channels[0].values[k];
    let t = run.simulation.times[k];
    let expect = 10.0 / R_OHM * (1.0 - (-t / tau).exp());
    assert!((i - expect).abs() < 1e-6 * expect, "{i} vs {expect}");
}

#[test]
fn a_connection_between_domains_is_refused_naming_both_ports() {
    let mut d = motor();
    let before = d.clone();
    let e = d.connect("resistor.n", "inertia.flange_b").expect_err("refused");
    let text = e.to_string();
    assert!(text.contains("resistor.n") && text.contains("inertia.flange_b"), "{text}");
    assert!(text.contains("electrical pin") && text.contains("rotational flange"), "{text}");
    assert_eq!(d, before);
    let m = d.add(path("Modelica.Mechanics.Translational.Components.Mass"), [0.0, -60.0]);
    let e = d.connect("inertia.flange_b", &format!("{m}.flange_a")).expect_err("refused");
    assert!(e.to_string().contains("translational flange"), "{e}");
    assert!(d
        .connect("resistor.q", "inductor.p")
        .expect_err("no port")
        .to_string()
        .contains("its ports: p, n"));
    assert!(d.connect("resistor.p", "resistor.p").is_err());
    assert!(d
        .connect("resistor.p", "stepVoltage.p")
        .expect_err("twice")
        .to_string()
        .contains("already connected"));
}

#[test]
fn undo_and_redo_round_trip_every_edit() {
    let mut e = Editor::new(motor());
    let start = e.doc().clone();
    e.edit(|d| d.move_by(&["resistor".into()], [5.0, -5.0])).expect("move");
    e.edit(|d| d.rename("inertia", "rotor")).expect("rename");
    e.edit(|d| {
        d.remove(&["inductor".into()]);
        Ok(())
    })
    .expect("remove");
    let after = e.doc().clone();
    assert!(after.component("inductor").is_none());
    assert!(after
        .wires()
        .iter()
        .all(|w| !w.a.starts_with("inductor") && !w.b.starts_with("inductor")));
    assert!(after.wires().iter().any(|w| w.b == "rotor.flange_a"));
    // a refused edit leaves no step
    assert!(e.edit(|d| d.rename("rotor", "2x")).is_err());
    for _ in 0..3 {
        assert!(e.undo());
    }
    assert!(!e.undo());
    assert_eq!(e.doc(), &start);
    for _ in 0..3 {
        assert!(e.redo());
    }
    assert!(!e.redo());
    assert_eq!(e.doc(), &after);
    // a drag: one step however many moves
    e.checkpoint();
    for _ in 0..10 {
        e.edit_in_place(|d| d.move_by(&["resistor".into()], [1.0, 0.0])).expect("drag");
    }
    assert!(e.undo());
    assert_eq!(e.doc(), &after);
}

#[test]
fn rename_wants_a_unique_modelica_identifier() {
    let mut d = motor();
    for bad in ["2r", "r-1", "", "equation", "time", "resistör"] {
        assert!(d.rename("resistor", bad).is_err(), "{bad}");
    }
    assert!(d.rename("resistor", "inductor").expect_err("taken").to_string().contains("already"));
    d.rename("resistor", "R_a").expect("valid");
    assert!(d.text().contains("connect(R_a.n, inductor.p)"), "{}", d.text());
}

#[test]
fn save_and_open_keep_the_layout_and_annotations_measbot_does_not_draw() {
    let src = include_str!("../modelica/testdata/omedit_motor_step.mo");
    let mut d = Document::open(src).expect("opens");
    assert_eq!(d.class_path(), "MotorStep");
    let src_comp = d.component("stepVoltage").expect("source");
    assert_eq!(src_comp.placement.rotation_deg, -90.0);
    // the ports land where OMEdit's lines start
    assert_eq!(src_comp.port("p").expect("p").position, [-60.0, 20.0]);
    d.move_by(&["inertia".into()], [10.0, 0.0]).expect("moves");
    let text = d.text();
    for kept in [
        "__OpenModelica_simulationFlags",
        "visible = true",
        "uses(Modelica(version = \"4.0.0\"))",
        "i(start = 0, fixed = true)",
    ] {
        assert!(text.contains(kept), "{kept} kept:\n{text}");
    }
    let again = Document::open(&text).expect("reopens");
    assert_eq!(again, d);
    assert_eq!(again.component("inertia").expect("inertia").placement.origin, [90.0, 10.0]);
    let w = again.wires().into_iter().find(|w| w.b == "inertia.flange_a").expect("wire");
    assert_eq!(w.points.last().copied(), Some([80.0, 10.0]), "re-routed to the moved port");
}

#[test]
fn an_unknown_class_or_a_syntax_error_is_refused_with_line_and_column() {
    let e = Document::open("model M\n  Modelica.Electrical.Analog.Basic.Resistr r;\nend M;\n").expect_err("unknown");
    assert_eq!((e.line, e.column), (2, 44));
    assert!(
        e.to_string().contains("unknown class 'Modelica.Electrical.Analog.Basic.Resistr'"),
        "{e}"
    );
    let e = Document::open("model M\n  Modelica.Electrical.Analog.Basic.Resistor r(R = );\nend M;\n").expect_err("syntax");
    assert_eq!(e.line, 2);
    assert!(e.to_string().contains("expected"), "{e}");
}

#[test]
fn the_check_explains_the_labs_conflicts_in_words() {
    // Preparation 5: an ideal current source driving the inductor
    let mut d = motor();
    let before = d.wires().len();
    d.remove(&["stepVoltage".into()]);
    let s = d.add(path("Modelica.Electrical.Analog.Sources.StepCurrent"), [-60.0, 10.0]);
    d.connect(&format!("{s}.p"), "resistor.p").expect("p");
    d.connect(&format!("{s}.n"), "ground.p").expect("n");
    assert_eq!(d.wires().len(), before);
    let c = d.check();
    assert!(!c.is_ok());
    let text: String = c.errors().map(|f| format!("{} {}", f.element, f.text)).collect();
    assert!(text.contains("stepCurrent") && text.contains("inductor"), "{text}");
    // no ground
    let mut d = motor();
    d.remove(&["ground".into()]);
    d.connect("rotationalEMF.n", "stepVoltage.n").expect("closes the loop");
    let c = d.check();
    assert!(c.errors().any(|f| f.text.contains("missing ground")), "{:?}", c.findings);
    // seed 001 ex. 4: two inductors in series share one current — one state, and why
    let mut d = motor();
    d.remove(&["resistor".into()]);
    let l2 = d.add(path("Modelica.Electrical.Analog.Basic.Inductor"), [-30.0, 40.0]);
    d.connect("stepVoltage.p", &format!("{l2}.p")).expect("a");
    d.connect(&format!("{l2}.n"), "inductor.p").expect("b");
    let c = d.check();
    // no resistance: refused or one current state, never two
    let currents = c.states.iter().filter(|s| s.role == StateRole::Current).count();
    assert!(currents <= 1, "{:?}", c.states);
    if let Some(s) = c.states.iter().find(|s| s.role == StateRole::Current) {
        assert!(s.reason.contains("inductor") && s.reason.contains(&l2), "{}", s.reason);
    }
    // an open port is a warning naming it
    let c = motor().check();
    assert!(c.is_ok());
    assert!(
        c.findings
            .iter()
            .any(|f| f.severity == Severity::Warning && f.element == "inertia.flange_b"),
        "{:?}",
        c.findings
    );
}

#[test]
fn a_motor_subsystem_simulates_as_the_flat_model_did() {
    let flat = motor();
    let outputs = vec!["inertia.w".to_string()];
    let check = flat.check();
    let model = check.model.as_ref().expect("flat imports");
    let expect = simulate(model, &outputs, 0.1, 1e-4).expect("flat");
    let mut d = flat.clone();
    let parts: Vec<String> = ["resistor", "inductor", "rotationalEMF"].map(String::from).to_vec();
    let exposed = d.boundary_ports(&parts);
    assert_eq!(exposed, ["resistor.p", "rotationalEMF.n", "rotationalEMF.flange"]);
    let inst = d.make_subsystem(&parts, "DCMotor", &exposed).expect("made");
    assert_eq!(inst, "dCMotor");
    assert_eq!(d.models(), ["Lab.DCMotor", "Lab.Motor"]);
    let sub = d.component(&inst).expect("instance");
    let names: Vec<&str> = sub.ports.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["p", "n", "flange"]);
    let check = d.check();
    assert!(check.is_ok(), "{:?}", check.findings);
    let model = check.model.as_ref().expect("imports");
    let got = simulate(model, &outputs, 0.1, 1e-4).expect("with subsystem");
    let (a, b) = (&expect.simulation.channels[0].values, &got.simulation.channels[0].values);
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12 * x.abs().max(1.0)));
    // the text reopens as the same document, and the subsystem opens for editing
    let mut again = Document::open(&d.text()).expect("reopens");
    assert_eq!(again.class_path(), "Lab.Motor");
    again.open_class("Lab.DCMotor").expect("opens the subsystem");
    assert!(again.component("inductor").is_some());
    assert!(again.component("flange").is_some());
    // and can be placed again, as a reusable component
    let mut d2 = d.clone();
    let second = d2.add_instance("Lab.DCMotor", [0.0, -80.0]).expect("placed");
    assert_eq!(second, "dCMotor1");
}

#[test]
fn a_subsystem_keeps_the_ground_inside_and_gives_each_connector_its_ports_class() {
    // Task 3 as the student did it: everything but the source selected, ground and fixed included
    let mut flat = motor();
    let b = flat.add(path("Modelica.Mechanics.Rotational.Components.Damper"), [120.0, 10.0]);
    let f = flat.add(path("Modelica.Mechanics.Rotational.Components.Fixed"), [160.0, 10.0]);
    flat.connect("inertia.flange_b", &format!("{b}.flange_a")).expect("damper");
    flat.connect(&format!("{b}.flange_b"), &format!("{f}.flange")).expect("fixed");
    let outputs = vec!["inertia.w".to_string()];
    let check = flat.check();
    let expect = simulate(check.model.as_ref().expect("flat imports"), &outputs, 0.1, 1e-4).expect("flat");
    let parts: Vec<String> = ["resistor", "inductor", "rotationalEMF", "ground", "inertia", &b, &f]
        .map(String::from)
        .to_vec();
    let mut d = flat.clone();
    let exposed = d.boundary_ports(&parts);
    assert_eq!(exposed, ["resistor.p", "rotationalEMF.n"], "the ground is no boundary port");
    let mut with_flange = exposed.clone();
    with_flange.extend(["rotationalEMF.flange".to_string(), "inertia.flange_a".to_string()]);
    let inst = d.make_subsystem(&parts, "DCMotor", &with_flange).expect("made");
    let text = d.text();
    for declared in [
        "Modelica.Electrical.Analog.Interfaces.PositivePin p",
        "Modelica.Electrical.Analog.Interfaces.NegativePin n",
        "Modelica.Mechanics.Rotational.Interfaces.Flange_b flange",
        "Modelica.Mechanics.Rotational.Interfaces.Flange_a flange_a",
    ] {
        assert!(text.contains(declared), "{declared}:\n{text}");
    }
    assert!(!text.contains("ground_p"), "{text}");
    assert!(text.contains(&format!("connect(stepVoltage.n, {inst}.n)")), "{text}");
    // the source's node is grounded through the motor, and the motor is the flat model
    let check = d.check();
    assert!(check.is_ok(), "{:?}\n{text}", check.findings);
    let inside = vec![format!("{inst}.inertia.w")];
    let got = simulate(check.model.as_ref().expect("imports"), &inside, 0.1, 1e-4).expect("with subsystem");
    let (a, b) = (&expect.simulation.channels[0].values, &got.simulation.channels[0].values);
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12 * x.abs().max(1.0)));
}

#[test]
fn a_ground_with_no_inside_or_exposed_port_on_its_node_is_kept_outside() {
    // the resistor and the ground selected: the ground is the source's and the EMF's, outside
    let mut d = motor();
    let parts: Vec<String> = ["resistor", "ground"].map(String::from).to_vec();
    let exposed = d.boundary_ports(&parts);
    assert_eq!(exposed, ["resistor.p", "resistor.n"]);
    d.make_subsystem(&parts, "Load", &exposed).expect("made");
    assert!(d.component("ground").is_some(), "{}", d.text());
    let check = d.check();
    assert!(check.is_ok(), "{:?}\n{}", check.findings, d.text());
    // the EMF and the ground with the EMF's n not exposed: the ground stays on both sides
    let mut d = motor();
    let parts: Vec<String> = ["rotationalEMF", "ground", "inertia"].map(String::from).to_vec();
    let mut exposed = d.boundary_ports(&parts);
    assert_eq!(exposed, ["rotationalEMF.p", "rotationalEMF.n"]);
    exposed.retain(|p| p != "rotationalEMF.n");
    let inst = d.make_subsystem(&parts, "Emf", &exposed).expect("made");
    assert!(d.component("ground").is_some(), "{}", d.text());
    assert!(d.text().contains("connect(stepVoltage.n, ground.p)"), "{}", d.text());
    d.open_class(&format!("Lab.{}", "Emf")).expect("inside");
    assert!(d.component("ground").is_some(), "{}", d.text());
    assert!(!inst.is_empty());
}

#[test]
fn a_block_subsystems_connectors_are_real_inputs_and_outputs() {
    let mut d = Document::new("Lab", "Blocks");
    let k = d.add(path("Modelica.Blocks.Sources.Constant"), [-40.0, 0.0]);
    let g = d.add(path("Modelica.Blocks.Math.Gain"), [0.0, 0.0]);
    let i = d.add(path("Modelica.Blocks.Continuous.Integrator"), [40.0, 0.0]);
    d.connect(&format!("{k}.y"), &format!("{g}.u")).expect("u");
    d.connect(&format!("{g}.y"), &format!("{i}.u")).expect("y");
    let parts = vec![g];
    let exposed = d.boundary_ports(&parts);
    d.make_subsystem(&parts, "Amp", &exposed).expect("made");
    let text = d.text();
    assert!(text.contains("Modelica.Blocks.Interfaces.RealInput u"), "{text}");
    assert!(text.contains("Modelica.Blocks.Interfaces.RealOutput y"), "{text}");
}

#[test]
fn a_subsystem_takes_the_model_parameters_its_components_use() {
    let mut d = Document::open(
        "package Lab\n  model Motor\n    parameter Real Rhalf = 0.815;\n    Modelica.Electrical.Analog.Basic.Resistor resistor(R = 2*Rhalf);\n    Modelica.Electrical.Analog.Basic.Ground ground;\n    Modelica.Electrical.Analog.Basic.Inductor inductor(L = 1e-3);\n    Modelica.Electrical.Analog.Sources.ConstantVoltage source(V = 1);\n  equation\n    connect(source.p, resistor.p);\n    connect(resistor.n, inductor.p);\n    connect(inductor.n, ground.p);\n    connect(source.n, ground.p);\n  end Motor;\nend Lab;\n",
    )
    .expect("opens");
    let r = d.component("resistor").expect("resistor");
    assert_eq!(r.params[0].text.as_deref(), Some("2*Rhalf"));
    assert_eq!(r.params[0].value, Ok(1.63));
    let exposed = d.boundary_ports(&["resistor".into()]);
    d.make_subsystem(&["resistor".into()], "Load", &exposed).expect("made");
    let text = d.text();
    assert!(text.contains("Load load(Rhalf = Rhalf)"), "{text}");
    let check = d.check();
    assert!(check.is_ok(), "{:?}", check.findings);
    let m = check.model.expect("imports");
    // i = V/R·(1 − e^(−t·R/L)), leaving the source's p: p.i = −i
    let i = m
        .simulate(&["source.i".into()], crate::modelica::SimSettings::new(0.01, 1e-3))
        .expect("simulates");
    let expect = -1.0 / 1.63 * (1.0 - (-0.005_f64 * 1.63 / 1e-3).exp());
    assert!(
        (i.channels[0].values[5] - expect).abs() < 1e-6 * expect.abs(),
        "{:?}",
        i.channels[0].values
    );
}

#[test]
fn every_scenario_opens_as_a_diagram_that_checks_and_is_laid_out() {
    // the distance measurement is event-driven and not exported (see modelica::import_tests)
    for s in Scenario::ALL.iter().filter(|s| **s != Scenario::RobotDistanceMeasurement) {
        let run = Run::new(*s);
        let d = Document::from_run(&run).unwrap_or_else(|e| panic!("{}: {e}", s.name()));
        let c = d.check();
        assert!(c.is_ok(), "{}: {:?}", s.name(), c.findings);
        let comps = d.components();
        for (i, a) in comps.iter().enumerate() {
            for b in &comps[i + 1..] {
                assert_ne!(a.placement.centre(), b.placement.centre(), "{}: {} on {}", s.name(), a.name, b.name);
            }
        }
        // every line starts and ends on its ports
        for w in d.wires() {
            let ends = [w.points.first(), w.points.last()];
            for (end, r) in ends.iter().zip([&w.a, &w.b]) {
                let (c, p) = r.rsplit_once('.').expect("component.port");
                let port = d.component(c).and_then(|c| c.port(p).map(|p| p.position));
                assert_eq!(end.copied(), port, "{}: {r}", s.name());
            }
        }
    }
}

#[test]
fn a_measbot_class_brings_its_definition_into_the_file() {
    let mut d = Document::new("Lab", "Drive");
    d.add(path("Measbot.TanSpring"), [0.0, 0.0]);
    d.add(path("Measbot.Tachometer"), [20.0, 0.0]);
    let text = d.text();
    assert!(text.contains("model TanSpring") && text.contains("model Tachometer"), "{text}");
    // the tachometer's required gradient took the data-sheet value
    let k = d.component("tachometer").expect("tacho").params[0].value.clone();
    assert!((k.expect("set") - 14.0 / (1000.0 * std::f64::consts::TAU / 60.0)).abs() < 1e-12);
    let again = Document::open(&text).expect("reopens");
    assert_eq!(again.class_path(), "Lab.Drive", "the user's model stays the file's last model");
}

#[test]
fn parameters_take_expressions_of_the_models_parameters_and_refuse_bad_ones() {
    let mut d = motor();
    assert!(d
        .set_param("resistor", "Rx", 1.0)
        .expect_err("unknown")
        .to_string()
        .contains("its parameters: R"));
    assert!(d.set_param("resistor", "R", f64::NAN).is_err());
    assert!(d.set_param_text("resistor", "R", "2*").is_err());
    assert!(d
        .set_param_text("resistor", "R", "2*Rhalf")
        .expect_err("undefined")
        .to_string()
        .contains("Rhalf"));
    d.set_param_text("resistor", "R", "Modelica.Constants.pi/2").expect("constant");
    let v = d.component("resistor").expect("r").params[0].value.clone().expect("value");
    assert!((v - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    d.reset_param("resistor", "R");
    assert_eq!(d.component("resistor").expect("r").params[0].text, None);
    assert!(d.set_experiment(0.0, 1e-3).is_err());
    assert!(d.set_experiment(1.0, 2.0).is_err());
    d.set_experiment(2.0, 1e-3).expect("valid");
    assert_eq!(d.experiment(), (2.0, 1e-3));
}

#[test]
fn a_hand_built_motor_compared_with_the_motor_scenario_matches_by_class() {
    // the motor-voltage-step scenario's model as a reference, a student's motor with other names
    let run = Run::new(Scenario::MotorFreeShaft);
    let reference = Document::from_run(&run).expect("opens");
    let theirs = reference.check().model.expect("imports");
    let mut d = Document::open(&reference.text()).expect("reopens");
    let names: Vec<String> = d.components().iter().map(|c| c.name.clone()).collect();
    for (k, n) in names.iter().enumerate() {
        d.rename(n, &format!("part{k}")).expect("renames");
    }
    let ours = d.check().model.expect("imports");
    let cmp = compare::compare(&ours, &theirs, crate::modelica::SimSettings::new(run.t_end, run.dt)).expect("compares");
    assert!(
        cmp.iter().any(|c| c.theirs.ends_with(".w")),
        "{:?}",
        cmp.iter().map(|c| (&c.ours, &c.theirs)).collect::<Vec<_>>()
    );
    for c in &cmp {
        assert!(
            c.largest_difference <= 1e-12 * c.reference_peak.max(1.0),
            "{} vs {}: {}",
            c.ours,
            c.theirs,
            c.largest_difference
        );
    }
    // and a changed resistance shows up as a difference
    let r = d
        .components()
        .into_iter()
        .find(|c| c.class_name() == "Resistor")
        .expect("a resistor")
        .name;
    d.set_param(&r, "R", 3.0).expect("R");
    let ours = d.check().model.expect("imports");
    let cmp = compare::compare(&ours, &theirs, crate::modelica::SimSettings::new(run.t_end, run.dt)).expect("compares");
    assert!(
        cmp.iter().any(|c| c.largest_difference > 1e-3 * c.reference_peak),
        "a 3 Ω resistor differs"
    );
}

#[test]
fn an_empty_or_a_static_model_checks_without_a_pole() {
    let d = Document::new("Lab", "Empty");
    let c = d.check();
    if let (Some(m), true) = (&c.model, c.is_ok()) {
        let run = simulate(m, &[], 0.1, 1e-3).expect("simulates nothing");
        assert!(run.poles.is_empty());
    }
    // a fixed flange alone: no state
    let mut d = Document::new("Lab", "Static");
    d.add(path("Modelica.Mechanics.Rotational.Components.Fixed"), [0.0, 0.0]);
    let c = d.check();
    assert!(c.states.is_empty());
}

#[test]
fn a_motor_subsystem_tested_alone_has_the_motor_time_constants() {
    // Task 3: the motor block on its own, with a load
    let mut d = motor();
    d.remove(&["inertia".into()]);
    let parts: Vec<String> = ["resistor", "inductor", "rotationalEMF"].map(String::from).to_vec();
    let mut exposed = d.boundary_ports(&parts);
    exposed.push("rotationalEMF.flange".into());
    exposed.dedup();
    d.make_subsystem(&parts, "DCMotor", &exposed).expect("made");
    let bench = d.add_test_bench("Lab.DCMotor").expect("bench");
    assert_eq!(bench, "Lab.DCMotorTest");
    assert_eq!(d.class_path(), "Lab.DCMotorTest");
    assert_eq!(
        d.models(),
        ["Lab.DCMotor", "Lab.DCMotorTest", "Lab.Motor"],
        "the main model stays last"
    );
    let c = d.check();
    assert!(c.is_ok(), "{:?}", c.findings);
    let run = simulate(c.model.as_ref().expect("imports"), &[], 0.1, 1e-4).expect("simulates");
    // the bench's load is the rotor's data-sheet inertia: λ² + (R/L)λ + k²/(L·J) = 0
    let j = crate::params::info_for(crate::params::ParamKey::MotorInertia).value;
    let (a, b) = (R_OHM / L_H, K_NM_PER_A * K_NM_PER_A / (L_H * j));
    let sum: f64 = run.poles.iter().map(|p| if p.im == 0.0 { p.re } else { 2.0 * p.re }).sum();
    let prod: f64 = if run.poles.len() == 2 {
        run.poles[0].re * run.poles[1].re
    } else {
        run.poles[0].re.powi(2) + run.poles[0].im.powi(2)
    };
    assert!((sum + a).abs() < 1e-9 * a, "{sum} vs −{a}");
    assert!((prod - b).abs() < 1e-9 * b, "{prod} vs {b}");
}

#[test]
fn model_parameters_are_set_and_declared_through_the_document() {
    let mut d = motor();
    d.add_model_parameter("Rhalf", 0.5).expect("declared");
    assert!(d.add_model_parameter("Rhalf", 1.0).is_err());
    assert!(d.add_model_parameter("2x", 1.0).is_err());
    d.set_param_text("resistor", "R", "2*Rhalf").expect("uses it");
    assert_eq!(d.component("resistor").expect("r").params[0].value, Ok(1.0));
    d.set_model_parameter("Rhalf", 0.8).expect("set");
    assert_eq!(d.component("resistor").expect("r").params[0].value, Ok(1.6));
    assert!(d.set_model_parameter("nope", 1.0).is_err());
    let again = Document::open(&d.text()).expect("reopens");
    assert_eq!(again.model_parameters(), vec![("Rhalf".to_string(), Ok(0.8))]);
}

#[test]
fn the_robot_opened_as_a_diagram_has_the_scenarios_limit_checks() {
    let run = Run::new(Scenario::RobotCurrentStep);
    let own = crate::analysis::analyse(&run, crate::analysis::AnalysisOptions::default()).expect("analyses");
    let d = Document::from_run(&run).expect("opens");
    let c = d.check();
    let model = c.model.as_ref().expect("imports");
    let got = simulate(model, &["arm.s".into()], run.t_end, run.dt).expect("simulates");
    assert_eq!(got.simulation.channels.len(), 1, "only the requested channel is kept");
    assert_eq!(
        got.limits.len(),
        own.limits.len(),
        "{:?}",
        got.limits.iter().map(|l| &l.1.key).collect::<Vec<_>>()
    );
    for (var, l) in &got.limits {
        let o = own.limits.iter().find(|x| x.key == l.key).unwrap_or_else(|| panic!("{}", l.key));
        assert_eq!(l.exceeded, o.exceeded, "{} on {var}", l.key);
        assert!(
            (l.extreme_value.abs() - o.extreme_value.abs()).abs() <= 1e-6 * o.extreme_value.abs().max(1e-9),
            "{} on {var}: {} vs {}",
            l.key,
            l.extreme_value,
            o.extreme_value
        );
    }
    // a motor alone has the motor's limits only
    let m = motor().check().model.expect("imports");
    let keys: Vec<String> = simulate(&m, &[], 0.2, 1e-4)
        .expect("simulates")
        .limits
        .into_iter()
        .map(|l| l.1.key)
        .collect();
    assert!(
        keys.iter().any(|k| k == "motor.speed") && !keys.iter().any(|k| k == "belt.force" || k == "arm.position"),
        "{keys:?}"
    );
}

#[test]
fn comments_survive_open_edit_and_save() {
    let src = "// a student's motor, Task 3\npackage Lab\n  /* the motor block */\n  model Motor\n    // the winding\n    Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.63); // R_r + R_I\n    Modelica.Electrical.Analog.Basic.Inductor inductor(L = 4.6e-3 /* l_I */);\n    Modelica.Electrical.Analog.Sources.StepVoltage source(V = 10);\n    Modelica.Electrical.Analog.Basic.Ground ground;\n  equation\n    // the loop\n    connect(source.p, resistor.p);\n    connect(resistor.n, inductor.p);\n    connect(inductor.n, ground.p); // closes it\n    connect(source.n, ground.p);\n  end Motor;\nend Lab;\n// end of file\n";
    let mut d = Document::open(src).expect("opens");
    assert!(d.check().is_ok(), "{:?}", d.check().findings);
    d.move_by(&["resistor".into()], [4.0, 0.0]).expect("moves");
    d.set_param("inductor", "L", 5e-3).expect("sets");
    let text = d.text();
    for c in [
        "// a student's motor, Task 3",
        "/* the motor block */",
        "// the winding",
        "// R_r + R_I",
        "/* l_I */",
        "// the loop",
        "// closes it",
        "// end of file",
    ] {
        assert!(text.contains(c), "{c} kept:\n{text}");
    }
    // saved text opens to the same document and prints the same again
    let again = Document::open(&text).expect("reopens");
    assert_eq!(again, d);
    assert_eq!(again.text(), text);
}

#[test]
fn edits_inside_a_subsystem_keep_the_models_that_use_it_right() {
    let mut d = motor();
    let parts: Vec<String> = ["resistor", "inductor", "rotationalEMF"].map(String::from).to_vec();
    let exposed = d.boundary_ports(&parts);
    let inst = d.make_subsystem(&parts, "DCMotor", &exposed).expect("made");
    // a nested modifier written by hand in the parent, then the connector and the resistor renamed inside
    let text = d
        .text()
        .replace(&format!("DCMotor {inst}"), &format!("DCMotor {inst}(resistor(R = 2))"));
    assert!(text.contains("(resistor(R = 2))"), "{text}");
    let mut d = Document::open(&text).expect("reopens");
    assert!(d.check().is_ok(), "{:?}", d.check().findings);
    d.open_class("Lab.DCMotor").expect("inside");
    d.rename("flange", "shaft").expect("connector renamed");
    d.rename("resistor", "Ra").expect("resistor renamed");
    d.open_class("Lab.Motor").expect("back");
    let c = d.check();
    assert!(c.is_ok(), "the parent follows: {:?}\n{}", c.findings, d.text());
    assert!(
        d.text().contains(&format!("connect({inst}.shaft")) || d.text().contains(&format!("{inst}.shaft)")),
        "{}",
        d.text()
    );
    assert!(d.text().contains("Ra(R = 2)"), "{}", d.text());
    // removing a connector inside removes the parent's connections to it
    d.open_class("Lab.DCMotor").expect("inside");
    d.remove(&["shaft".into()]);
    d.open_class("Lab.Motor").expect("back");
    assert!(!d.text().contains(&format!("{inst}.shaft")), "{}", d.text());
}

#[test]
fn a_subsystem_keeps_working_when_the_model_imported_its_classes_and_library_names_are_refused() {
    let mut d = Document::open(
        "package Lab\n  model M\n    import Modelica.Electrical.Analog.Basic.*;\n    Resistor r(R = 1);\n    Inductor l(L = 1e-3);\n    Ground g;\n    Modelica.Electrical.Analog.Sources.ConstantVoltage v(V = 1);\n  equation\n    connect(v.p, r.p);\n    connect(r.n, l.p);\n    connect(l.n, g.p);\n    connect(v.n, g.p);\n  end M;\nend Lab;\n",
    )
    .expect("opens");
    assert!(d.check().is_ok(), "{:?}", d.check().findings);
    let parts = vec!["r".to_string(), "l".to_string()];
    let exposed = d.boundary_ports(&parts);
    d.make_subsystem(&parts, "Coil", &exposed).expect("made");
    let c = d.check();
    assert!(c.is_ok(), "{:?}\n{}", c.findings, d.text());
    assert!(d.text().contains("Modelica.Electrical.Analog.Basic.Resistor r"), "{}", d.text());
    // in package Measbot (a scenario's file) a library class's name would be the library's
    let mut d = Document::from_run(&Run::new(Scenario::MotorFreeShaft)).expect("opens");
    let r = d
        .components()
        .into_iter()
        .find(|c| c.class_name() == "Resistor")
        .expect("resistor")
        .name;
    let exposed = d.boundary_ports(std::slice::from_ref(&r));
    let e = d.make_subsystem(&[r], "PIController", &exposed).expect_err("refused");
    assert!(e.to_string().contains("library class"), "{e}");
}

#[test]
fn placing_one_unplaced_component_does_not_move_the_others() {
    let mut d = Document::open(
        "model M\n  Modelica.Mechanics.Rotational.Components.Inertia a(J = 1);\n  Modelica.Mechanics.Rotational.Components.Inertia b(J = 1);\n  Modelica.Mechanics.Rotational.Components.Inertia c(J = 1);\nend M;\n",
    )
    .expect("opens");
    let before = d.component("c").expect("c").placement;
    d.move_by(&["a".into()], [0.0, -50.0]).expect("moves");
    assert_eq!(d.component("c").expect("c").placement, before);
}

/// Preparation 5 / exercise 5 in the workbench: a file with the student's own component
/// written as equations opens, checks (the equation compiler takes what the importer does not
/// map) and simulates; its pole is the RL branch's −R/L.
#[test]
fn a_students_equation_component_opens_checks_and_simulates_through_the_compiler() {
    let text = include_str!("../compile/testdata/student_rl.mo");
    let doc = Document::open(text).unwrap_or_else(|e| panic!("{e}"));
    let check = doc.check();
    assert!(check.is_ok(), "{:?}", check.findings);
    let compiled = check.compiled.expect("compiled from its equations");
    assert_eq!(compiled.state_names(), vec!["branch.i"]);
    let run = super::simulate_compiled(&compiled, &["branch.i".into()], 0.03, 1e-4).unwrap();
    assert_eq!(run.poles.len(), 1);
    let tau = run.poles[0].time_constant_s().unwrap();
    assert!((tau - 3.39e-3 / 1.15).abs() < 1e-12 * tau, "{tau}");
    // the step readout measures the 63.2 % time after the source's step at 1 ms
    let t63 = run.steps[0].t63_s.unwrap();
    assert!((t63 - tau).abs() < 2e-4, "{t63} vs {tau}");
    // a mistake in an equation is named with its line
    let bad = text.replace("v = R*i + L*der(i);", "v = R*i + L*der(i) + Rx;");
    let check = Document::open(&bad).unwrap().check();
    let e = check.findings.iter().find(|f| f.severity == Severity::Error).expect("an error");
    assert!(e.text.contains("'Rx'") && e.text.contains("line 7"), "{e:?}");
}

/// The student's equation-written component opened as a subsystem and put on a test bench:
/// no panic, its ports (inherited from OnePort) are its connectors.
#[test]
fn an_equation_subsystem_opens_and_gets_a_test_bench() {
    let text = include_str!("../compile/testdata/student_rl.mo");
    let doc = Document::open(text).unwrap();
    let branch = doc.component("branch").expect("branch drawn");
    let ports: Vec<&str> = branch.ports.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(ports, vec!["p", "n"], "the ports inherited from OnePort");
    // the parameters of the student's class carry their SI types' units
    let units: Vec<(String, String)> = branch.params.iter().map(|p| (p.name.clone(), p.unit.clone())).collect();
    assert!(
        units.contains(&("R".into(), "Ohm".into())) && units.contains(&("L".into(), "H".into())),
        "{units:?}"
    );
    assert_eq!(doc.wires().len(), 3, "every connection is drawn");
    let mut sub = doc.clone();
    sub.open_class("Lab.RL").unwrap();
    // the component alone (its pins open, their potentials free) is refused in words, not
    // differentiated without end
    let alone = sub.check();
    assert!(!alone.is_ok());
    assert!(
        alone
            .errors()
            .any(|f| f.text.contains("structurally singular") || f.text.contains("nothing determines")),
        "{:?}",
        alone.findings
    );
    let mut bench = doc.clone();
    let name = bench.add_test_bench("Lab.RL").unwrap();
    let check = bench.check();
    assert!(check.is_ok(), "{name}: {:?}", check.findings);
}

/// A source's output sampled at its step time already has the step: the readout starts from
/// the sample before it (it was "no step response" for a voltage that jumps 0 → 2 V).
#[test]
fn a_step_sampled_at_its_own_time_reads_from_the_value_before_it() {
    let times = [0.0, 0.0005, 0.001, 0.0015, 0.002];
    let values = [0.0, 0.0, 2.0, 2.0, 2.0];
    let r = super::StepReadout::measure("source.v", "V", &times, &values, 0.001);
    assert_eq!((r.initial, r.final_value), (0.0, 2.0));
    assert!(r.t63_s.is_some_and(|t| t <= 1e-12), "{:?}", r.t63_s);
}

/// Seed 000 §1.3, "copy the block and save it under a new name. You can then edit the copy":
/// every library component of the held-rotor motor duplicated as the student's class runs as
/// the library's did (the copies compiled from their equations); the copy's equation edited in
/// the text changes the model (L doubled in the equation: τe = 2·L/R), the library's inductor
/// stays as it was.
#[test]
fn duplicated_as_my_class_every_component_runs_the_same_until_its_equations_are_edited() {
    let mut d = motor();
    d.add(path("Modelica.Mechanics.Rotational.Components.Fixed"), [100.0, 10.0]);
    d.connect("inertia.flange_b", "fixed.flange").expect("connects");
    let tau_of = |d: &Document| {
        let check = d.check();
        assert!(check.is_ok(), "{:?}", check.findings);
        let run = match (&check.model, &check.compiled) {
            (Some(m), _) => simulate(m, &["inductor.i".into()], 0.05, 1e-5).expect("simulates"),
            (None, Some(c)) => super::simulate_compiled(c, &["inductor.i".into()], 0.05, 1e-5).expect("simulates"),
            (None, None) => panic!("neither imported nor compiled: {:?}", check.findings),
        };
        assert_eq!(run.poles.len(), 1, "{:?}", run.poles);
        (
            run.poles[0].time_constant_s().expect("real"),
            run.simulation.channels[0].values.clone(),
        )
    };
    let (tau, current) = tau_of(&d);
    let names: Vec<String> = d.components().into_iter().map(|c| c.name).collect();
    let mut copies = Vec::new();
    for n in &names {
        copies.push(d.duplicate_as_class(n).unwrap_or_else(|e| panic!("{n}: {e}")));
    }
    assert!(copies.contains(&"Lab.MyInductor".to_string()), "{copies:?}");
    assert!(d.duplicate_as_class("inductor").is_err(), "a copy is not copied again");
    let check = d.check();
    assert!(
        check.model.is_none() && check.compiled.is_some(),
        "the student's classes go to the compiler"
    );
    let (tau_copied, current_copied) = tau_of(&d);
    assert!((tau_copied - tau).abs() < 1e-12 * tau, "{tau_copied} vs {tau}");
    let worst = current.iter().zip(&current_copied).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-9 * 10.0 / R_OHM, "{worst}");
    // the student edits the copy's equation in the text: the model follows
    let text = d.text();
    assert!(text.contains("model MyInductor") && text.contains("L*der(i) = v;"), "{text}");
    let edited = Document::open(&text.replacen("L*der(i) = v;", "2*L*der(i) = v;", 1)).expect("opens");
    let (tau_edited, _) = tau_of(&edited);
    assert!((tau_edited - 2.0 * L_H / R_OHM).abs() < 1e-12 * tau_edited, "{tau_edited}");
}

/// Seed 001 S1 Prep. 5 / ex. 5 on the student's path: the starter gives the coil class with its
/// parameters and units but no equations — the check names what is missing; the student writes
/// Φ = k₁·atan(k₂·i) and dΦ/dt = k₃·v, and their coil in the motor runs as measbot's
/// `Measbot.SaturatingInductor` beside it (same circuit, same run) to 1e-9 of the current's range.
#[test]
fn the_students_nonlinear_inductor_written_in_the_starter_runs_as_measbots() {
    use super::starters::{measbots, open_step, step_of, BuildStep, EX5_MODEL};
    let p = crate::params::Parameters::default();
    let d = open_step(BuildStep::Ex5NonlinearInductor, None, &p).expect("the starter");
    assert_eq!(d.class_path(), format!("RobotLab.{EX5_MODEL}"));
    assert_eq!(step_of(&d), Some(BuildStep::Ex5NonlinearInductor));
    let text = d.text();
    assert!(text.contains("extends Modelica.Electrical.Analog.Interfaces.OnePort;"), "{text}");
    assert!(text.contains("parameter Real k2(unit = \"1/A\") = 1"), "{text}");
    let coil = &text[text.find("model NonlinearInductor").expect("the class")..text.find("end NonlinearInductor;").expect("its end")];
    assert!(
        !coil.contains("Phi = k1") && !coil.contains("der(Phi)"),
        "the equations are the student's: {coil}"
    );
    let check = d.check();
    let e = check
        .findings
        .iter()
        .find(|f| f.severity == Severity::Error)
        .expect("the empty coil is refused");
    assert!(e.text.contains("Phi") && e.text.contains("myCoil"), "{e:?}");
    // the student writes the two equations
    let written = text.replacen(
        "  // write the coil's two equations here",
        "  Phi = k1*atan(k2*i);\n  der(Phi) = k3*v;\n  // write the coil's two equations here",
        1,
    );
    let mut d = Document::open(&written).expect("opens");
    d.open_class(&format!("RobotLab.{EX5_MODEL}")).expect("the motor");
    let check = d.check();
    assert!(check.is_ok(), "{:?}", check.findings);
    let compiled = check.compiled.as_ref().expect("compiled from the student's equations");
    let run = super::simulate_compiled(compiled, &["myCoil.i".into(), "measbotCoil.i".into()], 0.1, 1e-4).expect("runs");
    let (mine, measbots_i) = (&run.simulation.channels[0].values, &run.simulation.channels[1].values);
    let range = measbots_i.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(range > 1.0, "the step drives amperes: {range}");
    let worst = mine.iter().zip(measbots_i).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst <= 1e-9 * range, "{worst} of {range}");
    // a second opening keeps the student's coil as written
    let again = open_step(BuildStep::Ex5NonlinearInductor, Some(&d), &p).expect("again");
    assert!(again.text().contains("Phi = k1*atan(k2*i);"));
    // measbot's answer has the equations and runs
    let answer = measbots(BuildStep::Ex5NonlinearInductor, &p).expect("measbot's");
    assert!(answer.check().is_ok(), "{:?}", answer.check().findings);
}
