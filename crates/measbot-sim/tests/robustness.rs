//! Property tests over the parameter space: every run returns results or an error that names
//! what it refuses, never a panic, and no NaN or infinity reaches a channel or the analysis.
//!
//! * `scaled_model_constants`: the model constants scaled by up to 10^±3 with every combination
//!   of modelling choices. A refused value names its key and leaves the old one; a refused
//!   combination is exactly one of the known conflicts and names the options in conflict; every
//!   other run simulates and analyses, or ends in one of the numerical limits `known_failure`
//!   names (a stiff corner where the solver stops and says where).
//! * `every_constant_anywhere_in_its_range`: every constant of the catalogue drawn anywhere in its
//!   allowed range (log-uniform over twelve decades below the maximum for the strictly positive
//!   ones, exact zeros where zero is allowed). Such runs may fail to solve (a 1 µg arm on a
//!   10¹² N/m spring): then the error says which computation failed, and that is all it may do.
//! * `slider_spans`: every constant within the span a slider explores, all at once: as above.
//! * `found`: the bugs these properties found, one run each.

use measbot_sim::analysis::{analyse_result, Analysis, AnalysisOptions};
use measbot_sim::params::{catalogue, Group, ParamInfo, ParamKey as K, Scale};
use measbot_sim::scenario::{Run, Scenario, SimResult};
use measbot_sim::SimError;
use proptest::prelude::*;
use std::collections::BTreeMap;

const FIDELITY: &[(&str, &[&str])] = &[
    ("fidelity.source", &["voltage", "current", "controller"]),
    ("fidelity.inductance", &["none", "linear", "two-in-series", "nonlinear"]),
    ("fidelity.belt", &["elastic", "rigid"]),
    ("fidelity.arm_coupling", &["elastic", "rigid"]),
    ("fidelity.spring_law", &["linear", "nonlinear"]),
    ("fidelity.start", &["rest", "equilibrium"]),
    ("fidelity.speed_loop", &["off", "pi"]),
];

fn model_keys() -> Vec<K> {
    catalogue()
        .iter()
        .zip(K::ALL)
        .filter(|(p, _)| matches!(p.group, Group::Motor | Group::Belt | Group::Screw | Group::Arm))
        .map(|(_, k)| *k)
        .collect()
}

/// A short horizon (the properties are about values, not about long runs), stepping inside it,
/// and everyday tolerances instead of the 1e-12 default: a stiff corner then costs thousands of
/// steps, not millions.
fn short(run: &mut Run) {
    let (t_end, step) = if run.scenario.is_motor() {
        ("0.05", "0.01")
    } else {
        ("0.5", "0.1")
    };
    for (k, v) in [
        ("t-end", t_end),
        ("input.step_time", step),
        ("solver.rtol", "1e-6"),
        ("solver.atol", "1e-9"),
    ] {
        run.set(k, v).unwrap();
    }
}

/// Applies the modelling choices (every value is a valid choice: no refusal allowed).
fn choose(run: &mut Run, choices: &[usize]) {
    for ((key, opts), c) in FIDELITY.iter().zip(choices) {
        run.set(key, opts[c % opts.len()]).unwrap();
    }
}

/// The options of the run, by key.
fn options(run: &Run) -> BTreeMap<&'static str, &'static str> {
    run.fidelity.options().into_iter().collect()
}

/// The conflict a combination of modelling choices has, if any: the words its refusal must
/// contain (the options in conflict, as `key=value`).
fn conflict(run: &Run) -> Option<Vec<String>> {
    let o = options(run);
    let (source, inductance) = (o["fidelity.source"], o["fidelity.inductance"]);
    let named = |keys: &[&str]| Some(keys.iter().map(|k| format!("{k}={}", o[k])).collect());
    // in the order the builder refuses them: the distance measurement's surfaces and drive,
    // then the network (the speed loop commands a current), then the composer
    if run.scenario == Scenario::RobotDistanceMeasurement {
        let p = &run.params;
        if !(p.get(K::DistanceLowerSurface) < 0.0 && p.get(K::DistanceUpperSurface) > 0.0) {
            return Some(vec!["distance.lower_surface".into(), "lower < 0 < upper".into()]);
        }
        if o["fidelity.speed_loop"] != "pi" || o["fidelity.load"] != "robot" {
            return named(&["fidelity.load", "fidelity.speed_loop"]);
        }
    }
    if o["fidelity.speed_loop"] == "pi" && source == "voltage" {
        return named(&["fidelity.speed_loop", "fidelity.source"]);
    }
    if source == "current" && inductance != "none" {
        return named(&["fidelity.source", "fidelity.inductance"]);
    }
    if source != "current" && inductance == "none" {
        return named(&["fidelity.source"]);
    }
    if o["fidelity.start"] == "equilibrium" && o["fidelity.load"] != "robot" {
        return named(&["fidelity.start"]);
    }
    if run.scenario == Scenario::MotorBlockDiagram && (source != "voltage" || inductance != "linear") {
        return Some(vec!["fidelity.source=voltage".into(), "fidelity.inductance=linear".into()]);
    }
    None
}

/// Checks a refused combination: exactly the expected conflict, in words that name it.
fn check_refusal(run: &Run, e: &SimError) -> Result<(), TestCaseError> {
    let Some(words) = conflict(run) else {
        return Err(TestCaseError::fail(format!("{run:?}: refused without a known conflict: {e}")));
    };
    prop_assert!(e.is_invalid(), "{e}: a conflict of options is an invalid configuration");
    let msg = e.to_string();
    for w in &words {
        prop_assert!(msg.contains(w.as_str()), "the refusal {msg:?} does not name {w}");
    }
    Ok(())
}

/// The failures of valid configurations that are known and accepted, each in words: numerical
/// limits of extreme settings (the solver stops and says where), not bugs. A failure of a valid
/// configuration that is not one of these fails the property.
fn known_failure(run: &Run, e: &SimError) -> Option<&'static str> {
    let msg = e.to_string();
    let o = options(run);
    if o["fidelity.inductance"] == "nonlinear" && msg.contains("Step size is too small") {
        return Some("a saturated coil (L(i) = k1·k2/(k3·(1 + (k2·i)²)) → 0) at the input step: the restart finds no step");
    }
    if o["fidelity.spring_law"] == "nonlinear" && (msg.contains("Step size is too small") || msg.contains("maximum number of timesteps")) {
        return Some("the nonlinear spring stiffens without bound towards its 0.6 mm singularity");
    }
    if o["fidelity.start"] == "equilibrium"
        && o["fidelity.source"] == "controller"
        && msg.contains("no holding state within the PI controller's")
    {
        return Some(
            "no holding state within the source's limits (a 1 m small disc needs a holding current the controller's ±60 V cannot drive)",
        );
    }
    None
}

/// Fails unless `e`, from a valid configuration, is a known failure.
fn check_known(run: &Run, what: &str, e: &SimError) -> Result<(), TestCaseError> {
    match known_failure(run, e) {
        Some(_) => Ok(()),
        None => Err(TestCaseError::fail(format!(
            "{what} of a valid configuration {:?} failed: {e}",
            options(run)
        ))),
    }
}

/// Checks a result and its analysis: every channel and every number of the analysis finite.
fn check_result(run: &Run, res: &SimResult, a: &Analysis) -> Result<(), TestCaseError> {
    for c in &res.channels {
        prop_assert_eq!(c.values.len(), res.times.len(), "{} has a sample per time", &c.name);
        if let Some(k) = c.values.iter().position(|v| !v.is_finite()) {
            return Err(TestCaseError::fail(format!(
                "{} = {} at t = {} s",
                c.name, c.values[k], res.times[k]
            )));
        }
    }
    let bad = finite::non_finite(a);
    prop_assert!(
        bad.is_empty(),
        "non-finite numbers in the analysis of {:?}: {:?}",
        options(run),
        bad
    );
    // serde_json turns a NaN into null: the maps built from numbers must hold numbers only
    for (what, map) in [("last", &a.last), ("params", &a.params)] {
        for (k, v) in map {
            prop_assert!(v.is_number(), "{}.{} = {} in the analysis JSON", what, k, v);
        }
    }
    prop_assert!(!serde_json::to_string(a).unwrap().contains("NaN"));
    for m in &a.modes {
        prop_assert!(m.frequency_hz > 0.0, "a mode at {} Hz", m.frequency_hz);
    }
    Ok(())
}

const OPTS: AnalysisOptions = AnalysisOptions {
    sensitivity: true,
    solver_comparison: false,
    bode_points: 12,
};

/// A value anywhere in a constant's allowed range: `u` in [0, 1] picks it, `zero` asks for an
/// exact zero where zero is allowed.
fn anywhere(p: &ParamInfo, u: f64, zero: bool) -> f64 {
    if zero && p.min == 0.0 && !p.min_exclusive {
        return 0.0;
    }
    let v = match p.scale {
        Scale::Log => {
            let lo = if p.min > 0.0 { p.min } else { p.max * 1e-12 };
            (lo.ln() + u * (p.max.ln() - lo.ln())).exp()
        }
        Scale::Linear => p.min + u * (p.max - p.min),
    };
    // the ends of the range are allowed unless the minimum is exclusive
    let v = v.clamp(p.min, p.max);
    if p.min_exclusive && v <= p.min {
        p.min + (p.max - p.min) * 1e-9
    } else {
        v
    }
}

#[path = "support/seeded.rs"]
mod seeded;
use seeded::config;

proptest! {
    #![proptest_config(config(40))]

    #[test]
    fn scaled_model_constants(
        scen in 0usize..Scenario::ALL.len(),
        factors in proptest::collection::vec(-3.0f64..3.0, 32),
        choices in proptest::collection::vec(0usize..4, FIDELITY.len()),
        current in -20.0f64..20.0,
    ) {
        let mut run = Run::new(Scenario::ALL[scen]);
        short(&mut run);
        run.set("input.current", &current.to_string()).unwrap();
        for (k, f) in model_keys().iter().zip(&factors) {
            let v = run.params.get(*k);
            // scale by 10^f; a refused value must name its key and leave the old one
            let proposed = if v == 0.0 { 10f64.powf(*f) } else { v * 10f64.powf(*f) };
            let before = run.params.get(*k);
            if let Err(e) = run.params.set(*k, proposed) {
                prop_assert_eq!(run.params.get(*k), before);
                prop_assert!(e.to_string().contains(k.as_str()), "refusal of {}={}: {}", k, proposed, e);
            }
        }
        choose(&mut run, &choices);
        match run.simulate() {
            Ok(res) => {
                prop_assert!(conflict(&run).is_none(), "{:?} should have been refused", conflict(&run));
                match analyse_result(&run, &res, OPTS) {
                    Ok(a) => check_result(&run, &res, &a)?,
                    Err(e) => check_known(&run, "the analysis", &e)?,
                }
            }
            Err(e) if e.is_invalid() && conflict(&run).is_some() => check_refusal(&run, &e)?,
            Err(e) => check_known(&run, "the simulation", &e)?,
        }
    }
}

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn every_constant_anywhere_in_its_range(
        scen in 0usize..Scenario::ALL.len(),
        us in proptest::collection::vec(0.0f64..=1.0, K::ALL.len()),
        zeros in proptest::collection::vec(proptest::bool::weighted(0.2), K::ALL.len()),
        choices in proptest::collection::vec(0usize..4, FIDELITY.len()),
        step in 0.0f64..1.0,
    ) {
        let mut run = Run::new(Scenario::ALL[scen]);
        short(&mut run);
        for ((p, u), z) in catalogue().iter().zip(&us).zip(&zeros) {
            let v = anywhere(p, *u, *z);
            if let Err(e) = run.set(p.key, &format!("{v:e}")) {
                return Err(TestCaseError::fail(format!("{} = {v:e} is in its range ({}) but refused: {e}", p.key, p.range_text())));
            }
        }
        let step = step * run.t_end;
        run.set("input.step_time", &format!("{step:e}")).unwrap();
        choose(&mut run, &choices);
        match run.simulate() {
            Ok(res) => {
                prop_assert!(conflict(&run).is_none());
                match analyse_result(&run, &res, OPTS) {
                    Ok(a) => check_result(&run, &res, &a)?,
                    // a valid configuration on which a computation failed: it must say which
                    Err(e) if !e.is_invalid() => prop_assert!(e.to_string().contains(" failed"), "analysis: {}", e),
                    Err(e) => check_known(&run, "the analysis", &e)?,
                }
            }
            Err(e) if e.is_invalid() && conflict(&run).is_some() => check_refusal(&run, &e)?,
            Err(e) if !e.is_invalid() => prop_assert!(e.to_string().contains(" failed"), "simulation: {}", e),
            Err(e) => check_known(&run, "the simulation", &e)?,
        }
    }

    #[test]
    fn slider_spans(
        scen in 0usize..Scenario::ALL.len(),
        us in proptest::collection::vec(0.0f64..=1.0, K::ALL.len()),
        choices in proptest::collection::vec(0usize..4, FIDELITY.len()),
    ) {
        let mut run = Run::new(Scenario::ALL[scen]);
        short(&mut run);
        let defaults = run.params.clone();
        for ((p, k), u) in catalogue().iter().zip(K::ALL).zip(&us) {
            if matches!(k, K::InputStepTime | K::SolverRtol | K::SolverAtol) {
                continue; // the step stays inside the short horizon; the tolerances at their defaults
            }
            let (lo, hi) = p.explore_range(defaults.get(*k));
            let v = match p.scale {
                Scale::Log if lo > 0.0 => (lo.ln() + u * (hi.ln() - lo.ln())).exp(),
                _ => lo + u * (hi - lo),
            };
            run.params.set(*k, v.clamp(lo, hi)).map_err(|e| TestCaseError::fail(format!("slider value refused: {e}")))?;
        }
        choose(&mut run, &choices);
        match run.simulate() {
            Ok(res) => {
                prop_assert!(conflict(&run).is_none());
                match analyse_result(&run, &res, OPTS) {
                    Ok(a) => check_result(&run, &res, &a)?,
                    Err(e) => check_known(&run, "the analysis", &e)?,
                }
            }
            Err(e) if e.is_invalid() && conflict(&run).is_some() => check_refusal(&run, &e)?,
            Err(e) => check_known(&run, "the simulation", &e)?,
        }
    }
}

/// The bugs this file found, reduced to one run each (fixed in d859da3): they stay as tests.
mod found {
    use super::*;

    fn run(scenario: Scenario, settings: &[(&str, &str)]) -> Run {
        let mut run = Run::new(scenario);
        for (k, v) in settings {
            run.set(k, v).unwrap();
        }
        run
    }

    #[test]
    fn a_horizon_that_is_a_rounded_multiple_of_the_step_simulates() {
        for scenario in [Scenario::MotorNonlinearInductor, Scenario::RobotNonlinearSpring] {
            let r = run(scenario, &[("t-end", "0.3"), ("dt", "0.1")]);
            let res = r.simulate().unwrap_or_else(|e| panic!("{}: {e}", scenario.name()));
            assert_eq!(res.times.len(), 4);
        }
    }

    #[test]
    fn a_slow_electrical_time_constant_is_analysed() {
        // τe = L/R = 3.39 mH / 10 µΩ = 339 s: the experiment runs 40·τ = 13 560 s > 10 000 s
        let r = run(Scenario::RobotCurrentStep, &[("motor.resistance", "1e-5"), ("t-end", "0.5")]);
        let res = r.simulate().unwrap();
        if let Err(e) = analyse_result(&r, &res, OPTS) {
            panic!("motor.resistance = 1e-5 (allowed: > 0 Ω): the analysis says {e}");
        }
    }

    #[test]
    fn the_smallest_allowed_motor_constants_give_a_finite_analysis() {
        // k_τ = 1e-160 made J·R_I/k_τ² infinite; such values are refused now, the smallest
        // allowed ones analyse to finite numbers
        for key in ["motor.torque_constant", "motor.armature_resistance", "motor.resistance"] {
            let p = catalogue().iter().find(|p| p.key == key).unwrap();
            let mut r = run(Scenario::MotorLockedRotor, &[]);
            let refused = r.set(key, "1e-160").unwrap_err().to_string();
            assert!(refused.contains(key), "{refused}");
            r.set(key, &format!("{:e}", p.min * (1.0 + 1e-9))).unwrap();
            let a = analyse_result(&r, &r.simulate().unwrap(), OPTS).unwrap();
            assert_eq!(finite::non_finite(&a), Vec::<String>::new(), "{key} = {}", p.min);
        }
    }

    #[test]
    fn the_automatic_method_copes_with_a_saturating_inductor() {
        let settings = [
            ("fidelity.source", "controller"),
            ("fidelity.inductance", "nonlinear"),
            ("inductor.k2", "108"),
            ("input.current", "-19.65"),
            ("belt.small_disc_friction", "0.0133"),
        ];
        let res = run(Scenario::RobotCurrentStep, &settings).simulate();
        assert!(res.is_ok(), "{}", res.unwrap_err());
    }
}

/// Finds the non-finite numbers of a serializable value (see the module).
#[path = "support/finite.rs"]
mod finite;
