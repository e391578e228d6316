//! The analysis panel's "State space (Preparation 1)" section driven by labels: it shows the
//! motor's inputs u_m and T_load and A's entries of Preparation 1, follows a parameter change,
//! and "Copy as MATLAB" copies valid-looking MATLAB with the same numbers. A software-rendered
//! frame of the section is written to the temp directory (for a look at its readability).

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::AppState;
use measbot_sim::params::{ParamKey as K, Parameters};
use measbot_sim::scenario::Scenario;

const SECTION: &str = "State space (Preparation 1)";

fn harness(scenario: Scenario, size: egui::Vec2, wgpu: bool) -> Harness<'static, AppState> {
    let b = Harness::builder().with_size(size).with_max_steps(64);
    let b = if wgpu { b.wgpu() } else { b };
    b.build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), AppState::new(scenario))
}

/// The text the last frame put on the clipboard.
fn copied(h: &Harness<'_, AppState>) -> Option<String> {
    h.output().platform_output.commands.iter().find_map(|c| match c {
        egui::OutputCommand::CopyText(t) => Some(t.clone()),
        _ => None,
    })
}

/// 4 significant digits, as the grid shows them.
fn shown(v: f64) -> String {
    format!("{v:.3e}")
}

#[test]
fn section_shows_t_load_and_a_and_copies_matlab() {
    let p = Parameters::default();
    let (r, l, k, j, b) = (
        p.get(K::MotorResistance),
        p.get(K::MotorInductance),
        p.get(K::MotorTorqueConstant),
        p.get(K::MotorInertia),
        p.get(K::MotorFriction),
    );
    let mut h = harness(Scenario::MotorFreeShaft, egui::vec2(1440.0, 1400.0), false);
    h.run();
    assert!(h.query_by_label("T_load").is_none(), "the section starts closed");
    h.get_by_label(SECTION).click();
    h.run();
    assert!(h.query_by_label("T_load").is_some(), "T_load is listed as an input");
    assert!(h.query_by_label("u_m").is_some(), "u_m is listed as an input");
    // Preparation 1: −R/L, −k_τ/L, k_τ/J, −b/J in A; 1/L and −1/J in B
    for v in [-r / l, -k / l, k / j, -b / j, 1.0 / l, -1.0 / j] {
        assert!(h.query_by_label(&shown(v)).is_some(), "{} missing in the grids", shown(v));
    }
    h.get_by_label("Copy as MATLAB").click();
    h.step();
    let text = copied(&h).expect("Copy as MATLAB puts text on the clipboard");
    assert!(text.contains("sys = ss(A, B, C, D);"), "{text}");
    assert!(text.contains("sys.InputName = {'u_m'; 'T_load'};"), "{text}");
    assert!(text.contains("sys.InputUnit = {'V'; 'N·m'};"), "{text}");
    // the first row of A is (i, φ, ω) → (−R/L, 0, −k_τ/L), in full precision
    let first_row = text.split("A = [").nth(1).unwrap().split(';').next().unwrap();
    let row: Vec<f64> = first_row.split(',').map(|x| x.trim().parse().unwrap()).collect();
    assert_eq!(row.len(), 3);
    assert!(
        (row[0] + r / l).abs() < 1e-12 * (r / l) && row[1] == 0.0 && (row[2] + k / l).abs() < 1e-12 * (k / l),
        "{row:?}"
    );

    // a parameter change recomputes it: R doubled, −R/L doubles
    h.state_mut().set_param(K::MotorResistance, 2.0 * r).unwrap();
    h.run();
    assert!(h.query_by_label(&shown(-2.0 * r / l)).is_some(), "A follows R");
    h.get_by_label("Copy as NumPy").click();
    h.step();
    let py = copied(&h).expect("Copy as NumPy");
    assert!(py.starts_with("# measbot state space") && py.contains("import numpy as np"), "{py}");
}

#[test]
fn robot_section_shows_the_linearisation_and_renders() {
    let mut h = harness(Scenario::RobotNonlinearSpring, egui::vec2(1440.0, 1800.0), true);
    h.run();
    h.get_by_label(SECTION).click();
    h.run();
    assert!(
        h.query_by_label_contains("static equilibrium").is_some(),
        "the operating point is stated"
    );
    assert!(h.query_by_label("arm.gravity").is_some() && h.query_by_label("T_load").is_some());
    h.get_by_label("Copy as text").scroll_to_me();
    h.run();
    // nothing of the section sticks out of the window (the panel scrolls the wide grids inside)
    let window = 1440.0;
    for label in ["Copy as NumPy", "Copy as text", SECTION] {
        let r = h.get_by_label(label).rect();
        println!("{label}: {r:?}");
        assert!(r.right() <= window, "{label} ends at {} > {window}", r.right());
    }
    let op = h.get_by_label_contains("Operating point:").rect();
    println!("operating point: {op:?}");
    assert!(op.right() <= window, "the operating point wraps inside the panel: {op:?}");
    let img = h.render().expect("render with Mesa's software rasterizer");
    // the section alone, at full resolution
    let (w, hgt) = img.dimensions();
    let scale = w as f32 / window;
    let top = ((h.get_by_label(SECTION).rect().top() - 4.0) * scale).max(0.0) as u32;
    let bottom = (((h.get_by_label("Copy as text").rect().bottom() + 4.0) * scale) as u32).min(hgt);
    let left = ((h.get_by_label(SECTION).rect().left() - 16.0) * scale).max(0.0) as u32;
    assert!(bottom > top + 100 && left < w, "the section spans {top}..{bottom} from x = {left}");
    let mut crop = Vec::with_capacity(((w - left) * (bottom - top) * 4) as usize);
    for y in top..bottom {
        let row = (y * w * 4) as usize;
        crop.extend_from_slice(&img.as_raw()[row + (left * 4) as usize..row + (w * 4) as usize]);
    }
    // some text is drawn: light pixels on the dark panel
    let light = crop.chunks(4).filter(|p| p[0] > 160 && p[1] > 160 && p[2] > 160).count();
    assert!(light > 2000, "only {light} light pixels in the section");
    let path = std::env::temp_dir().join("measbot-state-space-robot.png");
    let file = std::fs::File::create(&path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w - left, bottom - top);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(&crop).unwrap();
    println!("the section rendered to {}", path.display());
    h.get_by_label("Copy as text").scroll_to_me();
    h.run();
    h.get_by_label("Copy as text").click();
    h.step();
    let text = copied(&h).expect("Copy as text");
    assert!(text.contains("Operating point: nonlinear model"), "{text}");
}
