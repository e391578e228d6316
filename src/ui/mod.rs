//! The user interface: reads [`AppState`] and edits it; no physics here.
//!
//! Layout: scenario bar (top), parameter panel (left), analysis panel (right), and in the centre
//! the animated schematic above the linked time plots.

pub mod analysis_panel;
pub mod animation;
pub mod params_panel;
pub mod plots;
pub mod scenario_bar;

use crate::state::AppState;

/// DejaVu Sans, subset to Latin, Greek, arrows and math symbols by `assets/fonts/subset.sh` (free
/// licence, `assets/fonts/DejaVu-LICENSE.txt`): the app's only font (egui's default fonts are not
/// compiled in, to keep the web build small), with the lab's symbols (→ ∞ ≤ Φ ω τ ζ ² ₁ …).
static FALLBACK_FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");

/// Installs the app font (a no-op once installed).
pub fn install_fonts(ctx: &egui::Context) {
    use egui::epaint::text::{FontData, FontInsert, FontPriority, InsertFontFamily};
    let families = [egui::FontFamily::Proportional, egui::FontFamily::Monospace]
        .into_iter()
        .map(|family| InsertFontFamily {
            family,
            priority: FontPriority::Lowest,
        })
        .collect();
    ctx.add_font(FontInsert::new("DejaVuSans", FontData::from_static(FALLBACK_FONT), families));
}

/// Draws the whole app into `ui` and applies the user's edits to `state`.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    install_fonts(ui.ctx());
    // space toggles play unless a text field is being edited
    if !ui.ctx().egui_wants_keyboard_input() && ui.input(|i| i.key_pressed(egui::Key::Space)) {
        state.playing = !state.playing;
    }
    let dt = ui.input(|i| i.stable_dt as f64).min(0.1);
    state.advance(dt);
    if state.playing {
        ui.ctx().request_repaint();
    }
    egui::Panel::top("scenario_bar").show(ui, |ui| scenario_bar::show(ui, state));
    egui::Panel::left("parameters").resizable(true).default_size(330.0).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| params_panel::show(ui, state));
    });
    egui::Panel::right("analysis").resizable(true).default_size(380.0).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| analysis_panel::show(ui, state));
    });
    egui::CentralPanel::default().show(ui, |ui| {
        animation::show(ui, state);
        ui.separator();
        plots::show(ui, state);
    });
}

/// Formats a value with its unit for labels.
pub fn with_unit(v: f64, unit: &str) -> String {
    format!("{} {unit}", measbot_sim::params::fmt_num(v))
}
