//! "Export FMU" in the scenario bar (issue 12), driven by its label: enabled on the desktop,
//! its click asks the platform for the FMU, and the desktop's writer packs the configuration in
//! force (a changed parameter and modelling choice) into an FMU that reads back as that run.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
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
    measbot::native::write_fmu(path.to_str().unwrap(), &run, Some(&exe)).unwrap();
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
    let missing = measbot::native::write_fmu(path.to_str().unwrap(), &run, Some(&dir.join("nothing.so"))).unwrap_err();
    assert!(missing.contains("nothing.so") && missing.contains("cannot read"), "{missing}");
    std::fs::remove_dir_all(&dir).ok();
}
