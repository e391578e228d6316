//! The model workbench driven through its UI as a student uses it (egui_kittest over
//! AccessKit): drag components from the palette onto the canvas, connect them by dragging from
//! port to port, type values, and read the time constants; a cross-domain connection refused;
//! undo and redo by keyboard.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::AppState;

mod support;
use measbot_sim::scenario::Scenario;
use support::pointer::{centre_of, drag, type_into};
use support::storage::{load, Storage};

fn harness() -> Harness<'static, AppState> {
    support::workbench::open(1440.0, 900.0)
}

/// Drags palette entry `class` onto the canvas at `at` (a fraction of the canvas).
fn place(h: &mut Harness<'static, AppState>, class: &str, at: (f32, f32)) {
    let canvas = h.get_by_label("diagram canvas").rect();
    let to = egui::pos2(canvas.left() + canvas.width() * at.0, canvas.top() + canvas.height() * at.1);
    let from = centre_of(h, class);
    drag(h, from, to);
}

fn connect(h: &mut Harness<'static, AppState>, a: &str, b: &str) {
    let (pa, pb) = (centre_of(h, a), centre_of(h, b));
    drag(h, pa, pb);
}

fn select(h: &mut Harness<'static, AppState>, component: &str) {
    h.get_by_label(component).click();
    h.run();
}

const R_OHM: f64 = 1.15;
const L_H: f64 = 3.0e-3;

/// The lab's motor with the rotor held (Task 1's locked-rotor test), built by hand.
fn build_locked_motor(h: &mut Harness<'static, AppState>) {
    // widely spaced, so that no port lands on another component
    place(h, "Modelica.Electrical.Analog.Sources.StepVoltage", (0.12, 0.35));
    place(h, "Modelica.Electrical.Analog.Basic.Resistor", (0.30, 0.2));
    place(h, "Modelica.Electrical.Analog.Basic.Inductor", (0.48, 0.2));
    place(h, "Modelica.Electrical.Analog.Basic.RotationalEMF", (0.62, 0.45));
    place(h, "Modelica.Electrical.Analog.Basic.Ground", (0.30, 0.8));
    place(h, "Modelica.Mechanics.Rotational.Components.Inertia", (0.78, 0.45));
    place(h, "Modelica.Mechanics.Rotational.Components.Fixed", (0.92, 0.65));
    let names = h
        .state()
        .workbench
        .doc()
        .components()
        .iter()
        .map(|c| c.name.clone())
        .collect::<Vec<_>>();
    assert_eq!(
        names,
        ["stepVoltage", "resistor", "inductor", "rotationalEMF", "ground", "inertia", "fixed"]
    );
    for (a, b) in [
        ("stepVoltage.p", "resistor.p"),
        ("resistor.n", "inductor.p"),
        ("inductor.n", "rotationalEMF.p"),
        ("rotationalEMF.n", "ground.p"),
        ("stepVoltage.n", "ground.p"),
        ("rotationalEMF.flange", "inertia.flange_a"),
        ("inertia.flange_b", "fixed.flange"),
    ] {
        connect(h, a, b);
        let wires = h.state().workbench.doc().wires();
        assert!(
            wires.iter().any(|w| w.a == a && w.b == b),
            "{a} → {b}: {:?} ({:?})",
            wires.iter().map(|w| (&w.a, &w.b)).collect::<Vec<_>>(),
            h.state().workbench.messages
        );
    }
    select(h, "resistor");
    type_into(h, "resistor.R", &R_OHM.to_string());
    select(h, "inductor");
    type_into(h, "inductor.L", "3e-3");
}

#[test]
fn a_motor_built_by_dragging_has_tau_e_equal_to_l_over_r() {
    let mut h = harness();
    build_locked_motor(&mut h);
    let wb = &h.state().workbench;
    assert!(wb.check.is_ok(), "{:?}", wb.check.findings);
    let run = wb.run.as_ref().expect("simulated");
    assert!(!wb.stale);
    let taus: Vec<f64> = run.poles.iter().filter_map(|p| p.time_constant_s()).collect();
    assert_eq!(taus.len(), 1, "one electrical state with the rotor held: {:?}", run.poles);
    assert!(
        (taus[0] - L_H / R_OHM).abs() < 1e-12 * taus[0],
        "τe = {} s, L/R = {} s",
        taus[0],
        L_H / R_OHM
    );
    // the pole is on screen, in ms, as what it is
    let shown = format!(
        "1/|pole| = {} ms (not the lab's τ)",
        measbot_sim::params::fmt_num(L_H / R_OHM * 1e3)
    );
    assert!(h.query_by_label_contains(&shown).is_some(), "{shown} shown");
    // and the saved file is Modelica that opens as the same model
    let text = h.state().workbench.text();
    assert!(
        text.contains("Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.15)"),
        "{text}"
    );
    assert!(text.contains("connect(resistor.n, inductor.p)"), "{text}");
    let again = measbot_sim::workbench::Document::open(&text).expect("reopens");
    assert_eq!(&again, h.state().workbench.doc());
}

#[test]
fn a_connection_across_domains_is_refused_naming_both_ports() {
    let mut h = harness();
    place(&mut h, "Modelica.Electrical.Analog.Basic.Resistor", (0.3, 0.3));
    place(&mut h, "Modelica.Mechanics.Rotational.Components.Inertia", (0.7, 0.6));
    connect(&mut h, "resistor.n", "inertia.flange_a");
    let wb = &h.state().workbench;
    assert!(wb.doc().wires().is_empty());
    let msg = wb.messages.last().expect("a message");
    assert!(
        msg.contains("resistor.n") && msg.contains("inertia.flange_a") && msg.contains("electrical pin"),
        "{msg}"
    );
    // the message is on screen
    assert!(h.query_by_label_contains("only ports of the same domain connect").is_some());
}

#[test]
fn undo_and_redo_by_keyboard_round_trip() {
    let mut h = harness();
    place(&mut h, "Modelica.Electrical.Analog.Basic.Resistor", (0.3, 0.3));
    place(&mut h, "Modelica.Electrical.Analog.Basic.Inductor", (0.6, 0.3));
    connect(&mut h, "resistor.n", "inductor.p");
    let built = h.state().workbench.doc().clone();
    assert_eq!(built.wires().len(), 1);
    // move a component by dragging its body: one undo step
    let r = centre_of(&h, "inductor");
    drag(&mut h, r, r + egui::vec2(0.0, 60.0));
    let moved = h.state().workbench.doc().clone();
    assert_ne!(moved, built);
    assert!(moved.component("inductor").unwrap().placement.origin[1] < built.component("inductor").unwrap().placement.origin[1]);
    // the line followed the port
    let w = &moved.wires()[0];
    assert_eq!(
        w.points.last().copied(),
        moved.component("inductor").unwrap().port("p").map(|p| p.position)
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().workbench.doc(), &built);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert!(h.state().workbench.doc().wires().is_empty(), "the connection undone");
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.run();
    assert_eq!(h.state().workbench.doc(), &built);
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.run();
    assert_eq!(h.state().workbench.doc(), &moved);
    // Delete removes the selection, Ctrl+D duplicates it
    select(&mut h, "resistor");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::D);
    h.run();
    assert!(h.state().workbench.doc().component("resistor1").is_some());
    h.key_press(egui::Key::Delete);
    h.run();
    assert!(h.state().workbench.doc().component("resistor1").is_none());
}

#[test]
fn a_scenario_opens_as_a_diagram_and_compares_with_itself() {
    let mut h = harness();
    h.state_mut().workbench.open_scenario(Scenario::MotorFreeShaft).expect("opens");
    h.run();
    let wb = &h.state().workbench;
    assert!(wb.check.is_ok(), "{:?}", wb.check.findings);
    assert!(!wb.comparison.is_empty());
    for c in &wb.comparison {
        assert!(
            c.largest_difference <= 1e-12 * c.reference_peak.max(1.0),
            "{}: {}",
            c.ours,
            c.largest_difference
        );
    }
    // a parameter changed through the UI shows up as a difference
    let r = wb
        .doc()
        .components()
        .into_iter()
        .find(|c| c.class_name() == "Resistor")
        .expect("resistor")
        .name;
    select(&mut h, &r);
    type_into(&mut h, &format!("{r}.R"), "3");
    let wb = &h.state().workbench;
    assert!(
        wb.comparison.iter().any(|c| c.largest_difference > 1e-3 * c.reference_peak),
        "3 Ω differs"
    );
}

#[test]
fn a_model_with_a_problem_keeps_its_last_good_result_marked_stale() {
    let mut h = harness();
    h.state_mut().workbench.open_scenario(Scenario::MotorFreeShaft).expect("opens");
    h.run();
    let good = h.state().workbench.run.as_ref().expect("simulated").simulation.channels[0]
        .values
        .clone();
    let ground = h
        .state()
        .workbench
        .doc()
        .components()
        .into_iter()
        .find(|c| c.class_name() == "Ground")
        .expect("ground")
        .name;
    select(&mut h, &ground);
    h.key_press(egui::Key::Delete);
    h.run();
    let wb = &h.state().workbench;
    assert!(!wb.check.is_ok());
    assert!(wb.stale);
    assert_eq!(wb.run.as_ref().expect("kept").simulation.channels[0].values, good);
    assert!(h.query_all_by_label_contains("stale").next().is_some());
    assert!(h.query_all_by_label_contains("ground").next().is_some());
}

#[test]
fn a_link_carries_a_small_model_and_a_bad_one_is_named() {
    let mut st = AppState::new(Scenario::MotorFreeShaft);
    st.workbench.open_scenario(Scenario::MotorFreeShaft).expect("opens");
    st.workbench
        .edit(measbot::workbench::Change::Model, |d| d.rename("motor_R", "Ra"))
        .expect("renames");
    let link = st.workbench_link().expect("small enough");
    let fragment = link.split_once('#').expect("a fragment").1;
    let restored = AppState::from_fragment(fragment);
    assert_eq!(restored.mode, measbot::state::Mode::Workbench);
    assert_eq!(restored.workbench.doc(), st.workbench.doc());
    assert!(restored.notices.is_empty(), "{:?}", restored.notices);
    // such a link wins over the autosave at start-up (web and desktop ask this)
    assert!(measbot::state::fragment_has_model(fragment));
    assert!(!measbot::state::fragment_has_model("#scenario=robot-current-step&mode=workbench"));
    // a link whose model does not open says so and keeps an empty workbench
    let bad = AppState::from_fragment("mode=workbench&model=model%20M%0A%20%20Foo.Bar%20x%3B%0Aend%20M%3B");
    assert!(
        bad.notices
            .iter()
            .any(|n| n.contains("model") && n.contains("Foo.Bar") && n.contains("line 2")),
        "{:?}",
        bad.notices
    );
}

#[test]
fn a_freshly_opened_model_has_nothing_to_undo_and_a_click_on_the_canvas_adds_no_step() {
    let doc = measbot_sim::workbench::Document::from_run(&measbot_sim::scenario::Run::new(Scenario::RobotCurrentStep)).expect("opens");
    let mut st = AppState::new(Scenario::RobotCurrentStep);
    st.workbench = measbot::workbench::WorkbenchState::new(doc);
    st.mode = measbot::state::Mode::Workbench;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), st);
    h.run();
    assert!(!h.state().workbench.editor.can_undo());
    // a click on a component selects it; no undo step
    h.get_by_label("arm").click();
    h.run();
    assert!(h.state().workbench.selection.contains("arm"));
    assert!(!h.state().workbench.editor.can_undo(), "a click is not an edit");
}

#[test]
fn a_subsystem_made_through_the_ui_is_tested_alone_with_a_load() {
    let mut h = harness();
    h.state_mut().workbench.open_scenario(Scenario::MotorFreeShaft).expect("opens");
    h.run();
    // the motor's electrical parts: its resistor, inductor and EMF
    let parts: Vec<String> = h
        .state()
        .workbench
        .doc()
        .components()
        .into_iter()
        .filter(|c| matches!(c.class_name(), "Resistor" | "Inductor" | "RotationalEMF"))
        .map(|c| c.name)
        .collect();
    assert_eq!(parts.len(), 3, "{parts:?}");
    select(&mut h, &parts[0]);
    for p in &parts[1..] {
        h.get_by_label(p).click_modifiers(egui::Modifiers::SHIFT);
        h.run();
    }
    assert_eq!(h.state().workbench.selection.len(), parts.len());
    h.get_all_by_label("Make subsystem…").next().expect("button").click();
    h.run();
    type_into(&mut h, "subsystem name", "Motor");
    h.get_by_label("Create subsystem").click();
    h.run();
    let wb = &h.state().workbench;
    assert!(wb.subsystem_dialog.is_none(), "{:?}", wb.messages);
    assert!(wb.doc().models().iter().any(|m| m.ends_with(".Motor")), "{:?}", wb.doc().models());
    assert!(wb.check.is_ok(), "{:?}", wb.check.findings);
    let inst = wb.selection.iter().next().expect("the instance is selected").clone();
    h.get_by_label("Test alone with a load").click();
    h.run();
    let wb = &h.state().workbench;
    assert!(
        wb.doc().class_path().ends_with(".MotorTest"),
        "{} {:?}",
        wb.doc().class_path(),
        wb.messages
    );
    assert!(wb.check.is_ok(), "{:?}", wb.check.findings);
    assert!(!wb.run.as_ref().expect("simulated").poles.is_empty());
    // back to the main model through the model picker's state
    let main = wb.doc().models().last().expect("main").clone();
    h.state_mut().workbench.open_class(&main);
    h.run();
    assert!(h.state().workbench.doc().component(&inst).is_some());
}

#[test]
fn dragging_a_parameter_slider_stays_in_its_range_and_is_one_undo_step() {
    let mut h = harness();
    place(&mut h, "Modelica.Electrical.Analog.Basic.Resistor", (0.4, 0.4));
    select(&mut h, "resistor");
    let before = h.state().workbench.doc().clone();
    let r0 = 1.0; // MSL's R default
    let slider = h.get_by_label("resistor.R slider").rect();
    let (from, to) = (slider.center(), slider.right_center() - egui::vec2(2.0, 0.0));
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=8 {
        h.hover_at(from + (to - from) * (k as f32 / 8.0));
        h.run();
    }
    // held at the right end for a while: the value must not keep growing
    for _ in 0..10 {
        h.hover_at(to);
        h.run();
    }
    h.drop_at(to);
    h.run();
    let r = h.state().workbench.doc().component("resistor").expect("r").params[0]
        .value
        .clone()
        .expect("a value");
    assert!(
        r > r0 && r <= r0 * 1e3 * (1.0 + 1e-9),
        "R = {r} after the drag (range 1e-3 … 1e3 Ω)"
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().workbench.doc(), &before, "one undo step undoes the whole drag");
}

#[test]
fn a_narrow_window_shows_the_workbench_one_part_at_a_time() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(390.0, 844.0))
        .with_max_steps(64)
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        );
    h.get_by_label("Workbench").click();
    h.run();
    assert!(h.query_by_label("diagram canvas").is_some());
    h.get_by_label("Library").click();
    h.run();
    h.get_by_label("Modelica.Electrical.Analog.Basic.Resistor").click();
    h.run();
    assert!(h.state().workbench.doc().component("resistor").is_some());
    h.get_by_label("Component").click();
    h.run();
    assert!(
        h.query_by_label("resistor.R").is_some(),
        "the placed resistor is selected and its panel shown"
    );
    h.get_by_label("Check model").click();
    h.run();
    h.get_by_label("Diagram").click();
    h.run();
    assert!(h.query_by_label("resistor").is_some());
}

// --- issue 18 §3.1, §3.2, §3.9: messages that move nothing, work that is never lost ---

/// Every labelled widget above the status line with its rectangle (the status line's own
/// widgets change with the message by design).
fn widget_rects<S>(h: &Harness<'static, S>) -> Vec<(String, egui::Rect)> {
    use egui_kittest::kittest::NodeT;
    // the status panel's frame margin included
    let bottom = 900.0 - measbot::ui::STATUS_HEIGHT - 8.0;
    let mut v: Vec<(String, egui::Rect)> = h
        .query_all(egui_kittest::kittest::By::new().predicate(|n| n.label().is_some_and(|l| !l.is_empty())))
        .map(|n| (n.accesskit_node().label().unwrap_or_default(), n.rect()))
        .filter(|(_, r)| r.top() < bottom)
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.top().total_cmp(&b.1.top())));
    v
}

#[test]
fn a_message_in_any_mode_moves_no_widget_and_shows_in_the_status_line() {
    let mut h = harness();
    h.state_mut().workbench.open_scenario(Scenario::MotorFreeShaft).expect("opens");
    h.run();
    let before = widget_rects(&h);
    assert!(before.len() > 20, "{} widgets", before.len());
    // a refused file: the message comes, the model stays
    let refused = h.state_mut().workbench.open_text("bad.mo", "model M\n  Foo.Bar x;\nend M;");
    assert!(refused.is_err());
    h.run();
    let status = h.get_by_label_contains("bad.mo").rect();
    assert!(
        status.top() >= 900.0 - measbot::ui::STATUS_HEIGHT - 8.0,
        "in the status line: {status:?}"
    );
    let after = widget_rects(&h);
    for (b, a) in before.iter().zip(&after) {
        assert_eq!(b, a, "moved when the message came");
    }
    assert_eq!(before.len(), after.len());
    // the Scenarios and the Lab: a notice moves nothing either
    for mode in ["Scenarios", "Lab"] {
        h.get_by_label(mode).click();
        h.run();
        let before = widget_rects(&h);
        h.state_mut().notices.push("downloaded measbot-robot-current-step.csv".into());
        h.run();
        assert!(h.query_by_label_contains("downloaded measbot-robot").is_some(), "{mode}: shown");
        assert_eq!(before, widget_rects(&h), "{mode}: moved when the message came");
    }
}

#[test]
fn web_messages_do_not_point_to_the_cli() {
    let mut run = measbot_sim::scenario::Run::new(Scenario::RobotCurrentStep);
    let unknown = run.set("arm.nope", "1").unwrap_err().to_string();
    assert!(unknown.contains("measbot-cli"), "the desktop wording: {unknown}");
    let web = measbot::ui::web_wording(&unknown);
    assert!(!web.contains("measbot-cli") && web.contains("arm.nope"), "{web}");
    assert!(!measbot::app::FMU_NOT_ON_WEB.contains("measbot-cli"));
}

/// The workbench of the app in `h`.
fn bench<R>(h: &Harness<'static, measbot::MeasbotApp>, f: impl FnOnce(&measbot::workbench::WorkbenchState) -> R) -> R {
    f(&h.state().state.borrow().workbench)
}

fn edit_bench(h: &mut Harness<'static, measbot::MeasbotApp>, f: impl FnOnce(&mut measbot::workbench::WorkbenchState)) {
    f(&mut h.state_mut().state.borrow_mut().workbench);
    h.run();
}

/// The student's model: the free-shaft motor with its electrical part made a subsystem.
fn students_motor(h: &mut Harness<'static, measbot::MeasbotApp>) -> String {
    edit_bench(h, |wb| {
        wb.open_scenario(Scenario::MotorFreeShaft).expect("opens");
        let parts: Vec<String> = wb
            .doc()
            .components()
            .into_iter()
            .filter(|c| ["Resistor", "Inductor"].contains(&c.class_name()))
            .map(|c| c.name)
            .collect();
        wb.selection = parts.into_iter().collect();
        wb.begin_subsystem();
        wb.finish_subsystem().expect("a subsystem");
    });
    bench(h, |wb| {
        assert!(wb.doc().models().len() >= 2, "{:?}", wb.doc().models());
        wb.text()
    })
}

#[test]
fn a_link_whose_model_does_not_open_never_replaces_the_kept_model() {
    let storage = Storage::default();
    let mut h = load(&storage, "mode=workbench");
    let mine = students_motor(&mut h);
    h.state_mut().flush_autosave();
    drop(h);
    // the bad link of the issue: the kept model is on the canvas, the link's refusal said
    let mut h = load(&storage, "mode=workbench&model=%ZZ%");
    assert_eq!(bench(&h, |wb| wb.text()), mine, "the kept model after a link that does not open");
    let notices = h.state().state.borrow().notices.clone();
    assert!(notices.iter().any(|n| n.contains("model:") && n.contains("kept")), "{notices:?}");
    assert!(h.query_by_label_contains("autosaved model of").is_some(), "the restore is said");
    // the first edit after it, a reload: the motor and its subsystem are there, with the edit
    edit_bench(&mut h, |wb| {
        let first = wb.doc().components()[0].name.clone();
        wb.edit(measbot::workbench::Change::Model, |d| d.rename(&first, "renamed_part"))
            .expect("renames");
    });
    let edited = bench(&h, |wb| wb.text());
    assert_ne!(edited, mine);
    h.state_mut().flush_autosave();
    drop(h);
    let h = load(&storage, "mode=workbench");
    assert_eq!(bench(&h, |wb| wb.text()), edited);
    // a link whose model opens shows it, and the student's model stays a version of its own
    let link = {
        let mut st = AppState::new(Scenario::RobotCurrentStep);
        st.workbench.open_scenario(Scenario::RobotCurrentStep).expect("opens");
        st.workbench_link().unwrap_or_else(|e| panic!("{e}"))
    };
    drop(h);
    let mut h = load(&storage, link.split_once('#').expect("fragment").1);
    assert_ne!(bench(&h, |wb| wb.text()), edited, "the link's model is shown");
    edit_bench(&mut h, |wb| wb.pin());
    edit_bench(&mut h, |wb| {
        wb.edit(measbot::workbench::Change::Model, |d| d.rename("arm", "link_arm"))
            .expect("renames");
    });
    h.state_mut().flush_autosave();
    let versions = bench(&h, |wb| wb.versions.0.iter().map(|v| v.text.clone()).collect::<Vec<_>>());
    assert!(versions.contains(&edited), "the student's model is still kept");
    assert_eq!(versions.last(), Some(&bench(&h, |wb| wb.text())));
}

#[test]
fn restore_previous_brings_back_the_version_before_and_undo_and_baselines_survive_a_reload() {
    let storage = Storage::default();
    let mut h = load(&storage, "mode=workbench");
    let first = students_motor(&mut h);
    h.state_mut().flush_autosave();
    // New: undoable, and said so
    h.get_by_label("New").click();
    h.run();
    assert!(bench(&h, |wb| wb.doc().components().is_empty()));
    assert!(
        h.query_by_label_contains("Undo (Ctrl+Z) brings back").is_some(),
        "New says how to go back"
    );
    h.get_by_label("↺ Undo").click();
    h.run();
    assert_eq!(bench(&h, |wb| wb.text()), first, "Undo brings the model back after New");
    h.get_by_label("New").click();
    h.run();
    h.get_by_label("Modelica.Electrical.Analog.Basic.Resistor").click();
    h.run();
    // a baseline of the workbench (the motor's run, kept while the new model cannot run) and
    // one of the scenarios
    edit_bench(&mut h, |wb| wb.pin());
    h.state_mut().state.borrow_mut().pin();
    h.get_by_label("Modelica.Electrical.Analog.Basic.Ground").click();
    h.run();
    let second = bench(&h, |wb| wb.text());
    h.state_mut().flush_autosave();
    drop(h);
    // a reload: the newest version with its undo history and its baseline
    let mut h = load(&storage, "mode=workbench");
    assert_eq!(bench(&h, |wb| wb.text()), second);
    assert_eq!(bench(&h, |wb| wb.pinned.len()), 1, "the baseline is kept");
    assert_eq!(h.state().state.borrow().pinned.len(), 1, "the scenarios' baseline is kept");
    assert!(bench(&h, |wb| wb.editor.can_undo()), "the undo history is kept");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(bench(&h, |wb| wb.doc().components().len()), 1, "undo removes the ground again");
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.run();
    // restore previous: the list with times, version N−1 back
    let n = bench(&h, |wb| wb.versions.0.len());
    assert_eq!(n, 2, "two versions: the motor and the new model");
    h.get_by_label("Versions").click();
    h.run();
    let listed = h.get_by_label(&format!("restore version {}", n - 1)).rect();
    assert!(listed.width() > 0.0);
    h.get_by_label(&format!("restore version {}", n - 1)).click();
    h.run();
    assert_eq!(bench(&h, |wb| wb.text()), first, "version N−1 is back");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(bench(&h, |wb| wb.text()), second, "and Undo brings back the model before it");
}

#[test]
fn tab_focus_is_scrolled_into_view_and_ringed() {
    use egui_kittest::kittest::NodeT;
    let storage = Storage::default();
    let mut h = load(&storage, "scenario=robot-current-step");
    // the first field of the parameter panel, then Tab through the panel's rows (44 of them:
    // more than a 900 px window shows)
    let (first_label, first) = h
        .query_all(egui_kittest::kittest::By::new().role(egui::accesskit::Role::TextInput))
        .next()
        .map(|n| (n.accesskit_node().label().unwrap_or_default(), n.rect()))
        .expect("a field");
    h.get_by_label(&first_label).click();
    h.run();
    let visible = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1440.0, 900.0 - measbot::ui::STATUS_HEIGHT));
    for k in 0..60 {
        h.key_press(egui::Key::Tab);
        h.run();
        let focused: Vec<(String, egui::Rect)> = h
            .query_all(egui_kittest::kittest::By::new().predicate(|n| n.is_focused()))
            .map(|n| (n.accesskit_node().label().or_else(|| n.value()).unwrap_or_default(), n.rect()))
            .collect();
        let Some((label, rect)) = focused.first().cloned() else { continue };
        assert!(
            visible.contains(rect.center()),
            "Tab {k}: the focused widget '{label}' at {rect:?} is out of view"
        );
        // the ring: a 2 px line round the widget, on top
        let ringed = h.output().shapes.iter().any(|c| match &c.shape {
            egui::Shape::Rect(r) => {
                r.stroke.width == 2.0
                    && (r.rect.min - (rect.min - egui::vec2(2.0, 2.0))).length() < 1.0
                    && (r.rect.max - (rect.max + egui::vec2(2.0, 2.0))).length() < 1.0
            }
            _ => false,
        });
        assert!(ringed, "Tab {k}: no focus ring round '{label}' at {rect:?}");
    }
    // the panel scrolled to follow the focus (so the test met widgets out of view)
    let now = h.get_by_label(&first_label).rect();
    assert!(now.top() < first.top() - 100.0, "{first_label}: {first:?} → {now:?}");
}

/// Issue 18 §3.4: the workbench's number fields read numbers as the Lab does — an SI prefix on
/// the field's unit, the decimal comma — and refuse an overflow naming the field.
#[test]
fn workbench_fields_read_units_prefixes_and_decimal_commas_and_refuse_overflow_by_name() {
    let mut h = harness();
    place(&mut h, "Modelica.Electrical.Analog.Basic.Resistor", (0.3, 0.3));
    place(&mut h, "Modelica.Electrical.Analog.Basic.Inductor", (0.6, 0.3));
    select(&mut h, "inductor");
    type_into(&mut h, "inductor.L", "3.39 mH");
    select(&mut h, "resistor");
    type_into(&mut h, "resistor.R", "1,5");
    type_into(&mut h, "Stop time", "100 ms");
    let param = |h: &Harness<'static, AppState>, c: &str, p: &str| {
        let comp = h.state().workbench.doc().component(c).expect("placed");
        comp.params.iter().find(|q| q.name == p).expect("parameter").value.clone()
    };
    // typed in mH, kept in H: 3.39 mH is the decimal 3.39e-3 exactly, and so is the file's text
    // (3.39/1000 in doubles would be written 0.0033900000000000002)
    let l = param(&h, "inductor", "L").expect("a value");
    assert_eq!(l.to_bits(), 3.39e-3_f64.to_bits(), "{l} ({:?})", h.state().workbench.messages);
    let text = h.state().workbench.text();
    assert!(text.contains("Inductor inductor(L = 0.00339)"), "{text}");
    assert_eq!(param(&h, "resistor", "R"), Ok(1.5), "{:?}", h.state().workbench.messages);
    assert_eq!(h.state().workbench.doc().experiment().0, 0.1, "{:?}", h.state().workbench.messages);
    // an overflow is refused by name and changes nothing
    let before = h.state().workbench.doc().text();
    type_into(&mut h, "Stop time", "-1e400");
    let msg = h.state().workbench.messages.last().cloned().unwrap_or_default();
    assert!(msg.starts_with("Stop time: '-1e400' is not a finite number"), "{msg}");
    assert_eq!(h.state().workbench.doc().text(), before);
    type_into(&mut h, "resistor.R", "-1e400");
    let msg = h.state().workbench.messages.last().cloned().unwrap_or_default();
    assert!(msg.starts_with("resistor.R: '-1e400' is not a finite number"), "{msg}");
    assert_eq!(param(&h, "resistor", "R"), Ok(1.5));
    // a wrong unit is named, with the unit the field takes
    type_into(&mut h, "resistor.R", "2 H");
    let msg = h.state().workbench.messages.last().cloned().unwrap_or_default();
    assert!(msg.contains("resistor.R") && msg.contains("'H' is not"), "{msg}");
    assert_eq!(param(&h, "resistor", "R"), Ok(1.5));
}

#[test]
fn a_line_drawn_past_a_component_goes_round_it_and_highlights_when_hovered() {
    let mut h = harness();
    let resistor = measbot_sim::modelica::msl::lookup("Modelica.Electrical.Analog.Basic.Resistor").expect("in the palette");
    let names: Vec<String> = [-40.0, 0.0, 40.0]
        .into_iter()
        .map(|x| {
            h.state_mut()
                .workbench
                .edit(measbot::workbench::Change::Model, |d| Ok(d.add(resistor, [x, 0.0])))
                .expect("placed")
        })
        .collect();
    h.state_mut().workbench.fit_view();
    h.run();
    // from the left resistor's n to the right one's p: straight, the line would run through
    // the middle resistor's body
    connect(&mut h, &format!("{}.n", names[0]), &format!("{}.p", names[2]));
    let wires = h.state().workbench.doc().wires();
    assert_eq!(wires.len(), 1, "{:?}", h.state().workbench.messages);
    let middle = h.state().workbench.doc().component(&names[1]).expect("middle");
    let body = measbot_sim::workbench::routing::Body::around(middle.placement.centre(), middle.placement.half_size())
        .inflated(measbot_sim::workbench::routing::MARGIN - 1e-6);
    let points = &wires[0].points;
    for s in points.windows(2) {
        assert!(!body.crossed_by(s[0], s[1]), "{s:?} runs through {}: {points:?}", names[1]);
    }
    // the routed points are the connection's Line annotation (what OMEdit writes for a line it draws)
    assert!(h.state().workbench.text().contains("Line(points"), "{}", h.state().workbench.text());
    // hovering the line's middle segment highlights it
    let canvas = h.get_by_label("diagram canvas").rect();
    let t_mid = {
        let k = points.len() / 2;
        [(points[k - 1][0] + points[k][0]) / 2.0, (points[k - 1][1] + points[k][1]) / 2.0]
    };
    let view = h.state().workbench.view;
    let at = egui::pos2(
        canvas.center().x + ((t_mid[0] - view.centre[0]) * view.zoom) as f32,
        canvas.center().y - ((t_mid[1] - view.centre[1]) * view.zoom) as f32,
    );
    h.hover_at(at);
    h.run();
    assert_eq!(h.state().workbench.hovered_wire, Some(0), "hovered at {at:?}");
}

/// Preparations 6 and 8: the belt's two IdealGearR2Ts take the discs' 1/r₁ and 1/r₂ from the
/// data sheet as the screw's takes n_s, and a ConstantForce starts at the arm's weight −m·g
/// (no empty required field) with its data-sheet button.
#[test]
fn the_belt_gears_and_the_arms_weight_have_data_sheet_buttons() {
    let mut h = harness();
    place(&mut h, "Modelica.Mechanics.Translational.Components.IdealGearR2T", (0.3, 0.3));
    place(&mut h, "Modelica.Mechanics.Translational.Sources.ConstantForce", (0.6, 0.3));
    let param = |h: &Harness<'static, AppState>, c: &str, p: &str| {
        let comp = h.state().workbench.doc().component(c).expect("placed");
        comp.params.iter().find(|q| q.name == p).expect("parameter").value.clone()
    };
    assert_eq!(
        param(&h, "constantForce", "f_constant"),
        Ok(-53.955),
        "{}",
        h.state().workbench.text()
    );
    select(&mut h, "idealGearR2T");
    for (button, ratio) in [("1/r_1 = 100 rad/m", 100.0), ("1/r_2 = 25 rad/m", 25.0)] {
        h.get_by_label(button).click();
        h.run();
        assert_eq!(param(&h, "idealGearR2T", "ratio"), Ok(ratio), "{:?}", h.state().workbench.messages);
    }
    assert!(
        h.query_by_label_contains("n_s = 247.3").is_some(),
        "the screw's ratio is still offered"
    );
    support::snapshot::save(&mut h, "workbench_datasheet_gear");
    select(&mut h, "constantForce");
    h.get_by_label("−m·g = -53.955 N").click();
    h.run();
    assert!(
        h.state().workbench.text().contains("f_constant = -53.955)"),
        "{}",
        h.state().workbench.text()
    );
    h.run();
    support::snapshot::save(&mut h, "workbench_datasheet_buttons");
}

/// Task 6 as the student built it, by clicking the palette: twenty parts land around the view's
/// centre, none on another's body, and "Fit" keeps their ports far enough apart to wire (a
/// single row of twenty made them 3–4 px apart).
#[test]
fn clicked_parts_fill_the_space_around_the_view_centre_without_overlapping() {
    let mut h = harness();
    let classes = [
        "Modelica.Mechanics.Rotational.Components.Inertia",
        "Modelica.Mechanics.Rotational.Components.Damper",
        "Modelica.Mechanics.Rotational.Components.Fixed",
        "Modelica.Mechanics.Translational.Components.IdealGearR2T",
        "Modelica.Mechanics.Translational.Components.Spring",
    ];
    for k in 0..20 {
        h.get_by_label(classes[k % classes.len()]).click();
        h.run();
    }
    let comps = h.state().workbench.doc().components();
    assert_eq!(comps.len(), 20);
    for (i, a) in comps.iter().enumerate() {
        for b in &comps[i + 1..] {
            let (ca, cb) = (a.placement.centre(), b.placement.centre());
            let (ha, hb) = (a.placement.half_size(), b.placement.half_size());
            let apart = (ca[0] - cb[0]).abs() >= ha[0] + hb[0] + measbot_sim::workbench::FREE_SPOT_GAP[0]
                || (ca[1] - cb[1]).abs() >= ha[1] + hb[1] + measbot_sim::workbench::FREE_SPOT_GAP[1];
            assert!(apart, "{} at {ca:?} and {} at {cb:?} overlap", a.name, b.name);
        }
    }
    h.get_by_label("Fit").click();
    h.run();
    h.run();
    // a 20-unit icon's two ports after the fit, on the screen
    let zoom = h.state().workbench.view.zoom;
    assert!(20.0 * zoom >= 25.0, "ports {:.1} px apart at zoom {zoom}", 20.0 * zoom);
    support::snapshot::save(&mut h, "workbench_twenty_clicked_parts");
}

/// Task 1 on the free shaft: the speed's 63.2 % time (the lab's τm) is shown first and large,
/// the poles after it as 1/|pole| "not the lab's τ" — 9.93 ms read as a pole τ matched the data
/// sheet's 10.2 ms by accident while τm is 14.8 ms.
#[test]
fn the_free_shafts_tau_m_is_shown_before_the_poles_which_are_not_the_labs_tau() {
    let mut h = harness();
    build_locked_motor(&mut h);
    // the data sheet's motor (Task 1)
    for (component, button) in [("inertia", "J_m = "), ("rotationalEMF", "k_τ = ")] {
        select(&mut h, component);
        h.get_by_label_contains(button).click();
        h.run();
    }
    let plotted = h.state().workbench.shown_variables();
    assert!(plotted.iter().any(|v| v == "inertia.w"), "the speed is plotted: {plotted:?}");
    h.get_by_label("free shaft (no load)").click();
    h.run();
    h.run();
    let wb = &h.state().workbench;
    let run = wb.shown_run().expect("the free shaft ran");
    let (symbol, step) = run
        .lab_time_constant(measbot_sim::workbench::ShaftTest::FreeShaft)
        .expect("the speed's step");
    assert_eq!((symbol, step.variable.as_str()), ("τm", "inertia.w"));
    let tm = step.t63_s.expect("a 63.2 % time");
    // under the experiment switch and in the check panel: τm above the poles, and larger
    let big = format!("τm = {} ms", measbot_sim::params::fmt_num(tm * 1e3));
    let taus: Vec<egui::Rect> = h.get_all_by_label_contains(&big).map(|n| n.rect()).collect();
    let poles: Vec<egui::Rect> = h.get_all_by_label_contains("1/|pole| = ").map(|n| n.rect()).collect();
    assert_eq!(taus.len(), 2, "{big} under the switch and in the check panel");
    for tau_m in taus {
        let pole = poles
            .iter()
            .filter(|p| p.x_range().intersects(tau_m.x_range()))
            .min_by(|a, b| a.top().total_cmp(&b.top()))
            .expect("the poles beside it, as 1/|pole|");
        assert!(tau_m.top() < pole.top(), "τm at {tau_m:?}, the first pole at {pole:?}");
        assert!(tau_m.height() > pole.height(), "τm is larger than a pole: {tau_m:?} vs {pole:?}");
    }
    assert!(h.query_by_label_contains("pole λ = −1/τ").is_none(), "no pole is called τ");
    h.run();
    support::snapshot::save(&mut h, "workbench_free_shaft_tau_m");
}

/// Task 3 as the student did it: everything but the source selected, the ground included. The
/// dialog ticks resistor.p and rotationalEMF.n, not ground.p; the file declares the negative pin
/// a NegativePin and has no ground pin, and the motor still checks (its ground inside).
#[test]
fn make_subsystem_keeps_the_ground_inside_and_declares_the_negative_pin() {
    let mut h = harness();
    build_locked_motor(&mut h);
    let parts = ["resistor", "inductor", "rotationalEMF", "ground", "inertia", "fixed"];
    select(&mut h, parts[0]);
    for p in &parts[1..] {
        h.get_by_label(p).click_modifiers(egui::Modifiers::SHIFT);
        h.run();
    }
    h.get_all_by_label("Make subsystem…").next().expect("button").click();
    h.run();
    let ticked: Vec<String> = h
        .state()
        .workbench
        .subsystem_dialog
        .as_ref()
        .expect("the dialog")
        .ports
        .iter()
        .filter(|p| p.1)
        .map(|p| p.0.clone())
        .collect();
    assert_eq!(ticked, ["resistor.p", "rotationalEMF.n"]);
    support::snapshot::save(&mut h, "workbench_make_subsystem_dialog");
    type_into(&mut h, "subsystem name", "DCMotor");
    h.get_by_label("Create subsystem").click();
    h.run();
    let wb = &h.state().workbench;
    assert!(wb.subsystem_dialog.is_none(), "{:?}", wb.messages);
    let text = wb.text();
    assert!(text.contains("Modelica.Electrical.Analog.Interfaces.NegativePin n"), "{text}");
    assert!(text.contains("Modelica.Electrical.Analog.Interfaces.PositivePin p"), "{text}");
    assert!(!text.contains("ground_p") && !text.contains("PositivePin n"), "{text}");
    assert!(wb.check.is_ok(), "{:?}\n{text}", wb.check.findings);
}
