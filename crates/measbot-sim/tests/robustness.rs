//! Property test over the parameter space: every run returns results or a typed error,
//! never a panic, and no NaN reaches the output.

use measbot_sim::analysis::{analyse_result, AnalysisOptions};
use measbot_sim::params::{catalogue, Group, ParamKey as K};
use measbot_sim::scenario::{Run, Scenario};
use proptest::prelude::*;

const FIDELITY: &[(&str, &[&str])] = &[
    ("fidelity.source", &["voltage", "current", "controller"]),
    ("fidelity.inductance", &["none", "linear", "two-in-series", "nonlinear"]),
    ("fidelity.belt", &["elastic", "rigid"]),
    ("fidelity.arm_coupling", &["elastic", "rigid"]),
    ("fidelity.spring_law", &["linear", "nonlinear"]),
    ("fidelity.start", &["rest", "equilibrium"]),
];

fn model_keys() -> Vec<K> {
    catalogue()
        .iter()
        .zip(K::ALL)
        .filter(|(p, _)| matches!(p.group, Group::Motor | Group::Belt | Group::Screw | Group::Arm))
        .map(|(_, k)| *k)
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, .. ProptestConfig::default() })]
    #[test]
    fn every_run_returns_results_or_a_typed_error(
        scen in 0usize..Scenario::ALL.len(),
        factors in proptest::collection::vec(-3.0f64..3.0, 32),
        choices in proptest::collection::vec(0usize..4, FIDELITY.len()),
        current in -20.0f64..20.0,
    ) {
        let mut run = Run::new(Scenario::ALL[scen]);
        run.set("t-end", if run.scenario.is_motor() { "0.05" } else { "0.6" }).unwrap();
        run.set("input.step_time", if run.scenario.is_motor() { "0.01" } else { "0.1" }).unwrap();
        run.set("input.current", &current.to_string()).unwrap();
        for (k, f) in model_keys().iter().zip(&factors) {
            let v = run.params.get(*k);
            // scale by 10^f within the allowed range; refused values must leave the old one
            let proposed = if v == 0.0 { 10f64.powf(*f) } else { v * 10f64.powf(*f) };
            let before = run.params.get(*k);
            if run.params.set(*k, proposed).is_err() {
                prop_assert_eq!(run.params.get(*k), before);
            }
        }
        for ((key, opts), c) in FIDELITY.iter().zip(&choices) {
            run.set(key, opts[c % opts.len()]).unwrap();
        }
        match run.simulate() {
            Ok(res) => {
                for c in &res.channels {
                    prop_assert!(c.values.iter().all(|v| v.is_finite()), "{} has a non-finite sample", c.name);
                }
                if let Ok(a) = analyse_result(&run, &res, AnalysisOptions { sensitivity: false, solver_comparison: false, bode_points: 20 }) {
                    let json = serde_json::to_string(&a).unwrap();
                    prop_assert!(!json.contains("NaN"));
                    for m in &a.modes {
                        prop_assert!(m.frequency_hz.is_finite() && m.damping_ratio.is_finite());
                    }
                }
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
