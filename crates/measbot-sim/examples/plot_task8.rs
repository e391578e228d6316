//! Writes `assets/task8.svg`: the Task 8 response (arm position, spring force, motor speed) of
//! the whole robot after the 3.9 A step at t = 2 s, straight from the simulator.
//!
//! `cargo run --release -p measbot-sim --example plot_task8`

use measbot_sim::scenario::{Run, Scenario};
use std::fmt::Write;

fn panel(svg: &mut String, y0: f64, h: f64, t: &[f64], v: &[f64], title: &str, colour: &str) {
    let (w, x0) = (860.0, 70.0);
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = (hi - lo).max(1e-12);
    let tx = |tt: f64| x0 + tt / t[t.len() - 1] * w;
    let ty = |vv: f64| y0 + h - (vv - lo) / span * h;
    let _ = write!(
        svg,
        r##"<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="#999"/>"##
    );
    let _ = write!(
        svg,
        r##"<text x="{}" y="{}" font-size="14" fill="#222">{title}</text>"##,
        x0,
        y0 - 6.0
    );
    for (val, lab) in [(hi, hi), (lo, lo)] {
        let _ = write!(
            svg,
            r##"<text x="{}" y="{}" font-size="11" text-anchor="end" fill="#444">{:.3}</text>"##,
            x0 - 4.0,
            ty(val) + 4.0,
            lab
        );
    }
    let mut d = String::new();
    let step = (t.len() / 2000).max(1);
    for k in (0..t.len()).step_by(step) {
        let _ = write!(d, "{}{:.1},{:.1} ", if k == 0 { "M" } else { "L" }, tx(t[k]), ty(v[k]));
    }
    let _ = write!(svg, r##"<path d="{d}" fill="none" stroke="{colour}" stroke-width="1.2"/>"##);
}

fn main() {
    let res = Run::new(Scenario::RobotCurrentStep).simulate().expect("Task 8 runs");
    let t = &res.times;
    let mut svg = String::from(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="960" height="620" font-family="sans-serif"><rect width="960" height="620" fill="white"/>"##,
    );
    let _ = write!(
        svg,
        r##"<text x="70" y="20" font-size="16" fill="#000">measbot — Task 8: whole robot, 3.9 A current step at t = 2 s (exact ZOH, 1 ms samples)</text>"##
    );
    panel(
        &mut svg,
        50.0,
        150.0,
        t,
        res.channel("arm.position").unwrap(),
        "arm position x [m] (positive up; falls under gravity before the step)",
        "#1f77b4",
    );
    panel(
        &mut svg,
        235.0,
        150.0,
        t,
        res.channel("spring.force").unwrap(),
        "spring force F_s [N]: the 19.5 Hz arm oscillation",
        "#d62728",
    );
    panel(
        &mut svg,
        420.0,
        150.0,
        t,
        res.channel("motor.speed").unwrap(),
        "motor speed ω [rad/s] (6000 rpm = 628 rad/s is exceeded)",
        "#2ca02c",
    );
    for k in 0..=10 {
        let x = 70.0 + k as f64 * 86.0;
        let _ = write!(
            svg,
            r##"<text x="{x}" y="600" font-size="11" text-anchor="middle" fill="#444">{k}</text>"##
        );
    }
    let _ = write!(
        svg,
        r##"<text x="500" y="616" font-size="12" text-anchor="middle">time [s]</text></svg>"##
    );
    std::fs::create_dir_all("assets").expect("assets/");
    std::fs::write("assets/task8.svg", svg).expect("write assets/task8.svg");
    println!("wrote assets/task8.svg");
}
