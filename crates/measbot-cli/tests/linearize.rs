//! `measbot-cli linearize`: the state space of a scenario or a Modelica model, in every format,
//! and one-line errors for bad names (exit status 2).

mod support;
use support::cli;

fn tmp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("measbot-cli-linearize-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name).to_string_lossy().into_owned()
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = cli(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}):\n{out}"))
}

fn matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
        .collect()
}

#[test]
fn motor_text_names_u_m_and_t_load_with_units() {
    let (code, out, err) = cli(&["linearize", "--scenario", "motor-free-shaft"]);
    assert_eq!(code, 0, "{err}");
    for needle in [
        "u_m [V]",
        "T_load [N·m]",
        "motor.current [A]",
        "motor.w [rad/s]",
        "A (3×3):",
        "B (3×2):",
    ] {
        assert!(out.contains(needle), "{needle} missing:\n{out}");
    }
    assert!(out.contains("linear model: exact"), "{out}");
}

#[test]
fn json_parses_and_has_the_selected_inputs_and_outputs() {
    let v = json(&[
        "linearize",
        "--scenario",
        "robot-current-step",
        "--inputs",
        "i,T_load",
        "--outputs",
        "arm.position,motor.voltage",
        "--format",
        "json",
    ]);
    let names = |k: &str| -> Vec<String> {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|x| x["name"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(names("inputs"), ["i", "T_load"]);
    assert_eq!(names("outputs"), ["arm.position", "motor.voltage"]);
    let n = names("states").len();
    assert_eq!(matrix(&v["a"]).len(), n);
    assert_eq!(matrix(&v["b"])[0].len(), 2);
    // the terminal voltage under the ideal current source: D = R_r + R_I = 1.15 Ω
    assert_eq!(matrix(&v["d"])[1][0], 1.15);
    assert!(v["operating_point"].is_null());
}

#[test]
fn model_file_exported_from_the_scenario_gives_the_same_a() {
    for scenario in ["motor-free-shaft", "robot-current-step"] {
        let file = tmp(&format!("{scenario}.mo"));
        let (code, _, err) = cli(&["export", "--scenario", scenario, "--format", "modelica", "--out", &file]);
        assert_eq!(code, 0, "{err}");
        let own = json(&["linearize", "--scenario", scenario, "--format", "json"]);
        let imported = json(&["linearize", "--model", &file, "--format", "json"]);
        let (a1, a2) = (matrix(&own["a"]), matrix(&imported["a"]));
        assert_eq!(a1.len(), a2.len(), "{scenario}: number of states");
        for (r, (x, y)) in a1.iter().zip(&a2).enumerate() {
            for (c, (p, q)) in x.iter().zip(y).enumerate() {
                assert!((p - q).abs() <= 1e-9 * p.abs().max(1.0), "{scenario}: A[{r},{c}] {p} ≠ {q}");
            }
        }
        // the same source input, named by what it is
        assert_eq!(own["inputs"][0]["name"], imported["inputs"][0]["name"]);
    }
    // MSL paths as outputs; a bad one names itself
    let file = tmp("motor-free-shaft.mo");
    let v = json(&["linearize", "--model", &file, "--outputs", "motor.w", "--format", "json"]);
    assert_eq!(v["outputs"][0]["name"], "motor.w");
    assert_eq!(v["outputs"][0]["unit"], "rad/s");
    let c = matrix(&v["c"]);
    let w = v["states"].as_array().unwrap().iter().position(|s| s["name"] == "motor.w").unwrap();
    assert!(c[0].iter().enumerate().all(|(j, x)| *x == if j == w { 1.0 } else { 0.0 }), "{c:?}");
    let (code, _, err) = cli(&["linearize", "--model", &file, "--outputs", "motor.q"]);
    assert_eq!(code, 2);
    assert!(err.contains("motor.q"), "{err}");
}

#[test]
fn bad_input_name_exits_2_naming_it_and_the_valid_ones() {
    let (code, out, err) = cli(&["linearize", "--scenario", "motor-free-shaft", "--inputs", "u_m,T_lod"]);
    assert_eq!(code, 2, "{out}");
    assert!(err.contains("T_lod") && err.contains("u_m, T_load"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    let (code, _, err) = cli(&["linearize", "--scenario", "motor-free-shaft", "--outputs", "arm.position"]);
    assert_eq!(code, 2);
    assert!(err.contains("arm.position") && err.contains("motor.speed"), "{err}");
    let (code, _, err) = cli(&["linearize", "--scenario", "motor-free-shaft", "--format", "csv"]);
    assert_eq!(code, 2);
    assert!(err.contains("'csv'") && err.contains("matlab"), "{err}");
}

#[test]
fn matlab_and_numpy_formats() {
    let (code, out, err) = cli(&["linearize", "--scenario", "robot-nonlinear-spring", "--format", "matlab"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("sys = ss(A, B, C, D);") && out.contains("sys.InputName = {'i'; 'arm.gravity'; 'T_load'};"));
    assert!(
        out.contains("x0 = [") && out.contains("% operating point: nonlinear model"),
        "{out}"
    );
    let file = tmp("robot.py");
    let (code, _, err) = cli(&[
        "linearize",
        "--scenario",
        "robot-nonlinear-spring",
        "--format",
        "numpy",
        "--out",
        &file,
    ]);
    assert_eq!(code, 0, "{err}");
    let py = std::process::Command::new("python3")
        .arg("-c")
        .arg(format!(
            "exec(open({file:?}).read())\nassert A.shape[0] == len(state_names) == x0.shape[0]\nprint(B.shape[1])"
        ))
        .output();
    match py {
        Ok(o) if o.status.success() => assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "3"),
        Ok(o) if String::from_utf8_lossy(&o.stderr).contains("No module named 'numpy'") => {
            println!("note: numpy not installed; the NumPy output was not run")
        }
        Ok(o) => panic!("python failed: {}", String::from_utf8_lossy(&o.stderr)),
        Err(e) => println!("note: python3 not available ({e}); the NumPy output was not run"),
    }
}
