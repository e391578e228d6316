//! The Lab mode: the guide on the left (every step of both lab texts in the lab's order, a
//! button that sets each up, the student's answer, number fields checked against measbot's
//! values, derivations and the "why" on request, the static laws where a step asks for them),
//! the current run's schematic and plots on the right.

use crate::state::{AppState, Request};
use measbot_sim::lab::{figures as lab_figures, friction, Figure as LabFigure, Guide, Setup, Step, Target, Verdict};
use measbot_sim::params::fmt_num;

/// What the student asked for while the guide was drawn (applied after drawing).
enum Action {
    Setup(Option<String>, Setup),
    Task10,
}

const ACCEPTED: egui::Color32 = egui::Color32::from_rgb(60, 170, 90);

/// Draws the Lab mode into the window of width `width`.
pub fn show(ui: &mut egui::Ui, state: &mut AppState, width: f32) {
    let guide = state.lab.take_guide();
    let mut actions = Vec::new();
    let side = egui::Frame::side_top_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
    if width < super::NARROW_WIDTH {
        egui::CentralPanel::default().frame(side).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| guide_ui(ui, state, &guide, &mut actions));
        });
    } else {
        let w = guide_width(width);
        egui::Panel::left("lab_guide").frame(side).exact_size(w).show(ui, |ui| {
            let inner = ui.available_width();
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.set_max_width(inner);
                guide_ui(ui, state, &guide, &mut actions)
            });
        });
        let centre = egui::Frame::central_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
        egui::CentralPanel::default().frame(centre).show(ui, |ui| super::centre(ui, state));
    }
    state.lab.put_guide(guide);
    apply(state, actions);
}

fn apply(state: &mut AppState, actions: Vec<Action>) {
    for a in actions {
        match a {
            Action::Setup(id, setup) => state.lab_setup(id.as_deref(), &setup),
            Action::Task10 => state.lab.compute_task10(),
        }
    }
}

/// Draws the step set up last (its number and title, then everything the guide shows for it:
/// question, setup button, checks, answer) into a narrow panel beside what the step opened;
/// false when no step was set up (or the guide could not be built).
pub fn current_step(ui: &mut egui::Ui, state: &mut AppState) -> bool {
    let guide = state.lab.take_guide();
    let mut actions = Vec::new();
    let step = guide
        .as_ref()
        .ok()
        .zip(state.lab.current.clone())
        .and_then(|(g, id)| g.step(&id).map(|s| (g, s)));
    let shown = step.is_some();
    if let Some((g, step)) = step {
        ui.strong(format!("{} — {}", step.number, step.title));
        step_ui(ui, state, g, step, &mut actions);
    }
    state.lab.put_guide(guide);
    apply(state, actions);
    shown
}

/// Width of the guide panel in a window `width` wide [px].
pub fn guide_width(width: f32) -> f32 {
    (width * 0.48).clamp(420.0, 640.0)
}

fn guide_ui(ui: &mut egui::Ui, state: &mut AppState, guide: &Result<Guide, String>, actions: &mut Vec<Action>) {
    ui.heading("Lab guide");
    let guide = match guide {
        Ok(g) => g,
        Err(e) => {
            ui.colored_label(ui.visuals().error_fg_color, format!("The guide could not be built: {e}"));
            return;
        }
    };
    ui.label(
        "Start here. The steps follow both lab texts: seed 000 (the OpenModelica edition: Preparations 1–9, Tasks 1–12) and, marked 001, the earlier edition's preparations and exercises of Sessions 1 and 2. For each step: press its button to set it up, write your answer, type the numbers it asks for (with their unit, e.g. 2.95 ms) and measbot checks them. Your answers are kept on this device across reloads.",
    );
    let checks: Vec<_> = guide.checks().collect();
    let accepted = checks
        .iter()
        .filter(|c| {
            c.check(state.lab.answers.numbers.get(c.id).map_or("", |s| s.as_str()))
                .is_accepted()
        })
        .count();
    let answered = guide
        .steps
        .iter()
        .filter(|s| state.lab.answers.text.get(s.id).is_some_and(|t| !t.trim().is_empty()))
        .count();
    ui.label(
        egui::RichText::new(format!(
            "{answered} of {} steps answered · {accepted} of {} numbers accepted",
            guide.steps.len(),
            checks.len()
        ))
        .strong(),
    );
    if ui
        .button("Report")
        .on_hover_text("one HTML file to hand in (prints cleanly): these steps with your answers and the checked numbers, the current run's parameters changed from the data sheet, the plots marked \"report\", modes and time constants")
        .clicked()
    {
        state.requests.push(Request::SaveReport);
    }
    let mut part = "";
    for (k, step) in guide.steps.iter().enumerate() {
        if step.part != part {
            part = step.part;
            ui.add_space(6.0);
            ui.heading(match part {
                "Motor" => "Motor — 000 §2.1 · 001 Session 1",
                _ => "Whole robot — 000 §2.2 · 001 Session 2",
            });
        }
        let current = state.lab.current.as_deref() == Some(step.id);
        egui::CollapsingHeader::new(format!("{} — {}", step.number, step.title))
            .id_salt(("lab step", step.id))
            .default_open(k == 0 || current)
            .show(ui, |ui| step_ui(ui, state, guide, step, actions));
    }
}

fn step_ui(ui: &mut egui::Ui, state: &mut AppState, guide: &Guide, step: &Step, actions: &mut Vec<Action>) {
    ui.label(step.question);
    ui.label(egui::RichText::new(format!("In measbot: {}", step.in_measbot)).weak());
    let label = step.setup.label();
    if ui
        .button(&label)
        .on_hover_text(match step.setup.target {
            Target::Lab => "opens the run beside the guide",
            Target::Scenarios => "opens the Scenarios mode (sliders and analysis); come back with the Lab tab",
            Target::Workbench => "opens the diagram in the workbench; come back with the Lab tab",
            Target::BondGraph => "opens the run and its bond graph beside the guide",
            Target::SolverComparison => "opens the Scenarios mode with the solver comparison (analysis panel, Solver)",
            Target::Build(_) => "opens your own model in the workbench — your earlier steps are kept, only what this step needs is added; come back with the Lab tab",
            Target::Measbots(_) => "opens measbot's finished model in the workbench; your own comes back with the step's button (or Undo)",
        })
        .clicked()
    {
        actions.push(Action::Setup(Some(step.id.to_string()), step.setup));
    }
    match step.figure {
        Some(LabFigure::SpringLaws) => spring_figure(ui, state),
        Some(LabFigure::InductorLaws) => inductor_figure(ui, state),
        Some(LabFigure::MotorFriction) => friction_figure(ui, state),
        None => {}
    }
    for c in &step.checks {
        let mut text = state.lab.answers.numbers.get(c.id).cloned().unwrap_or_default();
        let field_label = format!("{} [{}]", c.quantity, c.unit);
        ui.horizontal_wrapped(|ui| {
            ui.label(c.quantity);
            let r = ui.add(
                egui::TextEdit::singleline(&mut text)
                    .desired_width(110.0)
                    .hint_text(if c.unit == "1" {
                        "number".to_string()
                    } else {
                        format!("value in {}", c.unit)
                    }),
            );
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, &field_label));
            if r.changed() {
                state.lab.set_number(c.id, text.clone());
            }
            ui.label(if c.unit == "1" {
                "(no unit)".to_string()
            } else {
                c.unit.to_string()
            });
            let shown = state.lab.derivations_shown.contains(c.id);
            let r = ui.small_button(if shown { "hide derivation" } else { "show derivation" });
            let name = format!("derivation: {}", c.quantity);
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &name));
            if r.clicked() {
                crate::lab::LabState::toggle(&mut state.lab.derivations_shown, c.id);
            }
        });
        let verdict = c.check(&text);
        let colour = match verdict {
            Verdict::Accepted { .. } => ACCEPTED,
            Verdict::Rejected { .. } => ui.visuals().warn_fg_color,
            Verdict::Unreadable(_) => ui.visuals().error_fg_color,
            Verdict::Empty => ui.visuals().weak_text_color(),
        };
        ui.label(egui::RichText::new(c.verdict_text(&verdict)).color(colour).small());
        if state.lab.derivations_shown.contains(c.id) {
            ui.label(egui::RichText::new(format!("measbot: {} — {}", c.expected_text(), c.derivation)).small());
        }
    }
    let mut answer = state.lab.answers.text.get(step.id).cloned().unwrap_or_default();
    let answer_label = format!("answer: {}", step.number);
    let r = ui.add(
        egui::TextEdit::multiline(&mut answer)
            .desired_rows(2)
            .desired_width(f32::INFINITY)
            .hint_text("your answer (kept on this device; it goes into the report)"),
    );
    r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, &answer_label));
    if r.changed() {
        state.lab.set_text(step.id, answer);
    }
    let whys = state.lab_whys(guide, step);
    if whys.is_empty() && step.id != "task10" {
        return;
    }
    let shown = state.lab.why_shown.contains(step.id);
    let r = ui.button(if shown {
        "Hide measbot's answer"
    } else {
        "Show measbot's answer (why)"
    });
    let name = format!("measbot's answer: {}", step.number);
    r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &name));
    if r.clicked() {
        state.lab.toggle_why(step.id);
    }
    if !shown {
        return;
    }
    if step.id == "task10" {
        let busy = state.lab.task10.is_none();
        if ui
            .button(if busy {
                "Compare the four fidelity levels (12 runs)"
            } else {
                "Compare the levels again"
            })
            .clicked()
        {
            actions.push(Action::Task10);
        }
        if let Some(Err(e)) = &state.lab.task10 {
            ui.colored_label(ui.visuals().error_fg_color, format!("the comparison failed: {e}"));
        }
    }
    for w in &whys {
        ui.horizontal_wrapped(|ui| {
            ui.label(egui::RichText::new(format!("• {}", w.text)).small());
            if let Some(s) = w.show {
                if ui.small_button("show it").on_hover_text(s.label()).clicked() {
                    actions.push(Action::Setup(None, s));
                }
            }
        });
    }
}

/// Spring force against deflection: the linear law and the tan law of eq. (2), with its
/// singularities marked (the tan's period is 1.2 mm: singular at ±0.6 mm).
fn spring_figure(ui: &mut egui::Ui, state: &mut AppState) {
    let figure = lab_figures::spring_figure(&state.run.params);
    super::plots::figure_ui(ui, state, lab_figures::SPRING, "the spring laws", &figure, 220.0);
}

/// Φ(i) and L(i) of the saturating coil with the current run's current range marked.
fn inductor_figure(ui: &mut egui::Ui, state: &mut AppState) {
    let range = state.lab_current_range();
    let range_text = match range {
        Some((lo, hi)) => format!(
            "the current run ({}) spans i = {} … {} A (shaded)",
            state.run.scenario.name(),
            fmt_num(lo),
            fmt_num(hi)
        ),
        None => "no run to mark".into(),
    };
    ui.label(egui::RichText::new(format!("Φ(i), L(i) of seed 001 ex. 5; {range_text}.")).small());
    let [flux, inductance] = lab_figures::inductor_figures(&state.run.params, range);
    super::plots::figure_ui(ui, state, lab_figures::INDUCTOR_FLUX, "the coil's flux Φ(i)", &flux, 170.0);
    super::plots::figure_ui(
        ui,
        state,
        lab_figures::INDUCTOR_INDUCTANCE,
        "the coil's inductance L(i)",
        &inductance,
        170.0,
    );
}

/// Preparation 4's b_m: what the assumption does across its plausible range (the sweep figure
/// and its numbers), and b_m from two points the student reads off the real data sheet's
/// constant-current line (T0 at 0 rpm, T1 at n), with the derivation.
fn friction_figure(ui: &mut egui::Ui, state: &mut AppState) {
    let assumed = state.run.params.get(measbot_sim::params::ParamKey::MotorFriction);
    ui.label(
        egui::RichText::new(
            "b_m is an assumption: the lab text has Figure A.3's caption and table but not its torque–speed diagram. What the choice does across the plausible range (robot-current-step, the other parameters as set):",
        )
        .small(),
    );
    let params = state.run.params.clone();
    match state.lab.friction_sweep(&params).clone() {
        Ok(points) => {
            let figure = friction::sweep_figure(&points, assumed);
            super::plots::figure_ui(ui, state, friction::SWEEP_KEY, "what the assumed b_m does", &figure, 200.0);
            for p in &points {
                ui.label(
                    egui::RichText::new(format!(
                        "b_m = {} N·m·s/rad: τm = {:.3} ms, Task 8 final arm speed {:.4} m/s, ζ of the arm mode {}",
                        fmt_num(p.b_m),
                        p.tau_m_s * 1e3,
                        p.arm_final_velocity_m_per_s,
                        p.arm_mode_damping_ratio.map_or("—".to_string(), |z| format!("{z:.5}"))
                    ))
                    .small(),
                );
            }
        }
        Err(e) => {
            ui.colored_label(ui.visuals().error_fg_color, format!("the b_m sweep failed: {e}"));
        }
    }
    ui.label("With the real data sheet: read two points off one constant-current line.");
    let fields = [
        ("torque T0 at 0 rpm", "N·m", "e.g. 218 mN·m"),
        ("torque T1 at speed n", "N·m", "e.g. 0.199 N·m"),
        ("speed n", "rpm", "e.g. 6000 rpm"),
    ];
    let mut typed: [String; 3] = Default::default();
    for (k, (quantity, unit, hint)) in fields.iter().enumerate() {
        let id = measbot_sim::lab::FRICTION_LINE_IDS[k];
        let mut text = state.lab.answers.numbers.get(id).cloned().unwrap_or_default();
        let field_label = format!("{quantity} [{unit}]");
        ui.horizontal(|ui| {
            ui.label(*quantity);
            let r = ui.add(egui::TextEdit::singleline(&mut text).desired_width(110.0).hint_text(*hint));
            r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, &field_label));
            if r.changed() {
                state.lab.set_number(id, text.clone());
            }
            ui.label(*unit);
        });
        typed[k] = text;
    }
    let [t0, t1, n] = &typed;
    let (text, colour) = if typed.iter().all(|t| t.trim().is_empty()) {
        (
            "b_m = (T0 − T1)/ω(n): type the three values (with units such as mN·m, krpm or rad/s).".to_string(),
            ui.visuals().weak_text_color(),
        )
    } else {
        match friction::from_line(t0, t1, n) {
            Ok(f) => (format!("your b_m: {}", f.derivation), ACCEPTED),
            Err(e) => (e, ui.visuals().warn_fg_color),
        }
    };
    ui.label(egui::RichText::new(text).color(colour).small());
}
