//! The exported FMI 2.0 functions called as an importer calls them (through the rlib, the same
//! code as the .so): Co-Simulation and Model Exchange against closed forms of the lab's motor,
//! parameter changes, and the failures (wrong GUID, missing resource, out-of-range values,
//! unsupported functions) that must come back as a logged fmi2Error, never a crash.

use measbot_fmu::config::{CONFIG_FILE, MODEL_FILE};
use measbot_fmu::ffi::*;
use measbot_fmu::model::Role;
use measbot_fmu::{Model, Source};
use measbot_sim::params::{ParamKey, Parameters};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::Mutex;

const OK: c_int = 0;
const ERROR: c_int = 3;

/// A non-variadic logger with the five fixed arguments and the one `%s` argument the FMU passes.
extern "C" fn log_to_vec(env: Environment, _name: FmiString, status: c_int, _cat: FmiString, fmt: FmiString, arg: *const c_char) {
    // SAFETY: the FMU passes fmt = "%s" and one NUL-terminated string; env is the test's Mutex.
    unsafe {
        assert_eq!(CStr::from_ptr(fmt).to_str().unwrap(), "%s");
        let msgs = &*(env as *const Mutex<Vec<(c_int, String)>>);
        msgs.lock()
            .unwrap()
            .push((status, CStr::from_ptr(arg).to_string_lossy().into_owned()));
    }
}

struct Importer {
    dir: std::path::PathBuf,
    guid: CString,
    uri: CString,
    log: Box<Mutex<Vec<(c_int, String)>>>,
    model: Model,
}

impl Importer {
    fn new(tag: &str, source: &Source) -> Importer {
        let dir = std::env::temp_dir().join(format!("measbot-fmu-test-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(CONFIG_FILE), source.config_json()).unwrap();
        if let Some(t) = &source.modelica {
            std::fs::write(dir.join(MODEL_FILE), t).unwrap();
        }
        Importer {
            uri: CString::new(format!("file://{}", dir.display())).unwrap(),
            dir,
            guid: CString::new(source.guid()).unwrap(),
            log: Box::new(Mutex::new(Vec::new())),
            model: Model::build(source).unwrap_or_else(|e| panic!("{e}")),
        }
    }

    fn instantiate(&self, kind: c_int, guid: &CString) -> Component {
        // SAFETY: the logger is ABI-compatible with fmi2CallbackLogger for the FMU's one "%s"
        // argument (x86-64 System V passes both alike).
        let logger: CallbackLogger = unsafe { std::mem::transmute(log_to_vec as extern "C" fn(_, _, _, _, _, _)) };
        let cb = CallbackFunctions {
            logger: Some(logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*self.log as *const _ as *mut c_void,
        };
        let name = CString::new("test").unwrap();
        // SAFETY: valid strings and callbacks for the call.
        unsafe { fmi2Instantiate(name.as_ptr(), kind, guid.as_ptr(), self.uri.as_ptr(), &cb, 0, 0) }
    }

    fn vr(&self, name: &str) -> u32 {
        self.model
            .variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .vr
    }

    fn messages(&self) -> String {
        self.log
            .lock()
            .unwrap()
            .iter()
            .map(|(_, m)| m.clone())
            .collect::<Vec<_>>()
            .join("\n")
    }
}

impl Drop for Importer {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.dir).ok();
    }
}

fn get(c: Component, vr: u32) -> f64 {
    let mut v = f64::NAN;
    // SAFETY: one value reference, one value.
    assert_eq!(unsafe { fmi2GetReal(c, &vr, 1, &mut v) }, OK);
    v
}

fn init(c: Component) {
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
    }
}

/// Locked rotor (Task 1): di/dt = (U − R·i)/L, so after the step at t_s
/// i(t) = U/R·(1 − e^(−(t − t_s)·R/L)), zero before it.
fn locked_rotor_current(p: &Parameters, t: f64, r: f64) -> f64 {
    let (u, l, ts) = (
        p.get(ParamKey::InputVoltage),
        p.get(ParamKey::MotorInductance),
        p.get(ParamKey::InputStepTime),
    );
    if t < ts {
        0.0
    } else {
        u / r * (1.0 - (-(t - ts) * r / l).exp())
    }
}

#[test]
fn co_simulation_follows_the_closed_form_of_the_locked_rotor_and_a_tuned_resistance() {
    let source = Source::scenario("motor-locked-rotor", &[]);
    let imp = Importer::new("cs", &source);
    let c = imp.instantiate(1, &imp.guid);
    assert!(!c.is_null(), "{}", imp.messages());
    init(c);
    let p = measbot_sim::scenario::Scenario::MotorLockedRotor.parameters();
    let r = p.get(ParamKey::MotorResistance);
    let current = imp.vr("motor.current");
    // communication steps of 0.7 ms: the step at 10 ms falls inside one and is split there
    let h = 7e-4;
    let mut t = 0.0;
    let mut worst: f64 = 0.0;
    for _ in 0..40 {
        // SAFETY: a live instance.
        assert_eq!(unsafe { fmi2DoStep(c, t, h, 1) }, OK, "{}", imp.messages());
        t += h;
        worst = worst.max((get(c, current) - locked_rotor_current(&p, t, r)).abs());
    }
    let peak = p.get(ParamKey::InputVoltage) / r;
    assert!(worst <= 1e-10 * peak, "max error {worst} A of {peak} A");
    // fmi2GetRealStatus(fmi2LastSuccessfulTime)
    let mut last = 0.0;
    // SAFETY: a live instance, one value.
    assert_eq!(unsafe { fmi2GetRealStatus(c, 2, &mut last) }, OK);
    assert!((last - t).abs() < 1e-15);

    // a tunable parameter between steps: R = 2 Ω, then the current settles at U/R
    let r2 = 2.0;
    let vr_r = imp.vr("motor.resistance");
    // SAFETY: one value reference, one value.
    assert_eq!(unsafe { fmi2SetReal(c, &vr_r, 1, &r2) }, OK, "{}", imp.messages());
    assert_eq!(get(c, vr_r), r2);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi2DoStep(c, t, 0.2, 1) }, OK, "{}", imp.messages());
    let u = p.get(ParamKey::InputVoltage);
    assert!(
        (get(c, current) - u / r2).abs() < 1e-9 * u / r2,
        "{} vs {}",
        get(c, current),
        u / r2
    );
    // SAFETY: the instance is freed once.
    unsafe {
        assert_eq!(fmi2Terminate(c), OK);
        fmi2FreeInstance(c);
    }
}

#[test]
fn model_exchange_latches_the_input_at_the_step_event() {
    let source = Source::scenario("motor-locked-rotor", &[]);
    let imp = Importer::new("me", &source);
    let c = imp.instantiate(0, &imp.guid);
    assert!(!c.is_null(), "{}", imp.messages());
    init(c);
    let p = measbot_sim::scenario::Scenario::MotorLockedRotor.parameters();
    let (u, l, ts) = (
        p.get(ParamKey::InputVoltage),
        p.get(ParamKey::MotorInductance),
        p.get(ParamKey::InputStepTime),
    );
    let n = imp.model.system().n();
    assert_eq!(n, 1, "the locked rotor has one state, the current");
    let mut info = EventInfo {
        new_discrete_states_needed: 1,
        terminate_simulation: 1,
        nominals_of_continuous_states_changed: 1,
        values_of_continuous_states_changed: 1,
        next_event_time_defined: 0,
        next_event_time: 0.0,
    };
    let mut dx = [f64::NAN];
    let mut z = [f64::NAN];
    // SAFETY: a live instance; arrays of the model's sizes.
    unsafe {
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(info.next_event_time_defined, 1);
        assert_eq!(info.next_event_time, ts);
        assert_eq!(info.new_discrete_states_needed, 0);
        assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
        // just before the step: no voltage yet, di/dt = 0; the indicator t − t_s < 0
        assert_eq!(fmi2SetTime(c, ts - 1e-6), OK);
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 1), OK);
        assert_eq!(dx[0], 0.0);
        assert_eq!(fmi2GetEventIndicators(c, z.as_mut_ptr(), 1), OK);
        assert!((z[0] + 1e-6).abs() < 1e-15);
        // at the step, still in continuous time: the input stays latched until the event
        assert_eq!(fmi2SetTime(c, ts), OK);
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 1), OK);
        assert_eq!(dx[0], 0.0);
        let (mut enter, mut stop) = (1, 1);
        assert_eq!(fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut stop), OK);
        assert_eq!((enter, stop), (0, 0));
        assert_eq!(fmi2EnterEventMode(c), OK);
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(info.next_event_time_defined, 0, "no step after the one at {ts} s");
        assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
        // after the event: di/dt = (U − R·i)/L at i = 0 is U/L
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 1), OK);
        assert!((dx[0] - u / l).abs() < 1e-12 * u / l, "{} vs {}", dx[0], u / l);
        // at i = U/(2R): di/dt = U/(2L)
        let r = p.get(ParamKey::MotorResistance);
        let x = [u / (2.0 * r)];
        assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), 1), OK);
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 1), OK);
        assert!((dx[0] - u / (2.0 * l)).abs() < 1e-12 * u / l);
        let mut back = [0.0];
        assert_eq!(fmi2GetContinuousStates(c, back.as_mut_ptr(), 1), OK);
        assert_eq!(back, x);
        let mut nominal = [0.0];
        assert_eq!(fmi2GetNominalsOfContinuousStates(c, nominal.as_mut_ptr(), 1), OK);
        assert!(nominal[0] > 0.0 && nominal[0] <= 1.0);
        // the derivative variable reads the same through fmi2GetReal
        let der = imp.model.variables().iter().find(|v| v.role == Role::Derivative(0)).unwrap().vr;
        assert!((get(c, der) - u / (2.0 * l)).abs() < 1e-12 * u / l);
        // Co-Simulation's function on a Model Exchange instance: an error, logged
        assert_eq!(fmi2DoStep(c, ts, 1e-3, 1), ERROR);
        assert!(imp.messages().contains("ModelExchange instance"), "{}", imp.messages());
        fmi2FreeInstance(c);
    }
}

#[test]
fn instantiation_refuses_a_wrong_guid_a_missing_resource_and_an_out_of_range_setting() {
    let source = Source::scenario("robot-current-step", &[]);
    let imp = Importer::new("guid", &source);
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    assert!(imp.instantiate(1, &wrong).is_null());
    assert!(imp.messages().contains("does not match"), "{}", imp.messages());

    std::fs::remove_file(imp.dir.join(CONFIG_FILE)).unwrap();
    assert!(imp.instantiate(1, &imp.guid).is_null());
    assert!(imp.messages().contains("measbot-fmu.json: cannot read"), "{}", imp.messages());

    // a configuration whose --set is out of range (written by hand: the exporter refuses it)
    let bad = Source::scenario("robot-current-step", &[("arm.mass".into(), "-1".into())]);
    std::fs::write(imp.dir.join(CONFIG_FILE), bad.config_json()).unwrap();
    let guid = CString::new(bad.guid()).unwrap();
    assert!(imp.instantiate(0, &guid).is_null());
    let m = imp.messages();
    assert!(m.contains("arm.mass") && m.contains("out of range"), "{m}");
    // an unknown fmuType
    std::fs::write(imp.dir.join(CONFIG_FILE), source.config_json()).unwrap();
    assert!(imp.instantiate(7, &imp.guid).is_null());
    assert!(imp.messages().contains("unknown fmuType 7"));
    assert!(imp.log.lock().unwrap().iter().all(|(s, _)| *s == ERROR));
}

#[test]
fn out_of_range_values_and_unsupported_functions_are_logged_errors() {
    let source = Source::scenario("robot-current-step", &[]);
    let imp = Importer::new("errors", &source);
    let c = imp.instantiate(1, &imp.guid);
    assert!(!c.is_null(), "{}", imp.messages());
    let mass = imp.vr("arm.mass");
    let before = get(c, mass);
    // SAFETY: a live instance; arrays of the given lengths (or null where the FMU must refuse).
    unsafe {
        assert_eq!(fmi2SetReal(c, &mass, 1, &-1.0), ERROR);
        assert!(
            imp.messages().contains("arm.mass") && imp.messages().contains("out of range"),
            "{}",
            imp.messages()
        );
        assert_eq!(get(c, mass), before, "a refused value changes nothing");
        assert_eq!(fmi2SetReal(c, &mass, 1, &f64::NAN), ERROR);
        let pos = imp.vr("arm.position");
        assert_eq!(fmi2SetReal(c, &pos, 1, &1.0), ERROR);
        assert!(imp.messages().contains("not a parameter"));
        let nowhere = 10_000;
        let mut v = 0.0;
        assert_eq!(fmi2GetReal(c, &nowhere, 1, &mut v), ERROR);
        assert_eq!(fmi2GetReal(c, &mass, 1, std::ptr::null_mut()), ERROR);
        let mut state: FmuState = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), ERROR);
        assert_eq!(fmi2SetFMUstate(c, state), ERROR);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), ERROR);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), ERROR);
        let mut d = 0.0;
        assert_eq!(fmi2GetDirectionalDerivative(c, &mass, 1, &mass, 1, &1.0, &mut d), ERROR);
        assert_eq!(fmi2GetRealOutputDerivatives(c, &mass, 1, &1, &mut d), ERROR);
        assert_eq!(fmi2SetRealInputDerivatives(c, &mass, 1, &1, &1.0), ERROR);
        assert_eq!(fmi2CancelStep(c), ERROR);
        assert!(imp.messages().contains("canGetAndSetFMUstate = false"));
        // no Integer, Boolean or String variables: none asked is fine, one is an error
        let mut i = 0;
        assert_eq!(fmi2GetInteger(c, &mass, 0, &mut i), OK);
        assert_eq!(fmi2GetInteger(c, &mass, 1, &mut i), ERROR);
        // a step before initialisation
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), ERROR);
        assert!(imp.messages().contains("Instantiated mode"), "{}", imp.messages());
        // null instance
        assert_eq!(fmi2Reset(std::ptr::null_mut()), ERROR);
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
        assert_eq!(CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(), "default");
        fmi2FreeInstance(c);
    }
}

#[test]
fn a_modelica_model_runs_through_the_same_functions() {
    let text = include_str!("../../measbot-sim/src/modelica/testdata/omedit_motor_step.mo");
    let source = Source::model("omedit_motor_step.mo", text, None, &[]);
    let imp = Importer::new("mo", &source);
    let c = imp.instantiate(1, &imp.guid);
    assert!(!c.is_null(), "{}", imp.messages());
    // R = 1.63 Ω, L = 4.6 mH, k = 0.0533, J = 2.5e-5, 10 V at 0.1 s: a tuned R changes the
    // final speed ω∞ = U/k (no friction: the current settles at 0, the EMF balances U)
    let r_vr = imp.vr("resistor.R");
    assert_eq!(get(c, r_vr), 1.63);
    // SAFETY: one value reference, one value.
    assert_eq!(unsafe { fmi2SetReal(c, &r_vr, 1, &2.5) }, OK, "{}", imp.messages());
    init(c);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 5.0, 1) }, OK, "{}", imp.messages());
    let w = get(c, imp.vr("inertia.w"));
    assert!((w - 10.0 / 0.0533).abs() < 1e-6 * w, "ω = {w} rad/s");
    // SAFETY: freed once.
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn resource_uris_decode_to_paths() {
    assert_eq!(
        uri_to_path("file:///tmp/a%20b/resources").unwrap(),
        std::path::PathBuf::from("/tmp/a b/resources")
    );
    assert_eq!(uri_to_path("file:/tmp/x").unwrap(), std::path::PathBuf::from("/tmp/x"));
    assert_eq!(uri_to_path("file://localhost/tmp/x").unwrap(), std::path::PathBuf::from("/tmp/x"));
    assert!(uri_to_path("http://example/x").unwrap_err().contains("not a file: URI"));
}
