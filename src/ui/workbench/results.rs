//! The workbench's results: the experiment, which variables to plot, the plots (live,
//! baselines dashed, the compared built-in scenario dotted) and the comparison's largest
//! difference per signal.

use crate::figures::{workbench_key, FigureAction};
use crate::ui::plots::{baseline_colour, figure_buttons, legend_entry, time_plot, TimePlot, Trace, TraceStyle, LIVE_COLOUR};
use crate::workbench::{Change, CompareTarget, WorkbenchState};
use egui::Color32;
use measbot_sim::params::fmt_num;
use measbot_sim::scenario::Scenario;
use measbot_sim::workbench::{ShaftTest, WorkbenchRun, POLES_VS_LAB};

/// The reference's colour in the plots.
pub const REFERENCE_COLOUR: Color32 = crate::ui::plots::colour(measbot_sim::report::figure::REFERENCE_RGB);

/// The experiment's fields and the comparison picker.
pub fn controls_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    // the experiments transform measbot's elements: a model compiled from its equations has none
    if wb.check.compiled.is_none() {
        shaft_test_ui(ui, wb);
    }
    ui.horizontal_wrapped(|ui| {
        let (stop, interval) = wb.doc().experiment();
        for (label, key, value) in [("Stop time", "#stop", stop), ("Interval", "#interval", interval)] {
            ui.label(format!("{label}:"));
            let mut text = wb.field_text.get(key).cloned().unwrap_or_else(|| fmt_num(value));
            let r = ui.add(egui::TextEdit::singleline(&mut text).desired_width(60.0));
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, label));
            if r.changed() {
                wb.field_text.insert(key.into(), text.clone());
            }
            if r.lost_focus() && wb.field_text.contains_key(key) {
                match measbot_sim::quantity::read(label, &text, "s") {
                    Ok(v) => {
                        let (s, i) = if key == "#stop" { (v, interval) } else { (stop, v) };
                        wb.edit(Change::Model, |d| d.set_experiment(s, i)).ok();
                    }
                    Err(e) => wb.messages.push(e.to_string()),
                }
                wb.field_text.remove(key);
            }
            ui.label("s");
        }
        ui.separator();
        ui.label("Compare with:");
        let current = wb.compare_with.clone();
        let mut picked = None;
        let this_model = wb.doc().class_path().to_string();
        let others: Vec<String> = wb
            .doc()
            .models()
            .into_iter()
            .filter(|m| *m != this_model && !m.starts_with("Measbot."))
            .collect();
        let r = egui::ComboBox::from_id_salt("wb_compare")
            .selected_text(current.as_ref().map_or("—".to_string(), |s| s.name()))
            .show_ui(ui, |ui| {
                if ui.selectable_label(current.is_none(), "—").clicked() {
                    picked = Some(None);
                }
                for m in others {
                    let target = CompareTarget::Model(m.clone());
                    let chosen = current.as_ref() == Some(&target);
                    if ui.selectable_label(chosen, format!("this file: {m}")).clicked() {
                        picked = Some(Some(target));
                    }
                }
                for &s in Scenario::ALL {
                    let target = CompareTarget::Scenario(s);
                    if ui.selectable_label(current.as_ref() == Some(&target), s.name()).clicked() {
                        picked = Some(Some(target));
                    }
                }
            });
        r.response
            .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, "Compare with"));
        if let Some(p) = picked {
            wb.set_compare(p);
        }
        // the student's build path: their subsystem against measbot's, on one test bench
        if wb.is_build_package()
            && ui
                .button("Compare part with measbot's")
                .on_hover_text(
                    "your motor, belt or screw and arm alone on a test bench, against measbot's on the same bench (until the next change)",
                )
                .clicked()
        {
            wb.compare_part_with_measbots();
        }
        if ui
            .button("Pin baseline")
            .on_hover_text("keep this run to compare later ones with (dashed)")
            .clicked()
        {
            wb.pin();
        }
        if !wb.pinned.is_empty() && ui.button("Clear baselines").clicked() {
            wb.pinned.clear();
        }
    });
    // variables
    ui.horizontal_wrapped(|ui| {
        ui.label("Plot:");
        let shown = wb.shown_variables();
        let mut remove = None;
        for v in &shown {
            if ui.small_button(format!("{v} ✖")).on_hover_text("stop plotting it").clicked() {
                remove = Some(v.clone());
            }
        }
        let mut add = None;
        let r = egui::ComboBox::from_id_salt("wb_add_variable")
            .selected_text("add variable…")
            .height(300.0)
            .show_ui(ui, |ui| {
                for v in &wb.variables {
                    if !shown.contains(v) && ui.selectable_label(false, v).clicked() {
                        add = Some(v.clone());
                    }
                }
            });
        r.response
            .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::ComboBox, true, "add variable"));
        if let Some(v) = remove {
            wb.outputs = shown.iter().filter(|x| **x != v).cloned().collect();
            if wb.outputs.is_empty() {
                wb.outputs = vec![v.clone()];
                wb.messages.push("at least one variable stays plotted".into());
            }
            wb.update();
        }
        if let Some(v) = add {
            wb.outputs = shown;
            wb.outputs.push(v);
            wb.update();
        }
    });
    if !wb.comparison.is_empty() {
        let s = wb.compare_with.as_ref().map_or(String::new(), |s| s.name());
        ui.label(egui::RichText::new(format!("Largest difference from {s}:")).strong());
        for c in &wb.comparison {
            let rel = if c.reference_peak > 0.0 {
                c.largest_difference / c.reference_peak * 100.0
            } else {
                0.0
            };
            ui.label(format!(
                "{} vs {}: {} {} ({} % of its peak {} {})",
                c.ours,
                c.theirs,
                fmt_num(c.largest_difference),
                c.unit,
                fmt_num(rel),
                fmt_num(c.reference_peak),
                c.unit
            ));
        }
    } else if let Some(s) = &wb.compare_with {
        ui.weak(format!(
            "no variable of this model matches one of {} (same name, or the only component of its class in both)",
            s.name()
        ));
    }
}

/// Task 1's experiment switch: the model as built, the shaft held, the shaft free; the chosen
/// experiment's poles and why there is no run.
fn shaft_test_ui(ui: &mut egui::Ui, wb: &mut WorkbenchState) {
    wb.refresh_shaft_test();
    ui.horizontal_wrapped(|ui| {
        ui.label("Task 1 experiment:");
        for t in ShaftTest::ALL {
            let r = ui.selectable_label(wb.shaft_test == t, t.label()).on_hover_text(t.explanation());
            r.widget_info(|| egui::WidgetInfo::selected(egui::accesskit::Role::Button, true, wb.shaft_test == t, t.label()));
            if r.clicked() && wb.shaft_test != t {
                wb.set_shaft_test(t);
            }
        }
    });
    if wb.shaft_test == ShaftTest::AsBuilt {
        return;
    }
    ui.add(
        egui::Label::new(
            egui::RichText::new(format!("{} — your diagram stays as it is", wb.shaft_test.explanation()))
                .small()
                .weak(),
        )
        .wrap(),
    );
    match &wb.shaft_run {
        Some((_, Ok(run))) => {
            // the lab's τ first and large; the poles after it, small, as what they are
            match run
                .lab_time_constant(wb.shaft_test)
                .and_then(|(symbol, s)| s.t63_s.map(|t63| (symbol, s, t63)))
            {
                Some((symbol, s, t63)) => {
                    let unsettled = if s.settled {
                        ""
                    } else {
                        " — not at rest at the end of the run: run longer"
                    };
                    ui.label(
                        egui::RichText::new(format!(
                            "{symbol} = {} ms (the 63.2 % time of {}, the lab's {symbol}){unsettled}",
                            fmt_num(t63 * 1e3),
                            s.variable
                        ))
                        .size(16.0)
                        .strong(),
                    );
                }
                None => {
                    let (symbol, unit) = wb.shaft_test.lab_time_constant().unwrap_or(("τ", ""));
                    ui.weak(format!("plot a variable in {unit} to read {symbol} (its 63.2 % time)"));
                }
            }
            let poles: Vec<String> = run.poles.iter().map(|p| p.describe()).collect();
            ui.add(
                egui::Label::new(
                    egui::RichText::new(format!(
                        "poles of this experiment, 1/|pole| (not the lab's τ): {}",
                        poles.join("; ")
                    ))
                    .small()
                    .weak(),
                )
                .wrap(),
            )
            .on_hover_text(POLES_VS_LAB);
        }
        Some((_, Err(e))) => {
            ui.add(egui::Label::new(egui::RichText::new(e).color(ui.visuals().error_fg_color)).wrap());
        }
        None => {}
    }
}

/// The step response of variable `name` of `run` in words: the 63.2 % and rise times, and the
/// scenarios' step metrics (peak, overshoot, settling).
fn step_readout_ui(ui: &mut egui::Ui, run: &WorkbenchRun, name: &str) {
    let Some(s) = run.steps.iter().find(|s| s.variable == name) else {
        return;
    };
    ui.add(egui::Label::new(egui::RichText::new(s.describe()).small()).wrap());
    if let (Some(m), Some(_)) = (&s.metrics, s.t63_s) {
        ui.add(egui::Label::new(egui::RichText::new(m.summary()).small().weak()).wrap());
    }
}

/// What the plots' buttons asked for in one frame and their visible ranges, carried out by
/// [`PlotRequests::apply`] once the workbench is no longer borrowed.
#[derive(Default)]
pub struct PlotRequests {
    actions: Vec<(String, FigureAction)>,
    ranges: Vec<(String, Option<(f64, f64)>)>,
}

impl PlotRequests {
    /// Carries out the requests on the app state.
    pub fn apply(self, state: &mut crate::state::AppState) {
        crate::ui::plots::record_ranges(state, self.ranges);
        for (key, a) in self.actions {
            state.figure_action(&key, a);
        }
    }
}

/// The plots of the last good run; `marks` are the plots marked for the report.
pub fn plots_ui(ui: &mut egui::Ui, wb: &WorkbenchState, marks: &[String], requests: &mut PlotRequests) {
    let Some(run) = wb.shown_run() else {
        if wb.shaft_test == ShaftTest::AsBuilt {
            ui.weak("nothing simulated yet: build a model that checks");
        } else {
            ui.weak(format!(
                "no {} run: see the message under the experiment switch",
                wb.shaft_test.label()
            ));
        }
        return;
    };
    if wb.stale {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "⚠ stale: the model has problems now; these are the last good model's results",
        );
    }
    let sim = &run.simulation;
    let n = sim.channels.len().max(1);
    let h = ((ui.available_height() - 4.0) / n as f32 - 30.0).max(120.0);
    let group = egui::Id::unique("workbench time axis");
    let t_end = sim.times.last().copied().unwrap_or(1.0);
    egui::ScrollArea::vertical().id_salt("wb_plots").show(ui, |ui| {
        for ch in &sim.channels {
            let unit = ch.unit;
            // the comparison is of the model as built, on its samples
            let reference = wb
                .comparison
                .iter()
                .find(|c| c.ours == ch.name && wb.shaft_test == ShaftTest::AsBuilt);
            ui.horizontal_wrapped(|ui| {
                ui.strong(measbot_sim::signals::with_unit(&ch.name, unit));
                legend_entry(ui, LIVE_COLOUR, false, "live");
                for (i, (label, base)) in wb.pinned.iter().enumerate() {
                    if base.channels.iter().any(|c| c.name == ch.name) {
                        legend_entry(ui, baseline_colour(i), true, &format!("baseline {}: {label}", i + 1));
                    }
                }
                if let (Some(r), Some(s)) = (reference, &wb.compare_with) {
                    legend_entry(ui, REFERENCE_COLOUR, true, &format!("{}: {}", s.name(), r.theirs));
                }
                let key = workbench_key(&ch.name);
                if let Some(a) = figure_buttons(ui, &ch.name, marks.contains(&key)) {
                    requests.actions.push((key, a));
                }
            });
            step_readout_ui(ui, run, &ch.name);
            let mut traces = Vec::new();
            for (i, (label, base)) in wb.pinned.iter().enumerate() {
                if let Some(b) = base.channels.iter().find(|c| c.name == ch.name) {
                    traces.push(Trace {
                        name: format!("baseline {}: {label}", i + 1),
                        times: &base.times,
                        values: &b.values,
                        style: TraceStyle::Baseline(i),
                        cache: None,
                    });
                }
            }
            if let Some(r) = reference {
                let name = wb.compare_with.as_ref().map_or("reference".to_string(), |s| s.name());
                traces.push(Trace {
                    name: format!("{name}: {}", r.theirs),
                    times: &sim.times,
                    values: &r.reference,
                    style: TraceStyle::Reference(REFERENCE_COLOUR),
                    cache: None,
                });
            }
            traces.push(Trace {
                name: format!("{} (live)", ch.name),
                times: &sim.times,
                values: &ch.values,
                style: TraceStyle::Live,
                cache: None,
            });
            // the 63.2 % point of the step response, on the trace
            let t63 = run.steps.iter().find(|s| s.variable == ch.name).and_then(|s| {
                s.t63_s
                    .map(|t| (s.step_time_s + t, s.initial + (1.0 - (-1.0f64).exp()) * (s.final_value - s.initial)))
            });
            let out = time_plot(
                ui,
                TimePlot {
                    id: egui::Id::unique(("wb_plot", &ch.name)),
                    what: &ch.name,
                    unit,
                    height: h,
                    group,
                    t_end,
                    traces,
                    cursor: None,
                    limits: Vec::new(),
                    shaded: None,
                    t63,
                },
            );
            requests.ranges.push((workbench_key(&ch.name), out.range));
        }
    });
}
