//! The time plots of both tabs, drawn by one function (`ui::plots::time_plot`): tick labels
//! exact to their step, the hover read-out with its unit, the 63.2 % mark in the workbench, and
//! on a touch screen a vertical swipe that scrolls the page while a sideways drag scrubs.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::AppState;
use measbot_sim::scenario::Scenario;

mod support;
use support::pointer::drag;

fn harness(w: f32, h: f32) -> Harness<'static, AppState> {
    let mut h = Harness::builder().with_size(egui::vec2(w, h)).with_max_steps(64).build_ui_state(
        |ui, state: &mut AppState| measbot::ui::show(ui, state),
        AppState::new(Scenario::RobotCurrentStep),
    );
    h.run();
    h
}

/// Every text painted in the last frame, with its rectangle on screen.
fn painted_texts(h: &Harness<'static, AppState>) -> Vec<(egui::Rect, String)> {
    fn walk(shape: &egui::Shape, out: &mut Vec<(egui::Rect, String)>) {
        match shape {
            egui::Shape::Text(t) => out.push((t.galley.rect.translate(t.pos.to_vec2()), t.galley.text().to_string())),
            egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for s in &h.output().shapes {
        walk(&s.shape, &mut out);
    }
    out
}

/// The tick labels around plot `rect`: (the y axis's, the x axis's), each a list of texts that
/// read as numbers, left of the plot area and below it.
fn tick_labels(h: &Harness<'static, AppState>, rect: egui::Rect) -> (Vec<String>, Vec<String>) {
    let numeric = |s: &str| s.trim().replace('−', "-").parse::<f64>().is_ok();
    let texts = painted_texts(h);
    let y: Vec<String> = texts
        .iter()
        .filter(|(r, s)| numeric(s) && r.center().x < rect.left() + 50.0 && r.center().y > rect.top() && r.center().y < rect.bottom())
        .map(|(_, s)| s.clone())
        .collect();
    let x: Vec<String> = texts
        .iter()
        .filter(|(r, s)| {
            numeric(s)
                && r.center().y > rect.bottom() - 30.0
                && r.center().y < rect.bottom() + 30.0
                && r.center().x > rect.left() + 50.0
                && r.center().x < rect.right()
        })
        .map(|(_, s)| s.clone())
        .collect();
    (y, x)
}

fn distinct(labels: &[String]) -> bool {
    let mut s = labels.to_vec();
    s.sort();
    s.dedup();
    s.len() == labels.len()
}

/// Issue 18 §3.8: the workbench's plots label their ticks once each, read the value under the
/// pointer with its unit, and mark the 63.2 % point of the step response.
#[test]
fn a_workbench_plot_reads_out_values_with_units_and_labels_each_tick_once() {
    // tall enough for the current's plot to be wholly in view
    let mut h = harness(1440.0, 1400.0);
    h.state_mut().workbench.open_scenario(Scenario::MotorLockedRotor).expect("opens");
    h.get_by_label("Workbench").click();
    h.run();
    let run = h.state().workbench.run.clone().expect("simulated");
    let ch = run
        .simulation
        .channels
        .iter()
        .find(|c| c.name.ends_with(".i"))
        .expect("a current plotted")
        .clone();
    let rect = h.get_by_label(&format!("plot {}", ch.name)).rect();
    let (y, x) = tick_labels(&h, rect);
    let all = painted_texts(&h);
    eprintln!(
        "rect {rect:?}; {} texts: {:?}",
        all.len(),
        all.iter()
            .filter(|(r, _)| r.intersects(rect.expand(80.0)))
            .take(40)
            .collect::<Vec<_>>()
    );
    assert!(y.len() >= 3 && x.len() >= 3, "ticks on both axes: y {y:?}, x {x:?}");
    assert!(distinct(&y), "y tick labels repeat: {y:?}");
    assert!(distinct(&x), "x tick labels repeat: {x:?}");
    // hovering shows time and value with the unit
    h.hover_at(rect.center());
    h.run();
    let shown: Vec<String> = painted_texts(&h).into_iter().map(|(_, s)| s).collect();
    assert!(
        shown
            .iter()
            .any(|s| s.contains("t = ") && s.contains(" s\n") && s.trim_end().ends_with(&format!(" {}", ch.unit))),
        "a read-out with the unit {}: {shown:?}",
        ch.unit
    );
    // the 63.2 % time is said under the plot's name and marked on the trace
    let step = run.steps.iter().find(|s| s.variable == ch.name).expect("a readout");
    let t63 = step.t63_s.expect("a step response");
    let said = format!("63.2 % time {} ms", measbot_sim::params::fmt_num(t63 * 1e3));
    assert!(h.query_by_label_contains(&said).is_some(), "{said}");
}

/// Issue 18 §3.6: on a plot a vertical swipe scrolls the page (it scrubbed the time before) and
/// a sideways drag scrubs the time cursor.
#[test]
fn a_vertical_swipe_on_a_plot_scrolls_and_a_sideways_drag_scrubs() {
    let mut h = harness(1440.0, 900.0);
    // every channel shown: more plots than fit, so the page scrolls
    for (_, on) in h.state_mut().shown.iter_mut() {
        *on = true;
    }
    h.run();
    // the first plot wholly in view
    let label = ["arm.position", "motor.speed", "spring.force", "motor.current", "belt.force"]
        .iter()
        .map(|n| format!("plot {n}"))
        .find(|l| {
            h.query_by_label(l)
                .is_some_and(|n| n.rect().bottom() < 880.0 && n.rect().top() > 0.0)
        })
        .expect("a plot in view");
    let label = label.as_str();
    let r = h.get_by_label(label).rect();
    let t_end = h.state().run.t_end;
    // sideways: the cursor follows to the time under the pointer, and the page stays
    let (a, b) = (
        egui::pos2(r.left() + 0.3 * r.width(), r.center().y),
        egui::pos2(r.left() + 0.7 * r.width(), r.center().y),
    );
    drag(&mut h, a, b);
    h.run();
    // the pointer ends at 70 % of the plot's width: about 70 % of the run (the axis has margins)
    let t1 = h.state().cursor_s;
    assert!((t1 - 0.7 * t_end).abs() < 0.15 * t_end, "scrubbed to {t1} s of {t_end} s");
    let before = h.get_by_label(label).rect();
    assert_eq!(before.top(), r.top(), "a sideways drag does not scroll");
    // up: the page scrolls with the finger, the cursor stays
    let from = before.center();
    drag(&mut h, from, from - egui::vec2(0.0, 120.0));
    h.run();
    let after = h.get_by_label(label).rect();
    assert_eq!(h.state().cursor_s, t1, "a vertical swipe does not move the time cursor");
    assert!(
        after.top() < before.top() - 60.0,
        "the page scrolled with the finger: {} → {}",
        before.top(),
        after.top()
    );
}

/// The hover read-out is the trace's value at the hovered time, not the pointer's height: in the
/// walk-through the workbench's speed plot said 2166.58 rad/s at t = 5.23 s with the trace at 2083.
#[test]
fn the_hover_read_out_is_the_traces_value_at_the_hovered_time() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 1400.0))
        .with_max_steps(64)
        .wgpu()
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        );
    h.run();
    h.state_mut().workbench.open_scenario(Scenario::MotorFreeShaft).expect("opens");
    h.get_by_label("Workbench").click();
    h.run();
    let run = h.state().workbench.run.clone().expect("simulated");
    let ch = run
        .simulation
        .channels
        .iter()
        .find(|c| c.unit == "rad/s")
        .expect("a speed plotted")
        .clone();
    let rect = h.get_by_label(&format!("plot {}", ch.name)).rect();
    let (lo, hi) = ch
        .values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    // at the top and the bottom of the plot, at two times: the pointer's height is far from the trace
    for (fx, fy) in [(0.6, 0.06), (0.3, 0.94)] {
        h.hover_at(egui::pos2(rect.left() + rect.width() * fx, rect.top() + rect.height() * fy));
        h.run();
        let texts: Vec<String> = painted_texts(&h).into_iter().map(|(_, s)| s).collect();
        let readout = texts
            .iter()
            .find(|s| s.starts_with("t = ") && s.contains(&ch.name))
            .unwrap_or_else(|| panic!("a read-out naming {}: {texts:?}", ch.name));
        let number = |s: &str| s.trim().replace('−', "-").parse::<f64>().unwrap_or(f64::NAN);
        let t = readout
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("t = "))
            .and_then(|l| l.strip_suffix(" s"))
            .map_or(f64::NAN, number);
        let value = readout
            .lines()
            .find_map(|l| l.strip_prefix(ch.name.as_str()).and_then(|l| l.split(": ").nth(1)))
            .and_then(|v| v.strip_suffix(" rad/s"))
            .map_or(f64::NAN, number);
        let k = run.simulation.times.partition_point(|x| *x < t).min(ch.values.len() - 1);
        let expect = ch.values[k];
        assert!(
            (value - expect).abs() <= 0.01 * (hi - lo),
            "{readout:?}: {value} rad/s at t = {t} s, the trace is at {expect} rad/s"
        );
    }
    support::snapshot::save(&mut h, "plot_hover_read_out");
}
