//! The app opened on its Workbench tab, as the workbench's UI tests start.
#![allow(dead_code)]

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::AppState;
use measbot_sim::scenario::Scenario;

/// The app in a `width` × `height` window, on the Workbench tab.
pub fn open(width: f32, height: f32) -> Harness<'static, AppState> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(width, height))
        .with_max_steps(64)
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        );
    h.get_by_label("Workbench").click();
    h.run();
    h
}
