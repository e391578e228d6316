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

/// The hover card of a parameter: symbol, meaning, default, source, derivation and range.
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

/// Shows the hover card of `response` beside the panel (`panel` spans its width), at the
/// height of the row: next to the sliders, never over the neighbouring ones.
fn hover_card_beside(response: &egui::Response, panel: egui::Rect, info: &ParamInfo, default: f64) {
    let mut tooltip = egui::containers::Tooltip::for_enabled(response);
    let row = egui::Rect::from_x_y_ranges(panel.x_range(), response.rect.y_range());
    tooltip.popup = tooltip
        .popup
        .anchor(egui::PopupAnchor::ParentRect(row))
        .align(egui::RectAlign::RIGHT_START)
        .align_alternatives(&[egui::RectAlign::LEFT_START, egui::RectAlign::BOTTOM_START]);
    tooltip.show(|ui| hover_card(ui, info, default));
}

/// Where `value` sits on a slider over `lo..=hi` (0 left end, 1 right end): logarithmic for
/// the log-scaled constants (the data-sheet value `d` of a 0.1·d…10·d span sits at ½), linear
/// otherwise. What egui's slider does for the same span (its logarithmic mapping is
/// log₁₀ linear between the ends).
pub fn slider_fraction(value: f64, lo: f64, hi: f64, log: bool) -> f64 {
    if log && lo > 0.0 && value > 0.0 {
        (value / lo).ln() / (hi / lo).ln()
    } else {
        (value - lo) / (hi - lo)
    }
}

/// Draws the row of the parameter `key` (its title, value field, reset button and slider):
/// what the panel shows for every parameter, and the phone layout for the one chosen under
/// its plot.
pub fn param_row(ui: &mut egui::Ui, state: &mut AppState, key: ParamKey) {
    let cat = catalogue();
    let Some(info) = cat.iter().zip(ParamKey::ALL).find(|(_, k)| **k == key).map(|(i, _)| i) else {
        return;
    };
    let default = state.defaults().get(key);
    row(ui, state, info, key, default);
}

fn row(ui: &mut egui::Ui, state: &mut AppState, info: &ParamInfo, key: ParamKey, default: f64) {
    let value = state.run.params.get(key);
    let changed = state.is_changed(key);
    // the panel's extent: the hover cards go beside it
    let panel = ui.clip_rect().intersect(ui.max_rect());
    // first line: title, unit, the typed value and reset; second line: the slider over the
    // panel's whole width (a wide rail: one pixel is a small step)
    ui.horizontal(|ui| {
        let title = egui::RichText::new(format!(
            "{}  {}",
            info.symbol,
            info.key.split_once('.').map(|x| x.1).unwrap_or(info.key)
        ));
        let title = if changed { title.strong() } else { title };
        let r = ui.label(title);
        hover_card_beside(&r, panel, info, default);
        ui.label(egui::RichText::new(info.unit).weak());
        if info.estimate {
            ui.label(egui::RichText::new("estimate").small().color(ui.visuals().warn_fg_color))
                .on_hover_text(info.derivation.clone());
        }
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            value_and_reset(ui, state, info, key, default, changed);
        });
    });
    let (lo, hi) = info.explore_range(default);
    let log = info.scale == Scale::Log && lo > 0.0;
    let mut v = value;
    let slider = egui::Slider::new(&mut v, lo..=hi)
        .logarithmic(log)
        .show_value(false)
        .clamping(egui::SliderClamping::Never);
    // egui draws the rail `slider_width` long, whatever the space allocated
    ui.spacing_mut().slider_width = ui.available_width().max(120.0);
    let r = ui.add(slider);
    r.widget_info(|| egui::WidgetInfo::slider(true, v, format!("{} slider", info.key)));
    hover_card_beside(&r, panel, info, default);
    // mark at the data-sheet default
    let rail = r.rect.shrink2(egui::vec2(r.rect.height() / 2.0, 0.0));
    let frac = slider_fraction(default, lo, hi, log && default > 0.0);
    if (0.0..=1.0).contains(&frac) {
        let x = rail.left() + frac as f32 * rail.width();
        let col = ui.visuals().widgets.noninteractive.fg_stroke.color;
        ui.painter().line_segment(
            [egui::pos2(x, r.rect.bottom() - 1.0), egui::pos2(x, r.rect.bottom() + 3.0)],
            egui::Stroke::new(2.0, col),
        );
    }
    // Shift while dragging: a tenth of the speed, from the value before this frame — from the
    // press (no jump to the pointer) to the release (egui's slider would set the pointer's value)
    let held = r.is_pointer_button_down_on() || r.dragged() || r.drag_stopped();
    if held && ui.input(|i| i.modifiers.shift) && value.is_finite() {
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
        if state.set_param(key, v).is_err() {
            // refused: the previous valid value stays; the message is in `notices`
        }
    }
}

/// The typed value field and the reset button (right to left).
fn value_and_reset(ui: &mut egui::Ui, state: &mut AppState, info: &ParamInfo, key: ParamKey, default: f64, changed: bool) {
    let reset = ui.add_enabled(changed, egui::Button::new("reset").small());
    reset.widget_info(|| egui::WidgetInfo::labeled(Role::Button, changed, format!("reset {}", info.key)));
    if reset
        .on_hover_text(format!("reset to {} {}", fmt_num(default), info.unit))
        .clicked()
    {
        state.reset_param(key);
    }
    // typed value
    {
        let mut text = state
            .value_text
            .get(&key)
            .cloned()
            .unwrap_or_else(|| fmt_num(state.run.params.get(key)));
        // full numbers (9 digits) at the panel's width; less where the title leaves less
        let field = (ui.available_width() - 4.0).clamp(64.0, 100.0);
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
    }
}
