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

/// Scrolls the widget labelled `label` into view and clicks it.
pub fn press(h: &mut Harness<'static, AppState>, label: &str) {
    h.get_by_label(label).scroll_to_me();
    h.run();
    h.get_by_label(label).click();
    h.run();
}
