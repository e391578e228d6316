//! A 2-D schematic of the robot driven by the time cursor: the motor, both discs turning with
//! the belt, the screw's thread moving, the spring stretching (deflection exaggerated, with
//! the factor shown) and the arm travelling along the screw — with a warning when it leaves it.
//! Every position and angle drawn is a channel of the run (the large disc's angle, the nut's
//! position): the drawing re-derives no ratio and no sign of the model.

use crate::state::AppState;
use egui::{pos2, vec2, Color32, Pos2, Stroke};
use measbot_sim::params::{fmt_num, ParamKey};
use measbot_sim::signals::Signal;

/// Width [px] the schematic needs at full spacing, its label included.
const DRAWING_WIDTH: f32 = 540.0;

/// How much the drawn spring exaggerates its deflection: px per m (0.1 mm → 2 px).
pub const SPRING_EXAGGERATION: f32 = 20_000.0;
/// Vertical room [px] the drawing keeps below the screw and above it (discs, labels): the
/// screw's drawn length is the drawing's height minus this.
const SCREW_MARGIN: f32 = 78.0;

/// The large belt disc's drawn radius [px] (the small one's, on the motor shaft, is 10 px).
pub const LARGE_DISC_RADIUS: f32 = 34.0;

/// The caption of a run with the motor only (Task 1's scenarios): nothing past its shaft is drawn.
pub const MOTOR_ALONE: &str = "motor alone (no belt, screw or arm in this scenario)";

fn spokes(p: &egui::Painter, c: Pos2, r: f32, angle: f64, stroke: Stroke) {
    p.circle_stroke(c, r, stroke);
    for k in 0..3 {
        let a = angle as f32 + k as f32 * std::f32::consts::TAU / 3.0;
        p.line_segment([c, c + vec2(a.cos(), -a.sin()) * r], stroke);
    }
}

/// Draws the schematic and the time-cursor slider.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    let t_end = state.run.t_end;
    let dt = state.run.dt;
    ui.horizontal(|ui| {
        ui.label("time cursor");
        let mut t = state.cursor_s;
        let width = (ui.available_width() - 120.0).max(120.0);
        ui.spacing_mut().slider_width = width;
        // arrow keys step one sample; the number shows the sample time exactly
        let r = ui.add(
            egui::Slider::new(&mut t, 0.0..=t_end)
                .suffix(" s")
                .step_by(dt)
                .max_decimals(decimals_of(dt)),
        );
        r.widget_info(|| egui::WidgetInfo::slider(true, t, "time cursor slider"));
        // only the user moves the cursor here: a value the slider merely rounded while playing
        // (within half a sample) is not a scrub
        if r.changed() && (t - state.cursor_s).abs() > 0.5 * dt {
            state.cursor_s = t;
            state.playing = false;
        }
    });
    caption(ui, state);
    let Some(res) = &state.result else { return };
    let Some(k) = state.cursor_index() else { return };
    let ch = |signal: Signal| res.signal(signal).map(|v| v[k]);
    let p = &state.run.params;
    let motor_angle = ch(Signal::MotorAngle).unwrap_or(0.0);
    let large_angle = ch(Signal::LargeDiscAngle).unwrap_or(0.0);
    let travel = p.get(ParamKey::LimitArmTravel);
    let rigid_arm = state.run.fidelity.arm_coupling == measbot_sim::robot::Compliance::Rigid;
    // the spring's deflection as drawn: nut − arm (both channels of the run)
    let deflection = match (ch(Signal::NutPosition), ch(Signal::ArmPosition)) {
        (Some(nut), Some(arm)) if !rigid_arm => Some(nut - arm),
        _ => None,
    };

    // the drawing takes a share of the height, so that the plots keep room on small screens
    let row = ui.text_style_height(&egui::TextStyle::Body) + ui.spacing().item_spacing.y;
    let height = ((ui.available_height() - row) * 0.3).clamp(150.0, 230.0);
    // the screw spans 2·travel over (height − margin) px; the spring is drawn at SPRING_EXAGGERATION px/m
    let exaggeration = SPRING_EXAGGERATION as f64 * 2.0 * travel / (height - SCREW_MARGIN) as f64;
    // one line, always there, numbers in one format (fixed decimals in mm, N, rpm)
    let readout = match ch(Signal::ArmPosition) {
        Some(x) => format!(
            "t = {:.3} s   arm x = {:+.3} mm   spring force {:+.2} N   spring deflection (nut − arm) {}{}",
            res.times[k],
            x * 1e3,
            ch(Signal::SpringForce).unwrap_or(0.0),
            deflection
                .map(|d| format!("{:+.4} mm (drawn ×{:.0})", d * 1e3, exaggeration))
                .unwrap_or_else(|| "— (rigid)".into()),
            if x.abs() > travel {
                format!("   — {}", beyond_text(x, travel))
            } else {
                String::new()
            }
        ),
        None => format!("t = {:.4} s", res.times[k]),
    };
    ui.add(egui::Label::new(readout).truncate());
    let (rect, _) = ui.allocate_exact_size(vec2(ui.available_width(), height), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    let fg = ui.visuals().widgets.noninteractive.fg_stroke.color;
    let stroke = Stroke::new(1.5, fg);
    let accent = Stroke::new(2.0, Color32::from_rgb(70, 130, 200));
    // motor and discs along the bottom
    let base_y = rect.bottom() - 58.0;
    // the horizontal spacing shrinks with a narrow window (phone: 390 px), so the arm stays in view
    let sx = (rect.width() / DRAWING_WIDTH).min(1.0);
    let motor_c = pos2(rect.left() + 52.0 + 8.0 * sx, base_y);
    painter.rect_stroke(
        egui::Rect::from_center_size(motor_c - vec2(28.0, 0.0), vec2(44.0, 34.0)),
        3.0,
        stroke,
        egui::StrokeKind::Middle,
    );
    painter.text(
        motor_c - vec2(28.0, 26.0),
        egui::Align2::CENTER_BOTTOM,
        "motor",
        egui::FontId::proportional(11.0),
        fg,
    );
    let small_r = 10.0;
    spokes(&painter, motor_c, small_r, motor_angle, accent);
    if res.signal(Signal::LargeDiscAngle).is_none() {
        // the motor scenarios: no belt, no disc, no screw, no arm to draw
        if let Some(w) = ch(Signal::MotorSpeed) {
            painter.text(
                motor_c + vec2(-28.0, 24.0),
                egui::Align2::CENTER_TOP,
                format!("{:.0} rpm", w * 60.0 / std::f64::consts::TAU),
                egui::FontId::proportional(11.0),
                fg,
            );
        }
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            MOTOR_ALONE,
            egui::FontId::proportional(13.0),
            fg,
        );
        return;
    }
    let large_c = pos2(motor_c.x + 150.0 * sx, base_y);
    spokes(&painter, large_c, LARGE_DISC_RADIUS, large_angle, accent);
    let large_r = LARGE_DISC_RADIUS;
    // belt: the two outer tangents (approximately)
    for s in [-1.0f32, 1.0] {
        painter.line_segment([motor_c + vec2(0.0, s * small_r), large_c + vec2(0.0, s * large_r)], stroke);
    }
    if let Some(fb) = ch(Signal::BeltForce) {
        painter.text(
            pos2((motor_c.x + large_c.x) / 2.0, base_y + large_r + 4.0),
            egui::Align2::CENTER_TOP,
            format!("belt force {:.1} N", fb),
            egui::FontId::proportional(11.0),
            fg,
        );
    }
    if let Some(w) = ch(Signal::MotorSpeed) {
        painter.text(
            motor_c + vec2(-28.0, 24.0),
            egui::Align2::CENTER_TOP,
            format!("{:.0} rpm", w * 60.0 / std::f64::consts::TAU),
            egui::FontId::proportional(11.0),
            fg,
        );
    }
    let Some(x_arm) = ch(Signal::ArmPosition) else {
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "motor and belt (no screw or arm in this scenario)",
            egui::FontId::proportional(13.0),
            fg,
        );
        return;
    };
    // the screw: vertical from above the large disc, 1 m = the drawn height
    let screw_x = large_c.x + large_r + 70.0 * sx;
    let top = rect.top() + 12.0;
    let span = rect.height() - SCREW_MARGIN;
    let bottom = top + span;
    let y_of = |x: f64| bottom - ((x + travel) / (2.0 * travel)) as f32 * span;
    painter.line_segment(
        [pos2(screw_x, top), pos2(screw_x, bottom)],
        Stroke::new(4.0, fg.gamma_multiply(0.6)),
    );
    painter.line_segment([pos2(large_c.x + large_r, base_y), pos2(screw_x, bottom)], stroke);
    // thread marks move with the screw angle (1 rev per inch)
    let phase = (large_angle / std::f64::consts::TAU).rem_euclid(1.0) as f32;
    let pitch_px = 12.0;
    let mut y = top + phase * pitch_px;
    while y < bottom {
        painter.line_segment([pos2(screw_x - 5.0, y), pos2(screw_x + 5.0, y + 3.0)], Stroke::new(1.0, fg));
        y += pitch_px;
    }
    let deflection = deflection.unwrap_or(0.0);
    let x_nut = x_arm + deflection;
    let inside = x_arm.abs() <= travel;
    let nut_y = y_of(x_nut.clamp(-travel, travel));
    painter.rect_filled(
        egui::Rect::from_center_size(pos2(screw_x, nut_y), vec2(22.0, 10.0)),
        2.0,
        fg.gamma_multiply(0.8),
    );
    // spring below the nut, the arm hanging from it
    let rest = 26.0;
    let len = (rest + deflection as f32 * SPRING_EXAGGERATION).clamp(6.0, 90.0);
    let arm_x = screw_x + 40.0 * sx;
    let n = 8;
    let mut pts = vec![pos2(screw_x + 11.0, nut_y)];
    for i in 1..n {
        let yy = nut_y + len * i as f32 / n as f32;
        let xx = arm_x + if i % 2 == 0 { -6.0 } else { 6.0 };
        pts.push(pos2(xx, yy));
    }
    let arm_top = nut_y + len;
    pts.push(pos2(arm_x, arm_top));
    painter.add(egui::Shape::line(pts, Stroke::new(1.5, Color32::from_rgb(200, 90, 60))));
    painter.rect_filled(
        egui::Rect::from_min_size(pos2(arm_x - 10.0, arm_top), vec2(80.0 * sx, 16.0)),
        2.0,
        Color32::from_rgb(120, 120, 140),
    );
    painter.text(
        pos2(arm_x + 80.0 * sx - 6.0, arm_top + 8.0),
        egui::Align2::LEFT_CENTER,
        format!("arm {} kg", fmt_num(p.get(ParamKey::ArmMass))),
        egui::FontId::proportional(11.0),
        fg,
    );
    // travel scale
    let travel_text = fmt_num(travel);
    for (x, label) in [
        (-travel, format!("−{travel_text} m")),
        (0.0, "0".to_string()),
        (travel, format!("+{travel_text} m")),
    ] {
        painter.text(
            pos2(screw_x - 12.0, y_of(x)),
            egui::Align2::RIGHT_CENTER,
            label,
            egui::FontId::proportional(10.0),
            fg.gamma_multiply(0.7),
        );
    }
    if !inside {
        // the drawing stops at the screw's end: a stop bar there and, as a widget (so that it
        // is read out and can be found), the mark saying how far beyond the arm really is
        let warn = ui.visuals().warn_fg_color;
        let end_y = y_of(travel.copysign(x_arm));
        painter.line_segment([pos2(screw_x - 14.0, end_y), pos2(screw_x + 14.0, end_y)], Stroke::new(3.0, warn));
        let text = format!("⚠ {}", beyond_text(x_arm, travel));
        // above the motor and the discs, left of the screw's scale: free in every drawing
        let mark = egui::Rect::from_min_max(
            pos2(rect.left() + 4.0, rect.top() + 2.0),
            pos2(screw_x - 44.0, base_y - large_r - 14.0),
        );
        // placed without moving the cursor: `put` would move it back up to the mark's bottom,
        // and the plots under the drawing would jump up over it while the arm is beyond
        ui.place(mark, egui::Label::new(egui::RichText::new(text).color(warn).small()).wrap());
    }
}

/// What the drawing shows when the arm has left the screw: the mark's text.
fn beyond_text(x_arm: f64, travel: f64) -> String {
    format!(
        "beyond the screw's end: arm at x = {:+.3} m, the screw allows ±{} m (the model has no end stops; drawn at the end)",
        x_arm,
        fmt_num(travel)
    )
}

/// One line above the drawing saying what the run is about: in the Lab, which step it was set
/// up for (or that a step's button replaces it) and the scenario's description; the Scenarios
/// mode shows the description in its bar.
fn caption(ui: &mut egui::Ui, state: &mut AppState) {
    if state.mode != crate::state::Mode::Lab {
        return;
    }
    let step = state
        .lab
        .current
        .as_deref()
        .and_then(|id| state.lab.built_guide().and_then(|g| g.step(id)))
        .map(|s| format!("{} — {}", s.number, s.title));
    let text = match step {
        Some(step) => format!("This run is {step}'s: {}", state.run.description()),
        None => format!(
            "This run ({}) is not a step's yet — each step's button sets up its own: {}",
            state.run.scenario.name(),
            state.run.description()
        ),
    };
    // one line, so the plots under it keep their place; the whole text on hover
    ui.add(egui::Label::new(egui::RichText::new(&text).small()).truncate())
        .on_hover_text(text);
}

/// Decimals that show a multiple of `dt` exactly (1e-3 → 3).
fn decimals_of(dt: f64) -> usize {
    (0..=9)
        .find(|&d| ((dt * 10f64.powi(d as i32)).round() - dt * 10f64.powi(d as i32)).abs() < 1e-9)
        .unwrap_or(9)
}
