//! The app driven through its UI by labels (egui_kittest over AccessKit), asserting on the
//! state and the results: sliders, typed values (valid and invalid), fidelity switches,
//! refused combinations, baselines, reset, and a software-rendered frame.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::AppState;
use measbot_sim::params::ParamKey;
use measbot_sim::robot::Compliance;
use measbot_sim::scenario::Scenario;

fn harness() -> Harness<'static, AppState> {
    Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        )
}

fn dominant_hz(state: &AppState) -> f64 {
    let a = state.analysis.as_ref().unwrap();
    a.modes[a.dominant_mode.unwrap()].frequency_hz
}

#[test]
fn moving_the_spring_slider_resimulates() {
    let mut h = harness();
    h.run();
    let f0 = dominant_hz(h.state());
    h.get_by_label("arm.spring_stiffness slider").set_value_accesskit(30_000.0);
    h.run();
    let st = h.state();
    assert_eq!(st.run.params.get(ParamKey::ArmSpringStiffness), 30_000.0);
    let f1 = dominant_hz(st);
    assert!((f1 - 12.3748).abs() < 1e-3, "softer spring, lower arm mode: {f0} → {f1}");
    assert!(st.fragment().contains("arm.spring_stiffness=30000"));
}

fn type_into(h: &mut Harness<'static, AppState>, label: &str, text: &str) {
    h.get_by_label(label).focus();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run();
    h.get_by_label(label).type_text(text);
    h.run();
    h.key_press(egui::Key::Enter);
    h.run();
}

#[test]
fn typed_values_are_applied_or_refused_with_a_message() {
    let mut h = harness();
    h.run();
    type_into(&mut h, "arm.mass value", "-3");
    assert_eq!(h.state().run.params.get(ParamKey::ArmMass), 5.5, "the previous valid value stays");
    let msg = h.state().notices.last().cloned().unwrap_or_default();
    assert!(msg.contains("arm.mass") && msg.contains("allowed"), "{msg}");
    type_into(&mut h, "arm.mass value", "abc");
    assert!(h.state().notices.last().unwrap().contains("not a number"));
    type_into(&mut h, "arm.mass value", "11");
    assert_eq!(h.state().run.params.get(ParamKey::ArmMass), 11.0);
    assert!(dominant_hz(h.state()) < 19.0, "heavier arm, lower frequency");
}

#[test]
fn switching_the_belt_to_rigid_removes_its_states() {
    let mut h = harness();
    h.run();
    let n0 = h.state().result.as_ref().unwrap().state_info.len();
    h.get_by_label("Belt").click();
    h.run();
    h.get_by_label("rigid").click();
    h.run();
    let st = h.state();
    assert_eq!(st.run.fidelity.belt, Compliance::Rigid);
    let res = st.result.as_ref().unwrap();
    assert_eq!(
        res.state_info.len(),
        n0 - 3,
        "two states of the large disc and the belt deflection merge away"
    );
    assert_eq!(st.analysis.as_ref().unwrap().modes.len(), 1);
}

#[test]
fn a_refused_combination_keeps_the_settings_and_says_why() {
    let mut h = harness();
    h.run();
    h.get_by_label("Inductance").click();
    h.run();
    h.get_by_label("linear").click();
    h.run();
    let st = h.state();
    assert_eq!(st.run.fidelity.inductance.as_str(), "none");
    assert!(st.notices.last().unwrap().contains("Preparation 5"));
    assert!(st.error.is_none() && st.result.is_some());
}

#[test]
fn pinning_baselines_labels_what_differs_and_reset_restores() {
    let mut h = harness();
    h.run();
    h.get_by_label("Pin as baseline").click();
    h.run();
    h.get_by_label("arm.friction slider").set_value_accesskit(100.0);
    h.run();
    h.get_by_label("Pin as baseline").click();
    h.run();
    let st = h.state();
    assert_eq!(st.pinned.len(), 2);
    assert_eq!(st.pinned[0].label, "defaults");
    assert_eq!(st.pinned[1].label, "arm.friction=100");
    assert!(st.pinned[1].channel("spring.force").is_some());
    h.get_by_label("Reset all").click();
    h.run();
    assert_eq!(h.state().run.params.get(ParamKey::ArmFriction), 25.0);
    assert_eq!(h.state().pinned.len(), 2, "baselines survive a reset");
}

#[test]
fn scenario_switch_and_space_toggles_play() {
    let mut h = harness();
    h.run();
    h.get_by_label("Scenario").click();
    h.run();
    h.get_by_label("motor-locked-rotor").click();
    h.run();
    assert_eq!(h.state().run.scenario, Scenario::MotorLockedRotor);
    assert!(h.state().result.as_ref().unwrap().channel("arm.position").is_none());
    assert!(!h.state().playing);
    h.key_press(egui::Key::Space);
    h.step();
    assert!(h.state().playing);
}

#[test]
fn software_rendered_frame_is_not_blank() {
    let mut h = Harness::builder().with_size(egui::vec2(1200.0, 800.0)).wgpu().build_ui_state(
        |ui, state: &mut AppState| measbot::ui::show(ui, state),
        AppState::new(Scenario::RobotCurrentStep),
    );
    h.run();
    let img = h.render().expect("render with Mesa's software rasterizer");
    let mut colours: Vec<[u8; 4]> = img.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 50, "only {} colours", colours.len());
}

/// Every text the core hands the UI (task texts, parameter cards with their derivations, analysis
/// explanations and notes, limit messages, refusals) has a glyph in the app's only font, the DejaVu
/// subset (`assets/fonts/subset.sh`): nothing is drawn as a box on the web page or the desktop.
#[test]
fn every_text_the_app_shows_has_a_glyph_in_its_font() {
    let ctx = egui::Context::default();
    measbot::ui::install_fonts(&ctx);
    let _ = ctx.run_ui(egui::RawInput::default(), |_| {});
    let mut texts: Vec<String> = Vec::new();
    for info in measbot_sim::params::catalogue() {
        texts.extend([info.key, info.symbol, info.unit, info.meaning, info.source].map(String::from));
        texts.push(info.derivation.clone());
        texts.push(info.range_text());
        if let Err(e) = info.check(f64::INFINITY) {
            texts.push(e.to_string());
        }
    }
    for &scenario in Scenario::ALL {
        texts.push(scenario.description().to_string());
        let mut state = AppState::new(scenario);
        state.compute_solver_comparison();
        let snapshot: serde_json::Value = serde_json::from_str(&state.snapshot_json()).unwrap();
        collect_strings(&snapshot, &mut texts);
        for (key, value) in scenario.fidelity().options() {
            texts.push(format!("{key} {value}"));
        }
    }
    texts.extend(AppState::from_fragment("#scenario=nope&arm.spring_stiffness=-1&x=1").notices);
    assert!(texts.len() > 200, "collected {} texts", texts.len());
    ctx.fonts_mut(|fonts| {
        for text in &texts {
            let missing: String = text
                .chars()
                .filter(|&c| !c.is_control() && !fonts.has_glyph(&egui::FontId::proportional(14.0), c))
                .collect();
            assert!(missing.is_empty(), "no glyph for {missing:?} in {text:?}");
        }
    });
}

fn collect_strings(v: &serde_json::Value, out: &mut Vec<String>) {
    match v {
        serde_json::Value::String(s) => out.push(s.clone()),
        serde_json::Value::Array(items) => items.iter().for_each(|x| collect_strings(x, out)),
        serde_json::Value::Object(map) => map.iter().for_each(|(k, x)| {
            out.push(k.clone());
            collect_strings(x, out)
        }),
        _ => {}
    }
}

fn harness_of_size(w: f32, h: f32) -> Harness<'static, AppState> {
    Harness::builder()
        .with_size(egui::vec2(w, h))
        .with_step_dt(1.0 / 60.0)
        .with_max_steps(64)
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        )
}

/// Play runs the time cursor at real time: one simulated second of frames moves it one second
/// (it used to stop after a frame: the time slider's rounding was taken for the user scrubbing).
#[test]
fn play_advances_the_cursor_by_the_time_that_passes() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    h.get_by_label("Play").click();
    h.step();
    assert!(h.state().playing);
    let t0 = h.state().cursor_s;
    for _ in 0..60 {
        h.step();
    }
    let t1 = h.state().cursor_s;
    assert!(h.state().playing, "still playing after a second");
    assert!((t1 - t0 - 1.0).abs() < 0.05, "the cursor moved {} s in 1 s of frames", t1 - t0);
    assert!(h.query_by_label("Pause").is_some(), "the button reads Pause while playing");
    h.get_by_label("Pause").click();
    h.step();
    assert!(!h.state().playing);
}

/// The Task 12 chart shows the dampings that are 0 by default (by a stated change), and the
/// obvious fix, damping the arm spring, tops it.
#[test]
fn the_task_12_chart_offers_the_zero_default_dampings() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    let sens = &h.state().analysis.as_ref().unwrap().sensitivity;
    assert_eq!(
        sens[0].key,
        "arm.spring_damping",
        "{:?}",
        sens.iter().take(3).map(|s| &s.key).collect::<Vec<_>>()
    );
    assert!(sens[0].d_damping_ratio_for_change > 0.0);
    assert!(sens.iter().any(|s| s.key == "belt.damping" && s.d_damping_ratio_for_change != 0.0));
    assert!(
        h.query_by_label_contains("d_a 0 → 20 N·s/m").is_some(),
        "the bar names the stated change"
    );
}

fn centre_top(h: &Harness<'static, AppState>) -> f32 {
    h.get_by_label("time cursor slider").rect().top()
}

/// Messages, warnings and longer numbers do not move the widgets under the mouse.
#[test]
fn the_layout_stays_put() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    let y0 = centre_top(&h);
    let analysis_left = h.get_by_label_contains("simulation + analyses").rect().left();
    // the centre ends where the analysis panel begins (no overlap), and it lies inside the window
    let banner = h.get_by_label_contains("first limit crossed").rect();
    assert!(
        banner.right() <= analysis_left,
        "the centre overlaps the analysis panel: {banner:?} vs {analysis_left}"
    );
    assert!(h.get_by_label_contains("simulation + analyses").rect().right() <= 1440.0);
    type_into(&mut h, "arm.mass value", "abc");
    assert!(h.state().notices.last().unwrap().contains("not a number"));
    assert_eq!(centre_top(&h), y0, "a message does not push the centre down");
    // the cursor passes the first limit crossing (1.31 s): the warning is already there, nothing moves
    h.state_mut().cursor_s = 1.5;
    h.run();
    assert_eq!(centre_top(&h), y0, "crossing a limit does not push the plots down");
    h.get_by_label("arm.friction slider").set_value_accesskit(190.0);
    h.run();
    assert_eq!(
        h.get_by_label_contains("simulation + analyses").rect().left(),
        analysis_left,
        "the analysis panel keeps its width"
    );
}

/// The default run starts at rest: the first limit crossed is said next to the plots, with the way
/// out one click away.
#[test]
fn the_first_limit_crossed_is_said_where_the_student_looks() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    let banner = h.get_by_label_contains("first limit crossed");
    assert!(
        banner.rect().top() < h.get_by_label("time cursor slider").rect().top(),
        "above the drawing and the plots"
    );
    assert!(h.state().first_limit_crossed().unwrap().contains("arm travel"));
    h.get_by_label("Start at equilibrium").click();
    h.run();
    assert_eq!(
        h.state().run.fidelity.start,
        measbot_sim::robot::Start::Equilibrium,
        "{:?} {:?}",
        h.state().notices,
        h.state().error
    );
    assert!(
        h.query_by_label("Start at equilibrium").is_none(),
        "nothing falls before the step any more"
    );
}

/// A narrow window shows one panel at a time, chosen by tabs; every panel stays reachable.
#[test]
fn a_narrow_window_stacks_the_panels() {
    let mut h = harness_of_size(390.0, 844.0);
    h.run();
    assert!(
        h.query_by_label("arm.spring_stiffness slider").is_none(),
        "parameters behind their tab"
    );
    h.get_by_label("Parameters").click();
    h.run();
    let slider = h.get_by_label("arm.spring_stiffness slider");
    assert!(slider.rect().right() <= 390.0, "the parameter panel fits the window");
    h.get_by_label("Analysis").click();
    h.run();
    assert!(h.query_by_label_contains("simulation + analyses").is_some());
}

/// Typed numbers with a decimal comma or digit groups are accepted.
#[test]
fn typed_numbers_accept_a_decimal_comma_and_digit_groups() {
    let mut h = harness();
    h.run();
    type_into(&mut h, "arm.spring_stiffness value", "2,5e5");
    assert_eq!(h.state().run.params.get(ParamKey::ArmSpringStiffness), 2.5e5);
    type_into(&mut h, "arm.spring_stiffness value", "300 000");
    assert_eq!(h.state().run.params.get(ParamKey::ArmSpringStiffness), 3e5);
}

/// The plots say how to zoom, carry their legends above the data, and a pinned baseline is named
/// in every plot's legend (drawn in its own colour on top of the live trace).
#[test]
fn plots_have_legends_a_hint_and_named_baselines() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    assert!(h.query_by_label(measbot::ui::plots::PLOT_HINT).is_some(), "the zoom hint is shown");
    let live = h.query_all_by_label("live").count();
    assert!(live >= 4, "a legend per plot, above it: {live}");
    h.get_by_label("Pin as baseline").click();
    h.run();
    let pinned = h.query_all_by_label("baseline 1: defaults").count();
    assert_eq!(pinned, live, "the baseline is in every plot's legend");
    assert_ne!(measbot::ui::plots::baseline_colour(0), measbot::ui::plots::LIVE_COLOUR);
}

/// Arrow keys move a focused slider by one step (1 % of its span), not by the 20 % a 4 px drag does.
#[test]
fn arrow_keys_step_a_slider_finely() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    let before = h.state().run.params.get(ParamKey::MotorInertia);
    h.get_by_label("motor.inertia slider").focus();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    let after = h.state().run.params.get(ParamKey::MotorInertia);
    let ratio = after / before;
    assert!(ratio > 1.0 && ratio < 1.1, "one arrow step: ×{ratio}");
}
