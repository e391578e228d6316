//! The Lab guide as a new student meets it (egui_kittest over AccessKit): from a fresh app the
//! Lab tab, the first three steps — each step's button sets it up, an answer typed, a number
//! checked with its verdict on screen — and the answers surviving a save and restore of the
//! persisted state (what the browser's storage and the desktop file keep). A rendered frame of
//! the guide with the spring-law figure is saved for a look.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::{AppState, Mode};
use measbot_sim::scenario::Scenario;

mod support;
use support::lab::{harness, press};
use support::pointer::type_into;

/// Opens a step's section by its header.
fn open_step(h: &mut Harness<'static, AppState>, header: &str) {
    press(h, header);
}

/// Types into a field and lets the frame settle (no Enter: the answer field is multiline).
fn type_answer(h: &mut Harness<'static, AppState>, label: &str, text: &str) {
    h.get_by_label(label).focus();
    h.run();
    h.get_by_label(label).type_text(text);
    h.run();
}

#[test]
fn a_new_student_does_the_first_three_steps_and_keeps_the_answers() {
    let mut h = harness(AppState::new(Scenario::RobotCurrentStep));
    h.run();
    // the Lab is the first tab
    h.get_by_label("Lab").click();
    h.run();
    assert_eq!(h.state().mode, Mode::Lab);
    h.get_by_label("Lab guide");

    // step 1, Preparation 1 (open on arrival): its button sets up the free-shaft motor in the
    // Scenarios mode (the state space is in the analysis panel); back to the Lab
    h.get_by_label("Open motor-free-shaft").click();
    h.run();
    assert_eq!(h.state().mode, Mode::Scenarios);
    assert_eq!(h.state().run.scenario, Scenario::MotorFreeShaft);
    h.get_by_label("State space (Preparation 1)");
    h.get_by_label("Lab").click();
    h.run();
    type_answer(&mut h, "answer: Preparation 1", "x = (i, w), u = (u_m, T_load)");
    // a number with its unit, checked against −R/L = −1.15/3.39e-3 = −339.2 1/s (±2 %)
    type_into(&mut h, "A's first entry a₁₁ = −R/L [1/s]", "-339 1/s");
    h.get_by_label_contains("✔ -339 1/s agrees with measbot's -339.233");
    // a wrong one says by how much, the tolerance, and is not accepted
    type_into(&mut h, "A's first entry a₁₁ = −R/L [1/s]", "-295");
    h.get_by_label_contains("✗ -295 1/s is +13.0 % from measbot's -339.233");
    type_into(&mut h, "A's first entry a₁₁ = −R/L [1/s]", "-0.339 1/ms");
    h.get_by_label_contains("✔ -339 1/s agrees");
    // the derivation only when asked
    assert!(h.query_by_label_contains("∂(di/dt)/∂i = −R/L").is_none());
    press(&mut h, "derivation: A's first entry a₁₁ = −R/L");
    h.get_by_label_contains("∂(di/dt)/∂i = −R/L = −1.15 Ω / 0.00339 H");

    // step 2, 001 S1 Prep. 1: the bond graph opens beside the guide
    open_step(&mut h, "001 S1 Prep. 1 — Bond graph, causality and states");
    press(&mut h, "Open the bond graph of motor-free-shaft");
    assert_eq!(h.state().mode, Mode::Lab);
    assert!(h.state().show_bond_graph && matches!(h.state().bond_graph, Some(Ok(_))));
    h.get_by_role_and_label(egui::accesskit::Role::Canvas, "bond graph");
    type_answer(&mut h, "answer: 001 S1 Prep. 1", "no conflict; states i and w");
    press(&mut h, "measbot's answer: 001 S1 Prep. 1");
    h.get_by_label_contains("Both storages");

    // step 3, Preparation 2 · 001 S1 Prep. 2: the block diagram is the student's to build — the
    // starter has its inputs and scopes, not the gains
    open_step(&mut h, "Preparation 2 · 001 S1 Prep. 2 — The motor as a block diagram");
    press(&mut h, "Build the block diagram in the workbench");
    assert_eq!(h.state().mode, Mode::Workbench);
    let names: Vec<String> = h.state().workbench.doc().components().into_iter().map(|c| c.name).collect();
    assert!(names.iter().any(|n| n == "um") && !names.iter().any(|n| n == "invL"), "{names:?}");
    h.get_by_label("Lab").click();
    h.run();
    type_answer(&mut h, "answer: Preparation 2 · 001 S1 Prep. 2", "integrators i and w");

    // what the platform keeps, restored into a fresh app (a reload)
    let json = h.state().lab.answers_json();
    let answers = h.state().lab.answers.clone();
    assert_eq!(answers.text.len(), 3, "{answers:?}");
    assert_eq!(answers.numbers.get("prep1.a11").map(String::as_str), Some("-0.339 1/ms"));
    let mut fresh = AppState::new(Scenario::RobotCurrentStep);
    fresh.mode = Mode::Lab;
    fresh.lab.restore(&json).expect("the kept answers read back");
    let mut h2 = harness(fresh);
    h2.run();
    assert_eq!(h2.state().lab.answers, answers);
    // on screen again: the verdict of the restored number and the restored answers
    h2.get_by_label_contains("✔ -339 1/s agrees");
    open_step(&mut h2, "001 S1 Prep. 1 — Bond graph, causality and states");
    let field = h2.get_by_label("answer: 001 S1 Prep. 1");
    assert_eq!(field.value().as_deref(), Some("no conflict; states i and w"));
    // answers that do not read are refused with a reason and change nothing
    let mut other = AppState::new(Scenario::RobotCurrentStep);
    let e = other.lab.restore("{not json").unwrap_err();
    assert!(e.contains("lab answers"), "{e}");
    assert!(other.lab.answers.is_empty());
}

/// The guide beside the run, the spring-law figure open: rendered by the real renderer and saved
/// (`target/lab-guide.png`) for a look; the frame is not blank.
#[test]
fn the_guide_renders_with_its_figure() {
    let mut state = AppState::new(Scenario::RobotCurrentStep);
    state.mode = Mode::Lab;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .wgpu()
        .build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), state);
    h.run();
    open_step(&mut h, "001 S2 Ex. 6a — Linear against nonlinear spring");
    press(&mut h, "Open robot-nonlinear-spring");
    h.get_by_label_contains("tan law (seed 001 eq. (2)), singular at δ = ±0.6 mm (tan period 1.2 mm)");
    // the law plot exports like every plot: the SVG asked for is the figure with its axes
    press(&mut h, "export the spring laws as SVG");
    let asked = h.state().requests.iter().rev().find_map(|r| match r {
        measbot::state::Request::ExportFigure { key, .. } => Some(key.clone()),
        _ => None,
    });
    assert_eq!(asked.as_deref(), Some(measbot_sim::lab::figures::SPRING));
    let svg = h
        .state()
        .figure(measbot_sim::lab::figures::SPRING)
        .map(|f| f.to_svg())
        .unwrap_or_default();
    assert!(svg.contains("deflection δ [mm]") && svg.contains("spring force F [N]"), "{svg}");
    press(&mut h, "mark the spring laws for the report");
    assert!(h.state().report_html().contains("Spring force against deflection"));
    // Preparation 1 closed, so that the figure is in view
    assert_eq!(h.state().run.scenario, Scenario::RobotNonlinearSpring);
    press(&mut h, "Preparation 1 — The motor in state-space form");
    h.get_by_label("answer: 001 S2 Ex. 6a").scroll_to_me();
    h.run();
    h.run();
    save_render(&mut h, "lab-guide.png");
    // the coil's laws with the nonlinear-inductor run's current range
    open_step(&mut h, "001 S1 Ex. 5 — The nonlinear inductor");
    press(&mut h, "Open motor-nonlinear-inductor");
    assert_eq!(h.state().run.scenario, Scenario::MotorNonlinearInductor);
    h.get_by_label_contains("the current run (motor-nonlinear-inductor) spans i = ");
    h.get_by_label("answer: 001 S1 Ex. 5").scroll_to_me();
    h.run();
    h.run();
    save_render(&mut h, "lab-inductor.png");
}

/// Renders the frame, checks it is not blank and saves it under `target/`.
fn save_render(h: &mut Harness<'static, AppState>, name: &str) {
    let img = h.render().expect("render with the software rasterizer");
    let (w, hgt) = img.dimensions();
    let mut colours: Vec<u32> = img
        .as_raw()
        .chunks(4)
        .map(|p| u32::from_le_bytes([p[0], p[1], p[2], p[3]]))
        .collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 50, "{name}: the frame looks blank: {} colours", colours.len());
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join(name);
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).ok();
    }
    if let Ok(file) = std::fs::File::create(&out) {
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, hgt);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        if let Ok(mut wr) = enc.write_header() {
            wr.write_image_data(img.as_raw()).ok();
        }
    }
}

/// The hand-in report carries what the student did: only the steps worked on, measbot's answer
/// only where the student asked for it (marked as measbot's, and kept with the answers across a
/// reload), and the student's workbench model — its diagram, parameters and plots.
#[test]
fn the_report_carries_the_student_s_work_and_measbot_s_answer_only_where_asked() {
    let mut h = harness(AppState::new(Scenario::RobotCurrentStep));
    h.run();
    h.get_by_label("Lab").click();
    h.run();
    // Preparation 1: answered, measbot's answer not asked for
    type_answer(&mut h, "answer: Preparation 1", "x = (i, w)");
    // 001 S1 Prep. 1: measbot's answer asked for (and hidden again: it was still shown once)
    open_step(&mut h, "001 S1 Prep. 1 — Bond graph, causality and states");
    press(&mut h, "measbot's answer: 001 S1 Prep. 1");
    h.get_by_label_contains("Both storages");
    press(&mut h, "measbot's answer: 001 S1 Prep. 1");
    assert!(h.query_by_label_contains("Both storages").is_none());
    // Preparation 2: the block diagram in the workbench (the finished one, as a student who
    // completed the starter has it)
    open_step(&mut h, "Preparation 2 · 001 S1 Prep. 2 — The motor as a block diagram");
    h.state_mut().open_block_diagram();
    assert_eq!(h.state().mode, Mode::Workbench);
    h.run();
    h.get_by_label("Lab").click();
    h.run();
    press(&mut h, "Report");
    assert!(h.state().requests.iter().any(|r| matches!(r, measbot::state::Request::SaveReport)));
    let html = h.state().report_html();
    let guide = measbot_sim::lab::Guide::new().unwrap();
    let why_of = |id: &str| guide.step(id).unwrap().why[0].text.clone();
    let esc = |t: &str| {
        t.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
            .replace('\'', "&#39;")
    };
    // the steps worked on, with the student's answers
    assert!(html.contains("<h3>Preparation 1: The motor in state-space form</h3>") && html.contains("<pre>x = (i, w)</pre>"));
    assert!(html.contains("<h3>001 S1 Prep. 1: Bond graph, causality and states</h3>"));
    // never opened: no heading, no measbot answer
    assert!(!html.contains("<h3>Task 11"), "a step never opened is not in the report");
    assert!(!html.contains(&esc(&why_of("task11"))), "Task 11's answer was never asked for");
    assert!(!html.contains("Why:"));
    // Preparation 1's answer was not asked for: absent; 001 S1 Prep. 1's was: present, marked
    assert!(!html.contains(&esc(&why_of("prep1"))), "Preparation 1's answer was not asked for");
    let marked = format!(
        "<blockquote class=\"measbot\"><p class=\"label\">{}</p><p>{}",
        esc(measbot_sim::report::MEASBOT_ANSWER),
        esc(&why_of("s1prep1"))
    );
    assert!(html.contains(&marked), "the asked-for answer, marked as measbot's");
    assert_eq!(html.matches("<blockquote class=\"measbot\">").count(), 1);
    // the workbench model: the diagram with the 1/L gain, its parameters, its plots
    assert!(html.contains("<h2>Your workbench model</h2>"));
    assert!(html.contains("class=\"diagram\"><svg") && html.contains(">invL</text>"));
    assert!(html.contains("<td>invL.k</td>"), "the parameter table");
    let plotted = h.state().workbench.shown_variables();
    assert!(!plotted.is_empty());
    for v in &plotted {
        // a signal without a unit (a block's output) is labelled by its name alone
        assert!(
            html.contains(&format!(">{v} [")) || html.contains(&format!(">{v}</text>")),
            "the plot of {v}"
        );
    }
    // "shown" is kept with the answers, and an answers file saved before it existed still reads
    let json = h.state().lab.answers_json();
    let mut fresh = AppState::new(Scenario::RobotCurrentStep);
    fresh.lab.restore(&json).unwrap();
    assert!(fresh.lab.answers.measbot_shown.contains("s1prep1") && !fresh.lab.answers.measbot_shown.contains("prep1"));
    fresh
        .lab
        .restore(r#"{"text":{"prep1":"old"},"numbers":{}}"#)
        .expect("an old file loads");
    assert!(fresh.lab.answers.measbot_shown.is_empty() && fresh.lab.answers.text["prep1"] == "old");
}

/// Preparation 4: the assumed b_m's effect as a figure, and b_m from two points of the real
/// diagram typed with prefixed units: 250 mN·m at 0 rpm, 0.2 N·m at 3 krpm gives
/// 0.05 N·m / 314.159 rad/s = 1.59155e-4 N·m·s/rad (by hand), which goes into the report.
#[test]
fn preparation_4_shows_what_b_m_does_and_computes_it_from_two_points() {
    let mut state = AppState::new(Scenario::RobotCurrentStep);
    state.mode = Mode::Lab;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .wgpu()
        .build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), state);
    h.run();
    press(&mut h, "Preparation 1 — The motor in state-space form");
    open_step(&mut h, "Preparation 4 · 001 S1 Prep. 4 — The motor's constants");
    h.get_by_label_contains("b_m is an assumption");
    h.get_by_label_contains("What the assumed b_m does");
    h.get_by_label_contains("b_m = 1e-5 N·m·s/rad: τm = ");
    type_into(&mut h, "torque T0 at 0 rpm [N·m]", "250 mN·m");
    type_into(&mut h, "torque T1 at speed n [N·m]", "0,2 Nm");
    type_into(&mut h, "speed n [rpm]", "3 krpm");
    h.get_by_label_contains("your b_m: ω(n) = n·2π/60 = 314.159265 rad/s");
    h.get_by_label_contains("= 1.591549e-4 N·m·s/rad (outside");
    h.get_by_label("speed n [rpm]").scroll_to_me();
    h.run();
    h.run();
    save_render(&mut h, "lab-prep4.png");
    type_into(&mut h, "torque T1 at speed n [N·m]", "0.3");
    h.get_by_label_contains("torque T1 at speed n: 0.3 N·m is above T0 = 0.25 N·m");
    press(&mut h, "mark what the assumed b_m does for the report");
    let html = h.state().report_html();
    assert!(html.contains("Your b_m from two points of the constant-current line") && html.contains("What the assumed b_m does"));
}

/// The Lab's figures carry their legends above the plot, as the exported SVG does: in the
/// spring-law plot (001 S2 Ex. 6a) the legend sat on the tan branch, in Preparation 4's b_m plot
/// on the τm curve.
#[test]
fn the_lab_figures_legends_sit_above_the_plot_not_on_the_curves() {
    let mut state = AppState::new(Scenario::RobotCurrentStep);
    state.mode = Mode::Lab;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .wgpu()
        .build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), state);
    h.run();
    for (step, figure, entries) in [
        (
            "001 S2 Ex. 6a — Linear against nonlinear spring",
            "figure the spring laws",
            &["tan law, eq. (2)", "linear F = K·δ"][..],
        ),
        (
            "Preparation 4 · 001 S1 Prep. 4 — The motor's constants",
            "figure what the assumed b_m does",
            &[][..],
        ),
    ] {
        open_step(&mut h, step);
        h.get_by_label(figure).scroll_to_me();
        h.run();
        let plot = h.get_by_label(figure).rect();
        let names: Vec<String> = if entries.is_empty() {
            // every series of the b_m sweep
            let params = h.state().run.params.clone();
            let points = h.state_mut().lab.friction_sweep(&params).clone().expect("the sweep");
            let assumed = params.get(measbot_sim::params::ParamKey::MotorFriction);
            measbot_sim::lab::friction::sweep_figure(&points, assumed)
                .series
                .iter()
                .map(|s| s.name.clone())
                .collect()
        } else {
            entries.iter().map(|e| e.to_string()).collect()
        };
        assert!(!names.is_empty());
        for name in &names {
            let entry = h.get_by_label(name).rect();
            assert!(
                entry.bottom() <= plot.top() && entry.bottom() >= plot.top() - 120.0,
                "{step}: '{name}' at {entry:?} is not above the plot {plot:?}"
            );
        }
        support::snapshot::save(&mut h, &figure.replace(' ', "_"));
        open_step(&mut h, step);
    }
}
