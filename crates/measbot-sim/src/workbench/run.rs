//! Simulating what was built: the model's variables over time and its time constants, through
//! the one import, composer and solver layer (`measbot-cli simulate --model` runs the same).

use super::document::{Document, EditError};
use crate::analysis::limits::{check_signals, LimitCheck};
use crate::analysis::StepMetrics;
use crate::compile::{CompileError, CompiledModel, Problem};
use crate::compose::System;
use crate::error::SimError;
use crate::modelica::msl::ClassRole;
use crate::modelica::{ImportError, ImportedModel, SimSettings, Simulation};
use crate::params::Parameters;
use crate::signals::Signal;
use nalgebra::DMatrix;

/// One eigenvalue λ of the linearised model's dynamic part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pole {
    /// Re λ [1/s].
    pub re: f64,
    /// Im λ [rad/s] (≥ 0: a complex pair is listed once).
    pub im: f64,
}

impl Pole {
    /// The time constant τ = −1/λ of a real, stable pole [s].
    pub fn time_constant_s(&self) -> Option<f64> {
        (self.im == 0.0 && self.re < 0.0).then(|| -1.0 / self.re)
    }

    /// The undamped natural frequency |λ|/2π of an oscillating pair [Hz].
    pub fn frequency_hz(&self) -> Option<f64> {
        (self.im > 0.0).then(|| self.re.hypot(self.im) / std::f64::consts::TAU)
    }

    /// The damping ratio ζ = −Re λ/|λ| of an oscillating pair.
    pub fn damping_ratio(&self) -> Option<f64> {
        (self.im > 0.0).then(|| -self.re / self.re.hypot(self.im))
    }

    /// The pole in words: `pole λ = −353 1/s: 1/|pole| = 2.83 ms (not the lab's τ)`, `pole pair
    /// f = 18.6 Hz, ζ = 0.017 (…)`, `pole λ = 3.2 1/s (unstable)`. A real pole's 1/|λ| is named
    /// as what it is: with the shaft free neither pole is the lab's τe or τm (the 63.2 % times
    /// of [`StepReadout`]; see [`POLES_VS_LAB`]).
    pub fn describe(&self) -> String {
        let n = crate::params::fmt_num;
        if let Some(tau) = self.time_constant_s() {
            let (value, unit) = if tau < 1.0 { (tau * 1e3, "ms") } else { (tau, "s") };
            format!("pole λ = {} 1/s: 1/|pole| = {} {unit} (not the lab's τ)", n(self.re), n(value))
        } else if let (Some(f), Some(z)) = (self.frequency_hz(), self.damping_ratio()) {
            format!("pole pair f = {} Hz, ζ = {} (λ = {} ± {}i 1/s)", n(f), n(z), n(self.re), n(self.im))
        } else if self.re == 0.0 {
            "pole λ = 0 (a free integrator)".into()
        } else {
            format!("pole λ = {} 1/s (unstable)", n(self.re))
        }
    }
}

/// The eigenvalues of the dynamic part of ∂f/∂x at the start (after the sources' steps, so a
/// saturating element is linearised where the run begins), body positions left out (each a
/// pure integrator), sorted slowest first.
pub fn time_constants(sys: &System, x0: &[f64]) -> Result<Vec<Pole>, SimError> {
    poles_of(sys, x0, &sys.dynamic_states())
}

/// The eigenvalues of ∂f/∂x at `x0` (after every input step) restricted to the states `idx`,
/// sorted slowest first: the one computation of poles for composed and compiled models.
pub fn poles_of(system: &dyn crate::solve::Dynamics, x0: &[f64], idx: &[usize]) -> Result<Vec<Pole>, SimError> {
    let u = system.input(f64::MAX);
    let (a, _) = system.jacobians(x0, &u);
    if idx.is_empty() {
        // nalgebra's eigenvalue routine does not take a 0 × 0 matrix
        return Ok(Vec::new());
    }
    let a = DMatrix::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])]);
    if a.iter().any(|v| !v.is_finite()) {
        return Err(SimError::solve_failed(
            crate::error::SolveStage::Linearisation,
            "the linearised system matrix is not finite",
        ));
    }
    let mut poles: Vec<Pole> = a
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im >= 0.0)
        .map(|l| Pole {
            re: l.re + 0.0,
            // a numerically real pole
            im: if l.im.abs() <= 1e-9 * l.norm() { 0.0 } else { l.im },
        })
        .collect();
    poles.sort_by(|p, q| p.re.hypot(p.im).total_cmp(&q.re.hypot(q.im)));
    Ok(poles)
}

/// Simulates a model compiled from its equations over `stop_s` with samples every
/// `interval_s`, sampling `outputs` (empty: its states); poles from its linearisation at the
/// start; the step readout of each plotted variable after its sources' first step. The lab's
/// data-sheet limits are not checked (they are tied to the robot's elements).
pub fn simulate_compiled(model: &CompiledModel, outputs: &[String], stop_s: f64, interval_s: f64) -> Result<WorkbenchRun, CompileError> {
    let settings = SimSettings::new(stop_s, interval_s);
    let run = model.simulate(outputs, stop_s, interval_s, settings.method, settings.tolerances)?;
    let poles = poles_of(model, &model.x0, &model.dynamic_states()).map_err(|e| {
        CompileError::whole(
            model.class.clone(),
            Problem::Simulation {
                time: 0.0,
                reason: e.to_string(),
            },
        )
    })?;
    let t_step = model.first_event_s();
    let steps = run
        .channels
        .iter()
        .map(|c| StepReadout::measure(&c.name, c.unit, &run.times, &c.values, t_step))
        .collect();
    Ok(WorkbenchRun {
        simulation: Simulation {
            times: run.times,
            channels: run.channels,
        },
        poles,
        limits: Vec::new(),
        steps,
    })
}

/// A simulated workbench model: the samples, the time constants and the data-sheet limits
/// that apply to it.
#[derive(Clone, Debug)]
pub struct WorkbenchRun {
    /// The samples of the requested variables.
    pub simulation: Simulation,
    /// The linearised model's poles at the start.
    pub poles: Vec<Pole>,
    /// The data-sheet limits of the lab's motor, belt and screw that apply to the model, each
    /// on the variable it bounds (see [`limit_variables`]).
    pub limits: Vec<(String, LimitCheck)>,
    /// The step response of each plotted variable, in the order of `simulation.channels`.
    pub steps: Vec<StepReadout>,
}

impl WorkbenchRun {
    /// The step readout of experiment `test`'s lab time constant: the first plotted variable of
    /// its unit (the current for τe, the speed for τm) that has a 63.2 % time, with the symbol.
    pub fn lab_time_constant(&self, test: ShaftTest) -> Option<(&'static str, &StepReadout)> {
        let (symbol, unit) = test.lab_time_constant()?;
        self.steps.iter().find(|s| s.unit == unit && s.t63_s.is_some()).map(|s| (symbol, s))
    }
}

/// How the poles differ from the lab's time constants, for the poles' heading.
pub const POLES_VS_LAB: &str = "The poles are the eigenvalues of the whole coupled model: with the shaft free the motor's current and speed share both of them, so neither pole is the lab's τe or τm. The lab (Task 1) defines τe as the current's 63.2 % time with the shaft held (τe = L/R) and τm as the speed's 63.2 % time with the shaft free and unloaded: use the locked-rotor and free-shaft experiments and read the 63.2 % times of the step responses.";

/// The step response of one variable after the model's input step, measured on its samples:
/// the 63.2 % time and the 10–90 % rise time (linear interpolation between samples), and the
/// scenarios' [`StepMetrics`] (peak, overshoot, settling).
#[derive(Clone, Debug)]
pub struct StepReadout {
    /// The variable (MSL path).
    pub variable: String,
    /// Its unit.
    pub unit: String,
    /// The step's time [s]: the only source's `startTime`, else 0.
    pub step_time_s: f64,
    /// The value just before the step and at the end of the run [unit].
    pub initial: f64,
    /// The value at the end of the run [unit].
    pub final_value: f64,
    /// Time after the step to reach y₀ + (1 − e⁻¹)·(y_end − y₀) ≈ 63.2 % of the change [s].
    pub t63_s: Option<f64>,
    /// Time from 10 % to 90 % of the change [s].
    pub rise_s: Option<f64>,
    /// Whether the variable has come to rest by the end of the run: the last tenth of the run
    /// changes it by less than 2 % of the step's change (otherwise the percentages are of the
    /// last value, not of a final one).
    pub settled: bool,
    /// Peak, overshoot and settling as the scenarios measure them (None for too few samples).
    pub metrics: Option<StepMetrics>,
}

impl StepReadout {
    /// Measures the step response of `values` at `times` after a step at `step_time_s`.
    pub fn measure(variable: &str, unit: &str, times: &[f64], values: &[f64], step_time_s: f64) -> StepReadout {
        let n = times.len().min(values.len());
        if n == 0 {
            return StepReadout {
                variable: variable.to_string(),
                unit: unit.to_string(),
                step_time_s,
                initial: 0.0,
                final_value: 0.0,
                t63_s: None,
                rise_s: None,
                settled: false,
                metrics: None,
            };
        }
        let (t, y) = (&times[..n], &values[..n]);
        let k0 = t.iter().position(|&x| x >= step_time_s).unwrap_or(n);
        // the value before the step: the last sample before it (a sample at the step time itself
        // already has the stepped input)
        let initial = if k0 > 0 { y[k0 - 1] } else { y.first().copied().unwrap_or(0.0) };
        let final_value = y.last().copied().unwrap_or(0.0);
        let change = final_value - initial;
        let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let moved = change.abs() > 1e-9 * scale && change.is_finite();
        // the first time after the step the variable reaches `fraction` of the change
        let crossing = |fraction: f64| -> Option<f64> {
            if !moved {
                return None;
            }
            let target = initial + fraction * change;
            let below = |v: f64| (v - target) * change.signum() < 0.0;
            (k0.max(1)..n).find_map(|k| {
                let (a, b) = (y[k - 1], y[k]);
                (below(a) && !below(b)).then(|| {
                    let s = if b != a { (target - a) / (b - a) } else { 0.0 };
                    t[k - 1] + s * (t[k] - t[k - 1]) - step_time_s
                })
            })
        };
        let t63_s = crossing(1.0 - (-1.0f64).exp());
        let rise_s = crossing(0.9).zip(crossing(0.1)).map(|(hi, lo)| hi - lo);
        let tail = t.iter().position(|&x| x >= t[n - 1] - 0.1 * (t[n - 1] - step_time_s));
        let settled = moved && tail.is_some_and(|k| (final_value - y[k]).abs() <= 0.02 * change.abs());
        StepReadout {
            variable: variable.to_string(),
            unit: unit.to_string(),
            step_time_s,
            initial,
            final_value,
            t63_s,
            rise_s,
            settled,
            metrics: crate::analysis::step_metrics::metrics_of(variable, unit, t, y, step_time_s),
        }
    }

    /// The 63.2 % and rise times in words, with the change they are of.
    pub fn describe(&self) -> String {
        let n = crate::params::fmt_num;
        let ms = |v: Option<f64>| v.map_or("—".to_string(), |s| format!("{} ms", n(s * 1e3)));
        let Some(t63) = self.t63_s else {
            return format!(
                "{}: no step response (it does not change after the step at {} s)",
                self.variable,
                n(self.step_time_s)
            );
        };
        let mut text = format!(
            "{}: 63.2 % time {} after the step at {} s, rise (10–90 %) {}, from {} to {} {}",
            self.variable,
            ms(Some(t63)),
            n(self.step_time_s),
            ms(self.rise_s),
            n(self.initial),
            n(self.final_value),
            self.unit
        );
        if !self.settled {
            text.push_str(" — not at rest at the end of the run: the percentages are of its last value (run longer)");
        }
        text
    }
}

/// The step time of `model`'s input: its only source's `startTime` (None without one source
/// that has a `startTime`).
pub fn step_time(model: &ImportedModel) -> Option<f64> {
    let sources: Vec<f64> = model
        .components
        .iter()
        .filter_map(|c| c.params.iter().find(|q| q.0 == "startTime").map(|q| q.1))
        .collect();
    match sources.as_slice() {
        [t] => Some(*t),
        _ => None,
    }
}

/// Task 1's experiments on a motor the student built, run on a transformed copy of the
/// document (the student's diagram is never changed).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ShaftTest {
    /// The model as built.
    #[default]
    AsBuilt,
    /// The shaft held: the RotationalEMF's flange fixed (a `Fixed` connected to it), so the
    /// current's 63.2 % time is τe = L/R.
    LockedRotor,
    /// The shaft free and unloaded: everything past the motor's shaft (what is connected to the
    /// EMF's flange and its rotor other than the rotor, its bearing friction to a `Fixed`, and
    /// sensors) removed, so the speed's 63.2 % time is τm.
    FreeShaft,
}

impl ShaftTest {
    /// Every experiment, in the switch's order.
    pub const ALL: [ShaftTest; 3] = [ShaftTest::AsBuilt, ShaftTest::LockedRotor, ShaftTest::FreeShaft];

    /// The switch's label.
    pub fn label(self) -> &'static str {
        match self {
            ShaftTest::AsBuilt => "as built",
            ShaftTest::LockedRotor => "locked rotor (shaft held)",
            ShaftTest::FreeShaft => "free shaft (no load)",
        }
    }

    /// The lab's time constant this experiment measures, as the 63.2 % time of a variable of
    /// which unit: the shaft held, τe of the current [A]; the shaft free, τm of the speed
    /// [rad/s]; as built, none.
    pub fn lab_time_constant(self) -> Option<(&'static str, &'static str)> {
        match self {
            ShaftTest::AsBuilt => None,
            ShaftTest::LockedRotor => Some(("τe", "A")),
            ShaftTest::FreeShaft => Some(("τm", "rad/s")),
        }
    }

    /// What the experiment does and what it measures.
    pub fn explanation(self) -> &'static str {
        match self {
            ShaftTest::AsBuilt => "the model as drawn",
            ShaftTest::LockedRotor => "a copy of the model with the RotationalEMF's flange fixed: the speed is 0, the current is first order and its 63.2 % time is τe = L/R (Task 1)",
            ShaftTest::FreeShaft => "a copy of the model with everything past the motor's shaft removed (the rotor, its friction to the housing and sensors stay): the speed's 63.2 % time is τm (Task 1)",
        }
    }
}

impl Document {
    /// A copy of this document's model transformed for `test` (this document is not changed);
    /// refused, naming why, when the model has no single RotationalEMF at its top level.
    pub fn shaft_test(&self, test: ShaftTest) -> Result<Document, EditError> {
        use super::Kind;
        let mut d = self.clone();
        if test == ShaftTest::AsBuilt {
            return Ok(d);
        }
        let comps = d.components();
        let role = |c: &super::Placed| match &c.kind {
            Kind::Table(class) => Some(class.role),
            Kind::Subsystem(_) => None,
        };
        let emfs: Vec<&super::Placed> = comps.iter().filter(|c| role(c) == Some(ClassRole::Emf)).collect();
        let [emf] = emfs.as_slice() else {
            return Err(EditError::new(
                test.label(),
                format!(
                    "needs exactly one RotationalEMF in {} (found {}); a motor inside a subsystem: test the subsystem alone",
                    self.class_path(),
                    emfs.len()
                ),
            ));
        };
        let flange = format!("{}.flange", emf.name);
        match test {
            ShaftTest::AsBuilt => {}
            ShaftTest::LockedRotor => {
                let class = crate::modelica::msl::lookup("Modelica.Mechanics.Rotational.Components.Fixed")
                    .ok_or_else(|| EditError::new(test.label(), "the class Fixed is missing from the table"))?;
                let fixed = d.add(class, [emf.placement.origin[0], emf.placement.origin[1] - 30.0]);
                d.connect(&flange, &format!("{fixed}.flange"))?;
            }
            ShaftTest::FreeShaft => {
                let load = shaft_load(&comps, &d.wires(), &emf.name);
                d.remove(&load);
            }
        }
        Ok(d)
    }
}

/// The components past the motor's shaft: every component reached from the shaft (the
/// connection sets of `emf`'s flange and of the rotor inertias on it) other than the motor's own
/// parts (the EMF, the rotors, dampers from the shaft to a `Fixed` and those `Fixed`, motion
/// sensors on the shaft), and everything connected to those.
fn shaft_load(comps: &[super::Placed], wires: &[super::Wire], emf: &str) -> Vec<String> {
    use super::Kind;
    use std::collections::BTreeSet;
    let role = |name: &str| {
        comps.iter().find(|c| c.name == name).and_then(|c| match &c.kind {
            Kind::Table(class) => Some(class.role),
            Kind::Subsystem(_) => None,
        })
    };
    let comp_of = |port: &str| port.rsplit_once('.').map_or(port, |(c, _)| c).to_string();
    // the connection set (as its ports) of `port`
    let set_of = |port: &str| -> BTreeSet<String> {
        let mut set: BTreeSet<String> = [port.to_string()].into();
        loop {
            let before = set.len();
            for w in wires {
                if set.contains(&w.a) || set.contains(&w.b) {
                    set.insert(w.a.clone());
                    set.insert(w.b.clone());
                }
            }
            if set.len() == before {
                return set;
            }
        }
    };
    // the shaft: the EMF's flange and the rotors on it, with their other flanges
    let mut shaft = set_of(&format!("{emf}.flange"));
    let mut motor: BTreeSet<String> = [emf.to_string()].into();
    let rotors: Vec<String> = shaft
        .iter()
        .map(|p| comp_of(p))
        .filter(|c| role(c) == Some(ClassRole::Inertia))
        .collect();
    for r in rotors {
        for f in ["flange_a", "flange_b"] {
            shaft.extend(set_of(&format!("{r}.{f}")));
        }
        motor.insert(r);
    }
    // the rotor's bearing friction to the housing and sensors on the shaft stay
    for port in &shaft {
        let c = comp_of(port);
        match role(&c) {
            Some(ClassRole::Damper(_)) => {
                let other = if port.ends_with("flange_a") { "flange_b" } else { "flange_a" };
                let housing: Vec<String> = set_of(&format!("{c}.{other}"))
                    .iter()
                    .map(|p| comp_of(p))
                    .filter(|x| *x != c)
                    .collect();
                if !housing.is_empty() && housing.iter().all(|x| matches!(role(x), Some(ClassRole::Fixed(_)))) {
                    motor.insert(c);
                    motor.extend(housing);
                }
            }
            Some(ClassRole::MotionSensor(..) | ClassRole::Tachometer) => {
                motor.insert(c);
            }
            _ => {}
        }
    }
    // the load: what the shaft touches outside the motor, and everything connected to it
    let mut load: BTreeSet<String> = shaft.iter().map(|p| comp_of(p)).filter(|c| !motor.contains(c)).collect();
    loop {
        let before = load.len();
        for w in wires {
            let (a, b) = (comp_of(&w.a), comp_of(&w.b));
            if shaft.contains(&w.a) || shaft.contains(&w.b) {
                continue;
            }
            if load.contains(&a) && !motor.contains(&b) {
                load.insert(b.clone());
            }
            if load.contains(&b) && !motor.contains(&a) {
                load.insert(a);
            }
        }
        if load.len() == before {
            return load.into_iter().collect();
        }
    }
}

/// Which variables of a built model the data-sheet limits bound, when the model has them:
/// the motor speed and current on the only `RotationalEMF` (`w`, `i`), the terminal voltage on
/// the only source (`v`), the belt load on the only spring whose name starts with `belt`
/// (`f`), the arm's travel on the `Mass` named `arm` or the only `Mass` (`s`).
pub fn limit_variables(model: &ImportedModel) -> Vec<(Signal, String)> {
    let only = |pred: &dyn Fn(ClassRole) -> bool| {
        let mut it = model.components.iter().filter(|c| pred(c.class.role));
        match (it.next(), it.next()) {
            (Some(c), None) => Some(c.name.clone()),
            _ => None,
        }
    };
    let mut out = Vec::new();
    if let Some(emf) = only(&|r| r == ClassRole::Emf) {
        out.push((Signal::MotorSpeed, format!("{emf}.w")));
        out.push((Signal::MotorCurrent, format!("{emf}.i")));
    }
    let source = |r: ClassRole| {
        matches!(
            r,
            ClassRole::StepVoltage
                | ClassRole::ConstantVoltage
                | ClassRole::StepCurrent
                | ClassRole::ConstantCurrent
                | ClassRole::PiController
        )
    };
    if let Some(s) = only(&source) {
        out.push((Signal::MotorVoltage, format!("{s}.v")));
    }
    let belts: Vec<&str> = model
        .components
        .iter()
        .filter(|c| {
            matches!(c.class.role, ClassRole::Spring(_) | ClassRole::SpringDamper(_))
                && c.name.rsplit('.').next().is_some_and(|n| n.starts_with("belt"))
        })
        .map(|c| c.name.as_str())
        .collect();
    if let [belt] = belts.as_slice() {
        out.push((Signal::BeltForce, format!("{belt}.f")));
    }
    let arm = model
        .components
        .iter()
        .find(|c| c.class.role == ClassRole::Mass && c.name == "arm")
        .map(|c| c.name.clone())
        .or_else(|| only(&|r| r == ClassRole::Mass));
    if let Some(arm) = arm {
        out.push((Signal::ArmPosition, format!("{arm}.s")));
    }
    out.retain(|(_, v)| model.output(v).is_ok());
    out
}

/// Simulates `model` over its experiment (stop time, interval [s]) and samples `outputs` (MSL
/// paths; empty: every state); checks the data-sheet limits that apply on the same run.
pub fn simulate(model: &ImportedModel, outputs: &[String], stop_s: f64, interval_s: f64) -> Result<WorkbenchRun, ImportError> {
    simulate_composed(model, None, outputs, stop_s, interval_s)
}

/// [`simulate`] reusing `sys`, the model already composed (by [`Document::check`]), for the
/// poles.
pub fn simulate_composed(
    model: &ImportedModel,
    sys: Option<&System>,
    outputs: &[String],
    stop_s: f64,
    interval_s: f64,
) -> Result<WorkbenchRun, ImportError> {
    let requested: Vec<String> = if outputs.is_empty() {
        model.default_outputs()
    } else {
        outputs.to_vec()
    };
    let bounded = limit_variables(model);
    let mut all = requested.clone();
    for (_, v) in &bounded {
        if !all.contains(v) {
            all.push(v.clone());
        }
    }
    let mut simulation = model.simulate(&all, SimSettings::new(stop_s, interval_s))?;
    let by_signal = |s: Signal| {
        let var = &bounded.iter().find(|(k, _)| *k == s)?.1;
        simulation.channels.iter().find(|c| &c.name == var).map(|c| c.values.as_slice())
    };
    // the data sheet's limits (a workbench model has no limit parameters of its own), the
    // step at the model's source's startTime
    let mut p = Parameters::default();
    let t_step = step_time(model);
    // a step time outside the lab's range keeps the data sheet's: the limit checks start there
    let t_step = match t_step.map(|t| (t, p.set(crate::params::ParamKey::InputStepTime, t))) {
        Some((t, Ok(()))) => t,
        Some((t, Err(_outside_the_labs_range))) => t,
        None => 0.0,
    };
    let limits = check_signals(&simulation.times, &by_signal, &p, None)
        .into_iter()
        .filter_map(|l| {
            let s = Signal::ALL.iter().find(|s| s.name() == l.channel)?;
            let var = bounded.iter().find(|(k, _)| k == s)?.1.clone();
            Some((var, l))
        })
        .collect();
    simulation.channels.retain(|c| requested.contains(&c.name));
    let composed;
    let sys = match sys {
        Some(s) => s,
        None => {
            composed = model.compose()?;
            &composed
        }
    };
    let x0 = model.initial_state(sys)?;
    let poles = time_constants(sys, &x0).map_err(|e| ImportError {
        line: 0,
        column: 0,
        element: String::new(),
        problem: e.to_string(),
    })?;
    let steps = simulation
        .channels
        .iter()
        .map(|c| StepReadout::measure(&c.name, c.unit, &simulation.times, &c.values, t_step))
        .collect();
    Ok(WorkbenchRun {
        simulation,
        poles,
        limits,
        steps,
    })
}

impl Document {
    /// Every variable of the model that can be plotted, by MSL path (`inertia.w`,
    /// `resistor.i`, `spring.f`, `inertia.flange_a.tau`, …), component by component.
    pub fn variables(model: &ImportedModel) -> Vec<String> {
        const VARS: &[&str] = &["phi", "w", "s", "v", "i", "u", "f", "tau", "s_rel", "phi_rel", "v_rel", "w_rel"];
        const PORT_VARS: &[&str] = &["phi", "s", "tau", "f", "v", "i"];
        let mut out = Vec::new();
        for c in &model.components {
            for v in VARS {
                let path = format!("{}.{v}", c.name);
                if model.output(&path).is_ok() {
                    out.push(path);
                }
            }
            for (port, _) in c.class.ports {
                for v in PORT_VARS {
                    let path = format!("{}.{port}.{v}", c.name);
                    if model.output(&path).is_ok() {
                        out.push(path);
                    }
                }
            }
        }
        for s in &model.sensors {
            out.push(format!("{}.u", s.name));
        }
        out
    }

    /// A built-in configuration as a diagram: its Modelica export (`Measbot.<Scenario>`),
    /// opened.
    pub fn from_run(run: &crate::scenario::Run) -> Result<Document, SimError> {
        let text = crate::modelica::export_run(run)?;
        Document::open(&text).map_err(|e| SimError::invalid_model(run.scenario.name(), e.to_string()))
    }
}

#[cfg(test)]
mod shaft_tests {
    use super::*;
    use crate::modelica::msl;
    use crate::params::ParamKey as K;

    /// Data-sheet values typed from Preparation 4 (Figure A.3): R_r + R_I, l_I.
    const R_OHM: f64 = 1.15;
    const L_H: f64 = 3.39e-3;

    fn add(d: &mut Document, class: &str, at: [f64; 2]) -> String {
        d.add(msl::lookup(class).unwrap_or_else(|| panic!("{class}")), at)
    }

    /// Task 1's motor as a student builds it (step voltage, R, L, EMF, rotor, bearing friction
    /// to the housing) with the catalogue's values, and a load past its shaft (a spring and a
    /// second inertia).
    fn motor_with_load() -> (Document, [String; 4]) {
        let p = Parameters::default();
        let mut d = Document::new("Lab", "Motor");
        let src = add(&mut d, "Modelica.Electrical.Analog.Sources.StepVoltage", [-60.0, 10.0]);
        let r = add(&mut d, "Modelica.Electrical.Analog.Basic.Resistor", [-30.0, 40.0]);
        let l = add(&mut d, "Modelica.Electrical.Analog.Basic.Inductor", [10.0, 40.0]);
        let emf = add(&mut d, "Modelica.Electrical.Analog.Basic.RotationalEMF", [40.0, 10.0]);
        let g = add(&mut d, "Modelica.Electrical.Analog.Basic.Ground", [-60.0, -30.0]);
        let rotor = add(&mut d, "Modelica.Mechanics.Rotational.Components.Inertia", [80.0, 10.0]);
        let damper = add(&mut d, "Modelica.Mechanics.Rotational.Components.Damper", [60.0, -30.0]);
        let fixed = add(&mut d, "Modelica.Mechanics.Rotational.Components.Fixed", [60.0, -60.0]);
        let spring = add(&mut d, "Modelica.Mechanics.Rotational.Components.Spring", [120.0, 10.0]);
        let load = add(&mut d, "Modelica.Mechanics.Rotational.Components.Inertia", [160.0, 10.0]);
        for (a, b) in [
            (format!("{src}.p"), format!("{r}.p")),
            (format!("{r}.n"), format!("{l}.p")),
            (format!("{l}.n"), format!("{emf}.p")),
            (format!("{emf}.n"), format!("{g}.p")),
            (format!("{src}.n"), format!("{g}.p")),
            (format!("{emf}.flange"), format!("{rotor}.flange_a")),
            (format!("{emf}.flange"), format!("{damper}.flange_a")),
            (format!("{damper}.flange_b"), format!("{fixed}.flange")),
            (format!("{rotor}.flange_b"), format!("{spring}.flange_a")),
            (format!("{spring}.flange_b"), format!("{load}.flange_a")),
        ] {
            d.connect(&a, &b).unwrap_or_else(|e| panic!("{e}"));
        }
        for (c, n, v) in [
            (&r, "R", p.get(K::MotorResistance)),
            (&l, "L", p.get(K::MotorInductance)),
            (&emf, "k", p.get(K::MotorTorqueConstant)),
            (&rotor, "J", p.get(K::MotorInertia)),
            (&damper, "d", p.get(K::MotorFriction)),
            (&spring, "c", 50.0),
            (&load, "J", 1e-4),
            (&src, "V", p.get(K::InputVoltage)),
            (&src, "startTime", 0.0),
        ] {
            d.set_param(c, n, v).unwrap_or_else(|e| panic!("{e}"));
        }
        (d, [l, rotor, spring, load])
    }

    fn run(d: &Document, output: &str, stop_s: f64, interval_s: f64) -> WorkbenchRun {
        let check = d.check();
        assert!(check.is_ok(), "{:?}", check.findings);
        simulate(check.model.as_ref().expect("imports"), &[output.to_string()], stop_s, interval_s).expect("simulates")
    }

    #[test]
    fn the_locked_rotor_measures_tau_e_and_the_free_shaft_tau_m_of_the_students_motor() {
        let (d, [l, rotor, spring, load]) = motor_with_load();
        let before = d.text();
        // locked rotor: the current's 63.2 % time is L/R = 3.39 mH / 1.15 Ω = 2.948 ms
        let locked = d.shaft_test(ShaftTest::LockedRotor).expect("locked");
        let r = run(&locked, &format!("{l}.i"), 0.05, 1e-6);
        let te = r.steps[0].t63_s.expect("a step");
        assert!((te - L_H / R_OHM).abs() < 1e-6 * te, "τe = {te} s vs L/R = {} s", L_H / R_OHM);
        assert!(r.steps[0].settled);
        // free shaft: the load goes, the rotor and its friction to the housing stay; the speed's
        // 63.2 % time is the motor-free-shaft scenario's τm, measured there on another path
        // (the composed robot model, Hermite-refined)
        let free = d.shaft_test(ShaftTest::FreeShaft).expect("free");
        let names: Vec<String> = free.components().into_iter().map(|c| c.name).collect();
        assert!(!names.contains(&spring) && !names.contains(&load), "{names:?}");
        assert!(names.contains(&rotor) && names.contains(&"damper".to_string()), "{names:?}");
        let r = run(&free, &format!("{rotor}.w"), 0.4, 1e-6);
        let tm = r.steps[0].t63_s.expect("a step");
        let scenario = crate::scenario::Scenario::MotorFreeShaft;
        let reference = crate::analysis::time_constants::compute(&Parameters::default(), &scenario.fidelity()).expect("τm");
        assert!(
            (tm - reference.mechanical_s).abs() < 1e-6 * reference.mechanical_s,
            "τm = {tm} s vs motor-free-shaft's {} s",
            reference.mechanical_s
        );
        // and neither pole of the free shaft is τm: the poles are not the lab's time constants
        let poles: Vec<f64> = r.poles.iter().filter_map(|p| p.time_constant_s()).collect();
        assert_eq!(poles.len(), 2, "{:?}", r.poles);
        assert!(poles.iter().all(|p| (p - tm).abs() > 0.05 * tm), "{poles:?} vs {tm}");
        // the student's diagram is untouched
        assert_eq!(d.text(), before);
        assert_eq!(d.shaft_test(ShaftTest::AsBuilt).expect("as built"), d);
    }

    #[test]
    fn a_shaft_test_without_one_rotational_emf_is_refused_by_name() {
        let mut d = Document::new("Lab", "Circuit");
        add(&mut d, "Modelica.Electrical.Analog.Basic.Resistor", [0.0, 0.0]);
        let e = d.shaft_test(ShaftTest::LockedRotor).expect_err("no EMF");
        assert!(
            e.to_string().contains("RotationalEMF") && e.to_string().contains("Lab.Circuit"),
            "{e}"
        );
    }

    #[test]
    fn the_step_readout_of_a_first_order_response_has_its_closed_forms() {
        // y = 2·(1 − e^(−(t − 0.1)/τ)) after a step at 0.1 s, τ = 0.02 s, run to 1 s: 45 τ after
        // the step, so the last sample is the final value (e^−45 ≈ 3e-20)
        let tau = 0.02;
        let t: Vec<f64> = (0..=100_000).map(|k| k as f64 * 1e-5).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| if t < 0.1 { 0.0 } else { 2.0 * (1.0 - (-(t - 0.1) / tau).exp()) })
            .collect();
        let s = StepReadout::measure("x", "m", &t, &y, 0.1);
        assert!((s.t63_s.expect("t63") - tau).abs() < 1e-8, "{:?}", s.t63_s);
        // 10 → 90 %: τ·ln(0.9/0.1) = τ·ln 9
        assert!((s.rise_s.expect("rise") - tau * 9f64.ln()).abs() < 1e-8, "{:?}", s.rise_s);
        assert!(s.settled);
        assert!(s.describe().contains("63.2 % time 20 ms"), "{}", s.describe());
        // a ramp is not at rest at the end: said, not hidden
        let ramp = StepReadout::measure("x", "m", &t, &t, 0.0);
        assert!(!ramp.settled && ramp.describe().contains("not at rest"), "{}", ramp.describe());
        // a constant has no step response
        let flat = StepReadout::measure("x", "m", &t, &vec![1.0; t.len()], 0.0);
        assert!(flat.t63_s.is_none() && flat.describe().contains("no step response"));
    }
}
