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
