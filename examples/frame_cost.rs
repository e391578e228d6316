//! What one frame of the app costs on the CPU, headless: the egui pass (layout of every panel),
//! the tessellation, and how much it hands the GPU (meshes, vertices, triangles) — while a slider
//! moves (a parameter change every frame) and while nothing changes.
//!
//!   cargo run --release --example frame_cost [-- WIDTH HEIGHT]
//!
//! The browser's own numbers come from `web/e2e.mjs`; this separates the halves on the desktop.

use measbot::state::AppState;
use measbot_sim::scenario::Scenario;
use std::time::Instant;

fn main() {
    let args: Vec<f32> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let (w, h) = (args.first().copied().unwrap_or(1440.0), args.get(1).copied().unwrap_or(900.0));
    let ctx = egui::Context::default();
    measbot::ui::install_fonts(&ctx);
    let mut state = AppState::new(Scenario::RobotCurrentStep);
    state.open_all_panels = true;
    let input = |t: f64| egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(w, h))),
        time: Some(t),
        ..Default::default()
    };
    let frame = |state: &mut AppState, t: f64| {
        let t0 = Instant::now();
        let out = ctx.run_ui(input(t), |ui| measbot::ui::show(ui, state));
        let t1 = Instant::now();
        let prims = ctx.tessellate(out.shapes, out.pixels_per_point);
        let t2 = Instant::now();
        let (mut vertices, mut indices) = (0, 0);
        for p in &prims {
            if let egui::epaint::Primitive::Mesh(m) = &p.primitive {
                vertices += m.vertices.len();
                indices += m.indices.len();
            }
        }
        (
            (t1 - t0).as_secs_f64() * 1e3,
            (t2 - t1).as_secs_f64() * 1e3,
            prims.len(),
            vertices,
            indices / 3,
        )
    };
    for k in 0..5 {
        frame(&mut state, k as f64 / 60.0);
    }
    let report = |name: &str, rows: &mut Vec<(f64, f64, usize, usize, usize)>| {
        rows.sort_by(|a, b| (a.0 + a.1).total_cmp(&(b.0 + b.1)));
        let m = rows[rows.len() / 2];
        println!(
            "{name}: median pass {:.2} ms + tessellation {:.2} ms; {} meshes, {} vertices, {} triangles",
            m.0, m.1, m.2, m.3, m.4
        );
    };
    let mut idle = Vec::new();
    for k in 0..30 {
        idle.push(frame(&mut state, 1.0 + k as f64 / 60.0));
    }
    report(&format!("{w}×{h} idle frame"), &mut idle);
    let mut moving = Vec::new();
    let mut set_ms = Vec::new();
    for k in 0..30 {
        let t = Instant::now();
        state
            .set("arm.spring_stiffness", &format!("{}", 40_000 + 1000 * k))
            .expect("in range");
        set_ms.push(t.elapsed().as_secs_f64() * 1e3);
        moving.push(frame(&mut state, 2.0 + k as f64 / 60.0));
    }
    set_ms.sort_by(f64::total_cmp);
    println!("set() (simulation + every analysis): median {:.2} ms", set_ms[set_ms.len() / 2]);
    report(&format!("{w}×{h} frame after a change"), &mut moving);
}
