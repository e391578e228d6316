//! The parameter panel: one row per constant, grouped by component, with a slider (logarithmic
//! for stiffness, friction and inertia), a typed value field, a mark at the data-sheet default,
//! a reset button and a hover card with symbol, source and derivation.

use crate::state::AppState;
use egui::accesskit::Role;
use measbot_sim::params::{catalogue, fmt_num, Group, ParamInfo, ParamKey, Scale};

/// How much slower a slider moves while Shift is held.
pub const FINE_DRAG_FACTOR: f64 = 10.0;

const OPEN: &[Group] = &[Group::Motor, Group::Belt, Group::Screw, Group::Arm, Group::Input];

/// Draws the panel.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    ui.heading("Parameters");
    ui.label("SI units. Drag a slider (Shift: fine; arrow keys: one step) or type a value and press Enter (7,5e4 and 75 000 work too).");
    let cat = catalogue();
    let defaults = state.defaults();
    for &group in Group::ALL {
        egui::CollapsingHeader::new(group.title())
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
        let (lo, hi) = info.explore_range(default);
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
        // Shift while dragging: a tenth of the speed, from the value before this frame
        let log = info.scale == Scale::Log && lo > 0.0;
        if r.dragged() && ui.input(|i| i.modifiers.shift) && value.is_finite() {
            let step = f64::from(r.drag_delta().x / rail.width().max(1.0)) / FINE_DRAG_FACTOR;
            v = if log && value > 0.0 {
                value * (hi / lo).powf(step)
            } else {
                value + step * (hi - lo)
            }
            .clamp(lo, hi);
        }
        if r.changed() && v.is_finite() && v != value {
            state.value_text.remove(&key);
            // a refusal is reported in the status line by `set`
            state.set_param(key, v).ok();
        }
        // typed value
        let mut text = state
            .value_text
            .get(&key)
            .cloned()
            .unwrap_or_else(|| fmt_num(state.run.params.get(key)));
        // the field takes what the slider and the reset button leave (full numbers at 330 px)
        let field = (ui.available_width() - 56.0).clamp(70.0, 112.0);
        let te = ui.add(egui::TextEdit::singleline(&mut text).desired_width(field));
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
