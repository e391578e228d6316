//! The layout as a student meets it (egui_kittest over AccessKit): the parameter sliders (the
//! data-sheet value mid-rail, a plain drag that moves little per pixel, Shift for finer still,
//! the hover card beside the panel, not over its neighbours), the analysis panel's text inside
//! the panel at 1280 and 1440 px, the schematic saying when the arm is drawn at the screw's end,
//! the phone (390×844: one plot large with the chosen slider under it) and the Lab guide's step
//! staying beside whatever its setup button opens.

use egui_kittest::kittest::{NodeT, Queryable};
use egui_kittest::Harness;
use measbot::state::{AppState, Mode};
use measbot_sim::params::{catalogue, ParamKey};
use measbot_sim::scenario::Scenario;

fn harness_at(size: egui::Vec2, state: AppState) -> Harness<'static, AppState> {
    Harness::builder()
        .with_size(size)
        .with_max_steps(64)
        .build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), state)
}

fn harness(width: f32, height: f32) -> Harness<'static, AppState> {
    harness_at(egui::vec2(width, height), AppState::new(Scenario::RobotCurrentStep))
}

/// A pointer drag by `dx` px from `from`, in small steps, with `modifiers` held.
fn drag_by(h: &mut Harness<'static, AppState>, from: egui::Pos2, dx: f32, modifiers: egui::Modifiers) {
    h.event(egui::Event::ModifiersChanged(modifiers));
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=8 {
        h.hover_at(from + egui::vec2(dx * k as f32 / 8.0, 0.0));
        h.run();
    }
    h.drop_at(from + egui::vec2(dx, 0.0));
    h.run();
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    h.run();
}

fn stiffness(h: &Harness<'static, AppState>) -> f64 {
    h.state().run.params.get(ParamKey::ArmSpringStiffness)
}

/// Section 1.2.4's 75 kN/m spring: a click at the slider's mid-point sets about the data-sheet
/// value (the log rail spans 7.5…750 kN/m, 0.1…10×, so its middle is the geometric mean
/// √(7500·750000) = 75000 N/m); a plain 24 px drag moves it by less than a factor 1.6 (the
/// issue measured 75 000 → 20 000 N/m, a factor 3.75, on the 120 px slider); the same drag with
/// Shift moves it at least five times less in log terms.
#[test]
fn a_slider_is_centred_on_the_data_sheet_value_and_moves_little_per_pixel() {
    let mut h = harness(1440.0, 900.0);
    h.run();
    h.state_mut().set("arm.spring_stiffness", "20000").expect("a valid stiffness");
    h.get_by_label("arm.spring_stiffness slider").scroll_to_me();
    h.run();
    let slider = h.get_by_label("arm.spring_stiffness slider").rect();
    let mid = slider.center();
    h.hover_at(mid);
    h.run();
    h.drag_at(mid);
    h.run();
    h.drop_at(mid);
    h.run();
    let k_mid = stiffness(&h);
    let data_sheet = 75_000.0;
    assert!(
        (k_mid / data_sheet).ln().abs() < (1.05f64).ln(),
        "a click mid-rail gives {k_mid} N/m, not within 5 % of the data sheet's {data_sheet} N/m"
    );
    h.state_mut().reset_param(ParamKey::ArmSpringStiffness);
    h.run();
    let start = h.get_by_label("arm.spring_stiffness slider").rect().center();
    drag_by(&mut h, start, -24.0, egui::Modifiers::NONE);
    let plain = stiffness(&h);
    assert!(plain < data_sheet, "a drag to the left lowers k_a: {plain}");
    let plain_factor = data_sheet / plain;
    assert!(
        plain_factor < 1.6,
        "a 24 px drag moves k_a from 75000 to {plain} N/m (×1/{plain_factor:.2}): too coarse"
    );
    h.state_mut().reset_param(ParamKey::ArmSpringStiffness);
    h.run();
    drag_by(&mut h, start, -24.0, egui::Modifiers::SHIFT);
    let fine = stiffness(&h);
    assert!(fine < data_sheet, "a Shift drag to the left lowers k_a too: {fine}");
    let fine_factor = data_sheet / fine;
    assert!(
        fine_factor.ln() * 5.0 < plain_factor.ln(),
        "Shift: ×1/{fine_factor:.4} against ×1/{plain_factor:.4} without it"
    );
}

/// Every log-scaled slider in the panel has its data-sheet value at the rail's middle (drawn
/// there as a mark): the catalogue's default against the span's geometric mean.
#[test]
fn every_log_slider_has_the_data_sheet_value_mid_rail() {
    use measbot_sim::params::Scale;
    let defaults = Scenario::RobotCurrentStep.parameters();
    let mut checked = 0;
    for (info, key) in catalogue().iter().zip(ParamKey::ALL) {
        let d = defaults.get(*key);
        if info.scale != Scale::Log || d <= 0.0 {
            continue;
        }
        let (lo, hi) = info.explore_range(d);
        let frac = measbot::ui::params_panel::slider_fraction(d, lo, hi, true);
        assert!((frac - 0.5).abs() < 0.02, "{}: the default sits at {frac:.3} of the rail", info.key);
        checked += 1;
    }
    assert!(checked > 10, "{checked} log sliders");
}

/// The hover card of a slider opens beside the parameter panel: it overlaps neither the slider
/// above nor the one below.
#[test]
fn the_hover_card_does_not_cover_the_neighbouring_sliders() {
    let mut h = harness(1440.0, 900.0);
    h.run();
    h.get_by_label("arm.spring_stiffness slider").scroll_to_me();
    h.run();
    let spring = h.get_by_label("arm.spring_stiffness slider").rect();
    h.hover_at(spring.center());
    // the tooltip waits for the pointer to rest
    for _ in 0..10 {
        h.step();
    }
    h.run();
    let card = h.get_by_label_contains("source: section 1.2.4: spring constant 75 kN/m").rect();
    for neighbour in ["arm.spring_damping slider", "arm.mass slider", "screw.ratio slider"] {
        let r = h.get_by_label(neighbour).rect();
        assert!(!card.intersects(r), "the card {card:?} covers {neighbour} at {r:?}");
    }
    assert!(
        card.left() >= spring.right(),
        "the card {card:?} is beside the panel, right of {spring:?}"
    );
}

/// Every text of the analysis panel that can wrap (a text with a space: sentences, headings,
/// buttons), with every section open, lies inside the panel at 1280 and 1440 px — wrapped, none
/// cut off at the window's edge. Single tokens (a state-space matrix's entries) scroll sideways
/// in their own area.
#[test]
fn the_analysis_text_is_inside_the_panel() {
    for (width, height) in [(1280.0, 720.0), (1440.0, 900.0)] {
        let mut h = harness(width, height);
        h.state_mut().open_all_panels = true;
        h.run();
        h.state_mut().compute_solver_comparison();
        h.state_mut().open_all_panels = true;
        h.run();
        let heading = h.get_by_label("Analysis").rect();
        let panel_left = heading.left() - 12.0;
        let mut seen = 0;
        let mut outside = Vec::new();
        for node in h.root().children_recursive() {
            let Some(r) = node.accesskit_node().bounding_box() else { continue };
            // buttons and headers carry a label, texts a value
            let n = node.accesskit_node();
            let label = n.label().or_else(|| n.value()).unwrap_or_default();
            if r.x0 < panel_left as f64 || !label.trim().contains(' ') {
                continue;
            }
            seen += 1;
            if r.x1 > width as f64 {
                outside.push(format!("{label:?} ends at x = {:.0}", r.x1));
            }
        }
        assert!(seen > 20, "{seen} texts found in the panel at {width} px");
        assert!(outside.is_empty(), "at {width} px, cut off on the right: {outside:#?}");
    }
}

/// The first screen (the Lab beside the robot's current step) says what the run is about, and
/// when the arm runs past the 1 m screw (14 m at the run's end: an ideal current source and no
/// end stops) the drawing says it is drawn at the screw's end, inside the drawing.
#[test]
fn the_schematic_says_what_the_run_is_and_when_the_arm_is_beyond_the_screw() {
    let mut state = AppState::new(Scenario::RobotCurrentStep);
    state.mode = Mode::Lab;
    let mut h = harness_at(egui::vec2(1440.0, 900.0), state);
    h.run();
    h.get_by_label_contains("Tasks 7–8 and 11: the whole robot, a 3.9 A current step");
    assert!(
        h.query_by_label_contains("beyond the screw's end").is_none(),
        "at t = 0 the arm is on the screw"
    );
    let t_end = h.state().run.t_end;
    h.state_mut().cursor_s = t_end;
    h.run();
    let mark = h.get_by_label_contains("⚠ beyond the screw's end: arm at x = +").rect();
    let window = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1440.0, 900.0));
    assert!(window.contains_rect(mark), "the mark {mark:?} is on screen");
}

/// A phone (390×844 logical px), the Scenarios' Plots tab, laid out for Task 12: one plot takes
/// at least 45 % of the height, and the chosen slider (the arm spring's) is on the screen with
/// it — dragging it changes the plotted run. A rendered frame is saved to look at.
#[test]
fn a_phone_shows_one_plot_large_with_its_slider_under_it() {
    let (w, hgt) = (390.0, 844.0);
    let mut h = Harness::builder()
        .with_size(egui::vec2(w, hgt))
        .with_max_steps(64)
        .wgpu()
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        );
    h.run();
    let window = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(w, hgt));
    // the plot lies between its header (the export buttons) and the slider's picker
    let header = h.get_by_label("export arm.position as SVG").rect();
    let picker = h.get_by_label("Slider").rect();
    let plot_height = picker.top() - header.bottom();
    assert!(
        plot_height >= 0.45 * hgt,
        "the plot is {plot_height:.0} px high, less than 45 % of {hgt} px"
    );
    let slider = h.get_by_label("arm.spring_stiffness slider").rect();
    assert!(
        window.contains_rect(slider) && window.contains_rect(header),
        "plot header {header:?} and slider {slider:?} are both on the screen"
    );
    // the animation is one line until opened
    assert!(h.query_by_label("time cursor slider").is_none(), "the animation starts collapsed");
    let before = h.state().generation;
    let from = slider.center();
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    h.hover_at(from + egui::vec2(-40.0, 0.0));
    h.run();
    h.drop_at(from + egui::vec2(-40.0, 0.0));
    h.run();
    assert!(
        h.state().run.params.get(ParamKey::ArmSpringStiffness) < 75_000.0 && h.state().generation > before,
        "the slider under the plot re-simulates the run"
    );
    match h.render() {
        Ok(image) => {
            let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("phone-390x844.png");
            image.save(&path).expect("saved");
            println!("phone frame: {}", path.display());
        }
        Err(e) => println!("no renderer on this machine, screenshot skipped: {e}"),
    }
}

/// Every setup button keeps its step's question on the screen, whatever it opens: Preparation
/// 1's and Task 12's (the Scenarios), Task 1's (the Lab), Preparation 2's (the workbench) — the
/// guide's step docked beside it; hidden on request and shown again.
#[test]
fn the_guide_stays_beside_what_a_setup_button_opens() {
    let guide = measbot_sim::lab::Guide::new().expect("the guide builds");
    let mut state = AppState::new(Scenario::RobotCurrentStep);
    state.mode = Mode::Lab;
    let mut h = harness_at(egui::vec2(1440.0, 900.0), state);
    h.run();
    let window = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1440.0, 900.0));
    for id in ["prep1", "task1", "prep2", "task12"] {
        let step = guide.step(id).expect("a step of the guide");
        let label = step.setup.label();
        h.get_by_label("Lab").click();
        h.run();
        let header = format!("{} — {}", step.number, step.title);
        if h.query_by_label(&label).is_none() {
            h.get_by_label(&header).scroll_to_me();
            h.run();
            h.get_by_label(&header).click();
            h.run();
        }
        h.get_by_label(&label).scroll_to_me();
        h.run();
        h.get_by_label(&label).click();
        h.run();
        let question = h.get_by_label(step.question).rect();
        assert!(
            window.intersects(question),
            "{id}: after \"{label}\" ({:?}) the question is at {question:?}",
            h.state().mode
        );
    }
    assert_eq!(h.state().mode, Mode::Scenarios, "Task 12 opens the Scenarios");
    let task12 = guide.step("task12").expect("task 12").question;
    h.get_by_label("hide the guide's step").click();
    h.run();
    assert!(h.query_by_label(task12).is_none() && !h.state().guide_docked);
    h.get_by_label("Lab guide: show").click();
    h.run();
    h.get_by_label(task12);
}
