//! The parameter panel: one row per constant, grouped by component, with a slider (logarithmic
//! for stiffness, friction and inertia), a typed value field, a mark at the data-sheet default,
//! a reset button and a hover card with symbol, source and derivation.

use crate::state::AppState;
use egui::accesskit::Role;
use measbot_sim::params::{catalogue, fmt_num, Group, ParamInfo, ParamKey, Scale};

/// Slider range for a parameter: 0.1×…10× the default on log scales; sensible spans otherwise.
/// (A display choice only: typed values may go anywhere in the allowed range.)
pub fn slider_range(info: &ParamInfo, default: f64) -> (f64, f64) {
    let (lo, hi) = match (info.scale, default) {
        (Scale::Log, d) if d > 0.0 => (d / 10.0, d * 10.0),
        (_, 0.0) => (
            0.0,
            if info.unit.contains("N·s/m") {
                if info.key.starts_with("belt") {
                    200.0
                } else {
                    2000.0
                }
            } else {
                1.0
            },
        ),
        (_, d) => match info.key {
            "input.current" => (-18.7, 18.7),
            "input.voltage" => (-60.0, 60.0),
            "input.step_time" => (0.0, 10.0),
            "motor.inductance_split" => (0.01, 0.99),
            _ => (0.0, 4.0 * d),
        },
    };
    let lo = if info.min_exclusive {
        lo.max(info.min * 1.000001 + f64::MIN_POSITIVE)
    } else {
        lo.max(info.min)
    };
    (lo, hi.min(info.max))
}

const OPEN: &[Group] = &[Group::Motor, Group::Belt, Group::Screw, Group::Arm, Group::Input];

fn group_title(g: Group) -> &'static str {
    match g {
        Group::Motor => "Motor M 586 0585",
        Group::Belt => "Belt transmission",
        Group::Screw => "Screw B-8000",
        Group::Arm => "Arm and spring",
        Group::Input => "Input and controller",
        Group::Tachometer => "Tachometer",
        Group::Limits => "Limits (Task 9)",
        Group::Solver => "Solver",
    }
}

/// Draws the panel.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    ui.heading("Parameters");
    ui.label("SI units. Drag a slider or type a value and press Enter.");
    let cat = catalogue();
    let defaults = state.defaults();
    for group in [
        Group::Motor,
        Group::Belt,
        Group::Screw,
        Group::Arm,
        Group::Input,
        Group::Tachometer,
        Group::Limits,
        Group::Solver,
    ] {
        egui::CollapsingHeader::new(group_title(group))
            .default_open(OPEN.contains(&group))
            .show(ui, |ui| {
                for (info, key) in cat.iter().zip(ParamKey::ALL).filter(|(i, _)| i.group == group) {
                    row(ui, state, info, *key, defaults.get(*key));
                }
            });
    }
}

fn hover_card(ui: &mut egui::Ui, info: &ParamInfo, default: f64) {
    ui.strong(format!("{}  ({})", info.symbol, info.key));
    ui.label(info.meaning);
    ui.label(format!(
        "default: {} {}{}",
        fmt_num(default),
        info.unit,
        if info.estimate { " — ESTIMATE" } else { "" }
    ));
    ui.label(format!("source: {}", info.source));
    ui.label(format!("derivation: {}", info.derivation));
    ui.label(format!("allowed: {}", info.range_text()));
}

fn row(ui: &mut egui::Ui, state: &mut AppState, info: &ParamInfo, key: ParamKey, default: f64) {
    let value = state.run.params.get(key);
    let changed = state.is_changed(key);
    ui.horizontal(|ui| {
        let title = egui::RichText::new(format!(
            "{}  {}",
            info.symbol,
            info.key.split_once('.').map(|x| x.1).unwrap_or(info.key)
        ));
        let title = if changed { title.strong() } else { title };
        ui.label(title).on_hover_ui(|ui| hover_card(ui, info, default));
        ui.label(egui::RichText::new(info.unit).weak());
        if info.estimate {
            ui.label(egui::RichText::new("estimate").small().color(ui.visuals().warn_fg_color))
                .on_hover_text(info.derivation.clone());
        }
    });
    ui.horizontal(|ui| {
        let (lo, hi) = slider_range(info, default);
        let mut v = value;
        let slider = egui::Slider::new(&mut v, lo..=hi)
            .logarithmic(info.scale == Scale::Log && lo > 0.0)
            .show_value(false)
            .clamping(egui::SliderClamping::Never);
        let r = ui.add_sized([120.0, 18.0], slider);
        r.widget_info(|| egui::WidgetInfo::slider(true, v, format!("{} slider", info.key)));
        let r = r.on_hover_ui(|ui| hover_card(ui, info, default));
        // mark at the data-sheet default
        let rail = r.rect.shrink2(egui::vec2(r.rect.height() / 2.0, 0.0));
        let frac = if info.scale == Scale::Log && lo > 0.0 && default > 0.0 {
            (default / lo).ln() / (hi / lo).ln()
        } else {
            (default - lo) / (hi - lo)
        };
        if (0.0..=1.0).contains(&frac) {
            let x = rail.left() + frac as f32 * rail.width();
            let col = ui.visuals().widgets.noninteractive.fg_stroke.color;
            ui.painter().line_segment(
                [egui::pos2(x, r.rect.bottom() - 1.0), egui::pos2(x, r.rect.bottom() + 3.0)],
                egui::Stroke::new(2.0, col),
            );
        }
        if r.changed() && v.is_finite() && v != value {
            state.value_text.remove(&key);
            let _ = state.set_param(key, v);
        }
        // typed value
        let mut text = state
            .value_text
            .get(&key)
            .cloned()
            .unwrap_or_else(|| fmt_num(state.run.params.get(key)));
        let te = ui.add(egui::TextEdit::singleline(&mut text).desired_width(112.0));
        te.widget_info(|| egui::WidgetInfo::labeled(Role::TextInput, true, format!("{} value", info.key)));
        if te.changed() {
            state.value_text.insert(key, text.clone());
        }
        let submitted = te.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if submitted {
            // an untouched field (showing the rounded value) must not change the parameter
            if text.trim() != fmt_num(state.run.params.get(key)) && state.set(info.key, text.trim()).is_err() {
                // refused: the previous valid value stays; the message is in `notices`
            }
            state.value_text.remove(&key);
        } else if te.lost_focus() {
            state.value_text.remove(&key);
        }
        let reset = ui.add_enabled(changed, egui::Button::new("reset").small());
        reset.widget_info(|| egui::WidgetInfo::labeled(Role::Button, changed, format!("reset {}", info.key)));
        if reset
            .on_hover_text(format!("reset to {} {}", fmt_num(default), info.unit))
            .clicked()
        {
            state.reset_param(key);
        }
    });
}
