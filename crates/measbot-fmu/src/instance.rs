//! One FMU instance as a safe state machine: what every exported `fmi2…` function does, without
//! the C types ([`crate::ffi`] only converts pointers and calls these methods). Every failure is
//! an [`Status::Error`] with a message through the logger, never a panic.
//!
//! Model Exchange: the input u is latched at the last event (initialisation, or an event at a
//! step time t_k, announced as a time event and by the indicator z_k = t − t_k), so that the
//! integrator sees a smooth ẋ = f(x, u) between events. Co-Simulation: `do_step` advances by
//! measbot's own solver ([`Model::advance`]: exact ZOH when linear), split at the steps.

use crate::config::Source;
use crate::model::{Model, Role, Variable};

/// fmi2Status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(i32)]
pub enum Status {
    /// fmi2OK.
    Ok = 0,
    /// fmi2Warning.
    Warning = 1,
    /// fmi2Discard.
    Discard = 2,
    /// fmi2Error.
    Error = 3,
    /// fmi2Fatal.
    Fatal = 4,
    /// fmi2Pending.
    Pending = 5,
}

/// fmi2Type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// fmi2ModelExchange.
    ModelExchange,
    /// fmi2CoSimulation.
    CoSimulation,
}

/// The log categories of the FMU (modelDescription `LogCategories`).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusError", "every call that fails, with why"),
    ("logEvents", "events: the input steps"),
    ("logCalls", "instantiation, initialisation, parameter changes"),
];

/// Where messages go: (status, category, message). The FFI layer forwards them to the
/// importer's logger callback.
pub type Logger = Box<dyn Fn(Status, &str, &str)>;

/// The mode of the FMI 2.0 state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// After fmi2Instantiate (and fmi2Reset).
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    Initialization,
    /// Model Exchange: event mode.
    Event,
    /// Model Exchange: continuous-time mode.
    ContinuousTime,
    /// Co-Simulation: between steps.
    StepComplete,
    /// After fmi2Terminate.
    Terminated,
    /// After a failed computation (only reset, terminate and free are meaningful).
    Error,
}

/// The event information of fmi2NewDiscreteStates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventInfo {
    /// Whether the next input step time is known (it always is while one remains).
    pub next_event_time: Option<f64>,
}

/// One instance.
pub struct Instance {
    /// The instance name given at instantiation.
    pub name: String,
    /// The interface type it was instantiated as.
    pub kind: Kind,
    source: Source,
    /// The model with the configuration's own parameter values.
    base: Model,
    /// The model with the parameter values in force.
    model: Model,
    variables: Vec<Variable>,
    values: Vec<f64>,
    n_indicators: usize,
    /// Current time [s].
    time: f64,
    /// Current state.
    x: Vec<f64>,
    /// Model Exchange: the time at which the input was last latched.
    input_time: f64,
    start_time: f64,
    mode: Mode,
    logging: bool,
    logger: Logger,
}

impl Instance {
    /// fmi2Instantiate from a `resources/` directory: reads the configuration, checks the GUID
    /// and builds the model. The error says which of them failed.
    pub fn instantiate(
        name: &str,
        kind: Kind,
        guid: &str,
        resources: &std::path::Path,
        logging: bool,
        logger: Logger,
    ) -> Result<Instance, String> {
        let source = Source::read(resources)?;
        Self::from_source(name, kind, guid, source, logging, logger)
    }

    /// [`Self::instantiate`] of a configuration already read.
    pub fn from_source(name: &str, kind: Kind, guid: &str, source: Source, logging: bool, logger: Logger) -> Result<Instance, String> {
        let expected = source.guid();
        if guid != expected {
            return Err(format!(
                "GUID {guid} does not match the FMU's configuration (its GUID is {expected}): the modelDescription.xml and resources/ are from different exports"
            ));
        }
        let base = Model::build(&source)?;
        let variables = base.variables();
        let values = base.parameters.iter().map(|p| p.value).collect();
        let x = base.x0().to_vec();
        let inst = Instance {
            name: name.to_string(),
            kind,
            source,
            model: base.clone(),
            n_indicators: base.event_indicator_count(),
            base,
            variables,
            values,
            time: 0.0,
            x,
            input_time: 0.0,
            start_time: 0.0,
            mode: Mode::Instantiated,
            logging,
            logger,
        };
        inst.log_info("logCalls", &format!("instantiated {} ({:?})", inst.model.name, kind));
        Ok(inst)
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The current time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The model in force.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool) -> Status {
        self.logging = on;
        Status::Ok
    }

    fn log_info(&self, category: &str, message: &str) {
        if self.logging {
            (self.logger)(Status::Ok, category, message);
        }
    }

    /// Logs `message` as an error of `function` and returns [`Status::Error`].
    pub fn fail(&self, function: &str, message: &str) -> Status {
        (self.logger)(Status::Error, "logStatusError", &format!("{function}: {message}"));
        Status::Error
    }

    fn done(&mut self, function: &str, r: Result<(), String>) -> Status {
        match r {
            Ok(()) => Status::Ok,
            Err(m) => self.fail(function, &m),
        }
    }

    fn require(&self, function: &str, allowed: &[Mode]) -> Result<(), String> {
        if allowed.contains(&self.mode) {
            Ok(())
        } else {
            Err(format!("not allowed in {:?} mode", self.mode))
        }
        .map_err(|e: String| format!("{e} (called {function})"))
    }

    fn require_kind(&self, kind: Kind) -> Result<(), String> {
        if self.kind == kind {
            Ok(())
        } else {
            Err(format!("the instance is a {:?} instance", self.kind))
        }
    }

    /// The input u in force: latched at the last event (Model Exchange), or at the current
    /// time, right-continuous at a step (Co-Simulation, as `measbot-cli simulate` samples).
    fn input(&self) -> [f64; measbot_sim::solve::N_INPUTS] {
        let sys = self.model.system();
        match self.kind {
            Kind::ModelExchange => sys.input(self.input_time),
            Kind::CoSimulation => sys.input(self.time),
        }
    }

    /// fmi2SetupExperiment (the tolerance is measbot's own: `solver.rtol`).
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        let r = self.require("fmi2SetupExperiment", &[Mode::Instantiated]).and_then(|_| {
            if !start_time.is_finite() {
                return Err(format!("start time {start_time} is not finite"));
            }
            if let Some(stop) = stop_time {
                if !(stop.is_finite() && stop >= start_time) {
                    return Err(format!("stop time {stop} is before the start time {start_time}"));
                }
            }
            self.start_time = start_time;
            self.time = start_time;
            self.input_time = start_time;
            Ok(())
        });
        self.done("fmi2SetupExperiment", r)
    }

    /// fmi2EnterInitializationMode: x = x₀ of the parameters in force.
    pub fn enter_initialization_mode(&mut self) -> Status {
        let r = self.require("fmi2EnterInitializationMode", &[Mode::Instantiated]).map(|_| {
            self.mode = Mode::Initialization;
            self.time = self.start_time;
            self.input_time = self.start_time;
            self.x = self.model.x0().to_vec();
        });
        self.done("fmi2EnterInitializationMode", r)
    }

    /// fmi2ExitInitializationMode: to event mode (Model Exchange) or step mode (Co-Simulation).
    pub fn exit_initialization_mode(&mut self) -> Status {
        let r = self.require("fmi2ExitInitializationMode", &[Mode::Initialization]).map(|_| {
            self.mode = match self.kind {
                Kind::ModelExchange => Mode::Event,
                Kind::CoSimulation => Mode::StepComplete,
            };
            self.log_info("logCalls", &format!("initialised at t = {} s, x = {:?}", self.time, self.x));
        });
        self.done("fmi2ExitInitializationMode", r)
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Status {
        self.mode = Mode::Terminated;
        Status::Ok
    }

    /// fmi2Reset: back to the configuration's parameters, as after instantiation.
    pub fn reset(&mut self) -> Status {
        self.model = self.base.clone();
        self.values = self.base.parameters.iter().map(|p| p.value).collect();
        self.x = self.model.x0().to_vec();
        self.time = 0.0;
        self.start_time = 0.0;
        self.input_time = 0.0;
        self.mode = Mode::Instantiated;
        Status::Ok
    }

    fn variable(&self, vr: u32) -> Result<&Variable, String> {
        self.variables.get(vr as usize).ok_or(format!(
            "no variable has value reference {vr} (the FMU has {})",
            self.variables.len()
        ))
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        let r = self.get_real_inner(vrs, out);
        self.done("fmi2GetReal", r)
    }

    fn get_real_inner(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        let u = self.input();
        let sys = self.model.system();
        let mut dx: Option<Vec<f64>> = None;
        let mut ys: Option<Vec<f64>> = None;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match self.variable(*vr)?.role {
                Role::Parameter(k) => self.values[k],
                Role::State(k) => self.x[k],
                Role::Derivative(k) => {
                    let d = dx.get_or_insert_with(|| {
                        let mut d = vec![0.0; sys.n()];
                        sys.rhs(&self.x, &u, &mut d);
                        d
                    });
                    d[k]
                }
                Role::Output(k) => {
                    let y = ys.get_or_insert_with(|| {
                        let mut y = vec![0.0; self.model.outputs().len()];
                        self.model.output_values(&self.x, &u, &mut y);
                        y
                    });
                    y[k]
                }
            };
        }
        Ok(())
    }

    /// fmi2SetReal: parameters only (tunable: also between steps); an out-of-range value is
    /// refused with the parameter's allowed range and changes nothing.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let r = self.set_real_inner(vrs, values);
        self.done("fmi2SetReal", r)
    }

    fn set_real_inner(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        if matches!(self.mode, Mode::Terminated | Mode::Error) {
            return Err(format!("not allowed in {:?} mode", self.mode));
        }
        let mut new_values = self.values.clone();
        for (vr, v) in vrs.iter().zip(values) {
            let var = self.variable(*vr)?;
            match var.role {
                Role::Parameter(k) => new_values[k] = *v,
                _ => {
                    return Err(format!(
                        "{} is not a parameter: only parameters can be set (the states through fmi2SetContinuousStates)",
                        var.name
                    ))
                }
            }
        }
        let changes: Vec<(usize, f64)> = new_values
            .iter()
            .zip(&self.base.parameters)
            .enumerate()
            .filter(|(_, (v, p))| v.to_bits() != p.value.to_bits())
            .map(|(k, (v, _))| (k, *v))
            .collect();
        let model = Model::build_with(&self.source, &changes)?;
        let running = matches!(self.mode, Mode::Event | Mode::ContinuousTime | Mode::StepComplete);
        if model.variables().len() != self.variables.len() || model.system().n() != self.x.len() {
            return Err("the new values change the model's states; export an FMU with them instead".into());
        }
        if !running {
            self.x = model.x0().to_vec();
        }
        self.model = model;
        self.values = new_values;
        self.log_info("logCalls", &format!("parameters set: {vrs:?} = {values:?}"));
        Ok(())
    }

    /// fmi2GetInteger / Boolean / String and their setters: the FMU has no such variables.
    pub fn no_variables_of_type(&self, function: &str, count: usize) -> Status {
        if count == 0 {
            Status::Ok
        } else {
            self.fail(function, "the FMU has only Real variables")
        }
    }

    // ---- Model Exchange ----

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> Status {
        let r = self
            .require_kind(Kind::ModelExchange)
            .and_then(|_| self.require("fmi2EnterEventMode", &[Mode::ContinuousTime, Mode::Event]))
            .map(|_| self.mode = Mode::Event);
        self.done("fmi2EnterEventMode", r)
    }

    /// fmi2NewDiscreteStates: latches the input at the current time (the step taken) and
    /// announces the next step time.
    pub fn new_discrete_states(&mut self) -> Result<EventInfo, Status> {
        let r = self
            .require_kind(Kind::ModelExchange)
            .and_then(|_| self.require("fmi2NewDiscreteStates", &[Mode::Event]));
        if let Err(m) = r {
            return Err(self.fail("fmi2NewDiscreteStates", &m));
        }
        if self.input_time != self.time {
            self.log_info("logEvents", &format!("input latched at t = {} s", self.time));
        }
        self.input_time = self.time;
        let next_event_time = self.model.step_times().into_iter().find(|&t| t > self.time);
        Ok(EventInfo { next_event_time })
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> Status {
        let r = self
            .require_kind(Kind::ModelExchange)
            .and_then(|_| self.require("fmi2EnterContinuousTimeMode", &[Mode::Event]))
            .map(|_| self.mode = Mode::ContinuousTime);
        self.done("fmi2EnterContinuousTimeMode", r)
    }

    /// fmi2SetTime.
    pub fn set_time(&mut self, t: f64) -> Status {
        let r = self.require_kind(Kind::ModelExchange).and_then(|_| {
            if t.is_finite() {
                self.time = t;
                Ok(())
            } else {
                Err(format!("time {t} is not finite"))
            }
        });
        self.done("fmi2SetTime", r)
    }

    /// fmi2SetContinuousStates.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        let r = self.require_kind(Kind::ModelExchange).and_then(|_| {
            if x.len() != self.x.len() {
                return Err(format!("{} states given, the model has {}", x.len(), self.x.len()));
            }
            self.x.copy_from_slice(x);
            Ok(())
        });
        self.done("fmi2SetContinuousStates", r)
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        let r = self.check_len(out.len()).map(|_| out.copy_from_slice(&self.x));
        self.done("fmi2GetContinuousStates", r)
    }

    fn check_len(&self, n: usize) -> Result<(), String> {
        if n == self.x.len() {
            Ok(())
        } else {
            Err(format!("{n} values asked for, the model has {} states", self.x.len()))
        }
    }

    /// fmi2GetDerivatives: ẋ = f(x, u) with the latched input.
    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Status {
        let r = self.check_len(out.len()).map(|_| {
            let u = self.input();
            self.model.system().rhs(&self.x, &u, out);
        });
        let r = r.and_then(|_| {
            if out.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(format!(
                    "the derivatives are not finite at t = {} s{}",
                    self.time,
                    measbot_sim::solve::Dynamics::domain_error(self.model.system(), &self.x)
                        .map(|m| format!(": {m}"))
                        .unwrap_or_default()
                ))
            }
        });
        self.done("fmi2GetDerivatives", r)
    }

    /// fmi2GetEventIndicators: z_k = t − t_k for each step time of the configuration.
    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Status {
        if out.len() != self.n_indicators {
            return self.fail(
                "fmi2GetEventIndicators",
                &format!("{} indicators asked for, the FMU has {}", out.len(), self.n_indicators),
            );
        }
        let steps = self.model.step_times();
        for (k, z) in out.iter_mut().enumerate() {
            // a step time that a parameter change removed never crosses
            *z = steps.get(k).map_or(1.0, |t| self.time - t);
        }
        Status::Ok
    }

    /// fmi2GetNominalsOfContinuousStates: [`Model::state_nominal`] for every state.
    pub fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        let nominal = self.model.state_nominal();
        let r = self.check_len(out.len()).map(|_| out.fill(nominal));
        self.done("fmi2GetNominalsOfContinuousStates", r)
    }

    // ---- Co-Simulation ----

    /// fmi2DoStep: x(t + h) by measbot's solver.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let r = self
            .require_kind(Kind::CoSimulation)
            .and_then(|_| self.require("fmi2DoStep", &[Mode::StepComplete]))
            .and_then(|_| {
                if !(h.is_finite() && h > 0.0) {
                    return Err(format!("communication step size {h} must be > 0"));
                }
                if (t - self.time).abs() > 1e-9 * self.time.abs().max(1.0) {
                    return Err(format!("current communication point {t} s is not the FMU's time {} s", self.time));
                }
                if self.x.is_empty() {
                    return Ok(Vec::new());
                }
                self.model.advance(&self.x, self.time, h)
            });
        match r {
            Ok(x) => {
                self.x = x;
                self.time = t + h;
                Status::Ok
            }
            Err(m) => {
                if self.mode == Mode::StepComplete {
                    self.mode = Mode::Error;
                }
                self.fail("fmi2DoStep", &m)
            }
        }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> f64 {
        self.time
    }
}
