//! The right-hand side of the workbench: the selected component's name and parameters (value
//! with unit, log slider, the data-sheet value with its derivation), and "Check model".

use crate::workbench::{Change, WorkbenchState};
use measbot_sim::params::fmt_num;
use measbot_sim::workbench::{datasheet, Kind, Severity, ShaftTest};

/// The selected component's panel, or a hint.
pub fn selection_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    class_window_ui(ui, wb);
    ui.heading("Component");
    if wb.selection.len() > 1 {
        ui.label(format!("{} components selected", wb.selection.len()));
        if ui.button("Make subsystem…").clicked() {
            wb.begin_subsystem();
        }
        return;
    }
    let Some(name) = wb.selection.iter().next().cloned() else {
        if let Some(w) = wb.selected_wire {
            if let Some(wire) = wb.doc().wires().into_iter().find(|x| x.index == w) {
                ui.label(format!("connect({}, {})", wire.a, wire.b));
                if ui.button("Delete connection").clicked() {
                    wb.delete_selection();
                }
            }
        } else {
            ui.weak("Select a component to see and set its parameters.");
            model_parameters_ui(ui, wb);
            every_parameter_ui(ui, wb);
        }
        return;
    };
    let Some(c) = wb.doc().component(&name) else { return };
    // name
    let key = format!("{name}#name");
    let mut text = wb.field_text.get(&key).cloned().unwrap_or_else(|| name.clone());
    ui.horizontal(|ui| {
        ui.label("Name:");
        let r = ui.add(egui::TextEdit::singleline(&mut text).desired_width(150.0));
        r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, "component name"));
        if r.lost_focus() && text != name {
            let new = text.trim().to_string();
            if wb.edit(Change::Model, |d| d.rename(&name, &new)).is_ok() {
                wb.selection = [new].into();
            }
            wb.field_text.remove(&key);
        } else if r.changed() {
            wb.field_text.insert(key.clone(), text.clone());
        }
    });
    ui.label(egui::RichText::new(&c.type_name).monospace().small());
    if let Kind::Table(class) = &c.kind {
        ui.label(egui::RichText::new(class.equations).small().weak());
    }
    ui.horizontal_wrapped(|ui| {
        if ui.button("⟲ Rotate").on_hover_text("90° counter-clockwise (R)").clicked() {
            wb.edit(Change::Layout, |d| d.rotate(&name)).ok();
        }
        if ui.button("↔ Flip").on_hover_text("mirror left–right (F)").clicked() {
            wb.edit(Change::Layout, |d| d.flip(&name)).ok();
        }
        if let Kind::Table(class) = &c.kind {
            class_buttons_ui(ui, wb, &name, class.path);
        }
        if let Kind::Subsystem(path) = &c.kind {
            if ui.button("Open subsystem").on_hover_text("or double-click it").clicked() {
                let path = path.clone();
                wb.open_class(&path);
            }
            if ui
                .button("Test alone with a load")
                .on_hover_text(
                    "a new model of the file: this subsystem, a step voltage across its pins, a data-sheet load on each flange (Task 3)",
                )
                .clicked()
            {
                let path = path.clone();
                if wb.edit(Change::Model, |d| d.add_test_bench(&path)).is_ok() {
                    wb.selection.clear();
                    wb.fit_view();
                }
            }
        }
    });
    ui.separator();
    if c.params.is_empty() {
        ui.weak("no parameters");
    }
    for p in &c.params {
        param_row(ui, wb, &c.name, &c.kind, p);
    }
}

/// "Open class" (the library class's Modelica source, read-only, in a window) and "Duplicate
/// as my class" (an editable copy in the student's package that the component then uses;
/// seed 000 §1.3) for library component `name` of class `path`.
fn class_buttons_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState, name: &str, path: &'static str) {
    let id = egui::Id::unique("wb_class_source");
    if ui
        .button("Open class")
        .on_hover_text(format!("the Modelica source of {path}"))
        .clicked()
    {
        let source = measbot_sim::compile::library_class_source(path);
        ui.data_mut(|d| d.insert_temp(id, (path, source)));
    }
    if ui
        .button("Duplicate as my class")
        .on_hover_text("copy the class into your package under a new name and use the copy here, to edit its equations (seed 000 §1.3)")
        .clicked()
    {
        duplicate_as_class(wb, name, path);
    }
}

/// Copies library component `name` as the student's class, then shows the copy in the Text view.
fn duplicate_as_class(wb: &mut WorkbenchState, name: &str, path: &str) {
    if let Ok(copy) = wb.edit(Change::Model, |d| d.duplicate_as_class(name)) {
        wb.messages.push(format!(
            "{copy}: your copy of {path}, used by {name} — edit its equations in the Text view; the library's class is unchanged"
        ));
        wb.show_text = true;
    }
}

/// The window "Open class" opened, while it is open (whatever is selected): the class's source
/// and, while its component is the selection, "Duplicate as my class".
fn class_window_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    let id = egui::Id::unique("wb_class_source");
    let Some((shown, source)) = ui.data(|d| d.get_temp::<(&'static str, Option<String>)>(id)) else {
        return;
    };
    let selected = (wb.selection.len() == 1)
        .then(|| wb.selection.iter().next().and_then(|n| wb.doc().component(n)))
        .flatten()
        .filter(|c| matches!(&c.kind, Kind::Table(t) if t.path == shown))
        .map(|c| c.name);
    let mut open = true;
    let mut copy_it = false;
    egui::Window::new(format!("Class {shown}"))
        .id(id.with("window"))
        .open(&mut open)
        .default_size([560.0, 420.0])
        .pivot(egui::Align2::CENTER_CENTER)
        .default_pos(ui.ctx().content_rect().center())
        .show(ui.ctx(), |ui| match source {
            Some(mut text) => {
                ui.horizontal(|ui| {
                    ui.weak("measbot's MSL 4.0 source, read-only:");
                    copy_it = selected.is_some() && ui.button("Duplicate as my class").clicked();
                });
                egui::ScrollArea::both().show(ui, |ui| {
                    let r = ui.add(
                        egui::TextEdit::multiline(&mut text)
                            .code_editor()
                            .interactive(false)
                            .desired_width(f32::INFINITY),
                    );
                    r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::MultilineTextInput, false, "class source"));
                });
            }
            None => {
                ui.label(format!(
                    "{shown} has no Modelica source in measbot's library (its equations are built in)"
                ));
            }
        });
    if !open || copy_it {
        ui.data_mut(|d| d.remove::<(&'static str, Option<String>)>(id));
    }
    if let Some(name) = selected.filter(|_| copy_it) {
        duplicate_as_class(wb, &name, shown);
    }
}

/// The model's own parameters (`parameter Real Rhalf = 0.8`): value, slider, and a field to
/// declare a new one.
fn model_parameters_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    ui.separator();
    ui.label(egui::RichText::new(format!("Parameters of {}", wb.doc().class_path())).strong());
    let params = wb.doc().model_parameters();
    if params.is_empty() {
        ui.weak("none declared: declare one below and use it in modifiers, e.g. R = 2*Rhalf");
    }
    for (name, value) in params {
        ui.horizontal(|ui| {
            ui.label(egui::RichText::new(&name).strong());
            match value {
                Ok(v) => {
                    let n = name.clone();
                    number_field(ui, wb, &format!("#model_parameter {name}"), &name, v, "", move |wb, x| {
                        wb.edit(Change::Model, |d| d.set_model_parameter(&n, x)).ok();
                    });
                    let label = format!("{name} slider");
                    let n = name.clone();
                    value_slider(ui, wb, &label, v, None, move |d, x| d.set_model_parameter(&n, x));
                }
                Err(e) => {
                    ui.colored_label(ui.visuals().error_fg_color, e);
                }
            }
        });
    }
    ui.horizontal(|ui| {
        let key = "#new_parameter";
        let mut text = wb.field_text.get(key).cloned().unwrap_or_default();
        let r = ui.add(egui::TextEdit::singleline(&mut text).hint_text("name = value").desired_width(140.0));
        r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, "new parameter"));
        if r.changed() {
            wb.field_text.insert(key.into(), text.clone());
        }
        if ui.button("Declare").clicked() || (r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter))) {
            match text.split_once('=').map(|(n, v)| (n.trim().to_string(), v)) {
                Some((n, v)) => match measbot_sim::quantity::read(&n, v, "") {
                    Ok(v) => {
                        if wb.edit(Change::Model, |d| d.add_model_parameter(&n, v)).is_ok() {
                            wb.field_text.remove(key);
                        }
                    }
                    Err(e) => wb.messages.push(e.to_string()),
                },
                None => wb.messages.push(format!("'{text}': write name = value, e.g. Rhalf = 0.8")),
            }
        }
    });
}

/// A log slider over three decades either side of the value (a linear one around 0), its
/// range fixed while it is dragged (kept in `wb.slider_ranges` until the value leaves it), a
/// drag one undo step; `set` applies a value. `expression`: the parameter's expression, which
/// the slider replaces by a number (said on hover).
fn value_slider(
    ui: &mut egui::Ui,
    wb: &mut WorkbenchState,
    label: &str,
    v: f64,
    expression: Option<&str>,
    set: impl Fn(&mut measbot_sim::workbench::Document, f64) -> Result<(), measbot_sim::workbench::EditError>,
) {
    let range = match wb.slider_ranges.get(label) {
        Some(&(lo, hi, log)) if lo <= v && v <= hi => (lo, hi, log),
        _ => {
            let r = if v > 0.0 {
                (v / 1e3, v * 1e3, true)
            } else if v < 0.0 {
                (v * 1e3, v / 1e3, true)
            } else {
                (-1.0, 1.0, false)
            };
            wb.slider_ranges.insert(label.to_string(), r);
            r
        }
    };
    let mut x = v;
    let r = ui.add(egui::Slider::new(&mut x, range.0..=range.1).logarithmic(range.2).show_value(false));
    r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Slider, true, label));
    let r = match expression {
        Some(e) if modelica_number(e).is_none() => r.on_hover_text(format!("moving the slider writes a number in place of {e}")),
        _ => r,
    };
    if r.drag_started() {
        wb.editor.checkpoint();
    }
    if r.changed() && x != v {
        if r.dragged() {
            wb.edit_in_place(Change::Model, |d| set(d, x)).ok();
        } else {
            wb.edit(Change::Model, |d| set(d, x)).ok();
        }
    }
    if r.drag_stopped() {
        wb.editor.drop_empty_checkpoint();
    }
}

/// The number a parameter's text is, if it is a plain number.
fn modelica_number(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok()
}

/// Every component's parameters, each with its slider, one section per component.
fn every_parameter_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    let comps = wb.doc().components();
    if comps.iter().all(|c| c.params.is_empty()) {
        return;
    }
    ui.separator();
    egui::CollapsingHeader::new("Every component's parameters")
        .default_open(false)
        .show(ui, |ui| {
            for c in comps.iter().filter(|c| !c.params.is_empty()) {
                egui::CollapsingHeader::new(format!("{} ({})", c.name, c.class_name()))
                    .id_salt(("every_param", &c.name))
                    .show(ui, |ui| {
                        for p in &c.params {
                            param_row(ui, wb, &c.name, &c.kind, p);
                        }
                    });
            }
        });
}

fn param_row(ui: &mut egui::Ui, wb: &mut WorkbenchState, comp: &str, kind: &Kind, p: &measbot_sim::workbench::ParamView) {
    let key = format!("{comp}.{}", p.name);
    ui.horizontal(|ui| {
        ui.label(egui::RichText::new(&p.name).strong());
        let shown = match (&p.text, &p.value) {
            (Some(t), _) => t.clone(),
            (None, Ok(v)) => fmt_num(*v),
            (None, Err(_)) => String::new(),
        };
        let mut text = wb.field_text.get(&key).cloned().unwrap_or(shown);
        let r = ui.add(egui::TextEdit::singleline(&mut text).desired_width(110.0));
        let label = key.clone();
        r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, &label));
        if r.changed() {
            wb.field_text.insert(key.clone(), text.clone());
        }
        let enter = r.lost_focus() || ui.input(|i| i.key_pressed(egui::Key::Enter)) && r.has_focus();
        if enter && wb.field_text.contains_key(&key) {
            apply_param_text(wb, comp, &p.name, &p.unit, text.trim());
            wb.field_text.remove(&key);
        }
        ui.label(measbot_sim::modelica::msl::pretty_unit(&p.unit));
        if p.text.is_some()
            && ui
                .small_button("default")
                .on_hover_text("remove the modifier: the class's default applies")
                .clicked()
        {
            wb.edit(Change::Model, |d| {
                d.reset_param(comp, &p.name);
                Ok(())
            })
            .ok();
        }
    });
    match (&p.elements, &p.value) {
        (Some(Ok(elements)), _) => {
            let list: Vec<String> = elements.iter().map(|v| fmt_num(*v)).collect();
            ui.weak(format!(
                "{{{}}}: coefficients from the highest power of s down (2·s + 3 is {{2, 3}})",
                list.join(", ")
            ));
        }
        (Some(Err(e)), _) => {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
        (None, Ok(v)) => {
            let label = format!("{key} slider");
            let (c, n) = (comp.to_string(), p.name.clone());
            value_slider(ui, wb, &label, *v, p.text.as_deref(), move |d, x| d.set_param(&c, &n, x));
        }
        (None, Err(e)) => {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
    }
    if let Kind::Table(class) = kind {
        let options = datasheet::suggestions(class, &p.name);
        if !options.is_empty() {
            ui.horizontal_wrapped(|ui| {
                ui.weak("data sheet:");
                for o in options {
                    let r = ui
                        .small_button(format!("{} = {} {}", o.symbol, fmt_num(o.value), o.unit))
                        .on_hover_text(format!("{} ({})\n{}\nsource: {}", o.meaning, o.key, o.derivation, o.source));
                    if r.clicked() {
                        wb.edit(Change::Model, |d| d.set_param(comp, &p.name, o.value)).ok();
                    }
                }
            });
        }
    }
    ui.add_space(4.0);
}

/// Applies the text typed into parameter `param` of `comp` (unit `unit`): a number as every
/// field reads it ([`measbot_sim::quantity::read`]: `3.39 mH`, `1,5`), or else a Modelica
/// expression (`2*Rhalf`). A number that overflows, or a number with a wrong unit that is no
/// expression either, is refused with the one message naming the field.
fn apply_param_text(wb: &mut WorkbenchState, comp: &str, param: &str, unit: &str, text: &str) {
    use measbot_sim::quantity::{read, Refusal};
    let field = format!("{comp}.{param}");
    match read(&field, text, unit) {
        Ok(v) => {
            wb.edit(Change::Model, |d| d.set_param(comp, param, v)).ok();
        }
        Err(e) if e.refusal == Refusal::NotFinite => wb.messages.push(e.to_string()),
        Err(e) => {
            if measbot_sim::modelica::parse_expression(text).is_ok() {
                // the edit's own refusal (an unknown name, an array) goes to the messages
                wb.edit(Change::Model, |d| d.set_param_text(comp, param, text)).ok();
            } else {
                wb.messages.push(e.to_string());
            }
        }
    }
}

/// A number field over `value` [`unit`] under `key` in `wb.field_text` until Enter or focus
/// leaves it, then read by the one reader and handed to `set`; `label` is its accessible name.
/// A refusal goes to the messages.
fn number_field(
    ui: &mut egui::Ui,
    wb: &mut WorkbenchState,
    key: &str,
    label: &str,
    value: f64,
    unit: &str,
    set: impl FnOnce(&mut WorkbenchState, f64),
) {
    let mut text = wb.field_text.get(key).cloned().unwrap_or_else(|| fmt_num(value));
    let r = ui.add(egui::TextEdit::singleline(&mut text).desired_width(90.0));
    r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, label));
    if r.changed() {
        wb.field_text.insert(key.to_string(), text.clone());
    }
    if r.lost_focus() && wb.field_text.contains_key(key) {
        match measbot_sim::quantity::read(label, &text, unit) {
            Ok(v) => set(wb, v),
            Err(e) => wb.messages.push(e.to_string()),
        }
        wb.field_text.remove(key);
    }
}

/// What the equation compiler made of a model the importer does not map: its states, the
/// index reduction and what it assumed.
fn compiled_ui(ui: &mut egui::Ui, compiled: &measbot_sim::compile::CompiledModel) {
    let report = &compiled.check;
    let small = |ui: &mut egui::Ui, text: &str| {
        ui.add(egui::Label::new(egui::RichText::new(text).small().weak()).wrap());
    };
    let count = match report.states.len() {
        1 => "1 state".to_string(),
        n => format!("{n} states"),
    };
    ui.label(egui::RichText::new(format!("compiled from its equations: {count}")).strong())
        .on_hover_text("flattened (extends, modifiers, connection sets), aliases removed, index reduced (Pantelides, dummy derivatives), sorted into blocks (BLT) — the states are what that chose");
    small(
        ui,
        &format!(
            "{} equations, {} unknowns; {} trivial equations removed by alias elimination",
            report.equations, report.unknowns, report.trivial_equations
        ),
    );
    for s in &report.states {
        ui.label(measbot_sim::signals::with_unit(&s.name, &s.unit)).on_hover_text(&s.reason);
        small(ui, &s.reason);
    }
    if report.clock_state {
        ui.label("time")
            .on_hover_text("time appears in the equations other than compared with a constant: it is integrated too");
    }
    for r in &report.index_reductions {
        small(ui, &format!("index reduction: {r}"));
    }
    for b in &report.loops {
        let how = match b.kind {
            measbot_sim::compile::check::BlockKind::LinearLoop => "linear algebraic loop (LU)",
            measbot_sim::compile::check::BlockKind::NonlinearLoop => "nonlinear algebraic loop (Newton)",
            _ => "nonlinear equation (Newton)",
        };
        small(ui, &format!("{how}: {}", b.unknowns.join(", ")));
    }
    for n in &report.notes {
        small(ui, n);
    }
}

/// "Check model": the counts, the states and why, every problem naming its component.
pub fn check_ui(ui: &mut egui::Ui, wb: &WorkbenchState) {
    ui.heading("Check model");
    let c = &wb.check;
    if c.is_ok() {
        ui.label(format!("✔ simulates: balanced, {} equations for {} unknowns at the connectors", c.equations, c.unknowns))
            .on_hover_text("a potential and a flow per port; one equation per port from its component (every MSL component is balanced) and, per connection set of k ports, k − 1 equal potentials and one flow sum");
    } else {
        ui.colored_label(ui.visuals().error_fg_color, "✖ cannot be simulated as it is");
    }
    for f in &c.findings {
        let colour = match f.severity {
            Severity::Error => ui.visuals().error_fg_color,
            Severity::Warning => ui.visuals().warn_fg_color,
        };
        let text = if f.element.is_empty() {
            f.text.clone()
        } else {
            format!("{}: {}", f.element, f.text)
        };
        ui.add(egui::Label::new(egui::RichText::new(text).color(colour)).wrap());
    }
    if let Some(compiled) = &c.compiled {
        compiled_ui(ui, compiled);
    }
    if !c.states.is_empty() {
        ui.label(egui::RichText::new(format!("{} states", c.states.len())).strong());
        for s in &c.states {
            ui.label(measbot_sim::signals::with_unit(&s.name, s.unit)).on_hover_text(&s.reason);
            ui.add(egui::Label::new(egui::RichText::new(&s.reason).small().weak()).wrap());
        }
    }
    if let Some(run) = wb.shown_run() {
        ui.separator();
        time_constants_ui(ui, wb.shaft_test, run);
    }
    if let Some(run) = &wb.run {
        ui.separator();
        // secondary: the poles are not the lab's τe and τm, the 63.2 % times above are; of the
        // experiment shown, as those are
        let (poles, of) = match wb.shown_run() {
            Some(shown) if wb.shaft_test != ShaftTest::AsBuilt => (&shown.poles, format!(" of the {} experiment", wb.shaft_test.label())),
            _ => (&run.poles, String::new()),
        };
        let stale = if wb.stale { "; stale: of the last good model" } else { "" };
        ui.add(egui::Label::new(format!("Poles of the linearised model{of}, 1/|pole| (not the lab's τ{stale})")).wrap());
        // how poles differ from Task 1's τe and τm: for the motor measbot maps, not a model of equations
        if c.compiled.is_none() {
            ui.add(egui::Label::new(egui::RichText::new(measbot_sim::workbench::POLES_VS_LAB).small().weak()).wrap());
        }
        if poles.is_empty() {
            ui.weak("no dynamic state");
        }
        for p in poles {
            ui.add(egui::Label::new(egui::RichText::new(p.describe()).small()).wrap());
        }
        ui.separator();
        ui.label(egui::RichText::new("Data-sheet limits that apply (Task 9)").strong())
            .on_hover_text("the motor's on the only RotationalEMF and source, the belt's on a spring named belt…, the travel on the Mass named arm (or the only Mass)");
        if run.limits.is_empty() {
            ui.weak("none: the model has no RotationalEMF, source, belt spring or arm mass to check");
        }
        for (var, l) in &run.limits {
            let text = format!("{} ({var}): {}", l.description, l.outcome_text());
            if l.exceeded {
                ui.add(egui::Label::new(egui::RichText::new(format!("⚠ {text}")).color(ui.visuals().warn_fg_color)).wrap());
            } else {
                ui.add(egui::Label::new(egui::RichText::new(format!("ok: {text}")).small()).wrap());
            }
        }
    }
    match &wb.state_space {
        Some(Ok(ss)) => {
            ui.separator();
            egui::CollapsingHeader::new("State space (Preparation 1)")
                .id_salt("wb_state_space")
                .show(ui, |ui| {
                    let shown: Vec<&str> = wb.outputs.iter().map(String::as_str).collect();
                    crate::ui::state_space::show(ui, ss, &shown);
                });
        }
        Some(Err(e)) if wb.check.is_ok() => {
            ui.separator();
            ui.weak(format!("State space: {e}"));
        }
        _ => {}
    }
}

/// A time in ms below a second, else in s (`14.800393 ms`, `1.2 s`).
fn time_text(t_s: f64) -> String {
    if t_s < 1.0 {
        format!("{} ms", fmt_num(t_s * 1e3))
    } else {
        format!("{} s", fmt_num(t_s))
    }
}

/// The time constants as the lab (Task 1) defines them, first and large: the 63.2 % time of
/// the experiment's current (τe, shaft held) or speed (τm, shaft free), then the 63.2 % times of
/// the other plotted steps of `run`, the run of experiment `test`.
fn time_constants_ui(ui: &mut egui::Ui, test: ShaftTest, run: &measbot_sim::workbench::WorkbenchRun) {
    ui.label(egui::RichText::new("Time constants: 63.2 % times of the step responses").strong());
    let lab = run.lab_time_constant(test);
    if let Some((symbol, s, t63)) = lab.and_then(|(symbol, s)| s.t63_s.map(|t63| (symbol, s, t63))) {
        ui.label(egui::RichText::new(format!("{symbol} = {}", time_text(t63))).size(20.0).strong())
            .on_hover_text(measbot_sim::workbench::POLES_VS_LAB);
        if !s.settled {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                format!("{} is not at rest at the end of the run: run longer for {symbol}", s.variable),
            );
        }
        ui.add(
            egui::Label::new(
                egui::RichText::new(format!(
                    "the lab's {symbol}: the 63.2 % time of {} in the {} experiment",
                    s.variable,
                    test.label()
                ))
                .small(),
            )
            .wrap(),
        );
    }
    let others: Vec<&measbot_sim::workbench::StepReadout> = run
        .steps
        .iter()
        .filter(|s| s.t63_s.is_some() && s.settled && lab.is_none_or(|(_, l)| l.variable != s.variable))
        .collect();
    for s in &others {
        if let Some(t63) = s.t63_s {
            ui.label(egui::RichText::new(format!("63.2 % time of {}: {}", s.variable, time_text(t63))).strong());
        }
    }
    if lab.is_none() && others.is_empty() {
        ui.weak("no settled step response among the plotted variables: plot the current (τe) or the speed (τm), or run longer");
    }
    if test == ShaftTest::AsBuilt {
        ui.add(
            egui::Label::new(
                egui::RichText::new(
                    "the lab's τe is the current's 63.2 % time with the shaft held, τm the speed's with the shaft free: choose the locked-rotor or free-shaft experiment under the diagram",
                )
                .small()
                .weak(),
            )
            .wrap(),
        );
    }
}
