//! The analysis panel: modes with shapes, dominant-mode sensitivities (Task 12), time
//! constants vs the data sheet (Task 1), limit warnings (Task 9), step metrics, solver
//! statistics (Task 10) and the Bode plot.

use crate::state::AppState;
use egui_plot::{Line, Plot, PlotPoints};
use measbot_sim::params::fmt_num;

fn opt(v: Option<f64>, unit: &str) -> String {
    v.map(|x| format!("{} {unit}", fmt_num(x))).unwrap_or_else(|| "—".into())
}

/// Draws the panel.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    ui.heading("Analysis");
    let Some(a) = state.analysis.as_ref() else {
        ui.label("no analysis");
        return;
    };
    ui.label(format!("simulation + analyses: {:.1} ms", state.solve_ms))
        .on_hover_text(format!(
            "wall time of the last recompute: the simulation ({:.1} ms) and everything this panel shows ({:.1} ms)",
            state.simulate_ms,
            state.solve_ms - state.simulate_ms
        ));
    let mut compare = false;
    let mut figure_actions: Vec<(&str, crate::figures::FigureAction)> = Vec::new();
    let open = state.open_all_panels.then_some(true);

    egui::CollapsingHeader::new("Modes (Tasks 11–12)")
        .open(open)
        .default_open(true)
        .show(ui, |ui| {
            ui.label(egui::RichText::new(&a.operating_point).weak());
            if a.modes.is_empty() {
                ui.label("no oscillatory mode");
            }
            // the numbers in a grid; what moves, a text that wraps, under it
            egui::Grid::new("modes").striped(true).show(ui, |ui| {
                ui.strong("mode");
                ui.strong("f_n [Hz]");
                ui.strong("ζ");
                ui.strong("f_d [Hz]");
                ui.end_row();
                for (k, m) in a.modes.iter().enumerate() {
                    let dom = a.dominant_mode == Some(k);
                    let t = |s: String| {
                        if dom {
                            egui::RichText::new(s).strong()
                        } else {
                            egui::RichText::new(s)
                        }
                    };
                    ui.label(t(format!("{}{}", k + 1, if dom { " (dominant)" } else { "" })));
                    ui.label(t(format!("{:.3}", m.frequency_hz)));
                    ui.label(t(format!("{:.5}", m.damping_ratio)));
                    ui.label(t(format!("{:.3}", m.damped_frequency_hz)));
                    ui.end_row();
                }
            });
            for (k, m) in a.modes.iter().enumerate() {
                ui.label(format!("mode {}: what moves (kinetic energy): {}", k + 1, m.shape_text()));
            }
            for p in &a.real_poles {
                // 1/|λ| of the coupled model is not Task 1's τe or τm (the 63.2 % times below)
                ui.label(format!(
                    "real pole λ = {:.4e} 1/s, 1/|pole| = {} (not the lab's τ)",
                    p.eigenvalue,
                    opt(p.time_constant_s, "s")
                ));
            }
            if let Some(le) = &a.loop_effect {
                ui.separator();
                ui.strong("Arm mode with and without the speed loop (section 1.2.2)");
                egui::Grid::new("loop effect").striped(true).show(ui, |ui| {
                    ui.label("");
                    ui.strong("f_n [Hz]");
                    ui.strong("ζ");
                    ui.end_row();
                    for (label, m) in [("with the speed loop", &le.with_loop), ("without it", &le.without_loop)] {
                        ui.label(label);
                        ui.label(format!("{:.3}", m.frequency_hz));
                        ui.label(format!("{:.5}", m.damping_ratio));
                        ui.end_row();
                    }
                });
                ui.label(egui::RichText::new(&le.explanation).small());
            }
        });

    super::distance::show(ui, state);
    let Some(a) = state.analysis.as_ref() else {
        return;
    };

    egui::CollapsingHeader::new("What reduces the oscillation? (Task 12)")
        .open(open)
        .default_open(true)
        .show(ui, |ui| sensitivity_ui(ui, a));

    egui::CollapsingHeader::new("Time constants (Task 1)")
        .open(open)
        .default_open(true)
        .show(ui, |ui| {
            let tc = &a.time_constants;
            egui::Grid::new("tc").show(ui, |ui| {
                ui.label("");
                ui.strong("simulated");
                ui.strong("data sheet");
                ui.end_row();
                ui.label("electrical τe");
                ui.label(format!("{:.4} ms", tc.electrical_s * 1e3));
                ui.label(format!("{:.2} ms", tc.datasheet_electrical_s * 1e3));
                ui.end_row();
                ui.label("mechanical τm");
                ui.label(format!("{:.4} ms", tc.mechanical_s * 1e3));
                ui.label(format!("{:.1} ms", tc.datasheet_mechanical_s * 1e3));
                ui.end_row();
            });
            ui.label(egui::RichText::new(&tc.explanation).small());
        });

    egui::CollapsingHeader::new("State space (Preparation 1)")
        .open(open)
        .default_open(false)
        .show(ui, |ui| match &state.state_space {
            Some(Ok(ss)) => {
                let shown: Vec<&str> = state.shown.iter().filter(|(_, on)| *on).map(|(s, _)| s.name()).collect();
                // what does not wrap (the matrices, the legend) scrolls sideways in areas of its
                // own; the texts and buttons are outside them (see `state_space::show`)
                super::state_space::show(ui, ss, &shown);
            }
            Some(Err(e)) => {
                ui.colored_label(ui.visuals().warn_fg_color, format!("no state space: {e}"));
            }
            None => {
                ui.label("no state space");
            }
        });

    let open_blocks = state
        .result
        .as_ref()
        .and_then(|r| r.block_diagram.as_ref())
        .is_some_and(|b| super::task2::block_diagram_ui(ui, b, open));

    egui::CollapsingHeader::new("Limits (Task 9)")
        .open(open)
        .default_open(true)
        .show(ui, |ui| {
            for l in &a.limits {
                let text = format!("{} {}: {}", l.status(), l.description, l.outcome_text());
                let r = if l.exceeded {
                    ui.colored_label(ui.visuals().warn_fg_color, text)
                } else {
                    ui.label(text)
                };
                if let Some(n) = &l.note {
                    r.on_hover_text(n);
                }
            }
        });

    if let Some(m) = &a.step_metrics {
        egui::CollapsingHeader::new("Step response")
            .open(open)
            .default_open(false)
            .show(ui, |ui| {
                ui.label(format!("signal: {} [{}]", m.signal, m.unit));
                ui.label(format!("oscillation (from peaks): {}", opt(m.oscillation_frequency_hz, "Hz")));
                ui.label(format!(
                    "logarithmic decrement: {}  → ζ = {}",
                    opt(m.logarithmic_decrement, ""),
                    opt(m.damping_ratio_from_decrement, "")
                ));
                ui.label(format!(
                    "from {} to {} {}",
                    fmt_num(m.initial_value),
                    fmt_num(m.final_value),
                    m.unit
                ));
                ui.label(m.overshoot_text());
                ui.label(m.settling_text());
            });
    }

    egui::CollapsingHeader::new("Solver (Task 10)")
        .open(open)
        .default_open(false)
        .show(ui, |ui| {
            let s = &a.solver;
            ui.label(format!(
                "{}: {} steps, {} rejected, {} RHS, {} Jacobians, {} LU, {} matrix exponentials, {:.2} ms",
                s.method,
                s.steps,
                s.rejected_steps,
                s.rhs_evaluations,
                s.jacobian_evaluations,
                s.lu_factorizations,
                s.matrix_exponentials,
                s.wall_ms
            ));
            for st in &a.states {
                ui.label(egui::RichText::new(format!("state {} [{}]", st.name, st.unit)).small())
                    .on_hover_text(&st.reason);
            }
            for n in &a.notes {
                ui.label(egui::RichText::new(n).small().weak());
            }
            compare = ui
                .add(egui::Button::new("Compare solvers: elastic vs rigid belt, BDF vs Tsit45").wrap())
                .clicked();
            if let Some(rows) = &state.solver_comparison {
                egui::ScrollArea::horizontal().id_salt("cmp").show(ui, |ui| egui::Grid::new("cmp").striped(true).show(ui, |ui| {
                    ui.strong("configuration");
                    ui.strong("fastest |λ| [1/s]");
                    ui.strong("steps");
                    ui.strong("RHS");
                    ui.strong("ms");
                    ui.end_row();
                    for r in rows {
                        ui.label(&r.configuration);
                        ui.label(format!("{:.4e}", r.fastest_eigenvalue_per_s))
                            .on_hover_text(format!(
                                "|λ| = {} 1/s, i.e. {} Hz; stiffness ratio |λ|max/|λ|min = {}",
                                fmt_num(r.fastest_eigenvalue_per_s),
                                fmt_num(r.fastest_eigenvalue_per_s / std::f64::consts::TAU),
                                r.stiffness_text()
                            ));
                        ui.label(r.solver.steps.to_string());
                        ui.label(r.solver.rhs_evaluations.to_string());
                        ui.label(format!("{:.1}", r.solver.wall_ms));
                        ui.end_row();
                    }
                }));
                ui.label(
                egui::RichText::new(
                    "The elastic belt adds a fast mode (its fastest |λ| above) that every method must resolve: more steps than the extra states explain.",
                )
                .small(),
            );
            }
        });

    if let Some(b) = &a.bode {
        egui::CollapsingHeader::new("Bode plot")
            .open(open)
            .default_open(false)
            .show(ui, |ui| {
                ui.label(format!("from {} to {}", b.input, b.output));
                for (key, id, height, label, values) in [
                    (crate::figures::BODE_MAGNITUDE, "bode_mag", 140.0, "|G| [dB]", &b.magnitude_db),
                    (crate::figures::BODE_PHASE, "bode_phase", 120.0, "∠G [deg]", &b.phase_deg),
                ] {
                    ui.horizontal(|ui| {
                        ui.label(label);
                        let what = format!(
                            "Bode {}",
                            if key == crate::figures::BODE_MAGNITUDE {
                                "magnitude"
                            } else {
                                "phase"
                            }
                        );
                        if let Some(act) = super::plots::figure_buttons(ui, &what, state.is_marked(key)) {
                            figure_actions.push((key, act));
                        }
                    });
                    bode_plot_ui(ui, id, height, label, &b.frequency_hz, values);
                }
            });
    }
    state.open_all_panels = false;
    for (key, act) in figure_actions {
        state.figure_action(key, act);
    }
    if compare {
        state.compute_solver_comparison();
    }
    if open_blocks {
        state.open_block_diagram();
    }
}

/// The Task 12 chart: the change of the dominant mode's damping ratio for a stated change of
/// each parameter (+10 %, or for a zero default 1 % of its slider span), largest first.
fn sensitivity_ui(ui: &mut egui::Ui, a: &measbot_sim::analysis::Analysis) {
    let Some(d) = a.dominant_mode else {
        ui.label("no oscillatory mode to analyse");
        return;
    };
    if a.sensitivity.is_empty() {
        ui.label("the dominant mode's eigenvectors are degenerate here: no sensitivities");
        return;
    }
    let m = &a.modes[d];
    ui.label(format!(
        "Dominant mode: {:.2} Hz, ζ = {:.4} (the oscillation in {}). Bars: Δζ for the stated change of each parameter, linearised (eigenvalue derivative y·∂A/∂p·v); green damps it.",
        m.frequency_hz,
        m.damping_ratio,
        a.dominance_output,
    ));
    let shown: Vec<_> = a
        .sensitivity
        .iter()
        .filter(|x| x.d_damping_ratio_for_change.is_finite() && x.d_damping_ratio_for_change != 0.0)
        .take(12)
        .collect();
    let max = shown
        .iter()
        .map(|x| x.d_damping_ratio_for_change.abs())
        .fold(0.0, f64::max)
        .max(1e-300);
    // one row per parameter; a row wider than the panel wraps (bar and number, then the change)
    for x in shown {
        ui.horizontal_wrapped(|ui| {
            let dz = x.d_damping_ratio_for_change;
            let (rect, _) = ui.allocate_exact_size(egui::vec2(90.0, 14.0), egui::Sense::hover());
            let mid = rect.center().x;
            let w = (dz.abs() / max) as f32 * rect.width() / 2.0;
            let (bar, col) = if dz > 0.0 {
                (
                    egui::Rect::from_min_max(egui::pos2(mid, rect.top() + 2.0), egui::pos2(mid + w, rect.bottom() - 2.0)),
                    egui::Color32::from_rgb(60, 170, 80),
                )
            } else {
                (
                    egui::Rect::from_min_max(egui::pos2(mid - w, rect.top() + 2.0), egui::pos2(mid, rect.bottom() - 2.0)),
                    egui::Color32::from_rgb(200, 80, 60),
                )
            };
            ui.painter().rect_filled(bar, 1.0, col);
            ui.painter().line_segment(
                [egui::pos2(mid, rect.top()), egui::pos2(mid, rect.bottom())],
                ui.visuals().widgets.noninteractive.fg_stroke,
            );
            ui.monospace(format!("Δζ {dz:+.2e}"));
            ui.label(format!("{} {}", x.symbol, x.stated_change_text)).on_hover_text(format!(
                "{} = {} {}\n∂ζ/∂p = {:+.4e} per {}, ∂f_n/∂p = {:+.4e} Hz per {}\nfor {}: Δζ = {:+.4e}, Δf_n = {:+.4e} Hz",
                x.key,
                fmt_num(x.value),
                x.unit,
                x.d_damping_ratio_per_unit,
                x.unit,
                x.d_frequency_hz_per_unit,
                x.unit,
                x.stated_change_text,
                dz,
                x.d_frequency_hz_for_change
            ));
        });
    }
}

/// One half of the Bode plot: `values` over log₁₀ of `frequency_hz`, the axis labelled in Hz.
fn bode_plot_ui(ui: &mut egui::Ui, id: &str, height: f32, y_label: &str, frequency_hz: &[f64], values: &[f64]) {
    let fmt = |m: egui_plot::GridMark, _r: &std::ops::RangeInclusive<f64>| format!("{} Hz", fmt_num(10f64.powf(m.value)));
    let points: Vec<[f64; 2]> = frequency_hz.iter().zip(values).map(|(f, y)| [f.log10(), *y]).collect();
    Plot::new(id)
        .height(height)
        .x_axis_formatter(fmt)
        .y_axis_label(y_label)
        .show(ui, |p| p.line(Line::new(y_label, PlotPoints::from(points))));
}
