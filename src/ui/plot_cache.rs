//! What a live plot draws of a trace, reduced for the plot's pixels and kept between frames.
//!
//! Two reductions, each with its error bound in screen pixels:
//! 1. [`envelope`]: the samples inside the visible time range, the minimum and the maximum of each
//!    pixel column in time order (at most two points per column; no peak is lost);
//! 2. [`simplify`]: of those, the points whose removal moves the drawn polyline by at most
//!    [`TOLERANCE_PX`] are dropped (Ramer–Douglas–Peucker in pixel coordinates), keeping one at
//!    least every [`MAX_GAP_PX`] so that the hover read-out still finds a sample under the
//!    pointer. A smooth stretch of a hundred columns becomes a dozen segments, so egui
//!    tessellates, and the (software) rasteriser draws, that many fewer triangles: a 1.5 px line
//!    is four vertices per point.
//!
//! The pixel scale is an upper bound of the plot's: x from the visible time range over the frame's
//! width, y from the points' own range over the frame's height (egui_plot's automatic bounds hold
//! at least that range), or the plot's actual scale when that is finer (a box zoom). The result
//! stays in the UI's memory under the trace's id while its data (`generation`), time range and
//! scale are unchanged: a hover, a scrub or an animation frame reuses it.

use measbot_sim::report::figure::envelope;
use std::sync::Arc;

/// Largest distance [px] between a dropped point and the polyline that is drawn instead: a
/// quarter of a pixel, under the 1.5 px line's own anti-aliasing fringe.
pub const TOLERANCE_PX: f64 = 0.25;

/// Largest horizontal distance [px] between two kept points where samples lie between them:
/// under twice egui's hover radius (5 px), so a pointer on the line is always near a sample.
pub const MAX_GAP_PX: f64 = 8.0;

/// The pixel scale a trace is reduced for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Screen {
    /// Pixel columns of the plot's frame (the envelope's columns).
    pub columns: usize,
    /// Height of the plot's frame [px].
    pub height_px: f64,
    /// The plot's current vertical scale [px per unit of the channel] (its transform).
    pub px_per_y: f64,
}

impl Screen {
    /// The scale of the plot drawn through `transform` (its frame's size and its y scale).
    pub fn of(transform: &egui_plot::PlotTransform) -> Self {
        let frame = transform.frame();
        Screen {
            columns: frame.width().max(100.0) as usize,
            height_px: f64::from(frame.height().max(1.0)),
            px_per_y: transform.dpos_dvalue_y().abs(),
        }
    }
}

/// The points drawn of the trace (`t` [s], `y`) over `t_range` [s] on `screen`: [`envelope`],
/// then [`simplify`] at [`TOLERANCE_PX`]; kept in `ctx`'s memory under `id` and recomputed only
/// when `generation` (the data), the range or the scale changed.
pub fn trace(
    ctx: &egui::Context,
    id: egui::Id,
    generation: u64,
    (t, y): (&[f64], &[f64]),
    t_range: (f64, f64),
    screen: Screen,
) -> Vec<[f64; 2]> {
    type Key = (u64, u64, u64, usize, u64, u64);
    let key: Key = (
        generation,
        t_range.0.to_bits(),
        t_range.1.to_bits(),
        screen.columns,
        screen.height_px.to_bits(),
        screen.px_per_y.to_bits(),
    );
    if let Some((k, points)) = ctx.data(|d| d.get_temp::<(Key, Arc<Vec<[f64; 2]>>)>(id)) {
        if k == key {
            return points.as_ref().clone();
        }
    }
    let reduced = envelope(t, y, t_range, screen.columns);
    let span_t = (t_range.1 - t_range.0).abs();
    let (lo, hi) = reduced
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[1]), hi.max(p[1])));
    // px per unit: the finer of the data's own extent over the frame and the plot's scale
    let px_x = if span_t > 0.0 {
        screen.columns as f64 / span_t
    } else {
        f64::INFINITY
    };
    let px_y = if hi > lo {
        (screen.height_px / (hi - lo)).max(screen.px_per_y)
    } else {
        f64::INFINITY
    };
    let points = simplify(&reduced, [px_x, px_y], TOLERANCE_PX, MAX_GAP_PX);
    ctx.data_mut(|d| d.insert_temp(id, (key, Arc::new(points.clone()))));
    points
}

/// `points` without those that lie within `tolerance_px` of the polyline through the kept ones,
/// distances measured in pixels (`px_per_unit`: pixels per unit of x and of y): Ramer–Douglas–
/// Peucker, where a stretch wider than `max_gap_px` that holds points is also split (at its
/// middle point). The first and the last point are always kept, and so is every point of a
/// polyline with a non-finite coordinate or scale (nothing is dropped that cannot be measured).
pub fn simplify(points: &[[f64; 2]], px_per_unit: [f64; 2], tolerance_px: f64, max_gap_px: f64) -> Vec<[f64; 2]> {
    let n = points.len();
    let measurable = px_per_unit.iter().all(|s| s.is_finite() && *s > 0.0) && points.iter().all(|p| p[0].is_finite() && p[1].is_finite());
    if n <= 2 || !measurable {
        return points.to_vec();
    }
    let px = |p: &[f64; 2]| [p[0] * px_per_unit[0], p[1] * px_per_unit[1]];
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut open = vec![(0, n - 1)];
    while let Some((a, b)) = open.pop() {
        let (pa, pb) = (px(&points[a]), px(&points[b]));
        let mut worst = (0.0, a);
        for (k, p) in points.iter().enumerate().take(b).skip(a + 1) {
            let d = segment_distance(px(p), pa, pb);
            if d > worst.0 {
                worst = (d, k);
            }
        }
        let split = if worst.0 > tolerance_px {
            worst.1
        } else if b > a + 1 && (pb[0] - pa[0]).abs() > max_gap_px {
            (a + b) / 2
        } else {
            continue;
        };
        keep[split] = true;
        open.push((a, split));
        open.push((split, b));
    }
    points.iter().zip(&keep).filter(|(_, k)| **k).map(|(p, _)| *p).collect()
}

/// Distance from `p` to the segment from `a` to `b`.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let s = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((p[0] - a[0] - s * dx).powi(2) + (p[1] - a[1] - s * dy).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance from `p` to the polyline `line` (its nearest segment), by brute force.
    fn polyline_distance(p: [f64; 2], line: &[[f64; 2]]) -> f64 {
        line.windows(2)
            .map(|w| segment_distance(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    }

    /// A decaying 19.5 Hz oscillation after a step, like the arm's position: 10 001 samples.
    fn ringing() -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=10_000).map(|k| k as f64 * 1e-3).collect();
        let y = t
            .iter()
            .map(|&t| 1.0 - (-0.8 * t).exp() * (2.0 * std::f64::consts::PI * 19.5 * t).cos())
            .collect();
        (t, y)
    }

    #[test]
    fn every_dropped_point_stays_within_the_tolerance_of_the_drawn_line() {
        let (t, y) = ringing();
        let env = envelope(&t, &y, (0.0, 10.0), 1200);
        // a 1200 × 300 px plot of y in [0, 2]
        let scale = [1200.0 / 10.0, 300.0 / 2.0];
        let s = simplify(&env, scale, TOLERANCE_PX, MAX_GAP_PX);
        let px = |p: &[f64; 2]| [p[0] * scale[0], p[1] * scale[1]];
        let drawn: Vec<[f64; 2]> = s.iter().map(px).collect();
        let worst = env.iter().map(|p| polyline_distance(px(p), &drawn)).fold(0.0, f64::max);
        assert!(worst <= TOLERANCE_PX + 1e-9, "worst {worst} px");
        // the kept points are envelope points, in time order, first and last among them
        assert!(s.iter().all(|p| env.contains(p)));
        assert!(s.windows(2).all(|w| w[1][0] > w[0][0]));
        assert_eq!((s[0], s[s.len() - 1]), (env[0], env[env.len() - 1]));
        // the decayed tail is almost straight: far fewer points than the envelope's two per column
        assert!(s.len() * 2 < env.len(), "{} of {}", s.len(), env.len());
        // and a sample at least every MAX_GAP_PX wherever the envelope had one in between
        for w in s.windows(2) {
            let inside = env.iter().any(|p| p[0] > w[0][0] && p[0] < w[1][0]);
            assert!(!inside || (w[1][0] - w[0][0]) * scale[0] <= MAX_GAP_PX, "gap {:?}", w);
        }
    }

    #[test]
    fn a_one_sample_spike_and_a_step_survive() {
        // flat, one spike of one sample at t = 5 s, a step at t = 7 s
        let t: Vec<f64> = (0..=10_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                if k == 5000 {
                    3.0
                } else if t >= 7.0 {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        let env = envelope(&t, &y, (0.0, 10.0), 1000);
        let s = simplify(&env, [100.0, 100.0], TOLERANCE_PX, f64::INFINITY);
        assert!(s.contains(&[5.0, 3.0]), "the spike's peak is kept");
        assert!(
            s.iter().any(|p| p[1] == 0.0 && p[0] < 7.0 && p[0] > 6.9),
            "the corner before the step"
        );
        assert!(
            s.iter().any(|p| p[1] == 1.0 && p[0] >= 7.0 && p[0] < 7.1),
            "the corner after the step"
        );
        // a flat line with a spike and a step: a handful of corners, not a thousand columns
        assert!(s.len() <= 10, "{s:?}");
    }

    #[test]
    fn what_cannot_be_measured_is_kept_whole() {
        let p = vec![[0.0, 0.0], [1.0, f64::NAN], [2.0, 0.0], [3.0, 0.0]];
        assert_eq!(simplify(&p, [1.0, 1.0], 0.25, f64::INFINITY).len(), 4);
        let q = vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert_eq!(simplify(&q, [f64::INFINITY, 1.0], 0.25, f64::INFINITY).len(), 3);
        // a straight line at a finite scale: its ends only
        assert_eq!(simplify(&q, [1.0, 1.0], 0.25, f64::INFINITY), vec![[0.0, 0.0], [2.0, 0.0]]);
        // with a gap of at most 1 px the middle point stays
        assert_eq!(simplify(&q, [1.0, 1.0], 0.25, 1.0).len(), 3);
    }
}
