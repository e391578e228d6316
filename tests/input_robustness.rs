//! Property tests over what a user can type or paste: link fragments (`--link`, the page
//! address), and `key=value` settings as the parameter panel and the scripting API pass them.
//! Whatever the text: no panic, every refusal names the key it refuses, and no NaN or infinity
//! reaches a plotted channel, the analysis or the JSON snapshot.

use measbot::link::{decode, encode};
use measbot::state::AppState;
use measbot_sim::params::catalogue;
use measbot_sim::scenario::{Run, Scenario};
use proptest::prelude::*;
use proptest::sample::select;

/// Values people type, paste or mistype, valid and not.
const VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "2.5",
    "7,5",
    "75 000",
    "75,000",
    "1e+5",
    "+3",
    "−2",
    "1e308",
    "-1e308",
    "1e-320",
    "1e999",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "infinity",
    "",
    " ",
    "%",
    "%41",
    "%zz",
    "€",
    "1€",
    "0x10",
    "1/3",
    "1.2.3",
    "rigid",
    "elastic",
    "linear",
    "none",
    "nonlinear",
    "two-in-series",
    "current",
    "voltage",
    "controller",
    "robot",
    "free-shaft",
    "locked-shaft",
    "equilibrium",
    "rest",
    "on",
    "off",
    "bdf",
    "tsit45",
    "exact",
    "auto",
    "esdirk34",
    "tr-bdf2",
    "&",
    "=",
    "#",
    "a=b",
];

/// A real key (parameter or option) or, one time in four, any text.
fn key() -> impl Strategy<Value = String> {
    let real: Vec<String> = catalogue()
        .iter()
        .map(|p| p.key.to_string())
        .chain(Run::setting_keys().into_iter().map(String::from))
        .collect();
    prop_oneof![3 => select(real), 1 => any::<String>()]
}

/// A typical value, or any text.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => select(VALUES).prop_map(str::to_string),
        1 => any::<String>(),
        1 => any::<f64>().prop_map(|v| v.to_string()),
        1 => (1usize..400).prop_map(|n| "9".repeat(n)),
    ]
}

/// Horizons that keep a case cheap: a recompute simulates and analyses.
fn shortened(scenario: Scenario) -> AppState {
    let mut s = AppState::new(scenario);
    let t_end = if scenario.is_motor() { "0.02" } else { "0.5" };
    s.set("t-end", t_end).unwrap();
    s.set("input.step_time", if scenario.is_motor() { "0.005" } else { "0.1" }).unwrap();
    s.notices.clear();
    s
}

/// What every state must satisfy: a result on screen, finite channels, a finite analysis and a
/// snapshot that is JSON with numbers where numbers belong.
fn check_state(s: &AppState) -> Result<(), TestCaseError> {
    let res = s.result.as_ref().ok_or_else(|| TestCaseError::fail("no result on screen"))?;
    for c in &res.channels {
        if let Some(k) = c.values.iter().position(|v| !v.is_finite()) {
            return Err(TestCaseError::fail(format!(
                "{} = {} at t = {} s",
                c.name, c.values[k], res.times[k]
            )));
        }
    }
    let a = s.analysis.as_ref().ok_or_else(|| TestCaseError::fail("no analysis on screen"))?;
    let bad = finite::non_finite(a);
    prop_assert!(bad.is_empty(), "non-finite numbers in the analysis: {:?}", bad);
    let snap: serde_json::Value =
        serde_json::from_str(&s.snapshot_json()).map_err(|e| TestCaseError::fail(format!("snapshot is not JSON: {e}")))?;
    for map in ["last", "params"] {
        let m = snap[map]
            .as_object()
            .ok_or_else(|| TestCaseError::fail(format!("snapshot has no {map}")))?;
        for (k, v) in m {
            prop_assert!(v.is_number(), "snapshot {}.{} = {}", map, k, v);
        }
    }
    for key in ["solve_ms", "simulate_ms"] {
        prop_assert!(snap[key].as_f64().is_some_and(f64::is_finite), "snapshot {} = {}", key, snap[key]);
    }
    prop_assert!(snap["fragment"].is_string());
    Ok(())
}

#[path = "../crates/measbot-sim/tests/support/seeded.rs"]
mod seeded;
use seeded::config;

proptest! {
    #![proptest_config(config(512))]

    #[test]
    fn decoding_any_text_never_panics_and_undoes_encoding(s in any::<String>(), t in "[%a-fA-F0-9€+&=#]{0,12}") {
        prop_assert_eq!(decode(&encode(&s)), s.clone());
        prop_assert_eq!(decode(&encode(&t)), t.clone());
        let _ = decode(&t);
        // text without `%` is left as it is, `+` included
        if !s.contains('%') {
            prop_assert_eq!(decode(&s), s.clone());
        }
    }
}

proptest! {
    #![proptest_config(config(160))]

    /// A link of any text, and links built from real and arbitrary parts.
    #[test]
    fn any_link_opens(
        raw in any::<String>(),
        parts in proptest::collection::vec((key(), value(), any::<bool>()), 0..5),
        scen in 0usize..Scenario::ALL.len(),
    ) {
        for fragment in [raw, {
            // the scenario first (a motor scenario simulates fast), then the parts, some encoded
            let mut f = format!("#scenario={}", Scenario::ALL[scen].name());
            for (k, v, enc) in &parts {
                let (k, v) = if *enc { (encode(k), encode(v)) } else { (k.clone(), v.clone()) };
                f.push_str(&format!("&{k}={v}"));
            }
            f
        }] {
            let s = AppState::from_fragment(&fragment);
            check_state(&s)?;
            prop_assert!(s.error.is_none(), "{}: {:?}", fragment, s.error);
            prop_assert!(s.notices.len() <= 1, "one message for the whole link: {:?}", s.notices);
            // every part a run refuses is named in that message
            let frag = fragment.trim_start_matches('#');
            let mut probe = Run::new(s.run.scenario);
            for p in frag.split('&').filter(|p| !p.is_empty()) {
                let (k, v) = p.split_once('=').map(|(k, v)| (decode(k), decode(v))).unwrap_or((decode(p), String::new()));
                if k == "scenario" {
                    continue;
                }
                if probe.set(&k, &v).is_err() {
                    prop_assert!(s.notices.first().is_some_and(|n| n.contains(k.as_str())),
                        "{:?}: the refused part {:?}={:?} is not named in {:?}", fragment, k, v, s.notices);
                }
            }
        }
    }

    /// Settings one after another on one state, as a session types them.
    #[test]
    fn any_setting_is_applied_or_refused_by_name(
        scen in 0usize..Scenario::ALL.len(),
        settings in proptest::collection::vec((key(), value()), 1..5),
    ) {
        let mut s = shortened(Scenario::ALL[scen]);
        for (k, v) in &settings {
            let before = s.run.clone();
            match s.set(k, v) {
                Ok(()) => prop_assert!(s.error.is_none(), "{}={}: accepted with {:?}", k, v, s.error),
                Err(msg) => {
                    prop_assert!(msg.contains(k.as_str()), "the refusal of {:?}={:?} does not name the key: {}", k, v, msg);
                    // refused: nothing changed; or valid settings the solver failed on: kept and shown
                    prop_assert!(s.run == before || s.error.is_some(), "{}={}: {}", k, v, msg);
                }
            }
            check_state(&s)?;
        }
    }
}

/// Finds the non-finite numbers of a serializable value (serde_json would write them as null).
#[path = "../crates/measbot-sim/tests/support/finite.rs"]
mod finite;

/// Issue 18 §3.4: one reader for every number field. What the Lab's check accepts, a Scenarios
/// setting accepts with the same value (a unit with an SI prefix, the decimal comma), and an
/// overflow is refused naming the key.
#[test]
fn every_tab_reads_a_typed_number_the_same_way() {
    use measbot_sim::params::{info_for, ParamKey};
    // (key, typed, SI value worked out by hand)
    for (key, typed, si) in [
        (ParamKey::MotorInductance, "3.39 mH", 3.39e-3),
        (ParamKey::MotorResistance, "1,5", 1.5),
        (ParamKey::MotorTorqueConstant, "0,056 Nm/A", 0.056),
        (ParamKey::MotorTorqueConstant, "0,056 N·m/A", 0.056),
        (ParamKey::InputStepTime, "100 ms", 0.1),
        (ParamKey::ArmSpringStiffness, "75 kN/m", 75e3),
        (ParamKey::ArmSpringStiffness, "75 000", 75e3),
    ] {
        let name = key.as_str();
        let unit = info_for(key).unit;
        let lab = measbot_sim::lab::check::read_value(name, typed, unit).unwrap_or_else(|e| panic!("Lab: {e}"));
        let mut s = shortened(Scenario::RobotCurrentStep);
        s.set(name, typed).unwrap_or_else(|e| panic!("Scenarios: {e}"));
        let set = s.run.params.get(key);
        assert!((lab - si).abs() <= 1e-15 * si, "{name} = {typed}: the Lab reads {lab}");
        assert_eq!(set, lab, "{name} = {typed}: Scenarios {set}, the Lab {lab}");
    }
    let mut s = shortened(Scenario::RobotCurrentStep);
    let before = s.run.clone();
    for typed in ["-1e400", "1e400 mH", "3.39 kg"] {
        let e = s.set("motor.inductance", typed).expect_err(typed);
        assert!(e.contains("motor.inductance"), "{typed}: {e}");
        assert!(s.run == before, "{typed}: nothing changed");
    }
    let e = s.set("motor.inductance", "3.39 kg").unwrap_err();
    assert!(e.contains("kg") && e.contains('H'), "the unit is named: {e}");
}
