//! `export --format fmu`: the FMU's files, its parameters as `--set` left them, and one-line
//! errors (exit status 2) for a missing binary, a bad `--set` and missing options.

mod support;
use support::cli;

fn tmp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("measbot-cli-fmu-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name).to_string_lossy().into_owned()
}

/// Any ELF file stands in for libmeasbot_fmu.so (packing does not load it): the CLI itself.
const STAND_IN: &str = env!("CARGO_BIN_EXE_measbot-cli");

#[test]
fn a_scenario_with_sets_exports_as_an_fmu_with_those_values() {
    let out = tmp("robot.fmu");
    let (code, _, err) = cli(&[
        "export",
        "--format",
        "fmu",
        "--scenario",
        "robot-current-step",
        "--set",
        "arm.mass=6",
        "--set",
        "fidelity.belt=rigid",
        "--t-end",
        "3",
        "--fmu-binary",
        STAND_IN,
        "--out",
        &out,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("wrote") && err.contains("GUID {"), "{err}");
    let entries = measbot_fmu::package::unzip(&std::fs::read(&out).unwrap()).unwrap();
    let file = |name: &str| {
        entries
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, d)| d.clone())
            .unwrap_or_else(|| panic!("no {name}"))
    };
    assert_eq!(
        file("binaries/linux64/measbot_robot_current_step.so"),
        std::fs::read(STAND_IN).unwrap()
    );
    let xml = String::from_utf8(file("modelDescription.xml")).unwrap();
    assert!(xml.contains(r#"name="arm.mass" valueReference="#), "{xml}");
    let mass = xml.split(r#"name="arm.mass""#).nth(1).unwrap();
    assert!(mass.contains(r#"<Real start="6.0" unit="kg""#), "{}", &mass[..300]);
    assert!(xml.contains(r#"stopTime="3.0""#));
    assert!(xml.contains("fidelity.belt=rigid"));
    assert!(xml.contains("<ModelExchange") && xml.contains("<CoSimulation"));
}

#[test]
fn a_modelica_model_exports_as_an_fmu() {
    let mo = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../measbot-sim/src/modelica/testdata/omedit_motor_step.mo"
    );
    let out = tmp("motor.fmu");
    let (code, _, err) = cli(&[
        "export",
        "--format",
        "fmu",
        "--model",
        mo,
        "--set",
        "resistor.R=2.5",
        "--fmu-binary",
        STAND_IN,
        "--out",
        &out,
    ]);
    assert_eq!(code, 0, "{err}");
    let entries = measbot_fmu::package::unzip(&std::fs::read(&out).unwrap()).unwrap();
    assert!(entries.iter().any(|(n, _)| n == "binaries/linux64/measbot_MotorStep.so"));
    assert!(entries
        .iter()
        .any(|(n, d)| n == "resources/model.mo" && d.starts_with(b"model MotorStep")));
}

#[test]
fn export_errors_are_one_line_naming_the_problem() {
    let out = tmp("bad.fmu");
    let (code, _, err) = cli(&[
        "export",
        "--format",
        "fmu",
        "--scenario",
        "robot-current-step",
        "--set",
        "arm.mass=-1",
        "--fmu-binary",
        STAND_IN,
        "--out",
        &out,
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("arm.mass") && err.contains("out of range"), "{err}");
    let (code, _, err) = cli(&[
        "export",
        "--format",
        "fmu",
        "--scenario",
        "robot-current-step",
        "--fmu-binary",
        "/nonexistent.so",
        "--out",
        &out,
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--fmu-binary /nonexistent.so: cannot read"), "{err}");
    let (code, _, err) = cli(&["export", "--format", "fmu", "--scenario", "robot-current-step"]);
    assert_eq!(code, 2);
    assert!(err.contains("--out FILE.fmu"), "{err}");
    let (code, _, err) = cli(&["export", "--format", "fmu", "--out", &out]);
    assert_eq!(code, 2);
    assert!(err.contains("--scenario NAME or --model FILE.mo"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}
