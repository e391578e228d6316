//! The user interface: reads [`AppState`] and edits it; no physics here.
//!
//! Layout: scenario bar (top), parameter panel (left), analysis panel (right), and in the centre
//! the animated schematic above the linked time plots.

pub mod analysis_panel;
pub mod animation;
pub mod bond_graph;
pub mod bond_graph_editor;
pub mod distance;
pub mod lab;
pub mod params_panel;
pub mod plots;
pub mod scenario_bar;
pub mod state_space;
pub mod task2;
pub mod workbench;

use crate::state::{AppState, Mode, View};

/// DejaVu Sans, subset to Latin, Greek, arrows and math symbols by `assets/fonts/subset.sh` (free
/// licence, `assets/fonts/DejaVu-LICENSE.txt`): the app's only font (egui's default fonts are not
/// compiled in, to keep the web build small), with the lab's symbols (→ ∞ ≤ Φ ω τ ζ ² ₁ …).
pub static FALLBACK_FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");

/// Square widget corners (buttons, sliders, fields, frames): a rounded corner is tessellated
/// into a fan of feathered triangles, and at 44 parameter rows that is about 30 % of a frame's
/// triangles — each one set up by the CPU rasterizer of software WebGL.
fn square_corners(ctx: &egui::Context) {
    if ctx.global_style().visuals.widgets.inactive.corner_radius == egui::CornerRadius::ZERO {
        return;
    }
    ctx.all_styles_mut(|style| {
        let w = &mut style.visuals.widgets;
        for v in [&mut w.noninteractive, &mut w.inactive, &mut w.hovered, &mut w.active, &mut w.open] {
            v.corner_radius = egui::CornerRadius::ZERO;
        }
    });
}

/// Installs the app font and style (a no-op once installed).
pub fn install_fonts(ctx: &egui::Context) {
    square_corners(ctx);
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

/// Below this window width [px] the panels are stacked: one at a time, chosen by tabs.
pub const NARROW_WIDTH: f32 = 1000.0;

/// Height of the status line at the bottom [px]: messages appear there without moving anything.
pub const STATUS_HEIGHT: f32 = 26.0;

/// Draws the whole app into `ui` and applies the user's edits to `state`.
///
/// Layout: the scenario bar on top and a fixed-height status line at the bottom; in a wide
/// window the parameters on the left, the analysis on the right (both of fixed width, so nothing
/// shifts when numbers get longer) and the schematic above the plots in the centre; in a narrow
/// one ([`NARROW_WIDTH`]) the three are tabs.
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
    let width = ui.available_width();
    let side = panel_frame(ui.style());
    egui::Panel::top("mode_tabs").frame(side).show(ui, |ui| mode_tabs(ui, state));
    if state.mode == Mode::Lab {
        egui::Panel::bottom("status")
            .frame(side)
            .exact_size(STATUS_HEIGHT)
            .show(ui, |ui| status_line(ui, state));
        bond_graph::window(ui.ctx(), state);
        lab::show(ui, state, width);
        return;
    }
    if state.mode == Mode::Workbench {
        egui::Panel::bottom("status")
            .frame(side)
            .exact_size(STATUS_HEIGHT)
            .show(ui, |ui| workbench::status_ui(ui, &state.workbench));
        workbench::show(ui, state);
        bond_graph::window(ui.ctx(), state);
        return;
    }
    egui::Panel::top("scenario_bar")
        .frame(side)
        .show(ui, |ui| scenario_bar::show(ui, state));
    egui::Panel::bottom("status")
        .frame(side)
        .exact_size(STATUS_HEIGHT)
        .show(ui, |ui| status_line(ui, state));
    bond_graph::window(ui.ctx(), state);
    let centre_frame = egui::Frame::central_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
    if width < NARROW_WIDTH {
        egui::CentralPanel::default().frame(centre_frame).show(ui, |ui| {
            ui.horizontal(|ui| {
                for view in [View::Plots, View::Parameters, View::Analysis] {
                    let r = ui.selectable_value(&mut state.view, view, view.title());
                    r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Tab, true, view.title()));
                }
            });
            ui.separator();
            match state.view {
                View::Plots => centre(ui, state),
                View::Parameters => {
                    egui::ScrollArea::vertical().show(ui, |ui| params_panel::show(ui, state));
                }
                View::Analysis => {
                    egui::ScrollArea::vertical().show(ui, |ui| analysis_panel::show(ui, state));
                }
            }
        });
        return;
    }
    let (left, right) = if width >= 1400.0 { (330.0, 390.0) } else { (300.0, 340.0) };
    // both directions: content wider than the panel scrolls instead of widening it (a right
    // panel whose content overflows shifts off the window in egui 0.37)
    egui::Panel::left("parameters").frame(side).exact_size(left).show(ui, |ui| {
        let width = ui.available_width();
        egui::ScrollArea::both().show(ui, |ui| {
            // texts wrap at the panel's width; only what cannot wrap scrolls sideways
            ui.set_max_width(width);
            params_panel::show(ui, state)
        });
    });
    egui::Panel::right("analysis").frame(side).exact_size(right).show(ui, |ui| {
        let width = ui.available_width();
        egui::ScrollArea::both().show(ui, |ui| {
            ui.set_max_width(width);
            analysis_panel::show(ui, state)
        });
    });
    egui::CentralPanel::default().frame(centre_frame).show(ui, |ui| centre(ui, state));
}

/// The modes as tabs: the lab guide (where a student starts), the lab's scenarios, or the
/// model workbench.
fn mode_tabs(ui: &mut egui::Ui, state: &mut AppState) {
    ui.horizontal(|ui| {
        ui.heading("measbot");
        for (mode, title, hint) in [
            (
                Mode::Lab,
                "Lab",
                "start here: every Preparation, Task and exercise of the lab, a button that sets each up, your answers and measbot's checks",
            ),
            (
                Mode::Scenarios,
                "Scenarios",
                "the lab's models with live sliders, modes and limits (Tasks 1–12)",
            ),
            (
                Mode::Workbench,
                "Workbench",
                "build models from MSL components in a diagram, saved as Modelica (Tasks 3–7)",
            ),
        ] {
            let r = ui.selectable_value(&mut state.mode, mode, title).on_hover_text(hint);
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Tab, state.mode == mode, title));
            if r.changed() {
                // the link records the mode
                state.generation += 1;
            }
        }
    });
}

/// The panels' frame without its fill: the window is cleared to the panel colour
/// ([`clear_colour`]) once, so no panel paints its area again. On software WebGL every
/// full-window layer of blended pixels costs several milliseconds a frame.
fn panel_frame(style: &egui::Style) -> egui::Frame {
    egui::Frame::side_top_panel(style).fill(egui::Color32::TRANSPARENT)
}

/// The colour the window is cleared to each frame: the panels' colour, opaque.
pub fn clear_colour(visuals: &egui::Visuals) -> [f32; 4] {
    visuals.panel_fill.to_opaque().to_normalized_gamma_f32()
}

/// The centre: what the run crossed first, the schematic and the plots.
pub(crate) fn centre(ui: &mut egui::Ui, state: &mut AppState) {
    limit_banner(ui, state);
    animation::show(ui, state);
    ui.separator();
    plots::show(ui, state);
}

/// One line above the drawing (always the same height): the first data-sheet limit the run
/// crosses, what happens before the step, and the way out ("Start at equilibrium").
fn limit_banner(ui: &mut egui::Ui, state: &mut AppState) {
    let first = state.first_limit_crossed();
    let note = state.run.before_step_note();
    let mut equilibrium = false;
    ui.horizontal(|ui| {
        ui.set_min_height(22.0);
        if let Some(note) = &note {
            equilibrium = ui
                .small_button("Start at equilibrium")
                .on_hover_text(format!(
                    "{note}. Equilibrium holds the arm against gravity until the step (fidelity.start=equilibrium)."
                ))
                .clicked();
        }
        let (text, colour) = match &first {
            Some(text) => (format!("⚠ {text}"), ui.visuals().warn_fg_color),
            None => ("every data-sheet limit respected (Task 9)".to_string(), ui.visuals().text_color()),
        };
        ui.add(egui::Label::new(egui::RichText::new(text.clone()).color(colour)).truncate())
            .on_hover_text(text);
    });
    if equilibrium {
        state
            .set(measbot_sim::robot::Start::KEY, measbot_sim::robot::Start::Equilibrium.as_str())
            .ok();
    }
}

/// The status line: why the settings cannot be simulated, or the newest message (with how many
/// more there are, all of them on hover), and a dismiss button.
fn status_line(ui: &mut egui::Ui, state: &mut AppState) {
    ui.horizontal_centered(|ui| {
        if let Some(e) = &state.error {
            let text = if e.is_invalid() {
                format!("Cannot simulate: {e} — showing the last valid run")
            } else {
                format!("The solver failed on these settings: {e} — showing the last valid run")
            };
            ui.add(egui::Label::new(egui::RichText::new(text.clone()).color(ui.visuals().error_fg_color)).truncate())
                .on_hover_text(text);
            return;
        }
        let Some(last) = state.notices.last() else {
            ui.label(egui::RichText::new("ready").weak());
            return;
        };
        let more = state.notices.len() - 1;
        let text = if more > 0 {
            format!("{last}   (+{more} earlier)")
        } else {
            last.clone()
        };
        let all = state.notices.join("\n");
        if ui.small_button("dismiss").clicked() {
            state.notices.pop();
        }
        ui.add(egui::Label::new(egui::RichText::new(text).color(ui.visuals().warn_fg_color)).truncate())
            .on_hover_text(all);
    });
}

/// Formats a value with its unit for labels.
pub fn with_unit(v: f64, unit: &str) -> String {
    format!("{} {unit}", measbot_sim::params::fmt_num(v))
}
