//! The Lab's UI-test harness: the whole app at 1440×900 and a press on a widget by its label
//! (scrolled into view first), shared by the Lab guide's and the build path's tests.
#![allow(dead_code)]

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::AppState;

/// The whole app over `state` in a 1440×900 window.
pub fn harness(state: AppState) -> Harness<'static, AppState> {
    Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), state)
}

/// Clicks the widget labelled `label` and lets the frames settle.
pub fn click<S>(h: &mut Harness<'static, S>, label: &str) {
    h.get_by_label(label).click();
    h.run();
}

/// The student's own value in their motor (Task 3): a resistor of 2.5 Ω from the model's pin
/// `p`, added to the edited model.
pub fn add_students_resistor(wb: &mut measbot::workbench::WorkbenchState) {
    let resistor = measbot_sim::modelica::msl::lookup("Modelica.Electrical.Analog.Basic.Resistor").expect("in the table");
    wb.edit(measbot::workbench::Change::Model, |d| {
        let r = d.add(resistor, [-50.0, 20.0]);
        d.set_param(&r, "R", 2.5)?;
        d.connect("p", &format!("{r}.p")).map(|_| ())
    })
    .expect("the edit is accepted");
}

/// Scrolls the widget labelled `label` into view and clicks it (in a harness of the state or
/// of the whole app).
pub fn press<S>(h: &mut Harness<'static, S>, label: &str) {
    h.get_by_label(label).scroll_to_me();
    h.run();
    h.get_by_label(label).click();
    h.run();
}

/// The resistance of the resistor in model `class` of the workbench's file (none: no such
/// model, no resistor in it, or no value).
pub fn resistance_in(doc: &measbot_sim::workbench::Document, class: &str) -> Option<f64> {
    let mut d = doc.clone();
    d.open_class(class).ok()?;
    let r = d.components().into_iter().find(|c| c.type_name.ends_with("Resistor"))?;
    r.params.iter().find(|p| p.name == "R")?.value.clone().ok()
}
