//! "Export FMU" in the scenario bar (issue 12), driven by its label: enabled on the desktop,
//! its click asks the platform for the FMU, and the desktop's writer packs the configuration in
//! force (a changed parameter and modelling choice) into an FMU that reads back as that run.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::app::FmuOf;
use measbot::state::{AppState, Request};
use measbot_sim::params::ParamKey;
use measbot_sim::scenario::Scenario;

#[test]
fn export_fmu_sits_next_to_export_csv_and_writes_the_configuration_in_force() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        );
    h.run();
    assert!(h.query_by_label("Export CSV").is_some());
    h.get_by_label("Export FMU").click();
    h.run();
    assert!(h.state().requests.contains(&Request::ExportFmu));
    assert_eq!(h.state().fmu_file_name(), "measbot-robot-current-step.fmu");

    let mut run = h.state().run.clone();
    run.params.set(ParamKey::ArmMass, 6.25).unwrap();
    run.set("fidelity.belt", "rigid").unwrap();
    let dir = std::env::temp_dir().join(format!("measbot-fmu-ui-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("robot.fmu");
    // any ELF file stands in for the binary: packing does not load it
    let exe = std::env::current_exe().unwrap();
    measbot::native::write_fmu(path.to_str().unwrap(), FmuOf::Run(&run), Some(&exe)).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes.starts_with(b"PK\x03\x04"), "a zip");
    let entries = measbot_fmu::package::unzip(&bytes).unwrap();
    let config = entries.iter().find(|(n, _)| n == "resources/measbot-fmu.json").unwrap();
    let source: measbot_fmu::Source = measbot_fmu::Source::from_config_json(std::str::from_utf8(&config.1).unwrap(), None).unwrap();
    let model = measbot_fmu::Model::build(&source).unwrap();
    assert_eq!(model.parameters.iter().find(|p| p.name == "arm.mass").unwrap().value, 6.25);
    assert!(model.description.contains("fidelity.belt=rigid"));
    let so = entries
        .iter()
        .find(|(n, _)| n == "binaries/linux64/measbot_robot_current_step.so")
        .expect("the binary under its modelIdentifier");
    assert_eq!(so.1, std::fs::read(&exe).unwrap());
    // without a binary found, the message says how to build it
    let missing = measbot::native::write_fmu(path.to_str().unwrap(), FmuOf::Run(&run), Some(&dir.join("nothing.so"))).unwrap_err();
    assert!(missing.contains("nothing.so") && missing.contains("cannot read"), "{missing}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The workbench: "Export FMU" next to its "Export CSV" asks for the model's FMU, and the
/// model's text and class make an FMU whose model builds with the workbench's states.
#[test]
fn the_workbench_exports_its_model_as_an_fmu() {
    let text = include_str!("../crates/measbot-sim/src/modelica/testdata/omedit_motor_step.mo");
    let mut state = AppState::new(Scenario::RobotCurrentStep);
    state.workbench.open_text("motor.mo", text).unwrap();
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), state);
    h.get_by_label("Workbench").click();
    h.run();
    assert!(h.query_by_label("Export CSV").is_some());
    h.get_by_label("Export FMU").click();
    h.run();
    assert!(h.state().requests.contains(&Request::ExportWorkbenchFmu));
    let wb = &h.state().workbench;
    let (file_text, class) = (wb.text(), wb.doc().class_path().to_string());
    assert_eq!(class, "MotorStep");
    let dir = std::env::temp_dir().join(format!("measbot-fmu-ui-wb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("motor.fmu");
    let what = FmuOf::Model {
        file_name: "motor.mo",
        text: &file_text,
        class: &class,
    };
    measbot::native::write_fmu(path.to_str().unwrap(), what, Some(&std::env::current_exe().unwrap())).unwrap();
    let entries = measbot_fmu::package::unzip(&std::fs::read(&path).unwrap()).unwrap();
    let mo = entries.iter().find(|(n, _)| n == "resources/model.mo").unwrap();
    assert_eq!(mo.1, file_text.as_bytes());
    let source = measbot_fmu::Source::model("motor.mo", &file_text, Some(&class), &[]);
    let model = measbot_fmu::Model::build(&source).unwrap();
    let states: Vec<&str> = model.system().states.iter().map(|s| s.name.as_str()).collect();
    let checked: Vec<&str> = wb.check.states.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(states, checked, "the FMU's states are the workbench's");
    std::fs::remove_dir_all(&dir).ok();
}
