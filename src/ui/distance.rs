//! The distance measurement (seed 000 chapter 1) in the analysis panel: the two triggers, the
//! measured and true distance with the error explained by the spring deflection, and the sweep
//! over the approach speed (error against speed, with the steady-approach 2·b_a·v/k_a).

use crate::distance_sweep::{DistanceSweep, SWEEP_POINTS};
use crate::state::AppState;
use measbot_sim::params::{fmt_num, ParamKey};

/// Draws the section when the run is a distance measurement.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    let Some(d) = state.analysis.as_ref().and_then(|a| a.distance.clone()) else {
        return;
    };
    let open = state.open_all_panels.then_some(true);
    egui::CollapsingHeader::new("Distance measurement (chapter 1)")
        .open(open)
        .default_open(true)
        .show(ui, |ui| {
            // seven columns of numbers: wider than the panel, they scroll sideways
            super::sideways(ui, "distance triggers", |ui| egui::Grid::new("distance triggers").striped(true).show(ui, |ui| {
                for h in ["trigger", "t [s]", "screw φ₂ [rad]", "φ₂/n_s [mm]", "arm [mm]", "arm speed [mm/s]", "δ = x_nut − x_arm [µm]"] {
                    ui.strong(h);
                }
                ui.end_row();
                for t in &d.triggers {
                    ui.label(format!("{} surface", t.surface));
                    ui.label(format!("{:.6}", t.time_s));
                    ui.label(format!("{:.6}", t.screw_angle_rad));
                    ui.label(format!("{:.4}", t.screw_position_m * 1e3));
                    ui.label(format!("{:.4}", t.arm_position_m * 1e3));
                    ui.label(format!("{:+.3}", t.arm_velocity_m_per_s * 1e3));
                    ui.label(format!("{:+.3}", t.spring_deflection_m * 1e6));
                    ui.end_row();
                }
            }));
            match (d.measured_distance_m, d.error_m) {
                (Some(m), Some(e)) => {
                    ui.strong(format!(
                        "measured {:.4} mm, true {:.4} mm: error {:+.3} µm",
                        m * 1e3,
                        d.true_distance_m * 1e3,
                        e * 1e6
                    ));
                }
                _ => {
                    ui.colored_label(ui.visuals().warn_fg_color, "fewer than two triggers in this run");
                }
            }
            ui.label(egui::RichText::new(&d.explanation).small());
            ui.separator();
            let running = state.distance_sweep.as_ref().is_some_and(|s| s.running());
            let v_now = state.run.params.get(ParamKey::DistanceApproachSpeed);
            ui.horizontal_wrapped(|ui| {
                let label = format!(
                    "Sweep the approach speed ({SWEEP_POINTS} runs, {}…{} mm/s)",
                    fmt_num(v_now / 4.0 * 1e3),
                    fmt_num(v_now * 4.0 * 1e3)
                );
                if ui
                    .add_enabled(!running, egui::Button::new(label))
                    .on_hover_text("runs this configuration at each approach speed (lengthening t-end so both triggers happen) and plots the error against the speed")
                    .clicked()
                {
                    state.distance_sweep = Some(DistanceSweep::new(&state.run));
                }
            });
            let Some(sweep) = state.distance_sweep.as_mut() else {
                return;
            };
            if sweep.step() {
                ui.ctx().request_repaint();
            }
            if sweep.running() {
                ui.label(format!("sweeping: {} of {SWEEP_POINTS} runs done", sweep.points.len()));
            }
            if let Some(f) = &sweep.failure {
                ui.colored_label(ui.visuals().warn_fg_color, format!("the sweep stopped: {f}"));
            }
            if let Some(figure) = state.distance_sweep_figure() {
                super::plots::figure_ui(ui, state, crate::figures::DISTANCE_SWEEP, "the distance sweep", &figure, 220.0);
            }
            let Some(sweep) = state.distance_sweep.as_ref() else {
                return;
            };
            egui::Grid::new("distance sweep table").striped(true).show(ui, |ui| {
                for h in ["v_app [mm/s]", "error [µm]", "steady 2·b_a·v/k_a [µm]", "oscillation part [µm]"] {
                    ui.strong(h);
                }
                ui.end_row();
                for (v, m) in &sweep.points {
                    ui.label(fmt_num(v * 1e3));
                    match m.error_m {
                        Some(e) => {
                            ui.label(format!("{:+.3}", e * 1e6));
                            ui.label(format!("{:+.3}", m.quasi_static_error_m * 1e6));
                            ui.label(format!("{:+.3}", (e - m.quasi_static_error_m) * 1e6));
                        }
                        None => {
                            ui.label("— (one trigger)");
                            ui.label("");
                            ui.label("");
                        }
                    }
                    ui.end_row();
                }
            });
        });
}
