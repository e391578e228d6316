//! Live time plots with linked time axes, hover read-out, legends, dashed baselines and the
//! shared time cursor (drag on a plot to scrub).

use crate::state::AppState;
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints, VLine};

/// Reduces a series to at most about `2·buckets` points, keeping each bucket's minimum and
/// maximum so oscillations keep their envelope on screen.
pub fn decimate(t: &[f64], y: &[f64], buckets: usize) -> Vec<[f64; 2]> {
    let n = t.len().min(y.len());
    if n <= 2 * buckets {
        return (0..n).map(|k| [t[k], y[k]]).collect();
    }
    let size = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    let mut k = 0;
    while k < n {
        let end = (k + size).min(n);
        let (mut imin, mut imax) = (k, k);
        for j in k..end {
            if y[j] < y[imin] {
                imin = j;
            }
            if y[j] > y[imax] {
                imax = j;
            }
        }
        let (a, b) = if imin <= imax { (imin, imax) } else { (imax, imin) };
        out.push([t[a], y[a]]);
        if b != a {
            out.push([t[b], y[b]]);
        }
        k = end;
    }
    out
}

/// Draws the channel picker and the plots.
pub fn show(ui: &mut egui::Ui, state: &mut AppState) {
    let Some(res) = state.result.as_ref() else {
        ui.label("no result yet");
        return;
    };
    ui.horizontal_wrapped(|ui| {
        ui.label("Plot:");
        for (name, on) in state.shown.iter_mut() {
            if res.channel(name).is_some() {
                ui.checkbox(on, name.as_str());
            }
        }
    });
    let shown: Vec<String> = state
        .shown
        .iter()
        .filter(|(n, on)| *on && res.channel(n).is_some())
        .map(|(n, _)| n.clone())
        .collect();
    if shown.is_empty() {
        ui.label("pick a signal to plot");
        return;
    }
    let group = egui::Id::unique("measbot time axis");
    let h = ((ui.available_height() - 8.0) / shown.len() as f32 - 6.0).max(90.0);
    let mut scrub = None;
    let cursor = state.cursor_s;
    let width_px = ui.available_width().max(200.0) as usize;
    egui::ScrollArea::vertical().id_salt("plots").show(ui, |ui| {
        for name in &shown {
            let ch = res.channels.iter().find(|c| &c.name == name).expect("shown");
            let unit = ch.unit;
            let resp = Plot::new(format!("plot {name}"))
                .height(h)
                .link_axis(group, [true, false])
                .link_cursor(group, [true, false])
                .allow_drag(false)
                .allow_boxed_zoom(true)
                .legend(Legend::default())
                .x_axis_label("time [s]")
                .y_axis_label(format!("[{unit}]"))
                .label_formatter(move |hp| match hp {
                    egui_plot::HoverPosition::NearDataPoint { plot_name, position, .. } => {
                        Some(format!("{plot_name}\nt = {:.4} s\n{:.6} {unit}", position.x, position.y))
                    }
                    egui_plot::HoverPosition::Elsewhere { position } => Some(format!("t = {:.4} s\n{:.6} {unit}", position.x, position.y)),
                })
                .show(ui, |pui| {
                    for (i, p) in state.pinned.iter().enumerate() {
                        if let Some(v) = p.channel(name) {
                            pui.line(
                                Line::new(
                                    format!("baseline {}: {}", i + 1, p.label),
                                    PlotPoints::from(decimate(&p.times, v, width_px)),
                                )
                                .style(LineStyle::dashed_loose())
                                .width(1.2),
                            );
                        }
                    }
                    pui.line(
                        Line::new(
                            format!("{name} (live)"),
                            PlotPoints::from(decimate(&res.times, &ch.values, width_px)),
                        )
                        .width(1.6),
                    );
                    pui.vline(VLine::new("cursor", cursor).width(1.0));
                    if pui.response().dragged() || pui.response().clicked() {
                        pui.pointer_coordinate().map(|p| p.x)
                    } else {
                        None
                    }
                });
            if let Some(x) = resp.inner {
                scrub = Some(x);
            }
        }
    });
    if let Some(x) = scrub {
        state.cursor_s = x.clamp(0.0, state.run.t_end);
        state.playing = false;
    }
}

#[cfg(test)]
mod tests {
    use super::decimate;

    #[test]
    fn decimation_keeps_the_envelope() {
        let t: Vec<f64> = (0..10_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t.iter().map(|t| (2.0 * std::f64::consts::PI * 19.5 * t).sin()).collect();
        let d = decimate(&t, &y, 500);
        assert!(d.len() <= 1002);
        let max = d.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
        let min = d.iter().map(|p| p[1]).fold(f64::MAX, f64::min);
        assert!(max > 0.999 && min < -0.999);
        assert!(d.windows(2).all(|w| w[1][0] >= w[0][0]));
    }
}
