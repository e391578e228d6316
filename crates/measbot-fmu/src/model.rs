//! The model behind an FMU, built through measbot's core exactly as `measbot-cli simulate`
//! builds it (a scenario's [`Run`], or an imported Modelica model), and its FMI variables with
//! their value references ([`Model::variables`], the one layout the modelDescription writer and
//! the binary share).

use crate::config::{Config, Source};
use measbot_sim::compose::System;
use measbot_sim::modelica::{import_with, Instrumented};
use measbot_sim::params::{fmt_num, info_for, ParamKey};
use measbot_sim::scenario::{Run, Scenario};
use measbot_sim::solve::{self, Dynamics, Method, Tolerances};

/// One tunable parameter of the FMU.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// FMI name: the catalogue key (`arm.mass`) or the flattened Modelica path (`motor.resistor.R`).
    pub name: String,
    /// SI unit (empty: none).
    pub unit: String,
    /// What it is.
    pub description: String,
    /// Value in force.
    pub value: f64,
    /// Smallest allowed value, when it is inclusive (the catalogue's range).
    pub min: Option<f64>,
    /// Largest allowed value.
    pub max: Option<f64>,
}

/// What the outputs are computed from.
#[derive(Clone, Debug)]
enum Body {
    /// A scenario's robot: the outputs are the system's probes (the plot channels).
    Scenario {
        run: Box<Run>,
        model: Box<measbot_sim::robot::Model>,
    },
    /// An imported Modelica model with probes for its variables.
    Modelica { ins: Box<Instrumented> },
}

/// A built model: the composed system, its initial state, parameters and outputs.
#[derive(Clone, Debug)]
pub struct Model {
    body: Body,
    /// The tunable parameters in value-reference order.
    pub parameters: Vec<Parameter>,
    /// The model's name (scenario name or class path).
    pub name: String,
    /// In words, for the modelDescription.
    pub description: String,
    /// Default horizon [s].
    pub t_end: f64,
    /// Default output interval [s].
    pub dt: f64,
}

/// The role of an FMI variable, with its index among its kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// parameters[k].
    Parameter(usize),
    /// State x_k.
    State(usize),
    /// ẋ_k.
    Derivative(usize),
    /// Output y_k.
    Output(usize),
}

/// One FMI ScalarVariable (all are Real).
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Value reference.
    pub vr: u32,
    /// Unique name.
    pub name: String,
    /// Unit (empty: none).
    pub unit: String,
    /// Description.
    pub description: String,
    /// What it is.
    pub role: Role,
}

impl Model {
    /// Builds the model of `source` with its own settings.
    pub fn build(source: &Source) -> Result<Model, String> {
        Self::build_with(source, &[])
    }

    /// Builds the model of `source` with some parameters changed: (parameter index, value).
    /// An out-of-range value is an error naming the parameter and its range.
    pub fn build_with(source: &Source, changes: &[(usize, f64)]) -> Result<Model, String> {
        match &source.config {
            Config::Scenario { scenario, sets } => {
                let sc = Scenario::parse(scenario).map_err(|e| e.to_string())?;
                if sc == Scenario::RobotDistanceMeasurement {
                    // its speed reference switches at the contact triggers (state events located
                    // by measbot's solver): the FMU's fixed model would be another run
                    return Err("robot-distance-measurement switches its speed reference when the contact sensor triggers (state events), which an FMU of the composed model cannot reproduce: export robot-speed-control for the robot with its speed loop".into());
                }
                let mut run = Run::new(sc);
                for (k, v) in sets {
                    run.set(k, v).map_err(|e| format!("--set {k}={v}: {e}"))?;
                }
                for &(k, v) in changes {
                    let key = *ParamKey::ALL.get(k).ok_or(format!("no parameter number {k}"))?;
                    run.params.set(key, v).map_err(|e| e.to_string())?;
                }
                let model = run.model().map_err(|e| e.to_string())?;
                let parameters = ParamKey::ALL
                    .iter()
                    .map(|&key| {
                        let info = info_for(key);
                        let unit = if info.unit == "state unit" { "" } else { info.unit };
                        Parameter {
                            name: key.as_str().to_string(),
                            unit: unit.to_string(),
                            description: format!(
                                "{}: {}{} (allowed {})",
                                info.symbol,
                                info.meaning,
                                if unit.is_empty() && !info.unit.is_empty() {
                                    format!(" [{}]", info.unit)
                                } else {
                                    String::new()
                                },
                                info.range_text()
                            ),
                            value: run.params.get(key),
                            min: (!info.min_exclusive).then_some(info.min),
                            max: Some(info.max),
                        }
                    })
                    .collect();
                let diffs: Vec<String> = run.differences().into_iter().map(|(k, v)| format!("{k}={v}")).collect();
                let mut description = run.description();
                if !diffs.is_empty() {
                    description.push_str(&format!(" Settings: {}.", diffs.join(", ")));
                }
                description.push_str(&format!(
                    " Modelling choices fixed in this FMU: {}.",
                    run.fidelity
                        .options()
                        .into_iter()
                        .map(|(k, v)| format!("{k}={v}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
                if sc == Scenario::MotorBlockDiagram {
                    description
                        .push_str(" The outputs are the component model's; the block-diagram comparison channels are not part of the FMU.");
                }
                Ok(Model {
                    name: source.model_name(""),
                    description,
                    t_end: run.t_end,
                    dt: run.dt,
                    parameters,
                    body: Body::Scenario {
                        run: Box::new(run),
                        model: Box::new(model),
                    },
                })
            }
            Config::Model { file, class, sets } => {
                let text = source.modelica.as_deref().ok_or(format!("{file}: the Modelica text is missing"))?;
                let base = import_with(text, class.as_deref(), sets).map_err(|e| format!("{file}: {e}"))?;
                let mut parameters = Vec::new();
                for c in &base.components {
                    for (pname, value) in &c.params {
                        let unit = c.class.param(pname).map(|p| p.unit).unwrap_or("");
                        parameters.push(Parameter {
                            name: format!("{}.{pname}", c.name),
                            unit: unit.to_string(),
                            description: format!("{pname} of {} ({})", c.name, c.class.path),
                            value: *value,
                            min: None,
                            max: None,
                        });
                    }
                }
                let mut all_sets = sets.clone();
                for &(k, v) in changes {
                    let p = parameters.get_mut(k).ok_or(format!("no parameter number {k}"))?;
                    if !v.is_finite() {
                        return Err(format!("{} = {v}: the value must be a finite number", p.name));
                    }
                    p.value = v;
                    all_sets.retain(|(name, _)| *name != p.name);
                    all_sets.push((p.name.clone(), v));
                }
                let imported = if changes.is_empty() {
                    base
                } else {
                    import_with(text, class.as_deref(), &all_sets).map_err(|e| format!("{file}: {e}"))?
                };
                let ins = imported.instrumented(&[]).map_err(|e| format!("{file}: {e}"))?;
                let exp = imported.experiment.unwrap_or_default();
                let t_end = exp.stop_time.map(|s| s - exp.start_time.unwrap_or(0.0)).unwrap_or(1.0);
                let dt = exp.interval.unwrap_or(t_end / 500.0);
                let description = format!(
                    "{} from {file}{}",
                    imported.class,
                    if sets.is_empty() {
                        String::new()
                    } else {
                        format!(
                            " with {}",
                            sets.iter()
                                .map(|(k, v)| format!("{k}={}", fmt_num(*v)))
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    }
                );
                Ok(Model {
                    name: imported.class.clone(),
                    description,
                    t_end,
                    dt,
                    parameters,
                    body: Body::Modelica { ins: Box::new(ins) },
                })
            }
        }
    }

    /// The composed system ẋ = f(x, u).
    pub fn system(&self) -> &System {
        match &self.body {
            Body::Scenario { model, .. } => &model.system,
            Body::Modelica { ins, .. } => &ins.system,
        }
    }

    /// The initial state x(0).
    pub fn x0(&self) -> &[f64] {
        match &self.body {
            Body::Scenario { model, .. } => &model.x0,
            Body::Modelica { ins, .. } => &ins.x0,
        }
    }

    /// (name, unit) of each output.
    pub fn outputs(&self) -> Vec<(String, String)> {
        match &self.body {
            Body::Scenario { model, .. } => model.system.probes.iter().map(|p| (p.name.clone(), p.unit.to_string())).collect(),
            Body::Modelica { ins, .. } => ins.outputs.iter().map(|o| (o.name.clone(), o.unit.to_string())).collect(),
        }
    }

    /// The outputs at state x and input u.
    pub fn output_values(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        match &self.body {
            Body::Scenario { model, .. } => model.system.outputs(x, u, out),
            Body::Modelica { ins, .. } => ins.values(x, u, out),
        }
    }

    /// The integration method of the configuration (`solver.method`; auto: exact ZOH when linear).
    pub fn method(&self) -> Method {
        match &self.body {
            Body::Scenario { run, .. } => run.method,
            Body::Modelica { .. } => Method::Auto,
        }
    }

    /// The adaptive solvers' tolerances (the `solver.rtol`, `solver.atol` parameters of a
    /// scenario; measbot's defaults for a Modelica model).
    pub fn tolerances(&self) -> Tolerances {
        match &self.body {
            Body::Scenario { run, .. } => run.tolerances(),
            Body::Modelica { .. } => measbot_sim::modelica::SimSettings::new(1.0, 1.0).tolerances,
        }
    }

    /// The nominal value of every state, atol/rtol of [`Self::tolerances`] (at most 1): an
    /// importer that sets its absolute tolerance to rtol·nominal, as FMPy and the FMI standard
    /// do, then uses measbot's absolute tolerance at measbot's relative tolerance (1e-14 at
    /// 1e-12 by default; with a nominal of 1 a spring deflection of 0.1 mm would be resolved
    /// to only 1e-8 of itself).
    pub fn state_nominal(&self) -> f64 {
        let tol = self.tolerances();
        (tol.atol / tol.rtol).clamp(f64::MIN_POSITIVE, 1.0)
    }

    /// Every time an input steps (the event times), ascending.
    pub fn step_times(&self) -> Vec<f64> {
        Dynamics::step_times(self.system())
    }

    /// The FMI variables: parameters, states, their derivatives, outputs, in this order; the
    /// value reference of each is its position. A state whose name an output or a parameter
    /// has already is called `state NAME`; the derivative of state `x` is `der(x)`.
    pub fn variables(&self) -> Vec<Variable> {
        let mut vars: Vec<Variable> = Vec::new();
        let outputs = self.outputs();
        for (k, p) in self.parameters.iter().enumerate() {
            vars.push(Variable {
                vr: 0,
                name: p.name.clone(),
                unit: p.unit.clone(),
                description: p.description.clone(),
                role: Role::Parameter(k),
            });
        }
        let states = &self.system().states;
        let taken = |name: &str| outputs.iter().any(|(o, _)| o == name) || self.parameters.iter().any(|p| p.name == name);
        let state_names: Vec<String> = states
            .iter()
            .map(|s| {
                if taken(&s.name) {
                    format!("state {}", s.name)
                } else {
                    s.name.clone()
                }
            })
            .collect();
        for (k, s) in states.iter().enumerate() {
            vars.push(Variable {
                vr: 0,
                name: state_names[k].clone(),
                unit: s.unit.to_string(),
                description: format!("state ({}): {}", role_word(&s.role), s.reason),
                role: Role::State(k),
            });
        }
        for (k, s) in states.iter().enumerate() {
            vars.push(Variable {
                vr: 0,
                name: format!("der({})", state_names[k]),
                unit: per_second(s.unit),
                description: format!("time derivative of {}", state_names[k]),
                role: Role::Derivative(k),
            });
        }
        for (k, (name, unit)) in outputs.iter().enumerate() {
            vars.push(Variable {
                vr: 0,
                name: name.clone(),
                unit: unit.clone(),
                description: format!("output {name} (a plot channel)"),
                role: Role::Output(k),
            });
        }
        for (k, v) in vars.iter_mut().enumerate() {
            v.vr = k as u32;
        }
        vars
    }

    /// The number of event indicators: one per input step time of the configuration,
    /// z_k = t − t_k.
    pub fn event_indicator_count(&self) -> usize {
        self.step_times().len()
    }

    /// x(t0 + h) from x(t0) = x by measbot's solver (exact ZOH when linear), split at the
    /// input steps inside the interval.
    pub fn advance(&self, x: &[f64], t0: f64, h: f64) -> Result<Vec<f64>, String> {
        solve::advance(self.system(), x, t0, h, self.method(), self.tolerances()).map_err(|e| e.to_string())
    }
}

fn role_word(role: &measbot_sim::compose::StateRole) -> String {
    format!("{role:?}").to_lowercase()
}

/// The unit of a time derivative: `m` → `m/s`, `m/s` → `m/s²`, `A·s` → `A`, `1` → `1/s`.
fn per_second(unit: &str) -> String {
    match unit {
        "" | "1" => "1/s".into(),
        u if u.ends_with("/s") => format!("{u}²"),
        u if u.ends_with("·s") => u.trim_end_matches("·s").to_string(),
        u => format!("{u}/s"),
    }
}
