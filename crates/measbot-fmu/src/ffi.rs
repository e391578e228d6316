//! The FMI 2.0 C interface (`fmi2Functions.h`): every function of Model Exchange and
//! Co-Simulation, exported under its standard name. Each one checks its pointers, turns them
//! into slices and strings, and calls [`Instance`] inside `catch_unwind`, so that no panic
//! crosses into the importer: an internal error is logged and returned as `fmi2Fatal`.
//!
//! # Safety
//!
//! The importer (an FMI 2.0 master) keeps the contract of the standard: `c` is a pointer that
//! `fmi2Instantiate` returned and `fmi2FreeInstance` has not freed, used by one thread at a
//! time; every array has the length passed with it; strings are NUL-terminated. Null pointers
//! are checked and refused.

#![allow(non_snake_case)]
// the contract of every exported function is the module's `# Safety` section
#![allow(clippy::missing_safety_doc)]

use crate::instance::{Instance, Kind, Logger, Status};
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// fmi2Component.
pub type Component = *mut c_void;
/// fmi2ComponentEnvironment.
pub type Environment = *mut c_void;
/// fmi2String.
pub type FmiString = *const c_char;
/// fmi2Boolean.
pub type FmiBoolean = c_int;
/// fmi2ValueReference.
pub type ValueReference = c_uint;
/// fmi2FMUstate.
pub type FmuState = *mut c_void;

/// fmi2CallbackLogger.
pub type CallbackLogger = unsafe extern "C" fn(Environment, FmiString, c_int, FmiString, FmiString, ...);

/// fmi2CallbackFunctions.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    /// logger.
    pub logger: Option<CallbackLogger>,
    /// allocateMemory (not used: canNotUseMemoryManagementFunctions).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// freeMemory (not used).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// stepFinished (not used: no asynchronous steps).
    pub step_finished: Option<unsafe extern "C" fn(Environment, c_int)>,
    /// componentEnvironment, passed back to the logger.
    pub component_environment: Environment,
}

/// fmi2EventInfo.
#[repr(C)]
pub struct EventInfo {
    /// newDiscreteStatesNeeded.
    pub new_discrete_states_needed: FmiBoolean,
    /// terminateSimulation.
    pub terminate_simulation: FmiBoolean,
    /// nominalsOfContinuousStatesChanged.
    pub nominals_of_continuous_states_changed: FmiBoolean,
    /// valuesOfContinuousStatesChanged.
    pub values_of_continuous_states_changed: FmiBoolean,
    /// nextEventTimeDefined.
    pub next_event_time_defined: FmiBoolean,
    /// nextEventTime.
    pub next_event_time: f64,
}

const OK: c_int = Status::Ok as c_int;
const DISCARD: c_int = Status::Discard as c_int;
const ERROR: c_int = Status::Error as c_int;
const FATAL: c_int = Status::Fatal as c_int;

/// A logger that forwards to the importer's callback (message passed through `%s`, so that a
/// `%` in it is never read as a format).
fn callback_logger(functions: CallbackFunctions, instance_name: &str) -> Logger {
    let name = CString::new(instance_name.replace('\0', " ")).unwrap_or_default();
    Box::new(move |status, category, message| {
        let Some(log) = functions.logger else { return };
        let cat = CString::new(category.replace('\0', " ")).unwrap_or_default();
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the importer's logger takes these five arguments and a variadic list that
        // its format "%s" reads one NUL-terminated string from; all strings live until it returns.
        unsafe {
            log(
                functions.component_environment,
                name.as_ptr(),
                status as c_int,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            )
        }
    })
}

/// A C string as &str (None for null or invalid UTF-8).
///
/// # Safety
/// `s` is null or a NUL-terminated string alive for the call.
unsafe fn text<'a>(s: FmiString) -> Option<&'a str> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-null, NUL-terminated by the caller's contract.
        unsafe { CStr::from_ptr(s) }.to_str().ok()
    }
}

/// A slice from a pointer and a length (empty for n = 0, None for null with n > 0).
///
/// # Safety
/// `p` points to `n` values alive for the call (or n = 0).
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-null, n elements by the caller's contract.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// A mutable slice from a pointer and a length.
///
/// # Safety
/// `p` points to `n` writable values alive for the call (or n = 0).
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-null, n writable elements, not aliased during the call (caller's contract).
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// Runs `f` on the instance `c`, catching any panic (logged, `fmi2Fatal`).
///
/// # Safety
/// `c` is null or a live instance from [`fmi2Instantiate`], used by this thread only.
unsafe fn with(c: Component, f: impl FnOnce(&mut Instance) -> c_int) -> c_int {
    if c.is_null() {
        return ERROR;
    }
    let ptr = c as *mut Instance;
    // SAFETY: a live instance (contract); the exclusive borrow ends with `f`.
    let result = catch_unwind(AssertUnwindSafe(|| f(unsafe { &mut *ptr })));
    match result {
        Ok(status) => status,
        Err(_) => {
            // SAFETY: as above; the panic left the instance's memory valid (it is only logged from).
            let inst = unsafe { &*ptr };
            inst.fail(
                "measbot FMU",
                "internal error (a panic in measbot's core); the instance cannot continue",
            );
            FATAL
        }
    }
}

/// The file-system path of a `file:` URI (`file:///a/b`, `file:/a/b`, `file://localhost/a/b`),
/// percent-decoded.
pub fn uri_to_path(uri: &str) -> Result<std::path::PathBuf, String> {
    let rest = uri
        .strip_prefix("file://localhost")
        .or_else(|| uri.strip_prefix("file://"))
        .or_else(|| uri.strip_prefix("file:"))
        .ok_or(format!("resource location '{uri}' is not a file: URI"))?;
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut k = 0;
    while k < bytes.len() {
        if bytes[k] == b'%' && k + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[k + 1..k + 3])
                .ok()
                .and_then(|h| u8::from_str_radix(h, 16).ok());
            if let Some(b) = hex {
                out.push(b);
                k += 3;
                continue;
            }
        }
        out.push(bytes[k]);
        k += 1;
    }
    let path = String::from_utf8(out).map_err(|_| format!("resource location '{uri}' is not UTF-8 after decoding"))?;
    Ok(std::path::PathBuf::from(path))
}

// ---- common functions ----

/// fmi2GetTypesPlatform.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> FmiString {
    c"default".as_ptr()
}

/// fmi2GetVersion.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> FmiString {
    c"2.0".as_ptr()
}

/// fmi2SetDebugLogging (categories are accepted; logging is on or off as a whole).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(c: Component, on: FmiBoolean, _n: usize, _categories: *const FmiString) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |i| i.set_debug_logging(on != 0) as c_int) }
}

/// fmi2Instantiate: reads `resources/`, checks the GUID, builds the model; null with a logged
/// message on any failure.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: FmiBoolean,
    logging_on: FmiBoolean,
) -> Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null, a valid fmi2CallbackFunctions (contract); copied, so the importer's
    // struct need not outlive the call.
    let cb = unsafe { *functions };
    // SAFETY: null or NUL-terminated strings (contract).
    let (name, guid, location) = unsafe { (text(instance_name), text(guid), text(resource_location)) };
    let name = name.unwrap_or("measbot").to_string();
    let logger = callback_logger(cb, &name);
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<Instance, String> {
        let kind = match fmu_type {
            0 => Kind::ModelExchange,
            1 => Kind::CoSimulation,
            t => return Err(format!("unknown fmuType {t} (0: Model Exchange, 1: Co-Simulation)")),
        };
        let guid = guid.ok_or("no GUID given")?;
        let location = location.ok_or("no resource location given (the FMU's resources/ hold its configuration)")?;
        let dir = uri_to_path(location)?;
        Instance::instantiate(&name, kind, guid, &dir, logging_on != 0, callback_logger(cb, &name))
    }));
    match result {
        Ok(Ok(inst)) => Box::into_raw(Box::new(inst)) as Component,
        Ok(Err(msg)) => {
            logger(Status::Error, "logStatusError", &format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        }
        Err(_) => {
            logger(
                Status::Fatal,
                "logStatusError",
                "fmi2Instantiate: internal error (a panic in measbot's core)",
            );
            std::ptr::null_mut()
        }
    }
}

/// fmi2FreeInstance.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if !c.is_null() {
        // SAFETY: `c` came from Box::into_raw in fmi2Instantiate and is freed once (contract).
        let boxed = unsafe { Box::from_raw(c as *mut Instance) };
        catch_unwind(AssertUnwindSafe(move || drop(boxed))).ok();
    }
}

/// fmi2SetupExperiment.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Component,
    _tolerance_defined: FmiBoolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: FmiBoolean,
    stop_time: f64,
) -> c_int {
    // SAFETY: module contract.
    unsafe {
        with(c, |i| {
            i.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time)) as c_int
        })
    }
}

/// fmi2EnterInitializationMode.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |i| i.enter_initialization_mode() as c_int) }
}

/// fmi2ExitInitializationMode.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |i| i.exit_initialization_mode() as c_int) }
}

/// fmi2Terminate.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Component) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |i| i.terminate() as c_int) }
}

/// fmi2Reset.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Component) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |i| i.reset() as c_int) }
}

/// fmi2GetReal.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: Component, vr: *const ValueReference, nvr: usize, value: *mut f64) -> c_int {
    // SAFETY: module contract: vr and value hold nvr elements.
    unsafe {
        with(c, |i| match (slice(vr, nvr), slice_mut(value, nvr)) {
            (Some(v), Some(out)) => i.get_real(v, out) as c_int,
            _ => i.fail("fmi2GetReal", "null array") as c_int,
        })
    }
}

/// fmi2SetReal.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(c: Component, vr: *const ValueReference, nvr: usize, value: *const f64) -> c_int {
    // SAFETY: module contract: vr and value hold nvr elements.
    unsafe {
        with(c, |i| match (slice(vr, nvr), slice(value, nvr)) {
            (Some(v), Some(x)) => i.set_real(v, x) as c_int,
            _ => i.fail("fmi2SetReal", "null array") as c_int,
        })
    }
}

macro_rules! no_variables {
    ($name:ident, $value:ty) => {
        /// The FMU has no variables of this type: OK for none, fmi2Error otherwise.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Component, _vr: *const ValueReference, nvr: usize, _value: $value) -> c_int {
            // SAFETY: module contract.
            unsafe { with(c, |i| i.no_variables_of_type(stringify!($name), nvr) as c_int) }
        }
    };
}

no_variables!(fmi2GetInteger, *mut c_int);
no_variables!(fmi2GetBoolean, *mut FmiBoolean);
no_variables!(fmi2GetString, *mut FmiString);
no_variables!(fmi2SetInteger, *const c_int);
no_variables!(fmi2SetBoolean, *const FmiBoolean);
no_variables!(fmi2SetString, *const FmiString);

macro_rules! unsupported {
    ($name:ident, $why:literal, ($($arg:ident: $ty:ty),*)) => {
        /// Not supported (its capability flag is false in the modelDescription): fmi2Error.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Component, $($arg: $ty),*) -> c_int {
            $(let _ = $arg;)*
            // SAFETY: module contract.
            unsafe { with(c, |i| i.fail(stringify!($name), $why) as c_int) }
        }
    };
}

unsupported!(fmi2GetFMUstate, "not supported (canGetAndSetFMUstate = false)", (_s: *mut FmuState));
unsupported!(fmi2SetFMUstate, "not supported (canGetAndSetFMUstate = false)", (_s: FmuState));
unsupported!(fmi2FreeFMUstate, "not supported (canGetAndSetFMUstate = false)", (_s: *mut FmuState));
unsupported!(fmi2SerializedFMUstateSize, "not supported (canSerializeFMUstate = false)", (_s: FmuState, _size: *mut usize));
unsupported!(fmi2SerializeFMUstate, "not supported (canSerializeFMUstate = false)", (_s: FmuState, _b: *mut c_char, _size: usize));
unsupported!(fmi2DeSerializeFMUstate, "not supported (canSerializeFMUstate = false)", (_b: *const c_char, _size: usize, _s: *mut FmuState));
unsupported!(
    fmi2GetDirectionalDerivative,
    "not supported (providesDirectionalDerivative = false)",
    (_u: *const ValueReference, _nu: usize, _k: *const ValueReference, _nk: usize, _dk: *const f64, _du: *mut f64)
);
unsupported!(
    fmi2SetRealInputDerivatives,
    "not supported (canInterpolateInputs = false; the FMU has no inputs)",
    (_vr: *const ValueReference, _n: usize, _order: *const c_int, _v: *const f64)
);
unsupported!(
    fmi2GetRealOutputDerivatives,
    "not supported (maxOutputDerivativeOrder = 0)",
    (_vr: *const ValueReference, _n: usize, _order: *const c_int, _v: *mut f64)
);
unsupported!(
    fmi2CancelStep,
    "not supported (canRunAsynchronuously = false: fmi2DoStep never returns fmi2Pending)",
    ()
);

// ---- Model Exchange ----

/// fmi2EnterEventMode.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: Component) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |i| i.enter_event_mode() as c_int) }
}

/// fmi2NewDiscreteStates.
#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Component, info: *mut EventInfo) -> c_int {
    // SAFETY: module contract; `info` is null-checked and then a writable fmi2EventInfo.
    unsafe {
        with(c, |i| {
            if info.is_null() {
                return i.fail("fmi2NewDiscreteStates", "null fmi2EventInfo") as c_int;
            }
            match i.new_discrete_states() {
                Ok(e) => {
                    // SAFETY: non-null, writable (contract).
                    let out = &mut *info;
                    out.new_discrete_states_needed = 0;
                    out.terminate_simulation = 0;
                    out.nominals_of_continuous_states_changed = 0;
                    out.values_of_continuous_states_changed = 0;
                    out.next_event_time_defined = e.next_event_time.is_some() as FmiBoolean;
                    out.next_event_time = e.next_event_time.unwrap_or(0.0);
                    OK
                }
                Err(s) => s as c_int,
            }
        })
    }
}

/// fmi2EnterContinuousTimeMode.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Component) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |i| i.enter_continuous_time_mode() as c_int) }
}

/// fmi2CompletedIntegratorStep: never asks for an event (the steps are time events).
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: Component,
    _no_set_state_prior: FmiBoolean,
    enter_event_mode: *mut FmiBoolean,
    terminate_simulation: *mut FmiBoolean,
) -> c_int {
    // SAFETY: module contract; both pointers are null-checked before writing.
    unsafe {
        with(c, |_| {
            if !enter_event_mode.is_null() {
                *enter_event_mode = 0;
            }
            if !terminate_simulation.is_null() {
                *terminate_simulation = 0;
            }
            OK
        })
    }
}

/// fmi2SetTime.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: Component, time: f64) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |i| i.set_time(time) as c_int) }
}

/// fmi2SetContinuousStates.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: Component, x: *const f64, nx: usize) -> c_int {
    // SAFETY: module contract: x holds nx values.
    unsafe {
        with(c, |i| match slice(x, nx) {
            Some(x) => i.set_continuous_states(x) as c_int,
            None => i.fail("fmi2SetContinuousStates", "null array") as c_int,
        })
    }
}

macro_rules! get_array {
    ($name:ident, $method:ident) => {
        /// Fills the array of `n` values.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Component, out: *mut f64, n: usize) -> c_int {
            // SAFETY: module contract: out holds n writable values.
            unsafe {
                with(c, |i| match slice_mut(out, n) {
                    Some(o) => i.$method(o) as c_int,
                    None => i.fail(stringify!($name), "null array") as c_int,
                })
            }
        }
    };
}

get_array!(fmi2GetDerivatives, get_derivatives);
get_array!(fmi2GetEventIndicators, get_event_indicators);
get_array!(fmi2GetContinuousStates, get_continuous_states);
get_array!(fmi2GetNominalsOfContinuousStates, get_nominals);

// ---- Co-Simulation ----

/// fmi2DoStep.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(c: Component, t: f64, h: f64, _no_set_state_prior: FmiBoolean) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |i| i.do_step(t, h) as c_int) }
}

/// fmi2GetStatus: no asynchronous steps, so no status to ask for (fmi2Discard).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: Component, _kind: c_int, _value: *mut c_int) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |_| DISCARD) }
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime (2) is the FMU's time.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut f64) -> c_int {
    // SAFETY: module contract; `value` is null-checked before writing.
    unsafe {
        with(c, |i| {
            if kind == 2 && !value.is_null() {
                *value = i.last_successful_time();
                OK
            } else {
                DISCARD
            }
        })
    }
}

/// fmi2GetIntegerStatus: none (fmi2Discard).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Component, _kind: c_int, _value: *mut c_int) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |_| DISCARD) }
}

/// fmi2GetBooleanStatus: fmi2Terminated (3) is false (the FMU never ends a simulation itself).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Component, kind: c_int, value: *mut FmiBoolean) -> c_int {
    // SAFETY: module contract; `value` is null-checked before writing.
    unsafe {
        with(c, |_| {
            if kind == 3 && !value.is_null() {
                *value = 0;
                OK
            } else {
                DISCARD
            }
        })
    }
}

/// fmi2GetStringStatus: none (fmi2Discard).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: Component, _kind: c_int, _value: *mut FmiString) -> c_int {
    // SAFETY: module contract.
    unsafe { with(c, |_| DISCARD) }
}
