//! What a reload brings back besides the workbench's versions (egui_kittest over AccessKit, the
//! whole app on a shared storage, a reload being a new app on it): the student's own bond-graph
//! drawing, the Lab guide's step beside the Scenarios as it was left (hidden), the phone's picked
//! plot and slider, and the student's build package while measbot's finished model is shown.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::MeasbotApp;
use measbot_sim::params::{catalogue, ParamKey};

mod support;
use support::lab::{add_students_resistor, click, press, resistance_in};
use support::storage::{load, load_at, Storage};

/// Keeps everything now (as the app does once the edits rest) and drops the app: the page is
/// closed.
fn close(mut h: Harness<'static, MeasbotApp>) {
    h.state_mut().flush_autosave();
}

#[test]
fn a_reload_brings_back_the_students_bond_graph() {
    let storage = Storage::default();
    let mut h = load(&storage, "scenario=motor-free-shaft");
    // the student's drawing: a source and an inertia from the palette
    for label in ["Bond graph", "Draw your own bond graph", "+Se", "+I"] {
        click(&mut h, label);
    }
    assert_eq!(h.state().state.borrow().bond_graph_editor.graph.nodes.len(), 2);
    close(h);

    let mut h = load(&storage, "scenario=motor-free-shaft");
    let notices = h.state().state.borrow().notices.clone();
    assert!(notices.is_empty(), "{notices:?}");
    // the drawing is there when the editor opens
    for label in ["Bond graph", "Draw your own bond graph"] {
        click(&mut h, label);
    }
    for node in ["Se 'Se₁'", "I 'I₁'"] {
        assert!(
            h.query_by_role_and_label(egui::accesskit::Role::Button, node).is_some(),
            "{node} is drawn again"
        );
    }
}

#[test]
fn a_reload_keeps_the_guides_step_hidden_as_it_was_left() {
    let storage = Storage::default();
    let mut h = load(&storage, "scenario=motor-free-shaft");
    // Task 12's step set up from the Lab, then its docked guide hidden
    let guide = measbot_sim::lab::Guide::new().expect("the guide builds");
    let task12 = guide.step("task12").expect("task 12");
    click(&mut h, "Lab");
    press(&mut h, &format!("{} — {}", task12.number, task12.title));
    press(&mut h, &task12.setup.label());
    assert!(
        h.query_by_label(task12.question).is_some(),
        "the guide shows Task 12 beside the Scenarios"
    );
    click(&mut h, "hide the guide's step");
    assert!(h.query_by_label(task12.question).is_none());
    close(h);

    let mut h = load(&storage, "scenario=motor-free-shaft");
    // the guide is still hidden, and "show" brings Task 12's step back
    assert!(h.query_by_label(task12.question).is_none(), "the guide stays hidden");
    click(&mut h, "Lab guide: show");
    assert!(h.query_by_label(task12.question).is_some(), "Task 12's step is the guide's");
}

#[test]
fn a_reload_keeps_the_phones_plot_and_slider_picks() {
    let storage = Storage::default();
    let phone = egui::vec2(390.0, 844.0);
    let mut h = load_at(&storage, "scenario=robot-current-step", phone);
    assert!(h.query_by_label("plot arm.position").is_some(), "the first plot by default");
    click(&mut h, "Plot");
    press(&mut h, "motor.current");
    let info = catalogue()
        .iter()
        .zip(ParamKey::ALL)
        .find(|(_, k)| **k == ParamKey::BeltStiffness)
        .map(|(i, _)| i)
        .expect("in the catalogue");
    click(&mut h, "Slider");
    press(&mut h, &format!("{}  {}", info.symbol, info.key));
    let picked = |h: &Harness<'static, MeasbotApp>| {
        (
            h.query_by_label("plot motor.current").is_some() && h.query_by_label("plot arm.position").is_none(),
            h.query_by_label("belt.stiffness slider").is_some() && h.query_by_label("arm.spring_stiffness slider").is_none(),
        )
    };
    assert_eq!(picked(&h), (true, true), "the picks are shown");
    close(h);

    let h = load_at(&storage, "scenario=robot-current-step", phone);
    assert_eq!(picked(&h), (true, true), "the picked plot and slider after the reload");
}

#[test]
fn a_reload_while_measbots_model_is_shown_keeps_the_students_package_for_the_next_step() {
    let storage = Storage::default();
    let mut h = load(&storage, "mode=lab");
    // the plan (Preparation 9), then Task 3: the student's motor gets a resistor of their own
    press(&mut h, "Preparation 9 · 001 S2 Prep. 3 — Plan the whole robot");
    press(&mut h, "Open the plan of your robot in the workbench");
    click(&mut h, "Lab");
    press(&mut h, "Task 3 · 001 S1 Ex. 6 — A reusable motor");
    press(&mut h, "Open your motor to make it a subsystem");
    add_students_resistor(&mut h.state_mut().state.borrow_mut().workbench);
    h.run();
    // measbot's answer goes over it: the student's package is kept aside
    click(&mut h, "Lab");
    press(&mut h, "Task 4 — The motor on a current source");
    press(&mut h, "measbot's answer: Task 4");
    press(&mut h, "show it");
    assert!(h.state().state.borrow().workbench.doc().class_path().starts_with("MeasbotLab."));
    close(h);

    let mut h = load(&storage, "mode=lab");
    let shown = h.state().state.borrow().workbench.doc().class_path().to_string();
    assert!(shown.starts_with("MeasbotLab."), "measbot's model is the newest version: {shown}");
    // the next step's button opens the student's package, with their resistor
    press(&mut h, "Task 5 — The belt transmission");
    press(&mut h, "Build your belt transmission");
    let doc = h.state().state.borrow().workbench.doc().clone();
    assert_eq!(doc.class_path(), "RobotLab.Belt");
    assert_eq!(resistance_in(&doc, "RobotLab.Motor"), Some(2.5), "the student's motor is kept");
}
