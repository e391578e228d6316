//! `measbot-cli bondgraph`: the JSON structure, SVG and text for a scenario and a Modelica model,
//! and exit status 2 with a message naming the problem for bad input.

mod support;
use support::cli;

fn strs<'a>(v: &'a serde_json::Value, key: &str) -> Vec<&'a str> {
    v.as_array().unwrap().iter().map(|x| x[key].as_str().unwrap()).collect()
}

/// The whole robot (ideal current source, elastic belt and arm spring): p of the motor, the large
/// disc and the arm, q of the belt and the arm spring; the small disc and the screw in
/// derivative causality (rigidly on the motor's and the large disc's shafts); the composer's
/// 8 states with the 3 positions unmatched.
#[test]
fn the_robot_json_has_the_expected_states() {
    let (code, out, err) = cli(&["bondgraph", "--scenario", "robot-current-step"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let mut states = strs(&v["states"], "name");
    states.sort_unstable();
    assert_eq!(states, ["arm.p", "arm.spring.q", "belt.large_disc.p", "belt.q", "motor.p"]);
    let derivative: Vec<&str> = v["elements"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["causality"] == "derivative")
        .map(|e| e["component"].as_str().unwrap())
        .collect();
    assert_eq!(derivative, ["belt.small_disc", "screw"]);
    assert_eq!(v["conflicts"].as_array().unwrap().len(), 2);
    let rows = v["comparison"]["rows"].as_array().unwrap();
    assert_eq!(rows.iter().filter(|r| r["composer"].is_string()).count(), 8);
    assert_eq!(rows.iter().filter(|r| r["matched"] == true).count(), 5);
    let bonds = v["bonds"].as_array().unwrap();
    assert_eq!(bonds.len(), 23);
    assert!(bonds.iter().all(|b| b["stroke"] == "from" || b["stroke"] == "to"));
    assert_eq!(v["title"], "robot-current-step");
}

#[test]
fn a_set_changes_the_graph_and_svg_and_text_are_written() {
    // Preparation 5 through --set: the inductor in derivative causality, the composer refuses
    let (code, out, err) = cli(&[
        "bondgraph",
        "--scenario",
        "robot-current-step",
        "--set",
        "fidelity.inductance=linear",
        "--format",
        "text",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("motor.L is in derivative causality") && out.contains("Preparation 5"),
        "{out}"
    );
    assert!(out.contains("the composer refuses this model"), "{out}");
    let file = std::env::temp_dir().join(format!("measbot-bondgraph-{}.svg", std::process::id()));
    let path = file.to_string_lossy().to_string();
    let (code, _, err) = cli(&["bondgraph", "--scenario", "motor-two-inductors", "--format", "svg", "--out", &path]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&file).unwrap();
    std::fs::remove_file(&file).ok();
    assert!(svg.starts_with("<svg") && svg.contains("I: motor.L2") && svg.contains("derivative causality"));
}

#[test]
fn a_modelica_model_gets_its_bond_graph() {
    let file = std::env::temp_dir().join(format!("measbot-bondgraph-{}.mo", std::process::id()));
    std::fs::write(
        &file,
        "model M
  Modelica.Electrical.Analog.Sources.ConstantVoltage source(V = 10);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 2);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 0.01);
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(source.p, resistor.p);
  connect(resistor.n, inductor.p);
  connect(inductor.n, source.n);
  connect(source.n, ground.p);
end M;
",
    )
    .unwrap();
    let path = file.to_string_lossy().to_string();
    let (code, out, err) = cli(&["bondgraph", "--model", &path]);
    std::fs::remove_file(&file).ok();
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(strs(&v["states"], "name"), ["inductor.p"]);
    assert_eq!(v["comparison"]["rows"][0]["composer"], "inductor.current");
}

#[test]
fn bad_input_exits_with_status_2_and_says_why() {
    let (code, _, err) = cli(&["bondgraph", "--scenario", "nope"]);
    assert_eq!(code, 2);
    assert!(err.contains("nope") && err.contains("robot-current-step"), "{err}");
    let (code, _, err) = cli(&["bondgraph", "--model", "/nonexistent/model.mo"]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/model.mo") && err.contains("cannot read"), "{err}");
    let (code, _, err) = cli(&["bondgraph"]);
    assert_eq!(code, 2);
    assert!(err.contains("--scenario") && err.contains("--model"), "{err}");
    let (code, _, err) = cli(&["bondgraph", "--scenario", "robot-current-step", "--format", "csv"]);
    assert_eq!(code, 2);
    assert!(err.contains("json, svg or text"), "{err}");
    let file = std::env::temp_dir().join(format!("measbot-bondgraph-bad-{}.mo", std::process::id()));
    std::fs::write(&file, "model M\n  Modelica.Electrical.Analog.Basic.Resistor r(R = );\nend M;\n").unwrap();
    let path = file.to_string_lossy().to_string();
    let (code, _, err) = cli(&["bondgraph", "--model", &path]);
    std::fs::remove_file(&file).ok();
    assert_eq!(code, 2);
    assert!(err.contains(&path) && err.contains("line 2"), "{err}");
}
