//! Simulating what was built: the model's variables over time and its time constants, through
//! the one import, composer and solver layer (`measbot-cli simulate --model` runs the same).

use super::document::Document;
use crate::analysis::limits::{check_signals, LimitCheck};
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

    /// The pole in words: `τ = 2.83 ms`, `f = 18.6 Hz, ζ = 0.017`, `λ = 3.2 1/s (unstable)`.
    pub fn describe(&self) -> String {
        let n = crate::params::fmt_num;
        if let Some(tau) = self.time_constant_s() {
            if tau < 1.0 {
                format!("τ = {} ms (λ = {} 1/s)", n(tau * 1e3), n(self.re))
            } else {
                format!("τ = {} s (λ = {} 1/s)", n(tau), n(self.re))
            }
        } else if let (Some(f), Some(z)) = (self.frequency_hz(), self.damping_ratio()) {
            format!("f = {} Hz, ζ = {} (λ = {} ± {}i 1/s)", n(f), n(z), n(self.re), n(self.im))
        } else if self.re == 0.0 {
            "λ = 0 (a free integrator)".into()
        } else {
            format!("λ = {} 1/s (unstable)", n(self.re))
        }
    }
}

/// The eigenvalues of the dynamic part of ∂f/∂x at the start (after the sources' steps, so a
/// saturating element is linearised where the run begins), body positions left out (each a
/// pure integrator), sorted slowest first.
pub fn time_constants(sys: &System, x0: &[f64]) -> Result<Vec<Pole>, SimError> {
    let u = sys.input(f64::MAX);
    let (a, _) = sys.jacobians(x0, &u);
    let idx = sys.dynamic_states();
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
    let sources: Vec<f64> = model
        .components
        .iter()
        .filter_map(|c| c.params.iter().find(|q| q.0 == "startTime").map(|q| q.1))
        .collect();
    if let [t] = sources.as_slice() {
        p.set(crate::params::ParamKey::InputStepTime, *t).ok();
    }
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
    Ok(WorkbenchRun { simulation, poles, limits })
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
