//! The `measbot-cli` contract: commands, CSV/JSON shapes, and exit status 2 with one line for bad input.

mod support;
use support::cli;

#[test]
fn params_lists_every_key_with_derivations() {
    let (code, out, _) = cli(&["params", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let keys: Vec<&str> = v.as_array().unwrap().iter().map(|p| p["key"].as_str().unwrap()).collect();
    for k in [
        "motor.torque_constant",
        "motor.resistance",
        "motor.inductance",
        "motor.inertia",
        "motor.friction",
        "belt.small_disc_inertia",
        "belt.small_disc_friction",
        "belt.small_disc_radius",
        "belt.large_disc_inertia",
        "belt.large_disc_friction",
        "belt.large_disc_radius",
        "belt.stiffness",
        "belt.damping",
        "screw.inertia",
        "screw.ratio",
        "arm.spring_stiffness",
        "arm.spring_damping",
        "arm.mass",
        "arm.friction",
        "arm.gravity",
        "input.current",
        "input.voltage",
        "input.step_time",
    ] {
        assert!(keys.contains(&k), "{k}");
    }
    let (code, text, _) = cli(&["params"]);
    assert_eq!(code, 0);
    assert!(text.contains("derivation: 0.4 % of 750 mm") && text.contains("ESTIMATE"));
}

#[test]
fn simulate_csv_has_the_columns_and_exact_sample_times() {
    let (code, out, err) = cli(&["simulate", "--scenario", "robot-current-step", "--t-end", "3", "--dt", "0.01"]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in [
        "time [s]",
        "arm.position [m]",
        "arm.velocity [m/s]",
        "motor.speed [rad/s]",
        "motor.current [A]",
        "motor.voltage [V]",
        "spring.force [N]",
        "belt.force [N]",
    ] {
        assert!(header.contains(&c), "{c} missing from {header:?}");
    }
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 301);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0], k as f64 * 0.01);
        assert!(r.iter().all(|v| v.is_finite()));
    }
    // the values read back exactly: the same f64s as the simulator's own
    let mut run = measbot_sim::scenario::Run::new(measbot_sim::scenario::Scenario::RobotCurrentStep);
    run.set("t-end", "3").unwrap();
    run.set("dt", "0.01").unwrap();
    let res = run.simulate().unwrap();
    let col = header.iter().position(|h| *h == "spring.force [N]").unwrap();
    let exact = res.channel("spring.force").unwrap();
    assert!(
        rows.iter().map(|r| r[col]).zip(exact).all(|(a, b)| a.to_bits() == b.to_bits()),
        "CSV round-trips every value exactly"
    );
    let (code, json, _) = cli(&[
        "simulate",
        "--scenario",
        "motor-locked-rotor",
        "--format",
        "json",
        "--t-end",
        "0.02",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["data"]["time"].as_array().unwrap().len(), 2001);
    assert!(v["solver"]["method"].as_str().unwrap() == "exact-zoh");
}

#[test]
fn simulate_writes_to_a_file() {
    let path = std::env::temp_dir().join(format!("measbot-cli-test-{}.csv", std::process::id()));
    let p = path.to_str().unwrap();
    let (code, out, _) = cli(&["simulate", "--scenario", "motor-free-shaft", "--out", p]);
    assert_eq!(code, 0);
    assert!(out.is_empty());
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("time [s],"));
    let _ = std::fs::remove_file(path);
}

#[test]
fn analyse_json_has_the_contract_keys() {
    let (code, out, err) = cli(&[
        "analyse",
        "--scenario",
        "robot-current-step",
        "--format",
        "json",
        "--set",
        "arm.spring_stiffness=30000",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert!(!modes.is_empty());
    let mut last = 0.0;
    for m in modes {
        let f = m["frequency_hz"].as_f64().unwrap();
        assert!(f >= last);
        last = f;
        assert!(m["damping_ratio"].as_f64().is_some() && m["damped_frequency_hz"].as_f64().is_some());
    }
    assert!(v["time_constants"]["electrical_s"].as_f64().unwrap() > 0.0);
    assert!(v["time_constants"]["mechanical_s"].as_f64().unwrap() > 0.0);
    assert!(v["limits"].as_array().unwrap().len() >= 6);
    assert!(v["states"].as_array().unwrap().iter().any(|s| s["name"] == "arm.spring.deflection"));
    assert!(v["solver"]["steps"].as_u64().unwrap() > 0);
    assert_eq!(v["params"]["arm.spring_stiffness"].as_f64().unwrap(), 30000.0);
    let (code, text, _) = cli(&["analyse", "--scenario", "motor-block-diagram"]);
    assert_eq!(code, 0);
    assert!(text.contains("block diagram vs component model"));
}

#[test]
fn sweep_gives_one_row_per_value() {
    let (code, out, err) = cli(&[
        "sweep",
        "--scenario",
        "robot-current-step",
        "--param",
        "arm.spring_stiffness",
        "--from",
        "30000",
        "--to",
        "120000",
        "--steps",
        "4",
        "--t-end",
        "4",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 5);
    assert!(lines[0].starts_with("arm.spring_stiffness,dominant_frequency_hz,dominant_damping_ratio"));
    let f: Vec<f64> = lines[1..].iter().map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert!(f.windows(2).all(|w| w[1] > w[0]), "stiffer spring, higher frequency: {f:?}");
}

#[test]
fn bad_input_exits_2_with_one_line_naming_the_problem() {
    let cases: &[(&[&str], &str)] = &[
        (&["simulate", "--scenario", "robot-jump"], "robot-jump"),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "arm.colour=3"],
            "arm.colour",
        ),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "arm.mass=heavy"],
            "arm.mass",
        ),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "arm.mass=NaN"],
            "arm.mass",
        ),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "arm.mass=inf"],
            "arm.mass",
        ),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "arm.mass=0"],
            "arm.mass = 0 is out of range: allowed >",
        ),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "motor.inertia=-1"],
            "motor.inertia",
        ),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "belt.small_disc_radius=0"],
            "belt.small_disc_radius",
        ),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "screw.ratio=0"],
            "screw.ratio",
        ),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "belt.stiffness=-1"],
            "belt.stiffness",
        ),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "arm.friction=-2"],
            "arm.friction",
        ),
        (&["simulate", "--scenario", "robot-current-step", "--dt", "0"], "dt"),
        (&["simulate", "--scenario", "robot-current-step", "--dt", "-0.1"], "dt"),
        (&["simulate", "--scenario", "robot-current-step", "--t-end", "-1"], "t-end"),
        (&["simulate", "--scenario", "robot-current-step", "--t-end", "1e9"], "t-end"),
        (&["simulate", "--scenario", "robot-current-step", "--t-end", "abc"], "t-end"),
        (
            &["simulate", "--scenario", "robot-current-step", "--set", "fidelity.belt=wobbly"],
            "fidelity.belt",
        ),
        (
            &[
                "simulate",
                "--scenario",
                "robot-current-step",
                "--set",
                "fidelity.inductance=linear",
            ],
            "Preparation 5",
        ),
        (&["simulate", "--scenario", "robot-current-step", "--format", "xml"], "--format"),
        (
            &[
                "sweep",
                "--scenario",
                "robot-current-step",
                "--param",
                "arm.mass",
                "--from",
                "0",
                "--to",
                "2",
                "--steps",
                "3",
            ],
            "arm.mass",
        ),
        (
            &[
                "sweep",
                "--scenario",
                "robot-current-step",
                "--param",
                "arm.mass",
                "--from",
                "1",
                "--to",
                "2",
                "--steps",
                "zero",
            ],
            "--steps",
        ),
        (&["frobnicate"], "frobnicate"),
        (&["simulate"], "--scenario"),
    ];
    for (args, needle) in cases {
        let (code, out, err) = cli(args);
        assert_eq!(code, 2, "{args:?}: exit {code}, stderr {err}");
        assert!(out.is_empty(), "{args:?} printed to stdout");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
        assert!(!err.contains("panicked"));
    }
}

/// A small deterministic generator for the `--set` property below (each case spawns a process,
/// so a few dozen fixed cases; measbot-cli needs no proptest for them).
struct Gen(u64);

impl Gen {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
    /// Text from characters people paste: digits, signs, separators, link syntax, non-ASCII.
    fn text(&mut self) -> String {
        let pool: Vec<char> = "0123456789.,eE+-−_ '%#&=?/\\\"*aZnNfI€ößλ😀\u{a0}\u{2009}".chars().collect();
        (0..self.below(12)).map(|_| *self.pick(&pool)).collect()
    }
}

#[test]
fn any_set_value_is_simulated_or_refused_by_name() {
    let mut keys: Vec<String> = measbot_sim::params::catalogue().iter().map(|p| p.key.to_string()).collect();
    keys.extend(measbot_sim::scenario::Run::setting_keys().into_iter().map(String::from));
    let values = [
        "0",
        "-1",
        "2.5",
        "7,5",
        "75 000",
        "75,000",
        "1e+5",
        "−2",
        "1e308",
        "-1e308",
        "1e-320",
        "1e999",
        "NaN",
        "inf",
        "-inf",
        "",
        "%",
        "%41",
        "€",
        "0x10",
        "1.2.3",
        "rigid",
        "nonlinear",
        "controller",
        "equilibrium",
        "bdf",
        "&",
        "#",
    ];
    let mut g = Gen(0x006d_6561_7362_6f74);
    let mut exits = [0usize; 2];
    for case in 0..60 {
        let key = match g.below(4) {
            0 => g.text(),
            _ => g.pick(&keys).clone(),
        };
        let value = match g.below(5) {
            0 => g.text(),
            1 => format!("{:e}", f64::from_bits(g.next())),
            2 => g.pick(&values).to_string(),
            // a value the key accepts: within the slider span, or one of the option's choices
            _ => match measbot_sim::params::catalogue().iter().find(|p| p.key == key) {
                Some(p) => {
                    let (lo, hi) = p.explore_range(p.value);
                    format!("{}", lo + (hi - lo) * (g.below(1001) as f64 / 1000.0))
                }
                None => g
                    .pick(&[
                        "rigid", "elastic", "linear", "none", "on", "off", "rest", "bdf", "tsit45", "0.05", "1e-3",
                    ])
                    .to_string(),
            },
        };
        let (scenario, t_end) = if case % 2 == 0 {
            ("motor-free-shaft", "0.01")
        } else {
            ("robot-current-step", "0.2")
        };
        let set = format!("{key}={value}");
        let args = ["simulate", "--scenario", scenario, "--set", &set, "--t-end", t_end];
        let (code, out, err) = cli(&args);
        // the key as the CLI reads it: up to the first '=', trimmed
        let named = key.split('=').next().unwrap_or_default().trim().to_string();
        match code {
            0 => {
                exits[0] += 1;
                let mut lines = out.lines();
                assert!(lines.next().is_some_and(|h| h.starts_with("time [s],")), "{args:?}: {out:.200}");
                for l in lines {
                    assert!(
                        l.split(',').all(|x| x.parse::<f64>().is_ok_and(f64::is_finite)),
                        "{args:?}: a non-finite sample in '{l}'"
                    );
                }
            }
            2 => {
                exits[1] += 1;
                assert!(out.is_empty(), "{args:?} printed to stdout");
                assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
                assert!(err.starts_with("measbot-cli: "), "{args:?}: {err}");
                // a refusal names the key; valid settings the solver fails on say what failed
                assert!(
                    err.contains(&named) || err.contains(" failed"),
                    "{args:?}: '{err}' does not name '{named}'"
                );
            }
            _ => panic!("{args:?}: exit {code} (3 is a panic), stderr {err}"),
        }
    }
    // both sides were exercised
    assert!(exits[0] >= 5 && exits[1] >= 5, "accepted {}, refused {}", exits[0], exits[1]);
}

/// The robot's job and its speed loop are listed, and the sweep over the approach speed gives the
/// distance error per speed: 2·b_a·v/k_a for a slow approach (derived from the data sheet's
/// b_a = 25 N·s/m and k_a = 75 kN/m), growing with the speed.
#[test]
fn distance_measurement_sweeps_over_the_approach_speed() {
    let (code, out, err) = cli(&["scenarios"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("robot-speed-control") && out.contains("robot-distance-measurement"),
        "{out}"
    );
    let (code, out, err) = cli(&[
        "sweep",
        "--scenario",
        "robot-distance-measurement",
        "--param",
        "distance.approach_speed",
        "--from",
        "0.0025",
        "--to",
        "0.005",
        "--steps",
        "2",
        "--set",
        "distance.upper_surface=0.005",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for r in rows {
        let speed = r["distance.approach_speed"].as_f64().unwrap();
        let error = r["distance_error_m"].as_f64().unwrap_or_else(|| panic!("{r}"));
        let expected = 2.0 * 25.0 * speed / 75e3;
        assert!((error - expected).abs() < 2e-3 * expected, "v = {speed}: {error} vs {expected}");
        assert!((r["measured_distance_m"].as_f64().unwrap() - 0.025 - error).abs() < 1e-12);
    }
}
