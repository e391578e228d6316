//! Live time plots with linked time axes, hover read-out, legends above the data, baselines drawn
//! on top in their own colours, data-sheet limit lines, the time before the input step marked, and
//! the shared time cursor (drag on a plot to scrub).
//!
//! Each trace is reduced to the plot's pixel columns (the minimum and maximum of the full-resolution
//! samples in each column, in time order), from the samples inside the visible time range: a zoomed
//! plot is drawn from the full data, and no peak is lost at any zoom.

use crate::figures::{plot_key, FigureAction, ImageFormat};
use crate::state::AppState;
use egui::Color32;
use egui_plot::{AxisHints, GridInput, GridMark, HLine, Line, LineStyle, Plot, PlotPoints, Span, VLine};
use measbot_sim::params::fmt_num;
use measbot_sim::report::figure;

/// An egui colour from the report module's palette (one palette for plots and exports).
pub const fn colour(c: figure::Rgb) -> Color32 {
    Color32::from_rgb(c[0], c[1], c[2])
}
use measbot_sim::signals::Signal;

/// Colour of the live trace.
pub const LIVE_COLOUR: Color32 = colour(figure::LIVE_RGB);

/// Colour of baseline `i` (the same baseline has the same colour in every plot and export).
pub fn baseline_colour(i: usize) -> Color32 {
    colour(figure::baseline_rgb(i))
}

/// How to zoom and pan, shown above the plots.
pub const PLOT_HINT: &str =
    "drag sideways: move the time cursor · drag up or down: scroll · Ctrl + scroll or pinch: zoom time · right-drag: box zoom · double-click: whole run";

/// The plots' reduction of a trace to pixel columns (minimum and maximum per column): the
/// report module's, shared with the exported figures.
pub use measbot_sim::report::figure::envelope;

/// Grid marks on 1-2-5 steps (0, 2, 4 … or 0, 5, 10 …) rather than only powers of ten, so that
/// a plot 150 px tall still gets several labelled ticks. Each mark carries the coarsest of three
/// nested steps (s, 5s, 10s; or 2s, 10s, 20s for a step of 2; or 5s, 10s, 50s for 5) that
/// divides it, which sets its line's strength and whether it is labelled.
pub fn nice_grid(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    measbot_sim::report::ticks::ticks(lo, hi, input.base_step_size)
        .into_iter()
        .map(|t| GridMark {
            value: t.value,
            step_size: t.step,
        })
        .collect()
}

/// A small line sample in `colour` (dashed for baselines) followed by its label: the legend.
/// One legend entry: a short line (dashed for a baseline) in the trace's colour and its label.
pub fn legend_entry(ui: &mut egui::Ui, colour: Color32, dashed: bool, label: &str) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(22.0, 12.0), egui::Sense::hover());
    let y = rect.center().y;
    let stroke = egui::Stroke::new(2.0, colour);
    if dashed {
        for k in 0..3 {
            let x = rect.left() + k as f32 * 8.0;
            ui.painter().line_segment([egui::pos2(x, y), egui::pos2(x + 5.0, y)], stroke);
        }
    } else {
        ui.painter()
            .line_segment([egui::pos2(rect.left(), y), egui::pos2(rect.right(), y)], stroke);
    }
    ui.label(egui::RichText::new(label).small());
}

/// A plot's export buttons (SVG, PNG) and its "report" mark, for the end of its header row;
/// `what` names the plot in their accessible labels (`export arm.position as SVG`,
/// `mark arm.position for the report`).
pub fn figure_buttons(ui: &mut egui::Ui, what: &str, marked: bool) -> Option<FigureAction> {
    let mut action = None;
    for (text, format) in [("SVG", ImageFormat::Svg), ("PNG", ImageFormat::Png)] {
        let r = ui.small_button(text).on_hover_text(format!(
            "save {what} as {text}: title, axes with units, legend, baselines and the visible time range"
        ));
        let label = format!("export {what} as {text}");
        r.widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Button, true, &label));
        if r.clicked() {
            action = Some(FigureAction::Export(format));
        }
    }
    let mut on = marked;
    let r = ui
        .checkbox(&mut on, egui::RichText::new("report").small())
        .on_hover_text("put this plot into the report (the Report button writes it)");
    let label = format!("mark {what} for the report");
    r.widget_info(|| egui::WidgetInfo::selected(egui::accesskit::Role::CheckBox, true, on, &label));
    if r.changed() {
        action = Some(FigureAction::ToggleMark);
    }
    action
}

/// The fill of a figure's spans (the regions it marks).
const SPAN_FILL: Color32 = Color32::from_rgba_unmultiplied_const(120, 200, 120, 40);

/// Draws a report [`Figure`] as an egui plot (what is drawn is what exports: the Lab's law plots,
/// the distance sweep), its title, and its export buttons and report mark above it; `what` names
/// it in the buttons' labels and the plot is `figure <what>`. The legend is a row above the
/// plot, as in the exported SVG, so that it hides no curve.
pub fn figure_ui(ui: &mut egui::Ui, state: &mut AppState, key: &str, what: &str, figure: &figure::Figure, height: f32) {
    ui.label(egui::RichText::new(&figure.title).small());
    ui.horizontal(|ui| {
        if let Some(action) = figure_buttons(ui, what, state.is_marked(key)) {
            state.figure_action(key, action);
        }
    });
    let colour = |c: [u8; 3]| egui::Color32::from_rgb(c[0], c[1], c[2]);
    ui.horizontal_wrapped(|ui| {
        for series in &figure.series {
            legend_entry(ui, colour(series.colour), series.dash != figure::Dash::Solid, &series.name);
        }
        for span in &figure.spans {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(22.0, 12.0), egui::Sense::hover());
            ui.painter().rect_filled(rect, 0.0, SPAN_FILL);
            ui.label(egui::RichText::new(&span.label).small());
        }
    });
    let mut plot = Plot::new(key)
        .height(height)
        .x_axis_label(figure.x.label())
        .y_axis_label(figure.y.label())
        .allow_scroll(false);
    if let Some((lo, hi)) = figure.x.range {
        plot = plot.include_x(lo).include_x(hi);
    }
    let resp = plot.show(ui, |p| {
        for span in &figure.spans {
            p.span(
                egui_plot::Span::new(span.label.clone(), span.from..=span.to)
                    .fill(SPAN_FILL)
                    .border_width(1.0),
            );
        }
        for series in &figure.series {
            let style = match series.dash {
                figure::Dash::Solid => LineStyle::Solid,
                figure::Dash::Dashed => LineStyle::dashed_loose(),
                figure::Dash::DenseDashed => LineStyle::dashed_dense(),
                figure::Dash::Dotted => LineStyle::dotted_dense(),
            };
            // a NaN point breaks the line: one egui line per piece, under one legend name
            for piece in series.points.split(|q| !(q[0].is_finite() && q[1].is_finite())) {
                if piece.is_empty() {
                    continue;
                }
                p.line(
                    Line::new(series.name.clone(), PlotPoints::from(piece.to_vec()))
                        .color(colour(series.colour))
                        .width(series.width as f32)
                        .style(style),
                );
            }
        }
    });
    let label = format!("figure {what}");
    resp.response
        .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Image, true, &label));
}

/// Draws the channel picker and the plots.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    let Some(res) = state.result.as_ref() else {
        ui.label("no result yet");
        return;
    };
    ui.horizontal_wrapped(|ui| {
        ui.label("Plot:");
        for (signal, on) in state.shown.iter_mut() {
            if res.signal(*signal).is_some() {
                let r = ui.checkbox(on, signal.name());
                if let Some(sign) = signal.sign_convention() {
                    r.on_hover_text(sign);
                }
            }
        }
    });
    ui.label(egui::RichText::new(PLOT_HINT).small().weak());
    let shown: Vec<usize> = state
        .shown
        .iter()
        .filter(|(_, on)| *on)
        .filter_map(|(signal, _)| res.channels.iter().position(|c| c.name == signal.name()))
        .collect();
    if shown.is_empty() {
        ui.label("pick a signal to plot");
        return;
    }
    let group = egui::Id::unique("measbot time axis");
    // each plot gets its share of the height, but never less than a readable 150 px
    let header = 20.0;
    let h = ((ui.available_height() - 4.0) / shown.len() as f32 - header - 8.0).max(150.0);
    let mut scrub = None;
    let cursor = state.cursor_s;
    let t_end = state.run.t_end;
    let generation = state.generation;
    let limits = state.analysis.as_ref().map(|a| a.limits.as_slice()).unwrap_or(&[]);
    let before_step = state.run.before_step_note().map(|_| ("arm drops".to_string(), note_end(state)));
    let mut actions: Vec<(String, FigureAction)> = Vec::new();
    let mut ranges: Vec<(String, Option<(f64, f64)>)> = Vec::new();
    egui::ScrollArea::vertical().id_salt("plots").show(ui, |ui| {
        for &c in &shown {
            let ch = &res.channels[c];
            let unit = ch.unit;
            let name = ch.name.as_str();
            let key = plot_key(name);
            ui.horizontal_wrapped(|ui| {
                ui.strong(format!("{name} [{unit}]"));
                if let Some(sign) = Signal::from_name(name).and_then(Signal::sign_convention) {
                    // the convention's name beside the title (one line), its definition on hover
                    let short = sign.split_once(':').map_or(sign, |(s, _)| s);
                    ui.label(egui::RichText::new(short).small().weak()).on_hover_text(sign);
                }
                legend_entry(ui, LIVE_COLOUR, false, "live");
                for (i, p) in state.pinned.iter().enumerate() {
                    if p.channel(name).is_some() {
                        legend_entry(ui, baseline_colour(i), true, &format!("baseline {}: {}", i + 1, p.label));
                    }
                }
                if let Some(a) = figure_buttons(ui, name, state.is_marked(&key)) {
                    actions.push((key.clone(), a));
                }
            });
            let mut traces = vec![Trace {
                name: format!("{name} (live)"),
                times: &res.times,
                values: &ch.values,
                style: TraceStyle::Live,
                cache: Some((egui::Id::unique(("envelope live", name)), generation)),
            }];
            for (i, p) in state.pinned.iter().enumerate() {
                if let Some(v) = p.channel(name) {
                    traces.push(Trace {
                        name: format!("baseline {}: {}", i + 1, p.label),
                        times: &p.times,
                        values: v,
                        style: TraceStyle::Baseline(i),
                        cache: Some((egui::Id::unique(("envelope baseline", i, name)), p.id)),
                    });
                }
            }
            let out = time_plot(
                ui,
                TimePlot {
                    id: egui::Id::unique(("plot", name)),
                    what: name,
                    unit,
                    height: h,
                    group,
                    t_end,
                    traces,
                    cursor: Some(cursor),
                    limits: figure::limits_drawn(limits, name, &ch.values)
                        .into_iter()
                        .map(|l| (format!("limit: {}", l.description), l.channel_limit))
                        .collect(),
                    shaded: before_step.clone(),
                    t63: None,
                },
            );
            ranges.push((key.clone(), out.range));
            if let Some(x) = out.scrub {
                scrub = Some(x);
            }
        }
    });
    record_ranges(state, ranges);
    for (key, a) in actions {
        state.figure_action(&key, a);
    }
    if let Some(x) = scrub {
        state.cursor_s = x.clamp(0.0, state.run.t_end);
        state.playing = false;
    }
}

/// How a trace is drawn: the live run solid on top, a baseline dashed in its colour, a compared
/// reference dotted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TraceStyle {
    /// The current run.
    Live,
    /// Pinned baseline `i`.
    Baseline(usize),
    /// A compared model's trace (the workbench's comparison).
    Reference(Color32),
}

/// One trace of a [`time_plot`]: its legend name, samples, style and, to reuse its reduction to
/// pixel columns between frames, a memory id with the generation of its data.
pub struct Trace<'a> {
    /// Legend name (`arm.position (live)`, `baseline 1: …`).
    pub name: String,
    /// Sample times [s].
    pub times: &'a [f64],
    /// Samples [unit of the plot].
    pub values: &'a [f64],
    /// How it is drawn.
    pub style: TraceStyle,
    /// (memory id, data generation) of its cached envelope; None: reduced every frame.
    pub cache: Option<(egui::Id, u64)>,
}

/// Everything one time plot shows: the Scenarios' plots and the workbench's draw through it.
pub struct TimePlot<'a> {
    /// The plot's id (unique per plot).
    pub id: egui::Id,
    /// What it plots (its accessible label is `plot <what>`).
    pub what: &'a str,
    /// Unit of the values (the hover read-out's).
    pub unit: &'a str,
    /// Height [points].
    pub height: f32,
    /// The time-axis group the plot is linked in (zoom and cursor).
    pub group: egui::Id,
    /// End of the run [s]: the time range shown unzoomed is 0 … t_end.
    pub t_end: f64,
    /// The traces, drawn in order with the live one last (on top).
    pub traces: Vec<Trace<'a>>,
    /// The shared time cursor [s], if the plots have one (dragging sideways moves it).
    pub cursor: Option<f64>,
    /// Limit lines drawn at ± each value (label, value).
    pub limits: Vec<(String, f64)>,
    /// A shaded time span from 0 to the given time (label, end [s]).
    pub shaded: Option<(String, f64)>,
    /// The 63.2 % point of the step response (time [s], value), marked and labelled.
    pub t63: Option<(f64, f64)>,
}

/// What one [`time_plot`] reports: a scrub of the time cursor and the visible time range.
pub struct PlotOutcome {
    /// The time [s] the pointer scrubbed the cursor to (a click or a sideways drag).
    pub scrub: Option<f64>,
    /// The visible time range when zoomed (None: the whole run).
    pub range: Option<(f64, f64)>,
}

/// A tick label exact to its step (`0.05`, `0.10`, `0.15` with a step of 0.05, not `0.1` three
/// times): as many decimals as the step needs, the exponent form for tiny or huge values.
pub fn tick_label(value: f64, step: f64) -> String {
    let step = if step.is_finite() && step > 0.0 { step } else { 1.0 };
    let v = (value / step).round() * step;
    if v == 0.0 {
        return "0".into();
    }
    let decimals = (-step.log10() - 1e-9).ceil().max(0.0) as usize;
    if decimals <= 5 && v.abs() < 1e6 {
        format!("{v:.decimals$}")
    } else {
        fmt_num(v)
    }
}

/// The value of the trace `values` at `times` at time `t` [s], linearly interpolated between
/// the samples around it (the hover read-out); `None` outside the trace's time range.
pub fn value_at(times: &[f64], values: &[f64], t: f64) -> Option<f64> {
    let n = times.len().min(values.len());
    let (first, last) = (*times.first()?, *times.get(n.checked_sub(1)?)?);
    if !(t >= first && t <= last) {
        return None;
    }
    // the first sample at or after t (a step's two samples at one time: the later value)
    let k = times[..n].partition_point(|x| *x < t).min(n - 1);
    if k == 0 || times[k] == t {
        let same = times[k..n].partition_point(|x| *x == times[k]);
        return values.get(k + same.saturating_sub(1)).copied();
    }
    let (t0, t1, v0, v1) = (times[k - 1], times[k], values[k - 1], values[k]);
    Some(v0 + (v1 - v0) * (t - t0) / (t1 - t0))
}

/// How a drag on a plot is read, decided once it has moved a few points: sideways scrubs the
/// time cursor, up or down scrolls the page (a phone's swipe).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Gesture {
    Scrub,
    Scroll,
}

/// Points a drag moves before it is read as a scrub or a scroll.
const GESTURE_SLOP: f32 = 6.0;

/// Draws one time plot: nice ticks labelled exactly ([`nice_grid`], [`tick_label`]), the hover
/// read-out with time and unit, the traces reduced to pixel columns, limit lines, the cursor,
/// the 63.2 % mark; a click or a sideways drag scrubs the cursor, a vertical drag scrolls the
/// page around the plot.
pub fn time_plot(ui: &mut egui::Ui, p: TimePlot) -> PlotOutcome {
    let unit = p.unit.to_string();
    let hover_unit = unit.clone();
    // the live trace first in the read-out, then the baselines and references
    let mut readout: Vec<(String, &[f64], &[f64])> = Vec::new();
    for live in [true, false] {
        for t in p.traces.iter().filter(|t| (t.style == TraceStyle::Live) == live) {
            readout.push((t.name.clone(), t.times, t.values));
        }
    }
    let axis_step = |mark: GridMark, _: &std::ops::RangeInclusive<f64>| tick_label(mark.value, mark.step_size);
    let mut plot = Plot::new(p.id)
        .height(p.height)
        .link_axis(p.group, [true, false])
        .allow_drag(false)
        .allow_scroll(false)
        .allow_zoom([true, false])
        .allow_boxed_zoom(true)
        // on the panel colour: no extra layer of pixels (see `ui::panel_frame`)
        .show_background(false)
        .x_grid_spacer(nice_grid)
        .y_grid_spacer(nice_grid)
        .custom_x_axes(vec![AxisHints::new_x()
            .label("time [s]")
            .label_spacing(36.0..=48.0)
            .formatter(axis_step)])
        .custom_y_axes(vec![AxisHints::new_y()
            .label_spacing(16.0..=24.0)
            .min_thickness(48.0)
            .formatter(axis_step)])
        .label_formatter(move |hp| {
            // the traces' values at the hovered time, wherever the pointer is vertically (the
            // pointer's own y is no value of the model)
            let t = match hp {
                egui_plot::HoverPosition::NearDataPoint { position, .. } | egui_plot::HoverPosition::Elsewhere { position } => position.x,
            };
            let mut text = format!("t = {t:.4} s");
            for (name, times, values) in &readout {
                if let Some(v) = value_at(times, values, t) {
                    text.push_str(&format!("\n{name}: {} {hover_unit}", fmt_num(v)));
                }
            }
            Some(text)
        });
    if p.cursor.is_some() {
        plot = plot.link_cursor(p.group, [true, false]);
    }
    let gesture_id = p.id.with("gesture");
    let t_end = p.t_end;
    // egui_plot senses the pointer with an automatic id, numbered after the widgets laid out
    // before it: a scrub that changes the text above the plot (the limit line, the animation's
    // read-out) would renumber it mid-drag and end the drag. A scope with the plot's own id
    // keeps it the same.
    let scope = egui::UiBuilder::new().scope_id(p.id.with("scope"));
    let resp = ui
        .scope_builder(scope, |ui| {
            plot.show(ui, |pui| {
                let bounds = pui.plot_bounds();
                let zoomed = !pui.auto_bounds().x && bounds.is_valid();
                let range = if zoomed { (bounds.min()[0], bounds.max()[0]) } else { (0.0, t_end) };
                let screen = super::plot_cache::Screen::of(pui.transform());
                if let Some((label, end)) = &p.shaded {
                    pui.span(
                        Span::new(label.clone(), 0.0..=*end)
                            .fill(Color32::from_rgba_unmultiplied(128, 128, 128, 24))
                            .border_width(0.0),
                    );
                }
                for (label, value) in &p.limits {
                    for sign in [1.0, -1.0] {
                        pui.hline(
                            HLine::new(label.clone(), sign * value)
                                .color(colour(figure::LIMIT_RGB))
                                .style(LineStyle::dashed_dense())
                                .width(1.0),
                        );
                    }
                }
                // baselines and references first, the live trace last, on top
                let mut order: Vec<&Trace> = p.traces.iter().filter(|t| t.style != TraceStyle::Live).collect();
                order.extend(p.traces.iter().filter(|t| t.style == TraceStyle::Live));
                for t in order {
                    let points = match t.cache {
                        Some((id, generation)) => super::plot_cache::trace(pui.ctx(), id, generation, (t.times, t.values), range, screen),
                        None => envelope(t.times, t.values, range, screen.columns),
                    };
                    let line = Line::new(t.name.clone(), PlotPoints::from(points));
                    pui.line(match t.style {
                        TraceStyle::Live => line.color(LIVE_COLOUR).width(1.5),
                        TraceStyle::Baseline(i) => line.color(baseline_colour(i)).style(LineStyle::dashed_loose()).width(2.0),
                        TraceStyle::Reference(c) => line.color(c).style(LineStyle::dotted_dense()).width(2.0),
                    });
                }
                if let Some((t63, y63)) = p.t63 {
                    pui.points(
                        egui_plot::Points::new(format!("63.2 % at t = {} s", fmt_num(t63)), vec![[t63, y63]])
                            .radius(3.5)
                            .color(LIVE_COLOUR),
                    );
                    pui.vline(VLine::new("63.2 % time", t63).style(LineStyle::dotted_dense()).width(1.0));
                }
                if let Some(cursor) = p.cursor {
                    pui.vline(VLine::new("time cursor", cursor).width(1.0));
                }
                let r = pui.response();
                // a drag is a scrub or a scroll, decided by its first few points of travel
                let gesture = if r.dragged_by(egui::PointerButton::Primary) {
                    let travel = pui.ctx().input(|i| match (i.pointer.press_origin(), i.pointer.latest_pos()) {
                        (Some(a), Some(b)) => b - a,
                        _ => egui::Vec2::ZERO,
                    });
                    let known = pui.ctx().data(|d| d.get_temp::<Gesture>(gesture_id));
                    let g = match known {
                        Some(g) if !r.drag_started() => Some(g),
                        _ if travel.length() < GESTURE_SLOP => None,
                        _ if travel.y.abs() > travel.x.abs() => Some(Gesture::Scroll),
                        _ => Some(Gesture::Scrub),
                    };
                    if let Some(g) = g {
                        pui.ctx().data_mut(|d| d.insert_temp(gesture_id, g));
                    }
                    g
                } else {
                    pui.ctx().data_mut(|d| d.remove::<Gesture>(gesture_id));
                    None
                };
                // the time under the pointer now (`pointer_coordinate` lags a frame behind a drag: it
                // expects the plot to pan with it, which these plots do not)
                let under = || pui.ctx().input(|i| i.pointer.latest_pos()).map(|q| pui.plot_from_screen(q).x);
                let scrub = match gesture {
                    Some(Gesture::Scrub) => under(),
                    _ if r.clicked() => under(),
                    _ => None,
                };
                let scroll = (gesture == Some(Gesture::Scroll)).then(|| r.drag_delta());
                (scrub.filter(|_| p.cursor.is_some()), scroll, zoomed.then_some(range))
            })
        })
        .inner;
    let label = format!("plot {}", p.what);
    resp.response
        .widget_info(|| egui::WidgetInfo::labeled(egui::accesskit::Role::Image, true, &label));
    let (scrub, scroll, range) = resp.inner;
    if let Some(delta) = scroll {
        // the page moves with the finger
        ui.scroll_with_delta_animation(egui::vec2(0.0, delta.y), egui::style::ScrollAnimation::none());
    }
    PlotOutcome { scrub, range }
}

/// Keeps each plot's visible x range for its export (`None`: the whole run).
pub fn record_ranges(state: &mut AppState, ranges: Vec<(String, Option<(f64, f64)>)>) {
    for (key, range) in ranges {
        match range {
            Some(r) if r.0.is_finite() && r.1.is_finite() && r.0 < r.1 => {
                state.plot_ranges.insert(key, r);
            }
            _ => {
                state.plot_ranges.remove(&key);
            }
        }
    }
}

fn note_end(state: &AppState) -> f64 {
    state
        .run
        .params
        .get(measbot_sim::params::ParamKey::InputStepTime)
        .min(state.run.t_end)
}

#[cfg(test)]
mod tests {
    use super::{envelope, tick_label, value_at};

    #[test]
    fn tick_labels_are_exact_to_their_step_and_never_repeat() {
        // egui_plot's default rounds −log10(step) and wrote 0.05, 0.10, 0.15 as "0.1" three times
        assert_eq!(tick_label(0.05, 0.05), "0.05");
        assert_eq!(tick_label(0.1, 0.05), "0.10");
        assert_eq!(tick_label(0.15000000000000002, 0.05), "0.15");
        assert_eq!(tick_label(0.5, 0.5), "0.5");
        assert_eq!(tick_label(-0.0, 0.5), "0");
        assert_eq!(tick_label(2e-5, 1e-5), "0.00002");
        assert_eq!(tick_label(2e-7, 1e-7), "2e-7");
        assert_eq!(tick_label(75000.0, 5000.0), "75000");
        for (lo, hi, base) in [
            (0.0, 0.3, 0.005),
            (-0.02, 0.41, 0.002),
            (0.0, 2.5e-4, 1e-6),
            (1.0, 1.0001, 1e-6),
            (-3e6, 4e6, 1e5),
        ] {
            let labels: Vec<String> = measbot_sim::report::ticks::ticks(lo, hi, base)
                .into_iter()
                .map(|t| tick_label(t.value, t.step))
                .collect();
            let mut unique = labels.clone();
            unique.sort();
            unique.dedup();
            assert_eq!(unique.len(), labels.len(), "{lo}..{hi}: {labels:?}");
        }
    }

    #[test]
    fn the_read_out_interpolates_the_trace_and_takes_a_steps_later_value() {
        let (t, v) = ([0.0, 1.0, 1.0, 3.0], [0.0, 2.0, 5.0, 9.0]);
        assert_eq!(value_at(&t, &v, 0.5), Some(1.0));
        assert_eq!(value_at(&t, &v, 1.0), Some(5.0), "at the step: the value after it");
        assert_eq!(value_at(&t, &v, 2.0), Some(7.0));
        assert_eq!(value_at(&t, &v, 0.0), Some(0.0));
        assert_eq!(value_at(&t, &v, 3.0), Some(9.0));
        assert_eq!(value_at(&t, &v, 3.5), None);
        assert_eq!(value_at(&[], &[], 0.0), None);
    }

    fn sine(n: usize, dt: f64) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let y = t.iter().map(|t| (2.0 * std::f64::consts::PI * 19.5 * t).sin()).collect();
        (t, y)
    }

    #[test]
    fn the_envelope_keeps_every_column_extreme() {
        let (t, y) = sine(10_001, 1e-3);
        let d = envelope(&t, &y, (0.0, 10.0), 500);
        assert!(d.len() <= 1002, "{}", d.len());
        assert!(d.windows(2).all(|w| w[1][0] >= w[0][0]), "in time order");
        // no peak is lost: every sample is matched or exceeded, up and down, by a kept point
        // less than one column (0.02 s) away
        let width = 10.0 / 500.0;
        for (s, v) in t.iter().zip(&y) {
            let near: Vec<f64> = d.iter().filter(|p| (p[0] - s).abs() < width).map(|p| p[1]).collect();
            assert!(near.iter().any(|u| u >= v) && near.iter().any(|u| u <= v), "sample at t = {s}");
        }
        // and the reduction keeps the real extremes, not interpolated ones
        assert!(d.iter().all(|p| y[(p[0] * 1e3).round() as usize] == p[1]));
    }

    #[test]
    fn a_zoomed_envelope_uses_the_full_resolution_samples() {
        let (t, y) = sine(10_001, 1e-3);
        // 0.199 s = 199 samples on 800 columns: every sample of the range is drawn
        let d = envelope(&t, &y, (3.0005, 3.1995), 800);
        assert_eq!(d.len(), 201, "199 samples inside plus the neighbours at both ends");
        assert_eq!(d[0][0], t[3000]);
        assert_eq!(d[d.len() - 1][0], t[3200]);
        assert!(
            envelope(&t, &y, (20.0, 30.0), 100).len() <= 1,
            "nothing past the end but the last sample"
        );
    }
}
