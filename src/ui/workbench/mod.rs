//! The model workbench (OMEdit style): a toolbar (new, the diagram or its Modelica text, open, save, undo, redo, the built-in
//! scenarios as diagrams, the path of the model being edited), the palette grouped by domain
//! on the left, the canvas above the plots in the centre, the selected component's parameters
//! and "Check model" on the right. Keyboard: Delete, Ctrl+Z, Ctrl+Shift+Z (Ctrl+Y), Ctrl+D,
//! arrows to nudge (Shift: ×5), R rotate, F flip, Escape to deselect.

pub mod canvas;
pub mod icons;
pub mod inspector;
pub mod results;
pub mod text;

use crate::state::{AppState, Request};
use crate::workbench::{Change, WorkbenchState};
use canvas::{PaletteItem, SubsystemItem, GRID};
use measbot_sim::modelica::msl::Library;
use measbot_sim::scenario::Scenario;

/// Draws the workbench into `ui`.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    let frame = egui::Frame::side_top_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
    egui::Panel::top("wb_toolbar").frame(frame).show(ui, |ui| toolbar_ui(ui, state));
    let marks = state.report_marks.clone();
    let mut plot_requests = results::PlotRequests::default();
    let wb = &mut state.workbench;
    keyboard(ui, wb);
    if ui.available_width() < crate::ui::NARROW_WIDTH {
        narrow_ui(ui, wb, (&marks, &mut plot_requests));
        subsystem_dialog_ui(ui, wb);
        plot_requests.apply(state);
        return;
    }
    egui::Panel::left("wb_palette").frame(frame).exact_size(190.0).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| palette_ui(ui, wb));
    });
    egui::Panel::right("wb_inspector").frame(frame).exact_size(330.0).show(ui, |ui| {
        let width = ui.available_width();
        // Check model always in view: the lower part of the panel, scrolling on its own
        let h = ui.available_height();
        egui::Panel::bottom("wb_check")
            .frame(egui::Frame::NONE)
            .exact_size((h * 0.55).max(200.0))
            .show(ui, |ui| {
                ui.separator();
                egui::ScrollArea::vertical().id_salt("wb_check_scroll").show(ui, |ui| {
                    ui.set_max_width(width);
                    inspector::check_ui(ui, wb);
                });
            });
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| {
            egui::ScrollArea::vertical().id_salt("wb_component_scroll").show(ui, |ui| {
                ui.set_max_width(width);
                inspector::selection_ui(ui, wb);
            });
        });
    });
    let centre = egui::Frame::central_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
    egui::CentralPanel::default().frame(centre).show(ui, |ui| {
        let h = ui.available_height();
        egui::Panel::bottom("wb_results")
            .exact_size((h * 0.48).max(220.0))
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                results::controls_ui(ui, wb);
                results::plots_ui(ui, wb, &marks, &mut plot_requests);
            });
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| {
            if wb.show_text {
                text::show(ui, wb)
            } else {
                canvas::show(ui, wb)
            }
        });
    });
    subsystem_dialog_ui(ui, wb);
    plot_requests.apply(state);
}

/// A narrow window (below [`crate::ui::NARROW_WIDTH`]): one part at a time, chosen by tabs.
fn narrow_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState, (marks, plot_requests): (&[String], &mut results::PlotRequests)) {
    let centre = egui::Frame::central_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
    egui::CentralPanel::default().frame(centre).show(ui, |ui| {
        ui.horizontal_wrapped(|ui| {
            for tab in crate::workbench::NarrowTab::ALL {
                // the diagram's tab shows the text when the text view is on
                let title = if tab == crate::workbench::NarrowTab::Diagram && wb.show_text {
                    "Text"
                } else {
                    tab.title()
                };
                let r = ui.selectable_value(&mut wb.narrow_tab, tab, title);
                r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Tab, wb.narrow_tab == tab, title));
            }
        });
        ui.separator();
        let width = ui.available_width();
        match wb.narrow_tab {
            crate::workbench::NarrowTab::Diagram if wb.show_text => text::show(ui, wb),
            crate::workbench::NarrowTab::Diagram => canvas::show(ui, wb),
            crate::workbench::NarrowTab::Library => {
                egui::ScrollArea::vertical().show(ui, |ui| palette_ui(ui, wb));
            }
            crate::workbench::NarrowTab::Component => {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.set_max_width(width);
                    inspector::selection_ui(ui, wb);
                });
            }
            crate::workbench::NarrowTab::Check => {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.set_max_width(width);
                    inspector::check_ui(ui, wb);
                });
            }
            crate::workbench::NarrowTab::Plots => {
                results::controls_ui(ui, wb);
                results::plots_ui(ui, wb, marks, plot_requests);
            }
        }
    });
}

/// The "make subsystem" dialog, when open.
fn subsystem_dialog_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    if let Some(d) = &mut wb.subsystem_dialog {
        let mut open = true;
        let mut make = false;
        egui::Window::new("Make subsystem")
            .open(&mut open)
            .collapsible(false)
            .show(ui.ctx(), |ui| {
                ui.label(format!("Contains: {}", d.members.join(", ")));
                ui.horizontal(|ui| {
                    ui.label("Model name:");
                    let r = ui.text_edit_singleline(&mut d.name);
                    r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, "subsystem name"));
                });
                ui.label("Ports that become its connectors (those connected outside are ticked):");
                for (port, on) in &mut d.ports {
                    ui.checkbox(on, port.as_str());
                }
                make = ui.button("Create subsystem").clicked();
            });
        if make {
            wb.finish_subsystem().ok();
        } else if !open {
            wb.subsystem_dialog = None;
        }
    }
}

/// The workbench's part of the status line: why the model is not simulated, or that it is,
/// and whether that is a problem.
pub fn status_text(wb: &WorkbenchState) -> (String, bool) {
    if let Some(e) = &wb.text_error {
        return (
            format!("The text is not the model: {e} — the last model that parsed is simulated"),
            true,
        );
    }
    match &wb.problem {
        Some(p) if wb.stale => (
            format!("Cannot simulate: {p} — showing the last good model's results (stale)"),
            true,
        ),
        Some(p) => (format!("Cannot simulate: {p}"), true),
        None => (
            format!("✔ {} checks and simulates ({:.1} ms)", wb.doc().class_path(), wb.update_ms),
            false,
        ),
    }
}

fn toolbar_ui(ui: &mut egui::Ui, state: &mut AppState) {
    let wb = &mut state.workbench;
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("New")
            .on_hover_text("an empty model (Undo brings the old one back; it stays under Versions too)")
            .clicked()
        {
            wb.new_model();
        }
        versions_ui(ui, wb);
        // the two views of one model: the diagram and its Modelica text
        ui.selectable_value(&mut wb.show_text, false, "Diagram view")
            .on_hover_text("the model as a diagram of components");
        let r = ui
            .selectable_value(&mut wb.show_text, true, "Text view")
            .on_hover_text("the model as Modelica text: equations, extends, your own components; every edit re-simulates");
        crate::ui::remember_rect(ui.ctx(), "Text view", r.rect);
        if ui
            .button("Open…")
            .on_hover_text("a Modelica file (.mo): MSL 4.0 classes of the palette, the Measbot package, subsystems")
            .clicked()
        {
            state.requests.push(Request::OpenModel);
        }
        if ui
            .button("Save")
            .on_hover_text("the Modelica file, layout included, as OMEdit reads it")
            .clicked()
        {
            state.requests.push(Request::SaveModel);
        }
        if ui
            .button("Copy link")
            .on_hover_text("a link that opens this model (a small one: the Modelica text travels in it)")
            .clicked()
        {
            state.requests.push(Request::CopyWorkbenchLink);
        }
        if ui.button("Export CSV").clicked() {
            state.requests.push(Request::ExportWorkbenchCsv);
        }
        let native = cfg!(not(target_arch = "wasm32"));
        let fmu = ui.add_enabled(native, egui::Button::new("Export FMU"));
        let fmu = if native {
            fmu.on_hover_text("this model as an FMI 2.0 FMU (Model Exchange and Co-Simulation)")
        } else {
            fmu.on_disabled_hover_text(crate::app::FMU_NOT_ON_WEB)
        };
        if fmu.clicked() {
            state.requests.push(Request::ExportWorkbenchFmu);
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            let r = ui.add(egui::TextEdit::singleline(&mut wb.path_text).desired_width(160.0));
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, "file path"));
        }
        ui.separator();
        let undo = ui
            .add_enabled(wb.editor.can_undo(), egui::Button::new("↺ Undo"))
            .on_hover_text("Ctrl+Z");
        if undo.clicked() {
            wb.undo();
        }
        let redo = ui
            .add_enabled(wb.editor.can_redo(), egui::Button::new("↻ Redo"))
            .on_hover_text("Ctrl+Shift+Z");
        if redo.clicked() {
            wb.redo();
        }
        let any = !wb.selection.is_empty();
        if ui
            .add_enabled(any || wb.selected_wire.is_some(), egui::Button::new("Delete"))
            .clicked()
        {
            wb.delete_selection();
        }
        if ui
            .add_enabled(any, egui::Button::new("Duplicate"))
            .on_hover_text("Ctrl+D")
            .clicked()
        {
            wb.duplicate_selection();
        }
        if ui.add_enabled(any, egui::Button::new("Make subsystem…")).clicked() {
            wb.begin_subsystem();
        }
        if ui
            .button("+ Model")
            .on_hover_text("a new, empty model in this file (a test bench for a subsystem, a variant), edited next")
            .clicked()
        {
            let taken = wb.doc().models();
            let name = (1..)
                .map(|k| format!("Model{k}"))
                .find(|n| !taken.iter().any(|m| m.rsplit('.').next() == Some(n.as_str())))
                .unwrap_or_else(|| "Model1".into());
            if wb.edit(Change::Model, |d| d.add_model(&name)).is_ok() {
                wb.selection.clear();
                wb.fit_view();
            }
        }
        if ui.button("Fit").on_hover_text("the whole diagram in view").clicked() {
            wb.fit_view();
        }
        if ui
            .selectable_label(wb.show_bond_graph, "Bond graph")
            .on_hover_text("the model's bond graph with causality (SCAP) and its states next to the composer's; hover a component here or an element there to see both")
            .clicked()
        {
            wb.toggle_bond_graph();
        }
        ui.separator();
        ui.label("Start from:");
        let mut picked = None;
        let r = egui::ComboBox::from_id_salt("wb_scenario")
            .selected_text("a built-in scenario…")
            .show_ui(ui, |ui| {
                for &s in Scenario::ALL {
                    if ui.selectable_label(false, s.name()).on_hover_text(s.description()).clicked() {
                        picked = Some(s);
                    }
                }
            });
        r.response
            .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, "Start from"));
        if let Some(s) = picked {
            if let Err(e) = wb.open_scenario(s) {
                wb.messages.push(e);
            }
        }
        ui.separator();
        // where we are: the file's models, the edited one marked
        let current = wb.doc().class_path().to_string();
        let models = wb.doc().models();
        if models.len() > 1 {
            ui.label("Model:");
            let mut open = None;
            let r = egui::ComboBox::from_id_salt("wb_model").selected_text(&current).show_ui(ui, |ui| {
                for m in &models {
                    if ui.selectable_label(*m == current, m).clicked() {
                        open = Some(m.clone());
                    }
                }
            });
            r.response
                .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, "Model"));
            if let Some(m) = open {
                wb.open_class(&m);
            }
        } else {
            ui.label(format!("Model: {current}"));
        }
    });
    // its messages go to the status line (crate::ui), where they move nothing
}

/// "Versions": the autosaved versions of the file with their times, newest first; one picked
/// becomes the document (undoably).
fn versions_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    let mut picked = None;
    let n = wb.versions.0.len();
    let r = egui::ComboBox::from_id_salt("wb_versions")
        .selected_text(format!("Versions ({n})"))
        .height(400.0)
        .show_ui(ui, |ui| {
            if n == 0 {
                ui.weak("nothing autosaved yet: a version is kept a moment after each change");
            }
            for (i, v) in wb.versions.0.iter().enumerate().rev() {
                let label = format!("{} — {}", crate::app::autosave::format_time(v.saved_ms), v.summary);
                let r = ui.selectable_label(false, &label);
                r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, format!("restore version {}", i + 1)));
                if r.on_hover_text("restore this version (Undo brings back the current model)")
                    .clicked()
                {
                    picked = Some(i);
                }
            }
        });
    r.response
        .on_hover_text("restore a previous version: the last autosaved versions of this file, with their times")
        .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, "Versions"));
    if let Some(i) = picked {
        wb.restore_version(i).ok();
    }
}

/// The buttons of one palette group: drag one onto the canvas, or click to place it.
fn palette_group_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState, lib: Library) {
    for class in lib.classes() {
        let r = ui
            .add(egui::Button::new(class.short_name()).sense(egui::Sense::click_and_drag()))
            .on_hover_text(format!("{}\n{}", class.path, class.equations));
        r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, class.path));
        if r.drag_started() {
            r.dnd_set_drag_payload(PaletteItem(class));
        }
        if r.clicked() {
            let at = free_spot(wb);
            if let Ok(name) = wb.edit(Change::Model, |d| Ok(d.add(class, at))) {
                wb.selection = [name].into();
            }
        }
    }
}

/// The palette: every class of the table by domain, and the file's other models (subsystems).
fn palette_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    ui.heading("Library");
    ui.weak("drag onto the canvas, or click to place");
    for lib in Library::ALL {
        egui::CollapsingHeader::new(lib.title())
            .default_open(lib != Library::Connectors)
            .show(ui, |ui| {
                // wrapped: the whole library fits a window's height
                ui.horizontal_wrapped(|ui| palette_group_ui(ui, wb, lib));
            });
    }
    let current = wb.doc().class_path().to_string();
    let subs: Vec<String> = wb
        .doc()
        .models()
        .into_iter()
        .filter(|m| *m != current && !m.starts_with("Measbot."))
        .collect();
    if !subs.is_empty() {
        egui::CollapsingHeader::new("This file's models").default_open(true).show(ui, |ui| {
            for m in subs {
                let short = m.rsplit('.').next().unwrap_or(&m).to_string();
                let r = ui
                    .add(egui::Button::new(&short).sense(egui::Sense::click_and_drag()))
                    .on_hover_text(&m);
                if r.drag_started() {
                    r.dnd_set_drag_payload(SubsystemItem(m.clone()));
                }
                if r.clicked() {
                    let at = free_spot(wb);
                    if let Ok(name) = wb.edit(Change::Model, |d| d.add_instance(&m, at)) {
                        wb.selection = [name].into();
                    }
                }
            }
        });
    }
}

/// A place for a clicked palette item: the free spot nearest the view's centre
/// ([`measbot_sim::workbench::Document::free_spot`]), on the canvas's grid.
fn free_spot(wb: &WorkbenchState) -> [f64; 2] {
    let at = wb.doc().free_spot(wb.view.centre);
    [(at[0] / GRID).round() * GRID, (at[1] / GRID).round() * GRID]
}

fn keyboard(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    if ui.ctx().egui_wants_keyboard_input() {
        return;
    }
    let (undo, redo, delete, duplicate, rotate, flip, escape, nudge) = ui.input_mut(|i| {
        let redo = i.consume_key(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z)
            || i.consume_key(egui::Modifiers::COMMAND, egui::Key::Y);
        let undo = i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z);
        let delete = i.consume_key(egui::Modifiers::NONE, egui::Key::Delete) || i.consume_key(egui::Modifiers::NONE, egui::Key::Backspace);
        let duplicate = i.consume_key(egui::Modifiers::COMMAND, egui::Key::D);
        let rotate = i.consume_key(egui::Modifiers::NONE, egui::Key::R);
        let flip = i.consume_key(egui::Modifiers::NONE, egui::Key::F);
        let escape = i.consume_key(egui::Modifiers::NONE, egui::Key::Escape);
        let step = if i.modifiers.shift { 5.0 * GRID } else { GRID };
        let mut nudge = [0.0, 0.0];
        for (key, d) in [
            (egui::Key::ArrowLeft, [-step, 0.0]),
            (egui::Key::ArrowRight, [step, 0.0]),
            (egui::Key::ArrowUp, [0.0, step]),
            (egui::Key::ArrowDown, [0.0, -step]),
        ] {
            if i.key_pressed(key) {
                nudge = d;
            }
        }
        (undo, redo, delete, duplicate, rotate, flip, escape, nudge)
    });
    if undo {
        wb.undo();
    }
    if redo {
        wb.redo();
    }
    if delete {
        wb.delete_selection();
    }
    if duplicate {
        wb.duplicate_selection();
    }
    let names: Vec<String> = wb.selection.iter().cloned().collect();
    if rotate || flip {
        wb.edit(Change::Layout, |d| {
            for n in &names {
                if rotate {
                    d.rotate(n)?;
                } else {
                    d.flip(n)?;
                }
            }
            Ok(())
        })
        .ok();
    }
    if nudge != [0.0, 0.0] && !names.is_empty() {
        wb.edit(Change::Layout, |d| d.move_by(&names, nudge)).ok();
    }
    if escape {
        wb.selection.clear();
        wb.selected_wire = None;
    }
}
