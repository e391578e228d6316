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
pub mod plot_cache;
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

/// Remembers where widget `name` was drawn this frame (for scripts that drive the page as a
/// person does: the e2e test clicks the Text view and types into the editor there).
pub fn remember_rect(ctx: &egui::Context, name: &'static str, rect: egui::Rect) {
    ctx.data_mut(|d| d.insert_temp(egui::Id::unique(("widget rect", name)), rect));
}

/// Where widget `name` was last drawn ([`remember_rect`]), in points (CSS pixels on the web).
pub fn remembered_rect(ctx: &egui::Context, name: &str) -> Option<egui::Rect> {
    ctx.data(|d| d.get_temp(egui::Id::unique(("widget rect", name))))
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

/// Below this window width [px] (a phone) the Plots tab shows one plot large with the chosen
/// slider under it and the animation collapsed ([`phone_centre`]).
pub const PHONE_WIDTH: f32 = 640.0;

/// The share of the window's height the phone's plot takes.
pub const PHONE_PLOT_SHARE: f32 = 0.48;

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
            .show(ui, |ui| status_line(ui, state));
        guide_dock(ui, state, width);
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
    guide_dock(ui, state, width);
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
                View::Plots if width < PHONE_WIDTH => phone_centre(ui, state),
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
        // texts wrap at the panel's width; what cannot wrap (the state-space matrices, the
        // distance triggers) scrolls sideways in its own area ([`sideways`]), so it does not
        // widen the panel's text. Both directions: should anything still be wider, it scrolls
        // in the panel — a wider panel would reach under the centre, whose plots then take
        // the clicks meant for the panel's buttons.
        egui::ScrollArea::both().show(ui, |ui| {
            ui.set_max_width(width);
            analysis_panel::show(ui, state)
        });
    });
    egui::CentralPanel::default().frame(centre_frame).show(ui, |ui| centre(ui, state));
}

/// `add` in an area of its own (`id_salt`) that scrolls sideways when it is wider than the
/// panel: for what does not wrap (grids of numbers). Only what is read, not used, goes in one:
/// egui's horizontal area takes the vertical "scroll into view" of what it holds too, so a
/// button or field in it could not be scrolled to nor its keyboard focus revealed.
pub(crate) fn sideways<R>(ui: &mut egui::Ui, id_salt: &str, add: impl FnOnce(&mut egui::Ui) -> R) {
    egui::ScrollArea::horizontal().id_salt(id_salt).show(ui, add);
}

/// Width of the docked guide in a window `width` wide [px].
pub fn guide_dock_width(width: f32) -> f32 {
    (width * 0.22).clamp(280.0, 360.0)
}

/// The split view: the Lab guide's current step (the one whose setup button was pressed last)
/// beside the Scenarios or the workbench it opened, so that the question stays in view; a
/// button collapses it to a narrow strip and opens it again (`guide_docked`, kept while the
/// app runs). In a narrow window it is a strip on top, its text scrolling in a fifth of the
/// height.
fn guide_dock(ui: &mut egui::Ui, state: &mut AppState, width: f32) {
    if state.lab.current.is_none() {
        return;
    }
    let side = panel_frame(ui.style());
    let head = |ui: &mut egui::Ui, state: &mut AppState| {
        ui.horizontal(|ui| {
            ui.strong("Lab guide");
            let r = ui
                .small_button("hide")
                .on_hover_text("more room for the run; \"Lab guide: show\" in the tab row brings the step back");
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, "hide the guide's step"));
            if r.clicked() {
                state.guide_docked = false;
            }
            if ui.small_button("all steps").on_hover_text("the Lab tab: the whole guide").clicked() {
                state.mode = Mode::Lab;
                state.generation += 1;
            }
        });
    };
    if width < NARROW_WIDTH {
        if !state.guide_docked {
            return;
        }
        let max = ui.ctx().content_rect().height() * 0.2;
        egui::Panel::top("guide_dock").frame(side).show(ui, |ui| {
            head(ui, state);
            egui::ScrollArea::vertical().id_salt("guide dock").max_height(max).show(ui, |ui| {
                lab::current_step(ui, state);
            });
        });
        return;
    }
    if !state.guide_docked {
        // collapsed: the tab row's "show" button brings it back (see `mode_tabs`)
        return;
    }
    egui::Panel::left("guide_dock")
        .frame(side)
        .exact_size(guide_dock_width(width))
        .show(ui, |ui| {
            head(ui, state);
            let inner = ui.available_width();
            egui::ScrollArea::vertical().id_salt("guide dock").show(ui, |ui| {
                ui.set_max_width(inner);
                lab::current_step(ui, state);
            });
        });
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
        let collapsed = !state.guide_docked && state.mode != Mode::Lab && state.lab.current.is_some();
        if collapsed && ui.button("Lab guide: show").on_hover_text("the guide's step beside this tab").clicked() {
            state.guide_docked = true;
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

/// The phone's Plots tab, laid out for Task 12 (change a parameter, watch the response): the
/// limit line, the animation (collapsed: it would take half the screen), one plot large
/// ([`PHONE_PLOT_SHARE`] of the window's height; which one is picked above it) and, right under
/// it, the slider picked there — so a plot and its slider are on the screen together. The
/// picks are the state's [`AppState::phone_picks`] (kept with the autosave).
fn phone_centre(ui: &mut egui::Ui, state: &mut AppState) {
    use measbot_sim::params::{catalogue, ParamKey};
    use measbot_sim::signals::Signal;
    let screen = ui.ctx().content_rect().height();
    let available: Vec<Signal> = match &state.result {
        Some(res) => state.shown.iter().map(|(s, _)| *s).filter(|s| res.signal(*s).is_some()).collect(),
        None => Vec::new(),
    };
    let first_shown = state
        .shown
        .iter()
        .find(|(s, on)| *on && available.contains(s))
        .map(|(s, _)| *s)
        .or_else(|| available.first().copied());
    let mut signal = state.phone_picks.0.filter(|s| available.contains(s)).or(first_shown);
    let shown_signal = signal;
    let default_key = if state.run.scenario.is_motor() {
        ParamKey::MotorInertia
    } else {
        ParamKey::ArmSpringStiffness
    };
    let mut key = state.phone_picks.1.unwrap_or(default_key);
    let shown_key = key;
    egui::ScrollArea::vertical().id_salt("phone").show(ui, |ui| {
        limit_banner(ui, state);
        egui::CollapsingHeader::new("Animation and time cursor")
            .id_salt("phone animation")
            .default_open(false)
            .show(ui, |ui| animation::show(ui, state));
        ui.horizontal(|ui| {
            ui.label("Signal:");
            let r = egui::ComboBox::from_id_salt("phone plot pick")
                .selected_text(signal.map_or("—", Signal::name))
                .show_ui(ui, |ui| {
                    for s in &available {
                        ui.selectable_value(&mut signal, Some(*s), s.name());
                    }
                });
            r.response
                .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, "Plot"));
        });
        if signal != shown_signal {
            // picked (until then the default follows the plotted channels)
            state.phone_picks.0 = signal;
        }
        if let Some(s) = signal {
            // the plots draw what `shown` switches on: for this tab, the one picked
            let all = std::mem::replace(&mut state.shown, vec![(s, true)]);
            let width = ui.available_width();
            ui.allocate_ui(egui::vec2(width, screen * PHONE_PLOT_SHARE + 80.0), |ui| {
                ui.set_min_height(screen * PHONE_PLOT_SHARE + 80.0);
                plots::show(ui, state);
            });
            state.shown = all;
        }
        ui.horizontal(|ui| {
            ui.label("Slider:");
            let cat = catalogue();
            let name = |k: ParamKey| {
                cat.iter()
                    .zip(ParamKey::ALL)
                    .find(|(_, x)| **x == k)
                    .map_or(k.as_str().to_string(), |(i, _)| format!("{}  {}", i.symbol, i.key))
            };
            let r = egui::ComboBox::from_id_salt("phone slider pick")
                .selected_text(name(key))
                .width(ui.available_width() - 8.0)
                .show_ui(ui, |ui| {
                    for k in ParamKey::ALL {
                        ui.selectable_value(&mut key, *k, name(*k));
                    }
                });
            r.response
                .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, "Slider"));
        });
        if key != shown_key {
            state.phone_picks.1 = Some(key);
        }
        params_panel::param_row(ui, state, key);
    });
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

/// The status line of every mode, the one place messages appear (a fixed-height line at the
/// bottom, so that nothing of the work moves when one comes): in the workbench why the model is
/// not simulated (or that it is), elsewhere why the settings cannot be simulated; and the newest
/// message of either list (the app's notices, the workbench's messages) with how many more
/// there are — every one of them on hover — and a dismiss button.
fn status_line(ui: &mut egui::Ui, state: &mut AppState) {
    let from_workbench = state.newest_message_is_workbench();
    ui.horizontal_centered(|ui| {
        let width = ui.available_width();
        let status = if state.mode == Mode::Workbench {
            Some(workbench::status_text(&state.workbench))
        } else {
            state.error.as_ref().map(|e| {
                let text = if e.is_invalid() {
                    format!("Cannot simulate: {e} — showing the last valid run")
                } else {
                    format!("The solver failed on these settings: {e} — showing the last valid run")
                };
                (text, true)
            })
        };
        // the history on hover: both lists, the shown one last
        let history = |list: &[String], title: &str| {
            if list.is_empty() {
                String::new()
            } else {
                let lines: Vec<_> = list.iter().map(|m| for_this_platform(m)).collect();
                format!("{title}:\n{}\n", lines.join("\n"))
            }
        };
        let (app, bench) = (history(&state.notices, "measbot"), history(&state.workbench.messages, "Workbench"));
        let all = if from_workbench { app + &bench } else { bench + &app };
        let messages = if from_workbench {
            &mut state.workbench.messages
        } else {
            &mut state.notices
        };
        let message_width = if status.is_some() { width * 0.55 } else { width };
        ui.allocate_ui(egui::vec2(message_width, ui.available_height()), |ui| {
            ui.set_max_width(message_width);
            message_ui(ui, messages, all.trim_end());
        });
        if let Some((text, bad)) = status {
            ui.separator();
            let colour = if bad {
                ui.visuals().error_fg_color
            } else {
                ui.visuals().weak_text_color()
            };
            ui.add(egui::Label::new(egui::RichText::new(text.clone()).color(colour)).truncate())
                .on_hover_text(text);
        }
    });
}

/// The newest of `messages` (with a dismiss button, how many earlier ones there are, `all`
/// the messages on hover), or "ready"; one line that never wraps.
fn message_ui(ui: &mut egui::Ui, messages: &mut Vec<String>, all: &str) {
    let Some(last) = messages.last() else {
        ui.label(egui::RichText::new("ready").weak());
        return;
    };
    let last = for_this_platform(last);
    let more = messages.len() - 1;
    let text = if more > 0 {
        format!("{last}   (+{more} earlier)")
    } else {
        last.into_owned()
    };
    if ui.small_button("dismiss").clicked() {
        messages.pop();
    }
    ui.add(egui::Label::new(egui::RichText::new(text).color(ui.visuals().warn_fg_color)).truncate())
        .on_hover_text(all);
}

/// A message as this platform's user can act on it: the web page's users have no
/// `measbot-cli` at hand, so its pointers to the CLI are said in terms of the page.
pub fn for_this_platform(message: &str) -> std::borrow::Cow<'_, str> {
    if cfg!(target_arch = "wasm32") {
        web_wording(message)
    } else {
        message.into()
    }
}

/// The web page's wording of `message` (see [`for_this_platform`]).
pub fn web_wording(message: &str) -> std::borrow::Cow<'_, str> {
    const CLI_KEYS: &str = "(see `measbot-cli params` for the keys)";
    if message.contains(CLI_KEYS) {
        message
            .replace(
                CLI_KEYS,
                "(the keys are the names in the Scenarios parameter panel, e.g. arm.spring_stiffness)",
            )
            .into()
    } else {
        message.into()
    }
}

/// Formats a value with its unit for labels.
pub fn with_unit(v: f64, unit: &str) -> String {
    format!("{} {unit}", measbot_sim::params::fmt_num(v))
}
