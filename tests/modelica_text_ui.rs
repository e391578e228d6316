//! The workbench's Modelica text view driven as a student uses it: switch to "Text view", write a
//! component as equations (Preparation 5: `extends OnePort`, `v = R*i + L*der(i)`), see it
//! simulate; a typo is named with its line on the message line, which never moves the editor;
//! the diagram and the text are one model (Undo takes the whole editing session back).

use egui_kittest::kittest::{NodeT, Queryable};
use egui_kittest::Harness;
use measbot::state::AppState;

mod support;

/// The student's RL branch written as equations, in a circuit.
const STUDENT_FILE: &str = include_str!("../crates/measbot-sim/src/compile/testdata/student_rl.mo");

fn harness() -> Harness<'static, AppState> {
    let mut h = support::workbench::open(1440.0, 900.0);
    h.get_by_label("Text view").click();
    h.run();
    h
}

/// Replaces the whole text (select all, then type — as a paste does).
fn replace_text(h: &mut Harness<'static, AppState>, text: &str) {
    h.get_by_label("Modelica text").focus();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run();
    h.event(egui::Event::Paste(text.to_string()));
    h.run();
}

#[test]
fn a_component_written_as_equations_simulates_from_the_text_view() {
    let mut h = harness();
    // the text view shows the document's file
    let shown = h.state().workbench.text();
    assert!(shown.contains("model"), "{shown}");
    replace_text(&mut h, STUDENT_FILE);
    let wb = &h.state().workbench;
    assert_eq!(wb.doc().class_path(), "Lab.Circuit");
    assert!(wb.problem.is_none(), "{:?}", wb.problem);
    let compiled = wb.check.compiled.as_ref().expect("compiled from its equations");
    assert_eq!(compiled.state_names(), vec!["branch.i"]);
    // the run: the current settles at V/R after the step; the pole is −R/L
    let run = wb.run.as_ref().expect("a run");
    let i = &run
        .simulation
        .channels
        .iter()
        .find(|c| c.name == "branch.i")
        .expect("branch.i plotted")
        .values;
    assert!((i.last().unwrap() - 2.0 / 1.15).abs() < 1e-3 * 2.0 / 1.15, "{:?}", i.last());
    let tau = run.poles[0].time_constant_s().unwrap();
    assert!((tau - 3.39e-3 / 1.15).abs() < 1e-9);
    h.get_by_label("✔ the text is the model: every edit re-simulates");
    // Check model says what the compiler chose
    assert!(h.query_by_label_contains("compiled from its equations: 1 state").is_some());
}

#[test]
fn a_typo_is_named_with_its_line_keeps_the_last_model_and_moves_nothing() {
    let mut h = harness();
    replace_text(&mut h, STUDENT_FILE);
    let editor_before = h.get_by_label("Modelica text").rect();
    let good_revision = h.state().workbench.revision;
    // a missing semicolon: a syntax error with its line, the last good model stays simulated
    replace_text(&mut h, &STUDENT_FILE.replace("v = R*i + L*der(i);", "v = R*i + L*der(i)"));
    let message = h.query_by_label_contains("✖ line").expect("the message line names the error");
    let node = message.accesskit_node();
    let text = node.label().or_else(|| node.value()).unwrap_or_default();
    assert!(text.contains("line 8"), "{text}");
    support::snapshot::save(&mut h, "text_view_syntax_error");
    assert_eq!(h.state().workbench.revision, good_revision, "the model was kept");
    assert!(h.state().workbench.run.is_some());
    assert_eq!(
        h.get_by_label("Modelica text").rect(),
        editor_before,
        "the message moved the editor"
    );
    // an unknown name in an equation parses but does not compile: named with its line
    replace_text(&mut h, &STUDENT_FILE.replace("v = R*i + L*der(i);", "v = Rx*i + L*der(i);"));
    let problem = h.state().workbench.problem.clone().expect("a problem");
    assert!(problem.contains("'Rx'") && problem.contains("line 7"), "{problem}");
}

#[test]
fn the_diagram_and_the_text_are_one_model_and_undo_takes_the_editing_session_back() {
    let mut h = harness();
    let before = h.state().workbench.text();
    replace_text(&mut h, STUDENT_FILE);
    // a second edit in the same session
    replace_text(&mut h, &STUDENT_FILE.replace("V = 2", "V = 3"));
    assert!(h.state().workbench.text().contains("V = 3"));
    // leave the editor, then undo: the model before the session
    h.get_by_label("Diagram view").click();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().workbench.text(), before);
    // back in Text, the editor shows the restored model
    h.get_by_label("Text view").click();
    h.run();
    let shown = h.state().workbench.text();
    assert_eq!(shown, before);
}

/// An RL circuit of library classes.
const LIBRARY_RL: &str = "package Lab
  model Circuit
    Modelica.Electrical.Analog.Sources.StepVoltage source(V = 2, startTime = 1e-3);
    Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.15);
    Modelica.Electrical.Analog.Basic.Inductor inductor(L = 3.39e-3);
    Modelica.Electrical.Analog.Basic.Ground ground;
  equation
    connect(source.p, resistor.p);
    connect(resistor.n, inductor.p);
    connect(inductor.n, source.n);
    connect(source.n, ground.p);
    annotation(experiment(StopTime = 0.03, Interval = 1e-4));
  end Circuit;
end Lab;
";

fn tau_s(h: &Harness<'static, AppState>) -> f64 {
    let wb = &h.state().workbench;
    assert!(wb.problem.is_none(), "{:?}", wb.problem);
    let run = wb.run.as_ref().expect("a run");
    assert_eq!(run.poles.len(), 1);
    run.poles[0].time_constant_s().expect("a real pole")
}

/// Seed 000 §1.3 in the workbench: "Open class" shows the inductor's MSL source; "Duplicate as
/// my class" puts `MyInductor` in the student's package, the component uses it, the Text view
/// opens and the model runs as before; the student doubles L in the copy's equation and the
/// time constant follows (L/R → 2·L/R).
#[test]
fn open_class_and_duplicate_as_my_class_then_an_edited_equation_changes_the_run() {
    let mut h = harness();
    replace_text(&mut h, LIBRARY_RL);
    let tau = tau_s(&h);
    assert!((tau - 3.39e-3 / 1.15).abs() < 1e-9, "{tau}");
    h.get_by_label("Diagram view").click();
    h.run();
    h.get_by_label("inductor").click();
    h.run();
    h.get_by_label("Open class").click();
    h.run();
    let source = h.get_by_label("class source");
    let text = source.value().unwrap_or_default();
    assert!(text.contains("model Inductor") && text.contains("L*der(i) = v;"), "{text}");
    support::snapshot::save(&mut h, "open_class_inductor");
    // the window's own button (the inspector has one too)
    h.get_all_by_label("Duplicate as my class")
        .last()
        .expect("the window's button")
        .click();
    h.run();
    assert!(h.query_by_label("class source").is_none(), "the window closes");
    let wb = &h.state().workbench;
    assert!(wb.show_text, "the copy is shown in the Text view");
    let text = wb.text();
    assert!(
        text.contains("model MyInductor") && text.contains("MyInductor inductor(L = 3.39e-3)"),
        "{text}"
    );
    assert!(
        wb.messages
            .iter()
            .any(|m| m.starts_with("Lab.MyInductor: your copy of Modelica.Electrical.Analog.Basic.Inductor")),
        "{:?}",
        wb.messages
    );
    assert!((tau_s(&h) - tau).abs() < 1e-12, "the copy runs as the library class");
    // the student edits the copy's equation: live
    replace_text(&mut h, &text.replacen("L*der(i) = v;", "2*L*der(i) = v;", 1));
    let doubled = tau_s(&h);
    assert!((doubled - 2.0 * 3.39e-3 / 1.15).abs() < 1e-9, "{doubled}");
}
