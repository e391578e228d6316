//! Pointer and keyboard helpers shared by the workbench's UI tests: a hand-like drag, a widget's
//! centre by its label, typing into a field by its label.
#![allow(dead_code)]

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::AppState;

/// A pointer drag from `from` to `to` in small steps, as a hand moves.
pub fn drag(h: &mut Harness<'static, AppState>, from: egui::Pos2, to: egui::Pos2) {
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=6 {
        let t = k as f32 / 6.0;
        h.hover_at(from + (to - from) * t);
        h.run();
    }
    h.drop_at(to);
    h.run();
}

/// The centre of the widget labelled `label`.
pub fn centre_of(h: &Harness<'static, AppState>, label: &str) -> egui::Pos2 {
    h.get_by_label(label).rect().center()
}

/// Replaces the text of the field labelled `label` with `text` and presses Enter.
pub fn type_into(h: &mut Harness<'static, AppState>, label: &str, text: &str) {
    h.get_by_label(label).focus();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run();
    h.get_by_label(label).type_text(text);
    h.run();
    h.key_press(egui::Key::Enter);
    h.run();
}
