//! Scenario presets with their lab task, fidelity switches, horizon and the global actions.

use crate::state::{AppState, Request};
use measbot_sim::robot::{Compliance, Electrical, InductanceModel, Load, Ripple, SpeedLoop, SpringLawChoice, Start};
use measbot_sim::scenario::Scenario;
use measbot_sim::solve::Method;

fn choice<T: Copy + PartialEq>(
    ui: &mut egui::Ui,
    state: &mut AppState,
    label: &str,
    key: &str,
    current: T,
    all: &[T],
    name: fn(T) -> &'static str,
) {
    let mut picked = None;
    ui.label(format!("{label}:"));
    let r = egui::ComboBox::from_id_salt(key).selected_text(name(current)).show_ui(ui, |ui| {
        for &c in all {
            if ui.selectable_label(c == current, name(c)).clicked() && c != current {
                picked = Some(c);
            }
        }
    });
    r.response
        .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, label));
    ui.add_space(6.0);
    if let Some(c) = picked {
        let _ = state.set(key, name(c));
    }
}

/// Draws the bar: in a wide window the scenario, the actions, the run's description and the
/// modelling choices; on a phone ([`super::PHONE_WIDTH`]) one line — scenario and Play — with
/// the rest in a section that opens on request, so that the plot keeps the screen.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    if ui.ctx().content_rect().width() >= super::PHONE_WIDTH {
        ui.horizontal_wrapped(|ui| {
            scenario_pick(ui, state, 230.0);
            play_button(ui, state);
            actions(ui, state);
        });
        ui.label(egui::RichText::new(state.run.description()).italics());
        choices(ui, state);
        return;
    }
    ui.horizontal(|ui| {
        let width = (ui.available_width() - 150.0).clamp(120.0, 230.0);
        scenario_pick(ui, state, width);
        play_button(ui, state);
    });
    egui::CollapsingHeader::new("Run, actions and model choices")
        .id_salt("phone scenario bar")
        .default_open(false)
        .show(ui, |ui| {
            ui.label(egui::RichText::new(state.run.description()).italics());
            ui.horizontal_wrapped(|ui| actions(ui, state));
            choices(ui, state);
        });
}

fn play_button(ui: &mut egui::Ui, state: &mut AppState) {
    let play = if state.playing { "Pause" } else { "Play" };
    if ui.button(play).on_hover_text("animate the time cursor (space)").clicked() {
        state.playing = !state.playing;
    }
}

/// The scenario's combo box, `width` px wide.
fn scenario_pick(ui: &mut egui::Ui, state: &mut AppState, width: f32) {
    {
        let current = state.run.scenario;
        let mut picked = None;
        ui.label("Scenario:");
        let r = egui::ComboBox::from_id_salt("scenario")
            .selected_text(current.name())
            .width(width)
            .show_ui(ui, |ui| {
                for &s in Scenario::ALL {
                    if ui.selectable_label(s == current, s.name()).on_hover_text(s.description()).clicked() {
                        picked = Some(s);
                    }
                }
            });
        r.response
            .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, "Scenario"));
        if let Some(s) = picked {
            state.select_scenario(s);
        }
    }
}

/// Reset, speed, baselines, link, exports, report and the bond graph.
fn actions(ui: &mut egui::Ui, state: &mut AppState) {
    {
        if ui
            .button("Reset all")
            .on_hover_text("back to the scenario's data-sheet defaults")
            .clicked()
        {
            state.reset_all();
        }
        ui.label("Speed:");
        let r = egui::ComboBox::from_id_salt("speed")
            .selected_text(format!("{}×", state.speed))
            .show_ui(ui, |ui| {
                for &sp in crate::state::SPEEDS {
                    ui.selectable_value(&mut state.speed, sp, format!("{sp}×"));
                }
            });
        r.response
            .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, "Speed"));
        if ui
            .button("Pin as baseline")
            .on_hover_text("keep this run and overlay it dashed")
            .clicked()
        {
            state.pin();
        }
        if !state.pinned.is_empty() && ui.button("Clear baselines").clicked() {
            state.pinned.clear();
        }
        if ui
            .button("Copy link")
            .on_hover_text("a link that restores scenario, choices and every changed parameter")
            .clicked()
        {
            state.requests.push(Request::CopyLink);
        }
        if ui
            .button("Export CSV")
            .on_hover_text("the current run, SI units, one row per sample")
            .clicked()
        {
            state.requests.push(Request::ExportCsv);
        }
        let marked = state.report_marks.len();
        if ui
            .button("Report")
            .on_hover_text(format!(
                "one HTML file to hand in (prints cleanly): scenario and fidelity, the parameters changed from the data sheet, the {marked} plot{} marked \"report\", modes and time constants",
                if marked == 1 { "" } else { "s" }
            ))
            .clicked()
        {
            state.requests.push(Request::SaveReport);
        }
        // the FMU carries the native binary: the web page shows the button disabled and says why
        let native = cfg!(not(target_arch = "wasm32"));
        let fmu = ui.add_enabled(native, egui::Button::new("Export FMU"));
        let fmu = if native {
            fmu.on_hover_text(
                "this configuration as an FMI 2.0 FMU (Model Exchange and Co-Simulation) for FMPy, OpenModelica, Simulink, Dymola",
            )
        } else {
            fmu.on_disabled_hover_text(crate::app::FMU_NOT_ON_WEB)
        };
        if fmu.clicked() {
            state.requests.push(Request::ExportFmu);
        }
        // bond graph (seed 001): the window is drawn by `ui::bond_graph::window`
        if ui
            .selectable_label(state.show_bond_graph, "Bond graph")
            .on_hover_text("the model's bond graph with causality, its states next to the composer's (seed 001, exercises 3–4)")
            .clicked()
        {
            state.toggle_bond_graph();
        }
    }
}

/// The modelling choices, the solver and the horizon.
fn choices(ui: &mut egui::Ui, state: &mut AppState) {
    ui.horizontal_wrapped(|ui| {
        let f = state.run.fidelity;
        choice(
            ui,
            state,
            "Source",
            Electrical::KEY,
            f.electrical,
            Electrical::ALL,
            Electrical::as_str,
        );
        choice(
            ui,
            state,
            "Inductance",
            InductanceModel::KEY,
            f.inductance,
            InductanceModel::ALL,
            InductanceModel::as_str,
        );
        choice(ui, state, "Belt", Compliance::KEY, f.belt, Compliance::ALL, Compliance::as_str);
        choice(
            ui,
            state,
            "Arm coupling",
            "fidelity.arm_coupling",
            f.arm_coupling,
            Compliance::ALL,
            Compliance::as_str,
        );
        choice(
            ui,
            state,
            "Spring law",
            SpringLawChoice::KEY,
            f.spring_law,
            SpringLawChoice::ALL,
            SpringLawChoice::as_str,
        );
        choice(ui, state, "Load", Load::KEY, f.load, Load::ALL, Load::as_str);
        choice(ui, state, "Start", Start::KEY, f.start, Start::ALL, Start::as_str);
        choice(ui, state, "Tacho ripple", Ripple::KEY, f.tacho_ripple, Ripple::ALL, Ripple::as_str);
        choice(
            ui,
            state,
            "Speed loop",
            SpeedLoop::KEY,
            f.speed_loop,
            SpeedLoop::ALL,
            SpeedLoop::as_str,
        );
        choice(ui, state, "Solver", Method::KEY, state.run.method, Method::ALL, Method::as_str);
        let mut t_end = state.run.t_end;
        let r = ui.add(
            egui::DragValue::new(&mut t_end)
                .range(0.001..=100.0)
                .speed(0.05)
                .suffix(" s")
                .prefix("horizon "),
        );
        if r.changed() {
            let _ = state.set("t-end", &t_end.to_string());
        }
    });
}
