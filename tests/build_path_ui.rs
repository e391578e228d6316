//! The student's own build path through the Lab's buttons (egui_kittest over AccessKit):
//! Preparation 9 opens the plan (blank subsystems with their flanges), Task 3 opens the plan's
//! Motor, the student changes it, Task 4 opens a model built on that same Motor — the edit is
//! kept; measbot's finished model behind "show measbot's" does not replace the student's work
//! (the next step's button brings it back).

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::{AppState, Mode};
use measbot_sim::scenario::Scenario;

mod support;
use support::lab::{add_students_resistor, harness, press, resistance_in};

/// Back to the Lab tab.
fn to_lab(h: &mut Harness<'static, AppState>) {
    h.get_by_label("Lab").click();
    h.run();
    assert_eq!(h.state().mode, Mode::Lab);
}

#[test]
fn preparation9_task3_task4_keep_the_students_motor() {
    let mut h = harness(AppState::new(Scenario::RobotCurrentStep));
    h.run();
    to_lab(&mut h);

    // Preparation 9: the plan — the package with blank Motor, Belt and ScrewArm and the Robot
    press(&mut h, "Preparation 9 · 001 S2 Prep. 3 — Plan the whole robot");
    press(&mut h, "Open the plan of your robot in the workbench");
    assert_eq!(h.state().mode, Mode::Workbench);
    let models = h.state().workbench.doc().models();
    for m in ["RobotLab.Motor", "RobotLab.Belt", "RobotLab.ScrewArm", "RobotLab.Robot"] {
        assert!(models.iter().any(|x| x == m), "{m} in {models:?}");
    }
    assert_eq!(h.state().workbench.doc().class_path(), "RobotLab.Robot");
    // the plan is blank: the subsystems' insides are the student's (Tasks 3–6)
    assert_eq!(resistance_in(h.state().workbench.doc(), "RobotLab.Motor"), None);

    // Task 3: the plan's Motor opens; the student puts a resistor of their own value in it
    to_lab(&mut h);
    press(&mut h, "Task 3 · 001 S1 Ex. 6 — A reusable motor");
    press(&mut h, "Open your motor to make it a subsystem");
    assert_eq!(h.state().mode, Mode::Workbench);
    assert_eq!(h.state().workbench.doc().class_path(), "RobotLab.Motor");
    add_students_resistor(&mut h.state_mut().workbench);
    h.run();
    // the Check panel reads the decomposition: the motor's other elements are missing
    let check_text: Vec<String> = h.state().workbench.check.findings.iter().map(|f| f.text.clone()).collect();
    assert!(
        check_text
            .iter()
            .any(|t| t.contains("Task 3 (figure 1.3)") && t.contains("EMF, torque constant k_τ")),
        "{check_text:?}"
    );

    // Task 4: a test of the same Motor, the student's R kept
    to_lab(&mut h);
    press(&mut h, "Task 4 — The motor on a current source");
    press(&mut h, "Open your motor for the current source");
    assert_eq!(h.state().mode, Mode::Workbench);
    let doc = h.state().workbench.doc().clone();
    assert_eq!(doc.class_path(), "RobotLab.Task4Motor");
    assert_eq!(resistance_in(&doc, "RobotLab.Motor"), Some(2.5));
    assert!(
        doc.components().iter().any(|c| c.type_name.ends_with("Motor")),
        "Task 4's test uses the student's Motor: {:?}",
        doc.components().iter().map(|c| c.type_name.clone()).collect::<Vec<_>>()
    );

    // measbot's answer opens measbot's motor; the student's package is kept aside
    to_lab(&mut h);
    press(&mut h, "measbot's answer: Task 4");
    press(&mut h, "show it");
    assert_eq!(h.state().mode, Mode::Workbench);
    assert!(h.state().workbench.doc().class_path().starts_with("MeasbotLab."));
    assert!(!h.state().workbench.doc().text().contains("RobotLab"));
    // … and the next step's button brings the student's back, with the edit
    to_lab(&mut h);
    press(&mut h, "Task 5 — The belt transmission");
    press(&mut h, "Build your belt transmission");
    let doc = h.state().workbench.doc().clone();
    assert_eq!(doc.class_path(), "RobotLab.Belt");
    assert_eq!(resistance_in(&doc, "RobotLab.Motor"), Some(2.5));
    assert!(doc.models().iter().any(|m| m == "RobotLab.Task4Motor"));
}

/// Seed 001 S1 Prep. 5 / ex. 5 through the Lab's button: the workbench opens the student's
/// coil class with its parameters and no equations (the check names what is missing); the
/// student writes the two equations in the Text view and the motor with their coil runs as the
/// one with measbot's `Measbot.SaturatingInductor` beside it.
#[test]
fn preparation5_the_student_writes_the_nonlinear_inductor_in_the_text_view() {
    let mut h = harness(AppState::new(Scenario::RobotCurrentStep));
    h.run();
    to_lab(&mut h);
    press(&mut h, "001 S1 Prep. 5 — Plan the nonlinear inductor");
    press(&mut h, "Write your nonlinear inductor");
    assert_eq!(h.state().mode, Mode::Workbench);
    assert_eq!(h.state().workbench.doc().class_path(), "RobotLab.Ex5Motor");
    let problem = h.state().workbench.problem.clone().expect("the empty coil does not run");
    assert!(problem.contains("Phi"), "{problem}");
    support::snapshot::save(&mut h, "ex5_starter");
    // the Text view: the student writes Φ = k₁·atan(k₂·i) and dΦ/dt = k₃·v
    h.get_by_label("Text view").click();
    h.run();
    let text = h.state().workbench.text();
    let written = text.replacen(
        "  // write the coil's two equations here",
        "  Phi = k1*atan(k2*i);\n  der(Phi) = k3*v;\n  // write the coil's two equations here",
        1,
    );
    h.get_by_label("Modelica text").focus();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run();
    h.event(egui::Event::Paste(written));
    h.run();
    let wb = &h.state().workbench;
    assert!(wb.problem.is_none(), "{:?}", wb.problem);
    let run = wb.run.as_ref().expect("a run");
    let channel = |name: &str| {
        run.simulation
            .channels
            .iter()
            .find(|c| c.name == name)
            .unwrap_or_else(|| {
                panic!(
                    "{name} in {:?}",
                    run.simulation.channels.iter().map(|c| &c.name).collect::<Vec<_>>()
                )
            })
            .values
            .clone()
    };
    let (mine, measbots) = (channel("myCoil.i"), channel("measbotCoil.i"));
    let range = measbots.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let worst = mine.iter().zip(&measbots).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(range > 1.0 && worst <= 1e-9 * range, "{worst} of {range}");
    h.get_by_label("Diagram view").click();
    h.run();
    support::snapshot::save(&mut h, "ex5_written");
}
