//! `measbot-cli report`: the HTML report of a configuration, checked against `analyse --format
//! json` for the same configuration and against the data sheet's values.

mod support;
use support::cli;

/// The `d` attributes of the `<path>` elements: every coordinate in them.
fn path_numbers(html: &str) -> Vec<f64> {
    html.split("<path d=\"")
        .skip(1)
        .flat_map(|p| {
            p[..p.find('"').unwrap_or(0)]
                .split([' ', ',', 'M', 'L'])
                .filter(|t| !t.is_empty())
                .map(|t| t.parse::<f64>().unwrap_or(f64::NAN))
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn report_writes_the_figures_the_changed_parameters_and_the_modes() {
    let file = std::env::temp_dir().join(format!("measbot-report-{}.html", std::process::id()));
    let path = file.to_string_lossy().to_string();
    let config = [
        "--scenario",
        "robot-current-step",
        "--set",
        "arm.mass=6.5",
        "--set",
        "fidelity.belt=rigid",
    ];
    let mut args = vec!["report"];
    args.extend(config);
    args.extend(["--out", &path]);
    let (code, _, err) = cli(&args);
    assert_eq!(code, 0, "{err}");
    let html = std::fs::read_to_string(&file).unwrap();
    std::fs::remove_file(&file).ok();
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    // the four main channels, each an inline SVG with its axis labels and units
    assert_eq!(html.matches("<svg").count(), 4);
    for label in ["arm.position [m]", "spring.force [N]", "motor.speed [rad/s]", "motor.current [A]"] {
        assert!(html.contains(&format!(">{label}</text>")), "{label}");
    }
    assert_eq!(html.matches(">time [s]</text>").count(), 4);
    let nums = path_numbers(&html);
    assert!(
        nums.len() > 4000 && nums.iter().all(|v| v.is_finite()),
        "{} coordinates",
        nums.len()
    );
    // the changed parameter: 6.5 kg against the data sheet's 5.5 kg (seed 000: "the arm weighs 5.5 kg")
    assert!(html.contains("<td>arm.mass</td>"));
    assert!(
        html.contains("<td class=\"num\">6.5</td><td>kg</td><td class=\"num\">5.5</td>"),
        "arm.mass row"
    );
    assert!(html.contains("<td>fidelity.belt</td><td>rigid</td><td>changed (default elastic)</td>"));
    // the modes as the analysis computes them for the same configuration
    let (code, json, err) = {
        let mut a = vec!["analyse", "--format", "json"];
        a.extend(config);
        cli(&a)
    };
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert!(!modes.is_empty());
    for m in modes {
        let f = m["frequency_hz"].as_f64().unwrap();
        let z = m["damping_ratio"].as_f64().unwrap();
        assert!(
            html.contains(&format!("<td class=\"num\">{f:.4}</td><td class=\"num\">{z:.5}</td>")),
            "mode {f} Hz, ζ {z}"
        );
    }
    let tau_e = v["time_constants"]["electrical_s"].as_f64().unwrap();
    assert!(html.contains(&format!("<td class=\"num\">{:.4}</td>", tau_e * 1e3)), "τe");
}

#[test]
fn a_motor_scenario_s_report_has_its_own_channels_and_bad_input_is_named() {
    let (code, html, err) = cli(&["report", "--scenario", "motor-free-shaft"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(html.matches("<svg").count(), 2, "motor speed and current: the motor has no arm");
    assert!(html.contains(">motor.speed [rad/s]</text>") && !html.contains("arm.position [m]"));
    // its 0.01 s step time differs from the data sheet's and is the scenario's own value
    assert!(html.contains("<td>input.step_time</td>") && html.contains("the scenario&#39;s value"));
    let (code, _, err) = cli(&["report", "--scenario", "robot-current-step", "--set", "arm.mass=-1"]);
    assert_eq!(code, 2);
    assert!(err.contains("arm.mass") && err.lines().count() == 1, "{err}");
    let (code, _, err) = cli(&["report"]);
    assert_eq!(code, 2);
    assert!(err.contains("--scenario"), "{err}");
    let (code, _, err) = cli(&["report", "--scenario", "robot-current-step", "--format", "json"]);
    assert_eq!(code, 2);
    assert!(err.contains("HTML"), "{err}");
}
