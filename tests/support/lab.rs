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
