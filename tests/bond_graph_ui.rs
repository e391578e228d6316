//! The bond-graph window driven through the UI by labels (egui_kittest over AccessKit): opened by
//! its button in the scenario bar, its elements and states shown, hover naming the component,
//! the graph following a fidelity switch, the SVG export request, and a software-rendered frame.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::{AppState, Request};
use measbot_sim::analysis::bond_graph::Causality;
use measbot_sim::scenario::Scenario;

mod support;

fn harness(scenario: Scenario) -> Harness<'static, AppState> {
    Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), AppState::new(scenario))
}

fn open(h: &mut Harness<'static, AppState>) {
    h.get_by_label("Bond graph").click();
    h.run();
    assert!(h.state().show_bond_graph);
}

/// The whole robot: the window shows every element by its label (`I: motor`, `TF: screw.gear`,
/// …), the five states and the two inertias in derivative causality; hovering one highlights
/// its component and says why.
#[test]
fn the_window_shows_the_robot_graph_and_hover_names_the_component() {
    let mut h = harness(Scenario::RobotCurrentStep);
    h.run();
    assert!(h.state().bond_graph.is_none(), "built only when opened");
    open(&mut h);
    let graph = match &h.state().bond_graph {
        Some(Ok(g)) => g.clone(),
        other => panic!("no graph: {other:?}"),
    };
    assert!(h.query_by_label_contains("Bond graph of robot-current-step").is_some());
    for e in graph.elements.iter().filter(|e| e.component.is_some()) {
        assert!(h.query_by_label(&e.label).is_some(), "{} is not shown", e.label);
    }
    for s in ["motor.p", "belt.large_disc.p", "belt.q", "arm.p", "arm.spring.q"] {
        assert!(h.query_by_label_contains(&format!("{s} [")).is_some(), "state {s}");
    }
    assert!(h
        .query_by_label_contains("the composer merges the rigidly connected motor + belt.small_disc")
        .is_some());
    assert!(h.query_by_label_contains("screw is in derivative causality").is_some());
    // hover: the component is highlighted and the tooltip gives parameter and causality
    h.get_by_label("I: belt.small_disc").hover();
    h.run();
    assert_eq!(h.state().bond_graph_highlight.as_deref(), Some("belt.small_disc"));
    assert!(h.query_by_label_contains("component belt.small_disc").is_some());
    let j = graph.element_of("belt.small_disc").and_then(|e| e.parameter.clone()).unwrap();
    let text = format!("J = {} kg·m²", measbot_sim::params::fmt_num(j.value));
    assert!(h.query_by_label_contains(&text).is_some(), "{text}");
    assert!(h.query_by_label_contains("derivative causality (no state of its own)").is_some());
    h.get_by_label("C: arm.spring").hover();
    h.run();
    assert_eq!(h.state().bond_graph_highlight.as_deref(), Some("arm.spring"));
    assert!(h.query_by_label_contains("k = 75000 N/m").is_some());
    // export: a request with an SVG to save
    h.get_by_label("Export SVG").click();
    h.run();
    assert!(h.state().requests.contains(&Request::ExportBondGraphSvg));
    let svg = h.state().bond_graph_svg().unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("I: belt.small_disc"));
    // closing by the toggle
    h.get_by_label("Bond graph").click();
    h.run();
    assert!(!h.state().show_bond_graph && h.query_by_label("Export SVG").is_none());
}

/// A fidelity switch rebuilds the graph (once, not per frame): with the rigid belt the belt's
/// C is gone and the large disc's inertia joins the motor's in derivative causality.
#[test]
fn the_graph_follows_the_configuration() {
    let mut h = harness(Scenario::RobotCurrentStep);
    open(&mut h);
    assert!(h.query_by_label("C: belt").is_some());
    let builds = h.state().bond_graph_builds;
    h.state_mut().set("fidelity.belt", "rigid").unwrap();
    h.run();
    assert_eq!(h.state().bond_graph_builds, builds + 1);
    let g = match &h.state().bond_graph {
        Some(Ok(g)) => g.clone(),
        other => panic!("{other:?}"),
    };
    assert!(g
        .element_of("belt")
        .is_none_or(|e| e.kind != measbot_sim::analysis::bond_graph::ElementKind::C));
    assert_eq!(
        g.element_of("belt.large_disc").and_then(|e| e.causality),
        Some(Causality::Derivative)
    );
    assert!(h.query_by_label("C: belt").is_none());
    assert!(g.title.contains("fidelity.belt=rigid"), "{}", g.title);
    // frames without a change, and a change of horizon, build nothing
    h.run();
    h.state_mut().set("t-end", "5").unwrap();
    h.run();
    assert_eq!(h.state().bond_graph_builds, builds + 1);
    // while the window is closed nothing is built; opening it catches up
    h.get_by_label("Bond graph").click();
    h.run();
    h.state_mut().set("fidelity.belt", "elastic").unwrap();
    assert_eq!(h.state().bond_graph_builds, builds + 1);
    open(&mut h);
    assert_eq!(h.state().bond_graph_builds, builds + 2);
    assert!(h.query_by_label("C: belt").is_some());
}

/// The two-inductor motor: the conflict of exercise 4 in the window's list.
#[test]
fn the_two_inductor_conflict_is_listed() {
    let mut h = harness(Scenario::MotorTwoInductors);
    open(&mut h);
    assert!(h.query_by_label_contains("motor.L2 is in derivative causality").is_some());
    assert!(h.query_by_label("I: motor.L2").is_some());
}

/// Every text of the bond graphs of all scenarios (what the window, the tooltips and the SVG
/// show) has a glyph in the app's font, the DejaVu subset.
#[test]
fn every_bond_graph_text_has_a_glyph() {
    let ctx = egui::Context::default();
    measbot::ui::install_fonts(&ctx);
    ctx.run_ui(egui::RawInput::default(), |_| {}).textures_delta.clear();
    let mut texts = Vec::new();
    for &s in Scenario::ALL {
        let mut state = AppState::new(s);
        state.toggle_bond_graph();
        let Some(Ok(g)) = &state.bond_graph else { panic!("{}", s.name()) };
        texts.push(g.to_text());
        texts.extend((0..g.elements.len()).map(|k| g.describe(k)));
    }
    ctx.fonts_mut(|fonts| {
        let font = egui::FontId::proportional(14.0);
        for t in &texts {
            let missing: String = t.chars().filter(|&c| !c.is_control() && !fonts.has_glyph(&font, c)).collect();
            assert!(missing.is_empty(), "no glyph for {missing:?}");
        }
    });
}

/// The window drawn by the real renderer: the red boxes of the two inertias in derivative
/// causality are there (pixels of the derivative colour), and the frame is written to
/// `$TMPDIR/measbot-bond-graph-window.png` to look at.
#[test]
fn software_rendered_window_shows_the_derivative_boxes() {
    let mut h = Harness::builder().with_size(egui::vec2(1400.0, 860.0)).wgpu().build_ui_state(
        |ui, state: &mut AppState| measbot::ui::show(ui, state),
        AppState::new(Scenario::RobotCurrentStep),
    );
    h.run();
    open(&mut h);
    h.get_by_label("I: screw").hover();
    h.run();
    let img = h.render().expect("render with Mesa's software rasterizer");
    let (w, hgt) = img.dimensions();
    let path = std::env::temp_dir().join("measbot-bond-graph-window.png");
    let file = std::fs::File::create(&path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, hgt);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(img.as_raw()).unwrap();
    // the derivative colour (dark theme 255,120,110 or light 198,40,40), within a few levels
    let red = img
        .pixels()
        .filter(|p| {
            let [r, g, b, _] = p.0;
            (r > 180 && (g as i32 - 120).abs() < 25 && (b as i32 - 110).abs() < 25) || (r > 170 && g < 70 && b < 70)
        })
        .count();
    assert!(red > 200, "{red} pixels of the derivative colour");
}

/// The workbench: the edited model's bond graph from its toolbar, rebuilt on an edit; hovering
/// an element highlights its component on the canvas, hovering a component highlights its
/// element; the SVG is named after the model.
#[test]
fn the_workbench_shows_the_edited_models_bond_graph_linked_to_the_canvas() {
    let mut h = harness(Scenario::RobotCurrentStep);
    h.get_by_label("Workbench").click();
    h.run();
    h.get_by_label("Start from").click();
    h.run();
    h.get_by_label("motor-free-shaft").click();
    h.run();
    assert!(h.state().workbench.bond_graph.is_none(), "built only when opened");
    h.get_by_role_and_label(egui::accesskit::Role::Button, "Bond graph").click();
    h.run();
    let graph = match &h.state().workbench.bond_graph {
        Some(Ok(g)) => g.clone(),
        other => panic!("no graph: {other:?}"),
    };
    assert!(h.query_by_label_contains("Bond graph of Measbot.MotorFreeShaft").is_some());
    let states: Vec<&str> = graph.states.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(states.len(), 2, "the inductor's flux and the rotor's momentum: {states:?}");
    // an element hovered in the graph highlights its component
    let inductor = graph
        .elements
        .iter()
        .find(|e| {
            e.kind == measbot_sim::analysis::bond_graph::ElementKind::I
                && e.domain == measbot_sim::analysis::bond_graph::BondDomain::Electrical
        })
        .expect("an electrical I")
        .clone();
    h.get_by_label(&inductor.label).hover();
    // a few frames (the tooltip's own frames move things around later)
    for _ in 0..3 {
        h.step();
    }
    assert_eq!(h.state().workbench.bond_graph_highlight, inductor.component);
    // a component hovered on the canvas is the highlight for the graph
    let name = inductor.component.clone().expect("a component");
    h.get_by_label(&name).hover();
    for _ in 0..3 {
        h.step();
    }
    assert_eq!(h.state().workbench.bond_graph_highlight.as_deref(), Some(name.as_str()));
    assert!(h.state().bond_graph_file_name().ends_with("MotorFreeShaft-bond-graph.svg"));
    if let Ok(image) = h.render() {
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("workbench-bond-graph.png");
        image.save(&path).expect("saved");
    }
    assert!(h.state().bond_graph_svg().is_some_and(|s| s.starts_with("<svg")));
}

/// The measbot graph the bond-graph window shows.
fn shown_graph(h: &Harness<'static, AppState>) -> measbot_sim::analysis::bond_graph::BondGraph {
    match &h.state().bond_graph {
        Some(Ok(g)) => g.clone(),
        other => panic!("no graph: {other:?}"),
    }
}

/// Preparation 1 done by the student: the editor opened from the bond-graph window, started from
/// measbot's graph of the free-shaft motor with the strokes hidden (both effort sources there:
/// the voltage and T_load), every stroke set by a click on a bond end — SCAP's, except the
/// armature resistance's put at the R. Check names the 1-junction with the two bonds that both
/// impose the current, and the comparison names the bond; a click on the bond's other end
/// fixes it and Check passes with SCAP's states. The drawing survives its JSON, and the frame
/// is rendered to `$CARGO_TARGET_TMPDIR/student-bond-graph.png`.
#[test]
fn the_student_draws_the_motor_graph_checks_it_and_fixes_a_stroke() {
    use measbot_sim::analysis::bond_graph::student::StudentGraph;
    use measbot_sim::analysis::bond_graph::{ElementKind, StrokeEnd};
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .wgpu()
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::MotorFreeShaft),
        );
    open(&mut h);
    let measbot = shown_graph(&h);
    assert!(h.query_by_label("Se: T_load").is_some() && h.query_by_label("Se: source").is_some());
    h.get_by_label("Draw your own bond graph").click();
    h.run();
    assert!(h.state().bond_graph_editor.open);
    h.get_by_label("Start from measbot's graph (strokes hidden)").click();
    h.run();
    let g = h.state().bond_graph_editor.graph.clone();
    assert_eq!((g.nodes.len(), g.bonds.len()), (measbot.elements.len(), measbot.bonds.len()));
    assert!(g.bonds.iter().all(|b| b.stroke.is_none()));
    for n in ["Se 'source'", "Se 'T_load'", "I 'motor.L'", "GY 'motor.emf'"] {
        assert!(h.query_by_label(n).is_some(), "{n} is not drawn");
    }
    let node = |name: &str| g.nodes.iter().find(|n| n.name == name).unwrap().id;
    let (r, l) = (node("motor.R"), node("motor.L"));
    let r_bond = g.bonds_at(r).next().unwrap().clone();
    let l_bond = g.bonds_at(l).next().unwrap().clone();
    let loop_junction = r_bond.other(r);
    let flip = |e: StrokeEnd| if e == StrokeEnd::From { StrokeEnd::To } else { StrokeEnd::From };
    for b in &g.bonds {
        let scap = measbot.bonds[b.origin.unwrap()].stroke;
        let end = if b.id == r_bond.id { flip(scap) } else { scap };
        h.get_by_label(&g.end_label(b, end)).click();
        h.run();
        assert_eq!(
            h.state().bond_graph_editor.graph.bond(b.id).unwrap().stroke,
            Some(end),
            "{}",
            b.name()
        );
    }
    // the R's stroke at the R: it gives the current as well as the inductor
    assert_eq!(r_bond.end(flip(measbot.bonds[r_bond.origin.unwrap()].stroke)), r);
    h.get_by_label("Check").click();
    h.run();
    let (first, second) = (r_bond.id.min(l_bond.id), r_bond.id.max(l_bond.id));
    let junction_name = &g.node(loop_junction).unwrap().name;
    assert_eq!(g.node(loop_junction).unwrap().kind, ElementKind::One);
    let violation = format!("1-junction '{junction_name}': 2 bonds impose flow (b{first}, b{second}); exactly one may");
    assert!(h.query_by_label_contains(&violation).is_some(), "{violation}");
    assert!(h.query_by_label_contains("1 problem to fix").is_some());
    let differs = format!(
        "b{} ({} → R 'motor.R'): your stroke is at R 'motor.R', SCAP's at {junction_name}",
        r_bond.id, junction_name
    );
    assert!(h.query_by_label_contains(&differs).is_some(), "{differs}");
    if let Ok(image) = h.render() {
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("student-bond-graph-violation.png");
        image.save(&path).expect("saved");
    }
    // fixed by a click on the bond's other end
    h.get_by_label(&g.end_label(&r_bond, measbot.bonds[r_bond.origin.unwrap()].stroke))
        .click();
    h.run();
    h.get_by_label("Check").click();
    h.run();
    assert!(h.query_by_label_contains(&violation).is_none());
    assert!(h
        .query_by_label_contains("Causality consistent and conflict free: every storage in integral causality, 2 states")
        .is_some());
    assert!(h.query_by_label_contains("States: yours are SCAP's").is_some());
    assert!(h
        .query_by_label_contains("Strokes: all 8 compared bonds have SCAP's causality")
        .is_some());
    let json = h.state().bond_graph_editor.json();
    assert_eq!(StudentGraph::from_json(&json).unwrap(), h.state().bond_graph_editor.graph);
    let image = h.render().expect("render with Mesa's software rasterizer");
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("student-bond-graph.png");
    image.save(&path).expect("saved");
}

/// From an empty drawing: an Se and an I from the palette, the I dragged aside, a bond drawn by
/// dragging from the Se to the I, its stroke put at the I by a click: Check passes with the
/// I's momentum as the one state; with the stroke at the Se it names the source rule.
#[test]
fn the_palette_and_a_dragged_bond_make_a_graph_the_check_reads() {
    let mut h = harness(Scenario::MotorFreeShaft);
    open(&mut h);
    h.get_by_label("Draw your own bond graph").click();
    h.run();
    h.get_by_label("+Se").click();
    h.run();
    h.get_by_label("+I").click();
    h.run();
    let ids: Vec<u32> = h.state().bond_graph_editor.graph.nodes.iter().map(|n| n.id).collect();
    assert_eq!(ids.len(), 2);
    // move the I 120 px down
    let i_rect = h.get_by_role_and_label(egui::accesskit::Role::Button, "I 'I₁'").rect();
    let y_before = h.state().bond_graph_editor.graph.nodes[1].y;
    h.drag_at(i_rect.center());
    h.run();
    h.hover_at(i_rect.center() + egui::vec2(0.0, 60.0));
    h.run();
    h.hover_at(i_rect.center() + egui::vec2(0.0, 120.0));
    h.run();
    h.drop_at(i_rect.center() + egui::vec2(0.0, 120.0));
    h.run();
    assert!(h.state().bond_graph_editor.graph.nodes[1].y > y_before + 50.0);
    // a bond by dragging from the Se to the I
    h.get_by_label("Draw bonds").click();
    h.run();
    let (se, i) = (
        h.get_by_role_and_label(egui::accesskit::Role::Button, "Se 'Se₁'").rect().center(),
        h.get_by_role_and_label(egui::accesskit::Role::Button, "I 'I₁'").rect().center(),
    );
    h.drag_at(se);
    h.run();
    h.hover_at(se + (i - se) * 0.5);
    h.run();
    h.hover_at(i);
    h.run();
    h.drop_at(i);
    h.run();
    let g = h.state().bond_graph_editor.graph.clone();
    assert_eq!(g.bonds.len(), 1, "{:?}", h.state().bond_graph_editor.message);
    assert_eq!((g.bonds[0].from, g.bonds[0].to), (ids[0], ids[1]));
    h.get_by_label("b1 end at I 'I₁'").click();
    h.run();
    h.get_by_label("Check").click();
    h.run();
    assert!(h.query_by_label_contains("every storage in integral causality, 1 state").is_some());
    assert!(h.query_by_label_contains("States: p of I 'I₁'").is_some());
    h.get_by_label("b1 end at Se 'Se₁'").click();
    h.run();
    h.get_by_label("Check").click();
    h.run();
    assert!(h
        .query_by_label_contains("Se 'Se₁': the stroke of b1 is at the source, so it would receive the effort")
        .is_some());
}

/// The empty canvas's hint is wrapped inside the canvas (it was cut off on both sides: "ctions
/// and elements with the + buttons, or start from measbo"), also in a narrow window.
#[test]
fn the_empty_canvas_hint_is_wrapped_inside_the_canvas() {
    for width in [1440.0, 900.0] {
        let mut h = Harness::builder()
            .with_size(egui::vec2(width, 900.0))
            .with_max_steps(64)
            .wgpu()
            .build_ui_state(
                |ui, state: &mut AppState| measbot::ui::show(ui, state),
                AppState::new(Scenario::MotorFreeShaft),
            );
        h.state_mut().mode = measbot::state::Mode::Scenarios;
        h.run();
        open(&mut h);
        h.get_by_label("Draw your own bond graph").click();
        h.run();
        let canvas = h.get_by_label("your bond graph").rect();
        let mut hint = None;
        fn walk(shape: &egui::Shape, out: &mut Option<egui::Rect>) {
            match shape {
                egui::Shape::Text(t) if t.galley.text() == measbot::ui::bond_graph_editor::EMPTY_HINT => {
                    *out = Some(t.galley.rect.translate(t.pos.to_vec2()));
                }
                egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
                _ => {}
            }
        }
        for s in &h.output().shapes {
            walk(&s.shape, &mut hint);
        }
        let hint = hint.expect("the hint is painted");
        assert!(
            canvas.contains_rect(hint),
            "window {width} px: the hint {hint:?} is not inside the canvas {canvas:?}"
        );
        support::snapshot::save(&mut h, &format!("bond_graph_editor_empty_{width}"));
    }
}
