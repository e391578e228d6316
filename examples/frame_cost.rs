//! What one frame of the app costs on the CPU, headless: the egui pass (layout of every panel),
//! the tessellation, and how much it hands the GPU — meshes (draw calls), vertices and triangles,
//! split into text (glyphs, textured) and shapes (lines, rectangles: untextured), and the area the
//! triangles cover as a multiple of the window (1.0: every pixel drawn once; what a software
//! rasteriser fills) — while a slider moves (a parameter change every frame) and while nothing
//! changes.
//!
//!   cargo run --release --example frame_cost [-- WIDTH HEIGHT]
//!
//! The browser's own numbers come from `web/e2e.mjs`; this separates the halves on the desktop.

use egui::epaint::{Primitive, WHITE_UV};
use measbot::state::AppState;
use measbot_sim::scenario::Scenario;
use std::time::Instant;

/// One frame's cost.
#[derive(Clone, Copy, Default)]
struct Cost {
    /// The egui pass [ms].
    pass_ms: f64,
    /// Tessellation [ms].
    tessellate_ms: f64,
    meshes: usize,
    /// Vertices and triangles of glyphs (textured) and of shapes (the font atlas' white texel).
    text_vertices: usize,
    text_triangles: usize,
    shape_vertices: usize,
    shape_triangles: usize,
    /// Area covered by the triangles (inside their clip rectangles) over the window's area.
    coverage: f64,
}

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
        let mut c = Cost {
            pass_ms: (t1 - t0).as_secs_f64() * 1e3,
            tessellate_ms: (t2 - t1).as_secs_f64() * 1e3,
            ..Default::default()
        };
        let mut area = 0.0;
        for p in &prims {
            let Primitive::Mesh(m) = &p.primitive else { continue };
            c.meshes += 1;
            for tri in m.indices.chunks_exact(3) {
                let v = [0, 1, 2].map(|k| &m.vertices[tri[k] as usize]);
                let text = v.iter().any(|v| v.uv != WHITE_UV);
                // the triangle's area, clipped to its clip rectangle by its bounding box
                let (a, b, cc) = (v[0].pos, v[1].pos, v[2].pos);
                let full = ((b - a).x * (cc - a).y - (b - a).y * (cc - a).x).abs() as f64 / 2.0;
                let bbox = egui::Rect::from_points(&[a, b, cc]);
                let inside = bbox.intersect(p.clip_rect);
                let share = if bbox.area() > 0.0 && inside.is_positive() {
                    (inside.area() / bbox.area()) as f64
                } else {
                    0.0
                };
                area += full * share;
                if text {
                    c.text_triangles += 1;
                } else {
                    c.shape_triangles += 1;
                }
            }
            let text_vertices = m.vertices.iter().filter(|v| v.uv != WHITE_UV).count();
            c.text_vertices += text_vertices;
            c.shape_vertices += m.vertices.len() - text_vertices;
        }
        c.coverage = area / f64::from(w * h);
        c
    };
    for k in 0..5 {
        frame(&mut state, k as f64 / 60.0);
    }
    let report = |name: &str, rows: &mut Vec<Cost>| {
        rows.sort_by(|a, b| (a.pass_ms + a.tessellate_ms).total_cmp(&(b.pass_ms + b.tessellate_ms)));
        let m = rows[rows.len() / 2];
        println!(
            "{name}: median pass {:.2} ms + tessellation {:.2} ms; {} meshes, {} vertices, {} triangles \
             (text {} vertices / {} triangles, shapes {} / {}); triangles cover {:.2}× the window",
            m.pass_ms,
            m.tessellate_ms,
            m.meshes,
            m.text_vertices + m.shape_vertices,
            m.text_triangles + m.shape_triangles,
            m.text_vertices,
            m.text_triangles,
            m.shape_vertices,
            m.shape_triangles,
            m.coverage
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
